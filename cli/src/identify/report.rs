//! What `wip identify` reports and writes: the base and physical parameters
//! with their standard errors and identifiability, the robot file, the fit
//! per equation, the figure and the validation.

use std::path::{Path, PathBuf};

use nalgebra::DMatrix;
use serde::Serialize;
use wip_dynamics::general::Model;
use wip_dynamics::regressor::{column, PARAMETERS, PARAMETER_COUNT};
use wip_dynamics::{State, Torques};

use super::known::{Known, KnownDrive};
use super::reconstruct::{Filtering, Motion, Saturation};
use super::regression::{Data, Fit, EQUATIONS};
use super::{physical, physical_of_fit, Physical, Settings};
use crate::output::{bytes_writer, write_files_atomically, OutputError, Writer};

/// The relative standard error below which an identified value counts as
/// well excited.
pub const WELL_EXCITED: f64 = 0.05;

/// A base parameter as reported.
#[derive(Clone, Debug, Serialize)]
pub struct BaseReport {
    /// The standard parameter whose column it is.
    pub column: &'static str,
    /// What it identifies, in standard parameters.
    pub combination: String,
    /// Its value (divided by the motors' gain when the scale is not fixed).
    pub value: f64,
    /// Its standard error (0 when held).
    pub sigma: f64,
    /// Whether the logs excite it.
    pub excited: bool,
    /// Whether σ is below 5 % of the value.
    pub well_excited: bool,
}

/// A physical parameter as reported.
#[derive(Clone, Debug, Serialize)]
pub struct PhysicalReport {
    /// Its key in a robot file.
    pub key: &'static str,
    /// Its value.
    pub value: f64,
    /// Its standard error, when identified.
    pub sigma: Option<f64>,
    /// `identified`, `known`, `only in combination` or `not excited`.
    pub status: &'static str,
    /// Whether σ is below 5 % of the value.
    pub well_excited: bool,
    /// Where the value comes from, in words.
    pub source: String,
}

/// The fit of one equation.
#[derive(Clone, Debug, Serialize)]
pub struct EquationFit {
    /// pitch, speed or yaw.
    pub equation: &'static str,
    /// The residual's RMS (N m, N or N m as the row).
    pub residual_rms: f64,
    /// The input side's RMS.
    pub input_rms: f64,
    /// The residual over the input side.
    pub normalized_rms: f64,
    /// The residual's integrated autocorrelation time, samples.
    pub correlation_samples: f64,
}

/// A log's reconstruction, as reported.
#[derive(Clone, Debug, Serialize)]
pub struct LogReport {
    /// The log's path.
    pub path: String,
    /// The gyro's bias (x, y at the log's middle, z), rad/s.
    pub gyro_bias: [f64; 3],
    /// The y gyro bias's drift, rad/s².
    pub gyro_bias_drift: f64,
    /// The accelerometer's pitch against the fitted pitch, RMS, rad.
    pub accelerometer_pitch_rms: f64,
    /// The samples used.
    pub samples_used: usize,
    /// The samples dropped (the filter's edges and saturated stretches).
    pub samples_dropped: usize,
    /// The saturated stretches dropped.
    pub saturations: Vec<Saturation>,
    /// The gyro's and the accelerometer's white noise per sample, as
    /// estimated from the log, that the noise's bias was compensated for.
    pub noise: super::noise::NoiseLevels,
}

/// Prediction errors on a log the fit never saw.
#[derive(Clone, Debug, Serialize)]
pub struct Validation {
    /// One sample ahead, RMS over the channel's standard deviation: pitch,
    /// pitch rate, speed, yaw rate.
    pub one_step: [Option<f64>; 4],
    /// 0.5 s ahead, likewise.
    pub half_second: [Option<f64>; 4],
    /// The predictions started.
    pub predictions: usize,
    /// Those that left the plausible range (|α| ≥ π/2) before 0.5 s.
    pub diverged: usize,
    /// Why there is no validation, if there is none.
    pub problem: Option<String>,
}

/// The channels of a validation.
pub const CHANNELS: [&str; 4] = ["pitch", "pitch_rate", "speed", "yaw_rate"];

/// The motors as identified.
#[derive(Clone, Debug, Serialize)]
pub struct MotorReport {
    /// N k_t/R_m, N m per volt at the wheel, when known.
    pub gain: Option<f64>,
    /// The viscous column's value: c_v + N² k_t k_e/R_m.
    pub viscous_total: f64,
    /// k_e, V s/rad, and whether it was known.
    pub back_emf_constant: f64,
    /// Where k_e comes from.
    pub back_emf_source: String,
}

/// The whole identification.
#[derive(Clone, Debug, Serialize)]
pub struct Identification {
    /// The robot's name.
    pub robot: String,
    /// torque or voltage.
    pub drive: &'static str,
    /// Whether the logs fix the parameters' scale (a torque drive, or a
    /// voltage drive with R_m and k_t known).
    pub scale_fixed: bool,
    /// What the scale needs, when it is not fixed.
    pub scale_note: Option<String>,
    /// The base parameters.
    pub base: Vec<BaseReport>,
    /// The physical parameters (when the scale is fixed).
    pub physical: Vec<PhysicalReport>,
    /// The friction at each axle: c_v (N m s/rad), c_c (N m), and ω_c.
    pub friction: FrictionReport,
    /// The motors (voltage drive).
    pub motor: Option<MotorReport>,
    /// The constraints active at the estimate.
    pub active_constraints: Vec<String>,
    /// Messages: the parameters the logs do not excite, the stretches
    /// dropped, what a missing measurement costs.
    pub messages: Vec<String>,
    /// The fit per equation.
    pub fit: Vec<EquationFit>,
    /// Each log's reconstruction.
    pub logs: Vec<LogReport>,
    /// The validation, with `--validate`.
    pub validation: Option<Validation>,
    /// What ran.
    pub configuration: IdentifyConfiguration,
    /// The robot file, when the scale is fixed and the robot is valid.
    #[serde(skip)]
    pub robot_toml: Option<String>,
    /// The figure's curves: per equation, (time, measured, predicted).
    #[serde(skip)]
    pub curves: [Vec<(f64, f64, f64)>; 3],
}

/// The friction as identified.
#[derive(Clone, Debug, Serialize)]
pub struct FrictionReport {
    /// c_v, N m s/rad (for a voltage drive, after the back-EMF's share).
    pub viscous: f64,
    /// Its σ.
    pub viscous_sigma: f64,
    /// c_c, N m.
    pub coulomb: f64,
    /// Its σ.
    pub coulomb_sigma: f64,
    /// ω_c of tanh(ω/ω_c), rad/s.
    pub coulomb_rate: f64,
}

/// The configuration of an identification.
#[derive(Clone, Debug, Serialize)]
pub struct IdentifyConfiguration {
    /// The known file's path.
    pub known_file: String,
    /// Its contents.
    pub known_text: String,
    /// The logs.
    pub logs: Vec<String>,
    /// The validation log.
    pub validate: Option<String>,
    /// The filter's cutoff, Hz.
    pub cutoff_hz: f64,
    /// ω_c, rad/s.
    pub coulomb_rate: f64,
    /// The noisier copies of the logs the noise's bias was measured on
    /// (of [`super::NOISIER_COPIES`]: a copy whose reconstruction failed is
    /// left out).
    pub noisier_copies: usize,
    /// The version of wip.
    pub version: &'static str,
}

fn combination(fit: &Fit, k: usize) -> String {
    let b = fit.structure.base[k];
    let mut text = PARAMETERS[b].key.to_string();
    for (d, beta) in &fit.structure.dependent {
        if beta[k].abs() > 1e-12 {
            text += &format!(
                " + {} {}",
                wip_sim::number::significant(beta[k], 6),
                PARAMETERS[*d].key
            );
        }
    }
    text
}

/// The standard columns each physical parameter is made of.
const RECIPES: [(&str, &[usize]); 11] = [
    ("c_z", &[column::H_Z]),
    ("c_x", &[column::H_X]),
    ("i_yy", &[column::I_YY_O, column::H_X, column::H_Z]),
    ("i_xx", &[column::I_XX_O, column::H_Z]),
    ("i_zz", &[column::I_ZZ_O, column::H_X]),
    ("i_xz", &[column::I_XZ_O, column::H_X, column::H_Z]),
    ("i_wa", &[column::I_WA]),
    ("i_wd", &[column::I_WD]),
    ("rotor_inertia", &[column::ROTOR_INERTIA]),
    ("viscous", &[column::VISCOUS]),
    ("coulomb", &[column::COULOMB]),
];

fn value_of(physical: &Physical, key: &str) -> f64 {
    let p = &physical.params;
    match key {
        "c_z" => p.c_z,
        "c_x" => p.c_x,
        "i_yy" => p.i_yy,
        "i_xx" => p.i_xx,
        "i_zz" => p.i_zz,
        "i_xz" => p.i_xz,
        "i_wa" => p.i_wa,
        "i_wd" => p.i_wd,
        "rotor_inertia" => p.rotor_inertia,
        "viscous" => physical.viscous,
        _ => physical.coulomb,
    }
}

/// The defaults of the unidentifiable split: I_wd (when it is a dependent
/// column and not known) at half the identified I_wa, the smallest a wheel
/// allows (a thin disc), which the constraints kept the body consistent with.
fn split_defaults(
    fit: &Fit,
    known: &Known,
    defaults: &[f64; PARAMETER_COUNT],
) -> [f64; PARAMETER_COUNT] {
    let mut out = *defaults;
    if fit
        .structure
        .dependent
        .iter()
        .any(|(d, _)| *d == column::I_WD)
        && known.get("i_wd").is_none()
    {
        let standard = fit.standard(&fit.values, defaults);
        out[column::I_WD] = 0.5 * standard[column::I_WA].max(0.0);
    }
    out
}

/// The physical parameters' standard errors, by the Jacobian of the map from
/// the base values.
fn physical_sigmas(fit: &Fit, known: &Known, defaults: &[f64; PARAMETER_COUNT]) -> Vec<f64> {
    let at = |values: &[f64]| physical(&fit.standard(values, defaults), known);
    let base = at(&fit.values);
    let n = fit.values.len();
    let mut jacobian = DMatrix::<f64>::zeros(RECIPES.len(), n);
    for k in 0..n {
        let step = 1e-6 * fit.values[k].abs().max(1e-12);
        let mut shifted = fit.values.clone();
        shifted[k] += step;
        let moved = at(&shifted);
        for (i, (key, _)) in RECIPES.iter().enumerate() {
            jacobian[(i, k)] = (value_of(&moved, key) - value_of(&base, key)) / step;
        }
    }
    let covariance = &jacobian * &fit.covariance * jacobian.transpose();
    (0..RECIPES.len())
        .map(|i| covariance[(i, i)].max(0.0).sqrt())
        .collect()
}

/// Builds the report.
#[allow(clippy::too_many_arguments)]
pub(super) fn identification(
    known: &Known,
    settings: &Settings,
    fit: Fit,
    data: &Data,
    defaults: &[f64; PARAMETER_COUNT],
    gain: Option<f64>,
    validation: Option<Validation>,
    motions: &[Motion],
    noise: &[super::noise::NoiseLevels],
) -> Identification {
    let scale_fixed = gain.is_some();
    let mut messages = Vec::new();
    let base: Vec<BaseReport> = fit
        .structure
        .base
        .iter()
        .enumerate()
        .map(|(k, b)| {
            let sigma = fit.covariance[(k, k)].max(0.0).sqrt();
            let excited = !fit.not_excited.contains(b);
            BaseReport {
                column: PARAMETERS[*b].key,
                combination: combination(&fit, k),
                value: fit.values[k],
                sigma,
                excited,
                well_excited: excited && sigma < WELL_EXCITED * fit.values[k].abs(),
            }
        })
        .collect();
    for b in &fit.not_excited {
        messages.push(format!(
            "the logs do not excite `{}` ({}): its column lies within 10^-7 of the others' span; it is held at its stated default {} (drive the robot as `wip excite` says to identify it)",
            PARAMETERS[*b].key,
            PARAMETERS[*b].meaning,
            wip_sim::number::significant(defaults[*b], 4)
        ));
    }
    for (motion, path) in motions.iter().zip(&settings.logs) {
        for s in &motion.saturations {
            messages.push(format!(
                "log `{}`: {} sat at {} from t = {} s to {} s; that stretch (and the filter's reach around it) was dropped",
                path.display(),
                s.channel,
                s.value,
                s.from_s,
                s.to_s
            ));
        }
    }
    let mut scale_note = None;
    let mut physical_reports = Vec::new();
    let mut motor_report = None;
    let mut friction = FrictionReport {
        viscous: f64::NAN,
        viscous_sigma: 0.0,
        coulomb: f64::NAN,
        coulomb_sigma: 0.0,
        coulomb_rate: settings.filtering.coulomb_rate,
    };
    let mut robot_toml = None;
    if scale_fixed {
        let split = split_defaults(&fit, known, defaults);
        let identified = physical_of_fit(&fit, known, &split);
        let sigmas = physical_sigmas(&fit, known, &split);
        for (i, (key, recipe)) in RECIPES.iter().enumerate() {
            let value = value_of(&identified, key);
            let all_known = recipe.iter().all(|c| fit.structure.known[*c].is_finite());
            let dependent = recipe.iter().any(|c| {
                fit.structure.dependent.iter().any(|(d, beta)| {
                    *d == *c
                        || fit
                            .structure
                            .base
                            .iter()
                            .position(|b| b == c)
                            .is_some_and(|k| beta[k].abs() > 1e-12)
                })
            });
            let held = recipe.iter().any(|c| fit.not_excited.contains(c));
            let (status, sigma, source) = if all_known || known.get(key).is_some() {
                ("known", None, "the known file".to_string())
            } else if dependent {
                let through: Vec<String> = recipe
                    .iter()
                    .filter_map(|c| fit.structure.base.iter().position(|b| b == c))
                    .map(|k| {
                        format!(
                            "{} = {}",
                            combination(&fit, k),
                            wip_sim::number::significant(fit.values[k], 4)
                        )
                    })
                    .collect();
                (
                    "only in combination",
                    None,
                    if through.is_empty() {
                        format!(
                            "not identifiable: the stated default {}",
                            wip_sim::number::significant(value, 4)
                        )
                    } else {
                        format!("identifiable only through {}; the split uses the stated default i_wd = {}", through.join(", "), wip_sim::number::significant(split[column::I_WD], 4))
                    },
                )
            } else if held {
                (
                    "not excited",
                    None,
                    "the logs do not excite it: held at the stated default".to_string(),
                )
            } else {
                (
                    "identified",
                    Some(sigmas[i]),
                    format!(
                        "identified: ± {} (1 σ)",
                        wip_sim::number::significant(sigmas[i], 3)
                    ),
                )
            };
            physical_reports.push(PhysicalReport {
                key,
                value,
                sigma,
                status,
                well_excited: sigma.is_some_and(|s| s < WELL_EXCITED * value.abs()),
                source,
            });
        }
        let viscous_k = RECIPES
            .iter()
            .position(|(k, _)| *k == "viscous")
            .unwrap_or(0);
        let coulomb_k = RECIPES
            .iter()
            .position(|(k, _)| *k == "coulomb")
            .unwrap_or(0);
        friction.viscous = identified.viscous;
        friction.viscous_sigma = sigmas[viscous_k];
        friction.coulomb = identified.coulomb;
        friction.coulomb_sigma = sigmas[coulomb_k];
        let mut params = identified.params;
        let mut motor_line = String::new();
        if let KnownDrive::Voltage(motor) = known.drive {
            let (n, k_t, r_m) = (
                known.gear_ratio(),
                motor.torque_constant.unwrap_or(f64::NAN),
                motor.resistance.unwrap_or(f64::NAN),
            );
            let total = identified.viscous;
            let (k_e, source) = match motor.back_emf_constant {
                Some(k_e) => (k_e, "the known file".to_string()),
                None => (
                    (total * r_m / (n * n * k_t)).max(0.0),
                    "the viscous column c_v + N² k_t k_e/R_m given wholly to the back-EMF (c_v = 0): the log cannot tell them apart".to_string(),
                ),
            };
            let damping = n * n * k_t * k_e / r_m;
            friction.viscous = total - damping;
            if friction.viscous < 0.0 {
                messages.push(format!(
                    "the known back-EMF's damping N² k_t k_e/R_m = {} N m s/rad exceeds the identified viscous column {}: the known k_e, k_t or R_m is off, or the log's volts are not the motors' terminal volts",
                    wip_sim::number::significant(damping, 3),
                    wip_sim::number::significant(total, 3)
                ));
            }
            motor_line = format!(
                "\n[motor]\nresistance = {r_m}   # known\ntorque_constant = {k_t}   # known\nback_emf_constant = {}   # {}\nsupply_voltage = {}   # known\n",
                wip_sim::number::significant(k_e, 6),
                if motor.back_emf_constant.is_some() { "known".to_string() } else { "from the identified viscous column (c_v = 0)".to_string() },
                motor.supply_voltage
            );
            motor_report = Some(MotorReport {
                gain,
                viscous_total: total,
                back_emf_constant: k_e,
                back_emf_source: source,
            });
        }
        params.m_b = known.required("m_b");
        robot_toml = Some(robot_file(known, &params, &physical_reports, &motor_line));
    } else {
        let missing: Vec<&str> = match known.drive {
            KnownDrive::Voltage(m) => [
                (
                    m.resistance.is_none(),
                    "motor.resistance (an ohmmeter across the motor's terminals)",
                ),
                (
                    m.torque_constant.is_none(),
                    "motor.torque_constant (the motor's datasheet)",
                ),
            ]
            .into_iter()
            .filter(|(missing, _)| *missing)
            .map(|(_, name)| name)
            .collect(),
            KnownDrive::Torque => Vec::new(),
        };
        let note = format!(
            "the log's commands are volts and the motors' gain N k_t/R_m is unknown: every parameter below, the masses too, is identified only divided by that one common factor, and the back-EMF cannot be told from viscous friction. What stays identifiable: every ratio of two base parameters (for example i_yy_o/h_z, the pendulum's length, and the friction's time constants). The measurement that fixes the scale: {}. robot.toml is not written.",
            missing.join(" and ")
        );
        messages.push(note.clone());
        scale_note = Some(note);
    }
    if let Some(text) = &robot_toml {
        if let Err(e) = wip_sim::robot::robot_from_toml(text) {
            messages.push(format!(
                "the identified robot is not a valid robot file ({e}); robot.toml is not written"
            ));
            robot_toml = None;
        }
    }
    let fit_report: Vec<EquationFit> = (0..3)
        .map(|e| {
            let (residual, input, tau) = fit.per_equation[e];
            EquationFit {
                equation: EQUATIONS[e],
                residual_rms: residual,
                input_rms: input,
                normalized_rms: if input > 0.0 { residual / input } else { 0.0 },
                correlation_samples: tau,
            }
        })
        .collect();
    let mut curves: [Vec<(f64, f64, f64)>; 3] = [Vec::new(), Vec::new(), Vec::new()];
    for (row, (log, time)) in data.at.iter().enumerate() {
        if *log == 0 {
            for (e, curve) in curves.iter_mut().enumerate() {
                curve.push((*time, data.input[e][row], fit.predicted(data, e, row)));
            }
        }
    }
    let logs = motions
        .iter()
        .zip(&settings.logs)
        .enumerate()
        .map(|(k, (m, path))| LogReport {
            path: path.display().to_string(),
            gyro_bias: m.gyro_bias,
            gyro_bias_drift: m.gyro_bias_drift,
            accelerometer_pitch_rms: m.accelerometer_pitch_rms,
            samples_used: m.usable.iter().filter(|u| **u).count(),
            samples_dropped: m.usable.iter().filter(|u| !**u).count(),
            saturations: m.saturations.clone(),
            noise: noise[k],
        })
        .collect();
    let configuration = IdentifyConfiguration {
        known_file: settings.known.display().to_string(),
        known_text: std::fs::read_to_string(&settings.known).unwrap_or_default(),
        logs: settings
            .logs
            .iter()
            .map(|p| p.display().to_string())
            .collect(),
        validate: settings.validate.as_ref().map(|p| p.display().to_string()),
        cutoff_hz: settings.filtering.cutoff,
        coulomb_rate: settings.filtering.coulomb_rate,
        noisier_copies: data.noisier.len(),
        version: env!("CARGO_PKG_VERSION"),
    };
    Identification {
        robot: known.name.clone(),
        drive: match known.drive {
            KnownDrive::Torque => "torque",
            KnownDrive::Voltage(_) => "voltage",
        },
        scale_fixed,
        scale_note,
        base,
        physical: physical_reports,
        friction,
        motor: motor_report,
        active_constraints: fit.active_constraints.clone(),
        messages,
        fit: fit_report,
        logs,
        validation,
        configuration,
        robot_toml,
        curves,
    }
}

/// The robot file of the identified robot, each value's source beside it.
fn robot_file(
    known: &Known,
    p: &wip_dynamics::general::Params,
    reports: &[PhysicalReport],
    motor: &str,
) -> String {
    let source = |key: &str| -> String {
        reports
            .iter()
            .find(|r| r.key == key)
            .map_or_else(|| "known".to_string(), |r| r.source.clone())
    };
    let number = |v: f64| wip_sim::number::significant(v, 6);
    let mut text = format!(
        "# Identified by `wip identify` from its logs (identification.json says which and how).\n# Each value's source is beside it.\n\n[robot]\nname = {:?}\ndrive = \"{}\"\n\n[parameters]\n",
        known.name,
        match known.drive {
            KnownDrive::Torque => "torque",
            KnownDrive::Voltage(_) => "voltage",
        }
    );
    let given = |key: &str| known.get(key).map(|_| "known".to_string());
    let lines: [(&str, f64, String); 15] = [
        ("m_b", p.m_b, "known".into()),
        ("m_w", p.m_w, "known".into()),
        ("r", p.r, "known".into()),
        ("c_z", p.c_z, source("c_z")),
        ("b", p.b, "known".into()),
        ("i_xx", p.i_xx, source("i_xx")),
        ("i_yy", p.i_yy, source("i_yy")),
        ("i_zz", p.i_zz, source("i_zz")),
        ("i_wa", p.i_wa, source("i_wa")),
        ("i_wd", p.i_wd, source("i_wd")),
        (
            "g",
            p.g,
            given("g").unwrap_or_else(|| "the stated default".into()),
        ),
        ("c_x", p.c_x, source("c_x")),
        ("i_xz", p.i_xz, source("i_xz")),
        ("rotor_inertia", p.rotor_inertia, source("rotor_inertia")),
        (
            "gear_ratio",
            p.gear_ratio,
            given("gear_ratio").unwrap_or_else(|| "the stated default (direct drive)".into()),
        ),
    ];
    for (key, value, why) in lines {
        text += &format!("{key} = {}   # {why}\n", number(value));
    }
    text += motor;
    text += &format!(
        "\n[imu]\nx = {}   # known\nz = {}   # known\n",
        known.imu.0, known.imu.1
    );
    text
}

/// The prediction errors on a validation log.
pub(super) fn validate(
    fit: &Fit,
    known: &Known,
    defaults: &[f64; PARAMETER_COUNT],
    motion: &Motion,
    gain: f64,
    filtering: &Filtering,
) -> Validation {
    let mut validation = Validation {
        one_step: [None; 4],
        half_second: [None; 4],
        predictions: 0,
        diverged: 0,
        problem: None,
    };
    let split = split_defaults(fit, known, defaults);
    let identified = physical_of_fit(fit, known, &split);
    let model = match Model::new(&identified.params) {
        Ok(model) => model,
        Err(e) => {
            validation.problem = Some(format!("the identified robot is not a valid model: {e}"));
            return validation;
        }
    };
    // The identified robot as the simulator's plant: the motors' torque (or
    // their volts times the gain) and the axle friction of `wip_sim::plant`.
    let friction = wip_sim::plant::Friction {
        viscous: identified.viscous,
        coulomb: identified.coulomb,
        coulomb_rate: filtering.coulomb_rate,
    };
    let rk4 = |x: &State, u: &[f64; 2], h: f64| -> State {
        let mut derivative = |_: f64, x: &State| {
            let acting =
                Torques::new(u[0], u[1]) * gain + model.axle_rates(x).map(|w| friction.torque(w));
            model.state_derivative(x, &acting)
        };
        wip_sim::integrate::rk4_step(&mut derivative, 0.0, x, h)
    };
    let state_at = |k: usize| {
        State::from_column_slice(&[
            0.0,
            0.0,
            0.0,
            motion.pitch[k],
            motion.pitch_rate[k],
            motion.speed[k],
            motion.yaw_rate[k],
        ])
    };
    let h = motion.period;
    // From the middle of cell k to the middle of cell k + 1: half a period
    // under each cell's command.
    let step = |x: &State, k: usize| {
        rk4(
            &rk4(x, &motion.raw_command[k], 0.5 * h),
            &motion.raw_command[k + 1],
            0.5 * h,
        )
    };
    let channels = [3, 4, 5, 6];
    let usable: Vec<usize> = (0..motion.time.len())
        .filter(|k| motion.usable[*k])
        .collect();
    let spread: Vec<f64> = channels
        .iter()
        .map(|c| {
            let values: Vec<f64> = usable.iter().map(|k| state_at(*k)[*c]).collect();
            let mean = values.iter().sum::<f64>() / values.len().max(1) as f64;
            (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / values.len().max(1) as f64)
                .sqrt()
        })
        .collect();
    let mut one = [0.0; 4];
    let mut one_count = 0usize;
    for k in usable.iter().copied() {
        if k + 1 < motion.time.len() && motion.usable[k + 1] {
            let predicted = step(&state_at(k), k);
            let actual = state_at(k + 1);
            for (i, c) in channels.iter().enumerate() {
                one[i] += (predicted[*c] - actual[*c]).powi(2);
            }
            one_count += 1;
        }
    }
    let horizon = (0.5 / h).round() as usize;
    let every = ((0.1 / h).round() as usize).max(1);
    let mut half = [0.0; 4];
    let mut half_count = 0usize;
    let mut k = 0;
    while k + horizon + 1 < motion.time.len() {
        if (k..=k + horizon).all(|j| motion.usable[j]) {
            validation.predictions += 1;
            let mut x = state_at(k);
            let mut fine = true;
            for j in k..k + horizon {
                x = step(&x, j);
                if !(x[3].abs() < core::f64::consts::FRAC_PI_2) || x.iter().any(|v| !v.is_finite())
                {
                    fine = false;
                    break;
                }
            }
            if fine {
                let actual = state_at(k + horizon);
                for (i, c) in channels.iter().enumerate() {
                    half[i] += (x[*c] - actual[*c]).powi(2);
                }
                half_count += 1;
            } else {
                validation.diverged += 1;
            }
        }
        k += every;
    }
    for i in 0..4 {
        if spread[i] > 0.0 {
            if one_count > 0 {
                validation.one_step[i] = Some((one[i] / one_count as f64).sqrt() / spread[i]);
            }
            if half_count > 0 {
                validation.half_second[i] = Some((half[i] / half_count as f64).sqrt() / spread[i]);
            }
        }
    }
    validation
}

fn draw_fit(path: &Path, identification: &Identification) -> Result<(), OutputError> {
    use crate::output::figures::{panel, register_font, Curve, RUN_COLORS};
    use plotters::prelude::*;
    register_font()?;
    let fail = |e: String| OutputError {
        message: format!("cannot draw `{}`: {e}", path.display()),
    };
    let root = BitMapBackend::new(path, (1200, 1100)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let root = root
        .titled(
            &format!("{}: the reduced equations' input side, measured (S^T E u) and predicted (Y pi), first log", identification.robot),
            ("sans-serif", 22),
        )
        .map_err(|e| fail(e.to_string()))?;
    let areas = root.split_evenly((3, 1));
    let units = ["N m", "N", "N m"];
    for (e, area) in areas.iter().enumerate() {
        let curve = &identification.curves[e];
        // At most 4000 points per curve: the figure's resolution.
        let stride = (curve.len() / 4000).max(1);
        let measured: Vec<(f64, f64)> = curve
            .iter()
            .step_by(stride)
            .map(|(t, m, _)| (*t, *m))
            .collect();
        let predicted: Vec<(f64, f64)> = curve
            .iter()
            .step_by(stride)
            .map(|(t, _, p)| (*t, *p))
            .collect();
        panel(
            area,
            &format!(
                "{} equation (residual {} of the measured RMS)",
                EQUATIONS[e],
                wip_sim::number::significant(identification.fit[e].normalized_rms, 3)
            ),
            "t (s)",
            units[e],
            &[
                Curve {
                    label: "measured".into(),
                    color: RUN_COLORS[0],
                    width: 2,
                    points: measured,
                },
                Curve {
                    label: "predicted".into(),
                    color: RUN_COLORS[1],
                    width: 1,
                    points: predicted,
                },
            ],
        )?;
    }
    root.present().map_err(|e| fail(e.to_string()))
}

/// Writes identification.json, fit.png and (when the scale is fixed and the
/// robot valid) robot.toml into `dir`, atomically.
pub fn write_identification(
    dir: &Path,
    identification: &Identification,
) -> Result<Vec<PathBuf>, OutputError> {
    let mut json = serde_json::to_string_pretty(identification).map_err(|e| OutputError {
        message: format!("cannot write identification.json: {e}"),
    })?;
    json.push('\n');
    let mut files: Vec<(String, Writer<'_>)> = Vec::new();
    if let Some(text) = &identification.robot_toml {
        files.push(("robot.toml".into(), bytes_writer(text.clone().into_bytes())));
    }
    files.push((
        "fit.png".into(),
        Box::new(|path: &Path| draw_fit(path, identification)),
    ));
    files.push((
        "identification.json".into(),
        bytes_writer(json.into_bytes()),
    ));
    write_files_atomically(dir, files)
}

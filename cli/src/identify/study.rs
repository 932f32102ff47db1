//! `wip identify-study`: identification judged against the truth on random
//! robots.
//!
//! Each robot is drawn within the ranges of [`draw`] (a torque drive and a
//! geared voltage drive in turn), driven by `wip excite`'s references (the
//! LQR baseline designed on the truth follows them) with the default sensors
//! (an MPU-6050, 1024-count encoders) and the EKF, logged, identified from
//! the log alone with its known file (the masses, r, b, g, N, the IMU's
//! mount and, for volts, R_m, k_t and the supply), and compared with the
//! truth. Then the payoff: the LQR baseline designed on the truth, on the
//! identified robot and on the guess (the known file with every unknown off
//! by a uniform draw within ± 30 %) holds a speed and heading step on the
//! true robot over trials that differ in their sensors' noise.

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use wip_dynamics::general::Params;
use wip_dynamics::{ImuMount, Motor};
use wip_sim::robot::{Drive, Robot};
use wip_sim::sensor_log::LogRow;
use wip_sim::sensors::EstimatorKind;

use super::known::{Known, KnownDrive, KnownMotor};
use super::reconstruct::Filtering;
use super::{identify_rows, Settings};

/// A uniform draw in [0, 1).
fn unit(g: &mut ChaCha8Rng) -> f64 {
    (g.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

/// One robot of the study, drawn.
#[derive(Clone, Debug, Serialize)]
pub struct Drawn {
    /// Its index.
    pub index: usize,
    /// torque or voltage.
    pub drive: &'static str,
    /// Its parameters.
    #[serde(skip)]
    pub robot: Robot,
    /// Its axle friction (c_v, c_c).
    pub friction: (f64, f64),
}

/// Draws robot `index` of the study `seed`: the wheel's radius r log-uniform
/// in [0.03, 0.25] m; b in [1, 2.5] r; c_z in [1, 3] r; m_b = 35 (r/0.25)³
/// × [0.6, 1.5] kg; m_w in [0.05, 0.2] m_b; the body a uniform box 2 c_z ×
/// [1, 1.4] tall, 2b × [0.6, 0.9] wide and [0.3, 0.8] of its height deep;
/// c_x = 0 (the LQR baseline of the payoff assumes it); I_wa in [0.5, 0.9]
/// m_w r², I_wd in [0.5, 0.6] I_wa;
/// the IMU at z in [0.5, 1.5] c_z. Odd robots are geared and driven in
/// volts: N in [20, 120], N² J_r in [1, 10] I_wa, a supply in [6, 24] V, a
/// stall torque at the wheel of [2, 4] m_b g c_z, the back-EMF's time
/// constant (I_wa + N² J_r)/(N² k_t k_e/R_m) in [0.02, 0.2] s, k_e in [1,
/// 1.3] k_t (R_m follows). Friction: c_c in [0, 0.02] m_b g
/// r, c_v in [0, 0.2] c_c s/rad (the motors' back-EMF adds its own).
#[must_use]
pub fn draw(seed: u64, index: usize) -> Drawn {
    let mut g =
        ChaCha8Rng::seed_from_u64(seed ^ (index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * unit(&mut g);
    let r = (0.03_f64.ln() + (0.25_f64.ln() - 0.03_f64.ln()) * u(0.0, 1.0)).exp();
    let b = r * u(1.0, 2.5);
    let c_z = r * u(1.0, 3.0);
    let m_b = 35.0 * (r / 0.25).powi(3) * u(0.6, 1.5);
    let m_w = m_b * u(0.05, 0.2);
    let height = 2.0 * c_z * u(1.0, 1.4);
    let width = 2.0 * b * u(0.6, 0.9);
    let depth = height * u(0.3, 0.8);
    let i_wa = m_w * r * r * u(0.5, 0.9);
    let geared = index % 2 == 1;
    let gear_ratio = if geared { u(20.0, 120.0) } else { 1.0 };
    let rotor_inertia = if geared {
        i_wa * u(1.0, 10.0) / (gear_ratio * gear_ratio)
    } else {
        0.0
    };
    let params = Params {
        m_b,
        m_w,
        r,
        c_z,
        b,
        i_xx: m_b * (width * width + height * height) / 12.0,
        i_yy: m_b * (depth * depth + height * height) / 12.0,
        i_zz: m_b * (width * width + depth * depth) / 12.0,
        i_wa,
        i_wd: i_wa * u(0.5, 0.6),
        g: 9.81,
        c_x: 0.0,
        i_xz: 0.0,
        rotor_inertia,
        gear_ratio,
    };
    let imu = ImuMount {
        x: 0.0,
        z: c_z * u(0.5, 1.5),
    };
    let drive = if geared {
        // The motors through their stall torque at the wheel, the supply
        // and the back-EMF's mechanical time constant J/d.
        let supply = u(6.0, 24.0);
        let stall = m_b * 9.81 * c_z * u(2.0, 4.0);
        let inertia = i_wa + gear_ratio * gear_ratio * rotor_inertia;
        let damping = inertia / u(0.02, 0.2);
        let back_emf = damping * supply / (stall * gear_ratio);
        let torque_constant = back_emf / u(1.0, 1.3);
        let resistance = gear_ratio * torque_constant * supply / stall;
        Drive::Voltage(Motor {
            resistance,
            torque_constant,
            back_emf_constant: back_emf,
            supply_voltage: supply,
        })
    } else {
        Drive::Torque
    };
    let coulomb = m_b * 9.81 * r * u(0.0, 0.02);
    let viscous = coulomb * u(0.0, 0.2);
    Drawn {
        index,
        drive: if geared { "voltage" } else { "torque" },
        robot: Robot {
            name: format!("random robot {index}"),
            params,
            drive,
            imu,
        },
        friction: (viscous, coulomb),
    }
}

/// The known file of a drawn robot: what a builder measures.
#[must_use]
pub fn known_of(drawn: &Drawn, ideal: bool) -> Known {
    let p = &drawn.robot.params;
    let mut parameters = std::collections::BTreeMap::new();
    for (key, value) in [
        ("m_b", p.m_b),
        ("m_w", p.m_w),
        ("r", p.r),
        ("b", p.b),
        ("g", p.g),
        ("gear_ratio", p.gear_ratio),
    ] {
        parameters.insert(key.to_string(), value);
    }
    Known {
        name: drawn.robot.name.clone(),
        drive: match drawn.robot.drive {
            Drive::Torque => KnownDrive::Torque,
            Drive::Voltage(m) => KnownDrive::Voltage(KnownMotor {
                supply_voltage: m.supply_voltage,
                resistance: Some(m.resistance),
                torque_constant: Some(m.torque_constant),
                back_emf_constant: None,
            }),
        },
        parameters,
        imu: (drawn.robot.imu.x, drawn.robot.imu.z),
        counts_per_revolution: if ideal { 1_000_000 } else { 1024 },
    }
}

/// The comparison of one parameter with the truth.
#[derive(Clone, Debug, Serialize)]
pub struct Compared {
    /// The robot.
    pub robot: usize,
    /// torque or voltage.
    pub drive: &'static str,
    /// The parameter (`c_z`, `i_yy`, `i_wa`, `rotor_inertia`, or a base
    /// combination such as `i_zz_o + 2 i_wd`).
    pub parameter: String,
    /// The truth.
    pub truth: f64,
    /// The estimate.
    pub estimate: f64,
    /// Its σ.
    pub sigma: f64,
    /// (estimate − truth)/truth.
    pub relative_error: f64,
    /// σ below 5 % of the estimate.
    pub well_excited: bool,
    /// |estimate − truth| ≤ 3 σ.
    pub within_three_sigma: bool,
}

/// The error of a robot that could not be identified.
#[derive(Clone, Debug, Serialize)]
pub struct Failed {
    /// The robot.
    pub robot: usize,
    /// What went wrong.
    pub reason: String,
}

/// A robot's outcome.
pub struct Outcome {
    /// The comparisons.
    pub compared: Vec<Compared>,
    /// The identified robot's parameters, when the scale is fixed.
    pub identified: Option<Params>,
    /// Why there is no identified robot, when there is none.
    pub no_robot: Option<String>,
}

/// The excitation scenario of a robot, with its references, on the robot.
fn excitation_scenario(
    robot: &Robot,
    friction: (f64, f64),
    known: &Known,
    duration: f64,
    ideal: bool,
) -> Result<wip_sim::scenario::Scenario, String> {
    let limits = super::excite::limits(known, None);
    let rows = super::excite::references(&limits, duration);
    let references =
        wip_sim::references::References::new(format!("wip excite for {}", robot.name), &rows)?;
    let text = format!(
        "name = \"excite\"\ncontroller = \"lqr\"\nhorizon = {duration}\nsample_rate = 500.0\noutput_rate = 10.0\n[lqr]\nspeed = 0.0\nheading = 0.0\ntorque_weight = {}\n[imperfections.friction]\nviscous = {}\ncoulomb = {}\ncoulomb_rate = 0.1\n",
        torque_weight(&robot.params),
        friction.0,
        friction.1
    );
    let mut scenario =
        wip_sim::scenario::file::from_toml(&text, "excite").map_err(|e| e.to_string())?;
    scenario
        .set_robot(robot, false)
        .map_err(|e| e.to_string())?;
    let leaked: &'static wip_sim::references::References = Box::leak(Box::new(references));
    for run in &mut scenario.runs {
        run.simulation.references = Some(leaked);
        run.simulation.estimator = EstimatorKind::Ekf;
        run.simulation.log_sensors = true;
        if ideal {
            let sensors = &mut run.simulation.sensors;
            sensors.gyro_noise_density = 0.0;
            sensors.gyro_bias = [0.0; 3];
            sensors.gyro_bias_random_walk = 0.0;
            sensors.accelerometer_noise_density = 0.0;
            sensors.counts_per_revolution = 1_000_000;
        }
    }
    Ok(scenario)
}

/// The sensor log of `robot` (with the axle friction `friction`, (c_v,
/// c_c)) driven by `wip excite`'s references for `known` over `duration`
/// s, the LQR baseline following them, the default sensors (or ideal ones)
/// read by the EKF.
pub fn excitation_log(
    robot: &Robot,
    friction: (f64, f64),
    known: &Known,
    duration: f64,
    ideal: bool,
) -> Result<Vec<LogRow>, String> {
    let scenario = excitation_scenario(robot, friction, known, duration, ideal)?;
    let mut rows: Vec<LogRow> = Vec::new();
    wip_sim::run::run_observed_until(&scenario.runs[0], false, |s| rows.extend(s.log), &|| false)
        .map_err(|e| format!("the excitation run failed: {e}"))?;
    Ok(rows)
}

/// Bryson's rule for the LQR's torque weight on a robot: the largest
/// acceptable torque per wheel its body's weight at c_z, m_b g c_z / 2.
fn torque_weight(p: &Params) -> f64 {
    let largest = 0.5 * p.m_b * p.g * p.c_z;
    1.0 / (largest * largest)
}

/// Drives, logs, identifies and compares one robot.
/// With `ideal` the sensors have no noise, bias or quantization (a million
/// counts per revolution): what the method does with perfect data.
pub fn identify_robot(
    drawn: &Drawn,
    duration: f64,
    ideal: bool,
    cutoff: f64,
) -> Result<Outcome, String> {
    let known = known_of(drawn, ideal);
    let rows = excitation_log(&drawn.robot, drawn.friction, &known, duration, ideal)?;
    let settings = Settings {
        known: std::path::PathBuf::from("(drawn)"),
        logs: vec![std::path::PathBuf::from("(simulated)")],
        validate: None,
        filtering: Filtering {
            cutoff,
            coulomb_rate: 0.1,
        },
    };
    let identification =
        identify_rows(&known, &settings, &[rows], None).map_err(|e| e.to_string())?;
    let truth = &drawn.robot.params;
    let mut compared = Vec::new();
    let mut push = |parameter: String, truth: f64, estimate: f64, sigma: f64| {
        compared.push(Compared {
            robot: drawn.index,
            drive: drawn.drive,
            relative_error: (estimate - truth) / truth,
            well_excited: sigma < 0.05 * estimate.abs(),
            within_three_sigma: (estimate - truth).abs() <= 3.0 * sigma,
            parameter,
            truth,
            estimate,
            sigma,
        });
    };
    for p in &identification.physical {
        let Some(sigma) = p.sigma else { continue };
        let value = match p.key {
            "c_z" => truth.c_z,
            "i_yy" => truth.i_yy,
            "i_wa" => truth.i_wa,
            "rotor_inertia" if truth.gear_ratio != 1.0 => truth.rotor_inertia,
            "coulomb" => drawn.friction.1,
            "viscous" if matches!(drawn.robot.drive, Drive::Torque) => drawn.friction.0,
            _ => continue,
        };
        push(p.key.to_string(), value, p.value, sigma);
    }
    // The yaw inertia's base parameter: i_zz + m_b c_x² + 2 i_wd.
    if let Some(b) = identification.base.iter().find(|b| b.column == "i_zz_o") {
        let value = truth.i_zz + truth.m_b * truth.c_x * truth.c_x + 2.0 * truth.i_wd;
        push(b.combination.clone(), value, b.value, b.sigma);
    }
    let identified = identification
        .robot_toml
        .as_ref()
        .and_then(|text| wip_sim::robot::robot_from_toml(text).ok())
        .map(|r| r.params);
    let no_robot = identified
        .is_none()
        .then(|| identification.messages.join("; "));
    Ok(Outcome {
        compared,
        identified,
        no_robot,
    })
}

/// The guess: the known file's values, every unknown the truth off by a
/// uniform draw within ± 30 %.
#[must_use]
pub fn guess(drawn: &Drawn, seed: u64) -> Params {
    let mut g = ChaCha8Rng::seed_from_u64(seed ^ 0xA5A5_5A5A ^ drawn.index as u64);
    let mut off = |v: f64| v * (1.0 + 0.3 * (2.0 * unit(&mut g) - 1.0));
    let t = drawn.robot.params;
    let mut p = Params {
        c_z: off(t.c_z),
        i_xx: off(t.i_xx),
        i_yy: off(t.i_yy),
        i_zz: off(t.i_zz),
        i_wa: off(t.i_wa).min(t.m_w * t.r * t.r),
        i_wd: off(t.i_wd),
        rotor_inertia: off(t.rotor_inertia),
        c_x: 0.0,
        ..t
    };
    // Keep the guess a valid robot: a principal moment at most the sum of
    // the other two, a wheel's diameter inertia at least half its axial.
    p.i_xx = p.i_xx.min(0.99 * (p.i_yy + p.i_zz));
    p.i_wd = p.i_wd.max(0.5 * p.i_wa);
    p
}

/// The payoff on one robot: each design's success over `trials` trials
/// (the sensors' noise drawn anew per trial) and the EKF's pitch error.
#[derive(Clone, Debug, Serialize)]
pub struct Payoff {
    /// The robot.
    pub robot: usize,
    /// truth, identified, guess.
    pub design: &'static str,
    /// Trials that held the claim.
    pub successes: usize,
    /// Trials.
    pub trials: usize,
    /// The EKF's pitch error, RMS, degrees (one run, the study's seed).
    pub ekf_pitch_error_rms_deg: Option<f64>,
}

/// The payoff runs of a robot: the LQR baseline designed on `design` holds
/// a step to half the excitation's speed and a heading of 0.5 rad from a
/// lean of 0.05 rad, judged from 15 s on (speed within 0.05 m/s or a tenth
/// of the target, heading within 0.02 rad).
pub fn payoff(
    drawn: &Drawn,
    designs: &[(&'static str, Params)],
    trials: usize,
    seed: u64,
) -> Result<Vec<Payoff>, String> {
    use crate::robustness::shards::Shard;
    use crate::robustness::study::Study;
    let known = known_of(drawn, false);
    let speed = 0.5 * super::excite::limits(&known, None).speed;
    let text = format!(
        "name = \"payoff\"\ncontroller = \"lqr\"\nhorizon = 20.0\nsample_rate = 500.0\noutput_rate = 10.0\n[initial]\nalpha = 0.05\n[lqr]\nspeed = {speed}\nheading = 0.5\ntorque_weight = {}\n[claim]\nfrom = 15.0\nspeed_band = {}\nheading_band = 0.02\n[imperfections.friction]\nviscous = {}\ncoulomb = {}\ncoulomb_rate = 0.1\n",
        torque_weight(&drawn.robot.params),
        (0.1 * speed).max(0.05),
        drawn.friction.0,
        drawn.friction.1
    );
    let mut out = Vec::new();
    for (name, design) in designs {
        let mut scenario =
            wip_sim::scenario::file::from_toml(&text, "payoff").map_err(|e| e.to_string())?;
        scenario
            .set_robot(&drawn.robot, false)
            .map_err(|e| e.to_string())?;
        // The LQR baseline linearizes about straight motion upright, which
        // needs c_x = 0: every design has it so (the truth's is 0).
        let design = Params {
            c_x: 0.0,
            i_xz: 0.0,
            ..*design
        };
        for run in &mut scenario.runs {
            run.simulation.design = Some(design);
            run.simulation.estimator = EstimatorKind::Ekf;
        }
        let ekf = wip_sim::run::run_observed_until(&scenario.runs[0], false, |_| {}, &|| false)
            .ok()
            .and_then(|r| r.metrics.estimation.map(|e| e.pitch_error_rms_deg));
        let study = Study {
            scenario,
            trials,
            seed: seed ^ drawn.index as u64,
            levels: vec![0.0],
            overlay: wip_sim::scenario::Overlay::default(),
            initial_spread: [0.0; 7],
        };
        let rows = study
            .run(
                Shard::ALL,
                1,
                crate::robustness::Progress {
                    tick: &|| {},
                    stop: &|| false,
                },
            )
            .map_err(|e| e.to_string())?
            .unwrap_or_default();
        out.push(Payoff {
            robot: drawn.index,
            design: name,
            successes: rows.iter().filter(|r| r.success).count(),
            trials: rows.len(),
            ekf_pitch_error_rms_deg: ekf,
        });
    }
    Ok(out)
}

/// The summary of one parameter over the study's robots.
#[derive(Clone, Debug, Serialize)]
pub struct ParameterSummary {
    /// torque or voltage.
    pub drive: &'static str,
    /// The parameter.
    pub parameter: String,
    /// Robots where it was identified.
    pub identified: usize,
    /// Of them, well excited (σ < 5 %).
    pub well_excited: usize,
    /// Median |relative error| of the well-excited ones.
    pub median_error: Option<f64>,
    /// Worst |relative error| of the well-excited ones.
    pub worst_error: Option<f64>,
    /// Fraction of the well-excited ones with the truth within ± 3 σ.
    pub coverage_three_sigma: Option<f64>,
}

/// The payoff of one design over the study's robots.
#[derive(Clone, Debug, Serialize)]
pub struct PayoffSummary {
    /// truth, identified, guess.
    pub design: &'static str,
    /// Successes over every trial of every robot.
    pub successes: usize,
    /// Trials.
    pub trials: usize,
    /// The Wilson 95 % interval of the success rate.
    pub wilson: (f64, f64),
    /// The median EKF pitch error, RMS, degrees.
    pub median_ekf_pitch_error_deg: Option<f64>,
    /// On the robots where the guess fails a trial or more: successes and trials.
    pub where_guess_fails: (usize, usize),
}

fn median(mut values: Vec<f64>) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    Some(if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    })
}

/// The parameters' summaries, per drive and parameter.
#[must_use]
pub fn summarize(compared: &[Compared]) -> Vec<ParameterSummary> {
    let mut keys: Vec<(&'static str, String)> = compared
        .iter()
        .map(|c| (c.drive, c.parameter.clone()))
        .collect();
    keys.sort();
    keys.dedup();
    keys.into_iter()
        .map(|(drive, parameter)| {
            let all: Vec<&Compared> = compared
                .iter()
                .filter(|c| c.drive == drive && c.parameter == parameter)
                .collect();
            let good: Vec<&&Compared> = all.iter().filter(|c| c.well_excited).collect();
            let errors: Vec<f64> = good.iter().map(|c| c.relative_error.abs()).collect();
            ParameterSummary {
                drive,
                parameter,
                identified: all.len(),
                well_excited: good.len(),
                median_error: median(errors.clone()),
                worst_error: errors.iter().copied().reduce(f64::max),
                coverage_three_sigma: (!good.is_empty()).then(|| {
                    good.iter().filter(|c| c.within_three_sigma).count() as f64 / good.len() as f64
                }),
            }
        })
        .collect()
}

/// The designs' payoff summaries.
#[must_use]
pub fn summarize_payoff(payoffs: &[Payoff]) -> Vec<PayoffSummary> {
    let guess_fails: Vec<usize> = payoffs
        .iter()
        .filter(|p| p.design == "guess" && p.successes < p.trials)
        .map(|p| p.robot)
        .collect();
    ["truth", "identified", "guess"]
        .into_iter()
        .map(|design| {
            let of: Vec<&Payoff> = payoffs.iter().filter(|p| p.design == design).collect();
            let successes = of.iter().map(|p| p.successes).sum();
            let trials = of.iter().map(|p| p.trials).sum();
            let failing: Vec<&&Payoff> = of
                .iter()
                .filter(|p| guess_fails.contains(&p.robot))
                .collect();
            PayoffSummary {
                design,
                successes,
                trials,
                wilson: crate::statistics::wilson_interval(successes, trials),
                median_ekf_pitch_error_deg: median(
                    of.iter()
                        .filter_map(|p| p.ekf_pitch_error_rms_deg)
                        .collect(),
                ),
                where_guess_fails: (
                    failing.iter().map(|p| p.successes).sum(),
                    failing.iter().map(|p| p.trials).sum(),
                ),
            }
        })
        .collect()
}

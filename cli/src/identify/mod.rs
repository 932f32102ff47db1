//! `wip identify`: a robot's parameters from its own sensor logs.
//!
//! The known file ([`known`]) gives what a builder measures; each log
//! ([`wip_sim::sensor_log`]) is reconstructed into the motion
//! ([`reconstruct`]); the emitted regressor, in momentum form, turns the
//! motion into rows of `Y π = Sᵀ E u` that need no acceleration, solved in
//! the base parameters of the known set by weighted least squares with
//! physical consistency by constraint ([`regression`]), in two passes (the
//! second corrects the accelerometer's sampling at the commands' jumps with
//! the first's model), the sensors' noise's bias compensated by
//! simulation–extrapolation on noisier copies of the logs ([`noise`]). The
//! outputs: a complete robot file with each identified value's ± σ,
//! `identification.json` (every base and physical parameter, the friction,
//! the biases, the noise, the fit per equation, the configuration),
//! `fit.png`, and with `--validate` the prediction errors on a log the fit
//! never saw.

pub mod excite;
pub mod known;
pub mod noise;
pub mod reconstruct;
pub mod regression;
mod report;
pub mod study;

use std::path::PathBuf;

use wip_dynamics::general::Params;
use wip_dynamics::regressor::{column, PARAMETER_COUNT};

use known::{Known, KnownDrive};
use reconstruct::{Filtering, Motion};
use regression::{Constraint, Fit, Structure};
pub use report::{write_identification, Identification, Validation, CHANNELS};

/// Why identification stopped.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum IdentifyError {
    /// A bad input: a file, a flag, a log; nothing was written.
    Input(String),
}

impl std::fmt::Display for IdentifyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            IdentifyError::Input(message) => f.write_str(message),
        }
    }
}

/// The settings of one identification.
#[derive(Clone, Debug)]
pub struct Settings {
    /// The known file.
    pub known: PathBuf,
    /// The logs fitted.
    pub logs: Vec<PathBuf>,
    /// A log for validation only.
    pub validate: Option<PathBuf>,
    /// The reconstruction's filter and friction model.
    pub filtering: Filtering,
}

/// The regressor's parameters: the known geometry (the regressor uses r, b,
/// g and N only; the other fields are placeholders it never reads).
#[must_use]
pub fn geometry(known: &Known) -> Params {
    let mut p = Params::table_i();
    p.r = known.required("r");
    p.b = known.required("b");
    p.g = known.g();
    p.gear_ratio = known.gear_ratio();
    p.m_b = known.required("m_b");
    p.m_w = known.required("m_w");
    p
}

/// The robot that stands in for what the logs cannot tell: the known
/// file's values, and for the rest the stated defaults: the centre of mass
/// on the body's centre line (c_x = 0), no product of inertia, a wheel a
/// solid disc (I_wa = ½ m_w r², I_wd = I_wa/2), no rotor, and a body a
/// uniform box 4r tall and 2b wide with c_z = 2r.
#[must_use]
pub fn prior(known: &Known) -> Params {
    let m = known.required("m_b");
    let (r, b) = (known.required("r"), known.required("b"));
    let height = 4.0 * r;
    let width = 2.0 * b;
    let depth = width.min(height);
    let value = |key: &str, default: f64| known.get(key).unwrap_or(default);
    let i_wa = value("i_wa", 0.5 * known.required("m_w") * r * r);
    Params {
        m_b: m,
        m_w: known.required("m_w"),
        r,
        c_z: value("c_z", 2.0 * r),
        b,
        i_xx: value("i_xx", m * (width * width + height * height) / 12.0),
        i_yy: value("i_yy", m * (depth * depth + height * height) / 12.0),
        i_zz: value("i_zz", m * (width * width + depth * depth) / 12.0),
        i_wa,
        i_wd: value("i_wd", 0.5 * i_wa),
        g: known.g(),
        c_x: value("c_x", 0.0),
        i_xz: value("i_xz", 0.0),
        rotor_inertia: value("rotor_inertia", 0.0),
        gear_ratio: known.gear_ratio(),
    }
}

/// The known standard parameters: each whose physical parameters the known
/// file gives. With a voltage drive whose gain is unknown nothing is known
/// (every parameter, the masses too, is divided by the gain).
fn known_standard(known: &Known, scaled: bool) -> [f64; PARAMETER_COUNT] {
    let mut out = [f64::NAN; PARAMETER_COUNT];
    if scaled {
        return out;
    }
    let m = known.required("m_b");
    let g = |k: &str| known.get(k);
    out[column::M_B] = m;
    out[column::M_W] = known.required("m_w");
    if let Some(c_z) = g("c_z") {
        out[column::H_Z] = m * c_z;
    }
    if let Some(c_x) = g("c_x") {
        out[column::H_X] = m * c_x;
    }
    if let (Some(i_yy), Some(c_x), Some(c_z)) = (g("i_yy"), g("c_x"), g("c_z")) {
        out[column::I_YY_O] = i_yy + m * (c_x * c_x + c_z * c_z);
    }
    if let (Some(i_xx), Some(c_z)) = (g("i_xx"), g("c_z")) {
        out[column::I_XX_O] = i_xx + m * c_z * c_z;
    }
    if let (Some(i_zz), Some(c_x)) = (g("i_zz"), g("c_x")) {
        out[column::I_ZZ_O] = i_zz + m * c_x * c_x;
    }
    if let (Some(i_xz), Some(c_x), Some(c_z)) = (g("i_xz"), g("c_x"), g("c_z")) {
        out[column::I_XZ_O] = i_xz + m * c_x * c_z;
    }
    // A direct drive's rotor turns with its wheel: its inertia adds to I_wa
    // and cannot be told from it (the columns are equal at N = 1).
    if known.gear_ratio() == 1.0 {
        out[column::ROTOR_INERTIA] = g("rotor_inertia").unwrap_or(0.0);
    }
    for (key, index) in [
        ("i_wa", column::I_WA),
        ("i_wd", column::I_WD),
        ("rotor_inertia", column::ROTOR_INERTIA),
    ] {
        if let Some(v) = g(key) {
            out[index] = v;
        }
    }
    out
}

/// The physical parameters of standard ones (the masses known).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Physical {
    /// The robot's parameters.
    pub params: Params,
    /// c_v, N m s/rad.
    pub viscous: f64,
    /// c_c, N m.
    pub coulomb: f64,
}

/// The physical parameters of a full standard vector (masses known).
#[must_use]
pub fn physical(standard: &[f64; PARAMETER_COUNT], known: &Known) -> Physical {
    let m = standard[column::M_B];
    let (hx, hz) = (standard[column::H_X], standard[column::H_Z]);
    let mut params = geometry(known);
    params.m_b = m;
    params.m_w = standard[column::M_W];
    params.c_z = hz / m;
    params.c_x = hx / m;
    params.i_yy = standard[column::I_YY_O] - (hx * hx + hz * hz) / m;
    params.i_xx = standard[column::I_XX_O] - hz * hz / m;
    params.i_zz = standard[column::I_ZZ_O] - hx * hx / m;
    params.i_xz = standard[column::I_XZ_O] - hx * hz / m;
    params.i_wa = standard[column::I_WA];
    params.i_wd = standard[column::I_WD];
    params.rotor_inertia = standard[column::ROTOR_INERTIA];
    Physical {
        params,
        viscous: standard[column::VISCOUS],
        coulomb: standard[column::COULOMB],
    }
}

/// The standard parameters of the prior robot, with no friction.
fn prior_standard(known: &Known) -> [f64; PARAMETER_COUNT] {
    let p = prior(known);
    let v = wip_dynamics::regressor::standard_parameters(&p, 0.0, 0.0);
    let mut out = [0.0; PARAMETER_COUNT];
    out.copy_from_slice(v.as_slice());
    out
}

/// A function of the standard parameters.
type StandardFunction = Box<dyn Fn(&[f64; PARAMETER_COUNT]) -> f64>;

/// The physical consistency constraints on the base values of `structure`
/// (the masses known): I_yy ≥ 0; the body's I_xx + 2 I_wd and I_zz + 2 I_wd
/// ≥ 0 with I_wd at its smallest, I_wa/2 (a thin disc; the wheel's own
/// triangle inequality); the triangle inequalities of the body's inertia;
/// I_xz² ≤ I_xx I_zz (a positive inertia tensor); 0.1 m_w r² ≤ I_wa ≤ m_w r²
/// (a wheel's mass between its hub and its rim); J_r ≥ 0; c_v, c_c ≥ 0. A constraint on parameters that are all
/// known or held is left out (nothing could move to meet it).
fn constraints(known: &Known) -> impl Fn(&Structure) -> Vec<Constraint> {
    let known = known.clone();
    move |structure: &Structure| {
        let mut out: Vec<Constraint> = Vec::new();
        // The dependent parameters at zero: their share stays in the base
        // values (I_xx_O + 2 I_wd …), which is what is constrained.
        let structure_for = structure.clone();
        let standard =
            move |values: &[f64]| structure_for.standard(values, &[0.0; PARAMETER_COUNT]);
        let m = known.required("m_b");
        let rim = known.required("m_w") * known.required("r").powi(2);
        // The body's moments with I_wd split off at its smallest, half of
        // I_wa (a thin disc), when the known file does not give it: the
        // split that leaves the body the most room.
        let wheel_diameter = known.get("i_wd");
        let moments = move |s: &[f64; PARAMETER_COUNT]| {
            let (hx, hz) = (s[column::H_X], s[column::H_Z]);
            let split = 2.0 * wheel_diameter.unwrap_or(0.5 * s[column::I_WA]);
            let yy = s[column::I_YY_O] - (hx * hx + hz * hz) / m;
            let xx = s[column::I_XX_O] - hz * hz / m - split;
            let zz = s[column::I_ZZ_O] - hx * hx / m - split;
            (xx, yy, zz)
        };
        let mut add = |name: &str, involved: &[usize], f: StandardFunction| {
            if involved.iter().any(|c| structure.base.contains(c)) {
                let standard = standard.clone();
                out.push(Constraint {
                    name: name.to_string(),
                    value: Box::new(move |values: &[f64]| f(&standard(values))),
                });
            }
        };
        use column::*;
        add(
            "i_yy >= 0",
            &[I_YY_O, H_X, H_Z],
            Box::new(move |s| moments(s).1),
        );
        add(
            "i_xx >= 0 (i_wd = i_wa/2)",
            &[I_XX_O, H_Z, I_WA],
            Box::new(move |s| moments(s).0),
        );
        add(
            "i_zz >= 0 (i_wd = i_wa/2)",
            &[I_ZZ_O, H_X, I_WA],
            Box::new(move |s| moments(s).2),
        );
        add(
            "i_xx + i_yy >= i_zz",
            &[I_XX_O, I_ZZ_O, I_YY_O],
            Box::new(move |s| {
                let (x, y, z) = moments(s);
                x + y - z
            }),
        );
        add(
            "i_yy + i_zz >= i_xx",
            &[I_XX_O, I_ZZ_O, I_YY_O],
            Box::new(move |s| {
                let (x, y, z) = moments(s);
                y + z - x
            }),
        );
        add(
            "i_xx + i_zz >= i_yy",
            &[I_XX_O, I_ZZ_O, I_YY_O],
            Box::new(move |s| {
                let (x, y, z) = moments(s);
                x + z - y
            }),
        );
        add(
            "i_wa >= 0.1 m_w r^2",
            &[I_WA],
            Box::new(move |s| s[I_WA] - 0.1 * rim),
        );
        add(
            "i_xz^2 <= i_xx i_zz",
            &[I_XZ_O, I_XX_O, I_ZZ_O, H_X, H_Z, I_WA],
            Box::new(move |s| {
                let (x, _, z) = moments(s);
                let xz = s[I_XZ_O] - s[H_X] * s[H_Z] / m;
                x * z - xz * xz
            }),
        );
        add("i_wa <= m_w r^2", &[I_WA], Box::new(move |s| rim - s[I_WA]));
        add(
            "rotor_inertia >= 0",
            &[ROTOR_INERTIA],
            Box::new(|s| s[ROTOR_INERTIA]),
        );
        add(
            "viscous friction >= 0",
            &[VISCOUS],
            Box::new(|s| s[VISCOUS]),
        );
        add(
            "coulomb friction >= 0",
            &[COULOMB],
            Box::new(|s| s[COULOMB]),
        );
        out
    }
}

/// The motors' gain N k_t/R_m of a voltage drive, when both are known; 1 for
/// a torque drive.
fn drive_gain(known: &Known) -> Option<f64> {
    match known.drive {
        KnownDrive::Torque => Some(1.0),
        KnownDrive::Voltage(motor) => motor.gain(known.gear_ratio()),
    }
}

/// Runs the identification: every input checked and the fit made; nothing
/// is written here.
pub fn identify(settings: &Settings) -> Result<Identification, IdentifyError> {
    let known =
        known::known_from_file(&settings.known).map_err(|e| IdentifyError::Input(e.to_string()))?;
    let read = |path: &PathBuf| -> Result<Vec<wip_sim::sensor_log::LogRow>, IdentifyError> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            IdentifyError::Input(format!("cannot read the log `{}`: {e}", path.display()))
        })?;
        wip_sim::sensor_log::parse(&text)
            .map_err(|e| IdentifyError::Input(format!("log `{}`: {e}", path.display())))
    };
    let logs = settings
        .logs
        .iter()
        .map(read)
        .collect::<Result<Vec<_>, _>>()?;
    let validation = settings.validate.as_ref().map(read).transpose()?;
    identify_rows(&known, settings, &logs, validation.as_deref())
}

/// How many copies of the logs with as much noise again the noise's bias
/// is measured on ([`noise`]): each adds its own random error to the
/// compensation, a quarter of the estimate's variance at four.
pub const NOISIER_COPIES: usize = 4;

/// [`identify`] on logs already read: `logs` in the order of
/// `settings.logs`, `validation` the rows of `settings.validate`.
pub fn identify_rows(
    known: &Known,
    settings: &Settings,
    logs: &[Vec<wip_sim::sensor_log::LogRow>],
    validation: Option<&[wip_sim::sensor_log::LogRow]>,
) -> Result<Identification, IdentifyError> {
    let known = known.clone();
    let f = &settings.filtering;
    if !(f.cutoff.is_finite() && f.cutoff > 0.0) {
        return Err(IdentifyError::Input(format!(
            "--cutoff {}: accepted a finite frequency > 0 Hz",
            f.cutoff
        )));
    }
    if !(f.coulomb_rate.is_finite() && f.coulomb_rate > 0.0) {
        return Err(IdentifyError::Input(format!(
            "--coulomb-rate {}: accepted a finite rate > 0 rad/s",
            f.coulomb_rate
        )));
    }
    let name = |k: usize| {
        settings
            .logs
            .get(k)
            .map_or_else(|| format!("log {}", k + 1), |p| p.display().to_string())
    };
    let motions: Vec<Motion> = logs
        .iter()
        .enumerate()
        .map(|(k, rows)| reconstruct::reconstruct(rows, &known, f, &geometry(&known), &name(k)))
        .collect::<Result<_, _>>()?;
    let validation_motion = validation
        .map(|rows| reconstruct::reconstruct(rows, &known, f, &geometry(&known), "validation"))
        .transpose()?;
    // A log that moves less than its sensors' noise excites nothing.
    for (k, motion) in motions.iter().enumerate() {
        let spread = |x: &[f64]| {
            let mean = x.iter().sum::<f64>() / x.len() as f64;
            (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
        };
        let (pitch_rate, speed) = (spread(&motion.pitch_rate), spread(&motion.speed));
        let command = spread(
            &motion
                .command
                .iter()
                .map(|c| c[0] + c[1])
                .collect::<Vec<_>>(),
        );
        if pitch_rate < 1e-3 && speed < 1e-3 || command == 0.0 {
            return Err(IdentifyError::Input(format!(
                "log `{}` excites nothing: the pitch rate varies by {} rad/s, the speed by {} m/s and the command by {} (RMS about their means); drive the robot (`wip excite` writes references that excite every base parameter)",
                name(k),
                wip_sim::number::significant(pitch_rate, 3),
                wip_sim::number::significant(speed, 3),
                wip_sim::number::significant(command, 3)
            )));
        }
    }
    // The logs again with as much noise once more, for the noise's bias; a
    // copy whose reconstruction fails (its noise pushing a check over) is
    // left out.
    let noise: Vec<noise::NoiseLevels> = logs.iter().map(|rows| noise::estimate(rows)).collect();
    let copy_of = |copy: usize| -> Option<Vec<Motion>> {
        logs.iter()
            .enumerate()
            .map(|(k, rows)| {
                let seed = 0x5EED_0000 + 1000 * copy as u64 + k as u64;
                let noisy = noise::perturbed(rows, &noise[k], seed);
                reconstruct::reconstruct(&noisy, &known, f, &geometry(&known), &name(k))
            })
            .collect::<Result<Vec<_>, _>>()
            .ok()
    };
    // The copies are independent: each on a thread of its own.
    let noisier_motions: Vec<Vec<Motion>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..NOISIER_COPIES)
            .map(|copy| scope.spawn(move || copy_of(copy)))
            .collect();
        handles
            .into_iter()
            .filter_map(|h| h.join().ok().flatten())
            .collect()
    });
    let gain = drive_gain(&known);
    let scaled = gain.is_none();
    let params = geometry(&known);
    let structure = regression::structure(&params, known_standard(&known, scaled));
    let build = |estimate: Option<&[f64; PARAMETER_COUNT]>| {
        let mut data = regression::data(&params, &motions, gain.unwrap_or(1.0), estimate);
        data.noisier = std::thread::scope(|scope| {
            let handles: Vec<_> = noisier_motions
                .iter()
                .map(|m| {
                    let params = &params;
                    scope.spawn(move || regression::data(params, m, gain.unwrap_or(1.0), estimate))
                })
                .collect();
            handles
                .into_iter()
                .filter_map(|h| h.join().ok())
                .collect::<Vec<_>>()
        });
        data.noisier.retain(|d| d.at == data.at);
        data
    };
    let defaults = prior_standard(&known);
    let consistency = constraints(&known);
    let solve = |data: &regression::Data| {
        if scaled {
            regression::solve(data, structure.clone(), &defaults, &|_| Vec::new())
        } else {
            regression::solve(data, structure.clone(), &defaults, &consistency)
        }
    };
    // Two passes: the second with the accelerometer's jumps at the
    // commands' changes taken from the first's estimate.
    let first = solve(&build(None))?;
    let data = build(Some(&first.standard(&first.values, &defaults)));
    let fit = solve(&data)?;
    if fit
        .structure
        .base
        .iter()
        .all(|b| fit.not_excited.contains(b))
    {
        return Err(IdentifyError::Input(
            "the logs excite no base parameter: every column is within 10^-7 of the others' span"
                .into(),
        ));
    }
    let validation = match (&validation_motion, scaled) {
        (Some(motion), false) => Some(report::validate(
            &fit,
            &known,
            &defaults,
            motion,
            gain.unwrap_or(1.0),
            f,
        )),
        _ => None,
    };
    Ok(report::identification(
        &known, settings, fit, &data, &defaults, gain, validation, &motions, &noise,
    ))
}

/// The fit's base values as the physical robot (masses known), with the
/// dependent and held parameters at `defaults`.
#[must_use]
pub fn physical_of_fit(fit: &Fit, known: &Known, defaults: &[f64; PARAMETER_COUNT]) -> Physical {
    physical(&fit.standard(&fit.values, defaults), known)
}

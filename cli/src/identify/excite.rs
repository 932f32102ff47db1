//! `wip excite`: speed and yaw-rate references that excite every base
//! parameter within the robot's limits, as a CSV a firmware can follow and a
//! scenario the simulator runs (the LQR baseline tracking them).
//!
//! What excites what, in the reduced equations' columns:
//! - the speed's changes need the body to lean (α ≈ v̇/g): the pitch's
//!   gravity term excites h_z (and c_z), its acceleration I_yy + m_b c_z²,
//!   the wheels' acceleration I_wa and the rotors' J_r (through the relative
//!   rate φ̇ − α̇, which the lean makes differ from the wheels' own);
//! - a speed that crosses zero and holds several levels separates Coulomb
//!   friction (a step at each reversal) from viscous (proportional);
//! - the yaw rate's changes excite the yaw inertia (I_zz + m_b c_x² + 2 I_wd
//!   and the wheels' b²/r² share), turning while leaning the product I_xz and
//!   the roll inertia (I_xx + 2 I_wd, through sin² α: weakly, it stays the
//!   least excited), and turning at speed the centripetal coupling;
//! - the balance point itself (the constant term g h_x) is always seen.
//!
//! Each reference is a sum of sines at incommensurate frequencies with
//! Schroeder's phases (a low crest factor), faded in and out over 3 s so the
//! robot starts and ends at rest, scaled to the lower of the speed and
//! acceleration limits. A log that does not excite a base parameter gets a
//! named message from `wip identify`, never a silent number.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::known::{known_from_file, Known, KnownDrive};
use crate::output::{bytes_writer, write_files_atomically, Writer};

/// The speed reference's frequencies, Hz.
pub const SPEED_FREQUENCIES: [f64; 7] = [0.053, 0.11, 0.23, 0.37, 0.61, 0.97, 1.49];
/// The yaw rate reference's frequencies, Hz.
pub const YAW_FREQUENCIES: [f64; 6] = [0.071, 0.17, 0.31, 0.53, 0.83, 1.31];
/// The references' rate, Hz.
pub const RATE: f64 = 100.0;
/// The fade in and out, s.
pub const FADE: f64 = 3.0;
/// The lean that the largest acceleration needs, rad (8°).
pub const LEAN: f64 = 0.14;

/// The limits the references keep.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Limits {
    /// The largest speed, m/s.
    pub speed: f64,
    /// The largest heading acceleration, m/s².
    pub acceleration: f64,
    /// The largest yaw rate, rad/s.
    pub yaw_rate: f64,
    /// The largest yaw acceleration, rad/s².
    pub yaw_acceleration: f64,
}

/// The limits for a robot: the speed at most 1 m/s, and for a voltage drive
/// at most 30 % of the motors' no-load speed at the supply (when k_e is
/// known); the acceleration g tan(8°); the yaw rate at most 1.5 rad/s and
/// what keeps the centripetal acceleration v θ̇ below 1 m/s² at full speed.
#[must_use]
pub fn limits(known: &Known, max_speed: Option<f64>) -> Limits {
    let mut speed = max_speed.unwrap_or(1.0);
    if max_speed.is_none() {
        if let KnownDrive::Voltage(motor) = known.drive {
            if let Some(k_e) = motor.back_emf_constant {
                let no_load =
                    motor.supply_voltage / (known.gear_ratio().abs() * k_e) * known.required("r");
                speed = speed.min(0.3 * no_load);
            }
        }
    }
    Limits {
        speed,
        acceleration: known.g() * LEAN.tan(),
        yaw_rate: 1.5_f64.min(1.0 / speed),
        yaw_acceleration: 3.0,
    }
}

/// A multisine with Schroeder's phases at `frequencies`, faded over
/// [`FADE`] at both ends, sampled at `times`; scaled so that its largest
/// value is at most `peak` and its largest rate at most `rate`.
fn multisine(frequencies: &[f64], times: &[f64], duration: f64, peak: f64, rate: f64) -> Vec<f64> {
    let n = frequencies.len() as f64;
    let fade = |t: f64| {
        let edge = (t / FADE).min((duration - t) / FADE).clamp(0.0, 1.0);
        0.5 - 0.5 * (core::f64::consts::PI * edge).cos()
    };
    let raw = |t: f64| -> f64 {
        frequencies
            .iter()
            .enumerate()
            .map(|(i, f)| {
                let phase = -core::f64::consts::PI * (i as f64) * (i as f64 + 1.0) / n;
                (core::f64::consts::TAU * f * t + phase).sin()
            })
            .sum::<f64>()
            * fade(t)
    };
    let values: Vec<f64> = times.iter().map(|t| raw(*t)).collect();
    let largest = values
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()))
        .max(1e-12);
    let step = times.get(1).map_or(1.0, |t| t - times[0]);
    let fastest = values
        .windows(2)
        .map(|w| ((w[1] - w[0]) / step).abs())
        .fold(0.0_f64, f64::max)
        .max(1e-12);
    let scale = (peak / largest).min(rate / fastest);
    values.into_iter().map(|v| v * scale).collect()
}

/// The references: (t, speed, yaw rate) rows at [`RATE`].
#[must_use]
pub fn references(limits: &Limits, duration: f64) -> Vec<(f64, f64, f64)> {
    let count = (duration * RATE).round() as usize + 1;
    let times: Vec<f64> = (0..count).map(|k| k as f64 / RATE).collect();
    let speed = multisine(
        &SPEED_FREQUENCIES,
        &times,
        duration,
        limits.speed,
        limits.acceleration,
    );
    let yaw = multisine(
        &YAW_FREQUENCIES,
        &times,
        duration,
        limits.yaw_rate,
        limits.yaw_acceleration,
    );
    times
        .iter()
        .zip(speed.iter().zip(&yaw))
        .map(|(t, (v, w))| (*t, *v, *w))
        .collect()
}

#[derive(Serialize)]
struct Excitation<'a> {
    robot: &'a str,
    duration_s: f64,
    limits: Limits,
    speed_frequencies_hz: &'a [f64],
    yaw_rate_frequencies_hz: &'a [f64],
    largest_speed: f64,
    largest_yaw_rate: f64,
    excites: Vec<(&'static str, &'static str)>,
    known_file: String,
    version: &'static str,
}

/// Writes `references.csv`, `excite.toml` (a scenario: the LQR baseline
/// following them) and `excitation.json` into `out`.
pub fn excite(
    known_path: &Path,
    out: &Path,
    duration: f64,
    max_speed: Option<f64>,
) -> Result<Vec<PathBuf>, String> {
    if !(10.0..=3600.0).contains(&duration) {
        return Err(format!("--duration {duration}: accepted from 10 to 3600 s"));
    }
    if let Some(speed) = max_speed {
        if !(speed > 0.0 && speed <= 20.0) {
            return Err(format!("--max-speed {speed}: accepted in (0, 20] m/s"));
        }
    }
    let known = known_from_file(known_path).map_err(|e| e.to_string())?;
    let limits = limits(&known, max_speed);
    let rows = references(&limits, duration);
    let mut csv = String::from(wip_sim::references::HEADER);
    csv.push('\n');
    for (t, v, w) in &rows {
        let _ = writeln!(csv, "{t},{v},{w}");
    }
    let scenario = format!(
        "# Written by `wip excite` for {:?}: the LQR baseline follows the speed\n# and yaw-rate references of references.csv for {duration} s. Run it on the\n# robot with its sensors and log them:\n#   wip simulate excite.toml --robot ROBOT.toml --estimator ekf --log --out LOGS\n\nname = \"excite\"\ncontroller = \"lqr\"\nhorizon = {duration}\nsample_rate = 500.0\noutput_rate = 100.0\nreferences = \"references.csv\"\n\n[lqr]\nspeed = 0.0\nheading = 0.0\n\n[claim]\nfrom = {}\nspeed_band = {}\nheading_band = 3.15\n",
        known.name,
        duration - 1.0,
        limits.speed.max(0.05),
    );
    let excitation = Excitation {
        robot: &known.name,
        duration_s: duration,
        limits,
        speed_frequencies_hz: &SPEED_FREQUENCIES,
        yaw_rate_frequencies_hz: &YAW_FREQUENCIES,
        largest_speed: rows.iter().map(|r| r.1.abs()).fold(0.0, f64::max),
        largest_yaw_rate: rows.iter().map(|r| r.2.abs()).fold(0.0, f64::max),
        excites: vec![
            ("h_z (c_z)", "the lean that each speed change needs: the pitch's gravity term"),
            ("i_yy_o", "the pitch's accelerations as the lean changes"),
            ("i_wa", "the wheels' accelerations"),
            ("rotor_inertia", "the wheels' rate relative to the body, which the lean makes differ from the wheels' own"),
            ("viscous", "several speeds, both ways"),
            ("coulomb", "the speed's reversals"),
            ("i_zz_o + 2 i_wd", "the yaw rate's changes"),
            ("i_xz_o", "turning while leaning"),
            ("i_xx_o + 2 i_wd", "turning while leaning, through sin² α: the least excited"),
            ("h_x (c_x)", "the balance point, always"),
        ],
        known_file: known_path.display().to_string(),
        version: env!("CARGO_PKG_VERSION"),
    };
    let mut json = serde_json::to_string_pretty(&excitation).map_err(|e| e.to_string())?;
    json.push('\n');
    crate::output::check_writable(out).map_err(|e| e.to_string())?;
    let files: Vec<(String, Writer<'_>)> = vec![
        ("references.csv".into(), bytes_writer(csv.into_bytes())),
        ("excite.toml".into(), bytes_writer(scenario.into_bytes())),
        ("excitation.json".into(), bytes_writer(json.into_bytes())),
    ];
    write_files_atomically(out, files).map_err(|e| e.to_string())
}

//! `wip export`: the C library a robot's firmware links, for one run of a
//! scenario on the user's robot. It writes, into one directory and as one
//! set (nothing is written on any error):
//!
//! - `libwip_firmware.a`: the `no_std` static library (the crate
//!   `firmware/`, built by cargo for the run's controller, estimator and
//!   precision, with the robot's parameters, gains and limits compiled in;
//!   with `--with-std`, linking std, for a controller on Linux);
//! - `wip_firmware.h`: its header, every function, unit and state order;
//! - `example.c`: a control loop shaped like an Arduino sketch;
//! - `gains.toml`: what the firmware applies, as `wip gains` writes it;
//! - `wip_firmware_config.rs`: the constants compiled in, as Rust;
//! - `export.json`: the configuration that made them, and its digest.
//!
//! Every constant is what the simulator uses for the same run (the design
//! model's parameters, the gains as the scenario, the robot and `--gains`
//! set them, the estimator's settings from the sensors), so that the
//! library's torques for the simulator's readings are the simulator's.

use std::fmt::Debug;
use std::path::{Path, PathBuf};
use std::process::Command;

use serde::Serialize;
use wip_sim::configuration::{digest, RunConfiguration};
use wip_sim::controller::{ControllerKind, ControllerSpec};
use wip_sim::precision::Precision;
use wip_sim::scenario::{Run, Scenario};
use wip_sim::sensors::{complementary_settings, ekf_settings, EstimatorKind};

use crate::output::{bytes_writer, write_files_atomically};

/// The library's file name.
pub const LIBRARY: &str = "libwip_firmware.a";
/// The header's file name.
pub const HEADER: &str = "wip_firmware.h";

/// What `wip export` exports.
#[derive(Clone, Debug)]
pub struct ExportRequest {
    /// The controller whose run is exported.
    pub controller: ControllerKind,
    /// The directory the files go to.
    pub out: PathBuf,
    /// A target triple to build for (`thumbv7em-none-eabihf` for a
    /// Cortex-M4F), the host's when `None`.
    pub target: Option<String>,
    /// Whether the library links std (a controller on Linux), whose float
    /// functions are the simulator's.
    pub with_std: bool,
    /// The firmware's tilt trip, rad: the run's own where that is lower (a
    /// simulation may run without one; a robot may not).
    pub tilt_limit: f64,
}

/// What `export.json` records.
#[derive(Serialize)]
struct Record<'a> {
    /// The command's own description of the files.
    files: [&'static str; 6],
    /// The scenario the run is from.
    scenario: &'a str,
    /// The robot, as the scenario names it.
    robot: &'a str,
    /// The run exported, as `summary.json` records its runs.
    run: RunConfiguration,
    /// The initial state the simulation starts from (m, m, rad, rad, rad/s,
    /// m/s, rad/s), for a replay against the simulator.
    initial_state: [f64; 7],
    /// The controller's, estimator's and precision's features of the
    /// library's build.
    features: String,
    /// The target triple, or "host".
    target: String,
    /// Whether the library links std.
    with_std: bool,
    /// The firmware's torque limit per wheel, N m (`None`: no limit).
    torque_limit_nm: Option<f64>,
    /// The firmware's tilt trip, rad (the run's, at most `--tilt-limit`).
    tilt_limit_rad: f64,
    /// SHA-256 of the constants compiled in (`wip_firmware_config.rs`).
    config_sha256: String,
}

/// The first run of `scenario` whose controller is `controller`.
pub fn run_of(scenario: &Scenario, controller: ControllerKind) -> Result<&Run, String> {
    let Some(run) = scenario
        .runs
        .iter()
        .find(|run| run.controller.kind() == controller)
    else {
        let kinds: Vec<String> = scenario
            .runs
            .iter()
            .map(|run| format!("`{}` ({})", run.name, kind_name(run.controller.kind())))
            .collect();
        return Err(format!(
            "--controller {}: the scenario `{}` has no run of that controller; its runs are {}",
            kind_name(controller),
            scenario.name,
            kinds.join(", ")
        ));
    };
    Ok(run)
}

/// The run of `scenario` that `request` exports: its first run of the
/// requested controller, checked to be one a firmware can run.
pub fn exported_run<'a>(
    scenario: &'a Scenario,
    request: &ExportRequest,
) -> Result<&'a Run, String> {
    let run = run_of(scenario, request.controller)?;
    let simulation = &run.simulation;
    if simulation.estimator == EstimatorKind::Truth {
        return Err("--estimator truth: a firmware reads sensors; accepted values are complementary and ekf".to_string());
    }
    if simulation.references.is_some() {
        return Err(format!(
            "the run `{}` follows a schedule of references, which the firmware does not hold; export a run with a fixed target",
            run.name
        ));
    }
    if simulation.compensation.balance_point {
        return Err(format!(
            "the run `{}` estimates its balance point online ([compensation] balance_point), which the firmware does not run yet; accepted: balance_point = false",
            run.name
        ));
    }
    if simulation.compensation.friction {
        return Err(format!(
            "the run `{}` feeds the axle friction forward ([compensation] friction), which the firmware does not run yet; accepted: friction = false",
            run.name
        ));
    }
    if simulation.compensation.dead_zone
        && matches!(simulation.drive, wip_sim::plant::Drive::Torque)
    {
        return Err(format!(
            "the run `{}` undoes a torque driver's dead zone ([compensation] dead_zone), which the firmware does only for a voltage drive (wip_duties); accepted: dead_zone = false on a torque drive",
            run.name
        ));
    }
    Ok(run)
}

/// The controller's name as `--controller` takes it.
#[must_use]
pub fn kind_name(kind: ControllerKind) -> &'static str {
    match kind {
        ControllerKind::Velocity => "velocity",
        ControllerKind::Lqr => "lqr",
        ControllerKind::Position => "position",
        ControllerKind::Parking => "parking",
        ControllerKind::Cascade => "cascade",
    }
}

/// A value as a Rust expression: its `Debug` text, with the non-finite
/// floats spelled as constants.
fn literal(value: &impl Debug) -> String {
    let text = format!("{value:?}");
    let mut out = String::with_capacity(text.len() + 16);
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut String| {
        match word.as_str() {
            "inf" => out.push_str("f64::INFINITY"),
            "NaN" => out.push_str("f64::NAN"),
            _ => out.push_str(word),
        }
        word.clear();
    };
    for c in text.chars() {
        if c.is_alphanumeric() || c == '_' || c == '.' {
            word.push(c);
        } else {
            flush(&mut word, &mut out);
            out.push(c);
        }
    }
    flush(&mut word, &mut out);
    out
}

/// The Rust constants the library is built with, for `run`.
pub fn config_source(scenario: &Scenario, run: &Run, tilt_limit: f64) -> Result<String, String> {
    let simulation = &run.simulation;
    let mut text = String::new();
    let mut constant = |name: &str, kind: &str, value: String| {
        text.push_str(&format!("pub const {name}: {kind} = {value};\n"));
    };
    constant("PARAMS", "Params", literal(&simulation.design_params()));
    constant(
        "SAFETY_LIMITS",
        "SafetyLimits",
        literal(&firmware_limits(run, tilt_limit)),
    );
    constant("SAMPLE_PERIOD", "f64", literal(&simulation.sample_period));
    match &run.controller {
        ControllerSpec::Velocity {
            gains,
            alpha_m,
            target,
        } => {
            constant("VELOCITY_GAINS", "VelocityGains", literal(gains));
            constant("PITCH_LIMIT", "f64", literal(alpha_m));
            constant("VELOCITY_TARGET", "VelocityTarget", literal(target));
        }
        ControllerSpec::Lqr {
            weights,
            pitch_limit,
            target,
        } => {
            // As the simulator designs it: the wheels' torque limit is the
            // safety layer's or the motors', whichever is lower.
            let torque_limit = run.controller_torque_limit();
            constant("LQR_WEIGHTS", "LqrWeights", literal(weights));
            constant("PITCH_LIMIT", "f64", literal(pitch_limit));
            constant("VELOCITY_TARGET", "VelocityTarget", literal(target));
            constant("LQR_TORQUE_LIMIT", "f64", literal(&torque_limit));
        }
        ControllerSpec::Position {
            gains, alpha_max, ..
        } => {
            constant("POSITION_GAINS", "PositionGains", literal(gains));
            constant("PITCH_LIMIT", "f64", literal(alpha_max));
        }
        ControllerSpec::Parking { gains, alpha_max } => {
            constant("PARKING_GAINS", "ParkingGains", literal(gains));
            constant("PITCH_LIMIT", "f64", literal(alpha_max));
        }
        ControllerSpec::Cascade { gains, target, .. } => {
            // As the simulator runs it: its output limit is the wheels'.
            let gains = wip_control::cascade::CascadeGains {
                torque_limit: gains.torque_limit.min(run.controller_torque_limit()),
                ..*gains
            };
            constant("CASCADE_GAINS", "CascadeGains", literal(&gains));
            constant(
                "CASCADE_TARGET",
                "CascadeTarget",
                literal(&wip_control::cascade::CascadeTarget {
                    speed: target.speed,
                    heading: target.heading,
                }),
            );
        }
    }
    // The motor map of a voltage drive: its motor, and what the firmware
    // compensates (the plant's dead zone, known to it; the measured supply).
    let plant = simulation.plant().map_err(|e| e.to_string())?;
    let motor = match plant.drive {
        wip_sim::plant::Drive::Voltage(motor) => Some(motor),
        wip_sim::plant::Drive::Torque => None,
    };
    constant("MOTOR", "Option<Motor>", literal(&motor));
    constant(
        "DEAD_ZONE",
        "Option<DeadZone>",
        literal(
            &plant
                .dead_zone
                .filter(|_| simulation.compensation.dead_zone),
        ),
    );
    constant(
        "COMPENSATE_SUPPLY",
        "bool",
        literal(&simulation.compensation.supply),
    );
    let control_rate = 1.0 / (simulation.horizon / simulation.sample_count() as f64);
    match simulation.estimator {
        EstimatorKind::Ekf => constant(
            "EKF_SETTINGS",
            "EkfSettings",
            literal(&ekf_settings(&simulation.sensors, control_rate)),
        ),
        EstimatorKind::Complementary => constant(
            "COMPLEMENTARY_SETTINGS",
            "ComplementarySettings",
            literal(&complementary_settings(&simulation.sensors)),
        ),
        EstimatorKind::Truth => return Err("--estimator truth: a firmware reads sensors".into()),
    }
    Ok(format!(
        "// @generated by `wip export` from the run `{}` of the scenario `{}`: the\n\
         // constants the firmware is built with (f64; rounded once to f32 in a\n\
         // single-precision build). Do not edit: export again.\n{text}",
        run.name, scenario.name
    ))
}

/// The safety layer's limits of the firmware: the run's, with its tilt trip
/// at `tilt_limit` where the run's is higher.
#[must_use]
pub fn firmware_limits(run: &Run, tilt_limit: f64) -> wip_control::safety::SafetyLimits {
    wip_control::safety::SafetyLimits {
        torque_limit: run.safety.torque_limit,
        tilt_limit: run.safety.tilt_limit.min(tilt_limit),
    }
}

/// The cargo features of the library's build.
#[must_use]
pub fn features(run: &Run) -> String {
    let estimator = match run.simulation.estimator {
        EstimatorKind::Ekf => "ekf",
        _ => "complementary",
    };
    let mut features = format!("{},{estimator}", kind_name(run.controller.kind()));
    if run.simulation.precision == Precision::F32 {
        features.push_str(",single");
    }
    features
}

/// The crate `firmware/` of this source tree.
fn firmware_crate() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("firmware")
}

/// Cargo's target directory for the library, and the constants' files.
fn firmware_target_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("target")
        .join("wip-firmware")
}

/// Builds the library with `config` (a path to the constants) and the
/// features, into cargo's target directory for it; returns the library's
/// path.
fn build_library(config: &Path, features: &str, target: Option<&str>) -> Result<PathBuf, String> {
    let crate_dir = firmware_crate();
    let manifest = crate_dir.join("Cargo.toml");
    if !manifest.is_file() {
        return Err(format!(
            "the firmware crate is not at `{}`: `wip export` builds it from this source tree",
            crate_dir.display()
        ));
    }
    let target_dir = firmware_target_dir();
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut command = Command::new(cargo);
    command
        .arg("build")
        .arg("--release")
        .arg("--locked")
        .arg("--quiet")
        .arg("--manifest-path")
        .arg(&manifest)
        .arg("--no-default-features")
        .arg("--features")
        .arg(features)
        .arg("--target-dir")
        .arg(&target_dir)
        .env("WIP_FIRMWARE_CONFIG", config)
        // The flags of a surrounding build (a test's) are not the library's.
        .env_remove("RUSTFLAGS")
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .env_remove("CARGO_TARGET_DIR");
    if let Some(target) = target {
        command.arg("--target").arg(target);
    }
    let output = command
        .output()
        .map_err(|e| format!("cannot run cargo to build the firmware library: {e}"))?;
    if !output.status.success() {
        return Err(format!(
            "building the firmware library failed (cargo build --features {features}):\n{}",
            String::from_utf8_lossy(&output.stderr)
        ));
    }
    let mut library = target_dir;
    if let Some(target) = target {
        library.push(target);
    }
    library.push("release");
    library.push(LIBRARY);
    Ok(library)
}

/// Exports `request.controller`'s run of `scenario` into `request.out`;
/// returns the paths written.
pub fn export(scenario: &Scenario, request: &ExportRequest) -> Result<Vec<PathBuf>, String> {
    let run = exported_run(scenario, request)?;
    let config = config_source(scenario, run, request.tilt_limit)?;
    let mut features = features(run);
    if request.with_std {
        features.push_str(",std");
    }
    // The constants are built from a file of their own, named by their
    // digest, in the library's target directory.
    let config_digest = digest(config.as_bytes());
    let staging = firmware_target_dir().join("config");
    std::fs::create_dir_all(&staging)
        .map_err(|e| format!("cannot create `{}`: {e}", staging.display()))?;
    let config_path = staging.join(format!("{config_digest}.rs"));
    std::fs::write(&config_path, &config)
        .map_err(|e| format!("cannot write `{}`: {e}", config_path.display()))?;
    let library = build_library(&config_path, &features, request.target.as_deref())?;
    // Checked (and created) only once the library is built: a failed build
    // leaves no directory behind.
    crate::output::check_writable(&request.out).map_err(|e| e.to_string())?;
    let library_bytes = std::fs::read(&library)
        .map_err(|e| format!("cannot read the built library `{}`: {e}", library.display()))?;
    let precision = run.simulation.precision;
    let limits = firmware_limits(run, request.tilt_limit);
    let header = crate::export_header::header(scenario, run, &limits, precision, &config_digest);
    let example = crate::export_header::example(precision);
    let gains = crate::gains::report(scenario, run)?;
    let record = Record {
        files: [
            LIBRARY,
            HEADER,
            "example.c",
            "gains.toml",
            "wip_firmware_config.rs",
            "export.json",
        ],
        scenario: &scenario.name,
        robot: scenario
            .robot
            .as_deref()
            .unwrap_or("the scenario's own parameters"),
        run: RunConfiguration::of(run),
        initial_state: run.initial.into(),
        features: features.clone(),
        target: request.target.clone().unwrap_or_else(|| "host".to_string()),
        with_std: request.with_std,
        torque_limit_nm: Some(limits.torque_limit).filter(|limit| limit.is_finite()),
        tilt_limit_rad: limits.tilt_limit,
        config_sha256: config_digest,
    };
    let json = serde_json::to_string_pretty(&record).map_err(|e| e.to_string())? + "\n";
    write_files_atomically(
        &request.out,
        vec![
            (LIBRARY.to_string(), bytes_writer(library_bytes)),
            (HEADER.to_string(), bytes_writer(header.into_bytes())),
            ("example.c".to_string(), bytes_writer(example.into_bytes())),
            ("gains.toml".to_string(), bytes_writer(gains.into_bytes())),
            (
                "wip_firmware_config.rs".to_string(),
                bytes_writer(config.into_bytes()),
            ),
            ("export.json".to_string(), bytes_writer(json.into_bytes())),
        ],
    )
    .map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_literal_spells_the_non_finite_floats_as_constants() {
        let limits = wip_control::safety::SafetyLimits::OFF;
        assert_eq!(
            literal(&limits),
            "SafetyLimits { torque_limit: f64::INFINITY, tilt_limit: 1.5707963267948966 }"
        );
        assert_eq!(literal(&[-f64::INFINITY, 1e-5]), "[-f64::INFINITY, 1e-5]");
        // A name holding "inf" is left alone.
        assert_eq!(literal(&"information"), "\"information\"");
    }
}

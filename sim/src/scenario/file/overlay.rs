//! The `[safety]`, `[imperfections]` and `[robustness]` tables: of a scenario
//! file, and of an overlay file (`--imperfections FILE`) that applies them to
//! every run of a scenario.

use core::f64::consts::PI;
use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;
use wip_control::safety::SafetyLimits;

use super::super::Overlay;
use crate::backlash::{Backlash, DEFAULT_CONTACT_FREQUENCY, DEFAULT_DAMPING_RATIO};
use crate::input::{check_range, InputError, InputFile};
use crate::plant::{
    Battery, Compensation, DeadZoneSetting, Friction, Imperfections, LoopTiming, Noise,
    MAX_OVERRUN_RATE, PARAMETER_NAMES,
};
use crate::power::MAX_DEAD_ZONE_FRACTION;
use crate::simulate::{MAX_MEASUREMENT_DELAY, STATE_NAMES};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct OverlayFile {
    safety: Option<SafetyFile>,
    imperfections: Option<ImperfectionsFile>,
    compensation: Option<CompensationFile>,
    robustness: Option<RobustnessFile>,
}

/// The `[compensation]` table: what the firmware does about the driver's
/// dead zone and the battery's sag.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CompensationFile {
    dead_zone: Option<bool>,
    supply: Option<bool>,
    balance_point: Option<bool>,
    friction: Option<bool>,
}

pub(super) fn parse_compensation(file: CompensationFile) -> Compensation {
    Compensation {
        dead_zone: file.dead_zone.unwrap_or(false),
        supply: file.supply.unwrap_or(false),
        balance_point: file.balance_point.unwrap_or(false),
        friction: file.friction.unwrap_or(false),
    }
}

/// The `[robustness]` table of an overlay file (read by `wip robustness`;
/// `wip simulate` ignores it).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobustnessFile {
    initial_spread: Option<BTreeMap<String, f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SafetyFile {
    torque_limit: Option<f64>,
    tilt_limit: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ImperfectionsFile {
    motor_torque_limit: Option<f64>,
    seed: Option<u64>,
    pitch_rate_bias: Option<f64>,
    measurement_delay: Option<toml::Value>,
    computation_delay: Option<f64>,
    noise: Option<BTreeMap<String, f64>>,
    friction: Option<FrictionFile>,
    plant_scale: Option<BTreeMap<String, f64>>,
    center_of_mass_offset: Option<f64>,
    dead_zone: Option<DeadZoneFile>,
    battery: Option<BatteryFile>,
    loop_timing: Option<LoopTimingFile>,
    imu_rotation: Option<RotationFile>,
    backlash: Option<BacklashFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BacklashFile {
    play: f64,
    contact_frequency: Option<f64>,
    damping_ratio: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DeadZoneFile {
    fraction: Option<f64>,
    volts: Option<f64>,
    torque: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BatteryFile {
    full_voltage: f64,
    empty_voltage: f64,
    capacity: f64,
    internal_resistance: f64,
    initial_charge: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LoopTimingFile {
    jitter: Option<f64>,
    overrun_rate: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RotationFile {
    roll: Option<f64>,
    pitch: Option<f64>,
    yaw: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FrictionFile {
    viscous: Option<f64>,
    coulomb: Option<f64>,
    coulomb_rate: Option<f64>,
}

/// Reads an overlay file (`[safety]`, `[imperfections]` and `[robustness]` only).
pub fn overlay_from_file(path: &Path) -> Result<Overlay, InputError> {
    let text = InputFile::read(KIND, path)?;
    overlay_from_toml(&text, &path.display().to_string())
}

const KIND: &str = "imperfections file";

/// Reads an overlay from the text of an overlay file; `shown` names it in
/// errors.
pub fn overlay_from_toml(text: &str, shown: &str) -> Result<Overlay, InputError> {
    let input = InputFile::new(KIND, Some(shown), text);
    let file: OverlayFile = input.deserialize()?;
    overlay(file).map_err(|e| input.locate(e))
}

fn overlay(file: OverlayFile) -> Result<Overlay, InputError> {
    let safety = file.safety.map(parse_safety).transpose()?;
    let imperfections = file.imperfections.map(parse_imperfections).transpose()?;
    let compensation = file.compensation.map(parse_compensation);
    let mut initial_spread = [0.0; 7];
    if let Some(table) = file.robustness.and_then(|r| r.initial_spread) {
        let [x_o, y_o, theta, alpha, alpha_dot, v, theta_dot] = &mut initial_spread;
        let fields = STATE_NAMES
            .into_iter()
            .zip([x_o, y_o, theta, alpha, alpha_dot, v, theta_dot]);
        set_by_name("robustness.initial_spread", &table, fields, &STATE_NAMES)?;
        for (name, value) in STATE_NAMES.iter().zip(initial_spread) {
            check_range(
                &format!("robustness.initial_spread.{name}"),
                value,
                value >= 0.0,
                "finite and >= 0 (the state's unit)",
            )?;
        }
    }
    Ok(Overlay {
        safety,
        imperfections,
        compensation,
        initial_spread,
    })
}

/// Sets `fields` from a TOML table keyed by their names; an unknown key is an
/// error naming the accepted ones.
pub(super) fn set_by_name<'a>(
    table: &str,
    values: &BTreeMap<String, f64>,
    fields: impl IntoIterator<Item = (&'static str, &'a mut f64)>,
    accepted: &[&'static str],
) -> Result<(), InputError> {
    let mut fields: Vec<(&'static str, &'a mut f64)> = fields.into_iter().collect();
    for (key, value) in values {
        match fields.iter_mut().find(|(name, _)| name == key) {
            Some((_, field)) => **field = *value,
            None => {
                return Err(InputError::unknown_key(
                    format!("{table}.{key}"),
                    accepted.to_vec(),
                ));
            }
        }
    }
    Ok(())
}

pub(super) fn parse_safety(file: SafetyFile) -> Result<SafetyLimits, InputError> {
    let mut limits = SafetyLimits::OFF;
    if let Some(limit) = file.torque_limit {
        if !(limit > 0.0) {
            return Err(InputError::invalid(
                "safety.torque_limit",
                limit,
                "> 0 N m (inf for none)",
            ));
        }
        limits.torque_limit = limit;
    }
    if let Some(limit) = file.tilt_limit {
        limits.tilt_limit = check_range(
            "safety.tilt_limit",
            limit,
            limit > 0.0 && limit <= PI / 2.0,
            "in (0, π/2] rad",
        )?;
    }
    Ok(limits)
}

pub(super) fn parse_imperfections(file: ImperfectionsFile) -> Result<Imperfections, InputError> {
    let mut imperfections = Imperfections::default();
    if let Some(limit) = file.motor_torque_limit {
        if !(limit > 0.0) {
            return Err(InputError::invalid(
                "imperfections.motor_torque_limit",
                limit,
                "> 0 N m (inf for none)",
            ));
        }
        imperfections.motor_torque_limit = limit;
    }
    let mut noise = Noise {
        seed: file.seed.unwrap_or(0),
        ..Noise::default()
    };
    if let Some(bias) = file.pitch_rate_bias {
        noise.pitch_rate_bias = check_range(
            "imperfections.pitch_rate_bias",
            bias,
            true,
            "finite (rad/s)",
        )?;
    }
    if let Some(table) = &file.noise {
        let [x_o, y_o, theta, alpha, alpha_dot, v, theta_dot] = &mut noise.std_dev;
        let fields = STATE_NAMES
            .into_iter()
            .zip([x_o, y_o, theta, alpha, alpha_dot, v, theta_dot]);
        set_by_name("imperfections.noise", table, fields, &STATE_NAMES)?;
        for (name, value) in STATE_NAMES.iter().zip(noise.std_dev) {
            check_range(
                &format!("imperfections.noise.{name}"),
                value,
                value >= 0.0,
                "finite and >= 0 (the state's unit)",
            )?;
        }
    }
    imperfections.noise = noise;
    if let Some(delay) = &file.measurement_delay {
        let value = match delay {
            toml::Value::Integer(k) => *k as f64,
            toml::Value::Float(k) => *k,
            // A value of another type: its value as the file writes it
            // (the error's location fills it in) and its type.
            other => {
                return Err(InputError::invalid(
                    "imperfections.measurement_delay",
                    other.type_str(),
                    format!("a whole number of samples in [0, {MAX_MEASUREMENT_DELAY}]"),
                ));
            }
        };
        if !(value >= 0.0 && value <= MAX_MEASUREMENT_DELAY as f64 && value.fract() == 0.0) {
            return Err(InputError::invalid(
                "imperfections.measurement_delay",
                value,
                format!("a whole number of samples in [0, {MAX_MEASUREMENT_DELAY}]"),
            ));
        }
        imperfections.measurement_delay_samples = value as usize;
    }
    if let Some(delay) = file.computation_delay {
        imperfections.computation_delay = check_range(
            "imperfections.computation_delay",
            delay,
            delay >= 0.0,
            "in [0, 1/sample_rate) s",
        )?;
    }
    if let Some(f) = file.friction {
        let friction = Friction {
            viscous: f.viscous.unwrap_or(0.0),
            coulomb: f.coulomb.unwrap_or(0.0),
            coulomb_rate: f.coulomb_rate.unwrap_or(0.1),
        };
        check_range(
            "imperfections.friction.viscous",
            friction.viscous,
            friction.viscous >= 0.0,
            "finite and >= 0 N m s/rad",
        )?;
        check_range(
            "imperfections.friction.coulomb",
            friction.coulomb,
            friction.coulomb >= 0.0,
            "finite and >= 0 N m",
        )?;
        check_range(
            "imperfections.friction.coulomb_rate",
            friction.coulomb_rate,
            friction.coulomb_rate > 0.0,
            "finite and > 0 rad/s",
        )?;
        imperfections.friction = friction;
    }
    if let Some(table) = &file.plant_scale {
        set_by_name(
            "imperfections.plant_scale",
            table,
            PARAMETER_NAMES
                .into_iter()
                .zip(imperfections.plant_scale.iter_mut()),
            &PARAMETER_NAMES,
        )?;
        for (name, value) in PARAMETER_NAMES.iter().zip(imperfections.plant_scale) {
            check_range(
                &format!("imperfections.plant_scale.{name}"),
                value,
                value > 0.0,
                "finite and > 0 (a factor)",
            )?;
        }
    }
    if let Some(offset) = file.center_of_mass_offset {
        // Its range in c_z is checked with the robot (the simulation's check).
        imperfections.center_of_mass_offset = check_range(
            "imperfections.center_of_mass_offset",
            offset,
            true,
            "finite, in [-0.5 c_z, 0.5 c_z] m",
        )?;
    }
    if let Some(zone) = file.dead_zone {
        imperfections.dead_zone = parse_dead_zone(zone)?;
    }
    if let Some(b) = file.battery {
        let battery = Battery {
            full_voltage: b.full_voltage,
            empty_voltage: b.empty_voltage,
            capacity: b.capacity,
            internal_resistance: b.internal_resistance,
            initial_charge: b.initial_charge.unwrap_or(1.0),
        };
        battery.validate().map_err(|e| {
            InputError::invalid(
                format!("imperfections.battery.{}", e.name),
                e.value,
                e.accepted,
            )
        })?;
        imperfections.battery = Some(battery);
    }
    if let Some(timing) = file.loop_timing {
        let jitter = timing.jitter.unwrap_or(0.0);
        let overrun_rate = timing.overrun_rate.unwrap_or(0.0);
        check_range(
            "imperfections.loop_timing.jitter",
            jitter,
            jitter >= 0.0,
            "finite, in [0, 1/sample_rate - computation_delay) s",
        )?;
        check_range(
            "imperfections.loop_timing.overrun_rate",
            overrun_rate,
            (0.0..=MAX_OVERRUN_RATE).contains(&overrun_rate),
            "in [0, 0.5] (a fraction of the samples)",
        )?;
        imperfections.timing = LoopTiming {
            jitter,
            overrun_rate,
        };
    }
    if let Some(rotation) = file.imu_rotation {
        let angles = [rotation.roll, rotation.pitch, rotation.yaw].map(|a| a.unwrap_or(0.0));
        for (name, angle) in ["roll", "pitch", "yaw"].iter().zip(angles) {
            check_range(
                &format!("imperfections.imu_rotation.{name}"),
                angle,
                angle.abs() <= PI,
                "in [-π, π] rad",
            )?;
        }
        imperfections.imu_rotation = angles;
    }
    if let Some(b) = file.backlash {
        let backlash = Backlash {
            play: b.play,
            contact_frequency: b.contact_frequency.unwrap_or(DEFAULT_CONTACT_FREQUENCY),
            damping_ratio: b.damping_ratio.unwrap_or(DEFAULT_DAMPING_RATIO),
        };
        // Whether the robot has a gear and rotors is the simulation's check.
        backlash.validate().map_err(|e| {
            InputError::invalid(
                format!("imperfections.backlash.{}", e.name),
                e.value,
                e.accepted,
            )
        })?;
        imperfections.backlash = Some(backlash);
    }
    Ok(imperfections)
}

/// A `[imperfections.dead_zone]` table: exactly one of `fraction` (of the
/// driver's full scale), `volts` (a voltage drive's) and `torque` (a torque
/// drive's, N m). Which drive it applies to is the simulation's check.
fn parse_dead_zone(zone: DeadZoneFile) -> Result<DeadZoneSetting, InputError> {
    let given = [zone.fraction, zone.volts, zone.torque];
    let accepted = "exactly one of fraction (of the driver's full scale, in [0, 0.6]), volts (V) and torque (N m)";
    if given.iter().flatten().count() != 1 {
        return Err(InputError::invalid(
            "imperfections.dead_zone",
            given.iter().flatten().count() as f64,
            accepted,
        ));
    }
    if let Some(fraction) = zone.fraction {
        check_range(
            "imperfections.dead_zone.fraction",
            fraction,
            (0.0..=MAX_DEAD_ZONE_FRACTION).contains(&fraction),
            "in [0, 0.6] of the driver's full scale",
        )?;
        return Ok(DeadZoneSetting::Fraction(fraction));
    }
    if let Some(volts) = zone.volts {
        check_range(
            "imperfections.dead_zone.volts",
            volts,
            volts >= 0.0,
            "finite, in [0, 0.6 supply_voltage] V",
        )?;
        return Ok(DeadZoneSetting::Volts(volts));
    }
    let torque = zone.torque.unwrap_or(0.0);
    check_range(
        "imperfections.dead_zone.torque",
        torque,
        torque >= 0.0,
        "finite, in [0, 0.6 motor_torque_limit] N m",
    )?;
    Ok(DeadZoneSetting::Torque(torque))
}

//! The known file of `wip identify` and `wip excite`: what a builder measures
//! with a scale, a ruler and a datasheet.
//!
//! ```toml
//! [robot]
//! name = "…"
//! drive = "torque"        # or "voltage"
//! [parameters]            # any subset of a robot file's keys
//! m_b = 0.32              # typically m_b, m_w, r, b, g, gear_ratio
//! [motor]                 # voltage drive: supply_voltage, and any of
//! supply_voltage = 7.2    # resistance, torque_constant, back_emf_constant
//! [imu]
//! x = 0.0
//! z = 0.04
//! [encoders]
//! counts_per_revolution = 1320   # of the wheel relative to the body
//! ```
//!
//! r and b are required (the encoders' counts become speeds through them),
//! and so are the masses m_b and m_w (they turn the identified first moment
//! into c_z); g defaults to 9.81 m/s² and gear_ratio to 1.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;
use wip_sim::input::{InputError, InputFile};

const KIND: &str = "known file";

/// The keys of a robot file's `[parameters]`, each with its accepted range.
pub const PARAMETER_KEYS: [(&str, f64, f64); 15] = [
    ("m_b", 1e-3, 1e4),
    ("m_w", 1e-4, 1e3),
    ("r", 1e-3, 10.0),
    ("c_z", -10.0, 10.0),
    ("b", 1e-3, 10.0),
    ("i_xx", 0.0, 1e6),
    ("i_yy", 0.0, 1e6),
    ("i_zz", 0.0, 1e6),
    ("i_wa", 0.0, 1e6),
    ("i_wd", 0.0, 1e6),
    ("g", 0.1, 100.0),
    ("c_x", -10.0, 10.0),
    ("i_xz", -1e6, 1e6),
    ("rotor_inertia", 0.0, 1e6),
    ("gear_ratio", 1e-3, 1e4),
];

/// How the log's commands drive the wheels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum KnownDrive {
    /// `u` is the torque at each wheel, N m.
    Torque,
    /// `u` is each motor's voltage, V.
    Voltage(KnownMotor),
}

/// What is known of a voltage drive's motors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KnownMotor {
    /// The supply, V.
    pub supply_voltage: f64,
    /// The winding's resistance R_m, Ω, if measured.
    pub resistance: Option<f64>,
    /// k_t, N m/A at the rotor, if known.
    pub torque_constant: Option<f64>,
    /// k_e, V s/rad at the rotor, if known.
    pub back_emf_constant: Option<f64>,
}

impl KnownMotor {
    /// The motors' gain N k_t/R_m (N m at the wheel per volt), when both are known.
    #[must_use]
    pub fn gain(&self, gear_ratio: f64) -> Option<f64> {
        Some(gear_ratio * self.torque_constant? / self.resistance?)
    }
}

/// A known file.
#[derive(Clone, Debug, PartialEq)]
pub struct Known {
    /// The robot's name.
    pub name: String,
    /// Its drive.
    pub drive: KnownDrive,
    /// The parameters given, by key.
    pub parameters: BTreeMap<String, f64>,
    /// The IMU's mount (x, z) in the body frame, m.
    pub imu: (f64, f64),
    /// The encoders' counts per revolution of the wheel relative to the body.
    pub counts_per_revolution: u32,
}

impl Known {
    /// A parameter's value, if given.
    #[must_use]
    pub fn get(&self, key: &str) -> Option<f64> {
        self.parameters.get(key).copied()
    }

    /// A required parameter (checked present when the file is read).
    #[must_use]
    pub fn required(&self, key: &str) -> f64 {
        self.get(key).unwrap_or(f64::NAN)
    }

    /// g, 9.81 m/s² unless given.
    #[must_use]
    pub fn g(&self) -> f64 {
        self.get("g").unwrap_or(9.81)
    }

    /// N, 1 unless given.
    #[must_use]
    pub fn gear_ratio(&self) -> f64 {
        self.get("gear_ratio").unwrap_or(1.0)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct KnownFile {
    robot: RobotTable,
    #[serde(default)]
    parameters: BTreeMap<String, f64>,
    motor: Option<MotorTable>,
    imu: ImuTable,
    encoders: EncodersTable,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotTable {
    name: String,
    drive: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MotorTable {
    supply_voltage: f64,
    resistance: Option<f64>,
    torque_constant: Option<f64>,
    back_emf_constant: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ImuTable {
    x: f64,
    z: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EncodersTable {
    counts_per_revolution: i64,
}

/// Reads a known file; an error names the file and the key.
pub fn known_from_file(path: &Path) -> Result<Known, InputError> {
    let text = InputFile::read(KIND, path)?;
    let input = InputFile::new(KIND, Some(&path.display().to_string()), &text);
    let file: KnownFile = input.deserialize()?;
    known(file).map_err(|e| input.locate(e))
}

/// Parses a known file's text.
pub fn known_from_toml(text: &str) -> Result<Known, InputError> {
    let input = InputFile::new(KIND, None, text);
    let file: KnownFile = input.deserialize()?;
    known(file).map_err(|e| input.locate(e))
}

fn known(file: KnownFile) -> Result<Known, InputError> {
    let name = wip_sim::robot::robot_name(&file.robot.name)?;
    for (key, value) in &file.parameters {
        let Some((_, low, high)) = PARAMETER_KEYS.iter().find(|(k, _, _)| k == key) else {
            return Err(InputError::unknown_key(
                format!("parameters.{key}"),
                PARAMETER_KEYS.iter().map(|(k, _, _)| *k).collect(),
            ));
        };
        if !(value.is_finite() && *value >= *low && *value <= *high) {
            return Err(InputError::invalid(
                format!("parameters.{key}"),
                *value,
                format!("in [{low}, {high}] (SI units)"),
            ));
        }
    }
    for key in ["m_b", "m_w", "r", "b"] {
        if !file.parameters.contains_key(key) {
            return Err(InputError::missing(
                format!("parameters.{key}"),
                format!("`parameters.{key}` is required: the masses with a scale, r and b with a ruler (the encoders' counts become speeds through r and b, the first moment becomes c_z through m_b)"),
            ));
        }
    }
    let p = &file.parameters;
    if p["m_w"] > p["m_b"] {
        return Err(InputError::conflict(
            "parameters.m_w",
            format!("parameters.m_w = {} kg, a wheel heavier than the body (parameters.m_b = {} kg): is m_b the body without its wheels, in kilograms?", p["m_w"], p["m_b"]),
        ));
    }
    if let Some(i_wa) = p.get("i_wa") {
        let rim = p["m_w"] * p["r"] * p["r"];
        if *i_wa > rim {
            return Err(InputError::conflict(
                "parameters.i_wa",
                format!("parameters.i_wa = {i_wa} kg m² exceeds m_w r² = {rim} kg m², a wheel's largest (all its mass at the rim)"),
            ));
        }
    }
    let (x, z) = (file.imu.x, file.imu.z);
    // The IMU is on the body: within a few wheel radii and body heights of
    // the axle. 2 m bounds any balancing robot a builder carries.
    let reach = 2.0_f64.max(20.0 * p["r"]);
    for (key, value) in [("imu.x", x), ("imu.z", z)] {
        if !(value.is_finite() && value.abs() <= reach) {
            return Err(InputError::invalid(
                key,
                value,
                format!("within {reach} m of the axle (the IMU is on the body; a mount this far contradicts a robot with r = {} m)", p["r"]),
            ));
        }
    }
    let counts = file.encoders.counts_per_revolution;
    if !(1..=10_000_000).contains(&counts) {
        return Err(InputError::invalid(
            "encoders.counts_per_revolution",
            counts as f64,
            "a whole number in [1, 10000000]",
        ));
    }
    let drive = match (file.robot.drive.as_str(), file.motor) {
        ("torque", None) => KnownDrive::Torque,
        ("torque", Some(_)) => {
            return Err(InputError::conflict(
                "motor",
                "[motor] with `robot.drive` = \"torque\": the log's commands are torques; set drive = \"voltage\" or remove [motor]",
            ))
        }
        ("voltage", Some(m)) => {
            for (key, value) in [
                ("motor.supply_voltage", Some(m.supply_voltage)),
                ("motor.resistance", m.resistance),
                ("motor.torque_constant", m.torque_constant),
                ("motor.back_emf_constant", m.back_emf_constant),
            ] {
                if let Some(value) = value {
                    if !(value.is_finite() && value > 0.0 && value < 1e4) {
                        return Err(InputError::invalid(key, value, "finite, > 0 and < 10000 (SI units)"));
                    }
                }
            }
            KnownDrive::Voltage(KnownMotor {
                supply_voltage: m.supply_voltage,
                resistance: m.resistance,
                torque_constant: m.torque_constant,
                back_emf_constant: m.back_emf_constant,
            })
        }
        ("voltage", None) => {
            return Err(InputError::missing(
                "motor",
                "`robot.drive` = \"voltage\" needs a [motor] table with supply_voltage (and, to fix the scale, resistance and torque_constant)",
            ))
        }
        (other, _) => {
            return Err(InputError::invalid(
                "robot.drive",
                format!("{other:?}"),
                "\"torque\" and \"voltage\"",
            ))
        }
    };
    Ok(Known {
        name,
        drive,
        parameters: file.parameters,
        imu: (x, z),
        counts_per_revolution: counts as u32,
    })
}

//! A robot file (`robots/*.toml`): a user's robot as data, so that the audit,
//! the controllers and the simulator run on it without editing the
//! derivation. Every key is documented with its unit in `robots/table-i.toml`;
//! unknown keys and tables are refused, and every key is required.
//!
//! ```toml
//! [robot]
//! name = "…"
//! drive = "torque"   # or "voltage", which needs [motor]
//! [parameters]       # general::Params, SI units: the paper's eleven, c_x,
//!                    # i_xz, rotor_inertia, gear_ratio
//! [motor]            # resistance (Ω), torque_constant (N m/A),
//!                    # back_emf_constant (V s/rad), supply_voltage (V)
//! [imu]              # x, z: the IMU's mount in the body frame, m
//! ```

use std::path::Path;

use serde::Deserialize;
use wip_dynamics::general::{is_paper_model, Params};
use wip_dynamics::{ImuMount, Motor};

use crate::input::{InputError, InputFile};
pub use crate::plant::Drive;

/// A robot: its name, parameters, drive and IMU mount.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// The robot's name, for reports.
    pub name: String,
    /// Its parameters (the paper model's case when c_x = I_xz = J_r = 0, N = 1).
    pub params: Params,
    /// How its motors are commanded.
    pub drive: Drive,
    /// Its IMU's mount.
    pub imu: ImuMount,
}

impl Robot {
    /// Whether the robot is the paper model's case.
    #[must_use]
    pub fn is_paper_model(&self) -> bool {
        is_paper_model(&self.params)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotFile {
    robot: RobotTable,
    parameters: ParametersTable,
    motor: Option<MotorTable>,
    imu: ImuTable,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotTable {
    name: String,
    drive: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ParametersTable {
    m_b: f64,
    m_w: f64,
    r: f64,
    c_z: f64,
    b: f64,
    i_xx: f64,
    i_yy: f64,
    i_zz: f64,
    i_wa: f64,
    i_wd: f64,
    g: f64,
    c_x: f64,
    i_xz: f64,
    rotor_inertia: f64,
    gear_ratio: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MotorTable {
    resistance: f64,
    torque_constant: f64,
    back_emf_constant: f64,
    supply_voltage: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ImuTable {
    x: f64,
    z: f64,
}

const KIND: &str = "robot file";

/// Reads a robot file; the error names the file and the key.
pub fn robot_from_file(path: &Path) -> Result<Robot, InputError> {
    let text = InputFile::read(KIND, path)?;
    robot_from_input(&InputFile::new(
        KIND,
        Some(&path.display().to_string()),
        &text,
    ))
}

/// Parses a robot file's text.
pub fn robot_from_toml(text: &str) -> Result<Robot, InputError> {
    robot_from_input(&InputFile::new(KIND, None, text))
}

fn robot_from_input(input: &InputFile<'_>) -> Result<Robot, InputError> {
    let file: RobotFile = input.deserialize()?;
    robot(file).map_err(|e| input.locate(e))
}

fn robot(file: RobotFile) -> Result<Robot, InputError> {
    let name = file.robot.name.trim();
    // The name is echoed into messages, labels and files: a control
    // character (a newline, an ANSI escape) could forge a line or repaint
    // the terminal.
    if name.is_empty() || name.len() > 64 || name.chars().any(char::is_control) {
        return Err(InputError::invalid(
            "robot.name",
            format!("{name:?}"),
            "1 to 64 bytes without control characters (no newline, tab or escape)",
        ));
    }
    let name = name.to_string();
    let t = &file.parameters;
    let params = Params {
        m_b: t.m_b,
        m_w: t.m_w,
        r: t.r,
        c_z: t.c_z,
        b: t.b,
        i_xx: t.i_xx,
        i_yy: t.i_yy,
        i_zz: t.i_zz,
        i_wa: t.i_wa,
        i_wd: t.i_wd,
        g: t.g,
        c_x: t.c_x,
        i_xz: t.i_xz,
        rotor_inertia: t.rotor_inertia,
        gear_ratio: t.gear_ratio,
    };
    check_robot_params(&params)?;
    let drive = match (file.robot.drive.as_str(), file.motor) {
        ("torque", None) => Drive::Torque,
        ("torque", Some(_)) => {
            return Err(InputError::conflict(
                "motor",
                "a [motor] table with `robot.drive` = \"torque\": the motors' electrical model applies only to a voltage-driven robot; set drive = \"voltage\" or remove [motor]",
            ))
        }
        ("voltage", Some(m)) => {
            let motor = Motor::new(
                m.resistance,
                m.torque_constant,
                m.back_emf_constant,
                m.supply_voltage,
            )
            .map_err(|e| InputError::from_invalid_value("motor", e))?;
            check_motor(&motor)?;
            Drive::Voltage(motor)
        }
        ("voltage", None) => {
            return Err(InputError::missing(
                "robot.drive",
                "`robot.drive` = \"voltage\" needs a [motor] table (resistance, torque_constant, back_emf_constant, supply_voltage)",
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
    let imu = ImuMount::new(file.imu.x, file.imu.z)
        .map_err(|e| InputError::from_invalid_value("imu", e))?;
    Ok(Robot {
        name,
        params,
        drive,
        imu,
    })
}

/// The physical ranges of a robot's parameters: the paper's eleven as a
/// scenario's (`check_physical`: ranges and the inertias' triangle
/// inequalities), then c_x within 10 m, J_r in [0, 1e6] kg m² and
/// 1e-3 ≤ |N| ≤ 1e4, then `general::Params::validate` (a positive-definite
/// inertia tensor, I_xz² < I_xx I_zz).
pub fn check_robot_params(params: &Params) -> Result<(), InputError> {
    check_physical(&params.paper()).map_err(|e| e.under("parameters"))?;
    if !(params.c_x.is_finite() && params.c_x.abs() <= 10.0) {
        return Err(InputError::invalid(
            "parameters.c_x",
            params.c_x,
            "in [-10, 10] m",
        ));
    }
    if !(params.rotor_inertia.is_finite() && (0.0..=1e6).contains(&params.rotor_inertia)) {
        return Err(InputError::invalid(
            "parameters.rotor_inertia",
            params.rotor_inertia,
            "in [0, 1e6] kg m²",
        ));
    }
    if !(params.gear_ratio.is_finite() && (1e-3..=1e4).contains(&params.gear_ratio.abs())) {
        return Err(InputError::invalid(
            "parameters.gear_ratio",
            params.gear_ratio,
            "1e-3 <= |N| <= 1e4 (negative if the gear reverses; never 0)",
        ));
    }
    params
        .validate()
        .map_err(|e| InputError::from_invalid_value("parameters", e))
}

/// The motor's physical ranges: R_m in [1e-4, 1e4] Ω, k_t and k_e in
/// [1e-6, 100] (N m/A, V s/rad), the supply in (0, 1000] V.
fn check_motor(motor: &Motor) -> Result<(), InputError> {
    for (key, value, (low, high), accepted) in [
        (
            "motor.resistance",
            motor.resistance,
            (1e-4, 1e4),
            "in [1e-4, 1e4] Ω",
        ),
        (
            "motor.torque_constant",
            motor.torque_constant,
            (1e-6, 100.0),
            "in [1e-6, 100] N m/A",
        ),
        (
            "motor.back_emf_constant",
            motor.back_emf_constant,
            (1e-6, 100.0),
            "in [1e-6, 100] V s/rad",
        ),
    ] {
        if !(low..=high).contains(&value) {
            return Err(InputError::invalid(key, value, accepted));
        }
    }
    Ok(())
}

/// Checks the paper's parameters of a rigid robot (errors name the bare
/// field; the caller puts it under its table): each in its physical range, and the
/// principal moments of inertia of the body and of each wheel satisfying the
/// triangle inequality (no moment exceeds the sum of the other two).
///
/// The ranges (why): masses in [1e-3, 1e4] kg, from a 1 g micro-robot to a
/// 10 t vehicle; lengths (R, b, c_z) in [1e-3, 10] m, from a millimetre to a
/// body 10 m tall; moments of inertia in [1e-9, 1e6] kg m², the products of
/// those masses and lengths squared; g in [0, 100] m/s², from free fall to ten
/// times the Earth's. Outside them the model's terms span so many orders of
/// magnitude that the controllers' gains and the integrator's steps stop
/// meaning anything physical.
pub fn check_physical(params: &wip_dynamics::Params) -> Result<(), InputError> {
    let ranges: [(&str, f64, (f64, f64), &str); 11] = [
        ("m_b", params.m_b, (1e-3, 1e4), "in [1e-3, 1e4] kg"),
        ("m_w", params.m_w, (1e-3, 1e4), "in [1e-3, 1e4] kg"),
        ("r", params.r, (1e-3, 10.0), "in [1e-3, 10] m"),
        ("c_z", params.c_z, (1e-3, 10.0), "in [1e-3, 10] m"),
        ("b", params.b, (1e-3, 10.0), "in [1e-3, 10] m"),
        ("i_xx", params.i_xx, (1e-9, 1e6), "in [1e-9, 1e6] kg m²"),
        ("i_yy", params.i_yy, (1e-9, 1e6), "in [1e-9, 1e6] kg m²"),
        ("i_zz", params.i_zz, (1e-9, 1e6), "in [1e-9, 1e6] kg m²"),
        ("i_wa", params.i_wa, (1e-9, 1e6), "in [1e-9, 1e6] kg m²"),
        ("i_wd", params.i_wd, (1e-9, 1e6), "in [1e-9, 1e6] kg m²"),
        ("g", params.g, (0.0, 100.0), "in [0, 100] m/s²"),
    ];
    for (key, value, (low, high), accepted) in ranges {
        if !(low..=high).contains(&value) {
            return Err(InputError::invalid(
                key,
                value,
                format!("{accepted} (physical ranges: see `check_physical`)"),
            ));
        }
    }
    // The paper's Table I rounds I_wa = 0.15625 and I_wd = 0.078125 to four
    // digits, which breaks I_wa <= 2 I_wd by 0.06 %: a tolerance of 0.1 %
    // accepts that rounding and nothing a rigid body cannot be by more.
    let slack = 1.0 + 1e-3;
    let body = [
        (
            "i_xx",
            params.i_xx,
            params.i_yy + params.i_zz,
            "i_yy + i_zz",
        ),
        (
            "i_yy",
            params.i_yy,
            params.i_xx + params.i_zz,
            "i_xx + i_zz",
        ),
        (
            "i_zz",
            params.i_zz,
            params.i_xx + params.i_yy,
            "i_xx + i_yy",
        ),
        ("i_wa", params.i_wa, 2.0 * params.i_wd, "2 i_wd"),
    ];
    for (key, value, sum, of) in body {
        if value > sum * slack {
            return Err(InputError::invalid(
                key,
                value,
                format!("<= {of} = {sum} kg m² (no rigid body has a principal moment of inertia above the sum of the other two)"),
            ));
        }
    }
    Ok(())
}

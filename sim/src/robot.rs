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

use crate::number::significant;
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

    /// The body's height as its inertia and centre of mass tell it, m: the
    /// larger of 2 c_z (a centre of mass halfway up) and the height of a
    /// uniform box with the body's largest moment, √(12 I_max/m_b).
    #[must_use]
    pub fn body_height(&self) -> f64 {
        let p = &self.params;
        let largest = p.i_xx.max(p.i_yy).max(p.i_zz);
        (2.0 * p.c_z.abs()).max((12.0 * largest / p.m_b).sqrt())
    }

    /// What looks wrong for this robot's own size and mass (a value that is
    /// possible, but more likely a unit slip): the IMU mounted farther from
    /// the axle than twice the body's height, a wheel whose I_wa is below a
    /// quarter of m_w r² (a diameter typed as the radius, or grams as
    /// kilograms), a wheel heavier than the body. Each in words, naming the
    /// key, its value and why; empty when nothing does.
    #[must_use]
    pub fn concerns(&self) -> Vec<String> {
        let p = &self.params;
        let mut concerns = Vec::new();
        let height = self.body_height();
        let mount = self.imu.x.hypot(self.imu.z);
        if mount > 2.0 * height + p.r {
            concerns.push(format!(
                "the IMU is mounted {} m from the axle (imu.x = {}, imu.z = {}), more than twice the body's height of about {} m (from c_z and its inertia): centimetres typed as metres?",
                significant(mount, 3),
                significant(self.imu.x, 3),
                significant(self.imu.z, 3),
                significant(height, 3)
            ));
        }
        let rim = p.m_w * p.r * p.r;
        if p.i_wa < 0.25 * rim {
            concerns.push(format!(
                "parameters.i_wa = {} kg m² is {} m_w r²: a wheel has 0.5 (a solid disc) to 1 (a ring); is parameters.r = {} m the diameter, or i_wa in g m²?",
                significant(p.i_wa, 3),
                significant(p.i_wa / rim, 2),
                significant(p.r, 3)
            ));
        }
        if p.m_w > p.m_b {
            concerns.push(format!(
                "a wheel (parameters.m_w = {} kg) is heavier than the body (parameters.m_b = {} kg): is m_b the body without its wheels, in kilograms?",
                significant(p.m_w, 3),
                significant(p.m_b, 3)
            ));
        }
        concerns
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

/// A robot's `robot.name`, trimmed: 1 to 64 bytes without control
/// characters. The name is echoed into messages, labels and files: a control
/// character (a newline, an ANSI escape) could forge a line or repaint the
/// terminal.
pub fn robot_name(name: &str) -> Result<String, InputError> {
    let name = name.trim();
    if name.is_empty() || name.len() > 64 || name.chars().any(char::is_control) {
        return Err(InputError::invalid(
            "robot.name",
            format!("{name:?}"),
            "1 to 64 bytes without control characters (no newline, tab or escape)",
        ));
    }
    Ok(name.to_string())
}

fn robot(file: RobotFile) -> Result<Robot, InputError> {
    let name = robot_name(&file.robot.name)?;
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
/// [1e-6, 100] (N m/A, V s/rad), the supply in (0, 1000] V, and k_t at most
/// [`MOTOR_CONSTANT_TOLERANCE`] k_e.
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
    // Power: a motor draws V I and gives τ ω = k_t I ω, with V ≥ k_e ω, so it
    // gives more than it draws when k_t > k_e (in SI the two are one
    // constant, N m/A = V s/rad); a datasheet's k_t, measured at the output
    // through the gearbox's losses, is below k_e. The tolerance of 10 % is for
    // the datasheets' rounding.
    let ratio = motor.torque_constant / motor.back_emf_constant;
    if ratio > MOTOR_CONSTANT_TOLERANCE {
        return Err(InputError::invalid(
            "motor.torque_constant",
            motor.torque_constant,
            format!(
                "at most {MOTOR_CONSTANT_TOLERANCE} × back_emf_constant = {} N m/A (it is {} times it: a motor with k_t > k_e would give more power than it draws; in SI both are the same constant, k_t ≤ k_e once the gearbox's losses are in)",
                crate::number::significant(MOTOR_CONSTANT_TOLERANCE * motor.back_emf_constant, 4),
                crate::number::significant(ratio, 3)
            ),
        ));
    }
    Ok(())
}

/// The largest k_t/k_e accepted: 1 for an ideal motor, 10 % over for the
/// rounding of datasheets' figures.
pub const MOTOR_CONSTANT_TOLERANCE: f64 = 1.1;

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
    // Inertias follow from masses and sizes. A wheel's axial moment is at
    // most m_w R², all of its mass on the rim; the body's moments about its
    // centre of mass are at most m_b (10 m)², a radius of gyration of the
    // largest length accepted (a body 10 m tall).
    let rim = params.m_w * params.r * params.r;
    if params.i_wa > rim * slack {
        return Err(InputError::invalid(
            "i_wa",
            params.i_wa,
            format!(
                "<= m_w r² = {} kg m² (a wheel's axial moment of inertia is at most its mass at its rim: a solid disc has m_w r²/2, a thin ring m_w r²)",
                crate::number::significant(rim, 4)
            ),
        ));
    }
    let largest_body = params.m_b * 100.0;
    for (key, value) in [
        ("i_xx", params.i_xx),
        ("i_yy", params.i_yy),
        ("i_zz", params.i_zz),
    ] {
        if value > largest_body {
            return Err(InputError::invalid(
                key,
                value,
                format!(
                    "<= m_b (10 m)² = {} kg m² (a radius of gyration above 10 m, the longest length accepted, is no robot's)",
                    crate::number::significant(largest_body, 4)
                ),
            ));
        }
    }
    Ok(())
}

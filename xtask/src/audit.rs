//! `cargo xtask audit --robot FILE`: the paper's claims at one robot's
//! parameters. The sign claims of Section V and f_ss's symmetry are proven
//! exactly at the robot's numbers (`wip_verify::robot`); f_ss's range, the
//! largest feasible pitch reference and the motors' figures are computed on
//! the emitted general model (numbers, marked as such).

use std::fmt::Write as _;
use std::path::Path;

use wip_derive::feedback::derive_feedback;
use wip_derive::{derive, Variant};
use wip_dynamics::general;
use wip_sim::robot::{robot_from_file, Drive, Robot};
use wip_verify::robot::audit_robot;

use crate::TaskError;

/// Points of the pitch grid on (−π/2, π/2) for the numeric claims.
const GRID: usize = 20_000;

/// The numeric facts of f_ss(α, 0) on the grid: whether α f_ss(α) > 0 away
/// from 0, the first pitch α* in (0, π/2) past which f_ss stops increasing
/// (the largest pitch reference that still asks for more acceleration), and
/// f_ss(±α*).
struct SteadyAcceleration {
    sign_holds: bool,
    peak_pitch: f64,
    range: (f64, f64),
    monotone_on_domain: bool,
}

fn steady_acceleration(model: &general::Model) -> SteadyAcceleration {
    let half_pi = core::f64::consts::FRAC_PI_2;
    let pitch = |i: usize| -half_pi + half_pi * 2.0 * (i as f64 + 0.5) / GRID as f64;
    let values: Vec<(f64, f64)> = (0..GRID)
        .map(|i| (pitch(i), model.f_ss(pitch(i), 0.0)))
        .collect();
    let sign_holds = values
        .iter()
        .filter(|(a, _)| a.abs() > 1e-9)
        .all(|(a, f)| a * f > 0.0);
    let monotone_on_domain = values.windows(2).all(|w| w[1].1 > w[0].1);
    let positive: Vec<&(f64, f64)> = values.iter().filter(|(a, _)| *a > 0.0).collect();
    let peak = positive
        .windows(2)
        .find(|w| w[1].1 <= w[0].1)
        .map_or(half_pi, |w| w[0].0);
    SteadyAcceleration {
        sign_holds,
        peak_pitch: peak,
        range: (model.f_ss(-peak, 0.0), model.f_ss(peak, 0.0)),
        monotone_on_domain,
    }
}

fn row(report: &mut String, id: &str, claim: &str, verdict: &str, method: &str, detail: &str) {
    let _ = writeln!(
        report,
        "| `{id}` | {claim} | {verdict} | {method} | {} |",
        detail.replace('|', "\\|")
    );
}

fn verdict(holds: bool) -> &'static str {
    if holds {
        "holds"
    } else {
        "fails"
    }
}

/// The report for `robot`, as Markdown.
fn report(robot: &Robot) -> Result<String, TaskError> {
    let failed = |e: String| TaskError::Failed(e);
    let model = derive(Variant::General).map_err(|e| failed(format!("deriving the model: {e}")))?;
    let feedback =
        derive_feedback(&model).map_err(|e| failed(format!("deriving the feedback: {e}")))?;
    let p = robot.params;
    let values: Vec<_> = wip_derive::variables::parameters()
        .zip(p.fields())
        .map(|((parameter, variable), (field, value))| {
            debug_assert_eq!(parameter.field, field);
            (variable, value)
        })
        .collect();
    let exact = audit_robot(&feedback, &values)
        .map_err(|e| failed(format!("the exact claims at the robot: {e}")))?;
    let emitted = general::Model::new(&p).map_err(|e| failed(e.to_string()))?;
    let steady = steady_acceleration(&emitted);

    let mut report = String::new();
    let _ = writeln!(report, "# The paper's claims at `{}`\n", robot.name);
    let kind = if robot.is_paper_model() {
        "the paper model's case (c_x = I_xz = J_r = 0, N = 1)"
    } else {
        "the general model"
    };
    let _ = writeln!(
        report,
        "Model: {kind}. Exact verdicts substitute the robot's numbers as the decimals they are written in; numeric ones use the emitted model on {GRID} pitches of (-pi/2, pi/2).\n"
    );
    let _ = writeln!(report, "| id | claim | verdict | method | at this robot |");
    let _ = writeln!(report, "|---|---|---|---|---|");
    for v in &exact {
        row(
            &mut report,
            v.id,
            v.claim,
            verdict(v.holds),
            "exact",
            &v.detail,
        );
    }
    row(
        &mut report,
        "eq55.sign",
        "alpha_r f_ss(alpha_r) > 0 for alpha_r != 0 (the Lyapunov argument (55)-(58))",
        verdict(steady.sign_holds),
        "numeric",
        "on every grid pitch but 0",
    );
    row(
        &mut report,
        "V.f_ss_monotone",
        "f_ss(alpha) is monotonic on (-pi/2, pi/2) (Fig. 2)",
        verdict(steady.monotone_on_domain),
        "numeric",
        &if steady.monotone_on_domain {
            "f_ss increases on every step of the grid".to_string()
        } else {
            format!(
                "f_ss increases up to alpha* = {:.2} deg and decreases beyond",
                steady.peak_pitch.to_degrees()
            )
        },
    );
    let _ = writeln!(report);
    let _ = writeln!(
        report,
        "- The largest feasible pitch reference |alpha_r| (f_ss still increasing): {}; f_ss there spans [{:.4}, {:.4}] m/s^2, the steady accelerations the velocity and position laws can ask for.",
        if steady.monotone_on_domain {
            "every pitch below pi/2 (f_ss increases on all of (-pi/2, pi/2))".to_string()
        } else {
            format!("{:.2} deg", steady.peak_pitch.to_degrees())
        },
        steady.range.0,
        steady.range.1
    );
    let _ = writeln!(
        report,
        "- The upright pitch: {:.4} deg (tan alpha = -c_x/c_z); the paper's controllers balance about 0.",
        general::upright_pitch(&p).to_degrees() + 0.0
    );
    let reflected = p.gear_ratio * p.gear_ratio * p.rotor_inertia;
    let _ = writeln!(
        report,
        "- The rotors: N^2 J_r = {reflected:.4e} kg m^2 ({:.2} times the wheel's I_wa); they add 2 J_r N = {:.4e} to g1[5]'s inertia term and 2 R J_r (1 - N) = {:.4e} to g1[6]; g1[6] < 0 at c_x = 0 needs 2 J_r (N - 1) = {:.4e} < I_yy + M_b c_z^2 = {:.4e}.",
        reflected / p.i_wa,
        2.0 * p.rotor_inertia * p.gear_ratio,
        2.0 * p.r * p.rotor_inertia * (1.0 - p.gear_ratio),
        2.0 * p.rotor_inertia * (p.gear_ratio - 1.0),
        p.i_yy + p.m_b * p.c_z * p.c_z
    );
    let _ = writeln!(
        report,
        "- The IMU: mounted at x = {} m, z = {} m in the body frame from the axle's midpoint ({} m from it; the body is about {} m tall by its c_z and inertia).",
        robot.imu.x,
        robot.imu.z,
        wip_sim::number::significant(robot.imu.x.hypot(robot.imu.z), 3),
        wip_sim::number::significant(robot.body_height(), 3)
    );
    for concern in robot.concerns() {
        let _ = writeln!(report, "- **Looks wrong:** {concern}");
    }
    match robot.drive {
        Drive::Torque => {
            let _ = writeln!(
                report,
                "- Drive: torque (the commanded wheel torques are applied)."
            );
        }
        Drive::Voltage(motor) => {
            let n = p.gear_ratio;
            let stall = motor.stall_torque(n);
            let damping = motor.back_emf_damping(n);
            let free_rate = motor.supply_voltage / (motor.back_emf_constant * n.abs());
            let _ = writeln!(
                report,
                "- Drive: voltage, {} V supply. At the wheel: stall torque N k_t V_s/R_m = {stall:.4} N m, back-EMF damping N^2 k_t k_e/R_m = {damping:.4e} N m s/rad, free-running rate V_s/(k_e N) = {free_rate:.2} rad/s, a top speed of R V_s/(k_e N) = {:.3} m/s without friction.",
                motor.supply_voltage,
                p.r * free_rate
            );
        }
    }
    Ok(report)
}

/// Prints the report of the robot file at `path`.
pub fn task_audit(path: &Path) -> Result<(), TaskError> {
    let robot = robot_from_file(path).map_err(|e| TaskError::Usage(e.to_string()))?;
    let report = report(&robot)?;
    print!("{report}");
    Ok(())
}

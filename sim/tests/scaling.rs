//! The built-in scenarios scaled to a robot (`Scenario::set_robot`): every
//! factor is 1 on Table I's robot files, whatever their c_z; on a small
//! geared robot the lengths, speeds, claims and the LQR's and the parking
//! law's defaults follow the robot; a scenario file is never scaled.

use std::path::{Path, PathBuf};

use wip_control::lqr_velocity::LqrWeights;
use wip_control::parking::ParkingGains;
use wip_dynamics::state;
use wip_sim::claim::Claim;
use wip_sim::controller::ControllerSpec;
use wip_sim::robot::{robot_from_file, Robot};
use wip_sim::scenario::{built_in, RobotScaling, Scenario};

fn robot(name: &str) -> Robot {
    let path: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../robots")
        .join(name);
    robot_from_file(&path).unwrap()
}

fn on(name: &str, robot_file: &str) -> Scenario {
    let mut scenario = built_in(name).unwrap();
    scenario.set_robot(&robot(robot_file), false).unwrap();
    scenario
}

fn scaling(scenario: &Scenario, run: &str) -> RobotScaling {
    scenario
        .scaling
        .as_ref()
        .unwrap()
        .iter()
        .find(|(name, _)| name == run)
        .unwrap()
        .1
}

#[test]
fn table_i_robot_files_scale_nothing_but_the_lqrs_torque_tolerance_with_c_z() {
    for name in ["fig3", "fig4", "fig7", "lqr", "position"] {
        assert!(on(name, "table-i.toml").scaling.is_none(), "{name}");
        for (file, multiple) in [("table-i-cz-2R.toml", 2.0), ("table-i-cz-3R.toml", 3.0)] {
            let scaled = on(name, file);
            let mut unscaled = built_in(name).unwrap();
            unscaled.scale_to_robot = false;
            unscaled.set_robot(&robot(file), false).unwrap();
            for (run, plain) in scaled.runs.iter().zip(&unscaled.runs) {
                let s = scaling(&scaled, &run.name);
                assert_eq!((s.length, s.speed, s.rate), (1.0, 1.0, 1.0));
                // m_b g c_z over Table I's at c_z = R, to rounding.
                assert!(
                    (s.torque - multiple).abs() < 1e-15 * multiple,
                    "{name} on {file}"
                );
                match run.controller {
                    ControllerSpec::Lqr { weights, .. } => assert_eq!(
                        weights,
                        LqrWeights::scaled(1.0, 1.0, 1.0, s.torque),
                        "{name} on {file}"
                    ),
                    _ => assert_eq!(run, plain, "{name} on {file}"),
                }
            }
        }
    }
}

#[test]
fn fig7_on_the_balboa_starts_and_parks_at_its_scale() {
    let scenario = on("position", "balboa.toml");
    let paper = &scenario.runs[0];
    let parking = &scenario.runs[1];
    let s = scaling(&scenario, &parking.name);
    // The wheels' radius over Table I's.
    assert_eq!(s.length, 0.04 / 0.25);
    // √length: 0.25 m/s is far below half the Balboa's top speed.
    assert_eq!(s.speed, s.length.sqrt());
    assert_eq!(s.rate, s.speed / s.length);
    let rho = paper.initial[state::X_O].hypot(paper.initial[state::Y_O]);
    assert!((rho - 2.5 * s.length).abs() < 1e-12, "ρ(0) = {rho}");
    assert_eq!(paper.initial[state::SPEED], 0.25 * s.speed);
    assert_eq!(paper.initial[state::YAW_RATE], 0.1 * s.rate);
    let Claim::Position { rho_bound, .. } = paper.claim else {
        panic!("a position claim");
    };
    assert_eq!(rho_bound, 0.45 * s.length);
    let ControllerSpec::Parking { gains, .. } = parking.controller else {
        panic!("the parking law");
    };
    assert_eq!(gains, ParkingGains::scaled(s.length, s.speed, s.rate));
    assert_eq!(gains.max_speed, 0.3 * s.speed);
    // Parked is within 1 cm on every robot.
    let Claim::Position { rho_bound, .. } = parking.claim else {
        panic!("a position claim");
    };
    assert_eq!(rho_bound, 0.01);
}

#[test]
fn fig4_on_a_small_robot_asks_half_its_top_speed_within_its_torque() {
    let scenario = on("lqr", "small-gearmotor.toml");
    let run = scenario
        .runs
        .iter()
        .find(|run| run.name == "lqr-fig4")
        .unwrap();
    let s = scaling(&scenario, &run.name);
    let top = s.top_speed.expect("a voltage drive has a top speed");
    let ControllerSpec::Lqr {
        weights,
        target,
        pitch_limit,
    } = run.controller
    else {
        panic!("the LQR");
    };
    // 7 m/s becomes half the top speed.
    assert!((target.speed - 0.5 * top).abs() < 1e-12 * top);
    assert_eq!(
        weights,
        LqrWeights::scaled(s.length, s.speed, s.rate, s.torque)
    );
    // The torque tolerance follows m_b g r: a few hundredths of a N m here.
    let tolerance = 1.0 / weights.torque.sqrt();
    assert!(tolerance > 0.005 && tolerance < 0.05, "{tolerance} N m");
    // Its 45° pitch bound is lowered to a lean the motors can hold.
    let lean = scaling(&scenario, "fig4-am-20").pitch_limit.unwrap();
    assert!(lean < std::f64::consts::FRAC_PI_4);
    assert!(pitch_limit <= lean);
    let paper_45 = on("fig4", "small-gearmotor.toml");
    let ControllerSpec::Velocity { alpha_m, gains, .. } = paper_45.runs[1].controller else {
        panic!("the paper's law");
    };
    assert_eq!(alpha_m, lean);
    assert_eq!(gains, wip_control::velocity::VelocityGains::table_i(lean));
}

#[test]
fn a_scenario_file_keeps_its_own_speeds_on_a_robot() {
    let text = "controller = \"velocity\"\nhorizon = 1.0\n[initial]\nv = 0.5\n[velocity]\nspeed = 1.0\nheading = 0.0\nalpha_m = 0.3\n";
    let mut scenario = wip_sim::scenario::file::from_toml(text, "mine").unwrap();
    scenario.set_robot(&robot("balboa.toml"), false).unwrap();
    assert!(scenario.scaling.is_none());
    let ControllerSpec::Velocity { target, .. } = scenario.runs[0].controller else {
        panic!("the velocity controller");
    };
    assert_eq!(target.speed, 1.0);
    assert_eq!(scenario.runs[0].initial[state::SPEED], 0.5);
}

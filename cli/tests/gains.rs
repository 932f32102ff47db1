//! `wip gains`: the report parses as TOML, and holds what the firmware
//! applies: the LQR's designed gain K as the controller has it, the cascade's
//! gains in degrees as in SI, the torque-to-duty map of the Balboa's motors;
//! bad input exits 2 with nothing written.

use std::path::Path;
use std::process::Command;

use wip_control::lqr_velocity::LqrVelocityController;
use wip_sim::controller::ControllerSpec;
use wip_sim::scenario::resolve;

fn wip(arguments: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_wip"))
        .args(arguments)
        .output()
        .expect("wip runs")
}

fn report(arguments: &[&str]) -> toml::Table {
    let mut all = vec!["gains"];
    all.extend_from_slice(arguments);
    let output = wip(&all);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout)
        .unwrap()
        .parse::<toml::Table>()
        .expect("the report is TOML")
}

fn number(table: &toml::Table, section: &str, key: &str) -> f64 {
    table[section][key]
        .as_float()
        .unwrap_or_else(|| panic!("[{section}] {key} is not a float"))
}

#[test]
fn the_lqr_report_holds_the_gain_matrix_the_controller_applies() {
    let table = report(&["--controller", "lqr"]);
    let scenario = resolve("lqr").unwrap();
    let name = table["run"]["run"].as_str().unwrap();
    let run = scenario.runs.iter().find(|run| run.name == name).unwrap();
    let ControllerSpec::Lqr {
        weights,
        pitch_limit,
        target,
    } = run.controller
    else {
        panic!("the reported run `{name}` is the LQR's");
    };
    let model = run.simulation.design_model().unwrap();
    let lqr = LqrVelocityController::with_model(
        &model,
        weights,
        target,
        pitch_limit,
        run.simulation.sample_period,
    )
    .unwrap();
    for (row, key) in ["k_right", "k_left"].iter().enumerate() {
        let entries = table["lqr"][*key].as_array().unwrap();
        assert_eq!(entries.len(), 6);
        for (j, entry) in entries.iter().enumerate() {
            assert_eq!(
                entry.as_float().unwrap(),
                lqr.gain()[(row, j)],
                "{key}[{j}]"
            );
        }
    }
    assert_eq!(table["lqr"]["state"].as_array().unwrap().len(), 6);
    let (pitch, torque) = lqr.ramp_feedforward();
    assert_eq!(number(&table, "lqr", "alpha_ff"), pitch);
    assert_eq!(number(&table, "lqr", "tau_ff"), torque);
    assert_eq!(
        number(&table, "run", "sample_period"),
        run.simulation.sample_period
    );
    // Table I's robot is driven in torque: no duty map.
    assert!(table.get("motor_map").is_none());
}

#[test]
fn the_cascade_report_on_the_balboa_gives_degrees_and_the_duty_map() {
    let balboa = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/balboa.toml");
    let table = report(&[
        "--controller",
        "cascade",
        "--robot",
        balboa.to_str().unwrap(),
    ]);
    let degree = std::f64::consts::PI / 180.0;
    for (si, per_degree) in [
        ("angle_p", "angle_p_per_degree"),
        ("angle_d", "angle_d_per_degree"),
        ("heading_p", "heading_p_per_degree"),
    ] {
        let (a, b) = (
            number(&table, "cascade", si),
            number(&table, "cascade", per_degree),
        );
        assert!(
            (b - a * degree).abs() <= 1e-15 * a.abs(),
            "{si}: {a} against {b}"
        );
    }
    assert!(number(&table, "cascade", "angle_p") > 0.0);
    let robot = wip_sim::robot::robot_from_file(&balboa).unwrap();
    let motor = match robot.drive {
        wip_sim::plant::Drive::Voltage(motor) => motor,
        wip_sim::plant::Drive::Torque => panic!("the Balboa is driven in volts"),
    };
    let ratio = robot.params.gear_ratio;
    let duty_per_torque = number(&table, "motor_map", "duty_per_torque");
    let expected = motor.resistance / (ratio * motor.torque_constant) / motor.supply_voltage;
    assert!((duty_per_torque - expected).abs() <= 1e-15 * expected);
    // The stall torque is where the duty per torque reaches a full duty.
    let stall = number(&table, "motor_map", "stall_torque");
    assert!((stall * duty_per_torque - 1.0).abs() < 1e-12);
}

#[test]
fn the_report_is_written_to_its_file_and_bad_input_writes_nothing() {
    let dir = std::env::temp_dir().join(format!("wip-gains-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("gains.toml");
    let output = wip(&[
        "gains",
        "--controller",
        "velocity",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert!(output.status.success());
    let text = std::fs::read_to_string(&file).unwrap();
    let table: toml::Table = text.parse().unwrap();
    assert!(number(&table, "velocity", "k_a") > 0.0);
    let bad = dir.join("bad.toml");
    for (arguments, expected) in [
        (
            vec!["--controller", "lqr", "--scenario", "fig7"],
            "has no run of that controller",
        ),
        (vec!["--controller", "pid"], "'pid'"),
        (
            vec!["--controller", "velocity", "--robot", "no-such-robot.toml"],
            "no-such-robot.toml",
        ),
    ] {
        let mut all = vec!["gains", "--out", bad.to_str().unwrap()];
        all.extend(arguments.iter().copied());
        let output = wip(&all);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{arguments:?}: {stderr}");
        assert!(stderr.contains(expected), "{arguments:?}: {stderr}");
        assert!(!bad.exists());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

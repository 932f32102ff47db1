//! Robot files (`robots/*.toml`) on the command line: the paper's robot
//! reproduces the built-in runs byte for byte, and every kind of bad robot
//! file exits 2 naming its key and range, with nothing written.

mod common;

use std::path::PathBuf;

use common::{files, scratch, wip};

fn robot(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../robots")
        .join(name)
}

fn simulate(scenario: &str, extra: &[&str], tag: &str) -> PathBuf {
    let out = scratch(tag);
    let mut arguments = vec!["simulate", scenario, "--out", out.to_str().unwrap()];
    arguments.extend_from_slice(extra);
    let (code, _, stderr) = wip(&arguments);
    assert_eq!(code, 0, "{scenario} {extra:?}: {stderr}");
    out
}

#[test]
fn the_table_i_robot_files_reproduce_the_built_in_runs_byte_for_byte() {
    // Each built-in run against the robot file with its c_z. On one robot,
    // Fig. 3's two set-ups (c_z = R and 3R) are one run, `fig3-cz`.
    for (scenario, file, csvs) in [
        (
            "fig3",
            "table-i.toml",
            &[("fig3-cz-R.csv", "fig3-cz.csv")][..],
        ),
        (
            "fig3",
            "table-i-cz-3R.toml",
            &[("fig3-cz-3R.csv", "fig3-cz.csv")][..],
        ),
        (
            "fig4",
            "table-i.toml",
            &[
                ("fig4-am-20.csv", "fig4-am-20.csv"),
                ("fig4-am-45.csv", "fig4-am-45.csv"),
            ][..],
        ),
        (
            "fig7",
            "table-i-cz-2R.toml",
            &[("fig7.csv", "fig7.csv")][..],
        ),
        // The LQR's default weights, scaled to a robot, are Table I's on
        // Table I's robot.
        (
            "lqr",
            "table-i.toml",
            &[("lqr-fig3-cz-R.csv", "lqr-fig3-cz.csv")][..],
        ),
    ] {
        let plain = simulate(scenario, &[], "plain");
        let path = robot(file);
        let with_robot = simulate(scenario, &["--robot", path.to_str().unwrap()], "robot");
        for (plain_csv, robot_csv) in csvs {
            let a = std::fs::read(plain.join(plain_csv)).unwrap();
            let b = std::fs::read(with_robot.join(robot_csv)).unwrap();
            assert!(a == b, "{scenario} {plain_csv} differs through {file}");
        }
    }
    // And a robot that is not Table I changes the run: the test can fail.
    let plain = simulate("fig3", &[], "plain");
    let path = robot("table-i-cz-3R.toml");
    let other = simulate("fig3", &["--robot", path.to_str().unwrap()], "other");
    assert_ne!(
        std::fs::read(plain.join("fig3-cz-R.csv")).unwrap(),
        std::fs::read(other.join("fig3-cz.csv")).unwrap()
    );
}

#[test]
fn every_built_in_scenario_runs_scaled_on_a_small_geared_robot() {
    // The Balboa and a 0.5 kg robot on 30:1 gearmotors: Fig. 4's 7 m/s, Fig.
    // 7's 2.5 m and Table I's LQR tolerances would not fit them unscaled.
    for file in ["balboa.toml", "small-gearmotor.toml"] {
        let path = robot(file);
        for scenario in ["fig3", "fig4", "fig7", "lqr", "position"] {
            let out = simulate(scenario, &["--robot", path.to_str().unwrap()], "scaled");
            let summary: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                    .unwrap();
            let scaled = summary["configuration"]["scaled_to_robot"]
                .as_array()
                .unwrap_or_else(|| panic!("{scenario} on {file}: no scaled_to_robot"));
            assert!(!scaled.is_empty());
            for run in scaled {
                let length = run["length"].as_f64().unwrap();
                assert!(length < 0.2, "{scenario} on {file}: {run}");
            }
        }
    }
}

#[test]
fn a_robot_labels_the_runs_it_merges_with_its_own_values() {
    // Fig. 3 on one robot: one run, labelled with the robot's c_z, never
    // "c_z = 3R" for a robot whose c_z is R.
    let path = robot("table-i.toml");
    let out = simulate("fig3", &["--robot", path.to_str().unwrap()], "labels");
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(!summary.contains("3R"), "{summary}");
    assert!(summary.contains("\"c_z = 0.25\""), "{summary}");
    assert!(!out.join("fig3-cz-R.csv").exists());
}

/// The paper's robot file with `from` replaced by `to`.
fn edited(from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(robot("table-i.toml")).unwrap();
    assert!(text.contains(from), "{from}");
    text.replacen(from, to, 1)
}

const MOTOR: &str = "[motor]\nresistance = 3.75\ntorque_constant = 0.0013\nback_emf_constant = 0.0017\nsupply_voltage = 7.2\n";

#[test]
fn bad_robot_files_exit_2_naming_the_key_and_write_nothing() {
    let voltage = edited("drive = \"torque\"", "drive = \"voltage\"");
    let cases: Vec<(&str, String, &str)> = vec![
        ("missing key", edited("m_b = 35.0\n", ""), "m_b"),
        (
            "unknown key",
            edited("m_b = 35.0", "m_b = 35.0\nmass = 3.0"),
            "mass",
        ),
        (
            "unknown table",
            edited("[imu]", "[wheels]\nr = 1.0\n[imu]"),
            "wheels",
        ),
        (
            "negative mass",
            edited("m_b = 35.0", "m_b = -35.0"),
            "parameters.m_b",
        ),
        (
            "gear ratio 0",
            edited("gear_ratio = 1.0", "gear_ratio = 0.0"),
            "parameters.gear_ratio",
        ),
        (
            "negative rotor inertia",
            edited("rotor_inertia = 0.0", "rotor_inertia = -1e-6"),
            "parameters.rotor_inertia",
        ),
        (
            "triangle inequality",
            edited("i_xx = 2.1073", "i_xx = 3.0"),
            "parameters.i_xx",
        ),
        (
            "inertia tensor not positive definite",
            edited("i_xz = 0.0", "i_xz = 1.2"),
            "parameters.i_xz",
        ),
        (
            "unknown drive",
            edited("drive = \"torque\"", "drive = \"pwm\""),
            "robot.drive",
        ),
        ("voltage drive without a motor", voltage.clone(), "[motor]"),
        (
            "negative resistance",
            format!("{voltage}\n{}", MOTOR.replace("3.75", "-3.75")),
            "motor.resistance",
        ),
        (
            "zero supply",
            format!("{voltage}\n{}", MOTOR.replace("7.2", "0.0")),
            "motor.supply_voltage",
        ),
        (
            "a motor on a torque-driven robot",
            format!("{}\n{MOTOR}", edited("x = 0.0", "x = 0.0")),
            "[motor]",
        ),
        ("a mount 20 m away", edited("z = 0.3", "z = 20.0"), "imu.z"),
        ("a NaN wheel", edited("r = 0.25", "r = nan"), "parameters.r"),
    ];
    for (what, text, key) in cases {
        let dir = scratch("bad-robot");
        let file = dir.join("robot.toml");
        std::fs::write(&file, text).unwrap();
        let out = dir.join("out");
        let (code, _, stderr) = wip(&[
            "simulate",
            "fig3",
            "--robot",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{what}: {stderr}");
        assert!(stderr.contains(key), "{what}: `{key}` not in {stderr}");
        assert!(files(&out).is_empty(), "{what}: wrote {:?}", files(&out));
    }
    // --ignore-rotor needs a robot.
    let out = scratch("ignore-rotor");
    let (code, _, stderr) = wip(&[
        "simulate",
        "fig3",
        "--ignore-rotor",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--robot"), "{stderr}");
    // A missing file names itself.
    let (code, _, stderr) = wip(&[
        "simulate",
        "fig3",
        "--robot",
        "no-such-robot.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("no-such-robot.toml"), "{stderr}");
}

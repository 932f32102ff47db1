//! `wip excite`, `wip simulate --log` and `wip identify`: a robot identified
//! from its own simulated log, and every bad input refused with exit 2,
//! naming the row or key, nothing written.

#[allow(dead_code)]
mod common;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use common::{scratch, wip};

const KNOWN_TABLE_I: &str = "[robot]\nname = \"Table I\"\ndrive = \"torque\"\n[parameters]\nm_b = 35.0\nm_w = 5.0\nr = 0.25\nb = 0.2\ng = 9.81\n[imu]\nx = 0.0\nz = 0.3\n[encoders]\ncounts_per_revolution = 1024\n";

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn robot_file() -> String {
    format!("{}/../robots/table-i.toml", env!("CARGO_MANIFEST_DIR"))
}

/// `wip excite` for `known` over `duration` s, then `wip simulate` of its
/// scenario on Table I's robot with the default sensors, the EKF and
/// `--log`, in `dir`: the log's path.
fn excite_and_log(dir: &Path, known: &Path, duration: &str) -> PathBuf {
    let references = dir.join("references");
    let (code, _, err) = wip(&[
        "excite",
        "--known",
        known.to_str().unwrap(),
        "--out",
        references.to_str().unwrap(),
        "--duration",
        duration,
    ]);
    assert_eq!(code, 0, "{err}");
    let logs = dir.join("logs");
    let (code, _, err) = wip(&[
        "simulate",
        references.join("excite.toml").to_str().unwrap(),
        "--robot",
        &robot_file(),
        "--estimator",
        "ekf",
        "--log",
        "--out",
        logs.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    logs.join("excite.log.csv")
}

/// An excited log of Table I's robot, made once: (the known file, the log).
fn excited() -> &'static (PathBuf, PathBuf) {
    static LOG: OnceLock<(PathBuf, PathBuf)> = OnceLock::new();
    LOG.get_or_init(|| {
        let dir = scratch("identify-excited");
        let known = write(&dir, "known.toml", KNOWN_TABLE_I);
        let log = excite_and_log(&dir, &known, "40");
        (known, log)
    })
}

fn identification(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("identification.json")).unwrap())
        .unwrap()
}

#[test]
fn identify_recovers_table_i_from_a_log_driven_by_wip_excite() {
    let (known, log) = excited();
    // A second, shorter excitation (other references) to validate on.
    let validation_log = excite_and_log(&scratch("identify-validation"), known, "20");
    let out = scratch("identify-table-i").join("out");
    let (code, stdout, err) = wip(&[
        "identify",
        "--known",
        known.to_str().unwrap(),
        "--log",
        log.to_str().unwrap(),
        "--validate",
        validation_log.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}\n{err}");
    let report = identification(&out);
    // One sample ahead the identified model predicts every channel within
    // 5 % of its spread on a log it never saw.
    let one_step = report["validation"]["one_step"].as_array().unwrap();
    assert!(
        one_step
            .iter()
            .all(|e| e.as_f64().is_some_and(|e| e < 0.05)),
        "{}",
        report["validation"]
    );
    let physical = report["physical"].as_array().unwrap();
    let value = |key: &str| physical.iter().find(|p| p["key"] == key).unwrap();
    // Each within its tolerance of Table I's value and within 3 σ of it.
    for (key, truth, tolerance) in [
        ("c_z", 0.25, 0.005),
        ("i_yy", 1.8229, 0.005),
        ("i_wa", 0.1563, 0.02),
    ] {
        let p = value(key);
        let estimate = p["value"].as_f64().unwrap();
        let sigma = p["sigma"].as_f64().unwrap();
        assert_eq!(p["status"], "identified", "{key}: {p}");
        assert!(
            ((estimate - truth) / truth).abs() < tolerance
                && (estimate - truth).abs() < 3.0 * sigma,
            "{key} = {estimate} ± {sigma}, truth {truth}"
        );
    }
    // I_xx and I_zz are identifiable only with I_wd, which is not.
    assert_eq!(value("i_wd")["status"], "only in combination");
    // The robot file it writes is one the simulator accepts.
    let robot = out.join("robot.toml");
    let again = scratch("identify-table-i-again");
    let (code, _, err) = wip(&[
        "simulate",
        "fig3",
        "--robot",
        robot.to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn a_voltage_drive_without_the_motors_resistance_is_identified_only_up_to_one_factor() {
    let (_, log) = excited();
    let dir = scratch("identify-unscaled");
    // The same log read as volts: the fit runs, but the scale is not fixed.
    let known = write(
        &dir,
        "known.toml",
        &KNOWN_TABLE_I
            .replace("drive = \"torque\"", "drive = \"voltage\"")
            .replace(
                "[imu]",
                "[motor]\nsupply_voltage = 1000.0\ntorque_constant = 0.1\n[imu]",
            ),
    );
    let out = dir.join("out");
    // A robot file left by an earlier identification in the same directory.
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("robot.toml"), "stale").unwrap();

    let (code, _, err) = wip(&[
        "identify",
        "--known",
        known.to_str().unwrap(),
        "--log",
        log.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 3, "{err}");
    assert!(err.contains("motor.resistance"), "{err}");
    assert!(!out.join("robot.toml").exists());
    assert_eq!(identification(&out)["scale_fixed"], false);
}

#[test]
fn a_saturated_stretch_is_dropped_and_reported() {
    let (known, log) = excited();
    let text = std::fs::read_to_string(log).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    // gyro_y held at a full scale of 5 rad/s (beyond the log's every
    // reading) from row 5000 to 5400.
    for line in lines.iter_mut().skip(5000).take(400) {
        let mut fields: Vec<String> = line.split(',').map(str::to_string).collect();
        fields[2] = "5".to_string();
        *line = fields.join(",");
    }
    let dir = scratch("identify-saturated");
    let clipped = write(&dir, "clipped.csv", &(lines.join("\n") + "\n"));
    let out = dir.join("out");
    let (code, _, err) = wip(&[
        "identify",
        "--known",
        known.to_str().unwrap(),
        "--log",
        clipped.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("gyro_y sat at 5"), "{err}");
    let saturations = &identification(&out)["logs"][0]["saturations"];
    assert_eq!(saturations.as_array().unwrap().len(), 1, "{saturations}");
}

/// `wip identify` on `known` and `log` exits 2 with `expected` in its
/// message and writes nothing.
fn refused(dir: &Path, case: &str, known: &Path, log: &Path, expected: &str) {
    let out = dir.join(format!("out-{}", case.replace(' ', "-")));
    let (code, _, err) = wip(&[
        "identify",
        "--known",
        known.to_str().unwrap(),
        "--log",
        log.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{case}: {err}");
    assert!(err.contains(expected), "{case}: {err}");
    assert!(!out.exists(), "{case}: something was written");
}

#[test]
fn bad_logs_and_known_files_exit_2_naming_the_row_or_key_with_nothing_written() {
    let (known, log) = excited();
    let dir = scratch("identify-hostile");
    let text = std::fs::read_to_string(log).unwrap();
    let header = text.lines().next().unwrap();
    let body: Vec<&str> = text.lines().skip(1).collect();
    let with_row = |row: usize, edit: &dyn Fn(&mut Vec<String>)| {
        let mut lines: Vec<String> = body.iter().map(|l| l.to_string()).collect();
        let mut fields: Vec<String> = lines[row].split(',').map(str::to_string).collect();
        edit(&mut fields);
        lines[row] = fields.join(",");
        format!("{header}\n{}\n", lines.join("\n"))
    };
    let at_rest: String = {
        let mut rows = vec![header.to_string()];
        for k in 0..5000 {
            rows.push(format!("{},0,0,0,0,0,9.81,0,0,0,0", k as f64 * 0.002));
        }
        rows.join("\n") + "\n"
    };
    let logs: Vec<(&str, String, &str)> = vec![
        (
            "missing column",
            text.replacen(",u_left", "", 1),
            "missing u_left",
        ),
        (
            "extra column",
            text.replacen("u_left", "u_left,extra", 1),
            "unknown `extra`",
        ),
        (
            "t not increasing",
            with_row(100, &|f| f[0] = "0.1".into()),
            "line 102, column `t`",
        ),
        (
            "NaN",
            with_row(200, &|f| f[4] = "NaN".into()),
            "line 202, column `acc_x`",
        ),
        (
            "non-integer count",
            with_row(300, &|f| f[7] = "12.5".into()),
            "line 302, column `enc_right`",
        ),
        (
            "short",
            body[..400]
                .iter()
                .fold(format!("{header}\n"), |t, l| t + l + "\n"),
            "needs at least",
        ),
        ("excites nothing", at_rest, "excites nothing"),
    ];
    for (case, text, expected) in &logs {
        let path = write(&dir, "bad.csv", text);
        refused(&dir, case, known, &path, expected);
    }

    let knowns: Vec<(&str, String, &str)> = vec![
        (
            "a mount 20 m away",
            KNOWN_TABLE_I.replace("z = 0.3", "z = 20.0"),
            "imu.z",
        ),
        (
            "a wheel heavier than the body",
            KNOWN_TABLE_I.replace("m_w = 5.0", "m_w = 50.0"),
            "parameters.m_w",
        ),
        (
            "no radius",
            KNOWN_TABLE_I.replace("r = 0.25\n", ""),
            "parameters.r",
        ),
        (
            "an unknown key",
            KNOWN_TABLE_I.replace("g = 9.81", "g = 9.81\nmass = 3.0"),
            "parameters.mass",
        ),
        (
            "motor with torque drive",
            KNOWN_TABLE_I.replace("[imu]", "[motor]\nsupply_voltage = 12.0\n[imu]"),
            "motor",
        ),
        (
            "counts wrong for the log",
            KNOWN_TABLE_I.replace("1024", "256"),
            "counts_per_revolution = 256",
        ),
        (
            "volts beyond the supply",
            KNOWN_TABLE_I
                .replace("drive = \"torque\"", "drive = \"voltage\"")
                .replace("[imu]", "[motor]\nsupply_voltage = 0.5\n[imu]"),
            "exceeds the known supply",
        ),
    ];
    for (case, text, expected) in &knowns {
        let path = write(&dir, "known-bad.toml", text);
        refused(&dir, case, &path, log, expected);
    }
}

#[test]
fn excite_refuses_a_duration_outside_its_range_and_writes_a_scenario_the_simulator_runs() {
    let dir = scratch("excite");
    let known = write(&dir, "known.toml", KNOWN_TABLE_I);
    let out = dir.join("out");
    let (code, _, err) = wip(&[
        "excite",
        "--known",
        known.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--duration",
        "5",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--duration 5"), "{err}");
    assert!(!out.exists());
    let (code, _, err) = wip(&[
        "excite",
        "--known",
        known.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--duration",
        "12",
    ]);
    assert_eq!(code, 0, "{err}");
    let references = std::fs::read_to_string(out.join("references.csv")).unwrap();
    // The references start and end at rest.
    let rows: Vec<Vec<f64>> = references
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect();
    assert!(rows[0][1].abs() < 1e-12 && rows[rows.len() - 1][1].abs() < 1e-9);
    assert!(rows
        .iter()
        .all(|r| r[1].abs() <= 1.0 + 1e-9 && r[2].abs() <= 1.5 + 1e-9));
}

#[test]
fn with_ideal_sensors_the_momentum_form_recovers_random_robots_of_both_drives_exactly() {
    // The regression in momentum form needs no acceleration and no sample
    // inside a cell: with noise-free sensors it is exact up to the grid's
    // discretization, for a torque drive and for a geared voltage drive
    // (robot 1 of the study: the back-EMF damps within 0.02–0.2 s).
    for index in [0, 1] {
        let drawn = wip_cli::identify::study::draw(2026, index);
        let outcome = wip_cli::identify::study::identify_robot(&drawn, 30.0, true, 5.0).unwrap();
        for compared in &outcome.compared {
            if ["c_z", "i_yy"].contains(&compared.parameter.as_str())
                || compared.parameter == "rotor_inertia"
            {
                assert!(
                    compared.relative_error.abs() < 2e-3,
                    "robot {index} ({}): {} off by {}",
                    drawn.drive,
                    compared.parameter,
                    compared.relative_error
                );
            }
        }
    }
}

//! The `wip` command line: outputs of a built-in figure and of a TOML scenario,
//! and exit code 2 with a message naming the value for every kind of bad input,
//! with nothing written.
//!
//! Why one file of over 700 lines: each test runs the command end to end and
//! checks what a user sees; one binary links the runner once, and the tests
//! share its helpers (`common`) and the scenario texts below.

mod common;

use common::{files, scratch, wip};

/// Runs a TOML scenario into a fresh directory; returns the exit code, stderr and the files left.
fn run_toml(name: &str, toml: &str) -> (i32, String, Vec<String>) {
    let dir = scratch(name);
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, toml).unwrap();
    let out = dir.join("out");
    let (code, _, stderr) = wip(&[
        "simulate",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    (code, stderr, files(&out))
}

const STOP: &str = r#"
controller = "velocity"
horizon = 2.0
[initial]
alpha = 0.1
v = 1.0
[velocity]
speed = 0.0
heading = 0.5
alpha_m = 0.3
"#;

#[test]
fn fig7_writes_csv_png_and_summary() {
    let out = scratch("fig7");
    let (code, stdout, stderr) = wip(&["simulate", "fig7", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("ρ(end)"), "{stdout}");
    assert_eq!(files(&out), ["fig7.csv", "fig7.png", "summary.json"]);
    let csv = std::fs::read_to_string(out.join("fig7.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("t,x_o,y_o,theta,alpha,alpha_dot,v,theta_dot,tau_r,tau_l,alpha_r")
    );
    assert_eq!(
        lines.count(),
        7001,
        "7000 samples at 200 Hz and the final state"
    );
    let png = std::fs::read(out.join("fig7.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let run = &summary["runs"][0];
    assert_eq!(run["name"], "fig7");
    let rho = run["position"]["rho_final"].as_f64().unwrap();
    assert!(rho > 0.0 && rho < 0.45, "ρ(35 s) = {rho}");
    assert!(run["position"]["lyapunov_ratio"].as_f64().unwrap() < 0.03);
    assert!(run["final_state"]["v"].is_f64());
}

#[test]
fn a_toml_scenario_runs_with_either_integrator() {
    for integrator in [
        "",
        "[integrator]\nmethod = \"dormand-prince\"\ntolerance = 1e-8\n",
    ] {
        let (code, stderr, files) = run_toml("stop", &format!("{STOP}{integrator}"));
        assert_eq!(code, 0, "{stderr}");
        assert_eq!(files, ["stop.csv", "stop.png", "summary.json"]);
    }
}

#[test]
fn unknown_scenario_exits_2_and_lists_the_accepted_ones() {
    let out = scratch("unknown");
    let (code, _, stderr) = wip(&["simulate", "fig9", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("unknown scenario `fig9`") && stderr.contains("fig3, fig4, fig7"),
        "{stderr}"
    );
    assert!(files(&out).is_empty());
}

#[test]
fn bad_flags_exit_2_naming_the_flag() {
    for (arguments, needle) in [
        (vec!["simulate", "fig3"], "--out <DIR>"),
        (vec!["simulate", "fig3", "--out"], "--out <DIR>"),
        (vec!["simulate", "fig3", "--fast", "--out", "x"], "--fast"),
        (
            vec!["simulate", "fig3", "--out", "x", "--output-rate"],
            "--output-rate <HZ>",
        ),
        (
            vec!["simulate", "fig3", "--out", "x", "--imperfections"],
            "--imperfections <FILE>",
        ),
        (vec!["run"], "unrecognized subcommand 'run'"),
        (vec![], "Usage: wip"),
    ] {
        let (code, _, stderr) = wip(&arguments);
        assert_eq!(code, 2, "{arguments:?}: {stderr}");
        assert!(
            stderr.contains(needle),
            "{arguments:?}: `{needle}` not in: {stderr}"
        );
    }
}

#[test]
fn bad_toml_values_exit_2_naming_the_value_and_range() {
    let cases: [(&str, String, &[&str]); 9] = [
        ("unknown-key", STOP.replace("horizon = 2.0", "horizon = 2.0\nhorizn = 3.0"), &["unknown field `horizn`"]),
        ("malformed", STOP.replace("horizon = 2.0", "horizon = = 2.0"), &["malformed scenario"]),
        ("alpha0", STOP.replace("alpha = 0.1", "alpha = 1.6"), &["initial.alpha", "1.6", "π/2"]),
        ("alpha-m", STOP.replace("alpha_m = 0.3", "alpha_m = 1.7"), &["velocity.alpha_m", "1.7", "(0, π/2)"]),
        ("alpha0-above-m", STOP.replace("alpha = 0.1", "alpha = 0.35"), &["initial.alpha", "0.35", "velocity.alpha_m"]),
        ("param", format!("{STOP}[params]\nm_b = -1.0\n"), &["`params.m_b` = -1.0", "finite and > 0", "param.toml:12:1"]),
        ("method", format!("{STOP}[integrator]\nmethod = \"euler\"\n"), &["integrator.method", "euler", "rk4"]),
        ("controller", STOP.replace("\"velocity\"", "\"speed\""), &["controller.toml:2:14", "unknown variant `speed`", "`position`"]),
        (
            "alpha-max",
            "controller = \"position\"\nhorizon = 1.0\n[initial]\nrho = 1.0\n[position]\nalpha_max = 0.0\n".to_string(),
            &["position.alpha_max", "(0, π/2)"],
        ),
    ];
    for (name, toml, needles) in cases {
        let (code, stderr, files) = run_toml(name, &toml);
        assert_eq!(code, 2, "{name}: {stderr}");
        for needle in needles {
            assert!(
                stderr.contains(needle),
                "{name}: `{needle}` not in: {stderr}"
            );
        }
        assert!(files.is_empty(), "{name}: left {files:?}");
    }
}

#[test]
fn a_run_that_falls_exits_3_and_writes_its_samples_up_to_the_fall_and_the_cause() {
    // A pitch loop far too stiff for a 20 Hz sample rate: the sampled loop is
    // unstable and the body falls.
    let toml = STOP
        .replace("alpha_m = 0.3", "alpha_m = 0.3\nk_a = 100000.0")
        .replace("horizon = 2.0", "horizon = 5.0\nsample_rate = 20.0");
    let (code, stderr, files) = run_toml("falls", &toml);
    assert_eq!(code, 3, "{stderr}");
    assert!(
        stderr.contains("failed: run `falls` ") && stderr.contains(" at t = "),
        "{stderr}"
    );
    assert_eq!(files, ["falls.csv", "summary.json"], "{stderr}");
}

#[test]
fn an_unwritable_out_exits_2() {
    let dir = scratch("unwritable");
    let blocker = dir.join("a-file");
    std::fs::write(&blocker, b"").unwrap();
    let out = blocker.join("out");
    let (code, _, stderr) = wip(&["simulate", "fig7", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("cannot write to --out") && stderr.contains("a-file"),
        "{stderr}"
    );
}

#[test]
fn the_documented_example_scenario_runs() {
    let example = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/example.toml");
    let out = scratch("example");
    let (code, stdout, stderr) = wip(&["simulate", example, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("example: final v = 2.0000 m/s"), "{stdout}");
    assert_eq!(files(&out), ["example.csv", "example.png", "summary.json"]);
}

#[test]
fn bad_imperfections_exit_2_naming_the_key_and_range() {
    let cases: [(&str, &str, &[&str]); 9] = [
        (
            "torque",
            "[safety]\ntorque_limit = -5.0\n",
            &["safety.torque_limit", "-5", "> 0"],
        ),
        (
            "tilt",
            "[safety]\ntilt_limit = 2.0\n",
            &["safety.tilt_limit", "(0, π/2]"],
        ),
        (
            "motor",
            "[imperfections]\nmotor_torque_limit = 0.0\n",
            &["imperfections.motor_torque_limit", "> 0"],
        ),
        (
            "noise",
            "[imperfections.noise]\nalpha = -0.1\n",
            &["imperfections.noise.alpha", "-0.1", ">= 0"],
        ),
        (
            "noise-key",
            "[imperfections.noise]\npitch = 0.1\n",
            &["imperfections.noise.pitch", "alpha_dot"],
        ),
        (
            "delay",
            "[imperfections]\nmeasurement_delay = 1.5\n",
            &["imperfections.measurement_delay", "1.5", "whole number"],
        ),
        (
            "negative-delay",
            "[imperfections]\nmeasurement_delay = -1\n",
            &["imperfections.measurement_delay", "whole number"],
        ),
        (
            "unknown",
            "[imperfections]\ngear_slop = 0.1\n",
            &["unknown field `gear_slop`"],
        ),
        (
            "compute",
            "[imperfections]\ncomputation_delay = 0.002\n",
            &["imperfections.computation_delay", "0.002", "sample period"],
        ),
    ];
    for (name, table, needles) in cases {
        let (code, stderr, files) = run_toml(name, &format!("{STOP}{table}"));
        assert_eq!(code, 2, "{name}: {stderr}");
        for needle in needles {
            assert!(
                stderr.contains(needle),
                "{name}: `{needle}` not in: {stderr}"
            );
        }
        assert!(files.is_empty(), "{name}: left {files:?}");
    }
}

#[test]
fn an_output_over_the_budget_is_refused_before_it_starts() {
    // 1e4 s at 1 kHz, every sample a row, would write gigabytes: refused at
    // once, with the estimate (1e7 samples is within the work bound).
    let toml = STOP.replace(
        "horizon = 2.0",
        "horizon = 10000.0\nsample_rate = 1000.0\noutput_rate = 1000.0",
    );
    let started = std::time::Instant::now();
    let (code, stderr, files) = run_toml("huge", &toml);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("MB of CSV") && stderr.contains("budget") && stderr.contains("output_rate"),
        "{stderr}"
    );
    assert!(files.is_empty(), "left {files:?}");
    assert!(
        started.elapsed().as_secs() < 60,
        "the refusal came only after running"
    );
    // An output rate above the sample rate is refused too.
    let (code, stderr, _) = run_toml(
        "fast",
        &STOP.replace("horizon = 2.0", "horizon = 2.0\noutput_rate = 5000.0"),
    );
    assert_eq!(code, 2);
    assert!(
        stderr.contains("output_rate") && stderr.contains("(0, 1000] Hz (the sample rate)"),
        "{stderr}"
    );
}

#[test]
fn the_output_rate_sets_the_csv_rows_and_the_flag_overrides_it() {
    let dir = scratch("rate");
    let file = dir.join("stop.toml");
    std::fs::write(&file, STOP).unwrap();
    for (flag, rows) in [(None, 401), (Some("50"), 101), (Some("1000"), 2001)] {
        let out = dir.join(format!("out-{}", flag.unwrap_or("default")));
        let mut arguments = vec![
            "simulate",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        if let Some(rate) = flag {
            arguments.extend(["--output-rate", rate]);
        }
        let (code, _, stderr) = wip(&arguments);
        assert_eq!(code, 0, "{stderr}");
        let csv = std::fs::read_to_string(out.join("stop.csv")).unwrap();
        assert_eq!(
            csv.lines().count(),
            rows + 1,
            "{flag:?}: header and {rows} rows"
        );
    }
    let (code, _, stderr) = wip(&[
        "simulate",
        "fig3",
        "--out",
        dir.join("x").to_str().unwrap(),
        "--output-rate",
        "fast",
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("--output-rate") && stderr.contains("fast"),
        "{stderr}"
    );
}

#[test]
fn the_imperfections_flag_applies_to_a_built_in_figure_and_is_reported() {
    let realistic = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/realistic.toml");
    let out = scratch("realistic");
    let (code, stdout, stderr) = wip(&[
        "simulate",
        "fig7",
        "--out",
        out.to_str().unwrap(),
        "--imperfections",
        realistic,
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("fig7:"), "{stdout}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let run = &summary["runs"][0];
    assert_eq!(run["imperfections"]["all_off"], false);
    assert_eq!(run["imperfections"]["measurement_delay_samples"], 1);
    assert!(
        run["imperfections"]["pitch_rate_bias_rad_s"]
            .as_f64()
            .unwrap()
            > 0.0
    );
    assert!(run["safety"]["torque_limit_nm"].as_f64().unwrap() > 0.0);
    assert!(
        run["max_abs_torque_nm"].as_f64().unwrap()
            <= run["safety"]["torque_limit_nm"].as_f64().unwrap()
    );
    assert!(run["saturated_samples"].is_u64() && run["faults"].is_u64());
    // Without the flag every imperfection is off.
    let plain = scratch("plain");
    let (code, _, _) = wip(&["simulate", "fig7", "--out", plain.to_str().unwrap()]);
    assert_eq!(code, 0);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(plain.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["runs"][0]["imperfections"]["all_off"], true);
    assert!(summary["runs"][0]["safety"]["torque_limit_nm"].is_null());
    // A bad overlay file is refused, naming it.
    let bad = plain.join("bad.toml");
    std::fs::write(&bad, "[imperfections]\nseed = 1\nfriction = 3\n").unwrap();
    let out = scratch("bad-overlay");
    let (code, _, stderr) = wip(&[
        "simulate",
        "fig7",
        "--out",
        out.to_str().unwrap(),
        "--imperfections",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(stderr.contains("bad.toml"), "{stderr}");
    assert!(files(&out).is_empty());
}

#[test]
fn an_overlay_of_a_geared_voltage_robot_applies_with_its_robot_file_and_is_recorded() {
    let balboa = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/balboa.toml");
    let dir = scratch("geared-overlay");
    // A battery and a gear's play: neither applies to Table I, both to the
    // Balboa the run is on.
    let overlay = dir.join("geared.toml");
    std::fs::write(
        &overlay,
        "[imperfections.battery]\nfull_voltage = 8.4\nempty_voltage = 6.6\ncapacity = 1.0\ninternal_resistance = 0.25\n[imperfections.backlash]\nplay = 0.0349\n",
    )
    .unwrap();
    let out = dir.join("out");
    let (code, _, stderr) = wip(&[
        "simulate",
        "fig3",
        "--robot",
        balboa,
        "--imperfections",
        overlay.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let recorded = &summary["runs"][0]["imperfections"];
    assert!(
        recorded["battery"].as_str().unwrap().contains("8.4"),
        "{recorded}"
    );
    assert!(
        recorded["backlash"].as_str().unwrap().contains("0.0349"),
        "{recorded}"
    );
    // On Table I the same overlay is refused, naming the key and why.
    let table_i = dir.join("table-i");
    let (code, _, stderr) = wip(&[
        "simulate",
        "fig3",
        "--imperfections",
        overlay.to_str().unwrap(),
        "--out",
        table_i.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("imperfections.battery"), "{stderr}");
    assert!(files(&table_i).is_empty());
}

#[test]
fn the_documented_scenario_with_every_imperfection_on_runs() {
    let example = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/imperfect.toml");
    let out = scratch("imperfect");
    let (code, stdout, stderr) = wip(&["simulate", example, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("imperfect:"), "{stdout}");
    assert_eq!(
        files(&out),
        ["imperfect.csv", "imperfect.png", "summary.json"]
    );
}

#[test]
fn lqr_writes_both_controllers_runs_one_figure_and_the_same_metrics() {
    let out = scratch("lqr");
    let (code, _, stderr) = wip(&["simulate", "lqr", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let written = files(&out);
    for name in [
        "fig3-cz-R.csv",
        "lqr-fig3-cz-R.csv",
        "fig3-cz-3R.csv",
        "lqr-fig3-cz-3R.csv",
        "fig4-am-20.csv",
        "lqr-fig4.csv",
        "lqr.png",
        "summary.json",
    ] {
        assert!(
            written.iter().any(|f| f == name),
            "{name} missing: {written:?}"
        );
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let runs = summary["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 6);
    for run in runs {
        for key in [
            "max_abs_alpha_rad",
            "max_abs_torque_nm",
            "control_effort",
            "final_state",
        ] {
            assert!(!run[key].is_null(), "{key} missing in {run}");
        }
        assert!(!run["velocity"]["speed_settling_time_s"].is_null());
    }
    let controllers: Vec<&str> = runs
        .iter()
        .map(|r| r["controller"].as_str().unwrap())
        .collect();
    assert_eq!(
        controllers,
        ["velocity", "lqr", "velocity", "lqr", "velocity", "lqr"]
    );
    let header = std::fs::read_to_string(out.join("lqr-fig4.csv")).unwrap();
    let paper_header = std::fs::read_to_string(out.join("fig4-am-20.csv")).unwrap();
    assert_eq!(header.lines().next(), paper_header.lines().next());
}

#[test]
fn a_toml_lqr_scenario_runs_and_bad_weights_exit_2_naming_them() {
    let lqr = r#"
controller = "lqr"
horizon = 2.0
[initial]
alpha = 0.1
v = 1.0
[lqr]
speed = 0.0
heading = 0.5
torque_weight = 0.01
"#;
    let (code, stderr, written) = run_toml("lqr-toml", lqr);
    assert_eq!(code, 0, "{stderr}");
    assert!(written.iter().any(|f| f == "summary.json"), "{written:?}");
    let (code, stderr, written) = run_toml(
        "lqr-bad",
        &lqr.replace("torque_weight = 0.01", "torque_weight = -1"),
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("torque_weight")
            && stderr.contains("-1")
            && !stderr.contains("lqr.torque`"),
        "{stderr}"
    );
    assert!(written.is_empty(), "{written:?}");
    let (code, stderr, _) = run_toml(
        "lqr-table",
        &lqr.replace(
            "[lqr]",
            "[velocity]\nspeed = 0.0\nheading = 0.5\nalpha_m = 0.3\n[lqr]",
        ),
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("controller = \"lqr\""), "{stderr}");
}

#[test]
fn position_writes_both_laws_and_their_approach_metrics() {
    let out = scratch("position");
    let (code, stdout, stderr) = wip(&["simulate", "position", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("below 5 cm from"), "{stdout}");
    assert_eq!(
        files(&out),
        [
            "position-new.csv",
            "position-paper.csv",
            "position.png",
            "summary.json"
        ]
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for run in summary["runs"].as_array().unwrap() {
        let approach = &run["approach"];
        for key in [
            "rho_at_35_s",
            "below_5_cm_from_s",
            "below_1_cm_from_s",
            "rho_final",
        ] {
            assert!(approach.get(key).is_some(), "{}: no {key}", run["name"]);
        }
        assert!(run["max_abs_torque_nm"].is_f64() && run["control_effort"].is_f64());
    }
    assert_eq!(summary["runs"][1]["controller"], "parking");
    assert!(
        summary["runs"][1]["approach"]["rho_at_35_s"]
            .as_f64()
            .unwrap()
            < 0.01
    );
}

#[test]
fn position_sweep_writes_one_row_per_start_and_rejects_bad_flags() {
    let out = scratch("sweep");
    let dir = out.to_str().unwrap();
    let (code, stdout, stderr) = wip(&[
        "simulate",
        "position-sweep",
        "--out",
        dir,
        "--starts",
        "3",
        "--threads",
        "2",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("parking: 3/3 starts"), "{stdout}");
    assert_eq!(files(&out), ["sweep.csv", "sweep.json", "sweep.png"]);
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 3, "a header and one row per start");
    for (flags, named) in [
        (vec!["--starts", "0"], "--starts"),
        (vec!["--seed", "-1"], "--seed"),
        (vec!["--bogus"], "--bogus"),
    ] {
        let empty = scratch("sweep-bad");
        let mut arguments = vec![
            "simulate",
            "position-sweep",
            "--out",
            empty.to_str().unwrap(),
        ];
        arguments.extend(flags);
        let (code, _, stderr) = wip(&arguments);
        assert_eq!(code, 2, "{stderr}");
        assert!(stderr.contains(named), "{stderr}");
        assert!(files(&empty).is_empty(), "something was written");
    }
}

#[test]
fn help_and_version_exit_0_on_stdout() {
    for arguments in [
        vec!["--help"],
        vec!["--version"],
        vec!["simulate", "--help"],
        vec!["simulate", "position-sweep", "--help"],
        vec!["robustness", "--help"],
        vec!["robustness-merge", "--help"],
    ] {
        let (code, stdout, stderr) = wip(&arguments);
        assert_eq!(code, 0, "{arguments:?}: {stderr}");
        assert!(
            stdout.contains("Usage: wip") || stdout.starts_with("wip "),
            "{arguments:?}: {stdout}"
        );
    }
}

#[test]
fn a_repeated_flag_exits_2_naming_it_and_writes_nothing() {
    let first = scratch("repeated-first");
    let second = scratch("repeated-second");
    let (code, _, stderr) = wip(&[
        "simulate",
        "fig7",
        "--out",
        first.to_str().unwrap(),
        "--out",
        second.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--out"), "{stderr}");
    assert!(files(&first).is_empty() && files(&second).is_empty());
}

#[test]
fn the_output_budget_bounds_the_bytes_written_whatever_the_length_of_the_rows() {
    use wip_cli::output::{csv, write_outputs_within};
    use wip_sim::run::run_scenario;
    use wip_sim::scenario::from_toml;
    // A heading of 1e-300 prints as 302 characters in every row: rows far
    // longer than any estimate of their length.
    let scenario = from_toml(
        &STOP
            .replace("v = 1.0", "v = 1.0\ntheta = 1e-300")
            .replace("heading = 0.5", "heading = 1e-300"),
        "long",
    )
    .unwrap();
    let results = run_scenario(&scenario).unwrap();
    let bytes = csv(&results[0]).len() as u64;
    assert!(
        bytes > 400 * 200,
        "rows of {bytes} bytes in all are not long"
    );
    let dir = scratch("budget");
    // A budget just below the bytes the CSV needs: refused, nothing written.
    let error = write_outputs_within(&dir, &scenario, &results, &[], bytes - 1).unwrap_err();
    assert!(error.message.contains("output budget"), "{}", error.message);
    assert!(files(&dir).is_empty(), "{:?}", files(&dir));
    // Exactly the bytes it needs: the whole set.
    write_outputs_within(&dir, &scenario, &results, &[], bytes).unwrap();
    assert_eq!(files(&dir), ["long.csv", "long.png", "summary.json"]);
}

#[test]
fn a_closed_stderr_is_an_exit_code_not_a_panic() {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_wip"))
        .args(["simulate", "fig9", "--out", "x"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Closing the read end makes every write to stderr fail (EPIPE).
    drop(child.stderr.take());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(2));
}

/// Starts `wip` with `arguments`, sends `signal` after `delay`, and returns
/// (exit code, how long it took to exit after the signal).
fn interrupted(
    arguments: &[&str],
    signal: &str,
    delay: std::time::Duration,
) -> (Option<i32>, std::time::Duration) {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_wip"))
        .args(arguments)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(delay);
    let sent = std::time::Instant::now();
    let status = std::process::Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let code = child.wait().unwrap().code();
    (code, sent.elapsed())
}

#[test]
fn ctrl_c_and_sigterm_stop_a_run_and_a_study_within_a_second_leaving_nothing() {
    // A run long enough to be running when the signal comes in any build
    // profile (Fig. 4 alone ends in 0.15 s in release).
    let long = scratch("long").join("long.toml");
    std::fs::write(
        &long,
        "controller = \"velocity\"\nhorizon = 3000.0\noutput_rate = 1.0\n[velocity]\nspeed = 1.0\nheading = 0.0\nalpha_m = 0.35\n",
    )
    .unwrap();
    let long = long.to_str().unwrap();
    for (signal, arguments) in [
        ("-INT", vec!["simulate", long]),
        ("-TERM", vec!["simulate", long]),
        (
            "-INT",
            vec![
                "robustness",
                "fig4",
                "--trials",
                "50",
                "--seed",
                "1",
                "--threads",
                "1",
            ],
        ),
        (
            "-TERM",
            vec![
                "robustness",
                "fig4",
                "--trials",
                "50",
                "--seed",
                "1",
                "--threads",
                "1",
            ],
        ),
    ] {
        let dir = scratch("signal");
        let out = dir.join("out");
        let mut arguments = arguments.clone();
        arguments.extend(["--out", out.to_str().unwrap()]);
        let (code, after) = interrupted(&arguments, signal, std::time::Duration::from_millis(700));
        assert_eq!(code, Some(2), "{signal} {arguments:?}");
        assert!(
            after < std::time::Duration::from_secs(1),
            "{signal} {arguments:?}: {after:?}"
        );
        assert!(
            files(&out).is_empty(),
            "{signal} {arguments:?}: left {:?}",
            files(&out)
        );
    }
}

#[test]
fn a_set_that_cannot_be_placed_whole_leaves_the_old_set_as_it_was() {
    let out = scratch("rollback");
    let (code, _, stderr) = wip(&["simulate", "fig7", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    // Mark the old files, then make the set's last file impossible to place.
    std::fs::write(out.join("fig7.csv"), "old rows\n").unwrap();
    let png = std::fs::read(out.join("fig7.png")).unwrap();
    std::fs::remove_file(out.join("summary.json")).unwrap();
    std::fs::create_dir(out.join("summary.json")).unwrap();
    std::fs::write(out.join("summary.json").join("keep"), "").unwrap();
    let (code, _, stderr) = wip(&["simulate", "fig7", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("summary.json"), "{stderr}");
    assert_eq!(
        std::fs::read_to_string(out.join("fig7.csv")).unwrap(),
        "old rows\n"
    );
    assert_eq!(std::fs::read(out.join("fig7.png")).unwrap(), png);
    assert_eq!(files(&out), ["fig7.csv", "fig7.png", "summary.json"]);
}

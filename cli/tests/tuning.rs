//! `wip tune`, gains files (`--gains`) and the one-effect study
//! (`wip robustness --effects`): what they write, that they repeat, and every
//! kind of bad input exiting 2 with nothing written.

mod common;

use common::{files, scratch, wip};

/// Writes `text` into a file of a fresh scratch directory.
fn file(name: &str, text: &str) -> std::path::PathBuf {
    let path = scratch("input").join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// Runs `arguments` with `--out` a fresh directory: the exit code, stderr and
/// the directory.
fn run(arguments: &[&str]) -> (i32, String, std::path::PathBuf) {
    let out = scratch("out").join("out");
    let mut all = arguments.to_vec();
    all.extend(["--out", out.to_str().unwrap()]);
    let (code, _, stderr) = wip(&all);
    (code, stderr, out)
}

fn refused(arguments: &[&str], needles: &[&str]) {
    let (code, stderr, out) = run(arguments);
    assert_eq!(code, 2, "{arguments:?}: {stderr}");
    for needle in needles {
        assert!(
            stderr.contains(needle),
            "{arguments:?}: `{needle}` not in {stderr}"
        );
    }
    assert!(
        files(&out).is_empty(),
        "{arguments:?} wrote {:?}",
        files(&out)
    );
}

#[test]
fn tune_refuses_bad_input_naming_the_value_and_the_accepted_range() {
    refused(
        &["tune", "parking", "fig7", "--budget", "0"],
        &["--budget", "1 to 100000"],
    );
    refused(&["tune", "pid", "fig7"], &["pid", "lqr", "parking"]);
    refused(&["tune", "lqr", "fig7"], &["fig7", "fig3, fig4"]);
    refused(
        &["tune", "parking", "fig7", "--trials", "20"],
        &["--trials <T>", "20", "from 73 to 100000"],
    );
    let inverted = file("bounds.toml", "[bounds]\nmax_speed = [0.5, 0.1]\n");
    refused(
        &[
            "tune",
            "parking",
            "fig7",
            "--bounds",
            inverted.to_str().unwrap(),
        ],
        &["bounds.max_speed", "[0.5, 0.1]", "0 < low < high"],
    );
    let unknown = file("bounds.toml", "[bounds]\nk_q = [1.0, 2.0]\n");
    refused(
        &[
            "tune",
            "parking",
            "fig7",
            "--bounds",
            unknown.to_str().unwrap(),
        ],
        &["bounds.k_q", "approach_rate", "bounds.toml:2:1"],
    );
    let empty = file("bounds.toml", "[bounds]\n");
    refused(
        &[
            "tune",
            "parking",
            "fig7",
            "--bounds",
            empty.to_str().unwrap(),
        ],
        &["names no gain"],
    );
}

/// A small tuning of the parking law: its files, as text.
fn small_tuning(threads: &str) -> (String, String, std::path::PathBuf) {
    let bounds = file(
        "bounds.toml",
        "[bounds]\nmax_speed = [0.1, 0.6]\nspeed_rate = [0.2, 2.0]\n",
    );
    let (code, stderr, out) = run(&[
        "tune",
        "parking",
        "fig7",
        "--budget",
        "3",
        "--trials",
        "73",
        "--report-trials",
        "1",
        "--seed",
        "3",
        "--threads",
        threads,
        "--bounds",
        bounds.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(
        files(&out),
        [
            "convergence.csv",
            "convergence.png",
            "report.json",
            "tuned.toml"
        ]
    );
    let tuned = std::fs::read_to_string(out.join("tuned.toml")).unwrap();
    let convergence = std::fs::read_to_string(out.join("convergence.csv")).unwrap();
    (tuned, convergence, out)
}

#[test]
fn tune_repeats_for_a_seed_whatever_the_threads_and_writes_a_gains_file_simulate_accepts() {
    let (tuned_one, convergence_one, _) = small_tuning("1");
    let (tuned_two, convergence_two, out) = small_tuning("2");
    // The comment says how long it took; everything else is the same.
    let gains = |text: &str| {
        text.lines()
            .filter(|l| !l.starts_with('#'))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(gains(&tuned_one), gains(&tuned_two));
    assert_eq!(convergence_one, convergence_two);
    // The default first, then the budget's evaluations.
    assert_eq!(convergence_one.lines().count(), 1 + 1 + 3);
    assert!(gains(&tuned_one).starts_with("[parking]\nmax_speed = "));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["knobs"].as_array().unwrap().len(), 2);
    assert!(report["improvement"].is_f64());
    // `wip simulate` runs the tuned gains: the parking run's CSV follows them.
    let tuned = out.join("tuned.toml");
    let (code, stderr, with_gains) =
        run(&["simulate", "position", "--gains", tuned.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let (_, _, plain) = run(&["simulate", "position"]);
    let read = |dir: &std::path::Path, name: &str| std::fs::read(dir.join(name)).unwrap();
    assert_eq!(
        read(&with_gains, "position-paper.csv"),
        read(&plain, "position-paper.csv")
    );
    let changed = read(&with_gains, "position-new.csv") != read(&plain, "position-new.csv");
    let defaults = gains(&tuned_one).contains("max_speed = 0.3\nspeed_rate = 0.6");
    assert!(changed || defaults, "the gains file changed nothing");
}

#[test]
fn a_gains_file_sets_a_controller_and_refuses_unknown_or_invalid_gains() {
    let slow = file("gains.toml", "[parking]\nmax_speed = 0.1\n");
    let (code, stderr, with_gains) =
        run(&["simulate", "position", "--gains", slow.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let (_, _, plain) = run(&["simulate", "position"]);
    assert_ne!(
        std::fs::read(with_gains.join("position-new.csv")).unwrap(),
        std::fs::read(plain.join("position-new.csv")).unwrap()
    );
    let unknown = file("gains.toml", "[parking]\nk_q = 1.0\n");
    refused(
        &["simulate", "position", "--gains", unknown.to_str().unwrap()],
        &["parking.k_q", "approach_rate"],
    );
    let invalid = file("gains.toml", "[parking]\npitch_filter = 100.0\n");
    refused(
        &["simulate", "position", "--gains", invalid.to_str().unwrap()],
        &["pitch_filter", "100", "sqrt(k_a)"],
    );
    let unused = file("gains.toml", "[lqr]\ntorque_weight = 0.01\n");
    refused(
        &["simulate", "position", "--gains", unused.to_str().unwrap()],
        &["[lqr]", "no such controller"],
    );
    let table = file("gains.toml", "[pid]\nk_p = 1.0\n");
    refused(
        &[
            "robustness",
            "fig7",
            "--trials",
            "1",
            "--seed",
            "1",
            "--gains",
            table.to_str().unwrap(),
        ],
        &["malformed gains file", "pid"],
    );
    let bad_weight = file("gains.toml", "[lqr]\ntorque_weight = -1.0\n");
    refused(
        &[
            "robustness",
            "fig3",
            "--trials",
            "1",
            "--seed",
            "1",
            "--gains",
            bad_weight.to_str().unwrap(),
        ],
        &["[lqr]", "torque_weight", "-1"],
    );
}

#[test]
fn the_effects_study_writes_one_table_of_every_effect_and_controller() {
    let (code, stderr, out) = run(&[
        "robustness",
        "fig7",
        "--effects",
        "--trials",
        "3",
        "--seed",
        "1",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(files(&out), ["effects.csv", "effects.json", "effects.png"]);
    let csv = std::fs::read_to_string(out.join("effects.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    // 22 effects for each of the paper's position law and the parking law:
    // the realistic set's 13 and the builder's 9 (Table I is a torque
    // drive: no battery).
    assert_eq!(rows.len(), 2 * 22, "{csv}");
    for effect in [
        "ideal",
        "80 N m",
        "40 N m",
        "20 N m",
        "noise",
        "gyro bias",
        "delay 1",
        "delay 2",
        "±5 %",
        "±10 %",
        "±20 %",
        "friction",
        "realistic",
        "dead zone",
        "loop timing",
        "IMU tilt",
        "balance point",
        "dead zone + inverse",
        "IMU tilt + estimate",
        "balance point + estimate",
        "builder",
        "compensated",
    ] {
        let matching = rows
            .iter()
            .filter(|r| r.split(',').nth(2) == Some(effect))
            .count();
        assert_eq!(matching, 2, "effect `{effect}`");
    }
    // The paper's law with the gyro bias alone holds its higher level (its
    // ε test on |α̇| never passes), so it never approaches: the cell fails.
    let bias = rows
        .iter()
        .find(|r| r.starts_with("fig7,paper,gyro bias,"))
        .unwrap();
    assert_eq!(bias.split(',').nth(5), Some("0"), "{bias}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("effects.json")).unwrap()).unwrap();
    assert_eq!(json["effects"].as_array().unwrap().len(), 22);
    assert_eq!(json["cells"].as_array().unwrap().len(), 44);
    refused(
        &[
            "robustness",
            "fig7",
            "--effects",
            "--levels",
            "5",
            "--trials",
            "3",
            "--seed",
            "1",
        ],
        &["--effects", "--levels"],
    );
    refused(
        &[
            "robustness",
            "fig7",
            "--effects",
            "--shard",
            "1/2",
            "--trials",
            "3",
            "--seed",
            "1",
        ],
        &["--effects", "--shard"],
    );
}

#[test]
fn the_committed_tuned_gains_files_are_accepted_by_simulate() {
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios/tuned");
    for (name, scenario) in [
        ("lqr-fig3-realistic.toml", "lqr"),
        ("parking-fig7-realistic.toml", "position"),
        ("velocity-fig3-realistic.toml", "fig3"),
        ("position-fig7-realistic.toml", "fig7"),
        (
            "cascade-fig3-realistic.toml",
            concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/cascade.toml"),
        ),
    ] {
        let path = dir.join(name);
        let (code, stderr, out) = run(&["simulate", scenario, "--gains", path.to_str().unwrap()]);
        assert_eq!(code, 0, "{name}: {stderr}");
        assert!(out.join("summary.json").exists(), "{name}");
    }
}

#[test]
fn the_default_a_tuning_reports_is_the_controllers_own_even_outside_the_bounds() {
    // Table II's k_a is 828 1/s²: bounds of [10, 20] exclude it. Evaluation 0
    // and the report's default are 828 itself, not 20.
    let bounds = file("bounds.toml", "[bounds]\nk_a = [10.0, 20.0]\n");
    let (code, stderr, out) = run(&[
        "tune",
        "position",
        "fig7",
        "--bounds",
        bounds.to_str().unwrap(),
        "--budget",
        "1",
        "--trials",
        "73",
        "--report-trials",
        "1",
    ]);
    assert!(code == 0 || code == 3, "{stderr}");
    let convergence = std::fs::read_to_string(out.join("convergence.csv")).unwrap();
    let first = convergence.lines().nth(1).unwrap();
    let k_a: f64 = first.rsplit(',').next().unwrap().parse().unwrap();
    assert!((k_a - 828.0).abs() < 1.0, "evaluation 0: {first}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let default = report["knobs"][0]["default"].as_f64().unwrap();
    assert!((default - 828.0).abs() < 1.0, "{default}");
    assert_eq!(report["by_estimator"].as_array().unwrap().len(), 3);
}

#[test]
fn the_shipped_lqr_gains_hold_fig3_with_the_ekf_in_the_loop() {
    // Tuned with the EKF and the default sensors in the loop: on trials of a
    // seed the tuning never saw, with the realistic imperfections, they hold
    // both set-ups. (The LQR weights tuned on the true state held c_z = 3R
    // in about a third of such trials.)
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let gains = root.join("scenarios/tuned/lqr-fig3-realistic.toml");
    let imperfections = root.join("scenarios/realistic.toml");
    let (code, stderr, out) = run(&[
        "robustness",
        "fig3",
        "--levels",
        "0",
        "--trials",
        "20",
        "--seed",
        "77",
        "--imperfections",
        imperfections.to_str().unwrap(),
        "--estimator",
        "ekf",
        "--gains",
        gains.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("robustness.json")).unwrap())
            .unwrap();
    let lqr: Vec<&serde_json::Value> = report["cells"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["controller"] == "lqr")
        .collect();
    assert_eq!(lqr.len(), 2);
    for cell in lqr {
        assert_eq!(cell["successes"], cell["trials"], "{cell}");
    }
}

#[test]
fn the_balboas_lqr_weights_hold_fig3_through_its_gears_play_where_table_is_do_not() {
    // The play and the realistic friction at the Balboa's scale, the friction
    // fed forward: Table I's weights (a torque tolerance of 10 N m) fail every
    // trial, balboa-lqr.toml's (22 mN m) hold every one.
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let balboa = root.join("../robots/balboa.toml");
    let gains = root.join("scenarios/balboa-lqr.toml");
    let table_i = file(
        "table-i-lqr.toml",
        "[lqr]\nheading_weight = 1.0\npitch_weight = 100.0\npitch_rate_weight = 4.0\nspeed_weight = 11.11111111111111\nyaw_rate_weight = 4.0\nspeed_integral_weight = 0.1111111111111111\ntorque_weight = 0.01\n",
    );
    let overlay = file(
        "play.toml",
        "[imperfections]\nseed = 1\n[imperfections.friction]\nviscous = 0.00034\ncoulomb = 0.00205\ncoulomb_rate = 0.05\n[imperfections.backlash]\nplay = 0.0349\n[compensation]\nfriction = true\n",
    );
    let lqr_successes = |with_gains: &std::path::Path| {
        let mut arguments = vec![
            "robustness",
            "fig3",
            "--robot",
            balboa.to_str().unwrap(),
            "--imperfections",
            overlay.to_str().unwrap(),
            "--levels",
            "0",
            "--trials",
            "20",
            "--seed",
            "77",
        ];
        arguments.extend(["--gains", with_gains.to_str().unwrap()]);
        let (code, stderr, out) = run(&arguments);
        assert_eq!(code, 0, "{stderr}");
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("robustness.json")).unwrap())
                .unwrap();
        report["cells"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["controller"] == "lqr")
            .unwrap()["successes"]
            .as_u64()
            .unwrap()
    };
    assert_eq!(lqr_successes(&table_i), 0);
    assert_eq!(lqr_successes(&gains), 20);
    // On another robot the weights are refused, naming the robot.
    refused(
        &["simulate", "lqr", "--gains", gains.to_str().unwrap()],
        &["Balboa"],
    );
}

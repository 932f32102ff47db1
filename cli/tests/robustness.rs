//! `wip robustness` and `wip robustness-merge`: the same files for every
//! thread count and for merged shards, the paper's figures at δ = 0, the
//! Wilson interval, and bad input.

mod common;

use std::path::Path;

use common::{files, scratch, wip};
use wip_cli::robustness::{wilson_interval, with_baselines, Progress, Shard, Study};
use wip_sim::scenario::{built_in, Overlay};

fn read(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap()
}

#[test]
fn a_study_with_the_ekf_is_byte_identical_for_1_and_2_threads_and_its_trials_differ() {
    let root = scratch("identical-ekf");
    let study = |out: &Path, threads: &str| {
        let arguments = [
            "robustness",
            "fig7",
            "--trials",
            "3",
            "--seed",
            "5",
            "--levels",
            "5",
            "--estimator",
            "ekf",
            "--threads",
            threads,
            "--out",
            out.to_str().unwrap(),
        ];
        let (code, _, stderr) = wip(&arguments);
        assert_eq!(code, 0, "{stderr}");
    };
    let (one, two) = (root.join("one"), root.join("two"));
    study(&one, "1");
    study(&two, "2");
    for name in ["robustness.csv", "robustness.json", "robustness.png"] {
        assert_eq!(read(&one, name), read(&two, name), "{name} differs");
    }
    let json = String::from_utf8(read(&one, "robustness.json")).unwrap();
    assert!(json.contains("estimator ekf"), "{json}");
    // Each trial has its own sensor noise (and plant): no two rows are equal
    // past their identity.
    let csv = String::from_utf8(read(&one, "robustness.csv")).unwrap();
    let metrics: Vec<String> = csv
        .lines()
        .skip(1)
        .map(|line| line.split(',').skip(7).collect::<Vec<_>>().join(","))
        .collect();
    for (i, a) in metrics.iter().enumerate() {
        for b in &metrics[i + 1..] {
            assert_ne!(a, b);
        }
    }
}

#[test]
fn outputs_are_byte_identical_for_1_and_2_threads_and_for_3_merged_shards() {
    let root = scratch("identical");
    let study = |out: &Path, extra: &[&str]| {
        let mut arguments = vec![
            "robustness",
            "fig7",
            "--trials",
            "4",
            "--seed",
            "11",
            "--levels",
            "0,20",
            "--out",
            out.to_str().unwrap(),
        ];
        arguments.extend_from_slice(extra);
        let (code, stdout, stderr) = wip(&arguments);
        assert_eq!(code, 0, "{extra:?}: {stderr}");
        stdout
    };
    let (one, two) = (root.join("one"), root.join("two"));
    study(&one, &["--threads", "1"]);
    study(&two, &["--threads", "2"]);
    let names = ["robustness.csv", "robustness.json", "robustness.png"];
    assert_eq!(files(&one), names);
    for name in names {
        assert_eq!(
            read(&one, name),
            read(&two, name),
            "{name} differs between 1 and 2 threads"
        );
    }
    let csv = String::from_utf8(read(&one, "robustness.csv")).unwrap();
    assert_eq!(
        csv.lines().count(),
        1 + 16,
        "a header and 4 trials at each of 2 levels for each of 2 controllers"
    );
    assert!(csv.starts_with("controller,level,trial,seed,success,reason,"));
    let mut shards = Vec::new();
    for k in 1..=3 {
        let dir = root.join(format!("shard-{k}"));
        study(&dir, &["--shard", &format!("{k}/3"), "--threads", "2"]);
        assert_eq!(files(&dir), ["robustness-shard.json", "robustness.csv"]);
        shards.push(dir);
    }
    let merged = root.join("merged");
    let mut arguments = vec!["robustness-merge"];
    // Any order of the shards merges to the same files.
    for dir in shards.iter().rev() {
        arguments.push(dir.to_str().unwrap());
    }
    arguments.extend(["--out", merged.to_str().unwrap()]);
    let (code, _, stderr) = wip(&arguments);
    assert_eq!(code, 0, "{stderr}");
    for name in names {
        assert_eq!(
            read(&one, name),
            read(&merged, name),
            "{name} differs between the unsharded run and the merged shards"
        );
    }
    // A different seed gives a different study: the comparison can fail.
    let other = root.join("other");
    let (code, _, _) = wip(&[
        "robustness",
        "fig7",
        "--trials",
        "4",
        "--seed",
        "12",
        "--levels",
        "0,20",
        "--out",
        other.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    assert_ne!(read(&one, "robustness.csv"), read(&other, "robustness.csv"));
    // A missing shard is refused, and nothing is written.
    let incomplete = root.join("incomplete");
    let (code, _, stderr) = wip(&[
        "robustness-merge",
        shards[0].to_str().unwrap(),
        shards[2].to_str().unwrap(),
        "--out",
        incomplete.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(stderr.contains("shards missing: 2/3"), "{stderr}");
    assert!(files(&incomplete).is_empty());
}

#[test]
fn at_zero_uncertainty_every_trial_of_the_paper_controllers_the_lqr_and_the_parking_law_succeeds() {
    let never = || false;
    let tick = || {};
    for name in ["fig3", "fig4", "fig7"] {
        let study = Study {
            scenario: with_baselines(built_in(name).unwrap()),
            trials: 1,
            seed: 5,
            levels: vec![0.0],
            overlay: Overlay::default(),
            initial_spread: [0.0; 7],
        };
        let rows = study
            .run(
                Shard::ALL,
                2,
                Progress {
                    tick: &tick,
                    stop: &never,
                },
            )
            .unwrap()
            .unwrap();
        assert_eq!(rows.len(), study.scenario.runs.len());
        let expected = if name == "fig7" { 1 } else { 2 };
        assert_eq!(
            rows.iter().filter(|r| r.controller == "paper").count(),
            expected
        );
        assert_eq!(
            rows.iter().filter(|r| r.controller == "lqr").count(),
            if name == "fig7" { 0 } else { expected }
        );
        assert_eq!(
            rows.iter().filter(|r| r.controller == "parking").count(),
            if name == "fig7" { 1 } else { 0 }
        );
        for row in rows {
            println!(
                "{name} {} {}: success {} {} main metric {:e}",
                row.controller, row.setup, row.success, row.reason, row.metrics[0]
            );
            assert!(row.success, "{name} {}: {}", row.setup, row.reason);
        }
    }
}

#[test]
fn a_large_uncertainty_makes_trials_fail_with_a_reason() {
    let never = || false;
    let tick = || {};
    let study = Study {
        scenario: built_in("fig7").unwrap(),
        trials: 12,
        seed: 3,
        levels: vec![60.0],
        overlay: Overlay::default(),
        initial_spread: [0.0; 7],
    };
    let rows = study
        .run(
            Shard::ALL,
            2,
            Progress {
                tick: &tick,
                stop: &never,
            },
        )
        .unwrap()
        .unwrap();
    let failed: Vec<_> = rows.iter().filter(|r| !r.success).collect();
    assert!(!failed.is_empty(), "±60 % on every parameter never failed");
    assert!(failed.iter().all(|r| !r.reason.is_empty()));
    // Every trial drew its own plant.
    let seeds: std::collections::BTreeSet<u64> = rows.iter().map(|r| r.seed).collect();
    assert_eq!(seeds.len(), rows.len());
}

#[test]
fn wilson_interval_matches_its_formula_at_known_points() {
    // Values computed separately (Python, the same closed form, z = 1.959964).
    let cases = [
        ((0, 10), (0.0, 0.277_533)),
        ((10, 10), (0.722_467, 1.0)),
        ((5, 10), (0.236_593, 0.763_407)),
        ((500, 500), (0.992_376, 1.0)),
    ];
    for ((successes, trials), (low, high)) in cases {
        let (l, h) = wilson_interval(successes, trials);
        assert!(
            (l - low).abs() < 1e-6 && (h - high).abs() < 1e-6,
            "{successes}/{trials}: [{l}, {h}]"
        );
    }
}

#[test]
fn bad_study_input_exits_2_naming_the_value_and_writes_nothing() {
    let root = scratch("bad");
    let blocker = root.join("a-file");
    std::fs::write(&blocker, b"").unwrap();
    let unwritable = blocker.join("out");
    let out = root.join("out");
    let out = out.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &[&str])> = vec![
        (
            vec![
                "robustness",
                "fig7",
                "--trials",
                "0",
                "--seed",
                "1",
                "--out",
                out,
            ],
            &["--trials", "0", "from 1"],
        ),
        (
            vec![
                "robustness",
                "fig9",
                "--trials",
                "2",
                "--seed",
                "1",
                "--out",
                out,
            ],
            &["unknown scenario `fig9`"],
        ),
        (
            vec![
                "robustness",
                "fig7",
                "--trials",
                "2",
                "--seed",
                "1",
                "--levels",
                "0,100",
                "--out",
                out,
            ],
            &["100", "[0, 100)"],
        ),
        (
            vec![
                "robustness",
                "fig7",
                "--trials",
                "2",
                "--seed",
                "1",
                "--levels",
                "-5",
                "--out",
                out,
            ],
            &["-5", "[0, 100)"],
        ),
        (
            vec![
                "robustness",
                "fig7",
                "--trials",
                "2",
                "--seed",
                "1",
                "--shard",
                "4/3",
                "--out",
                out,
            ],
            &["--shard", "4/3", "1 <= k <= n"],
        ),
        (
            vec![
                "robustness",
                "fig7",
                "--trials",
                "2",
                "--seed",
                "x",
                "--out",
                out,
            ],
            &[
                "--seed",
                "'x'",
                "whole numbers from 0 to 18446744073709551615",
            ],
        ),
        (
            vec!["robustness", "fig7", "--trials", "2", "--out", out],
            &["--seed <S>"],
        ),
        (
            vec![
                "robustness",
                "fig7",
                "--trials",
                "2",
                "--seed",
                "1",
                "--controller",
                "lqr",
                "--out",
                out,
            ],
            &["unexpected argument '--controller'"],
        ),
        (
            vec![
                "robustness",
                "fig7",
                "--trials",
                "2",
                "--seed",
                "1",
                "--out",
                unwritable.to_str().unwrap(),
            ],
            &["cannot write to --out"],
        ),
        (
            vec!["robustness-merge", "--out", out],
            &["no shard directories"],
        ),
        (
            vec!["robustness-merge", root.to_str().unwrap(), "--out", out],
            &["robustness-shard.json"],
        ),
    ];
    for (arguments, needles) in cases {
        let (code, _, stderr) = wip(&arguments);
        assert_eq!(code, 2, "{arguments:?}: {stderr}");
        for needle in needles {
            assert!(
                stderr.contains(needle),
                "{arguments:?}: `{needle}` not in: {stderr}"
            );
        }
        assert!(
            files(Path::new(out)).is_empty(),
            "{arguments:?} wrote {:?}",
            files(Path::new(out))
        );
    }
}

/// Two shards of a small Fig. 7 study, and the directory the tests tamper in.
fn two_shards(name: &str) -> (std::path::PathBuf, Vec<std::path::PathBuf>) {
    let root = scratch(name);
    let mut shards = Vec::new();
    for k in 1..=2 {
        let dir = root.join(format!("shard-{k}"));
        let shard = format!("{k}/2");
        let (code, _, stderr) = wip(&[
            "robustness",
            "fig7",
            "--trials",
            "2",
            "--seed",
            "3",
            "--levels",
            "0,10",
            "--shard",
            &shard,
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{stderr}");
        shards.push(dir);
    }
    (root, shards)
}

/// Rewrites a shard's file with `edit`, and (when `digest` is set) its
/// manifest's digest to match, so that only the other checks can catch it.
fn tamper(dir: &Path, file: &str, edit: impl Fn(&str) -> String, redigest: bool) {
    let path = dir.join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, edit(&text)).unwrap();
    if redigest {
        let csv = std::fs::read(dir.join("robustness.csv")).unwrap();
        let manifest_path = dir.join("robustness-shard.json");
        let mut manifest: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&manifest_path).unwrap()).unwrap();
        manifest["digest"] = serde_json::Value::String(wip_cli::robustness::shards::digest(&csv));
        std::fs::write(&manifest_path, manifest.to_string()).unwrap();
    }
}

#[test]
fn the_merge_refuses_tampered_shards_naming_what_is_wrong_and_writes_nothing() {
    let second_row = |text: &str| text.lines().nth(1).unwrap().to_string();
    type Edit = Box<dyn Fn(&str) -> String>;
    let cases: Vec<(&str, &str, Edit, bool, &str)> = vec![
        (
            "an edited row",
            "robustness.csv",
            Box::new(|t: &str| t.replacen("true", "false", 1)),
            false,
            "SHA-256",
        ),
        (
            "an unknown controller",
            "robustness.csv",
            Box::new(|t: &str| t.replacen("\nparking,", "\nmystery,", 1)),
            true,
            "mystery",
        ),
        (
            "a duplicated row",
            "robustness.csv",
            Box::new(move |t: &str| format!("{t}{}\n", second_row(t))),
            true,
            "given twice",
        ),
        (
            "an edited level",
            "robustness.csv",
            Box::new(|t: &str| t.replacen(",0,", ",10,", 1)),
            true,
            "shard",
        ),
        (
            "a relabelled shard index",
            "robustness-shard.json",
            Box::new(|t: &str| t.replacen("\"index\": 1", "\"index\": 2", 1)),
            false,
            "shard",
        ),
        (
            "an index outside 1..n",
            "robustness-shard.json",
            Box::new(|t: &str| t.replacen("\"index\": 1", "\"index\": 7", 1)),
            false,
            "1 <= k <= n",
        ),
        (
            "a shard count near u64::MAX",
            "robustness-shard.json",
            Box::new(|t: &str| t.replace("\"count\": 2", "\"count\": 18446744073709551615")),
            false,
            "1 <= k <= n",
        ),
    ];
    for (name, file, edit, redigest, needle) in cases {
        let (root, shards) = two_shards("tamper");
        tamper(&shards[0], file, edit, redigest);
        let out = root.join("merged");
        let (code, _, stderr) = wip(&[
            "robustness-merge",
            shards[0].to_str().unwrap(),
            shards[1].to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{name}: {stderr}");
        assert!(
            stderr.contains(needle),
            "{name}: `{needle}` not in {stderr}"
        );
        assert!(files(&out).is_empty(), "{name}: wrote {:?}", files(&out));
    }
    // An --out that is one of the shards is refused; the shard is untouched.
    let (_, shards) = two_shards("tamper-out");
    let before = files(&shards[0]);
    let csv = std::fs::read(shards[0].join("robustness.csv")).unwrap();
    let (code, _, stderr) = wip(&[
        "robustness-merge",
        shards[0].to_str().unwrap(),
        shards[1].to_str().unwrap(),
        "--out",
        shards[0].to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("is the shard directory"), "{stderr}");
    assert_eq!(files(&shards[0]), before);
    assert_eq!(
        std::fs::read(shards[0].join("robustness.csv")).unwrap(),
        csv
    );
}

#[test]
fn a_scenario_files_own_imperfections_are_honoured_by_the_study() {
    let dir = scratch("own-imperfections");
    let file = dir.join("own.toml");
    std::fs::write(
        &file,
        "controller = \"velocity\"\nhorizon = 1.0\n[initial]\nalpha = 0.05\n[velocity]\nspeed = 0.0\nheading = 0.0\nalpha_m = 0.3\n[imperfections]\nmotor_torque_limit = 5.0\n",
    )
    .unwrap();
    let out = dir.join("out");
    let (code, _, stderr) = wip(&[
        "robustness",
        file.to_str().unwrap(),
        "--trials",
        "1",
        "--seed",
        "1",
        "--levels",
        "0",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let report = std::fs::read_to_string(out.join("robustness.json")).unwrap();
    assert!(
        report.contains("motor_torque_limit 5 N m"),
        "the conditions do not name the file's imperfections: {report}"
    );
    let rows = std::fs::read_to_string(out.join("robustness.csv")).unwrap();
    // The paper's controller saturates at the file's 5 N m limit: its
    // largest torque (the 11th column) is 5.
    let paper = rows.lines().find(|l| l.starts_with("paper,")).unwrap();
    let max_torque: f64 = paper.split(',').nth(10).unwrap().parse().unwrap();
    assert!(
        max_torque <= 5.0 + 1e-9,
        "max |τ| = {max_torque} in {paper}"
    );
}

#[test]
fn a_study_judges_a_file_by_its_claim_not_by_its_name() {
    let dir = scratch("claim-by-kind");
    // Named like a figure, with a horizon shorter than Fig. 3's claim window:
    // judged by its own claim (from 0.9 of its horizon), so trials are judged.
    let file = dir.join("fig3.toml");
    std::fs::write(
        &file,
        "name = \"fig3\"\ncontroller = \"velocity\"\nhorizon = 1.0\n[initial]\nalpha = 0.05\nv = 0.5\n[velocity]\nspeed = 0.0\nheading = 0.0\nalpha_m = 0.3\n",
    )
    .unwrap();
    let out = dir.join("out");
    let (code, _, stderr) = wip(&[
        "robustness",
        file.to_str().unwrap(),
        "--trials",
        "1",
        "--seed",
        "1",
        "--levels",
        "0",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let report = std::fs::read_to_string(out.join("robustness.json")).unwrap();
    assert!(report.contains("from 0.9 s on"), "{report}");
    assert!(!report.contains("from 20 s on"), "{report}");
}

#[test]
fn the_ekf_holds_when_the_gyro_gets_better_in_f64_and_f32() {
    // A perfect gyro (noise 0) and a nearly perfect one (1e-6 °/s/√Hz) must
    // not make the EKF trust it beyond its quantization, its model and its
    // arithmetic: the LQR holds Fig. 3 at c_z = 3R with it as with the
    // datasheet's 0.005, in f64 and in f32.
    let root = scratch("ekf-noise");
    for noise in ["0.0", "1e-6", "0.005"] {
        let sensors = root.join(format!("gyro-{noise}.toml"));
        std::fs::write(
            &sensors,
            format!("[sensors.gyro]\nnoise_density = {noise}\n"),
        )
        .unwrap();
        for precision in ["f64", "f32"] {
            let out = root.join(format!("{noise}-{precision}"));
            let (code, _, stderr) = wip(&[
                "robustness",
                "fig3",
                "--levels",
                "0",
                "--trials",
                "2",
                "--seed",
                "3",
                "--sensors",
                sensors.to_str().unwrap(),
                "--estimator",
                "ekf",
                "--precision",
                precision,
                "--out",
                out.to_str().unwrap(),
            ]);
            assert_eq!(code, 0, "{noise} {precision}: {stderr}");
            let report: serde_json::Value =
                serde_json::from_slice(&read(&out, "robustness.json")).unwrap();
            for cell in report["cells"].as_array().unwrap() {
                if cell["controller"] == "lqr" {
                    assert_eq!(
                        cell["successes"], cell["trials"],
                        "noise {noise}, {precision}: {cell}"
                    );
                }
            }
        }
    }
}

#[test]
fn a_drawn_plant_that_is_no_valid_robot_is_drawn_again_not_counted_as_a_failure() {
    // I_xz at 99 % of √(I_xx I_zz): at ±20 % about half the draws break
    // I_xz² < I_xx I_zz, a plant no rigid body has.
    let mut scenario = built_in("fig7").unwrap();
    for run in &mut scenario.runs {
        let p = &mut run.simulation.params;
        p.i_xz = 0.99 * (p.i_xx * p.i_zz).sqrt();
    }
    let study = Study {
        scenario,
        trials: 12,
        seed: 3,
        levels: vec![20.0],
        overlay: Overlay::default(),
        initial_spread: [0.0; 7],
    };
    let mut redrawn = 0;
    for trial in 0..study.trials {
        let id = wip_cli::robustness::TrialId {
            setup: 0,
            level: 0,
            trial,
        };
        let (run, _, redraws) = study.trial_run_redrawn(id);
        assert!(
            run.simulation.plant().is_ok(),
            "trial {trial}: an invalid plant ran"
        );
        redrawn += redraws;
        let row = study.run_trial(id);
        assert!(!row.reason.contains("invalid trial"), "{}", row.reason);
        assert_eq!(row.metrics[9], f64::from(redraws));
    }
    assert!(
        redrawn > 0,
        "no draw was invalid: the test would not see a redraw"
    );
}

//! Hostile input to `wip`: malformed and extreme scenario files, bad flags and
//! bad study settings. Every case must end in one of two outcomes, never a
//! third: exit 0 with the complete set of files, or exit 2 with a message that
//! names the key (or flag) and nothing written, no temporary file left and no
//! panic.
//!
//! `WIP_BIN=path cargo test -p wip-cli --test hostile` runs the same cases
//! against another build of `wip` (an older one, to see which cases it fails).
//!
//! Why one file of over 700 lines: most of it is the table of cases, one per
//! line or group; kept in one test binary, every case runs against one build
//! of `wip` and one runner, and a new case is a line added here.

mod common;

use std::path::Path;

use common::{files, scratch, wip};

/// One line of a scenario file: its table (`""` for the top level), key and
/// value as TOML text.
type Line = (&'static str, &'static str, String);

/// A scenario as TOML text, its lines grouped by table in first-seen order.
fn render(lines: &[Line]) -> String {
    let mut tables: Vec<&str> = Vec::new();
    for (table, _, _) in lines {
        if !tables.contains(table) {
            tables.push(table);
        }
    }
    tables.sort_by_key(|t| !t.is_empty());
    let mut text = String::new();
    for table in tables {
        if !table.is_empty() {
            text.push_str(&format!("[{table}]\n"));
        }
        for (t, key, value) in lines {
            if *t == table {
                text.push_str(&format!("{key} = {value}\n"));
            }
        }
    }
    text
}

fn velocity() -> Vec<Line> {
    vec![
        ("", "controller", "\"velocity\"".into()),
        ("", "horizon", "0.5".into()),
        ("initial", "alpha", "0.1".into()),
        ("initial", "v", "1.0".into()),
        ("velocity", "speed", "0.0".into()),
        ("velocity", "heading", "0.5".into()),
        ("velocity", "alpha_m", "0.3".into()),
    ]
}

fn position() -> Vec<Line> {
    vec![
        ("", "controller", "\"position\"".into()),
        ("", "horizon", "0.5".into()),
        ("initial", "rho", "1.0".into()),
        ("position", "alpha_max", "0.0873".into()),
    ]
}

/// `base` with `table.key` set to `value` (added if absent).
fn with(mut base: Vec<Line>, table: &'static str, key: &'static str, value: &str) -> Vec<Line> {
    match base.iter_mut().find(|(t, k, _)| *t == table && *k == key) {
        Some(line) => line.2 = value.to_string(),
        None => base.push((table, key, value.to_string())),
    }
    base
}

/// `base` without `table.key`.
fn without(mut base: Vec<Line>, table: &str, key: &str) -> Vec<Line> {
    base.retain(|(t, k, _)| !(*t == table && *k == key));
    base
}

/// What a case must end in.
enum Outcome {
    /// Exit 0 and exactly these files in `--out`.
    Written(&'static [&'static str]),
    /// Exit 2, every needle in stderr, nothing in `--out`.
    Refused(Vec<String>),
    /// Exit 3 (it ran, and what was asked for did not hold), every needle
    /// in stderr, and exactly these files in `--out`.
    Failed(&'static [&'static str], Vec<String>),
}

fn failed(files: &'static [&'static str], needles: &[&str]) -> Outcome {
    Outcome::Failed(files, needles.iter().map(|s| s.to_string()).collect())
}

fn refused(needles: &[&str]) -> Outcome {
    Outcome::Refused(needles.iter().map(|s| s.to_string()).collect())
}

struct Case {
    name: String,
    /// The scenario file written as `scenario.toml`, if any.
    file: Option<String>,
    /// The arguments; `{file}` and `{out}` are replaced by the paths.
    arguments: Vec<String>,
    outcome: Outcome,
}

fn simulate_file(name: impl Into<String>, lines: &[Line], outcome: Outcome) -> Case {
    Case {
        name: name.into(),
        file: Some(render(lines)),
        arguments: ["simulate", "{file}", "--out", "{out}"]
            .map(String::from)
            .to_vec(),
        outcome,
    }
}

fn command(name: impl Into<String>, arguments: &[&str], outcome: Outcome) -> Case {
    Case {
        name: name.into(),
        file: Some(render(&velocity())),
        arguments: arguments.iter().map(|s| s.to_string()).collect(),
        outcome,
    }
}

/// The scenario's files: its run's CSV, its figure and summary.json.
const SCENARIO_FILES: &[&str] = &["scenario.csv", "scenario.png", "summary.json"];

fn cases() -> Vec<Case> {
    let mut cases = Vec::new();
    // Values no number key accepts, for keys of every table.
    let keys: [(&'static str, &'static str); 15] = [
        ("", "horizon"),
        ("", "sample_rate"),
        ("", "output_rate"),
        ("velocity", "speed"),
        ("velocity", "heading"),
        ("velocity", "alpha_m"),
        ("velocity", "k_a"),
        ("velocity", "k_r"),
        ("initial", "alpha"),
        ("initial", "v"),
        ("initial", "x_o"),
        ("initial", "theta_dot"),
        ("params", "m_b"),
        ("params", "i_yy"),
        ("params", "c_z"),
    ];
    for (table, key) in keys {
        for value in ["nan", "inf", "-inf", "\"one\"", "true"] {
            cases.push(simulate_file(
                format!("{table}.{key} = {value}"),
                &with(velocity(), table, key, value),
                refused(&[key]),
            ));
        }
    }
    // Finite values outside the physical or accepted range.
    let ranges: [(&'static str, &'static str, &str); 22] = [
        ("", "horizon", "-1.0"),
        ("", "horizon", "1e6"),
        ("", "sample_rate", "0.0"),
        ("", "sample_rate", "1e7"),
        ("", "output_rate", "0.0"),
        ("", "output_rate", "5000.0"),
        ("velocity", "speed", "1e3"),
        ("velocity", "heading", "1e4"),
        ("velocity", "alpha_m", "2.0"),
        ("velocity", "k_a", "-1.0"),
        ("initial", "alpha", "0.5"),
        ("initial", "v", "1e3"),
        ("initial", "x_o", "1e300"),
        ("initial", "alpha_dot", "1e4"),
        ("params", "m_b", "1e-300"),
        ("params", "m_b", "1e300"),
        ("params", "r", "100.0"),
        ("params", "b", "0.0"),
        ("params", "i_xx", "100.0"),
        ("params", "i_wa", "1.0"),
        ("params", "g", "1e3"),
        ("params", "i_zz", "1e-300"),
    ];
    for (table, key, value) in ranges {
        cases.push(simulate_file(
            format!("{table}.{key} = {value} (out of range)"),
            &with(velocity(), table, key, value),
            refused(&[key]),
        ));
    }
    // Unknown keys, at every table.
    for (table, key) in [
        ("", "horizn"),
        ("params", "q"),
        ("initial", "z"),
        ("velocity", "gain"),
        ("integrator", "order"),
        ("safety", "limit"),
        ("imperfections", "noise_level"),
        ("claim", "until"),
    ] {
        let mut lines = with(velocity(), table, key, "1.0");
        if table == "integrator" {
            lines = with(lines, "integrator", "method", "\"rk4\"");
        }
        cases.push(simulate_file(
            format!("unknown key {table}.{key}"),
            &lines,
            refused(&[key]),
        ));
    }
    // A controller's table where another controller runs.
    for (base, table, key, value, name) in [
        (velocity(), "lqr", "speed", "1.0", "[lqr]"),
        (velocity(), "position", "alpha_max", "0.1", "[position]"),
        (velocity(), "parking", "alpha_max", "0.1", "[parking]"),
        (position(), "velocity", "speed", "1.0", "[velocity]"),
        (position(), "parking", "alpha_max", "0.1", "[parking]"),
        (position(), "lqr", "speed", "1.0", "[lqr]"),
    ] {
        cases.push(simulate_file(
            format!("unused table {name}"),
            &with(base, table, key, value),
            refused(&[name]),
        ));
    }
    // Missing what is required.
    cases.push(simulate_file(
        "no controller",
        &without(velocity(), "", "controller"),
        refused(&["controller"]),
    ));
    cases.push(simulate_file(
        "no horizon",
        &without(velocity(), "", "horizon"),
        refused(&["horizon"]),
    ));
    cases.push(simulate_file(
        "velocity without [velocity]",
        &velocity()
            .into_iter()
            .filter(|l| l.0 != "velocity")
            .collect::<Vec<_>>(),
        refused(&["[velocity]"]),
    ));
    cases.push(simulate_file(
        "position without [position]",
        &position()
            .into_iter()
            .filter(|l| l.0 != "position")
            .collect::<Vec<_>>(),
        refused(&["[position]"]),
    ));
    cases.push(simulate_file(
        "unknown controller",
        &with(velocity(), "", "controller", "\"speed\""),
        refused(&["controller", "speed"]),
    ));
    // Starts that cannot be.
    cases.push(simulate_file(
        "rho and x_o",
        &with(position(), "initial", "x_o", "1.0"),
        refused(&["rho", "x_o"]),
    ));
    cases.push(simulate_file(
        "phi = inf",
        &with(position(), "initial", "phi", "inf"),
        refused(&["initial.phi"]),
    ));
    cases.push(simulate_file(
        "rho = -1",
        &with(position(), "initial", "rho", "-1.0"),
        refused(&["initial.rho"]),
    ));
    // Claims that judge nothing, or a key of the other kind.
    cases.push(simulate_file(
        "claim.from at the horizon",
        &with(velocity(), "claim", "from", "0.5"),
        refused(&["claim.from"]),
    ));
    cases.push(simulate_file(
        "claim.from < 0",
        &with(velocity(), "claim", "from", "-1.0"),
        refused(&["claim.from"]),
    ));
    cases.push(simulate_file(
        "claim.speed_band = 0",
        &with(velocity(), "claim", "speed_band", "0.0"),
        refused(&["claim.speed_band"]),
    ));
    cases.push(simulate_file(
        "claim.rho_bound for velocity",
        &with(velocity(), "claim", "rho_bound", "1.0"),
        refused(&["claim.rho_bound"]),
    ));
    cases.push(simulate_file(
        "claim.from for position",
        &with(position(), "claim", "from", "0.1"),
        refused(&["claim.from"]),
    ));
    // Unbounded work, refused before it starts.
    cases.push(simulate_file(
        "rk4 step 1e-12",
        &with(
            with(velocity(), "integrator", "method", "\"rk4\""),
            "integrator",
            "step",
            "1e-12",
        ),
        refused(&["integrator.step", "1e8"]),
    ));
    cases.push(simulate_file(
        "dormand-prince tolerance 1e-300",
        &with(
            with(velocity(), "integrator", "method", "\"dormand-prince\""),
            "integrator",
            "tolerance",
            "1e-300",
        ),
        refused(&["integrator.tolerance"]),
    ));
    cases.push(simulate_file(
        "1e11 samples",
        &with(
            with(velocity(), "", "horizon", "1e5"),
            "",
            "sample_rate",
            "1e6",
        ),
        refused(&["horizon", "1e7 samples"]),
    ));
    cases.push(simulate_file(
        "malformed",
        &[("", "controller", "= \"velocity\"".into())],
        refused(&["malformed"]),
    ));

    // Valid files: the complete set of files.
    cases.push(simulate_file(
        "valid velocity",
        &velocity(),
        Outcome::Written(SCENARIO_FILES),
    ));
    cases.push(simulate_file(
        "valid position",
        &position(),
        Outcome::Written(SCENARIO_FILES),
    ));
    cases.push(simulate_file(
        "valid parking",
        &[
            ("", "controller", "\"parking\"".into()),
            ("", "horizon", "0.5".into()),
            ("initial", "rho", "1.0".into()),
            ("parking", "alpha_max", "0.0873".into()),
        ],
        Outcome::Written(SCENARIO_FILES),
    ));
    cases.push(simulate_file(
        "valid lqr",
        &[
            ("", "controller", "\"lqr\"".into()),
            ("", "horizon", "0.5".into()),
            ("initial", "alpha", "0.05".into()),
            ("lqr", "speed", "1.0".into()),
            ("lqr", "heading", "0.0".into()),
        ],
        Outcome::Written(SCENARIO_FILES),
    ));
    cases.push(simulate_file(
        "valid dormand-prince",
        &with(velocity(), "integrator", "method", "\"dormand-prince\""),
        Outcome::Written(SCENARIO_FILES),
    ));
    cases.push(simulate_file(
        "valid output rate",
        &with(velocity(), "", "output_rate", "50.0"),
        Outcome::Written(SCENARIO_FILES),
    ));
    cases.push(simulate_file(
        "valid claim",
        &with(velocity(), "claim", "from", "0.25"),
        Outcome::Written(SCENARIO_FILES),
    ));
    cases.push(simulate_file(
        "valid imperfections",
        &with(
            with(velocity(), "imperfections", "motor_torque_limit", "40.0"),
            "imperfections",
            "measurement_delay",
            "1",
        ),
        Outcome::Written(SCENARIO_FILES),
    ));

    // Flags of `wip simulate`.
    for (name, arguments, needle) in [
        (
            "repeated --out",
            vec!["simulate", "{file}", "--out", "{out}", "--out", "{out}"],
            "--out",
        ),
        (
            "--output-rate 0",
            vec!["simulate", "{file}", "--out", "{out}", "--output-rate", "0"],
            "output_rate",
        ),
        (
            "--output-rate -5",
            vec![
                "simulate",
                "{file}",
                "--out",
                "{out}",
                "--output-rate",
                "-5",
            ],
            "output_rate",
        ),
        (
            "--output-rate nan",
            vec![
                "simulate",
                "{file}",
                "--out",
                "{out}",
                "--output-rate",
                "nan",
            ],
            "output_rate",
        ),
        (
            "--output-rate 1e9",
            vec![
                "simulate",
                "{file}",
                "--out",
                "{out}",
                "--output-rate",
                "1e9",
            ],
            "output_rate",
        ),
        (
            "--output-rate fast",
            vec![
                "simulate",
                "{file}",
                "--out",
                "{out}",
                "--output-rate",
                "fast",
            ],
            "--output-rate",
        ),
        (
            "unknown flag",
            vec!["simulate", "{file}", "--out", "{out}", "--fast"],
            "--fast",
        ),
        (
            "no scenario",
            vec!["simulate", "--out", "{out}"],
            "<SCENARIO>",
        ),
        (
            "empty --out",
            vec!["simulate", "{file}", "--out", ""],
            "--out",
        ),
        (
            "unknown scenario",
            vec!["simulate", "fig9", "--out", "{out}"],
            "fig9",
        ),
        (
            "missing file",
            vec!["simulate", "{out}/none.toml", "--out", "{out}"],
            "none.toml",
        ),
        (
            "repeated --imperfections",
            vec![
                "simulate",
                "fig7",
                "--out",
                "{out}",
                "--imperfections",
                "{file}",
                "--imperfections",
                "{file}",
            ],
            "--imperfections",
        ),
        (
            "sweep --starts 0",
            vec![
                "simulate",
                "position-sweep",
                "--out",
                "{out}",
                "--starts",
                "0",
            ],
            "--starts",
        ),
        (
            "sweep --seed -1",
            vec![
                "simulate",
                "position-sweep",
                "--out",
                "{out}",
                "--seed",
                "-1",
            ],
            "--seed",
        ),
        (
            "sweep --threads 0",
            vec![
                "simulate",
                "position-sweep",
                "--out",
                "{out}",
                "--threads",
                "0",
            ],
            "--threads",
        ),
    ] {
        cases.push(command(name, &arguments, refused(&[needle])));
    }
    // Flags and settings of `wip robustness`.
    let study = |extra: &[&'static str]| -> Vec<&'static str> {
        let mut arguments = vec![
            "robustness",
            "fig7",
            "--trials",
            "1",
            "--seed",
            "1",
            "--out",
            "{out}",
        ];
        arguments.extend_from_slice(extra);
        arguments
    };
    for (name, arguments, needle) in [
        (
            "--trials 0",
            vec![
                "robustness",
                "fig7",
                "--trials",
                "0",
                "--seed",
                "1",
                "--out",
                "{out}",
            ],
            "--trials",
        ),
        (
            "--trials 10000001",
            vec![
                "robustness",
                "fig7",
                "--trials",
                "10000001",
                "--seed",
                "1",
                "--out",
                "{out}",
            ],
            "--trials",
        ),
        (
            "a million trials per run",
            vec![
                "robustness",
                "fig3",
                "--trials",
                "1000000",
                "--seed",
                "1",
                "--out",
                "{out}",
            ],
            "--shard",
        ),
        (
            "--seed -1",
            vec![
                "robustness",
                "fig7",
                "--trials",
                "1",
                "--seed",
                "-1",
                "--out",
                "{out}",
            ],
            "--seed",
        ),
        ("--levels 100", study(&["--levels", "100"]), "100"),
        ("--levels 5,5", study(&["--levels", "5,5"]), "twice"),
        ("--levels nan", study(&["--levels", "nan"]), "--levels"),
        ("--shard 0/2", study(&["--shard", "0/2"]), "--shard"),
        ("--shard 3/2", study(&["--shard", "3/2"]), "--shard"),
        ("--threads 0", study(&["--threads", "0"]), "--threads"),
        (
            "scenario lqr",
            vec![
                "robustness",
                "lqr",
                "--trials",
                "1",
                "--seed",
                "1",
                "--out",
                "{out}",
            ],
            "lqr",
        ),
        (
            "scenario position",
            vec![
                "robustness",
                "position",
                "--trials",
                "1",
                "--seed",
                "1",
                "--out",
                "{out}",
            ],
            "position",
        ),
        ("repeated --seed", study(&["--seed", "2"]), "--seed"),
        (
            "merge without shards",
            vec!["robustness-merge", "--out", "{out}"],
            "no shard directories",
        ),
    ] {
        cases.push(command(name, &arguments, refused(&[needle])));
    }
    cases
}

/// Whether `out` holds exactly the files `expected`.
fn wrote_exactly(out: &Path, expected: &[&str], shown: &str) -> Result<(), String> {
    let mut expected: Vec<String> = expected.iter().map(|s| s.to_string()).collect();
    expected.sort();
    if files(out) == expected {
        Ok(())
    } else {
        Err(format!(
            "wrote {:?}, expected {expected:?}: {shown}",
            files(out)
        ))
    }
}

fn run_case(case: &Case) -> Result<(), String> {
    let dir = scratch("hostile");
    let file = dir.join("scenario.toml");
    if let Some(text) = &case.file {
        std::fs::write(&file, text).map_err(|e| e.to_string())?;
    }
    let out = dir.join("out");
    let arguments: Vec<String> = case
        .arguments
        .iter()
        .map(|a| {
            a.replace("{file}", file.to_str().unwrap_or(""))
                .replace("{out}", out.to_str().unwrap_or(""))
        })
        .collect();
    let arguments: Vec<&str> = arguments.iter().map(String::as_str).collect();
    let (code, _, stderr) = wip(&arguments);
    let shown = format!("{}: exit {code}, stderr: {stderr}", case.name);
    if stderr.contains("panicked") || code == 101 {
        return Err(format!("panic: {shown}"));
    }
    // No temporary or set-aside file anywhere in the scratch directory.
    let stray: Vec<String> = files(&dir)
        .into_iter()
        .chain(files(&out))
        .filter(|f| f.starts_with('.'))
        .collect();
    if !stray.is_empty() {
        return Err(format!("left {stray:?}: {shown}"));
    }
    match &case.outcome {
        Outcome::Written(expected) => {
            if code != 0 {
                return Err(format!("expected exit 0: {shown}"));
            }
            wrote_exactly(&out, expected, &shown)?;
        }
        Outcome::Failed(expected, needles) => {
            if code != 3 {
                return Err(format!("expected exit 3: {shown}"));
            }
            for needle in needles {
                if !stderr.contains(needle.as_str()) {
                    return Err(format!("`{needle}` not named: {shown}"));
                }
            }
            wrote_exactly(&out, expected, &shown)?;
        }
        Outcome::Refused(needles) => {
            if code != 2 {
                return Err(format!("expected exit 2: {shown}"));
            }
            for needle in needles {
                if !stderr.contains(needle.as_str()) {
                    return Err(format!("`{needle}` not named: {shown}"));
                }
            }
            if !files(&out).is_empty() && !Path::new(&out).join("none.toml").exists() {
                return Err(format!("wrote {:?}: {shown}", files(&out)));
            }
        }
    }
    Ok(())
}

/// Sensors files and estimator flags that are wrong: each is refused naming
/// its key or flag, before anything runs (the sensors file is `{file}`).
fn sensor_cases() -> Vec<Case> {
    let sensing = |estimator: &str| -> Vec<String> {
        [
            "simulate",
            "fig4",
            "--out",
            "{out}",
            "--sensors",
            "{file}",
            "--estimator",
            estimator,
        ]
        .map(String::from)
        .to_vec()
    };
    let mut cases = Vec::new();
    for (name, text, needle) in [
        (
            "a negative gyro noise density",
            "[sensors.gyro]\nnoise_density = -0.005\n",
            "sensors.gyro.noise_density",
        ),
        (
            "a negative accelerometer noise density",
            "[sensors.accelerometer]\nnoise_density = -400.0\n",
            "sensors.accelerometer.noise_density",
        ),
        (
            "a NaN gyro noise density",
            "[sensors.gyro]\nnoise_density = nan\n",
            "sensors.gyro.noise_density",
        ),
        (
            "0 counts per revolution",
            "[sensors.encoders]\ncounts_per_revolution = 0\n",
            "sensors.encoders.counts_per_revolution",
        ),
        (
            "-90 counts per revolution",
            "[sensors.encoders]\ncounts_per_revolution = -90\n",
            "sensors.encoders.counts_per_revolution",
        ),
        (
            "fractional counts per revolution",
            "[sensors.encoders]\ncounts_per_revolution = 90.5\n",
            "counts_per_revolution",
        ),
        (
            "an IMU faster than the loop",
            "[sensors.imu]\nrate = 5000.0\n",
            "sensors.imu.rate",
        ),
        (
            "an IMU rate of 0",
            "[sensors.imu]\nrate = 0.0\n",
            "sensors.imu.rate",
        ),
        (
            "a NaN mount",
            "[sensors.imu]\nmount_x = nan\n",
            "sensors.imu.mount_x",
        ),
        (
            "an infinite mount",
            "[sensors.imu]\nmount_z = inf\n",
            "sensors.imu.mount_z",
        ),
        (
            "a mount 20 m up",
            "[sensors.imu]\nmount_z = 20.0\n",
            "sensors.imu.mount_z",
        ),
        (
            "a gyro full scale of 0",
            "[sensors.gyro]\nfull_scale = 0.0\n",
            "sensors.gyro.full_scale",
        ),
        (
            "an accelerometer bias of 2 g",
            "[sensors.accelerometer]\nbias = [2000.0, 0.0, 0.0]\n",
            "sensors.accelerometer.bias",
        ),
        (
            "a gyro bias of two axes",
            "[sensors.gyro]\nbias = [0.5, 0.5]\n",
            "malformed sensors file",
        ),
        (
            "an unknown key",
            "[sensors.gyro]\nnois_density = 0.005\n",
            "nois_density",
        ),
        (
            "an unknown table",
            "[sensors.magnetometer]\nnoise = 1.0\n",
            "magnetometer",
        ),
        (
            "no [sensors] table",
            "[imperfections]\nseed = 1\n",
            "sensors",
        ),
        ("a negative seed", "[sensors]\nseed = -1\n", "seed"),
    ] {
        cases.push(Case {
            name: name.to_string(),
            file: Some(text.to_string()),
            arguments: sensing("ekf"),
            outcome: refused(&[needle]),
        });
    }
    cases.push(Case {
        name: "an unknown estimator".to_string(),
        file: Some("[sensors]\nseed = 1\n".to_string()),
        arguments: sensing("kalman"),
        outcome: refused(&["--estimator", "kalman"]),
    });
    cases.push(Case {
        name: "--sensors with the estimator truth".to_string(),
        file: Some("[sensors]\nseed = 1\n".to_string()),
        arguments: sensing("truth"),
        outcome: refused(&["--sensors", "truth"]),
    });
    cases.push(Case {
        name: "a missing sensors file".to_string(),
        file: None,
        arguments: sensing("complementary"),
        outcome: refused(&["cannot read sensors file"]),
    });
    cases.push(Case {
        name: "a study with an unknown estimator".to_string(),
        file: None,
        arguments: [
            "robustness",
            "fig7",
            "--trials",
            "1",
            "--seed",
            "1",
            "--out",
            "{out}",
            "--estimator",
            "ukf",
        ]
        .map(String::from)
        .to_vec(),
        outcome: refused(&["--estimator", "ukf"]),
    });
    cases.push(Case {
        name: "a study with an IMU faster than the loop".to_string(),
        file: Some("[sensors.imu]\nrate = 400.0\n".to_string()),
        arguments: [
            "robustness",
            "fig7",
            "--trials",
            "1",
            "--seed",
            "1",
            "--out",
            "{out}",
            "--sensors",
            "{file}",
            "--estimator",
            "ekf",
        ]
        .map(String::from)
        .to_vec(),
        outcome: refused(&["sensors.imu.rate"]),
    });
    cases
}

#[test]
fn every_hostile_sensors_file_or_estimator_flag_is_refused_naming_it() {
    let cases = sensor_cases();
    assert_all_hold(&cases);
}

#[test]
fn every_hostile_input_is_refused_naming_it_or_written_whole() {
    let cases = cases();
    assert!(cases.len() >= 100, "only {} cases", cases.len());
    assert_all_hold(&cases);
}

/// The paper's robot file with `from` replaced by `to` (the case fails if
/// `from` is not in it).
fn robot_file(from: &str, to: &str) -> String {
    edited_robot("table-i.toml", from, to)
}

/// A robot file of `robots/` with `from` replaced by `to`.
fn edited_robot(name: &str, from: &str, to: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../robots")
        .join(name);
    let text = std::fs::read_to_string(path).unwrap_or_default();
    assert!(text.contains(from), "`{from}` is not in robots/{name}");
    text.replacen(from, to, 1)
}

fn arguments(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

/// `wip simulate fig4` with the EKF on the sensors file `text`.
fn on_sensors(name: &str, text: &str, outcome: Outcome) -> Case {
    Case {
        name: name.to_string(),
        file: Some(text.to_string()),
        arguments: arguments(&[
            "simulate",
            "fig4",
            "--sensors",
            "{file}",
            "--estimator",
            "ekf",
            "--out",
            "{out}",
        ]),
        outcome,
    }
}

/// The second round: every defect class of the hostile report, each case
/// the input that reproduced it (`{file}` is the case's file).
fn second_round_cases() -> Vec<Case> {
    let on_robot = |name: &str, text: String, outcome: Outcome| Case {
        name: name.to_string(),
        file: Some(text),
        arguments: arguments(&["simulate", "fig3", "--robot", "{file}", "--out", "{out}"]),
        outcome,
    };
    let mut cases = vec![
        // A: absurd but finite results.
        on_robot(
            "A: c_x = 10 m ends as an implausible run, not at -51 344 m/s",
            robot_file("c_x = 0.0", "c_x = 10.0"),
            failed(
                &["fig3-cz.csv", "summary.json"],
                &["implausible", "fig3-cz"],
            ),
        ),
        simulate_file(
            "A: k_r = 1e300",
            &with(velocity(), "velocity", "k_r", "1e300"),
            refused(&["velocity.k_r", "1e9"]),
        ),
        simulate_file(
            "A: a position law's rho_max of 1e-300 m is refused, not a k_sigma of 1e299",
            &with(position(), "position", "rho_max", "1e-300"),
            refused(&["position.rho_max", "rho(0) = 1 m"]),
        ),
        on_sensors(
            "A: an IMU at 1e-300 Hz",
            "[sensors.imu]\nrate = 1e-300\n",
            refused(&["sensors.imu.rate", "1e-300", "20 Hz"]),
        ),
        // E: malformed input.
        on_sensors(
            "E: a bias of four elements",
            "[sensors.gyro]\nbias = [0.5, 0.5, 0.5, 5.0]\n",
            refused(&["sensors.gyro.bias", "exactly 3", "found 4"]),
        ),
        Case {
            name: "E: a bound of three elements".to_string(),
            file: Some("[bounds]\nk_a = [1, 2, 3]\n".to_string()),
            arguments: arguments(&[
                "tune", "velocity", "fig3", "--bounds", "{file}", "--budget", "1", "--trials",
                "73", "--out", "{out}",
            ]),
            outcome: refused(&["bounds.k_a", "exactly 2", "found 3"]),
        },
        on_robot(
            "E: a newline in a robot's name (a forged `wrote` line)",
            robot_file("name = \"", "name = \"x\\nwrote /etc/passwd "),
            refused(&["robot.name", "control characters"]),
        ),
        on_robot(
            "E: an ANSI escape in a robot's name",
            robot_file("name = \"", "name = \"\\u001b[31m"),
            refused(&["robot.name", "control characters"]),
        ),
        // J: messages.
        Case {
            name: "J: an LQR weight named by its key".to_string(),
            file: Some("[lqr]\ntorque_weight = -1\n".to_string()),
            arguments: arguments(&["simulate", "lqr", "--gains", "{file}", "--out", "{out}"]),
            outcome: refused(&["[lqr]", "`torque_weight`"]),
        },
    ];
    let on_balboa = |name: &str, from: &str, to: &str, outcome: Outcome| Case {
        name: name.to_string(),
        file: Some(edited_robot("balboa.toml", from, to)),
        arguments: arguments(&["simulate", "fig3", "--robot", "{file}", "--out", "{out}"]),
        outcome,
    };
    cases.extend([
        // B: impossible robots.
        on_robot(
            "B: a wheel's I_wa above m_w r²",
            robot_file("i_wa = 0.1563\ni_wd = 0.0781", "i_wa = 1.0e6\ni_wd = 1.0e6"),
            refused(&["parameters.i_wa", "m_w r²"]),
        ),
        on_robot(
            "B: a body's inertia of 1e6 kg m² on 35 kg",
            robot_file(
                "i_xx = 2.1073\ni_yy = 1.8229\ni_zz = 0.649",
                "i_xx = 1.0e6\ni_yy = 1.0e6\ni_zz = 1.0e6",
            ),
            refused(&["parameters.i_xx", "m_b (10 m)²"]),
        ),
        on_balboa(
            "B: k_t = 50 with k_e = 0.001, more power out than in",
            "torque_constant = 1.29e-3",
            "torque_constant = 50.0",
            refused(&["motor.torque_constant", "back_emf_constant"]),
        ),
        on_balboa(
            "L: k_t 20 times k_e (a unit slip the audit called sound)",
            "torque_constant = 1.29e-3",
            "torque_constant = 3.34e-2",
            refused(&["motor.torque_constant"]),
        ),
        // J: a stiff drive is refused naming R_m, not reported as a fall.
        on_balboa(
            "J: a motor resistance of 1e-4 Ω",
            "resistance = 3.75",
            "resistance = 1e-4",
            refused(&["motor.resistance", "0.0001", "integrator.step"]),
        ),
        on_robot(
            "J: a robot file's type error names its key and line",
            robot_file("m_b = 35.0", "m_b = \"35\""),
            refused(&["parameters.m_b", "invalid type"]),
        ),
        Case {
            // A scenario file's speeds are the user's (a built-in one is
            // scaled to the robot).
            name: "J: a speed the back-EMF cannot reach blames the back-EMF, not zero friction"
                .to_string(),
            file: Some(render(&with(velocity(), "velocity", "speed", "7.0"))),
            arguments: arguments(&[
                "simulate",
                "{file}",
                "--robot",
                "../robots/balboa.toml",
                "--out",
                "{out}",
            ]),
            outcome: refused(&["back-EMF", "1.564 m/s"]),
        },
        // E: a scenario's [params] and a robot file.
        Case {
            name: "E: a scenario's [params] with --robot".to_string(),
            file: Some(render(&with(velocity(), "params", "m_b", "30.0"))),
            arguments: arguments(&[
                "simulate",
                "{file}",
                "--robot",
                "../robots/table-i.toml",
                "--out",
                "{out}",
            ]),
            outcome: refused(&["[params]", "--robot"]),
        },
        // G: gains tuned for another robot.
        Case {
            name: "G: gains tuned for the Balboa applied to Table I".to_string(),
            file: Some(
                "[velocity]\nk_a = 500.0\n\n[tuned_for]\nrobot = \"Balboa\"\nm_b = 0.32\nm_w = 0.02\nr = 0.04\nb = 0.05\n"
                    .to_string(),
            ),
            arguments: arguments(&["simulate", "fig3", "--gains", "{file}", "--out", "{out}"]),
            outcome: refused(&["tuned for robot `Balboa`", "m_b = 35 kg"]),
        },
    ]);
    // D: nothing feasible. Motors of 0.1 N m cannot hold Table I: every
    // trial falls within a second, for every candidate.
    cases.push(Case {
        name: "D: a tuning with no feasible candidate exits 3 and keeps the closest".to_string(),
        file: Some("[imperfections]\nmotor_torque_limit = 0.1\n".to_string()),
        arguments: arguments(&[
            "tune",
            "velocity",
            "fig3",
            "--imperfections",
            "{file}",
            "--budget",
            "2",
            "--trials",
            "73",
            "--report-trials",
            "2",
            "--out",
            "{out}",
        ]),
        outcome: failed(
            &[
                "convergence.csv",
                "convergence.png",
                "report.json",
                "tuned.toml",
            ],
            &[
                "no candidate of 3 evaluations met the constraint",
                "not gains to use",
            ],
        ),
    });
    // C: an empty shard.
    cases.push(command(
        "C: --shard 3/3 of a study of 2 trials",
        &[
            "robustness",
            "fig7",
            "--trials",
            "1",
            "--seed",
            "1",
            "--levels",
            "0",
            "--shard",
            "3/3",
            "--out",
            "{out}",
        ],
        refused(&["--shard 3/3", "n <= 2"]),
    ));
    cases
}

/// The builder's imperfections and the firmware's compensations, each key
/// out of its range or on a drive it does not apply to (Table I is a torque
/// drive; Balboa a voltage drive).
fn builder_cases() -> Vec<Case> {
    let mut cases = Vec::new();
    let table_i = [
        (
            "imperfections.dead_zone",
            "fraction",
            "0.9",
            vec!["dead_zone.fraction", "0.6"],
        ),
        (
            "imperfections.dead_zone",
            "torque",
            "-1.0",
            vec!["dead_zone.torque"],
        ),
        (
            "imperfections.dead_zone",
            "volts",
            "1.0",
            vec!["dead_zone.volts", "voltage drive"],
        ),
        (
            "imperfections.dead_zone",
            "fraction",
            "0.1",
            vec!["dead_zone.fraction", "motor_torque_limit"],
        ),
        (
            "imperfections.loop_timing",
            "jitter",
            "0.001",
            vec!["loop_timing.jitter", "sample period"],
        ),
        (
            "imperfections.loop_timing",
            "jitter",
            "-1e-4",
            vec!["loop_timing.jitter"],
        ),
        (
            "imperfections.loop_timing",
            "overrun_rate",
            "0.7",
            vec!["overrun_rate", "0.5"],
        ),
        (
            "imperfections.imu_rotation",
            "pitch",
            "4.0",
            vec!["imu_rotation.pitch", "π"],
        ),
        ("imperfections.imu_rotation", "tilt", "0.1", vec!["tilt"]),
        (
            "imperfections.imu_rotation",
            "yaw",
            "3.14",
            vec!["imu_rotation.yaw", "estimator"],
        ),
        (
            "imperfections",
            "center_of_mass_offset",
            "0.2",
            vec!["center_of_mass_offset", "c_z"],
        ),
        (
            "imperfections",
            "center_of_mass_offset",
            "nan",
            vec!["center_of_mass_offset"],
        ),
        ("compensation", "dead_zone", "1.0", vec!["dead_zone"]),
        ("compensation", "trim", "true", vec!["trim"]),
        (
            "imperfections.backlash",
            "play",
            "0.5",
            vec!["backlash.play", "0.2"],
        ),
        (
            "imperfections.backlash",
            "play",
            "0.03",
            vec!["imperfections.backlash.play", "geared robot"],
        ),
    ];
    for (table, key, value, needles) in table_i {
        let needles: Vec<&str> = needles.to_vec();
        cases.push(simulate_file(
            format!("{table}.{key} = {value}"),
            &with(velocity(), table, key, value),
            refused(&needles),
        ));
    }
    // Two units for one dead zone.
    cases.push(simulate_file(
        "a dead zone in two units",
        &with(
            with(velocity(), "imperfections.dead_zone", "torque", "1.0"),
            "imperfections.dead_zone",
            "fraction",
            "0.1",
        ),
        refused(&["imperfections.dead_zone", "exactly one"]),
    ));
    // A battery: on a torque drive, out of its ranges, and incomplete.
    let battery = |full: &str, empty: &str, capacity: &str| {
        let lines = with(velocity(), "imperfections.battery", "full_voltage", full);
        let lines = with(lines, "imperfections.battery", "empty_voltage", empty);
        let lines = with(lines, "imperfections.battery", "capacity", capacity);
        with(lines, "imperfections.battery", "internal_resistance", "0.2")
    };
    // The gears' play: its contact and damping out of range.
    let backlash = |key: &'static str, value: &'static str| {
        with(
            with(velocity(), "imperfections.backlash", "play", "0.03"),
            "imperfections.backlash",
            key,
            value,
        )
    };
    cases.push(simulate_file(
        "a gear's contact above 2 kHz",
        &backlash("contact_frequency", "5000.0"),
        refused(&["backlash.contact_frequency", "2000"]),
    ));
    cases.push(simulate_file(
        "a gear's damping ratio above 1",
        &backlash("damping_ratio", "1.5"),
        refused(&["backlash.damping_ratio", "[0, 1]"]),
    ));
    cases.push(simulate_file(
        "a gear's play without its angle",
        &without(
            backlash("damping_ratio", "0.1"),
            "imperfections.backlash",
            "play",
        ),
        refused(&["play"]),
    ));
    cases.push(simulate_file(
        "a battery on a torque drive",
        &battery("8.4", "6.6", "2.0"),
        refused(&["imperfections.battery", "voltage drive"]),
    ));
    cases.push(simulate_file(
        "a battery empty above full",
        &battery("8.4", "9.0", "2.0"),
        refused(&["battery.empty_voltage", "full_voltage"]),
    ));
    cases.push(simulate_file(
        "a battery of no capacity",
        &battery("8.4", "6.6", "0.0"),
        refused(&["battery.capacity"]),
    ));
    cases.push(simulate_file(
        "a battery without its resistance",
        &without(
            battery("8.4", "6.6", "2.0"),
            "imperfections.battery",
            "internal_resistance",
        ),
        refused(&["internal_resistance"]),
    ));
    cases.push(simulate_file(
        "a battery charged over full",
        &with(
            battery("8.4", "6.6", "2.0"),
            "imperfections.battery",
            "initial_charge",
            "1.5",
        ),
        refused(&["battery.initial_charge"]),
    ));
    cases
}

#[test]
fn every_builder_imperfection_out_of_range_is_refused_naming_it() {
    let cases = builder_cases();
    assert_all_hold(&cases);
}

#[test]
fn every_defect_class_of_the_second_round_is_refused_or_fails_whole() {
    let cases = second_round_cases();
    assert_all_hold(&cases);
}

/// Runs `wip` and returns (exit code, stderr); the arguments' `{out}` is
/// `out`.
fn run_in(out: &Path, list: &[&str]) -> (i32, String) {
    let list: Vec<String> = list
        .iter()
        .map(|a| a.replace("{out}", out.to_str().unwrap_or("")))
        .collect();
    let list: Vec<&str> = list.iter().map(String::as_str).collect();
    let (code, _, stderr) = wip(&list);
    (code, stderr)
}

#[test]
fn a_far_speed_target_is_pursued_at_the_barrier_not_given_up() {
    // [velocity] speed = 50 left Table I standing still for the whole run.
    let dir = scratch("far-speed");
    let file = dir.join("far.toml");
    std::fs::write(
        &file,
        "controller = \"velocity\"\nhorizon = 30.0\n[velocity]\nspeed = 50.0\nheading = 0.0\nalpha_m = 0.3\n",
    )
    .unwrap();
    let out = dir.join("out");
    let (code, stderr) = run_in(
        &out,
        &["simulate", file.to_str().unwrap(), "--out", "{out}"],
    );
    assert_eq!(code, 0, "{stderr}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let v = summary["runs"][0]["final_state"]["v"].as_f64().unwrap();
    assert!(v > 20.0, "final v = {v} m/s");
}

#[test]
fn shards_of_different_robots_do_not_merge_and_effects_are_the_robots_own() {
    let dir = scratch("robot-shards");
    let shard = |name: &str, extra: &[&str], k: &str| {
        let out = dir.join(name);
        let mut list = vec![
            "robustness",
            "fig7",
            "--trials",
            "2",
            "--seed",
            "1",
            "--levels",
            "0",
            "--shard",
            k,
            "--out",
            "{out}",
        ];
        list.extend_from_slice(extra);
        let (code, stderr) = run_in(&out, &list);
        assert_eq!(code, 0, "{stderr}");
        out
    };
    let table_i = shard("table-i", &[], "1/2");
    let balboa = shard("balboa", &["--robot", "../robots/balboa.toml"], "2/2");
    let merged = dir.join("merged");
    let (code, stderr) = run_in(
        &merged,
        &[
            "robustness-merge",
            table_i.to_str().unwrap(),
            balboa.to_str().unwrap(),
            "--out",
            "{out}",
        ],
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("configuration digests"), "{stderr}");
    assert!(files(&merged).is_empty());
    // The effects of the Balboa are its own torques, named by their values.
    let effects = dir.join("effects");
    let (code, stderr) = run_in(
        &effects,
        &[
            "robustness",
            "fig7",
            "--effects",
            "--trials",
            "1",
            "--seed",
            "1",
            "--robot",
            "../robots/balboa.toml",
            "--out",
            "{out}",
        ],
    );
    assert_eq!(code, 0, "{stderr}");
    let json = std::fs::read_to_string(effects.join("effects.json")).unwrap();
    assert!(
        json.contains("0.273 N m") && !json.contains("\"80 N m\""),
        "{json}"
    );
    // A voltage drive's effects hold its battery, scaled by its supply
    // (7.2 V: 8.4 V full, 6.6 V empty).
    assert!(
        json.contains("a battery of 8.4 V full, 6.6 V empty"),
        "{json}"
    );
}

#[test]
fn every_output_records_its_configuration_and_no_csv_holds_nan_or_inf() {
    let dir = scratch("provenance");
    let sim = dir.join("sim");
    let (code, stderr) = run_in(
        &sim,
        &[
            "simulate",
            "fig7",
            "--robot",
            "../robots/balboa.toml",
            "--estimator",
            "ekf",
            "--out",
            "{out}",
        ],
    );
    assert_eq!(code, 0, "{stderr}");
    let summary = std::fs::read_to_string(sim.join("summary.json")).unwrap();
    for needle in [
        "\"configuration\"",
        "\"digest\"",
        "Pololu Balboa",
        "\"estimator\": \"ekf\"",
        "\"gains\"",
    ] {
        assert!(summary.contains(needle), "`{needle}` not in summary.json");
    }
    let study = dir.join("study");
    let (code, stderr) = run_in(
        &study,
        &[
            "robustness",
            "fig7",
            "--trials",
            "2",
            "--seed",
            "1",
            "--levels",
            "0",
            "--out",
            "{out}",
        ],
    );
    assert_eq!(code, 0, "{stderr}");
    let csv = std::fs::read_to_string(study.join("robustness.csv")).unwrap();
    let json = std::fs::read_to_string(study.join("robustness.json")).unwrap();
    assert!(json.contains("\"configuration\""));
    let tuned = dir.join("tune");
    let (code, stderr) = run_in(
        &tuned,
        &[
            "tune",
            "position",
            "fig7",
            "--budget",
            "1",
            "--trials",
            "73",
            "--report-trials",
            "2",
            "--out",
            "{out}",
        ],
    );
    assert_eq!(code, 0, "{stderr}");
    let convergence = std::fs::read_to_string(tuned.join("convergence.csv")).unwrap();
    let report = std::fs::read_to_string(tuned.join("report.json")).unwrap();
    let toml = std::fs::read_to_string(tuned.join("tuned.toml")).unwrap();
    assert!(report.contains("\"by_estimator\"") && report.contains("\"configuration\""));
    assert!(
        toml.contains("[tuned_for]") && toml.contains("Configuration digest"),
        "{toml}"
    );
    for (name, text) in [("robustness.csv", &csv), ("convergence.csv", &convergence)] {
        for field in text.lines().flat_map(|l| l.split(',')) {
            let lower = field.to_ascii_lowercase();
            assert!(
                lower != "nan" && lower != "inf" && lower != "-inf",
                "{name} holds `{field}`"
            );
        }
    }
}

#[test]
fn a_robot_whose_values_look_wrong_for_its_size_is_warned_about() {
    // An IMU mount of 6 m on a robot of a few hundred grams: centimetres
    // typed as metres.
    let dir = scratch("looks-wrong");
    let file = dir.join("robot.toml");
    std::fs::write(
        &file,
        edited_robot("balboa.toml", "\nz = 0.04", "\nz = 6.0"),
    )
    .unwrap();
    let out = dir.join("out");
    let (code, stderr) = run_in(
        &out,
        &[
            "simulate",
            "fig7",
            "--robot",
            file.to_str().unwrap(),
            "--out",
            "{out}",
        ],
    );
    assert!(
        stderr.contains("warning:") && stderr.contains("IMU"),
        "exit {code}: {stderr}"
    );
}

/// Runs every case; fails listing each that did not end as it must.
fn assert_all_hold(cases: &[Case]) {
    let failures: Vec<String> = cases.iter().filter_map(|c| run_case(c).err()).collect();
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

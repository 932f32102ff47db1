//! The `wip` command line: outputs of a built-in figure and of a TOML scenario,
//! and exit code 2 with a message naming the value for every kind of bad input,
//! with nothing written.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

fn scratch(name: &str) -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!("wip-cli-{}-{}-{name}", std::process::id(), COUNTER.fetch_add(1, Ordering::SeqCst)));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn wip(arguments: &[&str]) -> (i32, String, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_wip")).args(arguments).output().unwrap();
    (output.status.code().unwrap_or(-1), String::from_utf8_lossy(&output.stdout).into_owned(), String::from_utf8_lossy(&output.stderr).into_owned())
}

fn files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir).map_or(Vec::new(), |entries| entries.map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect());
    names.sort();
    names
}

/// Runs a TOML scenario into a fresh directory; returns the exit code, stderr and the files left.
fn run_toml(name: &str, toml: &str) -> (i32, String, Vec<String>) {
    let dir = scratch(name);
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, toml).unwrap();
    let out = dir.join("out");
    let (code, _, stderr) = wip(&["simulate", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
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
    assert_eq!(lines.next(), Some("t,x_o,y_o,theta,alpha,alpha_dot,v,theta_dot,tau_r,tau_l,alpha_r"));
    assert_eq!(lines.count(), 7001, "7000 samples at 200 Hz and the final state");
    let png = std::fs::read(out.join("fig7.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let run = &summary["runs"][0];
    assert_eq!(run["name"], "fig7");
    let rho = run["position"]["rho_final"].as_f64().unwrap();
    assert!(rho > 0.0 && rho < 0.45, "ρ(35 s) = {rho}");
    assert!(run["position"]["lyapunov_ratio"].as_f64().unwrap() < 0.03);
    assert!(run["final_state"]["v"].is_f64());
}

#[test]
fn a_toml_scenario_runs_with_either_integrator() {
    for integrator in ["", "[integrator]\nmethod = \"dormand-prince\"\ntolerance = 1e-8\n"] {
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
    assert!(stderr.contains("unknown scenario `fig9`") && stderr.contains("fig3, fig4, fig7"), "{stderr}");
    assert!(files(&out).is_empty());
}

#[test]
fn bad_flags_exit_2() {
    for arguments in [vec!["simulate", "fig3"], vec!["simulate", "fig3", "--out"], vec!["simulate", "fig3", "--fast", "--out", "x"], vec!["run"], vec![]] {
        let (code, _, stderr) = wip(&arguments);
        assert_eq!(code, 2, "{arguments:?}: {stderr}");
        assert!(stderr.contains("usage: wip simulate"), "{arguments:?}: {stderr}");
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
        ("param", format!("{STOP}[params]\nm_b = -1.0\n"), &["`m_b` = -1", "finite and > 0"]),
        ("method", format!("{STOP}[integrator]\nmethod = \"euler\"\n"), &["integrator.method", "euler", "rk4"]),
        ("controller", STOP.replace("\"velocity\"", "\"speed\""), &["`controller`", "speed", "\"position\""]),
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
            assert!(stderr.contains(needle), "{name}: `{needle}` not in: {stderr}");
        }
        assert!(files.is_empty(), "{name}: left {files:?}");
    }
}

#[test]
fn a_diverging_run_exits_2_with_time_and_state_and_writes_nothing() {
    // A pitch loop far too stiff for a 20 Hz sample rate: the sampled loop is
    // unstable and the body falls.
    let toml = STOP.replace("alpha_m = 0.3", "alpha_m = 0.3\nk_a = 100000.0").replace("horizon = 2.0", "horizon = 5.0\nsample_rate = 20.0");
    let (code, stderr, files) = run_toml("falls", &toml);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("diverged at t = ") && stderr.contains("state [x_o, y_o, θ, α, α̇, v, θ̇]"), "{stderr}");
    assert!(files.is_empty(), "left {files:?}");
}

#[test]
fn an_unwritable_out_exits_2() {
    let dir = scratch("unwritable");
    let blocker = dir.join("a-file");
    std::fs::write(&blocker, b"").unwrap();
    let out = blocker.join("out");
    let (code, _, stderr) = wip(&["simulate", "fig7", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(stderr.contains("cannot write to --out") && stderr.contains("a-file"), "{stderr}");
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

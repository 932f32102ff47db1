//! Property tests of hostile input, in process: random scenario files (a
//! valid scenario with one key set to a value drawn from a pool of ordinary,
//! extreme, non-finite and mistyped values, or an unknown key added) and
//! random argument lists. Every case must end in one of two outcomes: the
//! input is accepted and runs (or stops with a named divergence), or it is
//! refused with a message that names the key; never a panic.

use proptest::prelude::*;
use wip_cli::arguments::Cli;
use wip_sim::run::run_scenario;
use wip_sim::scenario::from_toml;

use clap::Parser as _;

/// Every key a scenario file may hold, by table, with the base it belongs to
/// (0: the velocity base, 1: the position base, 2: both).
const KEYS: &[(&str, &str, u8)] = &[
    ("", "horizon", 2),
    ("", "sample_rate", 2),
    ("", "output_rate", 2),
    ("params", "m_b", 2),
    ("params", "m_w", 2),
    ("params", "r", 2),
    ("params", "c_z", 2),
    ("params", "b", 2),
    ("params", "i_xx", 2),
    ("params", "i_yy", 2),
    ("params", "i_zz", 2),
    ("params", "i_wa", 2),
    ("params", "i_wd", 2),
    ("params", "g", 2),
    ("initial", "theta", 2),
    ("initial", "alpha", 2),
    ("initial", "alpha_dot", 2),
    ("initial", "v", 2),
    ("initial", "theta_dot", 2),
    ("initial", "phi", 1),
    ("initial", "rho", 1),
    ("velocity", "speed", 0),
    ("velocity", "heading", 0),
    ("velocity", "alpha_m", 0),
    ("velocity", "k_q", 0),
    ("velocity", "k_qv", 0),
    ("velocity", "k_a", 0),
    ("velocity", "k_av", 0),
    ("velocity", "k_r", 0),
    ("velocity", "k_v", 0),
    ("velocity", "k_hat", 0),
    ("position", "alpha_max", 1),
    ("position", "sigma", 1),
    ("position", "rho_max", 1),
    ("position", "k_w", 1),
    ("position", "epsilon", 1),
    ("safety", "torque_limit", 2),
    ("safety", "tilt_limit", 2),
    ("imperfections", "motor_torque_limit", 2),
    ("imperfections", "pitch_rate_bias", 2),
    ("imperfections", "measurement_delay", 2),
    ("claim", "speed_band", 0),
    ("claim", "heading_band", 0),
    ("claim", "from", 0),
    ("claim", "rho_bound", 1),
];

/// The values drawn for a key: ordinary, extreme, non-finite and mistyped.
const VALUES: &[&str] = &[
    "0.0",
    "1.0",
    "-1.0",
    "0.05",
    "0.3",
    "2.0",
    "7.0",
    "40.0",
    "1e-300",
    "1e300",
    "-1e300",
    "1e-9",
    "1e9",
    "nan",
    "inf",
    "-inf",
    "\"one\"",
    "true",
    "[1.0]",
    "{ a = 1.0 }",
    "3",
];

fn scenario(base: u8, table: &str, key: &str, value: &str) -> String {
    let mut lines: Vec<(String, String, String)> = match base {
        0 => vec![
            ("", "controller", "\"velocity\""),
            ("", "horizon", "0.1"),
            ("initial", "alpha", "0.1"),
            ("initial", "v", "1.0"),
            ("velocity", "speed", "0.0"),
            ("velocity", "heading", "0.5"),
            ("velocity", "alpha_m", "0.3"),
        ],
        _ => vec![
            ("", "controller", "\"position\""),
            ("", "horizon", "0.1"),
            ("initial", "rho", "1.0"),
            ("position", "alpha_max", "0.0873"),
        ],
    }
    .into_iter()
    .map(|(t, k, v)| (t.to_string(), k.to_string(), v.to_string()))
    .collect();
    match lines.iter_mut().find(|(t, k, _)| t == table && k == key) {
        Some(line) => line.2 = value.to_string(),
        None => lines.push((table.to_string(), key.to_string(), value.to_string())),
    }
    let mut tables: Vec<String> = Vec::new();
    for (t, _, _) in &lines {
        if !tables.contains(t) {
            tables.push(t.clone());
        }
    }
    tables.sort_by_key(|t| !t.is_empty());
    let mut text = String::new();
    for table in tables {
        if !table.is_empty() {
            text.push_str(&format!("[{table}]\n"));
        }
        for (t, k, v) in &lines {
            if *t == table {
                text.push_str(&format!("{k} = {v}\n"));
            }
        }
    }
    text
}

/// Checks the two outcomes for one file; `key` must be named by a refusal.
fn check(text: &str, key: &str) -> Result<(), TestCaseError> {
    match from_toml(text, "random") {
        Err(error) => {
            prop_assert!(
                error.to_string().contains(key),
                "refused without naming `{key}`: {}\n{text}",
                error
            );
        }
        Ok(scenario) => {
            // Accepted: it runs, or stops with a divergence that names the
            // time (the plant or controller, not the input, is at fault).
            if let Err((_, error)) = run_scenario(&scenario) {
                let message = error.to_string();
                prop_assert!(
                    message.contains("t = ") || message.contains(key),
                    "an accepted file failed without a time or key: {message}\n{text}"
                );
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn a_random_scenario_file_runs_or_is_refused_naming_its_key(
        key in 0..KEYS.len(),
        value in 0..VALUES.len(),
        on_velocity in any::<bool>(),
    ) {
        let (table, name, bases) = KEYS[key];
        let base = match bases {
            2 => u8::from(!on_velocity),
            only => only,
        };
        check(&scenario(base, table, name, VALUES[value]), name)?;
    }

    #[test]
    fn an_unknown_key_in_any_table_is_refused_naming_it(
        table in prop::sample::select(vec!["", "params", "initial", "velocity", "safety", "imperfections", "claim"]),
        key in "[a-z]{3,8}_x",
    ) {
        check(&scenario(0, table, &key, "1.0"), &key)?;
    }
}

/// The tokens random argument lists are made of.
const TOKENS: &[&str] = &[
    "simulate",
    "robustness",
    "robustness-merge",
    "position-sweep",
    "fig3",
    "fig7",
    "lqr",
    "x.toml",
    "--out",
    "out",
    "",
    "--output-rate",
    "--imperfections",
    "--trials",
    "--seed",
    "--threads",
    "--levels",
    "--shard",
    "--starts",
    "--help",
    "--version",
    "-h",
    "0",
    "1",
    "-1",
    "1/2",
    "3/2",
    "0,10",
    "nan",
    "1e300",
    "--bogus",
    "-",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 5000, ..ProptestConfig::default() })]

    #[test]
    fn a_random_argument_list_parses_or_is_a_usage_error_with_exit_code_0_or_2(
        tokens in prop::collection::vec(0..TOKENS.len(), 0..8),
    ) {
        let arguments: Vec<&str> = std::iter::once("wip").chain(tokens.iter().map(|t| TOKENS[*t])).collect();
        if let Err(error) = Cli::try_parse_from(&arguments) {
            let code = error.exit_code();
            prop_assert!(code == 0 || code == 2, "{arguments:?}: exit code {code}");
            prop_assert!(!error.to_string().is_empty());
        }
    }
}

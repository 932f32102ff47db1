//! Input errors name the key, the value as written, the accepted range and
//! the key's line and column; every gain is named by its controller's table
//! alone, in every file that names gains.

use std::collections::BTreeSet;

use wip_sim::controller::ControllerKind;
use wip_sim::input::{Location, Problem};
use wip_sim::scenario::{built_in, from_toml, ScenarioError};

const VELOCITY: &str = "controller = \"velocity\"\nhorizon = 1.0\n[velocity]\nspeed = 0.5\nheading = 0.0\nalpha_m = 0.3\n";

fn input_error(text: &str) -> wip_sim::input::InputError {
    match from_toml(text, "test") {
        Err(ScenarioError::Input(error)) => error,
        other => panic!("expected an input error, got {other:?}"),
    }
}

#[test]
fn a_value_out_of_range_is_located_and_shown_as_written() {
    let text = VELOCITY.replace("horizon = 1.0", "horizon = -2.50");
    let error = input_error(&text);
    assert_eq!(error.key.as_deref(), Some("horizon"));
    assert_eq!(error.location, Some(Location { line: 2, column: 1 }));
    match &*error.problem {
        Problem::Invalid { written, accepted } => {
            assert_eq!(written, "-2.50");
            assert_eq!(accepted, "in (0, 1e5] s");
        }
        other => panic!("{other:?}"),
    }
    let shown = error.to_string();
    assert!(
        shown.starts_with("line 2, column 1: invalid value `horizon` = -2.50"),
        "{shown}"
    );
}

#[test]
fn a_nested_key_is_located_in_its_table() {
    let text =
        format!("{VELOCITY}[imperfections]\nseed = 3\n[imperfections.noise]\nalpha = -0.1\n");
    let error = input_error(&text);
    assert_eq!(error.key.as_deref(), Some("imperfections.noise.alpha"));
    assert_eq!(
        error.location,
        Some(Location {
            line: 10,
            column: 1
        })
    );
}

#[test]
fn a_wrong_type_names_its_key_and_place() {
    let text = VELOCITY.replace("horizon = 1.0", "horizon = \"one\"");
    let error = input_error(&text);
    assert_eq!(error.key.as_deref(), Some("horizon"));
    assert_eq!(error.location.map(|l| l.line), Some(2));
    assert!(
        matches!(&*error.problem, Problem::Malformed { .. }),
        "{error:?}"
    );
}

#[test]
fn a_misspelled_gain_in_a_scenario_file_is_refused_naming_the_accepted_keys() {
    let text = format!("{VELOCITY}k_av = 1.0\nk_rr = 2.0\n");
    let error = input_error(&text);
    assert_eq!(error.key.as_deref(), Some("velocity.k_rr"));
    assert_eq!(error.location, Some(Location { line: 8, column: 1 }));
    match &*error.problem {
        Problem::UnknownKey { accepted } => {
            for key in ControllerKind::Velocity.gain_keys() {
                assert!(accepted.contains(&key), "{key} not accepted: {accepted:?}");
            }
            assert!(accepted.contains(&"alpha_m"));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_gain_of_a_scenario_file_reaches_the_controller() {
    let text = format!("{VELOCITY}k_r = 0.75\n");
    let scenario = from_toml(&text, "test").expect("a valid scenario");
    assert_eq!(scenario.runs[0].controller.gain("k_r"), Some(0.75));
}

#[test]
fn a_misspelled_gain_in_a_gains_file_is_refused_at_its_line() {
    let directory = std::env::temp_dir().join(format!("wip-sim-input-{}", std::process::id()));
    std::fs::create_dir_all(&directory).expect("a scratch directory");
    let path = directory.join("gains.toml");
    std::fs::write(
        &path,
        "[lqr]\npitch_weight = 3.0\n\n[parking]\nk_a = 1.0\napproach = 2.0\n",
    )
    .expect("a gains file");
    let error = wip_sim::scenario::gains_from_file(&path).expect_err("a misspelled gain");
    std::fs::remove_dir_all(&directory).ok();
    assert_eq!(error.key.as_deref(), Some("parking.approach"));
    assert_eq!(error.location, Some(Location { line: 6, column: 1 }));
    assert!(error.to_string().contains("approach_rate"), "{error}");
}

#[test]
fn every_gain_of_every_table_sets_its_own_field() {
    let scenarios = ["fig3", "lqr", "fig7", "position"];
    let mut seen = BTreeSet::new();
    for name in scenarios {
        let mut runs = built_in(name).expect("a built-in scenario").runs;
        // The cascaded PID has no built-in scenario of its own: the twin of
        // each velocity run (the studies' baseline).
        let twins: Vec<_> = runs
            .iter()
            .filter_map(wip_sim::scenario::cascade_twin)
            .collect();
        runs.extend(twins);
        for run in runs {
            let kind = run.controller.kind();
            if !seen.insert(format!("{kind:?}")) {
                continue;
            }
            let keys = kind.gain_keys();
            let distinct: BTreeSet<_> = keys.iter().collect();
            assert_eq!(distinct.len(), keys.len(), "{kind:?}: a key twice");
            for (index, key) in keys.iter().enumerate() {
                let mut spec = run.controller;
                let value = 1000.0 + index as f64;
                spec.set_gain(key, value).expect("a gain of the table");
                for (other_index, other) in keys.iter().enumerate() {
                    let got = spec.gain(other).expect("a gain of the table");
                    if other_index == index {
                        assert_eq!(got, value, "{kind:?}.{key}");
                    } else {
                        assert_eq!(
                            got,
                            run.controller.gain(other).unwrap(),
                            "{kind:?}: {key} also set {other}"
                        );
                    }
                }
            }
            assert!(run
                .controller
                .clone()
                .set_gain("no_such_gain", 1.0)
                .is_err());
        }
    }
    assert_eq!(seen.len(), 5, "every controller kind checked: {seen:?}");
}

#[test]
fn every_gain_key_is_documented_in_the_example_scenario() {
    let example = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../cli/scenarios/example.toml"
    ))
    .expect("the example scenario");
    for kind in ControllerKind::ALL {
        let start = example
            .find(&format!("[{}]", kind.table()))
            .unwrap_or_else(|| panic!("no [{}] section", kind.table()));
        let rest = &example[start + 1..];
        let end = rest
            .find("\n# [")
            .or_else(|| rest.find("\n["))
            .unwrap_or(rest.len());
        let section = &rest[..end];
        for key in kind.gain_keys() {
            let named = section
                .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .any(|word| word == key);
            assert!(
                named,
                "`{}.{key}` is not documented in example.toml",
                kind.table()
            );
        }
    }
}

#[test]
fn a_robot_files_parameter_is_named_under_its_own_table_and_located() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../robots/table-i.toml"
    ))
    .expect("the Table I robot file");
    let (line, _) = text
        .lines()
        .enumerate()
        .find(|(_, l)| l.trim_start().starts_with("m_b"))
        .expect("an m_b line");
    let edited: String = text
        .lines()
        .map(|l| {
            if l.trim_start().starts_with("m_b") {
                "m_b = 2e5".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let error = wip_sim::robot::robot_from_toml(&edited).expect_err("a body of 200 t");
    assert_eq!(error.key.as_deref(), Some("parameters.m_b"), "{error}");
    assert_eq!(error.location.map(|l| l.line), Some(line + 1), "{error}");
    match &*error.problem {
        Problem::Invalid { written, accepted } => {
            assert_eq!(written, "2e5");
            assert!(accepted.contains("[1e-3, 1e4] kg"), "{accepted}");
        }
        other => panic!("{other:?}"),
    }
}

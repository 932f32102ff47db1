//! The controllers in f32 with the plant in f64 (`--precision f32`): every
//! figure's claim holds in the ideal runs, and each run stays within a small
//! distance of the f64 run.

mod common;

use common::{files, scratch, wip};
use wip_dynamics::state;
use wip_sim::precision::Precision;
use wip_sim::run::run_scenario;
use wip_sim::scenario::built_in;

/// The successes and trials `wip robustness` reports ("robustness fig3: 4
/// trials (…) …, 4 successes; wrote …").
fn successes(stdout: &str) -> (usize, usize) {
    let number_before = |marker: &str| -> usize {
        let end = stdout.find(marker).expect(marker);
        stdout[..end]
            .split(' ')
            .next_back()
            .and_then(|n| n.parse().ok())
            .expect("a count")
    };
    (
        number_before(" successes;"),
        number_before(" trials (shard"),
    )
}

#[test]
fn every_figures_claim_holds_with_f32_controllers_in_the_ideal_runs() {
    for figure in ["fig3", "fig4", "fig7"] {
        let out = scratch(&format!("precision-{figure}"));
        let (code, stdout, stderr) = wip(&[
            "robustness",
            figure,
            "--trials",
            "1",
            "--levels",
            "0",
            "--seed",
            "1",
            "--threads",
            "1",
            "--precision",
            "f32",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{stderr}");
        let (held, trials) = successes(&stdout);
        assert!(trials > 0, "{stdout}");
        assert_eq!(held, trials, "{figure} in f32: {stdout}");
        assert!(
            files(&out).contains(&"robustness.json".to_string()),
            "{:?}",
            files(&out)
        );
        let report = std::fs::read_to_string(out.join("robustness.json")).unwrap();
        assert!(
            report.contains("controllers in f32"),
            "the header names the precision"
        );
    }
}

#[test]
fn f32_controllers_stay_within_a_millimetre_and_a_milliradian_of_the_f64_runs() {
    for figure in ["fig3", "fig4", "fig7", "lqr", "position"] {
        let mut single = built_in(figure).unwrap();
        single.set_precision(Precision::F32);
        let double = run_scenario(&built_in(figure).unwrap()).unwrap();
        let single = run_scenario(&single).unwrap();
        for (d, s) in double.iter().zip(&single) {
            assert_eq!(d.samples.len(), s.samples.len(), "{}", d.run.name);
            let mut worst = [0.0f64; 3];
            for (a, b) in d.samples.iter().zip(&s.samples) {
                let rho = |x: &wip_dynamics::State| x[state::X_O].hypot(x[state::Y_O]);
                worst[0] = worst[0].max((a.state[state::SPEED] - b.state[state::SPEED]).abs());
                worst[1] = worst[1].max((a.state[state::PITCH] - b.state[state::PITCH]).abs());
                worst[2] = worst[2].max((rho(&a.state) - rho(&b.state)).abs());
            }
            assert!(
                worst[0] <= 1e-3 && worst[1] <= 1e-3 && worst[2] <= 2e-3,
                "{}: max |dv| {} m/s, |dalpha| {} rad, |drho| {} m",
                d.run.name,
                worst[0],
                worst[1],
                worst[2]
            );
            // Rounding changes the run: f32 is not silently f64.
            assert!(worst[0] > 0.0, "{}: the f32 run is the f64 run", d.run.name);
        }
    }
}

#[test]
fn an_unknown_precision_is_refused_naming_the_accepted_values() {
    let out = scratch("precision-bad");
    let (code, _, stderr) = wip(&[
        "simulate",
        "fig7",
        "--precision",
        "f16",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(stderr.contains("f64 and f32"), "{stderr}");
}

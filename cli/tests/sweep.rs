//! `wip simulate position-sweep`: both position laws from many seeded starts.

use wip_cli::sweep::{run_sweep, starts, summarize};
use wip_sim::scenario::FIG7_ALPHA_MAX;

#[test]
fn sweep_parks_every_start_and_the_paper_law_does_not() {
    // 40 of the 200 starts of `wip simulate position-sweep` (the same seed, so
    // the same first 40), to keep the debug-build test short.
    let rows = run_sweep(&starts(1, 40), 2).unwrap();
    let summaries = summarize(&rows);
    let paper = summaries.iter().find(|s| s.controller == "paper").unwrap();
    let parking = summaries
        .iter()
        .find(|s| s.controller == "parking")
        .unwrap();
    assert_eq!(parking.starts, 40);
    assert_eq!(parking.failed, 0, "{:?}", parking.worst);
    assert_eq!(parking.reached, 40, "worst: {:?}", parking.worst);
    assert!(parking.max_abs_alpha <= FIG7_ALPHA_MAX);
    assert_eq!(paper.failed, 0);
    assert!(
        paper.reached < 20,
        "the paper's law reached {} of 40",
        paper.reached
    );
}

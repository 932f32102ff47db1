//! What a scenario writes: `DIR/<run>.csv` per run, `DIR/<scenario>.png`
//! with the panels of the paper's figure (and `DIR/<scenario>-estimation.png`
//! with an estimator), and `DIR/summary.json`, all or nothing.
//!
//! - [`files`]: the CSV rows, `summary.json` and the atomic writing of a set
//!   of files;
//! - [`figures`]: the font, the panels and the figures' layouts.

pub mod figures;
pub mod files;

use std::path::{Path, PathBuf};

use wip_sim::run::RunResult;
use wip_sim::scenario::{Scenario, OUTPUT_BUDGET_BYTES};

use figures::{draw_estimation, draw_figure};
use files::summary_json;

pub use figures::{
    lighter, panel, panel_with, rate_panel, register_font, Curve, RateSeries, RUN_COLORS,
};
pub use files::{
    bytes_writer, check_writable, csv, csv_within, samples_csv_within, write_failure,
    write_files_atomically, FailedRun, OutputError, Writer, CSV_HEADER,
};

/// Writes every output of a scenario into `dir` (the CSVs, the figure, then
/// `summary.json`); returns the paths written.
pub fn write_outputs(
    dir: &Path,
    scenario: &Scenario,
    results: &[RunResult],
) -> Result<Vec<PathBuf>, OutputError> {
    write_outputs_within(dir, scenario, results, &[], OUTPUT_BUDGET_BYTES)
}

/// [`write_outputs`] with the runs' sensor logs (file name, text) beside them.
pub fn write_outputs_with_logs(
    dir: &Path,
    scenario: &Scenario,
    results: &[RunResult],
    logs: &[(String, String)],
) -> Result<Vec<PathBuf>, OutputError> {
    write_outputs_within(dir, scenario, results, logs, OUTPUT_BUDGET_BYTES)
}

/// [`write_outputs`] with a budget of `budget` bytes of CSV in all: it bounds
/// the bytes actually produced, across the runs, so that a set over it
/// writes nothing.
pub fn write_outputs_within(
    dir: &Path,
    scenario: &Scenario,
    results: &[RunResult],
    logs: &[(String, String)],
    budget: u64,
) -> Result<Vec<PathBuf>, OutputError> {
    let mut files: Vec<(String, Writer<'_>)> = Vec::new();
    let mut budget = budget;
    for result in results {
        files.push((
            format!("{}.csv", result.run.name),
            bytes_writer(csv_within(result, &mut budget)?.into_bytes()),
        ));
    }
    for (name, text) in logs {
        files.push((name.clone(), bytes_writer(text.clone().into_bytes())));
    }
    files.push((
        format!("{}.png", scenario.name),
        Box::new(|path: &Path| draw_figure(path, scenario, results)),
    ));
    if results.iter().any(|r| r.metrics.estimation.is_some()) {
        files.push((
            format!("{}-estimation.png", scenario.name),
            Box::new(|path: &Path| draw_estimation(path, scenario, results)),
        ));
    }
    files.push((
        "summary.json".to_string(),
        bytes_writer(summary_json(scenario, results).into_bytes()),
    ));
    write_files_atomically(dir, files)
}

pub use wip_sim::number::significant;

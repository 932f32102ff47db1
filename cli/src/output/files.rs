//! The files of a scenario's run and their atomic writing: `DIR/<run>.csv`
//! per run and `DIR/summary.json`. Every file is written to a hidden
//! temporary first and renamed into place only when every one of them is
//! complete, `summary.json` last; on a failure the temporaries are removed
//! and any file set aside is restored, so no partial file is left looking
//! complete.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use wip_dynamics::state;

use serde::Serialize;

use wip_sim::configuration::Configuration;
use wip_sim::metrics::Metrics;
use wip_sim::run::RunResult;
use wip_sim::scenario::{Scenario, OUTPUT_BUDGET_BYTES};
use wip_sim::simulate::Sample;
/// The CSV header of every run.
pub const CSV_HEADER: &str = "t,x_o,y_o,theta,alpha,alpha_dot,v,theta_dot,tau_r,tau_l,alpha_r";

/// An output that could not be written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OutputError {
    /// What failed, naming the path.
    pub message: String,
}

impl std::fmt::Display for OutputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for OutputError {}

/// Creates `dir` if needed and checks that files can be created in it.
pub fn check_writable(dir: &Path) -> Result<(), OutputError> {
    let fail = |e: std::io::Error| OutputError {
        message: format!("cannot write to --out `{}`: {e}", dir.display()),
    };
    std::fs::create_dir_all(dir).map_err(fail)?;
    let probe = dir.join(".wip-write-probe");
    std::fs::write(&probe, b"").map_err(fail)?;
    std::fs::remove_file(&probe).map_err(fail)
}

/// A run's samples as CSV with [`CSV_HEADER`]; numbers in Rust's shortest
/// round-trip form.
#[must_use]
pub fn csv(result: &RunResult) -> String {
    let mut unlimited = u64::MAX;
    csv_within(result, &mut unlimited).unwrap_or_default()
}

/// [`csv`], counting its bytes against `budget` (what is left of the output
/// budget): the text stops growing, and the call fails, as soon as it would
/// pass the budget, whatever the length of its numbers.
pub fn csv_within(result: &RunResult, budget: &mut u64) -> Result<String, OutputError> {
    samples_csv_within(&result.run.name, &result.samples, budget)
}

/// [`csv_within`] of the samples of run `name`.
pub fn samples_csv_within(
    name: &str,
    samples: &[Sample],
    budget: &mut u64,
) -> Result<String, OutputError> {
    let over = |written: usize| {
        OutputError {
        message: format!(
            "the CSV of run `{name}` passes the output budget after {written} bytes (the budget is {} MB of CSV in all): lower `output_rate` (or --output-rate HZ) or the horizon; nothing was written",
            OUTPUT_BUDGET_BYTES / 1_000_000
        ),
    }
    };
    let mut text = String::with_capacity(samples.len().min(1 << 20) * 160);
    text.push_str(CSV_HEADER);
    text.push('\n');
    for s in samples {
        if text.len() as u64 > *budget {
            return Err(over(text.len()));
        }
        let x = &s.state;
        let _ = writeln!(
            text,
            "{},{},{},{},{},{},{},{},{},{},{}",
            s.time,
            x[state::X_O],
            x[state::Y_O],
            x[state::YAW],
            x[state::PITCH],
            x[state::PITCH_RATE],
            x[state::SPEED],
            x[state::YAW_RATE],
            s.torques[0],
            s.torques[1],
            s.pitch_reference
        );
    }
    let length = text.len() as u64;
    if length > *budget {
        return Err(over(text.len()));
    }
    *budget -= length;
    Ok(text)
}

#[derive(Serialize)]
struct Summary<'a> {
    scenario: &'a str,
    title: &'a str,
    runs: Vec<&'a Metrics>,
    configuration: Configuration,
}

/// `summary.json`: the scenario's name, each run's [`Metrics`] and the
/// configuration that made them ([`Configuration`], with its digest).
#[must_use]
pub fn summary_json(scenario: &Scenario, results: &[RunResult]) -> String {
    let summary = Summary {
        scenario: &scenario.name,
        title: &scenario.title,
        runs: results.iter().map(|r| &r.metrics).collect(),
        configuration: Configuration::of(scenario),
    };
    let mut text = serde_json::to_string_pretty(&summary)
        .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    text.push('\n');
    text
}

/// A run that fell or diverged: its samples up to then, and why.
#[derive(Clone, Debug)]
pub struct FailedRun {
    /// The run's name.
    pub run: String,
    /// When it failed, s.
    pub time_s: f64,
    /// Why, in words ("the body fell: |α| reached π/2", "implausible: …").
    pub cause: String,
    /// The state it failed in, [x_o, y_o, θ, α, α̇, v, θ̇].
    pub final_state: wip_dynamics::State,
    /// Its samples at the output rate up to the failure.
    pub samples: Vec<Sample>,
}

#[derive(Serialize)]
struct FailedSummary<'a> {
    scenario: &'a str,
    title: &'a str,
    /// The runs that completed before the failed one.
    runs: Vec<&'a Metrics>,
    failed_run: FailedRunSummary<'a>,
    configuration: Configuration,
}

#[derive(Serialize)]
struct FailedRunSummary<'a> {
    name: &'a str,
    time_s: f64,
    cause: &'a str,
    final_state: std::collections::BTreeMap<&'static str, f64>,
    max_abs_alpha_rad: f64,
    max_abs_torque_nm: f64,
}

/// Writes what a scenario whose run `failure` fell or diverged leaves: the
/// CSVs of the runs before it, the failed run's CSV up to the failure (its
/// last row the state it failed in), and `summary.json` with their metrics,
/// the cause and the configuration; atomically, as [`write_files_atomically`].
pub fn write_failure(
    dir: &Path,
    scenario: &Scenario,
    results: &[RunResult],
    failure: &FailedRun,
    logs: &[(String, String)],
) -> Result<Vec<PathBuf>, OutputError> {
    let mut budget = OUTPUT_BUDGET_BYTES;
    let mut files: Vec<(String, Writer<'_>)> = Vec::new();
    for (name, text) in logs {
        files.push((name.clone(), bytes_writer(text.clone().into_bytes())));
    }
    for result in results {
        files.push((
            format!("{}.csv", result.run.name),
            bytes_writer(csv_within(result, &mut budget)?.into_bytes()),
        ));
    }
    let mut samples = failure.samples.clone();
    if let Some(last) = samples.last().copied() {
        samples.push(Sample {
            time: failure.time_s,
            state: failure.final_state,
            ..last
        });
    }
    files.push((
        format!("{}.csv", failure.run),
        bytes_writer(samples_csv_within(&failure.run, &samples, &mut budget)?.into_bytes()),
    ));
    let summary = FailedSummary {
        scenario: &scenario.name,
        title: &scenario.title,
        runs: results.iter().map(|r| &r.metrics).collect(),
        failed_run: FailedRunSummary {
            name: &failure.run,
            time_s: failure.time_s,
            cause: &failure.cause,
            final_state: wip_sim::simulate::STATE_NAMES
                .iter()
                .copied()
                .zip(failure.final_state.iter().copied())
                .collect(),
            max_abs_alpha_rad: samples
                .iter()
                .map(|s| s.state[state::PITCH].abs())
                .fold(0.0, f64::max),
            max_abs_torque_nm: samples
                .iter()
                .flat_map(|s| s.torques.iter().map(|t| t.abs()).collect::<Vec<_>>())
                .fold(0.0, f64::max),
        },
        configuration: Configuration::of(scenario),
    };
    let mut json = serde_json::to_string_pretty(&summary).map_err(|e| OutputError {
        message: format!("cannot write summary.json: {e}"),
    })?;
    json.push('\n');
    files.push(("summary.json".to_string(), bytes_writer(json.into_bytes())));
    write_files_atomically(dir, files)
}

/// Writes one file at the path it is given (a hidden temporary).
pub type Writer<'a> = Box<dyn FnOnce(&Path) -> Result<(), OutputError> + 'a>;

/// The bytes of a file, as a [`Writer`].
#[must_use]
pub fn bytes_writer<'a>(bytes: Vec<u8>) -> Writer<'a> {
    Box::new(move |path: &Path| write_file(path, &bytes))
}

/// Writes `files` (name, writer) into `dir` atomically as a set: each to a
/// hidden temporary first, then all renamed into place in order, the last
/// one last. A file the set replaces is kept aside until the whole set is in
/// place, so that on any failure (a write, a rename, or an interruption by
/// Ctrl-C or SIGTERM, see [`crate::signals`]) the temporaries are removed,
/// the files already placed are taken back and the old ones restored: the
/// directory holds either the whole new set or what it held before. Returns
/// the paths written.
pub fn write_files_atomically(
    dir: &Path,
    files: Vec<(String, Writer<'_>)>,
) -> Result<Vec<PathBuf>, OutputError> {
    check_writable(dir)?;
    let interrupted = || OutputError {
        message: "interrupted: nothing was written".to_string(),
    };
    let mut pending: Vec<(PathBuf, PathBuf)> = Vec::new();
    for (name, writer) in files {
        let (temporary, path) = paths(dir, &name);
        pending.push((temporary.clone(), path));
        if crate::signals::interrupted() {
            remove_all(&pending);
            return Err(interrupted());
        }
        if let Err(error) = writer(&temporary) {
            remove_all(&pending);
            return Err(error);
        }
    }
    if crate::signals::interrupted() {
        remove_all(&pending);
        return Err(interrupted());
    }
    // Set aside every file the set replaces.
    let mut aside: Vec<(PathBuf, PathBuf)> = Vec::new();
    for (_, path) in &pending {
        if path.is_dir() {
            restore(&aside, &[]);
            remove_all(&pending);
            return Err(OutputError {
                message: format!(
                    "cannot replace `{}`: it is a directory; nothing was written",
                    path.display()
                ),
            });
        }
        if path.exists() {
            let backup = backup_path(path);
            if let Err(e) = std::fs::rename(path, &backup) {
                restore(&aside, &[]);
                remove_all(&pending);
                return Err(OutputError {
                    message: format!("cannot set `{}` aside to replace it: {e}", path.display()),
                });
            }
            aside.push((backup, path.clone()));
        }
    }
    let mut written: Vec<PathBuf> = Vec::new();
    for (temporary, path) in &pending {
        if let Err(e) = std::fs::rename(temporary, path) {
            restore(&aside, &written);
            remove_all(&pending);
            return Err(OutputError {
                message: format!(
                    "cannot move `{}` into place: {e}; nothing was written (the files it would replace are as they were)",
                    path.display()
                ),
            });
        }
        written.push(path.clone());
    }
    for (backup, _) in &aside {
        let _ = std::fs::remove_file(backup);
    }
    Ok(written)
}

/// The name a replaced file is kept under until its set is in place.
fn backup_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.replaced"))
}

/// Takes back the files `placed` and puts the files set `aside` back.
fn restore(aside: &[(PathBuf, PathBuf)], placed: &[PathBuf]) {
    for path in placed {
        let _ = std::fs::remove_file(path);
    }
    for (backup, path) in aside {
        let _ = std::fs::rename(backup, path);
    }
}

/// The hidden temporary and the final path of a file named `name` in `dir`.
fn paths(dir: &Path, name: &str) -> (PathBuf, PathBuf) {
    // The temporary keeps the extension: the bitmap backend picks its encoder by it.
    let (stem, extension) = name.rsplit_once('.').unwrap_or((name, "tmp"));
    (
        dir.join(format!(".{stem}.partial.{extension}")),
        dir.join(name),
    )
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    std::fs::write(path, bytes).map_err(|e| OutputError {
        message: format!("cannot write `{}`: {e}", path.display()),
    })
}

fn remove_all(pending: &[(PathBuf, PathBuf)]) {
    for (temporary, _) in pending {
        let _ = std::fs::remove_file(temporary);
    }
}

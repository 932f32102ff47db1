//! The rows of `robustness.csv`: their writer and their parser together, so
//! that a row read back prints the same; and the error of a study's files.

use super::study::{Header, TrialId, TrialRow, METRICS, METRIC_COUNT};
use crate::output::OutputError;

/// A study's file that could not be read, merged or written: the same error
/// as the simulator's outputs, naming the file, the value and the range.
pub type StudyError = OutputError;

pub(crate) fn study_error(message: impl Into<String>) -> StudyError {
    OutputError {
        message: message.into(),
    }
}

/// The header line of `robustness.csv`.
#[must_use]
pub fn csv_header() -> String {
    format!(
        "controller,level,trial,seed,success,reason,setup,{}",
        METRICS.join(",")
    )
}

/// One row of `robustness.csv`; numbers in Rust's shortest round-trip form,
/// so that a row read back prints the same.
#[must_use]
pub fn csv_row(row: &TrialRow) -> String {
    let mut line = format!(
        "{},{},{},{},{},{},{}",
        row.controller, row.level, row.id.trial, row.seed, row.success, row.reason, row.setup
    );
    for value in row.metrics {
        line.push(',');
        line.push_str(&csv_number(value));
    }
    line
}

/// `robustness.csv`: the header and the rows, sorted in the study's order.
#[must_use]
pub fn rows_csv(rows: &[TrialRow]) -> String {
    let mut sorted: Vec<&TrialRow> = rows.iter().collect();
    sorted.sort_by_key(|r| (r.id, r.controller.clone()));
    let mut text = csv_header();
    text.push('\n');
    for row in sorted {
        text.push_str(&csv_row(row));
        text.push('\n');
    }
    text
}

/// The file names of a study's outputs.
pub const CSV_FILE: &str = "robustness.csv";
/// Parses a row of `robustness.csv` written by `csv_row` for `header`.
pub fn parse_row(line: &str, header: &Header) -> Result<TrialRow, StudyError> {
    let fields: Vec<&str> = line.split(',').collect();
    if fields.len() != 7 + METRIC_COUNT {
        return Err(study_error(format!(
            "a row has {} fields, not {}: {line}",
            fields.len(),
            7 + METRIC_COUNT
        )));
    }
    let bad = |what: &str| study_error(format!("a row has an invalid {what}: {line}"));
    let level: f64 = fields[1].parse().map_err(|_| bad("level"))?;
    let level_index = header
        .levels
        .iter()
        .position(|l| *l == level)
        .ok_or_else(|| bad("level"))?;
    let trial: usize = fields[2].parse().map_err(|_| bad("trial"))?;
    let setup = header
        .setups
        .iter()
        .position(|s| s == fields[6])
        .ok_or_else(|| bad("setup"))?;
    if trial >= header.trials_per_cell {
        return Err(bad("trial"));
    }
    let mut metrics = [f64::NAN; METRIC_COUNT];
    for (slot, text) in metrics.iter_mut().zip(&fields[7..]) {
        *slot = if text.is_empty() {
            f64::NAN
        } else {
            text.parse().map_err(|_| bad("metric"))?
        };
    }
    Ok(TrialRow {
        id: TrialId {
            setup,
            level: level_index,
            trial,
        },
        controller: fields[0].to_string(),
        setup: fields[6].to_string(),
        level,
        seed: fields[3].parse().map_err(|_| bad("seed"))?,
        success: fields[4].parse().map_err(|_| bad("success"))?,
        reason: fields[5].to_string(),
        metrics,
    })
}

/// A number as every CSV of `wip` writes it: Rust's shortest round-trip
/// form, and an empty field for a value that does not exist (a time never
/// reached, a failed trial's metric, an infinite or undefined value), as
/// JSON writes `null`. No CSV holds `NaN` or `inf`.
#[must_use]
pub fn csv_number(value: f64) -> String {
    if value.is_finite() {
        value.to_string()
    } else {
        String::new()
    }
}

//! A robot's sensor log, as its firmware records it and `wip identify` reads
//! it: CSV, comma-separated, one header line, one row per control sample,
//!
//! `t,gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z,enc_right,enc_left,u_right,u_left`
//!
//! - `t`: s, strictly increasing; the loop may jitter (rows need not be
//!   evenly spaced).
//! - `gyro_*` (rad/s) and `acc_*` (m/s²): the IMU's reading in the body frame
//!   B (x forward, y left, z up the body), the accelerometer's the specific
//!   force (upright at rest it reads (0, 0, +g)), with whatever noise, bias
//!   and saturation the sensor has.
//! - `enc_*`: integer counts since the log's start of each wheel's angle
//!   relative to the body, positive when the wheel rolls forward.
//! - `u_*`: the command applied from this row's `t` until the next row: N m
//!   at the wheel for a torque drive, volts at the motor for a voltage drive.
//!   The row's IMU sample and counts are taken at its `t`, before its command
//!   is computed.

use std::fmt::Write as _;

/// The header line, exactly.
pub const HEADER: &str =
    "t,gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z,enc_right,enc_left,u_right,u_left";

/// The columns, in order.
pub const COLUMNS: [&str; 11] = [
    "t",
    "gyro_x",
    "gyro_y",
    "gyro_z",
    "acc_x",
    "acc_y",
    "acc_z",
    "enc_right",
    "enc_left",
    "u_right",
    "u_left",
];

/// One row of a log.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogRow {
    /// Time, s.
    pub time: f64,
    /// The gyro's reading in B, rad/s.
    pub gyro: [f64; 3],
    /// The accelerometer's reading (specific force) in B, m/s².
    pub accelerometer: [f64; 3],
    /// The encoders' counts, [right, left].
    pub counts: [i64; 2],
    /// The command held until the next row, [right, left] (N m or V).
    pub command: [f64; 2],
}

/// A log's text: the header, then one line per row.
#[must_use]
pub fn to_csv(rows: &[LogRow]) -> String {
    let mut text = String::with_capacity(rows.len() * 120 + HEADER.len() + 1);
    text.push_str(HEADER);
    text.push('\n');
    for r in rows {
        let _ = writeln!(
            text,
            "{},{},{},{},{},{},{},{},{},{},{}",
            r.time,
            r.gyro[0],
            r.gyro[1],
            r.gyro[2],
            r.accelerometer[0],
            r.accelerometer[1],
            r.accelerometer[2],
            r.counts[0],
            r.counts[1],
            r.command[0],
            r.command[1]
        );
    }
    text
}

/// What is wrong with a log: where, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LogError {
    /// The line (1 is the header), when the problem is on one.
    pub line: Option<usize>,
    /// The column's name, when the problem is in one.
    pub column: Option<&'static str>,
    /// What is wrong and what is accepted.
    pub message: String,
}

impl std::fmt::Display for LogError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (self.line, self.column) {
            (Some(line), Some(column)) => {
                write!(f, "line {line}, column `{column}`: {}", self.message)
            }
            (Some(line), None) => write!(f, "line {line}: {}", self.message),
            _ => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for LogError {}

fn error(line: Option<usize>, column: Option<&'static str>, message: String) -> LogError {
    LogError {
        line,
        column,
        message,
    }
}

/// Parses a log's text: the header exactly, then rows of 11 finite numbers,
/// the counts integers, the times strictly increasing.
pub fn parse(text: &str) -> Result<Vec<LogRow>, LogError> {
    let mut lines = text.lines().enumerate();
    let Some((_, header)) = lines.next() else {
        return Err(error(
            None,
            None,
            "the log is empty: it needs the header line".into(),
        ));
    };
    let header = header.trim_end_matches('\r').trim_start_matches('\u{feff}');
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    if names != COLUMNS {
        let missing: Vec<&str> = COLUMNS
            .iter()
            .copied()
            .filter(|c| !names.contains(c))
            .collect();
        let extra: Vec<&str> = names
            .iter()
            .copied()
            .filter(|n| !COLUMNS.contains(n))
            .collect();
        let mut why = String::new();
        if !missing.is_empty() {
            why += &format!("missing {}", missing.join(", "));
        }
        if !extra.is_empty() {
            if !why.is_empty() {
                why += "; ";
            }
            why += &format!(
                "unknown {}",
                extra
                    .iter()
                    .map(|e| format!("`{}`", crate::input::printable(e)))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        if why.is_empty() {
            why = "the columns are out of order".into();
        }
        return Err(error(
            Some(1),
            None,
            format!("the header must be exactly `{HEADER}` ({why})"),
        ));
    }
    let mut rows = Vec::new();
    let mut last_time = f64::NEG_INFINITY;
    for (index, line) in lines {
        let number = index + 1;
        let line = line.trim_end_matches('\r');
        if line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != COLUMNS.len() {
            return Err(error(
                Some(number),
                None,
                format!(
                    "{} fields; a row has exactly {} ({HEADER})",
                    fields.len(),
                    COLUMNS.len()
                ),
            ));
        }
        let mut values = [0.0; 11];
        let mut counts = [0i64; 2];
        for (k, field) in fields.iter().enumerate() {
            let column = COLUMNS[k];
            if k == 7 || k == 8 {
                let count: i64 = field.parse().map_err(|_| {
                    error(
                        Some(number),
                        Some(column),
                        format!(
                            "`{}` is not an integer count (encoder counts are whole numbers)",
                            crate::input::printable(field)
                        ),
                    )
                })?;
                counts[k - 7] = count;
                continue;
            }
            let value: f64 = field.parse().map_err(|_| {
                error(
                    Some(number),
                    Some(column),
                    format!("`{}` is not a number", crate::input::printable(field)),
                )
            })?;
            if !value.is_finite() {
                return Err(error(
                    Some(number),
                    Some(column),
                    format!("{value} is not finite; every value must be a finite number"),
                ));
            }
            values[k] = value;
        }
        let time = values[0];
        if !(time > last_time) {
            return Err(error(
                Some(number),
                Some("t"),
                format!("t = {time} s does not increase (the row before has t = {last_time} s); t must be strictly increasing"),
            ));
        }
        last_time = time;
        rows.push(LogRow {
            time,
            gyro: [values[1], values[2], values[3]],
            accelerometer: [values[4], values[5], values[6]],
            counts,
            command: [values[9], values[10]],
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_log_written_is_read_back_exactly() {
        let rows = vec![
            LogRow {
                time: 0.0,
                gyro: [0.1, -0.2, 3e-5],
                accelerometer: [0.3, 0.0, 9.81],
                counts: [0, -1],
                command: [0.01, 0.02],
            },
            LogRow {
                time: 0.002_000_1,
                gyro: [0.0; 3],
                accelerometer: [1.0 / 3.0, 0.0, 9.8],
                counts: [12, 11],
                command: [-7.2, 7.2],
            },
        ];
        assert_eq!(parse(&to_csv(&rows)).unwrap(), rows);
    }

    #[test]
    fn a_bad_log_is_refused_naming_its_line_and_column() {
        let good = "0,0,0,0,0,0,9.8,0,0,0,0";
        let cases = [
            ("t,gyro_x\n", "missing"),
            (&format!("{HEADER},extra\n") as &str, "unknown `extra`"),
            (
                &format!("{HEADER}\n{good}\n0,0,0,0,0,0,9.8,0,0,0,0\n"),
                "line 3, column `t`",
            ),
            (
                &format!("{HEADER}\n0,NaN,0,0,0,0,9.8,0,0,0,0\n"),
                "column `gyro_x`",
            ),
            (
                &format!("{HEADER}\n0,0,0,0,0,0,9.8,1.5,0,0,0\n"),
                "not an integer count",
            ),
            (&format!("{HEADER}\n0,0,0\n"), "3 fields"),
        ];
        for (text, expected) in cases {
            let e = parse(text).unwrap_err().to_string();
            assert!(e.contains(expected), "{text:?}: {e}");
        }
    }
}

//! A schedule of speed and yaw-rate references (`references = "FILE"` in a
//! scenario file, as `wip excite` writes one): CSV `t,speed,yaw_rate` (s,
//! m/s, rad/s), t strictly increasing from 0. Between rows the speed is
//! interpolated linearly; the heading reference is the yaw rate's integral
//! (the trapezoid rule), so a controller that tracks a heading turns at the
//! scheduled rate. Past the last row the last speed and heading hold.

use std::path::Path;

/// The schedule.
#[derive(Clone, Debug, PartialEq)]
pub struct References {
    /// Where it came from, with the SHA-256 of its text.
    pub source: String,
    time: Vec<f64>,
    speed: Vec<f64>,
    heading: Vec<f64>,
}

/// The header line, exactly.
pub const HEADER: &str = "t,speed,yaw_rate";

impl References {
    /// A schedule from rows (t, speed, yaw rate); an error names the row.
    pub fn new(source: String, rows: &[(f64, f64, f64)]) -> Result<References, String> {
        if rows.len() < 2 {
            return Err(format!("{} rows; a schedule needs at least 2", rows.len()));
        }
        let mut heading = vec![0.0; rows.len()];
        for (k, row) in rows.iter().enumerate() {
            let (t, v, w) = *row;
            if !(t.is_finite() && v.is_finite() && w.is_finite()) {
                return Err(format!("row {}: every value must be finite", k + 1));
            }
            if !(v.abs() <= 100.0 && w.abs() <= 100.0) {
                return Err(format!(
                    "row {}: speed {v} m/s or yaw rate {w} rad/s outside [-100, 100]",
                    k + 1
                ));
            }
            if k == 0 && t != 0.0 {
                return Err(format!("row 1: t = {t} s; the schedule starts at t = 0"));
            }
            if k > 0 {
                let (t0, _, w0) = rows[k - 1];
                if !(t > t0) {
                    return Err(format!("row {}: t = {t} s does not increase", k + 1));
                }
                heading[k] = heading[k - 1] + 0.5 * (w0 + w) * (t - t0);
            }
        }
        Ok(References {
            source,
            time: rows.iter().map(|r| r.0).collect(),
            speed: rows.iter().map(|r| r.1).collect(),
            heading,
        })
    }

    /// Reads a schedule file.
    pub fn from_file(path: &Path) -> Result<References, String> {
        use sha2::Digest as _;
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read the references `{}`: {e}", path.display()))?;
        let mut lines = text.lines();
        if lines.next().map(str::trim) != Some(HEADER) {
            return Err(format!(
                "references `{}`: the header must be exactly `{HEADER}`",
                path.display()
            ));
        }
        let mut rows = Vec::new();
        for (k, line) in lines.enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            let parse = |i: usize| -> Result<f64, String> {
                fields
                    .get(i)
                    .and_then(|f| f.parse::<f64>().ok())
                    .ok_or_else(|| {
                        format!(
                            "references `{}`, line {}: three numbers expected",
                            path.display(),
                            k + 2
                        )
                    })
            };
            if fields.len() != 3 {
                return Err(format!(
                    "references `{}`, line {}: {} fields; a row has 3 ({HEADER})",
                    path.display(),
                    k + 2,
                    fields.len()
                ));
            }
            rows.push((parse(0)?, parse(1)?, parse(2)?));
        }
        let digest = sha2::Sha256::digest(text.as_bytes());
        let hex: String = digest.iter().map(|b| format!("{b:02x}")).collect();
        References::new(format!("{} (sha256 {hex})", path.display()), &rows)
            .map_err(|e| format!("references `{}`: {e}", path.display()))
    }

    /// The speed (m/s) and heading (rad) references at `time` (s).
    #[must_use]
    pub fn at(&self, time: f64) -> (f64, f64) {
        let n = self.time.len();
        if time <= self.time[0] {
            return (self.speed[0], self.heading[0]);
        }
        if time >= self.time[n - 1] {
            return (self.speed[n - 1], self.heading[n - 1]);
        }
        let k = self.time.partition_point(|t| *t <= time) - 1;
        let w = (time - self.time[k]) / (self.time[k + 1] - self.time[k]);
        let speed = self.speed[k] * (1.0 - w) + self.speed[k + 1] * w;
        // The heading integrates the linearly interpolated yaw rate.
        let rate0 = (self.heading[k + 1] - self.heading[k]) / (self.time[k + 1] - self.time[k]);
        let heading = self.heading[k] + rate0 * (time - self.time[k]);
        (speed, heading)
    }

    /// The schedule's duration, s.
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.time[self.time.len() - 1]
    }
}

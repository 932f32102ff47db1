//! Summaries shared by the robustness study and the position sweep: median
//! and worst of a metric, the Wilson interval of a success rate, and text fit
//! for a CSV field.

use serde::Serialize;

/// The values in their first order, each once.
pub(crate) fn distinct(values: impl Iterator<Item = String>) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for value in values {
        if !out.contains(&value) {
            out.push(value);
        }
    }
    out
}

/// A reason fit for a CSV field: no commas, quotes or line breaks.
pub(crate) fn csv_safe(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c == ',' || c == '"' || c == '\n' || c == '\r' {
                ';'
            } else {
                c
            }
        })
        .collect()
}

/// The Wilson score interval at 95 % for `successes` of `trials`.
#[must_use]
pub fn wilson_interval(successes: usize, trials: usize) -> (f64, f64) {
    if trials == 0 {
        return (0.0, 1.0);
    }
    let z = 1.959_963_984_540_054_f64;
    let n = trials as f64;
    let p = successes as f64 / n;
    let denominator = 1.0 + z * z / n;
    let center = (p + z * z / (2.0 * n)) / denominator;
    let half = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / denominator;
    // At the ends the bound is 0 or 1 exactly (center − half cancels to a
    // rounding error, 3.5·10⁻¹⁸, not to 0).
    let low = if successes == 0 {
        0.0
    } else {
        (center - half).max(0.0)
    };
    let high = if successes == trials {
        1.0
    } else {
        (center + half).min(1.0)
    };
    (low, high)
}

/// Median and worst (largest) of the finite values.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Spread {
    /// The median, or null.
    pub median: Option<f64>,
    /// The largest value, or null.
    pub worst: Option<f64>,
}

/// The median and the largest of the finite values.
pub(crate) fn spread(values: impl Iterator<Item = f64>) -> Spread {
    let mut finite: Vec<f64> = values.filter(|v| v.is_finite()).collect();
    finite.sort_by(f64::total_cmp);
    let median = match finite.len() {
        0 => None,
        n if n % 2 == 1 => Some(finite[n / 2]),
        n => Some((finite[n / 2 - 1] + finite[n / 2]) / 2.0),
    };
    Spread {
        median,
        worst: finite.last().copied(),
    }
}

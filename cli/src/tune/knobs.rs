//! The tuned gains (knobs): by default those of the controller's gain table
//! that have a default search, or those of a bounds file; the search's
//! scaled coordinate of each; and the tuning's input error.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};
use wip_sim::controller::ControllerKind;
use wip_sim::input::{InputError, InputFile};
use wip_sim::scenario::Scenario;

/// One tuned gain: its name (a key of the gains file's table), its default
/// and its bounds, all > 0 (the search is over its logarithm).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Knob {
    /// The gain's key.
    pub name: String,
    /// The controller's default: evaluation 0, what the report calls the
    /// default (the search starts at it clamped into the bounds).
    pub default: f64,
    /// The lower bound.
    pub low: f64,
    /// The upper bound.
    pub high: f64,
}

/// A tuning error: bad input, named with the value and the accepted range.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TuneError {
    /// What is wrong.
    pub message: String,
}

impl core::fmt::Display for TuneError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(&self.message)
    }
}

pub(super) fn tune_error(message: impl Into<String>) -> TuneError {
    TuneError {
        message: message.into(),
    }
}

/// The scenarios each controller is tuned on.
#[must_use]
pub fn scenarios_for(kind: ControllerKind) -> &'static [&'static str] {
    match kind {
        ControllerKind::Velocity | ControllerKind::Lqr | ControllerKind::Cascade => {
            &["fig3", "fig4"]
        }
        ControllerKind::Position | ControllerKind::Parking => &["fig7"],
    }
}

/// The gains tuned by default and their bounds: those of the controller's
/// gain table (`wip_sim::controller`) that have a default search, within
/// default/factor and default·factor, capped at the search's ceiling.
#[must_use]
pub fn default_knobs(scenario: &Scenario, kind: ControllerKind) -> Vec<Knob> {
    let Some(run) = scenario.runs.iter().find(|r| r.controller.kind() == kind) else {
        return Vec::new();
    };
    kind.default_tuning()
        .into_iter()
        .filter_map(|(name, search)| {
            let default = run.controller.gain(name)?;
            Some(Knob {
                name: name.to_string(),
                default,
                low: default / search.factor,
                high: (default * search.factor).min(search.ceiling),
            })
        })
        .collect()
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BoundsFile {
    bounds: BTreeMap<String, Bound>,
}

/// One gain's `[low, high]`: exactly two numbers.
#[derive(Deserialize)]
#[serde(transparent)]
struct Bound(#[serde(deserialize_with = "wip_sim::input::exactly")] [f64; 2]);

/// Reads a bounds file: a `[bounds]` table of `gain = [low, high]`, the gains
/// to tune (only these) and their bounds, 0 < low < high, each a gain of the
/// controller.
pub fn knobs_from_file(
    path: &Path,
    scenario: &Scenario,
    kind: ControllerKind,
) -> Result<Vec<Knob>, TuneError> {
    const KIND: &str = "bounds file";
    let failed = |e: InputError| tune_error(e.to_string());
    let text = InputFile::read(KIND, path).map_err(failed)?;
    let input = InputFile::new(KIND, Some(&path.display().to_string()), &text);
    let file: BoundsFile = input.deserialize().map_err(failed)?;
    let Some(run) = scenario.runs.iter().find(|r| r.controller.kind() == kind) else {
        return Err(tune_error("the scenario runs no such controller"));
    };
    if file.bounds.is_empty() {
        return Err(failed(input.locate(InputError::missing(
            "bounds",
            format!(
                "[bounds] names no gain: accepted is at least one of {}",
                kind.gain_keys().join(", ")
            ),
        ))));
    }
    let mut knobs = Vec::new();
    for (name, Bound([low, high])) in file.bounds {
        let key = format!("bounds.{name}");
        let Some(default) = run.controller.gain(&name) else {
            return Err(failed(
                input.locate(InputError::unknown_key(key, kind.gain_keys())),
            ));
        };
        if !(low.is_finite() && high.is_finite() && low > 0.0 && low < high) {
            return Err(failed(input.locate(InputError::invalid(
                key,
                format!("[{low}, {high}]"),
                "finite bounds with 0 < low < high (the search is over the logarithm)",
            ))));
        }
        knobs.push(Knob {
            name,
            default,
            low,
            high,
        });
    }
    Ok(knobs)
}

/// The scaled coordinate u ∈ [0, 1] of a value within a knob's bounds (log
/// scale), and back.
pub(super) fn to_unit(knob: &Knob, value: f64) -> f64 {
    let clamped = value.clamp(knob.low, knob.high);
    (clamped.ln() - knob.low.ln()) / (knob.high.ln() - knob.low.ln())
}

pub(super) fn from_unit(knob: &Knob, unit: f64) -> f64 {
    (knob.low.ln() + unit.clamp(0.0, 1.0) * (knob.high.ln() - knob.low.ln())).exp()
}

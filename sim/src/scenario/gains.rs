//! Gains files: a controller's gains by name, for every run of a scenario
//! that runs it (`wip simulate|robustness --gains FILE`, written by
//! `wip tune`).
//!
//! A gains file has up to four tables, `[velocity]`, `[lqr]`, `[position]`
//! and `[parking]`, each a subset of the controller's gains, keyed as in the
//! controller's gain table (`crate::controller`; the LQR's are its weights,
//! `heading_weight` … `torque_weight`). A key the controller does not have is
//! an error naming the accepted keys, at its line and column; every value is
//! checked by the controller's own validation before any run.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;
use wip_control::lqr_velocity::LqrVelocityController;

use super::{Run, Scenario, ScenarioError};
use crate::controller::{ControllerKind, ControllerSpec};
use crate::input::{InputError, InputFile};

/// A gains file's tables: per controller, gain name and value.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GainsFile {
    /// The paper's velocity controller (Section V).
    #[serde(default)]
    pub velocity: BTreeMap<String, f64>,
    /// The LQR baseline's weights.
    #[serde(default)]
    pub lqr: BTreeMap<String, f64>,
    /// The paper's position controller (Section VI).
    #[serde(default)]
    pub position: BTreeMap<String, f64>,
    /// The parking law.
    #[serde(default)]
    pub parking: BTreeMap<String, f64>,
    /// The cascaded PID.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub cascade: BTreeMap<String, f64>,
    /// The robot the gains were tuned for (written by `wip tune`): gains
    /// tuned for one robot are refused on another.
    #[serde(default)]
    pub tuned_for: Option<TunedFor>,
}

/// `[tuned_for]`: the robot a gains file was tuned for, by what a builder
/// weighs and measures: its masses and its wheels' radius and track. Gains
/// are refused on a run whose robot differs in any of them (by more than
/// one part in 10⁶): a pitch loop tuned for a 0.3 kg robot does not hold a
/// 35 kg one.
#[derive(Clone, Debug, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct TunedFor {
    /// The robot's name, or where its parameters came from.
    pub robot: String,
    /// The body's mass, kg.
    pub m_b: f64,
    /// A wheel's mass, kg.
    pub m_w: f64,
    /// The wheels' radius, m.
    pub r: f64,
    /// Half the track, m.
    pub b: f64,
}

impl TunedFor {
    /// The robot of `params`, named `robot`.
    #[must_use]
    pub fn of(robot: &str, params: &wip_dynamics::general::Params) -> TunedFor {
        TunedFor {
            robot: robot.to_string(),
            m_b: params.m_b,
            m_w: params.m_w,
            r: params.r,
            b: params.b,
        }
    }

    /// Whether `params` is the same robot (every one of the four within one
    /// part in 10⁶).
    #[must_use]
    pub fn matches(&self, params: &wip_dynamics::general::Params) -> bool {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * a.abs().max(b.abs());
        close(self.m_b, params.m_b)
            && close(self.m_w, params.m_w)
            && close(self.r, params.r)
            && close(self.b, params.b)
    }
}

impl GainsFile {
    /// The table of a controller.
    #[must_use]
    pub fn table(&self, kind: ControllerKind) -> &BTreeMap<String, f64> {
        match kind {
            ControllerKind::Velocity => &self.velocity,
            ControllerKind::Lqr => &self.lqr,
            ControllerKind::Position => &self.position,
            ControllerKind::Parking => &self.parking,
            ControllerKind::Cascade => &self.cascade,
        }
    }

    /// The table of a controller, to write.
    pub fn table_mut(&mut self, kind: ControllerKind) -> &mut BTreeMap<String, f64> {
        match kind {
            ControllerKind::Velocity => &mut self.velocity,
            ControllerKind::Lqr => &mut self.lqr,
            ControllerKind::Position => &mut self.position,
            ControllerKind::Parking => &mut self.parking,
            ControllerKind::Cascade => &mut self.cascade,
        }
    }
}

/// Sets gains on one controller; an unknown key is an error naming the
/// accepted ones.
pub fn set_gains(
    spec: &mut ControllerSpec,
    values: &BTreeMap<String, f64>,
) -> Result<(), InputError> {
    for (key, value) in values {
        spec.set_gain(key, *value)?;
    }
    Ok(())
}

const KIND: &str = "gains file";

/// Reads a gains file, and checks every key against its controller's gain
/// table (so that a misspelled gain is refused even where the scenario does
/// not run that controller).
pub fn gains_from_file(path: &Path) -> Result<GainsFile, InputError> {
    let text = InputFile::read(KIND, path)?;
    let input = InputFile::new(KIND, Some(&path.display().to_string()), &text);
    let file: GainsFile = input.deserialize()?;
    for kind in ControllerKind::ALL {
        let keys = kind.gain_keys();
        if let Some(key) = file
            .table(kind)
            .keys()
            .find(|key| !keys.contains(&key.as_str()))
        {
            return Err(input.locate(InputError::unknown_key(
                format!("{}.{key}", kind.table()),
                keys,
            )));
        }
    }
    Ok(file)
}

/// Checks a run's controller as its run would build it: the gains' own
/// validation, and for the LQR its design.
pub fn check_controller(run: &Run) -> Result<(), ScenarioError> {
    let table = run.controller.kind().table();
    let named = |error: wip_control::controller::ControlError| ScenarioError::Controller {
        run: run.name.clone(),
        table,
        error: Box::new(error),
    };
    match run.controller {
        ControllerSpec::Velocity { gains, .. } => gains.validate().map_err(named),
        ControllerSpec::Position { gains, .. } => gains.validate().map_err(named),
        ControllerSpec::Parking { gains, .. } => gains.validate().map_err(named),
        ControllerSpec::Cascade { gains, .. } => gains.validate().map_err(named),
        ControllerSpec::Lqr {
            weights,
            pitch_limit,
            target,
        } => {
            let model =
                run.simulation
                    .design_model()
                    .map_err(|error| ScenarioError::Simulation {
                        run: run.name.clone(),
                        robot: None,
                        error: Box::new(error),
                    })?;
            LqrVelocityController::with_model(
                &model,
                weights,
                target,
                pitch_limit,
                run.simulation.sample_period,
            )
            .map(|_| ())
            .map_err(named)
        }
    }
}

impl Scenario {
    /// Applies a gains file to every run whose controller has a table in it,
    /// then checks every such run's controller. A table of a controller the
    /// scenario does not run is an error (its gains would be silently unused).
    pub fn set_gains(&mut self, file: &GainsFile) -> Result<(), ScenarioError> {
        for kind in ControllerKind::ALL {
            let values = file.table(kind);
            if values.is_empty() {
                continue;
            }
            let mut used = false;
            for run in self.runs.iter_mut().filter(|r| r.controller.kind() == kind) {
                if let Some(tuned_for) = &file.tuned_for {
                    let p = &run.simulation.params;
                    if !tuned_for.matches(p) {
                        return Err(InputError::conflict(
                            "tuned_for",
                            format!(
                                "the gains were tuned for robot `{}` (m_b = {} kg, m_w = {} kg, r = {} m, b = {} m), but run `{}` is on a robot with m_b = {} kg, m_w = {} kg, r = {} m, b = {} m: tune for this robot (`wip tune … --robot FILE`), or delete the [tuned_for] table to apply them anyway",
                                crate::input::printable(&tuned_for.robot),
                                tuned_for.m_b, tuned_for.m_w, tuned_for.r, tuned_for.b,
                                run.name, p.m_b, p.m_w, p.r, p.b
                            ),
                        )
                        .into());
                    }
                }
                set_gains(&mut run.controller, values)?;
                check_controller(run)?;
                used = true;
            }
            if !used {
                return Err(InputError::conflict(
                    kind.table(),
                    format!(
                        "the gains file has a [{}] table, but scenario `{}` runs no such controller",
                        kind.table(),
                        self.name
                    ),
                )
                .into());
            }
        }
        Ok(())
    }
}

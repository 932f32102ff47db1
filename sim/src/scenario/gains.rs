//! Gains files: a controller's gains by name, for every run of a scenario
//! that runs it (`wip simulate|robustness --gains FILE`, written by
//! `wip tune`).
//!
//! A gains file has up to four tables, `[velocity]`, `[lqr]`, `[position]`
//! and `[parking]`, each a subset of the controller's gains, named as in a
//! scenario file's table of that controller (the LQR's are its weights,
//! `heading_weight` … `torque_weight`). A key the controller does not have is
//! an error naming the accepted keys; every value is checked by the
//! controller's own validation before any run.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;
use wip_control::lqr_velocity::LqrVelocityController;

use super::{ControllerKind, ControllerSpec, Run, Scenario, ScenarioError};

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
}

impl GainsFile {
    /// The table of a controller.
    pub fn table_mut(&mut self, kind: ControllerKind) -> &mut BTreeMap<String, f64> {
        match kind {
            ControllerKind::Velocity => &mut self.velocity,
            ControllerKind::Lqr => &mut self.lqr,
            ControllerKind::Position => &mut self.position,
            ControllerKind::Parking => &mut self.parking,
        }
    }
}

fn error(message: impl Into<String>) -> ScenarioError {
    ScenarioError {
        message: message.into(),
    }
}

/// The table name of a controller in a gains file.
#[must_use]
pub fn table_name(kind: ControllerKind) -> &'static str {
    match kind {
        ControllerKind::Velocity => "velocity",
        ControllerKind::Lqr => "lqr",
        ControllerKind::Position => "position",
        ControllerKind::Parking => "parking",
    }
}

/// Every tunable gain of a controller, by name, for reading and writing.
pub fn gains_mut(spec: &mut ControllerSpec) -> Vec<(&'static str, &mut f64)> {
    match spec {
        ControllerSpec::Velocity { gains, .. } => vec![
            ("k_q", &mut gains.k_q),
            ("k_qv", &mut gains.k_qv),
            ("k_a", &mut gains.k_a),
            ("k_av", &mut gains.k_av),
            ("k_r", &mut gains.k_r),
            ("k_v", &mut gains.k_v),
            ("k_hat", &mut gains.k_hat),
        ],
        ControllerSpec::Lqr { weights, .. } => vec![
            ("heading_weight", &mut weights.heading),
            ("pitch_weight", &mut weights.pitch),
            ("pitch_rate_weight", &mut weights.pitch_rate),
            ("speed_weight", &mut weights.speed),
            ("yaw_rate_weight", &mut weights.yaw_rate),
            ("speed_integral_weight", &mut weights.speed_integral),
            ("torque_weight", &mut weights.torque),
        ],
        ControllerSpec::Position { gains, .. } => vec![
            ("k_a", &mut gains.k_a),
            ("k_av", &mut gains.k_av),
            ("k_w", &mut gains.k_w),
            ("k_v", &mut gains.k_v),
            ("k_sigma", &mut gains.k_sigma),
            ("sigma", &mut gains.sigma),
            ("epsilon", &mut gains.epsilon),
        ],
        ControllerSpec::Parking { gains, .. } => vec![
            ("k_a", &mut gains.k_a),
            ("k_av", &mut gains.k_av),
            ("approach_rate", &mut gains.approach_rate),
            ("max_speed", &mut gains.max_speed),
            ("turn_rate", &mut gains.turn_rate),
            ("fade_radius", &mut gains.fade_radius),
            ("speed_rate", &mut gains.speed_rate),
            ("distance_weight", &mut gains.distance_weight),
            ("distance_scale", &mut gains.distance_scale),
            ("yaw_rate", &mut gains.yaw_rate),
            ("adaptation", &mut gains.adaptation),
            ("max_offset_fraction", &mut gains.max_offset_fraction),
            ("speed_filter", &mut gains.speed_filter),
            ("pitch_filter", &mut gains.pitch_filter),
        ],
    }
}

/// The value of a controller's gain by name.
#[must_use]
pub fn gain(spec: &ControllerSpec, name: &str) -> Option<f64> {
    let mut spec = *spec;
    gains_mut(&mut spec)
        .into_iter()
        .find(|(n, _)| *n == name)
        .map(|(_, v)| *v)
}

/// The names of a controller's gains.
#[must_use]
pub fn gain_names(spec: &ControllerSpec) -> Vec<&'static str> {
    let mut spec = *spec;
    gains_mut(&mut spec).into_iter().map(|(n, _)| n).collect()
}

/// Sets gains on one controller; an unknown name is an error naming the
/// accepted ones.
pub fn set_gains(
    spec: &mut ControllerSpec,
    values: &BTreeMap<String, f64>,
) -> Result<(), ScenarioError> {
    let table = table_name(spec.kind());
    let names = gain_names(spec);
    for (name, value) in values {
        let mut fields = gains_mut(spec);
        let Some((_, field)) = fields.iter_mut().find(|(n, _)| n == name) else {
            return Err(error(format!(
                "unknown gain `{table}.{name}`: accepted keys of [{table}] are {}",
                names.join(", ")
            )));
        };
        if !value.is_finite() {
            return Err(error(format!(
                "invalid value `{table}.{name}` = {value}: accepted values are finite"
            )));
        }
        **field = *value;
    }
    Ok(())
}

/// Reads a gains file.
pub fn gains_from_file(path: &Path) -> Result<GainsFile, ScenarioError> {
    let shown = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| error(format!("cannot read gains file `{shown}`: {e}")))?;
    toml::from_str(&text).map_err(|e| {
        error(format!(
            "{shown}: malformed gains file: {}",
            e.to_string().trim_end()
        ))
    })
}

/// Checks a run's controller as its run would build it: the gains' own
/// validation, and for the LQR its design.
pub fn check_controller(run: &Run) -> Result<(), ScenarioError> {
    let table = table_name(run.controller.kind());
    let named = |e: wip_control::controller::ControlError| {
        error(format!("run `{}`: [{table}]: {e}", run.name))
    };
    match run.controller {
        ControllerSpec::Velocity { gains, .. } => gains.validate().map_err(named),
        ControllerSpec::Position { gains, .. } => gains.validate().map_err(named),
        ControllerSpec::Parking { gains, .. } => gains.validate().map_err(named),
        ControllerSpec::Lqr {
            weights,
            pitch_limit,
            target,
        } => {
            let model = run
                .simulation
                .design_model()
                .map_err(|e| error(format!("run `{}`: {e}", run.name)))?;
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
        let tables = [
            (ControllerKind::Velocity, &file.velocity),
            (ControllerKind::Lqr, &file.lqr),
            (ControllerKind::Position, &file.position),
            (ControllerKind::Parking, &file.parking),
        ];
        for (kind, values) in tables {
            if values.is_empty() {
                continue;
            }
            let mut used = false;
            for run in self.runs.iter_mut().filter(|r| r.controller.kind() == kind) {
                set_gains(&mut run.controller, values)?;
                check_controller(run)?;
                used = true;
            }
            if !used {
                return Err(error(format!(
                    "the gains file has a [{}] table, but scenario `{}` runs no such controller",
                    table_name(kind),
                    self.name
                )));
            }
        }
        Ok(())
    }
}

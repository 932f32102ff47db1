//! The TOML format of a user scenario (`wip simulate FILE.toml`) and of an
//! overlay of `[safety]`, `[imperfections]` and `[robustness]` tables
//! (`--imperfections FILE`). Every table denies unknown keys; every value is
//! checked, and an error names the key as written, its value as written, the
//! accepted range, and the key's line and column in the file.
//!
//! - this module: the top level, `[params]`, `[initial]` and `[integrator]`,
//!   and [`resolve`] (a built-in name or a file);
//! - [`controllers`]: one parser per controller table;
//! - [`overlay`]: `[safety]`, `[imperfections]`, `[robustness]`;
//! - [`claim`](mod@claim): the `[claim]` table.

pub mod claim;
pub mod controllers;
pub mod overlay;

use core::f64::consts::PI;
use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;
use wip_control::safety::SafetyLimits;
use wip_dynamics::{state, Params, State};

use super::builtin::built_in;
use super::{
    output_stride, Run, Scenario, ScenarioError, BUILT_IN, DEFAULT_OUTPUT_RATE, MAX_SPEED,
    POSITION_SAMPLE_RATE, VELOCITY_SAMPLE_RATE,
};
use crate::controller::ControllerKind;
use crate::input::{check_range, InputError, InputFile};
use crate::integrate::DormandPrince;
use crate::plant::{parameter_fields, PARAMETER_NAMES};
use crate::robot::check_physical;
use crate::simulate::{Integrator, Simulation, STATE_NAMES};
use claim::{claim_of, ClaimFile};
use controllers::{controller, ControllerTable};
use overlay::{
    parse_compensation, parse_imperfections, parse_safety, set_by_name, CompensationFile,
    ImperfectionsFile, SafetyFile,
};

pub use overlay::{overlay_from_file, overlay_from_toml};

// The TOML schema. Every table denies unknown keys (the controllers' tables
// are checked against their gain tables by `controllers`).

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    name: Option<String>,
    controller: ControllerKind,
    horizon: f64,
    sample_rate: Option<f64>,
    output_rate: Option<f64>,
    params: Option<BTreeMap<String, f64>>,
    initial: Option<InitialFile>,
    velocity: Option<toml::Table>,
    lqr: Option<toml::Table>,
    position: Option<toml::Table>,
    parking: Option<toml::Table>,
    cascade: Option<toml::Table>,
    integrator: Option<IntegratorFile>,
    safety: Option<SafetyFile>,
    imperfections: Option<ImperfectionsFile>,
    compensation: Option<CompensationFile>,
    claim: Option<ClaimFile>,
    /// A schedule of speed and yaw-rate references (CSV, relative to this
    /// file) that the LQR baseline follows instead of its fixed target.
    references: Option<String>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct InitialFile {
    x_o: Option<f64>,
    y_o: Option<f64>,
    rho: Option<f64>,
    phi: Option<f64>,
    theta: Option<f64>,
    alpha: Option<f64>,
    alpha_dot: Option<f64>,
    v: Option<f64>,
    theta_dot: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct IntegratorFile {
    method: String,
    step: Option<f64>,
    tolerance: Option<f64>,
}

const KIND: &str = "scenario file";

/// A scenario from `fig3`, `fig4`, `fig7`, `lqr`, `position` or the path of a `.toml` file.
pub fn resolve(argument: &str) -> Result<Scenario, ScenarioError> {
    if BUILT_IN.contains(&argument) {
        return built_in(argument);
    }
    let path = Path::new(argument);
    if path.extension().and_then(|e| e.to_str()) != Some("toml") {
        return built_in(argument);
    }
    let text = InputFile::read(KIND, path)?;
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("scenario");
    scenario_from_input(
        &InputFile::new(KIND, Some(argument), &text),
        stem,
        path.parent(),
    )
}

/// A scenario from TOML text; `default_name` names it when the file has no `name`.
pub fn from_toml(text: &str, default_name: &str) -> Result<Scenario, ScenarioError> {
    scenario_from_input(&InputFile::new(KIND, None, text), default_name, None)
}

fn scenario_from_input(
    input: &InputFile<'_>,
    default_name: &str,
    base: Option<&Path>,
) -> Result<Scenario, ScenarioError> {
    let file: ScenarioFile = input.deserialize()?;
    scenario(file, default_name, base).map_err(|error| match error {
        ScenarioError::Input(error) => ScenarioError::Input(input.locate(error)),
        other => other,
    })
}

/// The scenario of a file: its one run, checked key by key.
fn scenario(
    mut file: ScenarioFile,
    default_name: &str,
    base: Option<&Path>,
) -> Result<Scenario, ScenarioError> {
    let name = file.name.take().unwrap_or_else(|| default_name.to_string());
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
    {
        return Err(InputError::invalid(
            "name",
            format!("{name:?}"),
            "non-empty and made of ASCII letters, digits, `-` and `_`",
        )
        .into());
    }
    let horizon = check_range(
        "horizon",
        file.horizon,
        file.horizon > 0.0 && file.horizon <= 1e5,
        "in (0, 1e5] s",
    )?;
    let default_rate = if file.controller == ControllerKind::Position {
        POSITION_SAMPLE_RATE
    } else {
        VELOCITY_SAMPLE_RATE
    };
    let rate = file.sample_rate.unwrap_or(default_rate);
    let rate = check_range(
        "sample_rate",
        rate,
        (1.0..=1e6).contains(&rate),
        "in [1, 1e6] Hz",
    )?;
    let parameters_from_file = file.params.is_some();
    let params = params(file.params.as_ref())?;
    let initial = initial(file.initial.take().unwrap_or_default())?;
    let integrator = integrator(file.integrator.take(), rate)?;
    let mut simulation = Simulation::new(params, 1.0 / rate, horizon, integrator);
    let output_rate = file.output_rate.unwrap_or(DEFAULT_OUTPUT_RATE.min(rate));
    if !(output_rate > 0.0 && output_rate <= rate) {
        return Err(InputError::invalid(
            "output_rate",
            output_rate,
            format!("in (0, {rate}] Hz (the sample rate)"),
        )
        .into());
    }
    simulation.output_stride = output_stride(rate, output_rate);
    let safety = file
        .safety
        .take()
        .map(parse_safety)
        .transpose()?
        .unwrap_or(SafetyLimits::OFF);
    if let Some(imperfections) = file.imperfections.take() {
        simulation.imperfections = parse_imperfections(imperfections)?;
    }
    if let Some(compensation) = file.compensation.take() {
        simulation.compensation = parse_compensation(compensation);
    }
    simulation
        .validate()
        .map_err(|error| ScenarioError::Simulation {
            run: name.clone(),
            robot: None,
            error: Box::new(error),
        })?;
    if let Some(references) = file.references.take() {
        if file.controller != ControllerKind::Lqr {
            return Err(InputError::conflict(
                "references",
                "a schedule of references is followed by the LQR baseline only: set controller = \"lqr\"",
            )
            .into());
        }
        let path = base.map_or_else(
            || Path::new(&references).to_path_buf(),
            |b| b.join(&references),
        );
        let schedule = crate::references::References::from_file(&path)
            .map_err(|e| InputError::invalid("references", format!("{references:?}"), e))?;
        // A schedule is read once per scenario and lives as long as the
        // process (the simulation is a plain value copied into every trial).
        simulation.references = Some(Box::leak(Box::new(schedule)));
    }
    let table = controller_table(&mut file)?;
    let controller = controller(table, &params, &initial, rate)?;
    let claim = claim_of(file.claim.take(), &controller, horizon, &initial)?;
    let run = Run {
        name: name.clone(),
        label: name.clone(),
        simulation,
        initial,
        controller,
        safety,
        claim,
    };
    run.check_target()?;
    Ok(Scenario {
        name: name.clone(),
        title: name,
        runs: vec![run],
        robot: None,
        parameters_from_file,
        // A file's speeds and distances are the user's own.
        scale_to_robot: false,
        scaling: None,
    })
}

/// `[params]`: overrides of Table I, each in its physical range.
fn params(table: Option<&BTreeMap<String, f64>>) -> Result<Params, InputError> {
    let mut params = Params::table_i();
    if let Some(table) = table {
        set_by_name(
            "params",
            table,
            parameter_fields(&mut params),
            &PARAMETER_NAMES,
        )?;
    }
    params
        .validate()
        .map_err(|e| InputError::from_invalid_value("params", e))?;
    check_physical(&params).map_err(|e| e.under("params"))?;
    Ok(params)
}

/// `[initial]`: the initial state, each value in the range of a robot.
fn initial(i: InitialFile) -> Result<State, InputError> {
    if (i.rho.is_some() || i.phi.is_some()) && (i.x_o.is_some() || i.y_o.is_some()) {
        return Err(InputError::conflict(
            "initial",
            "initial: give the position of O either as x_o, y_o or as rho, phi, not both",
        ));
    }
    let (x_o, y_o) = match (i.rho, i.phi) {
        (None, None) => (i.x_o.unwrap_or(0.0), i.y_o.unwrap_or(0.0)),
        (rho, phi) => {
            let rho = rho.unwrap_or(0.0);
            let rho = check_range(
                "initial.rho",
                rho,
                (0.0..=1e6).contains(&rho),
                "in [0, 1e6] m",
            )?;
            let phi = check_range("initial.phi", phi.unwrap_or(0.0), true, "finite (rad)")?;
            (rho * phi.cos(), rho * phi.sin())
        }
    };
    let initial = State::from([
        x_o,
        y_o,
        i.theta.unwrap_or(0.0),
        i.alpha.unwrap_or(0.0),
        i.alpha_dot.unwrap_or(0.0),
        i.v.unwrap_or(0.0),
        i.theta_dot.unwrap_or(0.0),
    ]);
    // Physical ranges of a start: a robot within 1000 km of the origin, a
    // heading within 1000 rad (160 turns), rates and a speed no wheeled
    // inverted pendulum reaches (100 rad/s, 100 m/s). Beyond them a run is
    // numbers, not a robot, and its CSV rows grow without bound.
    let state_ranges: [(f64, &str); 7] = [
        (1e6, "in [-1e6, 1e6] m"),
        (1e6, "in [-1e6, 1e6] m"),
        (1e3, "in [-1e3, 1e3] rad"),
        (PI / 2.0, "|α(t₀)| < π/2 rad"),
        (100.0, "in [-100, 100] rad/s"),
        (MAX_SPEED, "in [-100, 100] m/s"),
        (100.0, "in [-100, 100] rad/s"),
    ];
    for ((key, (bound, accepted)), value) in
        STATE_NAMES.iter().zip(state_ranges).zip(initial.iter())
    {
        check_range(
            &format!("initial.{key}"),
            *value,
            value.abs() <= bound,
            accepted,
        )?;
    }
    check_range(
        "initial.alpha",
        initial[state::PITCH],
        initial[state::PITCH].abs() < PI / 2.0,
        "|α(t₀)| < π/2 rad",
    )?;
    Ok(initial)
}

/// `[integrator]`: RK4 with one step per sample by default.
fn integrator(file: Option<IntegratorFile>, rate: f64) -> Result<Integrator, InputError> {
    let Some(IntegratorFile {
        method,
        step,
        tolerance,
    }) = file
    else {
        return Ok(Integrator::Rk4 { step: 1.0 / rate });
    };
    match method.as_str() {
        "rk4" => {
            if tolerance.is_some() {
                return Err(InputError::conflict(
                    "integrator.tolerance",
                    "integrator: `tolerance` applies to method \"dormand-prince\", not \"rk4\"",
                ));
            }
            let step = step.unwrap_or(1.0 / rate);
            let step = check_range(
                "integrator.step",
                step,
                step > 0.0 && step <= 1.0,
                "in (0, 1] s",
            )?;
            Ok(Integrator::Rk4 { step })
        }
        "dormand-prince" => {
            if step.is_some() {
                return Err(InputError::conflict(
                    "integrator.step",
                    "integrator: `step` applies to method \"rk4\", not \"dormand-prince\"",
                ));
            }
            let tolerance = tolerance.unwrap_or(1e-9);
            // Below 1e-14 the f64 rounding of one step is larger than the
            // tolerance, and the step size collapses.
            let tolerance = check_range(
                "integrator.tolerance",
                tolerance,
                (1e-14..1.0).contains(&tolerance),
                "in [1e-14, 1)",
            )?;
            Ok(Integrator::DormandPrince(DormandPrince::with_tolerance(
                tolerance,
            )))
        }
        other => Err(InputError::invalid(
            "integrator.method",
            format!("{other:?}"),
            "\"rk4\" and \"dormand-prince\"",
        )),
    }
}

/// The table of the file's controller; a table of another controller is
/// refused (a scenario runs one controller and reads only its table).
fn controller_table(file: &mut ScenarioFile) -> Result<ControllerTable, InputError> {
    let chosen = file.controller;
    let mut tables = [
        (ControllerKind::Velocity, file.velocity.take()),
        (ControllerKind::Lqr, file.lqr.take()),
        (ControllerKind::Position, file.position.take()),
        (ControllerKind::Parking, file.parking.take()),
        (ControllerKind::Cascade, file.cascade.take()),
    ];
    for (kind, table) in &tables {
        if table.is_some() && *kind != chosen {
            let (table, used) = (kind.table(), chosen.table());
            return Err(InputError::conflict(
                table,
                format!("a [{table}] table is given but controller = \"{used}\": a scenario runs one controller, and only its table ([{used}]) is read"),
            ));
        }
    }
    let needs = match chosen {
        ControllerKind::Velocity => {
            "controller = \"velocity\" needs a [velocity] table (speed, heading, alpha_m)"
        }
        ControllerKind::Lqr => "controller = \"lqr\" needs an [lqr] table (speed, heading)",
        ControllerKind::Position => {
            "controller = \"position\" needs a [position] table (alpha_max)"
        }
        ControllerKind::Parking => "controller = \"parking\" needs a [parking] table (alpha_max)",
        ControllerKind::Cascade => {
            "controller = \"cascade\" needs a [cascade] table (speed, heading)"
        }
    };
    let values = tables
        .iter_mut()
        .find(|(kind, _)| *kind == chosen)
        .and_then(|(_, table)| table.take())
        .ok_or_else(|| InputError::missing("controller", needs))?;
    Ok(ControllerTable::new(chosen, values))
}

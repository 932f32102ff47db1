//! The TOML format of a user scenario (`wip simulate FILE.toml`) and of an
//! overlay of `[safety]`, `[imperfections]` and `[robustness]` tables
//! (`--imperfections FILE`). Every table denies unknown keys; every value is
//! checked, and an error names the key as written, its value and the accepted
//! range.

use core::f64::consts::PI;
use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;
use wip_control::lqr_velocity::LqrWeights;
use wip_control::parking::ParkingGains;
use wip_control::position::PositionGains;
use wip_control::safety::SafetyLimits;
use wip_control::velocity::{VelocityGains, VelocityTarget};
use wip_dynamics::{state, Params, State};

use super::builtin::position_gains;
use super::{
    check_pitch_limit, check_range, error, output_stride, Claim, ControllerKind, ControllerSpec,
    Overlay, Run, Scenario, ScenarioError, DEFAULT_OUTPUT_RATE, DEFAULT_SIGMA, LQR_PITCH_LIMIT,
    POSITION_SAMPLE_RATE, RHO_MAX_FACTOR, VELOCITY_SAMPLE_RATE,
};
use crate::integrate::DormandPrince;
use crate::plant::{parameter_fields, Friction, Imperfections, Noise, PARAMETER_NAMES};
use crate::run::{HEADING_BAND, SPEED_BAND};
use crate::simulate::{Integrator, Simulation, MAX_MEASUREMENT_DELAY, STATE_NAMES};

// The TOML schema. Every table denies unknown keys.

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
    velocity: Option<VelocityFile>,
    lqr: Option<LqrFile>,
    position: Option<PositionFile>,
    parking: Option<ParkingFile>,
    integrator: Option<IntegratorFile>,
    safety: Option<SafetyFile>,
    imperfections: Option<ImperfectionsFile>,
    claim: Option<ClaimFile>,
}

/// The `[claim]` table: what a robustness study judges the run by. Every key
/// has a default by the controller's kind (see [`claim_of`]).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ClaimFile {
    /// Velocity kinds: judged from this time on, s.
    from: Option<f64>,
    /// Velocity kinds: the band of |v − v_d|, m/s.
    speed_band: Option<f64>,
    /// Velocity kinds: the band of |θ − θ_d|, rad.
    heading_band: Option<f64>,
    /// Position kinds: the bound on ρ at the end, m.
    rho_bound: Option<f64>,
}

/// A file of `[safety]` and `[imperfections]` tables only, applied to every
/// run of a scenario (`wip simulate fig3 --imperfections FILE`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct OverlayFile {
    safety: Option<SafetyFile>,
    imperfections: Option<ImperfectionsFile>,
    robustness: Option<RobustnessFile>,
}

/// The `[robustness]` table of an overlay file (read by `wip robustness`;
/// `wip simulate` ignores it).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobustnessFile {
    initial_spread: Option<BTreeMap<String, f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SafetyFile {
    torque_limit: Option<f64>,
    tilt_limit: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ImperfectionsFile {
    motor_torque_limit: Option<f64>,
    seed: Option<u64>,
    pitch_rate_bias: Option<f64>,
    measurement_delay: Option<toml::Value>,
    computation_delay: Option<f64>,
    noise: Option<BTreeMap<String, f64>>,
    friction: Option<FrictionFile>,
    plant_scale: Option<BTreeMap<String, f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FrictionFile {
    viscous: Option<f64>,
    coulomb: Option<f64>,
    coulomb_rate: Option<f64>,
}

/// Reads an overlay file (`[safety]`, `[imperfections]` and `[robustness]` only).
pub fn overlay_from_file(path: &Path) -> Result<Overlay, ScenarioError> {
    let shown = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| error(format!("cannot read imperfections file `{shown}`: {e}")))?;
    overlay_from_toml(&text, &shown.to_string())
}

/// Reads an overlay from the text of an overlay file; `shown` names it in
/// errors.
pub fn overlay_from_toml(text: &str, shown: &str) -> Result<Overlay, ScenarioError> {
    let file: OverlayFile = toml::from_str(text).map_err(|e| {
        error(format!(
            "{shown}: malformed imperfections file: {}",
            e.to_string().trim_end()
        ))
    })?;
    let safety = file
        .safety
        .map(parse_safety)
        .transpose()
        .map_err(|e| error(format!("{shown}: {}", e.message)))?;
    let imperfections = file
        .imperfections
        .map(parse_imperfections)
        .transpose()
        .map_err(|e| error(format!("{shown}: {}", e.message)))?;
    let mut initial_spread = [0.0; 7];
    if let Some(table) = file.robustness.and_then(|r| r.initial_spread) {
        let [x_o, y_o, theta, alpha, alpha_dot, v, theta_dot] = &mut initial_spread;
        let fields = STATE_NAMES
            .into_iter()
            .zip([x_o, y_o, theta, alpha, alpha_dot, v, theta_dot]);
        set_by_name("robustness.initial_spread", &table, fields, &STATE_NAMES)
            .map_err(|e| error(format!("{shown}: {}", e.message)))?;
        for (name, value) in STATE_NAMES.iter().zip(initial_spread) {
            check_range(
                &format!("robustness.initial_spread.{name}"),
                value,
                value >= 0.0,
                "finite and >= 0 (the state's unit)",
            )
            .map_err(|e| error(format!("{shown}: {}", e.message)))?;
        }
    }
    Ok(Overlay {
        safety,
        imperfections,
        initial_spread,
    })
}

/// Sets `fields` from a TOML table keyed by their names; an unknown key is an error.
fn set_by_name<'a>(
    table: &str,
    values: &BTreeMap<String, f64>,
    fields: impl IntoIterator<Item = (&'static str, &'a mut f64)>,
    accepted: &[&str],
) -> Result<(), ScenarioError> {
    let mut fields: Vec<(&'static str, &'a mut f64)> = fields.into_iter().collect();
    for (key, value) in values {
        match fields.iter_mut().find(|(name, _)| name == key) {
            Some((_, field)) => **field = *value,
            None => {
                return Err(error(format!(
                    "unknown key `{table}.{key}`: accepted keys are {}",
                    accepted.join(", ")
                )));
            }
        }
    }
    Ok(())
}

fn parse_safety(file: SafetyFile) -> Result<SafetyLimits, ScenarioError> {
    let mut limits = SafetyLimits::OFF;
    if let Some(limit) = file.torque_limit {
        if !(limit > 0.0) {
            return Err(error(format!("invalid value `safety.torque_limit` = {limit}: accepted values are > 0 N m (inf for none)")));
        }
        limits.torque_limit = limit;
    }
    if let Some(limit) = file.tilt_limit {
        limits.tilt_limit = check_range(
            "safety.tilt_limit",
            limit,
            limit > 0.0 && limit <= PI / 2.0,
            "in (0, π/2] rad",
        )?;
    }
    Ok(limits)
}

fn parse_imperfections(file: ImperfectionsFile) -> Result<Imperfections, ScenarioError> {
    let mut imperfections = Imperfections::default();
    if let Some(limit) = file.motor_torque_limit {
        if !(limit > 0.0) {
            return Err(error(format!(
                "invalid value `imperfections.motor_torque_limit` = {limit}: accepted values are > 0 N m (inf for none)"
            )));
        }
        imperfections.motor_torque_limit = limit;
    }
    let mut noise = Noise {
        seed: file.seed.unwrap_or(0),
        ..Noise::default()
    };
    if let Some(bias) = file.pitch_rate_bias {
        noise.pitch_rate_bias = check_range(
            "imperfections.pitch_rate_bias",
            bias,
            true,
            "finite (rad/s)",
        )?;
    }
    if let Some(table) = &file.noise {
        let [x_o, y_o, theta, alpha, alpha_dot, v, theta_dot] = &mut noise.std_dev;
        let fields = STATE_NAMES
            .into_iter()
            .zip([x_o, y_o, theta, alpha, alpha_dot, v, theta_dot]);
        set_by_name("imperfections.noise", table, fields, &STATE_NAMES)?;
        for (name, value) in STATE_NAMES.iter().zip(noise.std_dev) {
            check_range(
                &format!("imperfections.noise.{name}"),
                value,
                value >= 0.0,
                "finite and >= 0 (the state's unit)",
            )?;
        }
    }
    imperfections.noise = noise;
    if let Some(delay) = &file.measurement_delay {
        let value = match delay {
            toml::Value::Integer(k) => *k as f64,
            toml::Value::Float(k) => *k,
            // A value of another type, printed as it is written in TOML
            // (`"one"`, `true`), not as the parser's Rust value.
            other => {
                let written = match other {
                    toml::Value::String(text) => format!("{text:?}"),
                    toml::Value::Boolean(flag) => flag.to_string(),
                    toml::Value::Datetime(date) => date.to_string(),
                    _ => other.type_str().to_string(),
                };
                return Err(error(format!(
                    "invalid value `imperfections.measurement_delay` = {written} ({}): accepted values are a whole number of samples in [0, {MAX_MEASUREMENT_DELAY}]",
                    other.type_str()
                )));
            }
        };
        if !(value >= 0.0 && value <= MAX_MEASUREMENT_DELAY as f64 && value.fract() == 0.0) {
            return Err(error(format!(
                "invalid value `imperfections.measurement_delay` = {value}: accepted values are a whole number of samples in [0, {MAX_MEASUREMENT_DELAY}]"
            )));
        }
        imperfections.measurement_delay_samples = value as usize;
    }
    if let Some(delay) = file.computation_delay {
        imperfections.computation_delay = check_range(
            "imperfections.computation_delay",
            delay,
            delay >= 0.0,
            "in [0, 1/sample_rate) s",
        )?;
    }
    if let Some(f) = file.friction {
        let friction = Friction {
            viscous: f.viscous.unwrap_or(0.0),
            coulomb: f.coulomb.unwrap_or(0.0),
            coulomb_rate: f.coulomb_rate.unwrap_or(0.1),
        };
        check_range(
            "imperfections.friction.viscous",
            friction.viscous,
            friction.viscous >= 0.0,
            "finite and >= 0 N m s/rad",
        )?;
        check_range(
            "imperfections.friction.coulomb",
            friction.coulomb,
            friction.coulomb >= 0.0,
            "finite and >= 0 N m",
        )?;
        check_range(
            "imperfections.friction.coulomb_rate",
            friction.coulomb_rate,
            friction.coulomb_rate > 0.0,
            "finite and > 0 rad/s",
        )?;
        imperfections.friction = friction;
    }
    if let Some(table) = &file.plant_scale {
        set_by_name(
            "imperfections.plant_scale",
            table,
            PARAMETER_NAMES
                .into_iter()
                .zip(imperfections.plant_scale.iter_mut()),
            &PARAMETER_NAMES,
        )?;
        for (name, value) in PARAMETER_NAMES.iter().zip(imperfections.plant_scale) {
            check_range(
                &format!("imperfections.plant_scale.{name}"),
                value,
                value > 0.0,
                "finite and > 0 (a factor)",
            )?;
        }
    }
    Ok(imperfections)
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
struct VelocityFile {
    speed: f64,
    heading: f64,
    alpha_m: f64,
    k_q: Option<f64>,
    k_qv: Option<f64>,
    k_a: Option<f64>,
    k_av: Option<f64>,
    k_r: Option<f64>,
    k_v: Option<f64>,
    k_hat: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LqrFile {
    speed: f64,
    heading: f64,
    pitch_limit: Option<f64>,
    heading_weight: Option<f64>,
    pitch_weight: Option<f64>,
    pitch_rate_weight: Option<f64>,
    speed_weight: Option<f64>,
    yaw_rate_weight: Option<f64>,
    speed_integral_weight: Option<f64>,
    torque_weight: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PositionFile {
    alpha_max: f64,
    sigma: Option<f64>,
    rho_max: Option<f64>,
    k_sigma: Option<f64>,
    k_a: Option<f64>,
    k_av: Option<f64>,
    k_w: Option<f64>,
    k_v: Option<f64>,
    epsilon: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ParkingFile {
    alpha_max: f64,
    k_a: Option<f64>,
    k_av: Option<f64>,
    approach_rate: Option<f64>,
    max_speed: Option<f64>,
    turn_rate: Option<f64>,
    fade_radius: Option<f64>,
    speed_rate: Option<f64>,
    distance_weight: Option<f64>,
    distance_scale: Option<f64>,
    yaw_rate: Option<f64>,
    adaptation: Option<f64>,
    max_offset_fraction: Option<f64>,
    speed_filter: Option<f64>,
    pitch_filter: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct IntegratorFile {
    method: String,
    step: Option<f64>,
    tolerance: Option<f64>,
}

/// A scenario from TOML text; `default_name` names it when the file has no `name`.
pub fn from_toml(text: &str, default_name: &str) -> Result<Scenario, ScenarioError> {
    let file: ScenarioFile = toml::from_str(text)
        .map_err(|e| error(format!("malformed scenario: {}", e.to_string().trim_end())))?;
    let name = file.name.unwrap_or_else(|| default_name.to_string());
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
    {
        return Err(error(format!(
            "invalid value `name` = {name:?}: accepted values are non-empty and made of ASCII letters, digits, `-` and `_`"
        )));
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

    let mut params = Params::table_i();
    if let Some(table) = &file.params {
        set_by_name(
            "params",
            table,
            parameter_fields(&mut params),
            &PARAMETER_NAMES,
        )?;
    }
    params
        .validate()
        .map_err(|e| error(format!("params: {e}")))?;
    check_physical(&params)?;

    let i = file.initial.unwrap_or_default();
    if (i.rho.is_some() || i.phi.is_some()) && (i.x_o.is_some() || i.y_o.is_some()) {
        return Err(error(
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

    let integrator = match file.integrator {
        None => Integrator::Rk4 { step: 1.0 / rate },
        Some(IntegratorFile { method, step, tolerance }) => match method.as_str() {
            "rk4" => {
                if tolerance.is_some() {
                    return Err(error("integrator: `tolerance` applies to method \"dormand-prince\", not \"rk4\""));
                }
                let step = step.unwrap_or(1.0 / rate);
                Integrator::Rk4 { step: check_range("integrator.step", step, step > 0.0 && step <= 1.0, "in (0, 1] s")? }
            }
            "dormand-prince" => {
                if step.is_some() {
                    return Err(error("integrator: `step` applies to method \"rk4\", not \"dormand-prince\""));
                }
                let tolerance = tolerance.unwrap_or(1e-9);
                // Below 1e-14 the f64 rounding of one step is larger than the
                // tolerance, and the step size collapses.
                let tolerance = check_range("integrator.tolerance", tolerance, (1e-14..1.0).contains(&tolerance), "in [1e-14, 1)")?;
                Integrator::DormandPrince(DormandPrince::with_tolerance(tolerance))
            }
            other => {
                return Err(error(format!(
                    "invalid value `integrator.method` = {other:?}: accepted values are \"rk4\" and \"dormand-prince\""
                )))
            }
        },
    };
    let mut simulation = Simulation::new(params, 1.0 / rate, horizon, integrator);
    let output_rate = file.output_rate.unwrap_or(DEFAULT_OUTPUT_RATE.min(rate));
    if !(output_rate > 0.0 && output_rate <= rate) {
        return Err(error(format!(
            "invalid value `output_rate` = {output_rate}: accepted values are in (0, {rate}] Hz (the sample rate)"
        )));
    }
    simulation.output_stride = output_stride(rate, output_rate);
    let safety = file
        .safety
        .map(parse_safety)
        .transpose()?
        .unwrap_or(SafetyLimits::OFF);
    if let Some(imperfections) = file.imperfections {
        simulation.imperfections = parse_imperfections(imperfections)?;
    }
    simulation.validate().map_err(|e| error(e.to_string()))?;

    let tables = [
        (
            ControllerKind::Velocity,
            "velocity",
            file.velocity.is_some(),
        ),
        (ControllerKind::Lqr, "lqr", file.lqr.is_some()),
        (
            ControllerKind::Position,
            "position",
            file.position.is_some(),
        ),
        (ControllerKind::Parking, "parking", file.parking.is_some()),
    ];
    for (kind, table, given) in tables {
        if given && kind != file.controller {
            let used = tables
                .iter()
                .find(|(k, _, _)| *k == file.controller)
                .map_or("", |(_, name, _)| *name);
            return Err(error(format!(
                "a [{table}] table is given but controller = \"{used}\": a scenario runs one controller, and only its table ([{used}]) is read"
            )));
        }
    }
    let controller = match file.controller {
        ControllerKind::Velocity => {
            let v = file.velocity.ok_or_else(|| {
                error(
                    "controller = \"velocity\" needs a [velocity] table (speed, heading, alpha_m)",
                )
            })?;
            let alpha_m = check_pitch_limit("velocity.alpha_m", v.alpha_m)?;
            check_range(
                "initial.alpha",
                initial[state::PITCH],
                initial[state::PITCH].abs() < alpha_m,
                "|α(t₀)| < velocity.alpha_m",
            )?;
            let d = VelocityGains::table_i(alpha_m);
            let gains = VelocityGains {
                k_q: v.k_q.unwrap_or(d.k_q),
                k_qv: v.k_qv.unwrap_or(d.k_qv),
                k_a: v.k_a.unwrap_or(d.k_a),
                k_av: v.k_av.unwrap_or(d.k_av),
                k_r: v.k_r.unwrap_or(d.k_r),
                k_v: v.k_v.unwrap_or(d.k_v),
                k_hat: v.k_hat.unwrap_or(d.k_hat),
            };
            gains
                .validate()
                .map_err(|e| error(format!("velocity: {e}")))?;
            let speed = check_range(
                "velocity.speed",
                v.speed,
                v.speed.abs() <= MAX_SPEED,
                "in [-100, 100] m/s",
            )?;
            let heading = check_range(
                "velocity.heading",
                v.heading,
                v.heading.abs() <= 1e3,
                "in [-1e3, 1e3] rad",
            )?;
            ControllerSpec::Velocity {
                gains,
                alpha_m,
                target: VelocityTarget { speed, heading },
            }
        }
        ControllerKind::Lqr => {
            let l = file.lqr.ok_or_else(|| {
                error("controller = \"lqr\" needs an [lqr] table (speed, heading)")
            })?;
            let pitch_limit =
                check_pitch_limit("lqr.pitch_limit", l.pitch_limit.unwrap_or(LQR_PITCH_LIMIT))?;
            let d = LqrWeights::default_weights();
            let weights = LqrWeights {
                heading: l.heading_weight.unwrap_or(d.heading),
                pitch: l.pitch_weight.unwrap_or(d.pitch),
                pitch_rate: l.pitch_rate_weight.unwrap_or(d.pitch_rate),
                speed: l.speed_weight.unwrap_or(d.speed),
                yaw_rate: l.yaw_rate_weight.unwrap_or(d.yaw_rate),
                speed_integral: l.speed_integral_weight.unwrap_or(d.speed_integral),
                torque: l.torque_weight.unwrap_or(d.torque),
            };
            let speed = check_range(
                "lqr.speed",
                l.speed,
                l.speed.abs() <= MAX_SPEED,
                "in [-100, 100] m/s",
            )?;
            let heading = check_range(
                "lqr.heading",
                l.heading,
                l.heading.abs() <= 1e3,
                "in [-1e3, 1e3] rad",
            )?;
            let target = VelocityTarget { speed, heading };
            // The design runs here, so that bad weights are an error naming them.
            wip_control::lqr_velocity::LqrVelocityController::new(
                &params,
                weights,
                target,
                pitch_limit,
                1.0 / rate,
            )
            .map_err(|e| error(format!("lqr: {e}")))?;
            ControllerSpec::Lqr {
                weights,
                pitch_limit,
                target,
            }
        }
        ControllerKind::Position => {
            let p = file.position.ok_or_else(|| {
                error("controller = \"position\" needs a [position] table (alpha_max)")
            })?;
            let alpha_max = check_pitch_limit("position.alpha_max", p.alpha_max)?;
            let sigma = p.sigma.unwrap_or(DEFAULT_SIGMA);
            let sigma = check_range("position.sigma", sigma, sigma > 1.0, "finite and > 1")?;
            let rho0 = initial[state::X_O].hypot(initial[state::Y_O]);
            let rho_max = p
                .rho_max
                .unwrap_or((RHO_MAX_FACTOR * rho0).max(f64::MIN_POSITIVE));
            let rho_max = check_range(
                "position.rho_max",
                rho_max,
                rho_max > 0.0,
                "finite and > 0 m",
            )?;
            let d = position_gains(&params, alpha_max, sigma, rho_max);
            let gains = PositionGains {
                k_a: p.k_a.unwrap_or(d.k_a),
                k_av: p.k_av.unwrap_or(d.k_av),
                k_w: p.k_w.unwrap_or(d.k_w),
                k_v: p.k_v.unwrap_or(d.k_v),
                k_sigma: p.k_sigma.unwrap_or(d.k_sigma),
                sigma,
                epsilon: p.epsilon.unwrap_or(d.epsilon),
            };
            gains
                .validate()
                .map_err(|e| error(format!("position: {e}")))?;
            ControllerSpec::Position {
                gains,
                alpha_max,
                rho_max,
            }
        }
        ControllerKind::Parking => {
            let p = file.parking.ok_or_else(|| {
                error("controller = \"parking\" needs a [parking] table (alpha_max)")
            })?;
            let alpha_max = check_pitch_limit("parking.alpha_max", p.alpha_max)?;
            let d = ParkingGains::default_gains();
            let gains = ParkingGains {
                k_a: p.k_a.unwrap_or(d.k_a),
                k_av: p.k_av.unwrap_or(d.k_av),
                approach_rate: p.approach_rate.unwrap_or(d.approach_rate),
                max_speed: p.max_speed.unwrap_or(d.max_speed),
                turn_rate: p.turn_rate.unwrap_or(d.turn_rate),
                fade_radius: p.fade_radius.unwrap_or(d.fade_radius),
                speed_rate: p.speed_rate.unwrap_or(d.speed_rate),
                distance_weight: p.distance_weight.unwrap_or(d.distance_weight),
                distance_scale: p.distance_scale.unwrap_or(d.distance_scale),
                yaw_rate: p.yaw_rate.unwrap_or(d.yaw_rate),
                adaptation: p.adaptation.unwrap_or(d.adaptation),
                max_offset_fraction: p.max_offset_fraction.unwrap_or(d.max_offset_fraction),
                speed_filter: p.speed_filter.unwrap_or(d.speed_filter),
                pitch_filter: p.pitch_filter.unwrap_or(d.pitch_filter),
            };
            gains
                .validate()
                .map_err(|e| error(format!("parking: {e}")))?;
            // The construction checks what depends on the model (c_z > 0).
            wip_control::parking::ParkingController::new(params, gains, alpha_max)
                .map_err(|e| error(format!("parking: {e}")))?;
            ControllerSpec::Parking { gains, alpha_max }
        }
    };
    let claim = claim_of(file.claim, &controller, horizon, &initial)?;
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
    })
}

/// The largest speed a scenario may start at or command, m/s: faster than any
/// wheeled inverted pendulum (a Segway's top speed is 5.6 m/s).
pub const MAX_SPEED: f64 = 100.0;

/// The parameters of a rigid robot: each in its physical range, and the
/// principal moments of inertia of the body and of each wheel satisfying the
/// triangle inequality (no moment exceeds the sum of the other two).
///
/// The ranges (why): masses in [1e-3, 1e4] kg, from a 1 g micro-robot to a
/// 10 t vehicle; lengths (R, b, c_z) in [1e-3, 10] m, from a millimetre to a
/// body 10 m tall; moments of inertia in [1e-9, 1e6] kg m², the products of
/// those masses and lengths squared; g in [0, 100] m/s², from free fall to ten
/// times the Earth's. Outside them the model's terms span so many orders of
/// magnitude that the controllers' gains and the integrator's steps stop
/// meaning anything physical.
pub(crate) fn check_physical(params: &Params) -> Result<(), ScenarioError> {
    let ranges: [(&str, f64, (f64, f64), &str); 11] = [
        ("m_b", params.m_b, (1e-3, 1e4), "in [1e-3, 1e4] kg"),
        ("m_w", params.m_w, (1e-3, 1e4), "in [1e-3, 1e4] kg"),
        ("r", params.r, (1e-3, 10.0), "in [1e-3, 10] m"),
        ("c_z", params.c_z, (1e-3, 10.0), "in [1e-3, 10] m"),
        ("b", params.b, (1e-3, 10.0), "in [1e-3, 10] m"),
        ("i_xx", params.i_xx, (1e-9, 1e6), "in [1e-9, 1e6] kg m²"),
        ("i_yy", params.i_yy, (1e-9, 1e6), "in [1e-9, 1e6] kg m²"),
        ("i_zz", params.i_zz, (1e-9, 1e6), "in [1e-9, 1e6] kg m²"),
        ("i_wa", params.i_wa, (1e-9, 1e6), "in [1e-9, 1e6] kg m²"),
        ("i_wd", params.i_wd, (1e-9, 1e6), "in [1e-9, 1e6] kg m²"),
        ("g", params.g, (0.0, 100.0), "in [0, 100] m/s²"),
    ];
    for (key, value, (low, high), accepted) in ranges {
        if !(low..=high).contains(&value) {
            return Err(error(format!(
                "invalid value `params.{key}` = {value}: accepted values are {accepted} (physical ranges: see `check_physical`)"
            )));
        }
    }
    // The paper's Table I rounds I_wa = 0.15625 and I_wd = 0.078125 to four
    // digits, which breaks I_wa <= 2 I_wd by 0.06 %: a tolerance of 0.1 %
    // accepts that rounding and nothing a rigid body cannot be by more.
    let slack = 1.0 + 1e-3;
    let body = [
        (
            "i_xx",
            params.i_xx,
            params.i_yy + params.i_zz,
            "i_yy + i_zz",
        ),
        (
            "i_yy",
            params.i_yy,
            params.i_xx + params.i_zz,
            "i_xx + i_zz",
        ),
        (
            "i_zz",
            params.i_zz,
            params.i_xx + params.i_yy,
            "i_xx + i_yy",
        ),
        ("i_wa", params.i_wa, 2.0 * params.i_wd, "2 i_wd"),
    ];
    for (key, value, sum, of) in body {
        if value > sum * slack {
            return Err(error(format!(
                "invalid value `params.{key}` = {value}: no rigid body has a principal moment of inertia above the sum of the other two; accepted values are <= {of} = {sum} kg m²"
            )));
        }
    }
    Ok(())
}

/// The claim of a scenario file's run: the `[claim]` table's keys, each by
/// default: for a velocity controller or the LQR, |v − v_d| ≤ 0.05 m/s
/// (`speed_band`, [`SPEED_BAND`]) and |θ − θ_d| ≤ 0.01 rad (`heading_band`,
/// [`HEADING_BAND`]) from 90 % of the horizon on (`from`); for a position
/// law, ρ at the end ≤ 0.2 ρ(t₀) (`rho_bound`) with |α| ≤ its α_max. A claim
/// must judge something: `from` lies inside the horizon, and ρ(t₀) > 0 when
/// `rho_bound` is not given.
fn claim_of(
    file: Option<ClaimFile>,
    controller: &ControllerSpec,
    horizon: f64,
    initial: &State,
) -> Result<Claim, ScenarioError> {
    let table = file.unwrap_or(ClaimFile {
        from: None,
        speed_band: None,
        heading_band: None,
        rho_bound: None,
    });
    match controller {
        ControllerSpec::Velocity { target, .. } | ControllerSpec::Lqr { target, .. } => {
            if table.rho_bound.is_some() {
                return Err(error(
                    "`claim.rho_bound` applies to a position controller; a velocity controller's claim takes from, speed_band and heading_band",
                ));
            }
            let from = table.from.unwrap_or(0.9 * horizon);
            if !(from.is_finite() && from >= 0.0 && from < horizon) {
                return Err(error(format!(
                    "invalid value `claim.from` = {from}: accepted values are in [0, {horizon}) s (before the horizon, so that the claim judges at least one sample)"
                )));
            }
            let speed_band = table.speed_band.unwrap_or(SPEED_BAND);
            let speed_band = check_range(
                "claim.speed_band",
                speed_band,
                speed_band > 0.0,
                "finite and > 0 m/s",
            )?;
            let heading_band = table.heading_band.unwrap_or(HEADING_BAND);
            let heading_band = check_range(
                "claim.heading_band",
                heading_band,
                heading_band > 0.0,
                "finite and > 0 rad",
            )?;
            Ok(Claim::Velocity {
                speed: target.speed,
                heading: Some(target.heading),
                from,
                speed_band,
                heading_band,
            })
        }
        ControllerSpec::Position { alpha_max, .. } | ControllerSpec::Parking { alpha_max, .. } => {
            if table.from.is_some() || table.speed_band.is_some() || table.heading_band.is_some() {
                return Err(error(
                    "`claim.from`, `claim.speed_band` and `claim.heading_band` apply to a velocity controller; a position controller's claim takes rho_bound",
                ));
            }
            let rho0 = initial[state::X_O].hypot(initial[state::Y_O]);
            let rho_bound = table.rho_bound.unwrap_or(0.2 * rho0);
            let rho_bound = check_range(
                "claim.rho_bound",
                rho_bound,
                rho_bound > 0.0,
                "finite and > 0 m (by default 0.2 rho(t0), which needs a start away from the origin)",
            )?;
            Ok(Claim::Position {
                rho_bound,
                pitch_bound: *alpha_max,
            })
        }
    }
}

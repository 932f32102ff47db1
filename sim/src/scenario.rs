//! Scenarios: the built-in runs that reproduce the paper's Figs. 3, 4 and 7, and
//! user scenarios read from TOML. Every value is checked before anything runs;
//! an error names the key, its value and the accepted range.

use core::f64::consts::PI;
use core::fmt;
use std::path::Path;

use serde::Deserialize;
use wip_dynamics::{Params, State};

use crate::integrate::DormandPrince;
use crate::position::{largest_feasible_k_sigma, PositionGains};
use crate::simulate::{Integrator, Simulation};
use crate::velocity::{VelocityGains, VelocityTarget};

/// The names of the built-in scenarios.
pub const BUILT_IN: [&str; 3] = ["fig3", "fig4", "fig7"];

/// The velocity controller's sample rate in the built-in scenarios, Hz. The
/// paper gives none. At 200 Hz the first sample of Fig. 3 sees α̇ = 0, so the
/// slowdown factor exp(−k̂|α̇|) of (54) is 1 for a whole period and α_r swings
/// across A_s (from +10° to −11.4° in 5 ms); from 1 kHz on the runs approach
/// the continuous-time law (max |α| stays at α(t₀) = 10°).
pub const VELOCITY_SAMPLE_RATE: f64 = 1000.0;

/// The position controller's sample rate in the built-in scenarios, Hz. Its
/// higher level runs only when |α̇| ≤ ε, so no such swing occurs: ρ(35 s) of
/// Fig. 7 is 0.3997 m at 100 Hz, 0.4002 m at 200 Hz and 0.4003 m at 1 kHz.
pub const POSITION_SAMPLE_RATE: f64 = 200.0;

/// ρ_m of Section VI-B for the built-in Fig. 7 run, as a multiple of ρ(t₀). The
/// paper asks for ρ_m > ρ(t) for all t; the run's early peak is 1.04 ρ(t₀).
/// ρ(35 s) is 0.424 m, 0.400 m and 0.379 m for ρ_m = 2.5, 2.75 and 3.0 m: a
/// smaller k_Σ is not slower here, the approach is limited by the heading.
pub const RHO_MAX_FACTOR: f64 = 1.1;

/// σ of (74) for the built-in Fig. 7 run: the paper's own example value.
pub const DEFAULT_SIGMA: f64 = 2.0;

/// Which controller a run uses, with its settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ControllerSpec {
    /// The velocity controller of Section V.
    Velocity {
        /// Gains of (50), (54).
        gains: VelocityGains,
        /// α_m, rad.
        alpha_m: f64,
        /// v_d and θ_d.
        target: VelocityTarget,
    },
    /// The position controller of Section VI.
    Position {
        /// Gains of (62), (63), (74), (79).
        gains: PositionGains,
        /// α_max, rad.
        alpha_max: f64,
        /// ρ_m used to choose k_Σ, m.
        rho_max: f64,
    },
}

/// One closed-loop run.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// The file stem of its outputs (`fig3-cz-R`, …).
    pub name: String,
    /// Its legend in the figure.
    pub label: String,
    /// Model, sample period, horizon, integrator.
    pub simulation: Simulation,
    /// The initial state.
    pub initial: State,
    /// The controller.
    pub controller: ControllerSpec,
}

/// A named set of runs drawn in one figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// The figure's file stem.
    pub name: String,
    /// What the figure shows.
    pub title: String,
    /// The runs.
    pub runs: Vec<Run>,
}

/// A scenario that cannot be built: unknown name, unreadable or malformed file,
/// unknown key, or a value out of range.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ScenarioError {
    /// What is wrong, naming the value and the accepted range.
    pub message: String,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ScenarioError {}

fn error(message: impl Into<String>) -> ScenarioError {
    ScenarioError { message: message.into() }
}

/// A simulation at `rate` Hz with one RK4 step per sample.
fn default_simulation(params: Params, horizon: f64, rate: f64) -> Simulation {
    Simulation { params, sample_period: 1.0 / rate, horizon, integrator: Integrator::Rk4 { step: 1.0 / rate } }
}

/// A velocity-controller run with Table I's gains for `alpha_m`.
fn velocity_run(name: &str, label: &str, params: Params, horizon: f64, initial: State, alpha_m: f64, target: VelocityTarget) -> Run {
    Run {
        name: name.to_string(),
        label: label.to_string(),
        simulation: default_simulation(params, horizon, VELOCITY_SAMPLE_RATE),
        initial,
        controller: ControllerSpec::Velocity { gains: VelocityGains::table_i(alpha_m), alpha_m, target },
    }
}

/// Fig. 3: a stop command v_d = 0, θ_d = π/6 from v = 1 m/s, α = π/18, with
/// α_m = π/9, for c_z = R and c_z = 3R; 30 s.
#[must_use]
pub fn fig3() -> Scenario {
    let target = VelocityTarget { speed: 0.0, heading: PI / 6.0 };
    let initial = State::from([0.0, 0.0, 0.0, PI / 18.0, 0.0, 1.0, 0.0]);
    let runs = [("fig3-cz-R", "c_z = R", 1.0), ("fig3-cz-3R", "c_z = 3R", 3.0)]
        .into_iter()
        .map(|(name, label, multiple)| {
            let mut params = Params::table_i();
            params.c_z = multiple * params.r;
            velocity_run(name, label, params, 30.0, initial, PI / 9.0, target)
        })
        .collect();
    Scenario { name: "fig3".into(), title: "Fig. 3: stop command v_d = 0, θ_d = π/6, α_m = 20°".into(), runs }
}

/// Fig. 4: a step command v_d = 7 m/s, θ_d = π/6 from rest, for α_m = π/9 and
/// π/4; 60 s. The paper does not say which c_z of Table I; we take c_z = R,
/// the first value of Table I (the one of `Params::table_i`).
#[must_use]
pub fn fig4() -> Scenario {
    let target = VelocityTarget { speed: 7.0, heading: PI / 6.0 };
    let runs = [("fig4-am-20", "α_m = 20°", PI / 9.0), ("fig4-am-45", "α_m = 45°", PI / 4.0)]
        .into_iter()
        .map(|(name, label, alpha_m)| velocity_run(name, label, Params::table_i(), 60.0, State::zeros(), alpha_m, target))
        .collect();
    Scenario { name: "fig4".into(), title: "Fig. 4: step command v_d = 7 m/s, θ_d = π/6".into(), runs }
}

/// The position gains for a run: Table II, σ = 2 and the largest k_Σ that keeps
/// (63) feasible for ρ ≤ ρ_m (see [`largest_feasible_k_sigma`]).
#[must_use]
pub fn position_gains(params: &Params, alpha_max: f64, sigma: f64, rho_max: f64) -> PositionGains {
    PositionGains::table_ii(largest_feasible_k_sigma(params, alpha_max, sigma, rho_max), sigma)
}

/// Fig. 7: position stabilization from ρ = 2.5 m, φ = −π/3, θ = 0, θ̇ = 0.1 rad/s,
/// v = 0.25 m/s with c_z = 2R and α_max = 5° (Table II); 35 s.
#[must_use]
pub fn fig7() -> Scenario {
    let mut params = Params::table_i();
    params.c_z = 2.0 * params.r;
    let alpha_max = PI / 36.0;
    let (rho, phi) = (2.5, -PI / 3.0);
    let rho_max = RHO_MAX_FACTOR * rho;
    let run = Run {
        name: "fig7".into(),
        label: "Table II".into(),
        simulation: default_simulation(params, 35.0, POSITION_SAMPLE_RATE),
        initial: State::from([rho * phi.cos(), rho * phi.sin(), 0.0, 0.0, 0.0, 0.25, 0.1]),
        controller: ControllerSpec::Position {
            gains: position_gains(&params, alpha_max, DEFAULT_SIGMA, rho_max),
            alpha_max,
            rho_max,
        },
    };
    Scenario { name: "fig7".into(), title: "Fig. 7: position stabilization to the origin".into(), runs: vec![run] }
}

/// The built-in scenario of that name, or an error listing the accepted names.
pub fn built_in(name: &str) -> Result<Scenario, ScenarioError> {
    match name {
        "fig3" => Ok(fig3()),
        "fig4" => Ok(fig4()),
        "fig7" => Ok(fig7()),
        other => Err(error(format!(
            "unknown scenario `{other}`: accepted values are {} or a path to a .toml file",
            BUILT_IN.join(", ")
        ))),
    }
}

/// A scenario from `fig3`, `fig4`, `fig7` or the path of a `.toml` file.
pub fn resolve(argument: &str) -> Result<Scenario, ScenarioError> {
    if BUILT_IN.contains(&argument) {
        return built_in(argument);
    }
    let path = Path::new(argument);
    if path.extension().and_then(|e| e.to_str()) != Some("toml") {
        return built_in(argument);
    }
    let text = std::fs::read_to_string(path).map_err(|e| error(format!("cannot read scenario file `{argument}`: {e}")))?;
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("scenario");
    from_toml(&text, stem).map_err(|e| error(format!("{argument}: {}", e.message)))
}

// The TOML schema. Every table denies unknown keys.

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    name: Option<String>,
    controller: String,
    horizon: f64,
    sample_rate: Option<f64>,
    params: Option<ParamsFile>,
    initial: Option<InitialFile>,
    velocity: Option<VelocityFile>,
    position: Option<PositionFile>,
    integrator: Option<IntegratorFile>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct ParamsFile {
    m_b: Option<f64>,
    m_w: Option<f64>,
    r: Option<f64>,
    c_z: Option<f64>,
    b: Option<f64>,
    i_xx: Option<f64>,
    i_yy: Option<f64>,
    i_zz: Option<f64>,
    i_wa: Option<f64>,
    i_wd: Option<f64>,
    g: Option<f64>,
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
struct IntegratorFile {
    method: String,
    step: Option<f64>,
    tolerance: Option<f64>,
}

fn check_range(name: &str, value: f64, ok: bool, accepted: &str) -> Result<f64, ScenarioError> {
    if ok && value.is_finite() {
        Ok(value)
    } else {
        Err(error(format!("invalid value `{name}` = {value}: accepted values are {accepted}")))
    }
}

fn check_pitch_limit(name: &str, value: f64) -> Result<f64, ScenarioError> {
    check_range(name, value, value > 0.0 && value < PI / 2.0, "in (0, π/2) rad")
}

/// A scenario from TOML text; `default_name` names it when the file has no `name`.
pub fn from_toml(text: &str, default_name: &str) -> Result<Scenario, ScenarioError> {
    let file: ScenarioFile = toml::from_str(text).map_err(|e| error(format!("malformed scenario: {}", e.to_string().trim_end())))?;
    let name = file.name.unwrap_or_else(|| default_name.to_string());
    if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_') {
        return Err(error(format!(
            "invalid value `name` = {name:?}: accepted values are non-empty and made of ASCII letters, digits, `-` and `_`"
        )));
    }
    let horizon = check_range("horizon", file.horizon, file.horizon > 0.0 && file.horizon <= 1e5, "in (0, 1e5] s")?;
    let default_rate = if file.controller == "position" { POSITION_SAMPLE_RATE } else { VELOCITY_SAMPLE_RATE };
    let rate = file.sample_rate.unwrap_or(default_rate);
    let rate = check_range("sample_rate", rate, (1.0..=1e6).contains(&rate), "in [1, 1e6] Hz")?;

    let mut params = Params::table_i();
    let p = file.params.unwrap_or_default();
    for (field, value) in [
        (&mut params.m_b, p.m_b),
        (&mut params.m_w, p.m_w),
        (&mut params.r, p.r),
        (&mut params.c_z, p.c_z),
        (&mut params.b, p.b),
        (&mut params.i_xx, p.i_xx),
        (&mut params.i_yy, p.i_yy),
        (&mut params.i_zz, p.i_zz),
        (&mut params.i_wa, p.i_wa),
        (&mut params.i_wd, p.i_wd),
        (&mut params.g, p.g),
    ] {
        if let Some(value) = value {
            *field = value;
        }
    }
    params.validate().map_err(|e| error(format!("params: {e}")))?;

    let i = file.initial.unwrap_or_default();
    if (i.rho.is_some() || i.phi.is_some()) && (i.x_o.is_some() || i.y_o.is_some()) {
        return Err(error("initial: give the position of O either as x_o, y_o or as rho, phi, not both"));
    }
    let (x_o, y_o) = match (i.rho, i.phi) {
        (None, None) => (i.x_o.unwrap_or(0.0), i.y_o.unwrap_or(0.0)),
        (rho, phi) => {
            let rho = rho.unwrap_or(0.0);
            let rho = check_range("initial.rho", rho, rho >= 0.0, "finite and >= 0 m")?;
            let phi = phi.unwrap_or(0.0);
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
    for (index, key) in crate::simulate::STATE_NAMES.iter().enumerate() {
        check_range(&format!("initial.{key}"), initial[index], true, "finite")?;
    }
    check_range("initial.alpha", initial[3], initial[3].abs() < PI / 2.0, "|α(t₀)| < π/2 rad")?;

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
                let tolerance = check_range("integrator.tolerance", tolerance, tolerance > 0.0 && tolerance < 1.0, "in (0, 1)")?;
                Integrator::DormandPrince(DormandPrince::with_tolerance(tolerance))
            }
            other => {
                return Err(error(format!(
                    "invalid value `integrator.method` = {other:?}: accepted values are \"rk4\" and \"dormand-prince\""
                )))
            }
        },
    };
    let simulation = Simulation { params, sample_period: 1.0 / rate, horizon, integrator };

    let controller = match file.controller.as_str() {
        "velocity" => {
            if file.position.is_some() {
                return Err(error("a [position] table is given but controller = \"velocity\""));
            }
            let v = file.velocity.ok_or_else(|| error("controller = \"velocity\" needs a [velocity] table (speed, heading, alpha_m)"))?;
            let alpha_m = check_pitch_limit("velocity.alpha_m", v.alpha_m)?;
            check_range("initial.alpha", initial[3], initial[3].abs() < alpha_m, "|α(t₀)| < velocity.alpha_m")?;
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
            gains.validate().map_err(|e| error(format!("velocity: {e}")))?;
            let speed = check_range("velocity.speed", v.speed, true, "finite (m/s)")?;
            let heading = check_range("velocity.heading", v.heading, true, "finite (rad)")?;
            ControllerSpec::Velocity { gains, alpha_m, target: VelocityTarget { speed, heading } }
        }
        "position" => {
            if file.velocity.is_some() {
                return Err(error("a [velocity] table is given but controller = \"position\""));
            }
            let p = file.position.ok_or_else(|| error("controller = \"position\" needs a [position] table (alpha_max)"))?;
            let alpha_max = check_pitch_limit("position.alpha_max", p.alpha_max)?;
            let sigma = p.sigma.unwrap_or(DEFAULT_SIGMA);
            let sigma = check_range("position.sigma", sigma, sigma > 1.0, "finite and > 1")?;
            let rho0 = initial[0].hypot(initial[1]);
            let rho_max = p.rho_max.unwrap_or((RHO_MAX_FACTOR * rho0).max(f64::MIN_POSITIVE));
            let rho_max = check_range("position.rho_max", rho_max, rho_max > 0.0, "finite and > 0 m")?;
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
            gains.validate().map_err(|e| error(format!("position: {e}")))?;
            ControllerSpec::Position { gains, alpha_max, rho_max }
        }
        other => {
            return Err(error(format!("invalid value `controller` = {other:?}: accepted values are \"velocity\" and \"position\"")))
        }
    };
    let run = Run { name: name.clone(), label: name.clone(), simulation, initial, controller };
    Ok(Scenario { name: name.clone(), title: name, runs: vec![run] })
}

//! Scenarios: the built-in runs that reproduce the paper's Figs. 3, 4 and 7, and
//! user scenarios read from TOML. Every value is checked before anything runs;
//! an error names the key, its value and the accepted range.

use core::f64::consts::PI;
use core::fmt;
use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;
use wip_dynamics::{Params, State};

use wip_control::lqr_velocity::LqrWeights;
use wip_control::parking::ParkingGains;
use wip_control::position::{largest_feasible_k_sigma, PositionGains};
use wip_control::safety::SafetyLimits;
use wip_control::velocity::{VelocityGains, VelocityTarget};

use crate::integrate::DormandPrince;
use crate::plant::{parameter_fields, Friction, Imperfections, Noise, PARAMETER_NAMES};
use crate::simulate::{Integrator, Simulation, MAX_MEASUREMENT_DELAY, STATE_NAMES};

/// The names of the built-in scenarios.
pub const BUILT_IN: [&str; 5] = ["fig3", "fig4", "fig7", "lqr", "position"];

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

/// The default rate of the CSV rows (and of the plotted points), Hz, where the
/// sample rate is higher: 200 points per second draw the figures' curves as
/// smoothly as 1000 (the fastest motion, the pitch loop, has a period of about
/// 0.2 s), and a 60 s run writes 3 MB instead of 15 MB.
pub const DEFAULT_OUTPUT_RATE: f64 = 200.0;

/// The most bytes of CSV one scenario may write; a run over it is refused
/// before it starts.
pub const OUTPUT_BUDGET_BYTES: u64 = 512 * 1024 * 1024;

/// The longest CSV row: 11 numbers of at most 24 characters each and their
/// separators.
pub const MAX_ROW_BYTES: u64 = 11 * 25;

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
    /// The LQR baseline (`wip_control::lqr_velocity`).
    Lqr {
        /// The weights of Q and R.
        weights: LqrWeights,
        /// The pitch bound α_lim whose f_ss limits the speed reference's
        /// acceleration, rad.
        pitch_limit: f64,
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
    /// The parking law (`wip_control::parking`).
    Parking {
        /// Its gains.
        gains: ParkingGains,
        /// α_max, rad.
        alpha_max: f64,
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
    /// The safety layer's limits (off in the paper's figures).
    pub safety: SafetyLimits,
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
    ScenarioError {
        message: message.into(),
    }
}

/// The stride of the kept samples for an output rate at a sample rate: every
/// `round(sample_rate / output_rate)`-th sample, at least every one.
#[must_use]
pub fn output_stride(sample_rate: f64, output_rate: f64) -> usize {
    (sample_rate / output_rate).round().max(1.0) as usize
}

/// A simulation at `rate` Hz with one RK4 step per sample, writing at most
/// [`DEFAULT_OUTPUT_RATE`] rows per second.
fn default_simulation(params: Params, horizon: f64, rate: f64) -> Simulation {
    let mut simulation = Simulation::new(
        params,
        1.0 / rate,
        horizon,
        Integrator::Rk4 { step: 1.0 / rate },
    );
    simulation.output_stride = output_stride(rate, DEFAULT_OUTPUT_RATE.min(rate));
    simulation
}

impl Scenario {
    /// The estimated size of its CSV output, bytes: the kept rows at the
    /// longest row.
    #[must_use]
    pub fn estimated_output_bytes(&self) -> u64 {
        self.runs
            .iter()
            .map(|run| {
                let rows = run
                    .simulation
                    .sample_count()
                    .div_ceil(run.simulation.output_stride) as u64
                    + 2;
                rows * MAX_ROW_BYTES
            })
            .sum()
    }

    /// Refuses a scenario whose output would exceed [`OUTPUT_BUDGET_BYTES`],
    /// naming the estimate and the budget.
    pub fn check_output_budget(&self) -> Result<(), ScenarioError> {
        let estimate = self.estimated_output_bytes();
        if estimate > OUTPUT_BUDGET_BYTES {
            return Err(error(format!(
                "the output of `{}` would be about {} MB of CSV, over the budget of {} MB: lower `output_rate` (or --output-rate HZ), the horizon or the sample rate",
                self.name,
                estimate / 1_000_000,
                OUTPUT_BUDGET_BYTES / 1_000_000
            )));
        }
        Ok(())
    }

    /// Sets the output rate of every run, Hz; it must lie in (0, sample rate].
    pub fn set_output_rate(&mut self, output_rate: f64) -> Result<(), ScenarioError> {
        for run in &mut self.runs {
            let rate = 1.0 / run.simulation.sample_period;
            check_range(
                "output_rate",
                output_rate,
                output_rate > 0.0 && output_rate <= rate * (1.0 + 1e-12),
                "in (0, sample_rate] Hz",
            )?;
            run.simulation.output_stride = output_stride(rate, output_rate);
        }
        Ok(())
    }

    /// Applies the safety limits and the imperfections of an overlay to every run.
    pub fn apply(&mut self, overlay: &Overlay) -> Result<(), ScenarioError> {
        for run in &mut self.runs {
            if let Some(safety) = overlay.safety {
                run.safety = safety;
            }
            if let Some(imperfections) = overlay.imperfections {
                run.simulation.imperfections = imperfections;
            }
            run.simulation
                .validate()
                .map_err(|e| error(format!("run `{}`: {e}", run.name)))?;
        }
        Ok(())
    }
}

/// A velocity-controller run with Table I's gains for `alpha_m`.
fn velocity_run(
    name: &str,
    label: &str,
    params: Params,
    horizon: f64,
    initial: State,
    alpha_m: f64,
    target: VelocityTarget,
) -> Run {
    Run {
        name: name.to_string(),
        label: label.to_string(),
        simulation: default_simulation(params, horizon, VELOCITY_SAMPLE_RATE),
        initial,
        controller: ControllerSpec::Velocity {
            gains: VelocityGains::table_i(alpha_m),
            alpha_m,
            target,
        },
        safety: SafetyLimits::OFF,
    }
}

/// Fig. 3: a stop command v_d = 0, θ_d = π/6 from v = 1 m/s, α = π/18, with
/// α_m = π/9, for c_z = R and c_z = 3R; 30 s.
#[must_use]
pub fn fig3() -> Scenario {
    let target = VelocityTarget {
        speed: 0.0,
        heading: PI / 6.0,
    };
    let initial = State::from([0.0, 0.0, 0.0, PI / 18.0, 0.0, 1.0, 0.0]);
    let runs = [
        ("fig3-cz-R", "c_z = R", 1.0),
        ("fig3-cz-3R", "c_z = 3R", 3.0),
    ]
    .into_iter()
    .map(|(name, label, multiple)| {
        let mut params = Params::table_i();
        params.c_z = multiple * params.r;
        velocity_run(name, label, params, 30.0, initial, PI / 9.0, target)
    })
    .collect();
    Scenario {
        name: "fig3".into(),
        title: "Fig. 3: stop command v_d = 0, θ_d = π/6, α_m = 20°".into(),
        runs,
    }
}

/// The LQR baseline's pitch bound: Fig. 3's and Fig. 4's first α_m, 20°.
pub const LQR_PITCH_LIMIT: f64 = PI / 9.0;

/// The LQR twin of a run of the paper's velocity controller: the same setup
/// (name, plant, initial state, target, safety), the LQR baseline with
/// Bryson's weights and the run's α_m as its pitch bound; `None` for any
/// other controller.
#[must_use]
pub fn lqr_twin(run: &Run) -> Option<Run> {
    let ControllerSpec::Velocity {
        alpha_m, target, ..
    } = run.controller
    else {
        return None;
    };
    let mut twin = run.clone();
    twin.label = format!("LQR, {}", run.label);
    twin.controller = ControllerSpec::Lqr {
        weights: LqrWeights::bryson(),
        pitch_limit: alpha_m,
        target,
    };
    Some(twin)
}

/// The LQR baseline beside the paper's controller on Fig. 3's and Fig. 4's
/// set-ups (same initial states, targets, horizons and sample rate): runs
/// `fig3-cz-R`, `lqr-fig3-cz-R`, `fig3-cz-3R`, `lqr-fig3-cz-3R`, `fig4-am-20`,
/// `lqr-fig4`, the LQR's pitch bound the set-up's α_m (20°, [`LQR_PITCH_LIMIT`]).
#[must_use]
pub fn lqr() -> Scenario {
    let setups = fig3()
        .runs
        .into_iter()
        .map(|r| (format!("lqr-{}", r.name), r))
        .chain(
            fig4()
                .runs
                .into_iter()
                .take(1)
                .map(|r| ("lqr-fig4".to_string(), r)),
        );
    let mut runs = Vec::new();
    for (lqr_name, mut paper) in setups {
        let short = lqr_name.trim_start_matches("lqr-").to_string();
        let Some(mut baseline) = lqr_twin(&paper) else {
            continue;
        };
        baseline.name = lqr_name;
        baseline.label = format!("LQR, {short}");
        paper.label = format!("paper, {}", paper.name);
        runs.push(paper);
        runs.push(baseline);
    }
    Scenario {
        name: "lqr".into(),
        title: "The LQR baseline beside the paper's controller: Fig. 3 and Fig. 4 set-ups".into(),
        runs,
    }
}

/// Fig. 4: a step command v_d = 7 m/s, θ_d = π/6 from rest, for α_m = π/9 and
/// π/4; 60 s. The paper does not say which c_z of Table I; we take c_z = R,
/// the first value of Table I (the one of `Params::table_i`).
#[must_use]
pub fn fig4() -> Scenario {
    let target = VelocityTarget {
        speed: 7.0,
        heading: PI / 6.0,
    };
    let runs = [
        ("fig4-am-20", "α_m = 20°", PI / 9.0),
        ("fig4-am-45", "α_m = 45°", PI / 4.0),
    ]
    .into_iter()
    .map(|(name, label, alpha_m)| {
        velocity_run(
            name,
            label,
            Params::table_i(),
            60.0,
            State::zeros(),
            alpha_m,
            target,
        )
    })
    .collect();
    Scenario {
        name: "fig4".into(),
        title: "Fig. 4: step command v_d = 7 m/s, θ_d = π/6".into(),
        runs,
    }
}

/// The position gains for a run: Table II, σ = 2 and the largest k_Σ that keeps
/// (63) feasible for ρ ≤ ρ_m (see [`largest_feasible_k_sigma`]).
#[must_use]
pub fn position_gains(params: &Params, alpha_max: f64, sigma: f64, rho_max: f64) -> PositionGains {
    PositionGains::table_ii(
        largest_feasible_k_sigma(params, alpha_max, sigma, rho_max),
        sigma,
    )
}

/// α_max of Table II (Fig. 7), 5°, rad.
pub const FIG7_ALPHA_MAX: f64 = PI / 36.0;

/// Fig. 7: position stabilization from ρ = 2.5 m, φ = −π/3, θ = 0, θ̇ = 0.1 rad/s,
/// v = 0.25 m/s with c_z = 2R and α_max = 5° (Table II); 35 s.
#[must_use]
pub fn fig7() -> Scenario {
    let mut params = Params::table_i();
    params.c_z = 2.0 * params.r;
    let alpha_max = FIG7_ALPHA_MAX;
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
        safety: SafetyLimits::OFF,
    };
    Scenario {
        name: "fig7".into(),
        title: "Fig. 7: position stabilization to the origin".into(),
        runs: vec![run],
    }
}

/// The parking twin of a run of the paper's position controller: the same
/// setup (name, plant, initial state, horizon, safety) under the parking law
/// with its default gains and the run's α_max; `None` for any other
/// controller.
#[must_use]
pub fn parking_twin(run: &Run) -> Option<Run> {
    let ControllerSpec::Position { alpha_max, .. } = run.controller else {
        return None;
    };
    let mut twin = with_parking_law(run, alpha_max);
    twin.label = format!("parking law, {}", run.label);
    Some(twin)
}

/// The run with its controller replaced by the parking law with its default
/// gains and the pitch limit `alpha_max` (rad); everything else as it was.
#[must_use]
pub fn with_parking_law(run: &Run, alpha_max: f64) -> Run {
    let mut twin = run.clone();
    twin.controller = ControllerSpec::Parking {
        gains: ParkingGains::default_gains(),
        alpha_max,
    };
    twin
}

/// `wip simulate position`: Fig. 7's set-up (c_z = 2R, ρ = 2.5 m, φ = −π/3,
/// θ = 0, v = 0.25 m/s, θ̇ = 0.1 rad/s, α_max = 5°, 200 Hz, 35 s) under the
/// paper's law (`position-paper`, exactly `fig7`) and the parking law
/// (`position-new`).
#[must_use]
pub fn position() -> Scenario {
    let mut paper = fig7().runs.remove(0);
    let mut new = with_parking_law(&paper, FIG7_ALPHA_MAX);
    paper.name = "position-paper".into();
    paper.label = "paper (Section VI)".into();
    new.name = "position-new".into();
    new.label = "parking law".into();
    Scenario {
        name: "position".into(),
        title: "Position stabilization from Fig. 7's start: the paper's law and the parking law"
            .into(),
        runs: vec![paper, new],
    }
}

/// The built-in scenario of that name, or an error listing the accepted names.
pub fn built_in(name: &str) -> Result<Scenario, ScenarioError> {
    match name {
        "fig3" => Ok(fig3()),
        "fig4" => Ok(fig4()),
        "fig7" => Ok(fig7()),
        "lqr" => Ok(lqr()),
        "position" => Ok(position()),
        other => Err(error(format!(
            "unknown scenario `{other}`: accepted values are {} or a path to a .toml file",
            BUILT_IN.join(", ")
        ))),
    }
}

/// A scenario from `fig3`, `fig4`, `fig7`, `lqr`, `position` or the path of a `.toml` file.
pub fn resolve(argument: &str) -> Result<Scenario, ScenarioError> {
    if BUILT_IN.contains(&argument) {
        return built_in(argument);
    }
    let path = Path::new(argument);
    if path.extension().and_then(|e| e.to_str()) != Some("toml") {
        return built_in(argument);
    }
    let text = std::fs::read_to_string(path)
        .map_err(|e| error(format!("cannot read scenario file `{argument}`: {e}")))?;
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("scenario");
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

/// The safety limits and imperfections of an overlay file.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Overlay {
    /// The `[safety]` table, if given.
    pub safety: Option<SafetyLimits>,
    /// The `[imperfections]` table, if given.
    pub imperfections: Option<Imperfections>,
    /// `[robustness] initial_spread`: half-widths of a uniform spread of the
    /// initial state, per state (zero where not given).
    pub initial_spread: [f64; 7],
}

/// Reads an overlay file (`[safety]` and `[imperfections]` only).
pub fn overlay_from_file(path: &Path) -> Result<Overlay, ScenarioError> {
    let shown = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| error(format!("cannot read imperfections file `{shown}`: {e}")))?;
    let file: OverlayFile = toml::from_str(&text).map_err(|e| {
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
            other => {
                return Err(error(format!(
                    "invalid value `imperfections.measurement_delay` = {other:?}: accepted values are a whole number of samples in [0, {MAX_MEASUREMENT_DELAY}]"
                )))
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
        Err(error(format!(
            "invalid value `{name}` = {value}: accepted values are {accepted}"
        )))
    }
}

fn check_pitch_limit(name: &str, value: f64) -> Result<f64, ScenarioError> {
    check_range(
        name,
        value,
        value > 0.0 && value < PI / 2.0,
        "in (0, π/2) rad",
    )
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
    let default_rate = if file.controller == "position" {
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
    for (index, key) in STATE_NAMES.iter().enumerate() {
        check_range(&format!("initial.{key}"), initial[index], true, "finite")?;
    }
    check_range(
        "initial.alpha",
        initial[3],
        initial[3].abs() < PI / 2.0,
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
    let mut simulation = Simulation::new(params, 1.0 / rate, horizon, integrator);
    let output_rate = file.output_rate.unwrap_or(DEFAULT_OUTPUT_RATE.min(rate));
    check_range(
        "output_rate",
        output_rate,
        output_rate > 0.0 && output_rate <= rate,
        "in (0, sample_rate] Hz",
    )?;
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
        "lqr" => {
            if file.velocity.is_some() || file.position.is_some() {
                return Err(error("a [velocity] or [position] table is given but controller = \"lqr\""));
            }
            let l = file.lqr.ok_or_else(|| error("controller = \"lqr\" needs an [lqr] table (speed, heading)"))?;
            let pitch_limit = check_pitch_limit("lqr.pitch_limit", l.pitch_limit.unwrap_or(LQR_PITCH_LIMIT))?;
            let d = LqrWeights::bryson();
            let weights = LqrWeights {
                heading: l.heading_weight.unwrap_or(d.heading),
                pitch: l.pitch_weight.unwrap_or(d.pitch),
                pitch_rate: l.pitch_rate_weight.unwrap_or(d.pitch_rate),
                speed: l.speed_weight.unwrap_or(d.speed),
                yaw_rate: l.yaw_rate_weight.unwrap_or(d.yaw_rate),
                speed_integral: l.speed_integral_weight.unwrap_or(d.speed_integral),
                torque: l.torque_weight.unwrap_or(d.torque),
            };
            let speed = check_range("lqr.speed", l.speed, true, "finite (m/s)")?;
            let heading = check_range("lqr.heading", l.heading, true, "finite (rad)")?;
            let target = VelocityTarget { speed, heading };
            // The design runs here, so that bad weights are an error naming them.
            wip_control::lqr_velocity::LqrVelocityController::new(&params, weights, target, pitch_limit, 1.0 / rate)
                .map_err(|e| error(format!("lqr: {e}")))?;
            ControllerSpec::Lqr { weights, pitch_limit, target }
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
        "parking" => {
            if file.velocity.is_some() || file.position.is_some() || file.lqr.is_some() {
                return Err(error("a [velocity], [lqr] or [position] table is given but controller = \"parking\""));
            }
            let p = file.parking.ok_or_else(|| error("controller = \"parking\" needs a [parking] table (alpha_max)"))?;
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
            };
            gains.validate().map_err(|e| error(format!("parking: {e}")))?;
            // The construction checks what depends on the model (c_z > 0).
            wip_control::parking::ParkingController::new(params, gains, alpha_max)
                .map_err(|e| error(format!("parking: {e}")))?;
            ControllerSpec::Parking { gains, alpha_max }
        }
        other => {
            return Err(error(format!("invalid value `controller` = {other:?}: accepted values are \"velocity\", \"lqr\", \"position\" and \"parking\"")))
        }
    };
    let run = Run {
        name: name.clone(),
        label: name.clone(),
        simulation,
        initial,
        controller,
        safety,
    };
    Ok(Scenario {
        name: name.clone(),
        title: name,
        runs: vec![run],
    })
}

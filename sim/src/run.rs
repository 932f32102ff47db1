//! Running a scenario: each run's closed loop and its metrics (final state,
//! max |α|, settling times, and for the position controller ρ and the
//! Lyapunov function (65)).

use serde::Serialize;
use wip_dynamics::State;

use crate::position::{polar, PositionController, PositionStatistics};
use crate::scenario::{ControllerSpec, Run, Scenario};
use crate::simulate::{Sample, SimulationError, STATE_NAMES};
use crate::velocity::VelocityController;

/// The band of |v − v_d| for the speed settling time, m/s.
pub const SPEED_BAND: f64 = 0.05;
/// The band of |θ − θ_d| for the heading settling time, rad.
pub const HEADING_BAND: f64 = 0.01;

/// A run that completed, with its samples and metrics.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// The run.
    pub run: Run,
    /// One sample per controller instant, and the final state at the horizon.
    pub samples: Vec<Sample>,
    /// The Lyapunov function (65) at each sample (position runs only).
    pub lyapunov: Option<Vec<f64>>,
    /// The metrics written to `summary.json`.
    pub metrics: Metrics,
}

/// A run's metrics, as written to `summary.json`.
#[derive(Clone, Debug, Serialize)]
pub struct Metrics {
    /// The run's name.
    pub name: String,
    /// `"velocity"` or `"position"`.
    pub controller: &'static str,
    /// Simulated time, s.
    pub horizon_s: f64,
    /// Controller sample period, s.
    pub sample_period_s: f64,
    /// The state at the horizon, by name.
    pub final_state: std::collections::BTreeMap<&'static str, f64>,
    /// max |α| over the run, rad.
    pub max_abs_alpha_rad: f64,
    /// max |α_r| over the run, rad.
    pub max_abs_alpha_reference_rad: f64,
    /// The pitch limit α_m (velocity) or α_max (position), rad.
    pub pitch_limit_rad: f64,
    /// Velocity runs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity: Option<VelocityMetrics>,
    /// Position runs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position: Option<PositionMetrics>,
}

/// Metrics of a velocity run.
#[derive(Clone, Debug, Serialize)]
pub struct VelocityMetrics {
    /// v_d, m/s.
    pub speed_target: f64,
    /// θ_d, rad.
    pub heading_target: f64,
    /// The earliest time after which |v − v_d| ≤ `speed_band` holds to the end, s.
    pub speed_settling_time_s: Option<f64>,
    /// The band, m/s.
    pub speed_band: f64,
    /// The earliest time after which |θ − θ_d| ≤ `heading_band` holds to the end, s.
    pub heading_settling_time_s: Option<f64>,
    /// The band, rad.
    pub heading_band: f64,
}

/// Metrics of a position run.
#[derive(Clone, Debug, Serialize)]
pub struct PositionMetrics {
    /// ρ(t₀), m.
    pub rho_initial: f64,
    /// The largest ρ, m, and when, s.
    pub rho_peak: f64,
    /// The time of the peak, s.
    pub rho_peak_time_s: f64,
    /// ρ at the horizon, m.
    pub rho_final: f64,
    /// V of (65) at t₀.
    pub lyapunov_initial: f64,
    /// V of (65) at the horizon.
    pub lyapunov_final: f64,
    /// lyapunov_final / lyapunov_initial.
    pub lyapunov_ratio: f64,
    /// k_Σ, σ and ρ_m of (74), (78).
    pub k_sigma: f64,
    /// σ of (74).
    pub sigma: f64,
    /// ρ_m of (78), m.
    pub rho_max: f64,
    /// The higher level's decisions.
    pub higher_level_updates: usize,
    /// Samples at which the higher level held its output (|α̇| > ε).
    pub higher_level_holds: usize,
    /// Updates at which k_v was reduced for feasibility.
    pub reduced_k_v: usize,
    /// Updates at which α_r was saturated at ±α_max.
    pub saturated: usize,
}

/// The earliest sample time after which `within` holds for every later sample.
fn settling_time(samples: &[Sample], within: impl Fn(&Sample) -> bool) -> Option<f64> {
    let mut settled = None;
    for sample in samples.iter().rev() {
        if within(sample) {
            settled = Some(sample.time);
        } else {
            break;
        }
    }
    settled
}

fn max_abs(samples: &[Sample], value: impl Fn(&Sample) -> f64) -> f64 {
    samples.iter().map(|s| value(s).abs()).fold(0.0, f64::max)
}

fn named_state(state: &State) -> std::collections::BTreeMap<&'static str, f64> {
    STATE_NAMES.iter().enumerate().map(|(i, name)| (*name, state[i])).collect()
}

/// Runs one closed loop.
pub fn run(run: &Run) -> Result<RunResult, SimulationError> {
    let simulation = &run.simulation;
    let (samples, lyapunov, velocity, position, controller, pitch_limit) = match run.controller {
        ControllerSpec::Velocity { gains, alpha_m, target } => {
            let mut controller = VelocityController::new(simulation.params, gains, alpha_m, target, &run.initial)?;
            let samples = simulation.run(&mut controller, run.initial)?;
            let metrics = VelocityMetrics {
                speed_target: target.speed,
                heading_target: target.heading,
                speed_settling_time_s: settling_time(&samples, |s| (s.state[5] - target.speed).abs() <= SPEED_BAND),
                speed_band: SPEED_BAND,
                heading_settling_time_s: settling_time(&samples, |s| (s.state[2] - target.heading).abs() <= HEADING_BAND),
                heading_band: HEADING_BAND,
            };
            (samples, None, Some(metrics), None, "velocity", alpha_m)
        }
        ControllerSpec::Position { gains, alpha_max, rho_max } => {
            let mut controller = PositionController::new(simulation.params, gains, alpha_max)?;
            let samples = simulation.run(&mut controller, run.initial)?;
            let lyapunov: Vec<f64> = samples.iter().map(|s| controller.lyapunov(&s.state)).collect();
            let rho: Vec<f64> = samples.iter().map(|s| polar(&s.state).0).collect();
            let (peak_index, rho_peak) =
                rho.iter().copied().enumerate().fold((0, f64::NEG_INFINITY), |best, (i, r)| if r > best.1 { (i, r) } else { best });
            let PositionStatistics { updates, holds, reduced_k_v, saturated } = controller.statistics();
            let first = lyapunov[0];
            let last = lyapunov[lyapunov.len() - 1];
            let metrics = PositionMetrics {
                rho_initial: rho[0],
                rho_peak,
                rho_peak_time_s: samples[peak_index].time,
                rho_final: rho[rho.len() - 1],
                lyapunov_initial: first,
                lyapunov_final: last,
                lyapunov_ratio: last / first,
                k_sigma: gains.k_sigma,
                sigma: gains.sigma,
                rho_max,
                higher_level_updates: updates,
                higher_level_holds: holds,
                reduced_k_v,
                saturated,
            };
            (samples, Some(lyapunov), None, Some(metrics), "position", alpha_max)
        }
    };
    let last = samples[samples.len() - 1];
    let metrics = Metrics {
        name: run.name.clone(),
        controller,
        horizon_s: simulation.horizon,
        sample_period_s: samples.get(1).map_or(simulation.sample_period, |s| s.time - samples[0].time),
        final_state: named_state(&last.state),
        max_abs_alpha_rad: max_abs(&samples, |s| s.state[3]),
        max_abs_alpha_reference_rad: max_abs(&samples, |s| s.pitch_reference),
        pitch_limit_rad: pitch_limit,
        velocity,
        position,
    };
    Ok(RunResult { run: run.clone(), samples, lyapunov, metrics })
}

/// Runs every run of a scenario; the first failure stops it, naming the run.
pub fn run_scenario(scenario: &Scenario) -> Result<Vec<RunResult>, (String, SimulationError)> {
    scenario.runs.iter().map(|r| run(r).map_err(|e| (r.name.clone(), e))).collect()
}

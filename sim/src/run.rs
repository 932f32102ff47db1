//! Running a scenario: each run's closed loop behind its safety layer, and its
//! metrics (final state, max |α|, max |τ|, control effort, settling times, the
//! safety layer's counts, and for the position controller ρ and the Lyapunov
//! function (65)). Metrics are computed from every sample, whatever the
//! output rate.

use wip_control::cascade::{CascadeController, CascadeGains, CascadeTarget};
use wip_control::controller::SampledController;
use wip_control::lqr_velocity::{LqrVelocityController, LqrWeights};
use wip_control::parking::{ParkingController, ParkingGains, ParkingStatistics};
use wip_control::position::{PositionController, PositionGains, PositionStatistics};
use wip_control::safety::SafetyLayer;
use wip_control::velocity::{VelocityController, VelocityGains, VelocityTarget};
use wip_dynamics::{state, AnyModel, Real, State};

use crate::claim::{HEADING_BAND, SPEED_BAND};
use crate::controller::ControllerSpec;
use crate::metrics::{
    named_state, Approach, ControllerMetrics, EstimationErrors, Extremes, ImperfectionSettings,
    Metrics, ParkingMetrics, PositionMetrics, SafetySettings, Settling, VelocityMetrics,
};
use crate::precision::{Precision, SinglePrecision};
use crate::scenario::{Run, Scenario};
use crate::simulate::{Sample, SimulationError, Trajectory};
use crate::trace::Traces;

/// A run that completed (to the horizon, or to a fault of the safety layer),
/// with its kept samples and metrics.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// The run.
    pub run: Run,
    /// The samples kept at the output rate, and the last one.
    pub samples: Vec<Sample>,
    /// The Lyapunov function (65) at each kept sample (position runs only).
    pub lyapunov: Option<Vec<f64>>,
    /// The figure's curves, from every sample.
    pub traces: Traces,
    /// The metrics written to `summary.json`.
    pub metrics: Metrics,
}

/// One closed loop, `$closed_loop(run, controller, arguments…)`, on the
/// run's controller in the simulation's precision: the `f64:` controller, or
/// the `f32:` one (the same controller built in f32) behind
/// [`SinglePrecision`]. Only the chosen precision's expression is evaluated.
/// With `=> |computed| report`, the loop returns its safety layer last and
/// `report` is evaluated on the controller that computed (in f32 the f32
/// controller itself, not its wrapper), in place of the safety layer.
macro_rules! in_precision {
    (
        $precision:expr,
        $closed_loop:ident($run:expr, f64: $double:expr, f32: $single:expr $(, $argument:expr)*)
    ) => {
        match $precision {
            Precision::F64 => $closed_loop($run, $double $(, $argument)*)?,
            Precision::F32 => $closed_loop($run, SinglePrecision::new($single) $(, $argument)*)?,
        }
    };
    (
        $precision:expr,
        $closed_loop:ident($run:expr, f64: $double:expr, f32: $single:expr $(, $argument:expr)*)
            => |$computed:ident| $report:expr
    ) => {
        match $precision {
            Precision::F64 => {
                let (trajectory, lyapunov, safe) = $closed_loop($run, $double $(, $argument)*)?;
                let $computed = safe.controller();
                (trajectory, lyapunov, $report)
            }
            Precision::F32 => {
                let (trajectory, lyapunov, safe) =
                    $closed_loop($run, SinglePrecision::new($single) $(, $argument)*)?;
                let $computed = safe.controller().inner();
                (trajectory, lyapunov, $report)
            }
        }
    };
}

/// The closed loop of a position controller (the paper's or the parking
/// law) with ρ's approach metrics; `lyapunov` is its Lyapunov function, traced
/// and returned at every kept sample. Returns the safety layer too, whose
/// controller holds the run's statistics.
fn position_loop<C: SampledController>(
    run: &Run,
    controller: C,
    lyapunov: impl Fn(&State) -> f64,
    o: &mut Observers<'_, impl FnMut(&Sample)>,
) -> Result<(Trajectory, Vec<f64>, SafetyLayer<C>), SimulationError> {
    let mut safe = SafetyLayer::new(controller, run.safety)?;
    let trajectory = run.simulation.run_until(
        &mut safe,
        run.initial,
        |s| {
            o.extremes.observe(s);
            o.approach.observe(s);
            (o.observe)(s);
            if o.with_traces {
                o.traces.observe(s, lyapunov(&s.state));
            }
        },
        o.stop,
    )?;
    let values = trajectory
        .samples
        .iter()
        .map(|s| lyapunov(&s.state))
        .collect();
    Ok((trajectory, values, safe))
}

/// The closed loop of a velocity controller (the paper's or the LQR
/// baseline) with its settling metrics.
fn velocity_loop<C: SampledController>(
    run: &Run,
    controller: C,
    target: VelocityTarget,
    o: &mut Observers<'_, impl FnMut(&Sample)>,
) -> Result<(Trajectory, VelocityMetrics), SimulationError> {
    let mut safe = SafetyLayer::new(controller, run.safety)?;
    let (mut speed, mut heading) = (Settling::default(), Settling::default());
    let trajectory = run.simulation.run_until(
        &mut safe,
        run.initial,
        |s| {
            o.extremes.observe(s);
            (o.observe)(s);
            if o.with_traces {
                o.traces.observe(s, f64::NAN);
            }
            speed.observe(
                s.time,
                (s.state[state::SPEED] - target.speed).abs() <= SPEED_BAND,
            );
            heading.observe(
                s.time,
                (s.state[state::YAW] - target.heading).abs() <= HEADING_BAND,
            );
        },
        o.stop,
    )?;
    let metrics = VelocityMetrics {
        speed_target: target.speed,
        heading_target: target.heading,
        speed_settling_time_s: speed.since,
        speed_band: SPEED_BAND,
        heading_settling_time_s: heading.since,
        heading_band: HEADING_BAND,
    };
    Ok((trajectory, metrics))
}

/// Runs one closed loop.
pub fn run(run: &Run) -> Result<RunResult, SimulationError> {
    run_observed(run, true, |_| {})
}

/// Runs one closed loop; `observe` sees every sample too. Without
/// `with_traces` the figure's traces stay empty (a study needs none).
pub fn run_observed(
    run: &Run,
    with_traces: bool,
    observe: impl FnMut(&Sample),
) -> Result<RunResult, SimulationError> {
    run_observed_until(run, with_traces, observe, &|| false)
}

/// What every closed loop of a run feeds from each sample: the caller's
/// observer (with the estimator's errors), the extremes, the figure's traces
/// and ρ's approach.
struct Observers<'a, O: FnMut(&Sample)> {
    observe: O,
    stop: &'a dyn Fn() -> bool,
    with_traces: bool,
    extremes: Extremes,
    traces: Traces,
    approach: Approach,
}

/// A closed loop's outcome: its trajectory, its Lyapunov function at the kept
/// samples (position laws), its own metrics and its pitch limit.
struct ClosedLoop {
    trajectory: Trajectory,
    lyapunov: Option<Vec<f64>>,
    of_controller: ControllerMetrics,
    pitch_limit: f64,
}

/// [`run_observed`], checking `stop` before every sample: when it returns
/// true the run ends with [`SimulationError::Interrupted`].
pub fn run_observed_until(
    run: &Run,
    with_traces: bool,
    mut observe: impl FnMut(&Sample),
    stop: &dyn Fn() -> bool,
) -> Result<RunResult, SimulationError> {
    let simulation = &run.simulation;
    let mut errors = EstimationErrors::default();
    let mut observers = Observers {
        observe: |sample: &Sample| {
            errors.add(sample);
            observe(sample);
        },
        stop,
        with_traces,
        extremes: Extremes::new(),
        traces: Traces::new(if with_traces { simulation.horizon } else { 0.0 }),
        approach: Approach::new(),
    };
    // The controllers are designed on the model the robot's designer has:
    // the robot's own, or `simulation.design` where it differs.
    let model = simulation.design_model()?;
    let closed = match run.controller {
        ControllerSpec::Velocity {
            gains,
            alpha_m,
            target,
        } => velocity_run(run, model, gains, alpha_m, target, &mut observers)?,
        ControllerSpec::Lqr {
            weights,
            pitch_limit,
            target,
        } => lqr_run(run, &model, weights, pitch_limit, target, &mut observers)?,
        ControllerSpec::Position {
            gains,
            alpha_max,
            rho_max,
        } => position_run(run, model, gains, alpha_max, rho_max, &mut observers)?,
        ControllerSpec::Parking { gains, alpha_max } => {
            parking_run(run, model, gains, alpha_max, &mut observers)?
        }
        ControllerSpec::Cascade { gains, target, .. } => {
            cascade_run(run, gains, target, &mut observers)?
        }
    };
    let Observers {
        extremes, traces, ..
    } = observers;
    let ClosedLoop {
        trajectory,
        lyapunov,
        of_controller,
        pitch_limit,
    } = closed;
    let samples = trajectory.samples;
    let last = samples[samples.len() - 1];
    let metrics = Metrics {
        name: run.name.clone(),
        controller: run.controller.kind(),
        horizon_s: simulation.horizon,
        end_time_s: last.time,
        sample_period_s: simulation.horizon / simulation.sample_count() as f64,
        output_rate_hz: simulation.sample_count() as f64
            / simulation.horizon
            / simulation.output_stride as f64,
        final_state: named_state(&last.state),
        max_abs_alpha_rad: extremes.max_abs_alpha,
        max_abs_alpha_reference_rad: extremes.max_abs_alpha_reference,
        pitch_limit_rad: pitch_limit,
        max_abs_torque_nm: extremes.max_abs_torque,
        control_effort: extremes.effort,
        saturated_samples: trajectory.safety.saturated_samples,
        faults: trajectory.safety.faults,
        overruns: trajectory.overruns,
        balance_offset_rad: trajectory.balance_offset,
        charge_drawn_c: simulation
            .imperfections
            .battery
            .map(|_| trajectory.charge_drawn),
        min_supply_v: simulation.imperfections.battery.map(|_| {
            samples
                .iter()
                .map(|s| s.supply)
                .fold(f64::INFINITY, f64::min)
        }),
        fault: trajectory.fault.map(|f| f.to_string()),
        safety: SafetySettings::of(&run.safety),
        imperfections: ImperfectionSettings::of(&simulation.imperfections),
        estimation: errors.metrics(simulation.estimator),
        of_controller,
    };
    Ok(RunResult {
        run: run.clone(),
        samples,
        lyapunov,
        traces,
        metrics,
    })
}

/// The paper's velocity controller of Section V.
fn velocity_run<O: FnMut(&Sample)>(
    run: &Run,
    model: AnyModel,
    gains: VelocityGains,
    alpha_m: f64,
    target: VelocityTarget,
    o: &mut Observers<'_, O>,
) -> Result<ClosedLoop, SimulationError> {
    let controller = VelocityController::with_model(model, gains, alpha_m, target, &run.initial)?;
    let (trajectory, metrics) = in_precision!(
        run.simulation.precision,
        velocity_loop(
            run,
            f64: controller,
            f32: VelocityController::with_model(
                model.cast::<f32>(),
                gains.cast(),
                alpha_m as f32,
                target.cast(),
                &run.initial.map(|value| value as f32),
            )?,
            target,
            o
        )
    );
    Ok(ClosedLoop {
        trajectory,
        lyapunov: None,
        of_controller: ControllerMetrics::Velocity { velocity: metrics },
        pitch_limit: alpha_m,
    })
}

/// The LQR baseline following a schedule of references, when there is one:
/// before each sample its target becomes the schedule's speed and heading.
struct Scheduled<T: Real> {
    inner: LqrVelocityController<T>,
    references: Option<&'static crate::references::References>,
}

impl<T: Real> SampledController<T> for Scheduled<T> {
    fn update(
        &mut self,
        time: f64,
        measurement: &State<T>,
        period: T,
    ) -> Result<wip_control::controller::ControlOutput<T>, wip_control::controller::ControlError>
    {
        if let Some(references) = self.references {
            let (speed, heading) = references.at(time);
            self.inner.set_target(VelocityTarget {
                speed: T::constant(speed),
                heading: T::constant(heading),
            })?;
        }
        self.inner.update(time, measurement, period)
    }
}

/// The LQR baseline.
fn lqr_run<O: FnMut(&Sample)>(
    run: &Run,
    model: &AnyModel,
    weights: LqrWeights,
    pitch_limit: f64,
    target: VelocityTarget,
    o: &mut Observers<'_, O>,
) -> Result<ClosedLoop, SimulationError> {
    let simulation = &run.simulation;
    // The design knows the wheels' torque limit: the safety layer's or the
    // motors', whichever is lower.
    let torque_limit = run.controller_torque_limit();
    let controller = LqrVelocityController::with_model(
        model,
        weights,
        target,
        pitch_limit,
        simulation.sample_period,
    )?
    .with_torque_limit(torque_limit)?;
    // In f32 the gain designed in f64 is applied in f32.
    let references = simulation.references;
    let (trajectory, metrics) = in_precision!(
        simulation.precision,
        velocity_loop(
            run,
            f64: Scheduled { inner: controller.clone(), references },
            f32: Scheduled { inner: controller.cast::<f32>(), references },
            target,
            o
        )
    );
    Ok(ClosedLoop {
        trajectory,
        lyapunov: None,
        of_controller: ControllerMetrics::Velocity { velocity: metrics },
        pitch_limit,
    })
}

/// The cascaded PID (`wip_control::cascade`).
fn cascade_run<O: FnMut(&Sample)>(
    run: &Run,
    gains: CascadeGains,
    target: VelocityTarget,
    o: &mut Observers<'_, O>,
) -> Result<ClosedLoop, SimulationError> {
    let simulation = &run.simulation;
    // Its output limit is the wheels' torque limit where that is lower (a
    // firmware limits its PWM to what the driver delivers), so that its
    // integrators stop where the motors do.
    let gains = CascadeGains {
        torque_limit: gains.torque_limit.min(run.controller_torque_limit()),
        ..gains
    };
    let cascade_target = CascadeTarget {
        speed: target.speed,
        heading: target.heading,
    };
    let controller = CascadeController::new(gains, cascade_target)?;
    let single = CascadeController::new(
        gains.cast::<f32>(),
        CascadeTarget {
            speed: target.speed as f32,
            heading: target.heading as f32,
        },
    )?;
    let (trajectory, metrics) = in_precision!(
        simulation.precision,
        velocity_loop(run, f64: controller, f32: single, target, o)
    );
    Ok(ClosedLoop {
        trajectory,
        lyapunov: None,
        of_controller: ControllerMetrics::Velocity { velocity: metrics },
        pitch_limit: gains.pitch_limit,
    })
}

/// The paper's position controller of Section VI.
fn position_run<O: FnMut(&Sample)>(
    run: &Run,
    model: AnyModel,
    gains: PositionGains,
    alpha_max: f64,
    rho_max: f64,
    o: &mut Observers<'_, O>,
) -> Result<ClosedLoop, SimulationError> {
    let controller = PositionController::with_model(model, gains, alpha_max)?;
    // V of (65) depends on the gains and the state only: it is evaluated in
    // f64 whatever the controller's precision.
    let potential = controller.clone();
    let (trajectory, lyapunov, statistics) = in_precision!(
        run.simulation.precision,
        position_loop(
            run,
            f64: controller,
            f32: PositionController::with_model(model.cast::<f32>(), gains.cast(), alpha_max as f32)?,
            |x| potential.lyapunov(x),
            o
        ) => |computed| computed.statistics()
    );
    let PositionStatistics {
        updates,
        holds,
        reduced_k_v,
        saturated,
        solver_cap_reached,
        max_solver_evaluations,
    } = statistics;
    let first = lyapunov[0];
    let last = lyapunov[lyapunov.len() - 1];
    let rho = o.approach.metrics();
    let metrics = PositionMetrics {
        rho_initial: rho.rho_initial,
        rho_peak: rho.rho_peak,
        rho_peak_time_s: rho.rho_peak_time_s,
        rho_final: rho.rho_final,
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
        solver_cap_reached,
        max_solver_evaluations,
    };
    Ok(ClosedLoop {
        trajectory,
        lyapunov: Some(lyapunov),
        of_controller: ControllerMetrics::Position {
            position: metrics,
            approach: rho,
        },
        pitch_limit: alpha_max,
    })
}

/// The parking law.
fn parking_run<O: FnMut(&Sample)>(
    run: &Run,
    model: AnyModel,
    gains: ParkingGains,
    alpha_max: f64,
    o: &mut Observers<'_, O>,
) -> Result<ClosedLoop, SimulationError> {
    let controller = ParkingController::with_model(model, gains, alpha_max)?;
    // W depends on the gains and the state only: it is evaluated in f64
    // whatever the controller's precision.
    let potential = controller.clone();
    let (trajectory, lyapunov, (statistics, offset)) = in_precision!(
        run.simulation.precision,
        position_loop(
            run,
            f64: controller,
            f32: ParkingController::with_model(model.cast::<f32>(), gains.cast(), alpha_max as f32)?,
            |x| potential.lyapunov(x),
            o
        ) => |computed| (computed.statistics(), computed.acceleration_offset().to_f64())
    );
    let ParkingStatistics {
        updates,
        saturated,
        offset_at_bound,
        solver_cap_reached,
        max_solver_evaluations,
    } = statistics;
    let parking = ParkingMetrics {
        lyapunov_initial: lyapunov[0],
        lyapunov_final: lyapunov[lyapunov.len() - 1],
        acceleration_offset_final: offset,
        updates,
        saturated,
        offset_at_bound,
        solver_cap_reached,
        max_solver_evaluations,
    };
    Ok(ClosedLoop {
        trajectory,
        lyapunov: Some(lyapunov),
        of_controller: ControllerMetrics::Parking {
            approach: o.approach.metrics(),
            parking,
        },
        pitch_limit: alpha_max,
    })
}

/// Runs every run of a scenario; the first failure stops it, naming the run.
pub fn run_scenario(scenario: &Scenario) -> Result<Vec<RunResult>, (String, SimulationError)> {
    run_scenario_until(scenario, &|| false)
}

/// [`run_scenario`], checking `stop` before every sample of every run.
pub fn run_scenario_until(
    scenario: &Scenario,
    stop: &dyn Fn() -> bool,
) -> Result<Vec<RunResult>, (String, SimulationError)> {
    scenario
        .runs
        .iter()
        .map(|r| run_observed_until(r, true, |_| {}, stop).map_err(|e| (r.name.clone(), e)))
        .collect()
}

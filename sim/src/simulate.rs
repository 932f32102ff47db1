//! The closed-loop simulator: the full 7-state model (`state_derivative` of
//! `wip-dynamics`) under a [`SampledController`] sampled at a fixed period with
//! zero-order hold, integrated by fixed-step RK4 or adaptive Dormand–Prince.

use core::fmt;

use wip_dynamics::{state_derivative, Params, State, Torques};

use crate::controller::{ControlError, SampledController};
use crate::integrate::{rk4, DormandPrince, IntegrateError};

/// How the model is integrated between two samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Integrator {
    /// Classical RK4 with steps of at most `step` s (each sample period is cut
    /// into equal steps no longer than it).
    Rk4 {
        /// The largest step, s.
        step: f64,
    },
    /// Adaptive Dormand–Prince 5(4), restarted at every sample (the held
    /// torque is discontinuous there).
    DormandPrince(DormandPrince),
}

/// The settings of one closed-loop simulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Simulation {
    /// The robot.
    pub params: Params,
    /// The controller's sample period, s.
    pub sample_period: f64,
    /// The simulated time, s.
    pub horizon: f64,
    /// The integrator.
    pub integrator: Integrator,
}

/// The closed loop at one sample instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub time: f64,
    /// The state x = [x_o, y_o, θ, α, α̇, v, θ̇].
    pub state: State,
    /// The torques held from this instant to the next, N m.
    pub torques: Torques,
    /// The pitch reference α_r, rad.
    pub pitch_reference: f64,
}

/// A simulation that could not complete.
#[derive(Clone, Debug, PartialEq)]
pub enum SimulationError {
    /// A simulation setting outside its accepted range.
    InvalidSetting {
        /// Which setting.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The accepted range, in words.
        accepted: &'static str,
    },
    /// The controller refused the state or its settings.
    Control(ControlError),
    /// The state stopped being finite, or the body fell (|α| ≥ π/2).
    Diverged {
        /// The time, s.
        time: f64,
        /// The last state, [x_o, y_o, θ, α, α̇, v, θ̇].
        state: State,
        /// What happened, in words.
        reason: String,
    },
}

impl fmt::Display for SimulationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimulationError::InvalidSetting { name, value, accepted } => {
                write!(f, "invalid simulation setting `{name}` = {value}: accepted values are {accepted}")
            }
            SimulationError::Control(error) => write!(f, "{error}"),
            SimulationError::Diverged { time, state, reason } => write!(
                f,
                "the run diverged at t = {time} s ({reason}); state [x_o, y_o, θ, α, α̇, v, θ̇] = {:?}",
                state.as_slice()
            ),
        }
    }
}

impl std::error::Error for SimulationError {}

impl From<ControlError> for SimulationError {
    fn from(error: ControlError) -> SimulationError {
        SimulationError::Control(error)
    }
}

impl Simulation {
    /// Checks the settings; the error names the first invalid one.
    pub fn validate(&self) -> Result<(), SimulationError> {
        self.params
            .validate()
            .map_err(|e| SimulationError::InvalidSetting { name: e.field, value: e.value, accepted: e.accepted })?;
        if !(self.sample_period.is_finite() && self.sample_period > 0.0 && self.sample_period <= 1.0) {
            return Err(SimulationError::InvalidSetting {
                name: "sample_period",
                value: self.sample_period,
                accepted: "in (0, 1] s",
            });
        }
        if !(self.horizon.is_finite() && self.horizon > 0.0 && self.horizon <= 1e5) {
            return Err(SimulationError::InvalidSetting { name: "horizon", value: self.horizon, accepted: "in (0, 1e5] s" });
        }
        match self.integrator {
            Integrator::Rk4 { step } if !(step.is_finite() && step > 0.0) => {
                Err(SimulationError::InvalidSetting { name: "step", value: step, accepted: "finite and > 0 s" })
            }
            Integrator::DormandPrince(dp) => dp.validate::<7>().map_err(|error| integration_error(error, &State::zeros())),
            Integrator::Rk4 { .. } => Ok(()),
        }
    }

    /// Runs the closed loop from `initial` over the horizon and returns one
    /// [`Sample`] per sample instant plus the final state at the horizon.
    pub fn run(&self, controller: &mut impl SampledController, initial: State) -> Result<Vec<Sample>, SimulationError> {
        self.validate()?;
        if let Some(bad) = initial.iter().position(|v| !v.is_finite()) {
            return Err(SimulationError::InvalidSetting { name: STATE_NAMES[bad], value: initial[bad], accepted: "finite" });
        }
        if !(initial[3].abs() < core::f64::consts::FRAC_PI_2) {
            return Err(SimulationError::InvalidSetting { name: "alpha", value: initial[3], accepted: "|α(t₀)| < π/2 rad" });
        }
        let samples_count = (self.horizon / self.sample_period).round().max(1.0) as usize;
        let period = self.horizon / samples_count as f64;
        let mut samples = Vec::with_capacity(samples_count + 1);
        let mut state = initial;
        for index in 0..samples_count {
            let time = index as f64 * period;
            let output = controller.update(time, &state, period)?;
            samples.push(Sample { time, state, torques: output.torques, pitch_reference: output.pitch_reference });
            state = self.hold(&state, &output.torques, time, period)?;
            if !(state[3].abs() < core::f64::consts::FRAC_PI_2) {
                return Err(SimulationError::Diverged {
                    time: time + period,
                    state,
                    reason: "the body fell: |α| reached π/2".to_string(),
                });
            }
        }
        let last = samples.last().map_or((Torques::zeros(), 0.0), |s| (s.torques, s.pitch_reference));
        samples.push(Sample { time: self.horizon, state, torques: last.0, pitch_reference: last.1 });
        Ok(samples)
    }

    /// Integrates the model over one sample period with the torques held.
    fn hold(&self, state: &State, torques: &Torques, time: f64, period: f64) -> Result<State, SimulationError> {
        let params = self.params;
        let held = *torques;
        let mut rhs = move |_: f64, x: &State| state_derivative(&params, x, &held);
        let result = match self.integrator {
            Integrator::Rk4 { step } => {
                let steps = (period / step).ceil().max(1.0);
                rk4(&mut rhs, time, *state, time + period, period / steps)
            }
            Integrator::DormandPrince(dp) => dp.integrate(&mut rhs, time, *state, time + period).map(|(x, _)| x),
        };
        result.map_err(|error| integration_error(error, state))
    }
}

/// The simulation error for an integrator's error; `state` is the state at the
/// start of the interval, reported when the integrator gives none.
fn integration_error(error: IntegrateError<7>, state: &State) -> SimulationError {
    match error {
        IntegrateError::InvalidSetting { name, value, accepted } => SimulationError::InvalidSetting { name, value, accepted },
        IntegrateError::Diverged { time, state } => {
            SimulationError::Diverged { time, state, reason: "the state stopped being finite".to_string() }
        }
        IntegrateError::StepTooSmall { time, step } => {
            SimulationError::Diverged { time, state: *state, reason: format!("the adaptive step fell to {step:e} s") }
        }
    }
}

/// The names of the state's components, in order.
pub const STATE_NAMES: [&str; 7] = ["x_o", "y_o", "theta", "alpha", "alpha_dot", "v", "theta_dot"];

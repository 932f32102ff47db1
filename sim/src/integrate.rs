//! Integrators for ẋ = F(t, x): fixed-step classical Runge–Kutta (RK4) and the
//! adaptive embedded Dormand–Prince 5(4) pair with first-same-as-last reuse.
//!
//! Both take the right-hand side as a closure and the state explicitly, so they
//! are independent of the model and of any controller (which a simulator holds
//! constant over a sample, zero-order hold, by closing over its output).

use core::fmt;
use wip_dynamics::InvalidValue;

use nalgebra::SVector;

/// An integration that could not continue.
#[derive(Clone, Debug, PartialEq)]
pub enum IntegrateError<const N: usize> {
    /// A tolerance or step setting outside its accepted range.
    InvalidSetting(InvalidValue),
    /// The state stopped being finite.
    Diverged {
        /// The time at which it happened, s.
        time: f64,
        /// The last finite state.
        state: SVector<f64, N>,
    },
    /// The adaptive step fell below its minimum: the problem is too stiff or singular.
    StepTooSmall {
        /// The time, s.
        time: f64,
        /// The step that was rejected, s.
        step: f64,
    },
}

impl<const N: usize> IntegrateError<N> {
    /// The same error with its last state mapped by `f` (a part of a larger
    /// state integrated together).
    pub fn map_state<const M: usize>(
        self,
        f: impl FnOnce(SVector<f64, N>) -> SVector<f64, M>,
    ) -> IntegrateError<M> {
        match self {
            IntegrateError::InvalidSetting(setting) => IntegrateError::InvalidSetting(setting),
            IntegrateError::Diverged { time, state } => IntegrateError::Diverged {
                time,
                state: f(state),
            },
            IntegrateError::StepTooSmall { time, step } => {
                IntegrateError::StepTooSmall { time, step }
            }
        }
    }
}

impl<const N: usize> fmt::Display for IntegrateError<N> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IntegrateError::InvalidSetting(InvalidValue {
                name,
                value,
                accepted,
            }) => {
                write!(
                    f,
                    "invalid integrator setting `{name}` = {value:?}: accepted values are {accepted}"
                )
            }
            IntegrateError::Diverged { time, state } => {
                write!(
                    f,
                    "the state diverged at t = {time} s; last finite state {:?}",
                    state.as_slice()
                )
            }
            IntegrateError::StepTooSmall { time, step } => {
                write!(f, "the adaptive step fell to {step:e} s at t = {time} s")
            }
        }
    }
}

impl<const N: usize> std::error::Error for IntegrateError<N> {}

fn all_finite<const N: usize>(x: &SVector<f64, N>) -> bool {
    x.iter().all(|v| v.is_finite())
}

/// One classical Runge–Kutta step of size `step` from (t, x).
pub fn rk4_step<const N: usize>(
    rhs: &mut impl FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    time: f64,
    state: &SVector<f64, N>,
    step: f64,
) -> SVector<f64, N> {
    let k1 = rhs(time, state);
    let k2 = rhs(time + step / 2.0, &(state + k1 * (step / 2.0)));
    let k3 = rhs(time + step / 2.0, &(state + k2 * (step / 2.0)));
    let k4 = rhs(time + step, &(state + k3 * step));
    state + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (step / 6.0)
}

/// Integrates from `start` to `end` with fixed RK4 steps of at most `step`
/// (the last one shortened to land on `end`).
pub fn rk4<const N: usize>(
    rhs: &mut impl FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    start: f64,
    state: SVector<f64, N>,
    end: f64,
    step: f64,
) -> Result<SVector<f64, N>, IntegrateError<N>> {
    if !(step.is_finite() && step > 0.0) {
        return Err(IntegrateError::InvalidSetting(InvalidValue {
            name: "step",
            value: step,
            accepted: "finite and > 0 s",
        }));
    }
    let mut time = start;
    let mut x = state;
    while time < end {
        let h = step.min(end - time);
        let next = rk4_step(rhs, time, &x, h);
        if !all_finite(&next) {
            return Err(IntegrateError::Diverged { time, state: x });
        }
        x = next;
        time = if end - time <= step { end } else { time + h };
    }
    Ok(x)
}

/// The adaptive Dormand–Prince 5(4) integrator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DormandPrince {
    /// Relative tolerance per component.
    pub relative_tolerance: f64,
    /// Absolute tolerance per component.
    pub absolute_tolerance: f64,
    /// The largest step, s.
    pub max_step: f64,
    /// The smallest step before giving up, s.
    pub min_step: f64,
}

/// Counts of an adaptive integration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Statistics {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}

// The Dormand–Prince tableau.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A2: [f64; 1] = [1.0 / 5.0];
const A3: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
const A4: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
const A5: [f64; 4] = [
    19372.0 / 6561.0,
    -25360.0 / 2187.0,
    64448.0 / 6561.0,
    -212.0 / 729.0,
];
const A6: [f64; 5] = [
    9017.0 / 3168.0,
    -355.0 / 33.0,
    46732.0 / 5247.0,
    49.0 / 176.0,
    -5103.0 / 18656.0,
];
/// The fifth-order weights (also the seventh stage's coefficients).
const B: [f64; 6] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
];
/// The fifth-order weights minus the fourth-order ones (the error estimate).
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

impl DormandPrince {
    /// The integrator with both tolerances equal.
    pub fn with_tolerance(tolerance: f64) -> DormandPrince {
        DormandPrince {
            relative_tolerance: tolerance,
            absolute_tolerance: tolerance,
            max_step: 0.1,
            min_step: 1e-12,
        }
    }

    /// Checks the settings; the error names the first invalid one.
    pub fn validate<const N: usize>(&self) -> Result<(), IntegrateError<N>> {
        for (name, value) in [
            ("relative_tolerance", self.relative_tolerance),
            ("absolute_tolerance", self.absolute_tolerance),
        ] {
            if !(value.is_finite() && value > 0.0 && value < 1.0) {
                return Err(IntegrateError::InvalidSetting(InvalidValue {
                    name,
                    value,
                    accepted: "in (0, 1)",
                }));
            }
        }
        if !(self.max_step.is_finite() && self.max_step > 0.0) {
            return Err(IntegrateError::InvalidSetting(InvalidValue {
                name: "max_step",
                value: self.max_step,
                accepted: "finite and > 0 s",
            }));
        }
        if !(self.min_step.is_finite() && self.min_step > 0.0 && self.min_step <= self.max_step) {
            return Err(IntegrateError::InvalidSetting(InvalidValue {
                name: "min_step",
                value: self.min_step,
                accepted: "finite, > 0 s and <= max_step",
            }));
        }
        Ok(())
    }

    /// Integrates from `start` to `end`, landing on `end` exactly.
    pub fn integrate<const N: usize>(
        &self,
        rhs: &mut impl FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
        start: f64,
        state: SVector<f64, N>,
        end: f64,
    ) -> Result<(SVector<f64, N>, Statistics), IntegrateError<N>> {
        self.validate()?;
        let mut stats = Statistics::default();
        let mut time = start;
        let mut x = state;
        if end <= start {
            return Ok((x, stats));
        }
        let mut k1 = rhs(time, &x);
        stats.evaluations += 1;
        let mut step = self.max_step.min(end - start).min(0.01);
        while time < end {
            let h = step.min(end - time);
            let k2 = rhs(time + C[1] * h, &(x + k1 * (h * A2[0])));
            let k3 = rhs(time + C[2] * h, &(x + (k1 * A3[0] + k2 * A3[1]) * h));
            let k4 = rhs(
                time + C[3] * h,
                &(x + (k1 * A4[0] + k2 * A4[1] + k3 * A4[2]) * h),
            );
            let k5 = rhs(
                time + C[4] * h,
                &(x + (k1 * A5[0] + k2 * A5[1] + k3 * A5[2] + k4 * A5[3]) * h),
            );
            let k6 = rhs(
                time + C[5] * h,
                &(x + (k1 * A6[0] + k2 * A6[1] + k3 * A6[2] + k4 * A6[3] + k5 * A6[4]) * h),
            );
            let next = x + (k1 * B[0] + k3 * B[2] + k4 * B[3] + k5 * B[4] + k6 * B[5]) * h;
            let k7 = rhs(time + h, &next);
            stats.evaluations += 6;
            let error_vector =
                (k1 * E[0] + k3 * E[2] + k4 * E[3] + k5 * E[4] + k6 * E[5] + k7 * E[6]) * h;
            let mut sum = 0.0;
            for i in 0..N {
                let scale = self.absolute_tolerance
                    + self.relative_tolerance * x[i].abs().max(next[i].abs());
                sum += (error_vector[i] / scale).powi(2);
            }
            let error = (sum / N as f64).sqrt();
            if !error.is_finite() || !all_finite(&next) {
                if h <= self.min_step {
                    return Err(IntegrateError::Diverged { time, state: x });
                }
                stats.rejected += 1;
                step = h * 0.2;
                continue;
            }
            let factor = if error == 0.0 {
                5.0
            } else {
                (0.9 * error.powf(-0.2)).clamp(0.2, 5.0)
            };
            if error <= 1.0 {
                time = if end - time <= h { end } else { time + h };
                x = next;
                k1 = k7;
                stats.accepted += 1;
                step = (h * factor).min(self.max_step);
            } else {
                stats.rejected += 1;
                step = h * factor.min(1.0);
                if step < self.min_step {
                    return Err(IntegrateError::StepTooSmall { time, step });
                }
            }
        }
        Ok((x, stats))
    }
}

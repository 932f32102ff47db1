//! What every controller of this crate shares: the sampled-controller trait,
//! its output, its errors, and the checks of settings and measurements.

use core::fmt;
use wip_dynamics::InvalidValue;

use wip_dynamics::{state, ParamError, Real, State, Torques};

/// The names of the state's components, in order: x = [x_o, y_o, θ, α, α̇, v, θ̇]
/// (the generated crate's, from the derivation's state).
pub use wip_dynamics::STATE_NAMES;

/// What a controller returns at a sample instant: the torques to hold until
/// the next sample (zero-order hold) and, for the plots, the pitch reference
/// α_r it is tracking.
///
/// `T` is the controller's float type (f64, or f32 on a microcontroller
/// whose FPU is single precision only).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlOutput<T: Real = f64> {
    /// (τ_r, τ_l), N m.
    pub torques: Torques<T>,
    /// The reference pitch α_r that the lower level tracks, rad.
    pub pitch_reference: T,
}

/// A controller sampled at a fixed period. A robot (or the simulator) calls
/// [`SampledController::update`] once per sample with the measured state and
/// holds the torques until the next call. Every implementation here does a
/// bounded amount of work per call and never allocates. `T` is the float
/// type the controller computes in; the time is an f64 timestamp, used only
/// to name the instant of an error.
pub trait SampledController<T: Real = f64> {
    /// The control at `time` (s) for `measurement`, the seven states
    /// [x_o, y_o, θ, α, α̇, v, θ̇] as the robot estimates them; `period` (s) is
    /// the time until the next sample, over which any internal state advances.
    fn update(
        &mut self,
        time: f64,
        measurement: &State<T>,
        period: T,
    ) -> Result<ControlOutput<T>, ControlError>;
}

/// A setting, a measurement or a result that a controller cannot work with.
#[derive(Clone, Debug, PartialEq)]
pub enum ControlError {
    /// A gain, limit, set-point or period outside its accepted range.
    InvalidSetting(InvalidValue),
    /// A component of the measurement is not finite.
    NonFiniteMeasurement {
        /// The time, s.
        time: f64,
        /// Which component (a name of [`STATE_NAMES`]).
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The pitch left the range the controller is defined on.
    PitchOutOfRange {
        /// The time, s.
        time: f64,
        /// The pitch α, rad.
        pitch: f64,
        /// The accepted range, in words.
        accepted: &'static str,
    },
    /// The inverse feedback map gave non-finite torques.
    NonFiniteTorques {
        /// The time, s.
        time: f64,
    },
    /// The LQR design failed (the weights or the model admit no stabilizing gain).
    Lqr(crate::lqr::LqrError),
}

impl fmt::Display for ControlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ControlError::InvalidSetting(InvalidValue {
                name,
                value,
                accepted,
            }) => {
                write!(
                    f,
                    "invalid controller setting `{name}` = {value:?}: accepted values are {accepted}"
                )
            }
            ControlError::NonFiniteMeasurement { time, name, value } => {
                write!(
                    f,
                    "the measured `{name}` = {value:?} at t = {time} s is not finite"
                )
            }
            ControlError::PitchOutOfRange {
                time,
                pitch,
                accepted,
            } => {
                write!(f, "the pitch α = {pitch} rad at t = {time} s is outside the accepted range {accepted}")
            }
            ControlError::NonFiniteTorques { time } => {
                write!(
                    f,
                    "the inverse feedback map gave non-finite torques at t = {time} s"
                )
            }
            ControlError::Lqr(e) => write!(f, "the LQR design failed: {e}"),
        }
    }
}

impl core::error::Error for ControlError {}

impl From<ParamError> for ControlError {
    fn from(e: ParamError) -> ControlError {
        ControlError::InvalidSetting(e)
    }
}

/// Checks a measurement: every component finite and the pitch in the range
/// every controller here is defined on, (−π/2, π/2).
pub fn check_measurement<T: Real>(time: f64, measurement: &State<T>) -> Result<(), ControlError> {
    for (name, value) in STATE_NAMES.iter().zip(measurement.iter()) {
        if !value.is_finite() {
            return Err(ControlError::NonFiniteMeasurement {
                time,
                name,
                value: value.to_f64(),
            });
        }
    }
    let pitch = measurement[state::PITCH].to_f64();
    if pitch.abs() < core::f64::consts::FRAC_PI_2 {
        Ok(())
    } else {
        Err(ControlError::PitchOutOfRange {
            time,
            pitch,
            accepted: "(−π/2, π/2) rad",
        })
    }
}

/// Checks a sample period: finite and > 0 s.
pub(crate) fn check_period<T: Real>(period: T) -> Result<(), ControlError> {
    let period = period.to_f64();
    if period.is_finite() && period > 0.0 {
        Ok(())
    } else {
        Err(ControlError::InvalidSetting(InvalidValue {
            name: "period",
            value: period,
            accepted: "finite and > 0 s",
        }))
    }
}

/// The largest gain or setting a controller accepts, in SI units: no loop a
/// robot runs needs more (Table I's largest gain is k_a = 1000 1/s²), and
/// beyond it the products of a control law lose the precision of f32 and
/// reach its overflow within a few multiplications (k_r = 10³⁰⁰ gives
/// infinite torques).
pub const MAX_SETTING: f64 = 1e9;

/// Checks that `value` is finite, strictly positive and at most
/// [`MAX_SETTING`].
pub(crate) fn positive<T: Real>(name: &'static str, value: T) -> Result<(), ControlError> {
    let value = value.to_f64();
    if value.is_finite() && value > 0.0 && value <= MAX_SETTING {
        Ok(())
    } else {
        Err(ControlError::InvalidSetting(InvalidValue {
            name,
            value,
            accepted: "finite, > 0 and at most 1e9",
        }))
    }
}

/// Checks that `value` is finite, not negative and at most [`MAX_SETTING`].
pub(crate) fn non_negative<T: Real>(name: &'static str, value: T) -> Result<(), ControlError> {
    let value = value.to_f64();
    if value.is_finite() && (0.0..=MAX_SETTING).contains(&value) {
        Ok(())
    } else {
        Err(ControlError::InvalidSetting(InvalidValue {
            name,
            value,
            accepted: "finite, >= 0 and at most 1e9",
        }))
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite<T: Real>(name: &'static str, value: T) -> Result<(), ControlError> {
    let value = value.to_f64();
    if value.is_finite() {
        Ok(())
    } else {
        Err(ControlError::InvalidSetting(InvalidValue {
            name,
            value,
            accepted: "finite",
        }))
    }
}

/// Checks that a pitch limit lies in (0, π/2).
pub(crate) fn pitch_limit<T: Real>(name: &'static str, value: T) -> Result<(), ControlError> {
    let value = value.to_f64();
    if value.is_finite() && value > 0.0 && value < core::f64::consts::FRAC_PI_2 {
        Ok(())
    } else {
        Err(ControlError::InvalidSetting(InvalidValue {
            name,
            value,
            accepted: "in (0, π/2) rad",
        }))
    }
}

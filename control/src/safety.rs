//! The safety layer every controller runs behind on a robot: it checks each
//! measurement, trips on excessive tilt, saturates the torques per wheel, and
//! counts what it did. A trip latches: the motors stay off (zero torque) until
//! [`SafetyLayer::reset`].

use core::f64::consts::FRAC_PI_2;
use core::fmt;
use wip_dynamics::InvalidValue;

use wip_dynamics::{state, Real, State, Torques};

use crate::controller::{check_measurement, ControlError, SampledController};
use crate::estimator::EstimateError;

/// The limits of the safety layer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SafetyLimits {
    /// τ_max: the largest |τ| per wheel, N m, in (0, ∞]; ∞ turns saturation off.
    pub torque_limit: f64,
    /// The tilt trip: |α| above this, rad, in (0, π/2], latches a fault. At
    /// π/2 the trip never fires before the body has fallen.
    pub tilt_limit: f64,
}

impl SafetyLimits {
    /// No saturation and no tilt trip short of a fall: the paper's setting.
    pub const OFF: SafetyLimits = SafetyLimits {
        torque_limit: f64::INFINITY,
        tilt_limit: FRAC_PI_2,
    };

    /// Checks both limits; the error names the first invalid one.
    pub fn validate(&self) -> Result<(), ControlError> {
        if !(self.torque_limit > 0.0) {
            return Err(ControlError::InvalidSetting(InvalidValue {
                name: "torque_limit",
                value: self.torque_limit,
                accepted: "> 0 N m (inf for no limit)",
            }));
        }
        if !(self.tilt_limit > 0.0 && self.tilt_limit <= FRAC_PI_2) {
            return Err(ControlError::InvalidSetting(InvalidValue {
                name: "tilt_limit",
                value: self.tilt_limit,
                accepted: "in (0, π/2] rad",
            }));
        }
        Ok(())
    }
}

impl Default for SafetyLimits {
    fn default() -> SafetyLimits {
        SafetyLimits::OFF
    }
}

/// Why the safety layer cut the motors.
#[derive(Clone, Debug, PartialEq)]
pub enum Fault {
    /// The measured |α| exceeded the tilt limit.
    Tilt {
        /// The time, s.
        time: f64,
        /// The measured pitch, rad.
        pitch: f64,
        /// The limit, rad.
        limit: f64,
    },
    /// The measurement or the controller failed (a non-finite measurement, a
    /// pitch outside the controller's range, non-finite torques).
    Controller(ControlError),
    /// The state estimator failed (a non-finite innovation, a singular
    /// innovation covariance, a non-finite estimate).
    Estimator {
        /// The time, s.
        time: f64,
        /// What failed.
        error: EstimateError,
    },
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Fault::Tilt { time, pitch, limit } => {
                write!(
                    f,
                    "tilt trip at t = {time} s: |α| = {} rad exceeds the limit {limit} rad",
                    pitch.abs()
                )
            }
            Fault::Controller(error) => write!(f, "controller fault: {error}"),
            Fault::Estimator { time, error } => {
                write!(f, "estimator fault at t = {time} s: {error}")
            }
        }
    }
}

impl core::error::Error for Fault {}

/// What the safety layer has done since it was built.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SafetyCounts {
    /// Calls of [`SafetyLayer::update`].
    pub samples: u64,
    /// Samples at which at least one wheel's torque was saturated.
    pub saturated_samples: u64,
    /// Faults latched (each reset re-arms the layer; a new fault counts again).
    pub faults: u64,
    /// Samples answered with zero torque because a fault was latched.
    pub faulted_samples: u64,
}

/// The output of one safety-layer update, in the controller's float type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SafeOutput<T: Real = f64> {
    /// The torques to apply, N m: finite, within ±τ_max, zero when faulted.
    pub torques: Torques<T>,
    /// The pitch reference α_r of the controller, rad (0 when faulted).
    pub pitch_reference: T,
    /// Whether a torque was saturated at this sample.
    pub saturated: bool,
    /// Whether a fault is latched (the torques are zero).
    pub faulted: bool,
}

/// A controller behind the safety layer; `T` is the controller's float type
/// (the limits are given in f64 and rounded once to `T`).
#[derive(Clone, Debug, PartialEq)]
pub struct SafetyLayer<C, T: Real = f64> {
    controller: C,
    limits: SafetyLimits,
    torque_limit: T,
    tilt_limit: T,
    fault: Option<Fault>,
    counts: SafetyCounts,
}

impl<T: Real, C: SampledController<T>> SafetyLayer<C, T> {
    /// The controller behind `limits`.
    pub fn new(controller: C, limits: SafetyLimits) -> Result<SafetyLayer<C, T>, ControlError> {
        limits.validate()?;
        Ok(SafetyLayer {
            controller,
            limits,
            torque_limit: T::constant(limits.torque_limit),
            tilt_limit: T::constant(limits.tilt_limit),
            fault: None,
            counts: SafetyCounts::default(),
        })
    }

    /// One sample: the torques for `measurement` (the seven states as the
    /// robot estimates them) at `time`, s; `period` is the time to the next
    /// sample, s. Never fails and never returns non-finite torques: a bad
    /// measurement, a tilt beyond the limit or a controller error latches a
    /// fault and the answer is zero torque until [`SafetyLayer::reset`].
    pub fn update(&mut self, time: f64, measurement: &State<T>, period: T) -> SafeOutput<T> {
        self.counts.samples += 1;
        if self.fault.is_none() {
            match self.checked_update(time, measurement, period) {
                Ok(output) => return output,
                Err(fault) => self.latch(fault),
            }
        }
        self.faulted_output()
    }

    /// Latches `fault` and counts it.
    fn latch(&mut self, fault: Fault) {
        self.fault = Some(fault);
        self.counts.faults += 1;
    }

    /// The answer while a fault is latched: zero torque, counted.
    fn faulted_output(&mut self) -> SafeOutput<T> {
        self.counts.faulted_samples += 1;
        SafeOutput {
            torques: Torques::zeros(),
            pitch_reference: T::zero(),
            saturated: false,
            faulted: true,
        }
    }

    /// One sample behind an estimator: `estimate` is what the estimator made of
    /// the sensors; an estimator's error latches [`Fault::Estimator`] and the
    /// answer is zero torque, as for any other fault.
    pub fn update_estimated(
        &mut self,
        time: f64,
        estimate: Result<State<T>, EstimateError>,
        period: T,
    ) -> SafeOutput<T> {
        match estimate {
            Ok(measurement) => self.update(time, &measurement, period),
            Err(error) => {
                self.counts.samples += 1;
                if self.fault.is_none() {
                    self.latch(Fault::Estimator { time, error });
                }
                self.faulted_output()
            }
        }
    }

    fn checked_update(
        &mut self,
        time: f64,
        measurement: &State<T>,
        period: T,
    ) -> Result<SafeOutput<T>, Fault> {
        check_measurement(time, measurement).map_err(Fault::Controller)?;
        let pitch = measurement[state::PITCH];
        if pitch.abs() > self.tilt_limit {
            return Err(Fault::Tilt {
                time,
                pitch: pitch.to_f64(),
                limit: self.limits.tilt_limit,
            });
        }
        let output = self
            .controller
            .update(time, measurement, period)
            .map_err(Fault::Controller)?;
        if !output.torques.iter().all(|t| t.is_finite()) {
            return Err(Fault::Controller(ControlError::NonFiniteTorques { time }));
        }
        let limit = self.torque_limit;
        let torques = output.torques.map(|t| t.clamp(-limit, limit));
        let saturated = torques != output.torques;
        if saturated {
            self.counts.saturated_samples += 1;
        }
        Ok(SafeOutput {
            torques,
            pitch_reference: output.pitch_reference,
            saturated,
            faulted: false,
        })
    }

    /// The latched fault, if any.
    #[must_use]
    pub fn fault(&self) -> Option<&Fault> {
        self.fault.as_ref()
    }

    /// Clears a latched fault, so the next update runs the controller again.
    /// The counts are kept.
    pub fn reset(&mut self) {
        self.fault = None;
    }

    /// What the layer has done so far.
    #[must_use]
    pub fn counts(&self) -> SafetyCounts {
        self.counts
    }

    /// The limits.
    #[must_use]
    pub fn limits(&self) -> SafetyLimits {
        self.limits
    }

    /// The controller behind the layer.
    #[must_use]
    pub fn controller(&self) -> &C {
        &self.controller
    }

    /// The controller behind the layer, mutably (to re-target it).
    pub fn controller_mut(&mut self) -> &mut C {
        &mut self.controller
    }
}

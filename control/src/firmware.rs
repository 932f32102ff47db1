//! What a robot's firmware runs at each sample, in one value: the estimator
//! on the sensors, the controller on its estimate, and the safety layer
//! around the controller. [`Firmware::update`] takes one reading of the IMU
//! and the encoders and answers the wheel torques; the simulator's closed
//! loop does the same steps in the same order, so that a firmware built on
//! this type (the C library `wip export` writes) reproduces the simulator's
//! torques from the same readings.
//!
//! The first update after [`Firmware::new`] is taken at the instant the
//! firmware was built: it answers the controller's torques at the initial
//! state, without advancing the estimator. Every later update advances the
//! estimator over `period` with the torques of the update before it, then
//! corrects it with the reading.

use wip_dynamics::{Real, State, Torques};

use crate::controller::{ControlError, SampledController};
use crate::estimator::{Estimator, SensorReading};
use crate::safety::{Fault, SafeOutput, SafetyCounts, SafetyLayer, SafetyLimits};

/// The estimator, the controller and its safety layer of a firmware.
#[derive(Clone, Debug, PartialEq)]
pub struct Firmware<C, E, T: Real = f64> {
    estimator: E,
    safety: SafetyLayer<C, T>,
    /// The torques answered at the last update: what the motors were
    /// commanded over the period that ends at the next one.
    command: Torques<T>,
    /// The state the first update answers with.
    start: Option<State<T>>,
    /// The state the last update's controller was given (the estimator's
    /// estimate), `None` before the first update or after an estimator's
    /// error.
    estimate: Option<State<T>>,
    /// Updates so far: the time of the next is `updates × period`.
    updates: u64,
}

impl<T: Real, C: SampledController<T>, E: Estimator<T>> Firmware<C, E, T> {
    /// The firmware of `controller` behind `limits`, on `estimator`, which
    /// was built at `initial` (the state the first update answers with).
    pub fn new(
        controller: C,
        limits: SafetyLimits,
        estimator: E,
        initial: State<T>,
    ) -> Result<Firmware<C, E, T>, ControlError> {
        Ok(Firmware {
            estimator,
            safety: SafetyLayer::new(controller, limits)?,
            command: Torques::zeros(),
            start: Some(initial),
            estimate: None,
            updates: 0,
        })
    }

    /// One sample: the torques for `reading`, taken `period` (s) after the
    /// previous one. Never fails: an estimator's or a controller's error, or
    /// a tilt past the limit, latches a fault and the answer is zero torque
    /// (see [`SafetyLayer::update_estimated`]).
    pub fn update(&mut self, reading: &SensorReading<T>, period: T) -> SafeOutput<T> {
        let time = self.updates as f64 * period.to_f64();
        self.updates += 1;
        let estimate = match self.start.take() {
            Some(initial) => Ok(initial),
            None => self
                .estimator
                .update(reading, &self.command, period)
                .map(|estimate| estimate.state),
        };
        self.estimate = estimate.ok();
        let output = self.safety.update_estimated(time, estimate, period);
        self.command = output.torques;
        output
    }

    /// The estimate the last update's controller was given (the seven
    /// states), `None` before the first update or after an estimator's error:
    /// what a firmware turns its torques into duties at (the back-EMF of the
    /// wheels' rates).
    #[must_use]
    pub fn estimate(&self) -> Option<&State<T>> {
        self.estimate.as_ref()
    }

    /// The latched fault, if any.
    #[must_use]
    pub fn fault(&self) -> Option<&Fault> {
        self.safety.fault()
    }

    /// What the safety layer has done.
    #[must_use]
    pub fn counts(&self) -> SafetyCounts {
        self.safety.counts()
    }

    /// Clears a latched fault: the motors run again at the next update.
    pub fn reset(&mut self) {
        self.safety.reset();
    }

    /// The controller, to change its target.
    pub fn controller_mut(&mut self) -> &mut C {
        self.safety.controller_mut()
    }

    /// The estimator.
    #[must_use]
    pub fn estimator(&self) -> &E {
        &self.estimator
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::complementary::{ComplementaryFilter, ComplementarySettings};
    use crate::estimator::Estimate;
    use crate::velocity::{VelocityController, VelocityGains, VelocityTarget};
    use wip_dynamics::{Model, Params};

    fn parts() -> (
        VelocityController,
        ComplementaryFilter,
        SafetyLimits,
        State,
        [i64; 2],
    ) {
        let params = Params::table_i();
        let initial = State::from([0.0, 0.0, 0.0, 0.05, 0.0, 0.0, 0.0]);
        let controller = VelocityController::with_model(
            Model::new(&params).unwrap(),
            VelocityGains::table_i(0.349),
            0.349,
            VelocityTarget {
                speed: 1.0,
                heading: 0.0,
            },
            &initial,
        )
        .unwrap();
        let estimator =
            ComplementaryFilter::new(&params, ComplementarySettings::default(), &initial, [0, 0])
                .unwrap();
        let limits = SafetyLimits {
            torque_limit: 40.0,
            tilt_limit: 0.6,
        };
        (controller, estimator, limits, initial, [0, 0])
    }

    fn still_reading() -> SensorReading {
        SensorReading {
            imu: Some(wip_dynamics::ImuReading {
                angular_velocity: [0.0, 0.0, 0.0].into(),
                specific_force: [0.0, 0.0, 9.81].into(),
            }),
            encoder_counts: [0, 0],
        }
    }

    #[test]
    fn the_firmware_repeats_the_estimator_controller_and_safety_steps_of_the_closed_loop() {
        let (controller, estimator, limits, initial, _) = parts();
        let mut firmware =
            Firmware::new(controller.clone(), limits, estimator, initial).expect("valid limits");
        let mut safety = SafetyLayer::new(controller, limits).unwrap();
        let mut by_hand = estimator;
        let period = 0.005;
        let reading = still_reading();
        // The first sample answers at the initial state.
        let first = firmware.update(&reading, period);
        let expected = safety.update(0.0, &initial, period);
        assert_eq!(first, expected);
        // The next ones advance the estimator with the last command.
        let mut command = expected.torques;
        for k in 1..50 {
            let output = firmware.update(&reading, period);
            let estimate: Estimate = by_hand.update(&reading, &command, period).unwrap();
            let expected = safety.update(k as f64 * period, &estimate.state, period);
            assert_eq!(output, expected, "sample {k}");
            command = expected.torques;
        }
        assert_eq!(firmware.counts(), safety.counts());
        let last = by_hand.update(&reading, &command, period).unwrap();
        firmware.update(&reading, period);
        assert_eq!(firmware.estimate(), Some(&last.state));
    }

    #[test]
    fn a_tilt_past_the_limit_latches_a_fault_until_reset() {
        let (controller, estimator, limits, _, _) = parts();
        let tilted = State::from([0.0, 0.0, 0.0, 0.7, 0.0, 0.0, 0.0]);
        let mut firmware = Firmware::new(controller, limits, estimator, tilted).unwrap();
        let output = firmware.update(&still_reading(), 0.005);
        assert!(output.faulted);
        assert_eq!(output.torques, Torques::zeros());
        assert!(matches!(firmware.fault(), Some(Fault::Tilt { .. })));
        firmware.reset();
        assert!(firmware.fault().is_none());
    }

    #[test]
    fn invalid_limits_are_refused() {
        let (controller, estimator, _, initial, _) = parts();
        let limits = SafetyLimits {
            torque_limit: -1.0,
            tilt_limit: 0.5,
        };
        assert!(Firmware::new(controller, limits, estimator, initial).is_err());
    }
}

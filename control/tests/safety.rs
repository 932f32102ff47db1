//! The safety layer: saturation per wheel, the latched tilt trip and its
//! reset, bad measurements, and the counts a caller reads.

use std::f64::consts::PI;
use wip_dynamics::InvalidValue;

use wip_control::controller::{ControlError, ControlOutput, SampledController};
use wip_control::safety::{Fault, SafetyLayer, SafetyLimits};
use wip_control::velocity::{VelocityController, VelocityGains, VelocityTarget};
use wip_dynamics::{Params, State, Torques};

/// A controller that answers with fixed torques.
#[derive(Debug)]
struct Fixed(Torques);

impl SampledController for Fixed {
    fn update(
        &mut self,
        _time: f64,
        _measurement: &State,
        _period: f64,
    ) -> Result<ControlOutput, ControlError> {
        Ok(ControlOutput {
            torques: self.0,
            pitch_reference: 0.0,
        })
    }
}

fn upright() -> State {
    State::from([0.0, 0.0, 0.0, 0.05, 0.0, 0.0, 0.0])
}

#[test]
fn torques_are_saturated_per_wheel_and_counted() {
    let limits = SafetyLimits {
        torque_limit: 10.0,
        tilt_limit: 0.5,
    };
    let mut safe = SafetyLayer::new(Fixed(Torques::new(25.0, -4.0)), limits).unwrap();
    let output = safe.update(0.0, &upright(), 1e-3);
    assert_eq!(output.torques, Torques::new(10.0, -4.0));
    assert!(output.saturated && !output.faulted);
    safe.controller_mut().0 = Torques::new(3.0, -4.0);
    let output = safe.update(1e-3, &upright(), 1e-3);
    assert_eq!(output.torques, Torques::new(3.0, -4.0));
    assert!(!output.saturated);
    assert_eq!(safe.counts().saturated_samples, 1);
    assert_eq!(safe.counts().samples, 2);
}

#[test]
fn a_tilt_beyond_the_limit_latches_zero_torque_until_reset() {
    let limits = SafetyLimits {
        torque_limit: f64::INFINITY,
        tilt_limit: 0.5,
    };
    let mut safe = SafetyLayer::new(Fixed(Torques::new(5.0, 5.0)), limits).unwrap();
    let mut tilted = upright();
    tilted[3] = -0.6;
    let output = safe.update(1.0, &tilted, 1e-3);
    assert!(output.faulted);
    assert_eq!(output.torques, Torques::zeros());
    assert_eq!(
        safe.fault(),
        Some(&Fault::Tilt {
            time: 1.0,
            pitch: -0.6,
            limit: 0.5
        })
    );
    // Latched: upright again, still zero torque.
    let output = safe.update(1.001, &upright(), 1e-3);
    assert!(output.faulted && output.torques == Torques::zeros());
    assert_eq!(safe.counts().faults, 1);
    assert_eq!(safe.counts().faulted_samples, 2);
    safe.reset();
    let output = safe.update(1.002, &upright(), 1e-3);
    assert!(!output.faulted);
    assert_eq!(output.torques, Torques::new(5.0, 5.0));
}

#[test]
fn a_non_finite_measurement_is_a_fault_never_nan_torques() {
    let params = Params::table_i();
    let alpha_m = PI / 9.0;
    let controller = VelocityController::new(
        params,
        VelocityGains::table_i(alpha_m),
        alpha_m,
        VelocityTarget {
            speed: 0.0,
            heading: 0.0,
        },
        &upright(),
    )
    .unwrap();
    // The bare controller gives a defined error naming the component.
    let mut bare = controller.clone();
    let mut bad = upright();
    bad[5] = f64::NAN;
    match bare.update(0.0, &bad, 1e-3) {
        Err(ControlError::NonFiniteMeasurement { name, .. }) => assert_eq!(name, "v"),
        other => panic!("expected NonFiniteMeasurement, got {other:?}"),
    }
    bad[5] = 0.0;
    bad[4] = f64::INFINITY;
    assert!(matches!(
        bare.update(0.0, &bad, 1e-3),
        Err(ControlError::NonFiniteMeasurement {
            name: "alpha_dot",
            ..
        })
    ));
    // Behind the safety layer it latches a fault with zero torque.
    let mut safe = SafetyLayer::new(controller, SafetyLimits::OFF).unwrap();
    let output = safe.update(0.0, &bad, 1e-3);
    assert!(output.faulted);
    assert!(output.torques.iter().all(|t| *t == 0.0));
    assert!(matches!(
        safe.fault(),
        Some(Fault::Controller(ControlError::NonFiniteMeasurement { .. }))
    ));
}

#[test]
fn bad_limits_and_periods_are_errors_naming_the_value() {
    for (limits, name) in [
        (
            SafetyLimits {
                torque_limit: -1.0,
                tilt_limit: 0.5,
            },
            "torque_limit",
        ),
        (
            SafetyLimits {
                torque_limit: f64::NAN,
                tilt_limit: 0.5,
            },
            "torque_limit",
        ),
        (
            SafetyLimits {
                torque_limit: 1.0,
                tilt_limit: 2.0,
            },
            "tilt_limit",
        ),
        (
            SafetyLimits {
                torque_limit: 1.0,
                tilt_limit: 0.0,
            },
            "tilt_limit",
        ),
    ] {
        match SafetyLayer::new(Fixed(Torques::zeros()), limits) {
            Err(ControlError::InvalidSetting(InvalidValue { name: got, .. })) => {
                assert_eq!(got, name)
            }
            other => panic!("{limits:?}: expected an error, got {other:?}"),
        }
    }
    let alpha_m = PI / 9.0;
    let mut controller = VelocityController::new(
        Params::table_i(),
        VelocityGains::table_i(alpha_m),
        alpha_m,
        VelocityTarget {
            speed: 0.0,
            heading: 0.0,
        },
        &upright(),
    )
    .unwrap();
    for period in [0.0, -1e-3, f64::INFINITY, f64::NAN] {
        assert!(
            matches!(
                controller.update(0.0, &upright(), period),
                Err(ControlError::InvalidSetting(InvalidValue {
                    name: "period",
                    ..
                }))
            ),
            "{period}"
        );
    }
}

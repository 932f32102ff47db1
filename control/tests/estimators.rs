//! The estimators on exact sensors: they track a moving robot, their
//! covariance stays symmetric and positive, and a bad reading is a named
//! error that the safety layer turns into a fault with zero torque.

mod common;

use std::f64::consts::PI;
use wip_dynamics::InvalidValue;

use common::{ekf_settings, Robot, ENCODERS};
use wip_control::complementary::{ComplementaryFilter, ComplementarySettings};
use wip_control::ekf::Ekf;
use wip_control::estimator::{EstimateError, Estimator};
use wip_control::safety::{Fault, SafetyLayer, SafetyLimits};
use wip_control::velocity::{VelocityController, VelocityGains, VelocityTarget};
use wip_dynamics::{state, Params, State, Torques};

/// Whether a symmetric matrix (column-major, n × n) has a Cholesky factor:
/// every pivot positive (written out, so that the test runs without std,
/// where nalgebra's `cholesky` needs float functions it does not have).
fn is_positive_definite(matrix: &[f64], n: usize) -> bool {
    let mut l = vec![0.0; n * n];
    for j in 0..n {
        let mut pivot = matrix[j * n + j];
        for k in 0..j {
            pivot -= l[j * n + k] * l[j * n + k];
        }
        if pivot.is_nan() || pivot <= 0.0 {
            return false;
        }
        let root = pivot.sqrt();
        l[j * n + j] = root;
        for i in j + 1..n {
            let mut sum = matrix[j * n + i];
            for k in 0..j {
                sum -= l[i * n + k] * l[j * n + k];
            }
            l[i * n + j] = sum / root;
        }
    }
    true
}

fn moving_start() -> State {
    State::from([0.0, 0.0, 0.0, 0.05, 0.0, 1.0, 0.2])
}

/// Drives the robot with a torque that wobbles it for `samples` samples at 1
/// kHz; returns the largest pitch error and the last yaw error, rad.
fn track(estimator: &mut dyn Estimator, samples: usize) -> (f64, f64) {
    let params = Params::table_i();
    let mut robot = Robot::new(params, moving_start());
    let period = 1e-3;
    let mut worst: f64 = 0.0;
    let mut yaw_error = 0.0;
    let mut u = Torques::zeros();
    let _ = robot.read(&u);
    for index in 0..samples {
        // The torque `u` acted over the period that ends at this reading.
        robot.step(&u, period);
        let reading = robot.read(&u);
        let estimate = estimator.update(&reading, &u, period).unwrap();
        let x = robot.state;
        worst = worst.max((estimate.state[state::PITCH] - x[state::PITCH]).abs());
        yaw_error = estimate.state[state::YAW] - x[state::YAW];
        // A balancing torque (a PD on the true pitch) plus a wobble.
        let t = (index + 1) as f64 * period;
        let balance = 120.0 * x[state::PITCH] + 20.0 * x[state::PITCH_RATE] + 2.0 * (3.0 * t).sin();
        u = Torques::new(balance + 0.5, balance - 0.5);
    }
    (worst, yaw_error)
}

/// The largest pitch errors (rad) of the EKF and the complementary filter
/// on exact sensors over 5 s, and their final yaw errors (rad), are within
/// the bounds both estimators meet in either precision.
fn assert_both_track(
    precision: &str,
    (ekf_pitch, ekf_yaw): (f64, f64),
    (filter_pitch, filter_yaw): (f64, f64),
) {
    println!(
        "{precision}, exact sensors, 5 s: EKF max pitch error {:.4}°, yaw error {:.2e} rad; complementary {:.4}°, {:.2e} rad",
        ekf_pitch.to_degrees(),
        ekf_yaw,
        filter_pitch.to_degrees(),
        filter_yaw
    );
    assert!(ekf_pitch.to_degrees() < 0.2, "{}", ekf_pitch.to_degrees());
    assert!(
        filter_pitch.to_degrees() < 3.0,
        "{}",
        filter_pitch.to_degrees()
    );
    // Odometry: one count of 1024 at R = 0.25 m and b = 0.3 m is 4.6e-3 rad of yaw.
    assert!(ekf_yaw.abs() < 0.01 && filter_yaw.abs() < 0.01);
}

#[test]
fn both_estimators_track_a_wobbling_robot_on_exact_sensors() {
    let params = Params::table_i();
    let mut ekf = Ekf::new(&params, ekf_settings(), &moving_start(), [0, 0]).unwrap();
    let (ekf_pitch, ekf_yaw) = track(&mut ekf, 5000);
    let settings = ComplementarySettings {
        encoders: ENCODERS,
        ..ComplementarySettings::default()
    };
    let mut filter = ComplementaryFilter::new(&params, settings, &moving_start(), [0, 0]).unwrap();
    let (filter_pitch, filter_yaw) = track(&mut filter, 5000);
    assert_both_track("f64", (ekf_pitch, ekf_yaw), (filter_pitch, filter_yaw));
    // The covariance stayed symmetric and positive definite.
    let p = ekf.covariance();
    assert_eq!(*p, p.transpose());
    assert!(is_positive_definite(p.as_slice(), p.nrows()));
}

#[test]
fn a_non_finite_reading_is_a_named_error_and_a_fault_with_zero_torque() {
    let params = Params::table_i();
    let initial = moving_start();
    let robot = Robot::new(params, initial);
    let mut reading = robot.read(&Torques::zeros());
    if let Some(imu) = reading.imu.as_mut() {
        imu.specific_force[0] = f64::NAN;
    }
    let mut ekf = Ekf::new(&params, ekf_settings(), &initial, reading.encoder_counts).unwrap();
    let error = ekf.update(&reading, &Torques::zeros(), 1e-3).unwrap_err();
    assert!(
        matches!(
            error,
            EstimateError::NonFiniteInnovation { measurement: "accel_x", value } if value.is_nan()
        ),
        "{error:?}"
    );
    assert!(error.to_string().contains("`accel_x`"), "{error}");
    let alpha_m = PI / 9.0;
    let controller = VelocityController::new(
        params,
        VelocityGains::table_i(alpha_m),
        alpha_m,
        VelocityTarget {
            speed: 0.0,
            heading: 0.0,
        },
        &initial,
    )
    .unwrap();
    let mut safe = SafetyLayer::new(controller, SafetyLimits::OFF).unwrap();
    let output = safe.update_estimated(0.0, Err(error), 1e-3);
    assert!(output.faulted);
    assert_eq!(output.torques, Torques::zeros());
    assert!(matches!(safe.fault(), Some(Fault::Estimator { .. })));
    // It stays latched.
    let output = safe.update_estimated(1e-3, Ok(initial), 1e-3);
    assert!(output.faulted);
}

#[test]
fn non_finite_settings_and_torques_are_errors_never_nan_estimates() {
    let params = Params::table_i();
    let initial = moving_start();
    let mut settings = ekf_settings();
    settings.initial_std[0] = f64::NAN;
    assert!(matches!(
        Ekf::new(&params, settings, &initial, [0, 0]),
        Err(EstimateError::InvalidSetting(InvalidValue {
            name: "ekf.initial_std",
            ..
        }))
    ));
    let robot = Robot::new(params, initial);
    let reading = robot.read(&Torques::zeros());
    for torque in [f64::NAN, f64::INFINITY] {
        let mut ekf = Ekf::new(&params, ekf_settings(), &initial, reading.encoder_counts).unwrap();
        let result = ekf.update(&reading, &Torques::new(torque, 0.0), 1e-3);
        assert!(result.is_err(), "{torque}: {result:?}");
        let mut filter = ComplementaryFilter::new(
            &params,
            ComplementarySettings::default(),
            &initial,
            reading.encoder_counts,
        )
        .unwrap();
        let mut bad = reading;
        if let Some(imu) = bad.imu.as_mut() {
            imu.angular_velocity[1] = torque;
        }
        assert!(filter.update(&bad, &Torques::zeros(), 1e-3).is_err());
    }
}

#[test]
fn a_reading_at_full_scale_is_not_used() {
    let params = Params::table_i();
    let initial = moving_start();
    let robot = Robot::new(params, initial);
    let reading = robot.read(&Torques::zeros());
    let settings = ekf_settings();
    let mut saturated = reading;
    if let Some(imu) = saturated.imu.as_mut() {
        imu.angular_velocity.fill(settings.gyro_full_scale);
        imu.specific_force.fill(-settings.accelerometer_full_scale);
    }
    let mut without = reading;
    without.imu = None;
    let mut a = Ekf::new(&params, settings, &initial, reading.encoder_counts).unwrap();
    let mut b = Ekf::new(&params, settings, &initial, reading.encoder_counts).unwrap();
    let u = Torques::zeros();
    assert_eq!(
        a.update(&saturated, &u, 1e-3).unwrap(),
        b.update(&without, &u, 1e-3).unwrap()
    );
}

/// An f32 estimator fed from the f64 sensors: the reading, the torques and
/// the period rounded to f32, the estimate back exactly.
struct SinglePrecision<E>(E);

impl<E: Estimator<f32>> Estimator for SinglePrecision<E> {
    fn update(
        &mut self,
        reading: &wip_control::estimator::SensorReading,
        applied: &Torques,
        period: f64,
    ) -> Result<wip_control::estimator::Estimate, EstimateError> {
        let imu = reading.imu.map(|r| wip_dynamics::ImuReading {
            angular_velocity: r.angular_velocity.map(|v| v as f32),
            specific_force: r.specific_force.map(|v| v as f32),
        });
        let estimate = self.0.update(
            &wip_control::estimator::SensorReading {
                imu,
                encoder_counts: reading.encoder_counts,
            },
            &applied.map(|v| v as f32),
            period as f32,
        )?;
        Ok(wip_control::estimator::Estimate {
            state: estimate.state.map(f64::from),
            gyro_bias: estimate.gyro_bias.map(f64::from),
        })
    }
}

#[test]
fn both_estimators_in_f32_track_as_in_f64_and_the_f32_covariance_stays_symmetric_and_positive() {
    let params = Params::table_i();
    let model = wip_dynamics::Model::new(&params).unwrap().cast::<f32>();
    let start = moving_start().map(|v| v as f32);
    let mut ekf = SinglePrecision(
        Ekf::with_model(model, ekf_settings().cast::<f32>(), &start, [0, 0]).unwrap(),
    );
    let (ekf_pitch, ekf_yaw) = track(&mut ekf, 5000);
    let settings: ComplementarySettings<f32> = ComplementarySettings {
        encoders: ENCODERS,
        ..ComplementarySettings::default()
    };
    let mut filter = SinglePrecision(
        ComplementaryFilter::new(&params.cast::<f32>(), settings, &start, [0, 0]).unwrap(),
    );
    let (filter_pitch, filter_yaw) = track(&mut filter, 5000);
    // The bounds of the f64 test above.
    assert_both_track("f32", (ekf_pitch, ekf_yaw), (filter_pitch, filter_yaw));
    let p = ekf.0.covariance();
    assert_eq!(*p, p.transpose());
    let widened: Vec<f64> = p.iter().map(|v| f64::from(*v)).collect();
    assert!(is_positive_definite(&widened, p.nrows()));
}

#[test]
fn the_safety_layer_in_f32_saturates_and_trips_as_in_f64() {
    let params = Params::table_i().cast::<f32>();
    let upright = State::zeros().map(|v: f64| v as f32);
    let controller = VelocityController::new(
        params,
        VelocityGains::table_i(0.35f32),
        0.35,
        VelocityTarget {
            speed: 1.0f32,
            heading: 0.0,
        },
        &upright,
    )
    .unwrap();
    let limits = SafetyLimits {
        torque_limit: 1.0,
        tilt_limit: 0.3,
    };
    let mut safe: SafetyLayer<_, f32> = SafetyLayer::new(controller, limits).unwrap();
    let mut leaning = upright;
    leaning[state::PITCH] = 0.2;
    let output = safe.update(0.0, &leaning, 1e-3);
    assert!(output.saturated && !output.faulted);
    assert!(output.torques.iter().all(|t| t.abs() <= 1.0));
    leaning[state::PITCH] = 0.31;
    let output = safe.update(1e-3, &leaning, 1e-3);
    assert!(output.faulted && output.torques == Torques::<f32>::zeros());
    assert!(matches!(safe.fault(), Some(Fault::Tilt { .. })));
}

//! A small robot for the estimators' tests: the plant integrated by RK4 on
//! `wip-dynamics` and its sensors read exactly (the emitted `imu`, the
//! encoders' relative angles quantized), without the simulator's noise.

use std::f64::consts::TAU;

use wip_control::ekf::EkfSettings;
use wip_control::estimator::{Encoders, SensorReading};
use wip_dynamics::{imu, state, state_derivative, ImuMount, Params, State, Torques};

/// The encoders of the tests.
pub const ENCODERS: Encoders = Encoders {
    counts_per_revolution: 1024,
};

/// The EKF's settings of the tests: an MPU-6050-class IMU 0.3 m above the axle.
pub fn ekf_settings() -> EkfSettings {
    EkfSettings {
        mount: ImuMount { x: 0.0, z: 0.3 },
        gyro_noise: 0.002,
        accelerometer_noise: 0.1,
        gyro_full_scale: 8.7,
        accelerometer_full_scale: 39.2,
        encoders: ENCODERS,
        acceleration_noise: [1.0, 0.3, 0.3],
        bias_random_walk: 1e-4,
        torque_random_walk: 2.0,
        encoder_heading_std: 0.05,
        initial_std: [0.035, 0.05, 0.05, 0.05, 0.017, 0.017, 0.017, 1.0],
    }
}

/// The plant and its sensors.
pub struct Robot {
    pub params: Params,
    pub state: State,
    path: f64,
}

impl Robot {
    pub fn new(params: Params, state: State) -> Robot {
        Robot {
            params,
            state,
            path: 0.0,
        }
    }

    /// Integrates over `period` with `u` held (RK4), and the path length.
    pub fn step(&mut self, u: &Torques, period: f64) {
        let f = |x: &State| state_derivative(&self.params, x, u);
        let x = self.state;
        let k1 = f(&x);
        let k2 = f(&(x + k1 * (period / 2.0)));
        let k3 = f(&(x + k2 * (period / 2.0)));
        let k4 = f(&(x + k3 * period));
        let next = x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (period / 6.0);
        self.path += 0.5 * (x[state::SPEED] + next[state::SPEED]) * period;
        self.state = next;
    }

    /// The exact IMU reading at 0.3 m above the axle under `u`, and the counts.
    pub fn read(&self, u: &Torques) -> SensorReading {
        let x = &self.state;
        let (r, b) = (self.params.r, self.params.b);
        let per_count = TAU / f64::from(ENCODERS.counts_per_revolution);
        let angle = |side: f64| (self.path + side * b * x[state::YAW]) / r - x[state::PITCH];
        SensorReading {
            imu: Some(imu(&self.params, &ImuMount { x: 0.0, z: 0.3 }, x, u)),
            encoder_counts: [
                (angle(1.0) / per_count).floor() as i64,
                (angle(-1.0) / per_count).floor() as i64,
            ],
        }
    }
}

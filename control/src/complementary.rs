//! The complementary filter: the estimator of most hobby balancing robots,
//! built as a careful engineer would build it, as the baseline of the EKF.
//!
//! - Pitch: the gyro's pitch rate integrated, pulled toward the
//!   accelerometer's tilt atan2(−f_x, f_z) with the gain 1/τ (crossover
//!   1/(2πτ) Hz), and a bias estimate pulled by the same error with the gain
//!   1/(4τ²) (a PI filter in the manner of Mahony's, critically damped). The
//!   accelerometer's x reading is corrected by the forward acceleration
//!   the encoders measure (the derivative of the filtered speed), unless
//!   `compensate_acceleration` is off: without it, 1 m/s² of acceleration
//!   reads as 5.8° of tilt.
//! - Speed and yaw rate: the encoders' rates plus the gyro's pitch rate (the
//!   encoders count relative to the body), low-passed with the time constant
//!   `speed_time_constant`.
//! - Position and heading: [`Odometry`].
//!
//! What it cannot do, and the EKF does: know that the accelerometer also reads
//! the body's tangential and centripetal acceleration at its mount, and the
//! acceleration the torques cause before the encoders see it.

use wip_dynamics::{state, Params, Real, State, Torques};

use crate::estimator::{
    accelerometer_tilt, check_estimate, check_positive, speed_and_yaw_rate, Encoders, Estimate,
    EstimateError, Estimator, Odometry, SensorReading,
};

/// The complementary filter's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComplementarySettings<T = f64> {
    /// τ, the time constant of the accelerometer's pull on the pitch, s (> 0).
    pub time_constant: T,
    /// Whether the bias of the pitch gyro is estimated (the PI filter's
    /// integral term).
    pub estimate_bias: bool,
    /// Whether the accelerometer's x reading is corrected by the encoders'
    /// forward acceleration.
    pub compensate_acceleration: bool,
    /// The time constant of the speed and yaw-rate low-pass, s (> 0).
    pub speed_time_constant: T,
    /// The encoders.
    pub encoders: Encoders,
}

impl<T: Real> Default for ComplementarySettings<T> {
    /// τ = 0.5 s (a crossover of 0.32 Hz, the common 0.98 at 100 Hz), bias
    /// estimated, acceleration compensated, speed filtered over 20 ms, 1024
    /// counts per revolution.
    fn default() -> ComplementarySettings<T> {
        ComplementarySettings {
            time_constant: T::constant(0.5),
            estimate_bias: true,
            compensate_acceleration: true,
            speed_time_constant: T::constant(0.02),
            encoders: Encoders {
                counts_per_revolution: 1024,
            },
        }
    }
}

impl<T: Real> ComplementarySettings<T> {
    /// The settings in another precision, each value rounded once (to
    /// nearest into f32).
    #[must_use]
    pub fn cast<U: Real>(&self) -> ComplementarySettings<U> {
        ComplementarySettings {
            time_constant: wip_dynamics::real::convert(self.time_constant),
            estimate_bias: self.estimate_bias,
            compensate_acceleration: self.compensate_acceleration,
            speed_time_constant: wip_dynamics::real::convert(self.speed_time_constant),
            encoders: self.encoders,
        }
    }
}

/// The complementary filter (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComplementaryFilter<T = f64> {
    params: Params<T>,
    settings: ComplementarySettings<T>,
    pitch: T,
    pitch_rate: T,
    bias: T,
    speed: T,
    yaw_rate: T,
    forward_acceleration: T,
    odometry: Odometry<T>,
}

impl<T: Real> ComplementaryFilter<T> {
    /// A filter for the robot `params` that starts at `initial` with the
    /// encoders at `counts`.
    pub fn new(
        params: &Params<T>,
        settings: ComplementarySettings<T>,
        initial: &State<T>,
        counts: [i64; 2],
    ) -> Result<ComplementaryFilter<T>, EstimateError> {
        params.validate().map_err(EstimateError::InvalidSetting)?;
        check_positive(
            "complementary.time_constant",
            settings.time_constant,
            "finite and > 0 s",
        )?;
        check_positive(
            "complementary.speed_time_constant",
            settings.speed_time_constant,
            "finite and > 0 s",
        )?;
        settings.encoders.validate()?;
        Ok(ComplementaryFilter {
            params: *params,
            settings,
            pitch: initial[state::PITCH],
            pitch_rate: initial[state::PITCH_RATE],
            bias: T::constant(0.0),
            speed: initial[state::SPEED],
            yaw_rate: initial[state::YAW_RATE],
            forward_acceleration: T::constant(0.0),
            odometry: Odometry::new(params, &settings.encoders, initial, counts),
        })
    }
}

impl<T: Real> Estimator<T> for ComplementaryFilter<T> {
    fn update(
        &mut self,
        reading: &SensorReading<T>,
        _applied: &Torques<T>,
        period: T,
    ) -> Result<Estimate<T>, EstimateError> {
        check_positive("period", period, "finite and > 0 s")?;
        let s = &self.settings;
        if let Some(imu) = &reading.imu {
            self.pitch_rate = imu.angular_velocity[1] - self.bias;
            let mut corrected = *imu;
            if s.compensate_acceleration {
                // At the axle the accelerometer reads (v̇ cos α + g sin α)
                // forward of gravity's part; remove the encoders' v̇.
                corrected.specific_force[0] -= self.forward_acceleration;
            }
            let error = accelerometer_tilt(&corrected) - self.pitch;
            let gain = T::constant(1.0) / s.time_constant;
            if s.estimate_bias {
                self.bias -= T::constant(0.25) * gain * gain * error * period;
            }
            self.pitch += (self.pitch_rate + gain * error) * period;
        } else {
            self.pitch += self.pitch_rate * period;
        }
        let rates = self.odometry.rates(reading.encoder_counts, period);
        let (speed, yaw_rate) = speed_and_yaw_rate(&self.params, rates, self.pitch_rate);
        let blend = period / (s.speed_time_constant + period);
        let previous_speed = self.speed;
        self.speed += blend * (speed - self.speed);
        self.yaw_rate += blend * (yaw_rate - self.yaw_rate);
        self.forward_acceleration +=
            blend * ((self.speed - previous_speed) / period - self.forward_acceleration);
        let (x, y, heading) = self.odometry.advance(reading.encoder_counts, self.pitch);
        let estimate = Estimate {
            state: State::<T>::from([
                x,
                y,
                heading,
                self.pitch,
                self.pitch_rate,
                self.speed,
                self.yaw_rate,
            ]),
            gyro_bias: [T::constant(0.0), self.bias, T::constant(0.0)],
        };
        check_estimate(&estimate)?;
        Ok(estimate)
    }
}

//! What every state estimator of this crate shares: the sensors' reading, the
//! [`Estimator`] trait a controller sits on, its errors, and the wheel
//! odometry.
//!
//! A robot measures no state directly. It reads an IMU on the body (a gyro and
//! an accelerometer, in the body frame B of `wip_dynamics::sensors`) and two
//! encoders that count each wheel's turns relative to the body. An estimator
//! turns those readings, with the torques the motors were commanded, into the
//! seven states [x_o, y_o, θ, α, α̇, v, θ̇] the controllers take.

use core::f64::consts::TAU;
use core::fmt;
use wip_dynamics::InvalidValue;

use wip_dynamics::{state, ImuReading, Params, Real, State, Torques};

/// One sample of the robot's sensors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorReading<T: Real = f64> {
    /// The IMU's reading, when a new one arrived since the last update (an IMU
    /// slower than the control loop gives `None` in between).
    pub imu: Option<ImuReading<T>>,
    /// Each wheel's encoder count relative to the body, [right, left], from
    /// the count at start-up.
    pub encoder_counts: [i64; 2],
}

/// Why an estimator could not update.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EstimateError {
    /// A setting outside its accepted range.
    InvalidSetting(InvalidValue),
    /// A measurement's innovation (the reading minus its prediction) is not
    /// finite: a reading or the estimate is NaN or infinite.
    NonFiniteInnovation {
        /// The measurement (`gyro_x`, …, `accel_z`, `encoder_mean_angle`, `encoder_heading`).
        measurement: &'static str,
        /// The innovation.
        value: f64,
    },
    /// A measurement's innovation variance is not positive and finite: the
    /// covariance has lost its positive definiteness.
    SingularInnovation {
        /// The measurement.
        measurement: &'static str,
        /// Its innovation variance.
        variance: f64,
    },
    /// The estimate stopped being finite.
    NonFiniteEstimate {
        /// The state entry (a name of `STATE_NAMES`, or `gyro_bias`).
        name: &'static str,
        /// Its value.
        value: f64,
    },
}

impl fmt::Display for EstimateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EstimateError::InvalidSetting(InvalidValue {
                name,
                value,
                accepted,
            }) => write!(
                f,
                "invalid estimator setting `{name}` = {value:?}: accepted values are {accepted}"
            ),
            EstimateError::NonFiniteInnovation { measurement, value } => write!(
                f,
                "the innovation of `{measurement}` is {value:?}, not finite"
            ),
            EstimateError::SingularInnovation {
                measurement,
                variance,
            } => write!(
                f,
                "the innovation variance of `{measurement}` is {variance}: accepted values are finite and > 0"
            ),
            EstimateError::NonFiniteEstimate { name, value } => {
                write!(f, "the estimate of `{name}` is {value:?}, not finite")
            }
        }
    }
}

impl core::error::Error for EstimateError {}

/// An estimator's answer: the state and the gyro's bias as it estimates them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate<T = f64> {
    /// The seven states [x_o, y_o, θ, α, α̇, v, θ̇].
    pub state: State<T>,
    /// The gyro's bias in B, rad/s (zero for an estimator that does not
    /// estimate it).
    pub gyro_bias: [T; 3],
}

/// A state estimator sampled at the controller's period. Every implementation
/// here does a bounded amount of work per call and never allocates.
pub trait Estimator<T: Real = f64> {
    /// Advances the estimate over `period` (s) with `applied` (the torques the
    /// motors were commanded since the last update, N m), then corrects it with
    /// `reading`.
    fn update(
        &mut self,
        reading: &SensorReading<T>,
        applied: &Torques<T>,
        period: T,
    ) -> Result<Estimate<T>, EstimateError>;
}

/// The encoders' resolution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Encoders {
    /// Counts per wheel revolution relative to the body, ≥ 1.
    pub counts_per_revolution: u32,
}

impl Encoders {
    /// The angle of one count, rad.
    #[must_use]
    pub fn radians_per_count(&self) -> f64 {
        TAU / f64::from(self.counts_per_revolution)
    }

    /// Checks the resolution.
    pub fn validate(&self) -> Result<(), EstimateError> {
        if self.counts_per_revolution == 0 {
            return Err(EstimateError::InvalidSetting(InvalidValue {
                name: "encoders.counts_per_revolution",
                value: 0.0,
                accepted: "a whole number >= 1",
            }));
        }
        Ok(())
    }
}

/// Dead reckoning from the encoders: the heading from the wheels' difference,
/// the path from their mean and the pitch. The encoders count φ − α, so that
/// R (φ_r − φ_l)/2b turns θ whatever the pitch, and the distance rolled is
/// R ((φ_r + φ_l)/2), which needs the pitch estimate to add back.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Odometry<T = f64> {
    radius: T,
    half_track: T,
    radians_per_count: T,
    counts: [i64; 2],
    pitch: T,
    x: T,
    y: T,
    heading: T,
}

impl<T: Real> Odometry<T> {
    /// Odometry from the state `initial` (its position, heading and pitch) and
    /// the encoders' counts then.
    #[must_use]
    pub fn new(
        params: &Params<T>,
        encoders: &Encoders,
        initial: &State<T>,
        counts: [i64; 2],
    ) -> Odometry<T> {
        Odometry {
            radius: params.r,
            half_track: params.b,
            radians_per_count: T::constant(encoders.radians_per_count()),
            counts,
            pitch: initial[state::PITCH],
            x: initial[state::X_O],
            y: initial[state::Y_O],
            heading: initial[state::YAW],
        }
    }

    /// The position of O, (x_o, y_o), m.
    #[must_use]
    pub fn position(&self) -> (T, T) {
        (self.x, self.y)
    }

    /// The encoders' rates relative to the body over `period` (s), rad/s,
    /// [right, left], from the counts since the last call.
    #[must_use]
    pub fn rates(&self, counts: [i64; 2], period: T) -> [T; 2] {
        let scale = self.radians_per_count / period;
        [
            T::constant((counts[0] - self.counts[0]) as f64) * scale,
            T::constant((counts[1] - self.counts[1]) as f64) * scale,
        ]
    }

    /// Advances to the new counts with the new pitch estimate, the heading
    /// from the wheels' difference; returns (x_o, y_o, θ).
    pub fn advance(&mut self, counts: [i64; 2], pitch: T) -> (T, T, T) {
        let right = T::constant((counts[0] - self.counts[0]) as f64) * self.radians_per_count;
        let left = T::constant((counts[1] - self.counts[1]) as f64) * self.radians_per_count;
        let turn = self.radius * (right - left) / (T::constant(2.0) * self.half_track);
        self.advance_to_heading(counts, pitch, self.heading + turn)
    }

    /// Advances to the new counts with the new pitch estimate and a heading
    /// known otherwise (a gyro's, integrated); returns (x_o, y_o, θ). The
    /// distance rolled comes from the encoders, the direction from the mean
    /// of the old and the new heading.
    pub fn advance_to_heading(&mut self, counts: [i64; 2], pitch: T, heading: T) -> (T, T, T) {
        let right = T::constant((counts[0] - self.counts[0]) as f64) * self.radians_per_count;
        let left = T::constant((counts[1] - self.counts[1]) as f64) * self.radians_per_count;
        // The wheels turn by the relative angle plus the body's pitch change.
        let pitch_change = pitch - self.pitch;
        let distance = self.radius * (T::constant(0.5) * (right + left) + pitch_change);
        let (sin, cos) = (T::constant(0.5) * (self.heading + heading)).sin_cos();
        self.x += distance * cos;
        self.y += distance * sin;
        self.heading = heading;
        self.counts = counts;
        self.pitch = pitch;
        (self.x, self.y, self.heading)
    }
}

/// The yaw rate and speed from the encoders' relative rates and the pitch
/// rate: each wheel turns at ω + α̇, and R φ̇_r = v + b θ̇, R φ̇_l = v − b θ̇.
#[must_use]
pub fn speed_and_yaw_rate<T: Real>(params: &Params<T>, rates: [T; 2], pitch_rate: T) -> (T, T) {
    let right = rates[0] + pitch_rate;
    let left = rates[1] + pitch_rate;
    (
        T::constant(0.5) * params.r * (right + left),
        params.r * (right - left) / (T::constant(2.0) * params.b),
    )
}

/// The tilt an accelerometer at rest reads: gravity in B is
/// (−g sin α, 0, g cos α), so α = atan2(−f_x, f_z).
#[must_use]
pub fn accelerometer_tilt<T: Real>(reading: &ImuReading<T>) -> T {
    (-reading.specific_force[0]).atan2(reading.specific_force[2])
}

/// Fails with [`EstimateError::NonFiniteEstimate`] naming the first
/// non-finite entry of an estimate (its state, then its gyro bias).
pub fn check_estimate<T: Real>(estimate: &Estimate<T>) -> Result<(), EstimateError> {
    for (name, value) in wip_dynamics::STATE_NAMES.iter().zip(estimate.state.iter()) {
        if !value.is_finite() {
            return Err(EstimateError::NonFiniteEstimate {
                name,
                value: value.to_f64(),
            });
        }
    }
    for value in estimate.gyro_bias {
        if !value.is_finite() {
            return Err(EstimateError::NonFiniteEstimate {
                name: "gyro_bias",
                value: value.to_f64(),
            });
        }
    }
    Ok(())
}

/// Fails with [`EstimateError::InvalidSetting`] naming `name` unless
/// `value` is finite and positive (`accepted` says so in the error).
pub fn check_positive<T: Real>(
    name: &'static str,
    value: T,
    accepted: &'static str,
) -> Result<(), EstimateError> {
    if value.is_finite() && value > T::constant(0.0) {
        Ok(())
    } else {
        Err(EstimateError::InvalidSetting(InvalidValue {
            name,
            value: value.to_f64(),
            accepted,
        }))
    }
}

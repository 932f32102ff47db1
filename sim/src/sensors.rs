//! The robot's sensors, simulated: an IMU on the body read through the
//! emitted measurement model (`wip_dynamics::imu`, exact for the plant's own
//! parameters, torques and friction), with a MEMS part's noise, bias, bias
//! drift and full-scale saturation, and two encoders that count each wheel's
//! angle relative to the body, truly quantized.
//!
//! The defaults are InvenSense's MPU-6050 (datasheet PS-MPU-6000A-00, rev.
//! 3.4): gyro rate noise 0.005 °/s/√Hz, accelerometer noise 400 µg/√Hz, the
//! ±500 °/s and ±4 g ranges (of its ±250…±2000 °/s and ±2…±16 g). Its
//! zero-rate offset (±20 °/s) and zero-g offset (±50 mg) are figures before
//! calibration; a robot calibrates both at start-up, and the defaults are what
//! remains: 0.5 °/s of gyro bias on each axis, no accelerometer bias. The
//! datasheet gives no bias drift; the default random walk, 0.005 °/s/√s, is
//! a typical consumer MEMS figure and is stated as such. One sample's noise is
//! the density times √(rate/2), the Nyquist band of the IMU's rate.

use std::f64::consts::TAU;
use wip_dynamics::InvalidValue;

use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use wip_control::estimator::SensorReading;
use wip_dynamics::{state, AnyModel, Dynamics, ImuMount, ImuReading, State, Torques};

use crate::precision::{Precision, SinglePrecisionEstimator};

/// Degrees to radians.
pub const DEGREE: f64 = std::f64::consts::PI / 180.0;
/// Standard gravity, m/s², for the datasheet's g and µg.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// Which estimator feeds the controller.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum EstimatorKind {
    /// The true state plus the `[imperfections.noise]` (no sensors).
    Truth,
    /// The complementary filter of `wip_control::complementary`.
    Complementary,
    /// The EKF of `wip_control::ekf`.
    Ekf,
}

impl EstimatorKind {
    /// Its name, as on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            EstimatorKind::Truth => "truth",
            EstimatorKind::Complementary => "complementary",
            EstimatorKind::Ekf => "ekf",
        }
    }
}

/// The sensors of a simulated robot (the `[sensors]` table), in SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorConfig {
    /// The IMU's mount on the body, m.
    pub mount: ImuMount,
    /// The IMU's sample rate, Hz; `None` = the controller's.
    pub imu_rate: Option<f64>,
    /// The gyro's rate noise density, rad/s/√Hz.
    pub gyro_noise_density: f64,
    /// The gyro's bias at start, rad/s, on each axis of B.
    pub gyro_bias: [f64; 3],
    /// The gyro bias's random walk, rad/s/√s.
    pub gyro_bias_random_walk: f64,
    /// The gyro's full scale, rad/s: readings saturate there.
    pub gyro_full_scale: f64,
    /// The accelerometer's noise density, m/s²/√Hz.
    pub accelerometer_noise_density: f64,
    /// The accelerometer's bias, m/s², on each axis of B.
    pub accelerometer_bias: [f64; 3],
    /// The accelerometer's full scale, m/s².
    pub accelerometer_full_scale: f64,
    /// The encoders' counts per wheel revolution relative to the body.
    pub counts_per_revolution: u32,
    /// The seed of the sensors' noise.
    pub seed: u64,
}

impl Default for SensorConfig {
    /// The MPU-6050's figures (see the module documentation), the IMU 0.3 m
    /// above the axle, encoders of 1024 counts per revolution.
    fn default() -> SensorConfig {
        SensorConfig {
            mount: ImuMount { x: 0.0, z: 0.3 },
            imu_rate: None,
            gyro_noise_density: 0.005 * DEGREE,
            gyro_bias: [0.5 * DEGREE; 3],
            gyro_bias_random_walk: 0.005 * DEGREE,
            gyro_full_scale: 500.0 * DEGREE,
            accelerometer_noise_density: 400e-6 * STANDARD_GRAVITY,
            accelerometer_bias: [0.0; 3],
            accelerometer_full_scale: 4.0 * STANDARD_GRAVITY,
            counts_per_revolution: 1024,
            seed: 1,
        }
    }
}

impl SensorConfig {
    /// The IMU's rate for a controller sampled at `control_rate` Hz.
    #[must_use]
    pub fn imu_rate_for(&self, control_rate: f64) -> f64 {
        self.imu_rate.unwrap_or(control_rate)
    }

    /// One gyro sample's standard deviation at `rate` Hz, rad/s.
    #[must_use]
    pub fn gyro_sample_std(&self, rate: f64) -> f64 {
        self.gyro_noise_density * (0.5 * rate).sqrt()
    }

    /// One accelerometer sample's standard deviation at `rate` Hz, m/s².
    #[must_use]
    pub fn accelerometer_sample_std(&self, rate: f64) -> f64 {
        self.accelerometer_noise_density * (0.5 * rate).sqrt()
    }

    /// Checks every value (the IMU's rate at least [`MIN_IMU_RATE`]); the
    /// error names the `[sensors]` key, its value (in
    /// SI units) and the accepted range.
    pub fn validate(&self, control_rate: f64) -> Result<(), InvalidValue> {
        let bad = |name: &'static str, value: f64, accepted: &'static str| {
            Err(InvalidValue {
                name,
                value,
                accepted,
            })
        };
        if let Err(e) = ImuMount::new(self.mount.x, self.mount.z) {
            return bad(
                if e.name == "x" {
                    "imu.mount_x"
                } else {
                    "imu.mount_z"
                },
                e.value,
                "finite, within 10 m of the axle",
            );
        }
        if let Some(rate) = self.imu_rate {
            if !(rate.is_finite() && rate >= MIN_IMU_RATE && rate <= control_rate * (1.0 + 1e-12)) {
                return bad(
                    "imu.rate",
                    rate,
                    "at least 20 Hz (a balancing robot's pitch falls within a fraction of a second, which a slower IMU cannot follow) and at most the controller's sample rate",
                );
            }
        }
        let non_negative = [
            ("gyro.noise_density", self.gyro_noise_density),
            ("gyro.bias_random_walk", self.gyro_bias_random_walk),
            (
                "accelerometer.noise_density",
                self.accelerometer_noise_density,
            ),
        ];
        for (name, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return bad(name, value, "finite and >= 0");
            }
        }
        for (name, bias) in [
            ("gyro.bias", self.gyro_bias),
            ("accelerometer.bias", self.accelerometer_bias),
        ] {
            for value in bias {
                if !value.is_finite() {
                    return bad(name, value, "finite");
                }
            }
        }
        for (name, value) in [
            ("gyro.full_scale", self.gyro_full_scale),
            ("accelerometer.full_scale", self.accelerometer_full_scale),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return bad(name, value, "finite and > 0");
            }
        }
        if self.counts_per_revolution == 0 {
            return bad("encoders.counts_per_revolution", 0.0, "a whole number >= 1");
        }
        Ok(())
    }
}

/// The simulated sensor hardware: the IMU's noise and drifting bias from a
/// seeded generator, and the encoders' integrated angles.
pub struct SensorSuite {
    config: SensorConfig,
    plant: AnyModel,
    /// The plant's wheel radius R and half track b, m.
    wheels: (f64, f64),
    generator: ChaCha8Rng,
    gyro_bias: [f64; 3],
    gyro_std: f64,
    accelerometer_std: f64,
    bias_step_std: f64,
    imu_period: f64,
    next_imu_time: f64,
    /// The path length ∫ v dt, m.
    path: f64,
    last_speed: f64,
    /// The relative angle at start, per wheel, so that the counts start at 0.
    offset: [f64; 2],
    /// The IMU's axes on the body, when rotated: it reads Rᵀ of B's values.
    rotation: Option<nalgebra::Matrix3<f64>>,
}

impl SensorSuite {
    /// The sensors of the plant `plant` (its true parameters), with the
    /// controller sampled at `control_rate` Hz, starting at `initial`.
    #[must_use]
    pub fn new(
        config: &SensorConfig,
        plant: &AnyModel,
        control_rate: f64,
        initial: &State,
    ) -> SensorSuite {
        let rate = config.imu_rate_for(control_rate);
        let params = plant.general_params();
        let mut suite = SensorSuite {
            config: *config,
            plant: *plant,
            wheels: (params.r, params.b),
            generator: ChaCha8Rng::seed_from_u64(config.seed),
            gyro_bias: config.gyro_bias,
            gyro_std: config.gyro_sample_std(rate),
            accelerometer_std: config.accelerometer_sample_std(rate),
            bias_step_std: config.gyro_bias_random_walk / rate.sqrt(),
            imu_period: 1.0 / rate,
            next_imu_time: 0.0,
            path: 0.0,
            last_speed: initial[state::SPEED],
            offset: [0.0; 2],
            rotation: None,
        };
        suite.offset = suite.relative_angles(initial);
        suite
    }

    /// The suite with its IMU mounted rotated by `rotation` (B's axes to the
    /// sensor's; `None`: aligned with B).
    #[must_use]
    pub fn with_rotation(mut self, rotation: Option<nalgebra::Matrix3<f64>>) -> SensorSuite {
        self.rotation = rotation;
        self
    }

    /// The gyro's true bias now, rad/s.
    #[must_use]
    pub fn gyro_bias(&self) -> [f64; 3] {
        self.gyro_bias
    }

    /// The counts now, before any reading (for the estimators' start).
    #[must_use]
    pub fn counts(&self, x: &State) -> [i64; 2] {
        self.quantize(x)
    }

    /// Each wheel's angle relative to the body: R φ_r = s + b θ and
    /// R φ_l = s − b θ for the path s, minus the pitch.
    fn relative_angles(&self, x: &State) -> [f64; 2] {
        let (r, b) = self.wheels;
        let turn = b * x[state::YAW];
        [
            (self.path + turn) / r - x[state::PITCH] - self.offset[0],
            (self.path - turn) / r - x[state::PITCH] - self.offset[1],
        ]
    }

    fn quantize(&self, x: &State) -> [i64; 2] {
        let per_count = TAU / f64::from(self.config.counts_per_revolution);
        self.relative_angles(x)
            .map(|angle| (angle / per_count).floor() as i64)
    }

    fn normal(&mut self) -> f64 {
        StandardNormal.sample(&mut self.generator)
    }

    /// Advances the path by one sample period with the trapezoid rule on the
    /// speed (its error, O(T³ v̈), is far below one count).
    pub fn advance(&mut self, x: &State, period: f64) {
        let speed = x[state::SPEED];
        self.path += 0.5 * (self.last_speed + speed) * period;
        self.last_speed = speed;
    }

    /// The reading at `time` of the plant in state `x` under the torques that
    /// act between body and wheels (`acting`: the motors' and the friction's).
    pub fn read(&mut self, time: f64, x: &State, acting: &Torques) -> SensorReading {
        self.reading(time, x, |suite| {
            suite.plant.imu(&suite.config.mount, x, acting)
        })
    }

    /// [`SensorSuite::read`] with the reduced accelerations ν̇ = [α̈, v̇, θ̈]
    /// given (a plant whose accelerations are not those of the model under
    /// wheel torques: the gears' play, whose rotors' reaction acts on the
    /// body).
    pub fn read_accelerated(
        &mut self,
        time: f64,
        x: &State,
        accelerations: &nalgebra::Vector3<f64>,
    ) -> SensorReading {
        self.reading(time, x, |suite| {
            let (sin_alpha, cos_alpha) = x[state::PITCH].sin_cos();
            ImuReading::from_terms(&wip_dynamics::general::kernels::imu_terms(
                &suite.plant.general_params(),
                sin_alpha,
                cos_alpha,
                x[state::PITCH_RATE],
                x[state::SPEED],
                x[state::YAW_RATE],
                accelerations[0],
                accelerations[1],
                accelerations[2],
                suite.config.mount.x,
                suite.config.mount.z,
            ))
        })
    }

    /// The encoders' counts at `x`, and the IMU's reading of `exact` (its
    /// exact reading) when one is due at `time`.
    fn reading(
        &mut self,
        time: f64,
        x: &State,
        exact: impl FnOnce(&SensorSuite) -> ImuReading,
    ) -> SensorReading {
        let imu_reading = if time + 1e-12 >= self.next_imu_time {
            self.next_imu_time += self.imu_period;
            let reading = exact(self);
            Some(self.corrupt(reading))
        } else {
            None
        };
        SensorReading {
            imu: imu_reading,
            encoder_counts: self.quantize(x),
        }
    }

    /// The exact reading as the sensor reports it: in its own axes, with its
    /// bias, its drift, its noise and its full scale.
    fn corrupt(&mut self, exact: ImuReading) -> ImuReading {
        let mut exact = exact;
        if let Some(rotation) = &self.rotation {
            // The same vectors in the sensor's axes.
            exact.angular_velocity = rotation.transpose() * exact.angular_velocity;
            exact.specific_force = rotation.transpose() * exact.specific_force;
        }
        let mut reading = exact;
        let (gyro_full, accelerometer_full) = (
            self.config.gyro_full_scale,
            self.config.accelerometer_full_scale,
        );
        for axis in 0..3 {
            let drift = self.bias_step_std * self.normal();
            self.gyro_bias[axis] += drift;
            let gyro =
                exact.angular_velocity[axis] + self.gyro_bias[axis] + self.gyro_std * self.normal();
            reading.angular_velocity[axis] = gyro.clamp(-gyro_full, gyro_full);
            let accelerometer = exact.specific_force[axis]
                + self.config.accelerometer_bias[axis]
                + self.accelerometer_std * self.normal();
            reading.specific_force[axis] =
                accelerometer.clamp(-accelerometer_full, accelerometer_full);
        }
        reading
    }
}

// The EKF's constants below were tuned by hand on single runs of Fig. 3 and
// Fig. 4 under `cli/scenarios/robustness-realistic.toml` (sensor seed 1):
// the speed's process noise and τ_d's random walk trade the speed estimate's
// noise (which the paper's controller at c_z = 3R amplifies) against how fast
// friction is followed. The studies of docs/results.md use seed 2026.

/// The EKF's trust in the model beyond the sensors' own noise: the
/// accelerometer's predicted reading is off by what the model does not know
/// (friction, masses and inertias known to a few per cent), m/s² per sample.
pub const EKF_ACCELEROMETER_MODEL_ERROR: f64 = 0.05;

/// The slowest IMU accepted, Hz: a balancing robot's pitch falls within a
/// fraction of a second (Table I's time constant √(c_z/g) is 0.16 s), and an
/// IMU read less often than 20 times a second cannot follow it.
pub const MIN_IMU_RATE: f64 = 20.0;

/// The least standard deviation the EKF gives a gyro sample, rad/s, for
/// what its model of the reading leaves out: 0.03 °/s, an MPU-6050's
/// sensitivity to linear acceleration (0.1 °/s/g) at 0.3 g of the robot's
/// own accelerations. A gyro better than that is trusted no more than that
/// (the datasheet's noise at 200 Hz, 0.05 °/s, is above it).
pub const EKF_GYRO_MODEL_ERROR: f64 = 5e-4;

/// The bits of the IMU's converter (the MPU-6050's 16).
pub const IMU_BITS: i32 = 16;

/// The standard deviation the EKF gives one gyro sample at `rate` Hz, rad/s:
/// the datasheet's noise, but never below what the reading's quantization
/// (its full scale over 2¹⁵ steps, uniform within one: LSB/√12) and the
/// model of the reading ([`EKF_GYRO_MODEL_ERROR`]) allow. A filter that
/// trusts a perfect gyro perfectly drives its covariance to zero along the
/// pitch rate, where the rounding of f32 makes it indefinite.
#[must_use]
pub fn ekf_gyro_noise(config: &SensorConfig, rate: f64) -> f64 {
    let step = config.gyro_full_scale / f64::from(1_i32 << (IMU_BITS - 1));
    let quantization = step / 12.0_f64.sqrt();
    config
        .gyro_sample_std(rate)
        .max(quantization)
        .max(EKF_GYRO_MODEL_ERROR)
}

/// The EKF's model error in [α̈, v̇, θ̈] as white-noise densities.
pub const EKF_ACCELERATION_NOISE: [f64; 3] = [1.0, 0.1, 0.3];

/// The EKF's random walk of the unknown axle torque τ_d, N m per √s.
pub const EKF_TORQUE_RANDOM_WALK: f64 = 0.5;

/// The EKF's trust in the encoders' heading, rad: their scale R/2b is
/// known to a few per cent, a few hundredths of a radian over a turn.
pub const EKF_ENCODER_HEADING_STD: f64 = 0.05;

/// The EKF's initial standard deviation of τ_d, N m.
pub const EKF_INITIAL_TORQUE_STD: f64 = 1.0;

/// The complementary filter's settings for the sensors `config`: its
/// defaults with the encoders' resolution.
#[must_use]
pub fn complementary_settings(
    config: &SensorConfig,
) -> wip_control::complementary::ComplementarySettings {
    wip_control::complementary::ComplementarySettings {
        encoders: wip_control::estimator::Encoders {
            counts_per_revolution: config.counts_per_revolution,
        },
        ..Default::default()
    }
}

/// The EKF's settings for the sensors `config` read by a loop at
/// `control_rate` Hz: from the sensors' own figures (what the robot's
/// designer reads in the datasheets).
#[must_use]
pub fn ekf_settings(config: &SensorConfig, control_rate: f64) -> wip_control::ekf::EkfSettings {
    let rate = config.imu_rate_for(control_rate);
    let accelerometer = config.accelerometer_sample_std(rate);
    wip_control::ekf::EkfSettings {
        mount: config.mount,
        gyro_noise: ekf_gyro_noise(config, rate),
        accelerometer_noise: (accelerometer * accelerometer
            + EKF_ACCELEROMETER_MODEL_ERROR * EKF_ACCELEROMETER_MODEL_ERROR)
            .sqrt(),
        gyro_full_scale: config.gyro_full_scale,
        accelerometer_full_scale: config.accelerometer_full_scale,
        encoders: wip_control::estimator::Encoders {
            counts_per_revolution: config.counts_per_revolution,
        },
        acceleration_noise: EKF_ACCELERATION_NOISE,
        bias_random_walk: config.gyro_bias_random_walk.max(1e-5),
        torque_random_walk: EKF_TORQUE_RANDOM_WALK,
        encoder_heading_std: EKF_ENCODER_HEADING_STD,
        initial_std: [
            2.0 * DEGREE,
            0.05,
            0.05,
            0.05,
            DEGREE,
            DEGREE,
            DEGREE,
            EKF_INITIAL_TORQUE_STD,
        ],
    }
}

/// The estimator of `kind` for a robot whose controller knows `model`, with
/// the sensors `config` read at `control_rate` Hz, starting at `initial` with
/// the encoders at `counts`: on [`complementary_settings`] or
/// [`ekf_settings`]. In f32 the estimator is built on the model cast to f32
/// with its settings rounded once, and fed through
/// [`SinglePrecisionEstimator`].
pub fn build_estimator(
    kind: EstimatorKind,
    precision: Precision,
    model: &AnyModel,
    config: &SensorConfig,
    control_rate: f64,
    initial: &State,
    counts: [i64; 2],
) -> Result<Box<dyn wip_control::estimator::Estimator>, wip_control::estimator::EstimateError> {
    use wip_control::complementary::ComplementaryFilter;
    use wip_control::ekf::Ekf;
    match kind {
        EstimatorKind::Truth => Err(wip_control::estimator::EstimateError::InvalidSetting(
            InvalidValue {
                name: "estimator",
                value: f64::NAN,
                accepted: "complementary or ekf (truth reads no sensors)",
            },
        )),
        EstimatorKind::Complementary => {
            let settings = complementary_settings(config);
            let params = model.general_params().paper();
            Ok(match precision {
                Precision::F64 => Box::new(ComplementaryFilter::new(
                    &params, settings, initial, counts,
                )?),
                Precision::F32 => {
                    Box::new(SinglePrecisionEstimator::new(ComplementaryFilter::new(
                        &params.cast::<f32>(),
                        settings.cast(),
                        &initial.map(|v| v as f32),
                        counts,
                    )?))
                }
            })
        }
        EstimatorKind::Ekf => {
            let settings = ekf_settings(config, control_rate);
            Ok(match precision {
                Precision::F64 => Box::new(Ekf::with_model(*model, settings, initial, counts)?),
                Precision::F32 => Box::new(SinglePrecisionEstimator::new(Ekf::with_model(
                    model.cast::<f32>(),
                    settings.cast(),
                    &initial.map(|v| v as f32),
                    counts,
                )?)),
            })
        }
    }
}

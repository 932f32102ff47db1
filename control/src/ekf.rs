//! An extended Kalman filter on the emitted model: the prediction runs the
//! derived dynamics, the correction the derived measurement model (the IMU's
//! reading and its Jacobians, `axle_rates`), so that
//! the accelerometer's reading of the robot's own acceleration (false tilt),
//! of the body's rotation at the mount, and of the torques is predicted
//! exactly instead of filtered away.
//!
//! The filter's state is z = [α, α̇, v, θ̇, b_x, b_y, b_z, τ_d, ψ, θ]: the pitch,
//! the three rates, the gyro's bias on each axis of B (a random walk), τ_d, a
//! torque that acts between the body and both wheels beside the motors' (a
//! random walk, N m per wheel). Axle friction is such a torque: it enters the
//! dynamics through g(x) exactly as the motors' do, so the model the filter
//! runs is ẋ = f(x) + g(x)(u + τ_d [1, 1]ᵀ); without τ_d the model would
//! predict the acceleration of a robot without friction, and the filter would
//! tilt its pitch until the accelerometer agreed. ψ is the wheels' mean angle
//! relative to the body, ψ̇ = v/R − α̇: the encoders measure it to within a
//! count at every sample, so that coarse encoders (90 counts a revolution)
//! still hold the speed estimate to the path they count, which their rates
//! differenced over one period (70 rad/s a count at 1 kHz) cannot. θ, the
//! heading, is a state too: predicted from the yaw rate (the gyro's, its bias
//! estimated) and corrected by the encoders' heading R (ψ_r − ψ_l)/2b with
//! the standard deviation `encoder_heading_std`, which stands for their scale
//! R/2b, only as good as the wheel radius and the track are known: the gyro
//! holds the heading through a turn, the encoders hold its drift. The
//! position is [`Odometry`]'s distance rolled along that heading.
//!
//! The accelerometer's bias is not estimated. In the linearization at rest it
//! is observable only through the dynamics: f_x = −g sin α + b_a, and only the
//! model's pitch dynamics tell α from b_a; an estimate of b_a would therefore
//! absorb every error of the model (friction, the mismatch of the masses and
//! inertias) as a bias. A robot calibrates it at start-up instead.
//!
//! The prediction calls `state_derivative_and_jacobians` once (ẋ, ∂ẋ/∂x and
//! ∂ẋ/∂u from one evaluation of the reduced equations) and the correction
//! `imu_and_jacobians` once (the reading and its Jacobians from one composed
//! kernel). The covariance is propagated as F P Fᵀ through the six rows the
//! transition changes, skipping E's zero entries (F = I + E; its kinematic
//! rows have one or two), on the upper triangle and mirrored. The measurements
//! are processed one scalar at a time (their noises are independent), each
//! over the non-zero entries of its row h: with p = P h and s = hᵀ P h + r,
//! the update P⁺ = P − p pᵀ/s (the Joseph form's value for the optimal gain)
//! is evaluated as P − w wᵀ with w = p/√s, whose entries w_i w_j and w_j w_i
//! are the same number, so that the covariance stays exactly symmetric. No
//! measurement variance is taken below 1024 ε of the predicted reading's
//! variance, so that the update shrinks P along h by at most that factor and
//! its rounding cannot make the covariance indefinite in f32. A non-finite
//! innovation or a non-positive innovation variance is an [`EstimateError`].

use nalgebra::{SMatrix, SVector};
use wip_dynamics::real::convert;
use wip_dynamics::InvalidValue;
use wip_dynamics::{input, state, Dynamics, ImuMount, Model, Params, Real, State, Torques};

use crate::estimator::{
    check_estimate, check_positive, Encoders, Estimate, EstimateError, Estimator, Odometry,
    SensorReading,
};

/// The least measurement variance, in machine epsilons of the predicted
/// reading's variance hᵀ P h (see `Ekf::correct`): 1024 ε, 1.2·10⁻⁴ in f32
/// and 2.3·10⁻¹³ in f64.
const ARITHMETIC_TRUST: f64 = 1024.0;

/// A reading within this fraction of the full scale counts as saturated.
const SATURATION_MARGIN: f64 = 1e-3;

fn square<T: Real>(x: T) -> T {
    x * x
}

/// The number of the filter's states.
pub const EKF_STATES: usize = 10;

/// The index of τ_d in z.
const TORQUE: usize = 7;

/// The index of ψ, the wheels' mean relative angle, in z.
const ANGLE: usize = 8;

/// The index of θ, the heading, in z.
const HEADING: usize = 9;

type Vector<T> = SVector<T, EKF_STATES>;
type Covariance<T> = SMatrix<T, EKF_STATES, EKF_STATES>;

/// The state entries of the full state that the filter's first four states are.
const STATE_OF_FILTER: [usize; 4] = [
    state::PITCH,
    state::PITCH_RATE,
    state::SPEED,
    state::YAW_RATE,
];

/// The measurements' names, in the order they are processed.
pub const MEASUREMENT_NAMES: [&str; 8] = [
    "gyro_x",
    "gyro_y",
    "gyro_z",
    "accel_x",
    "accel_y",
    "accel_z",
    "encoder_mean_angle",
    "encoder_heading",
];

/// The EKF's settings: what it knows of the sensors and how much it trusts the
/// model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EkfSettings<T = f64> {
    /// The IMU's mount on the body.
    pub mount: ImuMount<T>,
    /// The standard deviation of one gyro sample, rad/s (> 0).
    pub gyro_noise: T,
    /// The standard deviation of one accelerometer sample, m/s² (> 0),
    /// including what the model's errors add to the predicted reading.
    pub accelerometer_noise: T,
    /// The gyro's full scale, rad/s (> 0): a reading at it is saturated and
    /// not used.
    pub gyro_full_scale: T,
    /// The accelerometer's full scale, m/s² (> 0): likewise.
    pub accelerometer_full_scale: T,
    /// The encoders.
    pub encoders: Encoders,
    /// The model's error in the accelerations [α̈, v̇, θ̈] as white noise
    /// densities, [rad/s², m/s², rad/s²] per √Hz (> 0).
    pub acceleration_noise: [T; 3],
    /// The gyro bias's random walk, rad/s per √s (> 0).
    pub bias_random_walk: T,
    /// The random walk of τ_d, the unknown torque at each wheel, N m per √s (> 0).
    pub torque_random_walk: T,
    /// The standard deviation of the encoders' heading R (ψ_r − ψ_l)/2b, rad
    /// (> 0): their scale's uncertainty over the turns of a run.
    pub encoder_heading_std: T,
    /// The initial standard deviations of [α, α̇, v, θ̇, b_x, b_y, b_z, τ_d] (> 0;
    /// ψ's is one count).
    pub initial_std: [T; 8],
}

impl<T: Real> EkfSettings<T> {
    /// The settings in another precision, each value rounded once (to
    /// nearest into f32).
    #[must_use]
    pub fn cast<U: Real>(&self) -> EkfSettings<U> {
        let c = convert::<T, U>;
        EkfSettings {
            mount: self.mount.cast(),
            gyro_noise: c(self.gyro_noise),
            accelerometer_noise: c(self.accelerometer_noise),
            gyro_full_scale: c(self.gyro_full_scale),
            accelerometer_full_scale: c(self.accelerometer_full_scale),
            encoders: self.encoders,
            acceleration_noise: self.acceleration_noise.map(c),
            bias_random_walk: c(self.bias_random_walk),
            torque_random_walk: c(self.torque_random_walk),
            encoder_heading_std: c(self.encoder_heading_std),
            initial_std: self.initial_std.map(c),
        }
    }
}

/// The EKF (see the module documentation), on the paper's model (`M =
/// Model`, the default) or on any other [`Dynamics`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ekf<M = Model, T = f64> {
    model: M,
    settings: EkfSettings<T>,
    /// The filter's state z.
    z: Vector<T>,
    /// Its covariance.
    covariance: Covariance<T>,
    odometry: Odometry<T>,
    /// ∂ψ̇/∂z: constant, the wheels' rates are linear in (α̇, v, θ̇).
    angle_row: [T; 4],
    /// The heading and the counts' difference at start, and R/2b.
    heading_origin: (T, i64, T),
}

impl<T: Real> Ekf<Model<T>, T> {
    /// A filter for the robot `params` that starts at `initial` (its bias
    /// estimate at zero) with the encoders at `counts`.
    pub fn new(
        params: &Params<T>,
        settings: EkfSettings<T>,
        initial: &State<T>,
        counts: [i64; 2],
    ) -> Result<Ekf<Model<T>, T>, EstimateError> {
        let model = Model::new(params).map_err(EstimateError::InvalidSetting)?;
        Ekf::with_model(model, settings, initial, counts)
    }
}

impl<T: Real, M: Dynamics<T>> Ekf<M, T> {
    /// A filter on `model` that starts at `initial` (its bias estimate at
    /// zero) with the encoders at `counts`.
    pub fn with_model(
        model: M,
        settings: EkfSettings<T>,
        initial: &State<T>,
        counts: [i64; 2],
    ) -> Result<Ekf<M, T>, EstimateError> {
        let params = model.general_params().paper();
        ImuMount::new(settings.mount.x.to_f64(), settings.mount.z.to_f64()).map_err(|e| {
            EstimateError::InvalidSetting(InvalidValue {
                name: if e.name == "x" {
                    "ekf.mount.x"
                } else {
                    "ekf.mount.z"
                },
                value: e.value,
                accepted: "finite, within 10 m of the axle",
            })
        })?;
        check_positive(
            "ekf.gyro_noise",
            settings.gyro_noise,
            "finite and > 0 rad/s",
        )?;
        check_positive(
            "ekf.accelerometer_noise",
            settings.accelerometer_noise,
            "finite and > 0 m/s^2",
        )?;
        for value in settings.acceleration_noise {
            check_positive("ekf.acceleration_noise", value, "finite and > 0")?;
        }
        check_positive(
            "ekf.bias_random_walk",
            settings.bias_random_walk,
            "finite and > 0 rad/s per sqrt(s)",
        )?;
        check_positive(
            "ekf.encoder_heading_std",
            settings.encoder_heading_std,
            "finite and > 0 rad",
        )?;
        check_positive(
            "ekf.torque_random_walk",
            settings.torque_random_walk,
            "finite and > 0 N m per sqrt(s)",
        )?;
        for value in settings.initial_std {
            check_positive("ekf.initial_std", value, "finite and > 0")?;
        }
        settings.encoders.validate()?;
        for value in initial.iter() {
            if !value.is_finite() {
                return Err(EstimateError::NonFiniteEstimate {
                    name: "initial",
                    value: value.to_f64(),
                });
            }
        }
        let mut z = Vector::zeros();
        for (k, index) in STATE_OF_FILTER.iter().enumerate() {
            z[k] = initial[*index];
        }
        let quantum = T::constant(settings.encoders.radians_per_count());
        z[ANGLE] = mean_angle(counts, quantum);
        z[HEADING] = initial[state::YAW];
        let covariance = Covariance::from_diagonal(&Vector::from_fn(|i, _| match i {
            ANGLE => quantum * quantum,
            // The heading starts where the encoders' does: known.
            HEADING => quantum * quantum,
            _ => settings.initial_std[i] * settings.initial_std[i],
        }));
        let mut angle_row = [T::constant(0.0); 4];
        for (k, index) in STATE_OF_FILTER.iter().enumerate() {
            let mut unit = State::<T>::zeros();
            unit[*index] = T::constant(1.0);
            let rates = model.axle_rates(&unit);
            angle_row[k] = T::constant(0.5) * (rates[input::RIGHT] + rates[input::LEFT]);
        }
        let heading_origin = (
            initial[state::YAW],
            counts[0] - counts[1],
            params.r / (T::constant(2.0) * params.b),
        );
        Ok(Ekf {
            model,
            settings,
            z,
            covariance,
            odometry: Odometry::new(&params, &settings.encoders, initial, counts),
            angle_row,
            heading_origin,
        })
    }

    /// The filter's covariance of [α, α̇, v, θ̇, b_x, b_y, b_z, τ_d].
    #[must_use]
    pub fn covariance(&self) -> &Covariance<T> {
        &self.covariance
    }

    /// The full state from the filter's state and the odometry.
    fn full_state(&self, z: &Vector<T>) -> State<T> {
        let (x, y) = self.odometry.position();
        State::<T>::from([x, y, z[HEADING], z[0], z[1], z[2], z[3]])
    }

    /// The torques acting between body and wheels: the motors' and τ_d.
    fn acting(&self, applied: &Torques<T>) -> Torques<T> {
        applied + Torques::<T>::repeat(self.z[TORQUE])
    }

    /// The prediction over `period` with the torques `applied`.
    fn predict(&mut self, applied: &Torques<T>, period: T) {
        let x = self.full_state(&self.z);
        let acting = self.acting(applied);
        let (rate, a, b) = self.model.state_derivative_and_jacobians(&x, &acting);
        // The transition F = I + E, E non-zero in the rows of α, α̇, v, θ̇ and
        // ψ only, over the columns of α, α̇, v, θ̇ and τ_d.
        let mut step = [[T::constant(0.0); 5]; 6];
        for (i, row) in STATE_OF_FILTER.iter().enumerate() {
            for (j, column) in STATE_OF_FILTER.iter().enumerate() {
                step[i][j] = period * a[(*row, *column)];
            }
            step[i][4] = period * (b[(*row, 0)] + b[(*row, 1)]);
        }
        for (j, entry) in step[4].iter_mut().take(4).enumerate() {
            *entry = period * self.angle_row[j];
        }
        step[5][3] = period;
        let angle_rate_before = self.angle_rate();
        let yaw_rate_before = self.z[3];
        let accelerations = [
            rate[state::PITCH_RATE],
            rate[state::SPEED],
            rate[state::YAW_RATE],
        ];
        let pitch_step = period * self.z[1] + T::constant(0.5) * period * period * accelerations[0];
        self.z[0] += pitch_step;
        for (k, acceleration) in accelerations.iter().enumerate() {
            self.z[1 + k] += period * *acceleration;
        }
        // ψ and θ by the trapezoid rule on their rates, linear in the rates.
        let angle_step = T::constant(0.5) * period * (angle_rate_before + self.angle_rate());
        self.z[ANGLE] += angle_step;
        let heading_step = T::constant(0.5) * period * (yaw_rate_before + self.z[3]);
        self.z[HEADING] += heading_step;
        propagate(&mut self.covariance, &step);
        // White-noise accelerations: the pitch and its rate get the discrete
        // model's (dt³/3, dt²/2, dt) blocks; the speed and the yaw rate dt.
        let pitch = square(self.settings.acceleration_noise[0]);
        let cross = pitch * period * period / T::constant(2.0);
        self.covariance[(0, 0)] += pitch * period * period * period / T::constant(3.0);
        self.covariance[(0, 1)] += cross;
        self.covariance[(1, 0)] += cross;
        self.covariance[(1, 1)] += pitch * period;
        self.covariance[(2, 2)] += square(self.settings.acceleration_noise[1]) * period;
        self.covariance[(3, 3)] += square(self.settings.acceleration_noise[2]) * period;
        for i in 4..TORQUE {
            self.covariance[(i, i)] += square(self.settings.bias_random_walk) * period;
        }
        self.covariance[(TORQUE, TORQUE)] += square(self.settings.torque_random_walk) * period;
    }

    /// ψ̇ = v/R − α̇ at the filter's state.
    fn angle_rate(&self) -> T {
        (0..4).fold(T::zero(), |sum, k| sum + self.angle_row[k] * self.z[k])
    }

    /// One scalar measurement: the innovation `innovation`, its row h (the
    /// entries `values` at the filter's states `columns`, in increasing order;
    /// every other entry zero) and its noise variance `variance`.
    fn correct<const N: usize>(
        &mut self,
        measurement: &'static str,
        innovation: T,
        columns: [usize; N],
        values: [T; N],
        variance: T,
    ) -> Result<(), EstimateError> {
        if !innovation.is_finite() {
            return Err(EstimateError::NonFiniteInnovation {
                measurement,
                value: innovation.to_f64(),
            });
        }
        // p = P h over h's non-zero entries only (a gyro's row is zero at
        // α̇ or v, and some are zero at α).
        let zero = T::constant(0.0);
        let mut p = [zero; EKF_STATES];
        for (column, value) in columns.iter().zip(values) {
            if value != zero {
                for (pi, entry) in p.iter_mut().zip(&self.covariance.data.0[*column]) {
                    *pi += *entry * value;
                }
            }
        }
        let mut predicted = zero;
        for (column, value) in columns.iter().zip(values) {
            predicted += p[*column] * value;
        }
        // The arithmetic's floor: a measurement is never trusted beyond
        // ARITHMETIC_TRUST ε of the prediction's own variance, so that the
        // update shrinks the covariance along h by at most that factor and
        // the update's rounding (ε of P's entries) cannot make it
        // indefinite, in f32 as in f64.
        let floor = predicted * T::constant(ARITHMETIC_TRUST * T::EPSILON);
        let variance = variance.max(floor);
        let s = predicted + variance;
        if !(s.is_finite() && s > T::constant(0.0)) {
            return Err(EstimateError::SingularInnovation {
                measurement,
                variance: s.to_f64(),
            });
        }
        // One division and one square root, not one per state.
        let reciprocal = T::constant(1.0) / s;
        let gain = innovation * reciprocal;
        for (zi, pi) in self.z.iter_mut().zip(&p) {
            *zi += *pi * gain;
        }
        // P − p pᵀ/s as P − w wᵀ with w = p/√s: each entry's product w_i w_j
        // is the same number as its mirror's, so the covariance stays exactly
        // symmetric, and the update runs down whole columns.
        let root = reciprocal.sqrt();
        let w = p.map(|pi| pi * root);
        for (column, scale) in self.covariance.data.0.iter_mut().zip(&w) {
            for (entry, wi) in column.iter_mut().zip(&w) {
                *entry -= *wi * *scale;
            }
        }
        Ok(())
    }
}

/// The rows of z in which F = I + E differs from the identity.
const STEP_ROWS: [usize; 6] = [0, 1, 2, 3, ANGLE, HEADING];
/// The columns of z in which E is non-zero.
const STEP_COLUMNS: [usize; 5] = [0, 1, 2, 3, TORQUE];

/// The wheels' mean relative angle from the counts, centred in the count.
fn mean_angle<T: Real>(counts: [i64; 2], quantum: T) -> T {
    T::constant(0.5 * (counts[0] + counts[1]) as f64 + 0.5) * quantum
}

/// P ← F P Fᵀ for F = I + E with E non-zero in the rows [`STEP_ROWS`] over
/// the columns [`STEP_COLUMNS`] (`step[i][j]`), in place: F P = P + E P
/// changes the rows STEP_ROWS, then (F P) Fᵀ = F P + (F P) Eᵀ the columns
/// STEP_ROWS, of which only the upper triangle is kept and then mirrored, so
/// that the result is exactly symmetric. Both products combine whole columns
/// ([`combine_columns`]), skipping E's zero entries (its rows of α, ψ and θ
/// have one or two non-zero entries): about 380 multiplications instead of
/// the 2 × 1000 of two dense 10×10 products, and bit for bit the dense
/// products' result.
fn propagate<T: Real>(p: &mut Covariance<T>, step: &[[T; 5]; 6]) {
    // P's columns, P[(i, j)] being `columns[j][i]`.
    let columns = &mut p.data.0;
    // G = E P over the rows STEP_ROWS: by symmetry P's row STEP_COLUMNS[k]
    // is its column.
    let zero = T::constant(0.0);
    let mut g = [[zero; EKF_STATES]; 6];
    combine_columns(&mut g, columns, step);
    // F P: the rows STEP_ROWS, every column.
    for (g_row, row) in g.iter().zip(STEP_ROWS) {
        for (column, gj) in columns.iter_mut().zip(g_row) {
            column[row] += *gj;
        }
    }
    // (F P) Eᵀ over the columns STEP_ROWS, all from F P before any of them is
    // added. Only their entries (i, row) with i ≤ row are kept: the mirror
    // overwrites the others, which are computed only because whole columns
    // vectorize.
    let mut h = [[zero; EKF_STATES]; 6];
    combine_columns(&mut h, columns, step);
    for (h_column, row) in h.iter().zip(STEP_ROWS) {
        for (entry, hi) in columns[row].iter_mut().zip(h_column) {
            *entry += *hi;
        }
    }
    mirror(p);
}

/// Adds to each row r of `sums` Σ_k E[r][k] c_k, c_k the column
/// `columns[STEP_COLUMNS[k]]`, skipping E's zero entries, in the order of k.
/// Called on zeros, each sum is bit for bit a dense product's (a sum that
/// starts from zero keeps its first term's value). Inlined always: left to
/// the compiler, the update takes about 150 instructions more (callgrind,
/// `examples/estimator_loop.rs`).
#[inline(always)]
fn combine_columns<T: Real>(
    sums: &mut [[T; EKF_STATES]; 6],
    columns: &[[T; EKF_STATES]; EKF_STATES],
    step: &[[T; 5]; 6],
) {
    let zero = T::constant(0.0);
    for (sum, e_row) in sums.iter_mut().zip(step) {
        for (e, column) in e_row.iter().zip(STEP_COLUMNS) {
            if *e != zero {
                for (entry, c) in sum.iter_mut().zip(&columns[column]) {
                    *entry += *e * *c;
                }
            }
        }
    }
}

/// Copies the upper triangle of `p` onto its lower one, so that `p` is
/// exactly symmetric.
fn mirror<T: Real>(p: &mut Covariance<T>) {
    let columns = &mut p.data.0;
    for j in 1..EKF_STATES {
        let (before, rest) = columns.split_at_mut(j);
        // P[(j, i)] = P[(i, j)] for i < j.
        for (column_i, p_ij) in before.iter_mut().zip(&rest[0]) {
            column_i[j] = *p_ij;
        }
    }
}

impl<T: Real, M: Dynamics<T>> Estimator<T> for Ekf<M, T> {
    fn update(
        &mut self,
        reading: &SensorReading<T>,
        applied: &Torques<T>,
        period: T,
    ) -> Result<Estimate<T>, EstimateError> {
        check_positive("period", period, "finite and > 0 s")?;
        self.predict(applied, period);
        let x = self.full_state(&self.z);
        if let Some(imu) = &reading.imu {
            let mount = self.settings.mount;
            let acting = self.acting(applied);
            let (predicted, by_state, by_input) = self.model.imu_and_jacobians(&mount, &x, &acting);
            let predicted = predicted.to_array();
            let measured = imu.to_array();
            // The rows are linearized once, at the prediction.
            let bias = [self.z[4], self.z[5], self.z[6]];
            for i in 0..6 {
                // A saturated reading says only that the truth is beyond the
                // full scale: it is not used (a NaN still is, and fails).
                let full_scale = if i < 3 {
                    self.settings.gyro_full_scale
                } else {
                    self.settings.accelerometer_full_scale
                };
                if measured[i].abs() >= full_scale * T::constant(1.0 - SATURATION_MARGIN) {
                    continue;
                }
                let mut row = [T::constant(0.0); 5];
                for (entry, column) in row.iter_mut().zip(STATE_OF_FILTER) {
                    *entry = by_state[(i, column)];
                }
                let torque = by_input[(i, 0)] + by_input[(i, 1)];
                let name = MEASUREMENT_NAMES[i];
                if i < 3 {
                    let variance = square(self.settings.gyro_noise);
                    let innovation = measured[i] - (predicted[i] + bias[i]);
                    let values = [row[0], row[1], row[2], row[3], T::constant(1.0), torque];
                    self.correct(
                        name,
                        innovation,
                        [0, 1, 2, 3, 4 + i, TORQUE],
                        values,
                        variance,
                    )?;
                } else {
                    let variance = square(self.settings.accelerometer_noise);
                    let innovation = measured[i] - predicted[i];
                    let values = [row[0], row[1], row[2], row[3], torque];
                    self.correct(name, innovation, [0, 1, 2, 3, TORQUE], values, variance)?;
                }
            }
        }
        let quantum = T::constant(self.settings.encoders.radians_per_count());
        // The mean angle: each count's floor leaves an error uniform on
        // [0, Δ), centred by half a count, variance Δ²/12 per wheel.
        let measured = mean_angle(reading.encoder_counts, quantum);
        self.correct(
            MEASUREMENT_NAMES[6],
            measured - self.z[ANGLE],
            [ANGLE],
            [T::constant(1.0)],
            quantum * quantum / T::constant(24.0),
        )?;
        // The encoders' heading: R (ψ_r − ψ_l)/2b from the start, its
        // quantization (Δ²/6 of the difference) beside its scale's uncertainty.
        let (origin, difference, scale) = self.heading_origin;
        let counted = reading.encoder_counts[0] - reading.encoder_counts[1] - difference;
        let encoder_heading = origin + scale * T::constant(counted as f64) * quantum;
        let quantization = scale * quantum;
        self.correct(
            MEASUREMENT_NAMES[7],
            encoder_heading - self.z[HEADING],
            [HEADING],
            [T::constant(1.0)],
            square(self.settings.encoder_heading_std)
                + quantization * quantization / T::constant(6.0),
        )?;
        self.odometry
            .advance_to_heading(reading.encoder_counts, self.z[0], self.z[HEADING]);
        let estimate = Estimate {
            state: self.full_state(&self.z),
            gyro_bias: [self.z[4], self.z[5], self.z[6]],
        };
        check_estimate(&estimate)?;
        Ok(estimate)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// F P Fᵀ as two dense products of nalgebra, P + E P then (F P) + (F P) Eᵀ,
    /// mirrored: what `propagate` computes without E's zeros.
    fn two_dense_products<T: Real>(p: &mut Covariance<T>, step: &[[T; 5]; 6]) {
        let e = SMatrix::<T, 6, 5>::from_fn(|r, k| step[r][k]);
        let rows_before = SMatrix::<T, 5, EKF_STATES>::from_fn(|k, j| p[(STEP_COLUMNS[k], j)]);
        let e_p = e * rows_before;
        for (r, row) in STEP_ROWS.iter().enumerate() {
            for j in 0..EKF_STATES {
                p[(*row, j)] += e_p[(r, j)];
            }
        }
        let columns_before = SMatrix::<T, EKF_STATES, 5>::from_fn(|i, k| p[(i, STEP_COLUMNS[k])]);
        let f_p_e = columns_before * e.transpose();
        for (r, row) in STEP_ROWS.iter().enumerate() {
            for i in 0..EKF_STATES {
                p[(i, *row)] += f_p_e[(i, r)];
            }
        }
        mirror(p);
    }

    fn bit_for_bit<T: Real>() {
        // E in the filter's pattern: α's row one entry, ψ's two, θ's one; the
        // rows of α̇, v and θ̇ full but for a zero.
        let mut step = [[T::constant(0.0); 5]; 6];
        for (i, row) in step.iter_mut().enumerate().skip(1).take(3) {
            for (j, e) in row.iter_mut().enumerate() {
                *e = T::constant(0.013 * (1.0 + i as f64) - 0.0031 * j as f64);
            }
        }
        step[2][3] = T::constant(0.0);
        step[0][1] = T::constant(0.001);
        step[4][1] = T::constant(-0.001);
        step[4][2] = T::constant(0.001 / 0.07);
        step[5][3] = T::constant(0.001);
        let m = Covariance::<T>::from_fn(|i, j| {
            T::constant(1.0 / (1.0 + i as f64 + j as f64) + 0.1 * ((i * 7 + j * 3) % 5) as f64)
        });
        let p = m * m.transpose();
        let mut reference = p;
        two_dense_products(&mut reference, &step);
        let mut fast = p;
        propagate(&mut fast, &step);
        assert_eq!(fast, reference);
    }

    #[test]
    fn propagate_is_bit_for_bit_the_two_dense_products_it_replaces_in_f64_and_f32() {
        bit_for_bit::<f64>();
        bit_for_bit::<f32>();
    }

    #[test]
    fn propagate_equals_the_dense_product() {
        let mut step = [[0.0; 5]; 6];
        for (i, row) in step.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e = 0.01 * (1.0 + i as f64) - 0.003 * j as f64;
            }
        }
        let mut f = Covariance::<f64>::identity();
        for (row, entries) in STEP_ROWS.iter().zip(&step) {
            for (e, column) in entries.iter().zip(STEP_COLUMNS) {
                f[(*row, column)] += e;
            }
        }
        let m = Covariance::from_fn(|i, j| 1.0 / (1.0 + i as f64 + j as f64));
        let p = m * m.transpose();
        let dense = f * p * f.transpose();
        let mut fast = p;
        propagate(&mut fast, &step);
        assert_eq!(
            fast,
            fast.transpose(),
            "the propagated covariance is exactly symmetric"
        );
        assert!(
            (dense - fast).amax() <= 1e-15 * dense.amax(),
            "{}",
            (dense - fast).amax()
        );
    }
}

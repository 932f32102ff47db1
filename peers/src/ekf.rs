//! The EKF's update as it was before the composed kernels: the prediction
//! calls `state_derivative`, then `jacobians`, at the same point, and the
//! correction `imu`, then `imu_jacobians`; the covariance is propagated as a
//! full F P Fᵀ and symmetrized, and every scalar measurement updates it in the
//! Joseph form P − k pᵀ − p kᵀ + s k kᵀ over a dense row h. Kept, unchanged in
//! its arithmetic, as the benchmark's peer of `wip_control::ekf::Ekf`
//! (`sim/benches/estimators.rs`); it calls the same emitted functions, so
//! what it measures is the filter's own work and its calls, not an older
//! kernel.

use nalgebra::{SMatrix, SVector};
use wip_control::ekf::{EkfSettings, EKF_STATES, MEASUREMENT_NAMES};
use wip_control::estimator::{
    check_estimate, check_positive, Estimate, EstimateError, Estimator, Odometry, SensorReading,
};
use wip_dynamics::{input, state, Dynamics, Real, State, Torques};

const ARITHMETIC_TRUST: f64 = 1024.0;
const SATURATION_MARGIN: f64 = 1e-3;
const TORQUE: usize = 7;
const ANGLE: usize = 8;
const HEADING: usize = 9;

type Vector<T> = SVector<T, EKF_STATES>;
type Covariance<T> = SMatrix<T, EKF_STATES, EKF_STATES>;

const STATE_OF_FILTER: [usize; 4] = [
    state::PITCH,
    state::PITCH_RATE,
    state::SPEED,
    state::YAW_RATE,
];

fn square<T: Real>(x: T) -> T {
    x * x
}

/// The EKF as it was (see the module documentation), on any [`Dynamics`].
#[derive(Clone, Copy, Debug)]
pub struct SeparateKernelsEkf<M, T: Real = f64> {
    model: M,
    settings: EkfSettings<T>,
    z: Vector<T>,
    covariance: Covariance<T>,
    odometry: Odometry<T>,
    angle_row: [T; 4],
    heading_origin: (T, i64, T),
}

impl<T: Real, M: Dynamics<T>> SeparateKernelsEkf<M, T> {
    /// The filter on `model`, started as `wip_control::ekf::Ekf::with_model`
    /// starts (the settings are taken as valid: build an `Ekf` with them first).
    #[must_use]
    pub fn with_model(
        model: M,
        settings: EkfSettings<T>,
        initial: &State<T>,
        counts: [i64; 2],
    ) -> SeparateKernelsEkf<M, T> {
        let params = model.general_params().paper();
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
        SeparateKernelsEkf {
            model,
            settings,
            z,
            covariance,
            odometry: Odometry::new(&params, &settings.encoders, initial, counts),
            angle_row,
            heading_origin,
        }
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
        let rate = self.model.state_derivative(&x, &acting);
        let (a, b) = self.model.jacobians(&x, &acting);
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
        let mut noise = Covariance::zeros();
        // White-noise accelerations: the pitch and its rate get the discrete
        // model's (dt³/3, dt²/2, dt) blocks; the speed and the yaw rate dt.
        let pitch = square(self.settings.acceleration_noise[0]);
        noise[(0, 0)] = pitch * period * period * period / T::constant(3.0);
        noise[(0, 1)] = pitch * period * period / T::constant(2.0);
        noise[(1, 0)] = noise[(0, 1)];
        noise[(1, 1)] = pitch * period;
        noise[(2, 2)] = square(self.settings.acceleration_noise[1]) * period;
        noise[(3, 3)] = square(self.settings.acceleration_noise[2]) * period;
        for i in 4..TORQUE {
            noise[(i, i)] = square(self.settings.bias_random_walk) * period;
        }
        noise[(TORQUE, TORQUE)] = square(self.settings.torque_random_walk) * period;
        self.covariance = propagate(&self.covariance, &step) + noise;
        self.symmetrize();
    }

    /// ψ̇ = v/R − α̇ at the filter's state.
    fn angle_rate(&self) -> T {
        (0..4).fold(T::zero(), |sum, k| sum + self.angle_row[k] * self.z[k])
    }

    fn symmetrize(&mut self) {
        let transpose = self.covariance.transpose();
        self.covariance = (self.covariance + transpose) * T::constant(0.5);
    }

    /// One scalar measurement: the innovation `innovation`, its row `h` and its
    /// noise variance `variance`, in the Joseph form.
    fn correct(
        &mut self,
        measurement: &'static str,
        innovation: T,
        h: &Vector<T>,
        variance: T,
    ) -> Result<(), EstimateError> {
        if !innovation.is_finite() {
            return Err(EstimateError::NonFiniteInnovation {
                measurement,
                value: innovation.to_f64(),
            });
        }
        let p = self.covariance * h;
        let predicted = h.dot(&p);
        // The arithmetic's floor: a measurement is never trusted beyond
        // ARITHMETIC_TRUST ε of the prediction's own variance, so that the
        // update shrinks the covariance along h by at most that factor and
        // the rank-two update's rounding (ε of P's entries) cannot make it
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
        let k = p / s;
        self.z += k * innovation;
        // The Joseph form's rank-two update, on the upper triangle, mirrored:
        // the covariance stays exactly symmetric.
        for i in 0..EKF_STATES {
            for j in i..EKF_STATES {
                let entry = self.covariance[(i, j)] - k[i] * p[j] - p[i] * k[j] + s * k[i] * k[j];
                self.covariance[(i, j)] = entry;
                self.covariance[(j, i)] = entry;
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

/// F P Fᵀ for F = I + E with E non-zero in the rows [`STEP_ROWS`] over the
/// columns [`STEP_COLUMNS`] (`step[i][j]`): 2 × 300 products instead of the
/// 2 × 1000 of two dense 10×10 products.
fn propagate<T: Real>(p: &Covariance<T>, step: &[[T; 5]; 6]) -> Covariance<T> {
    // F P = P + E P: the rows of STEP_ROWS change.
    let mut fp = *p;
    for (row, entries) in STEP_ROWS.iter().zip(step) {
        for j in 0..EKF_STATES {
            let mut sum = T::constant(0.0);
            for (e, column) in entries.iter().zip(STEP_COLUMNS) {
                sum += *e * p[(column, j)];
            }
            fp[(*row, j)] += sum;
        }
    }
    // (F P) Fᵀ = F P + (F P) Eᵀ: the columns of STEP_ROWS change.
    let mut out = fp;
    for i in 0..EKF_STATES {
        for (row, entries) in STEP_ROWS.iter().zip(step) {
            let mut sum = T::constant(0.0);
            for (e, column) in entries.iter().zip(STEP_COLUMNS) {
                sum += fp[(i, column)] * *e;
            }
            out[(i, *row)] += sum;
        }
    }
    out
}

impl<T: Real, M: Dynamics<T>> Estimator<T> for SeparateKernelsEkf<M, T> {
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
            let predicted = self.model.imu(&mount, &x, &acting).to_array();
            let (by_state, by_input) = self.model.imu_jacobians(&mount, &x, &acting);
            let measured = imu.to_array();
            // The rows are linearized once, at the prediction.
            let bias = [self.z[4], self.z[5], self.z[6]];
            for i in 0..6 {
                let mut h = Vector::zeros();
                for (k, column) in STATE_OF_FILTER.iter().enumerate() {
                    h[k] = by_state[(i, *column)];
                }
                h[TORQUE] = by_input[(i, 0)] + by_input[(i, 1)];
                let (expected, variance, full_scale) = if i < 3 {
                    h[4 + i] = T::constant(1.0);
                    (
                        predicted[i] + bias[i],
                        square(self.settings.gyro_noise),
                        self.settings.gyro_full_scale,
                    )
                } else {
                    (
                        predicted[i],
                        square(self.settings.accelerometer_noise),
                        self.settings.accelerometer_full_scale,
                    )
                };
                // A saturated reading says only that the truth is beyond the
                // full scale: it is not used (a NaN still is, and fails).
                if measured[i].abs() >= full_scale * T::constant(1.0 - SATURATION_MARGIN) {
                    continue;
                }
                self.correct(MEASUREMENT_NAMES[i], measured[i] - expected, &h, variance)?;
            }
        }
        let quantum = T::constant(self.settings.encoders.radians_per_count());
        // The mean angle: each count's floor leaves an error uniform on
        // [0, Δ), centred by half a count, variance Δ²/12 per wheel.
        let mut h = Vector::zeros();
        h[ANGLE] = T::constant(1.0);
        let measured = mean_angle(reading.encoder_counts, quantum);
        self.correct(
            MEASUREMENT_NAMES[6],
            measured - self.z[ANGLE],
            &h,
            quantum * quantum / T::constant(24.0),
        )?;
        // The encoders' heading: R (ψ_r − ψ_l)/2b from the start, its
        // quantization (Δ²/6 of the difference) beside its scale's uncertainty.
        let (origin, difference, scale) = self.heading_origin;
        let counted = reading.encoder_counts[0] - reading.encoder_counts[1] - difference;
        let encoder_heading = origin + scale * T::constant(counted as f64) * quantum;
        let mut h = Vector::zeros();
        h[HEADING] = T::constant(1.0);
        let quantization = scale * quantum;
        self.correct(
            MEASUREMENT_NAMES[7],
            encoder_heading - self.z[HEADING],
            &h,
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

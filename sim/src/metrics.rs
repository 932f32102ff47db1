//! A run's metrics: what `summary.json` and a study record of each run
//! (final state, max |α|, max |τ|, control effort, settling times, the
//! safety layer's counts, the estimator's errors, and for a position law ρ's
//! approach and its Lyapunov function), and the observers that compute them
//! from every sample, whatever the output rate.

use serde::Serialize;
use wip_control::position::polar;
use wip_control::safety::SafetyLimits;
use wip_dynamics::{state, State};

use crate::controller::ControllerKind;
use crate::plant::{Imperfections, PARAMETER_NAMES};
use crate::sensors::EstimatorKind;
use crate::simulate::{Sample, STATE_NAMES};

/// A run's metrics, as written to `summary.json`.
#[derive(Clone, Debug, Serialize)]
pub struct Metrics {
    /// The run's name.
    pub name: String,
    /// Which controller ran: `"velocity"`, `"lqr"`, `"position"` or `"parking"`.
    pub controller: ControllerKind,
    /// Simulated time, s.
    pub horizon_s: f64,
    /// When the run ended, s: the horizon, or the time of the fault.
    pub end_time_s: f64,
    /// Controller sample period, s.
    pub sample_period_s: f64,
    /// The rate of the CSV rows, Hz.
    pub output_rate_hz: f64,
    /// The state at the end, by name.
    pub final_state: std::collections::BTreeMap<&'static str, f64>,
    /// max |α| over the run, rad.
    pub max_abs_alpha_rad: f64,
    /// max |α_r| over the run, rad.
    pub max_abs_alpha_reference_rad: f64,
    /// The pitch limit α_m (velocity) or α_max (position), rad.
    pub pitch_limit_rad: f64,
    /// The largest torque the motors applied to either wheel, N m.
    pub max_abs_torque_nm: f64,
    /// ∫ (τ_r² + τ_l²) dt of the applied torques, N² m² s.
    pub control_effort: f64,
    /// Samples at which the safety layer saturated a torque.
    pub saturated_samples: u64,
    /// Faults latched by the safety layer (a fault ends the run).
    pub faults: u64,
    /// Samples whose command missed its deadline (loop timing's overruns).
    #[serde(skip_serializing_if = "is_zero")]
    pub overruns: u64,
    /// The charge drawn from the battery, C (with a battery).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub charge_drawn_c: Option<f64>,
    /// The lowest terminal voltage of the battery at a sample, V (with a
    /// battery).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_supply_v: Option<f64>,
    /// The balance-point estimate's correction of the pitch at the end, rad
    /// (when it runs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub balance_offset_rad: Option<f64>,
    /// The fault, in words, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fault: Option<String>,
    /// The safety layer's limits.
    pub safety: SafetySettings,
    /// The plant's imperfections.
    pub imperfections: ImperfectionSettings,
    /// How well the estimator tracked the state, when one ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub estimation: Option<EstimationMetrics>,
    /// What the run's kind of controller measured besides the above.
    #[serde(flatten)]
    pub of_controller: ControllerMetrics,
}

/// How well an estimator tracked the true state over a run (`estimation` in
/// `summary.json`): the pitch error at every sample from the estimator's
/// first reading on, and the pitch gyro's bias error at the end.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct EstimationMetrics {
    /// The estimator (`complementary` or `ekf`).
    pub estimator: EstimatorKind,
    /// RMS of the estimated minus the true pitch, degrees.
    pub pitch_error_rms_deg: f64,
    /// max |estimated − true pitch|, degrees.
    pub pitch_error_max_deg: f64,
    /// The pitch gyro's estimated minus true bias at the end, °/s.
    pub final_gyro_bias_error_deg_s: f64,
    /// max |bias error| from 10 s on (NaN for a shorter run), °/s.
    pub gyro_bias_error_max_after_10_s_deg_s: f64,
    /// The distance between the estimated and the true position of O at the
    /// end (the odometry's drift), m.
    pub final_position_error_m: f64,
    /// The samples the errors are over.
    pub samples: u64,
}

/// The running sums of [`EstimationMetrics`].
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct EstimationErrors {
    pub(crate) squares: f64,
    pub(crate) max: f64,
    pub(crate) samples: u64,
    pub(crate) final_bias_error: f64,
    pub(crate) bias_error_after_10_s: Option<f64>,
    pub(crate) final_position_error: f64,
}

impl EstimationErrors {
    pub(crate) fn add(&mut self, sample: &Sample) {
        if let Some(estimate) = &sample.estimate {
            let error = estimate.state[state::PITCH] - sample.state[state::PITCH];
            self.squares += error * error;
            self.max = self.max.max(error.abs());
            self.samples += 1;
            let bias_error = estimate.pitch_gyro_bias - estimate.true_pitch_gyro_bias;
            self.final_bias_error = bias_error;
            self.final_position_error = (estimate.state[state::X_O] - sample.state[state::X_O])
                .hypot(estimate.state[state::Y_O] - sample.state[state::Y_O]);
            if sample.time >= 10.0 {
                let worst = self.bias_error_after_10_s.unwrap_or(0.0);
                self.bias_error_after_10_s = Some(worst.max(bias_error.abs()));
            }
        }
    }

    pub(crate) fn metrics(&self, estimator: EstimatorKind) -> Option<EstimationMetrics> {
        (estimator != EstimatorKind::Truth).then(|| EstimationMetrics {
            estimator,
            pitch_error_rms_deg: (self.squares / self.samples.max(1) as f64)
                .sqrt()
                .to_degrees(),
            pitch_error_max_deg: self.max.to_degrees(),
            final_gyro_bias_error_deg_s: self.final_bias_error.to_degrees(),
            gyro_bias_error_max_after_10_s_deg_s: self
                .bias_error_after_10_s
                .map_or(f64::NAN, f64::to_degrees),
            final_position_error_m: self.final_position_error,
            samples: self.samples,
        })
    }
}

/// The metrics of one kind of controller, written into `summary.json` beside
/// the common ones under the keys `velocity`, `position`, `approach` and
/// `parking`.
#[derive(Clone, Debug, Serialize)]
#[serde(untagged)]
pub enum ControllerMetrics {
    /// A velocity controller (the paper's or the LQR baseline).
    Velocity {
        /// How the speed and heading settled.
        velocity: VelocityMetrics,
    },
    /// The paper's position controller.
    Position {
        /// The law's own metrics.
        position: PositionMetrics,
        /// How O approached the origin.
        approach: ApproachMetrics,
    },
    /// The parking law.
    Parking {
        /// How O approached the origin.
        approach: ApproachMetrics,
        /// The law's own metrics.
        parking: ParkingMetrics,
    },
}

impl Metrics {
    /// A velocity run's settling metrics.
    #[must_use]
    pub fn velocity(&self) -> Option<&VelocityMetrics> {
        match &self.of_controller {
            ControllerMetrics::Velocity { velocity } => Some(velocity),
            _ => None,
        }
    }

    /// The paper's position law's metrics.
    #[must_use]
    pub fn position(&self) -> Option<&PositionMetrics> {
        match &self.of_controller {
            ControllerMetrics::Position { position, .. } => Some(position),
            _ => None,
        }
    }

    /// How O approached the origin, in a run of either position law.
    #[must_use]
    pub fn approach(&self) -> Option<&ApproachMetrics> {
        match &self.of_controller {
            ControllerMetrics::Position { approach, .. }
            | ControllerMetrics::Parking { approach, .. } => Some(approach),
            ControllerMetrics::Velocity { .. } => None,
        }
    }

    /// The parking law's metrics.
    #[must_use]
    pub fn parking(&self) -> Option<&ParkingMetrics> {
        match &self.of_controller {
            ControllerMetrics::Parking { parking, .. } => Some(parking),
            _ => None,
        }
    }
}

/// The distances of [`ApproachMetrics`]' settling times, m.
pub const APPROACH_BANDS: [f64; 3] = [0.05, 0.01, 0.001];

/// How O approached the origin in a position run (either law), from every
/// sample.
#[derive(Clone, Debug, Serialize)]
pub struct ApproachMetrics {
    /// ρ(t₀), m.
    pub rho_initial: f64,
    /// The largest ρ, m.
    pub rho_peak: f64,
    /// The time of the peak, s.
    pub rho_peak_time_s: f64,
    /// ρ at the end, m.
    pub rho_final: f64,
    /// ρ at t = 35 s (Fig. 7's horizon), m, if the run got there.
    pub rho_at_35_s: Option<f64>,
    /// The earliest time after which ρ < 0.05 m at every later sample, s.
    pub below_5_cm_from_s: Option<f64>,
    /// The earliest time after which ρ < 0.01 m at every later sample, s.
    pub below_1_cm_from_s: Option<f64>,
    /// The earliest time after which ρ < 1 mm at every later sample, s.
    pub below_1_mm_from_s: Option<f64>,
}

/// Builds [`ApproachMetrics`] one sample at a time.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Approach {
    pub(crate) rho_initial: Option<f64>,
    pub(crate) rho_peak: f64,
    pub(crate) rho_peak_time: f64,
    pub(crate) rho_final: f64,
    pub(crate) rho_at_35_s: Option<f64>,
    pub(crate) bands: [Settling; 3],
}

impl Approach {
    pub(crate) fn new() -> Approach {
        Approach {
            rho_initial: None,
            rho_peak: f64::NEG_INFINITY,
            rho_peak_time: 0.0,
            rho_final: f64::NAN,
            rho_at_35_s: None,
            bands: [Settling::default(); 3],
        }
    }

    pub(crate) fn observe(&mut self, s: &Sample) {
        let rho = polar(&s.state).0;
        self.rho_initial.get_or_insert(rho);
        if rho > self.rho_peak {
            (self.rho_peak, self.rho_peak_time) = (rho, s.time);
        }
        self.rho_final = rho;
        if self.rho_at_35_s.is_none() && s.time >= 35.0 - 1e-9 {
            self.rho_at_35_s = Some(rho);
        }
        for (band, distance) in self.bands.iter_mut().zip(APPROACH_BANDS) {
            band.observe(s.time, rho < distance);
        }
    }

    pub(crate) fn metrics(&self) -> ApproachMetrics {
        ApproachMetrics {
            rho_initial: self.rho_initial.unwrap_or(f64::NAN),
            rho_peak: self.rho_peak,
            rho_peak_time_s: self.rho_peak_time,
            rho_final: self.rho_final,
            rho_at_35_s: self.rho_at_35_s,
            below_5_cm_from_s: self.bands[0].since,
            below_1_cm_from_s: self.bands[1].since,
            below_1_mm_from_s: self.bands[2].since,
        }
    }
}

/// Metrics of a run of the parking law.
#[derive(Clone, Debug, Serialize)]
pub struct ParkingMetrics {
    /// W of `wip_control::parking` without its δ term at t₀, m²/s².
    pub lyapunov_initial: f64,
    /// The same at the end.
    pub lyapunov_final: f64,
    /// δ̂ at the end, m/s².
    pub acceleration_offset_final: f64,
    /// Updates.
    pub updates: usize,
    /// Updates at which α_r was saturated at ±α_max.
    pub saturated: usize,
    /// Updates at which δ̂ was at its bound.
    pub offset_at_bound: usize,
    /// Root solves that reached the iteration cap.
    pub solver_cap_reached: usize,
    /// The most function evaluations of one root solve.
    pub max_solver_evaluations: usize,
}

/// The safety layer's limits as written to `summary.json` (null = none).
#[derive(Clone, Debug, Serialize)]
pub struct SafetySettings {
    /// τ_max per wheel, N m.
    pub torque_limit_nm: Option<f64>,
    /// The tilt trip, rad.
    pub tilt_limit_rad: f64,
}

/// The plant's imperfections as written to `summary.json` (null = none).
#[derive(Clone, Debug, Serialize)]
pub struct ImperfectionSettings {
    /// Whether every imperfection is off.
    pub all_off: bool,
    /// The motors' limit per wheel, N m.
    pub motor_torque_limit_nm: Option<f64>,
    /// Measurement noise standard deviations by state.
    pub noise_std_dev: std::collections::BTreeMap<&'static str, f64>,
    /// The pitch-rate bias, rad/s.
    pub pitch_rate_bias_rad_s: f64,
    /// The noise generator's seed.
    pub seed: u64,
    /// Measurement delay, samples.
    pub measurement_delay_samples: usize,
    /// Computation delay, s.
    pub computation_delay_s: f64,
    /// Viscous axle friction, N m s/rad.
    pub friction_viscous: f64,
    /// Coulomb axle friction, N m.
    pub friction_coulomb: f64,
    /// The Coulomb term's smoothing rate, rad/s.
    pub friction_coulomb_rate: f64,
    /// The plant's parameters as factors of the controller's, by field.
    pub plant_scale: std::collections::BTreeMap<&'static str, f64>,
    /// The plant's c_x less the design's, m (when not 0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub center_of_mass_offset_m: Option<f64>,
    /// The driver's dead zone, as given (when on).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dead_zone: Option<String>,
    /// The battery, every field (when there is one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub battery: Option<String>,
    /// The loop's jitter, s, and overrun rate (when either is on).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub loop_timing: Option<[f64; 2]>,
    /// The IMU's roll, pitch and yaw on the body, rad (when rotated).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub imu_rotation_rad: Option<[f64; 3]>,
    /// The gears' backlash, every field (when on).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub backlash: Option<String>,
}

fn is_zero(value: &u64) -> bool {
    *value == 0
}

fn finite_or_none(value: f64) -> Option<f64> {
    value.is_finite().then_some(value)
}

impl SafetySettings {
    pub(crate) fn of(limits: &SafetyLimits) -> SafetySettings {
        SafetySettings {
            torque_limit_nm: finite_or_none(limits.torque_limit),
            tilt_limit_rad: limits.tilt_limit,
        }
    }
}

impl ImperfectionSettings {
    pub(crate) fn of(i: &Imperfections) -> ImperfectionSettings {
        ImperfectionSettings {
            all_off: i.is_off(),
            motor_torque_limit_nm: finite_or_none(i.motor_torque_limit),
            noise_std_dev: STATE_NAMES.iter().copied().zip(i.noise.std_dev).collect(),
            pitch_rate_bias_rad_s: i.noise.pitch_rate_bias,
            seed: i.noise.seed,
            measurement_delay_samples: i.measurement_delay_samples,
            computation_delay_s: i.computation_delay,
            friction_viscous: i.friction.viscous,
            friction_coulomb: i.friction.coulomb,
            friction_coulomb_rate: i.friction.coulomb_rate,
            plant_scale: PARAMETER_NAMES.iter().copied().zip(i.plant_scale).collect(),
            center_of_mass_offset_m: (i.center_of_mass_offset != 0.0)
                .then_some(i.center_of_mass_offset),
            dead_zone: (i.dead_zone != crate::plant::DeadZoneSetting::Off)
                .then(|| format!("{:?}", i.dead_zone)),
            battery: i.battery.map(|b| format!("{b:?}")),
            loop_timing: (!i.timing.is_off()).then_some([i.timing.jitter, i.timing.overrun_rate]),
            imu_rotation_rad: (i.imu_rotation != [0.0; 3]).then_some(i.imu_rotation),
            backlash: i.backlash.map(|b| format!("{b:?}")),
        }
    }
}

/// Metrics of a velocity run.
#[derive(Clone, Debug, Serialize)]
pub struct VelocityMetrics {
    /// v_d, m/s.
    pub speed_target: f64,
    /// θ_d, rad.
    pub heading_target: f64,
    /// The earliest time after which |v − v_d| ≤ `speed_band` holds to the end, s.
    pub speed_settling_time_s: Option<f64>,
    /// The band, m/s.
    pub speed_band: f64,
    /// The earliest time after which |θ − θ_d| ≤ `heading_band` holds to the end, s.
    pub heading_settling_time_s: Option<f64>,
    /// The band, rad.
    pub heading_band: f64,
}

/// Metrics of a position run.
#[derive(Clone, Debug, Serialize)]
pub struct PositionMetrics {
    /// ρ(t₀), m.
    pub rho_initial: f64,
    /// The largest ρ, m.
    pub rho_peak: f64,
    /// The time of the peak, s.
    pub rho_peak_time_s: f64,
    /// ρ at the end, m.
    pub rho_final: f64,
    /// V of (65) at t₀.
    pub lyapunov_initial: f64,
    /// V of (65) at the end.
    pub lyapunov_final: f64,
    /// lyapunov_final / lyapunov_initial.
    pub lyapunov_ratio: f64,
    /// k_Σ of (74).
    pub k_sigma: f64,
    /// σ of (74).
    pub sigma: f64,
    /// ρ_m of (78), m.
    pub rho_max: f64,
    /// Samples at which the higher level ran.
    pub higher_level_updates: usize,
    /// Samples at which the higher level held its output (|α̇| > ε).
    pub higher_level_holds: usize,
    /// Updates at which k_v was reduced for feasibility.
    pub reduced_k_v: usize,
    /// Updates at which α_r was saturated at ±α_max.
    pub saturated: usize,
    /// Root solves of (63) that reached the iteration cap.
    pub solver_cap_reached: usize,
    /// The most function evaluations of one root solve.
    pub max_solver_evaluations: usize,
}

/// The earliest time after which a condition holds at every later sample,
/// computed one sample at a time.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Settling {
    pub(crate) since: Option<f64>,
}

impl Settling {
    pub(crate) fn observe(&mut self, time: f64, within: bool) {
        if !within {
            self.since = None;
        } else if self.since.is_none() {
            self.since = Some(time);
        }
    }
}

/// What every run measures over all its samples.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Extremes {
    pub(crate) max_abs_alpha: f64,
    pub(crate) max_abs_alpha_reference: f64,
    pub(crate) max_abs_torque: f64,
    pub(crate) effort: f64,
    pub(crate) previous_time: Option<(f64, f64)>,
}

impl Extremes {
    pub(crate) fn new() -> Extremes {
        Extremes {
            max_abs_alpha: 0.0,
            max_abs_alpha_reference: 0.0,
            max_abs_torque: 0.0,
            effort: 0.0,
            previous_time: None,
        }
    }

    pub(crate) fn observe(&mut self, s: &Sample) {
        self.max_abs_alpha = self.max_abs_alpha.max(s.state[state::PITCH].abs());
        self.max_abs_alpha_reference = self.max_abs_alpha_reference.max(s.pitch_reference.abs());
        // The torque held over [t_prev, t] is the previous sample's.
        if let Some((time, squared)) = self.previous_time {
            self.effort += squared * (s.time - time);
        }
        self.max_abs_torque = self
            .max_abs_torque
            .max(s.torques[0].abs())
            .max(s.torques[1].abs());
        self.previous_time = Some((s.time, s.torques.norm_squared()));
    }
}

pub(crate) fn named_state(state: &State) -> std::collections::BTreeMap<&'static str, f64> {
    STATE_NAMES
        .iter()
        .enumerate()
        .map(|(i, name)| (*name, state[i]))
        .collect()
}

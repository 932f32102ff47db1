//! A closed-loop simulation, as data: the plant of [`crate::plant`] (the full
//! 7-state model of `wip-dynamics`, with its imperfections), the sample
//! period, the horizon and the integrator (fixed-step RK4 or adaptive
//! Dormand–Prince), the sensors and estimator, and every setting's check;
//! the samples and the trajectory a run produces, and its error. The loop
//! itself, a controller behind its safety layer with zero-order hold, is
//! [`crate::closed_loop`].

use core::fmt;

use crate::precision::Precision;
use wip_control::controller::ControlError;
use wip_control::safety::{Fault, SafetyCounts};
use wip_dynamics::general::Params as GeneralParams;
use wip_dynamics::InvalidValue;
use wip_dynamics::{AnyModel, State, Torques};

use crate::integrate::{DormandPrince, IntegrateError};
use crate::plant::{Drive, Imperfections, Plant};
use crate::sensors::{EstimatorKind, SensorConfig};

pub use wip_control::controller::STATE_NAMES;

/// How the model is integrated between two samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Integrator {
    /// Classical RK4 with steps of at most `step` s (each sample period is cut
    /// into equal steps no longer than it).
    Rk4 {
        /// The largest step, s.
        step: f64,
    },
    /// Adaptive Dormand–Prince 5(4), restarted at every sample (the held
    /// torque is discontinuous there).
    DormandPrince(DormandPrince),
}

/// The settings of one closed-loop simulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Simulation {
    /// The robot (the plant is these parameters scaled by
    /// `imperfections.plant_scale`): the paper model's case when c_x = I_xz =
    /// J_r = 0 and N = 1, which runs the paper model's code.
    pub params: GeneralParams,
    /// The parameters the controllers and estimators are designed with, when
    /// they differ from the robot's (for example a design that ignores the
    /// rotors); `None`: the robot's own.
    pub design: Option<GeneralParams>,
    /// How the robot's motors are commanded.
    pub drive: Drive,
    /// The controller's sample period, s.
    pub sample_period: f64,
    /// The simulated time, s.
    pub horizon: f64,
    /// The integrator.
    pub integrator: Integrator,
    /// The plant's imperfections (all off by default).
    pub imperfections: Imperfections,
    /// Every how many samples one is kept in the returned trajectory (≥ 1);
    /// the final state is always kept. Observers see every sample.
    pub output_stride: usize,
    /// The robot's sensors (read only when `estimator` is not `Truth`).
    pub sensors: SensorConfig,
    /// What feeds the controller: the true state plus `imperfections.noise`
    /// (`Truth`, the default), or an estimator on the sensors.
    pub estimator: EstimatorKind,
    /// The float type the controller computes in (f64 by default).
    pub precision: Precision,
    /// Whether each sample records the sensors' log row
    /// ([`Sample::log`], the simulated sensors of `sensors`).
    pub log_sensors: bool,
    /// A schedule of speed and heading references the LQR baseline follows
    /// instead of its fixed target.
    pub references: Option<&'static crate::references::References>,
    /// What the firmware does about the driver's dead zone and the supply
    /// (both off by default).
    pub compensation: crate::power::Compensation,
}

/// What an estimator made of the sensors at one sample, beside the truth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EstimateSample {
    /// The estimated state.
    pub state: State,
    /// The estimated gyro bias about the pitch axis (B's y), rad/s.
    pub pitch_gyro_bias: f64,
    /// The gyro's true bias about the pitch axis, rad/s.
    pub true_pitch_gyro_bias: f64,
}

/// The closed loop at one sample instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub time: f64,
    /// The true state x = [x_o, y_o, θ, α, α̇, v, θ̇].
    pub state: State,
    /// The torques the motors apply from this instant (after the
    /// computation delay, if any) to the next, N m; with a voltage drive,
    /// the torque at this instant of the voltage held until the next (the
    /// back-EMF changes it as the wheels speed up or slow down).
    pub torques: Torques,
    /// The pitch reference α_r, rad (0 before the first measurement arrives).
    pub pitch_reference: f64,
    /// Whether the safety layer saturated the command at this sample.
    pub saturated: bool,
    /// The estimator's view at this sample, when an estimator runs and has
    /// had its first reading.
    pub estimate: Option<EstimateSample>,
    /// The sensors' log row at this sample, when the simulation logs them.
    pub log: Option<crate::sensor_log::LogRow>,
    /// The supply's terminal voltage over the sample, V (a voltage drive's;
    /// 0 for a torque drive).
    pub supply: f64,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// Every `output_stride`-th sample and the last one (at the horizon, or
    /// at the fault).
    pub samples: Vec<Sample>,
    /// The fault that ended the run early, with its time, if any.
    pub fault: Option<Fault>,
    /// The safety layer's counts at the end.
    pub safety: SafetyCounts,
    /// The samples whose command missed its deadline (the old one held).
    pub overruns: u64,
    /// The charge drawn from the battery by the end, C (0 without one).
    pub charge_drawn: f64,
    /// The balance-point estimate's correction at the end, rad (when it
    /// runs).
    pub balance_offset: Option<f64>,
}

/// The largest step · decay rate at which the fixed-step RK4 is used on a
/// damped drive: below RK4's stability limit on the negative real axis
/// (2.785), with a margin for the coupling with the body.
pub const RK4_STABLE_STEP_RATE: f64 = 2.5;

/// A simulation that could not complete.
#[derive(Clone, Debug, PartialEq)]
pub enum SimulationError {
    /// A simulation setting outside its accepted range.
    InvalidSetting {
        /// The table of the setting's TOML key (`imperfections.noise`), or
        /// `""` at the top level.
        table: &'static str,
        /// The setting, named by its key within the table.
        setting: InvalidValue,
    },
    /// The controller refused its settings.
    Control(ControlError),
    /// The state stopped being finite, or the body fell (|α| ≥ π/2).
    Diverged {
        /// The time, s.
        time: f64,
        /// The last state, [x_o, y_o, θ, α, α̇, v, θ̇].
        state: State,
        /// What happened, in words.
        reason: String,
    },
    /// The adaptive integrator needed more than [`MAX_INTEGRATION_STEPS`]
    /// steps: the tolerance asks for more work than a run may take.
    WorkLimit {
        /// The time reached, s.
        time: f64,
        /// The steps taken by then.
        steps: u64,
    },
    /// The motors' back-EMF damps the wheels faster than the fixed-step
    /// integrator can follow: RK4 would diverge and the run would end as a
    /// fall that is the arithmetic's, not the robot's.
    StiffDrive {
        /// The motors' resistance, Ω.
        resistance: f64,
        /// The back-EMF's time constant on the wheel, J/d, s.
        time_constant: f64,
        /// The integrator's step, s.
        step: f64,
    },
    /// The run was stopped from outside (Ctrl-C or SIGTERM).
    Interrupted {
        /// The time reached, s.
        time: f64,
    },
}

impl fmt::Display for SimulationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimulationError::InvalidSetting { table, setting } => {
                let InvalidValue { name, value, accepted } = setting;
                let dot = if table.is_empty() { "" } else { "." };
                write!(f, "invalid simulation setting `{table}{dot}{name}` = {value:?}: accepted values are {accepted}")
            }
            SimulationError::Control(error) => write!(f, "{error}"),
            SimulationError::Diverged { time, state, reason } => write!(
                f,
                "the run diverged at t = {time} s ({reason}); state [x_o, y_o, θ, α, α̇, v, θ̇] = {:?}",
                state.as_slice()
            ),
            SimulationError::WorkLimit { time, steps } => write!(
                f,
                "the integrator took {steps} steps by t = {time} s, over the limit of {MAX_INTEGRATION_STEPS} steps per run: raise `integrator.tolerance`"
            ),
            SimulationError::StiffDrive { resistance, time_constant, step } => write!(
                f,
                "invalid value `motor.resistance` = {resistance:?} Ω: the motors' back-EMF damps each wheel with a time constant J/d = {} s (d = N² k_t k_e/R_m, J = I_wa + N² J_r), below the integrator's step of {step:?} s over {RK4_STABLE_STEP_RATE}, where RK4 diverges: check R_m (an ohmmeter reads it across the motor's terminals), or lower `integrator.step` to at most {} s",
                crate::number::significant(*time_constant, 3),
                crate::number::significant(time_constant * RK4_STABLE_STEP_RATE, 3)
            ),
            SimulationError::Interrupted { time } => write!(f, "interrupted at t = {time} s"),
        }
    }
}

impl std::error::Error for SimulationError {}

impl From<ControlError> for SimulationError {
    fn from(error: ControlError) -> SimulationError {
        SimulationError::Control(error)
    }
}

/// The longest measurement delay accepted, in samples.
pub const MAX_MEASUREMENT_DELAY: usize = 1000;

/// The most samples one run may take (horizon × sample rate): ten million, a
/// bound on the memory and time of one run before it starts (a 1 kHz
/// controller for 2.8 hours).
pub const MAX_SAMPLES: usize = 10_000_000;

/// The most integration steps one run may take: RK4 steps, or the accepted
/// and rejected steps of Dormand–Prince. A hundred million RK4 steps of the
/// full model take about a minute on one core.
pub const MAX_INTEGRATION_STEPS: u64 = 100_000_000;

pub(crate) fn invalid(name: &'static str, value: f64, accepted: &'static str) -> SimulationError {
    invalid_in(
        "",
        InvalidValue {
            name,
            value,
            accepted,
        },
    )
}

pub(crate) fn invalid_in(table: &'static str, setting: InvalidValue) -> SimulationError {
    SimulationError::InvalidSetting { table, setting }
}

impl Simulation {
    /// A simulation with every imperfection off and every sample kept.
    #[must_use]
    pub fn new(
        params: impl Into<GeneralParams>,
        sample_period: f64,
        horizon: f64,
        integrator: Integrator,
    ) -> Simulation {
        Simulation {
            params: params.into(),
            design: None,
            drive: Drive::Torque,
            sample_period,
            horizon,
            integrator,
            imperfections: Imperfections::default(),
            output_stride: 1,
            sensors: SensorConfig::default(),
            estimator: EstimatorKind::Truth,
            precision: Precision::F64,
            log_sensors: false,
            references: None,
            compensation: crate::power::Compensation::default(),
        }
    }

    /// The number of samples of a run.
    #[must_use]
    pub fn sample_count(&self) -> usize {
        (self.horizon / self.sample_period).round().max(1.0) as usize
    }

    /// The plant: the parameters with the mismatch applied, the motors, friction.
    pub fn plant(&self) -> Result<Plant, SimulationError> {
        let i = &self.imperfections;
        let dead_zone = i
            .dead_zone
            .resolve(&self.drive, i.motor_torque_limit)
            .map_err(|e| invalid_in("imperfections.dead_zone", e))?;
        let params = i.plant_params(&self.params);
        let gear = i
            .backlash
            .map(|backlash| backlash.gear(&params))
            .transpose()
            .map_err(|e| invalid_in("imperfections.backlash", e))?;
        Ok(
            Plant::new(params, i.motor_torque_limit, i.friction, self.drive)
                .map_err(|e| invalid_in("plant", e))?
                .with_power(dead_zone, i.battery, self.compensation)
                .with_gear(gear),
        )
    }

    /// The parameters the controllers and estimators are designed with.
    #[must_use]
    pub fn design_params(&self) -> GeneralParams {
        self.design.unwrap_or(self.params)
    }

    /// The model the controllers and estimators are designed with.
    pub fn design_model(&self) -> Result<AnyModel, SimulationError> {
        AnyModel::new(&self.design_params()).map_err(|e| invalid_in("design", e))
    }

    /// Checks the settings; the error names the first invalid one.
    pub fn validate(&self) -> Result<(), SimulationError> {
        let from_param = |e: wip_dynamics::ParamError| invalid_in("", e);
        self.params.validate().map_err(from_param)?;
        if !(self.sample_period > 0.0 && self.sample_period <= 1.0) {
            return Err(invalid("sample_period", self.sample_period, "in (0, 1] s"));
        }
        if !(self.horizon > 0.0 && self.horizon <= 1e5) {
            return Err(invalid("horizon", self.horizon, "in (0, 1e5] s"));
        }
        if !(self.horizon / self.sample_period <= MAX_SAMPLES as f64) {
            return Err(invalid(
                "horizon",
                self.horizon,
                "at most 1e7 samples per run: horizon × sample_rate <= 1e7",
            ));
        }
        if self.output_stride == 0 {
            return Err(invalid("output_stride", 0.0, "a whole number >= 1"));
        }
        self.validate_imperfections()?;
        self.plant()?;
        self.design_model()?;
        if let Drive::Voltage(motor) = self.drive {
            motor.validate().map_err(|e| invalid_in("motor", e))?;
            self.check_drive_stiffness(&motor)?;
        }
        if self.estimator != EstimatorKind::Truth {
            self.sensors
                .validate(1.0 / self.sample_period)
                .map_err(|e| invalid_in("sensors", e))?;
        }
        self.validate_integrator()
    }

    /// Checks the imperfections' values (the plant's, which a file
    /// overlay or a study may have set directly).
    fn validate_imperfections(&self) -> Result<(), SimulationError> {
        let i = &self.imperfections;
        if !(i.motor_torque_limit > 0.0) {
            return Err(invalid(
                "imperfections.motor_torque_limit",
                i.motor_torque_limit,
                "> 0 N m (inf for none)",
            ));
        }
        for (name, value) in STATE_NAMES.iter().zip(i.noise.std_dev) {
            if !(value.is_finite() && value >= 0.0) {
                return Err(invalid_in(
                    "imperfections.noise",
                    InvalidValue {
                        name,
                        value,
                        accepted: "finite and >= 0",
                    },
                ));
            }
        }
        if !i.noise.pitch_rate_bias.is_finite() {
            return Err(invalid(
                "imperfections.pitch_rate_bias",
                i.noise.pitch_rate_bias,
                "finite (rad/s)",
            ));
        }
        if i.measurement_delay_samples > MAX_MEASUREMENT_DELAY {
            return Err(invalid(
                "imperfections.measurement_delay",
                i.measurement_delay_samples as f64,
                "a whole number of samples in [0, 1000]",
            ));
        }
        if !(i.computation_delay >= 0.0 && i.computation_delay < self.sample_period) {
            return Err(invalid(
                "imperfections.computation_delay",
                i.computation_delay,
                "in [0, sample period) s",
            ));
        }
        let f = &i.friction;
        if !(f.viscous.is_finite() && f.viscous >= 0.0) {
            return Err(invalid(
                "imperfections.friction.viscous",
                f.viscous,
                "finite and >= 0 N m s/rad",
            ));
        }
        if !(f.coulomb.is_finite() && f.coulomb >= 0.0) {
            return Err(invalid(
                "imperfections.friction.coulomb",
                f.coulomb,
                "finite and >= 0 N m",
            ));
        }
        if f.coulomb > 0.0 && !(f.coulomb_rate.is_finite() && f.coulomb_rate > 0.0) {
            return Err(invalid(
                "imperfections.friction.coulomb_rate",
                f.coulomb_rate,
                "finite and > 0 rad/s",
            ));
        }
        for (name, scale) in crate::plant::PARAMETER_NAMES.iter().zip(i.plant_scale) {
            if !(scale.is_finite() && scale > 0.0) {
                return Err(invalid_in(
                    "imperfections.plant_scale",
                    InvalidValue {
                        name,
                        value: scale,
                        accepted: "finite and > 0",
                    },
                ));
            }
        }
        let c_z = self.params.c_z * i.plant_scale[3];
        if !(i.center_of_mass_offset.abs() <= crate::plant::MAX_CENTER_OF_MASS_OFFSET * c_z) {
            return Err(invalid(
                "imperfections.center_of_mass_offset",
                i.center_of_mass_offset,
                "in [-0.5 c_z, 0.5 c_z] m (the plant's c_x less the design's)",
            ));
        }
        if let Some(battery) = &i.battery {
            battery
                .validate()
                .map_err(|e| invalid_in("imperfections.battery", e))?;
            if self.drive == Drive::Torque {
                return Err(invalid(
                    "imperfections.battery",
                    battery.full_voltage,
                    "only with a voltage drive (a robot file's [motor]): a torque drive's current loop absorbs the supply's sag",
                ));
            }
        }
        let t = &i.timing;
        if !(t.jitter >= 0.0 && t.jitter + i.computation_delay < self.sample_period) {
            return Err(invalid(
                "imperfections.loop_timing.jitter",
                t.jitter,
                "in [0, sample period - computation_delay) s",
            ));
        }
        if !(t.overrun_rate >= 0.0 && t.overrun_rate <= crate::plant::MAX_OVERRUN_RATE) {
            return Err(invalid(
                "imperfections.loop_timing.overrun_rate",
                t.overrun_rate,
                "in [0, 0.5] (a fraction of the samples)",
            ));
        }
        for (name, angle) in ["roll", "pitch", "yaw"].into_iter().zip(i.imu_rotation) {
            if !(angle.abs() <= core::f64::consts::PI) {
                return Err(invalid_in(
                    "imperfections.imu_rotation",
                    InvalidValue {
                        name,
                        value: angle,
                        accepted: "in [-π, π] rad",
                    },
                ));
            }
            // Without sensors only the pitch acts (as an offset of the
            // measured pitch): a roll or yaw would silently do nothing.
            if name != "pitch" && angle != 0.0 && self.estimator == EstimatorKind::Truth {
                return Err(invalid_in(
                    "imperfections.imu_rotation",
                    InvalidValue {
                        name,
                        value: angle,
                        accepted: "0 with the true state as the measurement (only `pitch` acts there); a roll or yaw needs an estimator that reads the IMU (--estimator complementary or ekf)",
                    },
                ));
            }
        }
        Ok(())
    }

    /// Checks the integrator's settings and its work bound.
    /// Refuses a drive whose back-EMF damping is too stiff for the RK4 step:
    /// on a wheel of axial inertia J = I_wa + N² J_r (the least inertia the
    /// damping d = N² k_t k_e/R_m acts on), the damped rate decays at d/J, and
    /// RK4 is stable on a real decay only while step · d/J stays below
    /// [`RK4_STABLE_STEP_RATE`] (its stability interval on the negative real
    /// axis reaches −2.785). The adaptive integrator shortens its steps by
    /// itself.
    fn check_drive_stiffness(&self, motor: &wip_dynamics::Motor) -> Result<(), SimulationError> {
        let Integrator::Rk4 { step } = self.integrator else {
            return Ok(());
        };
        let plant = self.imperfections.plant_params(&self.params);
        let n = plant.gear_ratio;
        let inertia = plant.i_wa + n * n * plant.rotor_inertia;
        let damping = motor.back_emf_damping(n);
        let time_constant = inertia / damping;
        if step > RK4_STABLE_STEP_RATE * time_constant {
            return Err(SimulationError::StiffDrive {
                resistance: motor.resistance,
                time_constant,
                step,
            });
        }
        Ok(())
    }

    fn validate_integrator(&self) -> Result<(), SimulationError> {
        match self.integrator {
            Integrator::Rk4 { step } if !(step.is_finite() && step > 0.0) => {
                Err(invalid("integrator.step", step, "finite and > 0 s"))
            }
            Integrator::Rk4 { step }
                if !((self.sample_period / step).ceil() * self.sample_count() as f64
                    <= MAX_INTEGRATION_STEPS as f64) =>
            {
                Err(invalid(
                    "integrator.step",
                    step,
                    "at least horizon / 1e8 s: at most 1e8 RK4 steps per run",
                ))
            }
            Integrator::DormandPrince(dp) => dp
                .validate::<7>()
                .map_err(|error| integration_error(error, &State::zeros())),
            Integrator::Rk4 { .. } => Ok(()),
        }
    }
}

/// The simulation error for an integrator's error; `state` is the state at the
/// start of the interval, reported when the integrator gives none.
pub(crate) fn integration_error(error: IntegrateError<7>, state: &State) -> SimulationError {
    match error {
        IntegrateError::InvalidSetting(setting) => invalid_in("", setting),
        IntegrateError::Diverged { time, state } => SimulationError::Diverged {
            time,
            state,
            reason: "the state stopped being finite".to_string(),
        },
        IntegrateError::StepTooSmall { time, step } => SimulationError::Diverged {
            time,
            state: *state,
            reason: format!("the adaptive step fell to {step:e} s"),
        },
    }
}

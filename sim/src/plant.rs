//! The plant: the robot the simulator integrates, with the imperfections a
//! real robot has. Each imperfection is off by default, so that the paper's
//! figures are reproduced exactly.
//!
//! - Motor torque limit: the motors apply at most ±`motor_torque_limit` N m
//!   per wheel, whatever the controller commands.
//! - Measurement noise: Gaussian, one standard deviation per state, drawn
//!   from a seeded ChaCha8 generator (the same seed gives the same run on
//!   every machine), plus a constant bias on the pitch rate (a gyro's).
//! - Measurement delay: the controller sees the measurement of `k` samples
//!   earlier; until the first one arrives the motors are off. Computation
//!   delay: the torque computed at t_k acts from t_k + d (the previous one
//!   until then).
//! - Axle friction: at each wheel a torque −c_v ω − c_c tanh(ω/ω_c) opposes
//!   the wheel's rate ω = φ̇ − α̇ relative to the body.
//! - Model mismatch: the plant's parameters are the controller's times a
//!   factor per field; the balance point: the plant's centre of mass
//!   `center_of_mass_offset` forward of the design's (c_x ≠ 0 while the
//!   controller assumes c_x = 0).
//! - The driver's dead zone and the battery ([`crate::power`]), and what the
//!   firmware does about them ([`Compensation`]).
//! - Loop timing ([`LoopTiming`]): each sample taken late by a uniform
//!   jitter, and overruns: a sample whose command misses its deadline, the
//!   old one held over the period.
//! - The IMU's rotation on the body (`imu_rotation`), read by the sensors.
//! - Drive: the paper's robot applies the commanded torques (a current-
//!   controlled driver); a voltage-driven robot's driver converts each torque
//!   command into the voltage that delivers it at the sample's axle rates,
//!   limits it to the supply and holds it, while the motors' electrical model
//!   (`torques_from_voltages`: back-EMF damping, the supply's torque-speed
//!   limit) gives the torque at every instant of the integration.
//!
//! Why the existing kernels are exact with friction: the motors act between
//! the body and each wheel about the axle, so their generalized force is
//! E τ with Eᵀq̇ = (φ̇_r − α̇, φ̇_l − α̇) (the derivation's `motor_power`). An
//! axle friction torque acts between the same two bodies about the same
//! axis; its power is τ_f · (φ̇ − α̇) and its generalized force is E τ_f. The
//! reduced dynamics (11) are therefore ẋ = f(x) + g(x)(τ + τ_f): the
//! generated `state_derivative` at the torques τ + τ_f, with ω from the
//! generated `axle_rates` (Eᵀ S ν, derived from the motors' power). The
//! energy balance proven in `wip-derive` (dE/dt = τ · ω) then gives
//! dE/dt = (τ + τ_f) · ω, which `tests/imperfections.rs` measures.

use wip_control::motor_map::{DeadZone, MotorMap};
use wip_dynamics::general::Params as GeneralParams;
use wip_dynamics::{AnyModel, Dynamics, Motor, ParamError, Params, State, Torques};

pub use crate::backlash::{Backlash, Gear, GearState, GearedRates, GearedState};
pub use crate::power::{Battery, Compensation, DeadZoneSetting};

/// How the robot's motors are commanded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Drive {
    /// The commanded torques at the wheels are applied (the paper's robot;
    /// a current-controlled driver).
    Torque,
    /// The motors are commanded in volts through their electrical model,
    /// within ±the supply voltage.
    Voltage(Motor),
}

/// Axle friction at each wheel: τ_f = −c_v ω − c_c tanh(ω/ω_c).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Friction {
    /// c_v: viscous coefficient, N m s/rad, ≥ 0.
    pub viscous: f64,
    /// c_c: Coulomb level, N m, ≥ 0.
    pub coulomb: f64,
    /// ω_c: the rate over which the Coulomb term rises (tanh smoothing), rad/s, > 0.
    pub coulomb_rate: f64,
}

impl Friction {
    /// Whether the friction torque is identically zero.
    #[must_use]
    pub fn is_off(&self) -> bool {
        self.viscous == 0.0 && self.coulomb == 0.0
    }

    /// The friction torque for the relative wheel rate ω, N m.
    #[must_use]
    pub fn torque(&self, rate: f64) -> f64 {
        let coulomb = if self.coulomb == 0.0 {
            0.0
        } else {
            self.coulomb * (rate / self.coulomb_rate).tanh()
        };
        -self.viscous * rate - coulomb
    }
}

/// Measurement noise: standard deviations per state and a pitch-rate bias.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Noise {
    /// Standard deviation of each measured state, in its unit, ≥ 0, in the
    /// order [x_o, y_o, θ, α, α̇, v, θ̇].
    pub std_dev: [f64; 7],
    /// A constant bias added to the measured pitch rate α̇, rad/s.
    pub pitch_rate_bias: f64,
    /// The seed of the generator.
    pub seed: u64,
}

impl Noise {
    /// Whether measurements are exact.
    #[must_use]
    pub fn is_off(&self) -> bool {
        self.std_dev.iter().all(|s| *s == 0.0) && self.pitch_rate_bias == 0.0
    }
}

/// Every imperfection of the plant, each off by default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Imperfections {
    /// The motors' limit per wheel, N m, in (0, ∞]; ∞ = none.
    pub motor_torque_limit: f64,
    /// Measurement noise and bias.
    pub noise: Noise,
    /// Measurement delay, in samples.
    pub measurement_delay_samples: usize,
    /// Computation delay, s, in [0, sample period).
    pub computation_delay: f64,
    /// Axle friction.
    pub friction: Friction,
    /// The plant's parameters as factors of the controller's, in the order of
    /// [`PARAMETER_NAMES`]; all 1 = no mismatch.
    pub plant_scale: [f64; 11],
    /// The plant's c_x minus the design's, m, in [−0.5 c_z, 0.5 c_z]: a
    /// balance point the controller does not know.
    pub center_of_mass_offset: f64,
    /// The motor driver's dead zone.
    pub dead_zone: DeadZoneSetting,
    /// The battery, for a voltage drive; `None`: a stiff supply at the
    /// motor's `supply_voltage`.
    pub battery: Option<Battery>,
    /// The control loop's timing.
    pub timing: LoopTiming,
    /// The IMU's axes on the body: roll, pitch and yaw, rad, each in
    /// [−π, π]; the sensor's axes are B's rotated by R_z(yaw) R_y(pitch)
    /// R_x(roll), and it reads Rᵀ of what it would read aligned.
    pub imu_rotation: [f64; 3],
    /// The gears' backlash (a geared robot with its rotors' inertia only).
    pub backlash: Option<Backlash>,
}

/// The control loop's timing on a microcontroller: each sample is taken
/// late by a delay drawn uniformly from [0, `jitter`) (the controller still
/// assumes the nominal period), and with probability `overrun_rate` a
/// sample's command misses its deadline: the old command is held over the
/// period (the controller and estimator did update).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LoopTiming {
    /// The largest lateness of a sample, s, in [0, period − computation
    /// delay).
    pub jitter: f64,
    /// The fraction of samples whose command is lost, in [0, 0.5].
    pub overrun_rate: f64,
}

impl LoopTiming {
    /// Whether the loop runs exactly on time.
    #[must_use]
    pub fn is_off(&self) -> bool {
        self.jitter == 0.0 && self.overrun_rate == 0.0
    }
}

/// The largest overrun rate accepted: a loop that misses one deadline in two
/// is no longer the loop its gains were designed for.
pub const MAX_OVERRUN_RATE: f64 = 0.5;

/// The largest balance-point offset accepted, as a fraction of c_z.
pub const MAX_CENTER_OF_MASS_OFFSET: f64 = 0.5;

impl Default for Imperfections {
    fn default() -> Imperfections {
        Imperfections {
            motor_torque_limit: f64::INFINITY,
            noise: Noise::default(),
            measurement_delay_samples: 0,
            computation_delay: 0.0,
            friction: Friction::default(),
            plant_scale: [1.0; 11],
            center_of_mass_offset: 0.0,
            dead_zone: DeadZoneSetting::Off,
            battery: None,
            timing: LoopTiming::default(),
            imu_rotation: [0.0; 3],
            backlash: None,
        }
    }
}

/// The fields of [`Params`], in the order of [`Imperfections::plant_scale`]
/// (the generated crate's, from the derivation's parameter description).
pub const PARAMETER_NAMES: [&str; 11] = Params::FIELD_NAMES;

/// The fields of `params` by name, in the order of [`PARAMETER_NAMES`].
pub fn parameter_fields(params: &mut Params) -> [(&'static str, &mut f64); 11] {
    params.fields_mut()
}

impl Imperfections {
    /// Whether every imperfection is off.
    #[must_use]
    pub fn is_off(&self) -> bool {
        *self == Imperfections::default()
    }

    /// The plant's parameters for a controller designed with `params`: the
    /// paper model's eleven fields scaled, c_x moved by
    /// `center_of_mass_offset`; I_xz, J_r and N as designed.
    #[must_use]
    pub fn plant_params(&self, params: &GeneralParams) -> GeneralParams {
        let mut plant = *params;
        for ((_, field), scale) in plant.fields_mut().into_iter().zip(self.plant_scale) {
            *field *= scale;
        }
        plant.c_x += self.center_of_mass_offset;
        plant
    }

    /// The IMU's rotation matrix R = R_z(yaw) R_y(pitch) R_x(roll), or `None`
    /// when aligned.
    #[must_use]
    pub fn imu_rotation_matrix(&self) -> Option<nalgebra::Matrix3<f64>> {
        let [roll, pitch, yaw] = self.imu_rotation;
        (self.imu_rotation != [0.0; 3])
            .then(|| *nalgebra::Rotation3::from_euler_angles(roll, pitch, yaw).matrix())
    }
}

/// The robot as the simulator integrates it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plant {
    /// Its parameters.
    pub params: GeneralParams,
    /// Its dynamics: the paper model's code when `params` has none of the
    /// general model's extras, the general model's otherwise.
    pub model: AnyModel,
    /// Its motors' limit, N m per wheel.
    pub motor_torque_limit: f64,
    /// Its axle friction.
    pub friction: Friction,
    /// How its motors are commanded.
    pub drive: Drive,
    /// Its driver's dead zone, in the driver's unit (duty for a voltage
    /// drive, N m for a torque drive).
    pub dead_zone: Option<DeadZone>,
    /// Its battery (a voltage drive only).
    pub battery: Option<Battery>,
    /// What its firmware does about the dead zone and the supply.
    pub compensation: Compensation,
    /// Its gears with their play: the rotors are states of their own.
    pub gear: Option<Gear>,
}

/// The power path between two samples: the charge drawn so far and the
/// supply the firmware measured at the last sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PowerState {
    /// The charge drawn from the battery since the start, C.
    pub drawn: f64,
    /// The terminal voltage at the last sample, V (the firmware's ADC).
    pub measured_supply: f64,
}

/// What the driver holds over a sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriverOutput {
    /// The held input: the torques (torque drive) or the voltages at the
    /// motors' terminals (voltage drive).
    pub input: Torques,
    /// The duties the driver delivers (after its dead zone), each in
    /// [−1, 1]; a voltage drive only (0 for a torque drive).
    pub duties: [f64; 2],
    /// The supply's terminal voltage over the sample, V (a voltage drive
    /// only; 0 for a torque drive).
    pub supply: f64,
}

impl Plant {
    /// The plant of `params` with its model built.
    pub fn new(
        params: GeneralParams,
        motor_torque_limit: f64,
        friction: Friction,
        drive: Drive,
    ) -> Result<Plant, ParamError> {
        Ok(Plant {
            params,
            model: AnyModel::new(&params)?,
            motor_torque_limit,
            friction,
            drive,
            dead_zone: None,
            battery: None,
            compensation: Compensation::default(),
            gear: None,
        })
    }

    /// The plant with its gears' play (`None`: rigid gears).
    #[must_use]
    pub fn with_gear(mut self, gear: Option<Gear>) -> Plant {
        self.gear = gear;
        self
    }

    /// The rotors' state at the start: centred in their gaps, turning with
    /// their wheels (`None` with rigid gears).
    #[must_use]
    pub fn initial_gear(&self, state: &State) -> Option<GearState> {
        self.gear.as_ref().map(|gear| gear.centred(state))
    }

    /// The torque each motor applies to its rotor, N m, while the driver
    /// holds `input`: k_t (V − k_e ω)/R_m (voltage drive), or the commanded
    /// wheel torque over N (torque drive).
    #[must_use]
    pub fn rotor_torques(&self, gear: &Gear, rotors: &GearState, input: &Torques) -> [f64; 2] {
        match self.drive {
            Drive::Torque => [input[0] / gear.ratio, input[1] / gear.ratio],
            Drive::Voltage(motor) => [0, 1].map(|j| {
                motor.torque_constant * (input[j] - motor.back_emf_constant * rotors.rotor_rate[j])
                    / motor.resistance
            }),
        }
    }

    /// The rates of the robot and its rotors with its gears' play, the
    /// driver holding `input`, with friction.
    #[must_use]
    pub fn geared_rates(
        &self,
        gear: &Gear,
        state: &State,
        rotors: &GearState,
        input: &Torques,
    ) -> GearedRates {
        let rotor_torques = self.rotor_torques(gear, rotors, input);
        gear.rates(state, rotors, &rotor_torques, &self.friction_torques(state))
    }

    /// The torques acting at the wheels from the motors while the driver
    /// holds `input`, N m: through the gears' play when they have one.
    #[must_use]
    pub fn wheel_torques(
        &self,
        state: &State,
        rotors: Option<&GearState>,
        input: &Torques,
    ) -> Torques {
        match (&self.gear, rotors) {
            (Some(gear), Some(rotors)) => gear.wheel_torques(state, rotors),
            _ => self.motor_torques(state, input),
        }
    }

    /// The plant with its power path: the driver's dead zone, the battery and
    /// the firmware's compensation.
    #[must_use]
    pub fn with_power(
        mut self,
        dead_zone: Option<DeadZone>,
        battery: Option<Battery>,
        compensation: Compensation,
    ) -> Plant {
        self.dead_zone = dead_zone;
        self.battery = battery;
        self.compensation = compensation;
        self
    }

    /// Whether the power path is ideal (no dead zone, no battery), where
    /// [`Plant::drive`] is [`Plant::drive_input`].
    #[must_use]
    pub fn ideal_power(&self) -> bool {
        self.dead_zone.is_none() && self.battery.is_none()
    }

    /// The power path at the start: nothing drawn, the battery's open-circuit
    /// voltage measured (the motor's supply without a battery).
    #[must_use]
    pub fn initial_power(&self) -> PowerState {
        let measured_supply = match (&self.battery, &self.drive) {
            (Some(battery), _) => battery.open_circuit_voltage(0.0),
            (None, Drive::Voltage(motor)) => motor.supply_voltage,
            (None, Drive::Torque) => 0.0,
        };
        PowerState {
            drawn: 0.0,
            measured_supply,
        }
    }

    /// Each motor's back-EMF at `state`, V: k_e times its rotor's rate
    /// (N (φ̇ − α̇) with rigid gears, the rotor's own inside the play).
    #[must_use]
    pub fn back_emfs(&self, motor: &Motor, state: &State, rotors: Option<&GearState>) -> [f64; 2] {
        if let Some(rotors) = rotors.filter(|_| self.gear.is_some()) {
            return rotors.rotor_rate.map(|rate| motor.back_emf_constant * rate);
        }
        let gear = self.params.gear_ratio;
        let rates = self.model.axle_rates(state);
        [
            gear * motor.back_emf_constant * rates[0],
            gear * motor.back_emf_constant * rates[1],
        ]
    }

    /// The current the driver draws from the battery at `state` while it
    /// holds `output`, A: Σ δ_j (V_j − e_j)/R_m (0 for a torque drive).
    #[must_use]
    pub fn battery_current(
        &self,
        state: &State,
        rotors: Option<&GearState>,
        output: &DriverOutput,
    ) -> f64 {
        match self.drive {
            Drive::Torque => 0.0,
            Drive::Voltage(motor) => {
                let emfs = self.back_emfs(&motor, state, rotors);
                (0..2)
                    .map(|j| output.duties[j] * (output.input[j] - emfs[j]) / motor.resistance)
                    .sum()
            }
        }
    }

    /// What the driver holds over the next sample for a torque command at
    /// `state` with the power path at `power`: the firmware's motor map (the
    /// torques' voltages, duties against the nominal or the measured
    /// supply, the dead zone undone if compensated), the driver's dead zone,
    /// and the battery's terminal voltage at the sample's currents. With an
    /// ideal power path, [`Plant::drive_input`].
    #[must_use]
    pub fn drive(
        &self,
        command: &Torques,
        state: &State,
        rotors: Option<&GearState>,
        power: &PowerState,
    ) -> DriverOutput {
        // The friction fed forward: the command plus what friction takes.
        let command = &if self.compensation.friction && !self.friction.is_off() {
            *command - self.friction_torques(state)
        } else {
            *command
        };
        let compensated = self.dead_zone.filter(|_| self.compensation.dead_zone);
        match self.drive {
            Drive::Voltage(motor) if !self.ideal_power() => {
                let torques = self.applied(command);
                let wanted = self.model.voltages_from_torques(&motor, state, &torques);
                let map = MotorMap {
                    nominal_supply: motor.supply_voltage,
                    compensate_supply: self.compensation.supply,
                    dead_zone: compensated,
                };
                // The measured supply is a terminal voltage the battery
                // kept above zero (see below); the nominal one otherwise.
                let commanded = map
                    .duties(&wanted, power.measured_supply)
                    .unwrap_or_else(|_| {
                        MotorMap {
                            compensate_supply: false,
                            ..map
                        }
                        .duties(&wanted, motor.supply_voltage)
                        .unwrap_or([0.0; 2])
                    });
                let duties = match &self.dead_zone {
                    Some(zone) => commanded.map(|d| zone.apply(d)),
                    None => commanded,
                };
                let supply = match &self.battery {
                    Some(battery) => battery
                        .terminal_voltage(
                            battery.open_circuit_voltage(power.drawn),
                            &duties,
                            &self.back_emfs(&motor, state, rotors),
                            motor.resistance,
                        )
                        .max(0.0),
                    None => motor.supply_voltage,
                };
                DriverOutput {
                    input: Torques::new(duties[0] * supply, duties[1] * supply),
                    duties,
                    supply,
                }
            }
            Drive::Voltage(motor) => {
                let input = self.drive_input(command, state);
                DriverOutput {
                    input,
                    duties: [
                        input[0] / motor.supply_voltage,
                        input[1] / motor.supply_voltage,
                    ],
                    supply: motor.supply_voltage,
                }
            }
            Drive::Torque => {
                let limit = self.motor_torque_limit;
                let mut torques = self.applied(command);
                if let Some(zone) = compensated {
                    torques = torques.map(|t| zone.invert(t).clamp(-limit, limit));
                }
                if let Some(zone) = &self.dead_zone {
                    torques = torques.map(|t| zone.apply(t));
                }
                DriverOutput {
                    input: torques,
                    duties: [0.0; 2],
                    supply: 0.0,
                }
            }
        }
    }

    /// The torques the motors apply for a command under a torque drive:
    /// clipped to ±the limit.
    #[must_use]
    pub fn applied(&self, command: &Torques) -> Torques {
        let limit = self.motor_torque_limit;
        command.map(|t| t.clamp(-limit, limit))
    }

    /// What the driver holds over the next sample for a torque command at
    /// `state`: the clipped torques (torque drive), or the voltages that
    /// deliver them at the state's axle rates, limited to the supply
    /// (voltage drive).
    #[must_use]
    pub fn drive_input(&self, command: &Torques, state: &State) -> Torques {
        let torques = self.applied(command);
        match self.drive {
            Drive::Torque => torques,
            Drive::Voltage(motor) => {
                motor.limit(&self.model.voltages_from_torques(&motor, state, &torques))
            }
        }
    }

    /// The torques the motors apply at `state` while the driver holds
    /// `input` (see [`Plant::drive_input`]), N m.
    #[must_use]
    pub fn motor_torques(&self, state: &State, input: &Torques) -> Torques {
        match self.drive {
            Drive::Torque => *input,
            Drive::Voltage(motor) => self.model.torques_from_voltages(&motor, state, input),
        }
    }

    /// The axle friction torques at the state, N m.
    #[must_use]
    pub fn friction_torques(&self, state: &State) -> Torques {
        self.model
            .axle_rates(state)
            .map(|rate| self.friction.torque(rate))
    }

    /// ẋ with the driver holding `input` (see [`Plant::drive_input`]) and
    /// friction.
    #[must_use]
    pub fn derivative(&self, state: &State, input: &Torques) -> State {
        let motors = self.motor_torques(state, input);
        if self.friction.is_off() {
            self.model.state_derivative(state, &motors)
        } else {
            self.model
                .state_derivative(state, &(motors + self.friction_torques(state)))
        }
    }
}

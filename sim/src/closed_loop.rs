//! The closed loop: each sample, the measurement (the true state plus noise,
//! or the sensors through an estimator, behind the measurement delay), the
//! controller behind its safety layer, the command held over the period
//! (zero-order hold) and the plant integrated to the next sample.

use std::collections::VecDeque;

use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use wip_control::controller::SampledController;
use wip_control::estimator::{EstimateError, Estimator, SensorReading};
use wip_control::safety::{SafeOutput, SafetyLayer};
use wip_dynamics::InvalidValue;
use wip_dynamics::{state, State, Torques};

use crate::integrate::{rk4, IntegrateError};
use nalgebra::SVector;

use crate::plant::{
    DriverOutput, Gear, GearState, GearedState, Imperfections, LoopTiming, Plant, PowerState,
};
use crate::sensor_log::LogRow;
use crate::sensors::{build_estimator, EstimatorKind, SensorSuite};
use crate::simulate::{
    integration_error, invalid, invalid_in, EstimateSample, Integrator, Sample, Simulation,
    SimulationError, Trajectory, MAX_INTEGRATION_STEPS, STATE_NAMES,
};

impl Simulation {
    /// Runs the closed loop from `initial` over the horizon. `observe` sees
    /// every sample, in order; the trajectory keeps every `output_stride`-th
    /// one and the last. A fault of the safety layer ends the run there (the
    /// motors are off; the robot is down).
    pub fn run<C: SampledController>(
        &self,
        controller: &mut SafetyLayer<C>,
        initial: State,
        observe: impl FnMut(&Sample),
    ) -> Result<Trajectory, SimulationError> {
        self.run_until(controller, initial, observe, &|| false)
    }

    /// [`Simulation::run`], checking `stop` before every sample: when it
    /// returns true the run ends with [`SimulationError::Interrupted`].
    pub fn run_until<C: SampledController>(
        &self,
        controller: &mut SafetyLayer<C>,
        initial: State,
        mut observe: impl FnMut(&Sample),
        stop: &dyn Fn() -> bool,
    ) -> Result<Trajectory, SimulationError> {
        self.validate()?;
        if let Some(bad) = initial.iter().position(|v| !v.is_finite()) {
            return Err(invalid(STATE_NAMES[bad], initial[bad], "finite"));
        }
        if !(initial[state::PITCH].abs() < core::f64::consts::FRAC_PI_2) {
            return Err(invalid("alpha", initial[state::PITCH], "|α(t₀)| < π/2 rad"));
        }
        let plant = self.plant()?;
        let imperfections = &self.imperfections;
        let count = self.sample_count();
        let period = self.horizon / count as f64;
        let mut observer = Observer::new(self, &plant, &initial, period)?;
        let plausibility = Plausibility::of(self);
        let mut samples = Vec::with_capacity(count / self.output_stride + 2);
        let mut keep = |sample: Sample, last: bool, samples: &mut Vec<Sample>, index: usize| {
            observe(&sample);
            if last || index.is_multiple_of(self.output_stride) {
                samples.push(sample);
            }
        };
        let mut state = initial;
        let mut rotors = plant.initial_gear(&initial);
        let mut power = plant.initial_power();
        // What the driver holds: nothing until the first command.
        let mut held = DriverOutput {
            input: Torques::zeros(),
            duties: [0.0; 2],
            supply: power.measured_supply,
        };
        let mut steps = 0u64;
        let mut estimate = None;
        let mut timing = Timing::new(&imperfections.timing, imperfections.noise.seed);
        let mut overruns = 0u64;
        // The log's sensors: the estimator's own readings, or where the
        // controller reads the true state, a suite of their own.
        let rotation = imperfections.imu_rotation_matrix();
        let mut logger = (self.log_sensors && self.estimator == EstimatorKind::Truth).then(|| {
            SensorSuite::new(&self.sensors, &plant.model, 1.0 / period, &initial)
                .with_rotation(rotation)
        });
        let mut last_imu = None;
        let mut last_instant = 0.0;
        for index in 0..count {
            let nominal = index as f64 * period;
            if stop() {
                return Err(SimulationError::Interrupted { time: nominal });
            }
            if steps > MAX_INTEGRATION_STEPS {
                return Err(SimulationError::WorkLimit {
                    time: nominal,
                    steps,
                });
            }
            // A late sample: the old command acts until it is taken.
            let lateness = timing.lateness();
            if lateness > 0.0 {
                state = self.hold(
                    &plant,
                    &state,
                    &mut rotors,
                    &held,
                    &mut power,
                    nominal,
                    lateness,
                    &mut steps,
                )?;
            }
            let time = nominal + lateness;
            let elapsed = time - last_instant;
            last_instant = time;
            let applied = held.input;
            let stepped = observer.step(
                controller,
                Instant {
                    nominal,
                    time,
                    elapsed,
                },
                &state,
                rotors.as_ref(),
                &plant,
                &applied,
                period,
                index,
            );
            let reading = match logger.as_mut() {
                Some(suite) => {
                    if index > 0 {
                        suite.advance(&state, elapsed);
                    }
                    Some(read_sensors(
                        suite,
                        &plant,
                        time,
                        &state,
                        rotors.as_ref(),
                        &applied,
                    ))
                }
                None if self.log_sensors => observer.latest_reading(),
                None => None,
            }
            .map(|reading| {
                // An IMU slower than the loop: its latest reading holds.
                let imu = reading.imu.or(last_imu);
                last_imu = imu;
                (imu, reading.encoder_counts)
            });
            let log_row = |command: &Torques| {
                reading.map(|(imu, counts)| LogRow {
                    time,
                    gyro: imu.map_or([0.0; 3], |r| r.angular_velocity.into()),
                    accelerometer: imu.map_or([0.0; 3], |r| r.specific_force.into()),
                    counts,
                    command: [command[0], command[1]],
                })
            };
            let (command, pitch_reference, saturated) = match stepped {
                Some((output, view)) => {
                    estimate = view.or(estimate);
                    if output.faulted {
                        let sample = Sample {
                            time,
                            state,
                            torques: Torques::zeros(),
                            pitch_reference: 0.0,
                            saturated: false,
                            estimate,
                            log: log_row(&Torques::zeros()),
                            supply: held.supply,
                        };
                        keep(sample, true, &mut samples, index);
                        return Ok(Trajectory {
                            samples,
                            fault: controller.fault().cloned(),
                            safety: controller.counts(),
                            overruns,
                            charge_drawn: power.drawn,
                            balance_offset: observer.balance_offset(),
                        });
                    }
                    (output.torques, output.pitch_reference, output.saturated)
                }
                None => (Torques::zeros(), 0.0, false),
            };
            let mut output = plant.drive(&command, &state, rotors.as_ref(), &power);
            // An overrun: the command missed its deadline; the old one holds.
            if timing.overrun() {
                overruns += 1;
                output = held;
            }
            power.measured_supply = output.supply;
            let torques = plant.wheel_torques(&state, rotors.as_ref(), &output.input);
            keep(
                Sample {
                    time,
                    state,
                    torques,
                    pitch_reference,
                    saturated,
                    estimate,
                    log: log_row(&output.input),
                    supply: output.supply,
                },
                false,
                &mut samples,
                index,
            );
            let delay_time = imperfections.computation_delay;
            let next = nominal + period;
            if delay_time > 0.0 {
                state = self.hold(
                    &plant,
                    &state,
                    &mut rotors,
                    &held,
                    &mut power,
                    time,
                    delay_time,
                    &mut steps,
                )?;
                state = self.hold(
                    &plant,
                    &state,
                    &mut rotors,
                    &output,
                    &mut power,
                    time + delay_time,
                    next - (time + delay_time),
                    &mut steps,
                )?;
            } else {
                state = self.hold(
                    &plant,
                    &state,
                    &mut rotors,
                    &output,
                    &mut power,
                    time,
                    next - time,
                    &mut steps,
                )?;
            }
            held = output;
            stood(&state, next)?;
            // The new state's speed and the torques applied over the step.
            if let Some(reason) = plausibility.check(&state, &torques) {
                return Err(SimulationError::Diverged {
                    time: next,
                    state,
                    reason,
                });
            }
        }
        let last = samples
            .last()
            .map_or((Torques::zeros(), 0.0), |s| (s.torques, s.pitch_reference));
        let end = Sample {
            time: self.horizon,
            state,
            torques: last.0,
            pitch_reference: last.1,
            saturated: false,
            estimate,
            log: None,
            supply: held.supply,
        };
        keep(end, true, &mut samples, count);
        Ok(Trajectory {
            samples,
            fault: None,
            safety: controller.counts(),
            overruns,
            charge_drawn: power.drawn,
            balance_offset: observer.balance_offset(),
        })
    }

    /// The closed loop with its firmware outside the simulator: each sample,
    /// the sensors' reading (as [`Simulation::run`] reads them, from the same
    /// seeded noise) goes to `firmware` with the period, and the wheel
    /// torques it answers drive the plant until the next sample. What a test
    /// of an exported firmware library runs (`wip export`, driven from C).
    /// Returns, per sample, the time, the state and the torques the wheels
    /// received from it, and last the state at the horizon.
    ///
    /// Only a loop whose timing is ideal is run this way: a simulation with
    /// measurement or computation delays, a jittering loop or the gears'
    /// play is refused, as is one without an estimator.
    pub fn run_external(
        &self,
        initial: State,
        firmware: &mut dyn FnMut(&SensorReading, f64) -> Result<Torques, String>,
    ) -> Result<(Vec<ExternalSample>, State), SimulationError> {
        self.validate()?;
        let imperfections = &self.imperfections;
        if self.estimator == EstimatorKind::Truth {
            return Err(invalid(
                "estimator",
                f64::NAN,
                "complementary or ekf: an external firmware reads sensors",
            ));
        }
        if imperfections.measurement_delay_samples > 0
            || imperfections.computation_delay > 0.0
            || imperfections.timing != LoopTiming::default()
        {
            return Err(invalid(
                "imperfections",
                f64::NAN,
                "no measurement or computation delay and an ideal loop timing for an external firmware",
            ));
        }
        let plant = self.plant()?;
        if plant.gear.is_some() {
            return Err(invalid(
                "backlash",
                f64::NAN,
                "no gear play for an external firmware",
            ));
        }
        let count = self.sample_count();
        let period = self.horizon / count as f64;
        let mut suite = SensorSuite::new(&self.sensors, &plant.model, 1.0 / period, &initial)
            .with_rotation(imperfections.imu_rotation_matrix());
        let mut state = initial;
        let mut rotors = None;
        let mut power = plant.initial_power();
        let mut held = DriverOutput {
            input: Torques::zeros(),
            duties: [0.0; 2],
            supply: power.measured_supply,
        };
        let mut steps = 0u64;
        let mut last_instant = 0.0;
        let mut torques_by_sample = Vec::with_capacity(count);
        for index in 0..count {
            let time = index as f64 * period;
            let elapsed = time - last_instant;
            last_instant = time;
            if index > 0 {
                suite.advance(&state, elapsed);
            }
            let reading = read_sensors(&mut suite, &plant, time, &state, None, &held.input);
            let command =
                firmware(&reading, period).map_err(|reason| SimulationError::Diverged {
                    time,
                    state,
                    reason: format!("the external firmware failed: {reason}"),
                })?;
            let output = plant.drive(&command, &state, None, &power);
            power.measured_supply = output.supply;
            torques_by_sample.push((
                time,
                state,
                plant.wheel_torques(&state, None, &output.input),
            ));
            // As `run_until` steps: to the next nominal instant.
            let next = time + period;
            state = self.hold(
                &plant,
                &state,
                &mut rotors,
                &output,
                &mut power,
                time,
                next - time,
                &mut steps,
            )?;
            held = output;
            stood(&state, next)?;
        }
        Ok((torques_by_sample, state))
    }

    /// Integrates the plant over `duration` with the driver holding `output`,
    /// adding the integration steps it took to `steps` and, with a battery,
    /// the charge the driver drew to `power`.
    #[allow(clippy::too_many_arguments)]
    fn hold(
        &self,
        plant: &Plant,
        state: &State,
        rotors: &mut Option<GearState>,
        output: &DriverOutput,
        power: &mut PowerState,
        time: f64,
        duration: f64,
        steps: &mut u64,
    ) -> Result<State, SimulationError> {
        if let (Some(gear), Some(inside)) = (plant.gear, rotors.as_mut()) {
            return self.hold_geared(
                plant, &gear, state, inside, output, power, time, duration, steps,
            );
        }
        if plant.battery.is_none() {
            return self.hold_torques(plant, state, &output.input, time, duration, steps);
        }
        // The plant and the charge drawn, integrated together.
        let (plant_copy, held) = (*plant, *output);
        let mut rhs = move |_: f64, x: &SVector<f64, 8>| {
            let body: State = x.fixed_rows::<7>(0).into_owned();
            let rate = plant_copy.derivative(&body, &held.input);
            let mut out = SVector::<f64, 8>::zeros();
            out.fixed_rows_mut::<7>(0).copy_from(&rate);
            out[7] = plant_copy.battery_current(&body, None, &held);
            out
        };
        let mut start = SVector::<f64, 8>::zeros();
        start.fixed_rows_mut::<7>(0).copy_from(state);
        start[7] = power.drawn;
        let result = self.integrate(&mut rhs, time, start, duration, steps);
        match result {
            Ok(x) => {
                power.drawn = x[7];
                Ok(x.fixed_rows::<7>(0).into_owned())
            }
            // The plant's own integration names what diverged.
            Err(_) => self.hold_torques(plant, state, &output.input, time, duration, steps),
        }
    }

    /// [`Simulation::hold`] for a plant with its gears' play: the robot, its
    /// rotors (lead and rate per wheel) and the charge drawn, integrated
    /// together. A fixed-step integrator takes at least
    /// [`STEPS_PER_CONTACT_PERIOD`] steps per period of the teeth's contact.
    #[allow(clippy::too_many_arguments)]
    fn hold_geared(
        &self,
        plant: &Plant,
        gear: &Gear,
        state: &State,
        rotors: &mut GearState,
        output: &DriverOutput,
        power: &mut PowerState,
        time: f64,
        duration: f64,
        steps: &mut u64,
    ) -> Result<State, SimulationError> {
        let (plant_copy, gear_copy, held) = (*plant, *gear, *output);
        let mut rhs = move |_: f64, x: &SVector<f64, 12>| {
            let geared: GearedState = x.fixed_rows::<11>(0).into_owned();
            let (body, inside) = GearState::unpack(&geared);
            let rates = plant_copy.geared_rates(&gear_copy, &body, &inside, &held.input);
            let mut out = SVector::<f64, 12>::zeros();
            out.fixed_rows_mut::<11>(0).copy_from(&rates.packed());
            out[11] = plant_copy.battery_current(&body, Some(&inside), &held);
            out
        };
        let mut start = SVector::<f64, 12>::zeros();
        start.fixed_rows_mut::<11>(0).copy_from(&rotors.pack(state));
        start[11] = power.drawn;
        let contact_step = 1.0 / (STEPS_PER_CONTACT_PERIOD * gear.contact_frequency());
        let x = self
            .integrate_within(&mut rhs, time, start, duration, steps, contact_step)
            .map_err(|error| {
                integration_error(
                    error.map_state(|x| x.fixed_rows::<7>(0).into_owned()),
                    state,
                )
            })?;
        let (body, inside) = GearState::unpack(&x.fixed_rows::<11>(0).into_owned());
        *rotors = inside;
        power.drawn = x[11];
        Ok(body)
    }

    /// Integrates `rhs` from `time` over `duration` with the simulation's
    /// integrator, adding its steps to `steps`.
    fn integrate<const N: usize>(
        &self,
        rhs: &mut impl FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
        time: f64,
        state: SVector<f64, N>,
        duration: f64,
        steps: &mut u64,
    ) -> Result<SVector<f64, N>, IntegrateError<N>> {
        self.integrate_within(rhs, time, state, duration, steps, f64::INFINITY)
    }

    /// [`Simulation::integrate`] with a fixed step of at most `largest_step`
    /// (the adaptive integrator chooses its own).
    fn integrate_within<const N: usize>(
        &self,
        rhs: &mut impl FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
        time: f64,
        state: SVector<f64, N>,
        duration: f64,
        steps: &mut u64,
        largest_step: f64,
    ) -> Result<SVector<f64, N>, IntegrateError<N>> {
        match self.integrator {
            Integrator::Rk4 { step } => {
                let step = step.min(largest_step);
                let count = (duration / step).ceil().max(1.0);
                *steps += count as u64;
                rk4(rhs, time, state, time + duration, duration / count)
            }
            Integrator::DormandPrince(dp) => {
                dp.integrate(rhs, time, state, time + duration)
                    .map(|(x, statistics)| {
                        *steps += (statistics.accepted + statistics.rejected) as u64;
                        x
                    })
            }
        }
    }

    /// Integrates the plant over `duration` with the motor torques held,
    /// adding the integration steps it took to `steps`.
    fn hold_torques(
        &self,
        plant: &Plant,
        state: &State,
        torques: &Torques,
        time: f64,
        duration: f64,
        steps: &mut u64,
    ) -> Result<State, SimulationError> {
        let plant = *plant;
        let held = *torques;
        let mut rhs = move |_: f64, x: &State| plant.derivative(x, &held);
        let result = self.integrate(&mut rhs, time, *state, duration, steps);
        result.map_err(|error| match error {
            // Name the first rate that is not finite at the last finite state:
            // the quantity that diverged, not only that something did.
            IntegrateError::Diverged { time, state } => {
                let rate = plant.derivative(&state, &held);
                let reason = match STATE_NAMES
                    .iter()
                    .zip(rate.iter())
                    .find(|(_, value)| !value.is_finite())
                {
                    Some((name, value)) => format!(
                        "d({name})/dt = {value} at the last finite state: the state stopped being finite"
                    ),
                    None => "the state stopped being finite within one step".to_string(),
                };
                SimulationError::Diverged {
                    time,
                    state,
                    reason,
                }
            }
            other => integration_error(other, state),
        })
    }
}

/// The plausibility monitor: bounds no real wheeled inverted pendulum
/// passes, so that a run whose model or controller is wrong for its robot
/// (a centre of mass 10 m off the axle) ends as a failure naming what went
/// wrong, not as a finite but absurd result.
#[derive(Clone, Copy, Debug)]
pub struct Plausibility {
    /// The largest |v|, m/s.
    pub speed: f64,
    /// The largest |τ| of a wheel, N m.
    pub torque: f64,
}

/// The torque bound of a torque drive, in units of the robot's weight times
/// its wheels' radius, (m_b + 2 m_w) g R: 100 times what lifts the whole
/// robot by its wheels. Table I's figures peak at 187 N m, 1.7 such units;
/// a voltage drive is bounded by its motors already.
pub const PLAUSIBLE_TORQUE_IN_WEIGHT_RADII: f64 = 100.0;

impl Plausibility {
    /// The bounds of `simulation`'s robot: its speed [`crate::scenario::MAX_SPEED`],
    /// its torque the smaller of its drive's limit and
    /// [`PLAUSIBLE_TORQUE_IN_WEIGHT_RADII`] weight radii.
    #[must_use]
    pub fn of(simulation: &Simulation) -> Plausibility {
        let p = &simulation.params;
        let weight_radius = (p.m_b + 2.0 * p.m_w) * p.g * p.r;
        Plausibility {
            speed: crate::scenario::MAX_SPEED,
            torque: PLAUSIBLE_TORQUE_IN_WEIGHT_RADII * weight_radius,
        }
    }

    /// Why `state` and the applied `torques` are implausible, if they are.
    #[must_use]
    pub fn check(&self, state: &State, torques: &Torques) -> Option<String> {
        let speed = state[state::SPEED];
        if !(speed.abs() <= self.speed) {
            return Some(format!(
                "implausible: |v| = {} m/s, over {} m/s, faster than any wheeled robot (the model, its parameters or the controller is wrong for this robot)",
                crate::number::significant(speed.abs(), 4),
                self.speed
            ));
        }
        let torque = torques.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
        if !(torque <= self.torque) {
            return Some(format!(
                "implausible: |τ| = {} N m, over {} N m, 100 times the robot's weight times its wheels' radius (the model, its parameters or the controller is wrong for this robot)",
                crate::number::significant(torque, 4),
                crate::number::significant(self.torque, 4)
            ));
        }
        None
    }
}

/// What turns the plant's state into the controller's input at each sample:
/// the true state plus noise, or the sensors through an estimator; either way
/// behind the measurement delay.
enum Observer {
    Truth {
        sensor: Box<Sensor>,
        pending: VecDeque<State>,
        delay: usize,
        balance: Option<Balance>,
    },
    Estimated {
        suite: Box<SensorSuite>,
        estimator: Box<dyn Estimator>,
        /// The readings not yet delivered, each with the command that acted
        /// over the period that ended when it was taken.
        pending: VecDeque<(SensorReading, Torques)>,
        delay: usize,
        command: Torques,
        /// The state the estimator starts from: the first reading, taken at
        /// the instant it was built, is answered with it (no time has passed).
        start: Option<State>,
        /// The reading taken at the latest sample (for the sensor log).
        latest: Option<SensorReading>,
        balance: Option<Balance>,
    },
}

/// The balance-point estimate on the design model.
type Balance = wip_control::balance::BalancePoint<wip_dynamics::AnyModel>;

impl Observer {
    fn new(
        simulation: &Simulation,
        plant: &Plant,
        initial: &State,
        period: f64,
    ) -> Result<Observer, SimulationError> {
        let delay = simulation.imperfections.measurement_delay_samples;
        let balance = if simulation.compensation.balance_point {
            Some(
                Balance::new(simulation.design_model()?, Default::default())
                    .map_err(|e| invalid_in("compensation", e))?,
            )
        } else {
            None
        };
        if simulation.estimator == EstimatorKind::Truth {
            return Ok(Observer::Truth {
                sensor: Box::new(Sensor::new(&simulation.imperfections)?),
                pending: VecDeque::with_capacity(delay + 1),
                delay,
                balance,
            });
        }
        let suite = Box::new(
            SensorSuite::new(&simulation.sensors, &plant.model, 1.0 / period, initial)
                .with_rotation(simulation.imperfections.imu_rotation_matrix()),
        );
        let estimator = build_estimator(
            simulation.estimator,
            simulation.precision,
            &simulation.design_model()?,
            &simulation.sensors,
            1.0 / period,
            initial,
            suite.counts(initial),
        )
        .map_err(|error| match error {
            EstimateError::InvalidSetting(setting) => invalid_in("", setting),
            EstimateError::NonFiniteEstimate { name, value } => invalid(name, value, "finite"),
            EstimateError::NonFiniteInnovation { measurement, value } => {
                invalid(measurement, value, "finite")
            }
            EstimateError::SingularInnovation {
                measurement,
                variance,
            } => invalid(measurement, variance, "finite and > 0"),
        })?;
        Ok(Observer::Estimated {
            suite,
            estimator,
            pending: VecDeque::with_capacity(delay + 1),
            delay,
            command: Torques::zeros(),
            start: Some(*initial),
            latest: None,
            balance,
        })
    }

    /// The balance-point estimate's correction now, rad, when it runs.
    fn balance_offset(&self) -> Option<f64> {
        match self {
            Observer::Truth { balance, .. } | Observer::Estimated { balance, .. } => {
                balance.as_ref().map(Balance::offset)
            }
        }
    }

    /// The sensors' reading at the latest sample, when the observer reads
    /// sensors (an estimator runs).
    fn latest_reading(&self) -> Option<SensorReading> {
        match self {
            Observer::Truth { .. } => None,
            Observer::Estimated { latest, .. } => *latest,
        }
    }

    /// One sample: the safety layer's output once a measurement has arrived
    /// (`None` before, while the delay fills), with the estimator's view.
    #[allow(clippy::too_many_arguments)]
    fn step<C: SampledController>(
        &mut self,
        controller: &mut SafetyLayer<C>,
        instant: Instant,
        state: &State,
        rotors: Option<&GearState>,
        plant: &Plant,
        applied: &Torques,
        period: f64,
        index: usize,
    ) -> Option<(SafeOutput, Option<EstimateSample>)> {
        match self {
            Observer::Truth {
                sensor,
                pending,
                delay,
                balance,
            } => {
                pending.push_back(sensor.measure(state));
                if pending.len() > *delay {
                    let mut measurement = pending.pop_front().unwrap_or(*state);
                    if let Some(balance) = balance {
                        measurement = balance.correct(&measurement, period);
                    }
                    Some((
                        controller.update(instant.nominal, &measurement, period),
                        None,
                    ))
                } else {
                    None
                }
            }
            Observer::Estimated {
                suite,
                estimator,
                pending,
                delay,
                command,
                start,
                latest,
                balance,
            } => {
                if index > 0 {
                    suite.advance(state, instant.elapsed);
                }
                let reading = read_sensors(suite, plant, instant.time, state, rotors, applied);
                *latest = Some(reading);
                pending.push_back((reading, *command));
                if pending.len() <= *delay {
                    return None;
                }
                let (reading, acted) = pending.pop_front()?;
                let estimate = match start.take() {
                    Some(initial) => Ok(wip_control::estimator::Estimate {
                        state: initial,
                        gyro_bias: [0.0; 3],
                    }),
                    None => estimator.update(&reading, &acted, period),
                };
                let view = estimate.as_ref().ok().map(|e| EstimateSample {
                    state: e.state,
                    pitch_gyro_bias: e.gyro_bias[1],
                    true_pitch_gyro_bias: suite.gyro_bias()[1],
                });
                let corrected = estimate.map(|e| match balance {
                    Some(balance) => balance.correct(&e.state, period),
                    None => e.state,
                });
                let output = controller.update_estimated(instant.nominal, corrected, period);
                *command = output.torques;
                Some((output, view))
            }
        }
    }
}

/// One sample of [`Simulation::run_external`]: the time, s, the state, and
/// the torques the wheels received from it, N m.
pub type ExternalSample = (f64, State, Torques);

/// The fewest fixed steps per period of the gears' contact oscillation.
pub const STEPS_PER_CONTACT_PERIOD: f64 = 20.0;

/// The sensors' reading at `time` of the plant in `state` while the driver
/// holds `applied`: under the torques acting between body and wheels (the
/// motors', held from the last sample, and the axle friction's), or with
/// the gears' play at the accelerations of the robot with its rotors.
fn read_sensors(
    suite: &mut SensorSuite,
    plant: &Plant,
    time: f64,
    state: &State,
    rotors: Option<&GearState>,
    applied: &Torques,
) -> SensorReading {
    match (&plant.gear, rotors) {
        (Some(gear), Some(inside)) => {
            let rates = plant.geared_rates(gear, state, inside, applied);
            suite.read_accelerated(time, state, &rates.accelerations)
        }
        _ => {
            let acting = plant.motor_torques(state, applied) + plant.friction_torques(state);
            suite.read(time, state, &acting)
        }
    }
}

/// A sample's instant: when the controller believes it is (`nominal`, k T),
/// when it is taken (`time`, late by the loop's jitter), and the time since
/// the previous one was taken.
#[derive(Clone, Copy, Debug)]
struct Instant {
    nominal: f64,
    time: f64,
    elapsed: f64,
}

/// The loop's timing: each sample's lateness and whether its command is lost,
/// from a generator of its own (seeded from the noise's seed), so that
/// turning the timing on changes no other draw.
struct Timing {
    settings: LoopTiming,
    generator: ChaCha8Rng,
}

/// Mixed into the noise's seed for the timing's generator ("timing").
const TIMING_SEED: u64 = 0x7469_6d69_6e67;

impl Timing {
    fn new(settings: &LoopTiming, seed: u64) -> Timing {
        Timing {
            settings: *settings,
            generator: ChaCha8Rng::seed_from_u64(seed ^ TIMING_SEED),
        }
    }

    /// A draw uniform in [0, 1): the top 53 bits of the next word.
    fn uniform(&mut self) -> f64 {
        use rand_chacha::rand_core::RngCore;
        (self.generator.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// This sample's lateness, s, uniform in [0, jitter).
    fn lateness(&mut self) -> f64 {
        if self.settings.jitter > 0.0 {
            self.settings.jitter * self.uniform()
        } else {
            0.0
        }
    }

    /// Whether this sample's command misses its deadline.
    fn overrun(&mut self) -> bool {
        self.settings.overrun_rate > 0.0 && self.uniform() < self.settings.overrun_rate
    }
}

/// The sensor: the true state plus noise and bias, from a seeded generator,
/// and the IMU's pitch on the body as an offset of the pitch.
struct Sensor {
    generator: ChaCha8Rng,
    normals: [Option<Normal<f64>>; 7],
    bias: f64,
    pitch_offset: f64,
    exact: bool,
}

impl Sensor {
    fn new(imperfections: &Imperfections) -> Result<Sensor, SimulationError> {
        let noise = &imperfections.noise;
        let mut normals = [None; 7];
        for (slot, (name, std_dev)) in normals
            .iter_mut()
            .zip(STATE_NAMES.iter().zip(noise.std_dev))
        {
            if std_dev > 0.0 {
                *slot = Some(Normal::new(0.0, std_dev).map_err(|_| {
                    invalid_in(
                        "imperfections.noise",
                        InvalidValue {
                            name,
                            value: std_dev,
                            accepted: "finite and >= 0",
                        },
                    )
                })?);
            }
        }
        // The IMU's pitch on the body: the pitch it measures is the body's
        // less it (its accelerometer's tilt in its own axes).
        let pitch_offset = -imperfections.imu_rotation[1];
        Ok(Sensor {
            generator: ChaCha8Rng::seed_from_u64(noise.seed),
            normals,
            bias: noise.pitch_rate_bias,
            pitch_offset,
            exact: noise.is_off() && pitch_offset == 0.0,
        })
    }

    fn measure(&mut self, state: &State) -> State {
        if self.exact {
            return *state;
        }
        let mut measured = *state;
        for (value, normal) in measured.iter_mut().zip(&self.normals) {
            if let Some(normal) = normal {
                *value += normal.sample(&mut self.generator);
            }
        }
        measured[state::PITCH_RATE] += self.bias;
        measured[state::PITCH] += self.pitch_offset;
        measured
    }
}

/// The body fell when |α| reached π/2 (or the pitch is not a number): the
/// error both closed loops return at `time`.
fn stood(state: &State, time: f64) -> Result<(), SimulationError> {
    if state[state::PITCH].abs() < core::f64::consts::FRAC_PI_2 {
        Ok(())
    } else {
        Err(SimulationError::Diverged {
            time,
            state: *state,
            reason: "the body fell: |α| reached π/2".to_string(),
        })
    }
}

//! Scenarios: what a run is (its simulation, initial state, controller and
//! safety layer) and a named set of runs. The built-in runs that reproduce the
//! paper's Figs. 3, 4 and 7 are in [`builtin`], the TOML file format of user
//! scenarios and overlays in [`file`](mod@file). Every value is checked before anything
//! runs; an error names the key, its value and the accepted range.

pub mod builtin;
pub mod file;
pub mod gains;
pub mod sensors_file;

use core::fmt;

use wip_control::controller::ControlError;
use wip_control::position::largest_feasible_k_sigma_for;
use wip_control::safety::SafetyLimits;
use wip_dynamics::general::Params as GeneralParams;
use wip_dynamics::{AnyModel, State};

use crate::claim::Claim;
use crate::controller::ControllerSpec;
use crate::input::{check_range, InputError};
use crate::number::significant;
use crate::plant::{Drive, Imperfections};
use crate::robot::Robot;
use crate::sensors::{EstimatorKind, SensorConfig};
use crate::simulate::{Simulation, SimulationError};

pub use builtin::{
    built_in, cascade_twin, fig3, fig4, fig7, lqr, lqr_twin, parking_twin, position,
    position_gains, with_parking_law, FIG7_ALPHA_MAX, LQR_PITCH_LIMIT,
};
pub use file::{from_toml, overlay_from_file, overlay_from_toml, resolve};
pub use gains::{gains_from_file, GainsFile};
pub use sensors_file::{sensors_from_file, sensors_from_toml};

/// The largest speed a scenario may start at or command, m/s: faster than any
/// wheeled inverted pendulum (a Segway's top speed is 5.6 m/s).
pub const MAX_SPEED: f64 = 100.0;

/// The names of the built-in scenarios.
pub const BUILT_IN: [&str; 5] = ["fig3", "fig4", "fig7", "lqr", "position"];

/// The velocity controller's sample rate in the built-in scenarios, Hz. The
/// paper gives none. At 200 Hz the first sample of Fig. 3 sees α̇ = 0, so the
/// slowdown factor exp(−k̂|α̇|) of (54) is 1 for a whole period and α_r swings
/// across A_s (from +10° to −11.4° in 5 ms); from 1 kHz on the runs approach
/// the continuous-time law (max |α| stays at α(t₀) = 10°).
pub const VELOCITY_SAMPLE_RATE: f64 = 1000.0;

/// The position controller's sample rate in the built-in scenarios, Hz. Its
/// higher level runs only when |α̇| ≤ ε, so no such swing occurs: ρ(35 s) of
/// Fig. 7 is 0.3997 m at 100 Hz, 0.4002 m at 200 Hz and 0.4003 m at 1 kHz.
pub const POSITION_SAMPLE_RATE: f64 = 200.0;

/// ρ_m of Section VI-B for the built-in Fig. 7 run, as a multiple of ρ(t₀). The
/// paper asks for ρ_m > ρ(t) for all t; the run's early peak is 1.04 ρ(t₀).
/// ρ(35 s) is 0.424 m, 0.400 m and 0.379 m for ρ_m = 2.5, 2.75 and 3.0 m: a
/// smaller k_Σ is not slower here, the approach is limited by the heading.
pub const RHO_MAX_FACTOR: f64 = 1.1;

/// σ of (74) for the built-in Fig. 7 run: the paper's own example value.
pub const DEFAULT_SIGMA: f64 = 2.0;

/// The default rate of the CSV rows (and of the plotted points), Hz, where the
/// sample rate is higher: 200 points per second draw the figures' curves as
/// smoothly as 1000 (the fastest motion, the pitch loop, has a period of about
/// 0.2 s), and a 60 s run writes 3 MB instead of 15 MB.
pub const DEFAULT_OUTPUT_RATE: f64 = 200.0;

/// The most bytes of CSV one scenario may write; a run over it is refused
/// before it starts.
pub const OUTPUT_BUDGET_BYTES: u64 = 512 * 1024 * 1024;

/// The longest CSV row: 11 numbers of at most 24 characters each and their
/// separators.
pub const MAX_ROW_BYTES: u64 = 11 * 25;

/// One closed-loop run.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// The file stem of its outputs (`fig3-cz-R`, …).
    pub name: String,
    /// Its legend in the figure.
    pub label: String,
    /// Model, sample period, horizon, integrator.
    pub simulation: Simulation,
    /// The initial state.
    pub initial: State,
    /// The controller.
    pub controller: ControllerSpec,
    /// The safety layer's limits (off in the paper's figures).
    pub safety: SafetyLimits,
    /// What the run claims (what a robustness study judges it by).
    pub claim: Claim,
}

/// A named set of runs drawn in one figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// The figure's file stem.
    pub name: String,
    /// What the figure shows.
    pub title: String,
    /// The runs.
    pub runs: Vec<Run>,
    /// The name of the robot file's robot every run is on (`set_robot`);
    /// `None` for the scenario's own parameters.
    pub robot: Option<String>,
    /// Whether a scenario file's `[params]` table set the parameters: a
    /// robot file (`set_robot`) would replace them, and is refused then.
    pub parameters_from_file: bool,
    /// Whether `set_robot` scales the scenario to the robot (the built-in
    /// scenarios, written at Table I's scale; a file's are the user's own).
    pub scale_to_robot: bool,
    /// How `set_robot` scaled each run, by run name, when it did.
    pub scaling: Option<Vec<(String, RobotScaling)>>,
}

/// How a built-in scenario's run, written for Table I's 35 kg robot, becomes
/// its analogue on another robot (`Scenario::set_robot`): every length,
/// speed, rate and torque of its set-up, its claim and its controllers'
/// default tolerances, times the factor of its kind. Angles (pitch bounds,
/// headings) and times are kept. On Table I's own parameters every factor
/// is 1 and the run is unchanged.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RobotScaling {
    /// Lengths (the start's position, ρ's bounds, the parking law's radii):
    /// the robot's wheel radius over Table I's, r / 0.25 m.
    pub length: f64,
    /// Speeds (targets, the start's speed, the controllers' speed
    /// tolerances; the claims' speed bands are kept, since a robot's sensors
    /// resolve its speed in m/s whatever its size): √length (a pendulum's speeds scale
    /// as the square root of its size), lowered where needed so that the
    /// run's largest speed is at most half the speed the robot can hold.
    pub speed: f64,
    /// Rates (the start's yaw rate, the controllers' rate tolerances and
    /// rates): speed over length.
    pub rate: f64,
    /// Torques (the LQR's torque tolerance, Table I's 10 N m times this):
    /// by Bryson's rule on the wheels' torque limit where there is one (a
    /// voltage drive's stall torque), [`TORQUE_TOLERANCE_SHARE`] of it; on a
    /// robot without one, the body's gravity torque per radian, m_b g c_z,
    /// over Table I's at c_z = R (35 × 9.81 × 0.25 N m).
    pub torque: f64,
    /// The largest speed the robot holds, m/s (`None` where nothing limits
    /// it).
    pub top_speed: Option<f64>,
    /// The largest lean the run's controllers may take, rad: the lean whose
    /// gravity torque m_b g c_z sin α is [`LEAN_TORQUE_SHARE`] of what the
    /// two wheels' torque limit gives (the rest left to control), where that
    /// is below π/2 (`None` where nothing limits it). A pitch bound above it
    /// (α_m, α_max, the LQR's and the cascade's) is lowered to it.
    pub pitch_limit: Option<f64>,
}

/// The LQR's torque tolerance on a robot with a torque limit, as a share of
/// it (see [`RobotScaling::torque`]). Measured on Fig. 3 with the realistic
/// set and the EKF (`docs/results.md`): on the Balboa, tolerances of 6 % to
/// 17 % of its stall torque let the sensors' noise drive speed wobbles past
/// the band (0 or 1 of 30 trials hold), 37 % and 50 % hold 30 of 30; on a
/// 0.5 kg robot of 30:1 gearmotors 22 % holds none, 44 % all.
pub const TORQUE_TOLERANCE_SHARE: f64 = 0.5;

/// The share of the wheels' torque limit a scaled run's steadiest lean may
/// take (see [`RobotScaling::pitch_limit`]).
pub const LEAN_TORQUE_SHARE: f64 = 0.7;

impl RobotScaling {
    /// The scaling of `run`, already on `robot`'s parameters and drive.
    #[must_use]
    pub fn of(run: &Run, robot: &GeneralParams) -> RobotScaling {
        let table_i = wip_dynamics::Params::table_i();
        let length = robot.r / table_i.r;
        let torque_limit = run.torque_limit();
        let torque = if torque_limit.is_finite() {
            TORQUE_TOLERANCE_SHARE * torque_limit / 10.0
        } else {
            (robot.m_b * robot.g * robot.c_z) / (table_i.m_b * table_i.g * table_i.c_z)
        };
        let top_speed = run.largest_holdable_speed();
        let fastest = run.largest_speed();
        let mut speed = length.sqrt();
        if fastest > 0.0 && fastest * speed > 0.5 * top_speed {
            speed = 0.5 * top_speed / fastest;
        }
        let lean = LEAN_TORQUE_SHARE * 2.0 * torque_limit / (robot.m_b * robot.g * robot.c_z);
        RobotScaling {
            length,
            speed,
            rate: speed / length,
            torque,
            top_speed: Some(top_speed).filter(|speed| speed.is_finite()),
            pitch_limit: (lean < 1.0).then(|| lean.asin()),
        }
    }

    /// Whether every factor is 1 (Table I's own robot).
    #[must_use]
    pub fn is_identity(&self) -> bool {
        self.length == 1.0
            && self.speed == 1.0
            && self.rate == 1.0
            && self.torque == 1.0
            && self.pitch_limit.is_none()
    }
}

/// A scenario that cannot be built as asked.
#[derive(Clone, Debug, PartialEq)]
pub enum ScenarioError {
    /// A value, key or table of an input file or a flag.
    Input(InputError),
    /// A name that is neither a built-in scenario nor a `.toml` file.
    UnknownScenario {
        /// The name as given.
        name: String,
    },
    /// A run whose simulation settings are refused.
    Simulation {
        /// The run.
        run: String,
        /// The robot it was set on, if any.
        robot: Option<String>,
        /// Why.
        error: Box<SimulationError>,
    },
    /// A run whose controller refuses its gains (or, for the LQR, its design).
    Controller {
        /// The run.
        run: String,
        /// The controller's table (`velocity`, …).
        table: &'static str,
        /// Why.
        error: Box<ControlError>,
    },
    /// A run whose target speed the robot cannot hold (see
    /// [`Run::largest_holdable_speed`]).
    Unholdable {
        /// The run.
        run: String,
        /// The robot it was set on, if any.
        robot: Option<String>,
        /// The target speed, m/s.
        speed: f64,
        /// The largest speed it can hold, m/s.
        largest: f64,
        /// The axle's viscous friction, N m s/rad.
        viscous: f64,
        /// The axle's Coulomb friction, N m.
        coulomb: f64,
        /// Whether the motors are voltage-driven (their back-EMF limits too).
        voltage_drive: bool,
    },
    /// A scenario whose CSV output would exceed [`OUTPUT_BUDGET_BYTES`].
    OutputBudget {
        /// The scenario.
        scenario: String,
        /// The estimate, bytes.
        estimate: u64,
    },
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let on = |robot: &Option<String>| {
            robot
                .as_ref()
                .map_or(String::new(), |robot| format!("on robot `{robot}`: "))
        };
        match self {
            ScenarioError::Input(error) => write!(f, "{error}"),
            ScenarioError::UnknownScenario { name } => write!(
                f,
                "unknown scenario `{name}`: accepted values are {} or a path to a .toml file",
                BUILT_IN.join(", ")
            ),
            ScenarioError::Simulation { run, robot, error } => {
                write!(f, "{}run `{run}`: {error}", on(robot))
            }
            ScenarioError::Controller { run, table, error } => {
                write!(f, "run `{run}`: [{table}]: {error}")
            }
            ScenarioError::Unholdable { run, robot, speed, largest, viscous, coulomb, voltage_drive } => {
                let (speed, largest) = (significant(*speed, 4), significant(*largest, 4));
                // What holds the speed back: the friction only when there is
                // some, and the back-EMF only on a voltage drive.
                let cause = match (*viscous > 0.0 || *coulomb > 0.0, *voltage_drive) {
                    (true, true) => format!("the axle friction (viscous {} N m s/rad, Coulomb {} N m) and the motors' back-EMF need more than the torque limit or the supply voltage gives", significant(*viscous, 4), significant(*coulomb, 4)),
                    (true, false) => format!("the axle friction (viscous {} N m s/rad, Coulomb {} N m) needs more than the torque limit", significant(*viscous, 4), significant(*coulomb, 4)),
                    (false, _) => "the motors' back-EMF leaves no torque at that wheel speed from the supply voltage".to_string(),
                };
                write!(
                    f,
                    "{}run `{run}`: the target speed {speed} m/s cannot be held: {cause}; accepted are speeds up to {largest} m/s",
                    on(robot)
                )
            }
            ScenarioError::OutputBudget { scenario, estimate } => write!(
                f,
                "the output of `{scenario}` would be about {} MB of CSV, over the budget of {} MB: lower `output_rate` (or --output-rate HZ), the horizon or the sample rate",
                estimate / 1_000_000,
                OUTPUT_BUDGET_BYTES / 1_000_000
            ),
        }
    }
}

impl std::error::Error for ScenarioError {}

impl ScenarioError {
    /// The same error, said of a run on the robot `name` where it is about a run.
    #[must_use]
    pub fn on_robot(mut self, name: &str) -> Self {
        if let ScenarioError::Simulation { robot, .. } | ScenarioError::Unholdable { robot, .. } =
            &mut self
        {
            *robot = Some(name.to_string());
        }
        self
    }
}

impl From<InputError> for ScenarioError {
    fn from(error: InputError) -> Self {
        ScenarioError::Input(error)
    }
}

/// The stride of the kept samples for an output rate at a sample rate: every
/// `round(sample_rate / output_rate)`-th sample, at least every one.
#[must_use]
pub fn output_stride(sample_rate: f64, output_rate: f64) -> usize {
    (sample_rate / output_rate).round().max(1.0) as usize
}

impl Scenario {
    /// The estimated size of its CSV output, bytes: the kept rows at the
    /// longest row.
    #[must_use]
    pub fn estimated_output_bytes(&self) -> u64 {
        self.runs
            .iter()
            .map(|run| {
                let rows = run
                    .simulation
                    .sample_count()
                    .div_ceil(run.simulation.output_stride) as u64
                    + 2;
                rows * MAX_ROW_BYTES
            })
            .sum()
    }

    /// Refuses a scenario whose output would exceed [`OUTPUT_BUDGET_BYTES`],
    /// naming the estimate and the budget.
    pub fn check_output_budget(&self) -> Result<(), ScenarioError> {
        let estimate = self.estimated_output_bytes();
        if estimate > OUTPUT_BUDGET_BYTES {
            return Err(ScenarioError::OutputBudget {
                scenario: self.name.clone(),
                estimate,
            });
        }
        Ok(())
    }

    /// Sets the output rate of every run, Hz; it must lie in (0, sample rate].
    pub fn set_output_rate(&mut self, output_rate: f64) -> Result<(), ScenarioError> {
        for run in &mut self.runs {
            let rate = 1.0 / run.simulation.sample_period;
            check_range(
                "output_rate",
                output_rate,
                output_rate > 0.0 && output_rate <= rate * (1.0 + 1e-12),
                "in (0, sample_rate] Hz",
            )?;
            run.simulation.output_stride = output_stride(rate, output_rate);
        }
        Ok(())
    }

    /// Feeds every run's controller from `estimator` on the sensors `sensors`
    /// (the defaults when `None`); the IMU may not be faster than a run's
    /// controller.
    pub fn set_sensing(
        &mut self,
        sensors: Option<SensorConfig>,
        estimator: EstimatorKind,
    ) -> Result<(), ScenarioError> {
        for run in &mut self.runs {
            if let Some(sensors) = sensors {
                run.simulation.sensors = sensors;
            }
            run.simulation.estimator = estimator;
            run.simulation
                .validate()
                .map_err(|error| ScenarioError::Simulation {
                    run: run.name.clone(),
                    robot: None,
                    error: Box::new(error),
                })?;
        }
        Ok(())
    }

    /// Runs every run's controller and estimator in `precision` (the plant
    /// stays in f64).
    /// Makes every run record its sensors' log ([`crate::sensor_log`]).
    pub fn set_log_sensors(&mut self, log: bool) {
        for run in &mut self.runs {
            run.simulation.log_sensors = log;
        }
    }

    /// Runs every run's controller in `precision`.
    pub fn set_precision(&mut self, precision: crate::precision::Precision) {
        for run in &mut self.runs {
            run.simulation.precision = precision;
        }
    }

    /// Runs every run on `robot`: its parameters (the plant's, before any
    /// mismatch), its drive and its IMU mount. Where the robot's parameters
    /// differ from the run's, a position law's k_Σ is chosen again by the rule
    /// of (77) for the robot (the largest feasible, see
    /// `largest_feasible_k_sigma_for`), since Table I's would not fit another
    /// robot. With `ignore_rotor` the controllers and estimators are designed
    /// with J_r = 0 while the plant keeps the robot's rotor: what the common
    /// model that leaves the rotor out costs.
    pub fn set_robot(&mut self, robot: &Robot, ignore_rotor: bool) -> Result<(), ScenarioError> {
        let design = ignore_rotor.then_some(GeneralParams {
            rotor_inertia: 0.0,
            ..robot.params
        });
        let model = AnyModel::new(&design.unwrap_or(robot.params))
            .map_err(|e| InputError::from_invalid_value("parameters", e))?;
        if self.parameters_from_file {
            return Err(InputError::conflict(
                "params",
                format!(
                    "scenario `{}` sets the robot's parameters in its [params] table, and --robot would replace them all without a word: give one of the two (a robot file holds every parameter)",
                    self.name
                ),
            )
            .into());
        }
        self.collapse_parameter_setups(robot);
        self.robot = Some(robot.name.clone());
        let changed: Vec<bool> = self
            .runs
            .iter()
            .map(|run| run.simulation.params != robot.params)
            .collect();
        for run in &mut self.runs {
            run.simulation.params = robot.params;
            run.simulation.design = design;
            run.simulation.drive = robot.drive;
            run.simulation.sensors.mount = robot.imu;
        }
        if self.scale_to_robot {
            let mut scalings = Vec::with_capacity(self.runs.len());
            for run in &mut self.runs {
                let scaling = RobotScaling::of(run, &robot.params);
                if !scaling.is_identity() {
                    run.scale(&scaling);
                }
                scalings.push((run.name.clone(), scaling));
            }
            if scalings.iter().any(|(_, s)| !s.is_identity()) {
                self.scaling = Some(scalings);
            }
        }
        for (run, changed) in self.runs.iter_mut().zip(changed) {
            if changed {
                if let ControllerSpec::Position {
                    gains,
                    alpha_max,
                    rho_max,
                } = &mut run.controller
                {
                    gains.k_sigma =
                        largest_feasible_k_sigma_for(&model, *alpha_max, gains.sigma, *rho_max);
                }
            }
            // The cascade's gains not set by the user are the robot's own.
            if let ControllerSpec::Cascade {
                gains, set_by_user, ..
            } = &mut run.controller
            {
                let design = design.unwrap_or(robot.params).paper();
                *gains = crate::controller::cascade_gains(
                    &design,
                    gains.pitch_limit,
                    gains,
                    *set_by_user,
                );
            }
            run.simulation.validate().map_err(|error| {
                ScenarioError::Simulation {
                    run: run.name.clone(),
                    robot: None,
                    error: Box::new(error),
                }
                .on_robot(&robot.name)
            })?;
            run.check_target()
                .map_err(|error| error.on_robot(&robot.name))?;
        }
        Ok(())
    }

    /// Runs that differ only in their parameters (Fig. 3's c_z = R and
    /// c_z = 3R) would be the same run on one robot: each such group becomes
    /// its first run, named by the group's common name and labelled with the
    /// robot's values of the parameters that told them apart (`c_z = 0.045
    /// m`), so that no run on the robot is labelled with a parameter it does
    /// not have.
    fn collapse_parameter_setups(&mut self, robot: &Robot) {
        let same_but_parameters = |a: &Run, b: &Run| {
            let mut b = b.clone();
            b.name.clone_from(&a.name);
            b.label.clone_from(&a.label);
            b.simulation.params = a.simulation.params;
            if let (
                ControllerSpec::Position { gains: ga, .. },
                ControllerSpec::Position { gains: gb, .. },
            ) = (&a.controller, &mut b.controller)
            {
                // Chosen again for the robot below: it follows the parameters.
                gb.k_sigma = ga.k_sigma;
            }
            if let (
                ControllerSpec::Cascade {
                    gains: ga,
                    set_by_user: sa,
                    ..
                },
                ControllerSpec::Cascade {
                    gains: gb,
                    set_by_user: sb,
                    ..
                },
            ) = (&a.controller, &mut b.controller)
            {
                // The gains the user did not set follow the parameters (and
                // are chosen again for the robot below); those set must agree.
                let mut user_a = *ga;
                let mut user_b = *gb;
                let agree = sa == sb
                    && crate::controller::CASCADE_GAINS
                        .iter()
                        .enumerate()
                        .filter(|(k, _)| sa & (1 << k) != 0)
                        .all(|(_, gain)| *(gain.field)(&mut user_a) == *(gain.field)(&mut user_b));
                if agree {
                    *gb = *ga;
                }
            }
            *a == b
        };
        let mut kept: Vec<Run> = Vec::new();
        let mut groups: Vec<Vec<Run>> = Vec::new();
        for run in self.runs.drain(..) {
            match kept.iter().position(|k| same_but_parameters(k, &run)) {
                Some(i) => groups[i].push(run),
                None => {
                    kept.push(run.clone());
                    groups.push(vec![run]);
                }
            }
        }
        for (run, group) in kept.iter_mut().zip(&groups) {
            if group.len() < 2 {
                continue;
            }
            let first = group[0].simulation.params.fields();
            let differing: Vec<String> = robot
                .params
                .fields()
                .iter()
                .enumerate()
                .filter(|(i, _)| {
                    group
                        .iter()
                        .any(|r| r.simulation.params.fields()[*i].1 != first[*i].1)
                })
                .map(|(_, (name, value))| format!("{name} = {}", significant(*value, 4)))
                .collect();
            let name = common_prefix(group.iter().map(|r| r.name.as_str()));
            let label = common_prefix(group.iter().map(|r| r.label.as_str()));
            run.name = name.trim_end_matches(['-', '_']).to_string();
            let mut label = label.trim_end();
            if let Some(head) = label.strip_suffix('=') {
                // "c_z =" or "LQR, c_z =": the values below name the parameter.
                let head = head.trim_end();
                label = head.rfind([' ', ',']).map_or("", |i| &head[..i]);
            }
            let label = label.trim_end_matches([',', ' ']);
            run.label = if label.is_empty() {
                differing.join(", ")
            } else {
                format!("{label}, {}", differing.join(", "))
            };
        }
        self.runs = kept;
    }

    /// Applies the safety limits and the imperfections of an overlay to every run.
    pub fn apply(&mut self, overlay: &Overlay) -> Result<(), ScenarioError> {
        for run in &mut self.runs {
            if let Some(safety) = overlay.safety {
                run.safety = safety;
            }
            if let Some(imperfections) = overlay.imperfections {
                run.simulation.imperfections = imperfections;
            }
            if let Some(compensation) = overlay.compensation {
                run.simulation.compensation = compensation;
            }
            run.simulation
                .validate()
                .map_err(|error| ScenarioError::Simulation {
                    run: run.name.clone(),
                    robot: None,
                    error: Box::new(error),
                })?;
            run.check_target()?;
        }
        Ok(())
    }
}

impl Run {
    /// The largest heading speed the robot can hold, m/s: at a steady speed v
    /// each wheel turns at ω = v/R relative to the body, and its motor must
    /// supply the axle friction c_c + c_v ω with at most τ_max, the smaller
    /// of the motor limit and the safety layer's torque limit, so
    /// v_max = R (τ_max − c_c)/c_v (R of the plant). Without viscous friction
    /// or without a torque limit every speed can be held. A voltage-driven
    /// robot's motor supplies at most τ_s − d ω, with the stall torque
    /// τ_s = N k_t V_s/R_m and the back-EMF damping d = N² k_t k_e/R_m, so
    /// also ω ≤ (τ_s − c_c)/(d + c_v).
    #[must_use]
    pub fn largest_holdable_speed(&self) -> f64 {
        let imperfections = &self.simulation.imperfections;
        let limit = imperfections
            .motor_torque_limit
            .min(self.safety.torque_limit);
        let friction = imperfections.friction;
        let plant = imperfections.plant_params(&self.simulation.params);
        let speed = if friction.viscous > 0.0 && limit.is_finite() {
            (plant.r * (limit - friction.coulomb) / friction.viscous).max(0.0)
        } else {
            f64::INFINITY
        };
        match self.simulation.drive {
            Drive::Torque => speed,
            Drive::Voltage(motor) => {
                let n = plant.gear_ratio;
                let stall = motor.stall_torque(n);
                let damping = motor.back_emf_damping(n);
                let back_emf_limited =
                    (plant.r * (stall - friction.coulomb) / (damping + friction.viscous)).max(0.0);
                speed.min(back_emf_limited)
            }
        }
    }

    /// The wheels' torque limit the controllers are designed with, N m (∞
    /// for none): the safety layer's or the motors', whichever is lower (the
    /// LQR's anti-windup, the cascade's output limit).
    #[must_use]
    pub fn controller_torque_limit(&self) -> f64 {
        self.safety
            .torque_limit
            .min(self.simulation.imperfections.motor_torque_limit)
    }

    /// Each wheel's torque limit, N m (∞ for none): the safety layer's, the
    /// motors', and for a voltage drive the stall torque.
    #[must_use]
    pub fn torque_limit(&self) -> f64 {
        let limit = self.controller_torque_limit();
        match self.simulation.drive {
            Drive::Torque => limit,
            Drive::Voltage(motor) => {
                limit.min(motor.stall_torque(self.simulation.params.gear_ratio))
            }
        }
    }

    /// The largest speed of the run's set-up, m/s: its start's, its target's
    /// and, for the parking law, its reference speed's bound.
    #[must_use]
    pub fn largest_speed(&self) -> f64 {
        let start = self.initial[wip_dynamics::state::SPEED].abs();
        match &self.controller {
            ControllerSpec::Velocity { target, .. }
            | ControllerSpec::Lqr { target, .. }
            | ControllerSpec::Cascade { target, .. } => start.max(target.speed.abs()),
            ControllerSpec::Position { .. } | ControllerSpec::Parking { .. } => start,
        }
    }

    /// The run scaled to a robot by `scaling` (see [`RobotScaling`]): the
    /// start's position, speed and yaw rate; the targets; ρ's bounds; the
    /// claim's speed and Fig. 7's ρ bound (the speed bands and the parking
    /// law's 1 cm kept); the pitch bounds
    /// where the motors cannot hold them; the LQR's and the parking law's
    /// default tolerances (a gains file, applied after, sets its own).
    pub fn scale(&mut self, scaling: &RobotScaling) {
        use wip_dynamics::state;
        let RobotScaling {
            length,
            speed,
            rate,
            torque,
            ..
        } = *scaling;
        self.initial[state::X_O] *= length;
        self.initial[state::Y_O] *= length;
        self.initial[state::SPEED] *= speed;
        self.initial[state::YAW_RATE] *= rate;
        let lean = |bound: &mut f64| {
            if let Some(limit) = scaling.pitch_limit {
                *bound = bound.min(limit);
            }
        };
        match &mut self.controller {
            ControllerSpec::Velocity {
                gains,
                alpha_m,
                target,
            } => {
                target.speed *= speed;
                let before = *alpha_m;
                lean(alpha_m);
                // Table I's gains follow α_m (k_v of (51)).
                if *gains == wip_control::velocity::VelocityGains::table_i(before) {
                    *gains = wip_control::velocity::VelocityGains::table_i(*alpha_m);
                }
            }
            ControllerSpec::Cascade { gains, target, .. } => {
                target.speed *= speed;
                lean(&mut gains.pitch_limit);
            }
            ControllerSpec::Lqr {
                weights,
                target,
                pitch_limit,
            } => {
                target.speed *= speed;
                lean(pitch_limit);
                if *weights == wip_control::lqr_velocity::LqrWeights::default_weights() {
                    *weights =
                        wip_control::lqr_velocity::LqrWeights::scaled(length, speed, rate, torque);
                }
            }
            ControllerSpec::Position {
                rho_max, alpha_max, ..
            } => {
                // Table II's gains are kept; k_Σ is chosen again for the
                // robot at the scaled ρ_m.
                *rho_max *= length;
                lean(alpha_max);
            }
            ControllerSpec::Parking { gains, alpha_max } => {
                lean(alpha_max);
                if *gains == wip_control::parking::ParkingGains::default_gains() {
                    *gains = wip_control::parking::ParkingGains::scaled(length, speed, rate);
                }
            }
        }
        match &mut self.claim {
            Claim::Velocity { speed: claimed, .. } => *claimed *= speed,
            Claim::Position {
                rho_bound,
                pitch_bound,
            } => {
                // Fig. 7's bound is a share of its start's distance; the
                // parking law's, a parked robot within 1 cm, is kept, as the
                // speed bands are: the sensors resolve a position in metres
                // whatever the robot's size.
                if !matches!(self.controller, ControllerSpec::Parking { .. }) {
                    *rho_bound *= length;
                }
                lean(pitch_bound);
            }
        }
    }

    /// Refuses a target speed the robot cannot hold (see
    /// [`Run::largest_holdable_speed`]), naming the largest feasible one.
    pub fn check_target(&self) -> Result<(), ScenarioError> {
        let (ControllerSpec::Velocity { target, .. }
        | ControllerSpec::Lqr { target, .. }
        | ControllerSpec::Cascade { target, .. }) = self.controller
        else {
            return Ok(());
        };
        let largest = self.largest_holdable_speed();
        if target.speed.abs() > largest {
            let friction = self.simulation.imperfections.friction;
            return Err(ScenarioError::Unholdable {
                run: self.name.clone(),
                robot: None,
                speed: target.speed,
                largest,
                viscous: friction.viscous,
                coulomb: friction.coulomb,
                voltage_drive: matches!(self.simulation.drive, Drive::Voltage(_)),
            });
        }
        Ok(())
    }
}

/// The safety limits and imperfections of an overlay file.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Overlay {
    /// The `[safety]` table, if given.
    pub safety: Option<SafetyLimits>,
    /// The `[imperfections]` table, if given.
    pub imperfections: Option<Imperfections>,
    /// The `[compensation]` table, if given.
    pub compensation: Option<crate::power::Compensation>,
    /// `[robustness] initial_spread`: half-widths of a uniform spread of the
    /// initial state, per state (zero where not given).
    pub initial_spread: [f64; 7],
}

/// The longest common prefix of `texts`, cut at a character boundary.
fn common_prefix<'a>(mut texts: impl Iterator<Item = &'a str>) -> String {
    let Some(first) = texts.next() else {
        return String::new();
    };
    let mut end = first.len();
    for text in texts {
        end = first[..end]
            .char_indices()
            .zip(text.chars())
            .find(|((_, a), b)| a != b)
            .map_or(end.min(text.len()), |((i, _), _)| i);
    }
    first[..end].to_string()
}

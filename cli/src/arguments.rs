//! The command line of `wip`, parsed by clap: the commands, their flags and
//! the parsers of the values clap cannot check by type alone. The binary
//! (`src/main.rs`) runs what this parses; tests parse argument lists here
//! without starting a process.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use crate::robustness::Shard;

/// Simulate the wheeled inverted pendulum of Pathak, Franch and Agrawal
/// (IEEE T-RO 2005) under its controllers, and study their robustness.
#[derive(Parser, Debug)]
#[command(name = "wip", version, arg_required_else_help = true)]
pub struct Cli {
    #[command(subcommand)]
    /// The command.
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run a scenario and write its CSV rows, summary.json and figure.
    #[command(
        args_conflicts_with_subcommands = true,
        subcommand_negates_reqs = true,
        allow_negative_numbers = true
    )]
    Simulate(Simulate),
    /// Run a Monte Carlo study of a scenario under parameter uncertainty.
    #[command(allow_negative_numbers = true)]
    Robustness(Robustness),
    /// Merge the shards of a study (`wip robustness --shard k/n`) into the files of one run.
    RobustnessMerge(RobustnessMerge),
    /// Tune a controller's gains by CMA-ES over a Monte Carlo study of a scenario.
    Tune(Tune),
    /// Measure the emitted dynamics in f32 against f64 at random states.
    Accuracy(Accuracy),
    /// Identify a robot's parameters from its sensor logs: robot.toml, identification.json, fit.png.
    Identify(Identify),
    /// Write speed and yaw-rate references that excite every base parameter: a CSV and a scenario.
    Excite(Excite),
    /// Identify random robots from their simulated logs and judge it against the truth.
    IdentifyStudy(IdentifyStudy),
    /// Write the gains a firmware applies for one controller on a robot: K, feedforward, PID gains in hobby units, the torque-to-duty map.
    #[command(allow_negative_numbers = true)]
    Gains(Gains),
    /// Build the C library a robot's firmware links for one controller: libwip_firmware.a, wip_firmware.h, example.c.
    #[command(allow_negative_numbers = true)]
    Export(Export),
}

/// The controllers `wip export --controller` accepts.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExportedController {
    /// The paper's velocity controller of Section V (default scenario fig3).
    Velocity,
    /// The LQR baseline velocity controller (default scenario lqr).
    Lqr,
    /// The paper's position controller of Section VI (default scenario fig7).
    Position,
    /// The parking law (default scenario position, its run position-new).
    Parking,
    /// The cascaded PID of hobby firmwares (default scenario cli/scenarios/cascade.toml).
    Cascade,
}

/// The estimators a firmware runs (`wip export --estimator`).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum FirmwareEstimator {
    /// The complementary filter.
    Complementary,
    /// The extended Kalman filter.
    Ekf,
}

/// The run a firmware's controller runs in (`wip gains`, `wip export`).
#[derive(Args, Debug)]
pub struct FirmwareRun {
    /// The controller.
    #[arg(long, value_name = "NAME", value_enum)]
    pub controller: ExportedController,
    /// The scenario whose first run of that controller is taken: a built-in one or a TOML file (default: the controller's, see --controller).
    #[arg(long, value_name = "SCENARIO")]
    pub scenario: Option<String>,
    /// A robot file (robots/*.toml): the run on that robot's parameters, drive and IMU mount, at its scale.
    #[arg(long, value_name = "FILE")]
    pub robot: Option<PathBuf>,
    /// A gains file (written by `wip tune`): its table for the controller sets the gains; gains tuned for another robot are refused.
    #[arg(long, value_name = "FILE")]
    pub gains: Option<PathBuf>,
}

/// The arguments of `wip gains`.
#[derive(Args, Debug)]
pub struct Gains {
    #[command(flatten)]
    pub run: FirmwareRun,
    /// The file the report is written to (TOML); standard output without it.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// The arguments of `wip export`.
#[derive(Args, Debug)]
pub struct Export {
    #[command(flatten)]
    pub run: FirmwareRun,
    /// A TOML file whose `[sensors]` table describes the IMU and the encoders (default: an MPU-6050 0.3 m above the axle, 1024 counts per revolution).
    #[arg(long, value_name = "FILE")]
    pub sensors: Option<PathBuf>,
    /// The estimator the firmware runs on the sensors.
    #[arg(long, value_name = "NAME", value_enum, default_value_t = FirmwareEstimator::Ekf)]
    pub estimator: FirmwareEstimator,
    /// The float type the firmware computes in: f64, or f32 for a single-precision FPU (a Cortex-M4F).
    #[arg(long, value_name = "TYPE", default_value = "f64")]
    pub precision: wip_sim::precision::Precision,
    /// A target triple to build for (thumbv7em-none-eabihf for a Cortex-M4F, once rustup has it); default the host's.
    #[arg(long, value_name = "TRIPLE")]
    pub target: Option<String>,
    /// The firmware's tilt trip, rad, in (0, π/2]: past it the motors are cut (a run whose own trip is lower keeps its own).
    #[arg(long, value_name = "RAD", default_value_t = 0.5, value_parser = tilt)]
    pub tilt_limit: f64,
    /// Link std: for a controller that runs on Linux (a Raspberry Pi); its float functions are then the simulator's, bit for bit.
    #[arg(long)]
    pub with_std: bool,
    /// The directory the files are written to (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// The arguments of `wip identify-study`.
#[derive(Args, Debug)]
pub struct IdentifyStudy {
    /// The directory the files are written to (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Random robots, from 2 to 1000 (half with a torque drive, half geared in volts).
    #[arg(long, value_name = "N", default_value_t = 100, value_parser = whole::<2, 1000>)]
    pub robots: usize,
    /// Trials per robot and design in the payoff, from 1 to 1000.
    #[arg(long, value_name = "N", default_value_t = 20, value_parser = whole::<1, 1000>)]
    pub trials: usize,
    /// The excitation's length, s, from 20 to 600.
    #[arg(long, value_name = "S", default_value_t = 60.0, value_parser = positive)]
    pub duration: f64,
    /// The seed, a whole number from 0 to 2^64 - 1.
    #[arg(long, value_name = "S", default_value_t = 2026, value_parser = seed)]
    pub seed: u64,
    /// Worker threads (default: every core).
    #[arg(long, value_name = "N", value_parser = whole::<1, 1024>)]
    pub threads: Option<usize>,
    /// Log the excitation with ideal sensors (no noise, bias or quantization): the method's floor.
    #[arg(long)]
    pub ideal_sensors: bool,
    /// The identification's low-pass cutoff, Hz (as `wip identify --cutoff`).
    #[arg(long, value_name = "HZ", default_value_t = 5.0, value_parser = positive)]
    pub cutoff: f64,
}

/// The arguments of `wip identify`.
#[derive(Args, Debug)]
pub struct Identify {
    /// The known file: what a scale, a ruler and a datasheet give (TOML).
    #[arg(long, value_name = "FILE")]
    pub known: PathBuf,
    /// A sensor log (CSV, as `wip simulate --log` writes); repeat for several.
    #[arg(long, value_name = "LOG", required = true)]
    pub log: Vec<PathBuf>,
    /// A log to validate on (never fitted): prediction errors one sample and 0.5 s ahead.
    #[arg(long, value_name = "LOG")]
    pub validate: Option<PathBuf>,
    /// The directory the files are written to (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// The low-pass filter's cutoff, Hz, applied alike to both sides of the regression.
    #[arg(long, value_name = "HZ", default_value_t = 5.0, value_parser = positive)]
    pub cutoff: f64,
    /// The Coulomb friction's smoothing rate ω_c of tanh(ω/ω_c), rad/s.
    #[arg(long, value_name = "RAD_PER_S", default_value_t = 0.1, value_parser = positive)]
    pub coulomb_rate: f64,
}

/// The arguments of `wip excite`.
#[derive(Args, Debug)]
pub struct Excite {
    /// The known file (TOML, as for `wip identify`).
    #[arg(long, value_name = "FILE")]
    pub known: PathBuf,
    /// The directory the files are written to (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// The references' length, s, from 10 to 3600.
    #[arg(long, value_name = "S", default_value_t = 60.0, value_parser = positive)]
    pub duration: f64,
    /// The largest speed reference, m/s (default: what the robot's size allows).
    #[arg(long, value_name = "M_PER_S", value_parser = positive)]
    pub max_speed: Option<f64>,
}

/// The arguments of `wip accuracy`.
#[derive(Args, Debug)]
pub struct Accuracy {
    /// The directory the files are written to (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Random states per robot, from 1 to 10000000.
    #[arg(long, value_name = "N", default_value_t = 100_000, value_parser = whole::<1, 10_000_000>)]
    pub states: usize,
    /// The seed of the states, a whole number from 0 to 2^64 - 1.
    #[arg(long, value_name = "S", default_value_t = 2026, value_parser = seed)]
    pub seed: u64,
}

#[derive(Args, Debug)]
pub struct Simulate {
    #[command(subcommand)]
    /// `position-sweep`, if given.
    pub sweep: Option<SimulateCommand>,
    #[command(flatten)]
    /// The scenario's arguments otherwise.
    pub scenario: SimulateScenario,
}

#[derive(Subcommand, Debug)]
pub enum SimulateCommand {
    /// Run both position laws (the paper's and the parking law) from many seeded starts.
    #[command(allow_negative_numbers = true)]
    PositionSweep(PositionSweep),
}

/// The arguments of `wip simulate <SCENARIO>`.
#[derive(Args, Debug)]
pub struct SimulateScenario {
    /// A built-in scenario (fig3, fig4, fig7, lqr, position) or a TOML file.
    #[arg(value_name = "SCENARIO", required = true)]
    pub scenario: Option<String>,
    /// The directory the files are written to (created if missing).
    #[arg(long, value_name = "DIR", required = true)]
    pub out: Option<PathBuf>,
    /// CSV rows per second, in (0, sample_rate] Hz; default the scenario's, at most 200 Hz.
    #[arg(long, value_name = "HZ", value_parser = rate)]
    pub output_rate: Option<f64>,
    /// A TOML file whose `[safety]` and `[imperfections]` tables apply to every run.
    #[arg(long, value_name = "FILE")]
    pub imperfections: Option<PathBuf>,
    #[command(flatten)]
    pub sensing: Sensing,
    /// A robot file (robots/*.toml): every run on that robot's parameters, drive and IMU mount.
    #[arg(long, value_name = "FILE")]
    pub robot: Option<PathBuf>,
    /// With --robot: design the controllers and estimators with J_r = 0 while the plant keeps the robot's rotor.
    #[arg(long, requires = "robot")]
    pub ignore_rotor: bool,
    /// A gains file (written by `wip tune`): its `[velocity]`, `[lqr]`, `[position]` and `[parking]` tables set those controllers' gains in every run.
    #[arg(long, value_name = "FILE")]
    pub gains: Option<PathBuf>,
    /// Also write each run's sensor log, `DIR/<run>.log.csv`: the simulated
    /// IMU and encoders (`--sensors`) and the commands, one row per control
    /// sample, as a firmware should record it for `wip identify`.
    #[arg(long)]
    pub log: bool,
}

/// What feeds the controllers of every run or trial: the sensors, the
/// estimator on them, and the float type they compute in. `wip simulate`,
/// `wip robustness` and `wip tune` take it alike (a study and a tuning seed
/// each trial's sensor noise).
#[derive(Args, Clone, Debug)]
pub struct Sensing {
    /// A TOML file whose `[sensors]` table describes the IMU and the encoders (default: an MPU-6050 0.3 m above the axle, 1024 counts per revolution); it needs an estimator that reads them.
    #[arg(long, value_name = "FILE")]
    pub sensors: Option<PathBuf>,
    /// What feeds the controller: the true state plus noise (truth), or an estimator on the sensors (tune with the one the robot runs).
    #[arg(long, value_name = "NAME", value_enum, default_value_t = Estimator::Truth)]
    pub estimator: Estimator,
    /// The float type the controllers and the estimator compute in: f64, or f32 as on a single-precision FPU (the plant stays in f64).
    #[arg(long, value_name = "TYPE", default_value = "f64")]
    pub precision: wip_sim::precision::Precision,
}

/// The estimators `--estimator` accepts.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Estimator {
    /// The true state plus the [imperfections.noise] (no sensors).
    Truth,
    /// The complementary filter: gyro integrated, accelerometer tilt at a low crossover.
    Complementary,
    /// The extended Kalman filter on the emitted dynamics and IMU model.
    Ekf,
}

impl From<Estimator> for wip_sim::sensors::EstimatorKind {
    fn from(estimator: Estimator) -> wip_sim::sensors::EstimatorKind {
        match estimator {
            Estimator::Truth => wip_sim::sensors::EstimatorKind::Truth,
            Estimator::Complementary => wip_sim::sensors::EstimatorKind::Complementary,
            Estimator::Ekf => wip_sim::sensors::EstimatorKind::Ekf,
        }
    }
}

/// The arguments of `wip simulate position-sweep`.
#[derive(Args, Debug)]
pub struct PositionSweep {
    /// The directory the files are written to (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// How many starts, from 1 to 100000.
    #[arg(long, value_name = "N", default_value_t = 200, value_parser = whole::<1, 100_000>)]
    pub starts: usize,
    /// The seed of the starts, a whole number from 0 to 2^64 - 1.
    #[arg(long, value_name = "S", default_value_t = 1, value_parser = seed)]
    pub seed: u64,
    /// Threads, from 1 to 1024; default all cores.
    #[arg(long, value_name = "T", value_parser = whole::<1, 1024>)]
    pub threads: Option<usize>,
}

/// The arguments of `wip robustness`.
#[derive(Args, Debug)]
pub struct Robustness {
    /// A built-in scenario (fig3, fig4, fig7) or a TOML file.
    #[arg(value_name = "SCENARIO")]
    pub scenario: String,
    /// Trials per controller, setup and level, from 1 to 10000000.
    #[arg(long, value_name = "N", value_parser = whole::<1, 10_000_000>)]
    pub trials: usize,
    /// The study's seed, a whole number from 0 to 2^64 - 1.
    #[arg(long, value_name = "S", value_parser = seed)]
    pub seed: u64,
    /// The directory the files are written to (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Threads, from 1 to 1024; default all cores.
    #[arg(long, value_name = "T", value_parser = whole::<1, 1024>)]
    pub threads: Option<usize>,
    /// Uncertainty levels, comma-separated per cents in [0, 100).
    #[arg(long, value_name = "L,...", value_parser = levels)]
    pub levels: Option<Levels>,
    /// Run the k-th of n slices of the trials (1 <= k <= n) and write its rows with a manifest.
    #[arg(long, value_name = "k/n", value_parser = shard)]
    pub shard: Option<Shard>,
    /// A TOML file whose `[safety]`, `[imperfections]` and `[robustness]` tables apply to every trial.
    #[arg(long, value_name = "FILE")]
    pub imperfections: Option<PathBuf>,
    #[command(flatten)]
    pub sensing: Sensing,
    /// A robot file (robots/*.toml): every trial on that robot's parameters, drive and IMU mount.
    #[arg(long, value_name = "FILE")]
    pub robot: Option<PathBuf>,
    /// With --robot: design the controllers and estimators with J_r = 0 while the plant keeps the robot's rotor.
    #[arg(long, requires = "robot")]
    pub ignore_rotor: bool,
    /// A gains file (written by `wip tune`): its `[velocity]`, `[lqr]`, `[position]` and `[parking]` tables set those controllers' gains in every run.
    #[arg(long, value_name = "FILE")]
    pub gains: Option<PathBuf>,
    /// Run the figure under each imperfection of cli/scenarios/realistic.toml and of builder-realistic.toml alone (the latter also with its compensation), then all together, and write effects.csv, .json and .png.
    #[arg(long, conflicts_with_all = ["levels", "imperfections", "shard"])]
    pub effects: bool,
}

/// A controller `wip tune` tunes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum TunedController {
    /// The LQR baseline's weights (fig3, fig4).
    Lqr,
    /// The parking law's outer gains and pitch filter (fig7).
    Parking,
    /// The paper's velocity controller of Section V: k_r, k_a, k_av (fig3, fig4).
    Velocity,
    /// The paper's position controller of Section VI: Table II's k_a, k_av, k_w, k_v (fig7).
    Position,
    /// The cascaded PID's loop gains (fig3, fig4).
    Cascade,
}

/// What `wip tune` minimizes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum TuneObjective {
    /// The mean control effort ∫(τ_r² + τ_l²) dt.
    Effort,
    /// The mean settling time.
    Settling,
}

/// The arguments of `wip tune`.
#[derive(Args, Debug)]
pub struct Tune {
    /// The controller whose gains are tuned.
    #[arg(value_name = "CONTROLLER", value_enum)]
    pub controller: TunedController,
    /// The built-in scenario whose setups it is tuned on: fig3 or fig4 (lqr, velocity, cascade), fig7 (parking, position).
    #[arg(value_name = "SCENARIO")]
    pub scenario: String,
    /// Objective evaluations of the search, from 1 to 100000.
    #[arg(long, value_name = "N", default_value_t = 200, value_parser = whole::<1, 100_000>)]
    pub budget: usize,
    /// The tuning seed (the trials' draws and CMA-ES's), a whole number from 0 to 2^64 - 1.
    #[arg(long, value_name = "S", default_value_t = 1, value_parser = seed)]
    pub seed: u64,
    /// Trials per setup of every evaluation, from 73 (the fewest whose lower Wilson bound can reach 0.95, with every trial a success) to 100000.
    #[arg(long, value_name = "T", default_value_t = 100, value_parser = whole::<FEWEST_TUNING_TRIALS, 100_000>)]
    pub trials: usize,
    /// Trials per setup of the report's fresh seed (tuned against default), from 1 to 100000.
    #[arg(long, value_name = "T", default_value_t = 500, value_parser = whole::<1, 100_000>)]
    pub report_trials: usize,
    /// A TOML file whose `[safety]`, `[imperfections]` and `[robustness]` tables apply to every trial.
    #[arg(long, value_name = "FILE")]
    pub imperfections: Option<PathBuf>,
    /// A TOML file whose `[bounds]` table names the gains to tune, each `gain = [low, high]`.
    #[arg(long, value_name = "FILE")]
    pub bounds: Option<PathBuf>,
    /// A robot file (robots/*.toml): every trial on that robot's parameters, drive and IMU mount.
    #[arg(long, value_name = "FILE")]
    pub robot: Option<PathBuf>,
    /// With --robot: design the controllers with J_r = 0 while the plant keeps the robot's rotor.
    #[arg(long, requires = "robot")]
    pub ignore_rotor: bool,
    #[command(flatten)]
    pub sensing: Sensing,
    /// What is minimized, subject to every setup's lower Wilson bound >= 0.95.
    #[arg(long, value_name = "NAME", value_enum, default_value_t = TuneObjective::Effort)]
    pub objective: TuneObjective,
    /// Threads, from 1 to 1024; default all cores.
    #[arg(long, value_name = "T", value_parser = whole::<1, 1024>)]
    pub threads: Option<usize>,
    /// The directory the files are written to (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// The arguments of `wip robustness-merge`.
#[derive(Args, Debug)]
pub struct RobustnessMerge {
    /// The shards' directories (each the --out of a `--shard k/n` run).
    #[arg(value_name = "DIR")]
    pub shards: Vec<PathBuf>,
    /// The directory the merged files are written to (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// The fewest trials per setup `wip tune` accepts: with fewer, even every
/// trial a success gives a lower Wilson bound below 0.95, so no candidate
/// could be feasible (`wip_cli::tune::fewest_trials`, checked by a test).
pub const FEWEST_TUNING_TRIALS: u64 = 73;

/// A whole number from `LOW` to `HIGH`.
pub fn whole<const LOW: u64, const HIGH: u64>(text: &str) -> Result<usize, String> {
    match text.parse::<u64>() {
        Ok(n) if (LOW..=HIGH).contains(&n) => usize::try_from(n).map_err(|e| e.to_string()),
        _ => Err(format!(
            "accepted values are whole numbers from {LOW} to {HIGH}"
        )),
    }
}

/// A seed: a whole number from 0 to 2^64 - 1.
pub fn seed(text: &str) -> Result<u64, String> {
    text.parse()
        .map_err(|_| format!("accepted values are whole numbers from 0 to {}", u64::MAX))
}

/// A rate in Hz: a positive number (the scenario checks it against its sample rate).
pub fn rate(text: &str) -> Result<f64, String> {
    text.parse()
        .map_err(|_| "accepted values are a number in (0, sample_rate] Hz".to_string())
}

/// A tilt limit: a number in (0, π/2] rad.
pub fn tilt(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v > 0.0 && v <= std::f64::consts::FRAC_PI_2 => Ok(v),
        _ => Err("accepted values are a number in (0, π/2] rad".to_string()),
    }
}

/// A finite number > 0.
pub fn positive(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err("accepted values are a finite number > 0".to_string()),
    }
}

/// The uncertainty levels of `--levels`, per cent.
#[derive(Clone, Debug, PartialEq)]
pub struct Levels(pub Vec<f64>);

/// Comma-separated per cents in [0, 100), each once.
pub fn levels(text: &str) -> Result<Levels, String> {
    let mut levels = Vec::new();
    for part in text.split(',') {
        let level: f64 = part
            .trim()
            .parse()
            .map_err(|_| "accepted values are comma-separated per cents in [0, 100)".to_string())?;
        if !(0.0..100.0).contains(&level) {
            return Err(format!(
                "invalid level `{part}`: accepted values are per cents in [0, 100)"
            ));
        }
        if levels.contains(&level) {
            return Err(format!("level `{part}` is given twice"));
        }
        levels.push(level);
    }
    Ok(Levels(levels))
}

/// `k/n` with 1 <= k <= n.
pub fn shard(text: &str) -> Result<Shard, String> {
    Shard::parse(text).map_err(|e| e.to_string())
}

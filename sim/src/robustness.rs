//! `wip robustness`: a Monte Carlo study of how each controller copes with a
//! plant whose parameters differ from the ones it was designed with.
//!
//! For every setup of a scenario (each of its runs: Fig. 3's two c_z, Fig. 4's
//! two α_m, Fig. 7), every uncertainty level δ (per cent) and every trial, the
//! plant's parameters are drawn independently per field, uniformly in
//! [1 − δ, 1 + δ] × nominal (every field of `Params` but g, which is known),
//! while the controller keeps the nominal values. An optional file adds the
//! safety layer and the imperfections of `wip simulate --imperfections` (its
//! `plant_scale` multiplies the drawn factors; the noise seed is the trial's)
//! and a `[robustness]` table with `initial_spread`: per state, the initial
//! state is drawn uniformly within ± that much of the scenario's.
//!
//! Each trial's generator is seeded from the study's seed and the trial's
//! identity (setup, level, trial), never from a thread, so the results are the
//! same for every `--threads` and every `--shard`.
//!
//! Success criteria (written into `robustness.json`): the figure's own claim,
//! and no fall, no divergence, no fault of the safety layer, no controller
//! error. A failed trial records why.
//! - Fig. 3: stops and holds its heading: |v| ≤ 0.05 m/s and |θ − π/6| ≤
//!   0.01 rad at every sample from 20 s on.
//! - Fig. 4: holds 7 m/s: |v − 7| ≤ 0.1 m/s at every sample of the last 10 s.
//! - Fig. 7: ρ(35 s) ≤ 0.45 m (the nominal run reaches 0.400 m) with
//!   |α| ≤ α_max = 5° throughout; for the parking law, its own claim,
//!   ρ(35 s) ≤ 0.01 m with |α| ≤ 5°.
//! - A TOML velocity scenario: |v − v_d| ≤ 0.05 m/s and |θ − θ_d| ≤ 0.01 rad
//!   over the last 10 % of the horizon; a TOML position scenario: ρ at the
//!   end ≤ 0.2 ρ(t₀) with |α| ≤ α_max throughout.

use std::collections::BTreeMap;

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use wip_control::position::polar;

use crate::output::OutputError;
use crate::plant::PARAMETER_NAMES;
use crate::run::run_observed;
use crate::scenario::{lqr_twin, parking_twin, ControllerSpec, Overlay, Run, Scenario};
use crate::simulate::SimulationError;

/// The uncertainty levels of a study unless told otherwise, per cent.
pub const DEFAULT_LEVELS: [f64; 5] = [0.0, 5.0, 10.0, 20.0, 30.0];

/// The name of the controller of the paper (Sections V and VI).
pub const PAPER: &str = "paper";

/// The name of the LQR baseline (`wip_control::lqr_velocity`).
pub const LQR: &str = "lqr";

/// The name of the parking law (`wip_control::parking`).
pub const PARKING: &str = "parking";

/// The study's name of a run's controller.
#[must_use]
pub fn controller_name(spec: &ControllerSpec) -> &'static str {
    match spec {
        ControllerSpec::Velocity { .. } | ControllerSpec::Position { .. } => PAPER,
        ControllerSpec::Lqr { .. } => LQR,
        ControllerSpec::Parking { .. } => PARKING,
    }
}

/// The values in their first order, each once.
fn distinct(values: impl Iterator<Item = String>) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for value in values {
        if !out.contains(&value) {
            out.push(value);
        }
    }
    out
}

/// The scenario with every controller that applies to each of its setups:
/// each run of the paper's velocity controller gets its [`lqr_twin`] and each
/// run of its position controller its [`parking_twin`], of the same name (the
/// same setup).
#[must_use]
pub fn with_baselines(mut scenario: Scenario) -> Scenario {
    let twins: Vec<Run> = scenario
        .runs
        .iter()
        .filter_map(|run| lqr_twin(run).or_else(|| parking_twin(run)))
        .collect();
    scenario.runs.extend(twins);
    scenario
}

/// What counts as success for one setup.
#[derive(Clone, Debug, PartialEq)]
pub enum Criterion {
    /// |v − v_d| ≤ speed_band and |θ − θ_d| ≤ heading_band at every sample from `from` s on.
    Velocity {
        /// v_d, m/s.
        speed: f64,
        /// θ_d, rad; `None` when the heading is not part of the claim.
        heading: Option<f64>,
        /// From this time on, s.
        from: f64,
        /// m/s.
        speed_band: f64,
        /// rad.
        heading_band: f64,
    },
    /// ρ at the end ≤ `rho_bound` m with |α| ≤ `pitch_bound` rad throughout.
    Position {
        /// m.
        rho_bound: f64,
        /// rad.
        pitch_bound: f64,
    },
}

impl Criterion {
    /// The criterion in words, as written to `robustness.json`.
    #[must_use]
    pub fn describe(&self) -> String {
        match self {
            Criterion::Velocity { speed, heading: Some(heading), from, speed_band, heading_band } => format!(
                "|v - {speed}| <= {speed_band} m/s and |theta - {heading}| <= {heading_band} rad at every sample from {from} s on; no fall, divergence or fault"
            ),
            Criterion::Velocity { speed, heading: None, from, speed_band, .. } => {
                format!("|v - {speed}| <= {speed_band} m/s at every sample from {from} s on; no fall, divergence or fault")
            }
            Criterion::Position { rho_bound, pitch_bound } => format!(
                "rho at the end <= {rho_bound} m and |alpha| <= {pitch_bound} rad throughout; no fall, divergence or fault"
            ),
        }
    }
}

/// The criterion of a run of a scenario.
#[must_use]
pub fn criterion_for(scenario: &str, run: &Run) -> Criterion {
    let horizon = run.simulation.horizon;
    match (scenario, &run.controller) {
        ("fig3", ControllerSpec::Velocity { target, .. } | ControllerSpec::Lqr { target, .. }) => {
            Criterion::Velocity {
                speed: target.speed,
                heading: Some(target.heading),
                from: 20.0,
                speed_band: 0.05,
                heading_band: 0.01,
            }
        }
        ("fig4", ControllerSpec::Velocity { target, .. } | ControllerSpec::Lqr { target, .. }) => {
            Criterion::Velocity {
                speed: target.speed,
                heading: None,
                from: horizon - 10.0,
                speed_band: 0.1,
                heading_band: 0.0,
            }
        }
        ("fig7", ControllerSpec::Position { alpha_max, .. }) => Criterion::Position {
            rho_bound: 0.45,
            pitch_bound: *alpha_max,
        },
        ("fig7", ControllerSpec::Parking { alpha_max, .. }) => Criterion::Position {
            rho_bound: 0.01,
            pitch_bound: *alpha_max,
        },
        (_, ControllerSpec::Velocity { target, .. } | ControllerSpec::Lqr { target, .. }) => {
            Criterion::Velocity {
                speed: target.speed,
                heading: Some(target.heading),
                from: 0.9 * horizon,
                speed_band: 0.05,
                heading_band: 0.01,
            }
        }
        (
            _,
            ControllerSpec::Position { alpha_max, .. } | ControllerSpec::Parking { alpha_max, .. },
        ) => Criterion::Position {
            rho_bound: 0.2 * polar(&run.initial).0,
            pitch_bound: *alpha_max,
        },
    }
}

/// A study's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Study {
    /// The scenario whose runs are the setups.
    pub scenario: Scenario,
    /// Trials per (controller, setup, level).
    pub trials: usize,
    /// The study's seed.
    pub seed: u64,
    /// Uncertainty levels, per cent, each in [0, 100).
    pub levels: Vec<f64>,
    /// The safety layer and imperfections of every trial, if any.
    pub overlay: Overlay,
    /// Half-widths of the uniform spread of the initial state, per state.
    pub initial_spread: [f64; 7],
}

/// One trial's identity, in the study's order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct TrialId {
    /// The index of the setup (run) in the scenario.
    pub setup: usize,
    /// The index of the level.
    pub level: usize,
    /// The trial number within its cell.
    pub trial: usize,
}

/// One trial's outcome: a CSV row.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialRow {
    /// Its identity, with `setup` the index of the setup's name among the
    /// header's distinct `setups` (not the run's index).
    pub id: TrialId,
    /// The controller's name.
    pub controller: String,
    /// The setup's name (the run's).
    pub setup: String,
    /// δ, per cent.
    pub level: f64,
    /// The trial's seed.
    pub seed: u64,
    /// Whether it met the criterion.
    pub success: bool,
    /// Why it failed (empty on success).
    pub reason: String,
    /// The metrics, in the order of [`METRICS`].
    pub metrics: [f64; METRIC_COUNT],
}

const METRIC_COUNT: usize = 8;

/// The metric columns of `robustness.csv`, after `setup`.
pub const METRICS: [&str; METRIC_COUNT] = [
    "main_metric",
    "end_time_s",
    "max_abs_alpha_rad",
    "max_abs_torque_nm",
    "control_effort",
    "saturated_samples",
    "rho_final_m",
    "below_5_cm_from_s",
];

/// The name of each scenario's main metric, the first metric column.
#[must_use]
pub fn main_metric_name(criterion: &Criterion) -> &'static str {
    match criterion {
        Criterion::Velocity { .. } => "worst speed error after the settling time of the claim, m/s",
        Criterion::Position { .. } => "rho at the end, m",
    }
}

/// SplitMix64: a well-mixed 64-bit hash step, so that nearby identities give
/// unrelated seeds.
fn mix(state: u64, value: u64) -> u64 {
    let mut z = state ^ value.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of a trial: from the study's seed and the trial's identity only.
#[must_use]
pub fn trial_seed(seed: u64, id: TrialId) -> u64 {
    mix(
        mix(mix(seed, id.setup as u64 + 1), id.level as u64 + 1),
        id.trial as u64 + 1,
    )
}

/// A uniform number in [−1, 1).
fn symmetric(generator: &mut ChaCha8Rng) -> f64 {
    (generator.next_u64() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

impl Study {
    /// Every trial, in the study's order: setup, then level, then trial.
    #[must_use]
    pub fn trial_ids(&self) -> Vec<TrialId> {
        let mut ids =
            Vec::with_capacity(self.scenario.runs.len() * self.levels.len() * self.trials);
        for setup in 0..self.scenario.runs.len() {
            for level in 0..self.levels.len() {
                for trial in 0..self.trials {
                    ids.push(TrialId {
                        setup,
                        level,
                        trial,
                    });
                }
            }
        }
        ids
    }

    /// The run of one trial: the drawn plant, the drawn initial state, the
    /// overlay; every sample is observed, but only the first and last kept.
    #[must_use]
    pub fn trial_run(&self, id: TrialId) -> (Run, u64) {
        // Runs of one setup (the paper's controller and its baseline share the
        // setup's name) draw the same plant, initial state and noise: a paired
        // comparison.
        let name = &self.scenario.runs[id.setup].name;
        let first = self
            .scenario
            .runs
            .iter()
            .position(|r| &r.name == name)
            .unwrap_or(id.setup);
        let seed = trial_seed(self.seed, TrialId { setup: first, ..id });
        let mut generator = ChaCha8Rng::seed_from_u64(seed);
        let mut run = self.scenario.runs[id.setup].clone();
        if let Some(safety) = self.overlay.safety {
            run.safety = safety;
        }
        let mut imperfections = self.overlay.imperfections.unwrap_or_default();
        let delta = self.levels[id.level] / 100.0;
        // One draw per field, g's included, so that the stream does not
        // depend on which fields are uncertain.
        for (scale, name) in imperfections.plant_scale.iter_mut().zip(PARAMETER_NAMES) {
            let factor = 1.0 + delta * symmetric(&mut generator);
            if name != "g" {
                *scale *= factor;
            }
        }
        if !imperfections.noise.is_off() {
            imperfections.noise.seed = seed;
        }
        for (state, spread) in run.initial.iter_mut().zip(self.initial_spread) {
            let offset = spread * symmetric(&mut generator);
            if spread > 0.0 {
                *state += offset;
            }
        }
        run.simulation.imperfections = imperfections;
        run.simulation.output_stride = usize::MAX;
        (run, seed)
    }

    /// Runs one trial.
    #[must_use]
    pub fn run_trial(&self, id: TrialId) -> TrialRow {
        let (run, seed) = self.trial_run(id);
        let criterion = criterion_for(&self.scenario.name, &self.scenario.runs[id.setup]);
        let mut judge = Judge::new(&criterion);
        let outcome = run_observed(&run, false, |s| judge.observe(s));
        let mut metrics = [f64::NAN; METRIC_COUNT];
        let (success, reason) = match outcome {
            Err(error) => (false, failure_reason(&error)),
            Ok(result) => {
                let m = &result.metrics;
                let rho_final = m.approach.as_ref().map_or(f64::NAN, |p| p.rho_final);
                let below_5_cm = m
                    .approach
                    .as_ref()
                    .and_then(|p| p.below_5_cm_from_s)
                    .unwrap_or(f64::NAN);
                metrics = [
                    judge.main_metric(rho_final),
                    m.end_time_s,
                    m.max_abs_alpha_rad,
                    m.max_abs_torque_nm,
                    m.control_effort,
                    m.saturated_samples as f64,
                    rho_final,
                    below_5_cm,
                ];
                match &m.fault {
                    Some(fault) => {
                        // The run ended at the fault: the claim's metric was never measured.
                        metrics[0] = f64::NAN;
                        (false, format!("fault: {fault}"))
                    }
                    None => judge.verdict(rho_final),
                }
            }
        };
        // A row names its setup by its index among the distinct setup names
        // (the header's `setups`), as `parse_row` reads it back: the runs of
        // one setup under different controllers share it, so that unsharded
        // and merged rows sort alike.
        let name = &self.scenario.runs[id.setup].name;
        let setup = distinct(self.scenario.runs.iter().map(|r| r.name.clone()))
            .iter()
            .position(|n| n == name)
            .unwrap_or(id.setup);
        TrialRow {
            id: TrialId { setup, ..id },
            controller: controller_name(&self.scenario.runs[id.setup].controller).to_string(),
            setup: self.scenario.runs[id.setup].name.clone(),
            level: self.levels[id.level],
            seed,
            success,
            reason: csv_safe(&reason),
            metrics,
        }
    }
}

/// A reason fit for a CSV field: no commas, quotes or line breaks.
pub(crate) fn csv_safe(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c == ',' || c == '"' || c == '\n' || c == '\r' {
                ';'
            } else {
                c
            }
        })
        .collect()
}

fn failure_reason(error: &SimulationError) -> String {
    match error {
        SimulationError::Diverged { time, reason, .. } if reason.contains("fell") => {
            format!("fell: at t = {time} s")
        }
        SimulationError::Diverged { time, reason, .. } => {
            format!("diverged: {reason} at t = {time} s")
        }
        SimulationError::Control(e) => format!("controller error: {e}"),
        SimulationError::InvalidSetting { .. } => format!("invalid trial: {error}"),
    }
}

/// Judges a run against its criterion, one sample at a time.
struct Judge {
    criterion: Criterion,
    worst_speed: f64,
    worst_heading: f64,
    max_abs_pitch: f64,
}

impl Judge {
    fn new(criterion: &Criterion) -> Judge {
        Judge {
            criterion: criterion.clone(),
            worst_speed: 0.0,
            worst_heading: 0.0,
            max_abs_pitch: 0.0,
        }
    }

    fn observe(&mut self, sample: &crate::simulate::Sample) {
        self.max_abs_pitch = self.max_abs_pitch.max(sample.state[3].abs());
        if let Criterion::Velocity {
            speed,
            heading,
            from,
            ..
        } = self.criterion
        {
            if sample.time >= from - 1e-9 {
                self.worst_speed = self.worst_speed.max((sample.state[5] - speed).abs());
                if let Some(heading) = heading {
                    self.worst_heading = self.worst_heading.max((sample.state[2] - heading).abs());
                }
            }
        }
    }

    fn main_metric(&self, rho_final: f64) -> f64 {
        match self.criterion {
            Criterion::Velocity { .. } => self.worst_speed,
            Criterion::Position { .. } => rho_final,
        }
    }

    fn verdict(&self, rho_final: f64) -> (bool, String) {
        match self.criterion {
            Criterion::Velocity {
                speed_band,
                heading_band,
                heading,
                from,
                ..
            } => {
                if self.worst_speed > speed_band {
                    (
                        false,
                        format!(
                            "criterion: |v - v_d| reached {} m/s after {from} s",
                            self.worst_speed
                        ),
                    )
                } else if heading.is_some() && self.worst_heading > heading_band {
                    (
                        false,
                        format!(
                            "criterion: |theta - theta_d| reached {} rad after {from} s",
                            self.worst_heading
                        ),
                    )
                } else {
                    (true, String::new())
                }
            }
            Criterion::Position {
                rho_bound,
                pitch_bound,
            } => {
                if !(rho_final <= rho_bound) {
                    (false, format!("criterion: rho at the end is {rho_final} m"))
                } else if self.max_abs_pitch > pitch_bound {
                    (
                        false,
                        format!("criterion: |alpha| reached {} rad", self.max_abs_pitch),
                    )
                } else {
                    (true, String::new())
                }
            }
        }
    }
}

/// The Wilson score interval at 95 % for `successes` of `trials`.
#[must_use]
pub fn wilson_interval(successes: usize, trials: usize) -> (f64, f64) {
    if trials == 0 {
        return (0.0, 1.0);
    }
    let z = 1.959_963_984_540_054_f64;
    let n = trials as f64;
    let p = successes as f64 / n;
    let denominator = 1.0 + z * z / n;
    let center = (p + z * z / (2.0 * n)) / denominator;
    let half = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / denominator;
    ((center - half).max(0.0), (center + half).min(1.0))
}

/// Everything of a study but its rows: what `robustness.json` says besides
/// the cells, and what shards must agree on to be merged.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct Header {
    /// The scenario's name.
    pub scenario: String,
    /// The study's seed.
    pub seed: u64,
    /// Trials per cell.
    pub trials_per_cell: usize,
    /// The levels δ, per cent.
    pub levels: Vec<f64>,
    /// The controllers.
    pub controllers: Vec<String>,
    /// The setups (the scenario's runs), in order.
    pub setups: Vec<String>,
    /// The success criterion of each setup, in words.
    pub criteria: BTreeMap<String, String>,
    /// What `main_metric` is.
    pub main_metric: String,
    /// The safety layer and imperfections of every trial, in words ("none"
    /// when off), and the initial spread.
    pub conditions: String,
}

impl Study {
    /// The study's header.
    #[must_use]
    pub fn header(&self) -> Header {
        let criteria: BTreeMap<String, String> = self
            .scenario
            .runs
            .iter()
            .map(|r| {
                (
                    r.name.clone(),
                    criterion_for(&self.scenario.name, r).describe(),
                )
            })
            .collect();
        let main = self.scenario.runs.first().map_or("", |r| {
            main_metric_name(&criterion_for(&self.scenario.name, r))
        });
        Header {
            scenario: self.scenario.name.clone(),
            seed: self.seed,
            trials_per_cell: self.trials,
            levels: self.levels.clone(),
            controllers: distinct(
                self.scenario
                    .runs
                    .iter()
                    .map(|r| controller_name(&r.controller).to_string()),
            ),
            setups: distinct(self.scenario.runs.iter().map(|r| r.name.clone())),
            criteria,
            main_metric: main.to_string(),
            conditions: describe_overlay(&self.overlay, &self.initial_spread),
        }
    }
}

fn describe_overlay(overlay: &Overlay, spread: &[f64; 7]) -> String {
    let mut parts = Vec::new();
    if let Some(safety) = overlay.safety {
        parts.push(format!(
            "safety: torque_limit {} N m, tilt_limit {} rad",
            safety.torque_limit, safety.tilt_limit
        ));
    }
    if let Some(i) = overlay.imperfections {
        parts.push(format!(
            "imperfections: motor_torque_limit {} N m, noise std {:?}, pitch_rate_bias {} rad/s, measurement_delay {} samples, computation_delay {} s, friction viscous {} coulomb {} (rate {}), plant_scale {:?}",
            i.motor_torque_limit,
            i.noise.std_dev,
            i.noise.pitch_rate_bias,
            i.measurement_delay_samples,
            i.computation_delay,
            i.friction.viscous,
            i.friction.coulomb,
            i.friction.coulomb_rate,
            i.plant_scale
        ));
    }
    if spread.iter().any(|s| *s != 0.0) {
        parts.push(format!("initial_spread {spread:?}"));
    }
    if parts.is_empty() {
        "none".to_string()
    } else {
        parts.join("; ")
    }
}

/// The header line of `robustness.csv`.
#[must_use]
pub fn csv_header() -> String {
    format!(
        "controller,level,trial,seed,success,reason,setup,{}",
        METRICS.join(",")
    )
}

/// One row of `robustness.csv`; numbers in Rust's shortest round-trip form,
/// so that a row read back prints the same.
#[must_use]
pub fn csv_row(row: &TrialRow) -> String {
    let mut line = format!(
        "{},{},{},{},{},{},{}",
        row.controller, row.level, row.id.trial, row.seed, row.success, row.reason, row.setup
    );
    for value in row.metrics {
        line.push(',');
        line.push_str(&value.to_string());
    }
    line
}

/// A study's file that could not be read, merged or written: the same error
/// as the simulator's outputs, naming the file, the value and the range.
pub type StudyError = OutputError;

fn study_error(message: impl Into<String>) -> StudyError {
    OutputError {
        message: message.into(),
    }
}

/// Parses a row of `robustness.csv` written by [`csv_row`] for `header`.
pub fn parse_row(line: &str, header: &Header) -> Result<TrialRow, StudyError> {
    let fields: Vec<&str> = line.split(',').collect();
    if fields.len() != 7 + METRIC_COUNT {
        return Err(study_error(format!(
            "a row has {} fields, not {}: {line}",
            fields.len(),
            7 + METRIC_COUNT
        )));
    }
    let bad = |what: &str| study_error(format!("a row has an invalid {what}: {line}"));
    let level: f64 = fields[1].parse().map_err(|_| bad("level"))?;
    let level_index = header
        .levels
        .iter()
        .position(|l| *l == level)
        .ok_or_else(|| bad("level"))?;
    let trial: usize = fields[2].parse().map_err(|_| bad("trial"))?;
    let setup = header
        .setups
        .iter()
        .position(|s| s == fields[6])
        .ok_or_else(|| bad("setup"))?;
    if trial >= header.trials_per_cell {
        return Err(bad("trial"));
    }
    let mut metrics = [f64::NAN; METRIC_COUNT];
    for (slot, text) in metrics.iter_mut().zip(&fields[7..]) {
        *slot = text.parse().map_err(|_| bad("metric"))?;
    }
    Ok(TrialRow {
        id: TrialId {
            setup,
            level: level_index,
            trial,
        },
        controller: fields[0].to_string(),
        setup: fields[6].to_string(),
        level,
        seed: fields[3].parse().map_err(|_| bad("seed"))?,
        success: fields[4].parse().map_err(|_| bad("success"))?,
        reason: fields[5].to_string(),
        metrics,
    })
}

/// Median and worst (largest) of the finite values.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Spread {
    /// The median, or null.
    pub median: Option<f64>,
    /// The largest value, or null.
    pub worst: Option<f64>,
}

/// The median and the largest of the finite values.
pub(crate) fn spread(values: impl Iterator<Item = f64>) -> Spread {
    let mut finite: Vec<f64> = values.filter(|v| v.is_finite()).collect();
    finite.sort_by(f64::total_cmp);
    let median = match finite.len() {
        0 => None,
        n if n % 2 == 1 => Some(finite[n / 2]),
        n => Some((finite[n / 2 - 1] + finite[n / 2]) / 2.0),
    };
    Spread {
        median,
        worst: finite.last().copied(),
    }
}

/// One cell of `robustness.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Cell {
    /// The controller.
    pub controller: String,
    /// The setup.
    pub setup: String,
    /// δ, per cent.
    pub level: f64,
    /// Trials run.
    pub trials: usize,
    /// Trials that met the criterion.
    pub successes: usize,
    /// successes / trials.
    pub success_rate: f64,
    /// The Wilson 95 % interval of the success rate.
    pub ci95: [f64; 2],
    /// Failures by kind (the reason up to its colon).
    pub failures: BTreeMap<String, usize>,
    /// Median and worst of each metric over the trials.
    pub metrics: BTreeMap<&'static str, Spread>,
}

/// The cells of a study's rows, in the study's order.
#[must_use]
pub fn cells(header: &Header, rows: &[TrialRow]) -> Vec<Cell> {
    let mut cells = Vec::new();
    for controller in &header.controllers {
        for setup in &header.setups {
            for level in &header.levels {
                let members: Vec<&TrialRow> = rows
                    .iter()
                    .filter(|r| {
                        &r.controller == controller && &r.setup == setup && r.level == *level
                    })
                    .collect();
                let successes = members.iter().filter(|r| r.success).count();
                let (low, high) = wilson_interval(successes, members.len());
                let mut failures = BTreeMap::new();
                for row in members.iter().filter(|r| !r.success) {
                    let kind = row
                        .reason
                        .split(':')
                        .next()
                        .unwrap_or("")
                        .trim()
                        .to_string();
                    *failures.entry(kind).or_insert(0) += 1;
                }
                let metrics = METRICS
                    .iter()
                    .enumerate()
                    .map(|(i, name)| (*name, spread(members.iter().map(|r| r.metrics[i]))))
                    .collect();
                cells.push(Cell {
                    controller: controller.clone(),
                    setup: setup.clone(),
                    level: *level,
                    trials: members.len(),
                    successes,
                    success_rate: if members.is_empty() {
                        0.0
                    } else {
                        successes as f64 / members.len() as f64
                    },
                    ci95: [low, high],
                    failures,
                    metrics,
                });
            }
        }
    }
    cells
}

#[derive(Serialize)]
struct Report<'a> {
    #[serde(flatten)]
    header: &'a Header,
    cells: Vec<Cell>,
}

/// `robustness.json`.
#[must_use]
pub fn report_json(header: &Header, rows: &[TrialRow]) -> String {
    let report = Report {
        header,
        cells: cells(header, rows),
    };
    let mut text =
        serde_json::to_string_pretty(&report).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    text.push('\n');
    text
}

/// `robustness.csv`: the header and the rows, sorted in the study's order.
#[must_use]
pub fn rows_csv(rows: &[TrialRow]) -> String {
    let mut sorted: Vec<&TrialRow> = rows.iter().collect();
    sorted.sort_by_key(|r| (r.id, r.controller.clone()));
    let mut text = csv_header();
    text.push('\n');
    for row in sorted {
        text.push_str(&csv_row(row));
        text.push('\n');
    }
    text
}

/// The k-th of n deterministic slices of a study's trials (k from 1): trial
/// number i of the study's order belongs to slice i mod n + 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
pub struct Shard {
    /// k, from 1 to n.
    pub index: usize,
    /// n ≥ 1.
    pub count: usize,
}

impl Shard {
    /// The whole study.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Parses `k/n` with 1 ≤ k ≤ n.
    pub fn parse(text: &str) -> Result<Shard, StudyError> {
        let invalid = || {
            study_error(format!("invalid value `--shard` = {text:?}: accepted values are k/n with whole numbers 1 <= k <= n"))
        };
        let (k, n) = text.split_once('/').ok_or_else(invalid)?;
        let (index, count): (usize, usize) = (
            k.trim().parse().map_err(|_| invalid())?,
            n.trim().parse().map_err(|_| invalid())?,
        );
        if index == 0 || index > count {
            return Err(invalid());
        }
        Ok(Shard { index, count })
    }
}

/// What a study run reports besides its rows.
#[derive(Clone, Copy)]
pub struct Progress<'a> {
    /// Called once per finished trial (from any thread).
    pub tick: &'a (dyn Fn() + Sync),
    /// Checked before each trial: true stops the study (Ctrl-C).
    pub stop: &'a (dyn Fn() -> bool + Sync),
}

impl Study {
    /// Runs the trials of `shard` on `threads` threads (rayon); the rows come
    /// back in the study's order, identical for every thread count. `None`
    /// when `progress.stop` asked to stop.
    pub fn run(
        &self,
        shard: Shard,
        threads: usize,
        progress: Progress<'_>,
    ) -> Result<Option<Vec<TrialRow>>, StudyError> {
        use rayon::prelude::*;
        let ids: Vec<TrialId> = self
            .trial_ids()
            .into_iter()
            .enumerate()
            .filter(|(i, _)| i % shard.count == shard.index - 1)
            .map(|(_, id)| id)
            .collect();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| study_error(format!("cannot start {threads} threads: {e}")))?;
        let rows: Vec<Option<TrialRow>> = pool.install(|| {
            ids.par_iter()
                .map(|id| {
                    if (progress.stop)() {
                        return None;
                    }
                    let row = self.run_trial(*id);
                    (progress.tick)();
                    Some(row)
                })
                .collect()
        });
        Ok(rows.into_iter().collect())
    }

    /// The number of trials of a shard.
    #[must_use]
    pub fn shard_size(&self, shard: Shard) -> usize {
        let total = self.scenario.runs.len() * self.levels.len() * self.trials;
        (0..total)
            .filter(|i| i % shard.count == shard.index - 1)
            .count()
    }
}

/// The manifest a shard writes beside its rows.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct ShardManifest {
    /// The study.
    pub header: Header,
    /// Which slice.
    pub shard: Shard,
    /// How many rows it holds.
    pub rows: usize,
}

/// The file names of a study's outputs.
pub const CSV_FILE: &str = "robustness.csv";
/// The summary.
pub const JSON_FILE: &str = "robustness.json";
/// The figure.
pub const PNG_FILE: &str = "robustness.png";
/// A shard's manifest (shards only).
pub const SHARD_FILE: &str = "robustness-shard.json";

/// Writes a whole study's files into `dir`, atomically: `robustness.csv`,
/// `robustness.png`, then `robustness.json`.
pub fn write_study(
    dir: &std::path::Path,
    header: &Header,
    rows: &[TrialRow],
) -> Result<Vec<std::path::PathBuf>, StudyError> {
    use crate::output::{bytes_writer, write_files_atomically, Writer};
    let files: Vec<(String, Writer<'_>)> = vec![
        (
            CSV_FILE.to_string(),
            bytes_writer(rows_csv(rows).into_bytes()),
        ),
        (
            PNG_FILE.to_string(),
            Box::new(|path: &std::path::Path| draw_study(path, header, rows)),
        ),
        (
            JSON_FILE.to_string(),
            bytes_writer(report_json(header, rows).into_bytes()),
        ),
    ];
    write_files_atomically(dir, files)
}

/// Writes one shard's files into `dir`, atomically: its rows and its manifest.
pub fn write_shard(
    dir: &std::path::Path,
    header: &Header,
    shard: Shard,
    rows: &[TrialRow],
) -> Result<Vec<std::path::PathBuf>, StudyError> {
    use crate::output::{bytes_writer, write_files_atomically, Writer};
    let manifest = ShardManifest {
        header: header.clone(),
        shard,
        rows: rows.len(),
    };
    let mut json =
        serde_json::to_string_pretty(&manifest).map_err(|e| study_error(e.to_string()))?;
    json.push('\n');
    let files: Vec<(String, Writer<'_>)> = vec![
        (
            CSV_FILE.to_string(),
            bytes_writer(rows_csv(rows).into_bytes()),
        ),
        (SHARD_FILE.to_string(), bytes_writer(json.into_bytes())),
    ];
    write_files_atomically(dir, files)
}

/// Reads the shards in `dirs` and returns the study's header and all its
/// rows; every shard must belong to the same study and each slice 1..n must
/// be there exactly once.
pub fn read_shards(dirs: &[std::path::PathBuf]) -> Result<(Header, Vec<TrialRow>), StudyError> {
    let mut header: Option<Header> = None;
    let mut seen: Vec<Shard> = Vec::new();
    let mut rows = Vec::new();
    for dir in dirs {
        let manifest_path = dir.join(SHARD_FILE);
        let text = std::fs::read_to_string(&manifest_path).map_err(|e| {
            study_error(format!(
                "cannot read `{}`: {e} (is `{}` the --out of a `--shard k/n` run?)",
                manifest_path.display(),
                dir.display()
            ))
        })?;
        let manifest: ShardManifest = serde_json::from_str(&text).map_err(|e| {
            study_error(format!(
                "`{}` is not a shard manifest: {e}",
                manifest_path.display()
            ))
        })?;
        match &header {
            None => header = Some(manifest.header.clone()),
            Some(h) if *h != manifest.header => {
                return Err(study_error(format!("`{}` belongs to another study (scenario, seed, trials, levels or conditions differ)", dir.display())))
            }
            Some(_) => {}
        }
        if seen.iter().any(|s| s.count != manifest.shard.count) || seen.contains(&manifest.shard) {
            return Err(study_error(format!(
                "`{}` is shard {}/{}, which is given twice or does not fit the other shards",
                dir.display(),
                manifest.shard.index,
                manifest.shard.count
            )));
        }
        seen.push(manifest.shard);
        let h = header.as_ref().ok_or_else(|| study_error("no shard"))?;
        let csv_path = dir.join(CSV_FILE);
        let text = std::fs::read_to_string(&csv_path)
            .map_err(|e| study_error(format!("cannot read `{}`: {e}", csv_path.display())))?;
        let mut lines = text.lines();
        if lines.next() != Some(csv_header().as_str()) {
            return Err(study_error(format!(
                "`{}` does not start with the header of robustness.csv",
                csv_path.display()
            )));
        }
        let before = rows.len();
        for line in lines {
            rows.push(
                parse_row(line, h)
                    .map_err(|e| study_error(format!("{}: {}", csv_path.display(), e.message)))?,
            );
        }
        if rows.len() - before != manifest.rows {
            return Err(study_error(format!(
                "`{}` holds {} rows, its manifest says {}",
                csv_path.display(),
                rows.len() - before,
                manifest.rows
            )));
        }
    }
    let header = header.ok_or_else(|| study_error("no shard directory given"))?;
    let count = seen.first().map_or(0, |s| s.count);
    if seen.len() != count {
        let missing: Vec<String> = (1..=count)
            .filter(|k| !seen.iter().any(|s| s.index == *k))
            .map(|k| format!("{k}/{count}"))
            .collect();
        return Err(study_error(format!(
            "shards missing: {}",
            missing.join(", ")
        )));
    }
    Ok((header, rows))
}

/// The study's figure: the success rate against δ per controller and setup,
/// with its Wilson interval, and the main metric of every trial.
fn draw_study(
    path: &std::path::Path,
    header: &Header,
    rows: &[TrialRow],
) -> Result<(), OutputError> {
    use plotters::prelude::*;

    use crate::output::{lighter, panel, register_font, Curve, RUN_COLORS};
    register_font()?;
    let fail = |e: String| OutputError {
        message: format!("cannot draw `{}`: {e}", path.display()),
    };
    let root = BitMapBackend::new(path, (1600, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let title = format!(
        "Robustness: {} ({} trials per cell, conditions: {})",
        header.scenario,
        header.trials_per_cell,
        if header.conditions == "none" {
            "ideal"
        } else {
            "imperfect"
        }
    );
    let root = root
        .titled(&title, ("sans-serif", 26))
        .map_err(|e| fail(e.to_string()))?;
    let areas = root.split_evenly((1, 2));
    let cells = cells(header, rows);
    let mut rates = Vec::new();
    let mut spread = Vec::new();
    let groups: Vec<(String, String)> = header
        .controllers
        .iter()
        .flat_map(|c| header.setups.iter().map(move |s| (c.clone(), s.clone())))
        .collect();
    let step = header
        .levels
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min)
        .min(10.0);
    let width = if step.is_finite() { step * 0.6 } else { 1.0 };
    for (g, (controller, setup)) in groups.iter().enumerate() {
        let color = RUN_COLORS[g % RUN_COLORS.len()];
        let mine: Vec<&Cell> = cells
            .iter()
            .filter(|c| &c.controller == controller && &c.setup == setup)
            .collect();
        let label = format!("{controller} {setup}");
        rates.push(Curve {
            label: label.clone(),
            color,
            width: 3,
            points: mine.iter().map(|c| (c.level, c.success_rate)).collect(),
        });
        rates.push(Curve {
            label: format!("{label} 95 % low"),
            color: lighter(color),
            width: 1,
            points: mine.iter().map(|c| (c.level, c.ci95[0])).collect(),
        });
        rates.push(Curve {
            label: format!("{label} 95 % high"),
            color: lighter(color),
            width: 1,
            points: mine.iter().map(|c| (c.level, c.ci95[1])).collect(),
        });
        let offset = (g as f64 + 0.5) / groups.len() as f64 - 0.5;
        let points = rows
            .iter()
            .filter(|r| {
                &r.controller == controller && &r.setup == setup && r.metrics[0].is_finite()
            })
            .map(|r| {
                let jitter = (r.id.trial as f64 + 0.5) / header.trials_per_cell as f64 - 0.5;
                (
                    r.level + width * (offset + jitter / groups.len() as f64),
                    r.metrics[0].max(1e-15).log10(),
                )
            })
            .collect();
        spread.push(Curve {
            label,
            color,
            width: 0,
            points,
        });
    }
    panel(
        &areas[0],
        "success rate with its Wilson 95 % interval",
        "uncertainty δ (%)",
        "success rate",
        &rates,
    )?;
    panel(
        &areas[1],
        &format!("log10 of the main metric: {}", header.main_metric),
        "uncertainty δ (%), trials spread",
        "log10",
        &spread,
    )?;
    root.present().map_err(|e| fail(e.to_string()))
}

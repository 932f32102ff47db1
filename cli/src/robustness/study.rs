//! What a study is, as data: its settings ([`Study`]), a trial's identity
//! and row, the metrics a row records, the controllers' names, and the
//! header every file of a study (and every shard) agrees on.

use std::collections::BTreeMap;

use rand_chacha::rand_core::RngCore;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use wip_sim::controller::ControllerSpec;
use wip_sim::scenario::{cascade_twin, lqr_twin, parking_twin, Overlay, Run, Scenario};

/// The uncertainty levels of a study unless told otherwise, per cent.
pub const DEFAULT_LEVELS: [f64; 5] = [0.0, 5.0, 10.0, 20.0, 30.0];

/// The name of the controller of the paper (Sections V and VI).
pub const PAPER: &str = "paper";

/// The name of the LQR baseline (`wip_control::lqr_velocity`).
pub const LQR: &str = "lqr";

/// The name of the parking law (`wip_control::parking`).
pub const PARKING: &str = "parking";

/// The name of the cascaded PID (`wip_control::cascade`).
pub const CASCADE: &str = "cascade";

/// The study's name of a run's controller.
#[must_use]
pub fn controller_name(spec: &ControllerSpec) -> &'static str {
    match spec {
        ControllerSpec::Velocity { .. } | ControllerSpec::Position { .. } => PAPER,
        ControllerSpec::Lqr { .. } => LQR,
        ControllerSpec::Parking { .. } => PARKING,
        ControllerSpec::Cascade { .. } => CASCADE,
    }
}

/// The scenario with every controller that applies to each of its setups:
/// each run of the paper's velocity controller gets its [`lqr_twin`] and its
/// [`cascade_twin`] and each run of its position controller its
/// [`parking_twin`], of the same name (the same setup).
#[must_use]
pub fn with_baselines(mut scenario: Scenario) -> Scenario {
    let mut twins: Vec<Run> = scenario
        .runs
        .iter()
        .filter_map(|run| lqr_twin(run).or_else(|| parking_twin(run)))
        .collect();
    twins.extend(scenario.runs.iter().filter_map(cascade_twin));
    scenario.runs.extend(twins);
    scenario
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

pub(crate) const METRIC_COUNT: usize = 10;

/// The metric columns of `robustness.csv`, after `setup`. `settling_time_s`
/// is, for a velocity run, the later of the times from which v and θ stay in
/// their bands (Fig. 3's 0.05 m/s and 0.01 rad) to the end, and for a
/// position run the time from which ρ stays below 5 cm; empty when never.
/// `plant_redraws` counts the draws of the plant that were not a valid robot
/// (an inertia drawn past the sum of the other two) and were drawn again
/// before the trial ran: an invalid draw is never counted as the
/// controller's failure.
pub const METRICS: [&str; METRIC_COUNT] = [
    "main_metric",
    "end_time_s",
    "max_abs_alpha_rad",
    "max_abs_torque_nm",
    "control_effort",
    "saturated_samples",
    "rho_final_m",
    "below_5_cm_from_s",
    "settling_time_s",
    "plant_redraws",
];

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
pub(super) fn symmetric(generator: &mut ChaCha8Rng) -> f64 {
    (generator.next_u64() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// The most draws of a trial's plant that are not a valid robot before the
/// last is kept (and the trial fails naming why).
pub const MAX_PLANT_REDRAWS: u32 = 100;

/// The most trials one study run (a whole study or one shard) may hold: a
/// million rows, about 300 MB in memory. A larger study runs as shards
/// (`--shard k/n`), merged by `wip robustness-merge`.
pub const MAX_TRIALS_PER_RUN: usize = 1_000_000;

/// The built-in scenarios a study accepts: the figures. `lqr` and `position`
/// already pair the paper's controllers with their baselines, which every
/// study does by itself ([`with_baselines`]).
pub const STUDY_SCENARIOS: [&str; 3] = ["fig3", "fig4", "fig7"];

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
    /// The success criterion of each controller and setup ("paper fig7",
    /// "parking fig7"), in words.
    pub criteria: BTreeMap<String, String>,
    /// What `main_metric` is.
    pub main_metric: String,
    /// The safety layer and imperfections of every trial, in words ("none"
    /// when off), and the initial spread.
    pub conditions: String,
    /// Every run's full configuration (the robot, drive, gains, sensors,
    /// estimator, precision, imperfections) before a trial's draws, and its
    /// digest: shards merge only when theirs are equal.
    pub configuration: wip_sim::configuration::Configuration,
}

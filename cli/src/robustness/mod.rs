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
//! - Every pitch bound holds the pitch's excursion from the plant's upright
//!   pitch α₀ (tan α₀ = −c_x/c_z, 0 for the paper's robot): |α − α₀|.

pub mod criteria;
pub mod effects;
pub mod report;
pub mod rows;
pub mod shards;
pub mod study;

use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use wip_dynamics::state;
use wip_sim::controller::ControllerSpec;
use wip_sim::plant::PARAMETER_NAMES;
use wip_sim::run::{run_observed_until, RunResult};
use wip_sim::scenario::{Overlay, Run};
use wip_sim::simulate::SimulationError;

use crate::statistics::{csv_safe, distinct};
pub use crate::statistics::{wilson_interval, Spread};
use criteria::{criterion_for, failure_reason, Judge};
pub use criteria::{main_metric_name, Criterion};
pub use report::{cells, report_json, write_study, Cell, JSON_FILE, PNG_FILE};
use rows::study_error;
pub use rows::{csv_header, csv_row, parse_row, rows_csv, StudyError, CSV_FILE};
pub use shards::{read_shards, write_shard, Shard, ShardManifest, SHARD_FILE};
pub use study::{
    controller_name, trial_seed, with_baselines, Header, Study, TrialId, TrialRow, DEFAULT_LEVELS,
    LQR, MAX_PLANT_REDRAWS, MAX_TRIALS_PER_RUN, METRICS, PAPER, PARKING, STUDY_SCENARIOS,
};
use study::{symmetric, METRIC_COUNT};

impl Study {
    /// The safety layer and imperfections every trial runs with: the
    /// overlay's tables, or else the scenario's own (a scenario file's
    /// `[safety]` and `[imperfections]`; none for the built-in figures).
    #[must_use]
    pub fn effective_overlay(&self) -> Overlay {
        let first = self.scenario.runs.first();
        let own_safety = first
            .map(|r| r.safety)
            .filter(|s| *s != wip_control::safety::SafetyLimits::OFF);
        let own_imperfections = first
            .map(|r| r.simulation.imperfections)
            .filter(|i| *i != wip_sim::plant::Imperfections::default());
        Overlay {
            safety: self.overlay.safety.or(own_safety),
            imperfections: self.overlay.imperfections.or(own_imperfections),
            compensation: self.overlay.compensation.or_else(|| {
                first
                    .map(|r| r.simulation.compensation)
                    .filter(|c| *c != wip_sim::power::Compensation::default())
            }),
            initial_spread: self.overlay.initial_spread,
        }
    }

    /// The number of trials of the whole study: runs × levels × trials.
    #[must_use]
    pub fn total_trials(&self) -> usize {
        self.scenario
            .runs
            .len()
            .saturating_mul(self.levels.len())
            .saturating_mul(self.trials)
    }

    /// The trial at position `index` of the study's order: setup, then
    /// level, then trial.
    #[must_use]
    pub fn trial_id(&self, index: usize) -> TrialId {
        let per_setup = self.levels.len() * self.trials;
        TrialId {
            setup: index / per_setup,
            level: index % per_setup / self.trials,
            trial: index % self.trials,
        }
    }

    /// Every trial, in the study's order: setup, then level, then trial.
    #[must_use]
    pub fn trial_ids(&self) -> Vec<TrialId> {
        (0..self.total_trials()).map(|i| self.trial_id(i)).collect()
    }

    /// Checks what a study needs before any trial runs: trials and levels
    /// given, at most [`MAX_TRIALS_PER_RUN`] trials in `shard`, an initial
    /// spread that keeps every start upright (|α(t₀)| plus its spread below
    /// π/2, and below a velocity controller's α_m), and every run's claim
    /// judging at least one sample.
    pub fn validate(&self, shard: Shard) -> Result<(), StudyError> {
        if self.trials == 0 || self.levels.is_empty() || self.scenario.runs.is_empty() {
            return Err(study_error(
                "a study needs at least one trial, one level and one run",
            ));
        }
        let size = self.shard_size(shard);
        if shard.count > self.total_trials() {
            return Err(study_error(format!(
                "invalid value `--shard {}/{}`: the study has {} trials, so accepted are k/n with n <= {} (a slice of no trial would be an empty shard)",
                shard.index,
                shard.count,
                self.total_trials(),
                self.total_trials()
            )));
        }
        if size > MAX_TRIALS_PER_RUN {
            return Err(study_error(format!(
                "the study has {} trials and this run would hold {size}: accepted are at most {MAX_TRIALS_PER_RUN} per run; split it with --shard k/n, k/n with n >= {}",
                self.total_trials(),
                self.total_trials().div_ceil(MAX_TRIALS_PER_RUN)
            )));
        }
        for (value, name) in self.initial_spread.iter().zip(wip_dynamics::STATE_NAMES) {
            if !(value.is_finite() && *value >= 0.0) {
                return Err(study_error(format!(
                    "invalid value `robustness.initial_spread.{name}` = {value:?}: accepted values are finite and >= 0"
                )));
            }
        }
        let spread = self.initial_spread[state::PITCH];
        for run in &self.scenario.runs {
            let limit = match run.controller {
                ControllerSpec::Velocity { alpha_m, .. } => alpha_m,
                _ => core::f64::consts::FRAC_PI_2,
            };
            let start = run.initial[state::PITCH].abs();
            if !(start + spread < limit) {
                return Err(study_error(format!(
                    "invalid value `robustness.initial_spread.alpha` = {spread}: run `{}` starts at |alpha| = {start} rad, so the spread must stay below {} rad (the pitch limit {limit} rad minus the start), or trials start fallen",
                    run.name,
                    limit - start
                )));
            }
            if let Criterion::Velocity { from, .. } = run.claim {
                if !(from < run.simulation.horizon) {
                    return Err(study_error(format!(
                        "run `{}` claims from {from} s on, but its horizon is {} s: the claim would judge no sample",
                        run.name, run.simulation.horizon
                    )));
                }
            }
        }
        Ok(())
    }

    /// The run of one trial: the drawn plant, the drawn initial state, the
    /// overlay; every sample is observed, but only the first and last kept.
    #[must_use]
    pub fn trial_run(&self, id: TrialId) -> (Run, u64) {
        let (run, seed, _) = self.trial_run_redrawn(id);
        (run, seed)
    }

    /// [`Study::trial_run`], and how many draws of the plant it took: a draw
    /// that is no valid robot (the plant refuses its parameters) is drawn
    /// again from the same stream, at most [`MAX_PLANT_REDRAWS`] times; a
    /// trial whose first draw is valid is the same as without redrawing.
    #[must_use]
    pub fn trial_run_redrawn(&self, id: TrialId) -> (Run, u64, u32) {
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
        // The overlay's imperfections, or else the scenario's own (a file's
        // `[imperfections]` table; off for the built-in figures).
        let mut imperfections = self
            .overlay
            .imperfections
            .unwrap_or(run.simulation.imperfections);
        let delta = self.levels[id.level] / 100.0;
        let nominal = imperfections.plant_scale;
        let mut redraws = 0;
        loop {
            // One draw per field, g's included, so that the stream does not
            // depend on which fields are uncertain.
            imperfections.plant_scale = nominal;
            for (scale, name) in imperfections.plant_scale.iter_mut().zip(PARAMETER_NAMES) {
                let factor = 1.0 + delta * symmetric(&mut generator);
                if name != "g" {
                    *scale *= factor;
                }
            }
            let drawn = wip_sim::simulate::Simulation {
                imperfections,
                ..run.simulation
            };
            if delta == 0.0 || drawn.plant().is_ok() || redraws >= MAX_PLANT_REDRAWS {
                break;
            }
            redraws += 1;
        }
        if !imperfections.noise.is_off() {
            imperfections.noise.seed = seed;
        }
        // The sensors' noise and bias drift are the trial's too.
        run.simulation.sensors.seed = seed;
        for (state, spread) in run.initial.iter_mut().zip(self.initial_spread) {
            let offset = spread * symmetric(&mut generator);
            if spread > 0.0 {
                *state += offset;
            }
        }
        run.simulation.imperfections = imperfections;
        if let Some(compensation) = self.overlay.compensation {
            run.simulation.compensation = compensation;
        }
        run.simulation.output_stride = usize::MAX;
        (run, seed, redraws)
    }

    /// Runs one trial.
    #[must_use]
    pub fn run_trial(&self, id: TrialId) -> TrialRow {
        let (seed, redraws, judge, outcome) = self.simulate_trial(id, &|| false);
        self.row(id, seed, redraws, &judge, outcome)
    }

    /// Runs one trial, checking `stop` before every sample; `None` when it
    /// was stopped.
    #[must_use]
    pub fn run_trial_until(&self, id: TrialId, stop: &dyn Fn() -> bool) -> Option<TrialRow> {
        let (seed, redraws, judge, outcome) = self.simulate_trial(id, stop);
        if let Err(SimulationError::Interrupted { .. }) = outcome {
            return None;
        }
        Some(self.row(id, seed, redraws, &judge, outcome))
    }

    /// The closed loop of one trial, judged sample by sample against its
    /// run's criterion: the trial's seed, the judge and the outcome.
    fn simulate_trial(
        &self,
        id: TrialId,
        stop: &dyn Fn() -> bool,
    ) -> (u64, u32, Judge, Result<RunResult, SimulationError>) {
        let (run, seed, redraws) = self.trial_run_redrawn(id);
        let criterion = criterion_for(&self.scenario.runs[id.setup]);
        let mut judge = Judge::new(&criterion, Judge::balance_of(&run));
        let outcome = run_observed_until(&run, false, |s| judge.observe(s), stop);
        (seed, redraws, judge, outcome)
    }

    /// The row of a trial from its outcome.
    fn row(
        &self,
        id: TrialId,
        seed: u64,
        redraws: u32,
        judge: &Judge,
        outcome: Result<RunResult, SimulationError>,
    ) -> TrialRow {
        let mut metrics = [f64::NAN; METRIC_COUNT];
        let (success, reason) = match outcome {
            Err(error) => (false, failure_reason(&error)),
            Ok(result) => {
                let m = &result.metrics;
                let rho_final = m.approach().map_or(f64::NAN, |p| p.rho_final);
                let below_5_cm = m
                    .approach()
                    .and_then(|p| p.below_5_cm_from_s)
                    .unwrap_or(f64::NAN);
                // A velocity run settles when both v and θ stay in their
                // bands; a position run when ρ stays below 5 cm.
                let settling = match m.velocity() {
                    Some(v) => match (v.speed_settling_time_s, v.heading_settling_time_s) {
                        (Some(speed), Some(heading)) => speed.max(heading),
                        _ => f64::NAN,
                    },
                    None => below_5_cm,
                };
                metrics = [
                    judge.main_metric(rho_final),
                    m.end_time_s,
                    m.max_abs_alpha_rad,
                    m.max_abs_torque_nm,
                    m.control_effort,
                    m.saturated_samples as f64,
                    rho_final,
                    below_5_cm,
                    settling,
                    0.0,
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
        metrics[METRIC_COUNT - 1] = f64::from(redraws);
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

/// What a study run reports besides its rows.
#[derive(Clone, Copy)]
pub struct Progress<'a> {
    /// Called once per finished trial (from any thread).
    pub tick: &'a (dyn Fn() + Sync),
    /// Checked before each trial and each sample: true stops the study
    /// (Ctrl-C, SIGTERM).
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
        self.validate(shard)?;
        // Only the shard's identities are made: the whole study may be far
        // larger than one run may hold.
        let ids: Vec<TrialId> = (shard.index - 1..self.total_trials())
            .step_by(shard.count)
            .map(|i| self.trial_id(i))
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
                    let row = self.run_trial_until(*id, progress.stop)?;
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
        let total = self.total_trials();
        let first = shard.index.saturating_sub(1);
        if first >= total || shard.count == 0 {
            0
        } else {
            (total - first).div_ceil(shard.count)
        }
    }
}

//! `wip tune`: robust gain tuning by CMA-ES over a Monte Carlo objective.
//!
//! The objective of a candidate is an estimate over the study's trials of
//! its scenario (every setup the tuned controller runs, `trials` each, the
//! plant, initial state and noise of each trial drawn from the tuning seed),
//! with the same trials for every candidate (common random numbers), so that
//! two candidates differ only by their gains:
//!
//! ```text
//! J = mean metric                                  when feasible
//! J = 10¹² (1 + (0.95 − min L)⁺ + (S₀ − S)⁺/n)     otherwise
//! ```
//!
//! where L is the lower end of the Wilson 95 % interval of a setup's success
//! rate, S the successes of all n trials and S₀ the default gains' on the same
//! trials, and the metric is the control effort ∫(τ_r² + τ_l²) dt or the
//! settling time (a trial that never settles counts its end). A candidate is
//! feasible when every setup's L ≥ 0.95 and S ≥ S₀: it is never bought with a
//! trial the default holds. CMA-ES ranks candidates, so any infeasible one
//! ranks below every feasible one, and infeasible ones by their shortfall.
//!
//! The search runs over each gain's logarithm, scaled to [0, 1] between its
//! bounds; a sample outside is evaluated at the nearest bound and its
//! objective raised by its squared distance, so the search stays inside. It
//! starts at the default gains (clamped into the bounds) with a step of an
//! eighth of the range, and is seeded by the tuning seed: the result is the
//! same for a given seed, whatever the number of threads.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;
use wip_sim::controller::ControllerKind;
use wip_sim::scenario::gains::GainsFile;

use crate::robustness::{Progress, Shard, Study};

mod estimate;
mod knobs;

use knobs::{from_unit, to_unit, tune_error};

pub use estimate::{
    estimate, fewest_trials, Estimate, Evaluation, Objective, SetupEstimate, INFEASIBLE,
    REQUIRED_LOWER_BOUND,
};
pub use knobs::{default_knobs, knobs_from_file, scenarios_for, Knob, TuneError};

/// CMA-ES's initial step, in the scaled coordinates: an eighth of every
/// gain's log range (a factor of 1.8 for a range of 1/10 to 10 times).
pub const INITIAL_STEP: f64 = 0.125;

/// A tuning problem.
#[derive(Clone, Debug)]
pub struct Tuning {
    /// The study of the tuned controller's setups (only its runs).
    pub study: Study,
    /// The controller tuned.
    pub kind: ControllerKind,
    /// The gains tuned.
    pub knobs: Vec<Knob>,
    /// What is minimized.
    pub objective: Objective,
    /// Objective evaluations of the search.
    pub budget: usize,
}

/// The outcome of a tuning.
#[derive(Clone, Debug)]
pub struct Tuned {
    /// Every evaluation, the default's first (index 0).
    pub evaluations: Vec<Evaluation>,
    /// The best feasible gains found (the default's if none beat it), or,
    /// when no evaluation was feasible, the candidate of the smallest
    /// objective (the smallest shortfall).
    pub best: Vec<f64>,
    /// Whether `best` is feasible. When it is not, nothing met the
    /// constraint, and `wip tune` says so and exits with code 3.
    pub feasible: bool,
}

impl Tuning {
    /// The tuned knobs' names and `values`, as a gains file's table.
    fn table(&self, values: &[f64]) -> BTreeMap<String, f64> {
        self.knobs
            .iter()
            .zip(values)
            .map(|(k, v)| (k.name.clone(), *v))
            .collect()
    }

    /// The gains file of `values`.
    #[must_use]
    pub fn gains_file(&self, values: &[f64]) -> GainsFile {
        let mut file = GainsFile::default();
        *file.table_mut(self.kind) = self.table(values);
        file
    }

    /// The estimate of `values` on the trials of `seed`; `None` when stopped.
    /// Gains the controller refuses fail every trial (the controller's error
    /// is each trial's reason), so they are infeasible, not an error.
    pub fn estimate(
        &self,
        values: &[f64],
        seed: u64,
        trials: usize,
        threads: usize,
        stop: &(dyn Fn() -> bool + Sync),
    ) -> Result<Option<Estimate>, TuneError> {
        // Set, not checked: gains the controller refuses fail the trials.
        let mut scenario = self.study.scenario.clone();
        let table = self.table(values);
        for run in &mut scenario.runs {
            if run.controller.kind() == self.kind {
                wip_sim::scenario::gains::set_gains(&mut run.controller, &table)
                    .map_err(|e| tune_error(e.to_string()))?;
            }
        }
        let study = Study {
            scenario,
            seed,
            trials,
            ..self.study.clone()
        };
        let rows = study
            .run(Shard::ALL, threads, Progress { tick: &|| {}, stop })
            .map_err(|e| tune_error(e.to_string()))?;
        Ok(rows.map(|rows| estimate(&rows, self.objective)))
    }

    /// Runs the search: the default first, then CMA-ES for `budget`
    /// evaluations. `tick` is called after each; `None` when stopped.
    pub fn run(
        &self,
        seed: u64,
        threads: usize,
        tick: &dyn Fn(),
        stop: &(dyn Fn() -> bool + Sync),
    ) -> Result<Option<Tuned>, TuneError> {
        // Evaluation 0 is the controller's default itself, even where it
        // lies outside the bounds: it is what the tuned gains must beat, and
        // what the report calls the default. The search starts at it clamped
        // into the bounds.
        let defaults: Vec<f64> = self.knobs.iter().map(|k| k.default).collect();
        let Some(first) = self.estimate(&defaults, seed, self.study.trials, threads, stop)? else {
            return Ok(None);
        };
        let required = first.successes();
        let mut evaluations = vec![Evaluation {
            index: 0,
            values: defaults.clone(),
            objective: first.objective(required),
            feasible: first.feasible(required),
            lower_bound: first.lower_bound(),
            metric: first.metric,
            successes: first.successes(),
            trials: first.trials(),
        }];
        tick();
        let start: Vec<f64> = self
            .knobs
            .iter()
            .zip(&defaults)
            .map(|(k, v)| to_unit(k, *v))
            .collect();
        let failure: std::cell::RefCell<Option<TuneError>> = std::cell::RefCell::new(None);
        let stopped = std::cell::Cell::new(false);
        {
            let evaluations_cell = std::cell::RefCell::new(&mut evaluations);
            let objective = |unit: &cmaes::DVector<f64>| -> f64 {
                if stopped.get() || failure.borrow().is_some() {
                    return INFEASIBLE * 10.0;
                }
                let values: Vec<f64> = self
                    .knobs
                    .iter()
                    .zip(unit.iter())
                    .map(|(k, u)| from_unit(k, *u))
                    .collect();
                let outside: f64 = unit.iter().map(|u| (u - u.clamp(0.0, 1.0)).powi(2)).sum();
                match self.estimate(&values, seed, self.study.trials, threads, stop) {
                    Ok(Some(e)) => {
                        let value = e.objective(required) * (1.0 + outside);
                        let mut list = evaluations_cell.borrow_mut();
                        let index = list.len();
                        list.push(Evaluation {
                            index,
                            values,
                            objective: value,
                            feasible: e.feasible(required) && outside == 0.0,
                            lower_bound: e.lower_bound(),
                            metric: e.metric,
                            successes: e.successes(),
                            trials: e.trials(),
                        });
                        tick();
                        value
                    }
                    Ok(None) => {
                        stopped.set(true);
                        INFEASIBLE * 10.0
                    }
                    Err(e) => {
                        *failure.borrow_mut() = Some(e);
                        INFEASIBLE * 10.0
                    }
                }
            };
            let mut search = cmaes::CMAESOptions::new(start, INITIAL_STEP)
                .max_function_evals(self.budget)
                .seed(seed)
                .parallel_update(false)
                .build(objective)
                .map_err(|e| tune_error(format!("CMA-ES refused its options: {e:?}")))?;
            // The search ends at the budget, when told to stop (every later
            // sample is then refused at once), or by CMA-ES's own criteria
            // on a converged search.
            let _ = search.run();
        }
        if let Some(error) = failure.into_inner() {
            return Err(error);
        }
        if stopped.get() {
            return Ok(None);
        }
        evaluations.truncate(self.budget + 1);
        let by_objective = |a: &&Evaluation, b: &&Evaluation| a.objective.total_cmp(&b.objective);
        let (best, feasible) = match evaluations
            .iter()
            .filter(|e| e.feasible)
            .min_by(by_objective)
        {
            Some(e) => (e.values.clone(), true),
            // Nothing met the constraint: keep the candidate closest to it.
            None => (
                evaluations
                    .iter()
                    .min_by(by_objective)
                    .map_or(defaults, |e| e.values.clone()),
                false,
            ),
        };
        Ok(Some(Tuned {
            evaluations,
            best,
            feasible,
        }))
    }
}

/// The seed of the fresh trials of the report: unrelated to the tuning seed.
#[must_use]
pub fn fresh_seed(seed: u64) -> u64 {
    crate::robustness::trial_seed(
        seed ^ 0x5EED_F0F0_A5A5_0001,
        crate::robustness::TrialId {
            setup: usize::MAX >> 1,
            level: 0,
            trial: 0,
        },
    )
}

/// `tuned.toml`: the tuned gains as a gains file, with a comment saying how
/// they were found.
#[must_use]
pub fn tuned_toml(tuning: &Tuning, values: &[f64], comment: &str) -> String {
    let mut text = String::new();
    for line in comment.lines() {
        text.push_str("# ");
        text.push_str(line);
        text.push('\n');
    }
    text.push_str(&format!("[{}]\n", tuning.kind.table()));
    for (knob, value) in tuning.knobs.iter().zip(values) {
        text.push_str(&format!("{} = {value:?}\n", knob.name));
    }
    if let Some(tuned_for) = tuning.tuned_for() {
        text.push_str(&format!(
            "\n# The robot these gains were tuned for: they are refused on another.\n[tuned_for]\nrobot = {}\nm_b = {:?}\nm_w = {:?}\nr = {:?}\nb = {:?}\n",
            toml_string(&tuned_for.robot),
            tuned_for.m_b,
            tuned_for.m_w,
            tuned_for.r,
            tuned_for.b
        ));
    }
    text
}

/// `text` as a TOML basic string (quotes and backslashes escaped; a robot's
/// name has no control character).
fn toml_string(text: &str) -> String {
    format!(
        "\"{}\"",
        wip_sim::input::printable(text)
            .replace('\\', "\\\\")
            .replace('"', "\\\"")
    )
}

impl Tuning {
    /// The robot the tuned runs are on, as `[tuned_for]` records it.
    #[must_use]
    pub fn tuned_for(&self) -> Option<wip_sim::scenario::gains::TunedFor> {
        let run = self.study.scenario.runs.first()?;
        let robot = self
            .study
            .scenario
            .robot
            .clone()
            .unwrap_or_else(|| "Table I (the paper's robot)".to_string());
        Some(wip_sim::scenario::gains::TunedFor::of(
            &robot,
            &run.simulation.params,
        ))
    }
}

/// `convergence.csv`: every evaluation and the best feasible objective so far.
#[must_use]
pub fn convergence_csv(tuning: &Tuning, evaluations: &[Evaluation]) -> String {
    let mut text = String::from(
        "evaluation,objective,best_feasible_objective,feasible,min_lower_bound,successes,trials,metric",
    );
    for knob in &tuning.knobs {
        text.push(',');
        text.push_str(&knob.name);
    }
    text.push('\n');
    let mut best = f64::INFINITY;
    for e in evaluations {
        if e.feasible {
            best = best.min(e.objective);
        }
        let number = crate::robustness::rows::csv_number;
        text.push_str(&format!(
            "{},{},{},{},{},{},{},{}",
            e.index,
            number(e.objective),
            number(best),
            e.feasible,
            number(e.lower_bound),
            e.successes,
            e.trials,
            number(e.metric)
        ));
        for value in &e.values {
            text.push_str(&format!(",{}", number(*value)));
        }
        text.push('\n');
    }
    text
}

/// The file names of a tuning.
pub const TUNED_FILE: &str = "tuned.toml";
/// The convergence table.
pub const CONVERGENCE_CSV_FILE: &str = "convergence.csv";
/// The convergence figure.
pub const CONVERGENCE_PNG_FILE: &str = "convergence.png";
/// Tuned against default on fresh trials.
pub const REPORT_FILE: &str = "report.json";

/// The report: tuned against default on the fresh seed's trials.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// The controller.
    pub controller: String,
    /// The scenario.
    pub scenario: String,
    /// What was minimized.
    pub objective: Objective,
    /// Evaluations of the search.
    pub budget: usize,
    /// Trials per setup of the search.
    pub trials_per_setup: usize,
    /// Trials per setup of the report's fresh trials.
    pub report_trials_per_setup: usize,
    /// The tuning seed, and the seed of the fresh trials.
    pub seed: u64,
    /// The seed of the report's fresh trials.
    pub fresh_seed: u64,
    /// The conditions of every trial.
    pub conditions: String,
    /// The gains tuned, their defaults and bounds.
    pub knobs: Vec<Knob>,
    /// The tuned gains, in the order of the knobs.
    pub tuned: Vec<f64>,
    /// What fed the controller in the search's trials (and in
    /// `default_estimate` and `tuned_estimate`).
    pub estimator: String,
    /// The float type the controllers and estimator computed in.
    pub precision: String,
    /// Whether any evaluation met the constraint. When none did, `tuned` is
    /// the candidate closest to it (the smallest shortfall), not gains to use.
    pub feasible: bool,
    /// The default on the fresh trials.
    pub default_estimate: Estimate,
    /// The tuned gains on the fresh trials.
    pub tuned_estimate: Estimate,
    /// default metric / tuned metric, on the fresh trials; `null` when
    /// either is not finite (a metric of a failed trial counts as infinite).
    pub improvement: Option<f64>,
    /// The default and the tuned gains on the same fresh trials with each
    /// estimator (the sensors of the search, the default sensors for an
    /// estimator the search did not run).
    pub by_estimator: Vec<EstimatorJudgement>,
    /// Every tuned run's configuration (the default gains), and its digest.
    pub configuration: wip_sim::configuration::Configuration,
    /// Seconds the tuning took, and the threads.
    pub wall_time_s: f64,
    /// Threads.
    pub threads: usize,
}

/// The default and the tuned gains with one estimator on the fresh trials.
#[derive(Clone, Debug, Serialize)]
pub struct EstimatorJudgement {
    /// What fed the controller: truth, complementary or ekf.
    pub estimator: String,
    /// The default gains.
    pub default_estimate: Estimate,
    /// The tuned gains.
    pub tuned_estimate: Estimate,
}

impl Tuning {
    /// The same tuning with `estimator` feeding every run (the sensors kept).
    pub fn with_estimator(
        &self,
        estimator: wip_sim::sensors::EstimatorKind,
    ) -> Result<Tuning, TuneError> {
        let mut tuning = self.clone();
        tuning
            .study
            .scenario
            .set_sensing(None, estimator)
            .map_err(|e| tune_error(e.to_string()))?;
        Ok(tuning)
    }

    /// The estimator of the tuned runs.
    #[must_use]
    pub fn estimator(&self) -> wip_sim::sensors::EstimatorKind {
        self.study
            .scenario
            .runs
            .first()
            .map_or(wip_sim::sensors::EstimatorKind::Truth, |r| {
                r.simulation.estimator
            })
    }
}

/// default metric / tuned metric, when both are finite and the tuned one
/// positive.
#[must_use]
pub fn improvement(default: f64, tuned: f64) -> Option<f64> {
    (default.is_finite() && tuned.is_finite() && tuned > 0.0).then(|| default / tuned)
}

/// Writes `tuned.toml`, `convergence.csv`, `convergence.png` and
/// `report.json` into `dir`, atomically.
pub fn write_tuning(
    dir: &Path,
    tuning: &Tuning,
    tuned: &Tuned,
    report: &Report,
    comment: &str,
) -> Result<Vec<PathBuf>, TuneError> {
    use crate::output::{bytes_writer, write_files_atomically, Writer};
    let mut json = serde_json::to_string_pretty(report).map_err(|e| tune_error(e.to_string()))?;
    json.push('\n');
    let files: Vec<(String, Writer<'_>)> = vec![
        (
            TUNED_FILE.to_string(),
            bytes_writer(tuned_toml(tuning, &tuned.best, comment).into_bytes()),
        ),
        (
            CONVERGENCE_CSV_FILE.to_string(),
            bytes_writer(convergence_csv(tuning, &tuned.evaluations).into_bytes()),
        ),
        (
            CONVERGENCE_PNG_FILE.to_string(),
            Box::new(|path: &Path| draw_convergence(path, report, &tuned.evaluations)),
        ),
        (REPORT_FILE.to_string(), bytes_writer(json.into_bytes())),
    ];
    write_files_atomically(dir, files).map_err(|e| tune_error(e.message))
}

/// The best feasible objective against evaluations, and every feasible
/// evaluation.
fn draw_convergence(
    path: &Path,
    report: &Report,
    evaluations: &[Evaluation],
) -> Result<(), crate::output::OutputError> {
    use crate::output::{panel, register_font, Curve, RUN_COLORS};
    use plotters::prelude::*;
    register_font()?;
    let fail = |e: String| crate::output::OutputError {
        message: format!("cannot draw `{}`: {e}", path.display()),
    };
    let root = BitMapBackend::new(path, (1200, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let title = format!(
        "wip tune {} {}: {} ({} trials per setup, seed {})",
        report.controller,
        report.scenario,
        match report.objective {
            Objective::Effort => "mean effort",
            Objective::Settling => "mean settling time",
        },
        report.trials_per_setup,
        report.seed
    );
    let root = root
        .titled(&title, ("sans-serif", 24))
        .map_err(|e| fail(e.to_string()))?;
    let mut best = f64::INFINITY;
    let mut line = Vec::new();
    let mut dots = Vec::new();
    for e in evaluations {
        if e.feasible {
            best = best.min(e.objective);
            dots.push((e.index as f64, e.objective));
        }
        if best.is_finite() {
            line.push((e.index as f64, best));
        }
    }
    let curves = [
        Curve {
            label: "best feasible so far".into(),
            color: RUN_COLORS[0],
            width: 3,
            points: line,
        },
        Curve {
            label: "feasible evaluations".into(),
            color: RUN_COLORS[1],
            width: 0,
            points: dots,
        },
    ];
    panel(
        &root,
        "objective against evaluations (infeasible candidates not shown)",
        "evaluation (0 = the default gains)",
        match report.objective {
            Objective::Effort => "mean effort, N² m² s",
            Objective::Settling => "mean settling time, s",
        },
        &curves,
    )?;
    root.present().map_err(|e| fail(e.to_string()))
}

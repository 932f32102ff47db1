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

use serde::{Deserialize, Serialize};
use wip_sim::controller::ControllerKind;
use wip_sim::scenario::gains::GainsFile;
use wip_sim::scenario::Scenario;

use crate::robustness::{wilson_interval, Progress, Shard, Study, TrialRow, METRICS};

/// What the tuning minimizes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Objective {
    /// The mean control effort ∫(τ_r² + τ_l²) dt, N² m² s.
    Effort,
    /// The mean settling time, s (see `settling_time_s` of the study).
    Settling,
}

impl Objective {
    fn column(self) -> usize {
        let name = match self {
            Objective::Effort => "control_effort",
            Objective::Settling => "settling_time_s",
        };
        METRICS.iter().position(|m| *m == name).unwrap_or(0)
    }
}

/// The success rate's lower Wilson bound every setup must reach.
pub const REQUIRED_LOWER_BOUND: f64 = 0.95;

/// CMA-ES's initial step, in the scaled coordinates: an eighth of every
/// gain's log range (a factor of 1.8 for a range of 1/10 to 10 times).
pub const INITIAL_STEP: f64 = 0.125;

/// The fewest trials per setup whose lower Wilson bound can reach
/// [`REQUIRED_LOWER_BOUND`]: with fewer, even all successes are infeasible.
#[must_use]
pub fn fewest_trials() -> usize {
    (1..100_000)
        .find(|&n| wilson_interval(n, n).0 >= REQUIRED_LOWER_BOUND)
        .unwrap_or(100_000)
}

/// The objective of a candidate that misses the success constraint, before
/// its shortfall is added.
pub const INFEASIBLE: f64 = 1e12;

/// One tuned gain: its name (a key of the gains file's table), its default
/// and its bounds, all > 0 (the search is over its logarithm).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Knob {
    /// The gain's key.
    pub name: String,
    /// The default, where the search starts (clamped into the bounds).
    pub default: f64,
    /// The lower bound.
    pub low: f64,
    /// The upper bound.
    pub high: f64,
}

/// A tuning error: bad input, named with the value and the accepted range.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TuneError {
    /// What is wrong.
    pub message: String,
}

impl core::fmt::Display for TuneError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(&self.message)
    }
}

fn tune_error(message: impl Into<String>) -> TuneError {
    TuneError {
        message: message.into(),
    }
}

/// The scenarios each controller is tuned on.
#[must_use]
pub fn scenarios_for(kind: ControllerKind) -> &'static [&'static str] {
    match kind {
        ControllerKind::Velocity | ControllerKind::Lqr => &["fig3", "fig4"],
        ControllerKind::Position | ControllerKind::Parking => &["fig7"],
    }
}

/// The gains tuned by default and their bounds: those of the controller's
/// gain table (`wip_sim::controller`) that have a default search, within
/// default/factor and default·factor, capped at the search's ceiling.
#[must_use]
pub fn default_knobs(scenario: &Scenario, kind: ControllerKind) -> Vec<Knob> {
    let Some(run) = scenario.runs.iter().find(|r| r.controller.kind() == kind) else {
        return Vec::new();
    };
    kind.default_tuning()
        .into_iter()
        .filter_map(|(name, search)| {
            let default = run.controller.gain(name)?;
            Some(Knob {
                name: name.to_string(),
                default,
                low: default / search.factor,
                high: (default * search.factor).min(search.ceiling),
            })
        })
        .collect()
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BoundsFile {
    bounds: BTreeMap<String, [f64; 2]>,
}

/// Reads a bounds file: a `[bounds]` table of `gain = [low, high]`, the gains
/// to tune (only these) and their bounds, 0 < low < high, each a gain of the
/// controller.
pub fn knobs_from_file(
    path: &Path,
    scenario: &Scenario,
    kind: ControllerKind,
) -> Result<Vec<Knob>, TuneError> {
    let shown = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| tune_error(format!("cannot read bounds file `{shown}`: {e}")))?;
    let file: BoundsFile = toml::from_str(&text).map_err(|e| {
        tune_error(format!(
            "{shown}: malformed bounds file: {}",
            e.to_string().trim_end()
        ))
    })?;
    let Some(run) = scenario.runs.iter().find(|r| r.controller.kind() == kind) else {
        return Err(tune_error("the scenario runs no such controller"));
    };
    let table = kind.table();
    if file.bounds.is_empty() {
        return Err(tune_error(format!(
            "{shown}: [bounds] names no gain: accepted is at least one of {}",
            kind.gain_keys().join(", ")
        )));
    }
    let mut knobs = Vec::new();
    for (name, [low, high]) in file.bounds {
        let Some(default) = run.controller.gain(&name) else {
            return Err(tune_error(format!(
                "{shown}: unknown gain `bounds.{name}` for [{table}]: accepted keys are {}",
                kind.gain_keys().join(", ")
            )));
        };
        if !(low.is_finite() && high.is_finite() && low > 0.0 && low < high) {
            return Err(tune_error(format!(
                "{shown}: invalid bounds `bounds.{name}` = [{low}, {high}]: accepted are finite bounds with 0 < low < high (the search is over the logarithm)"
            )));
        }
        knobs.push(Knob {
            name,
            default,
            low,
            high,
        });
    }
    Ok(knobs)
}

/// The scaled coordinate u ∈ [0, 1] of a value within a knob's bounds (log
/// scale), and back.
fn to_unit(knob: &Knob, value: f64) -> f64 {
    let clamped = value.clamp(knob.low, knob.high);
    (clamped.ln() - knob.low.ln()) / (knob.high.ln() - knob.low.ln())
}

fn from_unit(knob: &Knob, unit: f64) -> f64 {
    (knob.low.ln() + unit.clamp(0.0, 1.0) * (knob.high.ln() - knob.low.ln())).exp()
}

/// One evaluation of the objective.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Evaluation {
    /// Its number, from 1 (0 is the default gains).
    pub index: usize,
    /// The gains, in the order of the knobs.
    pub values: Vec<f64>,
    /// J, with the out-of-bounds raise.
    pub objective: f64,
    /// Whether every setup reached the required lower bound.
    pub feasible: bool,
    /// The smallest lower Wilson bound over the setups.
    pub lower_bound: f64,
    /// The mean metric over all trials.
    pub metric: f64,
    /// Trials that met their criterion, and trials.
    pub successes: usize,
    /// Trials run.
    pub trials: usize,
}

/// What a study of one candidate gives: per setup, successes and trials, and
/// the mean metric over all trials.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Estimate {
    /// Per setup: its name, successes, trials and the Wilson 95 % interval.
    pub setups: Vec<SetupEstimate>,
    /// The mean metric over all trials.
    pub metric: f64,
    /// The mean control effort, N² m² s.
    pub mean_effort: f64,
    /// The worst peak torque, N m.
    pub worst_peak_torque: f64,
    /// The mean settling time, s (a trial that never settles counts its end).
    pub mean_settling_time: f64,
}

/// One setup's part of an [`Estimate`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SetupEstimate {
    /// The setup's name.
    pub setup: String,
    /// Trials that met their criterion.
    pub successes: usize,
    /// Trials run.
    pub trials: usize,
    /// The Wilson 95 % interval of the success rate.
    pub ci95: [f64; 2],
}

/// The estimate of a study's rows for `objective`.
#[must_use]
pub fn estimate(rows: &[TrialRow], objective: Objective) -> Estimate {
    let mut setups: Vec<SetupEstimate> = Vec::new();
    for row in rows {
        let index = match setups.iter().position(|s| s.setup == row.setup) {
            Some(i) => i,
            None => {
                setups.push(SetupEstimate {
                    setup: row.setup.clone(),
                    successes: 0,
                    trials: 0,
                    ci95: [0.0, 1.0],
                });
                setups.len() - 1
            }
        };
        setups[index].trials += 1;
        setups[index].successes += usize::from(row.success);
    }
    for s in &mut setups {
        let (low, high) = wilson_interval(s.successes, s.trials);
        s.ci95 = [low, high];
    }
    let effort = Objective::Effort.column();
    let settling = Objective::Settling.column();
    let end = METRICS.iter().position(|m| *m == "end_time_s").unwrap_or(1);
    let torque = METRICS
        .iter()
        .position(|m| *m == "max_abs_torque_nm")
        .unwrap_or(3);
    let mean = |values: &mut dyn Iterator<Item = f64>| {
        let (sum, count) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
        if count == 0 {
            f64::NAN
        } else {
            sum / count as f64
        }
    };
    // A failed run's metrics may be missing; it then counts as the worst the
    // tuning knows: infinite effort, its end as its settling time.
    let effort_of = |r: &TrialRow| {
        let e = r.metrics[effort];
        if e.is_finite() {
            e
        } else {
            f64::INFINITY
        }
    };
    let settling_of = |r: &TrialRow| {
        let s = r.metrics[settling];
        if s.is_finite() {
            s
        } else {
            r.metrics[end]
        }
    };
    let mean_effort = mean(&mut rows.iter().map(effort_of));
    let mean_settling_time = mean(&mut rows.iter().map(settling_of));
    let worst_peak_torque = rows
        .iter()
        .map(|r| r.metrics[torque])
        .filter(|t| t.is_finite())
        .fold(0.0, f64::max);
    Estimate {
        setups,
        metric: match objective {
            Objective::Effort => mean_effort,
            Objective::Settling => mean_settling_time,
        },
        mean_effort,
        worst_peak_torque,
        mean_settling_time,
    }
}

impl Estimate {
    /// The smallest lower Wilson bound over the setups.
    #[must_use]
    pub fn lower_bound(&self) -> f64 {
        self.setups
            .iter()
            .map(|s| s.ci95[0])
            .fold(f64::INFINITY, f64::min)
    }

    /// Trials that met their criterion, over every setup.
    #[must_use]
    pub fn successes(&self) -> usize {
        self.setups.iter().map(|s| s.successes).sum()
    }

    /// Trials run, over every setup.
    #[must_use]
    pub fn trials(&self) -> usize {
        self.setups.iter().map(|s| s.trials).sum()
    }

    /// Whether the estimate meets the constraint: every setup's lower Wilson
    /// bound at least [`REQUIRED_LOWER_BOUND`], and at least `required`
    /// successes in all (the default's, on the same trials).
    #[must_use]
    pub fn feasible(&self, required: usize) -> bool {
        self.lower_bound() >= REQUIRED_LOWER_BOUND
            && self.successes() >= required
            && self.metric.is_finite()
    }

    /// J (see the module's documentation).
    #[must_use]
    pub fn objective(&self, required: usize) -> f64 {
        if self.feasible(required) {
            self.metric
        } else {
            let bound = (REQUIRED_LOWER_BOUND - self.lower_bound()).max(0.0);
            let missing =
                required.saturating_sub(self.successes()) as f64 / self.trials().max(1) as f64;
            INFEASIBLE * (1.0 + bound + missing)
        }
    }
}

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
    /// The best feasible gains found (the default's if none beat it).
    pub best: Vec<f64>,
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
        let defaults: Vec<f64> = self
            .knobs
            .iter()
            .map(|k| k.default.clamp(k.low, k.high))
            .collect();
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
        let best = evaluations
            .iter()
            .filter(|e| e.feasible)
            .min_by(|a, b| a.objective.total_cmp(&b.objective))
            .map_or(defaults, |e| e.values.clone());
        Ok(Some(Tuned { evaluations, best }))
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
    text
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
        text.push_str(&format!(
            "{},{},{},{},{},{},{},{}",
            e.index, e.objective, best, e.feasible, e.lower_bound, e.successes, e.trials, e.metric
        ));
        for value in &e.values {
            text.push_str(&format!(",{value}"));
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
    /// The default on the fresh trials.
    pub default_estimate: Estimate,
    /// The tuned gains on the fresh trials.
    pub tuned_estimate: Estimate,
    /// default metric / tuned metric, on the fresh trials.
    pub improvement: f64,
    /// Seconds the tuning took, and the threads.
    pub wall_time_s: f64,
    /// Threads.
    pub threads: usize,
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

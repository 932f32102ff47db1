//! The objective of a tuning and its estimate over a study's rows: the mean
//! metric of the trials, the success rate's Wilson bounds per setup, and the
//! penalty of a candidate that misses them.

use serde::Serialize;

use crate::robustness::{wilson_interval, TrialRow, METRICS};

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

#[cfg(test)]
mod tests {
    #[test]
    fn the_fewest_trials_of_the_command_line_are_the_fewest_that_can_be_feasible() {
        assert_eq!(
            super::fewest_trials() as u64,
            crate::arguments::FEWEST_TUNING_TRIALS
        );
    }
}

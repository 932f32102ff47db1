//! What counts as success for each setup of a study: the [`Criterion`], and
//! the `Judge` that checks a run against it one sample at a time.

use wip_dynamics::state;
use wip_sim::scenario::Run;
use wip_sim::simulate::{Sample, SimulationError};

/// What counts as success for one setup: the run's own claim, set by the
/// scenario (the built-in figures' claims, or a scenario file's `[claim]`
/// table and its defaults), never by the scenario's name.
pub use wip_sim::claim::Claim as Criterion;

/// The criterion of a run: its claim.
#[must_use]
pub fn criterion_for(run: &Run) -> Criterion {
    run.claim
}

/// The name of each scenario's main metric, the first metric column.
#[must_use]
pub fn main_metric_name(criterion: &Criterion) -> &'static str {
    match criterion {
        Criterion::Velocity { .. } => "worst speed error after the settling time of the claim, m/s",
        Criterion::Position { .. } => "rho at the end, m",
    }
}

pub(crate) fn failure_reason(error: &SimulationError) -> String {
    match error {
        SimulationError::Diverged { time, reason, .. } if reason.contains("fell") => {
            format!("fell: at t = {time} s")
        }
        SimulationError::Diverged { time, reason, .. } if reason.starts_with("implausible") => {
            format!("{reason} at t = {time} s")
        }
        SimulationError::Diverged { time, reason, .. } => {
            format!("diverged: {reason} at t = {time} s")
        }
        SimulationError::Control(e) => format!("controller error: {e}"),
        SimulationError::InvalidSetting { .. } => format!("invalid trial: {error}"),
        SimulationError::WorkLimit { .. } => format!("work limit: {error}"),
        SimulationError::Interrupted { .. } => format!("interrupted: {error}"),
        SimulationError::StiffDrive { .. } => format!("invalid trial: {error}"),
    }
}

/// Judges a run against its criterion, one sample at a time.
pub(crate) struct Judge {
    criterion: Criterion,
    worst_speed: f64,
    worst_heading: f64,
    max_abs_pitch: f64,
    balance: f64,
}

impl Judge {
    /// The judge of a run whose plant stands upright at the pitch `balance`
    /// (rad; tan α₀ = −c_x/c_z, 0 for the paper's robot): a position
    /// claim's pitch bound holds the pitch's excursion from it, the lean
    /// that a robot whose centre of mass is off its axle needs to stand
    /// still being no excursion.
    pub(crate) fn new(criterion: &Criterion, balance: f64) -> Judge {
        Judge {
            criterion: *criterion,
            worst_speed: 0.0,
            worst_heading: 0.0,
            max_abs_pitch: 0.0,
            balance,
        }
    }

    /// The plant's upright pitch of `run`, rad.
    pub(crate) fn balance_of(run: &Run) -> f64 {
        let simulation = &run.simulation;
        wip_dynamics::general::upright_pitch(
            &simulation.imperfections.plant_params(&simulation.params),
        )
    }

    pub(crate) fn observe(&mut self, sample: &Sample) {
        self.max_abs_pitch = self
            .max_abs_pitch
            .max((sample.state[state::PITCH] - self.balance).abs());
        if let Criterion::Velocity {
            speed,
            heading,
            from,
            ..
        } = self.criterion
        {
            if sample.time >= from - 1e-9 {
                self.worst_speed = self
                    .worst_speed
                    .max((sample.state[state::SPEED] - speed).abs());
                if let Some(heading) = heading {
                    self.worst_heading = self
                        .worst_heading
                        .max((sample.state[state::YAW] - heading).abs());
                }
            }
        }
    }

    pub(crate) fn main_metric(&self, rho_final: f64) -> f64 {
        match self.criterion {
            Criterion::Velocity { .. } => self.worst_speed,
            Criterion::Position { .. } => rho_final,
        }
    }

    pub(crate) fn verdict(&self, rho_final: f64) -> (bool, String) {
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
                        format!(
                            "criterion: |alpha - alpha_0| reached {} rad (alpha_0 = {} rad, the plant's upright pitch)",
                            self.max_abs_pitch, self.balance
                        ),
                    )
                } else {
                    (true, String::new())
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(pitch: f64) -> Sample {
        let mut state = wip_dynamics::State::zeros();
        state[state::PITCH] = pitch;
        Sample {
            time: 0.0,
            state,
            torques: wip_dynamics::Torques::zeros(),
            pitch_reference: 0.0,
            saturated: false,
            estimate: None,
            log: None,
            supply: 0.0,
        }
    }

    #[test]
    fn a_position_claims_pitch_bound_holds_the_excursion_from_the_plants_upright_pitch() {
        let criterion = Criterion::Position {
            rho_bound: 0.01,
            pitch_bound: 0.087,
        };
        let balance = -0.035;
        // 0.08 rad beyond the balance point, 0.115 rad from vertical: held.
        let mut leaning = Judge::new(&criterion, balance);
        leaning.observe(&sample(balance - 0.08));
        assert!(leaning.verdict(0.005).0);
        // 0.09 rad the other way, 0.055 rad from vertical: an excursion
        // past the bound.
        let mut past = Judge::new(&criterion, balance);
        past.observe(&sample(balance + 0.09));
        let (held, reason) = past.verdict(0.005);
        assert!(!held);
        assert!(reason.contains("alpha_0"), "{reason}");
    }
}

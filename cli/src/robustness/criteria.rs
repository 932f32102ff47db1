//! What counts as success for each setup of a study: the [`Criterion`], and
//! the [`Judge`] that checks a run against it one sample at a time.

use wip_control::position::polar;
use wip_dynamics::state;
use wip_sim::scenario::{ControllerSpec, Run};
use wip_sim::simulate::{Sample, SimulationError};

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
        SimulationError::Diverged { time, reason, .. } => {
            format!("diverged: {reason} at t = {time} s")
        }
        SimulationError::Control(e) => format!("controller error: {e}"),
        SimulationError::InvalidSetting { .. } => format!("invalid trial: {error}"),
    }
}

/// Judges a run against its criterion, one sample at a time.
pub(crate) struct Judge {
    criterion: Criterion,
    worst_speed: f64,
    worst_heading: f64,
    max_abs_pitch: f64,
}

impl Judge {
    pub(crate) fn new(criterion: &Criterion) -> Judge {
        Judge {
            criterion: criterion.clone(),
            worst_speed: 0.0,
            worst_heading: 0.0,
            max_abs_pitch: 0.0,
        }
    }

    pub(crate) fn observe(&mut self, sample: &Sample) {
        self.max_abs_pitch = self.max_abs_pitch.max(sample.state[state::PITCH].abs());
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
                        format!("criterion: |alpha| reached {} rad", self.max_abs_pitch),
                    )
                } else {
                    (true, String::new())
                }
            }
        }
    }
}

//! The built-in scenarios that reproduce the paper's Figs. 3, 4 and 7, the
//! LQR baseline beside Fig. 3's and Fig. 4's set-ups, and Fig. 7's start under
//! both position laws, with the choices the paper leaves open.

use core::f64::consts::PI;

use wip_control::lqr_velocity::LqrWeights;
use wip_control::parking::ParkingGains;
use wip_control::position::{largest_feasible_k_sigma, PositionGains};
use wip_control::safety::SafetyLimits;
use wip_control::velocity::{VelocityGains, VelocityTarget};
use wip_dynamics::{Params, State};

use super::{
    output_stride, Run, Scenario, ScenarioError, DEFAULT_OUTPUT_RATE, DEFAULT_SIGMA,
    POSITION_SAMPLE_RATE, RHO_MAX_FACTOR, VELOCITY_SAMPLE_RATE,
};
use crate::claim::{Claim, HEADING_BAND, SPEED_BAND};
use crate::controller::ControllerSpec;
use crate::simulate::{Integrator, Simulation};

/// A simulation at `rate` Hz with one RK4 step per sample, writing at most
/// [`DEFAULT_OUTPUT_RATE`] rows per second.
pub(crate) fn default_simulation(params: Params, horizon: f64, rate: f64) -> Simulation {
    let mut simulation = Simulation::new(
        params,
        1.0 / rate,
        horizon,
        Integrator::Rk4 { step: 1.0 / rate },
    );
    simulation.output_stride = output_stride(rate, DEFAULT_OUTPUT_RATE.min(rate));
    simulation
}

/// A velocity-controller run with Table I's gains for `alpha_m`.
#[allow(clippy::too_many_arguments)]
fn velocity_run(
    name: &str,
    label: &str,
    params: Params,
    horizon: f64,
    initial: State,
    alpha_m: f64,
    target: VelocityTarget,
    claim: Claim,
) -> Run {
    Run {
        name: name.to_string(),
        label: label.to_string(),
        simulation: default_simulation(params, horizon, VELOCITY_SAMPLE_RATE),
        initial,
        controller: ControllerSpec::Velocity {
            gains: VelocityGains::table_i(alpha_m),
            alpha_m,
            target,
        },
        safety: SafetyLimits::OFF,
        claim,
    }
}

/// Fig. 3: a stop command v_d = 0, θ_d = π/6 from v = 1 m/s, α = π/18, with
/// α_m = π/9, for c_z = R and c_z = 3R; 30 s. Its claim: stopped and
/// holding the heading, |v| ≤ 0.05 m/s and |θ − π/6| ≤ 0.01 rad, from 20 s on.
#[must_use]
pub fn fig3() -> Scenario {
    let target = VelocityTarget {
        speed: 0.0,
        heading: PI / 6.0,
    };
    let claim = Claim::Velocity {
        speed: target.speed,
        heading: Some(target.heading),
        from: 20.0,
        speed_band: SPEED_BAND,
        heading_band: HEADING_BAND,
    };
    let initial = State::from([0.0, 0.0, 0.0, PI / 18.0, 0.0, 1.0, 0.0]);
    let runs = [
        ("fig3-cz-R", "c_z = R", 1.0),
        ("fig3-cz-3R", "c_z = 3R", 3.0),
    ]
    .into_iter()
    .map(|(name, label, multiple)| {
        let mut params = Params::table_i();
        params.c_z = multiple * params.r;
        velocity_run(name, label, params, 30.0, initial, PI / 9.0, target, claim)
    })
    .collect();
    Scenario {
        name: "fig3".into(),
        title: "Fig. 3: stop command v_d = 0, θ_d = π/6, α_m = 20°".into(),
        runs,
        robot: None,
        parameters_from_file: false,
        scale_to_robot: true,
        scaling: None,
    }
}

/// The LQR baseline's pitch bound: Fig. 3's and Fig. 4's first α_m, 20°.
pub const LQR_PITCH_LIMIT: f64 = PI / 9.0;

/// The LQR twin of a run of the paper's velocity controller: the same setup
/// (name, plant, initial state, target, safety), the LQR baseline with
/// [`LqrWeights::default_weights`] and the run's α_m as its pitch bound; `None` for any
/// other controller.
#[must_use]
pub fn lqr_twin(run: &Run) -> Option<Run> {
    velocity_twin(run, "LQR", |alpha_m, target| ControllerSpec::Lqr {
        weights: LqrWeights::default_weights(),
        pitch_limit: alpha_m,
        target,
    })
}

/// The cascaded-PID twin of a run of the paper's velocity controller: the
/// same setup, the cascade with the gains of its robot
/// ([`wip_control::cascade::CascadeGains::for_model`] of the design's
/// parameters) and the run's α_m as its pitch-reference limit; `None` for any
/// other controller.
#[must_use]
pub fn cascade_twin(run: &Run) -> Option<Run> {
    velocity_twin(run, "cascaded PID", |alpha_m, target| {
        ControllerSpec::Cascade {
            gains: wip_control::cascade::CascadeGains::for_model(
                &run.simulation.design_params().paper(),
                alpha_m,
            ),
            set_by_user: 0,
            target,
        }
    })
}

/// The run of the paper's velocity controller with its controller replaced
/// by `controller(α_m, target)`, labelled `name, <its label>`; `None` for any
/// other controller.
fn velocity_twin(
    run: &Run,
    name: &str,
    controller: impl FnOnce(f64, VelocityTarget) -> ControllerSpec,
) -> Option<Run> {
    let ControllerSpec::Velocity {
        alpha_m, target, ..
    } = run.controller
    else {
        return None;
    };
    let mut twin = run.clone();
    twin.label = format!("{name}, {}", run.label);
    twin.controller = controller(alpha_m, target);
    Some(twin)
}

/// The LQR baseline beside the paper's controller on Fig. 3's and Fig. 4's
/// set-ups (same initial states, targets, horizons and sample rate): runs
/// `fig3-cz-R`, `lqr-fig3-cz-R`, `fig3-cz-3R`, `lqr-fig3-cz-3R`, `fig4-am-20`,
/// `lqr-fig4`, the LQR's pitch bound the set-up's α_m (20°, [`LQR_PITCH_LIMIT`]).
#[must_use]
pub fn lqr() -> Scenario {
    let setups = fig3()
        .runs
        .into_iter()
        .map(|r| (format!("lqr-{}", r.name), r))
        .chain(
            fig4()
                .runs
                .into_iter()
                .take(1)
                .map(|r| ("lqr-fig4".to_string(), r)),
        );
    let mut runs = Vec::new();
    for (lqr_name, mut paper) in setups {
        let short = lqr_name.trim_start_matches("lqr-").to_string();
        let Some(mut baseline) = lqr_twin(&paper) else {
            continue;
        };
        baseline.name = lqr_name;
        baseline.label = format!("LQR, {short}");
        paper.label = format!("paper, {}", paper.name);
        runs.push(paper);
        runs.push(baseline);
    }
    Scenario {
        name: "lqr".into(),
        title: "The LQR baseline beside the paper's controller: Fig. 3 and Fig. 4 set-ups".into(),
        runs,
        robot: None,
        parameters_from_file: false,
        scale_to_robot: true,
        scaling: None,
    }
}

/// Fig. 4: a step command v_d = 7 m/s, θ_d = π/6 from rest, for α_m = π/9 and
/// π/4; 60 s. The paper does not say which c_z of Table I; we take c_z = R,
/// the first value of Table I (the one of `Params::table_i`). Its claim:
/// 7 m/s held, |v − 7| ≤ 0.1 m/s, over the last 10 s.
#[must_use]
pub fn fig4() -> Scenario {
    let target = VelocityTarget {
        speed: 7.0,
        heading: PI / 6.0,
    };
    let horizon = 60.0;
    let claim = Claim::Velocity {
        speed: target.speed,
        heading: None,
        from: horizon - 10.0,
        speed_band: 0.1,
        heading_band: 0.0,
    };
    let runs = [
        ("fig4-am-20", "α_m = 20°", PI / 9.0),
        ("fig4-am-45", "α_m = 45°", PI / 4.0),
    ]
    .into_iter()
    .map(|(name, label, alpha_m)| {
        velocity_run(
            name,
            label,
            Params::table_i(),
            horizon,
            State::zeros(),
            alpha_m,
            target,
            claim,
        )
    })
    .collect();
    Scenario {
        name: "fig4".into(),
        title: "Fig. 4: step command v_d = 7 m/s, θ_d = π/6".into(),
        runs,
        robot: None,
        parameters_from_file: false,
        scale_to_robot: true,
        scaling: None,
    }
}

/// The position gains for a run: Table II, σ = 2 and the largest k_Σ that keeps
/// (63) feasible for ρ ≤ ρ_m (see [`largest_feasible_k_sigma`]).
#[must_use]
pub fn position_gains(params: &Params, alpha_max: f64, sigma: f64, rho_max: f64) -> PositionGains {
    PositionGains::table_ii(
        largest_feasible_k_sigma(params, alpha_max, sigma, rho_max),
        sigma,
    )
}

/// α_max of Table II (Fig. 7), 5°, rad.
pub const FIG7_ALPHA_MAX: f64 = PI / 36.0;

/// Fig. 7: position stabilization from ρ = 2.5 m, φ = −π/3, θ = 0, θ̇ = 0.1 rad/s,
/// v = 0.25 m/s with c_z = 2R and α_max = 5° (Table II); 35 s. Its claim:
/// ρ(35 s) ≤ 0.45 m (the nominal run reaches 0.400 m) with |α| ≤ α_max.
#[must_use]
pub fn fig7() -> Scenario {
    let mut params = Params::table_i();
    params.c_z = 2.0 * params.r;
    let alpha_max = FIG7_ALPHA_MAX;
    let (rho, phi) = (2.5, -PI / 3.0);
    let rho_max = RHO_MAX_FACTOR * rho;
    let run = Run {
        name: "fig7".into(),
        label: "Table II".into(),
        simulation: default_simulation(params, 35.0, POSITION_SAMPLE_RATE),
        initial: State::from([rho * phi.cos(), rho * phi.sin(), 0.0, 0.0, 0.0, 0.25, 0.1]),
        controller: ControllerSpec::Position {
            gains: position_gains(&params, alpha_max, DEFAULT_SIGMA, rho_max),
            alpha_max,
            rho_max,
        },
        safety: SafetyLimits::OFF,
        claim: Claim::Position {
            rho_bound: 0.45,
            pitch_bound: alpha_max,
        },
    };
    Scenario {
        name: "fig7".into(),
        title: "Fig. 7: position stabilization to the origin".into(),
        runs: vec![run],
        robot: None,
        parameters_from_file: false,
        scale_to_robot: true,
        scaling: None,
    }
}

/// The parking twin of a run of the paper's position controller: the same
/// setup (name, plant, initial state, horizon, safety) under the parking law
/// with its default gains and the run's α_max; `None` for any other
/// controller.
#[must_use]
pub fn parking_twin(run: &Run) -> Option<Run> {
    let ControllerSpec::Position { alpha_max, .. } = run.controller else {
        return None;
    };
    let mut twin = with_parking_law(run, alpha_max);
    twin.label = format!("parking law, {}", run.label);
    Some(twin)
}

/// The run with its controller replaced by the parking law with its default
/// gains and the pitch limit `alpha_max` (rad), and the parking law's claim:
/// ρ at the end ≤ 0.01 m with |α| ≤ `alpha_max`. Everything else as it was.
#[must_use]
pub fn with_parking_law(run: &Run, alpha_max: f64) -> Run {
    let mut twin = run.clone();
    twin.controller = ControllerSpec::Parking {
        gains: ParkingGains::default_gains(),
        alpha_max,
    };
    twin.claim = Claim::Position {
        rho_bound: 0.01,
        pitch_bound: alpha_max,
    };
    twin
}

/// `wip simulate position`: Fig. 7's set-up (c_z = 2R, ρ = 2.5 m, φ = −π/3,
/// θ = 0, v = 0.25 m/s, θ̇ = 0.1 rad/s, α_max = 5°, 200 Hz, 35 s) under the
/// paper's law (`position-paper`, exactly `fig7`) and the parking law
/// (`position-new`).
#[must_use]
pub fn position() -> Scenario {
    let mut paper = fig7().runs.remove(0);
    let mut new = with_parking_law(&paper, FIG7_ALPHA_MAX);
    paper.name = "position-paper".into();
    paper.label = "paper (Section VI)".into();
    new.name = "position-new".into();
    new.label = "parking law".into();
    Scenario {
        name: "position".into(),
        title: "Position stabilization from Fig. 7's start: the paper's law and the parking law"
            .into(),
        runs: vec![paper, new],
        robot: None,
        parameters_from_file: false,
        scale_to_robot: true,
        scaling: None,
    }
}

/// The built-in scenario of that name, or an error listing the accepted names.
pub fn built_in(name: &str) -> Result<Scenario, ScenarioError> {
    match name {
        "fig3" => Ok(fig3()),
        "fig4" => Ok(fig4()),
        "fig7" => Ok(fig7()),
        "lqr" => Ok(lqr()),
        "position" => Ok(position()),
        other => Err(ScenarioError::UnknownScenario {
            name: other.to_string(),
        }),
    }
}

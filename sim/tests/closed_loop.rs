//! The closed loops of the paper's figures, simulated on the full model, and the
//! pieces of the controllers they rest on.

use std::f64::consts::PI;

use nalgebra::SVector;
use wip_control::position::{largest_feasible_k_sigma, polar, radial_factor_bound};
use wip_control::velocity::{VelocityController, VelocityGains, VelocityTarget};
use wip_dynamics::{f_ss, state, state_derivative, torques_from_w, Params, State};
use wip_sim::controller::{ControllerKind, ControllerSpec};
use wip_sim::integrate::DormandPrince;
use wip_sim::run::{run, run_scenario, RunResult};
use wip_sim::scenario::{fig3, fig4, fig7, lqr};
use wip_sim::simulate::Integrator;

fn pitch_limit(result: &RunResult) -> f64 {
    match result.run.controller {
        ControllerSpec::Velocity { alpha_m, .. } => alpha_m,
        ControllerSpec::Lqr { pitch_limit, .. } => pitch_limit,
        ControllerSpec::Cascade { gains, .. } => gains.pitch_limit,
        ControllerSpec::Position { alpha_max, .. } | ControllerSpec::Parking { alpha_max, .. } => {
            alpha_max
        }
    }
}

#[test]
fn fig3_stops_and_holds_the_heading_from_20_s_for_both_c_z() {
    let mut scenario = fig3();
    scenario.set_output_rate(1000.0).unwrap();
    let results = run_scenario(&scenario).unwrap();
    assert_eq!(results.len(), 2);
    for result in &results {
        let limit = pitch_limit(result);
        let mut worst_speed: f64 = 0.0;
        let mut worst_heading: f64 = 0.0;
        for sample in &result.samples {
            assert!(
                sample.state[state::PITCH].abs() < limit,
                "{}: |α| = {} at t = {}",
                result.run.name,
                sample.state[state::PITCH],
                sample.time
            );
            assert!(
                sample.pitch_reference.abs() < limit,
                "{}: |α_r| = {} at t = {}",
                result.run.name,
                sample.pitch_reference,
                sample.time
            );
            if sample.time >= 20.0 {
                worst_speed = worst_speed.max(sample.state[state::SPEED].abs());
                worst_heading = worst_heading.max((sample.state[state::YAW] - PI / 6.0).abs());
            }
        }
        println!(
            "{}: from 20 s, max |v| = {worst_speed:e} m/s, max |θ − π/6| = {worst_heading:e} rad",
            result.run.name
        );
        assert!(
            worst_speed < 0.05,
            "{}: max |v| = {worst_speed}",
            result.run.name
        );
        assert!(
            worst_heading < 0.01,
            "{}: max |θ − π/6| = {worst_heading}",
            result.run.name
        );
    }
}

#[test]
fn fig4_holds_7_m_s_over_the_last_10_s_for_both_alpha_m() {
    let mut scenario = fig4();
    scenario.set_output_rate(1000.0).unwrap();
    for result in run_scenario(&scenario).unwrap() {
        let limit = pitch_limit(&result);
        let horizon = result.run.simulation.horizon;
        let mut worst: f64 = 0.0;
        for sample in &result.samples {
            assert!(
                sample.state[state::PITCH].abs() < limit,
                "{}: |α| = {} at t = {}",
                result.run.name,
                sample.state[state::PITCH],
                sample.time
            );
            if sample.time >= horizon - 10.0 {
                worst = worst.max((sample.state[state::SPEED] - 7.0).abs());
            }
        }
        println!(
            "{}: over the last 10 s, max |v − 7| = {worst:e} m/s; max |α| = {:.2}°",
            result.run.name,
            result.metrics.max_abs_alpha_rad.to_degrees()
        );
        assert!(worst < 0.1, "{}: max |v − 7| = {worst}", result.run.name);
    }
}

#[test]
fn lqr_baseline_meets_the_claims_of_fig_3_and_fig_4_within_the_pitch_bound() {
    // Fig. 3: stopped (|v| < 0.05 m/s) and within 0.01 rad of π/6 from 20 s on;
    // Fig. 4: within 0.1 m/s of 7 m/s over the last 10 s; both with |α| below
    // the 20° bound at every sample.
    let mut scenario = lqr();
    scenario.set_output_rate(1000.0).unwrap();
    let results = run_scenario(&scenario).unwrap();
    let names: Vec<&str> = results.iter().map(|r| r.run.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "fig3-cz-R",
            "lqr-fig3-cz-R",
            "fig3-cz-3R",
            "lqr-fig3-cz-3R",
            "fig4-am-20",
            "lqr-fig4"
        ]
    );
    for result in results.iter().filter(|r| r.run.name.starts_with("lqr-")) {
        assert_eq!(result.metrics.controller, ControllerKind::Lqr);
        let limit = pitch_limit(result);
        let horizon = result.run.simulation.horizon;
        let fig4 = result.run.name == "lqr-fig4";
        let (mut worst_speed, mut worst_heading): (f64, f64) = (0.0, 0.0);
        for sample in &result.samples {
            assert!(
                sample.state[state::PITCH].abs() < limit,
                "{}: |α| = {} at t = {}",
                result.run.name,
                sample.state[state::PITCH],
                sample.time
            );
            let from = if fig4 { horizon - 10.0 } else { 20.0 };
            if sample.time >= from {
                let target = if fig4 { 7.0 } else { 0.0 };
                worst_speed = worst_speed.max((sample.state[state::SPEED] - target).abs());
                worst_heading = worst_heading.max((sample.state[state::YAW] - PI / 6.0).abs());
            }
        }
        println!(
            "{}: max |v − v_d| = {worst_speed:e} m/s, max |θ − π/6| = {worst_heading:e} rad, max |α| = {:.2}°",
            result.run.name,
            result.metrics.max_abs_alpha_rad.to_degrees()
        );
        let band = if fig4 { 0.1 } else { 0.05 };
        assert!(worst_speed < band, "{}: {worst_speed}", result.run.name);
        assert!(worst_heading < 0.01, "{}: {worst_heading}", result.run.name);
    }
}

#[test]
fn fig7_approaches_the_origin_within_5_degrees_of_pitch() {
    let result = run(&fig7().runs[0]).unwrap();
    let alpha_max = pitch_limit(&result);
    let max_alpha = result.metrics.max_abs_alpha_rad;
    assert!(
        max_alpha <= alpha_max,
        "max |α| = {max_alpha} rad exceeds α_max = {alpha_max}"
    );
    let rho: Vec<f64> = result.samples.iter().map(|s| polar(&s.state).0).collect();
    let position = result.metrics.position().unwrap();
    let peak = rho.iter().position(|r| *r == position.rho_peak).unwrap();
    // Falling after the early peak: never more than 1 µm above an earlier value.
    for i in peak + 1..rho.len() {
        assert!(
            rho[i] <= rho[i - 1] + 1e-6,
            "ρ rises at t = {}: {} → {}",
            result.samples[i].time,
            rho[i - 1],
            rho[i]
        );
    }
    let lyapunov = result.lyapunov.as_ref().unwrap();
    let ratio = lyapunov[lyapunov.len() - 1] / lyapunov[0];
    println!(
        "fig7: max |α| = {:.3}°, ρ peak {:.4} m at {:.2} s, ρ(35 s) = {:.4} m, V(35 s)/V(0) = {ratio:.4}",
        max_alpha.to_degrees(),
        position.rho_peak,
        position.rho_peak_time_s,
        rho[rho.len() - 1]
    );
    assert!(
        result.samples[peak].time < 5.0,
        "the peak of ρ is not early: {} s",
        result.samples[peak].time
    );
    assert!(
        rho[rho.len() - 1] < 0.45,
        "ρ(35 s) = {}",
        rho[rho.len() - 1]
    );
    assert!(ratio < 0.03, "V(35 s)/V(0) = {ratio}");
}

#[test]
fn fig7_does_not_depend_on_the_integrator() {
    let rk4 = fig7().runs.remove(0);
    let mut adaptive = rk4.clone();
    adaptive.simulation.integrator =
        Integrator::DormandPrince(DormandPrince::with_tolerance(1e-10));
    let (a, b) = (run(&rk4).unwrap(), run(&adaptive).unwrap());
    let difference = (a.samples.last().unwrap().state - b.samples.last().unwrap().state).norm();
    println!("fig7 final states, RK4 (5 ms) against Dormand–Prince (1e-10): |Δx| = {difference:e}");
    assert!(difference < 1e-6, "|Δx| = {difference}");
    let mut coarse = rk4.clone();
    coarse.simulation.integrator = Integrator::Rk4 { step: 1.0 };
    coarse.simulation.sample_period = 0.5;
    // A mutation: a much coarser loop does change the result, so the comparison can fail.
    let c = run(&coarse).map(|r| r.samples.last().unwrap().state);
    assert!(
        c.map_or(true, |x| (x - a.samples.last().unwrap().state).norm()
            > 1e-6)
    );
}

#[test]
fn settled_speed_of_eq_46_does_not_depend_on_w2() {
    // v_ss = v − (g₁[6]/g₁[5]) α̇ is z₇/g₁[5] of (46); along the dynamics its rate
    // must not depend on w₂, which only the α system of (44) feels.
    let mut params = Params::table_i();
    params.c_z = 3.0 * params.r;
    let state = State::from([0.3, -0.2, 0.4, 0.15, 0.7, 1.2, 0.3]);
    let alpha_m = PI / 9.0;
    let controller = VelocityController::new(
        params,
        VelocityGains::table_i(alpha_m),
        alpha_m,
        VelocityTarget {
            speed: 0.0,
            heading: 0.0,
        },
        &State::zeros(),
    )
    .unwrap();
    let rate = |w2: f64| {
        let u = torques_from_w(&params, &state, &SVector::<f64, 2>::new(0.5, w2));
        let dx = state_derivative(&params, &state, &u);
        let h = 1e-6;
        (controller.settled_speed(&(state + dx * h)) - controller.settled_speed(&(state - dx * h)))
            / (2.0 * h)
    };
    let (low, high) = (rate(-50.0), rate(50.0));
    println!("d v_ss/dt at w₂ = −50: {low}, at w₂ = +50: {high}");
    assert!(
        (low - high).abs() < 1e-5 * low.abs().max(1.0),
        "{low} vs {high}"
    );
    // The measured speed v does depend on w₂: the test can tell the two apart.
    let speed_rate = |w2: f64| {
        let u = torques_from_w(&params, &state, &SVector::<f64, 2>::new(0.5, w2));
        state_derivative(&params, &state, &u)[5]
    };
    assert!((speed_rate(-50.0) - speed_rate(50.0)).abs() > 1.0);
}

#[test]
fn radial_factor_bound_of_eq_78_is_the_maximum_over_xi() {
    for sigma in [1.1, 1.5, 2.0, 3.0, 10.0] {
        let scanned = (0..=20000)
            .map(|i| -1.0 + 2.0 * f64::from(i) / 20000.0)
            .map(|xi: f64| {
                ((3.0 * xi * xi + 2.0 * sigma * xi - 1.0) / ((sigma + xi) * (sigma + xi))).abs()
            })
            .fold(0.0, f64::max);
        assert!(
            (scanned - radial_factor_bound(sigma)).abs() < 1e-12,
            "σ = {sigma}: scan {scanned}, bound {}",
            radial_factor_bound(sigma)
        );
    }
    // The paper's example: σ = 2 gives Ξ_m = 2 ρ_m.
    assert_eq!(radial_factor_bound(2.0), 2.0);
}

#[test]
fn largest_feasible_k_sigma_makes_eq_63_just_feasible_at_rho_max() {
    let mut params = Params::table_i();
    params.c_z = 2.0 * params.r;
    let (alpha_max, sigma, rho_max) = (PI / 36.0, 2.0, 2.75);
    let k_sigma = largest_feasible_k_sigma(&params, alpha_max, sigma, rho_max);
    // At ρ = ρ_m, ξ = −1, v = θ̇ = 0, (63) asks for exactly f_ss(α_max, 0).
    let demand = k_sigma * rho_max * radial_factor_bound(sigma);
    assert!((demand - f_ss(&params, alpha_max, 0.0)).abs() < 1e-12);
    println!("k_Σ = {k_sigma} for ρ_m = {rho_max} m, σ = {sigma}, α_max = 5°, c_z = 2R");
}

#[test]
fn eq_75_and_eq_76_closed_forms_match_derivatives_of_eq_74() {
    // ∂V_Σ/∂θ at fixed O, and ∂V_Σ/∂ρ cos(θ−φ) + ∂V_Σ/∂φ sin(θ−φ)/ρ, which is the
    // derivative of V_Σ along the heading (ρ̇ and φ̇ of (60) per unit v).
    let params = Params::table_i();
    let controller = wip_control::position::PositionController::new(
        params,
        wip_control::position::PositionGains::table_ii(0.3, 2.0),
        PI / 36.0,
    )
    .unwrap();
    for state in [
        State::from([1.2, -2.0, 0.3, 0.0, 0.0, 0.0, 0.0]),
        State::from([-0.4, 0.7, 2.5, 0.0, 0.0, 0.0, 0.0]),
    ] {
        let (d_theta, radial) = controller.potential_terms(&state);
        let h = 1e-6;
        let shifted = |dx: f64, dy: f64, dtheta: f64| {
            let mut s = state;
            s[0] += dx;
            s[1] += dy;
            s[2] += dtheta;
            controller.potential(&s)
        };
        let numeric_theta = (shifted(0.0, 0.0, h) - shifted(0.0, 0.0, -h)) / (2.0 * h);
        let (c, s) = (state[state::YAW].cos(), state[state::YAW].sin());
        let numeric_radial =
            (shifted(h * c, h * s, 0.0) - shifted(-h * c, -h * s, 0.0)) / (2.0 * h);
        assert!(
            (d_theta - numeric_theta).abs() < 1e-8,
            "(75): {d_theta} vs {numeric_theta}"
        );
        assert!(
            (radial - numeric_radial).abs() < 1e-8,
            "(76): {radial} vs {numeric_radial}"
        );
    }
}

#[test]
fn eq_54_makes_the_rate_of_eq_51_equal_eq_57() {
    // Without the slowdown factor (k̂ = 0), (54) substituted in (53) gives (57):
    // α_r α̇_r/(α_m² − α_r²)² + k_v (v_ss − v_d) f_ss(α_r) = −k_r α_r f_ss(α_r)/(α_m² − α_r²)².
    let mut params = Params::table_i();
    params.c_z = 3.0 * params.r;
    let alpha_m = PI / 9.0;
    let mut gains = VelocityGains::table_i(alpha_m);
    gains.k_hat = 0.0;
    let target = VelocityTarget {
        speed: 0.7,
        heading: 0.0,
    };
    let controller =
        VelocityController::new(params, gains, alpha_m, target, &State::zeros()).unwrap();
    for (alpha_r, settled_speed) in [(0.1, 1.5), (-0.25, -0.3), (0.3, 0.7), (1e-9, 2.0)] {
        let rate = controller.pitch_reference_rate(alpha_r, settled_speed, 0.3);
        let barrier = alpha_m * alpha_m - alpha_r * alpha_r;
        let f = f_ss(&params, alpha_r, 0.0);
        let lyapunov_rate =
            alpha_r * rate / (barrier * barrier) + gains.k_v * (settled_speed - target.speed) * f; // (53)
        let printed_57 = -gains.k_r * alpha_r * f / (barrier * barrier);
        let scale = (alpha_r * rate / (barrier * barrier))
            .abs()
            .max(printed_57.abs())
            .max(1e-300);
        assert!(
            (lyapunov_rate - printed_57).abs() <= 1e-9 * scale,
            "α_r = {alpha_r}: {lyapunov_rate} vs {printed_57}"
        );
        assert!(printed_57 <= 0.0);
    }
    // With the slowdown factor the rate shrinks by exp(−k̂|α̇|) and keeps its sign.
    let slowed = VelocityController::new(
        params,
        VelocityGains::table_i(alpha_m),
        alpha_m,
        target,
        &State::zeros(),
    )
    .unwrap();
    let (fast, slow) = (
        controller.pitch_reference_rate(0.1, 1.5, 0.03),
        slowed.pitch_reference_rate(0.1, 1.5, 0.03),
    );
    assert!((slow - fast * (-100.0f64 * 0.03).exp()).abs() < 1e-12 * fast.abs());
}

#[test]
fn lqr_spends_at_most_half_the_peak_torque_and_a_quarter_of_the_effort_of_the_paper_on_fig_3() {
    let results = run_scenario(&lqr()).unwrap();
    for setup in ["fig3-cz-R", "fig3-cz-3R"] {
        let paper = results.iter().find(|r| r.run.name == setup).unwrap();
        let baseline = results
            .iter()
            .find(|r| r.run.name == format!("lqr-{setup}"))
            .unwrap();
        let (peak, effort) = (
            baseline.metrics.max_abs_torque_nm / paper.metrics.max_abs_torque_nm,
            baseline.metrics.control_effort / paper.metrics.control_effort,
        );
        println!("{setup}: LQR/paper peak torque {peak:.3}, effort {effort:.3}");
        assert!(peak <= 0.5, "{setup}: peak torque ratio {peak}");
        assert!(effort <= 0.25, "{setup}: effort ratio {effort}");
    }
}

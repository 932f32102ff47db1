//! The parking law (`wip_control::parking`) on the full model: the claims of
//! the position issue from Fig. 7's start and what a biased gyro does to it
//! (the sweep over many starts is tested in `wip-cli`, `tests/sweep.rs`).

use wip_control::controller::SampledController;
use wip_control::parking::{body_frame, ParkingController, ParkingGains};
use wip_control::position::polar;
use wip_dynamics::{state, Params, State};
use wip_sim::controller::ControllerSpec;
use wip_sim::run::{run, run_scenario, RunResult};
use wip_sim::scenario::{position, FIG7_ALPHA_MAX};

fn by_name<'a>(results: &'a [RunResult], name: &str) -> &'a RunResult {
    results.iter().find(|r| r.run.name == name).unwrap()
}

#[test]
fn position_new_parks_within_the_bounds_of_the_issue_from_fig_7_start() {
    let results = run_scenario(&position()).unwrap();
    let paper = by_name(&results, "position-paper");
    let new = by_name(&results, "position-new");
    let approach = new.metrics.approach().unwrap();
    // ρ(35 s) < 1 mm and ρ < 1 cm by 20 s.
    assert_eq!(approach.rho_at_35_s, Some(approach.rho_final));
    assert!(
        approach.rho_final < 1e-3,
        "ρ(35 s) = {}",
        approach.rho_final
    );
    let below = approach.below_1_cm_from_s.unwrap();
    assert!(below <= 20.0, "ρ < 0.01 m only from {below} s");
    assert!(
        new.metrics.max_abs_alpha_rad <= FIG7_ALPHA_MAX,
        "max |α| = {}",
        new.metrics.max_abs_alpha_rad
    );
    // |α_r| ≤ α_max at every sample (the metric is over every sample).
    assert!(new.metrics.max_abs_alpha_reference_rad <= FIG7_ALPHA_MAX);
    // The smooth start: a peak torque within a quarter of the paper law's,
    // and no more effort than it spends.
    let budget = 0.25 * paper.metrics.max_abs_torque_nm;
    assert!(
        new.metrics.max_abs_torque_nm <= budget,
        "max |τ| = {} N m > a quarter of the paper's {} N m",
        new.metrics.max_abs_torque_nm,
        paper.metrics.max_abs_torque_nm
    );
    assert!(
        new.metrics.control_effort <= paper.metrics.control_effort,
        "effort {} > the paper's {}",
        new.metrics.control_effort,
        paper.metrics.control_effort
    );
    // The paper's law, for contrast, is still 0.4 m away.
    let paper_rho = paper.metrics.approach().unwrap().rho_final;
    assert!(paper_rho > 0.3, "paper ρ(35 s) = {paper_rho}");
}

#[test]
fn the_first_sample_does_not_step_the_pitch_reference() {
    let run = position().runs.remove(1);
    let ControllerSpec::Parking { gains, alpha_max } = run.controller else {
        panic!("position-new runs the parking law");
    };
    let params = Params::table_i();
    // Tilted and moving at the first sample: the reference starts at the
    // measured pitch, and moves by less than ω_s² Δα T² per sample after.
    let mut start = run.initial;
    start[state::PITCH] = 0.02;
    let mut controller = ParkingController::new(params, gains, alpha_max).unwrap();
    let period = 0.005;
    let first = controller.update(0.0, &start, period).unwrap();
    assert_eq!(first.pitch_reference, 0.02);
    let second = controller.update(period, &start, period).unwrap();
    let step = (second.pitch_reference - first.pitch_reference).abs();
    let bound = gains.pitch_filter * gains.pitch_filter * 2.0 * alpha_max * period * period;
    assert!(
        step <= bound,
        "the reference moved {step} rad in one sample (bound {bound})"
    );
    // Without the filter (ω_s at its bound √k_a) the same start demands far
    // more of the lower level in its first sample.
    let mut sharp = gains;
    sharp.pitch_filter = sharp.k_a.sqrt();
    let mut fast = ParkingController::new(params, sharp, alpha_max).unwrap();
    let smooth_torque = first.torques.amax();
    let sharp_torque = fast.update(0.0, &start, period).unwrap().torques.amax();
    assert!(
        sharp_torque > 2.0 * smooth_torque,
        "first-sample torque {sharp_torque} N m unfiltered against {smooth_torque} N m"
    );
}

/// The Fig. 7 run of the parking law with a gyro bias as the only imperfection.
fn with_gyro_bias(adaptation: f64) -> f64 {
    let mut new = position().runs.remove(1);
    let ControllerSpec::Parking { ref mut gains, .. } = new.controller else {
        panic!("position-new runs the parking law");
    };
    gains.adaptation = adaptation;
    // A consumer gyro's residual zero-rate offset, 0.5 °/s.
    new.simulation.imperfections.noise.pitch_rate_bias = 0.0087;
    run(&new).unwrap().metrics.approach().unwrap().rho_final
}

#[test]
fn adaptation_removes_the_offset_a_gyro_bias_leaves() {
    let adapted = with_gyro_bias(ParkingGains::default_gains().adaptation);
    let fixed = with_gyro_bias(0.0);
    // Without δ̂ the bias holds O about δ/(k_e k_ρ + k_p) ≈ 7 mm off the goal.
    assert!(fixed > 5e-3, "without adaptation ρ(35 s) = {fixed}");
    assert!(adapted < 1e-3, "with adaptation ρ(35 s) = {adapted}");
}

#[test]
fn body_frame_coordinates_satisfy_rho_squared_and_the_kinematics_of_p1() {
    let state: State = State::from([1.2, -0.7, 0.9, 0.0, 0.0, 0.4, 0.3]);
    let (d, l) = body_frame(&state);
    let rho = polar(&state).0;
    assert!((d * d + l * l - rho * rho).abs() < 1e-12);
    // ḋ = v − θ̇ l and l̇ = θ̇ d (P1), against a central difference along the
    // kinematics ẋ = v cos θ, ẏ = v sin θ, θ̇.
    let h = 1e-6;
    let step = |sign: f64| {
        let mut s = state;
        s[state::X_O] += sign * h * state[state::SPEED] * state[state::YAW].cos();
        s[state::Y_O] += sign * h * state[state::SPEED] * state[state::YAW].sin();
        s[state::YAW] += sign * h * state[state::YAW_RATE];
        body_frame(&s)
    };
    let (plus, minus) = (step(1.0), step(-1.0));
    let d_rate = (plus.0 - minus.0) / (2.0 * h);
    let l_rate = (plus.1 - minus.1) / (2.0 * h);
    assert!((d_rate - (state[state::SPEED] - state[state::YAW_RATE] * l)).abs() < 1e-8);
    assert!((l_rate - state[state::YAW_RATE] * d).abs() < 1e-8);
}

#[test]
fn references_derivatives_match_finite_differences_along_the_motion() {
    let mut params = Params::table_i();
    params.c_z = 2.0 * params.r;
    let controller =
        ParkingController::new(params, ParkingGains::default_gains(), FIG7_ALPHA_MAX).unwrap();
    for state in [
        State::from([1.2, -0.7, 0.9, 0.0, 0.0, 0.4, 0.3]),
        State::from([-0.03, 0.01, -2.0, 0.0, 0.0, -0.05, 0.2]),
        State::from([4.0, 3.0, 0.1, 0.0, 0.0, 0.3, -0.1]),
    ] {
        let speed = state[state::SPEED];
        let r = controller.references(&state, speed);
        let h = 1e-6;
        let at = |sign: f64| {
            let mut s = state;
            s[state::X_O] += sign * h * speed * state[state::YAW].cos();
            s[state::Y_O] += sign * h * speed * state[state::YAW].sin();
            s[state::YAW] += sign * h * state[state::YAW_RATE];
            controller.references(&s, speed)
        };
        let (plus, minus) = (at(1.0), at(-1.0));
        let speed_rate = (plus.speed - minus.speed) / (2.0 * h);
        let yaw_rate = (plus.yaw_rate - minus.yaw_rate) / (2.0 * h);
        assert!(
            (speed_rate - r.speed_derivative).abs() < 1e-6,
            "{state:?}: {speed_rate} vs {}",
            r.speed_derivative
        );
        assert!(
            (yaw_rate - r.yaw_rate_derivative).abs() < 1e-5 * (1.0 + yaw_rate.abs()),
            "{state:?}: {yaw_rate} vs {}",
            r.yaw_rate_derivative
        );
        assert!(r.yaw_rate.abs() <= ParkingGains::default_gains().turn_rate / 2.0);
    }
}

#[test]
fn bad_gains_and_a_centre_of_mass_on_the_axle_are_errors_naming_the_value() {
    let params = Params::table_i();
    let mut gains = ParkingGains::default_gains();
    gains.fade_radius = 0.0;
    let error = ParkingController::new(params, gains, FIG7_ALPHA_MAX).unwrap_err();
    assert!(error.to_string().contains("fade_radius"), "{error}");
    let mut gains = ParkingGains::default_gains();
    gains.max_offset_fraction = 1.0;
    let error = ParkingController::new(params, gains, FIG7_ALPHA_MAX).unwrap_err();
    assert!(error.to_string().contains("max_offset_fraction"), "{error}");
    let mut gains = ParkingGains::default_gains();
    gains.pitch_filter = 1.01 * gains.k_a.sqrt();
    let error = ParkingController::new(params, gains, FIG7_ALPHA_MAX).unwrap_err();
    assert!(error.to_string().contains("pitch_filter"), "{error}");
    assert!(error.to_string().contains("sqrt(k_a)"), "{error}");
    let error = ParkingController::new(params, ParkingGains::default_gains(), 2.0).unwrap_err();
    assert!(error.to_string().contains("alpha_max"), "{error}");
    let mut flat = params;
    flat.c_z = 0.0;
    let error =
        ParkingController::new(flat, ParkingGains::default_gains(), FIG7_ALPHA_MAX).unwrap_err();
    assert!(error.to_string().contains("c_z"), "{error}");
}

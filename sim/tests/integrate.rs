//! The integrators on the generated dynamics: accuracy order, energy
//! conservation at zero torque, and errors on bad settings and divergence.

use nalgebra::SVector;
use wip_dynamics::InvalidValue;
use wip_dynamics::{state_derivative, total_energy, Params, State};
use wip_sim::integrate::{rk4, DormandPrince, IntegrateError};

fn free_motion() -> impl FnMut(f64, &State) -> State {
    let p = Params::table_i();
    let zero = SVector::<f64, 2>::zeros();
    move |_, x| state_derivative(&p, x, &zero)
}

fn tumbling_start() -> State {
    // Pitched, pitching, rolling forward and turning: every coupling of f is active.
    State::from([0.0, 0.0, 0.0, 0.3, 0.5, 1.0, 0.4])
}

#[test]
fn adaptive_integrator_conserves_energy_at_zero_torque() {
    let p = Params::table_i();
    let x0 = tumbling_start();
    let (x1, stats) = DormandPrince::with_tolerance(1e-10)
        .integrate(&mut free_motion(), 0.0, x0, 10.0)
        .unwrap();
    let drift = (total_energy(&p, &x1) - total_energy(&p, &x0)).abs() / total_energy(&p, &x0).abs();
    println!("relative energy drift over 10 s at tolerance 1e-10: {drift:e} ({stats:?})");
    assert!(drift < 1e-8, "relative energy drift {drift:e}");
    // The motion is not trivial: the body fell through the bottom and swung.
    assert!((x1 - x0).norm() > 1.0);
}

#[test]
fn rk4_and_dormand_prince_reach_their_orders_on_an_oscillator() {
    // x'' = -x from (1, 0): the exact solution is (cos t, -sin t).
    let mut oscillator = |_: f64, x: &SVector<f64, 2>| SVector::<f64, 2>::new(x[1], -x[0]);
    let start = SVector::<f64, 2>::new(1.0, 0.0);
    let exact = SVector::<f64, 2>::new(2f64.cos(), -(2f64.sin()));
    let error = |h: f64, rhs: &mut dyn FnMut(f64, &SVector<f64, 2>) -> SVector<f64, 2>| {
        let mut f = |t: f64, x: &SVector<f64, 2>| rhs(t, x);
        (rk4(&mut f, 0.0, start, 2.0, h).unwrap() - exact).norm()
    };
    let ratio = error(0.02, &mut oscillator) / error(0.01, &mut oscillator);
    println!("RK4 error ratio when halving the step: {ratio}");
    assert!(
        (15.0..17.0).contains(&ratio),
        "ratio {ratio}, expected about 16"
    );
    let (end, stats) = DormandPrince::with_tolerance(1e-10)
        .integrate(&mut oscillator, 0.0, start, 2.0)
        .unwrap();
    assert!(
        (end - exact).norm() < 1e-8,
        "error {:e} ({stats:?})",
        (end - exact).norm()
    );
}

#[test]
fn bad_settings_are_named() {
    let x0 = tumbling_start();
    match DormandPrince::with_tolerance(0.0).integrate(&mut free_motion(), 0.0, x0, 1.0) {
        Err(IntegrateError::InvalidSetting(InvalidValue { name, .. })) => {
            assert_eq!(name, "relative_tolerance")
        }
        other => panic!("{other:?}"),
    }
    let error = rk4(&mut free_motion(), 0.0, x0, 1.0, -0.1).unwrap_err();
    assert!(error.to_string().contains("`step`"), "{error}");
}

#[test]
fn divergence_reports_time_and_state() {
    // ẋ = x² from x = 1 blows up at t = 1.
    let mut blow_up = |_: f64, x: &SVector<f64, 1>| SVector::<f64, 1>::new(x[0] * x[0]);
    let start = SVector::<f64, 1>::new(1.0);
    let error = rk4(&mut blow_up, 0.0, start, 2.0, 0.01).unwrap_err();
    match &error {
        IntegrateError::Diverged { time, state } => assert!(
            *time > 0.5 && *time < 2.0 && state[0].is_finite(),
            "{error}"
        ),
        other => panic!("{other:?}"),
    }
    let adaptive = DormandPrince::with_tolerance(1e-8)
        .integrate(&mut blow_up, 0.0, start, 2.0)
        .unwrap_err();
    assert!(
        matches!(
            adaptive,
            IntegrateError::StepTooSmall { .. } | IntegrateError::Diverged { .. }
        ),
        "{adaptive:?}"
    );
    assert!(adaptive.to_string().contains("t = "), "{adaptive}");
}

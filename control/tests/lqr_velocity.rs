//! The LQR baseline's shaping: the smooth speed reference, the steady-ramp
//! feedforward and the anti-windup of its speed integral.

use core::f64::consts::PI;

use nalgebra::SVector;
use wip_control::controller::SampledController;
use wip_control::lqr_velocity::{LqrVelocityController, LqrWeights, JERK_TIME};
use wip_control::velocity::VelocityTarget;
use wip_dynamics::{state, Model, Params, State};

const PERIOD: f64 = 1e-3;

fn controller(speed: f64) -> LqrVelocityController {
    let target = VelocityTarget {
        speed,
        heading: 0.0,
    };
    LqrVelocityController::new(
        &Params::table_i(),
        LqrWeights::default_weights(),
        target,
        PI / 9.0,
        PERIOD,
    )
    .unwrap()
}

#[test]
fn the_speed_reference_is_limited_in_acceleration_and_jerk_and_lands_on_the_target() {
    let mut lqr = controller(7.0);
    let (limit, jerk) = (lqr.acceleration_limit(), lqr.jerk_limit());
    assert!((jerk * JERK_TIME - limit).abs() < 1e-12 * limit);
    let at_rest = State::zeros();
    let (mut previous_speed, mut previous_acceleration) = (0.0, 0.0);
    let mut arrived = None;
    for k in 0..20_000 {
        lqr.update(k as f64 * PERIOD, &at_rest, PERIOD).unwrap();
        let (speed, acceleration) = lqr.speed_reference();
        assert!(
            acceleration.abs() <= limit * (1.0 + 1e-12),
            "a_ref = {acceleration}"
        );
        let step = (acceleration - previous_acceleration).abs();
        assert!(step <= jerk * PERIOD * (1.0 + 1e-9), "jerk step {step}");
        assert!(speed >= previous_speed - 1e-15, "v_ref went back");
        assert!(speed <= 7.0, "v_ref overshot: {speed}");
        if speed == 7.0 && arrived.is_none() {
            arrived = Some(k);
        }
        (previous_speed, previous_acceleration) = (speed, acceleration);
    }
    // A trapezoid in acceleration: 7 m/s at a_max, plus one jerk time.
    let arrived = arrived.expect("v_ref reached 7 m/s") as f64 * PERIOD;
    let ideal = 7.0 / limit + JERK_TIME;
    assert!(
        (arrived - ideal).abs() < 0.05 * ideal,
        "arrived at {arrived} s, ideal {ideal} s"
    );
    assert_eq!(lqr.speed_reference(), (7.0, 0.0));
}

#[test]
fn the_ramp_feedforward_holds_a_steady_acceleration_on_the_model() {
    let lqr = controller(0.0);
    let (pitch_per_acceleration, torque_per_acceleration) = lqr.ramp_feedforward();
    let model = Model::new(&Params::table_i()).unwrap();
    // At a small acceleration the linearization's ramp is the model's to
    // first order: α̈ ≈ 0 and v̇ ≈ a, with errors of order a².
    for acceleration in [1e-3, 1e-2] {
        let mut ramp = State::zeros();
        ramp[state::PITCH] = pitch_per_acceleration * acceleration;
        let torques = SVector::<f64, 2>::repeat(torque_per_acceleration * acceleration);
        let rate = model.state_derivative(&ramp, &torques);
        let speed_error = (rate[state::SPEED] - acceleration).abs() / acceleration;
        let pitch_acceleration = rate[state::PITCH_RATE].abs();
        assert!(
            speed_error < 50.0 * acceleration,
            "v̇ off by {speed_error} relative"
        );
        assert!(
            pitch_acceleration < 50.0 * acceleration * acceleration,
            "α̈ = {pitch_acceleration}"
        );
    }
    // Leaning forward accelerates forward, and the wheels push forward too.
    assert!(pitch_per_acceleration > 0.0 && torque_per_acceleration > 0.0);
}

#[test]
fn the_speed_integral_is_held_while_a_wheel_saturates() {
    // Tilted 10° and rolling 1 m/s too fast: the command saturates at 5 N m.
    let mut tilted = State::zeros();
    tilted[state::PITCH] = PI / 18.0;
    tilted[state::SPEED] = 1.0;
    let mut limited = controller(0.0).with_torque_limit(5.0).unwrap();
    let mut free = controller(0.0);
    for k in 0..50 {
        let time = k as f64 * PERIOD;
        let output = limited.update(time, &tilted, PERIOD).unwrap();
        assert!(
            output.torques.iter().all(|t| t.abs() <= 5.0),
            "{:?}",
            output.torques
        );
        free.update(time, &tilted, PERIOD).unwrap();
    }
    assert_eq!(limited.speed_integral(), 0.0);
    assert!(free.speed_integral() > 0.0, "∫ = {}", free.speed_integral());
    // The limit also lowers the ramp's acceleration: its feedforward keeps
    // within half of it.
    let (_, torque_per_acceleration) = limited.ramp_feedforward();
    assert!(limited.acceleration_limit() * torque_per_acceleration <= 2.5 * (1.0 + 1e-12));
    assert!(controller(0.0).with_torque_limit(0.0).is_err());
    let error = controller(0.0).with_torque_limit(f64::NAN).unwrap_err();
    assert!(error.to_string().contains("lqr.torque_limit"), "{error}");
}

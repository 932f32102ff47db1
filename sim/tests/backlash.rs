//! The gears' backlash against checks of its own: the energy of the robot
//! with its free rotors and its teeth conserved without losses and changed
//! by exactly the motors', the friction's and the teeth's power with them;
//! a tight, stiff gear that behaves as the general model's rigid one; and a
//! closed loop on the Balboa through the play.

use std::path::Path;

use nalgebra::SVector;
use wip_dynamics::{state, Dynamics, State, Torques};
use wip_sim::integrate::rk4;
use wip_sim::plant::{Backlash, Drive, Friction, Gear, GearState, GearedState, Plant};
use wip_sim::robot::{robot_from_file, Robot};
use wip_sim::run::run;
use wip_sim::scenario::from_toml;

fn balboa() -> Robot {
    robot_from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/balboa.toml")).unwrap()
}

/// The Balboa's plant (its voltage drive) with `friction` and the gear
/// `backlash`.
fn balboa_plant(backlash: &Backlash, friction: Friction) -> (Plant, Gear) {
    let robot = balboa();
    let gear = backlash.gear(&robot.params).unwrap();
    let plant = Plant::new(robot.params, f64::INFINITY, friction, robot.drive)
        .unwrap()
        .with_gear(Some(gear));
    (plant, gear)
}

/// A start with the right tooth in contact, the left rotor inside its gap,
/// both rotors running ahead of their wheels.
fn start(gear: &Gear) -> (State, GearState) {
    let x = State::from_column_slice(&[0.0, 0.0, 0.0, 0.05, 0.4, 0.1, 0.3]);
    let mut rotors = gear.centred(&x);
    rotors.lead = [0.6 * gear.play, 0.1 * gear.play];
    rotors.rotor_rate[0] += 40.0;
    rotors.rotor_rate[1] -= 25.0;
    (x, rotors)
}

#[test]
fn without_losses_the_energy_of_the_robot_its_rotors_and_its_teeth_is_conserved() {
    let backlash = Backlash {
        play: 0.035,
        contact_frequency: 50.0,
        damping_ratio: 0.0,
    };
    let (_, gear) = balboa_plant(&backlash, Friction::default());
    let (x, rotors) = start(&gear);
    let energy = |y: &GearedState| {
        let (x, rotors) = GearState::unpack(y);
        gear.total_energy(&x, &rotors)
    };
    let mut rhs = |_: f64, y: &GearedState| {
        let (x, rotors) = GearState::unpack(y);
        let rates = gear.rates(&x, &rotors, &[0.0; 2], &Torques::zeros());
        rates.packed()
    };
    let y0 = rotors.pack(&x);
    let (e0, kinetic) = (energy(&y0), {
        let decoupled = gear.decoupled.total_energy(&x);
        let resting = gear.decoupled.total_energy(&State::from_column_slice(&[
            0.0, 0.0, 0.0, 0.05, 0.0, 0.0, 0.0,
        ]));
        decoupled - resting + (energy(&y0) - decoupled)
    });
    // The right tooth parts and meets again, the left one meets its gear.
    let mut contacts = [0usize; 2];
    let mut y = y0;
    let mut touching = [true, false];
    let step = 1e-5;
    for k in 0..10_000 {
        y = rk4(&mut rhs, k as f64 * step, y, (k + 1) as f64 * step, step).unwrap();
        for j in 0..2 {
            let now = gear.penetration(y[7 + j]) != 0.0;
            if now && !touching[j] {
                contacts[j] += 1;
            }
            touching[j] = now;
        }
    }
    assert!(y[state::PITCH].abs() < 1.0, "the robot stayed up: {}", y[3]);
    assert!(
        contacts[0] >= 2 && contacts[1] >= 1,
        "each tooth met its gear: {contacts:?}"
    );
    let drift = (energy(&y) - e0).abs();
    assert!(
        drift < 1e-8 * kinetic,
        "energy {e0} J drifted by {drift:e} J over 0.1 s (kinetic {kinetic} J)"
    );
}

#[test]
fn the_energy_changes_by_the_motors_the_frictions_and_the_teeth_dampers_power() {
    let backlash = Backlash {
        play: 0.035,
        contact_frequency: 50.0,
        damping_ratio: 0.3,
    };
    let friction = Friction {
        viscous: 2e-4,
        coulomb: 3e-3,
        coulomb_rate: 0.5,
    };
    let (plant, gear) = balboa_plant(&backlash, friction);
    let Drive::Voltage(motor) = plant.drive else {
        panic!("Balboa is a voltage drive")
    };
    let (x, rotors) = start(&gear);
    let volts = Torques::new(2.0, -1.5);
    // The state and the work done on it: the motors' on their rotors
    // (τ_m ω, the stator on the body), the friction's at the axles
    // (τ_f (φ̇ − α̇)) and the dampers' (dissipated).
    let split = |y: &SVector<f64, 12>| GearState::unpack(&y.fixed_rows::<11>(0).into_owned());
    let mut rhs = |_: f64, y: &SVector<f64, 12>| {
        let (x, rotors) = split(y);
        let rates = plant.geared_rates(&gear, &x, &rotors, &volts);
        let motors: f64 = (0..2)
            .map(|j| {
                let current =
                    (volts[j] - motor.back_emf_constant * rotors.rotor_rate[j]) / motor.resistance;
                motor.torque_constant * current * rotors.rotor_rate[j]
            })
            .sum();
        let axle = gear.decoupled.axle_rates(&x);
        let friction_power: f64 = (0..2).map(|j| friction.torque(axle[j]) * axle[j]).sum();
        let mut out = SVector::<f64, 12>::zeros();
        out.fixed_rows_mut::<11>(0).copy_from(&rates.packed());
        out[11] = motors + friction_power - gear.damper_power(&x, &rotors);
        out
    };
    let mut y = SVector::<f64, 12>::zeros();
    y.fixed_rows_mut::<11>(0).copy_from(&rotors.pack(&x));
    let e0 = gear.total_energy(&x, &rotors);
    let mut dissipated = 0.0;
    let step = 1e-5;
    for k in 0..8_000 {
        y = rk4(&mut rhs, k as f64 * step, y, (k + 1) as f64 * step, step).unwrap();
        let (x, rotors) = split(&y);
        dissipated += gear.damper_power(&x, &rotors) * step;
    }
    let (x, rotors) = split(&y);
    let change = gear.total_energy(&x, &rotors) - e0;
    assert!(dissipated > 1e-6, "the dampers worked: {dissipated:e} J");
    assert!(
        (change - y[11]).abs() < 1e-7 * y[11].abs().max(dissipated),
        "energy change {change:e} J, work {:e} J",
        y[11]
    );
}

#[test]
fn a_tight_stiff_gear_moves_the_robot_as_the_general_models_rigid_gear() {
    let backlash = Backlash {
        play: 1e-6,
        contact_frequency: 1000.0,
        damping_ratio: 1.0,
    };
    let (plant, gear) = balboa_plant(&backlash, Friction::default());
    let rigid = Plant::new(
        balboa().params,
        f64::INFINITY,
        Friction::default(),
        plant.drive,
    )
    .unwrap();
    let volts = Torques::new(1.0, 0.6);
    let x0 = State::from_column_slice(&[0.0, 0.0, 0.0, 0.02, 0.0, 0.0, 0.0]);
    let mut rigid_rhs = |_: f64, x: &State| rigid.derivative(x, &volts);
    let mut geared_rhs = |_: f64, y: &GearedState| {
        let (x, rotors) = GearState::unpack(y);
        let rates = plant.geared_rates(&gear, &x, &rotors, &volts);
        rates.packed()
    };
    let step = 2e-6;
    let count = 50_000;
    let rigid_end = rk4(&mut rigid_rhs, 0.0, x0, count as f64 * step, step).unwrap();
    let geared_end = rk4(
        &mut geared_rhs,
        0.0,
        gear.centred(&x0).pack(&x0),
        count as f64 * step,
        step,
    )
    .unwrap();
    let (geared_x, _) = GearState::unpack(&geared_end);
    // Over 0.1 s the robot moved and tipped: the two agree to a small
    // fraction of that.
    let moved = (rigid_end - x0).norm();
    let apart = (geared_x - rigid_end).norm();
    assert!(moved > 0.05, "the robot moved: {moved}");
    assert!(
        apart < 2e-3 * moved,
        "the stiff gear's end {:?} differs from the rigid one's {:?} by {apart:e}",
        geared_x.as_slice(),
        rigid_end.as_slice()
    );
}

#[test]
fn the_balboa_balances_through_its_gears_play_and_the_play_shows_in_its_wheel_torques() {
    let robot = balboa();
    let p = &robot.params;
    let largest = 0.5 * p.m_b * p.g * p.c_z;
    let text = format!(
        "controller = \"lqr\"\nhorizon = 3.0\nsample_rate = 500.0\noutput_rate = 500.0\n[initial]\nalpha = 0.05\n[lqr]\nspeed = 0.3\nheading = 0.0\ntorque_weight = {}\n",
        1.0 / (largest * largest)
    );
    let mut scenario = from_toml(&text, "backlash").unwrap();
    scenario.set_robot(&robot, false).unwrap();
    let mut with_play = scenario.runs[0].clone();
    with_play.simulation.imperfections.backlash = Some(Backlash {
        play: 0.035,
        contact_frequency: 50.0,
        damping_ratio: 0.1,
    });
    let result = run(&with_play).unwrap();
    assert!(result.metrics.fault.is_none(), "{:?}", result.metrics.fault);
    let settled = result.samples.iter().filter(|s| s.time > 2.0);
    let largest_pitch = settled
        .map(|s| s.state[state::PITCH].abs())
        .fold(0.0, f64::max);
    assert!(
        largest_pitch < 0.05,
        "the robot stayed up: |α| up to {largest_pitch} rad"
    );
    // The play lags the speed loop: it overshoots its reference by more than
    // the rigid gear's run, which settles within 0.03 m/s by 3 s.
    let rigid = run(&scenario.runs[0]).unwrap();
    let speed_error = |samples: &[wip_sim::simulate::Sample]| {
        (samples.last().unwrap().state[state::SPEED] - 0.3).abs()
    };
    assert!(speed_error(&rigid.samples) < 0.03);
    assert!(speed_error(&result.samples) > 0.1);
    // Inside the gap the wheels feel no torque although the motors are
    // driven: some samples' wheel torques are exactly zero, none of the
    // rigid run's.
    let free = |samples: &[wip_sim::simulate::Sample]| {
        samples
            .iter()
            .skip(1)
            .filter(|s| s.torques[0] == 0.0 || s.torques[1] == 0.0)
            .count()
    };
    assert!(free(&result.samples) > 10, "{}", free(&result.samples));
    assert_eq!(free(&rigid.samples), 0);
}

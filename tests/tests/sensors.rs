//! The IMU's emitted reading and Jacobians (`imu`, `imu_jacobians`,
//! `imu_and_jacobians`) checked
//! three ways, like the dynamics: against Symbolica's evaluation of the derived
//! measurement model, against the independent rigid-body derivation of
//! `wip_tests::numeric` (differentiated by dual numbers), and by property tests.

use nalgebra::{SMatrix, SVector};
use proptest::prelude::*;
use wip_derive::lie::jacobian;
use wip_derive::sensors::{derive_sensors, with_dynamics};
use wip_derive::variables::{D_X, D_Z, INPUTS, STATE, TAU_L, TAU_R};
use wip_derive::Matrix;
use wip_dynamics::general::Params as GeneralParams;
use wip_dynamics::{state, ImuMount, Model, State, Torques};
use wip_tests::numeric;
use wip_tests::oracle::{evaluate, values, WorstCase};
use wip_tests::sampling::Sampler;
use wip_tests::symbolica_lock;

use crate::jacobians::{arbitrary_params, arbitrary_state};

fn random_mount(sampler: &mut Sampler) -> ImuMount {
    ImuMount::new(sampler.uniform(-0.5, 0.5), sampler.uniform(-1.0, 1.0)).unwrap()
}

fn random_input(sampler: &mut Sampler) -> Torques {
    Torques::new(sampler.uniform(-20.0, 20.0), sampler.uniform(-20.0, 20.0))
}

fn reading_vector(reading: &wip_dynamics::ImuReading) -> SVector<f64, 6> {
    SVector::<f64, 6>::from(reading.to_array())
}

/// The emitted `imu` and `imu_jacobians` against the rigid-body oracle at
/// 1000 random states, torques and mounts, half on the paper model and half
/// on general-model parameters drawn by `draw`: the worst relative differences
/// of the reading and of the Jacobians.
fn imu_against_the_rigid_body_oracle(
    seed: u64,
    draw: fn(&mut Sampler) -> GeneralParams,
) -> (WorstCase, WorstCase) {
    let mut sampler = Sampler::new(seed);
    let mut reading = WorstCase::new();
    let mut jacobians = WorstCase::new();
    for index in 0..1000 {
        let general = draw(&mut sampler);
        let p = general.paper();
        let x = sampler.state();
        let u = random_input(&mut sampler);
        let mount = random_mount(&mut sampler);
        let m = [mount.x, mount.z];
        // Half the points on the paper model, half on the general one.
        let (value, (by_state, by_input), composed, oracle) = if index % 2 == 0 {
            let paper = GeneralParams::from(p);
            (
                wip_dynamics::imu(&p, &mount, &x, &u),
                wip_dynamics::imu_jacobians(&p, &mount, &x, &u),
                wip_dynamics::imu_and_jacobians(&p, &mount, &x, &u),
                paper,
            )
        } else {
            (
                wip_dynamics::general::imu(&general, &mount, &x, &u),
                wip_dynamics::general::imu_jacobians(&general, &mount, &x, &u),
                wip_dynamics::general::imu_and_jacobians(&general, &mount, &x, &u),
                general,
            )
        };
        let expected = numeric::general_imu_reading(&oracle, m, &x, &u);
        reading.matrices("imu", &reading_vector(&value), &expected);
        reading.matrices(
            "imu_and_jacobians' reading",
            &reading_vector(&composed.0),
            &expected,
        );
        let (a, b) = numeric::general_imu_jacobians(&oracle, m, &x, &u);
        jacobians.matrices("dh/dx", &by_state, &a);
        jacobians.matrices("dh/du", &by_input, &b);
        // imu_jacobians is imu_and_jacobians without the reading.
        assert_eq!((composed.1, composed.2), (by_state, by_input));
    }
    (reading, jacobians)
}

#[test]
fn imu_equals_the_independent_rigid_body_derivation_at_1000_random_points() {
    // The body's offsets c_x and I_xz, without rotors.
    let (reading, jacobians) =
        imu_against_the_rigid_body_oracle(23, Sampler::general_params_without_rotors);
    report_and_bound("imu", &reading, 1e-12, &jacobians);
}

/// Prints the worst differences and asserts the reading's bound and the
/// Jacobians' 1e-9.
fn report_and_bound(label: &str, reading: &WorstCase, bound: f64, jacobians: &WorstCase) {
    println!(
        "{label} against the rigid-body derivation, 1000 points: reading {:e} ({}), Jacobians {:e} ({})",
        reading.relative, reading.what, jacobians.relative, jacobians.what
    );
    assert!(
        reading.relative <= bound,
        "{:e} at {}",
        reading.relative,
        reading.what
    );
    assert!(
        jacobians.relative <= 1e-9,
        "{:e} at {}",
        jacobians.relative,
        jacobians.what
    );
}

#[test]
fn imu_with_geared_rotors_equals_the_rigid_body_derivation_at_1000_random_points() {
    // With rotors whose reflected inertia is up to 30 times the wheel's, the
    // reduced mass matrix is worse conditioned and the small lateral specific
    // force (a difference of terms of order g) carries the solve's rounding:
    // measured, its worst entry agrees to 8.4e-13 relative at this seed and
    // to 2.1e-12 at seed 23 (5e-15 m/s² absolute on 2.6e-3 m/s²), so the
    // bound here is 1e-11: the reading's rounding at this conditioning, not a
    // modelling difference (a wrong rotor is 1e-3 off, see
    // `the_rotor_oracle_catches_the_reflected_inertia_shortcut`).
    let (reading, jacobians) = imu_against_the_rigid_body_oracle(24, Sampler::general_params);
    report_and_bound("imu with rotors", &reading, 1e-11, &jacobians);
}

#[test]
fn imu_and_its_jacobians_equal_symbolica_evaluation_at_200_random_points() {
    let guard = symbolica_lock();
    let model = wip_tests::paper(&guard);
    let sensors = derive_sensors(model).unwrap();
    let entries: Vec<_> = sensors
        .angular_velocity
        .entries()
        .iter()
        .chain(sensors.specific_force.entries())
        .map(|e| with_dynamics(model, e).unwrap())
        .collect();
    let column = Matrix::column(entries);
    let (by_state, by_input) = (jacobian(&column, &STATE), jacobian(&column, &INPUTS));
    let mut sampler = Sampler::new(2023);
    let mut worst = WorstCase::new();
    // The composed kernel has two forms, in the versine within 25.8° of the
    // upright (cos α ≥ 0.9) and in cos α beyond: the points cover both.
    let mut near_upright = 0;
    for _ in 0..200 {
        let p = sampler.params();
        let x = sampler.state();
        if x[state::PITCH].cos() >= 0.9 {
            near_upright += 1;
        }
        let u = random_input(&mut sampler);
        let mount = random_mount(&mut sampler);
        let at = values(
            &GeneralParams::from(p),
            &x,
            &[(TAU_R, u[0]), (TAU_L, u[1]), (D_X, mount.x), (D_Z, mount.z)],
        );
        let reference = SVector::<f64, 6>::from_fn(|i, _| evaluate(column.get(i, 0), &at));
        let a = SMatrix::<f64, 6, 7>::from_fn(|i, j| evaluate(by_state.get(i, j), &at));
        let b = SMatrix::<f64, 6, 2>::from_fn(|i, j| evaluate(by_input.get(i, j), &at));
        let reading = wip_dynamics::imu(&p, &mount, &x, &u);
        worst.matrices("imu", &reading_vector(&reading), &reference);
        let (h_x, h_u) = wip_dynamics::imu_jacobians(&p, &mount, &x, &u);
        worst.matrices("dh/dx", &h_x, &a);
        worst.matrices("dh/du", &h_u, &b);
        let composed = wip_dynamics::imu_and_jacobians(&p, &mount, &x, &u);
        worst.matrices(
            "imu_and_jacobians' reading",
            &reading_vector(&composed.0),
            &reference,
        );
        assert_eq!((composed.1, composed.2), (h_x, h_u));
        let model = Model::new(&p).unwrap();
        assert_eq!(model.imu(&mount, &x, &u), reading);
        assert_eq!(model.imu_jacobians(&mount, &x, &u), (h_x, h_u));
        assert_eq!(model.imu_and_jacobians(&mount, &x, &u), composed);
    }
    println!(
        "imu against Symbolica, 200 points ({near_upright} within 25.8 degrees of the upright): {:e} ({})",
        worst.relative, worst.what
    );
    assert!(
        (20..=180).contains(&near_upright),
        "{near_upright} of 200 points near the upright: both forms must be checked"
    );
    assert!(
        worst.relative <= 1e-9,
        "{:e} at {}",
        worst.relative,
        worst.what
    );
}

#[test]
fn upright_at_rest_with_zero_torque_the_imu_reads_zero_rate_and_g() {
    let mut sampler = Sampler::new(6050);
    for _ in 0..100 {
        let p = sampler.params();
        let mount = random_mount(&mut sampler);
        let reading = wip_dynamics::imu(&p, &mount, &State::zeros(), &Torques::zeros());
        let expected = SVector::<f64, 6>::new(0.0, 0.0, 0.0, 0.0, 0.0, p.g);
        assert!(
            (reading_vector(&reading) - expected).amax() <= 1e-12 * p.g,
            "{reading:?} at {mount:?}"
        );
        // The general model balances at its upright pitch, where the IMU, tilted
        // with the body, reads gravity in B.
        let general = sampler.general_params();
        let pitch = wip_dynamics::general::upright_pitch(&general);
        let mut x = State::zeros();
        x[state::PITCH] = pitch;
        let reading = wip_dynamics::general::imu(&general, &mount, &x, &Torques::zeros());
        let expected = SVector::<f64, 6>::new(
            0.0,
            0.0,
            0.0,
            -general.g * pitch.sin(),
            0.0,
            general.g * pitch.cos(),
        );
        assert!(
            (reading_vector(&reading) - expected).amax() <= 1e-12 * general.g,
            "{reading:?} at {mount:?}, pitch {pitch}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// Moving the IMU by Δ on the rigid body changes the gyro not at all and
    /// the accelerometer by ω̇ × Δ + ω × (ω × Δ), with ω̇ from the dynamics.
    #[test]
    fn proptest_moving_the_imu_adds_only_the_rigid_body_terms(
        p in arbitrary_params(), x in arbitrary_state(),
        tau_r in -50.0f64..50.0, tau_l in -50.0f64..50.0,
        a in (-0.5f64..0.5, -1.0f64..1.0), b in (-0.5f64..0.5, -1.0f64..1.0),
    ) {
        let u = Torques::new(tau_r, tau_l);
        let first = wip_dynamics::imu(&p, &ImuMount::new(a.0, a.1).unwrap(), &x, &u);
        let second = wip_dynamics::imu(&p, &ImuMount::new(b.0, b.1).unwrap(), &x, &u);
        prop_assert_eq!(first.angular_velocity, second.angular_velocity);
        let rate = wip_dynamics::state_derivative(&p, &x, &u);
        let (s, c) = x[state::PITCH].sin_cos();
        let (alpha_dot, theta_dot) = (x[state::PITCH_RATE], x[state::YAW_RATE]);
        let (alpha_ddot, theta_ddot) = (rate[state::PITCH_RATE], rate[state::YAW_RATE]);
        let omega = first.angular_velocity;
        let omega_rate = nalgebra::Vector3::new(
            -theta_ddot * s - theta_dot * alpha_dot * c,
            alpha_ddot,
            theta_ddot * c - theta_dot * alpha_dot * s,
        );
        let delta = nalgebra::Vector3::new(b.0 - a.0, 0.0, b.1 - a.1);
        let expected = first.specific_force + omega_rate.cross(&delta) + omega.cross(&omega.cross(&delta));
        let scale = 1.0 + first.specific_force.amax() + expected.amax();
        prop_assert!((second.specific_force - expected).amax() <= 1e-12 * scale,
            "{:?} vs {:?}", second.specific_force, expected);
    }

    /// The mount is refused, naming the coordinate, when it is not finite or
    /// farther than 10 m from O.
    #[test]
    fn proptest_a_mount_outside_its_range_is_refused(x in prop::num::f64::ANY, z in -1.0f64..1.0) {
        let accepted = x.is_finite() && x.abs() <= 10.0;
        match ImuMount::new(x, z) {
            Ok(mount) => prop_assert!(accepted && mount.x == x),
            Err(error) => {
                prop_assert!(!accepted);
                prop_assert_eq!(error.name, "x");
                prop_assert!(error.to_string().contains("accepted values are finite"));
            }
        }
    }
}

#[test]
fn sensor_checks_hold_and_fail_on_a_mutated_body_rate() {
    let guard = symbolica_lock();
    let model = wip_tests::paper(&guard);
    let checks = wip_verify::sensors::checks(model).unwrap();
    assert_eq!(checks.len(), 6);
    for check in &checks {
        assert_eq!(check.verdict, wip_verify::Verdict::Matches, "{}", check.id);
    }
    // The body's yaw-rate component with the wrong sign: the gyro's identity
    // must fail (the accelerometer is derived from the orientation, not from it).
    let mut mutated = model.clone();
    let flipped = -mutated.body_angular_velocity.get(2, 0);
    mutated.body_angular_velocity.set(2, 0, flipped);
    let checks = wip_verify::sensors::checks(&mutated).unwrap();
    let gyro = checks.iter().find(|c| c.id == "sensors.gyro").unwrap();
    assert_eq!(gyro.verdict, wip_verify::Verdict::Fails);
}

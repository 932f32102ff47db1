//! Every controller of the crate, behind its safety layer, runs a whole
//! closed loop without one heap allocation in `update`: a counting global
//! allocator sees every allocation of this test binary, and counts each on
//! the thread that makes it, so that a test reads its own thread's count
//! while the harness runs the others beside it.
//!
//! The plant is integrated here by a small RK4 on `wip-dynamics` (the
//! simulator lives in `wip-sim`), at the built-in rates of Figs. 3 and 7.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::f64::consts::PI;

use wip_control::controller::SampledController;
use wip_control::lqr_velocity::{LqrVelocityController, LqrWeights};
use wip_control::parking::{ParkingController, ParkingGains};
use wip_control::position::{
    largest_feasible_k_sigma, largest_feasible_k_sigma_for, PositionController, PositionGains,
};
use wip_control::safety::{SafetyLayer, SafetyLimits};
use wip_control::velocity::{VelocityController, VelocityGains, VelocityTarget};
use wip_dynamics::{general, state_derivative, Params, State, Torques};

/// Counts allocations and reallocations, then defers to the system allocator.
struct Counting;

thread_local! {
    /// The allocations and reallocations this thread has made. A `const`
    /// initializer and no destructor: reading it never allocates.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// Counts one allocation on the calling thread (none during its teardown,
/// when its counter is gone).
fn count_one() {
    let _ = ALLOCATIONS.try_with(|count| count.set(count.get() + 1));
}

/// The calling thread's allocations so far.
fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

// SAFETY: every call is forwarded unchanged to `System`, which upholds the
// `GlobalAlloc` contract; the counter has no effect on the memory handed out.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        // SAFETY: forwarded with the caller's layout.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count_one();
        // SAFETY: forwarded with the caller's layout.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, pointer: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one();
        // SAFETY: forwarded with the caller's pointer, layout and size.
        unsafe { System.realloc(pointer, layout, new_size) }
    }
    unsafe fn dealloc(&self, pointer: *mut u8, layout: Layout) {
        // SAFETY: forwarded with the caller's pointer and layout.
        unsafe { System.dealloc(pointer, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn rk4(derivative: &dyn Fn(&State, &Torques) -> State, x: &State, u: &Torques, h: f64) -> State {
    let f = |x: &State| derivative(x, u);
    let k1 = f(x);
    let k2 = f(&(x + k1 * (h / 2.0)));
    let k3 = f(&(x + k2 * (h / 2.0)));
    let k4 = f(&(x + k3 * h));
    x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

/// Runs `controller` for `samples` samples of `period` from `initial`;
/// returns the allocations counted inside `update` and the samples run.
fn allocations_in_updates<C: SampledController>(
    params: &Params,
    controller: &mut SafetyLayer<C>,
    initial: State,
    period: f64,
    samples: usize,
) -> (usize, usize) {
    allocations_on_plant(
        &|x: &State, u: &Torques| state_derivative(params, x, u),
        controller,
        initial,
        period,
        samples,
    )
}

/// [`allocations_in_updates`] with the plant's state derivative given.
fn allocations_on_plant<C: SampledController>(
    plant: &dyn Fn(&State, &Torques) -> State,
    controller: &mut SafetyLayer<C>,
    initial: State,
    period: f64,
    samples: usize,
) -> (usize, usize) {
    let mut state = initial;
    let mut inside = 0;
    for index in 0..samples {
        let before = allocations();
        let output = controller.update(index as f64 * period, &state, period);
        inside += allocations() - before;
        assert!(!output.faulted, "sample {index}: {:?}", controller.fault());
        state = rk4(plant, &state, &output.torques, period);
    }
    (inside, samples)
}

#[test]
fn no_controller_allocates_in_update() {
    // The velocity controller of Fig. 3 (c_z = 3R) for 5 s at 1 kHz, with a
    // torque limit that saturates its first samples.
    let mut params = Params::table_i();
    params.c_z = 3.0 * params.r;
    let alpha_m = PI / 9.0;
    let initial = State::from([0.0, 0.0, 0.0, PI / 18.0, 0.0, 1.0, 0.0]);
    let velocity = VelocityController::new(
        params,
        VelocityGains::table_i(alpha_m),
        alpha_m,
        VelocityTarget {
            speed: 0.0,
            heading: PI / 6.0,
        },
        &initial,
    )
    .unwrap();
    let mut safe = SafetyLayer::new(
        velocity,
        SafetyLimits {
            torque_limit: 40.0,
            tilt_limit: 0.6,
        },
    )
    .unwrap();
    let (count, samples) = allocations_in_updates(&params, &mut safe, initial, 1e-3, 5000);
    println!(
        "velocity controller: {count} allocations in {samples} updates; {} saturated",
        safe.counts().saturated_samples
    );
    assert_eq!(count, 0);

    // The position controller of Fig. 7 for 10 s at 200 Hz.
    let mut params = Params::table_i();
    params.c_z = 2.0 * params.r;
    let alpha_max = PI / 36.0;
    let (rho, phi) = (2.5, -PI / 3.0);
    let initial = State::from([rho * phi.cos(), rho * phi.sin(), 0.0, 0.0, 0.0, 0.25, 0.1]);
    let gains = PositionGains::table_ii(
        largest_feasible_k_sigma(&params, alpha_max, 2.0, 1.1 * rho),
        2.0,
    );
    let position = PositionController::new(params, gains, alpha_max).unwrap();
    let mut safe = SafetyLayer::new(position, SafetyLimits::OFF).unwrap();
    let (count, samples) = allocations_in_updates(&params, &mut safe, initial, 5e-3, 2000);
    println!("position controller: {count} allocations in {samples} updates");
    assert_eq!(count, 0);

    // The parking law from the same start.
    let parking = ParkingController::new(params, ParkingGains::default_gains(), alpha_max).unwrap();
    let mut safe = SafetyLayer::new(parking, SafetyLimits::OFF).unwrap();
    let (count, samples) = allocations_in_updates(&params, &mut safe, initial, 5e-3, 2000);
    println!("parking law: {count} allocations in {samples} updates");
    assert_eq!(count, 0);

    // The LQR baseline on Fig. 4's step for 5 s at 1 kHz (its design, at
    // construction, is not counted; its updates are).
    let params = Params::table_i();
    let target = VelocityTarget {
        speed: 7.0,
        heading: PI / 6.0,
    };
    let lqr = LqrVelocityController::new(
        &params,
        LqrWeights::default_weights(),
        target,
        PI / 9.0,
        1e-3,
    )
    .unwrap();
    let mut safe = SafetyLayer::new(lqr, SafetyLimits::OFF).unwrap();
    let (count, samples) = allocations_in_updates(&params, &mut safe, State::zeros(), 1e-3, 5000);
    println!("LQR controller: {count} allocations in {samples} updates");
    assert_eq!(count, 0);

    // The counter works: an allocation between two readings is seen.
    let before = allocations();
    let boxed = std::hint::black_box(Box::new(samples));
    assert!(
        allocations() > before,
        "the counting allocator saw no allocation of {boxed}"
    );
}

#[test]
fn no_controller_allocates_on_the_general_model() {
    // Table I with a geared rotor (N² J_r = 0.0625 kg m²), plant and design
    // on the general model: the controllers through the `Dynamics` trait.
    let mut params = general::Params {
        rotor_inertia: 1e-4,
        gear_ratio: 25.0,
        ..general::Params::from(Params::table_i())
    };
    params.c_z = 2.0 * params.r;
    let model = general::Model::new(&params).unwrap();
    let plant = |x: &State, u: &Torques| model.state_derivative(x, u);
    let alpha_m = PI / 9.0;
    let initial = State::from([0.0, 0.0, 0.0, PI / 18.0, 0.0, 1.0, 0.0]);
    let velocity = VelocityController::with_model(
        model,
        VelocityGains::table_i(alpha_m),
        alpha_m,
        VelocityTarget {
            speed: 0.0,
            heading: PI / 6.0,
        },
        &initial,
    )
    .unwrap();
    let mut safe = SafetyLayer::new(velocity, SafetyLimits::OFF).unwrap();
    let (count, samples) = allocations_on_plant(&plant, &mut safe, initial, 1e-3, 2000);
    println!("velocity controller, general model: {count} allocations in {samples} updates");
    assert_eq!(count, 0);

    let alpha_max = PI / 36.0;
    let (rho, phi) = (2.5, -PI / 3.0);
    let initial = State::from([rho * phi.cos(), rho * phi.sin(), 0.0, 0.0, 0.0, 0.25, 0.1]);
    let gains = PositionGains::table_ii(
        largest_feasible_k_sigma_for(&model, alpha_max, 2.0, 1.1 * rho),
        2.0,
    );
    let position = PositionController::with_model(model, gains, alpha_max).unwrap();
    let mut safe = SafetyLayer::new(position, SafetyLimits::OFF).unwrap();
    let (count, samples) = allocations_on_plant(&plant, &mut safe, initial, 5e-3, 1000);
    println!("position controller, general model: {count} allocations in {samples} updates");
    assert_eq!(count, 0);

    let parking =
        ParkingController::with_model(model, ParkingGains::default_gains(), alpha_max).unwrap();
    let mut safe = SafetyLayer::new(parking, SafetyLimits::OFF).unwrap();
    let (count, samples) = allocations_on_plant(&plant, &mut safe, initial, 5e-3, 1000);
    println!("parking law, general model: {count} allocations in {samples} updates");
    assert_eq!(count, 0);
}

#[test]
fn no_estimator_allocates_in_5000_updates() {
    use wip_control::complementary::{ComplementaryFilter, ComplementarySettings};
    use wip_control::ekf::Ekf;
    use wip_control::estimator::Estimator;

    let params = Params::table_i();
    let initial = State::from([0.0, 0.0, 0.0, 0.05, 0.0, 1.0, 0.2]);
    let settings = ComplementarySettings {
        encoders: common::ENCODERS,
        ..ComplementarySettings::default()
    };
    let mut ekf = Ekf::new(&params, common::ekf_settings(), &initial, [0, 0]).unwrap();
    let mut filter = ComplementaryFilter::new(&params, settings, &initial, [0, 0]).unwrap();
    let estimators: [(&str, &mut dyn Estimator); 2] =
        [("EKF", &mut ekf), ("complementary filter", &mut filter)];
    for (name, estimator) in estimators {
        let mut robot = common::Robot::new(params, initial);
        let period = 1e-3;
        let mut u = Torques::zeros();
        let mut inside = 0;
        for _ in 0..5000 {
            robot.step(&u, period);
            let reading = robot.read(&u);
            let before = allocations();
            let estimate = estimator.update(&reading, &u, period);
            inside += allocations() - before;
            let x = estimate.unwrap().state;
            let balance =
                120.0 * x[wip_dynamics::state::PITCH] + 20.0 * x[wip_dynamics::state::PITCH_RATE];
            u = Torques::new(balance, balance);
        }
        println!("{name}: {inside} allocations in 5000 updates");
        assert_eq!(inside, 0, "{name}");
    }
}

#[test]
fn the_firmware_compensations_do_not_allocate() {
    use wip_control::balance::{BalancePoint, BalanceSettings};
    use wip_control::imu_calibration::imu_orientation;
    use wip_control::motor_map::{DeadZone, MotorMap};

    let model = wip_dynamics::Model::new(&Params::table_i()).unwrap();
    let mut balance = BalancePoint::new(model, BalanceSettings::default()).unwrap();
    let map = MotorMap {
        nominal_supply: 7.2,
        compensate_supply: true,
        dead_zone: Some(DeadZone::new(0.2, 1.0).unwrap()),
    };
    let mut x = State::from([0.0, 0.0, 0.0, 0.05, 0.1, 0.3, 0.0]);
    let before = allocations();
    let mut sum = 0.0;
    for k in 0..5000 {
        x[wip_dynamics::state::PITCH] = 0.05 * (f64::from(k) * 1e-3).sin();
        let corrected = balance.correct(&x, 1e-3);
        let duties = map.duties(&Torques::new(corrected[3], -1.0), 6.9).unwrap();
        let rotation = imu_orientation(
            &nalgebra::Vector3::new(0.1, 0.0, 9.8),
            &nalgebra::Vector3::zeros(),
            &nalgebra::Vector3::new(0.0, 0.5, 0.01),
            9.81,
        )
        .unwrap();
        sum += duties[0] + rotation[(0, 0)];
    }
    let inside = allocations() - before;
    assert!(sum.is_finite());
    assert_eq!(inside, 0);
}

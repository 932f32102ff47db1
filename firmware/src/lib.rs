//! The C library a robot's firmware links: one [`Firmware`] (the estimator
//! on the IMU and the encoders, the controller on its estimate, the safety
//! layer around it) behind four C functions, `wip_init`, `wip_update`,
//! `wip_fault` and `wip_reset`, declared in the header `wip export` writes
//! beside the library (`wip_firmware.h`).
//!
//! `wip export` builds it for one controller (a feature: `velocity`, `lqr`,
//! `position`, `parking` or `cascade`), one estimator (`complementary` or
//! `ekf`) and one precision (`single` for f32), with the robot's parameters,
//! the gains and the limits compiled in from the Rust constants of the file
//! named by `WIP_FIRMWARE_CONFIG` (written by `wip export`). Every object is
//! built the way the simulator builds it (`wip_sim::run`), so that the same
//! readings give the simulator's torques.
//!
//! With the feature `std` the library links std (for a controller on Linux)
//! and its float functions are std's, as the simulator's are: its torques
//! are then the simulator's bit for bit. Without it (a microcontroller's
//! build) they are libm's, which differ from std's in the last bit of some
//! results.
//!
//! The library holds one firmware in a static: it allocates nothing, and its
//! functions are to be called from one context only (the control loop's),
//! never concurrently.
#![cfg_attr(not(feature = "std"), no_std)]

use core::cell::UnsafeCell;

use wip_control::controller::ControlError;
use wip_control::estimator::SensorReading;
use wip_control::firmware::Firmware;
use wip_control::motor_map::{DeadZone, MotorMap};
use wip_control::safety::Fault;
use wip_dynamics::{AnyModel, Dynamics, ImuReading, State, Torques};

/// The constants `wip export` writes: the robot's parameters, the limits,
/// the controller's gains and the estimator's settings, all in f64.
#[allow(clippy::all, dead_code, unused_imports)]
mod config {
    use wip_control::cascade::{CascadeGains, CascadeTarget};
    use wip_control::complementary::ComplementarySettings;
    use wip_control::ekf::EkfSettings;
    use wip_control::estimator::Encoders;
    use wip_control::lqr_velocity::LqrWeights;
    use wip_control::motor_map::DeadZone;
    use wip_control::parking::ParkingGains;
    use wip_control::position::PositionGains;
    use wip_control::safety::SafetyLimits;
    use wip_control::velocity::{VelocityGains, VelocityTarget};
    use wip_dynamics::general::Params;
    use wip_dynamics::{ImuMount, Motor};
    include!(env!("WIP_FIRMWARE_CONFIG"));
}

#[cfg(not(any(
    feature = "velocity",
    feature = "lqr",
    feature = "position",
    feature = "parking",
    feature = "cascade"
)))]
compile_error!(
    "wip-firmware needs one controller feature: velocity, lqr, position, parking or cascade"
);

#[cfg(not(any(feature = "complementary", feature = "ekf")))]
compile_error!("wip-firmware needs one estimator feature: complementary or ekf");

/// The float type the firmware computes in.
#[cfg(feature = "single")]
pub type Float = f32;
/// The float type the firmware computes in.
#[cfg(not(feature = "single"))]
pub type Float = f64;

/// The design model in the firmware's precision.
type Model = AnyModel<Float>;

/// The controller.
#[cfg(feature = "velocity")]
type Controller = wip_control::velocity::VelocityController<Model, Float>;
/// The controller.
#[cfg(feature = "lqr")]
type Controller = wip_control::lqr_velocity::LqrVelocityController<Float>;
/// The controller.
#[cfg(feature = "position")]
type Controller = wip_control::position::PositionController<Model, Float>;
/// The controller.
#[cfg(feature = "parking")]
type Controller = wip_control::parking::ParkingController<Model, Float>;
/// The controller.
#[cfg(feature = "cascade")]
type Controller = wip_control::cascade::CascadeController<Float>;

/// The estimator.
#[cfg(feature = "ekf")]
type Estimator = wip_control::ekf::Ekf<Model, Float>;
/// The estimator.
#[cfg(feature = "complementary")]
type Estimator = wip_control::complementary::ComplementaryFilter<Float>;

/// What the library holds: the firmware, and for a voltage drive the model,
/// the motor and the motor map its duties come from.
struct Held {
    firmware: Firmware<Controller, Estimator, Float>,
    model: Model,
    motor: Option<(wip_dynamics::Motor<Float>, MotorMap<Float>)>,
}

/// The one firmware of the library, built by `wip_init`.
struct Slot(UnsafeCell<Option<Held>>);

// SAFETY: the header's contract is that the library's functions are called
// from one context only, never concurrently, so that no two references to
// the slot are ever alive at once.
unsafe impl Sync for Slot {}

static FIRMWARE: Slot = Slot(UnsafeCell::new(None));

/// The firmware, if `wip_init` built one.
fn held() -> &'static mut Option<Held> {
    // SAFETY: see `Slot`: one caller at a time, and no reference returned
    // here outlives the C call that took it.
    unsafe { &mut *FIRMWARE.0.get() }
}

#[cfg(not(feature = "std"))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

/// `wip_init`, `wip_update`: done.
pub const WIP_OK: i32 = 0;
/// `wip_init`: a parameter, gain or initial state was refused.
pub const WIP_INVALID_SETTING: i32 = 1;
/// `wip_update` before a successful `wip_init`.
pub const WIP_NOT_INITIALISED: i32 = 2;
/// A null pointer, a non-finite period or a measured supply that is not
/// finite and > 0.
pub const WIP_INVALID_ARGUMENT: i32 = 3;
/// `wip_duties` on a robot whose motors are not commanded in volts.
pub const WIP_NOT_APPLICABLE: i32 = 4;

/// `wip_fault`: no fault latched.
pub const WIP_FAULT_NONE: i32 = 0;
/// `wip_fault`: the estimated |pitch| passed the tilt limit.
pub const WIP_FAULT_TILT: i32 = 1;
/// `wip_fault`: the controller refused the estimate or its torques were
/// not finite.
pub const WIP_FAULT_CONTROLLER: i32 = 2;
/// `wip_fault`: the estimator failed (a non-finite reading or estimate).
pub const WIP_FAULT_ESTIMATOR: i32 = 3;

/// One sample of the sensors, as `wip_firmware.h` declares it.
#[repr(C)]
pub struct WipReading {
    /// The gyro's reading in the body frame (x forward, y left, z up the
    /// body), rad/s.
    pub gyro: [Float; 3],
    /// The accelerometer's (specific force) in the body frame, m/s².
    pub accelerometer: [Float; 3],
    /// Each wheel's count relative to the body since start-up, [right, left].
    pub encoder_counts: [i64; 2],
    /// Nonzero when the IMU's reading is new since the last update.
    pub imu_fresh: i32,
}

/// One update's answer, as `wip_firmware.h` declares it.
#[repr(C)]
pub struct WipOutput {
    /// The wheel torques to apply until the next update, [right, left], N m.
    pub torques: [Float; 2],
    /// The controller's pitch reference, rad.
    pub pitch_reference: Float,
    /// Nonzero when the safety layer saturated a torque.
    pub saturated: i32,
    /// The latched fault (`WIP_FAULT_*`); the torques are zero while one is.
    pub fault: i32,
}

fn rounded(value: f64) -> Float {
    value as Float
}

/// The design model, built in f64 and rounded once.
fn model() -> Result<AnyModel, ()> {
    AnyModel::new(&config::PARAMS).map_err(|_| ())
}

#[cfg(feature = "velocity")]
fn controller(model: &AnyModel, initial: &State<Float>) -> Result<Controller, ControlError> {
    wip_control::velocity::VelocityController::with_model(
        model.cast::<Float>(),
        config::VELOCITY_GAINS.cast(),
        rounded(config::PITCH_LIMIT),
        config::VELOCITY_TARGET.cast(),
        initial,
    )
}

#[cfg(feature = "lqr")]
fn controller(model: &AnyModel, _: &State<Float>) -> Result<Controller, ControlError> {
    // The gain is designed in f64 and applied in the firmware's precision.
    Ok(
        wip_control::lqr_velocity::LqrVelocityController::with_model(
            model,
            config::LQR_WEIGHTS,
            config::VELOCITY_TARGET,
            config::PITCH_LIMIT,
            config::SAMPLE_PERIOD,
        )?
        .with_torque_limit(config::LQR_TORQUE_LIMIT)?
        .cast::<Float>(),
    )
}

#[cfg(feature = "position")]
fn controller(model: &AnyModel, _: &State<Float>) -> Result<Controller, ControlError> {
    wip_control::position::PositionController::with_model(
        model.cast::<Float>(),
        config::POSITION_GAINS.cast(),
        rounded(config::PITCH_LIMIT),
    )
}

#[cfg(feature = "parking")]
fn controller(model: &AnyModel, _: &State<Float>) -> Result<Controller, ControlError> {
    wip_control::parking::ParkingController::with_model(
        model.cast::<Float>(),
        config::PARKING_GAINS.cast(),
        rounded(config::PITCH_LIMIT),
    )
}

#[cfg(feature = "cascade")]
fn controller(_: &AnyModel, _: &State<Float>) -> Result<Controller, ControlError> {
    wip_control::cascade::CascadeController::new(
        config::CASCADE_GAINS.cast(),
        wip_control::cascade::CascadeTarget {
            speed: rounded(config::CASCADE_TARGET.speed),
            heading: rounded(config::CASCADE_TARGET.heading),
        },
    )
}

#[cfg(feature = "ekf")]
fn estimator(
    model: &AnyModel,
    initial: &State<Float>,
    counts: [i64; 2],
) -> Result<Estimator, wip_control::estimator::EstimateError> {
    wip_control::ekf::Ekf::with_model(
        model.cast::<Float>(),
        config::EKF_SETTINGS.cast(),
        initial,
        counts,
    )
}

#[cfg(feature = "complementary")]
fn estimator(
    model: &AnyModel,
    initial: &State<Float>,
    counts: [i64; 2],
) -> Result<Estimator, wip_control::estimator::EstimateError> {
    wip_control::complementary::ComplementaryFilter::new(
        &model.general_params().paper().cast::<Float>(),
        config::COMPLEMENTARY_SETTINGS.cast(),
        initial,
        counts,
    )
}

/// Builds the firmware at `initial_state` (the seven states
/// [x, y, θ, α, α̇, v, θ̇] in m, m, rad, rad, rad/s, m/s, rad/s) with the
/// encoders at `encoder_counts` ([right, left]); see `wip_firmware.h`.
///
/// # Safety
/// `initial_state` points to 7 values and `encoder_counts` to 2, or either
/// is null (refused).
#[no_mangle]
pub unsafe extern "C" fn wip_init(initial_state: *const Float, encoder_counts: *const i64) -> i32 {
    *held() = None;
    if initial_state.is_null() || encoder_counts.is_null() {
        return WIP_INVALID_ARGUMENT;
    }
    // SAFETY: the caller gives 7 and 2 readable values.
    let (initial, counts) = unsafe {
        (
            core::slice::from_raw_parts(initial_state, 7),
            core::slice::from_raw_parts(encoder_counts, 2),
        )
    };
    let initial = State::<Float>::from_column_slice(initial);
    if initial.iter().any(|value| !value.is_finite()) {
        return WIP_INVALID_SETTING;
    }
    let Ok(model) = model() else {
        return WIP_INVALID_SETTING;
    };
    let Ok(controller) = controller(&model, &initial) else {
        return WIP_INVALID_SETTING;
    };
    let Ok(estimator) = estimator(&model, &initial, [counts[0], counts[1]]) else {
        return WIP_INVALID_SETTING;
    };
    let motor = config::MOTOR.map(|motor| {
        let map = MotorMap {
            nominal_supply: rounded(motor.supply_voltage),
            compensate_supply: config::COMPENSATE_SUPPLY,
            dead_zone: config::DEAD_ZONE.map(|zone| DeadZone {
                threshold: rounded(zone.threshold),
                full_scale: rounded(zone.full_scale),
            }),
        };
        (motor.cast::<Float>(), map)
    });
    match Firmware::new(controller, config::SAFETY_LIMITS, estimator, initial) {
        Ok(firmware) => {
            *held() = Some(Held {
                firmware,
                model: model.cast::<Float>(),
                motor,
            });
            WIP_OK
        }
        Err(_) => WIP_INVALID_SETTING,
    }
}

/// One sample: the torques for `reading`, taken `period` s after the last;
/// see `wip_firmware.h`.
///
/// # Safety
/// `reading` and `output` point to a valid `wip_reading` and `wip_output`,
/// or are null (refused).
#[no_mangle]
pub unsafe extern "C" fn wip_update(
    reading: *const WipReading,
    period: Float,
    output: *mut WipOutput,
) -> i32 {
    if reading.is_null() || output.is_null() {
        return WIP_INVALID_ARGUMENT;
    }
    // SAFETY: the caller gives a readable reading and a writable output.
    let (reading, output) = unsafe { (&*reading, &mut *output) };
    *output = WipOutput {
        torques: [0.0; 2],
        pitch_reference: 0.0,
        saturated: 0,
        fault: WIP_FAULT_NONE,
    };
    if !(period.is_finite() && period > 0.0) {
        return WIP_INVALID_ARGUMENT;
    }
    let Some(Held { firmware, .. }) = held().as_mut() else {
        return WIP_NOT_INITIALISED;
    };
    let sample = SensorReading {
        imu: (reading.imu_fresh != 0).then(|| ImuReading {
            angular_velocity: reading.gyro.into(),
            specific_force: reading.accelerometer.into(),
        }),
        encoder_counts: reading.encoder_counts,
    };
    let answer = firmware.update(&sample, period);
    *output = WipOutput {
        torques: [answer.torques[0], answer.torques[1]],
        pitch_reference: answer.pitch_reference,
        saturated: i32::from(answer.saturated),
        fault: fault_code(firmware.fault()),
    };
    WIP_OK
}

fn fault_code(fault: Option<&Fault>) -> i32 {
    match fault {
        None => WIP_FAULT_NONE,
        Some(Fault::Tilt { .. }) => WIP_FAULT_TILT,
        Some(Fault::Controller(_)) => WIP_FAULT_CONTROLLER,
        Some(Fault::Estimator { .. }) => WIP_FAULT_ESTIMATOR,
    }
}

/// The latched fault (`WIP_FAULT_*`), `WIP_FAULT_NONE` before `wip_init`.
#[no_mangle]
pub extern "C" fn wip_fault() -> i32 {
    fault_code(held().as_ref().and_then(|held| held.firmware.fault()))
}

/// Clears a latched fault: the motors run again from the next update.
#[no_mangle]
pub extern "C" fn wip_reset() {
    if let Some(held) = held().as_mut() {
        held.firmware.reset();
    }
}

/// The PWM duties, each in [−1, 1], that deliver `torques` ([right, left],
/// N m, the last update's) through the robot's DC motors, at the wheels'
/// rates of the last update's estimate and a supply measured at
/// `measured_supply` V; see `wip_firmware.h`.
///
/// # Safety
/// `torques` points to 2 readable values and `duties` to 2 writable ones,
/// or either is null (refused).
#[no_mangle]
pub unsafe extern "C" fn wip_duties(
    torques: *const Float,
    measured_supply: Float,
    duties: *mut Float,
) -> i32 {
    if torques.is_null() || duties.is_null() {
        return WIP_INVALID_ARGUMENT;
    }
    // SAFETY: the caller gives 2 readable torques and 2 writable duties.
    let (torques, duties) = unsafe {
        (
            core::slice::from_raw_parts(torques, 2),
            core::slice::from_raw_parts_mut(duties, 2),
        )
    };
    duties.fill(0.0);
    let Some(held) = held().as_ref() else {
        return WIP_NOT_INITIALISED;
    };
    let Some((motor, map)) = &held.motor else {
        return WIP_NOT_APPLICABLE;
    };
    let Some(state) = held.firmware.estimate() else {
        return WIP_NOT_INITIALISED;
    };
    let wanted = Torques::new(torques[0], torques[1]);
    if !wanted.iter().all(|t| t.is_finite()) {
        return WIP_INVALID_ARGUMENT;
    }
    // (the motor model) V = R_m τ/(N k_t) + k_e N (φ̇ − α̇), at the estimate.
    let voltages = held.model.voltages_from_torques(motor, state, &wanted);
    match map.duties(&voltages, measured_supply) {
        Ok(computed) => {
            duties.copy_from_slice(&computed);
            WIP_OK
        }
        Err(_) => WIP_INVALID_ARGUMENT,
    }
}

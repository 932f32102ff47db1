//! A firmware's view of wipsym: one velocity controller (Section V) built
//! once and updated once per sample, exported with C linkage from a `no_std`
//! static library, in f32 (`--features single`) or in f64. Only the code
//! these two functions reach is kept by LTO, so the library's `.text` is what
//! a firmware links for one controller.
#![no_std]

use wip_control::controller::SampledController;
use wip_control::velocity::{VelocityController, VelocityGains, VelocityTarget};
use wip_dynamics::{Model, Params, State};

/// The controller's float type.
#[cfg(feature = "single")]
pub type Float = f32;
/// The controller's float type.
#[cfg(not(feature = "single"))]
pub type Float = f64;

/// The controller a firmware holds.
pub type Controller = VelocityController<Model<Float>, Float>;

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

/// Builds the controller for Table I's robot (the model precomputed in f64
/// and rounded once) at a pitch limit of 20° and the target speed `speed`;
/// false if a setting is refused.
#[no_mangle]
#[allow(improper_ctypes_definitions)]
pub extern "C" fn wip_velocity_new(
    controller: &mut Option<Controller>,
    state: &[Float; 7],
    speed: Float,
) -> bool {
    let Ok(model) = Model::new(&Params::table_i()) else {
        return false;
    };
    let pitch_limit: Float = 0.349;
    let built = VelocityController::with_model(
        model.cast::<Float>(),
        VelocityGains::table_i(pitch_limit),
        pitch_limit,
        VelocityTarget {
            speed,
            heading: 0.0,
        },
        &State::from(*state),
    );
    *controller = built.ok();
    controller.is_some()
}

/// One sample: the torques for the measured `state` over `period` (s);
/// false (and zero torque) if the controller refuses the measurement.
#[no_mangle]
#[allow(improper_ctypes_definitions)]
pub extern "C" fn wip_velocity_update(
    controller: &mut Controller,
    state: &[Float; 7],
    period: Float,
    torques: &mut [Float; 2],
) -> bool {
    match controller.update(0.0, &State::from(*state), period) {
        Ok(output) => {
            *torques = [output.torques[0], output.torques[1]];
            true
        }
        Err(_) => {
            *torques = [0.0, 0.0];
            false
        }
    }
}

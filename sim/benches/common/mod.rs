//! The set-ups the controller benchmarks share: the Fig. 3 velocity run and
//! the Fig. 7 position run, with their controllers' settings.

use wip_control::position::PositionGains;
use wip_control::velocity::{VelocityGains, VelocityTarget};
use wip_sim::controller::ControllerSpec;
use wip_sim::scenario::{fig3, fig7, Run};

/// The Fig. 3 run (its second, `alpha_m` = 0.35) and the Fig. 7 run, with
/// the settings of their controllers.
pub struct Setups {
    /// The Fig. 3 velocity run.
    pub fig3: Run,
    /// The Fig. 7 position run.
    pub fig7: Run,
    /// The velocity controller's gains in Fig. 3.
    pub velocity_gains: VelocityGains,
    /// The velocity controller's pitch bound α_m in Fig. 3, rad.
    pub alpha_m: f64,
    /// The velocity set-point of Fig. 3.
    pub target: VelocityTarget,
    /// The position controller's gains in Fig. 7.
    pub position_gains: PositionGains,
    /// The position controller's pitch bound in Fig. 7, rad.
    pub alpha_max: f64,
}

/// The shared set-ups, from the built-in scenarios.
pub fn setups() -> Setups {
    let fig3 = fig3().runs.remove(1);
    let fig7 = fig7().runs.remove(0);
    let ControllerSpec::Velocity {
        gains: velocity_gains,
        alpha_m,
        target,
    } = fig3.controller
    else {
        unreachable!("fig3 is a velocity run")
    };
    let ControllerSpec::Position {
        gains: position_gains,
        alpha_max,
        ..
    } = fig7.controller
    else {
        unreachable!("fig7 is a position run")
    };
    Setups {
        fig3,
        fig7,
        velocity_gains,
        alpha_m,
        target,
        position_gains,
        alpha_max,
    }
}

//! One controller `update` (the velocity controller of Fig. 3, the LQR
//! baseline on the same set-up, the position controller of Fig. 7 and the
//! parking law from the same start) at the initial state of their runs, bare
//! and behind the safety layer (with a torque limit and a tilt trip), and the
//! LQR gain computation, in one criterion run; then each controller on the
//! general model (Table I with a geared rotor, J_r = 1e-4 kg m², N = 25)
//! beside the same controller on the paper's model.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use wip_control::controller::SampledController;
use wip_control::lqr_velocity::{LqrVelocityController, LqrWeights};
use wip_control::parking::{ParkingController, ParkingGains};
use wip_control::position::PositionController;
use wip_control::safety::{SafetyLayer, SafetyLimits};
use wip_control::velocity::VelocityController;
use wip_dynamics::general;
use wip_sim::scenario::LQR_PITCH_LIMIT;

mod common;

fn update(c: &mut Criterion) {
    let common::Setups {
        fig3,
        fig7,
        velocity_gains: gains,
        alpha_m,
        target,
        position_gains,
        alpha_max,
    } = common::setups();
    let mut velocity = VelocityController::new(
        fig3.simulation.params.paper(),
        gains,
        alpha_m,
        target,
        &fig3.initial,
    )
    .unwrap();
    let mut position =
        PositionController::new(fig7.simulation.params.paper(), position_gains, alpha_max).unwrap();
    let limits = SafetyLimits {
        torque_limit: 40.0,
        tilt_limit: 0.7,
    };
    let mut safe_velocity = SafetyLayer::new(velocity.clone(), limits).unwrap();
    let mut safe_position = SafetyLayer::new(position.clone(), limits).unwrap();
    let (velocity_state, position_state) = (fig3.initial, fig7.initial);
    c.bench_function("velocity update (fig3, 1 kHz)", |b| {
        b.iter(|| {
            velocity
                .update(0.0, black_box(&velocity_state), 1e-3)
                .map(|o| o.torques)
        })
    });
    let mut lqr = LqrVelocityController::new(
        &fig3.simulation.params.paper(),
        LqrWeights::default_weights(),
        target,
        LQR_PITCH_LIMIT,
        1e-3,
    )
    .unwrap();
    c.bench_function("LQR update (fig3 set-up, 1 kHz)", |b| {
        b.iter(|| {
            lqr.update(0.0, black_box(&velocity_state), 1e-3)
                .map(|o| o.torques)
        })
    });
    c.bench_function(
        "LQR gain computation (linearize, discretize, discrete_lqr)",
        |b| {
            b.iter(|| {
                LqrVelocityController::new(
                    black_box(&fig3.simulation.params.paper()),
                    LqrWeights::default_weights(),
                    target,
                    LQR_PITCH_LIMIT,
                    1e-3,
                )
                .map(|c| c.gain()[(0, 0)])
            })
        },
    );
    c.bench_function("position update (fig7, 200 Hz)", |b| {
        b.iter(|| {
            position
                .update(0.0, black_box(&position_state), 5e-3)
                .map(|o| o.torques)
        })
    });
    let mut parking = ParkingController::new(
        fig7.simulation.params.paper(),
        ParkingGains::default_gains(),
        alpha_max,
    )
    .unwrap();
    c.bench_function("parking update (fig7 start, 200 Hz)", |b| {
        b.iter(|| {
            parking
                .update(0.0, black_box(&position_state), 5e-3)
                .map(|o| o.torques)
        })
    });
    c.bench_function("velocity update behind the safety layer", |b| {
        b.iter(|| {
            safe_velocity
                .update(0.0, black_box(&velocity_state), 1e-3)
                .torques
        })
    });
    c.bench_function("position update behind the safety layer", |b| {
        b.iter(|| {
            safe_position
                .update(0.0, black_box(&position_state), 5e-3)
                .torques
        })
    });

    // The same controllers on the general model: the same code through the
    // `Dynamics` trait, on a robot with geared rotors.
    let geared = |params: general::Params| {
        general::Model::new(&general::Params {
            rotor_inertia: 1e-4,
            gear_ratio: 25.0,
            ..params
        })
        .unwrap()
    };
    let (fig3_general, fig7_general) = (
        geared(fig3.simulation.params),
        geared(fig7.simulation.params),
    );
    let mut group = c.benchmark_group("update_by_model");
    let mut velocity_general =
        VelocityController::with_model(fig3_general, gains, alpha_m, target, &fig3.initial)
            .unwrap();
    group.bench_function("velocity/paper", |b| {
        b.iter(|| {
            velocity
                .update(0.0, black_box(&velocity_state), 1e-3)
                .map(|o| o.torques)
        })
    });
    group.bench_function("velocity/general", |b| {
        b.iter(|| {
            velocity_general
                .update(0.0, black_box(&velocity_state), 1e-3)
                .map(|o| o.torques)
        })
    });
    let mut lqr_general = LqrVelocityController::with_model(
        &fig3_general,
        LqrWeights::default_weights(),
        target,
        LQR_PITCH_LIMIT,
        1e-3,
    )
    .unwrap();
    group.bench_function("lqr/paper", |b| {
        b.iter(|| {
            lqr.update(0.0, black_box(&velocity_state), 1e-3)
                .map(|o| o.torques)
        })
    });
    group.bench_function("lqr/general", |b| {
        b.iter(|| {
            lqr_general
                .update(0.0, black_box(&velocity_state), 1e-3)
                .map(|o| o.torques)
        })
    });
    let mut position_general =
        PositionController::with_model(fig7_general, position_gains, alpha_max).unwrap();
    group.bench_function("position/paper", |b| {
        b.iter(|| {
            position
                .update(0.0, black_box(&position_state), 5e-3)
                .map(|o| o.torques)
        })
    });
    group.bench_function("position/general", |b| {
        b.iter(|| {
            position_general
                .update(0.0, black_box(&position_state), 5e-3)
                .map(|o| o.torques)
        })
    });
    let mut parking_general =
        ParkingController::with_model(fig7_general, ParkingGains::default_gains(), alpha_max)
            .unwrap();
    group.bench_function("parking/paper", |b| {
        b.iter(|| {
            parking
                .update(0.0, black_box(&position_state), 5e-3)
                .map(|o| o.torques)
        })
    });
    group.bench_function("parking/general", |b| {
        b.iter(|| {
            parking_general
                .update(0.0, black_box(&position_state), 5e-3)
                .map(|o| o.torques)
        })
    });
    group.finish();
}

criterion_group!(benches, update);
criterion_main!(benches);

//! Each controller's `update` in f64 beside the same controller in f32, in
//! one criterion run: the velocity controller of Fig. 3, the LQR on the same
//! set-up (its gain designed in f64, applied in f32), the position controller
//! of Fig. 7, the parking law from the same start, and the velocity
//! controller behind the safety layer. The f32 controllers are built as a
//! firmware would: the model precomputed in f64 and cast, gains rounded once.
//!
//! `cargo bench -p wip-sim --bench precision`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use wip_control::controller::SampledController;
use wip_control::lqr_velocity::{LqrVelocityController, LqrWeights};
use wip_control::parking::{ParkingController, ParkingGains};
use wip_control::position::PositionController;
use wip_control::safety::{SafetyLayer, SafetyLimits};
use wip_control::velocity::VelocityController;
use wip_dynamics::{Model, State};
use wip_sim::scenario::LQR_PITCH_LIMIT;

mod common;

/// Benchmarks `update` of an f64 controller and of its f32 twin at `state`.
fn pair<A: SampledController<f64>, B: SampledController<f32>>(
    c: &mut Criterion,
    name: &str,
    (mut double, mut single): (A, B),
    state: &State,
    period: f64,
) {
    let state32 = state.map(|v| v as f32);
    let mut group = c.benchmark_group(name);
    group.bench_function("f64", |b| {
        b.iter(|| {
            double
                .update(0.0, black_box(state), period)
                .map(|o| o.torques)
        })
    });
    group.bench_function("f32", |b| {
        b.iter(|| {
            single
                .update(0.0, black_box(&state32), period as f32)
                .map(|o| o.torques)
        })
    });
    group.finish();
}

fn precision(c: &mut Criterion) {
    let common::Setups {
        fig3,
        fig7,
        velocity_gains: gains,
        alpha_m,
        target,
        position_gains,
        alpha_max,
    } = common::setups();
    let model = Model::new(&fig3.simulation.params.paper()).unwrap();
    let model7 = Model::new(&fig7.simulation.params.paper()).unwrap();
    let (x3, x7) = (fig3.initial, fig7.initial);
    let velocity = |m: Model| VelocityController::with_model(m, gains, alpha_m, target, &x3);
    let velocity32 = || {
        VelocityController::with_model(
            model.cast::<f32>(),
            gains.cast(),
            alpha_m as f32,
            target.cast(),
            &x3.map(|v| v as f32),
        )
    };
    pair(
        c,
        "velocity update (fig3, 1 kHz)",
        (velocity(model).unwrap(), velocity32().unwrap()),
        &x3,
        1e-3,
    );
    let lqr = LqrVelocityController::new(
        &fig3.simulation.params.paper(),
        LqrWeights::default_weights(),
        target,
        LQR_PITCH_LIMIT,
        1e-3,
    )
    .unwrap();
    pair(
        c,
        "LQR update (fig3 set-up, 1 kHz)",
        (lqr.clone(), lqr.cast::<f32>()),
        &x3,
        1e-3,
    );
    pair(
        c,
        "position update (fig7, 200 Hz)",
        (
            PositionController::with_model(model7, position_gains, alpha_max).unwrap(),
            PositionController::with_model(
                model7.cast::<f32>(),
                position_gains.cast(),
                alpha_max as f32,
            )
            .unwrap(),
        ),
        &x7,
        5e-3,
    );
    pair(
        c,
        "parking update (fig7 start, 200 Hz)",
        (
            ParkingController::with_model(model7, ParkingGains::default_gains(), alpha_max)
                .unwrap(),
            ParkingController::with_model(
                model7.cast::<f32>(),
                ParkingGains::default_gains().cast(),
                alpha_max as f32,
            )
            .unwrap(),
        ),
        &x7,
        5e-3,
    );
    let limits = SafetyLimits {
        torque_limit: 40.0,
        tilt_limit: 0.7,
    };
    let mut safe64 = SafetyLayer::new(velocity(model).unwrap(), limits).unwrap();
    let mut safe32: SafetyLayer<_, f32> = SafetyLayer::new(velocity32().unwrap(), limits).unwrap();
    let x3_32 = x3.map(|v| v as f32);
    let mut group = c.benchmark_group("velocity update behind the safety layer");
    group.bench_function("f64", |b| {
        b.iter(|| safe64.update(0.0, black_box(&x3), 1e-3).torques)
    });
    group.bench_function("f32", |b| {
        b.iter(|| safe32.update(0.0, black_box(&x3_32), 1e-3).torques)
    });
    group.finish();
}

criterion_group!(benches, precision);
criterion_main!(benches);

//! One estimator update on a reading of the default sensors (an MPU-6050 0.3 m
//! above the axle, 1024-count encoders) of Fig. 4's robot at a moving state, in one criterion
//! run: the EKF on the emitted model beside the complementary filter, the
//! estimator a hobby robot would otherwise run, and beside the EKF's update as
//! it was before the composed kernels (`wip_peers::ekf`, the same filter
//! calling `state_derivative`, `jacobians`, `imu` and `imu_jacobians` apart,
//! with dense covariance updates); each EKF and filter also in f32 (through
//! `SinglePrecisionEstimator`, whose conversions are counted).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use wip_control::estimator::Estimator;
use wip_sim::precision::Precision;
use wip_sim::sensors::EstimatorKind;

#[path = "setup/estimators.rs"]
mod setup;

fn estimators(c: &mut Criterion) {
    let setup = setup::EstimatorSetup::new().expect("Fig. 4's robot is a valid model");
    let (reading, torques) = (setup.reading, setup.torques);
    let period = 1.0 / setup::CONTROL_RATE;
    let mut group = c.benchmark_group("estimator_update");
    let mut peer = setup.separate_kernels_ekf();
    group.bench_function("ekf, separate kernels (the update as it was)", |b| {
        b.iter(|| {
            black_box(
                peer.update(black_box(&reading), black_box(&torques), period)
                    .ok(),
            )
        })
    });
    for (kind, precision) in [
        (EstimatorKind::Ekf, Precision::F64),
        (EstimatorKind::Ekf, Precision::F32),
        (EstimatorKind::Complementary, Precision::F64),
        (EstimatorKind::Complementary, Precision::F32),
    ] {
        let mut estimator = setup
            .estimator(kind, precision)
            .expect("the default sensors build both estimators");
        let name = match precision {
            Precision::F64 => kind.name().to_string(),
            Precision::F32 => format!("{} f32", kind.name()),
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                black_box(
                    estimator
                        .update(black_box(&reading), black_box(&torques), period)
                        .ok(),
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, estimators);
criterion_main!(benches);

//! One estimator update on a reading of the default sensors (an MPU-6050 0.3 m
//! above the axle, 1024-count encoders) at Fig. 4's start, in one criterion
//! run: the EKF on the emitted model beside the complementary filter, the
//! estimator a hobby robot would otherwise run, and beside the EKF's update as
//! it was before the composed kernels (`wip_peers::ekf`, the same filter
//! calling `state_derivative`, `jacobians`, `imu` and `imu_jacobians` apart,
//! with dense covariance updates); each EKF and filter also in f32 (through
//! `SinglePrecisionEstimator`, whose conversions are counted).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use wip_control::estimator::Estimator;
use wip_dynamics::{State, Torques};
use wip_peers::ekf::SeparateKernelsEkf;
use wip_sim::precision::Precision;
use wip_sim::scenario::fig4;
use wip_sim::sensors::{build_estimator, ekf_settings, EstimatorKind, SensorConfig, SensorSuite};

fn estimators(c: &mut Criterion) {
    let run = fig4().runs.remove(0);
    let model = wip_dynamics::AnyModel::new(&run.simulation.params).unwrap();
    let config = SensorConfig::default();
    // A moving state: 2 m/s, leaning 3 degrees, pitching and turning.
    let state = State::from([0.0, 0.0, 0.0, 0.05, 0.1, 2.0, 0.2]);
    let torques = Torques::new(5.0, 4.0);
    let mut suite = SensorSuite::new(&config, &model, 1000.0, &state);
    let counts = suite.counts(&state);
    let reading = suite.read(0.0, &state, &torques);
    let mut group = c.benchmark_group("estimator_update");
    let mut peer =
        SeparateKernelsEkf::with_model(model, ekf_settings(&config, 1000.0), &state, counts);
    group.bench_function("ekf, separate kernels (the update as it was)", |b| {
        b.iter(|| {
            black_box(
                peer.update(black_box(&reading), black_box(&torques), 1e-3)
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
        let mut estimator =
            build_estimator(kind, precision, &model, &config, 1000.0, &state, counts)
                .expect("the default sensors build both estimators");
        let name = match precision {
            Precision::F64 => kind.name().to_string(),
            Precision::F32 => format!("{} f32", kind.name()),
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                black_box(
                    estimator
                        .update(black_box(&reading), black_box(&torques), 1e-3)
                        .ok(),
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, estimators);
criterion_main!(benches);

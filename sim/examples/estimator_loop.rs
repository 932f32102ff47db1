//! Runs one estimator's update a given number of times on the estimators
//! benchmark's reading (`benches/estimators.rs`: the default sensors at a
//! moving state of Fig. 4's robot), so that an instruction counter can count
//! an update: `valgrind --tool=callgrind` counts the same total for the same
//! binary and arguments whatever else the machine is doing, and the
//! difference between 2000 and 1000 updates, divided by 1000, is one update
//! without the setup.
//!
//! `cargo build --release -p wip-sim --example estimator_loop`, then
//! `valgrind --tool=callgrind target/release/examples/estimator_loop ESTIMATOR UPDATES`
//! with ESTIMATOR one of `ekf`, `ekf-f32`, `ekf-separate-kernels` (the
//! benchmark's peer, the EKF's update as it was) and `complementary`.

use std::hint::black_box;
use std::process::ExitCode;

use wip_control::estimator::Estimator;
use wip_dynamics::{State, Torques};
use wip_peers::ekf::SeparateKernelsEkf;
use wip_sim::precision::Precision;
use wip_sim::scenario::fig4;
use wip_sim::sensors::{build_estimator, ekf_settings, EstimatorKind, SensorConfig, SensorSuite};

const ESTIMATORS: &str = "ekf, ekf-f32, ekf-separate-kernels or complementary";

fn main() -> ExitCode {
    let arguments: Vec<String> = std::env::args().skip(1).collect();
    let (name, updates) = match arguments.as_slice() {
        [name, updates] => (name.as_str(), updates),
        _ => {
            eprintln!("usage: estimator_loop ESTIMATOR UPDATES (ESTIMATOR: {ESTIMATORS})");
            return ExitCode::FAILURE;
        }
    };
    let updates: u64 = match updates.parse() {
        Ok(n) if n >= 1 => n,
        _ => {
            eprintln!("UPDATES is {updates:?}: a whole number of at least 1 is accepted");
            return ExitCode::FAILURE;
        }
    };
    let run = fig4().runs.remove(0);
    let model = match wip_dynamics::AnyModel::new(&run.simulation.params) {
        Ok(model) => model,
        Err(e) => {
            eprintln!("Fig. 4's robot: {e}");
            return ExitCode::FAILURE;
        }
    };
    let config = SensorConfig::default();
    // The benchmark's state: 2 m/s, leaning 3 degrees, pitching and turning.
    let state = State::from([0.0, 0.0, 0.0, 0.05, 0.1, 2.0, 0.2]);
    let torques = Torques::new(5.0, 4.0);
    let mut suite = SensorSuite::new(&config, &model, 1000.0, &state);
    let counts = suite.counts(&state);
    let reading = suite.read(0.0, &state, &torques);
    let built =
        |kind, precision| build_estimator(kind, precision, &model, &config, 1000.0, &state, counts);
    let estimator: Result<Box<dyn Estimator<f64>>, _> = match name {
        "ekf" => built(EstimatorKind::Ekf, Precision::F64),
        "ekf-f32" => built(EstimatorKind::Ekf, Precision::F32),
        "complementary" => built(EstimatorKind::Complementary, Precision::F64),
        "ekf-separate-kernels" => Ok(Box::new(SeparateKernelsEkf::with_model(
            model,
            ekf_settings(&config, 1000.0),
            &state,
            counts,
        )) as Box<dyn Estimator<f64>>),
        _ => {
            eprintln!("ESTIMATOR is {name:?}: {ESTIMATORS} is accepted");
            return ExitCode::FAILURE;
        }
    };
    let mut estimator = match estimator {
        Ok(estimator) => estimator,
        Err(e) => {
            eprintln!("{name}: {e}");
            return ExitCode::FAILURE;
        }
    };
    let mut last = None;
    for _ in 0..updates {
        last = black_box(
            estimator
                .update(black_box(&reading), black_box(&torques), 1e-3)
                .ok(),
        );
    }
    match last {
        Some(estimate) => {
            println!(
                "{name}: {updates} updates, the last estimate {:?}",
                estimate.state.as_slice()
            );
            ExitCode::SUCCESS
        }
        None => {
            eprintln!("{name}: an update failed");
            ExitCode::FAILURE
        }
    }
}

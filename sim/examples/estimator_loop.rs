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
use wip_sim::precision::Precision;
use wip_sim::sensors::EstimatorKind;

#[path = "../benches/setup/estimators.rs"]
mod setup;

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
    let Some(setup) = setup::EstimatorSetup::new() else {
        eprintln!("Fig. 4's robot is not a valid model");
        return ExitCode::FAILURE;
    };
    let estimator = match name {
        "ekf" => setup.estimator(EstimatorKind::Ekf, Precision::F64),
        "ekf-f32" => setup.estimator(EstimatorKind::Ekf, Precision::F32),
        "complementary" => setup.estimator(EstimatorKind::Complementary, Precision::F64),
        "ekf-separate-kernels" => Ok(Box::new(setup.separate_kernels_ekf()) as Box<dyn Estimator>),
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
    let (reading, torques) = (setup.reading, setup.torques);
    let period = 1.0 / setup::CONTROL_RATE;
    let mut last = None;
    for _ in 0..updates {
        last = black_box(
            estimator
                .update(black_box(&reading), black_box(&torques), period)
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

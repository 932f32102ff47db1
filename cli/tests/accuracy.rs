//! The emitted dynamics in f32 against f64 (`wip accuracy`): every public
//! function of both models, at seeded random states (fewer than the README's
//! 10⁵, so that the test stays quick in a debug build).

use wip_cli::accuracy::{measure, FunctionAccuracy, BOUND_IN_EPSILON, FUNCTIONS};

const STATES: usize = 5000;
const SEED: u64 = 2026;

/// The study, run once for every test of this file.
fn results() -> Vec<FunctionAccuracy> {
    static RESULTS: std::sync::OnceLock<Vec<FunctionAccuracy>> = std::sync::OnceLock::new();
    RESULTS
        .get_or_init(|| measure(STATES, SEED).expect("the accuracy study runs"))
        .clone()
}

#[test]
fn every_function_of_both_robots_and_both_precomputes_is_measured() {
    let results = results();
    assert_eq!(results.len(), 2 * 2 * FUNCTIONS.len());
    for r in &results {
        assert!(r.worst_epsilon.is_finite(), "{r:?}");
        assert!(r.median_epsilon <= r.worst_epsilon, "{r:?}");
    }
}

#[test]
fn median_error_of_every_function_is_within_32_epsilon() {
    for r in results() {
        assert!(
            r.median_epsilon <= 32.0,
            "{} {} ({}): median {} eps",
            r.robot,
            r.function,
            r.precompute,
            r.median_epsilon
        );
    }
}

#[test]
fn worst_error_is_within_64_epsilon_or_within_16_times_the_functions_own_rounding_sensitivity() {
    for r in results() {
        let within_bound = r.worst_epsilon <= BOUND_IN_EPSILON;
        let conditioning = r.worst_epsilon <= 16.0 * r.sensitivity_epsilon;
        assert!(
            within_bound || conditioning,
            "{} {} ({}): worst {} eps at output {} (f64 {}, floor {}), sensitivity {} eps",
            r.robot,
            r.function,
            r.precompute,
            r.worst_epsilon,
            r.worst_output,
            r.worst_reference,
            r.worst_floor,
            r.sensitivity_epsilon
        );
    }
}

#[test]
fn normwise_error_of_every_function_is_within_64_epsilon() {
    for r in results() {
        assert!(
            r.worst_normwise_epsilon <= BOUND_IN_EPSILON,
            "{} {} ({}): normwise {} eps at output {}",
            r.robot,
            r.function,
            r.precompute,
            r.worst_normwise_epsilon,
            r.worst_normwise_output
        );
    }
}

#[test]
fn the_imu_jacobians_are_within_64_epsilon_or_4_times_their_rounding_sensitivity() {
    // Composed before they are differentiated (the paper model) and written
    // in the versine near the upright (both models), the IMU's Jacobians no
    // longer carry the chain rule's or 1 − cos² α's cancellation: their worst
    // error is their own conditioning.
    for r in results() {
        if !r.function.starts_with("imu_") {
            continue;
        }
        assert!(
            r.worst_epsilon <= BOUND_IN_EPSILON || r.worst_epsilon <= 4.0 * r.sensitivity_epsilon,
            "{} {} ({}): worst {} eps at output {}, sensitivity {} eps",
            r.robot,
            r.function,
            r.precompute,
            r.worst_epsilon,
            r.worst_output,
            r.sensitivity_epsilon
        );
    }
}

#[test]
fn the_paper_models_imu_jacobians_are_within_30_epsilon_normwise() {
    // Its composed kernel is evaluated in the versine within 25.8° of the
    // upright and in cos α beyond, each form where it does not cancel: in the
    // versine alone the Jacobians' normwise error reached 43 eps at 1e5 states
    // (at the tilted body's ∂f_x/∂θ̇).
    let mut checked = 0;
    for r in results() {
        if r.model != "paper"
            || !["imu_jacobians", "imu_and_jacobians"].contains(&r.function.as_str())
        {
            continue;
        }
        checked += 1;
        assert!(
            r.worst_normwise_epsilon <= 30.0,
            "{} {} ({}): normwise {} eps at output {}",
            r.robot,
            r.function,
            r.precompute,
            r.worst_normwise_epsilon,
            r.worst_normwise_output
        );
    }
    assert_eq!(checked, 4, "both functions, both precomputes");
}

#[test]
fn functions_without_cancellation_are_within_8_epsilon() {
    // Sines, cosines, products and quotients of positive terms: no output is a
    // small difference of large terms, so the error is a few roundings.
    for r in results() {
        if [
            "g",
            "linearize",
            "d_alpha",
            "g_alpha",
            "g1_pitch_and_speed",
            "f_ss",
            "total_energy",
        ]
        .contains(&r.function.as_str())
        {
            assert!(
                r.worst_epsilon <= 8.0,
                "{} {} ({}): worst {} eps",
                r.robot,
                r.function,
                r.precompute,
                r.worst_epsilon
            );
        }
    }
}

#[test]
fn zero_states_are_refused_with_the_accepted_range() {
    let error = measure(0, SEED).unwrap_err();
    assert!(error.contains("accepted values are 1 to"), "{error}");
}

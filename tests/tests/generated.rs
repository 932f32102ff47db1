//! The generated crate `wip-dynamics` checked three ways: against Symbolica's
//! evaluation of the derived expressions, against an independent numeric
//! Lagrangian (no Symbolica), and by property tests over the parameter space.

use std::collections::BTreeMap;

use nalgebra::SVector;
use proptest::prelude::*;
use wip_derive::feedback::Feedback;
use wip_derive::variables::{Argument, Var, INPUTS, TAU_L, TAU_R, V_1, V_2, W_1, W_2};
use wip_derive::DerivedModel;
use wip_dynamics::general::Params as GeneralParams;
use wip_dynamics::{Params, State};
use wip_tests::numeric;
use wip_tests::oracle::{self, evaluate, WorstCase};
use wip_tests::sampling::Sampler;
use wip_tests::{symbolica_lock, SymbolicaLock};

/// The values of the model's variables at a parameter set and a state.
fn values(p: &Params, x: &State, extra: &[(Var, f64)]) -> BTreeMap<Argument, f64> {
    oracle::values(&GeneralParams::from(*p), x, extra)
}

fn derived(lock: &SymbolicaLock) -> (&'static DerivedModel, &'static Feedback) {
    (wip_tests::paper(lock), wip_tests::paper_feedback(lock))
}

#[test]
fn generated_functions_equal_symbolica_evaluation_at_1000_random_points() {
    let guard = symbolica_lock();
    let (model, feedback) = derived(&guard);
    let mut sampler = Sampler::new(2005);
    let mut worst = WorstCase::new();
    for _ in 0..1000 {
        let p = sampler.params();
        let x = sampler.state();
        let u = SVector::<f64, 2>::new(sampler.uniform(-20.0, 20.0), sampler.uniform(-20.0, 20.0));
        let w = SVector::<f64, 2>::new(sampler.uniform(-10.0, 10.0), sampler.uniform(-10.0, 10.0));
        let at = values(
            &p,
            &x,
            &[(TAU_R, u[0]), (TAU_L, u[1]), (W_1, w[0]), (W_2, w[1])],
        );

        let (f2, g) = wip_dynamics::f2_and_g(&p, &x);
        // f2 and g are kernels of their own: each is checked on its own too.
        let (f2_alone, g_alone) = (wip_dynamics::f2(&p, &x), wip_dynamics::g(&p, &x));
        for i in 0..3 {
            worst.compare(
                &format!("f2 alone [{}]", i + 1),
                f2_alone[i],
                evaluate(model.drift.get(4 + i, 0), &at),
            );
            for j in 0..2 {
                worst.compare(
                    &format!("g alone [{}][{}]", i + 5, j + 1),
                    g_alone[(i, j)],
                    evaluate(model.input_fields.get(4 + i, j), &at),
                );
            }
        }
        for i in 0..3 {
            worst.compare(
                &format!("f2[{}]", i + 1),
                f2[i],
                evaluate(model.drift.get(4 + i, 0), &at),
            );
            for j in 0..2 {
                worst.compare(
                    &format!("g[{}][{}]", i + 5, j + 1),
                    g[(i, j)],
                    evaluate(model.input_fields.get(4 + i, j), &at),
                );
            }
        }
        let derivative = wip_dynamics::state_derivative(&p, &x, &u);
        for i in 0..7 {
            let mut reference = evaluate(model.drift.get(i, 0), &at);
            for j in 0..2 {
                reference += evaluate(model.input_fields.get(i, j), &at) * u[j];
            }
            worst.compare(
                &format!("state_derivative[{}]", i + 1),
                derivative[i],
                reference,
            );
        }
        let alpha = x[3];
        worst.compare(
            "d_alpha",
            wip_dynamics::d_alpha(&p, alpha),
            evaluate(&model.d_alpha, &at),
        );
        worst.compare(
            "g_alpha",
            wip_dynamics::g_alpha(&p, alpha),
            evaluate(&model.g_alpha, &at),
        );
        let (g1_5, g1_6) = wip_dynamics::g1_pitch_and_speed(&p, alpha);
        worst.compare("g1_5", g1_5, evaluate(&feedback.g1_5, &at));
        worst.compare("g1_6", g1_6, evaluate(&feedback.g1_6, &at));
        worst.compare(
            "f_ss",
            wip_dynamics::f_ss(&p, alpha, x[6]),
            evaluate(&feedback.f_ss, &at),
        );
        let v = wip_dynamics::v_from_w(&p, &x, &w);
        worst.compare("v_1", v[0], evaluate(&feedback.v1_of_w, &at));
        worst.compare("v_2", v[1], evaluate(&feedback.v2_of_w, &at));
        let with_v = values(&p, &x, &[(V_1, v[0]), (V_2, v[1])]);
        let tau = wip_dynamics::torques_from_v(&p, alpha, &v);
        worst.compare("tau_r(v)", tau[0], evaluate(&feedback.tau_r_of_v, &with_v));
        worst.compare("tau_l(v)", tau[1], evaluate(&feedback.tau_l_of_v, &with_v));
        let tau = wip_dynamics::torques_from_w(&p, &x, &w);
        worst.compare("tau_r(w)", tau[0], evaluate(&feedback.tau_r_of_w, &at));
        worst.compare("tau_l(w)", tau[1], evaluate(&feedback.tau_l_of_w, &at));
        worst.compare(
            "total_energy",
            wip_dynamics::total_energy(&p, &x),
            evaluate(&model.total_energy_of_state, &at),
        );
        let rates = wip_dynamics::axle_rates(&p, &x);
        for (j, input) in INPUTS.iter().enumerate() {
            let reference = evaluate(&model.motor_power_of_state.partial(input), &at);
            worst.compare(&format!("axle_rates[{j}]"), rates[j], reference);
        }
    }
    println!(
        "largest relative difference over 1000 points: {:e} ({})",
        worst.relative, worst.what
    );
    assert!(
        worst.relative <= 1e-12,
        "largest relative difference {:e} at {}",
        worst.relative,
        worst.what
    );
}

/// The relative difference of two vectors, against the larger norm.
fn relative_difference(a: &SVector<f64, 7>, b: &SVector<f64, 7>) -> f64 {
    (a - b).norm() / a.norm().max(b.norm()).max(f64::MIN_POSITIVE)
}

#[test]
fn generated_state_derivative_agrees_with_an_independent_numeric_lagrangian() {
    let mut sampler = Sampler::new(7);
    let mut worst: f64 = 0.0;
    for _ in 0..1000 {
        let p = sampler.params();
        let x = sampler.state();
        let u = SVector::<f64, 2>::new(sampler.uniform(-20.0, 20.0), sampler.uniform(-20.0, 20.0));
        let generated = wip_dynamics::state_derivative(&p, &x, &u);
        let independent = numeric::state_derivative(&p, &x, &u).expect("S^T M S is invertible");
        worst = worst.max(relative_difference(&generated, &independent));
    }
    println!("largest relative difference from the numeric Lagrangian over 1000 points: {worst:e}");
    assert!(worst <= 1e-10, "relative difference {worst:e}");
}

#[test]
fn the_numeric_lagrangian_check_catches_a_wrong_inertia() {
    // The independent check can fail: the same comparison with one inertia
    // perturbed by 1 % in the numeric model is far outside the tolerance.
    let mut sampler = Sampler::new(11);
    let p = sampler.params();
    let x = sampler.state();
    let u = SVector::<f64, 2>::new(3.0, -1.0);
    let wrong = Params {
        i_yy: p.i_yy * 1.01,
        ..p
    };
    let generated = wip_dynamics::state_derivative(&p, &x, &u);
    let independent = numeric::state_derivative(&wrong, &x, &u).unwrap();
    assert!(relative_difference(&generated, &independent) > 1e-6);
}

#[test]
fn validate_rejects_each_invalid_field_by_name() {
    let valid = Params::table_i();
    assert_eq!(valid.validate(), Ok(()));
    for name in Params::FIELD_NAMES {
        let bad_values: &[f64] = if name == "g" {
            &[-1.0, f64::NAN, f64::INFINITY]
        } else {
            &[0.0, -1.0, f64::NAN, f64::INFINITY]
        };
        for &bad in bad_values {
            let mut p = valid;
            for (field, value) in p.fields_mut() {
                if field == name {
                    *value = bad;
                }
            }
            let error = p.validate().expect_err(name);
            assert_eq!(error.name, name);
            let message = error.to_string();
            assert!(
                message.contains(&format!("`{name}`")) && message.contains("accepted"),
                "{message}"
            );
        }
    }
    // Zero gravity is a valid (if unusual) setting.
    assert_eq!(Params { g: 0.0, ..valid }.validate(), Ok(()));
}

fn arbitrary_params() -> impl Strategy<Value = Params> {
    // Every field a factor of 0.1 to 10 times its Table I value, gravity
    // anywhere in 0 to 30 m/s^2.
    (
        prop::collection::vec(0.1f64..10.0, Params::FIELD_NAMES.len()),
        0.0f64..30.0,
    )
        .prop_map(|(factors, g)| {
            let mut p = Params::table_i();
            for ((name, value), factor) in p.fields_mut().into_iter().zip(factors) {
                *value = if name == "g" { g } else { *value * factor };
            }
            p
        })
}

fn arbitrary_state() -> impl Strategy<Value = State> {
    (
        -5.0f64..5.0,
        -5.0f64..5.0,
        -3.2f64..3.2,
        -1.55f64..1.55,
        -5.0f64..5.0,
        -10.0f64..10.0,
        -5.0f64..5.0,
    )
        .prop_map(|(a, b, c, d, e, f, g)| State::from([a, b, c, d, e, f, g]))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn proptest_state_derivative_matches_numeric_lagrangian(
        p in arbitrary_params(), x in arbitrary_state(), tau_r in -50.0f64..50.0, tau_l in -50.0f64..50.0,
    ) {
        prop_assert_eq!(p.validate(), Ok(()));
        let u = SVector::<f64, 2>::new(tau_r, tau_l);
        let generated = wip_dynamics::state_derivative(&p, &x, &u);
        let independent = numeric::state_derivative(&p, &x, &u).expect("S^T M S is invertible");
        prop_assert!(relative_difference(&generated, &independent) <= 1e-9,
            "difference {:e}", relative_difference(&generated, &independent));
    }

    #[test]
    fn proptest_torques_from_w_give_the_commanded_yaw_and_pitch_accelerations(
        p in arbitrary_params(), x in arbitrary_state(), w_1 in -20.0f64..20.0, w_2 in -20.0f64..20.0,
    ) {
        let w = SVector::<f64, 2>::new(w_1, w_2);
        let tau = wip_dynamics::torques_from_w(&p, &x, &w);
        // Through the independent model, so the check does not reuse the generated f and g.
        let derivative = numeric::state_derivative(&p, &x, &tau).expect("S^T M S is invertible");
        let scale = 1.0 + w_1.abs() + w_2.abs() + derivative.norm();
        prop_assert!((derivative[6] - w_1).abs() <= 1e-9 * scale, "theta'' {} vs w1 {}", derivative[6], w_1);
        prop_assert!((derivative[4] - w_2).abs() <= 1e-9 * scale, "alpha'' {} vs w2 {}", derivative[4], w_2);
        // And the two stages compose: (w) -> (v) -> (tau).
        let staged = wip_dynamics::torques_from_v(&p, x[3], &wip_dynamics::v_from_w(&p, &x, &w));
        prop_assert!((staged - tau).norm() <= 1e-9 * (1.0 + tau.norm()));
    }

    #[test]
    fn proptest_f_ss_is_the_speed_rate_at_zero_pitch_rate_and_w2_zero(
        p in arbitrary_params(), x in arbitrary_state(), w_1 in -20.0f64..20.0,
    ) {
        let mut steady = x;
        steady[4] = 0.0;
        let tau = wip_dynamics::torques_from_w(&p, &steady, &SVector::<f64, 2>::new(w_1, 0.0));
        let derivative = numeric::state_derivative(&p, &steady, &tau).expect("S^T M S is invertible");
        let f_ss = wip_dynamics::f_ss(&p, steady[3], steady[6]);
        prop_assert!((derivative[5] - f_ss).abs() <= 1e-9 * (1.0 + f_ss.abs() + derivative.norm()),
            "v' {} vs f_ss {}", derivative[5], f_ss);
    }

    #[test]
    fn proptest_energy_rate_is_the_motor_power(
        p in arbitrary_params(), x in arbitrary_state(), tau_r in -50.0f64..50.0, tau_l in -50.0f64..50.0,
    ) {
        // dE/dt along the generated dynamics, by a central difference of the
        // generated total energy, equals τ_r (φ̇_r − α̇) + τ_l (φ̇_l − α̇).
        let u = SVector::<f64, 2>::new(tau_r, tau_l);
        let derivative = wip_dynamics::state_derivative(&p, &x, &u);
        let h = 1e-5;
        let rate = (wip_dynamics::total_energy(&p, &(x + derivative * h))
            - wip_dynamics::total_energy(&p, &(x - derivative * h))) / (2.0 * h);
        let (alpha_dot, v, theta_dot) = (x[4], x[5], x[6]);
        let right_wheel = (v + p.b * theta_dot) / p.r;
        let left_wheel = (v - p.b * theta_dot) / p.r;
        let power = tau_r * (right_wheel - alpha_dot) + tau_l * (left_wheel - alpha_dot);
        // The generated axle rates are these relative wheel rates.
        let rates = wip_dynamics::axle_rates(&p, &x);
        prop_assert!((rates[0] - (right_wheel - alpha_dot)).abs() <= 1e-12 * (1.0 + rates[0].abs()));
        prop_assert!((rates[1] - (left_wheel - alpha_dot)).abs() <= 1e-12 * (1.0 + rates[1].abs()));
        // Central differences: truncation O(h²), rounding about 1e-16 |E| / h.
        let scale = 1.0 + power.abs() + wip_dynamics::total_energy(&p, &x).abs();
        prop_assert!((rate - power).abs() <= 1e-6 * scale, "dE/dt {} vs power {}", rate, power);
    }
}

#[test]
fn corrected_appendix_transcription_agrees_with_the_generated_code() {
    // The benchmark's baseline must compute the same thing: the corrected (80)–(89).
    let mut sampler = Sampler::new(89);
    let mut worst: f64 = 0.0;
    for _ in 0..1000 {
        let p = sampler.params();
        let x = sampler.state();
        let (f2, g) = wip_dynamics::f2_and_g(&p, &x);
        let (f2_t, g_t) = wip_tests::transcription::f2_and_g(&p, &x);
        let scale = f2.norm() + g.norm();
        for i in 0..3 {
            worst = worst.max((f2[i] - f2_t[i]).abs() / scale);
            for j in 0..2 {
                worst = worst.max((g[(i, j)] - g_t[i][j]).abs() / scale);
            }
        }
    }
    println!("largest difference of the transcription, relative to |f2| + |g|: {worst:e}");
    assert!(worst <= 1e-12, "difference {worst:e}");
}

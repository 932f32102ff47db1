//! The Jacobians, `linearize`, the `Model` types and the general model of the
//! generated crate, checked three ways: against Symbolica's evaluation of the
//! derived expressions and their symbolic derivatives, against the independent
//! numeric Lagrangian of `wip_tests::numeric` differentiated by dual numbers,
//! and by property tests.

use std::collections::BTreeMap;

use nalgebra::{SMatrix, SVector};
use proptest::prelude::*;
use wip_derive::lie::jacobian;
use wip_derive::variables::{Argument, INPUTS, STATE, TAU_L, TAU_R, W_1, W_2};
use wip_derive::{DerivedModel, Expr, Matrix};
use wip_dynamics::general::Params as GeneralParams;
use wip_dynamics::{LinearizeError, Model, Params, State, Torques};
use wip_tests::numeric;
use wip_tests::oracle::{evaluate, values, WorstCase};
use wip_tests::sampling::Sampler;
use wip_tests::symbolica_lock;

/// ẋ = f + g u as a column of exact expressions.
fn derivative_column(model: &DerivedModel) -> Matrix {
    let tau_r = Expr::var(TAU_R);
    let tau_l = Expr::var(TAU_L);
    Matrix::from_fn(7, 1, |i, _| {
        &(model.drift.get(i, 0) + &(model.input_fields.get(i, 0) * &tau_r))
            + &(model.input_fields.get(i, 1) * &tau_l)
    })
}

/// The symbolic Jacobians of a model, for evaluation at points.
fn symbolic_jacobians(model: &DerivedModel) -> (Matrix, Matrix) {
    let column = derivative_column(model);
    (jacobian(&column, &STATE), jacobian(&column, &INPUTS))
}

fn evaluate_matrix<const R: usize, const C: usize>(
    m: &Matrix,
    at: &BTreeMap<Argument, f64>,
) -> SMatrix<f64, R, C> {
    SMatrix::<f64, R, C>::from_fn(|i, j| evaluate(m.get(i, j), at))
}

fn random_input(sampler: &mut Sampler) -> Torques {
    Torques::new(sampler.uniform(-20.0, 20.0), sampler.uniform(-20.0, 20.0))
}

#[test]
fn jacobians_and_model_methods_equal_symbolica_evaluation_at_1000_random_points() {
    let guard = symbolica_lock();
    let model = wip_tests::paper(&guard);
    let (by_state, by_input) = symbolic_jacobians(model);
    let mut sampler = Sampler::new(2026);
    let mut worst = WorstCase::new();
    for _ in 0..1000 {
        let p = sampler.params();
        let x = sampler.state();
        let u = random_input(&mut sampler);
        let at = values(&GeneralParams::from(p), &x, &[(TAU_R, u[0]), (TAU_L, u[1])]);
        let (a, b) = wip_dynamics::jacobians(&p, &x, &u);
        worst.matrices("d(x')/dx", &a, &evaluate_matrix(&by_state, &at));
        worst.matrices("d(x')/du", &b, &evaluate_matrix(&by_input, &at));
        // The composed kernel: the same Jacobians, and x' to rounding.
        let (rate, a_composed, b_composed) =
            wip_dynamics::state_derivative_and_jacobians(&p, &x, &u);
        assert_eq!((a_composed, b_composed), (a, b));
        worst.matrices(
            "x' of state_derivative_and_jacobians",
            &rate,
            &wip_dynamics::state_derivative(&p, &x, &u),
        );
        // The Model path computes the same operations in the same order.
        let m = Model::new(&p).unwrap();
        assert_eq!(m.jacobians(&x, &u), (a, b));
        assert_eq!(
            m.state_derivative_and_jacobians(&x, &u),
            (rate, a_composed, b_composed)
        );
        assert_eq!(m.f2(&x), wip_dynamics::f2(&p, &x));
        assert_eq!(m.g(&x), wip_dynamics::g(&p, &x));
        assert_eq!(m.f2_and_g(&x), wip_dynamics::f2_and_g(&p, &x));
        assert_eq!(
            m.state_derivative(&x, &u),
            wip_dynamics::state_derivative(&p, &x, &u)
        );
        let w = SVector::<f64, 2>::new(u[0] * 0.3, u[1] * 0.3);
        assert_eq!(
            m.torques_from_w(&x, &w),
            wip_dynamics::torques_from_w(&p, &x, &w)
        );
        assert_eq!(m.total_energy(&x), wip_dynamics::total_energy(&p, &x));
    }
    println!(
        "paper Jacobians, largest relative difference from Symbolica over 1000 points: {:e} ({})",
        worst.relative, worst.what
    );
    assert!(
        worst.relative <= 1e-11,
        "{:e} at {}",
        worst.relative,
        worst.what
    );
}

#[test]
fn general_model_equals_symbolica_evaluation_at_1000_random_points() {
    let guard = symbolica_lock();
    let model = wip_tests::general(&guard);
    let feedback = wip_tests::general_feedback(&guard);
    let (by_state, by_input) = symbolic_jacobians(model);
    let column = derivative_column(model);
    let mut sampler = Sampler::new(1957);
    let mut worst = WorstCase::new();
    for _ in 0..1000 {
        let p = sampler.general_params();
        let x = sampler.state();
        let u = random_input(&mut sampler);
        let w = SVector::<f64, 2>::new(sampler.uniform(-10.0, 10.0), sampler.uniform(-10.0, 10.0));
        let at = values(
            &p,
            &x,
            &[(TAU_R, u[0]), (TAU_L, u[1]), (W_1, w[0]), (W_2, w[1])],
        );
        let rate = wip_dynamics::general::state_derivative(&p, &x, &u);
        let reference = evaluate_matrix::<7, 1>(&column, &at);
        worst.matrices("state_derivative", &rate, &reference);
        let (f2, g) = wip_dynamics::general::f2_and_g(&p, &x);
        assert_eq!(f2, wip_dynamics::general::f2(&p, &x));
        let g_alone = wip_dynamics::general::g(&p, &x);
        worst.matrices("g vs f2_and_g", &g_alone, &g);
        worst.matrices(
            "f2",
            &f2,
            &SVector::<f64, 3>::from_fn(|i, _| evaluate(model.drift.get(4 + i, 0), &at)),
        );
        worst.matrices(
            "g",
            &g,
            &SMatrix::<f64, 3, 2>::from_fn(|i, j| evaluate(model.input_fields.get(4 + i, j), &at)),
        );
        let (a, b) = wip_dynamics::general::jacobians(&p, &x, &u);
        worst.matrices("d(x')/dx", &a, &evaluate_matrix(&by_state, &at));
        worst.matrices("d(x')/du", &b, &evaluate_matrix(&by_input, &at));
        let alpha = x[3];
        let scalar = |worst: &mut WorstCase, what: &str, value: f64, e: &Expr| {
            worst.compare(what, value, evaluate(e, &at));
        };
        scalar(
            &mut worst,
            "d_alpha",
            wip_dynamics::general::d_alpha(&p, alpha),
            &model.d_alpha,
        );
        scalar(
            &mut worst,
            "g_alpha",
            wip_dynamics::general::g_alpha(&p, alpha),
            &model.g_alpha,
        );
        let (g1_5, g1_6) = wip_dynamics::general::g1_pitch_and_speed(&p, alpha);
        scalar(&mut worst, "g1_5", g1_5, &feedback.g1_5);
        scalar(&mut worst, "g1_6", g1_6, &feedback.g1_6);
        scalar(
            &mut worst,
            "f_ss",
            wip_dynamics::general::f_ss(&p, alpha, x[6]),
            &feedback.f_ss,
        );
        let v = wip_dynamics::general::v_from_w(&p, &x, &w);
        scalar(&mut worst, "v_1", v[0], &feedback.v1_of_w);
        scalar(&mut worst, "v_2", v[1], &feedback.v2_of_w);
        let tau = wip_dynamics::general::torques_from_w(&p, &x, &w);
        scalar(&mut worst, "tau_r(w)", tau[0], &feedback.tau_r_of_w);
        scalar(&mut worst, "tau_l(w)", tau[1], &feedback.tau_l_of_w);
        scalar(
            &mut worst,
            "total_energy",
            wip_dynamics::general::total_energy(&p, &x),
            &model.total_energy_of_state,
        );
        let m = wip_dynamics::general::Model::new(&p).unwrap();
        assert_eq!(m.jacobians(&x, &u), (a, b));
        assert_eq!(m.state_derivative(&x, &u), rate);
        // The composed kernel solves the same equations in the same order.
        let composed = wip_dynamics::general::state_derivative_and_jacobians(&p, &x, &u);
        assert_eq!(composed, (rate, a, b));
        assert_eq!(m.state_derivative_and_jacobians(&x, &u), composed);
    }
    println!(
        "general model, largest relative difference from Symbolica over 1000 points: {:e} ({})",
        worst.relative, worst.what
    );
    assert!(
        worst.relative <= 1e-10,
        "{:e} at {}",
        worst.relative,
        worst.what
    );
}

#[test]
fn the_symbolica_oracle_catches_a_wrong_product_of_inertia() {
    // The comparison above can fail: the general Jacobians at I_xz against
    // Symbolica's at I_xz + 1 % differ far beyond its tolerance.
    let guard = symbolica_lock();
    let model = wip_tests::general(&guard);
    let (by_state, _) = symbolic_jacobians(model);
    let mut sampler = Sampler::new(3);
    let p = sampler.general_params();
    let x = sampler.state();
    let u = random_input(&mut sampler);
    let wrong = GeneralParams {
        i_xz: p.i_xz * 1.01,
        ..p
    };
    let at = values(&wrong, &x, &[(TAU_R, u[0]), (TAU_L, u[1])]);
    let mut worst = WorstCase::new();
    worst.matrices(
        "d(x')/dx",
        &wip_dynamics::general::jacobians(&p, &x, &u).0,
        &evaluate_matrix(&by_state, &at),
    );
    assert!(worst.relative > 1e-6, "{:e}", worst.relative);
}

#[test]
fn jacobians_agree_with_the_numeric_lagrangian_differentiated_by_dual_numbers() {
    let mut sampler = Sampler::new(4242);
    let mut paper = WorstCase::new();
    let mut general = WorstCase::new();
    for _ in 0..1000 {
        let p = sampler.general_params();
        let x = sampler.state();
        let u = random_input(&mut sampler);
        let (a, b) = wip_dynamics::general::jacobians(&p, &x, &u);
        let (a_n, b_n) = numeric::general_jacobians(&p, &x, &u);
        general.matrices("general d(x')/dx", &a, &a_n);
        general.matrices("general d(x')/du", &b, &b_n);
        let rate = wip_dynamics::general::state_derivative(&p, &x, &u);
        let rate_n = numeric::general_state_derivative_checked(&p, &x, &u).unwrap();
        general.matrices("general state_derivative", &rate, &rate_n);
        let paper_p = p.paper();
        let (a, b) = wip_dynamics::jacobians(&paper_p, &x, &u);
        let (a_n, b_n) = numeric::jacobians(&paper_p, &x, &u);
        paper.matrices("paper d(x')/dx", &a, &a_n);
        paper.matrices("paper d(x')/du", &b, &b_n);
    }
    println!(
        "Jacobians against the numeric Lagrangian over 1000 points: paper {:e} ({}), general {:e} ({})",
        paper.relative, paper.what, general.relative, general.what
    );
    assert!(
        paper.relative <= 1e-9,
        "{:e} at {}",
        paper.relative,
        paper.what
    );
    assert!(
        general.relative <= 1e-9,
        "{:e} at {}",
        general.relative,
        general.what
    );
}

#[test]
fn the_numeric_oracle_catches_a_wrong_forward_offset() {
    let mut sampler = Sampler::new(5);
    let p = sampler.general_params();
    let x = sampler.state();
    let u = random_input(&mut sampler);
    let wrong = GeneralParams {
        c_x: p.c_x + 0.01 * p.c_z,
        ..p
    };
    let mut worst = WorstCase::new();
    worst.matrices(
        "d(x')/dx",
        &wip_dynamics::general::jacobians(&p, &x, &u).0,
        &numeric::general_jacobians(&wrong, &x, &u).0,
    );
    assert!(worst.relative > 1e-6, "{:e}", worst.relative);
}

#[test]
fn linearize_at_rest_and_moving_straight_and_refuses_other_states() {
    let p = Params::table_i();
    let rest = State::zeros();
    let (a, b) = wip_dynamics::linearize(&p, &rest, &Torques::zeros()).unwrap();
    assert_eq!(
        (a, b),
        wip_dynamics::jacobians(&p, &rest, &Torques::zeros())
    );
    // At rest the lateral position y_o is untouched by every state and input.
    assert!(a.row(1).iter().all(|v| *v == 0.0) && b.row(1).iter().all(|v| *v == 0.0));
    // Moving straight at 2 m/s: a relative equilibrium; ẏ_o = v θ now.
    let mut straight = State::zeros();
    straight[5] = 2.0;
    let (a, _) = wip_dynamics::linearize(&p, &straight, &Torques::zeros()).unwrap();
    assert_eq!(a[(1, 2)], 2.0);
    // Tilted without torque: α̈ ≠ 0, and the error names the row and residual.
    let mut tilted = State::zeros();
    tilted[3] = 0.1;
    let error = wip_dynamics::linearize(&p, &tilted, &Torques::zeros()).unwrap_err();
    match error {
        LinearizeError::NotAnEquilibrium { row, residual, .. } => {
            assert_eq!(row, "alpha_dot");
            assert!(residual > 0.1, "{residual}");
        }
        other => panic!("{other:?}"),
    }
    assert!(error.to_string().contains("d(alpha_dot)/dt"), "{error}");
    // Turning at a constant rate is not an equilibrium of θ.
    let mut turning = State::zeros();
    turning[6] = 0.5;
    let error = wip_dynamics::linearize(&p, &turning, &Torques::zeros()).unwrap_err();
    assert!(
        matches!(error, LinearizeError::NotAnEquilibrium { row: "theta", .. }),
        "{error:?}"
    );
    let mut bad = State::zeros();
    bad[4] = f64::NAN;
    let error = wip_dynamics::linearize(&p, &bad, &Torques::zeros()).unwrap_err();
    assert!(error.to_string().contains("`alpha_dot` = NaN"), "{error}");
}

#[test]
fn the_general_model_balances_at_its_upright_pitch() {
    let mut sampler = Sampler::new(77);
    for _ in 0..100 {
        let p = sampler.general_params();
        let mut upright = State::zeros();
        upright[3] = wip_dynamics::general::upright_pitch(&p);
        wip_dynamics::general::linearize(&p, &upright, &Torques::zeros())
            .unwrap_or_else(|e| panic!("{e} at {p:?}"));
        if p.c_x.abs() > 1e-3 {
            assert!(
                wip_dynamics::general::linearize(&p, &State::zeros(), &Torques::zeros()).is_err()
            );
        }
    }
}

#[test]
fn model_new_and_general_validate_reject_bad_parameters_by_name() {
    let bad = Params {
        c_z: -0.1,
        ..Params::table_i()
    };
    let error = Model::new(&bad).unwrap_err();
    assert_eq!(error.name, "c_z");
    let general = GeneralParams {
        i_xz: 3.0,
        ..GeneralParams::table_i()
    };
    let error = general.validate().unwrap_err();
    assert_eq!(error.name, "i_xz");
    assert!(error.to_string().contains("positive-definite"), "{error}");
    let nan = GeneralParams {
        c_x: f64::NAN,
        ..GeneralParams::table_i()
    };
    assert_eq!(
        wip_dynamics::general::Model::new(&nan).unwrap_err().name,
        "c_x"
    );
    assert_eq!(
        GeneralParams::table_i(),
        GeneralParams::from(Params::table_i())
    );
}

/// Parameters of every field a factor of 0.1 to 10 times Table I's (shared
/// with the sensors' property tests).
pub(crate) fn arbitrary_params() -> impl Strategy<Value = Params> {
    // Every field a factor of 0.1 to 10 times its Table I value.
    prop::collection::vec(0.1f64..10.0, Params::FIELD_NAMES.len()).prop_map(|factors| {
        let mut p = Params::table_i();
        for ((_, value), factor) in p.fields_mut().into_iter().zip(factors) {
            *value *= factor;
        }
        p
    })
}

/// States with |α| < 1.5 rad and rates of a few units.
pub(crate) fn arbitrary_state() -> impl Strategy<Value = State> {
    prop::array::uniform7(-1.0f64..1.0).prop_map(|r| {
        State::from([
            5.0 * r[0],
            5.0 * r[1],
            3.2 * r[2],
            1.5 * r[3],
            5.0 * r[4],
            10.0 * r[5],
            5.0 * r[6],
        ])
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn proptest_general_model_at_zero_offset_equals_the_paper_model(
        p in arbitrary_params(), x in arbitrary_state(), tau_r in -50.0f64..50.0, tau_l in -50.0f64..50.0,
    ) {
        let u = Torques::new(tau_r, tau_l);
        let general = GeneralParams::from(p);
        let mut worst = WorstCase::new();
        worst.matrices("state_derivative", &wip_dynamics::general::state_derivative(&general, &x, &u), &wip_dynamics::state_derivative(&p, &x, &u));
        let (a, b) = wip_dynamics::general::jacobians(&general, &x, &u);
        let (a_p, b_p) = wip_dynamics::jacobians(&p, &x, &u);
        worst.matrices("A", &a, &a_p);
        worst.matrices("B", &b, &b_p);
        let w = SVector::<f64, 2>::new(tau_r * 0.2, tau_l * 0.2);
        worst.matrices("torques_from_w", &wip_dynamics::general::torques_from_w(&general, &x, &w), &wip_dynamics::torques_from_w(&p, &x, &w));
        worst.compare_with_floor("f_ss", wip_dynamics::general::f_ss(&general, x[3], x[6]), wip_dynamics::f_ss(&p, x[3], x[6]), 1e-9);
        prop_assert!(worst.relative <= 1e-10, "{:e} at {}", worst.relative, worst.what);
    }

    #[test]
    fn proptest_general_torques_from_w_give_the_commanded_accelerations_through_the_numeric_model(
        p in arbitrary_params(), x in arbitrary_state(), offset in -0.5f64..0.5, product in -0.5f64..0.5,
        w_1 in -20.0f64..20.0, w_2 in -20.0f64..20.0,
    ) {
        // (43)–(44) for the general model, checked through the independent
        // numeric Lagrangian, so the check does not reuse the generated f and g.
        let general = GeneralParams {
            c_x: offset * p.c_z,
            i_xz: product * (p.i_xx * p.i_zz).sqrt(),
            ..GeneralParams::from(p)
        };
        let w = SVector::<f64, 2>::new(w_1, w_2);
        let tau = wip_dynamics::general::torques_from_w(&general, &x, &w);
        let rate = numeric::general_state_derivative_checked(&general, &x, &tau).expect("finite");
        let scale = 1.0 + w_1.abs() + w_2.abs() + rate.norm();
        prop_assert!((rate[6] - w_1).abs() <= 1e-9 * scale, "theta'' {} vs w1 {}", rate[6], w_1);
        prop_assert!((rate[4] - w_2).abs() <= 1e-9 * scale, "alpha'' {} vs w2 {}", rate[4], w_2);
        let staged = wip_dynamics::general::torques_from_v(&general, x[3], &wip_dynamics::general::v_from_w(&general, &x, &w));
        prop_assert!((staged - tau).norm() <= 1e-9 * (1.0 + tau.norm()));
    }

    #[test]
    fn proptest_jacobians_are_the_limit_of_central_differences(
        p in arbitrary_params(), x in arbitrary_state(), tau_r in -50.0f64..50.0, tau_l in -50.0f64..50.0,
    ) {
        // A property that needs neither oracle: (f(x + h e_j) − f(x − h e_j)) / 2h
        // approaches column j of ∂ẋ/∂x with error O(h²).
        let u = Torques::new(tau_r, tau_l);
        let (a, b) = wip_dynamics::jacobians(&p, &x, &u);
        let h = 1e-6;
        let scale = 1.0 + a.amax() + b.amax();
        for j in 0..7 {
            let mut step = State::zeros();
            step[j] = h;
            let difference = (wip_dynamics::state_derivative(&p, &(x + step), &u)
                - wip_dynamics::state_derivative(&p, &(x - step), &u)) / (2.0 * h);
            for i in 0..7 {
                prop_assert!((difference[i] - a[(i, j)]).abs() <= 1e-5 * scale,
                    "d(x'[{}])/dx[{}]: difference {} vs {}", i, j, difference[i], a[(i, j)]);
            }
        }
        for j in 0..2 {
            let mut step = Torques::zeros();
            step[j] = h;
            let difference = (wip_dynamics::state_derivative(&p, &x, &(u + step))
                - wip_dynamics::state_derivative(&p, &x, &(u - step))) / (2.0 * h);
            for i in 0..7 {
                prop_assert!((difference[i] - b[(i, j)]).abs() <= 1e-5 * scale);
            }
        }
    }
}

#[test]
fn general_state_derivative_with_rotors_agrees_with_the_numeric_lagrangian_to_1e_12() {
    // The rotors' energy Σ ½ J_r (α̇ + N (φ̇ − α̇))² written independently in
    // the numeric Lagrangian; |N| up to 50, N² J_r up to 30 I_wa, both signs.
    let mut sampler = Sampler::new(2405);
    let mut worst = WorstCase::new();
    for _ in 0..1000 {
        let p = sampler.general_params();
        let x = sampler.state();
        let u = random_input(&mut sampler);
        let rate = wip_dynamics::general::state_derivative(&p, &x, &u);
        let reference = numeric::general_state_derivative_checked(&p, &x, &u).unwrap();
        worst.matrices("state_derivative", &rate, &reference);
    }
    println!(
        "general state_derivative with rotors against the numeric Lagrangian, 1000 points: {:e} ({})",
        worst.relative, worst.what
    );
    assert!(
        worst.relative <= 1e-12,
        "{:e} at {}",
        worst.relative,
        worst.what
    );
}

#[test]
fn the_rotor_oracle_catches_the_reflected_inertia_shortcut() {
    // The common shortcut puts N² J_r on the wheels' diagonal alone, which is
    // the rotor turning at N φ̇ and forgets that it turns relative to the body:
    // in the numeric Lagrangian that is I_wa + N² J_r with no rotor. The
    // emitted model must differ from it by far more than its tolerance.
    let mut sampler = Sampler::new(2406);
    let mut worst = WorstCase::new();
    for _ in 0..20 {
        let p = sampler.general_params();
        let x = sampler.state();
        let u = random_input(&mut sampler);
        let shortcut = GeneralParams {
            i_wa: p.i_wa + p.gear_ratio * p.gear_ratio * p.rotor_inertia,
            rotor_inertia: 0.0,
            gear_ratio: 1.0,
            ..p
        };
        worst.matrices(
            "state_derivative",
            &wip_dynamics::general::state_derivative(&p, &x, &u),
            &numeric::general_state_derivative_checked(&shortcut, &x, &u).unwrap(),
        );
    }
    assert!(worst.relative > 1e-3, "{:e}", worst.relative);
}

#[test]
fn at_zero_rotor_inertia_the_general_kernel_equals_the_one_before_the_rotors() {
    // J_r = 0, N = 1 against the kernel emitted before the rotors were added
    // (`wip_tests::before_rotors`, a frozen copy): bit for bit where the
    // emitted evaluation order is unchanged, and within 1e-15 relative to the
    // output's scale where it is not.
    let mut sampler = Sampler::new(2407);
    let mut identical = 0usize;
    let mut compared = 0usize;
    let mut worst = WorstCase::new();
    for _ in 0..1000 {
        let p = GeneralParams {
            rotor_inertia: 0.0,
            gear_ratio: 1.0,
            ..sampler.general_params()
        };
        let x = sampler.state();
        let (sin_alpha, cos_alpha) = x[3].sin_cos();
        let (alpha_dot, v, theta_dot) = (x[4], x[5], x[6]);
        let now = wip_dynamics::general::kernels::reduced_terms(
            &p, sin_alpha, cos_alpha, alpha_dot, v, theta_dot,
        );
        let before = wip_tests::before_rotors::reduced_terms(
            &p, sin_alpha, cos_alpha, alpha_dot, v, theta_dot,
        );
        let scale = before.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (i, (a, b)) in now.iter().zip(before.iter()).enumerate() {
            compared += 1;
            identical += usize::from(a.to_bits() == b.to_bits());
            worst.compare_with_floor(&format!("reduced_terms[{i}]"), *a, *b, scale);
        }
    }
    println!(
        "J_r = 0 against the kernel before the rotors: {identical} of {compared} outputs bit for bit, worst {:e} ({})",
        worst.relative, worst.what
    );
    assert!(
        worst.relative <= 1e-15,
        "{:e} at {}",
        worst.relative,
        worst.what
    );
}

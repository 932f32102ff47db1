//! Exact checks of the derivation of Section II: structure, printed matrices,
//! and the physics identities, each with a mutation that the check must catch.

use wip_derive::printed::{compare_energies, Comparison};
use wip_derive::proofs::{
    constraint_times_null_space, energy_balance_residual, rate_along_dynamics,
};
use wip_derive::variables::{
    Argument, Var, ALPHA, ALPHA_DOT, COS_ALPHA, C_X, C_Z, G, GEAR_RATIO, I_WA, I_XZ, I_YY, M_B,
    M_W, R, ROTOR_INERTIA, TAU_L, TAU_R, THETA, THETA_DOT, V,
};
use wip_derive::{derive_with_energies, DerivedModel, Expr, Matrix, Variant};
use wip_tests::{symbolica_lock, SymbolicaLock};

fn parse(text: &str) -> Expr {
    Expr::parse(text).unwrap_or_else(|e| panic!("cannot parse `{text}`: {e}"))
}

fn parse_matrix(rows: &[&[&str]]) -> Matrix {
    Matrix::from_rows(
        rows.iter()
            .map(|r| r.iter().map(|t| parse(t)).collect())
            .collect(),
    )
}

/// A copy of the paper model, derived once per test binary.
fn paper(lock: &SymbolicaLock) -> DerivedModel {
    wip_tests::paper(lock).clone()
}

/// A copy of the general model, derived once per test binary.
fn general(lock: &SymbolicaLock) -> DerivedModel {
    wip_tests::general(lock).clone()
}

#[test]
fn canonical_form_proves_trigonometric_identities() {
    let _guard = symbolica_lock();
    assert!(parse("sin(alpha)^2 + cos(alpha)^2 - 1").is_zero());
    assert!(parse("sin(2*alpha) - 2*sin(alpha)*cos(alpha)").is_zero());
    assert!(parse("sin(3*alpha) - 3*sin(alpha) + 4*sin(alpha)^3").is_zero());
    assert!(parse("cos(2*theta) - 1 + 2*sin(theta)^2").is_zero());
    // A denominator with a sine is rationalised, so equal fractions have one form.
    assert_eq!(
        parse("1/(M_b + sin(alpha))"),
        parse("(M_b - sin(alpha))/(M_b^2 - 1 + cos(alpha)^2)")
    );
    // And the zero test fails on what is not an identity.
    assert!(!parse("sin(alpha)^2 + cos(alpha)^2").is_zero());
    assert!(!parse("sin(2*alpha) - sin(alpha)*cos(alpha)").is_zero());
}

#[test]
fn canonical_form_rejects_expressions_outside_its_class() {
    let _guard = symbolica_lock();
    assert!(Expr::parse("unknown_symbol + 1").is_err());
    assert!(Expr::parse("exp(alpha)").is_err());
    assert!(Expr::parse("sin(alpha/2)").is_err());
    assert!(Expr::parse("alpha").is_err());
    assert!(Expr::parse("M_b^(1/2)").is_err());
    assert!(Expr::zero().inverse().is_err());
}

#[test]
fn eq_6_input_matrix_matches_printed() {
    let guard = symbolica_lock();
    // (6), as printed.
    let printed = parse_matrix(&[
        &["0", "0"],
        &["0", "0"],
        &["0", "0"],
        &["-1", "-1"],
        &["1", "0"],
        &["0", "1"],
    ]);
    for model in [paper(&guard), general(&guard)] {
        assert!(
            model.input_matrix.equals(&printed),
            "{:?}",
            model.input_matrix
        );
    }
}

#[test]
fn eq_7_constraint_matrix_matches_printed() {
    let guard = symbolica_lock();
    // (7), as printed.
    let printed = parse_matrix(&[
        &["-sin(theta)", "cos(theta)", "0", "0", "0", "0"],
        &["cos(theta)", "sin(theta)", "b", "0", "-R", "0"],
        &["cos(theta)", "sin(theta)", "-b", "0", "0", "-R"],
    ]);
    assert!(paper(&guard).constraint_matrix.equals(&printed));
}

#[test]
fn eq_8_null_space_matches_printed() {
    let guard = symbolica_lock();
    // (8), as printed.
    let printed = parse_matrix(&[
        &["0", "cos(theta)", "0"],
        &["0", "sin(theta)", "0"],
        &["0", "0", "1"],
        &["1", "0", "0"],
        &["0", "1/R", "b/R"],
        &["0", "1/R", "-b/R"],
    ]);
    assert!(paper(&guard).null_space.equals(&printed));
}

#[test]
fn eq_8_null_space_is_annihilated_by_the_constraints() {
    let guard = symbolica_lock();
    for model in [paper(&guard), general(&guard)] {
        assert!(constraint_times_null_space(&model).is_zero());
    }
}

#[test]
fn eq_8_constraint_product_detects_a_perturbed_null_space() {
    let guard = symbolica_lock();
    let model = paper(&guard);
    // Mutation: the right wheel's rate (v + b θ̇)/R becomes (v + 2 b θ̇)/R.
    let mut wrong = model.clone();
    wrong.null_space.set(4, 2, parse("2*b/R"));
    let residual = constraint_times_null_space(&wrong);
    assert!(!residual.is_zero());
    assert!(residual.get(1, 2).equals(&parse("-b")), "{:?}", residual);
}

#[test]
fn eq_80_d_alpha_matches_printed_with_sign_convention() {
    let guard = symbolica_lock();
    // (80), as printed.
    let printed = parse(
        "M_b^2*cos(alpha)^2*c_z^2*R^2 + ((-M_b^2 - 2*M_w*M_b)*c_z^2 - 2*I_yy*M_w - I_yy*M_b)*R^2 \
         - 2*M_b*c_z^2*I_wa - 2*I_yy*I_wa",
    );
    let model = paper(&guard);
    // The convention: D_α = −R² det of the (α̇, v) block of Sᵀ M S.
    assert!(
        model.d_alpha.equals(&printed),
        "derived D_alpha = {}",
        model.d_alpha
    );
    let block_determinant = model
        .reduced_mass_matrix
        .select(&[0, 1], &[0, 1])
        .determinant();
    assert!((&(&parse("-R^2") * &block_determinant) - &printed).is_zero());
    // The opposite sign does not match.
    assert!(!(&(&parse("R^2") * &block_determinant) - &printed).is_zero());
}

#[test]
fn eq_81_g_alpha_matches_printed() {
    let guard = symbolica_lock();
    // (81), as printed.
    let printed = parse(
        "(-M_b*c_z^2 + I_zz - I_xx)*R^2*cos(alpha)^2 + (M_b*c_z^2 + I_xx + 2*I_wd + 2*b^2*M_w)*R^2 + 2*b^2*I_wa",
    );
    let model = paper(&guard);
    // The convention: G_α = R² (Sᵀ M S)_{θ̇θ̇}.
    assert!(
        model.g_alpha.equals(&printed),
        "derived G_alpha = {}",
        model.g_alpha
    );
}

#[test]
fn reduced_mass_matrix_is_block_diagonal_in_both_models() {
    let guard = symbolica_lock();
    for model in [paper(&guard), general(&guard)] {
        let m = &model.reduced_mass_matrix;
        assert!(m.is_symmetric());
        assert!(m.get(0, 2).is_zero() && m.get(1, 2).is_zero());
        // det(Sᵀ M S) = −D_α G_α / R⁴.
        let expected = &(&-&model.d_alpha * &model.g_alpha) * &parse("R^-4");
        assert!(m.determinant().equals(&expected));
    }
}

#[test]
fn energy_balance_holds_exactly_in_both_models() {
    let guard = symbolica_lock();
    for model in [paper(&guard), general(&guard)] {
        let residual = energy_balance_residual(&model).unwrap();
        assert!(
            residual.is_zero(),
            "{}: dE/dt - P = {}",
            model.variant,
            residual
        );
    }
}

#[test]
fn energy_balance_detects_a_perturbed_drift_term() {
    let guard = symbolica_lock();
    let mut model = paper(&guard);
    // Mutation: one extra term in f₂[1] (the pitch acceleration).
    let perturbed = model.drift.get(4, 0) + &parse("M_b*g*sin(alpha)/(I_yy + M_b*c_z^2)");
    model.drift.set(4, 0, perturbed);
    assert!(!energy_balance_residual(&model).unwrap().is_zero());
}

#[test]
fn energy_balance_detects_a_perturbed_input_field() {
    let guard = symbolica_lock();
    let mut model = general(&guard);
    // Mutation: the yaw acceleration per unit τ_l gets the wrong sign.
    let flipped = -model.input_fields.get(6, 1);
    model.input_fields.set(6, 1, flipped);
    assert!(!energy_balance_residual(&model).unwrap().is_zero());
}

#[test]
fn energy_balance_detects_a_wrong_motor_power() {
    let guard = symbolica_lock();
    let mut model = paper(&guard);
    // Mutation: forgetting that the motors sit on the pitching body (no −α̇).
    model.motor_power_of_state = parse("tau_r*(v + b*theta_dot)/R + tau_l*(v - b*theta_dot)/R");
    assert!(!energy_balance_residual(&model).unwrap().is_zero());
}

#[test]
fn energy_is_conserved_without_torque() {
    let guard = symbolica_lock();
    let model = paper(&guard);
    let rate = rate_along_dynamics(&model, &model.total_energy_of_state).unwrap();
    let unforced = rate
        .substitute(&[(TAU_R, &Expr::zero()), (TAU_L, &Expr::zero())])
        .unwrap();
    assert!(unforced.is_zero());
}

#[test]
fn eq_2_and_eq_3_differences_are_recorded() {
    let guard = symbolica_lock();
    let model = paper(&guard);
    let comparisons = compare_energies(&model).unwrap();
    let verdict = |claim: &str| {
        comparisons
            .iter()
            .find(|c| c.claim == claim)
            .unwrap_or_else(|| panic!("no comparison for {claim}"))
            .comparison
            .clone()
    };
    assert!(matches!(
        verdict("potential energy of the body"),
        Comparison::MatchesUnderConvention(_)
    ));
    match verdict("rotational kinetic energy of the wheels") {
        Comparison::Differs { correction } => assert!(correction.contains("I_wd")),
        other => panic!("(3) rotational should differ, got {other:?}"),
    }
    assert!(matches!(
        verdict("translational kinetic energy of the wheels"),
        Comparison::MatchesUnderConvention(_)
    ));
}

#[test]
fn eq_3_printed_wheel_energy_gives_same_dynamics() {
    let guard = symbolica_lock();
    let model = paper(&guard);
    // The printed translational energy of (3) in place of the derived one.
    let printed_translational = parse("M_w*R^2*(phi_r_dot^2 + phi_l_dot^2)/2");
    let with_printed = derive_with_energies(Variant::Paper, |e| {
        e.wheels_translational = printed_translational.clone();
    })
    .unwrap();
    assert!(with_printed.drift.equals(&model.drift));
    assert!(with_printed.input_fields.equals(&model.input_fields));
    // The printed rotational energy (2 I_wa θ̇², not 2 I_wd θ̇²) does change them.
    let with_printed_rotational = derive_with_energies(Variant::Paper, |e| {
        e.wheels_rotational = parse("(I_wa*phi_r_dot^2 + I_wa*phi_l_dot^2 + 2*I_wa*theta_dot^2)/2");
    })
    .unwrap();
    assert!(!with_printed_rotational.g_alpha.equals(&model.g_alpha));
    assert!(!with_printed_rotational.drift.equals(&model.drift));
}

#[test]
fn general_model_specialises_to_the_paper_model() {
    let guard = symbolica_lock();
    let (paper, general) = (paper(&guard), general(&guard));
    let (zero, one) = (Expr::zero(), Expr::one());
    let specialise = |e: &Expr| {
        e.substitute(&[
            (C_X, &zero),
            (I_XZ, &zero),
            (ROTOR_INERTIA, &zero),
            (GEAR_RATIO, &one),
        ])
        .unwrap()
    };
    assert!(general.drift.map(specialise).equals(&paper.drift));
    assert!(general
        .input_fields
        .map(specialise)
        .equals(&paper.input_fields));
    assert!(general
        .mass_matrix
        .map(specialise)
        .equals(&paper.mass_matrix));
    // And the general model really is more general: without the offsets,
    // the rotors alone still change the dynamics.
    assert!(!general.drift.equals(&paper.drift));
    let rotors_only = |e: &Expr| e.substitute(&[(C_X, &zero), (I_XZ, &zero)]).unwrap();
    assert!(!general.drift.map(rotors_only).equals(&paper.drift));
    // A rotor geared N = 1 turns with its wheel, so its J_r adds to I_wa.
    let direct_drive = |e: &Expr| {
        e.substitute(&[(C_X, &zero), (I_XZ, &zero), (GEAR_RATIO, &one)])
            .unwrap()
    };
    let heavier_wheel = &Expr::var(I_WA) + &Expr::var(ROTOR_INERTIA);
    let paper_with_heavier_wheels = |e: &Expr| e.substitute(&[(I_WA, &heavier_wheel)]).unwrap();
    assert!(general
        .mass_matrix
        .map(direct_drive)
        .equals(&paper.mass_matrix.map(paper_with_heavier_wheels)));
}

#[test]
fn body_angular_velocity_is_the_yaw_and_pitch_rates_in_the_body_frame() {
    let guard = symbolica_lock();
    // Computed from Rᵀ Ṙ; here compared with the textbook result.
    let expected = Matrix::column(vec![
        parse("-theta_dot*sin(alpha)"),
        parse("alpha_dot"),
        parse("theta_dot*cos(alpha)"),
    ]);
    assert!(paper(&guard).body_angular_velocity.equals(&expected));
}

#[test]
fn f1_is_the_kinematics_of_eq_15_with_rates() {
    let guard = symbolica_lock();
    let model = paper(&guard);
    // (15) prints (cos θ v, sin θ v, θ, α); the derivation gives the rates θ̇, α̇.
    let expected = Matrix::column(vec![
        parse("cos(theta)*v"),
        parse("sin(theta)*v"),
        parse("theta_dot"),
        parse("alpha_dot"),
    ]);
    assert!(model.drift.select(&[0, 1, 2, 3], &[0]).equals(&expected));
}

#[test]
fn numeric_cross_check_of_the_pitch_acceleration_at_a_point() {
    // Numbers are a cross-check of the exact proofs, never the proof.
    let guard = symbolica_lock();
    let model = paper(&guard);
    // Table I from the model description, and a state at rest.
    let mut values: std::collections::BTreeMap<Argument, f64> = wip_derive::variables::parameters()
        .filter(|(p, _)| !p.general_only)
        .map(|(p, variable)| (Argument::Var(variable), p.table_i))
        .collect();
    for (argument, value) in [
        (Argument::Angle(THETA), 0.3),
        (Argument::Angle(ALPHA), 0.2),
        (Argument::Var(ALPHA_DOT), 0.0),
        (Argument::Var(V), 0.0),
        (Argument::Var(THETA_DOT), 0.0),
    ] {
        values.insert(argument, value);
    }
    // At rest, the pitch acceleration is the gravity term of (87): K g sin α / D_α with
    // K = −M_b² R² c_z − 2 I_wa M_b c_z − 2 M_w R² M_b c_z.
    let f2_1 = model.drift.get(4, 0).evaluate(&values).unwrap();
    let table_i = |variable: Var| values[&Argument::Var(variable)];
    let (mb, mw, r, cz, iwa, iyy, g, a) = (
        table_i(M_B),
        table_i(M_W),
        table_i(R),
        table_i(C_Z),
        table_i(I_WA),
        table_i(I_YY),
        table_i(G),
        values[&Argument::Angle(ALPHA)],
    );
    let d = mb * mb * a.cos().powi(2) * cz * cz * r * r
        + ((-mb * mb - 2.0 * mw * mb) * cz * cz - 2.0 * iyy * mw - iyy * mb) * r * r
        - 2.0 * mb * cz * cz * iwa
        - 2.0 * iyy * iwa;
    let expected =
        (-mb * mb * r * r * cz - 2.0 * iwa * mb * cz - 2.0 * mw * r * r * mb * cz) * g * a.sin()
            / d;
    assert!(
        (f2_1 - expected).abs() <= 1e-12 * expected.abs(),
        "{f2_1} vs {expected}"
    );
}

#[test]
fn substitution_that_zeroes_a_denominator_is_an_error_not_a_panic() {
    let _guard = symbolica_lock();
    let e = Expr::parse("1/(1 - cos(alpha))").unwrap();
    let one = Expr::one();
    assert_eq!(
        e.substitute(&[(COS_ALPHA, &one)]),
        Err(wip_derive::AlgebraError::DivisionByZero)
    );
    // Away from the pole the substitution still works.
    let half = Expr::ratio(1, 2).unwrap();
    assert!(e
        .substitute(&[(COS_ALPHA, &half)])
        .unwrap()
        .equals(&Expr::int(2)));
}

#[test]
fn readable_form_writes_terms_conventionally_and_sorted() {
    let _guard = symbolica_lock();
    let e = Expr::parse("2*M_w*R^2 - I_xx*cos(alpha)^2 + M_b").unwrap();
    assert_eq!(e.readable(), "-I_xx*cos(alpha)^2 + 2*M_w*R^2 + M_b");
    let ratio = Expr::parse("sin(alpha)*theta_dot^2/(M_b + 2*M_w)").unwrap();
    assert_eq!(ratio.readable(), "(sin(alpha)*theta_dot^2)/(M_b + 2*M_w)");
    assert_eq!(
        ratio.readable_terms(),
        (
            vec!["sin(alpha)*theta_dot^2".to_string()],
            vec!["M_b".to_string(), "2*M_w".to_string()]
        )
    );
    assert_eq!(Expr::zero().readable(), "0");
}

#[test]
fn variable_map_parameters_are_the_description_parameters() {
    // Every parameter of the description is a variable of the algebra, and
    // every variable named like a parameter is one.
    let described: Vec<&str> = wip_derive::description::PARAMETERS
        .iter()
        .map(|p| p.symbol)
        .collect();
    let in_map: Vec<&str> = wip_derive::variables::parameters()
        .map(|(_, variable)| variable.name())
        .collect();
    assert_eq!(in_map, described);
}

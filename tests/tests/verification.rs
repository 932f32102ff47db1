//! Each check of the paper is a test named after its equation, asserting the
//! verdict the derivation gives; mutation tests show that the checker can fail.

use std::sync::OnceLock;

use wip_derive::lie::lie_bracket;
use wip_derive::model::STATE;
use wip_derive::variables::{COS_THETA, SIN_THETA, THETA_DOT, V, X_O, Y_O};
use wip_derive::Expr;
use wip_tests::symbolica_lock;
use wip_verify::check::{Alternative, Claim};
use wip_verify::{verify_model, Check, Verdict, Verification};

fn verification() -> &'static Verification {
    static RESULT: OnceLock<Verification> = OnceLock::new();
    RESULT.get_or_init(|| {
        let guard = symbolica_lock();
        let model = wip_tests::paper(&guard);
        let feedback = wip_tests::paper_feedback(&guard);
        verify_model(model, feedback).expect("every check runs")
    })
}

fn check(id: &str) -> &'static Check {
    verification()
        .checks
        .iter()
        .find(|c| c.id == id)
        .unwrap_or_else(|| panic!("no check `{id}`"))
}

fn assert_verdict(id: &str, verdict: Verdict) {
    let c = check(id);
    assert_eq!(c.verdict, verdict, "{id}: {c:#?}");
    if matches!(
        verdict,
        Verdict::Differs
            | Verdict::Ocr
            | Verdict::MatchesUnderConvention
            | Verdict::HoldsForPhysicalRobots
    ) {
        assert!(c.correction.is_some(), "{id} has no stated correction");
    }
}

#[test]
fn eq_2_and_eq_3_energies() {
    assert_verdict("eq2.energy.1", Verdict::MatchesUnderConvention);
    let differs = verification()
        .checks
        .iter()
        .filter(|c| c.equation == "3" && c.verdict == Verdict::Differs)
        .count();
    assert_eq!(
        differs, 1,
        "one difference in (3): the rotational wheel energy"
    );
}

#[test]
fn eq_6_input_matrix() {
    assert_verdict("eq6.E", Verdict::Matches);
}

#[test]
fn eq_7_constraint_matrix() {
    assert_verdict("eq7.A", Verdict::Matches);
}

#[test]
fn eq_8_null_space_and_a_times_s() {
    assert_verdict("eq8.S", Verdict::Matches);
    assert_verdict("eq8.A_times_S", Verdict::Matches);
    assert_verdict("II.energy_balance", Verdict::Matches);
}

#[test]
fn eq_80_d_alpha() {
    assert_verdict("eq80.D_alpha", Verdict::MatchesUnderConvention);
}

#[test]
fn eq_81_g_alpha() {
    assert_verdict("eq81.G_alpha", Verdict::Matches);
}

#[test]
fn eq_83_g1_entries() {
    assert_verdict("eq83.g1.5", Verdict::Differs);
    assert_verdict("eq83.g1.6", Verdict::Differs);
    assert_verdict("eq83.g1.7", Verdict::Ocr);
}

#[test]
fn eq_84_g2_entries() {
    for entry in ["5", "6", "7"] {
        assert_verdict(&format!("eq84.g2.{entry}"), Verdict::Matches);
    }
}

#[test]
fn eq_85_h_bar_and_eq_86_k_alpha() {
    assert_verdict("eq85.H_bar", Verdict::Matches);
    assert_verdict("eq86.K_alpha", Verdict::Matches);
}

#[test]
fn eq_87_f2_1_parts_and_row() {
    assert_verdict("eq87.f21_theta_dot", Verdict::Matches);
    assert_verdict("eq87.alpha_dot", Verdict::Matches);
    assert_verdict("eq87.f21_alpha", Verdict::Differs);
    assert_verdict("eq87.row", Verdict::Differs);
}

#[test]
fn eq_88_f2_2_parts_and_row() {
    assert_verdict("eq88.f22_theta_dot", Verdict::Matches);
    assert_verdict("eq88.f22_alpha", Verdict::Matches);
    assert_verdict("eq88.alpha_dot", Verdict::Differs);
    assert_verdict("eq88.row", Verdict::Differs);
}

#[test]
fn eq_89_f2_3() {
    assert_verdict("eq89.row", Verdict::Matches);
}

#[test]
fn eq_24_to_27_fields_after_feedback() {
    assert_verdict("eq24_25.fields", Verdict::Matches);
    assert_verdict("eq26.g1_5", Verdict::Matches);
    assert_verdict("eq27.g1_6", Verdict::Matches);
}

#[test]
fn section_3_g1_g2_commute_and_dim_g0() {
    assert_verdict("III.g1_g2", Verdict::Matches);
    assert_verdict("III.dim_G0", Verdict::Matches);
    assert_eq!(verification().lie.dim_g0, 2);
}

#[test]
fn eq_28_bracket_zero_patterns_and_dim_g1() {
    assert_verdict("eq28.f_g1", Verdict::Matches);
    assert_verdict("eq28.f_g2", Verdict::Matches);
    assert_verdict("eq28.g1_f_g1", Verdict::Matches);
    assert_verdict("eq28.dim_G1", Verdict::Matches);
    assert_verdict("III.dim_g1_bracket", Verdict::Matches);
}

#[test]
fn eq_29_and_eq_30_closure_to_r7() {
    assert_verdict("eq29.G1_tilde", Verdict::Matches);
    assert_verdict("eq30.eta_7", Verdict::MatchesUnderConvention);
    assert_verdict("III.closure", Verdict::Matches);
    assert_verdict("III.strong_accessibility", Verdict::Matches);
    assert_eq!(verification().lie.closure_dims, vec![4, 5, 6, 7]);
}

#[test]
fn eq_31_r_and_k_and_the_maximum_relative_degree() {
    assert_verdict("eq31.r", Verdict::Matches);
    assert_verdict("III.K", Verdict::Matches);
    assert_verdict("eq22.max_relative_degree", Verdict::Differs);
    let lie = &verification().lie;
    assert_eq!(
        (lie.r.clone(), lie.k.clone(), lie.max_relative_degree),
        (vec![2, 2, 0], vec![2, 2, 0], 4)
    );
    assert_eq!(lie.paper_formula_relative_degree, 2);
}

#[test]
fn section_4_relative_degrees_of_theta_and_alpha() {
    assert_verdict("IV.relative_degrees", Verdict::Matches);
    assert_eq!(verification().lie.relative_degrees, vec![2, 2]);
}

#[test]
fn no_required_check_fails() {
    assert!(verification().failed_requirements().is_empty());
    assert!(
        verification()
            .checks
            .iter()
            .all(|c| c.verdict != Verdict::Fails),
        "{:#?}",
        verification()
            .checks
            .iter()
            .filter(|c| c.verdict == Verdict::Fails)
            .collect::<Vec<_>>()
    );
}

#[test]
fn mutation_of_a_transcription_changes_the_verdict() {
    let guard = symbolica_lock();
    let model = wip_tests::paper(&guard);
    // (84) g2[5] with one term perturbed (2 I_wa becomes 3 I_wa): no longer a match.
    let text = format!(
        "(M_b*R^2 + 2*M_w*R^2 + 3*I_wa + M_b*cos(alpha)*c_z*R)/({})",
        wip_verify::paper::EQ_80_D_ALPHA
    );
    let printed = Expr::parse(&text).unwrap();
    let c = Claim {
        id: "eq84.g2.5",
        equation: "84",
        claim: "mutated",
        printed: &text,
    }
    .compare(&printed, model.input_fields.get(4, 1), vec![]);
    assert_eq!(c.verdict, Verdict::Fails);
    // A wrong correction is not accepted either.
    let wrong = Expr::parse("1").unwrap();
    let c = Claim {
        id: "eq84.g2.5",
        equation: "84",
        claim: "mutated",
        printed: &text,
    }
    .compare(
        &printed,
        model.input_fields.get(4, 1),
        vec![Alternative::Correction("wrong".into(), wrong)],
    );
    assert_eq!(c.verdict, Verdict::Fails);
}

#[test]
fn mutation_of_a_derived_entry_changes_the_verdict() {
    let guard = symbolica_lock();
    let mut model = wip_tests::paper(&guard).clone();
    let feedback = wip_tests::paper_feedback(&guard);
    // One term of the derived g2[6] perturbed.
    let perturbed = model.input_fields.get(5, 1) + &Expr::parse("I_wa").unwrap();
    model.input_fields.set(5, 1, perturbed);
    let v = verify_model(&model, feedback).unwrap();
    let c = v.checks.iter().find(|c| c.id == "eq84.g2.6").unwrap();
    assert_eq!(c.verdict, Verdict::Fails);
}

#[test]
fn mutation_of_a_bracket_changes_the_rank() {
    let guard = symbolica_lock();
    let model = wip_tests::paper(&guard);
    let feedback = wip_tests::paper_feedback(&guard);
    let (g1, _) = wip_verify::section3::feedback_fields(feedback);
    let f_g1 = lie_bracket(&model.drift, &g1, &STATE);
    let bracket = lie_bracket(&g1, &f_g1, &STATE);
    let point = wip_verify::section3::rational_point().unwrap();
    assert_eq!(
        wip_verify::section3::exact_rank(&[&g1, &bracket], &point).unwrap(),
        2
    );
    // One entry perturbed: gamma6 replaced by gamma5 g1[6] / g1[5] makes the
    // bracket parallel to g1, and the exact rank drops to 1.
    let mut mutated = bracket.clone();
    let parallel = (bracket.get(4, 0) * &feedback.g1_6)
        .checked_div(&feedback.g1_5)
        .unwrap();
    mutated.set(5, 0, parallel);
    assert_eq!(
        wip_verify::section3::exact_rank(&[&g1, &mutated], &point).unwrap(),
        1
    );
}

#[test]
fn eq_13_input_affine_form() {
    assert_verdict("eq13.g", Verdict::Matches);
    assert_verdict("eq13.f1", Verdict::Matches);
    // Printed "M S v" (the dot over S lost): only M Ṡ ν of (11) gives the drift.
    assert_verdict("eq13.f2", Verdict::Ocr);
}

#[test]
fn eq_15_f1() {
    assert_verdict("eq15.f1", Verdict::Ocr);
}

#[test]
fn eq_32_chains_after_the_feedback_23() {
    assert_verdict("eq32.chains", Verdict::Matches);
}

#[test]
fn eq_33_34_feedback_to_w() {
    assert_verdict("eq33_34.feedback", Verdict::Matches);
}

#[test]
fn eq_35_fields_and_eq_36_drift() {
    assert_verdict("eq35.g1_bar", Verdict::Matches);
    assert_verdict("eq35.g2_bar", Verdict::Matches);
    assert_verdict("eq36.f_bar", Verdict::Matches);
}

#[test]
fn eq_37_to_41_internal_coordinates() {
    assert_verdict("eq37_41.annihilated", Verdict::Matches);
    assert_verdict("eq38_39.gradient", Verdict::Matches);
    assert_verdict("eq40.integrability", Verdict::Matches);
}

#[test]
fn eq_42_jacobian_determinant_is_minus_g1_5() {
    assert_verdict("eq42.jacobian_det", Verdict::Matches);
    assert!(check("eq42.jacobian_det")
        .derived
        .contains("-1*M_b*R*c_z*cos(alpha)"));
}

#[test]
fn eq_43_44_45_transformed_dynamics() {
    for id in [
        "eq43.z1",
        "eq43.z2",
        "eq44.z3",
        "eq44.z4",
        "eq45.z5",
        "eq45.z6",
        "eq45.z7",
        "IV.internal_dynamics",
    ] {
        assert_verdict(id, Verdict::Matches);
    }
}

#[test]
fn eq_46_47_48_speed_and_its_rate() {
    assert_verdict("eq46.speed", Verdict::Matches);
    assert_verdict("eq47.gamma", Verdict::Matches);
    assert_verdict("eq48.speed_rate", Verdict::Matches);
}

#[test]
fn eq_49_and_eq_61_steady_acceleration() {
    assert_verdict("eq49.f_ss", Verdict::Matches);
    assert_verdict("eq61.f_ss", Verdict::Matches);
    assert_verdict("V.f_ss_closed_form", Verdict::Matches);
}

#[test]
fn f_ss_is_odd_and_increasing_for_positive_c_z() {
    assert_verdict("V.f_ss_odd", Verdict::Matches);
    // Increasing for every c_z > 0 (so c_z = R, 3R); not monotonic for some negative c_z of Fig. 2.
    assert_verdict("V.f_ss_monotone", Verdict::Differs);
    assert_verdict("VI.f_ss_range_grows", Verdict::Differs);
}

#[test]
fn eq_55_sign_and_eq_56_limit() {
    assert_verdict("eq55.sign", Verdict::MatchesUnderConvention);
    assert_verdict("eq56.limit", Verdict::Matches);
}

#[test]
fn signs_of_g1_5_and_g1_6_hold_under_a_condition_on_c_z() {
    // g1[5] > 0 fails only for a centre of mass below the ground; g1[6] < 0
    // fails for some physical bodies (c_z in (-R, 0) with a small I_yy).
    assert_verdict("V.g1_5_positive", Verdict::HoldsForPhysicalRobots);
    assert_verdict("V.g1_6_negative", Verdict::Differs);
    assert!(check("V.g1_5_positive").required);
}

#[test]
fn mutation_a_perturbed_g1_5_breaks_the_feedback_33_34() {
    let guard = symbolica_lock();
    let model = wip_tests::paper(&guard);
    let mut feedback = wip_tests::paper_feedback(&guard).clone();
    // One term of g1[5] doubled: M_b R c_z cos(alpha) appears twice.
    feedback.g1_5 = &feedback.g1_5 + &Expr::parse("M_b*R*c_z*cos(alpha)").unwrap();
    let checks = wip_verify::section4::checks(model, &feedback).expect("the checks run");
    let feedback_check = checks.iter().find(|c| c.id == "eq33_34.feedback").unwrap();
    assert_eq!(
        feedback_check.verdict,
        Verdict::Fails,
        "{feedback_check:#?}"
    );
    let section_5 = wip_verify::section5::checks(model, &feedback).expect("the checks run");
    let steady = section_5.iter().find(|c| c.id == "eq49.f_ss").unwrap();
    assert_eq!(steady.verdict, Verdict::Fails, "{steady:#?}");
}

#[test]
fn mutation_the_positivity_certificate_rejects_a_negative_coefficient() {
    let _guard = symbolica_lock();
    assert!(Expr::parse("M_b*R + 2*I_wa")
        .unwrap()
        .is_positive_for_positive_variables());
    assert!(!Expr::parse("M_b*R - 2*I_wa")
        .unwrap()
        .is_positive_for_positive_variables());
    assert!(Expr::parse("-(M_b*R + I_wa)/(-R)")
        .unwrap()
        .is_positive_for_positive_variables());
    assert!(!Expr::zero().is_positive_for_positive_variables());
}

#[test]
fn general_model_keeps_the_structural_claims_of_sections_iii_and_iv() {
    let guard = symbolica_lock();
    let general = wip_tests::general(&guard);
    let checks = wip_verify::general::checks(general).expect("the checks run");
    for c in &checks {
        println!("{} {:?}", c.id, c.verdict);
    }
    let verdict = |id: &str| {
        checks
            .iter()
            .find(|c| c.id == id)
            .unwrap_or_else(|| panic!("no check `{id}`"))
            .verdict
    };
    // Section III: the patterns, dimensions, strong accessibility and the integers r_i, K_j.
    for id in [
        "eq24_25.fields",
        "III.g1_g2",
        "III.dim_G0",
        "eq28.f_g1",
        "eq28.f_g2",
        "eq28.g1_f_g1",
        "eq28.dim_G1",
        "III.closure",
        "III.strong_accessibility",
        "eq31.r",
        "III.K",
        "IV.relative_degrees",
    ] {
        assert_eq!(verdict(&format!("general.{id}")), Verdict::Matches, "{id}");
    }
    // Section IV: the linearization and the coordinates of (41)-(42) carry over.
    for id in [
        "eq33_34.feedback",
        "eq35.g2_bar",
        "eq36.f_bar",
        "eq37_41.annihilated",
        "eq42.jacobian_det",
        "eq45.z7",
        "IV.internal_dynamics",
    ] {
        assert_eq!(verdict(&format!("general.{id}")), Verdict::Matches, "{id}");
    }
    assert_eq!(
        verdict("general.eq22.max_relative_degree"),
        Verdict::Differs
    );
    // Section V: the sign conditions with c_x are derived (the paper's claims differ).
    for id in [
        "general.V.g1_5_sign_condition",
        "general.V.g1_6_sign_condition",
    ] {
        let c = checks.iter().find(|c| c.id == id).unwrap();
        assert_eq!(c.verdict, Verdict::Differs, "{c:#?}");
        assert!(
            c.derived.contains("c_x") && c.correction.is_some(),
            "{c:#?}"
        );
    }
}

#[test]
fn general_sign_conditions_fail_for_expressions_without_the_c_x_terms() {
    // The stated quadratics in u carry the terms in c_x; the paper model's
    // g1[5] and g1[6] lack them, so the same checks must fail there.
    let guard = symbolica_lock();
    let feedback = wip_tests::paper_feedback(&guard);
    let checks = wip_verify::general::sign_conditions(feedback).unwrap();
    assert_eq!(checks.len(), 2);
    for c in checks {
        assert_eq!(c.verdict, Verdict::Fails, "{c:#?}");
    }
}

#[test]
fn parking_law_identities_p1_p2_p3_hold_exactly() {
    for id in [
        "parking.p1_along_rate",
        "parking.p1_across_rate",
        "parking.p1_radial_rate",
        "parking.yaw_reference_rate",
        "parking.p2_lyapunov_decrease",
        "parking.p3_heading_error_rate",
        "parking.yaw_reference_bound",
        "parking.abeam_rest_point_determinant",
    ] {
        assert_verdict(id, Verdict::Matches);
    }
}

#[test]
fn parking_law_time_derivative_tells_a_wrong_kinematic_identity_apart() {
    let _guard = symbolica_lock();
    let var = Expr::var;
    let along = &(&var(X_O) * &var(COS_THETA)) + &(&var(Y_O) * &var(SIN_THETA));
    let across = &(&var(X_O) * &var(SIN_THETA)) - &(&var(Y_O) * &var(COS_THETA));
    let rate = wip_verify::parking::along_motion(&along).unwrap();
    // (P1) holds with − θ̇ l; the sign flipped, it does not.
    let right = &var(V) - &(&var(THETA_DOT) * &across);
    let wrong = &var(V) + &(&var(THETA_DOT) * &across);
    assert!((&rate - &right).is_zero());
    assert!(!(&rate - &wrong).is_zero());
}

#[test]
fn eq_50_and_eq_79_lower_level_laws_converge() {
    assert_verdict("eq50.lower_level", Verdict::Matches);
    // (79) prints alpha for alpha': as printed, the loop is undamped.
    assert_verdict("eq79.lower_level", Verdict::Ocr);
}

#[test]
fn eq_51_to_eq_58_velocity_controller_lyapunov_algebra() {
    assert_verdict("eq51.barrier", Verdict::Matches);
    assert_verdict("eq52.lyapunov_rate", Verdict::Ocr);
    assert_verdict("eq53.lyapunov_rate", Verdict::Matches);
    assert_verdict("eq57.lyapunov_decrease", Verdict::Matches);
    assert_verdict("eq54.rate_law", Verdict::Ocr);
    assert_verdict("eq57.nonpositive", Verdict::MatchesUnderConvention);
    assert_verdict("eq58.limit_set", Verdict::MatchesUnderConvention);
    assert_verdict("V.f_ss_vanishes_for_c_z_zero", Verdict::Matches);
}

#[test]
fn eq_59_eq_60_polar_kinematics_and_eq_70_domain() {
    assert_verdict("eq59.rho_rate", Verdict::Matches);
    assert_verdict("eq60.polar_kinematics", Verdict::Matches);
    // S_hat is undefined at rho = 0, which (70) includes.
    assert_verdict("eq70.domain", Verdict::Differs);
}

#[test]
fn eq_62_to_eq_73_proposition_1() {
    for id in [
        "eq62.yaw_law",
        "eq63.pitch_reference",
        "eq64.manifold",
        "eq65.lower_bound",
        "eq66.rate",
        "eq67.rate",
        "eq68.rate",
        "eq69.decrease",
        "eq71.invariant_yaw",
        "eq72.invariant_speed",
    ] {
        assert_verdict(id, Verdict::Matches);
    }
    assert_verdict("eq73.reference_pitch", Verdict::MatchesUnderConvention);
}

#[test]
fn eq_74_to_eq_78_proposition_2() {
    for id in [
        "eq74.lower_bound",
        "eq75.yaw_gradient",
        "eq76.radial_gradient",
        "VI.rest_points_of_74",
        "VI.eq63_with_74",
        "eq78.critical_point",
    ] {
        assert_verdict(id, Verdict::Matches);
    }
    // The interior extremum never lies in [-1, 1] for sigma > 1.
    assert_verdict("VI.xi_m_outside", Verdict::MatchesUnderConvention);
    // Xi_m = 2 k_Sigma rho_m for sigma = 2, and (77) bounds k_Sigma from above.
    assert_verdict("VI.xi_m_for_sigma_2", Verdict::Differs);
    assert_verdict("VI.gain_condition", Verdict::Differs);
    assert_verdict(
        "VI.zero_speed_gain_feasible",
        Verdict::MatchesUnderConvention,
    );
}

#[test]
fn every_equation_of_sections_v_and_vi_is_checked() {
    for number in 46..=79 {
        let equation = number.to_string();
        assert!(
            verification().checks.iter().any(|c| c.equation == equation),
            "no check of ({equation})"
        );
    }
}

#[test]
fn mutation_a_negated_f_ss_breaks_the_sign_claims_of_57_and_73() {
    let guard = symbolica_lock();
    let model = wip_tests::paper(&guard);
    let mut feedback = wip_tests::paper_feedback(&guard).clone();
    feedback.f_ss = -&feedback.f_ss;
    let checks = wip_verify::controllers::checks(model, &feedback).expect("the checks run");
    for id in ["eq57.nonpositive", "eq73.reference_pitch", "eq58.limit_set"] {
        let c = checks.iter().find(|c| c.id == id).unwrap();
        assert_eq!(c.verdict, Verdict::Fails, "{c:#?}");
    }
    // The identities that do not use the sign of f_ss still hold.
    let c = checks.iter().find(|c| c.id == "eq69.decrease").unwrap();
    assert_eq!(c.verdict, Verdict::Matches, "{c:#?}");
}

//! Section V: the lower-level law (50) and the velocity controller's
//! Lyapunov function, law, sign and limit (51)–(58).

use wip_derive::{AlgebraError, Expr};

use super::context::{characteristic_polynomial, hurwitz_of_degree_two, time_derivative, Context};
use crate::check::{difference_text, Alternative, Check, Claim, Method, Verdict};
use wip_derive::variables::audit::{
    ALPHA_R, ALPHA_R_DOT, F_SS, F_SS_SLOPE, K_Q, K_QV, V_SS, V_SS_DOT,
};
use wip_derive::variables::{C_Z, THETA_DOT, W_1};

/// (50): under θ̈ = w₁, α̈ = w₂ of (43)–(44) each error obeys ë = −k ė − k e, Hurwitz for positive gains.
pub(super) fn eq50_lower_level(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let var = Expr::var;
    // (43)–(44) under (50): θ̈ = w₁ and α̈ = w₂, so each error e obeys
    // ë = −k ė − k e, Hurwitz for positive gains.
    let k_q = var(K_Q);
    let k_qv = var(K_QV);
    let w_1_of_50 = &-&(&k_qv * &c.theta_dot) - &(&k_q * &c.error);
    let theta_loop = c.in_w[6].substitute(&[(W_1, &w_1_of_50)])?;
    let theta_polynomial = characteristic_polynomial(&theta_loop, THETA_DOT);
    let (theta_hurwitz, theta_text) = hurwitz_of_degree_two(&theta_polynomial)?;
    let (alpha_hurwitz, alpha_text) = hurwitz_of_degree_two(&c.alpha_polynomial)?;
    out.push(
        Claim {
            id: "eq50.lower_level",
            equation: "50",
            claim: "the lower-level law (50), w1 = -k_qv theta' - k_q (theta - theta_d), w2 = -k_av alpha' - k_a (alpha - alpha_r), makes the theta and alpha systems (43)-(44) converge for positive gains (constant references)",
            printed: "w1 = -k_qv theta' - k_q (theta - theta_d), w2 = -k_av alpha' - k_a (alpha - alpha_r)",
        }
        .statement(
            format!("theta: {theta_text}; alpha: {alpha_text}"),
            theta_hurwitz && alpha_hurwitz,
            Method::ExactSign,
        ),
    );
    Ok(out)
}

/// (51)–(53): V_Σ and its rate along α̇_r and v̇_ss (v_d constant).
pub(super) fn eq51_53_lyapunov(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let var = Expr::var;
    // (51)–(53): V_Σ and its rate along α̇_r and v̇_ss (v_d constant).
    let alpha_r_dot = var(ALPHA_R_DOT);
    let v_ss = var(V_SS);
    let v_ss_dot = var(V_SS_DOT);
    let gap = &(&c.alpha_m * &c.alpha_m) - &(&c.alpha_r * &c.alpha_r);
    let v_sigma =
        &c.half.checked_div(&gap)? + &(&(&c.half * &c.k_v) * &(&c.speed_error * &c.speed_error));
    let v_sigma_rate = time_derivative(&v_sigma, &[(ALPHA_R, &alpha_r_dot), (V_SS, &v_ss_dot)]);
    let barrier = c.half.checked_div(&gap)?;
    let beyond_barrier = &v_sigma - &barrier;
    out.push(
        Claim {
            id: "eq51.barrier",
            equation: "51",
            claim: "alpha_r cannot leave A_s while V_Sigma of (51) does not increase: V_Sigma >= 1/(2 (alpha_m^2 - alpha_r^2)), so alpha_m^2 - alpha_r^2 >= 1/(2 V_Sigma(t0)) > 0",
            printed: "V_Sigma = 1/(2 (alpha_m^2 - alpha_r^2)) + k_v (v_ss - v_d)^2/2",
        }
        .statement(
            format!(
                "V_Sigma - 1/(2 (alpha_m^2 - alpha_r^2)) = {}, k_v/2 times a square",
                beyond_barrier.canonical_string()
            ),
            beyond_barrier.equals(&(&(&c.half * &c.k_v) * &c.speed_error.pow(2))),
            Method::ExactSign,
        ),
    );
    let barrier_rate = (&c.alpha_r * &alpha_r_dot).checked_div(&c.gap_squared)?;
    let printed_52 = &barrier_rate + &(&(&c.k_v * &c.speed_error) * &v_ss);
    let read_52 = &barrier_rate + &(&(&c.k_v * &c.speed_error) * &v_ss_dot);
    out.push(
        Claim {
            id: "eq52.lyapunov_rate",
            equation: "52",
            claim: "the rate of V_Sigma = 1/(2 (alpha_m^2 - alpha_r^2)) + k_v (v_ss - v_d)^2/2 of (51) along alpha_r' and v_ss' (v_d constant)",
            printed: "alpha_r alpha_r'/(alpha_m^2 - alpha_r^2)^2 + k_v (v_ss - v_d) v_ss",
        }
        .compare(
            &printed_52,
            &v_sigma_rate,
            vec![Alternative::Reading(
                "v_ss' for the last v_ss (the dot is lost; (53) substitutes v_ss' = f_ss)".into(),
                read_52,
            )],
        ),
    );
    let printed_53 = &barrier_rate + &(&(&c.k_v * &c.speed_error) * &c.f_ss);
    out.push(
        Claim {
            id: "eq53.lyapunov_rate",
            equation: "53",
            claim: "with v_ss' = f_ss of (49), the rate (52) becomes (53)",
            printed: "alpha_r alpha_r'/(alpha_m^2 - alpha_r^2)^2 + k_v (v_ss - v_d) f_ss",
        }
        .compare(&printed_53, &c.rate_53, vec![]),
    );
    Ok(out)
}

/// (54) → (57): the law for α̇_r and the decrease of V_Σ; (55): the sign of the derived f_ss, which (57) needs.
pub(super) fn eq54_55_57_law_and_sign(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    // (54) → (57): the law for α̇_r, with f_ss/α_r kept as a quotient.
    let law_54 = &-&(&c.k_r * &c.f_ss)
        - &(&(&(&c.k_v * &c.gap_squared) * &c.speed_error) * &c.f_ss.checked_div(&c.alpha_r)?);
    let rate_57 = c.rate_53.substitute(&[(ALPHA_R_DOT, &law_54)])?;
    let printed_57 = -&(&(&c.k_r * &c.alpha_r) * &c.f_ss).checked_div(&c.gap_squared)?;
    let decrease = Claim {
        id: "eq57.lyapunov_decrease",
        equation: "57",
        claim: "substituting (54) into (53) gives (57)",
        printed: "-k_r alpha_r f_ss/(alpha_m^2 - alpha_r^2)^2",
    }
    .compare(&printed_57, &rate_57, vec![]);
    let decrease_holds = decrease.verdict == Verdict::Matches;
    out.push(decrease);
    out.push(
        Claim {
            id: "eq54.rate_law",
            equation: "54",
            claim: "(54) is a law for the rate of the reference pitch, alpha_r' = -k_r f_ss - k_v (alpha_m^2 - alpha_r^2)^2 (v_ss - v_d) f_ss(alpha_r)/alpha_r",
            printed: "alpha_r = -k_r f_ss - k_v (alpha_m^2 - alpha_r^2)^2 (v_ss - v_d) f_ss(alpha_r)/alpha_r",
        }
        .qualified(
            difference_text(&(&rate_57 - &printed_57)),
            decrease_holds,
            Method::Exact,
            Verdict::Ocr,
            "alpha_r' for the left side alpha_r (the dot is lost): (53) contains alpha_r', not alpha_r, and substituting the law for alpha_r' gives (57) exactly (eq57.lyapunov_decrease)",
        ),
    );

    // (55) from the derived f_ss: f_ss(α) = sin α h(cos α) with h > 0 for c_z > 0.
    out.push(
        Claim {
            id: "eq57.nonpositive",
            equation: "57",
            claim: "V_Sigma' of (57) is <= 0",
            printed: "-k_r alpha_r f_ss/(alpha_m^2 - alpha_r^2)^2 <= 0",
        }
        .qualified(
            format!(
                "-k_r (alpha_r f_ss(alpha_r))/(alpha_m^2 - alpha_r^2)^2 with f_ss(alpha) = sin(alpha) h, h = {}",
                c.per_sine.canonical_string()
            ),
            decrease_holds && c.sign_55,
            Method::ExactSign,
            Verdict::MatchesUnderConvention,
            "for c_z > 0 and k_r > 0, as (55): alpha_r f_ss(alpha_r) > 0 there; for c_z < 0 the sign of (55) reverses and (57) is >= 0",
        ),
    );
    Ok(out)
}

/// (56) and (58): the law (54) at α_r = 0, and the limit set.
pub(super) fn eq56_58_limit(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let var = Expr::var;
    // (56) and (58): at α_r = 0 the law (54) is −k_v α_m⁴ (v_ss − v_d) L.
    let limit_at_zero_c_z = c.limit.substitute(&[(C_Z, &Expr::zero())])?;
    let slope = var(F_SS_SLOPE);
    let law_at_rest = (&-&(&c.k_r * &c.f_ss)
        - &(&(&(&c.k_v * &c.gap_squared) * &c.speed_error) * &slope))
        .substitute(&[(ALPHA_R, &Expr::zero()), (F_SS, &Expr::zero())])?;
    let expected_at_rest = -&(&(&(&c.k_v * &c.alpha_m.pow(4)) * &c.speed_error) * &slope);
    out.push(
        Claim {
            id: "eq58.limit_set",
            equation: "58",
            claim: "on V_Sigma' = 0, alpha_r = 0 (by (55)); (54) at alpha_r = 0, with f_ss(alpha_r)/alpha_r -> L of (56), is zero only where v_ss = v_d",
            printed: "lim alpha_r = 0, alpha_r' = 0 => v_ss = v_d",
        }
        .qualified(
            format!(
                "(54) at alpha_r = 0: {}; L = {} (zero for c_z = 0: {})",
                law_at_rest.canonical_string(),
                c.limit.canonical_string(),
                limit_at_zero_c_z.is_zero()
            ),
            law_at_rest.equals(&expected_at_rest)
                && !c.limit.is_zero()
                && limit_at_zero_c_z.is_zero()
                && c.sign_55,
            Method::Exact,
            Verdict::MatchesUnderConvention,
            "for c_z > 0 (k_v > 0, alpha_m > 0): then L != 0 and (55) holds; for c_z = 0, L = 0 and (54) vanishes for every v_ss",
        ),
    );
    let full_at_zero = c.feedback.f_ss.substitute(&[(C_Z, &Expr::zero())])?;
    out.push(
        Claim {
            id: "V.f_ss_vanishes_for_c_z_zero",
            equation: "V",
            claim: "for c_z = 0, alpha_r has no effect on the steady-state forward acceleration: f_ss(alpha_r) = 0 (Section V-B, Fig. 2)",
            printed: "for c_z = 0, f_ss(alpha_r) = 0",
        }
        .statement(
            format!(
                "f_ss(alpha) at c_z = 0: {}; f_ss(alpha, theta_dot) of (61) at c_z = 0: {} (the turning term remains)",
                c.steady.substitute(&[(C_Z, &Expr::zero())])?.canonical_string(),
                full_at_zero.canonical_string()
            ),
            c.steady.substitute(&[(C_Z, &Expr::zero())])?.is_zero(),
            Method::Exact,
        ),
    );
    Ok(out)
}

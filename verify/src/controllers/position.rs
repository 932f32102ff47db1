//! Section VI: the lower-level law (79), the polar kinematics (59)–(60),
//! Proposition 1 (62)–(73) and Proposition 2 (74)–(78), and the gain
//! conditions.

use wip_derive::{AlgebraError, Expr};

use super::context::{characteristic_polynomial, Context};
use crate::check::{difference_text, Alternative, Check, Claim, Method, Verdict};
use wip_derive::variables::audit::{F_SS, K_SIGMA, K_V, RHO, RHO_M, SIGMA, SIGMA_MINUS_ONE, XI};
use wip_derive::variables::{ALPHA_DOT, THETA, THETA_DOT, V, W_1, W_2};

/// (79): the position controller's lower level, as printed and as read.
pub(super) fn eq79_lower_level(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    // (79) as printed: w₂ = −k_av α − k_a (α − α_r), with α = e + α_r.
    let w_2_of_79 = &-&(&c.k_av * &(&c.error + &c.alpha_r)) - &(&c.k_a * &c.error);
    let printed_79 =
        characteristic_polynomial(&c.in_w[4].substitute(&[(W_2, &w_2_of_79)])?, ALPHA_DOT);
    let read_79 =
        characteristic_polynomial(&c.in_w[4].substitute(&[(W_2, &c.w_2_of_50)])?, ALPHA_DOT);
    out.push(
        Claim {
            id: "eq79.lower_level",
            equation: "79",
            claim: "the lower-level law (79) makes alpha converge to alpha_r (subsecond for high gains): its loop's characteristic polynomial is the damped lambda^2 + k_av lambda + k_a of (50)",
            printed: "w2 = -k_av alpha - k_a (alpha - alpha_r)",
        }
        .compare(
            &printed_79,
            &c.alpha_polynomial,
            vec![Alternative::Reading(
                "alpha' for the first alpha (the dot is lost, as (50) prints it): w2 = -k_av alpha' - k_a (alpha - alpha_r). \
                 As printed the loop is lambda^2 + k_a + k_av, undamped, with a steady error -k_av alpha_r/(k_a + k_av)"
                    .into(),
                read_79,
            )],
        ),
    );
    Ok(out)
}

/// (59)–(60): the polar kinematics and the domain (70).
pub(super) fn eq59_60_polar(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    // (59)–(60): x_o = ρ cos φ, y_o = ρ sin φ, with ẋ_o, ẏ_o of the model.
    out.push(
        Claim {
            id: "eq59.rho_rate",
            equation: "59",
            claim: "p = [rho, phi, theta, alpha]^T with x_o = rho cos(phi), y_o = rho sin(phi): the first row of S_hat (what the OCR prints as (59)) gives rho' = v cos(theta - phi) under the model's x_o' = v cos(theta), y_o' = v sin(theta)",
            printed: "(0, cos(theta - phi), 0)",
        }
        .compare(&c.printed_rho_rate, &c.rho_rate, vec![]),
    );
    let rows_hold = c.phi_rate.equals(&c.printed_phi_rate)
        && c.rho_rate.equals(&c.printed_rho_rate)
        && c.in_w[2].equals(&c.theta_dot)
        && c.in_w[3].equals(&c.alpha_dot);
    out.push(
        Claim {
            id: "eq60.polar_kinematics",
            equation: "60",
            claim: "p' = S_hat(p) nu: rho' = v cos(theta - phi), phi' = v sin(theta - phi)/rho, theta' = theta', alpha' = alpha', nu = (alpha', v, theta') of (10)",
            printed: "S_hat = [[0, cos(theta - phi), 0], [0, sin(theta - phi)/rho, 0], [0, 0, 1], [1, 0, 0]]",
        }
        .statement(
            format!(
                "rho' = {}, phi' = {}",
                c.rho_rate.canonical_string(),
                c.phi_rate.canonical_string()
            ),
            rows_hold,
            Method::Exact,
        ),
    );
    let singular = c
        .printed_phi_rate
        .denominator()
        .substitute(&[(RHO, &Expr::zero())])?
        .is_zero();
    out.push(
        Claim {
            id: "eq70.domain",
            equation: "70",
            claim: "the set Omega of (70), with rho in [0, infinity), is where the system (60) lives",
            printed: "Omega = {|nu| in [0, inf): alpha in (-pi/2, pi/2): theta, phi in (-pi, pi): rho in [0, inf)}",
        }
        .qualified(
            format!(
                "phi' = {}: its denominator vanishes at rho = 0",
                c.printed_phi_rate.canonical_string()
            ),
            singular,
            Method::Exact,
            Verdict::Differs,
            "rho in (0, infinity): S_hat of (60) is undefined at rho = 0 (phi' = v sin(theta - phi)/rho, and phi itself is undefined at the origin), so the invariant-set argument runs on rho > 0 and rho = 0 is a limit, not a point of Omega (the discontinuity Astolfi's polar coordinates introduce)",
        ),
    );
    Ok(out)
}

/// Proposition 1, (62)–(66), for a general potential V_Σ(ρ, φ, θ) (no α).
pub(super) fn eq62_66_proposition_1(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let var = Expr::var;
    // Proposition 1, (62)–(69), for a general potential V_Σ(ρ, φ, θ) (no α).
    let kinetic = &c.half * &(&(&c.v * &c.v) + &(&c.theta_dot * &c.theta_dot));
    out.push(
        Claim {
            id: "eq65.lower_bound",
            equation: "65",
            claim: "V = V_Sigma + v^2/2 + theta'^2/2 of (65) is lower bounded when V_Sigma is",
            printed: "V = V_Sigma + v^2/2 + theta'^2/2",
        }
        .statement(
            format!(
                "V - V_Sigma = {}, a sum of squares",
                kinetic.canonical_string()
            ),
            kinetic.equals(&(&(&c.half * &c.v.pow(2)) + &(&c.half * &c.theta_dot.pow(2)))),
            Method::Exact,
        ),
    );
    // V̇ along (60), v̇ = f_ss and θ̈ of (43) (= w₁).
    let s_hat_nu = [&c.printed_rho_rate, &c.printed_phi_rate, &c.theta_dot];
    let gradient = [&c.v_rho, &c.v_phi, &c.v_theta];
    let mut printed_66 = &(&c.v * &c.f_ss) + &(&c.theta_dot * &var(W_1));
    for (g, p) in gradient.iter().zip(s_hat_nu.iter()) {
        printed_66 = &printed_66 + &(*g * *p);
    }
    out.push(
        Claim {
            id: "eq66.rate",
            equation: "66",
            claim: "V' = [dV_Sigma/dp]^T p' + (0, v', theta'') nu, along (60) with v' = f_ss (alpha' negligible) and theta'' = w1 of (43)",
            printed: "[dV_Sigma/dp]^T p' + (0 v' theta'') nu",
        }
        .compare(&printed_66, &c.rate_66, vec![]),
    );
    Ok(out)
}

/// Proposition 1, (67)–(69): the rate of V as printed, and its decrease under (62)–(63).
pub(super) fn eq67_69_proposition_1(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let var = Expr::var;
    // (67): ν^T [Ŝ^T ∂V_Σ/∂p + (0, f_ss, w₁)], Ŝ^T ∂V_Σ/∂p = (∂V_Σ/∂α = 0, …).
    let s_hat_t_gradient = [
        Expr::zero(),
        &(&c.v_rho * &c.cos_psi) + &(&c.v_phi * &c.sin_psi.checked_div(&c.rho)?),
        c.v_theta.clone(),
    ];
    let nu = [&c.alpha_dot, &c.v, &c.theta_dot];
    let extra = [Expr::zero(), c.f_ss.clone(), var(W_1)];
    let mut printed_67 = Expr::zero();
    for ((rate, gradient), extra) in nu.iter().zip(&s_hat_t_gradient).zip(&extra) {
        printed_67 = &printed_67 + &(*rate * &(gradient + extra));
    }
    out.push(
        Claim {
            id: "eq67.rate",
            equation: "67",
            claim: "V' = nu^T [S_hat^T dV_Sigma/dp + (0, f_ss, w1)], with dV_Sigma/dalpha = 0",
            printed: "nu^T [S_hat^T dV_Sigma/dp + (0, f_ss(alpha, theta'), w1)]",
        }
        .compare(&printed_67, &c.rate_66, vec![]),
    );
    let printed_68 =
        &(&c.v * &(&c.bracket + &c.f_ss)) + &(&c.theta_dot * &(&var(W_1) + &c.v_theta));
    out.push(
        Claim {
            id: "eq68.rate",
            equation: "68",
            claim: "(67) expanded",
            printed: "v (V_rho cos(theta - phi) + V_phi sin(theta - phi)/rho + f_ss) + theta' (w1 + V_theta)",
        }
        .compare(&printed_68, &c.rate_66, vec![]),
    );
    let rate_69 = c
        .rate_66
        .substitute(&[(W_1, &c.w_1_of_62), (F_SS, &c.f_ss_of_63)])?;
    let printed_69 = -&(&(&c.k_w * &c.theta_dot.pow(2)) + &(&c.k_v * &c.v.pow(2)));
    out.push(
        Claim {
            id: "eq69.decrease",
            equation: "69",
            claim: "with w1 of (62) and f_ss set by (63), V' = -k_w theta'^2 - k_v v^2 <= 0",
            printed: "-k_w theta'^2 - k_v v^2",
        }
        .compare(&printed_69, &rate_69, vec![]),
    );
    out.push(
        Claim {
            id: "eq62.yaw_law",
            equation: "62",
            claim: "(62) w1 = -dV_Sigma/dtheta - k_w theta' cancels the theta' V_theta term of (68) and leaves -k_w theta'^2",
            printed: "w1 = -dV_Sigma/dtheta - k_w theta'",
        }
        .identity(&(&(&c.theta_dot * &(&c.w_1_of_62 + &c.v_theta)) + &(&c.k_w * &c.theta_dot.pow(2)))),
    );
    out.push(
        Claim {
            id: "eq63.pitch_reference",
            equation: "63",
            claim: "(63) f_ss(alpha_r, theta') = -[V_rho cos(theta - phi) + V_phi sin(theta - phi)/rho] - k_v v cancels the bracket of (68) and leaves -k_v v^2",
            printed: "f_ss(alpha_r, theta') = -[dV_Sigma/drho cos(theta - phi) + dV_Sigma/dphi sin(theta - phi)/rho] - k_v v",
        }
        .identity(&(&(&c.v * &(&c.bracket + &c.f_ss_of_63)) + &(&c.k_v * &c.v.pow(2)))),
    );
    Ok(out)
}

/// (64), (71)–(73): on V̇ = 0, θ̇ = v = 0; invariance asks θ̈ = w₁ = 0 and v̇ = f_ss = 0.
pub(super) fn eq64_71_73_invariance(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let s_hat_t_gradient = [
        Expr::zero(),
        &(&c.v_rho * &c.cos_psi) + &(&c.v_phi * &c.sin_psi.checked_div(&c.rho)?),
        c.v_theta.clone(),
    ];
    // (64), (71)–(73): on V̇ = 0, θ̇ = v = 0; invariance asks θ̈ = w₁ = 0 and v̇ = f_ss = 0.
    let w_1_at_rest = c.w_1_of_62.substitute(&[(THETA_DOT, &Expr::zero())])?;
    let f_ss_at_rest = c.f_ss_of_63.substitute(&[(V, &Expr::zero())])?;
    out.push(
        Claim {
            id: "eq64.manifold",
            equation: "64",
            claim: "S_hat^T dV_Sigma/dp = (dV_Sigma/dalpha, V_rho cos(theta - phi) + V_phi sin(theta - phi)/rho, V_theta), so M of (64) is the set where (71), (72) and nu = 0 hold (dV_Sigma/dalpha = 0)",
            printed: "M = {p: S_hat^T dV_Sigma/dp = 0, nu = 0}",
        }
        .statement(
            format!(
                "S_hat^T dV_Sigma/dp = ({}, {}, {})",
                s_hat_t_gradient[0].canonical_string(),
                s_hat_t_gradient[1].canonical_string(),
                s_hat_t_gradient[2].canonical_string()
            ),
            s_hat_t_gradient[1].equals(&c.bracket) && s_hat_t_gradient[2].equals(&c.v_theta),
            Method::Exact,
        ),
    );
    out.push(
        Claim {
            id: "eq71.invariant_yaw",
            equation: "71",
            claim: "on the set V' = 0 (theta' = 0 for k_w > 0), theta'' = w1 of (62) must vanish: dV_Sigma/dtheta = 0",
            printed: "dV_Sigma/dtheta = 0",
        }
        .statement(
            format!("w1 at theta' = 0: {}", w_1_at_rest.canonical_string()),
            w_1_at_rest.equals(&-&c.v_theta),
            Method::Exact,
        ),
    );
    out.push(
        Claim {
            id: "eq72.invariant_speed",
            equation: "72",
            claim: "on the set V' = 0 (v = 0 for k_v > 0), v' = f_ss of (63) must vanish: V_rho cos(theta - phi) + V_phi sin(theta - phi)/rho = 0",
            printed: "dV_Sigma/drho cos(theta - phi) + dV_Sigma/dphi sin(theta - phi)/rho = 0",
        }
        .statement(
            format!("f_ss of (63) at v = 0: {}", f_ss_at_rest.canonical_string()),
            f_ss_at_rest.equals(&-&c.bracket),
            Method::Exact,
        ),
    );
    out.push(
        Claim {
            id: "eq73.reference_pitch",
            equation: "73",
            claim: "theta' = 0, v = 0, f_ss(alpha_r, theta') = 0 => alpha_r = 0 on (-pi/2, pi/2)",
            printed: "f_ss(alpha_r, theta') = 0 => alpha_r = 0, alpha_r' = 0",
        }
        .qualified(
            format!(
                "f_ss(alpha_r, 0) = sin(alpha_r) h(cos alpha_r), h = {}",
                c.per_sine.canonical_string()
            ),
            c.sign_55,
            Method::ExactSign,
            Verdict::MatchesUnderConvention,
            "for c_z > 0, as (55): h > 0 there, so sin(alpha_r) = 0; for c_z = 0, f_ss(alpha_r, 0) = 0 for every alpha_r",
        ),
    );
    Ok(out)
}

/// Proposition 2, (74): V_Σ = k_Σ ρ²/(σ + cos(θ − φ)) is bounded below.
pub(super) fn eq74_lower_bound(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    // Proposition 2, (74)–(78): V_Σ = k_Σ ρ²/(σ + cos(θ − φ)).
    let split_denominator = &c.denominator - &(&(&c.sigma - &c.one) + &(&c.one + &c.cos_psi));
    out.push(
        Claim {
            id: "eq74.lower_bound",
            equation: "74",
            claim: "V_Sigma = k_Sigma rho^2/(sigma + cos(theta - phi)) >= 0 for sigma > 1, because sigma + cos(theta - phi) = (sigma - 1) + (1 + cos(theta - phi)) > 0",
            printed: "V_Sigma = k_Sigma rho^2/(sigma + cos(theta - phi)), sigma > 1",
        }
        .statement(
            difference_text(&split_denominator),
            split_denominator.is_zero(),
            Method::ExactSign,
        ),
    );
    Ok(out)
}

/// (75)–(76): the gradients of (74)'s V_Σ.
pub(super) fn eq75_76_gradients(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let printed_75 =
        (&(&c.k_sigma * &c.rho.pow(2)) * &c.sin_psi).checked_div(&c.denominator.pow(2))?;
    out.push(
        Claim {
            id: "eq75.yaw_gradient",
            equation: "75",
            claim: "dV_Sigma/dtheta of (74), the left side of (71)",
            printed: "k_Sigma rho^2 sin(theta - phi)/(sigma + cos(theta - phi))^2",
        }
        .compare(&printed_75, &c.potential.partial(THETA), vec![]),
    );
    let printed_76 =
        (&(&c.k_sigma * &c.rho) * &c.shape(&c.cos_psi)).checked_div(&c.denominator.pow(2))?;
    out.push(
        Claim {
            id: "eq76.radial_gradient",
            equation: "76",
            claim: "the left side of (72) for V_Sigma of (74)",
            printed: "k_Sigma rho (3 cos^2(theta - phi) + 2 sigma cos(theta - phi) - 1)/(sigma + cos(theta - phi))^2",
        }
        .compare(&printed_76, &c.left_72, vec![]),
    );
    Ok(out)
}

/// Section VI: the rest points of (74)'s potential.
pub(super) fn rest_points_of_74(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let at_plus = c.shape(&c.one);
    let at_minus = c.shape(&-&c.one);
    let ends_hold = at_plus.equals(&(&Expr::int(2) * &(&c.sigma + &c.one)))
        && at_minus.equals(&(&Expr::int(-2) * &(&c.sigma - &c.one)));
    out.push(
        Claim {
            id: "VI.rest_points_of_74",
            equation: "76",
            claim: "(75) vanishes only for rho = 0 or theta - phi = n pi, and there 3 xi^2 + 2 sigma xi - 1 != 0 for sigma > 1, so (76) forces rho = 0",
            printed: "3 cos^2(theta - phi) + 2 sigma cos(theta - phi) - 1 != 0 for theta - phi = n pi, if sigma > 1",
        }
        .statement(
            format!(
                "3 xi^2 + 2 sigma xi - 1 at xi = 1: {}, at xi = -1: {} (nonzero for sigma > 1); (75)'s numerator k_Sigma rho^2 sin(theta - phi)",
                at_plus.canonical_string(),
                at_minus.canonical_string()
            ),
            ends_hold,
            Method::Exact,
        ),
    );
    Ok(out)
}

/// Section VI: (63) with (74)'s potential.
pub(super) fn eq63_with_74(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let f_ss_of_63_with_74 = &-&c.left_72 - &(&c.k_v * &c.v);
    out.push(
        Claim {
            id: "VI.eq63_with_74",
            equation: "63",
            claim: "(63) with V_Sigma of (74): f_ss(alpha_r, theta') = -k_Sigma rho (3 xi^2 + 2 sigma xi - 1)/(sigma + xi)^2 - k_v v, xi = cos(theta - phi) (the unnumbered display the text then calls (77))",
            printed: "f_ss(alpha_r, theta') = -k_Sigma rho (3 xi^2 + 2 sigma xi - 1)/(sigma + xi)^2 - k_v v",
        }
        .compare(&(&c.demand - &(&c.k_v * &c.v)), &f_ss_of_63_with_74, vec![]),
    );
    Ok(out)
}

/// (78): h(ξ) = (3ξ² + 2σξ − 1)/(σ + ξ)² and its critical point ξ_m.
pub(super) fn eq78_critical_point(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    // (78): h(ξ) = (3ξ² + 2σξ − 1)/(σ + ξ)², h′(ξ) ∝ (σ + ξ)(2σξ + σ² + 1).
    let h_slope = c.h.partial(XI);
    let xi_m = -&(&c.sigma.pow(2) + &c.one).checked_div(&(&Expr::int(2) * &c.sigma))?;
    let slope_at_xi_m = h_slope.substitute(&[(XI, &xi_m)])?;
    let expected_slope = (&Expr::int(2)
        * &(&(&(&Expr::int(2) * &c.sigma) * &c.xi) + &(&c.sigma.pow(2) + &c.one)))
        .checked_div(&(&c.sigma + &c.xi).pow(3))?;
    out.push(
        Claim {
            id: "eq78.critical_point",
            equation: "78",
            claim: "the extremum of |k_Sigma rho_m (3 xi^2 + 2 sigma xi - 1)/(sigma + xi)^2| on [-1, 1] lies at xi = +-1 or at xi_m = -(sigma^2 + 1)/(2 sigma), the one zero of the slope",
            printed: "at the boundary (xi = +-1) or at xi_m = -(sigma^2 + 1)/(2 sigma) if |xi_m| <= 1",
        }
        .statement(
            format!("dh/dxi = {}", h_slope.canonical_string()),
            h_slope.equals(&expected_slope) && slope_at_xi_m.is_zero(),
            Method::Exact,
        ),
    );
    Ok(out)
}

/// Section VI: for σ > 1, ξ_m lies outside [−1, 1].
pub(super) fn xi_m_outside(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let beyond = &(&(&c.sigma.pow(2) + &c.one).checked_div(&(&Expr::int(2) * &c.sigma))? - &c.one)
        - &(&c.sigma - &c.one)
            .pow(2)
            .checked_div(&(&Expr::int(2) * &c.sigma))?;
    let h_plus = c.h.substitute(&[(XI, &c.one)])?;
    let h_minus = c.h.substitute(&[(XI, &-&c.one)])?;
    let two = Expr::int(2);
    let ends_ordered = h_plus.equals(&two.checked_div(&(&c.sigma + &c.one))?)
        && h_minus.equals(&-&two.checked_div(&(&c.sigma - &c.one))?);
    out.push(
        Claim {
            id: "VI.xi_m_outside",
            equation: "78",
            claim: "for sigma > 1 the interior critical point never lies in [-1, 1], and Xi_m = 2 k_Sigma rho_m/(sigma - 1) (at xi = -1)",
            printed: "... or at xi_m if |xi_m| <= 1",
        }
        .qualified(
            format!(
                "|xi_m| - 1 = (sigma - 1)^2/(2 sigma) (difference {}); h(1) = {}, h(-1) = {}; Xi_m = {}",
                beyond.canonical_string(),
                h_plus.canonical_string(),
                h_minus.canonical_string(),
                c.xi_max.canonical_string()
            ),
            beyond.is_zero() && ends_ordered,
            Method::Exact,
            Verdict::MatchesUnderConvention,
            "true, but its second case is empty: |xi_m| = (sigma^2 + 1)/(2 sigma) = 1 + (sigma - 1)^2/(2 sigma) > 1 for every sigma > 1, so the maximum is always at xi = -1: |h(-1)| = 2/(sigma - 1) > 2/(sigma + 1) = h(1)",
        ),
    );
    Ok(out)
}

/// Section VI: Ξ_m for σ = 2.
pub(super) fn xi_m_for_sigma_2(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let var = Expr::var;
    let xi_max_at_2 = c.xi_max.substitute(&[(SIGMA, &Expr::int(2))])?;
    out.push(
        Claim {
            id: "VI.xi_m_for_sigma_2",
            equation: "78",
            claim: "for sigma = 2, Xi_m = 2 rho_m",
            printed: "2 rho_m",
        }
        .compare(
            &(&Expr::int(2) * &var(RHO_M)),
            &xi_max_at_2,
            vec![Alternative::Correction(
                "Xi_m = 2 k_Sigma rho_m: the gain k_Sigma of (78) is missing (2 rho_m is Xi_m for k_Sigma = 1)".into(),
                &(&Expr::int(2) * &c.k_sigma) * &var(RHO_M),
            )],
        ),
    );
    Ok(out)
}

/// Section VI: the gain condition on k_Σ.
pub(super) fn gain_condition(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let var = Expr::var;
    let per_gain = c.xi_max.checked_div(&c.k_sigma)?;
    out.push(
        Claim {
            id: "VI.gain_condition",
            equation: "77",
            claim: "choosing k_Sigma >= f_max/Xi_m always ensures a feasible |alpha_r| <= alpha_max for v = 0 (that is, (77) f_max >= Xi_m)",
            printed: "K_Sigma >= f_max/Xi_m",
        }
        .qualified(
            format!(
                "Xi_m = k_Sigma {} with {} free of k_Sigma and positive for sigma > 1",
                per_gain.canonical_string(),
                per_gain.canonical_string()
            ),
            !per_gain.depends_on(K_SIGMA)
                && per_gain
                    .substitute(&[(SIGMA, &(&c.one + &var(SIGMA_MINUS_ONE)))])?
                    .is_positive_for_positive_variables(),
            Method::ExactSign,
            Verdict::Differs,
            "k_Sigma <= f_max (sigma - 1)/(2 rho_m) (that is, k_Sigma <= k_Sigma f_max/Xi_m): Xi_m grows linearly with k_Sigma, so (77) bounds the gain from above; the printed inequality is reversed, and its right side contains k_Sigma itself",
        ),
    );
    Ok(out)
}

/// Section VI: k_v = 0 is feasible.
pub(super) fn zero_speed_gain_feasible(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let demand_at_zero_gain = (&c.demand - &(&c.k_v * &c.v)).substitute(&[(K_V, &Expr::zero())])?;
    out.push(
        Claim {
            id: "VI.zero_speed_gain_feasible",
            equation: "78",
            claim: "k_v = 0 is always feasible, so reducing k_v finds a solution for any v",
            printed: "k_v = 0 is guaranteed to be feasible",
        }
        .qualified(
            format!(
                "the demand at k_v = 0: {} (free of v; |.| <= Xi_m for rho <= rho_m)",
                demand_at_zero_gain.canonical_string()
            ),
            !demand_at_zero_gain.depends_on(V) && c.sign_55,
            Method::ExactSign,
            Verdict::MatchesUnderConvention,
            "when rho(t) <= rho_m, (77) holds and f_ss(alpha, 0) is increasing with range [-f_max, f_max] on [-alpha_max, alpha_max] (c_z > 0, V.f_ss_monotone); for theta' != 0 the range is larger only under the condition of VI.f_ss_range_grows",
        ),
    );
    Ok(out)
}

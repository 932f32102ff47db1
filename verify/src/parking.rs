//! The algebra of the parking law (`wip_control::parking`), not a claim of the
//! paper: the body-frame kinematics (P1), the implemented yaw-reference
//! derivative, the Lyapunov decrease (P2), the heading-error rate (P3), the
//! bound |ω_d| ≤ k_h/2 and the determinant of the linearization at a rest point
//! with the goal abeam. Each is an exact identity in the canonical form
//! (modulo sin² θ + cos² θ = 1); s(d), s′(d) and μ(ρ) are symbols, with the chain
//! rule d/dt s(d) = s′(d) ḋ and d/dt P(ρ) = μ ρ ρ̇ stated in the claims.

use wip_derive::{AlgebraError, Expr, Matrix};

use crate::check::{Check, Claim};
use wip_derive::variables::{
    COS_THETA, DELTA, DELTA_HAT, GAMMA, K_E, K_H, K_P, K_RHO, K_W, MU, RHO_P, SIN_THETA, S_D,
    S_D_PRIME, THETA_DOT, V, X_O, Y_O,
};

/// The equation column of these checks: they belong to the parking law.
const EQUATION: &str = "parking";

/// d/dt of `f` along ẋ_o = v cos θ, ẏ_o = v sin θ and θ̇ (θ through its sine
/// and cosine).
pub fn along_motion(f: &Expr) -> Result<Expr, AlgebraError> {
    let var = Expr::var;
    let (v, theta_dot) = (var(V), var(THETA_DOT));
    let (sin, cos) = (var(SIN_THETA), var(COS_THETA));
    Ok(
        &(&(&f.partial(X_O) * &(&v * &cos)) + &(&f.partial(Y_O) * &(&v * &sin)))
            + &(&theta_dot * &(&(&f.partial(SIN_THETA) * &cos) - &(&f.partial(COS_THETA) * &sin))),
    )
}

/// Every check of the parking law.
pub fn checks() -> Result<Vec<Check>, AlgebraError> {
    let var = Expr::var;
    let (x, y) = (var(X_O), var(Y_O));
    let (sin, cos) = (var(SIN_THETA), var(COS_THETA));
    let (v, theta_dot) = (var(V), var(THETA_DOT));
    let along = &(&x * &cos) + &(&y * &sin);
    let across = &(&x * &sin) - &(&y * &cos);
    let squared = &(&x * &x) + &(&y * &y);
    let (k_rho, k_h, k_e, k_p, k_w) = (var(K_RHO), var(K_H), var(K_E), var(K_P), var(K_W));
    let (gamma, rho_p, delta, delta_hat) = (var(GAMMA), var(RHO_P), var(DELTA), var(DELTA_HAT));
    let (s_d, s_d_prime, mu) = (var(S_D), var(S_D_PRIME), var(MU));
    let fade = &rho_p * &rho_p;
    let mut out = Vec::new();

    // (P1).
    let along_rate = along_motion(&along)?;
    out.push(Claim { id: "parking.p1_along_rate", equation: EQUATION, claim: "d = x_o cos(theta) + y_o sin(theta) moves as d' = v - theta' l along the model's kinematics", printed: "d' = v - theta' l" }.identity(&(&along_rate - &(&v - &(&theta_dot * &across)))));
    out.push(
        Claim {
            id: "parking.p1_across_rate",
            equation: EQUATION,
            claim: "l = x_o sin(theta) - y_o cos(theta) moves as l' = theta' d",
            printed: "l' = theta' d",
        }
        .identity(&(&along_motion(&across)? - &(&theta_dot * &along))),
    );
    let half = Expr::ratio(1, 2)?;
    out.push(
        Claim {
            id: "parking.p1_radial_rate",
            equation: EQUATION,
            claim: "rho rho' = d v, and rho^2 = d^2 + l^2",
            printed: "rho rho' = d v",
        }
        .identity(
            &(&(&along_motion(&(&half * &squared))? - &(&along * &v))
                + &(&(&(&along * &along) + &(&across * &across)) - &squared)),
        ),
    );

    // The yaw reference and the derivative the controller implements.
    let denominator = &squared + &fade;
    let yaw_reference = -&(&k_h * &(&along * &across)).checked_div(&denominator)?;
    let squared_denominator = &denominator * &denominator;
    let d_along = -&(&(&k_h * &across) * &(&(&(&across * &across) - &(&along * &along)) + &fade))
        .checked_div(&squared_denominator)?;
    let d_across = -&(&(&k_h * &along) * &(&(&(&along * &along) - &(&across * &across)) + &fade))
        .checked_div(&squared_denominator)?;
    let implemented =
        &(&d_along * &(&v - &(&theta_dot * &across))) + &(&d_across * &(&theta_dot * &along));
    let yaw_reference_rate = along_motion(&yaw_reference)?;
    out.push(
        Claim { id: "parking.yaw_reference_rate", equation: EQUATION, claim: "the controller's omega_d' = d(omega_d)/dd (v - theta' l) + d(omega_d)/dl theta' d, with its closed-form partials, is the time derivative of omega_d = -k_h d l/(d^2 + l^2 + rho_p^2) along the motion", printed: "d(omega_d)/dd = -k_h l (l^2 - d^2 + rho_p^2)/N^2, d(omega_d)/dl = -k_h d (d^2 - l^2 + rho_p^2)/N^2" }.identity(&(&yaw_reference_rate - &implemented))
        .required(),
    );

    // (P2): W = k_p P(rho) + e_v^2/2 + e_w^2/2 + (delta - delta_hat)^2/(2 gamma)
    // under v' = a + delta, theta'' = w_1 and the law.
    let speed_error = &v + &s_d; // e_v = v - v_d, v_d = -s(d)
    let yaw_error = &theta_dot - &yaw_reference;
    let reference_speed_rate = -&(&s_d_prime * &along_rate); // v_d' = -s'(d) d'
    let acceleration = &(&(&reference_speed_rate - &(&k_e * &speed_error))
        - &(&(&k_p * &mu) * &along))
        - &delta_hat;
    let w_1 = &yaw_reference_rate - &(&k_w * &yaw_error);
    let offset_error = &delta - &delta_hat;
    let estimate_rate = &gamma * &speed_error; // delta_hat' = gamma e_v
    let w_rate = &(&(&(&k_p * &mu) * &along_motion(&(&half * &squared))?)
        + &(&speed_error * &(&(&acceleration + &delta) - &reference_speed_rate)))
        + &(&(&yaw_error * &(&w_1 - &yaw_reference_rate))
            - &(&offset_error * &estimate_rate).checked_div(&gamma)?);
    let claimed = -&(&(&(&(&k_p * &mu) * &(&along * &s_d))
        + &(&k_e * &(&speed_error * &speed_error)))
        + &(&k_w * &(&yaw_error * &yaw_error)));
    out.push(
        Claim { id: "parking.p2_lyapunov_decrease", equation: EQUATION, claim: "W' = -k_p mu(rho) d s(d) - k_e e_v^2 - k_w e_w^2 for W = k_p rho_s^2 (sqrt(1 + rho^2/rho_s^2) - 1) + e_v^2/2 + e_w^2/2 + (delta - delta_hat)^2/(2 gamma), under v' = a + delta, theta'' = w_1, a = v_d' - k_e e_v - k_p mu d - delta_hat, w_1 = omega_d' - k_w e_w, delta_hat' = gamma e_v (chain rule: d/dt of the first term is k_p mu rho rho', v_d' = -s'(d) d')", printed: "W' = -k_p mu d s(d) - k_e e_v^2 - k_w e_w^2 <= 0" }.identity(&(&w_rate - &claimed))
        .required(),
    );

    // (P3): with e_v = e_w = 0, (l/d)' = -(l/d) [k_h rho^2/(rho^2 + rho_p^2) - s(d)/d].
    let ratio = across.checked_div(&along)?;
    let ratio_rate =
        along_motion(&ratio)?.substitute(&[(V, &-&s_d), (THETA_DOT, &yaw_reference)])?;
    let rate = &(&k_h * &squared).checked_div(&denominator)? - &s_d.checked_div(&along)?;
    out.push(Claim { id: "parking.p3_heading_error_rate", equation: EQUATION, claim: "with v = v_d and theta' = omega_d, tan(psi) = l/d moves as (l/d)' = -(l/d) [k_h rho^2/(rho^2 + rho_p^2) - s(d)/d]", printed: "(l/d)' = -(l/d) [k_h rho^2/(rho^2 + rho_p^2) - s(d)/d]" }.identity(&(&ratio_rate + &(&ratio * &rate))));

    // |omega_d| <= k_h/2: k_h (rho^2 + rho_p^2)/2 -/+ k_h d l = k_h ((d -/+ l)^2 + rho_p^2)/2.
    let bound = |sign: &Expr| -> Result<Expr, AlgebraError> {
        let shifted = &along - &(sign * &across);
        Ok(
            &(&(&(&half * &k_h) * &denominator) - &(sign * &(&k_h * &(&along * &across))))
                - &(&(&half * &k_h) * &(&(&shifted * &shifted) + &fade)),
        )
    };
    let difference = &bound(&Expr::one())?.pow(2) + &bound(&-&Expr::one())?.pow(2);
    out.push(Claim { id: "parking.yaw_reference_bound", equation: EQUATION, claim: "|omega_d| <= k_h/2: (k_h/2)(d^2 + l^2 + rho_p^2) -/+ k_h d l = (k_h/2)((d -/+ l)^2 + rho_p^2) >= 0", printed: "|omega_d| <= k_h/2" }.identity(&difference));

    // The rest point with the goal abeam (theta = 0, d = x_o = 0, l = -y_o):
    // the linearization in (d, e_v, delta - delta_hat) of d' = e_v - s(d) - l omega_d,
    // e_v' = -k_e e_v - k_p mu d + (delta - delta_hat), (delta - delta_hat)' = -gamma e_v,
    // with s(d) ~ k_rho d.
    let (speed_error_symbol, offset_symbol) = (var(V), var(DELTA));
    let at_heading_zero =
        |e: &Expr| e.substitute(&[(SIN_THETA, &Expr::zero()), (COS_THETA, &Expr::one())]);
    let l0 = -&y;
    let reference_at = at_heading_zero(&yaw_reference)?;
    let along_dynamics = &(&speed_error_symbol - &(&k_rho * &x)) - &(&l0 * &reference_at);
    let speed_dynamics =
        &(&-&(&k_e * &speed_error_symbol) - &(&(&k_p * &mu) * &x)) + &offset_symbol;
    let offset_dynamics = -&(&gamma * &speed_error_symbol);
    let at_rest = |e: Expr| e.substitute(&[(X_O, &Expr::zero())]);
    let mut rows = Vec::new();
    for f in [&along_dynamics, &speed_dynamics, &offset_dynamics] {
        rows.push(vec![
            at_rest(f.partial(X_O))?,
            at_rest(f.partial(V))?,
            at_rest(f.partial(DELTA))?,
        ]);
    }
    let jacobian = Matrix::from_rows(rows);
    let l_squared = &l0 * &l0;
    let c = &(&k_h * &l_squared).checked_div(&(&l_squared + &fade))? - &k_rho;
    out.push(Claim { id: "parking.abeam_rest_point_determinant", equation: EQUATION, claim: "at a rest point with the goal abeam (d = 0, l != 0) the linearization of (d, e_v, delta - delta_hat) has determinant c gamma with c = k_h l^2/(l^2 + rho_p^2) - k_rho, so for gamma > 0 and c > 0 an eigenvalue has a positive real part", printed: "det = c gamma" }.identity(&(&jacobian.determinant() - &(&c * &gamma))));
    Ok(out)
}

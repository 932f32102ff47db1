//! The algebra of the parking law (`wip_control::parking`), not a claim of the
//! paper: the body-frame kinematics (P1), the implemented yaw-reference
//! derivative, the Lyapunov decrease (P2), the heading-error rate (P3), the
//! bound |ω_d| ≤ k_h/2 and the determinant of the linearization at a rest point
//! with the goal abeam. Each is an exact identity in the canonical form
//! (modulo sin² θ + cos² θ = 1); s(d), s′(d) and μ(ρ) are symbols, with the chain
//! rule d/dt s(d) = s′(d) ḋ and d/dt P(ρ) = μ ρ ρ̇ stated in the claims.

use wip_derive::{AlgebraError, Expr, Matrix};

use crate::check::{run_table, Check, Claim};
use wip_derive::variables::audit::{
    DELTA, DELTA_HAT, GAMMA, K_E, K_H, K_P, K_RHO, K_W, MU, RHO_P, S_D, S_D_PRIME,
};
use wip_derive::variables::{COS_THETA, SIN_THETA, THETA_DOT, V, X_O, Y_O};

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

/// The parking law's identities, one function per property, in the order of `verification.json`.
const EQUATIONS: [Equations; 6] = [
    p1_kinematics,
    yaw_reference_rate,
    p2_lyapunov_decrease,
    p3_heading_error_rate,
    yaw_reference_bound,
    abeam_rest_point,
];

type Equations = fn(&Context) -> Result<Vec<Check>, AlgebraError>;

/// The parking law's symbols and shared expressions, computed once.
struct Context {
    /// X_o.
    x: Expr,
    /// Y_o.
    y: Expr,
    /// The speed v.
    v: Expr,
    /// The yaw rate θ̇.
    theta_dot: Expr,
    /// D = x_o cos θ + y_o sin θ, the goal's distance along the heading.
    along: Expr,
    /// L = x_o sin θ − y_o cos θ, across it.
    across: Expr,
    /// Ρ² = x_o² + y_o².
    squared: Expr,
    /// The gains.
    k_rho: Expr,
    k_h: Expr,
    k_e: Expr,
    k_p: Expr,
    k_w: Expr,
    /// The adaptation gain γ.
    gamma: Expr,
    /// The unknown offset δ and its estimate.
    delta: Expr,
    delta_hat: Expr,
    /// S(d), s′(d) and μ(ρ), kept as symbols.
    s_d: Expr,
    s_d_prime: Expr,
    mu: Expr,
    /// Ρ_p².
    fade: Expr,
    /// D′ along the motion.
    along_rate: Expr,
    /// ½.
    half: Expr,
    /// N = ρ² + ρ_p².
    denominator: Expr,
    /// Ω_d = −k_h d l/N.
    yaw_reference: Expr,
    /// Ω_d′ along the motion.
    yaw_reference_rate: Expr,
}

impl Context {
    fn new() -> Result<Context, AlgebraError> {
        let var = Expr::var;
        let (x, y) = (var(X_O), var(Y_O));
        let (sin, cos) = (var(SIN_THETA), var(COS_THETA));
        let along = &(&x * &cos) + &(&y * &sin);
        let across = &(&x * &sin) - &(&y * &cos);
        let squared = &(&x * &x) + &(&y * &y);
        let (k_h, rho_p) = (var(K_H), var(RHO_P));
        let fade = &rho_p * &rho_p;
        let along_rate = along_motion(&along)?;
        let denominator = &squared + &fade;
        let yaw_reference = -&(&k_h * &(&along * &across)).checked_div(&denominator)?;
        let yaw_reference_rate = along_motion(&yaw_reference)?;
        Ok(Context {
            x,
            y,
            v: var(V),
            theta_dot: var(THETA_DOT),
            along,
            across,
            squared,
            k_rho: var(K_RHO),
            k_h,
            k_e: var(K_E),
            k_p: var(K_P),
            k_w: var(K_W),
            gamma: var(GAMMA),
            delta: var(DELTA),
            delta_hat: var(DELTA_HAT),
            s_d: var(S_D),
            s_d_prime: var(S_D_PRIME),
            mu: var(MU),
            fade,
            along_rate,
            half: Expr::ratio(1, 2)?,
            denominator,
            yaw_reference,
            yaw_reference_rate,
        })
    }
}

/// Every exact identity of the parking law (`parking.*`).
pub fn checks() -> Result<Vec<Check>, AlgebraError> {
    run_table(&Context::new()?, &EQUATIONS)
}

/// (P1): how d, l and ρ move along the model's kinematics.
fn p1_kinematics(c: &Context) -> Result<Vec<Check>, AlgebraError> {
    Ok(vec![
        Claim { id: "parking.p1_along_rate", equation: EQUATION, claim: "d = x_o cos(theta) + y_o sin(theta) moves as d' = v - theta' l along the model's kinematics", printed: "d' = v - theta' l" }.identity(&(&c.along_rate - &(&c.v - &(&c.theta_dot * &c.across)))),
        Claim {
            id: "parking.p1_across_rate",
            equation: EQUATION,
            claim: "l = x_o sin(theta) - y_o cos(theta) moves as l' = theta' d",
            printed: "l' = theta' d",
        }
        .identity(&(&along_motion(&c.across)? - &(&c.theta_dot * &c.along))),
        Claim {
            id: "parking.p1_radial_rate",
            equation: EQUATION,
            claim: "rho rho' = d v, and rho^2 = d^2 + l^2",
            printed: "rho rho' = d v",
        }
        .identity(
            &(&(&along_motion(&(&c.half * &c.squared))? - &(&c.along * &c.v))
                + &(&(&(&c.along * &c.along) + &(&c.across * &c.across)) - &c.squared)),
        ),
    ])
}

/// The yaw reference ω_d and the derivative the controller implements.
fn yaw_reference_rate(c: &Context) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    // The yaw reference and the derivative the controller implements.
    let squared_denominator = &c.denominator * &c.denominator;
    let d_along = -&(&(&c.k_h * &c.across)
        * &(&(&(&c.across * &c.across) - &(&c.along * &c.along)) + &c.fade))
        .checked_div(&squared_denominator)?;
    let d_across = -&(&(&c.k_h * &c.along)
        * &(&(&(&c.along * &c.along) - &(&c.across * &c.across)) + &c.fade))
        .checked_div(&squared_denominator)?;
    let implemented = &(&d_along * &(&c.v - &(&c.theta_dot * &c.across)))
        + &(&d_across * &(&c.theta_dot * &c.along));
    out.push(
        Claim { id: "parking.yaw_reference_rate", equation: EQUATION, claim: "the controller's omega_d' = d(omega_d)/dd (v - theta' l) + d(omega_d)/dl theta' d, with its closed-form partials, is the time derivative of omega_d = -k_h d l/(d^2 + l^2 + rho_p^2) along the motion", printed: "d(omega_d)/dd = -k_h l (l^2 - d^2 + rho_p^2)/N^2, d(omega_d)/dl = -k_h d (d^2 - l^2 + rho_p^2)/N^2" }.identity(&(&c.yaw_reference_rate - &implemented))
        .required(),
    );
    Ok(out)
}

/// (P2): the decrease of W under the law.
fn p2_lyapunov_decrease(c: &Context) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    // (P2): W = k_p P(rho) + e_v^2/2 + e_w^2/2 + (delta - delta_hat)^2/(2 gamma)
    // under v' = a + delta, theta'' = w_1 and the law.
    let speed_error = &c.v + &c.s_d; // e_v = v - v_d, v_d = -s(d)
    let yaw_error = &c.theta_dot - &c.yaw_reference;
    let reference_speed_rate = -&(&c.s_d_prime * &c.along_rate); // v_d' = -s'(d) d'
    let acceleration = &(&(&reference_speed_rate - &(&c.k_e * &speed_error))
        - &(&(&c.k_p * &c.mu) * &c.along))
        - &c.delta_hat;
    let w_1 = &c.yaw_reference_rate - &(&c.k_w * &yaw_error);
    let offset_error = &c.delta - &c.delta_hat;
    let estimate_rate = &c.gamma * &speed_error; // delta_hat' = gamma e_v
    let w_rate = &(&(&(&c.k_p * &c.mu) * &along_motion(&(&c.half * &c.squared))?)
        + &(&speed_error * &(&(&acceleration + &c.delta) - &reference_speed_rate)))
        + &(&(&yaw_error * &(&w_1 - &c.yaw_reference_rate))
            - &(&offset_error * &estimate_rate).checked_div(&c.gamma)?);
    let claimed = -&(&(&(&(&c.k_p * &c.mu) * &(&c.along * &c.s_d))
        + &(&c.k_e * &(&speed_error * &speed_error)))
        + &(&c.k_w * &(&yaw_error * &yaw_error)));
    out.push(
        Claim { id: "parking.p2_lyapunov_decrease", equation: EQUATION, claim: "W' = -k_p mu(rho) d s(d) - k_e e_v^2 - k_w e_w^2 for W = k_p rho_s^2 (sqrt(1 + rho^2/rho_s^2) - 1) + e_v^2/2 + e_w^2/2 + (delta - delta_hat)^2/(2 gamma), under v' = a + delta, theta'' = w_1, a = v_d' - k_e e_v - k_p mu d - delta_hat, w_1 = omega_d' - k_w e_w, delta_hat' = gamma e_v (chain rule: d/dt of the first term is k_p mu rho rho', v_d' = -s'(d) d')", printed: "W' = -k_p mu d s(d) - k_e e_v^2 - k_w e_w^2 <= 0" }.identity(&(&w_rate - &claimed))
        .required(),
    );
    Ok(out)
}

/// (P3): the heading error's rate with e_v = e_w = 0.
fn p3_heading_error_rate(c: &Context) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    // (P3): with e_v = e_w = 0, (l/d)' = -(l/d) [k_h rho^2/(rho^2 + rho_p^2) - s(d)/d].
    let ratio = c.across.checked_div(&c.along)?;
    let ratio_rate =
        along_motion(&ratio)?.substitute(&[(V, &-&c.s_d), (THETA_DOT, &c.yaw_reference)])?;
    let rate =
        &(&c.k_h * &c.squared).checked_div(&c.denominator)? - &c.s_d.checked_div(&c.along)?;
    out.push(Claim { id: "parking.p3_heading_error_rate", equation: EQUATION, claim: "with v = v_d and theta' = omega_d, tan(psi) = l/d moves as (l/d)' = -(l/d) [k_h rho^2/(rho^2 + rho_p^2) - s(d)/d]", printed: "(l/d)' = -(l/d) [k_h rho^2/(rho^2 + rho_p^2) - s(d)/d]" }.identity(&(&ratio_rate + &(&ratio * &rate))));
    Ok(out)
}

/// |ω_d| ≤ k_h/2.
fn yaw_reference_bound(c: &Context) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    // |omega_d| <= k_h/2: k_h (rho^2 + rho_p^2)/2 -/+ k_h d l = k_h ((d -/+ l)^2 + rho_p^2)/2.
    let bound = |sign: &Expr| -> Result<Expr, AlgebraError> {
        let shifted = &c.along - &(sign * &c.across);
        Ok(&(&(&(&c.half * &c.k_h) * &c.denominator)
            - &(sign * &(&c.k_h * &(&c.along * &c.across))))
            - &(&(&c.half * &c.k_h) * &(&(&shifted * &shifted) + &c.fade)))
    };
    let difference = &bound(&Expr::one())?.pow(2) + &bound(&-&Expr::one())?.pow(2);
    out.push(Claim { id: "parking.yaw_reference_bound", equation: EQUATION, claim: "|omega_d| <= k_h/2: (k_h/2)(d^2 + l^2 + rho_p^2) -/+ k_h d l = (k_h/2)((d -/+ l)^2 + rho_p^2) >= 0", printed: "|omega_d| <= k_h/2" }.identity(&difference));
    Ok(out)
}

/// The rest point with the goal abeam, linearized.
fn abeam_rest_point(c: &Context) -> Result<Vec<Check>, AlgebraError> {
    let mut out = Vec::new();
    let var = Expr::var;
    // The rest point with the goal abeam (theta = 0, d = x_o = 0, l = -y_o):
    // the linearization in (d, e_v, delta - delta_hat) of d' = e_v - s(d) - l omega_d,
    // e_v' = -k_e e_v - k_p mu d + (delta - delta_hat), (delta - delta_hat)' = -gamma e_v,
    // with s(d) ~ k_rho d.
    let speed_error_symbol = var(V);
    let offset_symbol = var(DELTA);
    let at_heading_zero =
        |e: &Expr| e.substitute(&[(SIN_THETA, &Expr::zero()), (COS_THETA, &Expr::one())]);
    let l0 = -&c.y;
    let reference_at = at_heading_zero(&c.yaw_reference)?;
    let along_dynamics = &(&speed_error_symbol - &(&c.k_rho * &c.x)) - &(&l0 * &reference_at);
    let speed_dynamics =
        &(&-&(&c.k_e * &speed_error_symbol) - &(&(&c.k_p * &c.mu) * &c.x)) + &offset_symbol;
    let offset_dynamics = -&(&c.gamma * &speed_error_symbol);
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
    // The c of the claim (named `coefficient`: `c` is the context here).
    let coefficient = &(&c.k_h * &l_squared).checked_div(&(&l_squared + &c.fade))? - &c.k_rho;
    out.push(Claim { id: "parking.abeam_rest_point_determinant", equation: EQUATION, claim: "at a rest point with the goal abeam (d = 0, l != 0) the linearization of (d, e_v, delta - delta_hat) has determinant c gamma with c = k_h l^2/(l^2 + rho_p^2) - k_rho, so for gamma > 0 and c > 0 an eigenvalue has a positive real part", printed: "det = c gamma" }.identity(&(&jacobian.determinant() - &(&coefficient * &c.gamma))));
    Ok(out)
}

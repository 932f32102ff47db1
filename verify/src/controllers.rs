//! Sections V and VI: the algebra of the paper's controllers. The lower-level
//! laws (50) and (79), the velocity controller's Lyapunov function (51)–(58),
//! the polar kinematics (59)–(60), Proposition 1 (62)–(73) and Proposition 2
//! (74)–(78), with every sentence that states a property of them (a sign, a
//! bound, a limit, a maximum).
//!
//! Each check is exact: an identity in the canonical form (modulo
//! sin² + cos² = 1 for θ, α and the polar angle φ), or a polynomial whose
//! coefficients all have one sign. Quantities that the paper keeps abstract
//! stay symbols: the value f_ss of the steady acceleration in (51)–(58), the
//! partial derivatives V_ρ, V_φ, V_θ of a general potential V_Σ in
//! Proposition 1, ξ = cos(θ − φ) in (77)–(78). Where a claim needs the sign of
//! f_ss, it is taken from the derived f_ss of (49) (the property (55)).

use wip_derive::feedback::Feedback;
use wip_derive::{AlgebraError, DerivedModel, Expr, Matrix};

use crate::check::{difference_text, run_table, Alternative, Check, Claim, Method, Verdict};
use crate::section4::closed_loop_in_w;
use crate::section5::SteadyAcceleration;
use wip_derive::variables::audit::{
    ALPHA_M, ALPHA_R, ALPHA_R_DOT, E_TRACK, F_SS, F_SS_SLOPE, K_A, K_AV, K_Q, K_QV, K_R, K_SIGMA,
    K_V, K_W, LAMBDA, PHI, RHO, RHO_M, SIGMA, SIGMA_MINUS_ONE, V_D, V_PHI, V_RHO, V_SS, V_SS_DOT,
    V_THETA, XI,
};
use wip_derive::variables::{Var, ALPHA_DOT, C_Z, THETA, THETA_DOT, V, W_1, W_2};

/// The time derivative of `e` by the chain rule, given the rate of each
/// variable it depends on (angles through their sine and cosine).
fn time_derivative(e: &Expr, rates: &[(Var, &Expr)]) -> Expr {
    let mut sum = Expr::zero();
    for (variable, rate) in rates {
        sum = &sum + &(&e.partial(*variable) * *rate);
    }
    sum
}

/// The characteristic polynomial det(λ I − A) of a linear error loop
/// ë = a_0 e + a_1 ė, given ë as an expression in e (`e_track`) and ė (`rate`).
fn characteristic_polynomial(error_acceleration: &Expr, rate: Var) -> Expr {
    let lambda = Expr::var(LAMBDA);
    let a_0 = error_acceleration.partial(E_TRACK);
    let a_1 = error_acceleration.partial(rate);
    let shifted = Matrix::from_rows(vec![
        vec![lambda.clone(), -&Expr::one()],
        vec![-&a_0, &lambda - &a_1],
    ]);
    shifted.determinant()
}

/// Whether a polynomial in λ of degree two has positive coefficients for
/// positive gains (Hurwitz, for degree two), and what they are.
fn hurwitz_of_degree_two(polynomial: &Expr) -> Result<(bool, String), AlgebraError> {
    let at = |l: i64| polynomial.substitute(&[(LAMBDA, &Expr::int(l))]);
    let constant = at(0)?;
    let linear = polynomial
        .partial(LAMBDA)
        .substitute(&[(LAMBDA, &Expr::zero())])?;
    let quadratic = polynomial.partial(LAMBDA).partial(LAMBDA);
    let positive = |e: &Expr| e.is_positive_for_positive_variables();
    Ok((
        positive(&constant) && positive(&linear) && positive(&quadratic),
        format!(
            "det(lambda I - A) = {}: coefficients {}, {}, {}",
            polynomial.canonical_string(),
            quadratic.canonical_string(),
            linear.canonical_string(),
            constant.canonical_string()
        ),
    ))
}

/// The checks of Sections V and VI, one function per equation (or per sentence that states a property), in the order of `verification.json`.
const EQUATIONS: [Equations; 18] = [
    eq50_lower_level,
    eq79_lower_level,
    eq51_53_lyapunov,
    eq54_55_57_law_and_sign,
    eq56_58_limit,
    eq59_60_polar,
    eq62_66_proposition_1,
    eq67_69_proposition_1,
    eq64_71_73_invariance,
    eq74_lower_bound,
    eq75_76_gradients,
    rest_points_of_74,
    eq63_with_74,
    eq78_critical_point,
    xi_m_outside,
    xi_m_for_sigma_2,
    gain_condition,
    zero_speed_gain_feasible,
];

type Equations = fn(&Context<'_>) -> Result<Vec<Check>, AlgebraError>;

/// The symbols and the shared algebra of the controllers' checks, computed
/// once: the closed loop in w of (35)–(36), the Lyapunov function of (51), the
/// polar kinematics of (59)–(60), Proposition 1's rate and laws (62)–(66) and
/// Proposition 2's potential (74).
struct Context<'a> {
    feedback: &'a Feedback,
    /// ẋ of (35)–(36) in the inputs w.
    in_w: Vec<Expr>,
    half: Expr,
    one: Expr,
    theta_dot: Expr,
    alpha_dot: Expr,
    v: Expr,
    /// A tracking error of (50) or (79).
    error: Expr,
    k_a: Expr,
    k_av: Expr,
    /// w₂ of (50): −k_av α̇ − k_a e.
    w_2_of_50: Expr,
    /// The characteristic polynomial of α's loop under (50).
    alpha_polynomial: Expr,
    alpha_r: Expr,
    alpha_m: Expr,
    k_r: Expr,
    k_v: Expr,
    f_ss: Expr,
    /// (α_m² − α_r²)².
    gap_squared: Expr,
    /// v_ss − v_d.
    speed_error: Expr,
    /// The rate (53) of V_Σ of (51) with v̇_ss = f_ss.
    rate_53: Expr,
    /// f_ss(α) = f_ss(α, 0) of the derivation, h = f_ss/sin α, the certificate
    /// of (55) and the limit (56) (see [`SteadyAcceleration`]).
    steady: Expr,
    per_sine: Expr,
    sign_55: bool,
    limit: Expr,
    rho: Expr,
    /// cos(θ − φ) and sin(θ − φ).
    cos_psi: Expr,
    sin_psi: Expr,
    /// ρ̇ and φ̇ from x_o = ρ cos φ, y_o = ρ sin φ and the model's kinematics.
    rho_rate: Expr,
    phi_rate: Expr,
    /// ρ̇ and φ̇ as (60) prints them.
    printed_rho_rate: Expr,
    printed_phi_rate: Expr,
    v_rho: Expr,
    v_phi: Expr,
    v_theta: Expr,
    k_w: Expr,
    /// V̇ along (60), v̇ = f_ss and θ̈ of (43).
    rate_66: Expr,
    /// V_ρ cos(θ − φ) + V_φ sin(θ − φ)/ρ.
    bracket: Expr,
    /// w₁ of (62) and f_ss of (63).
    w_1_of_62: Expr,
    f_ss_of_63: Expr,
    k_sigma: Expr,
    sigma: Expr,
    xi: Expr,
    /// σ + cos(θ − φ), V_Σ of (74), and the left side of (72) for it.
    denominator: Expr,
    potential: Expr,
    left_72: Expr,
    /// The steady acceleration (63) demands under (74) at v = 0.
    demand: Expr,
    /// h(ξ) of (78) and Ξ_m = 2 k_Σ ρ_m/(σ − 1).
    h: Expr,
    xi_max: Expr,
}

impl<'a> Context<'a> {
    fn new(model: &DerivedModel, feedback: &'a Feedback) -> Result<Context<'a>, AlgebraError> {
        let var = Expr::var;
        let half = Expr::ratio(1, 2)?;
        let one = Expr::one();
        let in_w = closed_loop_in_w(model, feedback)?;
        let (k_a, k_av, error) = (var(K_A), var(K_AV), var(E_TRACK));
        let (theta_dot, alpha_dot, v) = (var(THETA_DOT), var(ALPHA_DOT), var(V));
        let w_2_of_50 = &-&(&k_av * &alpha_dot) - &(&k_a * &error);
        let alpha_loop = in_w[4].substitute(&[(W_2, &w_2_of_50)])?;
        let alpha_polynomial = characteristic_polynomial(&alpha_loop, ALPHA_DOT);
        let (alpha_r, alpha_r_dot, alpha_m) = (var(ALPHA_R), var(ALPHA_R_DOT), var(ALPHA_M));
        let (v_ss, v_ss_dot, v_d) = (var(V_SS), var(V_SS_DOT), var(V_D));
        let (k_r, k_v, f_ss) = (var(K_R), var(K_V), var(F_SS));
        let gap = &(&alpha_m * &alpha_m) - &(&alpha_r * &alpha_r);
        let gap_squared = &gap * &gap;
        let speed_error = &v_ss - &v_d;
        let v_sigma =
            &half.checked_div(&gap)? + &(&(&half * &k_v) * &(&speed_error * &speed_error));
        let v_sigma_rate = time_derivative(&v_sigma, &[(ALPHA_R, &alpha_r_dot), (V_SS, &v_ss_dot)]);
        let rate_53 = v_sigma_rate.substitute(&[(V_SS_DOT, &f_ss)])?;
        let SteadyAcceleration {
            steady,
            per_sine,
            positive: sign_55,
            limit,
            ..
        } = SteadyAcceleration::of(feedback)?;
        let rho = var(RHO);
        let (sin_phi, cos_phi) = (Expr::sin(PHI), Expr::cos(PHI));
        let (sin_theta, cos_theta) = (Expr::sin(THETA), Expr::cos(THETA));
        let cos_psi = &(&cos_theta * &cos_phi) + &(&sin_theta * &sin_phi);
        let sin_psi = &(&sin_theta * &cos_phi) - &(&cos_theta * &sin_phi);
        let (x_rate, y_rate) = (&in_w[0], &in_w[1]);
        let rho_rate = &(&cos_phi * x_rate) + &(&sin_phi * y_rate);
        let phi_rate = (&(&cos_phi * y_rate) - &(&sin_phi * x_rate)).checked_div(&rho)?;
        let printed_rho_rate = &v * &cos_psi;
        let printed_phi_rate = (&v * &sin_psi).checked_div(&rho)?;
        let (v_rho, v_phi, v_theta) = (var(V_RHO), var(V_PHI), var(V_THETA));
        let k_w = var(K_W);
        let potential_part =
            &(&v_rho * &rho_rate) + &(&(&v_phi * &phi_rate) + &(&v_theta * &theta_dot));
        let rate_66 = &potential_part + &(&(&v * &f_ss) + &(&theta_dot * &in_w[6]));
        let bracket = &(&v_rho * &cos_psi) + &(&v_phi * &sin_psi.checked_div(&rho)?);
        let w_1_of_62 = &-&v_theta - &(&k_w * &theta_dot);
        let f_ss_of_63 = &-&bracket - &(&k_v * &v);
        let (k_sigma, sigma, xi) = (var(K_SIGMA), var(SIGMA), var(XI));
        let denominator = &sigma + &cos_psi;
        let potential = (&k_sigma * &rho.pow(2)).checked_div(&denominator)?;
        let left_72 = &(&potential.partial(RHO) * &cos_psi)
            + &(&potential.partial(PHI) * &sin_psi.checked_div(&rho)?);
        let demand =
            -&(&(&k_sigma * &rho) * &shape(&sigma, &cos_psi)).checked_div(&denominator.pow(2))?;
        let h = shape(&sigma, &xi).checked_div(&(&sigma + &xi).pow(2))?;
        let xi_max = (&(&Expr::int(2) * &k_sigma) * &var(RHO_M)).checked_div(&(&sigma - &one))?;
        Ok(Context {
            feedback,
            in_w,
            half,
            one,
            theta_dot,
            alpha_dot,
            v,
            error,
            k_a,
            k_av,
            w_2_of_50,
            alpha_polynomial,
            alpha_r,
            alpha_m,
            k_r,
            k_v,
            f_ss,
            gap_squared,
            speed_error,
            rate_53,
            steady,
            per_sine,
            sign_55,
            limit,
            rho,
            cos_psi,
            sin_psi,
            rho_rate,
            phi_rate,
            printed_rho_rate,
            printed_phi_rate,
            v_rho,
            v_phi,
            v_theta,
            k_w,
            rate_66,
            bracket,
            w_1_of_62,
            f_ss_of_63,
            k_sigma,
            sigma,
            xi,
            denominator,
            potential,
            left_72,
            demand,
            h,
            xi_max,
        })
    }

    /// 3x² + 2σx − 1, the numerator's shape in (76) and (78).
    fn shape(&self, x: &Expr) -> Expr {
        shape(&self.sigma, x)
    }
}

/// 3x² + 2σx − 1.
fn shape(sigma: &Expr, x: &Expr) -> Expr {
    &(&(&Expr::int(3) * &x.pow(2)) + &(&(&Expr::int(2) * sigma) * x)) - &Expr::one()
}

/// Every check of the controllers of Sections V and VI.
pub fn checks(model: &DerivedModel, feedback: &Feedback) -> Result<Vec<Check>, AlgebraError> {
    run_table(&Context::new(model, feedback)?, &EQUATIONS)
}

/// (50): under θ̈ = w₁, α̈ = w₂ of (43)–(44) each error obeys ë = −k ė − k e, Hurwitz for positive gains.
fn eq50_lower_level(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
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

/// (79): the position controller's lower level, as printed and as read.
fn eq79_lower_level(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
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

/// (51)–(53): V_Σ and its rate along α̇_r and v̇_ss (v_d constant).
fn eq51_53_lyapunov(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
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
fn eq54_55_57_law_and_sign(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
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
fn eq56_58_limit(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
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

/// (59)–(60): the polar kinematics and the domain (70).
fn eq59_60_polar(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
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
fn eq62_66_proposition_1(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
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
fn eq67_69_proposition_1(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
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
fn eq64_71_73_invariance(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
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
fn eq74_lower_bound(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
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
fn eq75_76_gradients(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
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
fn rest_points_of_74(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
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
fn eq63_with_74(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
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
fn eq78_critical_point(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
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
fn xi_m_outside(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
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
fn xi_m_for_sigma_2(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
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
fn gain_condition(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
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
fn zero_speed_gain_feasible(c: &Context<'_>) -> Result<Vec<Check>, AlgebraError> {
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

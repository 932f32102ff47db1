//! The symbols and the shared algebra of the controllers' checks, and the
//! helpers they use (chain rule, characteristic polynomial, Hurwitz test).

use wip_derive::feedback::Feedback;
use wip_derive::{AlgebraError, DerivedModel, Expr, Matrix};

use crate::section4::closed_loop_in_w;
use crate::section5::SteadyAcceleration;
use wip_derive::variables::audit::{
    ALPHA_M, ALPHA_R, ALPHA_R_DOT, E_TRACK, F_SS, K_A, K_AV, K_R, K_SIGMA, K_V, K_W, LAMBDA, PHI,
    RHO, RHO_M, SIGMA, V_D, V_PHI, V_RHO, V_SS, V_SS_DOT, V_THETA, XI,
};
use wip_derive::variables::{Var, ALPHA_DOT, THETA, THETA_DOT, V, W_2};

/// The time derivative of `e` by the chain rule, given the rate of each
/// variable it depends on (angles through their sine and cosine).
pub(super) fn time_derivative(e: &Expr, rates: &[(Var, &Expr)]) -> Expr {
    let mut sum = Expr::zero();
    for (variable, rate) in rates {
        sum = &sum + &(&e.partial(*variable) * *rate);
    }
    sum
}

/// The characteristic polynomial det(λ I − A) of a linear error loop
/// ë = a_0 e + a_1 ė, given ë as an expression in e (`e_track`) and ė (`rate`).
pub(super) fn characteristic_polynomial(error_acceleration: &Expr, rate: Var) -> Expr {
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
pub(super) fn hurwitz_of_degree_two(polynomial: &Expr) -> Result<(bool, String), AlgebraError> {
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

/// The symbols and the shared algebra of the controllers' checks, computed
/// once: the closed loop in w of (35)–(36), the Lyapunov function of (51), the
/// polar kinematics of (59)–(60), Proposition 1's rate and laws (62)–(66) and
/// Proposition 2's potential (74).
pub(super) struct Context<'a> {
    pub(super) feedback: &'a Feedback,
    /// ẋ of (35)–(36) in the inputs w.
    pub(super) in_w: Vec<Expr>,
    pub(super) half: Expr,
    pub(super) one: Expr,
    pub(super) theta_dot: Expr,
    pub(super) alpha_dot: Expr,
    pub(super) v: Expr,
    /// A tracking error of (50) or (79).
    pub(super) error: Expr,
    pub(super) k_a: Expr,
    pub(super) k_av: Expr,
    /// w₂ of (50): −k_av α̇ − k_a e.
    pub(super) w_2_of_50: Expr,
    /// The characteristic polynomial of α's loop under (50).
    pub(super) alpha_polynomial: Expr,
    pub(super) alpha_r: Expr,
    pub(super) alpha_m: Expr,
    pub(super) k_r: Expr,
    pub(super) k_v: Expr,
    pub(super) f_ss: Expr,
    /// (α_m² − α_r²)².
    pub(super) gap_squared: Expr,
    /// v_ss − v_d.
    pub(super) speed_error: Expr,
    /// The rate (53) of V_Σ of (51) with v̇_ss = f_ss.
    pub(super) rate_53: Expr,
    /// f_ss(α) = f_ss(α, 0) of the derivation, h = f_ss/sin α, the certificate
    /// of (55) and the limit (56) (see [`SteadyAcceleration`]).
    pub(super) steady: Expr,
    pub(super) per_sine: Expr,
    pub(super) sign_55: bool,
    pub(super) limit: Expr,
    pub(super) rho: Expr,
    /// cos(θ − φ) and sin(θ − φ).
    pub(super) cos_psi: Expr,
    pub(super) sin_psi: Expr,
    /// ρ̇ and φ̇ from x_o = ρ cos φ, y_o = ρ sin φ and the model's kinematics.
    pub(super) rho_rate: Expr,
    pub(super) phi_rate: Expr,
    /// ρ̇ and φ̇ as (60) prints them.
    pub(super) printed_rho_rate: Expr,
    pub(super) printed_phi_rate: Expr,
    pub(super) v_rho: Expr,
    pub(super) v_phi: Expr,
    pub(super) v_theta: Expr,
    pub(super) k_w: Expr,
    /// V̇ along (60), v̇ = f_ss and θ̈ of (43).
    pub(super) rate_66: Expr,
    /// V_ρ cos(θ − φ) + V_φ sin(θ − φ)/ρ.
    pub(super) bracket: Expr,
    /// w₁ of (62) and f_ss of (63).
    pub(super) w_1_of_62: Expr,
    pub(super) f_ss_of_63: Expr,
    pub(super) k_sigma: Expr,
    pub(super) sigma: Expr,
    pub(super) xi: Expr,
    /// σ + cos(θ − φ), V_Σ of (74), and the left side of (72) for it.
    pub(super) denominator: Expr,
    pub(super) potential: Expr,
    pub(super) left_72: Expr,
    /// The steady acceleration (63) demands under (74) at v = 0.
    pub(super) demand: Expr,
    /// h(ξ) of (78) and Ξ_m = 2 k_Σ ρ_m/(σ − 1).
    pub(super) h: Expr,
    pub(super) xi_max: Expr,
}

impl<'a> Context<'a> {
    pub(super) fn new(
        model: &DerivedModel,
        feedback: &'a Feedback,
    ) -> Result<Context<'a>, AlgebraError> {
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
    pub(super) fn shape(&self, x: &Expr) -> Expr {
        shape(&self.sigma, x)
    }
}

/// 3x² + 2σx − 1.
fn shape(sigma: &Expr, x: &Expr) -> Expr {
    &(&(&Expr::int(3) * &x.pow(2)) + &(&(&Expr::int(2) * sigma) * x)) - &Expr::one()
}

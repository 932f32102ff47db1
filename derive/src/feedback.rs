//! The partial feedback linearization's helper expressions that the controllers
//! need, derived from the model (paper model, Sections III–V).
//!
//! - g₁\[5\], g₁\[6\] of (26)–(27): the pitch and speed accelerations per unit v₁
//!   after the feedback (23).
//! - The inverse feedback maps: (w₁, w₂) → (v₁, v₂) of (33)–(34) and
//!   (v₁, v₂) → (τ_r, τ_l) of (23).
//! - f_ss(α, θ̇) of (61): the heading acceleration at constant pitch (α̇ = 0)
//!   and w₂ = 0, from (48).
//!
//! [`prove_linearization`] proves exactly that the composed map makes
//! `θ̈ = w₁` and `α̈ = w₂`, as (43)–(44) claim.

use crate::algebra::{AlgebraError, Expr};
use crate::error::DeriveError;
use crate::matrix::Matrix;
use crate::model::DerivedModel;
use crate::variables::{Var, ALPHA_DOT, B, R, V_1, V_2, W_1, W_2};

/// The helper expressions of the feedback linearization.
#[derive(Clone, Debug)]
pub struct Feedback {
    /// g₁\[5\] of (26), after the feedback (23).
    pub g1_5: Expr,
    /// g₁\[6\] of (27), after the feedback (23).
    pub g1_6: Expr,
    /// v₁ as a function of the state and w₂, from (34).
    pub v1_of_w: Expr,
    /// v₂ as a function of the state and w₁, from (33).
    pub v2_of_w: Expr,
    /// τ_r as a function of α, v₁, v₂, from (23).
    pub tau_r_of_v: Expr,
    /// τ_l as a function of α, v₁, v₂, from (23).
    pub tau_l_of_v: Expr,
    /// τ_r as a function of the state and (w₁, w₂): (33)–(34) then (23).
    pub tau_r_of_w: Expr,
    /// τ_l as a function of the state and (w₁, w₂): (33)–(34) then (23).
    pub tau_l_of_w: Expr,
    /// f_ss(α, θ̇) of (61).
    pub f_ss: Expr,
}

fn var(variable: Var) -> Expr {
    Expr::var(variable)
}

/// Derives the helper expressions from the model.
pub fn derive_feedback(model: &DerivedModel) -> Result<Feedback, DeriveError> {
    let g = &model.input_fields;
    // (23): u₁ + u₂ = D_α v₁ and u₁ − u₂ = G_α v₂ / (R b); the new input fields are
    // (D_α/2)(g₁ + g₂) for v₁ and (G_α/(2 R b))(g₁ − g₂) for v₂.
    let half = Expr::ratio(1, 2)?;
    let rb = &var(R) * &var(B);
    let v1_scale = &half * &model.d_alpha;
    let v2_scale = (&half * &model.g_alpha).checked_div(&rb)?;
    let new_g1: Vec<Expr> = (0..7)
        .map(|i| &v1_scale * &(g.get(i, 0) + g.get(i, 1)))
        .collect();
    let new_g2: Vec<Expr> = (0..7)
        .map(|i| &v2_scale * &(g.get(i, 0) - g.get(i, 1)))
        .collect();
    // (24)–(25): g₁ = (0,0,0,0,g₁[5],g₁[6],0), g₂ = e₇.
    for i in [0, 1, 2, 3, 6] {
        if !new_g1[i].is_zero() {
            return Err(DeriveError::PropertyFails(format!(
                "after (23), g1 has a nonzero entry {}",
                i + 1
            )));
        }
    }
    for (i, entry) in new_g2.iter().enumerate() {
        let expected = if i == 6 { Expr::one() } else { Expr::zero() };
        if !entry.equals(&expected) {
            return Err(DeriveError::PropertyFails(format!(
                "after (23), g2 is not the seventh unit vector (entry {})",
                i + 1
            )));
        }
    }
    let g1_5 = new_g1[4].clone();
    let g1_6 = new_g1[5].clone();

    let f2_1 = model.drift.get(4, 0);
    let f2_2 = model.drift.get(5, 0);
    let f2_3 = model.drift.get(6, 0);
    // (33): w₁ = f₂[3] + v₂; (34): w₂ = f₂[1] + g₁[5] v₁.
    let v2_of_w = &var(W_1) - f2_3;
    let v1_of_w = (&var(W_2) - f2_1).checked_div(&g1_5)?;
    // (23), inverted.
    let sum = &model.d_alpha * &var(V_1);
    let difference = (&model.g_alpha * &var(V_2)).checked_div(&rb)?;
    let tau_r_of_v = &half * &(&sum + &difference);
    let tau_l_of_v = &half * &(&sum - &difference);
    // The same map composed with (33)–(34) by arithmetic (substituting into the
    // canonical form is much slower for the general model).
    let sum_of_w = &model.d_alpha * &v1_of_w;
    let difference_of_w = (&model.g_alpha * &v2_of_w).checked_div(&rb)?;
    let tau_r_of_w = &half * &(&sum_of_w + &difference_of_w);
    let tau_l_of_w = &half * &(&sum_of_w - &difference_of_w);

    // (48) with w₂ = 0 and α̇ = 0: v̇ = (g₁[5] f₂[2] − g₁[6] f₂[1]) / g₁[5].
    let zero = Expr::zero();
    let steady = &(&g1_5 * f2_2) - &(&g1_6 * f2_1);
    let f_ss = steady
        .checked_div(&g1_5)?
        .substitute(&[(ALPHA_DOT, &zero)])?;

    Ok(Feedback {
        g1_5,
        g1_6,
        v1_of_w,
        v2_of_w,
        tau_r_of_v,
        tau_l_of_v,
        tau_r_of_w,
        tau_l_of_w,
        f_ss,
    })
}

/// The residuals `θ̈ − w₁` and `α̈ − w₂` under the torques of the composed
/// inverse feedback map; both are zero exactly when the map linearizes (43)–(44).
pub fn linearization_residuals(
    model: &DerivedModel,
    feedback: &Feedback,
) -> Result<(Expr, Expr), AlgebraError> {
    let torques = Matrix::column(vec![
        feedback.tau_r_of_w.clone(),
        feedback.tau_l_of_w.clone(),
    ]);
    let accelerations = model.input_fields.mul(&torques).add(&model.drift);
    let yaw = accelerations.get(6, 0) - &var(W_1);
    let pitch = accelerations.get(4, 0) - &var(W_2);
    Ok((yaw, pitch))
}

/// Proves exactly that the composed inverse feedback map linearizes (43)–(44).
pub fn prove_linearization(model: &DerivedModel, feedback: &Feedback) -> Result<(), DeriveError> {
    let (yaw, pitch) = linearization_residuals(model, feedback)?;
    if !yaw.is_zero() {
        return Err(DeriveError::PropertyFails(format!(
            "theta'' - w1 = {yaw}, not zero"
        )));
    }
    if !pitch.is_zero() {
        return Err(DeriveError::PropertyFails(format!(
            "alpha'' - w2 = {pitch}, not zero"
        )));
    }
    Ok(())
}

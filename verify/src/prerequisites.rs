//! The exact checks that the generated code relies on beyond the audit's
//! required checks (A S = 0 and the energy balance are `eq8.A_times_S` and
//! `II.energy_balance` of [`crate::section2`]). `cargo xtask regenerate` runs
//! both before it emits anything; if one fails, nothing is written.

use wip_derive::feedback::{prove_linearization, Feedback};
use wip_derive::matrix::Matrix;
use wip_derive::variables::{TAU_L, TAU_R};
use wip_derive::{DerivedModel, Expr};

/// A failed prerequisite: which check, and what it found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CheckFailure {
    /// The check's name.
    pub check: &'static str,
    /// What was found instead.
    pub detail: String,
}

impl std::fmt::Display for CheckFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "check `{}` failed: {}", self.check, self.detail)
    }
}

impl std::error::Error for CheckFailure {}

fn fail(check: &'static str, detail: impl Into<String>) -> CheckFailure {
    CheckFailure {
        check,
        detail: detail.into(),
    }
}

/// Runs every prerequisite exactly; returns the names of the checks that passed.
pub fn verify_for_codegen(
    model: &DerivedModel,
    feedback: &Feedback,
) -> Result<Vec<String>, CheckFailure> {
    let mut passed = Vec::new();
    // (5): the mass matrix is symmetric.
    if !model.mass_matrix.is_symmetric() {
        return Err(fail("eq5.mass_matrix_symmetric", "M(q) is not symmetric"));
    }
    passed.push("eq5.mass_matrix_symmetric: M = M^T".to_string());
    // (11): S^T M S times the accelerations equals S^T E u - S^T (M S' nu + V).
    let accelerations = model.input_fields.select(&[4, 5, 6], &[0, 1]);
    let torques = Matrix::column(vec![Expr::var(TAU_R), Expr::var(TAU_L)]);
    let nu_dot = accelerations
        .mul(&torques)
        .add(&model.drift.select(&[4, 5, 6], &[0]));
    let lhs = model.reduced_mass_matrix.mul(&nu_dot);
    let rhs = model
        .reduced_input_matrix
        .mul(&torques)
        .sub(&model.reduced_velocity_terms);
    if !lhs.equals(&rhs) {
        return Err(fail(
            "eq11.reduced_dynamics",
            "f and g do not solve the reduced dynamics (11)",
        ));
    }
    passed.push("eq11.reduced_dynamics: f2 + g u solves (11)".to_string());
    // (43)–(44): the composed inverse feedback map linearizes θ and α.
    prove_linearization(model, feedback)
        .map_err(|e| fail("eq43_44.linearization", e.to_string()))?;
    passed
        .push("eq43_44.linearization: theta'' = w1, alpha'' = w2 under torques_from_w".to_string());
    // (26): g1[5] is the denominator of v1 = (w2 - f2[1]) / g1[5]; it must not vanish identically.
    if feedback.g1_5.is_zero() {
        return Err(fail("eq26.g1_5_nonzero", "g1[5] is identically zero"));
    }
    passed.push("eq26.g1_5_nonzero: g1[5] is not identically zero".to_string());
    Ok(passed)
}

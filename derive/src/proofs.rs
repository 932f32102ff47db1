//! Exact physical and structural identities of the derived model.
//!
//! Each function returns the residual of an identity as an exact expression (or
//! matrix); the identity holds if and only if the residual is exactly zero in the
//! canonical form of [`crate::algebra`].

use crate::algebra::{AlgebraError, Expr};
use crate::matrix::Matrix;
use crate::model::{DerivedModel, INPUTS, STATE};

/// `A(q) S(q)`, which the no-slip reduction needs to be zero: the columns of S
/// of (8) span the null space of the constraints of (7).
pub fn constraint_times_null_space(model: &DerivedModel) -> Matrix {
    model.constraint_matrix.mul(&model.null_space)
}

/// The time derivative of a function of the state along `ẋ = f(x) + g(x) u`,
/// with u = (τ_r, τ_l) symbolic.
pub fn rate_along_dynamics(model: &DerivedModel, function: &Expr) -> Result<Expr, AlgebraError> {
    let mut rate = Expr::zero();
    for (i, name) in STATE.iter().enumerate() {
        let gradient = function.partial(*name);
        if gradient.is_zero() {
            continue;
        }
        let mut velocity = model.drift.get(i, 0).clone();
        for (j, input) in INPUTS.iter().enumerate() {
            velocity = &velocity + &(model.input_fields.get(i, j) * &Expr::var(*input));
        }
        rate = &rate + &(&gradient * &velocity);
    }
    Ok(rate)
}

/// `dE/dt − P`: the rate of the total energy along the dynamics minus the motors'
/// power `τ_r (φ̇_r − α̇) + τ_l (φ̇_l − α̇)`. Constraint forces of rolling without
/// slip do no work, so this is zero for a correct f and g.
pub fn energy_balance_residual(model: &DerivedModel) -> Result<Expr, AlgebraError> {
    let rate = rate_along_dynamics(model, &model.total_energy_of_state)?;
    Ok(&rate - &model.motor_power_of_state)
}

//! Rigid-body kinematics in the canonical form: rotations about Z and y,
//! time derivatives by the chain rule over the state, angular velocity from
//! Rᵀ Ṙ, and the vector products the derivation needs.

use crate::algebra::Expr;
use crate::error::{require, DeriveError};
use crate::matrix::Matrix;
use crate::variables::{Angle, Var, COORDINATES};

pub(crate) fn var(variable: Var) -> Expr {
    Expr::var(variable)
}

/// The rotation by `angle` about Z.
pub(crate) fn rotation_about_z(angle: Angle) -> Matrix {
    let (c, s) = (Expr::cos(angle), Expr::sin(angle));
    let (zero, one) = (Expr::zero(), Expr::one());
    Matrix::from_rows(vec![
        vec![c.clone(), -&s, zero.clone()],
        vec![s, c, zero.clone()],
        vec![zero.clone(), zero, one],
    ])
}

/// The rotation by `angle` about y.
pub(crate) fn rotation_about_y(angle: Angle) -> Matrix {
    let (c, s) = (Expr::cos(angle), Expr::sin(angle));
    let (zero, one) = (Expr::zero(), Expr::one());
    Matrix::from_rows(vec![
        vec![c.clone(), zero.clone(), s.clone()],
        vec![zero.clone(), one, zero.clone()],
        vec![-&s, zero, c],
    ])
}

/// The total time derivative along a trajectory q(t):
/// `Σ ∂e/∂q_i q̇_i + Σ ∂e/∂q̇_i q̈_i`.
pub fn time_derivative(e: &Expr) -> Expr {
    let mut result = Expr::zero();
    for q in COORDINATES {
        let by_coordinate = e.partial(q.position);
        if !by_coordinate.is_zero() {
            result = &result + &(&by_coordinate * &var(q.rate));
        }
        let by_rate = e.partial(q.rate);
        if !by_rate.is_zero() {
            result = &result + &(&by_rate * &var(q.acceleration));
        }
    }
    result
}

pub(crate) fn time_derivative_matrix(m: &Matrix) -> Matrix {
    m.map(time_derivative)
}

/// The angular velocity of a frame with orientation `rotation`, in that frame:
/// the vector of the skew-symmetric matrix `Rᵀ Ṙ`.
pub(crate) fn angular_velocity_in_frame(rotation: &Matrix) -> Result<Matrix, DeriveError> {
    let w = rotation.transpose().mul(&time_derivative_matrix(rotation));
    require(
        w.add(&w.transpose()).is_zero(),
        "R^T dR/dt is skew-symmetric",
    )?;
    Ok(Matrix::column(vec![
        w.get(2, 1).clone(),
        w.get(0, 2).clone(),
        w.get(1, 0).clone(),
    ]))
}

pub(crate) fn dot(a: &Matrix, b: &Matrix) -> Expr {
    a.transpose().mul(b).get(0, 0).clone()
}

pub(crate) fn cross(a: &Matrix, b: &Matrix) -> Matrix {
    let (a0, a1, a2) = (a.get(0, 0), a.get(1, 0), a.get(2, 0));
    let (b0, b1, b2) = (b.get(0, 0), b.get(1, 0), b.get(2, 0));
    Matrix::column(vec![
        &(a1 * b2) - &(a2 * b1),
        &(a2 * b0) - &(a0 * b2),
        &(a0 * b1) - &(a1 * b0),
    ])
}

pub(crate) fn scale(m: &Matrix, k: &Expr) -> Matrix {
    m.map(|e| e * k)
}

pub(crate) fn unit(i: usize) -> Matrix {
    Matrix::column(
        (0..3)
            .map(|j| if i == j { Expr::one() } else { Expr::zero() })
            .collect(),
    )
}

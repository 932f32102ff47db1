//! Lie tools on the state space: Jacobians, Lie derivatives and Lie brackets of
//! vector fields whose entries are exact expressions.
//!
//! Coordinates are named as in [`crate::model::STATE`]; derivatives with respect
//! to an angle use its sine and cosine (see [`Expr::partial`]).

use crate::algebra::{AlgebraError, Expr};
use crate::matrix::Matrix;

/// The Jacobian `∂field_i/∂x_j` of a column vector field.
pub fn jacobian(field: &Matrix, coordinates: &[&str]) -> Result<Matrix, AlgebraError> {
    let mut out = Matrix::zeros(field.rows(), coordinates.len());
    for i in 0..field.rows() {
        for (j, x) in coordinates.iter().enumerate() {
            out.set(i, j, field.get(i, 0).partial(x)?);
        }
    }
    Ok(out)
}

/// The Lie derivative `L_f h = ∇h · f` of a function along a vector field.
pub fn lie_derivative(
    function: &Expr,
    field: &Matrix,
    coordinates: &[&str],
) -> Result<Expr, AlgebraError> {
    let mut sum = Expr::zero();
    for (j, x) in coordinates.iter().enumerate() {
        let component = field.get(j, 0);
        if component.is_zero() {
            continue;
        }
        sum = &sum + &(&function.partial(x)? * component);
    }
    Ok(sum)
}

/// The Lie bracket `[f, g] = (∂g/∂x) f − (∂f/∂x) g`.
pub fn lie_bracket(f: &Matrix, g: &Matrix, coordinates: &[&str]) -> Result<Matrix, AlgebraError> {
    let mut out = Matrix::zeros(f.rows(), 1);
    for i in 0..f.rows() {
        let along_f = lie_derivative(g.get(i, 0), f, coordinates)?;
        let along_g = lie_derivative(f.get(i, 0), g, coordinates)?;
        out.set(i, 0, &along_f - &along_g);
    }
    Ok(out)
}

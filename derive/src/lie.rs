//! Lie tools on the state space: Jacobians, Lie derivatives and Lie brackets of
//! vector fields whose entries are exact expressions.
//!
//! Coordinates are [`Argument`]s, as in [`crate::variables::STATE`]; derivatives
//! with respect to an angle use its sine and cosine (see [`Expr::partial`]).

use crate::algebra::Expr;
use crate::matrix::Matrix;
use crate::variables::Argument;

/// The Jacobian `∂field_i/∂x_j` of a column vector field.
pub fn jacobian<A: Copy + Into<Argument>>(field: &Matrix, coordinates: &[A]) -> Matrix {
    Matrix::from_fn(field.rows(), coordinates.len(), |i, j| {
        field.get(i, 0).partial(coordinates[j])
    })
}

/// The Lie derivative `L_f h = ∇h · f` of a function along a vector field.
pub fn lie_derivative(function: &Expr, field: &Matrix, coordinates: &[Argument]) -> Expr {
    let mut sum = Expr::zero();
    for (j, x) in coordinates.iter().enumerate() {
        let component = field.get(j, 0);
        if component.is_zero() {
            continue;
        }
        sum = &sum + &(&function.partial(*x) * component);
    }
    sum
}

/// The Lie bracket `[f, g] = (∂g/∂x) f − (∂f/∂x) g`.
pub fn lie_bracket(f: &Matrix, g: &Matrix, coordinates: &[Argument]) -> Matrix {
    let mut out = Matrix::zeros(f.rows(), 1);
    for i in 0..f.rows() {
        let along_f = lie_derivative(g.get(i, 0), f, coordinates);
        let along_g = lie_derivative(f.get(i, 0), g, coordinates);
        out.set(i, 0, &along_f - &along_g);
    }
    out
}

//! `wip-peers`: what a user would build instead of `wip-dynamics`, for the
//! benchmarks to compare against (never a dependency of the runtime crates).
//!
//! - [`sympy`]: f₂, g and f₂ with g jointly, printed by SymPy's `cse` and Rust
//!   printer from the same derived expressions (`peers/sympy/sympy_peer.py`,
//!   output committed), and ẋ generic over dual numbers.
//! - [`jacobians_by_dual_numbers`]: the Jacobians of ẋ by forward-mode
//!   automatic differentiation with num-dual's `jacobian` (one pass with
//!   nine-direction dual vectors) through SymPy's ẋ.
//! - [`ekf::SeparateKernelsEkf`]: the EKF's update as it was before the
//!   composed kernels, the peer of `wip_control::ekf::Ekf`.

pub mod ekf;
pub mod sympy;

use nalgebra::SMatrix;
use nalgebra_ad::SVector as AdVector;
use num_dual::DualSVec64;
use wip_dynamics::{Params, State, Torques};

/// (∂ẋ/∂x, ∂ẋ/∂u) by num-dual's forward-mode `jacobian` of
/// [`sympy::state_derivative_generic`] at (x, u).
#[must_use]
pub fn jacobians_by_dual_numbers(
    p: &Params,
    x: &State,
    u: &Torques,
) -> (SMatrix<f64, 7, 7>, SMatrix<f64, 7, 2>) {
    let point = AdVector::<f64, 9>::from_fn(|i, _| if i < 7 { x[i] } else { u[i - 7] });
    let (_, jacobian) = num_dual::jacobian(
        |z: AdVector<DualSVec64<9>, 9>| {
            let state: [DualSVec64<9>; 7] = core::array::from_fn(|i| z[i]);
            let input = [z[7], z[8]];
            AdVector::<DualSVec64<9>, 7>::from(sympy::state_derivative_generic(p, &state, &input))
        },
        &point,
    );
    (
        SMatrix::<f64, 7, 7>::from_fn(|i, j| jacobian[(i, j)]),
        SMatrix::<f64, 7, 2>::from_fn(|i, j| jacobian[(i, 7 + j)]),
    )
}

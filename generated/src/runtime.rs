//! The fixed part of `wip-dynamics`, written by hand: the error types, the
//! state and input types, and the numerics every model's functions share
//! (the reduced equations' 3×3 solve, the Jacobians' assembly, the sines and
//! cosines with and without std). The emitted functions of `gen/` call it.

use core::fmt;

use nalgebra::{SMatrix, SVector};

use crate::real::Real;
use crate::STATE_NAMES;

/// A value outside its accepted range: a parameter, a motor constant, a gain
/// or a setting, named by its field. Every crate of the runtime and the
/// simulator reports a bad number with this one type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InvalidValue {
    /// The field (or setting) that is invalid.
    pub name: &'static str,
    /// Its value.
    pub value: f64,
    /// The accepted range, in words.
    pub accepted: &'static str,
}
impl fmt::Display for InvalidValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "invalid value `{}` = {:?}: accepted values are {}",
            self.name, self.value, self.accepted
        )
    }
}
impl core::error::Error for InvalidValue {}
/// A parameter outside its accepted range.
pub type ParamError = InvalidValue;
/// The state x = [x_o, y_o, θ, α, α̇, v, θ̇] of (12): position of O (m), yaw θ
/// (rad), pitch α (rad), pitch rate (rad/s), heading speed (m/s), yaw rate (rad/s).
pub type State<T = f64> = SVector<T, 7>;
/// The motor torques u = [τ_r, τ_l], N m.
pub type Torques<T = f64> = SVector<T, 2>;
/// The largest |residual| of a rate that `linearize` accepts as zero, in
/// the row's SI unit (rad/s, rad/s², m/s²), in f64; in f32 it is
/// [`Real::EQUILIBRIUM_TOLERANCE`] of f32.
pub const EQUILIBRIUM_TOLERANCE: f64 = <f64 as Real>::EQUILIBRIUM_TOLERANCE;
/// Why `linearize` refused a state and input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LinearizeError {
    /// An entry of the state or of the input is not finite.
    NonFinite {
        /// The entry's name (`STATE_NAMES`, `tau_r` or `tau_l`).
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The state and input are not an equilibrium.
    NotAnEquilibrium {
        /// The state entry whose time derivative is not zero.
        row: &'static str,
        /// Its time derivative.
        residual: f64,
        /// The tolerance, [`EQUILIBRIUM_TOLERANCE`].
        tolerance: f64,
    },
}
impl fmt::Display for LinearizeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LinearizeError::NonFinite { name, value } => {
                write!(
                    f,
                    "cannot linearize: `{name}` = {value:?}: accepted values are finite"
                )
            }
            LinearizeError::NotAnEquilibrium {
                row,
                residual,
                tolerance,
            } => {
                write!(
                    f,
                    "not an equilibrium: d({row})/dt = {residual}, accepted |d({row})/dt| <= {tolerance} (the position x_o, y_o may move)"
                )
            }
        }
    }
}
impl core::error::Error for LinearizeError {}
pub(crate) fn check_finite<T: Real>(x: &State<T>, u: &Torques<T>) -> Result<(), LinearizeError> {
    for (name, value) in STATE_NAMES.iter().zip(x.iter()) {
        if !value.is_finite() {
            return Err(LinearizeError::NonFinite {
                name,
                value: value.to_f64(),
            });
        }
    }
    for (name, value) in ["tau_r", "tau_l"].iter().zip(u.iter()) {
        if !value.is_finite() {
            return Err(LinearizeError::NonFinite {
                name,
                value: value.to_f64(),
            });
        }
    }
    Ok(())
}
/// Every row of ẋ but the position's is zero within the tolerance.
pub(crate) fn check_equilibrium<T: Real>(rate: &[T; 7]) -> Result<(), LinearizeError> {
    for (row, residual) in STATE_NAMES.iter().zip(rate.iter()).skip(2) {
        let residual = residual.to_f64();
        if residual.is_nan() || residual.abs() > T::EQUILIBRIUM_TOLERANCE {
            return Err(LinearizeError::NotAnEquilibrium {
                row,
                residual,
                tolerance: T::EQUILIBRIUM_TOLERANCE,
            });
        }
    }
    Ok(())
}
/// The reduced equations (11) at a state: M_r ν̇ = B_r τ − h_r.
pub(crate) struct Reduced<T: Real> {
    /// M_r = Sᵀ M S, symmetric positive definite.
    pub(crate) mass: SMatrix<T, 3, 3>,
    /// h_r = Sᵀ(M Ṡ ν + V).
    pub(crate) bias: SVector<T, 3>,
    /// B_r = Sᵀ E.
    pub(crate) input: SMatrix<T, 3, 2>,
}
/// The reduced equations from the `reduced_terms` kernel's outputs.
pub(crate) fn reduced<T: Real>(o: &[T; 18]) -> Reduced<T> {
    Reduced {
        mass: SMatrix::<T, 3, 3>::from_fn(|i, j| o[3 * i + j]),
        bias: SVector::<T, 3>::new(o[9], o[10], o[11]),
        input: SMatrix::<T, 3, 2>::from_fn(|i, j| o[12 + 2 * i + j]),
    }
}
/// M_r⁻¹ by the adjugate (M_r is symmetric positive definite, the kinetic
/// energy's matrix, for parameters that pass `Params::validate`; otherwise
/// the result may be infinite or NaN).
pub(crate) fn inverse<T: Real>(m: &SMatrix<T, 3, 3>) -> SMatrix<T, 3, 3> {
    let cofactor = |i: usize, j: usize| {
        let (r0, r1) = ((i + 1) % 3, (i + 2) % 3);
        let (c0, c1) = ((j + 1) % 3, (j + 2) % 3);
        m[(r0, c0)] * m[(r1, c1)] - m[(r0, c1)] * m[(r1, c0)]
    };
    let determinant =
        m[(0, 0)] * cofactor(0, 0) + m[(0, 1)] * cofactor(0, 1) + m[(0, 2)] * cofactor(0, 2);
    let reciprocal = T::one() / determinant;
    SMatrix::<T, 3, 3>::from_fn(|i, j| cofactor(j, i) * reciprocal)
}
/// M_r⁻¹ rhs (see [`inverse`]).
pub(crate) fn solve<T: Real, const C: usize>(
    m: &SMatrix<T, 3, 3>,
    rhs: &SMatrix<T, 3, C>,
) -> SMatrix<T, 3, C> {
    inverse(m) * rhs
}
/// ν̇ = M_r⁻¹ (B_r τ − h_r), the reduced accelerations [α̈, v̇, θ̈] of (11).
pub(crate) fn reduced_accelerations<T: Real>(r: &Reduced<T>, u: &Torques<T>) -> [T; 3] {
    let acceleration = solve(&r.mass, &(r.input * u - r.bias));
    [acceleration[0], acceleration[1], acceleration[2]]
}
/// ẋ of (13) from the kinematic rows and the reduced equations.
pub(crate) fn rate<T: Real>(kinematics: &[T; 4], r: &Reduced<T>, u: &Torques<T>) -> State<T> {
    let acceleration = solve(&r.mass, &(r.input * u - r.bias));
    stack_rate(kinematics, &acceleration)
}
/// ẋ from its kinematic rows and ν̇.
fn stack_rate<T: Real>(kinematics: &[T; 4], acceleration: &SVector<T, 3>) -> State<T> {
    State::<T>::from_fn(|i, _| {
        if i < 4 {
            kinematics[i]
        } else {
            acceleration[i - 4]
        }
    })
}
/// (∂ẋ/∂x, ∂ẋ/∂u) from the reduced equations and their derivatives:
/// differentiating M_r ν̇ = B_r τ − h_r by x_j gives
/// M_r ∂ν̇/∂x_j = ∂B_r/∂x_j τ − ∂h_r/∂x_j − ∂M_r/∂x_j ν̇, where M_r and B_r
/// depend on α alone; ∂ν̇/∂u = M_r⁻¹ B_r.
pub(crate) fn assemble_jacobians<T: Real>(
    r: &Reduced<T>,
    d: &[T; 36],
    kinematics: &[T; 28],
    u: &Torques<T>,
) -> (SMatrix<T, 7, 7>, SMatrix<T, 7, 2>) {
    let (_, a, b) = jacobians_and_accelerations(r, d, kinematics, u);
    (a, b)
}
/// ẋ with (∂ẋ/∂x, ∂ẋ/∂u), M_r inverted once for all three (see
/// [`assemble_jacobians`]).
pub(crate) fn assemble_rate_and_jacobians<T: Real>(
    r: &Reduced<T>,
    d: &[T; 36],
    kinematics_rows: &[T; 4],
    kinematics: &[T; 28],
    u: &Torques<T>,
) -> (State<T>, SMatrix<T, 7, 7>, SMatrix<T, 7, 2>) {
    let (acceleration, a, b) = jacobians_and_accelerations(r, d, kinematics, u);
    (stack_rate(kinematics_rows, &acceleration), a, b)
}
/// ν̇ and the Jacobians (∂ẋ/∂x, ∂ẋ/∂u), from one inverse of M_r (see
/// [`assemble_jacobians`]).
pub(crate) fn jacobians_and_accelerations<T: Real>(
    r: &Reduced<T>,
    d: &[T; 36],
    kinematics: &[T; 28],
    u: &Torques<T>,
) -> (SVector<T, 3>, SMatrix<T, 7, 7>, SMatrix<T, 7, 2>) {
    let inverse = inverse(&r.mass);
    let acceleration = inverse * (r.input * u - r.bias);
    let mass_by_alpha = SMatrix::<T, 3, 3>::from_fn(|i, j| d[3 * i + j]);
    let bias_by_state = SMatrix::<T, 3, 7>::from_fn(|i, j| d[9 + 7 * i + j]);
    let input_by_alpha = SMatrix::<T, 3, 2>::from_fn(|i, j| d[30 + 2 * i + j]);
    let mut rhs = -bias_by_state;
    let alpha_terms = input_by_alpha * u - mass_by_alpha * acceleration;
    for i in 0..3 {
        rhs[(i, 3)] += alpha_terms[i];
    }
    let lower = inverse * rhs;
    let input = inverse * r.input;
    (
        acceleration,
        SMatrix::<T, 7, 7>::from_fn(|i, j| {
            if i < 4 {
                kinematics[7 * i + j]
            } else {
                lower[(i - 4, j)]
            }
        }),
        SMatrix::<T, 7, 2>::from_fn(|i, j| if i < 4 { T::zero() } else { input[(i - 4, j)] }),
    )
}
/// The cosine: libm's, with and without std (see [`Real::cosine`]).
#[inline]
pub(crate) fn cos<T: Real>(angle: T) -> T {
    angle.cosine()
}
/// libm's `sincos` with and without std: one range reduction for both
/// (std's `sin_cos` makes two calls).
#[inline]
pub(crate) fn sin_cos<T: Real>(angle: T) -> (T, T) {
    angle.sine_cosine()
}

/// 1 − cos α from sin α and cos α without cancellation: sin² α/(1 + cos α)
/// where cos α > 0 (near the upright, where 1 − cos α would lose the digits
/// of a small angle), 1 − cos α elsewhere.
#[inline]
pub(crate) fn versine<T: Real>(sine: T, cosine: T) -> T {
    if cosine > T::zero() {
        sine * sine / (T::one() + cosine)
    } else {
        T::one() - cosine
    }
}

/// Whether the paper model's composed IMU kernel is evaluated in sin α and
/// the versine (`imu_and_jacobians`) rather than in sin α and cos α (its
/// twin `imu_and_jacobians_tilted`): for cos α ≥ 0.9, within 25.8° of the
/// upright. Near the upright the versine cancels the 1 − cos² α of sin² α
/// exactly; tilted further, its powers (1 − versine)ᵏ, expanded, cancel in
/// rounding as cos α does not. Both evaluate the same exact expressions.
/// (`wip accuracy`, 10⁵ states of Table I in f32: the largest normwise error
/// of the IMU's Jacobians 18.7 ε this way, 43.3 ε in the versine alone.) The
/// general model's `imu_derivatives` stays in the versine at every pitch:
/// in cos α beyond 25.8° the Balboa's largest normwise error grew, from
/// 31.1 ε to 32.7 ε.
#[inline]
pub(crate) fn near_upright<T: Real>(cosine: T) -> bool {
    cosine >= T::constant(0.9)
}

/// The pitch at which a centre of mass at (c_x, 0, c_z) in the body frame is
/// straight above the axle, tan α = −c_x/c_z (the general model's upright
/// equilibrium; 0 for the paper model).
#[must_use]
pub fn upright_pitch<T: Real>(c_x: T, c_z: T) -> T {
    (-c_x).arctangent2(c_z)
}

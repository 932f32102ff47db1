//! Discrete-time linear-quadratic regulation: the gain K of u = −K x that
//! minimizes Σ xᵀQx + uᵀRu for x⁺ = A x + B u, from the stabilizing solution X
//! of the discrete algebraic Riccati equation (DARE)
//!
//! X = AᵀXA − AᵀXB (R + BᵀXB)⁻¹ BᵀXA + Q,   K = (R + BᵀXB)⁻¹ BᵀXA,
//!
//! and the zero-order-hold discretization of a continuous (A, B).
//!
//! The DARE is solved by the structured doubling algorithm (SDA; Chu, Fan,
//! Lin and Wang, "Structure-preserving algorithms for periodic discrete-time
//! algebraic Riccati equations", Int. J. Control 77 (2004), and Huang, Li and
//! Lin, "Structure-Preserving Doubling Algorithms for Nonlinear Matrix
//! Equations", SIAM 2018): with A₀ = A, G₀ = B R⁻¹ Bᵀ, H₀ = Q,
//!
//! W = I + G_k H_k,  A_{k+1} = A_k W⁻¹ A_k,  G_{k+1} = G_k + A_k W⁻¹ G_k A_kᵀ,
//! H_{k+1} = H_k + A_kᵀ H_k W⁻¹ A_k,
//!
//! H_k converges quadratically to the stabilizing X when (A, B) is
//! stabilizable and (A, Q^{1/2}) has no unobservable mode on the unit circle
//! (each step doubles the horizon of the underlying Riccati recursion, so 2^k
//! steps of it after k doublings). The loop stops after
//! [`MAX_DOUBLING_STEPS`]; the result is accepted only if the DARE residual is
//! small and A − BK is stable (checked by repeated squaring, without an
//! eigenvalue decomposition). Everything is on the stack: no allocation, no
//! std.

// Elimination and factorization loops index rows and columns together.
#![allow(clippy::needless_range_loop)]

use nalgebra::SMatrix;

/// The most doubling steps of the structured doubling algorithm (the horizon
/// 2^64 is far beyond any convergence the residual check would accept).
pub const MAX_DOUBLING_STEPS: usize = 64;

/// The largest relative DARE residual accepted:
/// ‖X − (AᵀXA − AᵀXB(R + BᵀXB)⁻¹BᵀXA + Q)‖ ≤ this × (‖X‖ + ‖Q‖).
pub const RESIDUAL_TOLERANCE: f64 = 1e-9;

/// Why no gain was computed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LqrError {
    /// An entry of an input matrix is not finite.
    NonFinite {
        /// The matrix (`a`, `b`, `q`, `r` or `dt`).
        matrix: &'static str,
        /// The entry's row.
        row: usize,
        /// The entry's column.
        column: usize,
        /// Its value.
        value: f64,
    },
    /// A matrix that must be symmetric is not.
    NotSymmetric {
        /// The matrix (`q` or `r`).
        matrix: &'static str,
    },
    /// R is not positive definite (its Cholesky factorization meets a pivot ≤ 0).
    InputWeightNotPositiveDefinite {
        /// The first pivot that is not positive.
        pivot: f64,
    },
    /// Q is not positive semidefinite (a pivot of its LDLᵀ factorization is
    /// negative, or a zero pivot has a nonzero column below it).
    StateWeightNotPositiveSemidefinite {
        /// The offending pivot.
        pivot: f64,
    },
    /// A linear system of the iteration is singular.
    Singular {
        /// Which step.
        step: &'static str,
    },
    /// The iteration did not settle within [`MAX_DOUBLING_STEPS`].
    NoConvergence {
        /// The steps taken.
        steps: usize,
        /// The last relative change of X.
        change: f64,
    },
    /// The iteration settled but the result does not solve the DARE or does
    /// not stabilize: (A, B) is not stabilizable, or (A, Q) has an
    /// unobservable mode on the unit circle.
    NotStabilizable {
        /// The relative DARE residual of the result.
        residual: f64,
        /// Whether A − BK was found stable.
        closed_loop_stable: bool,
    },
    /// The sample period is not finite and positive.
    InvalidPeriod {
        /// Its value.
        dt: f64,
    },
}

impl core::fmt::Display for LqrError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            LqrError::NonFinite {
                matrix,
                row,
                column,
                value,
            } => write!(
                f,
                "`{matrix}[{row}][{column}]` = {value:?}: accepted values are finite"
            ),
            LqrError::NotSymmetric { matrix } => write!(f, "`{matrix}` is not symmetric"),
            LqrError::InputWeightNotPositiveDefinite { pivot } => write!(
                f,
                "the input weight R is not positive definite (a Cholesky pivot is {pivot})"
            ),
            LqrError::StateWeightNotPositiveSemidefinite { pivot } => write!(
                f,
                "the state weight Q is not positive semidefinite (an LDL pivot is {pivot})"
            ),
            LqrError::Singular { step } => write!(f, "a singular system in {step}"),
            LqrError::NoConvergence { steps, change } => write!(
                f,
                "the Riccati iteration did not converge in {steps} doubling steps (last relative change {change:e})"
            ),
            LqrError::NotStabilizable {
                residual,
                closed_loop_stable,
            } => write!(
                f,
                "no stabilizing solution: (A, B) is not stabilizable or (A, Q) has an unobservable mode on the unit circle (DARE residual {residual:e}, closed loop stable: {closed_loop_stable})"
            ),
            LqrError::InvalidPeriod { dt } => {
                write!(f, "the period `dt` = {dt:?}: accepted values are finite and > 0")
            }
        }
    }
}

impl core::error::Error for LqrError {}

fn check_finite<const R: usize, const C: usize>(
    matrix: &'static str,
    m: &SMatrix<f64, R, C>,
) -> Result<(), LqrError> {
    for row in 0..R {
        for column in 0..C {
            let value = m[(row, column)];
            if !value.is_finite() {
                return Err(LqrError::NonFinite {
                    matrix,
                    row,
                    column,
                    value,
                });
            }
        }
    }
    Ok(())
}

fn check_symmetric<const N: usize>(
    matrix: &'static str,
    m: &SMatrix<f64, N, N>,
) -> Result<(), LqrError> {
    let scale = m.amax().max(f64::MIN_POSITIVE);
    for i in 0..N {
        for j in 0..i {
            if (m[(i, j)] - m[(j, i)]).abs() > 1e-12 * scale {
                return Err(LqrError::NotSymmetric { matrix });
            }
        }
    }
    Ok(())
}

/// The pivots of the LDLᵀ factorization of a symmetric matrix (no pivoting),
/// or the offending pivot if a zero pivot has a nonzero column below it.
fn ldl_pivots<const N: usize>(m: &SMatrix<f64, N, N>) -> Result<[f64; N], f64> {
    let mut work = *m;
    let mut pivots = [0.0; N];
    let scale = m.amax().max(f64::MIN_POSITIVE);
    for k in 0..N {
        let pivot = work[(k, k)];
        pivots[k] = pivot;
        if pivot.abs() <= 1e-14 * scale {
            // A zero pivot is allowed (semidefinite) only with a zero column below.
            if (k + 1..N).any(|i| work[(i, k)].abs() > 1e-12 * scale) {
                return Err(pivot);
            }
            continue;
        }
        for i in k + 1..N {
            let factor = work[(i, k)] / pivot;
            for j in k..N {
                work[(i, j)] -= factor * work[(k, j)];
            }
        }
    }
    Ok(pivots)
}

/// Solves `m x = rhs` by Gaussian elimination with partial pivoting; `None` if
/// `m` is singular to working precision.
pub fn solve<const N: usize, const C: usize>(
    m: &SMatrix<f64, N, N>,
    rhs: &SMatrix<f64, N, C>,
) -> Option<SMatrix<f64, N, C>> {
    let mut a = *m;
    let mut b = *rhs;
    let scale = m.amax();
    if !(scale > 0.0) {
        return None;
    }
    for k in 0..N {
        let mut pivot_row = k;
        for i in k + 1..N {
            if a[(i, k)].abs() > a[(pivot_row, k)].abs() {
                pivot_row = i;
            }
        }
        if !(a[(pivot_row, k)].abs() > 1e-15 * scale) {
            return None;
        }
        a.swap_rows(k, pivot_row);
        b.swap_rows(k, pivot_row);
        for i in k + 1..N {
            let factor = a[(i, k)] / a[(k, k)];
            for j in k..N {
                a[(i, j)] -= factor * a[(k, j)];
            }
            for j in 0..C {
                b[(i, j)] -= factor * b[(k, j)];
            }
        }
    }
    for k in (0..N).rev() {
        for j in 0..C {
            let mut sum = b[(k, j)];
            for i in k + 1..N {
                sum -= a[(k, i)] * b[(i, j)];
            }
            b[(k, j)] = sum / a[(k, k)];
        }
    }
    Some(b)
}

/// Whether every eigenvalue of `m` lies strictly inside the unit circle:
/// ‖m^(2^k)‖ falls below 1e-8 within 40 squarings (a spectral radius ρ < 1
/// gives ‖m^n‖ ≈ ρⁿ); a growing or stagnant norm means not.
fn is_schur_stable<const N: usize>(m: &SMatrix<f64, N, N>) -> bool {
    let mut power = *m;
    for _ in 0..40 {
        let norm = power.amax();
        if !norm.is_finite() || norm > 1e150 {
            return false;
        }
        if norm < 1e-8 {
            return true;
        }
        power = power * power;
    }
    false
}

/// The DARE's right-hand side minus X, relative to ‖X‖ + ‖Q‖, with the gain
/// K = (R + BᵀXB)⁻¹BᵀXA already solved: AᵀXA − AᵀXB K + Q − X.
fn dare_residual<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    x: &SMatrix<f64, N, N>,
    gain: &SMatrix<f64, M, N>,
) -> f64 {
    let right = a.transpose() * x * a - a.transpose() * x * b * gain + q;
    (right - x).amax() / (x.amax() + q.amax()).max(f64::MIN_POSITIVE)
}

/// The LQR gain K (u = −K x) of x⁺ = A x + B u with the cost Σ xᵀQx + uᵀRu,
/// from the stabilizing solution of the DARE by structured doubling (at most
/// [`MAX_DOUBLING_STEPS`] steps, each a few N×N products and one N×N solve).
///
/// Errors, never panics: non-finite entries, Q or R not symmetric, R not
/// positive definite, Q not positive semidefinite, no convergence, or a result
/// that does not solve the DARE to [`RESIDUAL_TOLERANCE`] or does not make
/// A − BK stable (not stabilizable).
pub fn discrete_lqr<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
) -> Result<SMatrix<f64, M, N>, LqrError> {
    discrete_lqr_within(a, b, q, r, MAX_DOUBLING_STEPS)
}

/// [`discrete_lqr`] with at most `max_steps` doubling steps (at most
/// [`MAX_DOUBLING_STEPS`]); fewer steps than convergence needs is
/// [`LqrError::NoConvergence`].
pub fn discrete_lqr_within<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
    max_steps: usize,
) -> Result<SMatrix<f64, M, N>, LqrError> {
    let max_steps = max_steps.min(MAX_DOUBLING_STEPS);
    check_finite("a", a)?;
    check_finite("b", b)?;
    check_finite("q", q)?;
    check_finite("r", r)?;
    check_symmetric("q", q)?;
    check_symmetric("r", r)?;
    let r_pivots =
        ldl_pivots(r).map_err(|pivot| LqrError::InputWeightNotPositiveDefinite { pivot })?;
    if let Some(pivot) = r_pivots.iter().find(|p| !(**p > 0.0)) {
        return Err(LqrError::InputWeightNotPositiveDefinite { pivot: *pivot });
    }
    let q_pivots =
        ldl_pivots(q).map_err(|pivot| LqrError::StateWeightNotPositiveSemidefinite { pivot })?;
    let q_scale = q.amax().max(f64::MIN_POSITIVE);
    if let Some(pivot) = q_pivots.iter().find(|p| **p < -1e-14 * q_scale) {
        return Err(LqrError::StateWeightNotPositiveSemidefinite { pivot: *pivot });
    }

    let identity = SMatrix::<f64, N, N>::identity();
    let r_inverse_bt = solve(r, &b.transpose()).ok_or(LqrError::Singular { step: "R^-1 B^T" })?;
    let mut a_k = *a;
    let mut g_k = b * r_inverse_bt;
    let mut h_k = *q;
    let mut change = f64::INFINITY;
    let mut converged = false;
    for _ in 0..max_steps {
        let w = identity + g_k * h_k;
        // W⁻¹ A_k and W⁻¹ G_k in one solve each.
        let w_inverse_a = solve(&w, &a_k).ok_or(LqrError::Singular {
            step: "the doubling step (I + G H)",
        })?;
        let w_inverse_g = solve(&w, &g_k).ok_or(LqrError::Singular {
            step: "the doubling step (I + G H)",
        })?;
        let a_next = a_k * w_inverse_a;
        let g_next = g_k + a_k * w_inverse_g * a_k.transpose();
        let h_next = h_k + a_k.transpose() * h_k * w_inverse_a;
        // Keep G and H symmetric against rounding.
        let g_next = (g_next + g_next.transpose()) * 0.5;
        let h_next = (h_next + h_next.transpose()) * 0.5;
        if !h_next.iter().all(|v| v.is_finite()) {
            // The finite-horizon cost grows without bound: an unstable mode
            // that the input cannot reach and the cost sees.
            return Err(LqrError::NotStabilizable {
                residual: f64::INFINITY,
                closed_loop_stable: false,
            });
        }
        change = (h_next - h_k).amax() / h_next.amax().max(f64::MIN_POSITIVE);
        a_k = a_next;
        g_k = g_next;
        h_k = h_next;
        if change <= 1e-14 {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(LqrError::NoConvergence {
            steps: max_steps,
            change,
        });
    }
    let x = h_k;
    let btx = b.transpose() * x;
    let gain = solve(&(r + btx * b), &(btx * a)).ok_or(LqrError::Singular {
        step: "the gain (R + B^T X B)",
    })?;
    let residual = dare_residual(a, b, q, &x, &gain);
    let closed_loop_stable = is_schur_stable(&(a - b * gain));
    if !(residual <= RESIDUAL_TOLERANCE) || !closed_loop_stable {
        return Err(LqrError::NotStabilizable {
            residual,
            closed_loop_stable,
        });
    }
    Ok(gain)
}

/// The zero-order-hold discretization (Φ, Γ) of ẋ = A x + B u over a period
/// dt: Φ = e^{A dt}, Γ = ∫₀^dt e^{A s} ds B.
///
/// By scaling and squaring: the period is halved until ‖A h‖∞ ≤ 1/2 (at most
/// 64 halvings), Φ(h) and Ψ(h) = Σ (A h)^k / (k+1)! come from 20 Taylor terms
/// (error below 1e-25 relative at ‖A h‖ ≤ 1/2), and each doubling uses
/// Φ(2h) = Φ(h)², Γ(2h) = (I + Φ(h)) Γ(h).
pub fn discretize<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    dt: f64,
) -> Result<(SMatrix<f64, N, N>, SMatrix<f64, N, M>), LqrError> {
    check_finite("a", a)?;
    check_finite("b", b)?;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(LqrError::InvalidPeriod { dt });
    }
    // ‖A‖∞, the largest absolute row sum.
    let norm = (0..N)
        .map(|i| (0..N).map(|j| a[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut halvings = 0;
    let mut h = dt;
    while norm * h > 0.5 && halvings < 64 {
        h *= 0.5;
        halvings += 1;
    }
    if norm * h > 0.5 {
        return Err(LqrError::InvalidPeriod { dt });
    }
    let ah = a * h;
    let identity = SMatrix::<f64, N, N>::identity();
    // Ψ = Σ_{k=0}^{19} (A h)^k / (k+1)!, by Horner: Ψ = I + Ah/2 (I + Ah/3 (…)).
    let mut psi = identity;
    for k in (1..20).rev() {
        psi = identity + ah * psi * (1.0 / (k as f64 + 1.0));
    }
    let mut phi = identity + ah * psi;
    let mut gamma = psi * b * h;
    for _ in 0..halvings {
        gamma = (identity + phi) * gamma;
        phi = phi * phi;
    }
    Ok((phi, gamma))
}

//! Weighted least squares on the emitted regressor, in the base parameters
//! of the known set, with standard errors and physical consistency by
//! constraint.
//!
//! - The rows ([`data`]): the equations in momentum form,
//!   d/dt (P(α, ν) π) + Q(α, ν) π = Sᵀ E u, both sides through the same
//!   zero-phase low-pass filter F. Since F commutes with d/dt, a cell's row
//!   is the filtered momentum's difference over the cell plus the filtered
//!   rest's mean, and its input side the filtered held command: exact for
//!   any motion inside the cell, the back-EMF's fast settling of a voltage
//!   drive included, with no acceleration estimated. The viscous column's
//!   cell mean is the encoders' angle differenced.
//! - The noise's bias: noise in the columns (the accelerometer's above
//!   all, integrated into the speed) biases least squares toward zero. The
//!   normal equations of copies of the logs with as much noise again hold
//!   that bias twice; 2 N₀ − N₁ holds none to first order
//!   (simulation–extrapolation).
//! - The base parameters: the unidentifiable directions are the exact null
//!   space of `wip_dynamics::regressor::null_space` restricted to the
//!   unknown columns (the combinations that vanish on the known ones); each
//!   removes one dependent column, the latest in the columns' order, whose
//!   parameter then enters the base parameters it depends on.
//! - A base parameter the logs do not excite (its scaled column within 10⁻⁷
//!   of the others' span) is named and held at its stated default.
//! - Weights: each equation (pitch, speed, yaw) by the inverse variance of
//!   its residual, in two passes; the covariance is the sandwich A⁻¹ S A⁻¹
//!   with S from batch means over blocks of twice the residuals' longest
//!   integrated autocorrelation time (the filter makes the residuals
//!   correlated over many samples, and ignoring it would make the intervals
//!   far too narrow).
//! - Consistency: the estimate minimizes the weighted squares subject to
//!   positive inertias (I_yy ≥ 0 and the body's other moments), the
//!   triangle inequalities, 0 ≤ I_wa ≤ m_w r², J_r ≥ 0 and non-negative
//!   friction, by a sequential quadratic program with an active set: not by
//!   clipping after the fact.

// The three equations index several per-equation arrays in step.
#![allow(clippy::needless_range_loop)]

use nalgebra::{DMatrix, DVector};
use wip_dynamics::general::Params;
use wip_dynamics::regressor::{
    column, momentum_regressor, null_space, regressor, PARAMETERS, PARAMETER_COUNT,
};
use wip_dynamics::State;

use super::reconstruct::Motion;
use super::IdentifyError;

/// One equation's rows.
pub const EQUATIONS: [&str; 3] = ["pitch", "speed", "yaw"];

/// The structure of the regression: which standard parameters are known,
/// which are base, which depend on them.
#[derive(Clone, Debug)]
pub struct Structure {
    /// The known standard parameters' values (NaN where unknown).
    pub known: [f64; PARAMETER_COUNT],
    /// The base columns, in the columns' order.
    pub base: Vec<usize>,
    /// Each dependent column with its coefficients on the base columns:
    /// Y_d = Σ β_b Y_b, so that the base parameter b identifies
    /// π_b + Σ_d β_b π_d.
    pub dependent: Vec<(usize, Vec<f64>)>,
}

/// The base parameters of the unknown columns, from the exact null space.
pub fn structure(params: &Params, known: [f64; PARAMETER_COUNT]) -> Structure {
    let exact = null_space(params);
    let known_columns: Vec<usize> = (0..PARAMETER_COUNT)
        .filter(|j| known[*j].is_finite())
        .collect();
    // The combinations c of the null space's rows with c N_K = 0.
    let rows = exact.nrows();
    let n_k = DMatrix::from_fn(rows, known_columns.len(), |i, j| {
        exact[(i, known_columns[j])]
    });
    let combinations: Vec<DVector<f64>> = if known_columns.is_empty() {
        (0..rows)
            .map(|i| DVector::from_fn(rows, |k, _| f64::from(u8::from(k == i))))
            .collect()
    } else {
        let svd = (n_k.clone() * n_k.transpose()).symmetric_eigen();
        (0..rows)
            .filter(|&k| svd.eigenvalues[k].abs() < 1e-12 * (1.0 + svd.eigenvalues.amax()))
            .map(|k| svd.eigenvectors.column(k).into_owned())
            .collect()
    };
    let mut vectors: Vec<Vec<f64>> = combinations
        .iter()
        .map(|c| {
            (0..PARAMETER_COUNT)
                .map(|j| (0..rows).map(|i| c[i] * exact[(i, j)]).sum())
                .collect()
        })
        .collect();
    // Eliminate: each vector's pivot is its latest unknown column not yet a pivot.
    let mut pivots = Vec::new();
    for i in 0..vectors.len() {
        let scale = vectors[i].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let Some(d) = (0..PARAMETER_COUNT).rev().find(|&j| {
            !known[j].is_finite() && !pivots.contains(&j) && vectors[i][j].abs() > 1e-9 * scale
        }) else {
            continue;
        };
        let pivot = vectors[i][d];
        let normalized: Vec<f64> = vectors[i].iter().map(|v| v / pivot).collect();
        vectors[i] = normalized.clone();
        for (k, other) in vectors.iter_mut().enumerate() {
            if k != i {
                let factor = other[d];
                for (o, n) in other.iter_mut().zip(&normalized) {
                    *o -= factor * n;
                }
            }
        }
        pivots.push(d);
    }
    let base: Vec<usize> = (0..PARAMETER_COUNT)
        .filter(|j| !known[*j].is_finite() && !pivots.contains(j))
        .collect();
    let dependent = pivots
        .iter()
        .zip(&vectors)
        .map(|(d, n)| (*d, base.iter().map(|b| -n[*b]).collect()))
        .collect();
    Structure {
        known,
        base,
        dependent,
    }
}

impl Structure {
    /// The standard parameters of base values `values`: known ones as
    /// known, each dependent one at `defaults`, each base one its value less
    /// the dependents' share.
    #[must_use]
    pub fn standard(
        &self,
        values: &[f64],
        defaults: &[f64; PARAMETER_COUNT],
    ) -> [f64; PARAMETER_COUNT] {
        let mut full = self.known;
        for (k, b) in self.base.iter().enumerate() {
            full[*b] = values[k];
        }
        for (d, beta) in &self.dependent {
            full[*d] = defaults[*d];
            for (k, b) in self.base.iter().enumerate() {
                full[*b] -= beta[k] * defaults[*d];
            }
        }
        full
    }
}

/// The regression's data: three rows per usable sample.
#[derive(Clone, Debug)]
pub struct Data {
    /// The full regressor rows, per equation, 13 columns each.
    pub rows: [Vec<[f64; PARAMETER_COUNT]>; 3],
    /// The input side per equation (Sᵀ E u, times the gain where it is known).
    pub input: [Vec<f64>; 3],
    /// The sample's time and its log, per row.
    pub at: Vec<(usize, f64)>,
    /// The same rows from copies of the logs with as much noise again
    /// (`noise::perturbed`), for the compensation of the noise's bias; empty
    /// for none.
    pub noisier: Vec<Data>,
}

/// The rows of the regression in momentum form, from the logs' motions at
/// their grid's points: the equations Y(x, ν̇) π = Sᵀ E u are
/// d/dt (P(α, ν) π) + Q(α, ν) π = Sᵀ E u, with P = M(α) ν the generalized
/// momentum's columns and Q = Y(x, 0) − α̇ ∂P/∂α the rest; both sides pass
/// through the same low-pass filter F, and d/dt F(P) needs no
/// acceleration: F commutes with d/dt. The command, held over each cell,
/// filtered on the grid acts at the cell's middle, where the state side is
/// taken (the filtered momentum's difference over the cell, the filtered
/// rest's mean).
pub fn data(
    params: &Params,
    motions: &[Motion],
    gain: f64,
    estimate: Option<&[f64; PARAMETER_COUNT]>,
) -> Data {
    let mut data = Data {
        rows: [Vec::new(), Vec::new(), Vec::new()],
        input: [Vec::new(), Vec::new(), Vec::new()],
        at: Vec::new(),
        noisier: Vec::new(),
    };
    for (log, motion) in motions.iter().enumerate() {
        let points = &motion.points;
        let count = points.pitch.len();
        // The accelerometer's jumps at the commands' changes, from the model
        // at the estimate: Δf = A M(α)⁻¹ B Δu.
        let speed = match estimate {
            None => points.speed.clone(),
            Some(pi) => {
                let pi = nalgebra::SVector::<f64, PARAMETER_COUNT>::from_column_slice(pi);
                let jumps: Vec<[f64; 2]> = (0..count)
                    .map(|k| {
                        if k == 0 {
                            return [0.0; 2];
                        }
                        let alpha = points.pitch[k];
                        let mut mass = nalgebra::Matrix3::<f64>::zeros();
                        let mut input_matrix = nalgebra::Matrix3x2::<f64>::zeros();
                        for j in 0..3 {
                            let mut unit = [0.0; 3];
                            unit[j] = 1.0;
                            let (p, _, b) = momentum_columns(params, alpha, &unit, &[0.0; 2]);
                            mass.set_column(j, &(p * pi));
                            input_matrix = b;
                        }
                        let du = nalgebra::Vector2::new(
                            points.command[k][0] - points.command[k - 1][0],
                            points.command[k][1] - points.command[k - 1][1],
                        ) * gain;
                        let Some(inverse) = mass.try_inverse() else {
                            return [0.0; 2];
                        };
                        let nu_dot = inverse * (input_matrix * du);
                        let a = &points.strapdown.gain[k];
                        [0, 1].map(|axis| (0..3).map(|j| a[axis][j] * nu_dot[j]).sum())
                    })
                    .collect();
                points.strapdown.speed(Some(&jumps))
            }
        };
        let mut momentum = vec![vec![0.0; count]; 3 * PARAMETER_COUNT];
        let mut rest = vec![vec![0.0; count]; 3 * PARAMETER_COUNT];
        let smoother = &points.smoother;
        // The viscous friction's column is linear in the wheels' relative
        // rates, C ω: its mean over a cell is C Δφ/T, the encoders' angles
        // differenced, with no speed reconstructed.
        let viscous_of = |omega: [f64; 2]| {
            let nu = [
                0.0,
                0.5 * params.r * (omega[0] + omega[1]),
                0.5 * params.r * (omega[0] - omega[1]) / params.b,
            ];
            momentum_columns(params, 0.0, &nu, &[0.0; 2])
                .1
                .column(column::VISCOUS)
                .into_owned()
        };
        let (right, left) = (viscous_of([1.0, 0.0]), viscous_of([0.0, 1.0]));
        let angles: Vec<Vec<f64>> = (0..2)
            .map(|side| {
                smoother.apply(
                    &points
                        .wheel_angles
                        .iter()
                        .map(|a| a[side])
                        .collect::<Vec<_>>(),
                )
            })
            .collect();
        let mut input = vec![vec![0.0; count]; 3];
        for k in 0..count {
            let nu = [points.pitch_rate[k], speed[k], points.yaw_rate[k]];
            let relative = |side: f64| (nu[1] + side * params.b * nu[2]) / params.r - nu[0];
            let signs = [relative(1.0), relative(-1.0)].map(|w| (w / points.coulomb_rate).tanh());
            let (p, q, input_matrix) = momentum_columns(params, points.pitch[k], &nu, &signs);
            let u = nalgebra::Vector2::new(points.command[k][0], points.command[k][1]) * gain;
            let e = input_matrix * u;
            for i in 0..3 {
                for j in 0..PARAMETER_COUNT {
                    momentum[i * PARAMETER_COUNT + j][k] = p[(i, j)];
                    rest[i * PARAMETER_COUNT + j][k] = q[(i, j)];
                }
                input[i][k] = e[i];
            }
        }
        // A column that is zero throughout (most are, in some equation)
        // stays zero filtered.
        let filtered = |x: &Vec<f64>| {
            if x.iter().all(|v| *v == 0.0) {
                x.clone()
            } else {
                smoother.apply(x)
            }
        };
        let momentum: Vec<Vec<f64>> = momentum.iter().map(filtered).collect();
        let rest: Vec<Vec<f64>> = rest.iter().map(filtered).collect();
        let input: Vec<Vec<f64>> = input.iter().map(|x| smoother.apply(x)).collect();
        for k in 0..motion.time.len() {
            if !motion.usable[k] || k + 1 >= count {
                continue;
            }
            for i in 0..3 {
                let mut row = [0.0; PARAMETER_COUNT];
                for (j, entry) in row.iter_mut().enumerate() {
                    let c = i * PARAMETER_COUNT + j;
                    *entry = (momentum[c][k + 1] - momentum[c][k]) / motion.period
                        + 0.5 * (rest[c][k] + rest[c][k + 1]);
                }
                let rate = |side: usize| (angles[side][k + 1] - angles[side][k]) / motion.period;
                row[column::VISCOUS] = right[i] * rate(0) + left[i] * rate(1);
                data.rows[i].push(row);
                data.input[i].push(input[i][k]);
            }
            data.at.push((log, motion.time[k]));
        }
    }
    data
}

/// The momentum form's columns at pitch α and speeds ν = (α̇, v, θ̇)
/// (`wip_dynamics::regressor::momentum_regressor`: P = M(α) ν and
/// Q = Y(x, 0) − α̇ dP/dα, with Y(x, ν̇) = d/dt P + Q along any motion), and
/// the input matrix Sᵀ E.
pub fn momentum_columns(
    params: &Params,
    pitch: f64,
    nu: &[f64; 3],
    signs: &[f64; 2],
) -> (
    nalgebra::SMatrix<f64, 3, PARAMETER_COUNT>,
    nalgebra::SMatrix<f64, 3, PARAMETER_COUNT>,
    nalgebra::Matrix3x2<f64>,
) {
    let x = State::from_column_slice(&[0.0, 0.0, 0.0, pitch, nu[0], nu[1], nu[2]]);
    let rows = momentum_regressor(params, &x, signs);
    let input = regressor(params, &x, &[0.0; 3], signs).input;
    (rows.momentum, rows.rest, input)
}

/// The result of the regression.
#[derive(Clone, Debug)]
pub struct Fit {
    /// The structure it was solved in (base columns, dependencies, known).
    pub structure: Structure,
    /// The base parameters' values, in `structure.base`'s order.
    pub values: Vec<f64>,
    /// Their covariance.
    pub covariance: DMatrix<f64>,
    /// The base parameters the logs did not excite, held at their defaults.
    pub not_excited: Vec<usize>,
    /// The unconstrained estimate (equal to `values` when no constraint is active).
    pub unconstrained: Vec<f64>,
    /// The constraints active at the estimate, in words.
    pub active_constraints: Vec<String>,
    /// Per equation: the residual's RMS, the input side's RMS, the
    /// integrated autocorrelation time (samples).
    pub per_equation: [(f64, f64, f64); 3],
}

impl Fit {
    /// The predicted input side Y π of an equation at a row of `data`.
    #[must_use]
    pub fn predicted(&self, data: &Data, equation: usize, row: usize) -> f64 {
        let columns = &data.rows[equation][row];
        let known: f64 = self
            .structure
            .known
            .iter()
            .zip(columns)
            .filter(|(k, _)| k.is_finite())
            .map(|(k, c)| k * c)
            .sum();
        known
            + self
                .structure
                .base
                .iter()
                .zip(&self.values)
                .map(|(b, v)| columns[*b] * v)
                .sum::<f64>()
    }

    /// The standard parameters of base values `values` ([`Structure::standard`]).
    #[must_use]
    pub fn standard(
        &self,
        values: &[f64],
        defaults: &[f64; PARAMETER_COUNT],
    ) -> [f64; PARAMETER_COUNT] {
        self.structure.standard(values, defaults)
    }
}

/// The base columns that are not held, in order.
fn free_columns(structure: &Structure, held: &[(usize, f64)]) -> Vec<usize> {
    structure
        .base
        .iter()
        .copied()
        .filter(|b| !held.iter().any(|(h, _)| h == b))
        .collect()
}

/// The weighted normal equations of `data` on the base columns, the known
/// and not-excited columns moved to the right side.
fn normal_equations(
    data: &Data,
    structure: &Structure,
    held: &[(usize, f64)],
    weights: &[f64; 3],
) -> (DMatrix<f64>, DVector<f64>) {
    let (normal, right) = plain_normal_equations(data, structure, held, weights);
    if data.noisier.is_empty() {
        return (normal, right);
    }
    // Simulation–extrapolation: the noisier copies' normal equations, N₁,
    // hold the noise's share twice; 2 N₀ − N₁ none (to first order in the
    // noise's variance), where it stays positive definite.
    let copies = data.noisier.len() as f64;
    let mut noisier_normal = DMatrix::<f64>::zeros(normal.nrows(), normal.ncols());
    let mut noisier_right = DVector::<f64>::zeros(right.len());
    for copy in &data.noisier {
        let (n, r) = plain_normal_equations(copy, structure, held, weights);
        noisier_normal += n / copies;
        noisier_right += r / copies;
    }
    let compensated = &normal * 2.0 - noisier_normal;
    if compensated.clone().cholesky().is_some() {
        (compensated, &right * 2.0 - noisier_right)
    } else {
        (normal, right)
    }
}

fn plain_normal_equations(
    data: &Data,
    structure: &Structure,
    held: &[(usize, f64)],
    weights: &[f64; 3],
) -> (DMatrix<f64>, DVector<f64>) {
    let columns = free_columns(structure, held);
    let n = columns.len();
    let mut normal = DMatrix::<f64>::zeros(n, n);
    let mut right = DVector::<f64>::zeros(n);
    let mut y = vec![0.0; n];
    for e in 0..3 {
        let w = weights[e];
        for (row, input) in data.rows[e].iter().zip(&data.input[e]) {
            let mut target = *input;
            for (j, value) in structure.known.iter().enumerate() {
                if value.is_finite() {
                    target -= row[j] * value;
                }
            }
            // A dependent column's share lives in its base columns (its own
            // value is zero in the base parameters' coordinates).
            for (h, value) in held {
                target -= row[*h] * value;
            }
            for (k, c) in columns.iter().enumerate() {
                y[k] = row[*c];
            }
            for a in 0..n {
                right[a] += w * y[a] * target;
                for b in a..n {
                    normal[(a, b)] += w * y[a] * y[b];
                }
            }
        }
    }
    for a in 0..n {
        for b in 0..a {
            normal[(a, b)] = normal[(b, a)];
        }
    }
    (normal, right)
}

/// The residuals per equation at base values `values` (all base columns).
fn residuals(data: &Data, structure: &Structure, values: &[f64]) -> [Vec<f64>; 3] {
    let mut out = [Vec::new(), Vec::new(), Vec::new()];
    for e in 0..3 {
        out[e] = data.rows[e]
            .iter()
            .zip(&data.input[e])
            .map(|(row, input)| {
                let mut predicted = 0.0;
                for (j, value) in structure.known.iter().enumerate() {
                    if value.is_finite() {
                        predicted += row[j] * value;
                    }
                }
                for (k, b) in structure.base.iter().enumerate() {
                    predicted += row[*b] * values[k];
                }
                input - predicted
            })
            .collect();
    }
    out
}

/// The integrated autocorrelation time of a residual series, in samples:
/// 1 + 2 Σ ρ(lag), summed while ρ stays above 0.05 (at most 200 lags).
fn correlation_time(residual: &[f64], breaks: &[usize]) -> f64 {
    let n = residual.len();
    if n < 10 {
        return 1.0;
    }
    let mean = residual.iter().sum::<f64>() / n as f64;
    let variance = residual.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / n as f64;
    if variance == 0.0 {
        return 1.0;
    }
    let mut tau = 1.0;
    for lag in 1..200.min(n / 4) {
        let mut sum = 0.0;
        let mut count = 0;
        for k in lag..n {
            // Lags across two logs' boundary are not a correlation.
            if breaks.iter().any(|b| *b > k - lag && *b <= k) {
                continue;
            }
            sum += (residual[k] - mean) * (residual[k - lag] - mean);
            count += 1;
        }
        let rho = sum / (count.max(1) as f64 * variance);
        if rho < 0.05 {
            break;
        }
        tau += 2.0 * rho;
    }
    tau
}

/// A function of the base values.
pub type ConstraintFunction = Box<dyn Fn(&[f64]) -> f64>;

/// A constraint g(π_B) ≥ 0 on the base values, with its name.
pub struct Constraint {
    /// What it says, in words.
    pub name: String,
    /// Its value at base values.
    pub value: ConstraintFunction,
}

/// Solves the regression: unconstrained weighted least squares, then the
/// consistent estimate if a constraint is violated.
pub fn solve(
    data: &Data,
    structure: Structure,
    defaults: &[f64; PARAMETER_COUNT],
    constraints: &dyn Fn(&Structure) -> Vec<Constraint>,
) -> Result<Fit, IdentifyError> {
    let count = data.at.len();
    if count < 10 {
        return Err(IdentifyError::Input(format!(
            "{count} usable samples; the regression needs at least 10"
        )));
    }
    let breaks: Vec<usize> = (1..count)
        .filter(|&k| data.at[k].0 != data.at[k - 1].0)
        .collect();
    let rms = |x: &[f64]| (x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64).sqrt();
    let mut weights = [0.0; 3];
    for e in 0..3 {
        let scale = rms(&data.input[e]);
        weights[e] = if scale > 0.0 {
            1.0 / (scale * scale)
        } else {
            1.0
        };
    }
    // Not-excited columns: scaled to unit norm, a column within 10⁻⁷ of the
    // others' span is held at its default, one at a time.
    let mut held: Vec<(usize, f64)> = Vec::new();
    let base_default = |b: usize| {
        let mut value = defaults[b];
        for (d, beta) in &structure.dependent {
            if let Some(k) = structure.base.iter().position(|x| *x == b) {
                value += beta[k] * defaults[*d];
            }
        }
        value
    };
    let mut tau = [1.0; 3];
    let mut per_equation = [(0.0, 0.0, 1.0); 3];
    let solution =
        {
            let mut pass_weights = weights;
            let mut values;
            let mut covariance;
            let mut pass = 0;
            loop {
                let (normal, right) = normal_equations(data, &structure, &held, &pass_weights);
                let n = normal.nrows();
                let scale = DVector::from_fn(n, |i, _| normal[(i, i)].sqrt().max(1e-300));
                let scaled = DMatrix::from_fn(n, n, |i, j| normal[(i, j)] / (scale[i] * scale[j]));
                let eigen = scaled.clone().symmetric_eigen();
                let (smallest, index) = eigen.eigenvalues.iter().enumerate().fold(
                    (f64::INFINITY, 0),
                    |(m, at), (i, v)| if *v < m { (*v, i) } else { (m, at) },
                );
                if n > 0 && smallest < 1e-14 * eigen.eigenvalues.amax() {
                    // The weakest direction's largest component is held.
                    let vector = eigen.eigenvectors.column(index);
                    let columns = free_columns(&structure, &held);
                    // Of the parameters that make up the direction (a component
                    // within a third of the largest), the latest in the columns'
                    // order is held: the least physical of them (J_r before I_wa).
                    let largest = vector.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                    let worst = (0..vector.len())
                        .rev()
                        .find(|i| vector[*i].abs() >= largest / 3.0)
                        .unwrap_or(0);
                    let parameter = columns[worst];
                    held.push((parameter, base_default(parameter)));
                    pass = 0;
                    pass_weights = weights;
                    continue;
                }
                let inverse = scaled
                    .try_inverse()
                    .ok_or_else(|| IdentifyError::Input("the regression is singular".into()))?;
                let unscaled =
                    DMatrix::from_fn(n, n, |i, j| inverse[(i, j)] / (scale[i] * scale[j]));
                let solved = &unscaled * right;
                // Back to every base column (the held ones at their defaults).
                values = Vec::new();
                let mut k = 0;
                for b in &structure.base {
                    if let Some((_, v)) = held.iter().find(|(h, _)| h == b) {
                        values.push(*v);
                    } else {
                        values.push(solved[k]);
                        k += 1;
                    }
                }
                let residual = residuals(data, &structure, &values);
                for e in 0..3 {
                    let r = rms(&residual[e]);
                    per_equation[e] = (r, rms(&data.input[e]), tau[e]);
                    if r > 0.0 {
                        pass_weights[e] = 1.0 / (r * r);
                    }
                }
                covariance = unscaled;
                pass += 1;
                if pass >= 2 {
                    for e in 0..3 {
                        tau[e] = correlation_time(&residual[e], &breaks);
                        per_equation[e].2 = tau[e];
                    }
                    // The covariance by the sandwich A⁻¹ S A⁻¹ with S from
                    // batch means: the weighted scores summed over blocks of
                    // twice the longest correlation time (within one log),
                    // so that correlated residuals, across samples and
                    // across the three equations, count as what they are.
                    let (normal, _) = normal_equations(data, &structure, &held, &pass_weights);
                    let block = (2.0 * tau.iter().fold(1.0_f64, |m, t| m.max(*t)))
                        .round()
                        .max(1.0) as usize;
                    let columns = free_columns(&structure, &held);
                    let n = columns.len();
                    let mut meat = DMatrix::<f64>::zeros(n, n);
                    let mut sum = DVector::<f64>::zeros(n);
                    let mut in_block = 0;
                    for k in 0..count {
                        if in_block == block || breaks.contains(&k) {
                            meat += &sum * sum.transpose();
                            sum.fill(0.0);
                            in_block = 0;
                        }
                        for e in 0..3 {
                            let w = pass_weights[e] * residual[e][k];
                            for (a, c) in columns.iter().enumerate() {
                                sum[a] += w * data.rows[e][k][*c];
                            }
                        }
                        in_block += 1;
                    }
                    meat += &sum * sum.transpose();
                    if let Some(inverse) = normal.try_inverse() {
                        covariance = &inverse * meat * &inverse;
                    }
                    break;
                }
            }
            (values, covariance, pass_weights)
        };
    let (values, free_covariance, pass_weights) = solution;
    // The covariance of every base column (the held ones zero).
    let n = structure.base.len();
    let mut covariance = DMatrix::<f64>::zeros(n, n);
    let free: Vec<usize> = (0..n)
        .filter(|k| !held.iter().any(|(h, _)| *h == structure.base[*k]))
        .collect();
    for (a, i) in free.iter().enumerate() {
        for (b, j) in free.iter().enumerate() {
            covariance[(*i, *j)] = free_covariance[(a, b)];
        }
    }
    let not_excited: Vec<usize> = held.iter().map(|(h, _)| *h).collect();
    let mut fit = Fit {
        structure,
        values: values.clone(),
        covariance,
        not_excited,
        unconstrained: values,
        active_constraints: Vec::new(),
        per_equation,
    };
    let constraints = constraints(&fit.structure);
    if constraints.iter().any(|c| (c.value)(&fit.values) < 0.0) {
        constrain(&mut fit, data, &held, &pass_weights, &constraints)?;
        let residual = residuals(data, &fit.structure, &fit.values);
        for e in 0..3 {
            fit.per_equation[e].0 = rms(&residual[e]);
        }
    }
    Ok(fit)
}

/// The consistent estimate: min (π − π̂)ᵀ F (π − π̂) subject to the
/// constraints, by sequential quadratic programming (each constraint
/// linearized at the current point) with an active set.
fn constrain(
    fit: &mut Fit,
    data: &Data,
    held: &[(usize, f64)],
    weights: &[f64; 3],
    constraints: &[Constraint],
) -> Result<(), IdentifyError> {
    let s = &fit.structure;
    let free: Vec<usize> = (0..s.base.len())
        .filter(|k| !held.iter().any(|(h, _)| *h == s.base[*k]))
        .collect();
    let (normal, _) = normal_equations(data, s, held, weights);
    let n = free.len();
    let target = DVector::from_fn(n, |i, _| fit.unconstrained[free[i]]);
    let full = |x: &DVector<f64>| -> Vec<f64> {
        let mut v = fit.unconstrained.clone();
        for (i, k) in free.iter().enumerate() {
            v[*k] = x[i];
        }
        v
    };
    let mut x = target.clone();
    let mut active: Vec<usize> = Vec::new();
    for _ in 0..50 {
        // Linearize every constraint at x.
        let point = full(&x);
        let mut gradients = Vec::new();
        let mut levels = Vec::new();
        for c in constraints {
            let g0 = (c.value)(&point);
            let mut gradient = DVector::<f64>::zeros(n);
            for i in 0..n {
                let step = 1e-7 * point[free[i]].abs().max(1e-9);
                let mut shifted = point.clone();
                shifted[free[i]] += step;
                gradient[i] = ((c.value)(&shifted) - g0) / step;
            }
            gradients.push(gradient);
            levels.push(g0);
        }
        // The equality-constrained problem on the active set, by its KKT system.
        let mut changed = true;
        let mut next = x.clone();
        let mut guard = 0;
        while changed && guard < 4 * constraints.len() + 4 {
            guard += 1;
            changed = false;
            let m = active.len();
            let mut kkt = DMatrix::<f64>::zeros(n + m, n + m);
            let mut rhs = DVector::<f64>::zeros(n + m);
            kkt.view_mut((0, 0), (n, n)).copy_from(&normal);
            rhs.rows_mut(0, n).copy_from(&(&normal * &target));
            for (row, c) in active.iter().enumerate() {
                for i in 0..n {
                    kkt[(n + row, i)] = gradients[*c][i];
                    kkt[(i, n + row)] = gradients[*c][i];
                }
                // g(x) + ∇g (y − x) = 0.
                rhs[n + row] = gradients[*c].dot(&x) - levels[*c];
            }
            let Some(solution) = kkt.clone().lu().solve(&rhs) else {
                return Err(IdentifyError::Input(
                    "the constrained estimate is singular".into(),
                ));
            };
            next = solution.rows(0, n).into_owned();
            // A multiplier of the wrong sign leaves the active set.
            if let Some((row, _)) = (0..m)
                .map(|row| (row, solution[n + row]))
                .filter(|(_, l)| *l > 1e-12)
                .fold(None, |best: Option<(usize, f64)>, (r, l)| match best {
                    Some((_, b)) if b >= l => best,
                    _ => Some((r, l)),
                })
            {
                active.remove(row);
                changed = true;
                continue;
            }
            // The most violated constraint enters.
            let violated = (0..constraints.len())
                .filter(|c| !active.contains(c))
                .map(|c| (c, levels[c] + gradients[c].dot(&(&next - &x))))
                .filter(|(_, v)| *v < -1e-15)
                .fold(None, |best: Option<(usize, f64)>, (c, v)| match best {
                    Some((_, b)) if b <= v => best,
                    _ => Some((c, v)),
                });
            if let Some((c, _)) = violated {
                active.push(c);
                changed = true;
            }
        }
        let step = (&next - &x).norm();
        x = next;
        if step <= 1e-12 * (1.0 + x.norm()) {
            break;
        }
    }
    fit.values = full(&x);
    fit.active_constraints = active
        .iter()
        .map(|c| constraints[*c].name.clone())
        .collect();
    Ok(())
}

/// The names of the standard parameters, for messages.
#[must_use]
pub fn name(column_index: usize) -> &'static str {
    PARAMETERS[column_index].key
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn with_the_masses_known_the_wheels_diameter_inertia_is_the_one_dependent_column() {
        // As the exact reduction of VERIFICATION.md proves: I_wd enters only
        // as i_xx_o + 2 i_wd and i_zz_o + 2 i_wd.
        let mut known = [f64::NAN; PARAMETER_COUNT];
        known[column::M_B] = 0.32;
        known[column::M_W] = 0.02;
        let mut params = Params::table_i();
        params.gear_ratio = 110.25;
        let s = structure(&params, known);
        assert_eq!(s.base.len(), 10);
        assert_eq!(s.dependent.len(), 1);
        let (d, beta) = &s.dependent[0];
        assert_eq!(*d, column::I_WD);
        for (k, b) in s.base.iter().enumerate() {
            let expected = if *b == column::I_XX_O || *b == column::I_ZZ_O {
                2.0
            } else {
                0.0
            };
            assert!(
                (beta[k] - expected).abs() < 1e-9,
                "{}: {}",
                PARAMETERS[*b].key,
                beta[k]
            );
        }
        // With nothing known the masses and I_wa depend too (three in all).
        assert_eq!(
            structure(&params, [f64::NAN; PARAMETER_COUNT])
                .dependent
                .len(),
            3
        );
    }
}

//! The regressor of the reduced equations: Y(x, ν̇) with Y · π = Sᵀ E u.
//!
//! The reduced equations (11) with the axle friction are
//! `Sᵀ M S ν̇ + Sᵀ(M Ṡ ν + V) + Sᵀ E (c_v ω + c_c s) = Sᵀ E τ`, with ω the wheels'
//! rates relative to the body (the coefficients of τ in the motors' power) and
//! s a smooth sign of each (the simulator's tanh(ω/ω_c)). They are not linear
//! in the physical parameters: the body's inertia about its centre of mass
//! enters with M_b c_z², M_b c_x c_z. They are linear in the *standard*
//! parameters of a rigid body about a point fixed in it, here O: the mass, the
//! first moments h = M_b (c_x, c_z) and the inertia about O,
//! `I_O = I_G + M_b (|c|² 1 − c cᵀ)`. [`derive_regressor`] substitutes
//! `c = h/M_b` and `I_G = I_O − (|h|² 1 − h hᵀ)/M_b` into the derived
//! equations, reads each column as the derivative by its parameter, and
//! proves that the columns are free of every parameter of π and that
//! `Y · π` is the equations, exactly.
//!
//! For a voltage drive the motors give `τ = G (V − N k_e ω)` with the gain
//! `G = N k_t/R_m`: the back-EMF is a viscous term at the axle, so only the
//! sum `c_v + N² k_t k_e/R_m` appears, and the equations divided by G read
//! `Y · π/G = Sᵀ E V`, the same regressor with every parameter divided by one
//! common factor ([`voltage_drive_identity`] proves it). A log with volts fixes
//! π only up to that factor unless G is known (k_t and R_m measured).
//!
//! [`reduce`] finds the base parameters given a set of known ones, by exact
//! column reduction: the columns are evaluated at rational points of the state
//! (the geometry r, b, g, N kept symbolic), reduced exactly, and every
//! dependency the reduction finds is then proven as an identity of the full
//! columns; the nonzero pivots prove that the base columns are independent
//! as functions (a dependency of functions would hold at every point).

use crate::algebra::Expr;
use crate::error::{require, DeriveError};
use crate::matrix::Matrix;
use crate::model::{DerivedModel, Variant};
use crate::motors::MotorModel;
use crate::variables::{
    Var, ALPHA_DDOT, ALPHA_DOT, AXLE_INERTIA_XX, AXLE_INERTIA_XZ, AXLE_INERTIA_YY, AXLE_INERTIA_ZZ,
    BACK_EMF_CONSTANT, COS_ALPHA, COULOMB_FRICTION, C_X, C_Z, FIRST_MOMENT_X, FIRST_MOMENT_Z,
    FRICTION_SIGN_L, FRICTION_SIGN_R, GEAR_RATIO, INPUTS, I_WA, I_WD, I_XX, I_XZ, I_YY, I_ZZ, M_B,
    M_W, REDUCED_ACCELERATIONS, REDUCED_VELOCITIES, RESISTANCE, ROTOR_INERTIA, SIN_ALPHA,
    THETA_DDOT, THETA_DOT, TORQUE_CONSTANT, V, VISCOUS_FRICTION, VOLTAGE_L, VOLTAGE_R, V_DOT,
};

fn var(variable: Var) -> Expr {
    Expr::var(variable)
}

/// The standard parameters of the general model, in column order (the order
/// in which the reduction prefers them as base parameters).
pub const GENERAL_PARAMETERS: [Var; 13] = [
    FIRST_MOMENT_Z,
    AXLE_INERTIA_YY,
    AXLE_INERTIA_ZZ,
    AXLE_INERTIA_XX,
    FIRST_MOMENT_X,
    AXLE_INERTIA_XZ,
    M_B,
    M_W,
    I_WA,
    I_WD,
    ROTOR_INERTIA,
    VISCOUS_FRICTION,
    COULOMB_FRICTION,
];

/// The standard parameters of the paper model (c_x = I_xz = J_r = 0, N = 1).
pub const PAPER_PARAMETERS: [Var; 10] = [
    FIRST_MOMENT_Z,
    AXLE_INERTIA_YY,
    AXLE_INERTIA_ZZ,
    AXLE_INERTIA_XX,
    M_B,
    M_W,
    I_WA,
    I_WD,
    VISCOUS_FRICTION,
    COULOMB_FRICTION,
];

/// The variables a regressor's columns depend on: the pitch's sine and
/// cosine, the reduced rates and accelerations, the friction signs.
pub const REGRESSOR_ARGUMENTS: [Var; 10] = [
    SIN_ALPHA,
    COS_ALPHA,
    ALPHA_DOT,
    V,
    THETA_DOT,
    ALPHA_DDOT,
    V_DOT,
    THETA_DDOT,
    FRICTION_SIGN_R,
    FRICTION_SIGN_L,
];

/// The variables the momentum form's columns depend on: the pitch's sine
/// and cosine, the reduced rates, the friction signs (no acceleration).
pub const MOMENTUM_ARGUMENTS: [Var; 7] = [
    SIN_ALPHA,
    COS_ALPHA,
    ALPHA_DOT,
    V,
    THETA_DOT,
    FRICTION_SIGN_R,
    FRICTION_SIGN_L,
];

/// The regressor of one model.
#[derive(Clone, Debug)]
pub struct Regressor {
    /// Which model.
    pub variant: Variant,
    /// The standard parameters π, in column order.
    pub parameters: Vec<Var>,
    /// Each standard parameter in physical terms (h_z = M_b c_z, …).
    pub physical: Vec<Expr>,
    /// Y, 3 × len(π): rows (pitch, speed, yaw) of the reduced equations.
    pub columns: Matrix,
    /// Sᵀ E, 3×2: `Y · π = Sᵀ E τ`.
    pub input: Matrix,
    /// The left side in physical parameters: `Sᵀ M S ν̇ + Sᵀ(M Ṡ ν + V)
    /// + Sᵀ E (c_v ω + c_c s)`, 3×1.
    pub equations: Matrix,
    /// The wheels' rates relative to the body, 2×1.
    pub axle_rates: Matrix,
}

impl Regressor {
    /// The column of a standard parameter.
    pub fn column(&self, parameter: Var) -> Option<Matrix> {
        let j = self.parameters.iter().position(|p| *p == parameter)?;
        Some(self.columns.select(&[0, 1, 2], &[j]))
    }

    /// Y · p for symbolic p (each parameter its own variable).
    pub fn times_parameters(&self) -> Matrix {
        let p = Matrix::column(self.parameters.iter().map(|v| var(*v)).collect());
        self.columns.mul(&p)
    }
}

/// The physical parameters in standard terms: `(physical, its expression in π)`.
fn physical_in_standard(variant: Variant) -> Result<Vec<(Var, Expr)>, DeriveError> {
    let m = var(M_B);
    let (hx, hz) = match variant {
        Variant::Paper => (Expr::zero(), var(FIRST_MOMENT_Z)),
        Variant::General => (var(FIRST_MOMENT_X), var(FIRST_MOMENT_Z)),
    };
    let over_mass = |e: Expr| e.checked_div(&m);
    let mut substitution = vec![
        (C_Z, over_mass(hz.clone())?),
        (I_XX, &var(AXLE_INERTIA_XX) - &over_mass(hz.pow(2))?),
        (
            I_YY,
            &var(AXLE_INERTIA_YY) - &over_mass(&hx.pow(2) + &hz.pow(2))?,
        ),
        (I_ZZ, &var(AXLE_INERTIA_ZZ) - &over_mass(hx.pow(2))?),
    ];
    if variant == Variant::General {
        substitution.push((C_X, over_mass(hx.clone())?));
        // The tensor's (x, z) entry is −I_xz about G and −I_xz^O about O:
        // −I_xz^O = −I_xz − M_b c_x c_z.
        substitution.push((I_XZ, &var(AXLE_INERTIA_XZ) - &over_mass(&hx * &hz)?));
    }
    Ok(substitution)
}

/// The standard parameters in physical terms.
fn standard_in_physical(variant: Variant, parameter: Var) -> Expr {
    let m = var(M_B);
    let (cx, cz, ixz) = match variant {
        Variant::Paper => (Expr::zero(), var(C_Z), Expr::zero()),
        Variant::General => (var(C_X), var(C_Z), var(I_XZ)),
    };
    match parameter {
        FIRST_MOMENT_X => &m * &cx,
        FIRST_MOMENT_Z => &m * &cz,
        AXLE_INERTIA_XX => &var(I_XX) + &(&m * &cz.pow(2)),
        AXLE_INERTIA_YY => &var(I_YY) + &(&m * &(&cx.pow(2) + &cz.pow(2))),
        AXLE_INERTIA_ZZ => &var(I_ZZ) + &(&m * &cx.pow(2)),
        AXLE_INERTIA_XZ => &ixz + &(&m * &(&cx * &cz)),
        other => var(other),
    }
}

/// Derives the regressor of a model and proves it: the columns depend on no
/// standard parameter, `Y · π` equals the equations written in π, and with
/// π at its physical values it equals the derived equations themselves.
pub fn derive_regressor(model: &DerivedModel) -> Result<Regressor, DeriveError> {
    let variant = model.variant;
    let parameters: Vec<Var> = match variant {
        Variant::Paper => PAPER_PARAMETERS.to_vec(),
        Variant::General => GENERAL_PARAMETERS.to_vec(),
    };
    let nu_dot = Matrix::column(REDUCED_ACCELERATIONS.map(var).to_vec());
    let axle_rates = Matrix::column(
        INPUTS
            .iter()
            .map(|input| model.motor_power_of_state.partial(*input))
            .collect(),
    );
    let signs = Matrix::column(vec![var(FRICTION_SIGN_R), var(FRICTION_SIGN_L)]);
    let friction = axle_rates
        .map(|rate| &var(VISCOUS_FRICTION) * rate)
        .add(&signs.map(|sign| &var(COULOMB_FRICTION) * sign));
    let input = model.reduced_input_matrix.clone();
    let equations = model
        .reduced_mass_matrix
        .mul(&nu_dot)
        .add(&model.reduced_velocity_terms)
        .add(&input.mul(&friction));

    let substitution = physical_in_standard(variant)?;
    let replacements: Vec<(Var, &Expr)> = substitution.iter().map(|(v, e)| (*v, e)).collect();
    let in_standard = equations.try_map(|e| e.substitute(&replacements))?;
    let columns = Matrix::from_fn(3, parameters.len(), |i, j| {
        in_standard.get(i, 0).partial(parameters[j])
    });
    let physical_parameters = [M_B, C_X, C_Z, I_XX, I_YY, I_ZZ, I_XZ];
    for entry in columns.entries() {
        require(
            parameters
                .iter()
                .chain(physical_parameters.iter())
                .all(|p| !entry.depends_on(*p)),
            "the regressor's columns depend on no inertial parameter",
        )?;
    }
    let regressor = Regressor {
        variant,
        physical: parameters
            .iter()
            .map(|p| standard_in_physical(variant, *p))
            .collect(),
        parameters,
        columns,
        input,
        equations,
        axle_rates,
    };
    require(
        regressor.times_parameters().equals(&in_standard),
        "Y · π equals the reduced equations written in the standard parameters",
    )?;
    require(
        physical_value(&regressor, &regressor.times_parameters())?.equals(&regressor.equations),
        "Y · π at the physical values of π equals the derived reduced equations",
    )?;
    Ok(regressor)
}

/// An expression of the standard parameters with each replaced by its
/// physical value.
pub fn physical_value(regressor: &Regressor, m: &Matrix) -> Result<Matrix, DeriveError> {
    let replacements: Vec<(Var, &Expr)> = regressor
        .parameters
        .iter()
        .zip(&regressor.physical)
        .map(|(v, e)| (*v, e))
        .collect();
    Ok(m.try_map(|e| e.substitute(&replacements))?)
}

/// The regressor in momentum form: `Y(x, ν̇) = d/dt P(α, ν) + Q(α, ν, s)`
/// along every motion, so that a regression needs no acceleration (filtered
/// alike, both sides commute with d/dt).
#[derive(Clone, Debug)]
pub struct MomentumForm {
    /// P = Σ_k (∂Y/∂ν̇_k) ν_k, 3 × len(π): the generalized momentum M(α) ν's
    /// columns.
    pub momentum: Matrix,
    /// Q = Y|_{ν̇ = 0} − α̇ dP/dα, 3 × len(π) (dP/dα = cos α ∂P/∂sin α −
    /// sin α ∂P/∂cos α).
    pub rest: Matrix,
}

/// The pitch's derivative of an expression in sin α and cos α.
fn pitch_derivative(e: &Expr) -> Expr {
    &(&var(COS_ALPHA) * &e.partial(SIN_ALPHA)) - &(&var(SIN_ALPHA) * &e.partial(COS_ALPHA))
}

/// Derives the momentum form of a regressor and proves it: P and Q are free
/// of the accelerations ν̇, and `Y − (dP/dα α̇ + Σ_k ∂P/∂ν_k ν̇_k) − Q ≡ 0`,
/// the time derivative of P taken by the chain rule along any motion
/// (d sin α/dt = α̇ cos α, d cos α/dt = −α̇ sin α).
pub fn momentum_form(regressor: &Regressor) -> Result<MomentumForm, DeriveError> {
    let accelerations = REDUCED_ACCELERATIONS;
    let velocities = REDUCED_VELOCITIES;
    let momentum = regressor.columns.map(|entry| {
        accelerations
            .iter()
            .zip(velocities.iter())
            .fold(Expr::zero(), |sum, (a, v)| {
                &sum + &(&entry.partial(*a) * &var(*v))
            })
    });
    let zero = Expr::zero();
    let at_rest: Vec<(Var, &Expr)> = accelerations.iter().map(|a| (*a, &zero)).collect();
    let without_accelerations = regressor.columns.try_map(|e| e.substitute(&at_rest))?;
    let rest = without_accelerations.sub(&momentum.map(|p| &pitch_derivative(p) * &var(ALPHA_DOT)));
    for entry in momentum.entries().iter().chain(rest.entries()) {
        require(
            accelerations.iter().all(|a| !entry.depends_on(*a)),
            "the momentum form's P and Q are free of the accelerations",
        )?;
    }
    let derivative = momentum.map(|p| {
        velocities
            .iter()
            .zip(accelerations.iter())
            .fold(&pitch_derivative(p) * &var(ALPHA_DOT), |sum, (v, a)| {
                &sum + &(&p.partial(*v) * &var(*a))
            })
    });
    require(
        regressor.columns.sub(&derivative).sub(&rest).is_zero(),
        "the regressor is d/dt P + Q along every motion",
    )?;
    Ok(MomentumForm { momentum, rest })
}

/// The voltage drive's identity: with τ = G (V − N k_e ω), G = N k_t/R_m,
/// `(Sᵀ M S ν̇ + Sᵀ(M Ṡ ν + V) + Sᵀ E (c_v ω + c_c s) − Sᵀ E τ)/G` equals
/// `Y · π_V − Sᵀ E V`, where π_V is π divided by G with its viscous friction
/// `c_v + N² k_t k_e/R_m`. Returns the gain G and the damping N² k_t k_e/R_m.
pub fn voltage_drive_identity(
    regressor: &Regressor,
    motors: &MotorModel,
) -> Result<(Expr, Expr), DeriveError> {
    let n = match regressor.variant {
        Variant::Paper => Expr::one(),
        Variant::General => var(GEAR_RATIO),
    };
    let gain = (&n * &var(TORQUE_CONSTANT)).checked_div(&var(RESISTANCE))?;
    let damping = &(&gain * &n) * &var(BACK_EMF_CONSTANT);
    let torques = &motors.torques_from_voltages;
    let left = regressor
        .equations
        .sub(&regressor.input.mul(torques))
        .try_map(|e| e.checked_div(&gain))?;
    let scaled: Vec<(Var, Expr)> = regressor
        .parameters
        .iter()
        .map(|p| {
            let value = if *p == VISCOUS_FRICTION {
                &var(VISCOUS_FRICTION) + &damping
            } else {
                var(*p)
            };
            Ok((*p, value.checked_div(&gain)?))
        })
        .collect::<Result<_, DeriveError>>()?;
    let replacements: Vec<(Var, &Expr)> = scaled.iter().map(|(v, e)| (*v, e)).collect();
    let voltages = Matrix::column(vec![var(VOLTAGE_R), var(VOLTAGE_L)]);
    let right = regressor
        .times_parameters()
        .try_map(|e| e.substitute(&replacements))?;
    let right = physical_value(regressor, &right)?.sub(&regressor.input.mul(&voltages));
    require(
        left.equals(&right),
        "with a voltage drive, the equations over G = N k_t/R_m are Y · π/G = Sᵀ E V, the viscous friction c_v + N² k_t k_e/R_m",
    )?;
    Ok((gain, damping))
}

/// One base parameter: a pivot column and the combination of standard
/// parameters it identifies.
#[derive(Clone, Debug)]
pub struct BaseParameter {
    /// The pivot column's parameter.
    pub pivot: Var,
    /// `p_pivot + Σ β_d p_d` over the dependent unknown columns d.
    pub combination: Expr,
    /// The combination in physical parameters.
    pub physical: Expr,
}

/// The base parameters given a set of known parameters.
#[derive(Clone, Debug)]
pub struct Reduction {
    /// The known standard parameters (their columns move to the right side).
    pub known: Vec<Var>,
    /// The unknown standard parameters, in preference order.
    pub unknown: Vec<Var>,
    /// The base parameters, one per independent column.
    pub base: Vec<BaseParameter>,
    /// Each dependent unknown column d with its coefficients: Y_d = Σ β_b Y_b
    /// over the base columns b (in the order of `base`).
    pub dependencies: Vec<(Var, Vec<Expr>)>,
    /// The known columns that lie in the span of the unknown ones: their
    /// values enter the base parameters, not the right side alone.
    pub absorbed_known: Vec<Var>,
}

impl Reduction {
    /// The number of base parameters.
    pub fn rank(&self) -> usize {
        self.base.len()
    }
}

/// Rational points of the state at which the columns are evaluated: sin α and
/// cos α from t = tan(α/2) rational, so that sin² + cos² = 1 exactly.
fn sample_points(count: usize) -> Result<Vec<Vec<(Var, Expr)>>, DeriveError> {
    let mut points = Vec::new();
    for k in 0..count as i64 {
        let t = Expr::ratio(k + 1, 7 + 3 * k)?;
        let denominator = &Expr::one() + &t.pow(2);
        let sine = (&Expr::int(2) * &t).checked_div(&denominator)?;
        let cosine = (&Expr::one() - &t.pow(2)).checked_div(&denominator)?;
        let small = |a: i64, b: i64| Expr::ratio(a, b);
        let values = [
            (SIN_ALPHA, sine),
            (COS_ALPHA, cosine),
            (ALPHA_DOT, small(3 * k - 5, 4 + k)?),
            (V, small(2 * k + 1, 3)?),
            (THETA_DOT, small(5 - 2 * k, 2 + k)?),
            (ALPHA_DDOT, small(k * k - 7, 5)?),
            (V_DOT, small(11 - 3 * k, 6 + k)?),
            (THETA_DDOT, small(2 * k - 3, 7)?),
            (FRICTION_SIGN_R, small(7 - 2 * k, 9)?),
            (FRICTION_SIGN_L, small(3 * k - 4, 11)?),
        ];
        points.push(values.to_vec());
    }
    Ok(points)
}

/// The base parameters of the regressor given the known standard parameters,
/// by exact column reduction, every dependency proven on the full columns.
pub fn reduce(regressor: &Regressor, known: &[Var]) -> Result<Reduction, DeriveError> {
    let unknown: Vec<Var> = regressor
        .parameters
        .iter()
        .copied()
        .filter(|p| !known.contains(p))
        .collect();
    let column_of = |p: Var| -> Result<Matrix, DeriveError> {
        regressor
            .column(p)
            .ok_or_else(|| DeriveError::PropertyFails(format!("{} is not a column", p.name())))
    };
    let points = sample_points(unknown.len().div_ceil(2) + 3)?;
    let unknown_columns: Vec<Matrix> = unknown
        .iter()
        .map(|p| column_of(*p))
        .collect::<Result<_, _>>()?;
    // Exact reduced row echelon form, columns in preference order.
    let width = unknown.len();
    let mut rows = sampled(&unknown_columns, &points)?;
    let pivots = row_reduce(&mut rows)?;
    let mut dependencies = Vec::new();
    for d in (0..width).filter(|c| !pivots.contains(c)) {
        let coefficients: Vec<Expr> = (0..pivots.len()).map(|r| rows[r][d].clone()).collect();
        // The dependency holds at the points; prove it on the full columns.
        let mut combination = unknown_columns[d].clone();
        for (k, b) in pivots.iter().enumerate() {
            combination = combination.sub(&unknown_columns[*b].map(|e| e * &coefficients[k]));
        }
        require(
            combination.is_zero(),
            &format!(
                "the column of {} is the combination of the base columns found at the sample points",
                unknown[d].name()
            ),
        )?;
        dependencies.push((unknown[d], coefficients));
    }
    let base: Vec<BaseParameter> = pivots
        .iter()
        .enumerate()
        .map(|(k, b)| {
            let mut combination = var(unknown[*b]);
            for (d, coefficients) in &dependencies {
                combination = &combination + &(&coefficients[k] * &var(*d));
            }
            let physical = physical_value(regressor, &Matrix::column(vec![combination.clone()]))
                .map(|m| m.get(0, 0).clone());
            physical.map(|physical| BaseParameter {
                pivot: unknown[*b],
                combination,
                physical,
            })
        })
        .collect::<Result<_, _>>()?;
    // A known column in the span of the unknown ones: test it at the points.
    let mut absorbed_known = Vec::new();
    for p in known {
        if let Some(column) = regressor.column(*p) {
            let mut stacked = unknown_columns.clone();
            stacked.push(column);
            let rank_with = row_reduce(&mut sampled(&stacked, &points)?)?.len();
            if rank_with == pivots.len() {
                absorbed_known.push(*p);
            }
        }
    }
    Ok(Reduction {
        known: known.to_vec(),
        unknown,
        base,
        dependencies,
        absorbed_known,
    })
}

/// The columns evaluated at the points: three rows per point (the
/// equations), one entry per column.
fn sampled(columns: &[Matrix], points: &[Vec<(Var, Expr)>]) -> Result<Vec<Vec<Expr>>, DeriveError> {
    let mut rows: Vec<Vec<Expr>> = Vec::new();
    for point in points {
        let replacements: Vec<(Var, &Expr)> = point.iter().map(|(v, e)| (*v, e)).collect();
        for i in 0..3 {
            rows.push(
                columns
                    .iter()
                    .map(|c| c.get(i, 0).substitute(&replacements))
                    .collect::<Result<_, _>>()?,
            );
        }
    }
    Ok(rows)
}

/// Reduces `rows` to reduced row echelon form in place, exactly, the
/// columns taken in order; returns the pivot columns.
fn row_reduce(rows: &mut [Vec<Expr>]) -> Result<Vec<usize>, DeriveError> {
    let width = rows.first().map_or(0, Vec::len);
    let mut pivots: Vec<usize> = Vec::new();
    for column in 0..width {
        let next = pivots.len();
        let Some(found) = (next..rows.len()).find(|&r| !rows[r][column].is_zero()) else {
            continue;
        };
        rows.swap(next, found);
        let pivot = rows[next][column].clone();
        for entry in rows[next].iter_mut() {
            *entry = entry.checked_div(&pivot)?;
        }
        let pivot_row = rows[next].clone();
        for (r, row) in rows.iter_mut().enumerate() {
            if r != next && !row[column].is_zero() {
                let factor = row[column].clone();
                for (entry, p) in row.iter_mut().zip(&pivot_row) {
                    *entry = &*entry - &(&factor * p);
                }
            }
        }
        pivots.push(column);
    }
    Ok(pivots)
}

/// Whether a physical parameter is identifiable given the reduction: every
/// unknown standard parameter of its expression in π (c_z = h_z/M_b,
/// I_yy = I_yy_O − (h_x² + h_z²)/M_b, …) is a base parameter alone. Returns
/// the base parameters it enters otherwise.
pub fn physical_identifiability(
    regressor: &Regressor,
    reduction: &Reduction,
    physical: Var,
) -> (bool, Vec<Var>) {
    let recipe = physical_in_standard(regressor.variant)
        .ok()
        .and_then(|recipes| recipes.into_iter().find(|(v, _)| *v == physical))
        .map(|(_, e)| e)
        .unwrap_or_else(|| var(physical));
    let made_of: Vec<Var> = reduction
        .unknown
        .iter()
        .copied()
        .filter(|p| recipe.depends_on(*p))
        .collect();
    let mut through = Vec::new();
    let mut identifiable = !made_of.is_empty();
    for p in &made_of {
        let alone = reduction
            .base
            .iter()
            .any(|b| b.pivot == *p && b.combination.equals(&var(*p)));
        identifiable &= alone;
        for b in &reduction.base {
            if b.combination.depends_on(*p) && !through.contains(&b.pivot) {
                through.push(b.pivot);
            }
        }
    }
    (identifiable, through)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exclusive::symbolica_lock;

    #[test]
    fn the_base_parameters_with_the_masses_known_leave_only_the_wheels_diameter_inertia_dependent()
    {
        let _guard = symbolica_lock();
        for (variant, rank, unknown) in [(Variant::General, 10, 11), (Variant::Paper, 7, 8)] {
            let model = crate::derive(variant).unwrap();
            let regressor = derive_regressor(&model).unwrap();
            let reduction = reduce(&regressor, &[M_B, M_W]).unwrap();
            assert_eq!(reduction.unknown.len(), unknown);
            assert_eq!(reduction.rank(), rank, "{variant}");
            let dependent: Vec<Var> = reduction.dependencies.iter().map(|(d, _)| *d).collect();
            assert_eq!(dependent, vec![I_WD], "{variant}");
            // The masses' columns lie in the span of the inertias': knowing
            // them fixes no scale (the voltage drive's common factor).
            assert_eq!(reduction.absorbed_known, vec![M_B, M_W], "{variant}");
            let (c_z, _) = physical_identifiability(&regressor, &reduction, C_Z);
            let (i_xx, through) = physical_identifiability(&regressor, &reduction, I_XX);
            assert!(c_z && !i_xx && !through.is_empty(), "{variant}");
            let motors = crate::motors::derive_motors(&model).unwrap();
            voltage_drive_identity(&regressor, &motors).unwrap();
        }
    }
}

#[cfg(test)]
mod momentum_tests {
    use super::*;
    use crate::exclusive::symbolica_lock;

    #[test]
    fn the_momentum_form_holds_and_a_regressor_not_affine_in_the_accelerations_is_refused() {
        let _guard = symbolica_lock();
        let model = crate::derive(Variant::General).unwrap();
        let regressor = derive_regressor(&model).unwrap();
        let form = momentum_form(&regressor).unwrap();
        // The momentum of the heading equation's mass column: M_b v and
        // M_b c_z cos α α̇ (h_z's), so P is not trivially zero.
        assert!(!form.momentum.is_zero() && !form.rest.is_zero());
        // A column with a term quadratic in an acceleration has no momentum
        // form of this shape: refused.
        let mut mutated = regressor.clone();
        let entry = mutated.columns.get(1, 0).clone();
        mutated
            .columns
            .set(1, 0, &entry + &(&var(V_DOT) * &var(V_DOT)));
        assert!(momentum_form(&mutated).is_err());
        // So is a mass column whose coefficient depends on a rate.
        let mut mutated = regressor.clone();
        let entry = mutated.columns.get(0, 1).clone();
        mutated
            .columns
            .set(0, 1, &entry + &(&var(V) * &var(ALPHA_DDOT)));
        assert!(momentum_form(&mutated).is_err());
    }
}

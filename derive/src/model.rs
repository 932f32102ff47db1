//! The model of Section II, derived from first principles.
//!
//! Frames: `E` is inertial (X, Y, Z); the vehicle frame `V` is `E` turned by the
//! yaw θ about Z; the body frame `B` is `V` turned by the pitch α about y. The
//! wheels turn by φ_r, φ_l about the axle y, measured from the vehicle frame, so
//! that rolling without slip reads R φ̇ = v ± b θ̇. The right wheel is at
//! `O − b y_v`, the left one at `O + b y_v` (the signs of the constraint matrix (7)).
//!
//! Nothing below is typed in from the paper: the angular velocities come from
//! `Rᵀ Ṙ`, the velocities from differentiating positions, the kinetic and potential
//! energies from rigid-body formulas, the constraints from the velocity of the
//! wheels' contact points, the input matrix from the motors' power, and the
//! null space from solving the constraints.

use std::fmt;

use crate::algebra::{AlgebraError, Expr};
use crate::error::{require, DeriveError};
use crate::kinematics::{
    angular_velocity_in_frame, cross, dot, rotation_about_y, rotation_about_z, scale,
    time_derivative, time_derivative_matrix, unit, var,
};
use crate::matrix::Matrix;
use crate::variables::{
    Angle, Argument, Var, ALPHA, B, C_X, C_Z, G, GEAR_RATIO, I_WA, I_WD, I_XX, I_XZ, I_YY, I_ZZ,
    M_B, M_W, PHI_L, PHI_L_DOT, PHI_R, PHI_R_DOT, R, ROTOR_INERTIA, TAU_L, TAU_R, THETA, V, X_O,
    X_O_DOT, Y_O, Y_O_DOT,
};
pub use crate::variables::{COORDINATES, INPUTS, REDUCED_VELOCITIES, STATE};

/// Which model to derive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Variant {
    /// The paper's model: `c_x = 0` and `I_xz = 0`.
    Paper,
    /// The general model with the centre of mass `OG_b = (c_x, 0, c_z)` and the
    /// product of inertia `I_xz` kept symbolic.
    General,
}

impl Variant {
    /// A short name, for files and snapshots.
    pub fn name(self) -> &'static str {
        match self {
            Variant::Paper => "paper",
            Variant::General => "general",
        }
    }
}

impl fmt::Display for Variant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The energies of the model, each a function of q and q̇.
#[derive(Clone, Debug)]
pub struct Energies {
    /// Rotational kinetic energy of the body, `½ Ωᵀ I_b Ω` (1).
    pub body_rotational: Expr,
    /// Translational kinetic energy of the body, `½ M_b v_G·v_G` (1).
    pub body_translational: Expr,
    /// Rotational kinetic energy of both wheels (compare (3)).
    pub wheels_rotational: Expr,
    /// Translational kinetic energy of both wheels (compare (3)).
    pub wheels_translational: Expr,
    /// Potential energy of the body (compare (2)).
    pub body_potential: Expr,
    /// Potential energy of the wheels, the constant `2 M_w g R`.
    pub wheels_potential: Expr,
    /// Kinetic energy of the motors' rotors about their axes,
    /// `Σ ½ J_r (α̇ + N (φ̇_i − α̇))²` (zero in the paper model).
    pub rotors_rotational: Expr,
}

impl Energies {
    /// The total kinetic energy T.
    pub fn kinetic(&self) -> Expr {
        &(&(&self.body_rotational + &self.body_translational)
            + &(&self.wheels_rotational + &self.wheels_translational))
            + &self.rotors_rotational
    }

    /// The total potential energy U.
    pub fn potential(&self) -> Expr {
        &self.body_potential + &self.wheels_potential
    }

    /// The Lagrangian `L = T − U`.
    pub fn lagrangian(&self) -> Expr {
        &self.kinetic() - &self.potential()
    }

    /// The total energy `T + U`.
    pub fn total(&self) -> Expr {
        &self.kinetic() + &self.potential()
    }
}

/// The derived model: every matrix of Section II and the input-affine form.
#[derive(Clone, Debug)]
pub struct DerivedModel {
    /// Which model this is.
    pub variant: Variant,
    /// The angular velocity Ω_{B/E} of the body, in the body frame.
    pub body_angular_velocity: Matrix,
    /// The velocity v_{G_b/E} of the body's centre of mass, in E.
    pub body_center_of_mass_velocity: Matrix,
    /// The energies.
    pub energies: Energies,
    /// The motors' power `τ_r (φ̇_r − α̇) + τ_l (φ̇_l − α̇)`, from the relative
    /// angular velocity of wheel and body about the axle.
    pub motor_power: Expr,
    /// The mass matrix M(q) of (5), 6×6.
    pub mass_matrix: Matrix,
    /// The velocity terms V(q, q̇) of (5), 6×1: Coriolis, centrifugal and gravity.
    pub velocity_terms: Matrix,
    /// The input matrix E(q) of (6), 6×2.
    pub input_matrix: Matrix,
    /// The constraint matrix A(q) of (7), 3×6.
    pub constraint_matrix: Matrix,
    /// The null space S(q) of (8), 6×3, with q̇ = S ν (9).
    pub null_space: Matrix,
    /// `Sᵀ M S`, 3×3, of (11).
    pub reduced_mass_matrix: Matrix,
    /// `Sᵀ E`, 3×2, of (11).
    pub reduced_input_matrix: Matrix,
    /// `Sᵀ (M Ṡ ν + V)` at q̇ = S ν, 3×1, of (11).
    pub reduced_velocity_terms: Matrix,
    /// `D_α = −R² det` of the (α̇, v) block of `Sᵀ M S`; compare (80).
    pub d_alpha: Expr,
    /// `G_α = R² (Sᵀ M S)_{θ̇θ̇}`; compare (81).
    pub g_alpha: Expr,
    /// The drift f(x) of (13), 7×1.
    pub drift: Matrix,
    /// The input vector fields g(x) of (13), 7×2, columns `[g₁, g₂]`.
    pub input_fields: Matrix,
    /// The total energy as a function of the state x.
    pub total_energy_of_state: Expr,
    /// The motors' power as a function of the state x and the inputs.
    pub motor_power_of_state: Expr,
}

/// Substitutes the constrained rates q̇ = S ν (9) into an expression of q̇.
pub fn restrict_to_constraints(null_space: &Matrix, e: &Expr) -> Result<Expr, AlgebraError> {
    let nu = Matrix::column(REDUCED_VELOCITIES.map(var).to_vec());
    let rates = null_space.mul(&nu);
    let substitution: Vec<(Var, &Expr)> = COORDINATES
        .iter()
        .enumerate()
        .map(|(i, q)| (q.rate, rates.get(i, 0)))
        .collect();
    e.substitute(&substitution)
}

impl DerivedModel {
    /// An expression of q̇ restricted to the no-slip manifold q̇ = S ν (9).
    pub fn on_constraints(&self, e: &Expr) -> Result<Expr, AlgebraError> {
        restrict_to_constraints(&self.null_space, e)
    }

    /// The rows 5–7 of f, called f₂ in (14).
    pub fn f2(&self) -> Matrix {
        self.drift.select(&[4, 5, 6], &[0])
    }

    /// The rows 5–7 of g.
    pub fn g_lower(&self) -> Matrix {
        self.input_fields.select(&[4, 5, 6], &[0, 1])
    }
}

/// The body's inertia matrix about G_b in the body frame (Section II).
fn body_inertia(variant: Variant) -> Matrix {
    let i_xz = match variant {
        Variant::Paper => Expr::zero(),
        Variant::General => var(I_XZ),
    };
    let zero = Expr::zero();
    Matrix::from_rows(vec![
        vec![var(I_XX), zero.clone(), -&i_xz],
        vec![zero.clone(), var(I_YY), zero.clone()],
        vec![-&i_xz, zero, var(I_ZZ)],
    ])
}

/// The body's centre of mass OG_b in the body frame.
fn body_center_of_mass_offset(variant: Variant) -> Matrix {
    let c_x = match variant {
        Variant::Paper => Expr::zero(),
        Variant::General => var(C_X),
    };
    Matrix::column(vec![c_x, Expr::zero(), var(C_Z)])
}

pub(crate) fn position_of_o() -> Matrix {
    Matrix::column(vec![var(X_O), var(Y_O), var(R)])
}

struct Wheel {
    rotational: Expr,
    translational: Expr,
    potential: Expr,
    contact_velocity: Matrix,
    spatial_angular_velocity: Matrix,
}

/// One wheel at `O + side · b · y_v`, turned by `spin` about the axle.
fn derive_wheel(side: i64, spin: Angle) -> Result<Wheel, DeriveError> {
    let yaw = rotation_about_z(THETA);
    let orientation = yaw.mul(&rotation_about_y(spin));
    let y_v = yaw.mul(&unit(1));
    let center = position_of_o().add(&scale(&y_v, &(&Expr::int(side) * &var(B))));
    let center_velocity = time_derivative_matrix(&center);
    let omega_in_wheel = angular_velocity_in_frame(&orientation)?;
    let spatial_angular_velocity = orientation.mul(&omega_in_wheel);
    // A wheel is a rigid body symmetric about its axle: I_wa about it, I_wd about a diameter.
    let inertia = Matrix::from_rows(vec![
        vec![var(I_WD), Expr::zero(), Expr::zero()],
        vec![Expr::zero(), var(I_WA), Expr::zero()],
        vec![Expr::zero(), Expr::zero(), var(I_WD)],
    ]);
    let half = Expr::ratio(1, 2)?;
    let rotational = &half * &dot(&omega_in_wheel, &inertia.mul(&omega_in_wheel));
    let translational = &(&half * &var(M_W)) * &dot(&center_velocity, &center_velocity);
    let potential = &(&var(M_W) * &var(G)) * center.get(2, 0);
    // The contact point is R below the wheel's centre.
    let to_contact = scale(&unit(2), &-&var(R));
    let contact_velocity = center_velocity.add(&cross(&spatial_angular_velocity, &to_contact));
    Ok(Wheel {
        rotational,
        translational,
        potential,
        contact_velocity,
        spatial_angular_velocity,
    })
}

/// Derives the model of Section II for the given variant.
pub fn derive(variant: Variant) -> Result<DerivedModel, DeriveError> {
    derive_with_energies(variant, |_| {})
}

/// Derives the model after letting `adjust` replace some of the derived energies
/// (for example with a printed formula), to prove what that replacement changes.
pub fn derive_with_energies(
    variant: Variant,
    adjust: impl FnOnce(&mut Energies),
) -> Result<DerivedModel, DeriveError> {
    let Bodies {
        energies,
        body_angular_velocity,
        body_center_of_mass_velocity,
        right,
        left,
        gear_ratio,
        y_v,
        body_spatial_angular_velocity,
    } = bodies(variant)?;
    let mut energies = energies;
    adjust(&mut energies);
    let yaw = rotation_about_z(THETA);
    let wheel_relative_rate =
        |wheel: &Wheel| relative_axle_rate(&y_v, &body_spatial_angular_velocity, wheel);
    // The input τ_i is the torque at the wheel, the gear's output. The motor
    // applies τ_i / N to its rotor, and the body the reaction; an ideal gear
    // does no work, so the motor's power is its torque on the rotor times the
    // rotor's rate relative to the body, τ_i / N · N y_v · (ω_wheel − ω_body).
    let motor_power = |tau: Var, wheel: &Wheel| -> Result<Expr, DeriveError> {
        let rotor_torque = var(tau).checked_div(&gear_ratio)?;
        Ok(&rotor_torque * &(&gear_ratio * &wheel_relative_rate(wheel)))
    };
    let motor_power = &motor_power(TAU_R, &right)? + &motor_power(TAU_L, &left)?;

    let (mass_matrix, velocity_terms) = euler_lagrange(&energies)?;
    // The generalized forces of the motors: Q_i = ∂P/∂q̇_i = (E τ)_i.
    let input_matrix = Matrix::from_fn(6, 2, |i, j| {
        motor_power.partial(COORDINATES[i].rate).partial(INPUTS[j])
    });

    let constraint_matrix = no_slip(&right, &left)?;
    let x_v = yaw.mul(&unit(0));
    let null_space = derive_null_space(&constraint_matrix, &x_v)?;
    require(
        constraint_matrix.mul(&null_space).is_zero(),
        "A(q) S(q) = 0",
    )?;

    // The reduction (11): premultiply by Sᵀ, with q̇ = S ν.
    let nu = Matrix::column(REDUCED_VELOCITIES.map(var).to_vec());
    let on_constraints = |e: &Expr| restrict_to_constraints(&null_space, e);

    let s_transpose = null_space.transpose();
    let reduced_mass_matrix = s_transpose.mul(&mass_matrix).mul(&null_space);
    let reduced_input_matrix = s_transpose.mul(&input_matrix);
    let null_space_rate = time_derivative_matrix(&null_space).try_map(on_constraints)?;
    let velocity_terms_on_constraints = velocity_terms.try_map(on_constraints)?;
    let reduced_velocity_terms = s_transpose.mul(
        &mass_matrix
            .mul(&null_space_rate)
            .mul(&nu)
            .add(&velocity_terms_on_constraints),
    );
    check_reduced_mass_matrix(&reduced_mass_matrix)?;
    let r_squared = var(R).pow(2);
    let d_alpha = -&(&r_squared * &reduced_mass_matrix.select(&[0, 1], &[0, 1]).determinant());
    let g_alpha = &r_squared * reduced_mass_matrix.get(2, 2);

    let (drift, input_fields) = state_space(
        &reduced_mass_matrix,
        &reduced_input_matrix,
        &reduced_velocity_terms,
        &null_space,
        &nu,
    )?;

    let total_energy_of_state = on_constraints(&energies.total())?;
    let motor_power_of_state = on_constraints(&motor_power)?;

    Ok(DerivedModel {
        variant,
        body_angular_velocity,
        body_center_of_mass_velocity,
        energies,
        motor_power,
        mass_matrix,
        velocity_terms,
        input_matrix,
        constraint_matrix,
        null_space,
        reduced_mass_matrix,
        reduced_input_matrix,
        reduced_velocity_terms,
        d_alpha,
        g_alpha,
        drift,
        input_fields,
        total_energy_of_state,
        motor_power_of_state,
    })
}

/// S(q)ᵀ M S(q) depends on α only (not on the position, the heading or the
/// wheels' angles), and the yaw rate decouples from (pitch rate, speed): the
/// block structure that makes D_α and G_α the determinants of (80), (81).
fn check_reduced_mass_matrix(reduced_mass_matrix: &Matrix) -> Result<(), DeriveError> {
    let free = [
        Argument::Var(X_O),
        Argument::Var(Y_O),
        Argument::Angle(THETA),
        Argument::Angle(PHI_R),
        Argument::Angle(PHI_L),
    ];
    for coordinate in free {
        require(
            reduced_mass_matrix
                .entries()
                .iter()
                .all(|e| !e.depends_on(coordinate)),
            &format!("S^T M S does not depend on {}", coordinate.name()),
        )?;
    }

    // The block structure that makes D_α and G_α the determinants of (80), (81).
    require(
        reduced_mass_matrix.get(0, 2).is_zero() && reduced_mass_matrix.get(1, 2).is_zero(),
        "S^T M S is block diagonal: the yaw rate decouples from (pitch rate, speed)",
    )?;
    Ok(())
}

/// The state-space form (12): the drift f and the input fields g of ẋ = f + g τ,
/// from ν̇ = (SᵀMS)⁻¹ (SᵀE τ − Sᵀ(M Ṡ ν + V)) and the kinematics q̇ = S ν.
fn state_space(
    reduced_mass_matrix: &Matrix,
    reduced_input_matrix: &Matrix,
    reduced_velocity_terms: &Matrix,
    null_space: &Matrix,
    nu: &Matrix,
) -> Result<(Matrix, Matrix), DeriveError> {
    let right_hand_sides = Matrix::from_fn(3, 3, |i, j| {
        if j < 2 {
            reduced_input_matrix.get(i, j).clone()
        } else {
            -reduced_velocity_terms.get(i, 0)
        }
    });
    let solution = reduced_mass_matrix.solve(&right_hand_sides)?;

    let kinematic = null_space.select(&[0, 1, 2, 3], &[0, 1, 2]).mul(nu);
    let drift = Matrix::from_fn(7, 1, |i, _| {
        if i < 4 {
            kinematic.get(i, 0).clone()
        } else {
            solution.get(i - 4, 2).clone()
        }
    });
    let input_fields = Matrix::from_fn(7, 2, |i, j| {
        if i < 4 {
            Expr::zero()
        } else {
            solution.get(i - 4, j).clone()
        }
    });
    Ok((drift, input_fields))
}

/// The robot's bodies as derived: their energies, the body's velocities,
/// the two wheels, the gear ratio and the axle.
struct Bodies {
    energies: Energies,
    body_angular_velocity: Matrix,
    body_center_of_mass_velocity: Matrix,
    right: Wheel,
    left: Wheel,
    gear_ratio: Expr,
    /// The axle's direction y_v.
    y_v: Matrix,
    /// The body's angular velocity in the ground frame.
    body_spatial_angular_velocity: Matrix,
}

/// The energies of the body, the wheels and the rotors (Section II).
fn bodies(variant: Variant) -> Result<Bodies, DeriveError> {
    let half = Expr::ratio(1, 2)?;

    // The body: orientation, angular velocity (from Rᵀ Ṙ), centre-of-mass velocity.
    let yaw = rotation_about_z(THETA);
    let body_orientation = yaw.mul(&rotation_about_y(ALPHA));
    let body_angular_velocity = angular_velocity_in_frame(&body_orientation)?;
    let center_of_mass =
        position_of_o().add(&body_orientation.mul(&body_center_of_mass_offset(variant)));
    let body_center_of_mass_velocity = time_derivative_matrix(&center_of_mass);
    let body_rotational = &half
        * &dot(
            &body_angular_velocity,
            &body_inertia(variant).mul(&body_angular_velocity),
        );
    let body_translational =
        &(&half * &var(M_B)) * &dot(&body_center_of_mass_velocity, &body_center_of_mass_velocity);
    let body_potential = &(&var(M_B) * &var(G)) * center_of_mass.get(2, 0);

    // The wheels: right at O − b y_v, left at O + b y_v.
    let right = derive_wheel(-1, PHI_R)?;
    let left = derive_wheel(1, PHI_L)?;

    // The motors: each rotor is fixed in the body with its axis along the
    // axle y_v and turns relative to the body N times as fast as its wheel,
    // at the relative rate N y_v · (ω_wheel − ω_body). Its absolute rate about
    // its axis is y_v · ω_body plus that relative rate. The paper model has no
    // rotor (J_r = 0) and drives its wheels directly (N = 1).
    let y_v = yaw.mul(&unit(1));
    let body_spatial_angular_velocity = body_orientation.mul(&body_angular_velocity);
    let (rotor_inertia, gear_ratio) = match variant {
        Variant::Paper => (Expr::zero(), Expr::one()),
        Variant::General => (var(ROTOR_INERTIA), var(GEAR_RATIO)),
    };
    let body_axle_rate = dot(&y_v, &body_spatial_angular_velocity);
    let wheel_relative_rate =
        |wheel: &Wheel| relative_axle_rate(&y_v, &body_spatial_angular_velocity, wheel);
    let rotor_energy = |wheel: &Wheel| {
        let rotor_rate = &body_axle_rate + &(&gear_ratio * &wheel_relative_rate(wheel));
        &(&half * &rotor_inertia) * &rotor_rate.pow(2)
    };
    let energies = Energies {
        body_rotational,
        body_translational,
        wheels_rotational: &right.rotational + &left.rotational,
        wheels_translational: &right.translational + &left.translational,
        body_potential,
        wheels_potential: &right.potential + &left.potential,
        rotors_rotational: &rotor_energy(&right) + &rotor_energy(&left),
    };
    Ok(Bodies {
        energies,
        body_angular_velocity,
        body_center_of_mass_velocity,
        right,
        left,
        gear_ratio,
        y_v,
        body_spatial_angular_velocity,
    })
}

/// A wheel's rate about the axle y_v relative to the body,
/// y_v · (ω_wheel − ω_body), both angular velocities in the ground frame.
fn relative_axle_rate(y_v: &Matrix, body_spatial_angular_velocity: &Matrix, wheel: &Wheel) -> Expr {
    dot(
        y_v,
        &wheel
            .spatial_angular_velocity
            .sub(body_spatial_angular_velocity),
    )
}

/// Euler–Lagrange: d/dt ∂L/∂q̇ − ∂L/∂q = M q̈ + V, with M(q) and V(q, q̇)
/// read off the Lagrangian and the identity proven.
fn euler_lagrange(energies: &Energies) -> Result<(Matrix, Matrix), DeriveError> {
    let lagrangian = energies.lagrangian();
    let momenta: Vec<Expr> = COORDINATES
        .iter()
        .map(|q| lagrangian.partial(q.rate))
        .collect();
    let mass_matrix = Matrix::from_fn(6, 6, |i, j| momenta[i].partial(COORDINATES[j].rate));
    let mut velocity_terms = Matrix::zeros(6, 1);
    for (i, q) in COORDINATES.iter().enumerate() {
        let mut sum = -&lagrangian.partial(q.position);
        for p in COORDINATES {
            let mixed = momenta[i].partial(p.position);
            if !mixed.is_zero() {
                sum = &sum + &(&mixed * &var(p.rate));
            }
        }
        velocity_terms.set(i, 0, sum);
    }
    require(mass_matrix.is_symmetric(), "M(q) is symmetric")?;
    for (i, q) in COORDINATES.iter().enumerate() {
        let euler_lagrange = &time_derivative(&momenta[i]) - &lagrangian.partial(q.position);
        let mut affine = velocity_terms.get(i, 0).clone();
        for (j, p) in COORDINATES.iter().enumerate() {
            affine = &affine + &(mass_matrix.get(i, j) * &var(p.acceleration));
        }
        require(
            euler_lagrange.equals(&affine),
            "the Euler-Lagrange equations equal M q'' + V",
        )?;
    }

    Ok((mass_matrix, velocity_terms))
}

/// No slip: the contact points have zero velocity. Along y_v (lateral) both
/// wheels give the same constraint; along x_v each wheel gives one. Returns
/// A(q) of A(q) q̇ = 0.
fn no_slip(right: &Wheel, left: &Wheel) -> Result<Matrix, DeriveError> {
    let yaw = rotation_about_z(THETA);
    let y_v = yaw.mul(&unit(1));
    let x_v = yaw.mul(&unit(0));
    let lateral_right = dot(&y_v, &right.contact_velocity);
    let lateral_left = dot(&y_v, &left.contact_velocity);
    require(
        lateral_right.equals(&lateral_left),
        "both wheels give one lateral constraint",
    )?;
    let vertical = dot(&unit(2), &right.contact_velocity);
    require(
        vertical.is_zero(),
        "the contact points do not move vertically",
    )?;
    let constraints = [
        lateral_right,
        dot(&x_v, &right.contact_velocity),
        dot(&x_v, &left.contact_velocity),
    ];
    Ok(Matrix::from_fn(3, 6, |i, j| {
        constraints[i].partial(COORDINATES[j].rate)
    }))
}

/// Solves the constraints for q̇ given ν = (α̇, v, θ̇), where v is the speed of O
/// along x_v: the unknowns are (ẋ_o, ẏ_o, φ̇_r, φ̇_l), and S_ij = ∂q̇_i/∂ν_j.
fn derive_null_space(constraint_matrix: &Matrix, x_v: &Matrix) -> Result<Matrix, DeriveError> {
    let rates = Matrix::column(COORDINATES.map(|q| var(q.rate)).to_vec());
    let constraint_values = constraint_matrix.mul(&rates);
    let velocity_of_o = Matrix::column(vec![var(X_O_DOT), var(Y_O_DOT), Expr::zero()]);
    let heading_speed_definition = &dot(x_v, &velocity_of_o) - &var(V);
    let equations: Vec<Expr> = (0..3)
        .map(|i| constraint_values.get(i, 0).clone())
        .chain(std::iter::once(heading_speed_definition))
        .collect();
    let unknowns = [X_O_DOT, Y_O_DOT, PHI_R_DOT, PHI_L_DOT];
    let coefficients = Matrix::from_fn(4, 4, |i, j| equations[i].partial(unknowns[j]));
    let mut known_part = Matrix::zeros(4, 1);
    let zero = Expr::zero();
    let replacements: Vec<(Var, &Expr)> = unknowns.iter().map(|u| (*u, &zero)).collect();
    for (i, equation) in equations.iter().enumerate() {
        known_part.set(i, 0, -&equation.substitute(&replacements)?);
    }
    let solved = coefficients.solve(&known_part)?;
    let mut null_space = Matrix::zeros(6, 3);
    for (i, q) in COORDINATES.iter().enumerate() {
        let rate = match unknowns.iter().position(|u| *u == q.rate) {
            Some(k) => solved.get(k, 0).clone(),
            None => var(q.rate),
        };
        for (j, n) in REDUCED_VELOCITIES.iter().enumerate() {
            null_space.set(i, j, rate.partial(*n));
        }
    }
    Ok(null_space)
}

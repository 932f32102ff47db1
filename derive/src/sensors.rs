//! The sensors' measurement model, derived like the dynamics: an IMU fixed to
//! the body and the wheel encoders.
//!
//! The IMU sits at `OP = (d_x, 0, d_z)` in the body frame B (x forward, y along
//! the axle toward the left wheel, z along the body from O). Its gyro reads the
//! body's angular velocity in B, the vector of `Rᵀ Ṙ` already derived for the
//! kinetic energy. Its accelerometer reads the specific force at P in B,
//! `Rᵀ (d²P/dt² − g⃗)` with `g⃗ = (0, 0, −g)` in E: the position
//! `P = O + R (d_x, 0, d_z)` is differentiated twice in time through every
//! coordinate of q, then restricted to the no-slip manifold, q̇ = S ν and
//! q̈ = S ν̇ + Ṡ ν. The result depends on the state and on the reduced
//! accelerations ν̇ = (α̈, v̇, θ̈), through which the torques enter; substituting
//! ν̇ = f₂(x) + g(x) u gives h(x, u).
//!
//! The encoders count each wheel's angle relative to the body, φ − α; their
//! rates on the manifold are the rows of S for φ_r, φ_l minus the row for α.

use crate::algebra::{AlgebraError, Expr};
use crate::error::{require, DeriveError};
use crate::kinematics::{rotation_about_y, rotation_about_z, time_derivative_matrix};
use crate::matrix::Matrix;
use crate::model::{position_of_o, restrict_to_constraints, DerivedModel};
use crate::variables::{
    Argument, Var, ALPHA, ALPHA_DOT, COORDINATES, D_X, D_Z, G, INPUTS, PHI_L_DOT, PHI_R_DOT,
    REDUCED_ACCELERATIONS, REDUCED_VELOCITIES, THETA, X_O, Y_O,
};

/// The measurement model of the IMU and the encoders.
#[derive(Clone, Debug)]
pub struct SensorModel {
    /// The gyro's reading, the body's angular velocity in B (rad/s), 3×1, a
    /// function of α, α̇ and θ̇.
    pub angular_velocity: Matrix,
    /// The accelerometer's reading, the specific force at the mount in B
    /// (m/s²), 3×1, a function of the state, of ν̇ = (α̈, v̇, θ̈)
    /// ([`REDUCED_ACCELERATIONS`]), of the mount (d_x, d_z) and of g.
    pub specific_force: Matrix,
    /// The encoders' rates (φ̇_r − α̇, φ̇_l − α̇), rad/s, 2×1, functions of ν.
    pub encoder_rates: Matrix,
}

fn var(variable: Var) -> Expr {
    Expr::var(variable)
}

/// Substitutes q̈ = S ν̇ + Ṡ ν, then q̇ = S ν, into an expression of q, q̇, q̈.
pub fn restrict_motion(model: &DerivedModel, e: &Expr) -> Result<Expr, AlgebraError> {
    let nu = Matrix::column(REDUCED_VELOCITIES.map(var).to_vec());
    let nu_dot = Matrix::column(REDUCED_ACCELERATIONS.map(var).to_vec());
    let s = &model.null_space;
    let accelerations = s.mul(&nu_dot).add(&time_derivative_matrix(s).mul(&nu));
    let substitution: Vec<(Var, &Expr)> = COORDINATES
        .iter()
        .enumerate()
        .map(|(i, q)| (q.acceleration, accelerations.get(i, 0)))
        .collect();
    restrict_to_constraints(s, &e.substitute(&substitution)?)
}

/// Derives the measurement model of the IMU at (d_x, 0, d_z) and of the
/// encoders for a derived model (the body's kinematics are the same for
/// both variants; the dynamics enter only through ν̇).
pub fn derive_sensors(model: &DerivedModel) -> Result<SensorModel, DeriveError> {
    let orientation = rotation_about_z(THETA).mul(&rotation_about_y(ALPHA));
    let mount = Matrix::column(vec![var(D_X), Expr::zero(), var(D_Z)]);
    let position = position_of_o().add(&orientation.mul(&mount));
    let acceleration = time_derivative_matrix(&time_derivative_matrix(&position));
    let gravity = Matrix::column(vec![Expr::zero(), Expr::zero(), -&var(G)]);
    let specific_force_in_e = acceleration.sub(&gravity);
    let specific_force = orientation
        .transpose()
        .mul(&specific_force_in_e)
        .try_map(|e| restrict_motion(model, e))?;
    let angular_velocity = model
        .body_angular_velocity
        .try_map(|e| restrict_to_constraints(&model.null_space, e))?;
    let heading_free = [
        Argument::Var(X_O),
        Argument::Var(Y_O),
        Argument::Angle(THETA),
    ];
    for entry in specific_force
        .entries()
        .iter()
        .chain(angular_velocity.entries())
    {
        for argument in heading_free {
            require(
                !entry.depends_on(argument),
                &format!(
                    "the IMU's reading in the body frame does not depend on {}",
                    argument.name()
                ),
            )?;
        }
    }
    let relative = |wheel: Var| -> Result<Expr, AlgebraError> {
        restrict_to_constraints(&model.null_space, &(&var(wheel) - &var(ALPHA_DOT)))
    };
    let encoder_rates = Matrix::column(vec![relative(PHI_R_DOT)?, relative(PHI_L_DOT)?]);
    Ok(SensorModel {
        angular_velocity,
        specific_force,
        encoder_rates,
    })
}

/// Substitutes the dynamics ν̇ = f₂(x) + g(x) u of (13) into an expression
/// of the reduced accelerations: h(x, ν̇) becomes h(x, u).
pub fn with_dynamics(model: &DerivedModel, e: &Expr) -> Result<Expr, AlgebraError> {
    let accelerations: Vec<Expr> = (0..3)
        .map(|i| {
            let mut entry = model.drift.get(4 + i, 0).clone();
            for (j, input) in INPUTS.iter().enumerate() {
                entry = &entry + &(model.input_fields.get(4 + i, j) * &var(*input));
            }
            entry
        })
        .collect();
    let substitution: Vec<(Var, &Expr)> = REDUCED_ACCELERATIONS
        .iter()
        .zip(&accelerations)
        .map(|(v, e)| (*v, e))
        .collect();
    e.substitute(&substitution)
}

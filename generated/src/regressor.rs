//! The regressor of the general model, for identification: the reduced
//! equations (11) with the axle friction are linear in 13 standard
//! parameters π, `Y(x, ν̇) π = Sᵀ E τ` exactly (`wip_derive::regressor`
//! derives Y and proves the identity; `VERIFICATION.md` lists the base
//! parameters). A firmware can run recursive least squares on board with it:
//! no allocation, bounded work per call.
//!
//! With a voltage drive the same identity holds with π divided by the motors'
//! gain N k_t/R_m and the viscous friction c_v replaced by
//! c_v + N² k_t k_e/R_m, and τ replaced by the volts.
//!
//! The columns depend on r, b, g and N only (the parameters a builder
//! measures with a ruler and reads off the gear); every other field of
//! `Params` is ignored by [`regressor`].

use nalgebra::{SMatrix, SVector};

use crate::gen::general::{kernels, Params};
use crate::gen::paper::state;
use crate::real::Real;
use crate::runtime::State;

/// The number of standard parameters, the regressor's columns.
pub const PARAMETER_COUNT: usize = 13;

/// The number of exact dependencies among the columns with nothing known
/// (the rows of [`null_space`]).
pub const DEPENDENCY_COUNT: usize = 3;

/// One standard parameter: its key, unit and meaning.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StandardParameter {
    /// Its key (`h_z`, `i_yy_o`, …; `m_b`, `i_wa`, … as in a robot file).
    pub key: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// What it is, in physical parameters.
    pub meaning: &'static str,
}

/// The standard parameters, in column order.
pub const PARAMETERS: [StandardParameter; PARAMETER_COUNT] = [
    StandardParameter {
        key: "h_z",
        unit: "kg m",
        meaning: "m_b c_z, the body's first moment about the axle, up the body",
    },
    StandardParameter {
        key: "i_yy_o",
        unit: "kg m^2",
        meaning: "i_yy + m_b (c_x^2 + c_z^2), the body's inertia about the axle",
    },
    StandardParameter {
        key: "i_zz_o",
        unit: "kg m^2",
        meaning: "i_zz + m_b c_x^2, the body's inertia about O's z axis",
    },
    StandardParameter {
        key: "i_xx_o",
        unit: "kg m^2",
        meaning: "i_xx + m_b c_z^2, the body's inertia about O's x axis",
    },
    StandardParameter {
        key: "h_x",
        unit: "kg m",
        meaning: "m_b c_x, the body's first moment about the axle, forward",
    },
    StandardParameter {
        key: "i_xz_o",
        unit: "kg m^2",
        meaning: "i_xz + m_b c_x c_z, the body's product of inertia about O",
    },
    StandardParameter {
        key: "m_b",
        unit: "kg",
        meaning: "the body's mass",
    },
    StandardParameter {
        key: "m_w",
        unit: "kg",
        meaning: "a wheel's mass",
    },
    StandardParameter {
        key: "i_wa",
        unit: "kg m^2",
        meaning: "a wheel's inertia about its axle",
    },
    StandardParameter {
        key: "i_wd",
        unit: "kg m^2",
        meaning: "a wheel's inertia about a diameter",
    },
    StandardParameter {
        key: "rotor_inertia",
        unit: "kg m^2",
        meaning: "a motor rotor's inertia about its axis",
    },
    StandardParameter {
        key: "viscous",
        unit: "N m s/rad",
        meaning: "each axle's viscous friction c_v",
    },
    StandardParameter {
        key: "coulomb",
        unit: "N m",
        meaning: "each axle's Coulomb friction c_c",
    },
];

/// The index of each standard parameter's column.
pub mod column {
    /// h_z = m_b c_z.
    pub const H_Z: usize = 0;
    /// i_yy + m_b (c_x² + c_z²).
    pub const I_YY_O: usize = 1;
    /// i_zz + m_b c_x².
    pub const I_ZZ_O: usize = 2;
    /// i_xx + m_b c_z².
    pub const I_XX_O: usize = 3;
    /// h_x = m_b c_x.
    pub const H_X: usize = 4;
    /// i_xz + m_b c_x c_z.
    pub const I_XZ_O: usize = 5;
    /// m_b.
    pub const M_B: usize = 6;
    /// m_w.
    pub const M_W: usize = 7;
    /// i_wa.
    pub const I_WA: usize = 8;
    /// i_wd.
    pub const I_WD: usize = 9;
    /// J_r.
    pub const ROTOR_INERTIA: usize = 10;
    /// c_v.
    pub const VISCOUS: usize = 11;
    /// c_c.
    pub const COULOMB: usize = 12;
}

/// The regressor at one sample: `columns · π = input · u`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RegressorRows<T: Real = f64> {
    /// Y, rows (pitch, speed, yaw), one column per standard parameter.
    pub columns: SMatrix<T, 3, PARAMETER_COUNT>,
    /// Sᵀ E, the torques' (or volts') coefficients.
    pub input: SMatrix<T, 3, 2>,
}

/// The regressor at the state x, the reduced accelerations
/// `acceleration` = (α̈, v̇, θ̈) and the Coulomb friction's smooth signs of the
/// wheels' relative rates `friction_signs` (in [−1, 1]).
#[must_use]
pub fn regressor<T: Real>(
    p: &Params<T>,
    x: &State<T>,
    acceleration: &[T; 3],
    friction_signs: &[T; 2],
) -> RegressorRows<T> {
    let (sin_alpha, cos_alpha) = crate::runtime::sin_cos(x[state::PITCH]);
    let o = kernels::regressor(
        p,
        sin_alpha,
        cos_alpha,
        x[state::PITCH_RATE],
        x[state::SPEED],
        x[state::YAW_RATE],
        acceleration[0],
        acceleration[1],
        acceleration[2],
        friction_signs[0],
        friction_signs[1],
    );
    RegressorRows {
        columns: SMatrix::from_row_slice(&o[..3 * PARAMETER_COUNT]),
        input: SMatrix::from_row_slice(&o[3 * PARAMETER_COUNT..]),
    }
}

/// The regressor in momentum form at one sample: along every motion,
/// `Y(x, ν̇) = d/dt momentum + rest`, so that a regression that filters both
/// (and the input side alike) needs no acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MomentumRows<T: Real = f64> {
    /// P = M(α) ν: the generalized momentum's columns.
    pub momentum: SMatrix<T, 3, PARAMETER_COUNT>,
    /// Q = Y(x, 0) − α̇ dP/dα.
    pub rest: SMatrix<T, 3, PARAMETER_COUNT>,
}

/// The regressor in momentum form at the state x with the Coulomb
/// friction's smooth signs `friction_signs`.
#[must_use]
pub fn momentum_regressor<T: Real>(
    p: &Params<T>,
    x: &State<T>,
    friction_signs: &[T; 2],
) -> MomentumRows<T> {
    let (sin_alpha, cos_alpha) = crate::runtime::sin_cos(x[state::PITCH]);
    let o = kernels::momentum_regressor(
        p,
        sin_alpha,
        cos_alpha,
        x[state::PITCH_RATE],
        x[state::SPEED],
        x[state::YAW_RATE],
        friction_signs[0],
        friction_signs[1],
    );
    MomentumRows {
        momentum: SMatrix::from_row_slice(&o[..3 * PARAMETER_COUNT]),
        rest: SMatrix::from_row_slice(&o[3 * PARAMETER_COUNT..]),
    }
}

/// The exact dependencies among the columns with nothing known, one row n
/// per dependent column (m_w, i_wa, i_wd): `Y n = 0` at every state. With a
/// set of known parameters, the unidentifiable directions are the
/// combinations of these rows that vanish on the known columns.
#[must_use]
pub fn null_space<T: Real>(p: &Params<T>) -> SMatrix<T, DEPENDENCY_COUNT, PARAMETER_COUNT> {
    SMatrix::from_row_slice(&kernels::regressor_null_space(p))
}

/// The standard parameters of a robot with the axle friction (c_v, c_c).
#[must_use]
pub fn standard_parameters<T: Real>(
    p: &Params<T>,
    viscous: T,
    coulomb: T,
) -> SVector<T, PARAMETER_COUNT> {
    let m = p.m_b;
    let mut pi = SVector::<T, PARAMETER_COUNT>::zeros();
    pi[column::H_Z] = m * p.c_z;
    pi[column::I_YY_O] = p.i_yy + m * (p.c_x * p.c_x + p.c_z * p.c_z);
    pi[column::I_ZZ_O] = p.i_zz + m * p.c_x * p.c_x;
    pi[column::I_XX_O] = p.i_xx + m * p.c_z * p.c_z;
    pi[column::H_X] = m * p.c_x;
    pi[column::I_XZ_O] = p.i_xz + m * p.c_x * p.c_z;
    pi[column::M_B] = m;
    pi[column::M_W] = p.m_w;
    pi[column::I_WA] = p.i_wa;
    pi[column::I_WD] = p.i_wd;
    pi[column::ROTOR_INERTIA] = p.rotor_inertia;
    pi[column::VISCOUS] = viscous;
    pi[column::COULOMB] = coulomb;
    pi
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::general::Model;

    fn robot() -> Params {
        Params {
            m_b: 0.32,
            m_w: 0.02,
            r: 0.04,
            c_z: 0.045,
            b: 0.05,
            i_xx: 9.23e-4,
            i_yy: 6.96e-4,
            i_zz: 4.19e-4,
            i_wa: 2.24e-5,
            i_wd: 1.12e-5,
            g: 9.81,
            c_x: 0.004,
            i_xz: 1.0e-5,
            rotor_inertia: 2.0e-8,
            gear_ratio: 110.25,
        }
    }

    #[test]
    fn the_momentum_form_differentiated_along_a_motion_is_the_regressor() {
        let p = robot();
        let signs = [0.4, -0.8];
        // An arbitrary smooth motion: (α, α̇, v, θ̇) and their rates.
        let motion = |t: f64| {
            let x = State::from_column_slice(&[
                0.0,
                0.0,
                0.0,
                0.3 * (2.0 * t).sin(),
                0.6 * (2.0 * t).cos(),
                0.5 * (1.3 * t).cos(),
                0.4 * (0.7 * t).sin(),
            ]);
            let acceleration = [
                -1.2 * (2.0 * t).sin(),
                -0.65 * (1.3 * t).sin(),
                0.28 * (0.7 * t).cos(),
            ];
            (x, acceleration)
        };
        for t in [0.1, 0.4, 1.7] {
            let (x, acceleration) = motion(t);
            let h = 1e-5;
            let momentum = |t: f64| momentum_regressor(&p, &motion(t).0, &signs).momentum;
            let derived = (momentum(t + h) - momentum(t - h)) / (2.0 * h)
                + momentum_regressor(&p, &x, &signs).rest;
            let direct = regressor(&p, &x, &acceleration, &signs).columns;
            let error = (derived - direct).amax();
            assert!(error < 1e-7 * (1.0 + direct.amax()), "t = {t}: {error}");
        }
    }

    #[test]
    fn the_regressor_times_the_standard_parameters_gives_the_dynamics_torques() {
        let p = robot();
        let model = Model::new(&p).unwrap();
        let (viscous, coulomb) = (2.0e-3, 1.0e-3);
        let pi = standard_parameters(&p, viscous, coulomb);
        let x = State::from_column_slice(&[0.3, -0.2, 0.4, 0.21, -0.7, 0.45, 0.9]);
        let u = crate::Torques::new(0.05, -0.03);
        let rates = model.axle_rates(&x);
        let signs = [(rates[0] / 0.1).tanh(), (rates[1] / 0.1).tanh()];
        // The plant's acceleration with the friction acting as a torque at the axles.
        let friction = -rates * viscous - crate::Torques::new(signs[0], signs[1]) * coulomb;
        let derivative = model.state_derivative(&x, &(u + friction));
        let acceleration = [derivative[4], derivative[5], derivative[6]];
        let rows = regressor(&p, &x, &acceleration, &signs);
        let residual = rows.columns * pi - rows.input * u;
        assert!(residual.norm() < 1e-12, "Y pi - S^T E u = {residual}");
        // Every exact dependency is one: Y n = 0.
        let n = null_space(&p);
        let dependent = rows.columns * n.transpose();
        assert!(dependent.norm() < 1e-12, "Y n = {dependent}");
    }
}

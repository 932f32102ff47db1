//! The general model: the body's centre of mass at OG_b = (c_x, 0, c_z) in
//! the body frame, a product of inertia I_xz, and at each wheel a motor whose
//! rotor (axial inertia J_r, fixed in the body along the axle) drives the
//! wheel through a gear of ratio N; the paper model is c_x = I_xz = J_r = 0,
//! N = 1. The rotor turns at α̇ + N (φ̇ − α̇), so it adds N² J_r to the wheels'
//! inertia and also couples the pitch to the wheels: g₁\[5\] gains 2 J_r N and
//! g₁\[6\] gains −2 R J_r (1 − N) (VERIFICATION.md, `general.V.*`). The input
//! is still the torque at the wheel, so E of (6) is unchanged.
//!
//! The same functions as the crate root, derived and verified the same way
//! (`general.*` in VERIFICATION.md). What changes: with c_x ≠ 0 the body
//! balances at the pitch [`upright_pitch`] (tan α = −c_x/c_z), not at
//! α = 0; the feedback (23) and the maps (33)–(34) still linearize θ and α
//! exactly (g₁ and g₂ keep the form (24)–(25)), but g₁\[5\] and g₁\[6\] gain
//! terms in c_x sin α and I_xz, and f_ss (61) is no longer odd in α nor zero
//! at α = 0 (it is zero at the upright pitch), so the controllers' use of
//! f_ss(0) = 0 does not carry over unchanged.
//!
//! The parameters, the functions and [`Model`] are emitted (`src/gen/general/`);
//! this file is written by hand.

pub use crate::gen::general::*;
use crate::real::Real;

/// The pitch at which the centre of mass is straight above the axle,
/// tan α = −c_x/c_z: the upright equilibrium of the general model.
#[must_use]
pub fn upright_pitch<T: Real>(p: &Params<T>) -> T {
    crate::runtime::upright_pitch(p.c_x, p.c_z)
}

impl<T: Real> crate::AnyModel<T> {
    /// The model for `p`: the paper's [`crate::Model`] when `p` has none of
    /// the general model's extras (c_x = I_xz = J_r = 0, N = 1), so that such
    /// a robot computes exactly what the paper model computes, and the
    /// general [`Model`] otherwise.
    pub fn new(p: &Params<T>) -> Result<crate::AnyModel<T>, crate::ParamError> {
        p.validate()?;
        if is_paper_model(p) {
            Ok(crate::AnyModel::Paper(crate::Model::new(&p.paper())?))
        } else {
            Ok(crate::AnyModel::General(Model::new(p)?))
        }
    }
}

/// Whether `p` is the paper model's case: c_x = I_xz = J_r = 0 and N = 1.
#[must_use]
pub fn is_paper_model<T: Real>(p: &Params<T>) -> bool {
    p.c_x == T::zero()
        && p.i_xz == T::zero()
        && p.rotor_inertia == T::zero()
        && p.gear_ratio == T::one()
}

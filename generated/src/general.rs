//! The general model: the body's centre of mass at OG_b = (c_x, 0, c_z) in
//! the body frame and a product of inertia I_xz, both zero in the paper.
//!
//! The same functions as the crate root, derived and verified the same way
//! (`general.*` in VERIFICATION.md). What changes: with c_x ≠ 0 the body
//! balances at the pitch [`upright_pitch`] (tan α = −c_x/c_z), not at
//! α = 0; the feedback (23) and the maps (33)–(34) still linearize θ and α
//! exactly (g₁ and g₂ keep the form (24)–(25)), but g₁[5] and g₁[6] gain
//! terms in c_x sin α and I_xz, and f_ss (61) is no longer odd in α nor zero
//! at α = 0 (it is zero at the upright pitch), so the controllers' use of
//! f_ss(0) = 0 does not carry over unchanged.
//!
//! The parameters, the functions and [`Model`] are emitted (`src/gen/general/`);
//! this file is written by hand.

pub use crate::gen::general::*;

/// The pitch at which the centre of mass is straight above the axle,
/// tan α = −c_x/c_z: the upright equilibrium of the general model.
#[must_use]
pub fn upright_pitch(p: &Params) -> f64 {
    libm::atan2(-p.c_x, p.c_z)
}

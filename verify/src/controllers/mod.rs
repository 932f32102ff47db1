//! Sections V and VI: the algebra of the paper's controllers. The lower-level
//! laws (50) and (79), the velocity controller's Lyapunov function (51)–(58),
//! the polar kinematics (59)–(60), Proposition 1 (62)–(73) and Proposition 2
//! (74)–(78), with every sentence that states a property of them (a sign, a
//! bound, a limit, a maximum).
//!
//! Each check is exact: an identity in the canonical form (modulo
//! sin² + cos² = 1 for θ, α and the polar angle φ), or a polynomial whose
//! coefficients all have one sign. Quantities that the paper keeps abstract
//! stay symbols: the value f_ss of the steady acceleration in (51)–(58), the
//! partial derivatives V_ρ, V_φ, V_θ of a general potential V_Σ in
//! Proposition 1, ξ = cos(θ − φ) in (77)–(78). Where a claim needs the sign of
//! f_ss, it is taken from the derived f_ss of (49) (the property (55)).
//!
//! - `context`: the shared symbols and algebra, computed once;
//! - `velocity`: Section V's checks;
//! - `position`: Section VI's checks.

mod context;
mod position;
mod velocity;

use wip_derive::feedback::Feedback;
use wip_derive::{AlgebraError, DerivedModel};

use crate::check::{run_table, Check};
use context::Context;
use position::{
    eq59_60_polar, eq62_66_proposition_1, eq63_with_74, eq64_71_73_invariance,
    eq67_69_proposition_1, eq74_lower_bound, eq75_76_gradients, eq78_critical_point,
    eq79_lower_level, gain_condition, rest_points_of_74, xi_m_for_sigma_2, xi_m_outside,
    zero_speed_gain_feasible,
};
use velocity::{eq50_lower_level, eq51_53_lyapunov, eq54_55_57_law_and_sign, eq56_58_limit};

/// The checks of Sections V and VI, one function per equation (or per sentence that states a property), in the order of `verification.json`.
const EQUATIONS: [Equations; 18] = [
    eq50_lower_level,
    eq79_lower_level,
    eq51_53_lyapunov,
    eq54_55_57_law_and_sign,
    eq56_58_limit,
    eq59_60_polar,
    eq62_66_proposition_1,
    eq67_69_proposition_1,
    eq64_71_73_invariance,
    eq74_lower_bound,
    eq75_76_gradients,
    rest_points_of_74,
    eq63_with_74,
    eq78_critical_point,
    xi_m_outside,
    xi_m_for_sigma_2,
    gain_condition,
    zero_speed_gain_feasible,
];

type Equations = fn(&Context<'_>) -> Result<Vec<Check>, AlgebraError>;

/// Every check of the controllers of Sections V and VI.
pub fn checks(model: &DerivedModel, feedback: &Feedback) -> Result<Vec<Check>, AlgebraError> {
    run_table(&Context::new(model, feedback)?, &EQUATIONS)
}

//! `wip-verify`: the paper's claims checked exactly against the derivation.
//!
//! - [`paper`]: the expressions transcribed as printed, keyed by equation.
//! - [`check`]: `Check` and its `Verdict` (matches, matches-under-convention,
//!   holds-for-physical-robots, differs, ocr, fails); `compare` decides a verdict exactly.
//! - [`section2`]: (2), (3), (6)–(8), (13), (15), (80)–(89).
//! - [`section3`]: (23)–(31): brackets, zero patterns, exact ranks, r_i, K_j,
//!   relative degrees.
//! - [`section4`]: (32)–(45): the feedback to (w₁, w₂), the coordinates φ_i,
//!   z = T(x) and the Jacobian's determinant, the transformed dynamics.
//! - [`section5`]: (46)–(49), (55), (56), (61), the signs of g₁\[5\], g₁\[6\].
//! - [`controllers`]: (50)–(79): the lower-level laws, the Lyapunov algebra of
//!   the velocity controller, the polar kinematics and Propositions 1 and 2.
//! - [`general`]: the Section III–IV checks on the general model (c_x, I_xz).
//! - [`regressor`]: the regressor of the reduced equations and its base parameters.
//! - [`sensors`]: the IMU's and the encoders' measurement model (`sensors.*`).
//! - [`prose`]: every sentence of Sections II–VI, the appendix, the captions
//!   and the tables, with its checks (`prose.*`) or why it has none.
//! - [`prerequisites`]: the exact checks `cargo xtask regenerate` runs first.
//! - [`report`]: `verification.json` and `VERIFICATION.md`.

pub mod check;
pub mod controllers;
pub mod general;
pub mod linearization;
pub mod motors;
pub mod paper;
pub mod parking;
pub mod prerequisites;
pub mod prose;
pub mod regressor;
pub mod report;
pub mod robot;
pub mod section2;
pub mod section3;
pub mod section4;
pub mod section5;
pub mod sensors;

use wip_derive::feedback::{derive_feedback, Feedback};
use wip_derive::{derive, DerivedModel, Variant};

pub use check::{Check, Method, Verdict};
pub use section3::LieSummary;

/// The results of the whole verification.
#[derive(Clone, Debug)]
pub struct Verification {
    /// Every check, in the order of the paper.
    pub checks: Vec<Check>,
    /// The Lie-algebraic summary.
    pub lie: LieSummary,
    /// The linearizations and their controllability.
    pub linearization: linearization::LinearizationSummary,
    /// The regressor's base parameters and identifiability, as the report's section.
    pub regressor: String,
}

impl Verification {
    /// The checks that the generated code or the controllers rely on and that failed.
    pub fn failed_requirements(&self) -> Vec<&Check> {
        self.checks
            .iter()
            .filter(|c| c.required && c.verdict == Verdict::Fails)
            .collect()
    }
}

/// Runs every check on a derived paper model and its feedback maps.
pub fn verify_model(model: &DerivedModel, feedback: &Feedback) -> Result<Verification, String> {
    let mut checks =
        section2::checks(model).map_err(|e| format!("Section II checks cannot run: {e}"))?;
    let (lie_checks, lie) = section3::checks(model, feedback)
        .map_err(|e| format!("Section III checks cannot run: {e}"))?;
    checks.extend(lie_checks);
    checks.extend(
        section4::checks(model, feedback)
            .map_err(|e| format!("Section IV checks cannot run: {e}"))?,
    );
    checks.extend(
        section5::checks(model, feedback)
            .map_err(|e| format!("Section V-VI checks cannot run: {e}"))?,
    );
    checks.extend(
        controllers::checks(model, feedback)
            .map_err(|e| format!("the Section V-VI controller checks cannot run: {e}"))?,
    );
    checks.extend(
        parking::checks().map_err(|e| format!("the parking law's checks cannot run: {e}"))?,
    );
    checks.extend(sensors::checks(model)?);
    checks.extend(prose::model::checks(model, feedback)?);
    checks.extend(prose::text::checks(&lie)?);
    let linearization = linearization::summarize(model)
        .map_err(|e| format!("the linearization cannot be checked: {e}"))?;
    Ok(Verification {
        checks,
        lie,
        linearization,
        regressor: String::new(),
    })
}

/// Runs every check on the paper model and its feedback maps, the figures'
/// claims on the simulator's runs, then the Section II–VI checks on the
/// general model (ids `general.*`, never required).
pub fn verify_models(
    paper: &DerivedModel,
    feedback: &Feedback,
    general: &DerivedModel,
) -> Result<Verification, String> {
    let mut verification = verify_model(paper, feedback)?;
    verification
        .checks
        .extend(prose::figures::checks(feedback)?);
    verification.checks.extend(general::checks(general)?);
    verification.checks.extend(motors::checks(general)?);
    let (checks, text) = regressor::checks(paper, general)?;
    verification.checks.extend(checks);
    verification.regressor = text;
    Ok(verification)
}

/// Derives both models, then runs every check.
pub fn verify() -> Result<Verification, String> {
    let model = derive(Variant::Paper).map_err(|e| format!("deriving the paper model: {e}"))?;
    let feedback =
        derive_feedback(&model).map_err(|e| format!("deriving the feedback maps: {e}"))?;
    let general =
        derive(Variant::General).map_err(|e| format!("deriving the general model: {e}"))?;
    verify_models(&model, &feedback, &general)
}

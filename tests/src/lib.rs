//! Shared helpers of the integration tests.
//!
//! Symbolica without a license key allows one Symbolica thread per user at a
//! time; a second concurrent one aborts the process. Every test that touches it
//! holds [`symbolica_lock`], which also waits for the thread of the last
//! test that held it to end, so that its uses never overlap while the harness
//! runs the other tests (the numeric oracles, the property tests) on other
//! threads; cargo runs test binaries one after another.
//!
//! The models are derived once per test binary ([`paper`], [`general`] and
//! their feedback maps), under the lock, and shared by every test that reads
//! them; a test that mutates a model mutates its own clone.

pub mod before_rotors;
pub mod numeric;
pub mod oracle;
pub mod sampling;
pub mod transcription;

use std::sync::OnceLock;

use wip_derive::feedback::{derive_feedback, Feedback};
use wip_derive::{derive, DerivedModel, Variant};

/// Serialises every use of Symbolica within one test binary, the end of the
/// last holder's thread included; the shared models below are read through
/// the lock it returns, so that their first derivation is serialised too.
pub use wip_derive::exclusive::{symbolica_lock, SymbolicaLock};

/// The paper model, derived once per test binary.
pub fn paper(_lock: &SymbolicaLock) -> &'static DerivedModel {
    static MODEL: OnceLock<DerivedModel> = OnceLock::new();
    MODEL.get_or_init(|| derive(Variant::Paper).expect("the paper model derives"))
}

/// The general model, derived once per test binary.
pub fn general(_lock: &SymbolicaLock) -> &'static DerivedModel {
    static MODEL: OnceLock<DerivedModel> = OnceLock::new();
    MODEL.get_or_init(|| derive(Variant::General).expect("the general model derives"))
}

/// The paper model's feedback maps, derived once per test binary.
pub fn paper_feedback(lock: &SymbolicaLock) -> &'static Feedback {
    static FEEDBACK: OnceLock<Feedback> = OnceLock::new();
    FEEDBACK.get_or_init(|| derive_feedback(paper(lock)).expect("the feedback maps derive"))
}

/// The general model's feedback maps, derived once per test binary.
pub fn general_feedback(lock: &SymbolicaLock) -> &'static Feedback {
    static FEEDBACK: OnceLock<Feedback> = OnceLock::new();
    FEEDBACK.get_or_init(|| {
        derive_feedback(general(lock)).expect("the general model's feedback maps derive")
    })
}

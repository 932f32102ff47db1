//! Every integration test of wipsym that touches Symbolica, in one test
//! binary: Symbolica is linked once, not once per file, and its restricted
//! mode (one thread per user) is respected by `symbolica_lock` within this one
//! process. Each file is a module named after what it checks.

#[path = "derivation.rs"]
mod derivation;
#[path = "feedback.rs"]
mod feedback;
#[path = "generated.rs"]
mod generated;
#[path = "jacobians.rs"]
mod jacobians;
#[path = "lie.rs"]
mod lie;
#[path = "prose.rs"]
mod prose;
#[path = "sensors.rs"]
mod sensors;
#[path = "snapshots.rs"]
mod snapshots;
#[path = "verification.rs"]
mod verification;

//! `wip-sim`: the simulator engine. It runs the controllers of `wip-control`
//! on the dynamics of `wip-dynamics` (never on Symbolica), with a real
//! robot's imperfections, and computes each run's metrics. The `wip` command,
//! its files, figures and studies are the crate `wip-cli`.
//!
//! - [`integrate`]: fixed-step RK4 and adaptive Dormand–Prince 5(4).
//! - [`plant`]: the robot as simulated: motor limit, noise, delays, friction,
//!   mismatch.
//! - [`simulate`]: the closed loop with zero-order hold.
//! - [`precision`]: the controller in f64 or f32 (`SinglePrecision`).
//! - [`scenario`]: scenarios: their types, the built-in Figs. 3, 4, 7 and the
//!   TOML file format.
//! - [`run`]: running a scenario and its metrics.
//! - [`trace`]: the figures' curves at the figures' resolution, kept while a
//!   run goes (the figures themselves are drawn by `wip-cli`).

// Range checks are written `!(x < limit)` on purpose: they reject NaN too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod claim;
pub mod closed_loop;
pub mod controller;
pub mod input;
pub mod integrate;
pub mod metrics;
pub mod plant;
pub mod precision;
pub mod robot;
pub mod run;
pub mod scenario;
pub mod sensors;
pub mod simulate;
pub mod trace;

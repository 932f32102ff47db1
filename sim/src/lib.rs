//! `wip-sim`: the integrators, the closed-loop simulator with a real robot's
//! imperfections, the paper's scenarios, their outputs, and the `wip` CLI
//! (`src/bin/wip/main.rs`: `wip simulate <fig3|fig4|fig7|lqr|position|position-sweep|FILE.toml> --out DIR`). It
//! runs the controllers of `wip-control` on the dynamics of `wip-dynamics`
//! (never on Symbolica).
//!
//! - [`integrate`]: fixed-step RK4 and adaptive Dormand–Prince 5(4).
//! - [`plant`]: the robot as simulated: motor limit, noise, delays, friction,
//!   mismatch.
//! - [`simulate`]: the closed loop with zero-order hold.
//! - [`scenario`]: the built-in Figs. 3, 4, 7 and TOML scenarios.
//! - [`run`]: running a scenario and its metrics.
//! - [`trace`]: the figures' curves at the figures' resolution.
//! - [`output`]: CSV, PNG and `summary.json`, written atomically.
//! - [`robustness`]: the Monte Carlo study of `wip robustness`.
//! - [`sweep`]: both position laws from many starts (`wip simulate position-sweep`).

// Range checks are written `!(x < limit)` on purpose: they reject NaN too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod integrate;
pub mod output;
pub mod plant;
pub mod robustness;
pub mod run;
pub mod scenario;
pub mod simulate;
pub mod sweep;
pub mod trace;

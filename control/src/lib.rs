//! `wip-control`: the paper's controllers, a simulator and the `wip` CLI, on the
//! generated dynamics of `wip-dynamics` (never on Symbolica). The `wip`
//! binary (`src/bin/wip.rs`) runs `wip simulate <fig3|fig4|fig7|FILE.toml> --out DIR`.
//!
//! - [`integrate`]: fixed-step RK4 and adaptive Dormand–Prince 5(4).
//! - [`controller`]: the [`controller::SampledController`] trait.
//! - [`velocity`]: the velocity controller of Section V.
//! - [`position`]: the position controller of Section VI.
//! - [`simulate`]: the closed loop with zero-order hold.
//! - [`scenario`]: the built-in Figs. 3, 4, 7 and TOML scenarios.
//! - [`run`]: running a scenario and its metrics.
//! - [`output`]: CSV, PNG and `summary.json`, written atomically.

// Range checks are written `!(x < limit)` on purpose: they reject NaN too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod controller;
pub mod integrate;
pub mod output;
pub mod position;
pub mod run;
pub mod scenario;
pub mod simulate;
pub mod velocity;

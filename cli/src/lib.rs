//! `wip-cli`: the `wip` command and what it writes. It drives the simulator
//! engine `wip-sim` and adds everything a user at a terminal needs and an
//! embedder of the engine does not: files written atomically, PNG figures,
//! the Monte Carlo robustness study (trials in parallel, shards, a progress
//! bar, Ctrl-C) and the position sweep.
//!
//! - [`accuracy`]: the emitted dynamics in f32 against f64 (`wip accuracy`).
//! - [`arguments`]: the command line, parsed by clap.
//! - [`export`] and [`export_header`]: the C library a firmware links (`wip export`).
//! - [`gains`]: what a firmware applies (`wip gains`).
//! - [`output`]: a scenario's files (CSV rows, `summary.json`, written atomically) and figures.
//! - [`robustness`]: the study of `wip robustness` and `wip robustness-merge`.
//! - [`sweep`]: both position laws from many starts (`wip simulate position-sweep`).
//! - [`tune`]: robust gain tuning by CMA-ES (`wip tune`).
//! - [`statistics`]: the summaries the study and the sweep share.
//! - [`signals`]: Ctrl-C and SIGTERM, honoured within a sample.
//!
//! The command line itself is `src/main.rs`; how to use it is in this crate's
//! README.

// Range checks are written `!(x < limit)` on purpose: they reject NaN too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod accuracy;
pub mod arguments;
pub mod export;
pub mod export_header;
pub mod gains;
pub mod identify;
pub mod output;
pub mod robustness;
pub mod signals;
pub mod statistics;
pub mod sweep;
pub mod tune;

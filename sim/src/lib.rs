//! `wip-sim`: the simulator engine. It runs the controllers of `wip-control`
//! on the dynamics of `wip-dynamics` (never on Symbolica), with a real
//! robot's imperfections, and computes each run's metrics. The `wip` command,
//! its files, figures and studies are the crate `wip-cli`.
//!
//! Data, below execution (no module imports one that imports it back):
//! - [`input`]: input files' errors (key, value as written, accepted range,
//!   line and column).
//! - [`controller`]: which controller a run uses, and one gain table per
//!   controller that every file naming gains reads.
//! - [`claim`]: what a run claims, and its default bands.
//! - [`backlash`]: the gears' play, the rotors as states of their own.
//! - [`plant`]: the robot as simulated: motor limit, noise, delays, friction,
//!   mismatch, drive.
//! - [`robot`]: a robot file, and the physical checks of a robot.
//! - [`sensor_log`]: a robot's sensor log (the CSV a firmware records and
//!   `wip identify` reads).
//! - [`sensors`]: the IMU and encoders simulated, and the estimators on them.
//! - [`references`]: a schedule of speed and yaw-rate references (`wip excite`).
//! - [`precision`]: the controller in f64 or f32 (`SinglePrecision`).
//! - [`simulate`]: a simulation's settings and their checks, its samples.
//! - [`scenario`]: scenarios: their types, the built-in Figs. 3, 4, 7, and
//!   the scenario, overlay, gains and sensors files.
//! - [`metrics`]: a run's metrics and their observers.
//! - [`number`]: numbers as printed: significant digits.
//! - [`configuration`]: what ran, as every output records it, and its digest.
//!
//! Execution:
//! - [`integrate`]: fixed-step RK4 and adaptive Dormand–Prince 5(4).
//! - [`closed_loop`]: the closed loop with zero-order hold behind the safety
//!   layer.
//! - [`run`]: one runner per controller, and a scenario's runs.
//! - [`trace`]: the figures' curves at the figures' resolution, kept while a
//!   run goes (the figures themselves are drawn by `wip-cli`).

// Range checks are written `!(x < limit)` on purpose: they reject NaN too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod backlash;
pub mod claim;
pub mod closed_loop;
pub mod configuration;
pub mod controller;
pub mod input;
pub mod integrate;
pub mod metrics;
pub mod number;
pub mod plant;
pub mod power;
pub mod precision;
pub mod references;
pub mod robot;
pub mod run;
pub mod scenario;
pub mod sensor_log;
pub mod sensors;
pub mod simulate;
pub mod trace;

//! `wip-control`: the controllers a wheeled inverted pendulum runs, on the
//! generated dynamics of `wip-dynamics` (never on Symbolica). `no_std` without
//! the default `std` feature; no allocation; bounded work per update.
//!
//! - [`controller`]: the [`controller::SampledController`] trait, its output
//!   and errors, and the measurement check.
//! - [`velocity`]: the velocity controller of Section V.
//! - [`position`]: the position controller of Section VI.
//! - [`parking`]: a position controller that parks the robot (exponential
//!   near the goal, no threshold on a measured rate), with its derivation.
//! - [`lqr`]: discrete-time LQR (`discrete_lqr`, by structured doubling) and
//!   the zero-order-hold `discretize`.
//! - [`lqr_velocity`]: the LQR baseline velocity controller.
//! - [`balance`]: the balance point found online (a slow estimate of the
//!   pitch the design must add to the measured one).
//! - [`cascade`]: the cascaded PID hobby firmwares run (speed PI outside,
//!   angle PID inside, heading PD beside), with anti-windup and limits.
//! - [`estimator`]: the [`estimator::Estimator`] trait every controller can
//!   sit on, the sensors' reading, the odometry.
//! - [`imu_calibration`]: the IMU's orientation on the body from one still
//!   reading and one short motion.
//! - [`complementary`]: the complementary filter (the hobby baseline, built
//!   with care).
//! - [`ekf`]: an extended Kalman filter on the emitted dynamics and IMU model.
//! - [`motor_map`]: the firmware's map from wanted motor voltages to PWM
//!   duties, with dead-zone inversion and supply-voltage compensation.
//! - [`firmware`]: what a firmware runs at each sample: the estimator, the
//!   controller and its safety layer in one value.
//! - [`safety`]: the safety layer every controller runs behind: torque
//!   saturation per wheel, a latched tilt trip, and counts.
//!
//! Every controller and estimator is generic over `wip_dynamics::Real` (f64 by
//! default, or f32). Their float functions (`sqrt`, `exp`, `sin_cos`, …) are
//! nalgebra's `RealField` methods: std's with the `std` feature, so that the
//! simulator reproduces earlier runs bit for bit, and libm's without it.
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
// Range checks are written `!(x < limit)` on purpose: they reject NaN too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod balance;
pub mod cascade;
pub mod complementary;
pub mod controller;
pub mod ekf;
pub mod estimator;
pub mod firmware;
pub mod imu_calibration;
pub mod lqr;
pub mod lqr_velocity;
pub mod motor_map;
pub mod parking;
pub mod position;
pub mod safety;
pub mod velocity;

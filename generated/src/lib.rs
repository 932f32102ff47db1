//! The dynamics of the wheeled inverted pendulum of Pathak, Franch and
//! Agrawal (IEEE T-RO 2005), emitted by `cargo xtask regenerate` from the
//! symbolic derivation of `wip-derive` and verified before emission.
//!
//! The state is x = [x_o, y_o, θ, α, α̇, v, θ̇] of (12) and the input
//! u = [τ_r, τ_l]; [`state`] and [`input`] name their indices. Equation
//! numbers refer to the paper. The crate depends on nalgebra and libm only
//! and builds without `std` (`--no-default-features`).
//!
//! - The free functions (`f2`, `g`, `f2_and_g`, `state_derivative`,
//!   `jacobians`, `linearize`, the feedback maps, …) take [`Params`].
//! - [`Model`] has the same functions as methods, with every
//!   parameter-only subexpression computed once by [`Model::new`]:
//!   the form for inner loops.
//! - [`general`]: the same for the general model, whose centre of mass
//!   may lie ahead of the axle (c_x) and whose body has a product of
//!   inertia (I_xz).
//! - [`sensors`]: the IMU's mount and reading; `imu` and `imu_jacobians`
//!   give the reading of an IMU on the body and its exact Jacobians.
//! - [`kernels`]: the optimized kernels behind them, taking sines and
//!   cosines, each in three forms (`name`, `name_precompute`, `name_with`).
//! - [`regressor`]: the regressor Y(x, ν̇) with Y π = Sᵀ E τ, its standard
//!   parameters and its exact null space, for identification.
//! - [`real`]: every function and type is generic over [`Real`], f64 (the
//!   default: `Params`, `State`, `Model` mean the f64 forms) or f32, for a
//!   microcontroller whose FPU is single precision only.
//!   `Model::new(&p)?.cast::<f32>()` computes the parameter-only values in
//!   f64 and rounds each once; `Model::<f32>::new` computes them in f32.
//!
//! Only `src/gen/` is emitted (by `cargo xtask regenerate`, never by hand);
//! this file, `src/runtime.rs`, `src/general.rs` and `src/sensors.rs` are
//! written by hand.
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]

// Emitted code is printed by prettyplease; `cargo fmt` leaves it as emitted,
// so that `cargo xtask regenerate --check` stays true.
#[rustfmt::skip]
mod gen;
pub mod general;
pub mod motor;
pub mod real;
pub mod regressor;
mod runtime;
pub mod sensors;

pub use gen::dynamics::{AnyModel, Dynamics};
pub use gen::kernels;
pub use gen::paper::*;
pub use motor::{Motor, MotorError, Voltages};
pub use real::Real;
pub use runtime::{
    InvalidValue, LinearizeError, ParamError, State, Torques, EQUILIBRIUM_TOLERANCE,
};
pub use sensors::{ImuMount, ImuReading, MountError};

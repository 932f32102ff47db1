//! `wip-derive`: the wheeled inverted pendulum of Pathak, Franch and Agrawal
//! (IEEE T-RO 2005), derived symbolically with Symbolica from its Lagrangian.
//!
//! Equation numbers in this crate refer to that paper.
//!
//! - [`description`]: the physical parameters, described once (symbol,
//!   field, unit, range, Table I value).
//! - [`variables`]: every variable of the algebra as a typed handle ([`variables::Var`],
//!   [`variables::Angle`], [`variables::Coordinate`]), the parameters first in the
//!   description's order.
//! - [`algebra`]: the canonical simplifier and exact zero test ([`algebra::Expr`]).
//! - [`matrix`]: small dense matrices of exact expressions.
//! - [`kinematics`]: rotations, time derivatives by the chain rule, angular
//!   velocity from Rᵀ Ṙ, and the vector products.
//! - [`error`]: the derivation's error ([`DeriveError`]).
//! - [`exclusive`]: one Symbolica thread at a time in a process of several
//!   threads ([`exclusive::symbolica_lock`]), as restricted mode requires.
//! - [`evaluation`]: Symbolica's evaluator as an instruction stream of our own
//!   types ([`evaluation::Instruction`], [`evaluation::Slot`]), for the code generator.
//! - [`model`]: the bodies' energies, Euler–Lagrange, the no-slip constraints,
//!   the reduction (11) and the input-affine form (13) ([`model::derive`]).
//! - [`feedback`]: g₁\[5\], g₁\[6\] of (26)–(27), the inverse feedback maps of (23),
//!   (33)–(34) and f_ss of (61), with an exact proof that they linearize.
//! - [`lie`]: Jacobians, Lie derivatives and Lie brackets of vector fields.
//! - [`proofs`]: exact identities: `A S = 0`, energy balance.
//! - [`printed`]: the printed energies (2), (3) compared with the derivation.
//! - [`motors`]: the DC motors' model, from voltages to torques through the
//!   gears ([`motors::derive_motors`]).
//! - [`sensors`]: the IMU's and the encoders' measurement model, derived from
//!   the body's kinematics ([`sensors::derive_sensors`]).

pub mod algebra;
pub mod description;
pub mod error;
pub mod evaluation;
pub mod exclusive;
pub mod feedback;
pub mod kinematics;
pub mod lie;
pub mod matrix;
pub mod model;
pub mod motors;
pub mod printed;
pub mod proofs;
pub mod regressor;
pub mod sensors;
pub mod variables;

pub use algebra::{AlgebraError, Expr};
pub use error::DeriveError;
pub use matrix::Matrix;
pub use model::{derive, derive_with_energies, DerivedModel, Energies, Variant};
pub use variables::{Angle, Argument, Coordinate, Var};

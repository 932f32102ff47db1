//! The emitted parts of `wip-dynamics` beside the kernels: the parameter
//! types from the description, the state's and inputs' index names, and the
//! public functions with the `Model` type. Everything fixed (the error types,
//! the 3×3 solve, the Jacobians' assembly) is hand-written in
//! `generated/src/runtime.rs`.
//!
//! Every public function is written once here, as a body that calls kernels
//! through a [`KernelCall`](wrappers::KernelCall); the emitter instantiates it twice: as a free
//! function taking `&Params` (the kernel computes its parameter-only values on
//! every call) and as a method of `Model` (the values were computed once, by
//! `Model::new`). A body names a kernel by its [`Kernel`], and the call's
//! arguments are made from the kernel's own argument list.

mod model;
mod params;
mod tokens;
mod wrappers;

use std::collections::BTreeMap;

use proc_macro2::{Literal, TokenStream};
use quote::quote;
use wip_derive::description::Parameter;
use wip_derive::model::Variant;

use crate::kernel::{state_indices, Kernel, INPUT_INDICES};
use model::functions_and_model;
use params::params_type;
use wrappers::{argument_names, wrappers};

pub use tokens::{doc_attributes, ident};

/// `generated/src/gen/dynamics.rs`: the `Dynamics` trait that both models'
/// `Model` implement, one method per wrapper, and `AnyModel`, either model
/// chosen at run time.
pub fn dynamics_rs() -> Result<TokenStream, String> {
    let mut declarations = Vec::new();
    let mut dispatch = Vec::new();
    for wrapper in wrappers() {
        let name = ident(wrapper.name);
        let doc = doc_attributes(wrapper.doc);
        let inputs = &wrapper.inputs;
        let output = &wrapper.output;
        let names = argument_names(inputs)?;
        declarations.push(quote! {
            #doc
            fn #name(&self, #inputs) -> #output;
        });
        dispatch.push(quote! {
            fn #name(&self, #inputs) -> #output {
                match self {
                    AnyModel::Paper(model) => model.#name(#(#names),*),
                    AnyModel::General(model) => model.#name(#(#names),*),
                }
            }
        });
    }
    Ok(quote! {
        //! The functions both models share, as one trait, so that a controller
        //! or an estimator is written once for either; emitted from the same
        //! list as the models' functions.
        #![cfg_attr(rustfmt, rustfmt_skip)]

        use nalgebra::{SMatrix, SVector};

        use crate::motor::{Motor, Voltages};
        use crate::sensors::{ImuMount, ImuReading};
        use crate::{LinearizeError, Real, State, Torques};

        /// A model of the robot's dynamics with its parameter-only values
        /// precomputed: [`crate::Model`] (the paper's) or
        /// [`crate::general::Model`] (the superset: c_x, I_xz, geared rotors).
        /// Every method is the model's own, documented at its free function.
        pub trait Dynamics<T: Real = f64> {
            /// The pitch at which the robot balances at rest (0 in the paper
            /// model; tan α = −c_x/c_z in the general one).
            fn upright_pitch(&self) -> T;
            /// The parameters as the general model's (the paper model's with
            /// c_x = I_xz = J_r = 0, N = 1).
            fn general_params(&self) -> crate::gen::general::Params<T>;
            #(#declarations)*
        }

        /// Either model, chosen at run time (a robot file names its model);
        /// each call goes to that model's own function, so a paper-model run
        /// computes exactly what [`crate::Model`] computes. Both variants hold
        /// their precomputed values inline (about 1 kB each): the crate never
        /// allocates, so neither is boxed.
        #[allow(clippy::large_enum_variant)]
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub enum AnyModel<T: Real = f64> {
            /// The paper's model.
            Paper(crate::Model<T>),
            /// The general model.
            General(crate::gen::general::Model<T>),
        }

        impl<T: Real> AnyModel<T> {
            /// The model in another precision (see [`crate::Model::cast`]).
            #[must_use]
            pub fn cast<U: Real>(&self) -> AnyModel<U> {
                match self {
                    AnyModel::Paper(model) => AnyModel::Paper(model.cast()),
                    AnyModel::General(model) => AnyModel::General(model.cast()),
                }
            }
        }

        impl<T: Real> Dynamics<T> for AnyModel<T> {
            fn upright_pitch(&self) -> T {
                match self {
                    AnyModel::Paper(model) => model.upright_pitch(),
                    AnyModel::General(model) => model.upright_pitch(),
                }
            }
            fn general_params(&self) -> crate::gen::general::Params<T> {
                match self {
                    AnyModel::Paper(model) => model.general_params(),
                    AnyModel::General(model) => model.general_params(),
                }
            }
            #(#dispatch)*
        }
    })
}

/// `generated/src/gen/mod.rs`: the emitted modules.
pub fn gen_mod_rs() -> TokenStream {
    quote! {
        //! Everything `cargo xtask regenerate` emits from the derivation: the
        //! kernels, the parameter types and the public functions of both models.
        //! The crate root re-exports them beside the hand-written runtime.
        #![cfg_attr(rustfmt, rustfmt_skip)]

        pub mod dynamics;
        pub mod general;
        pub mod kernels;
        pub mod paper;
        pub mod paper_params;
    }
}

/// The index constants of the state and of the inputs, from the derivation's
/// order.
fn index_modules() -> Result<TokenStream, String> {
    let state: Vec<TokenStream> = state_indices()?
        .iter()
        .enumerate()
        .map(|(index, (constant, doc))| {
            let constant = ident(constant);
            let doc = doc_attributes(doc);
            let index = Literal::usize_unsuffixed(index);
            quote!(#doc pub const #constant: usize = #index;)
        })
        .collect();
    let inputs: Vec<TokenStream> = INPUT_INDICES
        .iter()
        .enumerate()
        .map(|(index, (_, constant, doc))| {
            let constant = ident(constant);
            let doc = doc_attributes(doc);
            let index = Literal::usize_unsuffixed(index);
            quote!(#doc pub const #constant: usize = #index;)
        })
        .collect();
    let state_names = wip_derive::variables::STATE.map(|s| s.name());
    Ok(quote! {
        /// The names of the state's entries, in order.
        pub const STATE_NAMES: [&str; 7] = [#(#state_names),*];

        /// The index of each entry of the state x = [x_o, y_o, θ, α, α̇, v, θ̇] of
        /// (12), in the derivation's order: `x[state::PITCH]` is α.
        pub mod state {
            #(#state)*
        }

        /// The index of each motor torque of u = [τ_r, τ_l]: `u[input::LEFT]` is τ_l.
        pub mod input {
            #(#inputs)*
        }
    })
}

/// `generated/src/gen/paper.rs`: the paper model's parameters, index names,
/// free functions and `Model`.
pub fn paper_rs(precomputed: &BTreeMap<Kernel, usize>) -> Result<TokenStream, String> {
    let functions = functions_and_model(Variant::Paper, precomputed)?;
    let indices = index_modules()?;
    Ok(quote! {
        //! The paper model (c_x = 0, I_xz = 0): its parameters, the names of the
        //! state's and inputs' entries, the free functions and [`Model`]. The crate
        //! root re-exports all of it.
        #![cfg_attr(rustfmt, rustfmt_skip)]

        use nalgebra::{SMatrix, SVector};

        use super::kernels;
        use crate::runtime::{assemble_jacobians, assemble_rate_and_jacobians, check_equilibrium, check_finite, cos, near_upright, rate, reduced, sin_cos, versine};
        use crate::motor::{Motor, Voltages};
        use crate::sensors::{assemble_imu_and_jacobians, ImuMount, ImuReading};
        use crate::real::convert;
        use crate::{LinearizeError, ParamError, Real, State, Torques};

        pub use super::paper_params::Params;

        #indices

        #functions
    })
}

/// `generated/src/gen/general/mod.rs`.
pub fn general_rs(precomputed: &BTreeMap<Kernel, usize>) -> Result<TokenStream, String> {
    let functions = functions_and_model(Variant::General, precomputed)?;
    Ok(quote! {
        //! The general model's free functions and `Model`, emitted;
        //! `wip_dynamics::general` re-exports them beside the hand-written parts.
        #![cfg_attr(rustfmt, rustfmt_skip)]

        #[rustfmt::skip]
        pub mod kernels;
        #[rustfmt::skip]
        pub mod params;

        use nalgebra::{SMatrix, SVector};

        use crate::runtime::{assemble_jacobians, assemble_rate_and_jacobians, check_equilibrium, check_finite, jacobians_and_accelerations, rate, reduced, reduced_accelerations, sin_cos, solve, versine};
        use crate::motor::{Motor, Voltages};
        use crate::sensors::{assemble_imu_jacobians, ImuMount, ImuReading};
        use crate::real::convert;
        use crate::{input, state, LinearizeError, ParamError, Real, State, Torques};

        pub use params::Params;

        #functions
    })
}

/// `generated/src/gen/paper_params.rs`: the paper model's parameter type.
pub fn paper_params_rs(parameters: &[&Parameter]) -> TokenStream {
    let params = params_type(parameters, Variant::Paper);
    quote! {
        //! The paper model's parameter type `Params`, from the parameter
        //! description.
        #![cfg_attr(rustfmt, rustfmt_skip)]

        use crate::real::convert;
        use crate::{ParamError, Real};

        #params
    }
}

/// `generated/src/gen/general/params.rs`: the general model's parameter
/// type, and its conversions from and to the paper model's.
pub fn general_params_rs(parameters: &[&Parameter]) -> TokenStream {
    let params = params_type(parameters, Variant::General);
    let paper_fields: Vec<TokenStream> = parameters
        .iter()
        .filter(|p| !p.general_only)
        .map(|p| {
            let field = ident(p.field);
            quote!(#field: p.#field,)
        })
        .collect();
    // The paper model is the general one with these at the values it implies
    // (c_x = I_xz = J_r = 0, N = 1), which the description holds as Table I's.
    let implied_fields: Vec<TokenStream> = parameters
        .iter()
        .filter(|p| p.general_only)
        .map(|p| {
            let field = ident(p.field);
            let value = Literal::f64_unsuffixed(p.table_i);
            quote!(#field: T::constant(#value),)
        })
        .collect();
    quote! {
        //! The general model's parameter type `Params`, from the parameter
        //! description, and its conversions from and to the paper model's.
        #![cfg_attr(rustfmt, rustfmt_skip)]

        use crate::gen::paper_params::Params as PaperParams;
        use crate::real::convert;
        use crate::{ParamError, Real};

        #params

        impl<T: Real> From<PaperParams<T>> for Params<T> {
            /// The paper model's parameters with c_x = I_xz = 0 and a direct
            /// drive without rotor (J_r = 0, N = 1).
            fn from(p: PaperParams<T>) -> Params<T> {
                Params { #(#paper_fields)* #(#implied_fields)* }
            }
        }

        impl<T: Real> Params<T> {
            /// The paper model's part: every field but c_x, I_xz, J_r and N.
            #[must_use]
            pub fn paper(&self) -> PaperParams<T> {
                let p = self;
                PaperParams { #(#paper_fields)* }
            }
        }
    }
}

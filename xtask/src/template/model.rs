//! The emitted free functions and `Model` type of each model: every wrapper
//! of the table instantiated as a free function and as a method, the
//! precomputed arrays of the kernels the wrappers call, and the `Dynamics`
//! trait's implementation.

use std::cell::RefCell;
use std::collections::BTreeMap;

use proc_macro2::{Literal, TokenStream};
use quote::quote;
use wip_derive::model::Variant;
use wip_derive::variables::Var;

use super::tokens::{doc_attributes, ident};
use super::wrappers::{argument_names, wrappers};
use crate::kernel::{default_binding, Kernel};

/// The free functions, the `Model` type and its methods of one model.
///
/// `precomputed` gives the length of each emitted kernel's precomputed
/// array; a body that calls a kernel the model does not emit, or a kernel
/// argument with no binding, is an error naming both.
pub(super) fn functions_and_model(
    variant: Variant,
    precomputed: &BTreeMap<Kernel, usize>,
) -> Result<TokenStream, String> {
    let calls = Calls::default();
    let (free, methods, trait_methods) = wrapper_items(variant, &calls)?;
    let kernel_names = calls.finish()?;
    let mut lengths = Vec::new();
    for kernel in &kernel_names {
        let length = precomputed.get(kernel).ok_or_else(|| {
            format!(
                "a wrapper calls kernel `{}`, which this model does not emit",
                kernel.name()
            )
        })?;
        lengths.push(*length);
    }
    let model = model_type(
        &kernel_names,
        &lengths,
        &methods,
        &trait_methods,
        trait_extras(variant),
    );
    Ok(quote! {
        #(#free)*
        #model
    })
}

/// The kernels the bodies call, in the order of their first call, and the
/// first error met while making a call.
#[derive(Default)]
struct Calls {
    called: RefCell<Vec<Kernel>>,
    problem: RefCell<Option<String>>,
}

impl Calls {
    /// The arguments of a call of `kernel`: each its binding, or its
    /// default binding.
    fn arguments(&self, kernel: Kernel, bindings: &[(Var, TokenStream)]) -> Vec<TokenStream> {
        let (called, problem) = (&self.called, &self.problem);
        if !called.borrow().contains(&kernel) {
            called.borrow_mut().push(kernel);
        }
        kernel
            .arguments()
            .iter()
            .map(|var| {
                let bound = bindings
                    .iter()
                    .find(|(v, _)| v == var)
                    .map(|(_, tokens)| tokens.clone())
                    .or_else(|| default_binding(*var));
                bound.unwrap_or_else(|| {
                    problem.borrow_mut().get_or_insert(format!(
                        "kernel `{}` takes `{}`, which no wrapper binding supplies",
                        kernel.name(),
                        var.name()
                    ));
                    quote!(0.0)
                })
            })
            .collect()
    }

    /// The kernels called, or the first problem.
    fn finish(self) -> Result<Vec<Kernel>, String> {
        match self.problem.into_inner() {
            Some(problem) => Err(problem),
            None => Ok(self.called.into_inner()),
        }
    }
}

/// The free functions, the methods of `Model` and the methods of the
/// `Dynamics` trait, one of each per wrapper.
type WrapperItems = (Vec<TokenStream>, Vec<TokenStream>, Vec<TokenStream>);

/// Every wrapper as a free function, a method of `Model` and a method of the
/// `Dynamics` trait.
fn wrapper_items(variant: Variant, calls: &Calls) -> Result<WrapperItems, String> {
    let free_call = |kernel: Kernel, bindings: &[(Var, TokenStream)]| -> TokenStream {
        let name = ident(kernel.name());
        let arguments = calls.arguments(kernel, bindings);
        quote!(kernels::#name(p, #(#arguments),*))
    };
    let method_call = |kernel: Kernel, bindings: &[(Var, TokenStream)]| -> TokenStream {
        let field = ident(kernel.name());
        let with = ident(&format!("{}_with", kernel.name()));
        let arguments = calls.arguments(kernel, bindings);
        quote!(kernels::#with(&self.#field, #(#arguments),*))
    };
    let mut free = Vec::new();
    let mut methods = Vec::new();
    let mut trait_methods = Vec::new();
    for wrapper in wrappers() {
        let name = ident(wrapper.name);
        let doc = doc_attributes(wrapper.doc);
        let inputs = &wrapper.inputs;
        let output = &wrapper.output;
        let body = match (variant, wrapper.general) {
            (Variant::General, Some(body)) => body,
            _ => wrapper.body,
        };
        let free_body = body(&free_call);
        let method_body = body(&method_call);
        // A `Result` is `#[must_use]` already.
        let must_use = if output.to_string().starts_with("Result") {
            quote!()
        } else {
            quote!(#[must_use])
        };
        free.push(quote! {
            #doc
            #must_use
            pub fn #name<T: Real>(p: &Params<T>, #inputs) -> #output {
                #free_body
            }
        });
        let method_doc = doc_attributes(&format!(
            "[`{}`] with the parameter-only values precomputed.",
            wrapper.name
        ));
        methods.push(quote! {
            #method_doc
            #must_use
            pub fn #name(&self, #inputs) -> #output {
                #method_body
            }
        });
        let names = argument_names(inputs)?;
        trait_methods.push(quote! {
            fn #name(&self, #inputs) -> #output {
                Model::#name(self, #(#names),*)
            }
        });
    }
    Ok((free, methods, trait_methods))
}

/// The methods of the `Dynamics` trait that are not wrappers.
fn trait_extras(variant: Variant) -> TokenStream {
    match variant {
        Variant::Paper => quote! {
            fn upright_pitch(&self) -> T { T::zero() }
            fn general_params(&self) -> crate::gen::general::Params<T> { crate::gen::general::Params::from(self.params) }
        },
        Variant::General => quote! {
            fn upright_pitch(&self) -> T { crate::runtime::upright_pitch(self.params.c_x, self.params.c_z) }
            fn general_params(&self) -> Params<T> { self.params }
        },
    }
}

/// The `Model` type: the parameters, each called kernel's precomputed
/// array, its methods and its `Dynamics` implementation.
fn model_type(
    kernel_names: &[Kernel],
    lengths: &[usize],
    methods: &[TokenStream],
    trait_methods: &[TokenStream],
    trait_extras: TokenStream,
) -> TokenStream {
    let fields: Vec<TokenStream> = kernel_names
        .iter()
        .zip(lengths)
        .map(|(kernel, length)| {
            let field = ident(kernel.name());
            let length = Literal::usize_unsuffixed(*length);
            quote!(#field: [T; #length],)
        })
        .collect();
    let initializers: Vec<TokenStream> = kernel_names
        .iter()
        .map(|kernel| {
            let field = ident(kernel.name());
            let precompute = ident(&format!("{}_precompute", kernel.name()));
            quote!(#field: kernels::#precompute(p),)
        })
        .collect();
    let casts: Vec<TokenStream> = kernel_names
        .iter()
        .map(|kernel| {
            let field = ident(kernel.name());
            quote!(#field: self.#field.map(convert),)
        })
        .collect();
    quote! {
        /// The model with every parameter-only subexpression of every kernel
        /// computed once, by [`Model::new`]: the same functions as the free
        /// functions of this module, as methods, with less work per call.
        ///
        /// `Model<f32>` computes in single precision. Built by
        /// `Model::<f32>::new` its parameter-only values are computed in f32;
        /// built by `Model::new(&p)?.cast::<f32>()` they are computed in f64
        /// (once, at start-up) and each rounded once to f32, which keeps a
        /// coefficient that cancels (such as I_zz − I_xx) to half an ulp.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Model<T: Real = f64> {
            params: Params<T>,
            #(#fields)*
        }

        impl<T: Real> Model<T> {
            /// Validates the parameters and precomputes every kernel's
            /// parameter-only values, in `T`.
            pub fn new(p: &Params<T>) -> Result<Model<T>, ParamError> {
                p.validate()?;
                Ok(Model { params: *p, #(#initializers)* })
            }

            /// The parameters the model was built from.
            #[must_use]
            pub fn params(&self) -> &Params<T> {
                &self.params
            }

            /// The model in another precision: the parameters and every
            /// precomputed value each rounded once (to nearest into f32),
            /// not recomputed.
            #[must_use]
            pub fn cast<U: Real>(&self) -> Model<U> {
                Model { params: self.params.cast(), #(#casts)* }
            }

            #(#methods)*
        }

        impl<T: Real> crate::Dynamics<T> for Model<T> {
            #trait_extras
            #(#trait_methods)*
        }
    }
}

//! The emitted parameter type `Params` of each model, from the parameter
//! description: its fields, Table I's values, the range checks, the casts
//! and the fields by name.

use proc_macro2::{Literal, TokenStream};
use quote::quote;
use wip_derive::description::{Accepted, Parameter};
use wip_derive::model::Variant;

use super::tokens::{doc_attributes, ident};

/// The parameter type `Params` of one model, from the parameter description.
pub(super) fn params_type(parameters: &[&Parameter], variant: Variant) -> TokenStream {
    let fields: Vec<TokenStream> = parameters
        .iter()
        .map(|p| {
            let doc = doc_attributes(&format!("{}: {}, {}.", p.symbol, p.doc, p.unit));
            let field = ident(p.field);
            quote!(#doc pub #field: T,)
        })
        .collect();
    let table: Vec<TokenStream> = parameters
        .iter()
        .map(|p| {
            let field = ident(p.field);
            let value = Literal::f64_unsuffixed(p.table_i);
            quote!(#field: #value,)
        })
        .collect();
    let checks: Vec<TokenStream> = parameters
        .iter()
        .map(|p| {
            let field = ident(p.field);
            let name = p.field;
            let words = p.accepted.words();
            let accepted = match p.accepted {
                Accepted::Positive => quote!(p.#field.is_finite() && p.#field > 0.0),
                Accepted::NonNegative => quote!(p.#field.is_finite() && p.#field >= 0.0),
                Accepted::Finite => quote!(p.#field.is_finite()),
                Accepted::NonZero => quote!(p.#field.is_finite() && p.#field != 0.0),
            };
            quote! {
                if !(#accepted) {
                    return Err(ParamError { name: #name, value: p.#field, accepted: #words });
                }
            }
        })
        .collect();
    let names: Vec<&str> = parameters.iter().map(|p| p.field).collect();
    let casts: Vec<TokenStream> = parameters
        .iter()
        .map(|p| {
            let field = ident(p.field);
            quote!(#field: convert(self.#field),)
        })
        .collect();
    let count = Literal::usize_unsuffixed(names.len());
    let pairs: Vec<TokenStream> = parameters
        .iter()
        .map(|p| {
            let field = ident(p.field);
            let name = p.field;
            quote!((#name, &mut self.#field),)
        })
        .collect();
    let values: Vec<TokenStream> = parameters
        .iter()
        .map(|p| {
            let field = ident(p.field);
            let name = p.field;
            quote!((#name, self.#field),)
        })
        .collect();
    let (doc, table_doc, validate_doc, extra) = variant_docs(variant);
    let doc = doc_attributes(doc);
    let table_doc = doc_attributes(table_doc);
    let validate_doc = doc_attributes(validate_doc);
    quote! {
        #doc
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Params<T = f64> {
            #(#fields)*
        }

        impl Params<f64> {
            /// The fields' names, in declaration order (the order of
            /// [`Params::fields`] and [`Params::fields_mut`]).
            pub const FIELD_NAMES: [&str; #count] = [#(#names),*];

            #table_doc
            #[must_use]
            pub fn table_i() -> Params {
                Params { #(#table)* }
            }

            /// Every field's name and value, in the order of [`Params::FIELD_NAMES`].
            #[must_use]
            pub fn fields(&self) -> [(&'static str, f64); #count] {
                [#(#values)*]
            }

            /// Every field's name and a mutable reference to it, in the order
            /// of [`Params::FIELD_NAMES`].
            pub fn fields_mut(&mut self) -> [(&'static str, &mut f64); #count] {
                [#(#pairs)*]
            }

        }

        impl<T: Real> Params<T> {
            #validate_doc
            ///
            /// The checks run on the values in f64 (exact from f32).
            pub fn validate(&self) -> Result<(), ParamError> {
                let p = self.cast::<f64>();
                #(#checks)*
                #extra
                Ok(())
            }

            /// The parameters in another precision: each field through f64,
            /// rounded to nearest into f32.
            #[must_use]
            pub fn cast<U: Real>(&self) -> Params<U> {
                Params { #(#casts)* }
            }
        }
    }
}

/// The docs of `Params`, of `table_i` and of `validate`, and the general
/// model's extra check of its inertia tensor.
fn variant_docs(variant: Variant) -> (&'static str, &'static str, &'static str, TokenStream) {
    match variant {
        Variant::Paper => (
            "The physical parameters of the robot (Section II, Table I). SI units.",
            "The parameters of Table I with c_z = R and g = 9.81 m/s².",
            "Checks each field's range (masses, lengths and inertias finite and > 0,\ng finite and >= 0); the error names the first invalid field.",
            quote!(),
        ),
        Variant::General => (
            "The physical parameters of the general model: the paper's (Section II,\nTable I), the centre of mass's forward offset c_x, the product of inertia\nI_xz, and the motors' rotors (inertia J_r, gear ratio N), which the paper\nmodel sets to c_x = I_xz = J_r = 0, N = 1. SI units.",
            "The parameters of Table I with c_z = R, g = 9.81 m/s², c_x = I_xz = 0 and\nno rotor, J_r = 0, N = 1 (the paper model).",
            "Checks each field's range (masses, lengths and principal inertias finite\nand > 0, g and J_r finite and >= 0, c_x and I_xz finite, N finite and\n!= 0) and that the body's inertia tensor is positive definite\n(I_xz² < I_xx I_zz); the error names the first invalid field.",
            quote! {
                if p.i_xz * p.i_xz >= p.i_xx * p.i_zz {
                    return Err(ParamError {
                        name: "i_xz",
                        value: p.i_xz,
                        accepted: "finite with i_xz^2 < i_xx i_zz (a positive-definite inertia tensor)",
                    });
                }
            },
        ),
    }
}

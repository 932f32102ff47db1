//! Small builders of tokens that every template uses.

use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

/// An identifier of the emitted code.
pub fn ident(name: &str) -> Ident {
    Ident::new(name, Span::call_site())
}

/// `#[doc = …]` attributes, one per line, so that prettyplease prints `///`.
pub fn doc_attributes(doc: &str) -> TokenStream {
    let lines: Vec<String> = doc
        .lines()
        .map(|line| {
            if line.is_empty() {
                String::new()
            } else {
                format!(" {line}")
            }
        })
        .collect();
    quote!(#(#[doc = #lines])*)
}

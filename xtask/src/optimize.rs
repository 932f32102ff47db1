//! The optimizer behind the emitted kernels.
//!
//! Each kernel is a list of exact expressions (rational functions of the
//! parameters, of sin α and cos α taken as plain symbols, and of the rates and
//! inputs). Symbolica's documented evaluator builds one instruction stream for
//! the whole list: a multivariate Horner scheme and common subexpressions shared
//! across all outputs of the call, with rational constants folded. This module
//! turns that stream into Rust tokens of our own: one `let` per instruction
//! (static single assignment, since the evaluator reuses its slots), integer
//! powers as products, `x^-1` as one reciprocal shared by every output that
//! divides by `x`, and multiplications by −1 as negations.

use std::collections::BTreeMap;

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;
use symbolica::atom::{Atom, AtomCore};
use symbolica::evaluate::{Instruction, OptimizationSettings, Slot};
use wip_derive::algebra::VariableMap;
use wip_derive::Expr;

/// The operations of an emitted kernel, counted as binary floating-point operations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OperationCount {
    /// Additions and subtractions.
    pub additions: usize,
    /// Multiplications.
    pub multiplications: usize,
    /// Divisions (reciprocals).
    pub divisions: usize,
    /// Negations (multiplications by −1).
    pub negations: usize,
}

impl OperationCount {
    /// The sum of all counted operations.
    pub fn total(&self) -> usize {
        self.additions + self.multiplications + self.divisions + self.negations
    }
}

impl std::ops::AddAssign for OperationCount {
    fn add_assign(&mut self, other: OperationCount) {
        self.additions += other.additions;
        self.multiplications += other.multiplications;
        self.divisions += other.divisions;
        self.negations += other.negations;
    }
}

/// The optimized body of one kernel.
pub struct OptimizedBody {
    /// The `let` statements, in order.
    pub statements: Vec<TokenStream>,
    /// One expression per output, in order (identifiers or literals).
    pub outputs: Vec<TokenStream>,
    /// The names of the inputs the body reads.
    pub used_inputs: Vec<String>,
    /// Its operation count.
    pub operations: OperationCount,
}

/// The identifier of a variable of the model in the emitted code: parameters
/// take the field names of `Params`; every other variable keeps its name.
pub fn rust_name(variable: &str) -> String {
    match variable {
        "M_b" => "m_b".into(),
        "M_w" => "m_w".into(),
        "R" => "r".into(),
        "I_xx" => "i_xx".into(),
        "I_yy" => "i_yy".into(),
        "I_zz" => "i_zz".into(),
        "I_wa" => "i_wa".into(),
        "I_wd" => "i_wd".into(),
        other => other.to_string(),
    }
}

fn ident(name: &str) -> Ident {
    Ident::new(name, Span::call_site())
}

/// A floating-point literal with a stable spelling (`2.0`, `-0.5`).
fn float_literal(value: f64) -> Result<TokenStream, String> {
    if !value.is_finite() {
        return Err(format!(
            "the evaluator produced a non-finite constant {value}"
        ));
    }
    let literal = Literal::f64_unsuffixed(value.abs());
    Ok(if value < 0.0 {
        quote!(-#literal)
    } else {
        quote!(#literal)
    })
}

/// `a * b * c` from the factors (at least one).
fn product_of(factors: &[TokenStream]) -> TokenStream {
    let mut iter = factors.iter();
    let mut product = iter.next().cloned().unwrap_or_else(|| quote!(1.0));
    for factor in iter {
        product = quote!(#product * #factor);
    }
    product
}

/// `a + b + c` from the terms (at least one).
fn sum_of(terms: &[TokenStream]) -> TokenStream {
    let mut iter = terms.iter();
    let mut sum = iter.next().cloned().unwrap_or_else(|| quote!(0.0));
    for term in iter {
        sum = quote!(#sum + #term);
    }
    sum
}

/// Optimizes a list of expressions over the named inputs into Rust statements.
///
/// Every variable an expression contains must be among `inputs`; otherwise an
/// error names it.
pub fn optimize(outputs: &[Expr], inputs: &[String]) -> Result<OptimizedBody, String> {
    let map = VariableMap::get();
    for (index, output) in outputs.iter().enumerate() {
        for name in map.names() {
            if output.depends_on(name) && !inputs.contains(name) {
                return Err(format!(
                    "output {index} depends on `{name}`, which is not an input of its kernel"
                ));
            }
        }
    }
    let parameters: Vec<Atom> = inputs
        .iter()
        .map(|name| {
            map.symbol(name)
                .map(Atom::var)
                .ok_or_else(|| format!("`{name}` is not a variable of the model"))
        })
        .collect::<Result<_, _>>()?;
    let atoms: Vec<Atom> = outputs.iter().map(|e| e.to_polynomial_atom()).collect();
    // One core: Symbolica's restricted mode allows one thread, and one thread
    // makes the Horner search deterministic.
    let settings = OptimizationSettings::default().cores(1);
    let evaluator = Atom::evaluator_multiple(&atoms, &parameters)
        .optimization_settings(settings)
        .build()
        .map_err(|e| format!("building the evaluator: {e}"))?;
    let evaluator = evaluator.map_coeff(&|c| c.to_real().map(|r| r.to_f64()).unwrap_or(f64::NAN));
    let exported = evaluator.export_instructions();
    if !exported.sub_evaluators.is_empty() {
        return Err(
            "the evaluator produced sub-evaluators, which the emitter does not support".into(),
        );
    }
    let instructions = exported.instructions;
    let constants: Vec<f64> = exported.constants;

    let mut values: BTreeMap<Slot, TokenStream> = BTreeMap::new();
    let mut used = vec![false; inputs.len()];
    let mut statements = Vec::new();
    let mut operations = OperationCount::default();
    let mut next_temporary = 0usize;
    let read = |slot: &Slot,
                values: &BTreeMap<Slot, TokenStream>,
                used: &mut Vec<bool>|
     -> Result<TokenStream, String> {
        match slot {
            Slot::Param(i) => {
                used[*i] = true;
                let name = ident(&rust_name(&inputs[*i]));
                Ok(quote!(#name))
            }
            Slot::Const(i) => float_literal(
                *constants
                    .get(*i)
                    .ok_or_else(|| format!("the evaluator refers to a missing constant {i}"))?,
            ),
            other => values
                .get(other)
                .cloned()
                .ok_or_else(|| format!("the evaluator reads slot {other:?} before writing it")),
        }
    };
    let constant_value = |slot: &Slot| -> Option<f64> {
        match slot {
            Slot::Const(i) => constants.get(*i).copied(),
            _ => None,
        }
    };
    for instruction in &instructions {
        let (destination, expression) = match instruction {
            Instruction::Add(destination, arguments, ..) => {
                let terms = arguments
                    .iter()
                    .map(|a| read(a, &values, &mut used))
                    .collect::<Result<Vec<_>, _>>()?;
                operations.additions += terms.len().saturating_sub(1);
                (destination, sum_of(&terms))
            }
            Instruction::Mul(destination, arguments, ..) => {
                let mut sign_negative = false;
                let mut factors = Vec::new();
                for argument in arguments {
                    match constant_value(argument) {
                        Some(c) if c == -1.0 => sign_negative = !sign_negative,
                        Some(c) if c == 1.0 => {}
                        _ => factors.push(read(argument, &values, &mut used)?),
                    }
                }
                if factors.is_empty() {
                    factors.push(float_literal(1.0)?);
                }
                operations.multiplications += factors.len() - 1;
                let single = factors.len() == 1;
                let product = product_of(&factors);
                if sign_negative {
                    operations.negations += 1;
                    if single {
                        (destination, quote!(-#product))
                    } else {
                        (destination, quote!(-(#product)))
                    }
                } else {
                    (destination, product)
                }
            }
            Instruction::Pow(destination, base, exponent, ..) => {
                let base = read(base, &values, &mut used)?;
                let exponent = *exponent;
                if exponent == 0 {
                    (destination, float_literal(1.0)?)
                } else {
                    let magnitude = exponent.unsigned_abs() as usize;
                    let factors = vec![base; magnitude];
                    operations.multiplications += magnitude - 1;
                    let product = if magnitude == 1 {
                        product_of(&factors)
                    } else {
                        let p = product_of(&factors);
                        quote!((#p))
                    };
                    if exponent < 0 {
                        operations.divisions += 1;
                        (destination, quote!(1.0 / #product))
                    } else {
                        (destination, product)
                    }
                }
            }
            Instruction::Assign(destination, source) => {
                let value = read(source, &values, &mut used)?;
                values.insert(*destination, value);
                continue;
            }
            other => {
                return Err(format!(
                    "the evaluator emitted an instruction the emitter does not support: {other:?}"
                ))
            }
        };
        let name = ident(&format!("t{next_temporary}"));
        next_temporary += 1;
        statements.push(quote!(let #name = #expression;));
        values.insert(*destination, quote!(#name));
    }
    let outputs = (0..outputs.len())
        .map(|i| read(&Slot::Out(i), &values, &mut used))
        .collect::<Result<Vec<_>, _>>()?;
    let used_inputs = inputs
        .iter()
        .zip(&used)
        .filter(|(_, u)| **u)
        .map(|(n, _)| n.clone())
        .collect();
    Ok(OptimizedBody {
        statements,
        outputs,
        used_inputs,
        operations,
    })
}

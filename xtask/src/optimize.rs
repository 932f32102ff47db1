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
use wip_derive::evaluation::{
    instruction_stream, split_instruction_stream, Coefficient, Instruction, InstructionStream,
    Monomial, Slot, SplitRational,
};
use wip_derive::{Expr, Var};

use crate::ir::{LoweredKernel, SplitStreams};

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

/// The optimized body of one kernel, split in two: the values that depend on
/// the parameters only (computed once, by `…_precompute`) and the work of each
/// call (which reads those values from the precomputed array `c`).
pub struct OptimizedBody {
    /// The `let` statements of the parameter-only values, in order.
    pub precompute_statements: Vec<TokenStream>,
    /// The parameter-only values that the per-call statements read, in the
    /// order of the precomputed array.
    pub precomputed: Vec<TokenStream>,
    /// The per-call `let` statements, in order.
    pub statements: Vec<TokenStream>,
    /// One expression per output, in order (identifiers, literals or `c[k]`).
    pub outputs: Vec<TokenStream>,
    /// The outputs as the precomputation would read them (for outputs that
    /// depend on the parameters only).
    pub raw_outputs: Vec<TokenStream>,
    /// The parameters the precomputation reads (their field names).
    pub used_parameters: Vec<String>,
    /// The arguments (non-parameter inputs) the per-call statements read (their identifiers).
    pub used_arguments: Vec<String>,
    /// The operations of one call with the precomputed values.
    pub operations: OperationCount,
    /// The operations of the precomputation.
    pub precompute_operations: OperationCount,
}

/// The identifier of a variable of the model in the emitted code: parameters
/// take the field names of the emitted `Params`; every other variable keeps its name.
pub fn rust_name(variable: Var) -> String {
    match variable.parameter() {
        Some(parameter) => parameter.field.to_string(),
        None => variable.name().to_string(),
    }
}

fn ident(name: &str) -> Ident {
    Ident::new(name, Span::call_site())
}

/// A constant of the kernels' float type `T: Real`, from a literal with a
/// stable spelling (`T::constant(2.0)`, `T::constant(-0.5)`): the value in
/// f64, rounded once to nearest in f32.
fn float_literal(value: f64) -> Result<TokenStream, String> {
    if !value.is_finite() {
        return Err(format!(
            "the evaluator produced a non-finite constant {value}"
        ));
    }
    let literal = Literal::f64_unsuffixed(value.abs());
    Ok(if value < 0.0 {
        quote!(T::constant(-#literal))
    } else {
        quote!(T::constant(#literal))
    })
}

/// `a * b * c` from the factors (at least one).
fn product_of(factors: &[TokenStream]) -> TokenStream {
    let mut iter = factors.iter();
    let mut product = iter.next().cloned().unwrap_or_else(|| quote!(T::one()));
    for factor in iter {
        product = quote!(#product * #factor);
    }
    product
}

/// `a + b + c` from the terms (at least one).
fn sum_of(terms: &[TokenStream]) -> TokenStream {
    let mut iter = terms.iter();
    let mut sum = iter.next().cloned().unwrap_or_else(|| quote!(T::zero()));
    for term in iter {
        sum = quote!(#sum + #term);
    }
    sum
}

/// A value of the instruction stream: its tokens and whether it depends on
/// the parameters only.
#[derive(Clone)]
struct Value {
    tokens: TokenStream,
    parameter_only: bool,
    /// A literal constant (never stored in the precomputed array).
    literal: bool,
    /// The input it is, if it is one.
    input: Option<usize>,
}

/// Where a value is read: in the precomputation (parameter-only values by
/// name) or in a call (parameter-only values from `c[k]`).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Context {
    Precompute,
    Call,
}

/// The state of the emitter while it walks the instruction stream.
struct Emitter<'a> {
    inputs: &'a [String],
    parameter_count: usize,
    constants: Vec<f64>,
    values: BTreeMap<Slot, Value>,
    used: Vec<bool>,
    /// The precomputed array: the tokens of each stored value, by position.
    precomputed: Vec<TokenStream>,
    /// The position of each stored value, by its tokens' text.
    precomputed_index: BTreeMap<String, usize>,
}

impl Emitter<'_> {
    fn value(&self, slot: &Slot) -> Result<Value, String> {
        match slot {
            Slot::Input(i) => {
                let name = self
                    .inputs
                    .get(*i)
                    .ok_or_else(|| format!("the evaluator refers to a missing input {i}"))?;
                let name = ident(name);
                Ok(Value {
                    tokens: quote!(#name),
                    parameter_only: *i < self.parameter_count,
                    literal: false,
                    input: Some(*i),
                })
            }
            Slot::Constant(i) => {
                Ok(Value {
                    tokens: float_literal(*self.constants.get(*i).ok_or_else(|| {
                        format!("the evaluator refers to a missing constant {i}")
                    })?)?,
                    parameter_only: true,
                    literal: true,
                    input: None,
                })
            }
            other => self
                .values
                .get(other)
                .cloned()
                .ok_or_else(|| format!("the evaluator reads slot {other:?} before writing it")),
        }
    }

    fn is_parameter_only(&self, slot: &Slot) -> Result<bool, String> {
        Ok(self.value(slot)?.parameter_only)
    }

    /// The tokens that read `slot` in `context`, recording which inputs are used.
    fn read(&mut self, slot: &Slot, context: Context) -> Result<TokenStream, String> {
        let value = self.value(slot)?;
        if let Some(i) = value.input {
            // A parameter read in a call is read by the precomputation instead.
            self.used[i] = true;
        }
        if context == Context::Call && value.parameter_only && !value.literal {
            let key = value.tokens.to_string();
            let index = match self.precomputed_index.get(&key) {
                Some(index) => *index,
                None => {
                    let index = self.precomputed.len();
                    self.precomputed.push(value.tokens.clone());
                    self.precomputed_index.insert(key, index);
                    index
                }
            };
            let index = Literal::usize_unsuffixed(index);
            return Ok(quote!(c[#index]));
        }
        Ok(value.tokens)
    }
}

/// Lowers a kernel's exact outputs to the instruction streams of both forms
/// the emitter chooses between (the direct one, and the split one of
/// [`lower_split`]): the derivation's part of a kernel, written to the
/// committed intermediate representation.
///
/// Every variable an expression contains must be among the inputs; otherwise
/// an error names it.
pub fn lower(
    outputs: &[Expr],
    parameters: &[Var],
    arguments: &[Var],
) -> Result<LoweredKernel, String> {
    let input_variables: Vec<Var> = parameters.iter().chain(arguments).copied().collect();
    for (index, output) in outputs.iter().enumerate() {
        for variable in Var::all() {
            if output.depends_on(variable) && !input_variables.contains(&variable) {
                return Err(format!(
                    "output {index} depends on `{variable}`, which is not an input of its kernel"
                ));
            }
        }
    }
    let direct = instruction_stream(outputs, &input_variables).map_err(|e| e.to_string())?;
    Ok(LoweredKernel {
        outputs: outputs.len(),
        direct,
        split: lower_split(outputs, parameters, arguments)?,
    })
}

/// Emits a lowered kernel over the named parameters and arguments as Rust
/// statements, with the parameter-only values split off: whichever of its two
/// forms leaves less work per call.
pub fn emit_body(
    lowered: &LoweredKernel,
    parameters: &[String],
    arguments: &[String],
) -> Result<OptimizedBody, String> {
    let inputs: Vec<String> = parameters.iter().chain(arguments).cloned().collect();
    let direct = emit(
        &lowered.direct,
        lowered.outputs,
        &inputs,
        parameters.len(),
        "t",
    )?;
    let split = emit_split(lowered, parameters, arguments)?;
    // The form with less work per call.
    Ok(if split.operations.total() < direct.operations.total() {
        split
    } else {
        direct
    })
}

/// The second form: each output's numerator and denominator written as a sum
/// over monomials of the arguments whose coefficients depend on the
/// parameters only; the coefficients are optimized together as one
/// precomputation, and the per-call evaluator sees them as inputs `k_j`, so
/// that a call is a short polynomial in the arguments.
fn lower_split(
    outputs: &[Expr],
    parameter_variables: &[Var],
    argument_variables: &[Var],
) -> Result<SplitStreams, String> {
    let is_constant = |e: &Expr| !Var::all().any(|v| e.depends_on(v));
    let mut coefficients: Vec<Expr> = Vec::new();
    let mut coefficient_of = |e: &Expr| -> Coefficient {
        if is_constant(e) {
            return Coefficient::Constant(e.clone());
        }
        let index = match coefficients.iter().position(|c| c.equals(e)) {
            Some(index) => index,
            None => {
                coefficients.push(e.clone());
                coefficients.len() - 1
            }
        };
        Coefficient::Placeholder(index)
    };
    let mut call_outputs = Vec::with_capacity(outputs.len());
    for output in outputs {
        let (numerator, denominator) = output.split_by(argument_variables);
        let mut monomials = |terms: &[(Vec<u16>, Expr)]| -> Vec<Monomial> {
            terms
                .iter()
                .map(|(powers, coefficient)| Monomial {
                    coefficient: coefficient_of(coefficient),
                    powers: powers.clone(),
                })
                .collect()
        };
        let numerator = monomials(&numerator);
        let denominator = monomials(&denominator);
        call_outputs.push(SplitRational {
            numerator,
            denominator,
        });
    }
    // The coefficients: one precomputation over the parameters.
    let precomputation = if coefficients.is_empty() {
        None
    } else {
        Some(instruction_stream(&coefficients, parameter_variables).map_err(|e| e.to_string())?)
    };
    // One call: the arguments and the k_j.
    let call = split_instruction_stream(&call_outputs, coefficients.len(), argument_variables)
        .map_err(|e| e.to_string())?;
    Ok(SplitStreams {
        coefficients: coefficients.len(),
        precomputation,
        call,
    })
}

/// Emits the split form of a lowered kernel.
fn emit_split(
    lowered: &LoweredKernel,
    parameters: &[String],
    arguments: &[String],
) -> Result<OptimizedBody, String> {
    let split = &lowered.split;
    let precomputation = split
        .precomputation
        .as_ref()
        .map(|stream| {
            emit(
                stream,
                split.coefficients,
                parameters,
                parameters.len(),
                "p",
            )
        })
        .transpose()?;
    let k_names: Vec<String> = (0..split.coefficients).map(|j| format!("k_{j}")).collect();
    let mut call_names: Vec<String> = k_names.clone();
    call_names.extend(arguments.iter().cloned());
    let call = emit(
        &split.call,
        lowered.outputs,
        &call_names,
        k_names.len(),
        "t",
    )?;
    let mut precompute_statements = Vec::new();
    let mut precompute_operations = call.precompute_operations;
    let mut used_parameters = Vec::new();
    if let Some(precomputation) = &precomputation {
        precompute_statements.extend(precomputation.precompute_statements.iter().cloned());
        precompute_operations += precomputation.precompute_operations;
        used_parameters = precomputation.used_parameters.clone();
        for (name, value) in k_names.iter().zip(&precomputation.raw_outputs) {
            if call.used_parameters.contains(name) {
                let name = ident(name);
                precompute_statements.push(quote!(let #name = #value;));
            }
        }
    }
    precompute_statements.extend(call.precompute_statements.iter().cloned());
    Ok(OptimizedBody {
        precompute_statements,
        precomputed: call.precomputed,
        statements: call.statements,
        outputs: call.outputs,
        raw_outputs: call.raw_outputs,
        used_parameters,
        used_arguments: call.used_arguments,
        operations: call.operations,
        precompute_operations,
    })
}

impl Emitter<'_> {
    /// The expression of one arithmetic instruction (`None` for an
    /// assignment), counting its operations into `count`.
    fn expression<'i>(
        &mut self,
        instruction: &'i Instruction,
        context: Context,
        count: &mut OperationCount,
    ) -> Result<Option<(&'i Slot, TokenStream)>, String> {
        let constant_value = |slot: &Slot, emitter: &Emitter| -> Option<f64> {
            match slot {
                Slot::Constant(i) => emitter.constants.get(*i).copied(),
                _ => None,
            }
        };
        let emitter = self;
        Ok(Some(match instruction {
            Instruction::Add {
                destination,
                arguments,
            } => {
                let terms = arguments
                    .iter()
                    .map(|a| emitter.read(a, context))
                    .collect::<Result<Vec<_>, _>>()?;
                count.additions += terms.len().saturating_sub(1);
                (destination, sum_of(&terms))
            }
            Instruction::Mul {
                destination,
                arguments,
            } => {
                let mut sign_negative = false;
                let mut factors = Vec::new();
                for argument in arguments {
                    let constant = constant_value(argument, emitter);
                    if constant == Some(-1.0) {
                        sign_negative = !sign_negative;
                    } else if constant != Some(1.0) {
                        factors.push(emitter.read(argument, context)?);
                    }
                }
                if factors.is_empty() {
                    factors.push(float_literal(1.0)?);
                }
                count.multiplications += factors.len() - 1;
                let single = factors.len() == 1;
                let product = product_of(&factors);
                if sign_negative {
                    count.negations += 1;
                    if single {
                        (destination, quote!(-#product))
                    } else {
                        (destination, quote!(-(#product)))
                    }
                } else {
                    (destination, product)
                }
            }
            Instruction::Pow {
                destination,
                base,
                exponent,
            } => {
                let base = emitter.read(base, context)?;
                let exponent = *exponent;
                if exponent == 0 {
                    (destination, float_literal(1.0)?)
                } else {
                    let magnitude = exponent.unsigned_abs() as usize;
                    let factors = vec![base; magnitude];
                    count.multiplications += magnitude - 1;
                    let product = if magnitude == 1 {
                        product_of(&factors)
                    } else {
                        let p = product_of(&factors);
                        quote!((#p))
                    };
                    if exponent < 0 {
                        count.divisions += 1;
                        (destination, quote!(T::one() / #product))
                    } else {
                        (destination, product)
                    }
                }
            }
            Instruction::Assign { .. } => return Ok(None),
        }))
    }
}

/// Turns an instruction stream with `output_count` outputs over the inputs
/// `names` (the first `parameter_count` of them parameters) into statements;
/// temporaries are named `{prefix}0`, `{prefix}1`, ….
fn emit(
    stream: &InstructionStream,
    output_count: usize,
    names: &[String],
    parameter_count: usize,
    prefix: &str,
) -> Result<OptimizedBody, String> {
    let inputs = names;
    let parameters = &names[..parameter_count];
    let mut emitter = Emitter {
        inputs,
        parameter_count,
        constants: stream.constants.clone(),
        values: BTreeMap::new(),
        used: vec![false; inputs.len()],
        precomputed: Vec::new(),
        precomputed_index: BTreeMap::new(),
    };
    let mut precompute_statements = Vec::new();
    let mut statements = Vec::new();
    let mut precompute_operations = OperationCount::default();
    let mut operations = OperationCount::default();
    let mut next_temporary = 0usize;
    for instruction in &stream.instructions {
        let arguments: Vec<Slot> = match instruction {
            Instruction::Add { arguments, .. } | Instruction::Mul { arguments, .. } => {
                arguments.clone()
            }
            Instruction::Pow { base, .. } => vec![*base],
            Instruction::Assign {
                destination,
                source,
            } => {
                let value = emitter.value(source)?;
                emitter.values.insert(*destination, value);
                continue;
            }
        };
        let mut parameter_only = true;
        for argument in &arguments {
            parameter_only &= emitter.is_parameter_only(argument)?;
        }
        let context = if parameter_only {
            Context::Precompute
        } else {
            Context::Call
        };
        let count = if parameter_only {
            &mut precompute_operations
        } else {
            &mut operations
        };
        let Some((destination, expression)) = emitter.expression(instruction, context, count)?
        else {
            continue;
        };
        let name = ident(&format!("{prefix}{next_temporary}"));
        next_temporary += 1;
        let statement = quote!(let #name = #expression;);
        if parameter_only {
            precompute_statements.push(statement);
        } else {
            statements.push(statement);
        }
        emitter.values.insert(
            *destination,
            Value {
                tokens: quote!(#name),
                parameter_only,
                literal: false,
                input: None,
            },
        );
    }
    let raw_outputs = (0..output_count)
        .map(|i| emitter.value(&Slot::Output(i)).map(|v| v.tokens))
        .collect::<Result<Vec<_>, _>>()?;
    let outputs = (0..output_count)
        .map(|i| emitter.read(&Slot::Output(i), Context::Call))
        .collect::<Result<Vec<_>, _>>()?;
    let used_names = |range: std::ops::Range<usize>| -> Vec<String> {
        range
            .filter(|i| emitter.used[*i])
            .map(|i| inputs[i].clone())
            .collect()
    };
    Ok(OptimizedBody {
        used_parameters: used_names(0..parameters.len()),
        used_arguments: used_names(parameters.len()..inputs.len()),
        precompute_statements,
        precomputed: emitter.precomputed.clone(),
        statements,
        outputs,
        raw_outputs,
        operations,
        precompute_operations,
    })
}

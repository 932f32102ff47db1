//! Symbolica's documented evaluator behind the project's own types: a list of
//! expressions over numbered inputs becomes one instruction stream (a
//! multivariate Horner scheme with common subexpressions shared across the
//! outputs, rational constants folded), which the code generator in xtask turns
//! into Rust. Nothing of Symbolica leaves this module: the stream is written in
//! [`Instruction`] and [`Slot`].

use std::collections::BTreeMap;

use symbolica::atom::{Atom, AtomCore};
use symbolica::evaluate::{self, OptimizationSettings};
use symbolica::symbol;

use crate::algebra::{AlgebraError, VariableMap};
use crate::variables::Var;
use crate::Expr;

/// A value of an instruction stream.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Slot {
    /// The input at this position of the evaluator's inputs.
    Input(usize),
    /// The constant at this position of [`InstructionStream::constants`].
    Constant(usize),
    /// An intermediate value (a slot the stream may write more than once).
    Temporary(usize),
    /// The output at this position.
    Output(usize),
}

/// One instruction: each writes its destination slot.
#[derive(Clone, Debug, PartialEq)]
pub enum Instruction {
    /// `destination = Σ arguments`.
    Add {
        /// The slot written.
        destination: Slot,
        /// The summands.
        arguments: Vec<Slot>,
    },
    /// `destination = Π arguments`.
    Mul {
        /// The slot written.
        destination: Slot,
        /// The factors.
        arguments: Vec<Slot>,
    },
    /// `destination = base^exponent`, an integer power.
    Pow {
        /// The slot written.
        destination: Slot,
        /// The base.
        base: Slot,
        /// The exponent.
        exponent: i64,
    },
    /// `destination = source`.
    Assign {
        /// The slot written.
        destination: Slot,
        /// The slot read.
        source: Slot,
    },
}

/// The instruction stream of a list of expressions.
#[derive(Clone, Debug, PartialEq)]
pub struct InstructionStream {
    /// The instructions, in order; output `i` is in [`Slot::Output`]`(i)` after the last.
    pub instructions: Vec<Instruction>,
    /// The floating-point constants the instructions read.
    pub constants: Vec<f64>,
}

/// The coefficient of a [`Monomial`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Coefficient {
    /// An exact constant.
    Constant(Expr),
    /// The placeholder `k_j` (an input of the evaluator).
    Placeholder(usize),
}

/// A coefficient times a product of powers of the arguments.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Monomial {
    /// The coefficient.
    pub coefficient: Coefficient,
    /// The power of each argument, in the arguments' order.
    pub powers: Vec<u16>,
}

/// A ratio of two sums of monomials in the arguments.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SplitRational {
    /// The numerator's monomials.
    pub numerator: Vec<Monomial>,
    /// The denominator's monomials.
    pub denominator: Vec<Monomial>,
}

fn placeholder(index: usize) -> Atom {
    Atom::var(symbol!(format!("k_{index}").as_str()))
}

/// The atoms of variables of the model's variable map.
fn variable_atoms(variables: &[Var]) -> Vec<Atom> {
    let map = VariableMap::get();
    variables
        .iter()
        .map(|v| Atom::var(map.symbol(*v)))
        .collect()
}

/// The instruction stream of `outputs` over the variables `inputs`
/// (sin and cos of each angle are the plain variables `sin_a`, `cos_a`).
pub fn instruction_stream(
    outputs: &[Expr],
    inputs: &[Var],
) -> Result<InstructionStream, AlgebraError> {
    let atoms: Vec<Atom> = outputs.iter().map(Expr::to_polynomial_atom).collect();
    stream_of_atoms(&atoms, &variable_atoms(inputs))
}

/// The instruction stream of ratios of sums of monomials over the inputs
/// `k_0 … k_{placeholders−1}` followed by `arguments`.
pub fn split_instruction_stream(
    outputs: &[SplitRational],
    placeholders: usize,
    arguments: &[Var],
) -> Result<InstructionStream, AlgebraError> {
    let argument_atoms = variable_atoms(arguments);
    let sum = |monomials: &[Monomial]| -> Atom {
        monomials
            .iter()
            .map(|monomial| {
                let coefficient = match &monomial.coefficient {
                    Coefficient::Constant(e) => e.to_polynomial_atom(),
                    Coefficient::Placeholder(index) => placeholder(*index),
                };
                let factors = argument_atoms
                    .iter()
                    .zip(&monomial.powers)
                    .flat_map(|(symbol, power)| std::iter::repeat_n(symbol, usize::from(*power)));
                factors.fold(coefficient, |product, factor| product * factor)
            })
            .fold(Atom::num(0), |sum, summand| sum + summand)
    };
    let atoms: Vec<Atom> = outputs
        .iter()
        .map(|o| &sum(&o.numerator) / &sum(&o.denominator))
        .collect();
    let mut inputs: Vec<Atom> = (0..placeholders).map(placeholder).collect();
    inputs.extend(argument_atoms);
    stream_of_atoms(&atoms, &inputs)
}

fn stream_of_atoms(atoms: &[Atom], inputs: &[Atom]) -> Result<InstructionStream, AlgebraError> {
    // One core: Symbolica's restricted mode allows one thread, and one thread
    // makes the Horner search deterministic.
    let settings = OptimizationSettings::default().cores(1);
    let evaluator = Atom::evaluator_multiple(atoms, inputs)
        .optimization_settings(settings)
        .build()
        .map_err(|e| AlgebraError::Evaluation(format!("building the evaluator: {e}")))?;
    let evaluator = evaluator.map_coeff(&|c| c.to_real().map(|r| r.to_f64()).unwrap_or(f64::NAN));
    let exported = evaluator.export_instructions();
    if !exported.sub_evaluators.is_empty() {
        return Err(AlgebraError::Evaluation(
            "the evaluator produced sub-evaluators, which the emitter does not support".into(),
        ));
    }
    // Slots other than inputs, constants and outputs are numbered in the
    // order they first appear.
    let mut temporaries: BTreeMap<evaluate::Slot, usize> = BTreeMap::new();
    let mut slot = |s: &evaluate::Slot| -> Slot {
        match s {
            evaluate::Slot::Param(i) => Slot::Input(*i),
            evaluate::Slot::Const(i) => Slot::Constant(*i),
            evaluate::Slot::Out(i) => Slot::Output(*i),
            other => {
                let next = temporaries.len();
                Slot::Temporary(*temporaries.entry(*other).or_insert(next))
            }
        }
    };
    let mut instructions = Vec::with_capacity(exported.instructions.len());
    for instruction in &exported.instructions {
        instructions.push(match instruction {
            evaluate::Instruction::Add(destination, arguments, ..) => Instruction::Add {
                destination: slot(destination),
                arguments: arguments.iter().map(&mut slot).collect(),
            },
            evaluate::Instruction::Mul(destination, arguments, ..) => Instruction::Mul {
                destination: slot(destination),
                arguments: arguments.iter().map(&mut slot).collect(),
            },
            evaluate::Instruction::Pow(destination, base, exponent, ..) => Instruction::Pow {
                destination: slot(destination),
                base: slot(base),
                exponent: *exponent,
            },
            evaluate::Instruction::Assign(destination, source) => Instruction::Assign {
                destination: slot(destination),
                source: slot(source),
            },
            other => {
                return Err(AlgebraError::Evaluation(format!(
                    "the evaluator emitted an instruction the emitter does not support: {other:?}"
                )))
            }
        });
    }
    Ok(InstructionStream {
        instructions,
        constants: exported.constants,
    })
}

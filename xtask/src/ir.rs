//! The emitter's input, written down: every kernel's instruction streams as
//! committed plain text (`generated/kernels.ir`), so that a change to the
//! emitter is checked in seconds, without deriving anything.
//!
//! `cargo xtask regenerate` derives and verifies the models, lowers each
//! kernel's exact outputs to Symbolica's instruction streams (both forms the
//! optimizer chooses between, see [`crate::optimize`]), writes them here, then
//! emits the Rust of `generated/src/gen/` from this text alone, as `cargo xtask
//! emit` does. The format is line-based and exact: one instruction per line,
//! every constant in Rust's shortest round-trip spelling of its f64.
//!
//! ```text
//! kernel paper f2 outputs 3
//! stream direct inputs 16 outputs 3 constants 2 instructions 40
//! constant 2.0
//! constant -0.5
//! mul t0 i0 i3
//! add o0 t0 c1
//! pow t1 i2 -1
//! set o1 t1
//! …
//! split coefficients 12
//! stream precomputation inputs 11 outputs 12 constants 0 instructions 30
//! …
//! stream call inputs 17 outputs 3 constants 1 instructions 20
//! …
//! ```
//!
//! Slots are `i` (an input), `c` (a constant), `t` (a temporary) and `o` (an
//! output), each with its position; instructions are `add`, `mul`, `pow` (the
//! base, then the integer exponent) and `set` (an assignment).

use std::fmt::Write as _;

use wip_derive::evaluation::{Instruction, InstructionStream, Slot};
use wip_derive::Variant;

use crate::kernel::Kernel;

/// The path of the committed intermediate representation, under the workspace root.
pub const IR_PATH: &str = "generated/kernels.ir";

/// The split form of a kernel: the parameter-only coefficients of its outputs'
/// monomials in the arguments, computed once, and one call over them.
#[derive(Clone, Debug, PartialEq)]
pub struct SplitStreams {
    /// How many coefficients `k_j` there are.
    pub coefficients: usize,
    /// The coefficients from the parameters (none when there are no coefficients).
    pub precomputation: Option<InstructionStream>,
    /// The outputs from the coefficients `k_0 … k_{n−1}` followed by the arguments.
    pub call: InstructionStream,
}

/// One kernel lowered to instruction streams: what the emitter needs of the derivation.
#[derive(Clone, Debug, PartialEq)]
pub struct LoweredKernel {
    /// How many outputs the kernel returns.
    pub outputs: usize,
    /// The direct form: the outputs from the parameters followed by the arguments.
    pub direct: InstructionStream,
    /// The split form.
    pub split: SplitStreams,
}

/// One kernel of one model, lowered.
#[derive(Clone, Debug, PartialEq)]
pub struct KernelIr {
    /// The model it belongs to.
    pub variant: Variant,
    /// The kernel.
    pub kernel: Kernel,
    /// Its instruction streams.
    pub lowered: LoweredKernel,
}

/// How many inputs each stream of a kernel reads, from the model's parameter
/// count and the kernel's arguments: the text records them, and the parser
/// refuses a stream whose count disagrees.
fn input_counts(variant: Variant, kernel: Kernel, coefficients: usize) -> (usize, usize, usize) {
    let parameters = crate::kernel::parameter_variables(variant).len();
    let arguments = kernel.arguments().len();
    (parameters + arguments, parameters, coefficients + arguments)
}

fn slot_text(slot: &Slot) -> String {
    match slot {
        Slot::Input(i) => format!("i{i}"),
        Slot::Constant(i) => format!("c{i}"),
        Slot::Temporary(i) => format!("t{i}"),
        Slot::Output(i) => format!("o{i}"),
    }
}

fn write_stream(
    text: &mut String,
    label: &str,
    inputs: usize,
    outputs: usize,
    stream: &InstructionStream,
) {
    let _ = writeln!(
        text,
        "stream {label} inputs {inputs} outputs {outputs} constants {} instructions {}",
        stream.constants.len(),
        stream.instructions.len()
    );
    for constant in &stream.constants {
        // `{:?}` is the shortest spelling that parses back to the same f64.
        let _ = writeln!(text, "constant {constant:?}");
    }
    for instruction in &stream.instructions {
        let line = match instruction {
            Instruction::Add {
                destination,
                arguments,
            }
            | Instruction::Mul {
                destination,
                arguments,
            } => {
                let op = if matches!(instruction, Instruction::Add { .. }) {
                    "add"
                } else {
                    "mul"
                };
                let mut line = format!("{op} {}", slot_text(destination));
                for argument in arguments {
                    line.push(' ');
                    line.push_str(&slot_text(argument));
                }
                line
            }
            Instruction::Pow {
                destination,
                base,
                exponent,
            } => format!(
                "pow {} {} {exponent}",
                slot_text(destination),
                slot_text(base)
            ),
            Instruction::Assign {
                destination,
                source,
            } => format!("set {} {}", slot_text(destination), slot_text(source)),
        };
        text.push_str(&line);
        text.push('\n');
    }
}

/// The text of the intermediate representation, deterministic for equal input.
pub fn to_text(kernels: &[KernelIr], header: &str) -> String {
    let mut text = String::new();
    for line in header.lines() {
        let _ = writeln!(text, "# {line}");
    }
    for ir in kernels {
        let lowered = &ir.lowered;
        let (direct_inputs, parameters, call_inputs) =
            input_counts(ir.variant, ir.kernel, lowered.split.coefficients);
        let _ = writeln!(
            text,
            "kernel {} {} outputs {}",
            ir.variant.name(),
            ir.kernel.name(),
            lowered.outputs
        );
        write_stream(
            &mut text,
            "direct",
            direct_inputs,
            lowered.outputs,
            &lowered.direct,
        );
        let _ = writeln!(text, "split coefficients {}", lowered.split.coefficients);
        if let Some(precomputation) = &lowered.split.precomputation {
            write_stream(
                &mut text,
                "precomputation",
                parameters,
                lowered.split.coefficients,
                precomputation,
            );
        }
        write_stream(
            &mut text,
            "call",
            call_inputs,
            lowered.outputs,
            &lowered.split.call,
        );
    }
    text
}

/// A reader of the text, line by line, whose errors name the line.
struct Lines<'a> {
    lines: std::iter::Peekable<std::iter::Enumerate<std::str::Lines<'a>>>,
    /// The number of the line last read, from 1.
    number: usize,
}

impl<'a> Lines<'a> {
    fn new(text: &'a str) -> Lines<'a> {
        Lines {
            lines: text.lines().enumerate().peekable(),
            number: 0,
        }
    }

    fn skip_comments(&mut self) {
        while let Some((_, line)) = self.lines.peek() {
            if line.starts_with('#') || line.trim().is_empty() {
                self.lines.next();
            } else {
                break;
            }
        }
    }

    /// The next line's words, or `None` at the end.
    fn next_words(&mut self) -> Option<Vec<&'a str>> {
        self.skip_comments();
        let (index, line) = self.lines.next()?;
        self.number = index + 1;
        Some(line.split_whitespace().collect())
    }

    fn error(&self, message: impl std::fmt::Display) -> String {
        format!("{IR_PATH}, line {}: {message}", self.number)
    }

    /// The next line, which must start with `keyword`.
    fn expect(&mut self, keyword: &str) -> Result<Vec<&'a str>, String> {
        match self.next_words() {
            Some(words) if words.first() == Some(&keyword) => Ok(words),
            Some(words) => Err(self.error(format!(
                "expected a `{keyword}` line, found `{}`",
                words.join(" ")
            ))),
            None => Err(self.error(format!("expected a `{keyword}` line, found the end"))),
        }
    }

    /// The count after `name` in `words` (`… name N …`).
    fn count(&self, words: &[&str], name: &str) -> Result<usize, String> {
        let position = words
            .iter()
            .position(|w| *w == name)
            .ok_or_else(|| self.error(format!("no `{name}` count")))?;
        words
            .get(position + 1)
            .and_then(|w| w.parse::<usize>().ok())
            .ok_or_else(|| self.error(format!("`{name}` takes a whole number")))
    }

    fn slot(&self, word: &str) -> Result<Slot, String> {
        let (kind, index) = word.split_at(word.len().min(1));
        let index: usize = index.parse().map_err(|_| {
            self.error(format!(
                "`{word}` is not a slot (i, c, t or o with a position)"
            ))
        })?;
        match kind {
            "i" => Ok(Slot::Input(index)),
            "c" => Ok(Slot::Constant(index)),
            "t" => Ok(Slot::Temporary(index)),
            "o" => Ok(Slot::Output(index)),
            _ => Err(self.error(format!(
                "`{word}` is not a slot (i, c, t or o with a position)"
            ))),
        }
    }

    /// One `stream` block with its label, checking its declared counts.
    fn stream(
        &mut self,
        label: &str,
        inputs: usize,
        outputs: usize,
    ) -> Result<InstructionStream, String> {
        let words = self.expect("stream")?;
        if words.get(1) != Some(&label) {
            return Err(self.error(format!("expected the `{label}` stream")));
        }
        for (name, expected) in [("inputs", inputs), ("outputs", outputs)] {
            let found = self.count(&words, name)?;
            if found != expected {
                return Err(self.error(format!(
                    "the `{label}` stream has {found} {name}; its kernel has {expected}"
                )));
            }
        }
        let constant_count = self.count(&words, "constants")?;
        let instruction_count = self.count(&words, "instructions")?;
        let mut constants = Vec::with_capacity(constant_count);
        for _ in 0..constant_count {
            let words = self.expect("constant")?;
            let value = match words.as_slice() {
                [_, value] => value.parse::<f64>().ok().filter(|v| v.is_finite()),
                _ => None,
            }
            .ok_or_else(|| self.error("a constant takes one finite number"))?;
            constants.push(value);
        }
        let mut instructions = Vec::with_capacity(instruction_count);
        for _ in 0..instruction_count {
            let words = self
                .next_words()
                .ok_or_else(|| self.error("the stream ends before its instructions do"))?;
            let check = |slot: Slot, this: &Self| -> Result<Slot, String> {
                let (position, bound, what) = match slot {
                    Slot::Input(i) => (i, inputs, "inputs"),
                    Slot::Constant(i) => (i, constant_count, "constants"),
                    Slot::Output(i) => (i, outputs, "outputs"),
                    Slot::Temporary(_) => return Ok(slot),
                };
                if position < bound {
                    Ok(slot)
                } else {
                    Err(this.error(format!(
                        "slot {} is past the stream's {bound} {what}",
                        slot_text(&slot)
                    )))
                }
            };
            let instruction = match words.as_slice() {
                [op @ ("add" | "mul"), destination, arguments @ ..] if !arguments.is_empty() => {
                    let destination = check(self.slot(destination)?, self)?;
                    let arguments = arguments
                        .iter()
                        .map(|a| check(self.slot(a)?, self))
                        .collect::<Result<Vec<_>, _>>()?;
                    if *op == "add" {
                        Instruction::Add {
                            destination,
                            arguments,
                        }
                    } else {
                        Instruction::Mul {
                            destination,
                            arguments,
                        }
                    }
                }
                ["pow", destination, base, exponent] => Instruction::Pow {
                    destination: check(self.slot(destination)?, self)?,
                    base: check(self.slot(base)?, self)?,
                    exponent: exponent
                        .parse()
                        .map_err(|_| self.error("a power takes an integer exponent"))?,
                },
                ["set", destination, source] => Instruction::Assign {
                    destination: check(self.slot(destination)?, self)?,
                    source: check(self.slot(source)?, self)?,
                },
                _ => {
                    return Err(self.error(format!(
                        "`{}` is not an instruction (add, mul, pow, set)",
                        words.join(" ")
                    )))
                }
            };
            instructions.push(instruction);
        }
        Ok(InstructionStream {
            instructions,
            constants,
        })
    }
}

fn variant_named(name: &str) -> Option<Variant> {
    [Variant::Paper, Variant::General]
        .into_iter()
        .find(|v| v.name() == name)
}

/// Reads the text back; an error names the line and what is wrong there.
pub fn from_text(text: &str) -> Result<Vec<KernelIr>, String> {
    let mut lines = Lines::new(text);
    let mut kernels: Vec<KernelIr> = Vec::new();
    while let Some(words) = lines.next_words() {
        let (variant, kernel, outputs) = match words.as_slice() {
            ["kernel", variant, kernel, "outputs", outputs] => {
                let variant = variant_named(variant).ok_or_else(|| {
                    lines.error(format!("`{variant}` is not a model (paper, general)"))
                })?;
                let kernel = Kernel::ALL
                    .into_iter()
                    .find(|k| k.name() == *kernel)
                    .ok_or_else(|| lines.error(format!("`{kernel}` is not a kernel")))?;
                let outputs: usize = outputs
                    .parse()
                    .map_err(|_| lines.error("`outputs` takes a whole number"))?;
                (variant, kernel, outputs)
            }
            _ => {
                return Err(lines.error(format!(
                    "expected `kernel MODEL NAME outputs N`, found `{}`",
                    words.join(" ")
                )))
            }
        };
        if kernels
            .iter()
            .any(|k| k.variant == variant && k.kernel == kernel)
        {
            return Err(lines.error(format!(
                "the kernel `{}` of the {variant} model appears twice",
                kernel.name()
            )));
        }
        let (direct_inputs, parameters, _) = input_counts(variant, kernel, 0);
        let direct = lines.stream("direct", direct_inputs, outputs)?;
        let split_words = lines.expect("split")?;
        let coefficients = lines.count(&split_words, "coefficients")?;
        let (_, _, call_inputs) = input_counts(variant, kernel, coefficients);
        // A split form with coefficients computes them first; one without has none.
        let precomputation = if coefficients > 0 {
            Some(lines.stream("precomputation", parameters, coefficients)?)
        } else {
            None
        };
        let call = lines.stream("call", call_inputs, outputs)?;
        kernels.push(KernelIr {
            variant,
            kernel,
            lowered: LoweredKernel {
                outputs,
                direct,
                split: SplitStreams {
                    coefficients,
                    precomputation,
                    call,
                },
            },
        });
    }
    Ok(kernels)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<KernelIr> {
        let (inputs, _, _) = input_counts(Variant::Paper, Kernel::GAlpha, 0);
        let direct = InstructionStream {
            instructions: vec![
                Instruction::Mul {
                    destination: Slot::Temporary(0),
                    arguments: vec![Slot::Input(0), Slot::Input(inputs - 1), Slot::Constant(0)],
                },
                Instruction::Pow {
                    destination: Slot::Temporary(1),
                    base: Slot::Temporary(0),
                    exponent: -2,
                },
                Instruction::Add {
                    destination: Slot::Output(0),
                    arguments: vec![Slot::Temporary(1), Slot::Constant(1)],
                },
            ],
            constants: vec![-0.1, 1.0 / 3.0],
        };
        let call = InstructionStream {
            instructions: vec![Instruction::Assign {
                destination: Slot::Output(0),
                source: Slot::Input(0),
            }],
            constants: vec![],
        };
        vec![KernelIr {
            variant: Variant::Paper,
            kernel: Kernel::GAlpha,
            lowered: LoweredKernel {
                outputs: 1,
                direct: direct.clone(),
                split: SplitStreams {
                    coefficients: 1,
                    precomputation: Some(InstructionStream {
                        instructions: vec![Instruction::Assign {
                            destination: Slot::Output(0),
                            source: Slot::Input(2),
                        }],
                        constants: vec![],
                    }),
                    call,
                },
            },
        }]
    }

    #[test]
    fn text_reads_back_to_the_same_streams_with_exact_constants() {
        let text = to_text(&sample(), "a header\nof two lines");
        assert!(text.starts_with("# a header\n# of two lines\n"), "{text}");
        let read = from_text(&text).unwrap();
        assert_eq!(read, sample());
        // The constants are the same f64s, bit for bit.
        assert_eq!(
            read[0].lowered.direct.constants[1].to_bits(),
            (1.0f64 / 3.0).to_bits()
        );
        assert_eq!(to_text(&read, "a header\nof two lines"), text);
    }

    #[test]
    fn malformed_text_is_refused_naming_the_line() {
        let text = to_text(&sample(), "header");
        let cases = [
            (
                "kernel paper g_alpha",
                "kernel paper no_such_kernel",
                "`no_such_kernel` is not a kernel",
            ),
            ("kernel paper", "kernel robot", "`robot` is not a model"),
            (
                "constant -0.1",
                "constant inf",
                "a constant takes one finite number",
            ),
            (
                "pow t1 t0 -2",
                "pow t1 t0 half",
                "a power takes an integer exponent",
            ),
            (
                "add o0 t1 c1",
                "add o0 t1 c9",
                "slot c9 is past the stream's 2 constants",
            ),
            ("add o0 t1 c1", "sub o0 t1 c1", "is not an instruction"),
            (
                "split coefficients 1",
                "split coefficients 2",
                "the `precomputation` stream has 1 outputs",
            ),
        ];
        for (from, to, message) in cases {
            assert!(text.contains(from), "{from}");
            let broken = text.replacen(from, to, 1);
            let error = from_text(&broken).unwrap_err();
            assert!(error.contains(message), "{to}: {error}");
            assert!(error.starts_with(&format!("{IR_PATH}, line ")), "{error}");
        }
        // A truncated file names the end.
        let truncated: String = text.lines().take(5).map(|l| format!("{l}\n")).collect();
        assert!(from_text(&truncated).unwrap_err().contains("ends before"));
    }
}

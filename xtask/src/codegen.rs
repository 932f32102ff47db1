//! `cargo xtask regenerate`: derive, verify, then emit the crate `wip-dynamics`
//! under `generated/`.
//!
//! The emitted files are built as Rust tokens (quote), parsed by syn and printed
//! by prettyplease, so the output does not depend on a rustfmt version. Writes
//! happen only when the content changes, each one atomically; `--check` writes
//! nothing and fails on any stale file with its diff and the fix command.

use std::collections::BTreeMap;
use std::path::Path;

use crate::files::{GeneratedFile, REGENERATE_COMMAND};

use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;
use wip_derive::description::{paper_parameters, Parameter, PARAMETERS};
use wip_derive::feedback::{derive_feedback, Feedback};
use wip_derive::lie::jacobian;
use wip_derive::motors::{derive_motors, MotorModel};
use wip_derive::regressor::{derive_regressor, momentum_form, reduce, MomentumForm, Regressor};
use wip_derive::sensors::{derive_sensors, with_dynamics, SensorModel};
use wip_derive::variables::REDUCED_ACCELERATIONS;
use wip_derive::variables::{
    Argument, Var, ALPHA, ALPHA_DOT, COS_ALPHA, INPUTS, STATE, TAU_L, TAU_R, THETA, THETA_DOT, V,
    VERSINE_ALPHA, X_O, Y_O,
};
use wip_derive::{derive, DerivedModel, Expr, Matrix, Variant};

use crate::ir::{self, KernelIr};
use crate::kernel::{parameter_variables, Kernel, IMU_STATE_COLUMNS};
use crate::optimize::{emit_body, lower, rust_name, OperationCount};
use crate::template;

/// An emitted kernel with its operation count, for the report and the docs.
pub struct KernelReport {
    /// The model it belongs to.
    pub variant: Variant,
    /// The kernel.
    pub kernel: Kernel,
    /// Its operations per call once the parameter-only values are precomputed.
    pub operations: OperationCount,
    /// The operations of the precomputation (the full kernel costs both).
    pub precompute_operations: OperationCount,
    /// How many parameter-only values the precomputation stores.
    pub precomputed: usize,
    /// How many outputs it returns.
    pub outputs: usize,
}

/// Everything `regenerate` produces: the files and the kernels' operation counts.
pub struct Generation {
    /// The files under `generated/`.
    pub files: Vec<GeneratedFile>,
    /// One report per kernel.
    pub kernels: Vec<KernelReport>,
    /// The checks that ran before emission, by name.
    pub checks: Vec<String>,
    /// The paper's claims, checked.
    pub verification: wip_verify::Verification,
}

/// The right-hand side f(x) + g(x) u of (13) as a column.
fn state_derivative_column(model: &DerivedModel) -> Matrix {
    let inputs = [Expr::var(TAU_R), Expr::var(TAU_L)];
    let mut entries = Vec::new();
    for i in 0..7 {
        let mut entry = model.drift.get(i, 0).clone();
        for (j, input) in inputs.iter().enumerate() {
            entry = &entry + &(model.input_fields.get(i, j) * input);
        }
        entries.push(entry);
    }
    Matrix::column(entries)
}

/// What one model's kernels are read from: the derivation, its feedback maps,
/// its sensors and its motors.
struct Sources<'a> {
    variant: Variant,
    model: &'a DerivedModel,
    feedback: &'a Feedback,
    /// The IMU's reading h(x, ν̇): the gyro's angular velocity, then the
    /// accelerometer's specific force.
    imu_reading: Vec<Expr>,
    motors: MotorModel,
    /// The general model's regressor and its null space with nothing known
    /// (one row per dependent column); the paper model's is not emitted.
    regressor: Option<(Regressor, Matrix)>,
    /// The general model's regressor in momentum form.
    momentum: Option<MomentumForm>,
    /// The paper model's composed IMU kernel's outputs in sin α and cos α
    /// (see [`imu_and_jacobians`]), derived once for both of its forms; the
    /// general model's is not emitted.
    composed_imu: Option<Vec<Expr>>,
}

impl<'a> Sources<'a> {
    fn new(
        variant: Variant,
        model: &'a DerivedModel,
        feedback: &'a Feedback,
    ) -> Result<Sources<'a>, String> {
        // Checked once per model: the reduced kernels' run-time assembly relies on it.
        require_pitch_only(model)?;
        let sensors: SensorModel =
            derive_sensors(model).map_err(|e| format!("deriving the sensors: {e}"))?;
        let regressor = match variant {
            Variant::Paper => None,
            Variant::General => Some(regressor_and_null_space(model)?),
        };
        let momentum = regressor
            .as_ref()
            .map(|(r, _)| momentum_form(r))
            .transpose()
            .map_err(|e| format!("deriving the momentum form: {e}"))?;
        let imu_reading: Vec<Expr> = sensors
            .angular_velocity
            .entries()
            .iter()
            .chain(sensors.specific_force.entries())
            .cloned()
            .collect();
        let composed_imu = match variant {
            Variant::Paper => Some(imu_and_jacobians(model, &imu_reading)?),
            Variant::General => None,
        };
        Ok(Sources {
            variant,
            model,
            feedback,
            imu_reading,
            motors: derive_motors(model).map_err(|e| format!("deriving the motors: {e}"))?,
            regressor,
            momentum,
            composed_imu,
        })
    }
}

/// The regressor and the rows n of its exact null space (Y n = 0), one per
/// dependent column d: n = e_d − Σ β_b e_b, from the reduction with nothing known.
fn regressor_and_null_space(model: &DerivedModel) -> Result<(Regressor, Matrix), String> {
    let regressor = derive_regressor(model).map_err(|e| format!("deriving the regressor: {e}"))?;
    let reduction = reduce(&regressor, &[]).map_err(|e| format!("reducing the regressor: {e}"))?;
    let columns = regressor.parameters.len();
    let index = |p: Var| regressor.parameters.iter().position(|q| *q == p);
    let mut null_space = Matrix::zeros(reduction.dependencies.len(), columns);
    for (row, (dependent, coefficients)) in reduction.dependencies.iter().enumerate() {
        let d = index(*dependent).ok_or("a dependent column is not a column")?;
        null_space.set(row, d, Expr::one());
        for (base, beta) in reduction.base.iter().zip(coefficients) {
            let b = index(base.pivot).ok_or("a base column is not a column")?;
            null_space.set(row, b, -beta);
        }
    }
    Ok((regressor, null_space))
}

/// Expressions of sin α and cos α rewritten in sin α and the versine
/// 1 − cos α: the canonical form writes sin² α as 1 − cos² α, which near the
/// upright cancels in rounding; in the versine it is 2 versine − versine²,
/// the 1s cancelled exactly here.
fn in_versine(outputs: &[Expr]) -> Result<Vec<Expr>, String> {
    let versine = &Expr::one() - &Expr::var(VERSINE_ALPHA);
    outputs
        .iter()
        .map(|e| e.substitute(&[(COS_ALPHA, &versine)]))
        .collect::<Result<Vec<Expr>, _>>()
        .map_err(|e| format!("an expression in the versine: {e}"))
}

/// The IMU's reading through the dynamics as numerators and denominators:
/// the gyro's three rows themselves (they do not depend on the
/// accelerations), then the accelerometer's three rows as n/δ, each n a
/// polynomial and each δ a function of α alone (a factor of det(Sᵀ M S)).
/// Fails if a denominator depends on anything but α.
fn imu_numerators(
    model: &DerivedModel,
    imu_reading: &[Expr],
) -> Result<(Vec<Expr>, Vec<Expr>), String> {
    let mut numerators = Vec::new();
    let mut denominators = Vec::new();
    for (i, entry) in imu_reading.iter().enumerate() {
        // The reading through the dynamics: ν̇ = f₂(x) + g(x) u substituted.
        let entry = &with_dynamics(model, entry)
            .map_err(|e| format!("the IMU's reading through the dynamics: {e}"))?;
        if i < 3 {
            numerators.push(entry.clone());
            continue;
        }
        let denominator = entry.denominator();
        for argument in IMU_STATE_COLUMNS
            .iter()
            .skip(1)
            .copied()
            .chain(INPUTS.iter().map(|v| Argument::Var(*v)))
        {
            if denominator.depends_on(argument) {
                return Err(format!(
                    "the IMU's row {i} has a denominator in `{}`",
                    argument.name()
                ));
            }
        }
        numerators.push(entry.numerator());
        denominators.push(denominator);
    }
    Ok((numerators, denominators))
}

/// Fails unless Sᵀ M S and Sᵀ E depend on α alone, which the Jacobians'
/// assembly at run time assumes.
fn require_pitch_only(model: &DerivedModel) -> Result<(), String> {
    let mass = &model.reduced_mass_matrix;
    let input = &model.reduced_input_matrix;
    for (what, entries) in [("S^T M S", mass.entries()), ("S^T E", input.entries())] {
        for entry in entries {
            let others = [
                Argument::Angle(THETA),
                Argument::Var(ALPHA_DOT),
                Argument::Var(V),
                Argument::Var(THETA_DOT),
                Argument::Var(X_O),
                Argument::Var(Y_O),
            ];
            for other in others {
                if entry.depends_on(other) {
                    return Err(format!(
                        "{what} depends on `{}`; the Jacobians' assembly assumes it depends on alpha only",
                        other.name()
                    ));
                }
            }
        }
    }
    Ok(())
}

/// The IMU's reading h(x, ν̇) and its exact derivatives by the state and by
/// ν̇, from which the wrappers assemble the Jacobians by x and u through the
/// dynamics' own (∂ν̇/∂x, ∂ν̇/∂u); in sin α and cos α.
fn imu_derivatives(sources: &Sources) -> Vec<Expr> {
    let reading = &sources.imu_reading;
    let mut derivatives = Vec::new();
    for entry in reading {
        derivatives.extend(IMU_STATE_COLUMNS.iter().map(|a| entry.partial(*a)));
    }
    for entry in reading {
        derivatives.extend(REDUCED_ACCELERATIONS.iter().map(|a| entry.partial(*a)));
    }
    derivatives
}

/// The composed kernel's outputs (see [`Kernel::ImuAndJacobians`]'s doc), in
/// sin α and cos α.
fn imu_and_jacobians(model: &DerivedModel, imu_reading: &[Expr]) -> Result<Vec<Expr>, String> {
    let (numerators, denominators) = imu_numerators(model, imu_reading)?;
    let mut outputs = numerators.clone();
    for entry in &numerators {
        outputs.extend(IMU_STATE_COLUMNS.iter().map(|a| entry.partial(*a)));
    }
    for entry in &numerators {
        outputs.extend(INPUTS.iter().map(|input| entry.partial(*input)));
    }
    outputs.extend(denominators.iter().cloned());
    outputs.extend(denominators.iter().map(|d| d.partial(ALPHA)));
    Ok(outputs)
}

/// The outputs of one kernel of one model, from the derivation, or `None` for
/// a kernel the model does not emit. The match is exhaustive: a new kernel has
/// no outputs until this function gives them, which is a compile error, not a
/// failure after a derivation.
///
/// The paper model's f₂, g and ẋ are emitted expanded. The general model's,
/// whose f₂ and g expanded as rational functions with a denominator free of
/// sin α cost 1419 and 416 operations and whose expanded Jacobians cost 17398
/// (enough to crash rustc's debug-info emission), are solved at run time from
/// the reduced equations (11), Sᵀ M S ν̇ = Sᵀ E τ − Sᵀ(M Ṡ ν + V), and so are
/// its f_ss and v_from_w, which contain f₂. For both models the Jacobians are
/// assembled at run time from the reduced equations' exact derivatives
/// (M_r ∂ν̇/∂x_j = ∂B_r/∂x_j τ − ∂h_r/∂x_j − ∂M_r/∂x_j ν̇, with a 3×3 solve):
/// for the paper model this is faster than the expanded Jacobians (715
/// operations with long dependency chains).
fn kernel_outputs(kernel: Kernel, sources: &Sources) -> Result<Option<Vec<Expr>>, String> {
    let model = sources.model;
    let feedback = sources.feedback;
    let expanded = sources.variant == Variant::Paper;
    let entries = |m: &Matrix| m.entries().to_vec();
    let f2_outputs = || entries(&model.f2());
    let g_outputs = || entries(&model.g_lower());
    let mass = &model.reduced_mass_matrix;
    let bias = &model.reduced_velocity_terms;
    let input = &model.reduced_input_matrix;
    let by_alpha =
        |m: &Matrix| -> Vec<Expr> { m.entries().iter().map(|e| e.partial(ALPHA)).collect() };
    let kinematics = || model.drift.select(&[0, 1, 2, 3], &[0]);
    Ok(match kernel {
        Kernel::F2 => expanded.then(f2_outputs),
        Kernel::G => expanded.then(g_outputs),
        Kernel::F2AndG => expanded.then(|| {
            let mut outputs = f2_outputs();
            outputs.extend(g_outputs());
            outputs
        }),
        Kernel::StateDerivative => expanded.then(|| entries(&state_derivative_column(model))),
        Kernel::ReducedTerms => Some(
            mass.entries()
                .iter()
                .chain(bias.entries())
                .chain(input.entries())
                .cloned()
                .collect(),
        ),
        Kernel::ReducedDerivatives => {
            let mut outputs = by_alpha(mass);
            outputs.extend(jacobian(bias, &STATE).entries().iter().cloned());
            outputs.extend(by_alpha(input));
            Some(outputs)
        }
        Kernel::Kinematics => Some(entries(&kinematics())),
        Kernel::KinematicsJacobian => Some(entries(&jacobian(&kinematics(), &STATE))),
        Kernel::DAlpha => Some(vec![model.d_alpha.clone()]),
        Kernel::GAlpha => Some(vec![model.g_alpha.clone()]),
        Kernel::G1PitchAndSpeed => Some(vec![feedback.g1_5.clone(), feedback.g1_6.clone()]),
        Kernel::FSs => expanded.then(|| vec![feedback.f_ss.clone()]),
        Kernel::VFromW => {
            expanded.then(|| vec![feedback.v1_of_w.clone(), feedback.v2_of_w.clone()])
        }
        Kernel::TorquesFromV => Some(vec![
            feedback.tau_r_of_v.clone(),
            feedback.tau_l_of_v.clone(),
        ]),
        Kernel::AxleRates => Some(
            INPUTS
                .iter()
                .map(|input| model.motor_power_of_state.partial(*input))
                .collect(),
        ),
        Kernel::TotalEnergy => Some(vec![model.total_energy_of_state.clone()]),
        // The IMU's reading h(x, ν̇) and its exact derivatives by the state and
        // by ν̇, from which the wrappers assemble the Jacobians by x and u
        // through the dynamics' own (∂ν̇/∂x, ∂ν̇/∂u).
        Kernel::ImuTerms => Some(sources.imu_reading.clone()),
        Kernel::ImuDerivatives => Some(in_versine(&imu_derivatives(sources))?),
        // The reading with ν̇ = f₂ + g u substituted, then differentiated: the
        // composed derivative, in which the terms the chain rule would add
        // and cancel in rounding are cancelled exactly. The accelerometer's
        // rows are emitted as their numerators over δ = det(Sᵀ M S), a
        // function of α alone, with δ and ∂δ/∂α after them: expanded over the
        // general model's parameters the quotients and their derivatives cost
        // hundreds of thousands of operations to precompute.
        Kernel::ImuAndJacobians => sources
            .composed_imu
            .as_deref()
            .map(in_versine)
            .transpose()?,
        Kernel::ImuAndJacobiansTilted => sources.composed_imu.clone(),
        // The motors' torques at the wheels from the voltages, and the voltages
        // that deliver given torques, at the state's rates.
        Kernel::MotorTorques => Some(entries(&sources.motors.torques_from_voltages)),
        Kernel::MotorVoltages => Some(entries(&sources.motors.voltages_from_torques)),
        Kernel::Regressor => sources.regressor.as_ref().map(|(regressor, _)| {
            let mut outputs = entries(&regressor.columns);
            outputs.extend(entries(&regressor.input));
            outputs
        }),
        Kernel::RegressorNullSpace => sources
            .regressor
            .as_ref()
            .map(|(_, null_space)| entries(null_space)),
        Kernel::MomentumRegressor => sources.momentum.as_ref().map(|form| {
            let mut outputs = entries(&form.momentum);
            outputs.extend(entries(&form.rest));
            outputs
        }),
    })
}

/// Lowers every kernel a model emits, in the order of [`Kernel::ALL`].
fn lower_model(
    variant: Variant,
    model: &DerivedModel,
    feedback: &Feedback,
) -> Result<Vec<KernelIr>, String> {
    let sources = Sources::new(variant, model, feedback)?;
    let parameters = parameter_variables(variant);
    let mut lowered = Vec::new();
    for kernel in Kernel::ALL {
        let Some(outputs) = kernel_outputs(kernel, &sources)? else {
            continue;
        };
        let name = kernel.name();
        lowered.push(KernelIr {
            variant,
            kernel,
            lowered: lower(&outputs, &parameters, kernel.arguments())
                .map_err(|e| format!("kernel `{name}` ({variant}): {e}"))?,
        });
    }
    Ok(lowered)
}

fn ident(name: &str) -> Ident {
    Ident::new(name, Span::call_site())
}

/// The parameters of a model, in field order.
fn parameters_of(variant: Variant) -> Vec<&'static Parameter> {
    match variant {
        Variant::Paper => paper_parameters().collect(),
        Variant::General => PARAMETERS.iter().collect(),
    }
}

fn describe(operations: &OperationCount) -> String {
    format!(
        "{} additions, {} multiplications, {} divisions, {} negations ({} in all)",
        operations.additions,
        operations.multiplications,
        operations.divisions,
        operations.negations,
        operations.total()
    )
}

/// Emits one kernel in its three forms: `name(p, …)` (from the parameters),
/// `name_precompute(p)` (the parameter-only values) and `name_with(c, …)`
/// (one call from those values).
fn emit_kernel(ir: &KernelIr) -> Result<(TokenStream, KernelReport), String> {
    let variant = ir.variant;
    let name = ir.kernel.name();
    let arguments = ir.kernel.arguments();
    let names =
        |variables: &[Var]| -> Vec<String> { variables.iter().copied().map(rust_name).collect() };
    let body = emit_body(
        &ir.lowered,
        &names(&parameter_variables(variant)),
        &names(arguments),
    )
    .map_err(|e| format!("kernel `{name}` ({variant}): {e}"))?;
    let parameter_bindings: Vec<TokenStream> = body
        .used_parameters
        .iter()
        .map(|field| {
            let field = ident(field);
            quote!(let #field = p.#field;)
        })
        .collect();
    // An argument the kernel does not read keeps its place, named `_name`.
    let argument_names: Vec<Ident> = arguments
        .iter()
        .map(|a| {
            let name = rust_name(*a);
            if body.used_arguments.contains(&name) {
                ident(&name)
            } else {
                ident(&format!("_{name}"))
            }
        })
        .collect();
    let argument_list: Vec<TokenStream> =
        argument_names.iter().map(|name| quote!(#name: T)).collect();
    let count = proc_macro2::Literal::usize_unsuffixed(ir.lowered.outputs);
    let stored = proc_macro2::Literal::usize_unsuffixed(body.precomputed.len());
    let precompute = ident(&format!("{name}_precompute"));
    let with = ident(&format!("{name}_with"));
    let mut total = body.operations;
    total += body.precompute_operations;
    let doc = template::doc_attributes(&format!(
        "{}\n\nOperations from the parameters: {}. With the {} parameter-only values of [`{}`] precomputed: {} per call.",
        ir.kernel.doc(),
        describe(&total),
        body.precomputed.len(),
        precompute,
        describe(&body.operations),
    ));
    let precompute_doc = template::doc_attributes(&format!(
        "The parameter-only values of [`{}`], for [`{}`]: {}.",
        name,
        with,
        describe(&body.precompute_operations)
    ));
    let with_doc = template::doc_attributes(&format!(
        "[`{}`] from the values of [`{}`]: {}.",
        name,
        precompute,
        describe(&body.operations)
    ));
    let c = if body.precomputed.is_empty() {
        ident("_c")
    } else {
        ident("c")
    };
    let p = if body.used_parameters.is_empty() {
        ident("_p")
    } else {
        ident("p")
    };
    let precompute_statements = &body.precompute_statements;
    let precomputed = &body.precomputed;
    let statements = &body.statements;
    let outputs = &body.outputs;
    let name = ident(name);
    let tokens = quote! {
        #doc
        #[inline]
        #[must_use]
        pub fn #name<T: Real>(p: &Params<T>, #(#argument_list),*) -> [T; #count] {
            #with(&#precompute(p), #(#argument_names),*)
        }

        #precompute_doc
        #[inline]
        #[must_use]
        pub fn #precompute<T: Real>(#p: &Params<T>) -> [T; #stored] {
            #(#parameter_bindings)*
            #(#precompute_statements)*
            [#(#precomputed),*]
        }

        #with_doc
        #[inline]
        #[must_use]
        pub fn #with<T: Real>(#c: &[T; #stored], #(#argument_list),*) -> [T; #count] {
            #(#statements)*
            [#(#outputs),*]
        }
    };
    Ok((
        tokens,
        KernelReport {
            variant,
            kernel: ir.kernel,
            operations: body.operations,
            precompute_operations: body.precompute_operations,
            precomputed: body.precomputed.len(),
            outputs: ir.lowered.outputs,
        },
    ))
}

/// Formats tokens as a Rust file with prettyplease, under the generated header.
fn format_file(tokens: TokenStream, inputs: &str) -> Result<String, String> {
    let text = tokens.to_string();
    let file: syn::File = syn::parse2(tokens).map_err(|e| {
        format!(
            "the emitted tokens do not parse as Rust: {e}; tokens: {}",
            &text[..text.len().min(3000)]
        )
    })?;
    Ok(format!(
        "// @generated by {REGENERATE_COMMAND}. Do not edit by hand.\n// Inputs: {inputs}.\n\n{}",
        prettyplease::unparse(&file)
    ))
}

/// The inputs named in every header.
const PAPER_INPUTS: &str = "wip-derive's paper model (Variant::Paper: c_x = 0, I_xz = 0) and its feedback maps, verified by wip-verify";
const GENERAL_INPUTS: &str = "wip-derive's general model (Variant::General: c_x, I_xz, J_r, N free) and its feedback maps, verified by wip-verify";

/// Fails, naming the first one, if a check that the generated code or the
/// controllers rely on failed.
pub fn require_verified(verification: &wip_verify::Verification) -> Result<(), String> {
    match verification.failed_requirements().first() {
        Some(first) => Err(format!(
            "check `{}` ({}) failed and the generated code relies on it; nothing was written",
            first.id, first.claim
        )),
        None => Ok(()),
    }
}

/// The audit's two files under `generated/`, written by `regenerate` and `verify`.
pub fn verification_files(verification: &wip_verify::Verification) -> Vec<GeneratedFile> {
    vec![
        GeneratedFile {
            relative_path: "generated/VERIFICATION.md",
            contents: wip_verify::report::to_markdown(verification),
        },
        GeneratedFile {
            relative_path: "generated/verification.json",
            contents: wip_verify::report::to_json(verification),
        },
    ]
}

/// The header of the committed intermediate representation.
const IR_HEADER: &str = "@generated by cargo xtask regenerate. Do not edit by hand.
The emitter's input: every kernel of both models lowered to Symbolica's instruction
streams (the direct and the split form), from the verified derivation.
`cargo xtask emit` writes generated/src/gen/ from this file alone.";

/// Everything the emitter produces from the intermediate representation: the
/// files of `generated/src/gen/` and the kernels' operation counts.
pub struct Emission {
    /// The files under `generated/src/gen/`.
    pub files: Vec<GeneratedFile>,
    /// One report per kernel.
    pub kernels: Vec<KernelReport>,
}

/// Derives both models, verifies the paper's claims, lowers every kernel, and
/// emits every file of `generated/` from the lowered kernels' text (the
/// intermediate representation read back, as `cargo xtask emit` reads it).
pub fn generate() -> Result<Generation, String> {
    let model = derive(Variant::Paper).map_err(|e| format!("deriving the paper model: {e}"))?;
    let feedback =
        derive_feedback(&model).map_err(|e| format!("deriving the feedback maps: {e}"))?;
    let checks = wip_verify::prerequisites::verify_for_codegen(&model, &feedback)
        .map_err(|e| format!("verification failed, nothing was written: {e}"))?;
    let general =
        derive(Variant::General).map_err(|e| format!("deriving the general model: {e}"))?;
    let verification = wip_verify::verify_models(&model, &feedback, &general)
        .map_err(|e| format!("{e}; nothing was written"))?;
    require_verified(&verification)?;

    let general_feedback = derive_feedback(&general)
        .map_err(|e| format!("deriving the general model's feedback maps: {e}"))?;

    let mut lowered = lower_model(Variant::Paper, &model, &feedback)?;
    lowered.extend(lower_model(Variant::General, &general, &general_feedback)?);
    let ir_text = ir::to_text(&lowered, IR_HEADER);
    let emission = emit(&ir::from_text(&ir_text)?)?;
    let mut files = emission.files;
    files.push(GeneratedFile {
        relative_path: ir::IR_PATH,
        contents: ir_text,
    });
    files.extend(verification_files(&verification));
    Ok(Generation {
        files,
        kernels: emission.kernels,
        checks,
        verification,
    })
}

/// Emits `generated/src/gen/` from the committed `generated/kernels.ir` under `root`.
pub fn emit_from_committed(root: &Path) -> Result<Emission, String> {
    let path = root.join(ir::IR_PATH);
    let text = std::fs::read_to_string(&path).map_err(|e| {
        format!(
            "cannot read {}: {e}; `{REGENERATE_COMMAND}` writes it",
            path.display()
        )
    })?;
    emit(&ir::from_text(&text)?)
}

/// Emits the files of `generated/src/gen/` from the lowered kernels alone: no
/// derivation, no Symbolica.
pub fn emit(lowered: &[KernelIr]) -> Result<Emission, String> {
    let mut kernels = Vec::new();
    let mut kernel_files = Vec::new();
    for variant in [Variant::Paper, Variant::General] {
        let mut kernel_tokens = Vec::new();
        for ir in lowered.iter().filter(|ir| ir.variant == variant) {
            let (tokens, report) = emit_kernel(ir)?;
            kernel_tokens.push(tokens);
            kernels.push(report);
        }
        let params = match variant {
            Variant::Paper => quote!(super::paper_params::Params),
            Variant::General => quote!(super::params::Params),
        };
        kernel_files.push(quote! {
            //! Optimized kernels emitted from the derivation: one function per group of
            //! outputs, each with common subexpressions shared across its outputs.
            //!
            //! Every kernel takes the parameters and the sine and cosine of the angles it
            //! needs, so that a caller computes each `sin_cos` once. Each comes in three
            //! forms: `name(p, …)`, and `name_precompute(p)` (the values that depend on
            //! the parameters only) with `name_with(c, …)` (the rest of one call). The
            //! functions of the module above wrap them with the types of the public API.
            //!
            //! Every kernel is generic over the float type `T: Real` (f64 or f32); each
            //! constant is written in f64 and rounded once to `T` by `T::constant`.
            #![allow(clippy::all, clippy::pedantic)]
            use #params;
            use crate::Real;
            #(#kernel_tokens)*
        });
    }
    // The length of each emitted kernel's precomputed array, for `Model`'s
    // fields; a wrapper that calls a kernel the model does not emit is an
    // error in `template::functions_and_model`.
    let precomputed = |variant: Variant| -> BTreeMap<Kernel, usize> {
        kernels
            .iter()
            .filter(|k| k.variant == variant)
            .map(|k| (k.kernel, k.precomputed))
            .collect()
    };
    let paper_parameters = parameters_of(Variant::Paper);
    let general_parameters = parameters_of(Variant::General);
    let [paper_kernels, general_kernels]: [TokenStream; 2] = kernel_files
        .try_into()
        .map_err(|_| "expected one kernel file per model".to_string())?;
    let files = vec![
        GeneratedFile {
            relative_path: "generated/src/gen/mod.rs",
            contents: format_file(template::gen_mod_rs(), PAPER_INPUTS)?,
        },
        GeneratedFile {
            relative_path: "generated/src/gen/dynamics.rs",
            contents: format_file(template::dynamics_rs()?, PAPER_INPUTS)?,
        },
        GeneratedFile {
            relative_path: "generated/src/gen/paper.rs",
            contents: format_file(
                template::paper_rs(&precomputed(Variant::Paper))?,
                PAPER_INPUTS,
            )?,
        },
        GeneratedFile {
            relative_path: "generated/src/gen/paper_params.rs",
            contents: format_file(template::paper_params_rs(&paper_parameters), PAPER_INPUTS)?,
        },
        GeneratedFile {
            relative_path: "generated/src/gen/kernels.rs",
            contents: format_file(paper_kernels, PAPER_INPUTS)?,
        },
        GeneratedFile {
            relative_path: "generated/src/gen/general/mod.rs",
            contents: format_file(
                template::general_rs(&precomputed(Variant::General))?,
                GENERAL_INPUTS,
            )?,
        },
        GeneratedFile {
            relative_path: "generated/src/gen/general/params.rs",
            contents: format_file(
                template::general_params_rs(&general_parameters),
                GENERAL_INPUTS,
            )?,
        },
        GeneratedFile {
            relative_path: "generated/src/gen/general/kernels.rs",
            contents: format_file(general_kernels, GENERAL_INPUTS)?,
        },
    ];
    Ok(Emission { files, kernels })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::files::{ensure_files, Mode};

    /// The committed `generated/` is what `cargo xtask regenerate` would write
    /// (the `#[test]` that runs `--check`). The committed files were written by
    /// another process, so their equality with this one's generation is also
    /// the check that generation is deterministic: two runs of the derivation,
    /// the audit, the lowering and the emitter, in different processes with
    /// different histories, give the same bytes.
    #[test]
    fn a_fresh_generation_reproduces_the_committed_files_byte_for_byte() {
        let _guard = wip_derive::exclusive::symbolica_lock();
        let generation = generate().unwrap();
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
        if let Err(message) = ensure_files(root, &generation.files, Mode::Check) {
            panic!("{message}");
        }
    }

    /// The emitter alone, from the committed lowered kernels, writes the
    /// committed `generated/src/gen/` (what `cargo xtask emit --check` runs), and
    /// twice the same bytes: a change to the emitter is checked here in seconds.
    #[test]
    fn the_committed_kernels_emit_the_committed_crate_deterministically() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
        let first = emit_from_committed(root).unwrap();
        if let Err(message) = ensure_files(root, &first.files, Mode::Check) {
            panic!("{message}");
        }
        let second = emit_from_committed(root).unwrap();
        assert_eq!(first.files, second.files);
        // Both models' kernels are in the file.
        for variant in [Variant::Paper, Variant::General] {
            assert!(first.kernels.iter().any(|k| k.variant == variant));
        }
    }
}

//! The task runner of wipsym: `cargo xtask <task>` (aliased in `.cargo/config.toml`).
//!
//! Tasks:
//! - `derive`: derive both models, print them readably, and write
//!   `target/wipsym/derived-model.md` (LaTeX in Markdown).
//! - `verify [--check]`: derive and check every claim of the paper, writing
//!   `generated/VERIFICATION.md` and `generated/verification.json`.
//! - `regenerate [--check]`: derive, verify, then emit the crate `wip-dynamics`
//!   under `generated/` ([`codegen`]); `--check` writes nothing and fails on
//!   stale output.
//! - `emit [--check]`: only the emitter, from the committed lowered kernels
//!   (`generated/kernels.ir`, [`ir`]) to `generated/src/gen/`, in seconds and
//!   without Symbolica: the loop of a change to the emitter.
//! - `audit --robot FILE`: the paper's claims at one robot's parameters
//!   ([`audit`]).
//!
//! Modules: [`codegen`] (the generation: sources, lowering, emission),
//! [`optimize`] (Symbolica's instruction stream lowered, then printed as Rust),
//! [`ir`] (the committed lowered kernels), [`kernel`] (the kernels, named
//! once), [`template`] (the emitted public functions and types), [`files`]
//! (writing on change, atomically, or checking).
//!
//! Symbolica prints its restricted-mode banner on standard output, so anything
//! meant for tools is written to files, never to standard output.

mod audit;
mod codegen;
mod files;
mod ir;
mod kernel;
mod optimize;
mod template;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use wip_derive::printed::{compare_energies, Comparison};
use wip_derive::proofs::{constraint_times_null_space, energy_balance_residual};
use wip_derive::{derive, DerivedModel, Matrix, Variant};

const USAGE: &str = "usage: cargo xtask derive [--markdown PATH]
       cargo xtask verify [--check]
       cargo xtask regenerate [--check]
       cargo xtask emit [--check]
       cargo xtask peer-expressions --out PATH
       cargo xtask audit --robot FILE

tasks:
  derive      derive the paper and general models, print f, g, D_alpha, G_alpha, M, V,
              and write them as LaTeX in Markdown (default: target/wipsym/derived-model.md)
  verify      check the paper's claims against the derivation, print a table, and write
              generated/VERIFICATION.md and generated/verification.json (--check: write nothing)
  regenerate  derive, verify, then emit the crate wip-dynamics under generated/;
              with --check, write nothing and fail if generated/ is stale
  emit        only the emitter: write generated/src/gen/ from the committed lowered kernels
              (generated/kernels.ir) without deriving, in seconds (--check: write nothing)
  peer-expressions  write the paper model's f and g of (13) as text, one
              `name = expression` per line, for the SymPy peer of the benchmarks
              (peers/sympy/sympy_peer.py)
  audit       print the verdicts of the paper's claims at one robot's parameters (a
              robots/*.toml file): Section V's sign conditions exactly, f_ss's range and
              the largest feasible alpha_r on the emitted model, the rotors' coupling";

/// A failure of a task, with the exit code it maps to.
#[derive(Debug)]
pub(crate) enum TaskError {
    /// Bad command-line input (exit code 2).
    Usage(String),
    /// The task ran and failed (exit code 1).
    Failed(String),
}

fn main() -> ExitCode {
    let arguments: Vec<String> = std::env::args().skip(1).collect();
    match run(&arguments) {
        Ok(()) => ExitCode::SUCCESS,
        Err(TaskError::Usage(message)) => {
            eprintln!("error: {message}\n\n{USAGE}");
            ExitCode::from(2)
        }
        Err(TaskError::Failed(message)) => {
            eprintln!("error: {message}");
            ExitCode::from(1)
        }
    }
}

fn run(arguments: &[String]) -> Result<(), TaskError> {
    let Some((task, rest)) = arguments.split_first() else {
        return Err(TaskError::Usage("no task given".into()));
    };
    match task.as_str() {
        "derive" => {
            let markdown = parse_derive_flags(rest)?;
            task_derive(&markdown)
        }
        "regenerate" => {
            let mode = parse_regenerate_flags(rest, "regenerate")?;
            task_regenerate(mode)
        }
        "verify" => {
            let mode = parse_regenerate_flags(rest, "verify")?;
            task_verify(mode)
        }
        "emit" => {
            let mode = parse_regenerate_flags(rest, "emit")?;
            task_emit(mode)
        }
        "peer-expressions" => {
            let path = match rest {
                [flag, path] if flag == "--out" => PathBuf::from(path),
                _ => {
                    return Err(TaskError::Usage(
                        "`peer-expressions` takes `--out PATH`".into(),
                    ))
                }
            };
            task_peer_expressions(&path)
        }
        "audit" => {
            let path = match rest {
                [flag, path] if flag == "--robot" => PathBuf::from(path),
                _ => return Err(TaskError::Usage("`audit` takes `--robot FILE`".into())),
            };
            audit::task_audit(&path)
        }
        "-h" | "--help" | "help" => {
            eprintln!("{USAGE}");
            Ok(())
        }
        other => Err(TaskError::Usage(format!(
            "unknown task `{other}` (accepted: derive, verify, regenerate, emit, peer-expressions, audit)"
        ))),
    }
}

fn parse_derive_flags(flags: &[String]) -> Result<PathBuf, TaskError> {
    let mut markdown = target_directory().join("wipsym").join("derived-model.md");
    let mut i = 0;
    while i < flags.len() {
        match flags[i].as_str() {
            "--markdown" => {
                let path = flags
                    .get(i + 1)
                    .ok_or_else(|| TaskError::Usage("`--markdown` needs a file path".into()))?;
                markdown = PathBuf::from(path);
                i += 2;
            }
            other => {
                return Err(TaskError::Usage(format!(
                    "unknown flag `{other}` for `derive` (accepted: --markdown PATH)"
                )))
            }
        }
    }
    Ok(markdown)
}

fn parse_regenerate_flags(flags: &[String], task: &str) -> Result<files::Mode, TaskError> {
    let mut mode = files::Mode::Write;
    for flag in flags {
        match flag.as_str() {
            "--check" => mode = files::Mode::Check,
            other => {
                return Err(TaskError::Usage(format!(
                    "unknown flag `{other}` for `{task}` (accepted: --check)"
                )))
            }
        }
    }
    Ok(mode)
}

fn print_verification(verification: &wip_verify::Verification) {
    println!("{:<28} {:>5}  {:<25} claim", "check", "eq.", "verdict");
    for c in &verification.checks {
        println!(
            "{:<28} {:>5}  {:<25} {}",
            c.id,
            c.equation,
            c.verdict.as_str(),
            c.claim
        );
        if let Some(correction) = &c.correction {
            println!("{:<36}{:<25} {}", "", "", correction);
        }
    }
    let l = &verification.lie;
    println!(
        "dim G0 = {}, dim G1 = {}, closure {:?}, strongly accessible {}, r = {:?}, K = {:?}, max relative degree {}",
        l.dim_g0, l.dim_g1, l.closure_dims, l.strongly_accessible, l.r, l.k, l.max_relative_degree
    );
}

fn task_verify(mode: files::Mode) -> Result<(), TaskError> {
    // Only the audit: no kernels are optimized or emitted.
    let verification = wip_verify::verify().map_err(failed)?;
    print_verification(&verification);
    codegen::require_verified(&verification).map_err(failed)?;
    let reports = codegen::verification_files(&verification);
    for path in files::ensure_files(&workspace_root(), &reports, mode).map_err(failed)? {
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// Writes f and g of the paper model in Symbolica's canonical text (with
/// `sin(alpha)`, `cos(alpha)` and `^` for powers), for the SymPy peer.
fn task_peer_expressions(path: &Path) -> Result<(), TaskError> {
    let model = derive(Variant::Paper).map_err(failed)?;
    let mut text = String::from(
        "# The paper model's drift f and input fields g of (13), rows 1-7, written by\n# `cargo xtask peer-expressions`; the input of peers/sympy/sympy_peer.py.\n",
    );
    for i in 0..7 {
        let _ = writeln!(
            text,
            "f_{} = {}",
            i + 1,
            model.drift.get(i, 0).canonical_string()
        );
    }
    for i in 0..7 {
        for j in 0..2 {
            let _ = writeln!(
                text,
                "g_{}_{} = {}",
                i + 1,
                j + 1,
                model.input_fields.get(i, j).canonical_string()
            );
        }
    }
    write_atomically(path, &text)?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

/// Emits `generated/src/gen/` from the committed lowered kernels alone.
fn task_emit(mode: files::Mode) -> Result<(), TaskError> {
    let root = workspace_root();
    let emission = codegen::emit_from_committed(&root).map_err(failed)?;
    print_written(files::ensure_files(&root, &emission.files, mode).map_err(failed)?);
    Ok(())
}

fn print_written(written: Vec<PathBuf>) {
    if written.is_empty() {
        println!("generated/ is up to date");
    }
    for path in written {
        println!("wrote {}", path.display());
    }
}

fn task_regenerate(mode: files::Mode) -> Result<(), TaskError> {
    let generation = codegen::generate().map_err(failed)?;
    print_verification(&generation.verification);
    println!("verified before emission:");
    for check in &generation.checks {
        println!("  ok  {check}");
    }
    println!(
        "kernels: operations (add + mul + div + neg) from the parameters, then per call with the parameter-only values precomputed:"
    );
    let mut totals = [optimize::OperationCount::default(); 2];
    for kernel in &generation.kernels {
        let mut full = kernel.operations;
        full += kernel.precompute_operations;
        let o = kernel.operations;
        println!(
            "  {:<8} {:<24} {:>2} outputs: {:>5} from the parameters; per call {:>4} add {:>4} mul {:>3} div {:>3} neg ({} precomputed)",
            kernel.variant.name(),
            kernel.kernel.name(),
            kernel.outputs,
            full.total(),
            o.additions,
            o.multiplications,
            o.divisions,
            o.negations,
            kernel.precomputed,
        );
        totals[0] += full;
        totals[1] += o;
    }
    println!(
        "  all kernels: {} from the parameters, {} per call",
        totals[0].total(),
        totals[1].total()
    );
    print_written(files::ensure_files(&workspace_root(), &generation.files, mode).map_err(failed)?);
    Ok(())
}

/// The workspace's target directory (`CARGO_TARGET_DIR` if set).
fn target_directory() -> PathBuf {
    if let Some(dir) = std::env::var_os("CARGO_TARGET_DIR") {
        return PathBuf::from(dir);
    }
    workspace_root().join("target")
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

fn failed(e: impl std::fmt::Display) -> TaskError {
    TaskError::Failed(e.to_string())
}

fn task_derive(markdown_path: &Path) -> Result<(), TaskError> {
    let mut models = Vec::new();
    for variant in [Variant::Paper, Variant::General] {
        let model =
            derive(variant).map_err(|e| failed(format!("deriving the {variant} model: {e}")))?;
        // The derivation's own exact checks, repeated here so the task reports them.
        if !constraint_times_null_space(&model).is_zero() {
            return Err(failed(format!("{variant} model: A S is not zero")));
        }
        let residual = energy_balance_residual(&model).map_err(failed)?;
        if !residual.is_zero() {
            return Err(failed(format!(
                "{variant} model: dE/dt - P = {residual}, not zero"
            )));
        }
        models.push(model);
    }
    for model in &models {
        print_model(model);
    }
    let comparisons = compare_energies(&models[0]).map_err(failed)?;
    println!("\nSection II, printed energies against the derivation:");
    for c in &comparisons {
        println!(
            "  ({}) {}: {}",
            c.equation,
            c.claim,
            describe(&c.comparison)
        );
    }
    let markdown = markdown_report(&models, &comparisons);
    write_atomically(markdown_path, &markdown)?;
    println!("\nwrote {}", markdown_path.display());
    Ok(())
}

fn describe(c: &Comparison) -> String {
    match c {
        Comparison::Matches => "matches".into(),
        Comparison::MatchesUnderConvention(why) => format!("matches under a convention: {why}"),
        Comparison::Differs { correction } => format!("differs; correction: {correction}"),
    }
}

fn print_model(model: &DerivedModel) {
    let title = match model.variant {
        Variant::Paper => "paper model (c_x = 0, I_xz = 0)",
        Variant::General => "general model (c_x, I_xz, J_r, N symbolic)",
    };
    println!("\n=== {title}");
    println!(
        "state x = [x_o, y_o, theta, alpha, alpha_dot, v, theta_dot], input u = [tau_r, tau_l]"
    );
    println!(
        "D_alpha = -R^2 det((S^T M S) on (alpha_dot, v)):\n  {}",
        model.d_alpha.pretty()
    );
    println!(
        "G_alpha = R^2 (S^T M S)_(theta_dot, theta_dot):\n  {}",
        model.g_alpha.pretty()
    );
    for i in 0..7 {
        println!("f[{}] = {}", i + 1, model.drift.get(i, 0).pretty());
    }
    for i in 4..7 {
        for j in 0..2 {
            println!(
                "g[{}][{}] = {}",
                i + 1,
                j + 1,
                model.input_fields.get(i, j).pretty()
            );
        }
    }
    print_matrix("M", &model.mass_matrix);
    print_matrix("V", &model.velocity_terms);
}

fn print_matrix(name: &str, m: &Matrix) {
    for i in 0..m.rows() {
        for j in 0..m.columns() {
            let e = m.get(i, j);
            if e.is_zero() {
                continue;
            }
            if m.columns() == 1 {
                println!("{name}[{}] = {}", i + 1, e.pretty());
            } else {
                println!("{name}[{}][{}] = {}", i + 1, j + 1, e.pretty());
            }
        }
    }
}

fn latex_matrix_entries(out: &mut String, name: &str, m: &Matrix) {
    for i in 0..m.rows() {
        for j in 0..m.columns() {
            let e = m.get(i, j);
            if e.is_zero() {
                continue;
            }
            let index = if m.columns() == 1 {
                format!("{}", i + 1)
            } else {
                format!("{}{}", i + 1, j + 1)
            };
            let _ = writeln!(out, "$$ {name}_{{{index}}} = {} $$\n", e.to_latex());
        }
    }
}

fn markdown_report(
    models: &[DerivedModel],
    comparisons: &[wip_derive::printed::SectionIiDifference],
) -> String {
    let mut out = String::new();
    out.push_str("<!-- Generated by `cargo xtask derive`; do not edit by hand. -->\n");
    out.push_str("# The derived model of the wheeled inverted pendulum\n\n");
    out.push_str("Pathak, Franch, Agrawal (IEEE T-RO 2005), Section II, derived with Symbolica.\n");
    out.push_str("State $x = [x_o, y_o, \\theta, \\alpha, \\dot\\alpha, v, \\dot\\theta]$ (12), input $u = [\\tau_r, \\tau_l]$.\n");
    out.push_str("Every entry is in the canonical form of `wip_derive::algebra`.\n\n");
    out.push_str(
        "Conventions: $D_\\alpha = -R^2 \\det$ of the $(\\dot\\alpha, v)$ block of $S^T M S$ and ",
    );
    out.push_str("$G_\\alpha = R^2 (S^T M S)_{\\dot\\theta\\dot\\theta}$; with these signs they equal (80) and (81).\n\n");
    out.push_str("## Printed energies of Section II against the derivation\n\n| equation | claim | verdict |\n|---|---|---|\n");
    for c in comparisons {
        let _ = writeln!(
            out,
            "| ({}) | {} | {} |",
            c.equation,
            c.claim,
            describe(&c.comparison)
        );
    }
    for model in models {
        let _ = writeln!(out, "\n## The {} model\n", model.variant);
        let _ = writeln!(out, "$$ D_\\alpha = {} $$\n", model.d_alpha.to_latex());
        let _ = writeln!(out, "$$ G_\\alpha = {} $$\n", model.g_alpha.to_latex());
        out.push_str("### f(x) (13)\n\n");
        latex_matrix_entries(&mut out, "f", &model.drift);
        out.push_str("### g(x) (13)\n\n");
        latex_matrix_entries(&mut out, "g", &model.input_fields);
        out.push_str("### M(q) (5)\n\n");
        latex_matrix_entries(&mut out, "M", &model.mass_matrix);
        out.push_str("### V(q, q̇) (5)\n\n");
        latex_matrix_entries(&mut out, "V", &model.velocity_terms);
    }
    out
}

/// Writes a file by writing a sibling temporary file and renaming it, so that a
/// failure never leaves a half-written file.
fn write_atomically(path: &Path, contents: &str) -> Result<(), TaskError> {
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or_else(|| Path::new("."));
    std::fs::create_dir_all(parent)
        .map_err(|e| failed(format!("cannot create directory {}: {e}", parent.display())))?;
    let file_name = path
        .file_name()
        .ok_or_else(|| TaskError::Usage(format!("`{}` is not a file path", path.display())))?;
    let temporary = parent.join(format!(".{}.tmp", file_name.to_string_lossy()));
    std::fs::write(&temporary, contents)
        .map_err(|e| failed(format!("cannot write {}: {e}", temporary.display())))?;
    std::fs::rename(&temporary, path).map_err(|e| {
        let _ = std::fs::remove_file(&temporary);
        failed(format!("cannot replace {}: {e}", path.display()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strings(items: &[&str]) -> Vec<String> {
        items.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn audit_refuses_a_bad_robot_file_before_deriving_anything() {
        // The other tests of this binary run in parallel; this one may reach
        // Symbolica, which allows one thread at a time.
        let _guard = wip_derive::exclusive::symbolica_lock();
        // Usage errors (exit 2) name the file or the key; none reaches Symbolica.
        match run(&strings(&["audit", "--robot", "no-such-robot.toml"])) {
            Err(TaskError::Usage(message)) => assert!(message.contains("no-such-robot.toml")),
            other => panic!("expected a usage error, got {other:?}"),
        }
        let file = std::env::temp_dir().join(format!("xtask-robot-{}.toml", std::process::id()));
        let paper = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/table-i.toml"),
        )
        .unwrap();
        std::fs::write(&file, paper.replace("gear_ratio = 1.0", "gear_ratio = 0.0")).unwrap();
        match run(&strings(&["audit", "--robot", file.to_str().unwrap()])) {
            Err(TaskError::Usage(message)) => assert!(message.contains("parameters.gear_ratio")),
            other => panic!("expected a usage error, got {other:?}"),
        }
        let _ = std::fs::remove_file(&file);
        assert!(matches!(
            run(&strings(&["audit", "robots/table-i.toml"])),
            Err(TaskError::Usage(_))
        ));
    }

    #[test]
    fn unknown_task_is_a_usage_error_naming_it() {
        match run(&strings(&["derivee"])) {
            Err(TaskError::Usage(message)) => {
                assert!(message.contains("derivee") && message.contains("derive"))
            }
            other => panic!("expected a usage error, got {other:?}"),
        }
    }

    #[test]
    fn missing_task_is_a_usage_error() {
        assert!(matches!(run(&[]), Err(TaskError::Usage(_))));
    }

    #[test]
    fn derive_rejects_unknown_flags_and_a_missing_path() {
        match parse_derive_flags(&strings(&["--out"])) {
            Err(TaskError::Usage(message)) => {
                assert!(message.contains("--out") && message.contains("--markdown"))
            }
            other => panic!("expected a usage error, got {other:?}"),
        }
        assert!(matches!(
            parse_derive_flags(&strings(&["--markdown"])),
            Err(TaskError::Usage(_))
        ));
        let path = parse_derive_flags(&strings(&["--markdown", "x/y.md"])).unwrap();
        assert_eq!(path, PathBuf::from("x/y.md"));
    }

    #[test]
    fn atomic_write_replaces_whole_files_and_reports_unwritable_paths() {
        let dir = std::env::temp_dir().join(format!("wipsym-xtask-{}", std::process::id()));
        let file = dir.join("out.md");
        write_atomically(&file, "first").unwrap();
        write_atomically(&file, "second").unwrap();
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "second");
        assert!(!dir.join(".out.md.tmp").exists());
        // A directory where the file should be cannot be replaced by a file.
        let blocked = dir.join("blocked");
        std::fs::create_dir_all(blocked.join("inner")).unwrap();
        assert!(matches!(
            write_atomically(&blocked, "x"),
            Err(TaskError::Failed(_))
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

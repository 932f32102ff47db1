//! `wip`: simulate the paper's controllers, and study their robustness.
//!
//! ```text
//! wip simulate <fig3|fig4|fig7|lqr|position|FILE.toml> --out DIR [--output-rate HZ] [--imperfections FILE]
//! wip simulate position-sweep --out DIR [--starts N] [--seed S] [--threads T]
//! wip robustness <fig3|fig4|fig7|FILE.toml> --trials N --seed S --out DIR
//!     [--threads T] [--levels 0,5,10,20,30] [--shard k/n] [--imperfections FILE]
//! wip robustness-merge DIR... --out DIR
//! ```
//!
//! `wip robustness` is described in `wip_sim::robustness`; with `--shard k/n`
//! it runs the k-th of n slices of the trials and writes its rows and a
//! manifest, which `wip robustness-merge` combines into exactly the files of
//! an unsharded run.
//!
//! `--output-rate HZ` sets the rate of the CSV rows (default: the scenario's,
//! at most 200 Hz); `--imperfections FILE` applies the `[safety]` and
//! `[imperfections]` tables of a TOML file to every run.
//!
//! Exit codes: 0 on success (a run that the safety layer stopped with a fault
//! succeeds: the fault is reported), 2 on bad input (an unknown scenario or
//! key, a malformed file, a value out of range, an unwritable `--out`, an
//! output over the budget) or a failed run (divergence, with its time and
//! state). Nothing is written unless every run succeeds.

use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use wip_sim::output::{check_writable, write_outputs};
use wip_sim::run::run_scenario;
use wip_sim::scenario::{overlay_from_file, resolve};

mod robustness;

const USAGE: &str = "usage: wip simulate <fig3|fig4|fig7|lqr|position|FILE.toml> --out DIR [--output-rate HZ] [--imperfections FILE]
       wip simulate position-sweep --out DIR [--starts N] [--seed S] [--threads T]
       wip robustness <fig3|fig4|fig7|FILE.toml> --trials N --seed S --out DIR [--threads T] [--levels 0,5,10,20,30] [--shard k/n] [--imperfections FILE]
       wip robustness-merge DIR... --out DIR";

fn main() -> ExitCode {
    match run(std::env::args().skip(1).collect()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}

fn run(arguments: Vec<String>) -> Result<(), String> {
    let mut arguments = arguments.into_iter();
    match arguments.next().as_deref() {
        Some("simulate") => {
            let arguments: Vec<String> = arguments.collect();
            if arguments.first().map(String::as_str) == Some("position-sweep") {
                robustness::sweep(arguments[1..].to_vec())
            } else {
                simulate(arguments.into_iter())
            }
        }
        Some("robustness") => robustness::study(arguments.collect()),
        Some("robustness-merge") => robustness::merge(arguments.collect()),
        Some("-h" | "--help") => {
            let _ = writeln!(std::io::stdout(), "{USAGE}");
            Ok(())
        }
        Some(other) => {
            Err(format!("unknown command `{other}`: accepted commands are `simulate`, `robustness`, `robustness-merge`\n{USAGE}"))
        }
        None => Err(format!("no command given\n{USAGE}")),
    }
}

fn simulate(mut arguments: std::vec::IntoIter<String>) -> Result<(), String> {
    let mut scenario = None;
    let mut out = None;
    let mut output_rate = None;
    let mut imperfections = None;
    while let Some(argument) = arguments.next() {
        match argument.as_str() {
            "--out" => {
                let dir = arguments.next().ok_or_else(|| format!("`--out` needs a directory\n{USAGE}"))?;
                out = Some(PathBuf::from(dir));
            }
            "--output-rate" => {
                let value = arguments.next().ok_or_else(|| format!("`--output-rate` needs a rate in Hz\n{USAGE}"))?;
                let rate: f64 = value
                    .parse()
                    .map_err(|_| format!("invalid value `--output-rate` = {value:?}: accepted values are a number in (0, sample_rate] Hz"))?;
                output_rate = Some(rate);
            }
            "--imperfections" => {
                let file = arguments.next().ok_or_else(|| format!("`--imperfections` needs a TOML file\n{USAGE}"))?;
                imperfections = Some(PathBuf::from(file));
            }
            flag if flag.starts_with('-') => {
                return Err(format!(
                    "unknown flag `{flag}`: accepted flags are `--out DIR`, `--output-rate HZ`, `--imperfections FILE`\n{USAGE}"
                ))
            }
            name if scenario.is_none() => scenario = Some(name.to_string()),
            extra => return Err(format!("unexpected argument `{extra}`: give one scenario\n{USAGE}")),
        }
    }
    let scenario = scenario.ok_or_else(|| format!("no scenario given\n{USAGE}"))?;
    let out = out.ok_or_else(|| format!("`--out DIR` is required\n{USAGE}"))?;
    let mut scenario = resolve(&scenario).map_err(|e| e.to_string())?;
    if let Some(file) = imperfections {
        let overlay = overlay_from_file(&file).map_err(|e| e.to_string())?;
        scenario.apply(&overlay).map_err(|e| e.to_string())?;
    }
    if let Some(rate) = output_rate {
        scenario.set_output_rate(rate).map_err(|e| e.to_string())?;
    }
    scenario.check_output_budget().map_err(|e| e.to_string())?;
    check_writable(&out).map_err(|e| e.to_string())?;
    let results = run_scenario(&scenario).map_err(|(name, e)| format!("run `{name}`: {e}"))?;
    let written = write_outputs(&out, &scenario, &results).map_err(|e| e.to_string())?;
    // The report goes to stdout; a closed pipe (`wip … | head -1`) is not an error.
    let mut stdout = std::io::stdout().lock();
    for result in &results {
        let m = &result.metrics;
        let mut line = format!(
            "{}: final v = {:.4} m/s, θ = {:.4} rad, max |α| = {:.2}°",
            m.name,
            m.final_state["v"],
            m.final_state["theta"],
            m.max_abs_alpha_rad.to_degrees()
        );
        if m.max_abs_torque_nm > 0.0 {
            line += &format!(", max |τ| = {:.2} N m", m.max_abs_torque_nm);
        }
        if m.saturated_samples > 0 {
            line += &format!(", {} saturated samples", m.saturated_samples);
        }
        if let Some(fault) = &m.fault {
            line += &format!(
                ", stopped at t = {:.3} s by the safety layer: {fault}",
                m.end_time_s
            );
        }
        if let Some(p) = &m.position {
            line += &format!(
                ", ρ(end) = {:.4} m (peak {:.4} m at {:.2} s), V(end)/V(0) = {:.4}",
                p.rho_final, p.rho_peak, p.rho_peak_time_s, p.lyapunov_ratio
            );
        } else if let Some(a) = &m.approach {
            line += &format!(
                ", ρ(end) = {:.3e} m (peak {:.4} m)",
                a.rho_final, a.rho_peak
            );
        }
        if let Some(a) = &m.approach {
            let show = |t: Option<f64>| t.map_or("never".to_string(), |t| format!("{t:.2} s"));
            line += &format!(
                ", below 5 cm from {}, below 1 cm from {}",
                show(a.below_5_cm_from_s),
                show(a.below_1_cm_from_s)
            );
        }
        let _ = writeln!(stdout, "{line}");
    }
    for path in written {
        let _ = writeln!(stdout, "wrote {}", path.display());
    }
    Ok(())
}

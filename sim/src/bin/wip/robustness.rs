//! The `wip robustness` and `wip robustness-merge` commands.

use std::io::{IsTerminal as _, Write as _};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use wip_sim::output::check_writable;
use wip_sim::robustness::{
    read_shards, with_baselines, write_shard, write_study, Progress, Shard, Study, DEFAULT_LEVELS,
};
use wip_sim::scenario::{overlay_from_file, resolve, Overlay};

use super::USAGE;

/// Set by the Ctrl-C handler: the trials not yet started are skipped and
/// nothing is written.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

fn value(
    arguments: &mut std::vec::IntoIter<String>,
    flag: &str,
    what: &str,
) -> Result<String, String> {
    arguments
        .next()
        .ok_or_else(|| format!("`{flag}` needs {what}\n{USAGE}"))
}

fn whole(flag: &str, text: &str, low: u64, high: u64) -> Result<u64, String> {
    match text.parse::<u64>() {
        Ok(n) if (low..=high).contains(&n) => Ok(n),
        _ => Err(format!("invalid value `{flag}` = {text:?}: accepted values are whole numbers from {low} to {high}")),
    }
}

fn levels(text: &str) -> Result<Vec<f64>, String> {
    let mut levels = Vec::new();
    for part in text.split(',') {
        let level: f64 = part.trim().parse().map_err(|_| format!("invalid value `--levels` = {text:?}: accepted values are comma-separated per cents in [0, 100)"))?;
        if !(0.0..100.0).contains(&level) {
            return Err(format!(
                "invalid level `{part}` in `--levels`: accepted values are per cents in [0, 100)"
            ));
        }
        if levels.contains(&level) {
            return Err(format!("level `{part}` is given twice in `--levels`"));
        }
        levels.push(level);
    }
    Ok(levels)
}

/// `wip robustness <scenario> --trials N --seed S --out DIR …`.
pub fn study(arguments: Vec<String>) -> Result<(), String> {
    let mut arguments = arguments.into_iter();
    let (
        mut scenario,
        mut trials,
        mut seed,
        mut out,
        mut threads,
        mut chosen_levels,
        mut shard,
        mut overlay_file,
    ) = (None, None, None, None, None, None, Shard::ALL, None);
    while let Some(argument) = arguments.next() {
        match argument.as_str() {
            "--trials" => trials = Some(whole("--trials", &value(&mut arguments, "--trials", "a number of trials")?, 1, 10_000_000)? as usize),
            "--seed" => seed = Some(whole("--seed", &value(&mut arguments, "--seed", "a seed")?, 0, u64::MAX)?),
            "--out" => out = Some(PathBuf::from(value(&mut arguments, "--out", "a directory")?)),
            "--threads" => threads = Some(whole("--threads", &value(&mut arguments, "--threads", "a number of threads")?, 1, 1024)? as usize),
            "--levels" => chosen_levels = Some(levels(&value(&mut arguments, "--levels", "per cents")?)?),
            "--shard" => shard = Shard::parse(&value(&mut arguments, "--shard", "k/n")?).map_err(|e| e.to_string())?,
            "--imperfections" => overlay_file = Some(PathBuf::from(value(&mut arguments, "--imperfections", "a TOML file")?)),
            flag if flag.starts_with('-') => {
                return Err(format!(
                    "unknown flag `{flag}`: accepted flags are `--trials N`, `--seed S`, `--out DIR`, `--threads T`, `--levels L,…`, `--shard k/n`, `--imperfections FILE`\n{USAGE}"
                ))
            }
            name if scenario.is_none() => scenario = Some(name.to_string()),
            extra => return Err(format!("unexpected argument `{extra}`: give one scenario\n{USAGE}")),
        }
    }
    let scenario = resolve(&scenario.ok_or_else(|| format!("no scenario given\n{USAGE}"))?)
        .map_err(|e| e.to_string())?;
    let trials = trials.ok_or_else(|| format!("`--trials N` is required (N from 1)\n{USAGE}"))?;
    let seed = seed.ok_or_else(|| format!("`--seed S` is required\n{USAGE}"))?;
    let out = out.ok_or_else(|| format!("`--out DIR` is required\n{USAGE}"))?;
    let overlay = match overlay_file {
        Some(file) => overlay_from_file(&file).map_err(|e| e.to_string())?,
        None => Overlay::default(),
    };
    let threads =
        threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from));
    let study = Study {
        scenario: with_baselines(scenario),
        trials,
        seed,
        levels: chosen_levels.unwrap_or_else(|| DEFAULT_LEVELS.to_vec()),
        initial_spread: overlay.initial_spread,
        overlay,
    };
    // Every trial's settings are checked before any runs.
    let mut check = study.scenario.clone();
    check.apply(&study.overlay).map_err(|e| e.to_string())?;
    check_writable(&out).map_err(|e| e.to_string())?;

    let total = study.shard_size(shard);
    let bar = if std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(total as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} trials, {elapsed} elapsed, about {eta} left",
        ) {
            bar.set_style(style);
        }
        bar
    } else {
        indicatif::ProgressBar::hidden()
    };
    let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::SeqCst));
    let started = Instant::now();
    let tick = || bar.inc(1);
    let stop = || INTERRUPTED.load(Ordering::SeqCst);
    let rows = study
        .run(
            shard,
            threads,
            Progress {
                tick: &tick,
                stop: &stop,
            },
        )
        .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    let Some(rows) = rows else {
        return Err("interrupted: nothing was written".to_string());
    };
    let elapsed = started.elapsed().as_secs_f64();
    let header = study.header();
    let written = if shard == Shard::ALL {
        write_study(&out, &header, &rows)
    } else {
        write_shard(&out, &header, shard, &rows)
    }
    .map_err(|e| e.to_string())?;
    let successes = rows.iter().filter(|r| r.success).count();
    let mut stdout = std::io::stdout().lock();
    let _ = writeln!(
        stdout,
        "robustness {}: {} trials (shard {}/{}) on {threads} threads in {elapsed:.2} s ({:.0} trials/s), {successes} successes; wrote {}",
        header.scenario,
        rows.len(),
        shard.index,
        shard.count,
        rows.len() as f64 / elapsed.max(1e-9),
        written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")
    );
    Ok(())
}

/// `wip robustness-merge DIR… --out DIR`.
pub fn merge(arguments: Vec<String>) -> Result<(), String> {
    let mut arguments = arguments.into_iter();
    let (mut dirs, mut out) = (Vec::new(), None);
    while let Some(argument) = arguments.next() {
        match argument.as_str() {
            "--out" => {
                out = Some(PathBuf::from(value(
                    &mut arguments,
                    "--out",
                    "a directory",
                )?))
            }
            flag if flag.starts_with('-') => {
                return Err(format!(
                    "unknown flag `{flag}`: accepted flags are `--out DIR`\n{USAGE}"
                ))
            }
            dir => dirs.push(PathBuf::from(dir)),
        }
    }
    let out = out.ok_or_else(|| format!("`--out DIR` is required\n{USAGE}"))?;
    if dirs.is_empty() {
        return Err(format!("no shard directories given\n{USAGE}"));
    }
    let (header, rows) = read_shards(&dirs).map_err(|e| e.to_string())?;
    check_writable(&out).map_err(|e| e.to_string())?;
    let written = write_study(&out, &header, &rows).map_err(|e| e.to_string())?;
    let _ = writeln!(
        std::io::stdout().lock(),
        "robustness-merge {}: {} trials from {} shards; wrote {}",
        header.scenario,
        rows.len(),
        dirs.len(),
        written
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(())
}

/// `wip simulate position-sweep --out DIR [--starts N] [--seed S] [--threads T]`.
pub fn sweep(arguments: Vec<String>) -> Result<(), String> {
    use wip_sim::sweep::{run_sweep, starts, summarize, write_sweep};
    let mut arguments = arguments.into_iter();
    let (mut out, mut count, mut seed, mut threads) = (None, 200, 1, None);
    while let Some(argument) = arguments.next() {
        match argument.as_str() {
            "--out" => out = Some(std::path::PathBuf::from(value(&mut arguments, "--out", "a directory")?)),
            "--starts" => count = whole("--starts", &value(&mut arguments, "--starts", "a number of starts")?, 1, 100_000)? as usize,
            "--seed" => seed = whole("--seed", &value(&mut arguments, "--seed", "a seed")?, 0, u64::MAX)?,
            "--threads" => threads = Some(whole("--threads", &value(&mut arguments, "--threads", "a number of threads")?, 1, 1024)? as usize),
            other => {
                return Err(format!(
                    "unexpected argument `{other}`: accepted flags are `--out DIR`, `--starts N`, `--seed S`, `--threads T`\n{USAGE}"
                ))
            }
        }
    }
    let out = out.ok_or_else(|| format!("`--out DIR` is required\n{USAGE}"))?;
    wip_sim::output::check_writable(&out).map_err(|e| e.to_string())?;
    let threads =
        threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from));
    let begun = std::time::Instant::now();
    let starts = starts(seed, count);
    let rows = run_sweep(&starts, threads).map_err(|e| e.to_string())?;
    let written = write_sweep(&out, seed, count, &rows).map_err(|e| e.to_string())?;
    let mut stdout = std::io::stdout().lock();
    for s in summarize(&rows) {
        let worst = s.worst.as_ref().map_or(String::new(), |w| {
            format!(
                "; worst: start {} (rho0 = {:.3} m, phi0 = {:.3} rad, theta0 = {:.3} rad): rho(60 s) = {:.3e} m{}",
                w.start.index,
                w.start.rho,
                w.start.phi,
                w.start.theta,
                w.rho_final,
                if w.failure.is_empty() { String::new() } else { format!(", {}", w.failure) }
            )
        });
        let _ = writeln!(
            stdout,
            "{}: {}/{} starts below 5 cm within 60 s ({:.1} %), {} failed, max |alpha| = {:.2} deg, max |tau| = {:.2} N m{worst}",
            s.controller,
            s.reached,
            s.starts,
            100.0 * s.fraction_reached,
            s.failed,
            s.max_abs_alpha.to_degrees(),
            s.max_abs_torque
        );
    }
    let _ = writeln!(
        stdout,
        "position-sweep: {count} starts on {threads} threads in {:.2} s",
        begun.elapsed().as_secs_f64()
    );
    for path in written {
        let _ = writeln!(stdout, "wrote {}", path.display());
    }
    Ok(())
}

//! What each command of `wip` does once clap has parsed its arguments
//! (`wip_cli::arguments`).

use std::io::{IsTerminal as _, Write as _};
use std::time::Instant;

use wip_cli::output::{check_writable, write_outputs_with_logs};
use wip_cli::robustness::{
    read_shards, with_baselines, write_shard, write_study, Progress, Shard, Study, DEFAULT_LEVELS,
    STUDY_SCENARIOS,
};
use wip_cli::signals;
use wip_sim::scenario::{gains_from_file, overlay_from_file, resolve, sensors_from_file, Overlay};
use wip_sim::simulate::SimulationError;

use wip_cli::arguments::{
    Estimator, PositionSweep, Robustness, RobustnessMerge, SimulateScenario, Tune, TuneObjective,
    TunedController,
};

/// Feeds every run from the estimator on the sensors of `sensors` (a file's
/// `[sensors]` table; the defaults without one). Sensors without an estimator
/// that reads them are refused: `truth` reads no sensor.
fn set_sensing(
    scenario: &mut wip_sim::scenario::Scenario,
    sensors: Option<&std::path::Path>,
    estimator: Estimator,
) -> Result<(), String> {
    let estimator = wip_sim::sensors::EstimatorKind::from(estimator);
    if sensors.is_some() && estimator == wip_sim::sensors::EstimatorKind::Truth {
        return Err("`--sensors` needs `--estimator complementary` or `--estimator ekf`: the estimator `truth` reads no sensor".to_string());
    }
    let config = sensors
        .map(sensors_from_file)
        .transpose()
        .map_err(|e| e.to_string())?;
    scenario
        .set_sensing(config, estimator)
        .map_err(|e| e.to_string())
}

/// Runs every run of `scenario` on the robot of `robot`, if given (see
/// `Scenario::set_robot`).
fn set_robot(
    scenario: &mut wip_sim::scenario::Scenario,
    robot: Option<&std::path::Path>,
    ignore_rotor: bool,
) -> Result<(), String> {
    let Some(path) = robot else {
        return Ok(());
    };
    let robot = wip_sim::robot::robot_from_file(path).map_err(|e| e.to_string())?;
    warn_about(path, &robot);
    scenario
        .set_robot(&robot, ignore_rotor)
        .map_err(|e| e.to_string())
}

/// Prints on stderr what looks wrong in a robot file for the robot's own
/// size and mass (`Robot::concerns`): possible values, likely unit slips.
fn warn_about(path: &std::path::Path, robot: &wip_sim::robot::Robot) {
    let mut stderr = std::io::stderr().lock();
    for concern in robot.concerns() {
        let _ = writeln!(
            stderr,
            "warning: {}: {concern}",
            wip_sim::input::printable(&path.display().to_string())
        );
    }
}

/// Sets the gains of `--gains FILE`, if given, on every run of the
/// controllers it names (see `Scenario::set_gains`).
fn set_gains(
    scenario: &mut wip_sim::scenario::Scenario,
    gains: Option<&std::path::Path>,
) -> Result<(), String> {
    let Some(path) = gains else {
        return Ok(());
    };
    let file = gains_from_file(path).map_err(|e| e.to_string())?;
    scenario
        .set_gains(&file)
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// Runs every run of `scenario` until one falls or diverges: the results of
/// the runs before it, and the failed run with its samples up to the failure
/// (at the output rate, and the state it failed in). Any other error (bad
/// settings, an interruption) is returned: nothing is written then.
type RunOutcome = (
    Vec<wip_sim::run::RunResult>,
    Option<wip_cli::output::FailedRun>,
    Vec<(String, String)>,
);

fn run_until_failure(scenario: &wip_sim::scenario::Scenario) -> Result<RunOutcome, String> {
    use wip_sim::run::run_observed_until;
    let mut results = Vec::new();
    let mut logs = Vec::new();
    for run in &scenario.runs {
        let stride = run.simulation.output_stride.max(1);
        let mut kept: Vec<wip_sim::simulate::Sample> = Vec::new();
        let mut log = Vec::new();
        let mut index = 0usize;
        let outcome = run_observed_until(
            run,
            true,
            |sample| {
                if index.is_multiple_of(stride) {
                    kept.push(*sample);
                }
                if let Some(row) = sample.log {
                    log.push(row);
                }
                index += 1;
            },
            &signals::interrupted,
        );
        if run.simulation.log_sensors {
            logs.push((
                format!("{}.log.csv", run.name),
                wip_sim::sensor_log::to_csv(&log),
            ));
        }
        match outcome {
            Ok(result) => results.push(result),
            Err(SimulationError::Diverged {
                time,
                state,
                reason,
            }) => {
                let failure = wip_cli::output::FailedRun {
                    run: run.name.clone(),
                    time_s: time,
                    cause: reason,
                    final_state: state,
                    samples: kept,
                };
                return Ok((results, Some(failure), logs));
            }
            Err(SimulationError::Interrupted { .. }) => {
                return Err("interrupted: nothing was written".to_string())
            }
            Err(e) => return Err(format!("run `{}`: {e}", run.name)),
        }
    }
    Ok((results, None, logs))
}

/// The most rows the sensor logs of one `wip simulate --log` hold in all:
/// about 100 bytes each, 200 MB.
const MAX_LOG_ROWS: usize = 2_000_000;

/// Refuses logs larger than [`MAX_LOG_ROWS`] before anything runs.
fn check_log_size(scenario: &wip_sim::scenario::Scenario) -> Result<(), String> {
    let rows: usize = scenario
        .runs
        .iter()
        .map(|run| run.simulation.sample_count())
        .sum();
    if rows > MAX_LOG_ROWS {
        return Err(format!(
            "--log: the runs have {rows} control samples in all, one log row each; accepted: at most {MAX_LOG_ROWS} (shorten the horizon or lower the control rate)"
        ));
    }
    Ok(())
}

/// `wip simulate <scenario> --out DIR …`.
pub fn simulate(arguments: &SimulateScenario) -> Result<Ran, String> {
    // clap requires both unless a subcommand was given.
    let (Some(scenario), Some(out)) = (&arguments.scenario, &arguments.out) else {
        return Err("`wip simulate` needs a scenario and `--out DIR`".to_string());
    };
    let mut scenario = resolve(scenario).map_err(|e| e.to_string())?;
    // The overlay is checked on the robot it runs on: a battery or a gear's
    // play needs the robot's drive and gear, not Table I's.
    let overlay = match &arguments.imperfections {
        Some(file) => Some(overlay_from_file(file).map_err(|e| e.to_string())?),
        None => None,
    };
    set_sensing(
        &mut scenario,
        arguments.sensing.sensors.as_deref(),
        arguments.sensing.estimator,
    )?;
    set_robot(
        &mut scenario,
        arguments.robot.as_deref(),
        arguments.ignore_rotor,
    )?;
    if let Some(overlay) = &overlay {
        scenario.apply(overlay).map_err(|e| e.to_string())?;
    }
    set_gains(&mut scenario, arguments.gains.as_deref())?;
    scenario.set_precision(arguments.sensing.precision);
    scenario.set_log_sensors(arguments.log);
    if arguments.log {
        check_log_size(&scenario)?;
    }
    if let Some(rate) = arguments.output_rate {
        scenario.set_output_rate(rate).map_err(|e| e.to_string())?;
    }
    scenario.check_output_budget().map_err(|e| e.to_string())?;
    check_writable(out).map_err(|e| e.to_string())?;
    signals::install();
    let (results, failure, logs) = run_until_failure(&scenario)?;
    if let Some(failure) = failure {
        let written = wip_cli::output::write_failure(out, &scenario, &results, &failure, &logs)
            .map_err(|e| e.to_string())?;
        let mut stdout = ReportOut;
        for path in &written {
            let _ = writeln!(stdout, "wrote {}", path.display());
        }
        return Ok(Ran::Failed(format!(
            "run `{}` {} at t = {} s: {}; its samples up to then are in `{}`, the cause in `{}`",
            failure.run,
            if failure.cause.contains("fell") {
                "fell"
            } else {
                "failed"
            },
            wip_cli::output::significant(failure.time_s, 6),
            failure.cause,
            out.join(format!("{}.csv", failure.run)).display(),
            out.join("summary.json").display()
        )));
    }
    let written =
        write_outputs_with_logs(out, &scenario, &results, &logs).map_err(|e| e.to_string())?;
    // The report goes to stdout; a closed pipe (`wip … | head -1`) is not an error.
    let mut stdout = ReportOut;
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
            // Significant digits: a small robot's torques are hundredths.
            line += &format!(
                ", max |τ| = {} N m",
                wip_cli::output::significant(m.max_abs_torque_nm, 3)
            );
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
        if let Some(p) = m.position() {
            line += &format!(
                ", ρ(end) = {:.4} m (peak {:.4} m at {:.2} s), V(end)/V(0) = {:.4}",
                p.rho_final, p.rho_peak, p.rho_peak_time_s, p.lyapunov_ratio
            );
        } else if let Some(a) = m.approach() {
            line += &format!(
                ", ρ(end) = {:.3e} m (peak {:.4} m)",
                a.rho_final, a.rho_peak
            );
        }
        if let Some(a) = m.approach() {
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
    Ok(Ran::Passed)
}

/// `wip robustness <scenario> --trials N --seed S --out DIR …`.
pub fn study(arguments: &Robustness) -> Result<(), String> {
    let is_file = arguments.scenario.ends_with(".toml");
    if !is_file && !STUDY_SCENARIOS.contains(&arguments.scenario.as_str()) {
        return Err(format!(
            "unknown scenario `{}` for a study: accepted values are {} or a path to a .toml file (`lqr` and `position` pair the paper's controllers with their baselines, which every study does by itself)",
            arguments.scenario,
            STUDY_SCENARIOS.join(", ")
        ));
    }
    let mut scenario = resolve(&arguments.scenario).map_err(|e| e.to_string())?;
    set_sensing(
        &mut scenario,
        arguments.sensing.sensors.as_deref(),
        arguments.sensing.estimator,
    )?;
    let (trials, seed, out) = (arguments.trials, arguments.seed, &arguments.out);
    let shard = arguments.shard.unwrap_or(Shard::ALL);
    let overlay = match &arguments.imperfections {
        Some(file) => overlay_from_file(file).map_err(|e| e.to_string())?,
        None => Overlay::default(),
    };
    let threads = arguments
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from));
    let mut scenario = with_baselines(scenario);
    set_robot(
        &mut scenario,
        arguments.robot.as_deref(),
        arguments.ignore_rotor,
    )?;
    set_gains(&mut scenario, arguments.gains.as_deref())?;
    scenario.set_precision(arguments.sensing.precision);
    let study = Study {
        scenario,
        trials,
        seed,
        levels: arguments
            .levels
            .clone()
            .map_or_else(|| DEFAULT_LEVELS.to_vec(), |levels| levels.0),
        initial_spread: overlay.initial_spread,
        overlay,
    };
    // Every trial's settings are checked before any runs.
    let mut check = study.scenario.clone();
    check.apply(&study.overlay).map_err(|e| e.to_string())?;
    study.validate(shard).map_err(|e| e.to_string())?;
    check_writable(out).map_err(|e| e.to_string())?;

    if arguments.effects {
        return effects_study(&study, threads, out);
    }
    let bar = progress_bar(study.shard_size(shard), "trials");
    signals::install();
    let started = Instant::now();
    let tick = || bar.inc(1);
    let stop = signals::interrupted;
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
        write_study(out, &header, &rows)
    } else {
        write_shard(out, &header, shard, &rows)
    }
    .map_err(|e| e.to_string())?;
    let successes = rows.iter().filter(|r| r.success).count();
    let mut stdout = ReportOut;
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

/// A progress bar of `total` `units` (trials, evaluations) on a terminal,
/// hidden otherwise.
fn progress_bar(total: usize, units: &str) -> indicatif::ProgressBar {
    if std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(total as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(&format!(
            "{{bar:40}} {{pos}}/{{len}} {units}, {{elapsed}} elapsed, about {{eta}} left"
        )) {
            bar.set_style(style);
        }
        bar
    } else {
        indicatif::ProgressBar::hidden()
    }
}

/// `wip robustness <scenario> --effects`: every effect's study, one table.
fn effects_study(base: &Study, threads: usize, out: &std::path::Path) -> Result<(), String> {
    use wip_cli::robustness::effects::{
        builder_effects, effects_scaled, run_effects, torque_scale, total_trials, write_effects,
    };
    // The effects are the robot's own: its torques, its friction, its drive.
    let scale = torque_scale(base);
    let mut list = effects_scaled(scale).map_err(|e| e.to_string())?;
    if let Some(run) = base.scenario.runs.first() {
        let simulation = &run.simulation;
        list.extend(
            builder_effects(
                &simulation.drive,
                scale,
                simulation.sample_period,
                simulation.design_params().c_z,
                wip_sim::plant::Backlash::applies_to(
                    &simulation.imperfections.plant_params(&simulation.params),
                ),
            )
            .map_err(|e| e.to_string())?,
        );
    }
    let total = total_trials(base, &list);
    let bar = progress_bar(total, "trials");
    signals::install();
    let started = Instant::now();
    let tick = || bar.inc(1);
    let stop = signals::interrupted;
    let outcome = run_effects(
        base,
        &list,
        threads,
        Progress {
            tick: &tick,
            stop: &stop,
        },
    )
    .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    let Some((header, table)) = outcome else {
        return Err("interrupted: nothing was written".to_string());
    };
    let elapsed = started.elapsed().as_secs_f64();
    let written = write_effects(out, &header, &table, &list).map_err(|e| e.to_string())?;
    let successes: usize = table.iter().map(|c| c.cell.successes).sum();
    let mut stdout = ReportOut;
    let _ = writeln!(
        stdout,
        "robustness {} --effects: {} effects, {total} trials on {threads} threads in {elapsed:.2} s, {successes} successes; wrote {}",
        header.scenario,
        list.len(),
        written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")
    );
    Ok(())
}

/// `wip robustness-merge DIR… --out DIR`.
pub fn merge(arguments: &RobustnessMerge) -> Result<(), String> {
    let (dirs, out) = (&arguments.shards, &arguments.out);
    if dirs.is_empty() {
        return Err(
            "no shard directories given: name the --out of each `--shard k/n` run".to_string(),
        );
    }
    // The merged files must not replace a shard's own.
    let canonical = |path: &std::path::Path| std::fs::canonicalize(path).ok();
    if let Some(out_path) = canonical(out) {
        if let Some(shard) = dirs
            .iter()
            .find(|d| canonical(d).as_ref() == Some(&out_path))
        {
            return Err(format!(
                "--out `{}` is the shard directory `{}`: accepted is a directory that is none of the shards",
                out.display(),
                shard.display()
            ));
        }
    }
    let (header, rows) = read_shards(dirs).map_err(|e| e.to_string())?;
    check_writable(out).map_err(|e| e.to_string())?;
    let written = write_study(out, &header, &rows).map_err(|e| e.to_string())?;
    let _ = writeln!(
        ReportOut,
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
pub fn sweep(arguments: &PositionSweep) -> Result<(), String> {
    use wip_cli::sweep::{run_sweep, starts, summarize, write_sweep};
    let (out, count, seed) = (&arguments.out, arguments.starts, arguments.seed);
    check_writable(out).map_err(|e| e.to_string())?;
    signals::install();
    let threads = arguments
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from));
    let begun = std::time::Instant::now();
    let starts = starts(seed, count);
    let rows = run_sweep(&starts, threads).map_err(|e| e.to_string())?;
    let written = write_sweep(out, seed, count, &rows).map_err(|e| e.to_string())?;
    let mut stdout = ReportOut;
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

/// The tuning `wip tune` runs: its study, knobs and objective, every input
/// checked; with the threads and the study's conditions in words.
fn tuning_of(arguments: &Tune) -> Result<(wip_cli::tune::Tuning, usize, String), String> {
    use wip_cli::tune::{default_knobs, knobs_from_file, scenarios_for, Objective, Tuning};
    use wip_sim::controller::ControllerKind;
    let kind = match arguments.controller {
        TunedController::Lqr => ControllerKind::Lqr,
        TunedController::Parking => ControllerKind::Parking,
        TunedController::Velocity => ControllerKind::Velocity,
        TunedController::Position => ControllerKind::Position,
        TunedController::Cascade => ControllerKind::Cascade,
    };
    let accepted = scenarios_for(kind);
    let controller = kind.table();
    if !accepted.contains(&arguments.scenario.as_str()) {
        return Err(format!(
            "invalid scenario `{}` for `wip tune {controller}`: accepted values are {}",
            arguments.scenario,
            accepted.join(", ")
        ));
    }
    // `--trials` is at least the fewest that can be feasible: clap's parser
    // refuses fewer (`arguments::FEWEST_TUNING_TRIALS`).
    let mut scenario = with_baselines(resolve(&arguments.scenario).map_err(|e| e.to_string())?);
    // The sensors first: the robot's IMU mount replaces the sensors file's.
    set_sensing(
        &mut scenario,
        arguments.sensing.sensors.as_deref(),
        arguments.sensing.estimator,
    )?;
    set_robot(
        &mut scenario,
        arguments.robot.as_deref(),
        arguments.ignore_rotor,
    )?;
    scenario.runs.retain(|r| r.controller.kind() == kind);
    scenario.set_precision(arguments.sensing.precision);
    let knobs = match &arguments.bounds {
        Some(path) => knobs_from_file(path, &scenario, kind).map_err(|e| e.to_string())?,
        None => default_knobs(&scenario, kind),
    };
    let overlay = match &arguments.imperfections {
        Some(file) => overlay_from_file(file).map_err(|e| e.to_string())?,
        None => Overlay::default(),
    };
    let threads = arguments
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from));
    let study = Study {
        scenario,
        trials: arguments.trials,
        seed: arguments.seed,
        levels: vec![0.0],
        initial_spread: overlay.initial_spread,
        overlay,
    };
    let mut check = study.scenario.clone();
    check.apply(&study.overlay).map_err(|e| e.to_string())?;
    study.validate(Shard::ALL).map_err(|e| e.to_string())?;
    check_writable(&arguments.out).map_err(|e| e.to_string())?;
    let objective = match arguments.objective {
        TuneObjective::Effort => Objective::Effort,
        TuneObjective::Settling => Objective::Settling,
    };
    let conditions = study.header().conditions;
    let tuning = Tuning {
        study,
        kind,
        knobs,
        objective,
        budget: arguments.budget,
    };
    Ok((tuning, threads, conditions))
}

/// The first failure to write the report to standard output, if any.
static STDOUT_FAILURE: std::sync::Mutex<Option<String>> = std::sync::Mutex::new(None);

/// Standard output for a command's report. A closed pipe (`wip … | head -1`)
/// is not an error; any other failure to write (standard output sent to a
/// full disk) is remembered, and the command then ends with exit code 2
/// ([`stdout_failure`]) instead of losing its report without a word.
struct ReportOut;

impl std::io::Write for ReportOut {
    fn write(&mut self, buffer: &[u8]) -> std::io::Result<usize> {
        let mut out = std::io::stdout().lock();
        match out.write_all(buffer).and_then(|()| out.flush()) {
            Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
                if let Ok(mut failure) = STDOUT_FAILURE.lock() {
                    failure.get_or_insert_with(|| e.to_string());
                }
            }
            _ => {}
        }
        Ok(buffer.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Why the report could not be written to standard output, if it could not.
pub fn stdout_failure() -> Option<String> {
    STDOUT_FAILURE
        .lock()
        .ok()
        .and_then(|failure| failure.clone())
}

/// How a command that ran to its end ends: its files are written either way,
/// and a failure (exit code 3) says what did not hold.
pub enum Ran {
    /// What was asked for holds.
    Passed,
    /// The files are written, but what was asked for does not hold: the
    /// message says what.
    Failed(String),
}

/// The estimators the report judges tuned gains with, in this order.
const JUDGED_ESTIMATORS: [wip_sim::sensors::EstimatorKind; 3] = [
    wip_sim::sensors::EstimatorKind::Truth,
    wip_sim::sensors::EstimatorKind::Complementary,
    wip_sim::sensors::EstimatorKind::Ekf,
];

/// `wip tune <controller> <scenario> --out DIR …`.
pub fn tune(arguments: &Tune) -> Result<Ran, String> {
    use wip_cli::tune::{fresh_seed, improvement, write_tuning, EstimatorJudgement, Report};
    let (tuning, threads, conditions) = tuning_of(arguments)?;
    let controller = tuning.kind.table();
    let objective = tuning.objective;
    // The default, the budget's evaluations, and two on fresh trials with
    // each estimator.
    let bar = progress_bar(
        arguments.budget + 1 + 2 * JUDGED_ESTIMATORS.len(),
        "evaluations",
    );
    signals::install();
    let started = Instant::now();
    let tick = || bar.inc(1);
    let stop = signals::interrupted;
    let interrupted = || "interrupted: nothing was written".to_string();
    let tuned = tuning
        .run(arguments.seed, threads, &tick, &stop)
        .map_err(|e| e.to_string())?
        .ok_or_else(interrupted)?;
    let fresh = fresh_seed(arguments.seed);
    let defaults: Vec<f64> = tuned.evaluations[0].values.clone();
    let mut by_estimator = Vec::new();
    for estimator in JUDGED_ESTIMATORS {
        let judged = tuning
            .with_estimator(estimator)
            .map_err(|e| e.to_string())?;
        let judge = |values: &[f64]| {
            let estimate = judged
                .estimate(values, fresh, arguments.report_trials, threads, &stop)
                .map_err(|e| e.to_string())?
                .ok_or_else(interrupted);
            tick();
            estimate
        };
        by_estimator.push(EstimatorJudgement {
            estimator: estimator.name().to_string(),
            default_estimate: judge(&defaults)?,
            tuned_estimate: judge(&tuned.best)?,
        });
    }
    let searched = by_estimator
        .iter()
        .find(|j| j.estimator == tuning.estimator().name())
        .cloned()
        .ok_or("the search's estimator was not judged")?;
    let (default_estimate, tuned_estimate) = (searched.default_estimate, searched.tuned_estimate);
    bar.finish_and_clear();
    let elapsed = started.elapsed().as_secs_f64();
    let report = Report {
        controller: controller.to_string(),
        scenario: arguments.scenario.clone(),
        objective,
        budget: arguments.budget,
        trials_per_setup: arguments.trials,
        report_trials_per_setup: arguments.report_trials,
        seed: arguments.seed,
        fresh_seed: fresh,
        conditions,
        knobs: tuning.knobs.clone(),
        tuned: tuned.best.clone(),
        estimator: tuning.estimator().name().to_string(),
        precision: arguments.sensing.precision.to_string(),
        feasible: tuned.feasible,
        improvement: improvement(default_estimate.metric, tuned_estimate.metric),
        default_estimate,
        tuned_estimate,
        by_estimator,
        configuration: wip_sim::configuration::Configuration::of(&tuning.study.scenario),
        wall_time_s: elapsed,
        threads,
    };
    let comment = tuning_comment(arguments, &report, tuned.evaluations.len());
    let written = write_tuning(&arguments.out, &tuning, &tuned, &report, &comment)
        .map_err(|e| e.to_string())?;
    report_tuning(arguments, &report, tuned.evaluations.len(), &written);
    if tuned.feasible {
        Ok(Ran::Passed)
    } else {
        let best = tuned
            .evaluations
            .iter()
            .filter(|e| e.values == tuned.best)
            .map(|e| format!("{}/{} trials held", e.successes, e.trials))
            .next()
            .unwrap_or_default();
        Ok(Ran::Failed(format!(
            "no candidate of {} evaluations met the constraint (every setup's lower Wilson bound >= {} and no fewer successes than the default): `{}` holds the closest candidate ({best}), not gains to use",
            tuned.evaluations.len(),
            wip_cli::tune::REQUIRED_LOWER_BOUND,
            wip_cli::tune::TUNED_FILE,
        )))
    }
}

/// The comment at the head of `tuned.toml`: what was tuned, how, and the
/// estimates on fresh trials. `evaluations` counts the default's.
fn tuning_comment(arguments: &Tune, report: &wip_cli::tune::Report, evaluations: usize) -> String {
    let (controller, objective, threads, elapsed, fresh) = (
        &report.controller,
        report.objective,
        report.threads,
        report.wall_time_s,
        report.fresh_seed,
    );
    let mut text = String::new();
    if !report.feasible {
        text.push_str("NOT FEASIBLE: no candidate met the constraint; these are the closest candidate's gains, not gains to use.\n");
    }
    text.push_str(&format!(
        "wip tune {controller} {}: {:?} minimized subject to every setup's lower Wilson bound >= 0.95,\n{evaluations} evaluations (the default and {} candidates) of {} trials per setup, seed {}, {} threads, {elapsed:.1} s.\nEstimator {}, controllers in {}; {}.\nConfiguration digest {} (report.json holds the configuration).\nOn {} fresh trials per setup (seed {fresh}):",
        arguments.scenario,
        objective,
        evaluations.saturating_sub(1),
        arguments.trials,
        arguments.seed,
        threads,
        report.estimator,
        report.precision,
        report.conditions,
        report.configuration.digest,
        arguments.report_trials,
    ));
    for judgement in &report.by_estimator {
        text.push_str(&format!(
            "\n  {}: default {} ({}/{} held, lower bound {:.3}), tuned {} ({}/{} held, lower bound {:.3})",
            judgement.estimator,
            metric_text(judgement.default_estimate.metric),
            judgement.default_estimate.successes(),
            judgement.default_estimate.trials(),
            judgement.default_estimate.lower_bound(),
            metric_text(judgement.tuned_estimate.metric),
            judgement.tuned_estimate.successes(),
            judgement.tuned_estimate.trials(),
            judgement.tuned_estimate.lower_bound(),
        ));
    }
    text
}

/// A metric with six significant digits; "none" for a metric that is not
/// finite (a failed trial's).
fn metric_text(value: f64) -> String {
    if value.is_finite() {
        wip_cli::output::significant(value, 6)
    } else {
        "none (a trial failed)".to_string()
    }
}

/// The line `wip tune` prints when it is done. `evaluations` counts the
/// default's.
fn report_tuning(
    arguments: &Tune,
    report: &wip_cli::tune::Report,
    evaluations: usize,
    written: &[std::path::PathBuf],
) {
    let (controller, threads, elapsed) = (&report.controller, report.threads, report.wall_time_s);
    let mut stdout = ReportOut;
    let _ = writeln!(
        stdout,
        "tune {controller} {}: {evaluations} evaluations (the default and {} candidates) in {elapsed:.1} s on {threads} threads, estimator {}; on fresh trials the default {} ({}/{}, lower bound {:.3}), {} {} ({}/{}, lower bound {:.3}){}",
        arguments.scenario,
        evaluations.saturating_sub(1),
        report.estimator,
        metric_text(report.default_estimate.metric),
        report.default_estimate.successes(),
        report.default_estimate.trials(),
        report.default_estimate.lower_bound(),
        if report.feasible { "tuned" } else { "the closest infeasible candidate" },
        metric_text(report.tuned_estimate.metric),
        report.tuned_estimate.successes(),
        report.tuned_estimate.trials(),
        report.tuned_estimate.lower_bound(),
        report
            .improvement
            .map_or(String::new(), |x| format!(": {x:.2}x")),
    );
    for path in written {
        let _ = writeln!(stdout, "wrote {}", path.display());
    }
}

/// `wip accuracy`: every public function of both models in f32 against f64.
pub fn accuracy(arguments: &wip_cli::arguments::Accuracy) -> Result<(), String> {
    use wip_cli::accuracy::{markdown, measure, write_accuracy, BOUND_IN_EPSILON};
    check_writable(&arguments.out).map_err(|e| e.to_string())?;
    signals::install();
    let begun = Instant::now();
    let results = measure(arguments.states, arguments.seed)?;
    let written = write_accuracy(&arguments.out, arguments.states, arguments.seed, &results)?;
    let mut stdout = ReportOut;
    let _ = write!(stdout, "{}", markdown(&results));
    let over: Vec<String> = results
        .iter()
        .filter(|r| r.worst_epsilon.is_nan() || r.worst_epsilon > BOUND_IN_EPSILON)
        .map(|r| {
            format!(
                "{} {} ({}): {:.1}",
                r.robot, r.function, r.precompute, r.worst_epsilon
            )
        })
        .collect();
    let _ = writeln!(
        stdout,
        "accuracy: {} states per robot in {:.2} s; above {BOUND_IN_EPSILON} eps: {}",
        arguments.states,
        begun.elapsed().as_secs_f64(),
        if over.is_empty() {
            "none".to_string()
        } else {
            over.join(", ")
        }
    );
    for path in written {
        let _ = writeln!(stdout, "wrote {}", path.display());
    }
    Ok(())
}

/// `wip identify --known FILE --log LOG … --out DIR`.
pub fn identify(arguments: &wip_cli::arguments::Identify) -> Result<Ran, String> {
    use wip_cli::identify::reconstruct::Filtering;
    use wip_cli::identify::{identify, write_identification, Settings};
    let settings = Settings {
        known: arguments.known.clone(),
        logs: arguments.log.clone(),
        validate: arguments.validate.clone(),
        filtering: Filtering {
            cutoff: arguments.cutoff,
            coulomb_rate: arguments.coulomb_rate,
        },
    };
    let identification = identify(&settings).map_err(|e| e.to_string())?;
    // Only now, every input checked: a bad one leaves no directory behind.
    check_writable(&arguments.out).map_err(|e| e.to_string())?;
    signals::install();
    let written =
        write_identification(&arguments.out, &identification).map_err(|e| e.to_string())?;
    // A robot file of an earlier identification in the same directory would
    // now stand beside a report that has none: it goes.
    let stale = arguments.out.join("robot.toml");
    if identification.robot_toml.is_none() && stale.exists() {
        std::fs::remove_file(&stale)
            .map_err(|e| format!("cannot remove the earlier `{}`: {e}", stale.display()))?;
        let _ = writeln!(
            std::io::stderr(),
            "note: removed the earlier {} (this identification writes no robot file)",
            stale.display()
        );
    }
    let mut stdout = ReportOut;
    for b in &identification.base {
        let _ = writeln!(
            stdout,
            "{} = {} ± {}{}",
            b.combination,
            wip_cli::output::significant(b.value, 5),
            wip_cli::output::significant(b.sigma, 2),
            if b.excited {
                ""
            } else {
                " (not excited: held)"
            }
        );
    }
    for p in &identification.physical {
        let _ = writeln!(
            stdout,
            "{} = {} ({})",
            p.key,
            wip_cli::output::significant(p.value, 5),
            p.source
        );
    }
    for message in &identification.messages {
        let _ = writeln!(std::io::stderr(), "note: {message}");
    }
    for path in &written {
        let _ = writeln!(stdout, "wrote {}", path.display());
    }
    match &identification.scale_note {
        Some(note) => Ok(Ran::Failed(note.clone())),
        None if identification.robot_toml.is_none() => Ok(Ran::Failed(
            "the identified robot is not a valid robot file: robot.toml is not written (identification.json says why)".to_string(),
        )),
        None => Ok(Ran::Passed),
    }
}

/// `wip excite --known FILE --out DIR`.
pub fn excite(arguments: &wip_cli::arguments::Excite) -> Result<(), String> {
    signals::install();
    let written = wip_cli::identify::excite::excite(
        &arguments.known,
        &arguments.out,
        arguments.duration,
        arguments.max_speed,
    )?;
    let mut stdout = ReportOut;
    for path in &written {
        let _ = writeln!(stdout, "wrote {}", path.display());
    }
    Ok(())
}

/// `wip identify-study --out DIR …`.
pub fn identify_study(arguments: &wip_cli::arguments::IdentifyStudy) -> Result<Ran, String> {
    use rayon::prelude::*;
    use wip_cli::identify::study::{
        draw, guess, identify_robot, payoff, summarize, summarize_payoff, Failed,
    };
    if !(20.0..=600.0).contains(&arguments.duration) {
        return Err(format!(
            "--duration {}: accepted from 20 to 600 s",
            arguments.duration
        ));
    }
    check_writable(&arguments.out).map_err(|e| e.to_string())?;
    signals::install();
    let threads = arguments
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| e.to_string())?;
    let outcomes: Vec<_> = pool.install(|| {
        (0..arguments.robots)
            .into_par_iter()
            .map(|index| {
                let drawn = draw(arguments.seed, index);
                if signals::interrupted() {
                    return Err(Failed {
                        robot: index,
                        reason: "interrupted".into(),
                    });
                }
                let outcome = identify_robot(
                    &drawn,
                    arguments.duration,
                    arguments.ideal_sensors,
                    arguments.cutoff,
                )
                .map_err(|reason| Failed {
                    robot: index,
                    reason,
                })?;
                if let Some(why) = &outcome.no_robot {
                    eprintln!("robot {index}: no identified robot: {why}");
                }
                let mut designs = vec![("truth", drawn.robot.params)];
                if let Some(identified) = outcome.identified {
                    designs.push(("identified", identified));
                }
                designs.push(("guess", guess(&drawn, arguments.seed)));
                let payoffs = payoff(&drawn, &designs, arguments.trials, arguments.seed).map_err(
                    |reason| Failed {
                        robot: index,
                        reason,
                    },
                )?;
                Ok((outcome.compared, payoffs))
            })
            .collect()
    });
    if signals::interrupted() {
        return Err("interrupted: nothing was written".into());
    }
    let mut compared = Vec::new();
    let mut payoffs = Vec::new();
    let mut failed = Vec::new();
    for outcome in outcomes {
        match outcome {
            Ok((c, p)) => {
                compared.extend(c);
                payoffs.extend(p);
            }
            Err(f) => failed.push(f),
        }
    }
    let parameters = summarize(&compared);
    let designs = summarize_payoff(&payoffs);
    #[derive(serde::Serialize)]
    struct Report<'a> {
        robots: usize,
        ideal_sensors: bool,
        cutoff_hz: f64,
        trials_per_design: usize,
        duration_s: f64,
        seed: u64,
        parameters: &'a [wip_cli::identify::study::ParameterSummary],
        payoff: &'a [wip_cli::identify::study::PayoffSummary],
        failed: &'a [Failed],
        version: &'static str,
    }
    let report = Report {
        robots: arguments.robots,
        ideal_sensors: arguments.ideal_sensors,
        cutoff_hz: arguments.cutoff,
        trials_per_design: arguments.trials,
        duration_s: arguments.duration,
        seed: arguments.seed,
        parameters: &parameters,
        payoff: &designs,
        failed: &failed,
        version: env!("CARGO_PKG_VERSION"),
    };
    let mut json = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
    json.push('\n');
    let mut csv = String::from("robot,drive,parameter,truth,estimate,sigma,relative_error,well_excited,within_three_sigma\n");
    for c in &compared {
        csv += &format!(
            "{},{},{},{},{},{},{},{},{}\n",
            c.robot,
            c.drive,
            c.parameter,
            c.truth,
            c.estimate,
            c.sigma,
            c.relative_error,
            c.well_excited,
            c.within_three_sigma
        );
    }
    let mut payoff_csv = String::from("robot,design,successes,trials,ekf_pitch_error_rms_deg\n");
    for p in &payoffs {
        payoff_csv += &format!(
            "{},{},{},{},{}\n",
            p.robot,
            p.design,
            p.successes,
            p.trials,
            p.ekf_pitch_error_rms_deg
                .map_or(String::new(), |v| v.to_string())
        );
    }
    let files: Vec<(String, wip_cli::output::Writer<'_>)> = vec![
        (
            "parameters.csv".into(),
            wip_cli::output::bytes_writer(csv.into_bytes()),
        ),
        (
            "payoff.csv".into(),
            wip_cli::output::bytes_writer(payoff_csv.into_bytes()),
        ),
        (
            "identify-study.json".into(),
            wip_cli::output::bytes_writer(json.into_bytes()),
        ),
    ];
    let written = wip_cli::output::write_files_atomically(&arguments.out, files)
        .map_err(|e| e.to_string())?;
    let mut stdout = ReportOut;
    for p in &parameters {
        let show = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{:.2} %", 100.0 * v));
        let _ = writeln!(
            stdout,
            "{} {}: {} of {} well excited; error median {}, worst {}; truth within 3 sigma {}",
            p.drive,
            p.parameter,
            p.well_excited,
            p.identified,
            show(p.median_error),
            show(p.worst_error),
            show(p.coverage_three_sigma)
        );
    }
    for d in &designs {
        let _ = writeln!(
            stdout,
            "LQR designed on the {}: {} of {} trials hold (Wilson {:.3} to {:.3}); where the guess fails: {} of {}; EKF pitch error median {} deg",
            d.design, d.successes, d.trials, d.wilson.0, d.wilson.1, d.where_guess_fails.0, d.where_guess_fails.1,
            d.median_ekf_pitch_error_deg.map_or("-".to_string(), |v| wip_cli::output::significant(v, 3))
        );
    }
    for f in &failed {
        let _ = writeln!(stdout, "robot {}: {}", f.robot, f.reason);
    }
    for path in &written {
        let _ = writeln!(stdout, "wrote {}", path.display());
    }
    Ok(Ran::Passed)
}

/// The scenario a firmware's controller runs in (`wip gains`, `wip export`):
/// `scenario`, or the controller's own (fig3, lqr, fig7, position,
/// cascade.toml), on the robot, with the gains, the sensors, the estimator
/// and the precision given.
fn firmware_scenario(
    run: &wip_cli::arguments::FirmwareRun,
    sensors: Option<&std::path::Path>,
    estimator: Estimator,
    precision: wip_sim::precision::Precision,
) -> Result<
    (
        wip_sim::scenario::Scenario,
        wip_sim::controller::ControllerKind,
    ),
    String,
> {
    use wip_cli::arguments::ExportedController;
    use wip_sim::controller::ControllerKind;
    let (kind, default_scenario) = match run.controller {
        ExportedController::Velocity => (ControllerKind::Velocity, "fig3".to_string()),
        ExportedController::Lqr => (ControllerKind::Lqr, "lqr".to_string()),
        ExportedController::Position => (ControllerKind::Position, "fig7".to_string()),
        ExportedController::Parking => (ControllerKind::Parking, "position".to_string()),
        ExportedController::Cascade => (
            ControllerKind::Cascade,
            concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/cascade.toml").to_string(),
        ),
    };
    let name = run.scenario.clone().unwrap_or(default_scenario);
    let mut scenario = resolve(&name).map_err(|e| e.to_string())?;
    set_sensing(&mut scenario, sensors, estimator)?;
    set_robot(&mut scenario, run.robot.as_deref(), false)?;
    set_gains(&mut scenario, run.gains.as_deref())?;
    scenario.set_precision(precision);
    Ok((scenario, kind))
}

/// `wip gains`: the report of what the firmware applies, to `--out` or
/// standard output.
pub fn gains(arguments: &wip_cli::arguments::Gains) -> Result<(), String> {
    let (scenario, kind) = firmware_scenario(
        &arguments.run,
        None,
        Estimator::Truth,
        wip_sim::precision::Precision::F64,
    )?;
    let run = wip_cli::export::run_of(&scenario, kind)?;
    let report = wip_cli::gains::report(&scenario, run)?;
    let mut stdout = ReportOut;
    match &arguments.out {
        Some(path) => {
            let dir = match path.parent() {
                Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
                _ => std::path::PathBuf::from("."),
            };
            let Some(name) = path.file_name().and_then(|n| n.to_str()) else {
                return Err(format!("--out {}: not a file name", path.display()));
            };
            let written = wip_cli::output::write_files_atomically(
                &dir,
                vec![(
                    name.to_string(),
                    wip_cli::output::bytes_writer(report.into_bytes()),
                )],
            )
            .map_err(|e| e.to_string())?;
            for path in &written {
                let _ = writeln!(stdout, "wrote {}", path.display());
            }
        }
        None => {
            let _ = write!(stdout, "{report}");
        }
    }
    Ok(())
}

/// `wip export`: the controller's run of its scenario on the robot, with
/// the gains and the sensors given, built into the C library.
pub fn export(arguments: &wip_cli::arguments::Export) -> Result<(), String> {
    use wip_cli::arguments::FirmwareEstimator;
    let estimator = match arguments.estimator {
        FirmwareEstimator::Complementary => Estimator::Complementary,
        FirmwareEstimator::Ekf => Estimator::Ekf,
    };
    let (scenario, controller) = firmware_scenario(
        &arguments.run,
        arguments.sensors.as_deref(),
        estimator,
        arguments.precision,
    )?;
    signals::install();
    let written = wip_cli::export::export(
        &scenario,
        &wip_cli::export::ExportRequest {
            controller,
            out: arguments.out.clone(),
            target: arguments.target.clone(),
            with_std: arguments.with_std,
            tilt_limit: arguments.tilt_limit,
        },
    )?;
    let mut stdout = ReportOut;
    for path in &written {
        let _ = writeln!(stdout, "wrote {}", path.display());
    }
    Ok(())
}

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
//! The arguments are parsed by clap, so `wip --help`, `wip <command> --help`
//! and `wip --version` work as in any Rust command line. What each command
//! does is in `commands.rs` and in this crate's README.
//!
//! Exit codes: 0 on success (a run that the safety layer stopped with a fault
//! succeeds: the fault is reported), 2 on bad input (an unknown scenario,
//! flag or key, a malformed file, a value out of range, an unwritable `--out`,
//! an output over the budget) or a failed run (divergence, with its time and
//! state). Nothing is written unless every run succeeds.

use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

mod commands;

/// Simulate the wheeled inverted pendulum of Pathak, Franch and Agrawal
/// (IEEE T-RO 2005) under its controllers, and study their robustness.
#[derive(Parser, Debug)]
#[command(name = "wip", version, arg_required_else_help = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a scenario and write its CSV rows, summary.json and figure.
    #[command(
        args_conflicts_with_subcommands = true,
        subcommand_negates_reqs = true,
        allow_negative_numbers = true
    )]
    Simulate(Simulate),
    /// Run a Monte Carlo study of a scenario under parameter uncertainty.
    #[command(allow_negative_numbers = true)]
    Robustness(Robustness),
    /// Merge the shards of a study (`wip robustness --shard k/n`) into the files of one run.
    RobustnessMerge(RobustnessMerge),
}

#[derive(Args, Debug)]
struct Simulate {
    #[command(subcommand)]
    sweep: Option<SimulateCommand>,
    #[command(flatten)]
    scenario: SimulateScenario,
}

#[derive(Subcommand, Debug)]
enum SimulateCommand {
    /// Run both position laws (the paper's and the parking law) from many seeded starts.
    #[command(allow_negative_numbers = true)]
    PositionSweep(PositionSweep),
}

/// The arguments of `wip simulate <SCENARIO>`.
#[derive(Args, Debug)]
pub struct SimulateScenario {
    /// A built-in scenario (fig3, fig4, fig7, lqr, position) or a TOML file.
    #[arg(value_name = "SCENARIO", required = true)]
    pub scenario: Option<String>,
    /// The directory the files are written to (created if missing).
    #[arg(long, value_name = "DIR", required = true)]
    pub out: Option<PathBuf>,
    /// CSV rows per second, in (0, sample_rate] Hz; default the scenario's, at most 200 Hz.
    #[arg(long, value_name = "HZ", value_parser = commands::rate)]
    pub output_rate: Option<f64>,
    /// A TOML file whose [safety] and [imperfections] tables apply to every run.
    #[arg(long, value_name = "FILE")]
    pub imperfections: Option<PathBuf>,
}

/// The arguments of `wip simulate position-sweep`.
#[derive(Args, Debug)]
pub struct PositionSweep {
    /// The directory the files are written to (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// How many starts, from 1 to 100000.
    #[arg(long, value_name = "N", default_value_t = 200, value_parser = commands::whole::<1, 100_000>)]
    pub starts: usize,
    /// The seed of the starts, a whole number from 0 to 2^64 - 1.
    #[arg(long, value_name = "S", default_value_t = 1, value_parser = commands::seed)]
    pub seed: u64,
    /// Threads, from 1 to 1024; default all cores.
    #[arg(long, value_name = "T", value_parser = commands::whole::<1, 1024>)]
    pub threads: Option<usize>,
}

/// The arguments of `wip robustness`.
#[derive(Args, Debug)]
pub struct Robustness {
    /// A built-in scenario (fig3, fig4, fig7) or a TOML file.
    #[arg(value_name = "SCENARIO")]
    pub scenario: String,
    /// Trials per controller, setup and level, from 1 to 10000000.
    #[arg(long, value_name = "N", value_parser = commands::whole::<1, 10_000_000>)]
    pub trials: usize,
    /// The study's seed, a whole number from 0 to 2^64 - 1.
    #[arg(long, value_name = "S", value_parser = commands::seed)]
    pub seed: u64,
    /// The directory the files are written to (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Threads, from 1 to 1024; default all cores.
    #[arg(long, value_name = "T", value_parser = commands::whole::<1, 1024>)]
    pub threads: Option<usize>,
    /// Uncertainty levels, comma-separated per cents in [0, 100).
    #[arg(long, value_name = "L,...", value_parser = commands::levels)]
    pub levels: Option<commands::Levels>,
    /// Run the k-th of n slices of the trials (1 <= k <= n) and write its rows with a manifest.
    #[arg(long, value_name = "k/n", value_parser = commands::shard)]
    pub shard: Option<wip_cli::robustness::Shard>,
    /// A TOML file whose [safety], [imperfections] and [robustness] tables apply to every trial.
    #[arg(long, value_name = "FILE")]
    pub imperfections: Option<PathBuf>,
}

/// The arguments of `wip robustness-merge`.
#[derive(Args, Debug)]
pub struct RobustnessMerge {
    /// The shards' directories (each the --out of a `--shard k/n` run).
    #[arg(value_name = "DIR")]
    pub shards: Vec<PathBuf>,
    /// The directory the merged files are written to (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(error) => {
            // Help and version go to stdout with exit code 0, usage errors to
            // stderr with exit code 2; a stream that cannot be written is no
            // reason to panic.
            let _ = error.print();
            return ExitCode::from(u8::try_from(error.exit_code()).unwrap_or(2));
        }
    };
    let outcome = match cli.command {
        Command::Simulate(Simulate {
            sweep: Some(SimulateCommand::PositionSweep(sweep)),
            ..
        }) => commands::sweep(&sweep),
        Command::Simulate(Simulate { scenario, .. }) => commands::simulate(&scenario),
        Command::Robustness(study) => commands::study(&study),
        Command::RobustnessMerge(merge) => commands::merge(&merge),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            let _ = writeln!(std::io::stderr(), "error: {message}");
            ExitCode::from(2)
        }
    }
}

//! `wip`: simulate the paper's controllers, and study their robustness.
//!
//! ```text
//! wip simulate <fig3|fig4|fig7|lqr|position|FILE.toml> --out DIR [--output-rate HZ] [--imperfections FILE]
//! wip simulate position-sweep --out DIR [--starts N] [--seed S] [--threads T]
//! wip robustness <fig3|fig4|fig7|FILE.toml> --trials N --seed S --out DIR
//!     [--threads T] [--levels 0,5,10,20,30] [--shard k/n] [--imperfections FILE]
//! wip robustness-merge DIR... --out DIR
//! wip tune <lqr|parking|velocity|position> <fig3|fig4|fig7> --out DIR
//!     [--budget N] [--seed S] [--trials T] [--imperfections FILE] [--bounds FILE]
//!     [--sensors FILE] [--estimator E] [--precision P] [--objective effort|settling] [--threads T]
//! wip accuracy --out DIR [--states N] [--seed S]
//! wip gains --controller C [--scenario S] [--robot FILE] [--gains FILE] [--out FILE]
//! wip export --controller C [--scenario S] [--robot FILE] [--gains FILE]
//!     [--sensors FILE] [--estimator E] [--precision P] [--target T] --out DIR
//! ```
//!
//! The arguments are parsed by clap, so `wip --help`, `wip <command> --help`
//! and `wip --version` work as in any Rust command line. What each command
//! does is in `commands.rs` and in this crate's README.
//!
//! Exit codes: 0 on success (a run that the safety layer stopped with a fault
//! succeeds: the fault is reported); 2 on bad input (an unknown scenario,
//! flag or key, a malformed file, a value out of range, an impossible robot,
//! an unwritable `--out` or standard output, an output over the budget) or an
//! interruption, with nothing written; 3 when the command ran and wrote its
//! files but what was asked for does not hold (a run fell or failed: its
//! samples up to then and the cause; `wip tune` found no feasible candidate).

use std::io::Write as _;
use std::process::ExitCode;

use clap::Parser as _;
use wip_cli::arguments::{Cli, Command, Simulate, SimulateCommand};

mod commands;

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
        }) => commands::sweep(&sweep).map(|()| commands::Ran::Passed),
        Command::Simulate(Simulate { scenario, .. }) => commands::simulate(&scenario),
        Command::Robustness(study) => commands::study(&study).map(|()| commands::Ran::Passed),
        Command::RobustnessMerge(merge) => commands::merge(&merge).map(|()| commands::Ran::Passed),
        Command::Tune(tune) => commands::tune(&tune),
        Command::Accuracy(accuracy) => {
            commands::accuracy(&accuracy).map(|()| commands::Ran::Passed)
        }
        Command::Identify(identify) => commands::identify(&identify),
        Command::Excite(excite) => commands::excite(&excite).map(|()| commands::Ran::Passed),
        Command::IdentifyStudy(study) => commands::identify_study(&study),
        Command::Gains(gains) => commands::gains(&gains).map(|()| commands::Ran::Passed),
        Command::Export(export) => commands::export(&export).map(|()| commands::Ran::Passed),
    };
    if let (Ok(_), Some(failure)) = (&outcome, commands::stdout_failure()) {
        let _ = writeln!(
            std::io::stderr(),
            "error: cannot write the report to standard output: {failure} (the files are written)"
        );
        return ExitCode::from(2);
    }
    match outcome {
        Ok(commands::Ran::Passed) => ExitCode::SUCCESS,
        Ok(commands::Ran::Failed(message)) => {
            let _ = writeln!(std::io::stderr(), "failed: {message}");
            ExitCode::from(3)
        }
        Err(message) => {
            let _ = writeln!(std::io::stderr(), "error: {message}");
            ExitCode::from(2)
        }
    }
}

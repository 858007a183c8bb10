//! The `modik` command line: rank a module catalog on a path, track a path
//! with an arm, print the built-in catalogs, export a configuration as URDF.
//! See the crate README.

mod atomic;
mod catalog;
mod cli;
mod export;
mod input;
mod merge;
mod output;
mod plots;
mod progress;
mod rank;
mod track;
mod view;

use std::process::ExitCode;

use clap::Parser as _;

use crate::cli::{Cli, Command};

/// The signals whose default action ends the program and which a user or
/// a job system sends to stop a run: each removes the temporary files
/// first, and the program exits with 128 + the signal's number (130 for
/// SIGINT, as a shell reports it).
const ENDING_SIGNALS: [i32; 6] = [
    signal_hook::consts::SIGINT,
    signal_hook::consts::SIGTERM,
    signal_hook::consts::SIGHUP,
    signal_hook::consts::SIGQUIT,
    signal_hook::consts::SIGUSR1,
    signal_hook::consts::SIGUSR2,
];

fn main() -> ExitCode {
    // An interrupted run leaves no temporary file behind; without a handler
    // (it failed to install) the run is still correct, only uncleaned.
    if let Ok(mut signals) = signal_hook::iterator::Signals::new(ENDING_SIGNALS) {
        std::thread::spawn(move || {
            if let Some(signal) = signals.forever().next() {
                atomic::remove_temporaries();
                std::process::exit(128 + signal);
            }
        });
    }
    let cli = Cli::parse();
    if output::stdout_was_closed() {
        eprintln!(
            "error: standard output is closed: give it a file (> FILE), or > /dev/null to discard it"
        );
        return ExitCode::FAILURE;
    }
    let outcome = match &cli.command {
        Command::Rank(args) => rank::run(args),
        Command::Track(args) => track::run(args),
        Command::Catalog(args) => catalog::run(args),
        Command::Merge(args) => merge::run(args),
        Command::Export(args) => export::run(args),
        Command::View(args) => view::run(args),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) if error.is::<output::StdoutClosed>() => ExitCode::from(output::CLOSED_STATUS),
        Err(error) => {
            eprintln!("error: {}", input::one_line(&format!("{error:#}")));
            ExitCode::FAILURE
        }
    }
}

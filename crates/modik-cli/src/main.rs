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

/// The exit status after SIGINT, SIGTERM or SIGHUP (128 + SIGINT's 2).
const INTERRUPTED_STATUS: i32 = 130;

fn main() -> ExitCode {
    // An interrupted run leaves no temporary file behind; without a handler
    // (it failed to install) the run is still correct, only uncleaned.
    let _ = ctrlc::set_handler(|| {
        atomic::remove_temporaries();
        std::process::exit(INTERRUPTED_STATUS);
    });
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

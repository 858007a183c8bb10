//! The `modik` command line: rank a module catalog on a path, track a path
//! with an arm, print the built-in catalogs. See the crate README.

mod atomic;
mod catalog;
mod cli;
mod input;
mod output;
mod progress;
mod rank;
mod track;

use std::process::ExitCode;

use clap::Parser as _;

use crate::cli::{Cli, Command};

fn main() -> ExitCode {
    let cli = Cli::parse();
    let outcome = match &cli.command {
        Command::Rank(args) => rank::run(args),
        Command::Track(args) => track::run(args),
        Command::Catalog(args) => catalog::run(args),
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

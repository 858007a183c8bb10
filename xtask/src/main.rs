//! modik's repository tasks, run as `cargo xtask <task>` (matklad's xtask
//! convention: the alias lives in `.cargo/config.toml`).
//!
//! `cargo xtask` with no arguments lists the tasks: `reproduce`, which
//! regenerates the paper's figures and tables (SPEC §9), and `bench-peers`,
//! which times modik against its peers on the SPEC §6 task; see
//! `xtask/README.md`.

mod bench_peers;
mod flags;
mod reproduce;

use std::process::ExitCode;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> anyhow::Result<()> {
    match flags::parse(std::env::args().skip(1))? {
        flags::Task::Help => {
            print!("{}", flags::help_text());
            Ok(())
        }
        flags::Task::Reproduce(reproduce_flags) => reproduce::run(&reproduce_flags),
        flags::Task::BenchPeers(bench_flags) => bench_peers::run(&bench_flags),
    }
}

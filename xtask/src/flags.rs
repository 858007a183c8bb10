//! Command-line parsing, by hand (rust-analyzer style): the grammar is small
//! and the error messages name the valid choices.

use std::path::PathBuf;

use anyhow::{Context as _, bail};

use crate::reproduce::artifacts;

/// What `cargo xtask …` was asked to do.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Task {
    /// No task, `help`, `--help` or `-h`: print the task list.
    Help,
    /// `reproduce [ID…] [--out DIR] [--quick] [--check | --bless]`.
    Reproduce(ReproduceFlags),
    /// `bench-peers [--out DIR] [--ray-modules N] [--quick]`.
    BenchPeers(BenchPeersFlags),
}

/// Options of the `bench-peers` task.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BenchPeersFlags {
    /// `--out DIR`; `None` means `target/bench-peers` under the workspace
    /// root.
    pub out: Option<PathBuf>,
    /// `--ray-modules N`: the Ray comparison ranks the first N modules of
    /// `catalogs/pool-10.toml` (default 8).
    pub ray_modules: usize,
    /// `--quick`: one repetition per timing and short criterion runs (a
    /// smoke run; the numbers are noisier).
    pub quick: bool,
}

/// What `reproduce` does with the artifacts it runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Write the outputs into the output folder.
    Run,
    /// Run the quick variant into a temporary folder and compare it against
    /// the committed expected outputs.
    Check,
    /// Run the quick variant and overwrite the committed expected outputs.
    Bless,
}

/// Options of the `reproduce` task.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReproduceFlags {
    /// Artifact ids in the order given, without duplicates; empty means all.
    pub ids: Vec<String>,
    /// `--out DIR`; `None` means `target/reproduce` under the workspace root.
    pub out: Option<PathBuf>,
    /// `--quick`: the smaller CI variant (implied by `--check` and `--bless`).
    pub quick: bool,
    /// Run, check or bless.
    pub mode: Mode,
}

/// One line per task, for `cargo xtask` and `cargo xtask help`.
pub fn help_text() -> String {
    let ids: Vec<&str> = artifacts::ALL.iter().map(|artifact| artifact.id).collect();
    let mut text = String::from(
        "usage: cargo xtask <task>\n\ntasks:\n  \
         help       print this list\n  \
         reproduce  regenerate the paper's figures and tables: \
         reproduce [ID…] [--out DIR] [--quick] [--check | --bless]\n  \
         bench-peers  time modik against roboticstoolbox-python and Pinocchio on the SPEC §6 task \
         (a venv under target/): bench-peers [--out DIR] [--ray-modules N] [--quick]\n\n",
    );
    text.push_str(&format!("reproduce ids: {}\n", ids.join(", ")));
    text.push_str(
        "  --out DIR  output folder (default: target/reproduce under the workspace root)\n  \
         --quick    smaller runs for CI\n  \
         --check    run --quick into a temporary folder and compare with xtask/expected/\n  \
         --bless    run --quick and overwrite xtask/expected/\n",
    );
    text
}

/// Parses the arguments after `cargo xtask`.
pub fn parse(args: impl IntoIterator<Item = String>) -> anyhow::Result<Task> {
    let mut args = args.into_iter();
    let Some(task) = args.next() else {
        return Ok(Task::Help);
    };
    match task.as_str() {
        "help" | "--help" | "-h" => Ok(Task::Help),
        "reproduce" => parse_reproduce(args),
        "bench-peers" => parse_bench_peers(args),
        other => bail!("unknown task `{other}`; valid tasks: help, reproduce, bench-peers"),
    }
}

fn parse_reproduce(mut args: impl Iterator<Item = String>) -> anyhow::Result<Task> {
    let mut flags = ReproduceFlags {
        ids: Vec::new(),
        out: None,
        quick: false,
        mode: Mode::Run,
    };
    let mut check = false;
    let mut bless = false;
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--help" | "-h" => return Ok(Task::Help),
            "--quick" => flags.quick = true,
            "--check" => check = true,
            "--bless" => bless = true,
            "--out" => {
                let dir = args.next().context("`--out` needs a folder")?;
                flags.out = Some(PathBuf::from(dir));
            }
            flag if flag.starts_with('-') => {
                bail!("unknown flag `{flag}`; valid flags: --out DIR, --quick, --check, --bless")
            }
            id => {
                if artifacts::find(id).is_none() {
                    bail!(
                        "unknown artifact `{id}`; valid ids: {}",
                        artifacts::ids().join(", ")
                    );
                }
                if !flags.ids.iter().any(|seen| seen == id) {
                    flags.ids.push(id.to_owned());
                }
            }
        }
    }
    flags.mode = match (check, bless) {
        (true, true) => bail!("`--check` and `--bless` exclude each other"),
        (true, false) => Mode::Check,
        (false, true) => Mode::Bless,
        (false, false) => Mode::Run,
    };
    if flags.mode != Mode::Run {
        if flags.out.is_some() {
            bail!("`--out` applies to plain runs; `--check` and `--bless` use xtask/expected/");
        }
        flags.quick = true;
    }
    Ok(Task::Reproduce(flags))
}

fn parse_bench_peers(mut args: impl Iterator<Item = String>) -> anyhow::Result<Task> {
    let mut flags = BenchPeersFlags {
        out: None,
        ray_modules: 8,
        quick: false,
    };
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--help" | "-h" => return Ok(Task::Help),
            "--quick" => flags.quick = true,
            "--out" => {
                let dir = args.next().context("`--out` needs a folder")?;
                flags.out = Some(PathBuf::from(dir));
            }
            "--ray-modules" => {
                let n = args.next().context("`--ray-modules` needs a number")?;
                flags.ray_modules = match n.parse() {
                    Ok(n @ 1..=10) => n,
                    _ => bail!("`--ray-modules {n}`: expected 1 to 10 (modules of pool-10)"),
                };
            }
            other => {
                bail!(
                    "unknown argument `{other}`; valid flags: --out DIR, --ray-modules N, --quick"
                )
            }
        }
    }
    Ok(Task::BenchPeers(flags))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    fn parse_words(words: &str) -> anyhow::Result<Task> {
        parse(words.split_whitespace().map(str::to_owned))
    }

    fn reproduce(words: &str) -> ReproduceFlags {
        match parse_words(words).unwrap() {
            Task::Reproduce(flags) => flags,
            other => panic!("`{words}` parsed as {other:?}"),
        }
    }

    #[test]
    fn no_arguments_and_help_print_the_task_list() {
        assert_eq!(parse_words("").unwrap(), Task::Help);
        assert_eq!(parse_words("help").unwrap(), Task::Help);
        assert_eq!(parse_words("--help").unwrap(), Task::Help);
        assert_eq!(parse_words("reproduce --help").unwrap(), Task::Help);
        assert!(help_text().contains("reproduce"));
    }

    #[test]
    fn plain_reproduce_runs_everything_into_the_default_folder() {
        let flags = reproduce("reproduce");
        assert_eq!(
            flags,
            ReproduceFlags {
                ids: Vec::new(),
                out: None,
                quick: false,
                mode: Mode::Run
            }
        );
    }

    #[test]
    fn ids_keep_their_order_without_duplicates() {
        let first = artifacts::ALL[0].id;
        let last = artifacts::ALL[artifacts::ALL.len() - 1].id;
        let flags = reproduce(&format!(
            "reproduce {last} {first} {last} --quick --out /tmp/x"
        ));
        assert_eq!(flags.ids, vec![last.to_owned(), first.to_owned()]);
        assert!(flags.quick);
        assert_eq!(flags.out, Some(PathBuf::from("/tmp/x")));
    }

    #[test]
    fn check_and_bless_imply_quick() {
        let check = reproduce("reproduce --check");
        assert_eq!((check.mode, check.quick), (Mode::Check, true));
        let bless = reproduce("reproduce --quick --bless");
        assert_eq!((bless.mode, bless.quick), (Mode::Bless, true));
    }

    #[test]
    fn errors_name_the_valid_choices() {
        let unknown_id = parse_words("reproduce fig99").unwrap_err().to_string();
        assert!(unknown_id.contains("fig99"), "{unknown_id}");
        for id in artifacts::ids() {
            assert!(unknown_id.contains(id), "{unknown_id} lacks {id}");
        }
        let unknown_task = parse_words("reproduse").unwrap_err().to_string();
        assert!(unknown_task.contains("reproduse") && unknown_task.contains("reproduce"));
        let unknown_flag = parse_words("reproduce --fast").unwrap_err().to_string();
        assert!(unknown_flag.contains("--fast") && unknown_flag.contains("--quick"));
        assert!(parse_words("reproduce --out").is_err());
        assert!(parse_words("reproduce --check --bless").is_err());
        assert!(parse_words("reproduce --check --out /tmp/x").is_err());
    }

    #[test]
    fn bench_peers_takes_a_folder_a_pool_size_and_quick() {
        let flags = |words| match parse_words(words).unwrap() {
            Task::BenchPeers(flags) => flags,
            other => panic!("`{words}` parsed as {other:?}"),
        };
        let plain = flags("bench-peers");
        assert_eq!(
            (plain.out, plain.ray_modules, plain.quick),
            (None, 8, false)
        );
        let all = flags("bench-peers --out /tmp/p --ray-modules 10 --quick");
        assert_eq!(
            (all.out, all.ray_modules, all.quick),
            (Some(PathBuf::from("/tmp/p")), 10, true)
        );
        assert!(parse_words("bench-peers --ray-modules 11").is_err());
        assert!(parse_words("bench-peers --fast").is_err());
        assert!(help_text().contains("bench-peers"));
    }
}

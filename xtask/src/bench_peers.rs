//! `cargo xtask bench-peers`: modik against roboticstoolbox-python and
//! Pinocchio on the SPEC §6 task, in one run on one machine.
//!
//! Makes (or reuses) a venv under `target/bench-peers/venv` with the peers
//! from the package registry and modik's wheel built from `python/`, runs
//! the mapping crate's criterion benches of the task, then
//! `xtask/peers/peers.py`, which times the peers and modik's Python API,
//! checks that they solve the same task, and writes `REPORT.md` and
//! `report.json` (with the Rust numbers) to the output folder.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

use anyhow::{Context as _, Result, bail};

use crate::flags::BenchPeersFlags;
use crate::reproduce::output::workspace_root;

/// The peers, pinned to the versions the comparison was written for.
const PEERS: [&str; 4] = [
    "roboticstoolbox-python==1.5.*",
    "pin==4.1.*",
    "ray==2.61.*",
    "numpy",
];

/// Runs `cargo xtask bench-peers`.
///
/// # Errors
/// When a step fails (venv, installs, benches, the peers' script) or a
/// consistency check of the script fails.
pub fn run(flags: &BenchPeersFlags) -> Result<()> {
    let root = workspace_root();
    let out = flags
        .out
        .clone()
        .unwrap_or_else(|| root.join("target").join("bench-peers"));
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let venv = root.join("target").join("bench-peers").join("venv");
    let python = venv.join("bin").join("python");
    if !python.exists() {
        eprintln!("bench-peers: creating {}", venv.display());
        status(Command::new("python3").args(["-m", "venv"]).arg(&venv))?;
    }
    eprintln!("bench-peers: installing the peers and modik's wheel (python/) into the venv");
    status(
        Command::new(&python)
            .args(["-m", "pip", "install", "--quiet"])
            .args(PEERS),
    )?;
    status(
        Command::new(&python)
            .args([
                "-m",
                "pip",
                "install",
                "--quiet",
                "--force-reinstall",
                "--no-deps",
            ])
            .arg(root.join("python")),
    )?;
    eprintln!("bench-peers: building the command line (release)");
    status(Command::new(cargo()).current_dir(&root).args([
        "build",
        "--quiet",
        "--release",
        "--locked",
        "-p",
        "modik-cli",
    ]))?;
    eprintln!("bench-peers: the Rust benches of the task (criterion)");
    let rust = rust_benches(&root, flags.quick)?;
    let rust_file = out.join("rust.json");
    std::fs::write(&rust_file, serde_json::to_string_pretty(&rust)? + "\n")
        .with_context(|| format!("cannot write {}", rust_file.display()))?;
    eprintln!("bench-peers: the peers and modik's Python API (xtask/peers/peers.py)");
    let repeats = if flags.quick { "1" } else { "5" };
    status(
        Command::new(&python)
            .arg(root.join("xtask").join("peers").join("peers.py"))
            .arg("--rust")
            .arg(&rust_file)
            .arg("--cli")
            .arg(root.join("target").join("release").join("modik"))
            .arg("--repo")
            .arg(&root)
            .arg("--out")
            .arg(&out)
            .args(["--ray-modules", &flags.ray_modules.to_string()])
            .args(["--repeats", repeats]),
    )?;
    eprintln!("bench-peers: wrote {}", out.join("REPORT.md").display());
    Ok(())
}

fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned())
}

fn status(command: &mut Command) -> Result<()> {
    let shown = format!("{command:?}");
    let status = command
        .status()
        .with_context(|| format!("cannot run {shown}"))?;
    if !status.success() {
        bail!("{shown} failed ({status})");
    }
    Ok(())
}

/// The medians of the mapping crate's kinematics and tracking benches, ns,
/// by name: `kinematics/…`, `dt=0.001/<mode>/<solver>`,
/// `dt=0.0001/<mode>/<solver>`.
fn rust_benches(root: &Path, quick: bool) -> Result<BTreeMap<String, f64>> {
    let (warm_up, measure) = if quick { ("0.3", "1") } else { ("1", "3") };
    let output = Command::new(cargo())
        .current_dir(root)
        .args([
            "bench",
            "--quiet",
            "--locked",
            "-p",
            "modik-mapping",
            "--bench",
            "mapping",
            "--",
            "--output-format",
            "bencher",
            "--warm-up-time",
            warm_up,
            "--measurement-time",
            measure,
            "^mapping/(kinematics|track)",
        ])
        .output()
        .context("cannot run cargo bench")?;
    if !output.status.success() {
        bail!(
            "cargo bench failed: {}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
    let text = String::from_utf8_lossy(&output.stdout);
    let medians = parse_bencher(&text);
    if medians.is_empty() {
        bail!("cargo bench printed no results:\n{text}");
    }
    Ok(medians)
}

/// Reads criterion's `--output-format bencher` lines,
/// `test NAME ... bench: 787,123 ns/iter (+/- 1,234)`, keyed as
/// [`rust_benches`] says.
fn parse_bencher(text: &str) -> BTreeMap<String, f64> {
    text.lines()
        .filter_map(|line| {
            let rest = line.strip_prefix("test ")?;
            let (name, timing) = rest.split_once(" ... bench:")?;
            let ns: f64 = timing
                .split("ns/iter")
                .next()?
                .trim()
                .replace(',', "")
                .parse()
                .ok()?;
            let key = if let Some(bench) = name.strip_prefix("mapping/track_dt1e-4/") {
                format!("dt=0.0001/{bench}")
            } else if let Some(bench) = name.strip_prefix("mapping/track/") {
                format!("dt=0.001/{bench}")
            } else {
                name.strip_prefix("mapping/").unwrap_or(name).to_owned()
            };
            Some((key, ns))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bencher_lines_are_keyed_by_step_size() {
        let text = "\
Benchmarking mapping/track/newton/svd
test mapping/kinematics/fk/paper_arm ... bench:         210 ns/iter (+/- 3)
test mapping/track/newton/normal_equations ... bench:     787,123 ns/iter (+/- 1,234)
test mapping/track_dt1e-4/open_loop/svd ... bench:   4,780,000 ns/iter (+/- 9)
";
        let medians = parse_bencher(text);
        assert_eq!(medians.len(), 3);
        assert_eq!(medians["kinematics/fk/paper_arm"], 210.0);
        assert_eq!(medians["dt=0.001/newton/normal_equations"], 787_123.0);
        assert_eq!(medians["dt=0.0001/open_loop/svd"], 4_780_000.0);
    }
}

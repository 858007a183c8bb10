//! Writing one artifact's outputs: CSV tables, `summary.csv`, SVG plots and
//! `meta.json`, into `<out>/<artifact>/`.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context as _, bail};
use serde_json::json;

use super::artifact::{Artifact, Output};
use super::table::{Table, Tolerance};
use super::verdict::SummaryRow;

/// File name of the per-artifact summary table.
pub const SUMMARY_CSV: &str = "summary.csv";
/// File name of the per-artifact metadata.
pub const META_JSON: &str = "meta.json";
/// `meta.json` key that `--check` ignores (it changes with every commit).
pub const GIT_REVISION_KEY: &str = "git_revision";

/// The workspace root: the parent of xtask's manifest directory.
pub fn workspace_root() -> PathBuf {
    let manifest_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest_dir.parent().unwrap_or(manifest_dir).to_path_buf()
}

/// `git rev-parse HEAD` in the workspace, or `"unknown"`.
pub fn git_revision() -> String {
    Command::new("git")
        .args(["rev-parse", "HEAD"])
        .current_dir(workspace_root())
        .output()
        .ok()
        .filter(|output| output.status.success())
        .and_then(|output| String::from_utf8(output.stdout).ok())
        .map(|revision| revision.trim().to_owned())
        .filter(|revision| !revision.is_empty())
        .unwrap_or_else(|| "unknown".to_owned())
}

/// Whether `--check` compares a file of an artifact folder (CSV and
/// `meta.json`; SVGs are rendered from the CSVs' data and not compared).
pub fn is_compared(file_name: &str) -> bool {
    file_name.ends_with(".csv") || file_name == META_JSON
}

/// The compared files in `dir`, sorted; empty if `dir` does not exist.
pub fn compared_files(dir: &Path) -> anyhow::Result<BTreeSet<String>> {
    if !dir.exists() {
        return Ok(BTreeSet::new());
    }
    let mut files = BTreeSet::new();
    for entry in fs::read_dir(dir).with_context(|| format!("listing {}", dir.display()))? {
        let name = entry?.file_name().to_string_lossy().into_owned();
        if is_compared(&name) {
            files.insert(name);
        }
    }
    Ok(files)
}

/// The summary rows as a table (compared by `--check` like any CSV).
pub fn summary_table(rows: &[SummaryRow]) -> Table {
    let mut table = Table::new(
        SUMMARY_CSV.trim_end_matches(".csv"),
        &[
            "quantity",
            "paper",
            "ours",
            "unit",
            "tolerance",
            "verdict",
            "reason",
        ],
    );
    for row in rows {
        table.push(vec![
            row.quantity.as_str().into(),
            row.paper.into(),
            row.ours.into(),
            row.unit.as_str().into(),
            row.tolerance.into(),
            row.verdict.as_str().into(),
            row.reason.as_str().into(),
        ]);
    }
    table
}

/// The `--check` tolerance of `column` in the file `file_name` of `output`.
pub fn column_tolerance(output: &Output, file_name: &str, column: &str) -> Tolerance {
    output
        .tables
        .iter()
        .find(|table| table.file_name() == file_name)
        .map_or(Tolerance::DEFAULT, |table| table.tolerance(column))
}

/// Writes `output` into `dir` (created; stale outputs of a previous run are
/// removed first) and returns the written file names.
pub fn write_artifact(
    dir: &Path,
    artifact: &Artifact,
    output: &Output,
    quick: bool,
) -> anyhow::Result<Vec<String>> {
    fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    remove_stale(dir)?;
    let mut files = Vec::new();
    let summary = summary_table(&output.summary);
    for table in output.tables.iter().chain([&summary]) {
        let name = table.file_name();
        claim(&mut files, name.clone(), artifact)?;
        table.write_csv(&dir.join(&name))?;
    }
    for figure in &output.plots {
        let name = figure.file_name();
        claim(&mut files, name.clone(), artifact)?;
        let svg =
            modik_plot::svg(figure).with_context(|| format!("rendering {}/{name}", artifact.id))?;
        fs::write(dir.join(&name), svg)
            .with_context(|| format!("writing {}/{name}", artifact.id))?;
    }
    let meta = json!({
        "artifact": artifact.id,
        "title": artifact.title,
        "paper_item": artifact.paper_item,
        "quick": quick,
        "crate_version": env!("CARGO_PKG_VERSION"),
        GIT_REVISION_KEY: git_revision(),
        "parameters": output.parameters,
        "files": files,
    });
    let meta_path = dir.join(META_JSON);
    fs::write(&meta_path, serde_json::to_string_pretty(&meta)? + "\n")
        .with_context(|| format!("writing {}", meta_path.display()))?;
    files.push(META_JSON.to_owned());
    Ok(files)
}

fn claim(files: &mut Vec<String>, name: String, artifact: &Artifact) -> anyhow::Result<()> {
    if files.contains(&name) || name == META_JSON {
        bail!("artifact `{}` writes `{name}` twice", artifact.id);
    }
    files.push(name);
    Ok(())
}

fn remove_stale(dir: &Path) -> anyhow::Result<()> {
    for entry in fs::read_dir(dir).with_context(|| format!("listing {}", dir.display()))? {
        let path = entry?.path();
        let name = path
            .file_name()
            .map(|name| name.to_string_lossy().into_owned());
        if name.is_some_and(|name| is_compared(&name) || name.ends_with(".svg")) {
            fs::remove_file(&path).with_context(|| format!("removing {}", path.display()))?;
        }
    }
    Ok(())
}

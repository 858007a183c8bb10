//! `--check` and `--bless`: one code path with the plain run. Both run the
//! quick variant into a temporary folder; `--check` compares it with the
//! committed `xtask/expected/<artifact>/`, `--bless` copies it there.

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context as _, bail};
use serde_json::Value;

use super::Produced;
use super::artifact::{Artifact, Output};
use super::output::{self, GIT_REVISION_KEY, META_JSON};
use super::table;

/// At most this many differences are printed per file.
const MAX_LINES_PER_FILE: usize = 20;

/// The committed expected outputs.
pub fn expected_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("expected")
}

/// A fresh temporary folder for one check or bless run.
fn scratch_dir() -> anyhow::Result<PathBuf> {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |elapsed| elapsed.subsec_nanos());
    let dir = std::env::temp_dir().join(format!("modik-xtask-{}-{nanos}", std::process::id()));
    fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    Ok(dir)
}

/// Runs the quick variant of `selected` and compares it with the expected
/// outputs; prints every difference and fails if there is one.
pub fn check(selected: &[&'static Artifact]) -> anyhow::Result<()> {
    let scratch = scratch_dir()?;
    let produced = super::produce(selected, &scratch, true)?;
    let mut failed = Vec::new();
    for item in &produced {
        let id = item.artifact.id;
        let differences =
            compare_artifact(&scratch.join(id), &expected_root().join(id), &item.output)?;
        if differences.is_empty() {
            eprintln!("check {id}: ok");
        } else {
            eprintln!("check {id}: {} difference(s)", differences.len());
            for line in &differences {
                eprintln!("  {line}");
            }
            failed.push(id);
        }
    }
    if failed.is_empty() {
        fs::remove_dir_all(&scratch).with_context(|| format!("removing {}", scratch.display()))?;
        return Ok(());
    }
    bail!(
        "{} differ from xtask/expected/ (fresh outputs kept in {}); if the change is intended, \
         run `cargo xtask reproduce --quick --bless` and commit the result",
        failed.join(", "),
        scratch.display()
    )
}

/// Runs the quick variant of `selected` and replaces their expected outputs.
pub fn bless(selected: &[&'static Artifact]) -> anyhow::Result<()> {
    let scratch = scratch_dir()?;
    let produced: Vec<Produced> = super::produce(selected, &scratch, true)?;
    for item in &produced {
        let id = item.artifact.id;
        let expected = expected_root().join(id);
        fs::create_dir_all(&expected)
            .with_context(|| format!("creating {}", expected.display()))?;
        for stale in output::compared_files(&expected)? {
            fs::remove_file(expected.join(&stale))?;
        }
        for file in output::compared_files(&scratch.join(id))? {
            let from = scratch.join(id).join(&file);
            let to = expected.join(&file);
            if file == META_JSON {
                let meta = without_revision(read_json(&from)?);
                fs::write(&to, serde_json::to_string_pretty(&meta)? + "\n")?;
            } else {
                fs::copy(&from, &to).with_context(|| format!("copying to {}", to.display()))?;
            }
        }
        eprintln!("blessed {}", expected.display());
    }
    fs::remove_dir_all(&scratch).with_context(|| format!("removing {}", scratch.display()))?;
    Ok(())
}

/// Differences between a fresh artifact folder and its expected folder: the
/// set of compared files, each CSV cell within its column's tolerance, and
/// `meta.json` apart from the git revision.
pub fn compare_artifact(
    fresh: &Path,
    expected: &Path,
    output: &Output,
) -> anyhow::Result<Vec<String>> {
    let expected_files = output::compared_files(expected)?;
    if expected_files.is_empty() {
        return Ok(vec![format!(
            "no expected outputs in {}; run `cargo xtask reproduce --quick --bless`",
            expected.display()
        )]);
    }
    let fresh_files = output::compared_files(fresh)?;
    let mut differences = Vec::new();
    for missing in expected_files.difference(&fresh_files) {
        differences.push(format!("{missing}: expected but not produced"));
    }
    for extra in fresh_files.difference(&expected_files) {
        differences.push(format!("{extra}: produced but not expected"));
    }
    for file in fresh_files.intersection(&expected_files) {
        let lines = if file == META_JSON {
            compare_meta(&fresh.join(file), &expected.join(file))?
        } else {
            table::compare_csv(
                &table::read_csv(&fresh.join(file))?,
                &table::read_csv(&expected.join(file))?,
                |column| output::column_tolerance(output, file, column),
                MAX_LINES_PER_FILE,
            )
        };
        differences.extend(lines.into_iter().map(|line| format!("{file}: {line}")));
    }
    Ok(differences)
}

fn read_json(path: &Path) -> anyhow::Result<Value> {
    let text = fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))
}

fn without_revision(mut meta: Value) -> Value {
    if let Some(object) = meta.as_object_mut() {
        object.remove(GIT_REVISION_KEY);
    }
    meta
}

fn compare_meta(fresh: &Path, expected: &Path) -> anyhow::Result<Vec<String>> {
    let fresh = without_revision(read_json(fresh)?);
    let expected = without_revision(read_json(expected)?);
    Ok(if fresh == expected {
        Vec::new()
    } else {
        vec![format!(
            "differs (git revision ignored):\n    fresh    {fresh}\n    expected {expected}"
        )]
    })
}

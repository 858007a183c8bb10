//! `cargo xtask reproduce`: regenerates the paper's figures and tables
//! (SPEC §9).
//!
//! Each artifact is one thin module in `artifacts/` registered in
//! `artifacts::ALL`. Its run function returns an [`Output`] (tables, plots,
//! parameters, summary rows); this module writes it:
//!
//! ```text
//! <out>/<artifact>/<table>.csv   long format, SI units in the column names
//! <out>/<artifact>/summary.csv   the artifact's summary rows
//! <out>/<artifact>/<plot>.svg
//! <out>/<artifact>/meta.json     parameters, git revision, crate version, quick flag
//! <out>/REPORT.md                per artifact: paper | ours | rel. diff | tolerance | verdict
//! <out>/summary.json             every summary row of the artifacts that ran
//! ```

pub mod artifacts;

mod artifact;
mod check;
pub(crate) mod output;
mod report;
mod table;
mod verdict;

use std::path::Path;
use std::time::Instant;

use anyhow::Context as _;

use crate::flags::{Mode, ReproduceFlags};

pub use artifact::{Artifact, Context, Output};

/// One artifact after it ran and was written.
#[derive(Debug)]
pub struct Produced {
    /// Which artifact.
    pub artifact: &'static Artifact,
    /// What it returned (summary rows carry the artifact id).
    pub output: Output,
    /// The files written into its folder.
    pub files: Vec<String>,
    /// Wall-clock time of its run function and writing, in seconds.
    pub elapsed_s: f64,
}

/// Runs the `reproduce` task.
pub fn run(flags: &ReproduceFlags) -> anyhow::Result<()> {
    let selected = artifacts::select(&flags.ids);
    match flags.mode {
        Mode::Run => {
            let out = flags
                .out
                .clone()
                .unwrap_or_else(|| output::workspace_root().join("target/reproduce"));
            produce(&selected, &out, flags.quick)?;
            eprintln!("wrote {}", out.join(report::REPORT_MD).display());
            Ok(())
        }
        Mode::Check => check::check(&selected),
        Mode::Bless => check::bless(&selected),
    }
}

/// Runs `selected` in order, writes each artifact's folder under `out`, then
/// `REPORT.md` and `summary.json` over them. Prints progress to stderr.
pub fn produce(
    selected: &[&'static Artifact],
    out: &Path,
    quick: bool,
) -> anyhow::Result<Vec<Produced>> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let mut produced = Vec::new();
    for &artifact in selected {
        eprintln!("{}: running ({})", artifact.id, artifact.paper_item);
        let start = Instant::now();
        let mut output = (artifact.run)(&Context { quick })
            .with_context(|| format!("artifact `{}` failed", artifact.id))?;
        for row in &mut output.summary {
            artifact.id.clone_into(&mut row.artifact);
        }
        let files = output::write_artifact(&out.join(artifact.id), artifact, &output, quick)?;
        let elapsed_s = start.elapsed().as_secs_f64();
        eprintln!("{}: done in {elapsed_s:.2} s", artifact.id);
        produced.push(Produced {
            artifact,
            output,
            files,
            elapsed_s,
        });
    }
    report::write(out, &produced, quick, &output::git_revision())?;
    Ok(produced)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use std::collections::HashSet;

    use super::table::{Table, Tolerance};
    use super::verdict::{PaperValue, SummaryRow};
    use super::*;
    use modik_plot::{Axis, Plot, Series, Shape};

    /// A trivial artifact exercising every output kind.
    fn demo_run(context: &Context) -> anyhow::Result<Output> {
        let steps = if context.quick { 3 } else { 5 };
        let mut output = Output::default();
        output.parameter("steps", steps);
        let mut table = Table::new("squares", &["k", "x_m", "noise_m"]).with_tolerance(
            "noise_m",
            Tolerance {
                abs: 1e-12,
                rel: 0.0,
            },
        );
        for k in 0..steps {
            let x = k as f64 * 0.1;
            table.push(vec![k.into(), x.into(), (x * 1e-16).into()]);
        }
        output.tables.push(table);
        output.plots.push(Plot {
            name: "line".to_owned(),
            title: "demo".to_owned(),
            x: Axis::linear("k"),
            y: Axis::log("x (m)"),
            series: vec![Series::new("x", Shape::Line(vec![(1.0, 0.1), (2.0, 0.2)]))],
            equal_aspect: false,
            legend: modik_plot::LegendPosition::UpperLeft,
        });
        let paper = PaperValue::printed("0.2", "demo");
        output
            .summary
            .push(SummaryRow::against_paper("x_last", "m", 0.2, &paper, None));
        Ok(output)
    }

    const DEMO: Artifact = Artifact {
        id: "demo",
        title: "a demo",
        paper_item: "Fig. 0",
        run: demo_run,
    };

    fn scratch(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("xtask-mod-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    #[test]
    fn registry_ids_are_unique_and_listed() {
        let mut seen = HashSet::new();
        for artifact in artifacts::ALL {
            assert!(seen.insert(artifact.id), "duplicate id {}", artifact.id);
            assert!(!artifact.id.is_empty() && !artifact.title.is_empty());
            assert!(artifacts::find(artifact.id).is_some());
        }
        assert_eq!(artifacts::select(&[]).len(), artifacts::ALL.len());
    }

    #[test]
    fn every_registered_artifact_has_committed_expected_outputs() {
        for artifact in artifacts::ALL {
            let dir = check::expected_root().join(artifact.id);
            let files = output::compared_files(&dir).unwrap();
            assert!(
                files.contains(output::META_JSON) && files.contains(output::SUMMARY_CSV),
                "{} lacks expected outputs: run `cargo xtask reproduce --quick --bless {}`",
                dir.display(),
                artifact.id
            );
        }
    }

    #[test]
    fn produce_writes_every_output_and_a_computed_summary() {
        let out = scratch("produce");
        let produced = produce(&[&DEMO], &out, true).unwrap();
        assert_eq!(
            produced[0].files,
            ["squares.csv", "summary.csv", "line.svg", "meta.json"]
        );
        for file in &produced[0].files {
            assert!(out.join("demo").join(file).is_file(), "{file} missing");
        }
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        let row = summary[0].as_object().unwrap();
        let keys: Vec<&str> = row.keys().map(String::as_str).collect();
        let mut expected = [
            "artifact",
            "quantity",
            "paper",
            "ours",
            "unit",
            "tolerance",
            "verdict",
            "reason",
        ];
        expected.sort_unstable();
        assert_eq!(keys, expected);
        assert_eq!(row["artifact"], "demo");
        assert_eq!(row["verdict"], "reproduced");
        let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
        assert!(report.contains("## demo") && report.contains("[squares.csv](demo/squares.csv)"));
        let meta: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("demo/meta.json")).unwrap())
                .unwrap();
        assert_eq!(meta["quick"], true);
        assert_eq!(meta["parameters"]["steps"], 3);
        std::fs::remove_dir_all(&out).unwrap();
    }

    #[test]
    fn comparison_accepts_a_rerun_and_reports_changes() {
        let expected = scratch("expected");
        let fresh = scratch("fresh");
        produce(&[&DEMO], &expected, true).unwrap();
        let produced = produce(&[&DEMO], &fresh, true).unwrap();
        let output = &produced[0].output;
        let (fresh_dir, expected_dir) = (fresh.join("demo"), expected.join("demo"));
        // A different git revision alone is no difference.
        let meta_path = expected_dir.join("meta.json");
        let meta = std::fs::read_to_string(&meta_path).unwrap();
        let mut meta: serde_json::Value = serde_json::from_str(&meta).unwrap();
        meta["git_revision"] = "0123abc".into();
        std::fs::write(&meta_path, meta.to_string()).unwrap();
        assert!(
            check::compare_artifact(&fresh_dir, &expected_dir, output)
                .unwrap()
                .is_empty()
        );
        // Noise within its declared absolute tolerance is no difference either.
        let csv = std::fs::read_to_string(expected_dir.join("squares.csv")).unwrap();
        let noisy: String = csv
            .lines()
            .map(|line| {
                if line.starts_with("2,") {
                    "2,0.2,5e-13".to_owned()
                } else {
                    line.to_owned()
                }
            })
            .map(|line| line + "\n")
            .collect();
        assert_ne!(noisy, csv, "{csv}");
        std::fs::write(expected_dir.join("squares.csv"), &noisy).unwrap();
        assert!(
            check::compare_artifact(&fresh_dir, &expected_dir, output)
                .unwrap()
                .is_empty()
        );
        // A changed number, a changed parameter and a missing file are.
        std::fs::write(
            expected_dir.join("squares.csv"),
            noisy.replace("2,0.2,", "2,0.21,"),
        )
        .unwrap();
        meta["parameters"]["steps"] = 4.into();
        std::fs::write(&meta_path, meta.to_string()).unwrap();
        std::fs::remove_file(fresh_dir.join("summary.csv")).unwrap();
        let differences = check::compare_artifact(&fresh_dir, &expected_dir, output).unwrap();
        assert_eq!(differences.len(), 3, "{differences:?}");
        assert!(differences[0].starts_with("summary.csv: expected but not produced"));
        assert!(differences[1].starts_with("meta.json: differs"));
        assert!(differences[2].contains("column `x_m`"), "{differences:?}");
        let nothing = check::compare_artifact(&fresh_dir, &scratch("none"), output).unwrap();
        assert!(nothing[0].contains("--bless"), "{nothing:?}");
        std::fs::remove_dir_all(&expected).unwrap();
        std::fs::remove_dir_all(&fresh).unwrap();
    }
}

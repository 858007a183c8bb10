//! `modik export`: a configuration as URDF, and its joint trajectory.

use std::io::Write as _;

use anyhow::{Context as _, Result};
use modik_mapping::NamedCurve;
use modik_modular::Configuration;
use modik_search::{EvaluationSettings, Evaluator, Method};

use crate::atomic::{AtomicFile, check_outputs, commit_all, present};
use crate::cli::ExportArgs;
use crate::input::{CatalogInput, PathInput, PointLimit, load_catalog, load_path};

/// Runs `modik export`. The URDF and the trajectory are committed
/// together ([`commit_all`]): a failure leaves both files as they were.
///
/// # Errors
/// Bad input files or options (a path option without `--trajectory`, which
/// alone reads a path), an unknown configuration, tracking failures and
/// outputs that cannot be written, each as one line.
pub fn run(args: &ExportArgs) -> Result<()> {
    let inputs = [("catalog", &args.catalog), ("--path", &args.path.path)];
    let urdf = Some(args.urdf.clone());
    let outputs = [("--urdf", &urdf), ("--trajectory", &args.trajectory)];
    check_outputs(&present(&inputs), &present(&outputs))?;
    if args.trajectory.is_none()
        && let Some(option) = args.path.given()
    {
        anyhow::bail!(
            "{option} is only read with --trajectory (the URDF needs no path): give --trajectory FILE, or leave {option} out"
        );
    }
    let CatalogInput { catalog, source } = load_catalog(args.catalog.as_deref())?;
    let configuration = Configuration::parse(&catalog, &args.configuration)
        .with_context(|| format!("--configuration {}: {source}", args.configuration))?;
    let text = modik_urdf::export_string(&catalog, &configuration)?;
    let mut urdf = AtomicFile::create(&args.urdf)?;
    urdf.write_all(text.as_bytes())
        .with_context(|| format!("cannot write {}", args.urdf.display()))?;
    let mut files = vec![urdf];
    let mut said = None;
    if let Some(file) = &args.trajectory {
        let PathInput {
            path,
            source: path_source,
        } = load_path(
            &args.path,
            NamedCurve::CurvedSinusoid,
            PointLimit {
                workers: 1,
                dof: configuration
                    .indices()
                    .iter()
                    .map(|&i| catalog.modules()[i].dof())
                    .sum(),
            },
        )?;
        let settings = EvaluationSettings::for_catalog(&catalog);
        let evaluator = Evaluator::new(&catalog, &path, &settings)?;
        let followed = evaluator
            .follow(&configuration, Some(Method::Track))
            .with_context(|| format!("tracking {path_source} with {}", args.configuration))?;
        let run = &followed.run;
        // Streamed to the file: the rows are not also held in memory.
        let mut writer = csv::Writer::from_writer(AtomicFile::create(file)?);
        let mut header = vec!["sample".to_owned()];
        for joint in followed.robot.chain().joints() {
            header.push(format!("{}_{}", joint.name, joint.kind.unit()));
        }
        writer.write_record(&header)?;
        for k in 0..run.trajectory.sample_count() {
            let mut row = vec![k.to_string()];
            row.extend(run.trajectory.sample(k).iter().map(|v| format!("{v:?}")));
            writer.write_record(&row)?;
        }
        files.push(
            writer
                .into_inner()
                .map_err(|e| anyhow::anyhow!("cannot write {}: {}", file.display(), e.error()))?,
        );
        let samples = run.trajectory.sample_count();
        let tolerance_m = settings.reach_tol_m;
        let off = &run.error.per_sample_m;
        let off_path = match off.iter().position(|&e| e > tolerance_m) {
            Some(first) => format!(
                "; {} of the {samples} samples are off the path (beyond the {tolerance_m:e} m tolerance), the first at sample {first}",
                off.iter().filter(|&&e| e > tolerance_m).count()
            ),
            None => String::new(),
        };
        said = Some(format!(
            "tracked {path_source} with {}: max error {:.3e} m, {samples} samples in {}{off_path}",
            args.configuration,
            run.error.max_m,
            file.display()
        ));
    }
    commit_all(files)?;
    if let Some(said) = said {
        eprintln!("{said}");
    }
    Ok(())
}

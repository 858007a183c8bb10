//! `modik export`: a configuration as URDF, and its joint trajectory.

use anyhow::{Context as _, Result};
use modik_modular::Configuration;
use modik_search::{EvaluationSettings, Evaluator, Method};

use crate::atomic::{AtomicFile, check_outputs, present, write_atomically};
use crate::cli::{CurveName, ExportArgs};
use crate::input::{CatalogInput, PathInput, PointLimit, load_catalog, load_path};

/// Runs `modik export`.
///
/// # Errors
/// Bad input files or options, an unknown configuration, and tracking
/// failures, each as one line.
pub fn run(args: &ExportArgs) -> Result<()> {
    let inputs = [("catalog", &args.catalog), ("--path", &args.path.path)];
    let urdf = Some(args.urdf.clone());
    let outputs = [("--urdf", &urdf), ("--trajectory", &args.trajectory)];
    check_outputs(&present(&inputs), &present(&outputs))?;
    let CatalogInput { catalog, source } = load_catalog(args.catalog.as_deref())?;
    let configuration = Configuration::parse(&catalog, &args.configuration)
        .with_context(|| format!("--configuration {}: {source}", args.configuration))?;
    let text = modik_urdf::export_string(&catalog, &configuration)?;
    if let Some(file) = &args.trajectory {
        let PathInput {
            path,
            source: path_source,
        } = load_path(
            &args.path,
            CurveName::CurvedSinusoid,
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
        writer
            .into_inner()
            .map_err(|e| anyhow::anyhow!("cannot write {}: {}", file.display(), e.error()))?
            .commit()?;
        eprintln!(
            "tracked {path_source} with {}: max error {:.3e} m, {} samples in {}",
            args.configuration,
            run.error.max_m,
            run.trajectory.sample_count(),
            file.display()
        );
    }
    write_atomically(&args.urdf, text.as_bytes())
}

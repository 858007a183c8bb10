//! `modik view`: a configuration or an arm following its path, as one
//! self-contained HTML page (the modik-view crate writes it).

use anyhow::{Context as _, Result};
use modik_geometry::UnknownName;
use modik_mapping::{LimitPolicy, MappingSettings, NamedCurve, Task, track, track_free};
use modik_modular::{Configuration, JointStart};
use modik_path::nalgebra::Point3;

use modik_search::{EvaluationSettings, Evaluator, FOLLOW_TOL_M, Ranking, RankingInputs};
use modik_view::{PanelRow, Run, Sources, configuration_page, page};

use crate::atomic::{check_outputs, present, write_atomically};
use crate::cli::ViewArgs;
use crate::input::{
    ArmChoice, ArmStart, CatalogInput, PathInput, PointLimit, load_arm, load_catalog, load_path,
    parse_values,
};

/// Runs `modik view`.
///
/// # Errors
/// Bad input files or options, an unknown configuration, and evaluation or
/// tracking failures, each as one line naming the file or option.
pub fn run(args: &ViewArgs) -> Result<()> {
    let what = if args.configuration.is_some() {
        "catalog"
    } else {
        "arm"
    };
    let inputs = [(what, &args.file), ("--path", &args.path.path)];
    let out = Some(args.out.clone());
    check_outputs(&present(&inputs), &present(&[("--out", &out)]))?;
    let (html, what) = match &args.configuration {
        Some(label) => configuration(args, label)?,
        None => arm(args)?,
    };
    write_atomically(&args.out, html.as_bytes())?;
    eprintln!("{what}: {} bytes in {}", html.len(), args.out.display());
    Ok(())
}

/// The page of `label` of the catalog, and what it shows.
fn configuration(args: &ViewArgs, label: &str) -> Result<(String, String)> {
    let CatalogInput { catalog, source } = load_catalog(args.file.as_deref())?;
    let configuration = Configuration::parse(&catalog, label)
        .with_context(|| format!("--configuration {label}: {source}"))?;
    let PathInput {
        path,
        source: path_source,
    } = load_path(
        &args.path,
        NamedCurve::CurvedSinusoid,
        PointLimit {
            workers: 1,
            dof: catalog.modules().iter().map(|m| m.dof()).sum(),
        },
    )?;
    let start = match args.start.as_deref() {
        None => JointStart::Free,
        Some(text) => match text.parse() {
            Ok(named) => named,
            Err(UnknownName { expected, .. }) => {
                JointStart::Values(parse_values(text, &expected.join(", "))?)
            }
        },
    };
    let settings = EvaluationSettings {
        method: args.method,
        placement: args.placement,
        start,
        ..EvaluationSettings::for_catalog(&catalog)
    };
    let evaluator = Evaluator::new(&catalog, &path, &settings)
        .with_context(|| format!("{source} on {path_source}"))?;
    let sources = Sources {
        catalog: &source,
        path: &path_source,
    };
    let html = configuration_page(&evaluator, &configuration, sources)
        .with_context(|| format!("{label} of {source} on {path_source}"))?;
    Ok((html, format!("{label} of {source} on {path_source}")))
}

/// The page of the arm tracking the path as `modik track` tracks it
/// (Newton's method to 1e-9 m per sample, joint limits enforced), and what
/// it shows.
fn arm(args: &ViewArgs) -> Result<(String, String)> {
    let choice = ArmChoice {
        base: args.base.as_deref(),
        tip: args.tip.as_deref(),
        assembly: args.assembly.as_deref(),
    };
    let arm = load_arm(args.file.as_deref(), choice)?;
    let start = arm.start(args.start.as_deref())?;
    let (chain, arm_source) = (&arm.chain, &arm.source);
    let PathInput {
        path,
        source: path_source,
    } = load_path(
        &args.path,
        NamedCurve::ArmSinusoid,
        PointLimit {
            workers: 1,
            dof: chain.dof(),
        },
    )?;
    let settings = MappingSettings::reference().with_limits(LimitPolicy::Enforce);
    let task = Task::from_path(&path);
    let context = || format!("tracking {path_source} with {arm_source}");
    let trajectory = match start {
        ArmStart::Values(q) => track(chain, &task, &q, &settings),
        ArmStart::Free => {
            track_free(chain, &task, &settings, FOLLOW_TOL_M).map(|run| run.trajectory)
        }
    }
    .with_context(context)?;
    let summary = trajectory.summary();
    let targets: Vec<Point3<f64>> = task.targets().iter().map(|t| t.position_m).collect();
    let joint_values: Vec<f64> = trajectory.joint_rows().flatten().copied().collect();
    let errors: Vec<f64> = trajectory
        .steps()
        .iter()
        .map(|s| s.position_error_m)
        .collect();
    let number = |v: f64| format!("{v:.3e}");
    let panel = vec![
        PanelRow::new("arm", arm_source),
        PanelRow::new("path", &path_source),
        PanelRow::new("joints", chain.dof().to_string()),
        PanelRow::heading("tracked as modik track tracks it"),
        PanelRow::new("mode", "newton, limits enforced"),
        PanelRow::new("samples", summary.samples.to_string()),
        PanelRow::new("mean error", format!("{} m", number(summary.error.mean_m))),
        PanelRow::new("max error", format!("{} m", number(summary.error.max_m))),
        PanelRow::new("max joint jump", number(summary.max_joint_jump)),
        PanelRow::new(
            "flagged samples",
            trajectory
                .steps()
                .iter()
                .filter(|s| s.is_flagged())
                .count()
                .to_string(),
        ),
        PanelRow::new(
            "smallest σ",
            summary.min_sigma.map_or_else(|| "-".to_owned(), number),
        ),
    ];
    let run = Run {
        chain,
        waypoints: &[],
        targets: &targets,
        joint_values: &joint_values,
        achieved: trajectory.achieved_m(),
        errors_m: &errors,
        tolerance_m: settings.newton.position_tol_m,
        times: path.times(),
    };
    let title = format!("{arm_source} on {path_source}");
    let html = page(&title, &panel, &run).with_context(context)?;
    Ok((html, title))
}

/// `rank --view FILE`: the page of the ranking's best configuration,
/// evaluated with the ranking's own settings.
///
/// # Errors
/// When the ranking is empty, or the page cannot be built.
pub fn best_page(ranking: &Ranking, inputs: &RankingInputs<'_>) -> Result<String> {
    let best = ranking
        .results
        .first()
        .context("--view: the ranking has no configuration to draw")?;
    let evaluator = Evaluator::new(inputs.catalog, inputs.path, &inputs.settings.evaluation)?;
    let sources = Sources {
        catalog: inputs.catalog_source,
        path: inputs.path_source,
    };
    configuration_page(&evaluator, &best.evaluation.configuration, sources)
        .with_context(|| format!("--view: {}", best.evaluation.label))
}

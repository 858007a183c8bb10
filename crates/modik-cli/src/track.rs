//! `modik track`: an arm's joint trajectory along a path, with diagnostics.

use anyhow::{Context as _, Result};
use modik_geometry::JointKind;
use modik_mapping::{Chain, MappingSettings, PAPER_ARM_Q_START, Task, Trajectory, track};
use modik_modular::{Catalog, Configuration, LabelStyle};
use modik_path::Path;
use modik_search::{ArmMapping, EvaluationSettings, Evaluator, Method, map_onto_arm};

use crate::atomic::{check_outputs, present, write_atomically};
use crate::cli::{CurveName, ModeName, TrackArgs};
use crate::input::{ArmInput, CatalogInput, PathInput, load_arm, load_catalog, load_path};
use crate::output::write_stdout;

/// Runs `modik track`.
///
/// # Errors
/// Bad input files or options, and tracking failures (with the sample),
/// each as one line.
pub fn run(args: &TrackArgs) -> Result<()> {
    let inputs = [
        ("arm", &args.arm),
        ("--path", &args.path.path),
        ("--catalog", &args.catalog),
    ];
    check_outputs(&present(&inputs), &present(&[("--out", &args.out)]))?;
    let ArmInput { chain, built_in } = load_arm(args.arm.as_deref())?;
    let arm_source = args
        .arm
        .as_ref()
        .map_or_else(|| "built-in arm".to_owned(), |f| f.display().to_string());
    let PathInput {
        path,
        source: path_source,
    } = load_path(&args.path, CurveName::ArmSinusoid)?;
    let start = match &args.start {
        Some(values) => values.clone(),
        None if built_in => PAPER_ARM_Q_START.to_vec(),
        None => vec![0.0; chain.dof()],
    };
    let Tracked { trajectory, task } = match &args.increments_from {
        Some(label) => {
            let CatalogInput {
                catalog,
                source: catalog_source,
            } = load_catalog(args.catalog.as_deref())?;
            pipeline(&catalog, label, &path, &chain, start).with_context(|| {
                format!("mapping {label} of {catalog_source} on {path_source} onto {arm_source}")
            })?
        }
        None => {
            let settings = match args.mode.unwrap_or(ModeName::Newton) {
                ModeName::Newton => MappingSettings::reference(),
                ModeName::ClosedLoop => MappingSettings::reference_closed_loop(),
                ModeName::OpenLoop => MappingSettings::reference_open_loop(),
            };
            let task = Task::from_path(&path);
            let trajectory = track(&chain, &task, &start, &settings)
                .with_context(|| format!("tracking {path_source} with {arm_source}"))?;
            Tracked { trajectory, task }
        }
    };
    let bytes = csv_bytes(&chain, &task, path.times(), &trajectory)?;
    match &args.out {
        Some(file) => write_atomically(file, &bytes)?,
        None => write_stdout(&bytes)?,
    }
    let summary = trajectory.summary();
    let against = match &args.increments_from {
        Some(label) => format!(" (against {label}'s tool path moved to the arm's start)"),
        None => String::new(),
    };
    eprintln!(
        "tracked {} samples of {path_source} with {arm_source}: mean error {:.3e} m, max {:.3e} m{against}, {} flagged",
        summary.samples,
        summary.error.mean_m,
        summary.error.max_m,
        trajectory.steps().iter().filter(|s| s.is_flagged()).count()
    );
    Ok(())
}

/// An arm's joint trajectory and the task it tracked.
struct Tracked {
    trajectory: Trajectory,
    task: Task,
}

/// The paper's pipeline: `label` of `catalog` follows `path` by the
/// simple-IK step (the path point as its tool, Table 4's placement), and its
/// motion is mapped onto `arm` from `start`.
fn pipeline(
    catalog: &Catalog,
    label: &str,
    path: &Path,
    arm: &Chain,
    start: Vec<f64>,
) -> Result<Tracked> {
    let configuration = Configuration::parse(catalog, label)?;
    let settings = EvaluationSettings {
        label_style: LabelStyle::Compact,
        ..EvaluationSettings::simple_robot()
    };
    let evaluator = Evaluator::new(catalog, path, &settings)?;
    let followed = evaluator.follow(&configuration, Some(Method::SimpleIk))?;
    let run = map_onto_arm(&followed, arm, &ArmMapping::paper(start))?;
    Ok(Tracked {
        trajectory: run.trajectory,
        task: run.task,
    })
}

/// One row per sample: the diagnostics (from `sample` on), the sample's
/// time, target and reached position, and the joint values.
fn csv_bytes(
    chain: &Chain,
    task: &Task,
    times: Option<&[f64]>,
    trajectory: &Trajectory,
) -> Result<Vec<u8>> {
    let steps = trajectory.steps();
    let Some(first) = steps.first() else {
        return Ok(Vec::new());
    };
    let mut header = diagnostics_header(first)?;
    for name in ["t", "target_x_m", "target_y_m", "target_z_m"] {
        header.push(name.to_owned());
    }
    for name in ["achieved_x_m", "achieved_y_m", "achieved_z_m"] {
        header.push(name.to_owned());
    }
    for joint in chain.joints() {
        let unit = match joint.kind {
            JointKind::Revolute => "rad",
            JointKind::Prismatic => "m",
        };
        header.push(format!("{}_{unit}", joint.name));
    }
    let mut writer = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    writer.write_record(&header)?;
    for (k, step) in steps.iter().enumerate() {
        let target = task.targets()[k].position_m;
        let achieved = trajectory.achieved_m()[k];
        let t = times.map(|t| t[k]);
        writer.serialize((
            step,
            t,
            [target.x, target.y, target.z],
            [achieved.x, achieved.y, achieved.z],
            trajectory.joints(k),
        ))?;
    }
    writer
        .into_inner()
        .map_err(|error| anyhow::anyhow!("cannot write the trajectory: {}", error.error()))
}

/// The column names of the mapping crate's per-sample diagnostics, as csv
/// derives them from the struct (so new fields appear without change here).
fn diagnostics_header(sample: &modik_mapping::StepDiagnostics) -> Result<Vec<String>> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    writer.serialize(sample)?;
    let bytes = writer
        .into_inner()
        .map_err(|error| anyhow::anyhow!("cannot write the trajectory: {}", error.error()))?;
    let mut reader = csv::Reader::from_reader(bytes.as_slice());
    Ok(reader.headers()?.iter().map(str::to_owned).collect())
}

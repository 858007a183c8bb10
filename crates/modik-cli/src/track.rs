//! `modik track`: an arm's joint trajectory along a path, with diagnostics.

use std::io;
use std::ops::ControlFlow;

use anyhow::{Context as _, Result};
use modik_mapping::{
    Chain, FreeRun, MappingSettings, NamedCurve, Task, TrackedSample, TrackingMode, Trajectory,
    track_each, track_free,
};
use modik_path::nalgebra::Point3;
use modik_search::{ArmMapping, FOLLOW_TOL_M, map_configuration};

use crate::atomic::{check_outputs, present, write_atomically};
use crate::cli::TrackArgs;
use crate::input::{
    ArmChoice, ArmInput, ArmStart, CatalogInput, PathInput, PointLimit, load_arm, load_catalog,
    load_path,
};
use crate::output::Sink;
use crate::progress::Progress;

/// Runs `modik track`.
///
/// # Errors
/// Bad input files or options, and tracking failures (with the sample),
/// each as one line. A failure at a sample comes after the samples before
/// it were written.
pub fn run(args: &TrackArgs) -> Result<()> {
    let inputs = [
        ("arm", &args.arm),
        ("--path", &args.path.path),
        ("--catalog", &args.catalog),
    ];
    let outputs = [("--out", &args.out), ("--plot", &args.plot)];
    check_outputs(&present(&inputs), &present(&outputs))?;
    let choice = ArmChoice {
        base: args.base.as_deref(),
        tip: args.tip.as_deref(),
        assembly: args.assembly.as_deref(),
    };
    let arm = load_arm(args.arm.as_deref(), choice)?;
    let start = arm.start(args.start.as_deref())?;
    let ArmInput {
        chain,
        source: arm_source,
        ..
    } = arm;
    let PathInput {
        path,
        source: path_source,
    } = load_path(
        &args.path,
        NamedCurve::ArmSinusoid,
        // The samples are streamed out, unless the plot keeps them.
        PointLimit {
            workers: usize::from(args.plot.is_some()),
            dof: chain.dof(),
        },
    )?;
    let limits = args.limits;
    let mut rows = Rows::new(
        &chain,
        Sink::open(args.out.as_deref())?,
        args.plot.is_some(),
        args.increments_from.is_some(),
    );
    let mut progress = Progress::new(path.point_count() as u64, "tracking", args.quiet);
    let (against, outcome) = match &args.increments_from {
        Some(label) => {
            let CatalogInput {
                catalog,
                source: catalog_source,
            } = load_catalog(args.catalog.as_deref())?;
            let ArmStart::Values(start) = start else {
                anyhow::bail!(
                    "--start free does not apply with --increments-from (the configuration's tool path is moved to the arm's start): give the start's joint values, or leave --start out"
                );
            };
            let mapping = ArmMapping {
                limits,
                ..ArmMapping::paper(start)
            };
            let run =
                map_configuration(&catalog, label, &path, &chain, &mapping).with_context(|| {
                    format!(
                        "mapping {label} of {catalog_source} on {path_source} onto {arm_source}"
                    )
                })?;
            rows.write_all(
                &run.task,
                path.times(),
                &run.trajectory,
                Some(&run.configuration_error_m),
            )?;
            let own = &rows.configuration;
            let against = format!(
                " (against {label}'s tool path moved to the arm's start; {label} itself follows {path_source} to mean {:.3e} m, max {:.3e} m)",
                own.mean_error_m(),
                own.max_error_m
            );
            (against, Ok(()))
        }
        None => {
            let settings =
                MappingSettings::reference_for(args.mode.unwrap_or(TrackingMode::Newton))
                    .with_limits(limits)
                    .with_solver(args.solver);
            let task = Task::from_path(&path);
            let context = format!("tracking {path_source} with {arm_source}");
            let (tracked, free) = match start {
                ArmStart::Values(q) => {
                    let mut written = Ok(());
                    let tracked = track_each(&chain, &task, &q, &settings, &mut |sample| {
                        progress.set(sample.diagnostics.sample as u64 + 1);
                        written = rows.write(&task, path.times(), sample);
                        if written.is_ok() {
                            ControlFlow::Continue(())
                        } else {
                            ControlFlow::Break(())
                        }
                    });
                    written?;
                    (tracked.map(|_| ()), String::new())
                }
                // The runs from each start are kept whole, and the one
                // that stands is written.
                ArmStart::Free => match track_free(&chain, &task, &settings, FOLLOW_TOL_M) {
                    Ok(run) => {
                        rows.write_all(&task, path.times(), &run.trajectory, None)?;
                        (Ok(()), free_start_note(&run))
                    }
                    Err(modik_mapping::Error::SampleFailed {
                        sample,
                        error,
                        completed,
                    }) => {
                        if let Some(completed) = &completed {
                            rows.write_all(&task, path.times(), completed, None)?;
                        }
                        let failed = modik_mapping::Error::SampleFailed {
                            sample,
                            error,
                            completed: None,
                        };
                        (
                            Err(failed),
                            format!(
                                " (free start: no start solution tried follows the path within {FOLLOW_TOL_M:e} m; the run from the middle of the ranges)"
                            ),
                        )
                    }
                    Err(error) => (Err(error), String::new()),
                },
            };
            let outcome = match tracked {
                Ok(()) => Ok(()),
                // The samples before a failed one are written below.
                Err(error @ modik_mapping::Error::SampleFailed { .. }) => {
                    Err(anyhow::Error::new(error).context(format!("{context}{free}")))
                }
                // A setup error: nothing was tracked, and nothing is written.
                Err(error) => return Err(anyhow::Error::new(error).context(context)),
            };
            (free, outcome)
        }
    };
    progress.finish();
    let summary = rows.summary;
    let samples = summary.samples;
    let plot = match (&args.plot, rows.collected.take()) {
        (Some(file), Some(collected)) => Some((file, collected)),
        _ => None,
    };
    let written_to = match &args.out {
        Some(file) => file.display().to_string(),
        None => "standard output".to_owned(),
    };
    // The completed samples are kept, also when a later one failed.
    rows.finish()?;
    if let Some((file, collected)) = plot {
        let title = format!("{path_source} with {arm_source}");
        let joints: Vec<(String, Vec<f64>)> = chain
            .joints()
            .iter()
            .enumerate()
            .map(|(i, joint)| {
                let values = collected.q.chunks(chain.dof()).map(|q| q[i]).collect();
                (joint.name.clone(), values)
            })
            .collect();
        let svg = crate::plots::track_svg(
            &title,
            &collected.targets,
            &collected.achieved,
            &collected.errors,
            &joints,
        )?;
        write_atomically(file, svg.as_bytes())?;
    }
    if let Err(error) = outcome {
        return Err(error.context(format!(
            "the {samples} samples before it are written to {written_to}"
        )));
    }
    eprintln!(
        "tracked {samples} samples of {path_source} with {arm_source}: mean error {:.3e} m, max {:.3e} m{against}, {} flagged",
        summary.mean_error_m(),
        summary.max_error_m,
        summary.flagged
    );
    Ok(())
}

/// What the summary line says of a free start's run.
fn free_start_note(run: &FreeRun) -> String {
    let q: Vec<String> = run.start.iter().map(|v| format!("{v:.6}")).collect();
    if run.follows {
        format!(
            " (free start: start {} of those tried follows the path, from q = [{}])",
            run.runs,
            q.join(", ")
        )
    } else {
        format!(
            " (free start: none of the {} starts tried follows the path within {FOLLOW_TOL_M:e} m; the run from the middle of the ranges)",
            run.runs
        )
    }
}

/// The CSV of `modik track`, written as the samples come: one row per
/// sample with the diagnostics (from `sample` on), the sample's time, target
/// and reached position, and the joint values.
struct Rows {
    writer: csv::Writer<Sink>,
    /// The names after the diagnostics' own, written before the first row.
    header: Option<Vec<String>>,
    summary: Summary,
    /// The configuration's own errors against the path, in a pipeline run
    /// ([`Rows::write_all`]).
    configuration: Summary,
    /// The samples kept for `--plot`.
    collected: Option<Collected>,
}

/// What `--plot` draws, kept as the rows are written.
#[derive(Debug, Default)]
struct Collected {
    targets: Vec<Point3<f64>>,
    achieved: Vec<Point3<f64>>,
    errors: Vec<f64>,
    /// Joint values, sample-major.
    q: Vec<f64>,
}

/// What the closing line reports, accumulated as the rows are written.
#[derive(Debug, Default, Clone, Copy)]
struct Summary {
    samples: usize,
    error_sum_m: f64,
    max_error_m: f64,
    flagged: usize,
}

impl Summary {
    /// Counts one sample of error `error_m`.
    fn add(&mut self, error_m: f64, flagged: bool) {
        self.samples += 1;
        self.error_sum_m += error_m;
        self.max_error_m = self.max_error_m.max(error_m);
        self.flagged += usize::from(flagged);
    }

    fn mean_error_m(&self) -> f64 {
        if self.samples == 0 {
            0.0
        } else {
            self.error_sum_m / self.samples as f64
        }
    }
}

impl Rows {
    /// Rows of `chain`'s samples; with `mapped`, each also carries the
    /// error of the configuration the arm's motion comes from
    /// (`configuration_error_m`).
    fn new(chain: &Chain, sink: Sink, collect: bool, mapped: bool) -> Self {
        let mut header: Vec<String> = [
            "t",
            "target_x_m",
            "target_y_m",
            "target_z_m",
            "achieved_x_m",
            "achieved_y_m",
            "achieved_z_m",
        ]
        .map(str::to_owned)
        .to_vec();
        for joint in chain.joints() {
            header.push(format!("{}_{}", joint.name, joint.kind.unit()));
        }
        if mapped {
            header.push("configuration_error_m".to_owned());
        }
        Self {
            writer: csv::WriterBuilder::new()
                .has_headers(false)
                .from_writer(sink),
            header: Some(header),
            summary: Summary::default(),
            configuration: Summary::default(),
            collected: collect.then(Collected::default),
        }
    }

    /// Writes one sample of `task` (with the path's `times`, if any).
    fn write(
        &mut self,
        task: &Task,
        times: Option<&[f64]>,
        sample: TrackedSample<'_>,
    ) -> Result<()> {
        self.write_row(task, times, sample, None)
    }

    /// Writes every sample of `trajectory`, which tracked `task`; with
    /// `configuration_error_m` (a pipeline run), each with the
    /// configuration's own error against the path there.
    fn write_all(
        &mut self,
        task: &Task,
        times: Option<&[f64]>,
        trajectory: &Trajectory,
        configuration_error_m: Option<&[f64]>,
    ) -> Result<()> {
        for (k, step) in trajectory.steps().iter().enumerate() {
            let sample = TrackedSample {
                q: trajectory.joints(k),
                achieved_m: trajectory.achieved_m()[k],
                diagnostics: *step,
            };
            let own = configuration_error_m.and_then(|errors| errors.get(k).copied());
            if let Some(error_m) = own {
                self.configuration.add(error_m, false);
            }
            self.write_row(task, times, sample, own)?;
        }
        Ok(())
    }

    fn write_row(
        &mut self,
        task: &Task,
        times: Option<&[f64]>,
        sample: TrackedSample<'_>,
        configuration_error_m: Option<f64>,
    ) -> Result<()> {
        let step = sample.diagnostics;
        let k = step.sample;
        if let Some(tail) = self.header.take() {
            let mut header = diagnostics_header(&step)?;
            header.extend(tail);
            self.writer
                .write_record(&header)
                .map_err(|e| self.error(e))?;
        }
        let target = task.targets()[k].position_m;
        let achieved = sample.achieved_m;
        let row = (
            step,
            times.map(|t| t[k]),
            [target.x, target.y, target.z],
            [achieved.x, achieved.y, achieved.z],
            sample.q,
        );
        match configuration_error_m {
            Some(error_m) => self.writer.serialize((row, error_m)),
            None => self.writer.serialize(row),
        }
        .map_err(|e| self.error(e))?;
        if let Some(collected) = &mut self.collected {
            collected.targets.push(target);
            collected.achieved.push(achieved);
            collected.errors.push(step.position_error_m);
            collected.q.extend_from_slice(sample.q);
        }
        self.summary.add(step.position_error_m, step.is_flagged());
        Ok(())
    }

    /// Flushes the rows and ends the output.
    fn finish(mut self) -> Result<()> {
        if let Err(error) = self.writer.flush() {
            return Err(self.writer.get_ref().error(error));
        }
        match self.writer.into_inner() {
            Ok(sink) => sink.finish(),
            Err(error) => Err(error.into_inner().get_ref().error(io::Error::other(
                "the trajectory's last rows could not be flushed",
            ))),
        }
    }

    fn error(&self, error: csv::Error) -> anyhow::Error {
        match error.into_kind() {
            csv::ErrorKind::Io(error) => self.writer.get_ref().error(error),
            other => anyhow::anyhow!("cannot write the trajectory: {other:?}"),
        }
    }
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

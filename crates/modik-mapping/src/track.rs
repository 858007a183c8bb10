//! The pipeline: a task (a path, or the simple robot's increments) to an arm
//! joint trajectory, with per-sample diagnostics ([`Trajectory`]).

use crate::error::{Error, Result};
use crate::settings::{LimitPolicy, MappingSettings};
use crate::solve::{Engine, SampleSteps, angle_error_rad};
use crate::task::Task;
use crate::trajectory::{StepDiagnostics, Trajectory};
use modik_geometry::Chain;
use nalgebra::Point3;
use std::ops::ControlFlow;

/// Maps a task onto a chain: starting from `q_start`, each sample is reached
/// by the configured mode (open loop, closed loop or Newton; see
/// [`TrackingMode`](crate::TrackingMode)), warm-started from the previous
/// sample. Every sample is recorded with its [`StepDiagnostics`]; joint-limit
/// violations and rank-deficient damped steps are flagged, with
/// [`LimitPolicy::Reject`] a violation stops the run, and with
/// [`LimitPolicy::Enforce`] the joints are held within their limits.
///
/// [`track_each`] is the same without keeping the samples.
///
/// Paper: Eqs. (29)–(36), read as SPEC §6 states.
///
/// # Errors
/// Setup errors as [`solve`](crate::solve) ([`Error::DofMismatch`],
/// [`Error::NonFiniteJoint`], [`Error::InvalidSetting`],
/// [`Error::SolverUnsupported`], …, and [`Error::JointLimit`] for a start
/// outside the limits under [`LimitPolicy::Enforce`]) directly, and any
/// failure at a sample — [`Error::Unreachable`], [`Error::RankDeficient`],
/// [`Error::NotConverged`] (with the best iterate), [`Error::JointLimit`],
/// target errors — wrapped in [`Error::SampleFailed`] with the sample index
/// and the trajectory of the samples before it.
pub fn track(
    chain: &Chain,
    task: &Task,
    q_start: &[f64],
    settings: &MappingSettings,
) -> Result<Trajectory> {
    let mut trajectory = Trajectory::with_capacity(chain.dof(), task.len());
    let outcome = track_each(chain, task, q_start, settings, &mut |sample| {
        trajectory.push(sample.q, sample.achieved_m, sample.diagnostics);
        ControlFlow::Continue(())
    });
    match outcome {
        Ok(_) => Ok(trajectory),
        Err(Error::SampleFailed { sample, error, .. }) => Err(Error::SampleFailed {
            sample,
            error,
            completed: Some(Box::new(trajectory)),
        }),
        Err(error) => Err(error),
    }
}

/// One sample of [`track_each`], as soon as it is reached.
#[derive(Debug, Clone, Copy)]
pub struct TrackedSample<'a> {
    /// The joint values `q_k` (rad or m).
    pub q: &'a [f64],
    /// The tool position they reach, m.
    pub achieved_m: Point3<f64>,
    /// The sample's diagnostics.
    pub diagnostics: StepDiagnostics,
}

/// [`track`] without keeping the samples: each is handed to `on_sample` as
/// soon as it is reached, so that a long task streams to a file in constant
/// memory. `on_sample` may stop the run early with
/// [`ControlFlow::Break`] (say, when its output failed).
///
/// Returns the number of samples handed over: the task's length, or fewer
/// when `on_sample` stopped the run.
///
/// # Errors
/// As [`track`]; [`Error::SampleFailed`] carries no trajectory
/// (`completed` is `None`: `on_sample` has had every completed sample).
pub fn track_each(
    chain: &Chain,
    task: &Task,
    q_start: &[f64],
    settings: &MappingSettings,
    on_sample: &mut dyn FnMut(TrackedSample<'_>) -> ControlFlow<()>,
) -> Result<usize> {
    let mut engine = Engine::new(chain, settings, q_start)?;
    if settings.limits == LimitPolicy::Enforce {
        check_limits(chain, LimitPolicy::Reject, q_start)?;
    }
    let mut q = q_start.to_vec();
    let mut previous_q = q.clone();
    let targets = task.targets();
    for (k, target) in targets.iter().enumerate() {
        let previous = k.checked_sub(1).map(|i| &targets[i]);
        let outcome = engine
            .check_target(k, target)
            .and_then(|()| engine.advance(target, previous, &mut q))
            .and_then(|steps| check_limits(chain, settings.limits, &q).map(|()| steps));
        let steps = outcome.map_err(|error| {
            let held = engine.held_joint_names();
            let error = if held.is_empty() {
                error
            } else {
                Error::HeldAtLimits {
                    held,
                    error: Box::new(error),
                }
            };
            Error::SampleFailed {
                sample: k,
                error: Box::new(error),
                completed: None,
            }
        })?;
        let errors = (engine.position_error_m(target), angle_error_rad(target, &q));
        let held = engine.joints_held();
        let diagnostics = diagnostics(chain, k, &steps, &q, &previous_q, errors, held);
        let sample = TrackedSample {
            q: &q,
            achieved_m: engine.position_m(),
            diagnostics,
        };
        if on_sample(sample).is_break() {
            return Ok(k + 1);
        }
        previous_q.copy_from_slice(&q);
    }
    Ok(targets.len())
}

/// Under [`LimitPolicy::Reject`], [`Error::JointLimit`] for the first joint
/// of `q` outside its limits.
pub(crate) fn check_limits(chain: &Chain, policy: LimitPolicy, q: &[f64]) -> Result<()> {
    // Under `Enforce` every step was held within the limits.
    if policy != LimitPolicy::Reject {
        return Ok(());
    }
    for (joint, (j, &value)) in chain.joints().iter().zip(q).enumerate() {
        if let Some(l) = j.limits
            && !l.contains(value)
        {
            return Err(Error::JointLimit {
                joint,
                name: j.name.clone(),
                value,
                lower: l.lower,
                upper: l.upper,
            });
        }
    }
    Ok(())
}

fn diagnostics(
    chain: &Chain,
    sample: usize,
    steps: &SampleSteps,
    q: &[f64],
    previous_q: &[f64],
    (position_error_m, angle_sum_error_rad): (f64, f64),
    joints_held: usize,
) -> StepDiagnostics {
    let (max_jump_joint, max_joint_jump) = q
        .iter()
        .zip(previous_q)
        .map(|(a, b)| (a - b).abs())
        .enumerate()
        .fold(
            (0, 0.0),
            |best, (i, d)| if d > best.1 { (i, d) } else { best },
        );
    let violations = chain
        .joints()
        .iter()
        .zip(q)
        .filter_map(|(j, &v)| j.limits.map(|l| l.violation(v)))
        .filter(|&v| v > 0.0);
    let report = steps.last_step;
    StepDiagnostics {
        sample,
        iterations: steps.iterations,
        position_error_m,
        angle_sum_error_rad,
        rows: report.map_or(0, |r| r.rows),
        rank: report.and_then(|r| r.rank),
        sigma_max: report.and_then(|r| r.sigma_max),
        sigma_min: report.and_then(|r| r.sigma_min),
        condition_number: report.and_then(|r| r.condition_number()),
        rank_deficient: report.is_some_and(|r| r.is_rank_deficient()),
        damping_m: report.map_or(0.0, |r| r.damping_m),
        linear_residual: report.and_then(|r| r.linear_residual),
        max_joint_jump,
        max_jump_joint,
        limit_violations: violations.clone().count(),
        max_limit_violation: violations.fold(0.0, f64::max),
        joints_held,
    }
}

//! The paper's pipeline end to end: a configuration's simple-IK motion (its
//! tool increments and the rotary module's turns) mapped onto a physical
//! arm through the angle-sum rows of Eq. (28) and the null-space step.

use modik_geometry::Chain;
use modik_mapping::{
    LimitPolicy, MappingSettings, SecondaryObjective, StepSettings, Task, Trajectory, track,
};
use modik_modular::{Catalog, Configuration, ModuleKind};
use modik_path::Path;
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::evaluate::{EvaluationSettings, Evaluator, Followed, Method};

/// How a configuration's motion is mapped onto an arm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArmMapping {
    /// The arm's start joint values (its tool starts the task there).
    pub q_start: Vec<f64>,
    /// Damping λ of the one step per sample, m (and rad for the angle-sum
    /// rows).
    pub damping_m: f64,
    /// Gain of the null-space drift towards the start posture, per sample.
    pub posture_gain: f64,
    /// What the arm's joint limits do.
    pub limits: LimitPolicy,
}

impl ArmMapping {
    /// The paper's mapping read soundly (SPEC §6): one damped step per
    /// sample with error feedback (closed loop, λ = 1e-4 as the peer
    /// benchmarks), the angle sums of Eq. (28), and a null-space drift
    /// towards the start posture with gain 0.1; joint limits reported, not
    /// enforced (the paper's arm has none).
    pub fn paper(q_start: Vec<f64>) -> Self {
        Self {
            q_start,
            damping_m: 1e-4,
            posture_gain: 0.1,
            limits: LimitPolicy::Report,
        }
    }

    /// The mapping settings: closed loop, damped, posture in the null space.
    fn config(&self) -> MappingSettings {
        MappingSettings::reference_closed_loop()
            .with_step(StepSettings::damped(self.damping_m))
            .with_secondary(SecondaryObjective::Posture {
                reference: self.q_start.clone(),
                gain: self.posture_gain,
            })
            .with_limits(self.limits)
    }
}

/// The arm's revolute joints about their local z and local y axes: the
/// joints whose sums take the simple robot's `θ_z` and `θ_x` (Paper: Eq. (28),
/// `A = δ2 + δ3 + δ5`, `B = δ1 + δ4 + δ6` for the SPEC §6 arm).
fn angle_sum_joints(arm: &Chain) -> Result<(Vec<usize>, Vec<usize>)> {
    let about = |axis: Vector3<f64>| -> Vec<usize> {
        arm.joints()
            .iter()
            .enumerate()
            .filter(|(_, j)| j.kind.rotates() && j.axis.into_inner().cross(&axis).norm() == 0.0)
            .map(|(i, _)| i)
            .collect()
    };
    let (z, y) = (about(Vector3::z()), about(Vector3::y()));
    match (z.is_empty(), y.is_empty()) {
        (false, false) => Ok((z, y)),
        _ => Err(Error::NoAngleSumJoints {
            axis: if z.is_empty() { "z" } else { "y" },
        }),
    }
}

/// The arm's task from a configuration followed by the simple-IK step:
/// positions from the arm's tool at its start by the configuration's tool
/// increments `p̂_{k+1} − p̂_k`, and two angle sums from their start values
/// by the rotary module's turns, `Σ_{z joints} q = A_0 + (θ_z(k) − θ_z(0))`
/// and `Σ_{y joints} q = B_0 + (θ_x(k) − θ_x(0))`. Paper: Eqs. (23)–(28).
///
/// # Errors
/// [`Error::NoRotaryModule`] when the configuration has no rotary module
/// (no turns to map), [`Error::NoAngleSumJoints`] when the arm has no
/// revolute joint about its local z or y, and [`Error::Mapping`] for a task
/// the mapping crate rejects (a start of the wrong length).
pub fn arm_task(followed: &Followed, arm: &Chain, mapping: &ArmMapping) -> Result<Task> {
    let robot = &followed.robot;
    let rotary = robot
        .modules()
        .iter()
        .position(|m| m.kind() == ModuleKind::RotaryZx)
        .ok_or(Error::NoRotaryModule)?;
    let (z_joint, x_joint) = {
        let joints = robot.joints_of(rotary);
        (joints.start, joints.start + 1)
    };
    let (z_sum, y_sum) = angle_sum_joints(arm)?;
    if mapping.q_start.len() != arm.dof() {
        return Err(Error::Mapping(Box::new(
            modik_mapping::Error::DofMismatch {
                expected: arm.dof(),
                found: mapping.q_start.len(),
            },
        )));
    }
    let run = &followed.run;
    let increments: Vec<Vector3<f64>> = run.generated.windows(2).map(|w| w[1] - w[0]).collect();
    let turns = |joint: usize| -> Vec<f64> {
        let t = &run.trajectory;
        (1..t.sample_count())
            .map(|k| t.sample(k)[joint] - t.sample(k - 1)[joint])
            .collect()
    };
    let start = Point3::from(arm.forward_kinematics(&mapping.q_start).translation.vector);
    let sum = |joints: &[usize]| joints.iter().map(|&j| mapping.q_start[j]).sum::<f64>();
    let wrap = |error| Error::Mapping(Box::new(error));
    Task::from_increments(start, &increments)
        .and_then(|task| task.with_angle_sum_increments(&z_sum, sum(&z_sum), &turns(z_joint)))
        .and_then(|task| task.with_angle_sum_increments(&y_sum, sum(&y_sum), &turns(x_joint)))
        .map_err(wrap)
}

/// A configuration's motion mapped onto an arm: the arm's task and its
/// trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmRun {
    /// The task built from the configuration's motion ([`arm_task`]).
    pub task: Task,
    /// The arm's joint trajectory with its per-sample diagnostics.
    pub trajectory: Trajectory,
    /// The configuration's own error against its path at each sample, m:
    /// how far the motion the arm copies is from the path (the arm's
    /// errors in [`ArmRun::trajectory`] are against the configuration's
    /// tool path, moved to the arm's start).
    pub configuration_error_m: Vec<f64>,
}

/// The configuration's motion mapped onto `arm` ([`arm_task`]), tracked by
/// the minimum-norm step plus the null-space posture term, closed loop
/// (SPEC §6).
///
/// # Errors
/// Those of [`arm_task`], and [`Error::Mapping`] for a tracking failure.
pub fn map_onto_arm(followed: &Followed, arm: &Chain, mapping: &ArmMapping) -> Result<ArmRun> {
    let task = arm_task(followed, arm, mapping)?;
    let trajectory = track(arm, &task, &mapping.q_start, &mapping.config())
        .map_err(|error| Error::Mapping(Box::new(error)))?;
    Ok(ArmRun {
        task,
        trajectory,
        configuration_error_m: followed.run.error.per_sample_m.clone(),
    })
}

/// The paper's pipeline from a label (`modik track --increments-from`,
/// Python's `track(..., increments_from=...)`): `label` of `catalog`
/// follows `path` by the simple-IK step with the path point as its tool
/// (Table 4's settings, [`EvaluationSettings::simple_robot`]), and its
/// motion is mapped onto `arm` ([`map_onto_arm`]).
///
/// # Errors
/// [`Error::Configuration`] for a label the catalog does not spell, those of
/// [`Evaluator::new`] and [`Evaluator::follow`] (a configuration the
/// simple-IK step does not apply to), and those of [`map_onto_arm`].
pub fn map_configuration(
    catalog: &Catalog,
    label: &str,
    path: &Path,
    arm: &Chain,
    mapping: &ArmMapping,
) -> Result<ArmRun> {
    let configuration =
        Configuration::parse(catalog, label).map_err(|error| Error::Configuration {
            label: label.to_owned(),
            error: Box::new(error),
        })?;
    let evaluator = Evaluator::new(catalog, path, &EvaluationSettings::simple_robot())?;
    let followed = evaluator.follow(&configuration, Some(Method::SimpleIk))?;
    map_onto_arm(&followed, arm, mapping)
}

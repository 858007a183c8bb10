//! What running a configuration along a path produces: joint trajectories,
//! per-step errors and the generated path.

use modik_path::ErrorStats;
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::robot::ModularRobot;

/// The joint values a run starts from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum JointStart {
    /// Every joint at the lower end of its range (0 for an unlimited joint).
    /// For the paper's pools this is the all-zero home of Eq. (50).
    Lower,
    /// Every joint at the middle of its range (0 for an unlimited joint).
    Middle,
    /// Explicit values, one per chain joint (m or rad).
    Values(Vec<f64>),
}

impl JointStart {
    /// The start values for `robot`.
    ///
    /// # Errors
    /// [`Error::StartLength`] for explicit values of the wrong length and
    /// [`Error::StartOutOfRange`] for a value outside its joint's range or
    /// not finite.
    pub fn resolve(&self, robot: &ModularRobot) -> Result<Vec<f64>> {
        let joints = robot.chain().joints();
        let limits = |i: usize| joints[i].limits;
        match self {
            JointStart::Lower => Ok((0..joints.len())
                .map(|i| limits(i).map_or(0.0, |l| l.lower))
                .collect()),
            JointStart::Middle => Ok((0..joints.len())
                .map(|i| limits(i).map_or(0.0, |l| 0.5 * (l.lower + l.upper)))
                .collect()),
            JointStart::Values(values) => {
                if values.len() != joints.len() {
                    return Err(Error::StartLength {
                        dof: joints.len(),
                        found: values.len(),
                    });
                }
                for (joint, (&value, j)) in values.iter().zip(joints).enumerate() {
                    let (lower, upper) = j
                        .limits
                        .map_or((f64::NEG_INFINITY, f64::INFINITY), |l| (l.lower, l.upper));
                    if !(value.is_finite() && (lower..=upper).contains(&value)) {
                        return Err(Error::StartOutOfRange {
                            joint,
                            name: j.name.clone(),
                            value,
                            lower,
                            upper,
                        });
                    }
                }
                Ok(values.clone())
            }
        }
    }
}

/// Joint values per sample: `sample(k)[j]` is joint j at sample k (m or
/// rad), accumulated from the start values by the run's increments.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointTrajectory {
    joint_count: usize,
    values: Vec<f64>,
}

impl JointTrajectory {
    pub(crate) fn with_capacity(joint_count: usize, samples: usize) -> Self {
        Self {
            joint_count,
            values: Vec::with_capacity(joint_count * samples),
        }
    }

    pub(crate) fn push(&mut self, sample: &[f64]) {
        debug_assert_eq!(sample.len(), self.joint_count);
        self.values.extend_from_slice(sample);
    }

    /// Number of joints.
    pub fn joint_count(&self) -> usize {
        self.joint_count
    }

    /// Number of samples.
    pub fn sample_count(&self) -> usize {
        self.values.len().checked_div(self.joint_count).unwrap_or(0)
    }

    /// The joint values at sample `k`.
    ///
    /// # Panics
    /// If `k ≥ sample_count()`.
    #[track_caller]
    pub fn sample(&self, k: usize) -> &[f64] {
        &self.values[k * self.joint_count..(k + 1) * self.joint_count]
    }

    /// Joint `j`'s displacement from its start value at sample `k`
    /// (the x̃, ỹ, z̃, θ̃ of SPEC §5).
    ///
    /// # Panics
    /// If `k` or `j` is out of range.
    #[track_caller]
    pub fn displacement(&self, k: usize, j: usize) -> f64 {
        self.sample(k)[j] - self.sample(0)[j]
    }
}

/// The result of running one configuration along a path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConfigurationRun {
    /// Chain joint names, e.g. `4.theta_z`.
    pub joint_names: Vec<String>,
    /// Accumulated joint values per sample (one row per path point).
    pub trajectory: JointTrajectory,
    /// Per-step error of the configuration (what its modules could not do in
    /// each step), m.
    pub step_error: ErrorStats,
    /// The generated path, one point per path point, m.
    pub generated: Vec<Point3<f64>>,
    /// The generated path's error against the desired path after
    /// re-aligning the start (eqs 9–10, 1-norm of Table 2).
    pub error: ErrorStats,
    /// Steps in which a joint range cut an increment.
    pub clamped_steps: Vec<usize>,
}

/// What a follower records step by step, turned into a [`ConfigurationRun`]
/// at the end.
#[derive(Debug)]
pub(crate) struct RunRecorder {
    trajectory: JointTrajectory,
    /// Squared per-step errors, m²: the square roots are taken together in
    /// [`RunRecorder::finish`], out of the step loop, whose iterations a
    /// square root's latency would otherwise hold up.
    step_error_squared_m2: Vec<f64>,
    generated: Vec<Point3<f64>>,
    clamped_steps: Vec<usize>,
}

impl RunRecorder {
    /// A recorder for `samples` samples, starting at joint values `q` with
    /// the tool at `point` (step error 0).
    pub(crate) fn start(q: &[f64], point: Point3<f64>, samples: usize) -> Self {
        let mut trajectory = JointTrajectory::with_capacity(q.len(), samples);
        trajectory.push(q);
        let mut step_error_squared_m2 = Vec::with_capacity(samples);
        step_error_squared_m2.push(0.0);
        let mut generated = Vec::with_capacity(samples);
        generated.push(point);
        Self {
            trajectory,
            step_error_squared_m2,
            generated,
            clamped_steps: Vec::new(),
        }
    }

    /// Records step `k`: the joint values after it, its error vector (the
    /// target minus what the step reached), the generated point, and whether
    /// a range cut it.
    pub(crate) fn record(
        &mut self,
        k: usize,
        q: &[f64],
        error_m: &Vector3<f64>,
        point: Point3<f64>,
        clamped: bool,
    ) {
        self.trajectory.push(q);
        self.step_error_squared_m2.push(error_m.norm_squared());
        self.generated.push(point);
        if clamped {
            self.clamped_steps.push(k);
        }
    }

    /// The run, with the error statistics of the generated path against
    /// `desired` computed here.
    pub(crate) fn finish(
        self,
        joints: &[modik_geometry::Joint],
        desired: &[Point3<f64>],
    ) -> ConfigurationRun {
        ConfigurationRun {
            joint_names: joints.iter().map(|j| j.name.clone()).collect(),
            trajectory: self.trajectory,
            step_error: ErrorStats::from_per_sample(
                self.step_error_squared_m2
                    .into_iter()
                    .map(f64::sqrt)
                    .collect(),
            ),
            error: ErrorStats::between(desired, &self.generated),
            generated: self.generated,
            clamped_steps: self.clamped_steps,
        }
    }
}

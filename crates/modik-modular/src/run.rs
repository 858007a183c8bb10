//! What running a configuration along a path produces: joint trajectories,
//! per-step errors and the generated path.

use std::str::FromStr;

use modik_geometry::{JointLimits, UnknownName, parse_name};
use modik_path::ErrorStats;
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::robot::ModularRobot;

/// The joint values a run starts from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum JointStart {
    /// Every joint at the lower end of its range (0 for an unlimited joint).
    /// For the paper's pools this is the all-zero home of Eq. (50).
    Lower,
    /// Every joint at the middle of its range (0 for an unlimited joint).
    Middle,
    /// Explicit values, one per chain joint (m or rad).
    Values(Vec<f64>),
    /// Not pinned: a follower that can search for its start solves the
    /// first sample globally from seeds over the joint box (SPEC §6.1; the
    /// exact tracker does). Everything that needs one start — the
    /// placement of the path, the other followers — takes the middle of
    /// every range ([`JointStart::Middle`]), which is also the first seed.
    Free,
}

impl JointStart {
    /// Every start that has a name, in the order the command line lists
    /// them (explicit values have none).
    pub const ALL: [JointStart; 3] = [JointStart::Free, JointStart::Lower, JointStart::Middle];

    /// The name users type (`--start`, `start=`) and JSON uses: `free`,
    /// `lower`, `middle`; `None` for explicit values.
    pub fn name(&self) -> Option<&'static str> {
        match self {
            JointStart::Free => Some("free"),
            JointStart::Lower => Some("lower"),
            JointStart::Middle => Some("middle"),
            JointStart::Values(_) => None,
        }
    }

    /// The start values for `robot`.
    ///
    /// # Errors
    /// [`Error::StartLength`] for explicit values of the wrong length and
    /// [`Error::StartOutOfRange`] for a value outside its joint's range
    /// (for a joint without one: beyond ±1e6 m or ±1e3 rad) or not finite.
    pub fn resolve(&self, robot: &ModularRobot) -> Result<Vec<f64>> {
        let joints = robot.chain().joints();
        let limits = |i: usize| joints[i].limits;
        match self {
            JointStart::Lower => Ok((0..joints.len())
                .map(|i| limits(i).map_or(0.0, |l| l.lower))
                .collect()),
            JointStart::Middle | JointStart::Free => Ok((0..joints.len())
                .map(|i| limits(i).map_or(0.0, |l| l.lower + 0.5 * l.span()))
                .collect()),
            JointStart::Values(values) => {
                if values.len() != joints.len() {
                    return Err(Error::StartLength {
                        dof: joints.len(),
                        found: values.len(),
                    });
                }
                for (joint, (&value, j)) in values.iter().zip(joints).enumerate() {
                    // A joint without a range still has the magnitudes any
                    // input may have: ±1e6 m, ±1e3 rad.
                    let JointLimits { lower, upper } = j.admitted_range();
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

/// A named start (`free`, `lower`, `middle`); values are not parsed here.
impl FromStr for JointStart {
    type Err = UnknownName;

    fn from_str(text: &str) -> std::result::Result<Self, Self::Err> {
        parse_name(
            "start",
            text,
            JointStart::ALL
                .into_iter()
                .filter_map(|start| Some((start.name()?, start))),
        )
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
    /// A trajectory from its values, sample-major (`values[k · joint_count + j]`
    /// is joint j at sample k).
    ///
    /// # Panics
    /// If `joint_count` is 0 or does not divide `values.len()`.
    #[track_caller]
    pub fn from_values(joint_count: usize, values: Vec<f64>) -> Self {
        assert!(
            joint_count > 0 && values.len().is_multiple_of(joint_count),
            "values must hold whole samples of joint_count joints"
        );
        Self {
            joint_count,
            values,
        }
    }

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

/// The result of running one configuration along a placed path: the joint
/// values at every sample and, from them, the tool's path.
///
/// `generated[k]` is the placed chain's forward kinematics at
/// `trajectory.sample(k)` (to round-off), and `error.per_sample_m[k]` is
/// `|targets[k] − generated[k]|`: every number is a fact about the reported
/// joint motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConfigurationRun {
    /// Chain joint names, e.g. `4.theta_z`.
    pub joint_names: Vec<String>,
    /// Absolute joint values per sample (one row per path point).
    pub trajectory: JointTrajectory,
    /// The tool's position per sample, m.
    pub generated: Vec<Point3<f64>>,
    /// `|target_k − generated_k|` and its statistics (Eq. (10)'s mean, the
    /// 1-norm of Tables 2–3), m.
    pub error: ErrorStats,
    /// What each step missed of what it aimed at, `|aim_k − generated_k|`
    /// ([`Aim`]): the error itself when every step aims at its target, the
    /// part of the path's increment the configuration could not do when
    /// steps aim by increments, m.
    pub step_error: ErrorStats,
    /// Samples at which a joint range cut the motion the method asked for.
    pub clamped_steps: Vec<usize>,
}

impl ConfigurationRun {
    /// A run from its joint values and tool positions per sample against
    /// `targets`.
    ///
    /// # Panics
    /// If `generated` and `targets` differ in length or are empty, or the
    /// trajectory has another number of samples.
    #[track_caller]
    pub fn new(
        joint_names: Vec<String>,
        trajectory: JointTrajectory,
        generated: Vec<Point3<f64>>,
        targets: &[Point3<f64>],
        clamped_steps: Vec<usize>,
    ) -> Self {
        let error = distances(targets, &generated);
        Self::with_step_error(
            joint_names,
            trajectory,
            generated,
            targets,
            error.clone(),
            clamped_steps,
        )
    }

    fn with_step_error(
        joint_names: Vec<String>,
        trajectory: JointTrajectory,
        generated: Vec<Point3<f64>>,
        targets: &[Point3<f64>],
        step_error: ErrorStats,
        clamped_steps: Vec<usize>,
    ) -> Self {
        assert_eq!(
            trajectory.sample_count(),
            generated.len(),
            "one joint row per generated point"
        );
        assert_eq!(targets.len(), generated.len(), "one target per point");
        Self {
            joint_names,
            trajectory,
            error: distances(targets, &generated),
            generated,
            step_error,
            clamped_steps,
        }
    }

    /// The largest change of one joint between consecutive samples (m or
    /// rad), with its sample and joint; `None` for a one-sample run.
    pub fn max_joint_jump(&self) -> Option<JointJump> {
        let t = &self.trajectory;
        let mut best: Option<JointJump> = None;
        for k in 1..t.sample_count() {
            for (joint, (a, b)) in t.sample(k).iter().zip(t.sample(k - 1)).enumerate() {
                let size = (a - b).abs();
                if best.is_none_or(|j| size > j.size) {
                    best = Some(JointJump {
                        sample: k,
                        joint,
                        size,
                    });
                }
            }
        }
        best
    }
}

/// `|a_k − b_k|` per sample, with its statistics.
///
/// # Panics
/// If the slices differ in length or are empty.
#[track_caller]
fn distances(a: &[Point3<f64>], b: &[Point3<f64>]) -> ErrorStats {
    assert_eq!(a.len(), b.len(), "one point per sample on each side");
    ErrorStats::from_per_sample(a.iter().zip(b).map(|(a, b)| (a - b).norm()).collect())
}

/// What each step of a follower aims at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Aim {
    /// The sample's target: the error is the distance to the path at every
    /// sample, and what one step cannot do is lost at that sample only.
    Target,
    /// The path's increment from where the tool is, `p̂_{k−1} + (x_k −
    /// x_{k−1})`: the paper's relative reading (each step reproduces the
    /// path's own increment), realised in absolute joint values. What a
    /// step cannot do stays in the path error, which accumulates; the step
    /// error is the part of each increment the configuration could not do.
    Increment,
}

impl Aim {
    /// The point step k aims at, from the tool's last position `reached`.
    pub(crate) fn point(
        self,
        targets: &[Point3<f64>],
        k: usize,
        reached: &Point3<f64>,
    ) -> Point3<f64> {
        match (self, k.checked_sub(1)) {
            (Aim::Increment, Some(previous)) => reached + (targets[k] - targets[previous]),
            _ => targets[k],
        }
    }
}

/// A change of one joint between two consecutive samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JointJump {
    /// The later sample.
    pub sample: usize,
    /// The chain joint.
    pub joint: usize,
    /// `|q_k,j − q_{k−1},j|`, m or rad.
    pub size: f64,
}

/// What a follower records sample by sample, turned into a
/// [`ConfigurationRun`] at the end.
#[derive(Debug)]
pub(crate) struct RunRecorder {
    trajectory: JointTrajectory,
    generated: Vec<Point3<f64>>,
    step_error_m: Vec<f64>,
    clamped_steps: Vec<usize>,
}

impl RunRecorder {
    /// A recorder for `samples` samples of a chain with `dof` joints.
    pub(crate) fn new(dof: usize, samples: usize) -> Self {
        Self {
            trajectory: JointTrajectory::with_capacity(dof, samples),
            generated: Vec::with_capacity(samples),
            step_error_m: Vec::with_capacity(samples),
            clamped_steps: Vec::new(),
        }
    }

    /// Records sample `k`: the joint values, the tool's position there, the
    /// point the step aimed at, and whether a range cut the motion asked
    /// for.
    pub(crate) fn record(
        &mut self,
        k: usize,
        q: &[f64],
        point: Point3<f64>,
        aim: &Point3<f64>,
        clamped: bool,
    ) {
        self.trajectory.push(q);
        self.generated.push(point);
        self.step_error_m.push((aim - point).norm());
        if clamped {
            self.clamped_steps.push(k);
        }
    }

    /// The run against `targets`.
    pub(crate) fn finish(
        self,
        joints: &[modik_geometry::Joint],
        targets: &[Point3<f64>],
    ) -> ConfigurationRun {
        ConfigurationRun::with_step_error(
            joints.iter().map(|j| j.name.clone()).collect(),
            self.trajectory,
            self.generated,
            targets,
            ErrorStats::from_per_sample(self.step_error_m),
            self.clamped_steps,
        )
    }
}

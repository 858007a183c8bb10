//! What the arm is asked to do: a sequence of targets.

use modik_path::Path;
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// One angle-sum constraint `Σ_{i ∈ joints} q_i = value_rad`.
///
/// Paper: Eq. (28) (`A = δ2 + δ3 + δ5`, `B = δ1 + δ4 + δ6` for the arm; see
/// [`PAPER_ARM_Z_JOINTS`](crate::PAPER_ARM_Z_JOINTS) and
/// [`PAPER_ARM_Y_JOINTS`](crate::PAPER_ARM_Y_JOINTS)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AngleSum {
    /// The joints summed (0-based).
    pub joints: Vec<usize>,
    /// The sum asked for, rad.
    pub value_rad: f64,
}

impl AngleSum {
    /// The current value `Σ_{i ∈ joints} q_i`, rad.
    ///
    /// # Panics
    /// If a joint index is out of range for `q`.
    #[track_caller]
    pub fn current_rad(&self, q: &[f64]) -> f64 {
        self.joints.iter().map(|&i| q[i]).sum()
    }
}

/// One sample of a task: a tool position and optional angle sums.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Target {
    /// Position of the tool origin in the base frame, m.
    pub position_m: Point3<f64>,
    /// Angle-sum constraints (empty: position only).
    pub angle_sums: Vec<AngleSum>,
}

impl Target {
    /// A position-only target.
    pub fn position(position_m: Point3<f64>) -> Self {
        Self {
            position_m,
            angle_sums: Vec::new(),
        }
    }

    /// Number of constraint rows: 3 plus one per angle sum.
    pub fn rows(&self) -> usize {
        3 + self.angle_sums.len()
    }

    fn validate(&self, sample: usize) -> Result<()> {
        let non_finite = |what, value| Error::NonFiniteTarget {
            sample,
            what,
            value,
        };
        if let Some(&v) = self.position_m.coords.iter().find(|v| !v.is_finite()) {
            return Err(non_finite("position", v));
        }
        let limit = modik_geometry::MAX_TRANSLATION_M;
        if let Some(&value) = self.position_m.coords.iter().find(|v| v.abs() > limit) {
            return Err(Error::TargetTooLarge { sample, value });
        }
        match self.angle_sums.iter().find(|s| !s.value_rad.is_finite()) {
            Some(s) => Err(non_finite("angle sum", s.value_rad)),
            None => Ok(()),
        }
    }

    /// Checks the angle-sum joint indices against a chain's dof.
    pub(crate) fn check_joints(&self, sample: usize, dof: usize) -> Result<()> {
        let out_of_range = self
            .angle_sums
            .iter()
            .flat_map(|s| s.joints.iter())
            .find(|&&j| j >= dof);
        match out_of_range {
            Some(&joint) => Err(Error::AngleSumJointOutOfRange { sample, joint, dof }),
            None => Ok(()),
        }
    }

    fn same_structure(&self, other: &Target) -> bool {
        self.angle_sums.len() == other.angle_sums.len()
            && self
                .angle_sums
                .iter()
                .zip(&other.angle_sums)
                .all(|(a, b)| a.joints == b.joints)
    }
}

/// A validated task: at least one target, all finite, every target with the
/// same angle-sum joint sets (so increments between targets are defined).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Task {
    targets: Vec<Target>,
}

impl Task {
    /// A task from its targets.
    ///
    /// # Errors
    /// [`Error::EmptyTask`], [`Error::NonFiniteTarget`],
    /// [`Error::TargetTooLarge`] and [`Error::AngleSumStructureChanged`].
    pub fn new(targets: Vec<Target>) -> Result<Self> {
        let first = targets.first().ok_or(Error::EmptyTask)?;
        for (sample, target) in targets.iter().enumerate() {
            target.validate(sample)?;
            if !target.same_structure(first) {
                return Err(Error::AngleSumStructureChanged { sample });
            }
        }
        Ok(Self { targets })
    }

    /// A position-only task through `points`.
    ///
    /// # Errors
    /// As [`Task::new`].
    pub fn from_points(points: &[Point3<f64>]) -> Result<Self> {
        Self::new(points.iter().copied().map(Target::position).collect())
    }

    /// A position-only task through the points of a path (already validated).
    pub fn from_path(path: &Path) -> Self {
        Self {
            targets: path
                .points()
                .iter()
                .copied()
                .map(Target::position)
                .collect(),
        }
    }

    /// A position-only task from a start point and increments:
    /// `x_0 = start`, `x_{k+1} = x_k + Δ_k`, e.g. the tool increments of the
    /// simple robot (SPEC §4: its replay reproduces the path).
    ///
    /// # Errors
    /// As [`Task::new`].
    pub fn from_increments(start_m: Point3<f64>, increments_m: &[Vector3<f64>]) -> Result<Self> {
        let mut points = Vec::with_capacity(increments_m.len() + 1);
        let mut x = start_m;
        points.push(x);
        for d in increments_m {
            x += d;
            points.push(x);
        }
        Self::from_points(&points)
    }

    /// Adds an angle-sum constraint to every target, accumulated from a start
    /// value and one increment per step: `value_0 = start`,
    /// `value_{k+1} = value_k + increment_k` (e.g. the simple robot's `θ_z`
    /// for the arm's z joints). Paper: Eq. (28).
    ///
    /// # Errors
    /// [`Error::IncrementCountMismatch`] unless there are `len − 1`
    /// increments, and [`Error::NonFiniteTarget`].
    pub fn with_angle_sum_increments(
        mut self,
        joints: &[usize],
        start_rad: f64,
        increments_rad: &[f64],
    ) -> Result<Self> {
        let expected = self.targets.len() - 1;
        if increments_rad.len() != expected {
            return Err(Error::IncrementCountMismatch {
                what: "angle-sum increments",
                expected,
                found: increments_rad.len(),
            });
        }
        let mut value_rad = start_rad;
        for (k, target) in self.targets.iter_mut().enumerate() {
            if k > 0 {
                value_rad += increments_rad[k - 1];
            }
            target.angle_sums.push(AngleSum {
                joints: joints.to_vec(),
                value_rad,
            });
        }
        Self::new(self.targets)
    }

    /// The targets in order.
    pub fn targets(&self) -> &[Target] {
        &self.targets
    }

    /// Number of targets (at least 1).
    pub fn len(&self) -> usize {
        self.targets.len()
    }

    /// Always `false`: a task has at least one target.
    pub fn is_empty(&self) -> bool {
        self.targets.is_empty()
    }
}

/// Checks that every start value of `chain`'s joints is finite and within
/// what its joint admits ([`Error::JointTooLarge`]).
pub(crate) fn check_start(chain: &modik_geometry::Chain, q: &[f64]) -> Result<()> {
    check_joints(q)?;
    for (joint, (j, &value)) in chain.joints().iter().zip(q).enumerate() {
        let max = j.kind.max_value();
        if value.abs() > max {
            return Err(Error::JointTooLarge {
                joint,
                value,
                max,
                unit: j.kind.unit(),
            });
        }
    }
    Ok(())
}

/// Checks that every joint value is finite.
pub(crate) fn check_joints(q: &[f64]) -> Result<()> {
    match q.iter().position(|v| !v.is_finite()) {
        Some(joint) => Err(Error::NonFiniteJoint {
            joint,
            value: q[joint],
        }),
        None => Ok(()),
    }
}

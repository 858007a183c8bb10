//! The serial kinematic chain: fixed transforms and single-DOF joints, with
//! forward kinematics and the geometric Jacobian. Every robot in modik (a
//! configuration of modules, the 6-DOF arm, anything the search verifies) is
//! one of these.

use std::f64::consts::TAU;

use nalgebra::{Isometry3, Matrix3, Matrix6xX, Translation3, Unit, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::axis::Axis;
use crate::error::{ChainPart, Error, Result};
use crate::se3::Pose;
use crate::so3::{MAX_ROTATION_ANGLE_RAD, exp_so3, stable_norm};

/// The largest translation component a chain file's fixed element may
/// give, m: the bound of a path's coordinates (`modik_path::MAX_COORDINATE_M`).
/// A robot is far smaller, and squares of larger lengths (distances, errors,
/// Jacobian products) would leave the range in which they are accurate and
/// finite, so the reader refuses them where they are written.
pub const MAX_TRANSLATION_M: f64 = 1e6;

/// How a joint moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointKind {
    /// Rotation about the joint axis; the joint value is an angle (rad).
    Revolute,
    /// Translation along the joint axis; the joint value is a length (m).
    Prismatic,
}

impl JointKind {
    /// Every kind, in declaration order.
    pub const ALL: [Self; 2] = [Self::Revolute, Self::Prismatic];

    /// The kind's name as chain files and modik's outputs write it:
    /// `"revolute"` or `"prismatic"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Revolute => "revolute",
            Self::Prismatic => "prismatic",
        }
    }

    /// Whether the joint's motion turns its frame (about the axis).
    pub fn rotates(self) -> bool {
        match self {
            Self::Revolute => true,
            Self::Prismatic => false,
        }
    }

    /// Whether the joint's motion moves its frame's origin (along the axis).
    pub fn translates(self) -> bool {
        match self {
            Self::Revolute => false,
            Self::Prismatic => true,
        }
    }

    /// The period of the joint's motion in its value, in
    /// [`JointKind::unit`]: `2π` for a rotation (values a turn apart place
    /// the frame alike), `None` for a translation.
    pub fn period(self) -> Option<f64> {
        match self {
            Self::Revolute => Some(TAU),
            Self::Prismatic => None,
        }
    }

    /// How far the joint's motion at `value` moves its frame's origin, m:
    /// `|value|` for a translation, 0 for a rotation (which keeps the
    /// origin on its axis).
    pub fn origin_displacement_m(self, value: f64) -> f64 {
        match self {
            Self::Revolute => 0.0,
            Self::Prismatic => value.abs(),
        }
    }

    /// The projector onto the directions in which the joint's motion moves
    /// a point, given the joint's unit axis `w` in the frame the result is
    /// wanted in: `w wᵀ` for a translation (along the axis), `I − w wᵀ` for
    /// a rotation (across it: the linear part `w × (p − o)` of its Jacobian
    /// column is perpendicular to `w`, SPEC §6).
    pub fn motion_directions(self, w: &Vector3<f64>) -> Matrix3<f64> {
        match self {
            Self::Revolute => Matrix3::identity() - w * w.transpose(),
            Self::Prismatic => w * w.transpose(),
        }
    }

    /// The unit of the joint value: `"rad"` for a revolute joint, `"m"` for
    /// a prismatic one.
    pub fn unit(self) -> &'static str {
        match self {
            Self::Revolute => "rad",
            Self::Prismatic => "m",
        }
    }

    /// The largest magnitude of a joint value modik admits, in
    /// [`JointKind::unit`]: [`MAX_ROTATION_ANGLE_RAD`] for an angle,
    /// [`MAX_TRANSLATION_M`] for a length (the bounds of every pose modik
    /// evaluates).
    pub fn max_value(self) -> f64 {
        match self {
            Self::Revolute => MAX_ROTATION_ANGLE_RAD,
            Self::Prismatic => MAX_TRANSLATION_M,
        }
    }
}

/// Inclusive joint range `[lower, upper]` in the joint's unit (rad or m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JointLimits {
    /// Smallest allowed joint value.
    pub lower: f64,
    /// Largest allowed joint value.
    pub upper: f64,
}

impl JointLimits {
    /// Whether `value` lies in the range.
    pub fn contains(&self, value: f64) -> bool {
        (self.lower..=self.upper).contains(&value)
    }

    /// `upper − lower`.
    pub fn span(&self) -> f64 {
        self.upper - self.lower
    }

    /// How far `value` lies outside the range (0 inside).
    pub fn violation(&self, value: f64) -> f64 {
        (self.lower - value).max(value - self.upper).max(0.0)
    }
}

/// A single-DOF joint placed by a fixed transform from the previous frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Name used in files and diagnostics.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Fixed transform from the previous frame to this joint's frame.
    pub parent_from_joint: Pose,
    /// Optional range of the joint value.
    pub limits: Option<JointLimits>,
}

impl Joint {
    /// The values the joint takes: its range, or, without one, every value
    /// up to [`JointKind::max_value`] in magnitude.
    pub fn admitted_range(&self) -> JointLimits {
        self.limits.unwrap_or_else(|| {
            let max = self.kind.max_value();
            JointLimits {
                lower: -max,
                upper: max,
            }
        })
    }

    /// The farthest the joint's own motion moves its frame's origin over
    /// the joint's range, m: 0 for a rotation, `max(|lower|, |upper|)` for a
    /// translation; `None` for a translation without limits (unbounded).
    /// Its term in the reach bound ([`reach_bound_m`](crate::reach_bound_m)).
    pub fn reach_m(&self) -> Option<f64> {
        match self.kind {
            JointKind::Revolute => Some(0.0),
            JointKind::Prismatic => self.limits.map(|l| l.lower.abs().max(l.upper.abs())),
        }
    }

    /// The joint's own motion `J(q)`: rotation by `q` about the axis, or
    /// translation by `q` along it.
    pub fn motion(&self, value: f64) -> Pose {
        match self.kind {
            JointKind::Revolute => Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&self.axis, value),
            ),
            JointKind::Prismatic => Isometry3::from_parts(
                Translation3::from(self.axis.into_inner() * value),
                UnitQuaternion::identity(),
            ),
        }
    }
}

/// A serial chain `T(q) = Π_i (parent_from_joint_i · J_i(q_i)) · last_from_tool`.
///
/// [`Chain::new`] compiles the joints once: each fixed transform is
/// classified (identity, pure translation or general) and each axis is
/// kept as a signed coordinate axis where it is one, so the one walk behind
/// forward kinematics, joint frames and the Jacobian does per joint only the
/// products that are not exact zeros. Nothing is allocated per evaluation.
/// Serialised as a list of [`ChainElement`]s (see [`ChainDescription`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ChainDescription", into = "ChainDescription")]
pub struct Chain {
    joints: Vec<Joint>,
    last_from_tool: Pose,
    /// The joints as the walk reads them.
    compiled: Vec<CompiledJoint>,
    /// `last_from_tool`, classified.
    tool: Offset,
}

/// A fixed transform, classified once.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Offset {
    Identity,
    Translation(Vector3<f64>),
    General(Pose),
}

impl Offset {
    fn of(pose: &Pose) -> Self {
        if pose.rotation != UnitQuaternion::identity() {
            Self::General(*pose)
        } else if pose.translation.vector == Vector3::zeros() {
            Self::Identity
        } else {
            Self::Translation(pose.translation.vector)
        }
    }

    /// `frame ← frame · offset`.
    #[inline]
    fn apply(&self, frame: &mut Pose) {
        match self {
            Self::Identity => {}
            Self::Translation(t) => frame.translation.vector += frame.rotation * t,
            Self::General(pose) => *frame *= pose,
        }
    }
}

/// One joint as the walk reads it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct CompiledJoint {
    kind: JointKind,
    offset: Offset,
    axis: Axis,
    /// Whether the frame keeps the base's orientation through this joint
    /// (it and every joint before it prismatic, with non-rotating offsets):
    /// its offset and axis then add as they are.
    unrotated: bool,
}

impl Chain {
    /// A chain from its joints and the fixed tool transform after the last
    /// joint.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite transform or axis,
    /// [`Error::InvalidLimits`] for inverted or non-finite limits, or limits
    /// whose width `upper − lower` overflows.
    pub fn new(joints: Vec<Joint>, last_from_tool: Pose) -> Result<Self> {
        for (index, joint) in joints.iter().enumerate() {
            let at = ChainPart::Joint(index);
            check_pose(at, &joint.parent_from_joint)?;
            check_vector(at, "axis", &joint.axis)?;
            check_limits(at, &joint.name, joint.limits)?;
        }
        check_pose(ChainPart::Tool, &last_from_tool)?;
        let mut unrotated = true;
        let compiled = joints
            .iter()
            .map(|j| {
                let offset = Offset::of(&j.parent_from_joint);
                unrotated &= j.kind.translates() && !matches!(offset, Offset::General(_));
                CompiledJoint {
                    kind: j.kind,
                    offset,
                    axis: Axis::of(&j.axis),
                    unrotated,
                }
            })
            .collect();
        Ok(Self {
            joints,
            tool: Offset::of(&last_from_tool),
            last_from_tool,
            compiled,
        })
    }

    /// Number of joints (degrees of freedom).
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The joints in order from the base.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Fixed transform from the last joint frame to the tool frame.
    pub fn last_from_tool(&self) -> &Pose {
        &self.last_from_tool
    }

    /// Walks the chain at `q`, calling `visit(i, base_from_joint_i)` with
    /// each joint frame after its motion, and returns `base_from_tool`.
    ///
    /// # Panics
    /// If `q.len() != self.dof()`.
    #[track_caller]
    pub fn for_each_frame(&self, q: &[f64], mut visit: impl FnMut(usize, &Pose)) -> Pose {
        assert_eq!(
            q.len(),
            self.joints.len(),
            "joint vector length must equal the chain's dof"
        );
        let mut base_from_frame = Pose::identity();
        for (i, (joint, &value)) in self.compiled.iter().zip(q).enumerate() {
            if joint.unrotated {
                // What the general step computes with the identity rotation.
                if let Offset::Translation(t) = joint.offset {
                    base_from_frame.translation.vector += t;
                }
                base_from_frame.translation.vector += joint.axis.unit() * value;
                visit(i, &base_from_frame);
                continue;
            }
            joint.offset.apply(&mut base_from_frame);
            // The joint's motion J(q): a rotation only turns the frame, a
            // translation only moves it, a zero value does nothing.
            if value != 0.0 {
                match joint.kind {
                    JointKind::Revolute => joint.axis.turn(&mut base_from_frame.rotation, value),
                    JointKind::Prismatic => {
                        base_from_frame.translation.vector +=
                            joint.axis.rotated(&base_from_frame.rotation) * value;
                    }
                }
            }
            visit(i, &base_from_frame);
        }
        self.tool.apply(&mut base_from_frame);
        base_from_frame
    }

    /// The unit axis of joint `i` in the base frame, given the joint's frame
    /// `base_from_joint_i` (as [`Chain::for_each_frame`] visits it).
    ///
    /// # Panics
    /// If `i ≥ self.dof()`.
    #[inline]
    #[track_caller]
    pub fn world_axis(&self, i: usize, base_from_joint: &Pose) -> Vector3<f64> {
        self.compiled[i].axis.rotated(&base_from_joint.rotation)
    }

    /// Forward kinematics `base_from_tool = T(q)`.
    ///
    /// Paper: Eq. (50) is one instance (SPEC §3).
    ///
    /// # Panics
    /// If `q.len() != self.dof()`.
    #[track_caller]
    pub fn forward_kinematics(&self, q: &[f64]) -> Pose {
        self.for_each_frame(q, |_, _| {})
    }

    /// Forward kinematics and every joint frame: `frames[i]` receives
    /// `base_from_joint_i` after joint i's motion.
    ///
    /// # Panics
    /// If `q.len() != self.dof()` or `frames.len() != self.dof()`.
    #[track_caller]
    pub fn joint_frames_into(&self, q: &[f64], frames: &mut [Pose]) -> Pose {
        assert_eq!(
            frames.len(),
            self.joints.len(),
            "frames length must equal the chain's dof"
        );
        self.for_each_frame(q, |i, frame| frames[i] = *frame)
    }

    /// The geometric Jacobian of the tool frame's origin at `q`, written into
    /// `jacobian` (6 × dof), and the tool pose.
    ///
    /// Column i maps `q̇_i` to the tool's angular velocity ω (rows 0–2) and the
    /// velocity ṗ of the tool origin (rows 3–5), both in the base frame:
    /// `(w_i, w_i × (p − o_i))` for a revolute joint, `(0, w_i)` for a
    /// prismatic one. Rows 3–5 alone are the position Jacobian `J_c` of
    /// SPEC §6.
    ///
    /// # Panics
    /// If `q.len() != self.dof()` or `jacobian.ncols() != self.dof()`.
    #[track_caller]
    pub fn jacobian_into(&self, q: &[f64], jacobian: &mut Matrix6xX<f64>) -> Pose {
        assert_eq!(
            jacobian.ncols(),
            self.joints.len(),
            "jacobian must have dof columns"
        );
        // First pass: rows 0–2 get the world axis w_i, rows 3–5 the joint origin o_i.
        let tool = self.for_each_frame(q, |i, frame| {
            let w = self.compiled[i].axis.rotated(&frame.rotation);
            let mut column = jacobian.column_mut(i);
            column.fixed_rows_mut::<3>(0).copy_from(&w);
            column
                .fixed_rows_mut::<3>(3)
                .copy_from(&frame.translation.vector);
        });
        let p = tool.translation.vector;
        for (i, joint) in self.joints.iter().enumerate() {
            let mut column = jacobian.column_mut(i);
            let w: Vector3<f64> = column.fixed_rows::<3>(0).into_owned();
            let o: Vector3<f64> = column.fixed_rows::<3>(3).into_owned();
            let (angular, linear) = match joint.kind {
                JointKind::Revolute => (w, w.cross(&(p - o))),
                JointKind::Prismatic => (Vector3::zeros(), w),
            };
            column.fixed_rows_mut::<3>(0).copy_from(&angular);
            column.fixed_rows_mut::<3>(3).copy_from(&linear);
        }
        tool
    }

    /// Allocating convenience for [`Chain::jacobian_into`].
    ///
    /// # Panics
    /// If `q.len() != self.dof()`.
    #[track_caller]
    pub fn jacobian(&self, q: &[f64]) -> Matrix6xX<f64> {
        let mut jacobian = Matrix6xX::zeros(self.joints.len());
        self.jacobian_into(q, &mut jacobian);
        jacobian
    }

    /// Whether every joint value lies within its limits (joints without
    /// limits always do).
    ///
    /// # Panics
    /// If `q.len() != self.dof()`.
    #[track_caller]
    pub fn within_limits(&self, q: &[f64]) -> bool {
        assert_eq!(
            q.len(),
            self.joints.len(),
            "joint vector length must equal the chain's dof"
        );
        self.joints
            .iter()
            .zip(q)
            .all(|(j, &v)| j.limits.is_none_or(|l| l.contains(v)))
    }
}

/// Builds a chain from the base to the tool, element by element: the fixed
/// transforms given since the previous joint are composed, in order, into
/// the next joint's `parent_from_joint`, and those after the last joint into
/// `last_from_tool` (the fold of SPEC §3:
/// `T(q) = Π_i (parent_from_joint_i · J_i(q_i)) · last_from_tool`).
///
/// Every reader of a robot (a chain file, a configuration of modules, a URDF
/// robot, a Timor assembly) folds its transforms with it.
///
/// ```rust
/// use modik_geometry::{ChainBuilder, JointKind, trans_x, nalgebra::Vector3};
///
/// let mut builder = ChainBuilder::new();
/// builder.fixed(&trans_x(0.5));
/// builder.joint("q1", JointKind::Revolute, Vector3::z_axis(), None);
/// builder.fixed(&trans_x(0.25));
/// builder.fixed(&trans_x(0.25));
/// let chain = builder.build().unwrap();
/// assert_eq!(chain.joints()[0].parent_from_joint, trans_x(0.5));
/// assert_eq!(*chain.last_from_tool(), trans_x(0.25) * trans_x(0.25));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ChainBuilder {
    joints: Vec<Joint>,
    /// The fixed transforms since the last joint, composed.
    pending: Pose,
}

impl Default for ChainBuilder {
    fn default() -> Self {
        Self::new()
    }
}

impl ChainBuilder {
    /// A builder with no joints and nothing pending.
    pub fn new() -> Self {
        Self {
            joints: Vec::new(),
            pending: Pose::identity(),
        }
    }

    /// Appends a fixed transform: `pending ← pending · parent_from_child`.
    pub fn fixed(&mut self, parent_from_child: &Pose) -> &mut Self {
        self.pending *= parent_from_child;
        self
    }

    /// Appends a joint placed by the fixed transforms given since the
    /// previous joint (the identity if none).
    pub fn joint(
        &mut self,
        name: impl Into<String>,
        kind: JointKind,
        axis: Unit<Vector3<f64>>,
        limits: Option<JointLimits>,
    ) -> &mut Self {
        self.joints.push(Joint {
            name: name.into(),
            kind,
            axis,
            parent_from_joint: std::mem::replace(&mut self.pending, Pose::identity()),
            limits,
        });
        self
    }

    /// The number of joints appended so far.
    pub fn joint_count(&self) -> usize {
        self.joints.len()
    }

    /// The joints and the tool transform (the fixed transforms after the
    /// last joint), unchecked, as [`Chain::new`] takes them.
    pub fn into_parts(self) -> (Vec<Joint>, Pose) {
        (self.joints, self.pending)
    }

    /// The chain: [`Chain::new`] of [`ChainBuilder::into_parts`].
    ///
    /// # Errors
    /// Those of [`Chain::new`].
    pub fn build(self) -> Result<Chain> {
        let (joints, last_from_tool) = self.into_parts();
        Chain::new(joints, last_from_tool)
    }
}

fn check_vector(at: ChainPart, what: &'static str, v: &Vector3<f64>) -> Result<()> {
    match v.iter().find(|x| !x.is_finite()) {
        Some(&value) => Err(Error::NonFinite { at, what, value }),
        None => Ok(()),
    }
}

fn check_pose(at: ChainPart, pose: &Pose) -> Result<()> {
    check_vector(at, "translation", &pose.translation.vector)?;
    match pose.rotation.coords.iter().find(|x| !x.is_finite()) {
        Some(&value) => Err(Error::NonFinite {
            at,
            what: "rotation",
            value,
        }),
        None => Ok(()),
    }
}

/// Limits must be ordered with a finite width `upper − lower`.
fn check_limits(at: ChainPart, name: &str, limits: Option<JointLimits>) -> Result<()> {
    match limits {
        Some(l) if !(l.lower <= l.upper && (l.upper - l.lower).is_finite()) => {
            Err(Error::InvalidLimits {
                at,
                name: name.to_owned(),
                lower: l.lower,
                upper: l.upper,
            })
        }
        _ => Ok(()),
    }
}

/// One element of a chain file: a fixed transform or a joint.
///
/// In TOML:
///
/// ```toml
/// [[elements]]
/// type = "revolute"
/// name = "q1"
/// axis = [0.0, 1.0, 0.0]
///
/// [[elements]]
/// type = "fixed"
/// translation_m = [0.0, 0.0, 0.3]
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ChainElement {
    /// A fixed transform: rotation by the rotation vector (axis × angle, rad)
    /// then translation (m), i.e. `T(t) R(ω)`.
    Fixed {
        /// Translation (m).
        #[serde(default)]
        translation_m: [f64; 3],
        /// Rotation vector (axis × angle, rad).
        #[serde(default)]
        rotation_vector_rad: [f64; 3],
    },
    /// A revolute joint about `axis` (normalised on load).
    Revolute {
        /// Joint name.
        name: String,
        /// Axis in the current frame.
        axis: [f64; 3],
        /// Optional `[lower, upper]` in rad.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        limits_rad: Option<[f64; 2]>,
    },
    /// A prismatic joint along `axis` (normalised on load).
    Prismatic {
        /// Joint name.
        name: String,
        /// Axis in the current frame.
        axis: [f64; 3],
        /// Optional `[lower, upper]` in m.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        limits_m: Option<[f64; 2]>,
    },
}

/// The file form of a [`Chain`]: elements in order from the base.
/// Consecutive fixed elements are composed; a trailing fixed element is the
/// tool transform.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChainDescription {
    /// Elements from the base to the tool.
    pub elements: Vec<ChainElement>,
}

impl TryFrom<ChainDescription> for Chain {
    type Error = Error;

    fn try_from(description: ChainDescription) -> Result<Self> {
        let mut builder = ChainBuilder::new();
        for (index, element) in description.elements.into_iter().enumerate() {
            let at = ChainPart::Element(index);
            let (name, kind, axis, limits) = match element {
                ChainElement::Fixed {
                    translation_m,
                    rotation_vector_rad,
                } => {
                    let t = Vector3::from(translation_m);
                    let r = Vector3::from(rotation_vector_rad);
                    check_vector(at, "translation_m", &t)?;
                    check_vector(at, "rotation_vector_rad", &r)?;
                    if t.amax() > MAX_TRANSLATION_M {
                        return Err(Error::TranslationTooLarge {
                            index,
                            value: translation_m,
                        });
                    }
                    let angle_rad = stable_norm(&r);
                    if angle_rad > MAX_ROTATION_ANGLE_RAD {
                        return Err(Error::RotationTooLarge {
                            index,
                            value: rotation_vector_rad,
                            angle_rad,
                        });
                    }
                    builder.fixed(&Isometry3::from_parts(Translation3::from(t), exp_so3(&r)));
                    continue;
                }
                ChainElement::Revolute {
                    name,
                    axis,
                    limits_rad,
                } => (name, JointKind::Revolute, axis, limits_rad),
                ChainElement::Prismatic {
                    name,
                    axis,
                    limits_m,
                } => (name, JointKind::Prismatic, axis, limits_m),
            };
            let axis_vector = Vector3::from(axis);
            check_vector(at, "axis", &axis_vector)?;
            let axis =
                crate::axis::unit_axis(&axis_vector).ok_or(Error::ZeroAxis { at, value: axis })?;
            let limits = limits.map(|[lower, upper]| JointLimits { lower, upper });
            check_limits(at, &name, limits)?;
            builder.joint(name, kind, axis, limits);
        }
        // Every value was checked above, numbered by element as the file
        // numbers them, so `Chain::new` (which numbers by joint) accepts it.
        builder.build()
    }
}

impl From<Chain> for ChainDescription {
    fn from(chain: Chain) -> Self {
        let fixed = |pose: &Pose| {
            let t = pose.translation.vector;
            let r = pose.rotation.scaled_axis();
            ChainElement::Fixed {
                translation_m: [t.x, t.y, t.z],
                rotation_vector_rad: [r.x, r.y, r.z],
            }
        };
        let mut elements = Vec::new();
        for joint in chain.joints {
            if joint.parent_from_joint != Pose::identity() {
                elements.push(fixed(&joint.parent_from_joint));
            }
            let axis = [joint.axis.x, joint.axis.y, joint.axis.z];
            let limits = joint.limits.map(|l| [l.lower, l.upper]);
            elements.push(match joint.kind {
                JointKind::Revolute => ChainElement::Revolute {
                    name: joint.name,
                    axis,
                    limits_rad: limits,
                },
                JointKind::Prismatic => ChainElement::Prismatic {
                    name: joint.name,
                    axis,
                    limits_m: limits,
                },
            });
        }
        if chain.last_from_tool != Pose::identity() {
            elements.push(fixed(&chain.last_from_tool));
        }
        ChainDescription { elements }
    }
}

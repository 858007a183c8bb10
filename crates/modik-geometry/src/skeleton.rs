//! A chain with its prismatic joints held at zero: what is left moves only
//! by its revolute joints, so the fixed transforms between them are composed
//! once and each evaluation turns one rotation matrix per revolute joint.

use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, Translation3, Vector3, Vector4};

use crate::angle::FullAngle;
use crate::chain::{AxisShape, Chain, JointKind, Offset};
use crate::se3::Pose;

/// The revolute skeleton of a [`Chain`]: its forward kinematics with every
/// prismatic joint at 0, as a function of the revolute joints alone, and the
/// world direction of every prismatic joint there.
///
/// A prismatic joint at 0 is the identity, so between two revolute joints
/// the chain is one fixed transform, composed here once. Evaluating the
/// skeleton then costs one matrix turn per revolute joint (12
/// multiplications about a coordinate axis) and one fixed product per
/// segment that is not the identity, where [`Chain::for_each_frame`] visits
/// every joint. A caller that fills in the prismatic values afterwards (a
/// prismatic joint rotates nothing, so `T(q) = Trans(Σ q_j w_j) · T(q')` with
/// `q'` the revolute part) gets the chain's forward kinematics from one
/// skeleton evaluation: the simple robot's replay does (SPEC §4).
///
/// Its frames are the chain's to rounding (property-tested against
/// [`Chain::for_each_frame`] to `tol::COMPOSE`).
#[derive(Debug, Clone, PartialEq)]
pub struct RevoluteSkeleton {
    /// The segments that end at each revolute joint, in chain order.
    segments: Vec<Segment>,
    /// The segment from the last revolute joint to the tool.
    tail: Segment,
    /// The chain's dof.
    dof: usize,
}

/// The part of a chain between two revolute joints' motions.
#[derive(Debug, Clone, PartialEq)]
struct Segment {
    /// Prismatic joints in the segment: chain index and direction in the
    /// segment's start frame.
    prismatic: Vec<(usize, AxisShape)>,
    /// The segment's fixed transform, up to the revolute joint's frame
    /// before its motion (or to the tool).
    fixed: Fixed,
    /// The revolute joint the segment ends at: chain index and axis (none
    /// for the tail).
    revolute: Option<(usize, AxisShape)>,
}

/// A fixed transform in matrix form, by shape.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Fixed {
    Identity,
    Translation(Vector3<f64>),
    General(IsometryMatrix3<f64>),
}

impl Fixed {
    /// The chain walk's classification of `pose` ([`Offset::of`]), with a
    /// general transform in matrix form.
    fn of(pose: &Pose) -> Self {
        match Offset::of(pose) {
            Offset::Identity => Self::Identity,
            Offset::Translation(t) => Self::Translation(t),
            Offset::General => Self::General(IsometryMatrix3::from_parts(
                pose.translation,
                pose.rotation.to_rotation_matrix(),
            )),
        }
    }

    #[inline(always)]
    fn apply(&self, frame: &mut Frame) {
        match self {
            Fixed::Identity => {}
            Fixed::Translation(t) => frame.translation += frame.rotate(t),
            Fixed::General(pose) => {
                frame.translation += frame.rotate(&pose.translation.vector);
                let m = pose.rotation.matrix();
                frame.columns = [0, 1, 2].map(|k| frame.rotate(&m.column(k).into_owned()));
            }
        }
    }
}

/// A frame as the skeleton keeps it: the rotation matrix's columns and the
/// translation, each padded to four lanes. Every pair of lanes that the
/// compiler's 16-byte loads and stores touch then belongs to one column, so
/// no load straddles two stores (which defeats store-to-load forwarding and
/// cost a quarter of the replay's time with a plain 3 × 3 matrix).
#[derive(Debug, Clone, Copy)]
struct Frame {
    /// The rotation's columns, with a zero fourth lane.
    columns: [Vector4<f64>; 3],
    /// The translation, with a zero fourth lane.
    translation: Vector4<f64>,
}

impl Frame {
    fn identity() -> Self {
        Self {
            columns: [Vector4::x(), Vector4::y(), Vector4::z()],
            translation: Vector4::zeros(),
        }
    }

    /// `R v`.
    #[inline(always)]
    fn rotate(&self, v: &Vector3<f64>) -> Vector4<f64> {
        self.columns[0] * v.x + self.columns[1] * v.y + self.columns[2] * v.z
    }

    /// `R · axis`: a signed column for a coordinate axis.
    #[inline(always)]
    fn rotated(&self, axis: AxisShape) -> Vector3<f64> {
        match axis {
            AxisShape::Coordinate { index, sign } => self.columns[index].xyz() * sign,
            AxisShape::General(axis) => self.rotate(&axis).xyz(),
        }
    }

    /// `R ← R · R(axis, θ)` from `cos θ` and `sin θ`.
    #[inline(always)]
    fn turn(&mut self, axis: AxisShape, angle: FullAngle) {
        let (s, c) = (angle.sin, angle.cos);
        match axis {
            AxisShape::Coordinate { index, sign } => {
                let s = s * sign;
                // R_k(θ) mixes the two columns i, j that follow k cyclically:
                // col_i ← c col_i + s col_j, col_j ← c col_j − s col_i.
                let (i, j) = match index {
                    0 => (1, 2),
                    1 => (2, 0),
                    _ => (0, 1),
                };
                let (a, b) = (self.columns[i], self.columns[j]);
                self.columns[i] = a * c + b * s;
                self.columns[j] = b * c - a * s;
            }
            // Rodrigues: R(a, θ) = c I + s [a]× + (1 − c) a aᵀ.
            AxisShape::General(a) => {
                let turn =
                    Matrix3::identity() * c + a.cross_matrix() * s + a * a.transpose() * (1.0 - c);
                self.columns = [0, 1, 2].map(|k| self.rotate(&turn.column(k).into_owned()));
            }
        }
    }

    fn isometry(&self) -> IsometryMatrix3<f64> {
        let [x, y, z] = self.columns.map(|c| c.xyz());
        IsometryMatrix3::from_parts(
            Translation3::from(self.translation.xyz()),
            Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z])),
        )
    }
}

impl RevoluteSkeleton {
    /// The skeleton of `chain`.
    pub fn of(chain: &Chain) -> Self {
        let mut segments = Vec::new();
        // The open segment: its prismatic joints and the pose from its start.
        let mut prismatic = Vec::new();
        let mut from_start = Pose::identity();
        for (i, joint) in chain.joints().iter().enumerate() {
            from_start *= joint.parent_from_joint;
            match joint.kind {
                JointKind::Prismatic => {
                    let direction = from_start.rotation * joint.axis;
                    prismatic.push((i, AxisShape::of(&direction)));
                }
                JointKind::Revolute => {
                    segments.push(Segment {
                        prismatic: std::mem::take(&mut prismatic),
                        fixed: Fixed::of(&from_start),
                        revolute: Some((i, AxisShape::of(&joint.axis))),
                    });
                    from_start = Pose::identity();
                }
            }
        }
        from_start *= chain.last_from_tool();
        Self {
            segments,
            tail: Segment {
                prismatic,
                fixed: Fixed::of(&from_start),
                revolute: None,
            },
            dof: chain.dof(),
        }
    }

    /// `base_from_tool` at `q` with its prismatic entries read as 0, calling
    /// `visit(j, w_j)` with the world direction of every prismatic joint j in
    /// chain order. Revolute joint i turns by `angle(i, q_i)`, which must be
    /// [`FullAngle::of`]`(q_i)` to rounding (a caller that has the sines and
    /// cosines passes them); a joint at 0 does not turn.
    ///
    /// # Panics
    /// If `q.len()` is not the chain's dof.
    #[track_caller]
    #[inline]
    pub fn evaluate(
        &self,
        q: &[f64],
        angle: impl Fn(usize, f64) -> FullAngle,
        mut visit: impl FnMut(usize, Vector3<f64>),
    ) -> IsometryMatrix3<f64> {
        assert_eq!(
            q.len(),
            self.dof,
            "joint vector length must equal the chain's dof"
        );
        let mut frame = Frame::identity();
        for segment in &self.segments {
            segment.walk(&mut frame, &mut visit);
            if let Some((i, axis)) = segment.revolute
                && q[i] != 0.0
            {
                frame.turn(axis, angle(i, q[i]));
            }
        }
        self.tail.walk(&mut frame, &mut visit);
        frame.isometry()
    }
}

impl Segment {
    /// Visits the segment's prismatic joints from its start `frame`, then
    /// moves the frame across the fixed transform.
    #[inline(always)]
    fn walk(&self, frame: &mut Frame, visit: &mut impl FnMut(usize, Vector3<f64>)) {
        for &(j, direction) in &self.prismatic {
            visit(j, frame.rotated(direction));
        }
        self.fixed.apply(frame);
    }
}

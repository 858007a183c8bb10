//! Counting the arithmetic of one step (SPEC §4, Table 4's "computational
//! operations").
//!
//! The counts come from running code: a counting variant of the step, in
//! which every `f64` is a [`Counted`] number that tallies each operation it
//! takes part in. The variant performs the same operations in the same order
//! as modik's own code — the geometry crate's chain walk and subproblems and
//! nalgebra 0.35's unit-quaternion isometries underneath them — and a test
//! checks that it also gives the same numbers.
//!
//! Convention: one multiplication per `*`, one addition per `+` or `−`, one
//! division per `/`; square roots and trigonometric calls (`sin_cos`,
//! `atan2`) are counted apart; negations, comparisons, `abs` and `max` are
//! not counted. In this convention nalgebra's isometry product costs
//! 34 multiplications + 27 additions (a quaternion product 16 + 12, rotating
//! the translation 18 + 12, adding it 3), against 36 + 27 for a rigid
//! transform in rotation-matrix form and 64 + 48 for a dense 4×4 product.

use std::cell::Cell;
use std::ops::{Add, Div, Mul, Neg, Sub};

use modik_geometry::{JointKind, Pose};
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::robot::ModularRobot;
use crate::simple::SimpleIkSettings;

/// Tallies of floating-point operations.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct OpCount {
    /// Multiplications.
    pub multiplications: u64,
    /// Additions and subtractions.
    pub additions: u64,
    /// Divisions.
    pub divisions: u64,
    /// Square roots.
    pub square_roots: u64,
    /// `sin_cos` and `atan2` calls.
    pub trigonometric: u64,
}

impl OpCount {
    /// Multiplications, additions and divisions together (the paper's
    /// "operations").
    pub fn arithmetic(&self) -> u64 {
        self.multiplications + self.additions + self.divisions
    }
}

impl Add for OpCount {
    type Output = OpCount;

    fn add(self, o: OpCount) -> OpCount {
        OpCount {
            multiplications: self.multiplications + o.multiplications,
            additions: self.additions + o.additions,
            divisions: self.divisions + o.divisions,
            square_roots: self.square_roots + o.square_roots,
            trigonometric: self.trigonometric + o.trigonometric,
        }
    }
}

/// The operations of one step of a configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct StepOperations {
    /// The simple robot's IK step ([`ik_step`](crate::ik_step)): subproblem
    /// 2, the rotation and the translation `d`. The same for every
    /// configuration, since the map is computed once for the full robot.
    pub ik_step: OpCount,
    /// The configuration's generated forward kinematics at the step's
    /// increments and its action on the current point.
    pub forward_kinematics: OpCount,
    /// Both together.
    pub total: OpCount,
}

thread_local! {
    static TALLY: Cell<OpCount> = const { Cell::new(OpCount {
        multiplications: 0,
        additions: 0,
        divisions: 0,
        square_roots: 0,
        trigonometric: 0,
    }) };
}

#[derive(Debug, Clone, Copy)]
enum Op {
    Multiplication,
    Addition,
    Division,
    SquareRoot,
    Trigonometric,
}

fn tally(op: Op) {
    TALLY.with(|t| {
        let mut c = t.get();
        let field = match op {
            Op::Multiplication => &mut c.multiplications,
            Op::Addition => &mut c.additions,
            Op::Division => &mut c.divisions,
            Op::SquareRoot => &mut c.square_roots,
            Op::Trigonometric => &mut c.trigonometric,
        };
        *field += 1;
        t.set(c);
    });
}

/// Runs `f` and returns what it counted.
fn counting<T>(f: impl FnOnce() -> T) -> (T, OpCount) {
    TALLY.with(|t| t.set(OpCount::default()));
    let out = f();
    (out, TALLY.with(Cell::get))
}

/// A number that counts the operations it takes part in.
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub(crate) struct Counted(f64);

impl Counted {
    fn sqrt(self) -> Self {
        tally(Op::SquareRoot);
        Counted(self.0.sqrt())
    }
    fn sin_cos(self) -> (Self, Self) {
        tally(Op::Trigonometric);
        let (s, c) = self.0.sin_cos();
        (Counted(s), Counted(c))
    }
    fn atan2(self, x: Self) -> Self {
        tally(Op::Trigonometric);
        Counted(self.0.atan2(x.0))
    }
    fn abs(self) -> Self {
        Counted(self.0.abs())
    }
}

impl Add for Counted {
    type Output = Counted;
    fn add(self, o: Counted) -> Counted {
        tally(Op::Addition);
        Counted(self.0 + o.0)
    }
}

impl Sub for Counted {
    type Output = Counted;
    fn sub(self, o: Counted) -> Counted {
        tally(Op::Addition);
        Counted(self.0 - o.0)
    }
}

impl Mul for Counted {
    type Output = Counted;
    fn mul(self, o: Counted) -> Counted {
        tally(Op::Multiplication);
        Counted(self.0 * o.0)
    }
}

impl Div for Counted {
    type Output = Counted;
    fn div(self, o: Counted) -> Counted {
        tally(Op::Division);
        Counted(self.0 / o.0)
    }
}

impl Neg for Counted {
    type Output = Counted;
    fn neg(self) -> Counted {
        Counted(-self.0)
    }
}

/// The geometry crate's degeneracy threshold (its `DEGENERACY_RELATIVE_TOL`),
/// needed here only to count the multiplications of its tests.
const DEGENERACY_RELATIVE_TOL: f64 = 256.0 * f64::EPSILON;

const fn c(v: f64) -> Counted {
    Counted(v)
}

/// A 3-vector of counted numbers with nalgebra 0.35's operation order.
#[derive(Debug, Clone, Copy)]
pub(crate) struct V3 {
    x: Counted,
    y: Counted,
    z: Counted,
}

impl V3 {
    fn from(v: &Vector3<f64>) -> Self {
        V3 {
            x: c(v.x),
            y: c(v.y),
            z: c(v.z),
        }
    }
    fn value(&self) -> Vector3<f64> {
        Vector3::new(self.x.0, self.y.0, self.z.0)
    }
    fn add(self, o: V3) -> V3 {
        V3 {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
    fn sub(self, o: V3) -> V3 {
        V3 {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
    fn scale(self, s: Counted) -> V3 {
        V3 {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }
    fn dot(self, o: V3) -> Counted {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// `Matrix::norm_squared` accumulates from zero.
    fn norm_squared(self) -> Counted {
        c(0.0) + self.dot(self)
    }
    fn norm(self) -> Counted {
        self.norm_squared().sqrt()
    }
    fn cross(self, b: V3) -> V3 {
        V3 {
            x: self.y * b.z - self.z * b.y,
            y: self.z * b.x - self.x * b.z,
            z: self.x * b.y - self.y * b.x,
        }
    }
}

/// A unit quaternion `(w; v)` of counted numbers.
#[derive(Debug, Clone, Copy)]
struct Quat {
    w: Counted,
    v: V3,
}

impl Quat {
    fn from(q: &nalgebra::UnitQuaternion<f64>) -> Self {
        Quat {
            w: c(q.w),
            v: V3 {
                x: c(q.i),
                y: c(q.j),
                z: c(q.k),
            },
        }
    }
    /// `UnitQuaternion::from_axis_angle`.
    fn from_axis_angle(axis: V3, angle: Counted) -> Self {
        let (s, cos) = (angle / c(2.0)).sin_cos();
        Quat {
            w: cos,
            v: axis.scale(s),
        }
    }
    /// `Quaternion * Quaternion` (nalgebra's component formula).
    fn mul(self, r: Quat) -> Quat {
        let (a, b) = (self, r);
        Quat {
            w: a.w * b.w - a.v.x * b.v.x - a.v.y * b.v.y - a.v.z * b.v.z,
            v: V3 {
                x: a.w * b.v.x + a.v.x * b.w + a.v.y * b.v.z - a.v.z * b.v.y,
                y: a.w * b.v.y - a.v.x * b.v.z + a.v.y * b.w + a.v.z * b.v.x,
                z: a.w * b.v.z + a.v.x * b.v.y - a.v.y * b.v.x + a.v.z * b.w,
            },
        }
    }
    /// `UnitQuaternion * Vector3`: `t = 2 v × x`, `x + w t + v × t`.
    fn rotate(self, x: V3) -> V3 {
        let t = self.v.cross(x).scale(c(2.0));
        let cross = self.v.cross(t);
        t.scale(self.w).add(cross).add(x)
    }
    #[cfg(test)]
    fn value(&self) -> nalgebra::UnitQuaternion<f64> {
        nalgebra::UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
            self.w.0, self.v.x.0, self.v.y.0, self.v.z.0,
        ))
    }
}

/// An isometry of counted numbers.
#[derive(Debug, Clone, Copy)]
struct Iso {
    rotation: Quat,
    translation: V3,
}

impl Iso {
    fn from(p: &Pose) -> Self {
        Iso {
            rotation: Quat::from(&p.rotation),
            translation: V3::from(&p.translation.vector),
        }
    }
    /// `Isometry * Isometry`.
    fn mul(self, r: Iso) -> Iso {
        let shift = self.rotation.rotate(r.translation);
        Iso {
            translation: self.translation.add(shift),
            rotation: self.rotation.mul(r.rotation),
        }
    }
    /// `Isometry * Point3`.
    fn act(self, p: V3) -> V3 {
        self.rotation.rotate(p).add(self.translation)
    }
    #[cfg(test)]
    fn value(&self) -> Pose {
        Pose::from_parts(self.translation.value().into(), self.rotation.value())
    }
}

/// The counting variant of `Chain::forward_kinematics` (the geometry
/// crate's walk `base ← base · parent_from_joint · J(q)`, then the tool).
fn forward_kinematics_counted(robot: &ModularRobot, q: &[f64]) -> Iso {
    let chain = robot.chain();
    let mut base = Iso::from(&Pose::identity());
    for (joint, &value) in chain.joints().iter().zip(q) {
        let axis = V3::from(&joint.axis.into_inner());
        let motion = match joint.kind {
            JointKind::Revolute => Iso {
                rotation: Quat::from_axis_angle(axis, c(value)),
                translation: V3::from(&Vector3::zeros()),
            },
            JointKind::Prismatic => Iso {
                rotation: Quat::from(&nalgebra::UnitQuaternion::identity()),
                translation: axis.scale(c(value)),
            },
        };
        base = base.mul(Iso::from(&joint.parent_from_joint)).mul(motion);
    }
    base.mul(Iso::from(chain.last_from_tool()))
}

/// Subproblem 1 as the geometry crate computes it, degeneracy checks
/// included.
fn subproblem1_counted(axis: V3, u: V3, v: V3) -> Counted {
    let up = u.sub(axis.scale(axis.dot(u)));
    let vp = v.sub(axis.scale(axis.dot(v)));
    // The degeneracy test `|u'| ≤ tol · |u|` (its arithmetic is counted; the
    // comparison is not).
    for (original, projected) in [(u, up), (v, vp)] {
        let _ = (
            projected.norm(),
            c(DEGENERACY_RELATIVE_TOL) * original.norm(),
        );
    }
    axis.dot(up.cross(vp)).atan2(up.dot(vp))
}

/// The counting variant of [`crate::ik_step`] on a step with two solutions
/// (the common case; the least-squares case skips one square root).
fn ik_step_counted(
    p: &Point3<f64>,
    q: &Point3<f64>,
    settings: &SimpleIkSettings,
) -> (f64, f64, Vector3<f64>) {
    let r = V3::from(&settings.rotary_centre_m.coords);
    let (pr, qr) = (V3::from(&p.coords).sub(r), V3::from(&q.coords).sub(r));
    let a1 = V3::from(&Vector3::z());
    let a2 = V3::from(&Vector3::x());
    // geometry::subproblem2
    let a3 = a1.cross(a2);
    let a3_sq = a3.norm_squared();
    // The parallel-axes test `|a3| ≤ tol`.
    let _ = a3_sq.sqrt();
    let c12 = a1.dot(a2);
    let denominator = c12 * c12 - c(1.0);
    let alpha = (c12 * a2.dot(pr) - a1.dot(qr)) / denominator;
    let beta = (c12 * a1.dot(qr) - a2.dot(pr)) / denominator;
    let gamma_squared =
        (pr.norm_squared() - alpha * alpha - beta * beta - c(2.0) * alpha * beta * c12) / a3_sq;
    let (p_sq, q_sq) = (pr.norm_squared(), qr.norm_squared());
    let scale = if p_sq > q_sq { p_sq } else { q_sq };
    let exact = gamma_squared > c(DEGENERACY_RELATIVE_TOL) * scale;
    let gamma = if exact { gamma_squared.sqrt() } else { c(0.0) };
    let base = a1.scale(alpha).add(a2.scale(beta));
    let solve = |cv: V3| {
        (
            subproblem1_counted(a1, cv, qr),
            subproblem1_counted(a2, pr, cv),
        )
    };
    let plus = solve(base.add(a3.scale(gamma)));
    let minus = solve(base.sub(a3.scale(gamma)));
    // Subproblem2::smallest / the branch rule
    let magnitude = |(t1, t2): (Counted, Counted)| t1.abs() + t2.abs();
    let (theta_z, theta_x) = if magnitude(minus) < magnitude(plus) {
        minus
    } else {
        plus
    };
    // simple::ik_step
    let rotation = Quat::from_axis_angle(a1, theta_z).mul(Quat::from_axis_angle(a2, theta_x));
    let translation = qr.sub(rotation.rotate(pr));
    (theta_z.0, theta_x.0, translation.value())
}

/// Counts the operations of one step `p → q` of `robot` at joint increments
/// `increments` (see the module docs for the convention).
///
/// # Panics
/// If `increments.len() != robot.dof()`.
#[track_caller]
pub fn count_step_operations(
    robot: &ModularRobot,
    p: &Point3<f64>,
    q: &Point3<f64>,
    increments: &[f64],
    settings: &SimpleIkSettings,
) -> StepOperations {
    assert_eq!(
        increments.len(),
        robot.dof(),
        "increments must have one value per joint"
    );
    let (_, ik_step) = counting(|| ik_step_counted(p, q, settings));
    let (_, forward_kinematics) =
        counting(|| forward_kinematics_counted(robot, increments).act(V3::from(&p.coords)));
    StepOperations {
        ik_step,
        forward_kinematics,
        total: ik_step + forward_kinematics,
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::{Catalog, Configuration, ik_step};
    use modik_testkit::tol;

    #[test]
    fn the_counting_fk_computes_what_the_chain_computes() {
        let catalog = Catalog::three_stage_robot();
        let configuration = Configuration::parse(&catalog, "3-1-2").unwrap();
        let robot = ModularRobot::new(&catalog, &configuration).unwrap();
        let q = [0.7, 0.3, 0.05, 0.1];
        let counted = forward_kinematics_counted(&robot, &q).value();
        let direct = robot.chain().forward_kinematics(&q);
        assert!((counted.translation.vector - direct.translation.vector).norm() <= tol::COMPOSE);
        assert!(counted.rotation.angle_to(&direct.rotation) <= tol::COMPOSE);
    }

    #[test]
    fn the_counting_ik_step_computes_what_ik_step_computes() {
        let settings = SimpleIkSettings::paper();
        let (p, q) = (Point3::new(0.5, 0.86, 0.3), Point3::new(0.49, 0.87, 0.31));
        let (theta_z, theta_x, d) = ik_step_counted(&p, &q, &settings);
        let step = ik_step(&p, &q, None, &settings);
        assert!((theta_z - step.theta_z).abs() <= tol::COMPOSE);
        assert!((theta_x - step.theta_x).abs() <= tol::COMPOSE);
        assert!((d - step.translation).norm() <= tol::COMPOSE);
    }

    #[test]
    fn an_isometry_product_costs_34_multiplications_and_27_additions() {
        let a = Iso::from(&Pose::identity());
        let (_, count) = counting(|| a.mul(a));
        assert_eq!((count.multiplications, count.additions), (34, 27));
    }
}

//! A reference operation count of one step in the paper's dense
//! formulation (SPEC §4, Table 4's "computational operations").
//!
//! This is not a count of what modik runs: modik's chain walk is
//! specialised per joint (identity offsets, coordinate axes) and its
//! subproblems skip zero products, so what it runs depends on the catalog's
//! numbers. The reference is the formulation the paper counts:
//!
//! - the IK step: subproblem 2 by its formulas (SPEC §4: `α`, `β`, `γ`, the
//!   points `c = α a₁ + β a₂ ± γ a₃`, subproblem 1 on both branches, the
//!   smaller one), the rotation matrices `R_z(θ_z)`, `R_x(θ_x)` from their
//!   sines and cosines, their product and `d = q − R p`;
//! - forward kinematics as Eq. (50) writes it: one dense 4 × 4 homogeneous
//!   product per joint (the joint's transform `parent_from_joint · J(q)`
//!   taken in closed form, its sine and cosine counted apart), then the
//!   product's action on the homogeneous tool point.
//!
//! The tallies come from running these formulas on counting numbers (tests
//! check that they compute what modik computes). They depend only on the
//! number of joints of each kind, so [`ReferenceOperations::count`] runs
//! the counting once and [`ReferenceOperations::step`] adds per joint.
//!
//! Convention: one multiplication per `*`, one addition per `+` or `−`, one
//! division per `/`; square roots and trigonometric calls (`sin_cos`,
//! `atan2`) are counted apart; negations, comparisons and `abs` are not
//! counted. A dense 4 × 4 product costs 64 multiplications + 48 additions.

use std::cell::Cell;
use std::ops::{Add, Div, Mul, Neg, Sub};

use modik_geometry::JointKind;
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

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

/// The reference operations of one step of a configuration (see the
/// module docs).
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

const fn c(v: f64) -> Counted {
    Counted(v)
}

/// A 3-vector of counted numbers.
#[derive(Debug, Clone, Copy)]
struct V3([Counted; 3]);

impl V3 {
    fn from(v: &Vector3<f64>) -> Self {
        V3([c(v.x), c(v.y), c(v.z)])
    }
    fn value(&self) -> Vector3<f64> {
        Vector3::new(self.0[0].0, self.0[1].0, self.0[2].0)
    }
    fn zip(self, o: V3, f: impl Fn(Counted, Counted) -> Counted) -> V3 {
        V3([
            f(self.0[0], o.0[0]),
            f(self.0[1], o.0[1]),
            f(self.0[2], o.0[2]),
        ])
    }
    fn add(self, o: V3) -> V3 {
        self.zip(o, |a, b| a + b)
    }
    fn sub(self, o: V3) -> V3 {
        self.zip(o, |a, b| a - b)
    }
    fn scale(self, s: Counted) -> V3 {
        V3(self.0.map(|a| a * s))
    }
    fn dot(self, o: V3) -> Counted {
        self.0[0] * o.0[0] + self.0[1] * o.0[1] + self.0[2] * o.0[2]
    }
    fn cross(self, b: V3) -> V3 {
        let [x, y, z] = self.0;
        let [bx, by, bz] = b.0;
        V3([y * bz - z * by, z * bx - x * bz, x * by - y * bx])
    }
}

/// A dense `N × N` matrix of counted numbers.
#[derive(Debug, Clone, Copy)]
struct Dense<const N: usize>([[Counted; N]; N]);

impl<const N: usize> Dense<N> {
    /// The dense product: `N` multiplications and `N − 1` additions per entry.
    fn mul(&self, o: &Self) -> Self {
        Dense(std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                (1..N).fold(self.0[i][0] * o.0[0][j], |sum, k| {
                    sum + self.0[i][k] * o.0[k][j]
                })
            })
        }))
    }
    /// The product with a vector.
    fn apply(&self, v: [Counted; N]) -> [Counted; N] {
        std::array::from_fn(|i| {
            (1..N).fold(self.0[i][0] * v[0], |sum, k| sum + self.0[i][k] * v[k])
        })
    }
}

/// Subproblem 1 by its formula: `atan2(⟨ω, u'×v'⟩, ⟨u', v'⟩)`.
fn subproblem1_counted(axis: V3, u: V3, v: V3) -> Counted {
    let up = u.sub(axis.scale(axis.dot(u)));
    let vp = v.sub(axis.scale(axis.dot(v)));
    axis.dot(up.cross(vp)).atan2(up.dot(vp))
}

/// The rotation matrix about a coordinate axis from its sine and cosine.
fn elementary_rotation(index: usize, angle: Counted) -> Dense<3> {
    let (s, cos) = angle.sin_cos();
    let (i, j) = ((index + 1) % 3, (index + 2) % 3);
    let mut m = [[c(0.0); 3]; 3];
    m[index][index] = c(1.0);
    m[i][i] = cos;
    m[j][j] = cos;
    m[i][j] = -s;
    m[j][i] = s;
    Dense(m)
}

/// The reference IK step `p → q` about the origin on a step with two
/// solutions: `(θ_z, θ_x, d)`.
fn ik_step_counted(p: &Point3<f64>, q: &Point3<f64>) -> (f64, f64, Vector3<f64>) {
    let (p, q) = (V3::from(&p.coords), V3::from(&q.coords));
    let (a1, a2) = (V3::from(&Vector3::z()), V3::from(&Vector3::x()));
    let a3 = a1.cross(a2);
    let c12 = a1.dot(a2);
    let denominator = c12 * c12 - c(1.0);
    let alpha = (c12 * a2.dot(p) - a1.dot(q)) / denominator;
    let beta = (c12 * a1.dot(q) - a2.dot(p)) / denominator;
    let gamma_squared =
        (p.dot(p) - alpha * alpha - beta * beta - c(2.0) * alpha * beta * c12) / a3.dot(a3);
    let gamma = if gamma_squared > c(0.0) {
        gamma_squared.sqrt()
    } else {
        c(0.0)
    };
    let base = a1.scale(alpha).add(a2.scale(beta));
    let solve = |point: V3| {
        (
            subproblem1_counted(a1, point, q),
            subproblem1_counted(a2, p, point),
        )
    };
    let plus = solve(base.add(a3.scale(gamma)));
    let minus = solve(base.sub(a3.scale(gamma)));
    let magnitude = |(t1, t2): (Counted, Counted)| t1.abs() + t2.abs();
    let (theta_z, theta_x) = if magnitude(minus) < magnitude(plus) {
        minus
    } else {
        plus
    };
    let rotation = elementary_rotation(2, theta_z).mul(&elementary_rotation(0, theta_x));
    let d = q.sub(V3(rotation.apply(p.0)));
    (theta_z.0, theta_x.0, d.value())
}

/// The reference counts of one step, counted once.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct ReferenceOperations {
    /// The IK step (subproblem 2, the rotation and `d`).
    pub ik_step: OpCount,
    /// One joint's dense 4 × 4 product.
    pub prismatic_joint: OpCount,
    /// One joint's dense product and its sine and cosine.
    pub revolute_joint: OpCount,
    /// The product's action on the homogeneous tool point.
    pub tool_point: OpCount,
}

impl ReferenceOperations {
    /// Runs the counting formulations once.
    pub fn count() -> Self {
        let (p, q) = (Point3::new(0.5, 0.86, 0.3), Point3::new(0.49, 0.87, 0.31));
        let ik_step = counting(|| ik_step_counted(&p, &q)).1;
        let identity = Dense::<4>(std::array::from_fn(|i| {
            std::array::from_fn(|j| c(if i == j { 1.0 } else { 0.0 }))
        }));
        let product = counting(|| identity.mul(&identity)).1;
        let trigonometric = counting(|| c(0.0).sin_cos()).1;
        let tool_point = counting(|| identity.apply([c(0.0); 4])).1;
        Self {
            ik_step,
            prismatic_joint: product,
            revolute_joint: product + trigonometric,
            tool_point,
        }
    }

    /// The counts of one step of a chain with joints of `kinds`: the IK
    /// step, one product per joint after the first (whose transform starts
    /// the product) and the action on the tool point.
    pub fn step(&self, kinds: impl IntoIterator<Item = JointKind>) -> StepOperations {
        let mut forward_kinematics = OpCount::default();
        for (index, kind) in kinds.into_iter().enumerate() {
            let joint = match kind {
                JointKind::Revolute => self.revolute_joint,
                JointKind::Prismatic => self.prismatic_joint,
            };
            forward_kinematics = forward_kinematics
                + if index == 0 {
                    // The first transform is taken as it is: only its
                    // trigonometric call.
                    OpCount {
                        trigonometric: joint.trigonometric,
                        ..OpCount::default()
                    }
                } else {
                    joint
                };
        }
        forward_kinematics = forward_kinematics + self.tool_point;
        StepOperations {
            ik_step: self.ik_step,
            forward_kinematics,
            total: self.ik_step + forward_kinematics,
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::{Catalog, Configuration, ModularRobot, SimpleIkSettings, ik_step};
    use modik_geometry::{Chain, Pose};
    use modik_testkit::tol;

    /// The 4 × 4 homogeneous matrix of a pose, entries as given (not counted).
    fn homogeneous(pose: &Pose) -> Dense<4> {
        let m = pose.to_homogeneous();
        Dense(std::array::from_fn(|i| {
            std::array::from_fn(|j| c(m[(i, j)]))
        }))
    }

    /// The reference forward kinematics of `chain` at `q` applied to the
    /// origin of the tool frame: `T_1(q_1) ⋯ T_n(q_n) · last_from_tool`'s
    /// translation, by one dense product per joint and one action on the tool
    /// point (in the last joint frame).
    fn forward_kinematics_counted(chain: &Chain, q: &[f64]) -> Vector3<f64> {
        let mut product: Option<Dense<4>> = None;
        for (joint, &value) in chain.joints().iter().zip(q) {
            if joint.kind.rotates() {
                // The joint's closed-form transform needs its sine and cosine.
                let _ = c(value).sin_cos();
            }
            let link = homogeneous(&(joint.parent_from_joint * joint.motion(value)));
            product = Some(match product {
                None => link,
                Some(p) => p.mul(&link),
            });
        }
        let tool = chain.last_from_tool().translation.vector;
        let point = [c(tool.x), c(tool.y), c(tool.z), c(1.0)];
        let moved = match product {
            Some(p) => p.apply(point),
            None => point,
        };
        Vector3::new(moved[0].0, moved[1].0, moved[2].0)
    }

    #[test]
    fn the_reference_fk_computes_what_the_chain_computes_and_counts_what_step_says() {
        let catalog = Catalog::three_stage_robot();
        let reference = ReferenceOperations::count();
        for label in ["3-1-2", "1", "2-3"] {
            let configuration = Configuration::parse(&catalog, label).unwrap();
            let robot = ModularRobot::new(&catalog, &configuration).unwrap();
            let q: Vec<f64> = (0..robot.dof()).map(|j| 0.1 + 0.2 * j as f64).collect();
            let (point, count) = counting(|| forward_kinematics_counted(robot.chain(), &q));
            let direct = robot.chain().forward_kinematics(&q).translation.vector;
            assert!((point - direct).norm() <= tol::COMPOSE, "{label}");
            let kinds = robot.chain().joints().iter().map(|j| j.kind);
            assert_eq!(count, reference.step(kinds).forward_kinematics, "{label}");
        }
    }

    #[test]
    fn the_reference_ik_step_computes_what_ik_step_computes() {
        let (p, q) = (Point3::new(0.5, 0.86, 0.3), Point3::new(0.49, 0.87, 0.31));
        let (theta_z, theta_x, d) = ik_step_counted(&p, &q);
        let step = ik_step(&p, &q, None, &SimpleIkSettings::paper());
        assert!((theta_z - step.theta_z()).abs() <= tol::COMPOSE);
        assert!((theta_x - step.theta_x()).abs() <= tol::COMPOSE);
        assert!((d - step.translation()).norm() <= tol::COMPOSE);
    }

    #[test]
    fn a_dense_product_costs_64_multiplications_and_48_additions() {
        let count = ReferenceOperations::count().prismatic_joint;
        assert_eq!((count.multiplications, count.additions), (64, 48));
    }
}

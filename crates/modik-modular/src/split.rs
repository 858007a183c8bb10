//! Dividing a translation (or a rotation about one axis) among the joints
//! that can produce it, in proportion to their ranges and clamped to them.
//!
//! Paper: "the amount of rotation and translation is divided among the joints
//! in proportion with the total amount of movement the joint is capable of"
//! (Materials and methods); SPEC §4.

use modik_geometry::{Chain, JointKind, JointLimits, Pose};
use nalgebra::{Matrix3, Matrix3xX, Point3, Vector3};

/// Largest sine of the angle between two joint directions that still counts
/// as "the same axis": such joints share one component of the motion. Far
/// below any designed misalignment, far above the rounding of unit vectors
/// rotated a few thousand times.
pub(crate) const PARALLEL_AXIS_SINE: f64 = 1e-9;

const PARALLEL_AXIS_SINE_SQUARED: f64 = PARALLEL_AXIS_SINE * PARALLEL_AXIS_SINE;

/// Singular values of the direction matrix at or below this are treated as
/// zero in the least-squares fallback (directions are unit vectors, so the
/// largest singular value is at least 1).
const DIRECTION_RANK_TOL: f64 = 1e-12;

/// Largest |⟨u_a, u_b⟩| of two distinct unit directions that still counts as
/// orthogonal: a few ulps, what rotating orthogonal axes by the same rotation
/// leaves. Treating such directions as orthonormal changes a component by at
/// most this times the target's size (≈ 1e-15 relative), far below any
/// tolerance on a path.
const ORTHOGONAL_DOT: f64 = 8.0 * f64::EPSILON;

/// Smallest Gram determinant (the squared volume spanned by the unit
/// directions, in [0, 1]) for which the normal equations are solved.
/// Above it the smallest singular value of the directions is at
/// least √(1e-12 / 9) ≈ 3e-7, far above [`DIRECTION_RANK_TOL`], so both
/// solvers give the same least-squares components; below it the SVD decides
/// the rank.
const GRAM_DETERMINANT_TOL: f64 = 1e-12;

/// A joint as pushed: where it moves and how far it may.
#[derive(Debug, Clone, Copy)]
struct Entry {
    joint: usize,
    /// Unit world direction.
    direction: Vector3<f64>,
    /// Room for the increment s: `value + s` must stay within the range.
    lo: f64,
    hi: f64,
}

#[derive(Debug, Clone, Copy)]
struct Member {
    joint: usize,
    group: usize,
    /// +1 or −1: the joint's direction relative to its group's.
    sign: f64,
    /// Bounds of the contribution along the group direction.
    lo: f64,
    hi: f64,
    contribution: f64,
    active: bool,
}

/// Reusable scratch space for one division per step, allocation-free after
/// the first steps.
#[derive(Debug, Clone, Default)]
pub(crate) struct Splitter {
    entries: Vec<Entry>,
    members: Vec<Member>,
    groups: Vec<Vector3<f64>>,
    coefficients: Vec<f64>,
}

impl Splitter {
    pub(crate) fn clear(&mut self) {
        self.entries.clear();
    }

    /// Adds chain joint `joint`, currently at `value`, moving along (or
    /// about) the unit world direction `direction`.
    pub(crate) fn push(
        &mut self,
        joint: usize,
        direction: Vector3<f64>,
        limits: Option<JointLimits>,
        value: f64,
    ) {
        let (lo, hi) = limits.map_or((f64::NEG_INFINITY, f64::INFINITY), |l| {
            (l.lower - value, l.upper - value)
        });
        self.entries.push(Entry {
            joint,
            direction,
            lo,
            hi,
        });
    }

    /// Moves the prismatic joints of `q` so that the tool of `chain` goes
    /// from where it is at `q` towards `goal`: their world directions at `q`,
    /// `goal − x` shared per direction in proportion to the ranges and
    /// clamped. A prismatic joint translates everything after it and turns
    /// nothing, so the tool reaches `x + Σ_j s_j w_j` exactly; returns that
    /// point and whether a range cut an increment. `frames` and `increments`
    /// are scratch space of one entry per joint.
    pub(crate) fn translate(
        &mut self,
        chain: &Chain,
        q: &mut [f64],
        goal: &Point3<f64>,
        frames: &mut [Pose],
        increments: &mut [f64],
    ) -> (Point3<f64>, bool) {
        let from = chain.joint_frames_into(q, frames).translation.vector;
        self.clear();
        for (j, joint) in chain.joints().iter().enumerate() {
            if joint.kind == JointKind::Prismatic {
                self.push(j, chain.world_axis(j, &frames[j]), joint.limits, q[j]);
            }
        }
        increments.iter_mut().for_each(|v| *v = 0.0);
        let clamped = self.split_vector(&(goal.coords - from), increments);
        let reached = from + self.shift(increments);
        for (value, inc) in q.iter_mut().zip(increments.iter()) {
            *value += inc;
        }
        (reached.into(), clamped)
    }

    /// `Σ_j s_j w_j` over the pushed joints, with increments `s_j` from
    /// `increments` (indexed by joint), m.
    #[inline]
    pub(crate) fn shift(&self, increments: &[f64]) -> Vector3<f64> {
        let mut shift = Vector3::zeros();
        for e in &self.entries {
            shift += e.direction * increments[e.joint];
        }
        shift
    }

    /// Sorts the pushed joints into groups of parallel directions (one
    /// shared component each) with each joint's sense in its group.
    fn group(&mut self) {
        self.members.clear();
        self.groups.clear();
        for e in &self.entries {
            // The direction's group and its sense in it, from the one pass
            // over the groups (a new direction starts its own group, sense +1).
            let found = self.groups.iter().enumerate().find_map(|(g, d)| {
                (d.cross(&e.direction).norm_squared() <= PARALLEL_AXIS_SINE_SQUARED).then(|| {
                    (
                        g,
                        if d.dot(&e.direction) >= 0.0 {
                            1.0
                        } else {
                            -1.0
                        },
                    )
                })
            });
            let (group, sign) = found.unwrap_or_else(|| {
                self.groups.push(e.direction);
                (self.groups.len() - 1, 1.0)
            });
            let (lo, hi) = if sign > 0.0 {
                (e.lo, e.hi)
            } else {
                (-e.hi, -e.lo)
            };
            self.members.push(Member {
                joint: e.joint,
                group,
                sign,
                lo,
                hi,
                contribution: 0.0,
                active: true,
            });
        }
    }

    /// Divides `target` among the pushed joints: least-squares components
    /// along the distinct directions, each shared by the joints along it.
    /// Writes each joint's increment into `out[joint]`; returns whether a
    /// range cut an increment.
    pub(crate) fn split_vector(&mut self, target: &Vector3<f64>, out: &mut [f64]) -> bool {
        if self.entries.is_empty() {
            return false;
        }
        // Up to three independent directions (the common case): every joint
        // is its own group, so its share is its component, clamped. This is
        // what the grouping below computes, without building the groups.
        if self.entries.len() <= 3 {
            let direction = |a: usize| {
                self.entries
                    .get(a)
                    .map_or_else(Vector3::zeros, |e| e.direction)
            };
            let directions = [direction(0), direction(1), direction(2)];
            if let Some(c) = independent_components(&directions, self.entries.len(), target) {
                let mut clamped = false;
                for (e, &c) in self.entries.iter().zip(&c) {
                    let granted = c.clamp(e.lo, e.hi);
                    clamped |= granted != c;
                    out[e.joint] = granted;
                }
                return clamped;
            }
        }
        self.group();
        self.solve_components(target);
        let mut clamped = false;
        for group in 0..self.groups.len() {
            clamped |= self.distribute(group, self.coefficients[group]);
        }
        self.write(out);
        clamped
    }

    /// Divides a rotation `amount` about `axis` among the pushed joints, all
    /// of which must be parallel to `axis`.
    pub(crate) fn split_scalar(
        &mut self,
        axis: &Vector3<f64>,
        amount: f64,
        out: &mut [f64],
    ) -> bool {
        self.group();
        let Some(first) = self.groups.first() else {
            return false;
        };
        debug_assert_eq!(self.groups.len(), 1, "rotation joints must be parallel");
        let along = if first.dot(axis) >= 0.0 {
            amount
        } else {
            -amount
        };
        let clamped = self.distribute(0, along);
        self.write(out);
        clamped
    }

    fn write(&self, out: &mut [f64]) {
        for m in &self.members {
            out[m.joint] = m.sign * m.contribution;
        }
    }

    /// Least-squares `c` with `Σ_g c_g u_g ≈ target` along the groups'
    /// directions, minimum-norm when they do not span space:
    /// [`independent_components`] for up to three independent directions,
    /// `c = Uᵀ (U Uᵀ)⁻¹ t` (the pseudo-inverse of a full-rank `U`) for more
    /// that span space, the SVD's minimum-norm solution otherwise.
    fn solve_components(&mut self, target: &Vector3<f64>) {
        let g = self.groups.len();
        self.coefficients.clear();
        if g <= 3 {
            let mut directions = [Vector3::zeros(); 3];
            directions[..g].copy_from_slice(&self.groups);
            if let Some(c) = independent_components(&directions, g, target) {
                self.coefficients.extend(c.iter().take(g));
                return;
            }
        } else {
            // More directions than dimensions. When they span space (the
            // determinant bound gives σ_min(U) ≥ 1e-6 / g, far above
            // DIRECTION_RANK_TOL) the SVD's solution is U^T (U U^T)^-1 t.
            let outer: Matrix3<f64> = self.groups.iter().map(|u| u * u.transpose()).sum();
            if outer.determinant() > GRAM_DETERMINANT_TOL
                && let Some(cholesky) = outer.cholesky()
            {
                let y = cholesky.solve(target);
                self.coefficients
                    .extend(self.groups.iter().map(|u| u.dot(&y)));
                return;
            }
        }
        let directions = Matrix3xX::from_columns(&self.groups);
        let c = directions
            .svd(true, true)
            .solve(target, DIRECTION_RANK_TOL)
            .unwrap_or_else(|_| nalgebra::DVector::zeros(g));
        self.coefficients.extend(c.iter());
    }

    /// Shares `amount` among the members of `group` in proportion to their
    /// ranges (equally if any is unlimited), clamping each and handing what
    /// a clamped member cannot take to the others. Returns whether any
    /// member was clamped.
    fn distribute(&mut self, group: usize, amount: f64) -> bool {
        if amount == 0.0 {
            return false;
        }
        let in_group = |m: &Member| m.group == group;
        let mut members = self.members.iter_mut().filter(|m| in_group(m));
        if let (Some(only), None) = (members.next(), members.next()) {
            only.contribution = amount.clamp(only.lo, only.hi);
            return only.contribution != amount;
        }
        let all_limited = self
            .members
            .iter()
            .filter(|m| in_group(m))
            .all(|m| m.lo.is_finite() && m.hi.is_finite());
        let weight = |m: &Member| if all_limited { m.hi - m.lo } else { 1.0 };
        let mut remaining = amount;
        let mut clamped = false;
        let rounds = self.members.iter().filter(|m| in_group(m)).count();
        for _ in 0..rounds {
            let total: f64 = self
                .members
                .iter()
                .filter(|m| in_group(m) && m.active)
                .map(weight)
                .sum();
            if remaining == 0.0 || total <= 0.0 {
                break;
            }
            let mut hit = false;
            let mut spent = 0.0;
            for m in self.members.iter_mut().filter(|m| in_group(m) && m.active) {
                let wanted = m.contribution + remaining * weight(m) / total;
                let granted = wanted.clamp(m.lo, m.hi);
                if granted != wanted {
                    hit = true;
                    m.active = false;
                }
                spent += granted - m.contribution;
                m.contribution = granted;
            }
            remaining -= spent;
            clamped |= hit;
            if !hit {
                break;
            }
        }
        clamped
    }
}

/// Least-squares components `c` with `Σ_a c_a u_a ≈ target` along up to
/// three unit directions, when they are independent: the projections for
/// orthonormal directions (prismatic joints that are turned together, or
/// none turned), the normal equations for others whose Gram
/// determinant exceeds [`GRAM_DETERMINANT_TOL`]. `None` for directions that
/// are parallel or coplanar to rounding, which need the grouping and the SVD.
#[inline(always)]
fn independent_components(
    directions: &[Vector3<f64>; 3],
    g: usize,
    target: &Vector3<f64>,
) -> Option<[f64; 3]> {
    debug_assert!(g <= 3, "at most three directions");
    debug_assert!(
        directions[g..].iter().all(|d| *d == Vector3::zeros()),
        "the missing directions are zero"
    );
    let [u0, u1, u2] = *directions;
    let rhs = Vector3::new(u0.dot(target), u1.dot(target), u2.dot(target));
    // Off-diagonal Gram entries (0 for missing directions). Unit directions
    // are unit to rounding, so the diagonal is 1 and only these decide
    // orthonormality.
    let (d01, d02, d12) = (u0.dot(&u1), u0.dot(&u2), u1.dot(&u2));
    if d01.abs() <= ORTHOGONAL_DOT && d02.abs() <= ORTHOGONAL_DOT && d12.abs() <= ORTHOGONAL_DOT {
        return Some(rhs.into());
    }
    // Missing directions get a unit diagonal, so the padded Gram matrix has
    // the determinant of the g × g one.
    let diagonal = |a: usize, u: &Vector3<f64>| if a < g { u.norm_squared() } else { 1.0 };
    let (d00, d11, d22) = (diagonal(0, &u0), diagonal(1, &u1), diagonal(2, &u2));
    // The symmetric Gram matrix's cofactors, hence its determinant and
    // adjugate: G⁻¹ = adj(G) / det(G).
    let c00 = d11 * d22 - d12 * d12;
    let c01 = d02 * d12 - d01 * d22;
    let c02 = d01 * d12 - d02 * d11;
    let c11 = d00 * d22 - d02 * d02;
    let c12 = d01 * d02 - d00 * d12;
    let c22 = d00 * d11 - d01 * d01;
    let determinant = d00 * c00 + d01 * c01 + d02 * c02;
    // Only well-separated directions: directions that are coplanar in exact
    // arithmetic (prismatic joints on either side of a rotation) leave a
    // Gram determinant of round-off size, on which the normal equations
    // give meaningless components. Above the bound the closed-form 3 × 3
    // solve by the adjugate has the same κ(G)·ε error bound as a Cholesky
    // solve, at a fraction of the cost (one division).
    if determinant > GRAM_DETERMINANT_TOL {
        let scale = 1.0 / determinant;
        return Some([
            (c00 * rhs.x + c01 * rhs.y + c02 * rhs.z) * scale,
            (c01 * rhs.x + c11 * rhs.y + c12 * rhs.z) * scale,
            (c02 * rhs.x + c12 * rhs.y + c22 * rhs.z) * scale,
        ]);
    }
    None
}

/// `value` clamped so that `current + value` stays within `limits`, and
/// whether it was cut.
pub(crate) fn clamp_increment(
    value: f64,
    limits: Option<JointLimits>,
    current: f64,
) -> (f64, bool) {
    match limits {
        None => (value, false),
        Some(l) => {
            let granted = value.clamp(l.lower - current, l.upper - current);
            (granted, granted != value)
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use modik_testkit::tol;

    fn limits(lower: f64, upper: f64) -> Option<JointLimits> {
        Some(JointLimits { lower, upper })
    }

    #[test]
    fn parallel_joints_share_in_proportion_to_their_ranges() {
        let mut s = Splitter::default();
        s.push(0, Vector3::x(), limits(0.0, 1.0), 0.0);
        s.push(1, Vector3::x(), limits(0.0, 0.15), 0.0);
        s.push(2, Vector3::z(), limits(0.0, 0.15), 0.0);
        let mut out = [0.0; 3];
        let clamped = s.split_vector(&Vector3::new(0.23, 0.0, 0.01), &mut out);
        assert!(!clamped);
        assert!((out[0] - 0.2).abs() <= tol::COMPOSE);
        assert!((out[1] - 0.03).abs() <= tol::COMPOSE);
        assert!((out[2] - 0.01).abs() <= tol::COMPOSE);
    }

    /// Three directions coplanar in exact arithmetic, as in the three-stage
    /// robot's (1-3-2): a slide along x, then a rotation about y, then slides
    /// along the rotated x and z. Every joint order gives the same motion, the
    /// in-plane part of the target, with minimum-norm components — at every
    /// angle, including those where round-off leaves a tiny positive Gram
    /// determinant on which Cholesky would succeed with meaningless values.
    #[test]
    fn coplanar_directions_give_the_same_motion_in_every_order() {
        let target = Vector3::new(0.3, 0.2, 0.1);
        for step in 1..60 {
            let turn = nalgebra::UnitQuaternion::from_axis_angle(
                &Vector3::y_axis(),
                0.05 * f64::from(step),
            );
            let directions = [Vector3::x(), turn * Vector3::x(), turn * Vector3::z()];
            for order in [[0, 1, 2], [2, 0, 1], [1, 2, 0]] {
                let mut s = Splitter::default();
                for (joint, &d) in order.iter().enumerate() {
                    s.push(joint, directions[d], None, 0.0);
                }
                let mut out = [0.0; 3];
                s.split_vector(&target, &mut out);
                let motion: Vector3<f64> = order
                    .iter()
                    .zip(&out)
                    .map(|(&d, &c)| directions[d] * c)
                    .sum();
                assert!(
                    (motion - Vector3::new(0.3, 0.0, 0.1)).norm() <= tol::COMPOSE,
                    "step {step}, order {order:?}: {motion}"
                );
                let norm = out.iter().map(|c| c * c).sum::<f64>().sqrt();
                assert!(
                    norm < 1.0,
                    "step {step}: components {out:?} are not the minimum-norm ones"
                );
            }
        }
    }

    #[test]
    fn a_clamped_joint_hands_its_excess_to_the_others() {
        let mut s = Splitter::default();
        s.push(0, Vector3::x(), limits(0.0, 1.0), 0.0);
        s.push(1, Vector3::x(), limits(0.0, 0.15), 0.14);
        let mut out = [0.0; 2];
        assert!(s.split_vector(&Vector3::new(0.115, 0.0, 0.0), &mut out));
        assert!((out[1] - 0.01).abs() <= tol::COMPOSE);
        assert!((out[0] - 0.105).abs() <= tol::COMPOSE);
    }

    #[test]
    fn what_no_joint_can_take_is_left_over() {
        let mut s = Splitter::default();
        s.push(0, Vector3::z(), limits(0.0, 0.15), 0.0);
        let mut out = [0.0; 1];
        assert!(s.split_vector(&Vector3::new(0.0, 0.0, -0.01), &mut out));
        assert_eq!(out[0], 0.0);
    }

    #[test]
    fn antiparallel_joints_move_in_opposite_senses() {
        let mut s = Splitter::default();
        s.push(0, Vector3::y(), None, 0.0);
        s.push(1, -Vector3::y(), None, 0.0);
        let mut out = [0.0; 2];
        s.split_vector(&Vector3::new(0.0, 0.2, 0.0), &mut out);
        assert!((out[0] - 0.1).abs() <= tol::COMPOSE);
        assert!((out[1] + 0.1).abs() <= tol::COMPOSE);
    }

    /// The SVD's minimum-norm least-squares components of `target` along
    /// `directions`, the reference the fast paths must equal.
    fn svd_components(directions: &[Vector3<f64>], target: &Vector3<f64>) -> Vec<f64> {
        Matrix3xX::from_columns(directions)
            .svd(true, true)
            .solve(target, DIRECTION_RANK_TOL)
            .unwrap()
            .iter()
            .copied()
            .collect()
    }

    fn split_unlimited(directions: &[Vector3<f64>], target: &Vector3<f64>) -> Vec<f64> {
        let mut s = Splitter::default();
        for (j, d) in directions.iter().enumerate() {
            s.push(j, *d, None, 0.0);
        }
        let mut out = vec![0.0; directions.len()];
        s.split_vector(target, &mut out);
        out
    }

    #[test]
    fn more_than_three_directions_take_the_minimum_norm_solution() {
        let turn = nalgebra::UnitQuaternion::from_euler_angles(0.3, -0.2, 0.7);
        let target = Vector3::new(0.3, -0.2, 0.1);
        let spanning = [
            Vector3::x(),
            Vector3::y(),
            Vector3::z(),
            Vector3::new(1.0, 1.0, 0.0).normalize(),
            turn * Vector3::z(),
        ];
        // Four directions in the plane z = 0: rank 2, the SVD fallback.
        let planar = [
            Vector3::x(),
            Vector3::y(),
            Vector3::new(1.0, 1.0, 0.0).normalize(),
            Vector3::new(1.0, -2.0, 0.0).normalize(),
        ];
        for directions in [&spanning[..4], &spanning[..], &planar[..]] {
            let out = split_unlimited(directions, &target);
            let reference = svd_components(directions, &target);
            for (c, r) in out.iter().zip(&reference) {
                assert!((c - r).abs() <= tol::COMPOSE, "{out:?} vs {reference:?}");
            }
        }
    }

    /// Orthonormal directions turned together take the projections; others
    /// take the normal equations: both equal the SVD's components.
    #[test]
    fn up_to_three_directions_take_the_least_squares_solution() {
        let turn = nalgebra::UnitQuaternion::from_euler_angles(0.3, -0.2, 0.7);
        let target = Vector3::new(0.3, -0.2, 0.1);
        let turned = [
            turn * Vector3::x(),
            turn * Vector3::y(),
            turn * Vector3::z(),
        ];
        let mixed = [Vector3::x(), turn * Vector3::y(), turn * Vector3::z()];
        let two = [Vector3::x(), turn * Vector3::y()];
        for directions in [&turned[..], &mixed[..], &two[..]] {
            let out = split_unlimited(directions, &target);
            let reference = svd_components(directions, &target);
            for (c, r) in out.iter().zip(&reference) {
                assert!((c - r).abs() <= tol::COMPOSE, "{out:?} vs {reference:?}");
            }
        }
    }

    #[test]
    fn a_scalar_rotation_is_shared_about_the_axis() {
        let mut s = Splitter::default();
        s.push(0, -Vector3::y(), limits(0.0, 1.0), 0.5);
        let mut out = [0.0; 1];
        assert!(!s.split_scalar(&Vector3::y(), 0.2, &mut out));
        assert!((out[0] + 0.2).abs() <= tol::COMPOSE);
    }

    #[test]
    fn an_increment_is_clamped_to_the_room_left() {
        let (granted, cut) = clamp_increment(0.3, limits(0.0, 1.0), 0.75);
        assert_eq!((granted, cut), (0.25, true));
        assert_eq!(clamp_increment(-0.3, None, 0.8), (-0.3, false));
    }
}

//! Dividing a translation (or a rotation about one axis) among the joints
//! that can produce it, in proportion to their ranges and clamped to them.
//!
//! Paper: "the amount of rotation and translation is divided among the joints
//! in proportion with the total amount of movement the joint is capable of"
//! (Materials and methods); SPEC §4.
//!
//! A translation is divided in two stages: joints along parallel directions
//! form a group sharing one component (in proportion to their ranges,
//! clamped), and the groups' components are the minimum-norm least-squares
//! solution of `Σ_g c_g u_g ≈ t`, by one method for every case
//! ([`least_squares_components`]):
//!
//! | group directions                          | rank r | components                                 |
//! |-------------------------------------------|--------|--------------------------------------------|
//! | none                                      | 0      | none                                       |
//! | 1–3 independent (orthonormal or not)      | g      | the least-squares ones (exact when r = 3)   |
//! | coplanar, collinear, or more than three   | < g    | the minimum-norm least-squares ones        |
//!
//! The search's equivalence of reordered prismatic runs relies on the first
//! row for orthonormal directions: there `Q = U` to rounding and `c = Uᵀ t`,
//! whatever the joints' order.

use modik_geometry::{Chain, JointLimits, Pose};
use nalgebra::{Matrix3, Point3, Vector3};

/// Largest sine of the angle between two joint directions that still counts
/// as "the same axis": such joints share one component of the motion. Far
/// below any designed misalignment, far above the rounding of unit vectors
/// rotated a few thousand times.
pub(crate) const PARALLEL_AXIS_SINE: f64 = 1e-9;

const PARALLEL_AXIS_SINE_SQUARED: f64 = PARALLEL_AXIS_SINE * PARALLEL_AXIS_SINE;

/// Smallest part of a group direction outside the span of the directions
/// before it (directions are unit vectors, so this is the sine of its angle
/// to that span) for it to add a dimension. A direction closer to the span
/// could move the tool out of it only with increments 10⁶ times the motion:
/// it counts as in the span. This also bounds the condition number of the
/// normal matrix `B Bᵀ` by about 10¹², so it is safely invertible.
const RANK_SINE: f64 = 1e-6;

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
    components: Vec<f64>,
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
    /// nothing, so the tool reaches `x + Σ_j s_j w_j` in exact arithmetic;
    /// returns where the chain's forward kinematics puts it at the new joint
    /// values, and whether a range cut an increment. `frames` and
    /// `increments` are scratch space of one entry per joint.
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
            if joint.kind.translates() {
                self.push(j, chain.world_axis(j, &frames[j]), joint.limits, q[j]);
            }
        }
        increments.iter_mut().for_each(|v| *v = 0.0);
        let clamped = self.split_vector(&(goal.coords - from), increments);
        for (value, inc) in q.iter_mut().zip(increments.iter()) {
            *value += inc;
        }
        // The tool where the chain puts it at the new joint values, not the
        // predicted `from + Σ s_j w_j`: the two differ by the round-off of
        // the joint values, which an ill-conditioned split makes large (two
        // slides turned nearly parallel take opposite increments of 1e8 m).
        let reached = chain.forward_kinematics(q).translation.vector;
        (reached.into(), clamped)
    }

    /// Sorts the pushed joints into groups of parallel directions (one
    /// shared component each) with each joint's sense in its group.
    fn group(&mut self) {
        self.members.clear();
        self.groups.clear();
        for index in 0..self.entries.len() {
            let e = self.entries[index];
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
            self.add_member(&e, group, sign);
        }
    }

    /// Adds `entry` to `group`, moving in the group direction's sense when
    /// `sign` is +1 and against it when −1.
    fn add_member(&mut self, entry: &Entry, group: usize, sign: f64) {
        let (lo, hi) = if sign > 0.0 {
            (entry.lo, entry.hi)
        } else {
            (-entry.hi, -entry.lo)
        };
        self.members.push(Member {
            joint: entry.joint,
            group,
            sign,
            lo,
            hi,
            contribution: 0.0,
            active: true,
        });
    }

    /// Divides `target` among the pushed joints: least-squares components
    /// along the distinct directions, each shared by the joints along it.
    /// Writes each joint's increment into `out[joint]`; returns whether a
    /// range cut an increment.
    pub(crate) fn split_vector(&mut self, target: &Vector3<f64>, out: &mut [f64]) -> bool {
        if self.entries.is_empty() {
            return false;
        }
        self.group();
        least_squares_components(&self.groups, target, &mut self.components);
        let mut clamped = false;
        for group in 0..self.groups.len() {
            clamped |= self.distribute(group, self.components[group]);
        }
        self.write(out);
        clamped
    }

    /// Divides a rotation `amount` about `axis` among the pushed joints, all
    /// of which turn about `axis` (to the caller's tolerance): one group,
    /// each joint in its sense about `axis`.
    pub(crate) fn split_scalar(
        &mut self,
        axis: &Vector3<f64>,
        amount: f64,
        out: &mut [f64],
    ) -> bool {
        if self.entries.is_empty() {
            return false;
        }
        self.members.clear();
        self.groups.clear();
        self.groups.push(*axis);
        for index in 0..self.entries.len() {
            let entry = self.entries[index];
            let sign = if entry.direction.dot(axis) >= 0.0 {
                1.0
            } else {
                -1.0
            };
            self.add_member(&entry, 0, sign);
        }
        let clamped = self.distribute(0, amount);
        self.write(out);
        clamped
    }

    fn write(&self, out: &mut [f64]) {
        for m in &self.members {
            out[m.joint] = m.sign * m.contribution;
        }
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

/// Writes into `components` the minimum-norm least-squares `c` with
/// `Σ_g c_g u_g ≈ t` along unit directions `u_g` (the module's case table):
///
/// ```text
/// Q = (q_1 … q_r)   orthonormal basis of span{u_g} by Gram–Schmidt in order;
///                   a direction less than RANK_SINE out of the span so far adds none
/// B = Qᵀ U          r × g, full row rank
/// c = Uᵀ y,  y = Q z,  (B Bᵀ) z = Qᵀ t
/// ```
///
/// `c = Bᵀ (B Bᵀ)⁻¹ Qᵀ t` is the pseudo-inverse solution: it lies in the row
/// space of `U` and makes `U c` the projection of `t` onto the span.
fn least_squares_components(
    directions: &[Vector3<f64>],
    target: &Vector3<f64>,
    components: &mut Vec<f64>,
) {
    let mut basis = [Vector3::zeros(); 3];
    let mut rank = 0;
    for u in directions {
        if rank == 3 {
            break;
        }
        let mut outside = *u;
        for q in &basis[..rank] {
            outside -= q * q.dot(&outside);
        }
        let norm = outside.norm();
        if norm > RANK_SINE {
            basis[rank] = outside / norm;
            rank += 1;
        }
    }
    // B = Qᵀ U, then B Bᵀ padded with the identity beyond the rank (so z is
    // zero there).
    let mut normal = Matrix3::identity();
    for a in 0..rank {
        for b in 0..rank {
            normal[(a, b)] = 0.0;
        }
    }
    for u in directions {
        let column = Vector3::from_fn(|a, _| if a < rank { basis[a].dot(u) } else { 0.0 });
        for a in 0..rank {
            for b in 0..rank {
                normal[(a, b)] += column[a] * column[b];
            }
        }
    }
    let rhs = Vector3::from_fn(|a, _| if a < rank { basis[a].dot(target) } else { 0.0 });
    // RANK_SINE keeps B Bᵀ invertible; no inverse means no motion.
    let z = normal
        .try_inverse()
        .map_or_else(Vector3::zeros, |inverse| inverse * rhs);
    let y: Vector3<f64> = (0..rank).map(|a| basis[a] * z[a]).sum();
    components.clear();
    components.extend(directions.iter().map(|u| u.dot(&y)));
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
    /// `directions` (singular values below 1e-12 as zero), the reference.
    fn svd_components(directions: &[Vector3<f64>], target: &Vector3<f64>) -> Vec<f64> {
        nalgebra::Matrix3xX::from_columns(directions)
            .svd(true, true)
            .solve(target, 1e-12)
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

    /// docs/bad-input.md, revolute axes a hair apart on a planar
    /// path: two revolute axes 1e-9 apart (each within the planar
    /// method's tolerance of the normal) are two groups of the translation
    /// split, but one rotation: shared, no assertion.
    #[test]
    fn nearly_parallel_rotation_axes_share_one_rotation() {
        let tilted = Vector3::new(1.5e-9, 1.0, 0.0).normalize();
        let mut s = Splitter::default();
        s.push(0, Vector3::y(), limits(-1.0, 1.0), 0.0);
        s.push(1, -tilted, limits(-1.0, 1.0), 0.0);
        let mut out = [0.0; 2];
        assert!(!s.split_scalar(&Vector3::y(), 0.2, &mut out));
        assert!((out[0] - 0.1).abs() <= tol::COMPOSE, "{out:?}");
        assert!((out[1] + 0.1).abs() <= tol::COMPOSE, "{out:?}");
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

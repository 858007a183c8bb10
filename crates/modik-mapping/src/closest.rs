//! The exact tracker: any chain through any sequence of position targets,
//! joint ranges enforced, the closest reachable point where a target is out
//! of reach.

use std::ops::ControlFlow;

use modik_geometry::{Chain, Joint, JointLimits, MAX_TRANSLATION_M};
use nalgebra::{DMatrix, Matrix3, Matrix6xX, Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::settings::LimitPolicy;
use crate::step::{Gram, positive};
use crate::svd::{SvdKind, svd};
use crate::task::check_start;
use crate::track::check_limits;

/// Settings of [`track_closest`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClosestSettings {
    /// A target is reached when `|x − p(q)| <` this, m.
    pub position_tol_m: f64,
    /// Linear steps allowed per sample (accepted or rejected).
    pub max_iterations: usize,
}

impl ClosestSettings {
    /// 1 nm, the reach tolerance of the search (SPEC §6's Newton tolerance),
    /// and 50 steps per sample.
    pub fn reference() -> Self {
        Self {
            position_tol_m: 1e-9,
            max_iterations: 50,
        }
    }

    /// Checks the numbers.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for a tolerance that is not positive and
    /// finite, or no iterations.
    pub fn validate(&self) -> Result<()> {
        positive("closest.position_tol_m", self.position_tol_m)?;
        if self.max_iterations == 0 {
            return Err(Error::InvalidSetting {
                what: "closest.max_iterations",
                value: 0.0,
            });
        }
        Ok(())
    }
}

/// How a sample ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SampleStatus {
    /// The target was reached to the tolerance.
    Reached,
    /// No step within the ranges brings the tool closer: `q` is a local
    /// minimiser of the distance to the target (the target is out of reach
    /// from here).
    Closest,
    /// The iteration limit ended the sample before either: the error is
    /// still that of the reported joint values.
    IterationLimit,
}

/// One sample of a [`ClosestTrack`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClosestSample {
    /// `|x_k − p(q_k)|`, m.
    pub error_m: f64,
    /// Linear steps taken (accepted and rejected).
    pub iterations: usize,
    /// How the sample ended.
    pub status: SampleStatus,
    /// Joints held at an end of their range by the last step.
    pub held_joints: usize,
    /// Smallest singular value of the 3 × n position Jacobian at `q_k`
    /// (the `min(3, n)`-th; 0 for a chain without joints), m or 1; NaN
    /// until the run is complete ([`track_closest_while`]).
    pub sigma_min: f64,
}

/// A joint trajectory from [`track_closest`]: the joint values, the tool
/// positions they reach and how each sample ended.
#[derive(Debug, Clone, PartialEq)]
pub struct ClosestTrack {
    dof: usize,
    joints: Vec<f64>,
    achieved_m: Vec<Point3<f64>>,
    samples: Vec<ClosestSample>,
}

impl ClosestTrack {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether there are no samples (never, for a successful track).
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The joint values of every sample, sample-major.
    pub fn joint_values(&self) -> &[f64] {
        &self.joints
    }

    /// The joint values `q_k` of sample `k`.
    ///
    /// # Panics
    /// If `k >= self.len()`.
    #[track_caller]
    pub fn joints(&self, k: usize) -> &[f64] {
        &self.joints[k * self.dof..(k + 1) * self.dof]
    }

    /// The tool positions `p(q_k)`, m.
    pub fn achieved_m(&self) -> &[Point3<f64>] {
        &self.achieved_m
    }

    /// How each sample ended.
    pub fn samples(&self) -> &[ClosestSample] {
        &self.samples
    }

    /// The samples left off their target while a joint was held at an end
    /// of its range: those where a range limited the motion.
    pub fn limited_samples(&self) -> Vec<usize> {
        self.samples
            .iter()
            .enumerate()
            .filter(|(_, s)| s.held_joints > 0 && s.status != SampleStatus::Reached)
            .map(|(k, _)| k)
            .collect()
    }
}

/// Smallest relative decrease of the error that still counts as progress:
/// below it the distance has converged to round-off of the forward
/// kinematics (a few ε of the tool's distance from the base).
const PROGRESS_RATIO: f64 = 1e-12;

/// Damping `μ` (relative to the mean diagonal of the normal matrix) taken
/// when the undamped step fails: small enough that a regular step is still
/// Newton's to 1e-9, large enough to make a rank-deficient system definite.
const FIRST_DAMPING: f64 = 1e-9;

/// Ratio by which a rejected step raises the damping and an accepted one
/// lowers it (Levenberg–Marquardt).
const DAMPING_FACTOR: f64 = 10.0;

/// Largest damping tried before a sample is declared stationary: the step
/// is then about `1e-6` of a gradient step, and still does not bring the
/// tool closer.
const MAX_DAMPING: f64 = 1e6;

/// Relative damping of the first step when a sample that the step budget
/// ended is descended again ([`Solver::descend_again`]): steps about a
/// hundredth of Newton's along directions of singular value below a tenth
/// of the typical one.
const RETRY_DAMPING: f64 = 1e-2;

/// Largest cosine between the error and the reachable directions at which a
/// sample counts as stationary: the distance can then still fall by about
/// `c² |e|`, ≈ 1e-12 of the error.
const STATIONARY_COSINE: f64 = 1e-6;

/// Largest turn of a revolute joint in one linear step, rad (half a turn): a
/// longer step says nothing its first-order model can vouch for (a turn by
/// θ and by θ + 2πk is one pose). A step that would turn a joint further is
/// scaled down as a whole, keeping its direction; without this a joint
/// whose column is tiny (its lever arm 1e-154 m) was turned by 1e154 rad,
/// and the costs built from the joint motion overflowed.
const MAX_REVOLUTE_STEP_RAD: f64 = std::f64::consts::PI;

/// How far a revolute joint is nudged off a stall, rad: far enough that its
/// column leaves the error's normal plane by a measurable amount (the
/// error's decrease is then first order, about this times the lever arm),
/// small enough to stay on the same branch of the path.
const NUDGE_RAD: f64 = 1e-3;

/// Smallest relative decrease of the error for which a nudged descent
/// replaces the stall.
const NUDGE_GAIN: f64 = 1e-9;

/// Tracks `targets` with the tool of `chain`, from `q_start`, each sample
/// warm-started from the previous one, the first one included: the closest
/// point the chain can reach within its joint ranges, found by a bounded
/// Levenberg–Marquardt iteration on `½ |x_k − p(q)|²`:
///
/// ```text
/// e = x_k − p(q),  J = ∂p/∂q (3 × n),  g = Jᵀ e
/// held: joints at an end of their range that g pushes out of it
/// δ_F = J_Fᵀ (J_F J_Fᵀ + μ s I)⁻¹ e    (free joints F, n_F ≥ 3)
/// δ_F = (J_Fᵀ J_F + μ s I)⁻¹ J_Fᵀ e    (n_F < 3)
/// a free joint whose step leaves its range is moved to its end and held;
/// the others are solved again for what remains of e
/// accept q + δ if the error decreases (μ ← μ/10), else μ ← 10 μ
/// ```
///
/// with `μ = 0` (Newton's minimum-norm step) first and `s` the mean
/// diagonal of the normal matrix. A sample ends when the error is below
/// [`ClosestSettings::position_tol_m`] ([`SampleStatus::Reached`]), when no
/// step reduces it any more ([`SampleStatus::Closest`]: the target is out
/// of reach, and the error is the distance to the closest point reached) or
/// at the iteration limit. Every reported error is `|x_k − p(q_k)|` of the
/// reported joint values, every joint value lies within its range (a joint
/// without one within ±[`JointKind::max_value`](modik_geometry::JointKind::max_value)), and no
/// sample ends farther from its target than the point it started from (the
/// previous sample's, `q_start`'s for the first).
///
/// # Errors
/// [`Error::InvalidSetting`], [`Error::DofMismatch`],
/// [`Error::NonFiniteJoint`], [`Error::JointTooLarge`], [`Error::JointLimit`]
/// for a start outside the ranges, [`Error::NonFiniteTarget`],
/// [`Error::TargetTooLarge`], and [`Error::SvdFailed`].
pub fn track_closest(
    chain: &Chain,
    targets: &[Point3<f64>],
    q_start: &[f64],
    settings: &ClosestSettings,
) -> Result<ClosestTrack> {
    track_closest_while(chain, targets, q_start, settings, &mut |_| {
        ControlFlow::Continue(())
    })
}

/// [`track_closest`], asking `keep_going` after each sample whether to go
/// on: it sees the track so far, and [`ControlFlow::Break`] ends the run
/// there (say, when what the samples so far cost already rules the chain
/// out). The track returned then holds the samples up to that one, fewer
/// than `targets` (a stop after the last sample leaves the run complete);
/// each is what [`track_closest`] gives for it, except that
/// the singular values are computed once the run is complete: in the
/// samples `keep_going` sees and in those of a stopped run,
/// [`ClosestSample::sigma_min`] is NaN.
///
/// # Errors
/// As [`track_closest`], all of them found before the first sample.
pub fn track_closest_while(
    chain: &Chain,
    targets: &[Point3<f64>],
    q_start: &[f64],
    settings: &ClosestSettings,
    keep_going: &mut dyn FnMut(&ClosestTrack) -> ControlFlow<()>,
) -> Result<ClosestTrack> {
    settings.validate()?;
    let dof = chain.dof();
    if q_start.len() != dof {
        return Err(Error::DofMismatch {
            expected: dof,
            found: q_start.len(),
        });
    }
    check_start(chain, q_start)?;
    check_limits(chain, LimitPolicy::Reject, q_start)?;
    for (sample, target) in targets.iter().enumerate() {
        if let Some(&value) = target.iter().find(|v| !v.is_finite()) {
            return Err(Error::NonFiniteTarget {
                sample,
                what: "position",
                value,
            });
        }
        if let Some(&value) = target.iter().find(|v| v.abs() > MAX_TRANSLATION_M) {
            return Err(Error::TargetTooLarge { sample, value });
        }
    }
    let mut solver = Solver::new(chain, q_start);
    let mut track = ClosestTrack {
        dof,
        joints: Vec::with_capacity(dof * targets.len()),
        achieved_m: Vec::with_capacity(targets.len()),
        samples: Vec::with_capacity(targets.len()),
    };
    for target in targets {
        let sample = solver.solve(target, settings);
        track.joints.extend_from_slice(&solver.q);
        track.achieved_m.push(solver.tool());
        track.samples.push(sample);
        // A stop after the last sample leaves nothing to stop.
        if keep_going(&track).is_break() && track.len() < targets.len() {
            return Ok(track);
        }
    }
    // The singular values of a complete run, at each sample's joints (the
    // Jacobian there is the one the sample ended with, recomputed).
    for (k, sample) in track.samples.iter_mut().enumerate() {
        solver.move_to(&track.joints[k * dof..(k + 1) * dof]);
        sample.sigma_min = solver.sigma_min()?;
    }
    Ok(track)
}

/// The iteration's state on one chain: the joint values, the chain
/// evaluated there, and scratch space.
struct Solver<'a> {
    chain: &'a Chain,
    /// Each joint's admitted range ([`Joint::admitted_range`]): a joint
    /// without a range still stays within the values modik admits.
    limits: Vec<JointLimits>,
    q: Vec<f64>,
    jacobian: Matrix6xX<f64>,
    tool: Vector3<f64>,
    trial_q: Vec<f64>,
    trial_jacobian: Matrix6xX<f64>,
    delta: Vec<f64>,
    free: Vec<bool>,
    free_list: Vec<usize>,
    /// The revolute joints, nudged off a stall.
    revolute: Vec<usize>,
    /// Where the current sample started.
    from_q: Vec<f64>,
    /// The stall's joint values and Jacobian while nudges are tried.
    stall_q: Vec<f64>,
    stall_jacobian: Matrix6xX<f64>,
}

impl<'a> Solver<'a> {
    fn new(chain: &'a Chain, q: &[f64]) -> Self {
        let dof = chain.dof();
        let mut jacobian = Matrix6xX::zeros(dof);
        let tool = chain.jacobian_into(q, &mut jacobian).translation.vector;
        Self {
            chain,
            limits: chain.joints().iter().map(Joint::admitted_range).collect(),
            q: q.to_vec(),
            trial_jacobian: jacobian.clone(),
            jacobian,
            tool,
            trial_q: q.to_vec(),
            delta: vec![0.0; dof],
            free: vec![true; dof],
            free_list: Vec::with_capacity(dof),
            revolute: (0..dof)
                .filter(|&j| chain.joints()[j].kind.rotates())
                .collect(),
            from_q: q.to_vec(),
            stall_q: q.to_vec(),
            stall_jacobian: Matrix6xX::zeros(dof),
        }
    }

    /// Moves the solver to the joint values `q`.
    fn move_to(&mut self, q: &[f64]) {
        self.q.copy_from_slice(q);
        self.tool = self
            .chain
            .jacobian_into(&self.q, &mut self.jacobian)
            .translation
            .vector;
    }

    fn tool(&self) -> Point3<f64> {
        Point3::from(self.tool)
    }

    /// Column j of the position Jacobian at the current `q`.
    fn column(&self, j: usize) -> Vector3<f64> {
        self.jacobian.fixed_view::<3, 1>(3, j).into_owned()
    }

    /// Moves `q` to the closest point to `target` from where it is: the
    /// descent of [`Solver::descend`], and where it stalls off the target
    /// with revolute joints at an end of their range, the same descent
    /// again from each of them nudged [`NUDGE_RAD`] into its range, the
    /// first that ends closer standing. The descent sees first-order motion
    /// only: a revolute joint at an end of its range whose column is
    /// orthogonal to the error (a singular value of the joint, e.g. a disk
    /// whose radius points along the error) stays there, though turning
    /// it inwards brings the tool closer at second order; the nudge leaves
    /// that saddle. (A free joint on such a saddle is not nudged: a
    /// first-order method can stop there too.)
    fn solve(&mut self, target: &Point3<f64>, settings: &ClosestSettings) -> ClosestSample {
        self.from_q.copy_from_slice(&self.q);
        let mut best = self.descend(target, settings, settings.max_iterations, 0.0);
        if best.status == SampleStatus::IterationLimit {
            best = self.descend_again(target, settings, best);
        }
        if best.status != SampleStatus::Closest {
            return best;
        }
        self.stall_q.copy_from_slice(&self.q);
        self.stall_jacobian.copy_from(&self.jacobian);
        let stall_tool = self.tool;
        let mut iterations = best.iterations;
        for index in 0..self.revolute.len() {
            let j = self.revolute[index];
            // Joints at an end of their range only, nudged inwards.
            let q = self.stall_q[j];
            let l = self.limits[j];
            if q > l.lower && q < l.upper {
                continue;
            }
            let budget = settings.max_iterations.saturating_sub(iterations);
            if budget == 0 {
                break;
            }
            let inward = if q <= l.lower { 1.0 } else { -1.0 };
            self.q.copy_from_slice(&self.stall_q);
            self.q[j] = (self.stall_q[j] + inward * NUDGE_RAD).clamp(l.lower, l.upper);
            self.tool = self
                .chain
                .jacobian_into(&self.q, &mut self.jacobian)
                .translation
                .vector;
            let outcome = self.descend(target, settings, budget, 0.0);
            iterations += outcome.iterations + 1;
            // The first nudge that leaves the stall stands.
            if outcome.error_m < best.error_m * (1.0 - NUDGE_GAIN) {
                return ClosestSample {
                    iterations,
                    ..outcome
                };
            }
        }
        self.q.copy_from_slice(&self.stall_q);
        self.jacobian.copy_from(&self.stall_jacobian);
        self.tool = stall_tool;
        best.iterations = iterations;
        best
    }

    /// The descent of a sample that the step budget ended, `first`, taken
    /// again from where the sample started ([`Solver::solve`]'s `from_q`)
    /// with the damping [`RETRY_DAMPING`] from the first step: near a
    /// singularity Newton's first steps are long and may carry the joints
    /// far along a valley that the budget cannot descend, where damped
    /// steps stay near the start. The closer of the two stands (each ends
    /// no farther than the start), with the steps of both counted.
    fn descend_again(
        &mut self,
        target: &Point3<f64>,
        settings: &ClosestSettings,
        first: ClosestSample,
    ) -> ClosestSample {
        self.stall_q.copy_from_slice(&self.q);
        self.stall_jacobian.copy_from(&self.jacobian);
        let stall_tool = self.tool;
        let from = std::mem::take(&mut self.from_q);
        self.move_to(&from);
        self.from_q = from;
        let again = self.descend(target, settings, settings.max_iterations, RETRY_DAMPING);
        let iterations = first.iterations + again.iterations;
        if again.error_m < first.error_m {
            return ClosestSample {
                iterations,
                ..again
            };
        }
        self.q.copy_from_slice(&self.stall_q);
        self.jacobian.copy_from(&self.stall_jacobian);
        self.tool = stall_tool;
        ClosestSample {
            iterations,
            ..first
        }
    }

    /// Levenberg–Marquardt from `q` towards `target`, at most `budget`
    /// linear steps, the first with relative damping `damping`.
    fn descend(
        &mut self,
        target: &Point3<f64>,
        settings: &ClosestSettings,
        budget: usize,
        damping: f64,
    ) -> ClosestSample {
        let mut error = target.coords - self.tool;
        let mut error_m = error.norm();
        let mut damping = damping;
        let mut iterations = 0;
        let mut held_joints = 0;
        let status = loop {
            if error_m < settings.position_tol_m {
                break SampleStatus::Reached;
            }
            if iterations == budget {
                break SampleStatus::IterationLimit;
            }
            let stationary;
            (held_joints, stationary) = self.hold(&error, error_m);
            if stationary {
                break SampleStatus::Closest;
            }
            iterations += 1;
            self.step(&error, damping);
            let trial_tool = self
                .chain
                .jacobian_into(&self.trial_q, &mut self.trial_jacobian)
                .translation
                .vector;
            let trial_error = target.coords - trial_tool;
            let trial_error_m = trial_error.norm();
            if trial_error_m < error_m {
                let progress = error_m - trial_error_m;
                std::mem::swap(&mut self.q, &mut self.trial_q);
                std::mem::swap(&mut self.jacobian, &mut self.trial_jacobian);
                self.tool = trial_tool;
                (error, error_m) = (trial_error, trial_error_m);
                damping /= DAMPING_FACTOR;
                if progress <= PROGRESS_RATIO * error_m.max(self.tool.norm()) {
                    break if error_m < settings.position_tol_m {
                        SampleStatus::Reached
                    } else {
                        SampleStatus::Closest
                    };
                }
            } else if damping >= MAX_DAMPING {
                break SampleStatus::Closest;
            } else {
                damping = (damping * DAMPING_FACTOR).max(FIRST_DAMPING);
            }
        };
        ClosestSample {
            error_m,
            iterations,
            status,
            held_joints,
            sigma_min: f64::NAN,
        }
    }

    /// Frees every joint but those at an end of their range that the
    /// descent direction `g = Jᵀ e` pushes out of it. Returns how many are
    /// held, and whether the free joints cannot reduce the error (of
    /// length `error_m`) to first order: the error is orthogonal to their
    /// columns, `|J_Fᵀ e| ≤ c |J_F| |e|` with `c` = [`STATIONARY_COSINE`]
    /// (`|J_F|` the Frobenius norm).
    fn hold(&mut self, error: &Vector3<f64>, error_m: f64) -> (usize, bool) {
        let (mut held, mut gradient, mut columns) = (0, 0.0, 0.0);
        for j in 0..self.q.len() {
            let c = self.column(j);
            let g = c.dot(error);
            let l = self.limits[j];
            let free = !((self.q[j] <= l.lower && g < 0.0) || (self.q[j] >= l.upper && g > 0.0));
            self.free[j] = free;
            if free {
                gradient += g * g;
                columns += c.norm_squared();
            } else {
                held += 1;
            }
        }
        (
            held,
            gradient.sqrt() <= STATIONARY_COSINE * columns.sqrt() * error_m,
        )
    }

    /// One bounded step from `q` towards removing `error` with relative
    /// damping `damping`, the held joints as [`Solver::hold`] left them:
    /// writes `trial_q`.
    fn step(&mut self, error: &Vector3<f64>, damping: f64) {
        let dof = self.q.len();
        self.trial_q.copy_from_slice(&self.q);
        let mut remaining = *error;
        loop {
            self.solve_free(&remaining, damping);
            self.bound_revolute_step();
            // A free joint whose step leaves its range goes to its end and
            // is held; the others are solved again for what remains.
            let mut bounded = false;
            for j in 0..dof {
                if !self.free[j] {
                    continue;
                }
                let value = self.q[j] + self.delta[j];
                let l = self.limits[j];
                if !l.contains(value) {
                    let end = value.clamp(l.lower, l.upper);
                    remaining -= self.column(j) * (end - self.q[j]);
                    self.trial_q[j] = end;
                    self.free[j] = false;
                    bounded = true;
                }
            }
            if !bounded {
                break;
            }
        }
        for j in 0..dof {
            if self.free[j] {
                self.trial_q[j] = self.q[j] + self.delta[j];
            }
        }
    }

    /// Scales `delta` so that no revolute joint turns by more than
    /// [`MAX_REVOLUTE_STEP_RAD`]; a step that is not finite becomes zero
    /// (the damping then rises, as for a step that does not help).
    fn bound_revolute_step(&mut self) {
        let largest = self
            .revolute
            .iter()
            .map(|&j| self.delta[j].abs())
            .fold(0.0, f64::max);
        if !(largest.is_finite() && self.delta.iter().all(|d| d.is_finite())) {
            self.delta.iter_mut().for_each(|d| *d = 0.0);
        } else if largest > MAX_REVOLUTE_STEP_RAD {
            let scale = MAX_REVOLUTE_STEP_RAD / largest;
            self.delta.iter_mut().for_each(|d| *d *= scale);
        }
    }

    /// The damped least-squares step of the free joints for `rhs` into
    /// `delta` (0 for held joints).
    fn solve_free(&mut self, rhs: &Vector3<f64>, damping: f64) {
        self.delta.iter_mut().for_each(|d| *d = 0.0);
        let mut free = std::mem::take(&mut self.free_list);
        free.clear();
        free.extend((0..self.q.len()).filter(|&j| self.free[j]));
        self.solve_listed(&free, rhs, damping);
        self.free_list = free;
    }

    /// [`Solver::solve_free`] for the free joints `free`.
    fn solve_listed(&mut self, free: &[usize], rhs: &Vector3<f64>, damping: f64) {
        if free.is_empty() {
            return;
        }
        if free.len() >= 3 {
            // δ_F = J_Fᵀ (J_F J_Fᵀ + μ s I)⁻¹ e
            let mut normal = Matrix3::zeros();
            for &j in free {
                let c = self.column(j);
                normal += c * c.transpose();
            }
            let scale = normal.trace() / 3.0;
            let Some(y) = damped_solve(scale, damping, |shift| {
                (normal + Matrix3::identity() * shift)
                    .cholesky()
                    .map(|factor| factor.solve(rhs))
            }) else {
                return;
            };
            for &j in free {
                self.delta[j] = self.column(j).dot(&y);
            }
        } else {
            // δ_F = (J_Fᵀ J_F + μ s I)⁻¹ J_Fᵀ e, padded to 3 × 3 with the
            // identity.
            let mut normal = Matrix3::identity();
            let mut gradient = Vector3::zeros();
            for (a, &ja) in free.iter().enumerate() {
                let ca = self.column(ja);
                gradient[a] = ca.dot(rhs);
                for (b, &jb) in free.iter().enumerate() {
                    normal[(a, b)] = ca.dot(&self.column(jb));
                }
            }
            let m = free.len();
            let scale = (0..m).map(|a| normal[(a, a)]).sum::<f64>() / m as f64;
            let Some(y) = damped_solve(scale, damping, |shift| {
                let mut damped = normal;
                for a in 0..m {
                    damped[(a, a)] += shift;
                }
                damped.cholesky().map(|factor| factor.solve(&gradient))
            }) else {
                return;
            };
            for (a, &j) in free.iter().enumerate() {
                self.delta[j] = y[a];
            }
        }
    }

    /// The `min(3, n)`-th singular value of the position Jacobian at `q`
    /// (0 without joints):
    /// from [`Gram`] where it is well conditioned (relative accuracy better
    /// than 1e-7); in closed form for one joint (`|c|`) and two
    /// (`σ₂ = |a × b| / σ₁`, since `σ₁ σ₂` is the area `|a × b|` and
    /// `σ₁² + σ₂² = |a|² + |b|²`, both to rounding); else faer's SVD.
    fn sigma_min(&self) -> Result<f64> {
        if let Some(gram) = Gram::of(&self.jacobian) {
            return Ok(gram.singular_values()[2]);
        }
        let dof = self.q.len();
        match dof {
            // A 3 × 0 matrix: no direction can be moved, so every row
            // singular value is zero (as for the rows beyond n).
            0 => return Ok(0.0),
            1 => return Ok(self.column(0).norm()),
            2 => {
                let (a, b) = (self.column(0), self.column(1));
                let area = a.cross(&b).norm();
                let sum = a.norm_squared() + b.norm_squared();
                let gap = ((sum - 2.0 * area) * (sum + 2.0 * area)).max(0.0).sqrt();
                let sigma_max = (0.5 * (sum + gap)).sqrt();
                return Ok(if sigma_max > 0.0 {
                    area / sigma_max
                } else {
                    0.0
                });
            }
            _ => {}
        }
        let rows = self.jacobian.fixed_rows::<3>(3);
        let matrix = DMatrix::from_fn(3, dof, |i, j| rows[(i, j)]);
        let factors = svd(&matrix, SvdKind::Thin)?;
        Ok(factors
            .singular_values
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min))
    }
}

/// `solve(μ s)` for the relative damping `μ` from `damping` up, raised by
/// [`DAMPING_FACTOR`] while the damped normal matrix is not positive
/// definite (a rank-deficient free set), at most up to [`MAX_DAMPING`].
/// `None` when the free joints cannot move the tool (`s`, the mean diagonal
/// of the normal matrix, is zero or not finite) or no damping makes the
/// system definite: the step is then zero.
fn damped_solve(
    scale: f64,
    damping: f64,
    solve: impl Fn(f64) -> Option<Vector3<f64>>,
) -> Option<Vector3<f64>> {
    if !(scale.is_finite() && scale > 0.0) {
        return None;
    }
    let mut damping = damping;
    loop {
        if let Some(y) = solve(damping * scale) {
            return Some(y);
        }
        if damping >= MAX_DAMPING {
            return None;
        }
        damping = (damping * DAMPING_FACTOR).max(FIRST_DAMPING);
    }
}

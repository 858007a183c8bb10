//! Solving one sample: the linear step on a chain, Newton to a tolerance.

use modik_geometry::{Chain, Pose, ReachBound, reach_bound_m};
use nalgebra::{DMatrix, DVector, Matrix6xX, Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::settings::{CheckedSolver, LimitPolicy, MappingSettings, TrackingMode};
use crate::step::{Gram, gram_step, normal_equations_step, solve_linearised};
use crate::task::{Target, check_start};

/// What one linear step reported.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StepReport {
    /// Number of constraint rows (3 plus one per angle sum).
    pub rows: usize,
    /// Numerical rank (`None` when solved by the normal equations).
    pub rank: Option<usize>,
    /// Largest singular value (`None` when solved by the normal equations).
    pub sigma_max: Option<f64>,
    /// Smallest row singular value (`None` when solved by the normal
    /// equations).
    pub sigma_min: Option<f64>,
    /// The damping λ applied, m.
    pub damping_m: f64,
    /// `|J δ − Δ|` (`None` when solved by the normal equations).
    pub linear_residual: Option<f64>,
}

impl StepReport {
    /// `σ_max / σ_min` when the singular values are known (infinite at a
    /// singularity).
    pub fn condition_number(&self) -> Option<f64> {
        let (max, min) = (self.sigma_max?, self.sigma_min?);
        Some(if min > 0.0 { max / min } else { f64::INFINITY })
    }

    /// Whether the rank is known to be below the number of rows.
    pub fn is_rank_deficient(&self) -> bool {
        self.rank.is_some_and(|r| r < self.rows)
    }
}

/// A single target solved by Newton's method.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The joint values reached.
    pub q: Vec<f64>,
    /// Linear steps taken.
    pub iterations: usize,
    /// `|x − p(q)|`, m.
    pub position_error_m: f64,
    /// Largest `|value − Σ q_i|` over the angle sums, rad (0 without).
    pub angle_error_rad: f64,
    /// The last step's report (`None` when `q0` already met the tolerance).
    pub last_step: Option<StepReport>,
}

/// Solves one target by Newton's method to `settings.newton`'s tolerance from
/// `q0`, whatever `settings.mode`: `q ← q + δ(x − p(q))`, the residual tested
/// before each step, δ the linearised step of [`solve_linearised`] (or its
/// normal-equations equivalent). The secondary objective is applied at the
/// first step.
///
/// # Errors
/// [`Error::DofMismatch`], [`Error::NonFiniteJoint`],
/// [`Error::JointTooLarge`], [`Error::NonFiniteTarget`], [`Error::AngleSumJointOutOfRange`],
/// [`Error::InvalidSetting`], [`Error::SolverUnsupported`],
/// [`Error::Unreachable`] (outside the reach sphere of [`reach_bound_m`]),
/// [`Error::RankDeficient`] (an undamped step at a singularity) and
/// [`Error::NotConverged`] with the best iterate.
pub fn solve(
    chain: &Chain,
    target: &Target,
    q0: &[f64],
    settings: &MappingSettings,
) -> Result<Solution> {
    let settings = settings.clone().with_mode(TrackingMode::Newton);
    let mut engine = Engine::new(chain, &settings, q0)?;
    engine.check_target(0, target)?;
    let mut q = q0.to_vec();
    let outcome = engine.newton(target, &mut q)?;
    Ok(Solution {
        position_error_m: engine.position_error_m(target),
        angle_error_rad: angle_error_rad(target, &q),
        q,
        iterations: outcome.iterations,
        last_step: outcome.last_step,
    })
}

/// How a sample's right-hand side is formed.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Increment<'t> {
    /// `x − p(q)`, `value − Σ q_i`.
    Feedback,
    /// `x_k − x_{k−1}`, `value_k − value_{k−1}`.
    From(&'t Target),
}

/// The linear steps taken at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SampleSteps {
    pub(crate) iterations: usize,
    pub(crate) last_step: Option<StepReport>,
}

/// Reusable state for solving samples on one chain without allocating in the
/// normal-equations path.
pub(crate) struct Engine<'a> {
    chain: &'a Chain,
    settings: &'a MappingSettings,
    /// The validated solver, with the damping of the normal equations.
    solver: CheckedSolver,
    reach: Option<ReachBound>,
    jacobian6: Matrix6xX<f64>,
    pose: Pose,
    delta: Vec<f64>,
    best_q: Vec<f64>,
    /// The Gram matrix of the last step, when it was solved from it.
    last_gram: Option<Gram>,
    /// Per joint, whether [`LimitPolicy::Enforce`] held it at a limit during
    /// the current sample.
    held: Vec<bool>,
}

impl<'a> Engine<'a> {
    /// Validates the settings and evaluates the chain at `q`.
    pub(crate) fn new(chain: &'a Chain, settings: &'a MappingSettings, q: &[f64]) -> Result<Self> {
        let solver = settings.checked_solver()?;
        settings.secondary.validate(chain)?;
        if q.len() != chain.dof() {
            return Err(Error::DofMismatch {
                expected: chain.dof(),
                found: q.len(),
            });
        }
        check_start(chain, q)?;
        let mut jacobian6 = Matrix6xX::zeros(chain.dof());
        let pose = chain.jacobian_into(q, &mut jacobian6);
        Ok(Self {
            chain,
            settings,
            solver,
            reach: reach_bound_m(chain),
            jacobian6,
            pose,
            delta: vec![0.0; chain.dof()],
            best_q: q.to_vec(),
            last_gram: None,
            held: vec![false; chain.dof()],
        })
    }

    /// Checks a target against the chain: joint indices, solver support and
    /// the reach sphere.
    pub(crate) fn check_target(&self, sample: usize, target: &Target) -> Result<()> {
        target.check_joints(sample, self.chain.dof())?;
        if matches!(self.solver, CheckedSolver::NormalEquations { .. })
            && !target.angle_sums.is_empty()
        {
            return Err(Error::SolverUnsupported {
                feature: "angle-sum rows",
            });
        }
        match self.reach {
            Some(reach) if !reach.may_reach(&target.position_m) => Err(Error::Unreachable {
                distance_m: reach.distance_m(&target.position_m),
                reach_m: reach.radius_m,
            }),
            _ => Ok(()),
        }
    }

    /// Tool position at the current evaluation point, m.
    pub(crate) fn position_m(&self) -> Point3<f64> {
        Point3::from(self.pose.translation.vector)
    }

    /// `|x − p(q)|` at the current evaluation point, m.
    pub(crate) fn position_error_m(&self, target: &Target) -> f64 {
        (target.position_m - self.position_m()).norm()
    }

    fn evaluate(&mut self, q: &[f64]) {
        self.pose = self.chain.jacobian_into(q, &mut self.jacobian6);
    }

    /// Advances `q` to sample `target` by the configured mode; on return the
    /// chain is evaluated at the new `q`.
    pub(crate) fn advance(
        &mut self,
        target: &Target,
        previous: Option<&Target>,
        q: &mut [f64],
    ) -> Result<SampleSteps> {
        self.held.fill(false);
        let increment = match (self.settings.mode, previous) {
            (TrackingMode::Newton, _) => return self.newton(target, q),
            (TrackingMode::OpenLoop, None) => {
                return Ok(SampleSteps {
                    iterations: 0,
                    last_step: None,
                });
            }
            (TrackingMode::OpenLoop, Some(previous)) => Increment::From(previous),
            (TrackingMode::ClosedLoop, _) => Increment::Feedback,
        };
        let report = self.step(target, increment, true, q)?;
        self.evaluate(q);
        Ok(self.with_singular_values(SampleSteps {
            iterations: 1,
            last_step: Some(report),
        }))
    }

    /// `steps` with the singular values of its last step filled in from the
    /// Gram matrix when that step was solved from it.
    fn with_singular_values(&self, mut steps: SampleSteps) -> SampleSteps {
        if let (Some(report), Some(gram)) = (steps.last_step.as_mut(), self.last_gram.as_ref()) {
            let sigma = gram.singular_values();
            report.sigma_max = Some(sigma[0]);
            report.sigma_min = Some(sigma[2]);
        }
        steps
    }

    /// Newton's method at one target from `q` (the chain already evaluated
    /// at `q`).
    pub(crate) fn newton(&mut self, target: &Target, q: &mut [f64]) -> Result<SampleSteps> {
        let newton = self.settings.newton;
        let mut best_residual_m = f64::INFINITY;
        let mut best_angle_residual_rad = f64::INFINITY;
        let mut last_step = None;
        let mut iterations = 0;
        loop {
            let residual_m = self.position_error_m(target);
            let angle_residual_rad = angle_error_rad(target, q);
            if residual_m < newton.position_tol_m && angle_residual_rad < newton.angle_tol_rad {
                return Ok(self.with_singular_values(SampleSteps {
                    iterations,
                    last_step,
                }));
            }
            if residual_m < best_residual_m {
                best_residual_m = residual_m;
                best_angle_residual_rad = angle_residual_rad;
                self.best_q.copy_from_slice(q);
            }
            // A non-finite residual means the iteration diverged.
            if iterations == newton.max_iterations || !residual_m.is_finite() {
                return Err(Error::NotConverged {
                    iterations,
                    tolerance_m: newton.position_tol_m,
                    best_residual_m,
                    best_angle_residual_rad,
                    best_q: self.best_q.clone(),
                });
            }
            last_step = Some(self.step(target, Increment::Feedback, iterations == 0, q)?);
            self.evaluate(q);
            iterations += 1;
        }
    }

    /// One linear step at the current evaluation point; adds δ to `q`.
    ///
    /// Under [`LimitPolicy::Enforce`] the step is solved without the joints
    /// held at a limit (their Jacobian columns zeroed, so the minimum-norm
    /// step leaves them still): first those held earlier in the sample, then
    /// any joint at a limit that the step would push beyond it, re-solving
    /// until none is; a joint the step carries past a limit stops at it.
    fn step(
        &mut self,
        target: &Target,
        increment: Increment<'_>,
        with_secondary: bool,
        q: &mut [f64],
    ) -> Result<StepReport> {
        loop {
            for (j, _) in self.held.iter().enumerate().filter(|(_, h)| **h) {
                self.jacobian6.column_mut(j).fill(0.0);
            }
            let report = self.solve_step(target, increment, with_secondary, q)?;
            if !self.hold_pushed_joints(q) {
                self.apply(q)?;
                return Ok(report);
            }
        }
    }

    /// Under [`LimitPolicy::Enforce`], marks as held the joints at a limit
    /// that `self.delta` would push beyond it; whether there were any.
    fn hold_pushed_joints(&mut self, q: &[f64]) -> bool {
        if self.settings.limits != LimitPolicy::Enforce {
            return false;
        }
        let mut any = false;
        for (j, joint) in self.chain.joints().iter().enumerate() {
            if let Some(l) = joint.limits
                && !self.held[j]
                && ((q[j] <= l.lower && self.delta[j] < 0.0)
                    || (q[j] >= l.upper && self.delta[j] > 0.0))
            {
                self.held[j] = true;
                any = true;
            }
        }
        any
    }

    /// Solves one linear step at the current evaluation point into
    /// `self.delta`.
    fn solve_step(
        &mut self,
        target: &Target,
        increment: Increment<'_>,
        with_secondary: bool,
        q: &[f64],
    ) -> Result<StepReport> {
        // Whichever path solves this step, it is the sample's last so far.
        self.last_gram = None;
        let position_rhs: Vector3<f64> = match increment {
            Increment::Feedback => target.position_m - self.position_m(),
            Increment::From(previous) => target.position_m - previous.position_m,
        };
        if let CheckedSolver::NormalEquations { lambda_m } = self.solver
            && normal_equations_step(&self.jacobian6, &position_rhs, lambda_m, &mut self.delta)
        {
            return Ok(StepReport {
                rows: 3,
                rank: None,
                sigma_max: None,
                sigma_min: None,
                damping_m: lambda_m,
                linear_residual: None,
            });
        }
        let rows = target.rows();
        // Position rows alone, without null-space motion: the SVD's step
        // from the 3 × 3 Gram matrix where it is well conditioned; its
        // singular values are computed once the sample's last step is known
        // ([`Engine::with_singular_values`]).
        let secondary_active = with_secondary && self.settings.secondary.is_active();
        if rows == 3
            && !secondary_active
            && let Some(step) = gram_step(
                &self.jacobian6,
                &position_rhs,
                &self.settings.step,
                &mut self.delta,
            )
        {
            self.last_gram = Some(step.gram);
            return Ok(StepReport {
                rows: 3,
                rank: Some(3),
                sigma_max: None,
                sigma_min: None,
                damping_m: step.damping_m,
                linear_residual: Some(step.residual),
            });
        }
        let dof = self.chain.dof();
        let mut jacobian = DMatrix::zeros(rows, dof);
        jacobian
            .rows_mut(0, 3)
            .copy_from(&self.jacobian6.fixed_rows::<3>(3));
        let mut rhs = DVector::zeros(rows);
        rhs.fixed_rows_mut::<3>(0).copy_from(&position_rhs);
        for (r, sum) in target.angle_sums.iter().enumerate() {
            for &j in &sum.joints {
                jacobian[(3 + r, j)] += 1.0;
            }
            rhs[3 + r] = match increment {
                Increment::Feedback => sum.value_rad - sum.current_rad(q),
                Increment::From(previous) => sum.value_rad - previous.angle_sums[r].value_rad,
            };
        }
        let secondary = if with_secondary {
            self.settings.secondary.velocity(self.chain, q)
        } else {
            None
        };
        let step = solve_linearised(&jacobian, &rhs, secondary.as_ref(), &self.settings.step)?;
        self.delta.copy_from_slice(step.delta.as_slice());
        Ok(StepReport {
            rows,
            rank: Some(step.rank),
            sigma_max: Some(step.sigma_max()),
            sigma_min: Some(step.sigma_min()),
            damping_m: step.damping_m,
            linear_residual: Some(step.constraint_residual),
        })
    }
}

impl Engine<'_> {
    /// Adds the step `self.delta` to `q`; under [`LimitPolicy::Enforce`]
    /// each joint is then clamped into its limits and marked as held.
    ///
    /// # Errors
    /// [`Error::NonFiniteStep`] when a joint would leave the finite numbers
    /// (a singular value counted in the rank but so small that its inverse
    /// overflows, e.g. a lever arm of 1e-304 m); `q` is left as it was.
    fn apply(&mut self, q: &mut [f64]) -> Result<()> {
        let bad = q
            .iter()
            .zip(&self.delta)
            .map(|(v, d)| v + d)
            .enumerate()
            .find(|(_, v)| !v.is_finite());
        if let Some((joint, value)) = bad {
            return Err(Error::NonFiniteStep { joint, value });
        }
        let enforce = self.settings.limits == LimitPolicy::Enforce;
        for (j, (v, d)) in q.iter_mut().zip(&self.delta).enumerate() {
            *v += d;
            if enforce && let Some(l) = self.chain.joints()[j].limits {
                let clamped = v.clamp(l.lower, l.upper);
                if clamped != *v {
                    *v = clamped;
                    self.held[j] = true;
                }
            }
        }
        Ok(())
    }

    /// Number of joints held at a limit during the current sample.
    pub(crate) fn joints_held(&self) -> usize {
        self.held.iter().filter(|&&h| h).count()
    }

    /// Names of the joints held at a limit during the current sample.
    pub(crate) fn held_joint_names(&self) -> Vec<String> {
        self.chain
            .joints()
            .iter()
            .zip(&self.held)
            .filter(|(_, h)| **h)
            .map(|(j, _)| format!("'{}'", j.name))
            .collect()
    }
}

/// Largest `|value − Σ q_i|` over the target's angle sums, rad.
pub(crate) fn angle_error_rad(target: &Target, q: &[f64]) -> f64 {
    target
        .angle_sums
        .iter()
        .map(|s| (s.value_rad - s.current_rad(q)).abs())
        .fold(0.0, f64::max)
}

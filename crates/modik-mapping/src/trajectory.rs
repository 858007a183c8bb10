//! What tracking produces: an arm joint trajectory with its per-sample
//! diagnostics and their statistics.

use modik_path::ErrorStats;
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

/// The diagnostics of one sample: one flat record of scalars, so that a
/// `csv::Writer` can `serialize` it as one row (absent values become empty
/// cells).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StepDiagnostics {
    /// Sample index k.
    pub sample: usize,
    /// Linear steps taken at this sample (0 or 1 for the one-step modes).
    pub iterations: usize,
    /// `|p(q_k) − x_k|`, m.
    pub position_error_m: f64,
    /// Largest `|value − Σ q_i|` over the angle sums, rad (0 without).
    pub angle_sum_error_rad: f64,
    /// Constraint rows of the last step (3 plus one per angle sum).
    pub rows: usize,
    /// Numerical rank of the last step (absent when no step was taken or it
    /// was solved by the normal equations).
    pub rank: Option<usize>,
    /// Largest singular value of the last step, m.
    pub sigma_max: Option<f64>,
    /// Smallest row singular value of the last step, m.
    pub sigma_min: Option<f64>,
    /// `σ_max / σ_min` of the last step.
    pub condition_number: Option<f64>,
    /// Whether the last step's rank was below its number of rows (damped,
    /// or undamped with consistent constraints; otherwise it is an error).
    pub rank_deficient: bool,
    /// Damping λ of the last step, m (0 when undamped or no step).
    pub damping_m: f64,
    /// `|J δ − Δ|` of the last step.
    pub linear_residual: Option<f64>,
    /// Largest `|q_k,i − q_{k−1},i|` (rad or m; from `q_start` at k = 0).
    pub max_joint_jump: f64,
    /// The joint of the largest jump.
    pub max_jump_joint: usize,
    /// Number of joints outside their limits at `q_k`.
    pub limit_violations: usize,
    /// Largest distance outside a limit (rad or m; 0 within).
    pub max_limit_violation: f64,
    /// Number of joints [`LimitPolicy::Enforce`](crate::LimitPolicy::Enforce)
    /// held at a limit during this sample (0 under the other policies).
    pub joints_held: usize,
}

impl StepDiagnostics {
    /// Whether the sample is flagged: a joint outside its limits or held at
    /// one, or a rank-deficient step.
    pub fn is_flagged(&self) -> bool {
        self.limit_violations > 0 || self.joints_held > 0 || self.rank_deficient
    }
}

/// Statistics over a trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackSummary {
    /// Number of samples.
    pub samples: usize,
    /// `|p(q_k) − x_k|` per sample and its mean (over all samples including
    /// k = 0), largest value (the first, on ties), RMS and 1-norm, m. All
    /// zero, with no samples, for an empty trajectory.
    pub error: ErrorStats,
    /// Largest joint jump over all samples (rad or m).
    pub max_joint_jump: f64,
    /// Linear steps over all samples.
    pub total_iterations: usize,
    /// Samples with a joint outside its limits.
    pub limit_violation_samples: usize,
    /// Samples at which a joint was held at a limit
    /// ([`LimitPolicy::Enforce`](crate::LimitPolicy::Enforce)).
    pub held_samples: usize,
    /// Samples whose last step was rank-deficient.
    pub rank_deficient_samples: usize,
    /// The first flagged sample (see [`StepDiagnostics::is_flagged`]).
    pub first_flagged_sample: Option<usize>,
    /// Smallest `σ_min` over the steps that report one, m.
    pub min_sigma: Option<f64>,
}

/// An arm joint trajectory with its per-sample diagnostics.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    dof: usize,
    joints: Vec<f64>,
    achieved_m: Vec<Point3<f64>>,
    steps: Vec<StepDiagnostics>,
}

impl Trajectory {
    pub(crate) fn with_capacity(dof: usize, samples: usize) -> Self {
        Self {
            dof,
            joints: Vec::with_capacity(dof * samples),
            achieved_m: Vec::with_capacity(samples),
            steps: Vec::with_capacity(samples),
        }
    }

    /// Appends a sample: its joint values, the tool position reached and
    /// its diagnostics.
    pub(crate) fn push(&mut self, q: &[f64], achieved_m: Point3<f64>, step: StepDiagnostics) {
        self.joints.extend_from_slice(q);
        self.achieved_m.push(achieved_m);
        self.steps.push(step);
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    /// Whether there are no samples (only in the partial trajectory of a
    /// failure at sample 0).
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The joint values `q_k` of sample `k`.
    ///
    /// # Panics
    /// If `k >= self.len()`.
    #[track_caller]
    pub fn joints(&self, k: usize) -> &[f64] {
        &self.joints[k * self.dof..(k + 1) * self.dof]
    }

    /// The joint values of every sample in order.
    pub fn joint_rows(&self) -> impl Iterator<Item = &[f64]> {
        (0..self.len()).map(|k| self.joints(k))
    }

    /// The tool positions `p(q_k)` reached, m.
    pub fn achieved_m(&self) -> &[Point3<f64>] {
        &self.achieved_m
    }

    /// The per-sample diagnostics.
    pub fn steps(&self) -> &[StepDiagnostics] {
        &self.steps
    }

    /// Statistics over all samples.
    pub fn summary(&self) -> TrackSummary {
        let errors: Vec<f64> = self.steps.iter().map(|s| s.position_error_m).collect();
        let error = if errors.is_empty() {
            // The partial trajectory of a failure at sample 0.
            ErrorStats {
                per_sample_m: errors,
                mean_m: 0.0,
                max_m: 0.0,
                max_index: 0,
                rms_m: 0.0,
                one_norm_m: 0.0,
            }
        } else {
            ErrorStats::from_per_sample(errors)
        };
        TrackSummary {
            samples: self.steps.len(),
            error,
            max_joint_jump: self
                .steps
                .iter()
                .map(|s| s.max_joint_jump)
                .fold(0.0, f64::max),
            total_iterations: self.steps.iter().map(|s| s.iterations).sum(),
            limit_violation_samples: self.steps.iter().filter(|s| s.limit_violations > 0).count(),
            held_samples: self.steps.iter().filter(|s| s.joints_held > 0).count(),
            rank_deficient_samples: self.steps.iter().filter(|s| s.rank_deficient).count(),
            first_flagged_sample: self.steps.iter().position(StepDiagnostics::is_flagged),
            min_sigma: self
                .steps
                .iter()
                .filter_map(|s| s.sigma_min)
                .reduce(f64::min),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(sample: usize, position_error_m: f64) -> StepDiagnostics {
        StepDiagnostics {
            sample,
            iterations: 1,
            position_error_m,
            angle_sum_error_rad: 0.0,
            rows: 3,
            rank: Some(3),
            sigma_max: Some(1.0),
            sigma_min: Some(0.5),
            condition_number: Some(2.0),
            rank_deficient: false,
            damping_m: 0.0,
            linear_residual: Some(0.0),
            max_joint_jump: 0.0,
            max_jump_joint: 0,
            limit_violations: 0,
            max_limit_violation: 0.0,
            joints_held: 0,
        }
    }

    #[test]
    fn the_summary_error_is_the_error_statistics_of_the_samples() {
        let mut trajectory = Trajectory::with_capacity(1, 3);
        for (k, e) in [0.0, 3.0, 3.0].into_iter().enumerate() {
            trajectory.push(&[0.0], Point3::origin(), sample(k, e));
        }
        let summary = trajectory.summary();
        assert_eq!(summary.samples, 3);
        assert_eq!(
            summary.error,
            ErrorStats::from_per_sample(vec![0.0, 3.0, 3.0])
        );
        assert_eq!((summary.error.max_m, summary.error.max_index), (3.0, 1));
    }

    #[test]
    fn an_empty_trajectory_summarises_to_zero_errors() {
        let error = Trajectory::with_capacity(2, 0).summary().error;
        assert!(error.per_sample_m.is_empty());
        assert_eq!(
            [error.mean_m, error.max_m, error.rms_m, error.one_norm_m],
            [0.0; 4]
        );
        assert_eq!(error.max_index, 0);
    }
}

//! Settings of the mapping.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::objective::SecondaryObjective;
use crate::step::{Damping, RankCutoff, StepSettings, positive};

/// How each sample's increment `Δ` is formed (SPEC §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrackingMode {
    /// One step per sample with the task's own increments,
    /// `Δ_k = x_k − x_{k−1}` (the paper's increments). No step at sample 0.
    /// The error accumulates: first order in the sample spacing.
    OpenLoop,
    /// One step per sample with error feedback, `Δ_k = x_k − p(q_{k−1})`
    /// (sample 0 corrects the start: `Δ_0 = x_0 − p(q_start)`). Second
    /// order in the sample spacing.
    ClosedLoop,
    /// Newton's method to a tolerance at every sample (the reference):
    /// `q ← q + δ(x_k − p(q))` until the residual, tested before each step,
    /// is below [`NewtonSettings::position_tol_m`].
    Newton,
}

impl TrackingMode {
    /// Every mode, in the order the command line lists them.
    pub const ALL: [TrackingMode; 3] = [
        TrackingMode::Newton,
        TrackingMode::ClosedLoop,
        TrackingMode::OpenLoop,
    ];

    /// The name users type (`modik track --mode`, `modik.track(mode=…)`)
    /// and JSON uses: `newton`, `closed-loop`, `open-loop`.
    pub fn name(self) -> &'static str {
        match self {
            TrackingMode::Newton => "newton",
            TrackingMode::ClosedLoop => "closed-loop",
            TrackingMode::OpenLoop => "open-loop",
        }
    }
}

modik_geometry::impl_names!(TrackingMode, "mode");

/// Stopping rule of [`TrackingMode::Newton`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NewtonSettings {
    /// Stop when `|x − p(q)| <` this, m.
    pub position_tol_m: f64,
    /// With angle-sum rows, also require every `|value − Σ q_i| <` this, rad.
    pub angle_tol_rad: f64,
    /// Give up (with the best iterate) after this many linear steps.
    pub max_iterations: usize,
}

impl NewtonSettings {
    /// The peer benchmarks' rule: 1e-9 m (and 1e-9 rad), at most 50 steps.
    pub fn reference() -> Self {
        Self {
            position_tol_m: 1e-9,
            angle_tol_rad: 1e-9,
            max_iterations: 50,
        }
    }
}

/// Which factorisation solves each step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StepSolver {
    /// faer's SVD: the reference, and the source of the rank and singular
    /// value diagnostics. Supports everything.
    Svd,
    /// A 3×3 Cholesky factorisation of `J_c J_cᵀ + λ² I`, for the hot loop:
    /// the same step as [`StepSolver::Svd`] for position-only targets
    /// without a secondary objective and with no or constant damping (a
    /// property test checks it). Steps too ill-conditioned for the normal
    /// equations fall back to the SVD. Steps solved by Cholesky carry no
    /// singular values in their diagnostics.
    NormalEquations,
}

impl StepSolver {
    /// Every solver, the reference first.
    pub const ALL: [StepSolver; 2] = [StepSolver::Svd, StepSolver::NormalEquations];

    /// The name users type (`modik track --solver`) and JSON uses: `svd`,
    /// `normal-equations`.
    pub fn name(self) -> &'static str {
        match self {
            StepSolver::Svd => "svd",
            StepSolver::NormalEquations => "normal-equations",
        }
    }
}

modik_geometry::impl_names!(StepSolver, "step solver");

/// What to do when a joint leaves its limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LimitPolicy {
    /// Keep going and flag the sample in its diagnostics.
    Report,
    /// Stop with [`Error::JointLimit`] at the first violating sample.
    Reject,
    /// Hold every joint within its limits: after each linear step the joint
    /// values are clamped into their limits (a projected step), and the
    /// sample records how many joints were held
    /// ([`StepDiagnostics::joints_held`](crate::StepDiagnostics::joints_held)).
    /// A target out of reach within the limits stays missed: its error is
    /// reported (the one-step modes), or Newton's method does not converge
    /// ([`Error::NotConverged`]). The start must be within the limits.
    Enforce,
}

impl LimitPolicy {
    /// Every policy, in the order the command line lists them.
    pub const ALL: [LimitPolicy; 3] = [
        LimitPolicy::Enforce,
        LimitPolicy::Report,
        LimitPolicy::Reject,
    ];

    /// The name users type (`modik track --limits`) and JSON uses:
    /// `enforce`, `report`, `reject`.
    pub fn name(self) -> &'static str {
        match self {
            LimitPolicy::Enforce => "enforce",
            LimitPolicy::Report => "report",
            LimitPolicy::Reject => "reject",
        }
    }
}

modik_geometry::impl_names!(LimitPolicy, "limit policy");

/// Everything the mapping needs besides the chain, the task and the start.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MappingSettings {
    /// How each sample's increment is formed.
    pub mode: TrackingMode,
    /// Rank cut-off and damping of each step.
    pub step: StepSettings,
    /// Stopping rule of [`TrackingMode::Newton`] (ignored by the one-step
    /// modes).
    pub newton: NewtonSettings,
    /// Null-space objective (applied at the first step of each sample).
    pub secondary: SecondaryObjective,
    /// What to do when a joint leaves its limits.
    pub limits: LimitPolicy,
    /// Which factorisation solves each step.
    pub solver: StepSolver,
}

impl MappingSettings {
    /// The reference of SPEC §6: min-norm Newton to 1e-9 m per sample, at most
    /// 50 steps, `q ← q + Jᵀ(JJᵀ)⁻¹ e`, SVD solver.
    pub fn reference() -> Self {
        Self {
            mode: TrackingMode::Newton,
            step: StepSettings::minimum_norm(),
            newton: NewtonSettings::reference(),
            secondary: SecondaryObjective::None,
            limits: LimitPolicy::Report,
            solver: StepSolver::Svd,
        }
    }

    /// The paper's method read soundly (SPEC §6): one undamped minimum-norm
    /// step per sample with the task's increments (open loop).
    /// Paper: Eqs. (29)–(31).
    pub fn paper() -> Self {
        Self {
            mode: TrackingMode::OpenLoop,
            ..Self::reference()
        }
    }

    /// The peer benchmarks' one damped step per sample with error feedback,
    /// `δ = Jᵀ(JJᵀ + λ²I)⁻¹ (x_k − p(q_{k−1}))`, λ = 1e-4 m (SPEC §6).
    pub fn reference_closed_loop() -> Self {
        Self {
            mode: TrackingMode::ClosedLoop,
            step: StepSettings::damped(1e-4),
            ..Self::reference()
        }
    }

    /// The peer benchmarks' one damped step per sample without feedback,
    /// `δ = Jᵀ(JJᵀ + λ²I)⁻¹ (x_k − x_{k−1})`, λ = 1e-4 m (SPEC §6).
    pub fn reference_open_loop() -> Self {
        Self {
            mode: TrackingMode::OpenLoop,
            ..Self::reference_closed_loop()
        }
    }

    /// The peer benchmarks' settings of `mode`: [`MappingSettings::reference`]
    /// for Newton, [`MappingSettings::reference_closed_loop`] and
    /// [`MappingSettings::reference_open_loop`] for the one-step modes
    /// (what `modik track --mode` and `modik.track(mode=…)` run).
    pub fn reference_for(mode: TrackingMode) -> Self {
        match mode {
            TrackingMode::Newton => Self::reference(),
            TrackingMode::ClosedLoop => Self::reference_closed_loop(),
            TrackingMode::OpenLoop => Self::reference_open_loop(),
        }
    }

    /// The same settings with another tracking mode.
    pub fn with_mode(self, mode: TrackingMode) -> Self {
        Self { mode, ..self }
    }

    /// The same settings with another step solver.
    pub fn with_solver(self, solver: StepSolver) -> Self {
        Self { solver, ..self }
    }

    /// The same settings with other step settings.
    pub fn with_step(self, step: StepSettings) -> Self {
        Self { step, ..self }
    }

    /// The same settings with another secondary objective.
    pub fn with_secondary(self, secondary: SecondaryObjective) -> Self {
        Self { secondary, ..self }
    }

    /// The same settings with another limit policy.
    pub fn with_limits(self, limits: LimitPolicy) -> Self {
        Self { limits, ..self }
    }

    /// The same settings with another Newton stopping rule.
    pub fn with_newton(self, newton: NewtonSettings) -> Self {
        Self { newton, ..self }
    }

    /// Checks the numbers (the secondary objective is checked against the
    /// chain when tracking starts).
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for a bad number, and
    /// [`Error::SolverUnsupported`] for adaptive damping, a secondary
    /// objective or a custom rank cut-off with [`StepSolver::NormalEquations`].
    pub fn validate(&self) -> Result<()> {
        self.checked_solver().map(|_| ())
    }

    /// [`MappingSettings::validate`], returning the step solver in the form
    /// the checks leave it: the normal equations with their constant damping.
    pub(crate) fn checked_solver(&self) -> Result<CheckedSolver> {
        self.step.validate()?;
        if self.mode == TrackingMode::Newton {
            positive("newton.position_tol_m", self.newton.position_tol_m)?;
            positive("newton.angle_tol_rad", self.newton.angle_tol_rad)?;
            if self.newton.max_iterations == 0 {
                return Err(Error::InvalidSetting {
                    what: "newton.max_iterations",
                    value: 0.0,
                });
            }
        }
        match self.solver {
            StepSolver::Svd => Ok(CheckedSolver::Svd),
            StepSolver::NormalEquations => {
                let lambda_m = match self.step.damping {
                    Damping::None => 0.0,
                    Damping::Constant { lambda_m } => lambda_m,
                    Damping::Adaptive { .. } => {
                        return Err(Error::SolverUnsupported {
                            feature: "adaptive damping",
                        });
                    }
                };
                if self.secondary.is_active() {
                    return Err(Error::SolverUnsupported {
                        feature: "a secondary objective",
                    });
                }
                if self.step.rank_cutoff != RankCutoff::MachinePrecision {
                    return Err(Error::SolverUnsupported {
                        feature: "a rank cut-off other than machine precision",
                    });
                }
                Ok(CheckedSolver::NormalEquations { lambda_m })
            }
        }
    }
}

/// A [`StepSolver`] that passed [`MappingSettings::checked_solver`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum CheckedSolver {
    /// faer's SVD (or the Gram step), with any damping.
    Svd,
    /// The normal equations, with the constant damping λ they solve with
    /// (0 when undamped), m.
    NormalEquations {
        /// λ, m.
        lambda_m: f64,
    },
}

//! Evaluating one configuration on a path: a pure function of (pool,
//! configuration, path, settings).

use modik_modular::{
    Catalog, Configuration, ConfigurationRun, JointStart, LabelStyle, ModularRobot, ModuleKind,
    PlanarSettings, SimpleIkMap, SimpleIkSettings, count_step_operations, follow_planar,
    replay_simple, simple_ik,
};
use modik_path::{MapSettings, Path, PathMap, map_path};
use serde::{Deserialize, Serialize};

use crate::cost::{CostTerms, CostWeights};
use crate::equivalence::enumeration_index;
use crate::error::{Error, Result};

/// How a configuration follows the path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum FollowMethod {
    /// The simple robot's inverse kinematics by subproblem 2, computed once
    /// for the path, replayed through each configuration's generated forward
    /// kinematics ([`replay_simple`]). For pools with the paper's 2-DOF
    /// rotary module (SPEC §4, Table 4).
    SimpleIk(SimpleIkSettings),
    /// Rotation increments from the path-based map, computed once for the
    /// path, and the translation they leave from the prismatic modules
    /// ([`follow_planar`]). For planar paths (SPEC §5, Tables 2–3).
    Planar(MapSettings),
}

impl FollowMethod {
    /// The method the paper uses for `catalog`: [`FollowMethod::SimpleIk`]
    /// (with [`SimpleIkSettings::paper`]) when it has a `rotary_zx` module,
    /// else [`FollowMethod::Planar`] with [`FollowMethod::planar_map`].
    pub fn for_catalog(catalog: &Catalog) -> Self {
        let rotary_zx = catalog
            .modules()
            .iter()
            .any(|m| m.kind() == ModuleKind::RotaryZx);
        if rotary_zx {
            FollowMethod::SimpleIk(SimpleIkSettings::paper())
        } else {
            FollowMethod::Planar(Self::planar_map())
        }
    }

    /// Map settings for [`FollowMethod::Planar`]: the normal fitted to within
    /// 1 nm, d = 1 m. Only the rotation increments of the map are used, and
    /// they do not depend on d (any d > 0 gives the same θ_k, Eq. 8).
    pub fn planar_map() -> MapSettings {
        MapSettings {
            com_distance_m: 1.0,
            normal: modik_path::PlaneNormal::Fitted { tolerance_m: 1e-9 },
        }
    }
}

/// Everything that decides an evaluation besides the pool, configuration
/// and path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvaluationSettings {
    /// How each configuration follows the path.
    pub method: FollowMethod,
    /// The joint values at the first path point.
    pub start: JointStart,
    /// Weights of the cost terms.
    pub weights: CostWeights,
    /// A configuration reaches the path when its largest path error is at
    /// most this, m.
    pub reach_tol_m: f64,
    /// How labels are written: `(1234)` or `(1-2-3)`.
    pub label_style: LabelStyle,
}

/// Largest path error, m, at which a configuration still counts as
/// reaching the path in the paper's settings: replaying an exact map
/// accumulates about ε per step, ≈ 1e-12 m over 10⁴ steps, so 1 nm separates
/// round-off from real error by three orders of magnitude.
const PAPER_REACH_TOL_M: f64 = 1e-9;

impl EvaluationSettings {
    /// The paper's simple robot on the curved sinusoid (Table 4): subproblem
    /// 2 about the origin, every joint starting at 0, the unweighted cost,
    /// compact labels `(1234)`.
    pub fn simple_robot() -> Self {
        Self {
            method: FollowMethod::SimpleIk(SimpleIkSettings::paper()),
            start: JointStart::Lower,
            weights: CostWeights::paper(),
            reach_tol_m: PAPER_REACH_TOL_M,
            label_style: LabelStyle::Compact,
        }
    }

    /// The paper's three-stage robot on the planar sinusoid (Table 3): the
    /// planar method, every joint at the lower end of its range (the home of
    /// Eq. 50), the unweighted cost, dashed labels `(1-2-3)`.
    pub fn three_stage_robot() -> Self {
        Self {
            method: FollowMethod::Planar(FollowMethod::planar_map()),
            start: PlanarSettings::paper().start,
            label_style: LabelStyle::Dashed,
            ..Self::simple_robot()
        }
    }

    /// Settings for any catalog: [`FollowMethod::for_catalog`], joints at the
    /// lower end of their ranges, the unweighted cost, compact labels when
    /// every module label is one character, dashed otherwise.
    pub fn for_catalog(catalog: &Catalog) -> Self {
        let compact = catalog
            .modules()
            .iter()
            .all(|m| m.label().chars().count() == 1);
        Self {
            method: FollowMethod::for_catalog(catalog),
            label_style: if compact {
                LabelStyle::Compact
            } else {
                LabelStyle::Dashed
            },
            ..Self::simple_robot()
        }
    }

    /// Checks the weights and the tolerance.
    ///
    /// # Errors
    /// [`Error::InvalidWeight`] and [`Error::InvalidReachTolerance`].
    pub fn validate(&self) -> Result<()> {
        self.weights.validate()?;
        if !(self.reach_tol_m.is_finite() && self.reach_tol_m >= 0.0) {
            return Err(Error::InvalidReachTolerance {
                value: self.reach_tol_m,
            });
        }
        Ok(())
    }
}

/// What one configuration does on the path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// The configuration (module indices into the catalog, from the base).
    pub configuration: Configuration,
    /// Its position in the pool's enumeration (shorter first, then
    /// lexicographic); breaks ties in a ranking.
    pub index: u64,
    /// The paper's label, e.g. `(124)` or `(3-1-2)`.
    pub label: String,
    /// Number of modules.
    pub modules: usize,
    /// Number of joints (degrees of freedom).
    pub dof: usize,
    /// The weighted cost `Σ w · term`.
    pub cost: f64,
    /// The cost terms, unweighted.
    pub cost_terms: CostTerms,
    /// Mean path error after re-aligning the start (Eq. 10), m.
    pub mean_error_m: f64,
    /// Largest path error, m.
    pub max_error_m: f64,
    /// Root-mean-square path error, m.
    pub rms_error_m: f64,
    /// 1-norm of the path error `Σ_k |ε_k|` (Tables 2–3), m.
    pub one_norm_error_m: f64,
    /// Mean of the per-step errors (what the modules could not do in each
    /// step), m.
    pub mean_step_error_m: f64,
    /// Whether the largest path error is within the reach tolerance.
    pub reachable: bool,
    /// Number of steps in which a joint range cut an increment (the motion
    /// asked for would have violated a joint limit).
    pub limit_steps: usize,
    /// Arithmetic operations (multiplications, additions, divisions) of one
    /// step, counted by running the step (the IK step and the configuration's
    /// forward kinematics); `None` for the planar method, whose step is not
    /// instrumented.
    pub operations_per_step: Option<u64>,
    /// The label of the configuration whose evaluation this is: its own, or
    /// that of a provably identical one evaluated in its place.
    pub evaluated_as: String,
}

/// What is computed once per path and shared by every configuration.
#[derive(Debug, Clone)]
enum Prepared {
    Simple(SimpleIkMap),
    Planar(PathMap),
}

/// Evaluates configurations of one pool on one path: the path's map is
/// computed once in [`Evaluator::new`], then [`Evaluator::evaluate`] is a
/// pure function of the configuration (safe to call from many threads).
#[derive(Debug, Clone)]
pub struct Evaluator<'a> {
    catalog: &'a Catalog,
    settings: EvaluationSettings,
    prepared: Prepared,
}

impl<'a> Evaluator<'a> {
    /// Prepares the evaluation of `catalog`'s configurations on `path`.
    ///
    /// # Errors
    /// Those of [`EvaluationSettings::validate`], [`Error::PoolTooLarge`],
    /// [`Error::Path`] (e.g. a non-planar path for the planar method) and
    /// [`Error::Settings`] for invalid IK settings.
    pub fn new(catalog: &'a Catalog, path: &Path, settings: &EvaluationSettings) -> Result<Self> {
        settings.validate()?;
        if modik_modular::configuration_count(catalog.len()).is_none() {
            return Err(Error::PoolTooLarge {
                modules: catalog.len(),
            });
        }
        let prepared = match &settings.method {
            FollowMethod::SimpleIk(ik) => Prepared::Simple(
                simple_ik(path, ik).map_err(|error| Error::Settings(Box::new(error)))?,
            ),
            FollowMethod::Planar(map) => Prepared::Planar(map_path(path, map)?),
        };
        Ok(Self {
            catalog,
            settings: settings.clone(),
            prepared,
        })
    }

    /// The pool.
    pub fn catalog(&self) -> &'a Catalog {
        self.catalog
    }

    /// The settings.
    pub fn settings(&self) -> &EvaluationSettings {
        &self.settings
    }

    /// Evaluates `configuration` (which must belong to the pool).
    ///
    /// # Errors
    /// [`Error::Configuration`] when the start values do not fit it.
    ///
    /// # Panics
    /// If the configuration was not built for this evaluator's catalog.
    #[track_caller]
    pub fn evaluate(&self, configuration: &Configuration) -> Result<Evaluation> {
        let label = configuration.label(self.catalog, self.settings.label_style);
        let wrap = |error| Error::Configuration {
            label: label.clone(),
            error: Box::new(error),
        };
        let robot = ModularRobot::new(self.catalog, configuration).map_err(wrap)?;
        let (run, operations_per_step) = match &self.prepared {
            Prepared::Simple(map) => {
                let run = replay_simple(&robot, map, &self.settings.start).map_err(wrap)?;
                let operations = step_operations(&robot, map, &run);
                (run, Some(operations))
            }
            Prepared::Planar(map) => {
                let follow = PlanarSettings {
                    start: self.settings.start.clone(),
                };
                (follow_planar(&robot, map, &follow).map_err(wrap)?, None)
            }
        };
        let cost_terms = CostTerms::of_run(&robot, &run);
        Ok(Evaluation {
            index: enumeration_index(self.catalog.len(), configuration.indices()),
            configuration: configuration.clone(),
            modules: configuration.len(),
            dof: robot.dof(),
            cost: cost_terms.weighted(&self.settings.weights),
            cost_terms,
            mean_error_m: run.error.mean_m,
            max_error_m: run.error.max_m,
            rms_error_m: run.error.rms_m,
            one_norm_error_m: run.error.one_norm_m,
            mean_step_error_m: run.step_error.mean_m,
            reachable: run.error.max_m <= self.settings.reach_tol_m,
            limit_steps: run.clamped_steps.len(),
            operations_per_step,
            evaluated_as: label.clone(),
            label,
        })
    }
}

/// Operations of the first step, at the increments the run took there.
fn step_operations(robot: &ModularRobot, map: &SimpleIkMap, run: &ConfigurationRun) -> u64 {
    let points = map.path().points();
    let (before, after) = (run.trajectory.sample(0), run.trajectory.sample(1));
    let increments: Vec<f64> = after.iter().zip(before).map(|(a, b)| a - b).collect();
    count_step_operations(robot, &points[0], &points[1], &increments, map.settings())
        .total
        .arithmetic()
}

/// Evaluates one configuration of `catalog` on `path`: the pure function of
/// SPEC §8. To evaluate many, build one [`Evaluator`] (it maps the path
/// once).
///
/// # Errors
/// Those of [`Evaluator::new`] and [`Evaluator::evaluate`].
///
/// # Panics
/// If the configuration was not built for `catalog`.
#[track_caller]
pub fn evaluate(
    catalog: &Catalog,
    configuration: &Configuration,
    path: &Path,
    settings: &EvaluationSettings,
) -> Result<Evaluation> {
    Evaluator::new(catalog, path, settings)?.evaluate(configuration)
}

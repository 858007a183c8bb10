//! Evaluating one configuration on a path: a pure function of (pool,
//! configuration, path, settings).

use std::ops::ControlFlow;

use modik_mapping::{
    ClosestSettings, ClosestTrack, StartSolutions, start_seeds, track_closest_while,
};
use modik_modular::{
    Aim, BranchRule, Catalog, Configuration, ConfigurationRun, JointStart, JointTrajectory,
    LabelStyle, ModularRobot, Placed, Placement, ReferenceOperations, enumeration_index,
    follow_planar, follow_simple, planar_applies, simple_ik_applies,
};
use modik_path::{MapSettings, Path, PathMap, map_path};
use serde::{Deserialize, Serialize};

use crate::bound::{KeyBound, PathBall, RunSoFar};
use crate::cost::{CostSum, CostTerms, CostWeights};
use crate::equivalence::module_identities;
use crate::error::{Error, Result};
use crate::sort::{Key, SortKey};

/// How configurations are screened.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FollowMethod {
    /// Per configuration, the cheapest method whose step model covers all of
    /// its joints: [`Method::SimpleIk`] where its revolute joints are one
    /// `rotary_zx` module, else [`Method::Planar`] where the path is planar
    /// and its revolute joints turn about the plane's normal, else
    /// [`Method::Track`].
    Auto,
    /// [`Method::SimpleIk`] with this branch rule wherever it applies, the
    /// tracker elsewhere.
    SimpleIk(BranchRule),
    /// [`Method::Planar`] with this map wherever it applies, the tracker
    /// elsewhere; the path must be planar.
    Planar(MapSettings),
    /// [`Method::Track`] for every configuration.
    Track,
}

modik_geometry::impl_names!(FollowMethod, "method");

impl FollowMethod {
    /// Every method, as its name means it: simple-ik with the
    /// [`BranchRule::SmallestMagnitude`] rule and planar with
    /// [`FollowMethod::planar_map`].
    pub const ALL: [FollowMethod; 4] = [
        FollowMethod::Auto,
        FollowMethod::SimpleIk(BranchRule::SmallestMagnitude),
        FollowMethod::Planar(FollowMethod::planar_map()),
        FollowMethod::Track,
    ];

    /// The name users type (`--method`, `method=`) and JSON uses: `auto`,
    /// `simple-ik`, `planar`, `track`.
    pub fn name(&self) -> &'static str {
        match self {
            FollowMethod::Auto => "auto",
            FollowMethod::SimpleIk(_) => "simple-ik",
            FollowMethod::Planar(_) => "planar",
            FollowMethod::Track => "track",
        }
    }

    /// Map settings for the planar method: the normal fitted to within
    /// 1 nm, d = 1 m. Only the rotation increments of the map are used, and
    /// they do not depend on d (any d > 0 gives the same θ_k, Eq. (8)).
    pub const fn planar_map() -> MapSettings {
        MapSettings {
            com_distance_m: 1.0,
            normal: modik_path::PlaneNormal::Fitted { tolerance_m: 1e-9 },
        }
    }
}

/// The method that followed a configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Subproblem 2 about the rotary module's centre, the translation from
    /// the prismatic modules (`modik_modular::follow_simple`).
    SimpleIk,
    /// Rotations from the path-based map, the translation from the
    /// prismatic modules (`modik_modular::follow_planar`).
    Planar,
    /// The exact tracker on the configuration's chain
    /// (`modik_mapping::track_closest`): bounded Levenberg–Marquardt to
    /// 1 nm or the closest reachable point, ranges enforced.
    Track,
}

impl Method {
    /// The name used on the command line, in tables and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Method::SimpleIk => "simple-ik",
            Method::Planar => "planar",
            Method::Track => "track",
        }
    }
}

/// Everything that decides an evaluation besides the pool, configuration
/// and path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvaluationSettings {
    /// How each configuration is screened.
    pub method: FollowMethod,
    /// Where the path lies and which point of the robot follows it.
    pub placement: Placement,
    /// The joint values at the start.
    pub start: JointStart,
    /// Weights of the cost terms.
    pub weights: CostWeights,
    /// A sample is followed when its error is at most this, and a
    /// configuration reaches the path when every sample is, m.
    pub reach_tol_m: f64,
    /// How labels are written: `(1234)` or `(1-2-3)`.
    pub label_style: LabelStyle,
}

/// Largest path error, m, at which a sample of the paper's robots still
/// counts as followed: the tracker's tolerance, three orders of magnitude
/// above the round-off of a chain's forward kinematics (≈ 1e-12 m at a few
/// metres).
const REACH_TOL_M: f64 = 1e-9;

/// Largest path error, m, at which a sample counts as followed for any
/// catalog (`modik rank --tolerance`): a micrometre, far below what a
/// machine's process path asks and far above the tracker's 1 nm.
pub const FOLLOW_TOL_M: f64 = 1e-6;

impl EvaluationSettings {
    /// The paper's simple robot on the curved sinusoid (Table 4): every
    /// joint starting at 0, the path point as the tool
    /// ([`Placement::ToolAtPath`]), the unweighted cost, compact labels
    /// `(1234)`.
    pub fn simple_robot() -> Self {
        Self {
            method: FollowMethod::Auto,
            placement: Placement::ToolAtPath,
            start: JointStart::Lower,
            weights: CostWeights::paper(),
            reach_tol_m: REACH_TOL_M,
            label_style: LabelStyle::Compact,
        }
    }

    /// The paper's three-stage robot on the planar sinusoid (Table 3):
    /// every joint at the lower end of its range (the home of Eq. (50)), the
    /// path inserted at the tool ([`Placement::PathAtTool`]), the unweighted
    /// cost, dashed labels `(1-2-3)`.
    pub fn three_stage_robot() -> Self {
        Self {
            placement: Placement::PathAtTool,
            label_style: LabelStyle::Dashed,
            ..Self::simple_robot()
        }
    }

    /// Settings for any catalog: [`FollowMethod::Auto`], the path in the
    /// base frame ([`Placement::Absolute`]), a free start
    /// ([`JointStart::Free`]), the unweighted cost, a sample followed within
    /// [`FOLLOW_TOL_M`], compact labels when every module label is one
    /// character, dashed otherwise.
    pub fn for_catalog(catalog: &Catalog) -> Self {
        let compact = catalog
            .modules()
            .iter()
            .all(|m| m.label().chars().count() == 1);
        Self {
            placement: Placement::Absolute,
            start: JointStart::Free,
            reach_tol_m: FOLLOW_TOL_M,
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

/// What one method's joint trajectory does on the path: every number is
/// computed from the reported joint values through the configuration's own
/// forward kinematics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// The weighted cost `Σ w · term`.
    pub cost: f64,
    /// The cost terms, unweighted.
    pub cost_terms: CostTerms,
    /// Mean of `|target_k − p̂_k|` over all samples (Eq. (10)), m.
    pub mean_error_m: f64,
    /// Largest `|target_k − p̂_k|`, m.
    pub max_error_m: f64,
    /// Root-mean-square error, m.
    pub rms_error_m: f64,
    /// 1-norm of the error `Σ_k |ε_k|` (Tables 2–3), m.
    pub one_norm_error_m: f64,
    /// Whether every sample is followed within the reach tolerance.
    pub reachable: bool,
    /// Fraction of the samples followed within the reach tolerance.
    pub fraction_followed: f64,
    /// The first sample whose error exceeds the reach tolerance.
    pub first_off_path_sample: Option<usize>,
    /// Largest change of one joint between consecutive samples, m or rad.
    pub max_joint_jump: f64,
    /// Samples at which a joint range cut or held the motion.
    pub limit_steps: usize,
    /// Smallest singular value of the position Jacobian along the path
    /// (the tracker only), m or 1.
    pub min_sigma: Option<f64>,
}

impl Metrics {
    /// The first number that is not finite, by name, or `None` when every
    /// number is finite (as every [`Evaluation`] guarantees).
    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        self.non_negative()
            .into_iter()
            .find(|(_, value)| !value.is_finite())
    }
}

/// Largest relative difference at which a number of a part counts as the
/// one the merge's own evaluation gives: an evaluation is a pure function,
/// so on one machine the two agree to the bit; this leaves room for
/// another machine's round-off through a tracked run, and no room for a
/// forged number.
const SAME_NUMBER_REL: f64 = 1e-9;

/// Largest absolute difference at which two numbers near zero count as
/// one (m, kg m² or 1): the round-off of a chain's forward kinematics at a
/// few metres.
const SAME_NUMBER_ABS: f64 = 1e-12;

impl Metrics {
    /// The numbers, by name, that must be finite and non-negative.
    fn non_negative(&self) -> [(&'static str, f64); 10] {
        let t = &self.cost_terms;
        [
            ("actuation cost term", t.actuation),
            ("inertia cost term", t.inertia),
            ("error cost term", t.error),
            ("cost", self.cost),
            ("mean error", self.mean_error_m),
            ("max error", self.max_error_m),
            ("rms error", self.rms_error_m),
            ("1-norm error", self.one_norm_error_m),
            ("max joint jump", self.max_joint_jump),
            ("smallest singular value", self.min_sigma.unwrap_or(0.0)),
        ]
    }

    /// The first number that cannot be an evaluation's on a path of
    /// `samples` points (a part read from a file is not trusted): by name,
    /// its value and what is wrong. Every number must be finite and
    /// non-negative, the fraction followed in [0, 1], the cost its terms
    /// weighted by `weights` (to the round-off of the sum), `reachable`
    /// and the first off-path sample what the largest error and
    /// `reach_tol_m` give, sample numbers below `samples`.
    pub(crate) fn first_invalid(
        &self,
        weights: &CostWeights,
        reach_tol_m: f64,
        samples: usize,
    ) -> Option<(&'static str, String, String)> {
        if let Some((name, value)) = self
            .non_negative()
            .into_iter()
            .find(|(_, value)| !(value.is_finite() && *value >= 0.0))
        {
            let problem = "not a finite non-negative number".to_owned();
            return Some((name, number(value), problem));
        }
        if !(0.0..=1.0).contains(&self.fraction_followed) {
            let problem = "not a fraction in [0, 1]".to_owned();
            return Some(("fraction followed", number(self.fraction_followed), problem));
        }
        let t = &self.cost_terms;
        let weighted = t.weighted(weights);
        let magnitude = (weights.actuation * t.actuation).abs()
            + (weights.inertia * t.inertia).abs()
            + (weights.error * t.error).abs();
        if (self.cost - weighted).abs() > 4.0 * f64::EPSILON * magnitude {
            let problem = format!("its cost terms, weighted, give {}", number(weighted));
            return Some(("cost", number(self.cost), problem));
        }
        let reachable = self.max_error_m <= reach_tol_m;
        if self.reachable != reachable {
            let problem = format!(
                "its max error is {} m and the tolerance {} m",
                number(self.max_error_m),
                number(reach_tol_m)
            );
            return Some(("reachable", self.reachable.to_string(), problem));
        }
        let off_path = self.first_off_path_sample;
        if off_path.is_some() == reachable || off_path.is_some_and(|k| k >= samples) {
            let problem = format!(
                "the path has {samples} samples and the result is {}reachable",
                if reachable { "" } else { "not " }
            );
            return Some(("first off-path sample", format!("{off_path:?}"), problem));
        }
        if self.limit_steps > samples {
            let problem = format!("the path has {samples} samples");
            return Some(("limit steps", self.limit_steps.to_string(), problem));
        }
        None
    }

    /// The first number of `self` (a part's) that differs from `other`'s
    /// (the merge's own): by name, the two values. Numbers within
    /// [`SAME_NUMBER_REL`] relative or [`SAME_NUMBER_ABS`] absolute are
    /// the same.
    pub(crate) fn first_difference(
        &self,
        other: &Metrics,
    ) -> Option<(&'static str, String, String)> {
        let same = |a: f64, b: f64| {
            (a - b).abs() <= SAME_NUMBER_ABS.max(SAME_NUMBER_REL * a.abs().max(b.abs()))
        };
        let numbers = self.non_negative().into_iter().zip(other.non_negative());
        let fraction = [(
            ("fraction followed", self.fraction_followed),
            ("fraction followed", other.fraction_followed),
        )];
        if let Some(((name, a), (_, b))) = numbers
            .chain(fraction)
            .find(|((_, a), (_, b))| !same(*a, *b))
        {
            return Some((name, number(a), number(b)));
        }
        let exact = [
            (
                "reachable",
                self.reachable.to_string(),
                other.reachable.to_string(),
            ),
            (
                "first off-path sample",
                format!("{:?}", self.first_off_path_sample),
                format!("{:?}", other.first_off_path_sample),
            ),
            (
                "limit steps",
                self.limit_steps.to_string(),
                other.limit_steps.to_string(),
            ),
            (
                "smallest singular value",
                presence(self.min_sigma).to_owned(),
                presence(other.min_sigma).to_owned(),
            ),
        ];
        exact.into_iter().find(|(_, a, b)| a != b)
    }
}

/// `value` as a part's error message writes it: in full, or with an
/// exponent below 1e-4 or from 1e16 (where `Display` writes a row of
/// zeros).
pub(crate) fn number(value: f64) -> String {
    if value != 0.0 && value.is_finite() && !(1e-4..1e16).contains(&value.abs()) {
        format!("{value:e}")
    } else {
        value.to_string()
    }
}

/// `present` or `absent`.
fn presence<T>(value: Option<T>) -> &'static str {
    if value.is_some() { "present" } else { "absent" }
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
    /// The method that screened it.
    pub method: Method,
    /// The screen's numbers.
    #[serde(flatten)]
    pub screen: Metrics,
    /// Arithmetic operations (multiplications, additions, divisions) of one
    /// step in the paper's dense formulation: a reference count of the IK
    /// step and one dense 4 × 4 product per joint, not of what modik runs
    /// ([`ReferenceOperations`]); `None` unless screened by
    /// [`Method::SimpleIk`].
    pub operations_per_step: Option<u64>,
    /// The label of the configuration whose evaluation this is: its own, or
    /// that of a provably identical one evaluated in its place.
    pub evaluated_as: String,
    /// The exact tracker's numbers, when the configuration was verified
    /// (`None` when it was not, or when the tracker screened it).
    pub verified: Option<Metrics>,
}

impl Evaluation {
    /// The best-founded numbers: the verified ones where there are, else
    /// the screen's.
    pub fn metrics(&self) -> &Metrics {
        self.verified.as_ref().unwrap_or(&self.screen)
    }
}

/// One configuration followed along the placed path by one method: the
/// robot, the placed path, the run and what the method reports beyond it.
#[derive(Debug, Clone)]
pub struct Followed {
    /// The configuration compiled.
    pub robot: ModularRobot,
    /// The path placed against it.
    pub placed: Placed,
    /// Its joint trajectory and the tool's path.
    pub run: ConfigurationRun,
    /// The method that followed it.
    pub method: Method,
    /// Smallest singular value of the position Jacobian along the path (the
    /// tracker only).
    pub min_sigma: Option<f64>,
}

/// A configuration compiled, its start values, and the path placed against
/// it: what evaluating it and bounding it share.
struct Prepared {
    robot: ModularRobot,
    q_start: Vec<f64>,
    placed: Placed,
}

/// Evaluates configurations of one pool on one path: what depends only on
/// the path is computed once in [`Evaluator::new`], then
/// [`Evaluator::evaluate`] is a pure function of the configuration (safe to
/// call from many threads).
#[derive(Debug, Clone)]
pub struct Evaluator<'a> {
    catalog: &'a Catalog,
    path: Path,
    settings: EvaluationSettings,
    /// The path-based map, when the path is planar (always for
    /// [`FollowMethod::Planar`]).
    planar: Option<PathMap>,
    tracker: ClosestSettings,
    /// The reference operation counts, counted once.
    operations: ReferenceOperations,
    /// A ball holding the path, for the reach bound.
    ball: PathBall,
    /// Per catalog module, its identity ([`module_identities`]): the seeds
    /// of a free start take their dimensions from it.
    identities: Vec<usize>,
}

impl<'a> Evaluator<'a> {
    /// Prepares the evaluation of `catalog`'s configurations on `path`.
    ///
    /// # Errors
    /// Those of [`EvaluationSettings::validate`], [`Error::PoolTooLarge`],
    /// and [`Error::Path`] for [`FollowMethod::Planar`] on a path that is not
    /// planar.
    pub fn new(catalog: &'a Catalog, path: &Path, settings: &EvaluationSettings) -> Result<Self> {
        settings.validate()?;
        if modik_modular::configuration_count(catalog.len()).is_none() {
            return Err(Error::PoolTooLarge {
                modules: catalog.len(),
            });
        }
        let planar = match &settings.method {
            FollowMethod::Planar(map) => Some(map_path(path, map)?),
            // A path that is not planar leaves the planar method out.
            FollowMethod::Auto => map_path(path, &FollowMethod::planar_map()).ok(),
            FollowMethod::SimpleIk(_) | FollowMethod::Track => None,
        };
        Ok(Self {
            catalog,
            path: path.clone(),
            settings: settings.clone(),
            planar,
            // The tracker converges to its own 1 nm, or to a tighter
            // tolerance where one is asked for.
            tracker: ClosestSettings {
                position_tol_m: settings
                    .reach_tol_m
                    .min(ClosestSettings::reference().position_tol_m)
                    .max(f64::MIN_POSITIVE),
                ..ClosestSettings::reference()
            },
            operations: ReferenceOperations::count(),
            ball: PathBall::of(path),
            identities: module_identities(catalog),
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

    /// Screens `configuration` (which must belong to the pool) with the
    /// settings' method.
    ///
    /// # Errors
    /// [`Error::Configuration`] when the start values do not fit it,
    /// [`Error::Tracker`] when the tracker fails on it, and
    /// [`Error::NonFiniteMetric`] when its numbers overflow (every number of
    /// an `Ok` evaluation is finite).
    ///
    /// # Panics
    /// If the configuration was not built for this evaluator's catalog.
    #[track_caller]
    pub fn evaluate(&self, configuration: &Configuration) -> Result<Evaluation> {
        let prepared = self.prepare(configuration)?;
        let followed = self.follow_prepared(configuration, prepared, None, None)?;
        self.evaluation_of(configuration, &followed)
    }

    /// [`Evaluator::evaluate`], unless its key `sort_by` is shown to exceed
    /// `threshold`: `None` then. Before anything is followed,
    /// [`Evaluator::lower_bound`] may show it; a configuration the exact
    /// tracker screens is also stopped after the first sample at which what
    /// the samples so far cost ([`CostSum`]), with the least the samples
    /// still to come can add, exceeds `threshold` (every term only grows
    /// from sample to sample): their reach bound, and for the cost, once
    /// the first sample is tracked, the least that moving the tool from
    /// where it was then to each later target costs (or the error of not
    /// getting there), from the masses, inertias and axes of the
    /// configuration.
    ///
    /// # Errors
    /// As [`Evaluator::evaluate`].
    ///
    /// # Panics
    /// If the configuration was not built for this evaluator's catalog.
    #[track_caller]
    pub fn evaluate_below(
        &self,
        configuration: &Configuration,
        sort_by: SortKey,
        threshold: Key,
    ) -> Result<Option<Evaluation>> {
        let prepared = self.prepare(configuration)?;
        let Some(limit) = self.limit(&prepared, sort_by, threshold) else {
            return Ok(None);
        };
        let followed = self.follow_prepared(configuration, prepared, None, limit)?;
        if followed.run.trajectory.sample_count() < followed.placed.targets.len() {
            // Stopped by the limit.
            return Ok(None);
        }
        self.evaluation_of(configuration, &followed).map(Some)
    }

    /// [`Evaluator::evaluate_below`] of the exact tracker's numbers: the
    /// configuration's evaluation with its numbers verified (the screen's
    /// own where the tracker screened it), unless the verified key is shown
    /// to exceed `threshold` (`None` then: before the tracker runs, by the
    /// reach bound, or part-way through each of its runs).
    ///
    /// # Errors
    /// As [`Evaluator::evaluate`].
    ///
    /// # Panics
    /// If the evaluation was not made by an evaluator of this catalog.
    #[track_caller]
    pub fn verify_below(
        &self,
        evaluation: Evaluation,
        sort_by: SortKey,
        threshold: Key,
    ) -> Result<Option<Evaluation>> {
        if evaluation.method == Method::Track {
            return Ok(Some(Evaluation {
                verified: Some(evaluation.screen),
                ..evaluation
            }));
        }
        let prepared = self.prepare(&evaluation.configuration)?;
        let Some(limit) = self.limit(&prepared, sort_by, threshold) else {
            return Ok(None);
        };
        let followed = self.follow_prepared(
            &evaluation.configuration,
            prepared,
            Some(Method::Track),
            limit,
        )?;
        if followed.run.trajectory.sample_count() < followed.placed.targets.len() {
            return Ok(None);
        }
        Ok(Some(Evaluation {
            verified: Some(self.metrics(&followed, || evaluation.label.clone())?),
            ..evaluation
        }))
    }

    /// The limit of a run of `prepared` whose key `sort_by` must not exceed
    /// `threshold`: `None` when its reach bound already rules it out,
    /// `Some(None)` when nothing can stop it part-way.
    fn limit(
        &self,
        prepared: &Prepared,
        sort_by: SortKey,
        threshold: Key,
    ) -> Option<Option<(KeyBound, Key)>> {
        if threshold == Key::UNBOUNDED {
            return Some(None);
        }
        let bound = KeyBound::new(
            &prepared.placed,
            &self.ball,
            sort_by,
            self.settings.weights,
            self.settings.reach_tol_m,
        );
        if bound.rules_out(&RunSoFar::default(), threshold) {
            return None;
        }
        Some(bound.grows_with_samples().then_some((bound, threshold)))
    }

    /// The evaluation of a configuration followed along the whole path.
    fn evaluation_of(
        &self,
        configuration: &Configuration,
        followed: &Followed,
    ) -> Result<Evaluation> {
        let label = configuration.label(self.catalog, self.settings.label_style);
        let operations_per_step = (followed.method == Method::SimpleIk).then(|| {
            let kinds = followed.robot.chain().joints().iter().map(|j| j.kind);
            self.operations.step(kinds).total.arithmetic()
        });
        Ok(Evaluation {
            index: enumeration_index(self.catalog.len(), configuration.indices()),
            configuration: configuration.clone(),
            modules: configuration.len(),
            dof: followed.robot.dof(),
            method: followed.method,
            screen: self.metrics(followed, || label.clone())?,
            operations_per_step,
            evaluated_as: label.clone(),
            label,
            verified: None,
        })
    }

    /// `evaluation` with its configuration verified by the exact tracker
    /// (the screen's own numbers where the tracker screened it).
    ///
    /// # Errors
    /// As [`Evaluator::evaluate`].
    ///
    /// # Panics
    /// If the configuration was not built for this evaluator's catalog.
    #[track_caller]
    pub fn verify(&self, evaluation: Evaluation) -> Result<Evaluation> {
        if evaluation.method == Method::Track {
            return Ok(Evaluation {
                verified: Some(evaluation.screen),
                ..evaluation
            });
        }
        let followed = self.follow(&evaluation.configuration, Some(Method::Track))?;
        Ok(Evaluation {
            verified: Some(self.metrics(&followed, || evaluation.label.clone())?),
            ..evaluation
        })
    }

    /// Follows the placed path with `configuration` by `method`, or by the
    /// method the settings choose for it when `None`.
    ///
    /// # Errors
    /// As [`Evaluator::evaluate`].
    ///
    /// # Panics
    /// If the configuration was not built for this evaluator's catalog.
    #[track_caller]
    pub fn follow(
        &self,
        configuration: &Configuration,
        method: Option<Method>,
    ) -> Result<Followed> {
        let prepared = self.prepare(configuration)?;
        self.follow_prepared(configuration, prepared, method, None)
    }

    /// `configuration` compiled, its start values and the path placed
    /// against it.
    fn prepare(&self, configuration: &Configuration) -> Result<Prepared> {
        let wrap = |error| Error::Configuration {
            label: configuration.label(self.catalog, self.settings.label_style),
            error: Box::new(error),
        };
        let robot = ModularRobot::new(self.catalog, configuration).map_err(wrap)?;
        let q_start = self.settings.start.resolve(&robot).map_err(wrap)?;
        let placed = self
            .settings
            .placement
            .place(robot.chain(), &self.path, &q_start)
            .map_err(wrap)?;
        Ok(Prepared {
            robot,
            q_start,
            placed,
        })
    }

    /// Follows a prepared configuration. With a `limit` (a bound of the key
    /// and the threshold it must not exceed), the tracker stops after the
    /// sample at which the bound exceeds it, and the run then holds fewer
    /// samples than the path (the other methods always follow all of it).
    fn follow_prepared(
        &self,
        configuration: &Configuration,
        prepared: Prepared,
        method: Option<Method>,
        limit: Option<(KeyBound, Key)>,
    ) -> Result<Followed> {
        let label = || configuration.label(self.catalog, self.settings.label_style);
        let wrap = |error| Error::Configuration {
            label: label(),
            error: Box::new(error),
        };
        let Prepared {
            robot,
            q_start,
            placed,
        } = prepared;
        let method = method.unwrap_or_else(|| self.choose(&robot, &q_start));
        let (run, min_sigma) = match method {
            Method::SimpleIk => {
                let rule = match self.settings.method {
                    FollowMethod::SimpleIk(rule) => rule,
                    _ => BranchRule::SmallestMagnitude,
                };
                let run =
                    follow_simple(&robot, &placed, &q_start, rule, Aim::Target).map_err(wrap)?;
                (run, None)
            }
            Method::Planar => {
                let map = self
                    .planar
                    .as_ref()
                    .ok_or_else(|| Error::NotPlanar { label: label() })?;
                (
                    follow_planar(&robot, &placed, &q_start, map, Aim::Target).map_err(wrap)?,
                    None,
                )
            }
            Method::Track => {
                let (track, ruled_out) =
                    self.track(configuration, &robot, &placed, &q_start, limit.as_ref())?;
                let min_sigma = track.samples().iter().map(|s| s.sigma_min).reduce(f64::min);
                // A run ruled out by the limit is reported as stopped: short
                // of the path's end, by one sample if it went to the end.
                let samples = if ruled_out {
                    track.len().min(placed.targets.len().saturating_sub(1))
                } else {
                    track.len()
                };
                let dof = robot.dof();
                let run = ConfigurationRun::new(
                    placed
                        .chain
                        .joints()
                        .iter()
                        .map(|j| j.name.clone())
                        .collect(),
                    JointTrajectory::from_values(
                        dof,
                        track.joint_values()[..samples * dof].to_vec(),
                    ),
                    track.achieved_m()[..samples].to_vec(),
                    &placed.targets[..samples],
                    track
                        .limited_samples()
                        .into_iter()
                        .filter(|&k| k < samples)
                        .collect(),
                );
                (run, min_sigma)
            }
        };
        Ok(Followed {
            robot,
            placed,
            run,
            method,
            min_sigma,
        })
    }

    /// The exact tracker's run of `robot` on its placed path, and whether
    /// the limit ruled it out. From a pinned start, the one run from
    /// `q_start`. From a free start ([`JointStart::Free`], SPEC §6.1), the
    /// run from `q_start` (the middle of the ranges) first; while no run
    /// follows the path, the first sample is solved again from the next
    /// seed of [`start_seeds`] and, where that gives joint values none of
    /// the runs so far started from, the path is tracked from them, up to
    /// [`modik_mapping::START_RUNS`] runs ([`StartSolutions`]). The first
    /// run that follows the path stands;
    /// where none does, the run from the middle. Under a limit the choice
    /// is the same: a run the limit rules out while every sample so far is
    /// within the tolerance goes on until one is not (so that whether it
    /// follows the path is known), and stands, ruled out, if none is.
    fn track(
        &self,
        configuration: &Configuration,
        robot: &ModularRobot,
        placed: &Placed,
        q_start: &[f64],
        limit: Option<&(KeyBound, Key)>,
    ) -> Result<(ClosestTrack, bool)> {
        let label = || configuration.label(self.catalog, self.settings.label_style);
        let wrap = |error| Error::Tracker {
            label: label(),
            error: Box::new(error),
        };
        let free = self.settings.start == JointStart::Free;
        let first = self
            .track_from(robot, placed, q_start, limit, free)
            .map_err(wrap)?;
        if !free || self.follows(&first.0, placed) {
            return Ok(first);
        }
        let Some(target) = placed.targets.first() else {
            return Ok(first);
        };
        let dimensions = seed_dimensions(robot, &self.identities);
        let seeds = start_seeds(&placed.chain, &dimensions).into_iter().skip(1);
        let mut starts =
            StartSolutions::new(&placed.chain, *target, seeds.collect(), &self.tracker);
        starts.exclude(first.0.joints(0));
        for q in starts {
            let run = self
                .track_from(robot, placed, &q.map_err(wrap)?, limit, free)
                .map_err(wrap)?;
            if self.follows(&run.0, placed) {
                return Ok(run);
            }
        }
        Ok(first)
    }

    /// One tracked run from `q_start`, and whether `limit` ruled it out
    /// ([`Evaluator::evaluate_below`]): it stops at the sample where the
    /// bound exceeds the threshold, or, with `until_off_path`, where a
    /// sample leaves the tolerance from then on (at once if one did).
    fn track_from(
        &self,
        robot: &ModularRobot,
        placed: &Placed,
        q_start: &[f64],
        limit: Option<&(KeyBound, Key)>,
        until_off_path: bool,
    ) -> modik_mapping::Result<(ClosestTrack, bool)> {
        let tolerance_m = self.settings.reach_tol_m;
        let mut limit = limit.cloned();
        let mut sum = limit.as_ref().map(|_| CostSum::new(robot));
        let mut so_far = RunSoFar::default();
        let mut ruled_out = false;
        let mut keep_going = |track: &ClosestTrack| {
            let k = track.len() - 1;
            let error_m = track.samples()[k].error_m;
            if ruled_out {
                return if error_m > tolerance_m {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                };
            }
            let (Some((bound, threshold)), Some(sum)) = (limit.as_mut(), sum.as_mut()) else {
                return ControlFlow::Continue(());
            };
            if k == 0 {
                bound.start_at(robot, placed, track.joints(0));
            }
            sum.add(track.joints(k), error_m);
            so_far = RunSoFar {
                samples: k + 1,
                terms: sum.terms(),
                error_sum_m: so_far.error_sum_m + error_m,
                error_max_m: so_far.error_max_m.max(error_m),
            };
            if !bound.rules_out(&so_far, *threshold) {
                return ControlFlow::Continue(());
            }
            ruled_out = true;
            if until_off_path && so_far.error_max_m <= tolerance_m {
                ControlFlow::Continue(())
            } else {
                ControlFlow::Break(())
            }
        };
        let track = track_closest_while(
            &placed.chain,
            &placed.targets,
            q_start,
            &self.tracker,
            &mut keep_going,
        )?;
        Ok((track, ruled_out))
    }

    /// Whether a tracked run follows its whole placed path within the
    /// tolerance.
    fn follows(&self, track: &ClosestTrack, placed: &Placed) -> bool {
        // A run stopped short of the end does not show that it follows.
        track.len() == placed.targets.len()
            && track
                .samples()
                .iter()
                .all(|s| s.error_m <= self.settings.reach_tol_m)
    }

    /// A lower bound on `sort_by`'s key of every evaluation of
    /// `configuration` (screened or verified, by any method), from its reach
    /// alone, without following the path: the tool stays within the sphere
    /// of [`modik_geometry::reach_bound_m`] (every slide within its range, as every method
    /// keeps it), so each sample's error is at least the target's distance
    /// beyond that sphere, `d_k`. Then the error term is at least `½ Σ d_k²`,
    /// the cost at least the weighted error term (the other terms are
    /// non-negative), the mean and largest errors at least the mean and
    /// largest `d_k`. With an unlimited slide (unbounded reach) every
    /// `d_k` is 0; the actuation and inertia bounds are 0 (non-negative
    /// terms); for the operation count, and for a configuration that cannot
    /// be built, the bound is `−∞` (none).
    pub fn lower_bound(&self, configuration: &Configuration, sort_by: SortKey) -> Key {
        self.prepare(configuration)
            .map_or(Key::of(f64::NEG_INFINITY), |prepared| {
                KeyBound::new(
                    &prepared.placed,
                    &self.ball,
                    sort_by,
                    self.settings.weights,
                    self.settings.reach_tol_m,
                )
                .value(&RunSoFar::default())
            })
    }

    /// The method the settings choose for `robot` started at `q_start`.
    fn choose(&self, robot: &ModularRobot, q_start: &[f64]) -> Method {
        let simple = || simple_ik_applies(robot).is_ok();
        let planar = || {
            self.planar
                .as_ref()
                .is_some_and(|map| planar_applies(robot, q_start, &map.normal()).is_ok())
        };
        match self.settings.method {
            FollowMethod::Auto if simple() => Method::SimpleIk,
            FollowMethod::Auto if planar() => Method::Planar,
            FollowMethod::SimpleIk(_) if simple() => Method::SimpleIk,
            FollowMethod::Planar(_) if planar() => Method::Planar,
            _ => Method::Track,
        }
    }

    /// The numbers of a followed configuration.
    ///
    /// # Errors
    /// [`Error::NonFiniteMetric`] when a number overflows.
    fn metrics(&self, followed: &Followed, label: impl FnOnce() -> String) -> Result<Metrics> {
        let run = &followed.run;
        let tol = self.settings.reach_tol_m;
        let errors = &run.error.per_sample_m;
        let followed_count = errors.iter().filter(|&&e| e <= tol).count();
        let cost_terms = CostTerms::of_run(&followed.robot, run);
        let weights = self.settings.weights;
        let metrics = Metrics {
            cost: cost_terms.weighted(&weights),
            cost_terms,
            mean_error_m: run.error.mean_m,
            max_error_m: run.error.max_m,
            rms_error_m: run.error.rms_m,
            one_norm_error_m: run.error.one_norm_m,
            reachable: run.error.max_m <= tol,
            fraction_followed: followed_count as f64 / errors.len() as f64,
            first_off_path_sample: errors.iter().position(|&e| e > tol),
            max_joint_jump: run.max_joint_jump().map_or(0.0, |j| j.size),
            limit_steps: run.clamped_steps.len(),
            min_sigma: followed.min_sigma,
        };
        match metrics.first_non_finite() {
            None => Ok(metrics),
            Some((quantity, value)) => Err(Error::NonFiniteMetric {
                label: label(),
                quantity,
                value,
                terms: cost_terms,
                weights,
            }),
        }
    }
}

/// Evaluates one configuration of `catalog` on `path`: the pure function of
/// SPEC §8. To evaluate many, build one [`Evaluator`].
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

/// The sequence dimension of each of `robot`'s joints for [`start_seeds`]:
/// two per module identity of the catalog (`identities`, its module's
/// index there unless an identical module comes first), by the joint's
/// place in the module, so that configurations that differ by the order of
/// their modules, or by identical modules, get the same seeds, permuted
/// (SPEC §8.2).
fn seed_dimensions(robot: &ModularRobot, identities: &[usize]) -> Vec<usize> {
    let indices = robot.configuration().indices();
    (0..robot.dof())
        .map(|j| {
            let position = robot.position_of_joint(j);
            2 * identities[indices[position]] + (j - robot.joints_of(position).start)
        })
        .collect()
}

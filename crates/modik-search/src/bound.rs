//! Lower bounds of a configuration's key: from its reach before it is
//! followed, and along a tracked run from what the samples so far cost and
//! the least the samples still to come can add.

use modik_geometry::{Chain, JointKind, Pose, reach_bound_after_m, reach_bound_m};
use modik_modular::{ModularRobot, Placed};
use modik_path::Path;
use nalgebra::{Matrix3, Point3, Vector3};

use crate::cost::{CostTerms, CostWeights};
use crate::sort::{Key, SortKey};

/// What the samples of a run tracked so far add up to.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct RunSoFar {
    /// Number of samples tracked.
    pub(crate) samples: usize,
    /// Their cost terms ([`crate::CostSum`]).
    pub(crate) terms: CostTerms,
    /// The sum and the largest of their errors, m.
    pub(crate) error_sum_m: f64,
    pub(crate) error_max_m: f64,
}

/// Lower bounds of a configuration's key along its run: what the samples
/// tracked so far cost, plus the least the samples still to come can add —
/// from the reach bound alone (see `Evaluator::lower_bound`), and for the
/// cost, once the first sample is tracked, from what moving the tool away
/// from where it was then costs ([`KeyBound::start_at`]).
#[derive(Debug, Clone)]
pub(crate) struct KeyBound {
    sort_by: SortKey,
    weights: CostWeights,
    /// The largest error of a sample that follows the path, m.
    tolerance_m: f64,
    /// Per sample, the distance `d_s` of its target beyond the reach sphere
    /// (0 inside it, and everywhere for an unbounded reach), m.
    beyond_m: Vec<f64>,
    /// For k = 0..=N, over the samples s ≥ k still to come: `Σ d_s²`,
    /// `Σ d_s`, `max d_s`, and the least weighted cost they add.
    rest: Vec<Rest>,
}

/// See [`KeyBound::rest`].
#[derive(Debug, Clone, Copy, Default)]
struct Rest {
    squares: f64,
    sum: f64,
    max: f64,
    cost: f64,
}

/// Relative slack under which a bound is not trusted to exceed a key: the
/// bound and the key sum the same non-negative numbers, but the reach terms
/// of the samples to come are summed in another order, and reassociating a
/// sum of N non-negative terms moves it by at most about N ε relative.
fn sum_slack(samples: usize) -> f64 {
    4.0 * f64::EPSILON * (samples as f64 + 1.0)
}

/// Relative margin taken off the motion bound of [`MotionCost`]: it is a
/// continuous function of lengths, masses and inertias each computed to a
/// few ulps (and of a minimiser found to a few ulps, at which the function
/// is stationary), so rounding moves it by a few ε relative; 1e-9 covers
/// that many times over and costs nothing a ranking would notice.
const MOTION_SLACK: f64 = 1e-9;

/// A ball holding every point of a path, placed with its first point: the
/// placements only translate the path, so the ball of the placed targets is
/// this one moved with their first point.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PathBall {
    /// The centre less the first point, m.
    centre_from_first_m: Vector3<f64>,
    /// Radius, m.
    radius_m: f64,
}

impl PathBall {
    /// The ball about the centre of the points' bounding box (the radius
    /// rounded up by a few ulps).
    pub(crate) fn of(path: &Path) -> Self {
        let points = path.points();
        let first = points.first().map_or(Vector3::zeros(), |p| p.coords);
        let (low, high) = points.iter().fold((first, first), |(low, high), p| {
            (low.inf(&p.coords), high.sup(&p.coords))
        });
        let centre = (low + high) * 0.5;
        let radius_m = points
            .iter()
            .map(|p| (p.coords - centre).norm())
            .fold(0.0, f64::max);
        Self {
            centre_from_first_m: centre - first,
            radius_m: radius_m * (1.0 + 16.0 * f64::EPSILON),
        }
    }
}

impl KeyBound {
    /// The bound of a configuration's key on its placed path (`placed`),
    /// whose points lie in `ball`, a sample following the path within
    /// `tolerance_m`.
    pub(crate) fn new(
        placed: &Placed,
        ball: &PathBall,
        sort_by: SortKey,
        weights: CostWeights,
        tolerance_m: f64,
    ) -> Self {
        // Every target is within the reach sphere when the path's ball is:
        // then no sample's distance beyond it is needed (each is 0).
        let reach = reach_bound_m(&placed.chain).filter(|reach| {
            placed.targets.first().is_some_and(|first| {
                let centre = first.coords + ball.centre_from_first_m;
                reach.distance_m(&Point3::from(centre)) + ball.radius_m > reach.radius_m
            })
        });
        let beyond_m: Vec<f64> = placed
            .targets
            .iter()
            .map(|target| {
                reach.map_or(0.0, |reach| {
                    let distance = reach.distance_m(target);
                    // The round-off of the forward kinematics (a few ulps of
                    // the lengths involved) may put the tool a hair outside
                    // the sphere.
                    let slack = 64.0
                        * f64::EPSILON
                        * (reach.centre_m.coords.norm() + reach.radius_m + distance);
                    (distance - reach.radius_m - slack).max(0.0)
                })
            })
            .collect();
        let mut rest = vec![Rest::default(); beyond_m.len() + 1];
        for (k, &beyond) in beyond_m.iter().enumerate().rev() {
            let after = rest[k + 1];
            rest[k] = Rest {
                squares: after.squares + beyond * beyond,
                sum: after.sum + beyond,
                max: after.max.max(beyond),
                cost: after.cost + weights.error * 0.5 * beyond * beyond,
            };
        }
        Self {
            sort_by,
            weights,
            tolerance_m,
            beyond_m,
            rest,
        }
    }

    /// Number of samples of the path.
    fn samples(&self) -> usize {
        self.rest.len() - 1
    }

    /// Whether tracking more samples can raise the bound: not for the
    /// operation count, which no run changes.
    pub(crate) fn grows_with_samples(&self) -> bool {
        self.sort_by != SortKey::Operations
    }

    /// Tightens the cost the samples after the first can add, once the
    /// first is tracked: the displacements of a run of `robot` on its placed
    /// path (`placed`) count from the first sample's joint values
    /// `q_first`, so that every later sample costs at least [`MotionCost`]'s
    /// bound of moving the tool from where it was then to its target (or of
    /// the error left), and at least its reach bound.
    pub(crate) fn start_at(&mut self, robot: &ModularRobot, placed: &Placed, q_first: &[f64]) {
        if !matches!(self.sort_by, SortKey::Cost | SortKey::Feasible) {
            return;
        }
        let Some(model) = MotionCost::new(robot, &placed.chain, self.weights)
            .and_then(|motion| motion.at(&placed.chain, q_first))
        else {
            return;
        };
        for k in (1..self.samples()).rev() {
            let reach = self.weights.error * 0.5 * self.beyond_m[k].powi(2);
            let moved = model.least_cost(&placed.targets[k]);
            self.rest[k].cost = self.rest[k + 1].cost + reach.max(moved);
        }
    }

    /// The bound once the samples of `so_far` are tracked.
    pub(crate) fn value(&self, so_far: &RunSoFar) -> Key {
        let rest = self.rest[so_far.samples.min(self.samples())];
        let terms = so_far.terms;
        let cost = || terms.weighted(&self.weights) + rest.cost;
        match self.sort_by {
            SortKey::Feasible => {
                // A sample beyond the tolerance, tracked or bound to come,
                // means the configuration does not follow the path: its
                // shortfall is then its largest error.
                let largest = so_far.error_max_m.max(rest.max);
                Key {
                    shortfall_m: if largest > self.tolerance_m {
                        largest
                    } else {
                        0.0
                    },
                    value: cost(),
                }
            }
            SortKey::Cost => Key::of(cost()),
            SortKey::Error => Key::of(terms.error + 0.5 * rest.squares),
            SortKey::Actuation => Key::of(terms.actuation),
            SortKey::Inertia => Key::of(terms.inertia),
            SortKey::MeanError => Key::of((so_far.error_sum_m + rest.sum) / self.samples() as f64),
            SortKey::MaxError => Key::of(so_far.error_max_m.max(rest.max)),
            SortKey::Operations => Key::of(f64::NEG_INFINITY),
        }
    }

    /// Whether the key is certainly above `threshold` (see
    /// [`KeyBound::value`]): its shortfall certainly is, or both fall short
    /// by nothing and its value certainly is.
    pub(crate) fn rules_out(&self, so_far: &RunSoFar, threshold: Key) -> bool {
        let bound = self.value(so_far);
        let keep = 1.0 - sum_slack(self.samples());
        bound.shortfall_m * keep > threshold.shortfall_m
            || (bound.shortfall_m == 0.0
                && threshold.shortfall_m == 0.0
                && bound.value * keep > threshold.value)
    }
}

/// The least each joint's motion costs per squared metre of the tool's
/// motion it causes, from the structure of the configuration alone.
///
/// Take the joints from `q₀` (the first sample's values) to `q_s` one at a
/// time from the tip to the base. When joint j moves, the joints after it
/// are at `q_s` and those before at `q₀`, so the tool moves by
///
/// - `a_j Δq_j` for a prismatic joint, `a_j` its axis at `q₀`;
/// - a chord `v_j` of a circle about joint j's axis at `q₀`, orthogonal to
///   its direction `ω_j`, of length at most `r_j |θ̃_j|`, with `r_j` the
///   tool's distance from the axis at `q_s` (the distance from a joint's
///   axis depends only on the joints after it).
///
/// The cost of sample s charges each prismatic joint `½ m_j Δq_j²`, the
/// mass of its module, and each revolute joint
/// `½ (I_j + Σ_{i after} m_i d_i²) θ̃_j²` with the distances `d_i` of the
/// later modules' centres of mass from its axis at `q_s` (SPEC §5). A
/// centre of mass at most `ρ_i` from the tool has `d_i ≥ r_j − ρ_i`, so
/// the revolute charge is at least `½ k_j |v_j|²` with
///
/// ```text
/// k_j = min_{x ≥ 1/R_j} ( I_j x² + Σ_i m_i (1 − ρ_i x)₊² ),   x = 1/r_j,
/// ```
///
/// `I_j` the smallest principal moment of its module and `R_j` the largest
/// `r_j` (the reach of the part after it). With the error `½ |x_s − p₀ −
/// Σ u_j|²`, the weighted cost of sample s is at least the minimum over the
/// tool motions `u_j` of a sum of quadratics, which is
///
/// ```text
/// ½ rᵀ C⁻¹ r,   r = x_s − p₀,
/// C = I / w_e + Σ_prismatic a_j a_jᵀ / (w_a m_j) + Σ_revolute (I − ω_j ω_jᵀ) / (w_i k_j),
/// ```
///
/// each joint's compliance added in the directions it can move the tool.
/// Revolute joints that cannot move the tool (`R_j = 0`) add nothing.
#[derive(Debug)]
struct MotionCost {
    /// `1 / w_e`.
    error_compliance: f64,
    /// Per joint that can move the tool: its index and compliance
    /// `1 / (w k_j)`, m² per unit of weighted cost.
    joints: Vec<(usize, f64)>,
}

impl MotionCost {
    /// The motion costs of `robot`'s joints on the placed `chain` (its
    /// joints, with the placement's tool); `None` when the error is not
    /// weighted or some joint moves the tool at no cost (a massless slide,
    /// a zero weight): the bound is then zero.
    fn new(robot: &ModularRobot, chain: &Chain, weights: CostWeights) -> Option<Self> {
        if weights.error == 0.0 {
            return None;
        }
        let modules = robot.modules();
        // The tool seen from each joint's frame; unbounded behind an
        // unlimited slide.
        let after: Vec<_> = (0..chain.dof())
            .map(|j| reach_bound_after_m(chain, j))
            .collect();
        let mut joints = Vec::with_capacity(chain.dof());
        let mut carried = Vec::with_capacity(modules.len());
        for (j, joint) in chain.joints().iter().enumerate() {
            let position = robot.position_of_joint(j);
            let stiffness = match joint.kind {
                JointKind::Prismatic => weights.actuation * modules[position].mass_kg(),
                JointKind::Revolute => {
                    // The tool's distance from the axis (through the joint
                    // frame's origin) is at most its distance from that origin.
                    let largest_lever =
                        after[j].map_or(f64::INFINITY, |r| r.centre_m.coords.norm() + r.radius_m);
                    if largest_lever == 0.0 {
                        continue;
                    }
                    carried.clear();
                    for (i, module) in modules.iter().enumerate().skip(position + 1) {
                        // Seen from the frame the centre of mass is fixed in.
                        if let Some(r) = after[robot.joints_of(i).end - 1] {
                            let apart = (r.centre_m.coords - module.centre_of_mass_m()).norm();
                            carried.push((apart + r.radius_m, module.mass_kg()));
                        }
                    }
                    let own = smallest_principal_moment(modules[position].inertia_kg_m2());
                    weights.inertia * least_stiffness(own, &mut carried, 1.0 / largest_lever)
                }
            };
            if stiffness.is_nan() || stiffness <= 0.0 {
                return None;
            }
            joints.push((j, 1.0 / stiffness));
        }
        Some(Self {
            error_compliance: 1.0 / weights.error,
            joints,
        })
    }

    /// The bound's quadratic form at the first sample's joint values
    /// `q_first`; `None` when `C` is too ill-conditioned to trust its
    /// rounding.
    fn at(&self, chain: &Chain, q_first: &[f64]) -> Option<MotionModel> {
        let mut frames = vec![Pose::identity(); chain.dof()];
        let tool = chain
            .joint_frames_into(q_first, &mut frames)
            .translation
            .vector;
        let mut compliance = Matrix3::identity() * self.error_compliance;
        for &(j, c) in &self.joints {
            let axis = chain.world_axis(j, &frames[j]);
            let directions = chain.joints()[j].kind.motion_directions(&axis);
            compliance += directions * c;
        }
        // The form's relative rounding error is a few ε times the condition
        // number of C, at most trace(C) / λ_min(C) with λ_min ≥ 1 / w_e.
        let condition = compliance.trace() / self.error_compliance;
        let slack = MOTION_SLACK + 64.0 * f64::EPSILON * condition;
        if slack.is_nan() || slack >= 0.5 {
            return None;
        }
        // C = L Lᵀ, so rᵀ C⁻¹ r = |L⁻¹ r|²: one matrix product per sample.
        let inverse_factor = compliance
            .cholesky()?
            .l()
            .solve_lower_triangular(&Matrix3::identity())?;
        Some(MotionModel {
            tool_first: tool,
            inverse_factor,
            keep: 1.0 - slack,
        })
    }
}

/// [`MotionCost`] at the first sample: the least weighted cost of a later
/// sample.
struct MotionModel {
    tool_first: Vector3<f64>,
    /// `L⁻¹`, `L` the Cholesky factor of `C`.
    inverse_factor: Matrix3<f64>,
    keep: f64,
}

impl MotionModel {
    /// `½ rᵀ C⁻¹ r` for the target `target`, less the rounding margin.
    fn least_cost(&self, target: &Point3<f64>) -> f64 {
        let r = target.coords - self.tool_first;
        0.5 * (self.inverse_factor * r).norm_squared() * self.keep
    }
}

/// `min_{x ≥ x_low} ( own x² + Σ m (1 − ρ x)₊² )` over the pairs `(ρ, m)`
/// of `carried` (reordered), less [`MOTION_SLACK`]: the function is convex
/// and, between the points `x = 1/ρ` where a term vanishes, a quadratic
/// whose minimiser is closed-form; the least of those minima is the
/// minimum.
fn least_stiffness(own: f64, carried: &mut [(f64, f64)], x_low: f64) -> f64 {
    // Terms vanish in order of decreasing ρ as x grows.
    carried.sort_by(|a, b| b.0.total_cmp(&a.0));
    let carried = &*carried;
    let f = |x: f64| {
        own * x * x
            + carried
                .iter()
                .map(|&(rho, m)| m * (1.0 - rho * x).max(0.0).powi(2))
                .sum::<f64>()
    };
    let mut best = f64::INFINITY;
    let mut low = x_low;
    for k in 0..=carried.len() {
        let high = carried.get(k).map_or(f64::INFINITY, |&(rho, _)| 1.0 / rho);
        if high > low {
            // On [low, high] the terms k.. are the ones not vanished.
            let active = &carried[k..];
            let a = own + active.iter().map(|&(rho, m)| m * rho * rho).sum::<f64>();
            let b: f64 = active.iter().map(|&(rho, m)| m * rho).sum();
            let x = if a > 0.0 {
                (b / a).clamp(low, high)
            } else {
                low
            };
            best = best.min(f(x));
            low = high;
        }
    }
    best * (1.0 - MOTION_SLACK)
}

/// The smallest principal moment of an inertia tensor (of its symmetric
/// part, which is what `aᵀ I a` sees), less its rounding, and at least 0.
fn smallest_principal_moment(inertia: &Matrix3<f64>) -> f64 {
    let symmetric = (inertia + inertia.transpose()) * 0.5;
    let scale = symmetric.amax();
    if scale == 0.0 {
        return 0.0;
    }
    (symmetric.symmetric_eigenvalues().min() - 64.0 * f64::EPSILON * scale).max(0.0)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use modik_modular::{Catalog, Configuration, JointStart, ModuleDescription, Placement};
    use modik_path::{Interval, Parametric, Path, Sampling};
    use proptest::prelude::*;

    use super::*;
    use crate::cost::CostSum;
    use crate::evaluate::{EvaluationSettings, Evaluator, Method};
    use crate::test_common::random_catalog;

    /// A module of any kind about any axis, with a mass, an inertia, a
    /// centre of mass and an end-effector offset drawn apart, limited or
    /// not: the parts of the bound that the structure decides.
    fn module() -> impl Strategy<Value = ModuleDescription> {
        let axis = prop::array::uniform3(-1.0..1.0f64)
            .prop_filter("non-zero", |a| Vector3::from(*a).norm() > 0.2);
        (
            prop_oneof![Just("prismatic"), Just("revolute"), Just("rotary_zx")],
            axis,
            (0.1..10.0f64, prop::array::uniform3(0.0..0.05f64)),
            prop::array::uniform3(-0.3..0.3f64),
            prop::array::uniform3(-0.3..0.3f64),
            any::<bool>(),
        )
            .prop_map(
                |(kind, axis, (mass_kg, moments), centre, offset, limited)| {
                    let dof = if kind == "rotary_zx" { 2 } else { 1 };
                    let range = if kind == "prismatic" { 0.5 } else { 2.0 };
                    let [a, b, c] = moments;
                    ModuleDescription {
                        label: String::new(),
                        kind: kind.to_owned(),
                        axes: (kind != "rotary_zx").then(|| vec![axis]),
                        ranges: limited.then(|| vec![[-range, range]; dof]),
                        mass_kg,
                        inertia_kg_m2: [[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]],
                        centre_of_mass_m: centre,
                        end_effector_m: offset,
                    }
                },
            )
    }

    fn catalog() -> impl Strategy<Value = Catalog> {
        random_catalog(module(), 1..=5)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// The motion bound is a lower bound of every sample's weighted
        /// cost: random catalogs (slots, offsets, masses, inertias),
        /// orderings, weights and placements, a helix tracked exactly, each
        /// sample's cost alone (its displacements from the first sample's
        /// joint values) against the bound at its target.
        #[test]
        fn no_sample_costs_less_than_the_motion_bound(
            catalog in catalog(),
            order in Just(vec![0usize, 1, 2, 3, 4]).prop_shuffle(),
            len in 1..=5usize,
            weights in prop::array::uniform3(0.1..10.0f64),
            centre in prop::array::uniform3(-0.5..0.5f64),
            placement in prop_oneof![
                Just(Placement::Absolute),
                Just(Placement::PathAtTool),
                Just(Placement::ToolAtPath),
            ],
        ) {
            let indices: Vec<usize> = order.into_iter().filter(|&i| i < catalog.len()).take(len).collect();
            let configuration = Configuration::new(&catalog, indices).unwrap();
            let centre = Vector3::from(centre);
            let curve = Parametric::new(Interval::new(0.0, 6.0), move |t: f64| {
                Point3::from(centre + Vector3::new(0.4 * t.cos(), 0.4 * t.sin(), 0.1 * t))
            });
            let path = Path::from_curve(&curve, &Sampling::Count { n: 24 }).unwrap();
            let weights = CostWeights { actuation: weights[0], inertia: weights[1], error: weights[2] };
            let settings = EvaluationSettings {
                placement,
                start: JointStart::Middle,
                weights,
                ..EvaluationSettings::for_catalog(&catalog)
            };
            let evaluator = Evaluator::new(&catalog, &path, &settings).unwrap();
            let followed = evaluator.follow(&configuration, Some(Method::Track)).unwrap();
            let chain = &followed.placed.chain;
            let motion = MotionCost::new(&followed.robot, chain, weights).unwrap();
            let trajectory = &followed.run.trajectory;
            let q_first = trajectory.sample(0);
            let model = motion.at(chain, q_first).unwrap();
            for (s, &error_m) in followed.run.error.per_sample_m.iter().enumerate().skip(1) {
                let mut sum = CostSum::new(&followed.robot);
                sum.add(q_first, 0.0);
                sum.add(trajectory.sample(s), error_m);
                let cost = sum.terms().weighted(&weights);
                let bound = model.least_cost(&followed.placed.targets[s]);
                prop_assert!(bound <= cost, "sample {}: bound {} > cost {}", s, bound, cost);
            }
        }

        /// The least stiffness is the minimum of its function: no point of
        /// a fine grid from `x_low` lies below it, and the grid's least
        /// value is within the grid's resolution of it.
        #[test]
        fn least_stiffness_is_the_minimum_of_its_function(
            own in 0.0..0.1f64,
            carried in prop::collection::vec((0.0..1.0f64, 0.1..10.0f64), 0..5),
            x_low in 0.0..20.0f64,
        ) {
            let f = |x: f64| {
                own * x * x
                    + carried.iter().map(|&(rho, m)| m * (1.0 - rho * x).max(0.0).powi(2)).sum::<f64>()
            };
            let least = least_stiffness(own, &mut carried.clone(), x_low);
            let grid: Vec<f64> = (0..=20_000).map(|i| x_low + f64::from(i) * 0.01).collect();
            let grid_least = grid.iter().map(|&x| f(x)).fold(f64::INFINITY, f64::min);
            prop_assert!(least <= grid_least, "{} > {}", least, grid_least);
            // Beyond the grid (x > x_low + 200) only `own x²` is left and
            // grows, unless every ρ is below 1/200.
            prop_assert!(least >= grid_least - 1e-3 * (1.0 + grid_least) || f(1e9) < grid_least,
                "{} far below {}", least, grid_least);
        }
    }
}

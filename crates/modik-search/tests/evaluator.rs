//! The general evaluator and the verification stage: right answers for any
//! catalog on any path.

#![allow(clippy::unwrap_used)]

use modik_modular::{Catalog, Configuration, JointStart, ModularRobot, ModuleDescription};
use modik_path::nalgebra::{Point3, Vector3};
use modik_path::{CurvedSinusoid, Interval, Parametric, Path, Sampling};
use modik_search::{
    EvaluationSettings, Evaluator, Key, Method, SearchSettings, SortKey, Verify, compare_keys,
    search,
};
use modik_testkit::tol;
use proptest::prelude::*;

mod common;
use common::{pool_10, random_catalog};

/// The tracker's tolerance: a sample is followed when its error is below it.
const REACH_M: f64 = 1e-9;

/// One module of a random catalog: a slide or a revolute joint about any
/// axis, or the rotary module, with an end-effector offset and a range or
/// none.
fn module_description() -> impl Strategy<Value = ModuleDescription> {
    let axis = prop::array::uniform3(-1.0..1.0f64)
        .prop_filter("non-zero", |a| Vector3::from(*a).norm() > 0.2);
    (
        prop_oneof![Just("prismatic"), Just("revolute"), Just("rotary_zx")],
        axis,
        prop::array::uniform3(-0.3..0.3f64),
        0.0..10.0f64,
        any::<bool>(),
    )
        .prop_map(|(kind, axis, offset, mass_kg, limited)| {
            let axes = (kind != "rotary_zx").then(|| vec![axis]);
            let dof = if kind == "rotary_zx" { 2 } else { 1 };
            let range = if kind == "prismatic" { 0.4 } else { 1.5 };
            ModuleDescription {
                label: String::new(),
                kind: kind.to_owned(),
                axes,
                ranges: limited.then(|| vec![[-range, range]; dof]),
                mass_kg,
                inertia_kg_m2: [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]],
                centre_of_mass_m: offset.map(|c| 0.5 * c),
                end_effector_m: offset,
            }
        })
}

/// A catalog of 2 to 4 modules with a slot of any pose per position.
fn catalog() -> impl Strategy<Value = Catalog> {
    random_catalog(module_description(), 2..=4)
}

/// Smallest singular value of the position Jacobian (the `min(3, n)`-th)
/// along a drawn trajectory for which tracking it is well posed: near a
/// singularity the branches of the inverse kinematics meet, and a local
/// tracker may leave the drawing one for another (or stall on the
/// singularity), which is the tracker's honest answer but not this law's
/// subject.
const WELL_POSED_SIGMA: f64 = 1e-2;

/// The path that `configuration` draws with its own forward kinematics along
/// `q_j(t) = q_j(0) + a_j sin(ω_j t)`, `t ∈ [0, 1]`, 40 samples, from the
/// middle of every range (0 when unlimited): inside the ranges, since
/// `|a_j|` is at most a quarter of the half-range (of 1 for unlimited
/// joints). `None` where the motion leaves the tool still (repeated points)
/// or passes within [`WELL_POSED_SIGMA`] of a singularity.
fn drawn_path(
    catalog: &Catalog,
    configuration: &Configuration,
    waves: &[(f64, f64)],
) -> Option<Path> {
    let robot = ModularRobot::new(catalog, configuration).unwrap();
    let start = JointStart::Middle.resolve(&robot).unwrap();
    let chain = robot.chain().clone();
    let amplitudes: Vec<(f64, f64)> = chain
        .joints()
        .iter()
        .zip(waves.iter().cycle())
        .map(|(joint, &(fraction, omega))| {
            let half = joint.limits.map_or(1.0, |l| 0.5 * l.span());
            (0.25 * half * fraction, omega)
        })
        .collect();
    let joints_at = move |t: f64| -> Vec<f64> {
        start
            .iter()
            .zip(&amplitudes)
            .map(|(q0, (a, omega))| q0 + a * (omega * t).sin())
            .collect()
    };
    let well_posed = (0..=40).all(|k| {
        let jacobian = chain.jacobian(&joints_at(f64::from(k) / 40.0));
        let position = jacobian.fixed_rows::<3>(3).into_owned();
        let sigma = position.svd(false, false).singular_values;
        sigma.iter().copied().fold(f64::INFINITY, f64::min) >= WELL_POSED_SIGMA
    });
    if !well_posed {
        return None;
    }
    let curve = Parametric::new(Interval::new(0.0, 1.0), move |t: f64| {
        Point3::from(chain.forward_kinematics(&joints_at(t)).translation.vector)
    });
    Path::from_curve(&curve, &Sampling::Count { n: 40 }).ok()
}

/// The first `len` modules of `order` that the catalog has, in that order.
fn drawn_configuration(catalog: &Catalog, order: Vec<usize>, len: usize) -> Configuration {
    let indices: Vec<usize> = order
        .into_iter()
        .filter(|&i| i < catalog.len())
        .take(len.min(catalog.len()))
        .collect();
    Configuration::new(catalog, indices).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn a_path_drawn_by_a_configuration_is_reached_by_it_and_ranks_it_first(
        catalog in catalog(),
        order in Just(vec![0usize, 1, 2, 3]).prop_shuffle(),
        len in 1..=4usize,
        waves in prop::collection::vec((-1.0..1.0f64, 0.5..3.0f64), 6),
    ) {
        let configuration = drawn_configuration(&catalog, order, len);
        let path = drawn_path(&catalog, &configuration, &waves);
        prop_assume!(path.is_some());
        let path = path.unwrap();
        let mut settings = SearchSettings::for_catalog(&catalog);
        settings.evaluation.start = JointStart::Middle;
        settings.sort_by = SortKey::MaxError;
        settings.verify = Verify::All;
        let ranking = search(&catalog, &path, &settings).unwrap();
        let position = ranking
            .results
            .iter()
            .position(|r| r.evaluation.configuration == configuration)
            .unwrap();
        let drawn = ranking.results[position].evaluation.metrics();
        prop_assert!(drawn.max_error_m <= REACH_M, "its own path: {}", drawn.max_error_m);
        prop_assert!(drawn.reachable);
        for r in &ranking.results[..position] {
            let m = r.evaluation.metrics();
            prop_assert!(m.max_error_m <= REACH_M, "{} ranks above with {}", r.evaluation.label, m.max_error_m);
        }
    }

    #[test]
    fn a_tracked_error_is_that_of_the_forward_kinematics_of_its_joint_trajectory(
        catalog in catalog(),
        order in Just(vec![0usize, 1, 2, 3]).prop_shuffle(),
        len in 1..=4usize,
        centre in prop::array::uniform3(-0.5..0.5f64),
        radius in 0.05..0.5f64,
    ) {
        // Any path, reachable or not: a helix about a random centre.
        let configuration = drawn_configuration(&catalog, order, len);
        let centre = Vector3::from(centre);
        let curve = Parametric::new(Interval::new(0.0, 6.0), move |t: f64| {
            Point3::from(centre + Vector3::new(radius * t.cos(), radius * t.sin(), 0.05 * t))
        });
        let path = Path::from_curve(&curve, &Sampling::Count { n: 30 }).unwrap();
        let settings = EvaluationSettings::for_catalog(&catalog);
        let evaluator = Evaluator::new(&catalog, &path, &settings).unwrap();
        let followed = evaluator.follow(&configuration, Some(Method::Track)).unwrap();
        let verified = evaluator.verify(evaluator.evaluate(&configuration).unwrap()).unwrap();
        let metrics = verified.metrics();
        let mut max_m: f64 = 0.0;
        for k in 0..followed.run.trajectory.sample_count() {
            let q = followed.run.trajectory.sample(k);
            prop_assert!(followed.placed.chain.within_limits(q), "sample {} leaves a range", k);
            let tool = followed.placed.chain.forward_kinematics(q).translation.vector;
            let independent = (path.points()[k].coords - tool).norm();
            // The reported error is the independent one (to the round-off of
            // one forward kinematics), never below it.
            prop_assert!(followed.run.error.per_sample_m[k] >= independent - tol::REPLAY);
            prop_assert!((followed.run.error.per_sample_m[k] - independent).abs() <= tol::REPLAY);
            max_m = max_m.max(independent);
        }
        prop_assert!(metrics.max_error_m >= max_m - tol::REPLAY, "{} < {}", metrics.max_error_m, max_m);
        prop_assert!(metrics.max_error_m.is_finite() && metrics.mean_error_m.is_finite());
    }
}

/// A helix of radius 5 cm about the three-stage robot's tool at its home,
/// rising 2 cm over two turns.
fn helix_near_the_three_stage_tool(n: usize) -> Path {
    let curve = Parametric::new(Interval::new(0.0, 4.0 * std::f64::consts::PI), |t: f64| {
        Point3::new(
            0.31 + 0.05 * t.cos(),
            0.3 + 0.05 * t.sin(),
            1.95 + 0.02 * t / (4.0 * std::f64::consts::PI),
        )
    });
    Path::from_curve(&curve, &Sampling::Count { n }).unwrap()
}

#[test]
fn a_helix_near_the_three_stage_tool_has_errors_bounded_by_its_distance_to_the_workspace() {
    // No module of the three-stage robot moves its tool along y, so every
    // configuration's workspace lies in the plane y = 0.3 of its home tool
    // (slots stack along y by 0.3 m in all). Each sample's error is at
    // least |y − 0.3| (≤ 5 cm). In 1-2-3 the slides and the disk reach the
    // helix's x–z projection from the home (x from 0.31 − 0.095 up, z from
    // 1.95 to 2.1), so its error is exactly that distance.
    let catalog = Catalog::three_stage_robot();
    let path = helix_near_the_three_stage_tool(200);
    let settings = SearchSettings {
        verify: Verify::All,
        ..SearchSettings::for_catalog(&catalog)
    };
    let ranking = search(&catalog, &path, &settings).unwrap();
    assert_eq!(ranking.results.len(), 15);
    let off_plane_m: Vec<f64> = path.points().iter().map(|p| (p.y - 0.3).abs()).collect();
    let bound = off_plane_m.iter().copied().fold(0.0, f64::max);
    assert!((bound - 0.05).abs() < 1e-3, "{bound}");
    let evaluator = Evaluator::new(&catalog, &path, &settings.evaluation).unwrap();
    for entry in &ranking.results {
        let e = &entry.evaluation;
        let m = e.metrics();
        assert!(
            m.max_error_m.is_finite() && m.mean_error_m.is_finite(),
            "{}",
            e.label
        );
        assert!(
            m.max_error_m >= bound - tol::REPLAY,
            "{}: {}",
            e.label,
            m.max_error_m
        );
        if e.label == "(123)" {
            let run = evaluator
                .follow(&e.configuration, Some(Method::Track))
                .unwrap()
                .run;
            for (k, (&error, &distance)) in
                run.error.per_sample_m.iter().zip(&off_plane_m).enumerate()
            {
                assert!(
                    (error - distance).abs() <= 2.0 * REACH_M,
                    "{} sample {k}: error {error}, distance {distance}",
                    e.label
                );
            }
        }
    }
}

#[test]
fn on_the_idealised_simple_robot_the_tracker_reaches_wherever_the_simple_ik_does() {
    let catalog = Catalog::simple_robot();
    let path = Path::from_curve(&CurvedSinusoid::paper(), &Sampling::Step { dt: 0.005 }).unwrap();
    let evaluator = Evaluator::new(&catalog, &path, &EvaluationSettings::simple_robot()).unwrap();
    let mut both = 0;
    let full = Configuration::parse(&catalog, "(1234)").unwrap();
    for configuration in catalog.configurations() {
        let screen = evaluator
            .follow(&configuration, Some(Method::SimpleIk))
            .unwrap();
        let tracked = evaluator
            .follow(&configuration, Some(Method::Track))
            .unwrap();
        for (k, (&s, &t)) in screen
            .run
            .error
            .per_sample_m
            .iter()
            .zip(&tracked.run.error.per_sample_m)
            .enumerate()
        {
            assert!(
                configuration != full || s.max(t) <= REACH_M,
                "(1234) sample {k}: {s}, {t}"
            );
            if s <= REACH_M {
                assert!(
                    t <= REACH_M,
                    "{configuration:?} sample {k}: simple-ik {s}, tracker {t}"
                );
                let gap = (screen.run.generated[k] - tracked.run.generated[k]).norm();
                assert!(gap <= 2.0 * REACH_M, "{configuration:?} sample {k}: {gap}");
                both += 1;
            }
        }
    }
    assert!(both >= path.point_count(), "{both} samples reached by both");
}

#[test]
fn the_simple_robot_s_motion_maps_onto_the_arm_with_its_turns_as_angle_sums() {
    use modik_mapping::{PAPER_ARM_Q_START, paper_arm, paper_arm_task_curve};
    use modik_search::{ArmMapping, Error, map_onto_arm};
    let catalog = Catalog::simple_robot();
    let path = Path::from_curve(&paper_arm_task_curve(), &Sampling::Step { dt: 0.002 }).unwrap();
    let evaluator = Evaluator::new(&catalog, &path, &EvaluationSettings::simple_robot()).unwrap();
    let arm = paper_arm();
    let mapping = ArmMapping::paper(PAPER_ARM_Q_START.to_vec());
    let full = Configuration::parse(&catalog, "(1234)").unwrap();
    let followed = evaluator.follow(&full, Some(Method::SimpleIk)).unwrap();
    let run = map_onto_arm(&followed, &arm, &mapping).unwrap();
    let trajectory = &run.trajectory;
    assert_eq!(trajectory.len(), path.point_count());
    // The task starts at the arm's tool and moves by the simple robot's
    // increments: with all four modules, along the path itself.
    for (target, point) in run.task.targets().iter().zip(path.points()) {
        assert!((target.position_m - point).norm() <= tol::REPLAY);
    }
    // Eq. (28): Σ of the z joints moves by θ_z, Σ of the y joints by θ_x, to
    // the accuracy each sample reports.
    let simple = &followed.run.trajectory;
    for k in 0..trajectory.len() {
        let q = trajectory.joints(k);
        let sum = |joints: &[usize]| {
            joints
                .iter()
                .map(|&j| q[j] - PAPER_ARM_Q_START[j])
                .sum::<f64>()
        };
        let turned_z = simple.sample(k)[3] - simple.sample(0)[3];
        let turned_x = simple.sample(k)[4] - simple.sample(0)[4];
        let reported = trajectory.steps()[k].angle_sum_error_rad;
        assert!(
            (sum(&[1, 2, 4]) - turned_z).abs() <= reported + tol::REPLAY,
            "sample {k}"
        );
        assert!(
            (sum(&[0, 3, 5]) - turned_x).abs() <= reported + tol::REPLAY,
            "sample {k}"
        );
        assert!(reported <= 1e-6, "sample {k}: {reported}");
    }
    let summary = trajectory.summary();
    assert!(summary.error.mean_m <= 1e-4, "{}", summary.error.mean_m);
    // Without the rotary module there are no turns to map.
    let slides = Configuration::parse(&catalog, "(123)").unwrap();
    let followed = evaluator.follow(&slides, Some(Method::SimpleIk)).unwrap();
    let error = map_onto_arm(&followed, &arm, &mapping).unwrap_err();
    assert!(matches!(error, Error::NoRotaryModule), "{error}");
}

/// `key` with both its parts scaled by `factor`.
fn scaled(key: Key, factor: f64) -> Key {
    Key {
        shortfall_m: key.shortfall_m * factor,
        value: key.value * factor,
    }
}

/// The keys a run can be stopped on (every key but the operation count,
/// which no run changes).
fn run_keys() -> impl Iterator<Item = SortKey> {
    SortKey::ALL
        .into_iter()
        .filter(|&key| key != SortKey::Operations)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// `evaluate_below` never stops a configuration whose key is
    /// within the threshold, and gives then exactly what `evaluate` gives;
    /// below its key it gives that evaluation or nothing. Every
    /// configuration is screened by the tracker, which is what can stop.
    #[test]
    fn a_run_is_stopped_only_when_its_key_exceeds_the_threshold(
        catalog in catalog(),
        order in Just(vec![0usize, 1, 2, 3]).prop_shuffle(),
        len in 1..=4usize,
        centre in prop::array::uniform3(-0.5..0.5f64),
        fraction in 0.0..1.0f64,
    ) {
        let configuration = drawn_configuration(&catalog, order, len);
        let centre = Vector3::from(centre);
        let curve = Parametric::new(Interval::new(0.0, 6.0), move |t: f64| {
            Point3::from(centre + Vector3::new(0.3 * t.cos(), 0.3 * t.sin(), 0.05 * t))
        });
        let path = Path::from_curve(&curve, &Sampling::Count { n: 30 }).unwrap();
        let settings = EvaluationSettings {
            method: modik_search::FollowMethod::Track,
            ..EvaluationSettings::for_catalog(&catalog)
        };
        let evaluator = Evaluator::new(&catalog, &path, &settings).unwrap();
        let full = evaluator.evaluate(&configuration).unwrap();
        for key in run_keys() {
            let value = key.value(&full);
            let at = evaluator.evaluate_below(&configuration, key, value).unwrap();
            prop_assert_eq!(at.as_ref(), Some(&full), "{} at its key {}", key, value);
            let below = evaluator.evaluate_below(&configuration, key, scaled(value, fraction)).unwrap();
            prop_assert!(below.is_none() || below.as_ref() == Some(&full), "{}", key);
        }
    }
}

/// A tracked run is stopped part-way when what its samples cost
/// so far exceeds the threshold, though nothing rules it out before it is
/// followed: a plain revolute joint and slides of the benchmark pool
/// (`catalogs/pool-10.toml`) on the curved sinusoid, by every key, at half
/// the key.
#[test]
fn a_tracked_run_is_stopped_part_way_by_every_key() {
    let catalog = pool_10();
    let path = Path::from_curve(&CurvedSinusoid::paper(), &Sampling::Step { dt: 0.05 }).unwrap();
    let settings = EvaluationSettings::for_catalog(&catalog);
    let evaluator = Evaluator::new(&catalog, &path, &settings).unwrap();
    // Modules 8 (revolute about z), 1, 2 and 3 (x, y, z slides).
    let configuration = Configuration::new(&catalog, vec![7, 0, 1, 2]).unwrap();
    let full = evaluator.evaluate(&configuration).unwrap();
    assert_eq!(full.method, Method::Track);
    for key in run_keys() {
        let value = key.value(&full);
        let half = scaled(value, 0.5);
        assert!(value.value > 0.0, "{key}: {value}");
        assert!(
            compare_keys(evaluator.lower_bound(&configuration, key), half).is_le(),
            "{key}: ruled out before it is followed"
        );
        assert_eq!(
            evaluator.evaluate_below(&configuration, key, half).unwrap(),
            None,
            "{key}: {value} > {half}"
        );
    }
}

/// How many drawn paths [`a_path_drawn_from_anywhere_in_the_ranges_is_followed_by_its_configuration`]
/// ranks: 64 under `cargo test`; `MODIK_CLAIM_CASES=500` for the documented
/// run of docs/performance.md.
fn claim_cases() -> u32 {
    std::env::var("MODIK_CLAIM_CASES")
        .ok()
        .and_then(|text| text.parse().ok())
        .unwrap_or(64)
}

/// A path that `configuration` draws with its own forward kinematics along
/// `q_j(t) = q_j(0) + a_j (sin(ω_j t + φ_j) − sin φ_j)`, `t ∈ [0, 1]`, 40
/// samples, from `q(0)` at `fractions` of every range (uniform in the
/// range; within ±π for an unlimited joint): the amplitude is at most half
/// the distance from `q(0)` to the nearer end (and a quarter of the
/// half-range), so the motion stays strictly inside every range. `None`
/// where the motion leaves the tool still (repeated points).
fn path_drawn_from(
    catalog: &Catalog,
    configuration: &Configuration,
    fractions: &[f64],
    waves: &[(f64, f64, f64)],
) -> Option<Path> {
    let robot = ModularRobot::new(catalog, configuration).unwrap();
    let chain = robot.chain().clone();
    let motion: Vec<(f64, f64, f64, f64)> = chain
        .joints()
        .iter()
        .zip(fractions.iter().cycle())
        .zip(waves.iter().cycle())
        .map(|((joint, &fraction), &(size, omega, phase))| {
            let (lower, upper) = joint
                .limits
                .map_or((-std::f64::consts::PI, std::f64::consts::PI), |l| {
                    (l.lower, l.upper)
                });
            let start = lower + fraction * (upper - lower);
            let room = (start - lower).min(upper - start);
            let amplitude = size * 0.49 * room;
            (start, amplitude, omega, phase)
        })
        .collect();
    let joints_at = move |t: f64| -> Vec<f64> {
        motion
            .iter()
            .map(|&(start, a, omega, phase)| start + a * ((omega * t + phase).sin() - phase.sin()))
            .collect()
    };
    let curve = Parametric::new(Interval::new(0.0, 1.0), move |t: f64| {
        Point3::from(chain.forward_kinematics(&joints_at(t)).translation.vector)
    });
    Path::from_curve(&curve, &Sampling::Count { n: 40 }).ok()
}

/// A catalog of 2–5 modules of the benchmark pool `catalogs/pool-10.toml`
/// (its slides with offsets, revolute joints and the rotary module), in any
/// order.
fn pool_10_part() -> impl Strategy<Value = Catalog> {
    (
        Just((0..10).collect::<Vec<usize>>()).prop_shuffle(),
        2..=5usize,
    )
        .prop_map(|(order, len)| {
            let mut description = pool_10().description();
            description.modules = order[..len]
                .iter()
                .map(|&i| description.modules[i].clone())
                .collect();
            Catalog::from_description(description).unwrap()
        })
}

/// The claim of `modik rank`'s default options: a configuration that can
/// follow a path is reported following it (verified max error within the
/// tolerance), wherever in its ranges the motion that draws the path
/// starts. Catalogs of 2–5 modules — random ones (slides, revolute joints
/// and the rotary module about any axes, with offsets, slots of any pose,
/// limited or not) and parts of the benchmark pool —, a random
/// configuration of them, a path drawn by its forward kinematics from a
/// uniformly random point of its ranges over up to the whole room to the
/// nearer end, the default settings of a catalog. All cases must pass at 64
/// cases; a larger run (`MODIK_CLAIM_CASES`) allows 1 % and prints every
/// failure.
#[test]
fn a_path_drawn_from_anywhere_in_the_ranges_is_followed_by_its_configuration() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    let cases = claim_cases();
    let strategy = (
        prop_oneof![random_catalog(module_description(), 2..=5), pool_10_part()],
        Just(vec![0usize, 1, 2, 3, 4]).prop_shuffle(),
        1..=5usize,
        prop::collection::vec(0.01..0.99f64, 12),
        prop::collection::vec((-1.0..1.0f64, 0.5..3.0f64, -3.2..3.2f64), 12),
    );
    let mut runner = TestRunner::new_with_rng(
        Config::default(),
        TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]),
    );
    let (mut drawn, mut failures) = (0u32, Vec::new());
    while drawn < cases {
        let (catalog, order, len, fractions, waves) =
            strategy.new_tree(&mut runner).unwrap().current();
        let configuration = drawn_configuration(&catalog, order, len);
        let Some(path) = path_drawn_from(&catalog, &configuration, &fractions, &waves) else {
            continue;
        };
        drawn += 1;
        let settings = SearchSettings::for_catalog(&catalog);
        let ranking = search(&catalog, &path, &settings).unwrap();
        let entry = ranking
            .results
            .iter()
            .find(|r| r.evaluation.configuration == configuration)
            .unwrap();
        let m = entry.evaluation.metrics();
        if !(entry.evaluation.verified.is_some() && m.max_error_m <= 1e-6) {
            failures.push(format!(
                "case {drawn}: {} (of {} modules) rank {}: max error {:.3e} m, first off-path sample {:?}, {} limited samples, verified {}",
                entry.evaluation.label,
                catalog.len(),
                entry.rank,
                m.max_error_m,
                m.first_off_path_sample,
                m.limit_steps,
                entry.evaluation.verified.is_some()
            ));
        }
    }
    for failure in &failures {
        eprintln!("{failure}");
    }
    eprintln!(
        "{} of {cases} drawn paths not followed by their configuration",
        failures.len()
    );
    assert!(
        failures.len() as u32 <= cases / 100,
        "{} of {cases} drawn paths not followed",
        failures.len()
    );
}

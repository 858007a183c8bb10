//! Laws of the search, one per proptest.

#![allow(clippy::unwrap_used)]

use modik_modular::{Catalog, ModuleDescription, SlotDescription};
use modik_path::nalgebra::Point3;
use modik_path::{Interval, Path, PlanarSinusoid, Sampling};
use std::collections::HashMap;

use modik_modular::ModularRobot;
use modik_search::{
    Evaluation, EvaluationSettings, Evaluator, FollowMethod, Key, SearchSettings, Shard,
    ShardRanking, TopK, compare_keys, merge, search, search_shard,
};
use modik_testkit::tol;
use proptest::prelude::*;

mod common;
use common::numbered_catalog;

/// One module of a random pool: mostly translational (prismatic along
/// signed basis axes), sometimes a tilted slide, a revolute joint about a
/// basis axis or the 2-DOF rotary joint; massless or not.
fn module_description() -> impl Strategy<Value = ModuleDescription> {
    let basis = prop_oneof![
        Just([1.0, 0.0, 0.0]),
        Just([0.0, 1.0, 0.0]),
        Just([0.0, 0.0, 1.0]),
        Just([-1.0, 0.0, 0.0]),
        Just([0.0, 0.0, -1.0]),
    ];
    let kind = prop_oneof![
        4 => (proptest::collection::vec(basis.clone(), 1..=2))
            .prop_map(|axes| ("prismatic", Some(axes))),
        1 => Just(("prismatic", Some(vec![[1.0, 0.0, 1.0]]))),
        1 => basis.prop_map(|axis| ("revolute", Some(vec![axis]))),
        1 => Just(("rotary_zx", None)),
    ];
    (
        kind,
        prop_oneof![Just(0.0), 0.5..20.0f64],
        proptest::option::of(0.2..1.0f64),
        (-0.2..0.2f64, -0.2..0.2f64, -0.2..0.2f64),
        0.0..0.5f64,
    )
        .prop_map(|((kind, axes), mass_kg, range, (x, y, z), inertia)| {
            let dof = axes.as_ref().map_or(2, Vec::len);
            ModuleDescription {
                label: String::new(),
                kind: kind.to_owned(),
                axes,
                ranges: range.map(|upper| vec![[-0.1, upper]; dof]),
                mass_kg,
                inertia_kg_m2: [
                    [inertia, 0.0, 0.0],
                    [0.0, inertia, 0.0],
                    [0.0, 0.0, inertia],
                ],
                centre_of_mass_m: [0.5 * x, 0.0, 0.0],
                end_effector_m: [x, y, z],
            }
        })
}

fn slot() -> impl Strategy<Value = SlotDescription> {
    (
        (-0.3..0.3f64, -0.3..0.3f64, -0.3..0.3f64),
        prop_oneof![3 => Just(0.0), 1 => -1.0..1.0f64],
    )
        .prop_map(|((x, y, z), angle)| SlotDescription {
            translation_m: [x, y, z],
            rotation_vector_rad: [0.0, angle, 0.0],
        })
}

/// A pool of up to 6 modules, some of them copies of others (identical
/// modules under another label).
fn pool() -> impl Strategy<Value = Catalog> {
    (
        proptest::collection::vec(module_description(), 1..=5),
        proptest::collection::vec(any::<proptest::sample::Index>(), 0..=2),
        proptest::collection::vec(slot(), 0..=6),
    )
        .prop_map(|(mut modules, copies, slots)| {
            for copy in copies {
                if modules.len() < 6 {
                    modules.push(modules[copy.index(modules.len())].clone());
                }
            }
            numbered_catalog(modules, slots)
        })
}

/// A pool of 3 to 5 modules whose slides all have ranges. Revolute modules
/// (screened by the exact tracker) are replaced by the rotary module, and
/// the pools stop at 5 modules (325 configurations), so that the exhaustive
/// searches, every configuration verified by the tracker from a free start
/// (up to six runs each), fit the test's time; the bound does not depend on
/// the method.
fn limited_pool() -> impl Strategy<Value = Catalog> {
    (
        proptest::collection::vec(module_description(), 3..=5),
        proptest::collection::vec(slot(), 0..=3),
    )
        .prop_map(|(modules, slots)| {
            let modules = modules
                .into_iter()
                .map(|mut m| {
                    if m.kind == "revolute" {
                        m.kind = "rotary_zx".to_owned();
                        m.axes = None;
                        m.ranges = None;
                    }
                    let dof = m.axes.as_ref().map_or(2, Vec::len);
                    if m.kind == "prismatic" && m.ranges.is_none() {
                        m.ranges = Some(vec![[-0.1, 0.6]; dof]);
                    }
                    m
                })
                .collect();
            numbered_catalog(modules, slots)
        })
}

/// A short sinusoid `offset` m further out than [`path`]'s, out of the reach
/// of some configurations.
fn far_path(offset: f64) -> Path {
    let start = Point3::new(0.3 + offset, 0.2, 0.4);
    let curve = PlanarSinusoid::paper(start, Interval::new(start.x, start.x + 0.4));
    Path::from_curve(&curve, &Sampling::Count { n: 8 }).unwrap()
}

/// What makes two modules identical: everything but the label.
fn identity(catalog: &Catalog, module: usize) -> String {
    let mut description = catalog.modules()[module].description();
    description.label.clear();
    format!("{description:?}")
}

/// A short planar sinusoid in the x–z plane away from the origin.
fn path() -> Path {
    let start = Point3::new(0.3, 0.2, 0.4);
    let curve = PlanarSinusoid::paper(start, Interval::new(0.3, 0.7));
    Path::from_curve(&curve, &Sampling::Count { n: 12 }).unwrap()
}

/// The representative's joint trajectory (by its method), with each
/// module's joints moved to the member's positions, drives the member's
/// chain along the representative's path.
fn check_permuted_run(
    catalog: &Catalog,
    path: &Path,
    settings: &EvaluationSettings,
    member: &Evaluation,
    representative: &Evaluation,
) {
    let evaluator = Evaluator::new(catalog, path, settings).unwrap();
    let followed = evaluator
        .follow(&representative.configuration, Some(representative.method))
        .unwrap();
    let from = &followed.robot;
    let to = ModularRobot::new(catalog, &member.configuration).unwrap();
    let q = settings.start.resolve(&to).unwrap();
    let chain = settings
        .placement
        .place(to.chain(), path, &q)
        .unwrap()
        .chain;
    for k in 0..followed.run.trajectory.sample_count() {
        let sample = followed.run.trajectory.sample(k);
        let mut permuted = vec![0.0; sample.len()];
        // Each of the member's modules takes the joints of a module
        // identical to it in the representative (or itself), at the same
        // position where there is one (outside a run, identical modules
        // stand at the same positions; inside it, any identical one
        // commutes with the rest).
        let mut taken = vec![false; representative.modules];
        for (position, &module) in member.configuration.indices().iter().enumerate() {
            let source = (0..representative.modules)
                .filter(|&p| !taken[p])
                .filter(|&p| {
                    identity(catalog, representative.configuration.indices()[p])
                        == identity(catalog, module)
                })
                .min_by_key(|&p| p != position)
                .unwrap();
            taken[source] = true;
            for (a, b) in to.joints_of(position).zip(from.joints_of(source)) {
                permuted[a] = sample[b];
            }
        }
        let reached = chain.forward_kinematics(&permuted).translation.vector;
        // The member's chain sums the same offsets and joint motions in
        // another order: their round-off scales with the terms summed, of
        // which the joint values are the largest (an ill-conditioned split
        // can drive slides to 1e8 m and back).
        let target = followed.run.generated[k].coords;
        let terms: f64 = permuted.iter().map(|v| v.abs()).sum();
        let gap = (reached - target).norm();
        assert!(
            gap <= tol::REORDERED * (1.0 + target.norm() + terms),
            "{} sample {k}: {gap}",
            member.label
        );
    }
}

proptest! {
    // Each case ranks a pool twice, whole, the tracker's configurations
    // from a free start (up to six runs each).
    #![proptest_config(ProptestConfig::with_cases(16))]

    #[test]
    fn deduplication_equals_brute_force(catalog in pool(), planar in any::<bool>()) {
        let path = path();
        // The law of the screens: their results, unverified.
        let mut settings = SearchSettings::for_catalog(&catalog);
        settings.verify = modik_search::Verify::None;
        settings.evaluation.method = if planar {
            FollowMethod::Planar(FollowMethod::planar_map())
        } else {
            FollowMethod::SimpleIk(modik_modular::BranchRule::SmallestMagnitude)
        };
        let shortcut = search(&catalog, &path, &settings).unwrap();
        let brute = search(&catalog, &path, &SearchSettings { deduplicate: false, ..settings.clone() }).unwrap();
        prop_assert_eq!(brute.evaluated, brute.configurations);
        let brute_by_label: HashMap<&str, &Evaluation> = brute
            .results
            .iter()
            .map(|r| (r.evaluation.label.as_str(), &r.evaluation))
            .collect();
        prop_assert_eq!(shortcut.results.len(), brute.results.len());
        for entry in &shortcut.results {
            let fast = &entry.evaluation;
            let slow = brute_by_label[fast.label.as_str()];
            prop_assert_eq!(&fast.configuration, &slow.configuration);
            prop_assert_eq!((fast.index, fast.modules, fast.dof), (slow.index, slow.modules, slow.dof));
            // A member reports its representative's run: its own motion with
            // the run's joints permuted (checked below, in the member's own
            // forward kinematics). Its brute-force run may differ where the
            // method decides discontinuously on round-off (an iterative
            // solution's stopping point, subproblem 2's branch at a near tie).
            let representative = brute_by_label[fast.evaluated_as.as_str()];
            prop_assert_eq!(fast.screen, representative.screen);
            prop_assert_eq!(fast.method, representative.method);
            prop_assert_eq!(fast.operations_per_step, slow.operations_per_step);
            check_permuted_run(&catalog, &path, &settings.evaluation, fast, representative);
            // A member that differs from its representative only by
            // identical modules, position by position, is the same robot:
            // followed on its own, its numbers are its representative's bit
            // for bit.
            let same_robot = fast.configuration.indices().iter()
                .zip(representative.configuration.indices())
                .all(|(&a, &b)| identity(&catalog, a) == identity(&catalog, b));
            if same_robot {
                prop_assert_eq!(slow.screen, representative.screen, "{}", fast.label);
            }
        }
    }

    #[test]
    fn top_k_keeps_the_k_smallest_keys_in_order(
        keys in proptest::collection::vec(prop_oneof![
            8 => (0u8..20).prop_map(f64::from),
            1 => Just(f64::NAN),
            1 => Just(f64::INFINITY),
        ], 0..200),
        k in 0usize..40,
    ) {
        let mut top = TopK::new(k);
        for (index, &key) in keys.iter().enumerate() {
            top.push(Key::of(key), index as u64, index);
        }
        let mut all: Vec<usize> = (0..keys.len()).collect();
        all.sort_by(|&a, &b| compare_keys(Key::of(keys[a]), Key::of(keys[b])).then(a.cmp(&b)));
        all.truncate(k);
        prop_assert_eq!(top.into_sorted_vec(), all);
    }
}

/// Pruning by lower bounds keeps exactly the top K of the exhaustive search
/// of `catalog` on `path` by `sort_by` with every other setting the
/// default (every configuration verified, a free start), and evaluates the
/// rest; so do 3 and 7 parts merged, each pruning by the pilot of the whole
/// pool from the start.
fn check_pruning(catalog: &Catalog, path: &Path, sort_by: modik_search::SortKey, top: usize) {
    let settings = SearchSettings {
        sort_by,
        top,
        ..SearchSettings::for_catalog(catalog)
    };
    let pruned = search(catalog, path, &settings).unwrap();
    let exhaustive = search(
        catalog,
        path,
        &SearchSettings {
            prune: false,
            ..settings.clone()
        },
    )
    .unwrap();
    assert_eq!(exhaustive.pruned, 0);
    assert_eq!(pruned.results, exhaustive.results, "{sort_by}, top {top}");
    assert_eq!(pruned.evaluated + pruned.pruned, exhaustive.evaluated);
    for count in [3, 7] {
        let parts = split(catalog, path, &settings, count);
        let merged = merge(catalog, path, &settings, parts).unwrap();
        assert_eq!(
            merged.results, exhaustive.results,
            "{sort_by}, top {top}, {count} parts"
        );
    }
}

/// The `count` parts of the search of `catalog` on `path`.
fn split(
    catalog: &Catalog,
    path: &Path,
    settings: &SearchSettings,
    count: u64,
) -> Vec<ShardRanking> {
    (0..count)
        .map(|index| {
            let shard = Shard::new(index, count).unwrap();
            search_shard(catalog, path, settings, shard, &mut |_| {}).unwrap()
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    /// Pruning keeps the exhaustive top K on random pools of up
    /// to 5 modules (every slide limited, so that reach is bounded) and a
    /// path partly beyond the reach of the smaller configurations, by a
    /// random sort key (the test below takes every key on one pool).
    #[test]
    fn pruned_top_k_equals_exhaustive_top_k(
        catalog in limited_pool(),
        sort_by in proptest::sample::select(modik_search::SortKey::ALL.to_vec()),
        top in 1usize..12,
        offset in 0.0..1.5f64,
    ) {
        check_pruning(&catalog, &far_path(offset), sort_by, top);
    }
}

/// Pruning keeps the exhaustive top K by every sort key, and
/// prunes: a pool of five slides and a revolute joint (so that the tracker
/// screens the configurations with it, and stops those whose samples so far
/// cost more than the best ten) on a path 1 m out, which the small
/// configurations cannot reach.
#[test]
fn pruning_keeps_the_top_k_by_every_key() {
    let slide = |axis: [f64; 3], mass_kg: f64| ModuleDescription {
        label: String::new(),
        kind: "prismatic".to_owned(),
        axes: Some(vec![axis]),
        ranges: Some(vec![[-0.1, 0.5]]),
        mass_kg,
        inertia_kg_m2: [[0.0; 3]; 3],
        centre_of_mass_m: [0.0; 3],
        end_effector_m: [0.05, 0.0, 0.0],
    };
    let revolute = ModuleDescription {
        kind: "revolute".to_owned(),
        axes: Some(vec![[0.0, 0.0, 1.0]]),
        ranges: None,
        inertia_kg_m2: [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]],
        end_effector_m: [0.1, 0.0, 0.0],
        ..slide([1.0, 0.0, 0.0], 2.0)
    };
    let catalog = numbered_catalog(
        vec![
            slide([1.0, 0.0, 0.0], 1.0),
            slide([0.0, 1.0, 0.0], 2.0),
            slide([0.0, 0.0, 1.0], 3.0),
            revolute,
            slide([1.0, 0.0, 0.0], 4.0),
            slide([0.0, 0.0, 1.0], 0.5),
        ],
        Vec::new(),
    );
    let path = far_path(1.0);
    for sort_by in modik_search::SortKey::ALL {
        check_pruning(&catalog, &path, sort_by, 10);
    }
    let settings = SearchSettings {
        top: 10,
        ..SearchSettings::for_catalog(&catalog)
    };
    // The pilot (every configuration of up to three modules, the first of
    // each longer length) fills the selection; of the rest, tracked runs
    // that cost more than the best ten are stopped.
    let ranking = search(&catalog, &path, &settings).unwrap();
    assert!(ranking.pruned > 0, "{} pruned", ranking.pruned);
}

//! Behaviour of the search: coverage, ranking, determinism, the cost's
//! defining formulas, and every error variant.

#![allow(clippy::unwrap_used)]

use std::collections::HashSet;
use std::f64::consts::PI;

use modik_modular::{
    Aim, BranchRule, Catalog, CatalogDescription, Configuration, JointStart, ModularRobot,
    ModuleDescription, Placement, follow_planar,
};
use modik_path::nalgebra::Point3;
use modik_path::{CurvedSinusoid, Interval, Parametric, Path, PlanarSinusoid, Sampling, map_path};
use modik_search::{
    CostWeights, Error, EvaluationSettings, FollowMethod, PartDocument, Ranking, RankingInputs,
    SearchSettings, Shard, ShardRanking, SortKey, Verify, evaluate, merge, merge_parts, search,
    search_shard,
};
use modik_testkit::tol;

mod common;
mod merge;

fn curved(dt: f64) -> Path {
    Path::from_curve(&CurvedSinusoid::paper(), &Sampling::Step { dt }).unwrap()
}

/// The planar sinusoid of Table 3 from the 1-2-3 home over 1 m of x.
fn planar(n: usize) -> Path {
    let start = Point3::new(0.31, 0.3, 1.95);
    let curve = PlanarSinusoid::paper(start, Interval::new(start.x, start.x + 1.0));
    Path::from_curve(&curve, &Sampling::Count { n }).unwrap()
}

fn module(label: &str, kind: &str, axes: Option<Vec<[f64; 3]>>) -> ModuleDescription {
    ModuleDescription {
        label: label.to_owned(),
        kind: kind.to_owned(),
        axes,
        ranges: None,
        mass_kg: 0.0,
        inertia_kg_m2: [[0.0; 3]; 3],
        centre_of_mass_m: [0.0; 3],
        end_effector_m: [0.0; 3],
    }
}

fn catalog(modules: Vec<ModuleDescription>) -> Catalog {
    Catalog::from_description(CatalogDescription {
        name: "test".to_owned(),
        slots: Vec::new(),
        modules,
    })
    .unwrap()
}

/// Six modules (1956 configurations, more than one chunk of the stream).
fn six_module_pool() -> Catalog {
    let mut modules = Catalog::simple_robot().description().modules;
    let mut heavy_x = module("5", "prismatic", Some(vec![[1.0, 0.0, 0.0]]));
    heavy_x.mass_kg = 3.0;
    heavy_x.ranges = Some(vec![[0.0, 0.4]]);
    heavy_x.end_effector_m = [0.05, 0.0, 0.0];
    let mut tilted = module("6", "prismatic", Some(vec![[1.0, 1.0, 0.0]]));
    tilted.mass_kg = 1.0;
    modules.extend([heavy_x, tilted]);
    catalog(modules)
}

#[track_caller]
fn assert_close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol::REORDERED * (1.0 + a.abs().max(b.abs())),
        "{what}: {a} vs {b}"
    );
}

#[test]
fn every_configuration_is_ranked_once() {
    for (catalog, path, settings, count) in [
        (
            Catalog::simple_robot(),
            curved(0.01),
            SearchSettings::simple_robot(),
            64,
        ),
        (
            Catalog::three_stage_robot(),
            planar(40),
            SearchSettings::three_stage_robot(),
            15,
        ),
    ] {
        let ranking = search(&catalog, &path, &settings).unwrap();
        assert_eq!(ranking.configurations, count);
        assert_eq!(ranking.results.len() as u64, count);
        assert!(ranking.evaluated <= count);
        let indices: HashSet<u64> = ranking.results.iter().map(|r| r.evaluation.index).collect();
        assert_eq!(indices, (0..count).collect());
        let labels: HashSet<&str> = ranking
            .results
            .iter()
            .map(|r| r.evaluation.label.as_str())
            .collect();
        assert_eq!(labels.len() as u64, count);
        let ranks: Vec<usize> = ranking.results.iter().map(|r| r.rank).collect();
        assert_eq!(ranks, (1..=count as usize).collect::<Vec<_>>());
        // The verified best ten first, by their verified cost, then the
        // rest by the screen's.
        let verified = ranking
            .results
            .iter()
            .take_while(|r| r.evaluation.verified.is_some())
            .count();
        assert_eq!(verified as u64, ranking.verified);
        assert_eq!(verified, 10.min(count as usize));
        let (head, tail) = ranking.results.split_at(verified);
        for part in [head, tail] {
            let costs: Vec<f64> = part.iter().map(|r| r.evaluation.metrics().cost).collect();
            assert!(costs.is_sorted(), "{costs:?}");
        }
        assert!(tail.iter().all(|r| r.evaluation.verified.is_none()));
    }
}

#[test]
fn top_k_is_the_head_of_the_full_ranking() {
    let catalog = Catalog::simple_robot();
    let path = curved(0.01);
    for sort_by in SortKey::ALL {
        let all = SearchSettings {
            sort_by,
            ..SearchSettings::simple_robot()
        };
        let full = search(&catalog, &path, &all).unwrap();
        for k in [5, 10, 20] {
            let top = search(
                &catalog,
                &path,
                &SearchSettings {
                    top: k,
                    ..all.clone()
                },
            )
            .unwrap();
            assert_eq!(top.results[..], full.results[..k], "{sort_by}, top {k}");
            assert_eq!(top.configurations, 64);
        }
    }
}

#[test]
fn ranking_is_identical_on_one_and_two_threads() {
    let catalog = six_module_pool();
    let path = curved(0.05);
    let settings = SearchSettings {
        top: 100,
        ..SearchSettings::for_catalog(&catalog)
    };
    let on = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| search(&catalog, &path, &settings).unwrap())
    };
    let (one, two) = (on(1), on(2));
    assert_eq!(one.configurations, 1956);
    assert_eq!(one, two);
}

/// A search split into N shards and merged is the search on one
/// machine, exactly in its results (every number, label and rank), for
/// every sort key, in whatever order the parts arrive.
#[test]
fn merged_shards_equal_one_search() {
    let catalog = six_module_pool();
    let path = curved(0.1);
    for sort_by in SortKey::ALL {
        let settings = SearchSettings {
            sort_by,
            top: 40,
            ..SearchSettings::for_catalog(&catalog)
        };
        let whole = search(&catalog, &path, &settings).unwrap();
        for count in [1, 2, 3, 7] {
            let mut parts: Vec<ShardRanking> = (0..count)
                .map(|index| {
                    let shard = Shard::new(index, count).unwrap();
                    search_shard(&catalog, &path, &settings, shard, &mut |_| {}).unwrap()
                })
                .collect();
            let ranges: Vec<_> = parts.iter().map(|p| p.range.clone()).collect();
            assert_eq!(ranges.first().unwrap().start, 0);
            assert_eq!(ranges.last().unwrap().end, 1956);
            assert!(
                ranges.windows(2).all(|w| w[0].end == w[1].start),
                "{ranges:?}"
            );
            parts.reverse();
            let merged = merge(&catalog, &path, &settings, parts).unwrap();
            assert_eq!(merged.results, whole.results, "{sort_by}, {count} shards");
            assert_eq!(
                (
                    merged.configurations,
                    merged.verified,
                    merged.sort_by,
                    merged.weights
                ),
                (
                    whole.configurations,
                    whole.verified,
                    whole.sort_by,
                    whole.weights
                )
            );
            // Each part prunes by its own best, so the split decides how many
            // are evaluated, but not how many classes there are.
            assert_eq!(
                merged.evaluated + merged.pruned,
                whole.evaluated + whole.pruned
            );
        }
    }
}

/// A part of a split search prunes by the pilot of the whole pool
/// from the start: part 700 of 1000 of the benchmark pool
/// (`catalogs/pool-10.toml`, 9864 configurations of all ten modules) keeps
/// fewer than its ten best, since the short configurations of the pilot
/// cost less than any of them (by its own best alone it would keep ten).
#[test]
fn a_part_prunes_by_the_pilot_of_the_whole_pool() {
    let catalog = common::pool_10();
    let settings = SearchSettings {
        top: 10,
        verify: Verify::None,
        ..SearchSettings::for_catalog(&catalog)
    };
    let shard = Shard::new(700, 1000).unwrap();
    let part = search_shard(&catalog, &curved(0.05), &settings, shard, &mut |_| {}).unwrap();
    assert_eq!(part.range.end - part.range.start, 9864);
    assert!(
        part.evaluated + part.pruned >= 10,
        "{} classes",
        part.evaluated + part.pruned
    );
    assert!(part.results.len() < 10, "{} kept", part.results.len());
}

/// Merge refuses parts that are not each shard of one split once.
#[test]
fn merge_refuses_missing_repeated_or_mixed_shards() {
    let catalog = Catalog::simple_robot();
    let path = curved(0.1);
    let settings = SearchSettings::simple_robot();
    let part = |index, count| {
        search_shard(
            &catalog,
            &path,
            &settings,
            Shard::new(index, count).unwrap(),
            &mut |_| {},
        )
        .unwrap()
    };
    let problem = |parts| match merge(&catalog, &path, &settings, parts).unwrap_err() {
        Error::CannotMerge { problem } => problem,
        other => panic!("{other:?}"),
    };
    assert_eq!(problem(vec![part(0, 3), part(2, 3)]), "2 of 3 shards given");
    assert_eq!(
        problem(vec![part(0, 2), part(0, 2)]),
        "shard 0/2 is given twice"
    );
    assert_eq!(
        problem(vec![part(0, 2), part(1, 3)]),
        "shard 1/3 among shards of 2"
    );
    assert!(matches!(
        Shard::new(3, 3),
        Err(Error::InvalidShard { index: 3, count: 3 })
    ));
}

/// Parts travel as JSON documents (`modik-rank-part/2`): a part read back
/// is the part written, and merging the documents gives the search; parts
/// of different rankings, other schemas and a `top` above the parts' are
/// refused by name.
#[test]
fn part_documents_round_trip_and_merge_to_the_search() {
    let catalog = Catalog::simple_robot();
    let path = curved(0.1);
    let settings = SearchSettings {
        top: 20,
        ..SearchSettings::simple_robot()
    };
    let document = |index, settings: &SearchSettings| {
        let part = search_shard(
            &catalog,
            &path,
            settings,
            Shard::new(index, 2).unwrap(),
            &mut |_| {},
        )
        .unwrap();
        let inputs = RankingInputs {
            catalog: &catalog,
            catalog_source: "built-in simple robot",
            path: &path,
            path_source: "curved-sinusoid at dt = 0.1",
            settings,
        };
        let written = PartDocument::new(&inputs, part);
        let read = PartDocument::from_json(&written.to_json().unwrap()).unwrap();
        assert_eq!(read, written);
        (format!("part {index}"), read)
    };
    let whole = search(&catalog, &path, &settings).unwrap();
    let merged = merge_parts(vec![document(1, &settings), document(0, &settings)], None).unwrap();
    assert_eq!(
        merged.ranking,
        Ranking {
            evaluated: merged.ranking.evaluated,
            pruned: merged.ranking.pruned,
            ..whole.clone()
        }
    );
    assert_eq!(merged.inputs().path_source, "curved-sinusoid at dt = 0.1");
    let top5 = merge_parts(
        vec![document(0, &settings), document(1, &settings)],
        Some(5),
    )
    .unwrap();
    assert_eq!(top5.ranking.results, whole.results[..5]);

    let other = SearchSettings {
        sort_by: SortKey::MaxError,
        ..settings.clone()
    };
    let error = merge_parts(vec![document(0, &settings), document(1, &other)], None).unwrap_err();
    assert_eq!(
        error.to_string(),
        "part 0 and part 1 are parts of different rankings (catalog, path or settings differ)"
    );
    let error = merge_parts(
        vec![document(0, &settings), document(1, &settings)],
        Some(21),
    )
    .unwrap_err();
    assert!(
        matches!(
            error,
            Error::TopAboveParts {
                asked: 21,
                kept: 20
            }
        ),
        "{error}"
    );
    assert!(matches!(merge_parts(vec![], None), Err(Error::NoParts)));
    assert!(matches!(
        PartDocument::from_json(r#"{"schema": "modik-rank/2"}"#),
        Err(Error::PartSchema { found }) if found == "modik-rank/2"
    ));
    assert!(matches!(
        PartDocument::from_json("[1, 2"),
        Err(Error::NotAPart { .. })
    ));
}

#[test]
fn progress_reaches_the_total_in_order() {
    let catalog = six_module_pool();
    let path = curved(0.1);
    let mut seen = Vec::new();
    modik_search::search_with_progress(
        &catalog,
        &path,
        &SearchSettings {
            top: 1,
            ..SearchSettings::for_catalog(&catalog)
        },
        &mut |p| seen.push(p),
    )
    .unwrap();
    assert!(seen.len() >= 2);
    assert!(seen.windows(2).all(|w| w[0].done <= w[1].done));
    let last = seen.last().unwrap();
    assert_eq!((last.done, last.total), (1956, 1956));
}

#[test]
fn evaluate_equals_the_search_entry() {
    let catalog = Catalog::three_stage_robot();
    let path = planar(30);
    let settings = SearchSettings::three_stage_robot();
    let ranking = search(&catalog, &path, &settings).unwrap();
    for entry in &ranking.results {
        let direct = evaluate(
            &catalog,
            &entry.evaluation.configuration,
            &path,
            &settings.evaluation,
        )
        .unwrap();
        if entry.evaluation.evaluated_as == entry.evaluation.label {
            // The search also verified the best ten.
            let screened = modik_search::Evaluation {
                verified: None,
                ..entry.evaluation.clone()
            };
            assert_eq!(direct, screened);
        } else {
            assert_eq!(direct.label, entry.evaluation.label);
            assert_close(
                direct.screen.cost,
                entry.evaluation.screen.cost,
                &direct.label,
            );
        }
    }
}

#[test]
fn cost_is_the_weighted_sum_of_its_terms() {
    let catalog = Catalog::three_stage_robot();
    let path = planar(30);
    let weights = CostWeights {
        actuation: 0.5,
        inertia: 3.0,
        error: 100.0,
    };
    let mut settings = EvaluationSettings::three_stage_robot();
    settings.weights = weights;
    for configuration in catalog.configurations() {
        let e = evaluate(&catalog, &configuration, &path, &settings).unwrap();
        let t = e.screen.cost_terms;
        let expected = 0.5 * t.actuation + 3.0 * t.inertia + 100.0 * t.error;
        assert_close(e.screen.cost, expected, &e.label);
        assert_eq!(e.screen.cost, t.weighted(&weights));
    }
}

#[test]
fn error_term_is_half_the_sum_of_squared_path_errors() {
    let catalog = Catalog::simple_robot();
    let path = curved(0.01);
    let n = path.point_count() as f64;
    for configuration in catalog.configurations() {
        let e = evaluate(
            &catalog,
            &configuration,
            &path,
            &EvaluationSettings::simple_robot(),
        )
        .unwrap();
        assert_close(
            e.screen.cost_terms.error,
            0.5 * n * e.screen.rms_error_m.powi(2),
            &e.label,
        );
        assert_eq!(
            e.screen.reachable,
            e.screen.max_error_m <= 1e-9,
            "{}",
            e.label
        );
    }
}

#[test]
fn a_massless_pool_costs_only_its_path_error() {
    let catalog = Catalog::simple_robot();
    let ranking = search(&catalog, &curved(0.01), &SearchSettings::simple_robot()).unwrap();
    for entry in &ranking.results {
        let e = &entry.evaluation;
        assert_eq!(
            (e.screen.cost_terms.actuation, e.screen.cost_terms.inertia),
            (0.0, 0.0)
        );
        assert_eq!(e.screen.cost, e.screen.cost_terms.error);
    }
}

#[test]
fn actuation_of_one_slide_along_a_line_is_half_m_sum_of_squared_travel() {
    // Points on a line along x, placed at the tool: the slide takes all of
    // each step.
    let (n, length_m, mass_kg) = (11usize, 0.5, 2.5);
    let mut slide = module("1", "prismatic", Some(vec![[1.0, 0.0, 0.0]]));
    slide.mass_kg = mass_kg;
    let catalog = catalog(vec![slide]);
    let points = (0..n)
        .map(|k| Point3::new(1.0 + length_m * k as f64 / (n - 1) as f64, 0.0, 0.0))
        .collect();
    let path = Path::new(points).unwrap();
    let configuration = Configuration::parse(&catalog, "(1)").unwrap();
    let settings = EvaluationSettings::for_catalog(&catalog);
    let settings = EvaluationSettings {
        method: FollowMethod::SimpleIk(BranchRule::SmallestMagnitude),
        placement: Placement::PathAtTool,
        ..settings
    };
    let e = evaluate(&catalog, &configuration, &path, &settings).unwrap();
    // x̃_k = k h, h = L/(n−1): ½ m h² Σ k² = ½ m h² (n−1) n (2n−1) / 6.
    let h = length_m / (n - 1) as f64;
    let sum_k2 = ((n - 1) * n * (2 * n - 1)) as f64 / 6.0;
    assert_close(
        e.screen.cost_terms.actuation,
        0.5 * mass_kg * h * h * sum_k2,
        "actuation",
    );
    assert_eq!(e.screen.cost_terms.inertia, 0.0);
    assert!(
        e.screen.max_error_m <= tol::REPLAY,
        "{}",
        e.screen.max_error_m
    );
}

#[test]
fn inertia_of_a_mass_swept_about_an_axis_follows_the_parallel_axis_theorem() {
    // A revolute module about z with an arm of r, then a slide of mass m
    // along the rotated arm, following an arc of radius r about the axis.
    let (r_m, mass_kg, own_kg_m2) = (0.4, 3.0, 0.2);
    let mut revolute = module("1", "revolute", Some(vec![[0.0, 0.0, 1.0]]));
    revolute.end_effector_m = [r_m, 0.0, 0.0];
    revolute.mass_kg = 1.0;
    revolute.inertia_kg_m2 = [[0.7, 0.0, 0.0], [0.0, 0.9, 0.0], [0.0, 0.0, own_kg_m2]];
    let mut slide = module("2", "prismatic", Some(vec![[1.0, 0.0, 0.0]]));
    slide.mass_kg = mass_kg;
    let catalog = catalog(vec![revolute, slide]);
    let arc = Parametric::new(Interval::new(0.0, PI / 3.0), |t: f64| {
        Point3::new(r_m * t.cos(), r_m * t.sin(), 0.0)
    });
    let path = Path::from_curve(&arc, &Sampling::Count { n: 25 }).unwrap();
    let configuration = Configuration::parse(&catalog, "(12)").unwrap();
    let settings = EvaluationSettings::for_catalog(&catalog);
    let e = evaluate(&catalog, &configuration, &path, &settings).unwrap();

    // The same run, through the modular crate's own API.
    let robot = ModularRobot::new(&catalog, &configuration).unwrap();
    let map = map_path(&path, &FollowMethod::planar_map()).unwrap();
    let q = JointStart::Lower.resolve(&robot).unwrap();
    let placed = Placement::Absolute.place(robot.chain(), &path, &q).unwrap();
    let run = follow_planar(&robot, &placed, &q, &map, Aim::Target).unwrap();
    let trajectory = &run.trajectory;
    // The slide's centre of mass sits on the rotated arm at r + s from the
    // axis: I_p = (I_zz + m (r + s)²) θ̃².
    let expected: f64 = (0..trajectory.sample_count())
        .map(|k| {
            let theta = trajectory.displacement(k, 0);
            let s = trajectory.sample(k)[1];
            (own_kg_m2 + mass_kg * (r_m + s).powi(2)) * theta * theta
        })
        .sum();
    assert!(expected > 0.1, "the arc must turn the joint: {expected}");
    assert_close(e.screen.cost_terms.inertia, 0.5 * expected, "inertia");
}

#[test]
fn deduplication_evaluates_fewer_and_reports_every_member() {
    let catalog = Catalog::simple_robot();
    let path = curved(0.02);
    let ranking = search(&catalog, &path, &SearchSettings::simple_robot()).unwrap();
    let brute = search(
        &catalog,
        &path,
        &SearchSettings {
            deduplicate: false,
            ..SearchSettings::simple_robot()
        },
    )
    .unwrap();
    assert_eq!(brute.evaluated, 64);
    let shared = ranking
        .results
        .iter()
        .filter(|r| r.evaluation.evaluated_as != r.evaluation.label)
        .count() as u64;
    assert!(shared > 0);
    assert_eq!(ranking.evaluated + shared, 64);
    // The six orders of the three slides are one class.
    let class: Vec<&str> = ranking
        .results
        .iter()
        .filter(|r| r.evaluation.evaluated_as == "(123)")
        .map(|r| r.evaluation.label.as_str())
        .collect();
    assert_eq!(class.len(), 6, "{class:?}");
}

#[test]
fn invalid_weight_names_the_weight_and_value() {
    let mut settings = SearchSettings::simple_robot();
    settings.evaluation.weights.inertia = -1.5;
    let error = search(&Catalog::simple_robot(), &curved(0.1), &settings).unwrap_err();
    assert!(matches!(error, Error::InvalidWeight { name: "inertia", value } if value == -1.5));
    let message = error.to_string();
    assert!(
        message.contains("`inertia`") && message.contains("-1.5"),
        "{message}"
    );
}

/// A cost that overflows (a 1e9 kg slide moved 0.5 m,
/// weighted by 1e300) is an error naming the configuration, the number and
/// the terms; it was written as JSON `null` and CSV `inf`.
#[test]
fn a_cost_that_overflows_is_an_error_not_an_infinite_number() {
    let mut slide = module("1", "prismatic", Some(vec![[1.0, 0.0, 0.0]]));
    slide.mass_kg = 1e9;
    let catalog = catalog(vec![slide]);
    let points = (0..11)
        .map(|k| Point3::new(1.0 + 0.05 * f64::from(k), 0.0, 0.0))
        .collect();
    let path = Path::new(points).unwrap();
    let mut settings = SearchSettings::for_catalog(&catalog);
    settings.evaluation.placement = Placement::PathAtTool;
    settings.evaluation.weights.actuation = 1e300;
    let error = search(&catalog, &path, &settings).unwrap_err();
    assert!(
        matches!(&error, Error::NonFiniteMetric { label, quantity: "cost", value, .. }
            if label == "(1)" && value.is_infinite()),
        "{error:?}"
    );
    let message = error.to_string();
    assert!(
        message.contains("configuration (1): its cost is inf")
            && message.contains("actuation 1e300"),
        "{message}"
    );
    // Unweighted, the same configuration's numbers are finite.
    settings.evaluation.weights.actuation = 1.0;
    let ranking = search(&catalog, &path, &settings).unwrap();
    let screen = &ranking.results[0].evaluation.screen;
    assert_eq!(screen.first_non_finite(), None, "{screen:?}");
}

#[test]
fn invalid_reach_tolerance_names_the_value() {
    let mut settings = SearchSettings::simple_robot();
    settings.evaluation.reach_tol_m = f64::NAN;
    let error = search(&Catalog::simple_robot(), &curved(0.1), &settings).unwrap_err();
    assert!(matches!(error, Error::InvalidReachTolerance { value } if value.is_nan()));
    assert!(error.to_string().contains("NaN m"), "{error}");
}

#[test]
fn a_pool_of_21_modules_is_too_large() {
    let modules = (0..21)
        .map(|i| module(&format!("m{i}"), "prismatic", Some(vec![[1.0, 0.0, 0.0]])))
        .collect();
    let error = search(
        &catalog(modules),
        &curved(0.1),
        &SearchSettings::simple_robot(),
    )
    .unwrap_err();
    assert!(matches!(error, Error::PoolTooLarge { modules: 21 }));
    assert!(error.to_string().contains("21 modules"), "{error}");
}

#[test]
fn a_non_planar_path_for_the_planar_method_is_a_path_error() {
    let mut settings = SearchSettings::three_stage_robot();
    settings.evaluation.method = FollowMethod::Planar(FollowMethod::planar_map());
    let error = search(&Catalog::three_stage_robot(), &curved(0.01), &settings).unwrap_err();
    assert!(matches!(
        error,
        Error::Path(modik_path::Error::NonPlanar { .. })
    ));
    assert!(error.to_string().contains("not planar"), "{error}");
}

#[test]
fn start_values_that_do_not_fit_name_the_configuration() {
    let mut settings = SearchSettings::simple_robot();
    settings.evaluation.start = JointStart::Values(vec![0.0; 5]);
    let error = search(&Catalog::simple_robot(), &curved(0.1), &settings).unwrap_err();
    // The first configuration in enumeration order fails first.
    assert!(matches!(&error, Error::Configuration { label, .. } if label == "(1)"));
    let message = error.to_string();
    assert!(
        message.contains("(1)") && message.contains("5 start joint values"),
        "{message}"
    );
}

/// Found by the fuzzer (`search`, docs/fuzzing.md): a module whose end
/// effector sits 1.5e-154 m off its rotary joint's axis gives that joint a
/// tiny column, the exact tracker's undamped step turned it by 5.7e153 rad
/// (accepted: any turn is some pose), and the inertia cost overflowed to
/// +inf in an `Ok` ranking. A step now turns a revolute joint by at most
/// half a turn, so the joint motion and every cost stay finite.
#[test]
fn a_joint_with_a_tiny_lever_arm_is_not_spun_by_the_tracker() {
    let text = r#"
[[modules]]
label = "1"
kind = "rotary_zx"
mass_kg = 10.125
centre_of_mass_m = [0.0, 4.375, 0.0]
end_effector_m = [0.0, 0.0, 11.125]

[[modules]]
label = "2"
kind = "revolute"
axes = [[10.625, 0.0, -12.0]]
ranges = [[-1.5873685817951664e-151, 0.0]]
mass_kg = 8.0
centre_of_mass_m = [5.625, 5.5, 13.875]
end_effector_m = [0.0, 0.0, 15.875]

[[modules]]
label = "4"
kind = "rotary_zx"
mass_kg = 2.625
centre_of_mass_m = [15.75, 0.0, 0.0]
end_effector_m = [0.125, 0.0, 1.5037021275584047e-154]
"#;
    let catalog = Catalog::from_toml_str(text).unwrap();
    let path = Path::new(vec![
        Point3::new(-1.5873685817951664e-151, 0.0, 8.0),
        Point3::new(10.625, 15.25, 9.5),
        Point3::new(-13.375, 0.0, 0.0),
        Point3::new(0.0, 0.0, 0.0),
    ])
    .unwrap();
    let mut settings = SearchSettings::for_catalog(&catalog);
    settings.evaluation.start = JointStart::Middle;
    settings.verify = Verify::All;
    let ranking = search(&catalog, &path, &settings).unwrap();
    assert_eq!(ranking.results.len(), 15);
    for ranked in &ranking.results {
        let e = &ranked.evaluation;
        for metrics in [Some(&e.screen), e.verified.as_ref()].into_iter().flatten() {
            assert!(
                metrics.cost.is_finite() && metrics.cost_terms.inertia.is_finite(),
                "{}: {metrics:?}",
                e.label
            );
            // At most 50 steps per sample, each of at most π rad.
            assert!(
                metrics.max_joint_jump <= 50.0 * PI,
                "{}: {metrics:?}",
                e.label
            );
        }
    }
}

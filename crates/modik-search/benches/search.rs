//! Benchmarks of the configuration search (SPEC §8).
//!
//! - `search/simple_robot/64x1048/one_thread`: all 64 configurations of the
//!   simple robot on the curved sinusoid at dt = 0.001 (1048 points),
//!   screened (no verification); `verify_all/two_threads` with every one
//!   verified by the exact tracker.
//! - `search/three_stage/helix1000/verify_all`: the three-stage robot's 15
//!   configurations on a 1000-point helix near its tool, screened and all
//!   verified.
//! - `search/pool8/curved_dt0.01/two_threads`: a pool of 8 modules (109 600
//!   configurations) on the curved sinusoid at dt = 0.01.
//! - `search/pool10_first8/curved_dt0.01/two_threads`: the first 8 modules
//!   of the benchmark pool `catalogs/pool-10.toml` (109 600 configurations,
//!   masses 5–9 kg, so that tracked runs are stopped by the cost of moving
//!   the tool) on the same path, top 10.
//! - `search/configurations_per_second/pool_N`: throughput against pool size.

#![allow(missing_docs, clippy::unwrap_used)]

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use modik_modular::{
    BranchRule, Catalog, CatalogDescription, ModuleDescription, configuration_count,
};
use modik_path::nalgebra::Point3;
use modik_path::{CurvedSinusoid, Interval, Parametric, Path, Sampling};
use modik_search::{FollowMethod, SearchSettings, Verify, search};
use modik_testkit::SeededRng;

fn curved(dt: f64) -> Path {
    Path::from_curve(&CurvedSinusoid::paper(), &Sampling::Step { dt }).unwrap()
}

/// The simple robot's four modules and four more with seeded masses and
/// offsets: slides along x, y and z with ranges, and a revolute joint about z.
fn pool(n: usize) -> Catalog {
    let mut rng = SeededRng::new(8);
    let mut modules = Catalog::simple_robot().description().modules;
    let extra = [
        ("5", "prismatic", [1.0, 0.0, 0.0]),
        ("6", "prismatic", [0.0, 1.0, 0.0]),
        ("7", "revolute", [0.0, 0.0, 1.0]),
        ("8", "prismatic", [0.0, 0.0, 1.0]),
    ];
    for (label, kind, axis) in extra {
        let offset = rng.vector(0.1);
        modules.push(ModuleDescription {
            label: label.to_owned(),
            kind: kind.to_owned(),
            axes: Some(vec![axis]),
            ranges: Some(vec![[-1.0, 1.0]]),
            mass_kg: 5.0 + 4.0 * rng.uniform(),
            inertia_kg_m2: [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]],
            centre_of_mass_m: [0.0; 3],
            end_effector_m: [offset.x, offset.y, offset.z],
        });
    }
    modules.truncate(n);
    Catalog::from_description(CatalogDescription {
        name: format!("bench pool of {n}"),
        slots: Vec::new(),
        modules,
    })
    .unwrap()
}

fn on_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

fn simple_robot(c: &mut Criterion) {
    let catalog = Catalog::simple_robot();
    let path = curved(0.001);
    let mut group = c.benchmark_group("search/simple_robot/64x1048");
    for (name, deduplicate, verify, threads) in [
        ("one_thread", true, Verify::None, 1),
        ("one_thread_brute_force", false, Verify::None, 1),
        ("verify_all/two_threads", true, Verify::All, 2),
    ] {
        let settings = SearchSettings {
            deduplicate,
            verify,
            ..SearchSettings::simple_robot()
        };
        group.bench_function(name, |b| {
            on_threads(threads, || {
                b.iter(|| black_box(search(&catalog, &path, &settings).unwrap()));
            });
        });
    }
    group.finish();
}

/// A helix of radius 5 cm about the three-stage robot's tool at its home,
/// rising 2 cm over two turns, 1000 points.
fn helix_near_the_three_stage_tool() -> Path {
    let curve = Parametric::new(Interval::new(0.0, 4.0 * std::f64::consts::PI), |t: f64| {
        Point3::new(
            0.31 + 0.05 * t.cos(),
            0.3 + 0.05 * t.sin(),
            1.95 + 0.02 * t / (4.0 * std::f64::consts::PI),
        )
    });
    Path::from_curve(&curve, &Sampling::Count { n: 1000 }).unwrap()
}

fn three_stage(c: &mut Criterion) {
    let catalog = Catalog::three_stage_robot();
    let path = helix_near_the_three_stage_tool();
    let settings = SearchSettings {
        verify: Verify::All,
        ..SearchSettings::for_catalog(&catalog)
    };
    let mut group = c.benchmark_group("search/three_stage/helix1000");
    group.bench_function("verify_all", |b| {
        on_threads(1, || {
            b.iter(|| black_box(search(&catalog, &path, &settings).unwrap()));
        });
    });
    group.finish();
}

/// `search` of `catalog` on the curved sinusoid at dt = 0.01, top `top`,
/// on two threads, as the bench `group`/two_threads.
fn two_threads(c: &mut Criterion, group: &str, catalog: &Catalog, top: usize) {
    let path = curved(0.01);
    let settings = SearchSettings {
        top,
        ..SearchSettings::for_catalog(catalog)
    };
    let mut group = c.benchmark_group(group);
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(20));
    group.throughput(Throughput::Elements(
        configuration_count(catalog.len()).unwrap(),
    ));
    group.bench_function("two_threads", |b| {
        on_threads(2, || {
            b.iter(|| black_box(search(catalog, &path, &settings).unwrap()));
        });
    });
    group.finish();
}

fn pool8(c: &mut Criterion) {
    two_threads(c, "search/pool8/curved_dt0.01", &pool(8), 20);
}

/// The first `n` modules of `catalogs/pool-10.toml`.
fn benchmark_pool(n: usize) -> Catalog {
    let mut description = common::pool_10().description();
    description.modules.truncate(n);
    Catalog::from_description(description).unwrap()
}

fn pool10_first8(c: &mut Criterion) {
    two_threads(
        c,
        "search/pool10_first8/curved_dt0.01",
        &benchmark_pool(8),
        10,
    );
}

fn throughput(c: &mut Criterion) {
    let path = curved(0.01);
    let mut group = c.benchmark_group("search/configurations_per_second");
    group.sample_size(10);
    for n in 3..=7 {
        let catalog = pool(n);
        let mut settings = SearchSettings {
            top: 20,
            ..SearchSettings::for_catalog(&catalog)
        };
        // The screen alone: the simple-IK step where it applies, the tracker
        // for configurations with the revolute module 7.
        settings.evaluation.method = FollowMethod::SimpleIk(BranchRule::SmallestMagnitude);
        settings.verify = Verify::None;
        group.throughput(Throughput::Elements(configuration_count(n).unwrap()));
        group.bench_function(format!("pool_{n}"), |b| {
            on_threads(1, || {
                b.iter(|| black_box(search(&catalog, &path, &settings).unwrap()));
            });
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    simple_robot,
    three_stage,
    pool8,
    pool10_first8,
    throughput
);
criterion_main!(benches);

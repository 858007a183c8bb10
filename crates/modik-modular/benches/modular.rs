//! Modular benches: generated forward kinematics, one IK step, and all 64
//! configurations of the simple robot following the curved sinusoid by the
//! simple-IK step (seeded inputs).
//!
//! `fk/4_modules` and `ik/step` time one call through criterion's
//! `iter_batched` (which also moves each result into criterion's buffer);
//! the `_x1000` variants time a loop over 1000 seeded inputs, whose time per
//! input is the cost of one call without that harness overhead.
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use modik_geometry::nalgebra::Point3;
use modik_modular::{
    Aim, BranchRule, Catalog, Configuration, JointStart, ModularRobot, Placement, SimpleIkSettings,
    follow_simple, ik_step,
};
use modik_path::{CurvedSinusoid, Path, Sampling};
use modik_testkit::SeededRng;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut rng = SeededRng::new(0x5eed);
    let catalog = Catalog::simple_robot();
    let robot =
        ModularRobot::new(&catalog, &Configuration::parse(&catalog, "(1234)").unwrap()).unwrap();
    let mut group = c.benchmark_group("modular");
    group.bench_function("fk/4_modules", |b| {
        b.iter_batched(
            || {
                let v = rng.vector(0.01);
                let w = rng.vector(0.01);
                [v.x, v.y, v.z, w.x, w.y]
            },
            |q| robot.chain().forward_kinematics(black_box(&q)),
            BatchSize::SmallInput,
        )
    });
    let qs: Vec<[f64; 5]> = (0..1000)
        .map(|_| {
            let v = rng.vector(0.01);
            let w = rng.vector(0.01);
            [v.x, v.y, v.z, w.x, w.y]
        })
        .collect();
    group.bench_function("fk/4_modules_x1000", |b| {
        b.iter(|| {
            qs.iter()
                .map(|q| robot.chain().forward_kinematics(black_box(q)).translation.x)
                .sum::<f64>()
        })
    });
    let settings = SimpleIkSettings::paper();
    group.bench_function("ik/step", |b| {
        b.iter_batched(
            || {
                let p = Point3::from(rng.vector(1.0));
                (p, p + rng.vector(0.01))
            },
            |(p, q)| ik_step(black_box(&p), black_box(&q), None, &settings),
            BatchSize::SmallInput,
        )
    });
    let pairs: Vec<(Point3<f64>, Point3<f64>)> = (0..1000)
        .map(|_| {
            let p = Point3::from(rng.vector(1.0));
            (p, p + rng.vector(0.01))
        })
        .collect();
    group.bench_function("ik/step_x1000", |b| {
        b.iter(|| {
            pairs
                .iter()
                .map(|(p, q)| ik_step(black_box(p), black_box(q), None, &settings).theta_z())
                .sum::<f64>()
        })
    });
    let path = Path::from_curve(&CurvedSinusoid::paper(), &Sampling::Step { dt: 0.001 }).unwrap();
    let placed: Vec<_> = catalog
        .configurations()
        .map(|c| {
            let robot = ModularRobot::new(&catalog, &c).unwrap();
            let q = JointStart::Lower.resolve(&robot).unwrap();
            let placed = Placement::ToolAtPath
                .place(robot.chain(), &path, &q)
                .unwrap();
            (robot, placed, q)
        })
        .collect();
    group.sample_size(20);
    group.bench_function("follow_simple/all_64_curved_sinusoid", |b| {
        b.iter(|| {
            placed
                .iter()
                .map(|(robot, placed, q)| {
                    follow_simple(robot, placed, q, BranchRule::SmallestMagnitude, Aim::Target)
                        .unwrap()
                        .error
                        .mean_m
                })
                .sum::<f64>()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

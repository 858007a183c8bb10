//! Geometry benches: compose, exp, log, subproblem 2 (seeded inputs; the
//! `_x1000` variants loop over 1000 seeded inputs per iteration).
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use modik_geometry::nalgebra::{UnitQuaternion, Vector3};
use modik_geometry::{Twist, compose, exp, log, subproblem2};
use modik_testkit::SeededRng;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut rng = SeededRng::new(0x5eed);
    let mut group = c.benchmark_group("geometry");
    group.bench_function("compose", |b| {
        b.iter_batched(
            || (rng.pose(), rng.pose()),
            |(x, y)| compose(black_box(&x), black_box(&y)),
            BatchSize::SmallInput,
        )
    });
    group.bench_function("exp", |b| {
        b.iter_batched(
            || Twist::new(rng.vector(1.0), rng.vector(1.0)),
            |xi| exp(black_box(&xi)),
            BatchSize::SmallInput,
        )
    });
    group.bench_function("log", |b| {
        b.iter_batched(|| rng.pose(), |t| log(black_box(&t)), BatchSize::SmallInput)
    });
    group.bench_function("subproblem2", |b| {
        b.iter_batched(
            || {
                let p = rng.vector(1.0);
                let q = UnitQuaternion::from_scaled_axis(rng.vector(1.0)) * p;
                (p, q)
            },
            |(p, q)| {
                subproblem2(
                    &Vector3::z_axis(),
                    &Vector3::x_axis(),
                    black_box(&p),
                    black_box(&q),
                )
            },
            BatchSize::SmallInput,
        )
    });
    // The simple robot's case (axes z then x, a small step p → q), both
    // the smallest solution, over 1000 seeded pairs per iteration.
    let pairs: Vec<(Vector3<f64>, Vector3<f64>)> = (0..1000)
        .map(|_| {
            let p = rng.vector(1.0);
            (p, p + rng.vector(0.01))
        })
        .collect();
    let (z, x) = (Vector3::z_axis(), Vector3::x_axis());
    group.bench_function("subproblem2_smallest_zx_x1000", |b| {
        b.iter(|| {
            pairs
                .iter()
                .filter_map(|(p, q)| subproblem2(&z, &x, black_box(p), black_box(q)).ok())
                .map(|s| s.smallest().angles.theta_1)
                .sum::<f64>()
        })
    });
    // Floors: the libm calls the kernels above cannot avoid (subproblem 2
    // needs up to four atan2, the path map one per point, a revolute joint one
    // sin_cos), measured so docs/performance.md can compare against them.
    group.bench_function("floor/atan2", |b| {
        b.iter_batched(
            || (rng.uniform(), rng.uniform()),
            |(y, x)| black_box(y).atan2(black_box(x)),
            BatchSize::SmallInput,
        )
    });
    group.bench_function("floor/sin_cos", |b| {
        b.iter_batched(
            || rng.uniform() * 3.0,
            |a| black_box(a).sin_cos(),
            BatchSize::SmallInput,
        )
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

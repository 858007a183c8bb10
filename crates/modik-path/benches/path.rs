//! Path map benches: the circle at dt = 0.001 (6284 points, Fig. 4), reported
//! per point.
#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use modik_path::nalgebra::Point3;
use modik_path::{Circle, MapSettings, Path, Reconstruction, Sampling, map_path};

fn circle() -> Path {
    Path::from_curve(&Circle::paper(), &Sampling::Step { dt: 0.001 }).unwrap()
}

fn bench_map(c: &mut Criterion) {
    let path = circle();
    let settings = MapSettings::fig4();
    let map = map_path(&path, &settings).unwrap();
    let mut group = c.benchmark_group("path");
    group.throughput(Throughput::Elements(path.point_count() as u64));

    group.bench_function("sample/circle/per_point", |b| {
        b.iter(|| Path::from_curve(black_box(&Circle::paper()), &Sampling::Step { dt: 0.001 }))
    });
    group.bench_function("map/per_point", |b| {
        b.iter(|| map_path(black_box(&path), black_box(&settings)))
    });
    let given = MapSettings {
        normal: modik_path::PlaneNormal::Given(map.normal()),
        ..settings
    };
    group.bench_function("map/given_normal/per_point", |b| {
        b.iter(|| map_path(black_box(&path), black_box(&given)))
    });
    let mut out: Vec<Point3<f64>> = Vec::with_capacity(path.point_count());
    for (name, mode) in [
        ("reconstruct/exact/per_point", Reconstruction::Exact),
        (
            "reconstruct/first_order/per_point",
            Reconstruction::FirstOrder,
        ),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| black_box(&map).reconstruct_into(mode, &mut out));
        });
    }
    for (name, mode) in [
        ("map_reconstruct/exact/per_point", Reconstruction::Exact),
        (
            "map_reconstruct/first_order/per_point",
            Reconstruction::FirstOrder,
        ),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| {
                let map = map_path(black_box(&path), &settings).unwrap();
                map.reconstruct_into(mode, &mut out);
            });
        });
    }
    group.finish();
}

criterion_group!(benches, bench_map);
criterion_main!(benches);

//! Mapping benches: forward kinematics and Jacobian, the SVD step, and the
//! tracking pipeline on SPEC §6's arm and path (dt = 0.001, 1048 samples).
//!
//! Per-point times are the `track/*` medians divided by the sample count
//! (criterion also prints them as element throughput).

#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use modik_mapping::nalgebra::{DMatrix, DVector, Matrix6xX};
use modik_mapping::{
    ClosestSettings, MappingSettings, PAPER_ARM_Q_START, RankCutoff, StepSettings, StepSolver,
    Task, null_space, paper_arm, paper_arm_task_curve, solve_linearised, track, track_closest,
};
use modik_path::{Path, Sampling};
use modik_testkit::SeededRng;

#[path = "../tests/common/mod.rs"]
mod common;
use common::snake;

fn joints(rng: &mut SeededRng, n: usize) -> Vec<f64> {
    (0..n).map(|_| 3.0 * rng.uniform()).collect()
}

fn kinematics(c: &mut Criterion) {
    let arm = paper_arm();
    let mut rng = SeededRng::new(1);
    // A ring of seeded joint vectors, cycled so no iteration allocates.
    let ring: Vec<Vec<f64>> = (0..64).map(|_| joints(&mut rng, 6)).collect();
    let mut jacobian = Matrix6xX::zeros(6);
    let mut k = 0;
    c.bench_function("mapping/kinematics/fk_jacobian/paper_arm", |b| {
        b.iter(|| {
            k = (k + 1) % ring.len();
            black_box(arm.jacobian_into(black_box(&ring[k]), &mut jacobian))
        })
    });
    c.bench_function("mapping/kinematics/fk/paper_arm", |b| {
        b.iter(|| {
            k = (k + 1) % ring.len();
            black_box(arm.forward_kinematics(black_box(&ring[k])))
        })
    });
}

fn steps(c: &mut Criterion) {
    let mut rng = SeededRng::new(2);
    for (name, chain) in [("paper_arm", paper_arm()), ("snake_30", snake(30))] {
        let n = chain.dof();
        let q = joints(&mut rng, n);
        let jc: DMatrix<f64> = chain.jacobian(&q).rows(3, 3).into_owned();
        let rhs = DVector::from_fn(3, |_, _| 1e-3 * rng.uniform());
        let z = DVector::from_fn(n, |_, _| 1e-2 * rng.uniform());
        let settings = StepSettings::minimum_norm();
        c.bench_function(&format!("mapping/step/svd_min_norm/{name}"), |b| {
            b.iter(|| black_box(solve_linearised(&jc, &rhs, None, &settings).unwrap()))
        });
        c.bench_function(&format!("mapping/step/svd_null_space/{name}"), |b| {
            b.iter(|| black_box(solve_linearised(&jc, &rhs, Some(&z), &settings).unwrap()))
        });
    }
    let square = DMatrix::from_fn(7, 7, |_, _| rng.uniform());
    c.bench_function("mapping/svd/full_7x7", |b| {
        b.iter(|| black_box(null_space(&square, RankCutoff::MachinePrecision).unwrap()))
    });
}

fn tracking(c: &mut Criterion) {
    let arm = paper_arm();
    // SPEC §6's task at dt = 0.001 (1048 samples) and 1e-4 (10,472), the
    // two step sizes `cargo xtask bench-peers` compares with the peers.
    for (dt, group_name) in [(1e-3, "mapping/track"), (1e-4, "mapping/track_dt1e-4")] {
        let path = Path::from_curve(&paper_arm_task_curve(), &Sampling::Step { dt }).unwrap();
        let task = Task::from_path(&path);
        let mut group = c.benchmark_group(group_name);
        group.throughput(Throughput::Elements(task.len() as u64));
        let modes = [
            ("newton", MappingSettings::reference()),
            ("closed_loop", MappingSettings::reference_closed_loop()),
            ("open_loop", MappingSettings::reference_open_loop()),
        ];
        for (mode, settings) in modes {
            for (solver_name, solver) in [
                ("normal_equations", StepSolver::NormalEquations),
                ("svd", StepSolver::Svd),
            ] {
                let settings = settings.clone().with_solver(solver);
                group.bench_function(format!("{mode}/{solver_name}"), |b| {
                    b.iter(|| black_box(track(&arm, &task, &PAPER_ARM_Q_START, &settings).unwrap()))
                });
            }
        }
        if dt == 1e-3 {
            // The exact tracker (ranges enforced, closest point when out of
            // reach) on the same task: the search's general evaluator per
            // sample.
            let settings = ClosestSettings::reference();
            group.bench_function("closest/paper_arm", |b| {
                b.iter(|| {
                    black_box(
                        track_closest(&arm, path.points(), &PAPER_ARM_Q_START, &settings).unwrap(),
                    )
                })
            });
        }
        group.finish();
    }
}

criterion_group!(benches, kinematics, steps, tracking);
criterion_main!(benches);

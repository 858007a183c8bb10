#![allow(clippy::unwrap_used, missing_docs)]
use modik_mapping::*;
use modik_path::{Path, Sampling};

fn task(dt: f64) -> Task {
    Task::from_path(&Path::from_curve(&paper_arm_task_curve(), &Sampling::Step { dt }).unwrap())
}

#[test]
fn probe() {
    let arm = paper_arm();
    let t = task(0.001);
    println!("n = {}", t.len());
    for solver in [StepSolver::Svd, StepSolver::NormalEquations] {
        let tr = track(&arm, &t, &PAPER_ARM_Q_START, &MappingConfig::reference().with_solver(solver)).unwrap();
        println!("{solver:?} newton q1 {:?} it {}", tr.joints(1), tr.steps()[1].iterations);
        println!("{solver:?} newton q1047 {:?}", tr.joints(1047));
        println!("{:?}", tr.summary());
    }
    for dt in [0.01, 0.005, 0.002, 0.001, 5e-4, 2e-4, 1e-4] {
        let t = task(dt);
        let c = track(&arm, &t, &PAPER_ARM_Q_START, &MappingConfig::reference_closed_loop()).unwrap().summary();
        let o = track(&arm, &t, &PAPER_ARM_Q_START, &MappingConfig::reference_open_loop()).unwrap().summary();
        println!("dt {dt}: closed {:e} open {:e}", c.mean_error_m, o.mean_error_m);
    }
}

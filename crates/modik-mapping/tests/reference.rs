//! Conformance with SPEC §6's reference methods, as the peer benchmarks ran
//! them: the arm, its task path at dt = 0.001 (1048 samples), `q_start`.

#![allow(clippy::unwrap_used)]

use modik_mapping::nalgebra::Point3;
use modik_mapping::{
    MappingSettings, PAPER_ARM_Q_START, StepSolver, Task, Trajectory, paper_arm,
    paper_arm_task_curve, track,
};
use modik_path::{Curve, LogLogFit, Path, Sampling};
use modik_testkit::tol;

#[allow(
    dead_code,
    reason = "CLOSED_LOOP_MEAN_FINE_M is checked by `cargo xtask reproduce arm_convergence` only"
)]
mod peer;

fn task(dt: f64) -> Task {
    Task::from_path(&Path::from_curve(&paper_arm_task_curve(), &Sampling::Step { dt }).unwrap())
}

fn run(settings: &MappingSettings, dt: f64) -> Trajectory {
    track(&paper_arm(), &task(dt), &PAPER_ARM_Q_START, settings).unwrap()
}

fn max_gap(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn relative(value: f64, reference: f64) -> f64 {
    (value - reference).abs() / reference
}

#[test]
fn task_has_the_stated_sample_count_and_start() {
    let task = task(1e-3);
    assert_eq!(task.len(), 1048);
    let curve = paper_arm_task_curve();
    let start = paper_arm().forward_kinematics(&PAPER_ARM_Q_START);
    let p0: Point3<f64> = curve.point(curve.domain().t0);
    assert!((start.translation.vector - p0.coords).norm() <= tol::COMPOSE);
}

#[test]
fn min_norm_newton_reaches_the_peer_joints_after_sample_1_in_two_steps() {
    for solver in [StepSolver::Svd, StepSolver::NormalEquations] {
        let trajectory = run(&MappingSettings::reference().with_solver(solver), 1e-3);
        assert_eq!(trajectory.steps()[1].iterations, 2, "{solver:?}");
        let gap = max_gap(trajectory.joints(1), &peer::NEWTON_Q_SAMPLE_1);
        assert!(gap <= tol::PEER_JOINTS_FIRST_SAMPLE, "{solver:?}: {gap:e}");
    }
}

#[test]
fn min_norm_newton_reaches_the_peer_joints_at_sample_1047() {
    for solver in [StepSolver::Svd, StepSolver::NormalEquations] {
        let trajectory = run(&MappingSettings::reference().with_solver(solver), 1e-3);
        let gap = max_gap(trajectory.joints(1047), &peer::NEWTON_Q_SAMPLE_1047);
        assert!(gap <= tol::PEER_JOINTS_LAST_SAMPLE, "{solver:?}: {gap:e}");
        let summary = trajectory.summary();
        assert!(summary.error.max_m < MappingSettings::reference().newton.position_tol_m);
        assert_eq!(summary.first_flagged_sample, None);
    }
}

#[test]
fn closed_loop_mean_error_matches_the_peer() {
    let mean = run(&MappingSettings::reference_closed_loop(), 1e-3)
        .summary()
        .error
        .mean_m;
    assert!(
        relative(mean, peer::CLOSED_LOOP_MEAN_M) <= tol::PEER_MEAN_ERROR_RELATIVE,
        "closed loop mean {mean:e} m"
    );
}

#[test]
fn open_loop_mean_error_matches_the_peer() {
    let mean = run(&MappingSettings::reference_open_loop(), 1e-3)
        .summary()
        .error
        .mean_m;
    assert!(
        relative(mean, peer::OPEN_LOOP_MEAN_M) <= tol::PEER_MEAN_ERROR_RELATIVE,
        "open loop mean {mean:e} m"
    );
}

fn fitted_order(settings: &MappingSettings) -> f64 {
    let steps = [0.01, 0.005, 0.002, 0.001, 5e-4];
    let means: Vec<f64> = steps
        .iter()
        .map(|&dt| run(settings, dt).summary().error.mean_m)
        .collect();
    LogLogFit::fit(&steps, &means).unwrap().slope
}

#[test]
fn open_loop_error_is_first_order_in_dt() {
    let order = fitted_order(&MappingSettings::reference_open_loop());
    assert!(
        (order - 1.0).abs() <= tol::CONVERGENCE_ORDER,
        "order {order}"
    );
}

#[test]
fn closed_loop_error_is_second_order_in_dt() {
    let order = fitted_order(&MappingSettings::reference_closed_loop());
    assert!(
        (order - 2.0).abs() <= tol::CONVERGENCE_ORDER,
        "order {order}"
    );
}

#[test]
fn normal_equations_track_the_reference_path_like_the_svd() {
    for settings in [
        MappingSettings::reference_closed_loop(),
        MappingSettings::reference_open_loop(),
    ] {
        let svd = run(&settings, 1e-3);
        let fast = run(
            &settings.clone().with_solver(StepSolver::NormalEquations),
            1e-3,
        );
        let gap = (0..svd.len())
            .map(|k| max_gap(svd.joints(k), fast.joints(k)))
            .fold(0.0, f64::max);
        assert!(gap <= tol::STEP_AGREEMENT, "{:?}: {gap:e}", settings.mode);
        assert!(fast.steps().iter().all(|s| s.sigma_min.is_none()));
        assert!(svd.steps()[1..].iter().all(|s| s.sigma_min.is_some()));
    }
}

//! Behaviour of the tracking pipeline: modes, angle-sum rows, secondary
//! objectives, redundant chains.

#![allow(clippy::unwrap_used)]

use modik_mapping::nalgebra::{Point3, Vector3};
use modik_mapping::{
    MappingSettings, PAPER_ARM_Q_START, PAPER_ARM_Y_JOINTS, PAPER_ARM_Z_JOINTS, RankCutoff,
    SecondaryObjective, Task, TrackingMode, Trajectory, null_space, paper_arm,
    paper_arm_task_curve, track,
};
use modik_path::{Path, Sampling};
use modik_testkit::tol;

mod common;
use common::snake;

fn arm_task(dt: f64) -> Task {
    Task::from_path(&Path::from_curve(&paper_arm_task_curve(), &Sampling::Step { dt }).unwrap())
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn last(trajectory: &Trajectory) -> &[f64] {
    trajectory.joints(trajectory.len() - 1)
}

#[test]
fn increments_accumulate_into_the_path() {
    let path = Path::from_curve(&paper_arm_task_curve(), &Sampling::Step { dt: 0.01 }).unwrap();
    let points = path.points();
    let increments: Vec<Vector3<f64>> = points.windows(2).map(|w| w[1] - w[0]).collect();
    let task = Task::from_increments(points[0], &increments).unwrap();
    assert_eq!(task.len(), points.len());
    for (target, p) in task.targets().iter().zip(points) {
        assert!((target.position_m - p).norm() <= tol::REPLAY);
    }
}

#[test]
fn open_loop_starts_without_a_step_and_closed_loop_corrects_the_start() {
    let task = arm_task(0.01);
    let open = track(
        &paper_arm(),
        &task,
        &PAPER_ARM_Q_START,
        &MappingSettings::reference_open_loop(),
    )
    .unwrap();
    assert_eq!(open.steps()[0].iterations, 0);
    assert_eq!(open.joints(0), &PAPER_ARM_Q_START);
    assert!(open.steps()[1..].iter().all(|s| s.iterations == 1));
    let closed = track(
        &paper_arm(),
        &task,
        &PAPER_ARM_Q_START,
        &MappingSettings::reference_closed_loop(),
    )
    .unwrap();
    assert!(closed.steps().iter().all(|s| s.iterations == 1));
    assert_eq!(closed.len(), task.len());
    for (k, step) in closed.steps().iter().enumerate() {
        let reached = paper_arm()
            .forward_kinematics(closed.joints(k))
            .translation
            .vector;
        assert_eq!(closed.achieved_m()[k].coords, reached);
        assert_eq!(step.sample, k);
    }
}

#[test]
fn newton_with_angle_sum_rows_meets_positions_and_sums() {
    // Hold A = q2 + q3 + q5 and B = q1 + q4 + q6 at their start values: five
    // constraints on six joints.
    let task = arm_task(0.01);
    let steps = vec![0.0; task.len() - 1];
    let sum = |joints: &[usize]| joints.iter().map(|&i| PAPER_ARM_Q_START[i]).sum::<f64>();
    let task = task
        .with_angle_sum_increments(&PAPER_ARM_Z_JOINTS, sum(&PAPER_ARM_Z_JOINTS), &steps)
        .unwrap()
        .with_angle_sum_increments(&PAPER_ARM_Y_JOINTS, sum(&PAPER_ARM_Y_JOINTS), &steps)
        .unwrap();
    let settings = MappingSettings::reference();
    let trajectory = track(&paper_arm(), &task, &PAPER_ARM_Q_START, &settings).unwrap();
    let summary = trajectory.summary();
    assert!(summary.error.max_m < settings.newton.position_tol_m);
    assert!(
        trajectory
            .steps()
            .iter()
            .all(|s| s.angle_sum_error_rad < settings.newton.angle_tol_rad)
    );
    assert!(
        trajectory.steps()[1..]
            .iter()
            .all(|s| s.rows == 5 && s.rank == Some(5))
    );
    for q in trajectory.joint_rows() {
        let a = q[1] + q[2] + q[4];
        assert!((a - sum(&PAPER_ARM_Z_JOINTS)).abs() < settings.newton.angle_tol_rad);
    }
}

#[test]
fn posture_objective_keeps_the_tracking_and_stays_nearer_the_posture() {
    let task = arm_task(0.002);
    let plain = MappingSettings::reference_closed_loop();
    let with_posture = plain.clone().with_secondary(SecondaryObjective::Posture {
        reference: PAPER_ARM_Q_START.to_vec(),
        gain: 0.05,
    });
    let a = track(&paper_arm(), &task, &PAPER_ARM_Q_START, &plain).unwrap();
    let b = track(&paper_arm(), &task, &PAPER_ARM_Q_START, &with_posture).unwrap();
    let (ea, eb) = (a.summary().error.mean_m, b.summary().error.mean_m);
    assert!(
        eb <= 2.0 * ea,
        "posture raised the mean error from {ea:e} to {eb:e}"
    );
    let (da, db) = (
        distance(last(&a), &PAPER_ARM_Q_START),
        distance(last(&b), &PAPER_ARM_Q_START),
    );
    assert!(db < da, "distance to the posture: {db} with, {da} without");
}

#[test]
fn redundant_chain_tracks_a_line_with_a_27_dimensional_null_space() {
    let chain = snake(30);
    let q0: Vec<f64> = (0..30).map(|i| 0.1 * ((i % 7) as f64 - 3.0)).collect();
    let jc = chain.jacobian(&q0).rows(3, 3).into_owned();
    assert_eq!(
        null_space(&jc, RankCutoff::MachinePrecision)
            .unwrap()
            .basis
            .ncols(),
        27
    );
    let start = chain.forward_kinematics(&q0).translation.vector;
    let points: Vec<Point3<f64>> = (0..50)
        .map(|k| Point3::from(start + Vector3::new(-1.0, 1.0, 0.5) * (k as f64 * 1e-3)))
        .collect();
    let settings = MappingSettings::reference();
    let trajectory = track(&chain, &Task::from_points(&points).unwrap(), &q0, &settings).unwrap();
    assert!(trajectory.summary().error.max_m < settings.newton.position_tol_m);
    assert_eq!(trajectory.dof(), 30);
}

#[test]
fn modes_rank_as_newton_closed_open() {
    let task = arm_task(0.005);
    let mean = |mode| {
        let settings = MappingSettings::reference_closed_loop().with_mode(mode);
        track(&paper_arm(), &task, &PAPER_ARM_Q_START, &settings)
            .unwrap()
            .summary()
            .error
            .mean_m
    };
    let (newton, closed, open) = (
        mean(TrackingMode::Newton),
        mean(TrackingMode::ClosedLoop),
        mean(TrackingMode::OpenLoop),
    );
    assert!(
        newton < closed && closed < open,
        "{newton:e} {closed:e} {open:e}"
    );
}

#[test]
fn default_step_diagnostics_are_the_singular_values_of_the_step_s_jacobian() {
    // One step per sample: step k is taken at q_{k−1}, so its singular
    // values are those of J_c(q_{k−1}) (nalgebra's SVD as the reference).
    let arm = paper_arm();
    let path = Path::from_curve(&paper_arm_task_curve(), &Sampling::Step { dt: 0.01 }).unwrap();
    let trajectory = track(
        &arm,
        &Task::from_path(&path),
        &PAPER_ARM_Q_START,
        &MappingSettings::reference_closed_loop(),
    )
    .unwrap();
    for k in 1..trajectory.len() {
        let position = arm
            .jacobian(trajectory.joints(k - 1))
            .fixed_rows::<3>(3)
            .into_owned();
        let sigma = position.svd(false, false).singular_values;
        let step = &trajectory.steps()[k];
        let (max, min) = (step.sigma_max.unwrap(), step.sigma_min.unwrap());
        // The Gram path's accuracy, better than 1e-7 relative.
        assert!(
            (max - sigma.max()).abs() <= 1e-7 * sigma.max(),
            "sample {k}"
        );
        assert!(
            (min - sigma.min()).abs() <= 1e-7 * sigma.min(),
            "sample {k}"
        );
        assert_eq!(step.rank, Some(3));
    }
}

/// A random arm of 3 to 6 joints (revolute or prismatic, random axes and
/// offsets, every joint with a range), a smooth joint trajectory strictly
/// inside the ranges from a uniformly random start, and the path its tool
/// draws (40 points).
fn drawn_path(rng: &mut modik_testkit::SeededRng) -> (modik_mapping::Chain, Task, Vec<f64>) {
    use modik_geometry::{Joint, JointKind, JointLimits};
    let n = 3 + (rng.uniform().abs() * 4.0) as usize % 4;
    let joints: Vec<Joint> = (0..n)
        .map(|j| {
            let revolute = rng.uniform() < 0.5;
            let (kind, half) = if revolute {
                (JointKind::Revolute, 0.5 + 2.0 * rng.uniform().abs())
            } else {
                (JointKind::Prismatic, 0.1 + 0.4 * rng.uniform().abs())
            };
            let centre = if revolute { rng.uniform() } else { 0.0 };
            Joint {
                name: format!("j{j}"),
                kind,
                axis: modik_mapping::nalgebra::Unit::new_normalize(
                    rng.vector(1.0) + Vector3::new(0.0, 0.0, 0.1),
                ),
                parent_from_joint: modik_geometry::Pose::from_parts(
                    rng.vector(0.3).into(),
                    modik_mapping::nalgebra::UnitQuaternion::from_scaled_axis(rng.vector(1.5)),
                ),
                limits: Some(JointLimits {
                    lower: centre - half,
                    upper: centre + half,
                }),
            }
        })
        .collect();
    let tool = modik_geometry::Pose::from_parts(
        rng.vector(0.2).into(),
        modik_mapping::nalgebra::UnitQuaternion::identity(),
    );
    let chain = modik_mapping::Chain::new(joints, tool).unwrap();
    // Start uniform in the inner 90 % of each range; each joint moves
    // smoothly (a half cosine) by up to a quarter of its range, kept 5 %
    // inside it.
    let (start, amplitude): (Vec<f64>, Vec<f64>) = chain
        .joints()
        .iter()
        .map(|joint| {
            let l = joint.limits.unwrap();
            let (lower, upper) = (l.lower + 0.05 * l.span(), l.upper - 0.05 * l.span());
            let q0 = lower + 0.5 * (rng.uniform() + 1.0) * (upper - lower);
            let room = (q0 - lower).min(upper - q0);
            (q0, room.min(0.25 * l.span()) * rng.uniform())
        })
        .unzip();
    let points: Vec<Point3<f64>> = (0..40)
        .map(|k| {
            let s = 0.5 * (1.0 - (std::f64::consts::PI * k as f64 / 39.0).cos());
            let q: Vec<f64> = start
                .iter()
                .zip(&amplitude)
                .map(|(q0, a)| q0 + a * s)
                .collect();
            Point3::from(chain.forward_kinematics(&q).translation.vector)
        })
        .collect();
    let task = Task::from_path(&Path::new(points).unwrap());
    (chain, task, start)
}

/// A free start (SPEC §6.1) on paths an arm's own tool draws from a
/// random start: the run from the middle stands where it follows, a
/// reported run that follows starts on the first target, and on all 64
/// fixed random arms (Newton, limits enforced) the free start follows the
/// path, where the middle start alone follows 45. Over 1000 such arms
/// (the same generator, `cases` raised) the free start follows 994 and the
/// middle 573; in the 6 others every start tried ends with Newton's step
/// rank-deficient at joints held at their range ends (SPEC §6.1).
#[test]
fn a_free_start_follows_a_path_its_arm_draws_where_a_start_tried_does() {
    use modik_mapping::{LimitPolicy, follows, track_free};
    let settings = MappingSettings::reference().with_limits(LimitPolicy::Enforce);
    // Far above Newton's 1e-9 m, far below any miss.
    let tolerance_m = 1e-6;
    let mut rng = modik_testkit::SeededRng::new(7);
    let (mut from_middle, mut free) = (0, 0);
    let cases = 64;
    for case in 0..cases {
        let (chain, task, _) = drawn_path(&mut rng);
        let middle: Vec<f64> = chain
            .joints()
            .iter()
            .map(|j| j.limits.map_or(0.0, |l| l.lower + 0.5 * l.span()))
            .collect();
        let middle_run = track(&chain, &task, &middle, &settings).ok();
        let middle_follows = middle_run
            .as_ref()
            .is_some_and(|t| follows(t, &task, tolerance_m));
        let run = track_free(&chain, &task, &settings, tolerance_m);
        let Ok(run) = run else {
            assert!(
                !middle_follows,
                "case {case}: the middle follows, the free start failed"
            );
            continue;
        };
        assert_eq!(run.follows, follows(&run.trajectory, &task, tolerance_m));
        if middle_follows {
            assert_eq!(run.runs, 1, "case {case}");
            assert_eq!(Some(&run.trajectory), middle_run.as_ref(), "case {case}");
        }
        from_middle += usize::from(middle_follows);
        free += usize::from(run.follows);
        let reached = chain
            .forward_kinematics(run.trajectory.joints(0))
            .translation
            .vector;
        assert!(
            (reached - task.targets()[0].position_m.coords).norm() <= tolerance_m || !run.follows,
            "case {case}"
        );
    }
    println!(
        "of {cases} drawn paths: the middle start follows {from_middle}, the free start {free}"
    );
    assert!(free >= from_middle);
}

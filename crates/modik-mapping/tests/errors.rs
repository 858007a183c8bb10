//! Every error variant and every flagged step: the variant, its numbers, and
//! a message that names them.

#![allow(clippy::unwrap_used)]

use modik_mapping::nalgebra::{DMatrix, DVector, Point3, Vector3};
use modik_mapping::{
    AngleSum, Chain, Damping, Error, LimitPolicy, MappingSettings, NewtonSettings,
    PAPER_ARM_Q_START, RankCutoff, SecondaryObjective, StepSettings, StepSolver, Target, Task,
    TrackingMode, chain_from_json, chain_from_toml, load_chain, null_space, paper_arm, solve,
    solve_linearised, track,
};
use modik_path::{Path, Sampling};

fn arm_task(points: &[Point3<f64>]) -> Task {
    Task::from_points(points).unwrap()
}

fn start_position() -> Point3<f64> {
    Point3::from(
        paper_arm()
            .forward_kinematics(&PAPER_ARM_Q_START)
            .translation
            .vector,
    )
}

/// Two prismatic joints along x: the position Jacobian has rank 1.
fn parallel_slides() -> Chain {
    chain_from_toml(
        r#"
        [[elements]]
        type = "prismatic"
        name = "a"
        axis = [1.0, 0.0, 0.0]

        [[elements]]
        type = "prismatic"
        name = "b"
        axis = [1.0, 0.0, 0.0]
        "#,
    )
    .unwrap()
}

/// Unwraps a [`Error::SampleFailed`] into its sample, cause and completed
/// length, checking that the cause is in the message once and not also a
/// separate source (docs/bad-input.md, a cause printed twice).
fn sample_failure(error: Error) -> (usize, Error, usize) {
    assert!(std::error::Error::source(&error).is_none(), "{error:?}");
    match error {
        Error::SampleFailed {
            sample,
            error,
            completed,
        } => {
            let completed = completed.expect("track keeps the completed samples");
            (sample, *error, completed.len())
        }
        other => panic!("expected SampleFailed, got {other:?}"),
    }
}

#[test]
fn missing_file_is_an_io_error_naming_the_path() {
    let e = load_chain(std::path::Path::new("/nonexistent/arm.toml")).unwrap_err();
    assert!(matches!(e, Error::Io { .. }));
    assert!(e.to_string().contains("/nonexistent/arm.toml"), "{e}");
}

#[test]
fn unknown_extension_is_an_error_naming_the_path() {
    let e = load_chain(std::path::Path::new("arms/paper-arm.yaml")).unwrap_err();
    assert_eq!(
        e,
        Error::UnknownFormat {
            path: "arms/paper-arm.yaml".into()
        }
    );
    assert!(e.to_string().contains("paper-arm.yaml"), "{e}");
}

#[test]
fn malformed_toml_is_a_parse_error_with_the_parsers_message() {
    let e = chain_from_toml(
        "[[elements]]\ntype = \"revolute\"\nname = \"q1\"\naxis = [0.0, 0.0, 0.0]\n",
    )
    .unwrap_err();
    assert!(matches!(e, Error::Parse { format: "toml", .. }));
    assert!(
        e.to_string()
            .contains("chain element 0: axis [0.0, 0.0, 0.0] has zero length"),
        "{e}"
    );
}

#[test]
fn malformed_json_is_a_parse_error_with_the_line() {
    let e = chain_from_json("{\"elements\": [\n{\"type\": \"spherical\"}]}").unwrap_err();
    assert!(matches!(e, Error::Parse { format: "json", .. }));
    assert!(e.to_string().contains("line 2"), "{e}");
}

#[test]
fn wrong_joint_count_is_a_dof_mismatch() {
    let e = track(
        &paper_arm(),
        &arm_task(&[start_position()]),
        &[0.0; 5],
        &MappingSettings::reference(),
    )
    .unwrap_err();
    assert_eq!(
        e,
        Error::DofMismatch {
            expected: 6,
            found: 5
        }
    );
    assert!(e.to_string().contains("5 values") && e.to_string().contains("6 joints"));
}

#[test]
fn non_finite_start_is_an_error_naming_the_joint() {
    let mut q = PAPER_ARM_Q_START;
    q[2] = f64::NAN;
    let e = solve(
        &paper_arm(),
        &Target::position(start_position()),
        &q,
        &MappingSettings::reference(),
    )
    .unwrap_err();
    assert!(matches!(e, Error::NonFiniteJoint { joint: 2, value } if value.is_nan()));
    assert!(e.to_string().contains("joint 2"), "{e}");
}

/// Found by the fuzzer (`track`, docs/fuzzing.md): a slide started at
/// 5.1e258 m, and `track_closest` returned `Ok` with an error of +inf.
#[test]
fn start_values_beyond_their_joints_bound_are_errors_naming_the_joint() {
    let slides = parallel_slides();
    let e = modik_mapping::track_closest(
        &slides,
        &[Point3::origin()],
        &[0.0, 5.14854793056385e258],
        &modik_mapping::ClosestSettings::reference(),
    )
    .unwrap_err();
    assert!(
        matches!(e, Error::JointTooLarge { joint: 1, value, unit: "m", .. } if value == 5.14854793056385e258),
        "{e:?}"
    );
    assert!(e.to_string().contains("joint 1"), "{e}");
    let task = arm_task(&[Point3::origin()]);
    let e = track(&slides, &task, &[-2e6, 0.0], &MappingSettings::reference()).unwrap_err();
    assert!(matches!(e, Error::JointTooLarge { joint: 0, .. }), "{e:?}");
    let mut q = PAPER_ARM_Q_START;
    q[3] = 1e4;
    let e = solve(
        &paper_arm(),
        &Target::position(start_position()),
        &q,
        &MappingSettings::reference(),
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            Error::JointTooLarge {
                joint: 3,
                unit: "rad",
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn targets_beyond_a_million_metres_are_errors_naming_the_sample() {
    let e = Task::from_points(&[Point3::origin(), Point3::new(0.0, 0.0, -1e300)]).unwrap_err();
    assert!(
        matches!(e, Error::TargetTooLarge { sample: 1, value } if value == -1e300),
        "{e:?}"
    );
    assert!(e.to_string().contains("target 1"), "{e}");
    let e = modik_mapping::track_closest(
        &parallel_slides(),
        &[Point3::origin(), Point3::new(2e6, 0.0, 0.0)],
        &[0.0, 0.0],
        &modik_mapping::ClosestSettings::reference(),
    )
    .unwrap_err();
    assert!(
        matches!(e, Error::TargetTooLarge { sample: 1, .. }),
        "{e:?}"
    );
}

/// Found by the fuzzer (`track`, docs/fuzzing.md): a hinge about x whose
/// tool is 7.3e-304 m off its axis has one singular value, tiny but the
/// largest (so in the rank); its step overflowed and `track` returned `Ok`
/// with a joint at ±inf or NaN. The step is now an error naming the joint.
#[test]
fn a_step_that_overflows_is_an_error_naming_the_joint() {
    let chain = chain_from_toml(
        r#"
        [[elements]]
        type = "revolute"
        name = "q1"
        axis = [1.0, 0.0, 0.0]

        [[elements]]
        type = "fixed"
        translation_m = [0.125, 7.291122019556398e-304, 0.0]
        "#,
    )
    .unwrap();
    let task = arm_task(&[Point3::new(0.0, 0.125, 0.0), Point3::origin()]);
    for mode in [
        TrackingMode::OpenLoop,
        TrackingMode::ClosedLoop,
        TrackingMode::Newton,
    ] {
        let settings = MappingSettings::reference().with_mode(mode);
        let e = track(&chain, &task, &[0.0], &settings).unwrap_err();
        let (sample, cause, _) = sample_failure(e);
        assert!(
            matches!(cause, Error::NonFiniteStep { joint: 0, .. }),
            "{mode:?}: sample {sample}: {cause:?}"
        );
        assert!(cause.to_string().contains("joint 0"), "{cause}");
    }
}

#[test]
fn non_finite_matrix_entry_is_an_error_naming_the_entry() {
    let mut a = DMatrix::from_element(3, 6, 0.5);
    a[(1, 2)] = f64::INFINITY;
    let e = null_space(&a, RankCutoff::MachinePrecision).unwrap_err();
    assert_eq!(
        e,
        Error::NonFiniteInput {
            what: "jacobian",
            index: 7,
            value: f64::INFINITY
        }
    );
    assert!(e.to_string().contains("entry 7"), "{e}");
}

#[test]
fn empty_task_is_an_error() {
    let e = Task::new(Vec::new()).unwrap_err();
    assert_eq!(e, Error::EmptyTask);
    assert!(e.to_string().contains("got 0"));
}

#[test]
fn non_finite_target_is_an_error_naming_the_sample() {
    let e = Task::from_points(&[Point3::origin(), Point3::new(0.0, f64::NAN, 0.0)]).unwrap_err();
    assert!(matches!(
        e,
        Error::NonFiniteTarget {
            sample: 1,
            what: "position",
            ..
        }
    ));
    assert!(e.to_string().contains("target 1"), "{e}");
}

#[test]
fn angle_sum_joint_out_of_range_is_an_error_naming_the_joint() {
    let target = Target {
        position_m: start_position(),
        angle_sums: vec![AngleSum {
            joints: vec![1, 9],
            value_rad: 0.0,
        }],
    };
    let e = solve(
        &paper_arm(),
        &target,
        &PAPER_ARM_Q_START,
        &MappingSettings::reference(),
    )
    .unwrap_err();
    assert_eq!(
        e,
        Error::AngleSumJointOutOfRange {
            sample: 0,
            joint: 9,
            dof: 6
        }
    );
    assert!(e.to_string().contains("joint 9"), "{e}");
}

#[test]
fn changing_angle_sum_joints_is_an_error_naming_the_sample() {
    let sum = |joints: Vec<usize>| Target {
        position_m: Point3::origin(),
        angle_sums: vec![AngleSum {
            joints,
            value_rad: 0.0,
        }],
    };
    let e = Task::new(vec![sum(vec![0]), sum(vec![0]), sum(vec![1])]).unwrap_err();
    assert_eq!(e, Error::AngleSumStructureChanged { sample: 2 });
    assert!(e.to_string().contains("target 2"), "{e}");
}

#[test]
fn wrong_increment_count_is_an_error_naming_both_counts() {
    let task = Task::from_increments(Point3::origin(), &[Vector3::x(), Vector3::y()]).unwrap();
    let e = task
        .with_angle_sum_increments(&[0, 1], 0.0, &[0.1])
        .unwrap_err();
    assert!(matches!(
        e,
        Error::IncrementCountMismatch {
            expected: 2,
            found: 1,
            ..
        }
    ));
    assert!(e.to_string().contains("expected 2") && e.to_string().contains("got 1"));
}

#[test]
fn bad_numbers_are_invalid_setting_errors_naming_it() {
    let negative = MappingSettings::reference().with_step(StepSettings::damped(-1.0));
    let zero_tol = MappingSettings::reference().with_newton(NewtonSettings {
        position_tol_m: 0.0,
        ..NewtonSettings::reference()
    });
    let no_iterations = MappingSettings::reference().with_newton(NewtonSettings {
        max_iterations: 0,
        ..NewtonSettings::reference()
    });
    for (settings, what) in [
        (negative, "damping.lambda_m"),
        (zero_tol, "newton.position_tol_m"),
        (no_iterations, "newton.max_iterations"),
    ] {
        let e = settings.validate().unwrap_err();
        assert!(matches!(e, Error::InvalidSetting { what: w, .. } if w == what));
        assert!(e.to_string().contains(what), "{e}");
    }
}

#[test]
fn normal_equations_refuse_what_only_the_svd_provides() {
    let fast = MappingSettings::reference().with_solver(StepSolver::NormalEquations);
    let with_posture = fast.clone().with_secondary(SecondaryObjective::Posture {
        reference: vec![0.0; 6],
        gain: 0.1,
    });
    let e = with_posture.validate().unwrap_err();
    assert!(matches!(e, Error::SolverUnsupported { .. }));
    assert!(e.to_string().contains("secondary objective"), "{e}");
    let adaptive = fast.clone().with_step(StepSettings {
        rank_cutoff: RankCutoff::MachinePrecision,
        damping: Damping::Adaptive {
            lambda_max_m: 1e-2,
            sigma_threshold_m: 1e-2,
        },
    });
    assert!(
        adaptive
            .validate()
            .unwrap_err()
            .to_string()
            .contains("adaptive damping")
    );
    let task = arm_task(&[start_position()])
        .with_angle_sum_increments(&[1, 2, 4], 0.0, &[])
        .unwrap();
    let (sample, cause, done) =
        sample_failure(track(&paper_arm(), &task, &PAPER_ARM_Q_START, &fast).unwrap_err());
    assert_eq!((sample, done), (0, 0));
    assert!(cause.to_string().contains("angle-sum rows"), "{cause}");
}

#[test]
fn svd_failure_is_an_error_naming_the_shape() {
    // Entries near the overflow threshold make faer's iteration fail.
    let a = DMatrix::from_fn(3, 6, |i, j| {
        if (i + j) % 2 == 0 {
            1e300
        } else {
            -7e299 + i as f64 * 1e299
        }
    });
    let e = solve_linearised(
        &a,
        &DVector::from_element(3, 1.0),
        None,
        &StepSettings::damped(1e-3),
    )
    .unwrap_err();
    assert_eq!(e, Error::SvdFailed { rows: 3, cols: 6 });
    assert!(e.to_string().contains("3x6"), "{e}");
}

#[test]
fn inconsistent_undamped_step_at_a_singularity_is_rank_deficient_with_singular_values() {
    let slides = parallel_slides();
    let task = Task::from_points(&[Point3::origin(), Point3::new(0.1, 0.1, 0.0)]).unwrap();
    let settings = MappingSettings::reference().with_mode(TrackingMode::ClosedLoop);
    let (sample, cause, done) =
        sample_failure(track(&slides, &task, &[0.0, 0.0], &settings).unwrap_err());
    assert_eq!((sample, done), (1, 1));
    let Error::RankDeficient {
        rank,
        rows,
        ref singular_values,
        residual,
    } = cause
    else {
        panic!("expected RankDeficient, got {cause:?}");
    };
    assert_eq!((rank, rows), (1, 3));
    assert!((singular_values[0] - 2f64.sqrt()).abs() < 1e-15 && singular_values[1] == 0.0);
    assert!((residual - 0.1).abs() < 1e-15);
    let message = cause.to_string();
    assert!(
        message.contains("rank 1") && message.contains("1.414"),
        "{message}"
    );
}

#[test]
fn consistent_undamped_step_at_a_singularity_is_solved_and_flagged() {
    let slides = parallel_slides();
    let task = Task::from_points(&[Point3::origin(), Point3::new(0.2, 0.0, 0.0)]).unwrap();
    let settings = MappingSettings::reference().with_mode(TrackingMode::ClosedLoop);
    let trajectory = track(&slides, &task, &[0.0, 0.0], &settings).unwrap();
    let q = trajectory.joints(1);
    assert!(
        (q[0] - 0.1).abs() < 1e-15 && (q[1] - 0.1).abs() < 1e-15,
        "{q:?}"
    );
    let step = trajectory.steps()[1];
    assert!(step.rank_deficient && step.rank == Some(1) && step.sigma_min == Some(0.0));
    assert_eq!(trajectory.summary().first_flagged_sample, Some(0));
}

#[test]
fn damped_step_at_a_singularity_is_flagged_with_its_singular_values() {
    let slides = parallel_slides();
    let task = Task::from_points(&[Point3::origin(), Point3::new(0.1, 0.1, 0.0)]).unwrap();
    let settings = MappingSettings::reference_closed_loop();
    let trajectory = track(&slides, &task, &[0.0, 0.0], &settings).unwrap();
    let step = trajectory.steps()[1];
    assert!(step.is_flagged() && step.rank_deficient);
    assert_eq!(step.condition_number, Some(f64::INFINITY));
    assert!((step.position_error_m - 0.1).abs() < 1e-6);
    assert_eq!(trajectory.summary().rank_deficient_samples, 2);
}

#[test]
fn target_outside_the_reach_sphere_is_unreachable() {
    let far = Point3::new(2.0, 0.0, 0.0);
    let e = solve(
        &paper_arm(),
        &Target::position(far),
        &PAPER_ARM_Q_START,
        &MappingSettings::reference(),
    )
    .unwrap_err();
    assert!(
        matches!(e, Error::Unreachable { distance_m, reach_m } if distance_m == 2.0 && (reach_m - 1.3).abs() < 1e-15)
    );
    assert!(
        e.to_string().contains("2.000000 m") && e.to_string().contains("1.300000 m"),
        "{e}"
    );
    let task = arm_task(&[
        start_position(),
        start_position() + Vector3::x() * 0.001,
        far,
    ]);
    let failure = track(
        &paper_arm(),
        &task,
        &PAPER_ARM_Q_START,
        &MappingSettings::reference(),
    )
    .unwrap_err();
    assert!(
        failure
            .to_string()
            .starts_with("sample 2: target is 2.000000 m"),
        "{failure}"
    );
    let (sample, cause, done) = sample_failure(failure);
    assert_eq!((sample, done), (2, 2));
    assert!(matches!(cause, Error::Unreachable { .. }));
}

#[test]
fn target_inside_the_sphere_but_beyond_the_arm_does_not_converge_and_keeps_the_best_iterate() {
    // Only l2..l6 can point along y, so no tool position has y > 1.0 m; the
    // target is inside the 1.3 m reach sphere all the same.
    let target = Target::position(Point3::new(0.0, 1.2, 0.0));
    let initial_m = (start_position() - target.position_m).norm();
    let settings = MappingSettings::reference().with_step(StepSettings::damped(1e-2));
    let e = solve(&paper_arm(), &target, &PAPER_ARM_Q_START, &settings).unwrap_err();
    let Error::NotConverged {
        iterations,
        best_residual_m,
        ref best_q,
        ..
    } = e
    else {
        panic!("expected NotConverged, got {e:?}");
    };
    assert_eq!(iterations, 50);
    let reached = paper_arm().forward_kinematics(best_q).translation.vector;
    assert_eq!((reached - target.position_m.coords).norm(), best_residual_m);
    assert!(
        best_residual_m >= 0.2 - 1e-12 && best_residual_m < initial_m,
        "{best_residual_m}"
    );
    assert!(e.to_string().contains("50 iterations"), "{e}");
}

#[test]
fn joint_limit_violation_is_flagged_or_rejected() {
    let text = toml::to_string(&paper_arm()).unwrap().replacen(
        "name = \"q3\"",
        "name = \"q3\"\nlimits_rad = [-1.0, 1.405]",
        1,
    );
    let arm = chain_from_toml(&text).unwrap();
    let points = Path::from_curve(
        &modik_mapping::paper_arm_task_curve(),
        &Sampling::Step { dt: 1e-3 },
    )
    .unwrap()
    .points()
    .to_vec();
    let task = arm_task(&points[..50]);
    let flagged = track(
        &arm,
        &task,
        &PAPER_ARM_Q_START,
        &MappingSettings::reference(),
    )
    .unwrap();
    let summary = flagged.summary();
    let first = summary.first_flagged_sample.unwrap();
    assert!(first > 0 && summary.limit_violation_samples > 0);
    assert!(flagged.joints(first)[2] > 1.405 && flagged.joints(first - 1)[2] <= 1.405);
    assert_eq!(flagged.steps()[first].limit_violations, 1);
    assert!(
        (flagged.steps()[first].max_limit_violation - (flagged.joints(first)[2] - 1.405)).abs()
            < 1e-15
    );
    let reject = MappingSettings::reference().with_limits(LimitPolicy::Reject);
    let (sample, cause, done) =
        sample_failure(track(&arm, &task, &PAPER_ARM_Q_START, &reject).unwrap_err());
    assert_eq!((sample, done), (first, first));
    assert!(matches!(cause, Error::JointLimit { joint: 2, upper, .. } if upper == 1.405));
    assert!(cause.to_string().contains("joint 2 ('q3')"), "{cause}");

    // docs/bad-input.md, an arm's joint limits in `track`: enforced, q3 is held at its upper limit from the
    // first sample that crossed it, and the other joints still reach the
    // targets (the arm is redundant for a position).
    let enforce = MappingSettings::reference().with_limits(LimitPolicy::Enforce);
    let held = track(&arm, &task, &PAPER_ARM_Q_START, &enforce).unwrap();
    let summary = held.summary();
    assert_eq!(summary.limit_violation_samples, 0);
    assert_eq!(summary.first_flagged_sample, Some(first));
    assert!(summary.held_samples > 0);
    assert_eq!(held.steps()[first].joints_held, 1);
    for k in 0..held.len() {
        assert!(
            held.joints(k)[2] <= 1.405,
            "sample {k}: {:?}",
            held.joints(k)
        );
    }
    // Newton's tolerance, at every sample.
    assert!(summary.error.max_m < 1e-9, "{}", summary.error.max_m);
}

/// docs/bad-input.md, a sample that fails in `track`: a slide limited to [0, 0.5] m along a path to 1 m
/// (with an unlimited y slide, so that the reach sphere does not refuse the
/// path first).
/// Enforced, the closed loop holds it at 0.5 m and reports the error of
/// every sample beyond; Newton's method stops at the first sample beyond
/// with the samples before it; reported (the old behaviour), the slide runs
/// past its limit.
#[test]
fn an_enforced_limit_holds_the_joint_and_reports_the_error() {
    let slide = chain_from_toml(
        r#"
        [[elements]]
        type = "prismatic"
        name = "x"
        axis = [1.0, 0.0, 0.0]
        limits_m = [0.0, 0.5]

        [[elements]]
        type = "prismatic"
        name = "y"
        axis = [0.0, 1.0, 0.0]
        "#,
    )
    .unwrap();
    let points: Vec<_> = (0..=10)
        .map(|k| Point3::new(0.1 * f64::from(k), 0.0, 0.0))
        .collect();
    let task = arm_task(&points);
    let closed = MappingSettings::reference_closed_loop();
    let held = track(
        &slide,
        &task,
        &[0.0, 0.0],
        &closed.clone().with_limits(LimitPolicy::Enforce),
    )
    .unwrap();
    for (k, point) in points.iter().enumerate() {
        let expected_error = (point.x - 0.5).max(0.0);
        let step = &held.steps()[k];
        assert!(held.joints(k)[0] <= 0.5, "sample {k}");
        // The damped step (λ = 1e-4 m) falls short of each 0.1 m increment by
        // λ² of it, 1e-9 m, which the next sample's feedback takes back.
        assert!(
            (step.position_error_m - expected_error).abs() < 2e-9,
            "sample {k}: {}",
            step.position_error_m
        );
        assert_eq!(
            step.joints_held,
            usize::from(point.x > 0.5 + 1e-12),
            "sample {k}"
        );
        assert_eq!(step.limit_violations, 0);
    }
    let reported = track(&slide, &task, &[0.0, 0.0], &closed).unwrap();
    assert!(reported.joints(10)[0] > 0.99, "{:?}", reported.joints(10));
    assert!(reported.summary().limit_violation_samples > 0);

    let newton = MappingSettings::reference().with_limits(LimitPolicy::Enforce);
    let (sample, cause, done) =
        sample_failure(track(&slide, &task, &[0.0, 0.0], &newton).unwrap_err());
    assert_eq!((sample, done), (6, 6), "{cause}");
    assert!(
        matches!(&cause, Error::HeldAtLimits { held, error }
            if held == &["'x'"] && matches!(**error, Error::RankDeficient { .. })),
        "{cause:?}"
    );
    assert!(
        cause.to_string().starts_with("with 'x' held at its limits"),
        "{cause}"
    );
}

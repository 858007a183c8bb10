//! The simple robot's inverse kinematics: the path's global increments and
//! the step that follows a placed path (SPEC §4).
#![allow(clippy::unwrap_used, missing_docs)]

use modik_geometry::nalgebra::{Point3, Vector3};
use modik_geometry::{AnglePair, Branch, Subproblem2Kind};
use modik_modular::{
    Aim, BranchRule, Catalog, Configuration, ConfigurationRun, Error, JointStart, ModularRobot,
    Placement, SimpleIkMap, SimpleIkSettings, StepStatus, follow_simple, ik_step, simple_ik,
};
use modik_path::{CurvedSinusoid, Interval, Parametric, Path, Sampling};
use modik_testkit::tol;

fn curved_sinusoid() -> Path {
    Path::from_curve(&CurvedSinusoid::paper(), &Sampling::Step { dt: 0.001 }).unwrap()
}

fn robot(label: &str) -> ModularRobot {
    let catalog = Catalog::simple_robot();
    ModularRobot::new(&catalog, &Configuration::parse(&catalog, label).unwrap()).unwrap()
}

fn paper_map(path: &Path) -> SimpleIkMap {
    simple_ik(path, &SimpleIkSettings::paper()).unwrap()
}

/// `robot` along `path` placed by `placement`, from the lower ends.
fn follow(robot: &ModularRobot, path: &Path, placement: Placement, aim: Aim) -> ConfigurationRun {
    let q = JointStart::Lower.resolve(robot).unwrap();
    let placed = placement.place(robot.chain(), path, &q).unwrap();
    follow_simple(robot, &placed, &q, BranchRule::SmallestMagnitude, aim).unwrap()
}

#[test]
fn every_order_of_all_four_modules_reproduces_the_curved_sinusoid() {
    let path = curved_sinusoid();
    assert_eq!(path.point_count(), 1048);
    let catalog = Catalog::simple_robot();
    for configuration in catalog.configurations().filter(|c| c.len() == 4) {
        let robot = ModularRobot::new(&catalog, &configuration).unwrap();
        let label = robot.label(modik_modular::LabelStyle::Compact);
        // With the rotary module first or last the slides' directions stay
        // orthonormal. Between them, a slide after the rotary module turns
        // with it and passes near the plane of those before it, where the
        // split is ill-conditioned (the tracker covers those, in search's
        // tests).
        let rotary = configuration.indices().iter().position(|&m| m == 3);
        if !matches!(rotary, Some(0 | 3)) {
            continue;
        }
        let run = follow(&robot, &path, Placement::ToolAtPath, Aim::Target);
        assert!(
            run.error.max_m <= tol::REPLAY,
            "{label}: {}",
            run.error.max_m
        );
        assert_eq!(run.trajectory.sample_count(), 1048);
        assert!(run.clamped_steps.is_empty());
    }
}

#[test]
fn on_the_curved_sinusoid_the_circles_always_meet_and_d_has_no_z() {
    // γ² > 0 throughout, so c = (p_x, ±γ, q_z) and R p has z exactly q_z;
    // but |p| ≠ |q| along the sinusoid, so no rotation alone is exact: d
    // takes the radial rest.
    let map = paper_map(&curved_sinusoid());
    assert_eq!(map.approximate_steps().len(), map.steps().len());
    assert!(map.degenerate_steps().is_empty());
    for step in map.steps() {
        assert!(
            matches!(
                step.status(),
                StepStatus::Solved(Subproblem2Kind::Approximate { gamma_squared, .. })
                    if *gamma_squared > 0.0
            ),
            "{:?}",
            step.status()
        );
        assert!(
            step.translation().z.abs() <= tol::COMPOSE,
            "{}",
            step.translation().z
        );
    }
}

#[test]
fn on_a_circle_about_the_centre_every_step_is_exact() {
    let curve = Parametric::new(Interval::new(0.0, 1.0), |t: f64| {
        Point3::new(0.6 * t.cos(), 0.6 * t.sin(), 0.8)
    });
    let map = paper_map(&Path::from_curve(&curve, &Sampling::Count { n: 50 }).unwrap());
    assert!(map.approximate_steps().is_empty());
    assert!(map.branch_flips().is_empty());
    for step in map.steps() {
        // One solution where the step starts on the x-z plane (γ = 0).
        assert!(
            matches!(
                step.status(),
                StepStatus::Solved(Subproblem2Kind::TwoSolutions | Subproblem2Kind::OneSolution)
            ),
            "{:?}",
            step.status()
        );
        assert!(step.translation().norm() <= tol::SUBPROBLEM);
    }
}

#[test]
fn the_reported_path_is_the_forward_kinematics_of_the_reported_joints() {
    let path = curved_sinusoid();
    let catalog = Catalog::simple_robot();
    for configuration in catalog.configurations() {
        let robot = ModularRobot::new(&catalog, &configuration).unwrap();
        let q = JointStart::Lower.resolve(&robot).unwrap();
        let placed = Placement::ToolAtPath
            .place(robot.chain(), &path, &q)
            .unwrap();
        for aim in [Aim::Target, Aim::Increment] {
            let run =
                follow_simple(&robot, &placed, &q, BranchRule::SmallestMagnitude, aim).unwrap();
            for k in 0..run.trajectory.sample_count() {
                let fk = placed.chain.forward_kinematics(run.trajectory.sample(k));
                let gap = (fk.translation.vector - run.generated[k].coords).norm();
                assert!(gap <= tol::REPLAY, "{configuration:?} sample {k}: {gap}");
                let error = (placed.targets[k] - run.generated[k]).norm();
                assert_eq!(run.error.per_sample_m[k], error);
            }
        }
    }
}

#[test]
fn aiming_at_targets_the_error_does_not_accumulate_and_by_increments_it_does() {
    // (12): x and y slides only, the curved sinusoid's z is lost. Aimed at
    // the targets the error is |Δz| from the start; aimed by increments it
    // is the same here (no rotation to mix components), and the step error
    // is each step's own |Δz|.
    let path = curved_sinusoid();
    let robot = robot("(12)");
    let to_target = follow(&robot, &path, Placement::ToolAtPath, Aim::Target);
    let by_increment = follow(&robot, &path, Placement::ToolAtPath, Aim::Increment);
    let points = path.points();
    for k in 0..points.len() {
        let dz = (points[k].z - points[0].z).abs();
        assert!((to_target.error.per_sample_m[k] - dz).abs() <= tol::REPLAY);
        assert!((by_increment.error.per_sample_m[k] - dz).abs() <= tol::REPLAY);
        let step = k
            .checked_sub(1)
            .map_or(0.0, |j| (points[k].z - points[j].z).abs());
        assert!((by_increment.step_error.per_sample_m[k] - step).abs() <= tol::REPLAY);
    }
}

#[test]
fn a_configuration_with_a_single_axis_revolute_module_is_refused() {
    let catalog = Catalog::three_stage_robot();
    let robot =
        ModularRobot::new(&catalog, &Configuration::parse(&catalog, "1-2-3").unwrap()).unwrap();
    let path = Path::new(vec![Point3::new(0.0, 0.0, 0.0), Point3::new(0.1, 0.0, 0.0)]).unwrap();
    let q = JointStart::Lower.resolve(&robot).unwrap();
    let placed = Placement::PathAtTool
        .place(robot.chain(), &path, &q)
        .unwrap();
    let err = follow_simple(
        &robot,
        &placed,
        &q,
        BranchRule::SmallestMagnitude,
        Aim::Target,
    )
    .unwrap_err();
    assert!(
        matches!(&err, Error::MethodDoesNotApply { method: "simple-ik", name, .. } if name == "3.theta_y"),
        "{err}"
    );
}

#[test]
fn offsets_are_applied_once() {
    // Slides along x, y and z and the rotary module, with a slot and
    // end-effector offsets everywhere: on a 10 cm straight line along x from
    // the tool the configuration follows the line exactly and its joints
    // move by about the line's length (the issue's replay re-applied the
    // offsets at every step and ended metres away).
    let text = r#"
[[slots]]
translation_m = [0.0, 0.0, 1.0]
rotation_vector_rad = [0.0, 0.0, 0.0]

[[modules]]
label = "1"
kind = "prismatic"
axes = [[1.0, 0.0, 0.0]]
end_effector_m = [0.1, 0.0, 0.0]

[[modules]]
label = "2"
kind = "prismatic"
axes = [[0.0, 1.0, 0.0]]
end_effector_m = [0.0, 0.05, 0.0]

[[modules]]
label = "4"
kind = "rotary_zx"
end_effector_m = [0.2, 0.0, 0.0]

[[modules]]
label = "3"
kind = "prismatic"
axes = [[0.0, 0.0, 1.0]]
end_effector_m = [0.0, 0.05, 0.0]
"#;
    let catalog = Catalog::from_toml_str(text).unwrap();
    let robot =
        ModularRobot::new(&catalog, &Configuration::parse(&catalog, "1243").unwrap()).unwrap();
    let q = JointStart::Lower.resolve(&robot).unwrap();
    let tool = robot.chain().forward_kinematics(&q).translation.vector;
    let points: Vec<Point3<f64>> = (0..=100)
        .map(|k| Point3::from(tool + Vector3::x() * (0.001 * k as f64)))
        .collect();
    let path = Path::new(points).unwrap();
    let run = follow(&robot, &path, Placement::Absolute, Aim::Target);
    assert!(run.error.max_m <= tol::REPLAY, "{}", run.error.max_m);
    // The slides and the turns stay on the scale of the 0.1 m line.
    for (j, value) in run.trajectory.sample(100).iter().enumerate() {
        assert!(value.abs() <= 0.2, "joint {j} = {value}");
    }
}

#[test]
fn an_unreachable_rotation_is_a_reported_approximate_step() {
    // |p|² < q_z² + p_x²: no rotation about z and x takes p to q.
    let path = Path::new(vec![Point3::new(0.5, 0.1, 0.0), Point3::new(0.1, 0.0, 1.0)]).unwrap();
    let map = paper_map(&path);
    assert_eq!(map.approximate_steps(), [0]);
    assert!(matches!(
        map.steps()[0].status(),
        StepStatus::Solved(Subproblem2Kind::Approximate { gamma_squared, .. }) if *gamma_squared < 0.0
    ));
    let run = follow(&robot("(1234)"), &path, Placement::ToolAtPath, Aim::Target);
    assert!(run.error.max_m <= tol::COMPOSE);
}

#[test]
fn a_point_on_the_x_axis_is_a_reported_degenerate_step() {
    let path = Path::new(vec![Point3::new(1.0, 0.0, 0.0), Point3::new(0.9, 0.1, 0.2)]).unwrap();
    let map = paper_map(&path);
    assert_eq!(map.degenerate_steps(), [0]);
    let step = &map.steps()[0];
    assert!(
        matches!(step.status(), StepStatus::Degenerate(reason) if reason.to_string().contains("undetermined"))
    );
    assert_eq!((step.theta_z(), step.theta_x()), (0.0, 0.0));
    let run = follow(&robot("(4321)"), &path, Placement::ToolAtPath, Aim::Target);
    assert!(run.error.max_m <= tol::COMPOSE);
}

#[test]
fn crossing_the_plane_y_0_flips_the_branch_and_reports_it() {
    // Near the identity the small solution has c_y = p_y, so its branch is the
    // sign of p_y.
    let curve = Parametric::new(Interval::new(-0.5, 0.5), |t: f64| {
        Point3::new(t.cos(), t.sin(), 0.3)
    });
    let path = Path::from_curve(&curve, &Sampling::Count { n: 10 }).unwrap();
    let map = paper_map(&path);
    assert_eq!(map.branch_flips().len(), 1, "{:?}", map.branch_flips());
    let k = map.branch_flips()[0];
    assert_ne!(map.steps()[k].branch(), map.steps()[k - 1].branch());
    let branches: Vec<Branch> = map.steps().iter().map(|s| s.branch()).collect();
    assert_eq!(branches[0], Branch::Minus);
}

#[test]
fn approximate_steps_crossing_the_plane_y_0_report_their_branch_flip() {
    // As above, with a radius that grows: no rotation maps one point onto
    // the next (|p − r| ≠ |q − r|), yet each step still chooses between two
    // solutions, and the one crossing of y = 0 is the one flip.
    let curve = Parametric::new(Interval::new(-0.5, 0.5), |t: f64| {
        let radius = 1.0 + 0.2 * t;
        Point3::new(radius * t.cos(), radius * t.sin(), 0.3)
    });
    let path = Path::from_curve(&curve, &Sampling::Count { n: 10 }).unwrap();
    let map = paper_map(&path);
    assert_eq!(map.approximate_steps().len(), map.steps().len());
    assert!(map.steps().iter().all(|s| s.had_two_branches()));
    assert_eq!(map.branch_flips().len(), 1, "{:?}", map.branch_flips());
    let k = map.branch_flips()[0];
    assert_ne!(map.steps()[k].branch(), map.steps()[k - 1].branch());
    let crossing = path
        .points()
        .windows(2)
        .position(|w| w[0].y < 0.0 && w[1].y >= 0.0);
    assert_eq!(crossing.map(|c| c + 1), Some(k), "{:?}", path.points());
}

#[test]
fn the_closest_branch_rule_follows_the_previous_step() {
    let (p, q) = (Point3::new(0.5, 0.8, 0.3), Point3::new(0.49, 0.81, 0.31));
    let closest = SimpleIkSettings {
        branch_rule: BranchRule::ClosestToPrevious,
        ..SimpleIkSettings::paper()
    };
    let small = ik_step(&p, &q, None, &closest);
    assert_eq!(small, ik_step(&p, &q, None, &SimpleIkSettings::paper()));
    // A previous step on the other branch pulls the choice over to it.
    let solution =
        modik_geometry::subproblem2(&Vector3::z_axis(), &Vector3::x_axis(), &p.coords, &q.coords)
            .unwrap();
    let other_branch = if small.branch() == Branch::Plus {
        Branch::Minus
    } else {
        Branch::Plus
    };
    let other: AnglePair = solution.angles(other_branch);
    let followed = ik_step(&p, &q, Some(&other), &closest);
    assert_ne!(followed.branch(), small.branch());
    assert_eq!(followed.angles(), other);
    let reached = followed.motion(&Point3::origin()) * p;
    assert!((reached - q).norm() <= tol::SUBPROBLEM);
}

#[test]
fn a_non_finite_rotary_centre_is_rejected() {
    let settings = SimpleIkSettings {
        rotary_centre_m: Point3::new(0.0, f64::NAN, 0.0),
        ..SimpleIkSettings::paper()
    };
    let err = simple_ik(&curved_sinusoid(), &settings).unwrap_err();
    assert!(
        matches!(err, Error::InvalidSetting { name: "rotary_centre_m", value } if value.is_nan())
    );
    assert!(err.to_string().contains("rotary_centre_m"), "{err}");
}

#[test]
fn a_limited_prismatic_module_clamps_and_reports() {
    let text = r#"
[[modules]]
label = "1"
kind = "prismatic"
axes = [[1.0, 0.0, 0.0]]
ranges = [[-0.01, 0.01]]

[[modules]]
label = "2"
kind = "prismatic"
axes = [[0.0, 1.0, 0.0]]

[[modules]]
label = "4"
kind = "rotary_zx"
"#;
    let catalog = Catalog::from_toml_str(text).unwrap();
    let robot =
        ModularRobot::new(&catalog, &Configuration::parse(&catalog, "124").unwrap()).unwrap();
    let path = curved_sinusoid();
    let run = follow(&robot, &path, Placement::ToolAtPath, Aim::Target);
    assert!(!run.clamped_steps.is_empty());
    for k in 0..run.trajectory.sample_count() {
        let x = run.trajectory.sample(k)[0];
        assert!((-0.01..=0.01).contains(&x), "{x}");
    }
    assert!(run.error.max_m > 1e-4);
}

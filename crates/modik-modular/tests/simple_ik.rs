//! The simple robot's inverse kinematics and its replay (SPEC §4).
#![allow(clippy::unwrap_used, missing_docs)]

use modik_geometry::nalgebra::{Point3, Vector3};
use modik_modular::{
    Branch, BranchRule, Catalog, Configuration, Error, JointStart, ModularRobot, SimpleIkMap,
    SimpleIkSettings, StepStatus, ik_step, replay_simple, simple_ik,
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

#[test]
fn all_four_modules_reproduce_the_curved_sinusoid() {
    let path = curved_sinusoid();
    assert_eq!(path.point_count(), 1048);
    let map = paper_map(&path);
    let run = replay_simple(&robot("(1234)"), &map, &JointStart::Lower).unwrap();
    assert!(run.error.mean_m <= tol::REPLAY, "{}", run.error.mean_m);
    assert!(
        run.step_error.max_m <= tol::REPLAY,
        "{}",
        run.step_error.max_m
    );
    assert_eq!(run.trajectory.sample_count(), 1048);
    assert!(run.clamped_steps.is_empty());
}

#[test]
fn every_order_of_all_four_modules_reproduces_the_curved_sinusoid() {
    let path = curved_sinusoid();
    let map = paper_map(&path);
    let catalog = Catalog::simple_robot();
    for configuration in catalog.configurations().filter(|c| c.len() == 4) {
        let robot = ModularRobot::new(&catalog, &configuration).unwrap();
        let run = replay_simple(&robot, &map, &JointStart::Lower).unwrap();
        assert!(
            run.error.max_m <= tol::REPLAY,
            "{:?}: {}",
            configuration,
            run.error.max_m
        );
    }
}

#[test]
fn on_the_curved_sinusoid_every_step_has_two_solutions_and_d_has_no_z() {
    // γ² > 0 throughout, so c = (p_x, ±γ, q_z) and R p has z exactly q_z.
    let map = paper_map(&curved_sinusoid());
    assert!(map.least_squares_steps().is_empty());
    assert!(map.degenerate_steps().is_empty());
    assert!(map.branch_flips().is_empty());
    for step in map.steps() {
        assert_eq!(step.status, StepStatus::TwoSolutions);
        assert!(
            step.translation.z.abs() <= tol::COMPOSE,
            "{}",
            step.translation.z
        );
    }
}

#[test]
fn without_the_z_module_the_path_is_still_exact_but_without_the_rotary_it_is_not() {
    let path = curved_sinusoid();
    let map = paper_map(&path);
    let exact = replay_simple(&robot("(124)"), &map, &JointStart::Lower).unwrap();
    assert!(exact.step_error.max_m <= tol::REPLAY);
    let inexact = replay_simple(&robot("(123)"), &map, &JointStart::Lower).unwrap();
    assert!(
        inexact.step_error.mean_m > 1e-3,
        "{}",
        inexact.step_error.mean_m
    );
}

#[test]
fn with_every_prismatic_module_before_the_rotary_the_step_error_is_q_minus_rp_plus_masked_d() {
    let path = curved_sinusoid();
    let map = paper_map(&path);
    let catalog = Catalog::simple_robot();
    let points = path.points();
    for configuration in catalog.configurations() {
        let indices = configuration.indices();
        let rotary_at = indices.iter().position(|&i| i == 3);
        if rotary_at.is_some_and(|r| r + 1 != indices.len()) {
            continue;
        }
        let robot = ModularRobot::new(&catalog, &configuration).unwrap();
        let run = replay_simple(&robot, &map, &JointStart::Lower).unwrap();
        let mask = Vector3::from_fn(|axis, _| f64::from(u8::from(configuration.contains(axis))));
        for (k, step) in map.steps().iter().enumerate() {
            let rotated = if rotary_at.is_some() {
                step.rotation() * points[k]
            } else {
                points[k]
            };
            let expected =
                (points[k + 1] - (rotated + mask.component_mul(&step.translation))).norm();
            let got = run.step_error.per_sample_m[k + 1];
            assert!(
                (got - expected).abs() <= tol::COMPOSE,
                "{configuration:?} step {k}: {got} vs {expected}"
            );
        }
    }
}

#[test]
fn a_prismatic_module_after_the_rotary_moves_along_rotated_axes() {
    // (142): y acts along R ŷ, which leaves the plane z = 0 that d lies in.
    let path = curved_sinusoid();
    let map = paper_map(&path);
    let before = replay_simple(&robot("(124)"), &map, &JointStart::Lower).unwrap();
    let after = replay_simple(&robot("(142)"), &map, &JointStart::Lower).unwrap();
    assert!(before.step_error.mean_m <= tol::REPLAY);
    assert!(
        after.step_error.mean_m > 1e-6,
        "{}",
        after.step_error.mean_m
    );
    // (241): x after the rotary acts along R x̂ = R_z x̂, still in that plane.
    let in_plane = replay_simple(&robot("(241)"), &map, &JointStart::Lower).unwrap();
    assert!(in_plane.step_error.max_m <= tol::REPLAY);
}

#[test]
fn each_step_is_the_generated_forward_kinematics_at_its_increments() {
    let path = curved_sinusoid();
    let map = paper_map(&path);
    let points = path.points();
    for label in ["(1423)", "(142)", "(31)", "(4)"] {
        let robot = robot(label);
        let run = replay_simple(&robot, &map, &JointStart::Lower).unwrap();
        for k in 0..map.steps().len() {
            let increments: Vec<f64> = run
                .trajectory
                .sample(k + 1)
                .iter()
                .zip(run.trajectory.sample(k))
                .map(|(after, before)| after - before)
                .collect();
            let t = robot.chain().forward_kinematics(&increments);
            let expected = (points[k + 1] - t * points[k]).norm();
            let got = run.step_error.per_sample_m[k + 1];
            assert!(
                (got - expected).abs() <= tol::REPLAY,
                "{label} step {k}: {got} vs {expected}"
            );
        }
    }
}

#[test]
fn the_trajectory_accumulates_the_increments() {
    let path = curved_sinusoid();
    let map = paper_map(&path);
    let run = replay_simple(&robot("(1234)"), &map, &JointStart::Lower).unwrap();
    let total_theta_z: f64 = map.steps().iter().map(|s| s.theta_z).sum();
    let last = run.trajectory.sample(run.trajectory.sample_count() - 1);
    assert!((last[3] - total_theta_z).abs() <= tol::REPLAY);
    assert_eq!(run.trajectory.displacement(0, 3), 0.0);
    assert_eq!(
        run.joint_names,
        ["1.d_x", "2.d_y", "3.d_z", "4.theta_z", "4.theta_x"]
    );
}

#[test]
fn an_unreachable_rotation_is_a_reported_least_squares_step() {
    // |p|² < q_z² + p_x²: no rotation about z and x takes p to q.
    let path = Path::new(vec![Point3::new(0.5, 0.1, 0.0), Point3::new(0.1, 0.0, 1.0)]).unwrap();
    let map = paper_map(&path);
    assert_eq!(map.least_squares_steps(), [0]);
    assert!(
        matches!(map.steps()[0].status, StepStatus::LeastSquares { gamma_squared_m2 } if gamma_squared_m2 < 0.0)
    );
    let run = replay_simple(&robot("(1234)"), &map, &JointStart::Lower).unwrap();
    assert!(run.step_error.max_m <= tol::COMPOSE);
}

#[test]
fn a_point_on_the_x_axis_is_a_reported_degenerate_step() {
    let path = Path::new(vec![Point3::new(1.0, 0.0, 0.0), Point3::new(0.9, 0.1, 0.2)]).unwrap();
    let map = paper_map(&path);
    assert_eq!(map.degenerate_steps(), [0]);
    let step = &map.steps()[0];
    assert!(
        matches!(&step.status, StepStatus::Degenerate { reason } if reason.contains("undetermined"))
    );
    assert_eq!((step.theta_z, step.theta_x), (0.0, 0.0));
    let run = replay_simple(&robot("(4321)"), &map, &JointStart::Lower).unwrap();
    assert!(run.step_error.max_m <= tol::COMPOSE);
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
    assert_ne!(map.steps()[k].branch, map.steps()[k - 1].branch);
    let branches: Vec<Branch> = map.steps().iter().map(|s| s.branch).collect();
    assert_eq!(branches[0], Branch::Minus);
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
    let other = if small.branch == Branch::Plus {
        solution.minus
    } else {
        solution.plus
    };
    let previous = modik_modular::IkStep {
        theta_z: other.theta_1,
        theta_x: other.theta_2,
        ..small.clone()
    };
    let followed = ik_step(&p, &q, Some(&previous), &closest);
    assert_ne!(followed.branch, small.branch);
    assert_eq!(
        (followed.theta_z, followed.theta_x),
        (other.theta_1, other.theta_2)
    );
    let reached = followed.motion(&Point3::origin()) * p;
    assert!((reached - q).norm() <= tol::SUBPROBLEM);
}

#[test]
fn a_rotary_centre_off_the_origin_still_reproduces_the_path() {
    let path = curved_sinusoid();
    let settings = SimpleIkSettings {
        rotary_centre_m: Point3::new(0.2, -0.1, 0.3),
        ..SimpleIkSettings::paper()
    };
    let map = simple_ik(&path, &settings).unwrap();
    let run = replay_simple(&robot("(4312)"), &map, &JointStart::Lower).unwrap();
    assert!(run.error.max_m <= tol::REPLAY, "{}", run.error.max_m);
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
    let run = replay_simple(&robot, &paper_map(&path), &JointStart::Lower).unwrap();
    assert!(!run.clamped_steps.is_empty());
    for k in 0..run.trajectory.sample_count() {
        let x = run.trajectory.sample(k)[0];
        assert!((-0.01..=0.01).contains(&x), "{x}");
    }
    assert!(run.step_error.max_m > 1e-4);
}

//! Generated forward kinematics (SPEC §3).
#![allow(clippy::unwrap_used, missing_docs)]

use std::f64::consts::TAU;

use modik_geometry::{
    Pose,
    nalgebra::{Point3, Vector3},
    rot_x, rot_y, rot_z,
};
use modik_modular::{Catalog, Configuration, Error, JointStart, ModularRobot};
use modik_testkit::{SeededRng, assert_pose_eq, tol};

fn robot(catalog: &Catalog, label: &str) -> ModularRobot {
    ModularRobot::new(catalog, &Configuration::parse(catalog, label).unwrap()).unwrap()
}

/// Eq. (50), decoded, with the rotation about +y: `z = … − (19/400) sin θ3`.
fn eq_50(a1: f64, a2: f64, d2: f64, theta3: f64) -> Pose {
    let (s1, s2, s3) = ([0.0, 0.0, 1.950], [0.0, 0.15, 0.0], [0.0, 0.15, 0.0]);
    let (s, c) = theta3.sin_cos();
    let x = s1[0] + s2[0] + s3[0] + a1 + a2 + 21.0 / 80.0 + 19.0 / 400.0 * c;
    let y = s1[1] + s2[1] + s3[1];
    let z = s1[2] + s2[2] + s3[2] + d2 - 19.0 / 400.0 * s;
    Pose::from_parts(Vector3::new(x, y, z).into(), rot_y(theta3))
}

#[test]
fn generated_fk_of_the_three_stage_robot_is_eq_50() {
    let robot = robot(&Catalog::three_stage_robot(), "1-2-3");
    assert_eq!(robot.dof(), 4);
    let mut rng = SeededRng::new(50);
    let unit = |rng: &mut SeededRng| 0.5 * (rng.uniform() + 1.0);
    for _ in 0..1000 {
        let q = [
            unit(&mut rng),
            0.15 * unit(&mut rng),
            0.15 * unit(&mut rng),
            TAU * unit(&mut rng),
        ];
        let generated = robot.chain().forward_kinematics(&q);
        assert_pose_eq(&generated, &eq_50(q[0], q[1], q[2], q[3]), tol::COMPOSE);
    }
}

#[test]
fn the_rotary_module_becomes_two_revolute_joints_z_then_x() {
    let robot = robot(&Catalog::simple_robot(), "(4)");
    let names: Vec<&str> = robot
        .chain()
        .joints()
        .iter()
        .map(|j| j.name.as_str())
        .collect();
    assert_eq!(names, ["4.theta_z", "4.theta_x"]);
    let t = robot.chain().forward_kinematics(&[0.4, -1.1]);
    assert_pose_eq(
        &t,
        &Pose::from_parts(Default::default(), rot_z(0.4) * rot_x(-1.1)),
        tol::COMPOSE,
    );
}

#[test]
fn slots_belong_to_positions() {
    // Part 3 alone sits in slot 0, 1.95 m up; its end effector points along x.
    let catalog = Catalog::three_stage_robot();
    let alone = robot(&catalog, "(3)").chain().forward_kinematics(&[0.0]);
    assert_eq!(alone.translation.vector, Vector3::new(0.0475, 0.0, 1.950));
    // In 3-1-2 part 1 follows in slot 1, 0.15 m along y, and moves along the
    // rotated x axis.
    let t = robot(&catalog, "(3-1-2)")
        .chain()
        .forward_kinematics(&[0.5, 0.2, 0.0, 0.0]);
    let expected_x = 0.0475 * 0.5f64.cos() + (0.2 + 0.125 + 0.1375) * 0.5f64.cos();
    assert!((t.translation.vector.x - expected_x).abs() <= tol::COMPOSE);
    assert!((t.translation.vector.y - 0.30).abs() <= tol::COMPOSE);
}

#[test]
fn joints_are_found_by_module_label_and_dof() {
    let robot = robot(&Catalog::three_stage_robot(), "(3-2)");
    assert_eq!(robot.joint_index("2", 1), Some(2));
    assert_eq!(robot.joint_index("2", 2), None);
    assert_eq!(robot.joint_index("1", 0), None);
    assert_eq!(robot.joints_of(1), 1..3);
    assert_eq!(robot.position_of_joint(2), 1);
    assert_eq!(robot.chain().joints()[2].name, "2.d_z");
}

#[test]
fn centres_of_mass_ride_on_their_modules() {
    let robot = robot(&Catalog::three_stage_robot(), "1-2-3");
    let q = [0.3, 0.1, 0.05, 1.0];
    let mut frames = vec![Pose::identity(); 4];
    let mut centres = [Point3::origin(); 3];
    robot.centres_of_mass_into(&q, &mut frames, &mut centres);
    // Part 1's centre is its frame origin: slot 1 plus a1 along x.
    assert_eq!(centres[0], Point3::new(0.3, 0.0, 1.950));
    // Part 3's (the disk centre) is the rotation centre.
    let expected = Point3::new(0.3 + 0.125 + 0.1 + 0.1375, 0.3, 1.950 + 0.05);
    assert!((centres[2] - expected).norm() <= tol::COMPOSE);
}

/// Offsets whose sum would overflow (1e308 + 1e308) are refused at load,
/// where they are written, not when the robot is built (beyond ±1e6 m no
/// sum of a configuration's offsets can overflow).
#[test]
fn an_overflowing_offset_is_refused_where_it_is_written() {
    let text = r#"
[[slots]]
[[slots]]
translation_m = [1e308, 0.0, 0.0]

[[modules]]
label = "1"
kind = "prismatic"
axes = [[1.0, 0.0, 0.0]]
end_effector_m = [1e308, 0.0, 0.0]

[[modules]]
label = "2"
kind = "prismatic"
axes = [[0.0, 1.0, 0.0]]
"#;
    let err = Catalog::from_toml_str(text).unwrap_err();
    match &err {
        Error::CoordinateTooLarge { at, value } => {
            assert_eq!(
                (at.table, at.index, at.field, at.line),
                ("slots", 1, "translation_m", Some(4))
            );
            assert_eq!(value[0], 1e308);
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("slots[1]"), "{err}");
}

#[test]
fn start_values_of_the_wrong_length_are_rejected() {
    let robot = robot(&Catalog::three_stage_robot(), "1-2-3");
    let err = JointStart::Values(vec![0.0; 3])
        .resolve(&robot)
        .unwrap_err();
    assert_eq!(err, Error::StartLength { dof: 4, found: 3 });
    assert!(err.to_string().contains("3 start joint values"), "{err}");
}

#[test]
fn a_start_value_outside_its_range_is_rejected() {
    let robot = robot(&Catalog::three_stage_robot(), "1-2-3");
    let err = JointStart::Values(vec![0.0, 0.0, 0.2, 0.0])
        .resolve(&robot)
        .unwrap_err();
    match &err {
        Error::StartOutOfRange {
            joint: 2,
            name,
            value,
            upper,
            ..
        } => {
            assert_eq!((name.as_str(), *value, *upper), ("2.d_z", 0.2, 0.15));
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("0.2"), "{err}");
}

/// The fuzzers' finding for tracking start values (docs/fuzzing.md: a
/// slide started at 5e258 m overflowed the errors) holds for the followers'
/// explicit starts too: a joint without a range accepts ±1e6 m or ±1e3 rad.
#[test]
fn a_start_value_beyond_an_unlimited_joint_s_bound_is_rejected() {
    let text = r#"
[[modules]]
label = "1"
kind = "prismatic"
axes = [[1.0, 0.0, 0.0]]

[[modules]]
label = "2"
kind = "revolute"
axes = [[0.0, 0.0, 1.0]]
"#;
    let catalog = Catalog::from_toml_str(text).unwrap();
    let robot = robot(&catalog, "12");
    assert!(JointStart::Values(vec![-1e6, 1e3]).resolve(&robot).is_ok());
    let err = JointStart::Values(vec![5e258, 0.0])
        .resolve(&robot)
        .unwrap_err();
    assert!(
        matches!(err, Error::StartOutOfRange { joint: 0, lower, upper, .. } if (lower, upper) == (-1e6, 1e6)),
        "{err:?}"
    );
    let err = JointStart::Values(vec![0.0, -1e4])
        .resolve(&robot)
        .unwrap_err();
    assert!(
        matches!(err, Error::StartOutOfRange { joint: 1, upper, .. } if upper == 1e3),
        "{err:?}"
    );
}

#[test]
fn lower_and_middle_starts_use_the_ranges() {
    let robot = robot(&Catalog::three_stage_robot(), "1-2-3");
    assert_eq!(JointStart::Lower.resolve(&robot).unwrap(), [0.0; 4]);
    assert_eq!(
        JointStart::Middle.resolve(&robot).unwrap(),
        [0.5, 0.075, 0.075, std::f64::consts::PI]
    );
}

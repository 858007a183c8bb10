//! Laws of error transport.
#![allow(clippy::unwrap_used)]

use modik_geometry::nalgebra::{Point3, Vector3};
use modik_testkit::{AngleRegime, pose, tol, vector};
use modik_transport::{Error, RobotAlongPath, measured_error, transported_error};
use proptest::prelude::*;

fn poses(n: usize) -> impl Strategy<Value = Vec<modik_geometry::Pose>> {
    proptest::collection::vec(pose(AngleRegime::Generic), n)
}

/// `n` path positions in `[-2, 2]³` m.
fn points(n: usize) -> impl Strategy<Value = Vec<Point3<f64>>> {
    proptest::collection::vec(vector(2.0).prop_map(Point3::from), n)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Eq. (40) is an identity: the transported error equals the target
    /// robot's directly measured error (same tool point).
    #[test]
    fn transported_error_equals_measured_error(
        path in points(8),
        simple in poses(8),
        arm in poses(8),
        tool in vector(0.5),
    ) {
        let tool = Point3::from(tool);
        let simple = RobotAlongPath::new(simple, tool).unwrap();
        let arm = RobotAlongPath::new(arm, tool).unwrap();
        let eps_simple = measured_error(&path, &simple).unwrap();
        let transported = transported_error(&path, &simple, &eps_simple, &arm).unwrap();
        let direct = measured_error(&path, &arm).unwrap();
        for (a, b) in transported.iter().zip(&direct) {
            prop_assert!((a - b).norm() <= tol::COMPOSE, "{a} vs {b}");
        }
    }

    /// The measured error vanishes at the start (ρ re-aligns it).
    #[test]
    fn measured_error_starts_at_zero(
        path in points(3),
        robot in poses(3),
        tool in vector(0.5),
    ) {
        let robot = RobotAlongPath::new(robot, Point3::from(tool)).unwrap();
        prop_assert!(measured_error(&path, &robot).unwrap()[0].norm() <= tol::COMPOSE);
    }
}

#[test]
fn length_mismatch_names_both_counts() {
    let robot =
        RobotAlongPath::new(vec![modik_geometry::Pose::identity()], Point3::origin()).unwrap();
    let path = vec![Point3::origin(), Point3::new(1.0, 0.0, 0.0)];
    let err = measured_error(&path, &robot).unwrap_err();
    assert!(
        matches!(
            err,
            Error::LengthMismatch {
                expected: 2,
                found: 1,
                ..
            }
        ),
        "{err:?}"
    );
    assert!(
        err.to_string().contains("1 samples") && err.to_string().contains('2'),
        "{err}"
    );
}

#[test]
fn empty_robot_is_rejected() {
    let err = RobotAlongPath::new(vec![], Point3::origin()).unwrap_err();
    assert_eq!(err, Error::Empty);
}

#[test]
fn non_finite_path_point_names_its_index() {
    let robot =
        RobotAlongPath::new(vec![modik_geometry::Pose::identity(); 2], Point3::origin()).unwrap();
    let path = vec![Point3::origin(), Point3::new(f64::NAN, 0.0, 0.0)];
    let err = measured_error(&path, &robot).unwrap_err();
    assert!(matches!(err, Error::NonFinite { index: 1, .. }), "{err:?}");
    assert!(err.to_string().contains("sample 1"), "{err}");
}

#[test]
fn non_finite_source_error_is_rejected() {
    let robot =
        RobotAlongPath::new(vec![modik_geometry::Pose::identity(); 2], Point3::origin()).unwrap();
    let path = vec![Point3::origin(), Point3::new(1.0, 0.0, 0.0)];
    let bad = vec![Vector3::zeros(), Vector3::new(0.0, f64::INFINITY, 0.0)];
    let err = transported_error(&path, &robot, &bad, &robot).unwrap_err();
    assert!(
        matches!(
            err,
            Error::NonFinite {
                what: "source error",
                index: 1
            }
        ),
        "{err:?}"
    );
}

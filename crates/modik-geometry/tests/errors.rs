//! Every error variant of the geometry crate, with the numbers its message
//! must name.
#![allow(clippy::unwrap_used)]

use modik_geometry::nalgebra::{Isometry3, Vector3};
use modik_geometry::{
    Chain, ChainDescription, ChainElement, ChainPart, Error, Joint, JointKind, JointLimits,
    Subproblem2Kind, subproblem1, subproblem2,
};

#[test]
fn subproblem1_on_axis_is_zero_projection() {
    let err = subproblem1(
        &Vector3::z_axis(),
        &Vector3::new(0.0, 0.0, 2.0),
        &Vector3::x(),
    )
    .unwrap_err();
    assert!(matches!(err, Error::ZeroProjection { .. }), "{err:?}");
    assert!(err.to_string().contains("[0.0, 0.0, 2.0]"), "{err}");
}

#[test]
fn subproblem2_parallel_axes_is_an_error() {
    let err = subproblem2(
        &Vector3::z_axis(),
        &Vector3::z_axis(),
        &Vector3::x(),
        &Vector3::y(),
    )
    .unwrap_err();
    assert!(matches!(err, Error::ParallelAxes { .. }), "{err:?}");
    assert!(err.to_string().contains("parallel"), "{err}");
}

#[test]
fn subproblem2_without_exact_rotation_is_approximate() {
    // A rotation of p cannot keep both its x component (0.6, fixed by R_x) and
    // reach q's z component (0.9, fixed by R_z): 0.6² + 0.9² > |p|² = 1.
    let s = subproblem2(
        &Vector3::z_axis(),
        &Vector3::x_axis(),
        &Vector3::new(0.6, 0.8, 0.0),
        &Vector3::new(0.3, 0.3, 0.9),
    )
    .unwrap();
    assert!(
        matches!(s.kind(), Subproblem2Kind::Approximate { gamma_squared, .. } if gamma_squared < 0.0),
        "{s:?}"
    );
    let [plus, minus] = s.solutions();
    assert_eq!(plus.angles, minus.angles);
}

/// Found by the fuzzer (`subproblems`, docs/fuzzing.md): a point at 8e153
/// squared to infinity, and subproblem 2 returned `Ok` with γ² = −inf (or
/// NaN) in its kind.
#[test]
fn subproblem_points_whose_squares_would_overflow_are_refused() {
    let (a1, a2) = (
        modik_geometry::unit_axis(&Vector3::new(1.0, 1.0, 0.0)).unwrap(),
        Vector3::y_axis(),
    );
    let big = Vector3::new(7.960885958403417e153, 0.0, 0.0);
    let err = subproblem2(&a1, &a2, &Vector3::z(), &big).unwrap_err();
    assert!(
        matches!(err, Error::PointTooLarge { what: "q", value } if value[0] == big.x),
        "{err:?}"
    );
    assert!(err.to_string().contains("1e100"), "{err}");
    let err = subproblem1(&Vector3::z_axis(), &big, &Vector3::x()).unwrap_err();
    assert!(
        matches!(err, Error::PointTooLarge { what: "u", .. }),
        "{err:?}"
    );
    // At the bound the solution is finite.
    let edge = Vector3::new(0.0, 0.0, 1e100);
    let solution = subproblem2(&a1, &a2, &edge, &edge).unwrap();
    for s in solution.solutions() {
        assert!(s.angles.theta_1.is_finite() && s.angles.theta_2.is_finite());
    }
}

/// Found by the fuzzer (`subproblems`, docs/fuzzing.md): a NaN along the
/// rotation axis never reached the projections (`Axis::reject` of a
/// coordinate axis drops that coordinate) and was lost in `amax`, so the
/// size check passed and subproblem 1 returned `Ok(NaN)` from products that
/// overflowed.
#[test]
fn a_subproblem_point_with_a_nan_is_refused() {
    let u = Vector3::new(131072.0, 131072.0, 0.0);
    let v = Vector3::new(5.486124068793689e303, 1.3715310171984222e303, f64::NAN);
    let err = subproblem1(&Vector3::z_axis(), &u, &v).unwrap_err();
    assert!(
        matches!(err, Error::NonFinitePoint { what: "v", .. }),
        "{err:?}"
    );
    assert!(err.to_string().contains("not finite"), "{err}");
    let err = subproblem2(&Vector3::z_axis(), &Vector3::x_axis(), &v, &u).unwrap_err();
    assert!(
        matches!(err, Error::NonFinitePoint { what: "p", .. }),
        "{err:?}"
    );
}

#[test]
fn invalid_limits_name_the_joint_and_values() {
    let joint = Joint {
        name: "elbow".into(),
        kind: JointKind::Revolute,
        axis: Vector3::z_axis(),
        parent_from_joint: Isometry3::identity(),
        limits: Some(JointLimits {
            lower: 1.0,
            upper: -1.0,
        }),
    };
    let err = Chain::new(vec![joint], Isometry3::identity()).unwrap_err();
    assert!(
        matches!(
            err,
            Error::InvalidLimits {
                at: ChainPart::Joint(0),
                ..
            }
        ),
        "{err:?}"
    );
    let message = err.to_string();
    assert!(
        message.contains("elbow") && message.contains("[1, -1]"),
        "{message}"
    );
}

#[test]
fn non_finite_element_names_index_and_field() {
    let description = ChainDescription {
        elements: vec![
            ChainElement::Revolute {
                name: "a".into(),
                axis: [0.0, 0.0, 1.0],
                limits_rad: None,
            },
            ChainElement::Fixed {
                translation_m: [0.0, f64::NAN, 0.0],
                rotation_vector_rad: [0.0; 3],
            },
        ],
    };
    let err = Chain::try_from(description).unwrap_err();
    assert!(
        matches!(
            err,
            Error::NonFinite {
                at: ChainPart::Element(1),
                what: "translation_m",
                ..
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("element 1"), "{err}");
}

#[test]
fn zero_axis_is_invalid() {
    let description = ChainDescription {
        elements: vec![ChainElement::Prismatic {
            name: "x".into(),
            axis: [0.0; 3],
            limits_m: None,
        }],
    };
    let err = Chain::try_from(description).unwrap_err();
    assert!(
        matches!(
            err,
            Error::ZeroAxis {
                at: ChainPart::Element(0),
                ..
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("[0.0, 0.0, 0.0]"), "{err}");
}

/// docs/bad-input.md, an arm file's element numbers: its errors name the element as the file
/// numbers it (here element 1, the second joint's limits after a fixed
/// element), not the joint's index in the chain (0).
#[test]
fn a_description_error_names_the_file_element() {
    let description = ChainDescription {
        elements: vec![
            ChainElement::Fixed {
                translation_m: [0.0, 0.0, 0.3],
                rotation_vector_rad: [0.0; 3],
            },
            ChainElement::Revolute {
                name: "q1".into(),
                axis: [0.0, 0.0, 1.0],
                limits_rad: Some([1.0, -1.0]),
            },
        ],
    };
    let err = Chain::try_from(description).unwrap_err();
    assert!(
        matches!(
            err,
            Error::InvalidLimits {
                at: ChainPart::Element(1),
                ..
            }
        ),
        "{err:?}"
    );
    let message = err.to_string();
    assert!(
        message.starts_with("chain element 1 ('q1')") && message.contains("[1, -1]"),
        "{message}"
    );
}

#[test]
fn a_huge_axis_is_its_direction() {
    let description = ChainDescription {
        elements: vec![ChainElement::Prismatic {
            name: "x".into(),
            axis: [1e200, 0.0, 0.0],
            limits_m: None,
        }],
    };
    let chain = Chain::try_from(description).unwrap();
    assert_eq!(chain.joints()[0].axis.into_inner(), Vector3::x());
}

/// docs/bad-input.md, huge rotation vectors: a fixed element turning by 1e200 rad is refused, naming it.
#[test]
fn a_rotation_of_1e200_rad_is_refused() {
    let description = ChainDescription {
        elements: vec![
            ChainElement::Revolute {
                name: "q1".into(),
                axis: [0.0, 0.0, 1.0],
                limits_rad: None,
            },
            ChainElement::Fixed {
                translation_m: [0.0; 3],
                rotation_vector_rad: [1e200, 0.0, 0.0],
            },
        ],
    };
    let err = Chain::try_from(description).unwrap_err();
    assert!(
        matches!(err, Error::RotationTooLarge { index: 1, .. }),
        "{err:?}"
    );
    assert!(err.to_string().contains("element 1"), "{err}");
}

/// Found by the fuzzer (`track`, docs/fuzzing.md): a fixed element of
/// 2.7e154 m loaded, and the tracker's error `|x − p(q)|` then overflowed
/// to +inf in an `Ok` result.
#[test]
fn a_translation_beyond_a_million_metres_is_refused() {
    let description = |x: f64| ChainDescription {
        elements: vec![
            ChainElement::Revolute {
                name: "q1".into(),
                axis: [0.0, 0.0, 1.0],
                limits_rad: None,
            },
            ChainElement::Fixed {
                translation_m: [0.0, x, 0.0],
                rotation_vector_rad: [0.0; 3],
            },
        ],
    };
    let err = Chain::try_from(description(2.6815615859885194e154)).unwrap_err();
    assert!(
        matches!(err, Error::TranslationTooLarge { index: 1, value } if value[1] == 2.6815615859885194e154),
        "{err:?}"
    );
    assert!(err.to_string().contains("element 1"), "{err}");
    assert!(err.to_string().contains("1e6 m"), "{err}");
    assert!(Chain::try_from(description(-1e6)).is_ok());
    assert!(Chain::try_from(description(-1.000001e6)).is_err());
}

#[test]
fn unknown_chain_field_is_rejected() {
    let text = r#"{"elements":[{"type":"revolute","name":"a","axis":[0,0,1],"colour":"red"}]}"#;
    let err = serde_json::from_str::<Chain>(text).unwrap_err();
    assert!(err.to_string().contains("colour"), "{err}");
}

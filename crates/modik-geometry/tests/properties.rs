//! Laws of the geometry crate, one per proptest, at every angle regime.
#![allow(clippy::unwrap_used)]

use modik_geometry::nalgebra::{Isometry3, Point3, Translation3, Unit, Vector3};
use modik_geometry::{
    Chain, ChainBuilder, ChainDescription, ChainElement, JointKind, Subproblem2Kind, Twist, act,
    adjoint, compose, exp, exp_so3, hat_se3, inverse, log, log_so3, subproblem1, subproblem2,
    vee_se3,
};
use modik_testkit::{ALL_REGIMES, AngleRegime, assert_pose_eq, pose, rotation, tol, twist, vector};
use proptest::prelude::*;

fn regime() -> impl Strategy<Value = AngleRegime> {
    proptest::sample::select(ALL_REGIMES.to_vec())
}

fn any_pose() -> impl Strategy<Value = Isometry3<f64>> {
    regime().prop_flat_map(pose)
}

fn twist_below_pi() -> impl Strategy<Value = Twist> {
    regime()
        .prop_filter("log is the inverse of exp only below π", |r| {
            *r != AngleRegime::NearPi
        })
        .prop_flat_map(twist)
        .prop_map(|(w, v)| Twist::new(w, v))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn composition_is_associative(a in any_pose(), b in any_pose(), c in any_pose()) {
        assert_pose_eq(&compose(&compose(&a, &b), &c), &compose(&a, &compose(&b, &c)), tol::COMPOSE);
    }

    #[test]
    fn identity_is_neutral(a in any_pose()) {
        let e = Isometry3::identity();
        assert_pose_eq(&compose(&e, &a), &a, tol::COMPOSE);
        assert_pose_eq(&compose(&a, &e), &a, tol::COMPOSE);
    }

    #[test]
    fn inverse_composes_to_identity(a in any_pose()) {
        assert_pose_eq(&compose(&a, &inverse(&a)), &Isometry3::identity(), tol::COMPOSE);
        assert_pose_eq(&compose(&inverse(&a), &a), &Isometry3::identity(), tol::COMPOSE);
    }

    #[test]
    fn action_is_compatible_with_composition(a in any_pose(), b in any_pose(), p in vector(2.0)) {
        let p = Point3::from(p);
        let lhs = act(&compose(&a, &b), &p);
        let rhs = act(&a, &act(&b, &p));
        prop_assert!((lhs - rhs).norm() <= tol::COMPOSE);
    }

    #[test]
    fn exp_log_roundtrip(a in any_pose()) {
        let back = exp(&log(&a));
        let tolerance = if a.rotation.angle() > 3.0 { tol::LOG_NEAR_PI } else { tol::EXP_LOG };
        assert_pose_eq(&back, &a, tolerance);
    }

    #[test]
    fn log_exp_roundtrip_below_pi(xi in twist_below_pi()) {
        let back = log(&exp(&xi));
        prop_assert!((back.angular - xi.angular).norm() <= tol::EXP_LOG, "{back:?} vs {xi:?}");
        prop_assert!((back.linear - xi.linear).norm() <= tol::EXP_LOG, "{back:?} vs {xi:?}");
    }

    #[test]
    fn so3_log_is_inverse_of_exp(r in regime().prop_flat_map(rotation)) {
        let back = exp_so3(&log_so3(&r));
        prop_assert!(back.angle_to(&r) <= tol::EXP_LOG);
        prop_assert!(log_so3(&r).norm() <= std::f64::consts::PI + tol::COMPOSE);
    }

    #[test]
    fn hat_vee_roundtrip(xi in twist_below_pi()) {
        let back = vee_se3(&hat_se3(&xi));
        prop_assert_eq!(back, xi);
    }

    #[test]
    fn adjoint_conjugates_exp(t in any_pose(), xi in twist_below_pi()) {
        let lhs = compose(&compose(&t, &exp(&xi)), &inverse(&t));
        let rhs = exp(&Twist::from_vector(&(adjoint(&t) * xi.to_vector())));
        assert_pose_eq(&lhs, &rhs, tol::EXP_LOG);
    }

    #[test]
    fn subproblem1_rotates_u_onto_v(
        axis in modik_testkit::unit_vector(),
        u in vector(5.0),
        theta in -3.1..3.1f64,
    ) {
        let v = exp_so3(&(axis.into_inner() * theta)) * u;
        prop_assume!((u - axis.into_inner() * axis.dot(&u)).norm() > 1e-3);
        let found = subproblem1(&axis, &u, &v).unwrap();
        let rotated = exp_so3(&(axis.into_inner() * found)) * u;
        prop_assert!((rotated - v).norm() <= tol::SUBPROBLEM, "{rotated} vs {v}");
    }

    #[test]
    fn subproblem2_both_branches_solve(
        a1 in joint_axis(),
        a2 in joint_axis(),
        p in vector(5.0),
        t1 in -3.1..3.1f64,
        t2 in -3.1..3.1f64,
    ) {
        prop_assume!(a1.cross(&a2).norm() > 0.1);
        let rot = |a: &Unit<Vector3<f64>>, t: f64| exp_so3(&(a.into_inner() * t));
        let q = rot(&a1, t1) * rot(&a2, t2) * p;
        // Away from the axes, so both subproblem-1 steps are determined.
        prop_assume!(p.cross(&a2).norm() > 1e-2 && q.cross(&a1).norm() > 1e-2);
        let s = subproblem2(&a1, &a2, &p, &q).unwrap();
        prop_assert!(s.is_exact());
        for b in s.solutions().map(|s| s.angles) {
            let got = rot(&a1, b.theta_1) * rot(&a2, b.theta_2) * p;
            prop_assert!((got - q).norm() <= tol::SUBPROBLEM * q.norm().max(1.0), "{got} vs {q}");
        }
    }

    /// Exact means exact: whenever subproblem 2 reports an exact kind, both
    /// branches map p onto q, for any p and q (most pairs have no exact
    /// rotation, since |p| ≠ |q|, and must say so).
    #[test]
    fn subproblem2_is_exact_only_when_its_branches_solve(
        a1 in joint_axis(),
        a2 in joint_axis(),
        p in vector(5.0),
        q in vector(5.0),
    ) {
        prop_assume!(a1.cross(&a2).norm() > 0.1);
        let Ok(s) = subproblem2(&a1, &a2, &p, &q) else {
            return Err(TestCaseError::reject("degenerate"));
        };
        let rot = |a: &Unit<Vector3<f64>>, t: f64| exp_so3(&(a.into_inner() * t));
        let worst = s
            .solutions()
            .iter()
            .map(|s| (rot(&a1, s.angles.theta_1) * rot(&a2, s.angles.theta_2) * p - q).norm())
            .fold(0.0, f64::max);
        if s.is_exact() {
            prop_assert!(worst <= tol::SUBPROBLEM * q.norm().max(1.0), "{s:?}: residual {worst}");
        } else {
            let Subproblem2Kind::Approximate { gamma_squared, norm_squared_gap } = s.kind() else {
                unreachable!("not exact means approximate");
            };
            prop_assert!(gamma_squared < 0.0 || norm_squared_gap != 0.0, "{s:?}");
        }
    }

    /// `smallest` and `closest_to` pick, of the two solutions, the one with
    /// the smaller magnitude (compared without `atan2`, so to rounding) and
    /// the one nearer the previous angles.
    #[test]
    fn subproblem2_picks_the_smaller_and_the_closer_branch(
        a1 in joint_axis(),
        a2 in joint_axis(),
        p in vector(5.0),
        t1 in -3.1..3.1f64,
        t2 in -3.1..3.1f64,
        previous in (-3.1..3.1f64, -3.1..3.1f64),
    ) {
        prop_assume!(a1.cross(&a2).norm() > 0.1);
        let rot = |a: &Unit<Vector3<f64>>, t: f64| exp_so3(&(a.into_inner() * t));
        let q = rot(&a1, t1) * rot(&a2, t2) * p;
        let Ok(s) = subproblem2(&a1, &a2, &p, &q) else {
            return Err(TestCaseError::reject("degenerate"));
        };
        let previous = modik_geometry::AnglePair { theta_1: previous.0, theta_2: previous.1 };
        let (smallest, closest) = (s.smallest(), s.closest_to(&previous));
        for other in s.solutions() {
            // Magnitudes that agree to rounding may be ordered either way.
            prop_assert!(smallest.angles.magnitude() <= other.angles.magnitude() + tol::COMPOSE);
            prop_assert!(closest.angles.distance(&previous) <= other.angles.distance(&previous));
            if other.branch == smallest.branch {
                prop_assert_eq!(other.angles, smallest.angles);
            }
        }
    }

    #[test]
    fn chain_jacobian_equals_finite_differences(
        q in proptest::collection::vec(joint_value(), 5),
        offsets in proptest::collection::vec(vector(0.5), 5),
        axes in proptest::collection::vec(joint_axis(), 5),
    ) {
        let chain = random_chain(&offsets, &axes);
        let jacobian = chain.jacobian(&q);
        for i in 0..q.len() {
            let mut plus = q.clone();
            let mut minus = q.clone();
            plus[i] += tol::FD_STEP;
            minus[i] -= tol::FD_STEP;
            let tp = chain.forward_kinematics(&plus);
            let tm = chain.forward_kinematics(&minus);
            let linear = (tp.translation.vector - tm.translation.vector) / (2.0 * tol::FD_STEP);
            let angular = log_so3(&(tp.rotation * tm.rotation.inverse())) / (2.0 * tol::FD_STEP);
            let column = jacobian.column(i);
            prop_assert!((column.fixed_rows::<3>(3) - linear).norm() <= tol::FINITE_DIFFERENCE);
            prop_assert!((column.fixed_rows::<3>(0) - angular).norm() <= tol::FINITE_DIFFERENCE);
        }
    }

    #[test]
    fn chain_description_roundtrips(
        offsets in proptest::collection::vec(vector(0.5), 5),
        axes in proptest::collection::vec(modik_testkit::unit_vector(), 5),
        q in proptest::collection::vec(-3.0..3.0f64, 5),
    ) {
        let chain = random_chain(&offsets, &axes);
        let json = serde_json::to_string(&chain).unwrap();
        let back: Chain = serde_json::from_str(&json).unwrap();
        assert_pose_eq(&back.forward_kinematics(&q), &chain.forward_kinematics(&q), tol::COMPOSE);
    }
}

/// A joint axis of every shape the walk and the subproblems specialise: a
/// coordinate axis of either sign, or a general unit vector.
fn joint_axis() -> impl Strategy<Value = Unit<Vector3<f64>>> {
    prop_oneof![
        (0..3usize, proptest::bool::ANY).prop_map(|(index, negative)| {
            let mut e = Vector3::zeros();
            e[index] = if negative { -1.0 } else { 1.0 };
            Unit::new_unchecked(e)
        }),
        modik_testkit::unit_vector(),
    ]
}

/// A joint value, exactly zero one time in four (the walk skips a joint at
/// zero).
fn joint_value() -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(0.0), 3 => -3.0..3.0f64]
}

/// Alternating revolute and prismatic joints behind random fixed offsets (a
/// general offset, a pure translation at joint 1 and none at joint 3, so
/// every offset shape of the walk is exercised) and a tilted tool.
fn random_chain(offsets: &[Vector3<f64>], axes: &[Unit<Vector3<f64>>]) -> Chain {
    let revolute: Vec<bool> = (0..offsets.len()).map(|i| i % 2 == 0).collect();
    let rotating: Vec<bool> = (0..offsets.len()).map(|i| i != 1).collect();
    random_chain_of_kinds(offsets, axes, &revolute, &rotating)
}

/// [`random_chain`] with joint i revolute where `revolute[i]`, prismatic
/// otherwise, and the offset before joint i rotating where `rotating[i]`
/// (a pure translation otherwise, so that chains may start without turning).
fn random_chain_of_kinds(
    offsets: &[Vector3<f64>],
    axes: &[Unit<Vector3<f64>>],
    revolute: &[bool],
    rotating: &[bool],
) -> Chain {
    let mut elements = Vec::new();
    for (i, (offset, axis)) in offsets.iter().zip(axes).enumerate() {
        if i != 3 {
            let rotation_vector_rad = if !rotating[i] {
                [0.0; 3]
            } else {
                [0.3 * i as f64, -0.2, 0.1]
            };
            elements.push(ChainElement::Fixed {
                translation_m: [offset.x, offset.y, offset.z],
                rotation_vector_rad,
            });
        }
        let axis = [axis.x, axis.y, axis.z];
        let name = format!("j{i}");
        elements.push(if revolute[i] {
            ChainElement::Revolute {
                name,
                axis,
                limits_rad: None,
            }
        } else {
            ChainElement::Prismatic {
                name,
                axis,
                limits_m: None,
            }
        });
    }
    elements.push(ChainElement::Fixed {
        translation_m: [0.1, 0.2, 0.3],
        rotation_vector_rad: [0.4, 0.0, 0.0],
    });
    Chain::try_from(ChainDescription { elements }).unwrap()
}

#[test]
fn exp_of_pure_translation_translates() {
    let xi = Twist::new(Vector3::zeros(), Vector3::new(1.0, 2.0, 3.0));
    assert_pose_eq(
        &exp(&xi),
        &Isometry3::from_parts(Translation3::new(1.0, 2.0, 3.0), Default::default()),
        0.0,
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// The specialised walk equals the defining product
    /// `Π (parent_from_joint_i · J_i(q_i)) · last_from_tool`.
    #[test]
    fn forward_kinematics_is_the_product_of_joint_motions(
        q in proptest::collection::vec(joint_value(), 5),
        offsets in proptest::collection::vec(vector(0.5), 5),
        axes in proptest::collection::vec(joint_axis(), 5),
        revolute in proptest::collection::vec(proptest::bool::ANY, 5),
        rotating in proptest::collection::vec(proptest::bool::ANY, 5),
    ) {
        // Random kinds and offset shapes: chains that start with prismatic
        // joints and translations walk their first joints without turning.
        let chain = random_chain_of_kinds(&offsets, &axes, &revolute, &rotating);
        let product = chain
            .joints()
            .iter()
            .zip(&q)
            .fold(Isometry3::identity(), |t, (j, &v)| t * j.parent_from_joint * j.motion(v))
            * chain.last_from_tool();
        assert_pose_eq(&chain.forward_kinematics(&q), &product, tol::COMPOSE);
    }

    /// A chain built element by element is the product of its elements in
    /// order: two fixed transforms before each joint, its motion, and two
    /// after the last joint (SPEC §3).
    #[test]
    fn a_built_chain_is_the_product_of_its_elements(
        q in proptest::collection::vec(joint_value(), 4),
        fixed in proptest::collection::vec((regime().prop_flat_map(rotation), vector(0.5)), 10),
        axes in proptest::collection::vec(joint_axis(), 4),
        revolute in proptest::collection::vec(proptest::bool::ANY, 4),
    ) {
        let fixed: Vec<Isometry3<f64>> = fixed
            .into_iter()
            .map(|(r, t)| Isometry3::from_parts(Translation3::from(t), r))
            .collect();
        let mut builder = ChainBuilder::new();
        let mut product = Isometry3::identity();
        for (i, axis) in axes.iter().enumerate() {
            let kind = if revolute[i] { JointKind::Revolute } else { JointKind::Prismatic };
            builder.fixed(&fixed[2 * i]).fixed(&fixed[2 * i + 1]);
            builder.joint(format!("j{i}"), kind, *axis, None);
            prop_assert_eq!(builder.joint_count(), i + 1);
            let motion = builder.clone().build().unwrap().joints()[i].motion(q[i]);
            product = product * fixed[2 * i] * fixed[2 * i + 1] * motion;
        }
        builder.fixed(&fixed[8]).fixed(&fixed[9]);
        product = product * fixed[8] * fixed[9];
        let chain = builder.build().unwrap();
        assert_pose_eq(&chain.forward_kinematics(&q), &product, tol::COMPOSE);
    }

    /// Each Jacobian column's linear part lies in the directions its
    /// joint's motion moves a point: `P_i v_i = v_i` with
    /// `P_i = motion_directions(w_i)` (SPEC §6).
    #[test]
    fn jacobian_columns_move_the_tool_in_their_joints_directions(
        q in proptest::collection::vec(joint_value(), 5),
        offsets in proptest::collection::vec(vector(0.5), 5),
        axes in proptest::collection::vec(joint_axis(), 5),
        revolute in proptest::collection::vec(proptest::bool::ANY, 5),
        rotating in proptest::collection::vec(proptest::bool::ANY, 5),
    ) {
        let chain = random_chain_of_kinds(&offsets, &axes, &revolute, &rotating);
        let jacobian = chain.jacobian(&q);
        let mut frames = vec![Isometry3::identity(); chain.dof()];
        chain.joint_frames_into(&q, &mut frames);
        for (i, joint) in chain.joints().iter().enumerate() {
            let linear: Vector3<f64> = jacobian.column(i).fixed_rows::<3>(3).into_owned();
            let directions = joint.kind.motion_directions(&chain.world_axis(i, &frames[i]));
            prop_assert!((directions * linear - linear).norm() <= tol::COMPOSE);
        }
    }
}

/// Every kind either turns its frame or moves its origin, never both; its
/// name is the one chain files write, and its period and displacement say
/// the same as `rotates()`.
#[test]
fn each_joint_kind_rotates_or_translates() {
    assert_eq!(JointKind::ALL.len(), 2);
    for kind in JointKind::ALL {
        assert_ne!(kind.rotates(), kind.translates(), "{kind:?}");
        assert_eq!(
            serde_json::to_string(&kind).unwrap(),
            format!("\"{}\"", kind.name())
        );
        assert_eq!(kind.period().is_some(), kind.rotates(), "{kind:?}");
        assert_eq!(
            kind.origin_displacement_m(-0.5) == 0.0,
            kind.rotates(),
            "{kind:?}"
        );
    }
}

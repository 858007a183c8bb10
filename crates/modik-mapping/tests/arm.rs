//! The built-in arm and chain files.

#![allow(clippy::unwrap_used)]

use modik_geometry::{JointKind, reach_bound_after_m, reach_bound_m};
use modik_mapping::nalgebra::Vector3;
use modik_mapping::{
    FileFormat, PAPER_ARM_Y_JOINTS, PAPER_ARM_Z_JOINTS, chain_from_json, chain_from_toml,
    load_chain, paper_arm, paper_arm_description,
};
use modik_testkit::{SeededRng, tol};

#[test]
fn paper_arm_tool_is_at_the_stated_home_position() {
    let home = paper_arm().forward_kinematics(&[0.0; 6]);
    assert!((home.translation.vector - Vector3::new(1.0, 0.0, 0.3)).norm() <= tol::COMPOSE);
}

#[test]
fn example_arm_file_loads_as_the_built_in_arm() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("arms/paper-arm.toml");
    assert_eq!(load_chain(&path).unwrap(), paper_arm());
}

#[test]
fn file_format_is_the_extension_in_any_case() {
    let of = |name: &str| FileFormat::of(std::path::Path::new(name));
    assert_eq!(of("arms/a.toml"), Some(FileFormat::Toml));
    assert_eq!(of("a.TOML"), Some(FileFormat::Toml));
    assert_eq!(of("a.Json"), Some(FileFormat::Json));
    assert_eq!(of("a.yaml"), None);
    assert_eq!(of("toml"), None);
    assert_eq!(of("a.toml.bak"), None);
}

#[test]
fn arm_round_trips_through_toml_and_json() {
    let arm = paper_arm();
    let toml_text = toml::to_string(&paper_arm_description()).unwrap();
    assert_eq!(chain_from_toml(&toml_text).unwrap(), arm);
    let json_text = serde_json::to_string(&arm).unwrap();
    assert_eq!(chain_from_json(&json_text).unwrap(), arm);
}

#[test]
fn angle_sum_joint_sets_are_the_arms_z_and_y_joints() {
    let arm = paper_arm();
    for (set, axis) in [
        (PAPER_ARM_Z_JOINTS, Vector3::z()),
        (PAPER_ARM_Y_JOINTS, Vector3::y()),
    ] {
        for i in set {
            let joint = &arm.joints()[i];
            assert_eq!(joint.kind, JointKind::Revolute);
            assert_eq!(joint.axis.into_inner(), axis, "joint {i}");
        }
    }
    let mut all: Vec<usize> = PAPER_ARM_Z_JOINTS
        .iter()
        .chain(&PAPER_ARM_Y_JOINTS)
        .copied()
        .collect();
    all.sort_unstable();
    assert_eq!(all, (0..6).collect::<Vec<_>>());
}

#[test]
fn reach_bound_is_the_sum_of_the_link_lengths_and_unbounded_for_free_slides() {
    let bound = reach_bound_m(&paper_arm()).unwrap();
    assert_eq!(bound.centre_m.coords, Vector3::zeros());
    assert!((bound.radius_m - 1.3).abs() <= tol::COMPOSE);
    let slide = chain_from_toml(
        "[[elements]]\ntype = \"prismatic\"\nname = \"s\"\naxis = [1.0, 0.0, 0.0]\n",
    )
    .unwrap();
    assert_eq!(reach_bound_m(&slide), None);
    let limited = chain_from_toml(
        "[[elements]]\ntype = \"fixed\"\ntranslation_m = [0.0, 0.0, 2.0]\n\n[[elements]]\ntype = \"prismatic\"\nname = \"s\"\naxis = [1.0, 0.0, 0.0]\nlimits_m = [-0.5, 0.25]\n\n[[elements]]\ntype = \"fixed\"\ntranslation_m = [0.0, 0.1, 0.0]\n",
    )
    .unwrap();
    let bound = reach_bound_m(&limited).unwrap();
    assert_eq!(bound.centre_m.coords, Vector3::new(0.0, 0.0, 2.0));
    assert!((bound.radius_m - 0.6).abs() <= tol::COMPOSE);
}

/// The reach sphere after a joint holds the tool, seen from that joint's
/// frame, at every joint value: the paper's arm (revolute joints and fixed
/// links) and a chain of limited slides between rotations, 200 random joint
/// vectors within the ranges each.
#[test]
fn reach_bound_after_a_joint_holds_the_tool_seen_from_its_frame() {
    let mixed = chain_from_toml(concat!(
        "[[elements]]\ntype = \"revolute\"\nname = \"a\"\naxis = [0.0, 0.0, 1.0]\n\n",
        "[[elements]]\ntype = \"fixed\"\ntranslation_m = [0.3, 0.0, 0.1]\n\n",
        "[[elements]]\ntype = \"prismatic\"\nname = \"s\"\naxis = [1.0, 0.0, 0.0]\nlimits_m = [-0.5, 0.25]\n\n",
        "[[elements]]\ntype = \"revolute\"\nname = \"b\"\naxis = [0.0, 1.0, 0.0]\n\n",
        "[[elements]]\ntype = \"fixed\"\ntranslation_m = [0.0, 0.2, 0.0]\n\n",
        "[[elements]]\ntype = \"prismatic\"\nname = \"t\"\naxis = [0.0, 0.0, 1.0]\nlimits_m = [0.0, 0.4]\n\n",
        "[[elements]]\ntype = \"fixed\"\ntranslation_m = [0.05, 0.0, 0.0]\n",
    ))
    .unwrap();
    let mut rng = SeededRng::new(13);
    for chain in [paper_arm(), mixed] {
        let dof = chain.dof();
        let mut frames = vec![modik_geometry::Pose::identity(); dof];
        for _ in 0..200 {
            let q: Vec<f64> = chain
                .joints()
                .iter()
                .map(|joint| match joint.limits {
                    Some(l) => l.lower + 0.5 * (rng.uniform() + 1.0) * (l.upper - l.lower),
                    None => 4.0 * rng.uniform(),
                })
                .collect();
            let tool = chain.joint_frames_into(&q, &mut frames).translation.vector;
            for (j, frame) in frames.iter().enumerate() {
                let bound = reach_bound_after_m(&chain, j).unwrap();
                let seen = frame.inverse_transform_point(&tool.into());
                assert!(
                    bound.distance_m(&seen) <= bound.radius_m + tol::COMPOSE,
                    "joint {j}: {} > {}",
                    bound.distance_m(&seen),
                    bound.radius_m
                );
            }
        }
    }
}

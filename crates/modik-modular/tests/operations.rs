//! Reference operation counts of the paper's dense formulation (SPEC §4,
//! Table 4).
#![allow(clippy::unwrap_used, missing_docs)]

use modik_geometry::JointKind;
use modik_modular::{Catalog, ModularRobot, ReferenceOperations};

#[test]
fn counts_depend_on_the_modules_not_their_order() {
    let catalog = Catalog::simple_robot();
    let reference = ReferenceOperations::count();
    let mut by_set = std::collections::HashMap::new();
    for configuration in catalog.configurations() {
        let robot = ModularRobot::new(&catalog, &configuration).unwrap();
        let ops = reference.step(robot.chain().joints().iter().map(|j| j.kind));
        let mut set = configuration.indices().to_vec();
        set.sort_unstable();
        let previous = by_set.insert(set, ops);
        assert!(previous.is_none_or(|o| o == ops), "{configuration:?}");
        assert_eq!(ops.total, ops.ik_step + ops.forward_kinematics);
    }
}

/// Each joint after the first adds one dense 4 × 4 product (64
/// multiplications, 48 additions); the tool point costs a 4 × 4 matrix times
/// a vector (16, 12); only revolute joints call `sin_cos`.
#[test]
fn every_joint_adds_one_dense_product() {
    let reference = ReferenceOperations::count();
    for kinds in [
        vec![JointKind::Prismatic],
        vec![JointKind::Prismatic, JointKind::Revolute],
        vec![
            JointKind::Revolute,
            JointKind::Revolute,
            JointKind::Prismatic,
        ],
    ] {
        let revolute = kinds.iter().filter(|k| k.rotates()).count() as u64;
        let later = kinds.len() as u64 - 1;
        let fk = reference.step(kinds).forward_kinematics;
        assert_eq!(fk.multiplications, 64 * later + 16);
        assert_eq!(fk.additions, 48 * later + 12);
        assert_eq!(fk.trigonometric, revolute);
    }
}

//! Operation counts (SPEC §4, Table 4).
#![allow(clippy::unwrap_used, missing_docs)]

use modik_geometry::nalgebra::Point3;
use modik_modular::{Catalog, ModularRobot, SimpleIkSettings, count_step_operations};

#[test]
fn counts_depend_on_the_modules_not_their_order() {
    let catalog = Catalog::simple_robot();
    let (p, q) = (Point3::new(0.5, 0.866, 0.3), Point3::new(0.49, 0.87, 0.31));
    let mut by_set = std::collections::HashMap::new();
    for configuration in catalog.configurations() {
        let robot = ModularRobot::new(&catalog, &configuration).unwrap();
        let ops = count_step_operations(
            &robot,
            &p,
            &q,
            &vec![0.01; robot.dof()],
            &SimpleIkSettings::paper(),
        );
        let mut set = configuration.indices().to_vec();
        set.sort_unstable();
        let previous = by_set.insert(set, ops);
        assert!(previous.is_none_or(|o| o == ops), "{configuration:?}");
        assert_eq!(
            ops.total.arithmetic(),
            ops.ik_step.arithmetic() + ops.forward_kinematics.arithmetic()
        );
    }
}

#[test]
fn every_module_adds_to_the_chain_and_the_ik_step_is_shared() {
    let catalog = Catalog::simple_robot();
    let (p, q) = (Point3::new(0.5, 0.866, 0.3), Point3::new(0.49, 0.87, 0.31));
    let count = |label: &str| {
        let configuration = modik_modular::Configuration::parse(&catalog, label).unwrap();
        let robot = ModularRobot::new(&catalog, &configuration).unwrap();
        count_step_operations(
            &robot,
            &p,
            &q,
            &vec![0.01; robot.dof()],
            &SimpleIkSettings::paper(),
        )
    };
    let (one, two, four) = (count("(1)"), count("(12)"), count("(1234)"));
    assert_eq!(one.ik_step, four.ik_step);
    assert!(one.forward_kinematics.arithmetic() < two.forward_kinematics.arithmetic());
    assert!(two.forward_kinematics.arithmetic() < four.forward_kinematics.arithmetic());
    // Only revolute joints call sin_cos; the rotary module has two.
    assert_eq!(count("(4)").forward_kinematics.trigonometric, 2);
    assert_eq!(two.forward_kinematics.trigonometric, 0);
}

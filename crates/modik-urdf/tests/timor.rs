//! A Timor assembly written as URDF and read back is the assembly's chain:
//! the frames folded into chain joints against the same frames as URDF
//! links and joints, read by the importer.
#![allow(clippy::unwrap_used, missing_docs)]

use std::sync::LazyLock;

use modik_testkit::{assert_pose_eq, tol};
use modik_timor::{Assembly, Database, Science2019, Science2019Options};
use modik_urdf::{TIMOR_WORLD_LINK, chain_from_urdf, export_timor, export_timor_string};
use proptest::prelude::*;

fn database(name: &str) -> Database {
    Database::from_path(format!(
        "{}/../modik-timor/tests/data/timor/{name}/modules.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

static IMPROV: LazyLock<Database> = LazyLock::new(|| database("IMPROV"));
static PRIMITIVES: LazyLock<Database> = LazyLock::new(|| database("geometric_primitive_modules"));

#[test]
fn links_carry_the_bodies_mass() {
    let db = &*IMPROV;
    let assembly = Assembly::from_ids(db, &["1", "21", "4", "21", "5", "23", "101"]).unwrap();
    let robot = export_timor(db, &assembly);
    assert_eq!(robot.name, "1-21-4-21-5-23-101");
    assert_eq!(robot.links.len(), assembly.frames(db).len() + 1);
    assert_eq!(robot.links[0].name, TIMOR_WORLD_LINK);
    let mass: f64 = robot.links.iter().map(|l| l.inertial.mass.value).sum();
    let expected: f64 = assembly
        .modules()
        .iter()
        .flat_map(|&m| &db.modules()[m].bodies)
        .map(|b| b.mass_kg)
        .sum();
    // The same masses summed in the same order.
    assert_eq!(mass, expected);
    let moving: Vec<&str> = robot
        .joints
        .iter()
        .filter(|j| j.joint_type == urdf_rs::JointType::Revolute)
        .map(|j| j.name.as_str())
        .collect();
    assert_eq!(
        moving,
        [
            "21.21_joint_1",
            "21.21_joint_2",
            "21-1.21_joint_1",
            "21-1.21_joint_2",
            "23.23_joint_1",
            "23.23_joint_2"
        ]
    );
    let first = robot
        .joints
        .iter()
        .find(|j| j.name == "21.21_joint_1")
        .unwrap();
    assert_eq!(first.limit.upper, 2.9671);
    assert_eq!(first.limit.effort, 75.504);
    assert_eq!(first.limit.velocity, 1.2566);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Export then import keeps the forward kinematics at random joint
    /// values within the limits, to 1e-12 (the URDF's decimal text and
    /// roll–pitch–yaw angles round trip to a few ulp per transform).
    #[test]
    fn export_then_import_keeps_the_forward_kinematics(
        improv in any::<bool>(),
        dof in 1usize..=6,
        pick in any::<u64>(),
        fractions in proptest::collection::vec(0.0f64..=1.0, 6),
    ) {
        let db: &Database = if improv { &IMPROV } else { &PRIMITIVES };
        let dof = if improv { 2 * dof.div_ceil(2) } else { dof.min(3) };
        let space = Science2019::new(db, Science2019Options::exactly(dof)).unwrap();
        let index = u128::from(pick) % space.count();
        let assembly = space.get(index).unwrap();
        let original = assembly.chain(db).unwrap();
        let text = export_timor_string(db, &assembly).unwrap();
        let imported = chain_from_urdf(&text, Some(TIMOR_WORLD_LINK), None).unwrap();
        prop_assert_eq!(imported.dof(), original.dof());
        for (a, b) in imported.joints().iter().zip(original.joints()) {
            prop_assert_eq!(&a.name, &b.name);
            prop_assert_eq!(a.kind, b.kind);
            prop_assert_eq!(a.limits, b.limits);
        }
        let q: Vec<f64> = original
            .joints()
            .iter()
            .zip(&fractions)
            .map(|(j, f)| {
                let l = j.limits.unwrap();
                l.lower + f * l.span()
            })
            .collect();
        assert_pose_eq(
            &imported.forward_kinematics(&q),
            &original.forward_kinematics(&q),
            tol::FK_ROUND_TRIP,
        );
    }
}

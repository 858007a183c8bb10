//! URDF out and in: the exported robot's structure, the round trip's forward
//! kinematics, every import error, and a UR5 written from its DH parameters.
#![allow(clippy::unwrap_used, missing_docs)]

use modik_geometry::nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use modik_geometry::{Chain, JointKind, Pose};
use modik_modular::{
    Catalog, CatalogDescription, Configuration, ModularRobot, ModuleDescription, SlotDescription,
};
use modik_testkit::tol;
use modik_urdf::{Error, PRISMATIC_UNLIMITED_M, chain_from_urdf, export_string, urdf_name};
use proptest::prelude::*;

/// The largest difference between the FK of two chains at `q`.
fn fk_gap(a: &Chain, b: &Chain, q: &[f64]) -> f64 {
    let (ta, tb) = (a.forward_kinematics(q), b.forward_kinematics(q));
    let dt = (ta.translation.vector - tb.translation.vector).amax();
    let dr = (ta.rotation.to_rotation_matrix().matrix()
        - tb.rotation.to_rotation_matrix().matrix())
    .amax();
    dt.max(dr)
}

#[test]
fn the_simple_robot_exports_named_joints_and_a_tool_link() {
    let catalog = Catalog::simple_robot();
    let configuration = Configuration::parse(&catalog, "1234").unwrap();
    let text = export_string(&catalog, &configuration).unwrap();
    assert!(!text.contains("version="), "{text}");
    let robot = modik_urdf::urdf_rs::read_from_string(&text).unwrap();
    let joints: Vec<(&str, String)> = robot
        .joints
        .iter()
        .map(|j| (j.name.as_str(), format!("{:?}", j.joint_type)))
        .collect();
    assert_eq!(
        joints,
        [
            ("1.d_x", "Prismatic"),
            ("2.d_y", "Prismatic"),
            ("3.d_z", "Prismatic"),
            ("4.theta_z", "Continuous"),
            ("4.theta_x", "Continuous"),
            ("tool", "Fixed"),
        ]
        .map(|(n, t)| (n, t.to_owned()))
    );
    // The 2-DOF rotary module: two joints with a massless link between.
    let links: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(links, ["base", "1", "2", "3", "4.theta_z", "4", "tool"]);
    // Unlimited slides get the largest length as limits (URDF needs some).
    let slide = &robot.joints[0].limit;
    assert_eq!(
        (slide.lower, slide.upper),
        (-PRISMATIC_UNLIMITED_M, PRISMATIC_UNLIMITED_M)
    );
}

#[test]
fn mass_properties_and_ranges_are_written() {
    let catalog = Catalog::three_stage_robot();
    let configuration = Configuration::parse(&catalog, "1-2-3").unwrap();
    let robot =
        modik_urdf::urdf_rs::read_from_string(&export_string(&catalog, &configuration).unwrap())
            .unwrap();
    for module in catalog.modules() {
        let link = robot
            .links
            .iter()
            .find(|l| l.name == module.label())
            .unwrap();
        assert_eq!(link.inertial.mass.value, module.mass_kg());
        assert_eq!(link.inertial.inertia.ixx, module.inertia_kg_m2()[(0, 0)]);
        assert_eq!(
            link.inertial.origin.xyz.0,
            <[f64; 3]>::from(*module.centre_of_mass_m())
        );
    }
    let robot_chain = ModularRobot::new(&catalog, &configuration).unwrap();
    for joint in robot_chain.chain().joints() {
        let written = robot.joints.iter().find(|j| j.name == joint.name).unwrap();
        let limits = joint.limits.unwrap();
        assert_eq!(
            (written.limit.lower, written.limit.upper),
            (limits.lower, limits.upper)
        );
    }
}

/// Labels the catalog reader accepts that an export's own names or XML
/// could collide with: the reserved link names, a label that is another
/// module's end-effector or intermediate link, the escape character, XML's
/// markup characters, control characters XML 1.0 cannot hold, and
/// noncharacters.
const HOSTILE_LABELS: [&str; 14] = [
    "base",
    "tool",
    "slot1",
    "1",
    "1.end_effector",
    "4",
    "4.theta_z",
    "a\u{1b}b",
    "nul\0",
    "100%",
    "%1B",
    "<&\"'>",
    "\u{7f}\u{9f}",
    "\u{fffe}\u{ffff}",
];

/// A module of `kind` labelled `label`, its joints limited or not, with an
/// end-effector offset (so that it gets an end-effector link).
fn labelled(label: &str, kind: &str, limited: bool) -> ModuleDescription {
    let (axes, dof) = match kind {
        "rotary_zx" => (None, 2),
        _ => (Some(vec![[0.0, 0.0, 1.0]]), 1),
    };
    ModuleDescription {
        label: label.to_owned(),
        kind: kind.to_owned(),
        axes,
        ranges: limited.then(|| vec![[-1.0, 1.0]; dof]),
        mass_kg: 1.0,
        inertia_kg_m2: [[0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]],
        centre_of_mass_m: [0.0, 0.0, 0.1],
        end_effector_m: [0.1, 0.0, 0.2],
    }
}

/// Every hostile label in one configuration, on slots that are not the
/// identity (so that the export writes its `slotN` links).
fn hostile_pool() -> Catalog {
    let kinds = ["prismatic", "revolute", "rotary_zx"];
    let modules = HOSTILE_LABELS
        .iter()
        .enumerate()
        .map(|(i, label)| {
            let kind = if *label == "4" {
                "rotary_zx"
            } else {
                kinds[i % 3]
            };
            labelled(label, kind, i % 2 == 0)
        })
        .collect();
    let slots = (0..HOSTILE_LABELS.len())
        .map(|i| SlotDescription {
            translation_m: [0.0, 0.05 * i as f64, 0.1],
            rotation_vector_rad: [0.1, 0.0, 0.0],
        })
        .collect();
    Catalog::from_description(CatalogDescription {
        name: "hostile".into(),
        slots,
        modules,
    })
    .unwrap()
}

/// Every label the catalog reader accepts is exported under names that
/// are unique and XML 1.0 can hold: modik's own reader reads the robot
/// back with the configuration's forward kinematics, its joints named by
/// `urdf_name` of modik's names.
#[test]
fn every_label_the_catalog_accepts_reads_back_after_export() {
    let catalog = hostile_pool();
    let configuration = Configuration::new(&catalog, (0..catalog.len()).collect()).unwrap();
    let original = ModularRobot::new(&catalog, &configuration).unwrap();
    let text = export_string(&catalog, &configuration).unwrap();
    let imported = chain_from_urdf(&text, None, None).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let names: Vec<&str> = imported.joints().iter().map(|j| j.name.as_str()).collect();
    let expected: Vec<String> = original
        .chain()
        .joints()
        .iter()
        .map(|j| urdf_name(&j.name).into_owned())
        .collect();
    assert_eq!(names, expected);
    let mut rng = modik_testkit::SeededRng::new(7);
    for _ in 0..8 {
        let q: Vec<f64> = (0..imported.dof()).map(|_| rng.uniform()).collect();
        let gap = fk_gap(&imported, original.chain(), &q);
        assert!(gap < tol::FK_ROUND_TRIP, "{gap:e}");
    }
    // Each one alone, as the last module: its link and the tool's.
    for index in 0..catalog.len() {
        let configuration = Configuration::new(&catalog, vec![index]).unwrap();
        let text = export_string(&catalog, &configuration).unwrap();
        chain_from_urdf(&text, None, Some("tool")).unwrap_or_else(|e| panic!("{e}\n{text}"));
    }
}

/// The names an export writes: XML 1.0's forbidden characters and `%`
/// percent-encoded (RFC 3986, of their UTF-8 bytes), everything else as
/// it is, so that distinct names stay distinct.
#[test]
fn urdf_names_percent_encode_what_xml_cannot_hold_and_the_percent_sign() {
    assert_eq!(urdf_name("4.theta_z"), "4.theta_z");
    assert_eq!(urdf_name("<&\"'>"), "<&\"'>");
    assert_eq!(urdf_name("a\u{1b}b"), "a%1Bb");
    assert_eq!(urdf_name("nul\0"), "nul%00");
    assert_eq!(urdf_name("100%"), "100%25");
    assert_eq!(urdf_name("%1B"), "%251B");
    assert_eq!(urdf_name("\u{85}"), "%C2%85");
    assert_eq!(urdf_name("\u{fffe}"), "%EF%BF%BE");
    assert_ne!(urdf_name("a\u{1b}b"), urdf_name("a%1Bb"));
}

fn module() -> impl Strategy<Value = ModuleDescription> {
    let axis = prop::array::uniform3(-1.0..1.0f64)
        .prop_filter("a direction", |a| Vector3::from(*a).norm() > 0.2);
    (
        prop::sample::select(vec!["prismatic", "revolute", "rotary_zx"]),
        prop::collection::vec(axis, 1..=2),
        prop::array::uniform3(-0.3..0.3f64),
        prop::option::of(0.1..2.0f64),
        1.0..9.0f64,
    )
        .prop_map(|(kind, axes, offset, range, mass_kg)| {
            let dof = if kind == "rotary_zx" { 2 } else { axes.len() };
            ModuleDescription {
                label: String::new(),
                kind: kind.into(),
                axes: (kind != "rotary_zx").then_some(axes),
                ranges: range.map(|r| vec![[-r, r]; dof]),
                mass_kg,
                inertia_kg_m2: [[0.1, 0.0, 0.0], [0.0, 0.2, 0.0], [0.0, 0.0, 0.3]],
                centre_of_mass_m: offset,
                end_effector_m: [offset[2], offset[0], offset[1]],
            }
        })
}

/// A random pool of 1–4 modules with random slots, labelled `m0`, `m1`, …
/// or by hostile labels, and a random ordering of a random subset of it.
fn configured_pool() -> impl Strategy<Value = (Catalog, Vec<usize>)> {
    let slot = (
        prop::array::uniform3(-0.5..0.5f64),
        prop::array::uniform3(-2.0..2.0f64),
    )
        .prop_map(|(translation_m, rotation_vector_rad)| SlotDescription {
            translation_m,
            rotation_vector_rad,
        });
    (1..=4usize)
        .prop_flat_map(move |n| {
            (
                prop::collection::vec(module(), n),
                prop::collection::vec(slot.clone(), 0..=n),
                Just((0..n).collect::<Vec<usize>>()).prop_shuffle(),
                1..=n,
                Just(HOSTILE_LABELS.to_vec()).prop_shuffle(),
                any::<bool>(),
            )
        })
        .prop_map(|(modules, slots, order, length, labels, hostile)| {
            let modules = modules
                .into_iter()
                .enumerate()
                .map(|(i, m)| ModuleDescription {
                    label: if hostile {
                        labels[i].to_owned()
                    } else {
                        format!("m{i}")
                    },
                    ..m
                })
                .collect();
            let description = CatalogDescription {
                name: "random".into(),
                slots,
                modules,
            };
            (
                Catalog::from_description(description).unwrap(),
                order[..length].to_vec(),
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Export then import is the configuration's chain: FK equal at random
    /// q to 1e-12 (rpy angles and decimal text round trip to a few ulp; the
    /// chain composes at most a dozen transforms of unit scale).
    #[test]
    fn export_then_import_keeps_the_forward_kinematics(
        (catalog, indices) in configured_pool(),
        seed in any::<u64>(),
    ) {
        let configuration = Configuration::new(&catalog, indices).unwrap();
        let original = ModularRobot::new(&catalog, &configuration).unwrap();
        let text = export_string(&catalog, &configuration).unwrap();
        let imported = chain_from_urdf(&text, None, None).unwrap();
        prop_assert_eq!(imported.dof(), original.chain().dof());
        for (a, b) in imported.joints().iter().zip(original.chain().joints()) {
            prop_assert_eq!(&a.name, &urdf_name(&b.name));
            prop_assert_eq!(a.kind, b.kind);
        }
        let mut rng = modik_testkit::SeededRng::new(seed);
        for _ in 0..8 {
            let q: Vec<f64> = (0..imported.dof()).map(|_| 4.0 * rng.uniform() - 2.0).collect();
            let gap = fk_gap(&imported, original.chain(), &q);
            prop_assert!(gap < tol::FK_ROUND_TRIP, "{gap:e}");
        }
    }
}

const TWO_LINKS: &str = r#"<robot name="r">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="revolute">
    <parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="0" velocity="0"/>
  </joint>
  <joint name="j2" type="JOINT2">
    <origin xyz="0.5 0 0"/>
    <parent link="b"/><child link="c"/><axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="0" velocity="0"/>
  </joint>
</robot>"#;

fn two_links(second: &str) -> String {
    TWO_LINKS.replace("JOINT2", second)
}

#[test]
fn a_urdf_chain_reads_its_joints_origins_and_limits() {
    let chain = chain_from_urdf(&two_links("prismatic"), None, None).unwrap();
    assert_eq!(chain.dof(), 2);
    assert_eq!(chain.joints()[1].kind, JointKind::Prismatic);
    assert_eq!(chain.joints()[1].limits.unwrap().upper, 0.5);
    let tool = chain.forward_kinematics(&[std::f64::consts::FRAC_PI_2, 0.25]);
    let expected = Vector3::new(0.0, 0.5, 0.0) + Vector3::new(-0.25, 0.0, 0.0);
    assert!((tool.translation.vector - expected).amax() < 1e-15);
    // A tip above the last joint cuts the chain there.
    assert_eq!(
        chain_from_urdf(&two_links("prismatic"), None, Some("b"))
            .unwrap()
            .dof(),
        1
    );
    assert_eq!(
        chain_from_urdf(&two_links("prismatic"), Some("b"), None)
            .unwrap()
            .dof(),
        1
    );
}

#[test]
fn unsupported_elements_are_errors_naming_them() {
    let message = |text: &str, base, tip| chain_from_urdf(text, base, tip).unwrap_err().to_string();
    for kind in ["floating", "planar"] {
        assert_eq!(
            message(&two_links(kind), None, None),
            format!(
                "joint 'j2' is {kind}: modik reads revolute, continuous, prismatic and fixed joints"
            )
        );
    }
    let mimic = two_links("revolute").replace(
        r#"<axis xyz="0 1 0"/>"#,
        r#"<axis xyz="0 1 0"/><mimic joint="j1" multiplier="2"/>"#,
    );
    assert_eq!(
        message(&mimic, None, None),
        "joint 'j2' mimics 'j1': modik's chains have independent joints"
    );
    let branch = two_links("revolute").replace(
        "</robot>",
        r#"<link name="d"/><joint name="j3" type="fixed"><parent link="b"/><child link="d"/></joint></robot>"#,
    );
    assert_eq!(
        message(&branch, None, None),
        "link 'b' branches into c, d: choose the tip with --tip"
    );
    assert_eq!(chain_from_urdf(&branch, None, Some("d")).unwrap().dof(), 1);
    assert!(
        message(&branch, None, Some("e"))
            .starts_with("the robot has no link 'e' (its links: a, b, c, d)")
    );
    assert_eq!(
        message(&branch, Some("c"), Some("d")),
        "link 'd' is not below link 'c'"
    );
    let no_limit = two_links("revolute").replace(
        r#"<limit lower="-0.5" upper="0.5" effort="0" velocity="0"/>"#,
        "",
    );
    assert!(message(&no_limit, None, None).starts_with("joint 'j2' has limits [0, 0]"));
    let zero_axis =
        two_links("revolute").replace(r#"<axis xyz="0 1 0"/>"#, r#"<axis xyz="0 0 0"/>"#);
    assert!(matches!(
        chain_from_urdf(&zero_axis, None, None),
        Err(Error::BadAxis { .. })
    ));
    assert!(matches!(
        chain_from_urdf("<robot", None, None),
        Err(Error::Parse(_))
    ));
}

/// The UR5's published standard DH parameters (Universal Robots):
/// `T_i = R_z(θ_i) T_z(d_i) T_x(a_i) R_x(α_i)`.
const UR5_DH: [(f64, f64, f64); 6] = [
    (0.089159, 0.0, std::f64::consts::FRAC_PI_2),
    (0.0, -0.425, 0.0),
    (0.0, -0.39225, 0.0),
    (0.10915, 0.0, std::f64::consts::FRAC_PI_2),
    (0.09465, 0.0, -std::f64::consts::FRAC_PI_2),
    (0.0823, 0.0, 0.0),
];

/// `ur5.urdf`, written from [`UR5_DH`] (the comment in the file says how).
const UR5: &str = include_str!("ur5.urdf");

fn dh_fk(q: &[f64]) -> Pose {
    UR5_DH
        .iter()
        .zip(q)
        .fold(Isometry3::identity(), |t, (&(d, a, alpha), &theta)| {
            t * Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_euler_angles(0.0, 0.0, theta),
            ) * Isometry3::from_parts(
                Translation3::new(a, 0.0, d),
                UnitQuaternion::from_euler_angles(alpha, 0.0, 0.0),
            )
        })
}

#[test]
fn a_ur5_from_its_dh_table_has_the_dh_forward_kinematics() {
    let chain = chain_from_urdf(UR5, None, None).unwrap();
    assert_eq!(chain.dof(), 6);
    let mut rng = modik_testkit::SeededRng::new(5);
    for _ in 0..100 {
        let q: Vec<f64> = (0..6).map(|_| 6.0 * rng.uniform() - 3.0).collect();
        let (urdf, dh) = (chain.forward_kinematics(&q), dh_fk(&q));
        let gap = (urdf.translation.vector - dh.translation.vector)
            .amax()
            .max(
                (urdf.rotation.to_rotation_matrix().matrix()
                    - dh.rotation.to_rotation_matrix().matrix())
                .amax(),
            );
        assert!(gap < tol::FK_ROUND_TRIP, "{gap:e} at {q:?}");
    }
}

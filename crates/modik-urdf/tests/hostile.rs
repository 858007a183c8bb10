//! URDF files built to break the reader: deep nesting, cycles, a very large
//! robot, and numbers that urdf-rs alone reads as something else. Each is an
//! error naming the joint or link (or a linear-time load), never a crash, a
//! hang or an exhausted memory.
#![allow(clippy::unwrap_used, missing_docs)]

use modik_urdf::{Error, MAX_URDF_DEPTH, chain_from_urdf};

/// Two revolute joints a → b → c, the second's origin `ORIGIN`.
const TWO_JOINTS: &str = r#"<robot name="r" VERSION>
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="revolute">
    <parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="0" velocity="0"/>
  </joint>
  <joint name="j2" type="revolute">
    <origin ORIGIN/>
    <parent link="b"/><child link="c"/><axis xyz="0 1 0"/>
    LIMIT
  </joint>
</robot>"#;

const LIMIT: &str = r#"<limit lower="-0.5" upper="0.5" effort="0" velocity="0"/>"#;

fn robot(version: &str, origin: &str, limit: &str) -> String {
    TWO_JOINTS
        .replace("VERSION", version)
        .replace("ORIGIN", origin)
        .replace("LIMIT", limit)
}

fn message(text: &str, base: Option<&str>, tip: Option<&str>) -> String {
    chain_from_urdf(text, base, tip).unwrap_err().to_string()
}

#[test]
fn a_urdf_nested_12000_levels_deep_is_refused_naming_the_depth() {
    // 85 KB that overflowed the stack in urdf-rs's recursive XML reader.
    let depth = 12_000;
    let text = format!(
        r#"<robot name="r"><link name="a">{}{}</link></robot>"#,
        "<x>".repeat(depth),
        "</x>".repeat(depth)
    );
    let error = chain_from_urdf(&text, None, None).unwrap_err();
    assert!(
        matches!(
            error,
            Error::TooDeep {
                max: MAX_URDF_DEPTH,
                line: 1
            }
        ),
        "{error}"
    );
    assert!(
        error.to_string().contains("deeper than 100 elements"),
        "{error}"
    );
    // A nesting within the bound is read.
    let shallow = format!(
        r#"<robot name="r"><link name="a"><gazebo>{}{}</gazebo></link></robot>"#,
        "<x>".repeat(MAX_URDF_DEPTH - 4),
        "</x>".repeat(MAX_URDF_DEPTH - 4)
    );
    assert_eq!(chain_from_urdf(&shallow, None, None).unwrap().dof(), 0);
}

/// Root `r` with one joint to `a`, and links `x`, `y` each the other's
/// parent.
const CYCLE: &str = r#"<robot name="r">
  <link name="r"/><link name="a"/><link name="x"/><link name="y"/>
  <joint name="ra" type="continuous"><parent link="r"/><child link="a"/></joint>
  <joint name="xy" type="fixed"><parent link="x"/><child link="y"/></joint>
  <joint name="yx" type="fixed"><parent link="y"/><child link="x"/></joint>
</robot>"#;

#[test]
fn a_cycle_is_refused_wherever_base_and_tip_are() {
    // `--tip x` walked up the cycle without end, storing every step;
    // `--base x` walked down it without end; with neither, the cycle off
    // the chain was accepted.
    for (base, tip) in [(None, Some("x")), (Some("x"), None), (None, None)] {
        assert_eq!(
            message(CYCLE, base, tip),
            "the joints make a cycle through links x, y (a URDF robot is a tree)",
            "base {base:?}, tip {tip:?}"
        );
    }
}

#[test]
fn two_links_or_two_joints_of_one_name_are_refused() {
    let links = robot("", r#"xyz="0 0 0""#, LIMIT)
        .replace(r#"<link name="c"/>"#, r#"<link name="c"/><link name="b"/>"#);
    assert_eq!(
        message(&links, None, None),
        "the robot has two links named 'b'"
    );
    let joints = robot("", r#"xyz="0 0 0""#, LIMIT).replace(r#"name="j2""#, r#"name="j1""#);
    assert_eq!(
        message(&joints, None, None),
        "the robot has two joints named 'j1'"
    );
}

#[test]
fn a_large_robot_is_read() {
    // Links are looked up by name in a hash set (226,924 joints load in
    // 18 s, nearly all of it urdf-rs's own parse). The robot, a serial
    // chain of n links, is built from a parsed template.
    let template = modik_urdf::urdf_rs::read_from_string(
        r#"<robot name="r"><link name="a"/><link name="b"/>
        <joint name="j" type="fixed"><origin xyz="0 0 0.001"/><parent link="a"/><child link="b"/></joint></robot>"#,
    )
    .unwrap();
    let chain = |n: usize| {
        let mut robot = template.clone();
        robot.links = (0..n)
            .map(|i| {
                let mut link = template.links[0].clone();
                link.name = format!("l{i}");
                link
            })
            .collect();
        robot.joints = (1..n)
            .map(|i| {
                let mut joint = template.joints[0].clone();
                joint.name = format!("j{i}");
                joint.parent.link = format!("l{}", i - 1);
                joint.child.link = format!("l{i}");
                joint
            })
            .collect();
        robot
    };
    // The loading time is measured in docs/performance.md, not asserted:
    // this checks that a chain of 80,000 links loads and folds right.
    let n = 80_000;
    let tool = modik_urdf::chain_from_robot(&chain(n), None, None)
        .unwrap()
        .forward_kinematics(&[]);
    // The tool is n − 1 steps of 1 mm up (rounding: far below a step).
    assert!((tool.translation.vector.z - (n - 1) as f64 * 0.001).abs() < 1e-6);
}

#[test]
fn numbers_are_bounded_as_an_arm_files_are() {
    // 1e300 m loaded, and the tracking reported a mean error of inf m.
    assert_eq!(
        message(&robot("", r#"xyz="1e300 0 0""#, LIMIT), None, None),
        "joint 'j2' (line 8): <origin xyz=\"1e300 0 0\">: 1e300 m is beyond the ±1e6 m accepted (is the file in the wrong unit?)"
    );
    assert!(
        message(&robot("", r#"rpy="0 2e3 0""#, LIMIT), None, None)
            .ends_with("<origin rpy=\"0 2e3 0\">: 2e3 rad is beyond the ±1e3 rad accepted (give the angle modulo 2π)")
    );
    // The bounds themselves are accepted.
    assert!(
        chain_from_urdf(
            &robot("", r#"xyz="1e6 0 -1e6" rpy="1e3 0 0""#, LIMIT),
            None,
            None
        )
        .is_ok()
    );
}

#[test]
fn a_malformed_number_is_an_error_naming_the_joint_attribute_and_value() {
    assert_eq!(
        message(&robot("", r#"xyz="0.1 O.2 0.3""#, LIMIT), None, None),
        "joint 'j2' (line 8): <origin xyz=\"0.1 O.2 0.3\">: 'O.2' is not a number"
    );
    assert!(
        message(&robot("", r#"xyz="0.1 0.2 0.3 0.4""#, LIMIT), None, None)
            .ends_with("4 numbers where 3 are expected")
    );
    assert!(
        message(&robot("", r#"rpy="NaN 0 0""#, LIMIT), None, None)
            .ends_with("'NaN' is not a number")
    );
    assert!(
        message(&robot("", r#"rpy="inf 0 0""#, LIMIT), None, None).ends_with("inf is not finite")
    );
    let axis = robot("", r#"xyz="0 0 0""#, LIMIT)
        .replace(r#"<axis xyz="0 1 0"/>"#, r#"<axis xyz="0 1,0"/>"#);
    assert!(
        message(&axis, None, None)
            .starts_with("joint 'j2' (line 9): <axis xyz=\"0 1,0\">: '1,0' is not a number")
    );
    let limit = LIMIT.replace("-0.5", "-O.5");
    assert!(
        message(&robot("", r#"xyz="0 0 0""#, &limit), None, None)
            .contains("<limit lower=\"-O.5\">")
    );
    // A link's origins are read as strictly.
    let link = robot("", r#"xyz="0 0 0""#, LIMIT).replace(
        r#"<link name="c"/>"#,
        r#"<link name="c"><visual><origin xyz="1 x 2"/><geometry><sphere radius="1"/></geometry></visual></link>"#,
    );
    assert!(message(&link, None, None).starts_with("link 'c' (line 2): <origin xyz=\"1 x 2\">"));
}

#[test]
fn a_quaternion_that_is_no_rotation_is_refused() {
    let version = r#"version="1.1""#;
    for quaternion in ["0 0 0 0", "NaN 0 0 1", "1e-200 0 0 0", "1e200 0 0 0"] {
        let text = robot(version, &format!(r#"quat_xyzw="{quaternion}""#), LIMIT);
        let error = message(&text, None, None);
        assert!(
            error.starts_with("joint 'j2' (line 8): <origin quat_xyzw="),
            "{error}"
        );
    }
    // A unit quaternion is read: a quarter turn about z.
    let text = robot(
        version,
        r#"quat_xyzw="0 0 0.7071067811865476 0.7071067811865476""#,
        LIMIT,
    );
    assert!(chain_from_urdf(&text, None, None).is_ok());
    // Before URDF 1.1 urdf-rs ignores quat_xyzw: refused, not read as the
    // identity.
    let error = message(&robot("", r#"quat_xyzw="0 0 1 0""#, LIMIT), None, None);
    assert!(
        error.contains("quat_xyzw is read from URDF 1.1 on"),
        "{error}"
    );
}

#[test]
fn urdf_1_2_limits_left_out_are_no_limits() {
    let version = r#"version="1.2""#;
    let unbounded = r#"<limit effort="1" velocity="1"/>"#;
    let chain = chain_from_urdf(&robot(version, r#"xyz="0 0 0""#, unbounded), None, None).unwrap();
    assert_eq!(chain.joints()[1].limits, None);
    assert!(chain.joints()[0].limits.is_some());
    // One side left out: a limit modik's joints cannot have.
    let one_sided = r#"<limit lower="0" effort="1" velocity="1"/>"#;
    assert_eq!(
        message(&robot(version, r#"xyz="0 0 0""#, one_sided), None, None),
        "joint 'j2' has limits [0, inf]: modik's joints are limited on both sides or not at all (give both, or neither)"
    );
}

#[test]
fn limits_too_wide_name_the_urdf_joint() {
    // Were refused by the chain as "joint 1".
    let wide = r#"<limit lower="-1e308" upper="1e308" effort="0" velocity="0"/>"#;
    let error = message(&robot("", r#"xyz="0 0 0""#, wide), None, None);
    assert!(
        error.starts_with("joint 'j2' has limits [-1000")
            && error.contains("]: give lower < upper, a finite width apart"),
        "{error}"
    );
}

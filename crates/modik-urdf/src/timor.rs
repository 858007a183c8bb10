//! A Timor assembly as a URDF robot.

use modik_timor::{Assembly, Database, FrameKind, JointType};
use urdf_rs::{Axis, Joint, JointType as UrdfJointType, LinkName, Robot, Vec3};

use crate::export::{PRISMATIC_UNLIMITED_M, inertial_of, limits, link, no_limits, origin};

/// The root link of an exported assembly: Timor's world frame.
pub const TIMOR_WORLD_LINK: &str = "world";

/// `assembly` of `db` as a URDF robot at q = 0: a root link
/// [`TIMOR_WORLD_LINK`], then one link per frame of
/// [`Assembly::frames`] (named as the frame, with the body's mass, centre
/// of mass and inertia on body links), each joined to the previous frame's
/// link by a URDF joint whose origin is the frame in the previous one:
/// fixed, except into a revolute or prismatic joint frame, which is a
/// URDF joint of that type about z with the database's position, torque
/// and velocity limits. The last link is the tool frame. Revolute joints
/// without finite position limits are `continuous`; prismatic ones get
/// ±[`PRISMATIC_UNLIMITED_M`]; an infinite torque or velocity limit is
/// written as 0 (URDF has no unlimited).
pub fn export_timor(db: &Database, assembly: &Assembly) -> Robot {
    let modules = assembly.modules();
    let mut links = vec![link(TIMOR_WORLD_LINK, None)];
    let mut joints = Vec::new();
    let mut parent = TIMOR_WORLD_LINK.to_owned();
    for frame in assembly.frames(db) {
        let mut inertial = None;
        let (mut joint_type, mut limit, mut axis) =
            (UrdfJointType::Fixed, no_limits(), Axis::default());
        match frame.kind {
            FrameKind::Body { position, body } => {
                let body = &db.modules()[modules[position]].bodies[body];
                inertial = Some(inertial_of(
                    body.mass_kg,
                    &body.centre_of_mass_m,
                    &body.inertia_kg_m2,
                ));
            }
            FrameKind::Joint { position, joint } => {
                let joint = &db.modules()[modules[position]].joints[joint];
                let l = joint.limits;
                let finite = l.lower.is_finite() && l.upper.is_finite();
                (joint_type, limit) = match (joint.kind, finite) {
                    (JointType::Revolute, true) => {
                        (UrdfJointType::Revolute, limits(l.lower, l.upper))
                    }
                    (JointType::Revolute, false) => (UrdfJointType::Continuous, no_limits()),
                    (JointType::Prismatic, true) => {
                        (UrdfJointType::Prismatic, limits(l.lower, l.upper))
                    }
                    (JointType::Prismatic, false) => (
                        UrdfJointType::Prismatic,
                        limits(-PRISMATIC_UNLIMITED_M, PRISMATIC_UNLIMITED_M),
                    ),
                    (JointType::Fixed, _) => (UrdfJointType::Fixed, no_limits()),
                };
                if joint_type != UrdfJointType::Fixed {
                    let or_zero = |x: f64| if x.is_finite() { x } else { 0.0 };
                    limit.effort = or_zero(l.torque);
                    limit.velocity = or_zero(l.velocity);
                    axis = Axis {
                        xyz: Vec3([0.0, 0.0, 1.0]),
                    };
                }
            }
            FrameKind::Connector { .. } => {}
        }
        joints.push(Joint {
            name: frame.name.clone(),
            joint_type,
            origin: origin(&frame.previous_from_frame),
            parent: LinkName { link: parent },
            child: LinkName {
                link: frame.name.clone(),
            },
            axis,
            limit,
            calibration: None,
            dynamics: None,
            mimic: None,
            safety_controller: None,
        });
        links.push(link(&frame.name, inertial));
        parent = frame.name;
    }
    Robot {
        name: assembly.label(db),
        version: None,
        links,
        joints,
        materials: Vec::new(),
    }
}

/// [`export_timor`] as URDF text.
///
/// # Errors
/// [`crate::Error::Write`] if urdf-rs cannot write it.
pub fn export_timor_string(db: &Database, assembly: &Assembly) -> crate::Result<String> {
    let robot = export_timor(db, assembly);
    let mut text =
        urdf_rs::write_to_string(&robot).map_err(|e| crate::Error::Write(e.to_string()))?;
    text.push('\n');
    Ok(text)
}

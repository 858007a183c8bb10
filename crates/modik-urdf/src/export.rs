//! A configuration of modules as a URDF robot.

use std::borrow::Cow;

use modik_geometry::{JointKind, Pose};
use modik_modular::{Catalog, Configuration, ModularRobot};
use nalgebra::Vector3;
use urdf_rs::{
    Axis, Inertia, Inertial, Joint, JointLimit, JointType, Link, LinkName, Mass, Robot, Vec3,
};

use crate::error::{Error, Result};

/// The limits written for an unlimited prismatic joint, m (URDF requires
/// limits on prismatic joints): modik's largest length,
/// [`modik_geometry::MAX_TRANSLATION_M`].
pub const PRISMATIC_UNLIMITED_M: f64 = modik_geometry::MAX_TRANSLATION_M;

/// The name an export writes for a modik name (a module label, a joint's
/// name): `%`, control characters (Unicode `Cc`, which XML 1.0 cannot hold
/// or discourages) and the noncharacters U+FFFE and U+FFFF percent-encoded
/// as RFC 3986 encodes their UTF-8 bytes (`%25`, ESC as `%1B`, U+0085 as
/// `%C2%85`), every other character as it is. Distinct names stay
/// distinct, and a name without those characters is unchanged, so an
/// exported joint's name is modik's.
pub fn urdf_name(name: &str) -> Cow<'_, str> {
    let encoded = |c: char| c == '%' || c.is_control() || matches!(c, '\u{fffe}' | '\u{ffff}');
    if !name.contains(encoded) {
        return Cow::Borrowed(name);
    }
    let mut out = String::with_capacity(name.len() + 8);
    for c in name.chars() {
        if encoded(c) {
            for byte in c.encode_utf8(&mut [0; 4]).bytes() {
                out.push_str(&format!("%{byte:02X}"));
            }
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

/// The root link of every export.
const BASE_LINK: &str = "base";

/// The last link (and the fixed joint into it) of every export. The links
/// after the slots are `slot` and the position.
const TOOL: &str = "tool";

/// The name of the link of the module labelled `label` ([`urdf_name`]
/// already applied): the label, or `LABEL.link` when the label has a `.`
/// (the export's own names of a module, `LABEL.ROLE`, split at their last
/// `.`) or is the name of a link of the export's own (`base`, `tool`,
/// `slot` and digits).
fn module_link(label: &str) -> String {
    let own = label == BASE_LINK
        || label == TOOL
        || label
            .strip_prefix("slot")
            .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()));
    if own || label.contains('.') {
        format!("{label}.link")
    } else {
        label.to_owned()
    }
}

/// `configuration` of `catalog` as a URDF robot at q = 0 (see the crate
/// documentation for its links and joints, and how they are named).
///
/// # Errors
/// [`Error::Modular`] if the configuration cannot be compiled.
pub fn export(catalog: &Catalog, configuration: &Configuration) -> Result<Robot> {
    let robot = ModularRobot::new(catalog, configuration)?;
    let chain = robot.chain();
    let mut links = vec![link(BASE_LINK, None)];
    let mut joints = Vec::new();
    let mut parent = BASE_LINK.to_owned();
    let attach = |joints: &mut Vec<Joint>, links: &mut Vec<Link>, joint: Joint, child: Link| {
        joints.push(joint);
        links.push(child);
    };
    for (position, module) in robot.modules().iter().enumerate() {
        let label = urdf_name(module.label());
        let slot = catalog.slot(position);
        if slot != Pose::identity() {
            let name = format!("slot{position}");
            attach(
                &mut joints,
                &mut links,
                fixed(&name, &parent, &name, &slot),
                link(&name, None),
            );
            parent = name;
        }
        let range = robot.joints_of(position);
        let last = range.end - 1;
        for i in range {
            let joint = &chain.joints()[i];
            // The module's own link, with its mass, is the last joint's
            // child; the links between a module's joints are massless.
            let name = urdf_name(&joint.name).into_owned();
            let child = if i == last {
                module_link(&label)
            } else {
                name.clone()
            };
            let inertial = (i == last).then(|| inertial(module));
            let (joint_type, limit) = match (joint.kind, joint.limits) {
                (JointKind::Revolute, None) => (JointType::Continuous, no_limits()),
                (JointKind::Revolute, Some(l)) => (JointType::Revolute, limits(l.lower, l.upper)),
                (JointKind::Prismatic, None) => (
                    JointType::Prismatic,
                    limits(-PRISMATIC_UNLIMITED_M, PRISMATIC_UNLIMITED_M),
                ),
                (JointKind::Prismatic, Some(l)) => (JointType::Prismatic, limits(l.lower, l.upper)),
            };
            let axis = joint.axis.into_inner();
            attach(
                &mut joints,
                &mut links,
                Joint {
                    name,
                    joint_type,
                    origin: origin(&Pose::identity()),
                    parent: LinkName { link: parent },
                    child: LinkName {
                        link: child.clone(),
                    },
                    axis: Axis {
                        xyz: Vec3([axis.x, axis.y, axis.z]),
                    },
                    limit,
                    calibration: None,
                    dynamics: None,
                    mimic: None,
                    safety_controller: None,
                },
                link(&child, inertial),
            );
            parent = child;
        }
        let offset = *module.end_effector_m();
        let is_last = position + 1 == robot.modules().len();
        if is_last || offset != Vector3::zeros() {
            let name = if is_last {
                TOOL.to_owned()
            } else {
                format!("{label}.end_effector")
            };
            let joint = fixed(&name, &parent, &name, &modik_geometry::translation(offset));
            attach(&mut joints, &mut links, joint, link(&name, None));
            parent = name;
        }
    }
    Ok(Robot {
        name: urdf_name(&robot.label(modik_modular::LabelStyle::Compact)).into_owned(),
        version: None,
        links,
        joints,
        materials: Vec::new(),
    })
}

/// [`export`] as URDF text.
///
/// # Errors
/// Those of [`export`]; [`Error::Write`] if urdf-rs cannot write it.
pub fn export_string(catalog: &Catalog, configuration: &Configuration) -> Result<String> {
    let robot = export(catalog, configuration)?;
    let mut text = urdf_rs::write_to_string(&robot).map_err(|e| Error::Write(e.to_string()))?;
    text.push('\n');
    Ok(text)
}

pub(crate) fn link(name: &str, inertial: Option<Inertial>) -> Link {
    Link {
        name: name.to_owned(),
        inertial: inertial.unwrap_or_default(),
        visual: Vec::new(),
        collision: Vec::new(),
    }
}

fn inertial(module: &modik_modular::Module) -> Inertial {
    inertial_of(
        module.mass_kg(),
        module.centre_of_mass_m(),
        module.inertia_kg_m2(),
    )
}

/// An inertial: mass (kg), centre of mass (m) and inertia about it in the
/// link's axes (kg m²).
pub(crate) fn inertial_of(mass_kg: f64, c: &Vector3<f64>, i: &nalgebra::Matrix3<f64>) -> Inertial {
    Inertial {
        origin: urdf_rs::Pose {
            xyz: Vec3([c.x, c.y, c.z]),
            rpy: Vec3([0.0; 3]),
        },
        mass: Mass { value: mass_kg },
        inertia: Inertia {
            ixx: i[(0, 0)],
            ixy: i[(0, 1)],
            ixz: i[(0, 2)],
            iyy: i[(1, 1)],
            iyz: i[(1, 2)],
            izz: i[(2, 2)],
        },
    }
}

pub(crate) fn limits(lower: f64, upper: f64) -> JointLimit {
    JointLimit {
        lower,
        upper,
        ..no_limits()
    }
}

/// A `<limit effort="0" velocity="0"/>`: urdf-rs writes a limit on every
/// joint and omits non-finite numbers; parsers (urdfdom) require effort and
/// velocity where they read one, and ignore lower and upper on continuous
/// and fixed joints.
pub(crate) fn no_limits() -> JointLimit {
    JointLimit {
        lower: f64::NAN,
        upper: f64::NAN,
        effort: 0.0,
        velocity: 0.0,
        ..JointLimit::default()
    }
}

/// A URDF origin: translation, then roll–pitch–yaw (R = R_z(y) R_y(p) R_x(r)).
pub(crate) fn origin(pose: &Pose) -> urdf_rs::Pose {
    let t = pose.translation.vector;
    let (roll, pitch, yaw) = pose.rotation.euler_angles();
    urdf_rs::Pose {
        xyz: Vec3([t.x, t.y, t.z]),
        rpy: Vec3([roll, pitch, yaw]),
    }
}

fn fixed(name: &str, parent: &str, child: &str, pose: &Pose) -> Joint {
    Joint {
        name: name.to_owned(),
        joint_type: JointType::Fixed,
        origin: origin(pose),
        parent: LinkName {
            link: parent.to_owned(),
        },
        child: LinkName {
            link: child.to_owned(),
        },
        axis: Axis::default(),
        limit: no_limits(),
        calibration: None,
        dynamics: None,
        mimic: None,
        safety_controller: None,
    }
}

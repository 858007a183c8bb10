//! A serial chain read from a URDF robot.

use std::collections::{HashMap, HashSet};

use modik_geometry::{Chain, ChainBuilder, JointKind, JointLimits, Pose};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use urdf_rs::{JointType, Robot};

use crate::error::{Error, Result};

/// The chain of the URDF robot in `text` from link `base` (default: the
/// root link) to link `tip` (default: the only leaf below the base).
///
/// The text is first checked (see [`MAX_URDF_DEPTH`](crate::MAX_URDF_DEPTH)):
/// its nesting bounded, and every number of an `<origin>`, `<axis>` or
/// `<limit>` of a joint or link read strictly, with lengths bounded by
/// ±[`MAX_TRANSLATION_M`](modik_geometry::MAX_TRANSLATION_M) and angles by
/// ±[`MAX_ROTATION_ANGLE_RAD`](modik_geometry::MAX_ROTATION_ANGLE_RAD), as
/// an arm file's are.
///
/// # Errors
/// [`Error::Parse`] if `text` is not URDF, [`Error::TooDeep`],
/// [`Error::BadValue`] naming the joint or link, element, attribute and
/// value; those of [`chain_from_robot`].
pub fn chain_from_urdf(text: &str, base: Option<&str>, tip: Option<&str>) -> Result<Chain> {
    crate::scan::scan(text)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| Error::Parse(e.to_string()))?;
    chain_from_robot(&robot, base, tip)
}

/// The chain of `robot` from link `base` to link `tip`: each revolute,
/// continuous or prismatic joint a chain joint (its `origin` composed with
/// the fixed joints before it, its `axis`, its `limit` for revolute and
/// prismatic joints, none if both sides are infinite as URDF 1.2 reads an
/// omitted `lower` and `upper`), the fixed joints after the last one the
/// tool transform. Joints off the chain are ignored. Time and memory are
/// linear in the robot's size.
///
/// # Errors
/// [`Error::Duplicate`] (two links or two joints of one name),
/// [`Error::UnknownLink`], [`Error::MissingLink`], [`Error::TwoParents`],
/// [`Error::Cycle`], [`Error::NoSingleRoot`], [`Error::Branches`] (no tip
/// given and the tree branches), [`Error::NotBelow`]; on the chain,
/// [`Error::UnsupportedJoint`] (floating, planar, spherical),
/// [`Error::Mimic`], [`Error::EmptyLimits`], [`Error::OneSidedLimits`],
/// [`Error::BadAxis`]; [`Error::Geometry`] for non-finite origins.
pub fn chain_from_robot(robot: &Robot, base: Option<&str>, tip: Option<&str>) -> Result<Chain> {
    let mut names: HashSet<&str> = HashSet::with_capacity(robot.links.len());
    for link in &robot.links {
        if !names.insert(&link.name) {
            return Err(Error::Duplicate {
                what: "link",
                name: link.name.clone(),
            });
        }
    }
    let known = |link: &str| -> Result<()> {
        if names.contains(link) {
            Ok(())
        } else {
            let links: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
            Err(Error::UnknownLink {
                link: link.to_owned(),
                links: links.join(", "),
            })
        }
    };
    // Each link's parent joint, and each link's child joints.
    let mut parent_of: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
    let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
    let mut joint_names: HashSet<&str> = HashSet::with_capacity(robot.joints.len());
    for joint in &robot.joints {
        if !joint_names.insert(&joint.name) {
            return Err(Error::Duplicate {
                what: "joint",
                name: joint.name.clone(),
            });
        }
        for link in [&joint.parent.link, &joint.child.link] {
            if !names.contains(link.as_str()) {
                return Err(Error::MissingLink {
                    joint: joint.name.clone(),
                    link: link.clone(),
                });
            }
        }
        if let Some(first) = parent_of.insert(&joint.child.link, joint) {
            return Err(Error::TwoParents {
                link: joint.child.link.clone(),
                first: first.name.clone(),
                second: joint.name.clone(),
            });
        }
        children.entry(&joint.parent.link).or_default().push(joint);
    }
    check_acyclic(robot, &parent_of)?;
    let base = match base {
        Some(base) => {
            known(base)?;
            base
        }
        None => {
            let roots: Vec<&str> = robot
                .links
                .iter()
                .map(|l| l.name.as_str())
                .filter(|link| !parent_of.contains_key(link))
                .collect();
            match roots.as_slice() {
                [root] => *root,
                _ => {
                    return Err(Error::NoSingleRoot {
                        count: roots.len(),
                        links: roots.join(", "),
                    });
                }
            }
        }
    };
    let tip = match tip {
        Some(tip) => {
            known(tip)?;
            tip
        }
        None => {
            let mut link = base;
            loop {
                match children.get(link).map(Vec::as_slice).unwrap_or_default() {
                    [] => break link,
                    [only] => link = &only.child.link,
                    many => {
                        let links: Vec<&str> = many.iter().map(|j| j.child.link.as_str()).collect();
                        return Err(Error::Branches {
                            link: link.to_owned(),
                            children: links.join(", "),
                        });
                    }
                }
            }
        }
    };
    // The joints from the tip up to the base, then in order.
    let mut path = Vec::new();
    let mut link = tip;
    while link != base {
        let Some(joint) = parent_of.get(link) else {
            return Err(Error::NotBelow {
                base: base.to_owned(),
                tip: tip.to_owned(),
            });
        };
        path.push(*joint);
        link = &joint.parent.link;
    }
    path.reverse();
    let mut builder = ChainBuilder::new();
    for joint in path {
        builder.fixed(&pose(&joint.origin));
        let kind = match joint.joint_type {
            JointType::Fixed => continue,
            JointType::Revolute | JointType::Continuous => JointKind::Revolute,
            JointType::Prismatic => JointKind::Prismatic,
            JointType::Floating => return Err(unsupported(joint, "floating")),
            JointType::Planar => return Err(unsupported(joint, "planar")),
            JointType::Spherical => return Err(unsupported(joint, "spherical")),
        };
        if let Some(mimic) = &joint.mimic {
            return Err(Error::Mimic {
                joint: joint.name.clone(),
                of: mimic.joint.clone(),
            });
        }
        let limits = match joint.joint_type {
            JointType::Continuous => None,
            _ => {
                let (lower, upper) = (joint.limit.lower, joint.limit.upper);
                if lower == f64::NEG_INFINITY && upper == f64::INFINITY {
                    None
                } else if lower.is_infinite() || upper.is_infinite() {
                    return Err(Error::OneSidedLimits {
                        joint: joint.name.clone(),
                        lower,
                        upper,
                    });
                } else if !(lower < upper && (upper - lower).is_finite()) {
                    return Err(Error::EmptyLimits {
                        joint: joint.name.clone(),
                        lower,
                        upper,
                    });
                } else {
                    Some(JointLimits { lower, upper })
                }
            }
        };
        let axis = Vector3::from(joint.axis.xyz.0);
        let axis = modik_geometry::unit_axis(&axis).ok_or_else(|| Error::BadAxis {
            joint: joint.name.clone(),
            axis: joint.axis.xyz.0,
        })?;
        builder.joint(joint.name.clone(), kind, axis, limits);
    }
    Ok(builder.build()?)
}

/// Checks that following parent joints up from any link ends at a root:
/// each link is visited once, so this is linear in the robot's size.
///
/// # Errors
/// [`Error::Cycle`] naming the links of the first cycle found.
fn check_acyclic(robot: &Robot, parent_of: &HashMap<&str, &urdf_rs::Joint>) -> Result<()> {
    // Links known to lead to a root.
    let mut rooted: HashSet<&str> = HashSet::with_capacity(robot.links.len());
    for start in &robot.links {
        // The walk up from `start`, and its links in order.
        let mut walk: Vec<&str> = Vec::new();
        let mut on_walk: HashSet<&str> = HashSet::new();
        let mut link = start.name.as_str();
        while !rooted.contains(link) {
            if !on_walk.insert(link) {
                let first = walk.iter().position(|&l| l == link).unwrap_or_default();
                return Err(Error::Cycle {
                    links: walk[first..].join(", "),
                });
            }
            walk.push(link);
            match parent_of.get(link) {
                Some(joint) => link = &joint.parent.link,
                None => break,
            }
        }
        rooted.extend(walk);
    }
    Ok(())
}

fn unsupported(joint: &urdf_rs::Joint, kind: &'static str) -> Error {
    Error::UnsupportedJoint {
        joint: joint.name.clone(),
        kind,
    }
}

/// A URDF origin as a pose: translation after roll–pitch–yaw,
/// R = R_z(yaw) R_y(pitch) R_x(roll).
fn pose(origin: &urdf_rs::Pose) -> Pose {
    let [x, y, z] = origin.xyz.0;
    let [roll, pitch, yaw] = origin.rpy.0;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

//! Serial assemblies of a database's modules, their frames as Timor places
//! them, and their forward kinematics as a modik chain.

use modik_geometry::{Chain, ChainBuilder, JointKind, JointLimits, Pose};
use nalgebra::{Translation3, Unit, UnitQuaternion, Vector3};

use crate::database::{ConnectorRef, Database, JointType, Module};
use crate::error::{Error, Result};

/// The transform between two joined connector frames, and between the
/// world frame and the base connector: a rotation by π about x (Timor's
/// `ModuleAssembly.assembly_graph` and `to_pin_robot`). Joined connector
/// frames face each other: their z axes are opposite, their x axes equal.
pub fn connection() -> Pose {
    Pose::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI),
    )
}

/// A serial chain of modules, base first: each module after the first is
/// joined to its predecessor's free connector by the one pair of
/// connectors that connect (Timor's `ModuleAssembly.from_serial_modules`).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Assembly {
    modules: Vec<usize>,
    /// Per module: the connector joined to the predecessor (the base
    /// connector for the first module) and the free connector the next
    /// module (or the tool frame) is at.
    ports: Vec<(ConnectorRef, ConnectorRef)>,
}

/// What a frame of an assembly is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameKind {
    /// A connector of the module at `position` of the assembly.
    Connector {
        /// Position of the module in the assembly.
        position: usize,
        /// The connector.
        at: ConnectorRef,
    },
    /// A body.
    Body {
        /// Position of the module in the assembly.
        position: usize,
        /// Index of the body in its module.
        body: usize,
    },
    /// A joint frame: what follows moves by the joint's motion in it
    /// (rotation about or translation along its z axis).
    Joint {
        /// Position of the module in the assembly.
        position: usize,
        /// Index of the joint in its module.
        joint: usize,
    },
}

/// One frame of an assembly's walk from the world frame to the tool.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Timor's name for it: `module.body`, `module.body.connector`,
    /// `module.joint`, where `module` is the module's ID with `-1`, `-2`,
    /// … for its second, third, … copy in the assembly.
    pub name: String,
    /// What it is.
    pub kind: FrameKind,
    /// The frame in the previous frame (after that frame's joint motion,
    /// if it is a joint); the first frame's is in the world frame.
    pub previous_from_frame: Pose,
}

impl Assembly {
    /// The assembly of the modules with IDs `ids`, base first.
    ///
    /// # Errors
    /// [`Error::UnknownModule`]; those of [`Assembly::new`].
    pub fn from_ids<S: AsRef<str>>(db: &Database, ids: &[S]) -> Result<Self> {
        let modules = ids
            .iter()
            .map(|id| {
                db.index_of(id.as_ref())
                    .ok_or_else(|| Error::UnknownModule {
                        id: id.as_ref().to_owned(),
                    })
            })
            .collect::<Result<Vec<_>>>()?;
        Self::new(db, modules)
    }

    /// The assembly of the modules at indices `modules` of `db`, base
    /// first.
    ///
    /// # Errors
    /// [`Error::EmptyAssembly`]; [`Error::TooManyConnectors`] for a module
    /// with more than two connectors; [`Error::BaseConnector`] if the first
    /// module has not exactly one connector of type `base`;
    /// [`Error::Connection`] if a module does not join its predecessor in
    /// exactly one way; [`Error::NoToolConnector`] if the last module has
    /// no free connector.
    ///
    /// # Panics
    /// If an index is not one of `db`'s modules.
    pub fn new(db: &Database, modules: Vec<usize>) -> Result<Self> {
        let all = db.modules();
        let Some(&first) = modules.first() else {
            return Err(Error::EmptyAssembly);
        };
        for &m in &modules {
            let module = &all[m];
            let count = module.connector_count();
            if count > 2 {
                return Err(Error::TooManyConnectors {
                    module: module.id().to_owned(),
                    count,
                    connectors: module
                        .connectors()
                        .map(|(_, c)| c.id.as_str())
                        .collect::<Vec<_>>()
                        .join(", "),
                });
            }
        }
        let base: Vec<ConnectorRef> = all[first]
            .connectors()
            .filter(|(_, c)| c.kind == "base")
            .map(|(at, _)| at)
            .collect();
        let [base] = base[..] else {
            return Err(Error::BaseConnector {
                module: all[first].id().to_owned(),
                count: base.len(),
            });
        };
        let mut ports = Vec::with_capacity(modules.len());
        let mut entry = base;
        for (position, &m) in modules.iter().enumerate() {
            let module = &all[m];
            let free = other_connector(module, entry);
            match (free, modules.get(position + 1)) {
                (Some(free), Some(&next)) => {
                    let free_connector = module.connector(free);
                    let ways: Vec<ConnectorRef> = all[next]
                        .connectors()
                        .filter(|(_, c)| c.connects(free_connector))
                        .map(|(at, _)| at)
                        .collect();
                    let [next_entry] = ways[..] else {
                        return Err(Error::Connection {
                            position: position + 1,
                            module: all[next].id().to_owned(),
                            previous: module.id().to_owned(),
                            ways: ways.len(),
                        });
                    };
                    ports.push((entry, free));
                    entry = next_entry;
                }
                (Some(free), None) => ports.push((entry, free)),
                (None, Some(&next)) => {
                    return Err(Error::Connection {
                        position: position + 1,
                        module: all[next].id().to_owned(),
                        previous: module.id().to_owned(),
                        ways: 0,
                    });
                }
                (None, None) => {
                    return Err(Error::NoToolConnector {
                        module: module.id().to_owned(),
                    });
                }
            }
        }
        Ok(Self { modules, ports })
    }

    /// The assembly a user names: module IDs base first, joined by `,` or,
    /// where there is no comma, by `-` as [`Assembly::label`] writes them
    /// (`1-21-4-21-101`; `1,21,4` for IDs that hold a `-`).
    ///
    /// # Errors
    /// [`Error::UnknownAssemblyModule`] naming the first ID the database
    /// does not have; those of [`Assembly::from_ids`].
    pub fn parse(db: &Database, text: &str) -> Result<Self> {
        let separator = if text.contains(',') { ',' } else { '-' };
        let ids: Vec<&str> = text.split(separator).map(str::trim).collect();
        if let Some(id) = ids.iter().find(|id| db.index_of(id).is_none()) {
            return Err(Error::UnknownAssemblyModule {
                id: (*id).to_owned(),
                assembly: text.to_owned(),
                dashed_ids: separator == '-'
                    && db.modules().iter().any(|m| m.header.id.contains('-')),
            });
        }
        Self::from_ids(db, &ids)
    }

    /// The modules' indices in the database, base first.
    pub fn modules(&self) -> &[usize] {
        &self.modules
    }

    /// The label: module IDs joined by `-`, e.g. `1-21-21-4-21-101`.
    pub fn label(&self, db: &Database) -> String {
        label(db, &self.modules)
    }

    /// The frames from the world frame to the tool, as Timor's
    /// `to_pin_robot` walks them: the base connector at a rotation by π
    /// about x in the world frame; in each module the entry connector, its
    /// body (`pose⁻¹`), along the module's joints to the exit connector's
    /// body (a joint entered from its parent: `poseParent`, the motion,
    /// `poseChild`; from its child: `poseChild⁻¹`, the motion,
    /// `poseParent⁻¹`), the exit connector (`pose`); between modules a
    /// rotation by π about x ([`connection`]). The last frame is the tool:
    /// the last module's free connector.
    pub fn frames(&self, db: &Database) -> Vec<Frame> {
        let all = db.modules();
        let names = instance_names(db, &self.modules);
        let mut frames = Vec::new();
        for (position, (&m, &(entry, exit))) in self.modules.iter().zip(&self.ports).enumerate() {
            let module = &all[m];
            let name = &names[position];
            let connector_frame = |at: ConnectorRef, pose: Pose| Frame {
                name: format!(
                    "{name}.{}.{}",
                    module.bodies[at.body].id,
                    module.connector(at).id
                ),
                kind: FrameKind::Connector { position, at },
                previous_from_frame: pose,
            };
            let body_frame = |body: usize, pose: Pose| Frame {
                name: format!("{name}.{}", module.bodies[body].id),
                kind: FrameKind::Body { position, body },
                previous_from_frame: pose,
            };
            frames.push(connector_frame(entry, connection()));
            frames.push(body_frame(
                entry.body,
                module.connector(entry).body_from_connector.inverse(),
            ));
            let mut body = entry.body;
            for (j, next) in module.path(entry.body, exit.body) {
                let joint = &module.joints[j];
                let (to_joint, to_body) = if joint.parent == body {
                    (joint.parent_from_joint, joint.joint_from_child)
                } else {
                    (
                        joint.joint_from_child.inverse(),
                        joint.parent_from_joint.inverse(),
                    )
                };
                frames.push(Frame {
                    name: format!("{name}.{}", joint.id),
                    kind: FrameKind::Joint { position, joint: j },
                    previous_from_frame: to_joint,
                });
                frames.push(body_frame(next, to_body));
                body = next;
            }
            frames.push(connector_frame(
                exit,
                module.connector(exit).body_from_connector,
            ));
        }
        frames
    }

    /// The assembly's forward kinematics as a chain: base frame = Timor's
    /// world frame (the base connector at a rotation by π about x in it),
    /// tool frame = the last module's free connector, one chain joint per
    /// revolute or prismatic joint (axis z of its joint frame, named as
    /// the joint's frame, with its position limits when both are finite),
    /// the fixed transforms between them folded (SPEC §3:
    /// `T(q) = Π_i (parent_from_joint_i · J_i(q_i)) · last_from_tool`).
    ///
    /// # Errors
    /// [`Error::Geometry`] if the chain refuses a transform or limit.
    pub fn chain(&self, db: &Database) -> Result<Chain> {
        let all = db.modules();
        let mut builder = ChainBuilder::new();
        for frame in self.frames(db) {
            builder.fixed(&frame.previous_from_frame);
            let FrameKind::Joint { position, joint } = frame.kind else {
                continue;
            };
            let joint = &all[self.modules[position]].joints[joint];
            let kind = match joint.kind {
                JointType::Revolute => JointKind::Revolute,
                JointType::Prismatic => JointKind::Prismatic,
                JointType::Fixed => continue,
            };
            let limits = joint.limits;
            builder.joint(
                frame.name,
                kind,
                Unit::new_unchecked(Vector3::z()),
                (limits.lower.is_finite() && limits.upper.is_finite()).then_some(JointLimits {
                    lower: limits.lower,
                    upper: limits.upper,
                }),
            );
        }
        Ok(builder.build()?)
    }
}

/// Module IDs joined by `-`.
pub(crate) fn label(db: &Database, modules: &[usize]) -> String {
    modules
        .iter()
        .map(|&m| db.modules()[m].id())
        .collect::<Vec<_>>()
        .join("-")
}

/// Timor's names of the modules in an assembly: the ID for the first copy,
/// then the ID with the first free suffix `-1`, `-2`, ….
fn instance_names(db: &Database, modules: &[usize]) -> Vec<String> {
    let mut names: Vec<String> = Vec::with_capacity(modules.len());
    for &m in modules {
        let id = db.modules()[m].id();
        let name = if names.iter().any(|n| n == id) {
            (1..)
                .map(|i| format!("{id}-{i}"))
                .find(|candidate| !names.contains(candidate))
                .unwrap_or_default()
        } else {
            id.to_owned()
        };
        names.push(name);
    }
    names
}

/// The connector of `module` other than `used` (a module on a serial path
/// has at most two).
fn other_connector(module: &Module, used: ConnectorRef) -> Option<ConnectorRef> {
    module.connectors().map(|(at, _)| at).find(|&at| at != used)
}

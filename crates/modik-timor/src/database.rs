//! A Timor module database: the JSON format read with serde, validated into
//! modules of bodies, connectors and joints.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::fmt;
use std::path::Path;

use modik_geometry::Pose;
use nalgebra::{Matrix3, Matrix4, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::de::{self, Deserializer, Visitor};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::error::{Error, Place, Result};

/// The tolerance of a pose's rotation (`|R Rᵀ − I|` and `|det R − 1|`,
/// entrywise) and of its last row against `[0, 0, 0, 1]`: Timor's own
/// (`timor.utilities.errors.assert_is_homogeneous_transformation`, absolute
/// 1e-9).
pub const POSE_TOLERANCE: f64 = 1e-9;

/// A connector's gender. Female and male mate, hermaphroditic mates
/// hermaphroditic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Gender {
    /// `f` or `female`.
    #[serde(rename = "f", alias = "female")]
    Female,
    /// `m` or `male`.
    #[serde(rename = "m", alias = "male")]
    Male,
    /// `h` or `hermaphroditic` (the default).
    #[serde(rename = "h", alias = "hermaphroditic")]
    Hermaphroditic,
}

impl Gender {
    /// Whether a connector of this gender mates one of `other`'s.
    pub fn mates(self, other: Gender) -> bool {
        match (self, other) {
            (Gender::Hermaphroditic, Gender::Hermaphroditic) => true,
            (Gender::Hermaphroditic, _) | (_, Gender::Hermaphroditic) => false,
            (a, b) => a != b,
        }
    }
}

/// The interface at which a body joins another body.
#[derive(Debug, Clone, PartialEq)]
pub struct Connector {
    /// The connector's ID, unique in its module.
    pub id: String,
    /// The connector frame in its body's frame (`pose`). It points away
    /// from the body.
    pub body_from_connector: Pose,
    /// Its gender.
    pub gender: Gender,
    /// Its type (`type`): `base` and `eef` mark a robot's base and its end
    /// effector; any other string names an interface.
    pub kind: String,
    /// Its size (`size`), compared entrywise.
    pub size: Vec<f64>,
}

impl Connector {
    /// Whether this connector can be joined to `other` (Timor's
    /// `Connector.connects`): equal types, equal sizes, mating genders.
    pub fn connects(&self, other: &Connector) -> bool {
        self.kind == other.kind && self.size == other.size && self.gender.mates(other.gender)
    }
}

/// A rigid body of a module.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// The body's ID, unique in its module.
    pub id: String,
    /// Mass (`mass`), kg.
    pub mass_kg: f64,
    /// Centre of mass in the body frame (`r_com`), m.
    pub centre_of_mass_m: Vector3<f64>,
    /// Inertia about the centre of mass, in body-frame axes (`inertia`),
    /// kg m².
    pub inertia_kg_m2: Matrix3<f64>,
    /// Its connectors.
    pub connectors: Vec<Connector>,
    /// Collision geometry (`collision`), kept as written.
    pub collision: Option<Value>,
    /// Visual geometry (`visual`), kept as written.
    pub visual: Option<Value>,
}

/// How a joint moves: about or along the z axis of its joint frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointType {
    /// Rotation about z (`revolute`, `continuous`, `revolute_active`).
    #[serde(alias = "continuous", alias = "revolute_active")]
    Revolute,
    /// Translation along z (`prismatic`, `prismatic_active`).
    #[serde(alias = "prismatic_active")]
    Prismatic,
    /// No motion (`fixed`).
    Fixed,
}

/// A joint's limits (`limits`); each absent bound is infinite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Lower position limit (`positionLower`), rad or m.
    pub lower: f64,
    /// Upper position limit (`positionUpper`), rad or m.
    pub upper: f64,
    /// Velocity limit (`velocity`), rad/s or m/s.
    pub velocity: f64,
    /// Torque or force limit (`peakTorque`), N m or N.
    pub torque: f64,
    /// Acceleration limit (`acceleration`), rad/s² or m/s².
    pub acceleration: f64,
}

/// A joint between two bodies of a module: its frame sits at
/// `poseParent` in the parent body, the child body at `poseChild` in the
/// joint frame after the joint's motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The joint's ID, unique in its module.
    pub id: String,
    /// How it moves.
    pub kind: JointType,
    /// Index of the parent body in the module's bodies.
    pub parent: usize,
    /// Index of the child body.
    pub child: usize,
    /// The joint frame in the parent body's frame (`poseParent`).
    pub parent_from_joint: Pose,
    /// The child body's frame in the joint frame (`poseChild`).
    pub joint_from_child: Pose,
    /// Its limits.
    pub limits: Limits,
    /// Gear ratio ω_in / ω_out (`gearRatio`, default 1).
    pub gear_ratio: f64,
    /// Motor inertia (`motorInertia`, default 0), kg m².
    pub motor_inertia_kg_m2: f64,
    /// Coulomb friction (`frictionCoulomb`, default 0).
    pub friction_coulomb: f64,
    /// Viscous friction (`frictionViscous`, default 0).
    pub friction_viscous: f64,
}

/// A module's header.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    /// The module's ID (`ID`), unique in the database.
    pub id: String,
    /// Its name (`name`), unique in the database.
    pub name: String,
    /// Date as written (`date`).
    pub date: Option<String>,
    /// Authors (`author`).
    pub author: Vec<String>,
    /// E-mail addresses (`email`).
    pub email: Vec<String>,
    /// Affiliations (`affiliation`).
    pub affiliation: Vec<String>,
    /// Cost (`cost`, default 0).
    pub cost: f64,
}

/// A module: bodies joined by joints into a tree, with connectors.
#[derive(Debug, Clone, PartialEq)]
pub struct Module {
    /// Its header.
    pub header: Header,
    /// Its bodies.
    pub bodies: Vec<Body>,
    /// Its joints.
    pub joints: Vec<Joint>,
}

/// A connector of a module: its body and its index among the body's
/// connectors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ConnectorRef {
    /// Index of the body in the module.
    pub body: usize,
    /// Index of the connector in the body.
    pub connector: usize,
}

impl Module {
    /// The module's ID.
    pub fn id(&self) -> &str {
        &self.header.id
    }

    /// Its connectors, body by body, in file order.
    pub fn connectors(&self) -> impl Iterator<Item = (ConnectorRef, &Connector)> {
        self.bodies.iter().enumerate().flat_map(|(b, body)| {
            body.connectors
                .iter()
                .enumerate()
                .map(move |(c, connector)| {
                    (
                        ConnectorRef {
                            body: b,
                            connector: c,
                        },
                        connector,
                    )
                })
        })
    }

    /// The connector `at`.
    ///
    /// # Panics
    /// If `at` is not one of this module's connectors.
    pub fn connector(&self, at: ConnectorRef) -> &Connector {
        &self.bodies[at.body].connectors[at.connector]
    }

    /// Number of connectors.
    pub fn connector_count(&self) -> usize {
        self.bodies.iter().map(|b| b.connectors.len()).sum()
    }

    /// Number of joints that move (revolute or prismatic).
    pub fn dof(&self) -> usize {
        self.joints
            .iter()
            .filter(|j| j.kind != JointType::Fixed)
            .count()
    }

    /// Whether any connector of this module connects any of `other`'s
    /// (Timor's `ModuleBase.can_connect`).
    pub fn can_connect(&self, other: &Module) -> bool {
        self.connectors()
            .any(|(_, a)| other.connectors().any(|(_, b)| a.connects(b)))
    }

    /// Whether `other` can follow this module: a male connector of this
    /// one connects a female connector of `other`.
    pub fn precedes(&self, other: &Module) -> bool {
        self.connectors()
            .filter(|(_, a)| a.gender == Gender::Male)
            .any(|(_, a)| {
                other
                    .connectors()
                    .any(|(_, b)| b.gender == Gender::Female && a.connects(b))
            })
    }

    /// The bodies and joints from body `from` to body `to`: each step is a
    /// joint and the body it leads to. The module's joints form a tree
    /// (checked on reading), so the path is unique.
    pub fn path(&self, from: usize, to: usize) -> Vec<(usize, usize)> {
        let mut reached_by: Vec<Option<(usize, usize)>> = vec![None; self.bodies.len()];
        let mut queue = std::collections::VecDeque::from([from]);
        let mut seen = vec![false; self.bodies.len()];
        seen[from] = true;
        while let Some(body) = queue.pop_front() {
            for (j, joint) in self.joints.iter().enumerate() {
                let next = if joint.parent == body {
                    joint.child
                } else if joint.child == body {
                    joint.parent
                } else {
                    continue;
                };
                if !seen[next] {
                    seen[next] = true;
                    reached_by[next] = Some((j, body));
                    queue.push_back(next);
                }
            }
        }
        let mut steps = Vec::new();
        let mut body = to;
        while let Some((joint, previous)) = reached_by[body] {
            steps.push((joint, body));
            body = previous;
        }
        steps.reverse();
        steps
    }
}

/// A module database: modules with unique IDs and names, and the
/// database's model-generation settings (e.g. `ignore_collisions`) kept as
/// written.
#[derive(Debug, Clone, PartialEq)]
pub struct Database {
    modules: Vec<Module>,
    by_id: HashMap<String, usize>,
    /// Every top-level key but `modules`, as written.
    pub settings: BTreeMap<String, Value>,
}

impl Database {
    /// Reads a database from `modules.json` text.
    ///
    /// Python's `json` writes `NaN`, `Infinity` and `-Infinity` as bare
    /// words; they are read as numbers (a NaN is then refused where it
    /// stands, an infinity where a field must be finite).
    ///
    /// # Errors
    /// [`Error::Syntax`] for text that is not JSON of the shape
    /// `{"modules": [...]}`, [`Error::Shape`] for a module that does not
    /// have the format's fields, and the validation errors of
    /// [`Error`] naming module, element and field.
    pub fn from_json_str(text: &str) -> Result<Self> {
        let text = quote_python_constants(text);
        let file: RawFile = serde_json::from_str(&text).map_err(Error::Syntax)?;
        let mut modules = Vec::with_capacity(file.modules.len());
        let mut by_id = HashMap::new();
        let mut names = HashSet::new();
        for (index, value) in file.modules.into_iter().enumerate() {
            let name = value
                .get("header")
                .and_then(|h| h.get("ID"))
                .map(|id| match id {
                    Value::String(s) => s.clone(),
                    other => other.to_string(),
                })
                .unwrap_or_else(|| format!("modules[{index}]"));
            let raw: RawModule =
                serde_path_to_error::deserialize(value).map_err(|e| Error::Shape {
                    module: name.clone(),
                    path: e.path().to_string(),
                    message: e.inner().to_string(),
                })?;
            let module = raw.validate()?;
            if by_id.insert(module.header.id.clone(), index).is_some() {
                return Err(Error::DuplicateModule {
                    what: "ID",
                    value: module.header.id,
                });
            }
            if !names.insert(module.header.name.clone()) {
                return Err(Error::DuplicateModule {
                    what: "name",
                    value: module.header.name,
                });
            }
            modules.push(module);
        }
        Ok(Self {
            modules,
            by_id,
            settings: file.settings,
        })
    }

    /// Reads a database from a `modules.json` file.
    ///
    /// # Errors
    /// [`Error::Io`] if it cannot be read; those of
    /// [`Database::from_json_str`] inside [`Error::InFile`].
    pub fn from_path(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_owned(),
            source,
        })?;
        Self::from_json_str(&text).map_err(|source| Error::InFile {
            path: path.to_owned(),
            source: Box::new(source),
        })
    }

    /// The modules, in file order.
    pub fn modules(&self) -> &[Module] {
        &self.modules
    }

    /// The index of the module with ID `id`.
    pub fn index_of(&self, id: &str) -> Option<usize> {
        self.by_id.get(id).copied()
    }

    /// The module with ID `id`.
    ///
    /// # Errors
    /// [`Error::UnknownModule`].
    pub fn module(&self, id: &str) -> Result<&Module> {
        self.index_of(id)
            .map(|i| &self.modules[i])
            .ok_or_else(|| Error::UnknownModule { id: id.to_owned() })
    }
}

/// Rewrites the bare words `NaN`, `Infinity` and `-Infinity` outside
/// strings as the strings `"NaN"`, `"Infinity"` and `"-Infinity"`, which
/// [`Number`] reads as numbers.
fn quote_python_constants(text: &str) -> std::borrow::Cow<'_, str> {
    if !text.contains("NaN") && !text.contains("Infinity") {
        return std::borrow::Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 16);
    let mut in_string = false;
    let mut escaped = false;
    let mut rest = text;
    while let Some(c) = rest.chars().next() {
        if in_string {
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == '"' {
                in_string = false;
            }
        } else if c == '"' {
            in_string = true;
        } else if let Some(word) = ["-Infinity", "Infinity", "NaN"]
            .into_iter()
            .find(|w| rest.starts_with(w))
        {
            out.push('"');
            out.push_str(word);
            out.push('"');
            rest = &rest[word.len()..];
            continue;
        }
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    std::borrow::Cow::Owned(out)
}

/// A JSON number, or one of the strings `"NaN"`, `"Infinity"`,
/// `"-Infinity"`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Number(f64);

impl<'de> Deserialize<'de> for Number {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Number;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number (or NaN, Infinity, -Infinity)")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> std::result::Result<Number, E> {
                Ok(Number(v))
            }
            #[allow(clippy::cast_precision_loss)]
            fn visit_i64<E: de::Error>(self, v: i64) -> std::result::Result<Number, E> {
                Ok(Number(v as f64))
            }
            #[allow(clippy::cast_precision_loss)]
            fn visit_u64<E: de::Error>(self, v: u64) -> std::result::Result<Number, E> {
                Ok(Number(v as f64))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> std::result::Result<Number, E> {
                match v {
                    "NaN" => Ok(Number(f64::NAN)),
                    "Infinity" => Ok(Number(f64::INFINITY)),
                    "-Infinity" => Ok(Number(f64::NEG_INFINITY)),
                    _ => Err(E::invalid_value(de::Unexpected::Str(v), &self)),
                }
            }
        }
        deserializer.deserialize_any(V)
    }
}

/// A connector's size: a list of numbers or one number.
#[derive(Debug, Clone, PartialEq, Default)]
struct Size(Vec<Number>);

impl<'de> Deserialize<'de> for Size {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Many(Vec<Number>),
            One(Number),
            None(()),
        }
        Ok(match Raw::deserialize(deserializer)? {
            Raw::Many(v) => Size(v),
            Raw::One(n) => Size(vec![n]),
            Raw::None(()) => Size(Vec::new()),
        })
    }
}

/// An ID written as a string or a number (Timor takes `str()` of it).
#[derive(Debug, Clone, PartialEq)]
struct Id(String);

impl<'de> Deserialize<'de> for Id {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        match Value::deserialize(deserializer)? {
            Value::String(s) => Ok(Id(s)),
            Value::Number(n) => Ok(Id(n.to_string())),
            other => Err(de::Error::invalid_type(
                de::Unexpected::Other(&other.to_string()),
                &"a string or a number",
            )),
        }
    }
}

/// A joint's `passive` flag: a boolean or the strings Timor accepts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Passive(bool);

impl<'de> Deserialize<'de> for Passive {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        match Value::deserialize(deserializer)? {
            Value::Bool(b) => Ok(Passive(b)),
            Value::String(s) if s == "True" || s == "true" => Ok(Passive(true)),
            Value::String(s) if s == "False" || s == "false" => Ok(Passive(false)),
            other => Err(de::Error::invalid_type(
                de::Unexpected::Other(&other.to_string()),
                &"a boolean",
            )),
        }
    }
}

type RawPose = [[Number; 4]; 4];

#[derive(Deserialize)]
struct RawFile {
    modules: Vec<Value>,
    #[serde(flatten)]
    settings: BTreeMap<String, Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawModule {
    header: RawHeader,
    #[serde(default)]
    bodies: Vec<RawBody>,
    #[serde(default)]
    joints: Vec<RawJoint>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHeader {
    #[serde(rename = "ID")]
    id: Id,
    name: String,
    #[serde(default)]
    date: Option<String>,
    #[serde(default)]
    author: Vec<String>,
    #[serde(default)]
    email: Vec<String>,
    #[serde(default)]
    affiliation: Vec<String>,
    #[serde(default)]
    cost: Option<Number>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBody {
    #[serde(rename = "ID")]
    id: Id,
    mass: Number,
    r_com: [Number; 3],
    inertia: [[Number; 3]; 3],
    #[serde(default)]
    connectors: Vec<RawConnector>,
    #[serde(default)]
    collision: Option<Value>,
    #[serde(default)]
    visual: Option<Value>,
}

#[derive(Deserialize)]
struct RawConnector {
    #[serde(rename = "ID")]
    id: Id,
    pose: RawPose,
    #[serde(default = "hermaphroditic")]
    gender: Gender,
    #[serde(default, rename = "type")]
    kind: String,
    #[serde(default)]
    size: Size,
}

fn hermaphroditic() -> Gender {
    Gender::Hermaphroditic
}

#[derive(Deserialize)]
#[serde(rename_all = "camelCase")]
struct RawJoint {
    #[serde(rename = "ID")]
    id: Id,
    #[serde(rename = "type")]
    kind: JointType,
    parent: Id,
    child: Id,
    #[serde(default)]
    passive: Passive,
    #[serde(default)]
    pose_parent: Option<RawPose>,
    #[serde(default)]
    pose_child: Option<RawPose>,
    limits: RawLimits,
    #[serde(default)]
    gear_ratio: Option<Number>,
    #[serde(default)]
    motor_inertia: Option<Number>,
    #[serde(default)]
    friction_coulomb: Option<Number>,
    #[serde(default)]
    friction_viscous: Option<Number>,
}

#[derive(Deserialize)]
struct RawLimits {
    #[serde(rename = "positionLower", alias = "lower")]
    lower: Number,
    #[serde(rename = "positionUpper", alias = "upper")]
    upper: Number,
    #[serde(default, rename = "peakTorque", alias = "torque_limit")]
    torque: Option<Number>,
    #[serde(default, alias = "velocity_limit")]
    velocity: Option<Number>,
    #[serde(default, alias = "acceleration_limit")]
    acceleration: Option<Number>,
}

/// Checks values as they are converted, naming the module and element.
struct Checker<'a> {
    module: &'a str,
    element: String,
}

impl Checker<'_> {
    fn place(&self, field: &'static str) -> Place {
        Place {
            module: self.module.to_owned(),
            element: self.element.clone(),
            field,
        }
    }

    /// Not NaN; infinite only if `infinite_ok`.
    fn number(&self, field: &'static str, n: Number, infinite_ok: bool) -> Result<f64> {
        let v = n.0;
        if v.is_nan() || (!infinite_ok && v.is_infinite()) {
            return Err(Error::NonFinite {
                at: self.place(field),
                value: v,
            });
        }
        Ok(v)
    }

    fn finite(&self, field: &'static str, n: Number) -> Result<f64> {
        self.number(field, n, false)
    }

    fn vector(&self, field: &'static str, v: [Number; 3]) -> Result<Vector3<f64>> {
        Ok(Vector3::new(
            self.finite(field, v[0])?,
            self.finite(field, v[1])?,
            self.finite(field, v[2])?,
        ))
    }

    fn matrix3(&self, field: &'static str, m: [[Number; 3]; 3]) -> Result<Matrix3<f64>> {
        let mut out = Matrix3::zeros();
        for (r, row) in m.iter().enumerate() {
            for (c, &x) in row.iter().enumerate() {
                out[(r, c)] = self.finite(field, x)?;
            }
        }
        Ok(out)
    }

    /// A homogeneous transform within [`POSE_TOLERANCE`].
    fn pose(&self, field: &'static str, m: &RawPose) -> Result<Pose> {
        let mut t = Matrix4::zeros();
        for (r, row) in m.iter().enumerate() {
            for (c, &x) in row.iter().enumerate() {
                t[(r, c)] = self.finite(field, x)?;
            }
        }
        let rotation: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into_owned();
        let orthogonality = (rotation * rotation.transpose() - Matrix3::identity()).amax();
        let determinant = (rotation.determinant() - 1.0).abs();
        let last_row = (0..4)
            .map(|c| (t[(3, c)] - if c == 3 { 1.0 } else { 0.0 }).abs())
            .fold(0.0, f64::max);
        let deviation = orthogonality.max(determinant).max(last_row);
        if deviation > POSE_TOLERANCE {
            return Err(Error::NotHomogeneous {
                at: self.place(field),
                deviation,
                tolerance: POSE_TOLERANCE,
            });
        }
        let rotation =
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rotation));
        Ok(Pose::from_parts(
            Translation3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]),
            rotation,
        ))
    }
}

impl RawModule {
    fn validate(self) -> Result<Module> {
        let id = self.header.id.0;
        let header_check = Checker {
            module: &id,
            element: "header".to_owned(),
        };
        let cost = match self.header.cost {
            Some(c) => header_check.finite("cost", c)?,
            None => 0.0,
        };
        let mut bodies = Vec::with_capacity(self.bodies.len());
        let mut connector_ids = HashSet::new();
        for raw in self.bodies {
            let body_id = raw.id.0;
            if bodies.iter().any(|b: &Body| b.id == body_id) {
                return Err(Error::DuplicateElement {
                    module: id,
                    kind: "body",
                    id: body_id,
                });
            }
            let check = Checker {
                module: &id,
                element: format!("body '{body_id}'"),
            };
            let mass_kg = check.finite("mass", raw.mass)?;
            if mass_kg < 0.0 {
                return Err(Error::NegativeMass {
                    at: check.place("mass"),
                    value: mass_kg,
                });
            }
            let centre_of_mass_m = check.vector("r_com", raw.r_com)?;
            let inertia_kg_m2 = check.matrix3("inertia", raw.inertia)?;
            let mut connectors = Vec::with_capacity(raw.connectors.len());
            for c in raw.connectors {
                let connector_id = c.id.0;
                if !connector_ids.insert(connector_id.clone()) {
                    return Err(Error::DuplicateElement {
                        module: id,
                        kind: "connector",
                        id: connector_id,
                    });
                }
                let check = Checker {
                    module: &id,
                    element: format!("connector '{connector_id}' of body '{body_id}'"),
                };
                let body_from_connector = check.pose("pose", &c.pose)?;
                let size = c
                    .size
                    .0
                    .into_iter()
                    .map(|n| check.finite("size", n))
                    .collect::<Result<Vec<_>>>()?;
                connectors.push(Connector {
                    id: connector_id,
                    body_from_connector,
                    gender: c.gender,
                    kind: c.kind,
                    size,
                });
            }
            bodies.push(Body {
                id: body_id,
                mass_kg,
                centre_of_mass_m,
                inertia_kg_m2,
                connectors,
                collision: raw.collision,
                visual: raw.visual,
            });
        }
        let body_names = || {
            bodies
                .iter()
                .map(|b| b.id.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let mut joints: Vec<Joint> = Vec::with_capacity(self.joints.len());
        for raw in self.joints {
            let joint_id = raw.id.0;
            if joints.iter().any(|j| j.id == joint_id) {
                return Err(Error::DuplicateElement {
                    module: id,
                    kind: "joint",
                    id: joint_id,
                });
            }
            let check = Checker {
                module: &id,
                element: format!("joint '{joint_id}'"),
            };
            if raw.passive.0 {
                return Err(Error::PassiveJoint {
                    at: check.place("passive"),
                });
            }
            let find = |field: &'static str, name: &str| {
                bodies
                    .iter()
                    .position(|b| b.id == name)
                    .ok_or_else(|| Error::UnknownBody {
                        at: check.place(field),
                        body: name.to_owned(),
                        bodies: body_names(),
                    })
            };
            let parent = find("parent", &raw.parent.0)?;
            let child = find("child", &raw.child.0)?;
            if parent == child {
                return Err(Error::SameBody {
                    at: check.place("child"),
                    body: raw.child.0,
                });
            }
            let pose = |field: &'static str, p: &Option<RawPose>| match p {
                Some(p) => check.pose(field, p),
                None => Ok(Pose::identity()),
            };
            let optional =
                |field: &'static str, n: Option<Number>, default: f64, infinite_ok: bool| {
                    n.map_or(Ok(default), |n| check.number(field, n, infinite_ok))
                };
            let lower = check.number("limits.positionLower", raw.limits.lower, true)?;
            let upper = check.number("limits.positionUpper", raw.limits.upper, true)?;
            if lower > upper {
                return Err(Error::InvertedLimits {
                    at: check.place("limits"),
                    lower,
                    upper,
                });
            }
            let limits = Limits {
                lower,
                upper,
                velocity: optional("limits.velocity", raw.limits.velocity, f64::INFINITY, true)?,
                torque: optional("limits.peakTorque", raw.limits.torque, f64::INFINITY, true)?,
                acceleration: optional(
                    "limits.acceleration",
                    raw.limits.acceleration,
                    f64::INFINITY,
                    true,
                )?,
            };
            joints.push(Joint {
                kind: raw.kind,
                parent,
                child,
                parent_from_joint: pose("poseParent", &raw.pose_parent)?,
                joint_from_child: pose("poseChild", &raw.pose_child)?,
                limits,
                gear_ratio: optional("gearRatio", raw.gear_ratio, 1.0, false)?,
                motor_inertia_kg_m2: optional("motorInertia", raw.motor_inertia, 0.0, false)?,
                friction_coulomb: optional("frictionCoulomb", raw.friction_coulomb, 0.0, false)?,
                friction_viscous: optional("frictionViscous", raw.friction_viscous, 0.0, false)?,
                id: joint_id,
            });
        }
        let module = Module {
            header: Header {
                id,
                name: self.header.name,
                date: self.header.date,
                author: self.header.author,
                email: self.header.email,
                affiliation: self.header.affiliation,
                cost,
            },
            bodies,
            joints,
        };
        check_tree(&module)?;
        Ok(module)
    }
}

/// The joints must join every body to the first one without a loop.
fn check_tree(module: &Module) -> Result<()> {
    let Some(first) = module.bodies.first() else {
        return Ok(());
    };
    let mut reached = vec![false; module.bodies.len()];
    let mut used = vec![false; module.joints.len()];
    reached[0] = true;
    let mut stack = vec![0];
    while let Some(body) = stack.pop() {
        for (j, joint) in module.joints.iter().enumerate() {
            if used[j] {
                continue;
            }
            let next = if joint.parent == body {
                joint.child
            } else if joint.child == body {
                joint.parent
            } else {
                continue;
            };
            used[j] = true;
            if reached[next] {
                return Err(Error::BodyReachedTwice {
                    module: module.header.id.clone(),
                    body: module.bodies[next].id.clone(),
                    joint: joint.id.clone(),
                });
            }
            reached[next] = true;
            stack.push(next);
        }
    }
    match reached.iter().position(|r| !r) {
        Some(b) => Err(Error::BodyUnreached {
            module: module.header.id.clone(),
            body: module.bodies[b].id.clone(),
            first: first.id.clone(),
        }),
        None => Ok(()),
    }
}

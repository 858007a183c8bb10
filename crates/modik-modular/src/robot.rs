//! A configuration compiled into the geometry crate's [`Chain`]: the
//! automatically generated forward kinematics (SPEC §3).

use std::ops::Range;

use modik_geometry::{Chain, ChainBuilder, JointKind, Pose, translation};
use nalgebra::{Point3, Unit, Vector3};

use crate::catalog::Catalog;
use crate::configuration::{Configuration, LabelStyle, join_labels};
use crate::error::Result;
use crate::module::Module;
use crate::run::JointTrajectory;

/// A configuration of a catalog compiled into a serial [`Chain`]:
///
/// ```text
/// T(q) = Π_k  S_k · J_k(q_k) · E_k
/// ```
///
/// over the modules in order: `S_k` the slot of position k, `J_k` the
/// module's joint motions (one chain joint per degree of freedom, so the 2-DOF
/// rotary module becomes two revolute joints, z then x), `E_k` the
/// translation to its end effector. The chain's forward kinematics and
/// Jacobian are the configuration's; nothing is written by hand.
///
/// Paper: Eq. (50) is this product for the three-stage robot in 1-2-3.
#[derive(Debug, Clone, PartialEq)]
pub struct ModularRobot {
    configuration: Configuration,
    modules: Vec<Module>,
    chain: Chain,
    first_joint: Vec<usize>,
    joint_position: Vec<usize>,
}

impl ModularRobot {
    /// Compiles `configuration` of `catalog`.
    ///
    /// # Panics
    /// If the configuration was not built for `catalog` (an index out of
    /// range).
    ///
    /// # Errors
    /// [`Error::Geometry`](crate::Error::Geometry) if the geometry crate
    /// rejects the chain (it cannot for a validated catalog).
    #[track_caller]
    pub fn new(catalog: &Catalog, configuration: &Configuration) -> Result<Self> {
        let modules: Vec<Module> = configuration
            .indices()
            .iter()
            .map(|&i| catalog.modules()[i].clone())
            .collect();
        let mut builder = ChainBuilder::new();
        let mut first_joint = Vec::with_capacity(modules.len());
        let mut joint_position = Vec::new();
        for (position, module) in modules.iter().enumerate() {
            builder.fixed(&catalog.slot(position));
            first_joint.push(builder.joint_count());
            let suffixes: Vec<String> = module
                .joints()
                .iter()
                .map(|mj| joint_suffix(mj.kind, &mj.axis))
                .collect();
            for (k, mj) in module.joints().iter().enumerate() {
                // Two joints of a module along one basis axis, or along
                // two other directions, are numbered apart: a chain's (and
                // a URDF robot's) joint names are unique.
                let suffix = &suffixes[k];
                let name = if suffixes.iter().filter(|&other| other == suffix).count() > 1 {
                    format!("{}.{suffix}_{k}", module.label())
                } else {
                    format!("{}.{suffix}", module.label())
                };
                builder.joint(name, mj.kind, mj.axis, mj.range);
                joint_position.push(position);
            }
            builder.fixed(&translation(*module.end_effector_m()));
        }
        let chain = builder.build()?;
        Ok(Self {
            configuration: configuration.clone(),
            modules,
            chain,
            first_joint,
            joint_position,
        })
    }

    /// The generated chain: its `forward_kinematics`, `joint_frames_into`
    /// and `jacobian_into` are the configuration's.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// The configuration compiled.
    pub fn configuration(&self) -> &Configuration {
        &self.configuration
    }

    /// The modules in configuration order.
    pub fn modules(&self) -> &[Module] {
        &self.modules
    }

    /// The paper's label, e.g. `(1234)` or `(1-2-3)`.
    pub fn label(&self, style: LabelStyle) -> String {
        join_labels(self.modules.iter().map(Module::label), style)
    }

    /// Number of chain joints (sum of the modules' degrees of freedom).
    pub fn dof(&self) -> usize {
        self.chain.dof()
    }

    /// The chain joints of the module at `position`.
    ///
    /// # Panics
    /// If `position` is not a position of the configuration.
    #[track_caller]
    pub fn joints_of(&self, position: usize) -> Range<usize> {
        let start = self.first_joint[position];
        start..start + self.modules[position].dof()
    }

    /// The configuration position of the module that owns chain joint `joint`.
    ///
    /// # Panics
    /// If `joint` is not a joint of the chain.
    #[track_caller]
    pub fn position_of_joint(&self, joint: usize) -> usize {
        self.joint_position[joint]
    }

    /// The chain index of degree of freedom `dof` of the module labelled
    /// `label`, if the configuration has it.
    pub fn joint_index(&self, label: &str, dof: usize) -> Option<usize> {
        let position = self.modules.iter().position(|m| m.label() == label)?;
        (dof < self.modules[position].dof()).then(|| self.first_joint[position] + dof)
    }

    /// The centre of mass of every module at joint values `q`, in the base
    /// frame: `out[k]` for position k. `frames` is scratch space for the
    /// chain's joint frames.
    ///
    /// # Panics
    /// If `q.len()` or `frames.len()` differ from [`ModularRobot::dof`] or
    /// `out.len()` from the number of modules.
    #[track_caller]
    pub fn centres_of_mass_into(&self, q: &[f64], frames: &mut [Pose], out: &mut [Point3<f64>]) {
        assert_eq!(
            out.len(),
            self.modules.len(),
            "out must hold one point per module"
        );
        self.chain.joint_frames_into(q, frames);
        for (position, (module, point)) in self.modules.iter().zip(out.iter_mut()).enumerate() {
            let last = self.joints_of(position).end - 1;
            *point = frames[last] * Point3::from(*module.centre_of_mass_m());
        }
    }

    /// The centre of mass of every module at every sample of `trajectory`,
    /// sample-major: entry `k · modules + position`.
    ///
    /// # Panics
    /// If the trajectory has a joint count other than [`ModularRobot::dof`].
    #[track_caller]
    pub fn centres_of_mass_along(&self, trajectory: &JointTrajectory) -> Vec<Point3<f64>> {
        let count = self.modules.len();
        let mut frames = vec![Pose::identity(); self.dof()];
        let mut out = vec![Point3::origin(); count * trajectory.sample_count()];
        for (k, chunk) in out.chunks_mut(count).enumerate() {
            self.centres_of_mass_into(trajectory.sample(k), &mut frames, chunk);
        }
        out
    }
}

/// `d_x`, `theta_z`, … for a basis axis; `d_axis` or `theta_axis` for any
/// other direction (a module's joints with one suffix are numbered apart by
/// their index in the module: `d_axis_0`, `d_axis_1`).
fn joint_suffix(kind: JointKind, axis: &Unit<Vector3<f64>>) -> String {
    let prefix = match kind {
        JointKind::Prismatic => "d",
        JointKind::Revolute => "theta",
    };
    let basis = [
        (Vector3::x(), "x"),
        (Vector3::y(), "y"),
        (Vector3::z(), "z"),
        (-Vector3::x(), "-x"),
        (-Vector3::y(), "-y"),
        (-Vector3::z(), "-z"),
    ];
    let name = basis
        .iter()
        .find(|(b, _)| axis.into_inner() == *b)
        .map_or("axis", |(_, n)| n);
    format!("{prefix}_{name}")
}

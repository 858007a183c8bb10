//! The cost of a configuration along a path (SPEC §5).

use modik_geometry::{JointKind, Pose};
use modik_modular::{ConfigurationRun, ModularRobot};
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// How the cost terms are weighted into one number.
///
/// The terms have different units (kg m², kg m² rad², m²); the paper adds
/// them unweighted (Eq. (41)), which is [`CostWeights::paper`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CostWeights {
    /// Weight of the actuation term, per kg m².
    pub actuation: f64,
    /// Weight of the inertia penalty, per kg m² rad².
    pub inertia: f64,
    /// Weight of the path-error term, per m².
    pub error: f64,
}

impl CostWeights {
    /// Every weight 1: the paper's sum. Paper: Eq. (41).
    pub fn paper() -> Self {
        Self {
            actuation: 1.0,
            inertia: 1.0,
            error: 1.0,
        }
    }

    /// Checks that every weight is finite and non-negative.
    ///
    /// # Errors
    /// [`Error::InvalidWeight`] naming the weight.
    pub fn validate(&self) -> Result<()> {
        for (name, value) in [
            ("actuation", self.actuation),
            ("inertia", self.inertia),
            ("error", self.error),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::InvalidWeight { name, value });
            }
        }
        Ok(())
    }
}

/// The three terms of the cost, kept apart, each including the `½` of
/// Eq. (41) and summed over the N samples of the path:
///
/// ```text
/// actuation = ½ Σ_t Σ_{prismatic j} m(j) (q_j(t) − q_j(0))²              (x̃ᵀMx̃ + ỹᵀMỹ + z̃ᵀMz̃)
/// inertia   = ½ Σ_t Σ_{revolute k} (I_k + Σ_{i after k} m_i d_{i,k}(t)²) θ̃_k(t)²     (I_p)
/// error     = ½ Σ_t |E(t)|²,   E = p_actual − p_IK                        (E_x² + E_y² + E_z²)
/// ```
///
/// - `m(j)` is the mass of the module that owns joint j (`M = diag(m)`).
/// - `I_k = w_kᵀ I_c w_k` is the inertia of joint k's own module about its
///   centre of mass, taken about the joint's axis `w_k`.
/// - `d_{i,k}(t)` is the distance of module i's centre of mass from joint
///   k's axis at sample t, for the modules mounted after joint k's module
///   (between the rotary joint and the path): the parallel-axis theorem's
///   distance between the axis and the parallel axis through the centre of
///   mass.
/// - `θ̃_k(t)` is joint k's angular displacement from its start value.
/// - `E(t)` is the tool's error against its placed target at sample t,
///   `target_t − FK(q(t))` (Eqs. (45)–(48); see `modik_modular::Placement`).
///
/// Paper: Eqs. (41)–(48), with the parallel-axis reading of Eq. (44) of
/// SPEC §5 (the paper's Eq. (44) weights each joint's own θ, which is zero for
/// prismatic joints).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CostTerms {
    /// Mass-weighted squared joint travel, kg m².
    pub actuation: f64,
    /// Inertia penalty, kg m² rad².
    pub inertia: f64,
    /// Squared path error, m².
    pub error: f64,
}

impl CostTerms {
    /// The terms of `run`, a run of `robot` along a path.
    ///
    /// # Panics
    /// If `run` was not produced for `robot` (a joint count that differs
    /// from the robot's).
    #[track_caller]
    pub fn of_run(robot: &ModularRobot, run: &ConfigurationRun) -> Self {
        let trajectory = &run.trajectory;
        assert_eq!(
            trajectory.joint_count(),
            robot.dof(),
            "the run's joint count differs from the robot's"
        );
        let joints = robot.chain().joints();
        let mass_of_joint = |j: usize| robot.modules()[robot.position_of_joint(j)].mass_kg();
        let samples = trajectory.sample_count();

        let mut actuation = 0.0;
        for (j, joint) in joints.iter().enumerate() {
            let mass = mass_of_joint(j);
            if joint.kind == JointKind::Prismatic && mass != 0.0 {
                let travel: f64 = (0..samples)
                    .map(|k| trajectory.displacement(k, j).powi(2))
                    .sum();
                actuation += mass * travel;
            }
        }

        let error: f64 = run.error.per_sample_m.iter().map(|e| e * e).sum();

        Self {
            actuation: 0.5 * actuation,
            inertia: 0.5 * inertia_penalty(robot, run),
            error: 0.5 * error,
        }
    }

    /// `w_a · actuation + w_i · inertia + w_e · error`.
    pub fn weighted(&self, weights: &CostWeights) -> f64 {
        weights.actuation * self.actuation
            + weights.inertia * self.inertia
            + weights.error * self.error
    }
}

/// `Σ_t I_p(t)` without the ½ (see [`CostTerms`]).
fn inertia_penalty(robot: &ModularRobot, run: &ConfigurationRun) -> f64 {
    let trajectory = &run.trajectory;
    let joints = robot.chain().joints();
    let modules = robot.modules();
    // Revolute joints that can contribute: their module has an inertia
    // tensor or a module after it has mass (the others add exactly 0, and
    // skipping them spares a chain walk per sample for massless pools).
    let revolute: Vec<usize> = (0..joints.len())
        .filter(|&j| {
            let position = robot.position_of_joint(j);
            joints[j].kind == JointKind::Revolute
                && (modules[position].inertia_kg_m2().amax() != 0.0
                    || modules[position + 1..].iter().any(|m| m.mass_kg() != 0.0))
        })
        .collect();
    if revolute.is_empty() {
        return 0.0;
    }
    let mut frames = vec![Pose::identity(); robot.dof()];
    let mut centres = vec![Point3::origin(); modules.len()];
    let mut total = 0.0;
    for k in 0..trajectory.sample_count() {
        let moved = revolute
            .iter()
            .any(|&j| trajectory.displacement(k, j) != 0.0);
        if !moved {
            continue;
        }
        let q = trajectory.sample(k);
        robot.centres_of_mass_into(q, &mut frames, &mut centres);
        for &j in &revolute {
            let theta = trajectory.displacement(k, j);
            if theta == 0.0 {
                continue;
            }
            let position = robot.position_of_joint(j);
            let frame = &frames[j];
            let axis = frame.rotation * joints[j].axis.into_inner();
            let origin = Point3::from(frame.translation.vector);
            // The module's inertia tensor is given in its frame after its
            // motion, the frame of its last joint.
            let module_frame = &frames[robot.joints_of(position).end - 1];
            let local_axis = module_frame.rotation.inverse() * axis;
            let own = local_axis.dot(&(modules[position].inertia_kg_m2() * local_axis));
            let carried: f64 = modules
                .iter()
                .zip(&centres)
                .skip(position + 1)
                .map(|(module, centre)| {
                    let r = centre - origin;
                    let off_axis = r - axis * axis.dot(&r);
                    module.mass_kg() * off_axis.norm_squared()
                })
                .sum();
            total += (own + carried) * theta * theta;
        }
    }
    total
}

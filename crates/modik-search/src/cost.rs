//! The cost of a configuration along a path (SPEC §5).

use modik_geometry::Pose;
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
///
/// The default is every term 0: the terms of a run without samples.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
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
        let mut sum = CostSum::new(robot);
        for (k, &error_m) in run.error.per_sample_m.iter().enumerate() {
            sum.add(trajectory.sample(k), error_m);
        }
        sum.terms()
    }

    /// `w_a · actuation + w_i · inertia + w_e · error`.
    pub fn weighted(&self, weights: &CostWeights) -> f64 {
        weights.actuation * self.actuation
            + weights.inertia * self.inertia
            + weights.error * self.error
    }
}

/// The cost terms of a run summed sample by sample, as the samples come:
/// [`CostTerms::of_run`] is this sum over every sample.
///
/// Every sample adds a non-negative amount to each term, and a rounded sum
/// never decreases when a non-negative number is added, so the terms after
/// any sample are at most the run's: a lower bound that lets a run be
/// stopped once what it has cost so far rules it out.
#[derive(Debug, Clone)]
pub struct CostSum<'r> {
    robot: &'r ModularRobot,
    /// The first sample's joint values, from which displacements count.
    start: Option<Vec<f64>>,
    /// The prismatic joints whose module has mass, with that mass.
    prismatic: Vec<(usize, f64)>,
    /// The revolute joints that can contribute: their module has an inertia
    /// tensor or a module after it has mass (the others add exactly 0, and
    /// skipping them spares a chain walk per sample for massless pools).
    revolute: Vec<usize>,
    frames: Vec<Pose>,
    centres: Vec<Point3<f64>>,
    /// Number of samples added.
    samples: usize,
    /// The sums without the ½.
    actuation: f64,
    inertia: f64,
    error: f64,
}

impl<'r> CostSum<'r> {
    /// An empty sum for runs of `robot`.
    pub fn new(robot: &'r ModularRobot) -> Self {
        let joints = robot.chain().joints();
        let modules = robot.modules();
        let prismatic = (0..joints.len())
            .filter(|&j| joints[j].kind.translates())
            .map(|j| (j, modules[robot.position_of_joint(j)].mass_kg()))
            .filter(|&(_, mass)| mass != 0.0)
            .collect();
        let revolute: Vec<usize> = (0..joints.len())
            .filter(|&j| {
                let position = robot.position_of_joint(j);
                joints[j].kind.rotates()
                    && (modules[position].inertia_kg_m2().amax() != 0.0
                        || modules[position + 1..].iter().any(|m| m.mass_kg() != 0.0))
            })
            .collect();
        let (frames, centres) = if revolute.is_empty() {
            (Vec::new(), Vec::new())
        } else {
            (
                vec![Pose::identity(); robot.dof()],
                vec![Point3::origin(); modules.len()],
            )
        };
        Self {
            robot,
            start: None,
            prismatic,
            revolute,
            frames,
            centres,
            samples: 0,
            actuation: 0.0,
            inertia: 0.0,
            error: 0.0,
        }
    }

    /// Adds the next sample: its joint values `q` and the tool's error
    /// `|E|` there, m. The first sample is the start of the displacements.
    ///
    /// # Panics
    /// If `q` does not have one value per joint of the robot.
    #[track_caller]
    pub fn add(&mut self, q: &[f64], error_m: f64) {
        assert_eq!(q.len(), self.robot.dof(), "one value per joint");
        self.samples += 1;
        self.error += error_m * error_m;
        let Some(start) = &self.start else {
            // Every displacement is zero at the first sample.
            self.start = Some(q.to_vec());
            return;
        };
        for &(j, mass) in &self.prismatic {
            self.actuation += mass * (q[j] - start[j]).powi(2);
        }
        if !self.revolute.iter().any(|&j| q[j] != start[j]) {
            return;
        }
        let robot = self.robot;
        let joints = robot.chain().joints();
        let modules = robot.modules();
        robot.centres_of_mass_into(q, &mut self.frames, &mut self.centres);
        for &j in &self.revolute {
            let theta = q[j] - start[j];
            if theta == 0.0 {
                continue;
            }
            let position = robot.position_of_joint(j);
            let frame = &self.frames[j];
            let axis = frame.rotation * joints[j].axis.into_inner();
            let origin = Point3::from(frame.translation.vector);
            // The module's inertia tensor is given in its frame after its
            // motion, the frame of its last joint.
            let module_frame = &self.frames[robot.joints_of(position).end - 1];
            let local_axis = module_frame.rotation.inverse() * axis;
            let own = local_axis.dot(&(modules[position].inertia_kg_m2() * local_axis));
            let carried: f64 = modules
                .iter()
                .zip(&self.centres)
                .skip(position + 1)
                .map(|(module, centre)| {
                    let r = centre - origin;
                    let off_axis = r - axis * axis.dot(&r);
                    module.mass_kg() * off_axis.norm_squared()
                })
                .sum();
            self.inertia += (own + carried) * theta * theta;
        }
    }

    /// Number of samples added.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// The terms of the samples added so far.
    pub fn terms(&self) -> CostTerms {
        CostTerms {
            actuation: 0.5 * self.actuation,
            inertia: 0.5 * self.inertia,
            error: 0.5 * self.error,
        }
    }
}

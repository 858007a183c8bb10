//! The simple robot's inverse kinematics by Paden–Kahan subproblem 2
//! (SPEC §4): the path's global increments, and the step that follows a placed
//! path with any configuration that has the rotary module.

use modik_geometry::{AnglePair, Branch, Pose, Solution, Subproblem2Kind, subproblem2};
use modik_path::Path;
use nalgebra::{Point3, Unit, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::module::ModuleKind;
use crate::placement::Placed;
use crate::robot::ModularRobot;
use crate::run::{Aim, ConfigurationRun, RunRecorder};
use crate::split::{Splitter, clamp_increment};

/// Which of subproblem 2's two solutions a step takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BranchRule {
    /// The solution with the smaller `|θ_z| + |θ_x|`.
    SmallestMagnitude,
    /// The solution closest (in `|Δθ_z| + |Δθ_x|`) to the previous step's
    /// increments; the smallest one at the first step.
    ClosestToPrevious,
}

modik_geometry::impl_names!(BranchRule, "branch rule");

impl BranchRule {
    /// Every rule, the default first.
    pub const ALL: [BranchRule; 2] = [BranchRule::SmallestMagnitude, BranchRule::ClosestToPrevious];

    /// The rule's name, as JSON writes it: `smallest-magnitude`,
    /// `closest-to-previous`.
    pub fn name(self) -> &'static str {
        match self {
            BranchRule::SmallestMagnitude => "smallest-magnitude",
            BranchRule::ClosestToPrevious => "closest-to-previous",
        }
    }

    /// The solution of `solved` this rule takes after `previous`.
    fn choose(
        self,
        solved: &modik_geometry::Subproblem2,
        previous: Option<&AnglePair>,
    ) -> Solution {
        match (self, previous) {
            (BranchRule::ClosestToPrevious, Some(previous)) => solved.closest_to(previous),
            _ => solved.smallest(),
        }
    }
}

/// Settings of [`simple_ik`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SimpleIkSettings {
    /// The rotary centre `r` through which both rotation axes pass, m.
    pub rotary_centre_m: Point3<f64>,
    /// How to choose between the two solutions.
    pub branch_rule: BranchRule,
}

impl SimpleIkSettings {
    /// The paper's reading: the rotary centre at the origin
    /// (`r = [0, 0, 0, 1]ᵀ`, Eq. (13) context), the smaller solution.
    pub fn paper() -> Self {
        Self {
            rotary_centre_m: Point3::origin(),
            branch_rule: BranchRule::SmallestMagnitude,
        }
    }
}

/// How a step's rotation was found.
#[derive(Debug, Clone, PartialEq)]
pub enum StepStatus {
    /// Subproblem 2 gave the rotation, exactly or approximately.
    Solved(Subproblem2Kind),
    /// `p` lies on the x axis or `q` on the z axis through the rotary
    /// centre, so an angle is undetermined: the step does not rotate and the
    /// translation takes it all.
    Degenerate(modik_geometry::Error),
}

/// One step `p → q` of the simple robot: rotation increments, the
/// translation, and how they were found.
///
/// The full robot's step motion is `x ↦ r + R (x − r) + d` with
/// `R = R_z(θ_z) R_x(θ_x)` about the rotary centre r, and
/// `d = (q − r) − R (p − r)` takes `p` exactly to `q`.
///
/// Paper: Eqs. (12)–(22).
#[derive(Debug, Clone, PartialEq)]
pub struct IkStep {
    angles: AnglePair,
    translation: Vector3<f64>,
    branch: Branch,
    status: StepStatus,
}

impl IkStep {
    /// Rotation increment about z, rad.
    pub fn theta_z(&self) -> f64 {
        self.angles.theta_1
    }

    /// Rotation increment about the local x axis, rad.
    pub fn theta_x(&self) -> f64 {
        self.angles.theta_2
    }

    /// Both rotation increments, `(θ_z, θ_x)` as `(θ₁, θ₂)`.
    pub fn angles(&self) -> AnglePair {
        self.angles
    }

    /// Translation increment `d`, m.
    pub fn translation(&self) -> Vector3<f64> {
        self.translation
    }

    /// The solution taken (`Plus` when both coincide or none was found).
    pub fn branch(&self) -> Branch {
        self.branch
    }

    /// How the rotation was found.
    pub fn status(&self) -> &StepStatus {
        &self.status
    }

    /// Whether subproblem 2 had two distinct solutions to choose from: two
    /// exact ones, or an approximate step whose circles meet twice
    /// (`γ² > 0`, `|p − r| ≠ |q − r|`), as almost every step of a path not
    /// on a sphere about the rotary centre is.
    pub fn had_two_branches(&self) -> bool {
        match self.status {
            StepStatus::Solved(Subproblem2Kind::TwoSolutions) => true,
            StepStatus::Solved(Subproblem2Kind::Approximate { gamma_squared, .. }) => {
                gamma_squared > 0.0
            }
            StepStatus::Solved(Subproblem2Kind::OneSolution) | StepStatus::Degenerate(_) => false,
        }
    }

    /// `R = R_z(θ_z) R_x(θ_x)`.
    pub fn rotation(&self) -> UnitQuaternion<f64> {
        rotation_zx(&self.angles)
    }

    /// The full simple robot's step motion `x ↦ R x + (d + r − R r)`.
    pub fn motion(&self, rotary_centre_m: &Point3<f64>) -> Pose {
        let r = rotary_centre_m.coords;
        let rotation = self.rotation();
        Pose::from_parts((self.translation + r - rotation * r).into(), rotation)
    }
}

/// `R_z(θ₁) R_x(θ₂)`.
fn rotation_zx(angles: &AnglePair) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angles.theta_1)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), angles.theta_2)
}

/// One step of the simple robot's inverse kinematics: subproblem 2 with
/// `a1 = z`, `a2 = x` through the rotary centre, then `d = q − R p`;
/// `previous` is the last step's angles, for [`BranchRule::ClosestToPrevious`].
///
/// Paper: Eqs. (12)–(22); SPEC §4.
pub fn ik_step(
    p: &Point3<f64>,
    q: &Point3<f64>,
    previous: Option<&AnglePair>,
    settings: &SimpleIkSettings,
) -> IkStep {
    let r = settings.rotary_centre_m;
    let (pr, qr) = (p - r, q - r);
    match subproblem2(&Vector3::z_axis(), &Vector3::x_axis(), &pr, &qr) {
        Ok(solved) => {
            let Solution { branch, angles } = settings.branch_rule.choose(&solved, previous);
            IkStep {
                angles,
                // d = (q − r) − R (p − r).
                translation: qr - rotation_zx(&angles) * pr,
                branch,
                status: StepStatus::Solved(solved.kind()),
            }
        }
        Err(reason) => IkStep {
            angles: AnglePair {
                theta_1: 0.0,
                theta_2: 0.0,
            },
            translation: q - p,
            branch: Branch::Plus,
            status: StepStatus::Degenerate(reason),
        },
    }
}

/// The simple robot's inverse kinematic map of a path: one [`IkStep`] per
/// segment, with the steps that needed attention listed.
#[derive(Debug, Clone, PartialEq)]
pub struct SimpleIkMap {
    path: Path,
    settings: SimpleIkSettings,
    steps: Vec<IkStep>,
    approximate_steps: Vec<usize>,
    degenerate_steps: Vec<usize>,
    branch_flips: Vec<usize>,
}

impl SimpleIkMap {
    /// The mapped path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The settings used.
    pub fn settings(&self) -> &SimpleIkSettings {
        &self.settings
    }

    /// Step k takes `p_k` to `p_{k+1}`, `k = 0..n−1`.
    pub fn steps(&self) -> &[IkStep] {
        &self.steps
    }

    /// Steps without an exact rotation ([`Subproblem2Kind::Approximate`]:
    /// the circles miss, or `|p − r| ≠ |q − r|`); the translation takes the
    /// rest.
    pub fn approximate_steps(&self) -> &[usize] {
        &self.approximate_steps
    }

    /// Steps where an angle was undetermined (a point on an axis).
    pub fn degenerate_steps(&self) -> &[usize] {
        &self.degenerate_steps
    }

    /// Steps that took the other branch than the step before, both with
    /// two solutions to choose from ([`IkStep::had_two_branches`], exact or
    /// approximate).
    pub fn branch_flips(&self) -> &[usize] {
        &self.branch_flips
    }
}

/// The simple robot's inverse kinematics along `path` (SPEC §4).
///
/// # Errors
/// [`Error::InvalidSetting`] for a non-finite rotary centre.
pub fn simple_ik(path: &Path, settings: &SimpleIkSettings) -> Result<SimpleIkMap> {
    if let Some(&value) = settings.rotary_centre_m.iter().find(|v| !v.is_finite()) {
        return Err(Error::InvalidSetting {
            name: "rotary_centre_m",
            value,
        });
    }
    let points = path.points();
    let mut steps: Vec<IkStep> = Vec::with_capacity(points.len() - 1);
    let (mut approximate_steps, mut degenerate_steps, mut branch_flips) =
        (Vec::new(), Vec::new(), Vec::new());
    for (k, w) in points.windows(2).enumerate() {
        let step = ik_step(&w[0], &w[1], steps.last().map(|s| &s.angles), settings);
        match step.status {
            StepStatus::Solved(Subproblem2Kind::Approximate { .. }) => approximate_steps.push(k),
            StepStatus::Degenerate(_) => degenerate_steps.push(k),
            StepStatus::Solved(_) => {}
        }
        if let Some(prev) = steps.last()
            && prev.had_two_branches()
            && step.had_two_branches()
            && prev.branch != step.branch
        {
            branch_flips.push(k);
        }
        steps.push(step);
    }
    Ok(SimpleIkMap {
        path: path.clone(),
        settings: *settings,
        steps,
        approximate_steps,
        degenerate_steps,
        branch_flips,
    })
}

/// Whether [`follow_simple`]'s step model covers every joint of `robot`:
/// its revolute joints must be those of one `rotary_zx` module (prismatic
/// joints take the translation).
///
/// # Errors
/// [`Error::MethodDoesNotApply`] naming the first revolute joint outside the
/// first `rotary_zx` module.
pub fn simple_ik_applies(robot: &ModularRobot) -> Result<()> {
    let rotary = rotary_joints(robot);
    let joints = robot.chain().joints();
    match joints
        .iter()
        .enumerate()
        .find(|(j, joint)| joint.kind.rotates() && !rotary.contains(j))
    {
        Some((joint, j)) => Err(Error::MethodDoesNotApply {
            method: "simple-ik",
            joint,
            name: j.name.clone(),
            reason: "subproblem 2 turns only the joints of one rotary_zx module",
        }),
        None => Ok(()),
    }
}

/// The chain joints of the configuration's first `rotary_zx` module (z,
/// then x), or an empty range.
fn rotary_joints(robot: &ModularRobot) -> std::ops::Range<usize> {
    robot
        .modules()
        .iter()
        .position(|m| m.kind() == ModuleKind::RotaryZx)
        .map_or(0..0, |position| robot.joints_of(position))
}

/// Follows a placed path with `robot` by the simple robot's step, in
/// absolute joint values from `q_start`: at every sample k (the first
/// included, which is a step from the start), towards the point `y_k` that
/// `aim` gives (the target, or the path's increment from where the tool is),
///
/// ```text
/// x   = tool position of T(q)
/// c, a₁, a₂ = centre and world axes of the rotary_zx module's z and x
///       joints at q (both axes pass through c)
/// (Δθ_z, Δθ_x) = SP2(a₁, a₂, x − c → y_k − c), clamped to the ranges
/// x'  = tool position of T(q + Δθ)
/// Σ_j s_j w_j ≈ y_k − x'           prismatic increments along their world
///       directions at q + Δθ, shared per direction in proportion to the
///       ranges, clamped
/// q ← q + Δθ + s,   p̂_k = x' + Σ_j s_j w_j = tool position of T(q)
/// ```
///
/// The rotation is subproblem 2 about the module's actual centre and axes,
/// whatever the slots and end-effector offsets before and after it: turning
/// the z joint by Δθ_z and the x joint by Δθ_x moves the tool by
/// `R(a₁, Δθ_z) R(a₂, Δθ_x)` about c, because a₂ is the x joint's axis
/// after the z joint's turn. A prismatic joint translates everything after
/// it along its world direction and turns nothing, so the shift is exact.
/// Hence `p̂_k` is the configuration's own forward kinematics at the reported
/// joint values (to round-off), and the error at sample k is
/// `|target_k − p̂_k|`. With [`Aim::Target`] what the ranges or the missing
/// modules cannot do is error at that sample only: the next step aims at
/// the next target from where the tool is. Paper: Eqs. (12)–(22), read in
/// absolute joint space (SPEC §4).
///
/// # Errors
/// [`Error::MethodDoesNotApply`] when a revolute joint lies outside the
/// first `rotary_zx` module ([`simple_ik_applies`]).
///
/// # Panics
/// If `q_start` or the placed chain do not fit `robot`.
#[track_caller]
pub fn follow_simple(
    robot: &ModularRobot,
    placed: &Placed,
    q_start: &[f64],
    branch_rule: BranchRule,
    aim: Aim,
) -> Result<ConfigurationRun> {
    simple_ik_applies(robot)?;
    let chain = &placed.chain;
    let joints = chain.joints();
    let dof = chain.dof();
    assert_eq!(q_start.len(), dof, "one start value per joint");
    let rotary = rotary_joints(robot);
    let mut q = q_start.to_vec();
    let mut frames = vec![Pose::identity(); dof];
    let mut increments = vec![0.0; dof];
    let mut splitter = Splitter::default();
    let mut recorder = RunRecorder::new(dof, placed.targets.len());
    let mut previous: Option<AnglePair> = None;
    let mut last = Point3::from(chain.forward_kinematics(q_start).translation.vector);
    for k in 0..placed.targets.len() {
        let goal = aim.point(&placed.targets, k, &last);
        let mut clamped = false;
        if !rotary.is_empty() {
            let (jz, jx) = (rotary.start, rotary.start + 1);
            let tool = chain.joint_frames_into(&q, &mut frames).translation.vector;
            let centre = frames[jz].translation.vector;
            let a1 = Unit::new_unchecked(chain.world_axis(jz, &frames[jz]));
            let a2 = Unit::new_unchecked(chain.world_axis(jx, &frames[jx]));
            let (p, to) = (tool - centre, goal.coords - centre);
            // An undetermined angle (the tool on an axis through c) turns
            // nothing: the translation takes the step.
            let angles = subproblem2(&a1, &a2, &p, &to).map_or(
                AnglePair {
                    theta_1: 0.0,
                    theta_2: 0.0,
                },
                |solved| branch_rule.choose(&solved, previous.as_ref()).angles,
            );
            previous = Some(angles);
            for (j, angle) in [(jz, angles.theta_1), (jx, angles.theta_2)] {
                let (granted, cut) = clamp_increment(angle, joints[j].limits, q[j]);
                q[j] += granted;
                clamped |= cut;
            }
        }
        // The slides from x' = the tool at q + Δθ.
        let (reached, cut) = splitter.translate(chain, &mut q, &goal, &mut frames, &mut increments);
        clamped |= cut;
        recorder.record(k, &q, reached, &goal, clamped);
        last = reached;
    }
    Ok(recorder.finish(joints, &placed.targets))
}

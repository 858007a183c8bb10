//! The simple robot's inverse kinematics by Paden–Kahan subproblem 2 (SPEC
//! §4) and the replay of its increments through a configuration's generated
//! forward kinematics.

use modik_geometry::{
    AnglePair, FullAngle, HalfAngle, Pose, RevoluteSkeleton, Subproblem2, Subproblem2Branch,
    Subproblem2Kind, Subproblem2Smallest, subproblem2, subproblem2_smallest,
};
use modik_path::Path;
use nalgebra::{Point3, Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::module::ModuleKind;
use crate::robot::ModularRobot;
use crate::run::{ConfigurationRun, JointStart, RunRecorder};
use crate::split::{Splitter, clamp_increment};

/// Which of subproblem 2's two solutions a step takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum BranchRule {
    /// The solution with the smaller `|θ_z| + |θ_x|`.
    SmallestMagnitude,
    /// The solution closest (in `|Δθ_z| + |Δθ_x|`) to the previous step's
    /// increments; the smallest one at the first step.
    ClosestToPrevious,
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
    /// (`r = [0, 0, 0, 1]ᵀ`, Eq. 13 context), the smaller solution.
    pub fn paper() -> Self {
        Self {
            rotary_centre_m: Point3::origin(),
            branch_rule: BranchRule::SmallestMagnitude,
        }
    }
}

/// Subproblem 2's `+γ` or `−γ` solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Branch {
    /// `c = α a1 + β a2 + γ a3`.
    Plus,
    /// `c = α a1 + β a2 − γ a3`.
    Minus,
}

/// How a step's rotation was found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum StepStatus {
    /// Two exact rotations (`γ² > 0`); the branch rule chose one.
    TwoSolutions,
    /// One exact rotation (`γ² = 0` to rounding).
    OneSolution,
    /// No rotation takes `p` exactly to `q` (`γ² < 0`): `γ = 0` gives the
    /// least-squares rotation and the translation takes the rest.
    LeastSquares {
        /// The negative `γ²`, m².
        gamma_squared_m2: f64,
    },
    /// `p` lies on the x axis or `q` on the z axis through the rotary
    /// centre, so an angle is undetermined: the step does not rotate and the
    /// translation takes it all.
    Degenerate {
        /// What subproblem 2 reported (boxed, so that a step stays small).
        reason: Box<str>,
    },
}

/// One step `p → q` of the simple robot: rotation increments, the
/// translation, and how they were found.
///
/// The full robot's step motion is `x ↦ r + R (x − r) + d` with
/// `R = R_z(θ_z) R_x(θ_x)` about the rotary centre r, and
/// `d = (q − r) − R (p − r)` takes `p` exactly to `q`.
///
/// Paper: Eqs. (11)–(22).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IkStep {
    /// Rotation increment about z, rad.
    pub theta_z: f64,
    /// Rotation increment about the local x axis, rad.
    pub theta_x: f64,
    /// Translation increment `d`, m.
    pub translation: Vector3<f64>,
    /// Sine and cosine of `θ_z / 2`: `R_z(θ_z)`, kept so that replays turn
    /// every configuration's rotary joint without recomputing them.
    pub half_angle_z: HalfAngle,
    /// Sine and cosine of `θ_x / 2`.
    pub half_angle_x: HalfAngle,
    /// The solution taken (`Plus` when both coincide).
    pub branch: Branch,
    /// How the rotation was found.
    pub status: StepStatus,
}

impl IkStep {
    /// `R = R_z(θ_z) R_x(θ_x)`, in closed form from the half angles:
    /// `(c_z, s_z e_z)(c_x, s_x e_x) = (c_z c_x, c_z s_x, s_z s_x, s_z c_x)`.
    #[inline]
    pub fn rotation(&self) -> UnitQuaternion<f64> {
        rotation_zx(self.half_angle_z, self.half_angle_x)
    }

    /// The full simple robot's step motion `x ↦ R x + (d + r − R r)`.
    pub fn motion(&self, rotary_centre_m: &Point3<f64>) -> Pose {
        let r = rotary_centre_m.coords;
        let rotation = self.rotation();
        // About the origin (the paper's centre) the rotation moves no centre.
        let translation = if r == Vector3::zeros() {
            self.translation
        } else {
            self.translation + r - rotation * r
        };
        Pose::from_parts(translation.into(), rotation)
    }
}

/// `R_z(θ_z) R_x(θ_x)` from the half angles.
#[inline]
fn rotation_zx(z: HalfAngle, x: HalfAngle) -> UnitQuaternion<f64> {
    UnitQuaternion::new_unchecked(Quaternion::new(
        z.cos * x.cos,
        z.cos * x.sin,
        z.sin * x.sin,
        z.sin * x.cos,
    ))
}

/// One step of the simple robot's inverse kinematics: subproblem 2 with
/// `a1 = z`, `a2 = x` through the rotary centre, then `d = q − R p`.
///
/// Paper: Eqs. (11)–(22); SPEC §4.
pub fn ik_step(
    p: &Point3<f64>,
    q: &Point3<f64>,
    previous: Option<&IkStep>,
    settings: &SimpleIkSettings,
) -> IkStep {
    let r = settings.rotary_centre_m;
    let (pr, qr) = (p - r, q - r);
    let (z, x) = (Vector3::z_axis(), Vector3::x_axis());
    let solved = match (settings.branch_rule, previous) {
        (BranchRule::ClosestToPrevious, Some(prev)) => {
            subproblem2(&z, &x, &pr, &qr).map(|solution| closest_to(&solution, prev))
        }
        _ => subproblem2_smallest(&z, &x, &pr, &qr),
    };
    match solved {
        Ok(solution) => {
            let AnglePair { theta_1, theta_2 } = solution.angles;
            let [half_z, half_x] = solution.half_angles;
            IkStep {
                theta_z: theta_1,
                theta_x: theta_2,
                // d = (q − r) − R (p − r).
                translation: qr - rotation_zx(half_z, half_x) * pr,
                half_angle_z: half_z,
                half_angle_x: half_x,
                branch: match solution.branch {
                    Subproblem2Branch::Plus => Branch::Plus,
                    Subproblem2Branch::Minus => Branch::Minus,
                },
                status: match solution.kind {
                    Subproblem2Kind::TwoSolutions => StepStatus::TwoSolutions,
                    Subproblem2Kind::OneSolution => StepStatus::OneSolution,
                    Subproblem2Kind::LeastSquares { gamma_squared } => StepStatus::LeastSquares {
                        gamma_squared_m2: gamma_squared,
                    },
                },
            }
        }
        Err(reason) => IkStep {
            theta_z: 0.0,
            theta_x: 0.0,
            translation: q - p,
            half_angle_z: HalfAngle::of(0.0),
            half_angle_x: HalfAngle::of(0.0),
            branch: Branch::Plus,
            status: StepStatus::Degenerate {
                reason: reason.to_string().into(),
            },
        },
    }
}

/// The solution of `solution` closest (in `|Δθ_z| + |Δθ_x|`) to the previous
/// step's increments, in the form [`subproblem2_smallest`] gives.
fn closest_to(solution: &Subproblem2, previous: &IkStep) -> Subproblem2Smallest {
    let distance =
        |a: &AnglePair| (a.theta_1 - previous.theta_z).abs() + (a.theta_2 - previous.theta_x).abs();
    let take_minus = solution.kind == Subproblem2Kind::TwoSolutions
        && distance(&solution.minus) < distance(&solution.plus);
    let (angles, branch) = if take_minus {
        (solution.minus, Subproblem2Branch::Minus)
    } else {
        (solution.plus, Subproblem2Branch::Plus)
    };
    Subproblem2Smallest {
        angles,
        half_angles: [HalfAngle::of(angles.theta_1), HalfAngle::of(angles.theta_2)],
        branch,
        kind: solution.kind,
    }
}

/// The simple robot's inverse kinematic map of a path: one [`IkStep`] per
/// segment, with the steps that needed attention listed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimpleIkMap {
    path: Path,
    settings: SimpleIkSettings,
    steps: Vec<IkStep>,
    least_squares_steps: Vec<usize>,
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

    /// Steps without an exact rotation (`γ² < 0`).
    pub fn least_squares_steps(&self) -> &[usize] {
        &self.least_squares_steps
    }

    /// Steps where an angle was undetermined (a point on an axis).
    pub fn degenerate_steps(&self) -> &[usize] {
        &self.degenerate_steps
    }

    /// Steps that took the other branch than the step before (both with two
    /// solutions).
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
    let (mut least_squares_steps, mut degenerate_steps, mut branch_flips) =
        (Vec::new(), Vec::new(), Vec::new());
    for (k, w) in points.windows(2).enumerate() {
        let step = ik_step(&w[0], &w[1], steps.last(), settings);
        match step.status {
            StepStatus::LeastSquares { .. } => least_squares_steps.push(k),
            StepStatus::Degenerate { .. } => degenerate_steps.push(k),
            StepStatus::TwoSolutions => {
                if let Some(prev) = steps.last()
                    && prev.status == StepStatus::TwoSolutions
                    && prev.branch != step.branch
                {
                    branch_flips.push(k);
                }
            }
            StepStatus::OneSolution => {}
        }
        steps.push(step);
    }
    Ok(SimpleIkMap {
        path: path.clone(),
        settings: *settings,
        steps,
        least_squares_steps,
        degenerate_steps,
        branch_flips,
    })
}

/// Replays the simple robot's increments through `robot`'s generated forward
/// kinematics, step by step (the paper's relative joint space: each step's
/// joint values are increments).
///
/// Per step k, with the full robot's step motion `M_k = (R, t)`
/// ([`IkStep::motion`]):
///
/// ```text
/// Δq:   the first rotary_zx module takes (θ_z, θ_x) (clamped to its ranges);
///       other revolute joints stay still
/// T₀  = T(Δq) with the prismatic increments 0
/// Σ_j s_j w_j ≈ t − t(T₀)        prismatic increments s_j along their world
///                                 directions w_j at Δq, shared per direction in
///                                 proportion to the ranges, clamped
/// T_k = T(Δq) = Trans(Σ_j s_j w_j) · T₀
/// p̂_{k+1} = T_k p̂_k,   ε_k = |p_{k+1} − T_k p_k|
/// ```
///
/// so a configuration without the rotary module loses the rotation
/// (`R = I`), and one without a prismatic module loses that component of the
/// translation: `ε = |q − (R p + mask∘d)|` when every prismatic module sits
/// before the rotary one (SPEC §4). A prismatic module after the rotary one
/// moves along rotated axes (`w = R a`), so its increment is expressed in the
/// frame where it sits: the order matters only for configurations that miss
/// a module. The trajectory accumulates the increments from `start`.
///
/// # Errors
/// Those of [`JointStart::resolve`].
pub fn replay_simple(
    robot: &ModularRobot,
    map: &SimpleIkMap,
    start: &JointStart,
) -> Result<ConfigurationRun> {
    let chain = robot.chain();
    let joints = chain.joints();
    let dof = chain.dof();
    let points = map.path.points();
    let n = points.len();
    let rotary = robot
        .modules()
        .iter()
        .position(|m| m.kind() == ModuleKind::RotaryZx)
        .map(|position| robot.joints_of(position).start);
    // The chain with its prismatic joints at 0, composed once for the run.
    let skeleton = RevoluteSkeleton::of(chain);
    let mut current = start.resolve(robot)?;
    let mut recorder = RunRecorder::start(&current, points[0], n);

    let mut increments = vec![0.0; dof];
    let mut splitter = Splitter::default();
    let mut replayed = points[0];
    for (k, (step, w)) in map.steps.iter().zip(points.windows(2)).enumerate() {
        let target = step.motion(&map.settings.rotary_centre_m);
        let mut clamped = false;
        // The step's turns from its half angles, unless a range cut the angle.
        let mut turns = [None; 2];
        if let Some(jz) = rotary {
            for (side, (angle, half)) in [
                (step.theta_z, step.half_angle_z),
                (step.theta_x, step.half_angle_x),
            ]
            .into_iter()
            .enumerate()
            {
                let j = jz + side;
                let (granted, cut) = clamp_increment(angle, joints[j].limits, current[j]);
                increments[j] = granted;
                turns[side] = (!cut).then(|| FullAngle::from_half(half));
                clamped |= cut;
            }
        }
        splitter.clear();
        // T₀ = T(Δq) with the prismatic increments 0, and the prismatic
        // directions there.
        let unshifted = skeleton.evaluate(
            &increments,
            |j, value| {
                rotary
                    .and_then(|jz| j.checked_sub(jz))
                    .and_then(|side| turns.get(side).copied().flatten())
                    .unwrap_or_else(|| FullAngle::of(value))
            },
            |j, direction| splitter.push(j, direction, joints[j].limits, current[j]),
        );
        let needed = target.translation.vector - unshifted.translation.vector;
        clamped |= splitter.split_vector(&needed, &mut increments);
        // A prismatic joint translates everything after it along its world
        // direction and rotates nothing, so T(Δq) = Trans(Σ s_j w_j) · T₀:
        // the chain's forward kinematics at Δq from the one skeleton
        // evaluation above.
        let shift = splitter.shift(&increments);
        // T_k = (R₀, t₀ + shift), applied to two points.
        let rotation = unshifted.rotation;
        let translation = unshifted.translation.vector + shift;
        let step_error_m = w[1] - (rotation * w[0] + translation);
        replayed = rotation * replayed + translation;
        for (value, inc) in current.iter_mut().zip(&increments) {
            *value += inc;
        }
        recorder.record(k, &current, &step_error_m, replayed, clamped);
    }
    Ok(recorder.finish(joints, points))
}

//! Following a planar path with any configuration: rotation increments from
//! the path-based map (SPEC §2), the translation that remains from the
//! prismatic modules, and the accumulated joint values replayed through the
//! generated forward kinematics (SPEC §5, Table 2).

use modik_geometry::{JointKind, Pose};
use modik_path::PathMap;
use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::robot::ModularRobot;
use crate::run::{ConfigurationRun, JointStart, RunRecorder};
use crate::split::{PARALLEL_AXIS_SINE, Splitter};

/// Settings of [`follow_planar`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanarSettings {
    /// The joint values at the first path point.
    pub start: JointStart,
}

impl PlanarSettings {
    /// SPEC §5's literal reading: every joint at the lower end of its range,
    /// the home pose of Eq. (50) from which Eq. (52) takes the insertion
    /// point.
    pub fn paper() -> Self {
        Self {
            start: JointStart::Lower,
        }
    }
}

/// Follows the path of `map` with `robot`, in absolute joint values.
///
/// Per step k (`p_k → p_{k+1}`), from the accumulated joint values `q`:
///
/// ```text
/// 1. the revolute joints about the plane normal u share θ_k (map.rotations(),
///    0 for the last step) in proportion to their ranges, clamped
/// 2. x₀ = tool position of T(q + Δq_rot)
/// 3. the prismatic joints share  y_{k+1} − x₀  along their world directions,
///    in proportion to their ranges, clamped, where y = p + (p̂_0 − p_0) is
///    the path moved to the robot's start
/// 4. p̂_{k+1} = tool position of T(q + Δq),   ε_{k+1} = |y_{k+1} − p̂_{k+1}|
/// ```
///
/// The rotation follows the path's tangent as the map prescribes; the
/// translation is what the rotation leaves, as `d = q − R p` is for the
/// simple robot (Eqs. 20–22). Each step aims at the next path point from
/// where the robot is, so a stretch that a range forbids costs error only
/// while it lasts. Joints that can contribute neither (revolute joints not
/// about u) stay still.
///
/// # Errors
/// Those of [`JointStart::resolve`].
pub fn follow_planar(
    robot: &ModularRobot,
    map: &PathMap,
    settings: &PlanarSettings,
) -> Result<ConfigurationRun> {
    let chain = robot.chain();
    let joints = chain.joints();
    let dof = chain.dof();
    let points = map.path().points();
    let n = points.len();
    let u = map.normal().into_inner();

    let mut current = settings.start.resolve(robot)?;
    let mut frames = vec![Pose::identity(); dof];
    let start_tool = chain.forward_kinematics(&current).translation.vector;
    let offset = start_tool - points[0].coords;

    let mut recorder = RunRecorder::start(&current, start_tool.into(), n);
    let mut increments = vec![0.0; dof];
    let mut splitter = Splitter::default();

    for k in 0..n - 1 {
        increments.iter_mut().for_each(|v| *v = 0.0);
        let theta = map.rotations().get(k).copied().unwrap_or(0.0);
        chain.joint_frames_into(&current, &mut frames);
        splitter.clear();
        for (j, joint) in joints.iter().enumerate() {
            let w = frames[j].rotation * joint.axis.into_inner();
            if joint.kind == JointKind::Revolute && w.cross(&u).norm() <= PARALLEL_AXIS_SINE {
                splitter.push(j, w, joint.limits, current[j]);
            }
        }
        let mut clamped = splitter.split_scalar(&u, theta, &mut increments);
        for (value, inc) in current.iter_mut().zip(&increments) {
            *value += inc;
        }

        let rotated = chain.joint_frames_into(&current, &mut frames);
        splitter.clear();
        for (j, joint) in joints.iter().enumerate() {
            if joint.kind == JointKind::Prismatic {
                let w = frames[j].rotation * joint.axis.into_inner();
                splitter.push(j, w, joint.limits, current[j]);
            }
        }
        increments.iter_mut().for_each(|v| *v = 0.0);
        let target = points[k + 1].coords + offset;
        let needed = target - rotated.translation.vector;
        clamped |= splitter.split_vector(&needed, &mut increments);
        for (value, inc) in current.iter_mut().zip(&increments) {
            *value += inc;
        }

        let tool = chain.forward_kinematics(&current).translation.vector;
        recorder.record(k, &current, &(target - tool), tool.into(), clamped);
    }
    Ok(recorder.finish(joints, points))
}

//! Following a planar path with a configuration whose revolute joints turn
//! about the plane's normal: rotation increments from the path-based map
//! (SPEC §2), the translation that remains from the prismatic modules, in
//! absolute joint values (SPEC §5, Tables 2–3).

use modik_geometry::Pose;
use modik_path::PathMap;
use nalgebra::{Point3, Vector3};

use crate::error::{Error, Result};
use crate::placement::Placed;
use crate::robot::ModularRobot;
use crate::run::{Aim, ConfigurationRun, RunRecorder};
use crate::split::{PARALLEL_AXIS_SINE, Splitter};

/// Whether [`follow_planar`]'s step model covers every joint of `robot`
/// started at `q_start`: every revolute joint must turn about the plane
/// normal `normal` (then it stays about it, since turning about u keeps
/// u-parallel axes parallel to u).
///
/// # Errors
/// [`Error::MethodDoesNotApply`] naming the first revolute joint whose
/// axis is not along the normal.
///
/// # Panics
/// If `q_start.len()` differs from the robot's degrees of freedom.
#[track_caller]
pub fn planar_applies(robot: &ModularRobot, q_start: &[f64], normal: &Vector3<f64>) -> Result<()> {
    let chain = robot.chain();
    let mut frames = vec![Pose::identity(); chain.dof()];
    chain.joint_frames_into(q_start, &mut frames);
    match chain.joints().iter().enumerate().find(|(j, joint)| {
        joint.kind.rotates()
            && chain.world_axis(*j, &frames[*j]).cross(normal).norm() > PARALLEL_AXIS_SINE
    }) {
        Some((joint, j)) => Err(Error::MethodDoesNotApply {
            method: "planar",
            joint,
            name: j.name.clone(),
            reason: "the planar method turns only revolute joints about the path's plane normal",
        }),
        None => Ok(()),
    }
}

/// Follows a placed planar path with `robot`, in absolute joint values from
/// `q_start`, with the rotation increments of `map` (the path-based map of
/// the same path).
///
/// Per sample k (the first included, which is a step from the start with no
/// rotation), from the joint values `q`, towards the point `y_k` that `aim`
/// gives (the target, or the path's increment from where the tool is):
///
/// ```text
/// 1. the revolute joints (all about the plane normal u) share θ_{k−1}
///    (map.rotations(); 0 at the first sample and the last) in proportion
///    to their ranges, clamped
/// 2. x₀ = tool position of T(q + Δq_rot)
/// 3. the prismatic joints share  y_k − x₀  along their world
///    directions, in proportion to their ranges, clamped
/// 4. p̂_k = x₀ + Σ_j s_j w_j = tool position of T(q + Δq)
/// ```
///
/// The rotation follows the path's tangent as the map prescribes; the
/// translation is what the rotation leaves, as `d = q − R p` is for the
/// simple robot (Eqs. (20)–(22)). Each step aims at the next target from where
/// the tool is, so a stretch that a range forbids costs error only while it
/// lasts.
///
/// # Errors
/// [`Error::MethodDoesNotApply`] when a revolute joint is not about the
/// normal ([`planar_applies`]).
///
/// # Panics
/// If `q_start` or the placed chain do not fit `robot`, or `map` is of a
/// path with another number of points.
#[track_caller]
pub fn follow_planar(
    robot: &ModularRobot,
    placed: &Placed,
    q_start: &[f64],
    map: &PathMap,
    aim: Aim,
) -> Result<ConfigurationRun> {
    let u = map.normal().into_inner();
    planar_applies(robot, q_start, &u)?;
    let chain = &placed.chain;
    let joints = chain.joints();
    let dof = chain.dof();
    let n = placed.targets.len();
    assert_eq!(map.path().point_count(), n, "the map is of the placed path");

    let mut q = q_start.to_vec();
    let mut frames = vec![Pose::identity(); dof];
    let mut recorder = RunRecorder::new(dof, n);
    let mut increments = vec![0.0; dof];
    let mut splitter = Splitter::default();

    let mut last = Point3::from(chain.forward_kinematics(q_start).translation.vector);
    for k in 0..placed.targets.len() {
        let goal = aim.point(&placed.targets, k, &last);
        let mut clamped = false;
        let theta = k
            .checked_sub(1)
            .and_then(|i| map.rotations().get(i))
            .copied()
            .unwrap_or(0.0);
        if theta != 0.0 {
            increments.iter_mut().for_each(|v| *v = 0.0);
            chain.joint_frames_into(&q, &mut frames);
            splitter.clear();
            for (j, joint) in joints.iter().enumerate() {
                if joint.kind.rotates() {
                    splitter.push(j, chain.world_axis(j, &frames[j]), joint.limits, q[j]);
                }
            }
            clamped |= splitter.split_scalar(&u, theta, &mut increments);
            for (value, inc) in q.iter_mut().zip(&increments) {
                *value += inc;
            }
        }

        let (reached, cut) = splitter.translate(chain, &mut q, &goal, &mut frames, &mut increments);
        clamped |= cut;
        recorder.record(k, &q, reached, &goal, clamped);
        last = reached;
    }
    Ok(recorder.finish(joints, &placed.targets))
}

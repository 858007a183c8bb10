//! Eqs. (37)–(40): the error of a robot along a path and its transport to
//! another robot.

use modik_geometry::Pose;
use modik_geometry::nalgebra::{Point3, Vector3};

use crate::error::{Error, Result};

/// A robot given by its forward kinematics along a path: `base_from_last`
/// at every sample and the tool point `p̄` in its last frame.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotAlongPath {
    base_from_last: Vec<Pose>,
    tool_point: Point3<f64>,
}

impl RobotAlongPath {
    /// A robot from its poses along the path and its tool point.
    ///
    /// # Errors
    /// [`Error::Empty`] without poses, [`Error::NonFinite`] for a non-finite
    /// pose or tool point.
    pub fn new(base_from_last: Vec<Pose>, tool_point: Point3<f64>) -> Result<Self> {
        if base_from_last.is_empty() {
            return Err(Error::Empty);
        }
        if !tool_point.iter().all(|x| x.is_finite()) {
            return Err(Error::NonFinite {
                what: "tool point",
                index: 0,
            });
        }
        let finite = |p: &Pose| {
            p.translation
                .vector
                .iter()
                .chain(p.rotation.coords.iter())
                .all(|x| x.is_finite())
        };
        if let Some(index) = base_from_last.iter().position(|p| !finite(p)) {
            return Err(Error::NonFinite {
                what: "pose",
                index,
            });
        }
        Ok(Self {
            base_from_last,
            tool_point,
        })
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.base_from_last.len()
    }

    /// Whether there are no samples (never true for a constructed robot).
    pub fn is_empty(&self) -> bool {
        self.base_from_last.is_empty()
    }

    /// The tool position `T_R(t) p̄` at sample `k`.
    fn tool_position(&self, k: usize) -> Point3<f64> {
        self.base_from_last[k] * self.tool_point
    }

    /// The start offset `ρ_R = p(0) − T_R(0) p̄` that re-aligns the robot's
    /// tool with the path's start, so that `ε_R(0) = 0`.
    ///
    /// Paper: Eq. (38). The specification first wrote
    /// `ρ_R = T_R(0) p̄ − p(0)`, which with `ε_R = q − ρ_R − T_R p̄` gives
    /// `ε_R(0) = 2 (p(0) − T_R(0) p̄)` instead of 0; the sign is flipped here
    /// so that the error is re-aligned at the start, as Eqs. (9)–(10) do for
    /// the path map (SPEC §7 records the correction).
    pub fn start_offset(&self, path_start: &Point3<f64>) -> Vector3<f64> {
        path_start - self.tool_position(0)
    }
}

fn check_path(path: &[Point3<f64>], robot: &RobotAlongPath, what: &'static str) -> Result<()> {
    if robot.len() != path.len() {
        return Err(Error::LengthMismatch {
            what,
            expected: path.len(),
            found: robot.len(),
        });
    }
    match path
        .iter()
        .position(|p| !p.coords.iter().all(|x| x.is_finite()))
    {
        Some(index) => Err(Error::NonFinite {
            what: "path point",
            index,
        }),
        None => Ok(()),
    }
}

/// The error of a robot along a path, `ε_R(t) = q(t) − ρ_R − T_R(t) p̄`: one
/// displacement per path position `q(t)`.
///
/// Paper: Eqs. (37)–(38).
///
/// # Errors
/// [`Error::LengthMismatch`] when the robot's samples do not match the path,
/// [`Error::NonFinite`] for a non-finite path point.
pub fn measured_error(path: &[Point3<f64>], robot: &RobotAlongPath) -> Result<Vec<Vector3<f64>>> {
    check_path(path, robot, "robot")?;
    let rho = robot.start_offset(&path[0]);
    Ok(path
        .iter()
        .enumerate()
        .map(|(k, q)| q - rho - robot.tool_position(k))
        .collect())
}

/// The error of robot `to` computed from robot `from`'s error:
/// `ε_to = q − ρ_to − T_to(t) T_from(t)⁻¹ (q − ρ_from − ε_from)`.
///
/// The tool point is recovered from `from` (eq. 39) and carried by `to`'s
/// forward kinematics; `to`'s own tool point is used only for its offset
/// `ρ_to`.
///
/// Paper: Eqs. (39)–(40).
///
/// # Errors
/// [`Error::LengthMismatch`] when the robots or errors do not match the path,
/// [`Error::NonFinite`] for non-finite inputs.
pub fn transported_error(
    path: &[Point3<f64>],
    from: &RobotAlongPath,
    from_error: &[Vector3<f64>],
    to: &RobotAlongPath,
) -> Result<Vec<Vector3<f64>>> {
    check_path(path, from, "source robot")?;
    check_path(path, to, "target robot")?;
    if from_error.len() != path.len() {
        return Err(Error::LengthMismatch {
            what: "source error",
            expected: path.len(),
            found: from_error.len(),
        });
    }
    if let Some(index) = from_error
        .iter()
        .position(|e| !e.iter().all(|x| x.is_finite()))
    {
        return Err(Error::NonFinite {
            what: "source error",
            index,
        });
    }
    let rho_from = from.start_offset(&path[0]);
    let rho_to = to.start_offset(&path[0]);
    Ok(path
        .iter()
        .zip(from_error)
        .enumerate()
        .map(|(k, (q, eps))| {
            let tool_in_last = from.base_from_last[k].inverse() * (q - rho_from - eps);
            q - rho_to - to.base_from_last[k] * tool_in_last
        })
        .collect())
}

//! Where the path lies relative to a configuration, and which point of the
//! configuration follows it.

use modik_geometry::{Chain, Pose, translation};
use modik_path::Path;
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use crate::error::Result;

/// How a path is placed against a configuration: which point of the robot
/// is the tool, and where the targets are. Every method (the screens and the
/// tracker) follows the same placed targets with the same tool, so their
/// numbers compare.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Placement {
    /// The tool is the end of the chain (the last module's end effector);
    /// the path's points are targets in the base frame, the first one
    /// included. The reading for a designer's own catalog and path.
    Absolute,
    /// The tool is the end of the chain; the path is translated so that its
    /// first point lies on the tool at the start. The paper's Table 3
    /// reading: Eq. (52) inserts the planar sinusoid at the home pose of
    /// Eq. (50).
    PathAtTool,
    /// The tool is the point fixed in the last module's frame that lies on
    /// the path's first point at the start, and the targets are the path's
    /// points. The paper's simple robot (Table 4): its modules are
    /// dimensionless, and the path point turns about the rotary centre at
    /// the lever arm the path gives it (Eqs. (12)–(22)).
    ToolAtPath,
}

modik_geometry::impl_names!(Placement, "placement");

impl Placement {
    /// Every placement, in the order the command line lists them.
    pub const ALL: [Placement; 3] = [
        Placement::Absolute,
        Placement::PathAtTool,
        Placement::ToolAtPath,
    ];

    /// The name users type (`--placement`, `placement=`) and JSON uses:
    /// `absolute`, `path-at-tool`, `tool-at-path`.
    pub fn name(self) -> &'static str {
        match self {
            Placement::Absolute => "absolute",
            Placement::PathAtTool => "path-at-tool",
            Placement::ToolAtPath => "tool-at-path",
        }
    }

    /// Places `path` against `chain` started at `q_start`: the chain whose
    /// tool frame is the placement's tool, and the targets.
    ///
    /// # Panics
    /// If `q_start.len()` differs from the chain's degrees of freedom.
    ///
    /// # Errors
    /// [`Error::Geometry`](crate::Error::Geometry) if the tool offset is not
    /// finite (only for a path or chain at the edge of `f64`).
    #[track_caller]
    pub fn place(self, chain: &Chain, path: &Path, q_start: &[f64]) -> Result<Placed> {
        let points = path.points();
        let tool_at_start = chain.forward_kinematics(q_start);
        Ok(match self {
            Placement::Absolute => Placed {
                chain: chain.clone(),
                targets: points.to_vec(),
            },
            Placement::PathAtTool => {
                let shift = tool_at_start.translation.vector - points[0].coords;
                Placed {
                    chain: chain.clone(),
                    targets: points.iter().map(|p| p + shift).collect(),
                }
            }
            Placement::ToolAtPath => {
                // The path's first point in the tool frame at the start,
                // fixed to the tool frame from then on.
                let tool_from_point = tool_at_start.inverse_transform_point(&points[0]);
                let last_from_point: Pose =
                    chain.last_from_tool() * translation(tool_from_point.coords);
                Placed {
                    chain: Chain::new(chain.joints().to_vec(), last_from_point)?,
                    targets: points.to_vec(),
                }
            }
        })
    }
}

/// A path placed against a configuration by [`Placement::place`].
#[derive(Debug, Clone, PartialEq)]
pub struct Placed {
    /// The configuration's chain with the placement's tool as its tool
    /// frame: its forward kinematics gives the point that follows the path.
    pub chain: Chain,
    /// One target per path point, in the base frame, m.
    pub targets: Vec<Point3<f64>>,
}

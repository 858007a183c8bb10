#![doc = include_str!("../README.md")]

mod curve;
mod error;
mod map;
mod memory;
mod path;
mod plane;
mod polyline;
mod sampling;
mod stats;

pub use curve::{Circle, Curve, CurvedSinusoid, Parametric, PlanarSinusoid};
pub use error::{Axis, Error, Result};
pub use map::{
    DEGENERATE_SEGMENT_SINE, MapRow, MapSettings, PathMap, PlaneNormal, Reconstruction, Replay,
    map_path,
};
pub use memory::{MEMORY_BUDGET_BYTES, bytes_per_point, check_points_fit, max_points};
pub use modik_geometry::nalgebra;
pub use path::{
    Deduplicated, MAX_COORDINATE_M, MIN_SEGMENT_M, Path, SEGMENT_RELATIVE_TOL, Samples,
};
pub use plane::{PlaneFit, fit_plane};
pub use sampling::{Interval, MAX_SAMPLES, Sampling};
pub use stats::{ErrorStats, LogLogFit};

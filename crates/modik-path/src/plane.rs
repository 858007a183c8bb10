//! Least-squares plane of a path.

use nalgebra::{Matrix3, Point3, SymmetricEigen, Unit, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Relative spread `√(λ_mid/λ_max)` of the scatter below which the path counts
/// as a line whatever the tolerance: the fitted normal's rounding error grows
/// like ε/(λ_mid/λ_max), so below this ratio it is meaningless.
const MIN_RELATIVE_SPREAD: f64 = 1e-9;

/// Relative net signed area below which the turning sense of a path is
/// undecided and the normal's sign falls back to its largest component.
const MIN_RELATIVE_AREA: f64 = 1e-9;

/// The least-squares plane through a path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlaneFit {
    /// Unit normal `u`, oriented as [`fit_plane`] says.
    pub normal: Unit<Vector3<f64>>,
    /// Centroid of the points (a point of the plane), m.
    pub centroid: Point3<f64>,
    /// Largest distance of a point from the plane, m.
    pub max_distance_m: f64,
    /// Index of the point at that distance.
    pub farthest_index: usize,
}

/// Fits the plane minimising the sum of squared point distances (the normal
/// is the eigenvector of the smallest eigenvalue of the 3×3 scatter matrix
/// `Σ (p_k − c)(p_k − c)ᵀ` about the centroid `c`).
///
/// Orientation (deterministic): the normal makes the path turn
/// counter-clockwise about it, i.e. `⟨u, Σ_k (p_k − c) × (p_{k+1} − c)⟩ > 0`
/// (a CCW circle in the x–y plane gets +z). When that net signed area is
/// negligible (below 1e-9 of `Σ_k ‖(p_k − c) × (p_{k+1} − c)‖₁`, e.g. a
/// sinusoid over whole periods), the normal's component of largest magnitude
/// is made positive instead.
///
/// # Errors
/// [`Error::InvalidTolerance`] (`tolerance_m` negative or not finite),
/// [`Error::TooFewPlanePoints`] (fewer than 3 points),
/// [`Error::CollinearPath`] (every point within `tolerance_m` of one line, or
/// the spread across the line below 1e-9 of the spread along it) and
/// [`Error::NonPlanar`] (a point farther than `tolerance_m` from the plane,
/// naming the farthest).
pub fn fit_plane(points: &[Point3<f64>], tolerance_m: f64) -> Result<PlaneFit> {
    if !(tolerance_m.is_finite() && tolerance_m >= 0.0) {
        return Err(Error::InvalidTolerance { value: tolerance_m });
    }
    if points.len() < 3 {
        return Err(Error::TooFewPlanePoints {
            count: points.len(),
        });
    }
    let centroid =
        Point3::from(points.iter().map(|p| p.coords).sum::<Vector3<f64>>() / points.len() as f64);
    let scatter: Matrix3<f64> = points
        .iter()
        .map(|p| {
            let r = p - centroid;
            r * r.transpose()
        })
        .sum();
    let eigen = SymmetricEigen::new(scatter);
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
    let [smallest, middle, largest] = order;
    let along = eigen.eigenvectors.column(largest).into_owned();
    let across = eigen.eigenvectors.column(smallest).into_owned();
    let spread = Spread::measure(points, centroid, &along, &across);
    let spread_ratio = (eigen.eigenvalues[middle].max(0.0) / eigen.eigenvalues[largest]).sqrt();
    let line_distance_m = spread.line_distance_sq.sqrt();
    if line_distance_m <= tolerance_m
        || spread_ratio.is_nan()
        || spread_ratio <= MIN_RELATIVE_SPREAD
    {
        return Err(Error::CollinearPath {
            max_distance_m: line_distance_m,
        });
    }
    if spread.plane_distance_m > tolerance_m {
        return Err(Error::NonPlanar {
            index: spread.farthest_index,
            distance_m: spread.plane_distance_m,
            tolerance_m,
        });
    }
    let turning = across.dot(&spread.net_area);
    let sign = if turning.abs() > MIN_RELATIVE_AREA * spread.total_area {
        turning.signum()
    } else {
        across[across.iamax()].signum()
    };
    Ok(PlaneFit {
        normal: Unit::new_normalize(sign * across),
        centroid,
        max_distance_m: spread.plane_distance_m,
        farthest_index: spread.farthest_index,
    })
}

/// One pass over the points after the eigen-decomposition.
struct Spread {
    /// Largest squared distance from the best-fit line, m².
    line_distance_sq: f64,
    /// Largest distance from the best-fit plane, m.
    plane_distance_m: f64,
    /// Index of the point at that distance (the first, on ties).
    farthest_index: usize,
    /// Net signed area vector `Σ_k (p_k − c) × (p_{k+1} − c)`, m².
    net_area: Vector3<f64>,
    /// `Σ_k ‖(p_k − c) × (p_{k+1} − c)‖₁`, a scale for `net_area`, m².
    total_area: f64,
}

impl Spread {
    fn measure(
        points: &[Point3<f64>],
        centroid: Point3<f64>,
        along: &Vector3<f64>,
        across: &Vector3<f64>,
    ) -> Self {
        let mut spread = Spread {
            line_distance_sq: 0.0,
            plane_distance_m: 0.0,
            farthest_index: 0,
            net_area: Vector3::zeros(),
            total_area: 0.0,
        };
        let mut previous: Option<Vector3<f64>> = None;
        for (index, p) in points.iter().enumerate() {
            let r = p - centroid;
            let off_line = r - along * along.dot(&r);
            spread.line_distance_sq = spread.line_distance_sq.max(off_line.norm_squared());
            let h = across.dot(&r).abs();
            if h > spread.plane_distance_m {
                spread.plane_distance_m = h;
                spread.farthest_index = index;
            }
            if let Some(q) = previous {
                let area = q.cross(&r);
                spread.net_area += area;
                spread.total_area += area.abs().sum();
            }
            previous = Some(r);
        }
        spread
    }
}

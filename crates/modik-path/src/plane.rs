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
/// negligible (below 1e-9 of `Σ_k |(p_k − c) × (p_{k+1} − c)|`, e.g. a
/// sinusoid over whole periods), the normal's component of largest magnitude
/// is made positive instead.
///
/// # Errors
/// [`Error::InvalidTolerance`] (`tolerance_m` negative or not finite),
/// [`Error::TooFewPoints`] (fewer than 3 points),
/// [`Error::CollinearPath`] (every point within `tolerance_m` of one line, or
/// the spread across the line below 1e-9 of the spread along it) and
/// [`Error::NonPlanar`] (a point farther than `tolerance_m` from the plane,
/// naming the farthest).
pub fn fit_plane(points: &[Point3<f64>], tolerance_m: f64) -> Result<PlaneFit> {
    if !(tolerance_m.is_finite() && tolerance_m >= 0.0) {
        return Err(Error::InvalidTolerance { value: tolerance_m });
    }
    if points.len() < 3 {
        return Err(Error::TooFewPoints {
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
    let along = Unit::new_normalize(eigen.eigenvectors.column(largest).into_owned());
    let line_distance = max_distance(
        points,
        |r| (r - along.as_ref() * along.dot(&r)).norm(),
        centroid,
    );
    let spread_ratio = (eigen.eigenvalues[middle].max(0.0) / eigen.eigenvalues[largest]).sqrt();
    if line_distance.distance_m <= tolerance_m
        || spread_ratio.is_nan()
        || spread_ratio <= MIN_RELATIVE_SPREAD
    {
        return Err(Error::CollinearPath {
            max_distance_m: line_distance.distance_m,
        });
    }
    let normal = orient(
        points,
        centroid,
        eigen.eigenvectors.column(smallest).into_owned(),
    );
    let plane_distance = max_distance(points, |r| normal.dot(&r).abs(), centroid);
    if plane_distance.distance_m > tolerance_m {
        return Err(Error::NonPlanar {
            index: plane_distance.index,
            distance_m: plane_distance.distance_m,
            tolerance_m,
        });
    }
    Ok(PlaneFit {
        normal,
        centroid,
        max_distance_m: plane_distance.distance_m,
        farthest_index: plane_distance.index,
    })
}

struct Farthest {
    index: usize,
    distance_m: f64,
}

fn max_distance(
    points: &[Point3<f64>],
    distance: impl Fn(Vector3<f64>) -> f64,
    centroid: Point3<f64>,
) -> Farthest {
    points.iter().enumerate().fold(
        Farthest {
            index: 0,
            distance_m: 0.0,
        },
        |best, (index, p)| {
            let distance_m = distance(p - centroid);
            if distance_m > best.distance_m {
                Farthest { index, distance_m }
            } else {
                best
            }
        },
    )
}

fn orient(
    points: &[Point3<f64>],
    centroid: Point3<f64>,
    normal: Vector3<f64>,
) -> Unit<Vector3<f64>> {
    let (net, total) = points
        .windows(2)
        .fold((Vector3::zeros(), 0.0), |(net, total), w| {
            let a = (w[0] - centroid).cross(&(w[1] - centroid));
            (net + a, total + a.norm())
        });
    let turning = normal.dot(&net);
    let sign = if turning.abs() > MIN_RELATIVE_AREA * total {
        turning.signum()
    } else {
        let largest = normal.iamax();
        normal[largest].signum()
    };
    Unit::new_normalize(sign * normal)
}

//! The path-based inverse kinematic map (SPEC §2) and its reconstruction.

use modik_geometry::signed_angle;
use nalgebra::{Point3, Unit, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::path::Path;
use crate::plane::{PlaneFit, fit_plane};
use crate::stats::ErrorStats;

/// Smallest sine of the angle between a segment and the plane normal,
/// `|u × l| / |l|`, for which the end-effector direction `u × l / |u × l|` is
/// accepted; below it the segment is an [`Error::DegenerateSegment`].
pub const DEGENERATE_SEGMENT_SINE: f64 = 1e-9;

/// Where the plane normal `u` comes from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum PlaneNormal {
    /// A given unit normal. The path need not be planar: the map and its
    /// exact reconstruction are defined for any path whose segments are not
    /// parallel to `u`.
    Given(Unit<Vector3<f64>>),
    /// The least-squares normal of a planar path, oriented as
    /// [`fit_plane`] says; a path farther than `tolerance_m` from its plane
    /// is an [`Error::NonPlanar`].
    Fitted {
        /// Largest accepted distance of a point from the fitted plane, m.
        tolerance_m: f64,
    },
}

/// Settings of [`map_path`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MapSettings {
    /// Distance `d` from the path to the centre of mass of the final link, m.
    pub com_distance_m: f64,
    /// The plane normal `u`.
    pub normal: PlaneNormal,
}

impl MapSettings {
    /// The reading of the paper's Fig. 4: the rotary joint sits at the
    /// circle's centre, so `d = 1` m (the radius); the normal is fitted
    /// (planar to 1 nm). SPEC §2.
    pub fn fig4() -> Self {
        Self {
            com_distance_m: 1.0,
            normal: PlaneNormal::Fitted { tolerance_m: 1e-9 },
        }
    }
}

/// How [`PathMap::reconstruct`] applies the rotation increments.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Reconstruction {
    /// `ê ← R_u(θ_k) ê`: reproduces the path to round-off.
    Exact,
    /// `ê ← ê + θ_k (u × ê)` (`R ≈ I + θ[u]×`): the first-order update the
    /// paper's error figures imply; its error grows like `t·dt/2`.
    FirstOrder,
}

/// The path-based inverse kinematic map of a path with `n` points.
///
/// Index ranges (`k` is a sample index):
/// - segments `l_k`, end-effector vectors `e_k`, centres of mass `g_k`:
///   `k = 0..n−1` (n − 1 values, one per segment `p_k → p_{k+1}`);
/// - translation increments `dg_k` and rotation increments `θ_k`:
///   `k = 0..n−2` (n − 2 values, from segment k to segment k + 1).
///
/// Paper: Eqs. (3)–(8), Fig. 1; SPEC §2.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PathMap {
    path: Path,
    normal: Unit<Vector3<f64>>,
    plane: Option<PlaneFit>,
    com_distance_m: f64,
    segments: Vec<Vector3<f64>>,
    effectors: Vec<Vector3<f64>>,
    centres: Vec<Point3<f64>>,
    translations: Vec<Vector3<f64>>,
    rotations: Vec<f64>,
}

/// One row of the map table (Fig. 1 as data), for sample `k = 0..n−1`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MapRow {
    /// Sample index `k`.
    pub index: usize,
    /// Sample time `t_k`, if the path has times.
    pub t: Option<f64>,
    /// Point `p_k`, m.
    pub p: Point3<f64>,
    /// Segment `l_k = p_{k+1} − p_k`, m.
    pub l: Vector3<f64>,
    /// End-effector vector `e_k`, m.
    pub e: Vector3<f64>,
    /// Centre of mass `g_k = p_k + e_k`, m.
    pub g: Point3<f64>,
    /// Translation increment `dg_k` (none for the last row), m.
    pub dg: Option<Vector3<f64>>,
    /// Rotation increment `θ_k` (none for the last row), rad.
    pub theta_rad: Option<f64>,
}

/// The reconstructed points and their error against the path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Replay {
    /// Reconstructed points `p̂_k`, `k = 0..n−1` (n − 1 points), m.
    pub points: Vec<Point3<f64>>,
    /// Their error against `p_k` (eqs 9–10).
    pub error: ErrorStats,
}

/// Builds the path-based inverse kinematic map of `path`:
///
/// ```text
/// l_k  = p_{k+1} − p_k
/// e_k  = d · (u × l_k) / |u × l_k|
/// g_k  = p_k + e_k
/// dg_k = g_{k+1} − g_k
/// θ_k  = atan2(⟨u, n_k × n_{k+1}⟩, ⟨n_k, n_{k+1}⟩),  n_k = (u × l_k) / |u × l_k|
/// ```
///
/// θ_k is taken between the unit directions `n_k` so that it is defined for
/// `d = 0` too; for `d > 0` it equals the angle between `e_k` and `e_{k+1}`.
///
/// Paper: Eqs. (3)–(8) (with `g = p + e` from Appendix A1 and the sign of θ
/// kept; SPEC §2).
///
/// # Errors
/// [`Error::InvalidComDistance`], [`Error::InvalidNormal`], those of
/// [`fit_plane`] for a fitted normal, and [`Error::DegenerateSegment`] for a
/// segment parallel to `u`.
pub fn map_path(path: &Path, settings: &MapSettings) -> Result<PathMap> {
    let d = settings.com_distance_m;
    if !(d.is_finite() && d >= 0.0) {
        return Err(Error::InvalidComDistance { value: d });
    }
    let points = path.points();
    let (normal, plane) = match settings.normal {
        PlaneNormal::Given(u) => (check_unit(u)?, None),
        PlaneNormal::Fitted { tolerance_m } => {
            let fit = fit_plane(points, tolerance_m)?;
            (fit.normal, Some(fit))
        }
    };
    let n = points.len();
    let mut segments = Vec::with_capacity(n - 1);
    let mut effectors = Vec::with_capacity(n - 1);
    let mut centres = Vec::with_capacity(n - 1);
    let mut translations = Vec::with_capacity(n - 2);
    let mut rotations = Vec::with_capacity(n - 2);
    // Direction n_{k−1} and centre g_{k−1} of the previous segment.
    let mut previous: Option<(Vector3<f64>, Point3<f64>)> = None;
    for (index, w) in points.windows(2).enumerate() {
        let l = w[1] - w[0];
        let across = normal.cross(&l);
        let across_sq = across.norm_squared();
        let l_sq = l.norm_squared();
        let accepted = across_sq > DEGENERATE_SEGMENT_SINE * DEGENERATE_SEGMENT_SINE * l_sq;
        if !accepted {
            return Err(Error::DegenerateSegment {
                index,
                sine: (across_sq / l_sq).sqrt(),
                limit: DEGENERATE_SEGMENT_SINE,
            });
        }
        let direction = across / across_sq.sqrt();
        let e = d * direction;
        let g = w[0] + e;
        if let Some((previous_direction, previous_g)) = previous {
            translations.push(g - previous_g);
            rotations.push(signed_angle(&previous_direction, &direction, &normal));
        }
        previous = Some((direction, g));
        segments.push(l);
        effectors.push(e);
        centres.push(g);
    }
    Ok(PathMap {
        path: path.clone(),
        normal,
        plane,
        com_distance_m: d,
        segments,
        effectors,
        centres,
        translations,
        rotations,
    })
}

fn check_unit(u: Unit<Vector3<f64>>) -> Result<Unit<Vector3<f64>>> {
    // A `Unit` built with `new_unchecked` or from a zero vector may be neither.
    const UNIT_NORM_TOL: f64 = 1e-9;
    if u.iter().all(|c| c.is_finite()) && (u.norm() - 1.0).abs() <= UNIT_NORM_TOL {
        Ok(u)
    } else {
        Err(Error::InvalidNormal {
            x: u.x,
            y: u.y,
            z: u.z,
        })
    }
}

impl PathMap {
    /// The mapped path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The plane normal `u` used.
    pub fn normal(&self) -> Unit<Vector3<f64>> {
        self.normal
    }

    /// The fitted plane, when the normal was [`PlaneNormal::Fitted`].
    pub fn plane(&self) -> Option<&PlaneFit> {
        self.plane.as_ref()
    }

    /// The centre-of-mass distance `d`, m.
    pub fn com_distance_m(&self) -> f64 {
        self.com_distance_m
    }

    /// Segments `l_k`, `k = 0..n−1`, m.
    pub fn segments(&self) -> &[Vector3<f64>] {
        &self.segments
    }

    /// End-effector vectors `e_k`, `k = 0..n−1`, m. Paper: Eqs. (3)–(5).
    pub fn effectors(&self) -> &[Vector3<f64>] {
        &self.effectors
    }

    /// Centres of mass `g_k = p_k + e_k`, `k = 0..n−1`, m.
    pub fn centres(&self) -> &[Point3<f64>] {
        &self.centres
    }

    /// Translation increments `dg_k`, `k = 0..n−2`, m. Paper: Eq. (6).
    pub fn translations(&self) -> &[Vector3<f64>] {
        &self.translations
    }

    /// Signed rotation increments `θ_k` about `u`, `k = 0..n−2`, rad
    /// (counter-clockwise positive). Paper: Eq. (8).
    pub fn rotations(&self) -> &[f64] {
        &self.rotations
    }

    /// Number of reconstructed points, `n − 1` (one per end-effector vector).
    pub fn reconstructed_count(&self) -> usize {
        self.effectors.len()
    }

    /// The map as a table, one row per segment (Fig. 1 as data).
    pub fn rows(&self) -> Vec<MapRow> {
        let times = self.path.times();
        (0..self.effectors.len())
            .map(|k| MapRow {
                index: k,
                t: times.map(|t| t[k]),
                p: self.path.points()[k],
                l: self.segments[k],
                e: self.effectors[k],
                g: self.centres[k],
                dg: self.translations.get(k).copied(),
                theta_rad: self.rotations.get(k).copied(),
            })
            .collect()
    }

    /// The points the increments generate, `p̂_k = ĝ_k − ê_k` for
    /// `k = 0..n−1`, starting from `ĝ_0 = g_0`, `ê_0 = e_0` and applying
    /// `ĝ ← ĝ + dg_k` and the rotation `θ_k` as `mode` says.
    ///
    /// SPEC §2 (reconstruction).
    pub fn reconstruct(&self, mode: Reconstruction) -> Vec<Point3<f64>> {
        let mut out = Vec::new();
        self.reconstruct_into(mode, &mut out);
        out
    }

    /// As [`PathMap::reconstruct`], writing into `out` (cleared first) so a
    /// caller can reuse the allocation.
    pub fn reconstruct_into(&self, mode: Reconstruction, out: &mut Vec<Point3<f64>>) {
        let u = self.normal.into_inner();
        match mode {
            Reconstruction::Exact => self.replay_with(out, |e, theta| {
                // Rodrigues: R_u(θ) e = e cos θ + (u × e) sin θ + u ⟨u, e⟩ (1 − cos θ).
                let (s, c) = theta.sin_cos();
                e * c + u.cross(e) * s + u * (u.dot(e) * (1.0 - c))
            }),
            Reconstruction::FirstOrder => {
                self.replay_with(out, |e, theta| e + u.cross(e) * theta);
            }
        }
    }

    fn replay_with(
        &self,
        out: &mut Vec<Point3<f64>>,
        rotate: impl Fn(&Vector3<f64>, f64) -> Vector3<f64>,
    ) {
        out.clear();
        out.reserve(self.effectors.len());
        let mut g = self.centres[0];
        let mut e = self.effectors[0];
        out.push(g - e);
        for (dg, &theta) in self.translations.iter().zip(&self.rotations) {
            g += dg;
            e = rotate(&e, theta);
            out.push(g - e);
        }
    }

    /// The error of `reconstructed` against the path's first
    /// `reconstructed.len()` points (eqs 9–10, see [`ErrorStats::between`]).
    ///
    /// # Panics
    /// If `reconstructed` is empty or longer than the path.
    #[track_caller]
    pub fn error_stats(&self, reconstructed: &[Point3<f64>]) -> ErrorStats {
        let points = self.path.points();
        assert!(
            reconstructed.len() <= points.len(),
            "{} reconstructed points for a path of {}",
            reconstructed.len(),
            points.len()
        );
        ErrorStats::between(&points[..reconstructed.len()], reconstructed)
    }

    /// Reconstructs the path in `mode` and measures the error.
    pub fn replay(&self, mode: Reconstruction) -> Replay {
        let points = self.reconstruct(mode);
        let error = self.error_stats(&points);
        Replay { points, error }
    }
}

//! Parametric path sources (SPEC §1).

use std::f64::consts::{FRAC_PI_3, PI, TAU};

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use crate::sampling::Interval;

/// A parametric curve `t ↦ p(t)` over a parameter domain.
///
/// Sample it with [`Path::from_curve`](crate::Path::from_curve).
pub trait Curve {
    /// The point at parameter `t`, m.
    fn point(&self, t: f64) -> Point3<f64>;

    /// The parameter domain the curve is sampled over.
    fn domain(&self) -> Interval;
}

/// A circle in the plane `z = centre.z`: `centre + r (cos t, sin t, 0)`,
/// `0 ≤ t < 2π`, counter-clockwise about +z.
///
/// Sampled with [`Sampling::Step`](crate::Sampling::Step) the circle is
/// half-open; with [`Sampling::Count`](crate::Sampling::Count) the last point
/// repeats the first (at `t = 2π`).
///
/// Paper: Eq. (49), Fig. 4.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Circle {
    /// Centre, m.
    pub centre: Point3<f64>,
    /// Radius `r`, m.
    pub radius_m: f64,
}

impl Circle {
    /// The paper's unit circle about the origin. Paper: Eq. (49).
    pub fn paper() -> Self {
        Self {
            centre: Point3::origin(),
            radius_m: 1.0,
        }
    }
}

impl Curve for Circle {
    fn point(&self, t: f64) -> Point3<f64> {
        let (s, c) = t.sin_cos();
        self.centre + self.radius_m * nalgebra::Vector3::new(c, s, 0.0)
    }

    fn domain(&self) -> Interval {
        Interval::new(0.0, TAU)
    }
}

/// A sinusoid in the x–z plane through a start point `p1`, parameterised by x:
///
/// ```text
/// p(x) = (x, p1y, p_start + A sin(ω x / B)),   p_start = p1z − A sin(ω p1x / B)
/// ```
///
/// so that `p(p1x) = p1`. Paper: Eqs. (51)–(52).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlanarSinusoid {
    /// The insertion point `p1`, m.
    pub start: Point3<f64>,
    /// The x range sampled (the parameter is x itself), m.
    pub x_range_m: Interval,
    /// Amplitude `A`, m.
    pub amplitude_m: f64,
    /// Wavelength `B`, m.
    pub wavelength_m: f64,
    /// Frequency `ω`, rad.
    pub omega_rad: f64,
}

impl PlanarSinusoid {
    /// The paper's sinusoid (A = 0.01 m, B = 0.5 m, ω = 2π) through `start`
    /// over the caller's x range (the paper does not state one).
    ///
    /// Paper: Eqs. (51)–(52), Table 2.
    pub fn paper(start: Point3<f64>, x_range_m: Interval) -> Self {
        Self {
            start,
            x_range_m,
            amplitude_m: 0.01,
            wavelength_m: 0.5,
            omega_rad: TAU,
        }
    }

    /// The offset `p_start = p1z − A sin(ω p1x / B)`, m. Paper: Eq. (52).
    pub fn p_start_m(&self) -> f64 {
        self.start.z - self.wave(self.start.x)
    }

    fn wave(&self, x: f64) -> f64 {
        self.amplitude_m * (self.omega_rad * x / self.wavelength_m).sin()
    }
}

impl Curve for PlanarSinusoid {
    /// Paper: Eq. (51).
    fn point(&self, x: f64) -> Point3<f64> {
        Point3::new(x, self.start.y, self.p_start_m() + self.wave(x))
    }

    fn domain(&self) -> Interval {
        self.x_range_m
    }
}

/// The curved sinusoid `centre + S (cos t, sin t, sin(f t))`.
///
/// Paper: Eq. (53) (S = 1, f = 15, `π/3 ≤ t ≤ 2π/3`), Table 4, Fig. 8.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CurvedSinusoid {
    /// Centre `C`, m.
    pub centre: Point3<f64>,
    /// Scale `S`, m.
    pub scale_m: f64,
    /// Frequency `f` of the z oscillation, per unit of t.
    pub z_frequency: f64,
    /// The parameter range.
    pub t_range: Interval,
}

impl CurvedSinusoid {
    /// The paper's curve: C = 0, S = 1 m, f = 15, `π/3 ≤ t ≤ 2π/3`. Paper: Eq. (53).
    pub fn paper() -> Self {
        Self {
            centre: Point3::origin(),
            scale_m: 1.0,
            z_frequency: 15.0,
            t_range: Interval::new(FRAC_PI_3, 2.0 * PI / 3.0),
        }
    }
}

impl Curve for CurvedSinusoid {
    fn point(&self, t: f64) -> Point3<f64> {
        let (s, c) = t.sin_cos();
        self.centre + self.scale_m * nalgebra::Vector3::new(c, s, (self.z_frequency * t).sin())
    }

    fn domain(&self) -> Interval {
        self.t_range
    }
}

/// Any curve given as a closure `t ↦ p(t)` over a domain.
#[derive(Debug, Clone, Copy)]
pub struct Parametric<F> {
    domain: Interval,
    f: F,
}

impl<F: Fn(f64) -> Point3<f64>> Parametric<F> {
    /// The curve `f` over `domain`.
    pub fn new(domain: Interval, f: F) -> Self {
        Self { domain, f }
    }
}

impl<F: Fn(f64) -> Point3<f64>> Curve for Parametric<F> {
    fn point(&self, t: f64) -> Point3<f64> {
        (self.f)(t)
    }

    fn domain(&self) -> Interval {
        self.domain
    }
}

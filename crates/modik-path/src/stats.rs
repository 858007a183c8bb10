//! Path error statistics (eqs 9–10) and log–log convergence fits.

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Position error of a reconstructed path against a reference path, after
/// re-aligning the start.
///
/// ```text
/// ε_k   = (p_k − p_0) − (p̂_k − p̂_0),   k = 0..N
/// mean  = (1/N) Σ |ε_k|        (ε_avg, including k = 0 where ε_0 = 0)
/// max   = max_k |ε_k|
/// rms   = √((1/N) Σ |ε_k|²)
/// 1-norm = Σ |ε_k|
/// ```
///
/// Paper: Eqs. (9)–(10); the 1-norm of Tables 2–3. SPEC §2.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ErrorStats {
    /// `|ε_k|` per sample, `k = 0..N`, m.
    pub per_sample_m: Vec<f64>,
    /// Mean `ε_avg`, m.
    pub mean_m: f64,
    /// Largest `|ε_k|`, m.
    pub max_m: f64,
    /// Index of the largest `|ε_k|` (the first, on ties).
    pub max_index: usize,
    /// Root mean square, m.
    pub rms_m: f64,
    /// 1-norm `Σ |ε_k|`, m.
    pub one_norm_m: f64,
}

impl ErrorStats {
    /// The statistics of `reconstructed` against `reference`, sample by sample.
    ///
    /// # Panics
    /// If the slices differ in length or are empty.
    #[track_caller]
    pub fn between(reference: &[Point3<f64>], reconstructed: &[Point3<f64>]) -> Self {
        assert_eq!(
            reference.len(),
            reconstructed.len(),
            "reference and reconstructed paths differ in length"
        );
        assert!(!reference.is_empty(), "error statistics of an empty path");
        let (p0, q0) = (reference[0], reconstructed[0]);
        let per_sample_m: Vec<f64> = reference
            .iter()
            .zip(reconstructed)
            .map(|(p, q)| ((p - p0) - (q - q0)).norm())
            .collect();
        Self::from_per_sample(per_sample_m)
    }

    /// The statistics of per-sample error magnitudes `|ε_k|` computed
    /// elsewhere (e.g. the per-step error of a configuration).
    ///
    /// # Panics
    /// If `per_sample_m` is empty.
    #[track_caller]
    pub fn from_per_sample(per_sample_m: Vec<f64>) -> Self {
        assert!(
            !per_sample_m.is_empty(),
            "error statistics of an empty path"
        );
        let count = per_sample_m.len() as f64;
        // One pass: the sum, the sum of squares and the first largest value.
        let (mut one_norm_m, mut sum_sq, mut max_index, mut max_m) = (0.0, 0.0, 0, 0.0);
        for (k, &e) in per_sample_m.iter().enumerate() {
            one_norm_m += e;
            sum_sq += e * e;
            if e > max_m {
                (max_index, max_m) = (k, e);
            }
        }
        Self {
            mean_m: one_norm_m / count,
            max_m,
            max_index,
            rms_m: (sum_sq / count).sqrt(),
            one_norm_m,
            per_sample_m,
        }
    }
}

/// A least-squares line through `(ln x, ln y)`: `y ≈ exp(intercept) · x^slope`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LogLogFit {
    /// Slope of `ln y` against `ln x` (the convergence order when x is a step).
    pub slope: f64,
    /// Intercept of the fitted line at `ln x = 0`.
    pub intercept: f64,
}

impl LogLogFit {
    /// Fits `ln y = slope · ln x + intercept` by least squares.
    ///
    /// # Errors
    /// [`Error::TooFewFitPoints`] (fewer than 2 points, or all x equal) and
    /// [`Error::InvalidFitPoint`] (a value not positive and finite).
    ///
    /// # Panics
    /// If `x` and `y` differ in length.
    #[track_caller]
    pub fn fit(x: &[f64], y: &[f64]) -> Result<Self> {
        assert_eq!(x.len(), y.len(), "x and y differ in length");
        if let Some((index, (&xi, &yi))) = x
            .iter()
            .zip(y)
            .enumerate()
            .find(|(_, (xi, yi))| !(positive(**xi) && positive(**yi)))
        {
            return Err(Error::InvalidFitPoint {
                index,
                x: xi,
                y: yi,
            });
        }
        let count = x.len() as f64;
        let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
        let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
        let mean_x = lx.iter().sum::<f64>() / count;
        let mean_y = ly.iter().sum::<f64>() / count;
        let sxx: f64 = lx.iter().map(|a| (a - mean_x).powi(2)).sum();
        let sxy: f64 = lx
            .iter()
            .zip(&ly)
            .map(|(a, b)| (a - mean_x) * (b - mean_y))
            .sum();
        if x.len() < 2 || sxx <= 0.0 {
            return Err(Error::TooFewFitPoints { count: x.len() });
        }
        let slope = sxy / sxx;
        Ok(Self {
            slope,
            intercept: mean_y - slope * mean_x,
        })
    }
}

fn positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

//! The bridge to faer's SVD. faer stays private to this module: nalgebra
//! matrices go in, nalgebra matrices come out.

use faer::Mat;
use nalgebra::{DMatrix, DVector};

use crate::error::{Error, Result};

/// Which singular vectors to compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum SvdKind {
    /// `U` m×k, `V` n×k with `k = min(m, n)`: enough for the minimum-norm
    /// solution.
    Thin,
    /// `U` m×m, `V` n×n: `V`'s trailing columns span the null space.
    Full,
}

/// `A = U diag(σ) Vᵀ` with `σ` nonnegative and nonincreasing.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SvdFactors {
    pub(crate) u: DMatrix<f64>,
    pub(crate) singular_values: DVector<f64>,
    pub(crate) v: DMatrix<f64>,
}

/// The SVD of `a` by faer.
///
/// # Errors
/// [`Error::SvdFailed`] when faer's iteration does not converge.
pub(crate) fn svd(a: &DMatrix<f64>, kind: SvdKind) -> Result<SvdFactors> {
    let (rows, cols) = a.shape();
    let matrix = Mat::from_fn(rows, cols, |i, j| a[(i, j)]);
    let factors = match kind {
        SvdKind::Thin => matrix.thin_svd(),
        SvdKind::Full => matrix.svd(),
    }
    .map_err(|_| Error::SvdFailed { rows, cols })?;
    let (u, s, v) = (factors.U(), factors.S(), factors.V());
    let s = s.column_vector();
    Ok(SvdFactors {
        u: DMatrix::from_fn(u.nrows(), u.ncols(), |i, j| u[(i, j)]),
        singular_values: DVector::from_fn(s.nrows(), |i, _| s[i]),
        v: DMatrix::from_fn(v.nrows(), v.ncols(), |i, j| v[(i, j)]),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The defining identity `U Σ Vᵀ = A`, thin and full, wide and tall.
    #[test]
    fn factors_reproduce_the_matrix() {
        for (rows, cols) in [(3, 6), (6, 3), (4, 4)] {
            let a = DMatrix::from_fn(rows, cols, |i, j| ((i * 7 + j * 3) % 5) as f64 - 1.7);
            for kind in [SvdKind::Thin, SvdKind::Full] {
                let f = svd(&a, kind).expect("svd converges");
                let k = rows.min(cols);
                let sigma = DMatrix::from_diagonal(&f.singular_values);
                let back = f.u.columns(0, k) * sigma * f.v.columns(0, k).transpose();
                let scale = a.norm() * (rows.max(cols) as f64) * f64::EPSILON;
                assert!((back - &a).norm() <= 16.0 * scale, "{rows}x{cols} {kind:?}");
                let expected_u = if kind == SvdKind::Full { rows } else { k };
                assert_eq!(f.u.ncols(), expected_u);
                assert!(
                    f.singular_values
                        .as_slice()
                        .windows(2)
                        .all(|w| w[0] >= w[1])
                );
            }
        }
    }
}

//! Paden–Kahan subproblems 1 and 2 ([MLS94] §3.2).

use nalgebra::{Unit, Vector3};

use crate::error::{Error, Result};

/// Relative size below which a projected vector or an axis cross product is
/// treated as zero: a few hundred ulps of the input's magnitude, well above
/// rounding noise and far below any geometry worth solving.
const DEGENERACY_RELATIVE_TOL: f64 = 256.0 * f64::EPSILON;

fn array(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Paden–Kahan subproblem 1: the angle θ with `R(ω, θ) u = v` for a unit axis
/// `ω` through the origin.
///
/// `θ = atan2(⟨ω, u'×v'⟩, ⟨u', v'⟩)` with `u' = u − ω ωᵀu`,
/// `v' = v − ω ωᵀv`. When no exact rotation exists (`ωᵀu ≠ ωᵀv` or
/// `|u'| ≠ |v'|`) this is the least-squares angle.
///
/// Paper: Eqs. (17)–(19).
///
/// # Errors
/// [`Error::ZeroProjection`] when `u'` or `v'` vanishes (the vector lies on the
/// axis and any angle serves).
pub fn subproblem1(axis: &Unit<Vector3<f64>>, u: &Vector3<f64>, v: &Vector3<f64>) -> Result<f64> {
    let up = u - axis.into_inner() * axis.dot(u);
    let vp = v - axis.into_inner() * axis.dot(v);
    for (original, projected) in [(u, &up), (v, &vp)] {
        // Squared norms: no square root on the hot path.
        let norm_sq = projected.norm_squared();
        let floor_sq = DEGENERACY_RELATIVE_TOL * DEGENERACY_RELATIVE_TOL * original.norm_squared();
        if norm_sq.is_nan() || norm_sq <= floor_sq.max(f64::MIN_POSITIVE) {
            return Err(Error::ZeroProjection {
                axis: array(axis),
                vector: array(original),
                projected_norm: norm_sq.sqrt(),
            });
        }
    }
    Ok(axis.dot(&up.cross(&vp)).atan2(up.dot(&vp)))
}

/// One solution `(θ₁, θ₂)` of subproblem 2: `R(a₁, θ₁) R(a₂, θ₂) p = q`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnglePair {
    /// Angle about the first (outer) axis `a₁`, rad.
    pub theta_1: f64,
    /// Angle about the second (inner) axis `a₂`, rad.
    pub theta_2: f64,
}

impl AnglePair {
    /// `|θ₁| + |θ₂|`, the size used to choose between branches.
    pub fn magnitude(&self) -> f64 {
        self.theta_1.abs() + self.theta_2.abs()
    }
}

/// How subproblem 2 was solved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Subproblem2Kind {
    /// Two exact solutions (`γ² > 0`).
    TwoSolutions,
    /// One exact solution (`γ² = 0` to rounding, both branches coincide).
    OneSolution,
    /// No exact rotation exists (`γ² < 0`, e.g. `|p| ≠ |q|`): `γ = 0` gives
    /// the least-squares rotation, and the caller carries the residual.
    LeastSquares {
        /// The negative `γ²` (m²) that ruled out an exact solution.
        gamma_squared: f64,
    },
}

/// Result of subproblem 2: both branches (equal unless
/// [`Subproblem2Kind::TwoSolutions`]) and how they were found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Subproblem2 {
    /// The branch with `+γ`.
    pub plus: AnglePair,
    /// The branch with `−γ`.
    pub minus: AnglePair,
    /// Exact (one or two solutions) or least squares.
    pub kind: Subproblem2Kind,
}

impl Subproblem2 {
    /// Both branches, `+γ` first.
    pub fn branches(&self) -> [AnglePair; 2] {
        [self.plus, self.minus]
    }

    /// The branch with the smaller `|θ₁| + |θ₂|` (the `+γ` branch on a tie).
    pub fn smallest(&self) -> AnglePair {
        if self.minus.magnitude() < self.plus.magnitude() {
            self.minus
        } else {
            self.plus
        }
    }

    /// Whether an exact solution exists.
    pub fn is_exact(&self) -> bool {
        !matches!(self.kind, Subproblem2Kind::LeastSquares { .. })
    }
}

/// Paden–Kahan subproblem 2: angles with `R(a₁, θ₁) R(a₂, θ₂) p = q` for two
/// non-parallel unit axes through the origin.
///
/// ```text
/// c12 = ⟨a1,a2⟩,  a3 = a1 × a2
/// α = (c12⟨a2,p⟩ − ⟨a1,q⟩)/(c12² − 1)
/// β = (c12⟨a1,q⟩ − ⟨a2,p⟩)/(c12² − 1)
/// γ² = (|p|² − α² − β² − 2αβ c12)/|a3|²
/// c = α a1 + β a2 ± γ a3,  θ2 = SP1(a2, p → c),  θ1 = SP1(a1, c → q)
/// ```
///
/// Paper: Eqs. (11)–(19); [MLS94] §3.2.
///
/// # Errors
/// [`Error::ParallelAxes`] when `a₁ ∥ a₂`; [`Error::ZeroProjection`] when `p`
/// lies on `a₂` or `q` on `a₁` (an angle is then undetermined).
pub fn subproblem2(
    a1: &Unit<Vector3<f64>>,
    a2: &Unit<Vector3<f64>>,
    p: &Vector3<f64>,
    q: &Vector3<f64>,
) -> Result<Subproblem2> {
    let a3 = a1.cross(a2);
    let a3_sq = a3.norm_squared();
    if a3_sq.is_nan() || a3_sq.sqrt() <= DEGENERACY_RELATIVE_TOL {
        return Err(Error::ParallelAxes {
            first: array(a1),
            second: array(a2),
            cross_norm: a3_sq.sqrt(),
        });
    }
    let c12 = a1.dot(a2);
    let denominator = c12 * c12 - 1.0;
    let alpha = (c12 * a2.dot(p) - a1.dot(q)) / denominator;
    let beta = (c12 * a1.dot(q) - a2.dot(p)) / denominator;
    let gamma_squared =
        (p.norm_squared() - alpha * alpha - beta * beta - 2.0 * alpha * beta * c12) / a3_sq;
    let scale = p
        .norm_squared()
        .max(q.norm_squared())
        .max(f64::MIN_POSITIVE);
    let (gamma, kind) = if gamma_squared > DEGENERACY_RELATIVE_TOL * scale {
        (gamma_squared.sqrt(), Subproblem2Kind::TwoSolutions)
    } else if gamma_squared >= -DEGENERACY_RELATIVE_TOL * scale {
        (0.0, Subproblem2Kind::OneSolution)
    } else {
        (0.0, Subproblem2Kind::LeastSquares { gamma_squared })
    };
    let base = a1.into_inner() * alpha + a2.into_inner() * beta;
    let solve = |c: Vector3<f64>| -> Result<AnglePair> {
        Ok(AnglePair {
            theta_2: subproblem1(a2, p, &c)?,
            theta_1: subproblem1(a1, &c, q)?,
        })
    };
    let plus = solve(base + a3 * gamma)?;
    // With γ = 0 both branches are the same point c: solve it once.
    let minus = if gamma == 0.0 {
        plus
    } else {
        solve(base - a3 * gamma)?
    };
    Ok(Subproblem2 { plus, minus, kind })
}

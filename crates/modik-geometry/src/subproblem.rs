//! Paden–Kahan subproblems 1 and 2 (MLS94, §3.2).

use std::cmp::Ordering;

use nalgebra::{Unit, Vector3};

use crate::angle::{HalfAngle, atan2};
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
    subproblem1_arguments(AnyAxis(axis), u, v).map(|(y, x)| atan2(y, x))
}

/// The `atan2` arguments `(⟨ω, u'×v'⟩, ⟨u', v'⟩)` of [`subproblem1`], after
/// its degeneracy checks.
#[inline(always)]
fn subproblem1_arguments(
    axis: impl Axis,
    u: &Vector3<f64>,
    v: &Vector3<f64>,
) -> Result<(f64, f64)> {
    let (up, vp) = (axis.reject(u), axis.reject(v));
    if projection_vanishes(u, &up) || projection_vanishes(v, &vp) {
        return Err(zero_projection(axis, u, v));
    }
    Ok((axis.triple(&up, &vp), up.dot(&vp)))
}

/// Whether `projected`, the part of `original` normal to an axis, is zero
/// to rounding (or not a number). Squared norms: no square root on the hot
/// path.
#[inline]
fn projection_vanishes(original: &Vector3<f64>, projected: &Vector3<f64>) -> bool {
    let norm_sq = projected.norm_squared();
    let floor_sq = DEGENERACY_RELATIVE_TOL * DEGENERACY_RELATIVE_TOL * original.norm_squared();
    norm_sq.is_nan() || norm_sq <= floor_sq.max(f64::MIN_POSITIVE)
}

/// The error of a subproblem 1 whose `u` or `v` lies on the axis, built out
/// of the hot path.
#[cold]
#[inline(never)]
fn zero_projection(axis: impl Axis, u: &Vector3<f64>, v: &Vector3<f64>) -> Error {
    let up = axis.reject(u);
    let (original, projected) = if projection_vanishes(u, &up) {
        (u, up)
    } else {
        (v, axis.reject(v))
    };
    Error::ZeroProjection {
        axis: array(&axis.unit()),
        vector: array(original),
        projected_norm: projected.norm(),
    }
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
/// Paper: Eqs. (11)–(19); MLS94 §3.2.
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
    let branches = Branches::on(a1, a2, p, q)?;
    let plus = branches.plus.angles();
    let minus = branches.minus.map_or(plus, |minus| minus.angles());
    Ok(Subproblem2 {
        plus,
        minus,
        kind: branches.kind,
    })
}

/// Which of subproblem 2's solutions [`subproblem2_smallest`] took.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Subproblem2Branch {
    /// `c = α a1 + β a2 + γ a3` (also the only one when `γ = 0`).
    Plus,
    /// `c = α a1 + β a2 − γ a3`.
    Minus,
}

/// The solution of subproblem 2 with the smaller `|θ₁| + |θ₂|`, with the
/// half angles of its rotations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Subproblem2Smallest {
    /// The angles.
    pub angles: AnglePair,
    /// Half angles of `θ₁` and `θ₂`: the rotations `R(a₁, θ₁)`, `R(a₂, θ₂)`
    /// without a `sin`/`cos`.
    pub half_angles: [HalfAngle; 2],
    /// The branch taken.
    pub branch: Subproblem2Branch,
    /// Exact (one or two solutions) or least squares.
    pub kind: Subproblem2Kind,
}

/// [`subproblem2`]'s smaller solution ([`Subproblem2::smallest`]) with two
/// `atan2` instead of four: the branches are compared by
/// `|θ₁| + |θ₂| = arg((x₁ + i|y₁|)(x₂ + i|y₂|)) ∈ [0, 2π]` (θ = atan2(y, x)),
/// decided by the half plane and the sign of a cross product, and only the
/// smaller one's angles are computed. Branches whose magnitudes agree to
/// rounding may be ordered differently from the `atan2` sums (either is
/// then the smaller one); an exact tie takes the `+γ` branch.
///
/// Paper: Eqs. (11)–(19); MLS94 §3.2.
///
/// # Errors
/// Those of [`subproblem2`].
#[inline]
pub fn subproblem2_smallest(
    a1: &Unit<Vector3<f64>>,
    a2: &Unit<Vector3<f64>>,
    p: &Vector3<f64>,
    q: &Vector3<f64>,
) -> Result<Subproblem2Smallest> {
    let branches = Branches::on(a1, a2, p, q)?;
    let (chosen, branch) = match branches.minus {
        Some(minus) if minus.magnitude().is_less_than(&branches.plus.magnitude()) => {
            (minus, Subproblem2Branch::Minus)
        }
        _ => (branches.plus, Subproblem2Branch::Plus),
    };
    Ok(Subproblem2Smallest {
        angles: chosen.angles(),
        half_angles: [
            HalfAngle::of_atan2(chosen.theta_1.0, chosen.theta_1.1),
            HalfAngle::of_atan2(chosen.theta_2.0, chosen.theta_2.1),
        ],
        branch,
        kind: branches.kind,
    })
}

/// Both solutions of subproblem 2 as `atan2` arguments: the `−γ` one is
/// `None` when `γ = 0` (both are the same point c, solved once).
struct Branches {
    plus: BranchArguments,
    minus: Option<BranchArguments>,
    kind: Subproblem2Kind,
}

impl Branches {
    /// The branches for `a1`, `a2`: through a coordinate-axis path when both
    /// are distinct `+e_k` (the simple robot's z and x), the general one
    /// otherwise.
    #[inline(always)]
    fn on(
        a1: &Unit<Vector3<f64>>,
        a2: &Unit<Vector3<f64>>,
        p: &Vector3<f64>,
        q: &Vector3<f64>,
    ) -> Result<Self> {
        let basis_index = |a: &Unit<Vector3<f64>>| match (a.x, a.y, a.z) {
            (1.0, 0.0, 0.0) => Some(0),
            (0.0, 1.0, 0.0) => Some(1),
            (0.0, 0.0, 1.0) => Some(2),
            _ => None,
        };
        match (basis_index(a1), basis_index(a2)) {
            (Some(0), Some(1)) => Self::of(Basis::<0>, Basis::<1>, p, q),
            (Some(0), Some(2)) => Self::of(Basis::<0>, Basis::<2>, p, q),
            (Some(1), Some(0)) => Self::of(Basis::<1>, Basis::<0>, p, q),
            (Some(1), Some(2)) => Self::of(Basis::<1>, Basis::<2>, p, q),
            (Some(2), Some(0)) => Self::of(Basis::<2>, Basis::<0>, p, q),
            (Some(2), Some(1)) => Self::of(Basis::<2>, Basis::<1>, p, q),
            _ => Self::of(AnyAxis(a1), AnyAxis(a2), p, q),
        }
    }

    #[inline(always)]
    fn of(a1: impl Axis, a2: impl Axis, p: &Vector3<f64>, q: &Vector3<f64>) -> Result<Self> {
        let meet = Intersection::of(a1, a2, p, q)?;
        let plus = BranchArguments::of(a1, a2, p, q, &(meet.base + meet.offset))?;
        let minus = if meet.offset == Vector3::zeros() {
            None
        } else {
            Some(BranchArguments::of(
                a1,
                a2,
                p,
                q,
                &(meet.base - meet.offset),
            )?)
        };
        Ok(Self {
            plus,
            minus,
            kind: meet.kind,
        })
    }
}

/// The points `c = base ± offset` where the circles of subproblem 2 meet
/// (`offset = γ a3`, zero when they touch or miss).
struct Intersection {
    base: Vector3<f64>,
    offset: Vector3<f64>,
    kind: Subproblem2Kind,
}

impl Intersection {
    #[inline(always)]
    fn of(a1: impl Axis, a2: impl Axis, p: &Vector3<f64>, q: &Vector3<f64>) -> Result<Self> {
        let (u1, u2) = (a1.unit(), a2.unit());
        let a3 = u1.cross(&u2);
        let a3_sq = a3.norm_squared();
        if a3_sq.is_nan() || a3_sq <= DEGENERACY_RELATIVE_TOL * DEGENERACY_RELATIVE_TOL {
            return Err(Error::ParallelAxes {
                first: array(&u1),
                second: array(&u2),
                cross_norm: a3_sq.sqrt(),
            });
        }
        let c12 = a1.dot(&u2);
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
        Ok(Self {
            base: u1 * alpha + u2 * beta,
            offset: a3 * gamma,
            kind,
        })
    }
}

/// One branch of subproblem 2 through `c`: the `atan2` arguments `(y, x)`
/// of `θ₁ = SP1(a1, c → q)` and `θ₂ = SP1(a2, p → c)`.
#[derive(Debug, Clone, Copy)]
struct BranchArguments {
    theta_1: (f64, f64),
    theta_2: (f64, f64),
}

impl BranchArguments {
    #[inline(always)]
    fn of(
        a1: impl Axis,
        a2: impl Axis,
        p: &Vector3<f64>,
        q: &Vector3<f64>,
        c: &Vector3<f64>,
    ) -> Result<Self> {
        Ok(Self {
            theta_2: subproblem1_arguments(a2, p, c)?,
            theta_1: subproblem1_arguments(a1, c, q)?,
        })
    }

    fn angles(&self) -> AnglePair {
        AnglePair {
            theta_1: atan2(self.theta_1.0, self.theta_1.1),
            theta_2: atan2(self.theta_2.0, self.theta_2.1),
        }
    }

    /// `|θ₁| + |θ₂|` as `arg` of the product `(x₁ + i|y₁|)(x₂ + i|y₂|)`.
    fn magnitude(&self) -> Magnitude {
        let ((y1, x1), (y2, x2)) = (self.theta_1, self.theta_2);
        let (y1, y2) = (y1.abs(), y2.abs());
        let half_turn = |y: f64, x: f64| y == 0.0 && x < 0.0;
        Magnitude {
            re: x1 * x2 - y1 * y2,
            im: x1 * y2 + x2 * y1,
            full_turn: half_turn(y1, x1) && half_turn(y2, x2),
        }
    }
}

/// An angle in `[0, 2π]` as the point `(re, im)` at that argument, with
/// `2π` itself (both angles exactly π) flagged since its point is that of 0.
#[derive(Debug, Clone, Copy)]
struct Magnitude {
    re: f64,
    im: f64,
    full_turn: bool,
}

impl Magnitude {
    /// 0 for `[0, π)`, 1 for `[π, 2π)`, 2 for `2π`.
    fn half(&self) -> u8 {
        if self.full_turn {
            2
        } else if self.im > 0.0 || (self.im == 0.0 && self.re > 0.0) {
            0
        } else {
            1
        }
    }

    /// Whether this angle is smaller than `other`: by half, then (within a
    /// half, where the two differ by less than π) by the sign of the cross
    /// product.
    fn is_less_than(&self, other: &Self) -> bool {
        match self.half().cmp(&other.half()) {
            Ordering::Less => true,
            Ordering::Greater => false,
            Ordering::Equal => self.half() != 2 && self.re * other.im - self.im * other.re > 0.0,
        }
    }
}

/// A rotation axis through the origin, as the subproblems use it: any unit
/// vector, or a coordinate axis whose products skip the zero components. The
/// skipped terms are exact zeros, so both give the same values (to the sign
/// of a zero).
trait Axis: Copy {
    /// The unit vector.
    fn unit(self) -> Vector3<f64>;
    /// `⟨a, v⟩`.
    fn dot(self, v: &Vector3<f64>) -> f64;
    /// `v − a⟨a, v⟩`, the part of `v` normal to the axis.
    fn reject(self, v: &Vector3<f64>) -> Vector3<f64>;
    /// `⟨a, u × v⟩`.
    fn triple(self, u: &Vector3<f64>, v: &Vector3<f64>) -> f64;
}

/// Any unit axis.
#[derive(Clone, Copy)]
struct AnyAxis<'a>(&'a Unit<Vector3<f64>>);

impl Axis for AnyAxis<'_> {
    fn unit(self) -> Vector3<f64> {
        self.0.into_inner()
    }

    fn dot(self, v: &Vector3<f64>) -> f64 {
        self.0.dot(v)
    }

    fn reject(self, v: &Vector3<f64>) -> Vector3<f64> {
        v - self.0.into_inner() * self.0.dot(v)
    }

    fn triple(self, u: &Vector3<f64>, v: &Vector3<f64>) -> f64 {
        self.0.dot(&u.cross(v))
    }
}

/// The coordinate axis `e_K`.
#[derive(Clone, Copy)]
struct Basis<const K: usize>;

impl<const K: usize> Axis for Basis<K> {
    fn unit(self) -> Vector3<f64> {
        let mut e = Vector3::zeros();
        e[K] = 1.0;
        e
    }

    fn dot(self, v: &Vector3<f64>) -> f64 {
        v[K]
    }

    fn reject(self, v: &Vector3<f64>) -> Vector3<f64> {
        let mut r = *v;
        r[K] = 0.0;
        r
    }

    fn triple(self, u: &Vector3<f64>, v: &Vector3<f64>) -> f64 {
        let (i, j) = ((K + 1) % 3, (K + 2) % 3);
        u[i] * v[j] - u[j] * v[i]
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use modik_testkit::SeededRng;

    /// The coordinate-axis path gives the general path's values: the terms
    /// it skips are exact zeros.
    #[test]
    fn coordinate_axes_give_the_general_values() {
        let mut rng = SeededRng::new(2);
        let e = |k: usize| {
            let mut v = Vector3::zeros();
            v[k] = 1.0;
            Unit::new_unchecked(v)
        };
        let (x, y, z) = (e(0), e(1), e(2));
        for _ in 0..200 {
            let (p, q) = (rng.vector(2.0), rng.vector(2.0));
            let pairs = [
                (Branches::of(Basis::<2>, Basis::<0>, &p, &q), (&z, &x)),
                (Branches::of(Basis::<0>, Basis::<1>, &p, &q), (&x, &y)),
                (Branches::of(Basis::<1>, Basis::<2>, &p, &q), (&y, &z)),
            ];
            for (special, (a1, a2)) in pairs {
                let general = Branches::of(AnyAxis(a1), AnyAxis(a2), &p, &q).unwrap();
                let special = special.unwrap();
                assert_eq!(special.kind, general.kind);
                let arguments = |b: &Branches| {
                    (
                        b.plus.theta_1,
                        b.plus.theta_2,
                        b.minus.map(|m| (m.theta_1, m.theta_2)),
                    )
                };
                assert_eq!(arguments(&special), arguments(&general));
            }
        }
    }
}

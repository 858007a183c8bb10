//! Paden–Kahan subproblems 1 and 2 (MLS94, §3.2).

use nalgebra::{Unit, Vector3};

use crate::axis::Axis;
use crate::error::{Error, Result};

/// Relative size below which a projected vector, an axis cross product or a
/// difference of squared lengths is treated as zero: a few hundred ulps of
/// the input's magnitude, well above rounding noise and far below any
/// geometry worth solving.
const DEGENERACY_RELATIVE_TOL: f64 = 256.0 * f64::EPSILON;

/// The largest coordinate a subproblem's points may have (in any length
/// unit). The solution is built from squares and products of the points
/// divided by `|a₁ × a₂|²`, which is at least `(256 ε)²` for axes that are
/// not parallel: below 1e100 every such product stays below 1e254, far
/// from overflow, so every solution returned is finite. Larger points are
/// refused ([`Error::PointTooLarge`]) rather than answered with NaN.
pub const MAX_SUBPROBLEM_COORDINATE: f64 = 1e100;

/// [`Error::NonFinitePoint`] when a coordinate of `v` is not finite,
/// [`Error::PointTooLarge`] when one exceeds [`MAX_SUBPROBLEM_COORDINATE`]
/// in magnitude.
#[inline]
fn check_point(what: &'static str, v: &Vector3<f64>) -> Result<()> {
    if v.iter().any(|c| !c.is_finite()) {
        // Checked apart: a NaN is lost in `amax`, and a coordinate along a
        // coordinate axis never reaches the projections.
        return Err(Error::NonFinitePoint {
            what,
            value: array(v),
        });
    }
    if v.amax() > MAX_SUBPROBLEM_COORDINATE {
        return Err(Error::PointTooLarge {
            what,
            value: array(v),
        });
    }
    Ok(())
}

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
/// axis and any angle serves); [`Error::NonFinitePoint`] and
/// [`Error::PointTooLarge`] for a coordinate that is not finite or beyond
/// [`MAX_SUBPROBLEM_COORDINATE`].
pub fn subproblem1(axis: &Unit<Vector3<f64>>, u: &Vector3<f64>, v: &Vector3<f64>) -> Result<f64> {
    check_point("u", u)?;
    check_point("v", v)?;
    Arguments::of(Axis::of(axis), u, v).map(Arguments::angle)
}

/// Whether `projected`, the part of `original` normal to an axis, is zero
/// to rounding (or not a number).
#[inline]
fn vanishes(original: &Vector3<f64>, projected: &Vector3<f64>) -> bool {
    let norm_sq = projected.norm_squared();
    let floor_sq = DEGENERACY_RELATIVE_TOL * DEGENERACY_RELATIVE_TOL * original.norm_squared();
    norm_sq.is_nan() || norm_sq <= floor_sq.max(f64::MIN_POSITIVE)
}

/// The error of a subproblem 1 whose `u` or `v` lies on the axis (built
/// apart, so that the solving path stays small).
#[cold]
fn zero_projection(axis: Axis, u: &Vector3<f64>, v: &Vector3<f64>) -> Error {
    let up = axis.reject(u);
    let (original, projected) = if vanishes(u, &up) {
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

/// The `atan2` arguments `(y, x) = (⟨ω, u'×v'⟩, ⟨u', v'⟩)` of one
/// subproblem 1, after its degeneracy checks.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Arguments {
    y: f64,
    x: f64,
}

impl Arguments {
    #[inline(always)]
    fn of(axis: Axis, u: &Vector3<f64>, v: &Vector3<f64>) -> Result<Self> {
        let (up, vp) = (axis.reject(u), axis.reject(v));
        if vanishes(u, &up) || vanishes(v, &vp) {
            return Err(zero_projection(axis, u, v));
        }
        Ok(Self {
            y: axis.triple(&up, &vp),
            x: up.dot(&vp),
        })
    }

    fn angle(self) -> f64 {
        self.y.atan2(self.x)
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

    /// `|θ₁ − θ₁'| + |θ₂ − θ₂'|`, the distance used to keep to a branch.
    pub fn distance(&self, other: &AnglePair) -> f64 {
        (self.theta_1 - other.theta_1).abs() + (self.theta_2 - other.theta_2).abs()
    }
}

/// Which of subproblem 2's intersection points `c = α a₁ + β a₂ ± γ a₃` a
/// solution goes through.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Branch {
    /// `+γ` (also the only one when `γ = 0`).
    Plus,
    /// `−γ`.
    Minus,
}

/// How subproblem 2 was solved.
///
/// The circles of subproblem 2 meet where `γ² ≥ 0`, but a meeting point `c`
/// is only a solution when `|p| = |q|` too (`c` lies on `p`'s circle about
/// `a₂`, so `|c| = |p|`, and a turn about `a₁` maps `c` onto `q` only if
/// `|c| = |q|`). Both tests use the relative tolerance `256 ε` of the
/// larger squared length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Subproblem2Kind {
    /// Two exact solutions: `γ² > 0` and `|p| = |q|`.
    TwoSolutions,
    /// One exact solution: `γ² = 0` and `|p| = |q|` (both branches coincide).
    OneSolution,
    /// No rotation maps `p` onto `q`: `γ² < 0` (then `γ = 0` is used) or
    /// `|p| ≠ |q|`. Each branch turns `p` onto its point `c` and `c` as
    /// close to `q` as a turn about `a₁` can (subproblem 1's least-squares
    /// angle); the caller carries the residual.
    Approximate {
        /// `γ²` (m²); negative when the circles miss.
        gamma_squared: f64,
        /// `|q|² − |p|²` (m²).
        norm_squared_gap: f64,
    },
}

/// One solution of subproblem 2 and the branch it took.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution {
    /// The branch.
    pub branch: Branch,
    /// Its angles.
    pub angles: AnglePair,
}

/// Result of subproblem 2: both branches, whose angles are computed when
/// asked for, and how they were found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Subproblem2 {
    plus: [Arguments; 2],
    /// `None` when `γ = 0`: both branches go through the one point `c`.
    minus: Option<[Arguments; 2]>,
    kind: Subproblem2Kind,
}

impl Subproblem2 {
    /// How the branches were found.
    pub fn kind(&self) -> Subproblem2Kind {
        self.kind
    }

    /// Whether `R(a₁, θ₁) R(a₂, θ₂) p = q` holds (to the tolerance) on the
    /// branches: [`Subproblem2Kind::TwoSolutions`] or
    /// [`Subproblem2Kind::OneSolution`].
    pub fn is_exact(&self) -> bool {
        !matches!(self.kind, Subproblem2Kind::Approximate { .. })
    }

    /// The angles of `branch`: `θ₂ = SP1(a₂, p → c)`, `θ₁ = SP1(a₁, c → q)`.
    pub fn angles(&self, branch: Branch) -> AnglePair {
        let [theta_1, theta_2] = match branch {
            Branch::Plus => self.plus,
            Branch::Minus => self.minus.unwrap_or(self.plus),
        };
        AnglePair {
            theta_1: theta_1.angle(),
            theta_2: theta_2.angle(),
        }
    }

    /// Both solutions, `+γ` first (the same angles twice when `γ = 0`).
    pub fn solutions(&self) -> [Solution; 2] {
        [Branch::Plus, Branch::Minus].map(|branch| Solution {
            branch,
            angles: self.angles(branch),
        })
    }

    /// The solution with the smaller `|θ₁| + |θ₂|` (`+γ` on a tie).
    ///
    /// The magnitudes are compared without their `atan2`: with
    /// `θ = atan2(y, x)`, `|θ₁| + |θ₂|` is the argument in `[0, 2π]` of
    /// `(x₁ + i|y₁|)(x₂ + i|y₂|)`, ordered by its half plane and then by the
    /// sign of a cross product; only the chosen branch's angles are computed.
    /// Branches whose magnitudes agree to rounding may be ordered either way.
    pub fn smallest(&self) -> Solution {
        let take_minus = self
            .minus
            .is_some_and(|minus| Magnitude::of(&minus).is_less_than(&Magnitude::of(&self.plus)));
        let branch = if take_minus {
            Branch::Minus
        } else {
            Branch::Plus
        };
        Solution {
            branch,
            angles: self.angles(branch),
        }
    }

    /// The solution closest (in `|Δθ₁| + |Δθ₂|`) to `previous` (`+γ` on a
    /// tie).
    pub fn closest_to(&self, previous: &AnglePair) -> Solution {
        let [plus, minus] = self.solutions();
        if self.minus.is_some() && minus.angles.distance(previous) < plus.angles.distance(previous)
        {
            minus
        } else {
            plus
        }
    }
}

/// `|θ₁| + |θ₂| ∈ [0, 2π]` of a branch as the point `(re, im)` at that
/// argument, with `2π` itself (both angles exactly π) flagged, since its
/// point is that of 0.
struct Magnitude {
    re: f64,
    im: f64,
    full_turn: bool,
}

impl Magnitude {
    fn of([theta_1, theta_2]: &[Arguments; 2]) -> Self {
        let (x1, y1, x2, y2) = (theta_1.x, theta_1.y.abs(), theta_2.x, theta_2.y.abs());
        let half_turn = |y: f64, x: f64| y == 0.0 && x < 0.0;
        Self {
            re: x1 * x2 - y1 * y2,
            im: x1 * y2 + x2 * y1,
            full_turn: half_turn(y1, x1) && half_turn(y2, x2),
        }
    }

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

    /// By half plane, then (within a half, where two angles differ by less
    /// than π) by the sign of the cross product.
    fn is_less_than(&self, other: &Self) -> bool {
        match self.half().cmp(&other.half()) {
            std::cmp::Ordering::Less => true,
            std::cmp::Ordering::Greater => false,
            std::cmp::Ordering::Equal => {
                self.half() != 2 && self.re * other.im - self.im * other.re > 0.0
            }
        }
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
/// Paper: Eqs. (12)–(19); MLS94 §3.2.
///
/// # Errors
/// [`Error::ParallelAxes`] when `a₁ ∥ a₂`; [`Error::ZeroProjection`] when `p`
/// lies on `a₂` or `q` on `a₁` (an angle is then undetermined);
/// [`Error::NonFinitePoint`] and [`Error::PointTooLarge`] for a coordinate
/// that is not finite or beyond [`MAX_SUBPROBLEM_COORDINATE`].
pub fn subproblem2(
    a1: &Unit<Vector3<f64>>,
    a2: &Unit<Vector3<f64>>,
    p: &Vector3<f64>,
    q: &Vector3<f64>,
) -> Result<Subproblem2> {
    check_point("p", p)?;
    check_point("q", q)?;
    let (a1, a2) = (Axis::of(a1), Axis::of(a2));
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
    let (p_sq, q_sq) = (p.norm_squared(), q.norm_squared());
    let gamma_squared = (p_sq - alpha * alpha - beta * beta - 2.0 * alpha * beta * c12) / a3_sq;
    let zero = DEGENERACY_RELATIVE_TOL * p_sq.max(q_sq).max(f64::MIN_POSITIVE);
    let norm_squared_gap = q_sq - p_sq;
    let kind = if norm_squared_gap.abs() > zero || gamma_squared < -zero {
        Subproblem2Kind::Approximate {
            gamma_squared,
            norm_squared_gap,
        }
    } else if gamma_squared > zero {
        Subproblem2Kind::TwoSolutions
    } else {
        Subproblem2Kind::OneSolution
    };
    // θ₂ = SP1(a₂, p → c) first, then θ₁ = SP1(a₁, c → q), per branch.
    let base = u1 * alpha + u2 * beta;
    let two = gamma_squared > zero;
    let offset = if two {
        a3 * gamma_squared.sqrt()
    } else {
        Vector3::zeros()
    };
    let c_plus = base + offset;
    let plus_2 = Arguments::of(a2, p, &c_plus)?;
    let plus = [Arguments::of(a1, &c_plus, q)?, plus_2];
    let minus = if two {
        let c_minus = base - offset;
        let minus_2 = Arguments::of(a2, p, &c_minus)?;
        Some([Arguments::of(a1, &c_minus, q)?, minus_2])
    } else {
        None
    };
    Ok(Subproblem2 { plus, minus, kind })
}

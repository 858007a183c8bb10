//! The linearised step of SPEC §6: minimum-norm solution of `J δ = Δ` by the
//! SVD, the null-space basis, damping near singularity.

use nalgebra::{Cholesky, DMatrix, DVector, Matrix3, Matrix6xX, U3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::svd::{SvdKind, svd};

/// Which singular values count as zero.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum RankCutoff {
    /// `σ_i ≤ σ_max · max(m, n) · ε`, the usual numerical rank (SPEC §6).
    MachinePrecision,
    /// `σ_i ≤ ratio · σ_max`.
    Relative {
        /// The ratio, dimensionless.
        ratio: f64,
    },
    /// `σ_i ≤ sigma`, in the units of the Jacobian (m for the position rows
    /// of revolute joints).
    Absolute {
        /// The threshold.
        sigma: f64,
    },
}

impl RankCutoff {
    /// The threshold below which a singular value counts as zero.
    fn threshold(&self, sigma_max: f64, rows: usize, cols: usize) -> f64 {
        match *self {
            RankCutoff::MachinePrecision => sigma_max * rows.max(cols) as f64 * f64::EPSILON,
            RankCutoff::Relative { ratio } => ratio * sigma_max,
            RankCutoff::Absolute { sigma } => sigma,
        }
    }

    fn validate(&self) -> Result<()> {
        match *self {
            RankCutoff::MachinePrecision => Ok(()),
            RankCutoff::Relative { ratio } => non_negative("rank_cutoff.ratio", ratio),
            RankCutoff::Absolute { sigma } => non_negative("rank_cutoff.sigma", sigma),
        }
    }
}

/// Damping of the step near singularity (damped least squares).
///
/// With damping λ each kept singular direction gets the filter factor
/// `σ/(σ² + λ²)` instead of `1/σ`, which is exactly
/// `δ = Jᵀ (J Jᵀ + λ² I)⁻¹ Δ` (Nakamura & Hanafusa 1986). λ is in the
/// units of the constraint rows: m for the position rows of revolute joints
/// (the same number damps angle-sum rows, in rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Damping {
    /// Plain pseudoinverse: needs full row rank.
    None,
    /// The same λ at every step (the peer benchmarks' one-step methods use
    /// λ = 1e-4 m).
    Constant {
        /// λ, m.
        lambda_m: f64,
    },
    /// λ only near singularity: `λ² = λ_max² (1 − (σ_min/σ_t)²)` when
    /// `σ_min < σ_t`, 0 otherwise (Maciejewski & Klein 1988).
    Adaptive {
        /// λ_max, m.
        lambda_max_m: f64,
        /// σ_t, the smallest singular value treated as regular, m.
        sigma_threshold_m: f64,
    },
}

impl Damping {
    /// λ for a step whose smallest row singular value is `sigma_min`.
    fn lambda(&self, sigma_min: f64) -> f64 {
        match *self {
            Damping::None => 0.0,
            Damping::Constant { lambda_m } => lambda_m,
            Damping::Adaptive {
                lambda_max_m,
                sigma_threshold_m,
            } => {
                if sigma_min < sigma_threshold_m {
                    let r = sigma_min / sigma_threshold_m;
                    lambda_max_m * (1.0 - r * r).sqrt()
                } else {
                    0.0
                }
            }
        }
    }

    fn validate(&self) -> Result<()> {
        match *self {
            Damping::None => Ok(()),
            Damping::Constant { lambda_m } => non_negative("damping.lambda_m", lambda_m),
            Damping::Adaptive {
                lambda_max_m,
                sigma_threshold_m,
            } => {
                non_negative("damping.lambda_max_m", lambda_max_m)?;
                positive("damping.sigma_threshold_m", sigma_threshold_m)
            }
        }
    }
}

/// Settings of one linearised step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StepSettings {
    /// Which singular values count as zero.
    pub rank_cutoff: RankCutoff,
    /// Damping near singularity.
    pub damping: Damping,
}

impl StepSettings {
    /// The plain minimum-norm step of SPEC §6: machine-precision rank,
    /// no damping.
    pub fn minimum_norm() -> Self {
        Self {
            rank_cutoff: RankCutoff::MachinePrecision,
            damping: Damping::None,
        }
    }

    /// A constantly damped step, `δ = Jᵀ (J Jᵀ + λ² I)⁻¹ Δ`.
    pub fn damped(lambda_m: f64) -> Self {
        Self {
            rank_cutoff: RankCutoff::MachinePrecision,
            damping: Damping::Constant { lambda_m },
        }
    }

    /// Checks every number.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for a negative or non-finite number.
    pub fn validate(&self) -> Result<()> {
        self.rank_cutoff.validate()?;
        self.damping.validate()
    }
}

pub(crate) fn non_negative(what: &'static str, value: f64) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidSetting { what, value })
    }
}

pub(crate) fn positive(what: &'static str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidSetting { what, value })
    }
}

/// The null space of a matrix from its full SVD.
#[derive(Debug, Clone, PartialEq)]
pub struct NullSpace {
    /// Orthonormal basis, n × (n − rank): the right singular vectors of the
    /// zero singular values (and of the missing ones when m < n).
    pub basis: DMatrix<f64>,
    /// Numerical rank under the cut-off.
    pub rank: usize,
    /// All `min(m, n)` singular values, nonincreasing.
    pub singular_values: DVector<f64>,
}

/// The null space of `matrix` (m × n) by faer's full SVD.
///
/// # Errors
/// [`Error::NonFiniteInput`] and [`Error::SvdFailed`].
pub fn null_space(matrix: &DMatrix<f64>, cutoff: RankCutoff) -> Result<NullSpace> {
    cutoff.validate()?;
    check_finite("jacobian", matrix.as_slice())?;
    let f = svd(matrix, SvdKind::Full)?;
    let rank = numerical_rank(&f.singular_values, cutoff, matrix.nrows(), matrix.ncols());
    let n = matrix.ncols();
    Ok(NullSpace {
        basis: f.v.columns(rank, n - rank).into_owned(),
        rank,
        singular_values: f.singular_values,
    })
}

fn numerical_rank(sigma: &DVector<f64>, cutoff: RankCutoff, rows: usize, cols: usize) -> usize {
    let sigma_max = sigma.iter().copied().fold(0.0, f64::max);
    let threshold = cutoff.threshold(sigma_max, rows, cols);
    sigma.iter().take_while(|&&s| s > threshold).count()
}

fn check_finite(what: &'static str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(Error::NonFiniteInput {
            what,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// Largest `|J δ − Δ| / |Δ|` for which an undamped rank-deficient system
/// still counts as consistent (`Δ` in the range of `J`): √ε, half the digits,
/// far above the round-off of a consistent solve and far below any
/// increment that genuinely leaves the range.
const CONSISTENT_RESIDUAL_RATIO: f64 = 1.5e-8;

/// One solved linearised step.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearStep {
    /// The joint increment δ (rad or m per joint).
    pub delta: DVector<f64>,
    /// Numerical rank of the constraint Jacobian.
    pub rank: usize,
    /// Number of constraint rows m.
    pub rows: usize,
    /// All `min(m, n)` singular values, nonincreasing.
    pub singular_values: DVector<f64>,
    /// The damping λ applied, m (0 when undamped).
    pub damping_m: f64,
    /// `|J δ − Δ|`, in the units of the rows (m for position rows).
    pub constraint_residual: f64,
}

impl LinearStep {
    /// Largest singular value (0 for an empty matrix).
    pub fn sigma_max(&self) -> f64 {
        self.singular_values.iter().copied().fold(0.0, f64::max)
    }

    /// Smallest singular value of the row space: the last singular value, or
    /// 0 when there are more rows than joints (the missing ones are zero).
    pub fn sigma_min(&self) -> f64 {
        row_sigma_min(&self.singular_values, self.rows)
    }

    /// `σ_max / σ_min` (infinite at a singularity).
    pub fn condition_number(&self) -> f64 {
        let min = self.sigma_min();
        if min > 0.0 {
            self.sigma_max() / min
        } else {
            f64::INFINITY
        }
    }

    /// Whether the rank is below the number of rows.
    pub fn is_rank_deficient(&self) -> bool {
        self.rank < self.rows
    }
}

fn row_sigma_min(sigma: &DVector<f64>, rows: usize) -> f64 {
    match sigma.as_slice().last() {
        Some(&last) if sigma.len() >= rows => last,
        _ => 0.0,
    }
}

/// Solves the linearised constraints `J δ = Δ` for the minimum-norm δ and
/// adds the secondary objective `z` projected into the null space:
///
/// ```text
/// δ = Σ_{i<r} f(σ_i) v_i u_iᵀ Δ + N Nᵀ z,   f(σ) = σ / (σ² + λ²)
/// ```
///
/// with `r` the numerical rank, `N` the null-space basis (the right singular
/// vectors from `r` on) and `λ` the damping (0: `f = 1/σ`, the pseudoinverse
/// `J⁺`, so `δ = J⁺Δ + (I − J⁺J) z`). The minimum-norm part comes from a thin
/// SVD; a full SVD is taken only when `secondary` is given. faer computes both.
///
/// Paper: Eqs. (29)–(31), read as SPEC §6 states (the KKT solution of
/// `min ½|δ|²` subject to `J δ = Δ`).
///
/// # Errors
/// [`Error::InvalidSetting`], [`Error::NonFiniteInput`], [`Error::SvdFailed`],
/// and [`Error::RankDeficient`] when the step is undamped, the rank is below
/// the number of rows and `Δ` leaves the range of `J` (the constraints are
/// inconsistent: `|J δ − Δ| > √ε·|Δ|`). A rank-deficient but consistent
/// system (say a planar arm on a planar path) is solved, and the step
/// reports its rank.
///
/// # Panics
/// If `rhs.len() != jacobian.nrows()` or `secondary` does not have
/// `jacobian.ncols()` entries.
#[track_caller]
pub fn solve_linearised(
    jacobian: &DMatrix<f64>,
    rhs: &DVector<f64>,
    secondary: Option<&DVector<f64>>,
    settings: &StepSettings,
) -> Result<LinearStep> {
    let (rows, cols) = jacobian.shape();
    assert_eq!(
        rhs.len(),
        rows,
        "rhs must have one entry per constraint row"
    );
    if let Some(z) = secondary {
        assert_eq!(
            z.len(),
            cols,
            "secondary objective must have one entry per joint"
        );
    }
    settings.validate()?;
    check_finite("jacobian", jacobian.as_slice())?;
    check_finite("rhs", rhs.as_slice())?;
    if let Some(z) = secondary {
        check_finite("secondary", z.as_slice())?;
    }
    let kind = if secondary.is_some() {
        SvdKind::Full
    } else {
        SvdKind::Thin
    };
    let f = svd(jacobian, kind)?;
    let rank = numerical_rank(&f.singular_values, settings.rank_cutoff, rows, cols);
    let sigma_min = row_sigma_min(&f.singular_values, rows);
    let lambda = settings.damping.lambda(sigma_min);
    let mut delta = DVector::zeros(cols);
    for i in 0..rank {
        let s = f.singular_values[i];
        let coefficient = s / (s * s + lambda * lambda) * f.u.column(i).dot(rhs);
        delta.axpy(coefficient, &f.v.column(i), 1.0);
    }
    if let Some(z) = secondary {
        let basis = f.v.columns(rank, cols - rank);
        delta += basis * (basis.transpose() * z);
    }
    let constraint_residual = (jacobian * &delta - rhs).norm();
    if rank < rows && lambda == 0.0 && constraint_residual > CONSISTENT_RESIDUAL_RATIO * rhs.norm()
    {
        return Err(Error::RankDeficient {
            rank,
            rows,
            singular_values: f.singular_values.as_slice().to_vec(),
            residual: constraint_residual,
        });
    }
    Ok(LinearStep {
        delta,
        rank,
        rows,
        singular_values: f.singular_values,
        damping_m: lambda,
        constraint_residual,
    })
}

/// The Gram matrix `G = J_c J_cᵀ` of the position rows `J_c` (rows 3–5) of
/// a geometric Jacobian with at least three joints, conditioned well enough
/// for its eigenvalues to give the singular values of `J_c`:
///
/// ```text
/// G = J_c J_cᵀ = U Λ Uᵀ   ⇒   J_c = U Σ Vᵀ,  σ_i = √λ_i
/// ```
///
/// Trusted when `det G / (tr G)³ ≥ 1e-8`, which implies `λ_min/λ_max ≥ 1e-8`
/// (`det G / (tr G)³ ≤ λ₂λ₃/λ₁² ≤ λ₃/λ₁`), i.e. `cond(J_c) ≤ 1e4`: the
/// eigenvalues carry an absolute error of about `3ε·λ_max`, so the singular
/// values keep a relative accuracy better than 1e-7 there.
#[derive(Debug, Clone)]
pub(crate) struct Gram {
    /// `J_c J_cᵀ`.
    pub(crate) matrix: Matrix3<f64>,
    /// Its Cholesky factor.
    cholesky: Cholesky<f64, U3>,
}

impl Gram {
    /// The trusted Gram matrix of `jacobian6`'s position rows, or `None` (an
    /// ill-conditioned one, or fewer than three joints: faer's SVD is then
    /// the one to take).
    pub(crate) fn of(jacobian6: &Matrix6xX<f64>) -> Option<Self> {
        if jacobian6.ncols() < 3 {
            return None;
        }
        let mut matrix = Matrix3::zeros();
        for column in jacobian6.column_iter() {
            let c = column.fixed_rows::<3>(3);
            matrix += c * c.transpose();
        }
        let cholesky = matrix.cholesky()?;
        let trace = matrix.trace();
        // NaN entries refuse too.
        let trusted =
            cholesky.determinant() >= NORMAL_EQUATIONS_MIN_DET_RATIO * trace * trace * trace;
        trusted.then_some(Self { matrix, cholesky })
    }

    /// The singular values of `J_c`, nonincreasing: the square roots of the
    /// eigenvalues of `G`.
    pub(crate) fn singular_values(&self) -> [f64; 3] {
        let mut lambda: [f64; 3] = self.matrix.symmetric_eigenvalues().into();
        lambda.sort_by(|a, b| b.total_cmp(a));
        lambda.map(|l| l.max(0.0).sqrt())
    }
}

/// A position step solved by [`gram_step`].
#[derive(Debug, Clone)]
pub(crate) struct GramStep {
    /// The Gram matrix, whose eigenvalues give the step's singular values.
    pub(crate) gram: Gram,
    /// The damping λ applied.
    pub(crate) damping_m: f64,
    /// `|J_c δ − Δ|`.
    pub(crate) residual: f64,
}

/// The step of [`solve_linearised`] for the three position rows (3–5) of a
/// geometric Jacobian, without a secondary objective and with the
/// machine-precision rank cut-off, from the trusted [`Gram`] matrix instead
/// of an SVD of `J_c`: with full rank (which the trust implies),
///
/// ```text
/// δ = Σ_i f(σ_i) v_i u_iᵀ Δ = J_cᵀ U (Λ + λ² I)⁻¹ Uᵀ Δ = J_cᵀ (G + λ² I)⁻¹ Δ
/// ```
///
/// solved by a Cholesky factorisation: the same rank (3), damping and
/// minimum-norm step. Writes δ into `delta`, or returns `None` (leaving
/// `delta` untouched) where [`Gram::of`] declines or the cut-off is a custom
/// one, so that the caller takes faer's SVD.
pub(crate) fn gram_step(
    jacobian6: &Matrix6xX<f64>,
    rhs: &Vector3<f64>,
    settings: &StepSettings,
    delta: &mut [f64],
) -> Option<GramStep> {
    if settings.rank_cutoff != RankCutoff::MachinePrecision {
        return None;
    }
    let gram = Gram::of(jacobian6)?;
    let damping_m = match settings.damping {
        Damping::None => 0.0,
        Damping::Constant { lambda_m } => lambda_m,
        Damping::Adaptive { .. } => settings.damping.lambda(gram.singular_values()[2]),
    };
    let y = if damping_m == 0.0 {
        gram.cholesky.solve(rhs)
    } else {
        (gram.matrix + Matrix3::identity() * (damping_m * damping_m))
            .cholesky()?
            .solve(rhs)
    };
    let mut reached = Vector3::zeros();
    for (d, column) in delta.iter_mut().zip(jacobian6.column_iter()) {
        let c = column.fixed_rows::<3>(3);
        *d = c.dot(&y);
        reached += c * *d;
    }
    Some(GramStep {
        gram,
        damping_m,
        residual: (reached - rhs).norm(),
    })
}

/// Smallest `det(A) / tr(A)³` for which the normal equations are trusted.
/// Since `det(A)/tr(A)³ ≤ λ_min/λ_max`, it guarantees `cond(A) ≤ 1e8`, so
/// `cond(J) ≤ 1e4` and the Cholesky solve loses at most ≈ 1e8·ε ≈ 2e-8 of
/// relative accuracy; beyond, the SVD step is taken instead.
const NORMAL_EQUATIONS_MIN_DET_RATIO: f64 = 1e-8;

/// The damped position step `δ = J_cᵀ (J_c J_cᵀ + λ² I)⁻¹ Δ` by a 3×3
/// Cholesky factorisation, with `J_c` the position rows (3–5) of a geometric
/// Jacobian. Writes δ into `delta` and returns `true`, or returns `false`
/// (leaving `delta` untouched) when the system is too ill-conditioned to
/// trust, so that the caller takes the SVD step.
pub(crate) fn normal_equations_step(
    jacobian6: &Matrix6xX<f64>,
    rhs: &Vector3<f64>,
    lambda_m: f64,
    delta: &mut [f64],
) -> bool {
    let mut a = Matrix3::identity() * (lambda_m * lambda_m);
    for column in jacobian6.column_iter() {
        let c = column.fixed_rows::<3>(3);
        a += c * c.transpose();
    }
    let trace = a.trace();
    let Some(cholesky) = a.cholesky() else {
        return false;
    };
    // Written so that a NaN determinant also refuses.
    let trusted = cholesky.determinant() >= NORMAL_EQUATIONS_MIN_DET_RATIO * trace * trace * trace;
    if !trusted {
        return false;
    }
    let y = cholesky.solve(rhs);
    for (d, column) in delta.iter_mut().zip(jacobian6.column_iter()) {
        *d = column.fixed_rows::<3>(3).dot(&y);
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A geometric Jacobian whose position rows are `U diag(σ) Vᵀ` with
    /// `σ = (1, s, c)`: orthonormal `U` (3 × 3) and `V` (n × 3) from QR of
    /// seeded entries.
    fn jacobian_with(entries: &[f64], n: usize, s: f64, c: f64) -> Matrix6xX<f64> {
        let u = DMatrix::from_column_slice(3, 3, &entries[..9]).qr().q();
        let v = DMatrix::from_column_slice(n, 3, &entries[9..9 + 3 * n])
            .qr()
            .q();
        let position =
            u * DMatrix::from_diagonal(&DVector::from_vec(vec![1.0, s, c])) * v.transpose();
        let mut j = Matrix6xX::zeros(n);
        j.fixed_rows_mut::<3>(3).copy_from(&position);
        j
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// The Gram step is faer's SVD step (singular values, minimum-norm
        /// δ, residual) wherever it trusts itself, and declines the
        /// ill-conditioned rest.
        #[test]
        fn gram_step_equals_the_svd_step(
            entries in proptest::collection::vec(-1.0..1.0f64, 30),
            n in 3usize..=7,
            decades in 0.0..6.0f64,
            middle in 0.0..1.0f64,
            rhs in proptest::array::uniform3(-1.0..1.0f64),
            damped in any::<bool>(),
        ) {
            let c = 10f64.powf(-decades);
            let s = c + (1.0 - c) * middle;
            let j = jacobian_with(&entries, n, s, c);
            let rhs = Vector3::from(rhs);
            let settings = if damped { StepSettings::damped(1e-4) } else { StepSettings::minimum_norm() };
            let mut delta = vec![0.0; n];
            let gram = gram_step(&j, &rhs, &settings, &mut delta);
            let position = DMatrix::from_fn(3, n, |r, k| j[(3 + r, k)]);
            let svd = solve_linearised(&position, &DVector::from_column_slice(rhs.as_slice()), None, &settings)
                .expect("faer's SVD of a finite full-rank matrix converges");
            let kappa = svd.condition_number();
            // The eigenvalues of J Jᵀ are exact to ≈ 3ε λ_max, so σ_i to
            // ≈ 1.5ε σ_max²/σ_i, and the solve to ≈ ε κ² relative.
            let tolerance = 64.0 * f64::EPSILON * kappa * kappa;
            let sigma = &svd.singular_values;
            let lambda = sigma.map(|s| s * s);
            let det_ratio = lambda.iter().product::<f64>() / lambda.sum().powi(3);
            match gram {
                Some(g) => {
                    prop_assert!(kappa <= 1.01e4, "trusted at κ = {kappa:e}");
                    let ours = g.gram.singular_values();
                    for (a, b) in ours.iter().zip(sigma.iter()) {
                        prop_assert!((a - b).abs() <= tolerance * b, "σ {a} vs {b}");
                    }
                    prop_assert_eq!(g.damping_m, svd.damping_m);
                    let scale = svd.delta.norm().max(1.0);
                    for (a, b) in delta.iter().zip(svd.delta.iter()) {
                        prop_assert!((a - b).abs() <= tolerance * scale, "{a} vs {b} at κ = {kappa:e}");
                    }
                    prop_assert!((g.residual - svd.constraint_residual).abs() <= tolerance * rhs.norm().max(1.0));
                }
                None => prop_assert!(det_ratio <= 1.01 * NORMAL_EQUATIONS_MIN_DET_RATIO, "declined at det/tr³ = {det_ratio:e}"),
            }
        }
    }

    #[test]
    fn adaptive_damping_is_zero_away_from_singularity() {
        let d = Damping::Adaptive {
            lambda_max_m: 0.1,
            sigma_threshold_m: 0.01,
        };
        assert_eq!(d.lambda(0.02), 0.0);
        assert_eq!(d.lambda(0.0), 0.1);
        assert!(d.lambda(0.005) > 0.0 && d.lambda(0.005) < 0.1);
    }

    #[test]
    fn normal_equations_refuse_a_singular_system() {
        // Two parallel prismatic columns: J_c has rank 1, J_c J_cᵀ is singular.
        let mut j = Matrix6xX::zeros(2);
        j[(3, 0)] = 1.0;
        j[(3, 1)] = 1.0;
        let mut delta = [7.0, 7.0];
        assert!(!normal_equations_step(
            &j,
            &Vector3::new(1.0, 0.0, 0.0),
            0.0,
            &mut delta
        ));
        assert_eq!(delta, [7.0, 7.0]);
    }

    #[test]
    fn normal_equations_refuse_an_ill_conditioned_system_that_cholesky_accepts() {
        // cond(J_c) = 1e5, so cond(J_c J_cᵀ) = 1e10: factorisable, not trusted.
        let mut j = Matrix6xX::zeros(3);
        j[(3, 0)] = 1.0;
        j[(4, 1)] = 1.0;
        j[(5, 2)] = 1e-5;
        let mut a = Matrix3::zeros();
        for column in j.column_iter() {
            let c = column.fixed_rows::<3>(3);
            a += c * c.transpose();
        }
        assert!(a.cholesky().is_some());
        let mut delta = [0.0; 3];
        assert!(!normal_equations_step(&j, &Vector3::x(), 0.0, &mut delta));
        j[(5, 2)] = 1e-2;
        assert!(normal_equations_step(&j, &Vector3::x(), 0.0, &mut delta));
        assert_eq!(delta, [1.0, 0.0, 0.0]);
    }
}

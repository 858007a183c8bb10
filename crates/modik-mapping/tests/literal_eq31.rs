//! The paper's literal eq 31 system moves nothing.
//!
//! The paper linearises the Lagrange conditions (30) of the constrained
//! problem (28) in the unknowns `x = (d2, d3, d4, λ1, λ2, λ3, λ4)` and solves
//! `J x = 0` with the square 7 × 7 Jacobian J of eq 31 "by its null space";
//! Theorem 4 notes that `x = 0` always solves it. That is all it does: at a
//! generic pose J has full rank, its null space is {0}, and the only solution
//! is `x = 0` — no joint moves (SPEC §6). The tests below check this for the
//! matrix as printed (decoded from the extraction; the extraction drops minus
//! signs, so both the signs of the derivatives of eq 30 and the all-plus
//! reading are tried), and show that even the Jacobian of eq 30 re-derived
//! in the stated unknowns, which is singular, has a null space with no joint
//! component. modik therefore implements the sound reading: the minimum-norm
//! solution of the linearised task constraints `J_c δ = Δ` plus a null-space
//! term ([`modik_mapping::solve_linearised`]).

#![allow(clippy::unwrap_used)]

use modik_mapping::nalgebra::{DMatrix, DVector};
use modik_mapping::{
    PAPER_ARM_LINK_LENGTHS_M, RankCutoff, StepSettings, null_space, solve_linearised,
};
use modik_testkit::tol;
use proptest::prelude::*;

/// A pose and multipliers at which eq 31 is evaluated.
#[derive(Debug, Clone, Copy)]
struct Point {
    d2: f64,
    d3: f64,
    d5: f64,
    lambda1: f64,
    lambda2: f64,
}

fn point() -> impl Strategy<Value = Point> {
    use std::f64::consts::PI;
    (-PI..PI, -PI..PI, -PI..PI, -2.0..2.0f64, -2.0..2.0f64).prop_map(
        |(d2, d3, d5, lambda1, lambda2)| Point {
            d2,
            d3,
            d5,
            lambda1,
            lambda2,
        },
    )
}

/// Which matrix to build.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Reading {
    /// Eq. (31) as printed, with the signs of the derivatives of eq 30.
    PrintedWithSigns,
    /// Eq. (31) as printed, every entry positive (as extracted).
    PrintedAllPlus,
    /// The Jacobian of eq 30 re-derived in `(d2, d3, d4, λ1, λ2, λ3, λ4)`:
    /// eq 31 has `l5 sin d5`, `l5 cos d5` in the λ1 column of rows 4–5, where
    /// the derivative is 0.
    Rederived,
}

/// Eq. (31) at `p`. Rows f1..f7 of eq 30, columns `(d2, d3, d4, λ1, λ2, λ3, λ4)`.
/// Paper: Eqs. (30)–(31).
fn eq31(p: Point, reading: Reading) -> DMatrix<f64> {
    let [_, l2, l3, _, l5, _] = PAPER_ARM_LINK_LENGTHS_M;
    let (s2, c2) = p.d2.sin_cos();
    let (s3, c3) = p.d3.sin_cos();
    let (s5, c5) = p.d5.sin_cos();
    let minus = if reading == Reading::PrintedAllPlus {
        1.0
    } else {
        -1.0
    };
    let d5_column = if reading == Reading::Rederived {
        0.0
    } else {
        1.0
    };
    #[rustfmt::skip]
    let rows = [
        [l2 * (p.lambda1 * c2 + p.lambda2 * s2), 0.0, 0.0, l2 * s2, minus * l2 * c2, 0.0, minus],
        [0.0, l3 * (p.lambda1 * c3 + p.lambda2 * s3), 0.0, l3 * s3, minus * l3 * c3, 0.0, minus],
        [0.0, 0.0, 0.0, 0.0, 0.0, minus, 0.0],
        [l2 * s2, l3 * s3, 0.0, d5_column * l5 * s5, 0.0, 0.0, 0.0],
        [minus * l2 * c2, minus * l3 * c3, 0.0, d5_column * minus * l5 * c5, 0.0, 0.0, 0.0],
        [0.0, 0.0, minus, 0.0, 0.0, 0.0, 0.0],
        [minus, minus, 0.0, 0.0, 0.0, 0.0, 0.0],
    ];
    DMatrix::from_fn(7, 7, |i, j| rows[i][j])
}

/// Whether `p` is away from the measure-zero sets where the matrices lose
/// more rank: the printed matrix's 5 × 5 core needs `l2 cos d2 ≠ l3 cos d3`
/// and a nonsingular 3 × 3 position block, the re-derived one
/// `sin(d3 − d2) ≠ 0`.
fn generic(p: Point) -> bool {
    let [_, l2, l3, _, l5, _] = PAPER_ARM_LINK_LENGTHS_M;
    let core = (l2 * p.d2.cos() - l3 * p.d3.cos()).abs();
    let block = DMatrix::from_row_slice(
        3,
        3,
        &[
            l2 * p.d2.sin(),
            l3 * p.d3.sin(),
            l5 * p.d5.sin(),
            l2 * p.d2.cos(),
            l3 * p.d3.cos(),
            l5 * p.d5.cos(),
            1.0,
            1.0,
            0.0,
        ],
    )
    .determinant()
    .abs();
    core > 1e-3 && block > 1e-3 && (p.d3 - p.d2).sin().abs() > 1e-3
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn literal_eq31_has_a_trivial_null_space_at_generic_poses(p in point()) {
        prop_assume!(generic(p));
        for reading in [Reading::PrintedWithSigns, Reading::PrintedAllPlus] {
            let j = eq31(p, reading);
            let ns = null_space(&j, RankCutoff::MachinePrecision).unwrap();
            prop_assert_eq!(ns.rank, 7, "{:?}: σ = {:?}", reading, ns.singular_values);
            prop_assert_eq!(ns.basis.ncols(), 0);
            // "Solving J x = 0 by its null space" gives x = 0: nothing moves.
            let x = solve_linearised(&j, &DVector::zeros(7), None, &StepSettings::minimum_norm()).unwrap();
            prop_assert_eq!(x.delta, DVector::zeros(7));
        }
    }

    #[test]
    fn rederived_eq31_null_space_moves_no_joint(p in point()) {
        prop_assume!(generic(p));
        let j = eq31(p, Reading::Rederived);
        // Rows f4, f5, f7 involve only d2 and d3: three rows in two columns.
        let ns = null_space(&j, RankCutoff::MachinePrecision).unwrap();
        prop_assert_eq!(ns.rank, 6);
        let joints = ns.basis.rows(0, 3).abs().max();
        prop_assert!(joints <= tol::SVD_IDENTITY, "joint part of the null vector {joints:e}");
    }
}

//! Laws of the mapping, one per proptest.

#![allow(clippy::unwrap_used)]

use std::f64::consts::PI;

use modik_geometry::{Pose, Twist, adjoint, exp, translation};
use modik_mapping::nalgebra::{DMatrix, DVector, Matrix6xX, Point3, Vector3};
use modik_mapping::{
    Chain, LinearStep, MappingSettings, NewtonSettings, PAPER_ARM_LINK_LENGTHS_M, RankCutoff,
    SecondaryObjective, StepSettings, StepSolver, Target, Task, TrackingMode, chain_from_toml,
    null_space, paper_arm, solve, solve_linearised, track,
};
use modik_testkit::tol;
use proptest::prelude::*;

fn config() -> ProptestConfig {
    ProptestConfig::with_cases(128)
}

/// Joint values of the SPEC §6 arm, each in `[-π, π]`.
fn arm_joints() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-PI..PI, 6)
}

/// A wide matrix (3 or 5 rows; 6, 7 or 30 columns) with entries in `[-1, 1]`.
fn wide_matrix() -> impl Strategy<Value = DMatrix<f64>> {
    (
        prop::sample::select(vec![3usize, 5]),
        prop::sample::select(vec![6usize, 7, 30]),
    )
        .prop_flat_map(|(m, n)| {
            prop::collection::vec(-1.0..1.0f64, m * n).prop_map(move |v| DMatrix::from_vec(m, n, v))
        })
}

/// A vector with entries in `[-1, 1]`.
fn vector(len: usize) -> impl Strategy<Value = DVector<f64>> {
    prop::collection::vec(-1.0..1.0f64, len).prop_map(DVector::from_vec)
}

/// A wide matrix with a right-hand side and a secondary objective of
/// matching sizes.
fn system() -> impl Strategy<Value = (DMatrix<f64>, DVector<f64>, DVector<f64>)> {
    wide_matrix().prop_flat_map(|a| {
        let (m, n) = a.shape();
        (Just(a), vector(m), vector(n))
    })
}

fn condition(step: &LinearStep) -> f64 {
    step.condition_number()
}

/// The arm as a product of exponentials `T(q) = Π exp(ξ_i q_i) · M`, built
/// from SPEC §6's formula by hand: at q = 0 every frame is unrotated, joint
/// i's axis `ω_i` passes through `r_i`, and `ξ_i = (ω_i, −ω_i × r_i)`
/// (MLS94, §3.2).
struct ProductOfExponentials {
    twists: Vec<Twist>,
    home: Pose,
}

impl ProductOfExponentials {
    fn paper_arm() -> Self {
        let [l1, l2, l3, l4, l5, l6] = PAPER_ARM_LINK_LENGTHS_M;
        let (y, z) = (Vector3::y(), Vector3::z());
        let axes_and_points = [
            (y, Vector3::zeros()),
            (z, Vector3::new(0.0, 0.0, l1)),
            (z, Vector3::new(l2, 0.0, l1)),
            (y, Vector3::new(l2 + l3, 0.0, l1)),
            (z, Vector3::new(l2 + l3 + l4, 0.0, l1)),
            (y, Vector3::new(l2 + l3 + l4 + l5, 0.0, l1)),
        ];
        Self {
            twists: axes_and_points
                .iter()
                .map(|(w, r)| Twist::new(*w, -w.cross(r)))
                .collect(),
            home: translation(Vector3::new(l2 + l3 + l4 + l5 + l6, 0.0, l1)),
        }
    }

    fn scaled(xi: &Twist, q: f64) -> Twist {
        Twist::new(xi.angular * q, xi.linear * q)
    }

    fn forward_kinematics(&self, q: &[f64]) -> Pose {
        let mut t = Pose::identity();
        for (xi, &v) in self.twists.iter().zip(q) {
            t *= exp(&Self::scaled(xi, v));
        }
        t * self.home
    }

    /// The geometric Jacobian: the space Jacobian `Ad_{Π_{j<i} exp(ξ_j q_j)} ξ_i`
    /// with its linear part moved to the tool origin, `v + ω × p`.
    fn jacobian(&self, q: &[f64]) -> Matrix6xX<f64> {
        let p = self.forward_kinematics(q).translation.vector;
        let mut jacobian = Matrix6xX::zeros(q.len());
        let mut prefix = Pose::identity();
        for (i, (xi, &v)) in self.twists.iter().zip(q).enumerate() {
            let s = Twist::from_vector(&(adjoint(&prefix) * xi.to_vector()));
            let mut column = jacobian.column_mut(i);
            column.fixed_rows_mut::<3>(0).copy_from(&s.angular);
            column
                .fixed_rows_mut::<3>(3)
                .copy_from(&(s.linear + s.angular.cross(&p)));
            prefix *= exp(&Self::scaled(xi, v));
        }
        jacobian
    }
}

/// A straight, evenly spaced task of `n` targets from the arm's pose at `q`
/// along `direction_m` per step.
fn line_task(q: &[f64], direction_m: Vector3<f64>, n: usize) -> Task {
    let start = paper_arm().forward_kinematics(q).translation.vector;
    let points: Vec<Point3<f64>> = (0..n)
        .map(|k| Point3::from(start + direction_m * k as f64))
        .collect();
    Task::from_points(&points).unwrap()
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn forward_kinematics_matches_product_of_exponentials(q in arm_joints()) {
        let poe = ProductOfExponentials::paper_arm();
        let a = paper_arm().forward_kinematics(&q);
        let b = poe.forward_kinematics(&q);
        modik_testkit::assert_pose_eq(&a, &b, tol::COMPOSE);
    }

    #[test]
    fn jacobian_matches_product_of_exponentials(q in arm_joints()) {
        let poe = ProductOfExponentials::paper_arm();
        let difference = (paper_arm().jacobian(&q) - poe.jacobian(&q)).abs().max();
        prop_assert!(difference <= tol::COMPOSE, "difference {difference:e}");
    }

    #[test]
    fn null_space_basis_is_orthonormal(a in wide_matrix()) {
        let ns = null_space(&a, RankCutoff::MachinePrecision).unwrap();
        let n = ns.basis.ncols();
        prop_assert_eq!(n, a.ncols() - ns.rank);
        let gram = ns.basis.transpose() * &ns.basis - DMatrix::<f64>::identity(n, n);
        prop_assert!(gram.abs().max() <= tol::SVD_IDENTITY, "|NᵀN − I| = {:e}", gram.abs().max());
    }

    #[test]
    fn null_space_is_annihilated_by_jacobian(q in arm_joints()) {
        let jc = paper_arm().jacobian(&q).rows(3, 3).into_owned();
        let ns = null_space(&jc, RankCutoff::MachinePrecision).unwrap();
        prop_assert_eq!(ns.basis.ncols(), 6 - ns.rank);
        let image = (&jc * &ns.basis).abs().max();
        prop_assert!(image <= tol::SVD_IDENTITY * jc.norm(), "|J N| = {image:e}");
    }

    #[test]
    fn null_space_of_a_generic_matrix_is_annihilated((a, _, _) in system()) {
        let ns = null_space(&a, RankCutoff::MachinePrecision).unwrap();
        prop_assert_eq!(ns.rank, a.nrows());
        prop_assert!((&a * &ns.basis).abs().max() <= tol::SVD_IDENTITY);
    }

    #[test]
    fn min_norm_step_solves_consistent_constraints((a, rhs, _) in system()) {
        let step = solve_linearised(&a, &rhs, None, &StepSettings::minimum_norm()).unwrap();
        prop_assume!(condition(&step) <= 1e3);
        prop_assert!(
            step.constraint_residual <= tol::SVD_IDENTITY * rhs.norm(),
            "residual {:e}", step.constraint_residual
        );
    }

    #[test]
    fn min_norm_step_solves_rank_deficient_consistent_constraints(
        (a, rhs, _) in system(),
    ) {
        // Repeat the first row: rank m − 1 < m + 1 rows, consistent right-hand side.
        let mut tall = a.clone().insert_row(a.nrows(), 0.0);
        let first = a.row(0).into_owned();
        tall.row_mut(a.nrows()).copy_from(&first);
        let consistent = rhs.clone().push(rhs[0]);
        let step = solve_linearised(&tall, &consistent, None, &StepSettings::minimum_norm()).unwrap();
        prop_assert!(step.is_rank_deficient());
        prop_assume!(step.sigma_max() / step.singular_values[a.nrows() - 1] <= 1e3);
        prop_assert!(step.constraint_residual <= tol::SVD_IDENTITY * consistent.norm());
    }

    #[test]
    fn min_norm_step_is_orthogonal_to_null_space((a, rhs, _) in system()) {
        let step = solve_linearised(&a, &rhs, None, &StepSettings::minimum_norm()).unwrap();
        prop_assume!(condition(&step) <= 1e3);
        let ns = null_space(&a, RankCutoff::MachinePrecision).unwrap();
        let along = (ns.basis.transpose() * &step.delta).norm();
        prop_assert!(along <= tol::SVD_IDENTITY * step.delta.norm().max(1.0), "{along:e}");
    }

    #[test]
    fn null_space_term_keeps_the_residual((a, rhs, z) in system(), damped in any::<bool>()) {
        let settings = if damped { StepSettings::damped(0.3) } else { StepSettings::minimum_norm() };
        let plain = solve_linearised(&a, &rhs, None, &settings).unwrap();
        let with_z = solve_linearised(&a, &rhs, Some(&z), &settings).unwrap();
        prop_assume!(condition(&plain) <= 1e3);
        let drift = (&a * (&with_z.delta - &plain.delta)).norm();
        prop_assert!(drift <= tol::SVD_IDENTITY * z.norm(), "J(δ_z − δ) = {drift:e}");
        prop_assert!(
            (with_z.constraint_residual - plain.constraint_residual).abs()
                <= tol::SVD_IDENTITY * (rhs.norm() + z.norm())
        );
    }

    #[test]
    fn damped_step_equals_the_normal_equations_form(
        (a, rhs, _) in system(),
        lambda in 1e-4..1.0f64,
    ) {
        let step = solve_linearised(&a, &rhs, None, &StepSettings::damped(lambda)).unwrap();
        prop_assume!(condition(&step) <= 1e2);
        let m = a.nrows();
        let gram = &a * a.transpose() + DMatrix::<f64>::identity(m, m) * (lambda * lambda);
        let direct = a.transpose() * gram.cholesky().unwrap().solve(&rhs);
        prop_assert!((&step.delta - &direct).norm() <= tol::STEP_AGREEMENT * direct.norm().max(1e-300));
    }

    #[test]
    fn normal_equations_solver_takes_the_svd_step(
        q in arm_joints(),
        direction in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
        damped in any::<bool>(),
    ) {
        let arm = paper_arm();
        let jc = arm.jacobian(&q).rows(3, 3).into_owned();
        let probe = solve_linearised(&jc, &DVector::zeros(3), None, &StepSettings::minimum_norm()).unwrap();
        prop_assume!(condition(&probe) <= 1e2);
        let task = line_task(&q, Vector3::new(direction.0, direction.1, direction.2) * 1e-2, 3);
        let step = if damped { StepSettings::damped(1e-4) } else { StepSettings::minimum_norm() };
        let base = MappingSettings::reference().with_mode(TrackingMode::ClosedLoop).with_step(step);
        let svd = track(&arm, &task, &q, &base).unwrap();
        let fast = track(&arm, &task, &q, &base.clone().with_solver(StepSolver::NormalEquations)).unwrap();
        for k in 0..task.len() {
            let moved: f64 = svd.joints(k).iter().zip(&q).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            let gap: f64 = svd.joints(k).iter().zip(fast.joints(k)).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            prop_assert!(gap <= tol::STEP_AGREEMENT * moved.max(1e-300), "sample {k}: gap {gap:e}");
        }
    }

    #[test]
    fn newton_reaches_reachable_targets(
        goal in arm_joints(),
        offset in prop::collection::vec(-0.05..0.05f64, 6),
    ) {
        let arm = paper_arm();
        let start: Vec<f64> = goal.iter().zip(&offset).map(|(g, o)| g + o).collect();
        let probe = solve_linearised(
            &arm.jacobian(&goal).rows(3, 3).into_owned(),
            &DVector::zeros(3),
            None,
            &StepSettings::minimum_norm(),
        ).unwrap();
        prop_assume!(condition(&probe) <= 1e2);
        let target = Target::position(Point3::from(arm.forward_kinematics(&goal).translation.vector));
        let solution = solve(&arm, &target, &start, &MappingSettings::reference()).unwrap();
        prop_assert!(solution.position_error_m < NewtonSettings::reference().position_tol_m);
        let reached = arm.forward_kinematics(&solution.q).translation.vector;
        prop_assert!((reached - target.position_m.coords).norm() == solution.position_error_m);
    }

    #[test]
    fn joint_limit_avoidance_does_not_increase_the_limit_cost_at_first_order(
        q in prop::collection::vec(-1.0..1.0f64, 6),
        gain in 0.0..1.0f64,
    ) {
        let arm = limited_arm();
        let jc = arm.jacobian(&q).rows(3, 3).into_owned();
        let objective = SecondaryObjective::JointLimitAvoidance { gain };
        let z = objective.velocity(&arm, &q).unwrap();
        let rhs = DVector::zeros(3);
        let plain = solve_linearised(&jc, &rhs, None, &StepSettings::minimum_norm()).unwrap();
        let with_z = solve_linearised(&jc, &rhs, Some(&z), &StepSettings::minimum_norm()).unwrap();
        // z = −w ∇H, so ⟨∇H, N Nᵀ z⟩ = −|Nᵀ z|²/w ≤ 0.
        let change = -z.dot(&(&with_z.delta - &plain.delta));
        prop_assert!(change <= tol::SVD_IDENTITY * z.norm_squared(), "dH = {change:e}");
    }
}

/// The SPEC §6 arm with every joint limited to `[-2, 2.5]` rad.
fn limited_arm() -> Chain {
    let text = toml::to_string(&paper_arm()).unwrap().replace(
        "type = \"revolute\"",
        "type = \"revolute\"\nlimits_rad = [-2.0, 2.5]",
    );
    chain_from_toml(&text).unwrap()
}

//! Reference numbers of the peer benchmarks: the SPEC §6 arm tracking the
//! SPEC §6 task path with the reference methods as those benchmarks ran
//! them (dt = 0.001, 1048 samples, each warm-started from the previous one,
//! from `q_start`). The numbers are those SPEC §6 (docs/spec.md) quotes from
//! the benchmarks' runs; they are not computed by modik.
//!
//! This file is the one copy. The mapping crate's conformance test
//! (`tests/reference.rs`) declares it as `mod peer;`, and `cargo xtask
//! reproduce arm_convergence` includes it with `#[path]`, so the test kit
//! stays a dev-dependency. It holds constants only.

/// Min-norm Newton's joint values after sample 1 (reached in 2 steps), rad.
pub const NEWTON_Q_SAMPLE_1: [f64; 6] = [
    -0.15938084326773172,
    -0.835376179841858,
    1.404408120697522,
    0.4747951784968069,
    -0.3055860829860112,
    0.27946196586210587,
];

/// Min-norm Newton's joint values at sample 1047, rad.
pub const NEWTON_Q_SAMPLE_1047: [f64; 6] = [
    -0.3640723518874929,
    -1.1373032477248881,
    1.9083405793247858,
    0.8145544357249074,
    -0.20734778143662483,
    0.3697004273962242,
];

/// Mean error of one closed-loop damped step per sample (λ = 1e-4), m.
pub const CLOSED_LOOP_MEAN_M: f64 = 6.57e-6;

/// The same at dt = 1e-4 (10 472 samples), m: the closed loop is second
/// order in dt.
pub const CLOSED_LOOP_MEAN_FINE_M: f64 = 6.6e-8;

/// Mean error of one open-loop damped step per sample (λ = 1e-4), m.
pub const OPEN_LOOP_MEAN_M: f64 = 3.23e-3;

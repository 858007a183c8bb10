//! The paper's Fig. 4 under SPEC §2's reading, and the sample counts of SPEC §1.
#![allow(clippy::unwrap_used)]

use modik_path::{
    Circle, CurvedSinusoid, MapSettings, Path, PathMap, Reconstruction, Sampling, map_path,
};
use modik_testkit::tol;

/// Half-width of the acceptance band SPEC §2 gives for the Fig. 4 reading at
/// dt = 0.1 (0.169 ± 0.01 m).
const FIG4_BAND_DT_0_1_M: f64 = 0.01;
/// Half-width of the SPEC §2 band at dt = 0.001 (0.00157 ± 0.0001 m).
const FIG4_BAND_DT_0_001_M: f64 = 0.0001;

fn circle_map(dt: f64) -> PathMap {
    let path = Path::from_curve(&Circle::paper(), &Sampling::Step { dt }).unwrap();
    map_path(&path, &MapSettings::fig4()).unwrap()
}

#[test]
fn circle_sample_counts_match_arange() {
    for (dt, n) in [(0.1, 63), (0.001, 6284)] {
        let path = Path::from_curve(&Circle::paper(), &Sampling::Step { dt }).unwrap();
        assert_eq!(path.point_count(), n, "dt = {dt}");
        let last = *path.times().unwrap().last().unwrap();
        assert_eq!(
            last,
            (n - 1) as f64 * dt,
            "t_k = t0 + k·dt, not repeated addition"
        );
    }
}

#[test]
fn curved_sinusoid_sample_count_matches_arange() {
    let curve = CurvedSinusoid::paper();
    let path = Path::from_curve(&curve, &Sampling::Step { dt: 0.001 }).unwrap();
    assert_eq!(path.point_count(), 1048);
    let last = *path.times().unwrap().last().unwrap();
    assert!((last - 2.0941976).abs() < 5e-8, "last t = {last}");
    assert!(last < curve.t_range.t1);
}

#[test]
fn fig4_first_order_mean_error_at_dt_0_1() {
    let mean = circle_map(0.1)
        .replay(Reconstruction::FirstOrder)
        .error
        .mean_m;
    println!("dt = 0.1: first-order mean error {mean} m");
    assert!((mean - 0.169).abs() <= FIG4_BAND_DT_0_1_M, "mean = {mean}");
}

#[test]
fn fig4_first_order_mean_error_at_dt_0_001() {
    let mean = circle_map(0.001)
        .replay(Reconstruction::FirstOrder)
        .error
        .mean_m;
    println!("dt = 0.001: first-order mean error {mean} m");
    assert!(
        (mean - 0.00157).abs() <= FIG4_BAND_DT_0_001_M,
        "mean = {mean}"
    );
}

#[test]
fn fig4_exact_mean_error_is_round_off() {
    for dt in [0.1, 0.001] {
        let error = circle_map(dt).replay(Reconstruction::Exact).error;
        println!(
            "dt = {dt}: exact mean error {} m, max {} m",
            error.mean_m, error.max_m
        );
        assert!(
            error.mean_m <= tol::REPLAY,
            "dt = {dt}: mean = {}",
            error.mean_m
        );
    }
}

#[test]
fn fig4_centre_of_mass_stays_near_the_origin() {
    // d = radius and u = +z (counter-clockwise), so e_k is the inward unit
    // normal of chord k, turned dt/2 from p_k's radius: |g_k| = 2 sin(dt/4).
    let dt = 0.1;
    let map = circle_map(dt);
    assert!(map.normal().z > 0.0);
    let expected = 2.0 * (dt / 4.0).sin();
    for g in map.centres() {
        assert!((g.coords.norm() - expected).abs() <= tol::REPLAY, "g = {g}");
    }
}

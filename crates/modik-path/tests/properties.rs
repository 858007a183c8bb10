//! Laws of the path crate, one per proptest.
#![allow(clippy::unwrap_used)]

use std::io::Cursor;

use modik_path::nalgebra::{Point3, Rotation3, Unit, Vector3};
use modik_path::{
    ErrorStats, Interval, LogLogFit, MapSettings, Parametric, Path, PlanarSinusoid, PlaneNormal,
    Reconstruction, Samples, Sampling, map_path,
};
use modik_testkit::{tol, unit_vector, vector};
use proptest::prelude::*;

/// A smooth planar curve `c + a(t) b1 + b(t) b2` in the plane with unit
/// normal `normal`: an ellipse arc with two small harmonics, turning
/// counter-clockwise about `normal` when `ccw`.
#[derive(Debug, Clone, Copy)]
struct PlanarCurve {
    normal: Unit<Vector3<f64>>,
    centre: Vector3<f64>,
    radii: (f64, f64),
    harmonics: (f64, f64),
    phases: (f64, f64),
    ccw: bool,
    t_end: f64,
}

impl PlanarCurve {
    fn basis(&self) -> (Vector3<f64>, Vector3<f64>) {
        let n = self.normal.into_inner();
        let helper = if n.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let b1 = n.cross(&helper).normalize();
        (b1, n.cross(&b1))
    }

    fn point(&self, t: f64) -> Point3<f64> {
        let (b1, b2) = self.basis();
        let sense = if self.ccw { 1.0 } else { -1.0 };
        let a = self.radii.0 * t.cos() + self.harmonics.0 * (2.0 * t + self.phases.0).cos();
        let b = self.radii.1 * t.sin() + self.harmonics.1 * (3.0 * t + self.phases.1).sin();
        Point3::from(self.centre + a * b1 + sense * b * b2)
    }

    /// The largest curvature `|a′b″ − b′a″| / (a′² + b′²)^{3/2}` over a grid
    /// of 10,001 parameters spanning `[0, t_end]` (at most 6e-4 apart), 1/m.
    fn max_curvature(&self) -> f64 {
        let (r, h, phi) = (self.radii, self.harmonics, self.phases);
        (0..=10_000)
            .map(|i| {
                let t = self.t_end * f64::from(i) / 10_000.0;
                let da = -r.0 * t.sin() - 2.0 * h.0 * (2.0 * t + phi.0).sin();
                let dda = -r.0 * t.cos() - 4.0 * h.0 * (2.0 * t + phi.0).cos();
                let db = r.1 * t.cos() + 3.0 * h.1 * (3.0 * t + phi.1).cos();
                let ddb = -r.1 * t.sin() - 9.0 * h.1 * (3.0 * t + phi.1).sin();
                (da * ddb - db * dda).abs() / (da * da + db * db).powf(1.5)
            })
            .fold(0.0, f64::max)
    }

    fn path(&self, sampling: &Sampling) -> Path {
        let curve = Parametric::new(Interval::new(0.0, self.t_end), |t| self.point(t));
        Path::from_curve(&curve, sampling).unwrap()
    }
}

/// Smooth planar curves; `harmonic_scale = 0` gives pure ellipse arcs.
fn planar_curve(harmonic_scale: f64) -> impl Strategy<Value = PlanarCurve> {
    (
        unit_vector(),
        vector(1.0),
        (0.5..2.0f64, 0.5..2.0f64),
        (0.0..=1.0f64, 0.0..=1.0f64),
        (0.0..6.3f64, 0.0..6.3f64),
        any::<bool>(),
        1.0..6.0f64,
    )
        .prop_map(
            move |(normal, centre, radii, h, phases, ccw, t_end)| PlanarCurve {
                normal,
                centre,
                radii,
                harmonics: (harmonic_scale * h.0, harmonic_scale * h.1),
                phases,
                ccw,
                t_end,
            },
        )
}

fn fitted(com_distance_m: f64) -> MapSettings {
    MapSettings {
        com_distance_m,
        normal: PlaneNormal::Fitted { tolerance_m: 1e-9 },
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn exact_reconstruction_reproduces_smooth_planar_paths(
        curve in planar_curve(0.2),
        n in 20usize..200,
        d in 0.0..2.0f64,
    ) {
        let path = curve.path(&Sampling::Count { n });
        let map = map_path(&path, &fitted(d)).unwrap();
        let replay = map.replay(Reconstruction::Exact);
        prop_assert_eq!(replay.points.len(), n - 1);
        prop_assert!(replay.error.max_m <= tol::REPLAY, "max error {}", replay.error.max_m);
    }

    #[test]
    fn exact_reconstruction_reproduces_any_path_with_a_given_normal(
        normal in unit_vector(),
        scale in 0.1..2.0f64,
        frequency in 1.0..20.0f64,
        d in 0.0..2.0f64,
    ) {
        // A curved sinusoid (not planar) about an arbitrary axis.
        let to_world = Rotation3::rotation_between(&Vector3::z(), &normal)
            .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
        let curve = Parametric::new(Interval::new(1.0, 2.0), |t: f64| {
            Point3::from(to_world * (scale * Vector3::new(t.cos(), t.sin(), (frequency * t).sin())))
        });
        let path = Path::from_curve(&curve, &Sampling::Step { dt: 0.01 }).unwrap();
        let settings = MapSettings { com_distance_m: d, normal: PlaneNormal::Given(normal) };
        let replay = map_path(&path, &settings).unwrap().replay(Reconstruction::Exact);
        prop_assert!(replay.error.max_m <= tol::REPLAY, "max error {}", replay.error.max_m);
    }

    /// On curves where the largest step is small against the curvature
    /// (`dt κ ≤ 0.02`, the regime `tol::CONVERGENCE_ORDER` is derived for):
    /// the harmonics can nearly cancel the ellipse's speed (a near-cusp, κ in
    /// the thousands), where the first-order error is not yet linear at these
    /// steps.
    #[test]
    fn first_order_error_shrinks_linearly_with_dt(
        curve in planar_curve(0.2)
            .prop_filter("dt κ ≤ 0.02 at the largest step", |c| 0.004 * c.max_curvature() <= 0.02),
        d in 0.5..2.0f64,
    ) {
        let steps = [0.004, 0.002, 0.001];
        let means: Vec<f64> = steps
            .iter()
            .map(|&dt| {
                let map = map_path(&curve.path(&Sampling::Step { dt }), &fitted(d)).unwrap();
                map.replay(Reconstruction::FirstOrder).error.mean_m
            })
            .collect();
        let fit = LogLogFit::fit(&steps, &means).unwrap();
        prop_assert!((fit.slope - 1.0).abs() <= tol::CONVERGENCE_ORDER, "slope {}", fit.slope);
    }

    #[test]
    fn effector_vectors_have_length_d_and_are_normal_to_segment_and_plane(
        curve in planar_curve(0.2),
        n in 20usize..200,
        d in 0.0..2.0f64,
    ) {
        let path = curve.path(&Sampling::Count { n });
        let map = map_path(&path, &fitted(d)).unwrap();
        let u = map.normal();
        for ((e, l), (g, p)) in map
            .effectors()
            .iter()
            .zip(map.segments())
            .zip(map.centres().iter().zip(path.points()))
        {
            prop_assert!((e.norm() - d).abs() <= tol::COMPOSE);
            prop_assert!(u.dot(e).abs() <= tol::COMPOSE);
            prop_assert!(e.dot(&l.normalize()).abs() <= tol::COMPOSE);
            prop_assert_eq!(*g, p + e);
        }
    }

    #[test]
    fn rotation_increment_turns_each_effector_into_the_next(
        curve in planar_curve(0.2),
        n in 20usize..200,
        d in 0.1..2.0f64,
    ) {
        let map = map_path(&curve.path(&Sampling::Count { n }), &fitted(d)).unwrap();
        let u = map.normal();
        for (w, theta) in map.effectors().windows(2).zip(map.rotations()) {
            let turned = Rotation3::from_axis_angle(&u, *theta) * w[0];
            prop_assert!((turned - w[1]).norm() <= tol::COMPOSE, "θ = {}", theta);
        }
    }

    #[test]
    fn fitted_normal_is_the_plane_normal_turned_counter_clockwise(
        curve in planar_curve(0.0),
        n in 20usize..200,
    ) {
        let map = map_path(&curve.path(&Sampling::Count { n }), &fitted(1.0)).unwrap();
        let expected = if curve.ccw { curve.normal.into_inner() } else { -curve.normal.into_inner() };
        prop_assert!((map.normal().into_inner() - expected).norm() <= tol::PLANE_FIT);
        prop_assert!(map.rotations().iter().sum::<f64>() > 0.0);
    }

    #[test]
    fn step_sampling_is_half_open_arange(
        t0 in -10.0..10.0f64,
        length in 0.01..10.0f64,
        fraction in 1e-3..0.5f64,
    ) {
        let t1 = t0 + length;
        let dt = fraction * length;
        let times = Sampling::Step { dt }.times(Interval::new(t0, t1)).unwrap();
        for (k, &t) in times.iter().enumerate() {
            prop_assert_eq!(t, t0 + k as f64 * dt);
        }
        prop_assert!(*times.last().unwrap() < t1);
        let next = t0 + times.len() as f64 * dt;
        prop_assert!(next >= t1 - tol::COMPOSE * (1.0 + t1.abs()), "next sample {} < t1 {}", next, t1);
    }

    #[test]
    fn count_sampling_is_linspace(
        t0 in -10.0..10.0f64,
        length in 0.01..10.0f64,
        n in 2usize..500,
    ) {
        let t1 = t0 + length;
        let times = Sampling::Count { n }.times(Interval::new(t0, t1)).unwrap();
        prop_assert_eq!(times.len(), n);
        prop_assert_eq!(times[0], t0);
        prop_assert_eq!(times[n - 1], t1);
        let h = length / (n - 1) as f64;
        for w in times.windows(2) {
            prop_assert!(((w[1] - w[0]) - h).abs() <= tol::COMPOSE * (1.0 + t1.abs()));
        }
    }

    #[test]
    fn dedup_leaves_a_valid_path_without_consecutive_repeats(
        picks in prop::collection::vec(0usize..3, 2..60),
    ) {
        let corners = [Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.5)];
        let points: Vec<_> = picks.iter().map(|&i| corners[i]).collect();
        let times: Vec<f64> = (0..points.len()).map(|k| k as f64).collect();
        let dedup = Samples { points: points.clone(), times: Some(times) }.dedup_consecutive();
        for &r in &dedup.removed {
            prop_assert_eq!(points[r], points[r - 1]);
        }
        let kept = &dedup.samples.points;
        prop_assert_eq!(kept.len() + dedup.removed.len(), points.len());
        prop_assert!(kept.windows(2).all(|w| w[0] != w[1]));
        if kept.len() >= 2 {
            prop_assert!(Path::from_samples(dedup.samples).is_ok());
        }
    }

    #[test]
    fn csv_roundtrip_preserves_samples(curve in planar_curve(0.2), n in 2usize..50) {
        let path = curve.path(&Sampling::Count { n });
        let mut text = String::from("t,x,y,z\n");
        for (t, p) in path.times().unwrap().iter().zip(path.points()) {
            text.push_str(&format!("{t},{},{},{}\n", p.x, p.y, p.z));
        }
        prop_assert_eq!(Path::read_csv(Cursor::new(text)).unwrap(), path);
    }

    #[test]
    fn planar_sinusoid_passes_through_its_start(
        start in vector(2.0),
        length in 0.1..2.0f64,
    ) {
        let start = Point3::from(start);
        let curve = PlanarSinusoid::paper(start, Interval::new(start.x, start.x + length));
        let path = Path::from_curve(&curve, &Sampling::Count { n: 50 }).unwrap();
        prop_assert!((path.points()[0] - start).norm() <= tol::COMPOSE);
        prop_assert!(path.points().iter().all(|p| p.y == start.y));
    }

    #[test]
    fn error_stats_mean_rms_max_are_ordered(
        offsets in prop::collection::vec(vector(1.0), 1..50),
    ) {
        let reference: Vec<Point3<f64>> = (0..offsets.len()).map(|k| Point3::new(k as f64, 0.0, 0.0)).collect();
        let moved: Vec<Point3<f64>> = reference.iter().zip(&offsets).map(|(p, o)| p + o).collect();
        let stats = ErrorStats::between(&reference, &moved);
        let slack = 1.0 + tol::COMPOSE;
        prop_assert_eq!(stats.per_sample_m[0], 0.0);
        prop_assert!(stats.mean_m <= stats.rms_m * slack);
        prop_assert!(stats.rms_m <= stats.max_m * slack);
        prop_assert_eq!(stats.per_sample_m[stats.max_index], stats.max_m);
        prop_assert!((stats.one_norm_m - stats.mean_m * offsets.len() as f64).abs() <= tol::COMPOSE * stats.one_norm_m.max(1.0));
    }

    #[test]
    fn log_log_fit_recovers_power_laws(
        exponent in -3.0..3.0f64,
        factor in 1e-3..1e3f64,
        xs in prop::collection::vec(1e-4..1.0f64, 2..10),
    ) {
        let (lo, hi) = xs.iter().fold((f64::MAX, 0.0f64), |(lo, hi), &x| (lo.min(x), hi.max(x)));
        prop_assume!(hi >= 2.0 * lo);
        let ys: Vec<f64> = xs.iter().map(|x| factor * x.powf(exponent)).collect();
        let fit = LogLogFit::fit(&xs, &ys).unwrap();
        prop_assert!((fit.slope - exponent).abs() <= tol::LOG_LOG_FIT, "slope {}", fit.slope);
        prop_assert!((fit.intercept - factor.ln()).abs() <= tol::LOG_LOG_FIT, "intercept {}", fit.intercept);
    }
}

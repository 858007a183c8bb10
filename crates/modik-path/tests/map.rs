//! Behaviour of the curves, the sampling and the path map.
#![allow(clippy::unwrap_used)]

use std::f64::consts::{FRAC_PI_3, TAU};

use modik_path::nalgebra::{Point3, Vector3};
use modik_path::{
    Circle, Curve, CurvedSinusoid, Interval, MapSettings, Parametric, Path, PlanarSinusoid,
    PlaneNormal, Reconstruction, Sampling, map_path,
};
use modik_testkit::tol;

#[test]
fn count_sampling_includes_both_ends() {
    let times = Sampling::Count { n: 5 }
        .times(Interval::new(1.0, 2.0))
        .unwrap();
    assert_eq!(times, vec![1.0, 1.25, 1.5, 1.75, 2.0]);
}

#[test]
fn circle_is_the_unit_circle_counter_clockwise() {
    let circle = Circle::paper();
    assert_eq!(circle.domain(), Interval::new(0.0, TAU));
    assert_eq!(circle.point(0.0), Point3::new(1.0, 0.0, 0.0));
    let quarter = circle.point(TAU / 4.0);
    assert!((quarter - Point3::new(0.0, 1.0, 0.0)).norm() <= tol::COMPOSE);
}

#[test]
fn planar_sinusoid_passes_through_its_start_in_the_x_z_plane() {
    let start = Point3::new(0.3, -0.2, 0.07);
    let curve = PlanarSinusoid::paper(start, Interval::new(0.3, 1.2));
    assert!((curve.point(start.x) - start).norm() <= tol::COMPOSE);
    let p = curve.point(0.8);
    assert_eq!(p.y, start.y);
    let expected = curve.p_start_m() + 0.01 * (TAU * 0.8 / 0.5).sin();
    assert!((p.z - expected).abs() <= tol::COMPOSE);
    // A full wavelength later the height repeats.
    assert!((curve.point(start.x + 0.5).z - start.z).abs() <= tol::COMPOSE);
}

#[test]
fn curved_sinusoid_is_eq_53() {
    let curve = CurvedSinusoid::paper();
    let t = 1.3f64;
    let expected = Point3::new(t.cos(), t.sin(), (15.0 * t).sin());
    assert!((curve.point(t) - expected).norm() <= tol::COMPOSE);
    assert_eq!(curve.domain().t0, FRAC_PI_3);
}

#[test]
fn parametric_wraps_a_closure() {
    let curve = Parametric::new(Interval::new(0.0, 2.0), |t| Point3::new(t, t * t, 1.0));
    let path = Path::from_curve(&curve, &Sampling::Count { n: 3 }).unwrap();
    assert_eq!(path.points()[2], Point3::new(2.0, 4.0, 1.0));
    assert_eq!(path.times(), Some([0.0, 1.0, 2.0].as_slice()));
}

#[test]
fn map_rows_index_ranges() {
    let path = Path::from_curve(&Circle::paper(), &Sampling::Step { dt: 0.1 }).unwrap();
    let map = map_path(&path, &MapSettings::fig4()).unwrap();
    let n = path.point_count();
    assert_eq!(map.segments().len(), n - 1);
    assert_eq!(map.effectors().len(), n - 1);
    assert_eq!(map.centres().len(), n - 1);
    assert_eq!(map.translations().len(), n - 2);
    assert_eq!(map.rotations().len(), n - 2);
    assert_eq!(map.reconstructed_count(), n - 1);
    let rows = map.rows();
    assert_eq!(rows.len(), n - 1);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.index, k);
        assert_eq!(row.t, Some(path.times().unwrap()[k]));
        assert_eq!(row.p, path.points()[k]);
        assert_eq!(row.l, path.points()[k + 1] - path.points()[k]);
        assert_eq!(row.g, row.p + row.e);
        assert_eq!(row.dg.is_some(), k < n - 2);
        assert_eq!(row.theta_rad, map.rotations().get(k).copied());
    }
    // On a circle sampled uniformly every rotation increment is the step.
    for theta in map.rotations() {
        assert!((theta - 0.1).abs() <= tol::COMPOSE, "θ = {theta}");
    }
}

#[test]
fn clockwise_circle_fits_the_downward_normal_and_the_same_map() {
    let ccw = Path::from_curve(&Circle::paper(), &Sampling::Step { dt: 0.1 }).unwrap();
    let mirrored: Vec<_> = ccw
        .points()
        .iter()
        .map(|p| Point3::new(p.x, -p.y, p.z))
        .collect();
    let cw = Path::new(mirrored).unwrap();
    let map_ccw = map_path(&ccw, &MapSettings::fig4()).unwrap();
    let map_cw = map_path(&cw, &MapSettings::fig4()).unwrap();
    assert!((map_cw.normal().into_inner() + Vector3::z()).norm() <= tol::COMPOSE);
    for (a, b) in map_ccw.rotations().iter().zip(map_cw.rotations()) {
        assert!(
            (a - b).abs() <= tol::COMPOSE,
            "rotation sense is relative to u"
        );
    }
}

#[test]
fn given_normal_equal_to_the_fitted_one_gives_the_same_map() {
    let path = Path::from_curve(&Circle::paper(), &Sampling::Step { dt: 0.05 }).unwrap();
    let fitted = map_path(&path, &MapSettings::fig4()).unwrap();
    let given = MapSettings {
        normal: PlaneNormal::Given(fitted.normal()),
        ..MapSettings::fig4()
    };
    let given = map_path(&path, &given).unwrap();
    assert_eq!(given.effectors(), fitted.effectors());
    assert!(given.plane().is_none() && fitted.plane().is_some());
}

#[test]
fn zero_com_distance_maps_the_path_onto_itself() {
    let path = Path::from_curve(&Circle::paper(), &Sampling::Step { dt: 0.1 }).unwrap();
    let settings = MapSettings {
        com_distance_m: 0.0,
        ..MapSettings::fig4()
    };
    let map = map_path(&path, &settings).unwrap();
    assert_eq!(map.centres(), &path.points()[..path.point_count() - 1]);
    // θ is taken between unit directions, so it is defined at d = 0 too.
    assert!(
        map.rotations()
            .iter()
            .all(|t| (t - 0.1).abs() <= tol::COMPOSE)
    );
    let replay = map.replay(Reconstruction::FirstOrder);
    assert!(replay.error.max_m <= tol::REPLAY);
}

#[test]
fn deserialising_a_path_validates_it() {
    let path = Path::from_curve(&Circle::paper(), &Sampling::Count { n: 4 }).unwrap();
    let json = serde_json::to_string(&path).unwrap();
    assert_eq!(serde_json::from_str::<Path>(&json).unwrap(), path);
    let duplicate = r#"{"points":[[0,0,0],[0,0,0],[1,0,0]],"times":null}"#;
    let err = serde_json::from_str::<Path>(duplicate).unwrap_err();
    assert!(
        err.to_string().contains("points 0 and 1 are equal"),
        "{err}"
    );
}

#[test]
fn sinusoid_without_net_turning_gets_the_normal_with_positive_largest_component() {
    // Two whole wavelengths, point-symmetric about their centroid: the net
    // signed area vanishes, so the orientation falls back to +y whichever way
    // the path runs.
    let curve = PlanarSinusoid::paper(Point3::new(0.0, 0.3, 0.0), Interval::new(0.0, 1.0));
    let forward = Path::from_curve(&curve, &Sampling::Count { n: 101 }).unwrap();
    let backward = Path::new(forward.points().iter().rev().copied().collect()).unwrap();
    let settings = MapSettings {
        com_distance_m: 0.05,
        normal: PlaneNormal::Fitted { tolerance_m: 1e-9 },
    };
    for path in [forward, backward] {
        let map = map_path(&path, &settings).unwrap();
        assert!((map.normal().into_inner() - Vector3::y()).norm() <= tol::PLANE_FIT);
    }
}

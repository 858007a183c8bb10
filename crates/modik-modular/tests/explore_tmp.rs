#![allow(clippy::unwrap_used, missing_docs)]
use modik_modular::*;
use modik_path::*;
use modik_geometry::nalgebra::{Point3, Vector3, Unit};

#[test]
fn explore() {
    let cat = Catalog::simple_robot();
    let path = Path::from_curve(&CurvedSinusoid::paper(), &Sampling::Step { dt: 0.001 }).unwrap();
    let map = simple_ik(&path, &SimpleIkSettings::paper()).unwrap();
    println!("n={} ls={} flips={} degen={}", path.point_count(), map.least_squares_steps().len(), map.branch_flips().len(), map.degenerate_steps().len());
    let mut groups = vec![vec![]; 5];
    let t = std::time::Instant::now();
    for c in cat.configurations() {
        let robot = ModularRobot::new(&cat, &c).unwrap();
        let run = replay_simple(&robot, &map, &JointStart::Lower).unwrap();
        groups[c.len()].push((robot.label(LabelStyle::Compact), run.step_error.mean_m, run.step_error.max_m, run.error.mean_m));
    }
    println!("elapsed {:?}", t.elapsed());
    for k in 1..=4 {
        let m: f64 = groups[k].iter().map(|g| g.1).sum::<f64>() / groups[k].len() as f64;
        println!("group {k}: mean {m:.6}");
        for g in &groups[k] { println!("  {} step mean {:.3e} max {:.3e} replay {:.3e}", g.0, g.1, g.2, g.3); }
    }
    let robot = ModularRobot::new(&cat, &Configuration::parse(&cat, "(1234)").unwrap()).unwrap();
    let s = &map.steps()[0];
    let inc = [s.translation.x, s.translation.y, s.translation.z, s.theta_z, s.theta_x];
    for c in ["(1)", "(4)", "(12)", "(1234)", "(4123)"] {
        let r = ModularRobot::new(&cat, &Configuration::parse(&cat, c).unwrap()).unwrap();
        let ops = count_step_operations(&r, &path.points()[0], &path.points()[1], &vec![0.1; r.dof()], &SimpleIkSettings::paper());
        println!("{c} {:?}", ops);
    }
    let _ = (robot, inc);
    // three-stage
    let cat3 = Catalog::three_stage_robot();
    let r = ModularRobot::new(&cat3, &Configuration::parse(&cat3, "1-2-3").unwrap()).unwrap();
    let home = r.chain().forward_kinematics(&[0.0; 4]);
    println!("home {}", home.translation.vector);
    for (label, start) in [("literal", JointStart::Lower), ("repaired", JointStart::Values(vec![0.0, 0.0, 0.075, 0.0]))] {
        let q0 = start.resolve(&r).unwrap();
        let p1 = r.chain().forward_kinematics(&q0).translation.vector;
        for n in [10, 20, 40, 100] {
            let curve = PlanarSinusoid::paper(Point3::from(p1), Interval::new(p1.x, p1.x + 1.0));
            let path = Path::from_curve(&curve, &Sampling::Count { n }).unwrap();
            let m = map_path(&path, &MapSettings { com_distance_m: 0.0475, normal: PlaneNormal::Given(Unit::new_normalize(Vector3::y())) }).unwrap();
            let run = follow_planar(&r, &m, &PlanarSettings { start: start.clone() }).unwrap();
            println!("{label} n={n} one_norm {:.6e} mean {:.3e} max {:.3e} clamped {}", run.error.one_norm_m, run.error.mean_m, run.error.max_m, run.clamped_steps.len());
        }
    }
}

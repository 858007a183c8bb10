#![allow(missing_docs)]
use modik_modular::Catalog;
use modik_path::{CurvedSinusoid, Interval, Path, PlanarSinusoid, Sampling};
use modik_search::{SearchSettings, search};
use std::time::Instant;

fn main() {
    let catalog = Catalog::simple_robot();
    let path = Path::from_curve(&CurvedSinusoid::paper(), &Sampling::Step { dt: 0.001 }).unwrap();
    for dedup in [true, false] {
        let t = Instant::now();
        let settings = SearchSettings { deduplicate: dedup, ..SearchSettings::simple_robot() };
        let r = search(&catalog, &path, &settings).unwrap();
        println!("dedup {dedup}: {:?} evaluated {}", t.elapsed(), r.evaluated);
        if dedup {
            for e in r.results.iter().take(70) {
                let v = &e.evaluation;
                println!("{:3} {:8} cost {:.6e} act {:.3e} inr {:.3e} err {:.3e} mean {:.3e} max {:.3e} ops {:?} as {}", e.rank, v.label, v.cost, v.cost_terms.actuation, v.cost_terms.inertia, v.cost_terms.error, v.mean_error_m, v.max_error_m, v.operations_per_step, v.evaluated_as);
            }
        }
    }
    let catalog = Catalog::three_stage_robot();
    let start = nalgebra::Point3::new(0.31, 0.3, 1.95);
    let curve = PlanarSinusoid::paper(start, Interval::new(0.31, 1.31));
    let path = Path::from_curve(&curve, &Sampling::Count { n: 100 }).unwrap();
    let r = search(&catalog, &path, &SearchSettings::three_stage_robot()).unwrap();
    for e in &r.results {
        let v = &e.evaluation;
        println!("{:3} {:8} cost {:.4} act {:.4} inr {:.4} err {:.4} mean {:.3e} max {:.3e} lim {} as {}", e.rank, v.label, v.cost, v.cost_terms.actuation, v.cost_terms.inertia, v.cost_terms.error, v.mean_error_m, v.max_error_m, v.limit_steps, v.evaluated_as);
    }
}

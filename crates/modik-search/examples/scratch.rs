#![allow(missing_docs)]
use modik_modular::{Catalog, ModularRobot, JointStart, SimpleIkSettings, simple_ik, replay_simple};
use modik_path::{CurvedSinusoid, Path, Sampling};
use modik_search::{SearchSettings, search, CostTerms};
use std::time::Instant;

fn main() {
    let catalog = Catalog::simple_robot();
    let path = Path::from_curve(&CurvedSinusoid::paper(), &Sampling::Step { dt: 0.001 }).unwrap();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    pool.install(|| {
    for _ in 0..3 {
    let t = Instant::now();
    let map = simple_ik(&path, &SimpleIkSettings::paper()).unwrap();
    let t_map = t.elapsed();
    let t = Instant::now();
    let mut runs = vec![];
    for c in catalog.configurations() {
        let robot = ModularRobot::new(&catalog, &c).unwrap();
        runs.push((replay_simple(&robot, &map, &JointStart::Lower).unwrap(), robot));
    }
    let t_replay = t.elapsed();
    let t = Instant::now();
    for (run, robot) in &runs { std::hint::black_box(CostTerms::of_run(robot, run)); }
    let t_cost = t.elapsed();
    let t = Instant::now();
    let settings = SearchSettings { deduplicate: false, ..SearchSettings::simple_robot() };
    let r = search(&catalog, &path, &settings).unwrap();
    let t_search = t.elapsed();
    println!("map {t_map:?} replay64 {t_replay:?} cost64 {t_cost:?} search(no dedup) {t_search:?} {}", r.results.len());
    }
    });
}

//! Geometry benches (being written).
fn main() {}

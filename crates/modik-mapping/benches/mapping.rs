//! Mapping benches (being written).
fn main() {}

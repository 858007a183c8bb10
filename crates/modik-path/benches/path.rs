//! Path map benches (being written).
fn main() {}

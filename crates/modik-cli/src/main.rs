//! The `modik` command line (being written).

mod atomic;
mod progress;

fn main() {}

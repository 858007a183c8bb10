//! Configuration search of modik (being written).

mod stream;
mod topk;

pub use topk::{TopK, compare_keys};

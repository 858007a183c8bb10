//! Chains shared by the tests and the benches.

use modik_geometry::{ChainDescription, ChainElement};
use modik_mapping::Chain;

/// A redundant chain of `n` revolute joints alternating about z and y, each
/// followed by a link of `1/n` m along x (total length 1 m).
pub fn snake(n: usize) -> Chain {
    let elements = (0..n)
        .flat_map(|i| {
            let axis = if i % 2 == 0 {
                [0.0, 0.0, 1.0]
            } else {
                [0.0, 1.0, 0.0]
            };
            [
                ChainElement::Revolute {
                    name: format!("j{i}"),
                    axis,
                    limits_rad: None,
                },
                ChainElement::Fixed {
                    translation_m: [1.0 / n as f64, 0.0, 0.0],
                    rotation_vector_rad: [0.0; 3],
                },
            ]
        })
        .collect();
    Chain::try_from(ChainDescription { elements }).expect("the snake is a valid chain")
}

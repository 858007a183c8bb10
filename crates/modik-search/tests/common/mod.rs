//! What the search's tests share (each test binary, and the library's own
//! unit tests, use a part of it).

#![allow(dead_code, clippy::unwrap_used)]

use std::ops::RangeInclusive;

use modik_modular::{Catalog, CatalogDescription, ModuleDescription, SlotDescription};
use proptest::prelude::*;

/// The catalog of `modules` labelled `1`, `2`, … in order, with `slots`.
///
/// # Panics
/// If the modules or slots do not validate (the strategies build valid
/// ones).
pub fn numbered_catalog(modules: Vec<ModuleDescription>, slots: Vec<SlotDescription>) -> Catalog {
    let modules = modules
        .into_iter()
        .enumerate()
        .map(|(i, m)| ModuleDescription {
            label: (i + 1).to_string(),
            ..m
        })
        .collect();
    Catalog::from_description(CatalogDescription {
        name: "random".to_owned(),
        slots,
        modules,
    })
    .expect("the strategies build valid modules and slots")
}

/// A catalog of `modules` drawn from `module`, labelled in order, with a
/// slot of any pose per position (translation within ±0.3 m per axis,
/// rotation vector within ±0.8 rad).
pub fn random_catalog(
    module: impl Strategy<Value = ModuleDescription>,
    modules: RangeInclusive<usize>,
) -> impl Strategy<Value = Catalog> {
    let slot = (
        prop::array::uniform3(-0.3..0.3f64),
        prop::array::uniform3(-0.8..0.8f64),
    )
        .prop_map(|(translation_m, rotation_vector_rad)| SlotDescription {
            translation_m,
            rotation_vector_rad,
        });
    let positions = *modules.end();
    (
        prop::collection::vec(module, modules),
        prop::collection::vec(slot, positions),
    )
        .prop_map(|(modules, slots)| numbered_catalog(modules, slots))
}

/// The benchmark pool `catalogs/pool-10.toml`.
pub fn pool_10() -> Catalog {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../catalogs/pool-10.toml"
    ))
    .unwrap();
    Catalog::from_toml_str(&text).unwrap()
}

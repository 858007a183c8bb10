//! What the search's property tests share.

use modik_modular::{Catalog, CatalogDescription, ModuleDescription, SlotDescription};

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

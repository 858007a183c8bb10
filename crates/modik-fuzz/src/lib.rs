#![doc = include_str!("../README.md")]

mod finite;
mod input;
mod targets;

pub use finite::{NonFinite, first_non_finite, first_non_finite_in};
pub use input::{
    CatalogInput, ChainInput, ElementInput, KindInput, ModuleInput, Num, PointsInput, SlotInput,
    from_bytes, pair, vector,
};
pub use targets::{
    SearchInput, SubproblemInput, TrackInput, catalog_fields, chain, path_csv, search, subproblems,
    text_readers, track,
};

#![doc = include_str!("../README.md")]

mod finite;
mod input;
mod targets;

pub use finite::{NonFinite, first_non_finite, first_non_finite_in};
pub use input::{
    CatalogInput, ChainInput, ElementInput, ExportInput, ExportModuleInput, ExportSlotInput,
    KindInput, LabelInput, MergeInput, ModuleInput, NAMED_LABELS, Num, ODD_NUMBERS, PartMutation,
    PointsInput, SlotInput, UrdfInput, UrdfJointInput, UrdfJointType, UrdfNumber, from_bytes, pair,
    vector,
};
pub use targets::{
    EXPORT_ROUND_TRIP, SearchInput, SubproblemInput, TrackInput, catalog_fields, chain,
    export_roundtrip, merge, path_csv, search, subproblems, text_readers, track, urdf,
};

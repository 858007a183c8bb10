//! The fuzz targets under `cargo test`: bolero replays each target's
//! committed corpus (`tests/__fuzz__/<target>/corpus/`, the minimised
//! corpus of the cargo-fuzz runs) and then a fixed number of random inputs.
//! `BOLERO_RANDOM_ITERATIONS=N` (or `BOLERO_RANDOM_TEST_TIME_MS`) runs
//! longer; coverage-guided runs are `cargo fuzz run` (docs/fuzzing.md).
//!
//! The iteration counts keep each target to about a second in the dev
//! profile on one core.

use bolero::check;
use modik_fuzz::{CatalogInput, ChainInput, ExportInput, SearchInput, SubproblemInput, TrackInput};

#[test]
fn text_readers() {
    check!(name = "text_readers")
        .with_iterations(2_000)
        .for_each(modik_fuzz::text_readers);
}

#[test]
fn catalog_fields() {
    check!(name = "catalog_fields")
        .with_type::<CatalogInput>()
        .with_iterations(2_000)
        .for_each(modik_fuzz::catalog_fields);
}

#[test]
fn path_csv() {
    check!(name = "path_csv")
        .with_iterations(2_000)
        .for_each(modik_fuzz::path_csv);
}

#[test]
fn chain() {
    check!(name = "chain")
        .with_type::<ChainInput>()
        .with_iterations(2_000)
        .for_each(modik_fuzz::chain);
}

#[test]
fn subproblems() {
    check!(name = "subproblems")
        .with_type::<SubproblemInput>()
        .with_iterations(5_000)
        .for_each(modik_fuzz::subproblems);
}

#[test]
fn search() {
    check!(name = "search")
        .with_type::<SearchInput>()
        .with_iterations(300)
        .for_each(modik_fuzz::search);
}

#[test]
fn track() {
    check!(name = "track")
        .with_type::<TrackInput>()
        .with_iterations(500)
        .for_each(modik_fuzz::track);
}

#[test]
fn urdf() {
    check!(name = "urdf")
        .with_iterations(2_000)
        .for_each(modik_fuzz::urdf);
}

#[test]
fn export_roundtrip() {
    check!(name = "export_roundtrip")
        .with_type::<ExportInput>()
        .with_iterations(1_000)
        .for_each(modik_fuzz::export_roundtrip);
}

#[test]
fn merge() {
    check!(name = "merge")
        .with_iterations(300)
        .for_each(modik_fuzz::merge);
}

//! cargo-fuzz driver of `modik_fuzz::catalog_fields` (docs/fuzzing.md): the bytes
//! decoded into a `CatalogInput` as bolero decodes a corpus file.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Some(input) = modik_fuzz::from_bytes::<modik_fuzz::CatalogInput>(data) {
        modik_fuzz::catalog_fields(&input);
    }
});

//! cargo-fuzz driver of `modik_fuzz::export_roundtrip` (docs/fuzzing.md):
//! the bytes decoded into an `ExportInput` as bolero decodes a corpus file.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Some(input) = modik_fuzz::from_bytes::<modik_fuzz::ExportInput>(data) {
        modik_fuzz::export_roundtrip(&input);
    }
});

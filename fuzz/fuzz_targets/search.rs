//! cargo-fuzz driver of `modik_fuzz::search` (docs/fuzzing.md): the bytes
//! decoded into a `SearchInput` as bolero decodes a corpus file.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Some(input) = modik_fuzz::from_bytes::<modik_fuzz::SearchInput>(data) {
        modik_fuzz::search(&input);
    }
});

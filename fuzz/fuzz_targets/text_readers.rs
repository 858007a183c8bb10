//! cargo-fuzz driver of `modik_fuzz::text_readers` (docs/fuzzing.md).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| modik_fuzz::text_readers(data));

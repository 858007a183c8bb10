//! cargo-fuzz driver of `modik_fuzz::path_csv` (docs/fuzzing.md).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| modik_fuzz::path_csv(data));

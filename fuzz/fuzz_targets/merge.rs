//! cargo-fuzz driver of `modik_fuzz::merge` (docs/fuzzing.md): the bytes as
//! a part document, and decoded as honest parts and their mutations.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| modik_fuzz::merge(data));

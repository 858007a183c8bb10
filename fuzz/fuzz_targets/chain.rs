//! cargo-fuzz driver of `modik_fuzz::chain` (docs/fuzzing.md): the bytes
//! decoded into a `ChainInput` as bolero decodes a corpus file.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Some(input) = modik_fuzz::from_bytes::<modik_fuzz::ChainInput>(data) {
        modik_fuzz::chain(&input);
    }
});

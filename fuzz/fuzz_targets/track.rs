//! cargo-fuzz driver of `modik_fuzz::track` (docs/fuzzing.md): the bytes
//! decoded into a `TrackInput` as bolero decodes a corpus file.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Some(input) = modik_fuzz::from_bytes::<modik_fuzz::TrackInput>(data) {
        modik_fuzz::track(&input);
    }
});

//! cargo-fuzz driver of `modik_fuzz::urdf` (docs/fuzzing.md): the bytes as
//! URDF text, and decoded as a generated robot.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| modik_fuzz::urdf(data));

//! Fuzz target `plucker`: see the crate doc of `rayproof_fuzz` for what it asserts.
#![no_main]

libfuzzer_sys::fuzz_target!(
    init: rayproof_fuzz::init(),
    |data: &[u8]| rayproof_fuzz::run("plucker", data)
);

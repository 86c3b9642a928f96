//! Fuzz target `case_parser`: any bytes either parse or give an error, and
//! what parses writes back and re-parses to the same case, bit for bit.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| rayproof_fuzz::run_case_parser(data));

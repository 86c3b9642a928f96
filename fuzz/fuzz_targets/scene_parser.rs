//! Fuzz target `scene_parser`: any bytes, as a text scene, a JSON scene and
//! an OBJ file, parse or give an error, never panic or overflow the stack;
//! what parses survives the `--to-json` round trip and traces (see
//! `rayproof_fuzz::run_scene_parser`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| rayproof_fuzz::run_scene_parser(data));

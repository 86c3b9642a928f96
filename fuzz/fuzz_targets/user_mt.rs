//! Fuzz target `user_mt`: what a renderer author writes to fuzz their own
//! ray–triangle function against the exact answer (`rayproof::trial`).
//! The fuzzer's bytes pick one hard case (a ray through a vertex or an
//! edge: `Trial::from_bytes`), the function answers it, and any answer
//! that is not the exact verdict (a hit the closed triangle has that the
//! function misses, above all) fails with the case line that reproduces
//! it (`rayproof judge -` on it).
//!
//! The function is `examples/snapshot_mt/user_mt.rs`'s Möller–Trumbore,
//! exact on these classes; `RAYPROOF_USER_MT=regressed` fuzzes its
//! one-character regression (`u + v < 1`), which this target finds at
//! once:
//!
//! ```sh
//! cd fuzz && RAYPROOF_USER_MT=regressed cargo +nightly fuzz run -O user_mt -- -max_total_time=60
//! ```
#![no_main]

#[path = "../../examples/snapshot_mt/user_mt.rs"]
mod user_mt;

use rayproof::trial::{self, Trial};

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let f = if std::env::var_os("RAYPROOF_USER_MT").is_some_and(|v| v == "regressed") {
        user_mt::moller_trumbore_regressed
    } else {
        user_mt::moller_trumbore
    };
    let one = Trial::default()
        .classes(&["vertex", "edge"])
        .from_bytes("barycentric", data);
    let card = trial::triangle(&one, f).expect("a valid trial");
    if let Some(failure) = card.failures.first() {
        panic!(
            "{} on {} (exact: {}):\n{}",
            failure.verdict,
            failure.name,
            failure.exact_location.as_deref().unwrap_or("miss"),
            failure.line
        );
    }
});

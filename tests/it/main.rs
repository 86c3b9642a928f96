//! The integration tests, one binary (`cargo test --test it`; a module's
//! tests alone: `cargo test --test it corpus::`). One binary, not one per
//! file: each would link the whole crate and GMP again, which on 2 cores
//! was a third of `cargo test`'s build.
//!
//! * `bounds`: every input read with a bound, every file written whole;
//! * `campaign`: the campaign's report, merge and cross-check counts;
//! * `closest_hit`: the exact engine against brute force, on meshes;
//! * `corpus`: every curated case replayed, its verdicts snapshotted;
//! * `fast_exact`: the fast exact stages against the rug reference;
//! * `holes`: crack or graze through `judge`, by the cover rule;
//! * `js_numbers`: the JS package's number test data against Rust;
//! * `judge_terms`: claims in a renderer's own terms judge alike;
//! * `lecture`: the lecture's examples and the spec's;
//! * `map`: the robustness maps' counts;
//! * `oracles`: the independent exact oracles against each other;
//! * `readme`: the documentation's commands, run;
//! * `render`: the ray caster's images, snapshotted;
//! * `robustness`: the command line on bad input;
//! * `shard`: sharded runs add up to the unsharded one;
//! * `sphere_plane`: the sphere and plane tests end to end.

mod bounds;
mod campaign;
mod closest_hit;
mod corpus;
mod fast_exact;
mod holes;
mod js_numbers;
mod judge_terms;
mod lecture;
mod map;
mod oracles;
mod readme;
mod render;
mod robustness;
mod shard;
mod sphere_plane;

//! The differential harness: generators of hard cases ([`generate`]), exact
//! margins ([`crate::margin`]), the campaign ([`campaign`]) and its reports
//! ([`report`]), the export of generated cases ([`export`], what
//! `rayproof cases` and the bindings write), and `--shard auto`'s reading
//! of a batch engine's variables ([`shard`]).

#[cfg(feature = "rug")]
pub mod campaign;
pub mod export;
pub mod generate;
pub mod generate64;
#[cfg(feature = "rug")]
pub mod minimise;
#[cfg(feature = "rug")]
pub mod report;
pub mod shard;

//! The differential harness: generators of hard cases ([`generate`]), exact
//! margins ([`margin`]), the campaign ([`campaign`]) and its reports
//! ([`report`]), and the export of generated cases ([`export`], what
//! `rayproof cases` and the bindings write).

pub mod campaign;
pub mod export;
pub mod generate;
pub mod generate64;
pub mod margin;
pub mod minimise;
pub mod report;

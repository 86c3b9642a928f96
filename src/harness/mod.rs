//! The differential harness: generators of hard cases ([`generate`]), exact
//! margins ([`margin`]), the campaign ([`campaign`]) and its reports
//! ([`report`]).

pub mod campaign;
pub mod generate;
pub mod generate64;
pub mod margin;
pub mod minimise;
pub mod report;

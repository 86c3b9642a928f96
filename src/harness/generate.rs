//! Seeded, deterministic generators of the cases that break floats.
//!
//! Every class has a name, a one-line description, and a generator. A case
//! is addressed by `(seed, test, class, index)`: its random stream is
//! derived from those four alone, so any case can be rebuilt on its own,
//! shards are disjoint slices of indices, and thread count never changes a
//! result.
//!
//! Classes that *claim* an exact placement (`vertex`, `edge`, `corner`,
//! `parallel`, …) build it so that it holds exactly: coordinates on a small
//! integer or dyadic grid, where every difference and product the
//! construction needs is exact in f32, and the aim point is representable.
//! The claim travels with the case ([`crate::classes::Built::claim`]) and the campaign and
//! the tests verify it with the exact oracle, so a generator cannot quietly
//! drift away from what its name says.

use crate::Query;
use crate::classes::Rng;
use crate::query::Location;

/// The class names of a test, in order (none for an unknown test).
pub fn class_names(test: &str) -> Vec<&'static str> {
    crate::with_test_named!(
        test,
        |T| T::classes().iter().map(|c| c.name).collect(),
        Vec::new()
    )
}

/// A generated case of any test, wrapped as registry queries.
#[derive(Debug, Clone)]
pub struct Generated {
    /// The queries (several for mesh groups).
    pub queries: Vec<Query>,
    /// The polygon is simple (2D tests).
    pub simple: bool,
    /// The exact location the construction guarantees.
    pub claim: Option<Location>,
}

const MAX_DRAWS: usize = 64;

fn draw<T: crate::Variant>(class: &str, rng: &mut Rng) -> Option<Generated> {
    let c = T::classes().iter().find(|c| c.name == class)?;
    (0..MAX_DRAWS)
        .find_map(|_| (c.build)(rng))
        .map(|b| Generated {
            queries: b.inputs.into_iter().map(T::wrap).collect(),
            simple: b.simple,
            claim: b.claim,
        })
}

/// Builds case `index` of `class` for `test` from `seed`; `None` for an
/// unknown test or class (or, never in practice, a generator that rejects
/// every draw).
pub fn generate(test: &str, class: &str, seed: u64, index: u64) -> Option<Generated> {
    let mut rng = Rng::for_case(seed, test, class, index);
    crate::with_test_named!(test, |T| draw::<T>(class, &mut rng), None)
}

/// How many of the global indices `0..cases` shard `k` of `n` runs.
#[cfg(feature = "rug")]
pub(crate) fn shard_cases(cases: u64, (k, n): (u64, u64)) -> u64 {
    if cases > k {
        (cases - k).div_ceil(n)
    } else {
        0
    }
}

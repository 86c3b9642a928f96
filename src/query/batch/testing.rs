//! What the batch forms' tests share: every lane of each form against
//! the scalar robust form, bit for bit (`{:?}` of the verdicts: `-0.0`
//! and `0.0` differ), in f32 and f64 rounding, at 4 and 8 lanes, the
//! dispatched kernel against the portable one; and the coordinate
//! strategies that drive them (a small grid, near it, every f32, across
//! the f64 binades).

use super::Hits;
use crate::arith::Real;
use crate::query::RobustOf;
use proptest::prelude::*;
use std::fmt::Debug;

/// One batch form's answer on some queries: its name, its lanes as
/// dispatched, its lanes from the portable kernel (what a target without
/// AVX2 runs), and the scalar query of each lane.
pub(crate) struct Form<'a, P, Q, const N: usize> {
    pub name: &'static str,
    pub hits: Hits<P, N>,
    pub portable: Hits<P, N>,
    pub query: Box<dyn Fn(usize) -> Q + 'a>,
}

/// A test's batch forms, for [`check_forms`].
pub(crate) trait Batched {
    /// A scalar query.
    type Q: Copy + Debug;
    /// The scalar robust form's verdict.
    fn scalar<P: Real>(q: &Self::Q) -> RobustOf<P>;
    /// Every batch form on the queries `qs` (1 to `N`).
    fn forms<P: Real, const N: usize>(qs: &[Self::Q]) -> Vec<Form<'_, P, Self::Q, N>>;
}

/// Checks every form of `B` on `qs` (1 to `N`) in precision `P`: the
/// dispatched lanes equal the portable ones, each lane the scalar form's
/// verdict on its query, and padding lanes are misses. Returns the lanes
/// compared and the hits among them.
fn check_forms_in<B: Batched, P: Real, const N: usize>(qs: &[B::Q]) -> (usize, usize) {
    let (mut lanes, mut hits) = (0, 0);
    for f in B::forms::<P, N>(qs) {
        let name = f.name;
        assert_eq!(
            format!("{:?}", f.hits),
            format!("{:?}", f.portable),
            "{name}: portable lanes"
        );
        for k in 0..qs.len() {
            let q = (f.query)(k);
            assert_eq!(
                format!("{:?}", f.hits.get(k)),
                format!("{:?}", B::scalar::<P>(&q)),
                "{name} lane {k} of {N} ({}): {q:?}",
                P::NAME
            );
            lanes += 1;
            hits += usize::from(f.hits.hit[k]);
        }
        for k in qs.len()..N {
            assert!(!f.hits.hit[k], "{name}: padding lane {k} of {N} hit");
            assert_eq!(f.hits.get(k), RobustOf::default());
        }
    }
    (lanes, hits)
}

/// [`check_forms_in`] in both precisions, at 4 and 8 lanes (the queries
/// cut into batches of each size): the lanes compared and the hits.
pub(crate) fn check_forms<B: Batched>(qs: &[B::Q]) -> (usize, usize) {
    let mut totals = (0, 0);
    let mut add = |(l, h): (usize, usize)| {
        totals.0 += l;
        totals.1 += h;
    };
    for chunk in qs.chunks(4) {
        add(check_forms_in::<B, f32, 4>(chunk));
        add(check_forms_in::<B, f64, 4>(chunk));
    }
    for chunk in qs.chunks(8) {
        add(check_forms_in::<B, f32, 8>(chunk));
        add(check_forms_in::<B, f64, 8>(chunk));
    }
    totals
}

/// Checks that the hits among `lanes` are neither almost none nor almost
/// all (the classes exercise both answers), and that the f64 classes
/// hit; prints the counts under `what`.
pub(crate) fn assert_mixed(
    what: &str,
    (f32s, lanes, hits): (usize, usize, usize),
    (f64s, lanes64, hits64): (usize, usize, usize),
) {
    eprintln!(
        "{what} batch = scalar: {f32s} f32 queries, {lanes} lanes ({hits} hits); {f64s} f64 queries, {lanes64} lanes ({hits64} hits)"
    );
    assert!(
        hits > lanes / 10 && hits < lanes - lanes / 10,
        "{hits} of {lanes}"
    );
    assert!(hits64 > lanes64 / 10, "{hits64} of {lanes64}");
}

/// Coordinates on the grid `-m..=m` in halves: exact ties between
/// boundaries, rays along faces and through edges, vertices and corners,
/// zeros of both signs.
pub(crate) fn grid(m: i32) -> BoxedStrategy<f64> {
    prop_oneof![
        4 => (-m..=m).prop_map(f64::from),
        2 => (-2 * m..=2 * m).prop_map(|i| f64::from(i) / 2.0),
        1 => Just(-0.0),
    ]
    .boxed()
}

/// `x` moved `k` ulps (down where `k < 0`) by `next`/`prev`.
fn nudge<T: Copy>(x: T, k: i32, next: impl Fn(T) -> T, prev: impl Fn(T) -> T) -> T {
    (0..k.unsigned_abs()).fold(x, |y, _| if k > 0 { next(y) } else { prev(y) })
}

/// Grid values, some nudged by a few f32 or f64 ulps: boundaries a
/// rounding or two apart, where the filters' enclosures overlap.
pub(crate) fn near_grid(m: i32) -> BoxedStrategy<f64> {
    prop_oneof![
        2 => grid(m),
        1 => (grid(m), -3i32..=3).prop_map(|(x, k)| {
            f64::from(nudge(x as f32, k, f32::next_up, f32::next_down))
        }),
        1 => (grid(m), -3i32..=3).prop_map(|(x, k)| nudge(x, k, f64::next_up, f64::next_down)),
    ]
    .boxed()
}

/// Any finite f32 (every bit pattern), grid values, and values near 1.
pub(crate) fn any_f32(m: i32) -> BoxedStrategy<f64> {
    prop_oneof![
        3 => any::<u32>().prop_filter_map("finite", |b| {
            let x = f32::from_bits(b);
            x.is_finite().then_some(f64::from(x))
        }),
        1 => grid(m),
        1 => (-3i32..=3).prop_map(|k| f64::from(1.0f32 + k as f32 * f32::EPSILON)),
    ]
    .boxed()
}

/// f64 values across the binades: any finite bit pattern, a random
/// significand at any exponent, the extremes, and grid values.
pub(crate) fn any_f64(m: i32) -> BoxedStrategy<f64> {
    prop_oneof![
        2 => any::<u64>().prop_filter_map("finite", |b| {
            let x = f64::from_bits(b);
            x.is_finite().then_some(x)
        }),
        2 => (any::<u32>(), -1074i32..=1023, any::<bool>()).prop_map(|(m, e, neg)| {
            let x = (1.0 + f64::from(m) / 2f64.powi(32)) * 2f64.powi(e);
            let x = if x.is_finite() { x } else { f64::MAX };
            if neg { -x } else { x }
        }),
        1 => prop_oneof![
            Just(f64::MAX),
            Just(-f64::MAX),
            Just(f64::MIN_POSITIVE),
            Just(f64::from_bits(1)),
            Just(0.0),
        ],
        1 => grid(m),
    ]
    .boxed()
}

/// A point or vector of coordinates from `c`.
pub(crate) fn v3(c: BoxedStrategy<f64>) -> BoxedStrategy<[f64; 3]> {
    [c.clone(), c.clone(), c].boxed()
}

/// The interval `[tmin, tmax]`: mostly `[0, ∞)`, else between two values
/// of `c`, or from one to `∞`.
pub(crate) fn interval(c: BoxedStrategy<f64>) -> BoxedStrategy<(f64, f64)> {
    prop_oneof![
        3 => Just((0.0, f64::INFINITY)),
        1 => (c.clone(), c.clone()).prop_map(|(a, b)| (a.min(b), a.max(b))),
        1 => c.prop_map(|a| (a, f64::INFINITY)),
    ]
    .boxed()
}

/// The proptest configuration of the batch tests: `cases` cases.
pub(crate) fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        ..ProptestConfig::default()
    }
}

/// Every rotation of `qs`, checked with [`check_forms`] (the order of
/// the lanes matters no more than their content).
pub(crate) fn check_rotations<B: Batched>(qs: &[B::Q]) {
    for r in 0..qs.len() {
        let mut v = qs.to_vec();
        v.rotate_left(r);
        check_forms::<B>(&v);
    }
}

//! Every lane of every batch form against the scalar robust form, bit
//! for bit (`{:?}` of the verdicts: `-0.0` and `0.0` differ), in f32 and
//! f64 rounding: the generators' classes (f32 and f64), random inputs
//! over a small grid (exact ties, parallel axes, rays along faces), over
//! every f32 and across the f64 binades, and hand-made lanes (exact
//! zeros, NaN from `0 × ∞`, a subnormal `1/D`, overflow, padding).

use super::*;
use crate::arith::lanes::F64s;
use crate::harness::generate;
use crate::harness::generate64::generate64;
use crate::query::RobustOf;
use crate::query::batch::testing::{
    Batched, Form, any_f32, any_f64, assert_mixed, check_forms, check_rotations, config, grid,
    interval, near_grid, v3,
};
use crate::query::slab::robust_query;
use crate::{Query, Query64};
use proptest::prelude::*;

/// A query as the batch forms read it: ray, interval, box.
type Q = Coords;

/// The slab's batch forms: `each` on the queries as they are, `boxes` on
/// the first query's ray with every query's box, `packet` on every
/// query's ray with the first query's box.
struct Slab;

impl Batched for Slab {
    type Q = Q;
    fn scalar<P: Real>(q: &Q) -> RobustOf<P> {
        robust_query::<P>(q).expect("always decided")
    }
    fn forms<P: Real, const N: usize>(qs: &[Q]) -> Vec<Form<'_, P, Q, N>> {
        let rays = Rays::<N>::new(
            &qs.iter()
                .map(|q| (q.origin, q.dir, q.tmin, q.tmax))
                .collect::<Vec<_>>(),
        );
        let boxes = Boxes::<N>::new(&qs.iter().map(|q| (q.min, q.max)).collect::<Vec<_>>());
        let first = qs[0];
        let ray = BoxRay::new(first.origin, first.dir, first.tmin, first.tmax);
        vec![
            Form {
                name: "each",
                hits: each::<P, N>(&rays, &boxes),
                portable: kernel::<P, _, _, F64s<N>, N>(
                    &rays.against(&boxes.min, &boxes.max, boxes.len),
                ),
                query: Box::new(move |k| qs[k]),
            },
            Form {
                name: "boxes",
                hits: super::boxes::<P, N>(&ray, &boxes),
                portable: kernel::<P, _, _, F64s<N>, N>(
                    &ray.against(&boxes.min, &boxes.max, boxes.len),
                ),
                query: Box::new(move |k| Q {
                    min: qs[k].min,
                    max: qs[k].max,
                    ..first
                }),
            },
            Form {
                name: "packet",
                hits: packet::<P, N>(&rays, first.min, first.max),
                portable: kernel::<P, _, _, F64s<N>, N>(&rays.against(&first.min, &first.max, N)),
                query: Box::new(move |k| Q {
                    min: first.min,
                    max: first.max,
                    ..qs[k]
                }),
            },
        ]
    }
}

#[test]
fn every_lane_equals_the_scalar_form_on_every_generator_class() {
    let mut f32s = Vec::new();
    for class in generate::class_names("slab") {
        for index in 0..48 {
            for q in generate::generate("slab", class, 11, index)
                .expect("a slab class")
                .queries
            {
                let Query::Slab(i) = q else { unreachable!() };
                f32s.push(Coords::of(&i));
            }
        }
    }
    let (lanes, hits) = check_forms::<Slab>(&f32s);
    let mut f64s = Vec::new();
    for class in crate::harness::generate64::class_names("slab") {
        for index in 0..48 {
            for q in generate64("slab", class, 11, index).expect("a slab class") {
                let Query64::Slab(i) = q else { unreachable!() };
                f64s.push(Coords::of(&i));
            }
        }
    }
    let (lanes64, hits64) = check_forms::<Slab>(&f64s);
    assert_mixed(
        "slab",
        (f32s.len(), lanes, hits),
        (f64s.len(), lanes64, hits64),
    );
}

/// The lanes where the scalar filter would be stuck or the arithmetic
/// misbehaves, side by side with ordinary ones.
#[test]
fn hard_lanes_equal_the_scalar_form() {
    let unit = ([0.0; 3], [1.0; 3]);
    let q = |o: [f64; 3], d: [f64; 3], (min, max): ([f64; 3], [f64; 3])| Q {
        origin: o,
        dir: d,
        min,
        max,
        tmin: 0.0,
        tmax: f64::INFINITY,
    };
    let big = 2f64.powi(1023) * 1.5;
    let qs = [
        // Along the y = 0 face with D = +0 and −0 (0 × ∞ = NaN in 1/D
        // arithmetic), and through the corner (1, 1, 1).
        q([0.5, 0.0, -1.0], [0.0, 0.0, 1.0], unit),
        q([0.5, 0.0, -1.0], [0.0, -0.0, 1.0], unit),
        q([2.0, 2.0, 2.0], [-1.0, -1.0, -1.0], unit),
        // Parallel and outside; parallel everywhere (D = 0) inside.
        q([0.5, 1.5, -1.0], [1.0, 0.0, 0.0], unit),
        q([0.5, 0.5, 0.5], [0.0, 0.0, 0.0], unit),
        // Origin on the far face, leaving (exit = tmin = 0); inside.
        q([1.0, 0.5, 0.5], [1.0, 0.0, 0.0], unit),
        q([0.5, 0.5, 0.5], [1.0, 2.0, 3.0], unit),
        // f64 only: a subnormal 1/D (|D| > 2^1022) and ends that overflow.
        q(
            [0.0; 3],
            [big, 1.0, 1.0],
            ([1e308, -1.0, -1.0], [1.5e308, 2.0, 2.0]),
        ),
        q(
            [-f64::MAX, 0.5, 0.5],
            [1e-300, 0.0, 0.0],
            ([f64::MAX / 2.0, 0.0, 0.0], [f64::MAX, 1.0, 1.0]),
        ),
        // A flat box, a zero-length interval at the entry.
        q(
            [0.0, 0.5, 0.5],
            [1.0, 0.0, 0.0],
            ([1.0, 0.0, 0.0], [1.0, 1.0, 1.0]),
        ),
        Q {
            tmin: 1.0,
            tmax: 1.0,
            ..q([0.0, 0.5, 0.5], [1.0, 0.0, 0.0], unit)
        },
    ];
    check_rotations::<Slab>(&qs);
}

fn query(c: BoxedStrategy<f64>) -> BoxedStrategy<Q> {
    (
        v3(c.clone()),
        v3(c.clone()),
        v3(c.clone()),
        v3(c.clone()),
        interval(c),
    )
        .prop_map(|(o, d, a, b, (tmin, tmax))| Q {
            origin: o,
            dir: d,
            min: std::array::from_fn(|i| a[i].min(b[i])),
            max: std::array::from_fn(|i| a[i].max(b[i])),
            tmin,
            tmax,
        })
        .boxed()
}

/// One batch of 1 to 8 queries that share the first one's coordinates
/// often (the boxes and packet forms reuse its ray and box anyway).
fn batch(c: BoxedStrategy<f64>) -> BoxedStrategy<Vec<Q>> {
    prop::collection::vec(query(c), 1..=8).boxed()
}

proptest! {
    #![proptest_config(config(1000))]

    #[test]
    fn grid_lanes_equal_the_scalar_form(qs in batch(grid(4))) {
        check_forms::<Slab>(&qs);
    }

    #[test]
    fn near_grid_lanes_equal_the_scalar_form(qs in batch(near_grid(4))) {
        check_forms::<Slab>(&qs);
    }

    #[test]
    fn f32_lanes_equal_the_scalar_form(qs in batch(any_f32(4))) {
        check_forms::<Slab>(&qs);
    }

    #[test]
    fn f64_lanes_equal_the_scalar_form(qs in batch(any_f64(4))) {
        check_forms::<Slab>(&qs);
    }
}

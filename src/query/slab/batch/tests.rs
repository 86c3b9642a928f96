//! Every lane of every batch form against the scalar robust form, bit
//! for bit (`{:?}` of the verdicts: `-0.0` and `0.0` differ), in f32 and
//! f64 rounding: the generators' classes (f32 and f64), random inputs
//! over a small grid (exact ties, parallel axes, rays along faces), over
//! every f32 and across the f64 binades, and hand-made lanes (exact
//! zeros, NaN from `0 × ∞`, a subnormal `1/D`, overflow, padding).

use super::*;
use crate::harness::generate;
use crate::harness::generate64::generate64;
use crate::query::slab::robust_query;
use crate::{Query, Query64};
use proptest::prelude::*;

/// A query as the batch forms read it: ray, interval, box.
type Q = Coords;

fn scalar<P: Real>(q: &Q) -> String {
    format!("{:?}", robust_query::<P>(q).expect("always decided"))
}

/// Checks lane `k` of `hits` against the scalar form on `q`.
fn check_lane<P: Real, const N: usize>(hits: &Hits<P, N>, k: usize, q: &Q, form: &str) {
    assert_eq!(
        format!("{:?}", hits.get(k)),
        scalar::<P>(q),
        "{form} lane {k} of {N} ({}): {q:?}",
        P::NAME
    );
}

fn rays_of<const N: usize>(qs: &[Q]) -> Rays<N> {
    Rays::new(
        &qs.iter()
            .map(|q| (q.origin, q.dir, q.tmin, q.tmax))
            .collect::<Vec<_>>(),
    )
}

fn boxes_of<const N: usize>(qs: &[Q]) -> Boxes<N> {
    Boxes::new(&qs.iter().map(|q| (q.min, q.max)).collect::<Vec<_>>())
}

/// The three batch forms on the queries `qs` (1 to `N`), in one
/// precision: `each` on the queries as they are, `boxes` on the first
/// query's ray with every query's box, `packet` on every query's ray with
/// the first query's box; each lane against the scalar form, padding
/// lanes misses. Returns the lanes compared and the hits among them.
/// A form's name, its lanes, and the scalar query of each lane.
type Form<'a, P, const N: usize> = (&'static str, Hits<P, N>, Box<dyn Fn(usize) -> Q + 'a>);

fn check_forms_in<P: Real, const N: usize>(qs: &[Q]) -> (usize, usize) {
    let (rays, boxes) = (rays_of::<N>(qs), boxes_of::<N>(qs));
    let first = qs[0];
    let ray = BoxRay::new(first.origin, first.dir, first.tmin, first.tmax);
    let forms: [Form<'_, P, N>; 3] = [
        ("each", each::<P, N>(&rays, &boxes), Box::new(|k| qs[k])),
        (
            "boxes",
            super::boxes::<P, N>(&ray, &boxes),
            Box::new(|k| Q {
                min: qs[k].min,
                max: qs[k].max,
                ..first
            }),
        ),
        (
            "packet",
            packet::<P, N>(&rays, first.min, first.max),
            Box::new(|k| Q {
                min: first.min,
                max: first.max,
                ..qs[k]
            }),
        ),
    ];
    // The portable lanes (what a target without AVX2 runs) decide as the
    // dispatched kernel (AVX registers where the processor has AVX2).
    let portable: [Hits<P, N>; 3] = [
        kernel::<P, _, F64s<N>, N>(&Each(&rays, &boxes)),
        kernel::<P, _, F64s<N>, N>(&OneRay(&ray, &boxes)),
        kernel::<P, _, F64s<N>, N>(&OneBox(&rays, first.min, first.max)),
    ];
    for ((form, got, _), p) in forms.iter().zip(&portable) {
        assert_eq!(
            format!("{got:?}"),
            format!("{p:?}"),
            "{form}: portable lanes"
        );
    }
    let (mut lanes, mut hits) = (0, 0);
    for (form, got, query) in &forms {
        for k in 0..qs.len() {
            check_lane(got, k, &query(k), form);
            lanes += 1;
            hits += usize::from(got.hit[k]);
        }
        for k in qs.len()..N {
            assert!(!got.hit[k], "{form}: padding lane {k} of {N} hit");
            assert_eq!(got.get(k), RobustOf::default());
        }
    }
    (lanes, hits)
}

/// [`check_forms_in`] in both precisions, at 4 and 8 lanes (the
/// queries cut into batches of each size).
fn check_forms(qs: &[Q]) -> (usize, usize) {
    let mut totals = (0, 0);
    let mut add = |(l, h): (usize, usize)| {
        totals.0 += l;
        totals.1 += h;
    };
    for chunk in qs.chunks(4) {
        add(check_forms_in::<f32, 4>(chunk));
        add(check_forms_in::<f64, 4>(chunk));
    }
    for chunk in qs.chunks(8) {
        add(check_forms_in::<f32, 8>(chunk));
        add(check_forms_in::<f64, 8>(chunk));
    }
    totals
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
    let (lanes, hits) = check_forms(&f32s);
    let mut f64s = Vec::new();
    for class in crate::harness::generate64::class_names("slab") {
        for index in 0..48 {
            for q in generate64("slab", class, 11, index).expect("a slab class") {
                let Query64::Slab(i) = q else { unreachable!() };
                f64s.push(Coords::of(&i));
            }
        }
    }
    let (lanes64, hits64) = check_forms(&f64s);
    eprintln!(
        "slab batch = scalar: {} f32 queries, {lanes} lanes ({hits} hits); {} f64 queries, {lanes64} lanes ({hits64} hits)",
        f32s.len(),
        f64s.len()
    );
    assert!(
        hits > lanes / 10 && hits < lanes - lanes / 10,
        "{hits} of {lanes}"
    );
    assert!(hits64 > lanes64 / 10, "{hits64} of {lanes64}");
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
    // Every order of lanes matters no more than their content: each
    // rotation of the list, cut into batches.
    for r in 0..qs.len() {
        let mut v = qs.to_vec();
        v.rotate_left(r);
        check_forms(&v);
    }
}

/// Coordinates on a small grid: exact ties between slab ends of
/// different axes, rays along faces and through edges and corners,
/// zeros of both signs.
fn grid() -> BoxedStrategy<f64> {
    prop_oneof![
        4 => (-4i32..=4).prop_map(f64::from),
        2 => (-8i32..=8).prop_map(|i| f64::from(i) / 2.0),
        1 => Just(-0.0),
    ]
    .boxed()
}

/// Grid values, some nudged by a few f32 or f64 ulps: slab ends a
/// rounding or two apart, where the enclosures overlap.
fn near_grid() -> BoxedStrategy<f64> {
    prop_oneof![
        2 => grid(),
        1 => (grid(), -3i32..=3).prop_map(|(x, k)| {
            let x = x as f32;
            let y = (0..k.unsigned_abs()).fold(x, |y, _| if k > 0 { y.next_up() } else { y.next_down() });
            f64::from(y)
        }),
        1 => (grid(), -3i32..=3).prop_map(|(x, k)| {
            (0..k.unsigned_abs()).fold(x, |y, _| if k > 0 { y.next_up() } else { y.next_down() })
        }),
    ]
    .boxed()
}

/// Any finite f32 (every bit pattern), and values near 1.
fn any_f32() -> BoxedStrategy<f64> {
    prop_oneof![
        3 => any::<u32>().prop_filter_map("finite", |b| {
            let x = f32::from_bits(b);
            x.is_finite().then_some(f64::from(x))
        }),
        1 => grid(),
        1 => (-3i32..=3).prop_map(|k| f64::from(1.0f32 + k as f32 * f32::EPSILON)),
    ]
    .boxed()
}

/// f64 values across the binades: any finite bit pattern, a random
/// significand at any exponent, and the extremes.
fn any_f64() -> BoxedStrategy<f64> {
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
        1 => grid(),
    ]
    .boxed()
}

fn v3(c: BoxedStrategy<f64>) -> BoxedStrategy<[f64; 3]> {
    [c.clone(), c.clone(), c].boxed()
}

fn query(c: BoxedStrategy<f64>) -> BoxedStrategy<Q> {
    let interval = prop_oneof![
        3 => Just((0.0, f64::INFINITY)),
        1 => (c.clone(), c.clone()).prop_map(|(a, b)| (a.min(b), a.max(b))),
        1 => c.clone().prop_map(|a| (a, f64::INFINITY)),
    ];
    (v3(c.clone()), v3(c.clone()), v3(c.clone()), v3(c), interval)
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

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 1000,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn grid_lanes_equal_the_scalar_form(qs in batch(grid())) {
        check_forms(&qs);
    }

    #[test]
    fn near_grid_lanes_equal_the_scalar_form(qs in batch(near_grid())) {
        check_forms(&qs);
    }

    #[test]
    fn f32_lanes_equal_the_scalar_form(qs in batch(any_f32())) {
        check_forms(&qs);
    }

    #[test]
    fn f64_lanes_equal_the_scalar_form(qs in batch(any_f64())) {
        check_forms(&qs);
    }
}

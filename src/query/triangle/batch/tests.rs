//! Every lane of every batch form against the scalar robust form, bit
//! for bit (`{:?}` of the verdicts), in f32 and f64 rounding, two-sided
//! and culled: the generators' classes (f32 and f64; the mesh classes'
//! groups share a ray across triangles that share edges and vertices),
//! random inputs on a small grid (rays through vertices and edges,
//! parallel and degenerate triangles), near it, over every f32 and
//! across the f64 binades, and hand-made lanes.

use super::*;
use crate::harness::generate;
use crate::harness::generate64::generate64;
use crate::query::triangle::{query_of, robust};
use crate::{Query, Query64};
use proptest::prelude::*;

type Q = Coords;

fn scalar<P: Real>(q: &Q) -> String {
    format!("{:?}", robust::<P>(q).expect("always decided"))
}

fn check_lane<P: Real, const N: usize>(hits: &Hits<P, N>, k: usize, q: &Q, form: &str) {
    assert_eq!(
        format!("{:?}", hits.get(k)),
        scalar::<P>(q),
        "{form} lane {k} of {N} ({}): {q:?}",
        P::NAME
    );
}

/// The three forms on `qs` (1 to `N`, one face rule): `each` as they
/// are, `one_ray` with the first query's ray, `packet` with the first
/// query's triangle. Returns the lanes compared and the hits.
/// A form's name, its lanes, and the scalar query of each lane.
type Form<'a, P, const N: usize> = (&'static str, Hits<P, N>, Box<dyn Fn(usize) -> Q + 'a>);

fn check_forms_in<P: Real, const N: usize>(qs: &[Q]) -> (usize, usize) {
    let rays = Rays::<N>::of(qs);
    let tris = Triangles::<N>::from_fn(qs.len(), |k| qs[k].vertices);
    let first = qs[0];
    let ray = TriangleRay::of(&first);
    let forms: [Form<'_, P, N>; 3] = [
        ("each", each::<P, N>(&rays, &tris), Box::new(|k| qs[k])),
        (
            "one_ray",
            one_ray::<P, N>(&ray, &tris),
            Box::new(|k| Q {
                vertices: qs[k].vertices,
                ..first
            }),
        ),
        (
            "packet",
            packet::<P, N>(&rays, first.vertices),
            Box::new(|k| Q {
                vertices: first.vertices,
                cull: first.cull,
                ..qs[k]
            }),
        ),
    ];
    let portable: [Hits<P, N>; 3] = [
        kernel::<P, _, F64s<N>, N>(&Each(&rays, &tris)),
        kernel::<P, _, F64s<N>, N>(&OneRay(&ray, &tris)),
        kernel::<P, _, F64s<N>, N>(&OneTriangle(&rays, first.vertices)),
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

/// [`check_forms_in`] in both precisions, both face rules, at 4 and 8
/// lanes.
fn check_forms(qs: &[Q]) -> (usize, usize) {
    let mut totals = (0, 0);
    for cull in [Cull::None, Cull::Back] {
        let qs: Vec<Q> = qs.iter().map(|q| Q { cull, ..*q }).collect();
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
    }
    totals
}

#[test]
fn every_lane_equals_the_scalar_form_on_every_generator_class() {
    let mut f32s = Vec::new();
    for class in generate::class_names("barycentric") {
        for index in 0..32 {
            for q in generate::generate("barycentric", class, 13, index)
                .expect("a triangle class")
                .queries
            {
                let Query::Barycentric(i) = q else {
                    unreachable!()
                };
                f32s.push(query_of(&i, Cull::None));
            }
        }
    }
    let (lanes, hits) = check_forms(&f32s);
    let mut f64s = Vec::new();
    for class in crate::harness::generate64::class_names("barycentric") {
        for index in 0..32 {
            for q in generate64("barycentric", class, 13, index).expect("a triangle class") {
                let Query64::Barycentric(i) = q else {
                    unreachable!()
                };
                f64s.push(query_of(&i, Cull::None));
            }
        }
    }
    let (lanes64, hits64) = check_forms(&f64s);
    eprintln!(
        "triangle batch = scalar: {} f32 queries, {lanes} lanes ({hits} hits); {} f64 queries, {lanes64} lanes ({hits64} hits)",
        f32s.len(),
        f64s.len()
    );
    assert!(
        hits > lanes / 10 && hits < lanes - lanes / 10,
        "{hits} of {lanes}"
    );
    assert!(hits64 > lanes64 / 10, "{hits64} of {lanes64}");
}

#[test]
fn hard_lanes_equal_the_scalar_form() {
    let q = |o: [f64; 3], d: [f64; 3], v: [[f64; 3]; 3]| Q {
        origin: o,
        dir: d,
        vertices: v,
        tmin: 0.0,
        tmax: f64::INFINITY,
        cull: Cull::None,
    };
    let tri = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let big = f64::MAX / 4.0;
    let qs = [
        // Through a vertex, an edge, the interior; parallel; in the plane.
        q([0.0, 0.0, 1.0], [0.0, 0.0, -1.0], tri),
        q([0.5, 0.5, 1.0], [0.0, 0.0, -1.0], tri),
        q([0.25, 0.25, -1.0], [0.0, 0.0, 1.0], tri),
        q([0.25, 0.25, 1.0], [1.0, 0.0, 0.0], tri),
        q([-1.0, 0.25, 0.0], [1.0, 0.0, 0.0], tri),
        // A degenerate triangle (all on a line), one at the origin.
        q(
            [0.25, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]],
        ),
        q([0.0; 3], [0.0, 0.0, 1.0], [[0.0; 3]; 3]),
        // Origin on the plane, at t = 0.
        q([0.25, 0.25, 0.0], [0.0, 0.0, 1.0], tri),
        // f64 only: overflowing edge functions (NaN and ∞ in the filter),
        // and a hit below the least f64.
        q(
            [0.0; 3],
            [big, big, big],
            [[big, -big, 0.0], [-big, big, 1.0], [big, big, -big]],
        ),
        q(
            [0.0; 3],
            [0.0, 0.0, 2f64.powi(1020)],
            [
                [-1e-18, -1e-18, 1e-17],
                [1e-18, -1e-18, 1e-17],
                [0.0, 1e-18, 1e-17],
            ],
        ),
    ];
    for r in 0..qs.len() {
        let mut v = qs.to_vec();
        v.rotate_left(r);
        check_forms(&v);
    }
}

fn grid() -> BoxedStrategy<f64> {
    prop_oneof![
        4 => (-3i32..=3).prop_map(f64::from),
        2 => (-6i32..=6).prop_map(|i| f64::from(i) / 2.0),
        1 => Just(-0.0),
    ]
    .boxed()
}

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

fn any_f32() -> BoxedStrategy<f64> {
    prop_oneof![
        3 => any::<u32>().prop_filter_map("finite", |b| {
            let x = f32::from_bits(b);
            x.is_finite().then_some(f64::from(x))
        }),
        1 => grid(),
    ]
    .boxed()
}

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
    ];
    (
        v3(c.clone()),
        v3(c.clone()),
        [v3(c.clone()), v3(c.clone()), v3(c)],
        interval,
    )
        .prop_map(|(o, d, vertices, (tmin, tmax))| Q {
            origin: o,
            dir: d,
            vertices,
            tmin,
            tmax,
            cull: Cull::None,
        })
        .boxed()
}

/// A batch of 1 to 8 queries; with `shared`, the rays aimed through the
/// first triangle's vertices and edge midpoints (boundary hits in many
/// lanes).
fn batch(c: BoxedStrategy<f64>) -> BoxedStrategy<Vec<Q>> {
    prop::collection::vec(query(c), 1..=8).boxed()
}

fn aimed(c: BoxedStrategy<f64>) -> BoxedStrategy<Vec<Q>> {
    (batch(c), prop::collection::vec(0usize..6, 8))
        .prop_map(|(mut qs, aims)| {
            let [a, b, c] = qs[0].vertices;
            for (q, &k) in qs.iter_mut().zip(&aims) {
                let target: [f64; 3] = match k {
                    0 => a,
                    1 => b,
                    2 => c,
                    3 => std::array::from_fn(|i| (a[i] + b[i]) / 2.0),
                    4 => std::array::from_fn(|i| (b[i] + c[i]) / 2.0),
                    _ => std::array::from_fn(|i| (c[i] + a[i]) / 2.0),
                };
                q.dir = std::array::from_fn(|i| target[i] - q.origin[i]);
                q.vertices = [a, b, c];
            }
            qs
        })
        .boxed()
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
    fn aimed_grid_lanes_equal_the_scalar_form(qs in aimed(grid())) {
        check_forms(&qs);
    }

    #[test]
    fn aimed_near_grid_lanes_equal_the_scalar_form(qs in aimed(near_grid())) {
        check_forms(&qs);
    }

    #[test]
    fn f32_lanes_equal_the_scalar_form(qs in batch(any_f32())) {
        check_forms(&qs);
    }

}

proptest! {
    // Wide exact stages on both sides of every lane: fewer cases.
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn f64_lanes_equal_the_scalar_form(qs in batch(any_f64())) {
        check_forms(&qs);
    }
}

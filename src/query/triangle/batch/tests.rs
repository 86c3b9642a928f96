//! Every lane of every batch form against the scalar robust form, bit
//! for bit (`{:?}` of the verdicts), in f32 and f64 rounding, two-sided
//! and culled: the generators' classes (f32 and f64; the mesh classes'
//! groups share a ray across triangles that share edges and vertices),
//! random inputs on a small grid (rays through vertices and edges,
//! parallel and degenerate triangles), near it, over every f32 and
//! across the f64 binades, and hand-made lanes.

use super::*;
use crate::arith::lanes::F64s;
use crate::harness::generate;
use crate::harness::generate64::generate64;
use crate::query::batch::testing::{
    Batched, Form, any_f32, any_f64, assert_mixed, check_rotations, config, grid, interval,
    near_grid, v3,
};
use crate::query::triangle::{query_of, robust};
use crate::{Query, Query64};
use proptest::prelude::*;

type Q = Coords;

/// The triangle's batch forms on queries of one face rule: `each` as
/// they are, `one_ray` with the first query's ray, `packet` with the
/// first query's triangle.
struct Triangle;

impl Batched for Triangle {
    type Q = Q;
    fn scalar<P: Real>(q: &Q) -> RobustOf<P> {
        robust::<P>(q).expect("always decided")
    }
    fn forms<P: Real, const N: usize>(qs: &[Q]) -> Vec<Form<'_, P, Q, N>> {
        let rays = Rays::<N>::of(qs);
        let tris = Triangles::<N>::from_fn(qs.len(), |k| qs[k].vertices);
        let first = qs[0];
        let ray = TriangleRay::of(&first);
        vec![
            Form {
                name: "each",
                hits: each::<P, N>(&rays, &tris),
                portable: kernel::<P, _, _, F64s<N>, N>(&rays.against(&tris.vertices, tris.len)),
                query: Box::new(move |k| qs[k]),
            },
            Form {
                name: "one_ray",
                hits: one_ray::<P, N>(&ray, &tris),
                portable: kernel::<P, _, _, F64s<N>, N>(&ray.against(&tris.vertices, tris.len)),
                query: Box::new(move |k| Q {
                    vertices: qs[k].vertices,
                    ..first
                }),
            },
            Form {
                name: "packet",
                hits: packet::<P, N>(&rays, first.vertices),
                portable: kernel::<P, _, _, F64s<N>, N>(&rays.against(&first.vertices, N)),
                query: Box::new(move |k| Q {
                    vertices: first.vertices,
                    cull: first.cull,
                    ..qs[k]
                }),
            },
        ]
    }
}

/// [`check_forms`](crate::query::batch::testing::check_forms) under both
/// face rules.
fn check_forms(qs: &[Q]) -> (usize, usize) {
    let mut totals = (0, 0);
    for cull in [Cull::None, Cull::Back] {
        let qs: Vec<Q> = qs.iter().map(|q| Q { cull, ..*q }).collect();
        let (l, h) = crate::query::batch::testing::check_forms::<Triangle>(&qs);
        totals.0 += l;
        totals.1 += h;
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
    assert_mixed(
        "triangle",
        (f32s.len(), lanes, hits),
        (f64s.len(), lanes64, hits64),
    );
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
    for cull in [Cull::None, Cull::Back] {
        let qs: Vec<Q> = qs.iter().map(|q| Q { cull, ..*q }).collect();
        check_rotations::<Triangle>(&qs);
    }
}

fn query(c: BoxedStrategy<f64>) -> BoxedStrategy<Q> {
    (
        v3(c.clone()),
        v3(c.clone()),
        [v3(c.clone()), v3(c.clone()), v3(c.clone())],
        interval(c),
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

proptest! {
    #![proptest_config(config(1000))]

    #[test]
    fn grid_lanes_equal_the_scalar_form(qs in batch(grid(3))) {
        check_forms(&qs);
    }

    #[test]
    fn aimed_grid_lanes_equal_the_scalar_form(qs in aimed(grid(3))) {
        check_forms(&qs);
    }

    #[test]
    fn aimed_near_grid_lanes_equal_the_scalar_form(qs in aimed(near_grid(3))) {
        check_forms(&qs);
    }

    #[test]
    fn f32_lanes_equal_the_scalar_form(qs in batch(any_f32(3))) {
        check_forms(&qs);
    }

}

proptest! {
    // Wide exact stages on both sides of every lane: fewer cases.
    #![proptest_config(config(200))]

    #[test]
    fn f64_lanes_equal_the_scalar_form(qs in batch(any_f64(3))) {
        check_forms(&qs);
    }
}

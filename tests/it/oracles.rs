//! Property tests of the exact oracles against each other, and of every f32
//! form against its exact form on plainly generic inputs.
//!
//! Most generators use small dyadic coordinates (integers in -8..=8, or
//! multiples of 1/4) and *build* rays and points to lie exactly on box faces,
//! edges and corners, on triangle edges and vertices, and on polygon edges
//! and vertices, so that the boundary conventions are exercised thousands of
//! times; each such generator's claim is checked with the exact module
//! before the property is asserted. `generators_hit_every_boundary_kind_often`
//! checks the mix the generators produce.

use glam::{Vec2, Vec3};
use proptest::collection::vec;
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::TestRunner;
use rayproof::Query;
use rayproof::arith::Fraction;
use rayproof::exact::{QVec2, QVec3, axpy3, cross3, dot3, orient2, q, q2, q3, sub3};
use rayproof::geom::{Aabb, Interval, Polygon2, Polygon3, Ray, Triangle};
use rayproof::query::barycentric::Solve;
use rayproof::query::ray_polygon::PlaneMiss;
use rayproof::query::{
    Cull, Location, PointInput, Tie, TriangleInput, barycentric, crossing, plucker, ray_polygon,
    slab, winding,
};
use rug::Rational;
use std::cmp::Ordering;
use std::collections::BTreeMap;

const CASES: u32 = 4000;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: CASES,
        max_global_rejects: 200_000,
        max_local_rejects: 200_000,
        ..ProptestConfig::default()
    }
}

// ===========================================================================
// Coordinates
// ===========================================================================

fn quarter(lo: i32, hi: i32) -> BoxedStrategy<f32> {
    (lo..=hi).prop_map(|i| i as f32 / 4.0).boxed()
}

fn int(lo: i32, hi: i32) -> BoxedStrategy<f32> {
    (lo..=hi).prop_map(|i| i as f32).boxed()
}

/// Integers in -8..=8 or multiples of 1/4 in -8..=8.
fn dyadic() -> BoxedStrategy<f32> {
    prop_oneof![int(-8, 8), quarter(-32, 32)].boxed()
}

/// Any finite f32, subnormals and huge values included.
fn finite() -> BoxedStrategy<f32> {
    use proptest::num::f32 as f;
    (f::POSITIVE | f::NEGATIVE | f::NORMAL | f::SUBNORMAL | f::ZERO).boxed()
}

/// Mostly dyadic, sometimes general, sometimes any finite f32.
fn wide() -> BoxedStrategy<f32> {
    prop_oneof![4 => dyadic(), 2 => (-1e3f32..1e3f32).boxed(), 1 => finite()].boxed()
}

fn v3(s: fn() -> BoxedStrategy<f32>) -> BoxedStrategy<Vec3> {
    [s(), s(), s()].prop_map(Vec3::from_array).boxed()
}

fn range3(lo: f32, hi: f32) -> BoxedStrategy<Vec3> {
    [lo..hi, lo..hi, lo..hi].prop_map(Vec3::from_array).boxed()
}

/// The default interval, half-open ones, closed ones, and the point `[1, 1]`
/// (rays are aimed so that `t = 1` is the built-in boundary point).
fn interval() -> BoxedStrategy<Interval> {
    prop_oneof![
        3 => Just(Interval::default()),
        1 => quarter(-8, 12).prop_map(|t| Interval::new(t, f32::INFINITY).unwrap()),
        2 => (quarter(-8, 12), quarter(-8, 12)).prop_map(|(a, b)| Interval::new(a.min(b), a.max(b)).unwrap()),
        1 => Just(Interval::new(1.0, 1.0).unwrap()),
    ]
    .boxed()
}

// ===========================================================================
// Exact helpers
// ===========================================================================

fn rat(n: i64, d: i64) -> Rational {
    Rational::from((n, d))
}

fn abs_f64(r: &Rational) -> f64 {
    r.to_f64().abs()
}

fn norm_q(v: &QVec3) -> f64 {
    v.iter().map(|x| x.to_f64().powi(2)).sum::<f64>().sqrt()
}

fn norm_f(v: Vec3) -> f64 {
    v.as_dvec3().length()
}

/// Exact squared distance from `p` to the segment `ab`.
fn dist2_segment(p: &QVec2, a: &QVec2, b: &QVec2) -> Rational {
    let d2 = |u: &QVec2, v: &QVec2| {
        let dx = Rational::from(&u[0] - &v[0]);
        let dy = Rational::from(&u[1] - &v[1]);
        dx.clone() * &dx + dy.clone() * &dy
    };
    let len2 = d2(b, a);
    if len2.is_zero() {
        return d2(p, a);
    }
    let dot = Rational::from(&p[0] - &a[0]) * Rational::from(&b[0] - &a[0])
        + Rational::from(&p[1] - &a[1]) * Rational::from(&b[1] - &a[1]);
    if dot <= 0 {
        d2(p, a)
    } else if dot >= len2 {
        d2(p, b)
    } else {
        let o = orient2(a, b, p);
        o.clone() * &o / len2
    }
}

fn min_dist2(p: &QVec2, poly: &[QVec2]) -> Rational {
    let n = poly.len();
    (0..n)
        .map(|i| dist2_segment(p, &poly[i], &poly[(i + 1) % n]))
        .min()
        .unwrap()
}

// ===========================================================================
// Slab: exact ≡ exact_naive
// ===========================================================================

#[derive(Debug, Clone)]
struct SlabCase {
    input: slab::Input,
    /// For rays built to pass through a chosen box point at `t = 1`: where
    /// that point lies (corner, edge, face or interior).
    aimed_at: Option<Location>,
}

#[derive(Debug, Clone, Copy)]
enum Pick {
    Lo,
    Hi,
    Inner(u8),
}

fn pick() -> BoxedStrategy<Pick> {
    prop_oneof![1 => Just(Pick::Lo), 1 => Just(Pick::Hi), 2 => (1u8..=7).prop_map(Pick::Inner)]
        .boxed()
}

fn extent() -> BoxedStrategy<f32> {
    prop_oneof![9 => quarter(1, 32), 1 => Just(0.0f32).boxed()].boxed()
}

fn location_of_planes(planes: usize) -> Location {
    match planes {
        0 => Location::Interior,
        1 => Location::Face,
        2 => Location::Edge,
        _ => Location::Corner,
    }
}

/// A ray through a chosen box point (corner, edge point, face point or
/// interior point, by choosing per axis `min`, `max` or a dyadic point in
/// between). `mask` moves the origin onto the target's coordinate on some
/// axes, making those direction components zero: rays along face planes.
fn aimed_slab() -> BoxedStrategy<SlabCase> {
    (
        v3(dyadic),
        [extent(), extent(), extent()],
        [pick(), pick(), pick()],
        v3(dyadic),
        0u8..7,
        interval(),
    )
        .prop_filter_map(
            "zero direction",
            |(lo, ext, picks, origin, mask, interval)| {
                let hi = lo + Vec3::from_array(ext);
                let mut target = Vec3::ZERO;
                let mut o = origin;
                let mut planes = 0;
                for i in 0..3 {
                    target[i] = match picks[i] {
                        Pick::Lo => lo[i],
                        Pick::Hi => hi[i],
                        Pick::Inner(k) => lo[i] + (hi[i] - lo[i]) * (f32::from(k) / 8.0),
                    };
                    if target[i] == lo[i] || target[i] == hi[i] {
                        planes += 1;
                    }
                    if mask & (1 << i) != 0 {
                        o[i] = target[i];
                    }
                }
                let ray = Ray::new(o, target - o).ok()?;
                Some(SlabCase {
                    input: slab::Input {
                        ray,
                        interval,
                        aabb: Aabb::new(lo, hi).unwrap(),
                    },
                    aimed_at: Some(location_of_planes(planes)),
                })
            },
        )
        .boxed()
}

fn free_slab() -> BoxedStrategy<SlabCase> {
    (v3(wide), v3(wide), v3(wide), v3(wide), interval())
        .prop_filter_map("zero direction", |(a, b, o, d, interval)| {
            Some(SlabCase {
                input: slab::Input {
                    ray: Ray::new(o, d).ok()?,
                    interval,
                    aabb: Aabb::new(a.min(b), a.max(b)).unwrap(),
                },
                aimed_at: None,
            })
        })
        .boxed()
}

fn slab_case() -> BoxedStrategy<SlabCase> {
    prop_oneof![3 => aimed_slab(), 1 => free_slab()].boxed()
}

/// Whether the ray runs along a face plane: `D_i = 0` and `R_i` on `min_i` or `max_i`.
fn along_a_face(i: &slab::Input) -> bool {
    let (o, d) = (i.ray.origin(), i.ray.dir());
    (0..3).any(|k| d[k] == 0.0 && (o[k] == i.aabb.min()[k] || o[k] == i.aabb.max()[k]))
}

// ===========================================================================
// Triangles: barycentric ≡ Plücker (≡ ray_polygon)
// ===========================================================================

#[derive(Debug, Clone)]
struct TriCase {
    input: TriangleInput,
    /// For rays built to meet the triangle's plane at `t = 1` in the point
    /// `a + (i/8)(b - a) + (j/8)(c - a)`: `(i, j)`.
    aim: Option<(i32, i32)>,
}

/// Barycentric weights in eighths: vertices, edge midpoints, dyadic edge
/// points, interior points and points of the plane outside the triangle.
fn weights() -> BoxedStrategy<(i32, i32)> {
    prop_oneof![
        2 => prop_oneof![Just((0, 0)), Just((8, 0)), Just((0, 8))],
        1 => prop_oneof![Just((4, 0)), Just((0, 4)), Just((4, 4))],
        2 => (1..=7i32, 0..3usize).prop_map(|(j, e)| [(j, 0), (0, j), (j, 8 - j)][e]),
        1 => (1..=6i32).prop_flat_map(|i| (Just(i), 1..=(7 - i))),
        2 => (-8..=16i32, -8..=16i32),
    ]
    .boxed()
}

/// Dyadic triangles, and some degenerate ones (`c` on the line `ab`).
fn tri_vertices() -> BoxedStrategy<[Vec3; 3]> {
    prop_oneof![
        6 => [v3(dyadic), v3(dyadic), v3(dyadic)],
        1 => (v3(dyadic), v3(dyadic), prop_oneof![Just(0.0f32), Just(1.0), Just(2.0), Just(-1.0), Just(0.5)])
            .prop_map(|(a, b, k)| [a, b, a + (b - a) * k]),
    ]
    .boxed()
}

fn plane_point(t: [Vec3; 3], (i, j): (i32, i32)) -> Vec3 {
    let [a, b, c] = t;
    a + (b - a) * (i as f32 / 8.0) + (c - a) * (j as f32 / 8.0)
}

fn tri_input(ray: Ray, interval: Interval, t: [Vec3; 3]) -> TriangleInput {
    TriangleInput {
        ray,
        interval,
        triangle: Triangle::new(t[0], t[1], t[2]).unwrap(),
    }
}

/// Rays from a dyadic origin through a chosen plane point at `t = 1`.
fn aimed_tri() -> BoxedStrategy<TriCase> {
    (tri_vertices(), weights(), v3(dyadic), interval())
        .prop_filter_map("zero direction", |(t, w, o, interval)| {
            let aim = plane_point(t, w);
            Some(TriCase {
                input: tri_input(Ray::new(o, aim - o).ok()?, interval, t),
                aim: Some(w),
            })
        })
        .boxed()
}

/// Rays parallel to the plane, from anywhere or from a point of the plane
/// (the ray then lies in the plane).
fn parallel_tri() -> BoxedStrategy<TriCase> {
    (
        tri_vertices(),
        -2..=2i32,
        -2..=2i32,
        prop_oneof![v3(dyadic).prop_map(Some), weights().prop_map(|_| None)],
        weights(),
        interval(),
    )
        .prop_filter_map("zero direction", |(t, s, u, origin, w, interval)| {
            let [a, b, c] = t;
            let d = (b - a) * s as f32 + (c - a) * u as f32;
            let o = origin.unwrap_or_else(|| plane_point(t, w));
            Some(TriCase {
                input: tri_input(Ray::new(o, d).ok()?, interval, t),
                aim: None,
            })
        })
        .boxed()
}

fn free_tri() -> BoxedStrategy<TriCase> {
    (
        [v3(wide), v3(wide), v3(wide)],
        v3(wide),
        v3(wide),
        interval(),
    )
        .prop_filter_map("zero direction", |(t, o, d, interval)| {
            Some(TriCase {
                input: tri_input(Ray::new(o, d).ok()?, interval, t),
                aim: None,
            })
        })
        .boxed()
}

fn tri_case() -> BoxedStrategy<TriCase> {
    prop_oneof![5 => aimed_tri(), 2 => parallel_tri(), 1 => free_tri()].boxed()
}

/// The location the barycentric weights `(i/8, j/8)` give: none outside.
fn location_of_weights((i, j): (i32, i32)) -> Option<Location> {
    let w = [i, j, 8 - i - j];
    if w.iter().any(|x| *x < 0) {
        return None;
    }
    Some(match w.iter().filter(|x| **x == 0).count() {
        0 => Location::Interior,
        1 => Location::Edge,
        _ => Location::Vertex,
    })
}

/// Checks that an aimed ray does what its generator says: meets the plane
/// at `t = 1` exactly in the chosen point, whose location is that of the
/// weights (on an edge, at a vertex, ...).
fn check_aim(case: &TriCase) -> Result<(), TestCaseError> {
    let Some(w) = case.aim else { return Ok(()) };
    let at = TriangleInput {
        interval: Interval::default(),
        ..case.input
    };
    let [a, b, c] = case.input.triangle.vertices().map(q3);
    match barycentric::reference_solve(&at) {
        Solve::Solved { beta, gamma, t, .. } => {
            prop_assert_eq!(t, 1);
            prop_assert_eq!(beta, rat(w.0.into(), 8));
            prop_assert_eq!(gamma, rat(w.1.into(), 8));
            prop_assert_eq!(
                barycentric::exact_verdict(&at).location,
                location_of_weights(w)
            );
        }
        Solve::Parallel => {
            // The ray aims at a plane point, so it is parallel only from the plane.
            let n = cross3(&sub3(&b, &a), &sub3(&c, &a));
            prop_assert!(dot3(&n, &sub3(&q3(at.ray.origin()), &a)).is_zero());
        }
        Solve::Degenerate => {
            prop_assert!(
                cross3(&sub3(&b, &a), &sub3(&c, &a))
                    .iter()
                    .all(|x| x.is_zero())
            );
        }
    }
    Ok(())
}

/// The sign of `orient2(p', a, b)` for `p' = p - (δ, ε)`, `0 < ε ≪ δ`
/// infinitesimal: the tie rule of the crossing test, written independently.
/// `orient(p', a, b) = orient(p, a, b) + δ (b.y - a.y) - ε (b.x - a.x)`.
fn nudged_orient(p: &QVec2, a: &QVec2, b: &QVec2) -> Ordering {
    let o = orient2(p, a, b).cmp0();
    if o != Ordering::Equal {
        return o;
    }
    let dy = Rational::from(&b[1] - &a[1]).cmp0();
    if dy != Ordering::Equal {
        return dy;
    }
    Rational::from(&a[0] - &b[0]).cmp0()
}

/// Whether `p` nudged left and down lies strictly inside the triangle `t`.
fn nudged_inside_triangle(p: &QVec2, t: &[QVec2]) -> bool {
    let s: Vec<Ordering> = (0..3)
        .map(|i| nudged_orient(p, &t[i], &t[(i + 1) % 3]))
        .collect();
    assert!(
        !s.contains(&Ordering::Equal),
        "the nudged point is on no edge"
    );
    s.iter().all(|x| *x == s[0])
}

// ===========================================================================
// 2D polygons: crossing parity versus winding number
// ===========================================================================

/// An x-monotone rectilinear polygon: columns `[xs[i], xs[i+1]]` spanning
/// `(bottoms[i], tops[i])`.
#[derive(Debug, Clone)]
struct Columns {
    xs: Vec<i32>,
    bottoms: Vec<i32>,
    tops: Vec<i32>,
}

impl Columns {
    /// The tie rule, independently: `p` nudged left and down is inside iff
    /// some column has `x_i < p.x <= x_{i+1}` and `bottom < p.y <= top`.
    fn nudged_inside(&self, p: [f32; 2]) -> bool {
        (0..self.bottoms.len()).any(|i| {
            (self.xs[i] as f32) < p[0]
                && p[0] <= self.xs[i + 1] as f32
                && (self.bottoms[i] as f32) < p[1]
                && p[1] <= self.tops[i] as f32
        })
    }
}

#[derive(Debug, Clone)]
struct Poly {
    v: Vec<[f32; 2]>,
    /// For simple polygons: +1 counter-clockwise, -1 clockwise.
    orientation: Option<i64>,
    /// For untransposed rectilinear polygons: the independent tie-rule oracle.
    columns: Option<Columns>,
}

/// Primitive integer directions, strictly increasing in angle.
const DIRS: [(i32, i32); 16] = [
    (1, 0),
    (2, 1),
    (1, 1),
    (1, 2),
    (0, 1),
    (-1, 2),
    (-1, 1),
    (-2, 1),
    (-1, 0),
    (-2, -1),
    (-1, -1),
    (-1, -2),
    (0, -1),
    (1, -2),
    (1, -1),
    (2, -1),
];

fn star_mask_ok(mask: u16) -> bool {
    let idx: Vec<i32> = (0..16).filter(|i| mask & (1 << i) != 0).collect();
    idx.len() >= 3 && (0..idx.len()).all(|k| (idx[(k + 1) % idx.len()] - idx[k]).rem_euclid(16) < 8)
}

/// Star-shaped integer polygons: vertices along directions of strictly
/// increasing angle with every gap below π, at integer radii, around an
/// integer centre. Such a polygon is simple (each edge stays in its wedge).
fn star() -> BoxedStrategy<Poly> {
    (
        any::<u16>().prop_filter("gaps below pi", |m| star_mask_ok(*m)),
        vec(1..=4i32, 16),
        -2..=2i32,
        -2..=2i32,
        any::<bool>(),
    )
        .prop_map(|(mask, radii, cx, cy, reversed)| {
            let mut v: Vec<[f32; 2]> = (0..16)
                .filter(|i| mask & (1 << i) != 0)
                .map(|i| {
                    [
                        (cx + radii[i] * DIRS[i].0) as f32,
                        (cy + radii[i] * DIRS[i].1) as f32,
                    ]
                })
                .collect();
            if reversed {
                v.reverse();
            }
            Poly {
                v,
                orientation: Some(if reversed { -1 } else { 1 }),
                columns: None,
            }
        })
        .boxed()
}

/// x-monotone rectilinear integer polygons (a row of columns whose spans
/// overlap), possibly transposed (then y-monotone) and reversed. Equal
/// neighbouring bottoms or tops give repeated vertices.
fn rectilinear() -> BoxedStrategy<Poly> {
    (1usize..=5)
        .prop_flat_map(|k| {
            (
                vec(1..=3i32, k),
                vec(-4..=0i32, k),
                vec(1..=4i32, k),
                -6..=0i32,
                -2..=2i32,
                any::<bool>(),
                any::<bool>(),
            )
        })
        .prop_map(|(widths, bottoms, tops, x0, dy, transposed, reversed)| {
            let k = widths.len();
            let mut xs = vec![x0];
            for w in &widths {
                xs.push(xs.last().unwrap() + w);
            }
            let b: Vec<i32> = bottoms.iter().map(|y| y + dy).collect();
            let t: Vec<i32> = tops.iter().map(|y| y + dy).collect();
            let mut v = vec![(xs[0], b[0])];
            for i in 0..k {
                v.push((xs[i + 1], b[i]));
                if i + 1 < k {
                    v.push((xs[i + 1], b[i + 1]));
                }
            }
            v.push((xs[k], t[k - 1]));
            for i in (0..k).rev() {
                v.push((xs[i], t[i]));
                if i > 0 {
                    v.push((xs[i], t[i - 1]));
                }
            }
            let mut v: Vec<[f32; 2]> = v
                .into_iter()
                .map(|(x, y)| {
                    if transposed {
                        [y as f32, x as f32]
                    } else {
                        [x as f32, y as f32]
                    }
                })
                .collect();
            if reversed {
                v.reverse();
            }
            let sign = if transposed != reversed { -1 } else { 1 };
            Poly {
                v,
                orientation: Some(sign),
                columns: (!transposed).then_some(Columns {
                    xs,
                    bottoms: b,
                    tops: t,
                }),
            }
        })
        .boxed()
}

fn simple_polygon() -> BoxedStrategy<Poly> {
    prop_oneof![star(), rectilinear()].boxed()
}

/// Any polygon: integer ones (self-intersecting, with repeated vertices)
/// and general f32 ones.
fn any_polygon() -> BoxedStrategy<Poly> {
    prop_oneof![
        3 => vec((-8..=8i32, -8..=8i32), 3..=10).prop_map(|v| v.into_iter().map(|(x, y)| [x as f32, y as f32]).collect()),
        1 => vec([wide(), wide()], 3..=8),
    ]
    .prop_map(|v| Poly {
        v,
        orientation: None,
        columns: None,
    })
    .boxed()
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Claim {
    /// Exactly a vertex.
    Vertex,
    /// Exactly on an edge.
    Edge,
    /// No claim.
    Free,
}

/// A polygon and a point: random integer and quarter points, vertices,
/// dyadic points on edges, and points on the horizontal line through a vertex.
fn with_point(poly: BoxedStrategy<Poly>) -> BoxedStrategy<(Poly, [f32; 2], Claim)> {
    poly.prop_flat_map(|p| {
        let n = p.v.len();
        // The bounding box, for points spread over the polygon (sixteenths
        // of the box, exact for integer polygons).
        let (lo, hi) = p.v.iter().fold(([f32::MAX; 2], [f32::MIN; 2]), |(lo, hi), v| {
            ([lo[0].min(v[0]), lo[1].min(v[1])], [hi[0].max(v[0]), hi[1].max(v[1])])
        });
        let across = move |k: i32, axis: usize| lo[axis] + (hi[axis] - lo[axis]) * (k as f32 / 16.0);
        let (w1, w2, w3) = (p.v.clone(), p.v.clone(), p.v.clone());
        let point = prop_oneof![
            3 => (-2..=18i32, -2..=18i32).prop_map(move |(i, j)| ([across(i, 0), across(j, 1)], Claim::Free)),
            1 => (quarter(-40, 40), quarter(-40, 40)).prop_map(|(x, y)| ([x, y], Claim::Free)),
            1 => (int(-9, 9), int(-9, 9)).prop_map(|(x, y)| ([x, y], Claim::Free)),
            2 => (0..n).prop_map(move |i| (w1[i], Claim::Vertex)),
            3 => (0..n, 1..=3i32).prop_map(move |(i, j)| {
                let (a, b) = (w2[i], w2[(i + 1) % n]);
                let f = j as f32 / 4.0;
                let p = [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f];
                // Claim the edge only when the f32 arithmetic was exact.
                let fq = rat(j.into(), 4);
                let on = (0..2).all(|k| q(p[k]) == q(a[k]) + (q(b[k]) - q(a[k])) * fq.clone());
                (p, if on { Claim::Edge } else { Claim::Free })
            }),
            3 => (0..n, -2..=18i32).prop_map(move |(i, k)| ([across(k, 0), w3[i][1]], Claim::Free)),
        ];
        (Just(p), point)
    })
    .prop_map(|(p, (pt, c))| (p, pt, c))
    // Points computed from huge coordinates can overflow: not an input.
    .prop_filter("a finite point", |(_, pt, _)| pt.iter().all(|x| x.is_finite()))
    .boxed()
}

fn point_input(poly: &Poly, p: [f32; 2]) -> PointInput {
    let polygon = Polygon2::new(poly.v.iter().map(|v| Vec2::from_array(*v)).collect()).unwrap();
    PointInput::new(Vec2::from_array(p), polygon).unwrap()
}

fn check_claim(e: &crossing::ExactCounts, claim: Claim) -> Result<(), TestCaseError> {
    match claim {
        Claim::Vertex => prop_assert!(e.at_vertex && e.on_boundary, "generated vertex is a vertex"),
        Claim::Edge => prop_assert!(e.on_boundary, "generated edge point is on the edge"),
        Claim::Free => {}
    }
    Ok(())
}

// ===========================================================================
// Generic f32 inputs, far from every boundary
// ===========================================================================

/// A box and a ray through a random point inside it (well inside: 5% to
/// 95% of each extent) or anywhere around it.
fn generic_slab() -> BoxedStrategy<slab::Input> {
    (
        range3(-10.0, 10.0),
        range3(0.1, 10.0),
        range3(-20.0, 20.0),
        prop_oneof![range3(0.05, 0.95).prop_map(|f| (true, f)), range3(-25.0, 25.0).prop_map(|p| (false, p))],
        prop_oneof![
            3 => Just(Interval::default()),
            1 => (-2.0f32..3.0, -2.0f32..3.0).prop_map(|(a, b)| Interval::new(a.min(b), a.max(b)).unwrap()),
        ],
    )
        .prop_filter_map("zero direction", |(lo, ext, o, (inside, p), interval)| {
            let hi = lo + ext;
            let aim = if inside { lo + ext * p } else { p };
            Some(slab::Input {
                ray: Ray::new(o, aim - o).ok()?,
                interval,
                aabb: Aabb::new(lo, hi).ok()?,
            })
        })
        .boxed()
}

/// The exact slab decision recomputed from its three comparisons
/// (`N <= F`, `F >= tmin`, `N <= tmax`, with `N`, `F` the largest entry and
/// smallest exit over the axes): `Some((hit, tnear))` when every compared
/// pair differs by more than `1e-3 (1 + |N| + |F| + |tmin|)`, else `None`.
fn generic_slab_margin(i: &slab::Input) -> Option<(bool, Rational)> {
    let (o, d) = (q3(i.ray.origin()), q3(i.ray.dir()));
    let (lo, hi) = (q3(i.aabb.min()), q3(i.aabb.max()));
    let tmin = q(i.interval.tmin());
    let tmax = i.interval.tmax().is_finite().then(|| q(i.interval.tmax()));
    let mut n: Option<Rational> = None;
    let mut f: Option<Rational> = None;
    for k in 0..3 {
        if d[k].is_zero() {
            return None;
        }
        let t1 = Rational::from(&lo[k] - &o[k]) / &d[k];
        let t2 = Rational::from(&hi[k] - &o[k]) / &d[k];
        let (t1, t2) = if t1 <= t2 { (t1, t2) } else { (t2, t1) };
        if n.as_ref().is_none_or(|x| t1 > *x) {
            n = Some(t1);
        }
        if f.as_ref().is_none_or(|x| t2 < *x) {
            f = Some(t2);
        }
    }
    let (n, f) = (n?, f?);
    let m = 1e-3 * (1.0 + abs_f64(&n) + abs_f64(&f) + abs_f64(&tmin));
    let apart = |x: &Rational, y: &Rational| abs_f64(&Rational::from(x - y)) > m;
    if !apart(&f, &n) || !apart(&f, &tmin) || tmax.as_ref().is_some_and(|t| !apart(t, &n)) {
        return None;
    }
    let hit = n <= f && f >= tmin && tmax.as_ref().is_none_or(|t| n <= *t);
    Some((hit, if n > tmin { n } else { tmin }))
}

/// A triangle in [-4, 4]³ and a ray from [-8, 8]³ through the plane point
/// with barycentric weights `β, γ` in [-0.3, 1] (inside about 30% of the time).
fn generic_tri() -> BoxedStrategy<TriangleInput> {
    (
        [range3(-4.0, 4.0), range3(-4.0, 4.0), range3(-4.0, 4.0)],
        -0.3f32..1.0,
        -0.3f32..1.0,
        range3(-8.0, 8.0),
    )
        .prop_filter_map("zero direction", |([a, b, c], beta, gamma, o)| {
            let aim = a + (b - a) * beta + (c - a) * gamma;
            Some(tri_input(
                Ray::new(o, aim - o).ok()?,
                Interval::default(),
                [a, b, c],
            ))
        })
        .boxed()
}

/// The exact barycentric answer when it is far from every decision the f32
/// form makes: each of `β, γ, α` and `t` is more than `1e-3` from zero and
/// more than 100 times the module's error bound `8 · 2^-24 · M³ / |A|`
/// (times `1 + |x|`) from zero. Returns `(hit, t, bound)`.
fn generic_barycentric_margin(i: &TriangleInput) -> Option<(bool, Rational, f64)> {
    let [a, b, c] = i.triangle.vertices().map(q3);
    let (o, d) = (q3(i.ray.origin()), q3(i.ray.dir()));
    let (ab, ac, ao) = (sub3(&a, &b), sub3(&a, &c), sub3(&a, &o));
    let det_a = dot3(&ab, &cross3(&ac, &d));
    if det_a.is_zero() {
        return None;
    }
    let m = [&ab, &ac, &ao, &d]
        .iter()
        .map(|v| norm_q(v))
        .fold(0.0, f64::max);
    let bound = 8.0 * 2f64.powi(-24) * m.powi(3) / abs_f64(&det_a);
    let Solve::Solved { beta, gamma, t, .. } = barycentric::reference_solve(i) else {
        return None;
    };
    let alpha = Rational::from(1) - &beta - &gamma;
    let (fb, fg, fa, ft) = (
        abs_f64(&beta),
        abs_f64(&gamma),
        abs_f64(&alpha),
        abs_f64(&t),
    );
    let far = |x: f64, scale: f64| x > 1e-3 && x > 100.0 * bound * scale;
    let ok = far(fb, 1.0 + fb) && far(fg, 1.0 + fg) && far(fa, 2.0 + fb + fg) && far(ft, 1.0 + ft);
    if !ok {
        return None;
    }
    let hit =
        !beta.is_negative() && !gamma.is_negative() && !alpha.is_negative() && !t.is_negative();
    Some((hit, t, bound))
}

/// The exact Plücker answer when every side product is more than 100 times
/// the module's bound `10 · 2^-24 (|D||p||q| + |q - p||R||D|)` from zero and
/// the plane is well conditioned (`|n·D| >= 0.1 |n||D|`,
/// `|n| >= 0.1 |b - a||c - a|`). Returns `(hit, t)`.
fn generic_plucker_margin(i: &TriangleInput) -> Option<(bool, Rational)> {
    let v = i.triangle.vertices();
    let (o, d) = (i.ray.origin(), i.ray.dir());
    let sides = plucker::reference_sides(i);
    for (k, s) in sides.s.iter().enumerate() {
        let (p, r) = (v[k], v[(k + 1) % 3]);
        let bound = 10.0
            * 2f64.powi(-24)
            * (norm_f(d) * norm_f(p) * norm_f(r) + norm_f(r - p) * norm_f(o) * norm_f(d));
        if abs_f64(s) <= 100.0 * bound {
            return None;
        }
    }
    let [a, b, c] = v.map(q3);
    let n = cross3(&sub3(&b, &a), &sub3(&c, &a));
    let nd = dot3(&n, &q3(d));
    if abs_f64(&nd) < 0.1 * norm_q(&n) * norm_f(d)
        || norm_q(&n) < 0.1 * norm_f(v[1] - v[0]) * norm_f(v[2] - v[0])
    {
        return None;
    }
    let t = dot3(&n, &sub3(&a, &q3(o))) / nd;
    if abs_f64(&t) < 1e-3 {
        return None;
    }
    let signs: Vec<Ordering> = sides.s.iter().map(|s| s.cmp0()).collect();
    let hit = signs.iter().all(|s| *s == signs[0]) && !t.is_negative();
    Some((hit, t))
}

/// A general f32 polygon in [-10, 10]² and a point in [-5, 5]².
fn generic_point_polygon() -> BoxedStrategy<PointInput> {
    (
        vec((-10.0f32..10.0, -10.0f32..10.0), 3..=9),
        (-5.0f32..5.0, -5.0f32..5.0),
    )
        .prop_map(|(v, p)| {
            let polygon =
                Polygon2::new(v.into_iter().map(|(x, y)| Vec2::new(x, y)).collect()).unwrap();
            PointInput::new(Vec2::new(p.0, p.1), polygon).unwrap()
        })
        .boxed()
}

/// A polygon (mostly star-shaped from sorted angles, sometimes any) drawn
/// in a random plane `C + xU + yV`, and a ray from [-10, 10]³ through a
/// random point of that plane (at `t = 1`), or pointing away from it
/// (the plane at `t = -1`, behind the origin).
fn generic_ray_polygon() -> BoxedStrategy<ray_polygon::Input> {
    (
        range3(-5.0, 5.0),
        range3(-2.0, 2.0),
        range3(-2.0, 2.0),
        prop_oneof![
            3 => vec((0.0f32..std::f32::consts::TAU, 1.5f32..4.0), 3..=8).prop_map(|mut v| {
                v.sort_by(|a, b| a.0.total_cmp(&b.0));
                v.into_iter().map(|(a, r)| (r * a.cos(), r * a.sin())).collect::<Vec<_>>()
            }),
            1 => vec((-4.0f32..4.0, -4.0f32..4.0), 3..=8),
        ],
        (-3.0f32..3.0, -3.0f32..3.0),
        range3(-10.0, 10.0),
        prop_oneof![
            Just(ray_polygon::Rule::Crossing),
            Just(ray_polygon::Rule::Winding)
        ],
        prop::bool::weighted(0.2),
    )
        .prop_filter_map(
            "zero direction",
            |(c, u, w, poly, (x, y), o, rule, away)| {
                let aim = c + u * x + w * y;
                Some(ray_polygon::Input {
                    ray: Ray::new(o, if away { o - aim } else { aim - o }).ok()?,
                    interval: Interval::default(),
                    polygon: Polygon3::new(
                        poly.iter().map(|(px, py)| c + u * *px + w * *py).collect(),
                    )
                    .unwrap(),
                    rule,
                })
            },
        )
        .boxed()
}

/// The exact ray_polygon plane hit, in the interval or not (`t` below zero),
/// when the plane is well conditioned (`|n| >= 8`, `|n·D| >= 0.2 |n||D|`),
/// `|t| > 1e-2`, and the projected point is more than 1e-2 from every
/// projected edge.
fn generic_ray_polygon_margin(i: &ray_polygon::Input) -> Option<ray_polygon::ExactPlaneHit> {
    let whole_line = ray_polygon::Input {
        interval: Interval::new(-1e30, f32::INFINITY).unwrap(),
        ..i.clone()
    };
    let plane = ray_polygon::reference_plane(&whole_line, Cull::None).ok()?;
    let v: Vec<QVec3> = i.polygon.vertices().iter().map(|p| q3(*p)).collect();
    let mut n: QVec3 = Default::default();
    for k in 0..v.len() {
        let c = cross3(&v[k], &v[(k + 1) % v.len()]);
        for j in 0..3 {
            n[j] += &c[j];
        }
    }
    let d = i.ray.dir();
    let ok = norm_q(&n) >= 8.0
        && abs_f64(&dot3(&n, &q3(d))) >= 0.2 * norm_q(&n) * norm_f(d)
        && abs_f64(&plane.t) > 0.01
        && min_dist2(&plane.point2, &plane.polygon2) > 1e-4;
    ok.then_some(plane)
}

// ===========================================================================
// The properties
// ===========================================================================

proptest! {
    #![proptest_config(config())]

    /// The slab algorithm and the six-plane oracle agree on everything,
    /// including rays along faces and through edges and corners.
    #[test]
    fn exact_slab_equals_exact_naive_slab(case in slab_case()) {
        let i = &case.input;
        let fast = slab::reference(i);
        prop_assert_eq!(&fast, &slab::exact_naive(i));
        if let Some(h) = &fast {
            prop_assert!(h.tnear <= h.tfar);
            prop_assert!(h.tnear >= q(i.interval.tmin()));
            if i.interval.tmax().is_finite() {
                prop_assert!(h.tfar <= q(i.interval.tmax()));
            }
        }
        if let Some(expected) = case.aimed_at {
            // The generator's claim: P(1) is the chosen corner/edge/face/interior point.
            let at1 = slab::Input { interval: Interval::new(1.0, 1.0).unwrap(), ..*i };
            let h = slab::reference(&at1).expect("the aimed point is in the box");
            prop_assert_eq!((&h.tnear, &h.tfar, h.location), (&rat(1, 1), &rat(1, 1), expected));
            prop_assert_eq!(slab::exact_naive(&at1), Some(h));
        }
    }

    /// Cramer's rule and Plücker side products decide the same hit, t and
    /// location (and the same parallel/degenerate miss) for every triangle.
    #[test]
    fn exact_barycentric_equals_exact_plucker(case in tri_case()) {
        check_aim(&case)?;
        let i = &case.input;
        let b = barycentric::exact_verdict(i);
        let p = plucker::exact_verdict(i);
        prop_assert_eq!(&b, &p);
        if let (true, Some(t)) = (b.hit, &b.t) {
            // The hit point is the barycentric combination, exactly.
            let h = barycentric::reference(i).unwrap();
            let [va, vb, vc] = i.triangle.vertices().map(q3);
            let on_ray = axpy3(&q3(i.ray.origin()), &t.to_rug(), &q3(i.ray.dir()));
            let in_plane = axpy3(&axpy3(&va, &h.beta, &sub3(&vb, &va)), &h.gamma, &sub3(&vc, &va));
            prop_assert_eq!(on_ray, in_plane);
            prop_assert_eq!(Some(h.location), barycentric::location(&h.beta, &h.gamma));
        }
    }

    /// ray_polygon on a triangle agrees with the barycentric test: same
    /// plane parameter, same location, same hit away from the boundary. On
    /// the boundary (edge or vertex) barycentric always hits (closed
    /// triangle) while ray_polygon follows the 2D tie rule: it hits iff the
    /// projected point nudged infinitesimally left and down is strictly
    /// inside the projected triangle (checked here independently).
    #[test]
    fn exact_ray_polygon_on_a_triangle_matches_exact_barycentric(case in tri_case()) {
        let i = &case.input;
        let bary = barycentric::exact_verdict(i);
        let solve = barycentric::reference_solve(i);
        let mut hits = Vec::new();
        for rule in [ray_polygon::Rule::Crossing, ray_polygon::Rule::Winding] {
            let rp_in = ray_polygon::Input {
                ray: i.ray,
                interval: i.interval,
                polygon: Polygon3::new(i.triangle.vertices().to_vec()).unwrap(),
                rule,
            };
            let rp = ray_polygon::exact_verdict(&rp_in);
            let plane = ray_polygon::reference_plane(&rp_in, Cull::None);
            prop_assert_eq!(rp.location, bary.location);
            match (&solve, &plane) {
                (Solve::Solved { t, .. }, Ok(plane)) => prop_assert_eq!(t, &plane.t),
                (Solve::Solved { t, .. }, Err(PlaneMiss { location: None, .. })) => {
                    let (lo, hi) = (q(i.interval.tmin()), q(i.interval.tmax()));
                    prop_assert!(*t < lo || (i.interval.tmax().is_finite() && *t > hi));
                }
                (Solve::Parallel, Err(PlaneMiss { location: Some(Location::Parallel), .. })) | (Solve::Degenerate, Err(PlaneMiss { location: Some(Location::Degenerate), .. })) => {}
                other => prop_assert!(false, "plane solutions differ: {:?}", other),
            }
            match bary.location {
                Some(Location::Edge | Location::Vertex) => {
                    prop_assert!(bary.hit);
                    let plane = plane.as_ref().unwrap();
                    prop_assert_eq!(rp.hit, nudged_inside_triangle(&plane.point2, &plane.polygon2));
                }
                _ => prop_assert_eq!(rp.hit, bary.hit),
            }
            if rp.hit {
                prop_assert_eq!(&rp.t, &bary.t);
            } else {
                prop_assert_eq!(&rp.t, &None);
            }
            match rule {
                ray_polygon::Rule::Crossing => prop_assert_eq!(rp.crossings.map(|c| c % 2 == 1), plane.as_ref().ok().map(|_| rp.hit)),
                ray_polygon::Rule::Winding => prop_assert_eq!(rp.winding, plane.as_ref().ok().map(|_| i64::from(rp.hit))),
            }
            hits.push(rp.hit);
        }
        prop_assert_eq!(hits[0], hits[1], "both rules agree on a triangle");
    }

    /// On simple polygons the crossing parity and the nonzero winding rule
    /// decide the same, boundary points included (both use the same nudge);
    /// the winding number is 0 or the orientation's sign. On untransposed
    /// rectilinear polygons the answer matches an independent statement of
    /// the nudge rule.
    #[test]
    fn simple_polygon_crossing_parity_equals_nonzero_winding((poly, p, claim) in with_point(simple_polygon())) {
        let input = point_input(&poly, p);
        let e = crossing::reference_full(&input, Tie::LeftDown);
        check_claim(&e, claim)?;
        let odd = e.counts.crossings % 2 == 1;
        prop_assert_eq!(odd, e.counts.winding != 0);
        let sign = poly.orientation.unwrap();
        prop_assert!(e.counts.winding == 0 || e.counts.winding == sign, "winding {}", e.counts.winding);
        let c = Query::Crossing(input.clone()).exact();
        let w = Query::Winding(input.clone()).exact();
        prop_assert_eq!(c.hit, w.hit);
        prop_assert_eq!(c.location, w.location);
        prop_assert_eq!(c.location == Some(Location::Boundary), e.on_boundary);
        if let Some(columns) = &poly.columns {
            prop_assert_eq!(c.hit, columns.nudged_inside(p));
        }
    }

    /// For any polygon (self-intersecting, repeated vertices, general f32),
    /// the crossing count and the winding number have the same parity.
    #[test]
    fn any_polygon_crossing_count_parity_equals_winding_parity((poly, p, claim) in with_point(any_polygon())) {
        let input = point_input(&poly, p);
        let e = crossing::reference_full(&input, Tie::LeftDown);
        check_claim(&e, claim)?;
        prop_assert_eq!((e.counts.crossings % 2) as i64, e.counts.winding.rem_euclid(2));
        prop_assert!(e.counts.winding.unsigned_abs() <= e.counts.crossings);
        prop_assert_eq!(winding::reference(&input), e.counts.winding);
    }

    /// Both f32 slab forms agree with the exact slab test away from every
    /// decision boundary, with tnear close.
    #[test]
    fn f32_slab_forms_agree_with_exact_on_generic_rays(i in generic_slab()) {
        let Some((hit, tnear)) = generic_slab_margin(&i) else {
            return Err(TestCaseError::reject("near a decision"));
        };
        let exact = slab::reference(&i);
        prop_assert_eq!(exact.is_some(), hit);
        let fast = slab::fast(&slab::FastRay::new(&i.ray, &i.interval), &i.aabb);
        for (form, f32_hit) in [("textbook", slab::textbook(&i)), ("fast", fast)] {
            prop_assert_eq!(f32_hit.is_some(), hit, "{}", form);
            if let (Some(h), Some(e)) = (f32_hit, &exact) {
                prop_assert_eq!(&e.tnear, &tnear);
                let t = tnear.to_f64();
                prop_assert!((f64::from(h.tnear) - t).abs() <= 1e-4 * (1.0 + t.abs()), "{}: {} vs {}", form, h.tnear, t);
                let tf = e.tfar.to_f64();
                prop_assert!((f64::from(h.tfar) - tf).abs() <= 1e-4 * (1.0 + tf.abs()), "{}: {} vs {}", form, h.tfar, tf);
            }
        }
    }

    /// The f32 Cramer's-rule form agrees with the exact one away from the
    /// triangle's edges, with t within the module's error bound.
    #[test]
    fn f32_barycentric_agrees_with_exact_on_generic_rays(i in generic_tri()) {
        let Some((hit, t, bound)) = generic_barycentric_margin(&i) else {
            return Err(TestCaseError::reject("near a decision"));
        };
        let exact = barycentric::reference(&i);
        prop_assert_eq!(exact.is_some(), hit);
        let f = barycentric::textbook(&i);
        prop_assert_eq!(f.is_some(), hit);
        if let (Some(ft), Some(e)) = (f, exact) {
            prop_assert_eq!(&e.t, &t);
            let te = t.to_f64();
            let tol = 10.0 * bound * (1.0 + te.abs()) + 1e-6 * te.abs();
            prop_assert!((f64::from(ft) - te).abs() <= tol, "{} vs {} (tolerance {})", ft, te, tol);
        }
    }

    /// The f32 Plücker form agrees with the exact one away from the
    /// triangle's edge lines, with t close.
    #[test]
    fn f32_plucker_agrees_with_exact_on_generic_rays(i in generic_tri()) {
        let Some((hit, t)) = generic_plucker_margin(&i) else {
            return Err(TestCaseError::reject("near a decision"));
        };
        let exact = plucker::exact_verdict(&i);
        prop_assert_eq!(exact.hit, hit);
        let f = plucker::textbook(&i);
        prop_assert_eq!(f.is_some(), hit);
        if let Some(ft) = f {
            prop_assert_eq!(exact.t.as_ref(), Some(&Fraction::from_rug(&t)));
            let te = t.to_f64();
            prop_assert!((f64::from(ft) - te).abs() <= 1e-3 * (1.0 + te.abs()), "{} vs {}", ft, te);
        }
    }

    /// The f32 crossing count, the f32 signed crossings and the angle sum
    /// all equal the exact counts for points more than 1e-3 from every edge.
    #[test]
    fn f32_crossing_and_winding_forms_agree_with_exact_far_from_edges(i in generic_point_polygon()) {
        let p = q2(i.point());
        let poly: Vec<QVec2> = i.polygon().vertices().iter().map(|v| q2(*v)).collect();
        if min_dist2(&p, &poly) <= 1e-6 {
            return Err(TestCaseError::reject("near an edge"));
        }
        let e = crossing::reference_full(&i, Tie::LeftDown);
        prop_assert!(!e.on_boundary);
        prop_assert_eq!(crossing::textbook(&i), e.counts);
        prop_assert_eq!(winding::textbook(&i), e.counts.winding);
        prop_assert_eq!(winding::angle_sum(&i), e.counts.winding);
        for q in [Query::Crossing(i.clone()), Query::Winding(i.clone())] {
            let exact = q.exact();
            for f in q.run_forms() {
                prop_assert!(f.verdict.agrees(&exact), "{} {}", q.name(), f.form);
            }
        }
    }

    /// The f32 ray-polygon test agrees with the exact one (hit, t, counts)
    /// for well-conditioned planes and projected points far from every edge.
    #[test]
    fn f32_ray_polygon_agrees_with_exact_on_generic_rays(i in generic_ray_polygon()) {
        let Some(plane) = generic_ray_polygon_margin(&i) else {
            return Err(TestCaseError::reject("near a decision"));
        };
        let e = ray_polygon::exact_verdict(&i);
        let f = ray_polygon::textbook(&i);
        prop_assert_eq!(f.hit, e.hit);
        prop_assert_eq!(f.crossings.map(|c| c % 2), e.crossings.map(|c| c % 2));
        prop_assert_eq!(f.winding, e.winding);
        if let Some(ft) = f.t {
            let te = plane.t.to_f64();
            prop_assert!((ft - te).abs() <= 1e-3 * (1.0 + te.abs()), "{} vs {}", ft, te);
        }
        prop_assert!(f.agrees(&e));
    }
}

// ===========================================================================
// What the generators produce
// ===========================================================================

fn sample<T: std::fmt::Debug>(strategy: &BoxedStrategy<T>, n: usize) -> Vec<T> {
    let mut runner = TestRunner::deterministic();
    (0..n)
        .map(|_| strategy.new_tree(&mut runner).unwrap().current())
        .collect()
}

fn assert_often(
    counts: &BTreeMap<&'static str, usize>,
    total: usize,
    share: f64,
    keys: &[&'static str],
) {
    eprintln!("{counts:?}");
    for k in keys {
        let c = counts.get(k).copied().unwrap_or(0);
        assert!(
            c as f64 >= share * total as f64,
            "{k}: {c} of {total} ({counts:?})"
        );
    }
}

fn tally<T>(items: &[T], key: impl Fn(&T) -> &'static str) -> BTreeMap<&'static str, usize> {
    let mut m = BTreeMap::new();
    for i in items {
        *m.entry(key(i)).or_insert(0) += 1;
    }
    m
}

#[test]
fn generators_hit_every_boundary_kind_often() {
    const N: usize = 2000;

    let slabs = sample(&slab_case(), N);
    let counts = tally(&slabs, |c| match slab::reference(&c.input) {
        None => "miss",
        Some(h) => h.location.name(),
    });
    assert_often(
        &counts,
        N,
        0.02,
        &["miss", "interior", "face", "edge", "corner"],
    );
    let along = tally(&slabs, |c| {
        match (along_a_face(&c.input), slab::reference(&c.input).is_some()) {
            (true, true) => "along a face, hit",
            (true, false) => "along a face, miss",
            _ => "other",
        }
    });
    assert_often(
        &along,
        N,
        0.03,
        &["along a face, hit", "along a face, miss"],
    );

    let tris = sample(&tri_case(), N);
    let counts = tally(&tris, |c| {
        match barycentric::exact_verdict(&c.input).location {
            None => "miss",
            Some(l) => l.name(),
        }
    });
    assert_often(
        &counts,
        N,
        0.03,
        &[
            "miss",
            "interior",
            "edge",
            "vertex",
            "parallel",
            "degenerate",
        ],
    );

    let simple = sample(&with_point(simple_polygon()), N);
    let counts = tally(&simple, |(poly, p, _)| {
        let e = crossing::reference_full(&point_input(poly, *p), Tie::LeftDown);
        let on_vertex_line = poly.v.iter().any(|v| v[1] == p[1]);
        match (
            e.at_vertex,
            e.on_boundary,
            e.counts.crossings % 2 == 1,
            on_vertex_line,
        ) {
            (true, _, _, _) => "vertex",
            (false, true, _, _) => "edge",
            (_, _, true, true) => "inside, on a vertex's horizontal",
            (_, _, false, true) => "outside, on a vertex's horizontal",
            (_, _, true, false) => "inside",
            (_, _, false, false) => "outside",
        }
    });
    assert_often(
        &counts,
        N,
        0.05,
        &[
            "vertex",
            "edge",
            "inside",
            "outside",
            "inside, on a vertex's horizontal",
            "outside, on a vertex's horizontal",
        ],
    );
    // The edge claims are exact for integer polygons: every claimed edge point.
    let claimed = simple.iter().filter(|(_, _, c)| *c == Claim::Edge).count();
    assert!(claimed as f64 >= 0.2 * N as f64, "{claimed}");

    // The generic f32 generators: mostly accepted, and both answers common.
    let g = sample(&generic_slab(), N);
    let counts = tally(&g, |i| match generic_slab_margin(i) {
        None => "rejected",
        Some((true, _)) => "hit",
        Some((false, _)) => "miss",
    });
    assert_often(&counts, N, 0.2, &["hit", "miss"]);
    let g = sample(&generic_tri(), N);
    let counts = tally(&g, |i| match generic_barycentric_margin(i) {
        None => "rejected",
        Some((true, ..)) => "hit",
        Some((false, ..)) => "miss",
    });
    assert_often(&counts, N, 0.2, &["hit", "miss"]);
    let counts = tally(&g, |i| match generic_plucker_margin(i) {
        None => "rejected",
        Some((true, _)) => "hit",
        Some((false, _)) => "miss",
    });
    assert_often(&counts, N, 0.2, &["hit", "miss"]);
    let g = sample(&generic_point_polygon(), N);
    let counts = tally(&g, |i| {
        let p = q2(i.point());
        let poly: Vec<QVec2> = i.polygon().vertices().iter().map(|v| q2(*v)).collect();
        if min_dist2(&p, &poly) <= 1e-6 {
            "rejected"
        } else if crossing::reference(i).winding != 0 {
            "inside"
        } else {
            "outside"
        }
    });
    assert_often(&counts, N, 0.2, &["inside", "outside"]);
    let g = sample(&generic_ray_polygon(), N);
    let counts = tally(&g, |i| match generic_ray_polygon_margin(i) {
        None => "rejected",
        Some(p) if p.t.is_negative() => "plane behind the origin",
        Some(_) if ray_polygon::exact_verdict(i).hit => "hit",
        Some(_) => "miss",
    });
    assert_often(&counts, N, 0.1, &["hit", "miss", "plane behind the origin"]);
}

//! The fast exact arithmetic against the rug reference, over the whole f32
//! range and the whole f64 range: subnormals, ±0, the largest finite
//! values, mixed scales (`1e-300` beside `1e300`), powers of two across the
//! exponent range, single-ulp nudges, ray parameters below the least f64
//! and beyond the largest, and the exact zeros of rays through vertices
//! and edges. Every robust form must give exactly
//! the reference's verdict — hit, location, winding and crossing counts,
//! facing, and `t` (and slab's exit `t`) as the same reduced fraction and
//! the same correctly rounded f32 — under every convention a case can state.
//!
//! The reference and the fast forms use different formulas (Cramer's rule
//! and Plücker lines vs edge functions relative to the ray origin; rational
//! slab ends vs integer cross-multiplication; explicit rational projection
//! vs a degree-5 orientation) over different arithmetic (GMP rationals vs
//! fixed-width integers), so agreement is evidence about both.

use glam::{DVec2, DVec3, Vec2, Vec3};
use proptest::prelude::*;
use rayproof::arith::{Fraction, Real};
use rayproof::geom::{
    Aabb, AabbOf, Interval, IntervalOf, Polygon2, Polygon2Of, Polygon3, Polygon3Of, Ray, RayOf,
    Triangle, TriangleOf,
};
use rayproof::query::{
    Conventions, PointInput, PointInputOf, RobustOf, TriangleInput, TriangleInputOf, crossing,
    ray_polygon, slab, triangle, without_t,
};
use rayproof::{Query, Query64, QueryOf};

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 3000,
        max_global_rejects: 100_000,
        ..ProptestConfig::default()
    }
}

const CONVENTIONS: [Conventions; 3] = rayproof::harness::campaign::CHECKED_CONVENTIONS;

/// Any finite f32: every bit pattern, the extremes, small grid values, and
/// values a few ulps from 1 (so that differences cancel).
fn coord() -> BoxedStrategy<f32> {
    let extremes = prop_oneof![
        Just(f32::MAX),
        Just(-f32::MAX),
        Just(f32::MIN_POSITIVE),
        Just(f32::from_bits(1)),
        Just(-f32::from_bits(1)),
        Just(0.0f32),
        Just(-0.0f32),
        Just(1.0f32),
    ];
    prop_oneof![
        3 => any::<u32>().prop_map(f32::from_bits).prop_filter("finite", |x| x.is_finite()),
        2 => extremes,
        4 => (-8i32..=8).prop_map(|i| i as f32),
        2 => (-64i32..=64, 0u32..=30).prop_map(|(m, e)| m as f32 / (1u32 << e) as f32),
        2 => (-4i32..=4).prop_map(|k| {
            let x = 1.0f32;
            if k >= 0 { (0..k).fold(x, |y, _| y.next_up()) } else { (0..-k).fold(x, |y, _| y.next_down()) }
        }),
    ]
    .boxed()
}

fn v3() -> BoxedStrategy<Vec3> {
    [coord(), coord(), coord()]
        .prop_map(Vec3::from_array)
        .boxed()
}

fn v2() -> BoxedStrategy<Vec2> {
    [coord(), coord()].prop_map(Vec2::from_array).boxed()
}

fn interval() -> BoxedStrategy<Interval> {
    prop_oneof![
        3 => Just(Interval::default()),
        2 => (coord(), coord()).prop_filter_map("ordered", |(a, b)| Interval::new(a.min(b), a.max(b)).ok()),
        1 => coord().prop_filter_map("finite", |a| Interval::new(a, f32::INFINITY).ok()),
    ]
    .boxed()
}

/// A direction: free, or from the origin to an aim point (rounded), with
/// some components forced to zero.
fn direction(origin: Vec3, aim: Vec3, free: Vec3, how: u8) -> Vec3 {
    let mut d = if how & 1 == 0 { aim - origin } else { free };
    for k in 0..3 {
        if how & (2 << k) != 0 {
            d[k] = 0.0;
        }
    }
    d
}

/// Asserts that the registry's fast exact verdict, and its robust verdict,
/// equal the rug reference's under every convention.
fn agree(q: &Query) -> Result<(), TestCaseError> {
    for c in CONVENTIONS {
        let reference = q.reference_with(&c);
        let fast = q.exact_with(&c);
        prop_assert_eq!(&fast, &reference, "{:?} under {:?}", q, c);
        prop_assert_eq!(
            q.robust_with(&c),
            reference.rounded::<f32>(),
            "{:?} under {:?}",
            q,
            c
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn fast_exact_triangles_equal_the_rug_reference_over_the_whole_f32_range(
        v in [v3(), v3(), v3()], origin in v3(), free in v3(), pick in 0usize..6, how in any::<u8>(),
        interval in interval(),
    ) {
        let aim = match pick {
            0..=2 => v[pick],
            3 => (v[0] + v[1]) * 0.5,
            4 => v[0] + (v[2] - v[0]) * 0.25,
            _ => free,
        };
        let Ok(ray) = Ray::new(origin, direction(origin, aim, free, how)) else {
            return Err(TestCaseError::reject("zero direction"));
        };
        let Ok(triangle) = Triangle::new(v[0], v[1], v[2]) else {
            return Err(TestCaseError::reject("non-finite"));
        };
        let input = TriangleInput { ray, interval, triangle };
        agree(&Query::Barycentric(input))?;
        agree(&Query::Plucker(input))?;
    }

    #[test]
    fn fast_exact_slabs_equal_the_rug_reference_over_the_whole_f32_range(
        a in v3(), b in v3(), origin in v3(), free in v3(), corner in any::<u8>(), how in any::<u8>(),
        interval in interval(),
    ) {
        let (min, max) = (a.min(b), a.max(b));
        let aim = Vec3::from_array(std::array::from_fn(|k| {
            if corner & (1 << k) != 0 { max[k] } else { min[k] }
        }));
        let Ok(ray) = Ray::new(origin, direction(origin, aim, free, how)) else {
            return Err(TestCaseError::reject("zero direction"));
        };
        let aabb = Aabb::new(min, max).unwrap();
        agree(&Query::Slab(slab::Input { ray, interval, aabb }))?;
    }

    #[test]
    fn fast_exact_point_in_polygon_equals_the_rug_reference_over_the_whole_f32_range(
        v in proptest::collection::vec(v2(), 3..9), p in v2(), pick in 0usize..12,
    ) {
        // The point: free, a vertex, a vertex level, or an edge midpoint.
        let n = v.len();
        let p = match pick {
            0..=3 => p,
            4..=6 => v[pick % n],
            7..=9 => Vec2::new(p.x, v[pick % n].y),
            _ => (v[0] + v[1]) * 0.5,
        };
        let Ok(polygon) = Polygon2::new(v) else {
            return Err(TestCaseError::reject("non-finite"));
        };
        let Ok(input) = PointInput::new(p, polygon) else {
            return Err(TestCaseError::reject("non-finite point"));
        };
        agree(&Query::Crossing(input.clone()))?;
        agree(&Query::Winding(input))?;
    }

    #[test]
    fn fast_exact_ray_polygon_equals_the_rug_reference_over_the_whole_f32_range(
        v in proptest::collection::vec(v3(), 3..7), origin in v3(), free in v3(), pick in 0usize..8,
        how in any::<u8>(), interval in interval(), flat in any::<bool>(), winding in any::<bool>(),
    ) {
        let mut v = v;
        if flat {
            // A planar polygon in z = v[0].z, for boundary hits.
            let z = v[0].z;
            for p in &mut v {
                p.z = z;
            }
        }
        let aim = match pick {
            0..=2 => v[pick],
            3 | 4 => (v[0] + v[1]) * 0.5,
            _ => free,
        };
        let Ok(ray) = Ray::new(origin, direction(origin, aim, free, how)) else {
            return Err(TestCaseError::reject("zero direction"));
        };
        let Ok(polygon) = Polygon3::new(v) else {
            return Err(TestCaseError::reject("non-finite"));
        };
        let rule = if winding { ray_polygon::Rule::Winding } else { ray_polygon::Rule::Crossing };
        agree(&Query::RayPolygon(ray_polygon::Input { ray, interval, polygon, rule }))?;
    }
}

// f64 inputs over the whole f64 range: the same kernels decide f64 cases
// (check's and judge's `arith: f64`), from the least subnormal to
// `f64::MAX`, `1e-300` beside `1e300` in one query, where the exact stage
// needs up to `Wide<168>` and the f64 filters underflow and overflow.

/// `x · 2^e` correctly rounded (exact where representable; ±∞ on
/// overflow, which the callers filter) for the grid values it scales: in
/// two steps when `2^e` is subnormal, the first (`x · 2^-1022`) exact.
fn scale(x: f64, e: i32) -> f64 {
    if e > 1023 {
        // Beyond 2^1023 (for directions): the rest is another scaling.
        scale(x * f64::from_bits(2046 << 52), e - 1023)
    } else if e >= -1022 {
        x * f64::from_bits(((e + 1023) as u64) << 52)
    } else {
        x * f64::from_bits(1u64 << 52) * f64::from_bits(((e + 1022 + 1023) as u64) << 52)
    }
}

/// `x` moved by `k` ulps (towards +∞ when `k > 0`).
fn nudge(x: f64, k: i32) -> f64 {
    (0..k.unsigned_abs()).fold(x, |y, _| if k > 0 { y.next_up() } else { y.next_down() })
}

/// An exponent for a part of a query: 0 (a grid near 1) or anywhere in the
/// f64 range, its ends included.
fn exponent() -> BoxedStrategy<i32> {
    prop_oneof![
        2 => Just(0),
        4 => -1074i32..=1023,
        1 => prop_oneof![Just(-1074), Just(-1060), Just(-1022), Just(-1000), Just(1000), Just(1020)],
    ]
    .boxed()
}

/// Any finite f64: every bit pattern, the extremes, small grid values,
/// powers of two across the exponent range times small integers, and
/// values a few ulps from those.
fn coord64() -> BoxedStrategy<f64> {
    let least = f64::from_bits(1);
    let extremes = prop_oneof![
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(f64::MIN_POSITIVE),
        Just(least),
        Just(-least),
        Just(0.0f64),
        Just(-0.0f64),
        Just(1e300),
        Just(-1e-300),
    ];
    prop_oneof![
        3 => any::<u64>().prop_map(f64::from_bits).prop_filter("finite", |x| x.is_finite()),
        2 => extremes,
        3 => (-8i32..=8).prop_map(f64::from),
        2 => (-64i32..=64, 0i32..=60).prop_map(|(m, e)| scale(f64::from(m), -e)),
        3 => (-64i32..=64, -1074i32..=1023)
            .prop_map(|(m, e)| scale(f64::from(m), e))
            .prop_filter("finite", |x| x.is_finite()),
        2 => ((-8i32..=8), exponent(), -3i32..=3)
            .prop_map(|(m, e, k)| nudge(scale(f64::from(m), e), k))
            .prop_filter("finite", |x| x.is_finite()),
    ]
    .boxed()
}

/// A point of a query part at scale `2^e`: each coordinate a grid value
/// times `2^e` (so that the part's vertices, edges and faces meet exactly)
/// or, where `free` has its bit, a free [`coord64`] (mixed scales).
fn point64(grid: [i8; 3], free: [f64; 3], e: i32, mask: u8) -> Option<DVec3> {
    let p = DVec3::from_array(std::array::from_fn(|k| {
        if mask & (1 << k) != 0 {
            free[k]
        } else {
            scale(f64::from(grid[k]) / 4.0, e)
        }
    }));
    p.is_finite().then_some(p)
}

/// A direction from `origin` to `aim` (rounded in f64), or free, with
/// components forced to zero and nudged by a few ulps, then scaled by
/// `2^ks` (exactly, unless it overflows or underflows): an aimed ray
/// reaches its aim at `t = 2^-ks`, anywhere in (and beyond) the f64 range.
fn direction64(origin: DVec3, aim: DVec3, free: DVec3, how: u8, ulps: i32, ks: i32) -> DVec3 {
    let mut d = if how & 1 == 0 { aim - origin } else { free };
    d = d.map(|x| scale(x, ks));
    for k in 0..3 {
        if how & (2 << k) != 0 {
            d[k] = 0.0;
        }
        if how & (16 << k) != 0 {
            d[k] = nudge(d[k], ulps);
        }
    }
    d
}

/// The exponent a direction is scaled by ([`direction64`]): none in half
/// the rays, else across the f64 range and up to `2^2100`, so that with a
/// small enough geometry `t = 2^-ks` is subnormal or below the least f64.
fn dir_scale() -> BoxedStrategy<i32> {
    prop_oneof![2 => Just(0), 1 => exponent(), 1 => 1000i32..=2100].boxed()
}

/// How [`direction64`] finishes a direction: exactly aimed (half the
/// rays), aimed and nudged, or anything (free, components zeroed).
fn how64() -> BoxedStrategy<u8> {
    prop_oneof![3 => Just(0u8), 1 => (1u8..8).prop_map(|k| k << 4), 2 => any::<u8>()].boxed()
}

fn interval64() -> BoxedStrategy<IntervalOf<f64>> {
    prop_oneof![
        3 => Just(IntervalOf::<f64>::default()),
        2 => (coord64(), coord64()).prop_filter_map("ordered", |(a, b)| IntervalOf::new(a.min(b), a.max(b)).ok()),
        1 => coord64().prop_filter_map("finite", |a| IntervalOf::new(a, f64::INFINITY).ok()),
        1 => Just(IntervalOf::new(f64::from_bits(1), f64::INFINITY).unwrap()),
    ]
    .boxed()
}

/// The exponents of a query's three parts (the geometry, the origin, a
/// free direction): one for all (so that aimed rays pass exactly through
/// vertices, edges and corners at any scale), or one each (mixed scales).
fn scales() -> BoxedStrategy<[i32; 3]> {
    prop_oneof![
        3 => exponent().prop_map(|e| [e; 3]),
        2 => [exponent(), exponent(), exponent()],
    ]
    .boxed()
}

/// Which coordinates of a query are free [`coord64`]s rather than scaled
/// grid values: none in half the queries, else a random few.
fn free_mask() -> BoxedStrategy<u32> {
    prop_oneof![1 => Just(0u32), 1 => (any::<u32>(), any::<u32>()).prop_map(|(a, b)| a & b & (b >> 7))].boxed()
}

/// Grid points for a part (`i8`s, divided by 4 in [`point64`]).
fn grid3() -> BoxedStrategy<[i8; 3]> {
    [-12i8..=12, -12i8..=12, -12i8..=12].boxed()
}

fn free3() -> BoxedStrategy<[f64; 3]> {
    [coord64(), coord64(), coord64()].boxed()
}

/// The robust form of an f64 query (the f64 filter, then the exact stage),
/// `t` rounded to `P`.
fn robust64<P: Real>(q: &Query64, c: &Conventions) -> RobustOf<P> {
    match q {
        QueryOf::Slab(i) => slab::robust_query::<P>(&slab::Coords::of(i)).unwrap(),
        QueryOf::Barycentric(i) | QueryOf::Plucker(i) => {
            triangle::robust::<P>(&triangle::query_of(i, c.cull)).unwrap()
        }
        QueryOf::RayPolygon(i) => {
            ray_polygon::robust_query::<P, _>(&ray_polygon::query_of(i, *c)).unwrap()
        }
        QueryOf::Crossing(i) => without_t(&crossing::verdict_from_counts(
            &crossing::robust_of(i, c.tie),
            false,
        )),
        QueryOf::Winding(i) => without_t(&crossing::verdict_from_counts(
            &crossing::robust_of(i, c.tie),
            true,
        )),
        QueryOf::Sphere(_) | QueryOf::Plane(_) | QueryOf::ClosestHit(_) => {
            unreachable!("not generated here: their modules' tests cover the f64 range")
        }
    }
}

/// The exact stage alone (no filter) of an f64 query, `t` rounded to `P`,
/// and the exact `t` and `t_exit` as fractions.
fn exact_stage64<P: Real>(
    q: &Query64,
    c: &Conventions,
) -> (RobustOf<P>, Option<Fraction>, Option<Fraction>) {
    match q {
        QueryOf::Slab(i) => {
            let (r, f) = slab::robust_exact::<P>(&slab::Coords::of(i), true).unwrap();
            let (t, t_exit) = f.map_or((None, None), |(a, b)| (Some(a), Some(b)));
            (r, t, t_exit)
        }
        QueryOf::Barycentric(i) | QueryOf::Plucker(i) => {
            let (r, t) = triangle::robust_exact::<P>(&triangle::query_of(i, c.cull), true).unwrap();
            (r, t, None)
        }
        QueryOf::RayPolygon(i) => {
            let (r, t) =
                ray_polygon::robust_exact::<P, _>(&ray_polygon::query_of(i, *c), true).unwrap();
            (r, t, None)
        }
        QueryOf::Crossing(_) | QueryOf::Winding(_) => (robust64::<P>(q, c), None, None),
        QueryOf::Sphere(_) | QueryOf::Plane(_) | QueryOf::ClosestHit(_) => {
            unreachable!("not generated here: their modules' tests cover the f64 range")
        }
    }
}

/// Asserts that every fast form of an f64 query equals the rug reference
/// under every convention: the exact verdict (with `t`, `t_exit` as
/// fractions; the open `tmin` included), the robust form and the exact stage alone with `t` rounded
/// to f64 and to f32 (one rounding of the exact value, no double rounding
/// through f64).
fn agree64(q: &Query64) -> Result<(), TestCaseError> {
    for c in CONVENTIONS {
        prop_assert_eq!(
            &q.exact_with(&c),
            &q.reference_with(&c),
            "{:?} under {:?}",
            q,
            c
        );
        // The stages below decide the closed interval (`cull` and `tie`
        // are theirs; an open `tmin` is applied above them, by
        // `exact_with`, checked just now).
        let c = Conventions {
            tmin_open: false,
            ..c
        };
        let reference = q.reference_with(&c);
        prop_assert_eq!(
            robust64::<f64>(q, &c),
            reference.rounded::<f64>(),
            "{:?} under {:?}",
            q,
            c
        );
        prop_assert_eq!(
            robust64::<f32>(q, &c),
            reference.rounded::<f32>(),
            "{:?} under {:?}",
            q,
            c
        );
        let (r, t, t_exit) = exact_stage64::<f64>(q, &c);
        prop_assert_eq!(r, reference.rounded::<f64>(), "{:?} under {:?}", q, c);
        if !q.planar() {
            prop_assert_eq!(&t, &reference.t, "{:?} under {:?}", q, c);
        }
        if let QueryOf::Slab(_) = q {
            prop_assert_eq!(&t_exit, &reference.t_exit, "{:?} under {:?}", q, c);
        }
        prop_assert_eq!(exact_stage64::<f32>(q, &c).0, reference.rounded::<f32>());
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 4000, ..config() })]

    #[test]
    fn fast_exact_f64_triangles_equal_the_rug_reference_over_the_whole_f64_range(
        grid in [grid3(), grid3(), grid3()], free in [free3(), free3(), free3()], mask in free_mask(),
        e in scales(), og in grid3(), of in free3(), df in free3(),
        pick in 0usize..6, how in how64(), ulps in -3i32..=3, ks in dir_scale(), interval in interval64(),
    ) {
        // Vertices at one scale (some coordinates free), the origin at
        // another, the direction aimed (or free at a third).
        let v: Vec<DVec3> = (0..3)
            .filter_map(|k| point64(grid[k], free[k], e[0], (mask >> (3 * k)) as u8 & 7))
            .collect();
        let origin = point64(og, of, e[1], (mask >> 9) as u8 & 7);
        let (Some(origin), &[a, b, c]) = (origin, &v[..]) else {
            return Err(TestCaseError::reject("overflow"));
        };
        let aim = match pick {
            0..=2 => v[pick],
            3 => (a + b) * 0.5,
            4 => a + (c - a) * 0.25,
            _ => DVec3::from_array(df),
        };
        let free_dir = DVec3::from_array(df) * scale(1.0, e[2]);
        let Ok(ray) = RayOf::<f64>::new(origin, direction64(origin, aim, free_dir, how, ulps, ks)) else {
            return Err(TestCaseError::reject("zero or non-finite direction"));
        };
        let Ok(triangle) = TriangleOf::<f64>::new(a, b, c) else {
            return Err(TestCaseError::reject("non-finite"));
        };
        let input = TriangleInputOf::<f64> { ray, interval, triangle };
        agree64(&Query64::Barycentric(input))?;
        agree64(&Query64::Plucker(input))?;
    }

    #[test]
    fn fast_exact_f64_slabs_equal_the_rug_reference_over_the_whole_f64_range(
        ga in grid3(), gb in grid3(), fa in free3(), fb in free3(), mask in free_mask(),
        e in scales(), og in grid3(), of in free3(), df in free3(),
        corner in any::<u8>(), how in how64(), ulps in -3i32..=3, ks in dir_scale(), interval in interval64(),
    ) {
        let (Some(a), Some(b), Some(origin)) = (
            point64(ga, fa, e[0], mask as u8 & 7),
            point64(gb, fb, e[0], (mask >> 3) as u8 & 7),
            point64(og, of, e[1], (mask >> 6) as u8 & 7),
        ) else {
            return Err(TestCaseError::reject("overflow"));
        };
        let (min, max) = (a.min(b), a.max(b));
        let aim = DVec3::from_array(std::array::from_fn(|k| {
            if corner & (1 << k) != 0 { max[k] } else { min[k] }
        }));
        let free_dir = DVec3::from_array(df) * scale(1.0, e[2]);
        let Ok(ray) = RayOf::<f64>::new(origin, direction64(origin, aim, free_dir, how, ulps, ks)) else {
            return Err(TestCaseError::reject("zero or non-finite direction"));
        };
        let aabb = AabbOf::<f64>::new(min, max).unwrap();
        agree64(&Query64::Slab(slab::InputOf { ray, interval, aabb }))?;
    }

    #[test]
    fn fast_exact_f64_point_in_polygon_equals_the_rug_reference_over_the_whole_f64_range(
        grid in proptest::collection::vec(grid3(), 3..9), free in proptest::collection::vec(free3(), 9),
        mask in free_mask(), e in scales(), pg in grid3(), pf in free3(), pick in 0usize..12,
    ) {
        let n = grid.len();
        let v: Vec<DVec2> = (0..n)
            .filter_map(|k| point64(grid[k], free[k], e[0], ((mask >> (2 * k)) & 3) as u8))
            .map(|p| p.truncate())
            .collect();
        let Some(p) = point64(pg, pf, e[1], (mask >> 28) as u8 & 3) else {
            return Err(TestCaseError::reject("overflow"));
        };
        if v.len() < n {
            return Err(TestCaseError::reject("overflow"));
        }
        // The point: free, a vertex, a vertex level, or an edge midpoint.
        let p = match pick {
            0..=3 => p.truncate(),
            4..=6 => v[pick % n],
            7..=9 => DVec2::new(p.x, v[pick % n].y),
            _ => (v[0] + v[1]) * 0.5,
        };
        let (Ok(polygon), true) = (Polygon2Of::<f64>::new(v), p.is_finite()) else {
            return Err(TestCaseError::reject("non-finite"));
        };
        let input = PointInputOf::<f64>::new(p, polygon).unwrap();
        agree64(&Query64::Crossing(input.clone()))?;
        agree64(&Query64::Winding(input))?;
    }

    #[test]
    fn fast_exact_f64_ray_polygon_equals_the_rug_reference_over_the_whole_f64_range(
        grid in proptest::collection::vec(grid3(), 3..7), free in proptest::collection::vec(free3(), 7),
        mask in free_mask(), e in scales(), og in grid3(), of in free3(),
        df in free3(), pick in 0usize..8, how in how64(), ulps in -3i32..=3, ks in dir_scale(),
        interval in interval64(), flat in any::<bool>(), winding in any::<bool>(),
    ) {
        let n = grid.len();
        let mut v: Vec<DVec3> = (0..n)
            .filter_map(|k| point64(grid[k], free[k], e[0], ((mask >> (3 * k)) & 7) as u8))
            .collect();
        let Some(origin) = point64(og, of, e[1], (mask >> 21) as u8 & 7) else {
            return Err(TestCaseError::reject("overflow"));
        };
        if v.len() < n {
            return Err(TestCaseError::reject("overflow"));
        }
        if flat {
            // A planar polygon in z = v[0].z, for boundary hits.
            let z = v[0].z;
            for p in &mut v {
                p.z = z;
            }
        }
        let aim = match pick {
            0..=2 => v[pick],
            3 | 4 => (v[0] + v[1]) * 0.5,
            _ => DVec3::from_array(df),
        };
        let free_dir = DVec3::from_array(df) * scale(1.0, e[2]);
        let Ok(ray) = RayOf::<f64>::new(origin, direction64(origin, aim, free_dir, how, ulps, ks)) else {
            return Err(TestCaseError::reject("zero or non-finite direction"));
        };
        let Ok(polygon) = Polygon3Of::<f64>::new(v) else {
            return Err(TestCaseError::reject("non-finite"));
        };
        let rule = if winding { ray_polygon::Rule::Winding } else { ray_polygon::Rule::Crossing };
        agree64(&Query64::RayPolygon(ray_polygon::InputOf { ray, interval, polygon, rule }))?;
    }
}

/// Found by the f64 inputs of the `barycentric` and `plucker` fuzz targets
/// (issue 16): a subnormal direction against vertices near 2^350. The
/// filter's bound `E · |D| · M²`, multiplied in that order, underflowed to
/// 0 and certified the sign of `D · n`: a front face called back (so a
/// culled miss), and a face exactly parallel to the ray called back.
#[test]
fn a_subnormal_direction_against_huge_vertices_keeps_its_exact_face_and_parallel_verdicts() {
    use rayproof::query::Location;
    let tri = |d: [f64; 3], v: [[f64; 3]; 3]| TriangleInputOf::<f64> {
        ray: RayOf::<f64>::new(DVec3::ZERO, DVec3::from(d)).unwrap(),
        interval: IntervalOf::<f64>::default(),
        triangle: TriangleOf::<f64>::new(v[0].into(), v[1].into(), v[2].into()).unwrap(),
    };
    let front = tri(
        [3.5e-323, 1.40394e-319, 1.151e-319],
        [
            [
                1.559564448038407e103,
                6.3644586593724484e106,
                5.217709351377413e106,
            ],
            [
                6.8804958479702145e106,
                -4.920700624228989e81,
                -4.920700624228989e81,
            ],
            [-4.920700624228989e81, 0.0, 0.0],
        ],
    );
    let parallel = tri(
        [-5.20096977e-316, -1.6909867e-316, -5.20096977e-316],
        [
            [
                -2.3577524131536684e110,
                -7.66573960380299e109,
                -2.3577524131536684e110,
            ],
            [-2.3577524131536684e110, -2.3577524131536684e110, 0.0],
            [0.0, 0.0, 0.0],
        ],
    );
    for q in [
        Query64::Barycentric(front),
        Query64::Plucker(front),
        Query64::Barycentric(parallel),
        Query64::Plucker(parallel),
    ] {
        agree64(&q).unwrap_or_else(|e| panic!("{e}"));
    }
    let v = Query64::Plucker(parallel).exact_with(&Conventions::default());
    assert_eq!(v.location, Some(Location::Parallel), "{v:?}");
}

/// The claim of `arith::scaled`'s table: queries spanning the whole f64
/// range (the least subnormal and `f64::MAX` in one query, and the issue's
/// `1e-300` beside `1e300`) need the widest types, and every test decides
/// them exactly, equal to the rug reference.
#[test]
fn the_extremes_of_the_f64_range_are_decided_exactly_by_every_test() {
    let least = f64::from_bits(1);
    let huge = f64::MAX;
    let ray = |o: DVec3, d: DVec3| RayOf::<f64>::new(o, d).unwrap();
    let all = IntervalOf::<f64>::default();
    let check = |q: Query64, hit: bool| {
        agree64(&q).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(q.exact_with(&Conventions::default()).hit, hit, "{q:?}");
    };
    // A triangle from the least subnormal to MAX, hit at a vertex by a ray
    // from a subnormal origin (3w + 8 = 6302 bits).
    let tri = TriangleOf::<f64>::new(
        DVec3::new(huge, 0.0, 0.0),
        DVec3::new(0.0, huge, 0.0),
        DVec3::new(least, least, 0.0),
    )
    .unwrap();
    let input = TriangleInputOf::<f64> {
        ray: ray(DVec3::new(least, least, -huge), DVec3::new(0.0, 0.0, huge)),
        interval: all,
        triangle: tri,
    };
    check(Query64::Barycentric(input), true);
    check(Query64::Plucker(input), true);
    // The slab (w ≈ 2000: 2w + 4 ≈ 4000 bits), and one from the
    // least subnormal to MAX entering at a corner.
    let slab_input = |o: DVec3, d: DVec3, min: DVec3, max: DVec3| slab::InputOf::<f64> {
        ray: ray(o, d),
        interval: all,
        aabb: AabbOf::new(min, max).unwrap(),
    };
    check(
        Query64::Slab(slab_input(
            DVec3::new(0.0, 1e300, 0.0),
            DVec3::new(0.0, -1e-300, 0.0),
            DVec3::new(-1.0, 0.0, -1.0),
            DVec3::ONE,
        )),
        true,
    );
    check(
        Query64::Slab(slab_input(
            DVec3::splat(-huge),
            DVec3::splat(least),
            DVec3::splat(least),
            DVec3::splat(huge),
        )),
        true,
    );
    // A point in a polygon spanning the range, on its edge and just off it.
    let poly = Polygon2Of::<f64>::new(vec![
        DVec2::new(-huge, -huge),
        DVec2::new(huge, -least),
        DVec2::new(least, huge),
    ])
    .unwrap();
    for (p, inside) in [
        (DVec2::new(least, least), true),
        (DVec2::new(huge, huge), false),
    ] {
        let input = PointInputOf::<f64>::new(p, poly.clone()).unwrap();
        check(Query64::Crossing(input.clone()), inside);
        check(Query64::Winding(input), inside);
    }
    // A polygon from the least subnormal to MAX (5w + L + 8 = 10563 bits
    // at the most; here 10500 or so), hit in its plane at a t below the
    // least f64.
    let polygon = Polygon3Of::<f64>::new(vec![
        DVec3::new(-huge, -huge, least),
        DVec3::new(huge, -huge, least),
        DVec3::new(huge, huge, least),
        DVec3::new(-huge, huge, least),
    ])
    .unwrap();
    let input = ray_polygon::InputOf::<f64> {
        ray: ray(DVec3::new(least, 0.0, 0.0), DVec3::new(0.0, 0.0, huge)),
        interval: all,
        polygon,
        rule: ray_polygon::Rule::Winding,
    };
    let q = Query64::RayPolygon(input);
    check(q.clone(), true);
    let t = q.exact_with(&Conventions::default()).t.unwrap();
    assert_eq!(t.round::<f64>(), 0.0);
    assert!(t > Fraction::from_int(0));
}

/// The claim of the module doc: at the extremes of the f32 range the exact
/// stage needs `Wide<16>`, and still decides exactly.
#[test]
fn the_extremes_of_the_f32_range_are_decided_exactly() {
    let tiny = f32::from_bits(1);
    let huge = f32::MAX;
    // A triangle spanning the whole range, hit at a vertex by a ray from a subnormal origin.
    let triangle = Triangle::new(
        Vec3::new(huge, 0.0, 0.0),
        Vec3::new(0.0, huge, 0.0),
        Vec3::new(tiny, tiny, 0.0),
    )
    .unwrap();
    let ray = Ray::new(Vec3::new(tiny, tiny, -huge), Vec3::new(0.0, 0.0, huge)).unwrap();
    let input = TriangleInput {
        ray,
        interval: Interval::default(),
        triangle,
    };
    let q = Query::Barycentric(input);
    let e = q.exact();
    assert!(e.hit);
    assert_eq!(e.location, Some(rayproof::query::Location::Vertex));
    assert_eq!(e, q.reference());
    assert_eq!(q.robust().t, Some(1.0));
}

// Sphere and plane: the fast exact stage (integer quadratic-root
// comparisons, BigInt past 2048 bits) against the rug reference (surds),
// over the whole f32 range and the whole f64 range.

use rayproof::geom::{Plane, PlaneOf, Sphere, SphereOf};
use rayproof::query::{plane, sphere};

/// Any finite f64: every exponent (subnormals and 2^1023 included), grid
/// values and zero.
fn any64() -> BoxedStrategy<f64> {
    prop_oneof![
        3 => any::<u64>().prop_map(f64::from_bits).prop_filter("finite", |x| x.is_finite()),
        2 => (any::<i32>(), -1074i32..1000).prop_map(|(m, e)| f64::from(m >> 8) * 2f64.powi(e)),
        2 => (-8i32..=8).prop_map(f64::from),
        1 => Just(0.0f64),
    ]
    .boxed()
}

fn a3() -> BoxedStrategy<DVec3> {
    [any64(), any64(), any64()]
        .prop_map(DVec3::from_array)
        .boxed()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..config() })]

    #[test]
    fn fast_exact_spheres_equal_the_rug_reference_over_the_whole_f32_range(
        c in v3(), r in coord(), origin in v3(), aim in v3(), grazing in any::<bool>(), interval in interval(),
    ) {
        let Ok(sphere_) = Sphere::new(c, r.abs()) else {
            return Err(TestCaseError::reject("invalid"));
        };
        // Grazing rays: aimed at a point at distance r from the centre.
        let aim = if grazing { c + Vec3::new(r.abs(), 0.0, 0.0) } else { aim };
        let Ok(ray) = Ray::new(origin, aim - origin) else {
            return Err(TestCaseError::reject("zero direction"));
        };
        agree(&Query::Sphere(sphere::Input { ray, interval, sphere: sphere_ }))?;
    }

    #[test]
    fn fast_exact_planes_equal_the_rug_reference_over_the_whole_f32_range(
        n in v3(), offset in coord(), origin in v3(), d in v3(), interval in interval(),
    ) {
        let (Ok(p), Ok(ray)) = (Plane::new(n, offset), Ray::new(origin, d)) else {
            return Err(TestCaseError::reject("invalid"));
        };
        agree(&Query::Plane(plane::Input { ray, interval, plane: p }))?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..config() })]

    #[test]
    fn fast_exact_f64_spheres_equal_the_rug_reference_over_the_whole_f64_range(
        c in a3(), r in any64(), origin in a3(), aim in a3(), grazing in any::<bool>(),
    ) {
        let Ok(s) = SphereOf::<f64>::new(c, r.abs()) else {
            return Err(TestCaseError::reject("invalid"));
        };
        let aim = if grazing { c + DVec3::new(r.abs(), 0.0, 0.0) } else { aim };
        let Ok(ray) = RayOf::<f64>::new(origin, aim - origin) else {
            return Err(TestCaseError::reject("zero or non-finite direction"));
        };
        let q = rayproof::Query64::Sphere(sphere::InputOf { ray, interval: IntervalOf::default(), sphere: s });
        for c in CONVENTIONS {
            prop_assert_eq!(q.exact_with(&c), q.reference_with(&c), "{:?}", q);
        }
    }

    #[test]
    fn fast_exact_f64_planes_equal_the_rug_reference_over_the_whole_f64_range(
        n in a3(), offset in any64(), origin in a3(), d in a3(),
    ) {
        let (Ok(p), Ok(ray)) = (PlaneOf::<f64>::new(n, offset), RayOf::<f64>::new(origin, d)) else {
            return Err(TestCaseError::reject("invalid"));
        };
        let q = rayproof::Query64::Plane(plane::InputOf { ray, interval: IntervalOf::default(), plane: p });
        for c in CONVENTIONS {
            prop_assert_eq!(q.exact_with(&c), q.reference_with(&c), "{:?}", q);
        }
    }
}

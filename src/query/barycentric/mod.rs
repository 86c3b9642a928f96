//! Ray versus triangle by barycentric coordinates and Cramer's rule.
//!
//! # What it decides
//!
//! Solve `R + tD = a + β(b − a) + γ(c − a)`, i.e. the 3×3 system
//! `[a−b | a−c | D] (β, γ, t)ᵀ = a − R`, by Cramer's rule (slides 44–46):
//! `β = |a−R, a−c, D| / |A|`, `γ = |a−b, a−R, D| / |A|`,
//! `t = |a−b, a−c, a−R| / |A|`. The triangle is **closed**: the ray hits
//! iff `|A| ≠ 0`, `β ≥ 0`, `γ ≥ 0`, `β + γ ≤ 1` and `tmin ≤ t ≤ tmax`.
//! `|A| = 0` is a miss, located `degenerate` when the triangle has zero area
//! and `parallel` otherwise (the ray is parallel to the plane, or lies in
//! it: a ray coplanar with a triangle never hits it).
//!
//! `exact.location` of a hit counts the barycentric coordinates
//! `β, γ, α = 1 − β − γ` that are exactly zero: none `interior`, one `edge`,
//! two `vertex`.
//!
//! # The forms
//!
//! * `textbook` ([`textbook`]): Cramer's rule in f32, as the slides write it.
//! * `textbook_f64` ([`textbook_f64`]): the same formula (written once,
//!   [`textbook_of`], over [`Real`]) computed in f64 on the f32 inputs
//!   converted exactly, as most CPU renderers compute. Its bound is the one
//!   below with `u = 2^-53` ([`textbook_f64_certified`]): about `2^29`
//!   times narrower, so it errs only for rays within about `2^-50`
//!   (relative) of an edge, and never on f32 inputs through the subnormal
//!   or overflow ranges (a degree-3 product of f32 values always lies in
//!   the normal f64 range). Rays exactly through an edge or vertex still
//!   depend on the rounding of the determinants: its answer there is not
//!   certified.
//! * `moller_trumbore` ([`moller_trumbore`]): T. Möller and B. Trumbore,
//!   "Fast, minimum storage ray/triangle intersection", *Journal of
//!   Graphics Tools* 2(1), 1997, the two-sided code of the paper in f32:
//!   the same system with edges from `v0` (`edge1 = v1 − v0`,
//!   `edge2 = v2 − v0`, `pvec = D × edge2`, `det = edge1 · pvec`,
//!   `u = (tvec · pvec) · (1/det)`, `qvec = tvec × edge1`,
//!   `v = (D · qvec) · (1/det)`, `t = (edge2 · qvec) · (1/det)`), misses
//!   `u < 0 || u > 1`, `v < 0 || u + v > 1`, and a hit returned only for
//!   `t` in `[tmin, tmax]`. Its `EPSILON = 0.000001` test
//!   (`det > −EPSILON && det < EPSILON` → miss) is an *absolute* threshold
//!   on `det = D · (edge2 × edge1)`, which scales with `|D|` times twice
//!   the area seen along `D`: a triangle with edges of about `1e-3` seen
//!   along a unit direction, or any triangle seen at a grazing angle, is
//!   missed whatever the ray. That is a different statement from the
//!   closed triangle, not an error bound. Bound ([`moller_trumbore_certified`]):
//!   `det` and the three numerators are triple products of differences,
//!   enclosed as the textbook determinants are; each quotient takes two
//!   more roundings (the reciprocal, the product), `u + v` one more. It is
//!   not watertight: the edge tests of two triangles sharing an edge are
//!   different roundings of different expressions (the campaign finds
//!   holes in `mesh_edge` and `mesh_fan`).
//! * `watertight` ([`watertight`]): S. Woop, C. Benthin and I. Wald,
//!   "Watertight Ray/Triangle Intersection", *Journal of Computer Graphics
//!   Techniques* 2(1), 2013, two-sided, in f32 with the paper's f64
//!   fallback. The vertices are taken relative to `R` and sheared so that
//!   the ray becomes the `+z` axis ([`Shear`]: `kz` the dominant axis of
//!   `|D|`, `kx`, `ky` the next two, swapped when `D[kz] < 0`;
//!   `Sx = D[kx]/D[kz]`, `Sy = D[ky]/D[kz]`, `Sz = 1/D[kz]`;
//!   `Ax = A[kx] − Sx·A[kz]`, `Ay = A[ky] − Sy·A[kz]`, …); the scaled
//!   barycentrics are the 2D edge functions `U = Cx·By − Cy·Bx`,
//!   `V = Ax·Cy − Ay·Cx`, `W = Bx·Ay − By·Ax`, recomputed in f64 (whose
//!   products of two f32 are exact) when any is exactly 0; mixed signs
//!   miss, `det = U + V + W = 0` misses, `T = U·Az + V·Bz + W·Cz` with
//!   `Az = Sz·A[kz]` is compared, with `det`'s sign flipped into both
//!   (the paper's `xorf` trick), against `|det|·tmin` and `|det|·tmax`, and
//!   `t = T / det` (the paper multiplies by `1/det`: one more rounding).
//!
//!   *Watertight where the ray crosses a closed mesh.* A sheared vertex
//!   depends only on the vertex and the ray, not on the triangle, so two
//!   triangles sharing an edge compute its edge function from the same two
//!   f32 points, with exactly opposite signs (`fl(p·q − r·s)` is
//!   `−fl(r·s − p·q)`), and exactly when it is 0 (the fallback). Their
//!   edge decisions are therefore exact and complementary for the ray's
//!   rounded, sheared copy of the mesh: a ray crossing the surface through
//!   a shared edge or vertex hits at least one of the triangles. The
//!   campaign finds no hole in `mesh_fan` and none among the `mesh_edge`
//!   pairs facing the ray the same way.
//!
//!   *Where it still differs from the closed exact triangle.* (1) The
//!   sheared vertices are rounded: a ray exactly through a shared edge
//!   usually hits one triangle, not both (the `1 hit` column of the
//!   watertightness table); both only when the rounded origin lies on the
//!   rounded edge. (2) Single-edge rays: an edge or vertex that no other
//!   triangle completes (a border, or a silhouette, where both faces lie
//!   on one side of the edge as the ray sees them) is decided either way
//!   for a ray exactly through it, and a few ulps (of the sheared
//!   coordinates) from it; at a silhouette edge the ray may miss both
//!   faces (57 of the 141 silhouette pairs in the campaign's `mesh_edge`).
//!   (3) Grazes and interval ends: `det` and `T` are rounded, so a ray
//!   nearly in the plane, or a hit within a few ulps of `tmin` or `tmax`,
//!   may be decided either way, and `t` may lie an ulp outside the interval
//!   the `T` test accepted. (4) There is no epsilon: a tiny or grazing
//!   triangle is hit. (5) Overflow and underflow: with sheared coordinates
//!   beyond about `1e19` a product overflows, NaN passes every test, and
//!   the form reports a hit at `t = NaN`, as the paper's code does; below
//!   about `1e-19` the products underflow, and the fallback's exact f64
//!   values round to 0 or a subnormal when cast back to f32, so the signs
//!   are lost (the campaign's `huge_tiny` disagreements, 59%). Bound
//!   ([`watertight_certified`]): interval arithmetic through every step
//!   of the computation (see its doc).
//!
//! # Error bound of the textbook forms
//!
//! Each determinant is a triple product of differences of inputs: with `M`
//! the largest magnitude of the difference vectors, every f32 determinant is
//! within about `8 · 2^-24 · M³` of its exact value (three roundings in the
//! differences, two in each product, two in the sums). A sign error in
//! `β`, `γ` or `α` therefore needs the exact value within that absolute
//! bound of zero, i.e. the ray passes within about `8 · 2^-24 · M³ / |A|`
//! (in barycentric units) of an edge. The harness records every
//! disagreement with its exact barycentric margin.
//!
//! ```
//! use rayproof::geom::{Interval, Ray, Triangle};
//! use rayproof::query::{barycentric, TriangleInput, Location};
//! use glam::Vec3;
//! let input = TriangleInput {
//!     ray: Ray::new(Vec3::new(0.2, 0.2, -1.0), Vec3::Z).unwrap(),
//!     interval: Interval::default(),
//!     triangle: Triangle::new(Vec3::ZERO, Vec3::X, Vec3::Y).unwrap(),
//! };
//! // The robust form: the exact decision, t correctly rounded.
//! let hit = barycentric::robust(&input);
//! assert!(hit.hit);
//! assert_eq!(hit.t, Some(1.0));
//! assert_eq!(hit.location, Some(Location::Interior));
//! assert_eq!(barycentric::textbook(&input), Some(1.0));
//! ```

use super::{Answer, Conventions, Cull, ExactVerdict, Form, Test, TriangleInput, TriangleInputOf};
#[cfg(feature = "rug")]
use super::{Location, in_interval};
#[cfg(feature = "rug")]
use crate::arith::Fraction;
use crate::arith::Precision;
use crate::arith::real::v3_f64;
use crate::arith::{Real, Vec3Like};
use crate::bound::{
    Range, UNDERFLOW, all, cross_products_normal_of, gamma32, permanent3, sum_of_products_of,
};
#[cfg(feature = "rug")]
use crate::exact::{ZVec3, cross3i, dot3i, dyadic_integers, interval_of, sub3i};
use glam::Vec3;
#[cfg(feature = "rug")]
use rug::{Integer, Rational};

/// The solution of the system, or why there is none.
#[derive(Debug, Clone, PartialEq)]
pub enum Solve<T> {
    /// `|A| ≠ 0`: the unique solution.
    Solved {
        /// `|A| = det[a−b, a−c, D]` (`= D · n`, negative on the front face).
        det: T,
        /// Weight of `b`.
        beta: T,
        /// Weight of `c`.
        gamma: T,
        /// Ray parameter.
        t: T,
    },
    /// `|A| = 0` with a non-degenerate triangle.
    Parallel,
    /// The triangle has zero area.
    Degenerate,
}

/// An exact hit.
#[derive(Debug, Clone, PartialEq)]
#[cfg(feature = "rug")]
pub struct ExactHit {
    /// The ray parameter.
    pub t: Rational,
    /// Weight of `b`.
    pub beta: Rational,
    /// Weight of `c`.
    pub gamma: Rational,
    /// Interior, edge or vertex.
    pub location: Location,
}

/// `u · (v × w)`: the determinant of the columns `u, v, w`.
#[cfg(feature = "rug")]
fn det(u: &ZVec3, v: &ZVec3, w: &ZVec3) -> Integer {
    dot3i(u, &cross3i(v, w))
}

/// Solves the system exactly (the rug reference), by Cramer's rule. The
/// coordinates are dyadic, so divided by a common power of two `2^e` they
/// are integers: the four determinants are integers (scaled by `2^-3e`,
/// which cancels in each quotient), and only the quotients are rationals.
#[cfg(feature = "rug")]
pub fn reference_solve<F: Real>(input: &TriangleInputOf<F>) -> Solve<Rational> {
    let [a, b, c] = input
        .triangle
        .vertices()
        .map(|v| crate::arith::real::v3_f64::<F>(v));
    let o = crate::arith::real::v3_f64::<F>(input.ray.origin());
    let d = crate::arith::real::v3_f64::<F>(input.ray.dir());
    let (x, e) = dyadic_integers([
        a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2], o[0], o[1], o[2], d[0], d[1], d[2],
    ]);
    let [a0, a1, a2, b0, b1, b2, c0, c1, c2, o0, o1, o2, d0, d1, d2] = x;
    let (a, b, c) = ([a0, a1, a2], [b0, b1, b2], [c0, c1, c2]);
    let (o, d) = ([o0, o1, o2], [d0, d1, d2]);
    let ab = sub3i(&a, &b);
    let ac = sub3i(&a, &c);
    let ao = sub3i(&a, &o);
    let ac_x_d = cross3i(&ac, &d);
    let det_a = dot3i(&ab, &ac_x_d);
    if det_a.is_zero() {
        return if cross3i(&ab, &ac).iter().all(|x| x.is_zero()) {
            Solve::Degenerate
        } else {
            Solve::Parallel
        };
    }
    let beta = Rational::from((dot3i(&ao, &ac_x_d), det_a.clone()));
    let gamma = Rational::from((det(&ab, &ao, &d), det_a.clone()));
    let t = Rational::from((det(&ab, &ac, &ao), det_a.clone()));
    let mut det_a = Rational::from(det_a);
    if e >= 0 {
        det_a <<= (3 * e) as u32;
    } else {
        det_a >>= (-3 * e) as u32;
    }
    Solve::Solved {
        det: det_a,
        beta,
        gamma,
        t,
    }
}

/// The location of the plane point with barycentrics `beta, gamma`, when it
/// is in the closed triangle.
#[cfg(feature = "rug")]
pub fn location(beta: &Rational, gamma: &Rational) -> Option<Location> {
    let alpha = Rational::from(1) - beta - gamma;
    if beta.is_negative() || gamma.is_negative() || alpha.is_negative() {
        return None;
    }
    let zeros = [beta, gamma, &alpha].iter().filter(|x| x.is_zero()).count();
    Some(match zeros {
        0 => Location::Interior,
        1 => Location::Edge,
        _ => Location::Vertex,
    })
}

/// The exact test (the rug reference): the hit, or `None` for a miss.
#[cfg(feature = "rug")]
pub fn reference<F: Real>(input: &TriangleInputOf<F>) -> Option<ExactHit> {
    decide(reference_solve(input), input)
}

#[cfg(feature = "rug")]
fn decide<F: Real>(solve: Solve<Rational>, input: &TriangleInputOf<F>) -> Option<ExactHit> {
    let Solve::Solved { beta, gamma, t, .. } = solve else {
        return None;
    };
    let location = location(&beta, &gamma)?;
    let (tmin, tmax) = interval_of(&input.interval);
    in_interval(&t, &tmin, &tmax).then_some(ExactHit {
        t,
        beta,
        gamma,
        location,
    })
}

/// The columns `a−b, a−c, a−R, D` and determinants
/// `|A|, |a−R, a−c, D|, |a−b, a−R, D|, |a−b, a−c, a−R|`, in precision `F`.
struct Dets<F: Real> {
    ab: F::V3,
    ac: F::V3,
    ao: F::V3,
    d: F::V3,
    det: [F; 4],
}

fn dets<F: Real>(input: &TriangleInputOf<F>) -> Dets<F> {
    let [a, b, c] = input.triangle.vertices();
    let (o, d) = (input.ray.origin(), input.ray.dir());
    let (ab, ac, ao) = (a - b, a - c, a - o);
    let det3 = |u: F::V3, v: F::V3, w: F::V3| u.dot(v.cross(w));
    Dets {
        ab,
        ac,
        ao,
        d,
        det: [
            det3(ab, ac, d),
            det3(ao, ac, d),
            det3(ab, ao, d),
            det3(ab, ac, ao),
        ],
    }
}

/// Solves the system in precision `F` by Cramer's rule, as the slides
/// write it.
pub fn solve<F: Real>(input: &TriangleInputOf<F>) -> Solve<F> {
    let Dets { ab, ac, det, .. } = dets(input);
    let det_a = det[0];
    if det_a == F::ZERO {
        return if ab.cross(ac) == F::V3::ZERO {
            Solve::Degenerate
        } else {
            Solve::Parallel
        };
    }
    Solve::Solved {
        det: det_a,
        beta: det[1] / det_a,
        gamma: det[2] / det_a,
        t: det[3] / det_a,
    }
}

/// Solves the system in f32 by Cramer's rule, as the slides write it.
pub fn f32_solve(input: &TriangleInput) -> Solve<f32> {
    solve(input)
}

/// The enclosure of the true determinant `u · (v × w)` computed in
/// precision `F` as `u.dot(v.cross(w))` from columns that carry
/// `input_roundings` roundings per term (one per column formed as a
/// difference of inputs).
///
/// Each of the six terms `uᵢ vⱼ wₖ` goes through the column roundings, the
/// product and difference of the cross product (2), and the product and
/// the two sums of the dot product (3): `γ(5 + input_roundings)` times the
/// permanent. A partial product `vⱼ wₖ` in the subnormal range could carry
/// an underflow error that the later product amplifies, so that case is
/// left uncertain.
pub(crate) fn det3_range<F: Real>(
    u: F::V3,
    v: F::V3,
    w: F::V3,
    computed: F,
    input_roundings: u32,
) -> Option<Range> {
    let (u, v, w) = (v3_f64::<F>(u), v3_f64::<F>(v), v3_f64::<F>(w));
    if !cross_products_normal_of::<F>(v, w) {
        return None;
    }
    sum_of_products_of::<F>(computed, permanent3(u, v, w), 5 + input_roundings, 12)
}

/// Whether the textbook form's answer in precision `F` is guaranteed by
/// its error bound (module doc): every determinant enclosed by
/// `det3_range`, `|A|`'s range clear of zero, and each comparison
/// (`β ≥ 0`, `γ ≥ 0`, `β + γ ≤ 1`, `tmin ≤ t ≤ tmax`) decided by the
/// quotient ranges the same way the form decided it. A quotient that
/// underflows to `−0` is not certified.
pub fn textbook_certified_of<F: Real>(input: &TriangleInputOf<F>) -> bool {
    let Dets { ab, ac, ao, d, det } = dets(input);
    let Some(ra) = det3_range::<F>(ab, ac, d, det[0], 2) else {
        return false;
    };
    if det[0] == F::ZERO || ra.contains_zero() {
        return false;
    }
    let (Some(rb), Some(rg), Some(rt)) = (
        det3_range::<F>(ao, ac, d, det[1], 2),
        det3_range::<F>(ab, ao, d, det[2], 2),
        det3_range::<F>(ab, ac, ao, det[3], 3),
    ) else {
        return false;
    };
    let (Some(beta), Some(gamma), Some(t)) = (rb.div(&ra), rg.div(&ra), rt.div(&ra)) else {
        return false;
    };
    // The computed quotients and their sum are the values in these ranges
    // after one more rounding each: decide on the widened ranges, which hold
    // the true and the computed values alike.
    let (beta, gamma) = (
        beta.with_rounding_of::<F>(1),
        gamma.with_rounding_of::<F>(1),
    );
    let Some(sum) = beta.add(&gamma).map(|s| s.with_rounding_of::<F>(1)) else {
        return false;
    };
    let t = t.with_rounding_of::<F>(1);
    all(&[
        beta.ge(0.0),
        gamma.ge(0.0),
        sum.le(1.0),
        t.within(&input.interval),
    ])
    .is_some()
}

/// [`textbook_certified_of`] for the f32 form.
pub fn textbook_certified(input: &TriangleInput) -> bool {
    textbook_certified_of(input)
}

/// The slides' test in precision `F`: `Some(t)` on a hit.
pub fn textbook_of<F: Real>(input: &TriangleInputOf<F>) -> Option<F> {
    let Solve::Solved { beta, gamma, t, .. } = solve(input) else {
        return None;
    };
    let inside = beta >= F::ZERO && gamma >= F::ZERO && beta + gamma <= F::ONE;
    let in_range = t >= input.interval.tmin() && t <= input.interval.tmax();
    (inside && in_range).then_some(t)
}

/// The slides' f32 test: `Some(t)` on a hit.
pub fn textbook(input: &TriangleInput) -> Option<f32> {
    textbook_of(input)
}

/// The slides' test computed in f64 on the f32 input (converted exactly),
/// as most CPU renderers compute: `Some(t)` on a hit.
pub fn textbook_f64(input: &TriangleInput) -> Option<f64> {
    textbook_of(&input.to_precision::<f64>())
}

/// [`textbook_certified_of`] for [`textbook_f64`]: the same bound with
/// `u = 2^-53`.
pub fn textbook_f64_certified(input: &TriangleInput) -> bool {
    textbook_certified_of(&input.to_precision::<f64>())
}

// ------------------------------------------------------ Möller–Trumbore

/// Möller and Trumbore's `EPSILON` (their `#define EPSILON 0.000001`): a
/// determinant `|det| < EPSILON` is a miss.
pub const MT_EPSILON: f32 = 0.000001;

/// The quantities of Möller–Trumbore's test as its code computes them.
struct MtParts {
    edge1: Vec3,
    edge2: Vec3,
    tvec: Vec3,
    dir: Vec3,
    det: f32,
    /// `tvec · pvec`, `dir · qvec`, `edge2 · qvec`: `u`, `v`, `t` times `det`.
    num: [f32; 3],
}

/// Möller–Trumbore's quantities, as the paper's code computes them (its
/// `CROSS` and `DOT` macros are glam's `cross` and `dot`, product for
/// product): what the form decides from and its certificate encloses.
fn mt_parts(input: &TriangleInput) -> MtParts {
    let [v0, v1, v2] = input.triangle.vertices();
    let (orig, dir) = (input.ray.origin(), input.ray.dir());
    // Find vectors for two edges sharing vert0.
    let edge1 = v1 - v0;
    let edge2 = v2 - v0;
    // Begin calculating the determinant, also used for u.
    let pvec = dir.cross(edge2);
    // If the determinant is near zero, the ray lies in the plane.
    let det = edge1.dot(pvec);
    // Distance from vert0 to the ray origin.
    let tvec = orig - v0;
    let qvec = tvec.cross(edge1);
    MtParts {
        edge1,
        edge2,
        tvec,
        dir,
        det,
        num: [tvec.dot(pvec), dir.dot(qvec), edge2.dot(qvec)],
    }
}

/// Möller and Trumbore's test (1997), two-sided, in f32, as the paper's
/// code writes it ([`mt_parts`]' products, then its tests in its order):
/// `Some(t)` on a hit with `t` in `[tmin, tmax]` (the paper returns every
/// hit; the interval test is the caller's, done here on the returned `t`).
#[allow(clippy::manual_range_contains)] // `u < 0 || u > 1` lets NaN through, as the paper's C does
pub fn moller_trumbore(input: &TriangleInput) -> Option<f32> {
    let MtParts { det, num, .. } = mt_parts(input);
    if det > -MT_EPSILON && det < MT_EPSILON {
        return None;
    }
    let inv_det = 1.0 / det;
    let u = num[0] * inv_det;
    if u < 0.0 || u > 1.0 {
        return None;
    }
    let v = num[1] * inv_det;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = num[2] * inv_det;
    (t >= input.interval.tmin() && t <= input.interval.tmax()).then_some(t)
}

/// Whether Möller–Trumbore's answer is guaranteed by its error bound
/// (module doc): `det`, `u·det`, `v·det`, `t·det` enclosed as triple
/// products by `det3_range` (two difference columns each, three for
/// `t`), each quotient by the ranges' quotient widened by the reciprocal's
/// and the product's roundings, `u + v` by one more, and every comparison
/// (`u ≥ 0`, `u ≤ 1`, `v ≥ 0`, `u + v ≤ 1`, `tmin ≤ t ≤ tmax`) decided the
/// same way for the computed and the true values. With `|det| < EPSILON`
/// the form misses whatever the geometry: certified only if the exact
/// test certainly misses too. A reciprocal `1/det` outside the normal
/// range (its absolute underflow error would be amplified) or a
/// non-finite intermediate is not certified.
pub fn moller_trumbore_certified(input: &TriangleInput) -> bool {
    let MtParts {
        edge1,
        edge2,
        tvec,
        dir,
        det,
        num,
    } = mt_parts(input);
    let Some(rdet) = det3_range::<f32>(edge1, dir, edge2, det, 2) else {
        return false;
    };
    if rdet.contains_zero() {
        return false;
    }
    let (Some(ru), Some(rv), Some(rt)) = (
        det3_range::<f32>(tvec, dir, edge2, num[0], 2),
        det3_range::<f32>(dir, tvec, edge1, num[1], 2),
        det3_range::<f32>(edge2, tvec, edge1, num[2], 3),
    ) else {
        return false;
    };
    // The true quotients lie in num/det; the computed ones, num · fl(1/det)
    // rounded, within two more roundings of a value there.
    let (Some(u), Some(v), Some(t)) = (ru.div(&rdet), rv.div(&rdet), rt.div(&rdet)) else {
        return false;
    };
    let (u, v, t) = (u.with_rounding(2), v.with_rounding(2), t.with_rounding(2));
    let Some(sum) = u.add(&v).map(|s| s.with_rounding(1)) else {
        return false;
    };
    let decided = all(&[
        u.ge(0.0),
        u.le(1.0),
        v.ge(0.0),
        sum.le(1.0),
        t.within(&input.interval),
    ]);
    if det > -MT_EPSILON && det < MT_EPSILON {
        // The form misses: right only where the exact test misses.
        return decided == Some(false);
    }
    let inv_det = 1.0 / det;
    let computed_finite = num.iter().all(|n| (n * inv_det).is_finite());
    inv_det.is_finite()
        && inv_det.abs() >= f32::MIN_POSITIVE
        && computed_finite
        && decided.is_some()
}

// ------------------------------------------------------------ watertight

/// Woop, Benthin and Wald's shear of the ray onto the `+z` axis: the
/// dominant axis `kz` of `D`, the other two `kx`, `ky` (swapped when
/// `D[kz] < 0`, to keep the winding), and the constants `Sx = D[kx]/D[kz]`,
/// `Sy = D[ky]/D[kz]`, `Sz = 1/D[kz]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shear {
    /// The axis that becomes x.
    pub kx: usize,
    /// The axis that becomes y.
    pub ky: usize,
    /// The dominant axis of `D`, which becomes z.
    pub kz: usize,
    /// `D[kx] / D[kz]`.
    pub sx: f32,
    /// `D[ky] / D[kz]`.
    pub sy: f32,
    /// `1 / D[kz]`.
    pub sz: f32,
}

impl Shear {
    /// The shear of a ray direction, as the paper computes it (`max_dim`
    /// breaks ties towards the later axis, as Embree's and pbrt's do).
    pub fn of(dir: Vec3) -> Shear {
        let a = dir.abs();
        let kz = if a.x > a.y {
            if a.x > a.z { 0 } else { 2 }
        } else if a.y > a.z {
            1
        } else {
            2
        };
        let mut kx = kz + 1;
        if kx == 3 {
            kx = 0;
        }
        let mut ky = kx + 1;
        if ky == 3 {
            ky = 0;
        }
        if dir[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        Shear {
            kx,
            ky,
            kz,
            sx: dir[kx] / dir[kz],
            sy: dir[ky] / dir[kz],
            sz: 1.0 / dir[kz],
        }
    }
}

/// The quantities of the watertight test as its code computes them.
struct WtParts {
    shear: Shear,
    /// The vertices relative to the ray origin.
    rel: [Vec3; 3],
    /// The sheared `(x, y)` of `A`, `B`, `C`.
    xy: [[f32; 2]; 3],
    /// `U, V, W` after the double-precision fallback, if it ran.
    uvw: [f32; 3],
    /// Whether the fallback ran (some f32 `U`, `V` or `W` was exactly 0).
    fallback: bool,
}

fn wt_parts(input: &TriangleInput) -> WtParts {
    let shear = Shear::of(input.ray.dir());
    let Shear {
        kx, ky, kz, sx, sy, ..
    } = shear;
    let org = input.ray.origin();
    let rel = input.triangle.vertices().map(|p| p - org);
    let xy = rel.map(|p| [p[kx] - sx * p[kz], p[ky] - sy * p[kz]]);
    let [[ax, ay], [bx, by], [cx, cy]] = xy;
    let mut uvw = [cx * by - cy * bx, ax * cy - ay * cx, bx * ay - by * ax];
    let fallback = uvw.contains(&0.0);
    if fallback {
        // Products of two f32 are exact in f64: the signs are exact.
        let d = |x: f32| f64::from(x);
        uvw = [
            (d(cx) * d(by) - d(cy) * d(bx)) as f32,
            (d(ax) * d(cy) - d(ay) * d(cx)) as f32,
            (d(bx) * d(ay) - d(by) * d(ax)) as f32,
        ];
    }
    WtParts {
        shear,
        rel,
        xy,
        uvw,
        fallback,
    }
}

/// `x` with its sign bit flipped where `sign` (a sign bit) is set: the
/// paper's `xorf(x, sign_mask(det))`.
#[inline]
fn xorf(x: f32, sign: u32) -> f32 {
    f32::from_bits(x.to_bits() ^ sign)
}

/// The watertight ray–triangle test of Woop, Benthin and Wald (JCGT 2013),
/// two-sided, in f32 with the paper's f64 fallback, as the paper's code
/// writes it: `Some(t)` on a hit, `t = T / det`.
pub fn watertight(input: &TriangleInput) -> Option<f32> {
    let WtParts {
        shear, rel, uvw, ..
    } = wt_parts(input);
    let [u, v, w] = uvw;
    // Two-sided edge tests.
    if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
        return None;
    }
    let det = u + v + w;
    if det == 0.0 {
        return None;
    }
    // Scaled z-coordinates and the scaled hit distance.
    let [az, bz, cz] = rel.map(|p| shear.sz * p[shear.kz]);
    let t_scaled = u * az + v * bz + w * cz;
    // The sign trick: T·sign(det) against |det|·tmin and |det|·tmax, no division.
    let sign = det.to_bits() & 0x8000_0000;
    let (ts, det_abs) = (xorf(t_scaled, sign), xorf(det, sign));
    if ts < det_abs * input.interval.tmin() || ts > det_abs * input.interval.tmax() {
        return None;
    }
    Some(t_scaled / det)
}

/// Three-valued `or`: certainly true if any part is, certainly false if
/// all are.
fn any(parts: &[Option<bool>]) -> Option<bool> {
    if parts.contains(&Some(true)) {
        Some(true)
    } else if parts.iter().all(|p| *p == Some(false)) {
        Some(false)
    } else {
        None
    }
}

/// `x < y` decided for every pair of values in the ranges, or `None`.
fn lt(x: &Range, y: &Range) -> Option<bool> {
    if x.hi < y.lo {
        Some(true)
    } else if x.lo > y.hi {
        Some(false)
    } else {
        None
    }
}

/// Whether the watertight form's answer is guaranteed by its error bound
/// (module doc): every quantity it computes enclosed, by interval
/// arithmetic over [`Range`]s that hold both the computed and the true
/// value, from the inputs through the shear (`A = a − R` one rounding;
/// `Sx`, `Sy`, `Sz` one each; a sheared coordinate two more), `U, V, W`
/// (two products and a difference, or the fallback's exact products, an
/// f64 and an f32 rounding), `det` and `T` (each product and sum one
/// rounding) to the two `T` comparisons; certified when the signs of
/// `U, V, W` and those comparisons are decided for every value in the
/// ranges. A non-finite intermediate is not certified.
pub fn watertight_certified(input: &TriangleInput) -> bool {
    let WtParts {
        shear,
        rel,
        xy,
        uvw,
        fallback,
    } = wt_parts(input);
    let finite = |x: f32| x.is_finite();
    if !(rel.iter().all(|p| p.is_finite())
        && xy.iter().flatten().copied().all(finite)
        && uvw.iter().copied().all(finite)
        && finite(shear.sx)
        && finite(shear.sy)
        && finite(shear.sz))
    {
        return false;
    }
    let one = |x: f32| Range::around(f64::from(x), gamma32(1) * f64::from(x.abs()) + UNDERFLOW);
    let (Some(rsx), Some(rsy), Some(rsz)) = (one(shear.sx), one(shear.sy), one(shear.sz)) else {
        return false;
    };
    // a − R rounds once; a difference that lands in the subnormal range is exact.
    let rel_range = |p: Vec3| -> Option<[Range; 3]> {
        let r = |x: f32| Range::around(f64::from(x), gamma32(1) * f64::from(x.abs()));
        Some([r(p.x)?, r(p.y)?, r(p.z)?])
    };
    let (Some(ra), Some(rb), Some(rc)) = (rel_range(rel[0]), rel_range(rel[1]), rel_range(rel[2]))
    else {
        return false;
    };
    let Shear { kx, ky, kz, .. } = shear;
    // x = p[kx] − fl(Sx · p[kz]), rounded.
    let sheared = |p: &[Range; 3], s: &Range, k: usize| -> Option<Range> {
        Some(p[k].sub(&s.mul(&p[kz])?.with_rounding(1))?.with_rounding(1))
    };
    let xy_range = |p: &[Range; 3]| -> Option<[Range; 2]> {
        Some([sheared(p, &rsx, kx)?, sheared(p, &rsy, ky)?])
    };
    let (Some([ax, ay]), Some([bx, by]), Some([cx, cy])) =
        (xy_range(&ra), xy_range(&rb), xy_range(&rc))
    else {
        return false;
    };
    // p·q − r·s as computed: in f32 (each product and the difference
    // rounded), or by the fallback (exact products, an f64 and an f32
    // rounding).
    let edge = |p: &Range, q: &Range, r: &Range, s: &Range| -> Option<Range> {
        if fallback {
            Some(p.mul(q)?.sub(&r.mul(s)?)?.with_rounding(2))
        } else {
            Some(
                p.mul(q)?
                    .with_rounding(1)
                    .sub(&r.mul(s)?.with_rounding(1))?
                    .with_rounding(1),
            )
        }
    };
    let (Some(ru), Some(rv), Some(rw)) = (
        edge(&cx, &by, &cy, &bx),
        edge(&ax, &cy, &ay, &cx),
        edge(&bx, &ay, &by, &ax),
    ) else {
        return false;
    };
    let (Some(su), Some(sv), Some(sw)) = (ru.sign(), rv.sign(), rw.sign()) else {
        return false;
    };
    let signs = [su, sv, sw];
    if signs.contains(&-1) && signs.contains(&1) {
        // Both the form and the exact test miss.
        return true;
    }
    if signs.contains(&0) {
        // Exactly zero ranges do not occur (every rounding adds an
        // underflow step); leave them undecided.
        return false;
    }
    let Some(rdet) = ru
        .add(&rv)
        .map(|s| s.with_rounding(1))
        .and_then(|s| s.add(&rw))
        .map(|s| s.with_rounding(1))
    else {
        return false;
    };
    let Some(s) = rdet.sign().filter(|&s| s != 0) else {
        return false;
    };
    let z = |p: &[Range; 3]| rsz.mul(&p[kz]).map(|r| r.with_rounding(1));
    let (Some(raz), Some(rbz), Some(rcz)) = (z(&ra), z(&rb), z(&rc)) else {
        return false;
    };
    let term = |x: &Range, y: &Range| x.mul(y).map(|r| r.with_rounding(1));
    let Some(rt) = (|| {
        let t = term(&ru, &raz)?.add(&term(&rv, &rbz)?)?.with_rounding(1);
        Some(t.add(&term(&rw, &rcz)?)?.with_rounding(1))
    })() else {
        return false;
    };
    // The computed T and det must be finite for the ranges to hold them.
    let det = uvw[0] + uvw[1] + uvw[2];
    let [az, bz, cz] = rel.map(|p| shear.sz * p[kz]);
    let t_scaled = uvw[0] * az + uvw[1] * bz + uvw[2] * cz;
    if !(det.is_finite() && t_scaled.is_finite()) {
        return false;
    }
    let (ts, det_abs) = if s > 0 {
        (rt, rdet)
    } else {
        (rt.neg(), rdet.neg())
    };
    let bound = |tlim: f32| -> Option<Range> {
        let computed = det.abs() * tlim;
        if !computed.is_finite() {
            return None;
        }
        Some(
            det_abs
                .mul(&Range::exact(f64::from(tlim)))?
                .with_rounding(1),
        )
    };
    let Some(low) = bound(input.interval.tmin()) else {
        return false;
    };
    let below = lt(&ts, &low);
    let tmax = input.interval.tmax();
    let above = if tmax.is_finite() {
        let Some(high) = bound(tmax) else {
            return false;
        };
        lt(&high, &ts)
    } else {
        // |det| · ∞ = ∞: never above, for either.
        Some(false)
    };
    any(&[below, above]).is_some()
}

/// The rug reference's verdict: the hit, or a miss located `parallel` or
/// `degenerate` when `|A| = 0`; with `cull: back`, a back face (`|A| > 0`)
/// is a miss located nowhere.
#[cfg(feature = "rug")]
pub fn reference_of<F: Real>(input: &TriangleInputOf<F>, cull: Cull) -> ExactVerdict {
    reference_from(reference_solve(input), input, cull)
}

/// [`reference_of`] from the solved system (for callers that also need
/// the solution, as the campaign's margins do).
#[cfg(feature = "rug")]
pub fn reference_from<F: Real>(
    solve: Solve<Rational>,
    input: &TriangleInputOf<F>,
    cull: Cull,
) -> ExactVerdict {
    let (miss_location, front_face) = match &solve {
        Solve::Parallel => (Some(Location::Parallel), None),
        Solve::Degenerate => (Some(Location::Degenerate), None),
        Solve::Solved { det, .. } => (None, Some(det.is_negative())),
    };
    let culled = cull == Cull::Back && front_face == Some(false);
    let hit = if culled { None } else { decide(solve, input) };
    ExactVerdict {
        hit: hit.is_some(),
        location: hit.as_ref().map(|h| h.location).or(miss_location),
        t: hit.map(|h| Fraction::from_rug(&h.t)),
        front_face,
        ..ExactVerdict::default()
    }
}

/// The rug reference's verdict, two-sided.
#[cfg(feature = "rug")]
pub fn exact_verdict(input: &TriangleInput) -> ExactVerdict {
    reference_of(input, Cull::None)
}

/// The robust form (see [`super::triangle`]): the exact verdict of the
/// closed triangle at near-f32 speed, `t` the f32 nearest to the exact
/// `t`, and which face the ray meets.
///
/// ```
/// use rayproof::geom::{Interval, Ray, Triangle};
/// use rayproof::query::{barycentric, Location, TriangleInput};
/// use glam::Vec3;
/// let input = TriangleInput {
///     ray: Ray::new(Vec3::new(0.5, 0.5, -1.0), Vec3::Z).unwrap(), // the hypotenuse's midpoint
///     interval: Interval::default(),
///     triangle: Triangle::new(Vec3::ZERO, Vec3::X, Vec3::Y).unwrap(),
/// };
/// let v = barycentric::robust(&input);
/// assert!(v.hit);
/// assert_eq!((v.t, v.location, v.front_face), (Some(1.0), Some(Location::Edge), Some(false)));
/// ```
#[inline]
pub fn robust(input: &TriangleInput) -> crate::query::Robust {
    super::triangle::robust_f32(input, Cull::None)
}

/// Decides a [`TriangleInput`] by Cramer's rule.
pub struct Barycentric;

impl Test for Barycentric {
    const NAME: &'static str = "barycentric";
    super::triangle::triangle_test_items!();
    fn forms() -> &'static [Form<TriangleInput>] {
        const FORMS: &[Form<TriangleInput>] = &[
            Form::new(
                "textbook",
                Precision::F32,
                |i| Answer::hit_at(textbook(i)),
                textbook_certified,
            )
            .with_front_face(super::triangle::front_face),
            Form::new(
                "textbook_f64",
                Precision::F64,
                |i| Answer::hit_at(textbook_f64(i)),
                textbook_f64_certified,
            )
            .with_front_face(super::triangle::front_face_f64),
            Form::new(
                "moller_trumbore",
                Precision::F32,
                |i| Answer::hit_at(moller_trumbore(i)),
                moller_trumbore_certified,
            )
            .with_front_face(super::triangle::front_face),
            Form::new(
                "watertight",
                Precision::F32,
                |i| Answer::hit_at(watertight(i)),
                watertight_certified,
            )
            .with_front_face(super::triangle::front_face),
        ];
        FORMS
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{Interval, Ray, Triangle};
    use glam::Vec3;

    pub(crate) fn input(o: [f32; 3], d: [f32; 3], tri: [[f32; 3]; 3]) -> TriangleInput {
        let [a, b, c] = tri.map(Vec3::from);
        TriangleInput {
            ray: Ray::new(Vec3::from(o), Vec3::from(d)).unwrap(),
            interval: Interval::default(),
            triangle: Triangle::new(a, b, c).unwrap(),
        }
    }

    #[test]
    fn the_f64_form_is_certified_a_hair_outside_an_edge_where_f32_errs() {
        // corpus/barycentric/campaign.jsonl:4
        let i = input(
            [12.0, 6.0, -5.0],
            [-6.0, 1.9999999, 9.0],
            [[4.0, 3.0, 2.0], [5.0, -3.0, 1.0], [6.0, 8.0, 4.0]],
        );
        assert!(!robust(&i).hit);
        assert!(textbook(&i).is_some() && !textbook_certified(&i));
        assert_eq!(textbook_f64(&i), None);
        assert!(textbook_f64_certified(&i));
    }

    #[test]
    fn the_f64_form_is_the_f32_formula_in_f64() {
        let i = input(
            [0.2, 0.3, -1.0],
            [0.1, 0.0, 1.0],
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        );
        assert_eq!(textbook_f64(&i), textbook_of(&i.to_precision::<f64>()));
        assert_eq!(textbook(&i).map(f64::from), Some(1.0));
        assert_eq!(textbook_f64(&i), Some(1.0));
        assert!(textbook_certified(&i) && textbook_f64_certified(&i));
    }

    type F32Form = fn(&TriangleInput) -> Option<f32>;

    const UNIT_TRI: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];

    #[test]
    fn moller_trumbore_and_watertight_decide_the_lecture_examples() {
        let forms: [(&str, F32Form); 2] = [("mt", moller_trumbore), ("wt", watertight)];
        for (name, form) in forms {
            // The spec example: interior, t = 1, certified.
            let i = input([0.2, 0.2, -1.0], [0.0, 0.0, 1.0], UNIT_TRI);
            assert_eq!(form(&i), Some(1.0), "{name}");
            // Through each vertex (small integers: exact arithmetic).
            for v in UNIT_TRI {
                let i = input([v[0], v[1], -1.0], [0.0, 0.0, 1.0], UNIT_TRI);
                assert_eq!(form(&i), Some(1.0), "{name} {v:?}");
            }
            // Through the hypotenuse's midpoint, on the axis.
            let i = input([0.5, 0.5, -1.0], [0.0, 0.0, 1.0], UNIT_TRI);
            assert_eq!(form(&i), Some(1.0), "{name}");
            // Just outside an edge, parallel, in the plane, degenerate.
            for i in [
                input([0.5, -0.25, -1.0], [0.0, 0.0, 1.0], UNIT_TRI),
                input([0.25, 0.25, -1.0], [1.0, 2.0, 0.0], UNIT_TRI),
                input([-1.0, 0.25, 0.0], [1.0, 0.0, 0.0], UNIT_TRI),
                input(
                    [0.5, 0.5, -1.0],
                    [0.0, 0.0, 1.0],
                    [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0]],
                ),
            ] {
                assert_eq!(form(&i), None, "{name} {i:?}");
            }
            // The interval is closed, and a hit outside it misses.
            let mut i = input([0.2, 0.2, -1.0], [0.0, 0.0, 1.0], UNIT_TRI);
            i.interval = Interval::new(1.0, 1.0).unwrap();
            assert_eq!(form(&i), Some(1.0), "{name}");
            i.interval = Interval::new(0.0, 0.5).unwrap();
            assert_eq!(form(&i), None, "{name}");
            i.interval = Interval::new(1.5, 9.0).unwrap();
            assert_eq!(form(&i), None, "{name}");
        }
        let i = input([0.2, 0.2, -1.0], [0.0, 0.0, 1.0], UNIT_TRI);
        assert!(moller_trumbore_certified(&i) && watertight_certified(&i));
    }

    #[test]
    fn moller_trumbore_misses_a_tiny_triangle_its_epsilon_rejects() {
        // Edges of 2^-13 (about 1.2e-4) seen along a unit direction:
        // det = -2^-26, inside (-EPSILON, EPSILON). The closed triangle is
        // hit in its interior, and every value here is exact.
        let e = 2f32.powi(-13);
        let tiny = [[0.0, 0.0, 0.0], [e, 0.0, 0.0], [0.0, e, 0.0]];
        let i = input([e / 4.0, e / 4.0, -1.0], [0.0, 0.0, 1.0], tiny);
        assert!(robust(&i).hit);
        assert_eq!(textbook(&i), Some(1.0));
        assert_eq!(watertight(&i), Some(1.0));
        assert_eq!(moller_trumbore(&i), None);
        assert!(
            !moller_trumbore_certified(&i),
            "a wrong miss is never certified"
        );
        // The same triangle, the direction 1024 times longer: det = -2^-16.
        let i = input([e / 4.0, e / 4.0, -1024.0], [0.0, 0.0, 1024.0], tiny);
        assert_eq!(moller_trumbore(&i), Some(1.0));
        assert!(moller_trumbore_certified(&i));
        // A tiny determinant where the exact test certainly misses too.
        let i = input([1.0, 1.0, -1.0], [0.0, 0.0, 1.0], tiny);
        assert_eq!(moller_trumbore(&i), None);
        assert!(moller_trumbore_certified(&i));
    }

    /// A small LCG for deterministic test geometry.
    struct Lcg(u64);

    impl Lcg {
        fn unit(&mut self) -> f32 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 40) as f32 / (1u64 << 24) as f32
        }
        /// A point on the 2^-12 grid in [-4, 4]³.
        fn grid3(&mut self) -> Vec3 {
            Vec3::new(self.unit(), self.unit(), self.unit())
                .map(|x| ((x * 8.0 - 4.0) * 4096.0).round() / 4096.0)
        }
        fn vec3(&mut self, spread: f32) -> Vec3 {
            Vec3::new(self.unit(), self.unit(), self.unit()).map(|x| (x * 2.0 - 1.0) * spread)
        }
    }

    fn with(o: Vec3, d: Vec3, t: [Vec3; 3]) -> TriangleInput {
        input(o.to_array(), d.to_array(), t.map(|v| v.to_array()))
    }

    #[test]
    fn watertight_hits_a_shared_edge_from_at_least_one_of_its_triangles() {
        // Two triangles (a, b, c) and (b, a, d) sharing the edge ab, and a
        // ray from a grid point exactly through a grid point of ab: the
        // closed triangles both contain the hit; c and d round. Where the
        // ray crosses the surface (both faces turned the same way to it),
        // watertight never misses both; the textbook form does.
        let mut rng = Lcg(12);
        let (mut holes_wt, mut holes_textbook, mut cases) = (0, 0, 0);
        let (mut folds, mut fold_misses) = (0, 0);
        while cases < 400 {
            let (a, b) = (rng.grid3(), rng.grid3());
            let side = (b - a).cross(rng.vec3(1.0));
            if side.length_squared() < 1e-2 {
                continue;
            }
            let mid = (a + b) * 0.5;
            let (c, d) = (mid + side + rng.vec3(0.3), mid - side + rng.vec3(0.3));
            let aim = a + (b - a) * 0.25;
            let o = rng.grid3() * 3.0;
            let pair = [with(o, aim - o, [a, b, c]), with(o, aim - o, [b, a, d])];
            if pair.iter().any(|i| !robust(i).hit) {
                continue; // parallel to a plane, or the edge behind the origin
            }
            cases += 1;
            let hole = |f: F32Form| pair.iter().all(|i| f(i).is_none());
            if robust(&pair[0]).front_face != robust(&pair[1]).front_face {
                // A silhouette: both faces on one side of the edge as the
                // ray sees them, so a ray through the edge grazes the
                // surface; watertight may miss both, as a single edge.
                folds += 1;
                fold_misses += usize::from(hole(watertight));
                continue;
            }
            holes_wt += usize::from(hole(watertight));
            holes_textbook += usize::from(hole(textbook));
        }
        assert_eq!(holes_wt, 0);
        assert!(holes_textbook > 0, "the construction must be able to crack");
        assert!(folds > 0 && fold_misses > 0, "{folds} {fold_misses}");
    }

    #[test]
    fn watertight_hits_a_shared_vertex_of_a_closed_fan() {
        let mut rng = Lcg(34);
        for _ in 0..200 {
            let v = rng.grid3();
            let k = 3 + (rng.unit() * 5.0) as usize;
            let ring: Vec<Vec3> = (0..k)
                .map(|i| {
                    let ang = std::f32::consts::TAU * (i as f32 + 0.3 * rng.unit()) / k as f32;
                    v + Vec3::new(ang.cos(), ang.sin(), 0.3 * rng.unit()) * (0.5 + rng.unit())
                })
                .collect();
            let o = v + Vec3::new(1.0, -2.0, 5.0);
            let hits = (0..k)
                .filter(|&i| watertight(&with(o, v - o, [v, ring[i], ring[(i + 1) % k]])).is_some())
                .count();
            assert!(hits > 0, "a hole at the fan's centre {v:?}");
        }
    }
}

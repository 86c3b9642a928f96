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
//! let hit = barycentric::exact(&input).unwrap();
//! assert_eq!(hit.t, 1);
//! assert_eq!(hit.location, Location::Interior);
//! assert_eq!(barycentric::textbook(&input), Some(1.0));
//! ```

use super::{
    Answer, Conventions, Cull, ExactVerdict, Form, Location, Test, TriangleInput, TriangleInputOf,
    in_interval,
};
use crate::arith::real::v3_f64;
use crate::arith::{Fraction, Real, Vec3Like};
use crate::bound::{Range, all, cross_products_normal_of, permanent3, sum_of_products_of};
use crate::exact::{ZVec3, cross3i, dot3i, dyadic_integers, interval_of, sub3i};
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
fn det(u: &ZVec3, v: &ZVec3, w: &ZVec3) -> Integer {
    dot3i(u, &cross3i(v, w))
}

/// Solves the system exactly (the rug reference), by Cramer's rule. The
/// coordinates are dyadic, so divided by a common power of two `2^e` they
/// are integers: the four determinants are integers (scaled by `2^-3e`,
/// which cancels in each quotient), and only the quotients are rationals.
pub fn exact_solve<F: Real>(input: &TriangleInputOf<F>) -> Solve<Rational> {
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
pub fn exact<F: Real>(input: &TriangleInputOf<F>) -> Option<ExactHit> {
    decide(exact_solve(input), input)
}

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
/// [`det3_range`], `|A|`'s range clear of zero, and each comparison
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

/// The rug reference's verdict: the hit, or a miss located `parallel` or
/// `degenerate` when `|A| = 0`; with `cull: back`, a back face (`|A| > 0`)
/// is a miss located nowhere.
pub fn reference_of<F: Real>(input: &TriangleInputOf<F>, cull: Cull) -> ExactVerdict {
    reference_from(exact_solve(input), input, cull)
}

/// [`reference_of`] from the solved system (for callers that also need
/// the solution, as the campaign's margins do).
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
    type Input = TriangleInput;
    const NAME: &'static str = "barycentric";
    fn robust(input: &TriangleInput, c: &Conventions) -> crate::query::Robust {
        super::triangle::robust_f32(input, c.cull)
    }
    fn robust64(input: &TriangleInput, c: &Conventions) -> crate::query::RobustOf<f64> {
        super::triangle::robust::<f64>(&super::triangle::query_of(input, c.cull))
            .expect("f32 inputs always fit the exact stage")
    }
    fn exact(input: &TriangleInput, c: &Conventions) -> ExactVerdict {
        super::triangle::exact_verdict(input, c.cull)
    }
    #[cfg(feature = "rug")]
    fn reference(input: &TriangleInput, c: &Conventions) -> ExactVerdict {
        reference_of(input, c.cull)
    }
    fn forms() -> &'static [Form<TriangleInput>] {
        &[
            Form {
                name: "textbook",
                precision: "f32",
                run: |i| Answer::hit_at(textbook(i)),
                certified: textbook_certified,
            },
            Form {
                name: "textbook_f64",
                precision: "f64",
                run: |i| Answer::hit_at(textbook_f64(i)),
                certified: textbook_f64_certified,
            },
        ]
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
}

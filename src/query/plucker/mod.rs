//! Ray versus triangle by Plücker coordinates.
//!
//! # What it decides
//!
//! The ray's line is `L = (D, R × D)`; the edge from `p` to `q` is the line
//! `E = (q − p, p × q)`. The permuted inner product
//! `side(L, E) = D · (p × q) + (q − p) · (R × D)` is positive, negative or
//! zero as `L` passes one way round `E`, the other way, or meets it. With
//! `s₀, s₁, s₂` for the edges `a→b`, `b→c`, `c→a`, the ray's line meets the
//! **closed** triangle iff the three signs agree where non-zero (`s ≥ 0` for
//! all, or `s ≤ 0` for all) and not all three are zero; all zero means the
//! line lies in the triangle's plane (or the triangle is degenerate), a miss,
//! as for [`super::barycentric`]. The hit is then `t = n · (a − R) / (n · D)`
//! with `n = (b − a) × (c − a)`, and it must lie in `[tmin, tmax]`. Note that
//! `s₀ + s₁ + s₂ = n · D` identically, so a hit never divides by zero.
//!
//! `exact.location`: the number of zero `sᵢ` on a hit: none `interior`, one
//! `edge`, two `vertex`. A miss with `n = 0` is `degenerate`, a miss with
//! `n · D = 0` is `parallel`.
//!
//! For every non-degenerate triangle this decides exactly what the
//! barycentric test decides (each `sᵢ / (n · D)` is a barycentric
//! coordinate), which the test suite checks.
//!
//! # The forms
//!
//! * `textbook` ([`textbook`]): the side products in f32.
//! * `textbook_f64` ([`textbook_f64`]): the same formula (written once,
//!   `textbook_of`, over [`Real`]) in f64 on the f32 inputs converted
//!   exactly; the bound below with `u = 2^-53`
//!   (`textbook_f64_certified`).
//!
//! # Error bound of the textbook forms
//!
//! Each `sᵢ` is two triple products of inputs: within about
//! `10 · u · (|D| |p| |q| + |q − p| |R| |D|)` of its exact value
//! (`u = 2^-24` in f32, `2^-53` in f64).
//! A wrong sign needs the exact `sᵢ` within that bound of zero, i.e. the ray
//! passes that close to an edge line; large `|R|` (a ray from far away)
//! widens it, a known weakness of the Plücker form.

use super::{Answer, Conventions, Cull, ExactVerdict, Form, Test, TriangleInput, TriangleInputOf};
#[cfg(feature = "rug")]
use super::{Location, in_interval};
#[cfg(feature = "rug")]
use crate::arith::Fraction;
use crate::arith::Precision;
use crate::arith::real::v3_f64;
use crate::arith::{Real, Vec3Like};
use crate::bound::{cross_products_normal_of, permanent3, sum_of_products_of};
#[cfg(feature = "rug")]
use crate::exact::{cross3, dot3, interval_of, q3_of, sub3};
#[cfg(feature = "rug")]
use rug::Rational;
use std::cmp::Ordering;

/// The exact side products `s₀, s₁, s₂` and the plane normal.
#[derive(Debug, Clone, PartialEq)]
#[cfg(feature = "rug")]
pub struct ExactSides {
    /// `side(L, a→b), side(L, b→c), side(L, c→a)`.
    pub s: [Rational; 3],
    /// `n = (b − a) × (c − a)`, zero for a degenerate triangle.
    pub degenerate: bool,
}

/// The three exact side products (the rug reference).
#[cfg(feature = "rug")]
pub fn reference_sides<F: Real>(input: &TriangleInputOf<F>) -> ExactSides {
    let v = input.triangle.vertices().map(q3_of::<F>);
    let o = q3_of::<F>(input.ray.origin());
    let d = q3_of::<F>(input.ray.dir());
    let moment = cross3(&o, &d);
    let side =
        |p: usize, r: usize| dot3(&d, &cross3(&v[p], &v[r])) + dot3(&sub3(&v[r], &v[p]), &moment);
    let n = cross3(&sub3(&v[1], &v[0]), &sub3(&v[2], &v[0]));
    ExactSides {
        s: [side(0, 1), side(1, 2), side(2, 0)],
        degenerate: n.iter().all(|x| x.is_zero()),
    }
}

/// Whether the signs admit a hit: agreeing where non-zero, not all zero.
fn signs_hit(signs: [Ordering; 3]) -> bool {
    let any_pos = signs.contains(&Ordering::Greater);
    let any_neg = signs.contains(&Ordering::Less);
    any_pos != any_neg
}

/// The rug reference's verdict; with `cull: back` a back face
/// (`s₀ + s₁ + s₂ = n · D > 0`) is a miss located nowhere.
#[cfg(feature = "rug")]
pub(crate) fn reference_of<F: Real>(input: &TriangleInputOf<F>, cull: Cull) -> ExactVerdict {
    let sides = reference_sides(input);
    let mut verdict = ExactVerdict::miss();
    let sum = Rational::from(&sides.s[0] + &sides.s[1]) + &sides.s[2];
    if sides.degenerate {
        verdict.location = Some(Location::Degenerate);
        return verdict;
    }
    if sum.is_zero() {
        verdict.location = Some(Location::Parallel);
        return verdict;
    }
    verdict.front_face = Some(sum.is_negative());
    if cull == Cull::Back && sum.is_positive() {
        return verdict;
    }
    let signs = sides.s.each_ref().map(|s| s.cmp0());
    if !signs_hit(signs) {
        return verdict;
    }
    let [a, b, c] = input.triangle.vertices().map(q3_of::<F>);
    let n = cross3(&sub3(&b, &a), &sub3(&c, &a));
    let t = dot3(&n, &sub3(&a, &q3_of::<F>(input.ray.origin()))) / sum;
    let (tmin, tmax) = interval_of(&input.interval);
    if !in_interval(&t, &tmin, &tmax) {
        return verdict;
    }
    let zeros = signs.iter().filter(|s| **s == Ordering::Equal).count();
    verdict.hit = true;
    verdict.t = Some(Fraction::from_rug(&t));
    verdict.location = Some(match zeros {
        0 => Location::Interior,
        1 => Location::Edge,
        _ => Location::Vertex,
    });
    verdict
}

/// The rug reference's verdict, two-sided.
#[cfg(feature = "rug")]
pub fn exact_verdict(input: &TriangleInput) -> ExactVerdict {
    reference_of(input, Cull::None)
}

/// The robust form: the same exact decision as [`super::barycentric::robust`]
/// (the statement is the same; see [`super::triangle`]).
#[inline]
pub fn robust(input: &TriangleInput) -> crate::query::Robust {
    super::triangle::robust_f32(input, Cull::None)
}

/// The side products in precision `F`.
pub(crate) fn sides_of<F: Real>(input: &TriangleInputOf<F>) -> [F; 3] {
    let [a, b, c] = input.triangle.vertices();
    let (o, d) = (input.ray.origin(), input.ray.dir());
    let moment = o.cross(d);
    let side = |p: F::V3, q: F::V3| d.dot(p.cross(q)) + (q - p).dot(moment);
    [side(a, b), side(b, c), side(c, a)]
}

/// The Plücker test in precision `F`: `Some(t)` on a hit.
pub(crate) fn textbook_of<F: Real>(input: &TriangleInputOf<F>) -> Option<F> {
    let s = sides_of(input);
    let signs = s.map(|x| x.partial_cmp(&F::ZERO).unwrap_or(Ordering::Equal));
    if !signs_hit(signs) {
        return None;
    }
    let [a, b, c] = input.triangle.vertices();
    let n = (b - a).cross(c - a);
    let t = n.dot(a - input.ray.origin()) / n.dot(input.ray.dir());
    (t >= input.interval.tmin() && t <= input.interval.tmax()).then_some(t)
}

/// The f32 Plücker test: `Some(t)` on a hit.
pub fn textbook(input: &TriangleInput) -> Option<f32> {
    textbook_of(input)
}

/// The Plücker test computed in f64 on the f32 input (converted exactly).
pub fn textbook_f64(input: &TriangleInput) -> Option<f64> {
    textbook_of(&input.to_precision::<f64>())
}

/// Whether the form's answer in precision `F` is guaranteed by its error
/// bound.
///
/// Each side `d · (p × q) + (q − p) · (R × D)` is enclosed with
/// `γ(7)` times the sum of the two triple products' permanents (the second
/// term's six products carry the difference, the cross product's two
/// roundings, the dot product's three and the final sum: seven). A miss is
/// certified as soon as two sides are certainly of opposite signs; a hit
/// when all three signs are certain and the plane parameter `t`, enclosed as
/// the quotient of two determinant ranges (see
/// `barycentric::det3_range`), is certainly inside or outside
/// `[tmin, tmax]` as the form decided.
pub(crate) fn textbook_certified_of<F: Real>(input: &TriangleInputOf<F>) -> bool {
    let [a, b, c] = input.triangle.vertices();
    let (o, d) = (input.ray.origin(), input.ray.dir());
    let s = sides_of(input);
    let (fo, fd) = (v3_f64::<F>(o), v3_f64::<F>(d));
    let moment_ok = cross_products_normal_of::<F>(fo, fd);
    let range = |p: F::V3, q: F::V3, computed: F| {
        let (fp, fq) = (v3_f64::<F>(p), v3_f64::<F>(q));
        if !moment_ok || !cross_products_normal_of::<F>(fp, fq) {
            return None;
        }
        let perm = permanent3(fd, fp, fq) + permanent3(v3_f64::<F>(q - p), fo, fd);
        sum_of_products_of::<F>(computed, perm, 7, 25)?.sign()
    };
    let signs = [range(a, b, s[0]), range(b, c, s[1]), range(c, a, s[2])];
    let certain = |x: i8| signs.contains(&Some(x));
    if certain(1) && certain(-1) {
        // Certainly a miss; the computed signs are the certain ones.
        return true;
    }
    let [Some(s0), Some(s1), Some(s2)] = signs else {
        return false;
    };
    if !signs_hit([s0, s1, s2].map(|x| x.cmp(&0))) {
        // Certainly all zero: coplanar, a miss for both.
        return true;
    }
    let (ba, ca, ao) = (b - a, c - a, a - o);
    let n = ba.cross(ca);
    let (num, den) = (n.dot(ao), n.dot(d));
    let (Some(rn), Some(rd)) = (
        super::barycentric::det3_range::<F>(ao, ba, ca, num, 3),
        super::barycentric::det3_range::<F>(d, ba, ca, den, 2),
    ) else {
        return false;
    };
    // The computed quotient rounds once more.
    let Some(t) = rn.div(&rd).map(|t| t.with_rounding_of::<F>(1)) else {
        return false;
    };
    t.within(&input.interval).is_some()
}

/// `textbook_certified_of` for the f32 form.
pub fn textbook_certified(input: &TriangleInput) -> bool {
    textbook_certified_of(input)
}

/// [`textbook_certified_of`] for [`textbook_f64`]: the same bound with
/// `u = 2^-53`.
pub(crate) fn textbook_f64_certified(input: &TriangleInput) -> bool {
    textbook_certified_of(&input.to_precision::<f64>())
}

/// Decides a [`TriangleInput`] by Plücker side products.
pub struct Plucker;

impl Test for Plucker {
    const NAME: &'static str = "plucker";
    super::triangle::triangle_test_items!(core);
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
        ];
        FORMS
    }
}

super::triangle::triangle_test_items!(capabilities Plucker);

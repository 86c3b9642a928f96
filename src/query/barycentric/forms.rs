//! The forms under study, each as its source writes it, with its
//! certificate: Cramer's rule in f32 and f64 (the slides' textbook form),
//! Möller–Trumbore, and Woop, Benthin and Wald's watertight test.

use super::Solve;
use crate::arith::real::v3_f64;
use crate::arith::{Real, Vec3Like};
use crate::bound::{
    Range, UNDERFLOW, all, cross_products_normal_of, gamma32, permanent3, sum_of_products_of,
};
use crate::query::{TriangleInput, TriangleInputOf};
use glam::Vec3;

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
pub(crate) fn solve<F: Real>(input: &TriangleInputOf<F>) -> Solve<F> {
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
pub(crate) fn textbook_certified_of<F: Real>(input: &TriangleInputOf<F>) -> bool {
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

/// `textbook_certified_of` for the f32 form.
pub fn textbook_certified(input: &TriangleInput) -> bool {
    textbook_certified_of(input)
}

/// The slides' test in precision `F`: `Some(t)` on a hit.
pub(crate) fn textbook_of<F: Real>(input: &TriangleInputOf<F>) -> Option<F> {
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
pub(crate) fn textbook_f64_certified(input: &TriangleInput) -> bool {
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
/// code writes it (the paper's products, then its tests in its order):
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
    pub(crate) fn of(dir: Vec3) -> Shear {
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

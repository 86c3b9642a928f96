//! How far a case is from the boundary of its decision, exactly: the
//! toolkit a test's margin ([`crate::query::Oracles::margin`]) is written with.
//!
//! A margin is a relative distance, expressed in units of `2^-24` (one f32
//! rounding): a margin of 3 means that perturbing the deciding quantity by
//! three roundings could flip the answer. An f32 form that disagrees with
//! the exact answer only at small margins is wrong only near the boundary,
//! as its error bound says; a disagreement at a large margin is a bug.

use crate::exact::{QVec2, q};
use rug::{Integer, Rational};
use std::cmp::Ordering;

/// One f32 rounding, as a relative quantity.
pub const ROUNDING: f64 = 1.0 / 16_777_216.0;

pub(crate) fn rel(gap: &Rational, scale: f64) -> f64 {
    rel_f64(gap.to_f64(), scale)
}

/// [`rel`] of a gap given as `Rational::to_f64` gives it.
fn rel_f64(gap: f64, scale: f64) -> f64 {
    let g = gap.abs();
    if g == 0.0 {
        0.0
    } else if scale == 0.0 || !scale.is_finite() {
        f64::INFINITY
    } else {
        g / scale / ROUNDING
    }
}

pub(crate) fn interval_margin(t: &Rational, interval: &crate::geom::Interval) -> f64 {
    let tmin = q(interval.tmin());
    let scale = t.to_f64().abs().max(f64::from(interval.tmin().abs()));
    let mut m = rel(&Rational::from(t - &tmin), scale);
    if interval.tmax().is_finite() {
        let tmax = q(interval.tmax());
        m = m.min(rel(
            &Rational::from(t - &tmax),
            t.to_f64().abs().max(f64::from(interval.tmax().abs())),
        ));
    }
    m
}

/// The quotient `n / d` (`d ≠ 0`) as `Rational::to_f64` gives the reduced
/// fraction: truncated towards zero (GMP's `mpq_get_d`), with no gcd.
/// The quotient of the integers to 55 or 56 bits is exact integer
/// division (a truncation), its conversion truncates to 53 bits, and two
/// truncations are one; scaling back by a power of two is exact for a
/// normal result. Outside the normal range, the rational's own conversion.
pub(crate) fn quotient_f64(n: &Integer, d: &Integer) -> f64 {
    if n.is_zero() {
        return 0.0;
    }
    let shift = 55 + i64::from(d.significant_bits()) - i64::from(n.significant_bits());
    let (num, den) = (Integer::from(n.abs_ref()), Integer::from(d.abs_ref()));
    let q = if shift >= 0 {
        (num << shift as u32) / den
    } else {
        num / (den << (-shift) as u32)
    };
    let negative = (n.cmp0() == Ordering::Less) != (d.cmp0() == Ordering::Less);
    let half = -(shift as i32) / 2;
    let x = q.to_f64()
        * crate::arith::wide::pow2(half)
        * crate::arith::wide::pow2(-(shift as i32) - half);
    if x.is_normal() && shift.abs() < 2000 {
        if negative { -x } else { x }
    } else {
        Rational::from((n.clone(), d.clone())).to_f64()
    }
}

/// [`interval_margin`] of `t = nt / det`, computed as it is, but from the
/// quotient's numerator and denominator: no gcd.
pub(crate) fn interval_margin_of(
    nt: &Integer,
    det: &Integer,
    interval: &crate::geom::Interval,
) -> f64 {
    let t = quotient_f64(nt, det);
    // `t − x` for the f32 `x = m · 2^e`: `(nt − x · det) / det`, both
    // scaled by `2^-e` when `e < 0`.
    let gap = |x: f32| -> f64 {
        let Some((m, e, neg)) = crate::arith::split(f64::from(x)) else {
            return quotient_f64(nt, det);
        };
        let xm = Integer::from(m) * det;
        let xm = if neg { -xm } else { xm };
        if e >= 0 {
            quotient_f64(&(nt - (xm << e as u32)), det)
        } else {
            let k = (-e) as u32;
            quotient_f64(&(Integer::from(nt << k) - xm), &Integer::from(det << k))
        }
    };
    let mut m = rel_f64(
        gap(interval.tmin()),
        t.abs().max(f64::from(interval.tmin().abs())),
    );
    if interval.tmax().is_finite() {
        m = m.min(rel_f64(
            gap(interval.tmax()),
            t.abs().max(f64::from(interval.tmax().abs())),
        ));
    }
    m
}

/// [`rel`] of `n / d` (scale 1): how far a barycentric weight is from 0.
pub(crate) fn rel_quotient(n: &Integer, d: &Integer) -> f64 {
    rel_f64(quotient_f64(n, d), 1.0)
}

/// The distance from `p` to the closest edge of the polygon, relative to
/// `scale`: in f64 (an exact distance, converted to f64 in the end, would
/// differ in the last bits), and exactly in rational arithmetic when the
/// f64 value is too close to zero to be trusted to be non-zero.
pub(crate) fn polygon_margin(p: &QVec2, v: &[QVec2], scale: f64) -> f64 {
    let f = |x: &QVec2| [x[0].to_f64(), x[1].to_f64()];
    let (pf, vf): ([f64; 2], Vec<[f64; 2]>) = (f(p), v.iter().map(f).collect());
    let d = polygon_distance_f64(pf, &vf);
    // Above 2^-40 of the scale, rounding in f64 (and of the rational
    // coordinates to f64) cannot have made a zero distance positive.
    if d > scale * 2f64.powi(-40) {
        return d / scale / ROUNDING;
    }
    polygon_margin_exact(p, v, scale)
}

pub(crate) fn polygon_distance_f64(p: [f64; 2], v: &[[f64; 2]]) -> f64 {
    let mut best = f64::INFINITY;
    for k in 0..v.len() {
        let (a, b) = (v[k], v[(k + 1) % v.len()]);
        let ab = [b[0] - a[0], b[1] - a[1]];
        let ap = [p[0] - a[0], p[1] - a[1]];
        let len2 = ab[0] * ab[0] + ab[1] * ab[1];
        let u = if len2 == 0.0 {
            0.0
        } else {
            ((ap[0] * ab[0] + ap[1] * ab[1]) / len2).clamp(0.0, 1.0)
        };
        let (dx, dy) = (u * ab[0] - ap[0], u * ab[1] - ap[1]);
        best = best.min(dx * dx + dy * dy);
    }
    best.sqrt()
}

/// The exact distance from `p` to the closest edge of the polygon, relative
/// to `scale`.
pub(crate) fn polygon_margin_exact(p: &QVec2, v: &[QVec2], scale: f64) -> f64 {
    let mut best: Option<Rational> = None;
    for k in 0..v.len() {
        let (a, b) = (&v[k], &v[(k + 1) % v.len()]);
        let ab = [Rational::from(&b[0] - &a[0]), Rational::from(&b[1] - &a[1])];
        let ap = [Rational::from(&p[0] - &a[0]), Rational::from(&p[1] - &a[1])];
        let len2 = Rational::from(&ab[0] * &ab[0]) + Rational::from(&ab[1] * &ab[1]);
        let mut u = if len2.is_zero() {
            Rational::new()
        } else {
            (Rational::from(&ap[0] * &ab[0]) + Rational::from(&ap[1] * &ab[1])) / &len2
        };
        u.clamp_mut(&0, &1);
        let dx = Rational::from(&u * &ab[0]) - &ap[0];
        let dy = Rational::from(&u * &ab[1]) - &ap[1];
        let d2 = dx.clone() * &dx + dy.clone() * &dy;
        if best.as_ref().is_none_or(|b| d2 < *b) {
            best = Some(d2);
        }
    }
    let d = best.map_or(0.0, |d2| d2.to_f64().sqrt());
    rel(&Rational::from_f64(d).unwrap_or_default(), scale)
}

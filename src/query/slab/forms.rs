//! The forms under study, each as its source writes it, with its
//! certificate (the inputs its error bound decides): the slides' textbook
//! form in f32 and f64, the fast form (`1/D` once, unrolled), pbrt-v4's and
//! Williams et al.'s. The certificates are instances of the slab
//! [`walk`](super::walk) over enclosures.

use super::walk::{Axis, Enclosures, certified, known, ordered, walk};
use super::{Hit, HitOf, Input, InputOf};
use crate::arith::Real;
use crate::bound::{Range, gamma_of};
use crate::geom::{Aabb, Interval, IntervalOf, Ray};
use glam::Vec3;

/// The slides' slab test in precision `F`, branch for branch.
pub(crate) fn textbook_of<F: Real>(input: &InputOf<F>) -> Option<HitOf<F>> {
    let (o, d) = (input.ray.origin(), input.ray.dir());
    let (lo, hi) = (input.aabb.min(), input.aabb.max());
    let (tmin, tmax) = (input.interval.tmin(), input.interval.tmax());
    let mut tnear = F::NEG_INFINITY;
    let mut tfar = F::INFINITY;
    for i in 0..3 {
        if d[i] == F::ZERO {
            // Parallel to this pair of planes: inside the slab or a miss.
            if o[i] < lo[i] || o[i] > hi[i] {
                return None;
            }
            continue;
        }
        let mut t1 = (lo[i] - o[i]) / d[i];
        let mut t2 = (hi[i] - o[i]) / d[i];
        if t1 > t2 {
            std::mem::swap(&mut t1, &mut t2);
        }
        if t1 > tnear {
            tnear = t1;
        }
        if t2 < tfar {
            tfar = t2;
        }
        if tnear > tfar || tfar < tmin {
            return None;
        }
    }
    if tnear > tmax {
        return None;
    }
    Some(HitOf {
        tnear: tnear.max(tmin),
        tfar: tfar.min(tmax),
    })
}

/// The slides' f32 slab test, branch for branch.
pub fn textbook(input: &Input) -> Option<Hit> {
    textbook_of(input)
}

/// The slides' slab test computed in f64 on the f32 input (converted
/// exactly).
pub fn textbook_f64(input: &Input) -> Option<HitOf<f64>> {
    textbook_of(&input.to_precision::<f64>())
}

/// A ray prepared for many slab tests: `1/D` computed once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastRay {
    /// `R`.
    pub origin: Vec3,
    /// `1/D` per component (±inf where `D` is ±0).
    pub inv_dir: Vec3,
    /// Lower end of the interval.
    pub tmin: f32,
    /// Upper end of the interval.
    pub tmax: f32,
}

impl FastRay {
    /// Precomputes `1/D`.
    pub fn new(ray: &Ray, interval: &Interval) -> Self {
        FastRay {
            origin: ray.origin(),
            inv_dir: ray.dir().recip(),
            tmin: interval.tmin(),
            tmax: interval.tmax(),
        }
    }
}

/// The fast f32 slab test: no division, no branch per axis. NaN from
/// `0 × ∞` is dropped by `f32::min`/`max` (see the module doc).
#[inline]
pub fn fast(ray: &FastRay, aabb: &Aabb) -> Option<Hit> {
    if ray.inv_dir.is_finite() && ray.inv_dir.abs().min_element() > 0.0 {
        // No infinity or zero in 1/D (a zero one is not `1/D` of a ray, but
        // the fields are public), so no `0 × ∞` and no NaN among the slab
        // ends: a compare and select is `f32::min`/`max` (a tie returns the
        // first operand, as their lowering does), without the NaN fix-up
        // around each.
        fast_with(
            ray,
            aabb,
            |a, b| if b < a { b } else { a },
            |a, b| {
                if b > a { b } else { a }
            },
        )
    } else {
        fast_with(ray, aabb, f32::min, f32::max)
    }
}

/// [`fast`]'s formula, written once over its `min` and `max`.
#[inline(always)]
fn fast_with(
    ray: &FastRay,
    aabb: &Aabb,
    min: impl Fn(f32, f32) -> f32,
    max: impl Fn(f32, f32) -> f32,
) -> Option<Hit> {
    let (o, inv) = (ray.origin, ray.inv_dir);
    let (lo, hi) = (aabb.min(), aabb.max());
    let tx1 = (lo.x - o.x) * inv.x;
    let tx2 = (hi.x - o.x) * inv.x;
    let mut tn = min(tx1, tx2);
    let mut tf = max(tx1, tx2);
    let ty1 = (lo.y - o.y) * inv.y;
    let ty2 = (hi.y - o.y) * inv.y;
    tn = max(tn, min(ty1, ty2));
    tf = min(tf, max(ty1, ty2));
    let tz1 = (lo.z - o.z) * inv.z;
    let tz2 = (hi.z - o.z) * inv.z;
    tn = max(tn, min(tz1, tz2));
    tf = min(tf, max(tz1, tz2));
    tn = max(tn, ray.tmin);
    tf = min(tf, ray.tmax);
    (tn <= tf).then_some(Hit {
        tnear: tn,
        tfar: tf,
    })
}

/// The enclosures of one axis' slab ends from values `t1`, `t2` computed
/// in precision `F` that carry `roundings` roundings each: the entry in
/// `[min lo, min hi]`, the exit in `[max lo, max hi]`, as an axis of the
/// certificates' walk. `Err(false)` (not certified) if either is not finite.
fn slab_ends<F: Real>(t1: F, t2: F, roundings: u32) -> Result<Axis<Range>, bool> {
    let (entry, exit) = ends_of(t1, t2, roundings)?;
    Ok(Axis::Ends(entry, exit))
}

/// [`slab_ends`]'s entry and exit enclosures.
fn ends_of<F: Real>(t1: F, t2: F, roundings: u32) -> Result<(Range, Range), bool> {
    // |t̂ − t| ≤ γₙ |t| ≤ γₙ₊₁ |t̂|, plus an underflow in the last operation.
    let r = |t: F| {
        Range::around(
            t.to_f64(),
            gamma_of::<F>(roundings + 1) * t.abs().to_f64() + 2.0 * F::SMALLEST_SUBNORMAL,
        )
    };
    let (Some(a), Some(b)) = (r(t1), r(t2)) else {
        return Err(false);
    };
    Ok((
        Range {
            lo: a.lo.min(b.lo),
            hi: a.hi.min(b.hi),
        },
        Range {
            lo: a.lo.max(b.lo),
            hi: a.hi.max(b.hi),
        },
    ))
}

/// The parameter interval as the certificates' first entry and exit.
fn interval_ends<F: Real>(interval: &IntervalOf<F>) -> (Range, Range) {
    (
        known(interval.tmin().to_f64()),
        known(interval.tmax().to_f64()),
    )
}

/// Whether the textbook form's answer in precision `F` is guaranteed by
/// its error bound: each `t = (X − R) / D` (two roundings) enclosed by
/// `γ(3) |t̂|`, the parallel test exact, and the hit decision
/// `max(entries) ≤ min(exits)` (with `tmin`, `tmax`) the same for every
/// value in the ranges.
pub(crate) fn textbook_certified_of<F: Real>(input: &InputOf<F>) -> bool {
    let (o, d) = (input.ray.origin(), input.ray.dir());
    let (lo, hi) = (input.aabb.min(), input.aabb.max());
    let (near, far) = interval_ends(&input.interval);
    let axis = |i: usize| {
        if d[i] == F::ZERO {
            // Decided exactly, by both: a miss outside.
            return Ok(if o[i] < lo[i] || o[i] > hi[i] {
                Axis::Outside
            } else {
                Axis::Inside
            });
        }
        slab_ends((lo[i] - o[i]) / d[i], (hi[i] - o[i]) / d[i], 2)
    };
    certified(walk(&mut Enclosures(axis), near, far))
}

/// `textbook_certified_of` for the f32 form.
pub fn textbook_certified(input: &Input) -> bool {
    textbook_certified_of(input)
}

/// [`textbook_certified_of`] for [`textbook_f64`]: the same bound with
/// `u = 2^-53`.
pub(crate) fn textbook_f64_certified(input: &Input) -> bool {
    textbook_certified_of(&input.to_precision::<f64>())
}

/// Whether the fast form's answer is guaranteed by its error bound: as
/// the textbook form's, with three roundings per `t = (X − R) · (1/D)`;
/// not certified where `1/D` overflows or is subnormal (`|D| < 2^-126` or
/// `|D| > 2^126`), nor where `0 × ∞` makes a NaN (a ray on a face plane with
/// `D = 0`). With `D = 0` and `R` strictly inside or outside the slab the
/// infinities are exact.
pub(crate) fn fast_certified(input: &Input) -> bool {
    let ray = FastRay::new(&input.ray, &input.interval);
    let (o, inv, d) = (ray.origin, ray.inv_dir, input.ray.dir());
    let (lo, hi) = (input.aabb.min(), input.aabb.max());
    let (near, far) = interval_ends(&input.interval);
    let axis = |i: usize| {
        if d[i] == 0.0 {
            if o[i] == lo[i] || o[i] == hi[i] {
                return Err(false);
            }
            if o[i] < lo[i] || o[i] > hi[i] {
                // Both slab ends are the same infinity. -inf: the exit is
                // below tmin, certainly a miss. +inf: the entry is +inf,
                // a miss unless every exit is +inf too (tmax = +inf), when
                // the fast form reports a hit at t = +inf.
                let ends_negative = ((lo[i] - o[i]) * inv[i]) < 0.0;
                return Err(ends_negative || input.interval.tmax().is_finite());
            }
            return Ok(Axis::Inside);
        }
        let normal = f64::from(f32::MIN_POSITIVE);
        if !inv[i].is_finite() || f64::from(inv[i].abs()) < normal {
            return Err(false);
        }
        slab_ends((lo[i] - o[i]) * inv[i], (hi[i] - o[i]) * inv[i], 3)
    };
    certified(walk(&mut Enclosures(axis), near, far))
}

// --------------------------------------------------------------- pbrt-v4

/// pbrt's `gamma(n) = n ε / (1 − n ε)` with its `MachineEpsilon`
/// `ε = 2^-24`, evaluated in f32 as pbrt's `constexpr Float` is.
pub const fn pbrt_gamma(n: i32) -> f32 {
    let eps = f32::EPSILON * 0.5;
    (n as f32 * eps) / (1.0 - n as f32 * eps)
}

/// The factor pbrt-v4 widens each `tFar` by: `1 + 2 * gamma(3)` in f32,
/// which is `1 + 3 · 2^-23`.
pub const PBRT_WIDEN: f32 = 1.0 + 2.0 * pbrt_gamma(3);

/// pbrt-v4's conservative slab test (`Bounds3::IntersectP`), in f32, as
/// pbrt writes it, with `t0, t1` starting at `tmin, tmax` (pbrt starts
/// `t0` at 0): per axis `invRayDir = 1 / d[i]`, `tNear`, `tFar`, a swap,
/// `tFar *= 1 + 2 * gamma(3)`, then
/// `t0 = tNear > t0 ? tNear : t0; t1 = tFar < t1 ? tFar : t1;` and
/// `t0 > t1` a miss. The hit's `tnear`, `tfar` are pbrt's `*hitt0`,
/// `*hitt1`.
pub fn pbrt(input: &Input) -> Option<Hit> {
    let (o, d) = (input.ray.origin(), input.ray.dir());
    let (p_min, p_max) = (input.aabb.min(), input.aabb.max());
    let mut t0 = input.interval.tmin();
    let mut t1 = input.interval.tmax();
    for i in 0..3 {
        // Update the interval for the i-th bounding box slab.
        let inv_ray_dir = 1.0 / d[i];
        let mut t_near = (p_min[i] - o[i]) * inv_ray_dir;
        let mut t_far = (p_max[i] - o[i]) * inv_ray_dir;
        if t_near > t_far {
            std::mem::swap(&mut t_near, &mut t_far);
        }
        // Update tFar to ensure robust ray-bounds intersection.
        t_far *= PBRT_WIDEN;
        t0 = if t_near > t0 { t_near } else { t0 };
        t1 = if t_far < t1 { t_far } else { t1 };
        if t0 > t1 {
            return None;
        }
    }
    Some(Hit {
        tnear: t0,
        tfar: t1,
    })
}

/// Whether a `D[i] = 0` axis leaves pbrt's and Williams's running
/// interval alone: its near end NaN or `−∞`, its far end NaN or `+∞`.
fn ignored(t_near: f32, t_far: f32) -> bool {
    (t_near.is_nan() || t_near == f32::NEG_INFINITY) && (t_far.is_nan() || t_far == f32::INFINITY)
}

/// Whether pbrt's answer is guaranteed by its error bound: each `tNear`,
/// `tFar` is `(X − R) · (1/D)` with three roundings (as [`fast`]'s), the
/// widened `tFar` one more rounding of `tFar · PBRT_WIDEN` (its range the
/// hull of the true exit and the widened value), and the decision
/// `max(entries) ≤ min(widened exits)` (with `tmin`, `tmax`) the same for
/// the true and the computed values. A `D[i] = 0` axis computes exact
/// infinities or NaN: with `R` outside the slab the exact test misses and
/// the answer is checked directly; on or inside the slab the axis is
/// certified only where pbrt ignores it (as the closed box does). A
/// reciprocal outside the normal range, or a non-finite end, is not
/// certified.
pub(crate) fn pbrt_certified(input: &Input) -> bool {
    let (o, d) = (input.ray.origin(), input.ray.dir());
    let (lo, hi) = (input.aabb.min(), input.aabb.max());
    let (near, far) = interval_ends(&input.interval);
    let axis = |i: usize| {
        let inv = 1.0 / d[i];
        let (a, b) = ((lo[i] - o[i]) * inv, (hi[i] - o[i]) * inv);
        let (t_near, t_far) = if a > b { (b, a) } else { (a, b) };
        if d[i] == 0.0 {
            if o[i] < lo[i] || o[i] > hi[i] {
                // The exact test certainly misses.
                return Err(pbrt(input).is_none());
            }
            if ignored(t_near, t_far * PBRT_WIDEN) {
                return Ok(Axis::Inside);
            }
            return Err(false);
        }
        if !inv.is_finite() || inv.abs() < f32::MIN_POSITIVE {
            return Err(false);
        }
        let widened = t_far * PBRT_WIDEN;
        if !widened.is_finite() {
            return Err(false);
        }
        let (entry, exit) = ends_of(a, b, 3)?;
        let exit_widened = exit
            .mul(&Range::exact(f64::from(PBRT_WIDEN)))
            .map(|r| r.with_rounding(1))
            .ok_or(false)?;
        Ok(Axis::Ends(entry, exit.hull(&exit_widened)))
    };
    certified(walk(&mut Enclosures(axis), near, far))
}

// ------------------------------------------------- Williams et al. (2005)

/// A ray as Williams, Barrus, Morley and Shirley prepare it: the
/// reciprocal direction and, per axis, whether it is negative (`sign[i]`
/// selects the box corner of the entry; `1/−0 = −∞`, so a `−0` component
/// counts as negative).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WilliamsRay {
    /// `R`.
    pub origin: Vec3,
    /// `D`.
    pub direction: Vec3,
    /// `(1/D.x, 1/D.y, 1/D.z)`.
    pub inv_direction: Vec3,
    /// `inv_direction[i] < 0`, as 0 or 1.
    pub sign: [usize; 3],
}

impl WilliamsRay {
    /// The paper's `Ray` constructor.
    pub fn new(ray: &Ray) -> Self {
        let (o, d) = (ray.origin(), ray.dir());
        let inv_direction = Vec3::new(1.0 / d.x, 1.0 / d.y, 1.0 / d.z);
        WilliamsRay {
            origin: o,
            direction: d,
            inv_direction,
            sign: [
                usize::from(inv_direction.x < 0.0),
                usize::from(inv_direction.y < 0.0),
                usize::from(inv_direction.z < 0.0),
            ],
        }
    }
}

/// The entry and exit ends of one axis by Williams's corner selection.
#[inline(always)]
fn williams_axis(r: &WilliamsRay, parameters: &[Vec3; 2], i: usize) -> (f32, f32) {
    let s = r.sign[i];
    (
        (parameters[s][i] - r.origin[i]) * r.inv_direction[i],
        (parameters[1 - s][i] - r.origin[i]) * r.inv_direction[i],
    )
}

/// Williams et al., "An Efficient and Robust Ray–Box Intersection
/// Algorithm" (JGT 10(1), 2005): the optimized `Box::intersect` with the
/// box corners `parameters[2]` and the ray's `sign[3]`, in f32, as the
/// paper writes it, for the interval `(t0, t1)`. The paper returns only
/// `(tmin < t1) && (tmax > t0)`; a hit here also carries the entry and
/// exit it computed, clipped to `t0`, `t1`.
pub fn williams(r: &WilliamsRay, aabb: &Aabb, t0: f32, t1: f32) -> Option<Hit> {
    let parameters = [aabb.min(), aabb.max()];
    let (mut tmin, mut tmax) = williams_axis(r, &parameters, 0);
    let (tymin, tymax) = williams_axis(r, &parameters, 1);
    if (tmin > tymax) || (tymin > tmax) {
        return None;
    }
    if tymin > tmin {
        tmin = tymin;
    }
    if tymax < tmax {
        tmax = tymax;
    }
    let (tzmin, tzmax) = williams_axis(r, &parameters, 2);
    if (tmin > tzmax) || (tzmin > tmax) {
        return None;
    }
    if tzmin > tmin {
        tmin = tzmin;
    }
    if tzmax < tmax {
        tmax = tzmax;
    }
    ((tmin < t1) && (tmax > t0)).then_some(Hit {
        tnear: tmin.max(t0),
        tfar: tmax.min(t1),
    })
}

/// [`williams`] for a slab query: the interval `(tmin, tmax)`.
pub(crate) fn williams_query(input: &Input) -> Option<Hit> {
    williams(
        &WilliamsRay::new(&input.ray),
        &input.aabb,
        input.interval.tmin(),
        input.interval.tmax(),
    )
}

/// Whether Williams's answer is guaranteed by its error bound: each end
/// `(X − R) · (1/D)` with three roundings (as [`fast`]'s); the box's entry
/// `E = max(entries)` and exit `X = min(exits)`; and each of `E ≤ X`,
/// `E < tmax`, `X > tmin` decided for the true and the computed values
/// alike, strictly at the interval ends (where the paper's open test and
/// the closed box differ). A `D[i] = 0` axis: with `R` outside the slab
/// the exact test misses and the answer is checked directly; inside the
/// slab the ends are `−∞`, `+∞` and change nothing; on a face plane the
/// NaN is dropped by the `y` and `z` comparisons (certified as ignored)
/// but poisons `tmin` or `tmax` on the `x` axis (not certified). A
/// reciprocal outside the normal range, or a non-finite end, is not
/// certified.
pub(crate) fn williams_certified(input: &Input) -> bool {
    let r = WilliamsRay::new(&input.ray);
    let parameters = [input.aabb.min(), input.aabb.max()];
    let (o, d) = (r.origin, r.direction);
    let axis = |i: usize| {
        let (t_near, t_far) = williams_axis(&r, &parameters, i);
        if d[i] == 0.0 {
            if o[i] < parameters[0][i] || o[i] > parameters[1][i] {
                return Err(williams_query(input).is_none());
            }
            if (t_near, t_far) == (f32::NEG_INFINITY, f32::INFINITY)
                || (i > 0 && ignored(t_near, t_far))
            {
                return Ok(Axis::Inside);
            }
            return Err(false);
        }
        let inv = r.inv_direction[i];
        if !inv.is_finite() || inv.abs() < f32::MIN_POSITIVE {
            return Err(false);
        }
        slab_ends(t_near, t_far, 3)
    };
    // The paper starts from the whole line, not from the interval.
    let everything = (known(f64::NEG_INFINITY), known(f64::INFINITY));
    let (entry, exit) = match walk(&mut Enclosures(axis), everything.0, everything.1) {
        Err(answer) => return answer,
        Ok(Some(ends)) => ends,
        // The axes above stop rather than miss.
        Ok(None) => return williams_query(input).is_none(),
    };
    let (t0, t1) = (
        f64::from(input.interval.tmin()),
        f64::from(input.interval.tmax()),
    );
    // Strict on both sides: the open `E < t1`, `X > t0` and the closed
    // `E ≤ tmax`, `X ≥ tmin` agree wherever the range excludes the end.
    let before_t1 = entry.gt(t1).map(|above| !above);
    let after_t0 = exit.gt(t0);
    crate::bound::all(&[ordered(entry, exit), before_t1, after_t0]).is_some()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Values where `min`/`max` can differ: signed zeros, ties, the
    /// extremes, subnormals.
    const SPECIAL: [f32; 12] = [
        -2.0,
        -1.0,
        -0.0,
        0.0,
        0.5,
        1.0,
        3.0,
        f32::MIN_POSITIVE,
        1e-45,
        -1e-45,
        f32::MAX,
        -f32::MAX,
    ];

    fn special() -> impl Strategy<Value = f32> {
        prop::sample::select(&SPECIAL[..])
    }

    fn v3() -> impl Strategy<Value = Vec3> {
        (special(), special(), special()).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    fn bits(h: Option<Hit>) -> Option<(u32, u32)> {
        h.map(|h| (h.tnear.to_bits(), h.tfar.to_bits()))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]

        /// With `1/D` finite, [`fast`] selects by comparison; its answer is
        /// `f32::min`/`max`'s bit for bit, signed zeros and ties included.
        #[test]
        fn fast_selects_as_min_and_max_do(
            origin in v3(),
            inv_dir in v3(),
            corners in (v3(), v3()),
            tmin in prop::sample::select(&[0.0f32, -0.0, 1.0, -1.0][..]),
            tmax in prop::sample::select(&[f32::INFINITY, 0.0, -0.0, 1.0, 3.0][..]),
        ) {
            let Ok(aabb) = Aabb::new(corners.0.min(corners.1), corners.0.max(corners.1)) else {
                return Ok(());
            };
            let ray = FastRay { origin, inv_dir, tmin, tmax };
            prop_assert_eq!(
                bits(fast(&ray, &aabb)),
                bits(fast_with(&ray, &aabb, f32::min, f32::max))
            );
        }
    }
}

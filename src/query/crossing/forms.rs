//! The forms under study, each with its certificate: the slides'
//! textbook count in f32 and f64, and PNPOLY.

use super::*;

/// Counts crossings in precision `F` as the textbook does, for `p` against
/// the polygon whose `i`-th of `n` vertices is `vertex(i)` (so callers can
/// pass a projection, or a conversion, without allocating).
pub(crate) fn counts_of<F: Real>(p: F::V2, n: usize, vertex: impl Fn(usize) -> F::V2) -> Counts {
    let mut counts = Counts {
        crossings: 0,
        winding: 0,
    };
    if n == 0 {
        return counts;
    }
    let (px, py) = (p.x(), p.y());
    let mut a = vertex(n - 1);
    for i in 0..n {
        let b = vertex(i);
        let a_above = a.y() >= py;
        let b_above = b.y() >= py;
        if a_above != b_above {
            let x = a.x() + (py - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
            if x >= px {
                counts.crossings += 1;
                counts.winding += if b_above { 1 } else { -1 };
            }
        }
        a = b;
    }
    counts
}

/// Counts crossings in f32 as the textbook does (see [`counts_of`]).
pub(crate) fn f32_counts(p: Vec2, n: usize, vertex: impl Fn(usize) -> Vec2) -> Counts {
    counts_of::<f32>(p, n, vertex)
}

/// Whether the textbook count is guaranteed by its error bound, for the
/// polygon whose `i`-th of `n` vertices is `vertex(i)`.
///
/// The `y` comparisons are exact. For each crossed edge the computed
/// `x = a.x + q`, `q = (p.y − a.y)(b.x − a.x)/(b.y − a.y)`, has `q` within
/// `γ(5)` of the true quotient (three differences, a product, a division:
/// `γ(6) |q̂|` in terms of the computed value) and one more rounding in the
/// sum; the count is certified when every `x ≥ p.x` is decided for the
/// whole enclosure. A product in the subnormal range (whose underflow the
/// division could amplify) or a non-finite intermediate leaves it uncertain.
pub(crate) fn f32_certified(p: Vec2, n: usize, vertex: impl Fn(usize) -> Vec2) -> bool {
    certified_near_of::<f32>(p, [0.0, 0.0], n, vertex)
}

/// [`f32_certified`] for a point known only to within `radius` (per
/// coordinate) of the f32 point `p` it is tested at, as the projected hit
/// point of [`crate::query::ray_polygon`]: every `y` comparison must be decided for
/// the whole interval, and each `x ≥ p.x` for the enclosure widened by
/// `radius.y · |slope| + radius.x`.
pub(crate) fn f32_certified_near(
    p: Vec2,
    radius: [f64; 2],
    n: usize,
    vertex: impl Fn(usize) -> Vec2,
) -> bool {
    certified_near_of::<f32>(p, radius, n, vertex)
}

/// The enclosure of the `x` at which the edge `a → b` (which crosses the
/// line `y = p.y`) meets it, as the textbook computes it in precision `F`
/// (`x = a.x + (p.y − a.y)(b.x − a.x)/(b.y − a.y)`), holding the computed
/// and the true value; `None` where no bound holds (an overflow, a product
/// in the subnormal range). `radius` is [`f32_certified_near`]'s.
pub(super) fn crossing_x_range<F: Real>(
    p: F::V2,
    a: F::V2,
    b: F::V2,
    radius: [f64; 2],
) -> Option<Range> {
    // A difference that overflows to ±inf has no relative error bound
    // (and m / inf reads as 0): not certified.
    let (dy_p, dx, dy) = (p.y() - a.y(), b.x() - a.x(), b.y() - a.y());
    if !(dy_p.is_finite() && dx.is_finite() && dy.is_finite()) {
        return None;
    }
    let m = (p.y() - a.y()) * (b.x() - a.x());
    let q = m / (b.y() - a.y());
    let x = a.x() + q;
    // Judge the product by its value in f64 (exact for f32): an f32
    // product that underflowed may read as 0.
    let m64 = ((p.y() - a.y()).to_f64() * (b.x() - a.x()).to_f64()).abs();
    if m64 != 0.0 && m64 < 2.0 * F::SMALLEST_NORMAL {
        return None;
    }
    let slope = (b.x().to_f64() - a.x().to_f64()).abs() / (b.y().to_f64() - a.y().to_f64()).abs();
    let radius = gamma_of::<F>(6) * q.abs().to_f64()
        + gamma_of::<F>(1) * x.abs().to_f64()
        + 3.0 * F::SMALLEST_SUBNORMAL
        + radius[1] * slope * (1.0 + 1e-12)
        + radius[0];
    if !q.is_finite() {
        return None;
    }
    Range::around(x.to_f64(), radius)
}

/// [`f32_certified_near`] for the textbook count in precision `F`.
pub(crate) fn certified_near_of<F: Real>(
    p: F::V2,
    radius: [f64; 2],
    n: usize,
    vertex: impl Fn(usize) -> F::V2,
) -> bool {
    if n == 0 {
        return true;
    }
    let py = p.y().to_f64();
    let level = |y: F| (y.to_f64() - py).abs() <= radius[1];
    let mut a = vertex(n - 1);
    for i in 0..n {
        let b = vertex(i);
        if radius[1] > 0.0 && level(b.y()) {
            return false;
        }
        if (a.y() >= p.y()) != (b.y() >= p.y()) {
            let Some(range) = crossing_x_range::<F>(p, a, b, radius) else {
                return false;
            };
            if range.ge(p.x().to_f64()).is_none() {
                return false;
            }
        }
        a = b;
    }
    true
}

/// `f32_certified` for a point query.
pub fn textbook_certified(input: &PointInput) -> bool {
    let v = input.polygon().vertices();
    f32_certified(input.point(), v.len(), |i| v[i])
}

// ---------------------------------------------------------------- PNPOLY

/// W. Randolph Franklin's `pnpoly`, as commonly copied, in f32, for `p`
/// against the polygon whose `i`-th of `n` vertices is `vertex(i)`:
///
/// ```c
/// for (i = 0, j = nvert-1; i < nvert; j = i++)
///   if (((verty[i]>testy) != (verty[j]>testy)) &&
///       (testx < (vertx[j]-vertx[i]) * (testy-verty[i]) / (verty[j]-verty[i]) + vertx[i]))
///     c = !c;
/// ```
///
/// Returns how many times `c` is toggled (inside iff odd).
pub(crate) fn pnpoly_count(p: Vec2, n: usize, vertex: impl Fn(usize) -> Vec2) -> u64 {
    let (testx, testy) = (p.x, p.y);
    let mut toggles = 0;
    if n == 0 {
        return toggles;
    }
    let mut j = n - 1;
    for i in 0..n {
        let (vi, vj) = (vertex(i), vertex(j));
        if ((vi.y > testy) != (vj.y > testy))
            && (testx < (vj.x - vi.x) * (testy - vi.y) / (vj.y - vi.y) + vi.x)
        {
            toggles += 1;
        }
        j = i;
    }
    toggles
}

/// PNPOLY for a point query: `true` for inside (`c` after the loop).
pub fn pnpoly(input: &PointInput) -> bool {
    let v = input.polygon().vertices();
    pnpoly_count(input.point(), v.len(), |i| v[i]) % 2 == 1
}

/// Whether PNPOLY's answer is guaranteed by its error bound to be the
/// exact one (under the default rule, which agrees with PNPOLY's right/up
/// rule everywhere off the boundary).
///
/// Its `y` comparisons are exact. Its `x` is the textbook's expression for
/// the edge taken from `v[i]` (IEEE `+` and `×` commute, so the bits are
/// the same), enclosed as [`f32_certified`] encloses it; every counted
/// comparison must be decided strictly for the whole enclosure, so a point
/// on a crossed edge is never certified. The boundary points no crossed
/// edge sees are the vertices and the points of horizontal edges at the
/// point's height: those are not certified either.
pub(crate) fn pnpoly_certified(input: &PointInput) -> bool {
    let v = input.polygon().vertices();
    let p = input.point();
    let n = v.len();
    for k in 0..n {
        let (a, b) = (v[k], v[(k + 1) % n]);
        let on_horizontal = a.y == p.y && b.y == p.y && p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x);
        if a == p || on_horizontal {
            return false;
        }
    }
    let mut j = n - 1;
    for i in 0..n {
        if (v[i].y > p.y) != (v[j].y > p.y) {
            let Some(range) = crossing_x_range::<f32>(p, v[i], v[j], [0.0, 0.0]) else {
                return false;
            };
            if range.gt(f64::from(p.x)).is_none() {
                return false;
            }
        }
        j = i;
    }
    true
}

/// The textbook f32 crossing count.
pub fn textbook(input: &PointInput) -> Counts {
    let v = input.polygon().vertices();
    f32_counts(input.point(), v.len(), |i| v[i])
}

/// The textbook crossing count computed in f64 on the f32 input
/// (converted exactly, vertex by vertex: no allocation).
pub fn textbook_f64(input: &PointInput) -> Counts {
    let v = input.polygon().vertices();
    counts_of::<f64>(v2_from_f32::<f64>(input.point()), v.len(), |i| {
        v2_from_f32::<f64>(v[i])
    })
}

/// [`certified_near_of`] for [`textbook_f64`]: the same bound with
/// `u = 2^-53`.
pub(crate) fn textbook_f64_certified(input: &PointInput) -> bool {
    let v = input.polygon().vertices();
    certified_near_of::<f64>(
        v2_from_f32::<f64>(input.point()),
        [0.0, 0.0],
        v.len(),
        |i| v2_from_f32::<f64>(v[i]),
    )
}

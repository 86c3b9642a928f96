//! 2D point in polygon by counting crossings of a ray.
//!
//! # What it decides
//!
//! From the point `p` a ray runs towards `+x`. An edge `(a, b)` is crossed
//! when its endpoints lie on opposite sides of the line `y = p.y`, where
//! **a vertex with `y == p.y` counts as above the ray** (so a horizontal
//! edge on the ray is never crossed, and a vertex on the ray is counted once
//! when its edges go on to opposite sides; when they turn back it is counted
//! not at all if they stay above the ray, and twice, leaving the parity
//! unchanged, if they stay below it).
//! A crossed edge is counted when its intersection with the line has
//! `x >= p.x`: a point **exactly on an edge** is treated as if it were
//! nudged infinitesimally left (and, by the vertex rule, down), so it is
//! inside when the polygon extends to its left. The point is inside iff
//! the count is odd (even-odd rule).
//!
//! These two rules are exactly the symbolic perturbation
//! `p' = (p.x - δ, p.y - ε)` with `0 < ε ≪ δ` infinitesimal: the count is the
//! true crossing count of `p'`, which lies on no edge. [`perturbed_counts`]
//! checks that claim independently, with explicit small rationals. That is why crossing
//! parity and the winding number of [`super::winding`] (same rules) always
//! have the same parity, and why the two tests agree on simple polygons.
//!
//! The exact test decides `x >= p.x` without division:
//! `x - p.x = orient(p, a, b) / (b.y - a.y)`, so the edge counts iff
//! `orient(p, a, b)` is `>= 0` for an upward edge and `<= 0` for a
//! downward one.
//!
//! `exact.location` is the true position, independent of the tie rules:
//! `boundary` when `p` lies on an edge (or vertex), otherwise `inside` or
//! `outside` by the even-odd rule.
//!
//! # The forms
//!
//! * `textbook` ([`textbook`]): the intersection `x` of each crossed edge
//!   in f32, counted when `x >= p.x`.
//! * `textbook_f64` ([`textbook_f64`]): the same count (written once,
//!   [`counts_of`], over [`Real`]) in f64 on the f32 inputs converted
//!   exactly; the bound below with `u = 2^-53`
//!   ([`textbook_f64_certified`]).
//! * `pnpoly` ([`pnpoly`], [`pnpoly_count`]): W. Randolph Franklin's
//!   PNPOLY ("PNPOLY – Point Inclusion in Polygon Test",
//!   <https://wrfranklin.org/Research/Short_Notes/pnpoly.html>), in f32, as
//!   commonly copied (the C loop is in [`pnpoly_count`]'s doc). Its tie
//!   rule is the **mirror** of this module's: a vertex is above the ray
//!   only when strictly above (`verty > testy`), so a vertex level with
//!   `p` counts as *below* it, and an edge counts only when its
//!   intersection is strictly right of `p` (`testx < x`), so a point
//!   exactly on a crossed edge acts as if nudged *right*. With exact
//!   arithmetic that is the parity of `p + (δ, ε)`, `0 < ε ≪ δ`: the
//!   exact test under [`Tie::RightUp`]. On the boundary of an axis-aligned
//!   rectangle it puts the left and bottom edges and the lower-left corner
//!   inside and the rest of the boundary outside (the half-open
//!   `[x0, x1) × [y0, y1)`, so polygons tiling the plane count each point
//!   once), where the default rule takes the right and top edges and the
//!   upper-right corner. The campaign compares it with the default rule,
//!   so its boundary answers show as disagreements (`on_edge`,
//!   `on_vertex`). Its `x`, `(vx[j] − vx[i])(testy − vy[i])/(vy[j] − vy[i]) + vx[i]`,
//!   is the textbook's expression for the edge taken from `v[i]` (IEEE `+`
//!   and `×` commute: the same bits), with the same bound
//!   ([`pnpoly_certified`]: off the boundary only, where the two tie rules
//!   agree).
//!
//! # Error bound of the textbook forms
//!
//! The textbook form computes `x = a.x + (p.y - a.y)(b.x - a.x)/(b.y - a.y)`
//! with five roundings: `x` is within about `4u (|a.x| + |b.x - a.x|)`
//! (`u = 2^-24` in f32, `2^-53` in f64) of the exact intersection, so a
//! miscount needs `p` within that distance of an edge. The `y` comparisons
//! are exact.
//!
//! ```
//! use rayproof::geom::Polygon2;
//! use rayproof::query::{crossing, PointInput};
//! use glam::Vec2;
//! let square = Polygon2::new(vec![Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.0), Vec2::new(0.0, 1.0)]).unwrap();
//! let input = PointInput::new(Vec2::new(0.5, 0.5), square).unwrap();
//! assert_eq!(crossing::robust(&input).crossings, Some(1));
//! assert_eq!(crossing::textbook(&input).crossings, 1);
//! ```

use super::{
    Answer, Conventions, ExactVerdict, Form, Location, PointInput, PointInputOf, Test, Tie,
};
use crate::arith::Precision;
use crate::arith::Real;
use crate::arith::Vec2Like;
use crate::arith::real::v2_from_f32;
use crate::bound::{Range, gamma_of};
#[cfg(feature = "rug")]
use crate::exact::{QVec2, RugNum, orient2, orient2_of};
use glam::Vec2;
#[cfg(feature = "rug")]
use rug::Rational;
#[cfg(feature = "rug")]
use std::cmp::Ordering;

/// Crossings counted by the tie rules, and the signed sum of them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Counts {
    /// Edges counted.
    pub crossings: u64,
    /// Upward counted edges minus downward ones: the winding number
    /// (counter-clockwise positive).
    pub winding: i64,
}

/// An exact 2D answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExactCounts {
    /// The counts under the tie rules.
    pub counts: Counts,
    /// Whether `p` lies exactly on an edge or vertex.
    pub on_boundary: bool,
    /// Whether `p` is exactly a vertex.
    pub at_vertex: bool,
}

/// Counts crossings exactly for `p` against the closed polygon `vertices`
/// under the tie rule `tie` (the rug reference), over rationals or, for
/// dyadic inputs over a common denominator, integers.
#[cfg(feature = "rug")]
pub fn reference_counts<T: RugNum>(p: &[T; 2], vertices: &[[T; 2]], tie: Tie) -> ExactCounts {
    let n = vertices.len();
    let right_up = tie == Tie::RightUp;
    let mut counts = Counts {
        crossings: 0,
        winding: 0,
    };
    let mut on_boundary = false;
    let mut at_vertex = false;
    for i in 0..n {
        let a = &vertices[i];
        let b = &vertices[(i + 1) % n];
        let o = orient2_of(p, a, b);
        if a == p {
            at_vertex = true;
        }
        if o.sign() == Ordering::Equal && within(&a[0], &b[0], &p[0]) && within(&a[1], &b[1], &p[1])
        {
            on_boundary = true;
        }
        let (a_above, b_above) = if right_up {
            (a[1] > p[1], b[1] > p[1])
        } else {
            (a[1] >= p[1], b[1] >= p[1])
        };
        if a_above == b_above {
            continue;
        }
        let sign = o.sign();
        let on_edge_counts = !right_up;
        if b_above && (sign == Ordering::Greater || (sign == Ordering::Equal && on_edge_counts)) {
            counts.crossings += 1;
            counts.winding += 1;
        } else if a_above && (sign == Ordering::Less || (sign == Ordering::Equal && on_edge_counts))
        {
            counts.crossings += 1;
            counts.winding -= 1;
        }
    }
    ExactCounts {
        counts,
        on_boundary,
        at_vertex,
    }
}

/// An independent oracle for the tie rules: the counts of the point
/// `p' = p + s(δ, ε)` (`s = −1` for `left_down`, `+1` for `right_up`) for
/// explicit rationals `δ` and `ε` small enough that no vertex height lies
/// between `p.y` and `p'.y` and no intersection moves across `p'.x`,
/// decided with strict comparisons only (nothing is tied at `p'`). The
/// symbolic rules of [`reference_counts`] claim to be exactly this
/// perturbation, so the two must agree everywhere, on the boundary too.
/// Returns `None` if a tie appears at `p'` anyway (which would mean `δ`,
/// `ε` were chosen too large).
#[cfg(feature = "rug")]
pub fn perturbed_counts(p: &QVec2, vertices: &[QVec2], tie: Tie) -> Option<Counts> {
    let n = vertices.len();
    let edges = || (0..n).map(|i| (&vertices[i], &vertices[(i + 1) % n]));
    // ε below the smallest distance from p.y to another vertex height.
    let mut gap_y: Option<Rational> = None;
    for v in vertices {
        if v[1] != p[1] {
            let d = Rational::from(&p[1] - &v[1]).abs();
            if gap_y.as_ref().is_none_or(|g| d < *g) {
                gap_y = Some(d);
            }
        }
    }
    // For each non-horizontal edge spanning the line y = p.y: the gap
    // g = x − p.x of its intersection and its slope dx/dy.
    let mut min_g: Option<Rational> = None;
    let mut max_s = Rational::new();
    for (a, b) in edges() {
        let (lo, hi) = if a[1] <= b[1] { (a, b) } else { (b, a) };
        if a[1] == b[1] || lo[1] > p[1] || hi[1] < p[1] {
            continue;
        }
        let dy = Rational::from(&b[1] - &a[1]);
        let s = Rational::from(&b[0] - &a[0]) / &dy;
        let g = orient2(p, a, b) / &dy;
        if !g.is_zero() {
            let g = g.abs();
            if min_g.as_ref().is_none_or(|m| g < *m) {
                min_g = Some(g);
            }
        }
        let s = s.abs();
        if s > max_s {
            max_s = s;
        }
    }
    let one = Rational::from(1);
    let delta = min_g.clone().map_or(one.clone(), |g| g / 4);
    let damp = Rational::from(&max_s + &one) * 4;
    let mut eps = Rational::from(&delta / &damp);
    if let Some(g) = min_g {
        eps = eps.min(g / &damp);
    }
    if let Some(g) = gap_y {
        eps = eps.min(g / 2);
    }
    let (y, x) = if tie == Tie::RightUp {
        (Rational::from(&p[1] + &eps), Rational::from(&p[0] + &delta))
    } else {
        (Rational::from(&p[1] - &eps), Rational::from(&p[0] - &delta))
    };
    let mut counts = Counts {
        crossings: 0,
        winding: 0,
    };
    for (a, b) in edges() {
        if a[1] == y || b[1] == y {
            return None;
        }
        let (a_above, b_above) = (a[1] > y, b[1] > y);
        if a_above == b_above {
            continue;
        }
        let xi = Rational::from(&y - &a[1]) * Rational::from(&b[0] - &a[0])
            / Rational::from(&b[1] - &a[1])
            + &a[0];
        match xi.cmp(&x) {
            Ordering::Equal => return None,
            Ordering::Greater => {
                counts.crossings += 1;
                counts.winding += if b_above { 1 } else { -1 };
            }
            Ordering::Less => {}
        }
    }
    Some(counts)
}

#[cfg(feature = "rug")]
fn within<T: Ord>(a: &T, b: &T, x: &T) -> bool {
    let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
    lo <= x && x <= hi
}

/// Counts crossings in precision `F` as the textbook does, for `p` against
/// the polygon whose `i`-th of `n` vertices is `vertex(i)` (so callers can
/// pass a projection, or a conversion, without allocating).
pub fn counts_of<F: Real>(p: F::V2, n: usize, vertex: impl Fn(usize) -> F::V2) -> Counts {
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
pub fn f32_counts(p: Vec2, n: usize, vertex: impl Fn(usize) -> Vec2) -> Counts {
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
pub fn f32_certified(p: Vec2, n: usize, vertex: impl Fn(usize) -> Vec2) -> bool {
    certified_near_of::<f32>(p, [0.0, 0.0], n, vertex)
}

/// [`f32_certified`] for a point known only to within `radius` (per
/// coordinate) of the f32 point `p` it is tested at, as the projected hit
/// point of [`super::ray_polygon`]: every `y` comparison must be decided for
/// the whole interval, and each `x ≥ p.x` for the enclosure widened by
/// `radius.y · |slope| + radius.x`.
pub fn f32_certified_near(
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
fn crossing_x_range<F: Real>(p: F::V2, a: F::V2, b: F::V2, radius: [f64; 2]) -> Option<Range> {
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
pub fn certified_near_of<F: Real>(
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

/// The sign of the 2D orientation `(a − p) × (b − p)` (positive when
/// `p, a, b` turn counter-clockwise), exactly: in f64 with the bound
/// `γ₄ (|t₁| + |t₂|)` on its two products (two input roundings, the
/// product, the difference), else in integers over the six coordinates'
/// common exponent (`2w + 4` bits: `i128` up to `w = 62`).
#[inline(always)]
pub fn orient_sign(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> i8 {
    use crate::arith::filter::{SLACK, TINY, gamma64};
    let t1 = (a[0] - p[0]) * (b[1] - p[1]);
    let t2 = (a[1] - p[1]) * (b[0] - p[0]);
    let bound = gamma64(4) * SLACK * (t1.abs() + t2.abs()) + TINY;
    let det = t1 - t2;
    if det > bound {
        1
    } else if det < -bound {
        -1
    } else {
        orient_sign_exact(p, a, b)
    }
}

/// [`orient_sign`]'s exact stage alone.
#[cold]
#[inline(never)]
pub fn orient_sign_exact(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> i8 {
    use crate::arith::{Int, Scaled};
    fn eval<N: Int>(s: &Scaled<6>) -> i8 {
        let (px, py) = (s.get::<N>(0), s.get::<N>(1));
        let (ax, ay) = (s.get::<N>(2) - px, s.get::<N>(3) - py);
        let (bx, by) = (s.get::<N>(4) - px, s.get::<N>(5) - py);
        (ax * by - ay * bx).signum()
    }
    let s = Scaled::new([p[0], p[1], a[0], a[1], b[0], b[1]]);
    // Differences below 2^(w+1), products below 2^(2w+2), their difference
    // below 2^(2w+3): 2w + 4 bits, at most 4200 for f64 inputs (w ≤ 2098,
    // the table in arith::scaled), which with_width! covers.
    crate::with_width!(2 * s.w() + 4, |N| eval::<N>(&s), else unreachable!("2w + 4 ≤ 4200 bits for finite inputs (arith::scaled)"))
}

/// The crossing rules, written once over *oracles*: `side_y(i)` and
/// `side_x(i)` give the sign of `vᵢ − p` in `y` and in `x`, and
/// `orient(i, j)` the sign of the orientation `(vᵢ − p) × (vⱼ − p)`, each
/// `None` when it cannot be decided (a filter); the counts are then `None`
/// too. The exact oracles of [`robust_counts`] and of the robust
/// ray_polygon test (whose point is the rational plane hit) never decline.
///
/// Only an edge whose `y` range holds `p.y` can cross the ray or hold `p`;
/// of those, one entirely right of `p` is crossed (whatever the tie rule:
/// its intersection is strictly right of `p`), one entirely left is not,
/// and only the rest need the orientation.
#[inline(always)]
pub fn count_with(
    n: usize,
    tie: Tie,
    mut side_y: impl FnMut(usize) -> Option<i8>,
    mut side_x: impl FnMut(usize) -> Option<i8>,
    mut orient: impl FnMut(usize, usize) -> Option<i8>,
) -> Option<ExactCounts> {
    let mut counts = Counts {
        crossings: 0,
        winding: 0,
    };
    let (mut on_boundary, mut at_vertex) = (false, false);
    if n == 0 {
        return Some(ExactCounts {
            counts,
            on_boundary,
            at_vertex,
        });
    }
    let right_up = tie == Tie::RightUp;
    // Above the ray by the tie rule: a vertex level with p is above
    // (left_down) or below (right_up).
    let above = |s: i8| if right_up { s > 0 } else { s >= 0 };
    let mut ia = n - 1;
    let mut ya = side_y(ia)?;
    for ib in 0..n {
        let yb = side_y(ib)?;
        let (a, b) = (ia, ib);
        ia = ib;
        let y_apart = (ya > 0 && yb > 0) || (ya < 0 && yb < 0);
        let (a_above, b_above) = (above(ya), above(yb));
        ya = yb;
        if y_apart {
            continue;
        }
        let crossing = a_above != b_above;
        let (xa, xb) = (side_x(a)?, side_x(b)?);
        if xb == 0 && yb == 0 {
            at_vertex = true;
        }
        let count = |counts: &mut Counts| {
            counts.crossings += 1;
            counts.winding += if b_above { 1 } else { -1 };
        };
        if xa > 0 && xb > 0 {
            if crossing {
                count(&mut counts);
            }
            continue;
        }
        if xa < 0 && xb < 0 {
            continue;
        }
        // p is in the edge's closed bounding box.
        let sign = orient(a, b)?;
        if sign == 0 {
            on_boundary = true;
        }
        if crossing {
            // Upward edges count with p to their left, downward ones
            // with p to their right; on the edge, by the tie rule.
            let counted = if b_above {
                sign > 0 || (sign == 0 && !right_up)
            } else {
                sign < 0 || (sign == 0 && !right_up)
            };
            if counted {
                count(&mut counts);
            }
        }
    }
    Some(ExactCounts {
        counts,
        on_boundary,
        at_vertex,
    })
}

#[inline(always)]
fn cmp_sign(v: f64, p: f64) -> i8 {
    i8::from(v > p) - i8::from(v < p)
}

/// The crossing counts of `p` against the polygon whose `i`-th of `n`
/// vertices is `vertex(i)`, decided exactly under the tie rule `tie`: the
/// robust form of the crossing and winding tests. The coordinate
/// comparisons are exact float comparisons; each orientation is
/// [`orient_sign`], computed only for edges that cross the ray or whose
/// bounding box holds `p`.
#[inline]
pub fn robust_counts(
    p: [f64; 2],
    n: usize,
    vertex: impl Fn(usize) -> [f64; 2],
    tie: Tie,
) -> ExactCounts {
    count_with(
        n,
        tie,
        |i| Some(cmp_sign(vertex(i)[1], p[1])),
        |i| Some(cmp_sign(vertex(i)[0], p[0])),
        |i, j| Some(orient_sign(p, vertex(i), vertex(j))),
    )
    .expect("exact oracles never decline")
}

/// [`robust_counts`] for a point query of any precision.
pub fn robust_of<F: Real>(input: &PointInputOf<F>, tie: Tie) -> ExactCounts {
    let v = input.polygon().vertices();
    let f = |q: F::V2| crate::arith::real::v2_f64::<F>(q);
    robust_counts(f(input.point()), v.len(), |i| f(v[i]), tie)
}

/// [`f32_certified`] for a point query.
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
pub fn pnpoly_count(p: Vec2, n: usize, vertex: impl Fn(usize) -> Vec2) -> u64 {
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
pub fn pnpoly_certified(input: &PointInput) -> bool {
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

/// Exact crossing counts for a point query (the rug reference, default tie rule).
#[cfg(feature = "rug")]
pub fn reference(input: &PointInput) -> Counts {
    reference_full(input, Tie::LeftDown).counts
}

/// Exact crossing counts plus the boundary facts (the rug reference), in
/// integers over the coordinates' common power-of-two denominator.
#[cfg(feature = "rug")]
pub fn reference_full<F: Real>(input: &PointInputOf<F>, tie: Tie) -> ExactCounts {
    let v = input.polygon().vertices();
    let mut values = Vec::with_capacity(2 * v.len() + 2);
    values.extend(crate::arith::real::v2_f64::<F>(input.point()));
    for &q in v {
        values.extend(crate::arith::real::v2_f64::<F>(q));
    }
    let ints = crate::exact::dyadic_integer_vec(&values);
    let p = [ints[0].clone(), ints[1].clone()];
    let vertices: Vec<[rug::Integer; 2]> = ints[2..]
        .chunks(2)
        .map(|c| [c[0].clone(), c[1].clone()])
        .collect();
    reference_counts(&p, &vertices, tie)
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
pub fn textbook_f64_certified(input: &PointInput) -> bool {
    let v = input.polygon().vertices();
    certified_near_of::<f64>(
        v2_from_f32::<f64>(input.point()),
        [0.0, 0.0],
        v.len(),
        |i| v2_from_f32::<f64>(v[i]),
    )
}

/// The true location of the point: `boundary`, or `inside`/`outside` by
/// the given fill rule (applied to the unperturbed point, where it is
/// unambiguous).
pub fn location(e: &ExactCounts, inside: bool) -> Location {
    if e.on_boundary {
        Location::Boundary
    } else if inside {
        Location::Inside
    } else {
        Location::Outside
    }
}

/// Decides a [`PointInput`] by crossing parity.
pub struct Crossing;

/// A form's answer from its crossing count: inside iff odd.
fn parity(c: Counts) -> Answer {
    Answer {
        t_exit: None,
        prim: None,
        hit: c.crossings % 2 == 1,
        t: None,
        winding: None,
        crossings: Some(c.crossings),
    }
}

/// The verdict of crossing counts (`winding`: by the nonzero rule,
/// reporting the winding number; else by parity, reporting the count).
pub fn verdict_from_counts(e: &ExactCounts, winding: bool) -> super::Robust {
    let hit = if winding {
        e.counts.winding != 0
    } else {
        e.counts.crossings % 2 == 1
    };
    super::Robust {
        hit,
        location: Some(location(e, hit)),
        winding: winding.then_some(e.counts.winding),
        crossings: (!winding).then_some(e.counts.crossings),
        ..super::Robust::default()
    }
}

/// The robust form: the exact crossing count and location, by
/// [`robust_counts`] under the default tie rule.
pub fn robust(input: &PointInput) -> super::Robust {
    verdict_from_counts(&robust_of(input, Tie::LeftDown), false)
}

impl Test for Crossing {
    type Input<F: Real> = PointInputOf<F>;
    const NAME: &'static str = "crossing";
    const PLANAR: bool = true;
    const CONVENTIONS: &'static [super::Convention] = super::PLANAR_CONVENTIONS;
    const FIELDS: &'static [&'static str] = PointInput::FIELDS;

    fn read<F: Real>(
        fields: &crate::case::Fields,
    ) -> Result<PointInputOf<F>, crate::case::CaseError> {
        PointInputOf::read(fields)
    }
    fn write<F: Real>(i: &PointInputOf<F>, m: &mut serde_json::Map<String, serde_json::Value>) {
        i.write(m)
    }
    fn map<F: Real, G: Real>(
        i: &PointInputOf<F>,
        pos: &dyn Fn(F) -> G,
        _dir: &dyn Fn(F) -> G,
    ) -> Option<PointInputOf<G>> {
        i.map(pos)
    }
    fn probe<F: Real>(i: &PointInputOf<F>) -> super::Probe<F> {
        super::Probe::Point(i.point())
    }
    fn with_probe<F: Real>(i: &PointInputOf<F>, p: super::Probe<F>) -> Option<PointInputOf<F>> {
        i.with_probe(p)
    }
    fn exact<F: Real>(input: &PointInputOf<F>, c: &Conventions) -> ExactVerdict {
        ExactVerdict::from_robust(
            &verdict_from_counts(&robust_of(input, c.tie), false),
            None,
            None,
        )
    }
    fn robust(input: &PointInput, c: &Conventions) -> super::Robust {
        verdict_from_counts(&robust_of(input, c.tie), false)
    }
    fn robust64(input: &PointInput, c: &Conventions) -> super::RobustOf<f64> {
        super::without_t(&Self::robust(input, c))
    }
    #[cfg(feature = "rug")]
    fn reference<F: Real>(input: &PointInputOf<F>, c: &Conventions) -> ExactVerdict {
        ExactVerdict::from_robust(
            &verdict_from_counts(&reference_full(input, c.tie), false),
            None,
            None,
        )
    }
    fn forms() -> &'static [Form<PointInput>] {
        const FORMS: &[Form<PointInput>] = &[
            Form::new(
                "textbook",
                Precision::F32,
                |i| parity(textbook(i)),
                textbook_certified,
            )
            .with_tie(Tie::LeftDown),
            Form::new(
                "textbook_f64",
                Precision::F64,
                |i| parity(textbook_f64(i)),
                textbook_f64_certified,
            )
            .with_tie(Tie::LeftDown),
            Form::new(
                "pnpoly",
                Precision::F32,
                |i| {
                    let v = i.polygon().vertices();
                    let toggles = pnpoly_count(i.point(), v.len(), |k| v[k]);
                    parity(Counts {
                        crossings: toggles,
                        winding: 0,
                    })
                },
                pnpoly_certified,
            )
            .with_tie(Tie::RightUp),
        ];
        FORMS
    }
    fn classes() -> &'static [crate::harness::generate::Class<PointInput>] {
        classes::POLYGON
    }
    const F64_BASES: &'static [(&'static str, &'static str)] = F64_BASES;
    const AROUND: &'static [(&'static str, &'static str)] = AROUND;
    #[cfg(feature = "rug")]
    fn oracle_checks(i: &PointInput, _: &ExactVerdict, simple: bool) -> Vec<String> {
        oracle_checks(i, simple)
    }
    #[cfg(feature = "rug")]
    fn margin(i: &PointInput) -> f64 {
        margin::point_margin(i)
    }
    const BOUNDARY: &'static [super::Location] = &[super::Location::Boundary];
}

/// The f64-only classes of the 2D tests and the f32 classes they start from.
pub(crate) const F64_BASES: &[(&str, &str)] = &[
    ("near_boundary_f64", "on_vertex"),
    ("far_offset_f64", "on_edge"),
    ("huge_tiny_f64", "random"),
];

/// What the maps of the 2D tests are drawn around.
pub(crate) const AROUND: &[(&str, &str)] = &[("edge", "on_edge"), ("vertex", "on_vertex")];

/// The independent oracles of the 2D tests, on one input: crossing parity
/// against winding parity (and, on a simple polygon, against `winding ≠
/// 0`), the tie rules against an explicitly perturbed point, and off the
/// boundary the `+x` ray against the `+y` ray. Any message is a bug.
#[cfg(feature = "rug")]
pub(crate) fn oracle_checks(i: &PointInput, simple: bool) -> Vec<String> {
    let mut problems = Vec::new();
    let e = reference_full(i, Tie::LeftDown);
    let c = e.counts;
    if c.crossings % 2 != c.winding.rem_euclid(2) as u64 {
        problems.push(format!(
            "crossing parity {} != winding parity {}",
            c.crossings, c.winding
        ));
    }
    let p = crate::exact::q2(i.point());
    let v: Vec<crate::exact::QVec2> = i
        .polygon()
        .vertices()
        .iter()
        .map(|&v| crate::exact::q2(v))
        .collect();
    for tie in [Tie::LeftDown, Tie::RightUp] {
        let rules = reference_counts(&p, &v, tie).counts;
        let perturbed = perturbed_counts(&p, &v, tie);
        if perturbed != Some(rules) {
            problems.push(format!(
                "the {tie:?} tie rules give {} crossings (winding {}), the explicitly perturbed point {:?}",
                rules.crossings, rules.winding, perturbed
            ));
        }
    }
    if simple && (c.crossings % 2 == 1) != (c.winding != 0) {
        problems.push(format!(
            "simple polygon: crossings {} but winding {}",
            c.crossings, c.winding
        ));
    }
    if !e.on_boundary {
        // Off the boundary the answer cannot depend on the ray's
        // direction: cast towards +y instead (swap the axes, which
        // reverses orientation) and compare.
        let swap = |v: Vec2| Vec2::new(v.y, v.x);
        let polygon =
            crate::geom::Polygon2::new(i.polygon().vertices().iter().map(|&v| swap(v)).collect());
        let transposed = polygon
            .and_then(|p| PointInput::new(swap(i.point()), p))
            .expect("swapping keeps the input valid");
        let t = reference(&transposed);
        if t.winding != -c.winding || t.crossings % 2 != c.crossings % 2 {
            problems.push(format!(
                "ray towards +x gives winding {} ({} crossings), towards +y {} ({})",
                c.winding, c.crossings, -t.winding, t.crossings
            ));
        }
    }
    problems
}

/// The generator classes.
pub mod classes;
/// The margin (how far from the decision's boundary).
#[cfg(feature = "rug")]
pub mod margin;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Polygon2;

    fn input(p: [f32; 2], v: &[[f32; 2]]) -> PointInput {
        let polygon = Polygon2::new(v.iter().map(|&q| Vec2::from(q)).collect()).unwrap();
        PointInput::new(Vec2::from(p), polygon).unwrap()
    }

    fn exact_under(i: &PointInput, tie: Tie) -> bool {
        let c = Conventions {
            tie,
            ..Conventions::default()
        };
        <Crossing as Test>::exact(i, &c).hit
    }

    const SQUARE: [[f32; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];

    #[test]
    fn pnpoly_decides_the_lecture_examples() {
        assert!(pnpoly(&input([0.5, 0.5], &SQUARE)));
        assert!(!pnpoly(&input([1.5, 0.5], &SQUARE)));
        // The star pentagon's centre: two crossings, outside by parity.
        let star = [
            [0.0, 10.0],
            [-6.0, -8.0],
            [10.0, 3.0],
            [-10.0, 3.0],
            [6.0, -8.0],
        ];
        let centre = input([0.0, 0.0], &star);
        assert!(!pnpoly(&centre));
        let v = centre.polygon().vertices();
        assert_eq!(pnpoly_count(centre.point(), v.len(), |k| v[k]), 2);
        assert!(pnpoly(&input([0.0, 8.0], &star)), "a tip of the star");
        // A vertex on the ray whose edges go down and up: counted once.
        assert!(pnpoly(&input(
            [0.0, 0.0],
            &[[-1.0, -1.0], [2.0, 0.0], [-1.0, 1.0]]
        )));
        // Spikes touching the ray from above and from below: parity kept.
        assert!(!pnpoly(&input(
            [0.0, 0.0],
            &[[2.0, 0.0], [3.0, 1.0], [1.0, 1.0]]
        )));
        assert!(!pnpoly(&input(
            [0.0, 0.0],
            &[[2.0, 0.0], [1.0, -1.0], [3.0, -1.0]]
        )));
        assert!(pnpoly_certified(&input([0.5, 0.5], &SQUARE)));
        assert!(pnpoly_certified(&centre));
    }

    #[test]
    fn pnpoly_decides_the_boundary_as_the_point_nudged_right_and_up() {
        // The unit square's left and bottom edges and its (0, 0) corner are
        // inside, the right and top edges and the other corners outside:
        // the half-open [0, 1) × [0, 1). The default rule decides the
        // mirror, (0, 1] × (0, 1]; the corners (1, 0) and (0, 1) are
        // outside by both.
        for (p, inside, by_default) in [
            ([0.0, 0.5], true, false),
            ([1.0, 0.5], false, true),
            ([0.5, 0.0], true, false),
            ([0.5, 1.0], false, true),
            ([0.0, 0.0], true, false),
            ([1.0, 1.0], false, true),
            ([1.0, 0.0], false, false),
            ([0.0, 1.0], false, false),
        ] {
            let i = input(p, &SQUARE);
            assert_eq!(pnpoly(&i), inside, "{p:?}");
            assert_eq!(exact_under(&i, Tie::RightUp), inside, "{p:?}");
            assert_eq!(exact_under(&i, Tie::LeftDown), by_default, "{p:?}");
            assert!(!pnpoly_certified(&i), "{p:?} is on the boundary");
        }
    }

    #[test]
    fn pnpoly_agrees_with_the_exact_right_up_rule_where_its_arithmetic_is_exact() {
        // Polygons on a small grid with slopes that divide exactly, every
        // point of a finer grid (boundary points included): the
        // intersection x is computed exactly, so PNPOLY is the exact
        // right/up rule.
        let polygons: [&[[f32; 2]]; 4] = [
            &[[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [2.0, 4.0], [0.0, 2.0]],
            &[[0.0, 0.0], [4.0, 4.0], [0.0, 4.0], [4.0, 0.0]],
            &[
                [-2.0, -2.0],
                [2.0, -2.0],
                [2.0, 0.0],
                [0.0, 0.0],
                [0.0, 2.0],
                [-2.0, 2.0],
            ],
            &[[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [1.0, 0.0], [0.0, 2.0]],
        ];
        let (mut boundary, mut differs_from_default) = (0, 0);
        for v in polygons {
            for xi in -6..=10 {
                for yi in -6..=10 {
                    let p = [xi as f32 * 0.5, yi as f32 * 0.5];
                    let i = input(p, v);
                    let right_up = exact_under(&i, Tie::RightUp);
                    assert_eq!(pnpoly(&i), right_up, "{p:?} in {v:?}");
                    if <Crossing as Test>::robust(&i, &Conventions::default()).location
                        == Some(Location::Boundary)
                    {
                        boundary += 1;
                        differs_from_default +=
                            usize::from(right_up != exact_under(&i, Tie::LeftDown));
                    }
                }
            }
        }
        assert!(
            boundary > 50 && differs_from_default > 20,
            "{boundary} {differs_from_default}"
        );
    }
}

//! The robust crossing count: the crossing rules written once over sign
//! oracles ([`count_with`]), decided by an f64 filter with an exact stage
//! behind it.

use super::*;

/// The sign of the 2D orientation `(a − p) × (b − p)` (positive when
/// `p, a, b` turn counter-clockwise), exactly: in f64 with the bound
/// `γ₄ (|t₁| + |t₂|)` on its two products (two input roundings, the
/// product, the difference), else in integers over the six coordinates'
/// common exponent (`2w + 4` bits: `i128` up to `w = 62`).
#[inline(always)]
pub(crate) fn orient_sign(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> i8 {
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

/// `orient_sign`'s exact stage alone.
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
    crate::arith::scaled::with_width!(2 * s.w() + 4, |N| eval::<N>(&s), else unreachable!("2w + 4 ≤ 4200 bits for finite inputs (arith::scaled)"))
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
pub(crate) fn count_with(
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
pub(super) fn cmp_sign(v: f64, p: f64) -> i8 {
    i8::from(v > p) - i8::from(v < p)
}

/// The crossing counts of `p` against the polygon whose `i`-th of `n`
/// vertices is `vertex(i)`, decided exactly under the tie rule `tie`: the
/// robust form of the crossing and winding tests. The coordinate
/// comparisons are exact float comparisons; each orientation is
/// [`orient_sign`], computed only for edges that cross the ray or whose
/// bounding box holds `p`.
#[inline]
pub(crate) fn robust_counts(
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

/// `robust_counts` for a point query of any precision.
pub fn robust_of<F: Real>(input: &PointInputOf<F>, tie: Tie) -> ExactCounts {
    let v = input.polygon().vertices();
    let f = |q: F::V2| crate::arith::real::v2_f64::<F>(q);
    robust_counts(f(input.point()), v.len(), |i| f(v[i]), tie)
}

/// The robust form: the exact crossing count and location, by
/// `robust_counts` under the default tie rule.
pub fn robust(input: &PointInput) -> crate::query::Robust {
    verdict_from_counts(&robust_of(input, Tie::LeftDown), false)
}

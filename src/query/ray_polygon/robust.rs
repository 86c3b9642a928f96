//! The robust ray–polygon test: an f64 filter with the same enclosures
//! as the forms' certificate, and an integer exact stage behind it.

use super::*;

// ------------------------------------------------------------ robust form

/// A ray–polygon query in f64 coordinates (f32 inputs convert exactly):
/// the polygon as its vertex count and an accessor, so that no copy of it
/// is made.
#[derive(Clone, Copy)]
pub struct Coords<V: Fn(usize) -> [f64; 3]> {
    /// `R`.
    pub origin: [f64; 3],
    /// `D`.
    pub dir: [f64; 3],
    /// The number of vertices (at least 3).
    pub n: usize,
    /// Vertex `i`.
    pub vertex: V,
    /// `tmin` (finite).
    pub tmin: f64,
    /// `tmax` (finite or `+∞`).
    pub tmax: f64,
    /// The 2D rule.
    pub rule: Rule,
    /// One- or two-sided, and the 2D tie rule.
    pub conventions: crate::query::Conventions,
}

/// The robust verdict and the exact `t` of a hit when asked.
pub(super) type Decided<P> = (RobustOf<P>, Option<Fraction>);

/// The verdict of a decided plane hit and 2D count: shared by both stages.
pub(super) fn verdict_from_counts<P: Real>(
    rule: Rule,
    e: &crossing::ExactCounts,
    flipped: bool,
    front: bool,
    t: impl FnOnce() -> P,
) -> RobustOf<P> {
    let inside = rule.inside(&e.counts);
    let mut r = RobustOf::<P> {
        front_face: Some(front),
        ..RobustOf::default()
    };
    fill_counts(&mut r.winding, &mut r.crossings, rule, e.counts, flipped);
    r.location = if e.at_vertex {
        Some(Location::Vertex)
    } else if e.on_boundary {
        Some(Location::Edge)
    } else if inside {
        Some(Location::Interior)
    } else {
        None
    };
    if inside {
        r.hit = true;
        r.t = Some(t());
    }
    r
}

/// The f64 filter (module doc: the same enclosures as the f32
/// certificate, in f64). `None` when some decision is left to the exact stage.
pub(super) fn filter<P: Real, V: Fn(usize) -> [f64; 3]>(q: &Coords<V>) -> Option<RobustOf<P>> {
    use crate::arith::filter::{SLACK, TINY, U64, gamma64 as g64, sign};
    use crate::arith::vec::{cross, dot, sub};
    let m = q.n;
    let (o, d) = (q.origin, q.dir);
    // Newell normal and its per-component bound: each term a product
    // (rounded for f64 inputs), a difference and up to m − 1 sums.
    let mut nrm = [0.0f64; 3];
    let mut perm = [0.0f64; 3];
    let mut a = (q.vertex)(m - 1);
    for i in 0..m {
        let b = (q.vertex)(i);
        let c = cross(a, b);
        for k in 0..3 {
            let (x, y) = ((k + 1) % 3, (k + 2) % 3);
            nrm[k] += c[k];
            perm[k] += (a[x] * b[y]).abs() + (b[x] * a[y]).abs();
        }
        a = b;
    }
    let en = perm.map(|p| g64(m as u32 + 2) * p * SLACK + TINY * 2.0 * m as f64);
    let axis = dominant_axis(nrm.map(f64::abs));
    let low = nrm[axis].abs() - en[axis];
    if !(low > 0.0 && (0..3).all(|c| c == axis || nrm[c].abs() + en[c] < low)) {
        return None;
    }
    let den = dot(nrm, d);
    let den_err = ((0..3).map(|k| d[k].abs() * en[k]).sum::<f64>()
        + g64(3) * (0..3).map(|k| (nrm[k] * d[k]).abs()).sum::<f64>())
        * SLACK
        + TINY;
    let front = sign(den, den_err)? < 0;
    if q.conventions.cull == Cull::Back && !front {
        return Some(RobustOf {
            front_face: Some(false),
            ..RobustOf::default()
        });
    }
    let w = sub((q.vertex)(0), o);
    let num = dot(nrm, w);
    let num_err = ((0..3).map(|k| w[k].abs() * en[k]).sum::<f64>() * (1.0 + 2.0 * U64)
        + g64(4) * (0..3).map(|k| (nrm[k] * w[k]).abs()).sum::<f64>())
        * SLACK
        + TINY;
    // The quotient may underflow (f64 inputs): TINY for it, so that a `t`
    // below the least f64 (whose hit point can still lie far from the
    // origin, `t·D` being a normal number) is never taken as 0 or as the
    // subnormal it rounds to.
    let t = num / den;
    let gap = den.abs() - den_err;
    let t_err = (num_err / gap + num.abs() * den_err / (gap * den.abs()) + 2.0 * U64 * t.abs())
        * SLACK
        + TINY;
    if !(t.is_finite() && t_err.is_finite()) {
        return None;
    }
    let below = t + t_err < q.tmin;
    let above = q.tmax != f64::INFINITY && t - t_err > q.tmax;
    if below || above {
        return Some(RobustOf {
            front_face: Some(front),
            ..RobustOf::default()
        });
    }
    if t - t_err < q.tmin || (q.tmax != f64::INFINITY && t + t_err > q.tmax) {
        return None;
    }
    // The plane point, projected, and its error radius per coordinate.
    let (i, j) = kept(axis);
    let p = [o[i] + t * d[i], o[j] + t * d[j]];
    let r = [
        (d[i].abs() * t_err + g64(2) * (o[i].abs() + (t * d[i]).abs())) * SLACK + TINY,
        (d[j].abs() * t_err + g64(2) * (o[j].abs() + (t * d[j]).abs())) * SLACK + TINY,
    ];
    let v2 = |k: usize| {
        let v = (q.vertex)(k);
        [v[i], v[j]]
    };
    let side_x = |k: usize| sign(v2(k)[0] - p[0], r[0] * SLACK);
    let side_y = |k: usize| sign(v2(k)[1] - p[1], r[1] * SLACK);
    let orient = |ka: usize, kb: usize| {
        let (a, b) = (v2(ka), v2(kb));
        let t1 = (a[0] - p[0]) * (b[1] - p[1]);
        let t2 = (a[1] - p[1]) * (b[0] - p[0]);
        let bound = (g64(4) * (t1.abs() + t2.abs())
            + (b[0] - a[0]).abs() * r[1]
            + (b[1] - a[1]).abs() * r[0])
            * SLACK
            + TINY;
        sign(t1 - t2, bound)
    };
    let e = crossing::count_with(m, q.conventions.tie, side_y, side_x, orient)?;
    let known_t = crate::arith::certain_round::<P>(t, t_err);
    if q.rule.inside(&e.counts) && known_t.is_none() {
        return None;
    }
    Some(verdict_from_counts(
        q.rule,
        &e,
        nrm[axis] < 0.0,
        front,
        || known_t.expect("checked above"),
    ))
}

pub(super) fn exact_run<N: Int, P: Real, V: Fn(usize) -> [f64; 3]>(
    q: &Coords<V>,
    s: &Scale,
    fraction: bool,
) -> Decided<P> {
    use crate::arith::vec::{add, cross, dot, is_zero, sub};
    let m = q.n;
    // The vertices as integers, converted once (on the stack for small
    // polygons).
    const STACK: usize = 16;
    let mut small = [[N::ZERO; 3]; STACK];
    let mut large = Vec::new();
    // The f64 widths beyond Wide<32> (kilobytes a vertex) go to the heap.
    let ints: &[[N; 3]] = if m <= STACK && N::BITS <= 2048 {
        for (k, slot) in small.iter_mut().enumerate().take(m) {
            *slot = s.int3::<N>((q.vertex)(k));
        }
        &small[..m]
    } else {
        large.extend((0..m).map(|k| s.int3::<N>((q.vertex)(k))));
        &large
    };
    let v = |k: usize| ints[k];
    let mut nrm = [N::ZERO; 3];
    for k in 0..m {
        nrm = add(nrm, cross(v(k), v((k + 1) % m)));
    }
    if is_zero(nrm) {
        return (
            RobustOf {
                location: Some(Location::Degenerate),
                ..RobustOf::default()
            },
            None,
        );
    }
    let (o, d) = (s.int3::<N>(q.origin), s.int3::<N>(q.dir));
    let mut den = dot(nrm, d);
    if den.is_zero() {
        return (
            RobustOf {
                location: Some(Location::Parallel),
                ..RobustOf::default()
            },
            None,
        );
    }
    let front = den.signum() < 0;
    let miss = RobustOf::<P> {
        front_face: Some(front),
        ..RobustOf::default()
    };
    if q.conventions.cull == Cull::Back && !front {
        return (miss, None);
    }
    let mut num = dot(nrm, sub(v(0), o));
    if front {
        (num, den) = (-num, -den);
    }
    let inside = ratio_cmp(num, den, q.tmin) != Ordering::Less
        && (q.tmax == f64::INFINITY || ratio_cmp(num, den, q.tmax) != Ordering::Greater);
    if !inside {
        return (miss, None);
    }
    // |n_k| compared exactly; the lowest axis on a tie.
    let abs = |x: N| if x.signum() < 0 { -x } else { x };
    let mut axis = 0;
    for c in 1..3 {
        if (abs(nrm[c]) - abs(nrm[axis])).signum() > 0 {
            axis = c;
        }
    }
    let (i, j) = kept(axis);
    // The plane point is NP / den (den > 0).
    let np = [o[i] * den + num * d[i], o[j] * den + num * d[j]];
    let v2 = |k: usize| {
        let x = v(k);
        [x[i], x[j]]
    };
    let side_x = |k: usize| Some((v2(k)[0] * den - np[0]).signum());
    let side_y = |k: usize| Some((v2(k)[1] * den - np[1]).signum());
    let orient = |ka: usize, kb: usize| {
        let (a, b) = (v2(ka), v2(kb));
        let ab = a[0] * b[1] - a[1] * b[0];
        let e = [b[0] - a[0], b[1] - a[1]];
        Some((den * ab + (e[0] * np[1] - e[1] * np[0])).signum())
    };
    let e =
        crossing::count_with(m, q.conventions.tie, side_y, side_x, orient).expect("exact oracles");
    let r = verdict_from_counts(q.rule, &e, nrm[axis].signum() < 0, front, || {
        ratio_round::<N, P>(num, den)
    });
    let f = (fraction && r.hit).then(|| Fraction::from_ints(num, den));
    (r, f)
}

pub(super) fn exact_stage<P: Real, V: Fn(usize) -> [f64; 3]>(
    q: &Coords<V>,
    fraction: bool,
) -> Option<Decided<P>> {
    let s = Scale::of(
        q.origin
            .into_iter()
            .chain(q.dir)
            .chain((0..q.n).flat_map(|k| (q.vertex)(k))),
    );
    // Module doc of the robust form: 5w + L + 8 bits, L = ⌈log2 n⌉ + 1.
    let l = usize::BITS - q.n.leading_zeros() + 1;
    crate::arith::scaled::with_width!(5 * s.w() + l + 8, |N| Some(exact_run::<N, P, V>(q, &s, fraction)), else None)
}

/// The ray–polygon test decided exactly, `t` correctly rounded to `P`:
/// the f64 filter, then the exact stage for what it leaves undecided.
/// Always `Some` for finite f32 or f64 inputs (the `Option` is the width
/// test's).
///
/// The exact stage works on integers over the query's common exponent
/// (`|X| < 2^w`): the Newell normal below `2^(2w+L)` (`L = ⌈log2 n⌉ + 1`),
/// `n · D` and `n · (v₀ − R)` below `2^(3w+L+3)`, the plane point as
/// `NP / den` with `NP` below `2^(4w+L+4)`, its coordinate comparisons
/// `v·den − NP`, and the projected orientation as
/// `den · (a × b) + (b − a) × NP` (`= den · orient(P, a, b)`, degree 5)
/// below `2^(5w+L+7)`: `5w + L + 8` bits, at most 1460 for f32 inputs
/// (`w ≤ 277`, `L ≤ 65`) and 10563 for f64 inputs (`w ≤ 2098`), which
/// `Wide<168>` holds (the table in `arith::scaled`).
///
/// The filter's enclosures carry an absolute `TINY` per f64 operation
/// that can underflow (the quotient `t̂` included), so a hit at a `t`
/// that rounds to 0 or to a subnormal is decided by the exact stage,
/// which compares and rounds the exact ratio.
pub fn robust_query<P: Real, V: Fn(usize) -> [f64; 3]>(q: &Coords<V>) -> Option<RobustOf<P>> {
    filter::<P, V>(q).or_else(|| exact_stage::<P, V>(q, false).map(|x| x.0))
}

/// The exact stage alone (no filter), with the exact `t` of a hit as a
/// fraction when `fraction`.
pub fn robust_exact<P: Real, V: Fn(usize) -> [f64; 3]>(
    q: &Coords<V>,
    fraction: bool,
) -> Option<Decided<P>> {
    exact_stage::<P, V>(q, fraction)
}

/// The robust query of an input of any precision.
pub fn query_of<F: Real>(
    input: &InputOf<F>,
    conventions: crate::query::Conventions,
) -> Coords<impl Fn(usize) -> [f64; 3] + '_> {
    use crate::arith::real::v3_f64;
    let v = input.polygon.vertices();
    Coords {
        origin: v3_f64::<F>(input.ray.origin()),
        dir: v3_f64::<F>(input.ray.dir()),
        n: v.len(),
        vertex: move |k| v3_f64::<F>(v[k]),
        tmin: input.interval.tmin().to_f64(),
        tmax: input.interval.tmax().to_f64(),
        rule: input.rule,
        conventions,
    }
}

/// The robust form under the default conventions: the exact verdict,
/// `t` the f32 nearest to the exact plane parameter.
pub fn robust(input: &Input) -> crate::query::Robust {
    robust_query::<f32, _>(&query_of(input, crate::query::Conventions::default()))
        .expect("f32 inputs always fit the exact stage")
}

/// The exact verdict of an input of any precision by the fast exact
/// arithmetic, `t` as a fraction.
pub fn exact_verdict_of<F: Real>(
    input: &InputOf<F>,
    c: &crate::query::Conventions,
) -> ExactVerdict {
    let q = query_of(input, *c);
    match robust_query::<F, _>(&q) {
        Some(r) if !r.hit => ExactVerdict::from_robust(&r, None, None),
        _ => match robust_exact::<F, _>(&q, true) {
            Some((r, t)) => ExactVerdict::from_robust(&r, t, None),
            None => fallback(input, c),
        },
    }
}

#[cfg(feature = "rug")]
pub(super) fn fallback<F: Real>(input: &InputOf<F>, c: &crate::query::Conventions) -> ExactVerdict {
    reference_of(input, c)
}

#[cfg(not(feature = "rug"))]
pub(super) fn fallback<F: Real>(_: &InputOf<F>, _: &crate::query::Conventions) -> ExactVerdict {
    unreachable!("5w + L + 8 ≤ 10563 bits for finite inputs: the exact stage always decides")
}

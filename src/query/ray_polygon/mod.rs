//! Ray versus 3D polygon: ray–plane intersection, drop the dominant axis,
//! then a 2D point-in-polygon test (slide 33).
//!
//! # What it decides
//!
//! The polygon's plane passes through its first vertex `v₀` with the Newell
//! normal `n = Σ vᵢ × vᵢ₊₁` (for a planar polygon, twice its area times the
//! unit normal; for a non-planar one this *defines* the plane used). The ray
//! meets the plane at `t = n · (v₀ − R) / (n · D)`; `n · D = 0` is a miss
//! located `parallel` (a ray lying in the plane included) and `n = 0` a miss
//! located `degenerate`. `t` must lie in `[tmin, tmax]`. The hit point and
//! the polygon are projected by dropping the axis `k` of the largest `|nₖ|`
//! (the lowest such axis on a tie), keeping the other two in cyclic order
//! (`y,z` / `z,x` / `x,y`), and the 2D test of the case's `rule` decides:
//! odd [`super::crossing`] count, or non-zero [`super::winding`] number,
//! with those tests' tie rules (a boundary point counts as nudged left and
//! down in the projection). The winding number is reported relative to the
//! polygon's own orientation (multiplied by the sign of `nₖ`).
//!
//! `exact.location`: `interior` when the exact point is strictly inside by
//! the rule, `edge` or `vertex` when it lies exactly on the boundary
//! (whatever the tie rule then decides), none when it is outside.
//!
//! # Error bound of the f32 form
//!
//! The f32 Newell normal of `m` vertices is within `γ(m + 1)` of its
//! permanent per component (`Σ |vᵢ,ⱼ vᵢ₊₁,ₖ| + |vᵢ,ₖ vᵢ₊₁,ⱼ|`); `t` carries
//! that error and the dot products' roundings; the f32 hit point
//! `R + t̂ D` lies within `2u (|p| + |t̂ D|) + |t̂ − t| |D|` of the exact one
//! per component, and the 2D test adds the crossing test's bound for that
//! enclosure. A wrong answer needs the exact point that close to an edge, a
//! near-tie between the largest normal components (a different projection),
//! or `t` that close to `tmin`/`tmax`. [`textbook_certified`] implements it;
//! overflowing or underflowing normals (coordinates near `1e±19`) are not
//! certified.

use super::crossing::{self, Counts};
#[cfg(feature = "rug")]
use super::in_interval;
use super::{Answer, Cull, ExactVerdict, Form, Location, RobustOf, Test};
use crate::arith::Precision;
use crate::arith::Real;
use crate::arith::{Fraction, Int, Scale, ratio_cmp, ratio_round};
use crate::bound::{F64_SLACK, Range, U32, UNDERFLOW, f64x3, gamma32};
#[cfg(feature = "rug")]
use crate::exact::{QVec2, QVec3, axpy3, cross3, dot3, interval_of, q3_of, sub3};
use crate::geom::{IntervalOf, Polygon3Of, RayOf};
use glam::{Vec2, Vec3};
#[cfg(feature = "rug")]
use rug::Rational;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;

/// Which 2D test decides.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Rule {
    /// Even-odd crossing count.
    Crossing,
    /// Non-zero winding number.
    Winding,
}

impl Rule {
    /// The name used in case files.
    pub fn name(self) -> &'static str {
        match self {
            Rule::Crossing => "crossing",
            Rule::Winding => "winding",
        }
    }
    fn inside(self, c: &Counts) -> bool {
        match self {
            Rule::Crossing => c.crossings % 2 == 1,
            Rule::Winding => c.winding != 0,
        }
    }
}

/// A ray against a 3D polygon.
#[derive(Debug, Clone, PartialEq)]
pub struct InputOf<F: Real> {
    /// The ray.
    pub ray: RayOf<F>,
    /// The parameter interval searched.
    pub interval: IntervalOf<F>,
    /// The polygon.
    pub polygon: Polygon3Of<F>,
    /// The 2D rule.
    pub rule: Rule,
}

/// An f32 ray–polygon query.
pub type Input = InputOf<f32>;

/// The axis of the largest `|nₖ|`, lowest on a tie.
fn dominant_axis<T: PartialOrd>(abs: [T; 3]) -> usize {
    let mut k = 0;
    for i in 1..3 {
        if abs[i] > abs[k] {
            k = i;
        }
    }
    k
}

/// The two coordinates kept when axis `k` is dropped, in cyclic order.
fn kept(k: usize) -> (usize, usize) {
    ((k + 1) % 3, (k + 2) % 3)
}

/// The exact plane hit and projection, before the 2D test.
#[derive(Debug, Clone, PartialEq)]
#[cfg(feature = "rug")]
pub struct ExactPlaneHit {
    /// Ray parameter of the plane hit.
    pub t: Rational,
    /// The hit point.
    pub point: QVec3,
    /// The dropped axis.
    pub axis: usize,
    /// The projected point.
    pub point2: QVec2,
    /// The projected polygon.
    pub polygon2: Vec<QVec2>,
    /// Whether `n_axis < 0` (the projection reverses orientation).
    pub flipped: bool,
    /// Whether the ray meets the front face (`n · D < 0`).
    pub front: bool,
}

/// Why the exact plane step found no hit: where the miss lies (`parallel`,
/// `degenerate`, or none for a plane hit outside the interval or a culled
/// back face) and, when the ray meets the plane, whether from the front.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneMiss {
    /// `parallel`, `degenerate`, or `None`.
    pub location: Option<Location>,
    /// `n · D < 0`, when `n · D ≠ 0`.
    pub front_face: Option<bool>,
}

/// Ray–plane intersection and projection, exactly (the rug reference).
#[cfg(feature = "rug")]
pub fn reference_plane<F: Real>(
    input: &InputOf<F>,
    cull: Cull,
) -> Result<ExactPlaneHit, PlaneMiss> {
    let v: Vec<QVec3> = input
        .polygon
        .vertices()
        .iter()
        .map(|&p| q3_of::<F>(p))
        .collect();
    let o = q3_of::<F>(input.ray.origin());
    let d = q3_of::<F>(input.ray.dir());
    let mut n: QVec3 = Default::default();
    for i in 0..v.len() {
        let c = cross3(&v[i], &v[(i + 1) % v.len()]);
        for k in 0..3 {
            n[k] += &c[k];
        }
    }
    let miss = |location, front_face| PlaneMiss {
        location,
        front_face,
    };
    if n.iter().all(|x| x.is_zero()) {
        return Err(miss(Some(Location::Degenerate), None));
    }
    let denom = dot3(&n, &d);
    if denom.is_zero() {
        return Err(miss(Some(Location::Parallel), None));
    }
    let front = denom.is_negative();
    if cull == Cull::Back && !front {
        return Err(miss(None, Some(false)));
    }
    let t = dot3(&n, &sub3(&v[0], &o)) / denom;
    let (tmin, tmax) = interval_of(&input.interval);
    if !in_interval(&t, &tmin, &tmax) {
        return Err(miss(None, Some(front)));
    }
    let point = axpy3(&o, &t, &d);
    let axis = dominant_axis(n.each_ref().map(|x| Rational::from(x.abs_ref())));
    let (i, j) = kept(axis);
    let point2 = [point[i].clone(), point[j].clone()];
    let polygon2 = v.iter().map(|p| [p[i].clone(), p[j].clone()]).collect();
    Ok(ExactPlaneHit {
        t,
        point,
        axis,
        point2,
        polygon2,
        flipped: n[axis].is_negative(),
        front,
    })
}

/// The rug reference's verdict under the given conventions.
#[cfg(feature = "rug")]
pub fn reference_of<F: Real>(input: &InputOf<F>, conventions: &super::Conventions) -> ExactVerdict {
    reference_from(reference_plane(input, conventions.cull), input, conventions)
}

/// [`reference_of`] from the plane step's result (for callers that also
/// need it, as the campaign's margins do).
#[cfg(feature = "rug")]
pub fn reference_from<F: Real>(
    plane: Result<ExactPlaneHit, PlaneMiss>,
    input: &InputOf<F>,
    conventions: &super::Conventions,
) -> ExactVerdict {
    let mut verdict = ExactVerdict::miss();
    let plane = match plane {
        Ok(p) => p,
        Err(m) => {
            verdict.location = m.location;
            verdict.front_face = m.front_face;
            return verdict;
        }
    };
    let e = crossing::reference_counts(&plane.point2, &plane.polygon2, conventions.tie);
    let inside = input.rule.inside(&e.counts);
    verdict.front_face = Some(plane.front);
    verdict.location = if e.at_vertex {
        Some(Location::Vertex)
    } else if e.on_boundary {
        Some(Location::Edge)
    } else if inside {
        Some(Location::Interior)
    } else {
        None
    };
    fill_counts(
        &mut verdict.winding,
        &mut verdict.crossings,
        input.rule,
        e.counts,
        plane.flipped,
    );
    verdict.hit = inside;
    if inside {
        verdict.t = Some(Fraction::from_rug(&plane.t));
    }
    verdict
}

/// The rug reference's verdict under the default conventions.
#[cfg(feature = "rug")]
pub fn exact_verdict(input: &Input) -> ExactVerdict {
    reference_of(input, &super::Conventions::default())
}

fn fill_counts(
    winding: &mut Option<i64>,
    crossings: &mut Option<u64>,
    rule: Rule,
    c: Counts,
    flipped: bool,
) {
    match rule {
        Rule::Crossing => *crossings = Some(c.crossings),
        Rule::Winding => *winding = Some(if flipped { -c.winding } else { c.winding }),
    }
}

/// The Newell normal `Σ vᵢ × vᵢ₊₁` in f32, summed in vertex order (the
/// order [`textbook_certified`]'s bound assumes).
pub fn newell_normal(v: &[Vec3]) -> Vec3 {
    (0..v.len()).fold(Vec3::ZERO, |n, i| n + v[i].cross(v[(i + 1) % v.len()]))
}

/// The f32 test as the slides describe it.
pub fn textbook(input: &Input) -> Answer {
    let v = input.polygon.vertices();
    let (o, d) = (input.ray.origin(), input.ray.dir());
    let mut verdict = Answer::hit_at::<f32>(None);
    let n = newell_normal(v);
    let denom = n.dot(d);
    if denom == 0.0 {
        return verdict;
    }
    let t = n.dot(v[0] - o) / denom;
    if !(t >= input.interval.tmin() && t <= input.interval.tmax()) {
        return verdict;
    }
    let p = o + t * d;
    let axis = dominant_axis(n.abs().to_array());
    let (i, j) = kept(axis);
    let c = crossing::f32_counts(Vec2::new(p[i], p[j]), v.len(), |m| {
        Vec2::new(v[m][i], v[m][j])
    });
    fill_counts(
        &mut verdict.winding,
        &mut verdict.crossings,
        input.rule,
        c,
        n[axis] < 0.0,
    );
    if input.rule.inside(&c) {
        verdict.hit = true;
        verdict.t = Some(f64::from(t));
    }
    verdict
}

/// Whether the textbook form's answer is guaranteed by its error bound.
///
/// Every component of the f32 Newell normal is a sum of `2m` products for
/// `m` vertices, each through a product, a difference and at most `m − 1`
/// sums: within `γ(m + 1)` of its permanent. `n · D` and `n · (v₀ − R)`
/// add the dot products' roundings (`γ(3)`, `γ(4)` with the difference) and
/// carry the normal's error; their quotient encloses `t`, decided against
/// `[tmin, tmax]` after the division's own rounding. On a hit, the f32 point
/// `R + t̂ D` is within `u(|p| + |t̂ D|) + |t̂ − t| |D|` of the exact one per
/// component; the dominant axis must be the same for every normal in its
/// enclosure (so a tilted plane with equal `|nₖ|` is never certified), and
/// the 2D count is certified by [`crossing::f32_certified_near`] for the
/// point's enclosure.
pub fn textbook_certified(input: &Input) -> bool {
    let v = input.polygon.vertices();
    let m = v.len();
    let (o, d) = (input.ray.origin(), input.ray.dir());
    let n = newell_normal(v);
    let mut perm = [0.0f64; 3];
    for k in 0..m {
        let (a, b) = (f64x3(v[k]), f64x3(v[(k + 1) % m]));
        for (c, p) in perm.iter_mut().enumerate() {
            let (i, j) = ((c + 1) % 3, (c + 2) % 3);
            *p += (a[i] * b[j]).abs() + (a[j] * b[i]).abs();
        }
    }
    let limit = f64::from(f32::MAX);
    if !n.is_finite() || perm.iter().any(|p| *p > limit) {
        return false;
    }
    let mu = m as u32;
    let e = perm.map(|p| gamma32(mu + 1) * p * (1.0 + F64_SLACK) + 2.0 * f64::from(mu) * UNDERFLOW);
    let (fnv, fd) = (f64x3(n), f64x3(d));
    let w = v[0] - o;
    let fw = f64x3(w);
    let dot_bound = |x: [f64; 3], rounds: u32| {
        (0..3)
            .map(|k| {
                gamma32(rounds) * (fnv[k] * x[k]).abs() + e[k] * x[k].abs() * (1.0 + 2.0 * U32)
            })
            .sum::<f64>()
            + 3.0 * UNDERFLOW
    };
    let (denom, num) = (n.dot(d), n.dot(w));
    let (Some(den), Some(numr)) = (
        Range::around(f64::from(denom), dot_bound(fd, 3)),
        Range::around(f64::from(num), dot_bound(fw, 4)),
    ) else {
        return false;
    };
    let Some(t) = numr.div(&den) else {
        return false;
    };
    let tc = t.with_rounding(1);
    match tc.within(&input.interval) {
        Some(false) => return true,
        None => return false,
        Some(true) => {}
    }
    let tf = num / denom;
    let p = o + tf * d;
    if !tf.is_finite() || !p.is_finite() {
        return false;
    }
    // t̂ and the true t both lie in tc, which includes the division's
    // relative rounding and its absolute underflow step (a subnormal t̂ is
    // off by up to 2^-150, which |D| then scales).
    let t_err = tc.hi - tc.lo;
    let fp = f64x3(p);
    let r = |k: usize| {
        2.0 * U32 * (fp[k].abs() + (f64::from(tf) * fd[k]).abs())
            + t_err * fd[k].abs()
            + 2.0 * UNDERFLOW
    };
    let axis = dominant_axis(n.abs().to_array());
    let low = fnv[axis].abs() - e[axis];
    if low <= 0.0 || (0..3).any(|j| j != axis && fnv[j].abs() + e[j] >= low) {
        return false;
    }
    let (i, j) = kept(axis);
    crossing::f32_certified_near(Vec2::new(p[i], p[j]), [r(i), r(j)], m, |q| {
        Vec2::new(v[q][i], v[q][j])
    })
}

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
    pub conventions: super::Conventions,
}

/// The robust verdict and the exact `t` of a hit when asked.
type Decided<P> = (RobustOf<P>, Option<Fraction>);

/// The verdict of a decided plane hit and 2D count: shared by both stages.
fn verdict_from_counts<P: Real>(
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
fn filter<P: Real, V: Fn(usize) -> [f64; 3]>(q: &Coords<V>) -> Option<RobustOf<P>> {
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

fn exact_run<N: Int, P: Real, V: Fn(usize) -> [f64; 3]>(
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

fn exact_stage<P: Real, V: Fn(usize) -> [f64; 3]>(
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
    crate::with_width!(5 * s.w() + l + 8, |N| Some(exact_run::<N, P, V>(q, &s, fraction)), else None)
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
    conventions: super::Conventions,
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
    robust_query::<f32, _>(&query_of(input, super::Conventions::default()))
        .expect("f32 inputs always fit the exact stage")
}

/// Decides an [`Input`] by plane hit and 2D test.
pub struct RayPolygon;

impl Test for RayPolygon {
    type Input<F: Real> = InputOf<F>;
    const NAME: &'static str = "ray_polygon";
    const CONVENTIONS: &'static [super::Convention] = &[
        super::Convention::Cull,
        super::Convention::Tie,
        super::Convention::TminOpen,
    ];
    const FIELDS: &'static [&'static str] = &["ray", "tmin", "tmax", "polygon", "rule"];

    fn read<F: Real>(f: &crate::case::Fields) -> Result<InputOf<F>, crate::case::CaseError> {
        let rule = match f.lookup("rule") {
            None => Rule::Crossing,
            Some(v) => match v.as_str() {
                Some("crossing") => Rule::Crossing,
                Some("winding") => Rule::Winding,
                _ => return Err(f.shape("rule", "\"crossing\" or \"winding\"", v)),
            },
        };
        Ok(InputOf {
            ray: f.ray()?,
            interval: f.interval()?,
            polygon: f.polygon3()?,
            rule,
        })
    }
    fn write<F: Real>(i: &InputOf<F>, m: &mut serde_json::Map<String, serde_json::Value>) {
        crate::case::ray_fields(m, &i.ray, &i.interval);
        m.insert(
            "polygon".into(),
            crate::case::points3_value::<F>(i.polygon.vertices()),
        );
        m.insert(
            "rule".into(),
            serde_json::Value::String(i.rule.name().into()),
        );
    }
    fn map<F: Real, G: Real>(
        i: &InputOf<F>,
        pos: &dyn Fn(F) -> G,
        dir: &dyn Fn(F) -> G,
    ) -> Option<InputOf<G>> {
        Some(InputOf {
            ray: super::map_ray(&i.ray, pos, dir)?,
            interval: super::map_interval(&i.interval)?,
            polygon: Polygon3Of::new(
                i.polygon
                    .vertices()
                    .iter()
                    .map(|&v| super::map3::<F, G>(v, pos))
                    .collect(),
            )
            .ok()?,
            rule: i.rule,
        })
    }
    fn probe<F: Real>(i: &InputOf<F>) -> super::Probe<F> {
        super::ray_probe(&i.ray, &i.interval)
    }
    fn with_probe<F: Real>(i: &InputOf<F>, p: super::Probe<F>) -> Option<InputOf<F>> {
        match p {
            super::Probe::Ray(ray, interval) => Some(InputOf {
                ray,
                interval,
                ..i.clone()
            }),
            super::Probe::Point(_) => None,
        }
    }
    fn exact<F: Real>(input: &InputOf<F>, c: &super::Conventions) -> ExactVerdict {
        super::open_at_tmin(exact_verdict_of(input, c), input.interval.tmin(), c)
    }
    fn robust(input: &Input, c: &super::Conventions) -> crate::query::Robust {
        let r = robust_query::<f32, _>(&query_of(input, *c)).expect("f32 inputs always fit");
        super::open_at_tmin_robust(r, input.interval.tmin(), c, || exact_verdict_of(input, c))
    }
    fn robust64(input: &Input, c: &super::Conventions) -> RobustOf<f64> {
        let r = robust_query::<f64, _>(&query_of(input, *c)).expect("f32 inputs always fit");
        super::open_at_tmin_robust(r, input.interval.tmin(), c, || exact_verdict_of(input, c))
    }
    #[cfg(feature = "rug")]
    fn reference<F: Real>(input: &InputOf<F>, c: &super::Conventions) -> ExactVerdict {
        super::open_at_tmin(reference_of(input, c), input.interval.tmin(), c)
    }
    fn forms() -> &'static [Form<Input>] {
        const FORMS: &[Form<Input>] = &[Form::new(
            "textbook",
            Precision::F32,
            textbook,
            textbook_certified,
        )];
        FORMS
    }
    fn classes() -> &'static [crate::harness::generate::Class<Input>] {
        classes::RAY_POLYGON
    }
    const F64_BASES: &'static [(&'static str, &'static str)] = super::triangle::F64_BASES;
    const AROUND: &'static [(&'static str, &'static str)] =
        &[("edge", "edge"), ("vertex", "vertex")];
    #[cfg(feature = "rug")]
    fn oracle_checks(i: &Input, exact: &ExactVerdict, _: bool) -> Vec<String> {
        oracle_checks(i, exact)
    }
    #[cfg(feature = "rug")]
    fn margin(i: &Input) -> f64 {
        margin::ray_polygon_margin(i)
    }
    const BOUNDARY: &'static [Location] = &[Location::Edge, Location::Vertex];
    #[cfg(feature = "rug")]
    fn reference_and_margin(
        i: &Input,
        robust: &crate::query::Robust,
    ) -> (crate::query::Robust, f64) {
        let on_boundary = robust.location.is_some_and(|l| Self::BOUNDARY.contains(&l));
        margin::ray_polygon_reference_and_margin(i, on_boundary)
    }
}

/// The independent oracles of ray_polygon: the 2D step's tie rules against
/// an explicitly perturbed point, and on a triangle the barycentric
/// reference. Any message is a bug.
#[cfg(feature = "rug")]
fn oracle_checks(i: &Input, exact: &ExactVerdict) -> Vec<String> {
    use crate::harness::campaign::describe_exact;
    use crate::query::Tie;
    let mut problems = Vec::new();
    if let Ok(plane) = reference_plane(i, Cull::None) {
        let c = crossing::reference_counts(&plane.point2, &plane.polygon2, Tie::LeftDown).counts;
        let perturbed = crossing::perturbed_counts(&plane.point2, &plane.polygon2, Tie::LeftDown);
        if perturbed != Some(c) {
            problems.push(format!(
                "in the projection the tie rules give {} crossings (winding {}), the explicitly perturbed point {:?}",
                c.crossings, c.winding, perturbed
            ));
        }
    }
    if let [a, b, c] = i.polygon.vertices()
        && let Ok(triangle) = crate::geom::Triangle::new(*a, *b, *c)
    {
        let bary = super::barycentric::exact_verdict(&super::TriangleInput {
            ray: i.ray,
            interval: i.interval,
            triangle,
        });
        let on_boundary = matches!(exact.location, Some(Location::Edge | Location::Vertex));
        let same_hit = on_boundary || bary.hit == exact.hit;
        let same_t = !(bary.hit && exact.hit) || bary.t == exact.t;
        if bary.location != exact.location || !same_hit || !same_t {
            problems.push(format!(
                "exact ray_polygon on a triangle ({}) != exact barycentric ({})",
                describe_exact(exact),
                describe_exact(&bary)
            ));
        }
    }
    problems
}

/// The exact verdict of an input of any precision by the fast exact
/// arithmetic, `t` as a fraction.
pub fn exact_verdict_of<F: Real>(input: &InputOf<F>, c: &super::Conventions) -> ExactVerdict {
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
fn fallback<F: Real>(input: &InputOf<F>, c: &super::Conventions) -> ExactVerdict {
    reference_of(input, c)
}

#[cfg(not(feature = "rug"))]
fn fallback<F: Real>(_: &InputOf<F>, _: &super::Conventions) -> ExactVerdict {
    unreachable!("5w + L + 8 ≤ 10563 bits for finite inputs: the exact stage always decides")
}

/// The generator classes.
pub mod classes;
/// The margin (how far from the decision's boundary).
#[cfg(feature = "rug")]
pub mod margin;

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// Issue 16, row 2 (constructed): an f64 triangle in the plane
    /// z = 2^-129, a ray from the origin along (2^1000, 0, 2^1000). The
    /// exact `t = 2^-1129` rounds to 0, but `t·D` is `2^-129`: the hit
    /// point (2^-129, 0) is inside the triangle (1, −1), (3, −1), (2, 1)
    /// (times 2^-130) as seen along z, while the origin is outside it.
    fn hit_at_a_t_below_the_least_f64() -> InputOf<f64> {
        let s = 2f64.powi(-130);
        let z = 2.0 * s;
        InputOf {
            ray: RayOf::new(
                DVec3::ZERO,
                DVec3::new(2f64.powi(1000), 0.0, 2f64.powi(1000)),
            )
            .unwrap(),
            interval: IntervalOf::default(),
            polygon: Polygon3Of::new(vec![
                DVec3::new(s, -s, z),
                DVec3::new(3.0 * s, -s, z),
                DVec3::new(2.0 * s, s, z),
            ])
            .unwrap(),
            rule: Rule::Crossing,
        }
    }

    #[test]
    fn a_hit_whose_t_underflows_to_zero_is_a_hit() {
        let i = hit_at_a_t_below_the_least_f64();
        let c = super::super::Conventions::default();
        let q = query_of(&i, c);
        let (exact, t) = robust_exact::<f64, _>(&q, true).unwrap();
        assert!(exact.hit, "{exact:?}");
        assert_eq!(exact.location, Some(Location::Interior));
        assert_eq!(exact.t, Some(0.0));
        let two = num_bigint::BigUint::from(1u32);
        assert_eq!(t.unwrap().to_string(), format!("1/{}", two << 1129));
        assert_eq!(robust_query::<f64, _>(&q).unwrap(), exact);
        assert!(robust_query::<f32, _>(&q).unwrap().hit);
        let v = exact_verdict_of(&i, &c);
        assert!(v.hit && v.location == Some(Location::Interior), "{v:?}");
        #[cfg(feature = "rug")]
        {
            assert_eq!(v, reference_of(&i, &c));
            // The independent triangle formulas say the same.
            let tri = super::super::TriangleInputOf::<f64> {
                ray: i.ray,
                interval: i.interval,
                triangle: crate::geom::TriangleOf::new(
                    i.polygon.vertices()[0],
                    i.polygon.vertices()[1],
                    i.polygon.vertices()[2],
                )
                .unwrap(),
            };
            for reference in [
                super::super::barycentric::reference_of(&tri, Cull::None),
                super::super::plucker::reference_of(&tri, Cull::None),
            ] {
                assert!(reference.hit, "{reference:?}");
                assert_eq!(reference.t, v.t);
            }
        }
    }
}

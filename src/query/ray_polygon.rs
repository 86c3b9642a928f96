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
use super::{ExactVerdict, F32Verdict, Form, Location, Test, exact_interval, in_interval};
use crate::bound::{F64_SLACK, Range, U, UNDERFLOW, f64x3, gamma};
use crate::exact::{QVec2, QVec3, axpy3, cross3, dot3, q3, sub3};
use crate::geom::{Interval, Polygon3, Ray};
use glam::{Vec2, Vec3};
use rug::Rational;
use serde::{Deserialize, Serialize};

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
pub struct Input {
    /// The ray.
    pub ray: Ray,
    /// The parameter interval searched.
    pub interval: Interval,
    /// The polygon.
    pub polygon: Polygon3,
    /// The 2D rule.
    pub rule: Rule,
}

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
}

/// Ray–plane intersection and projection, exactly. `Err` carries the miss
/// location (`parallel`, `degenerate`) or `None` for a plane hit outside the
/// interval.
pub fn exact_plane(input: &Input) -> Result<ExactPlaneHit, Option<Location>> {
    let v: Vec<QVec3> = input.polygon.vertices().iter().map(|&p| q3(p)).collect();
    let o = q3(input.ray.origin());
    let d = q3(input.ray.dir());
    let mut n: QVec3 = Default::default();
    for i in 0..v.len() {
        let c = cross3(&v[i], &v[(i + 1) % v.len()]);
        for k in 0..3 {
            n[k] += &c[k];
        }
    }
    if n.iter().all(|x| x.is_zero()) {
        return Err(Some(Location::Degenerate));
    }
    let denom = dot3(&n, &d);
    if denom.is_zero() {
        return Err(Some(Location::Parallel));
    }
    let t = dot3(&n, &sub3(&v[0], &o)) / denom;
    let (tmin, tmax) = exact_interval(&input.interval);
    if !in_interval(&t, &tmin, &tmax) {
        return Err(None);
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
    })
}

/// The exact test.
pub fn exact_verdict(input: &Input) -> ExactVerdict {
    let mut verdict = ExactVerdict::miss();
    let plane = match exact_plane(input) {
        Ok(p) => p,
        Err(location) => {
            verdict.location = location;
            return verdict;
        }
    };
    let e = crossing::exact_counts(&plane.point2, &plane.polygon2);
    let inside = input.rule.inside(&e.counts);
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
        verdict.t = Some(plane.t);
    }
    verdict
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
pub fn textbook(input: &Input) -> F32Verdict {
    let v = input.polygon.vertices();
    let (o, d) = (input.ray.origin(), input.ray.dir());
    let mut verdict = F32Verdict::hit_at(None);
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
        verdict.t = Some(t);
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
    let e = perm.map(|p| gamma(mu + 1) * p * (1.0 + F64_SLACK) + 2.0 * f64::from(mu) * UNDERFLOW);
    let (fnv, fd) = (f64x3(n), f64x3(d));
    let w = v[0] - o;
    let fw = f64x3(w);
    let dot_bound = |x: [f64; 3], rounds: u32| {
        (0..3)
            .map(|k| gamma(rounds) * (fnv[k] * x[k]).abs() + e[k] * x[k].abs() * (1.0 + 2.0 * U))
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
        2.0 * U * (fp[k].abs() + (f64::from(tf) * fd[k]).abs())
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

/// Decides an [`Input`] by plane hit and 2D test.
pub struct RayPolygon;

impl Test for RayPolygon {
    type Input = Input;
    const NAME: &'static str = "ray_polygon";
    fn exact(input: &Input) -> ExactVerdict {
        exact_verdict(input)
    }
    fn forms() -> &'static [Form<Input>] {
        &[Form {
            name: "textbook",
            run: textbook,
            certified: textbook_certified,
        }]
    }
}

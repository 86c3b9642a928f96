//! Ray versus axis-aligned box: the slab test.
//!
//! # What it decides
//!
//! The box is **closed**: `[min.x, max.x] × [min.y, max.y] × [min.z, max.z]`,
//! faces, edges and corners included. The ray hits iff some `t` in the
//! closed interval `[tmin, tmax]` puts `P(t) = R + tD` in the box. On a hit
//! the test returns `tnear`, the smallest such `t` (the entry, equal to
//! `tmin` when `P(tmin)` is already in the box), and `tfar`, the largest.
//! The exact location is where `P(tnear)` lies: `interior`, or on one
//! (`face`), two (`edge`) or three (`corner`) of the box's face planes.
//! A ray that runs exactly along a face (`D` has a zero component and `R`
//! lies on that face plane) is inside the closed slab of that axis, so it
//! hits.
//!
//! # The forms
//!
//! * [`exact`]: the slab algorithm over rationals, the reference.
//! * [`exact_naive`]: an independent oracle (slide 18): intersect the six
//!   face planes, keep the points that lie in the box, and take the smallest
//!   and largest parameter; the two exact forms must agree everywhere.
//! * [`textbook`]: the slides' f32 algorithm: per axis, the parallel test
//!   `R < X1 or R > X2`, `t1`, `t2` with a swap, `tnear > tfar → miss`,
//!   `tfar < tmin → miss`. For a ray along a face it answers **hit**, as the
//!   closed box does, because the parallel test uses strict comparisons.
//! * [`fast`]: precomputed `1/D` ([`FastRay`], shared across boxes), the
//!   loop unrolled, and IEEE infinities for `D = 0` instead of a branch.
//!   For a ray along a face with `D_i = 0` the product `0 × ∞` is NaN, and
//!   `f32::min`/`max` drop the NaN in favour of the other slab end, so the
//!   fast form answers **miss** along the `min` face and the `max` face alike.
//!   A ray parallel to a slab and outside it gets both ends `+∞` or both
//!   `−∞`; when every slab end is `+∞` and `tmax = +∞` (for instance a
//!   direction whose other components are 0 or so small that `1/D`
//!   overflows), the fast form reports a **hit at `t = +∞`** for a ray that
//!   misses (found by the `slab` fuzz target).
//!
//! # Error bound of the f32 forms
//!
//! Each `t1 = (X1 - R) / D` is computed with two roundings, so it is within
//! about `2^-23 |t1|` (relative) of the exact slab end; the fast form's
//! reciprocal adds one more rounding (about `3 · 2^-24` in all). A wrong
//! hit/miss therefore needs two slab ends of different axes (or a slab end
//! and `tmin`/`tmax`) within a few ulps of each other: the ray passes within
//! a few ulps (relative to `|t|`) of a box edge or corner, or of the interval
//! ends. The harness checks that every disagreement it finds is near such a
//! boundary.
//!
//! ```
//! use rayproof::geom::{Aabb, Interval, Ray};
//! use rayproof::query::slab::{self, Input};
//! use glam::Vec3;
//! let input = Input {
//!     ray: Ray::new(Vec3::ZERO, Vec3::X).unwrap(),
//!     interval: Interval::default(),
//!     aabb: Aabb::new(Vec3::new(1.0, -1.0, -1.0), Vec3::new(2.0, 1.0, 1.0)).unwrap(),
//! };
//! let hit = slab::exact(&input).unwrap();
//! assert_eq!(hit.tnear, 1);
//! assert_eq!(slab::textbook(&input).unwrap().tnear, 1.0);
//! ```

use super::{ExactVerdict, F32Verdict, Form, Location, RobustOf, Test, in_interval};
use crate::arith::Real;
use crate::arith::{Fraction, Int, IntRatio, Scaled};
use crate::bound::{Range, UNDERFLOW, gamma};
use crate::exact::{interval_of, q3_of};
use crate::geom::{Aabb, AabbOf, Interval, IntervalOf, Ray, RayOf};
use glam::Vec3;
use rug::Rational;

/// A slab query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputOf<F: Real> {
    /// The ray.
    pub ray: RayOf<F>,
    /// The parameter interval searched.
    pub interval: IntervalOf<F>,
    /// The box.
    pub aabb: AabbOf<F>,
}

/// An f32 slab query.
pub type Input = InputOf<f32>;

/// An exact hit: entry and exit parameters, and where the entry lies.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactHit {
    /// Smallest `t` in `[tmin, tmax]` with `P(t)` in the box.
    pub tnear: Rational,
    /// Largest such `t`.
    pub tfar: Rational,
    /// Where `P(tnear)` lies: interior, face, edge or corner.
    pub location: Location,
}

/// An f32 hit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Entry parameter, clipped to `tmin`.
    pub tnear: f32,
    /// Exit parameter, clipped to `tmax`.
    pub tfar: f32,
}

/// The slab test in exact rational arithmetic (the rug reference).
pub fn exact<F: Real>(input: &InputOf<F>) -> Option<ExactHit> {
    let (tmin, tmax) = interval_of(&input.interval);
    let o = q3_of::<F>(input.ray.origin());
    let d = q3_of::<F>(input.ray.dir());
    let lo = q3_of::<F>(input.aabb.min());
    let hi = q3_of::<F>(input.aabb.max());
    let mut tnear = tmin;
    let mut tfar = tmax;
    for i in 0..3 {
        if d[i].is_zero() {
            if o[i] < lo[i] || o[i] > hi[i] {
                return None;
            }
            continue;
        }
        let mut t1 = Rational::from(&lo[i] - &o[i]) / &d[i];
        let mut t2 = Rational::from(&hi[i] - &o[i]) / &d[i];
        if t1 > t2 {
            std::mem::swap(&mut t1, &mut t2);
        }
        if t1 > tnear {
            tnear = t1;
        }
        if tfar.as_ref().is_none_or(|f| t2 < *f) {
            tfar = Some(t2);
        }
    }
    // D != 0, so some axis bounded tfar.
    let tfar = tfar?;
    if tnear > tfar {
        return None;
    }
    let location = location_at(&o, &d, &lo, &hi, &tnear);
    Some(ExactHit {
        tnear,
        tfar,
        location,
    })
}

/// Where `R + tD` lies relative to the closed box (which it is known to be in).
fn location_at(
    o: &[Rational; 3],
    d: &[Rational; 3],
    lo: &[Rational; 3],
    hi: &[Rational; 3],
    t: &Rational,
) -> Location {
    let mut on_planes = 0;
    for i in 0..3 {
        let p = Rational::from(t * &d[i]) + &o[i];
        if p == lo[i] || p == hi[i] {
            on_planes += 1;
        }
    }
    match on_planes {
        0 => Location::Interior,
        1 => Location::Face,
        2 => Location::Edge,
        _ => Location::Corner,
    }
}

fn point_in_box(
    o: &[Rational; 3],
    d: &[Rational; 3],
    lo: &[Rational; 3],
    hi: &[Rational; 3],
    t: &Rational,
) -> bool {
    (0..3).all(|i| {
        let p = Rational::from(t * &d[i]) + &o[i];
        p >= lo[i] && p <= hi[i]
    })
}

/// The naive exact oracle (slide 18): intersect all six face planes, keep
/// the intersection points inside the closed box, plus `tmin` and `tmax`
/// when their points are inside; the smallest and largest kept `t` are the
/// entry and exit.
pub fn exact_naive<F: Real>(input: &InputOf<F>) -> Option<ExactHit> {
    let (tmin, tmax) = interval_of(&input.interval);
    let o = q3_of::<F>(input.ray.origin());
    let d = q3_of::<F>(input.ray.dir());
    let lo = q3_of::<F>(input.aabb.min());
    let hi = q3_of::<F>(input.aabb.max());
    let mut candidates: Vec<Rational> = Vec::with_capacity(8);
    candidates.push(tmin.clone());
    if let Some(m) = &tmax {
        candidates.push(m.clone());
    }
    for i in 0..3 {
        if d[i].is_zero() {
            continue;
        }
        for plane in [&lo[i], &hi[i]] {
            let t = Rational::from(plane - &o[i]) / &d[i];
            if in_interval(&t, &tmin, &tmax) {
                candidates.push(t);
            }
        }
    }
    candidates.retain(|t| point_in_box(&o, &d, &lo, &hi, t));
    let tnear = candidates.iter().min()?.clone();
    let tfar = candidates.iter().max()?.clone();
    let location = location_at(&o, &d, &lo, &hi, &tnear);
    Some(ExactHit {
        tnear,
        tfar,
        location,
    })
}

/// The slides' f32 slab test, branch for branch.
pub fn textbook(input: &Input) -> Option<Hit> {
    let (o, d) = (input.ray.origin(), input.ray.dir());
    let (lo, hi) = (input.aabb.min(), input.aabb.max());
    let (tmin, tmax) = (input.interval.tmin(), input.interval.tmax());
    let mut tnear = f32::NEG_INFINITY;
    let mut tfar = f32::INFINITY;
    for i in 0..3 {
        if d[i] == 0.0 {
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
    Some(Hit {
        tnear: tnear.max(tmin),
        tfar: tfar.min(tmax),
    })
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
    let (o, inv) = (ray.origin, ray.inv_dir);
    let (lo, hi) = (aabb.min(), aabb.max());
    let tx1 = (lo.x - o.x) * inv.x;
    let tx2 = (hi.x - o.x) * inv.x;
    let mut tn = tx1.min(tx2);
    let mut tf = tx1.max(tx2);
    let ty1 = (lo.y - o.y) * inv.y;
    let ty2 = (hi.y - o.y) * inv.y;
    tn = tn.max(ty1.min(ty2));
    tf = tf.min(ty1.max(ty2));
    let tz1 = (lo.z - o.z) * inv.z;
    let tz2 = (hi.z - o.z) * inv.z;
    tn = tn.max(tz1.min(tz2));
    tf = tf.min(tz1.max(tz2));
    tn = tn.max(ray.tmin);
    tf = tf.min(ray.tmax);
    (tn <= tf).then_some(Hit {
        tnear: tn,
        tfar: tf,
    })
}

/// The enclosures of one axis' slab ends from f32 values `t1`, `t2` that
/// carry `roundings` roundings each: the entry in `[min lo, min hi]`, the
/// exit in `[max lo, max hi]`. `None` if either is not finite.
fn slab_ends(t1: f32, t2: f32, roundings: u32) -> Option<(Range, Range)> {
    // |t̂ − t| ≤ γₙ |t| ≤ γₙ₊₁ |t̂|, plus an underflow in the last operation.
    let r = |t: f32| {
        Range::around(
            f64::from(t),
            gamma(roundings + 1) * f64::from(t.abs()) + 2.0 * UNDERFLOW,
        )
    };
    let (a, b) = (r(t1)?, r(t2)?);
    Some((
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

/// The enclosures of `max(entries)` and `min(exits)`, kept as running
/// bounds (no allocation): the largest entry lies in `[entry_lo, entry_hi]`,
/// the smallest exit in `[exit_lo, exit_hi]`.
struct Ends {
    entry_lo: f64,
    entry_hi: f64,
    exit_lo: f64,
    exit_hi: f64,
}

impl Ends {
    /// The interval's ends: `tmin` is the first entry, a finite `tmax` the first exit.
    fn new(interval: &Interval) -> Ends {
        let (tmin, tmax) = (f64::from(interval.tmin()), f64::from(interval.tmax()));
        Ends {
            entry_lo: tmin,
            entry_hi: tmin,
            exit_lo: tmax,
            exit_hi: tmax,
        }
    }

    fn push(&mut self, entry: Range, exit: Range) {
        self.entry_lo = self.entry_lo.max(entry.lo);
        self.entry_hi = self.entry_hi.max(entry.hi);
        self.exit_lo = self.exit_lo.min(exit.lo);
        self.exit_hi = self.exit_hi.min(exit.hi);
    }

    /// `max(entries) <= min(exits)` decided for every value in the ranges.
    fn decided(&self) -> Option<bool> {
        if self.entry_hi <= self.exit_lo {
            Some(true)
        } else if self.entry_lo > self.exit_hi {
            Some(false)
        } else {
            None
        }
    }
}

/// Whether the textbook form's answer is guaranteed by its error bound:
/// each `t = (X − R) / D` (two roundings) enclosed by `γ(3) |t̂|`, the
/// parallel test exact, and the hit decision `max(entries) ≤ min(exits)`
/// (with `tmin`, `tmax`) the same for every value in the ranges.
pub fn textbook_certified(input: &Input) -> bool {
    let (o, d) = (input.ray.origin(), input.ray.dir());
    let (lo, hi) = (input.aabb.min(), input.aabb.max());
    let mut ends = Ends::new(&input.interval);
    for i in 0..3 {
        if d[i] == 0.0 {
            if o[i] < lo[i] || o[i] > hi[i] {
                // Decided exactly, by both: a miss.
                return true;
            }
            continue;
        }
        let Some((entry, exit)) = slab_ends((lo[i] - o[i]) / d[i], (hi[i] - o[i]) / d[i], 2) else {
            return false;
        };
        ends.push(entry, exit);
    }
    ends.decided().is_some()
}

/// Whether the fast form's answer is guaranteed by its error bound: as
/// the textbook form's, with three roundings per `t = (X − R) · (1/D)`;
/// not certified where `1/D` overflows or is subnormal (`|D| < 2^-126` or
/// `|D| > 2^126`), nor where `0 × ∞` makes a NaN (a ray on a face plane with
/// `D = 0`). With `D = 0` and `R` strictly inside or outside the slab the
/// infinities are exact.
pub fn fast_certified(input: &Input) -> bool {
    let ray = FastRay::new(&input.ray, &input.interval);
    let (o, inv, d) = (ray.origin, ray.inv_dir, input.ray.dir());
    let (lo, hi) = (input.aabb.min(), input.aabb.max());
    let mut ends = Ends::new(&input.interval);
    for i in 0..3 {
        if d[i] == 0.0 {
            if o[i] == lo[i] || o[i] == hi[i] {
                return false;
            }
            if o[i] < lo[i] || o[i] > hi[i] {
                // Both slab ends are the same infinity. -inf: the exit is
                // below tmin, certainly a miss. +inf: the entry is +inf,
                // a miss unless every exit is +inf too (tmax = +inf), when
                // the fast form reports a hit at t = +inf.
                let ends_negative = ((lo[i] - o[i]) * inv[i]) < 0.0;
                if ends_negative || input.interval.tmax().is_finite() {
                    return true;
                }
                return false;
            }
            continue;
        }
        let normal = f64::from(f32::MIN_POSITIVE);
        if !inv[i].is_finite() || f64::from(inv[i].abs()) < normal {
            return false;
        }
        let Some((entry, exit)) = slab_ends((lo[i] - o[i]) * inv[i], (hi[i] - o[i]) * inv[i], 3)
        else {
            return false;
        };
        ends.push(entry, exit);
    }
    ends.decided().is_some()
}

// ------------------------------------------------------------ robust form

/// A slab query in f64 coordinates (f32 inputs convert exactly).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Query {
    /// `R`.
    pub origin: [f64; 3],
    /// `D`.
    pub dir: [f64; 3],
    /// The box's lower corner.
    pub min: [f64; 3],
    /// The box's upper corner.
    pub max: [f64; 3],
    /// `tmin` (finite).
    pub tmin: f64,
    /// `tmax` (finite or `+∞`).
    pub tmax: f64,
}

impl Query {
    /// The query of a slab input of any precision.
    pub fn of<F: Real>(input: &InputOf<F>) -> Query {
        use crate::arith::real::v3_f64;
        Query {
            origin: v3_f64::<F>(input.ray.origin()),
            dir: v3_f64::<F>(input.ray.dir()),
            min: v3_f64::<F>(input.aabb.min()),
            max: v3_f64::<F>(input.aabb.max()),
            tmin: input.interval.tmin().to_f64(),
            tmax: input.interval.tmax().to_f64(),
        }
    }
}

/// The entry and exit of a hit, and how many face planes the entry lies on.
#[derive(Debug, Clone, Copy)]
struct Decision<E> {
    near: E,
    far: E,
    planes: usize,
}

/// The slab algorithm over any representation `E` of a parameter, given
/// its slab ends and an order `cmp` that may decline (`None`) to compare:
/// written once for the filter (enclosures) and the exact stage (exact
/// ratios). `Some(None)` is a miss; `None` means a comparison was declined.
fn decide_slab<E: Copy>(
    q: &Query,
    param: impl Fn(f64) -> E,
    plane: impl Fn(usize, f64) -> E,
    cmp: impl Fn(&E, &E) -> Option<std::cmp::Ordering>,
) -> Option<Option<Decision<E>>> {
    use std::cmp::Ordering::{Equal, Greater, Less};
    let mut near = param(q.tmin);
    let mut far = (q.tmax != f64::INFINITY).then(|| param(q.tmax));
    let mut ends = [None; 3];
    for (i, slot) in ends.iter_mut().enumerate() {
        if q.dir[i] == 0.0 {
            if q.origin[i] < q.min[i] || q.origin[i] > q.max[i] {
                return Some(None);
            }
            continue;
        }
        let (lo, hi) = (plane(i, q.min[i]), plane(i, q.max[i]));
        let (entry, exit) = if cmp(&lo, &hi)? == Greater {
            (hi, lo)
        } else {
            (lo, hi)
        };
        *slot = Some((lo, hi));
        if cmp(&entry, &near)? == Greater {
            near = entry;
        }
        if far.is_none() || cmp(&exit, far.as_ref()?)? == Less {
            far = Some(exit);
        }
    }
    // D ≠ 0, so some axis bounded the exit.
    let far = far?;
    if cmp(&near, &far)? == Greater {
        return Some(None);
    }
    let mut planes = 0;
    for (i, end) in ends.iter().enumerate() {
        let on = match end {
            None => q.origin[i] == q.min[i] || q.origin[i] == q.max[i],
            Some((lo, hi)) => cmp(&near, lo)? == Equal || cmp(&near, hi)? == Equal,
        };
        planes += usize::from(on);
    }
    Some(Some(Decision { near, far, planes }))
}

fn location_of(planes: usize) -> Location {
    match planes {
        0 => Location::Interior,
        1 => Location::Face,
        2 => Location::Edge,
        _ => Location::Corner,
    }
}

/// An enclosure `t̂ ± err` of a parameter (`err = 0`: exactly `t̂`).
#[derive(Debug, Clone, Copy)]
struct Enclosed {
    t: f64,
    err: f64,
}

fn filter<P: Real>(q: &Query) -> Option<RobustOf<P>> {
    use crate::arith::filter::{SLACK, TINY, U};
    use std::cmp::Ordering;
    // t = (X − R) / D: two roundings, γ₃ |t̂| after the division, plus an
    // underflow step for f64 inputs.
    let plane = |i: usize, x: f64| {
        let t = (x - q.origin[i]) / q.dir[i];
        Enclosed {
            t,
            err: 3.0 * U * SLACK * t.abs() + TINY,
        }
    };
    let param = |t: f64| Enclosed { t, err: 0.0 };
    let cmp = |a: &Enclosed, b: &Enclosed| -> Option<Ordering> {
        if !(a.t.is_finite() && b.t.is_finite()) {
            return None;
        }
        if a.err == 0.0 && b.err == 0.0 {
            return a.t.partial_cmp(&b.t);
        }
        if a.t + a.err < b.t - b.err {
            Some(Ordering::Less)
        } else if a.t - a.err > b.t + b.err {
            Some(Ordering::Greater)
        } else {
            None
        }
    };
    let decided = decide_slab(q, param, plane, cmp)?;
    let Some(d) = decided else {
        return Some(RobustOf::default());
    };
    let round = |e: Enclosed| {
        if e.err == 0.0 {
            Some(P::from_f64(e.t))
        } else {
            crate::arith::certain_round::<P>(e.t, e.err)
        }
    };
    Some(RobustOf {
        hit: true,
        t: Some(round(d.near)?),
        t_exit: Some(round(d.far)?),
        location: Some(location_of(d.planes)),
        ..RobustOf::default()
    })
}

/// An exact parameter: a float (`tmin`, `tmax`) or a slab end `num / den`
/// with `den > 0`.
#[derive(Debug, Clone, Copy)]
enum Exact<N> {
    Param(f64),
    Plane(N, N),
}

fn exact_cmp<N: Int>(a: &Exact<N>, b: &Exact<N>) -> std::cmp::Ordering {
    match (a, b) {
        (Exact::Param(x), Exact::Param(y)) => x.partial_cmp(y).expect("finite parameters"),
        (Exact::Plane(n, d), Exact::Param(y)) => IntRatio::new(*n, *d).ratio().cmp_float(*y),
        (Exact::Param(x), Exact::Plane(n, d)) => {
            IntRatio::new(*n, *d).ratio().cmp_float(*x).reverse()
        }
        // Both denominators positive: compare cross products.
        (Exact::Plane(n1, d1), Exact::Plane(n2, d2)) => {
            let diff = *n1 * *d2 - *n2 * *d1;
            diff.signum().cmp(&0)
        }
    }
}

fn exact_round<N: Int, P: Real>(e: &Exact<N>) -> P {
    match e {
        Exact::Param(x) => P::from_f64(*x),
        Exact::Plane(n, d) => IntRatio::new(*n, *d).ratio().round::<P>(),
    }
}

fn exact_fraction<N: Int>(e: &Exact<N>) -> Fraction {
    match e {
        Exact::Param(x) => Fraction::from_float(*x),
        Exact::Plane(n, d) => Fraction::from_ints(*n, *d),
    }
}

/// The robust verdict and, when `fractions`, the exact entry and exit.
type ExactResult<P> = (RobustOf<P>, Option<(Fraction, Fraction)>);

fn exact_stage<P: Real>(q: &Query, fractions: bool) -> Option<ExactResult<P>> {
    fn run<N: Int, P: Real>(q: &Query, s: &Scaled<12>, fractions: bool) -> ExactResult<P> {
        let o = s.get3::<N>(0);
        let d = s.get3::<N>(3);
        let plane = |i: usize, x: f64| {
            let k = if x == q.min[i] { 6 } else { 9 };
            let (num, den) = (s.get::<N>(k + i) - o[i], d[i]);
            if den.signum() < 0 {
                Exact::Plane(-num, -den)
            } else {
                Exact::Plane(num, den)
            }
        };
        let decided = decide_slab(q, Exact::Param, plane, |a, b| Some(exact_cmp(a, b)))
            .expect("exact comparisons never decline");
        match decided {
            None => (RobustOf::default(), None),
            Some(d) => (
                RobustOf {
                    hit: true,
                    t: Some(exact_round::<N, P>(&d.near)),
                    t_exit: Some(exact_round::<N, P>(&d.far)),
                    location: Some(location_of(d.planes)),
                    ..RobustOf::default()
                },
                fractions.then(|| (exact_fraction(&d.near), exact_fraction(&d.far))),
            ),
        }
    }
    let s = Scaled::new([
        q.origin[0],
        q.origin[1],
        q.origin[2],
        q.dir[0],
        q.dir[1],
        q.dir[2],
        q.min[0],
        q.min[1],
        q.min[2],
        q.max[0],
        q.max[1],
        q.max[2],
    ]);
    // Differences below 2^(w+1), cross products of two ends below 2^(2w+2).
    crate::with_width!(2 * s.w() + 3, |N| Some(run::<N, P>(q, &s, fractions)), else None)
}

/// The slab test decided exactly, `tnear` and `tfar` correctly rounded to
/// `P`: the f64 filter, then the exact stage for what it cannot decide.
/// `None` only for f64 inputs spread beyond the widest integer type.
#[inline]
pub fn robust_query<P: Real>(q: &Query) -> Option<RobustOf<P>> {
    filter::<P>(q).or_else(|| exact_stage::<P>(q, false).map(|x| x.0))
}

/// The exact stage alone (no filter), with the exact `tnear`, `tfar` as
/// fractions when `fractions`.
pub fn robust_exact<P: Real>(q: &Query, fractions: bool) -> Option<ExactResult<P>> {
    exact_stage::<P>(q, fractions)
}

/// The robust form: the exact verdict of the closed box, `tnear` (in
/// [`RobustOf::t`]) and `tfar` (in [`RobustOf::t_exit`]) the f32 nearest
/// to the exact values.
///
/// ```
/// use rayproof::geom::{Aabb, Interval, Ray};
/// use rayproof::query::{slab, Location};
/// use glam::Vec3;
/// let input = slab::Input {
///     ray: Ray::new(Vec3::new(0.0, 1.0, 0.0), Vec3::X).unwrap(), // along the top face
///     interval: Interval::default(),
///     aabb: Aabb::new(Vec3::new(1.0, -1.0, -1.0), Vec3::new(2.0, 1.0, 1.0)).unwrap(),
/// };
/// let v = slab::robust(&input);
/// assert!(v.hit);
/// assert_eq!((v.t, v.t_exit), (Some(1.0), Some(2.0)));
/// assert_eq!(v.location, Some(Location::Edge));
/// ```
#[inline]
pub fn robust(input: &Input) -> crate::query::Robust {
    robust_query::<f32>(&Query::of(input)).expect("f32 inputs always fit the exact stage")
}

/// Decides [`Input`] exactly and with the textbook and fast f32 forms.
pub struct Slab;

fn verdict(hit: Option<Hit>) -> F32Verdict {
    F32Verdict::hit_at(hit.map(|h| h.tnear))
}

/// The exact verdict of a rug hit record, shared by both rug forms.
pub fn exact_verdict(hit: Option<ExactHit>) -> ExactVerdict {
    ExactVerdict {
        hit: hit.is_some(),
        location: hit.as_ref().map(|h| h.location),
        t: hit.as_ref().map(|h| Fraction::from_rug(&h.tnear)),
        t_exit: hit.as_ref().map(|h| Fraction::from_rug(&h.tfar)),
        ..ExactVerdict::default()
    }
}

/// The exact verdict of an input of any precision by the fast exact
/// arithmetic, `t` and `t_exit` as fractions.
pub fn exact_verdict_of<F: Real>(input: &InputOf<F>) -> ExactVerdict {
    let q = Query::of(input);
    match robust_query::<F>(&q) {
        Some(r) if !r.hit => ExactVerdict::from_robust(&r, None, None),
        _ => match robust_exact::<F>(&q, true) {
            Some((r, Some((t, t_exit)))) => ExactVerdict::from_robust(&r, Some(t), Some(t_exit)),
            Some((r, None)) => ExactVerdict::from_robust(&r, None, None),
            None => fallback(input),
        },
    }
}

#[cfg(feature = "rug")]
fn fallback<F: Real>(input: &InputOf<F>) -> ExactVerdict {
    exact_verdict(exact(input))
}

#[cfg(not(feature = "rug"))]
fn fallback<F: Real>(_: &InputOf<F>) -> ExactVerdict {
    panic!("f64 inputs spread over more than 1000 binades need the rug feature")
}

impl Test for Slab {
    type Input = Input;
    const NAME: &'static str = "slab";
    fn robust(input: &Input, _: &super::Conventions) -> crate::query::Robust {
        robust(input)
    }
    fn exact(input: &Input, _: &super::Conventions) -> ExactVerdict {
        exact_verdict_of(input)
    }
    #[cfg(feature = "rug")]
    fn reference(input: &Input, _: &super::Conventions) -> ExactVerdict {
        exact_verdict(exact(input))
    }
    fn forms() -> &'static [Form<Input>] {
        &[
            Form {
                name: "textbook",
                run: |i| verdict(textbook(i)),
                certified: textbook_certified,
            },
            Form {
                name: "fast",
                run: |i| verdict(fast(&FastRay::new(&i.ray, &i.interval), &i.aabb)),
                certified: fast_certified,
            },
        ]
    }
}

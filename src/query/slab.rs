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

use super::{ExactVerdict, F32Verdict, Form, Location, Test, exact_interval, in_interval};
use crate::bound::{Range, UNDERFLOW, gamma};
use crate::exact::q3;
use crate::geom::{Aabb, Interval, Ray};
use glam::Vec3;
use rug::Rational;

/// A slab query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Input {
    /// The ray.
    pub ray: Ray,
    /// The parameter interval searched.
    pub interval: Interval,
    /// The box.
    pub aabb: Aabb,
}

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

/// The slab test in exact rational arithmetic.
pub fn exact(input: &Input) -> Option<ExactHit> {
    let (tmin, tmax) = exact_interval(&input.interval);
    let o = q3(input.ray.origin());
    let d = q3(input.ray.dir());
    let lo = q3(input.aabb.min());
    let hi = q3(input.aabb.max());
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
pub fn exact_naive(input: &Input) -> Option<ExactHit> {
    let (tmin, tmax) = exact_interval(&input.interval);
    let o = q3(input.ray.origin());
    let d = q3(input.ray.dir());
    let lo = q3(input.aabb.min());
    let hi = q3(input.aabb.max());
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

/// Decides [`Input`] exactly and with the textbook and fast f32 forms.
pub struct Slab;

fn verdict(hit: Option<Hit>) -> F32Verdict {
    F32Verdict::hit_at(hit.map(|h| h.tnear))
}

/// The exact verdict of a hit record, shared by both exact forms.
pub fn exact_verdict(hit: Option<ExactHit>) -> ExactVerdict {
    ExactVerdict {
        hit: hit.is_some(),
        location: hit.as_ref().map(|h| h.location),
        t: hit.map(|h| h.tnear),
        winding: None,
        crossings: None,
    }
}

impl Test for Slab {
    type Input = Input;
    const NAME: &'static str = "slab";
    fn exact(input: &Input) -> ExactVerdict {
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

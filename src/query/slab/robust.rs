//! The robust form: the slab [`walk`] over f64 enclosures (the filter),
//! and where they cannot decide, over ends compared exactly in integers
//! (the exact stage); the entry and exit correctly rounded.

use super::walk::{Axis, Slabs, walk};
use super::{Input, InputOf};
use crate::arith::{Fraction, Int, Real, Scaled, ratio_cmp, ratio_round};
use crate::query::ExactVerdict;
use crate::query::{Location, RobustOf};
use std::cmp::Ordering;

/// The coordinates of a slab query in f64, as the robust form reads them
/// (f32 inputs convert exactly).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coords {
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

impl Coords {
    /// The query of a slab input of any precision.
    pub fn of<F: Real>(input: &InputOf<F>) -> Coords {
        use crate::arith::real::v3_f64;
        Coords {
            origin: v3_f64::<F>(input.ray.origin()),
            dir: v3_f64::<F>(input.ray.dir()),
            min: v3_f64::<F>(input.aabb.min()),
            max: v3_f64::<F>(input.aabb.max()),
            tmin: input.interval.tmin().to_f64(),
            tmax: input.interval.tmax().to_f64(),
        }
    }
}

/// Where a slab end comes from: a parameter (`tmin`, `tmax`, exact) or
/// the face plane `t = (X − R) / D` of an axis (its `min` or `max` face).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Source {
    Param,
    Plane { axis: u8, max: bool },
}

/// A slab end as the robust form sees it: an enclosure `t ± err` from the
/// f64 filter (`err = 0` for a parameter, `+∞` to force the exact stage)
/// and its source, from which the exact stage decides what the enclosure
/// cannot. Small and `Copy`, so the hot path moves little.
#[derive(Debug, Clone, Copy)]
struct End {
    t: f64,
    err: f64,
    source: Source,
}

impl Coords {
    /// The exact values `(X, R, D)` of a plane end.
    fn plane_values(&self, axis: u8, max: bool) -> (f64, f64, f64) {
        let k = usize::from(axis);
        let x = if max { self.max[k] } else { self.min[k] };
        (x, self.origin[k], self.dir[k])
    }
}

/// The exact operations on a plane end `(X − R) / D`, whatever integer
/// width it needs.
trait ExactRatio {
    fn cmp_float(&self, y: f64) -> Ordering;
    fn round32(&self) -> f32;
    fn round64(&self) -> f64;
    fn fraction(&self) -> Fraction;
}

/// `f` of the exact ratio `(X − R) / D` as integers over the three
/// values' common exponent, `den > 0`.
fn with_exact<T>((x, o, d): (f64, f64, f64), f: impl Fn(&dyn ExactRatio) -> T) -> T {
    struct R<N>(N, N);
    impl<N: Int> ExactRatio for R<N> {
        fn cmp_float(&self, y: f64) -> Ordering {
            ratio_cmp(self.0, self.1, y)
        }
        fn round32(&self) -> f32 {
            ratio_round::<N, f32>(self.0, self.1)
        }
        fn round64(&self) -> f64 {
            ratio_round::<N, f64>(self.0, self.1)
        }
        fn fraction(&self) -> Fraction {
            Fraction::from_ints(self.0, self.1)
        }
    }
    let s = Scaled::new([x, o, d]);
    // |X − R| < 2^(w+1): the ratio code needs no more; w + 2 ≤ 2100 bits
    // for any f64 values (arith::scaled's table), which with_width! covers.
    crate::arith::scaled::with_width!(s.w() + 2, |N| {
        let (num, den) = (s.get::<N>(0) - s.get::<N>(1), s.get::<N>(2));
        if den.signum() < 0 {
            f(&R(-num, -den))
        } else {
            f(&R(num, den))
        }
    }, else unreachable!("w + 2 ≤ 2100 bits for finite inputs (arith::scaled)"))
}

impl End {
    fn param(t: f64) -> End {
        End {
            t,
            err: 0.0,
            source: Source::Param,
        }
    }

    /// `(x − o) / d` as `(x − o) · (1/d)`: the difference, the reciprocal
    /// and the product round once each, so `|t̂ − t| ≤ γ₃ |t| ≤ 3.01 u |t̂|`,
    /// plus an underflow step for f64 inputs. `forced` makes the error
    /// infinite (the exact stage alone); so must a subnormal `1/d` (f64
    /// inputs with `|d| > 2^1022`), whose rounding is not relative. A
    /// non-finite `t̂` gets a non-finite error, which no comparison or
    /// rounding of the enclosure accepts.
    #[inline(always)]
    fn plane(t: f64, axis: usize, max: bool, forced: bool) -> End {
        use crate::arith::filter::{SLACK, TINY, U64};
        let err = if forced {
            f64::INFINITY
        } else {
            3.0 * U64 * SLACK * t.abs() + TINY
        };
        End {
            t,
            err,
            source: Source::Plane {
                axis: axis as u8,
                max,
            },
        }
    }

    /// The nearest float of precision `P` to the exact end.
    fn round<P: Real>(&self, q: &Coords) -> P {
        match self.source {
            Source::Param => P::from_f64(self.t),
            Source::Plane { axis, max } => {
                if let Some(r) = crate::arith::certain_round::<P>(self.t, self.err) {
                    return r;
                }
                with_exact(q.plane_values(axis, max), |r| {
                    if P::PRECISION == 24 {
                        P::from_f64(f64::from(r.round32()))
                    } else {
                        P::from_f64(r.round64())
                    }
                })
            }
        }
    }

    /// The exact end as a fraction.
    fn fraction(&self, q: &Coords) -> Fraction {
        match self.source {
            Source::Param => Fraction::from_float(self.t),
            Source::Plane { axis, max } => with_exact(q.plane_values(axis, max), |r| r.fraction()),
        }
    }
}

/// Compares two ends: by their enclosures when these are apart, else
/// exactly — a parameter against a plane end by [`ratio_cmp`], two plane
/// ends by the sign of `(xa − oa) db − (xb − ob) da` (times the sign of
/// `da db`) in integers over their common exponent (`2w + 4` bits).
#[inline(always)]
fn cmp(q: &Coords, a: &End, b: &End) -> Ordering {
    if a.t + a.err < b.t - b.err {
        Ordering::Less
    } else if a.t - a.err > b.t + b.err {
        Ordering::Greater
    } else {
        cmp_exact(q, a, b)
    }
}

#[cold]
#[inline(never)]
fn cmp_exact(q: &Coords, a: &End, b: &End) -> Ordering {
    match (a.source, b.source) {
        (Source::Param, Source::Param) => a.t.partial_cmp(&b.t).expect("finite parameters"),
        (Source::Plane { axis, max }, Source::Param) => {
            with_exact(q.plane_values(axis, max), |r| r.cmp_float(b.t))
        }
        (Source::Param, Source::Plane { axis, max }) => {
            with_exact(q.plane_values(axis, max), |r| r.cmp_float(a.t)).reverse()
        }
        (Source::Plane { axis: ka, max: ma }, Source::Plane { axis: kb, max: mb }) => {
            let (xa, oa, da) = q.plane_values(ka, ma);
            let (xb, ob, db) = q.plane_values(kb, mb);
            if (xa, oa, da) == (xb, ob, db) {
                return Ordering::Equal;
            }
            fn sign<N: Int>(s: &Scaled<6>) -> i8 {
                let [xa, oa, da, xb, ob, db] = std::array::from_fn(|i| s.get::<N>(i));
                ((xa - oa) * db - (xb - ob) * da).signum()
            }
            // |x − o| < 2^(w+1), |d| < 2^w: each product below 2^(2w+1),
            // the difference below 2^(2w+2): 2w + 4 ≤ 4200 bits for any f64
            // values (arith::scaled's table), which with_width! covers.
            let s = Scaled::new([xa, oa, da, xb, ob, db]);
            let det = crate::arith::scaled::with_width!(2 * s.w() + 4, |N| sign::<N>(&s), else unreachable!("2w + 4 ≤ 4200 bits for finite inputs (arith::scaled)"));
            let same = (da > 0.0) == (db > 0.0);
            (if same { det } else { -det }).cmp(&0)
        }
    }
}

/// The entry and exit of a hit, and how many face planes the entry lies on.
#[derive(Debug, Clone, Copy)]
struct Decision {
    near: End,
    far: End,
    planes: usize,
}

/// The exact stage as an instance of the slab [`walk`]: an end is an
/// [`End`], two are compared by [`cmp`] (the enclosures where they are
/// apart, else exactly); each axis' face ends and whether it is parallel
/// are kept for the entry's location.
struct Deciding<'q> {
    q: &'q Coords,
    forced: bool,
    ends: [(End, End); 3],
    parallel: [bool; 3],
}

impl Slabs for Deciding<'_> {
    type End = End;
    type Stop = std::convert::Infallible;
    #[inline(always)]
    fn axis(&mut self, i: usize) -> Result<Axis<End>, Self::Stop> {
        let q = self.q;
        let (o, d) = (q.origin[i], q.dir[i]);
        if d == 0.0 {
            if (o < q.min[i]) | (o > q.max[i]) {
                return Ok(Axis::Outside);
            }
            self.parallel[i] = true;
            return Ok(Axis::Inside);
        }
        let inv = 1.0 / d;
        let unbounded = self.forced | (inv.abs() < f64::MIN_POSITIVE);
        let lo = End::plane((q.min[i] - o) * inv, i, false, unbounded);
        let hi = End::plane((q.max[i] - o) * inv, i, true, unbounded);
        self.ends[i] = (lo, hi);
        // The entry is the min face when D > 0 (equal ends for a flat box).
        Ok(if d > 0.0 {
            Axis::Ends(lo, hi)
        } else {
            Axis::Ends(hi, lo)
        })
    }
    #[inline(always)]
    fn later(&mut self, a: End, b: End) -> End {
        if cmp(self.q, &b, &a) == Ordering::Greater {
            b
        } else {
            a
        }
    }
    #[inline(always)]
    fn earlier(&mut self, a: End, b: End) -> End {
        // tmax = +∞ is above every exit.
        if cmp(self.q, &b, &a) == Ordering::Less {
            b
        } else {
            a
        }
    }
}

/// The slab algorithm, decided exactly: the slab [`walk`] over [`End`]s
/// ([`Deciding`]), whose comparisons [`cmp`] makes by the f64 enclosures
/// where they are apart and exactly where they are not.
/// `forced` skips the enclosures (the exact stage alone).
#[inline(always)]
fn decide(q: &Coords, forced: bool) -> Option<Decision> {
    let mut s = Deciding {
        q,
        forced,
        ends: [(End::param(0.0), End::param(0.0)); 3],
        parallel: [false; 3],
    };
    let (near, far) = match walk(&mut s, End::param(q.tmin), End::param(q.tmax)) {
        Ok(walked) => walked?,
        Err(never) => match never {},
    };
    let Deciding { ends, parallel, .. } = s;
    if cmp(q, &near, &far) == Ordering::Greater {
        return None;
    }
    let mut planes = 0;
    for i in 0..3 {
        let on = if parallel[i] {
            (q.origin[i] == q.min[i]) | (q.origin[i] == q.max[i])
        } else {
            let (lo, hi) = ends[i];
            near.source == lo.source
                || near.source == hi.source
                || cmp(q, &near, &lo) == Ordering::Equal
                || cmp(q, &near, &hi) == Ordering::Equal
        };
        planes += usize::from(on);
    }
    Some(Decision { near, far, planes })
}

pub(super) fn location_of(planes: usize) -> Location {
    match planes {
        0 => Location::Interior,
        1 => Location::Face,
        2 => Location::Edge,
        _ => Location::Corner,
    }
}

/// The robust verdict and, when asked, the exact entry and exit.
type ExactResult<P> = (RobustOf<P>, Option<(Fraction, Fraction)>);

#[inline(always)]
fn run<P: Real>(q: &Coords, forced: bool, fractions: bool) -> ExactResult<P> {
    match decide(q, forced) {
        None => (RobustOf::default(), None),
        Some(d) => (
            RobustOf {
                hit: true,
                t: Some(d.near.round::<P>(q)),
                t_exit: Some(d.far.round::<P>(q)),
                location: Some(location_of(d.planes)),
                ..RobustOf::default()
            },
            fractions.then(|| (d.near.fraction(q), d.far.fraction(q))),
        ),
    }
}

/// A slab end as the filter sees it: the f64 value `t` and its
/// enclosure `[lo, hi]` (`t ± 3.01 u |t|`, see [`End::plane`]); the
/// later of two entries is the componentwise maximum, the earlier of two
/// exits the minimum.
#[derive(Debug, Clone, Copy)]
struct Est {
    lo: f64,
    t: f64,
    hi: f64,
}

impl Est {
    /// A value known exactly (`tmin`, `tmax`, or a placeholder `±∞`).
    #[inline(always)]
    fn known(t: f64) -> Est {
        Est { lo: t, t, hi: t }
    }
}

/// The error of an f64 slab end `(x − o) · (1/d)` (see [`End::plane`]).
#[inline(always)]
fn filter_err(t: f64) -> f64 {
    use crate::arith::filter::{SLACK, TINY, U64};
    3.0 * U64 * SLACK * t.abs() + TINY
}

/// The filter as an instance of the slab [`walk`]: each axis' ends as
/// [`Est`]s, kept (a parallel axis keeps the placeholders `−∞`, `+∞`) to
/// tell afterwards whether the entry and exit are known; the walk stops
/// (`Err(())`, the exact stage decides) where an end has no relative
/// bound, which only f64 inputs reach: a subnormal reciprocal, or an end
/// that overflowed (`1/d` is never NaN: `d` is finite and not zero).
struct Filtering<'q> {
    q: &'q Coords,
    en: [Est; 3],
    ex: [Est; 3],
    on_parallel: usize,
}

impl Slabs for Filtering<'_> {
    type End = Est;
    type Stop = ();
    #[inline(always)]
    fn axis(&mut self, i: usize) -> Result<Axis<Est>, ()> {
        let q = self.q;
        let (o, d) = (q.origin[i], q.dir[i]);
        if d == 0.0 {
            if (o < q.min[i]) | (o > q.max[i]) {
                return Ok(Axis::Outside);
            }
            self.on_parallel += usize::from((o == q.min[i]) | (o == q.max[i]));
            return Ok(Axis::Inside);
        }
        let inv = 1.0 / d;
        let (t1, t2) = ((q.min[i] - o) * inv, (q.max[i] - o) * inv);
        if (inv.abs() < f64::MIN_POSITIVE) | !(t1 - t2).is_finite() {
            return Err(());
        }
        let est = |t: f64| {
            let e = filter_err(t);
            Est {
                lo: t - e,
                t,
                hi: t + e,
            }
        };
        let (a, b) = (est(t1), est(t2));
        let (entry, exit) = if t1 < t2 { (a, b) } else { (b, a) };
        self.en[i] = entry;
        self.ex[i] = exit;
        Ok(Axis::Ends(entry, exit))
    }
    #[inline(always)]
    fn later(&mut self, a: Est, b: Est) -> Est {
        let max = |x: f64, y: f64| if x > y { x } else { y };
        Est {
            lo: max(a.lo, b.lo),
            t: max(a.t, b.t),
            hi: max(a.hi, b.hi),
        }
    }
    #[inline(always)]
    fn earlier(&mut self, a: Est, b: Est) -> Est {
        let min = |x: f64, y: f64| if x < y { x } else { y };
        Est {
            lo: min(a.lo, b.lo),
            t: min(a.t, b.t),
            hi: min(a.hi, b.hi),
        }
    }
}

/// The filter stage, branch-light: the slab [`walk`] over enclosures
/// `t̂ ± γ₃|t̂|` (see [`End::plane`]), and the verdict only when the
/// enclosures leave no doubt — which end is the entry and which the exit,
/// and whether the entry is before the exit. Anything else goes to
/// [`decide`], which compares exactly where it must.
#[inline(always)]
fn filter<P: Real>(q: &Coords) -> Option<RobustOf<P>> {
    let mut s = Filtering {
        q,
        en: [Est::known(f64::NEG_INFINITY); 3],
        ex: [Est::known(f64::INFINITY); 3],
        on_parallel: 0,
    };
    let Some((near, far)) = walk(&mut s, Est::known(q.tmin), Est::known(q.tmax)).ok()? else {
        return Some(RobustOf::default());
    };
    let Filtering {
        en,
        ex,
        on_parallel,
        ..
    } = s;
    if near.lo > far.hi {
        return Some(RobustOf::default());
    }
    // (NaN cannot occur: every value above is finite or a placeholder.)
    if near.hi >= far.lo {
        return None;
    }
    // A certain hit. The entry is known if exactly one candidate's
    // enclosure reaches the largest lower bound (then it is above all the
    // others), and so P(tnear) lies on no other face plane: the other
    // entries are below it, every exit above it. Likewise the exit.
    let reach_near = usize::from(q.tmin >= near.lo)
        + usize::from(en[0].hi >= near.lo)
        + usize::from(en[1].hi >= near.lo)
        + usize::from(en[2].hi >= near.lo);
    let reach_far = usize::from(q.tmax <= far.hi)
        + usize::from(ex[0].lo <= far.hi)
        + usize::from(ex[1].lo <= far.hi)
        + usize::from(ex[2].lo <= far.hi);
    if (reach_near != 1) | (reach_far != 1) {
        return None;
    }
    let near_param = q.tmin >= near.lo;
    let far_param = q.tmax <= far.hi;
    let round = |t: f64, param: bool| {
        if param {
            Some(P::from_f64(t))
        } else {
            crate::arith::certain_round::<P>(t, filter_err(t))
        }
    };
    Some(RobustOf {
        hit: true,
        t: Some(round(near.t, near_param)?),
        t_exit: Some(round(far.t, far_param)?),
        location: Some(location_of(usize::from(!near_param) + on_parallel)),
        ..RobustOf::default()
    })
}

/// The slab test decided exactly, `tnear` and `tfar` correctly rounded to
/// `P`: each comparison by the f64 filter where its enclosures decide,
/// else exactly. Always `Some` (the signature matches the other tests').
#[inline]
pub fn robust_query<P: Real>(q: &Coords) -> Option<RobustOf<P>> {
    #[cold]
    #[inline(never)]
    fn exact<P: Real>(q: &Coords) -> RobustOf<P> {
        run::<P>(q, false, false).0
    }
    Some(filter::<P>(q).unwrap_or_else(|| exact::<P>(q)))
}

/// The exact stage behind the filter (what [`robust_query`] runs where
/// the filter cannot decide), for the batch forms' undecided lanes.
#[cold]
#[inline(never)]
pub(super) fn undecided<P: Real>(q: &Coords) -> RobustOf<P> {
    run::<P>(q, false, false).0
}

/// The exact stage alone (every comparison exact, no filter), with the
/// exact `tnear`, `tfar` as fractions when `fractions`.
pub fn robust_exact<P: Real>(q: &Coords, fractions: bool) -> Option<ExactResult<P>> {
    Some(run::<P>(q, true, fractions))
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
    robust_query::<f32>(&Coords::of(input)).expect("f32 inputs always fit the exact stage")
}

/// The exact verdict of an input of any precision by the fast exact
/// arithmetic, `t` and `t_exit` as fractions.
pub fn exact_verdict_of<F: Real>(input: &InputOf<F>) -> ExactVerdict {
    match run::<F>(&Coords::of(input), false, true) {
        (r, Some((t, t_exit))) => ExactVerdict::from_robust(&r, Some(t), Some(t_exit)),
        (r, None) => ExactVerdict::from_robust(&r, None, None),
    }
}

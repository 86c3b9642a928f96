//! The statement in rationals: the slab algorithm over `rug` rationals
//! (the reference every fast form and the robust form are checked
//! against) and the naive oracle of slide 18, which checks the reference.

use super::{ExactHit, InputOf};
use crate::arith::Real;
use crate::exact::{interval_of, q3_of};
use crate::query::{Location, in_interval};
use rug::Rational;

/// The rationals of a slab input, and each axis as the slab algorithm
/// sees it: a parallel axis (`D_i = 0`) by `R_i − X1` and `R_i − X2`
/// (inside the closed slab iff the first is `≥ 0` and the second `≤ 0`),
/// the others folded into the running entry (from `tmin`) and exit (from
/// `tmax`, `None` for `+∞`). The reference decides from it; the margin
/// (how far an input is from its decision) measures it.
pub(crate) struct Slabs {
    pub o: [Rational; 3],
    pub d: [Rational; 3],
    pub lo: [Rational; 3],
    pub hi: [Rational; 3],
    /// `(R_i − X1, R_i − X2)` of each parallel axis.
    pub parallel: [Option<(Rational, Rational)>; 3],
    /// The largest entry (at least `tmin`).
    pub entry: Rational,
    /// The smallest exit (at most `tmax`).
    pub exit: Option<Rational>,
}

/// The slab algorithm over rationals, every axis visited.
pub(crate) fn slabs<F: Real>(input: &InputOf<F>) -> Slabs {
    let (tmin, tmax) = interval_of(&input.interval);
    let o = q3_of::<F>(input.ray.origin());
    let d = q3_of::<F>(input.ray.dir());
    let lo = q3_of::<F>(input.aabb.min());
    let hi = q3_of::<F>(input.aabb.max());
    let mut parallel = [None, None, None];
    let mut tnear = tmin;
    let mut tfar = tmax;
    for i in 0..3 {
        if d[i].is_zero() {
            parallel[i] = Some((
                Rational::from(&o[i] - &lo[i]),
                Rational::from(&o[i] - &hi[i]),
            ));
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
    Slabs {
        o,
        d,
        lo,
        hi,
        parallel,
        entry: tnear,
        exit: tfar,
    }
}

/// The slab test in exact rational arithmetic (the rug reference).
pub fn reference<F: Real>(input: &InputOf<F>) -> Option<ExactHit> {
    let s = slabs(input);
    let outside = |(below, above): &(Rational, Rational)| *below < 0 || *above > 0;
    if s.parallel.iter().flatten().any(outside) {
        return None;
    }
    // D != 0, so some axis bounded tfar.
    let tfar = s.exit?;
    let tnear = s.entry;
    if tnear > tfar {
        return None;
    }
    let location = location_at(&s.o, &s.d, &s.lo, &s.hi, &tnear);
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

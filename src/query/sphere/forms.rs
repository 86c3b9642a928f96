//! The forms renderers ship, each in any precision with its certificate:
//! the slides' quadratic, the half-`b` form and the form of *Ray Tracing
//! Gems* ch. 7.

use super::*;

// ----------------------------------------------------------------- forms

pub(super) fn v3<F: Real>(v: glam::Vec3) -> F::V3 {
    crate::arith::real::v3_from_f32::<F>(v)
}

pub(super) fn interval_of<F: Real>(i: &Interval) -> (F, F) {
    (F::from_f32(i.tmin()), F::from_f32(i.tmax()))
}

/// The first of `ts` in `[tmin, tmax]`.
pub(super) fn first_in<F: Real>(ts: [F; 2], i: &Interval) -> Option<F> {
    let (tmin, tmax) = interval_of::<F>(i);
    ts.into_iter().find(|t| *t >= tmin && *t <= tmax)
}

/// The slides' test in precision `F`: `Some(t)` of the first root in the
/// interval.
pub(crate) fn textbook_of<F: Real>(input: &Input) -> Option<F> {
    use crate::arith::Vec3Like;
    let (o, d, c) = (
        v3::<F>(input.ray.origin()),
        v3::<F>(input.ray.dir()),
        v3::<F>(input.sphere.center()),
    );
    let r = F::from_f32(input.sphere.radius());
    let (two, four) = (F::from_f64(2.0), F::from_f64(4.0));
    let oc = o - c;
    let a = d.dot(d);
    let b = two * d.dot(oc);
    let cc = oc.dot(oc) - r * r;
    let disc = b * b - four * a * cc;
    if disc.is_nan() || disc < F::ZERO {
        return None;
    }
    let root = disc.sqrt();
    let near = (-b - root) / (two * a);
    let far = (-b + root) / (two * a);
    first_in([near, far], &input.interval)
}

/// The slides' f32 test (what the renderer's f32 mode runs).
pub fn textbook(input: &Input) -> Option<f32> {
    textbook_of::<f32>(input)
}

/// The half-`b` form in precision `F`.
pub(crate) fn half_b_of<F: Real>(input: &Input) -> Option<F> {
    use crate::arith::Vec3Like;
    let (o, d, c) = (
        v3::<F>(input.ray.origin()),
        v3::<F>(input.ray.dir()),
        v3::<F>(input.sphere.center()),
    );
    let r = F::from_f32(input.sphere.radius());
    let oc = o - c;
    let a = d.dot(d);
    let b = d.dot(oc);
    let cc = oc.dot(oc) - r * r;
    let disc = b * b - a * cc;
    if disc.is_nan() || disc < F::ZERO {
        return None;
    }
    let root = disc.sqrt();
    first_in([(-b - root) / a, (-b + root) / a], &input.interval)
}

/// The form of *Ray Tracing Gems* ch. 7 in precision `F` (see the module
/// doc): the discriminant from the centre's distance to the line, the
/// stable root pair, sorted.
pub(crate) fn rtg_of<F: Real>(input: &Input) -> Option<F> {
    use crate::arith::Vec3Like;
    let (o, d, c) = (
        v3::<F>(input.ray.origin()),
        v3::<F>(input.ray.dir()),
        v3::<F>(input.sphere.center()),
    );
    let r = F::from_f32(input.sphere.radius());
    let f = o - c;
    let a = d.dot(d);
    let bp = -f.dot(d);
    let k = bp / a;
    let l = f + d * k;
    let disc = r * r - l.dot(l);
    if disc.is_nan() || disc < F::ZERO {
        return None;
    }
    let cc = f.dot(f) - r * r;
    let s = (a * disc).sqrt();
    let q = if bp >= F::ZERO { bp + s } else { bp - s };
    let (t0, t1) = (cc / q, q / a);
    let (lo, hi) = if t0 > t1 { (t1, t0) } else { (t0, t1) };
    first_in([lo, hi], &input.interval)
}

/// Whether both roots' enclosures decide their membership in the
/// interval, or one certainly lies in it: the form's hit or miss is then
/// the exact one (the hit is "some root in the interval").
pub(super) fn roots_certified<F: Real>(roots: [Rounded<F>; 2], i: &Interval) -> bool {
    let w = roots.map(|t| t.range.within(i));
    w.contains(&Some(true)) || w.iter().all(Option::is_some)
}

pub(super) type R<F> = Rounded<F>;

/// The exact inputs of a form in precision `F`: `R`, `D`, `c`, `r`.
pub(super) type Inputs<F> = ([R<F>; 3], [R<F>; 3], [R<F>; 3], R<F>);

/// The enclosures of the inputs of a form in precision `F`.
pub(super) fn exact_inputs<F: Real>(i: &Input) -> Inputs<F> {
    let f = crate::bound::f64x3;
    (
        R::exact3(f(i.ray.origin())),
        R::exact3(f(i.ray.dir())),
        R::exact3(f(i.sphere.center())),
        R::exact(f64::from(i.sphere.radius())),
    )
}

/// The discriminant's decision: `Some(false)` for a certain miss,
/// `Some(true)` for a certain crossing, `None` when undecided.
pub(super) fn disc_decided<F: Real>(disc: R<F>) -> Option<bool> {
    if disc.range.hi < 0.0 {
        Some(false)
    } else if disc.range.lo > 0.0 {
        Some(true)
    } else {
        None
    }
}

/// The textbook form's certificate in precision `F` (see the module doc).
pub(crate) fn textbook_certified_of<F: Real>(i: &Input) -> bool {
    (|| {
        let (o, d, c, r) = exact_inputs::<F>(i);
        let oc = R::sub3(o, c)?;
        let a = R::dot(d, d)?;
        let b = R::dot(d, oc)?.scale(2.0)?;
        let cc = R::dot(oc, oc)?.minus(r.times(r)?)?;
        let disc = b.times(b)?.minus(a.scale(4.0)?.times(cc)?)?;
        if !disc_decided(disc)? {
            return Some(true);
        }
        let root = disc.sqrt()?;
        let two_a = a.scale(2.0)?;
        let roots = [
            b.negated().minus(root)?.over(two_a)?,
            b.negated().plus(root)?.over(two_a)?,
        ];
        Some(roots_certified(roots, &i.interval))
    })()
    .unwrap_or(false)
}

/// The half-`b` form's certificate in precision `F`.
pub(crate) fn half_b_certified_of<F: Real>(i: &Input) -> bool {
    (|| {
        let (o, d, c, r) = exact_inputs::<F>(i);
        let oc = R::sub3(o, c)?;
        let a = R::dot(d, d)?;
        let b = R::dot(d, oc)?;
        let cc = R::dot(oc, oc)?.minus(r.times(r)?)?;
        let disc = b.times(b)?.minus(a.times(cc)?)?;
        if !disc_decided(disc)? {
            return Some(true);
        }
        let root = disc.sqrt()?;
        let roots = [
            b.negated().minus(root)?.over(a)?,
            b.negated().plus(root)?.over(a)?,
        ];
        Some(roots_certified(roots, &i.interval))
    })()
    .unwrap_or(false)
}

/// The *Ray Tracing Gems* form's certificate in precision `F`. The branch
/// `sign(b')` is the form's own (computed in `F`): with either sign `c/q`
/// and `q/a` are the two roots exactly, so the enclosures hold the true
/// roots whichever branch the form takes.
pub(crate) fn rtg_certified_of<F: Real>(i: &Input) -> bool {
    use crate::arith::Vec3Like;
    (|| {
        let (o, d, c, r) = exact_inputs::<F>(i);
        let f = R::sub3(o, c)?;
        let a = R::dot(d, d)?;
        let bp = R::dot(f, d)?.negated();
        let k = bp.over(a)?;
        let l = [
            f[0].plus(d[0].times(k)?)?,
            f[1].plus(d[1].times(k)?)?,
            f[2].plus(d[2].times(k)?)?,
        ];
        let rr = r.times(r)?;
        let disc = rr.minus(R::dot(l, l)?)?;
        if !disc_decided(disc)? {
            return Some(true);
        }
        let cc = R::dot(f, f)?.minus(rr)?;
        let s = a.times(disc)?.sqrt()?;
        // The form's branch: the sign of its own b'.
        let fh = v3::<F>(i.ray.origin()) - v3::<F>(i.sphere.center());
        let bp_hat = -fh.dot(v3::<F>(i.ray.dir()));
        let q = if bp_hat >= F::ZERO {
            bp.plus(s)?
        } else {
            bp.minus(s)?
        };
        let roots = [cc.over(q)?, q.over(a)?];
        Some(roots_certified(roots, &i.interval))
    })()
    .unwrap_or(false)
}

pub(super) fn answer<F: Real>(t: Option<F>) -> Answer {
    Answer::hit_at(t)
}

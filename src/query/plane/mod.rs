//! Ray versus plane: the course's `Plane { normal … offset … }`.
//!
//! # What it decides
//!
//! The plane is the set `n · P = offset` (`n` non-zero, not necessarily
//! unit). The ray meets it at `t = (offset − n · R) / (n · D)`. `n · D = 0`
//! is a miss located `parallel`, a ray lying in the plane included (as for
//! triangles: a coplanar ray never hits). Boundary conventions, each
//! tested at the boundary itself: the interval is closed, `[tmin, tmax]`
//! (a hit at exactly `tmin` or `tmax` counts; an origin on the plane hits
//! at `t = 0` with the default `tmin = 0`), or `(tmin, tmax]` under
//! `tmin_open`. A hit is located `interior`.
//!
//! # The fast exact stage (no rug)
//!
//! The eleven values `n`, `offset`, `R`, `D` and the constant `1` are
//! `X · 2^E` with integers `|X| < 2^w` ([`Scaled`]). Scaled by `2^(-2E)`,
//! `num = offset · 1 − n · R` and `den = n · D` are integer sums of
//! products of two such integers (the `1` makes `offset` a product too):
//! `|num| < 4 · 2^(2w)`, `|den| < 3 · 2^(2w)`, exact in `2w + 4` signed
//! bits. For f32 inputs `w ≤ 277` (`Wide<16>`); for f64 inputs `w` reaches
//! 2098, past the fixed widths (2048 bits), and then `num / den` is a
//! [`BigInt`] [`Fraction`] (never a panic). The sign of `den`, the
//! comparisons of `num / den` with `tmin` and `tmax` and its correct
//! rounding are exact (`ratio_cmp`, `ratio_round`). An f64 filter ([`Rounded`]
//! enclosures of `n · D`, `offset − n · R` and their quotient) decides
//! first when its enclosures leave no doubt.
//!
//! # The forms and their error bounds
//!
//! `textbook_of` (`textbook`, f32, and `textbook_f64`): `denom = n · D`,
//! `denom == 0` a miss, `t = (offset − n · R) / denom`, kept if in the
//! interval. Its certificate (`textbook_certified_of`) evaluates the same
//! chain on [`Rounded`] enclosures in the form's precision: each dot
//! product carries about `2u` of its absolute terms, the quotient one more
//! rounding, so a wrong hit or miss needs `t` within a few `u |t|` of
//! `tmin` or `tmax`, or a nearly parallel ray whose `n · D` is within its
//! rounding of zero.
//!
//! ```
//! use rayproof::geom::{Interval, Plane, Ray};
//! use rayproof::query::plane::{self, Input};
//! use glam::Vec3;
//! let input = Input {
//!     ray: Ray::new(Vec3::new(0.0, 3.0, 0.0), -Vec3::Y).unwrap(),
//!     interval: Interval::default(),
//!     plane: Plane::new(Vec3::Y, -1.0).unwrap(),
//! };
//! assert_eq!(plane::robust(&input), Some(4.0));
//! assert_eq!(plane::textbook(&input), Some(4.0));
//! ```

use super::{Answer, ExactVerdict, Form, Location, RobustOf, Test};
use crate::arith::root::Ring;
use crate::arith::{Fraction, Precision, Real, Scaled, certain_round, split};
use crate::bound::Rounded;
use crate::geom::{IntervalOf, PlaneOf, RayOf};
use num_bigint::BigInt;
use std::cmp::Ordering;

/// A ray against a plane, coordinates of precision `F`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputOf<F: Real> {
    /// The ray.
    pub ray: RayOf<F>,
    /// The parameter interval searched.
    pub interval: IntervalOf<F>,
    /// The plane.
    pub plane: PlaneOf<F>,
}

/// An f32 ray–plane query.
pub type Input = InputOf<f32>;

/// The eleven values of a query over their common exponent: `n`,
/// `offset`, `R`, `D` and `1`.
struct Ints {
    values: [f64; 11],
    exponent: i32,
    w: u32,
}

impl Ints {
    fn of<F: Real>(i: &InputOf<F>) -> Ints {
        use crate::arith::real::v3_f64;
        let (n, o, d) = (
            v3_f64::<F>(i.plane.normal()),
            v3_f64::<F>(i.ray.origin()),
            v3_f64::<F>(i.ray.dir()),
        );
        let values = [
            n[0],
            n[1],
            n[2],
            i.plane.offset().to_f64(),
            o[0],
            o[1],
            o[2],
            d[0],
            d[1],
            d[2],
            1.0,
        ];
        let s = Scaled::new(values);
        Ints {
            values,
            exponent: s.exponent(),
            w: s.w(),
        }
    }

    fn int<T: Ring>(&self, k: usize) -> T {
        match split(self.values[k]) {
            None => T::make(0, false, 0),
            Some((m, e, neg)) => T::make(m, neg, (e - self.exponent) as u32),
        }
    }

    /// `(num, den)` over `2^(2E)`: `offset · 1 − n · R` and `n · D`.
    fn num_den<T: Ring>(&self) -> (T, T) {
        let v: [T; 11] = std::array::from_fn(|k| self.int(k));
        let dot = |a: usize, b: usize| {
            v[a].clone() * v[b].clone()
                + v[a + 1].clone() * v[b + 1].clone()
                + v[a + 2].clone() * v[b + 2].clone()
        };
        (v[3].clone() * v[10].clone() - dot(0, 4), dot(0, 7))
    }
}

/// What the exact stage finds: parallel, or `t` (any of its uses).
trait Param {
    fn cmp_float(&self, x: f64) -> Ordering;
    fn round32(&self) -> f32;
    fn round64(&self) -> f64;
    fn fraction(&self) -> Fraction;
}

/// `f` of the exact `t = num / den`, or `None` when `den = 0`.
fn with_t<T>(s: &Ints, f: impl Fn(&dyn Param) -> T) -> Option<T> {
    struct Fixed<N>(N, N);
    impl<N: crate::arith::Int> Param for Fixed<N> {
        fn cmp_float(&self, x: f64) -> Ordering {
            crate::arith::ratio_cmp(self.0, self.1, x)
        }
        fn round32(&self) -> f32 {
            crate::arith::ratio_round::<N, f32>(self.0, self.1)
        }
        fn round64(&self) -> f64 {
            crate::arith::ratio_round::<N, f64>(self.0, self.1)
        }
        fn fraction(&self) -> Fraction {
            Fraction::from_ints(self.0, self.1)
        }
    }
    struct Big(Fraction);
    impl Param for Big {
        fn cmp_float(&self, x: f64) -> Ordering {
            self.0.cmp_float(x)
        }
        fn round32(&self) -> f32 {
            self.0.round::<f32>()
        }
        fn round64(&self) -> f64 {
            self.0.round::<f64>()
        }
        fn fraction(&self) -> Fraction {
            self.0.clone()
        }
    }
    crate::arith::scaled::with_width!(2 * s.w + 4, |N| {
        let (num, den) = s.num_den::<N>();
        (!crate::arith::Int::is_zero(&den)).then(|| f(&Fixed(num, den)))
    }, else {
        let (num, den) = s.num_den::<BigInt>();
        Fraction::new(num, den).map(|t| f(&Big(t)))
    })
}

/// Whether the exact `t` lies in the closed `[tmin, tmax]`: the one
/// interval test of the exact verdict and the robust form.
fn inside<F: Real>(t: &dyn Param, interval: &crate::geom::IntervalOf<F>) -> bool {
    let (tmin, tmax) = (interval.tmin().to_f64(), interval.tmax().to_f64());
    t.cmp_float(tmin) != Ordering::Less
        && (!tmax.is_finite() || t.cmp_float(tmax) != Ordering::Greater)
}

/// The exact verdict by the fast exact stage (closed interval; see
/// [`Test::exact`] for `tmin_open`).
pub fn exact_verdict_of<F: Real>(input: &InputOf<F>) -> ExactVerdict {
    let found = with_t(&Ints::of(input), |t| {
        inside(t, &input.interval).then(|| t.fraction())
    });
    match found {
        None => ExactVerdict {
            location: Some(Location::Parallel),
            ..ExactVerdict::miss()
        },
        Some(None) => ExactVerdict::miss(),
        Some(Some(t)) => ExactVerdict {
            hit: true,
            t: Some(t),
            location: Some(Location::Interior),
            ..ExactVerdict::default()
        },
    }
}

/// The f64 filter: `Some(verdict)` when the enclosures decide.
fn filter<P: Real, F: Real>(input: &InputOf<F>) -> Option<RobustOf<P>> {
    use crate::arith::real::v3_f64;
    type E = Rounded<f64>;
    let n = E::exact3(v3_f64::<F>(input.plane.normal()));
    let o = E::exact3(v3_f64::<F>(input.ray.origin()));
    let d = E::exact3(v3_f64::<F>(input.ray.dir()));
    let den = E::dot(n, d)?;
    if den.range.contains_zero() {
        return None;
    }
    let num = E::exact(input.plane.offset().to_f64()).minus(E::dot(n, o)?)?;
    let t = num.over(den)?;
    if !t.range.within(&input.interval)? {
        return Some(RobustOf::default());
    }
    let mid = 0.5 * (t.range.lo + t.range.hi);
    let half = 0.5 * (t.range.hi - t.range.lo);
    Some(RobustOf {
        hit: true,
        t: Some(certain_round::<P>(mid, half)?),
        location: Some(Location::Interior),
        ..RobustOf::default()
    })
}

/// The robust verdict, `t` the nearest float of precision `P` (closed
/// interval).
pub(crate) fn robust_of<P: Real, F: Real>(input: &InputOf<F>) -> RobustOf<P> {
    if let Some(r) = filter::<P, F>(input) {
        return r;
    }
    let found = with_t(&Ints::of(input), |t| {
        inside(t, &input.interval).then(|| {
            if P::PRECISION == 24 {
                P::from_f64(f64::from(t.round32()))
            } else {
                P::from_f64(t.round64())
            }
        })
    });
    match found {
        None => RobustOf {
            location: Some(Location::Parallel),
            ..RobustOf::default()
        },
        Some(None) => RobustOf::default(),
        Some(Some(t)) => RobustOf {
            hit: true,
            t: Some(t),
            location: Some(Location::Interior),
            ..RobustOf::default()
        },
    }
}

/// The robust form (the renderer's): the exact decision, `t` the f32
/// nearest to the exact `t`.
pub fn robust(input: &Input) -> Option<f32> {
    let r = robust_of::<f32, f32>(input);
    r.t.filter(|_| r.hit)
}

// -------------------------------------------------------- rug reference

/// The exact plane parameter `t` by rug, or `Err(Location::Parallel)` when
/// `n · D = 0`. The interval is not checked.
#[cfg(feature = "rug")]
pub(crate) fn reference_t<F: Real>(
    ray: &RayOf<F>,
    plane: &PlaneOf<F>,
) -> Result<rug::Rational, Location> {
    use crate::exact::{dot3, q3_of, q64};
    let n = q3_of::<F>(plane.normal());
    let denom = dot3(&n, &q3_of::<F>(ray.dir()));
    if denom.is_zero() {
        return Err(Location::Parallel);
    }
    Ok((q64(plane.offset().to_f64()) - dot3(&n, &q3_of::<F>(ray.origin()))) / denom)
}

/// The rug reference test of an f32 input: `Some(t)` on a hit (closed
/// interval).
#[cfg(feature = "rug")]
pub fn reference(input: &Input) -> Option<rug::Rational> {
    let t = reference_t(&input.ray, &input.plane).ok()?;
    let (tmin, tmax) = crate::exact::interval_of(&input.interval);
    super::in_interval(&t, &tmin, &tmax).then_some(t)
}

/// The rug reference's verdict (closed interval): a hit located
/// `interior`, or a miss located `parallel` when `n · D = 0`.
#[cfg(feature = "rug")]
pub(crate) fn reference_verdict<F: Real>(input: &InputOf<F>) -> ExactVerdict {
    match reference_t(&input.ray, &input.plane) {
        Err(parallel) => ExactVerdict {
            location: Some(parallel),
            ..ExactVerdict::miss()
        },
        Ok(t) => {
            let (tmin, tmax) = crate::exact::interval_of(&input.interval);
            if super::in_interval(&t, &tmin, &tmax) {
                ExactVerdict {
                    hit: true,
                    t: Some(Fraction::from_rug(&t)),
                    location: Some(Location::Interior),
                    ..ExactVerdict::default()
                }
            } else {
                ExactVerdict::miss()
            }
        }
    }
}

// ----------------------------------------------------------------- forms

/// The textbook test in precision `F`: `Some(t)` on a hit.
pub(crate) fn textbook_of<F: Real>(input: &Input) -> Option<F> {
    use crate::arith::Vec3Like;
    let v = crate::arith::real::v3_from_f32::<F>;
    let n = v(input.plane.normal());
    let denom = n.dot(v(input.ray.dir()));
    if denom == F::ZERO {
        return None;
    }
    let t = (F::from_f32(input.plane.offset()) - n.dot(v(input.ray.origin()))) / denom;
    let (tmin, tmax) = (
        F::from_f32(input.interval.tmin()),
        F::from_f32(input.interval.tmax()),
    );
    (t >= tmin && t <= tmax).then_some(t)
}

/// The f32 test (what the renderer's f32 mode runs).
pub fn textbook(input: &Input) -> Option<f32> {
    textbook_of::<f32>(input)
}

/// The textbook form's certificate in precision `F` (see the module doc):
/// `n · D` certainly non-zero and `t` certainly on one side of each
/// interval end.
pub(crate) fn textbook_certified_of<F: Real>(i: &Input) -> bool {
    type R<F> = Rounded<F>;
    let f = crate::bound::f64x3;
    (|| {
        let n = R::<F>::exact3(f(i.plane.normal()));
        let den = R::dot(n, R::exact3(f(i.ray.dir())))?;
        if den.range.contains_zero() {
            return None;
        }
        let num = R::<F>::exact(f64::from(i.plane.offset()))
            .minus(R::dot(n, R::exact3(f(i.ray.origin())))?)?;
        num.over(den)?.range.within(&i.interval)
    })()
    .is_some()
}

// ---------------------------------------------------------------- the Test

/// Decides [`Input`] exactly and by the textbook form in f32 and f64.
pub struct PlaneTest;

/// Under an open lower end a hit at exactly `tmin` is dropped.
fn open<F: Real>(v: ExactVerdict, i: &InputOf<F>, c: &super::Conventions) -> ExactVerdict {
    super::open_at_tmin(v, i.interval.tmin(), c)
}

impl Test for PlaneTest {
    type Input<F: Real> = InputOf<F>;
    const NAME: &'static str = "plane";
    const CONVENTIONS: &'static [super::Convention] = super::RAY_CONVENTIONS;
    /// The normal is kept (converted); under `P ↦ sP + o·(1, 1, 1)` the
    /// plane `n · P = d` becomes `n · P = s d + o (n_x + n_y + n_z)`:
    /// `dir(offset) + pos(0) · Σn`, exact for the maps the crate uses on
    /// grid inputs (widening, powers of two, `2^40` shifts of small
    /// integers), rounded in `G` otherwise.
    fn map<F: Real, G: Real>(
        i: &InputOf<F>,
        pos: &dyn Fn(F) -> G,
        dir: &dyn Fn(F) -> G,
    ) -> Option<InputOf<G>> {
        let n = i.plane.normal();
        let widen = |x: F| G::from_f64(x.to_f64());
        let normal = super::map3::<F, G>(n, &widen);
        let offset = dir(i.plane.offset()) + pos(F::ZERO) * (normal[0] + normal[1] + normal[2]);
        Some(InputOf {
            ray: super::map_ray(&i.ray, pos, dir)?,
            interval: super::map_interval(&i.interval)?,
            plane: PlaneOf::new(normal, offset).ok()?,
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
                ..*i
            }),
            super::Probe::Point(_) => None,
        }
    }
    fn exact<F: Real>(input: &InputOf<F>, c: &super::Conventions) -> ExactVerdict {
        open(exact_verdict_of(input), input, c)
    }
    fn robust(input: &Input, c: &super::Conventions) -> super::Robust {
        super::open_at_tmin_robust(
            robust_of::<f32, f32>(input),
            input.interval.tmin(),
            c,
            || exact_verdict_of(input),
        )
    }
    fn robust64(input: &Input, c: &super::Conventions) -> RobustOf<f64> {
        super::open_at_tmin_robust(
            robust_of::<f64, f32>(input),
            input.interval.tmin(),
            c,
            || exact_verdict_of(input),
        )
    }
    #[cfg(feature = "rug")]
    fn reference<F: Real>(input: &InputOf<F>, c: &super::Conventions) -> ExactVerdict {
        open(reference_verdict(input), input, c)
    }
    fn forms() -> &'static [Form<Input>] {
        const FORMS: &[Form<Input>] = &[
            Form::new(
                "textbook",
                Precision::F32,
                |i| Answer::hit_at(textbook_of::<f32>(i)),
                textbook_certified_of::<f32>,
            ),
            Form::new(
                "textbook_f64",
                Precision::F64,
                |i| Answer::hit_at(textbook_of::<f64>(i)),
                textbook_certified_of::<f64>,
            ),
        ];
        FORMS
    }
}

impl super::CaseFields for PlaneTest {
    const FIELDS: &'static [&'static str] = &["ray", "tmin", "tmax", "plane"];
    fn read<F: Real>(
        fields: &crate::fields::Fields,
    ) -> Result<InputOf<F>, crate::fields::CaseError> {
        let mut prefix = String::new();
        let p = fields.object("plane", "an object {\"normal\", \"offset\"}", &mut prefix)?;
        let (normal, offset) = (p.vec3::<F>("normal")?, p.num::<F>("offset")?);
        Ok(InputOf {
            ray: fields.ray()?,
            interval: fields.interval()?,
            plane: PlaneOf::new(normal, offset)?,
        })
    }
    fn write<F: Real>(i: &InputOf<F>, m: &mut serde_json::Map<String, serde_json::Value>) {
        use crate::fields::{num_of, vec3_value};
        crate::fields::ray_fields(m, &i.ray, &i.interval);
        let mut p = serde_json::Map::new();
        p.insert("normal".into(), vec3_value::<F>(i.plane.normal()));
        p.insert("offset".into(), num_of::<F>(i.plane.offset()));
        m.insert("plane".into(), serde_json::Value::Object(p));
    }
}

impl super::Classes for PlaneTest {
    fn classes() -> &'static [crate::classes::Class<Input>] {
        classes::CLASSES
    }
    const F64_BASES: &'static [(&'static str, &'static str)] = &[
        ("near_boundary_f64", "in_plane"),
        ("far_offset_f64", "origin_on_plane"),
        ("huge_tiny_f64", "random"),
    ];
    const AROUND: &'static [(&'static str, &'static str)] =
        &[("origin_on_plane", "origin_on_plane")];
}

impl super::Oracles for PlaneTest {
    #[cfg(feature = "rug")]
    fn oracle_checks(i: &Input, reference: &ExactVerdict, _: bool) -> Vec<String> {
        oracle_checks(i, reference)
    }
    #[cfg(feature = "rug")]
    fn margin(i: &Input) -> f64 {
        margin(i)
    }
}

impl super::FuzzInput for PlaneTest {
    #[cfg(feature = "fuzz")]
    fn fuzz_input(u: &mut arbitrary::Unstructured<'_>) -> arbitrary::Result<Option<(Input, bool)>> {
        use arbitrary::Arbitrary;
        Ok(fuzz::input(fuzz::PlaneFuzz::arbitrary(u)?).map(|i| (i, false)))
    }
}

/// The independent check: the reference's hit point `P(t)` lies on the
/// plane, exactly, and a parallel miss has `n · D = 0` by the integer
/// stage too.
#[cfg(feature = "rug")]
fn oracle_checks(i: &Input, reference: &ExactVerdict) -> Vec<String> {
    use crate::exact::{dot3, q, q3};
    let mut out = Vec::new();
    if let Some(t) = &reference.t {
        let t = t.to_rug();
        let (o, d) = (q3(i.ray.origin()), q3(i.ray.dir()));
        let p: [rug::Rational; 3] =
            std::array::from_fn(|k| o[k].clone() + rug::Rational::from(&t * &d[k]));
        if dot3(&q3(i.plane.normal()), &p) != q(i.plane.offset()) {
            out.push(format!("the reference hit at t = {t} is not on the plane"));
        }
    }
    let parallel = with_t(&Ints::of(i), |_| ()).is_none();
    if parallel != (reference.location == Some(Location::Parallel)) {
        out.push(format!(
            "the integer stage says parallel = {parallel}, the reference {:?}",
            reference.location
        ));
    }
    out
}

/// The margin: the relative distance of the exact `t` from `tmin` and
/// `tmax`, and of `n · D` from zero, in roundings.
#[cfg(feature = "rug")]
fn margin(i: &Input) -> f64 {
    use crate::exact::{dot3, q3};
    use crate::margin::ROUNDING;
    let n = q3(i.plane.normal());
    let d = q3(i.ray.dir());
    let den = dot3(&n, &d);
    let perm: f64 = (0..3)
        .map(|k| (f64::from(i.plane.normal()[k]) * f64::from(i.ray.dir()[k])).abs())
        .sum();
    let mut best = if perm == 0.0 {
        0.0
    } else {
        den.to_f64().abs() / perm / ROUNDING
    };
    if let Ok(t) = reference_t(&i.ray, &i.plane) {
        let (tmin, tmax) = crate::exact::interval_of(&i.interval);
        for end in std::iter::once(&tmin).chain(tmax.as_ref()) {
            let gap = rug::Rational::from(&t - end).to_f64().abs();
            let scale = t.to_f64().abs().max(end.to_f64().abs());
            best = best.min(if gap == 0.0 {
                0.0
            } else {
                gap / scale.max(f64::MIN_POSITIVE) / ROUNDING
            });
        }
    }
    best
}

pub mod classes;
#[cfg(feature = "fuzz")]
pub(crate) mod fuzz;

#[cfg(test)]
mod tests;

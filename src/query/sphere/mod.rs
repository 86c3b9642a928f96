//! Ray versus sphere: the quadratic of slide "Ray-Sphere Intersection".
//!
//! # What it decides
//!
//! The sphere is the **surface** `|P − c| = r` (not the ball; `r = 0` is
//! one point). With `P(t) = R + tD`, the ray meets it where
//! `A t² + B t + C = 0`, `A = D · D`, `B = 2 D · (R − c)`,
//! `C = |R − c|² − r²`, i.e. at `t∓ = (−B ∓ √Δ) / 2A`, `Δ = B² − 4AC`.
//! The ray hits iff `Δ ≥ 0` and a root lies in the interval; the hit is
//! the **least** root in it (`t−` when it is in the interval, else `t+`),
//! so a ray starting inside the sphere hits it on the way out.
//!
//! Boundary conventions, each tested at the boundary itself:
//!
//! * the interval is **closed**, `[tmin, tmax]`, unless the case says
//!   `tmin_open` (then `(tmin, tmax]`: a root exactly at `tmin` does not
//!   count, and the other root, if it is in the interval, is the hit — a
//!   ray spawned on the surface going in hits the far side);
//! * a **tangent** ray (`Δ = 0` exactly) **hits**, at the double root,
//!   located `tangent`; every other hit is `secant`;
//! * an **origin on the surface** (`C = 0`) hits at `t = 0` (a root) under
//!   the closed interval with `tmin = 0`, whichever way it points.
//!
//! `exact.t` is the root as a reduced fraction where it is rational (`Δ` a
//! perfect square), else [`ExactVerdict::t_root`], the [`Root`]
//! `root:smaller:A,B,C` / `root:larger:A,B,C`; either way `t_nearest` is
//! the correctly rounded float.
//!
//! # The fast exact stage (no rug)
//!
//! [`robust`] and [`Test::exact`] decide in two stages.
//!
//! **Filter.** The half-`b` quantities `A`, `b = D · (R − c)`,
//! `C`, `Δ/4 = b² − AC` and the roots `(−b ∓ √(Δ/4)) / A` are evaluated on
//! f64 enclosures ([`Rounded`] over f64: interval arithmetic, each
//! operation widened by one f64 rounding and `2^-1074`, and by `2^-40`
//! relative for the rounding of the bounds themselves; no enclosure on
//! overflow). The filter decides when the enclosure of `Δ/4` excludes 0
//! (then: miss, or a certain secant), the enclosures of the roots are clear
//! of `tmin` and `tmax`, and [`certain_round`] rounds the chosen root's
//! enclosure to one float. A tangent is never decided here.
//!
//! **Exact.** Everything else is decided on integers. The ten coordinates
//! `R, D, c, r` are `X · 2^E` with integers `|X| < 2^w` ([`Scaled`]); then
//! `R − c` is below `2^(w+1)`, and scaled by `2^(-2E)` the coefficients are
//! integers with `A < 3 · 2^(2w) < 2^(2w+2)`, `|B| < 2 · 3 · 2^(2w+1) <
//! 2^(2w+4)`, `|C| ≤ max(|R − c|², r²) < 2^(2w+4)`: all below `2^cb`,
//! `cb = 2w + 4`. The discriminant `B² − 4AC` is below `2^(4w+8) + 2^(4w+8)
//! = 2^(4w+9)`, so its sign is exact in `4w + 10` bits. A root is compared
//! with a float (or a rounding midpoint) `x = m · 2^e` by the signs of
//! `q(x)` and `q'(x)` ([`root::cmp_root`], no square root), exact in
//! `cb + 113 + 2|e|` bits ([`root::cmp_bits`]), and rounded correctly by
//! the midpoint search over those comparisons ([`root::round_root`]).
//! For f32 inputs `w ≤ 277` (from `2^-149` to `2^127`'s top bit), so the
//! discriminant needs at most 1118 bits; the comparisons with `tmin`,
//! `tmax` (`|e| ≤ 149`) at most 980, and the rounding of a root to f32
//! or f64 a little more for the rare roots far outside the inputs' range.
//! For f64 inputs `w ≤ 2098` and `4w + 10` reaches 8402 bits: every width
//! is taken from `i128`, `Wide<4…32>` up to 2048 bits and from [`BigInt`]
//! (num-bigint) beyond ([`with_ring!`](crate::with_ring)), so the whole f64
//! range is decided and nothing panics.
//!
//! The rug reference ([`reference_verdict`]) decides by [`Surd`]s
//! `α + β√δ` (exact comparison by squaring with sign bookkeeping): a
//! different formulation (the quarter discriminant, surds, GMP) of the
//! same statement, cross-checked against the fast stage in the tests, the
//! fuzz target and the campaign.
//!
//! # The forms
//!
//! Each in f32 and (suffix `_f64`) in f64 on the f32 inputs, written once
//! over [`Real`]:
//!
//! * `textbook` ([`textbook_of`]): the slides: `a = D·D`, `b = 2 D·(R−c)`,
//!   `c = (R−c)·(R−c) − r²`, `disc = b² − 4ac`, `t = (−b ∓ √disc) / 2a`.
//!   `b² − 4ac` cancels for grazing rays, and `−b + √disc` cancels for the
//!   near root of a ray starting near the surface (the reason renderers
//!   need an epsilon for secondary rays).
//! * `half_b` ([`half_b_of`]): `b = D·(R−c)`, `disc = b² − ac`,
//!   `t = (−b ∓ √disc) / a`: two fewer roundings, the same cancellations.
//! * `rtg` ([`rtg_of`]): E. Haines, J. Günther, T. Akenine-Möller,
//!   "Precision Improvements for Ray/Sphere Intersection", *Ray Tracing
//!   Gems* ch. 7 (2019): the discriminant from the distance of the centre
//!   to the line, `Δ/(4a) = r² − |f + (b'/a) D|²` with `f = R − c`,
//!   `b' = −f·D`, which does not cancel for a distant sphere, and the
//!   stable root pair `q = b' + sign(b') √(a Δ/(4a))`, `t₀ = c/q`,
//!   `t₁ = q/a`, which does not cancel for the near root.
//!
//! # Error bounds of the forms
//!
//! Each form's certificate ([`textbook_certified_of`] and the others)
//! evaluates the form's own chain of operations on [`Rounded`] enclosures
//! in its precision (`u = 2^-24` or `2^-53`, plus the subnormal step per
//! operation): each enclosure holds both the form's computed value and the
//! exact value of the same expression, which for every form is the true
//! `Δ` (up to a positive factor) and the true roots. The answer is
//! certified when the discriminant's enclosure excludes zero and each
//! root's enclosure is clear of `tmin` and `tmax`: then the form and the
//! exact test make every decision alike. Grazing rays (`Δ` within the
//! enclosure's width of 0) and roots within it of an interval end are not
//! certified; the textbook's enclosure of `Δ` is about
//! `2^-24 · (b² + 4|ac|)` wide, and `rtg`'s about `2^-24 · r²`.
//!
//! ```
//! use rayproof::geom::{Interval, Ray, Sphere};
//! use rayproof::query::sphere::{self, Input};
//! use glam::Vec3;
//! let input = Input {
//!     ray: Ray::new(Vec3::new(0.0, 0.0, -5.0), Vec3::Z).unwrap(),
//!     interval: Interval::default(),
//!     sphere: Sphere::new(Vec3::ZERO, 2.0).unwrap(),
//! };
//! assert_eq!(sphere::robust(&input), Some((3.0, rayproof::query::Location::Secant)));
//! assert_eq!(sphere::textbook(&input), Some(3.0));
//! // Through (1, 1) at radius 2: t = 5 − √2, irrational.
//! let off = Input { ray: Ray::new(Vec3::new(1.0, 1.0, -5.0), Vec3::Z).unwrap(), ..input };
//! let v = sphere::exact_verdict_of(&off, false);
//! assert_eq!(v.t, None);
//! assert_eq!(v.t_root.unwrap().to_string(), "root:smaller:1/1,-10/1,23/1");
//! assert_eq!(sphere::robust(&off).unwrap().0, (5.0f64 - 2.0f64.sqrt()) as f32);
//! ```

pub mod root;
#[cfg(feature = "rug")]
mod surd;

pub use root::Root;
#[cfg(feature = "rug")]
pub use surd::Surd;

use super::{Answer, ExactVerdict, Form, Location, RobustOf, Test};
use crate::arith::{Fraction, Precision, Real, Scaled, certain_round, split};
use crate::bound::{Range, Rounded};
use crate::geom::{Interval, IntervalOf, RayOf, SphereOf};
use num_bigint::BigInt;
use root::{Dyadic, Ring, cmp_bits, cmp_root, round_root};
use std::cmp::Ordering;

/// A ray against a sphere, coordinates of precision `F`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputOf<F: Real> {
    /// The ray.
    pub ray: RayOf<F>,
    /// The parameter interval searched.
    pub interval: IntervalOf<F>,
    /// The sphere.
    pub sphere: SphereOf<F>,
}

/// An f32 ray–sphere query.
pub type Input = InputOf<f32>;

// ------------------------------------------------------------ exact stage

/// The coordinates of a sphere query in f64, as the robust form reads
/// them (f32 inputs convert exactly).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coords {
    /// `R`.
    pub origin: [f64; 3],
    /// `D`.
    pub dir: [f64; 3],
    /// `c`.
    pub center: [f64; 3],
    /// `r`.
    pub radius: f64,
    /// `tmin`.
    pub tmin: f64,
    /// `tmax` (finite or `+∞`).
    pub tmax: f64,
}

impl Coords {
    /// The query of an input of any precision.
    pub fn of<F: Real>(i: &InputOf<F>) -> Coords {
        use crate::arith::real::v3_f64;
        Coords {
            origin: v3_f64::<F>(i.ray.origin()),
            dir: v3_f64::<F>(i.ray.dir()),
            center: v3_f64::<F>(i.sphere.center()),
            radius: i.sphere.radius().to_f64(),
            tmin: i.interval.tmin().to_f64(),
            tmax: i.interval.tmax().to_f64(),
        }
    }
}

/// The ten coordinates over their common exponent (see the module doc).
#[derive(Debug, Clone, Copy)]
struct Ints {
    values: [f64; 10],
    exponent: i32,
    w: u32,
}

impl Ints {
    fn of(q: &Coords) -> Ints {
        let (o, d, c) = (q.origin, q.dir, q.center);
        let values = [
            o[0], o[1], o[2], d[0], d[1], d[2], c[0], c[1], c[2], q.radius,
        ];
        let s = Scaled::new(values);
        Ints {
            values,
            exponent: s.exponent(),
            w: s.w(),
        }
    }

    /// `cb`: every scaled coefficient is below `2^cb`.
    fn cb(&self) -> u32 {
        2 * self.w + 4
    }

    fn int<T: Ring>(&self, k: usize) -> T {
        match split(self.values[k]) {
            None => T::make(0, false, 0),
            Some((m, e, neg)) => T::make(m, neg, (e - self.exponent) as u32),
        }
    }

    /// `[A, B, C]` scaled by `2^(-2E)`, exact in any ring of `cb + 1` bits.
    fn coefficients<T: Ring>(&self) -> [T; 3] {
        let v: [T; 10] = std::array::from_fn(|k| self.int(k));
        let oc: [T; 3] = std::array::from_fn(|k| v[k].clone() - v[6 + k].clone());
        let d = [v[3].clone(), v[4].clone(), v[5].clone()];
        let dot = |x: &[T; 3], y: &[T; 3]| {
            x[0].clone() * y[0].clone() + x[1].clone() * y[1].clone() + x[2].clone() * y[2].clone()
        };
        let half = dot(&d, &oc);
        let r = v[9].clone();
        [
            dot(&d, &d),
            half.clone() + half,
            dot(&oc, &oc) - r.clone() * r,
        ]
    }

    /// The sign of `B² − 4AC`, exactly (`4w + 10` bits).
    fn discriminant_sign(&self) -> i8 {
        fn sign<T: Ring>(s: &Ints) -> i8 {
            let [a, b, c] = s.coefficients::<T>();
            (b.clone() * b - T::make(4, false, 0) * a * c).sgn()
        }
        crate::with_ring!(4 * self.w + 10, |T| sign::<T>(self))
    }

    /// Compares a root with the dyadic `x`, exactly.
    fn cmp(&self, larger: bool, x: Dyadic) -> Ordering {
        fn at<T: Ring>(s: &Ints, larger: bool, x: Dyadic) -> Ordering {
            let [a, b, c] = s.coefficients::<T>();
            cmp_root(&a, &b, &c, larger, x)
        }
        crate::with_ring!(cmp_bits(self.cb(), x.e), |T| at::<T>(self, larger, x))
    }
}

/// Which root is hit, and whether the ray is tangent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Decision {
    larger: bool,
    tangent: bool,
}

/// Whether `cmp(root, tmin)` and `cmp(root, tmax)` put the root in the
/// interval (open at `tmin` when `open`).
fn inside(lo: Ordering, hi: Option<Ordering>, open: bool) -> bool {
    let above = if open {
        lo == Ordering::Greater
    } else {
        lo != Ordering::Less
    };
    above && hi.is_none_or(|h| h != Ordering::Greater)
}

/// The decision on integers alone.
fn decide_exact(q: &Coords, s: &Ints, open: bool) -> Option<Decision> {
    let sign = s.discriminant_sign();
    if sign < 0 {
        return None;
    }
    let (tmin, tmax) = (
        Dyadic::of(q.tmin),
        q.tmax.is_finite().then(|| Dyadic::of(q.tmax)),
    );
    [false, true]
        .into_iter()
        .find(|&larger| inside(s.cmp(larger, tmin), tmax.map(|x| s.cmp(larger, x)), open))
        .map(|larger| Decision {
            larger,
            tangent: sign == 0,
        })
}

/// What the filter decides: a miss, or a certain secant hit with the hit
/// root's enclosure.
enum Filtered {
    Miss,
    Hit { larger: bool, t: Range },
}

/// The f64 filter (see the module doc); `None` when undecided.
#[inline]
fn filter(q: &Coords, open: bool) -> Option<Filtered> {
    type E = Rounded<f64>;
    let o = E::exact3(q.origin);
    let d = E::exact3(q.dir);
    let c = E::exact3(q.center);
    let r = E::exact(q.radius);
    let oc = E::sub3(o, c)?;
    let a = E::dot(d, d)?;
    let b = E::dot(d, oc)?;
    let cc = E::dot(oc, oc)?.minus(r.times(r)?)?;
    let disc = b.times(b)?.minus(a.times(cc)?)?;
    if disc.range.hi < 0.0 {
        return Some(Filtered::Miss);
    }
    if disc.range.lo <= 0.0 {
        return None;
    }
    let root = disc.sqrt()?;
    let roots = [
        b.negated().minus(root)?.over(a)?,
        b.negated().plus(root)?.over(a)?,
    ];
    for (k, t) in roots.iter().enumerate() {
        let above = if open {
            t.range.gt(q.tmin)?
        } else {
            t.range.ge(q.tmin)?
        };
        let below = if q.tmax.is_finite() {
            t.range.le(q.tmax)?
        } else {
            true
        };
        if above && below {
            return Some(Filtered::Hit {
                larger: k == 1,
                t: t.range,
            });
        }
    }
    Some(Filtered::Miss)
}

/// An f64 estimate of a root from the f64 inputs (only where the search
/// starts).
fn estimate(q: &Coords, larger: bool) -> f64 {
    let oc: [f64; 3] = std::array::from_fn(|k| q.origin[k] - q.center[k]);
    let dot = |x: [f64; 3], y: [f64; 3]| x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
    root::estimate(
        dot(q.dir, q.dir),
        2.0 * dot(q.dir, oc),
        dot(oc, oc) - q.radius * q.radius,
        larger,
    )
}

/// The exact root rounded to `P`.
fn round_exact<P: Real>(q: &Coords, s: &Ints, larger: bool) -> P {
    round_root::<P>(|x| s.cmp(larger, x), estimate(q, larger))
}

fn location(tangent: bool) -> Location {
    if tangent {
        Location::Tangent
    } else {
        Location::Secant
    }
}

/// The robust verdict of a query, `t` correctly rounded to `P`, under an
/// open (`open`) or closed lower end.
pub fn robust_query<P: Real>(q: &Coords, open: bool) -> RobustOf<P> {
    let hit = |t: P, tangent: bool| RobustOf {
        hit: true,
        t: Some(t),
        location: Some(location(tangent)),
        ..RobustOf::default()
    };
    match filter(q, open) {
        Some(Filtered::Miss) => RobustOf::default(),
        Some(Filtered::Hit { larger, t }) => {
            let mid = 0.5 * (t.lo + t.hi);
            let half = 0.5 * (t.hi - t.lo);
            let t = certain_round::<P>(mid, half)
                .unwrap_or_else(|| round_exact::<P>(q, &Ints::of(q), larger));
            hit(t, false)
        }
        None => {
            let s = Ints::of(q);
            match decide_exact(q, &s, open) {
                None => RobustOf::default(),
                Some(d) => hit(round_exact::<P>(q, &s, d.larger), d.tangent),
            }
        }
    }
}

/// The exact stage alone (no filter): the robust verdict, `t` rounded to
/// `P` by the exact search.
pub fn robust_exact<P: Real>(q: &Coords, open: bool) -> RobustOf<P> {
    let s = Ints::of(q);
    match decide_exact(q, &s, open) {
        None => RobustOf::default(),
        Some(d) => RobustOf {
            hit: true,
            t: Some(round_exact::<P>(q, &s, d.larger)),
            location: Some(location(d.tangent)),
            ..RobustOf::default()
        },
    }
}

/// The robust form (the renderer's): the f32 nearest to the exact `t` of
/// the hit and where it lies, or `None` on a miss (closed interval).
pub fn robust(input: &Input) -> Option<(f32, Location)> {
    let r = robust_query::<f32>(&Coords::of(input), false);
    Some((r.t?, r.location?)).filter(|_| r.hit)
}

/// A scaled integer as the fraction `x · 2^(2E)`.
fn scaled(x: BigInt, exponent: i32) -> Fraction {
    let e = 2 * i64::from(exponent);
    let one = BigInt::from(1);
    if e >= 0 {
        Fraction::new(x << e as usize, one).expect("non-zero denominator")
    } else {
        Fraction::new(x, one << (-e) as usize).expect("non-zero denominator")
    }
}

/// The exact verdict by the fast exact stage: `t` as a fraction where the
/// root is rational, else `t_root`.
pub fn exact_verdict_of<F: Real>(input: &InputOf<F>, open: bool) -> ExactVerdict {
    let q = Coords::of(input);
    let s = Ints::of(&q);
    let decision = match filter(&q, open) {
        Some(Filtered::Miss) => None,
        Some(Filtered::Hit { larger, .. }) => Some(Decision {
            larger,
            tangent: false,
        }),
        None => decide_exact(&q, &s, open),
    };
    let Some(d) = decision else {
        return ExactVerdict::miss();
    };
    let [a, b, c] = s.coefficients::<BigInt>();
    let disc = &b * &b - BigInt::from(4) * &a * &c;
    let sq = disc.sqrt();
    let (t, t_root) = if &sq * &sq == disc {
        let num = if d.larger { -&b + sq } else { -&b - sq };
        let t = Fraction::new(num, BigInt::from(2) * &a).expect("A > 0");
        (Some(t), None)
    } else {
        let e = s.exponent;
        let root = Root {
            a: scaled(a, e),
            b: scaled(b, e),
            c: scaled(c, e),
            larger: d.larger,
        };
        (None, Some(root))
    };
    ExactVerdict {
        hit: true,
        t,
        t_root,
        location: Some(location(d.tangent)),
        ..ExactVerdict::default()
    }
}

// -------------------------------------------------------- rug reference

/// An exact hit by the rug reference.
#[cfg(feature = "rug")]
#[derive(Debug, Clone, PartialEq)]
pub struct ExactHit {
    /// The ray parameter: a root of the quadratic.
    pub t: Surd,
    /// Whether `t` is the near root `t−` (the ray enters the sphere there).
    pub entering: bool,
    /// `secant` or `tangent`.
    pub location: Location,
}

/// `√x` when the rational `x >= 0` is the square of a rational.
#[cfg(feature = "rug")]
fn rational_sqrt(x: &rug::Rational) -> Option<rug::Rational> {
    let (n, d) = (x.numer(), x.denom());
    (n.is_perfect_square() && d.is_perfect_square())
        .then(|| rug::Rational::from((n.clone().sqrt(), d.clone().sqrt())))
}

/// The rug quantities of an input: `a = D·D`, `b = D·(R−c)` (half), `c`.
#[cfg(feature = "rug")]
fn reference_coefficients<F: Real>(input: &InputOf<F>) -> [rug::Rational; 3] {
    use crate::exact::{dot3, q3_of, q64, sub3};
    let o = q3_of::<F>(input.ray.origin());
    let d = q3_of::<F>(input.ray.dir());
    let c = q3_of::<F>(input.sphere.center());
    let r = q64(input.sphere.radius().to_f64());
    let oc = sub3(&o, &c);
    [
        dot3(&d, &d),
        dot3(&d, &oc),
        dot3(&oc, &oc) - rug::Rational::from(&r * &r),
    ]
}

/// The rug reference: the least root in the interval (open at `tmin` when
/// `open`), or `None` for a miss.
#[cfg(feature = "rug")]
pub fn reference_hit<F: Real>(input: &InputOf<F>, open: bool) -> Option<ExactHit> {
    use rug::Rational;
    let [a, b, cc] = reference_coefficients(input);
    let disc = Rational::from(&b * &b) - a.clone() * &cc;
    if disc.is_negative() {
        return None;
    }
    let location = location(disc.is_zero());
    let centre = -b / &a;
    let roots: [Surd; 2] = match rational_sqrt(&disc) {
        Some(s) => {
            let s = s / &a;
            [
                Surd::rational(Rational::from(&centre - &s)),
                Surd::rational(Rational::from(&centre + &s)),
            ]
        }
        None => {
            let inv = Rational::from(a.recip_ref());
            [
                Surd {
                    a: centre.clone(),
                    b: Rational::from(-&inv),
                    d: disc.clone(),
                },
                Surd {
                    a: centre,
                    b: inv,
                    d: disc,
                },
            ]
        }
    };
    let (tmin, tmax) = crate::exact::interval_of(&input.interval);
    let inside = |t: &Surd| {
        let lo = t.cmp_rational(&tmin);
        (if open {
            lo == Ordering::Greater
        } else {
            lo != Ordering::Less
        }) && tmax
            .as_ref()
            .is_none_or(|m| t.cmp_rational(m) != Ordering::Greater)
    };
    let [near, far] = roots;
    if inside(&near) {
        Some(ExactHit {
            t: near,
            entering: true,
            location,
        })
    } else if inside(&far) {
        Some(ExactHit {
            t: far,
            entering: false,
            location,
        })
    } else {
        None
    }
}

/// The rug reference's test of an f32 input, closed interval (what the
/// renderer breaks ties of equal rounded `t` with).
#[cfg(feature = "rug")]
pub fn reference(input: &Input) -> Option<ExactHit> {
    reference_hit(input, false)
}

/// The rug reference's verdict: `t` as a fraction where rational, else
/// `t_root` with `A = a`, `B = 2b`, `C = c` from rug.
#[cfg(feature = "rug")]
pub fn reference_verdict<F: Real>(input: &InputOf<F>, open: bool) -> ExactVerdict {
    let Some(hit) = reference_hit(input, open) else {
        return ExactVerdict::miss();
    };
    let (t, t_root) = match hit.t.as_rational() {
        Some(t) => (Some(Fraction::from_rug(t)), None),
        None => {
            let [a, b, c] = reference_coefficients(input);
            let b2 = rug::Rational::from(&b * 2u32);
            (
                None,
                Root::new(
                    Fraction::from_rug(&a),
                    Fraction::from_rug(&b2),
                    Fraction::from_rug(&c),
                    !hit.entering,
                ),
            )
        }
    };
    ExactVerdict {
        hit: true,
        t,
        t_root,
        location: Some(hit.location),
        ..ExactVerdict::default()
    }
}

// ----------------------------------------------------------------- forms

fn v3<F: Real>(v: glam::Vec3) -> F::V3 {
    crate::arith::real::v3_from_f32::<F>(v)
}

fn interval_of<F: Real>(i: &Interval) -> (F, F) {
    (F::from_f32(i.tmin()), F::from_f32(i.tmax()))
}

/// The first of `ts` in `[tmin, tmax]`.
fn first_in<F: Real>(ts: [F; 2], i: &Interval) -> Option<F> {
    let (tmin, tmax) = interval_of::<F>(i);
    ts.into_iter().find(|t| *t >= tmin && *t <= tmax)
}

/// The slides' test in precision `F`: `Some(t)` of the first root in the
/// interval.
pub fn textbook_of<F: Real>(input: &Input) -> Option<F> {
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
pub fn half_b_of<F: Real>(input: &Input) -> Option<F> {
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
pub fn rtg_of<F: Real>(input: &Input) -> Option<F> {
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
fn roots_certified<F: Real>(roots: [Rounded<F>; 2], i: &Interval) -> bool {
    let w = roots.map(|t| t.range.within(i));
    w.contains(&Some(true)) || w.iter().all(Option::is_some)
}

type R<F> = Rounded<F>;

/// The exact inputs of a form in precision `F`: `R`, `D`, `c`, `r`.
type Inputs<F> = ([R<F>; 3], [R<F>; 3], [R<F>; 3], R<F>);

/// The enclosures of the inputs of a form in precision `F`.
fn exact_inputs<F: Real>(i: &Input) -> Inputs<F> {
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
fn disc_decided<F: Real>(disc: R<F>) -> Option<bool> {
    if disc.range.hi < 0.0 {
        Some(false)
    } else if disc.range.lo > 0.0 {
        Some(true)
    } else {
        None
    }
}

/// The textbook form's certificate in precision `F` (see the module doc).
pub fn textbook_certified_of<F: Real>(i: &Input) -> bool {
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
pub fn half_b_certified_of<F: Real>(i: &Input) -> bool {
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
pub fn rtg_certified_of<F: Real>(i: &Input) -> bool {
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

fn answer<F: Real>(t: Option<F>) -> Answer {
    Answer::hit_at(t)
}

// ---------------------------------------------------------------- the Test

/// Decides [`Input`] exactly and by the textbook, half-`b` and *Ray
/// Tracing Gems* forms in f32 and f64.
pub struct SphereTest;

impl Test for SphereTest {
    type Input<F: Real> = InputOf<F>;
    const NAME: &'static str = "sphere";
    const CONVENTIONS: &'static [super::Convention] = super::RAY_CONVENTIONS;
    const FIELDS: &'static [&'static str] = &["ray", "tmin", "tmax", "sphere"];
    const BOUNDARY: &'static [Location] = &[Location::Tangent];

    fn read<F: Real>(fields: &crate::case::Fields) -> Result<InputOf<F>, crate::case::CaseError> {
        let mut prefix = String::new();
        let s = fields.object("sphere", "an object {\"center\", \"radius\"}", &mut prefix)?;
        let (center, radius) = (s.vec3::<F>("center")?, s.num::<F>("radius")?);
        Ok(InputOf {
            ray: fields.ray()?,
            interval: fields.interval()?,
            sphere: SphereOf::new(center, radius)?,
        })
    }
    fn write<F: Real>(i: &InputOf<F>, m: &mut serde_json::Map<String, serde_json::Value>) {
        use crate::case::{num_of, vec3_value};
        crate::case::ray_fields(m, &i.ray, &i.interval);
        let mut s = serde_json::Map::new();
        s.insert("center".into(), vec3_value::<F>(i.sphere.center()));
        s.insert("radius".into(), num_of::<F>(i.sphere.radius()));
        m.insert("sphere".into(), serde_json::Value::Object(s));
    }
    /// The centre is a position, the radius a length (mapped as a
    /// direction: scaled, never shifted).
    fn map<F: Real, G: Real>(
        i: &InputOf<F>,
        pos: &dyn Fn(F) -> G,
        dir: &dyn Fn(F) -> G,
    ) -> Option<InputOf<G>> {
        Some(InputOf {
            ray: super::map_ray(&i.ray, pos, dir)?,
            interval: super::map_interval(&i.interval)?,
            sphere: SphereOf::new(
                super::map3::<F, G>(i.sphere.center(), pos),
                dir(i.sphere.radius()).abs(),
            )
            .ok()?,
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
        exact_verdict_of(input, c.tmin_open)
    }
    fn robust(input: &Input, c: &super::Conventions) -> super::Robust {
        robust_query::<f32>(&Coords::of(input), c.tmin_open)
    }
    fn robust64(input: &Input, c: &super::Conventions) -> RobustOf<f64> {
        robust_query::<f64>(&Coords::of(input), c.tmin_open)
    }
    #[cfg(feature = "rug")]
    fn reference<F: Real>(input: &InputOf<F>, c: &super::Conventions) -> ExactVerdict {
        reference_verdict(input, c.tmin_open)
    }
    fn forms() -> &'static [Form<Input>] {
        const FORMS: &[Form<Input>] = &[
            Form::new(
                "textbook",
                Precision::F32,
                |i| answer(textbook_of::<f32>(i)),
                textbook_certified_of::<f32>,
            ),
            Form::new(
                "half_b",
                Precision::F32,
                |i| answer(half_b_of::<f32>(i)),
                half_b_certified_of::<f32>,
            ),
            Form::new(
                "rtg",
                Precision::F32,
                |i| answer(rtg_of::<f32>(i)),
                rtg_certified_of::<f32>,
            ),
            Form::new(
                "textbook_f64",
                Precision::F64,
                |i| answer(textbook_of::<f64>(i)),
                textbook_certified_of::<f64>,
            ),
            Form::new(
                "half_b_f64",
                Precision::F64,
                |i| answer(half_b_of::<f64>(i)),
                half_b_certified_of::<f64>,
            ),
            Form::new(
                "rtg_f64",
                Precision::F64,
                |i| answer(rtg_of::<f64>(i)),
                rtg_certified_of::<f64>,
            ),
        ];
        FORMS
    }
    fn classes() -> &'static [crate::harness::generate::Class<Input>] {
        classes::CLASSES
    }
    const F64_BASES: &'static [(&'static str, &'static str)] = &[
        ("near_boundary_f64", "tangent"),
        ("far_offset_f64", "tangent"),
        ("huge_tiny_f64", "random"),
    ];
    const AROUND: &'static [(&'static str, &'static str)] = &[("tangent", "tangent")];
    #[cfg(feature = "rug")]
    fn oracle_checks(i: &Input, reference: &ExactVerdict, _: bool) -> Vec<String> {
        oracles::checks(i, reference)
    }
    #[cfg(feature = "rug")]
    fn margin(i: &Input) -> f64 {
        oracles::margin(i)
    }
}

pub mod classes;
#[cfg(feature = "rug")]
mod oracles;

#[cfg(test)]
mod tests;

//! The robust ray–sphere test: an f64 filter, and an exact stage on
//! integers over the coordinates' common exponent that decides the
//! discriminant's sign and rounds the root correctly.

use super::*;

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
    pub(crate) fn of<F: Real>(i: &InputOf<F>) -> Coords {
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
pub(super) struct Ints {
    values: [f64; 10],
    exponent: i32,
    w: u32,
}

impl Ints {
    pub(super) fn of(q: &Coords) -> Ints {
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
        crate::arith::root::with_ring!(4 * self.w + 10, |T| sign::<T>(self))
    }

    /// An f64 estimate of a root from the exact coefficients and
    /// discriminant (see `root::estimate_exact`): where the exact search
    /// starts, so that it needs a few comparisons, not a gallop over the
    /// floats that an estimate from cancelling f64 arithmetic costs.
    pub(super) fn estimate(&self, larger: bool) -> f64 {
        fn at<T: Ring>(s: &Ints, larger: bool) -> f64 {
            let [a, b, c] = s.coefficients::<T>();
            let disc = b.clone() * b.clone() - T::make(4, false, 0) * a.clone() * c.clone();
            root::estimate_exact(a.approx(), b.approx(), c.approx(), disc.approx(), larger)
        }
        crate::arith::root::with_ring!(4 * self.w + 10, |T| at::<T>(self, larger))
    }

    /// Compares a root with the dyadic `x`, exactly.
    fn cmp(&self, larger: bool, x: Dyadic) -> Ordering {
        fn at<T: Ring>(s: &Ints, larger: bool, x: Dyadic) -> Ordering {
            let [a, b, c] = s.coefficients::<T>();
            cmp_root(&a, &b, &c, larger, x)
        }
        crate::arith::root::with_ring!(cmp_bits(self.cb(), x.e), |T| at::<T>(self, larger, x))
    }
}

/// Which root is hit, and whether the ray is tangent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Decision {
    larger: bool,
    tangent: bool,
}

/// Whether `cmp(root, tmin)` and `cmp(root, tmax)` put the root in the
/// interval (open at `tmin` when `open`).
pub(super) fn inside(lo: Ordering, hi: Option<Ordering>, open: bool) -> bool {
    let above = if open {
        lo == Ordering::Greater
    } else {
        lo != Ordering::Less
    };
    above && hi.is_none_or(|h| h != Ordering::Greater)
}

/// The decision on integers alone.
pub(super) fn decide_exact(q: &Coords, s: &Ints, open: bool) -> Option<Decision> {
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
pub(super) enum Filtered {
    Miss,
    Hit { larger: bool, t: Range },
}

/// The f64 filter (see the module doc); `None` when undecided.
#[inline]
pub(super) fn filter(q: &Coords, open: bool) -> Option<Filtered> {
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

/// The exact root rounded to `P`.
pub(super) fn round_exact<P: Real>(s: &Ints, larger: bool) -> P {
    round_root::<P>(|x| s.cmp(larger, x), s.estimate(larger))
}

pub(super) fn location(tangent: bool) -> Location {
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
                .unwrap_or_else(|| round_exact::<P>(&Ints::of(q), larger));
            hit(t, false)
        }
        None => {
            let s = Ints::of(q);
            match decide_exact(q, &s, open) {
                None => RobustOf::default(),
                Some(d) => hit(round_exact::<P>(&s, d.larger), d.tangent),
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
            t: Some(round_exact::<P>(&s, d.larger)),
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
pub(super) fn scaled(x: BigInt, exponent: i32) -> Fraction {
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

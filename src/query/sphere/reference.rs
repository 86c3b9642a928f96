//! The rug reference: the roots as surds in rationals, the least in the
//! interval; feature `rug`.

use super::*;

// -------------------------------------------------------- rug reference

/// An exact hit by the rug reference.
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
pub(super) fn rational_sqrt(x: &rug::Rational) -> Option<rug::Rational> {
    let (n, d) = (x.numer(), x.denom());
    (n.is_perfect_square() && d.is_perfect_square())
        .then(|| rug::Rational::from((n.clone().sqrt(), d.clone().sqrt())))
}

/// The rug quantities of an input: `a = D·D`, `b = D·(R−c)` (half), `c`.
pub(super) fn reference_coefficients<F: Real>(input: &InputOf<F>) -> [rug::Rational; 3] {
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
pub(crate) fn reference_hit<F: Real>(input: &InputOf<F>, open: bool) -> Option<ExactHit> {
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
pub fn reference(input: &Input) -> Option<ExactHit> {
    reference_hit(input, false)
}

/// The rug reference's verdict: `t` as a fraction where rational, else
/// `t_root` with `A = a`, `B = 2b`, `C = c` from rug.
pub(crate) fn reference_verdict<F: Real>(input: &InputOf<F>, open: bool) -> ExactVerdict {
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

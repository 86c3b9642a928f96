//! The sphere test's independent oracles (rug) and its margin.

use super::{Input, Surd, reference_coefficients, reference_hit};
use crate::exact::{q, q3};
use crate::margin::ROUNDING;
use crate::query::ExactVerdict;
use rug::Rational;

/// `|u × v|²`.
fn cross_sq(u: &[Rational; 3], v: &[Rational; 3]) -> Rational {
    let c = |i: usize, j: usize| Rational::from(&u[i] * &v[j]) - Rational::from(&u[j] * &v[i]);
    let (x, y, z) = (c(1, 2), c(2, 0), c(0, 1));
    Rational::from(&x * &x) + Rational::from(&y * &y) + Rational::from(&z * &z)
}

/// The cross-checks of one input (any message is a bug):
///
/// * the quarter discriminant `b² − ac` of the reference equals the
///   geometric one, `a r² − |D × (R − c)|²` (Lagrange's identity: the
///   ray's distance from the centre against the radius);
/// * the reference's root solves the quadratic exactly: with
///   `t = α + β√δ`, `a t² + 2b t + c = 0` means both
///   `a(α² + β²δ) + 2bα + c` and `2β(aα + b)` vanish;
/// * the reference's own correct rounding of its root ([`Surd::round_to_f32`],
///   searching by surd comparisons) equals the rounding of the verdict's
///   `t` or `t_root` (the fast stage's search by quadratic signs).
pub(super) fn checks(i: &Input, reference: &ExactVerdict) -> Vec<String> {
    let mut out = Vec::new();
    let [a, b, c] = reference_coefficients(i);
    let oc = {
        let (o, cc) = (q3(i.ray.origin()), q3(i.sphere.center()));
        [
            Rational::from(&o[0] - &cc[0]),
            Rational::from(&o[1] - &cc[1]),
            Rational::from(&o[2] - &cc[2]),
        ]
    };
    let d = q3(i.ray.dir());
    let r = q(i.sphere.radius());
    let disc = Rational::from(&b * &b) - Rational::from(&a * &c);
    let geometric = Rational::from(&a * &r) * &r - cross_sq(&d, &oc);
    if disc != geometric {
        out.push(format!(
            "sphere discriminant b² − ac = {disc} but a r² − |D × (R − c)|² = {geometric}"
        ));
    }
    if let Some(hit) = reference_hit(i, false) {
        let Surd {
            a: alpha,
            b: beta,
            d: delta,
        } = &hit.t;
        let rational = Rational::from(alpha * alpha) + Rational::from(beta * beta) * delta;
        let part = Rational::from(&a * &rational) + Rational::from(&b * alpha) * 2u32 + &c;
        let root_part =
            Rational::from(beta * 2u32) * (Rational::from(&a * alpha) + &b) * delta.clone();
        if !part.is_zero() || !root_part.is_zero() {
            out.push(format!(
                "the reference root {:?} does not solve the quadratic",
                hit.t
            ));
        }
        let surd = hit.t.round_to_f32();
        let rounded = reference.rounded::<f32>().t;
        if reference.hit && rounded != Some(surd) {
            out.push(format!(
                "surd rounding {surd} != root rounding {rounded:?} of {:?}",
                reference.t_root
            ));
        }
    }
    out
}

/// How far the input is from its decision's boundary, in roundings: the
/// discriminant relative to its terms (tangency), and at each interval
/// end `e` the quadratic `q(e) = a e² + 2b e + c` relative to its terms
/// `a e² + |2b e| + |R − c|² + r²` (a root at `e` is `q(e) = 0`; at
/// `e = 0` this is the cancellation of `c = |R − c|² − r²`, what decides
/// a ray starting near the surface).
pub(super) fn margin(i: &Input) -> f64 {
    let [a, b, c] = reference_coefficients(i);
    let rel = |x: &Rational, scale: f64| {
        if x.is_zero() {
            0.0
        } else if scale == 0.0 || !scale.is_finite() {
            f64::INFINITY
        } else {
            x.to_f64().abs() / scale / ROUNDING
        }
    };
    let disc = Rational::from(&b * &b) - Rational::from(&a * &c);
    let mut best = rel(
        &disc,
        (Rational::from(&b * &b) + Rational::from(&a * &c).abs()).to_f64(),
    );
    if disc.is_negative() {
        return best;
    }
    let oc2 = (Rational::from(&c) + q(i.sphere.radius()) * q(i.sphere.radius())).to_f64();
    let r2 = f64::from(i.sphere.radius()).powi(2);
    let (tmin, tmax) = crate::exact::interval_of(&i.interval);
    for e in std::iter::once(&tmin).chain(tmax.as_ref()) {
        let value = Rational::from(&a * e) * e + Rational::from(&b * e) * 2u32 + &c;
        let ef = e.to_f64();
        let scale = a.to_f64() * ef * ef + (2.0 * b.to_f64() * ef).abs() + oc2 + r2;
        best = best.min(rel(&value, scale));
    }
    best
}

//! Roots of quadratics, exactly: the `t` of a ray–sphere hit.
//!
//! The parameter of a sphere hit is a root of `A t² + B t + C = 0` with
//! `A > 0` and `B² − 4AC ≥ 0`: irrational in general, so it cannot be a
//! [`Fraction`]. It is compared with a float `x` exactly, without a square
//! root, by two signs (`cmp_root`): that of the quadratic at `x`,
//! `q(x) = A x² + B x + C` (negative strictly between the roots, zero at
//! a root, positive outside), and that of `q'(x) = 2A x + B` (which side of
//! the vertex `−B / 2A` the point `x` lies on). Every float and every
//! midpoint between two neighbouring floats is a dyadic `m · 2^e`, so both
//! signs are signs of integer polynomials, computed exactly in a [`Ring`]
//! wide enough for them (`cmp_bits`); correct rounding is then the
//! midpoint search of [`round_search`], with the exact comparisons as its
//! oracle and an f64 estimate only choosing where to start.
//!
//! [`Root`] is such a root with rational coefficients, as verdicts print
//! it (`"root:smaller:A,B,C"`, each coefficient a reduced `p/q`) and as
//! `check`'s `expect.t` and `judge` read it back.

use crate::arith::{Fraction, Int, MAX_LIMBS, Real, round_search, split};
use num_bigint::{BigInt, BigUint, Sign};
use num_integer::Integer;
use std::cmp::Ordering;
use std::fmt;
use std::ops::{Add, Mul, Neg, Sub};

/// The integers an exact root comparison computes in: the fixed-width
/// [`Int`]s (`i128`, `Wide<L>`), and [`BigInt`] past the widest of them
/// (f64 inputs spanning the whole exponent range need some 8,000 bits).
pub trait Ring:
    Clone + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// `±m · 2^shift`; the caller guarantees it fits.
    fn make(m: u64, negative: bool, shift: u32) -> Self;
    /// `-1`, `0` or `1`.
    fn sgn(&self) -> i8;
    /// The value as a [`BigInt`].
    fn to_big(&self) -> BigInt;
    /// An approximation `f · 2^e` of the value, `|f|` in `[1, 2)` (or
    /// `f = 0`), within a relative `2^-52` (as [`Int::approx`]).
    fn approx(&self) -> (f64, i32);
}

impl<N: Int> Ring for N {
    #[inline]
    fn make(m: u64, negative: bool, shift: u32) -> Self {
        N::from_parts(m, negative, shift)
    }
    #[inline]
    fn sgn(&self) -> i8 {
        self.signum()
    }
    fn to_big(&self) -> BigInt {
        let mut limbs = [0u64; MAX_LIMBS];
        let n = self.magnitude(&mut limbs);
        let digits: Vec<u32> = limbs[..n]
            .iter()
            .flat_map(|&l| [l as u32, (l >> 32) as u32])
            .collect();
        let sign = match self.signum() {
            -1 => Sign::Minus,
            0 => Sign::NoSign,
            _ => Sign::Plus,
        };
        BigInt::from_biguint(sign, BigUint::new(digits))
    }
    #[inline]
    fn approx(&self) -> (f64, i32) {
        Int::approx(self)
    }
}

impl Ring for BigInt {
    fn make(m: u64, negative: bool, shift: u32) -> Self {
        let x = BigInt::from(m) << shift as usize;
        if negative { -x } else { x }
    }
    fn sgn(&self) -> i8 {
        match self.sign() {
            Sign::Minus => -1,
            Sign::NoSign => 0,
            Sign::Plus => 1,
        }
    }
    fn to_big(&self) -> BigInt {
        self.clone()
    }
    fn approx(&self) -> (f64, i32) {
        let (m, e) = crate::arith::wide::approx(&self.magnitude().to_u64_digits());
        (if self.sign() == Sign::Minus { -m } else { m }, e)
    }
}

/// Runs `$body` with `$T` the narrowest [`Ring`] of at least `$bits` bits:
/// a fixed-width integer up to 2048 bits, else [`BigInt`] (never a panic).
#[macro_export]
#[doc(hidden)]
macro_rules! with_ring {
    ($bits:expr, |$T:ident| $body:expr) => {
        $crate::arith::scaled::with_width!($bits, |$T| $body, else {
            type $T = num_bigint::BigInt;
            $body
        })
    };
}
pub use with_ring;

/// The dyadic `±m · 2^e` (`m = 0`: zero).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dyadic {
    /// The magnitude's odd (or any) integer part.
    pub m: u64,
    /// The exponent.
    pub e: i32,
    /// Whether negative.
    pub negative: bool,
}

impl Dyadic {
    /// The exact value of a finite float.
    pub(crate) fn of(x: f64) -> Dyadic {
        match split(x) {
            None => Dyadic {
                m: 0,
                e: 0,
                negative: false,
            },
            Some((m, e, negative)) => Dyadic { m, e, negative },
        }
    }
}

/// The width [`cmp_root`] needs for coefficients below `2^cb` in
/// magnitude and a point `m · 2^e` with `m < 2^55`: with `X = m 2^e`
/// (`e ≥ 0`) the terms `A X², B X, C` are below `2^(cb+110+2e)`,
/// `2^(cb+55+e)`, `2^cb`; with `e = −j < 0` the comparison is made on
/// `2^(2j) q(x) = A m² + B m 2^j + C 2^(2j)`, whose terms are below
/// `2^(cb+110)`, `2^(cb+55+j)`, `2^(cb+2j)`. Either sum is below
/// `2^(cb+112+2|e|)`, so `cb + 113 + 2|e|` signed bits hold it (and the
/// smaller `q'`).
pub(crate) fn cmp_bits(cb: u32, e: i32) -> u32 {
    cb + 113 + 2 * e.unsigned_abs()
}

/// Compares the smaller (`larger = false`) or larger root of
/// `a t² + b t + c` (`a > 0`, `b² − 4ac ≥ 0`) with the dyadic `x`, exactly:
/// by the signs of `q(x)` and `q'(x)` (see the module doc), in a ring at
/// least [`cmp_bits`] wide.
pub(crate) fn cmp_root<T: Ring>(a: &T, b: &T, c: &T, larger: bool, x: Dyadic) -> Ordering {
    let (q, lin) = if x.m == 0 {
        (c.sgn(), b.sgn())
    } else if x.e >= 0 {
        let xx = T::make(x.m, x.negative, x.e as u32);
        let ax = a.clone() * xx.clone();
        let q = (ax.clone() + b.clone()) * xx + c.clone();
        (q.sgn(), (ax.clone() + ax + b.clone()).sgn())
    } else {
        let j = x.e.unsigned_abs();
        let m = T::make(x.m, x.negative, 0);
        let p = T::make(1, false, j);
        let am = a.clone() * m.clone();
        let bp = b.clone() * p.clone();
        // 2^(2j) q(x) = (a m + b 2^j) m + c 2^(2j); 2^j q'(x) = 2 a m + b 2^j.
        let q = (am.clone() + bp.clone()) * m + c.clone() * p.clone() * p;
        (q.sgn(), (am.clone() + am + bp).sgn())
    };
    match q.cmp(&0) {
        // Strictly between the roots.
        Ordering::Less => {
            if larger {
                Ordering::Greater
            } else {
                Ordering::Less
            }
        }
        // Outside [t−, t+]: below both roots left of the vertex, above
        // both right of it (q' = 0 only at the vertex, where q ≤ 0).
        Ordering::Greater => {
            if lin < 0 {
                Ordering::Greater
            } else {
                Ordering::Less
            }
        }
        // x is a root: the smaller one left of (or at) the vertex.
        Ordering::Equal => match (larger, lin.cmp(&0)) {
            (false, Ordering::Greater) => Ordering::Less,
            (true, Ordering::Less) => Ordering::Greater,
            _ => Ordering::Equal,
        },
    }
}

/// An f64 estimate of a root from f64 approximations of the coefficients
/// (by the cancellation-free `q = −(b + sign(b) √Δ) / 2`, roots `q / a`
/// and `c / q`), or `1` where that leaves the f64 range: it only chooses
/// where [`round_search`] starts.
pub(crate) fn estimate(a: f64, b: f64, c: f64, larger: bool) -> f64 {
    estimate_with(a, b, c, b * b - 4.0 * a * c, larger)
}

/// [`estimate`] from exact integer coefficients and their exact
/// discriminant `b² − 4ac`, each given as [`Ring::approx`] gives it: every
/// one rounded once, so the root is found to a few units of f64 however
/// the coefficients' own f64 arithmetic would cancel (a huge sphere's
/// `|R − c|² − r²`). Scaled by one common power of two first, which moves
/// no root.
pub(crate) fn estimate_exact(
    a: (f64, i32),
    b: (f64, i32),
    c: (f64, i32),
    disc: (f64, i32),
    larger: bool,
) -> f64 {
    use crate::arith::wide::pow2;
    let top = [a, b, c]
        .iter()
        .filter(|x| x.0 != 0.0)
        .map(|x| x.1)
        .max()
        .unwrap_or(0);
    // At most 2^±2046 apart in all: two steps keep each factor finite.
    let at = |(f, e): (f64, i32), k: i32| {
        let d = e - k * top;
        f * pow2(d / 2) * pow2(d - d / 2)
    };
    estimate_with(at(a, 1), at(b, 1), at(c, 1), at(disc, 2), larger)
}

/// The root of `a t² + b t + c` given the discriminant `disc` (see
/// [`estimate`]).
fn estimate_with(a: f64, b: f64, c: f64, disc: f64, larger: bool) -> f64 {
    let disc = disc.max(0.0);
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let (r1, r2) = (q / a, c / q);
    let (lo, hi) = if r1 <= r2 { (r1, r2) } else { (r2, r1) };
    let t = if larger { hi } else { lo };
    if t.is_finite() { t } else { 1.0 }
}

/// The float of precision `F` nearest to a root (ties to even), given its
/// exact comparison with dyadics and an estimate.
pub(crate) fn round_root<F: Real>(cmp: impl Fn(Dyadic) -> Ordering, estimate: f64) -> F {
    let zero = cmp(Dyadic::of(0.0));
    if zero == Ordering::Equal {
        return F::ZERO;
    }
    let negative = zero == Ordering::Less;
    round_search::<F>(negative, estimate, |m, e| {
        let o = cmp(Dyadic { m, e, negative });
        if negative { o.reverse() } else { o }
    })
}

/// A root of `a t² + b t + c` with rational coefficients (`a > 0`,
/// `b² − 4ac ≥ 0`): the smaller or the larger.
///
/// ```
/// use rayproof::arith::root::Root;
/// // t² − 2 = 0: the larger root is √2.
/// let r = Root::parse("root:larger:1/1,0/1,-2/1").unwrap();
/// assert_eq!(r.round::<f64>(), 2f64.sqrt());
/// assert_eq!(r.cmp_float(1.4142135), std::cmp::Ordering::Greater);
/// assert_eq!(r.to_string(), "root:larger:1/1,0/1,-2/1");
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Root {
    /// `A`, positive.
    pub a: Fraction,
    /// `B`.
    pub b: Fraction,
    /// `C`.
    pub c: Fraction,
    /// The larger root (else the smaller).
    pub larger: bool,
}

impl Root {
    /// The root, when `a > 0` and the discriminant is not negative.
    pub fn new(a: Fraction, b: Fraction, c: Fraction, larger: bool) -> Option<Root> {
        let r = Root { a, b, c, larger };
        let (a, b, c) = r.ints();
        (a.sign() == Sign::Plus && &b * &b - BigInt::from(4) * &a * &c >= BigInt::ZERO).then_some(r)
    }

    /// Reads `"root:smaller:A,B,C"` or `"root:larger:A,B,C"` (each a
    /// fraction `p/q` or an integer).
    pub fn parse(s: &str) -> Option<Root> {
        let rest = s.strip_prefix("root:")?;
        let (which, coeffs) = rest.split_once(':')?;
        let larger = match which {
            "smaller" => false,
            "larger" => true,
            _ => return None,
        };
        let mut it = coeffs.split(',').map(Fraction::parse);
        let (a, b, c) = (it.next()??, it.next()??, it.next()??);
        if it.next().is_some() {
            return None;
        }
        Root::new(a, b, c, larger)
    }

    /// The coefficients times the least common multiple of their
    /// denominators: integers with the same roots.
    pub(crate) fn ints(&self) -> (BigInt, BigInt, BigInt) {
        let l = self.a.denom().lcm(self.b.denom()).lcm(self.c.denom());
        let int = |f: &Fraction| f.numer() * BigInt::from(&l / f.denom());
        (int(&self.a), int(&self.b), int(&self.c))
    }

    /// Compares the root with the finite float `x`, exactly.
    pub fn cmp_float(&self, x: f64) -> Ordering {
        let (a, b, c) = self.ints();
        cmp_root(&a, &b, &c, self.larger, Dyadic::of(x))
    }

    /// An f64 approximation.
    pub(crate) fn approx(&self) -> f64 {
        estimate(
            self.a.approx(),
            self.b.approx(),
            self.c.approx(),
            self.larger,
        )
    }

    /// The nearest float of precision `F`, ties to even.
    pub fn round<F: Real>(&self) -> F {
        let (a, b, c) = self.ints();
        round_root::<F>(|x| cmp_root(&a, &b, &c, self.larger, x), self.approx())
    }
}

impl fmt::Display for Root {
    /// `root:smaller:A,B,C` (or `larger`), each coefficient `p/q`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let which = if self.larger { "larger" } else { "smaller" };
        write!(f, "root:{which}:{},{},{}", self.a, self.b, self.c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root(a: i64, b: i64, c: i64, larger: bool) -> Root {
        Root::new(
            Fraction::from_int(a),
            Fraction::from_int(b),
            Fraction::from_int(c),
            larger,
        )
        .unwrap()
    }

    #[test]
    fn a_root_compares_with_floats_as_its_f64_value_and_exactly_at_rational_roots() {
        // (t − 1)(t − 3): roots 1 and 3, rational.
        let lo = root(1, -4, 3, false);
        let hi = root(1, -4, 3, true);
        for (x, l, h) in [
            (0.0, Ordering::Greater, Ordering::Greater),
            (1.0, Ordering::Equal, Ordering::Greater),
            (2.0, Ordering::Less, Ordering::Greater),
            (3.0, Ordering::Less, Ordering::Equal),
            (5.0, Ordering::Less, Ordering::Less),
            (-1e300, Ordering::Greater, Ordering::Greater),
            (1e-300, Ordering::Greater, Ordering::Greater),
        ] {
            assert_eq!(lo.cmp_float(x), l, "smaller vs {x}");
            assert_eq!(hi.cmp_float(x), h, "larger vs {x}");
        }
        // A double root (tangent): both roots are the vertex.
        let t = root(4, -4, 1, false);
        assert_eq!(t.cmp_float(0.5), Ordering::Equal);
        assert_eq!(root(4, -4, 1, true).cmp_float(0.5), Ordering::Equal);
        assert_eq!(t.cmp_float(0.5f64.next_up()), Ordering::Less);
    }

    #[test]
    fn irrational_roots_round_as_the_correctly_rounded_square_root_does() {
        // t² − n = 0: the larger root is √n, which f64 sqrt rounds correctly.
        for n in [2i64, 3, 5, 7, 10, 99, 12345, 1 << 40] {
            let r = root(1, 0, -n, true);
            assert_eq!(r.round::<f64>(), (n as f64).sqrt(), "sqrt({n})");
            assert_eq!(root(1, 0, -n, false).round::<f64>(), -(n as f64).sqrt());
            // f32 of an irrational: never a tie, so rounding via f64 is safe
            // unless the f64 lands on an f32 midpoint (it does not here).
            assert_eq!(r.round::<f32>(), (n as f64).sqrt() as f32, "sqrt({n})");
        }
        // Cancellation: the smaller root of t² − 2·10^4 t + 1, ≈ 5e-5.
        let r = root(1, -20_000, 1, false);
        let reference = 1.0 / (10_000.0f64 + 99_999_999.0f64.sqrt());
        assert_eq!(r.round::<f32>(), reference as f32);
    }

    #[test]
    fn a_root_at_a_rounding_midpoint_rounds_to_even() {
        // t = 1 + 2^-24, the midpoint of 1 and 1 + 2^-23: (2^24 t − (2^24 + 1)) · t.
        let m = 1i64 << 24;
        let r = root(m, -(m + 1), 0, true);
        assert_eq!(r.cmp_float(1.0 + 2f64.powi(-24)), Ordering::Equal);
        assert_eq!(r.round::<f32>(), 1.0);
        let r = root(m, -(m + 3), 0, true);
        assert_eq!(r.round::<f32>(), 1.0 + 2.0 * f32::EPSILON);
    }

    #[test]
    fn root_strings_round_trip_and_invalid_ones_are_refused() {
        let r = root(2, -3, -5, false);
        assert_eq!(r.to_string(), "root:smaller:2/1,-3/1,-5/1");
        assert_eq!(Root::parse(&r.to_string()), Some(r));
        assert_eq!(Root::parse("root:smaller:0/1,1/1,1/1"), None, "a = 0");
        assert_eq!(Root::parse("root:larger:1/1,0/1,1/1"), None, "no real root");
        assert_eq!(Root::parse("root:middle:1/1,0/1,-1/1"), None);
        assert_eq!(Root::parse("root:larger:1/1,0/1"), None);
        assert_eq!(Root::parse("1/2"), None);
    }

    #[test]
    fn every_ring_width_decides_alike() {
        // The same comparison in i128, Wide<4> and BigInt.
        let (a, b, c) = (3i128, -7, 2); // roots 1/3 and 2
        for x in [0.25, 1.0 / 3.0, 0.5, 2.0, 7.0, -1.0] {
            let d = Dyadic::of(x);
            for larger in [false, true] {
                let small = cmp_root(&a, &b, &c, larger, d);
                let big = cmp_root(
                    &BigInt::from(a),
                    &BigInt::from(b),
                    &BigInt::from(c),
                    larger,
                    d,
                );
                let w = |v: i128| crate::arith::Wide::<4>::make(v.unsigned_abs() as u64, v < 0, 0);
                let wide = cmp_root(&w(a), &w(b), &w(c), larger, d);
                assert_eq!(small, big, "{x}");
                assert_eq!(small, wide, "{x}");
            }
        }
    }
}

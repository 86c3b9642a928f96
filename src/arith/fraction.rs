//! Exact rational values as verdicts print them: reduced fractions `p/q`.
//!
//! A [`Fraction`] is what an exact verdict's `t` is. The fast exact stage
//! builds one from its integer numerator and denominator only when a
//! verdict asks for it (a command that prints `p/q`); the rug reference
//! oracle converts its `rug::Rational`s to this type so that the two can
//! be compared. Pure Rust (`num-bigint`), so it exists in builds without
//! GMP.

use super::real::Real;
use super::round::Ratio;
use super::scaled::split;
use super::wide::{Int, MAX_LIMBS};
use num_bigint::{BigInt, BigUint, Sign};
use num_integer::Integer;
use std::cmp::Ordering;
use std::fmt;

/// A rational number in lowest terms, with a positive denominator.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Fraction {
    num: BigInt,
    den: BigUint,
}

/// The greatest common divisor (Stein's binary algorithm); `gcd(0, d) = d`.
fn gcd_u128(mut a: u128, mut b: u128) -> u128 {
    if a == 0 {
        return b;
    }
    if b == 0 {
        return a;
    }
    let shift = (a | b).trailing_zeros();
    a >>= a.trailing_zeros();
    loop {
        b >>= b.trailing_zeros();
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        b -= a;
        if b == 0 {
            return a << shift;
        }
    }
}

impl Fraction {
    /// `num / den` reduced; `None` when `den` is zero.
    pub fn new(num: BigInt, den: BigInt) -> Option<Fraction> {
        if den.sign() == Sign::NoSign {
            return None;
        }
        let negative = (num.sign() == Sign::Minus) != (den.sign() == Sign::Minus);
        let (n, d) = (num.magnitude().clone(), den.magnitude().clone());
        let g = n.gcd(&d);
        let (n, d) = if g > BigUint::from(1u32) {
            (n / &g, d / &g)
        } else {
            (n, d)
        };
        let sign = if n == BigUint::ZERO {
            Sign::NoSign
        } else if negative {
            Sign::Minus
        } else {
            Sign::Plus
        };
        Some(Fraction {
            num: BigInt::from_biguint(sign, n),
            den: d,
        })
    }

    /// The integer `n`.
    pub fn from_int(n: i64) -> Fraction {
        Fraction {
            num: BigInt::from(n),
            den: BigUint::from(1u32),
        }
    }

    /// The exact value of a finite float.
    ///
    /// ```
    /// use rayproof::arith::Fraction;
    /// assert_eq!(Fraction::from_float(0.1f32 as f64).to_string(), "13421773/134217728");
    /// assert_eq!(Fraction::from_float(-3.0).to_string(), "-3/1");
    /// ```
    pub fn from_float(x: f64) -> Fraction {
        let Some((m, e, negative)) = split(x) else {
            return Fraction::from_int(0);
        };
        let m = BigInt::from(m);
        let m = if negative { -m } else { m };
        if e >= 0 {
            Fraction {
                num: m << e as usize,
                den: BigUint::from(1u32),
            }
        } else {
            Fraction {
                num: m,
                den: BigUint::from(1u32) << (-e) as usize,
            }
        }
    }

    /// `num / den` for exact-stage integers (`den ≠ 0`).
    pub(crate) fn from_ints<N: Int>(num: N, den: N) -> Fraction {
        // Most exact parameters fit 128 bits: reduce them there (Stein's
        // binary gcd), not in BigUint.
        let small = |x: N| -> Option<u128> {
            if N::LIMBS > MAX_LIMBS {
                return None;
            }
            let mut limbs = [0u64; MAX_LIMBS];
            match x.magnitude(&mut limbs) {
                0 => Some(0),
                1 => Some(u128::from(limbs[0])),
                2 => Some(u128::from(limbs[0]) | (u128::from(limbs[1]) << 64)),
                _ => None,
            }
        };
        if let (Some(n), Some(d)) = (small(num), small(den))
            && d != 0
        {
            let g = gcd_u128(n, d);
            let negative = (num.signum() < 0) != (den.signum() < 0);
            let n = BigInt::from(n / g);
            return Fraction {
                num: if negative { -n } else { n },
                den: BigUint::from(d / g),
            };
        }
        let big = |x: N| {
            let mut limbs = vec![0u64; N::LIMBS];
            let n = x.magnitude(&mut limbs);
            let sign = match x.signum() {
                -1 => Sign::Minus,
                0 => Sign::NoSign,
                _ => Sign::Plus,
            };
            BigInt::from_biguint(sign, BigUint::from_slice(&to_u32(&limbs[..n])))
        };
        Fraction::new(big(num), big(den)).expect("the exact stage never divides by zero")
    }

    /// Reads `"p/q"` or `"p"` (decimal integers, optional sign on `p`).
    pub fn parse(s: &str) -> Option<Fraction> {
        let (p, q) = s.split_once('/').unwrap_or((s, "1"));
        let p: BigInt = p.trim().parse().ok()?;
        let q: BigInt = q.trim().parse().ok()?;
        Fraction::new(p, q)
    }

    /// The numerator.
    pub(crate) fn numer(&self) -> &BigInt {
        &self.num
    }

    /// The (positive) denominator.
    pub(crate) fn denom(&self) -> &BigUint {
        &self.den
    }

    /// The sign: `-1`, `0` or `1`.
    pub(crate) fn signum(&self) -> i8 {
        match self.num.sign() {
            Sign::Minus => -1,
            Sign::NoSign => 0,
            Sign::Plus => 1,
        }
    }

    fn with_ratio<T>(&self, f: impl FnOnce(Ratio) -> T) -> T {
        let num = to_u64(&self.num.magnitude().to_u32_digits());
        let den = to_u64(&self.den.to_u32_digits());
        f(Ratio {
            negative: self.num.sign() == Sign::Minus,
            num: &num,
            den: &den,
        })
    }

    /// The nearest float of precision `F`, ties to even (±∞ on overflow).
    ///
    /// ```
    /// use rayproof::arith::Fraction;
    /// let third = Fraction::parse("1/3").unwrap();
    /// assert_eq!(third.round::<f32>(), 1.0f32 / 3.0);
    /// assert_eq!(third.round::<f64>(), 1.0f64 / 3.0);
    /// ```
    pub fn round<F: Real>(&self) -> F {
        self.with_ratio(|r| r.round::<F>())
    }

    /// Compares with a finite float, exactly.
    pub(crate) fn cmp_float(&self, x: f64) -> Ordering {
        self.with_ratio(|r| r.cmp_float(x))
    }

    /// An f64 approximation.
    pub(crate) fn approx(&self) -> f64 {
        self.with_ratio(|r| r.approx())
    }

    /// `self + t · d`, exactly (a point `R + tD` on a ray, one coordinate).
    ///
    /// ```
    /// use rayproof::arith::Fraction;
    /// let half = Fraction::parse("1/2").unwrap();
    /// let p = Fraction::from_int(1).plus_times(&half, &Fraction::from_int(3));
    /// assert_eq!(p.to_string(), "5/2");
    /// ```
    pub fn plus_times(&self, t: &Fraction, d: &Fraction) -> Fraction {
        // a/b + (p/q)(c/e) = (a·q·e + p·c·b) / (b·q·e)
        let (b, q, e) = (
            BigInt::from(self.den.clone()),
            BigInt::from(t.den.clone()),
            BigInt::from(d.den.clone()),
        );
        let num = &self.num * &q * &e + &t.num * &d.num * &b;
        Fraction::new(num, b * q * e).expect("denominators are positive")
    }

    /// The nearest float of precision `F` to `self · √s` (`s ≥ 0`), ties
    /// to even: a distance `t·|D|` correctly rounded, with `s = D · D`.
    ///
    /// `(self · √s)² = num² · s / den²` is a fraction `N / M`; its root is
    /// taken as the integer `r = ⌊√(N · 4^k / M)⌋` with `k` chosen so that
    /// `r` has at least three bits more than `F`'s significand. Then the
    /// root lies in `[r, r + 1) / 2^k`, an interval no rounding boundary of
    /// `F` (a float or a midpoint between two, all multiples of `2^-k`)
    /// falls strictly inside: rounding `r / 2^k` where the root is exact,
    /// and `(r + ½) / 2^k` where it is not, gives the root's rounding.
    ///
    /// ```
    /// use rayproof::arith::Fraction;
    /// let two = Fraction::from_int(2);
    /// assert_eq!(Fraction::from_int(1).round_times_sqrt::<f64>(&two), 2f64.sqrt());
    /// assert_eq!(Fraction::from_int(3).round_times_sqrt::<f32>(&Fraction::from_int(4)), 6.0);
    /// ```
    pub fn round_times_sqrt<F: Real>(&self, s: &Fraction) -> F {
        assert!(s.signum() >= 0, "the square root of a negative number");
        let negative = self.signum() < 0;
        let big = |u: &BigUint| BigInt::from(u.clone());
        // N / M = num² · s.num / (den² · s.den)
        let n = big(self.num.magnitude()).pow(2) * &s.num;
        let m = big(&self.den).pow(2) * big(&s.den);
        if n.sign() == Sign::NoSign {
            return F::from_f64(0.0);
        }
        let (n, m) = (n.magnitude().clone(), m.magnitude().clone());
        // log2(root) is about (bits(n) - bits(m)) / 2; f64 has 53 bits.
        let want = 53 + 3 + 2;
        let k = want - (n.bits() as i64 - m.bits() as i64).div_euclid(2);
        let (scaled_n, scaled_m) = if k >= 0 {
            (n << (2 * k) as usize, m)
        } else {
            (n, m << (-2 * k) as usize)
        };
        let (x, rem) = scaled_n.div_rem(&scaled_m);
        let r = x.sqrt();
        let exact = rem == BigUint::ZERO && &r * &r == x;
        let (num, shift) = if exact {
            (BigInt::from(r), k)
        } else {
            ((BigInt::from(r) << 1usize) + 1, k + 1)
        };
        let num = if negative { -num } else { num };
        let root = if shift >= 0 {
            Fraction::new(num, BigInt::from(1) << shift as usize)
        } else {
            Fraction::new(num << (-shift) as usize, BigInt::from(1))
        };
        root.expect("a power of two is not zero").round::<F>()
    }
}

impl PartialOrd for Fraction {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Fraction {
    fn cmp(&self, other: &Self) -> Ordering {
        let a = &self.num * BigInt::from(other.den.clone());
        let b = &other.num * BigInt::from(self.den.clone());
        a.cmp(&b)
    }
}

impl fmt::Display for Fraction {
    /// `p/q`, the denominator always written.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.num, self.den)
    }
}

fn to_u32(limbs: &[u64]) -> Vec<u32> {
    limbs
        .iter()
        .flat_map(|&l| [l as u32, (l >> 32) as u32])
        .collect()
}

fn to_u64(digits: &[u32]) -> Vec<u64> {
    let v: Vec<u64> = digits
        .chunks(2)
        .map(|c| u64::from(c[0]) | c.get(1).map_or(0, |&h| u64::from(h) << 32))
        .collect();
    if v.is_empty() { vec![0] } else { v }
}

#[cfg(feature = "rug")]
mod rug_conv {
    use super::Fraction;
    use num_bigint::{BigInt, BigUint, Sign};

    impl Fraction {
        /// The value of a rug rational (the reference oracle's results),
        /// converted limb by limb (a rug rational is already reduced).
        pub fn from_rug(r: &rug::Rational) -> Fraction {
            use rug::integer::Order;
            let big = |x: &rug::Integer| {
                let mut digits = vec![0u32; x.significant_digits::<u32>()];
                x.write_digits(&mut digits, Order::Lsf);
                BigUint::from_slice(&digits)
            };
            let sign = match r.numer().cmp0() {
                std::cmp::Ordering::Less => Sign::Minus,
                std::cmp::Ordering::Equal => Sign::NoSign,
                std::cmp::Ordering::Greater => Sign::Plus,
            };
            Fraction {
                num: BigInt::from_biguint(sign, big(r.numer())),
                den: big(r.denom()),
            }
        }

        /// The value as a rug rational.
        pub fn to_rug(&self) -> rug::Rational {
            let p = rug::Integer::from_str_radix(&self.numer().to_string(), 10).expect("int");
            let q = rug::Integer::from_str_radix(&self.denom().to_string(), 10).expect("int");
            rug::Rational::from((p, q))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_distance_is_the_correctly_rounded_root_as_ieee_sqrt_gives_it() {
        // IEEE sqrt is correctly rounded: for a float x, √x rounded must
        // be x.sqrt(), in both precisions, subnormals and huge values too.
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let one = Fraction::from_int(1);
        for _ in 0..20_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let d = f64::from_bits(x & 0x7fff_ffff_ffff_ffff);
            if d.is_finite() {
                let s = Fraction::from_float(d);
                assert_eq!(one.round_times_sqrt::<f64>(&s), d.sqrt(), "√{d:e}");
            }
            let f = f32::from_bits((x >> 32) as u32 & 0x7fff_ffff);
            if f.is_finite() {
                let s = Fraction::from_float(f64::from(f));
                assert_eq!(one.round_times_sqrt::<f32>(&s), f.sqrt(), "√{f:e}");
            }
        }
        // A negative factor gives a negative distance; zero is zero.
        let minus_half = Fraction::parse("-1/2").unwrap();
        assert_eq!(
            minus_half.round_times_sqrt::<f64>(&Fraction::from_int(16)),
            -2.0
        );
        assert_eq!(Fraction::from_int(0).round_times_sqrt::<f32>(&one), 0.0);
        assert_eq!(one.round_times_sqrt::<f32>(&Fraction::from_int(0)), 0.0);
    }

    #[test]
    fn fractions_reduce_and_keep_the_sign_on_the_numerator() {
        let f = Fraction::new(BigInt::from(6), BigInt::from(-4)).unwrap();
        assert_eq!(f.to_string(), "-3/2");
        assert_eq!(Fraction::parse("-3/2"), Some(f.clone()));
        assert_eq!(Fraction::parse("0/5").unwrap().to_string(), "0/1");
        assert_eq!(Fraction::parse("1/0"), None);
        assert!(Fraction::parse("-3/2").unwrap() < Fraction::from_int(-1));
        assert_eq!(f.round::<f32>(), -1.5);
        assert_eq!(f.cmp_float(-1.5), Ordering::Equal);
    }

    #[test]
    fn the_128_bit_reduction_equals_the_bigint_one() {
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            x
        };
        for i in 0..20_000 {
            // Shared powers of two and odd factors, both signs, zero.
            let shift = (next() % 60) as u32;
            let common = i128::from(next() % 1000 + 1) << (i % 3);
            let a = ((i128::from(next() as i64) >> (next() % 40)) * common) << (shift % 20);
            let b = (i128::from((next() >> 1) as i64 + 1) >> (next() % 40)).max(1) * common;
            let b = if next() % 2 == 0 { -b } else { b };
            let fast = Fraction::from_ints::<i128>(a, b);
            let slow = Fraction::new(BigInt::from(a), BigInt::from(b)).unwrap();
            assert_eq!(fast, slow, "{a}/{b}");
        }
        assert_eq!(Fraction::from_ints::<i128>(0, -7).to_string(), "0/1");
        assert_eq!(
            Fraction::from_ints::<i128>(i128::MIN, 2).to_string(),
            format!("{}/1", i128::MIN / 2)
        );
    }

    #[test]
    fn exact_stage_integers_become_the_reduced_fraction() {
        assert_eq!(Fraction::from_ints::<i128>(-10, 4).to_string(), "-5/2");
        let big = crate::arith::Wide::<4>::from_parts(1, false, 130);
        let two = crate::arith::Wide::<4>::from_parts(1, false, 1);
        let f = Fraction::from_ints(big, two);
        assert_eq!(f, Fraction::from_float(2f64.powi(129)));
    }

    #[cfg(feature = "rug")]
    #[test]
    fn rug_rationals_convert_both_ways() {
        let r = rug::Rational::from((-22, 7));
        let f = Fraction::from_rug(&r);
        assert_eq!(f.to_string(), "-22/7");
        assert_eq!(f.to_rug(), r);
    }
}

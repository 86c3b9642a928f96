//! Fixed-width two's-complement integers: the exact stage's number types.
//!
//! [`Int`] is what an exact formula is written over; it is implemented by
//! the machine's `i128` and by [`Wide<L>`], `L` 64-bit limbs. A formula is
//! instantiated at the narrowest width its bit bound allows (see
//! `with_width!` in `arith::scaled`): addition, subtraction and multiplication
//! never overflow there, so two's-complement arithmetic modulo `2^(64L)`
//! is exact integer arithmetic. (In debug builds `i128` panics on overflow,
//! so the tests would catch a wrong bound.)
//!
//! The widths go up to `Wide<168>` (10752 bits), the widest quantity any
//! test forms from f64 inputs spread over the whole f64 range (the bounds
//! are in `arith::scaled`). Beyond 32 limbs a product multiplies only the
//! significant limbs of the operands' magnitudes ([`Wide`]'s `Mul`), since
//! such wide types hold values far below their capacity for most of a
//! computation.

use std::cmp::Ordering;
use std::fmt::Debug;
use std::ops::{Add, Mul, Neg, Sub};

/// The most limbs of a magnitude the ratio code keeps on the stack: every
/// type up to `Wide<32>` (f32 inputs, and f64 inputs within about 2^±500
/// of each other). Wider magnitudes (f64 inputs spread further) are held
/// on the heap, only on that path.
pub const MAX_LIMBS: usize = 48;

/// An exact integer type of fixed width.
pub trait Int:
    Copy
    + PartialEq
    + Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Neg<Output = Self>
{
    /// Zero.
    const ZERO: Self;
    /// Capacity in bits: every value `x` satisfies `|x| < 2^(BITS − 1)`.
    const BITS: u32;
    /// 64-bit limbs of a magnitude: the length [`Int::magnitude`] needs.
    const LIMBS: usize;
    /// `±m · 2^shift`; the caller guarantees it fits.
    fn from_parts(m: u64, negative: bool, shift: u32) -> Self;
    /// `-1`, `0` or `1`.
    fn signum(&self) -> i8;
    /// Writes `|self|` as little-endian limbs into `out` (at least
    /// [`Int::LIMBS`] long); returns how many are significant (0 for zero).
    fn magnitude(&self, out: &mut [u64]) -> usize;
    /// An approximation `f · 2^e` of the value, `|f|` in `[1, 2)` (or
    /// `f = 0`), within a relative `2^-52`.
    fn approx(&self) -> (f64, i32);
    /// Whether zero.
    fn is_zero(&self) -> bool {
        self.signum() == 0
    }
}

impl Int for i128 {
    const ZERO: Self = 0;
    const BITS: u32 = 128;
    const LIMBS: usize = 2;
    #[inline]
    fn from_parts(m: u64, negative: bool, shift: u32) -> Self {
        debug_assert!(shift + (64 - m.leading_zeros()) <= 127, "i128 overflow");
        let x = i128::from(m) << shift;
        if negative { -x } else { x }
    }
    #[inline]
    fn signum(&self) -> i8 {
        i128::signum(*self) as i8
    }
    #[inline]
    fn magnitude(&self, out: &mut [u64]) -> usize {
        let m = self.unsigned_abs();
        out[0] = m as u64;
        out[1] = (m >> 64) as u64;
        significant(&out[..2])
    }
    #[inline]
    fn approx(&self) -> (f64, i32) {
        // |x| < 2^127: the conversion is correctly rounded and finite.
        let x = *self as f64;
        if x == 0.0 {
            (0.0, 0)
        } else {
            let (m, e) = frexp(x.abs());
            (if x < 0.0 { -m } else { m }, e)
        }
    }
}

/// Number of limbs up to the most significant non-zero one.
#[inline]
pub(crate) fn significant(limbs: &[u64]) -> usize {
    limbs.iter().rposition(|&l| l != 0).map_or(0, |i| i + 1)
}

/// A two's-complement integer of `L` little-endian 64-bit limbs.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct Wide<const L: usize>(pub [u64; L]);

impl<const L: usize> Wide<L> {
    #[inline]
    fn is_negative(&self) -> bool {
        (self.0[L - 1] as i64) < 0
    }

    /// `|self|` as limbs (two's complement negation when negative).
    #[inline]
    fn abs_limbs(&self) -> [u64; L] {
        if self.is_negative() {
            (-*self).0
        } else {
            self.0
        }
    }
}

impl<const L: usize> Add for Wide<L> {
    type Output = Self;
    #[inline]
    fn add(self, rhs: Self) -> Self {
        let mut r = [0u64; L];
        let mut carry = false;
        for (i, out) in r.iter_mut().enumerate() {
            let (s, c1) = self.0[i].overflowing_add(rhs.0[i]);
            let (s, c2) = s.overflowing_add(u64::from(carry));
            *out = s;
            carry = c1 || c2;
        }
        Wide(r)
    }
}

impl<const L: usize> Sub for Wide<L> {
    type Output = Self;
    #[inline]
    fn sub(self, rhs: Self) -> Self {
        let mut r = [0u64; L];
        let mut borrow = false;
        for (i, out) in r.iter_mut().enumerate() {
            let (s, b1) = self.0[i].overflowing_sub(rhs.0[i]);
            let (s, b2) = s.overflowing_sub(u64::from(borrow));
            *out = s;
            borrow = b1 || b2;
        }
        Wide(r)
    }
}

impl<const L: usize> Neg for Wide<L> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Wide([0; L]) - self
    }
}

impl<const L: usize> Wide<L> {
    /// The product modulo `2^(64L)`, every limb pair: two's-complement
    /// multiplication is unsigned multiplication modulo `2^(64L)`, so no
    /// sign handling.
    #[inline]
    fn mul_full(self, rhs: Self) -> Self {
        let (a, b) = (self.0, rhs.0);
        let mut r = [0u64; L];
        for i in 0..L {
            let ai = u128::from(a[i]);
            let mut carry: u128 = 0;
            for j in 0..L - i {
                // ai·bj + r + carry ≤ (2^64−1)² + 2(2^64−1) < 2^128.
                let t = u128::from(r[i + j]) + ai * u128::from(b[j]) + carry;
                r[i + j] = t as u64;
                carry = t >> 64;
            }
        }
        Wide(r)
    }

    /// The same product from the magnitudes' significant limbs only (then
    /// negated when the signs differ): `la · lb` limb products instead of
    /// `L(L+1)/2`. Equal to [`Wide::mul_full`] modulo `2^(64L)`, since
    /// `(−x) · y ≡ −(x · y)`.
    fn mul_significant(self, rhs: Self) -> Self {
        let negative = self.is_negative() != rhs.is_negative();
        let (a, b) = (self.abs_limbs(), rhs.abs_limbs());
        let (la, lb) = (significant(&a), significant(&b));
        let mut r = [0u64; L];
        for i in 0..la {
            let ai = u128::from(a[i]);
            let mut carry: u128 = 0;
            let end = (i + lb).min(L);
            for j in 0..end - i {
                let t = u128::from(r[i + j]) + ai * u128::from(b[j]) + carry;
                r[i + j] = t as u64;
                carry = t >> 64;
            }
            // Row i has written up to limb i + lb − 1; limb i + lb is untouched.
            if end < L {
                r[end] = carry as u64;
            }
        }
        let r = Wide(r);
        if negative { -r } else { r }
    }
}

impl<const L: usize> Mul for Wide<L> {
    type Output = Self;
    /// The product modulo `2^(64L)`. Up to 32 limbs every limb pair is
    /// multiplied (no branches: the f32 range's widths); wider types
    /// multiply the significant limbs of the magnitudes.
    #[inline]
    fn mul(self, rhs: Self) -> Self {
        if L > 32 {
            self.mul_significant(rhs)
        } else {
            self.mul_full(rhs)
        }
    }
}

impl<const L: usize> Int for Wide<L> {
    const ZERO: Self = Wide([0; L]);
    const BITS: u32 = 64 * L as u32;
    const LIMBS: usize = L;
    #[inline]
    fn from_parts(m: u64, negative: bool, shift: u32) -> Self {
        let mut r = [0u64; L];
        let (limb, bit) = ((shift / 64) as usize, shift % 64);
        debug_assert!(limb < L, "Wide overflow");
        r[limb] = m << bit;
        if bit > 0 && limb + 1 < L {
            r[limb + 1] = m >> (64 - bit);
        }
        let r = Wide(r);
        if negative { -r } else { r }
    }
    #[inline]
    fn signum(&self) -> i8 {
        if self.is_negative() {
            -1
        } else if self.0.iter().all(|&l| l == 0) {
            0
        } else {
            1
        }
    }
    #[inline]
    fn magnitude(&self, out: &mut [u64]) -> usize {
        let a = self.abs_limbs();
        out[..L].copy_from_slice(&a);
        significant(&a)
    }
    fn approx(&self) -> (f64, i32) {
        let (m, e) = approx(&self.abs_limbs());
        (if self.is_negative() { -m } else { m }, e)
    }
}

/// Bits of the magnitude `limbs` (0 for zero).
pub(crate) fn bit_length(limbs: &[u64]) -> u32 {
    let n = significant(limbs);
    if n == 0 {
        0
    } else {
        64 * (n as u32 - 1) + (64 - limbs[n - 1].leading_zeros())
    }
}

/// Compares two magnitudes.
pub(crate) fn cmp_magnitude(a: &[u64], b: &[u64]) -> Ordering {
    let (la, lb) = (significant(a), significant(b));
    if la != lb {
        return la.cmp(&lb);
    }
    for i in (0..la).rev() {
        match a[i].cmp(&b[i]) {
            Ordering::Equal => {}
            o => return o,
        }
    }
    Ordering::Equal
}

/// `a · 2^k` into `out` (which must be long enough); returns its length.
pub(crate) fn shl_into(a: &[u64], k: u32, out: &mut [u64]) -> usize {
    let la = significant(a);
    let (limbs, bits) = ((k / 64) as usize, k % 64);
    let n = la + limbs + 1;
    out[..n].fill(0);
    for i in 0..la {
        out[i + limbs] |= a[i] << bits;
        if bits > 0 {
            out[i + limbs + 1] |= a[i] >> (64 - bits);
        }
    }
    significant(&out[..n])
}

/// `a · m` into `out` (length ≥ `len(a) + 1`); returns its length.
pub(crate) fn mul_small_into(a: &[u64], m: u64, out: &mut [u64]) -> usize {
    let la = significant(a);
    let mut carry: u128 = 0;
    for i in 0..la {
        let t = u128::from(a[i]) * u128::from(m) + carry;
        out[i] = t as u64;
        carry = t >> 64;
    }
    out[la] = carry as u64;
    significant(&out[..=la])
}

/// An approximation of the magnitude `limbs` as `(f, e)` with the value
/// within a relative `2^-63` of `f · 2^e`, `f` in `[1, 2)` (or `(0, 0)` for zero).
pub(crate) fn approx(limbs: &[u64]) -> (f64, i32) {
    let bl = bit_length(limbs);
    if bl == 0 {
        return (0.0, 0);
    }
    // The top 64 bits.
    let shift = bl.saturating_sub(64);
    let mut top = [0u64; 2];
    let (l, b) = ((shift / 64) as usize, shift % 64);
    let lo = limbs[l] >> b;
    let hi = if b > 0 && l + 1 < limbs.len() {
        limbs[l + 1] << (64 - b)
    } else {
        0
    };
    top[0] = lo | hi;
    let f = top[0] as f64;
    // f is in [2^63, 2^64] (or smaller when bl < 64): normalise to [1, 2).
    let (m, e) = frexp(f);
    (m, e + shift as i32)
}

/// `x = m · 2^e` with `m` in `[1, 2)`, for finite `x > 0`.
pub(crate) fn frexp(x: f64) -> (f64, i32) {
    let bits = x.to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i32;
    debug_assert!(exp > 0, "frexp of a subnormal or zero");
    let m = f64::from_bits((bits & !(0x7ffu64 << 52)) | (1023u64 << 52));
    (m, exp - 1023)
}

/// `2^e` as an f64, saturating to `0` and `+∞` outside the range.
pub(crate) fn pow2(e: i32) -> f64 {
    if e > 1023 {
        f64::INFINITY
    } else if e >= -1022 {
        f64::from_bits(((e + 1023) as u64) << 52)
    } else if e >= -1074 {
        f64::from_bits(1u64 << (e + 1074))
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn w4(x: i128) -> Wide<4> {
        let neg = x < 0;
        let m = x.unsigned_abs();
        let lo = Wide::<4>::from_parts(m as u64, false, 0);
        let hi = Wide::<4>::from_parts((m >> 64) as u64, false, 64);
        if neg { -(lo + hi) } else { lo + hi }
    }

    fn to_i128(w: Wide<4>) -> i128 {
        (u128::from(w.0[0]) | (u128::from(w.0[1]) << 64)) as i128
    }

    #[test]
    fn wide_arithmetic_matches_i128_where_both_fit() {
        let values = [
            0i128,
            1,
            -1,
            7,
            -123_456_789,
            i64::MAX as i128,
            i64::MIN as i128,
            (1i128 << 90) + 12345,
            -(1i128 << 100),
        ];
        for &a in &values {
            for &b in &values {
                assert_eq!(to_i128(w4(a) + w4(b)), a.wrapping_add(b), "{a} + {b}");
                assert_eq!(to_i128(w4(a) - w4(b)), a.wrapping_sub(b), "{a} - {b}");
                if let Some(p) = a.checked_mul(b) {
                    assert_eq!(to_i128(w4(a) * w4(b)), p, "{a} * {b}");
                }
                assert_eq!(w4(a).signum(), a.signum() as i8);
            }
        }
    }

    #[test]
    fn wide_products_beyond_128_bits_are_exact() {
        // (2^100 + 1)^2 = 2^200 + 2^101 + 1.
        let x = Wide::<4>::from_parts(1, false, 100) + Wide::<4>::from_parts(1, false, 0);
        let sq = x * x;
        let expect = Wide::<4>::from_parts(1, false, 200)
            + Wide::<4>::from_parts(1, false, 101)
            + Wide::<4>::from_parts(1, false, 0);
        assert_eq!(sq, expect);
        assert_eq!((-x) * x, -expect);
        let mut m = [0u64; MAX_LIMBS];
        assert_eq!(sq.magnitude(&mut m), 4);
        assert_eq!(bit_length(&m[..4]), 201);
    }

    /// A Wide<68> of pseudo-random limbs, with `len` significant limbs
    /// (both signs).
    fn random_wide(seed: &mut u64, len: usize) -> Wide<68> {
        let mut next = || {
            *seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            *seed
        };
        let mut r = [0u64; 68];
        for limb in r.iter_mut().take(len) {
            *limb = next();
        }
        let x = Wide(r);
        if next() % 2 == 0 { -x } else { x }
    }

    #[test]
    fn the_significant_limb_product_equals_the_full_one_for_every_sign_and_length() {
        let mut seed = 7u64;
        for la in [0, 1, 2, 33, 34, 67, 68] {
            for lb in [0, 1, 5, 34, 35, 68] {
                let (a, b) = (random_wide(&mut seed, la), random_wide(&mut seed, lb));
                // Modulo 2^(64·68): overflowing products included.
                assert_eq!(a.mul_significant(b), a.mul_full(b), "{la} × {lb}");
                assert_eq!(a * b, a.mul_full(b));
            }
        }
        let min = Wide::<68>::from_parts(1, false, 64 * 68 - 1);
        assert_eq!(min * min, min.mul_full(min));
        assert_eq!(min * -min, min.mul_full(-min));
    }

    #[test]
    fn magnitude_helpers_shift_scale_and_compare() {
        let mut out = [0u64; 8];
        let n = shl_into(&[3], 130, &mut out);
        assert_eq!(n, 3);
        assert_eq!(out[2], 3 << 2);
        let mut p = [0u64; 8];
        let n = mul_small_into(&[u64::MAX, 1], 2, &mut p);
        assert_eq!(&p[..n], &[u64::MAX - 1, 3]);
        assert_eq!(cmp_magnitude(&[0, 1], &[u64::MAX]), Ordering::Greater);
        let (f, e) = approx(&[0, 1]);
        assert_eq!((f, e), (1.0, 64));
        assert_eq!(pow2(-1074), f64::from_bits(1));
        assert_eq!(pow2(3), 8.0);
    }
}

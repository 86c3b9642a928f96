//! Exact arithmetic: f32 to `rug::Rational` without rounding, small vector
//! helpers over rationals, and correct rounding back to f32.
//!
//! Every finite f32 is a dyadic rational `m * 2^e`; [`q`] converts it
//! exactly. All exact tests build on these helpers so there is one place
//! where floats enter the rational world and one place where they leave it
//! (`round_to_f32`).

use glam::{Vec2, Vec3};
use rug::{Integer, Rational};
use std::cmp::Ordering;

/// Routes GMP's allocations (every rug number's limbs) through the Rust
/// global allocator, for a program whose allocator beats the C library's
/// `malloc` (the command line's mimalloc: GMP's malloc, realloc and free
/// were a third of the time of the rug reference). Process-wide, and to be
/// called before any rug number exists (a number allocated by one
/// allocator must not be freed by the other): first thing in `main`,
/// before any thread starts. Calling it again is harmless.
///
/// # Safety
///
/// No rug number (or other GMP allocation) may be alive when it is
/// called, and no other thread may be using GMP.
pub unsafe fn route_gmp_allocations() {
    use std::alloc::{Layout, alloc, dealloc, realloc};
    use std::ffi::c_void;
    // GMP's limbs are 8 bytes; 16 is what malloc promises.
    const ALIGN: usize = 16;
    fn layout(size: usize) -> Layout {
        Layout::from_size_align(size.max(1), ALIGN).expect("a GMP block size")
    }
    extern "C" fn allocate(size: usize) -> *mut c_void {
        let p = unsafe { alloc(layout(size)) };
        if p.is_null() {
            std::alloc::handle_alloc_error(layout(size));
        }
        p.cast()
    }
    extern "C" fn reallocate(p: *mut c_void, old: usize, new: usize) -> *mut c_void {
        let q = unsafe { realloc(p.cast(), layout(old), new.max(1)) };
        if q.is_null() {
            std::alloc::handle_alloc_error(layout(new));
        }
        q.cast()
    }
    extern "C" fn free(p: *mut c_void, size: usize) {
        unsafe { dealloc(p.cast(), layout(size)) }
    }
    unsafe {
        gmp_mpfr_sys::gmp::set_memory_functions(Some(allocate), Some(reallocate), Some(free));
    }
}

/// A point or vector with rational coordinates.
pub type QVec3 = [Rational; 3];
/// A 2D point with rational coordinates.
pub type QVec2 = [Rational; 2];

/// The exact rational value of a finite f32.
///
/// The geometry types of [`crate::geom`] only ever hold finite values, so
/// their coordinates always convert. A non-finite `x` (which no validated
/// value holds) maps to zero rather than panicking.
///
/// ```
/// use rayproof::exact::q;
/// assert_eq!(q(0.1).to_string(), "13421773/134217728");
/// ```
pub fn q(x: f32) -> Rational {
    Rational::from_f32(x).unwrap_or_default()
}

/// The exact rational value of a finite f64 (or f32 widened to f64).
pub(crate) fn q64(x: f64) -> Rational {
    Rational::from_f64(x).unwrap_or_default()
}

/// The exact rational coordinates of a 3-vector of any precision.
pub(crate) fn q3_of<F: crate::arith::Real>(v: F::V3) -> QVec3 {
    [q64(v[0].to_f64()), q64(v[1].to_f64()), q64(v[2].to_f64())]
}

/// The exact interval `tmin` and `tmax` (None for +inf) of any precision.
pub(crate) fn interval_of<F: crate::arith::Real>(
    i: &crate::geom::IntervalOf<F>,
) -> (Rational, Option<Rational>) {
    let tmax = i.tmax();
    (
        q64(i.tmin().to_f64()),
        tmax.is_finite().then(|| q64(tmax.to_f64())),
    )
}

/// [`q`] of each coordinate.
pub fn q3(v: Vec3) -> QVec3 {
    [q(v.x), q(v.y), q(v.z)]
}

/// [`q`] of each coordinate.
pub fn q2(v: Vec2) -> QVec2 {
    [q(v.x), q(v.y)]
}

/// `a - b`.
pub fn sub3(a: &QVec3, b: &QVec3) -> QVec3 {
    [
        Rational::from(&a[0] - &b[0]),
        Rational::from(&a[1] - &b[1]),
        Rational::from(&a[2] - &b[2]),
    ]
}

/// `a × b`.
pub fn cross3(a: &QVec3, b: &QVec3) -> QVec3 {
    [
        Rational::from(&a[1] * &b[2]) - Rational::from(&a[2] * &b[1]),
        Rational::from(&a[2] * &b[0]) - Rational::from(&a[0] * &b[2]),
        Rational::from(&a[0] * &b[1]) - Rational::from(&a[1] * &b[0]),
    ]
}

/// `a · b`.
pub fn dot3(a: &QVec3, b: &QVec3) -> Rational {
    Rational::from(&a[0] * &b[0]) + Rational::from(&a[1] * &b[1]) + Rational::from(&a[2] * &b[2])
}

/// `a + t b`.
pub fn axpy3(a: &QVec3, t: &Rational, b: &QVec3) -> QVec3 {
    [
        Rational::from(t * &b[0]) + &a[0],
        Rational::from(t * &b[1]) + &a[1],
        Rational::from(t * &b[2]) + &a[2],
    ]
}

/// A point or vector with integer coordinates (over a common power-of-two
/// denominator, see `dyadic_integers`).
pub type ZVec3 = [Integer; 3];

/// Finite floats as integers times one power of two: `xᵢ = Xᵢ · 2^e`,
/// exactly (`e` the smallest exponent of an odd significand). Every float
/// is dyadic, so polynomials of the `xᵢ` are computed exactly in integers
/// (no gcd per operation, as rational arithmetic needs), and only a final
/// quotient is a rational.
pub(crate) fn dyadic_integers<const N: usize>(xs: [f64; N]) -> ([Integer; N], i32) {
    let parts = xs.map(crate::arith::split);
    let lo = lowest(&parts);
    (parts.map(|p| integer(p, lo)), lo)
}

/// [`dyadic_integers`] of any number of values.
pub(crate) fn dyadic_integer_vec(xs: &[f64]) -> Vec<Integer> {
    let parts: Vec<_> = xs.iter().map(|&x| crate::arith::split(x)).collect();
    let lo = lowest(&parts);
    parts.into_iter().map(|p| integer(p, lo)).collect()
}

/// The common exponent `e`: the least of the odd significands' (0 when
/// every value is zero).
fn lowest(parts: &[Option<(u64, i32, bool)>]) -> i32 {
    parts.iter().flatten().map(|p| p.1).min().unwrap_or(0)
}

/// The integer `x · 2^-lo` of a split float `x` (zero for `None`),
/// allocated once at its final size.
fn integer(p: Option<(u64, i32, bool)>, lo: i32) -> Integer {
    use rug::Assign;
    match p {
        None => Integer::new(),
        Some((m, e, neg)) => {
            let shift = (e - lo) as u32;
            let mut x = Integer::with_capacity(64 + shift as usize);
            x.assign(m);
            x <<= shift;
            if neg { -x } else { x }
        }
    }
}

/// `a - b` in integers.
pub(crate) fn sub3i(a: &ZVec3, b: &ZVec3) -> ZVec3 {
    [
        Integer::from(&a[0] - &b[0]),
        Integer::from(&a[1] - &b[1]),
        Integer::from(&a[2] - &b[2]),
    ]
}

/// `a × b` in integers.
pub(crate) fn cross3i(a: &ZVec3, b: &ZVec3) -> ZVec3 {
    [
        Integer::from(&a[1] * &b[2]) - Integer::from(&a[2] * &b[1]),
        Integer::from(&a[2] * &b[0]) - Integer::from(&a[0] * &b[2]),
        Integer::from(&a[0] * &b[1]) - Integer::from(&a[1] * &b[0]),
    ]
}

/// `a · b` in integers.
pub(crate) fn dot3i(a: &ZVec3, b: &ZVec3) -> Integer {
    Integer::from(&a[0] * &b[0]) + Integer::from(&a[1] * &b[1]) + Integer::from(&a[2] * &b[2])
}

/// The 2D orientation `(b - a) × (c - a)`: positive when `a, b, c` turn
/// counter-clockwise, zero when collinear.
pub fn orient2(a: &QVec2, b: &QVec2, c: &QVec2) -> Rational {
    orient2_of(a, b, c)
}

/// An exact rug number type (`Rational`, or `Integer` for dyadic inputs
/// over a common denominator): what the 2D reference is written over.
pub trait RugNum: Clone + Ord {
    /// `self − o`.
    fn minus(&self, o: &Self) -> Self;
    /// `self · o`.
    fn times(&self, o: &Self) -> Self;
    /// The sign.
    fn sign(&self) -> Ordering;
}

impl RugNum for Rational {
    fn minus(&self, o: &Self) -> Self {
        Rational::from(self - o)
    }
    fn times(&self, o: &Self) -> Self {
        Rational::from(self * o)
    }
    fn sign(&self) -> Ordering {
        self.cmp0()
    }
}

impl RugNum for Integer {
    fn minus(&self, o: &Self) -> Self {
        Integer::from(self - o)
    }
    fn times(&self, o: &Self) -> Self {
        Integer::from(self * o)
    }
    fn sign(&self) -> Ordering {
        self.cmp0()
    }
}

/// [`orient2`] over any [`RugNum`].
pub(crate) fn orient2_of<T: RugNum>(a: &[T; 2], b: &[T; 2], c: &[T; 2]) -> T {
    let (bx, by) = (b[0].minus(&a[0]), b[1].minus(&a[1]));
    let (cx, cy) = (c[0].minus(&a[0]), c[1].minus(&a[1]));
    bx.times(&cy).minus(&by.times(&cx))
}

/// The f32 nearest to `r`, ties to even, overflowing to ±infinity, exactly
/// as IEEE 754 rounds a real number. Computed with integers only, so there is
/// no double rounding through f64.
///
/// ```
/// use rayproof::exact::{q, round_to_f32};
/// use rug::Rational;
/// assert_eq!(round_to_f32(&q(0.1)), 0.1f32);
/// assert_eq!(round_to_f32(&Rational::from((1, 3))), 1.0f32 / 3.0);
/// ```
pub fn round_to_f32(r: &Rational) -> f32 {
    if r.cmp0() == Ordering::Equal {
        return 0.0;
    }
    let negative = r.cmp0() == Ordering::Less;
    let num = Integer::from(r.numer().abs_ref());
    let den = r.denom();
    // e = floor(log2 |r|): first a guess from bit lengths, then one correction.
    let mut e = num.significant_bits() as i64 - den.significant_bits() as i64;
    let below = if e >= 0 {
        num < Integer::from(den << e as u32)
    } else {
        Integer::from(&num << (-e) as u32) < *den
    };
    if below {
        e -= 1;
    }
    let magnitude = if e > 127 {
        f32::INFINITY
    } else {
        // Quantum of the result: 24 significant bits, or the subnormal step.
        let k = (e - 23).max(-149);
        let (n, d) = if k >= 0 {
            (num, Integer::from(den << k as u32))
        } else {
            (Integer::from(&num << (-k) as u32), den.clone())
        };
        let (mut quot, rem) = n.div_rem(d.clone());
        let twice = Integer::from(&rem << 1u32);
        match twice.cmp(&d) {
            Ordering::Greater => quot += 1,
            Ordering::Equal if quot.is_odd() => quot += 1,
            _ => {}
        }
        // quot <= 2^24, and quot * 2^k is exact in f64; the cast to f32 is
        // then exact too, except that 2^128 overflows to infinity as it must.
        let quot = quot.to_f64();
        (quot * pow2_f64(k)) as f32
    };
    if negative { -magnitude } else { magnitude }
}

fn pow2_f64(k: i64) -> f64 {
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// The reduced fraction `"p/q"` (denominator always written).
pub fn fraction(r: &Rational) -> String {
    format!("{}/{}", r.numer(), r.denom())
}

/// Parses a `"p/q"` (or integer) fraction as written by [`fraction`].
#[cfg(test)]
pub(crate) fn parse_fraction(s: &str) -> Option<Rational> {
    let (p, d) = s.split_once('/').unwrap_or((s, "1"));
    let p = Integer::from_str_radix(p.trim(), 10).ok()?;
    let d = Integer::from_str_radix(d.trim(), 10).ok()?;
    if d.cmp0() == Ordering::Equal {
        return None;
    }
    Some(Rational::from((p, d)))
}

/// Distance between two f32 values in units in the last place: the number of
/// representable f32 values between them (`+0` and `-0` count as one value).
///
/// ```
/// use rayproof::exact::ulps;
/// assert_eq!(ulps(1.0, 1.0), 0);
/// assert_eq!(ulps(1.0, f32::from_bits(1.0f32.to_bits() + 3)), 3);
/// assert_eq!(ulps(-0.0, 0.0), 0);
/// ```
pub fn ulps(a: f32, b: f32) -> u64 {
    fn ordered(x: f32) -> i64 {
        let bits = x.to_bits();
        if bits & 0x8000_0000 != 0 {
            -i64::from(bits & 0x7fff_ffff)
        } else {
            i64::from(bits)
        }
    }
    ordered(a).abs_diff(ordered(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_back_inverts_exact_conversion_for_every_kind_of_f32() {
        for x in [
            0.0f32,
            -0.0,
            1.0,
            -1.5,
            0.1,
            f32::MAX,
            f32::MIN_POSITIVE,
            1e-45,
            -1e-45,
            3.4e-39,
            123456.79,
            1e30,
            1e-30,
        ] {
            let back = round_to_f32(&q(x));
            // A rational zero has no sign, so -0 comes back as +0.
            assert!(
                back == x && (x == 0.0 || back.to_bits() == x.to_bits()),
                "{x}"
            );
        }
    }

    #[test]
    fn rounding_a_fraction_matches_f64_division_where_that_is_exact_enough() {
        // p/q with small p, q: f64 division is within 2^-53 relative, and
        // rounding that to f32 is right unless it sits on an f32 midpoint,
        // which p/q with odd q > 1 never does.
        for p in -50i32..50 {
            for d in (1i32..40).step_by(2) {
                let r = Rational::from((p, d));
                assert_eq!(
                    round_to_f32(&r),
                    (f64::from(p) / f64::from(d)) as f32,
                    "{p}/{d}"
                );
            }
        }
    }

    #[test]
    fn rounding_breaks_ties_to_even_and_overflows_to_infinity() {
        let one = Rational::from(1);
        let half_ulp = Rational::from((1, 1 << 24));
        assert_eq!(round_to_f32(&(one.clone() + &half_ulp)), 1.0);
        let three_halves = Rational::from(1) + Rational::from((3, 1 << 24));
        assert_eq!(round_to_f32(&three_halves), 1.0 + 2.0 * f32::EPSILON);
        let huge = Rational::from(Integer::from(1) << 128u32);
        assert_eq!(round_to_f32(&huge), f32::INFINITY);
        assert_eq!(round_to_f32(&-huge), f32::NEG_INFINITY);
        let tiny = Rational::from((1, Integer::from(1) << 151u32));
        assert_eq!(round_to_f32(&tiny), 0.0);
    }

    #[test]
    fn fractions_round_trip_through_text() {
        let r = Rational::from((-22, 7));
        assert_eq!(fraction(&r), "-22/7");
        assert_eq!(parse_fraction("-22/7"), Some(r));
        assert_eq!(parse_fraction("3"), Some(Rational::from(3)));
        assert_eq!(parse_fraction("1/0"), None);
    }
}

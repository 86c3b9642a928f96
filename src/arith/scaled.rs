//! Exact integers from floating-point inputs, by a common exponent.
//!
//! Every finite float (f32 or f64; an f32 is handled as the f64 it converts
//! to exactly) is `±m · 2^e` with an odd integer `m` (or zero). For the
//! coordinates of one query let `E` be the smallest such `e` and `w` the
//! number of bits from `2^E` up to the highest set bit of any of them:
//! then every coordinate is `X · 2^E` with an integer `|X| < 2^w`, and a
//! homogeneous polynomial of degree `d` in the coordinates is `2^(dE)`
//! times the same polynomial in the integers `X`. Its sign, and the ratio
//! of two such polynomials of equal degree (a ray parameter `t`), are
//! therefore decided exactly by integer arithmetic on the `X`, at a width
//! that `Scaled::w` and the polynomial's degree bound.
//!
//! For f32 inputs `w ≤ 277` (from `2^-149` up to `2^127`'s bit); inputs
//! spread over a few binades, as almost every query is, give `w ≤ 40`,
//! where a degree-3 quantity fits the machine's `i128`.
//!
//! # The widths over the whole f64 range
//!
//! For f64 inputs `w ≤ 2098` ([`F64_MAX_W`]): the smallest exponent of an
//! odd significand is that of the least subnormal, `2^-1074`, and the
//! highest set bit of any finite f64 is bit 1023 (`MAX < 2^1024`), so
//! every `|X| < 2^(1023 + 1074 + 1)`. A test's exact stage needs at most
//! (each bound derived in its module, `bits` meaning `|x| < 2^(bits − 1)`):
//!
//! | test | quantity | bits | at `w = 2098` |
//! |---|---|---|---|
//! | slab | a slab end `(X − R) / D` | `w + 2` | 2100 |
//! | slab | two ends compared, `(xa − oa) db − (xb − ob) da` | `2w + 4` | 4200 |
//! | crossing, winding | the orientation `(a − p) × (b − p)` | `2w + 4` | 4200 |
//! | barycentric, plucker | edge functions, their sum, the volume | `3w + 8` | 6302 |
//! | ray_polygon | the projected orientation (degree 5) | `5w + L + 8`, `L ≤ 65` | 10563 |
//!
//! [`with_width!`] goes up to `Wide<168>` (10752 bits, [`WIDEST_BITS`]), so
//! every one of these fits a type it offers, and its fallback arm is never
//! taken for finite f32 or f64 inputs: the `const` assertions below check
//! the table's last column against that width when the crate compiles.
//! The wide types cost only on the rare path that needs them: the query
//! picks its type from its own `w`, so a query within a few binades still
//! runs on `i128`.

use super::wide::Int;

/// The largest `Scaled::w` of finite f64 values (module doc): from the
/// least subnormal `2^-1074` up to bit 1023.
pub const F64_MAX_W: u32 = 2098;

/// The capacity of the widest type [`with_width!`] offers, `Wide<168>`.
pub const WIDEST_BITS: u32 = 64 * 168;

// The table of the module doc, at w = F64_MAX_W: every test's widest
// quantity fits the widest type.
const _: () = {
    let w = F64_MAX_W;
    assert!(w + 2 <= WIDEST_BITS);
    assert!(2 * w + 4 <= WIDEST_BITS);
    assert!(3 * w + 8 <= WIDEST_BITS);
    // ray_polygon: L = ⌈log2 n⌉ + 1 ≤ 65 for any n: usize.
    assert!(5 * w + 65 + 8 <= WIDEST_BITS);
};

/// `x = ±m · 2^e` with `m` odd: `(m, e, negative)`, or `None` for `±0`.
/// `x` must be finite.
#[inline]
pub fn split(x: f64) -> Option<(u64, i32, bool)> {
    if x == 0.0 {
        return None;
    }
    let bits = x.to_bits();
    let negative = bits >> 63 != 0;
    let exp = ((bits >> 52) & 0x7ff) as i32;
    let frac = bits & ((1u64 << 52) - 1);
    let (m, e) = if exp == 0 {
        (frac, -1074)
    } else {
        (frac | (1u64 << 52), exp - 1075)
    };
    let tz = m.trailing_zeros();
    Some((m >> tz, e + tz as i32, negative))
}

/// The coordinates of one query as integers over a common exponent.
#[derive(Debug, Clone, Copy)]
pub struct Scaled<const K: usize> {
    parts: [(u64, i32, bool); K],
    exponent: i32,
    w: u32,
}

impl<const K: usize> Scaled<K> {
    /// The scaling of `values` (all finite).
    #[inline]
    pub fn new(values: [f64; K]) -> Self {
        let mut parts = [(0u64, 0i32, false); K];
        let mut lo = i32::MAX;
        let mut hi = i32::MIN;
        for (p, &x) in parts.iter_mut().zip(values.iter()) {
            if let Some((m, e, neg)) = split(x) {
                *p = (m, e, neg);
                lo = lo.min(e);
                hi = hi.max(e + (63 - m.leading_zeros() as i32));
            }
        }
        let (exponent, w) = if lo == i32::MAX {
            (0, 0)
        } else {
            (lo, (hi - lo + 1) as u32)
        };
        Scaled { parts, exponent, w }
    }

    /// Bits of the largest integer: every `|X| < 2^w`.
    #[inline]
    pub(crate) fn w(&self) -> u32 {
        self.w
    }

    /// The common exponent `E`: value `i` is `X_i · 2^E`.
    #[inline]
    pub(crate) fn exponent(&self) -> i32 {
        self.exponent
    }

    /// Value `i` as the integer `X_i`.
    #[inline]
    pub(crate) fn get<N: Int>(&self, i: usize) -> N {
        let (m, e, neg) = self.parts[i];
        if m == 0 {
            N::ZERO
        } else {
            N::from_parts(m, neg, (e - self.exponent) as u32)
        }
    }

    /// Values `i, i+1, i+2` as integers.
    #[inline]
    pub(crate) fn get3<N: Int>(&self, i: usize) -> [N; 3] {
        [self.get(i), self.get(i + 1), self.get(i + 2)]
    }
}

/// The common exponent of any number of values, streamed (no storage):
/// `Scale::int` splits a value again when it is needed.
#[derive(Debug, Clone, Copy)]
pub struct Scale {
    exponent: i32,
    w: u32,
}

impl Scale {
    /// The scaling of `values` (all finite).
    pub(crate) fn of(values: impl IntoIterator<Item = f64>) -> Scale {
        let (mut lo, mut hi) = (i32::MAX, i32::MIN);
        for x in values {
            if let Some((m, e, _)) = split(x) {
                lo = lo.min(e);
                hi = hi.max(e + (63 - m.leading_zeros() as i32));
            }
        }
        if lo == i32::MAX {
            Scale { exponent: 0, w: 0 }
        } else {
            Scale {
                exponent: lo,
                w: (hi - lo + 1) as u32,
            }
        }
    }

    /// Bits of the largest integer.
    pub(crate) fn w(&self) -> u32 {
        self.w
    }

    /// `x` (one of the values scaled) as the integer `x · 2^-E`.
    #[inline]
    pub(crate) fn int<N: Int>(&self, x: f64) -> N {
        match split(x) {
            None => N::ZERO,
            Some((m, e, neg)) => N::from_parts(m, neg, (e - self.exponent) as u32),
        }
    }

    /// A 3-vector of scaled values as integers.
    #[inline]
    pub(crate) fn int3<N: Int>(&self, v: [f64; 3]) -> [N; 3] {
        [self.int(v[0]), self.int(v[1]), self.int(v[2])]
    }
}

/// Runs `$body` with `$N` bound to the narrowest exact integer type of at
/// least `$bits` bits (`i128`, then `Wide<4>`, `Wide<8>`, `Wide<16>`,
/// `Wide<24>`, `Wide<32>` for the f32 range, and `Wide<68>`, `Wide<100>`,
/// `Wide<168>` for f64 inputs spread beyond it), or evaluates `$else` when
/// none is wide enough (never, for the tests' quantities from finite
/// inputs: see the module doc).
#[macro_export]
#[doc(hidden)]
macro_rules! with_width {
    ($bits:expr, |$N:ident| $body:expr, else $fallback:expr) => {{
        let bits: u32 = $bits;
        if bits <= 128 {
            type $N = i128;
            $body
        } else if bits <= 256 {
            type $N = $crate::arith::Wide<4>;
            $body
        } else if bits <= 512 {
            type $N = $crate::arith::Wide<8>;
            $body
        } else if bits <= 1024 {
            type $N = $crate::arith::Wide<16>;
            $body
        } else if bits <= 1536 {
            type $N = $crate::arith::Wide<24>;
            $body
        } else if bits <= 2048 {
            type $N = $crate::arith::Wide<32>;
            $body
        } else if bits <= 4352 {
            type $N = $crate::arith::Wide<68>;
            $body
        } else if bits <= 6400 {
            type $N = $crate::arith::Wide<100>;
            $body
        } else if bits <= $crate::arith::scaled::WIDEST_BITS {
            type $N = $crate::arith::Wide<168>;
            $body
        } else {
            $fallback
        }
    }};
}
pub use with_width;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_finds_the_odd_mantissa_of_every_kind_of_float() {
        assert_eq!(split(0.0), None);
        assert_eq!(split(-0.0), None);
        assert_eq!(split(1.0), Some((1, 0, false)));
        assert_eq!(split(-6.0), Some((3, 1, true)));
        assert_eq!(split(0.1f32 as f64), Some((13421773, -27, false)));
        assert_eq!(split(f64::from(f32::from_bits(1))), Some((1, -149, false)));
        assert_eq!(split(f64::from_bits(1)), Some((1, -1074, false)));
        let (m, e, _) = split(f64::from(f32::MAX)).unwrap();
        assert_eq!((m, e), ((1 << 24) - 1, 104));
    }

    #[test]
    fn a_query_spanning_the_whole_f64_range_needs_2098_bits() {
        let least = f64::from_bits(1);
        let s = Scaled::new([least, f64::MAX, -f64::MAX, 0.0]);
        assert_eq!((s.exponent(), s.w()), (-1074, F64_MAX_W));
        let s = Scale::of([-least, 1.0, f64::MAX]);
        assert_eq!(s.w(), F64_MAX_W);
        // The largest integer is MAX itself: 2^1024 − 2^971 over 2^-1074.
        let x: crate::arith::Wide<68> = Scaled::new([least, f64::MAX]).get(1);
        let mut m = [0u64; 68];
        let n = crate::arith::Int::magnitude(&x, &mut m);
        assert_eq!(crate::arith::wide::bit_length(&m[..n]), F64_MAX_W);
    }

    #[test]
    fn a_query_spanning_the_whole_f32_range_needs_277_bits() {
        let s = Scaled::new([f64::from(f32::from_bits(1)), f64::from(f32::MAX), 0.0]);
        assert_eq!(s.exponent(), -149);
        assert_eq!(s.w(), 277);
        let s = Scaled::new([0.5, 3.0, -0.25]);
        assert_eq!((s.exponent(), s.w()), (-2, 4));
        assert_eq!(s.get::<i128>(1), 12);
        assert_eq!(s.get::<i128>(2), -1);
    }
}

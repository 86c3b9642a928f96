//! Exact ratios of integers: comparison with floats, and correct rounding
//! to f32 or f64 without rational arithmetic.
//!
//! A ray parameter is `t = num / den` with integers from the exact stage.
//! `Ratio::cmp_float` compares it with a float `x = m · 2^e` exactly, as
//! the sign of `num − m · den · 2^e`: a multiplication by a one-limb `m`,
//! a shift and a limb comparison, after a bit-length test that settles
//! most comparisons without either. `Ratio::round` finds the nearest
//! float (ties to even) from an estimate, by exact comparisons with the
//! midpoints between neighbouring floats — the rounding boundaries — so it
//! is correct however rough the estimate; a gallop-then-bisect search
//! bounds the work when the estimate is far off.

use super::real::Real;
use super::wide::{MAX_LIMBS, approx, bit_length, cmp_magnitude, mul_small_into, pow2, shl_into};
use std::cmp::Ordering;

/// `num / den` (`den ≠ 0`) as borrowed magnitudes and a sign.
#[derive(Debug, Clone, Copy)]
pub struct Ratio<'a> {
    /// Whether the ratio is negative.
    pub negative: bool,
    /// `|num|`, little-endian limbs.
    pub num: &'a [u64],
    /// `|den|`, little-endian limbs, not zero.
    pub den: &'a [u64],
}

/// A non-negative dyadic value `m · 2^e`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Dyadic {
    m: u64,
    e: i32,
}

/// Compares `num` with `m · den · 2^e` (magnitudes, `den ≠ 0`, `m > 0`).
fn cmp_scaled(num: &[u64], den: &[u64], m: u64, e: i32) -> Ordering {
    let mut prod_buf = [0u64; MAX_LIMBS + 2];
    let mut prod_heap;
    let prod: &mut [u64] = if den.len() < prod_buf.len() {
        &mut prod_buf[..den.len() + 1]
    } else {
        prod_heap = vec![0u64; den.len() + 1];
        &mut prod_heap
    };
    let pl = mul_small_into(den, m, prod);
    let prod = &prod[..pl];
    let bn = i64::from(bit_length(num));
    let bp = i64::from(bit_length(prod)) + i64::from(e);
    if bn != bp {
        return bn.cmp(&bp);
    }
    // Equal bit lengths: shift the side with the smaller exponent.
    let (a, b, k, left) = if e >= 0 {
        (prod, num, e as u32, true)
    } else {
        (num, prod, (-e) as u32, false)
    };
    let need = a.len() + (k as usize) / 64 + 2;
    let mut buf = [0u64; 2 * MAX_LIMBS + 4];
    let mut heap;
    let shifted: &mut [u64] = if need <= buf.len() {
        &mut buf[..need]
    } else {
        heap = vec![0u64; need];
        &mut heap
    };
    let sl = shl_into(a, k, shifted);
    let o = cmp_magnitude(&shifted[..sl], b);
    if left { o.reverse() } else { o }
}

/// The integer significand and exponent of a non-negative finite float:
/// `x = s · 2^q` with `q` the exponent of its last place.
fn significand<F: Real>(x: F) -> (u64, i32) {
    let bits = x.to_bits64();
    let (frac_bits, bias) = if F::PRECISION == 24 {
        (23u32, 127i32)
    } else {
        (52u32, 1023i32)
    };
    let exp = (bits >> frac_bits) as i32;
    let frac = bits & ((1u64 << frac_bits) - 1);
    if exp == 0 {
        (frac, 1 - bias - frac_bits as i32)
    } else {
        (frac | (1u64 << frac_bits), exp - bias - frac_bits as i32)
    }
}

/// The midpoint between `x ≥ 0` (finite) and the next float up:
/// `(2s + 1) · 2^(q−1)`. Above `F::MAX` this is the overflow threshold.
fn mid_up<F: Real>(x: F) -> Dyadic {
    let (s, q) = significand(x);
    Dyadic {
        m: 2 * s + 1,
        e: q - 1,
    }
}

impl Ratio<'_> {
    /// The sign of the ratio.
    pub(crate) fn signum(&self) -> i8 {
        if bit_length(self.num) == 0 {
            0
        } else if self.negative {
            -1
        } else {
            1
        }
    }

    fn cmp_dyadic_abs(&self, d: Dyadic) -> Ordering {
        if d.m == 0 {
            return if bit_length(self.num) == 0 {
                Ordering::Equal
            } else {
                Ordering::Greater
            };
        }
        if bit_length(self.num) == 0 {
            return Ordering::Less;
        }
        cmp_scaled(self.num, self.den, d.m, d.e)
    }

    /// Compares the ratio with the finite float `x`, exactly.
    pub(crate) fn cmp_float(&self, x: f64) -> Ordering {
        let sx: i8 = if x > 0.0 {
            1
        } else if x < 0.0 {
            -1
        } else {
            0
        };
        let s = self.signum();
        if s != sx || s == 0 {
            return s.cmp(&sx);
        }
        let (m, e, _) = super::scaled::split(x).expect("x is not zero");
        let o = cmp_scaled(self.num, self.den, m, e);
        if s < 0 { o.reverse() } else { o }
    }

    /// An f64 approximation (relative error about `2^-52`).
    pub(crate) fn approx(&self) -> f64 {
        let (fnum, enum_) = approx(self.num);
        if fnum == 0.0 {
            return 0.0;
        }
        let (fden, eden) = approx(self.den);
        let q = fnum / fden;
        let v = q * pow2((enum_ - eden).clamp(-1200, 1200));
        if self.negative { -v } else { v }
    }

    /// The float of precision `F` nearest to the ratio, ties to even,
    /// overflowing to ±∞ exactly where IEEE 754 rounding does.
    pub fn round<F: Real>(&self) -> F {
        if self.signum() == 0 {
            return F::ZERO;
        }
        round_search(self.negative, self.approx().abs(), |m, e| {
            self.cmp_dyadic_abs(Dyadic { m, e })
        })
    }
}

/// Where a value's magnitude rounds relative to the non-negative float of
/// key `k` (its bits; `F::INFINITY`'s bits for overflow): `Less` if to a
/// smaller float, `Equal` if to it, `Greater` if larger. `cmp_abs(m, e)`
/// compares the magnitude with `m · 2^e` exactly.
fn position<F: Real>(k: u64, cmp_abs: &impl Fn(u64, i32) -> Ordering) -> Ordering {
    let inf_key = F::INFINITY.to_bits64();
    let even = k & 1 == 0;
    if k > 0 {
        let below = mid_up(from_key::<F>(k - 1));
        match cmp_abs(below.m, below.e) {
            Ordering::Less => return Ordering::Less,
            Ordering::Equal if !even => return Ordering::Less,
            _ => {}
        }
    }
    if k >= inf_key {
        return Ordering::Equal;
    }
    let above = mid_up(from_key::<F>(k));
    match cmp_abs(above.m, above.e) {
        Ordering::Greater => Ordering::Greater,
        Ordering::Equal if !even => Ordering::Greater,
        _ => Ordering::Equal,
    }
}

/// The non-negative float of precision `F` with bits `k`.
fn from_key<F: Real>(k: u64) -> F {
    if F::PRECISION == 24 {
        F::from_f64(f64::from(f32::from_bits(k as u32)))
    } else {
        F::from_f64(f64::from_bits(k))
    }
}

/// The float of precision `F` nearest to a non-zero real value known only
/// through exact comparisons of its magnitude with dyadic numbers
/// (`cmp_abs(m, e)` compares `|value|` with `m · 2^e`, `m > 0`), ties to
/// even, overflowing to ±∞ exactly where IEEE 754 rounding does. The
/// comparisons are with the midpoints between neighbouring floats (the
/// rounding boundaries), found by galloping away from `estimate` (any
/// non-negative f64; a poor one costs only comparisons) and bisecting, so
/// the result is correct however rough the estimate. What
/// `Ratio::round` does for a ratio, and the sphere test for a quadratic
/// root.
pub fn round_search<F: Real>(
    negative: bool,
    estimate: f64,
    cmp_abs: impl Fn(u64, i32) -> Ordering,
) -> F {
    let inf_key = F::INFINITY.to_bits64();
    let est = if estimate.is_nan() {
        1.0
    } else {
        estimate.abs()
    };
    let mut k = F::from_f64(est).to_bits64().min(inf_key);
    let p = position::<F>(k, &cmp_abs);
    let mut step = 1u64;
    // Gallop away from the estimate until the position flips, then bisect.
    if p != Ordering::Equal {
        loop {
            let next = if p == Ordering::Less {
                k.saturating_sub(step)
            } else {
                (k + step).min(inf_key)
            };
            let q = position::<F>(next, &cmp_abs);
            if q == Ordering::Equal {
                k = next;
                break;
            }
            if q != p {
                let (mut lo, mut hi) = if p == Ordering::Less {
                    (next, k)
                } else {
                    (k, next)
                };
                // position(lo) = Greater, position(hi) = Less.
                while hi - lo > 1 {
                    let mid = lo + (hi - lo) / 2;
                    match position::<F>(mid, &cmp_abs) {
                        Ordering::Equal => {
                            lo = mid;
                            hi = mid;
                        }
                        Ordering::Greater => lo = mid,
                        Ordering::Less => hi = mid,
                    }
                }
                k = lo;
                break;
            }
            k = next;
            step = step.saturating_mul(2);
        }
    }
    let magnitude = from_key::<F>(k);
    if negative { -magnitude } else { magnitude }
}

/// Whether a value known only as `estimate ± error` (f64) rounds to the
/// same float of precision `F` for every value in that range, and if so
/// which: the filter stage's certified rounding. Rounding is monotonic, so
/// this holds iff both ends of the range round (by the hardware's
/// correctly rounded conversion) to the same float; the ends are computed
/// with one more rounding, covered by widening `error` by `2u |estimate|`.
/// A range that holds a rounding midpoint has ends on both sides of it, so
/// ties are never certified.
#[inline]
pub fn certain_round<F: Real>(estimate: f64, error: f64) -> Option<F> {
    let r = error + estimate.abs() * (2.0 * super::filter::U64);
    let (lo, hi) = (F::from_f64(estimate - r), F::from_f64(estimate + r));
    (lo.to_bits64() == hi.to_bits64() && r.is_finite() && lo.is_finite()).then_some(lo)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ratio_of(num: i128, den: i128) -> (bool, Vec<u64>, Vec<u64>) {
        let neg = (num < 0) != (den < 0);
        let n = num.unsigned_abs();
        let d = den.unsigned_abs();
        (
            neg,
            vec![n as u64, (n >> 64) as u64],
            vec![d as u64, (d >> 64) as u64],
        )
    }

    fn round32(num: i128, den: i128) -> f32 {
        let (negative, n, d) = ratio_of(num, den);
        Ratio {
            negative,
            num: &n,
            den: &d,
        }
        .round::<f32>()
    }

    fn round64(num: i128, den: i128) -> f64 {
        let (negative, n, d) = ratio_of(num, den);
        Ratio {
            negative,
            num: &n,
            den: &d,
        }
        .round::<f64>()
    }

    #[test]
    fn small_ratios_round_as_correctly_rounded_division_does() {
        for p in -60i128..60 {
            for q in 1i128..40 {
                // f64 division is correctly rounded, so it is the reference for f64.
                assert_eq!(round64(p, q), p as f64 / q as f64, "{p}/{q}");
                // For f32: p/q with odd q > 1 is never an f32 midpoint, and
                // double rounding through f64 is then harmless.
                if q % 2 == 1 {
                    assert_eq!(round32(p, q), (p as f64 / q as f64) as f32, "{p}/{q}");
                }
            }
        }
    }

    #[test]
    fn ties_go_to_even_and_overflow_goes_to_infinity() {
        // 1 + 2^-24 is the midpoint of 1 and 1 + 2^-23: even is 1.
        assert_eq!(round32((1 << 24) + 1, 1 << 24), 1.0);
        // 1 + 3·2^-24 is the midpoint of 1 + 2^-23 and 1 + 2^-22: even is the latter.
        assert_eq!(round32((1 << 24) + 3, 1 << 24), 1.0 + 2.0 * f32::EPSILON);
        // 2^128 - 2^103 (MAX + half an ulp) rounds to infinity, one less to MAX.
        let one = [1u64];
        let threshold = [0u64, 0xFFFF_FF80_0000_0000];
        let r = Ratio {
            negative: false,
            num: &threshold,
            den: &one,
        };
        assert_eq!(r.round::<f32>(), f32::INFINITY);
        let below = [u64::MAX, 0xFFFF_FF7F_FFFF_FFFF];
        let r = Ratio {
            negative: true,
            num: &below,
            den: &one,
        };
        assert_eq!(r.round::<f32>(), -f32::MAX);
        // The same threshold in f64 terms is an exact f64 value.
        assert_eq!(r.round::<f64>(), -(2f64.powi(128) - 2f64.powi(103) - 1.0));
    }

    #[test]
    fn subnormal_and_underflowing_ratios_round_exactly() {
        let two149 = 1i128 << 120;
        // 2^-120 is normal in f32; 3·2^-151 below the smallest subnormal ...
        assert_eq!(round32(1, two149), 2f32.powi(-120));
        let (neg, n, d) = (false, vec![3u64], vec![0u64, 0, 1u64 << 23]); // 3 / 2^151
        let r = Ratio {
            negative: neg,
            num: &n,
            den: &d,
        };
        // 3·2^-151 = 0.75 · 2^-149: nearest is the smallest subnormal.
        assert_eq!(r.round::<f32>(), f32::from_bits(1));
        let d2 = vec![0u64, 0, 1u64 << 24]; // 2^152: 3·2^-152 = 0.375·2^-149 rounds to 0
        let r = Ratio {
            negative: neg,
            num: &n,
            den: &d2,
        };
        assert_eq!(r.round::<f32>(), 0.0);
        assert_eq!(r.round::<f64>(), 3.0 * 2f64.powi(-152));
    }

    #[test]
    fn comparison_with_floats_is_exact_at_equality() {
        let (negative, n, d) = ratio_of(1, 3);
        let r = Ratio {
            negative,
            num: &n,
            den: &d,
        };
        // fl(1/3) is below 1/3.
        assert_eq!(r.cmp_float(1.0 / 3.0), Ordering::Greater);
        let (negative, n, d) = ratio_of(-6, 4);
        let r = Ratio {
            negative,
            num: &n,
            den: &d,
        };
        assert_eq!(r.cmp_float(-1.5), Ordering::Equal);
        assert_eq!(r.cmp_float(0.0), Ordering::Less);
        assert_eq!(r.cmp_float(-2.0), Ordering::Greater);
    }

    #[test]
    fn certain_rounding_refuses_ranges_that_touch_a_midpoint() {
        assert_eq!(certain_round::<f32>(1.0, 1e-12), Some(1.0));
        let mid = 1.0 + f64::from(f32::EPSILON) / 2.0;
        assert_eq!(certain_round::<f32>(mid, 1e-12), None);
        assert_eq!(certain_round::<f32>(-0.1, 1e-15), Some(-0.1f32));
        // A range across zero rounds to -0 at one end and +0 at the other.
        assert_eq!(certain_round::<f32>(0.0, 1e-300), None);
        // f64 targets are never certified by an f64 estimate.
        assert_eq!(certain_round::<f64>(1.0, 1e-300), None);
    }
}

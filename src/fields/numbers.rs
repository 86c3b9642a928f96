//! Numbers in case files: a coordinate read from its JSON number (rounded
//! once, straight from the decimal text), hex float or `bits:` string, in
//! the case's precision, and written back as the shortest decimal that
//! reads back as the same float.

use super::{CaseError, shape};
use crate::arith::{Precision, Real, Vec2Like, Vec3Like};
use crate::json::Raw;
pub use crate::json::{num, num64};
use serde_json::Value;

/// Reads one coordinate as an f32 (see [`parse_num`]).
#[cfg(any(test, feature = "rug"))]
pub(crate) fn parse_coord(field: &str, v: &Value) -> Result<f32, CaseError> {
    parse_num::<f32>(field, v)
}

/// Reads one coordinate of precision `F`: a JSON number (correctly rounded
/// from its decimal text), a hex-float string or a `bits:` string.
pub fn parse_num<F: Real>(field: &str, v: &Value) -> Result<F, CaseError> {
    num_at::<F>(&|| field.to_string(), &Raw::from_value(v))
}

/// [`parse_num`] on a [`Raw`] value.
pub fn parse_num_raw<F: Real>(field: &str, v: &Raw) -> Result<F, CaseError> {
    num_at::<F>(&|| field.to_string(), v)
}

/// [`parse_num`] on a [`Raw`] value; the field's name is made only for an
/// error.
pub(super) fn num_at<F: Real>(field: &dyn Fn() -> String, v: &Raw) -> Result<F, CaseError> {
    let bad = |text: &str, reason: &str| CaseError::Number {
        field: field(),
        text: text.to_string(),
        precision: Precision::of::<F>(),
        reason: reason.to_string(),
    };
    let (x, text): (F, &str) = match v {
        Raw::Num(text) => (
            parse_decimal::<F>(text).ok_or_else(|| bad(text, "not a decimal number"))?,
            text,
        ),
        Raw::Str(s) => {
            let x = if let Some(hex) = s.strip_prefix("bits:") {
                parse_bits::<F>(hex).ok_or_else(|| {
                    bad(
                        s,
                        if F::PRECISION == 24 {
                            "bits: wants 0x and exactly 8 hex digits"
                        } else {
                            "bits: wants 0x and 1 to 16 hex digits"
                        },
                    )
                })?
            } else {
                parse_hex::<F>(s).ok_or_else(|| {
                    bad(
                        s,
                        "not a hex float such as \"0x1.8p-3\" nor \"bits:0x3e400000\"",
                    )
                })?
            };
            (x, s)
        }
        other => return Err(shape(&field(), "a number or a hex-float string", other)),
    };
    if x.is_finite() {
        Ok(x)
    } else {
        Err(bad(
            text,
            if x.is_nan() {
                "NaN"
            } else {
                "out of range: rounds to infinity"
            },
        ))
    }
}

fn parse_decimal<F: Real>(text: &str) -> Option<F> {
    if F::PRECISION == 24 {
        text.parse::<f32>().ok().map(F::from_f32)
    } else {
        text.parse::<f64>().ok().map(F::from_f64)
    }
}

/// The float of precision `F` with the bit pattern `hex` (what follows
/// `bits:` in a case: `0x` and exactly 8 hex digits for f32, 1 to 16 for
/// f64); `None` otherwise. NaN and infinities come back as such (the case
/// reader refuses them, naming the field).
pub fn parse_bits<F: Real>(hex: &str) -> Option<F> {
    let digits = hex.strip_prefix("0x").or_else(|| hex.strip_prefix("0X"))?;
    let ok_len = if F::PRECISION == 24 {
        digits.len() == 8
    } else {
        (1..=16).contains(&digits.len())
    };
    if !ok_len || !digits.chars().all(|c| c.is_ascii_hexdigit()) {
        return None;
    }
    let bits = u64::from_str_radix(digits, 16).ok()?;
    Some(if F::PRECISION == 24 {
        F::from_f32(f32::from_bits(bits as u32))
    } else {
        F::from_f64(f64::from_bits(bits))
    })
}

/// Parses `[-]0x<hex>[.<hex>][p[+-]<dec>]`, rounding to the nearest f32.
/// Returns `None` on malformed text (infinity on overflow, zero on
/// underflow, whatever the exponent's size).
pub fn parse_hex_float(s: &str) -> Option<f32> {
    parse_hex::<f32>(s)
}

/// [`parse_hex_float`] in any precision: the significant bits are kept
/// exactly (64 of them and a sticky bit for the rest), the exponent
/// saturates far outside every float's range, and the value is rounded
/// once, to nearest, ties to even.
pub fn parse_hex<F: Real>(s: &str) -> Option<F> {
    let (negative, rest) = match s.strip_prefix('-') {
        Some(r) => (true, r),
        None => (false, s.strip_prefix('+').unwrap_or(s)),
    };
    let rest = rest
        .strip_prefix("0x")
        .or_else(|| rest.strip_prefix("0X"))?;
    let (mantissa, exp_text) = match rest.find(['p', 'P']) {
        Some(i) => (&rest[..i], Some(&rest[i + 1..])),
        None => (rest, None),
    };
    let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    if int.is_empty() && frac.is_empty() {
        return None;
    }
    if !int
        .chars()
        .chain(frac.chars())
        .all(|c| c.is_ascii_hexdigit())
    {
        return None;
    }
    // The exponent, saturated: beyond ±2^40 every float is 0 or ∞ anyway.
    let exp: i64 = match exp_text {
        None => 0,
        Some(t) => {
            let (sign, digits) = match t.strip_prefix('-') {
                Some(d) => (-1i64, d),
                None => (1, t.strip_prefix('+').unwrap_or(t)),
            };
            if digits.is_empty() || !digits.chars().all(|c| c.is_ascii_digit()) {
                return None;
            }
            let mut e: i64 = 0;
            for c in digits.bytes() {
                e = (e * 10 + i64::from(c - b'0')).min(1 << 40);
            }
            sign * e
        }
    };
    // The significand: its first 64 significant bits, and whether any
    // later bit is set (sticky); `scale` counts the binary places.
    let (mut m, mut sticky, mut bits_after) = (0u64, false, 0i64);
    let mut seen_one = false;
    let mut kept = 0u32;
    let mut dropped_int = 0i64;
    for (i, c) in int.chars().chain(frac.chars()).enumerate() {
        let d = c.to_digit(16).expect("checked hex") as u64;
        let in_frac = i >= int.len();
        for b in (0..4).rev() {
            let bit = (d >> b) & 1;
            if !seen_one && bit == 0 {
                if in_frac {
                    bits_after += 1;
                }
                continue;
            }
            seen_one = true;
            if kept < 64 {
                m = (m << 1) | bit;
                kept += 1;
                if in_frac {
                    bits_after += 1;
                }
            } else {
                sticky |= bit == 1;
                if !in_frac {
                    dropped_int += 1;
                }
            }
        }
    }
    if m == 0 {
        let z = F::ZERO;
        return Some(if negative { -z } else { z });
    }
    // value = (m + sticky·ε) · 2^(exp − bits_after + dropped_int)
    let e2 = exp - bits_after + dropped_int;
    let x = round_scaled::<F>(m, sticky, e2);
    Some(if negative { -x } else { x })
}

/// The float nearest to `(m + s) · 2^e` where `s` is "a little more" when
/// `sticky`, ties to even: IEEE rounding done on integers.
fn round_scaled<F: Real>(m: u64, sticky: bool, e: i64) -> F {
    let p = i64::from(F::PRECISION);
    let (emin, emax) = if F::PRECISION == 24 {
        (-126i64, 127i64)
    } else {
        (-1022, 1023)
    };
    let len = 64 - i64::from(m.leading_zeros());
    // The value's binary exponent: 2^(len−1+e) ≤ value < 2^(len+e).
    let top = len - 1 + e;
    if top > emax {
        return F::INFINITY;
    }
    // Quantum: the last place of the result, normal or subnormal.
    let q = (top - (p - 1)).max(emin - (p - 1));
    let shift = q - e;
    let (mut kept, half, rest_nonzero) = if shift <= 0 {
        // Exact: m · 2^(e−q) has at most p bits.
        ((m as u128) << (-shift) as u32, false, sticky)
    } else if shift > 64 {
        (0u128, false, true)
    } else {
        let shift = shift as u32;
        let kept = if shift == 64 { 0 } else { (m >> shift) as u128 };
        let below = if shift == 64 {
            m
        } else {
            m & ((1u64 << shift) - 1)
        };
        let half_bit = 1u64 << (shift - 1);
        (
            kept,
            below & half_bit != 0,
            (below & (half_bit - 1)) != 0 || sticky,
        )
    };
    if half && (rest_nonzero || kept & 1 == 1) {
        kept += 1;
    }
    if kept == 0 {
        return F::ZERO;
    }
    // kept · 2^q with kept ≤ 2^p and q ≥ the subnormal quantum (−149 or
    // −1074): exact in f64, and a float of F (or its overflow to ∞).
    F::from_f64((kept as f64) * crate::arith::wide::pow2(q as i32))
}

/// A float of either precision as a JSON number in its own shortest form.
pub fn num_of<F: Real>(x: F) -> Value {
    if F::PRECISION == 24 {
        num(x.to_f64() as f32)
    } else {
        num64(x.to_f64())
    }
}

/// A 3-vector as a JSON array of shortest decimals of its precision.
pub(crate) fn vec3_value<F: Real>(v: F::V3) -> Value {
    Value::Array(v.to_array().iter().map(|&x| num_of(x)).collect())
}

/// A 2-vector as a JSON array of shortest decimals of its precision.
pub(crate) fn vec2_value<F: Real>(v: F::V2) -> Value {
    Value::Array(v.to_array().iter().map(|&x| num_of(x)).collect())
}

//! The filter stage's error bounds: f64 evaluation of f32 (or f64) inputs.
//!
//! A robust form first evaluates its quantities in f64 and encloses each
//! true value by the classical forward bound for a sum of products
//! (Higham, *Accuracy and Stability of Numerical Algorithms*, §3.1): a
//! quantity whose every term passes through at most `n` roundings is
//! within `γₙ · P` of the computed value, `γₙ = n u / (1 − n u)`,
//! `u = 2^-53`, where `P` is the same expression evaluated on absolute
//! values (the *permanent*). The static forms of the bounds replace `P` by
//! `T · M^d` (`T` terms of degree `d`, `M` the largest input magnitude),
//! a few operations per query; each constant is derived next to the
//! expression it bounds.
//!
//! With f32 inputs nothing underflows or overflows in f64: every product
//! of up to seven f32 values is a multiple of `2^-1043` and below `2^900`.
//! f64 inputs can do both, so every bound carries an absolute
//! [`TINY`] term for underflow, and a non-finite value or bound sends the
//! query to the exact stage.

use super::Precision;

/// The unit roundoff of f64, `2^-53`.
pub const U64: f64 = Precision::F64.unit_roundoff();

/// `γₙ = n u / (1 − n u)`, the relative error of `n` chained f64 roundings.
pub const fn gamma64(n: u32) -> f64 {
    Precision::F64.gamma(n)
}

/// Relative slack for the rounding of the bound computation itself (a
/// bound is a product of at most eight f64 values).
pub const SLACK: f64 = 1.0 + 16.0 * U64;

/// An absolute error allowance per f64 operation for underflow (f64
/// inputs only: with f32 inputs nothing underflows). The true bound is
/// half the smallest subnormal per operation; this is `2^-960`, far larger
/// and still far below any value an f32 input produces (`2^-447` and up),
/// chosen *normal* because arithmetic on subnormals is slow on x86 (a
/// microcode assist per operation), which would make every filter pay.
pub const TINY: f64 = 1.0
    / (1u128 << 120) as f64
    / (1u128 << 120) as f64
    / (1u128 << 120) as f64
    / (1u128 << 120) as f64
    / (1u128 << 120) as f64
    / (1u128 << 120) as f64
    / (1u128 << 120) as f64
    / (1u128 << 120) as f64;

/// `c · x₁ ⋯ xₙ` (factors not negative, `c` a bound constant in
/// `[2^-60, 1]`) for a filter's error bound, never below the true product
/// by more than an underflow. In the common case (every factor in
/// `[2^-300, 2^300]`, as every f32 input is) no partial product can
/// underflow or overflow, and the product is taken in order. Otherwise
/// (f64 inputs only) the factors of at least 1 come first, which can only
/// overflow (to +∞: the filter then defers to the exact stage), then the
/// others, each of which only shrinks what it multiplies, so an underflow
/// is never scaled up: in the other order `E · |D| · M²` with a subnormal
/// `|D|` and `M` near 2^350 underflowed to 0 and certified a wrong sign.
#[inline(always)]
pub(crate) fn bound_product<const N: usize>(c: f64, xs: [f64; N]) -> f64 {
    let plain = xs.iter().fold(true, |ok, &x| ok & plain_factor(x));
    if plain {
        xs.iter().fold(c, |p, &x| p * x)
    } else {
        // A NaN factor goes in first, and makes the bound NaN.
        let big = xs
            .iter()
            .filter(|&&x| x >= 1.0 || x.is_nan())
            .fold(c, |p, &x| p * x);
        xs.iter().filter(|&&x| x < 1.0).fold(big, |p, &x| p * x)
    }
}

/// The range `[2^-300, 2^300]` of [`bound_product`]'s plain case.
pub(crate) const PLAIN_LO: f64 =
    1.0 / (1u128 << 100) as f64 / (1u128 << 100) as f64 / (1u128 << 100) as f64;
pub(crate) const PLAIN_HI: f64 = 1.0 / PLAIN_LO;

/// Whether `x` is a factor [`bound_product`] multiplies in plain order
/// (in `[2^-300, 2^300]`; false for NaN): a product of such factors
/// neither underflows nor overflows.
#[inline(always)]
pub(crate) fn plain_factor(x: f64) -> bool {
    (PLAIN_LO..=PLAIN_HI).contains(&x)
}

/// Whether the sign of `x`, known to within `bound`, is certain; the sign
/// then (`-1` or `1`; a filter never certifies zero).
#[inline(always)]
pub(crate) fn sign(x: f64, bound: f64) -> Option<i8> {
    if x > bound {
        Some(1)
    } else if x < -bound {
        Some(-1)
    } else {
        None
    }
}

/// The largest absolute component of some vectors.
#[inline(always)]
#[cfg(test)]
pub(crate) fn max_abs<const N: usize>(vs: &[[f64; 3]; N]) -> f64 {
    let mut m = 0.0f64;
    for v in vs {
        m = m.max(v[0].abs()).max(v[1].abs()).max(v[2].abs());
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bound_product_never_underflows_below_its_true_value() {
        use super::bound_product;
        let pow2 = |e: i64| f64::from_bits(((1023 + e) as u64) << 52);
        // |D| = 7 · 2^-1074 (subnormal), M = 2^350: in the written order
        // (c · |D| first) the product underflows to 0; its true value is
        // c · 7 · 2^-374, which the ordered product gets exactly.
        let (c, d, m) = (6.0 * gamma64(7), f64::from_bits(7), pow2(350));
        assert_eq!(c * d * m * m, 0.0);
        assert_eq!(bound_product(c, [d, m, m]), c * 7.0 * pow2(-374));
        // M tiny, |D| huge: squaring M first would underflow.
        let (d, m) = (pow2(900), pow2(-600));
        assert_eq!(m * m * d, 0.0);
        assert_eq!(bound_product(c, [d, m, m]), c * pow2(-300));
        // In range: the plain product.
        assert_eq!(bound_product(c, [3.0, 0.5, 1e10]), c * 3.0 * 0.5 * 1e10);
        assert!(bound_product(c, [f64::MAX, f64::MAX, 0.5]).is_infinite());
        assert!(bound_product(c, [f64::NAN, 1e-310, 1.0]).is_nan());
    }

    #[test]
    fn gamma_grows_linearly_in_the_unit_roundoff() {
        assert!(gamma64(1) > U64 && gamma64(1) < 1.000_001 * U64);
        assert!(gamma64(7) > 7.0 * U64 && gamma64(7) < 7.000_001 * U64);
        const { assert!(TINY > 0.0 && TINY < 1e-280 && TINY > f64::MIN_POSITIVE) };
        assert_eq!(TINY, 2f64.powi(-960));
    }

    #[test]
    fn a_sign_inside_the_bound_is_not_certified() {
        assert_eq!(sign(1.0, 0.5), Some(1));
        assert_eq!(sign(-1.0, 0.5), Some(-1));
        assert_eq!(sign(0.0, 0.0), None);
        assert_eq!(sign(0.4, 0.5), None);
    }
}

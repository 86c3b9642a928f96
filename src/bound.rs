//! Forward error bounds for the f32 and f64 forms: the machinery behind
//! every form's *certificate*.
//!
//! A certificate re-runs the quantities a form decides on and encloses each
//! true (exact) value in a [`Range`] around the computed one, using the
//! standard model `fl(x ∘ y) = (x ∘ y)(1 + δ)`, `|δ| ≤ u`, plus an absolute
//! underflow slack per operation for results in the subnormal range. When
//! every comparison the form makes is decided the same way for every value
//! in its range, the answer is *certified*: it must equal the exact answer,
//! and a certified disagreement is a bug in the form or in its bound (the
//! campaign and the fuzz targets fail on one).
//!
//! The bounds are written once over the form's precision `F: Real`: `u` is
//! [`Real::UNIT_ROUNDOFF`] (`2^-24` for f32, [`U32`]; `2^-53` for f64) and the
//! underflow slack [`Real::SMALLEST_SUBNORMAL`] ([`UNDERFLOW`] for f32). The
//! `32`-suffixed and un-suffixed functions ([`gamma32`], [`sum_of_products`], …) are the f32
//! instances.
//!
//! Ranges are computed in f64; every f64 result is widened by
//! [`F64_SLACK`] so that the rounding of the bound computation itself can
//! only make a range larger (for an f64 form too: its own roundings are
//! bounded by `γₙ` with `u = 2^-53`, and the slack, `2^-40` relative,
//! covers the few f64 roundings of each bound computation many times over).
//! Non-finite intermediates (overflow) make a quantity uncertain: no bound
//! is claimed past the form's range.

use crate::arith::Real;

/// The unit roundoff of f32, `2^-24`.
pub const U32: f64 = crate::arith::Precision::F32.unit_roundoff();
/// The absolute error one f32 operation can add when its result is
/// subnormal or underflows: half the smallest subnormal, rounded up to it.
pub const UNDERFLOW: f64 = 1.401_298_464_324_817e-45;
/// Relative widening applied to bounds computed in f64.
pub const F64_SLACK: f64 = 1.0 / (1u64 << 40) as f64;

/// `γₙ = n u / (1 − n u)` for f32: the relative error of `n` chained roundings.
pub const fn gamma32(n: u32) -> f64 {
    crate::arith::Precision::F32.gamma(n)
}

/// `γₙ = n u / (1 − n u)` with the unit roundoff `u` of precision `F`.
pub(crate) fn gamma_of<F: Real>(n: u32) -> f64 {
    crate::arith::Precision::of::<F>().gamma(n)
}

/// An enclosure `[lo, hi]` of a true value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

impl Range {
    /// `x ± radius`, with the f64 slack; `None` if `x` or `radius` is not finite.
    pub(crate) fn around(x: f64, radius: f64) -> Option<Range> {
        if !x.is_finite() || !radius.is_finite() {
            return None;
        }
        let r = radius.abs() * (1.0 + F64_SLACK) + x.abs() * F64_SLACK;
        Some(Range {
            lo: x - r,
            hi: x + r,
        })
    }

    /// The exact value `x`.
    pub(crate) fn exact(x: f64) -> Range {
        Range { lo: x, hi: x }
    }

    fn widen(lo: f64, hi: f64) -> Option<Range> {
        let r = Range {
            lo: lo - lo.abs() * F64_SLACK,
            hi: hi + hi.abs() * F64_SLACK,
        };
        (r.lo.is_finite() && r.hi.is_finite()).then_some(r)
    }

    /// The enclosure of every value obtained from one in the range by `n`
    /// more f32 roundings (relative `γₙ`, plus one underflow step each). It
    /// contains the range, so a decision on it holds for the true value
    /// and for the f32 value alike; the absolute step keeps a value that
    /// could underflow to `±0` undecided.
    pub(crate) fn with_rounding(&self, n: u32) -> Range {
        self.with_rounding_of::<f32>(n)
    }

    /// [`Range::with_rounding`] for `n` roundings in precision `F`.
    pub(crate) fn with_rounding_of<F: Real>(&self, n: u32) -> Range {
        let r = self.lo.abs().max(self.hi.abs()) * gamma_of::<F>(n) * (1.0 + F64_SLACK)
            + f64::from(n) * F::SMALLEST_SUBNORMAL;
        Range {
            lo: self.lo - r,
            hi: self.hi + r,
        }
    }

    /// The smallest range holding both.
    pub(crate) fn hull(&self, other: &Range) -> Range {
        Range {
            lo: self.lo.min(other.lo),
            hi: self.hi.max(other.hi),
        }
    }

    /// Whether zero lies in the range.
    pub(crate) fn contains_zero(&self) -> bool {
        self.lo <= 0.0 && self.hi >= 0.0
    }

    /// `self / other`; `None` when `other` may be zero.
    pub(crate) fn div(&self, other: &Range) -> Option<Range> {
        if other.contains_zero() {
            return None;
        }
        let c = [
            self.lo / other.lo,
            self.lo / other.hi,
            self.hi / other.lo,
            self.hi / other.hi,
        ];
        Range::widen(
            c.iter().copied().fold(f64::INFINITY, f64::min),
            c.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    }

    /// `self · other`.
    pub(crate) fn mul(&self, other: &Range) -> Option<Range> {
        let c = [
            self.lo * other.lo,
            self.lo * other.hi,
            self.hi * other.lo,
            self.hi * other.hi,
        ];
        Range::widen(
            c.iter().copied().fold(f64::INFINITY, f64::min),
            c.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    }

    /// `√self`; `None` unless the range is non-negative.
    pub(crate) fn sqrt(&self) -> Option<Range> {
        (self.lo >= 0.0).then(|| Range::widen(self.lo.sqrt(), self.hi.sqrt()))?
    }

    /// `−self`.
    pub(crate) fn neg(&self) -> Range {
        Range {
            lo: -self.hi,
            hi: -self.lo,
        }
    }

    /// `self + other`.
    pub(crate) fn add(&self, other: &Range) -> Option<Range> {
        Range::widen(self.lo + other.lo, self.hi + other.hi)
    }

    /// `self − other`.
    pub(crate) fn sub(&self, other: &Range) -> Option<Range> {
        Range::widen(self.lo - other.hi, self.hi - other.lo)
    }

    /// `true value >= x` decided for the whole range, or `None`.
    pub(crate) fn ge(&self, x: f64) -> Option<bool> {
        if self.lo >= x {
            Some(true)
        } else if self.hi < x {
            Some(false)
        } else {
            None
        }
    }

    /// `tmin <= true value <= tmax` decided for the whole range, or `None`.
    pub(crate) fn within<F: Real>(&self, interval: &crate::geom::IntervalOf<F>) -> Option<bool> {
        let tmax = interval.tmax();
        all(&[
            self.ge(interval.tmin().to_f64()),
            if tmax.is_finite() {
                self.le(tmax.to_f64())
            } else {
                Some(true)
            },
        ])
    }

    /// `true value > x` decided for the whole range (strictly on both
    /// sides: a range touching `x` is undecided), or `None`.
    pub(crate) fn gt(&self, x: f64) -> Option<bool> {
        if self.lo > x {
            Some(true)
        } else if self.hi < x {
            Some(false)
        } else {
            None
        }
    }

    /// `true value <= x` decided for the whole range, or `None`.
    pub(crate) fn le(&self, x: f64) -> Option<bool> {
        if self.hi <= x {
            Some(true)
        } else if self.lo > x {
            Some(false)
        } else {
            None
        }
    }

    /// The sign (`-1`, `0`, `1`) decided for the whole range, or `None`.
    /// A range `[0, 0]` is certainly zero.
    pub(crate) fn sign(&self) -> Option<i8> {
        if self.lo > 0.0 {
            Some(1)
        } else if self.hi < 0.0 {
            Some(-1)
        } else if self.lo == 0.0 && self.hi == 0.0 {
            Some(0)
        } else {
            None
        }
    }
}

/// The enclosure of a value computed in f32 as a sum of products (a
/// determinant, a dot or triple product) whose every term went through at
/// most `roundings` roundings:
/// `|computed − true| ≤ γ(roundings) · permanent + ops · UNDERFLOW`,
/// where `permanent` is the sum of the absolute values of the terms.
pub fn sum_of_products(computed: f32, permanent: f64, roundings: u32, ops: u32) -> Option<Range> {
    sum_of_products_of::<f32>(computed, permanent, roundings, ops)
}

/// [`sum_of_products`] for a value computed in precision `F`.
pub(crate) fn sum_of_products_of<F: Real>(
    computed: F,
    permanent: f64,
    roundings: u32,
    ops: u32,
) -> Option<Range> {
    let u = F::UNIT_ROUNDOFF;
    if permanent == 0.0 && computed == F::ZERO {
        // Every term is a product with an exactly zero factor (a
        // difference is zero only when its operands are equal).
        return Some(Range::exact(0.0));
    }
    if !computed.is_finite()
        || !(permanent * (1.0 + 4.0 * u)).is_finite()
        || permanent * (1.0 + 4.0 * u) > F::MAX.to_f64()
    {
        // A term may have overflowed: no bound.
        return None;
    }
    // The permanent is taken over the computed (rounded) columns; the true
    // columns are within (1 + u) of them per factor, at most three factors.
    let radius = gamma_of::<F>(roundings) * permanent * (1.0 + 4.0 * u)
        + f64::from(ops) * F::SMALLEST_SUBNORMAL;
    Range::around(computed.to_f64(), radius)
}

/// `|u · (v × w)|` expanded into its six terms, in f64: the permanent of
/// the 3×3 determinant with columns `u, v, w`.
pub(crate) fn permanent3(u: [f64; 3], v: [f64; 3], w: [f64; 3]) -> f64 {
    let a = |x: f64| x.abs();
    a(u[0]) * (a(v[1]) * a(w[2]) + a(v[2]) * a(w[1]))
        + a(u[1]) * (a(v[2]) * a(w[0]) + a(v[0]) * a(w[2]))
        + a(u[2]) * (a(v[0]) * a(w[1]) + a(v[1]) * a(w[0]))
}

/// Whether no non-zero partial product `vⱼ wₖ` of the cross product `v × w`
/// lies in (or near) the f32 subnormal range, where an underflow error
/// could be amplified by a later product.
pub fn cross_products_normal(v: [f64; 3], w: [f64; 3]) -> bool {
    cross_products_normal_of::<f32>(v, w)
}

/// [`cross_products_normal`] for the subnormal range of precision `F`.
pub(crate) fn cross_products_normal_of<F: Real>(v: [f64; 3], w: [f64; 3]) -> bool {
    [(1, 2), (2, 0), (0, 1), (2, 1), (0, 2), (1, 0)]
        .iter()
        .all(|&(j, k)| {
            let p = (v[j] * w[k]).abs();
            p == 0.0 || p >= 2.0 * F::SMALLEST_NORMAL
        })
}

/// A 3-vector of f32 as f64.
pub(crate) fn f64x3(v: glam::Vec3) -> [f64; 3] {
    [f64::from(v.x), f64::from(v.y), f64::from(v.z)]
}

/// Combines decided sub-predicates of a conjunction: certainly false if
/// any part is certainly false, certainly true if all are certainly true,
/// otherwise undecided.
pub(crate) fn all(parts: &[Option<bool>]) -> Option<bool> {
    if parts.contains(&Some(false)) {
        Some(false)
    } else if parts.iter().all(|p| *p == Some(true)) {
        Some(true)
    } else {
        None
    }
}

/// An enclosure of a quantity a form computes in precision `F` by a
/// chain of rounded operations, built by evaluating the same chain on
/// [`Range`]s, each operation widened by one rounding of `F`
/// (`Range::with_rounding_of`). By induction it holds both the exact
/// value of the chain (no roundings) and the value the form computes
/// (each of its results is the rounding of an operation on values in the
/// operands' ranges): so a decision that holds for the whole range — a
/// sign, a comparison with `tmin` — is made alike by the form and by exact
/// arithmetic. An operation whose range leaves `[−MAX, MAX]` of `F` (the
/// form may overflow), divides by a range holding zero, or takes the
/// square root of a range reaching below zero has no enclosure (`None`).
/// Multiplication by a power of two (`Rounded::scale`) is exact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rounded<F> {
    /// The enclosure.
    pub range: Range,
    precision: std::marker::PhantomData<F>,
}

impl<F: Real> Rounded<F> {
    /// An exact input.
    pub(crate) fn exact(x: f64) -> Self {
        Rounded {
            range: Range::exact(x),
            precision: std::marker::PhantomData,
        }
    }

    fn step(r: Option<Range>, roundings: u32) -> Option<Self> {
        let r = r?.with_rounding_of::<F>(roundings);
        let max = F::MAX.to_f64();
        (r.lo >= -max && r.hi <= max).then_some(Rounded {
            range: r,
            precision: std::marker::PhantomData,
        })
    }

    /// `fl(self + o)`.
    pub(crate) fn plus(self, o: Self) -> Option<Self> {
        Self::step(self.range.add(&o.range), 1)
    }
    /// `fl(self − o)`.
    pub(crate) fn minus(self, o: Self) -> Option<Self> {
        Self::step(self.range.sub(&o.range), 1)
    }
    /// `fl(self · o)`.
    pub(crate) fn times(self, o: Self) -> Option<Self> {
        Self::step(self.range.mul(&o.range), 1)
    }
    /// `fl(self / o)`.
    pub(crate) fn over(self, o: Self) -> Option<Self> {
        Self::step(self.range.div(&o.range), 1)
    }
    /// `fl(√self)`.
    pub(crate) fn sqrt(self) -> Option<Self> {
        Self::step(self.range.sqrt(), 1)
    }
    /// `−self` (exact).
    pub(crate) fn negated(self) -> Self {
        Rounded {
            range: self.range.neg(),
            precision: std::marker::PhantomData,
        }
    }
    /// `self · k` for a power of two `k` (exact unless it overflows).
    pub(crate) fn scale(self, k: f64) -> Option<Self> {
        let (a, b) = (self.range.lo * k, self.range.hi * k);
        let max = F::MAX.to_f64();
        let r = Range {
            lo: a.min(b),
            hi: a.max(b),
        };
        (r.lo >= -max && r.hi <= max).then_some(Rounded {
            range: r,
            precision: std::marker::PhantomData,
        })
    }
    /// `fl(fl(fl(x₀y₀) + fl(x₁y₁)) + fl(x₂y₂))`: glam's `dot`, in its order.
    pub(crate) fn dot(x: [Self; 3], y: [Self; 3]) -> Option<Self> {
        x[0].times(y[0])?
            .plus(x[1].times(y[1])?)?
            .plus(x[2].times(y[2])?)
    }
    /// The three components of a vector, exact.
    pub(crate) fn exact3(v: [f64; 3]) -> [Self; 3] {
        v.map(Self::exact)
    }
    /// `fl(x − y)` componentwise.
    pub(crate) fn sub3(x: [Self; 3], y: [Self; 3]) -> Option<[Self; 3]> {
        Some([x[0].minus(y[0])?, x[1].minus(y[1])?, x[2].minus(y[2])?])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_decide_only_when_the_boundary_is_outside() {
        let r = Range::around(1.0, 0.5).unwrap();
        assert_eq!(r.ge(0.4), Some(true));
        assert_eq!(r.ge(1.0), None);
        assert_eq!(r.le(0.4), Some(false));
        assert_eq!(Range::exact(0.0).sign(), Some(0));
        assert_eq!(Range::around(0.0, 1e-30).unwrap().sign(), None);
        assert!(
            Range::around(1.0, 1.0)
                .unwrap()
                .div(&Range::around(0.0, 1.0).unwrap())
                .is_none()
        );
    }

    #[test]
    fn overflowing_sums_of_products_have_no_bound() {
        assert!(sum_of_products(f32::INFINITY, 1.0, 3, 3).is_none());
        assert!(sum_of_products(1.0, 1e300, 3, 3).is_none());
        assert!(sum_of_products(1.0, 1.0, 3, 3).is_some());
    }

    #[test]
    fn the_f32_instances_use_the_f32_constants() {
        assert_eq!(<f32 as Real>::UNIT_ROUNDOFF, U32);
        assert_eq!(<f32 as Real>::SMALLEST_SUBNORMAL, UNDERFLOW);
        assert_eq!(<f64 as Real>::UNIT_ROUNDOFF, 2f64.powi(-53));
        for n in 0..40 {
            let nu = f64::from(n) * U32;
            assert_eq!(gamma32(n).to_bits(), (nu / (1.0 - nu)).to_bits());
        }
        assert!(gamma_of::<f64>(3) < gamma32(3) * 1e-8);
    }

    #[test]
    fn all_is_a_three_valued_conjunction() {
        assert_eq!(all(&[Some(true), None, Some(false)]), Some(false));
        assert_eq!(all(&[Some(true), Some(true)]), Some(true));
        assert_eq!(all(&[Some(true), None]), None);
    }
}

//! The floating-point types a form computes in: `f32` and `f64`, with
//! their glam vectors, behind one trait so that a textbook formula is
//! written once and instantiated in either precision.
//!
//! The vector operations delegate to glam's own methods (`Vec3::cross`,
//! `Vec3::dot`, …), which evaluate in the same order for `Vec3` and
//! `DVec3`: an f32 instance of a generic form computes bit for bit what the
//! hand-written f32 form computed before it was made generic, and the
//! certificates' rounding counts (which assume glam's scalar, FMA-free
//! order) keep holding.

use glam::{DVec2, DVec3, Vec2, Vec3};
use std::fmt::{Debug, Display};
use std::ops::{Add, Div, Index, IndexMut, Mul, Neg, Sub};

/// A floating-point precision a form can compute in.
pub trait Real:
    Copy
    + PartialOrd
    + PartialEq
    + Debug
    + Display
    + Default
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The 3-vector of this precision (`Vec3`, `DVec3`).
    type V3: Vec3Like<Self>;
    /// The 2-vector of this precision (`Vec2`, `DVec2`).
    type V2: Vec2Like<Self>;
    /// `"f32"` or `"f64"`, as case files write the precision.
    const NAME: &'static str;
    /// Significand bits, hidden bit included (24, 53).
    const PRECISION: u32;
    /// Zero.
    const ZERO: Self;
    /// One.
    const ONE: Self;
    /// Positive infinity.
    const INFINITY: Self;
    /// Negative infinity.
    const NEG_INFINITY: Self;
    /// The largest finite value.
    const MAX: Self;
    /// The unit roundoff `2^-p` (half the machine epsilon).
    const UNIT_ROUNDOFF: f64;
    /// The smallest positive normal value, as an f64.
    const SMALLEST_NORMAL: f64;
    /// The smallest positive (subnormal) value, as an f64: the largest
    /// absolute error one operation with a subnormal result can make.
    const SMALLEST_SUBNORMAL: f64;
    /// The exact value as an f64 (every f32 is one).
    fn to_f64(self) -> f64;
    /// The value nearest to an f64 (exact for f64; rounded for f32).
    fn from_f64(x: f64) -> Self;
    /// An f32 converted exactly.
    fn from_f32(x: f32) -> Self;
    /// Whether finite.
    fn is_finite(self) -> bool;
    /// Whether NaN.
    fn is_nan(self) -> bool;
    /// `|x|`.
    fn abs(self) -> Self;
    /// IEEE `minNum`: the other operand when one is NaN (as `f32::min`).
    fn min(self, other: Self) -> Self;
    /// IEEE `maxNum`: the other operand when one is NaN (as `f32::max`).
    fn max(self, other: Self) -> Self;
    /// `√x`.
    fn sqrt(self) -> Self;
    /// `atan2(self, x)`.
    fn atan2(self, x: Self) -> Self;
    /// Rounded to the nearest integer, halves away from zero.
    fn round(self) -> Self;
    /// The next representable value towards +∞.
    fn next_up(self) -> Self;
    /// The next representable value towards −∞.
    fn next_down(self) -> Self;
    /// The bits, zero-extended (for exact comparisons and hashing).
    fn to_bits64(self) -> u64;
    /// Whether the sign bit is set (`-0.0` included).
    fn is_sign_negative(self) -> bool;
    /// `2π` in this precision.
    fn tau() -> Self;
    /// The distance from `self` to `other` in units in the last place of
    /// this precision (`+0` and `-0` are one value).
    fn ulps(self, other: Self) -> u64;
    /// The saturating conversion to `i64` (NaN gives 0).
    fn to_i64(self) -> i64;
}

/// A glam 3-vector of a [`Real`] precision.
pub trait Vec3Like<F>:
    Copy
    + PartialEq
    + Debug
    + Default
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<F, Output = Self>
    + Neg<Output = Self>
    + Index<usize, Output = F>
    + IndexMut<usize>
{
    /// The zero vector.
    const ZERO: Self;
    /// `(x, y, z)`.
    fn new(x: F, y: F, z: F) -> Self;
    /// `self × rhs`, glam's order.
    fn cross(self, rhs: Self) -> Self;
    /// `self · rhs`, glam's order (`x·x' + y·y'` first).
    fn dot(self, rhs: Self) -> F;
    /// Per component `|x|`.
    fn abs(self) -> Self;
    /// The largest component.
    fn max_element(self) -> F;
    /// Per component `1/x`.
    fn recip(self) -> Self;
    /// Per component `min` (glam's, NaN-dropping as [`Real::min`]).
    fn min(self, rhs: Self) -> Self;
    /// Per component `max`.
    fn max(self, rhs: Self) -> Self;
    /// Whether every component is finite.
    fn is_finite(self) -> bool;
    /// The components.
    fn to_array(self) -> [F; 3];
}

/// A glam 2-vector of a [`Real`] precision.
pub trait Vec2Like<F>:
    Copy
    + PartialEq
    + Debug
    + Default
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<F, Output = Self>
    + Index<usize, Output = F>
    + IndexMut<usize>
{
    /// `(x, y)`.
    fn new(x: F, y: F) -> Self;
    /// `self · rhs`.
    fn dot(self, rhs: Self) -> F;
    /// `self.x · rhs.y − self.y · rhs.x`, glam's order.
    fn perp_dot(self, rhs: Self) -> F;
    /// The first component.
    fn x(self) -> F;
    /// The second component.
    fn y(self) -> F;
    /// The components.
    fn to_array(self) -> [F; 2];
}

macro_rules! real_impl {
    ($f:ty, $v3:ty, $v2:ty, $name:literal, $p:literal, $bits:ty) => {
        impl Real for $f {
            type V3 = $v3;
            type V2 = $v2;
            const NAME: &'static str = $name;
            const PRECISION: u32 = $p;
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const INFINITY: Self = <$f>::INFINITY;
            const NEG_INFINITY: Self = <$f>::NEG_INFINITY;
            const MAX: Self = <$f>::MAX;
            const UNIT_ROUNDOFF: f64 = <$f>::EPSILON as f64 / 2.0;
            const SMALLEST_NORMAL: f64 = <$f>::MIN_POSITIVE as f64;
            const SMALLEST_SUBNORMAL: f64 = <$f>::from_bits(1) as f64;
            #[inline]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline]
            fn from_f64(x: f64) -> Self {
                x as $f
            }
            #[inline]
            fn from_f32(x: f32) -> Self {
                x as $f
            }
            #[inline]
            fn is_finite(self) -> bool {
                <$f>::is_finite(self)
            }
            #[inline]
            fn is_nan(self) -> bool {
                <$f>::is_nan(self)
            }
            #[inline]
            fn abs(self) -> Self {
                <$f>::abs(self)
            }
            #[inline]
            fn min(self, other: Self) -> Self {
                <$f>::min(self, other)
            }
            #[inline]
            fn max(self, other: Self) -> Self {
                <$f>::max(self, other)
            }
            #[inline]
            fn sqrt(self) -> Self {
                <$f>::sqrt(self)
            }
            #[inline]
            fn atan2(self, x: Self) -> Self {
                <$f>::atan2(self, x)
            }
            #[inline]
            fn round(self) -> Self {
                <$f>::round(self)
            }
            #[inline]
            fn next_up(self) -> Self {
                <$f>::next_up(self)
            }
            #[inline]
            fn next_down(self) -> Self {
                <$f>::next_down(self)
            }
            #[inline]
            fn to_bits64(self) -> u64 {
                self.to_bits() as u64
            }
            #[inline]
            fn is_sign_negative(self) -> bool {
                <$f>::is_sign_negative(self)
            }
            #[inline]
            fn tau() -> Self {
                std::f64::consts::TAU as $f
            }
            fn ulps(self, other: Self) -> u64 {
                const SIGN: $bits = 1 << (<$bits>::BITS - 1);
                let ordered = |x: $f| -> i128 {
                    let b = x.to_bits();
                    if b & SIGN != 0 {
                        -((b & !SIGN) as i128)
                    } else {
                        b as i128
                    }
                };
                ordered(self).abs_diff(ordered(other)) as u64
            }
            #[inline]
            fn to_i64(self) -> i64 {
                self as i64
            }
        }

        impl Vec3Like<$f> for $v3 {
            const ZERO: Self = <$v3>::ZERO;
            #[inline]
            fn new(x: $f, y: $f, z: $f) -> Self {
                <$v3>::new(x, y, z)
            }
            #[inline]
            fn cross(self, rhs: Self) -> Self {
                <$v3>::cross(self, rhs)
            }
            #[inline]
            fn dot(self, rhs: Self) -> $f {
                <$v3>::dot(self, rhs)
            }
            #[inline]
            fn abs(self) -> Self {
                <$v3>::abs(self)
            }
            #[inline]
            fn max_element(self) -> $f {
                <$v3>::max_element(self)
            }
            #[inline]
            fn recip(self) -> Self {
                <$v3>::recip(self)
            }
            #[inline]
            fn min(self, rhs: Self) -> Self {
                <$v3>::min(self, rhs)
            }
            #[inline]
            fn max(self, rhs: Self) -> Self {
                <$v3>::max(self, rhs)
            }
            #[inline]
            fn is_finite(self) -> bool {
                <$v3>::is_finite(self)
            }
            #[inline]
            fn to_array(self) -> [$f; 3] {
                <$v3>::to_array(&self)
            }
        }

        impl Vec2Like<$f> for $v2 {
            #[inline]
            fn new(x: $f, y: $f) -> Self {
                <$v2>::new(x, y)
            }
            #[inline]
            fn dot(self, rhs: Self) -> $f {
                <$v2>::dot(self, rhs)
            }
            #[inline]
            fn perp_dot(self, rhs: Self) -> $f {
                <$v2>::perp_dot(self, rhs)
            }
            #[inline]
            fn x(self) -> $f {
                self.x
            }
            #[inline]
            fn y(self) -> $f {
                self.y
            }
            #[inline]
            fn to_array(self) -> [$f; 2] {
                <$v2>::to_array(&self)
            }
        }
    };
}

real_impl!(f32, Vec3, Vec2, "f32", 24, u32);
real_impl!(f64, DVec3, DVec2, "f64", 53, u64);

/// A 3-vector of any precision as f64 (exact).
#[inline]
pub(crate) fn v3_f64<F: Real>(v: F::V3) -> [f64; 3] {
    [v[0].to_f64(), v[1].to_f64(), v[2].to_f64()]
}

/// A 2-vector of any precision as f64 (exact).
#[inline]
pub(crate) fn v2_f64<F: Real>(v: F::V2) -> [f64; 2] {
    [v[0].to_f64(), v[1].to_f64()]
}

/// An f32 3-vector in precision `F` (exact).
#[inline]
pub(crate) fn v3_from_f32<F: Real>(v: Vec3) -> F::V3 {
    F::V3::new(F::from_f32(v.x), F::from_f32(v.y), F::from_f32(v.z))
}

/// An f32 2-vector in precision `F` (exact).
#[inline]
pub(crate) fn v2_from_f32<F: Real>(v: Vec2) -> F::V2 {
    F::V2::new(F::from_f32(v.x), F::from_f32(v.y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ulps_count_representable_values_in_each_precision() {
        assert_eq!(Real::ulps(1.0f32, 1.0f32.next_up()), 1);
        assert_eq!(Real::ulps(1.0f64, 1.0f64.next_up().next_up()), 2);
        assert_eq!(Real::ulps(-0.0f64, 0.0), 0);
        assert_eq!(Real::ulps(-f32::MIN_POSITIVE, f32::MIN_POSITIVE), 2 << 23);
    }

    #[test]
    fn generic_vector_operations_are_glams_own() {
        let (a, b) = (Vec3::new(0.1, 0.7, -3.3), Vec3::new(1e-3, 5.5, 0.25));
        assert_eq!(Vec3Like::cross(a, b), a.cross(b));
        assert_eq!(Vec3Like::dot(a, b).to_bits(), a.dot(b).to_bits());
        let (c, d) = (v3_from_f32::<f64>(a), v3_from_f32::<f64>(b));
        assert_eq!(Vec3Like::cross(c, d), c.cross(d));
    }
}

//! Lanes: `N` f64 values computed on together, for the batch forms of the
//! robust filters (`query::slab::batch`, `query::triangle::batch`).
//!
//! # What a lane computes
//!
//! Every operation is the scalar IEEE operation applied to each lane, in
//! the same order, so lane `k` of a formula written over [`F64s`] is
//! bit for bit the scalar formula on lane `k`'s inputs: `+ − × /` and
//! `abs` round as the scalar ones do (Rust never contracts `a · b + c`
//! into a fused multiply-add, in either form), and [`F64s::max`] /
//! [`F64s::min`] are the scalar filters' `if a > b { a } else { b }` and
//! `if a < b { a } else { b }` (which is what x86's `maxpd` and `minpd`
//! compute, NaN and signed zeros included). A comparison yields a
//! [`Mask`]; [`F64s::select`] picks per lane. So the generic formulas of
//! the scalar filters (the slab `walk`, the triangle edge functions) are
//! instantiated over `F64s<N>` unchanged.
//!
//! # Why plain arrays, compiled twice, and not a SIMD crate
//!
//! Each operation is a loop over a fixed-size array, which LLVM turns
//! into vector instructions (all `#[inline(always)]`, so a whole filter
//! becomes straight-line vector code). The batch forms compile each
//! kernel twice: once for the target's baseline (SSE2 on x86-64: two
//! f64 lanes per instruction; scalar or `simd128` elsewhere, e.g. the
//! `wasm32` build of the bindings) and once inside a
//! `#[target_feature(enable = "avx2")]` function (four f64 lanes per
//! instruction), chosen at run time by `is_x86_feature_detected!`
//! ([`avx2`]). That is `std::arch`'s runtime detection with no
//! intrinsics: the one `unsafe` is the call of the AVX2 instance after
//! the check. The crates considered: `wide` picks its implementation at
//! *compile* time (`cfg(target_feature)`), so a default x86-64 build gets
//! its SSE2 path and no AVX2 without `-C target-cpu`, which a library
//! cannot ask of its users; `pulp` dispatches at run time but brings its
//! own vector types (the formulas would be written a second time against
//! them, where here the scalar filters' generic code is reused as is) and
//! a dependency tree into every binding's build. Both would buy nothing
//! the arrays do not give here, where the kernels are short, branch-free
//! and element-wise.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// `N` f64 lanes.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(transparent)]
pub struct F64s<const N: usize>(pub [f64; N]);

/// `N` lane conditions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(transparent)]
pub struct Mask<const N: usize>(pub [bool; N]);

impl<const N: usize> F64s<N> {
    /// Every lane `x`.
    #[inline(always)]
    pub fn splat(x: f64) -> Self {
        F64s([x; N])
    }

    /// `f` of each lane.
    #[inline(always)]
    pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let mut out = [0.0; N];
        for k in 0..N {
            out[k] = f(self.0[k]);
        }
        F64s(out)
    }

    /// `f` of each pair of lanes.
    #[inline(always)]
    pub fn zip(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut out = [0.0; N];
        for k in 0..N {
            out[k] = f(self.0[k], other.0[k]);
        }
        F64s(out)
    }

    /// The condition `f` of each pair of lanes.
    #[inline(always)]
    pub fn test(self, other: Self, f: impl Fn(f64, f64) -> bool) -> Mask<N> {
        let mut out = [false; N];
        for k in 0..N {
            out[k] = f(self.0[k], other.0[k]);
        }
        Mask(out)
    }

    /// `|x|`.
    #[inline(always)]
    pub fn abs(self) -> Self {
        self.map(f64::abs)
    }

    /// `if a > b { a } else { b }`, the scalar filters' maximum.
    #[inline(always)]
    pub fn max(self, b: Self) -> Self {
        self.zip(b, |x, y| if x > y { x } else { y })
    }

    /// `if a < b { a } else { b }`, the scalar filters' minimum.
    #[inline(always)]
    pub fn min(self, b: Self) -> Self {
        self.zip(b, |x, y| if x < y { x } else { y })
    }

    /// `a < b`.
    #[inline(always)]
    pub fn lt(self, b: Self) -> Mask<N> {
        self.test(b, |x, y| x < y)
    }

    /// `a > b`.
    #[inline(always)]
    pub fn gt(self, b: Self) -> Mask<N> {
        self.test(b, |x, y| x > y)
    }

    /// `a <= b`.
    #[inline(always)]
    pub fn le(self, b: Self) -> Mask<N> {
        self.test(b, |x, y| x <= y)
    }

    /// `a >= b`.
    #[inline(always)]
    pub fn ge(self, b: Self) -> Mask<N> {
        self.test(b, |x, y| x >= y)
    }

    /// `a == b`.
    #[inline(always)]
    pub fn eq(self, b: Self) -> Mask<N> {
        self.test(b, |x, y| x == y)
    }

    /// `x.is_finite()`.
    #[inline(always)]
    pub fn finite(self) -> Mask<N> {
        self.abs().lt(Self::splat(f64::INFINITY))
    }

    /// `if m { a } else { b }`, per lane.
    #[inline(always)]
    pub fn select(m: Mask<N>, a: Self, b: Self) -> Self {
        let mut out = [0.0; N];
        for k in 0..N {
            out[k] = if m.0[k] { a.0[k] } else { b.0[k] };
        }
        F64s(out)
    }
}

impl<const N: usize> Mask<N> {
    /// Every lane `b`.
    #[inline(always)]
    pub fn splat(b: bool) -> Self {
        Mask([b; N])
    }

    /// Lane `k`'s condition as bit `k`.
    #[inline(always)]
    pub fn bits(self) -> u32 {
        let mut b = 0;
        for k in 0..N {
            b |= u32::from(self.0[k]) << k;
        }
        b
    }

    /// The first `len` lanes.
    #[inline(always)]
    pub fn first(len: usize) -> Self {
        let mut out = [false; N];
        for (k, o) in out.iter_mut().enumerate() {
            *o = k < len;
        }
        Mask(out)
    }
}

macro_rules! lane_op {
    ($trait:ident, $f:ident, $op:tt) => {
        impl<const N: usize> $trait for F64s<N> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, b: Self) -> Self {
                self.zip(b, |x, y| x $op y)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl<const N: usize> Neg for F64s<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.map(|x| -x)
    }
}

impl<const N: usize> BitAnd for Mask<N> {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, b: Self) -> Self {
        let mut out = [false; N];
        for k in 0..N {
            out[k] = self.0[k] & b.0[k];
        }
        Mask(out)
    }
}

impl<const N: usize> BitOr for Mask<N> {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, b: Self) -> Self {
        let mut out = [false; N];
        for k in 0..N {
            out[k] = self.0[k] | b.0[k];
        }
        Mask(out)
    }
}

impl<const N: usize> Not for Mask<N> {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        let mut out = [false; N];
        for k in 0..N {
            out[k] = !self.0[k];
        }
        Mask(out)
    }
}

/// Whether this process may run the AVX2 instances of the batch kernels
/// (x86-64 with AVX2, detected once and cached by the standard library);
/// always false elsewhere.
#[inline(always)]
pub fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_compute_as_the_scalar_operations_nan_and_signed_zeros_included() {
        let a = F64s([1.0, f64::NAN, -0.0, 3.0]);
        let b = F64s([2.0, 1.0, 0.0, f64::NAN]);
        let (mx, mn) = (a.max(b), a.min(b));
        for k in 0..4 {
            let (x, y) = (a.0[k], b.0[k]);
            let smax = if x > y { x } else { y };
            let smin = if x < y { x } else { y };
            assert_eq!(mx.0[k].to_bits(), smax.to_bits(), "{k}");
            assert_eq!(mn.0[k].to_bits(), smin.to_bits(), "{k}");
            assert_eq!((a + b).0[k].to_bits(), (x + y).to_bits());
            assert_eq!((a / b).0[k].to_bits(), (x / y).to_bits());
        }
        assert_eq!(a.lt(b).bits(), 0b0001);
        assert_eq!(a.finite().bits(), 0b1101);
        assert_eq!(Mask::<4>::first(3).bits(), 0b0111);
        assert_eq!(
            F64s::select(Mask([true, false, true, false]), a, b).0[1],
            1.0
        );
    }
}

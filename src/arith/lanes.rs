//! Lanes: `N` f64 values computed on together, for the batch forms of the
//! robust filters (`query::slab::batch`, `query::triangle::batch`).
//!
//! # What a lane computes
//!
//! Every operation of [`Lanes`] is the scalar IEEE operation applied to
//! each lane, so lane `k` of a formula written over lanes is bit for bit
//! the scalar formula on lane `k`'s inputs: `+ − × /` and `abs` round as
//! the scalar ones do (Rust never contracts `a · b + c` into a fused
//! multiply-add, and neither do the intrinsics used), and
//! [`Lanes::max`] / [`Lanes::min`] are the scalar filters'
//! `if a > b { a } else { b }` and `if a < b { a } else { b }` (which is
//! what x86's `maxpd` and `minpd` compute, NaN and signed zeros
//! included). A comparison yields a mask (ordered: false where either is
//! NaN, as in Rust); [`Lanes::select`] picks per lane. So the generic
//! formulas of the scalar filters (the slab `walk`, the triangle edge
//! functions) are instantiated over lanes unchanged.
//!
//! # The instruction sets, and why no SIMD crate
//!
//! The kernels are written once over the [`Lanes`] trait and compiled
//! twice. On x86-64 each batch form calls the instance compiled inside a
//! `#[target_feature(enable = "avx2")]` function, with [`Avx`] lanes (a
//! value is one AVX register for 4 lanes, two for 8; every operation one
//! `std::arch` intrinsic), when [`avx2`] finds the feature at run time
//! (`is_x86_feature_detected!`, cached by the standard library), and the
//! portable [`F64s`] instance otherwise: plain arrays, which LLVM turns
//! into whatever vectors the target has (SSE2 on any x86-64, `simd128`
//! or scalar code on `wasm32`, where the bindings build this crate). The
//! portable arrays alone were not enough on x86-64: LLVM's SLP
//! vectoriser kept half of a kernel scalar (masks moved to general
//! registers, a branch per selection), 15 to 30 ns per query where the
//! intrinsics take 8 to 12. The `unsafe` is confined to [`Avx`]'s
//! operations, sound because the kernels name that type only inside the
//! AVX2-compiled functions, which are called only after detection.
//!
//! The crates considered: `wide` chooses its implementation at *compile*
//! time (`cfg(target_feature)`), so a default x86-64 build, which a
//! library's users make, gets its SSE2 path and never AVX2; `pulp`
//! dispatches at run time but brings its own vector types and
//! abstractions (the scalar filters' generic formulas, instantiated here
//! unchanged over [`Lanes`], would be restated against them) and a
//! dependency into every binding's build, for the twenty-odd operations
//! these kernels use.

// Lane `k` of every operand, written as an indexed loop: the plainest
// statement of a lane-wise operation.
#![allow(clippy::needless_range_loop)]

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// `N` f64 lanes.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(transparent)]
pub struct F64s<const N: usize>(pub [f64; N]);

/// `N` lane conditions, each all ones (true) or all zeros (false), as a
/// vector comparison leaves them, so that they stay in vector registers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(transparent)]
pub struct Mask<const N: usize>([i64; N]);

impl<const N: usize> F64s<N> {
    /// Every lane `x`.
    #[inline(always)]
    pub(crate) fn splat(x: f64) -> Self {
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
    pub(crate) fn zip(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut out = [0.0; N];
        for k in 0..N {
            out[k] = f(self.0[k], other.0[k]);
        }
        F64s(out)
    }

    /// The condition `f` of each pair of lanes.
    #[inline(always)]
    pub(crate) fn test(self, other: Self, f: impl Fn(f64, f64) -> bool) -> Mask<N> {
        let mut out = [0; N];
        for k in 0..N {
            out[k] = -i64::from(f(self.0[k], other.0[k]));
        }
        Mask(out)
    }

    /// `|x|`.
    #[inline(always)]
    pub(crate) fn abs(self) -> Self {
        self.map(f64::abs)
    }

    /// `if a > b { a } else { b }`, the scalar filters' maximum.
    #[inline(always)]
    pub(crate) fn max(self, b: Self) -> Self {
        self.zip(b, |x, y| if x > y { x } else { y })
    }

    /// `if a < b { a } else { b }`, the scalar filters' minimum.
    #[inline(always)]
    pub(crate) fn min(self, b: Self) -> Self {
        self.zip(b, |x, y| if x < y { x } else { y })
    }

    /// `a < b`.
    #[inline(always)]
    pub(crate) fn lt(self, b: Self) -> Mask<N> {
        self.test(b, |x, y| x < y)
    }

    /// `a > b`.
    #[inline(always)]
    pub(crate) fn gt(self, b: Self) -> Mask<N> {
        self.test(b, |x, y| x > y)
    }

    /// `a <= b`.
    #[inline(always)]
    pub(crate) fn le(self, b: Self) -> Mask<N> {
        self.test(b, |x, y| x <= y)
    }

    /// `a >= b`.
    #[inline(always)]
    pub(crate) fn ge(self, b: Self) -> Mask<N> {
        self.test(b, |x, y| x >= y)
    }

    /// `a == b`.
    #[inline(always)]
    pub(crate) fn eq(self, b: Self) -> Mask<N> {
        self.test(b, |x, y| x == y)
    }

    /// `x.is_finite()`.
    #[inline(always)]
    pub fn finite(self) -> Mask<N> {
        self.abs().lt(Self::splat(f64::INFINITY))
    }

    /// `if m { a } else { b }`, per lane.
    #[inline(always)]
    pub(crate) fn select(m: Mask<N>, a: Self, b: Self) -> Self {
        let mut out = [0.0; N];
        for k in 0..N {
            let m = m.0[k] as u64;
            out[k] = f64::from_bits((m & a.0[k].to_bits()) | (!m & b.0[k].to_bits()));
        }
        F64s(out)
    }
}

impl<const N: usize> Mask<N> {
    /// Every lane `b`.
    #[inline(always)]
    pub(crate) fn splat(b: bool) -> Self {
        Mask([-i64::from(b); N])
    }

    /// Lane `k`'s condition.
    #[inline(always)]
    pub fn get(self, k: usize) -> bool {
        self.0[k] != 0
    }

    /// The conditions as booleans.
    #[inline(always)]
    pub fn to_array(self) -> [bool; N] {
        let mut out = [false; N];
        for k in 0..N {
            out[k] = self.0[k] != 0;
        }
        out
    }

    /// Lane `k`'s condition as bit `k`.
    #[inline(always)]
    pub(crate) fn bits(self) -> u32 {
        let mut b = 0;
        for k in 0..N {
            b |= ((self.0[k] as u64 >> 63) as u32) << k;
        }
        b
    }

    /// The first `len` lanes.
    #[inline(always)]
    pub(crate) fn first(len: usize) -> Self {
        let mut out = [0; N];
        for (k, o) in out.iter_mut().enumerate() {
            *o = -i64::from(k < len);
        }
        Mask(out)
    }

    /// The lanes of `bools`.
    #[inline(always)]
    pub(crate) fn from_array(bools: [bool; N]) -> Self {
        let mut out = [0; N];
        for k in 0..N {
            out[k] = -i64::from(bools[k]);
        }
        Mask(out)
    }
}

/// What the batch kernels compute with: `N` f64 lanes, each operation
/// the scalar one per lane (see the module doc). Implemented by the
/// portable [`F64s`] and, on x86-64, by AVX registers ([`Avx`], used only
/// inside functions compiled for AVX2 and called after detecting it).
pub trait Lanes<const N: usize>:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The lanes' conditions.
    type Mask: LaneMask<N>;
    /// Every lane `x`.
    fn splat(x: f64) -> Self;
    /// The lanes of an array.
    fn from_array(a: [f64; N]) -> Self;
    /// The lanes of an array of f32, each held exactly.
    fn from_f32(a: [f32; N]) -> Self;
    /// The lanes as an array.
    fn to_array(self) -> [f64; N];
    /// `|x|`.
    fn abs(self) -> Self;
    /// `if a > b { a } else { b }`.
    fn max(self, b: Self) -> Self;
    /// `if a < b { a } else { b }`.
    fn min(self, b: Self) -> Self;
    /// `a < b`.
    fn lt(self, b: Self) -> Self::Mask;
    /// `a > b`.
    fn gt(self, b: Self) -> Self::Mask;
    /// `a <= b`.
    fn le(self, b: Self) -> Self::Mask;
    /// `a >= b`.
    fn ge(self, b: Self) -> Self::Mask;
    /// `a == b`.
    fn eq(self, b: Self) -> Self::Mask;
    /// `if m { a } else { b }`, per lane.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// `(x as f32) as f64`: each lane rounded to the nearest f32 (ties to
    /// even, `±∞` beyond its range), held exactly.
    fn round_f32(self) -> Self;
    /// `a.to_bits() == b.to_bits()`.
    fn same_bits(self, b: Self) -> Self::Mask;
    /// `x.is_finite()`.
    #[inline(always)]
    fn finite(self) -> Self::Mask {
        self.abs().lt(Self::splat(f64::INFINITY))
    }
}

/// `N` lane conditions.
pub trait LaneMask<const N: usize>:
    Copy + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self>
{
    /// Every lane `b`.
    fn splat(b: bool) -> Self;
    /// The lanes of `bools`.
    fn from_array(bools: [bool; N]) -> Self;
    /// The first `len` lanes.
    fn first(len: usize) -> Self;
    /// Lane `k`'s condition as bit `k`.
    fn bits(self) -> u32;
    /// The conditions as booleans.
    #[inline(always)]
    fn to_array(self) -> [bool; N] {
        let b = self.bits();
        let mut out = [false; N];
        for (k, o) in out.iter_mut().enumerate() {
            *o = b >> k & 1 == 1;
        }
        out
    }
    /// Lane `k`'s condition.
    #[inline(always)]
    fn get(self, k: usize) -> bool {
        self.bits() >> k & 1 == 1
    }
}

impl<const N: usize> Lanes<N> for F64s<N> {
    type Mask = Mask<N>;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        F64s::splat(x)
    }
    #[inline(always)]
    fn from_array(a: [f64; N]) -> Self {
        F64s(a)
    }
    #[inline(always)]
    fn from_f32(a: [f32; N]) -> Self {
        let mut out = [0.0; N];
        for k in 0..N {
            out[k] = f64::from(a[k]);
        }
        F64s(out)
    }
    #[inline(always)]
    fn to_array(self) -> [f64; N] {
        self.0
    }
    #[inline(always)]
    fn abs(self) -> Self {
        F64s::abs(self)
    }
    #[inline(always)]
    fn max(self, b: Self) -> Self {
        F64s::max(self, b)
    }
    #[inline(always)]
    fn min(self, b: Self) -> Self {
        F64s::min(self, b)
    }
    #[inline(always)]
    fn lt(self, b: Self) -> Mask<N> {
        F64s::lt(self, b)
    }
    #[inline(always)]
    fn gt(self, b: Self) -> Mask<N> {
        F64s::gt(self, b)
    }
    #[inline(always)]
    fn le(self, b: Self) -> Mask<N> {
        F64s::le(self, b)
    }
    #[inline(always)]
    fn ge(self, b: Self) -> Mask<N> {
        F64s::ge(self, b)
    }
    #[inline(always)]
    fn eq(self, b: Self) -> Mask<N> {
        F64s::eq(self, b)
    }
    #[inline(always)]
    fn select(m: Mask<N>, a: Self, b: Self) -> Self {
        F64s::select(m, a, b)
    }
    #[inline(always)]
    fn round_f32(self) -> Self {
        self.map(|x| f64::from(x as f32))
    }
    #[inline(always)]
    fn same_bits(self, b: Self) -> Mask<N> {
        let mut out = [0; N];
        for k in 0..N {
            out[k] = -i64::from(self.0[k].to_bits() == b.0[k].to_bits());
        }
        Mask(out)
    }
}

impl<const N: usize> LaneMask<N> for Mask<N> {
    #[inline(always)]
    fn splat(b: bool) -> Self {
        Mask::splat(b)
    }
    #[inline(always)]
    fn from_array(bools: [bool; N]) -> Self {
        Mask::from_array(bools)
    }
    #[inline(always)]
    fn first(len: usize) -> Self {
        Mask::first(len)
    }
    #[inline(always)]
    fn bits(self) -> u32 {
        Mask::bits(self)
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
        let mut out = [0; N];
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
        let mut out = [0; N];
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
        let mut out = [0; N];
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

/// A batch kernel: one computation over `N` lanes, written once over
/// [`Lanes`] and run by [`dispatch`] at the best instruction set.
pub(crate) trait Kernel<const N: usize> {
    /// What the kernel answers.
    type Out;
    /// The kernel over lanes `L` (to be `#[inline(always)]`, so that it
    /// is compiled inside [`dispatch`]'s AVX2 function).
    fn run<L: Lanes<N>>(&self) -> Self::Out;
}

/// `kernel` at the best instruction set this process has: [`Avx`]
/// registers for 4 or 8 lanes where [`avx2`] detects AVX2, else the
/// portable [`F64s`].
#[inline(always)]
pub(crate) fn dispatch<K: Kernel<N>, const N: usize>(kernel: &K) -> K::Out {
    #[cfg(target_arch = "x86_64")]
    if (N == 4 || N == 8) && avx2() {
        #[target_feature(enable = "avx2")]
        fn with_avx2<K: Kernel<N>, const N: usize>(kernel: &K) -> K::Out {
            kernel.run::<Avx<N>>()
        }
        // SAFETY: `avx2()` has just detected AVX2 on this processor, the
        // one feature `with_avx2` (and the `Avx` lanes in it) needs.
        return unsafe { with_avx2(kernel) };
    }
    kernel.run::<F64s<N>>()
}

/// A coordinate of a batch: one value for every lane (`f64`: the shared
/// ray, or the shared box or triangle) or one per lane (`[f64; N]`, or
/// `[f32; N]` held exactly in f64).
pub(crate) trait Spread<const N: usize>: Copy {
    /// The value in every lane.
    fn lanes<L: Lanes<N>>(self) -> L;
    /// Lane `k`'s value.
    fn at(self, k: usize) -> f64;
}

impl<const N: usize> Spread<N> for f64 {
    #[inline(always)]
    fn lanes<L: Lanes<N>>(self) -> L {
        L::splat(self)
    }
    #[inline(always)]
    fn at(self, _: usize) -> f64 {
        self
    }
}

impl<const N: usize> Spread<N> for [f64; N] {
    #[inline(always)]
    fn lanes<L: Lanes<N>>(self) -> L {
        L::from_array(self)
    }
    #[inline(always)]
    fn at(self, k: usize) -> f64 {
        self[k]
    }
}

impl<const N: usize> Spread<N> for [f32; N] {
    #[inline(always)]
    fn lanes<L: Lanes<N>>(self) -> L {
        L::from_f32(self)
    }
    #[inline(always)]
    fn at(self, k: usize) -> f64 {
        f64::from(self[k])
    }
}

/// Lane `k` of each of three coordinates.
#[inline(always)]
pub(crate) fn at3<V: Spread<N>, const N: usize>(v: &[V; 3], k: usize) -> [f64; 3] {
    [v[0].at(k), v[1].at(k), v[2].at(k)]
}

/// The lanes whose bit is set in `bits` (bit `k` lane `k`), in order.
#[inline(always)]
pub(crate) fn set_lanes(mut bits: u32) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (bits != 0).then(|| {
            let k = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            k
        })
    })
}

/// [`certain_round`](super::certain_round) in lanes: the nearest `P` to
/// each lane's exact value, and where it is certain (the same test: the
/// two ends of the widened enclosure round to the same `P`).
#[inline(always)]
pub fn certain_round<P: super::Real, L: Lanes<N>, const N: usize>(
    estimate: L,
    error: L,
) -> ([P; N], L::Mask) {
    let r = error + estimate.abs() * L::splat(2.0 * super::filter::U64);
    let (lo, hi) = (estimate - r, estimate + r);
    // `P::from_f64`, held in f64 (exactly).
    let (lo, hi) = if P::PRECISION == 24 {
        (lo.round_f32(), hi.round_f32())
    } else {
        (lo, hi)
    };
    let ok = lo.same_bits(hi) & r.finite() & lo.finite();
    let lo = lo.to_array();
    let mut out = [P::ZERO; N];
    for k in 0..N {
        out[k] = P::from_f64(lo[k]);
    }
    (out, ok)
}

#[cfg(target_arch = "x86_64")]
pub use avx::{Avx, AvxMask};

/// `N ≤ 8` lanes in one or two AVX registers (`⌈N/4⌉` of them used).
///
/// # Safety of use
///
/// Every operation is an AVX instruction. The kernels use these types
/// only inside functions compiled with `#[target_feature(enable =
/// "avx2")]` that are called after [`avx2`] detected the feature, which
/// is what makes each `unsafe` block below sound; nothing else in the
/// crate names them (the type is public only so that the kernels' generic
/// signatures can).
#[cfg(target_arch = "x86_64")]
mod avx {
    use super::{LaneMask, Lanes};
    use std::arch::x86_64::*;
    use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

    /// `N ≤ 8` f64 lanes in AVX registers.
    #[derive(Clone, Copy)]
    pub struct Avx<const N: usize>([__m256d; 2]);

    /// `N ≤ 8` lane conditions in AVX registers (all ones or all zeros).
    #[derive(Clone, Copy)]
    pub struct AvxMask<const N: usize>([__m256d; 2]);

    /// The registers an `N`-lane value uses.
    const fn registers(n: usize) -> usize {
        n.div_ceil(4)
    }

    macro_rules! each_register {
        ($n:expr, |$r:ident| $body:expr) => {{
            const { assert!($n >= 1 && $n <= 8, "1 to 8 AVX lanes") };
            // SAFETY: the type's doc: AVX is available wherever these
            // values exist.
            let zero = unsafe { _mm256_setzero_pd() };
            let mut out = [zero; 2];
            for $r in 0..registers($n) {
                out[$r] = $body;
            }
            out
        }};
    }

    macro_rules! binary {
        ($trait:ident, $f:ident, $intrinsic:ident) => {
            impl<const N: usize> $trait for Avx<N> {
                type Output = Self;
                #[inline(always)]
                fn $f(self, b: Self) -> Self {
                    // SAFETY: the type's doc.
                    Avx(each_register!(N, |r| unsafe {
                        $intrinsic(self.0[r], b.0[r])
                    }))
                }
            }
        };
    }
    binary!(Add, add, _mm256_add_pd);
    binary!(Sub, sub, _mm256_sub_pd);
    binary!(Mul, mul, _mm256_mul_pd);
    binary!(Div, div, _mm256_div_pd);

    impl<const N: usize> Neg for Avx<N> {
        type Output = Self;
        #[inline(always)]
        fn neg(self) -> Self {
            // SAFETY: the type's doc. Flips the sign bit, as scalar `-x`.
            Avx(each_register!(N, |r| unsafe {
                _mm256_xor_pd(self.0[r], _mm256_set1_pd(-0.0))
            }))
        }
    }

    macro_rules! compare {
        ($f:ident, $imm:ident) => {
            #[inline(always)]
            fn $f(self, b: Self) -> AvxMask<N> {
                // SAFETY: the type's doc. Ordered, quiet: false where
                // either is NaN, as the scalar comparison.
                AvxMask(each_register!(N, |r| unsafe {
                    _mm256_cmp_pd::<{ $imm }>(self.0[r], b.0[r])
                }))
            }
        };
    }

    impl<const N: usize> Lanes<N> for Avx<N> {
        type Mask = AvxMask<N>;
        #[inline(always)]
        fn splat(x: f64) -> Self {
            // SAFETY: the type's doc.
            Avx(each_register!(N, |_r| unsafe { _mm256_set1_pd(x) }))
        }
        #[inline(always)]
        fn from_array(a: [f64; N]) -> Self {
            let mut buf = [0.0; 8];
            buf[..N].copy_from_slice(&a);
            // SAFETY: the type's doc; `buf` holds 8 values, register `r`
            // reads 4 from `4r < 8`.
            Avx(each_register!(N, |r| unsafe {
                _mm256_loadu_pd(buf.as_ptr().add(4 * r))
            }))
        }
        #[inline(always)]
        fn from_f32(a: [f32; N]) -> Self {
            let mut buf = [0.0f32; 8];
            buf[..N].copy_from_slice(&a);
            // SAFETY: the type's doc; `buf` holds 8 values, register `r`
            // reads 4 from `4r < 8`, widened exactly.
            Avx(each_register!(N, |r| unsafe {
                _mm256_cvtps_pd(_mm_loadu_ps(buf.as_ptr().add(4 * r)))
            }))
        }
        #[inline(always)]
        fn to_array(self) -> [f64; N] {
            let mut buf = [0.0; 8];
            for r in 0..registers(N) {
                // SAFETY: the type's doc; 4 values at `4r < 8` in `buf`.
                unsafe { _mm256_storeu_pd(buf.as_mut_ptr().add(4 * r), self.0[r]) };
            }
            let mut out = [0.0; N];
            out.copy_from_slice(&buf[..N]);
            out
        }
        #[inline(always)]
        fn abs(self) -> Self {
            // SAFETY: the type's doc. Clears the sign bit, as `f64::abs`.
            Avx(each_register!(N, |r| unsafe {
                _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0[r])
            }))
        }
        #[inline(always)]
        fn max(self, b: Self) -> Self {
            // SAFETY: the type's doc. `vmaxpd a, b` is `a > b ? a : b`.
            Avx(each_register!(N, |r| unsafe {
                _mm256_max_pd(self.0[r], b.0[r])
            }))
        }
        #[inline(always)]
        fn min(self, b: Self) -> Self {
            // SAFETY: the type's doc. `vminpd a, b` is `a < b ? a : b`.
            Avx(each_register!(N, |r| unsafe {
                _mm256_min_pd(self.0[r], b.0[r])
            }))
        }
        compare!(lt, _CMP_LT_OQ);
        compare!(gt, _CMP_GT_OQ);
        compare!(le, _CMP_LE_OQ);
        compare!(ge, _CMP_GE_OQ);
        compare!(eq, _CMP_EQ_OQ);
        #[inline(always)]
        fn round_f32(self) -> Self {
            // SAFETY: the type's doc. `vcvtpd2ps` rounds as the MXCSR
            // says, to nearest even (Rust never changes it), as `as f32`;
            // `vcvtps2pd` widens exactly.
            Avx(each_register!(N, |r| unsafe {
                _mm256_cvtps_pd(_mm256_cvtpd_ps(self.0[r]))
            }))
        }
        #[inline(always)]
        fn same_bits(self, b: Self) -> AvxMask<N> {
            // SAFETY: the type's doc (AVX2: 64-bit integer equality).
            AvxMask(each_register!(N, |r| unsafe {
                _mm256_castsi256_pd(_mm256_cmpeq_epi64(
                    _mm256_castpd_si256(self.0[r]),
                    _mm256_castpd_si256(b.0[r]),
                ))
            }))
        }
        #[inline(always)]
        fn select(m: AvxMask<N>, a: Self, b: Self) -> Self {
            // SAFETY: the type's doc. Takes `a` where the mask's sign bit
            // is set (all ones), else `b`.
            Avx(each_register!(N, |r| unsafe {
                _mm256_blendv_pd(b.0[r], a.0[r], m.0[r])
            }))
        }
    }

    impl<const N: usize> BitAnd for AvxMask<N> {
        type Output = Self;
        #[inline(always)]
        fn bitand(self, b: Self) -> Self {
            // SAFETY: the type's doc.
            AvxMask(each_register!(N, |r| unsafe {
                _mm256_and_pd(self.0[r], b.0[r])
            }))
        }
    }

    impl<const N: usize> BitOr for AvxMask<N> {
        type Output = Self;
        #[inline(always)]
        fn bitor(self, b: Self) -> Self {
            // SAFETY: the type's doc.
            AvxMask(each_register!(N, |r| unsafe {
                _mm256_or_pd(self.0[r], b.0[r])
            }))
        }
    }

    impl<const N: usize> Not for AvxMask<N> {
        type Output = Self;
        #[inline(always)]
        fn not(self) -> Self {
            // SAFETY: the type's doc. All ones xor each lane.
            AvxMask(each_register!(N, |r| unsafe {
                _mm256_xor_pd(self.0[r], _mm256_castsi256_pd(_mm256_set1_epi64x(-1)))
            }))
        }
    }

    impl<const N: usize> LaneMask<N> for AvxMask<N> {
        #[inline(always)]
        fn splat(b: bool) -> Self {
            let x = -i64::from(b);
            // SAFETY: the type's doc.
            AvxMask(each_register!(N, |_r| unsafe {
                _mm256_castsi256_pd(_mm256_set1_epi64x(x))
            }))
        }
        #[inline(always)]
        fn from_array(bools: [bool; N]) -> Self {
            let mut buf = [0i64; 8];
            for k in 0..N {
                buf[k] = -i64::from(bools[k]);
            }
            // SAFETY: the type's doc; 4 values at `4r < 8` in `buf`.
            AvxMask(each_register!(N, |r| unsafe {
                _mm256_castsi256_pd(_mm256_loadu_si256(buf.as_ptr().add(4 * r).cast()))
            }))
        }
        #[inline(always)]
        fn first(len: usize) -> Self {
            // Lane k is taken where len > k: one comparison a register.
            let len = len.min(N) as i64;
            // SAFETY: the type's doc.
            AvxMask(each_register!(N, |r| unsafe {
                let k = 4 * r as i64;
                let lanes = _mm256_setr_epi64x(k, k + 1, k + 2, k + 3);
                _mm256_castsi256_pd(_mm256_cmpgt_epi64(_mm256_set1_epi64x(len), lanes))
            }))
        }
        #[inline(always)]
        fn bits(self) -> u32 {
            let mut b = 0u32;
            for r in 0..registers(N) {
                // SAFETY: the type's doc.
                b |= (unsafe { _mm256_movemask_pd(self.0[r]) } as u32) << (4 * r);
            }
            b & (u32::MAX >> (32 - N))
        }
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
            F64s::select(Mask::from_array([true, false, true, false]), a, b).0[1],
            1.0
        );
    }

    /// The masks of the first `len` lanes, at the instruction set
    /// `dispatch` picks.
    struct First(usize);
    impl<const N: usize> Kernel<N> for First {
        type Out = u32;
        #[inline(always)]
        fn run<L: Lanes<N>>(&self) -> u32 {
            L::Mask::first(self.0).bits()
        }
    }

    /// f32 lanes widened, at the instruction set `dispatch` picks.
    struct Widen([f32; 8]);
    impl<const N: usize> Kernel<N> for Widen {
        type Out = [f64; N];
        #[inline(always)]
        fn run<L: Lanes<N>>(&self) -> [f64; N] {
            L::from_f32(std::array::from_fn(|k| self.0[k])).to_array()
        }
    }

    #[test]
    fn f32_lanes_widen_exactly_at_every_instruction_set() {
        let x = [
            1.5,
            -0.0,
            f32::MAX,
            f32::from_bits(1),
            f32::INFINITY,
            0.1,
            -3.25,
            f32::MIN,
        ];
        let widened = x.map(f64::from);
        assert_eq!(
            dispatch::<Widen, 8>(&Widen(x)).map(f64::to_bits),
            widened.map(f64::to_bits)
        );
        let four: [f64; 4] = dispatch::<Widen, 4>(&Widen(x));
        assert_eq!(
            four.map(f64::to_bits),
            std::array::from_fn(|k| widened[k].to_bits())
        );
    }

    #[test]
    fn the_first_lanes_mask_is_the_same_at_every_instruction_set() {
        for len in 0..=10 {
            assert_eq!(
                dispatch::<First, 4>(&First(len)),
                Mask::<4>::first(len).bits()
            );
            assert_eq!(
                dispatch::<First, 8>(&First(len)),
                Mask::<8>::first(len).bits()
            );
            assert_eq!(Mask::<8>::first(len).bits(), (1u32 << len.min(8)) - 1);
        }
    }
}

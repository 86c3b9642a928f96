//! Number types: the floating-point precisions forms compute in, and the
//! fast exact arithmetic of the robust forms.
//!
//! # Two kinds of number, each written against once
//!
//! * [`Real`] (`f32`, `f64`): the precision of an f32 or f64 *form*. A
//!   textbook form is written once over `F: Real` and instantiated in both
//!   precisions; the f32 instance computes exactly what the slides write.
//! * [`Int`] (`i128`, [`Wide<L>`]): the exact stage of a *robust* form. An
//!   exact formula (an edge function, a determinant, an orientation) is
//!   written once over `N: Int` and instantiated at the narrowest width
//!   its bit bound allows (`with_width!` in `arith::scaled`).
//!
//! # Why integers over a common exponent, not floating-point expansions
//!
//! Every quantity a test decides on is a polynomial of low degree in its
//! inputs. Shewchuk's expansions (two-sum, two-product) represent such
//! values exactly as sums of f64 components, but their length grows with
//! every product (a 3×3 determinant of differences needs up to 192
//! components before compression), which forces either heap buffers or
//! hand-written fixed-size code for each predicate, and their
//! `two_product` needs FMA (absent from the x86-64 baseline) or Dekker's
//! 17-flop split. With f32 (or f64) inputs there is a simpler exact
//! representation: scaled by the query's smallest exponent, every
//! coordinate is an integer ([`Scaled`]), and a degree-`d` polynomial of
//! `w`-bit integers with `T` terms is an integer below `T · 2^(d(w+1))`.
//! Fixed-width two's-complement arithmetic at that width is exact, costs
//! a known number of machine multiplications, allocates nothing, and is
//! generic over the width. A query spread over a few binades (the
//! overwhelmingly common case, and the exact zeros of rays through
//! vertices and edges) has `w ≤ 40`, where a degree-3 determinant fits
//! `i128`: a handful of 64×64→128-bit multiplications. The extremes of the
//! f32 range (`w ≤ 277`, subnormals included) need `Wide<16>`, still
//! exact, at a cost that grows with the width; f64 inputs over the whole
//! f64 range (`w ≤ 2098`: `1e-300` beside `1e300`, subnormals beside
//! `f64::MAX`) up to `Wide<168>`, the widths derived in
//! [`scaled`](scaled#the-widths-over-the-whole-f64-range).
//!
//! # Underflow and overflow
//!
//! Nothing in the exact stage depends on whether a value is representable
//! as a float: integers hold every quantity, and the ray parameter is
//! compared (`ratio_cmp`) and rounded (`ratio_round`) as the exact
//! ratio, so a hit whose `t` rounds to 0, to a subnormal or to infinity is
//! decided as any other. The f64 filters in front of the exact stages
//! evaluate f64 inputs in f64, where both can happen: each bound carries an
//! absolute [`filter::TINY`] per operation for underflow (a quotient or a
//! product that underflows is off by up to half the least subnormal, not
//! by a relative `u`); a reciprocal that is subnormal, which a later
//! product would scale up, has no relative bound at all, so there the
//! filter declines, as it does for a non-finite value or bound, and the
//! exact stage decides.
//!
//! The error-free transformations that matter are thus: (1) the exact
//! split of a float into odd integer significand and exponent
//! ([`scaled::split`]); (2) integer `+ − ×`, exact below the stated bit
//! bound; (3) the exact comparison of a ratio `num/den` with a float
//! `m · 2^e` as the sign of `num − m·den·2^e` (`Ratio::cmp_float`),
//! which is all that correct rounding needs (`Ratio::round`).
//!
//! # Adaptive evaluation
//!
//! A robust form evaluates in f64 first, with an error bound per quantity
//! ([`filter`]); only the decisions the bound cannot make go to the exact
//! stage. A filter never certifies an exact zero, so rays through vertices
//! and edges always take the exact stage: for them it is a few dozen
//! integer multiplications, tens of nanoseconds.
//!
//! The rug (GMP) implementations of each test stay as the independent
//! reference oracle: different formulas over a different arithmetic,
//! cross-checked against the fast exact forms in the tests, the fuzz
//! targets and the campaign.

pub mod filter;
pub mod fraction;
pub mod lanes;
pub mod precision;
pub mod real;
pub mod root;
pub mod round;
pub mod scaled;
pub mod vec;
pub mod wide;

pub use fraction::Fraction;
pub use precision::Precision;
pub use real::{Real, Vec2Like, Vec3Like};
pub use round::{Ratio, certain_round, round_search};
pub use scaled::{Scale, Scaled, split};
pub use wide::{Int, MAX_LIMBS, Wide};

/// The exact ratio `num / den` of two exact-stage integers, with its
/// magnitudes held on the stack up to [`MAX_LIMBS`] limbs (every type up to
/// `Wide<32>`), on the heap beyond (f64 inputs spread over more than about
/// a thousand binades, only), ready to compare or round.
pub struct IntRatio {
    negative: bool,
    num: [u64; MAX_LIMBS],
    nl: usize,
    den: [u64; MAX_LIMBS],
    dl: usize,
    /// `|num|` then `|den|`, `N::LIMBS` each, when wider than the stack
    /// arrays (empty, and unallocated, otherwise).
    wide: Vec<u64>,
}

impl IntRatio {
    /// `num / den`; `den` must not be zero.
    #[inline]
    pub fn new<N: Int>(num: N, den: N) -> IntRatio {
        let mut r = IntRatio {
            negative: (num.signum() < 0) != (den.signum() < 0),
            num: [0; MAX_LIMBS],
            nl: 0,
            den: [0; MAX_LIMBS],
            dl: 0,
            wide: Vec::new(),
        };
        if N::LIMBS <= MAX_LIMBS {
            r.nl = num.magnitude(&mut r.num).max(1);
            r.dl = den.magnitude(&mut r.den).max(1);
        } else {
            r.wide = vec![0; 2 * N::LIMBS];
            let (a, b) = r.wide.split_at_mut(N::LIMBS);
            r.nl = num.magnitude(a).max(1);
            r.dl = den.magnitude(b).max(1);
        }
        r
    }

    /// The borrowed [`Ratio`].
    #[inline]
    pub(crate) fn ratio(&self) -> Ratio<'_> {
        let (num, den) = if self.wide.is_empty() {
            (&self.num[..self.nl], &self.den[..self.dl])
        } else {
            let (a, b) = self.wide.split_at(self.wide.len() / 2);
            (&a[..self.nl], &b[..self.dl])
        };
        Ratio {
            negative: self.negative,
            num,
            den,
        }
    }
}

/// An f64 estimate of `num / den` and a bound on its error, or `None` when
/// the estimate would leave the f64 range. The relative error is below
/// `2^-51`: each operand's approximation within `2^-52`, the division
/// correctly rounded, the scaling exact.
#[inline]
fn estimate<N: Int>(num: N, den: N) -> Option<(f64, f64)> {
    let (fnum, enum_) = num.approx();
    if fnum == 0.0 {
        return Some((0.0, 0.0));
    }
    let (fden, eden) = den.approx();
    let e = enum_ - eden;
    if !(-1000..=1000).contains(&e) {
        return None;
    }
    let t = fnum / fden * wide::pow2(e);
    Some((t, t.abs() * (4.0 * filter::U64)))
}

/// Compares `num / den` (`den ≠ 0`) with the float `x` (finite or ±∞), exactly:
/// signs first, an f64 estimate when it is conclusive, exact limbs
/// ([`Ratio::cmp_float`]) only when the ratio is within an estimate's
/// error of `x`.
#[inline]
pub(crate) fn ratio_cmp<N: Int>(num: N, den: N, x: f64) -> std::cmp::Ordering {
    use std::cmp::Ordering;
    let s = num.signum() * den.signum();
    let sx: i8 = if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    };
    if s != sx || s == 0 {
        return s.cmp(&sx);
    }
    if x.is_infinite() {
        return if x > 0.0 {
            Ordering::Less
        } else {
            Ordering::Greater
        };
    }
    if let Some((t, err)) = estimate(num, den) {
        if t - err > x {
            return Ordering::Greater;
        }
        if t + err < x {
            return Ordering::Less;
        }
    }
    IntRatio::new(num, den).ratio().cmp_float(x)
}

/// The float of precision `P` nearest to `num / den` (`den ≠ 0`), ties to
/// even: the f64 estimate when every value within its error rounds alike
/// ([`certain_round`]), else the exact search of [`Ratio::round`].
#[inline]
pub(crate) fn ratio_round<N: Int, P: Real>(num: N, den: N) -> P {
    if num.is_zero() {
        return P::ZERO;
    }
    if let Some((t, err)) = estimate(num, den)
        && let Some(r) = certain_round::<P>(t, err)
    {
        return r;
    }
    IntRatio::new(num, den).ratio().round::<P>()
}

//! The robust slab test in batches: one ray against `N` boxes (a BVH
//! node's children, [`boxes`]), `N` rays against one box (a packet,
//! [`packet`]), or `N` independent queries ([`each`]), each lane's
//! verdict, `tnear`, `tfar` and location those of the scalar
//! [`robust_query`](super::robust_query), bit for bit.
//!
//! # How
//!
//! The filter is the scalar one's slab `walk` over lanes
//! ([`Lanes`], structure of arrays): per axis the same `t = (X − R) · (1/D)`,
//! the same enclosure `t ± 3.01 u |t|` (the bound of the scalar
//! robust form's slab ends), the same later-entry and earlier-exit selections and the same
//! closing tests, computed for all lanes at once with no branch. What the
//! scalar filter decides per axis by a branch is a lane mask here:
//!
//! * a parallel axis (`D_i = 0`) with `R_i` outside the slab makes its
//!   lane a miss (an exact fact: the scalar filter returns that miss, or
//!   its exact stage does);
//! * a parallel axis inside the slab contributes the placeholders
//!   `−∞`, `+∞`, which the running maximum and minimum leave as they are
//!   (the scalar walk skips the axis);
//! * an end without a relative bound (a subnormal `1/D`, a non-finite
//!   end: f64 inputs only) sends the lane to the exact stage.
//!
//! A lane the filter leaves undecided (an entry or exit within its
//! enclosure of another end, or a `t` it cannot round with certainty) is
//! decided by the scalar exact stage on that lane alone, the same code
//! the scalar form runs. The batch filter never decides a lane the scalar
//! filter does not, nor differently: both decide only what their
//! enclosures prove, so each answer is the exact verdict with `t`
//! correctly rounded, which is unique. The tests in this module check
//! that against the scalar form on the generators' classes and on random
//! f64 inputs across the binades.
//!
//! # SIMD
//!
//! See [`crate::arith::lanes`]: the kernel is compiled for the target's
//! baseline and, on x86-64, a second time with AVX2 (four f64 lanes per
//! instruction), chosen at run time. `N = 4` is one AVX2 register per
//! value, `N = 8` two.

use super::robust::{Coords, location_of, undecided};
use super::walk::{Axis, Slabs, walk};
use super::{Input, InputOf};
use crate::arith::Real;
use crate::arith::lanes::{
    Kernel, LaneMask, Lanes, Spread, at3, certain_round, dispatch, set_lanes,
};
use std::marker::PhantomData;

/// A ray prepared for batches of boxes: `R`, `D`, `1/D` (computed once,
/// as the scalar filter computes it per query) and the interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxRay {
    origin: [f64; 3],
    dir: [f64; 3],
    inv: [f64; 3],
    tmin: f64,
    tmax: f64,
}

impl BoxRay {
    /// The ray from `origin` along `dir` over `[tmin, tmax]`, as in
    /// [`Coords`] (`tmin` finite, `tmax` finite or `+∞`).
    #[inline]
    pub fn new(origin: [f64; 3], dir: [f64; 3], tmin: f64, tmax: f64) -> BoxRay {
        BoxRay {
            origin,
            dir,
            inv: dir.map(|d| 1.0 / d),
            tmin,
            tmax,
        }
    }

    /// The ray and interval of a slab input of any precision.
    #[inline]
    pub fn of<F: Real>(input: &InputOf<F>) -> BoxRay {
        let q = Coords::of(input);
        BoxRay::new(q.origin, q.dir, q.tmin, q.tmax)
    }

    /// The same ray over another interval (a traversal's shrinking
    /// `tmax`).
    #[inline]
    pub fn with_interval(self, tmin: f64, tmax: f64) -> BoxRay {
        BoxRay { tmin, tmax, ..self }
    }
}

/// Up to `N` boxes in structure-of-arrays layout: `min[axis][lane]`,
/// `max[axis][lane]`. Lanes from [`Boxes::len`] on repeat the last box
/// and are reported as misses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Boxes<const N: usize> {
    /// The lower corners, by axis then lane.
    pub min: [[f64; N]; 3],
    /// The upper corners, by axis then lane.
    pub max: [[f64; N]; 3],
    len: usize,
}

impl<const N: usize> Boxes<N> {
    /// The boxes `(min, max)`, at least one and at most `N`.
    ///
    /// # Panics
    ///
    /// If `boxes` is empty or longer than `N`.
    pub fn new(boxes: &[([f64; 3], [f64; 3])]) -> Boxes<N> {
        assert!(
            !boxes.is_empty() && boxes.len() <= N,
            "1 to {N} boxes, not {}",
            boxes.len()
        );
        let mut b = Boxes {
            min: [[0.0; N]; 3],
            max: [[0.0; N]; 3],
            len: boxes.len(),
        };
        for k in 0..N {
            let (lo, hi) = boxes[k.min(boxes.len() - 1)];
            for i in 0..3 {
                b.min[i][k] = lo[i];
                b.max[i][k] = hi[i];
            }
        }
        b
    }

    /// The boxes of some f32 slab inputs (their rays are not read).
    pub fn of_inputs(inputs: &[Input]) -> Boxes<N> {
        let corners: Vec<([f64; 3], [f64; 3])> = inputs
            .iter()
            .map(|i| {
                let q = Coords::of(i);
                (q.min, q.max)
            })
            .collect();
        Boxes::new(&corners)
    }

    /// How many lanes hold boxes.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no lane holds a box (never: [`Boxes::new`] takes at least one).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// Up to `N` rays in structure-of-arrays layout, each with its interval
/// (`1/D` computed once). Lanes from [`Rays::len`] on repeat the last ray
/// and are reported as misses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rays<const N: usize> {
    origin: [[f64; N]; 3],
    dir: [[f64; N]; 3],
    inv: [[f64; N]; 3],
    tmin: [f64; N],
    tmax: [f64; N],
    len: usize,
}

impl<const N: usize> Rays<N> {
    /// The rays `(origin, dir, tmin, tmax)`, at least one and at most `N`.
    ///
    /// # Panics
    ///
    /// If `rays` is empty or longer than `N`.
    pub fn new(rays: &[([f64; 3], [f64; 3], f64, f64)]) -> Rays<N> {
        assert!(
            !rays.is_empty() && rays.len() <= N,
            "1 to {N} rays, not {}",
            rays.len()
        );
        let mut r = Rays {
            origin: [[0.0; N]; 3],
            dir: [[0.0; N]; 3],
            inv: [[0.0; N]; 3],
            tmin: [0.0; N],
            tmax: [0.0; N],
            len: rays.len(),
        };
        for k in 0..N {
            let (o, d, tmin, tmax) = rays[k.min(rays.len() - 1)];
            for i in 0..3 {
                r.origin[i][k] = o[i];
                r.dir[i][k] = d[i];
                r.inv[i][k] = 1.0 / d[i];
            }
            r.tmin[k] = tmin;
            r.tmax[k] = tmax;
        }
        r
    }

    /// The rays and intervals of some slab inputs (their boxes are not
    /// read).
    pub fn of_inputs<F: Real>(inputs: &[InputOf<F>]) -> Rays<N> {
        let rays: Vec<_> = inputs
            .iter()
            .map(|i| {
                let q = Coords::of(i);
                (q.origin, q.dir, q.tmin, q.tmax)
            })
            .collect();
        Rays::new(&rays)
    }

    /// How many lanes hold rays.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no lane holds a ray (never: [`Rays::new`] takes at least one).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

pub use crate::query::batch::Hits;

/// What a kernel reads: per axis `R`, `D`, `1/D` and the interval
/// (`R = f64`: one ray for every lane; `[f64; N]`: one per lane), the box
/// (`B` alike), and how many lanes hold queries; `P` the precision the
/// verdicts round to.
struct Batch<'a, P, R, B, const N: usize> {
    origin: &'a [R; 3],
    dir: &'a [R; 3],
    inv: &'a [R; 3],
    tmin: R,
    tmax: R,
    min: &'a [B; 3],
    max: &'a [B; 3],
    len: usize,
    precision: PhantomData<P>,
}

impl<P, R: Spread<N>, B: Spread<N>, const N: usize> Batch<'_, P, R, B, N> {
    /// Lane `k` as a scalar query, for the exact stage.
    fn coords(&self, k: usize) -> Coords {
        Coords {
            origin: at3(self.origin, k),
            dir: at3(self.dir, k),
            min: at3(self.min, k),
            max: at3(self.max, k),
            tmin: self.tmin.at(k),
            tmax: self.tmax.at(k),
        }
    }
}

impl<P: Real, R: Spread<N>, B: Spread<N>, const N: usize> Kernel<N> for Batch<'_, P, R, B, N> {
    type Out = Hits<P, N>;
    #[inline(always)]
    fn run<L: Lanes<N>>(&self) -> Hits<P, N> {
        kernel::<P, R, B, L, N>(self)
    }
}

impl BoxRay {
    /// This ray against some boxes.
    #[inline(always)]
    fn against<'a, P, B, const N: usize>(
        &'a self,
        min: &'a [B; 3],
        max: &'a [B; 3],
        len: usize,
    ) -> Batch<'a, P, f64, B, N> {
        Batch {
            origin: &self.origin,
            dir: &self.dir,
            inv: &self.inv,
            tmin: self.tmin,
            tmax: self.tmax,
            min,
            max,
            len,
            precision: PhantomData,
        }
    }
}

impl<const N: usize> Rays<N> {
    /// These rays against some boxes (at most `len` lanes).
    #[inline(always)]
    fn against<'a, P, B>(
        &'a self,
        min: &'a [B; 3],
        max: &'a [B; 3],
        len: usize,
    ) -> Batch<'a, P, [f64; N], B, N> {
        Batch {
            origin: &self.origin,
            dir: &self.dir,
            inv: &self.inv,
            tmin: self.tmin,
            tmax: self.tmax,
            min,
            max,
            len: len.min(self.len),
            precision: PhantomData,
        }
    }
}

/// A slab end in lanes: the f64 value and its enclosure (the scalar
/// filter's `Est`).
#[derive(Clone, Copy)]
struct Est<L> {
    lo: L,
    t: L,
    hi: L,
}

impl<L: Copy> Est<L> {
    #[inline(always)]
    fn known(t: L) -> Est<L> {
        Est { lo: t, t, hi: t }
    }

    #[inline(always)]
    fn select<const N: usize>(m: L::Mask, a: Est<L>, b: Est<L>) -> Est<L>
    where
        L: Lanes<N>,
    {
        Est {
            lo: L::select(m, a.lo, b.lo),
            t: L::select(m, a.t, b.t),
            hi: L::select(m, a.hi, b.hi),
        }
    }
}

/// The scalar filter's `filter_err` in lanes (the same expression).
#[inline(always)]
fn filter_err_lanes<L: Lanes<N>, const N: usize>(t: L) -> L {
    use crate::arith::filter::{SLACK, TINY, U64};
    L::splat(3.0 * U64 * SLACK) * t.abs() + L::splat(TINY)
}

/// The filter as an instance of the slab [`walk`] over lanes: the scalar
/// `Filtering`, its branches turned into masks (see the module doc).
struct Filtering<'s, S, L: Lanes<N>, const N: usize> {
    s: &'s S,
    en: [Est<L>; 3],
    ex: [Est<L>; 3],
    outside: L::Mask,
    defer: L::Mask,
    on_parallel: [L::Mask; 3],
}

impl<P, R: Spread<N>, B: Spread<N>, L: Lanes<N>, const N: usize> Slabs
    for Filtering<'_, Batch<'_, P, R, B, N>, L, N>
{
    type End = Est<L>;
    type Stop = std::convert::Infallible;
    #[inline(always)]
    fn axis(&mut self, i: usize) -> Result<Axis<Est<L>>, Self::Stop> {
        let s = self.s;
        let (o, d, inv): (L, L, L) = (s.origin[i].lanes(), s.dir[i].lanes(), s.inv[i].lanes());
        let (lo, hi): (L, L) = (s.min[i].lanes(), s.max[i].lanes());
        let parallel = d.eq(L::splat(0.0));
        let (t1, t2) = ((lo - o) * inv, (hi - o) * inv);
        let unbounded = inv.abs().lt(L::splat(f64::MIN_POSITIVE)) | !(t1 - t2).finite();
        let est = |t: L| {
            let e = filter_err_lanes::<L, N>(t);
            Est {
                lo: t - e,
                t,
                hi: t + e,
            }
        };
        let (a, b) = (est(t1), est(t2));
        let ordered = t1.lt(t2);
        let (mut entry, mut exit) = (Est::select(ordered, a, b), Est::select(ordered, b, a));
        if parallel.bits() == 0 {
            // No lane parallel to this slab (the common case, and for one
            // ray all lanes or none): the masks below are all false.
            self.defer = self.defer | unbounded;
        } else {
            self.outside = self.outside | (parallel & (o.lt(lo) | o.gt(hi)));
            self.on_parallel[i] = parallel & (o.eq(lo) | o.eq(hi));
            self.defer = self.defer | (!parallel & unbounded);
            entry = Est::select(parallel, Est::known(L::splat(f64::NEG_INFINITY)), entry);
            exit = Est::select(parallel, Est::known(L::splat(f64::INFINITY)), exit);
        }
        self.en[i] = entry;
        self.ex[i] = exit;
        Ok(Axis::Ends(entry, exit))
    }
    #[inline(always)]
    fn later(&mut self, a: Est<L>, b: Est<L>) -> Est<L> {
        Est {
            lo: a.lo.max(b.lo),
            t: a.t.max(b.t),
            hi: a.hi.max(b.hi),
        }
    }
    #[inline(always)]
    fn earlier(&mut self, a: Est<L>, b: Est<L>) -> Est<L> {
        Est {
            lo: a.lo.min(b.lo),
            t: a.t.min(b.t),
            hi: a.hi.min(b.hi),
        }
    }
}

/// `1.0` where `m`, else `0.0`.
#[inline(always)]
fn count<L: Lanes<N>, const N: usize>(m: L::Mask) -> L {
    L::select(m, L::splat(1.0), L::splat(0.0))
}

/// The batch filter and, for its undecided lanes, the scalar exact stage.
#[inline(always)]
fn kernel<P: Real, R: Spread<N>, B: Spread<N>, L: Lanes<N>, const N: usize>(
    s: &Batch<'_, P, R, B, N>,
) -> Hits<P, N> {
    const { assert!(N >= 1 && N <= 32, "1 to 32 lanes") };
    let placeholder = Est::known(L::splat(0.0));
    let none = L::Mask::splat(false);
    let mut f = Filtering {
        s,
        en: [placeholder; 3],
        ex: [placeholder; 3],
        outside: none,
        defer: none,
        on_parallel: [none; 3],
    };
    let (tmin, tmax): (L, L) = (s.tmin.lanes(), s.tmax.lanes());
    let (near, far) = match walk(&mut f, Est::known(tmin), Est::known(tmax)) {
        Ok(Some(ends)) => ends,
        Ok(None) => unreachable!("a lane's parallel miss is a mask, not a stop"),
        Err(never) => match never {},
    };
    let Filtering {
        en,
        ex,
        outside,
        defer,
        on_parallel,
        ..
    } = f;
    let active = L::Mask::first(s.len);
    let apart = near.lo.gt(far.hi);
    let miss = outside | (!defer & apart);
    if (!miss & !defer & active).bits() == 0 {
        // Every lane a certain miss or left to the exact stage (the
        // common case of a ray passing a node's children by): nothing
        // else to decide.
        let mut out = Hits::misses();
        settle(&mut out, s, (active & !miss).bits());
        return out;
    }
    // As the scalar filter: a certain hit whose entry and exit are each
    // reached by exactly one candidate's enclosure.
    let c = count::<L, N>;
    let reach_near = c(tmin.ge(near.lo))
        + c(en[0].hi.ge(near.lo))
        + c(en[1].hi.ge(near.lo))
        + c(en[2].hi.ge(near.lo));
    let reach_far = c(tmax.le(far.hi))
        + c(ex[0].lo.le(far.hi))
        + c(ex[1].lo.le(far.hi))
        + c(ex[2].lo.le(far.hi));
    let one = L::splat(1.0);
    let near_param = tmin.ge(near.lo);
    let far_param = tmax.le(far.hi);
    let (tn, tn_ok) = certain_round::<P, L, N>(near.t, filter_err_lanes::<L, N>(near.t));
    let (tf, tf_ok) = certain_round::<P, L, N>(far.t, filter_err_lanes::<L, N>(far.t));
    let certain = !defer
        & !apart
        & !near.hi.ge(far.lo)
        & reach_near.eq(one)
        & reach_far.eq(one)
        & (near_param | tn_ok)
        & (far_param | tf_ok);
    let hit = !outside & certain;
    let planes =
        (c(!near_param) + c(on_parallel[0]) + c(on_parallel[1]) + c(on_parallel[2])).to_array();
    let (near_t, far_t) = (near.t.to_array(), far.t.to_array());
    let (near_param, far_param) = (near_param.to_array(), far_param.to_array());
    let mut out = Hits::misses();
    out.hit = (hit & active).to_array();
    for k in 0..N {
        out.t[k] = if near_param[k] {
            P::from_f64(near_t[k])
        } else {
            tn[k]
        };
        out.t_exit[k] = Some(if far_param[k] {
            P::from_f64(far_t[k])
        } else {
            tf[k]
        });
        if out.hit[k] {
            out.location[k] = Some(location_of(planes[k] as usize));
        }
    }
    settle(&mut out, s, (active & !miss & !hit).bits());
    out
}

/// The lanes of `rest` (bit `k` lane `k`) decided by the scalar exact
/// stage.
#[inline(always)]
fn settle<P: Real, R: Spread<N>, B: Spread<N>, const N: usize>(
    out: &mut Hits<P, N>,
    s: &Batch<'_, P, R, B, N>,
    rest: u32,
) {
    for k in set_lanes(rest) {
        out.set(k, &undecided::<P>(&s.coords(k)));
    }
}

/// One ray against up to `N` boxes: lane `k` is
/// [`robust_query`](super::robust_query) of the ray and box `k`, bit for
/// bit (lanes from `boxes.len()` on are misses).
///
/// ```
/// use rayproof::query::slab::batch::{self, BoxRay, Boxes};
/// use rayproof::query::Location;
/// let ray = BoxRay::new([0.0, 0.5, 0.5], [1.0, 0.0, 0.0], 0.0, f64::INFINITY);
/// let boxes = Boxes::<4>::new(&[
///     ([1.0, 0.0, 0.0], [2.0, 1.0, 1.0]),  // ahead
///     ([-2.0, 0.0, 0.0], [-1.0, 1.0, 1.0]), // behind
///     ([3.0, 0.5, 0.0], [4.0, 1.0, 1.0]),  // along its face y = 0.5
/// ]);
/// let hits = batch::boxes::<f32, 4>(&ray, &boxes);
/// assert_eq!(hits.hit, [true, false, true, false]);
/// assert_eq!((hits.t[0], hits.t_exit[0]), (1.0, Some(2.0)));
/// assert_eq!(hits.location[2], Some(Location::Edge));
/// ```
#[inline]
pub fn boxes<P: Real, const N: usize>(ray: &BoxRay, boxes: &Boxes<N>) -> Hits<P, N> {
    dispatch(&ray.against(&boxes.min, &boxes.max, boxes.len))
}

/// Up to `N` rays against one box `(min, max)`: lane `k` is
/// [`robust_query`](super::robust_query) of ray `k` and the box, bit for
/// bit (lanes from `rays.len()` on are misses).
#[inline]
pub fn packet<P: Real, const N: usize>(rays: &Rays<N>, min: [f64; 3], max: [f64; 3]) -> Hits<P, N> {
    dispatch(&rays.against(&min, &max, N))
}

/// `N` independent queries, ray `k` against box `k`: lane `k` is
/// [`robust_query`](super::robust_query) of that pair, bit for bit
/// (lanes from the shorter's `len()` on are misses).
#[inline]
pub fn each<P: Real, const N: usize>(rays: &Rays<N>, boxes: &Boxes<N>) -> Hits<P, N> {
    dispatch(&rays.against(&boxes.min, &boxes.max, boxes.len))
}

#[cfg(test)]
mod tests;

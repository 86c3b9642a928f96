//! The slab algorithm written once over its number type.
//!
//! Per axis: a ray parallel to the slab (`D_i = 0`) misses unless `R_i`
//! lies in it, and is otherwise unconstrained; else the axis' entry and
//! exit `t = (X − R_i) / D_i` narrow the running interval, the entry to the
//! later of the two, the exit to the earlier. [`walk`] is that loop; a
//! [`Slabs`] says what a slab end is and how two are compared. The
//! instances: the certificates of the forms under study (an end is an
//! enclosure [`Range`] of the value the form computes, see
//! [`Enclosures`]), the robust form's filter (an f64 value with its
//! enclosure) and its exact stage (an enclosure that falls back to
//! integers where it cannot decide). The slides' textbook form
//! ([`super::textbook_of`]) keeps its own loop, branch for branch as the
//! slides write it, and the rug reference ([`super::reference()`]) and the naive
//! oracle ([`super::exact_naive`]) keep theirs: they are the independent
//! statements every instance here is checked against.

use crate::bound::Range;

/// One axis of the slab algorithm, as an instance of [`Slabs`] computes it.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Axis<E> {
    /// `D_i = 0` and `R_i` outside the slab: a miss.
    Outside,
    /// `D_i = 0` and `R_i` in the closed slab: the axis constrains nothing.
    Inside,
    /// The axis' entry and exit ends.
    Ends(E, E),
}

/// What [`walk`] needs of its number type.
pub(crate) trait Slabs {
    /// A slab end: a parameter `t`, however the instance represents it.
    type End: Copy;
    /// An answer that ends the walk before the last axis (a certificate
    /// that cannot certify, or that knows the form's answer already).
    type Stop;
    /// Axis `i` (in order 0, 1, 2).
    fn axis(&mut self, i: usize) -> Result<Axis<Self::End>, Self::Stop>;
    /// The later of two entries (`a` the running one).
    fn later(&mut self, a: Self::End, b: Self::End) -> Self::End;
    /// The earlier of two exits (`a` the running one).
    fn earlier(&mut self, a: Self::End, b: Self::End) -> Self::End;
}

/// A walk's outcome: `Ok(None)` a parallel axis' miss, `Ok(Some((entry,
/// exit)))` the narrowed interval, `Err` an instance's early answer.
pub(crate) type Walked<S> =
    Result<Option<(<S as Slabs>::End, <S as Slabs>::End)>, <S as Slabs>::Stop>;

/// The slab algorithm: from the entry `near` and exit `far` of the
/// parameter interval, narrowed axis by axis. `Ok(None)` when a parallel
/// axis misses; else the entry and exit, which the caller compares (the
/// forms differ there: closed, open, with a tolerance).
///
/// The three axes are written out, not looped over: an instance's
/// per-axis state (the batch filter's lanes of `slab::batch`) then has
/// constant indices and stays in registers.
#[inline(always)]
pub(crate) fn walk<S: Slabs>(s: &mut S, near: S::End, far: S::End) -> Walked<S> {
    #[inline(always)]
    fn step<S: Slabs>(s: &mut S, i: usize, (near, far): (S::End, S::End)) -> Walked<S> {
        Ok(match s.axis(i)? {
            Axis::Outside => None,
            Axis::Inside => Some((near, far)),
            Axis::Ends(entry, exit) => Some((s.later(near, entry), s.earlier(far, exit))),
        })
    }
    let Some(ends) = step(s, 0, (near, far))? else {
        return Ok(None);
    };
    let Some(ends) = step(s, 1, ends)? else {
        return Ok(None);
    };
    step(s, 2, ends)
}

/// The instance of the certificates: an end is a [`Range`] enclosing both
/// the value a form computes and the exact one, so the later of two
/// entries lies in `[max lo, max hi]` and the earlier of two exits in
/// `[min lo, min hi]`. `G` computes each axis as its form does; it stops
/// the walk with the certificate's answer where the bound says nothing.
pub(crate) struct Enclosures<G>(pub G);

impl<G: FnMut(usize) -> Result<Axis<Range>, bool>> Slabs for Enclosures<G> {
    type End = Range;
    type Stop = bool;
    #[inline(always)]
    fn axis(&mut self, i: usize) -> Result<Axis<Range>, bool> {
        (self.0)(i)
    }
    #[inline(always)]
    fn later(&mut self, a: Range, b: Range) -> Range {
        Range {
            lo: a.lo.max(b.lo),
            hi: a.hi.max(b.hi),
        }
    }
    #[inline(always)]
    fn earlier(&mut self, a: Range, b: Range) -> Range {
        Range {
            lo: a.lo.min(b.lo),
            hi: a.hi.min(b.hi),
        }
    }
}

/// The parameter `t` as an end that is exactly known (`tmin`, `tmax`,
/// possibly `±∞`).
#[inline(always)]
pub(crate) fn known(t: f64) -> Range {
    Range { lo: t, hi: t }
}

/// `entry ≤ exit` decided for every value in the enclosures, or `None`.
#[inline(always)]
pub(crate) fn ordered(entry: Range, exit: Range) -> Option<bool> {
    if entry.hi <= exit.lo {
        Some(true)
    } else if entry.lo > exit.hi {
        Some(false)
    } else {
        None
    }
}

/// Whether a certificate's walk certifies: stopped with its answer, a
/// parallel axis's exact miss, or the closed decision `entry ≤ exit`
/// decided by the enclosures.
pub(crate) fn certified(walked: Result<Option<(Range, Range)>, bool>) -> bool {
    match walked {
        Err(answer) => answer,
        Ok(None) => true,
        Ok(Some((entry, exit))) => ordered(entry, exit).is_some(),
    }
}

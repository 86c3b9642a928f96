//! What the batch forms share ([`slab::batch`](super::slab::batch),
//! [`triangle::batch`](super::triangle::batch)): their verdicts by lane,
//! [`Hits`]. The lanes themselves, the choice of instruction set and the
//! lane-wise rounding are [`crate::arith::lanes`]'.

use crate::arith::Real;
use crate::query::{Location, RobustOf};

/// `N` robust verdicts, by lane: what the scalar robust form answers for
/// each, in structure-of-arrays layout ([`Hits::get`] gives one lane's
/// [`RobustOf`]). The fields are those of [`RobustOf`] that a batch form
/// fills: `t_exit` for slabs, `front_face` for triangles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hits<P, const N: usize> {
    /// Whether the lane's ray hits its box or closed triangle.
    pub hit: [bool; N],
    /// `t` (the entry `tnear` for a box), correctly rounded (meaningful
    /// where `hit`).
    pub t: [P; N],
    /// A box's exit `tfar`, correctly rounded (`None` where not `hit`,
    /// and for triangles).
    pub t_exit: [Option<P>; N],
    /// Where the hit lies, or why a miss is one (`parallel`,
    /// `degenerate`), as the scalar form says.
    pub location: [Option<Location>; N],
    /// A triangle's facing: whether the ray meets the front face (`None`
    /// where it does not meet the plane, and for boxes), as the scalar
    /// form says.
    pub front_face: [Option<bool>; N],
}

impl<P: Real, const N: usize> Hits<P, N> {
    /// Every lane a miss with nothing else said (what padding lanes stay).
    #[inline(always)]
    pub(crate) fn misses() -> Hits<P, N> {
        Hits {
            hit: [false; N],
            t: [P::ZERO; N],
            t_exit: [None; N],
            location: [None; N],
            front_face: [None; N],
        }
    }

    /// Lane `k`'s verdict, as the scalar robust form states it.
    #[inline]
    pub fn get(&self, k: usize) -> RobustOf<P> {
        let hit = self.hit[k];
        RobustOf {
            hit,
            t: hit.then_some(self.t[k]),
            t_exit: self.t_exit[k].filter(|_| hit),
            location: self.location[k],
            front_face: self.front_face[k],
            ..RobustOf::default()
        }
    }

    /// Sets lane `k` from a scalar verdict.
    #[inline]
    pub(crate) fn set(&mut self, k: usize, r: &RobustOf<P>) {
        self.hit[k] = r.hit;
        self.t[k] = r.t.unwrap_or(P::ZERO);
        self.t_exit[k] = r.t_exit;
        self.location[k] = r.location;
        self.front_face[k] = r.front_face;
    }
}

#[cfg(test)]
pub(crate) mod testing;

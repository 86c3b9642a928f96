//! The margin of a slab input (see [`crate::margin`]): how far it is
//! from the boundary of its decision, exactly, in units of one f32 rounding.

use super::reference::slabs;
use crate::margin::rel;
use crate::query::slab;

/// The margin of a slab input: over the reference's slab algorithm, the
/// distance of the origin from each face plane a parallel axis tests, and
/// of the exit from the entry.
pub(crate) fn slab_margin(i: &slab::Input) -> f64 {
    let s = slabs(i);
    let mut best = f64::INFINITY;
    for (k, gaps) in s.parallel.iter().enumerate() {
        if let Some((below, above)) = gaps {
            // The parallel test compares R with the planes exactly in f32,
            // but the fast form's 0 × ∞ makes a ray on a plane a boundary case.
            let scale = f64::from(
                i.aabb.min()[k]
                    .abs()
                    .max(i.aabb.max()[k].abs())
                    .max(i.ray.origin()[k].abs()),
            );
            best = best.min(rel(below, scale)).min(rel(above, scale));
        }
    }
    if let Some(x) = s.exit {
        let scale = s.entry.to_f64().abs().max(x.to_f64().abs());
        best = best.min(rel(&(x - &s.entry), scale));
    }
    best
}

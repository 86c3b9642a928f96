//! The slab test's fuzz input (feature `fuzz`): a box and a ray aimed at its corners, edges and faces, built from the
//! fuzzer's bytes with [`crate::fuzzing`]'s structure.

use crate::fuzzing::*;
use crate::geom::Aabb;
use glam::Vec3;

/// Where on a box a ray is aimed.
#[derive(arbitrary::Arbitrary, Debug, Clone, Copy)]
pub enum BoxAim {
    /// A corner: bit i picks min or max on axis i.
    Corner(u8),
    /// A point on an edge or face: bit i of `on` puts axis i on a face
    /// (bit i of `side` says which), the others at `frac/256` of the way.
    Boundary {
        /// Axes on a face.
        on: u8,
        /// Which face per axis.
        side: u8,
        /// Position along the free axes.
        frac: u8,
    },
    /// Anywhere.
    Free(P3),
}

/// The slab target's input.
#[derive(arbitrary::Arbitrary, Debug)]
pub struct SlabInput {
    min: P3,
    size: P3,
    aim: BoxAim,
    origin: P3,
    finish: Finish,
    span: Span,
}

/// The input built from the structured bytes; `None` when it is invalid
/// (a typed error, which is the right answer) or unusable.
pub(crate) fn input(s: SlabInput) -> Option<super::Input> {
    let min = s.min.value();
    let max = min + s.size.value().abs();
    let aabb = Aabb::new(min, max).ok()?;
    let aim = match s.aim {
        BoxAim::Corner(bits) => Vec3::from_array(std::array::from_fn(|i| {
            if bits & (1 << i) != 0 { max[i] } else { min[i] }
        })),
        BoxAim::Boundary { on, side, frac } => Vec3::from_array(std::array::from_fn(|i| {
            if on & (1 << i) != 0 {
                if side & (1 << i) != 0 { max[i] } else { min[i] }
            } else {
                min[i] + (max[i] - min[i]) * (f32::from(frac) / 256.0)
            }
        })),
        BoxAim::Free(p) => p.value(),
    };
    Some(super::Input {
        ray: aimed(s.origin.value(), aim, s.finish)?,
        interval: s.span.value()?,
        aabb,
    })
}

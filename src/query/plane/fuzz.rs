//! The plane test's fuzz input (feature `fuzz`): a plane and a ray aimed at it, along it or away, built from the
//! fuzzer's bytes with [`crate::fuzzing`]'s structure.

use crate::fuzzing::*;

/// The plane target's input.
#[derive(arbitrary::Arbitrary, Debug)]
pub struct PlaneFuzz {
    normal: P3,
    /// The offset, or (`None`) the one that puts `on` on the plane.
    offset: Option<Coord>,
    on: P3,
    origin: P3,
    /// Aim at `on` (else along `normal × w`: parallel to the plane).
    at_point: bool,
    w: P3,
    finish: Finish,
    span: Span,
}

/// The input built from the structured bytes; `None` when it is invalid
/// (a typed error, which is the right answer) or unusable.
pub(crate) fn input(p: PlaneFuzz) -> Option<super::Input> {
    let n = p.normal.value();
    let on = p.on.value();
    let offset = p.offset.map_or(n.dot(on), Coord::value);
    let origin = p.origin.value();
    let aim = if p.at_point {
        on
    } else {
        origin + n.cross(p.w.value())
    };
    Some(super::Input {
        ray: aimed(origin, aim, p.finish)?,
        interval: p.span.value()?,
        plane: crate::geom::Plane::new(n, offset).ok()?,
    })
}

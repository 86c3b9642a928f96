//! The triangle tests' fuzz input (feature `fuzz`): a triangle and a ray aimed at its vertices and edges, built from the
//! fuzzer's bytes with [`crate::fuzzing`]'s structure.

use crate::fuzzing::*;
use crate::geom::Triangle;

/// The triangle targets' input.
#[derive(arbitrary::Arbitrary, Debug)]
pub struct TriangleFuzz {
    v: [P3; 3],
    /// Put all three vertices in the plane `z = v[0].z` (for rays parallel
    /// to it or lying in it, with `finish.zero` bit 2).
    flat: bool,
    aim: Aim,
    origin: P3,
    finish: Finish,
    span: Span,
}

pub(crate) fn triangle_input(t: TriangleFuzz) -> Option<super::super::TriangleInput> {
    let mut v = t.v.map(P3::value);
    if t.flat {
        let z = v[0].z;
        for p in &mut v {
            p.z = z;
        }
    }
    Some(super::super::TriangleInput {
        ray: aimed(t.origin.value(), aim_point(t.aim, &v), t.finish)?,
        interval: t.span.value()?,
        triangle: Triangle::new(v[0], v[1], v[2]).ok()?,
    })
}

//! The sphere test's fuzz input (feature `fuzz`): a sphere and a ray aimed through, tangent to or beside it, built from the
//! fuzzer's bytes with [`crate::fuzzing`]'s structure.

use crate::fuzzing::*;
use glam::Vec3;

/// Where a ray is aimed at a sphere.
#[derive(arbitrary::Arbitrary, Debug, Clone, Copy)]
pub enum SphereAim {
    /// Tangent on the grid: the point `c + k u` for an integer vector `u`
    /// of integer length (`r = k |u|`), along a direction `u × w`.
    Tangent(u8, i8, P3),
    /// The centre.
    Centre,
    /// Anywhere.
    Free(P3),
}

/// The sphere target's input.
#[derive(arbitrary::Arbitrary, Debug)]
pub struct SphereFuzz {
    center: P3,
    radius: Coord,
    origin: P3,
    aim: SphereAim,
    finish: Finish,
    span: Span,
}

pub(crate) const PYTHAGOREAN: [([f32; 3], f32); 6] = [
    ([1.0, 0.0, 0.0], 1.0),
    ([0.0, 0.0, 1.0], 1.0),
    ([3.0, 4.0, 0.0], 5.0),
    ([0.0, 3.0, 4.0], 5.0),
    ([2.0, 3.0, 6.0], 7.0),
    ([1.0, 2.0, 2.0], 3.0),
];

/// The input built from the structured bytes; `None` when it is invalid
/// (a typed error, which is the right answer) or unusable.
pub(crate) fn input(s: SphereFuzz) -> Option<super::Input> {
    let c = s.center.value();
    let (origin, aim, r) = match s.aim {
        SphereAim::Tangent(pick, k, w) => {
            let (u, len) = PYTHAGOREAN[usize::from(pick) % PYTHAGOREAN.len()];
            let (u, k) = (Vec3::from(u), f32::from(k));
            let d = u.cross(w.value());
            let p = c + k * u;
            // Origin two steps back along D: tangent at t = 2 when exact.
            (p - 2.0 * d, p, (k * len).abs())
        }
        SphereAim::Centre => (s.origin.value(), c, s.radius.value().abs()),
        SphereAim::Free(a) => (s.origin.value(), a.value(), s.radius.value().abs()),
    };
    Some(super::Input {
        ray: aimed(origin, aim, s.finish)?,
        interval: s.span.value()?,
        sphere: crate::geom::Sphere::new(c, r).ok()?,
    })
}

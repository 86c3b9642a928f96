//! The ray_polygon test's fuzz input (feature `fuzz`): a 2D polygon lifted onto a plane and a ray aimed at it, built from the
//! fuzzer's bytes with [`crate::fuzzing`]'s structure.

use crate::fuzzing::*;
use crate::geom::Polygon3;
use glam::{Vec2, Vec3};

/// How a 2D polygon is placed in 3D.
#[derive(arbitrary::Arbitrary, Debug, Clone, Copy)]
pub enum Plane {
    /// The plane `axis = c`, the other two in cyclic order.
    Axis(u8, Coord),
    /// `x + y + z = c`: a tilted plane, exact on integer grids.
    Tilted(Coord),
}

/// The ray_polygon target's input.
#[derive(arbitrary::Arbitrary, Debug)]
pub struct RayPolygonFuzz {
    polygon: PolygonFuzz,
    plane: Plane,
    aim: Aim,
    origin: P3,
    finish: Finish,
    span: Span,
    winding: bool,
}

/// The input built from the structured bytes; `None` when it is invalid
/// (a typed error, which is the right answer) or unusable.
pub(crate) fn input(r: RayPolygonFuzz) -> Option<super::Input> {
    let (v, _) = polygon2(r.polygon)?;
    let lift = |p: Vec2| match r.plane {
        Plane::Axis(k, c) => {
            let c = c.value();
            match k % 3 {
                0 => Vec3::new(c, p.x, p.y),
                1 => Vec3::new(p.y, c, p.x),
                _ => Vec3::new(p.x, p.y, c),
            }
        }
        Plane::Tilted(c) => Vec3::new(p.x, p.y, c.value() - p.x - p.y),
    };
    let v: Vec<Vec3> = v.into_iter().map(lift).collect();
    if v.is_empty() {
        return None;
    }
    let aim = aim_point(r.aim, &v);
    Some(super::Input {
        ray: aimed(r.origin.value(), aim, r.finish)?,
        interval: r.span.value()?,
        polygon: Polygon3::new(v).ok()?,
        rule: if r.winding {
            super::Rule::Winding
        } else {
            super::Rule::Crossing
        },
    })
}

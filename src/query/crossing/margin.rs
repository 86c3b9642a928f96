//! The margin of a 2D point input (see [`crate::margin`]): how far it is
//! from the boundary of its decision, exactly, in units of one f32 rounding.

use crate::exact::{QVec2, q2};
use crate::margin::{ROUNDING, polygon_distance_f64, polygon_margin_exact};

/// The margin of a 2D point input: its distance from the polygon's
/// boundary, relative to the largest coordinate.
pub(crate) fn point_margin(i: &crate::query::PointInput) -> f64 {
    let scale = f64::from(
        i.polygon()
            .vertices()
            .iter()
            .fold(i.point().abs().max_element(), |m, v| {
                m.max(v.abs().max_element())
            }),
    );
    let f = |v: glam::Vec2| [f64::from(v.x), f64::from(v.y)];
    let vf: Vec<[f64; 2]> = i.polygon().vertices().iter().map(|&v| f(v)).collect();
    let d = polygon_distance_f64(f(i.point()), &vf);
    if d > scale * 2f64.powi(-40) {
        return d / scale / ROUNDING;
    }
    let p = q2(i.point());
    let v: Vec<QVec2> = i.polygon().vertices().iter().map(|&v| q2(v)).collect();
    polygon_margin_exact(&p, &v, scale)
}

//! The margin of a ray–polygon input (see [`crate::margin`]): how far it is
//! from the boundary of its decision, exactly, in units of one f32 rounding.

use crate::margin::{interval_margin, polygon_margin};
use crate::query::ray_polygon;

/// The margin of a ray–polygon input.
pub(crate) fn ray_polygon_margin(i: &ray_polygon::Input) -> f64 {
    ray_polygon_margin_of(
        &ray_polygon::reference_plane(i, crate::query::Cull::None),
        i,
    )
}

fn ray_polygon_margin_of(
    plane: &Result<ray_polygon::ExactPlaneHit, ray_polygon::PlaneMiss>,
    i: &ray_polygon::Input,
) -> f64 {
    match plane {
        Ok(plane) => {
            let scale = plane
                .polygon2
                .iter()
                .chain([&plane.point2])
                .fold(0.0f64, |m, p| {
                    m.max(p[0].to_f64().abs()).max(p[1].to_f64().abs())
                });
            polygon_margin(&plane.point2, &plane.polygon2, scale)
                .min(interval_margin(&plane.t, &i.interval))
        }
        Err(_) => 0.0,
    }
}

/// [`reference_and_margin`] of a ray–polygon input: one exact plane gives
/// both.
pub(crate) fn ray_polygon_reference_and_margin(
    i: &ray_polygon::Input,
    on_boundary: bool,
) -> (crate::query::Robust, f64) {
    let plane = ray_polygon::reference_plane(i, crate::query::Cull::None);
    let m = if on_boundary {
        0.0
    } else {
        ray_polygon_margin_of(&plane, i)
    };
    let r = ray_polygon::reference_from(plane, i, &crate::query::Conventions::default()).rounded();
    (r, m)
}

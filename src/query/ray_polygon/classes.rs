//! The generator classes of the ray–polygon test ([`crate::query::Classes::classes`]):
//! seeded, deterministic hard cases, built so that a class's claimed
//! placement holds exactly (see [`crate::classes`]).

use crate::classes::*;
use crate::geom::{Interval, Polygon3};
use crate::query::at_interval_end;
use crate::query::crossing::classes::*;
use crate::query::{Location, ray_polygon};
use glam::{Vec2, Vec3};

pub(crate) fn rp_input(
    o: Vec3,
    d: Vec3,
    poly: Vec<Vec3>,
    rng: &mut Rng,
) -> Option<ray_polygon::Input> {
    Some(ray_polygon::Input {
        ray: ray(o, d)?,
        interval: Interval::default(),
        polygon: Polygon3::new(poly).ok()?,
        rule: if rng.coin() {
            ray_polygon::Rule::Crossing
        } else {
            ray_polygon::Rule::Winding
        },
    })
}

/// Lifts a 2D grid polygon into 3D: an axis plane, or the tilted plane
/// `x + y + z = c` (exact on the grid).
pub(crate) fn lift(rng: &mut Rng, poly: &[Vec2]) -> (Vec<Vec3>, Vec3) {
    let c = rng.int(-3, 3) as f32;
    let kind = rng.int(0, 3);
    let map = move |p: Vec2| match kind {
        0 => Vec3::new(p.x, p.y, c),
        1 => Vec3::new(c, p.x, p.y),
        2 => Vec3::new(p.y, c, p.x),
        _ => Vec3::new(p.x, p.y, c - p.x - p.y),
    };
    let normal = match kind {
        0 => Vec3::Z,
        1 => Vec3::X,
        2 => Vec3::Y,
        _ => Vec3::ONE,
    };
    (poly.iter().map(|&p| map(p)).collect(), normal)
}

pub(crate) fn rp_claimed(rng: &mut Rng, at: Location) -> Option<Built<ray_polygon::Input>> {
    let poly2 = grid_convex(rng)?;
    let (poly, normal) = lift(rng, &poly2);
    let i = rng.int(0, poly.len() as i64 - 1) as usize;
    let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
    let aim = match at {
        Location::Vertex => a,
        _ => a + (b - a) * (rng.int(1, 3) as f32 / 4.0),
    };
    let o = rng.grid3(-12, 12);
    if (aim - o).dot(normal) == 0.0 {
        return None;
    }
    Built::one(rp_input(o, aim - o, poly, rng)?, Some(at))
}

pub(crate) fn rp_near(rng: &mut Rng) -> Option<Built<ray_polygon::Input>> {
    let poly2 = grid_convex(rng)?;
    let (poly, _) = lift(rng, &poly2);
    let i = rng.int(0, poly.len() as i64 - 1) as usize;
    let aim = poly[i].lerp(poly[(i + 1) % poly.len()], rng.range(0.0, 1.0));
    let o = rng.grid3(-12, 12);
    let d = nudge3(rng, aim - o, 8);
    Built::one(rp_input(o, d, poly, rng)?, None)
}

pub(crate) fn rp_random(rng: &mut Rng) -> Option<Built<ray_polygon::Input>> {
    let u = rng.direction().normalize();
    let v = u.cross(rng.direction()).normalize_or_zero();
    if v == Vec3::ZERO {
        return None;
    }
    let centre = rng.vec3(-3.0, 3.0);
    let radius = rng.range(0.5, 3.0);
    let poly2 = float_convex(rng, Vec2::ZERO, radius);
    let poly: Vec<Vec3> = poly2.iter().map(|p| centre + u * p.x + v * p.y).collect();
    let aim = centre + u * rng.range(-3.0, 3.0) + v * rng.range(-3.0, 3.0);
    let o = rng.vec3(-10.0, 10.0);
    Built::one(rp_input(o, aim - o, poly, rng)?, None)
}

pub(crate) fn rp_parallel(rng: &mut Rng) -> Option<Built<ray_polygon::Input>> {
    let poly2 = grid_convex(rng)?;
    let (poly, normal) = lift(rng, &poly2);
    let o = rng.grid3(-8, 8);
    // A direction in the plane: the difference of two polygon vertices.
    let d = poly[1] - poly[0];
    debug_assert_eq!(d.dot(normal), 0.0);
    Built::one(rp_input(o, d, poly, rng)?, Some(Location::Parallel))
}

pub(crate) fn rp_scaled(
    rng: &mut Rng,
    scale: f32,
    offset: Vec3,
) -> Option<Built<ray_polygon::Input>> {
    let mut b = rp_near(rng)?;
    let input = &b.inputs[0];
    let map = |p: Vec3| p * scale + offset;
    let poly: Vec<Vec3> = input.polygon.vertices().iter().map(|&p| map(p)).collect();
    let o = map(input.ray.origin());
    let aim = map(input.ray.origin() + input.ray.dir());
    let rule = input.rule;
    let mut scaled = rp_input(o, aim - o, poly, rng)?;
    scaled.rule = rule;
    b.inputs[0] = scaled;
    Some(b)
}

/// The ray_polygon test's classes.
pub const RAY_POLYGON: &[Class<ray_polygon::Input>] = &[
    Class {
        name: "random",
        about: "convex polygon in a random plane, ray aimed near it",
        build: rp_random,
    },
    Class {
        name: "vertex",
        about: "grid polygon in an axis or tilted plane, ray aimed exactly at a vertex",
        build: |r| rp_claimed(r, Location::Vertex),
    },
    Class {
        name: "edge",
        about: "grid polygon, ray aimed exactly at a point of an edge",
        build: |r| rp_claimed(r, Location::Edge),
    },
    Class {
        name: "near_boundary",
        about: "ray aimed at an f32 edge point, direction nudged by 1-8 ulps",
        build: rp_near,
    },
    Class {
        name: "parallel",
        about: "ray parallel to the polygon's plane",
        build: rp_parallel,
    },
    Class {
        name: "huge_tiny",
        about: "near-boundary cases scaled to 1e30 or 1e-30",
        build: |r| {
            let s = r.pick(&HUGE_TINY);
            rp_scaled(r, s, Vec3::ZERO)
        },
    },
    Class {
        name: "far_offset",
        about: "near-boundary cases 1e6 from the origin",
        build: |r| {
            let o = Vec3::new(1e6, -2e6, 3e6) * r.pick(&[1.0f32, 0.37, -1.0]);
            rp_scaled(r, 0.25, o)
        },
    },
    Class {
        name: "hit_at_tmin",
        about: "an edge aim with tmin moved onto its t (an f32): a hit at exactly tmin",
        build: |r| {
            at_interval_end::<ray_polygon::RayPolygon>(rp_claimed(r, Location::Edge)?, End::Min)
        },
    },
    Class {
        name: "hit_at_tmax",
        about: "an edge aim with tmax moved onto its t (an f32): a hit at exactly tmax",
        build: |r| {
            at_interval_end::<ray_polygon::RayPolygon>(rp_claimed(r, Location::Edge)?, End::Max)
        },
    },
];

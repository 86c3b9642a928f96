//! The sphere test's generator classes (see [`crate::classes`]).
//!
//! Claims are built exactly: on a small integer grid, a tangent point is
//! `p = c + k u` for an integer vector `u` of integer length `den`
//! (`(3, 4, 0)`, `(2, 3, 6)`, …) and radius `r = k · den`, and a direction
//! `D = u × w` is exactly perpendicular to `u`: the ray `p − sD + tD`
//! touches the sphere at `t = s` with `Δ = 0` exactly.

use super::Input;
use crate::classes::{Built, Class, End, Rng, nudge3};
use crate::geom::{Interval, Ray, Sphere};
use crate::query::Location;
use crate::query::at_interval_end;
use glam::Vec3;

/// Integer vectors of integer length: `(u, |u|)`.
const PYTHAGOREAN: [([f32; 3], f32); 9] = [
    ([1.0, 0.0, 0.0], 1.0),
    ([0.0, 1.0, 0.0], 1.0),
    ([0.0, 0.0, 1.0], 1.0),
    ([3.0, 4.0, 0.0], 5.0),
    ([0.0, 3.0, 4.0], 5.0),
    ([4.0, 0.0, 3.0], 5.0),
    ([2.0, 3.0, 6.0], 7.0),
    ([1.0, 2.0, 2.0], 3.0),
    ([2.0, 6.0, 9.0], 11.0),
];

fn input(o: Vec3, d: Vec3, center: Vec3, radius: f32) -> Option<Input> {
    Some(Input {
        ray: Ray::new(o, d).ok()?,
        interval: Interval::default(),
        sphere: Sphere::new(center, radius).ok()?,
    })
}

fn one(i: Input, claim: Option<Location>) -> Option<Built<Input>> {
    Some(Built {
        inputs: vec![i],
        simple: true,
        claim,
    })
}

/// A grid sphere, a point `p` on it, the unit-length-`den` vector `u` from
/// the centre towards `p` (scaled by `k`): `(c, r, p, u)`.
fn surface_point(rng: &mut Rng) -> (Vec3, f32, Vec3, Vec3) {
    let c = rng.grid3(-6, 6);
    let (u, den) = rng.pick(&PYTHAGOREAN);
    let mut u = Vec3::from(u);
    for k in 0..3 {
        if rng.coin() {
            u[k] = -u[k];
        }
    }
    let k = rng.int(1, 3) as f32;
    (c, k * den, c + k * u, u)
}

/// A grid direction exactly perpendicular to `u` (non-zero).
fn perpendicular(rng: &mut Rng, u: Vec3) -> Option<Vec3> {
    let d = u.cross(rng.grid3(-3, 3));
    (d != Vec3::ZERO).then_some(d)
}

fn tangent(rng: &mut Rng) -> Option<Built<Input>> {
    let (c, r, p, u) = surface_point(rng);
    let d = perpendicular(rng, u)?;
    let s = rng.int(1, 4) as f32;
    one(input(p - s * d, d, c, r)?, Some(Location::Tangent))
}

fn near_tangent(rng: &mut Rng) -> Option<Built<Input>> {
    let (c, r, p, u) = surface_point(rng);
    let d = perpendicular(rng, u)?;
    let s = rng.int(1, 4) as f32;
    let (o, d) = if rng.coin() {
        (nudge3(rng, p - s * d, 2), d)
    } else {
        (p - s * d, nudge3(rng, d, 2))
    };
    one(input(o, d, c, r)?, None)
}

fn origin_on_surface(rng: &mut Rng) -> Option<Built<Input>> {
    let (c, r, p, u) = surface_point(rng);
    if rng.int(0, 3) == 0 {
        // Tangent at the origin itself: the double root t = 0.
        let d = perpendicular(rng, u)?;
        return one(input(p, d, c, r)?, Some(Location::Tangent));
    }
    let d = rng.grid3(-4, 4);
    // D · (p − c) = k D · u ≠ 0 exactly (small integers): Δ = B² > 0.
    (d.dot(u) != 0.0).then_some(())?;
    one(input(p, d, c, r)?, Some(Location::Secant))
}

fn inside(rng: &mut Rng) -> Option<Built<Input>> {
    let c = rng.grid3(-6, 6);
    let r = rng.int(2, 6) as f32;
    // |R − c|² ≤ 3 < r²: C < 0, so Δ > 0 and the larger root is positive.
    let o = c + rng.grid3(-1, 1);
    one(input(o, rng.direction(), c, r)?, Some(Location::Secant))
}

fn random(rng: &mut Rng) -> Option<Built<Input>> {
    let c = rng.vec3(-10.0, 10.0);
    let r = rng.range(0.1, 5.0);
    let o = rng.vec3(-20.0, 20.0);
    let target = c + rng.vec3(-1.5, 1.5) * r;
    one(input(o, target - o, c, r)?, None)
}

/// A point near the silhouette of the sphere `(c, r)` seen from `o`.
fn silhouette_aim(rng: &mut Rng, o: Vec3, c: Vec3, r: f32) -> Vec3 {
    let axis = (c - o).normalize_or_zero();
    let side = axis.cross(rng.direction()).normalize_or_zero();
    c + side * (r * rng.range(0.98, 1.02))
}

fn far(rng: &mut Rng) -> Option<Built<Input>> {
    let o = rng.vec3(-1.0, 1.0);
    let dist = rng.pick(&[1e4f32, 1e5, 1e6, 3e6]);
    let c = o + rng.direction().normalize() * dist;
    let r = rng.range(0.5, 2.0);
    let aim = silhouette_aim(rng, o, c, r);
    one(input(o, aim - o, c, r)?, None)
}

fn tiny(rng: &mut Rng) -> Option<Built<Input>> {
    let r = rng.pick(&[1e-3f32, 1e-5, 1e-7, 1e-20, 3e-30]);
    let c = rng.vec3(-2.0, 2.0);
    let o = c + rng.direction() * rng.range(1.0, 10.0);
    let aim = if rng.coin() {
        silhouette_aim(rng, o, c, r)
    } else {
        c + rng.vec3(-1.5, 1.5) * r
    };
    one(input(o, aim - o, c, r)?, None)
}

fn huge_radius(rng: &mut Rng) -> Option<Built<Input>> {
    let r = rng.pick(&[1e6f32, 1e10, 1e20, 1e30]);
    let gap = rng.range(0.01, 10.0);
    let c = Vec3::new(0.0, 0.0, r + gap);
    let o = rng.vec3(-1.0, 1.0);
    let mut d = Vec3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), 1.0);
    if rng.int(0, 3) == 0 {
        // Nearly along the surface.
        d.z = rng.range(-1e-3, 1e-3);
    }
    one(input(o, d, c, r)?, None)
}

/// The sphere test's classes.
pub const CLASSES: &[Class<Input>] = &[
    Class {
        name: "random",
        about: "random sphere, ray aimed near it",
        build: random,
    },
    Class {
        name: "tangent",
        about: "ray exactly tangent (integer grid, Δ = 0 exactly)",
        build: tangent,
    },
    Class {
        name: "near_tangent",
        about: "a tangent ray with its origin or direction nudged by 1-2 ulps",
        build: near_tangent,
    },
    Class {
        name: "origin_on_surface",
        about: "origin exactly on the sphere (C = 0: a root at t = 0), sometimes also tangent",
        build: origin_on_surface,
    },
    Class {
        name: "inside",
        about: "origin strictly inside: the hit is the larger root",
        build: inside,
    },
    Class {
        name: "far",
        about: "unit sphere 1e4-3e6 away, ray aimed at its silhouette",
        build: far,
    },
    Class {
        name: "tiny",
        about: "radius 1e-3 to 3e-30, aimed at the silhouette or through",
        build: tiny,
    },
    Class {
        name: "huge_radius",
        about: "radius 1e6-1e30 with the origin 0.01-10 from the surface",
        build: huge_radius,
    },
    Class {
        name: "hit_at_tmin",
        about: "a tangent ray with tmin moved onto its t (an f32): a hit at exactly tmin",
        build: |r| at_interval_end::<super::SphereTest>(tangent(r)?, End::Min),
    },
    Class {
        name: "hit_at_tmax",
        about: "a tangent ray with tmax moved onto its t (an f32): a hit at exactly tmax",
        build: |r| at_interval_end::<super::SphereTest>(tangent(r)?, End::Max),
    },
];

//! The plane test's generator classes (see [`crate::classes`]).
//! Claims are built on a small integer grid, where `n · D`, `n · R` and
//! `offset` are exact: `D = n × w` is exactly parallel to the plane, and
//! `offset = n · R` puts the origin exactly on it.

use super::Input;
use crate::classes::{Built, Class, End, Rng, nudge3};
use crate::geom::{Interval, Plane, Ray};
use crate::query::Location;
use crate::query::at_interval_end;
use glam::Vec3;

fn input(o: Vec3, d: Vec3, n: Vec3, offset: f32) -> Option<Input> {
    Some(Input {
        ray: Ray::new(o, d).ok()?,
        interval: Interval::default(),
        plane: Plane::new(n, offset).ok()?,
    })
}

fn one(i: Input, claim: Option<Location>) -> Option<Built<Input>> {
    Some(Built {
        inputs: vec![i],
        simple: true,
        claim,
    })
}

/// A non-zero grid normal.
fn normal(rng: &mut Rng) -> Option<Vec3> {
    let n = rng.grid3(-4, 4);
    (n != Vec3::ZERO).then_some(n)
}

/// A non-zero grid direction exactly parallel to the plane of `n`.
fn along(rng: &mut Rng, n: Vec3) -> Option<Vec3> {
    let d = n.cross(rng.grid3(-3, 3));
    (d != Vec3::ZERO).then_some(d)
}

fn random(rng: &mut Rng) -> Option<Built<Input>> {
    let n = rng.direction();
    let o = rng.vec3(-20.0, 20.0);
    one(input(o, rng.direction(), n, rng.range(-10.0, 10.0))?, None)
}

fn parallel(rng: &mut Rng) -> Option<Built<Input>> {
    let n = normal(rng)?;
    let o = rng.grid3(-8, 8);
    let offset = n.dot(o) + rng.pick(&[-3.0f32, -1.0, 1.0, 2.0]);
    one(
        input(o, along(rng, n)?, n, offset)?,
        Some(Location::Parallel),
    )
}

fn in_plane(rng: &mut Rng) -> Option<Built<Input>> {
    let n = normal(rng)?;
    let o = rng.grid3(-8, 8);
    one(
        input(o, along(rng, n)?, n, n.dot(o))?,
        Some(Location::Parallel),
    )
}

fn origin_on_plane(rng: &mut Rng) -> Option<Built<Input>> {
    let n = normal(rng)?;
    let o = rng.grid3(-8, 8);
    let d = rng.grid3(-4, 4);
    (d.dot(n) != 0.0).then_some(())?;
    // The hit is at t = 0 exactly, the closed interval's lower end.
    one(input(o, d, n, n.dot(o))?, Some(Location::Interior))
}

fn nearly_parallel(rng: &mut Rng) -> Option<Built<Input>> {
    let n = normal(rng)?;
    let o = rng.grid3(-8, 8);
    let offset = n.dot(o) + rng.pick(&[-2.0f32, -0.5, 0.5, 1.0]);
    let d = along(rng, n)?;
    let d = if rng.coin() {
        nudge3(rng, d, 4)
    } else {
        d + n * rng.pick(&[1e-30f32, -1e-30, 1e-38, 3e-45, -7e-39])
    };
    one(input(o, d, n, offset)?, None)
}

fn huge_tiny(rng: &mut Rng) -> Option<Built<Input>> {
    let s = rng.pick(&[1e30f32, 1e-30, 3e25, 2e-25]);
    let n = normal(rng)?;
    let o = rng.grid3(-8, 8);
    let aim = rng.grid3(-8, 8);
    let offset = n.dot(aim);
    one(input(o * s, (aim - o) * s, n, offset * s)?, None)
}

/// A grid crossing at a dyadic `t`: `R + t D` is the grid point `aim`
/// exactly, `D = (aim − R) / t` for `t` a power of two.
fn grid_crossing(rng: &mut Rng) -> Option<Built<Input>> {
    let n = normal(rng)?;
    let o = rng.grid3(-8, 8);
    let aim = rng.grid3(-8, 8);
    let t = rng.pick(&[0.25f32, 0.5, 1.0, 2.0, 8.0]);
    one(input(o, (aim - o) / t, n, n.dot(aim))?, None)
}

/// The plane test's classes.
pub const CLASSES: &[Class<Input>] = &[
    Class {
        name: "random",
        about: "random plane and ray",
        build: random,
    },
    Class {
        name: "parallel",
        about: "ray exactly parallel to the plane, off it (n · D = 0 on a grid)",
        build: parallel,
    },
    Class {
        name: "in_plane",
        about: "ray lying exactly in the plane",
        build: in_plane,
    },
    Class {
        name: "origin_on_plane",
        about: "origin exactly on the plane: the hit is t = 0 = tmin",
        build: origin_on_plane,
    },
    Class {
        name: "nearly_parallel",
        about: "a parallel ray nudged by 1-4 ulps or tilted by 1e-30 or a subnormal",
        build: nearly_parallel,
    },
    Class {
        name: "huge_tiny",
        about: "grid plane crossings scaled to 1e30 or 1e-30",
        build: huge_tiny,
    },
    Class {
        name: "hit_at_tmin",
        about: "a grid crossing with tmin moved onto its t (an f32): a hit at exactly tmin",
        build: |r| at_interval_end::<super::PlaneTest>(grid_crossing(r)?, End::Min),
    },
    Class {
        name: "hit_at_tmax",
        about: "a grid crossing with tmax moved onto its t (an f32): a hit at exactly tmax",
        build: |r| at_interval_end::<super::PlaneTest>(grid_crossing(r)?, End::Max),
    },
];

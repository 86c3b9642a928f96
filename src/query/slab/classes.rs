//! The generator classes of the slab test ([`crate::query::Classes::classes`]):
//! seeded, deterministic hard cases, built so that a class's claimed
//! placement holds exactly (see [`crate::classes`]).

use crate::classes::*;
use crate::geom::{Aabb, Interval};
use crate::query::at_interval_end;
use crate::query::{Location, slab};
use glam::Vec3;

pub(crate) fn grid_box(rng: &mut Rng) -> Aabb {
    let min = rng.grid3(-6, 4);
    let size = Vec3::new(
        rng.int(1, 5) as f32,
        rng.int(1, 5) as f32,
        rng.int(1, 5) as f32,
    );
    Aabb::new(min, min + size).expect("grid box is valid")
}

/// A box, an aim point on it with `on` axes at a face (beyond which the
/// origin is placed) and the rest strictly inside, and the origin.
pub(crate) fn slab_aim(rng: &mut Rng, on: usize) -> (Aabb, Vec3, Vec3) {
    let b = grid_box(rng);
    let mut axes = [0usize, 1, 2];
    // Choose which axes sit on a face.
    for i in (1..3).rev() {
        let j = rng.int(0, i as i64) as usize;
        axes.swap(i, j);
    }
    let mut aim = Vec3::ZERO;
    let mut origin = Vec3::ZERO;
    for (n, &i) in axes.iter().enumerate() {
        let (lo, hi) = (b.min()[i], b.max()[i]);
        if n < on {
            let at_max = rng.coin();
            aim[i] = if at_max { hi } else { lo };
            let away = rng.int(1, 6) as f32;
            origin[i] = if at_max { hi + away } else { lo - away };
        } else {
            // Strictly inside: a quarter-grid point between lo and hi.
            let quarters = ((hi - lo) * 4.0) as i64;
            aim[i] = lo + rng.int(1, quarters - 1) as f32 / 4.0;
            origin[i] = rng.int(-10, 10) as f32 / 2.0;
        }
    }
    (b, aim, origin)
}

pub(crate) fn slab_input(o: Vec3, d: Vec3, aabb: Aabb) -> Option<slab::Input> {
    Some(slab::Input {
        ray: ray(o, d)?,
        interval: Interval::default(),
        aabb,
    })
}

pub(crate) fn slab_claimed(
    rng: &mut Rng,
    on: usize,
    claim: Location,
) -> Option<Built<slab::Input>> {
    let (b, aim, o) = slab_aim(rng, on);
    Built::one(slab_input(o, aim - o, b)?, Some(claim))
}

pub(crate) fn slab_random(rng: &mut Rng) -> Option<Built<slab::Input>> {
    let min = rng.vec3(-10.0, 8.0);
    let b = Aabb::new(min, min + rng.vec3(0.1, 4.0)).ok()?;
    let o = rng.vec3(-20.0, 20.0);
    let target = b.min() + (b.max() - b.min()) * rng.vec3(-0.5, 1.5);
    Built::one(slab_input(o, target - o, b)?, None)
}

pub(crate) fn slab_near(rng: &mut Rng) -> Option<Built<slab::Input>> {
    let on = rng.int(1, 3) as usize;
    let (b, aim, o) = slab_aim(rng, on);
    let d = nudge3(rng, aim - o, 4);
    Built::one(slab_input(o, d, b)?, None)
}

pub(crate) fn slab_along_face(rng: &mut Rng) -> Option<Built<slab::Input>> {
    // Aim at an edge point, then zero the direction along one face axis by
    // moving the origin onto that face plane: the ray runs in the face.
    let (b, aim, mut o) = slab_aim(rng, 2);
    let face_axis = (0..3).find(|&i| aim[i] == b.min()[i] || aim[i] == b.max()[i])?;
    o[face_axis] = aim[face_axis];
    Built::one(slab_input(o, aim - o, b)?, Some(Location::Edge))
}

pub(crate) fn slab_origin_on_face(rng: &mut Rng) -> Option<Built<slab::Input>> {
    let (b, aim, _) = slab_aim(rng, 1);
    // The origin is on the face; any direction: P(0) is in the closed box.
    Built::one(slab_input(aim, rng.direction(), b)?, Some(Location::Face))
}

pub(crate) fn slab_origin_inside(rng: &mut Rng) -> Option<Built<slab::Input>> {
    let b = grid_box(rng);
    // A quarter-grid point strictly inside: P(tmin) is in the box, so the
    // entry is tmin itself; what a renderer returns there is the exit.
    let mut o = Vec3::ZERO;
    for i in 0..3 {
        let (lo, hi) = (b.min()[i], b.max()[i]);
        let quarters = ((hi - lo) * 4.0) as i64;
        o[i] = lo + rng.int(1, quarters - 1) as f32 / 4.0;
    }
    Built::one(slab_input(o, rng.direction(), b)?, Some(Location::Interior))
}

pub(crate) fn slab_nearly_parallel(rng: &mut Rng) -> Option<Built<slab::Input>> {
    let (b, aim, o) = slab_aim(rng, 2);
    let mut d = aim - o;
    let axis = rng.int(0, 2) as usize;
    d[axis] = rng.pick(&[1e-30f32, -1e-30, 1e-38, 3e-45, -7e-39]);
    let mut o = o;
    o[axis] = aim[axis];
    Built::one(slab_input(o, d, b)?, None)
}

pub(crate) fn slab_huge_tiny(rng: &mut Rng) -> Option<Built<slab::Input>> {
    let scale = rng.pick(&HUGE_TINY);
    let on = rng.int(1, 3) as usize;
    let (b, aim, o) = slab_aim(rng, on);
    let b = Aabb::new(b.min() * scale, b.max() * scale).ok()?;
    let (aim, o) = (aim * scale, o * scale);
    Built::one(slab_input(o, aim - o, b)?, None)
}

pub(crate) fn slab_far_offset(rng: &mut Rng) -> Option<Built<slab::Input>> {
    let offset = Vec3::splat(rng.pick(&[1e6f32, -1e6, 3.3e6]));
    let on = rng.int(1, 3) as usize;
    let (b, aim, o) = slab_aim(rng, on);
    let scale = 0.37f32;
    let b = Aabb::new(b.min() * scale + offset, b.max() * scale + offset).ok()?;
    let (aim, o) = (aim * scale + offset, o * scale + offset);
    Built::one(slab_input(o, aim - o, b)?, None)
}

/// The slab test's classes.
pub const SLAB: &[Class<slab::Input>] = &[
    Class {
        name: "random",
        about: "random box, ray aimed near it",
        build: slab_random,
    },
    Class {
        name: "corner",
        about: "ray aimed exactly at a box corner from beyond it",
        build: |r| slab_claimed(r, 3, Location::Corner),
    },
    Class {
        name: "edge",
        about: "ray aimed exactly at a point of a box edge",
        build: |r| slab_claimed(r, 2, Location::Edge),
    },
    Class {
        name: "face",
        about: "ray aimed exactly at a point of a box face",
        build: |r| slab_claimed(r, 1, Location::Face),
    },
    Class {
        name: "near_boundary",
        about: "corner/edge/face aim with the direction nudged by 1-4 ulps",
        build: slab_near,
    },
    Class {
        name: "along_face",
        about: "ray lying in a face plane (D component exactly 0)",
        build: slab_along_face,
    },
    Class {
        name: "origin_on_face",
        about: "origin exactly on a face, any direction",
        build: slab_origin_on_face,
    },
    Class {
        name: "origin_inside",
        about: "origin strictly inside the box, any direction: the entry is tmin, the exit is what renderers return",
        build: slab_origin_inside,
    },
    Class {
        name: "nearly_parallel",
        about: "ray in a face plane but for a direction component of 1e-30 or a subnormal",
        build: slab_nearly_parallel,
    },
    Class {
        name: "huge_tiny",
        about: "boundary aims scaled to 1e30 or 1e-30",
        build: slab_huge_tiny,
    },
    Class {
        name: "far_offset",
        about: "small box 1e6 from the origin, boundary aims",
        build: slab_far_offset,
    },
    Class {
        name: "hit_at_tmin",
        about: "a face aim with tmin moved onto its t (an f32): a hit at exactly tmin",
        build: |r| at_interval_end::<slab::Slab>(slab_claimed(r, 1, Location::Face)?, End::Min),
    },
    Class {
        name: "hit_at_tmax",
        about: "a face aim with tmax moved onto its t (an f32): a hit at exactly tmax",
        build: |r| at_interval_end::<slab::Slab>(slab_claimed(r, 1, Location::Face)?, End::Max),
    },
];

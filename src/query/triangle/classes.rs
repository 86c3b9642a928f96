//! The generator classes of the triangle tests (barycentric and Plücker) ([`crate::query::Classes::classes`]):
//! seeded, deterministic hard cases, built so that a class's claimed
//! placement holds exactly (see [`crate::classes`]).

use crate::classes::*;
use crate::geom::{Interval, Triangle};
use crate::query::crossing::classes::cos_sin;
use crate::query::{Location, TriangleInput};
use glam::Vec3;

pub(crate) fn grid_triangle(rng: &mut Rng) -> Option<[Vec3; 3]> {
    let v = [rng.grid3(-8, 8), rng.grid3(-8, 8), rng.grid3(-8, 8)];
    // Exact in f32 for small integers.
    ((v[1] - v[0]).cross(v[2] - v[0]) != Vec3::ZERO).then_some(v)
}

pub(crate) fn tri_input(o: Vec3, d: Vec3, v: [Vec3; 3]) -> Option<TriangleInput> {
    Some(TriangleInput {
        ray: ray(o, d)?,
        interval: Interval::default(),
        triangle: Triangle::new(v[0], v[1], v[2]).ok()?,
    })
}

/// A grid triangle, an aim point on it (`vertex`, `edge` or `interior`, all
/// exact on a quarter grid) and a grid origin off its plane.
pub(crate) fn tri_aim(rng: &mut Rng, at: Location) -> Option<([Vec3; 3], Vec3, Vec3)> {
    let v = grid_triangle(rng)?;
    let i = rng.int(0, 2) as usize;
    let (a, b) = (v[i], v[(i + 1) % 3]);
    let aim = match at {
        Location::Vertex => a,
        Location::Edge => a + (b - a) * (rng.int(1, 3) as f32 / 4.0),
        _ => (a * 2.0 + b + v[(i + 2) % 3]) / 4.0,
    };
    let o = rng.grid3(-12, 12);
    let n = (v[1] - v[0]).cross(v[2] - v[0]);
    // Not parallel: the aim is then the exact hit at t = 1.
    ((aim - o).dot(n) != 0.0).then_some((v, aim, o))
}

pub(crate) fn tri_claimed(rng: &mut Rng, at: Location) -> Option<Built<TriangleInput>> {
    let (v, aim, o) = tri_aim(rng, at)?;
    Built::one(tri_input(o, aim - o, v)?, Some(at))
}

pub(crate) fn tri_near(rng: &mut Rng) -> Option<Built<TriangleInput>> {
    let at = rng.pick(&[Location::Vertex, Location::Edge]);
    let (v, aim, o) = tri_aim(rng, at)?;
    let d = nudge3(rng, aim - o, 8);
    Built::one(tri_input(o, d, v)?, None)
}

pub(crate) fn tri_random(rng: &mut Rng) -> Option<Built<TriangleInput>> {
    let v = [
        rng.vec3(-5.0, 5.0),
        rng.vec3(-5.0, 5.0),
        rng.vec3(-5.0, 5.0),
    ];
    let o = rng.vec3(-10.0, 10.0);
    let w = [rng.range(-0.3, 1.3), rng.range(-0.3, 1.3)];
    let aim = v[0] + (v[1] - v[0]) * w[0] + (v[2] - v[0]) * w[1];
    Built::one(tri_input(o, aim - o, v)?, None)
}

/// A grid triangle in the plane `z = c`.
pub(crate) fn flat_triangle(rng: &mut Rng) -> Option<([Vec3; 3], f32)> {
    let c = rng.int(-4, 4) as f32;
    let mut v = [rng.grid3(-8, 8), rng.grid3(-8, 8), rng.grid3(-8, 8)];
    for p in &mut v {
        p.z = c;
    }
    ((v[1] - v[0]).cross(v[2] - v[0]) != Vec3::ZERO).then_some((v, c))
}

pub(crate) fn tri_parallel(rng: &mut Rng) -> Option<Built<TriangleInput>> {
    let (v, c) = flat_triangle(rng)?;
    let mut o = rng.grid3(-8, 8);
    if o.z == c {
        o.z += 1.0;
    }
    let d = Vec3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), 0.0);
    Built::one(tri_input(o, d, v)?, Some(Location::Parallel))
}

pub(crate) fn tri_in_plane(rng: &mut Rng) -> Option<Built<TriangleInput>> {
    let (v, c) = flat_triangle(rng)?;
    let mut o = rng.grid3(-8, 8);
    o.z = c;
    let target = (v[0] + v[1] + v[2]) / 3.0;
    let mut d = target - o;
    d.z = 0.0;
    Built::one(tri_input(o, d, v)?, Some(Location::Parallel))
}

pub(crate) fn tri_origin_on_plane(rng: &mut Rng) -> Option<Built<TriangleInput>> {
    let (v, _) = flat_triangle(rng)?;
    // Barycentric (1/4, 1/4): strictly inside, exact on the quarter grid.
    let o = (v[0] * 2.0 + v[1] + v[2]) / 4.0;
    let d = rng.direction();
    if d.z == 0.0 {
        return None;
    }
    Built::one(tri_input(o, d, v)?, Some(Location::Interior))
}

pub(crate) fn tri_nearly_parallel(rng: &mut Rng) -> Option<Built<TriangleInput>> {
    let (v, c) = flat_triangle(rng)?;
    let target = (v[0] + v[1] + v[2]) / 3.0;
    let mut o = rng.grid3(-8, 8);
    o.z = c + rng.pick(&[1e-30f32, -1e-30, 1e-20, 0.0]);
    let mut d = target - o;
    d.z = rng.pick(&[1e-30f32, -1e-30, 1e-38, 3e-45]);
    Built::one(tri_input(o, d, v)?, None)
}

pub(crate) fn tri_needle_sliver(rng: &mut Rng) -> Option<Built<TriangleInput>> {
    let a = rng.vec3(-4.0, 4.0);
    let b = a + rng.direction() * rng.range(1.0, 4.0);
    let c = if rng.coin() {
        // Needle: c very close to a.
        a + rng.direction() * rng.pick(&[1e-4f32, 1e-6, 1e-7])
    } else {
        // Sliver: c nearly on the line ab.
        a + (b - a) * rng.range(0.1, 0.9) + rng.direction() * rng.pick(&[1e-4f32, 1e-6, 1e-7])
    };
    let w = [rng.range(0.0, 1.0), rng.range(0.0, 1.0)];
    let aim = a + (b - a) * w[0] * (1.0 - w[1]) + (c - a) * w[1];
    let o = aim + rng.direction() * 5.0;
    Built::one(tri_input(o, aim - o, [a, b, c])?, None)
}

pub(crate) fn tri_scaled(rng: &mut Rng, scale: f32, offset: Vec3) -> Option<Built<TriangleInput>> {
    let at = rng.pick(&[Location::Vertex, Location::Edge, Location::Interior]);
    let (v, aim, o) = tri_aim(rng, at)?;
    let map = |p: Vec3| p * scale + offset;
    let (aim, o) = (map(aim), map(o));
    Built::one(tri_input(o, aim - o, v.map(map))?, None)
}

pub(crate) fn tri_huge_tiny(rng: &mut Rng) -> Option<Built<TriangleInput>> {
    let scale = rng.pick(&HUGE_TINY);
    tri_scaled(rng, scale, Vec3::ZERO)
}

pub(crate) fn tri_far_offset(rng: &mut Rng) -> Option<Built<TriangleInput>> {
    let offset = Vec3::new(1e6, -2e6, 3e6) * rng.pick(&[1.0f32, -1.0, 0.37]);
    tri_scaled(rng, 0.1, offset)
}

pub(crate) fn mesh_edge(rng: &mut Rng) -> Option<Built<TriangleInput>> {
    // Two triangles (a, b, c) and (b, a, d) sharing the edge ab. a, b and
    // the origin are on the 2^-12 grid and the aim point is a quarter of the
    // way along ab, so the direction is exact and the ray runs exactly
    // through the shared edge: the closed triangles both contain the hit.
    // c and d are general f32 points, and the f32 determinants round.
    let a = rng.fine3(-4, 4);
    let b = rng.fine3(-4, 4);
    if a == b {
        return None;
    }
    let mid = (a + b) * 0.5;
    let side = (b - a).cross(rng.direction());
    if side.length_squared() < 1e-3 {
        return None;
    }
    let c = mid + side + rng.vec3(-0.3, 0.3);
    let d = mid - side + rng.vec3(-0.3, 0.3);
    let aim = a + (b - a) * (rng.int(1, 3) as f32 / 4.0);
    let o = rng.fine3(-12, 12);
    let dir = aim - o;
    let inputs = vec![tri_input(o, dir, [a, b, c])?, tri_input(o, dir, [b, a, d])?];
    // Skip rays parallel to either plane (those hit neither, exactly).
    let pierces = |t: &[Vec3; 3]| (t[1] - t[0]).cross(t[2] - t[0]).dot(dir).abs() > 1e-3;
    (pierces(&[a, b, c]) && pierces(&[b, a, d])).then_some(Built {
        inputs,
        simple: true,
        claim: Some(Location::Edge),
    })
}

pub(crate) fn mesh_fan(rng: &mut Rng) -> Option<Built<TriangleInput>> {
    // k triangles around a shared vertex v on the 2^-12 grid, the ray from
    // an origin on the same grid exactly through v; the ring vertices are
    // general f32 points.
    let v = rng.fine3(-4, 4);
    let k = rng.int(3, 7) as usize;
    let start = rng.range(0.0, 1.0);
    let ring: Vec<Vec3> = (0..k)
        .map(|i| {
            let ang = std::f32::consts::TAU * (i as f32 + start + rng.range(-0.2, 0.2)) / k as f32;
            let (c, s) = cos_sin(ang);
            v + Vec3::new(c, s, rng.range(-0.3, 0.3)) * rng.range(0.5, 2.0)
        })
        .collect();
    let o = v + Vec3::new(
        rng.int(-2, 2) as f32,
        rng.int(-2, 2) as f32,
        rng.int(2, 8) as f32,
    );
    let dir = v - o;
    let tris: Vec<[Vec3; 3]> = (0..k).map(|i| [v, ring[i], ring[(i + 1) % k]]).collect();
    if tris
        .iter()
        .any(|t| (t[1] - t[0]).cross(t[2] - t[0]).dot(dir).abs() < 1e-3)
    {
        return None;
    }
    let inputs = tris
        .iter()
        .map(|&t| tri_input(o, dir, t))
        .collect::<Option<Vec<_>>>()?;
    Some(Built {
        inputs,
        simple: true,
        claim: Some(Location::Vertex),
    })
}

/// The classes of the two triangle tests (barycentric and Plücker).
pub const TRIANGLE: &[Class<TriangleInput>] = &[
    Class {
        name: "random",
        about: "random triangle, ray aimed near it",
        build: tri_random,
    },
    Class {
        name: "vertex",
        about: "ray aimed exactly at a vertex",
        build: |r| tri_claimed(r, Location::Vertex),
    },
    Class {
        name: "edge",
        about: "ray aimed exactly at a point of an edge",
        build: |r| tri_claimed(r, Location::Edge),
    },
    Class {
        name: "near_boundary",
        about: "vertex/edge aim with the direction nudged by 1-8 ulps",
        build: tri_near,
    },
    Class {
        name: "parallel",
        about: "ray parallel to the triangle's plane, off it",
        build: tri_parallel,
    },
    Class {
        name: "in_plane",
        about: "ray lying in the triangle's plane",
        build: tri_in_plane,
    },
    Class {
        name: "origin_on_plane",
        about: "origin exactly inside the triangle (t = 0)",
        build: tri_origin_on_plane,
    },
    Class {
        name: "nearly_parallel",
        about: "direction's normal component 1e-30 or subnormal",
        build: tri_nearly_parallel,
    },
    Class {
        name: "needle_sliver",
        about: "needle and sliver triangles",
        build: tri_needle_sliver,
    },
    Class {
        name: "huge_tiny",
        about: "boundary aims scaled to 1e30 or 1e-30",
        build: tri_huge_tiny,
    },
    Class {
        name: "far_offset",
        about: "small triangle 1e6 from the origin, boundary aims",
        build: tri_far_offset,
    },
    Class {
        name: "mesh_edge",
        about: "two triangles sharing an edge, ray exactly through the edge (watertightness)",
        build: mesh_edge,
    },
    Class {
        name: "mesh_fan",
        about: "3-7 triangles around a vertex, ray exactly through the vertex (watertightness)",
        build: mesh_fan,
    },
    Class {
        name: "hit_at_tmin",
        about: "an edge aim with tmin moved onto its t (an f32): a hit at exactly tmin",
        build: |r| at_interval_end_triangle(tri_claimed(r, Location::Edge)?, End::Min),
    },
    Class {
        name: "hit_at_tmax",
        about: "an edge aim with tmax moved onto its t (an f32): a hit at exactly tmax",
        build: |r| at_interval_end_triangle(tri_claimed(r, Location::Edge)?, End::Max),
    },
];

/// [`crate::query::at_interval_end`] for the triangle tests' input, decided
/// by their shared exact form.
fn at_interval_end_triangle(built: Built<TriangleInput>, end: End) -> Option<Built<TriangleInput>> {
    crate::query::at_interval_end_by(
        built,
        end,
        |i| super::exact_under(i, &crate::query::Conventions::default()),
        |i| crate::geom::ray_probe(&i.ray, &i.interval),
        |i, p| i.with_probe(p),
    )
}

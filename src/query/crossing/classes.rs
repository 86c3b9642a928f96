//! The generator classes of the 2D tests (crossing and winding) ([`crate::query::Classes::classes`]):
//! seeded, deterministic hard cases, built so that a class's claimed
//! placement holds exactly (see [`crate::classes`]).

use crate::classes::*;
use crate::geom::Polygon2;
use crate::query::{Location, PointInput};
use glam::Vec2;

/// The convex hull of integer points (monotone chain, exact integer
/// arithmetic), counter-clockwise; `None` if fewer than 3 hull vertices.
pub(crate) fn hull(mut pts: Vec<(i64, i64)>) -> Option<Vec<(i64, i64)>> {
    pts.sort_unstable();
    pts.dedup();
    let cross = |o: (i64, i64), a: (i64, i64), b: (i64, i64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut lower: Vec<(i64, i64)> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<(i64, i64)> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    (lower.len() >= 3).then_some(lower)
}

/// A convex counter-clockwise polygon with integer vertices in `[-8, 8]²`.
pub(crate) fn grid_convex(rng: &mut Rng) -> Option<Vec<Vec2>> {
    let n = rng.int(3, 9);
    let pts = (0..n).map(|_| (rng.int(-8, 8), rng.int(-8, 8))).collect();
    Some(
        hull(pts)?
            .into_iter()
            .map(|(x, y)| Vec2::new(x as f32, y as f32))
            .collect(),
    )
}

/// A convex polygon with f32 vertices on a jittered circle.
pub(crate) fn float_convex(rng: &mut Rng, centre: Vec2, radius: f32) -> Vec<Vec2> {
    let n = rng.int(3, 8) as usize;
    let start = rng.range(0.0, 1.0);
    (0..n)
        .map(|i| {
            let ang = std::f32::consts::TAU * (i as f32 + start + rng.range(-0.3, 0.3)) / n as f32;
            centre + Vec2::from(cos_sin(ang)) * radius
        })
        .collect()
}

pub(crate) fn point_input(point: Vec2, polygon: Vec<Vec2>) -> Option<PointInput> {
    PointInput::new(point, Polygon2::new(polygon).ok()?).ok()
}

pub(crate) fn built2(
    point: Vec2,
    polygon: Vec<Vec2>,
    simple: bool,
    claim: Option<Location>,
) -> Option<Built<PointInput>> {
    Some(Built {
        inputs: vec![point_input(point, polygon)?],
        simple,
        claim,
    })
}

pub(crate) fn quarter(rng: &mut Rng, lo: f32, hi: f32) -> f32 {
    rng.int((lo * 4.0) as i64, (hi * 4.0) as i64) as f32 / 4.0
}

pub(crate) fn poly_random(rng: &mut Rng) -> Option<Built<PointInput>> {
    let n = rng.int(3, 8);
    let poly = (0..n)
        .map(|_| Vec2::new(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0)))
        .collect();
    built2(
        Vec2::new(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0)),
        poly,
        false,
        None,
    )
}

pub(crate) fn poly_convex(rng: &mut Rng) -> Option<Built<PointInput>> {
    let radius = rng.range(0.5, 5.0);
    let poly = float_convex(rng, Vec2::ZERO, radius);
    built2(
        Vec2::new(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0)),
        poly,
        true,
        None,
    )
}

pub(crate) fn poly_on_edge(rng: &mut Rng) -> Option<Built<PointInput>> {
    let poly = grid_convex(rng)?;
    let i = rng.int(0, poly.len() as i64 - 1) as usize;
    let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
    let p = a + (b - a) * (rng.int(1, 3) as f32 / 4.0);
    built2(p, poly, true, Some(Location::Boundary))
}

pub(crate) fn poly_on_vertex(rng: &mut Rng) -> Option<Built<PointInput>> {
    let poly = grid_convex(rng)?;
    let p = rng.pick(&poly);
    built2(p, poly, true, Some(Location::Boundary))
}

pub(crate) fn poly_vertex_line(rng: &mut Rng) -> Option<Built<PointInput>> {
    let poly = grid_convex(rng)?;
    let v = rng.pick(&poly);
    built2(Vec2::new(quarter(rng, -9.0, 9.0), v.y), poly, true, None)
}

pub(crate) fn histogram(rng: &mut Rng) -> Vec<Vec2> {
    // Columns of integer height: a simple rectilinear polygon with
    // horizontal edges, and repeated vertices where neighbours are level.
    let n = rng.int(2, 6);
    let h: Vec<f32> = (0..n).map(|_| rng.int(1, 5) as f32).collect();
    let mut poly = vec![Vec2::new(0.0, 0.0), Vec2::new(n as f32, 0.0)];
    for i in (0..n as usize).rev() {
        poly.push(Vec2::new(i as f32 + 1.0, h[i]));
        poly.push(Vec2::new(i as f32, h[i]));
    }
    poly
}

pub(crate) fn poly_horizontal(rng: &mut Rng) -> Option<Built<PointInput>> {
    let poly = histogram(rng);
    let y = rng.pick(&poly).y;
    built2(Vec2::new(quarter(rng, -1.0, 7.0), y), poly, true, None)
}

pub(crate) fn poly_collinear(rng: &mut Rng) -> Option<Built<PointInput>> {
    let base = grid_convex(rng)?;
    let mut poly = Vec::with_capacity(base.len() * 2);
    for i in 0..base.len() {
        let (a, b) = (base[i], base[(i + 1) % base.len()]);
        poly.push(a);
        if rng.coin() {
            poly.push((a + b) / 2.0);
        }
    }
    let i = rng.int(0, base.len() as i64 - 1) as usize;
    let (a, b) = (base[i], base[(i + 1) % base.len()]);
    // A point on the line through an edge: on the edge, or beyond its ends.
    let p = a + (b - a) * (rng.int(-4, 8) as f32 / 4.0);
    built2(p, poly, true, None)
}

pub(crate) fn poly_repeated(rng: &mut Rng) -> Option<Built<PointInput>> {
    let base = grid_convex(rng)?;
    let mut poly = Vec::with_capacity(base.len() * 2);
    for &v in &base {
        poly.push(v);
        if rng.coin() {
            poly.push(v);
        }
    }
    let p = if rng.coin() {
        rng.pick(&base)
    } else {
        Vec2::new(quarter(rng, -8.0, 8.0), rng.pick(&base).y)
    };
    built2(p, poly, true, None)
}

/// `(cos a, sin a)`, the same on every platform: `f32::cos` and `f32::sin`
/// call the platform's libm (glibc, macOS, the wasm32 port of musl), whose
/// last bits differ, and a case generator must give the same cases for the
/// same seed everywhere (`rayproof cases`, the WebAssembly build, shards run
/// on other machines). The `libm` crate is pure Rust: one answer.
pub(crate) fn cos_sin(a: f32) -> (f32, f32) {
    (libm::cosf(a), libm::sinf(a))
}

/// The regular star polygon `{n/k}` (`k` coprime to `n`).
pub(crate) fn star(n: usize, k: usize, centre: Vec2, radius: f32, phase: f32) -> Vec<Vec2> {
    (0..n)
        .map(|i| {
            let ang = phase + std::f32::consts::TAU * ((i * k) % n) as f32 / n as f32;
            centre + Vec2::from(cos_sin(ang)) * radius
        })
        .collect()
}

pub(crate) fn poly_star(rng: &mut Rng) -> Option<Built<PointInput>> {
    let (n, k) = rng.pick(&[(5usize, 2usize), (7, 2), (7, 3), (8, 3), (9, 4)]);
    let centre = Vec2::new(rng.range(-2.0, 2.0), rng.range(-2.0, 2.0));
    let radius = rng.range(1.0, 4.0);
    let poly = star(n, k, centre, radius, rng.range(0.0, 6.3));
    let p = if rng.coin() {
        centre
    } else {
        centre + Vec2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)) * radius
    };
    built2(p, poly, false, None)
}

pub(crate) fn near_edge_point(rng: &mut Rng, poly: &[Vec2]) -> Vec2 {
    let i = rng.int(0, poly.len() as i64 - 1) as usize;
    let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
    let p = a.lerp(b, rng.range(0.0, 1.0));
    if rng.coin() {
        Vec2::new(nudge(rng, p.x, 4), nudge(rng, p.y, 4))
    } else {
        p
    }
}

pub(crate) fn poly_near_edge(rng: &mut Rng) -> Option<Built<PointInput>> {
    let radius = rng.range(0.5, 5.0);
    let poly = float_convex(rng, Vec2::ZERO, radius);
    let p = near_edge_point(rng, &poly);
    built2(p, poly, true, None)
}

pub(crate) fn poly_scaled(rng: &mut Rng, scale: f32, offset: Vec2) -> Option<Built<PointInput>> {
    let poly: Vec<Vec2> = float_convex(rng, Vec2::ZERO, 1.0)
        .into_iter()
        .map(|v| v * scale + offset)
        .collect();
    let p = near_edge_point(rng, &poly);
    built2(p, poly, true, None)
}

/// The classes of the two 2D tests (crossing and winding).
pub const POLYGON: &[Class<PointInput>] = &[
    Class {
        name: "random",
        about: "random (often self-intersecting) polygon, random point",
        build: poly_random,
    },
    Class {
        name: "convex",
        about: "convex polygon, random point",
        build: poly_convex,
    },
    Class {
        name: "on_edge",
        about: "point exactly on an edge",
        build: poly_on_edge,
    },
    Class {
        name: "on_vertex",
        about: "point exactly at a vertex",
        build: poly_on_vertex,
    },
    Class {
        name: "vertex_line",
        about: "point on the horizontal line through a vertex",
        build: poly_vertex_line,
    },
    Class {
        name: "horizontal_edges",
        about: "rectilinear polygon, point level with a horizontal edge",
        build: poly_horizontal,
    },
    Class {
        name: "collinear",
        about: "collinear vertices, point on the line through an edge",
        build: poly_collinear,
    },
    Class {
        name: "repeated",
        about: "repeated vertices, point at or level with a vertex",
        build: poly_repeated,
    },
    Class {
        name: "star",
        about: "self-intersecting star polygons {n/k}",
        build: poly_star,
    },
    Class {
        name: "near_edge",
        about: "f32 point on (or a few ulps off) an edge of an f32 polygon",
        build: poly_near_edge,
    },
    Class {
        name: "huge_tiny",
        about: "near-edge points of polygons scaled to 1e30 or 1e-30",
        build: |r| {
            let s = r.pick(&HUGE_TINY);
            poly_scaled(r, s, Vec2::ZERO)
        },
    },
    Class {
        name: "far_offset",
        about: "near-edge points of a unit polygon 1e6 from the origin",
        build: |r| {
            let o = Vec2::new(1e6, -3e6) * r.pick(&[1.0f32, 0.37, -1.0]);
            poly_scaled(r, 1.0, o)
        },
    },
];

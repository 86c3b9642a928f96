//! The toolkit a test's fuzz input is written with (feature `fuzz`):
//! coordinates that land on grids where boundaries are exact, sometimes
//! raw bits ([`Coord`]), points ([`P3`], [`P2`]), rays aimed at a point
//! and finished by zeroed or nudged direction components ([`Finish`]),
//! intervals ([`Span`]), aims at a vertex or an edge ([`Aim`]) and 2D
//! polygons, simple or not ([`PolygonFuzz`]). Each test builds its own
//! input from them (`query/<test>/fuzz.rs`); the fuzz targets reach it
//! through the registry.

use crate::geom::{Interval, Ray};
use glam::{Vec2, Vec3};

/// A coordinate: mostly on grids where boundaries are exact, sometimes raw.
#[derive(arbitrary::Arbitrary, Debug, Clone, Copy)]
pub enum Coord {
    /// A small integer.
    Grid(i8),
    /// `m / 2^k`: a dyadic on a finer grid.
    Dyadic(i16, u8),
    /// Scaled far out: `m * 2^e`, e in about ±100 (huge and tiny).
    Scaled(i8, i8),
    /// Any f32 bit pattern, NaN and infinities included.
    Bits(u32),
}

impl Coord {
    /// The f32 value.
    pub(crate) fn value(self) -> f32 {
        match self {
            Coord::Grid(i) => f32::from(i),
            Coord::Dyadic(m, k) => f32::from(m) / (1u32 << (k % 24)) as f32,
            Coord::Scaled(m, e) => f32::from(m) * 2f32.powi(i32::from(e) % 110),
            Coord::Bits(b) => f32::from_bits(b),
        }
    }
}

/// A 3D point.
#[derive(arbitrary::Arbitrary, Debug, Clone, Copy)]
pub struct P3(pub Coord, pub Coord, pub Coord);

impl P3 {
    /// The point.
    pub(crate) fn value(self) -> Vec3 {
        Vec3::new(self.0.value(), self.1.value(), self.2.value())
    }
}

/// A 2D point.
#[derive(arbitrary::Arbitrary, Debug, Clone, Copy)]
pub struct P2(pub Coord, pub Coord);

impl P2 {
    /// The point.
    pub(crate) fn value(self) -> Vec2 {
        Vec2::new(self.0.value(), self.1.value())
    }
}

/// How the ray direction is finished: zero some components by moving the
/// origin onto the aim point's coordinate, then nudge some by a few ulps.
#[derive(arbitrary::Arbitrary, Debug, Clone, Copy)]
pub struct Finish {
    /// Bits 0-2: components of the direction forced to zero.
    pub zero: u8,
    /// Bits 0-2: components nudged; bits 3-5: by how many ulps (0-7).
    pub nudge: u8,
    /// Direction of the nudge.
    pub up: bool,
}

pub(crate) fn step(x: f32, n: u8, up: bool) -> f32 {
    (0..n).fold(x, |y, _| if up { y.next_up() } else { y.next_down() })
}

/// A ray from `origin` through `aim`, finished as `f` says.
pub(crate) fn aimed(mut origin: Vec3, aim: Vec3, f: Finish) -> Option<Ray> {
    for i in 0..3 {
        if f.zero & (1 << i) != 0 {
            origin[i] = aim[i];
        }
    }
    let mut d = aim - origin;
    let n = (f.nudge >> 3) & 7;
    for i in 0..3 {
        if f.nudge & (1 << i) != 0 {
            d[i] = step(d[i], n, f.up);
        }
    }
    Ray::new(origin, d).ok()
}

/// The interval, if the input names one.
#[derive(arbitrary::Arbitrary, Debug, Clone, Copy)]
pub struct Span(pub Option<Coord>, pub Option<Coord>);

impl Span {
    pub(crate) fn value(self) -> Option<Interval> {
        Interval::new(
            self.0.map_or(0.0, Coord::value),
            self.1.map_or(f32::INFINITY, Coord::value),
        )
        .ok()
    }
}

#[derive(arbitrary::Arbitrary, Debug, Clone, Copy)]
pub enum Aim {
    /// Vertex `i mod n`.
    Vertex(u8),
    /// `k/8` of the way along edge `i mod n`.
    Edge(u8, u8),
    /// Barycentric weights `(w1, w2) / 256` of the first three vertices.
    Inside(u8, u8),
    /// Level with vertex `i` (2D: on the horizontal line through it), x free.
    Level(u8, Coord),
    /// Anywhere.
    Free(P3),
}

pub(crate) fn aim_point(aim: Aim, v: &[Vec3]) -> Vec3 {
    let n = v.len();
    match aim {
        Aim::Vertex(i) => v[usize::from(i) % n],
        Aim::Edge(i, k) => {
            let i = usize::from(i) % n;
            let (a, b) = (v[i], v[(i + 1) % n]);
            a + (b - a) * (f32::from(k % 9) / 8.0)
        }
        Aim::Inside(w1, w2) => {
            let (w1, w2) = (f32::from(w1) / 512.0, f32::from(w2) / 512.0);
            v[0] + (v[1 % n] - v[0]) * w1 + (v[2 % n] - v[0]) * w2
        }
        Aim::Level(i, x) => {
            let p = v[usize::from(i) % n];
            Vec3::new(x.value(), p.y, p.z)
        }
        Aim::Free(p) => p.value(),
    }
}

/// A polygon: raw vertices, or a star-shaped one that is simple by
/// construction.
#[derive(arbitrary::Arbitrary, Debug)]
pub enum PolygonFuzz {
    /// Any vertices.
    Raw(Vec<P2>),
    /// Integer offsets from an integer centre, sorted by exact angle,
    /// directions deduplicated, kept only if every angular gap is below π:
    /// a simple polygon.
    StarShaped((i8, i8), Vec<(i8, i8)>),
}

/// Sorts integer offsets by angle (exactly) and checks every gap is < π.
pub(crate) fn star_shaped(offsets: &[(i8, i8)]) -> Option<Vec<(i64, i64)>> {
    let mut v: Vec<(i64, i64)> = offsets
        .iter()
        .map(|&(x, y)| (i64::from(x), i64::from(y)))
        .filter(|&p| p != (0, 0))
        .collect();
    let half = |p: (i64, i64)| u8::from(p.1 < 0 || (p.1 == 0 && p.0 < 0));
    let cross = |a: (i64, i64), b: (i64, i64)| a.0 * b.1 - a.1 * b.0;
    v.sort_by(|&a, &b| half(a).cmp(&half(b)).then_with(|| 0.cmp(&cross(a, b))));
    v.dedup_by(|a, b| half(*a) == half(*b) && cross(*a, *b) == 0);
    if v.len() < 3 {
        return None;
    }
    // Every turn from one direction to the next is strictly counter-clockwise
    // by less than π.
    (0..v.len())
        .all(|i| cross(v[i], v[(i + 1) % v.len()]) > 0)
        .then_some(v)
}

pub(crate) fn polygon2(p: PolygonFuzz) -> Option<(Vec<Vec2>, bool)> {
    match p {
        PolygonFuzz::Raw(v) => Some((v.into_iter().take(24).map(P2::value).collect(), false)),
        PolygonFuzz::StarShaped((cx, cy), offsets) => {
            let v = star_shaped(&offsets[..offsets.len().min(24)])?;
            let c = Vec2::new(f32::from(cx), f32::from(cy));
            Some((
                v.into_iter()
                    .map(|(x, y)| c + Vec2::new(x as f32, y as f32))
                    .collect(),
                true,
            ))
        }
    }
}

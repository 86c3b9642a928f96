//! The hard rays of a mesh: what `rayproof cases --mesh FILE` writes for a
//! user's mesh, and the campaign's classes on a built-in one.
//!
//! Every class aims at what breaks renderers on *that* mesh:
//!
//! * `mesh_edge`: a point of a shared edge (`a + s (b − a)`, rounded to
//!   the mesh's precision), approached from the side its two faces face;
//! * `mesh_vertex`: a vertex shared by several faces, from the side they
//!   face;
//! * `silhouette`: a point of an edge whose two faces the ray sees one
//!   from the front and one from the back: it grazes the silhouette;
//! * `near_parallel`: a point inside a face, the ray nearly in its plane
//!   (a relative normal component of `10⁻³` to `10⁻⁷`);
//! * `spawn`: a secondary ray as renderers spawn shadow and reflection
//!   rays: its origin the hit point of a face computed in the mesh's
//!   precision (`a + u (b − a) + v (c − a)`, rounded), its direction away
//!   from the surface on the front side; the exact oracle says whether the
//!   ray meets its own face again (self-intersection, "acne");
//! * `random`: rays from outside the bounding box towards a random point
//!   of it.
//!
//! A ray need not pass exactly through its target: origin and direction
//! are rounded to the mesh's precision, and one rounding off an edge is
//! exactly the hard case. A case is addressed by `(seed, class, index)`,
//! so any case can be rebuilt on its own.

use super::engine::Scene;
use super::{Input, InputOf, MeshSource};
use crate::classes::{Built, Class, End, Rng};
use crate::geom::{Interval, IntervalOf, Ray, RayOf};
use crate::mesh::Mesh;
use crate::query::at_interval_end;
use glam::{DVec3, Vec3};
use std::collections::HashMap;
use std::sync::{Arc, LazyLock};

/// The class names, in order.
pub const NAMES: [&str; 6] = [
    "mesh_edge",
    "mesh_vertex",
    "silhouette",
    "near_parallel",
    "spawn",
    "random",
];

/// What the generators need to know of a mesh, computed once: its edges
/// with the faces sharing them, the faces around each vertex, its
/// bounding box.
#[derive(Debug, Clone)]
pub struct MeshInfo {
    /// Edges `(a, b)`, `a < b`, shared by exactly two faces, and the two.
    pub shared_edges: Vec<([u32; 2], [u32; 2])>,
    /// Vertices used by at least two faces.
    pub shared_vertices: Vec<u32>,
    /// Per vertex, the faces around it.
    pub faces_of: Vec<Vec<u32>>,
    /// Faces with a non-zero normal (in f64).
    pub faces: Vec<u32>,
    /// The bounding box.
    pub min: DVec3,
    /// The bounding box.
    pub max: DVec3,
}

fn v64(v: Vec3) -> DVec3 {
    DVec3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
}

impl MeshInfo {
    /// The information of `mesh`.
    pub fn of(mesh: &Mesh) -> MeshInfo {
        let mut edges: HashMap<[u32; 2], Vec<u32>> = HashMap::new();
        let mut faces_of = vec![Vec::new(); mesh.vertices().len()];
        let mut faces = Vec::new();
        for (f, t) in mesh.triangles().iter().enumerate() {
            let f = f as u32;
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                edges.entry([a.min(b), a.max(b)]).or_default().push(f);
                faces_of[t[k] as usize].push(f);
            }
            if normal(mesh, f).length_squared() > 0.0 {
                faces.push(f);
            }
        }
        let mut shared_edges: Vec<([u32; 2], [u32; 2])> = edges
            .into_iter()
            .filter(|(_, f)| f.len() == 2 && f[0] != f[1])
            .map(|(e, f)| (e, [f[0], f[1]]))
            .collect();
        shared_edges.sort();
        let shared_vertices = (0..mesh.vertices().len() as u32)
            .filter(|&v| faces_of[v as usize].len() >= 2)
            .collect();
        let (mut min, mut max) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for &v in mesh.vertices() {
            min = min.min(v64(v));
            max = max.max(v64(v));
        }
        MeshInfo {
            shared_edges,
            shared_vertices,
            faces_of,
            faces,
            min,
            max,
        }
    }

    fn extent(&self) -> f64 {
        (self.max - self.min).length().max(1e-30)
    }
}

/// The (unnormalised, f64) normal `(b − a) × (c − a)` of face `f`.
fn normal(mesh: &Mesh, f: u32) -> DVec3 {
    let [a, b, c] = mesh.triangle(f).map(v64);
    (b - a).cross(c - a)
}

/// A unit vector uniformly on the sphere.
fn unit(rng: &mut Rng) -> DVec3 {
    loop {
        let v = DVec3::new(
            rng.unit() * 2.0 - 1.0,
            rng.unit() * 2.0 - 1.0,
            rng.unit() * 2.0 - 1.0,
        );
        let l = v.length_squared();
        if l > 1e-4 && l <= 1.0 {
            return v / l.sqrt();
        }
    }
}

/// The ray from `origin` (rounded to f32) along `dir` (rounded), within the
/// default interval.
fn ray(origin: DVec3, dir: DVec3) -> Option<Ray> {
    Ray::new(origin.as_vec3(), dir.as_vec3()).ok()
}

/// A ray towards `target` arriving along `dir` (from `distance` away).
fn towards(target: DVec3, dir: DVec3, distance: f64) -> Option<Ray> {
    let dir = dir.normalize_or_zero();
    if dir == DVec3::ZERO {
        return None;
    }
    let origin = target - dir * distance;
    ray(
        origin,
        target.as_vec3().as_dvec3() - origin.as_vec3().as_dvec3(),
    )
}

/// A direction arriving at a surface of normal `n` from its front side:
/// against `n`, spread over the hemisphere.
fn incoming(rng: &mut Rng, n: DVec3) -> DVec3 {
    let n = n.normalize_or_zero();
    let mut d = unit(rng);
    if d.dot(n) > 0.0 {
        d = -d;
    }
    // Not too grazing: the hard part here is the target, not the angle.
    (d - n * 0.5).normalize_or_zero()
}

/// One case of `class` on `mesh`: the ray (and interval).
pub fn generate(
    mesh: &Mesh,
    info: &MeshInfo,
    class: &str,
    rng: &mut Rng,
) -> Option<(Ray, Interval)> {
    let dist = info.extent() * (0.5 + rng.unit() * 1.5);
    let r = match class {
        "mesh_edge" => {
            if info.shared_edges.is_empty() {
                return None;
            }
            let (e, f) = info.shared_edges[rng.int(0, info.shared_edges.len() as i64 - 1) as usize];
            let (a, b) = (
                v64(mesh.vertices()[e[0] as usize]),
                v64(mesh.vertices()[e[1] as usize]),
            );
            let s = rng.unit();
            let p = (a + (b - a) * s).as_vec3().as_dvec3();
            let n = normal(mesh, f[0]).normalize_or_zero() + normal(mesh, f[1]).normalize_or_zero();
            towards(p, incoming(rng, n), dist)?
        }
        "mesh_vertex" => {
            if info.shared_vertices.is_empty() {
                return None;
            }
            let v =
                info.shared_vertices[rng.int(0, info.shared_vertices.len() as i64 - 1) as usize];
            let n = info.faces_of[v as usize]
                .iter()
                .map(|&f| normal(mesh, f).normalize_or_zero())
                .sum::<DVec3>();
            towards(v64(mesh.vertices()[v as usize]), incoming(rng, n), dist)?
        }
        "silhouette" => {
            if info.shared_edges.is_empty() {
                return None;
            }
            let (e, f) = info.shared_edges[rng.int(0, info.shared_edges.len() as i64 - 1) as usize];
            let (a, b) = (
                v64(mesh.vertices()[e[0] as usize]),
                v64(mesh.vertices()[e[1] as usize]),
            );
            let (n1, n2) = (
                normal(mesh, f[0]).normalize_or_zero(),
                normal(mesh, f[1]).normalize_or_zero(),
            );
            // Seen along d, one face from the front and one from the back.
            let along = (b - a).normalize_or_zero();
            let d = (n2 - n1).normalize_or_zero() + along * (rng.unit() - 0.5);
            if d.dot(n1) * d.dot(n2) >= 0.0 || !d.is_finite() {
                return None;
            }
            let p = (a + (b - a) * rng.unit()).as_vec3().as_dvec3();
            towards(p, d, dist)?
        }
        "near_parallel" => {
            if info.faces.is_empty() {
                return None;
            }
            let f = info.faces[rng.int(0, info.faces.len() as i64 - 1) as usize];
            let [a, b, c] = mesh.triangle(f).map(v64);
            let (u, v) = barycentric(rng);
            let p = a + (b - a) * u + (c - a) * v;
            let n = normal(mesh, f).normalize_or_zero();
            let tangent = (unit(rng) - n * unit(rng).dot(n)).normalize_or_zero();
            let eps = 10f64.powi(-(rng.int(3, 7) as i32)) * if rng.coin() { 1.0 } else { -1.0 };
            towards(p.as_vec3().as_dvec3(), tangent + n * eps, dist)?
        }
        "spawn" => {
            if info.faces.is_empty() {
                return None;
            }
            let f = info.faces[rng.int(0, info.faces.len() as i64 - 1) as usize];
            let [a, b, c] = mesh.triangle(f);
            let (u, v) = barycentric(rng);
            // The hit point as an f32 renderer computes it.
            let p = a + (b - a) * u as f32 + (c - a) * v as f32;
            let n = normal(mesh, f).normalize_or_zero();
            let mut d = unit(rng);
            if d.dot(n) < 0.0 {
                d = -d;
            }
            Ray::new(p, d.as_vec3()).ok()?
        }
        "random" => {
            let target =
                info.min + (info.max - info.min) * DVec3::new(rng.unit(), rng.unit(), rng.unit());
            towards(target, unit(rng), dist)?
        }
        _ => return None,
    };
    Some((r, Interval::default()))
}

/// Barycentric coordinates `(u, v)` uniform over a triangle, shrunk
/// towards its interior (`u, v ≥ 0.01`, `u + v ≤ 0.99`).
fn barycentric(rng: &mut Rng) -> (f64, f64) {
    let (mut u, mut v) = (rng.unit(), rng.unit());
    if u + v > 1.0 {
        (u, v) = (1.0 - u, 1.0 - v);
    }
    (0.01 + 0.97 * u, 0.01 + 0.97 * v)
}

/// The campaign's mesh: an icosphere (an icosahedron subdivided once, 80
/// faces, vertices on the unit sphere rounded to f32, wound outward),
/// closed, every edge shared by two faces. Small, so that a case written
/// with it inline stays a line of a few kilobytes.
pub(crate) fn builtin() -> &'static (Arc<Scene>, MeshInfo) {
    static BUILTIN: LazyLock<(Arc<Scene>, MeshInfo)> = LazyLock::new(|| {
        let mesh = icosphere(1);
        let info = MeshInfo::of(&mesh);
        (Arc::new(Scene::new(mesh)), info)
    });
    &BUILTIN
}

/// An icosphere of `levels` subdivisions.
pub(crate) fn icosphere(levels: u32) -> Mesh {
    let p = (1.0 + 5f64.sqrt()) / 2.0;
    let mut v: Vec<DVec3> = [
        (-1.0, p, 0.0),
        (1.0, p, 0.0),
        (-1.0, -p, 0.0),
        (1.0, -p, 0.0),
        (0.0, -1.0, p),
        (0.0, 1.0, p),
        (0.0, -1.0, -p),
        (0.0, 1.0, -p),
        (p, 0.0, -1.0),
        (p, 0.0, 1.0),
        (-p, 0.0, -1.0),
        (-p, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| DVec3::new(x, y, z).normalize())
    .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
        let mut next = Vec::with_capacity(f.len() * 4);
        let mut midpoint = |a: u32, b: u32, v: &mut Vec<DVec3>| -> u32 {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                v.push(((v[a as usize] + v[b as usize]) / 2.0).normalize());
                v.len() as u32 - 1
            })
        };
        for &[a, b, c] in &f {
            let (ab, bc, ca) = (
                midpoint(a, b, &mut v),
                midpoint(b, c, &mut v),
                midpoint(c, a, &mut v),
            );
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        f = next;
    }
    Mesh::new(v.iter().map(|x| x.as_vec3()).collect(), f).expect("a valid icosphere")
}

/// A generated terrain of `n × n` cells (two triangles each, `2n²` in
/// all): heights from a sum of sines, rounded to f32, every interior edge
/// and vertex shared. The large mesh of the benchmarks (`n = 707` gives
/// 999,698 triangles).
pub fn terrain(n: u32) -> Mesh {
    let h = |i: u32, j: u32| {
        let (x, y) = (f64::from(i) / f64::from(n), f64::from(j) / f64::from(n));
        0.05 * ((x * 17.0).sin() + (y * 13.0).cos() + (x * y * 40.0).sin() * 0.5)
    };
    let w = n + 1;
    let mut v = Vec::with_capacity((w * w) as usize);
    for j in 0..w {
        for i in 0..w {
            v.push(Vec3::new(
                (f64::from(i) / f64::from(n)) as f32,
                h(i, j) as f32,
                (f64::from(j) / f64::from(n)) as f32,
            ));
        }
    }
    let mut t = Vec::with_capacity((2 * n * n) as usize);
    for j in 0..n {
        for i in 0..n {
            let a = j * w + i;
            t.push([a, a + w, a + 1]);
            t.push([a + 1, a + w, a + w + 1]);
        }
    }
    Mesh::new(v, t).expect("a valid terrain")
}

/// The campaign's inputs of a class: a case on the built-in mesh.
fn on_builtin(class: &str, rng: &mut Rng) -> Option<Built<Input>> {
    let (scene, info) = builtin();
    let (ray, interval) = generate(scene.mesh(), info, class, rng)?;
    Some(Built {
        inputs: vec![InputOf {
            scene: scene.clone(),
            source: MeshSource::Inline,
            ray,
            interval,
        }],
        simple: true,
        claim: None,
    })
}

/// How the sixteen triangles of a [`tie`] case meet at its point `V`.
#[derive(Debug, Clone, Copy)]
enum TieShape {
    /// A fan around `V`, each triangle `(V, Pₖ, Pₖ₊₁)`.
    Fan,
    /// A book: pages `(V − e, V + e, V + wₖ)` on the edge through `V`.
    Book,
    /// A stack: one triangle around `V` sixteen times, each copy with its
    /// own vertices (as a mesh of overlapping faces has).
    Stack,
}

/// Sixteen lattice directions in the plane, in angular order.
const RING: [(f32, f32); 16] = [
    (3.0, 0.0),
    (3.0, 1.0),
    (2.0, 2.0),
    (1.0, 3.0),
    (0.0, 3.0),
    (-1.0, 3.0),
    (-2.0, 2.0),
    (-3.0, 1.0),
    (-3.0, 0.0),
    (-3.0, -1.0),
    (-2.0, -2.0),
    (-1.0, -3.0),
    (0.0, -3.0),
    (1.0, -3.0),
    (2.0, -2.0),
    (3.0, -1.0),
];

/// Sixteen triangles on a small integer grid that all hold one point `V`
/// (a fan, a book or a stack), met by a ray through `V` at `t = a / b`:
/// `R = V − a u`, `D = b u` for small integers, so `R + (a/b) D = V`
/// exactly. With `dyadic` false, `t` is no float and f64 rounds it down:
/// a closest-hit search whose interval is cut at the rounded `t`, not
/// above it, loses the tied triangles of every leaf but the first. With
/// `dyadic` true, `b` is a power of two and `t` a float.
fn tie(rng: &mut Rng, shape: TieShape, dyadic: bool) -> Option<Built<Input>> {
    let v = rng.grid3(-4, 4);
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    let mut add = |corners: [Vec3; 3]| {
        let k = vertices.len() as u32;
        vertices.extend(corners);
        triangles.push([k, k + 1, k + 2]);
    };
    let lift = |rng: &mut Rng| rng.int(-2, 2) as f32;
    match shape {
        TieShape::Fan => {
            let ring: Vec<Vec3> = RING
                .iter()
                .map(|&(x, y)| v + Vec3::new(x, y, lift(rng)))
                .collect();
            for k in 0..16 {
                add([v, ring[k], ring[(k + 1) % 16]]);
            }
        }
        TieShape::Book => {
            let e = Vec3::new(0.0, 0.0, rng.int(1, 3) as f32);
            for &(x, y) in &RING {
                add([v - e, v + e, v + Vec3::new(x, y, lift(rng))]);
            }
        }
        TieShape::Stack => {
            // In the plane z − V.z = αx + βy (relative to V), which holds V.
            let (alpha, beta) = (lift(rng), lift(rng));
            let at = |x: f32, y: f32| v + Vec3::new(x, y, alpha * x + beta * y);
            let corners = [at(-2.0, -1.0), at(2.0, -1.0), at(0.0, 2.0)];
            for _ in 0..16 {
                add(corners);
            }
        }
    }
    let u = rng.grid3(-3, 3);
    (u != Vec3::ZERO).then_some(())?;
    let a = rng.int(1, 40);
    let b = if dyadic {
        1i64 << rng.int(0, 4)
    } else {
        let b = rng.int(3, 41);
        // f64 rounds a / b down: a − fl(a/b) · b > 0, exactly by fma.
        let r = a as f64 / b as f64;
        ((-r).mul_add(b as f64, a as f64) > 0.0).then_some(b)?
    };
    let ray = Ray::new(v - u * a as f32, u * b as f32).ok()?;
    let scene = Scene::new(Mesh::new(vertices, triangles).ok()?);
    Some(Built {
        inputs: vec![InputOf {
            scene: Arc::new(scene),
            source: MeshSource::Inline,
            ray,
            interval: Interval::default(),
        }],
        simple: true,
        claim: None,
    })
}

/// One face of 4 to 16 vertices, read from OBJ text as a modeller writes
/// it (`f 1 2 3 4 …`): a convex lattice polygon (vertices of [`RING`] in
/// angular order) in a tilted plane `z = αx + βy + c`, which the OBJ
/// reader splits into a fan. The ray aims at a dyadic point strictly inside
/// one triangle of the fan, so the closed face is hit in its interior (the
/// claim): a wrong split leaves a hole there.
fn obj_polygon(rng: &mut Rng) -> Option<Built<Input>> {
    let n = rng.pick(&[4usize, 5, 6, 8, 16]);
    // n of the 16 ring points, in angular order.
    let mut keep: Vec<usize> = (0..16).collect();
    while keep.len() > n {
        let drop = rng.int(0, keep.len() as i64 - 1) as usize;
        keep.remove(drop);
    }
    let (alpha, beta, c) = (
        rng.int(-2, 2) as f32,
        rng.int(-2, 2) as f32,
        rng.int(-4, 4) as f32,
    );
    let at = |x: f32, y: f32| Vec3::new(x, y, alpha * x + beta * y + c);
    let corners: Vec<Vec3> = keep.iter().map(|&k| at(RING[k].0, RING[k].1)).collect();
    let mut obj = String::new();
    for p in &corners {
        obj += &format!("v {} {} {}\n", p.x, p.y, p.z);
    }
    obj += "f";
    for k in 1..=n {
        obj += &format!(" {k}");
    }
    obj += "\n";
    let mesh = crate::mesh::parse_obj::<f32>(&obj).ok()?;
    // A point strictly inside the fan triangle (p0, pk, pk+1).
    let k = rng.int(1, n as i64 - 2) as usize;
    let w = rng.pick(&[
        (0.25f32, 0.25f32),
        (0.5, 0.25),
        (0.25, 0.5),
        (0.125, 0.75),
        (0.375, 0.5),
    ]);
    let (p0, pk, pl) = (corners[0], corners[k], corners[k + 1]);
    // Ring points can be collinear: such a fan triangle has no inside.
    ((pk - p0).cross(pl - p0) != Vec3::ZERO).then_some(())?;
    let aim = p0 + (pk - p0) * w.0 + (pl - p0) * w.1;
    // Not parallel to the plane, whose normal is (−α, −β, 1).
    let u = rng.grid3(-3, 3);
    (u.dot(Vec3::new(-alpha, -beta, 1.0)) != 0.0).then_some(())?;
    let ray = Ray::new(aim + u, -u).ok()?;
    Some(Built {
        inputs: vec![InputOf {
            scene: Arc::new(Scene::new(mesh)),
            source: MeshSource::Inline,
            ray,
            interval: Interval::default(),
        }],
        simple: true,
        claim: Some(crate::query::Location::Interior),
    })
}

/// The campaign's classes (on the built-in mesh, the ties and the OBJ polygons on small inline meshes).
pub const CLASSES: &[Class<Input>] = &[
    Class {
        name: "mesh_edge",
        about: "a ray one rounding off a point of a shared edge",
        build: |r| on_builtin("mesh_edge", r),
    },
    Class {
        name: "mesh_vertex",
        about: "a ray through a vertex shared by five or six faces",
        build: |r| on_builtin("mesh_vertex", r),
    },
    Class {
        name: "silhouette",
        about: "a ray grazing an edge between a front and a back face",
        build: |r| on_builtin("silhouette", r),
    },
    Class {
        name: "near_parallel",
        about: "a ray nearly in a face's plane, through the face",
        build: |r| on_builtin("near_parallel", r),
    },
    Class {
        name: "spawn",
        about: "a secondary ray from an f32 hit point, away from the surface",
        build: |r| on_builtin("spawn", r),
    },
    Class {
        name: "random",
        about: "a ray from outside towards a random point of the bounding box",
        build: |r| on_builtin("random", r),
    },
    Class {
        name: "tie_fan",
        about: "16 triangles around a vertex, the ray through it at a t no float is",
        build: |r| tie(r, TieShape::Fan, false),
    },
    Class {
        name: "tie_book",
        about: "16 triangles on one edge, the ray through it at a t no float is",
        build: |r| tie(r, TieShape::Book, false),
    },
    Class {
        name: "tie_stack",
        about: "16 copies of one triangle, the ray through it at a t no float is",
        build: |r| tie(r, TieShape::Stack, false),
    },
    Class {
        name: "hit_at_tmin",
        about: "a fan, book or stack tie at a dyadic t with tmin moved onto it",
        build: |r| {
            let shape = r.pick(&[TieShape::Fan, TieShape::Book, TieShape::Stack]);
            at_interval_end::<super::ClosestHitTest>(tie(r, shape, true)?, End::Min)
        },
    },
    Class {
        name: "hit_at_tmax",
        about: "a fan, book or stack tie at a dyadic t with tmax moved onto it",
        build: |r| {
            let shape = r.pick(&[TieShape::Fan, TieShape::Book, TieShape::Stack]);
            at_interval_end::<super::ClosestHitTest>(tie(r, shape, true)?, End::Max)
        },
    },
    Class {
        name: "obj_polygon",
        about: "one OBJ face of 4 to 16 vertices (split into a fan), aimed strictly inside",
        build: obj_polygon,
    },
];

/// The margin of a closest-hit input: the least margin of the triangles'
/// own decisions (each triangle tested alone), in rounding units. A ray
/// through a shared edge or vertex has margin 0.
#[cfg(feature = "rug")]
pub(crate) fn margin(i: &Input) -> f64 {
    reference_and_margin(i).1
}

/// The rug reference's closest hit under the default conventions and the
/// [`margin`], from one rug solve of each triangle (the two share it).
#[cfg(feature = "rug")]
pub(crate) fn reference_and_margin(i: &Input) -> (super::engine::ClosestHit, f64) {
    use crate::query::triangle::reference;
    let c = crate::query::Conventions::default();
    let mut least = f64::INFINITY;
    let hit = super::engine::reference_by(i.scene.mesh(), &i.ray, &i.interval, &c, |t| {
        let (verdict, margin) = reference::reference_and_margin_of(t, c.cull);
        least = least.min(margin);
        verdict
    });
    (hit, least)
}

/// A case of `class` on a user's mesh as a query, the mesh named by
/// `source` (its path as the case will write it).
pub(crate) fn mesh_case(
    scene: &Arc<Scene>,
    info: &MeshInfo,
    source: &MeshSource,
    class: &str,
    rng: &mut Rng,
) -> Option<InputOf<f32>> {
    let (ray, interval) = generate(scene.mesh(), info, class, rng)?;
    Some(InputOf {
        scene: scene.clone(),
        source: source.clone(),
        ray: RayOf::new(ray.origin(), ray.dir()).ok()?,
        interval: IntervalOf::new(interval.tmin(), interval.tmax()).ok()?,
    })
}

/// A renderer author's own mesh as the source of cases (`rayproof cases
/// --mesh`): the mesh read once, with what the classes aim at.
pub struct OwnMesh {
    scene: Arc<Scene>,
    info: MeshInfo,
    source: MeshSource,
    stem: String,
}

impl OwnMesh {
    /// Reads the mesh at `path` (at most `max_bytes`), named `name` in the
    /// cases (its path relative to where they are read; `path` if
    /// `None`). The error is the reader's message.
    pub(crate) fn load(path: &str, name: Option<&str>, max_bytes: u64) -> Result<OwnMesh, String> {
        let loaded =
            crate::query::closest_hit::engine::load::<f32>(std::path::Path::new(path), max_bytes)
                .map_err(|e| e.to_string())?;
        let stem = std::path::Path::new(path)
            .file_stem()
            .map_or("mesh".to_string(), |s| s.to_string_lossy().into_owned());
        Ok(OwnMesh {
            info: MeshInfo::of(loaded.scene.mesh()),
            source: MeshSource::Path {
                path: name.unwrap_or(path).to_string(),
                sha256: Some(loaded.sha256.to_string()),
            },
            scene: loaded.scene,
            stem,
        })
    }

    /// Case `index` of `class` under `seed`, and its name
    /// (`STEM/CLASS/INDEX`); `None` where 64 draws found no valid case.
    pub(crate) fn case(
        &self,
        seed: u64,
        class: &str,
        index: u64,
    ) -> Option<(InputOf<f32>, String)> {
        let mut rng = Rng::for_case(seed, "closest_hit", class, index);
        let input = (0..64)
            .find_map(|_| mesh_case(&self.scene, &self.info, &self.source, class, &mut rng))?;
        Some((input, format!("{}/{class}/{index}", self.stem)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_builtin_icosphere_is_closed_and_wound_outward() {
        let (scene, info) = builtin();
        let mesh = scene.mesh();
        assert_eq!(mesh.len(), 80);
        assert_eq!(
            info.shared_edges.len(),
            120,
            "every edge shared by two faces"
        );
        for f in 0..mesh.len() as u32 {
            let c: DVec3 = mesh.triangle(f).map(v64).iter().sum::<DVec3>() / 3.0;
            assert!(normal(mesh, f).dot(c) > 0.0, "face {f} faces outward");
        }
    }

    #[test]
    fn every_class_builds_cases_that_hit_as_aimed() {
        let (scene, info) = builtin();
        for class in NAMES {
            let mut hits = 0;
            for i in 0..200 {
                let mut rng = Rng::for_case(1, "closest_hit", class, i);
                let (r, iv) = generate(scene.mesh(), info, class, &mut rng).expect("a case");
                hits += usize::from(scene.closest_hit(&r, &iv, &Default::default()).hit);
            }
            // Aimed at the surface: nearly all hit (spawned rays leave it,
            // random ones may pass beside the sphere).
            let floor = match class {
                "spawn" => 0,
                "random" | "silhouette" | "near_parallel" => 50,
                _ => 190,
            };
            assert!(hits >= floor, "{class}: {hits} of 200 hit");
        }
    }
}

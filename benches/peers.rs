//! What accuracy costs, measured side by side with the crates users pick
//! instead, on the same inputs in one run.
//!
//! For every test, two groups of [`BATCH`] inputs (sphere, plane and
//! closest_hit through the registry: [`REGISTRY_HARD`]): `TEST-generic` (random
//! rays towards random primitives, as `benches/cost.rs` always used) and
//! `TEST-hard` (the campaign's hard classes mixed: rays exactly through
//! vertices and edges, shared mesh edges, near-boundary nudges, parallel
//! rays). Each benchmark runs the whole batch; the throughput is the batch
//! size, so criterion reports time per query.
//!
//! rayproof's forms: `textbook` (the slides, f32; `*_f64` the same formula in
//! f64), `fast` (slab), the shipped forms (`pbrt`, `williams`,
//! `moller_trumbore`, `watertight`, `pnpoly`), `f32_certified`
//! (the f32 form and its certificate), `robust` (the exact verdict: f64
//! filter, exact stage when needed), `exact_stage` (the fast exact
//! arithmetic alone, no filter), `rug` (the GMP reference).
//!
//! The batch robust forms (`slab::batch`, `triangle::batch`: 4 or 8
//! lanes, one ray against several boxes or triangles, a packet of rays
//! against one, or independent queries) have their own groups,
//! `batch-slab-{generic,packet,hard}` and `batch-triangle-{…}`, with the
//! scalar f32 forms and the scalar robust form timed on the same pairs
//! (`cargo bench --bench peers -- '^batch-'`).
//!
//! Peers (with `--features peers`): parry3d 0.31 `Aabb` and `Triangle`
//! ray casts in f32 and f64 (`parry3d-f64`), geo 0.34's
//! `coordinate_position`, and exact decisions built on the `robust`
//! crate's adaptive `orient2d` / `orient3d` (Shewchuk's predicates): the
//! slab ends compared by `orient2d`, the triangle's and the polygon's fan
//! triangles' edge sides by `orient3d`, the crossing count and winding
//! number by `orient2d`. Every exact peer is checked, before timing, to
//! decide the batch exactly as rayproof's exact forms do where it decides
//! the same question (for ray_polygon: off the boundary, where the two
//! tie rules cannot differ, which the generic batch always is), so the
//! comparison is of the same answer.
//!
//! ```text
//! cargo bench --features peers --bench peers      # profile bench: codegen-units = 1
//! scripts/cost-report.sh                          # the bench, the table and the frontier plot
//! ```

use std::hint::black_box;
use std::time::Duration;

use criterion::{
    BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main, measurement::WallTime,
};
use glam::{Vec2, Vec3};
use rayproof::Query;
use rayproof::geom::{Aabb, Interval, Polygon2, Polygon3, Ray, Triangle};
use rayproof::harness::generate;
use rayproof::query::ray_polygon::{self, Rule};
use rayproof::query::slab::{self, FastRay, WilliamsRay};
use rayproof::query::{
    Conventions, PointInput, Test, TriangleInput, barycentric, crossing, plucker, triangle, winding,
};

/// Inputs per batch; every benchmark iteration runs all of them.
const BATCH: usize = 256;
/// Vertices of the 2D polygons of the generic crossing and winding inputs.
const POLY2_VERTICES: usize = 8;
/// Vertices of the 3D polygon of the generic ray_polygon inputs.
const POLY3_VERTICES: usize = 6;
/// One generic slab input in this many has an axis-parallel ray.
const SPECIAL_EVERY: usize = 16;

/// A 64-bit LCG (Knuth's MMIX constants), the high bits used for output.
struct Lcg(u64);

impl Lcg {
    fn new(seed: u64) -> Self {
        Lcg(seed ^ 0x9E37_79B9_7F4A_7C15)
    }
    fn next_u32(&mut self) -> u32 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 32) as u32
    }
    /// Uniform in `[lo, hi)`, from 24 random bits.
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        let u = (self.next_u32() >> 8) as f32 / (1u32 << 24) as f32;
        lo + (hi - lo) * u
    }
    fn vec3(&mut self, lo: f32, hi: f32) -> Vec3 {
        Vec3::new(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
    }
    fn vec2(&mut self, lo: f32, hi: f32) -> Vec2 {
        Vec2::new(self.range(lo, hi), self.range(lo, hi))
    }
}

/// A ray from a random origin in `[-4, 4]³` towards `target` jittered by up
/// to `spread`, so that a fair share of the rays hit.
fn ray_towards(rng: &mut Lcg, target: Vec3, spread: f32) -> Ray {
    loop {
        let origin = rng.vec3(-4.0, 4.0);
        let dir = target + rng.vec3(-spread, spread) - origin;
        if let Ok(ray) = Ray::new(origin, dir) {
            return ray;
        }
    }
}

fn slab_generic() -> Vec<slab::Input> {
    let mut rng = Lcg::new(1);
    (0..BATCH)
        .map(|k| {
            let min = rng.vec3(-1.0, 1.0);
            let max = min + rng.vec3(0.1, 2.0);
            let aabb = Aabb::new(min, max).unwrap();
            let mut ray = ray_towards(&mut rng, (min + max) * 0.5, 1.5);
            if k % SPECIAL_EVERY == 0 {
                let mut dir = ray.dir();
                dir[k / SPECIAL_EVERY % 3] = 0.0;
                ray = Ray::new(ray.origin(), dir).unwrap_or(ray);
            }
            slab::Input {
                ray,
                interval: Interval::default(),
                aabb,
            }
        })
        .collect()
}

fn point_generic() -> Vec<PointInput> {
    let mut rng = Lcg::new(2);
    (0..BATCH)
        .map(|_| {
            let centre = rng.vec2(-1.0, 1.0);
            let vertices = (0..POLY2_VERTICES)
                .map(|i| {
                    let angle = std::f32::consts::TAU * (i as f32 + rng.range(-0.3, 0.3))
                        / POLY2_VERTICES as f32;
                    centre + rng.range(0.3, 1.0) * Vec2::from_angle(angle)
                })
                .collect();
            PointInput::new(
                centre + rng.vec2(-1.0, 1.0),
                Polygon2::new(vertices).unwrap(),
            )
            .unwrap()
        })
        .collect()
}

fn triangle_generic() -> Vec<TriangleInput> {
    let mut rng = Lcg::new(3);
    (0..BATCH)
        .map(|_| {
            let [a, b, c] = [
                rng.vec3(-1.0, 1.0),
                rng.vec3(-1.0, 1.0),
                rng.vec3(-1.0, 1.0),
            ];
            TriangleInput {
                ray: ray_towards(&mut rng, (a + b + c) / 3.0, 0.5),
                interval: Interval::default(),
                triangle: Triangle::new(a, b, c).unwrap(),
            }
        })
        .collect()
}

/// Random rays towards random hexagons. Each polygon is exactly planar
/// (its vertices `C + αU + βV` with `U`, `V` small integer vectors and
/// `C`, `α`, `β` multiples of `2⁻¹⁰`, every sum exact in f32), so that
/// rayproof's plane (the Newell normal through `v₀`) is the plane of every
/// vertex and the orient3d peer decides the same question; the normal's
/// largest component is unique.
fn ray_polygon_generic() -> Vec<ray_polygon::Input> {
    let mut rng = Lcg::new(4);
    let grid = |x: f32| (x * 1024.0).round() / 1024.0;
    let int_vec = |rng: &mut Lcg| rng.vec3(-4.0, 4.0).round();
    (0..BATCH)
        .map(|_| {
            let centre = rng.vec3(-1.0, 1.0).map(grid);
            let (u, v) = loop {
                let (u, v) = (int_vec(&mut rng), int_vec(&mut rng));
                // A unique dominant axis of the normal: integer normals tie
                // often, and a tie is a hard case (the filter leaves the
                // projection to the exact stage), not a generic one.
                let n = u.cross(v).abs();
                let mut sorted = n.to_array();
                sorted.sort_by(f32::total_cmp);
                if n.length() > 4.0 && sorted[2] > sorted[1] {
                    break (u, v);
                }
            };
            // Scaled so that the hexagon spans about 0.3 to 1.0.
            let radius = rng.range(0.3, 1.0) / u.length().max(v.length());
            let vertices = (0..POLY3_VERTICES)
                .map(|i| {
                    let (s, c) =
                        (std::f32::consts::TAU * i as f32 / POLY3_VERTICES as f32).sin_cos();
                    centre + grid(radius * c) * u + grid(radius * s) * v
                })
                .collect();
            ray_polygon::Input {
                ray: ray_towards(&mut rng, centre, 0.8),
                interval: Interval::default(),
                polygon: Polygon3::new(vertices).unwrap(),
                rule: Rule::Crossing,
            }
        })
        .collect()
}

/// The hard classes of each test whose inputs the `hard` groups mix.
pub const HARD_CLASSES: [(&str, &[&str]); 4] = [
    (
        "slab",
        &["corner", "edge", "face", "near_boundary", "along_face"],
    ),
    (
        "barycentric",
        &[
            "vertex",
            "edge",
            "near_boundary",
            "parallel",
            "mesh_edge",
            "mesh_fan",
        ],
    ),
    (
        "crossing",
        &["on_edge", "on_vertex", "near_edge", "vertex_line"],
    ),
    (
        "ray_polygon",
        &["vertex", "edge", "near_boundary", "parallel"],
    ),
];

/// `BATCH` queries of the hard classes of `test`, round robin, every
/// member of a mesh group kept.
fn hard(test: &str) -> Vec<Query> {
    let classes = HARD_CLASSES
        .iter()
        .find(|(t, _)| *t == test)
        .expect("a test with hard classes")
        .1;
    let mut out = Vec::new();
    let mut index = 0;
    while out.len() < BATCH {
        for class in classes {
            if let Some(g) = generate::generate(test, class, 7, index) {
                out.extend(g.queries);
            }
        }
        index += 1;
    }
    out.truncate(BATCH);
    out
}

/// [`hard`] as the inputs of one test (`pick` takes its variant).
fn hard_inputs<T>(test: &str, pick: fn(Query) -> Option<T>) -> Vec<T> {
    hard(test)
        .into_iter()
        .map(|q| pick(q).expect("a query of the test it was generated for"))
        .collect()
}

fn slab_hard() -> Vec<slab::Input> {
    hard_inputs("slab", |q| {
        if let Query::Slab(i) = q {
            Some(i)
        } else {
            None
        }
    })
}

fn triangle_hard() -> Vec<TriangleInput> {
    hard_inputs("barycentric", |q| {
        if let Query::Barycentric(i) = q {
            Some(i)
        } else {
            None
        }
    })
}

fn point_hard() -> Vec<PointInput> {
    hard_inputs("crossing", |q| {
        if let Query::Crossing(i) = q {
            Some(i)
        } else {
            None
        }
    })
}

fn ray_polygon_hard() -> Vec<ray_polygon::Input> {
    hard_inputs("ray_polygon", |q| {
        if let Query::RayPolygon(i) = q {
            Some(i)
        } else {
            None
        }
    })
}

/// Times `f` over the whole batch `inputs` as benchmark `name` of `group`.
fn bench_batch<I, R>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    inputs: &[I],
    f: impl Fn(&I) -> R,
) {
    group.bench_function(name, |b| {
        b.iter(|| {
            for input in inputs {
                black_box(f(black_box(input)));
            }
        })
    });
}

fn group<'a>(c: &'a mut Criterion, name: &str) -> BenchmarkGroup<'a, WallTime> {
    let mut g = c.benchmark_group(name);
    g.throughput(Throughput::Elements(BATCH as u64));
    g
}

/// How the batch decides, printed so that a reader can see the mix.
fn report_mix(name: &str, hits: usize, textbook_wrong: usize) {
    eprintln!(
        "{name}: {BATCH} inputs, {hits} exact hits, {textbook_wrong} where the f32 textbook form is wrong"
    );
}

fn slab_benches(c: &mut Criterion, mix: &str, inputs: &[slab::Input]) {
    let fast_inputs: Vec<(FastRay, Aabb)> = inputs
        .iter()
        .map(|i| (FastRay::new(&i.ray, &i.interval), i.aabb))
        .collect();
    let hits = inputs.iter().filter(|i| slab::robust(i).hit).count();
    let wrong = inputs
        .iter()
        .filter(|i| slab::robust(i).hit != slab::textbook(i).is_some())
        .count();
    report_mix(&format!("slab-{mix}"), hits, wrong);
    #[cfg(feature = "peers")]
    peers::check_slab(inputs);
    let mut g = group(c, &format!("slab-{mix}"));
    bench_batch(&mut g, "textbook", inputs, slab::textbook);
    bench_batch(&mut g, "textbook_f64", inputs, slab::textbook_f64);
    bench_batch(&mut g, "fast", &fast_inputs, |(ray, aabb)| {
        slab::fast(ray, aabb)
    });
    bench_batch(&mut g, "pbrt", inputs, slab::pbrt);
    let williams_inputs: Vec<(WilliamsRay, Aabb, f32, f32)> = inputs
        .iter()
        .map(|i| {
            let r = WilliamsRay::new(&i.ray);
            (r, i.aabb, i.interval.tmin(), i.interval.tmax())
        })
        .collect();
    bench_batch(&mut g, "williams", &williams_inputs, |(r, aabb, t0, t1)| {
        slab::williams(r, aabb, *t0, *t1)
    });
    bench_batch(&mut g, "f32_certified", inputs, |i| {
        (slab::textbook(i), slab::textbook_certified(i))
    });
    bench_batch(&mut g, "robust", inputs, slab::robust);
    bench_batch(&mut g, "exact_stage", inputs, |i| {
        slab::robust_exact::<f32>(&slab::Coords::of(i), false)
    });
    bench_batch(&mut g, "rug", inputs, slab::reference);
    #[cfg(feature = "peers")]
    peers::slab(&mut g, inputs);
    g.finish();
}

fn triangle_benches(c: &mut Criterion, mix: &str, inputs: &[TriangleInput]) {
    let hits = inputs.iter().filter(|i| barycentric::robust(i).hit).count();
    let wrong = inputs
        .iter()
        .filter(|i| barycentric::robust(i).hit != barycentric::textbook(i).is_some())
        .count();
    report_mix(&format!("triangle-{mix}"), hits, wrong);
    #[cfg(feature = "peers")]
    peers::check_triangle(inputs);
    let mut g = group(c, &format!("triangle-{mix}"));
    bench_batch(&mut g, "barycentric", inputs, barycentric::textbook);
    bench_batch(&mut g, "plucker", inputs, plucker::textbook);
    bench_batch(&mut g, "barycentric_f64", inputs, barycentric::textbook_f64);
    bench_batch(&mut g, "plucker_f64", inputs, plucker::textbook_f64);
    bench_batch(
        &mut g,
        "moller_trumbore",
        inputs,
        barycentric::moller_trumbore,
    );
    bench_batch(&mut g, "watertight", inputs, barycentric::watertight);
    bench_batch(&mut g, "barycentric_certified", inputs, |i| {
        (barycentric::textbook(i), barycentric::textbook_certified(i))
    });
    bench_batch(&mut g, "plucker_certified", inputs, |i| {
        (plucker::textbook(i), plucker::textbook_certified(i))
    });
    bench_batch(&mut g, "moller_trumbore_certified", inputs, |i| {
        (
            barycentric::moller_trumbore(i),
            barycentric::moller_trumbore_certified(i),
        )
    });
    bench_batch(&mut g, "watertight_certified", inputs, |i| {
        (
            barycentric::watertight(i),
            barycentric::watertight_certified(i),
        )
    });
    bench_batch(&mut g, "robust", inputs, barycentric::robust);
    bench_batch(&mut g, "exact_stage", inputs, |i| {
        triangle::robust_exact::<f32>(&triangle::query_of(i, Default::default()), false)
    });
    bench_batch(&mut g, "rug_barycentric", inputs, barycentric::reference);
    bench_batch(&mut g, "rug_plucker", inputs, plucker::exact_verdict);
    #[cfg(feature = "peers")]
    peers::triangle(&mut g, inputs);
    g.finish();
}

fn point_benches(c: &mut Criterion, mix: &str, inputs: &[PointInput]) {
    let hits = inputs.iter().filter(|i| crossing::robust(i).hit).count();
    let wrong = inputs
        .iter()
        .filter(|i| crossing::robust(i).hit != (crossing::textbook(i).crossings % 2 == 1))
        .count();
    report_mix(&format!("point-{mix}"), hits, wrong);
    #[cfg(feature = "peers")]
    peers::check_point(inputs);
    let mut g = group(c, &format!("point-{mix}"));
    bench_batch(&mut g, "crossing", inputs, crossing::textbook);
    bench_batch(&mut g, "crossing_f64", inputs, crossing::textbook_f64);
    bench_batch(&mut g, "pnpoly", inputs, crossing::pnpoly);
    bench_batch(&mut g, "winding", inputs, winding::textbook);
    bench_batch(&mut g, "winding_f64", inputs, winding::textbook_f64);
    bench_batch(&mut g, "angle_sum", inputs, winding::angle_sum);
    bench_batch(&mut g, "crossing_certified", inputs, |i| {
        (crossing::textbook(i), crossing::textbook_certified(i))
    });
    bench_batch(&mut g, "robust", inputs, crossing::robust);
    bench_batch(&mut g, "exact_stage", inputs, |i| {
        let v = i.polygon().vertices();
        let p = i.point();
        let f = |v: Vec2| [f64::from(v.x), f64::from(v.y)];
        let mut n = 0i64;
        for k in 0..v.len() {
            n += i64::from(crossing::orient_sign_exact(
                f(p),
                f(v[k]),
                f(v[(k + 1) % v.len()]),
            ));
        }
        n
    });
    bench_batch(&mut g, "rug", inputs, crossing::reference);
    #[cfg(feature = "peers")]
    peers::point(&mut g, inputs);
    g.finish();
}

fn ray_polygon_benches(c: &mut Criterion, mix: &str, inputs: &[ray_polygon::Input]) {
    let hits = inputs.iter().filter(|i| ray_polygon::robust(i).hit).count();
    let wrong = inputs
        .iter()
        .filter(|i| ray_polygon::robust(i).hit != ray_polygon::textbook(i).hit)
        .count();
    report_mix(&format!("ray_polygon-{mix}"), hits, wrong);
    #[cfg(feature = "peers")]
    peers::check_ray_polygon(inputs, mix == "generic");
    let mut g = group(c, &format!("ray_polygon-{mix}"));
    bench_batch(&mut g, "textbook", inputs, ray_polygon::textbook);
    bench_batch(&mut g, "f32_certified", inputs, |i| {
        (ray_polygon::textbook(i), ray_polygon::textbook_certified(i))
    });
    bench_batch(&mut g, "robust", inputs, ray_polygon::robust);
    bench_batch(&mut g, "exact_stage", inputs, |i| {
        ray_polygon::robust_exact::<f32, _>(&ray_polygon::query_of(i, Default::default()), false)
    });
    bench_batch(&mut g, "rug", inputs, ray_polygon::exact_verdict);
    #[cfg(feature = "peers")]
    peers::ray_polygon(&mut g, inputs);
    g.finish();
}

fn bench_slab(c: &mut Criterion) {
    slab_benches(c, "generic", &slab_generic());
    slab_benches(c, "hard", &slab_hard());
}

fn bench_triangle(c: &mut Criterion) {
    triangle_benches(c, "generic", &triangle_generic());
    triangle_benches(c, "hard", &triangle_hard());
}

fn bench_point(c: &mut Criterion) {
    point_benches(c, "generic", &point_generic());
    point_benches(c, "hard", &point_hard());
}

fn bench_ray_polygon(c: &mut Criterion) {
    ray_polygon_benches(c, "generic", &ray_polygon_generic());
    ray_polygon_benches(c, "hard", &ray_polygon_hard());
}

/// The tests benched through the registry alone (no hand-made generic
/// inputs, no peer): `TEST-generic` is the generator's `random` class,
/// `TEST-hard` the classes of [`REGISTRY_HARD`]; every form of
/// [`Test::forms`] by its name, `robust` (the exact decision) and `rug`.
const REGISTRY_HARD: [(&str, &[&str]); 3] = [
    (
        "sphere",
        &[
            "tangent",
            "near_tangent",
            "origin_on_surface",
            "huge_radius",
        ],
    ),
    (
        "plane",
        &["parallel", "in_plane", "origin_on_plane", "nearly_parallel"],
    ),
    (
        "closest_hit",
        &["mesh_edge", "mesh_vertex", "silhouette", "spawn"],
    ),
];

/// `BATCH` inputs of `test` from `classes`, round robin.
fn registry_inputs<T: Test>(
    test: &str,
    classes: &[&str],
    extract: fn(Query) -> Option<T::Input<f32>>,
) -> Vec<T::Input<f32>> {
    let mut out = Vec::new();
    let mut index = 0;
    while out.len() < BATCH {
        for class in classes {
            if let Some(g) = generate::generate(test, class, 7, index) {
                out.extend(g.queries.into_iter().filter_map(extract));
            }
        }
        index += 1;
    }
    out.truncate(BATCH);
    out
}

fn registry_benches<T: Test>(c: &mut Criterion, extract: fn(Query) -> Option<T::Input<f32>>) {
    let test = T::NAME;
    let hard = REGISTRY_HARD
        .iter()
        .find(|(t, _)| *t == test)
        .expect("a registry test with hard classes")
        .1;
    let exact = Conventions::default();
    for (mix, classes) in [("generic", &["random"][..]), ("hard", hard)] {
        let inputs = registry_inputs::<T>(test, classes, extract);
        let hits = inputs.iter().filter(|i| T::robust(i, &exact).hit).count();
        let first = &T::forms()[0];
        let wrong = inputs
            .iter()
            .filter(|i| T::robust(i, &exact).hit != (first.run)(i).hit)
            .count();
        report_mix(&format!("{test}-{mix}"), hits, wrong);
        let mut g = group(c, &format!("{test}-{mix}"));
        for form in T::forms() {
            bench_batch(&mut g, form.name, &inputs, form.run);
        }
        bench_batch(&mut g, "robust", &inputs, |i| T::robust(i, &exact));
        bench_batch(&mut g, "rug", &inputs, |i| T::reference(i, &exact));
        g.finish();
    }
}

fn bench_sphere(c: &mut Criterion) {
    registry_benches::<rayproof::query::sphere::SphereTest>(c, |q| match q {
        Query::Sphere(i) => Some(i),
        _ => None,
    });
}

fn bench_plane(c: &mut Criterion) {
    registry_benches::<rayproof::query::plane::PlaneTest>(c, |q| match q {
        Query::Plane(i) => Some(i),
        _ => None,
    });
}

fn bench_closest_hit(c: &mut Criterion) {
    registry_benches::<rayproof::query::closest_hit::ClosestHitTest>(c, |q| match q {
        Query::ClosestHit(i) => Some(i),
        _ => None,
    });
}

/// Batch groups: queries per batch group, as [`BATCH`], cut into lanes.
const LANE_GROUP: usize = 8;

/// The batch forms' generic inputs, `BATCH` (ray, box) pairs in
/// [`BATCH`]` / 8` groups of 8 that share a ray (a BVH node's children):
/// boxes as `slab_generic`'s around a common centre, the ray aimed near
/// it; one group's ray in [`SPECIAL_EVERY`] has an axis-parallel
/// direction.
fn slab_shared_ray() -> Vec<slab::Input> {
    let mut rng = Lcg::new(5);
    let mut out = Vec::new();
    for g in 0..BATCH / LANE_GROUP {
        let centre = rng.vec3(-1.0, 1.0);
        let mut ray = ray_towards(&mut rng, centre, 1.5);
        if g % SPECIAL_EVERY == 0 {
            let mut dir = ray.dir();
            dir[g % 3] = 0.0;
            ray = Ray::new(ray.origin(), dir).unwrap_or(ray);
        }
        for _ in 0..LANE_GROUP {
            let min = centre + rng.vec3(-1.0, 1.0);
            let max = min + rng.vec3(0.1, 2.0);
            out.push(slab::Input {
                ray,
                interval: Interval::default(),
                aabb: Aabb::new(min, max).unwrap(),
            });
        }
    }
    out
}

/// `BATCH` pairs in groups of 8 rays against one box (a packet): rays
/// aimed near the box's centre from random origins.
fn slab_shared_box() -> Vec<slab::Input> {
    let mut rng = Lcg::new(6);
    let mut out = Vec::new();
    for _ in 0..BATCH / LANE_GROUP {
        let min = rng.vec3(-1.0, 1.0);
        let max = min + rng.vec3(0.1, 2.0);
        let aabb = Aabb::new(min, max).unwrap();
        for _ in 0..LANE_GROUP {
            out.push(slab::Input {
                ray: ray_towards(&mut rng, (min + max) * 0.5, 1.5),
                interval: Interval::default(),
                aabb,
            });
        }
    }
    out
}

/// `BATCH` triangle inputs in groups of 8 that share a ray (a BVH
/// leaf's triangles, and a neighbour's): triangles of size about 1 around
/// a common centre, the ray aimed near it.
fn triangle_shared_ray() -> Vec<TriangleInput> {
    let mut rng = Lcg::new(7);
    let mut out = Vec::new();
    for _ in 0..BATCH / LANE_GROUP {
        let centre = rng.vec3(-1.0, 1.0);
        let ray = ray_towards(&mut rng, centre, 0.5);
        for _ in 0..LANE_GROUP {
            let [a, b, c] = [
                centre + rng.vec3(-0.6, 0.6),
                centre + rng.vec3(-0.6, 0.6),
                centre + rng.vec3(-0.6, 0.6),
            ];
            out.push(TriangleInput {
                ray,
                interval: Interval::default(),
                triangle: Triangle::new(a, b, c).unwrap(),
            });
        }
    }
    out
}

/// `BATCH` triangle inputs in groups of 8 rays against one triangle.
fn triangle_shared_triangle() -> Vec<TriangleInput> {
    let mut rng = Lcg::new(8);
    let mut out = Vec::new();
    for _ in 0..BATCH / LANE_GROUP {
        let [a, b, c] = [
            rng.vec3(-1.0, 1.0),
            rng.vec3(-1.0, 1.0),
            rng.vec3(-1.0, 1.0),
        ];
        let triangle = Triangle::new(a, b, c).unwrap();
        for _ in 0..LANE_GROUP {
            out.push(TriangleInput {
                ray: ray_towards(&mut rng, (a + b + c) / 3.0, 0.5),
                interval: Interval::default(),
                triangle,
            });
        }
    }
    out
}

/// How the batch forms read a group of inputs.
#[derive(Clone, Copy, PartialEq)]
enum Lanes {
    /// The first input's ray against every input's primitive.
    SharedRay,
    /// Every input's ray against the first input's primitive.
    SharedPrimitive,
    /// Input by input.
    Each,
}

/// The batch slab forms at `N` lanes on `inputs` (grouped by `N`), every
/// lane checked against the scalar robust form before timing.
fn slab_batch_bench<const N: usize>(
    g: &mut BenchmarkGroup<'_, WallTime>,
    inputs: &[slab::Input],
    lanes: Lanes,
) {
    use slab::batch::{self, BoxRay, Boxes, Rays};
    type Prepared<const N: usize> = (BoxRay, Boxes<N>, Rays<N>, [f64; 3], [f64; 3]);
    let prepared: Vec<Prepared<N>> = inputs
        .chunks(N)
        .map(|c| {
            let q = slab::Coords::of(&c[0]);
            (
                BoxRay::of(&c[0]),
                Boxes::of_inputs(c),
                Rays::of_inputs(c),
                q.min,
                q.max,
            )
        })
        .collect();
    let run = |(ray, boxes, rays, min, max): &Prepared<N>| match lanes {
        Lanes::SharedRay => batch::boxes::<f32, N>(ray, boxes),
        Lanes::SharedPrimitive => batch::packet::<f32, N>(rays, *min, *max),
        Lanes::Each => batch::each::<f32, N>(rays, boxes),
    };
    for (c, p) in inputs.chunks(N).zip(&prepared) {
        let hits = run(p);
        for (k, i) in c.iter().enumerate() {
            let i = match lanes {
                Lanes::SharedRay => slab::Input {
                    ray: c[0].ray,
                    interval: c[0].interval,
                    ..*i
                },
                Lanes::SharedPrimitive => slab::Input {
                    aabb: c[0].aabb,
                    ..*i
                },
                Lanes::Each => *i,
            };
            assert_eq!(hits.get(k), slab::robust(&i), "lane {k} of {N}: {i:?}");
        }
    }
    let name = match lanes {
        Lanes::SharedRay => "boxes",
        Lanes::SharedPrimitive => "packet",
        Lanes::Each => "each",
    };
    bench_batch(g, &format!("robust_{name}_x{N}"), &prepared, run);
}

/// The batch slab forms against the scalar f32 forms and the scalar
/// robust form, on the same (ray, box) pairs, per query.
fn slab_batch_benches(c: &mut Criterion, mix: &str, inputs: &[slab::Input], lanes: Lanes) {
    let inputs: Vec<slab::Input> = match lanes {
        // Each lane the pair the batch form decides.
        Lanes::SharedRay => inputs
            .chunks(LANE_GROUP)
            .flat_map(|c| {
                c.iter().map(|i| slab::Input {
                    ray: c[0].ray,
                    interval: c[0].interval,
                    ..*i
                })
            })
            .collect(),
        Lanes::SharedPrimitive => inputs
            .chunks(LANE_GROUP)
            .flat_map(|c| {
                c.iter().map(|i| slab::Input {
                    aabb: c[0].aabb,
                    ..*i
                })
            })
            .collect(),
        Lanes::Each => inputs.to_vec(),
    };
    let hits = inputs.iter().filter(|i| slab::robust(i).hit).count();
    let wrong = inputs
        .iter()
        .filter(|i| slab::robust(i).hit != slab::textbook(i).is_some())
        .count();
    report_mix(&format!("batch-slab-{mix}"), hits, wrong);
    let fast_inputs: Vec<(FastRay, Aabb)> = inputs
        .iter()
        .map(|i| (FastRay::new(&i.ray, &i.interval), i.aabb))
        .collect();
    let mut g = group(c, &format!("batch-slab-{mix}"));
    bench_batch(&mut g, "textbook", &inputs, slab::textbook);
    bench_batch(&mut g, "fast", &fast_inputs, |(ray, aabb)| {
        slab::fast(ray, aabb)
    });
    bench_batch(&mut g, "robust", &inputs, slab::robust);
    slab_batch_bench::<4>(&mut g, &inputs, lanes);
    slab_batch_bench::<8>(&mut g, &inputs, lanes);
    g.finish();
}

/// The batch triangle forms at `N` lanes, checked as [`slab_batch_bench`].
fn triangle_batch_bench<const N: usize>(
    g: &mut BenchmarkGroup<'_, WallTime>,
    inputs: &[TriangleInput],
    lanes: Lanes,
) {
    use triangle::batch::{self, Rays, TriangleRay, Triangles};
    type Prepared<const N: usize> = (TriangleRay, Triangles<N>, Rays<N>, [[f64; 3]; 3]);
    let prepared: Vec<Prepared<N>> = inputs
        .chunks(N)
        .map(|c| {
            let qs: Vec<triangle::Coords> = c
                .iter()
                .map(|i| triangle::query_of(i, Default::default()))
                .collect();
            (
                TriangleRay::of(&qs[0]),
                Triangles::from_fn(qs.len(), |k| qs[k].vertices),
                Rays::of(&qs),
                qs[0].vertices,
            )
        })
        .collect();
    let run = |(ray, tris, rays, tri): &Prepared<N>| match lanes {
        Lanes::SharedRay => batch::one_ray::<f32, N>(ray, tris),
        Lanes::SharedPrimitive => batch::packet::<f32, N>(rays, *tri),
        Lanes::Each => batch::each::<f32, N>(rays, tris),
    };
    for (c, p) in inputs.chunks(N).zip(&prepared) {
        let hits = run(p);
        for (k, i) in c.iter().enumerate() {
            let i = match lanes {
                Lanes::SharedRay => TriangleInput {
                    ray: c[0].ray,
                    interval: c[0].interval,
                    ..*i
                },
                Lanes::SharedPrimitive => TriangleInput {
                    triangle: c[0].triangle,
                    ..*i
                },
                Lanes::Each => *i,
            };
            assert_eq!(
                hits.get(k),
                barycentric::robust(&i),
                "lane {k} of {N}: {i:?}"
            );
        }
    }
    let name = match lanes {
        Lanes::SharedRay => "one_ray",
        Lanes::SharedPrimitive => "packet",
        Lanes::Each => "each",
    };
    bench_batch(g, &format!("robust_{name}_x{N}"), &prepared, run);
}

/// The batch triangle forms against the f32 textbook and Möller–Trumbore
/// forms and the scalar robust form, on the same pairs, per query.
fn triangle_batch_benches(c: &mut Criterion, mix: &str, inputs: &[TriangleInput], lanes: Lanes) {
    let inputs: Vec<TriangleInput> = match lanes {
        Lanes::SharedRay => inputs
            .chunks(LANE_GROUP)
            .flat_map(|c| {
                c.iter().map(|i| TriangleInput {
                    ray: c[0].ray,
                    interval: c[0].interval,
                    ..*i
                })
            })
            .collect(),
        Lanes::SharedPrimitive => inputs
            .chunks(LANE_GROUP)
            .flat_map(|c| {
                c.iter().map(|i| TriangleInput {
                    triangle: c[0].triangle,
                    ..*i
                })
            })
            .collect(),
        Lanes::Each => inputs.to_vec(),
    };
    let hits = inputs.iter().filter(|i| barycentric::robust(i).hit).count();
    let wrong = inputs
        .iter()
        .filter(|i| barycentric::robust(i).hit != barycentric::moller_trumbore(i).is_some())
        .count();
    report_mix(&format!("batch-triangle-{mix}"), hits, wrong);
    let mut g = group(c, &format!("batch-triangle-{mix}"));
    bench_batch(&mut g, "barycentric", &inputs, barycentric::textbook);
    bench_batch(
        &mut g,
        "moller_trumbore",
        &inputs,
        barycentric::moller_trumbore,
    );
    bench_batch(&mut g, "robust", &inputs, barycentric::robust);
    triangle_batch_bench::<4>(&mut g, &inputs, lanes);
    triangle_batch_bench::<8>(&mut g, &inputs, lanes);
    g.finish();
}

/// The batch forms: `batch-slab-*` and `batch-triangle-*`, each with the
/// scalar f32 forms and the scalar robust form on the very pairs the
/// batch lanes decide. `generic`: one ray against 8 nearby boxes or
/// triangles (`boxes`, `one_ray`); `packet`: 8 rays against one; `hard`:
/// the hard classes' queries, lane by lane (`each`). The batch inputs are
/// in structure-of-arrays layout prepared once (as a BVH node or leaf
/// would store them; a ray's `1/D` once per ray).
fn bench_batch_forms(c: &mut Criterion) {
    slab_batch_benches(c, "generic", &slab_shared_ray(), Lanes::SharedRay);
    slab_batch_benches(c, "packet", &slab_shared_box(), Lanes::SharedPrimitive);
    slab_batch_benches(c, "hard", &slab_hard(), Lanes::Each);
    triangle_batch_benches(c, "generic", &triangle_shared_ray(), Lanes::SharedRay);
    triangle_batch_benches(
        c,
        "packet",
        &triangle_shared_triangle(),
        Lanes::SharedPrimitive,
    );
    triangle_batch_benches(c, "hard", &triangle_hard(), Lanes::Each);
}

#[cfg(feature = "peers")]
mod peers {
    //! The peer crates, and exact decisions built on the `robust` crate.

    use super::{BenchmarkGroup, WallTime, bench_batch};
    use glam::Vec3;
    use parry3d::query::RayCast;
    use parry3d_f64::query::RayCast as RayCast64;
    use rayproof::query::{PointInput, TriangleInput, crossing, ray_polygon, slab, winding};
    use robust::{Coord, Coord3D, orient2d, orient3d};

    fn pv(v: Vec3) -> parry3d::math::Vector {
        parry3d::math::Vector::new(v.x, v.y, v.z)
    }

    fn pv64(v: Vec3) -> parry3d_f64::math::Vector {
        parry3d_f64::math::Vector::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
    }

    fn c3(v: [f64; 3]) -> Coord3D<f64> {
        Coord3D {
            x: v[0],
            y: v[1],
            z: v[2],
        }
    }

    fn f3(v: Vec3) -> [f64; 3] {
        [f64::from(v.x), f64::from(v.y), f64::from(v.z)]
    }

    /// The two points of the ray's line that the `orient3d` peers take,
    /// `R` and `R + D` in f64 (exact where [`exact_sum`] holds).
    fn line(ray: &rayproof::geom::Ray) -> (Coord3D<f64>, Coord3D<f64>) {
        let (o, d) = (f3(ray.origin()), f3(ray.dir()));
        (c3(o), c3([o[0] + d[0], o[1] + d[1], o[2] + d[2]]))
    }

    /// The exact hit decision of the closed triangle from four `orient3d`
    /// calls: the ray's line against each edge (`R`, `R + D`, edge) and the
    /// origin's side of the plane. Exact when `R + D` is exact in f64,
    /// which [`check_triangle`] confirms for the batch.
    pub fn triangle_orient3d(i: &TriangleInput) -> bool {
        let [a, b, c] = i.triangle.vertices().map(|v| c3(f3(v)));
        let (o, q) = line(&i.ray);
        let s = [
            orient3d(o, q, a, b),
            orient3d(o, q, b, c),
            orient3d(o, q, c, a),
        ];
        let pos = s.iter().any(|&x| x > 0.0);
        let neg = s.iter().any(|&x| x < 0.0);
        if pos == neg {
            return false; // mixed signs, or all zero (coplanar)
        }
        // The edge signs share the sign of −n·D; t ≥ 0 iff the origin is
        // on the side of the plane the ray comes from (or on it).
        let side = orient3d(a, b, c, o);
        side == 0.0 || (side > 0.0) == neg
    }

    /// The exact slab decision (default interval `[0, ∞]`) from `orient2d`:
    /// slab ends `(X − R)/D` compared by the sign of
    /// `(Xa − Ra) Db − (Xb − Rb) Da`, as `orient2d` of `(Xa, Xb)`,
    /// `(Ra + Da, Rb + Db)`, `(Ra, Rb)`. Exact when `R + D` is exact in f64.
    pub fn slab_orient2d(i: &slab::Input) -> bool {
        let o = f3(i.ray.origin());
        let d = f3(i.ray.dir());
        let (lo, hi) = (f3(i.aabb.min()), f3(i.aabb.max()));
        // An end: (plane value X, axis k); t = (X − o_k) / d_k.
        let cmp = |(xa, a): (f64, usize), (xb, b): (f64, usize)| -> f64 {
            // sign(ta − tb) = sign((xa − oa) db − (xb − ob) da) · sign(da db)
            let det = orient2d(
                Coord { x: xa, y: xb },
                Coord {
                    x: o[a] + d[a],
                    y: o[b] + d[b],
                },
                Coord { x: o[a], y: o[b] },
            );
            det * (d[a] * d[b]).signum()
        };
        let mut near: Option<(f64, usize)> = None;
        let mut far: Option<(f64, usize)> = None;
        for k in 0..3 {
            if d[k] == 0.0 {
                if o[k] < lo[k] || o[k] > hi[k] {
                    return false;
                }
                continue;
            }
            let (entry, exit) = if d[k] > 0.0 {
                (lo[k], hi[k])
            } else {
                (hi[k], lo[k])
            };
            if near.is_none_or(|n| cmp((entry, k), n) > 0.0) {
                near = Some((entry, k));
            }
            if far.is_none_or(|f| cmp((exit, k), f) < 0.0) {
                far = Some((exit, k));
            }
        }
        let (Some(n), Some((xf, kf))) = (near, far) else {
            return false;
        };
        // The exit must be at t ≥ 0 and not before the entry.
        if (xf - o[kf]) * d[kf].signum() < 0.0 {
            return false;
        }
        cmp(n, (xf, kf)) <= 0.0
    }

    /// Exact crossing parity and winding number from `orient2d`, with
    /// rayproof's tie rules (a vertex on the ray counts as above; a point
    /// on an edge as left): one signed count decides both the crossing
    /// and the winding test, as rayproof's robust count does.
    pub fn counts_orient2d(i: &PointInput) -> (bool, i64) {
        let p = i.point();
        let v = i.polygon().vertices();
        let pc = Coord {
            x: f64::from(p.x),
            y: f64::from(p.y),
        };
        let mut odd = false;
        let mut winding = 0i64;
        let mut a = v[v.len() - 1];
        for &b in v {
            let (a_above, b_above) = (a.y >= p.y, b.y >= p.y);
            if a_above != b_above {
                let o = orient2d(
                    Coord {
                        x: f64::from(a.x),
                        y: f64::from(a.y),
                    },
                    Coord {
                        x: f64::from(b.x),
                        y: f64::from(b.y),
                    },
                    pc,
                );
                if (b_above && o >= 0.0) || (a_above && o <= 0.0) {
                    odd = !odd;
                    winding += if b_above { 1 } else { -1 };
                }
            }
            a = b;
        }
        (odd, winding)
    }

    /// The exact ray–polygon decision (default interval `[0, ∞]`) from
    /// `orient3d`, for a planar polygon: the polygon as the fan of
    /// triangles `(v₀, vᵢ, vᵢ₊₁)`; the ray's line passes through a fan
    /// triangle when the sides `orient3d(R, R + D, p, q)` of its three
    /// edges share a sign `σ`; the crossing rule counts those triangles
    /// (odd: inside), the winding rule sums their `σ` (non-zero: inside),
    /// and `t ≥ 0` is the origin's side of a triangle passed through, as
    /// in [`triangle_orient3d`]. Away from the boundary (no side zero) the
    /// count and the sum are the projected 2D test's, whatever the
    /// projection, so the peer decides rayproof's question when the
    /// polygon is planar and `R + D` is exact in f64 ([`check_ray_polygon`]
    /// confirms it on the batch). On the boundary it has a tie rule of its
    /// own (a zero side counts as positive, edge by edge; not
    /// rayproof's nudge in the projection, and not a consistent
    /// perturbation of the line either): on hard inputs it is timed, and its
    /// agreement counted, not asserted.
    pub fn ray_polygon_orient3d(i: &ray_polygon::Input) -> bool {
        let v = i.polygon.vertices();
        let (o, q) = line(&i.ray);
        let c = |k: usize| c3(f3(v[k]));
        let sign = |x: f64| if x < 0.0 { -1i8 } else { 1 };
        let v0 = c(0);
        let mut count = 0u32;
        let mut sum = 0i64;
        let mut first: Option<(usize, i8)> = None;
        // The side of the diagonal (or first edge) v₀ → vᵢ, raw and signed.
        let mut diag = orient3d(o, q, v0, c(1));
        for k in 1..v.len() - 1 {
            let edge = orient3d(o, q, c(k), c(k + 1));
            let next = orient3d(o, q, v0, c(k + 1));
            // The three edges v₀ → vₖ, vₖ → vₖ₊₁, vₖ₊₁ → v₀.
            let s = [sign(diag), sign(edge), -sign(next)];
            let coplanar = diag == 0.0 && edge == 0.0 && next == 0.0;
            if !coplanar && s[0] == s[1] && s[1] == s[2] {
                count += 1;
                sum += i64::from(s[0]);
                first.get_or_insert((k, s[0]));
            }
            diag = next;
        }
        let inside = match i.rule {
            ray_polygon::Rule::Crossing => count % 2 == 1,
            ray_polygon::Rule::Winding => sum != 0,
        };
        let Some((k, sigma)) = first.filter(|_| inside) else {
            return false;
        };
        let side = orient3d(v0, c(k), c(k + 1), o);
        side == 0.0 || (side > 0.0) == (sigma < 0)
    }

    fn exact_sum(o: Vec3, d: Vec3) -> bool {
        (0..3).all(|k| {
            let s = f64::from(o[k]) + f64::from(d[k]);
            s - f64::from(o[k]) == f64::from(d[k])
        })
    }

    /// The orient3d decision is rayproof's exact decision on every input
    /// of the batch where `R + D` is exact in f64 (where it is not, the
    /// peer decides for a ray through the rounded `R + D`; it is still
    /// timed on the same inputs). Prints the share checked.
    pub fn check_triangle(inputs: &[TriangleInput]) {
        let exact: Vec<&TriangleInput> = inputs
            .iter()
            .filter(|i| exact_sum(i.ray.origin(), i.ray.dir()))
            .collect();
        for i in &exact {
            assert_eq!(
                triangle_orient3d(i),
                rayproof::query::barycentric::robust(i).hit,
                "{i:?}"
            );
        }
        eprintln!(
            "  orient3d decision = rayproof's exact decision on the {} of {} inputs where R + D is exact",
            exact.len(),
            inputs.len()
        );
    }

    /// As [`check_triangle`], for the orient2d slab decision.
    pub fn check_slab(inputs: &[slab::Input]) {
        let exact: Vec<&slab::Input> = inputs
            .iter()
            .filter(|i| exact_sum(i.ray.origin(), i.ray.dir()))
            .collect();
        for i in &exact {
            assert_eq!(slab_orient2d(i), slab::robust(i).hit, "{i:?}");
        }
        eprintln!(
            "  orient2d decision = rayproof's exact decision on the {} of {} inputs where R + D is exact",
            exact.len(),
            inputs.len()
        );
    }

    /// The orient2d counts are rayproof's exact crossing parity and
    /// winding number on every input.
    pub fn check_point(inputs: &[PointInput]) {
        for i in inputs {
            let exact = crossing::robust_of(i, Default::default()).counts;
            let (odd, winds) = counts_orient2d(i);
            assert_eq!(
                (odd, winds),
                (exact.crossings % 2 == 1, exact.winding),
                "{i:?}"
            );
            assert_eq!(odd, crossing::robust(i).hit, "{i:?}");
            assert_eq!(winds != 0, winding::robust(i).hit, "{i:?}");
        }
        eprintln!(
            "  orient2d counts = rayproof's exact crossing parity and winding number on all {} inputs",
            inputs.len()
        );
    }

    /// Whether every vertex of the polygon lies exactly in the plane of
    /// its first three (which are not collinear).
    fn planar(p: &rayproof::geom::Polygon3) -> bool {
        let v = p.vertices();
        let c = |k: usize| c3(f3(v[k]));
        let n = glam::DVec3::from(f3(v[1])) - glam::DVec3::from(f3(v[0]));
        let m = glam::DVec3::from(f3(v[2])) - glam::DVec3::from(f3(v[0]));
        n.cross(m) != glam::DVec3::ZERO
            && (3..v.len()).all(|k| orient3d(c(0), c(1), c(2), c(k)) == 0.0)
    }

    /// The orient3d decision is rayproof's exact decision on every input
    /// of the batch with a planar polygon, the default interval and `R +
    /// D` exact in f64, whose ray's line meets no edge or fan diagonal (no
    /// side zero: off the boundary, where the two tie rules differ). With
    /// `strict`, every input must be such (the generic batch); the share
    /// is printed, and on the others the agreement is counted.
    pub fn check_ray_polygon(inputs: &[ray_polygon::Input], strict: bool) {
        let off_boundary = |i: &ray_polygon::Input| {
            let v = i.polygon.vertices();
            let (o, q) = line(&i.ray);
            let c = |k: usize| c3(f3(v[k]));
            (1..v.len()).all(|k| orient3d(o, q, c(0), c(k)) != 0.0)
                && (1..v.len() - 1).all(|k| orient3d(o, q, c(k), c(k + 1)) != 0.0)
        };
        let decided = |i: &&ray_polygon::Input| {
            planar(&i.polygon)
                && i.interval == rayproof::geom::Interval::default()
                && exact_sum(i.ray.origin(), i.ray.dir())
                && off_boundary(i)
        };
        let (same, other): (Vec<&ray_polygon::Input>, Vec<&ray_polygon::Input>) =
            inputs.iter().partition(decided);
        if strict {
            assert!(other.is_empty(), "a generic input the peer does not decide");
        }
        for i in &same {
            assert_eq!(ray_polygon_orient3d(i), ray_polygon::robust(i).hit, "{i:?}");
        }
        let agree = other
            .iter()
            .filter(|i| ray_polygon_orient3d(i) == ray_polygon::robust(i).hit)
            .count();
        eprintln!(
            "  orient3d decision = rayproof's exact decision on the {} of {} inputs off the boundary \
             (planar, R + D exact); on the other {} it agrees on {}",
            same.len(),
            inputs.len(),
            other.len(),
            agree
        );
    }

    pub fn slab(g: &mut BenchmarkGroup<'_, WallTime>, inputs: &[slab::Input]) {
        let f32s: Vec<(parry3d::query::Ray, parry3d::bounding_volume::Aabb)> = inputs
            .iter()
            .map(|i| {
                (
                    parry3d::query::Ray::new(pv(i.ray.origin()), pv(i.ray.dir())),
                    parry3d::bounding_volume::Aabb::new(pv(i.aabb.min()), pv(i.aabb.max())),
                )
            })
            .collect();
        let f64s: Vec<(parry3d_f64::query::Ray, parry3d_f64::bounding_volume::Aabb)> = inputs
            .iter()
            .map(|i| {
                (
                    parry3d_f64::query::Ray::new(pv64(i.ray.origin()), pv64(i.ray.dir())),
                    parry3d_f64::bounding_volume::Aabb::new(pv64(i.aabb.min()), pv64(i.aabb.max())),
                )
            })
            .collect();
        bench_batch(g, "parry3d", &f32s, |(r, b)| {
            b.cast_local_ray(r, f32::MAX, true)
        });
        bench_batch(g, "parry3d_f64", &f64s, |(r, b)| {
            b.cast_local_ray(r, f64::MAX, true)
        });
        bench_batch(g, "orient2d_exact", inputs, slab_orient2d);
    }

    pub fn triangle(g: &mut BenchmarkGroup<'_, WallTime>, inputs: &[TriangleInput]) {
        let f32s: Vec<(parry3d::query::Ray, parry3d::shape::Triangle)> = inputs
            .iter()
            .map(|i| {
                let [a, b, c] = i.triangle.vertices();
                (
                    parry3d::query::Ray::new(pv(i.ray.origin()), pv(i.ray.dir())),
                    parry3d::shape::Triangle::new(pv(a), pv(b), pv(c)),
                )
            })
            .collect();
        let f64s: Vec<(parry3d_f64::query::Ray, parry3d_f64::shape::Triangle)> = inputs
            .iter()
            .map(|i| {
                let [a, b, c] = i.triangle.vertices();
                (
                    parry3d_f64::query::Ray::new(pv64(i.ray.origin()), pv64(i.ray.dir())),
                    parry3d_f64::shape::Triangle::new(pv64(a), pv64(b), pv64(c)),
                )
            })
            .collect();
        bench_batch(g, "parry3d", &f32s, |(r, t)| {
            t.cast_local_ray(r, f32::MAX, true)
        });
        bench_batch(g, "parry3d_f64", &f64s, |(r, t)| {
            t.cast_local_ray(r, f64::MAX, true)
        });
        bench_batch(g, "orient3d_exact", inputs, triangle_orient3d);
    }

    pub fn point(g: &mut BenchmarkGroup<'_, WallTime>, inputs: &[PointInput]) {
        use geo::{Coord as GCoord, CoordinatePosition, LineString, Polygon};
        let f32s: Vec<(Polygon<f32>, GCoord<f32>)> = inputs
            .iter()
            .map(|i| {
                let ring: Vec<(f32, f32)> =
                    i.polygon().vertices().iter().map(|v| (v.x, v.y)).collect();
                (
                    Polygon::new(LineString::from(ring), vec![]),
                    GCoord {
                        x: i.point().x,
                        y: i.point().y,
                    },
                )
            })
            .collect();
        bench_batch(g, "geo", &f32s, |(poly, p)| poly.coordinate_position(p));
        bench_batch(g, "orient2d_exact", inputs, counts_orient2d);
    }

    pub fn ray_polygon(g: &mut BenchmarkGroup<'_, WallTime>, inputs: &[ray_polygon::Input]) {
        bench_batch(g, "orient3d_exact", inputs, ray_polygon_orient3d);
    }
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(20)
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500))
}

criterion_group! {
    name = peers;
    config = config();
    targets = bench_slab, bench_triangle, bench_point, bench_ray_polygon, bench_sphere,
        bench_plane, bench_closest_hit, bench_batch_forms
}
criterion_main!(peers);

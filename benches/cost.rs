//! The cost of exactness: every test timed in f32 and in exact rational
//! arithmetic on the same inputs.
//!
//! Each test gets a fixed, seeded batch of [`BATCH`] mostly generic inputs
//! (built with the crate's `geom` constructors, so every input is one the
//! tests accept). A criterion group named after the test holds one
//! benchmark per form; each iteration runs the whole batch, and the
//! throughput is set to the batch size so criterion reports time per query.
//!
//! ```text
//! cargo bench --bench cost
//! python3 scripts/bench-table.py
//! ```

use std::hint::black_box;
use std::time::Duration;

use criterion::{
    BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main, measurement::WallTime,
};
use glam::{Vec2, Vec3};
use rayproof::geom::{Aabb, Interval, Polygon2, Polygon3, Ray, Triangle};
use rayproof::query::ray_polygon::{self, Rule};
use rayproof::query::slab::{self, FastRay};
use rayproof::query::{PointInput, TriangleInput, barycentric, crossing, plucker, winding};

/// Inputs per test; every benchmark iteration runs all of them.
const BATCH: usize = 256;
/// Vertices of the 2D polygons of the crossing and winding tests.
const POLY2_VERTICES: usize = 8;
/// Vertices of the 3D polygon of the ray_polygon test (a hexagon).
const POLY3_VERTICES: usize = 6;
/// One input in this many is a special case (an axis-parallel ray for the
/// slab test); the rest are generic.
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

fn slab_inputs() -> Vec<slab::Input> {
    let mut rng = Lcg::new(1);
    (0..BATCH)
        .map(|k| {
            let min = rng.vec3(-1.0, 1.0);
            let max = min + rng.vec3(0.1, 2.0);
            let aabb = Aabb::new(min, max).unwrap();
            let mut ray = ray_towards(&mut rng, (min + max) * 0.5, 1.5);
            if k % SPECIAL_EVERY == 0 {
                // An axis-parallel ray: one zero direction component.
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

/// A star-shaped (hence simple) polygon of `POLY2_VERTICES` vertices at
/// random radii around a random centre, and a random point near it.
fn point_inputs() -> Vec<PointInput> {
    let mut rng = Lcg::new(2);
    (0..BATCH)
        .map(|_| {
            let centre = rng.vec2(-1.0, 1.0);
            let vertices = (0..POLY2_VERTICES)
                .map(|i| {
                    let angle = std::f32::consts::TAU * (i as f32 + rng.range(-0.3, 0.3))
                        / POLY2_VERTICES as f32;
                    let radius = rng.range(0.3, 1.0);
                    centre + radius * Vec2::from_angle(angle)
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

fn triangle_inputs() -> Vec<TriangleInput> {
    let mut rng = Lcg::new(3);
    (0..BATCH)
        .map(|_| {
            let [a, b, c] = [
                rng.vec3(-1.0, 1.0),
                rng.vec3(-1.0, 1.0),
                rng.vec3(-1.0, 1.0),
            ];
            let triangle = Triangle::new(a, b, c).unwrap();
            TriangleInput {
                ray: ray_towards(&mut rng, (a + b + c) / 3.0, 0.5),
                interval: Interval::default(),
                triangle,
            }
        })
        .collect()
}

/// A regular hexagon of random radius in a random plane, and a ray towards
/// a point near its centre; the crossing rule decides.
fn ray_polygon_inputs() -> Vec<ray_polygon::Input> {
    let mut rng = Lcg::new(4);
    (0..BATCH)
        .map(|_| {
            let centre = rng.vec3(-1.0, 1.0);
            let normal = loop {
                let n = rng.vec3(-1.0, 1.0);
                if n.length() > 0.1 {
                    break n.normalize();
                }
            };
            let u = normal.any_orthonormal_vector();
            let v = normal.cross(u);
            let radius = rng.range(0.3, 1.0);
            let vertices = (0..POLY3_VERTICES)
                .map(|i| {
                    let (s, c) =
                        (std::f32::consts::TAU * i as f32 / POLY3_VERTICES as f32).sin_cos();
                    centre + radius * (c * u + s * v)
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

/// Prints how many of the batch hit (exactly) and how many the f32 form
/// decides the same way, so the inputs can be seen to be a fair mix.
fn report_mix(test: &str, hits: usize, agree: usize) {
    eprintln!("{test}: {BATCH} inputs, {hits} exact hits, {agree} f32 answers agree with exact");
}

fn group<'a>(c: &'a mut Criterion, name: &str) -> BenchmarkGroup<'a, WallTime> {
    let mut g = c.benchmark_group(name);
    g.throughput(Throughput::Elements(BATCH as u64));
    g
}

fn bench_slab(c: &mut Criterion) {
    let inputs = slab_inputs();
    let fast_inputs: Vec<(FastRay, Aabb)> = inputs
        .iter()
        .map(|i| (FastRay::new(&i.ray, &i.interval), i.aabb))
        .collect();
    let hits = inputs.iter().filter(|i| slab::exact(i).is_some()).count();
    let agree = inputs
        .iter()
        .filter(|i| slab::exact(i).is_some() == slab::textbook(i).is_some())
        .count();
    report_mix("slab", hits, agree);
    let mut g = group(c, "slab");
    bench_batch(&mut g, "textbook", &inputs, slab::textbook);
    bench_batch(&mut g, "fast", &fast_inputs, |(ray, aabb)| {
        slab::fast(ray, aabb)
    });
    bench_batch(
        &mut g,
        "textbook_certified",
        &inputs,
        slab::textbook_certified,
    );
    bench_batch(&mut g, "fast_certified", &inputs, slab::fast_certified);
    bench_batch(&mut g, "exact", &inputs, slab::exact);
    bench_batch(&mut g, "exact_naive", &inputs, slab::exact_naive);
    g.finish();
}

fn bench_crossing(c: &mut Criterion) {
    let inputs = point_inputs();
    let odd = |n: u64| n % 2 == 1;
    let hits = inputs
        .iter()
        .filter(|i| odd(crossing::exact(i).crossings))
        .count();
    let agree = inputs
        .iter()
        .filter(|i| odd(crossing::exact(i).crossings) == odd(crossing::textbook(i).crossings))
        .count();
    report_mix("crossing", hits, agree);
    let mut g = group(c, "crossing");
    bench_batch(&mut g, "textbook", &inputs, crossing::textbook);
    bench_batch(
        &mut g,
        "textbook_certified",
        &inputs,
        crossing::textbook_certified,
    );
    bench_batch(&mut g, "exact", &inputs, crossing::exact);
    g.finish();
}

fn bench_winding(c: &mut Criterion) {
    let inputs = point_inputs();
    let hits = inputs.iter().filter(|i| winding::exact(i) != 0).count();
    let agree = inputs
        .iter()
        .filter(|i| winding::exact(i) == winding::textbook(i))
        .count();
    report_mix("winding", hits, agree);
    let mut g = group(c, "winding");
    bench_batch(&mut g, "textbook", &inputs, winding::textbook);
    bench_batch(&mut g, "angle_sum", &inputs, winding::angle_sum);
    bench_batch(
        &mut g,
        "textbook_certified",
        &inputs,
        crossing::textbook_certified,
    );
    bench_batch(&mut g, "exact", &inputs, winding::exact);
    g.finish();
}

fn bench_barycentric(c: &mut Criterion) {
    let inputs = triangle_inputs();
    let hits = inputs
        .iter()
        .filter(|i| barycentric::exact(i).is_some())
        .count();
    let agree = inputs
        .iter()
        .filter(|i| barycentric::exact(i).is_some() == barycentric::textbook(i).is_some())
        .count();
    report_mix("barycentric", hits, agree);
    let mut g = group(c, "barycentric");
    bench_batch(&mut g, "textbook", &inputs, barycentric::textbook);
    bench_batch(
        &mut g,
        "textbook_certified",
        &inputs,
        barycentric::textbook_certified,
    );
    bench_batch(&mut g, "exact", &inputs, barycentric::exact);
    g.finish();
}

fn bench_plucker(c: &mut Criterion) {
    let inputs = triangle_inputs();
    let hits = inputs
        .iter()
        .filter(|i| plucker::exact_verdict(i).hit)
        .count();
    let agree = inputs
        .iter()
        .filter(|i| plucker::exact_verdict(i).hit == plucker::textbook(i).is_some())
        .count();
    report_mix("plucker", hits, agree);
    let mut g = group(c, "plucker");
    bench_batch(&mut g, "textbook", &inputs, plucker::textbook);
    bench_batch(
        &mut g,
        "textbook_certified",
        &inputs,
        plucker::textbook_certified,
    );
    bench_batch(&mut g, "exact", &inputs, plucker::exact_verdict);
    g.finish();
}

fn bench_ray_polygon(c: &mut Criterion) {
    let inputs = ray_polygon_inputs();
    let hits = inputs
        .iter()
        .filter(|i| ray_polygon::exact_verdict(i).hit)
        .count();
    let agree = inputs
        .iter()
        .filter(|i| ray_polygon::exact_verdict(i).hit == ray_polygon::textbook(i).hit)
        .count();
    report_mix("ray_polygon", hits, agree);
    let mut g = group(c, "ray_polygon");
    bench_batch(&mut g, "textbook", &inputs, ray_polygon::textbook);
    bench_batch(
        &mut g,
        "textbook_certified",
        &inputs,
        ray_polygon::textbook_certified,
    );
    bench_batch(&mut g, "exact", &inputs, ray_polygon::exact_verdict);
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(20)
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500))
}

criterion_group! {
    name = cost;
    config = config();
    targets = bench_slab, bench_crossing, bench_winding, bench_barycentric, bench_plucker, bench_ray_polygon
}
criterion_main!(cost);

//! The exact closest-hit engine against the same hierarchy traversed in
//! f32 (the f32 slab test with a precomputed inverse, Möller–Trumbore),
//! per ray, on the bunny (3,674 triangles) and a generated terrain of
//! 999,698 triangles, with the rays `rayproof cases --mesh` aims at each
//! (every class mixed); the hierarchy's build; and `judge` of closest-hit
//! claims, per claim on one core.
//!
//! ```text
//! cargo bench --bench scene        # profile bench: codegen-units = 1
//! ```
//!
//! The build time and the bytes per triangle are printed to standard
//! error before the benchmarks run.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rayproof::Query;
use rayproof::case::{CaseOf, write_case};
use rayproof::classes::Rng;
use rayproof::geom::{Interval, Ray};
use rayproof::judge::{Options, judge_line};
use rayproof::query::Conventions;
use rayproof::query::closest_hit::classes::{MeshInfo, NAMES, generate, terrain};
use rayproof::query::closest_hit::engine::Scene;
use rayproof::query::closest_hit::{InputOf, MeshSource};
use std::hint::black_box;
use std::sync::Arc;
use std::time::Instant;

const RAYS: usize = 4096;

fn rays(scene: &Scene) -> Vec<(Ray, Interval)> {
    let info = MeshInfo::of(scene.mesh());
    let mut out = Vec::with_capacity(RAYS);
    let mut i = 0u64;
    while out.len() < RAYS {
        let class = NAMES[i as usize % NAMES.len()];
        let mut rng = Rng::for_case(3, "closest_hit", class, i);
        if let Some(r) = generate(scene.mesh(), &info, class, &mut rng) {
            out.push(r);
        }
        i += 1;
    }
    out
}

/// The f32 renderer's answer through the form registry (the hierarchy in
/// f32 with Möller–Trumbore).
fn f32_form(scene: &Arc<Scene>, ray: Ray, interval: Interval) -> rayproof::query::Answer {
    let q = Query::ClosestHit(InputOf::inline(scene.clone(), ray, interval));
    q.run_forms()[0].verdict
}

fn bench(c: &mut Criterion) {
    let bunny = rayproof::query::closest_hit::engine::load::<f32>(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/bunny.obj"),
        1 << 24,
    )
    .expect("scenes/bunny.obj")
    .scene;
    let t0 = Instant::now();
    let big_mesh = terrain(707);
    let made = t0.elapsed();
    let t1 = Instant::now();
    let big = Arc::new(Scene::new(big_mesh.clone()));
    let built = t1.elapsed();
    eprintln!(
        "terrain: {} triangles made in {:.2} s, hierarchy built in {:.2} s; {:.1} bytes per triangle (mesh and hierarchy); bunny: {:.1} bytes per triangle",
        big.mesh().len(),
        made.as_secs_f64(),
        built.as_secs_f64(),
        big.heap_bytes() as f64 / big.mesh().len() as f64,
        bunny.heap_bytes() as f64 / bunny.mesh().len() as f64,
    );
    let conventions = Conventions::default();
    for (name, scene) in [("bunny", &bunny), ("terrain_1m", &big)] {
        let rays = rays(scene);
        let mut g = c.benchmark_group(format!("closest_hit-{name}"));
        g.throughput(Throughput::Elements(RAYS as u64));
        g.bench_function("exact", |b| {
            b.iter(|| {
                for (r, i) in &rays {
                    black_box(scene.closest_hit(black_box(r), i, &conventions));
                }
            })
        });
        g.bench_function("f32_moller_trumbore", |b| {
            b.iter(|| {
                for (r, i) in &rays {
                    black_box(f32_form(scene, *black_box(r), *i));
                }
            })
        });
        g.finish();
        // judge of exact claims on this mesh (inline meshes would be
        // re-read per line: the claims name the bunny by path, the terrain
        // is judged through the same engine call above).
        if name == "bunny" {
            let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("scenes/bunny.obj")
                .to_string_lossy()
                .into_owned();
            let lines: Vec<String> = rays
                .iter()
                .take(512)
                .map(|(r, i)| {
                    let input = InputOf {
                        scene: scene.clone(),
                        source: MeshSource::Path {
                            path: path.clone(),
                            sha256: None,
                        },
                        ray: *r,
                        interval: *i,
                    };
                    let e = scene.closest_hit(r, i, &conventions);
                    let claim = match (&e.t, e.prims.first()) {
                        (Some(t), Some(p)) => {
                            format!(r#"{{"hit":true,"prim":{p},"t":{:?}}}"#, t.round::<f32>())
                        }
                        _ => r#"{"hit":false}"#.to_string(),
                    };
                    let line = write_case(&CaseOf::new(Query::ClosestHit(input)));
                    format!("{},\"claim\":{claim}}}", &line[..line.len() - 1])
                })
                .collect();
            let mut g = c.benchmark_group("judge-closest_hit-bunny");
            g.throughput(Throughput::Elements(lines.len() as u64));
            let opts = Options::default();
            g.bench_function("judge_line+row", |b| {
                let mut out = Vec::with_capacity(1 << 20);
                b.iter(|| {
                    out.clear();
                    for (k, l) in lines.iter().enumerate() {
                        let j = judge_line(k + 1, black_box(l), &opts);
                        serde_json::to_writer(&mut out, &j.row).unwrap();
                        out.push(b'\n');
                    }
                    black_box(out.len())
                })
            });
            g.finish();
        }
    }
    let mut g = c.benchmark_group("build");
    g.sample_size(10);
    g.bench_function("terrain_1m", |b| {
        b.iter(|| black_box(Scene::new(black_box(big_mesh.clone()))))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);

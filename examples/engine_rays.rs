//! The exact closest-hit engine on a file of rays, timed on one thread:
//! the Rust side of `scripts/embree-bench.py`, which runs Embree and the
//! Python module's batch call on the same rays.
//!
//! ```sh
//! cargo build --release --example engine_rays
//! target/release/examples/engine_rays scenes/bunny.obj rays.f32 [RUNS]
//! ```
//!
//! `rays.f32` holds the rays as little-endian f32, six a ray (origin,
//! direction). Each of `RUNS` runs (default 3) asks
//! `Scene::closest_hit_rounded::<f32>` (the exact closest hit, `t`
//! correctly rounded to f32) of every ray in `[0, +∞)`; prints one JSON
//! line: the rays, the hits, the least nanoseconds a ray over the runs,
//! a checksum of the answers (the sum of `prim + 1` over the hits), and
//! the boxes and triangles tested a ray.

use rayproof::geom::{Interval, Ray};
use rayproof::query::Conventions;
use std::process::ExitCode;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("engine_rays: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (Some(mesh), Some(rays)) = (args.get(1), args.get(2)) else {
        return Err("usage: engine_rays MESH.obj RAYS.f32 [RUNS]".into());
    };
    let runs: usize = args.get(3).map_or(Ok(3), |r| r.parse())?;
    let (mesh, _) = rayproof::mesh::read_obj_file::<f32>(mesh.as_ref(), 1 << 32)?;
    let scene = rayproof::Scene::new(mesh);
    let bytes = std::fs::read(rays)?;
    if bytes.len() % 24 != 0 {
        return Err(format!("{rays}: {} bytes, not six f32 a ray", bytes.len()).into());
    }
    let f: Vec<f32> = bytes
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    let rays: Vec<Ray> = f
        .chunks_exact(6)
        .enumerate()
        .map(|(i, r)| {
            Ray::new([r[0], r[1], r[2]].into(), [r[3], r[4], r[5]].into())
                .map_err(|e| format!("ray {i}: {e}"))
        })
        .collect::<Result<_, _>>()?;
    let (interval, c) = (Interval::default(), Conventions::default());
    let mut best = f64::INFINITY;
    let (mut hits, mut checksum, mut nodes, mut triangles) = (0u64, 0u64, 0u64, 0u64);
    for _ in 0..runs.max(1) {
        let start = std::time::Instant::now();
        (hits, checksum, nodes, triangles) = (0, 0, 0, 0);
        for r in &rays {
            let (h, work) = scene.closest_hit_rounded::<f32>(r, &interval, &c);
            nodes += work.nodes;
            triangles += work.triangles;
            if let Some(h) = h {
                hits += 1;
                checksum += u64::from(h.prim) + 1;
            }
        }
        best = best.min(start.elapsed().as_secs_f64());
    }
    println!(
        "{{\"rays\":{},\"hits\":{hits},\"checksum\":{checksum},\"ns_per_ray\":{:.1},\"nodes_per_ray\":{:.1},\"triangles_per_ray\":{:.1}}}",
        rays.len(),
        best * 1e9 / rays.len().max(1) as f64,
        nodes as f64 / rays.len().max(1) as f64,
        triangles as f64 / rays.len().max(1) as f64,
    );
    Ok(())
}

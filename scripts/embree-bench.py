#!/usr/bin/env python3
"""The exact closest-hit engine against Embree on the same rays, in one run.

For each mesh (the bunny; with --big also a generated terrain of 999,698
triangles, the benches' `terrain(707)`) and each ray set:

* `random`: rays from a sphere around the mesh (radius twice its box's
  diagonal) towards a uniform point of its box;
* `camera`: a 512 × 512 pinhole camera looking at the mesh (coherent);
* `hard`: the rays of `rayproof.cases(mesh=...)`: shared edges and
  vertices, silhouettes, rays nearly in a face's plane, secondary rays
  spawned on the surface, random rays;

times, one thread each unless said:

* Embree 4.4 (the embreex wheel: `EmbreeScene.run`, one batch call, f32,
  `tnear = 0`);
* the engine through its Rust API (`examples/engine_rays`:
  `Scene::closest_hit_rounded::<f32>`, the exact closest hit, `t`
  correctly rounded), the best of 3 runs;
* the engine through the Python module's batch call
  `Scene.closest_hits(origins, dirs, threads=1)`, and on every core;
* the Python module's one-ray call `Scene.closest_hit` in a loop (on the
  first 2,000 rays), for scale.

and compares the answers: a ray differs where Embree's hit or miss is not
the exact one, or where both hit and Embree's triangle is not among those
the exact answer says attain the closest t (`prims`). The batch call and
the Rust API must agree on every ray (the hits and the sum of `prim + 1`),
else the script fails. The boxes and triangles the engine tests a ray are
printed beside its time.

    cargo build --release --example engine_rays
    pip install ./bindings/python numpy embreex==4.4.0.post1
    scripts/embree-bench.py [--rays 200000] [--big]
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# numpy's OpenBLAS starts a thread per core that spins after use: it
# would take a core from the timed code.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

try:
    import numpy as np
    from embreex import rtcore_scene
    from embreex.mesh_construction import TriangleMesh

    import rayproof
except ImportError as e:  # pragma: no cover - a setup message
    sys.exit(f"embree-bench: {e}; see `scripts/embree-bench.py --help`")


def best_of(runs, fn):
    """The least wall time of `runs` calls of `fn`, and its last result."""
    least, out = math.inf, None
    for _ in range(runs):
        t = time.perf_counter()
        out = fn()
        least = min(least, time.perf_counter() - t)
    return least, out


def random_rays(lo, hi, n, rng):
    centre, diag = (lo + hi) / 2, np.linalg.norm(hi - lo)
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    origins = (centre + u * 2 * diag).astype(np.float32)
    targets = lo + (hi - lo) * rng.random((n, 3))
    return origins, (targets - origins).astype(np.float32)


def camera_rays(lo, hi, side=512):
    centre, diag = (lo + hi) / 2, np.linalg.norm(hi - lo)
    eye = centre + np.array([0.3, 0.4, 1.0]) / np.linalg.norm([0.3, 0.4, 1.0]) * 1.6 * diag
    forward = (centre - eye) / np.linalg.norm(centre - eye)
    right = np.cross(forward, [0.0, 1.0, 0.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    s = (np.arange(side) + 0.5) / side * 2 - 1
    x, y = np.meshgrid(s * 0.4, -s * 0.4)
    dirs = forward + x[..., None] * right + y[..., None] * up
    dirs = dirs.reshape(-1, 3).astype(np.float32)
    origins = np.broadcast_to(eye, dirs.shape).astype(np.float32)
    return origins, dirs


def hard_rays(mesh_path, n):
    classes = ["mesh_edge", "mesh_vertex", "silhouette", "near_parallel", "spawn", "random"]
    count = max(1, n // len(classes))
    os_, ds = [], []
    here = os.getcwd()
    os.chdir(os.path.dirname(mesh_path))
    try:
        for case in rayproof.cases(mesh=os.path.basename(mesh_path), count=count):
            os_.append(case["ray"]["origin"])
            ds.append(case["ray"]["dir"])
    finally:
        os.chdir(here)
    return np.array(os_, dtype=np.float32), np.array(ds, dtype=np.float32)


def embree_scene(vertices, triangles):
    scene = rtcore_scene.EmbreeScene()
    TriangleMesh(scene, vertices, triangles)
    return scene


def rust_engine(binary, mesh_path, origins, dirs, tmp):
    path = os.path.join(tmp, "rays.f32")
    np.concatenate([origins, dirs], axis=1).astype("<f4").tofile(path)
    out = subprocess.run([binary, mesh_path, path, "3"], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"embree-bench: engine_rays failed: {out.stderr}")
    return json.loads(out.stdout)


def bench_set(name, mesh_name, scene, escene, mesh_path, origins, dirs, args, tmp):
    n = len(origins)
    t_embree, e = best_of(args.runs, lambda: escene.run(origins, dirs, output=1))
    # A miss: geomID -1 (primID too).
    e_hit = np.asarray(e["geomID"]) != -1
    e_prim = np.where(e_hit, np.asarray(e["primID"]).astype(np.int64), -1)
    rust = rust_engine(args.engine, mesh_path, origins, dirs, tmp)
    t_batch1, h = best_of(args.runs, lambda: scene.closest_hits(origins, dirs, threads=1))
    t_batch, _ = best_of(args.runs, lambda: scene.closest_hits(origins, dirs))
    k = min(n, 2000)
    t_loop, _ = best_of(1, lambda: [scene.closest_hit(origins[i], dirs[i]) for i in range(k)])
    hit = np.asarray(h["hit"]).astype(bool)
    prim = np.asarray(h["prim"])
    # The batch call and the Rust API run one engine: the same answers.
    checksum = int((prim[hit] + 1).sum())
    if (int(hit.sum()), checksum) != (rust["hits"], rust["checksum"]):
        sys.exit(f"embree-bench: the batch call ({int(hit.sum())} hits, checksum {checksum}) and "
                 f"the Rust API ({rust['hits']} hits, checksum {rust['checksum']}) differ")
    # Where Embree names another triangle than the first attaining the
    # exact closest t, it may still be one of them (a shared edge).
    differ = np.nonzero((hit != e_hit) | (hit & e_hit & (prim != e_prim)))[0]
    wrong = 0
    if len(differ):
        full = scene.closest_hits(origins[differ], dirs[differ], full=True)
        for j, i in enumerate(differ):
            if hit[i] != e_hit[i] or e_prim[i] not in full["prims"][j]:
                wrong += 1
    ns = lambda t: t * 1e9 / n  # noqa: E731
    base = ns(t_embree)
    rows = [
        ("Embree 4.4 (embreex `EmbreeScene.run`, one batch call)", base, int(e_hit.sum())),
        ("rayproof engine, Rust API (`closest_hit_rounded::<f32>`)", rust["ns_per_ray"], rust["hits"]),
        ("rayproof `Scene.closest_hits(..., threads=1)` (Python batch)", ns(t_batch1), int(hit.sum())),
        (f"rayproof `Scene.closest_hits(...)`, {os.cpu_count()} threads (wall per ray)", ns(t_batch), int(hit.sum())),
        (f"rayproof `Scene.closest_hit` in a Python loop (first {k} rays)", t_loop * 1e9 / k, None),
    ]
    print(f"\n### {mesh_name}, {name} rays ({n:,})\n")
    print("| | ns per ray | × Embree | hits |")
    print("|---|---:|---:|---:|")
    for label, v, hits in rows:
        print(f"| {label} | {v:,.0f} | {v / base:.2f} | {'' if hits is None else f'{hits:,}'} |")
    print(f"\nRays where Embree's answer is not the exact one (the hit, or a triangle not among "
          f"the exact `prims`): {wrong:,} of {n:,}. Python batch / Rust engine per ray: "
          f"{ns(t_batch1) / rust['ns_per_ray']:.2f}. The engine tested {rust['nodes_per_ray']:.1f} "
          f"boxes and {rust['triangles_per_ray']:.1f} triangles a ray.")


def terrain_obj(path, n=707):
    """The benches' terrain(n) (src/query/closest_hit/classes.rs), as OBJ."""
    i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1))
    x, y = i / n, j / n
    h = 0.05 * (np.sin(x * 17.0) + np.cos(y * 13.0) + np.sin(x * y * 40.0) * 0.5)
    v = np.stack([x, h, y], axis=-1).reshape(-1, 3).astype(np.float32)
    w = n + 1
    a = (np.arange(n)[None, :] + np.arange(n)[:, None] * w).reshape(-1)
    t = np.concatenate([np.stack([a, a + w, a + 1], 1), np.stack([a + 1, a + w, a + w + 1], 1)])
    with open(path, "w") as f:
        f.writelines(f"v {float(p[0])!r} {float(p[1])!r} {float(p[2])!r}\n" for p in v)
        f.writelines(f"f {q[0] + 1} {q[1] + 1} {q[2] + 1}\n" for q in t)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("--rays", type=int, default=200_000, help="random rays (the hard set: a tenth)")
    ap.add_argument("--runs", type=int, default=3, help="timed runs (the best is kept)")
    ap.add_argument("--big", action="store_true", help="also the 999,698-triangle terrain")
    ap.add_argument("--engine", default=os.path.join(ROOT, "target/release/examples/engine_rays"))
    args = ap.parse_args()
    if not os.access(args.engine, os.X_OK):
        sys.exit(f"embree-bench: {args.engine} is not built: cargo build --release --example engine_rays")
    rng = np.random.default_rng(7)
    print(f"One thread each unless said; best of {args.runs}; {os.cpu_count()} cores.")
    with tempfile.TemporaryDirectory() as tmp:
        meshes = [("bunny", os.path.join(ROOT, "scenes/bunny.obj"))]
        if args.big:
            path = os.path.join(tmp, "terrain.obj")
            terrain_obj(path)
            meshes.append(("terrain (999,698 triangles)", path))
        for mesh_name, path in meshes:
            t, scene = best_of(1, lambda: rayproof.Scene.from_obj(path))
            vertices = np.array(scene.vertices, dtype=np.float32)
            triangles = np.array(scene.triangles, dtype=np.int32)
            te, escene = best_of(1, lambda: embree_scene(vertices, triangles))
            print(f"\n{mesh_name}: {len(scene):,} triangles; build: rayproof {t * 1e3:.0f} ms "
                  f"(OBJ read included), Embree {te * 1e3:.0f} ms")
            lo, hi = vertices.min(axis=0).astype(np.float64), vertices.max(axis=0).astype(np.float64)
            sets = [("random", random_rays(lo, hi, args.rays, rng)), ("camera", camera_rays(lo, hi)),
                    ("hard", hard_rays(path, max(6, args.rays // 10)))]
            for name, (o, d) in sets:
                keep = np.any(d != 0, axis=1)
                bench_set(name, mesh_name, scene, escene, path, np.ascontiguousarray(o[keep]),
                          np.ascontiguousarray(d[keep]), args, tmp)


if __name__ == "__main__":
    main()

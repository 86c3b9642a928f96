"""NVIDIA Warp on the CPU: one wp.Mesh, one kernel launch of mesh_query_ray.

Warp prints a banner on standard output when it initialises: the adapter
initialises it with standard output sent to standard error.
"""

from __future__ import annotations

import math

import numpy as np

from ._others import _f32, _quiet_stdout

with _quiet_stdout():
    import warp as wp
    wp.config.quiet = True
    wp.init()

# The largest f32: mesh_query_ray's max_t for a ray with no tmax.
_F32_MAX = float(np.finfo(np.float32).max)


@wp.kernel
def _cast(mesh: wp.uint64, origins: wp.array(dtype=wp.vec3), dirs: wp.array(dtype=wp.vec3),
          max_t: wp.array(dtype=float), hit: wp.array(dtype=int), face: wp.array(dtype=int),
          dist: wp.array(dtype=float)):
    i = wp.tid()
    # mesh_query_ray wants a unit direction: normalised here, in f32, as a
    # Warp user writes it; the answer is then a distance along it.
    q = wp.mesh_query_ray(mesh, origins[i], wp.normalize(dirs[i]), max_t[i])
    if q.result:
        hit[i] = 1
        face[i] = q.face
        dist[i] = q.t
    else:
        hit[i] = 0


class Warp:
    def __init__(self):
        self.device = "cpu"

    def build(self, V, F):
        with _quiet_stdout():
            points = wp.array(_f32(V), dtype=wp.vec3, device=self.device)
            indices = wp.array(F.astype(np.int32).ravel(), dtype=int, device=self.device)
            mesh = wp.Mesh(points=points, indices=indices)
        return mesh, points, indices

    def cast(self, scene, O, D, T0, T1, mesh):
        m = scene[0]
        n = len(O)
        # A tmax bounds t; along the unit direction that is tmax * |D|,
        # which Warp's user computes in f32 too.
        norms = np.linalg.norm(_f32(D).astype(np.float32), axis=1).astype(np.float32)
        max_t = np.where(np.isfinite(T1), (T1.astype(np.float32) * norms).astype(np.float32), _F32_MAX)
        with _quiet_stdout():
            o = wp.array(_f32(O), dtype=wp.vec3, device=self.device)
            d = wp.array(_f32(D), dtype=wp.vec3, device=self.device)
            mt = wp.array(max_t.astype(np.float32), dtype=float, device=self.device)
            hit = wp.zeros(n, dtype=int, device=self.device)
            face = wp.zeros(n, dtype=int, device=self.device)
            dist = wp.zeros(n, dtype=float, device=self.device)
            wp.launch(_cast, dim=n, inputs=[m.id, o, d, mt, hit, face, dist], device=self.device)
            wp.synchronize_device(self.device)
        out = []
        for h, f, t in zip(hit.numpy().tolist(), face.numpy().tolist(), dist.numpy().tolist()):
            if h and math.isfinite(t):
                out.append({"hit": True, "prim": int(f), "distance": float(np.float32(t))})
            else:
                out.append({"hit": False})
        return out

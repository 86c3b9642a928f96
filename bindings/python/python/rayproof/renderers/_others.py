"""The adapters but Embree's and Warp's: each imports its library when built.

Every `build(V, F)` gets the mesh's exact vertex values (float64 arrays
holding f32 values for an f32 case) and the file's triangle order; every
`cast(...)` returns one claim per ray, in the renderer's own terms (see
the registry in `rayproof.renderers`).
"""

from __future__ import annotations

import contextlib
import math
import os

import numpy as np

from . import miss


@contextlib.contextmanager
def _quiet_stdout():
    """Standard output (fd 1) sent to standard error meanwhile: a library
    printing a banner must not end up among the claims."""
    import sys
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


def _f32(a):
    """float64 array -> float32 array, asserting no value changes (the mesh
    and rays of an f32 case are f32 values already)."""
    b = np.asarray(a, dtype=np.float32)
    if not np.array_equal(b.astype(np.float64), np.asarray(a, dtype=np.float64)):
        raise AssertionError("a value is not an f32: the case is not an f32 case")
    return b


class Open3D:
    def __init__(self):
        with _quiet_stdout():
            import open3d as o3d
        self.o3d = o3d

    def build(self, V, F):
        o3d = self.o3d
        scene = o3d.t.geometry.RaycastingScene()
        scene.add_triangles(o3d.core.Tensor(_f32(V)), o3d.core.Tensor(F.astype(np.uint32)))
        return scene

    def cast(self, scene, O, D, T0, T1, mesh):
        rays = self.o3d.core.Tensor(np.hstack([_f32(O), _f32(D)]))
        ans = scene.cast_rays(rays)
        t = ans["t_hit"].numpy()
        prim = ans["primitive_ids"].numpy()
        geom = ans["geometry_ids"].numpy()
        invalid = self.o3d.t.geometry.RaycastingScene.INVALID_ID
        out = []
        for ti, pi, gi in zip(t.tolist(), prim.tolist(), geom.tolist()):
            if gi == invalid or not math.isfinite(ti):
                out.append(miss())
            else:
                out.append({"hit": True, "prim": int(pi), "t": float(np.float32(ti))})
        return out


class Mitsuba:
    variant = "scalar_rgb"

    def __init__(self):
        with _quiet_stdout():
            import mitsuba as mi
            mi.set_variant(self.variant)
        self.mi = mi

    def build(self, V, F):
        mi = self.mi
        mesh = mi.Mesh("mesh", vertex_count=len(V), face_count=len(F), has_vertex_normals=False,
                       has_vertex_texcoords=False)
        params = mi.traverse(mesh)
        # The variant's own array types (drjit.scalar.ArrayXf / ArrayXu).
        params["vertex_positions"] = type(params["vertex_positions"])(_f32(V).ravel())
        params["faces"] = type(params["faces"])(F.astype(np.uint32).ravel())
        params.update()
        with _quiet_stdout():
            scene = mi.load_dict({"type": "scene", "mesh": mesh})
        return scene

    def cast(self, scene, O, D, T0, T1, mesh):
        mi = self.mi
        out = []
        for o, d, t1 in zip(_f32(O).tolist(), _f32(D).tolist(), T1.tolist()):
            ray = mi.Ray3f(mi.Point3f(*o), mi.Vector3f(*d))
            if math.isfinite(t1):
                ray.maxt = t1
            si = scene.ray_intersect(ray)
            if bool(si.is_valid()):
                out.append({"hit": True, "prim": int(si.prim_index), "t": float(si.t)})
            else:
                out.append(miss())
        return out


class TrimeshTriangle:
    """trimesh's own intersector: planes_lines in f64 and a barycentric test."""

    def __init__(self):
        import trimesh
        self.trimesh = trimesh

    def intersector(self, tm):
        from trimesh.ray.ray_triangle import RayMeshIntersector
        return RayMeshIntersector(tm)

    def build(self, V, F):
        tm = self.trimesh.Trimesh(vertices=V, faces=F, process=False, validate=False)
        return tm, self.intersector(tm)

    def cast(self, scene, O, D, T0, T1, mesh):
        tm, ix = scene
        locations, index_ray, index_tri = ix.intersects_location(O, D, multiple_hits=False)
        out = [miss() for _ in range(len(O))]
        for p, r, f in zip(locations.tolist(), index_ray.tolist(), index_tri.tolist()):
            out[r] = {"hit": True, "prim": int(f), "point": [float(x) for x in p]}
        return out


class TrimeshEmbree(TrimeshTriangle):
    def intersector(self, tm):
        from trimesh.ray.ray_pyembree import RayMeshIntersector
        return RayMeshIntersector(tm)


def _segment_length(o, d, lo, hi):
    """The least power of two L such that o + L*d lies beyond the box
    [lo, hi] along d (so the segment covers every hit), or None."""
    # Distance from the origin to the farthest box corner, over |d|.
    far = max(math.dist(o, (x, y, z)) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2]))
    n = math.sqrt(sum(c * c for c in d))
    if n == 0:
        return None
    return 2.0 ** math.ceil(math.log2(max(far / n, 2.0 ** -1000)) + 1)


def _segment_end(o, d, L):
    """o + L*d, which must be exact in f64 (L a power of two: L*d is exact,
    and the sum of f32 values is exact unless their exponents lie far
    apart); None when it is not."""
    from fractions import Fraction
    end = [oi + L * di for oi, di in zip(o, d)]
    for e, oi, di in zip(end, o, d):
        if Fraction(e) != Fraction(oi) + Fraction(L) * Fraction(di):
            return None
    return end


class _Vtk:
    def __init__(self):
        with _quiet_stdout():
            import vtk
            from vtk.util import numpy_support
        self.vtk, self.ns = vtk, numpy_support

    def polydata(self, V, F):
        vtk, ns = self.vtk, self.ns
        pts = vtk.vtkPoints()
        pts.SetDataTypeToDouble()
        pts.SetData(ns.numpy_to_vtk(np.ascontiguousarray(V, dtype=np.float64), deep=True))
        cells = vtk.vtkCellArray()
        offsets = np.arange(0, 3 * len(F) + 1, 3, dtype=np.int64)
        cells.SetData(ns.numpy_to_vtkIdTypeArray(offsets, deep=True),
                      ns.numpy_to_vtkIdTypeArray(F.astype(np.int64).ravel(), deep=True))
        poly = vtk.vtkPolyData()
        poly.SetPoints(pts)
        poly.SetPolys(cells)
        return poly

    def cast(self, scene, O, D, T0, T1, mesh):
        lo, hi = mesh.V.min(axis=0).tolist(), mesh.V.max(axis=0).tolist()
        out = []
        for o, d, t1 in zip(O.tolist(), D.tolist(), T1.tolist()):
            L = t1 if math.isfinite(t1) else _segment_length(o, d, lo, hi)
            end = _segment_end(o, d, L) if L is not None else None
            if end is None:
                from . import Unsupported
                raise Unsupported(f"ray {o} + t {d}: no segment end o + L*d exact in f64 "
                                  "(the segment would not lie on the case's ray)")
            out.append(self.segment(scene, o, end))
        return out


class VtkObbTree(_Vtk):
    def build(self, V, F):
        tree = self.vtk.vtkOBBTree()
        tree.SetDataSet(self.polydata(V, F))
        tree.BuildLocator()
        return tree

    def segment(self, tree, a, b):
        vtk = self.vtk
        points, ids = vtk.vtkPoints(), vtk.vtkIdList()
        tree.IntersectWithLine(a, b, points, ids)
        if ids.GetNumberOfIds() == 0:
            return miss()
        # vtkOBBTree returns the intersections ordered along the line.
        return {"hit": True, "prim": int(ids.GetId(0)), "point": [float(x) for x in points.GetPoint(0)]}


class VtkCellLocator(_Vtk):
    def build(self, V, F):
        loc = self.vtk.vtkCellLocator()
        loc.SetDataSet(self.polydata(V, F))
        loc.BuildLocator()
        return loc

    def segment(self, loc, a, b):
        vtk = self.vtk
        t, x, pc = vtk.reference(0.0), [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
        sub, cell = vtk.reference(0), vtk.reference(0)
        if not loc.IntersectWithLine(a, b, 0.0, t, x, pc, sub, cell):
            return miss()
        return {"hit": True, "prim": int(cell), "point": [float(c) for c in x]}


class LibiglAll:
    first = False

    def __init__(self):
        import igl
        self.igl = igl

    def build(self, V, F):
        return np.ascontiguousarray(V, dtype=np.float64), np.ascontiguousarray(F, dtype=np.int64)

    def cast(self, scene, O, D, T0, T1, mesh):
        V, F = scene
        out = []
        for o, d in zip(O, D):
            hits = self.igl.ray_mesh_intersect(np.ascontiguousarray(o), np.ascontiguousarray(d), V, F,
                                               first=self.first)
            if not hits:
                out.append(miss())
            else:
                # (face id, t, u, v), sorted by t: the first is the closest.
                f, t = hits[0][0], hits[0][1]
                out.append({"hit": True, "prim": int(f), "t": float(t)})
        return out


class LibiglFirst(LibiglAll):
    first = True


class Gpytoolbox:
    use_embree = True

    def __init__(self):
        import gpytoolbox
        self.g = gpytoolbox
        if self.use_embree:
            import gpytoolbox_bindings
            if not getattr(gpytoolbox_bindings, "_has_embree", True):
                raise RuntimeError("this gpytoolbox wheel was built without Embree: use gpytoolbox-aabb")

    def build(self, V, F):
        V = np.ascontiguousarray(V, dtype=np.float64)
        F = np.ascontiguousarray(F, dtype=np.int64)
        pre = self.g.ray_mesh_intersect_precompute(V, F) if self.use_embree else None
        return V, F, pre

    def cast(self, scene, O, D, T0, T1, mesh):
        V, F, pre = scene
        kw = {"intersector": pre} if self.use_embree else {"use_embree": False}
        ts, ids, _ = self.g.ray_mesh_intersect(np.ascontiguousarray(O), np.ascontiguousarray(D), V, F, **kw)
        out = []
        for t, f in zip(np.asarray(ts).tolist(), np.asarray(ids).tolist()):
            if f < 0 or not math.isfinite(t):
                out.append(miss())
            else:
                out.append({"hit": True, "prim": int(f), "t": float(t)})
        return out


class GpytoolboxAabb(Gpytoolbox):
    use_embree = False

"""Ray casters people use, answering rayproof `closest_hit` cases in their own terms.

    python -m rayproof.renderers NAME CASES.jsonl > CLAIMS.jsonl   # `-`: standard input
    python -m rayproof.renderers NAME --judge-flags                  # the conventions, as judge flags
    python -m rayproof.renderers --list                              # installed or skipped, versions

Each adapter builds ONE scene of the whole mesh (per distinct mesh of the
cases), casts every case's ray through the renderer's own API, and writes
each case line back unchanged with `"claim"` added, stated as the renderer
gives it: the triangle as `prim` (its index in the file after the fan
split, for an API that keeps the order) or `vertices` (three vertex
indices, for one that renumbers); the hit as `t` (an API that returns the
ray parameter), `distance` (one that wants a unit direction and returns a
distance along it) or `point` (one that returns a hit point); f32
renderers' numbers as the f32 they computed, f64 renderers' as the f64
(judged with `--claims-arith f64`, never rounded to f32 here). What the
renderer decides about the interval's ends, back faces and tolerances is
stated once, as the judge flags of `--judge-flags`, so that
`rayproof judge - $(python -m rayproof.renderers NAME --judge-flags)`
judges what the renderer means to decide.

The numbers of a case are read by the native module's reader
(`rayproof.read_case`: a decimal rounded once to the case's precision,
hex floats and `"bits:0x…"` exact) and a mesh file by `rayproof.Scene.from_obj`
(the very vertices and triangle order the oracle decides on), so the
renderer traces the exact ray and mesh the judge judges.

No renderer is a dependency of this package: each is imported only when
asked for, and one that is not installed is reported with its
`pip install` command.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.metadata
import json
import math
import os
import struct
import sys
from dataclasses import dataclass, field
from typing import Callable, Optional

__all__ = ["Renderer", "RENDERERS", "get", "answer_lines", "InputError", "Unsupported", "RendererError"]


class InputError(Exception):
    """A line or mesh that cannot be read: exit 1."""


class Unsupported(Exception):
    """A case the renderer's API cannot state: exit 2."""


class RendererError(Exception):
    """The renderer is not installed, or failed: exit 3."""


# --------------------------------------------------------------------------
# The registry.


@dataclass
class Renderer:
    """One way of casting rays with one library.

    `build(V, F)` makes the scene of a mesh once (V: (n, 3) float64 array
    holding the mesh's exact values, F: (m, 3) int64 array, the file's
    triangle order); `cast(scene, O, D, tmin, tmax)` casts all the rays
    (arrays of the case precision's exact values as float64) and returns
    one claim dict per ray, numbers as Python floats of `claims_arith`.
    """

    name: str
    library: str  # what it is, for people
    distributions: tuple  # PyPI distributions whose versions are reported
    modules: tuple  # modules that must import
    pip: str  # the install command
    arith: str  # "f32" or "f64": the precision it computes in
    flags: tuple  # judge flags stating its conventions
    conventions: str  # the same, in words
    terms: str  # the claim's fields
    interval: str  # "full" (tmin and tmax), "tmax", "segment" or "none"
    load: Callable  # () -> module holding build/cast (imports the renderer)
    notes: str = ""

    @property
    def claims_arith(self) -> str:
        return self.arith

    def judge_flags(self) -> list:
        flags = list(self.flags)
        if self.arith == "f64":
            flags += ["--claims-arith", "f64"]
        return flags

    def missing(self) -> Optional[str]:
        """Why the renderer cannot run here, or None."""
        for m in self.modules:
            try:
                spec = importlib.util.find_spec(m)
            except (ImportError, ValueError):
                spec = None
            if spec is None:
                return f"module {m} is not installed: {self.pip}"
        return None

    def versions(self) -> dict:
        out = {}
        for d in self.distributions:
            try:
                out[d] = importlib.metadata.version(d)
            except importlib.metadata.PackageNotFoundError:
                out[d] = None
        return out

    def version_text(self) -> str:
        return ", ".join(f"{d} {v}" for d, v in self.versions().items() if v) or "-"


def _lazy(module: str, name: str):
    def load():
        mod = importlib.import_module(f"rayproof.renderers.{module}")
        return getattr(mod, name)
    return load


RENDERERS: dict = {}


def _register(**kw):
    r = Renderer(**kw)
    RENDERERS[r.name] = r
    return r


_register(
    name="embree", library="Intel Embree 4 (the library embreex ships), C API through ctypes, "
    "RTC_SCENE_FLAG_NONE",
    distributions=("embreex",), modules=("embreex",), pip="pip install embreex", arith="f32",
    flags=("--cull", "none", "--tmin-open"),
    conventions="two-sided (the release library is built without back-face culling); "
    "tnear open (the default Moeller-Trumbore test rejects t = tnear), tfar closed",
    terms="prim (primID), t (tfar, f32)", interval="full",
    load=_lazy("_embree", "Default"))
_register(
    name="embree-robust", library="Intel Embree 4, C API through ctypes, RTC_SCENE_FLAG_ROBUST",
    distributions=("embreex",), modules=("embreex",), pip="pip install embreex", arith="f32",
    flags=("--cull", "none"),
    conventions="two-sided; the robust (Pluecker) test accepts t = tnear: tnear closed, tfar closed",
    terms="prim (primID), t (tfar, f32)", interval="full",
    load=_lazy("_embree", "Robust"))
_register(
    name="open3d", library="Open3D RaycastingScene.cast_rays (Embree inside)",
    distributions=("open3d",), modules=("open3d",),
    pip="pip install open3d  (and on Debian/Ubuntu: apt-get install libusb-1.0-0)", arith="f32",
    flags=("--cull", "none"),
    conventions="two-sided; rays start at t = 0 (no tnear in the API) and a hit at t = 0 counts "
    "(closed, as Embree's robust mode); no tfar (cases with tmin or tmax are refused)",
    terms="prim (primitive_ids), t (t_hit, f32, in units of the ray's direction)", interval="none",
    load=_lazy("_others", "Open3D"))
_register(
    name="mitsuba", library="Mitsuba 3, scalar_rgb variant, Scene.ray_intersect",
    distributions=("mitsuba", "drjit"), modules=("mitsuba",), pip="pip install mitsuba", arith="f32",
    flags=("--cull", "none", "--tmin-open"),
    conventions="two-sided; rays start at t = 0 (Ray3f has maxt, no mint), open; tfar = maxt",
    terms="prim (si.prim_index), t (si.t, f32)", interval="tmax",
    load=_lazy("_others", "Mitsuba"))
_register(
    name="trimesh", library="trimesh, its own ray_triangle intersector (f64, rtree broad phase)",
    distributions=("trimesh", "rtree"), modules=("trimesh", "rtree"), pip="pip install trimesh rtree",
    arith="f64", flags=("--cull", "none"),
    conventions="two-sided; barycentric tolerance 1e-12 (trimesh.constants.tol.zero) and hits "
    "accepted down to dot(P - O, D) > -1e-6 (behind the origin: such claims are judged as they "
    "are); no interval in the API (cases with tmin or tmax are refused)",
    terms="prim (index_tri, the faces as given with process=False), point (locations, f64)",
    interval="none", load=_lazy("_others", "TrimeshTriangle"))
_register(
    name="trimesh-embree", library="trimesh's embreex path (ray_pyembree: Embree finds the "
    "triangle, trimesh computes the point in f64 on its plane)",
    distributions=("trimesh", "embreex"), modules=("trimesh", "embreex"),
    pip="pip install trimesh embreex", arith="f64", flags=("--cull", "none"),
    conventions="two-sided; a hit at t = 0 counts (observed: closed); directions unitized by "
    "trimesh; no interval in the API (cases with tmin or tmax are refused)",
    terms="prim (index_tri), point (locations, f64)", interval="none",
    load=_lazy("_others", "TrimeshEmbree"))
_register(
    name="warp", library="NVIDIA Warp on the CPU, wp.Mesh + wp.mesh_query_ray",
    distributions=("warp-lang",), modules=("warp",), pip="pip install warp-lang", arith="f32",
    flags=("--cull", "none"),
    conventions="two-sided; the direction normalised in f32 in the kernel (mesh_query_ray wants "
    "a unit direction) so the answer is a distance; a hit at t = 0 counts (closed); max_t = "
    "tmax * |D| (else the largest f32)",
    terms="prim (query.face), distance (query.t along the unit direction, f32)", interval="tmax",
    load=_lazy("_warp", "Warp"))
_register(
    name="vtk-obbtree", library="VTK vtkOBBTree.IntersectWithLine (segment)",
    distributions=("vtk",), modules=("vtk",), pip="pip install vtk", arith="f64",
    flags=("--cull", "none", "--tmin-open"),
    conventions="two-sided; a segment, not a ray: from the origin to origin + L*dir, L = tmax "
    "when finite, else the least power of two that reaches past the mesh's bounding box "
    "(so the end point is exactly on the ray); a hit at the segment's start does not count "
    "(observed: open); the OBB tree's tolerance VTK's default",
    terms="prim (the first cell id), point (the first intersection point, f64)", interval="segment",
    load=_lazy("_others", "VtkObbTree"))
_register(
    name="vtk-celllocator", library="VTK vtkCellLocator.IntersectWithLine (segment, tol = 0)",
    distributions=("vtk",), modules=("vtk",), pip="pip install vtk", arith="f64",
    flags=("--cull", "none"),
    conventions="two-sided; a segment as for vtk-obbtree (origin to origin + L*dir); a hit at "
    "its start counts (observed: closed); tolerance 0 passed to IntersectWithLine",
    terms="prim (cellId), point (x, f64)", interval="segment",
    load=_lazy("_others", "VtkCellLocator"))
_register(
    name="libigl", library="libigl ray_mesh_intersect(first=False): every hit, sorted, the "
    "first taken",
    distributions=("libigl",), modules=("igl",), pip="pip install libigl", arith="f64",
    flags=("--cull", "none", "--tmin-open"),
    conventions="two-sided; f64 Moeller-Trumbore over every triangle (no tree); a hit at t = 0 "
    "does not count (observed: open); no interval in the API (cases with tmin or tmax are "
    "refused)",
    terms="prim (hit id), t (f64)", interval="none",
    load=_lazy("_others", "LibiglAll"))
_register(
    name="libigl-first", library="libigl ray_mesh_intersect(first=True): the first hit as "
    "libigl returns it",
    distributions=("libigl",), modules=("igl",), pip="pip install libigl", arith="f64",
    flags=("--cull", "none", "--tmin-open"),
    conventions="as libigl; whatever first=True returns is the claim (a miss that comes back "
    "as a hit is reported as the hit it claims)",
    terms="prim (hit id), t (f64)", interval="none",
    load=_lazy("_others", "LibiglFirst"))
_register(
    name="gpytoolbox", library="gpytoolbox ray_mesh_intersect with a precomputed intersector, "
    "use_embree=True (its default: the wheel's Embree, f32)",
    distributions=("gpytoolbox",), modules=("gpytoolbox",), pip="pip install gpytoolbox",
    arith="f32", flags=("--cull", "none", "--tmin-open"),
    conventions="two-sided; Embree inside: t is an f32 value (returned in a float64 array, "
    "written as the f32 it is); a hit at t = 0 does not count (observed: open); no interval in "
    "the API (cases with tmin or tmax are refused)",
    terms="prim (ids), t (ts)", interval="none",
    load=_lazy("_others", "Gpytoolbox"))
_register(
    name="gpytoolbox-aabb", library="gpytoolbox ray_mesh_intersect, use_embree=False: its own "
    "AABB tree in f64",
    distributions=("gpytoolbox",), modules=("gpytoolbox",), pip="pip install gpytoolbox",
    arith="f64", flags=("--cull", "none"),
    conventions="two-sided; f64; no interval in the API (cases with tmin or tmax are refused)",
    terms="prim (ids), t (ts, f64)", interval="none",
    load=_lazy("_others", "GpytoolboxAabb"))

def get(name: str) -> Renderer:
    try:
        return RENDERERS[name]
    except KeyError:
        raise RendererError(
            f"no renderer named {name!r}: one of {', '.join(RENDERERS)} "
            "(python -m rayproof.renderers --list)") from None


# --------------------------------------------------------------------------
# Numbers out: the claim as text, each float in the precision it was
# computed in, as the shortest decimal that reads back as that float.


def f32_text(x: float) -> str:
    """The shortest decimal of the f32 `x` (which must be exactly an f32)."""
    import numpy as np
    y = np.float32(x)
    if float(y) != x and not (math.isnan(x)):
        raise AssertionError(f"{x!r} is not an f32 value")
    return np.format_float_positional(y, unique=True, trim="-")


def f64_text(x: float) -> str:
    text = repr(float(x))
    if "inf" in text or "nan" in text:
        raise AssertionError(f"{x!r} has no JSON form")
    return text


def claim_text(claim: dict, arith: str) -> str:
    num = f32_text if arith == "f32" else f64_text
    parts = []
    for key, value in claim.items():
        if isinstance(value, bool):
            parts.append(f'"{key}": {"true" if value else "false"}')
        elif isinstance(value, int):
            parts.append(f'"{key}": {value}')
        elif isinstance(value, float):
            parts.append(f'"{key}": {num(value)}')
        elif isinstance(value, (list, tuple)):
            items = ", ".join(str(v) if isinstance(v, int) else num(v) for v in value)
            parts.append(f'"{key}": [{items}]')
        else:
            raise AssertionError(f"claim field {key}: {value!r}")
    return "{" + ", ".join(parts) + "}"


def add_claim(line: str, claim: dict, arith: str) -> str:
    """The line unchanged, with `"claim": {...}` before its closing brace."""
    body = line.rstrip()
    head = body[:-1].rstrip()
    sep = "" if head.endswith("{") else ", "
    return f'{head}{sep}"claim": {claim_text(claim, arith)}}}'


# --------------------------------------------------------------------------
# Cases in.


def _f32(x: float) -> float:
    return struct.unpack("<f", struct.pack("<f", x))[0]


class Mesh:
    def __init__(self, vertices, triangles, label: str):
        import numpy as np
        self.V = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
        self.F = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
        self.label = label


class Reader:
    """Reads case lines and their meshes, each mesh once."""

    def __init__(self, base: str, mesh_dir: Optional[str]):
        self.base, self.mesh_dir = base, mesh_dir
        self.meshes: dict = {}

    def case(self, line: str) -> dict:
        import rayproof
        try:
            case = rayproof.read_case(line)
        except ValueError as e:
            text = line.strip()
            shown = text if len(text) <= 60 else text[:60] + "…"
            raise InputError(f"{e} (the line begins {shown!r})") from None
        if not isinstance(case, dict):
            raise InputError("expected one JSON object per line")
        return case

    def mesh(self, case: dict, arith: str):
        """(key, Mesh) of a case."""
        import rayproof
        mesh = case.get("mesh")
        if isinstance(mesh, str):
            folder = self.mesh_dir if self.mesh_dir is not None else self.base
            path = os.path.normpath(os.path.join(folder, mesh))
            key = ("file", os.path.realpath(path), arith)
            if key not in self.meshes:
                if not os.path.isfile(path):
                    hint = "" if self.mesh_dir else " (paths are relative to the cases file's folder; --mesh-dir DIR changes that)"
                    raise InputError(f"field mesh: no file {path}{hint}")
                try:
                    scene = rayproof.Scene.from_obj(path, arith=arith)
                except (ValueError, OSError) as e:
                    raise InputError(f"field mesh: {path}: {e}") from None
                self.meshes[key] = (Mesh(scene.vertices, scene.triangles, path), scene.sha256)
            m, sha = self.meshes[key]
            want = case.get("mesh_sha256")
            if want is not None and (not isinstance(want, str) or want.lower() != sha):
                raise InputError(f"field mesh_sha256: {path} has SHA-256 {sha}, the case says {want}")
            return key, m
        if isinstance(mesh, dict):
            vs, ts = mesh.get("vertices"), mesh.get("triangles")
            if not isinstance(vs, list) or not isinstance(ts, list) or not ts:
                raise InputError("field mesh: an inline mesh needs arrays `vertices` and (non-empty) `triangles`")
            for i, t in enumerate(ts):
                if (not isinstance(t, list) or len(t) != 3
                        or not all(isinstance(k, int) and 0 <= k < len(vs) for k in t)):
                    raise InputError(f"field mesh.triangles[{i}]: expected 3 vertex indices below {len(vs)}")
            for i, v in enumerate(vs):
                if not isinstance(v, list) or len(v) != 3 or not all(isinstance(x, float) for x in v):
                    raise InputError(f"field mesh.vertices[{i}]: expected 3 numbers")
            blob = struct.pack(f"<{3 * len(vs)}d", *(x for v in vs for x in v))
            key = ("inline", hashlib.sha256(blob + json.dumps(ts).encode()).digest(), arith)
            if key not in self.meshes:
                self.meshes[key] = (Mesh(vs, ts, "inline mesh"), None)
            return key, self.meshes[key][0]
        raise InputError("field mesh: expected an OBJ path or an object of vertices and triangles")


def _vec(case: dict, a: str, b: str):
    v = case.get(a, {}).get(b) if isinstance(case.get(a), dict) else None
    if not isinstance(v, list) or len(v) != 3 or not all(isinstance(x, float) for x in v):
        raise InputError(f"field {a}.{b}: expected an array of 3 numbers")
    if not all(math.isfinite(x) for x in v):
        raise InputError(f"field {a}.{b}: {v}: not finite")
    return v


def answer_lines(renderer: Renderer, lines, base: str = ".", mesh_dir: Optional[str] = None,
                 warn=None):
    """The claim lines for case `lines` (an iterable of str), in order.

    Raises InputError / Unsupported / RendererError with `line N: ...`."""
    reason = renderer.missing()
    if reason:
        raise RendererError(f"{renderer.name}: {reason}")
    try:
        import numpy as np
    except ImportError:
        raise RendererError(f"{renderer.name}: numpy is not installed: pip install numpy") from None
    try:
        impl = renderer.load()()
    except ImportError as e:
        raise RendererError(f"{renderer.name}: cannot import it ({e}): {renderer.pip}") from None
    except Exception as e:  # e.g. no Embree library: say so, without a traceback
        raise RendererError(f"{renderer.name}: {type(e).__name__}: {e}") from None
    reader = Reader(base, mesh_dir)
    rows = []  # (line text, key or None)
    groups: dict = {}  # key -> (mesh, [row index], [origin], [dir], [tmin], [tmax])
    for n, line in enumerate(lines, start=1):
        if not line.strip():
            rows.append((line, None))
            continue
        try:
            case = reader.case(line)
            if case.get("query") != "closest_hit":
                raise Unsupported(f"query {json.dumps(case.get('query'))}: the renderer adapters "
                                  "answer closest_hit cases only")
            if "claim" in case:
                raise InputError("the line already holds a claim")
            arith = case.get("arith", "f32")
            if arith not in ("f32", "f64"):
                raise InputError(f'field arith: expected "f32" or "f64", found {json.dumps(arith)}')
            if arith == "f64" and renderer.arith == "f32":
                raise Unsupported(f'"arith": "f64": {renderer.name} intersects in f32 only, and '
                                  "rounding the case to f32 would trace another ray")
            org, d = _vec(case, "ray", "origin"), _vec(case, "ray", "dir")
            tmin = case.get("tmin", 0.0)
            tmax = case.get("tmax", math.inf)
            if not isinstance(tmin, float) or not isinstance(tmax, float):
                raise InputError("fields tmin, tmax: expected numbers")
            if renderer.interval in ("none", "tmax", "segment") and tmin != 0.0:
                raise Unsupported(f"tmin {tmin!r}: {renderer.name}'s API has no ray start but t = 0")
            if renderer.interval == "none" and tmax != math.inf:
                raise Unsupported(f"tmax {tmax!r}: {renderer.name}'s API has no ray end")
            if tmin < 0 or tmin > tmax:
                raise Unsupported(f"tmin {tmin!r}, tmax {tmax!r}: not an interval the renderer accepts")
            cull = case.get("cull", "none")
            if cull != "none":
                raise Unsupported(f'"cull": {json.dumps(cull)}: the adapters cast two-sided, as each '
                                  "renderer does by default")
            key, mesh = reader.mesh(case, arith)
        except (InputError, Unsupported) as e:
            raise type(e)(f"line {n}: {e}") from None
        g = groups.setdefault(key, (mesh, [], [], [], [], []))
        g[1].append(len(rows))
        g[2].append(org)
        g[3].append(d)
        g[4].append(tmin)
        g[5].append(tmax)
        rows.append((line, key))
    claims: dict = {}
    for key, (mesh, idx, O, D, T0, T1) in groups.items():
        try:
            scene = impl.build(mesh.V, mesh.F)
            got = impl.cast(scene, np.array(O), np.array(D), np.array(T0), np.array(T1), mesh)
        except (Unsupported, InputError):
            raise
        except Exception as e:  # the renderer failed: say so, without a traceback
            raise RendererError(f"{renderer.name} failed on {mesh.label}: {type(e).__name__}: {e}") from None
        for i, c in zip(idx, got):
            claims[i] = c
    for i, (line, key) in enumerate(rows):
        if key is None:
            yield line if line.endswith("\n") else line + "\n"
        else:
            yield add_claim(line, claims[i], renderer.claims_arith) + "\n"


def miss() -> dict:
    return {"hit": False}


# --------------------------------------------------------------------------
# The command line.

_EPILOG = """\
exit status: 0 every line answered; 1 a line or mesh that cannot be read
(the message names the line and the field); 2 a case the renderer's API
cannot state (another query, an f64 case for an f32 renderer, a tmin or
tmax it has no way to take, culling); 3 the renderer is not installed or
failed.

Standard output holds the claim lines only: anything a library prints
there (Warp's banner) is sent to standard error.

example:
  rayproof cases --mesh scenes/bunny.obj --count 100 > cases.jsonl
  python -m rayproof.renderers embree cases.jsonl |
    rayproof judge - $(python -m rayproof.renderers embree --judge-flags) --no-fail
"""


def list_text() -> str:
    rows = []
    for r in RENDERERS.values():
        reason = r.missing()
        state = "installed" if reason is None else "skipped"
        rows.append(f"{r.name:16} {state:9} {r.version_text():32} {r.pip}")
    return "\n".join(rows) + "\n"


def info(r: Renderer) -> dict:
    reason = r.missing()
    return {
        "name": r.name, "library": r.library, "installed": reason is None,
        "skipped": reason, "versions": r.versions(), "pip": r.pip, "arith": r.arith,
        "judge_flags": r.judge_flags(), "conventions": r.conventions, "claim": r.terms,
        "interval": r.interval,
    }


def main(argv=None) -> int:
    import argparse
    ap = argparse.ArgumentParser(
        prog="python -m rayproof.renderers",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Answer rayproof closest_hit cases with a ray caster people use, in its own "
        "terms: each case line written back with \"claim\" added (standard output). One scene "
        "per mesh; every ray through the renderer's API. Renderers: " + ", ".join(RENDERERS) + ".",
        epilog=_EPILOG)
    ap.add_argument("name", nargs="?", metavar="NAME", help="the renderer (see --list)")
    ap.add_argument("cases", nargs="?", metavar="CASES.jsonl",
                    help="closest_hit case lines (rayproof cases --mesh ...); `-` for standard input")
    ap.add_argument("--list", action="store_true",
                    help="print each renderer: installed or skipped, its versions and pip install command")
    ap.add_argument("--json", action="store_true", help="with --list or --info: as JSON lines")
    ap.add_argument("--judge-flags", action="store_true",
                    help="print the judge flags that state NAME's conventions, on one line")
    ap.add_argument("--info", action="store_true",
                    help="print NAME's library, versions, conventions and claim fields")
    ap.add_argument("--mesh-dir", metavar="DIR",
                    help="folder that relative mesh paths start from (default: the cases file's folder; "
                    "for standard input the current folder)")
    args = ap.parse_args(argv)
    prog = "rayproof.renderers"
    if args.list:
        if args.json:
            sys.stdout.write("".join(json.dumps(info(r)) + "\n" for r in RENDERERS.values()))
        else:
            sys.stdout.write(list_text())
        return 0
    if not args.name:
        ap.print_usage(sys.stderr)
        print(f"{prog}: give a renderer NAME (one of {', '.join(RENDERERS)}) and a cases file, "
              "or --list", file=sys.stderr)
        return 2
    try:
        r = get(args.name)
    except RendererError as e:
        print(f"{prog}: {e}", file=sys.stderr)
        return 2
    if args.judge_flags:
        print(" ".join(r.judge_flags()))
        return 0
    if args.info:
        print(json.dumps(info(r)) if args.json else "\n".join(f"{k}: {v}" for k, v in info(r).items()))
        return 0
    if not args.cases:
        ap.print_usage(sys.stderr)
        print(f"{prog}: give the cases file (or `-` for standard input)", file=sys.stderr)
        return 2
    if args.cases == "-":
        base, stream = ".", sys.stdin
    else:
        base = os.path.dirname(os.path.abspath(args.cases))
        try:
            stream = open(args.cases, encoding="utf-8")
        except OSError as e:
            print(f"{prog}: cannot read {args.cases}: {e.strerror}", file=sys.stderr)
            return 1
    # Claims go to the real standard output; fd 1 points at standard error
    # meanwhile, so that whatever a library prints stays out of the claims.
    sys.stdout.flush()
    out = os.fdopen(os.dup(1), "w", encoding="utf-8")
    os.dup2(2, 1)
    try:
        lines = list(stream)
        for text in answer_lines(r, lines, base=base, mesh_dir=args.mesh_dir):
            out.write(text)
    except InputError as e:
        print(f"{prog}: {r.name}: {e}", file=sys.stderr)
        return 1
    except Unsupported as e:
        print(f"{prog}: {r.name}: unsupported: {e}", file=sys.stderr)
        return 2
    except RendererError as e:
        print(f"{prog}: {e}", file=sys.stderr)
        return 3
    except UnicodeDecodeError as e:
        print(f"{prog}: the cases are not UTF-8 text: {e}", file=sys.stderr)
        return 1
    finally:
        try:
            out.flush()
        except BrokenPipeError:
            pass
    return 0

#!/usr/bin/env python3
"""Intel Embree 4 answers rayproof `closest_hit` cases.

Reads closest_hit case lines (JSONL, docs/format.md, "Queries": `closest_hit`) on
standard input and writes each line back unchanged, with
`"claim": {"hit": ..., "prim": ..., "t": ...}` added (`prim` and `t` only on
a hit), in input order, one line out per line in. Blank lines pass through.

Embree is the library that `pip install embreex` installs (its wheel ships
the official Embree 4 release build); this script calls that library's C
API through ctypes, because embreex's own `EmbreeScene.run` fixes the ray's
`tnear` at 0 and the cases may give a `tmin`. Per distinct mesh, one Embree
scene (one triangle geometry, committed once); per case, one `rtcIntersect1`
with `tnear = tmin` (default 0) and `tfar = tmax` (default +inf). `prim` is
Embree's `primID`: the triangle's 0-based index in the file after the fan
split, because the index buffer holds the triangles in that order.

Numbers are read exactly: a JSON number is the f32 nearest to its decimal
text, rounded once (exact rational arithmetic, never through f64); a string
is a hex float (`"0x1.8p-3"`, rounded once to f32) or raw bits
(`"bits:0x3e400000"`). OBJ coordinates are read the same way. The claimed
`t` is Embree's f32 `tfar`, written as the shortest decimal that reads back
as that f32. Embree computes in f32 only: an `"arith": "f64"` case is
reported as unsupported (exit 2), as is any query but closest_hit.

Exit status: 0 when every line was answered, 1 on input that cannot be
read (the message names the line and the field), 2 on a case this program
does not support, 3 when Embree cannot be loaded or reports an error.
"""

from __future__ import annotations

import argparse
import hashlib
import importlib.util
import json
import math
import os
import re
import struct
import sys
from decimal import Decimal
from fractions import Fraction


class InputError(Exception):
    """A line that cannot be read: exit 1."""


class Unsupported(Exception):
    """A case this program does not answer: exit 2."""


# --------------------------------------------------------------------------
# Exact numbers.

# f32: 24 significant bits, normal exponents -126..127.
_P, _EMIN, _EMAX = 24, -126, 127


def round_to_f32(x: Fraction, negative: bool) -> float:
    """The f32 nearest to |x| (ties to even), with the sign `negative`, as
    a Python float (every f32 is exactly a double). Raises ValueError when
    it rounds to infinity."""
    if x == 0:
        return -0.0 if negative else 0.0
    p, q = x.numerator, x.denominator
    # e = floor(log2(x)).
    e = p.bit_length() - q.bit_length()
    if (p << max(0, -e)) < (q << max(0, e)):
        e -= 1
    ulp_exp = max(e, _EMIN) - (_P - 1)
    # m = x / 2^ulp_exp, rounded to an integer, half to even.
    if ulp_exp >= 0:
        num, den = p, q << ulp_exp
    else:
        num, den = p << -ulp_exp, q
    m, r = divmod(num, den)
    if 2 * r > den or (2 * r == den and m & 1):
        m += 1
    if m.bit_length() + ulp_exp > _EMAX + 1:  # m * 2^ulp_exp >= 2^128
        raise ValueError("out of range: rounds to infinity")
    v = math.ldexp(m, ulp_exp)
    return -v if negative else v


_DECIMAL = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?\Z")
_HEX = re.compile(r"([+-]?)0[xX]([0-9a-fA-F]*)(?:\.([0-9a-fA-F]*))?(?:[pP]([+-]?\d+))?\Z")
_BITS = re.compile(r"bits:0[xX]([0-9a-fA-F]{8})\Z")


def decimal_to_f32(text: str) -> float:
    """The f32 nearest to the decimal `text`, rounded once."""
    if not _DECIMAL.match(text):
        raise ValueError("not a decimal number")
    return round_to_f32(abs(Fraction(text)), text.startswith("-"))


def hex_to_f32(text: str) -> float:
    """A hex float such as `0x1.8p-3`, rounded once to f32."""
    m = _HEX.match(text)
    if not m or not (m.group(2) or m.group(3)):
        raise ValueError('not a hex float such as "0x1.8p-3" nor "bits:0x3e400000"')
    sign, whole, frac, exp = m.group(1), m.group(2), m.group(3) or "", m.group(4)
    exponent = int(exp) if exp else 0
    if abs(exponent) > 100_000:  # far outside f32 either way: 0 or infinity
        exponent = 100_000 if exponent > 0 else -100_000
    mantissa = int((whole or "0") + frac, 16)
    value = Fraction(mantissa) * Fraction(2) ** (exponent - 4 * len(frac))
    return round_to_f32(value, sign == "-")


def bits_to_f32(text: str) -> float:
    """`bits:0x3e400000`: exactly 8 hex digits, the f32's raw bits."""
    m = _BITS.match(text)
    if not m:
        raise ValueError("bits: wants 0x and exactly 8 hex digits")
    return struct.unpack("<f", struct.pack("<I", int(m.group(1), 16)))[0]


class Num(str):
    """A JSON number kept as its text, so that it is rounded only once."""


def number(value, field: str) -> float:
    """A coordinate (f32) from a JSON value: a number, a hex-float string
    or a bits string. NaN and infinities are errors naming the field."""
    try:
        if isinstance(value, Num):
            x = decimal_to_f32(value)
        elif isinstance(value, str):
            x = bits_to_f32(value) if value.startswith("bits:") else hex_to_f32(value)
        else:
            raise ValueError(f"expected a number or a hex-float string, found {json.dumps(value)}")
    except ValueError as e:
        raise InputError(f"field {field}: {value}: {e}") from None
    if not math.isfinite(x):
        raise InputError(f"field {field}: {value}: {'NaN' if math.isnan(x) else 'infinite'}")
    return x


def shortest_f32(x: float) -> str:
    """The shortest decimal that reads back (rounded once) as the f32 `x`."""
    if x == 0:
        return "-0.0" if math.copysign(1, x) < 0 else "0.0"
    for digits in range(1, 10):
        text = f"{x:.{digits}g}"
        try:
            back = decimal_to_f32(text)
        except ValueError:  # rounded up past the largest f32
            continue
        if back == x:
            # Positional, as rayproof writes (`10`, not `1e+01`).
            text = format(Decimal(text), "f")
            return text
    raise AssertionError(f"{x!r} is not an f32")  # 9 digits always suffice


# --------------------------------------------------------------------------
# JSON and meshes.


def _reject_constant(name: str):
    raise ValueError(f"{name} is not a valid coordinate")


def _no_duplicates(pairs):
    out = {}
    for k, v in pairs:
        if k in out:
            raise ValueError(f"key {k!r} given twice")
        out[k] = v
    return out


def parse_json_line(line: str) -> dict:
    try:
        obj = json.loads(
            line,
            parse_float=Num,
            parse_int=Num,
            parse_constant=_reject_constant,
            object_pairs_hook=_no_duplicates,
        )
    except ValueError as e:
        raise InputError(f"not a JSON object: {e}") from None
    if not isinstance(obj, dict):
        raise InputError("expected one JSON object per line")
    return obj


def vec3(value, field: str) -> tuple:
    if not isinstance(value, list) or len(value) != 3:
        raise InputError(f"field {field}: expected an array of 3 numbers")
    return tuple(number(x, f"{field}[{i}]") for i, x in enumerate(value))


def index(value, field: str) -> int:
    if not isinstance(value, Num) or not re.fullmatch(r"-?\d+", value):
        raise InputError(f"field {field}: expected an integer vertex index, found {value}")
    return int(value)


def parse_obj(data: bytes, path: str):
    """Vertices and triangles of an OBJ file: `v x y z [w]` and `f` lines
    (`i`, `i/t`, `i//n`, `i/t/n`; negative indices count back from the
    latest vertex), faces of more than three vertices split into the fan
    (0, k, k+1). Other lines are ignored."""
    vertices, triangles = [], []
    text = data.decode("utf-8", errors="replace")
    for n, raw in enumerate(text.splitlines(), start=1):
        words = raw.split("#", 1)[0].split()
        if not words:
            continue
        where = f"{path}:{n}"
        if words[0] == "v":
            if len(words) < 4:
                raise InputError(f"{where}: a vertex needs 3 coordinates, found {len(words) - 1}")
            v = []
            for w in words[1:4]:
                try:
                    x = decimal_to_f32(w)
                except ValueError:
                    raise InputError(f"{where}: expected a finite number, found `{w}`") from None
                v.append(x)
            vertices.append(tuple(v))
        elif words[0] == "f":
            face = []
            for w in words[1:]:
                head = w.split("/", 1)[0]
                if not re.fullmatch(r"[+-]?\d+", head):
                    raise InputError(f"{where}: expected a vertex index, found `{w}`")
                k = int(head)
                resolved = k - 1 if k > 0 else len(vertices) + k
                if k == 0 or not 0 <= resolved < len(vertices):
                    raise InputError(
                        f"{where}: vertex index {k} is out of range: {len(vertices)} vertices so far"
                    )
                face.append(resolved)
            if len(face) < 3:
                raise InputError(f"{where}: a face needs at least 3 vertices, found {len(face)}")
            for k in range(1, len(face) - 1):
                triangles.append((face[0], face[k], face[k + 1]))
    if not triangles:
        raise InputError(f"{path}: no face (`f` line): a mesh needs at least one")
    return vertices, triangles


def inline_mesh(mesh: dict):
    for key in mesh:
        if key not in ("vertices", "triangles"):
            raise InputError(f"field mesh.{key}: an inline mesh holds only vertices and triangles")
    vs, ts = mesh.get("vertices"), mesh.get("triangles")
    if not isinstance(vs, list) or not isinstance(ts, list) or not ts:
        raise InputError("field mesh: an inline mesh needs arrays `vertices` and (non-empty) `triangles`")
    vertices = [vec3(v, f"mesh.vertices[{i}]") for i, v in enumerate(vs)]
    triangles = []
    for i, t in enumerate(ts):
        if not isinstance(t, list) or len(t) != 3:
            raise InputError(f"field mesh.triangles[{i}]: expected 3 vertex indices")
        tri = tuple(index(x, f"mesh.triangles[{i}][{j}]") for j, x in enumerate(t))
        for j, k in enumerate(tri):
            if not 0 <= k < len(vertices):
                raise InputError(
                    f"field mesh.triangles[{i}][{j}]: index {k} is out of range: {len(vertices)} vertices"
                )
        triangles.append(tri)
    return vertices, triangles


# --------------------------------------------------------------------------
# Embree 4 through ctypes: the Python package's layer (rayproof.renderers'
# `embree` adapter uses the same file), loaded by its path so that this
# program needs nothing but embreex.

def _load_embree_layer():
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "bindings",
                        "python", "python", "rayproof", "renderers", "_embree.py")
    spec = importlib.util.spec_from_file_location("rayproof_embree_ctypes", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


_layer = _load_embree_layer()
EmbreeError, Embree, find_embree = _layer.EmbreeError, _layer.Embree, _layer.find_embree


# --------------------------------------------------------------------------
# Cases.


class Answerer:
    def __init__(self, embree: Embree, base: str):
        self.embree, self.base = embree, base
        self.scenes: dict = {}  # mesh key -> (scene, triangle count)
        self.warned: set = set()

    def warn_once(self, key: str, message: str):
        if key not in self.warned:
            self.warned.add(key)
            print(f"closest_hit.py: warning: {message}", file=sys.stderr)

    def mesh_scene(self, case: dict):
        mesh = case.get("mesh")
        if isinstance(mesh, str):
            path = os.path.normpath(os.path.join(self.base, mesh))
            try:
                with open(path, "rb") as f:
                    data = f.read()
            except OSError as e:
                raise InputError(f"field mesh: cannot read {path}: {e.strerror}") from None
            sha = case.get("mesh_sha256")
            if sha is not None:
                got = hashlib.sha256(data).hexdigest()
                if not isinstance(sha, str) or sha.lower() != got:
                    raise InputError(f"field mesh_sha256: {path} has SHA-256 {got}, the case says {sha}")
            key = ("file", os.path.realpath(path), hashlib.sha256(data).digest())
            if key not in self.scenes:
                v, t = parse_obj(data, mesh)
                self.scenes[key] = (self.embree.scene(v, t), len(t))
        elif isinstance(mesh, dict):
            v, t = inline_mesh(mesh)
            # By the bits, so that -0.0 and 0.0 are different meshes.
            key = ("inline", struct.pack(f"<{3 * len(v)}f", *(x for p in v for x in p)), tuple(t))
            if key not in self.scenes:
                self.scenes[key] = (self.embree.scene(v, t), len(t))
        else:
            raise InputError("field mesh: expected an OBJ path or an object of vertices and triangles")
        return self.scenes[key][0]

    def answer(self, case: dict) -> dict:
        if case.get("query") != "closest_hit":
            raise Unsupported(f"query {json.dumps(case.get('query'))}: this program answers closest_hit only")
        arith = case.get("arith", "f32")
        if arith == "f64":
            raise Unsupported('"arith": "f64": Embree intersects in f32 only')
        if arith != "f32":
            raise InputError(f"field arith: expected \"f32\" or \"f64\", found {json.dumps(arith)}")
        if "claim" in case:
            raise InputError("the line already holds a claim")
        ray = case.get("ray")
        if not isinstance(ray, dict):
            raise InputError("field ray: expected an object with origin and dir")
        org, d = vec3(ray.get("origin"), "ray.origin"), vec3(ray.get("dir"), "ray.dir")
        tmin = number(case["tmin"], "tmin") if "tmin" in case else 0.0
        tmax = number(case["tmax"], "tmax") if "tmax" in case else math.inf
        if tmin < 0:
            raise Unsupported(f"tmin {case['tmin']}: Embree's ray segment must lie in [0, inf]")
        if tmin > tmax:
            raise Unsupported(f"tmin {case.get('tmin')} > tmax {case.get('tmax')}: not a ray segment Embree accepts")
        cull = case.get("cull", "none")
        if cull not in ("none", "back"):
            raise InputError(f"field cull: expected \"none\" or \"back\", found {json.dumps(cull)}")
        if (cull == "back") != self.embree.culls:
            self.warn_once(
                "cull",
                f'a case says "cull": "{cull}" but this Embree build '
                f'{"culls back faces" if self.embree.culls else "is two-sided (built without EMBREE_BACKFACE_CULLING)"}; '
                "the claims are what Embree decides",
            )
        tmin_open = case.get("tmin_open", False)
        if not isinstance(tmin_open, bool):
            raise InputError(f"field tmin_open: expected true or false, found {json.dumps(tmin_open)}")
        embree_open = not self.embree.robust
        if tmin_open != embree_open:
            self.warn_once(
                "tmin_open",
                f'a case says "tmin_open": {json.dumps(tmin_open)} but Embree\'s '
                f'{"robust (Pluecker) test accepts t = tnear" if self.embree.robust else "default (Moeller) test rejects t = tnear"}; '
                "the claims are what Embree decides",
            )
        scene = self.mesh_scene(case)
        hit, prim, t = self.embree.intersect(scene, org, d, tmin, tmax)
        if not hit:
            return {"hit": False}
        return {"hit": True, "prim": prim, "t": t}


def claim_text(claim: dict) -> str:
    if not claim["hit"]:
        return '{"hit": false}'
    return f'{{"hit": true, "prim": {claim["prim"]}, "t": {shortest_f32(claim["t"])}}}'


def add_claim(line: str, claim: dict) -> str:
    """The line unchanged, with `"claim": {...}` before its closing brace."""
    body = line.rstrip()
    head = body[:-1].rstrip()
    sep = "" if head.endswith("{") else ", "
    return f'{head}{sep}"claim": {claim_text(claim)}}}'


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="closest_hit.py",
        description="Answer rayproof closest_hit cases (JSONL on stdin) with Intel Embree 4; "
        "writes each line back with a \"claim\" added (stdout).",
        epilog="Example: rayproof cases --mesh scenes/bunny.obj --count 100 --tmin-open "
        "| python3 examples/embree/closest_hit.py | rayproof judge -",
    )
    ap.add_argument("--base", default=".", metavar="DIR",
                    help="folder that OBJ paths in `mesh` are relative to (default: the current folder)")
    ap.add_argument("--robust", action="store_true",
                    help="build scenes with RTC_SCENE_FLAG_ROBUST (Embree's Pluecker test: "
                    "t = tnear accepted, edges widened by an ulp); default RTC_SCENE_FLAG_NONE "
                    "(Moeller-Trumbore: t = tnear rejected)")
    ap.add_argument("--lib", metavar="PATH",
                    help="the libembree4 to load (default: $EMBREE4_LIB, else the one embreex ships)")
    ap.add_argument("--info", action="store_true",
                    help="print the Embree library, version and build conventions, then exit")
    args = ap.parse_args(argv)

    try:
        embree = Embree(args.lib or find_embree(), args.robust)
    except EmbreeError as e:
        print(f"closest_hit.py: {e}", file=sys.stderr)
        return 3
    if args.info:
        print(json.dumps({
            "library": embree.path, "version": embree.version,
            "backface_culling": embree.culls,
            "scene_flags": "RTC_SCENE_FLAG_ROBUST" if args.robust else "RTC_SCENE_FLAG_NONE",
            "tnear": "closed (t >= tnear)" if args.robust else "open (t > tnear)",
            "tfar": "closed (t <= tfar)",
        }))
        return 0
    answerer = Answerer(embree, args.base)
    out = sys.stdout
    for n, line in enumerate(sys.stdin, start=1):
        if not line.strip():
            out.write(line if line.endswith("\n") else line + "\n")
            continue
        try:
            claim = answerer.answer(parse_json_line(line))
        except InputError as e:
            out.flush()
            print(f"closest_hit.py: line {n}: {e}", file=sys.stderr)
            return 1
        except Unsupported as e:
            out.flush()
            print(f"closest_hit.py: line {n}: unsupported: {e}", file=sys.stderr)
            return 2
        except EmbreeError as e:
            out.flush()
            print(f"closest_hit.py: line {n}: {e}", file=sys.stderr)
            return 3
        out.write(add_claim(line, claim) + "\n")
    out.flush()
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except BrokenPipeError:
        sys.exit(141)
    except KeyboardInterrupt:
        sys.exit(130)

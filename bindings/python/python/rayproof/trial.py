"""Judge your own function: hard cases in, your answers through, an exact
verdict on each, a scorecard out (the Python form of `rayproof::trial`).

    import rayproof.trial as trial
    card = trial.triangle(my_ray_triangle, classes=["vertex", "edge"], count=200)
    assert card == json.load(open("tests/snapshots/my_rt.json"))   # a snapshot test

Each function takes yours in the shape a renderer has it, generates the
cases `rayproof cases` writes (`rayproof.cases`), calls yours on each,
judges every answer exactly as `rayproof judge` does (`rayproof.judge_all`)
and returns the scorecard as a dict, the same from run to run:

    {"test", "claims", "errors", "verdicts": {verdict: n},
     "classes": {class: {"claims", "verdicts", "t_ulps_hist", "t_within",
                         "t_ulps_max", "cracks", "grazes"}},
     "groups": {...}, "failures_total", "failures": [first max_failures]}

Each failure is {"name", "class", "verdict", "exact_location" (when the
exact test hits), "line"}: `line` is the case with your answer as its
claim, which `rayproof judge -` judges to the same verdict.

Your function gets the case's numbers as Python floats, exactly the f32
values the oracle decides on; a ray is a `Ray(origin, dir, tmin, tmax)` of
tuples and floats. A `t` you return is read as the case format reads a
claim's decimal: rounded once to the nearest f32 (return
`numpy.float32` arithmetic's result to be judged on what an f32 renderer
computes). `cull`, `tie` and `tmin_open` are written into every case and
are the conventions your function is judged under.
"""

from __future__ import annotations

import json
import math
from typing import Callable, NamedTuple, Optional, Sequence

from . import _native

__all__ = ["Ray", "triangle", "aabb", "point_in_polygon", "winding_number", "sphere",
           "closest_hit"]


class Ray(NamedTuple):
    """`P(t) = origin + t * dir` over `[tmin, tmax]` (`dir` not normalised)."""
    origin: tuple
    dir: tuple
    tmin: float
    tmax: float


def _ray(case) -> Ray:
    return Ray(tuple(case["ray"]["origin"]), tuple(case["ray"]["dir"]),
               case.get("tmin", 0.0), case.get("tmax", math.inf))


def _number(x):
    """A claimed number as JSON text: a finite float as its shortest
    repr; anything else (nan, inf, not a number) as JSON writes it, for
    the judge to refuse in an error row."""
    if isinstance(x, (bool, int)):
        return x
    try:
        x = float(x)
    except (TypeError, ValueError):
        return str(x)
    return x if math.isfinite(x) else str(x)


def _run(test, answer, *, classes, count, seed, t_ulps, max_failures, mesh=None,
         cull=None, tie=None, tmin_open=None):
    cases = _native.cases(tests=test, classes=classes, count=count, seed=seed, mesh=mesh,
                          cull=cull, tie=tie, tmin_open=tmin_open)
    lines = []
    for case in cases:
        claim = {k: _number(v) for k, v in answer(case).items()}
        text = _native.to_line({k: v for k, v in case.items()})
        lines.append(text[:-1] + ',"claim":' + json.dumps(claim) + "}")
    judged = _native.judge_all(lines, t_ulps=t_ulps)
    summary = judged.summary
    prefix = test + "/"
    failures = []
    total = 0
    for case, line, row in zip(cases, lines, judged.rows):
        verdict = row.get("verdict", "error")
        if verdict == "correct":
            continue
        total += 1
        if len(failures) < max_failures:
            f = {"name": case.get("name", "-"), "class": case.get("class", "-"),
                 "verdict": verdict}
            location = (row.get("exact") or {}).get("location")
            if location is not None:
                f["exact_location"] = location
            f["line"] = line
            failures.append(f)
    return {
        "test": test,
        "claims": summary["claims"],
        "errors": summary["errors"],
        "verdicts": summary["verdicts"],
        "classes": {k[len(prefix):] if k.startswith(prefix) else k: v
                    for k, v in sorted(summary["cells"].items())},
        "groups": summary["group_totals"],
        "failures_total": total,
        "failures": failures,
    }


def _hit(t):
    return {"hit": False} if t is None else {"hit": True, "t": t}


def triangle(fn: Callable[[Ray, Sequence], Optional[float]], *, classes=None, count=100, seed=1,
             t_ulps=0, max_failures=10, cull=None, tmin_open=None):
    """`fn(ray, (a, b, c))` -> the hit's t or None, on the barycentric cases
    (rays through vertices and edges, grazes, parallel rays, slivers, huge
    and tiny coordinates, shared edges and fans of small meshes), judged
    against the closed triangle."""
    return _run("barycentric",
                lambda c: _hit(fn(_ray(c), tuple(tuple(v) for v in c["triangle"]))),
                classes=classes, count=count, seed=seed, t_ulps=t_ulps,
                max_failures=max_failures, cull=cull, tmin_open=tmin_open)


def aabb(fn: Callable[[Ray, tuple, tuple], Optional[float]], *, classes=None, count=100, seed=1,
         t_ulps=0, max_failures=10, tmin_open=None):
    """`fn(ray, min, max)` -> the entry t (the larger of tnear and tmin: 0
    from inside) or None, on the slab cases; the box is closed."""
    return _run("slab",
                lambda c: _hit(fn(_ray(c), tuple(c["box"]["min"]), tuple(c["box"]["max"]))),
                classes=classes, count=count, seed=seed, t_ulps=t_ulps,
                max_failures=max_failures, tmin_open=tmin_open)


def point_in_polygon(fn: Callable[[tuple, Sequence], bool], *, classes=None, count=100, seed=1,
                     max_failures=10, tie=None):
    """`fn(point, polygon)` -> inside, on the crossing cases; a point on the
    boundary is inside or outside by the tie rule (`tie`, by default
    left-down)."""
    return _run("crossing",
                lambda c: {"hit": bool(fn(tuple(c["point"]), [tuple(v) for v in c["polygon"]]))},
                classes=classes, count=count, seed=seed, t_ulps=0,
                max_failures=max_failures, tie=tie)


def winding_number(fn: Callable[[tuple, Sequence], int], *, classes=None, count=100, seed=1,
                   max_failures=10, tie=None):
    """`fn(point, polygon)` -> the winding number, on the winding cases."""
    def answer(c):
        w = int(fn(tuple(c["point"]), [tuple(v) for v in c["polygon"]]))
        return {"hit": w != 0, "winding": w}
    return _run("winding", answer, classes=classes, count=count, seed=seed, t_ulps=0,
                max_failures=max_failures, tie=tie)


def sphere(fn: Callable[[Ray, tuple, float], Optional[float]], *, classes=None, count=100, seed=1,
           t_ulps=0, max_failures=10, tmin_open=None):
    """`fn(ray, center, radius)` -> the nearest t in the interval or None, on
    the sphere cases."""
    return _run("sphere",
                lambda c: _hit(fn(_ray(c), tuple(c["sphere"]["center"]), c["sphere"]["radius"])),
                classes=classes, count=count, seed=seed, t_ulps=t_ulps,
                max_failures=max_failures, tmin_open=tmin_open)


def closest_hit(mesh: str, fn: Callable[[Ray], Optional[tuple]], *, classes=None, count=100,
                seed=1, t_ulps=0, max_failures=10, cull=None, tmin_open=None):
    """`fn(ray)` -> (triangle index in the OBJ file `mesh`, t) or None, on
    the hard rays `rayproof cases --mesh` aims at that mesh. Build your
    scene from the same file (`rayproof.Scene.from_obj(mesh).vertices` and
    `.triangles` are the mesh the oracle decides on)."""
    def answer(c):
        hit = fn(_ray(c))
        return {"hit": False} if hit is None else {"hit": True, "prim": int(hit[0]), "t": hit[1]}
    return _run("closest_hit", answer, classes=classes, count=count, seed=seed, t_ulps=t_ulps,
                max_failures=max_failures, mesh=mesh, cull=cull, tmin_open=tmin_open)

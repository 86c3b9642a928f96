"""A renderer author's snapshot test in Python, with rayproof.trial.

Their Möller–Trumbore in f32 (each operation rounded to f32, as in
closest_hit.py), tried on the hard ray-triangle classes and judged
exactly; the scorecard is what a snapshot test keeps
(bindings/python/tests/test_trial.py compares it with
tests/snapshots/snapshot_mt.json). The one-character regression
(`u + v < 1` for `<= 1`) changes it in the classes of rays through
vertices and edges.

    python bindings/python/examples/snapshot_mt.py [--regressed]
"""
import json
import pathlib
import sys

import rayproof.trial as trial

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from closest_hit import cross, dot, f32, sub  # noqa: E402  (the f32 arithmetic)

TRIAL = dict(classes=["vertex", "edge", "near_boundary", "random"], count=100, max_failures=3)


def moller_trumbore(ray, tri, regressed=False):
    """Two-sided Möller–Trumbore in f32: the hit's t, or None."""
    a, b, c = tri
    e1, e2 = sub(b, a), sub(c, a)
    p = cross(ray.dir, e2)
    det = dot(e1, p)
    if det == 0.0:
        return None
    s = sub(ray.origin, a)
    u = f32(dot(s, p) / det)
    q = cross(s, e1)
    v = f32(dot(ray.dir, q) / det)
    w = f32(u + v)
    inside = u >= 0.0 and v >= 0.0 and (w < 1.0 if regressed else w <= 1.0)
    if not inside:
        return None
    t = f32(dot(e2, q) / det)
    return t if ray.tmin <= t <= ray.tmax else None


def scorecard(regressed=False):
    return trial.triangle(lambda r, t: moller_trumbore(r, t, regressed), **TRIAL)


if __name__ == "__main__":
    print(json.dumps(scorecard("--regressed" in sys.argv[1:]), indent=2))

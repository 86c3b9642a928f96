#!/usr/bin/env python3
"""Writes scenes/torus.obj: a torus of 128 x 48 quads split into 12,288
triangles (R = 1, r = 0.4, axis y), for the mesh scene scenes/mesh.txt.

Deterministic: the same file every run (6 decimals per coordinate).
Usage: python3 scripts/make-mesh.py [OUT.obj]
"""
import math
import sys

U, V = 128, 48
R, r = 1.0, 0.4


def main() -> None:
    out = sys.argv[1] if len(sys.argv) > 1 else "scenes/torus.obj"
    lines = [f"# torus R={R} r={r}, {U}x{V} quads, {2 * U * V} triangles (scripts/make-mesh.py)"]
    for i in range(U):
        a = 2 * math.pi * i / U
        for j in range(V):
            b = 2 * math.pi * j / V
            rho = R + r * math.cos(b)
            lines.append(f"v {rho * math.cos(a):.6f} {r * math.sin(b):.6f} {rho * math.sin(a):.6f}")

    def idx(i: int, j: int) -> int:
        return (i % U) * V + (j % V) + 1

    for i in range(U):
        for j in range(V):
            a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
            lines.append(f"f {a} {b} {c}")
            lines.append(f"f {a} {c} {d}")
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()

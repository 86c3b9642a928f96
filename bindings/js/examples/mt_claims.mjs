// A renderer under test in JavaScript: Möller–Trumbore in JS numbers (f64),
// answering every case line on standard input with a claim line.
//   rayproof cases --tests barycentric | node mt_claims.mjs | rayproof judge -
import { createInterface } from "node:readline";
import { readCase, writeCase } from "../cases.mjs";

const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

function mollerTrumbore({ origin, dir }, [v0, v1, v2], tmin = 0, tmax = Infinity) {
  const e1 = sub(v1, v0), e2 = sub(v2, v0), p = cross(dir, e2);
  const det = dot(e1, p);
  if (Math.abs(det) < 1e-12) return null;
  const s = sub(origin, v0), u = dot(s, p) / det;
  if (u < 0 || u > 1) return null;
  const q = cross(s, e1), v = dot(dir, q) / det;
  if (v < 0 || u + v > 1) return null;
  const t = dot(e2, q) / det;
  return t >= tmin && t <= tmax ? t : null;
}

for await (const line of createInterface({ input: process.stdin })) {
  if (!line.trim()) continue;
  const c = readCase(line); // coordinates: the exact f32 (or f64) values
  const t = mollerTrumbore(c.ray, c.triangle, c.tmin, c.tmax);
  // An f32 case's claimed t is an f32: round the f64 result once.
  const claim = t === null ? { hit: false } : { hit: true, t: c.arith === "f64" ? t : Math.fround(t) };
  console.log(writeCase({ ...c, claim }));
}

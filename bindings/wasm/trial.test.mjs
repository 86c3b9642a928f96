// A renderer author's snapshot test in JavaScript (node --test), with
// rayproof's trial: their Möller–Trumbore in f32 (Math.fround each
// operation), its scorecard kept in testdata/snapshot_mt.json. The
// one-character regression (`u + v < 1` for `<= 1`) changes the scorecard,
// in the classes of rays through vertices and edges.
//
// RAYPROOF_UPDATE_SNAPSHOTS=1 node --test bindings/wasm/trial.test.mjs
// rewrites the snapshot.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync, writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { load } from "./rayproof.mjs";
import * as trial from "./trial.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const rp = await load();
const f = Math.fround;

const sub = (a, b) => [f(a[0] - b[0]), f(a[1] - b[1]), f(a[2] - b[2])];
const cross = (a, b) => [
  f(f(a[1] * b[2]) - f(a[2] * b[1])),
  f(f(a[2] * b[0]) - f(a[0] * b[2])),
  f(f(a[0] * b[1]) - f(a[1] * b[0])),
];
const dot = (a, b) => f(f(f(a[0] * b[0]) + f(a[1] * b[1])) + f(a[2] * b[2]));

/** Möller–Trumbore in f32, two-sided; `regressed` drops the edge u + v = 1. */
function mollerTrumbore(ray, [a, b, c], regressed = false) {
  const e1 = sub(b, a);
  const e2 = sub(c, a);
  const p = cross(ray.dir, e2);
  const det = dot(e1, p);
  if (det === 0) return null;
  const s = sub(ray.origin, a);
  const u = f(dot(s, p) / det);
  const q = cross(s, e1);
  const v = f(dot(ray.dir, q) / det);
  const w = f(u + v);
  const inside = u >= 0 && v >= 0 && (regressed ? w < 1 : w <= 1);
  if (!inside) return null;
  const t = f(dot(e2, q) / det);
  return ray.tmin <= t && t <= ray.tmax ? t : null;
}

const options = { classes: ["vertex", "edge", "near_boundary", "random"], count: 100, maxFailures: 3 };
const snapshotPath = join(here, "testdata", "snapshot_mt.json");

test("the scorecard of Möller–Trumbore is its snapshot", () => {
  const card = trial.triangle(rp, (r, t) => mollerTrumbore(r, t), options);
  if (process.env.RAYPROOF_UPDATE_SNAPSHOTS === "1") {
    writeFileSync(snapshotPath, `${JSON.stringify(card, null, 2)}\n`);
  }
  assert.deepEqual(card, JSON.parse(readFileSync(snapshotPath, "utf8")));
  assert.equal(card.claims, 400);
  // Exact on rays through a triangle's own vertices and edges.
  assert.deepEqual(card.classes.vertex.verdicts, { correct: 100 });
  assert.deepEqual(card.classes.edge.verdicts, { correct: 100 });
});

test("the one-character regression changes the snapshot in the vertex and edge classes", () => {
  const good = trial.triangle(rp, (r, t) => mollerTrumbore(r, t), options);
  const bad = trial.triangle(rp, (r, t) => mollerTrumbore(r, t, true), options);
  assert.notDeepEqual(bad, good);
  const moved = Object.keys(good.classes).filter(
    (k) => JSON.stringify(good.classes[k]) !== JSON.stringify(bad.classes[k]),
  );
  assert.ok(moved.includes("vertex") && moved.includes("edge"), moved);
  assert.ok(!moved.includes("random"), moved);
  assert.ok((bad.verdicts.false_miss ?? 0) > (good.verdicts.false_miss ?? 0));
  // Each failure's line judges again to its verdict.
  for (const x of bad.failures) {
    assert.equal(rp.judge(x.line).verdict, x.verdict);
  }
});

test("every trial function answers its own test's cases, and a bad t is an error failure", () => {
  const miss = trial.sphere(rp, () => null, { classes: ["random", "tangent"], count: 10 });
  assert.equal(miss.test, "sphere");
  assert.equal(miss.claims, 20);
  assert.equal(miss.failuresTotal, miss.verdicts.false_miss ?? 0);
  const nan = trial.aabb(rp, () => NaN, { classes: ["random"], count: 4 });
  assert.equal(nan.errors, 4);
  assert.ok(nan.failures.every((x) => x.verdict === "error"));
  const inside = trial.pointInPolygon(rp, () => true, { classes: ["convex"], count: 10 });
  assert.equal(inside.claims, 10);
  const wind = trial.windingNumber(rp, () => 0, { classes: ["star"], count: 5 });
  assert.equal(wind.test, "winding");
  assert.ok(wind.failuresTotal > 0);
});

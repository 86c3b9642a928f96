// node --test bindings/js/renderers.test.mjs: the renderer adapters
// (renderers.mjs) on small meshes — a tetrahedron and a quad, rays through
// faces' interiors, shared edges, vertices, from inside, spawned on the
// surface, and misses — their claims checked against the known answers and,
// where the rayproof binary is at hand, judged by `rayproof judge` with each
// adapter's --judge-flags. The tests of an adapter whose packages are not
// installed (npm install --prefix bindings/js) are skipped.
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync, spawnSync } from "node:child_process";
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { noBinary, runRayproof } from "./cli.mjs";
import { ADAPTERS, caseFloat, openRenderer, parseObj } from "./renderers.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const root = join(here, "..", "..");
const script = join(here, "renderers.mjs");

const installed = async (pkg) => import(pkg).then(() => true, () => false);
const have = { three: await installed("three"), "three-mesh-bvh": await installed("three-mesh-bvh") };
/** A node:test `skip` value for adapter `name`: false when its packages are installed. */
const missing = (name) => {
  const lack = ADAPTERS[name].packages.filter((p) => !have[p]);
  return lack.length ? `${lack.join(", ")} not installed (npm install --prefix bindings/js)` : false;
};

/** Runs renderers.mjs with `args` (and `input` on standard input): { status, stdout, stderr }. */
function run(args, { input, cwd = root } = {}) {
  const r = spawnSync(process.execPath, [script, ...args], { input, cwd, encoding: "utf8" });
  return { status: r.status, stdout: r.stdout, stderr: r.stderr };
}

const tetra = {
  vertices: [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
  // Wound outwards: (b − a) × (c − a) points out of the solid.
  triangles: [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
};
const quad = {
  vertices: [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]],
  // Normal +z; the diagonal 0–2 is the shared edge.
  triangles: [[0, 1, 2], [0, 2, 3]],
};

const key = (t) => [...t].sort((a, b) => a - b).join(",");

// Each ray with the vertex triples a right answer may name (none: a miss)
// two-sided and with back faces culled, and the distance and point where
// f64 arithmetic gives them exactly.
const RAYS = [
  { name: "tetra/interior", mesh: tetra, origin: [0.25, 0.25, -1], dir: [0, 0, 1], both: [[0, 2, 1]], distance: 1, point: [0.25, 0.25, 0] },
  { name: "tetra/slanted", mesh: tetra, origin: [1, 1, 1], dir: [-1, -1, -1], both: [[1, 2, 3]] },
  { name: "tetra/shared_edge", mesh: tetra, origin: [0.5, -1, -1], dir: [0, 1, 1], both: [[0, 2, 1], [0, 1, 3]] },
  { name: "tetra/vertex", mesh: tetra, origin: [-1, -1, -1], dir: [1, 1, 1], both: [[0, 2, 1], [0, 1, 3], [0, 3, 2]] },
  { name: "tetra/from_inside", mesh: tetra, origin: [0.125, 0.125, 0.125], dir: [0, 0, -1], double: [[0, 2, 1]], front: [], distance: 0.125, point: [0.125, 0.125, 0] },
  { name: "tetra/miss", mesh: tetra, origin: [2, 2, 2], dir: [1, 0, 0], both: [] },
  { name: "quad/diagonal", mesh: quad, origin: [0.5, 0.5, 1], dir: [0, 0, -2], both: [[0, 1, 2], [0, 2, 3]], distance: 1, point: [0.5, 0.5, 0] },
  { name: "quad/corner", mesh: quad, origin: [1, 0, 1], dir: [0, 0, -1], both: [[0, 1, 2]], distance: 1, point: [1, 0, 0] },
  { name: "quad/outside", mesh: quad, origin: [1.5, 0.5, 1], dir: [0, 0, -1], both: [] },
  { name: "quad/from_below", mesh: quad, origin: [0.25, 0.75, -1], dir: [0, 0, 1], double: [[0, 2, 3]], front: [], distance: 1, point: [0.25, 0.75, 0] },
  { name: "quad/spawned", mesh: quad, origin: [0.75, 0.25, 0], dir: [0, 0, -1], both: [[0, 1, 2]], distance: 0, point: [0.75, 0.25, 0] },
];

const caseLine = (r) => JSON.stringify({ query: "closest_hit", ray: { origin: r.origin, dir: r.dir }, mesh: r.mesh, name: r.name });
const casesText = RAYS.map(caseLine).join("\n") + "\n";

/** The claims' lines, checked: each case's bytes kept, the claim one of the right answers. */
function checkClaims(name, stdout, rays = RAYS, input = casesText) {
  const front = ADAPTERS[name].side === "FrontSide";
  const lines = stdout.trimEnd().split("\n");
  const cases = input.trimEnd().split("\n");
  assert.equal(lines.length, rays.length);
  lines.forEach((line, i) => {
    const r = rays[i];
    assert.ok(line.startsWith(cases[i].slice(0, -1) + ',"claim":'), `${r.name}: the case's bytes come back first`);
    const { claim } = JSON.parse(line);
    const want = (front ? r.front : r.double) ?? r.both;
    if (!want.length) {
      assert.deepEqual(claim, { hit: false }, r.name);
      return;
    }
    assert.equal(claim.hit, true, r.name);
    assert.deepEqual(Object.keys(claim), ["hit", "vertices", "distance", "point"], r.name);
    assert.ok(want.map(key).includes(key(claim.vertices)), `${r.name}: ${claim.vertices} is not one of ${JSON.stringify(want)}`);
    // The vertices are those of the file's triangle, in its order (a rotation at most).
    const tri = r.mesh.triangles.find((t) => key(t) === key(claim.vertices));
    assert.ok([0, 1, 2].some((s) => [0, 1, 2].every((k) => claim.vertices[k] === tri[(k + s) % 3])), `${r.name}: winding kept`);
    if (r.distance !== undefined) assert.equal(claim.distance, r.distance, `${r.name}: distance`);
    if (r.point !== undefined) assert.deepEqual(claim.point, r.point, `${r.name}: point`);
  });
  return lines;
}

/** Judges claim lines (on standard input) with the adapter's judge flags; the rows, all correct. */
function judgeAllCorrect(name, claims, extra = []) {
  const flags = run([name, "--judge-flags"]).stdout.trim().split(" ");
  const rows = runRayproof(["judge", "-", ...flags, ...extra], claims).trimEnd().split("\n").map((l) => JSON.parse(l));
  assert.equal(rows.length, claims.trimEnd().split("\n").length);
  for (const row of rows) assert.equal(row.verdict, "correct", JSON.stringify(row));
  return rows;
}

for (const name of Object.keys(ADAPTERS)) {
  test(`${name}: interiors, shared edges, vertices, inside, spawned and misses`, { skip: missing(name) }, () => {
    const r = run([name, "-"], { input: casesText });
    assert.equal(r.status, 0, r.stderr);
    checkClaims(name, r.stdout);
    assert.match(r.stderr, new RegExp(`^${name} \\(three 0\\.\\d+\\.\\d+.*\\): ${RAYS.length} closest_hit cases answered on 2 scenes\\n$`));
  });

  test(`${name}: rayproof judge with its --judge-flags finds every claim correct`, { skip: missing(name) || noBinary }, () => {
    const rows = judgeAllCorrect(name, run([name, "-"], { input: casesText }).stdout);
    // Where f64 gives the distance and point exactly, the judge reads them so.
    rows.forEach((row, i) => {
      if (row.exact.hit && RAYS[i].distance !== undefined) {
        assert.equal(row.distance_ulps, 0, RAYS[i].name);
        assert.equal(row.point_ulps, 0, RAYS[i].name);
      }
    });
  });
}

test("threejs-front without --cull back is judged wrong where it culls: the flag states a real convention", { skip: missing("threejs-front") || noBinary }, () => {
  const claims = run(["threejs-front", "-"], { input: casesText }).stdout;
  const rows = runRayproof(["judge", "-", "--claims-arith", "f64", "--no-fail"], claims).trimEnd().split("\n").map((l) => JSON.parse(l));
  const wrong = rows.filter((row) => row.verdict !== "correct").map((row) => RAYS[row.line - 1].name);
  assert.deepEqual(wrong, ["tetra/from_inside", "quad/from_below"]);
});

test("OBJ meshes resolve against the cases file's folder, or --mesh-dir", { skip: missing("threejs") }, (t) => {
  const dir = mkdtempSync(join(tmpdir(), "rayproof-renderers-"));
  t.after(() => rmSync(dir, { recursive: true, force: true }));
  // The tetrahedron as OBJ: a comment, v/vt and v//vn indices, negative ones.
  writeFileSync(join(dir, "tetra.obj"), "# tetra\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1/1 2/2 4/4\nf -4 -1 -2\nf 2//1 3//1 4//1\n");
  const rays = RAYS.filter((r) => r.mesh === tetra);
  const input = rays.map((r) => JSON.stringify({ query: "closest_hit", ray: { origin: r.origin, dir: r.dir }, mesh: "tetra.obj", name: r.name })).join("\n") + "\n";
  writeFileSync(join(dir, "cases.jsonl"), input);
  const fromFile = run(["threejs", join(dir, "cases.jsonl")]);
  assert.equal(fromFile.status, 0, fromFile.stderr);
  checkClaims("threejs", fromFile.stdout, rays, input);
  const fromStdin = run(["threejs", "-", "--mesh-dir", dir], { input, cwd: tmpdir() });
  assert.equal(fromStdin.stdout, fromFile.stdout);
  const lost = run(["threejs", "-"], { input, cwd: tmpdir() });
  assert.equal(lost.status, 1);
  assert.match(lost.stderr, /^renderers\.mjs: stdin line 1: mesh .*tetra\.obj: no such file\n$/);
  if (!noBinary) {
    writeFileSync(join(dir, "claims.jsonl"), fromFile.stdout);
    const rows = runRayproof(["judge", join(dir, "claims.jsonl"), "--claims-arith", "f64"]).trimEnd().split("\n");
    assert.ok(rows.every((l) => JSON.parse(l).verdict === "correct"), rows.join("\n"));
  }
});

test("three-mesh-bvh renumbers the triangles: its faceIndex is not the file's, its vertices are", { skip: missing("three-mesh-bvh") }, async () => {
  // A 6 × 6 grid of quads in z = 0: 72 triangles, more than a BVH leaf holds.
  const n = 6;
  const vertices = [];
  for (let j = 0; j <= n; j++) for (let i = 0; i <= n; i++) vertices.push(i, j, 0);
  const triangles = [];
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) {
      const a = j * (n + 1) + i;
      triangles.push([a, a + 1, a + n + 2], [a, a + n + 2, a + n + 1]);
    }
  }
  const scene = (await openRenderer("three-mesh-bvh")).scene({ vertices: Float32Array.from(vertices), triangles: Uint32Array.from(triangles.flat()) });
  let renumbered = 0;
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) {
      // The centre of the cell's lower-right triangle (y < x within the cell).
      const hit = scene.cast({ origin: [i + 0.75, j + 0.25, 1], dir: [0, 0, -1] });
      const prim = 2 * (j * n + i);
      assert.equal(key([hit.face.a, hit.face.b, hit.face.c]), key(triangles[prim]));
      if (hit.faceIndex !== prim) renumbered++;
    }
  }
  assert.ok(renumbered > 0, "the BVH kept the file's order: the renumbering this adapter guards against did not happen");
});

test("the f32 reading of a coordinate is exact, or refused", () => {
  assert.equal(caseFloat(0.1, "f32", "x"), Math.fround(0.1));
  assert.equal(caseFloat(0.1, "f64", "x"), 0.1);
  assert.ok(Object.is(caseFloat(-0, "f32", "x"), -0));
  // 1.000000059604644775390625001 is 1 + 2^-23 in f32; JSON.parse gives
  // 1 + 2^-24, halfway between 1 and 1 + 2^-23: refused, not rounded to 1.
  assert.throws(() => caseFloat(JSON.parse("1.000000059604644775390625001"), "f32", "ray.dir[0]"), /ray\.dir\[0\]: .* halfway between two f32 values/);
  assert.throws(() => caseFloat(2 ** -150, "f32", "x"), /halfway/);
  assert.throws(() => caseFloat(1e39, "f32", "x"), /beyond the largest f32/);
  assert.throws(() => caseFloat("0x1p-3", "f32", "x"), /not hex-float or bits strings/);
  assert.throws(() => parseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "f32", "m.obj"), /m\.obj line 4: vertex index 4 is out of range: 3 vertices so far/);
  assert.throws(() => parseObj("v 0 0 0x1\n", "f32", "m.obj"), /m\.obj line 1: expected a finite number, found `0x1`/);
  assert.throws(() => parseObj("v 0 0 0\n", "f32", "m.obj"), /without a face/);
});

test("--judge-flags and --list", () => {
  assert.equal(run(["threejs", "--judge-flags"]).stdout, "--claims-arith f64\n");
  assert.equal(run(["three-mesh-bvh-front", "--judge-flags"]).stdout, "--claims-arith f64 --cull back\n");
  const rows = run(["--list"]).stdout.trimEnd().split("\n").map((l) => JSON.parse(l));
  assert.deepEqual(rows.map((r) => r.name), Object.keys(ADAPTERS));
  for (const row of rows) {
    assert.equal(row.status, missing(row.name) ? "skipped" : "installed");
    assert.match(row.install, /^npm install --prefix \S+/);
    for (const [pkg, version] of Object.entries(row.packages)) {
      assert.match(version, /^\d+\.\d+\.\d+$/);
      if (have[pkg]) assert.equal(row.versions[pkg], version, `${pkg}: the installed version is the pinned one`);
    }
  }
});

test("without the packages: --list says skipped with the install command, a run exits 3 saying so", (t) => {
  // A copy of the adapter where no node_modules is reachable.
  const dir = mkdtempSync(join(tmpdir(), "rayproof-bare-"));
  t.after(() => rmSync(dir, { recursive: true, force: true }));
  for (const f of ["renderers.mjs", "package.json"]) writeFileSync(join(dir, f), readFileSync(join(here, f)));
  const node = (args, input) => spawnSync(process.execPath, [join(dir, "renderers.mjs"), ...args], { cwd: dir, input, encoding: "utf8" });
  const rows = node(["--list"]).stdout.trimEnd().split("\n").map((l) => JSON.parse(l));
  for (const row of rows) {
    assert.equal(row.status, "skipped");
    assert.match(row.why, /^not installed: three/);
    assert.equal(row.install, "npm install --prefix . --no-audit --no-fund");
  }
  const r = node(["three-mesh-bvh", "-"], casesText);
  assert.equal(r.status, 3);
  assert.equal(r.stdout, "");
  assert.equal(r.stderr, "renderers.mjs: three is not installed: npm install --prefix . --no-audit --no-fund\n");
  assert.equal(node(["threejs-front", "--judge-flags"]).stdout, "--claims-arith f64 --cull back\n");
});

test("bad input: one line of what is wrong, no stack trace", { skip: missing("threejs") }, () => {
  const bad = [
    [["nope", "-"], "", 2, /^renderers\.mjs: unknown renderer `nope`: one of threejs, /],
    [["threejs"], "", 2, /^renderers\.mjs: no cases file/],
    [["threejs", "/no/such/cases.jsonl"], "", 1, /^renderers\.mjs: \/no\/such\/cases\.jsonl: no such file\n$/],
    [["threejs", "-", "--frobnicate"], "", 2, /^renderers\.mjs: unknown option `--frobnicate`/],
    [["threejs", "-"], "Warp 1.0 initialized\n", 1, /^renderers\.mjs: stdin line 1: not a JSON object: "Warp 1\.0 initialized"\n$/],
    [["threejs", "-"], `${caseLine({ ...RAYS[0], origin: ["0x1p-2", 0.25, -1] })}\n`, 1, /^renderers\.mjs: stdin line 1: ray\.origin\[0\]: "0x1p-2": this adapter reads/],
    [["threejs", "-"], '{"query":"closest_hit","ray":{"origin":[0,0,0],"dir":[0,0,1]}}\n', 1, /^renderers\.mjs: stdin line 1: a closest_hit case needs "mesh"/],
    [["threejs", "-"], `${caseLine({ ...RAYS[0], mesh: { vertices: [[0, 0, 0]], triangles: [[0, 0, 1]] } })}\n`, 1, /stdin line 1: mesh\.triangles\[0\]: expected three vertex indices below 1/],
  ];
  for (const [args, input, status, message] of bad) {
    const r = run(args, { input });
    assert.equal(r.status, status, `${args.join(" ")}: ${r.stderr}`);
    assert.match(r.stderr, message);
    assert.doesNotMatch(r.stderr, /\n\s+at /, "no stack trace");
  }
});

test("other queries are left out, and cases with conventions of their own counted: said so", { skip: missing("threejs") }, () => {
  const input = `{"query":"barycentric","ray":{"origin":[0,0,-1],"dir":[0,0,1]},"triangle":[[0,0,0],[1,0,0],[0,1,0]]}\n${caseLine(RAYS[0])}\n`;
  const r = run(["threejs", "-"], { input });
  assert.equal(r.status, 0, r.stderr);
  assert.equal(r.stdout.trimEnd().split("\n").length, 1);
  assert.match(r.stderr, /1 closest_hit cases answered on 1 scene; 1 lines of other queries left out/);
  const own = run(["threejs-front", "-"], { input: `${caseLine(RAYS[0]).slice(0, -1)},"cull":"none"}\n${caseLine(RAYS[1]).slice(0, -1)},"cull":"back"}\n` });
  assert.match(own.stderr, /2 closest_hit cases answered on 1 scene; 1 cases state a cull or tmin_open of their own/);
});

test("the bunny: every adapter answers every case of `rayproof cases --mesh`, and the judge reads every claim", { skip: missing("threejs") || noBinary }, () => {
  const cases = runRayproof(["cases", "--mesh", join(root, "scenes", "bunny.obj"), "--count", "5"]);
  const n = cases.trimEnd().split("\n").length;
  for (const name of Object.keys(ADAPTERS)) {
    if (missing(name)) continue;
    const claims = execFileSync(process.execPath, [script, name, "-", "--mesh-dir", root], { input: cases, encoding: "utf8", stdio: ["pipe", "pipe", "pipe"] });
    assert.equal(claims.trimEnd().split("\n").length, n);
    const flags = run([name, "--judge-flags"]).stdout.trim().split(" ");
    const rows = runRayproof(["judge", "-", "--mesh-dir", root, "--no-fail", ...flags], claims).trimEnd().split("\n").map((l) => JSON.parse(l));
    assert.equal(rows.length, n);
    assert.deepEqual(rows.filter((row) => row.error), [], `${name}: no error rows`);
  }
});

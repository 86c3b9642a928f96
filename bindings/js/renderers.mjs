#!/usr/bin/env node
// Renderer adapters: the ray casters of the JavaScript world answer rayproof's
// closest_hit cases, each in its own terms, for `rayproof judge`.
//
//   node bindings/js/renderers.mjs NAME CASES.jsonl [--mesh-dir DIR] > CLAIMS.jsonl
//   node bindings/js/renderers.mjs NAME --judge-flags   the judge flags of NAME's conventions
//   node bindings/js/renderers.mjs --list               each adapter: installed or skipped
//
// CASES.jsonl is `-` for standard input. Each adapter builds ONE scene of the
// whole mesh (per distinct mesh of the cases), casts every closest_hit case's
// ray at it and writes the case line back, byte for byte, with "claim" added:
// {"hit": true, "vertices": [i, j, k], "distance": d, "point": [x, y, z]} as
// the renderer gave them (the hit face's vertex indices from the geometry's
// index buffer, three.js's `distance` and `point`), or {"hit": false}. Lines
// of other queries are left out (a note on standard error counts them).
//
// Names (README.md of this folder says why each flag):
//   threejs                three.js Raycaster on a Mesh, side DoubleSide
//   threejs-front          the same, side FrontSide          (--cull back)
//   three-mesh-bvh         three-mesh-bvh's acceleratedRaycast after
//                          computeBoundsTree, firstHitOnly, DoubleSide
//   three-mesh-bvh-front   the same, side FrontSide          (--cull back)
// Every adapter's answers are f64 JS numbers: --claims-arith f64.
//
// Coordinates are read with JSON.parse and, for an f32 case, Math.fround:
// exact for every decimal whose f64 reading is not halfway between two f32
// values (each decimal `rayproof cases` writes is the f32 value itself); a
// coordinate that is such a tie, or a hex-float or "bits:" string, is refused
// with a message naming it. Exit codes: 0 done, 1 a bad case or mesh, 2 a
// usage error, 3 the renderer's packages are not installed.
import { createReadStream, existsSync, readFileSync } from "node:fs";
import { dirname, isAbsolute, join, relative, resolve } from "node:path";
import { createInterface } from "node:readline";
import { fileURLToPath, pathToFileURL } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));

/** An error in the input or the invocation, shown as its message alone. */
export class InputError extends Error {
  constructor(message, code = 1) {
    super(message);
    this.name = "InputError";
    this.code = code;
  }
}

// ---------------------------------------------------------------------------
// The adapters.

const THREE = "three";
const BVH = "three-mesh-bvh";

/** Each adapter: the packages it needs, three's material side, whether it builds a BVH. */
export const ADAPTERS = {
  threejs: {
    packages: [THREE],
    side: "DoubleSide",
    bvh: false,
    about: "three.js Raycaster.intersectObject on one Mesh of the whole mesh, material side DoubleSide: every triangle tested, the hits sorted by distance, the first taken",
  },
  "threejs-front": {
    packages: [THREE],
    side: "FrontSide",
    bvh: false,
    about: "as threejs, with material side FrontSide (back faces culled)",
  },
  "three-mesh-bvh": {
    packages: [THREE, BVH],
    side: "DoubleSide",
    bvh: true,
    about: "three-mesh-bvh: geometry.computeBoundsTree() (default options), Mesh.raycast = acceleratedRaycast, raycaster.firstHitOnly = true, material side DoubleSide",
  },
  "three-mesh-bvh-front": {
    packages: [THREE, BVH],
    side: "FrontSide",
    bvh: true,
    about: "as three-mesh-bvh, with material side FrontSide (back faces culled)",
  },
};

/**
 * The judge flags that state an adapter's conventions:
 * - `--claims-arith f64`: three.js computes in JS numbers (f64) from the
 *   Float32Array positions and answers f64 `distance` and `point`, which are
 *   judged unrounded, in f64 ulps.
 * - `--cull back` for FrontSide: three.js keeps a triangle (a, b, c) of the
 *   index buffer as a front face when D · ((b − a) × (c − a)) < 0 (its
 *   Ray.intersectTriangle culls DdN > 0), the judge's front face.
 * - no `--tmin` and no `--tmin-open`: raycaster.near is 0 and three.js drops
 *   a hit only when its distance < near, so a hit at t = 0 counts, as in the
 *   judge's closed [0, tmax].
 */
export function judgeFlags(name) {
  const a = adapterOf(name);
  return ["--claims-arith", "f64", ...(a.side === "FrontSide" ? ["--cull", "back"] : [])];
}

function adapterOf(name) {
  const a = Object.hasOwn(ADAPTERS, name) ? ADAPTERS[name] : undefined;
  if (!a) throw new InputError(`unknown renderer \`${name}\`: one of ${Object.keys(ADAPTERS).join(", ")}`, 2);
  return a;
}

/** The versions package.json of this folder pins. */
function pinned() {
  return JSON.parse(readFileSync(join(here, "package.json"), "utf8")).optionalDependencies;
}

/** The command that installs the packages (run from the current folder). */
export function installCommand() {
  const dir = relative(process.cwd(), here) || ".";
  return `npm install --prefix ${dir} --no-audit --no-fund`;
}

/** The installed version of a package, or null when it is not installed here. */
function installedVersion(pkg) {
  let dir;
  try {
    dir = dirname(fileURLToPath(import.meta.resolve(pkg)));
  } catch {
    return null;
  }
  for (; dir !== dirname(dir); dir = dirname(dir)) {
    const file = join(dir, "package.json");
    if (existsSync(file)) {
      const p = JSON.parse(readFileSync(file, "utf8"));
      if (p.name === pkg) return p.version;
    }
  }
  return null;
}

/** One line per adapter for --list: installed (with versions) or skipped (with the install command). */
export function listing() {
  const pins = pinned();
  return Object.entries(ADAPTERS).map(([name, a]) => {
    const versions = Object.fromEntries(a.packages.map((p) => [p, installedVersion(p)]));
    const missing = a.packages.filter((p) => versions[p] === null);
    const row = { name, status: missing.length ? "skipped" : "installed", versions };
    if (missing.length) row.why = `not installed: ${missing.join(", ")}`;
    row.install = installCommand();
    row.packages = Object.fromEntries(a.packages.map((p) => [p, pins[p]]));
    row.judge_flags = judgeFlags(name);
    row.about = a.about;
    return row;
  });
}

/** Imports a package, or throws an InputError (code 3) with the install command. */
async function need(pkg) {
  try {
    return await import(pkg);
  } catch (e) {
    if (e?.code === "ERR_MODULE_NOT_FOUND" && installedVersion(pkg) === null) {
      throw new InputError(`${pkg} is not installed: ${installCommand()}`, 3);
    }
    throw e;
  }
}

/**
 * The renderer `name`, loaded: { name, versions, scene(mesh) }, where
 * scene(mesh) builds the one scene of a mesh ({vertices: Float32Array or
 * Float64Array, 3 per vertex; triangles: Uint32Array, 3 per triangle}) and
 * returns { object, cast(ray) }: cast gives three's first intersection
 * (distance, point, face, faceIndex) or null.
 */
export async function openRenderer(name) {
  const a = adapterOf(name);
  const three = await need(THREE);
  const bvh = a.bvh ? await need(BVH) : null;
  const versions = Object.fromEntries(a.packages.map((p) => [p, installedVersion(p)]));
  const scene = (mesh) => {
    const geometry = new three.BufferGeometry();
    geometry.setAttribute("position", new three.BufferAttribute(mesh.vertices, 3));
    geometry.setIndex(new three.BufferAttribute(mesh.triangles, 1));
    const material = new three.MeshBasicMaterial({ side: three[a.side] });
    const object = new three.Mesh(geometry, material);
    if (bvh) {
      // Reorders geometry.index (not the positions): faceIndex is then a
      // position in the BVH's order, and face.a/b/c still the file's vertices.
      bvh.computeBoundsTree.call(geometry);
      object.raycast = bvh.acceleratedRaycast;
    }
    const raycaster = new three.Raycaster();
    raycaster.firstHitOnly = a.bvh;
    const origin = new three.Vector3();
    const dir = new three.Vector3();
    const cast = ({ origin: o, dir: d, tmin, tmax }) => {
      origin.set(o[0], o[1], o[2]);
      dir.set(d[0], d[1], d[2]);
      // Raycaster wants a unit direction; near and far are distances along it.
      const length = dir.length();
      raycaster.set(origin, dir.normalize());
      raycaster.near = tmin === undefined ? 0 : tmin * length;
      raycaster.far = tmax === undefined ? Infinity : tmax * length;
      const hits = raycaster.intersectObject(object, false);
      return hits.length ? hits[0] : null;
    };
    return { object, cast };
  };
  return { name, versions, cull: a.side === "FrontSide" ? "back" : "none", scene };
}

/** The claim of three's intersection (or null), in three's own terms. */
export function claimOf(hit) {
  if (!hit) return { hit: false };
  const { face, point } = hit;
  return { hit: true, vertices: [face.a, face.b, face.c], distance: hit.distance, point: [point.x, point.y, point.z] };
}

// ---------------------------------------------------------------------------
// Reading cases and meshes.

const f32 = new Float32Array(1);
const u32 = new Uint32Array(f32.buffer);

/** The f32 next to `v` (an f32 value) towards `x`. */
function f32Towards(v, x) {
  if (v === 0) return x > 0 ? 2 ** -149 : -(2 ** -149);
  f32[0] = v;
  u32[0] += (x > v) === (v > 0) ? 1 : -1;
  return f32[0];
}

/**
 * A coordinate as the float of `arith` it names: `x` is JSON.parse's reading
 * (the f64 nearest the decimal). For f32, Math.fround(x) is the f32 nearest
 * the decimal unless x is halfway between two f32 values (every f32 midpoint
 * is an f64, so a decimal whose f64 is not one rounds as its f64 does).
 */
export function caseFloat(x, arith, where) {
  if (typeof x === "string") {
    throw new InputError(`${where}: ${JSON.stringify(x)}: this adapter reads coordinates written as decimals, not hex-float or bits strings`);
  }
  if (typeof x !== "number" || !Number.isFinite(x)) {
    throw new InputError(`${where}: expected a finite number, found ${JSON.stringify(x) ?? String(x)}`);
  }
  if (arith === "f64") return x;
  const v = Math.fround(x);
  if (!Number.isFinite(v)) throw new InputError(`${where}: ${x} is beyond the largest f32`);
  if (v !== x && x - v === f32Towards(v, x) - x) {
    throw new InputError(`${where}: ${x} reads as an f64 halfway between two f32 values, so its f32 depends on digits JSON.parse drops: write the f32 value itself`);
  }
  return v;
}

function vec3(v, arith, where) {
  if (!Array.isArray(v) || v.length !== 3) throw new InputError(`${where}: expected [x, y, z], found ${JSON.stringify(v)}`);
  return v.map((x, k) => caseFloat(x, arith, `${where}[${k}]`));
}

const DECIMAL = /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/;

/** Parses OBJ text as rayproof does (v and f lines, fans, negative indices); `name` labels errors. */
export function parseObj(text, arith, name) {
  const vertices = [];
  const triangles = [];
  const lines = text.split("\n");
  for (let i = 0; i < lines.length; i++) {
    const words = lines[i].split("#")[0].trim().split(/\s+/);
    const err = (message) => new InputError(`${name} line ${i + 1}: ${message}`);
    if (words[0] === "v") {
      for (let k = 1; k <= 3; k++) {
        const w = words[k];
        if (w === undefined) throw err(`a vertex needs 3 coordinates, found ${k - 1}`);
        if (!DECIMAL.test(w)) throw err(`expected a finite number, found \`${w}\``);
        vertices.push(caseFloat(Number(w), arith, `${name} line ${i + 1}`));
      }
    } else if (words[0] === "f") {
      const n = vertices.length / 3;
      const face = words.slice(1).map((w) => {
        const index = w.split("/")[0];
        if (!/^[+-]?\d+$/.test(index)) throw err(`expected a vertex index, found \`${w}\``);
        const k = Number(index);
        const resolved = k > 0 ? k - 1 : n + k;
        if (k === 0 || resolved < 0 || resolved >= n) throw err(`vertex index ${k} is out of range: ${n} vertices so far`);
        return resolved;
      });
      if (face.length < 3) throw err(`a face needs at least 3 vertices, found ${face.length}`);
      for (let k = 1; k < face.length - 1; k++) triangles.push(face[0], face[k], face[k + 1]);
    }
  }
  if (!triangles.length) throw new InputError(`${name}: the file ends without a face (\`f\` line): a mesh needs at least one`);
  return packMesh(vertices, triangles, arith);
}

function packMesh(vertices, triangles, arith) {
  return {
    vertices: arith === "f64" ? Float64Array.from(vertices) : Float32Array.from(vertices),
    triangles: Uint32Array.from(triangles),
  };
}

/** An inline mesh {vertices: [[x, y, z], …], triangles: [[i, j, k], …]}. */
export function inlineMesh(m, arith, where) {
  const { vertices, triangles } = m;
  if (!Array.isArray(vertices) || !Array.isArray(triangles) || !triangles.length) {
    throw new InputError(`${where}: an inline mesh is {"vertices": [[x, y, z], …], "triangles": [[i, j, k], …]} with at least one triangle`);
  }
  const flat = vertices.flatMap((v, i) => vec3(v, arith, `${where}.vertices[${i}]`));
  const tri = triangles.flatMap((t, i) => {
    const ok = Array.isArray(t) && t.length === 3 && t.every((k) => Number.isInteger(k) && k >= 0 && k < vertices.length);
    if (!ok) throw new InputError(`${where}.triangles[${i}]: expected three vertex indices below ${vertices.length}, found ${JSON.stringify(t)}`);
    return t;
  });
  return packMesh(flat, tri, arith);
}

/** The ray and interval of a closest_hit case, as the floats of its precision. */
export function caseRay(c, where) {
  const arith = c.arith ?? "f32";
  if (arith !== "f32" && arith !== "f64") throw new InputError(`${where}: \`arith\` is "f32" or "f64", not ${JSON.stringify(arith)}`);
  if (typeof c.ray !== "object" || c.ray === null) throw new InputError(`${where}: a closest_hit case needs "ray": {"origin": [x, y, z], "dir": [x, y, z]}`);
  const ray = { origin: vec3(c.ray.origin, arith, `${where}: ray.origin`), dir: vec3(c.ray.dir, arith, `${where}: ray.dir`) };
  for (const k of ["tmin", "tmax"]) if (c[k] !== undefined && c[k] !== null) ray[k] = caseFloat(c[k], arith, `${where}: ${k}`);
  return ray;
}

// ---------------------------------------------------------------------------
// The command.

/**
 * Answers the case lines of `input` (a readable stream) with `renderer`
 * (openRenderer's), writing claim lines with `write`; mesh paths resolve
 * against `meshDir`. Returns the counts of lines answered and left out.
 */
export async function answer(renderer, input, write, { meshDir, source }) {
  const scenes = new Map();
  let n = 0;
  let answered = 0;
  let others = 0;
  let ownConventions = 0;
  for await (const raw of createInterface({ input, crlfDelay: Infinity })) {
    n++;
    const where = `${source} line ${n}`;
    const line = raw.trim();
    if (!line) continue;
    let c;
    try {
      c = JSON.parse(line);
    } catch {
      throw new InputError(`${where}: not a JSON object: ${JSON.stringify(line.slice(0, 60))}${line.length > 60 ? "…" : ""}`);
    }
    if (typeof c !== "object" || c === null || Array.isArray(c)) throw new InputError(`${where}: not a JSON object`);
    if (c.query !== "closest_hit") {
      others++;
      continue;
    }
    if ("claim" in c) throw new InputError(`${where}: the case already has a claim`);
    // The judge applies a case's own convention over the adapter's flags.
    if ((c.cull !== undefined && c.cull !== (renderer.cull ?? "none")) || c.tmin_open === true) ownConventions++;
    const ray = caseRay(c, where);
    const arith = c.arith ?? "f32";
    let key;
    let load;
    if (typeof c.mesh === "string") {
      const path = isAbsolute(c.mesh) ? c.mesh : resolve(meshDir, c.mesh);
      key = `${arith} file ${path}`;
      load = () => {
        let text;
        try {
          text = readFileSync(path, "utf8");
        } catch (e) {
          throw new InputError(`${where}: mesh ${path}: ${e.code === "ENOENT" ? "no such file" : e.message}`);
        }
        return parseObj(text, arith, path);
      };
    } else if (typeof c.mesh === "object" && c.mesh !== null) {
      key = `${arith} inline ${JSON.stringify(c.mesh)}`;
      load = () => inlineMesh(c.mesh, arith, `${where}: mesh`);
    } else {
      throw new InputError(`${where}: a closest_hit case needs "mesh": an OBJ path or {"vertices": …, "triangles": …}`);
    }
    let scene = scenes.get(key);
    if (!scene) {
      scene = renderer.scene(load());
      scenes.set(key, scene);
    }
    const claim = JSON.stringify(claimOf(scene.cast(ray)));
    // The case's own bytes, then the claim: nothing of the case is rewritten.
    write(`${line.slice(0, line.lastIndexOf("}"))},"claim":${claim}}\n`);
    answered++;
  }
  return { answered, others, ownConventions, scenes: scenes.size };
}

const USAGE = `usage: node bindings/js/renderers.mjs NAME CASES.jsonl [--mesh-dir DIR] > CLAIMS.jsonl
       node bindings/js/renderers.mjs NAME --judge-flags
       node bindings/js/renderers.mjs --list
NAME: ${Object.keys(ADAPTERS).join(", ")}; CASES.jsonl \`-\` for standard input.
Mesh paths resolve against DIR, else the cases file's folder (the current
folder for standard input). Then: rayproof judge CLAIMS.jsonl $(node bindings/js/renderers.mjs NAME --judge-flags)`;

async function main(argv) {
  if (argv.includes("--help") || argv.includes("-h")) {
    console.log(USAGE);
    return 0;
  }
  if (argv[0] === "--list") {
    if (argv.length > 1) throw new InputError(`--list takes no arguments\n${USAGE}`, 2);
    for (const row of listing()) process.stdout.write(`${JSON.stringify(row)}\n`);
    return 0;
  }
  const [name, ...rest] = argv;
  if (name === undefined || name.startsWith("-")) throw new InputError(USAGE, 2);
  adapterOf(name);
  if (rest[0] === "--judge-flags") {
    if (rest.length > 1) throw new InputError(`--judge-flags takes no other arguments\n${USAGE}`, 2);
    process.stdout.write(`${judgeFlags(name).join(" ")}\n`);
    return 0;
  }
  let file;
  let meshDir;
  for (let i = 0; i < rest.length; i++) {
    if (rest[i] === "--mesh-dir") {
      meshDir = rest[++i];
      if (meshDir === undefined) throw new InputError(`--mesh-dir needs a folder\n${USAGE}`, 2);
    } else if (rest[i].startsWith("-") && rest[i] !== "-") {
      throw new InputError(`unknown option \`${rest[i]}\`\n${USAGE}`, 2);
    } else if (file === undefined) {
      file = rest[i];
    } else {
      throw new InputError(`one cases file, not \`${file}\` and \`${rest[i]}\`\n${USAGE}`, 2);
    }
  }
  if (file === undefined) throw new InputError(`no cases file (\`-\` for standard input)\n${USAGE}`, 2);
  const renderer = await openRenderer(name);
  // A renderer's console output must not land among the claims.
  for (const k of ["log", "info", "debug"]) console[k] = console.error;
  let input = process.stdin;
  if (file !== "-") {
    if (!existsSync(file)) throw new InputError(`${file}: no such file`);
    input = createReadStream(file);
    await new Promise((ok, fail) => input.once("open", ok).once("error", (e) => fail(new InputError(`${file}: ${e.message}`))));
  }
  const dir = resolve(meshDir ?? (file === "-" ? "." : dirname(file)));
  const write = (s) => process.stdout.write(s);
  const { answered, others, ownConventions, scenes } = await answer(renderer, input, write, { meshDir: dir, source: file === "-" ? "stdin" : file });
  const versions = Object.entries(renderer.versions).map(([p, v]) => `${p} ${v}`).join(", ");
  let note = `${name} (${versions}): ${answered} closest_hit cases answered on ${scenes} scene${scenes === 1 ? "" : "s"}`;
  if (others) note += `; ${others} lines of other queries left out`;
  if (ownConventions) note += `; ${ownConventions} cases state a cull or tmin_open of their own, which the judge applies instead of this renderer's`;
  process.stderr.write(`${note}\n`);
  return 0;
}

if (process.argv[1] && import.meta.url === pathToFileURL(resolve(process.argv[1])).href) {
  process.stdout.on("error", (e) => {
    if (e.code === "EPIPE") process.exit(0);
    throw e;
  });
  main(process.argv.slice(2)).then(
    (code) => {
      process.exitCode = code;
    },
    (e) => {
      if (!(e instanceof InputError)) throw e;
      process.stderr.write(`renderers.mjs: ${e.message}\n`);
      process.exitCode = e.code;
    },
  );
}

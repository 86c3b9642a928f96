// node --test bindings/js/test.mjs: the JS case reader and writer (a thin
// layer over the WebAssembly module, bindings/wasm) bit for bit against
// rayproof's native Rust reader and writer (testdata/numbers.jsonl, written
// by tests/it/js_numbers.rs) and, where the rayproof binary is at hand
// ($RAYPROOF_BIN, else target/{release,debug}/rayproof), against
// `rayproof cases`, `rayproof check` and `rayproof judge` on whole cases.
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync, spawnSync } from "node:child_process";
import { readFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { noBinary, runRayproof } from "./cli.mjs";
import {
  CaseError,
  JsonNumber,
  bitsToFloat,
  decimalToFloat,
  formatFloat,
  hexToFloat,
  readCase,
  readCoordinate,
  wasmPath,
  writeCase,
} from "./cases.mjs";
import { load } from "../wasm/rayproof.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const root = join(here, "..", "..");

function bitsOf(x, precision) {
  const view = new DataView(new ArrayBuffer(8));
  if (precision === "f32") {
    view.setFloat32(0, x);
    return view.getUint32(0).toString(16).padStart(8, "0");
  }
  view.setFloat64(0, x);
  return view.getBigUint64(0).toString(16).padStart(16, "0");
}

/** A decimal text's value as sign, significant digits and the point's place. */
function normalise(text) {
  const m = /^(-?)([0-9]*)(?:\.([0-9]*))?(?:[eE]([+-]?[0-9]+))?$/.exec(text);
  assert.ok(m, `not a decimal: ${text}`);
  let digits = m[2] + (m[3] ?? "");
  let point = m[2].length + Number(m[4] ?? 0);
  const lead = digits.length - digits.replace(/^0+/, "").length;
  digits = digits.slice(lead).replace(/0+$/, "");
  point -= lead;
  return digits === "" ? `${m[1]}0` : `${m[1]}${digits}e${point}`;
}

/** A coordinate's JSON text as readCoordinate takes it: a JsonNumber, or the string. */
function rawOf(text) {
  const v = JSON.parse(text);
  return typeof v === "string" ? v : new JsonNumber(text);
}

const numbers = readFileSync(join(here, "testdata", "numbers.jsonl"), "utf8")
  .split("\n")
  .filter((l) => l.trim())
  .map((l) => JSON.parse(l));

test("the test data is there, with decimals that double-round", () => {
  assert.ok(numbers.length > 300, `${numbers.length} entries`);
  assert.ok(numbers.filter((e) => e.via_f64_f32).length >= 26);
});

test("every number reads as the Rust reader reads it, in f32 and f64", () => {
  let checked = 0;
  for (const e of numbers) {
    const raw = rawOf(e.text);
    for (const precision of ["f32", "f64"]) {
      const want = e[precision];
      const what = `${e.kind} ${e.text} as ${precision}`;
      if (want === null) {
        assert.throws(() => readCoordinate(raw, precision, "x"), CaseError, what);
        continue;
      }
      const x = readCoordinate(raw, precision, "x");
      assert.equal(bitsOf(x, precision), want, what);
      checked++;
    }
  }
  assert.ok(checked > 500, `${checked} readings`);
});

test("f64 first, then f32, is wrong exactly where the data says", () => {
  for (const e of numbers.filter((e) => e.via_f64_f32)) {
    const naive = Math.fround(JSON.parse(e.text));
    assert.equal(bitsOf(naive, "f32"), e.via_f64_f32, e.text);
    assert.notEqual(bitsOf(decimalToFloat(e.text, "f32"), "f32"), e.via_f64_f32, e.text);
  }
});

test("the shortest texts are the Rust writer's, and read back to the same bits", () => {
  let checked = 0;
  for (const e of numbers) {
    for (const precision of ["f32", "f64"]) {
      const rust = e[`shortest_${precision}`];
      if (rust === undefined) continue;
      const x = readCoordinate(rawOf(e.text), precision, "x");
      const mine = formatFloat(x, precision);
      assert.equal(bitsOf(decimalToFloat(mine, precision), precision), e[precision], `${mine} for ${e.text}`);
      assert.equal(mine, rust, `${precision} ${e.text}: ${mine} vs Rust's ${rust}`);
      if (precision === "f64") {
        // The digits of JavaScript's own shortest form (Number#toString), and
        // an f64 reader reads the text exactly.
        if (!Object.is(x, -0)) assert.equal(normalise(mine), normalise(String(x)), mine);
        assert.ok(Object.is(JSON.parse(mine), x), mine);
      }
      checked++;
    }
  }
  assert.ok(checked > 500, `${checked} texts`);
});

test("hex floats, bits, negative zero and the range ends read exactly", () => {
  assert.equal(hexToFloat("0x1.8p-3", "f32"), 0.1875);
  assert.equal(hexToFloat("0x1.000001p0", "f32"), 1); // a tie: to even
  assert.equal(hexToFloat("0x1.000003p0", "f32"), 1 + 2 ** -22);
  assert.ok(Object.is(hexToFloat("-0x0p0", "f64"), -0));
  assert.equal(hexToFloat("0x1p-149", "f32"), 2 ** -149);
  assert.equal(hexToFloat("0x1p-150", "f32"), 0);
  assert.equal(hexToFloat("0x1.fffffep127", "f32"), 3.4028234663852886e38);
  assert.equal(hexToFloat("0x1.ffffffp127", "f32"), Infinity);
  assert.equal(hexToFloat("0x1p", "f32"), null);
  assert.equal(bitsToFloat("0x3e400000", "f32"), 0.1875);
  assert.ok(Object.is(bitsToFloat("0x80000000", "f32"), -0));
  assert.equal(bitsToFloat("0x1", "f32"), null);
  assert.equal(bitsToFloat("0x1", "f64"), 5e-324);
  assert.equal(decimalToFloat("1.000000059604644775390625001", "f32"), 1 + 2 ** -23);
  assert.equal(decimalToFloat("3.4028235e38", "f32"), 3.4028234663852886e38);
  assert.equal(decimalToFloat("3.4028236e38", "f32"), Infinity);
  assert.ok(Object.is(decimalToFloat("-0", "f32"), -0));
  assert.ok(Object.is(decimalToFloat("-1e-999", "f64"), -0));
  assert.equal(decimalToFloat("1e-45", "f32"), 2 ** -149);
  assert.equal(decimalToFloat("01", "f32"), null);
  // The CLI's writer: f32 as Rust's `{}` writes it, f64 as `{:?}`.
  assert.equal(formatFloat(-0, "f32"), "-0");
  assert.equal(formatFloat(-0, "f64"), "-0.0");
  assert.equal(formatFloat(-0), "-0.0");
  assert.equal(formatFloat(Math.fround(0.1), "f32"), "0.1");
  assert.equal(formatFloat(2 ** -149, "f32"), "0." + "0".repeat(44) + "1");
  assert.equal(formatFloat(3.4028234663852886e38, "f32"), "34028235" + "0".repeat(31));
  assert.equal(formatFloat(1e300, "f64"), "1e+300");
  assert.equal(formatFloat(5, "f64"), "5.0");
  assert.throws(() => formatFloat(0.1, "f32"), RangeError);
  assert.throws(() => formatFloat(NaN, "f64"), RangeError);
  assert.throws(() => formatFloat(Infinity, "f32"), RangeError);
  assert.throws(() => formatFloat(1, "f16"), TypeError);
  assert.equal(readCoordinate(new JsonNumber("1.000000059604644775390625001"), "f32", "x"), 1 + 2 ** -23);
  assert.equal(readCoordinate("bits:0x3e400000", "f32", "x"), 0.1875);
  assert.ok(Object.is(readCoordinate(new JsonNumber("-0"), "f64", "x"), -0));
  assert.throws(() => readCoordinate(new JsonNumber("01"), "f32", "y"), /field `y`: 01 is not a finite f32 \(not a decimal number\)/);
  assert.throws(() => readCoordinate("bits:0x7f800000", "f32", "y"), /field `y`: bits:0x7f800000 is not a finite f32/);
  assert.throws(() => readCoordinate(0.5, "f32", "y"), CaseError);
});

const LINE =
  '{"query":"barycentric","ray":{"origin":[1.000000059604644775390625001,"0x1.8p-3",-0],' +
  '"dir":["bits:0x3f800000",0,1]},"triangle":[[0,0,0],[1,0,0],[0,1,0]],"tmax":1e30,' +
  '"name":"n","claim":{"hit":true,"t":0.1},"note":{"n":0.1}}';

test("a case line reads with each coordinate rounded once, and writes back exactly", () => {
  const c = readCase(LINE);
  assert.equal(c.ray.origin[0], 1 + 2 ** -23);
  assert.equal(c.ray.origin[1], 0.1875);
  assert.ok(Object.is(c.ray.origin[2], -0));
  assert.equal(c.ray.dir[0], 1);
  assert.equal(c.tmax, Math.fround(1e30));
  assert.equal(c.claim.t, Math.fround(0.1)); // claim.t is in the case's precision
  assert.equal(c.note.n, 0.1); // other numbers are f64
  const line = writeCase(c);
  // f32 as the CLI writes them: Rust's `{}`, so -0 and no exponent.
  assert.ok(line.includes('"origin":[1.0000001,0.1875,-0]'), line);
  assert.ok(line.includes('"tmax":1' + "0".repeat(30) + ","), line);
  assert.ok(line.includes('"claim":{"hit":true,"t":0.1},"note":{"n":0.1}'), line);
  assert.deepEqual(readCase(line), c);
  const f64 = readCase(LINE.replace('"query"', '"arith":"f64","query"'));
  assert.equal(f64.ray.origin[0], 1.0000000596046448);
  assert.equal(f64.claim.t, 0.1);
  assert.ok(writeCase(f64).includes('"origin":[1.0000000596046448,0.1875,-0.0]'));
});

const rp = await load();

test("bad numbers and bad values are errors naming the field, with the Rust reader's message", () => {
  const tri = (origin) => `{"query":"barycentric","ray":{"origin":${origin},"dir":[0,0,1]},"triangle":[[0,0,0],[1,0,0],[0,1,0]]}`;
  const bad = [
    [tri("[1e39,0,0]"), /ray\.origin\[0\].*rounds to infinity/],
    [tri('["bits:0x7fc00000",0,0]'), /ray\.origin\[0\].*NaN/],
    [tri('["bits:0x1",0,0]'), /ray\.origin\[0\].*8 hex digits/],
    [tri('["0x1.8q3",0,0]'), /ray\.origin\[0\].*not a hex float/],
    ['{"query":"slab","query":"slab"}', /given twice/],
    ['{"query":', /not valid JSON/],
    ["[1]", /JSON object/],
    ['{"query":"slabb"}', /unknown query "slabb"/],
    ['{"query":"slab","arith":"f16"}', /field `arith`/],
  ];
  for (const [line, why] of bad) {
    // The very message `rayproof check` gives the line.
    const row = JSON.parse(rp.checkJson(line));
    assert.throws(() => readCase(line), (e) => e instanceof CaseError && why.test(e.message) && e.message === row.error, line);
  }
  const c = readCase(tri("[0,0,0]"));
  assert.throws(() => writeCase({ ...c, ray: { ...c.ray, origin: [0.1, 0, 0] } }), /ray\.origin\[0\] = 0\.1 is not an f32 value/);
  assert.ok(writeCase({ ...c, ray: { ...c.ray, origin: [NaN, 0, 0] } }).includes('"origin":["bits:0x7fc00000",0,0]'));
  assert.throws(() => writeCase({ ...c, note: NaN }), /note is NaN: JSON has no form for it/);
  assert.throws(() => writeCase({ ...c, arith: "f16" }), (e) => e instanceof CaseError && /arith/.test(e.message));
  assert.throws(() => writeCase({ ...c, f: () => 1 }), TypeError);
  // A BigInt and a JsonNumber are written as their text, for the reader to round once.
  const big = writeCase({ ...c, ray: { ...c.ray, origin: [16777217n, new JsonNumber("0.1"), 0] }, note: new JsonNumber("1.50") });
  assert.ok(big.includes('"origin":[16777217,0.1,0]') && big.includes('"note":1.50'), big);
  assert.equal(readCase(big).ray.origin[0], 16777216);
  assert.throws(() => writeCase({ ...c, ray: { ...c.ray, origin: [16777217, 0, 0] } }), RangeError);
  assert.throws(() => writeCase({ ...c, note: new JsonNumber("01") }), CaseError);
});

test("every test's coordinates are read in the case's precision, and written back exactly", () => {
  const f = Math.fround(0.1);
  const ray = '"ray":{"origin":[0,0,-3],"dir":[0,0,1]}';
  const sphere = readCase(`{"query":"sphere",${ray},"sphere":{"center":[0,0,0.1],"radius":0.1}}`);
  assert.equal(sphere.sphere.radius, f);
  assert.equal(sphere.sphere.center[2], f);
  assert.equal(readCase(`{"query":"plane",${ray},"plane":{"normal":[0,0,1],"offset":0.1}}`).plane.offset, f);
  const meshLine = `{"query":"closest_hit","mesh":{"vertices":[[0.1,0,0],[1,0,0],[0,1,0]],"triangles":[[0,1,2]]},${ray},"claim":{"hit":true,"t":0.1,"prim":0}}`;
  const mesh = readCase(meshLine);
  assert.equal(mesh.mesh.vertices[0][0], f);
  assert.deepEqual(mesh.mesh.triangles, [[0, 1, 2]]);
  assert.equal(mesh.claim.t, f);
  assert.equal(writeCase(mesh), meshLine);
  // A mesh named by path is left for the oracle to read: no file is opened.
  assert.equal(readCase(`{"query":"closest_hit","mesh":"no/such.obj",${ray}}`).mesh, "no/such.obj");
  const slab = readCase(`{"query":"slab",${ray},"box":{"min":[0,0,0],"max":[1,1,1]},"claim":{"hit":true,"t":2.9,"t_exit":0.1}}`);
  assert.equal(slab.claim.t_exit, f);
  assert.equal(readCase('{"query":"ray_polygon","ray":{"origin":[0,0,-1],"dir":[0,0,1]},"polygon":[[0,0,0],[1,0,0],[0,1,0]],"rule":"crossing"}').rule, "crossing");
});

test("any line is an object or a CaseError, never a trap, and the module goes on answering", () => {
  const lines = ["", " ", "{", "null", '"x"', "1e999", '{"query":5}', '{"query":"slab","ray":{"origin":[true,{},[]]}}',
    '{"query":"slab","ray":"0x1p99999999999"}', '{"query":"slab","ray":{"origin":["bits:0x"]}}', "{\"query\":\"\ud800\"}",
    '{"query":"slab","tmax":' + "9".repeat(5000) + "}", "[".repeat(100000), '\uFEFF{"query":"slab"}'];
  for (const line of lines) {
    try {
      const c = readCase(line);
      assert.equal(typeof c, "object", line.slice(0, 40));
    } catch (e) {
      assert.ok(e instanceof CaseError, `${line.slice(0, 40)}: ${e}`);
    }
  }
  assert.throws(() => readCase(42), TypeError);
  assert.equal(readCase(LINE).ray.origin[0], 1 + 2 ** -23);
});

test("the module is found as the README says, and a missing one is a clear error", () => {
  assert.match(wasmPath(), /rayproof_wasm\.wasm$/);
  const script = 'import("./bindings/js/cases.mjs").then((m) => m.readCase("{}"))';
  const r = spawnSync(process.execPath, ["-e", script], {
    cwd: root,
    env: { ...process.env, RAYPROOF_WASM: "/no/such/rayproof_wasm.wasm" },
    encoding: "utf8",
  });
  assert.notEqual(r.status, 0);
  assert.match(r.stderr, /RAYPROOF_WASM=\/no\/such\/rayproof_wasm\.wasm does not exist: cargo build --release --target wasm32-unknown-unknown -p rayproof-wasm/);
});

const run = runRayproof;

for (const arith of ["f32", "f64"]) {
  test(`rayproof cases' ${arith} lines come back from readCase and writeCase byte for byte`, { skip: noBinary }, () => {
    const lines = run(["cases", "--count", "4", "--seed", "3", "--arith", arith]).trim().split("\n");
    assert.ok(lines.length > 100);
    assert.ok(lines.some((l) => l.includes('"query":"sphere"')) && lines.some((l) => l.includes('"query":"closest_hit"')));
    // The JS writer is the CLI's, and the objects hold the values the CLI read.
    assert.deepEqual(lines.map((l) => writeCase(readCase(l))), lines);
  });
}

test("the JS Möller–Trumbore example's claims are judged without an error row", { skip: noBinary }, () => {
  const cases = run(["cases", "--tests", "barycentric", "--count", "10"]);
  const claims = execFileSync(process.execPath, [join(here, "examples", "mt_claims.mjs")], { input: cases, encoding: "utf8" });
  const rows = run(["judge", "-", "--no-fail"], claims).trim().split("\n").map((l) => JSON.parse(l));
  assert.equal(rows.length, cases.trim().split("\n").length);
  assert.ok(rows.every((r) => r.verdict && !r.error));
  const correct = rows.filter((r) => r.verdict === "correct").length;
  assert.ok(correct > 0.9 * rows.length, `${correct} of ${rows.length} correct`);
  assert.ok(rows.some((r) => r.t_ulps !== undefined));
});

test("the README shows the example renderer as it is", () => {
  const readme = readFileSync(join(here, "README.md"), "utf8");
  const example = readFileSync(join(here, "examples", "mt_claims.mjs"), "utf8");
  assert.ok(readme.includes("```js\n" + example + "```"), "README.md does not show examples/mt_claims.mjs as it is");
});

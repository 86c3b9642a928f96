// rayproof case lines in JavaScript: a thin layer over the WebAssembly module
// (bindings/wasm), which reads and writes them with rayproof's own Rust reader
// and writer. Nothing here does arithmetic on numbers' texts.
//
// The case format (docs/format.md) means every coordinate as an f32 (or, with
// "arith": "f64", as an f64), a decimal rounded ONCE, straight from its text:
// 1.000000059604644775390625001 is 1 + 2^-23 in f32, and
// Math.fround(JSON.parse(...)) gives 1. So the line goes to the module, whose
// reader rounds each coordinate and writes it back as the shortest decimal of
// its value as an f64, which JSON.parse then reads exactly.
//
//   readCase(line)        -> the case as an object, keys as in the line:
//                            coordinates (those of the test's input: ray, tmin,
//                            tmax, box, point, polygon, triangle, sphere,
//                            plane, a mesh's vertices) and claim.t, claim.t_exit
//                            as Numbers holding the exact f32 or f64 value; hex
//                            floats ("0x1.8p-3") and bit patterns
//                            ("bits:0x3e400000") read exactly; -0 keeps its
//                            sign. Other numbers as JSON.parse reads them.
//                            Throws CaseError with the Rust reader's message
//                            (naming the field) for a line that is not a JSON
//                            object naming a known query, a key given twice, a
//                            bad arith, NaN, infinities, values that round to
//                            infinity, malformed numbers.
//   writeCase(object)     -> one JSON line, as the rayproof CLI writes it: each
//                            coordinate as the shortest decimal that reads back
//                            as the same float of the case's precision (an f32
//                            case's coordinates must be f32 values, e.g. from
//                            Math.fround: a RangeError names any other; NaN and
//                            infinities as "bits:" strings, so that the
//                            oracle's reader names the field); other numbers as
//                            String(x) writes them, a BigInt or a JsonNumber as
//                            its text.
//   formatFloat(x, "f32" | "f64")           the shortest decimal, as the CLI
//                                           writes it ("-0" for an f32 -0,
//                                           "-0.0" for an f64 one)
//   decimalToFloat(text, precision)         rounded once (ties to even);
//                                           +-Infinity on overflow, +-0 on
//                                           underflow, null if not a JSON number
//   hexToFloat(text, precision), bitsToFloat(text, precision)
//   readCoordinate(raw, precision, field)   a JsonNumber or a hex/bits string,
//                                           as the case reader reads it
//
// The module: in node, found on first use at $RAYPROOF_WASM (which must exist
// when set), else rayproof_wasm.wasm next to this file or next to
// ../wasm/rayproof.mjs, else in $CARGO_TARGET_DIR or ../../target
// (wasm32-unknown-unknown/release/), loaded synchronously; build it with
//   cargo build --release --target wasm32-unknown-unknown -p rayproof-wasm
// Elsewhere (browsers) call `await init(fetch("rayproof_wasm.wasm"))` (or
// init(bytes)) first; bindings/wasm/rayproof.mjs's load(source) does it too.

/** A case that cannot be read, with the Rust reader's message. */
export class CaseError extends Error {
  constructor(message) {
    super(message);
    this.name = "CaseError";
  }
}

/** A JSON number given as its text (readCoordinate reads it; writeCase writes it as it is). */
export class JsonNumber {
  constructor(text) {
    this.text = text;
  }
}

const PRECISIONS = { f32: 0, f64: 1 };

function code(precision) {
  const c = PRECISIONS[precision];
  if (c === undefined) throw new TypeError(`precision is "f32" or "f64", not ${JSON.stringify(precision)}`);
  return c;
}

const encoder = new TextEncoder();
const decoder = new TextDecoder("utf-8", { fatal: true });

/** A value the module answers as text for JSON.parse: a Number, or null. */
const numberOf = (v) => (typeof v === "string" ? Number(v) : v);

/** The case reader and writer of one loaded module (its exports). */
export class Cases {
  constructor(exports) {
    this.x = exports;
  }

  /** The answer of the call `f(...)` (after `f` stored it), as text. */
  answer(n) {
    return decoder.decode(new Uint8Array(this.x.memory.buffer, this.x.rayproof_result(), n));
  }

  /** Calls `f(ptr, len)` on `text` in module memory; the answer as text. */
  call(text, f) {
    const bytes = encoder.encode(text);
    const ptr = this.x.rayproof_alloc(bytes.length);
    new Uint8Array(this.x.memory.buffer, ptr, bytes.length).set(bytes);
    try {
      return this.answer(f(ptr, bytes.length));
    } finally {
      this.x.rayproof_free(ptr, bytes.length);
    }
  }

  /** A JSON answer, its error thrown as CaseError or RangeError. */
  ask(answer) {
    const a = JSON.parse(answer);
    if ("error" in a) throw a.kind === "range" ? new RangeError(a.error) : new CaseError(a.error);
    return a;
  }

  /** Reads one case (or claim) line (see the head of this file). */
  readCase(line) {
    if (typeof line !== "string") throw new TypeError(`a case line is a string, not a ${typeof line}`);
    return this.ask(this.call(line, (p, n) => this.x.rayproof_read_case(p, n))).case;
  }

  /** Writes a case (or claim) object as one JSON line (see the head of this file). */
  writeCase(obj) {
    const special = [];
    const text = `{"case":${hostJson(obj, [], special)},"special":${JSON.stringify(special)}}`;
    return this.ask(this.call(text, (p, n) => this.x.rayproof_write_case(p, n))).line;
  }

  /** The shortest decimal of `x` in `precision`, as the CLI writes it. */
  formatFloat(x, precision = "f64") {
    if (typeof x !== "number") throw new RangeError(`${String(x)} is not a finite number`);
    return this.ask(this.answer(this.x.rayproof_format(x, code(precision)))).text;
  }

  number(form, text, precision, field = "") {
    const c = code(precision);
    const args = JSON.stringify([form, String(text), field]);
    return numberOf(this.ask(this.call(args, (p, n) => this.x.rayproof_number(p, n, c))).value);
  }

  /** The float of `precision` nearest the decimal `text` (see the head of this file). */
  decimalToFloat(text, precision) {
    return this.number("decimal", text, precision);
  }

  /** A hex float "[-]0x<hex>[.<hex>][p[+-]<dec>]" rounded once; null when malformed. */
  hexToFloat(text, precision) {
    return this.number("hex", text, precision);
  }

  /** The float with the bit pattern "0x<hex>" (after "bits:"); null when malformed. */
  bitsToFloat(text, precision) {
    return this.number("bits", text, precision);
  }

  /** A coordinate from its JSON form, as the reader reads it at `field`: finite, or a CaseError. */
  readCoordinate(raw, precision, field = "x") {
    if (raw instanceof JsonNumber) return this.number("number", raw.text, precision, field);
    if (typeof raw === "string") return this.number("string", raw, precision, field);
    throw new CaseError(`field \`${field}\`: expected a number or a hex-float string, found ${String(raw)}`);
  }
}

function fieldName(path) {
  return path.reduce((s, p) => (typeof p === "number" ? `${s}[${p}]` : s ? `${s}.${p}` : p), "") || "the case";
}

/**
 * `v` as the JSON the module's writer takes: numbers as String(x) writes them
 * (exact: the shortest decimal that reads back as the Number; -0 as "-0.0"),
 * values JSON has no number for as null, listed in `special` with their path.
 */
function hostJson(v, path, special) {
  if (typeof v === "number") {
    if (Number.isFinite(v)) return Object.is(v, -0) ? "-0.0" : String(v);
    special.push([[...path], String(v)]);
    return "null";
  }
  if (typeof v === "bigint" || v instanceof JsonNumber) {
    special.push([[...path], "verbatim"]);
    return typeof v === "bigint" ? v.toString() : v.text;
  }
  if (typeof v === "string" || typeof v === "boolean" || v === null) return JSON.stringify(v);
  const item = (x, key) => {
    path.push(key);
    const text = hostJson(x, path, special);
    path.pop();
    return text;
  };
  if (Array.isArray(v)) return `[${v.map(item).join(",")}]`;
  if (typeof v === "object") {
    const parts = Object.entries(v)
      .filter(([, x]) => x !== undefined)
      .map(([k, x]) => `${JSON.stringify(k)}:${item(x, k)}`);
    return `{${parts.join(",")}}`;
  }
  throw new TypeError(`${fieldName(path)} is a ${typeof v}, which a case has no form for`);
}

// ---------------------------------------------------------------------------
// Finding and loading the module.

function node(name) {
  const get = globalThis.process?.getBuiltinModule;
  if (!get) {
    throw new Error("rayproof: no WebAssembly module loaded; outside node, call `await init(source)` first");
  }
  return get(`node:${name}`);
}

const BUILD = "cargo build --release --target wasm32-unknown-unknown -p rayproof-wasm";

/** Where node finds rayproof_wasm.wasm (see the head of this file). */
export function wasmPath() {
  const { existsSync } = node("fs");
  const { fileURLToPath } = node("url");
  const env = process.env;
  if (env.RAYPROOF_WASM) {
    if (!existsSync(env.RAYPROOF_WASM)) throw new Error(`RAYPROOF_WASM=${env.RAYPROOF_WASM} does not exist: ${BUILD}`);
    return env.RAYPROOF_WASM;
  }
  const built = "wasm32-unknown-unknown/release/rayproof_wasm.wasm";
  const candidates = [
    fileURLToPath(new URL("./rayproof_wasm.wasm", import.meta.url)),
    fileURLToPath(new URL("../wasm/rayproof_wasm.wasm", import.meta.url)),
    env.CARGO_TARGET_DIR && node("path").join(env.CARGO_TARGET_DIR, built),
    fileURLToPath(new URL(`../../target/${built}`, import.meta.url)),
  ].filter(Boolean);
  const found = candidates.find((p) => existsSync(p));
  if (!found) throw new Error(`rayproof_wasm.wasm not found (tried ${candidates.join(", ")}): ${BUILD}`);
  return found;
}

/** The exports of the module compiled from `source` (bytes, a Response, or a promise of either). */
export async function instantiate(source) {
  source = await source;
  const { instance } =
    typeof Response !== "undefined" && source instanceof Response
      ? await WebAssembly.instantiateStreaming(source, {})
      : await WebAssembly.instantiate(source, {});
  return instance.exports;
}

let shared = null;

/** The Cases the functions of this module use: in node, loaded on first use (synchronously). */
export function defaultCases() {
  if (!shared) {
    const bytes = node("fs").readFileSync(wasmPath());
    shared = new Cases(new WebAssembly.Instance(new WebAssembly.Module(bytes), {}).exports);
  }
  return shared;
}

/** Loads the module from `source` for the functions of this module (browsers); returns its Cases. */
export async function init(source) {
  shared = new Cases(await instantiate(source));
  return shared;
}

/** Makes `exports` (a loaded module's) the one this module's functions use, unless they have one. */
export function adopt(exports) {
  shared ??= new Cases(exports);
}

export const readCase = (line) => defaultCases().readCase(line);
export const writeCase = (obj) => defaultCases().writeCase(obj);
export const formatFloat = (x, precision = "f64") => defaultCases().formatFloat(x, precision);
export const decimalToFloat = (text, precision) => defaultCases().decimalToFloat(text, precision);
export const hexToFloat = (text, precision) => defaultCases().hexToFloat(text, precision);
export const bitsToFloat = (text, precision) => defaultCases().bitsToFloat(text, precision);
export const readCoordinate = (raw, precision, field) => defaultCases().readCoordinate(raw, precision, field);

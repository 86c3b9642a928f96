// rayproof in JavaScript: the exact oracle as WebAssembly (an ES module, no
// dependencies, for node and browsers).
//
//   import { load } from "./rayproof.mjs";
//   const rp = await load();        // node: the module ../js/cases.mjs finds
//                                   // ($RAYPROOF_WASM, next to this file, or the
//                                   // cargo target dir), the one its functions use;
//                                   // browsers: load(fetch("rayproof_wasm.wasm"))
//                                   // or load(bytes)
//   rp.exact(case)                  -> the row `rayproof check` prints, as an object
//   rp.judge(claim, { tUlps: 0 })   -> the row `rayproof judge` prints, as an object
//   rp.cases({ tests, classes, count, seed, arith, shard })
//                                   -> the cases `rayproof cases` writes, as objects
//   rp.checkJson(line), rp.judgeJson(line, tUlps), rp.caseLines(plan)
//                                   -> the same as JSON text, byte for byte the CLI's
//   rp.readCase(line), rp.writeCase(case), ...
//                                   -> ../js/cases.mjs's functions, on this module
//
// A case (or claim) is an object or a JSON line string. An object is sent as
// writeCase (../js/cases.mjs) writes it: each coordinate as the exact value
// it holds, which in an f32 case must be an f32 value (Math.fround it) - a
// RangeError names the field otherwise. A line string is sent as it is, so
// its decimals are rounded once, to the case's precision, as the case format
// says. Floats that come back are exact: an f32 `t` is the Number holding
// that f32 value, not the f64 nearest its decimal (see rayproof_check in
// src/lib.rs). Cases come back read by readCase, coordinates exact.
//
// Built by: cargo build --release --target wasm32-unknown-unknown -p rayproof-wasm
// GMP does not build for wasm32: the module decides by the robust exact forms
// (the same answers as the CLI), with no rug cross-check.

import { CaseError, Cases, adopt, defaultCases, instantiate } from "../js/cases.mjs";

export { CaseError };

/** An error row of the oracle (a line it could not read), as an exception. */
export class OracleError extends Error {
  constructor(message, row) {
    super(message);
    this.name = "OracleError";
    this.row = row;
  }
}

/**
 * Loads the module. `source`: the .wasm bytes (ArrayBuffer, typed array), a
 * Response or a promise of one (browsers, with fetch); it becomes the module
 * ../js/cases.mjs's functions use if they have none yet. Omitted, node loads
 * the one those functions use (see the head of ../js/cases.mjs).
 */
export async function load(source) {
  if (source === undefined) return new Oracle(defaultCases().x);
  const exports = await instantiate(source);
  adopt(exports);
  return new Oracle(exports);
}

/** The oracle of one loaded module (and its case reader and writer). */
export class Oracle extends Cases {
  /** The `check` row of a case line, as the CLI prints it. */
  checkJson(line) {
    return this.call(line, (p, n) => this.x.rayproof_check(p, n, 0));
  }

  /** The `judge --t-ulps tUlps` row of a claim line, as the CLI prints it. */
  judgeJson(line, tUlps = 0) {
    return this.call(line, (p, n) => this.x.rayproof_judge(p, n, ulps(tUlps), 0));
  }

  /** The case lines of a plan (see cases), as the CLI writes them. */
  caseLines(plan = {}) {
    const text = this.call(JSON.stringify(plan), (p, n) => this.x.rayproof_cases(p, n));
    if (text.startsWith("{") && !text.endsWith("\n")) {
      const row = JSON.parse(text);
      throw new OracleError(row.error, row);
    }
    return text.split("\n").filter((l) => l !== "");
  }

  /** Decides a case exactly: the `check` row, floats exact. Throws OracleError on an error row. */
  exact(kase) {
    const row = JSON.parse(this.call(this.lineOf(kase), (p, n) => this.x.rayproof_check(p, n, 1)));
    if ("error" in row) throw new OracleError(row.error, row);
    return row;
  }

  /** Judges a claim (a case plus `claim`): the `judge` row. Throws OracleError on an error row. */
  judge(claim, { tUlps = 0 } = {}) {
    const row = JSON.parse(
      this.call(this.lineOf(claim), (p, n) => this.x.rayproof_judge(p, n, ulps(tUlps), 1)),
    );
    if ("error" in row) throw new OracleError(row.error, row);
    return row;
  }

  /**
   * The cases `rayproof cases` writes: { tests, classes (names, or a
   * comma-separated string; all by default), count (100), seed (1), arith
   * ("f32" | "f64"), shard ([k, n]) }, read by readCase (coordinates exact).
   */
  cases(plan = {}) {
    return this.caseLines(plan).map((l) => this.readCase(l));
  }

  /** A case as the line sent: a string as it is, an object by writeCase. */
  lineOf(kase) {
    return typeof kase === "string" ? kase : this.writeCase(kase);
  }
}

function ulps(t) {
  if (!Number.isInteger(t) || t < 0 || t > 0xffffffff) {
    throw new RangeError(`tUlps is a whole number from 0 to 2^32-1, not ${t}`);
  }
  return t;
}

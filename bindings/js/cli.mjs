// The rayproof command line for the JavaScript tests (bindings/js/test.mjs,
// bindings/wasm/test.mjs): $RAYPROOF_BIN when set (CI sets it, so it must
// exist), else a binary cargo built in target/release or target/debug.
import { execFileSync } from "node:child_process";
import { existsSync } from "node:fs";
import { join } from "node:path";
import { fileURLToPath } from "node:url";

const root = fileURLToPath(new URL("../..", import.meta.url));

/** The binary's path, or null. */
export function rayproofBinary() {
  if (process.env.RAYPROOF_BIN) return process.env.RAYPROOF_BIN;
  for (const profile of ["release", "debug"]) {
    const p = join(root, "target", profile, "rayproof");
    if (existsSync(p)) return p;
  }
  return null;
}

/** A node:test `skip` value: false when the binary is at hand, else why not. */
export const noBinary = rayproofBinary() ? false : "no rayproof binary (set RAYPROOF_BIN or cargo build)";

/** Runs the binary with `args` and `input` on standard input; its standard output. */
export function runRayproof(args, input) {
  return execFileSync(rayproofBinary(), args, {
    input,
    encoding: "utf8",
    maxBuffer: 1 << 28,
    stdio: ["pipe", "pipe", "pipe"],
  });
}

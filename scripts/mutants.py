#!/usr/bin/env python3
"""The harness tested by its own bugs: a curated list of one-token mutants of
the exact and robust machinery, each put alone into a copy of the crate and
run against the harness, the fast layers first:

  1. `rayproof campaign --cases N` (debug build; every test and class);
  2. `rayproof check corpus` (every exact form, every `expect`);
  3. `cargo test --lib`;
  4. `cargo test --test it` (the integration tests and proptests).

A mutant is *killed* by the first layer that fails, *survives* when none
does, and is *unviable* when it does not build. The score is killed over
viable. Not in CI's time budget (each mutant rebuilds the crate): run it when
the exact code changes, and keep docs/robustness.md's section in step.

    python3 scripts/mutants.py                  # every mutant, every layer
    python3 scripts/mutants.py --only plane-open-at-tmax,next-up-to-t
    python3 scripts/mutants.py --layers campaign,check --tree /tmp/m

The mutated copy is a git worktree of HEAD (`--tree`, made when missing, its
own target folder; `--seed-target` copies this checkout's target/debug into
it first to save the first build). Results go to standard output as a table
and, one JSON object a line, to `--out` (default mutants.jsonl in the tree).
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import time

# (id, file, old text, new text, occurrence of old (1-based), what it breaks)
MUTANTS = [
    ("plane-open-at-tmax", "src/query/plane/mod.rs",
     "|| t.cmp_float(tmax) != Ordering::Greater)", "|| t.cmp_float(tmax) == Ordering::Less)", 1,
     "the plane's exact interval test open at tmax (the robust form and the exact verdict share it)"),
    ("next-up-to-t", "src/scene/mod.rs",
     "end.set(end.get().min(t.next_up()));", "end.set(end.get().min(t));", 1,
     "the closest-hit search cut at the rounded t, not above it"),
    ("e-bound-halved", "src/query/triangle/mod.rs",
     "pub const E_BOUND: f64 = 6.0 * gamma64(7) * SLACK;",
     "pub const E_BOUND: f64 = 3.0 * gamma64(7) * SLACK;", 1,
     "the triangle filter's edge-function bound halved"),
    ("v-bound-halved", "src/query/triangle/mod.rs",
     "pub const V_BOUND: f64 = 6.0 * gamma64(8) * SLACK;",
     "pub const V_BOUND: f64 = 3.0 * gamma64(8) * SLACK;", 1,
     "the triangle filter's volume bound halved"),
    ("sum-guard-or-to-and", "src/query/triangle/mod.rs",
     "if (sb * ra > 0.5) | (ra < f64::MIN_POSITIVE) {",
     "if (sb * ra > 0.5) & (ra < f64::MIN_POSITIVE) {", 1,
     "the triangle filter's 1/sum guard: | turned into &"),
    ("edge-certainty-drops-e2", "src/query/triangle/mod.rs",
     "let all_certain = (e0 > eb) & (e1 > eb) & (e2 > eb);",
     "let all_certain = (e0 > eb) & (e1 > eb);", 1,
     "the filter certifies an interior hit without the third edge"),
    ("certain-round-no-slack", "src/arith/round.rs",
     "let r = error + estimate.abs() * (2.0 * super::filter::U64);",
     "let r = error;", 1,
     "certain_round forgets the estimate's own rounding"),
    ("bound-product-plain-order", "src/arith/filter.rs",
     "let plain = xs.iter().fold(true, |ok, &x| ok & plain_factor(x));",
     "let plain = true;", 1,
     "bound_product multiplies in plain order always (the underflow guard gone)"),
    ("slab-near-far-equal", "src/query/slab/robust.rs",
     "if cmp(q, &near, &far) == Ordering::Greater {",
     "if cmp(q, &near, &far) != Ordering::Less {", 1,
     "the robust slab open: a ray that only touches the box (near = far) misses"),
    ("sphere-open-at-tmax", "src/query/sphere/robust.rs",
     "above && hi.is_none_or(|h| h != Ordering::Greater)",
     "above && hi.is_none_or(|h| h == Ordering::Less)", 1,
     "the sphere's roots open at tmax"),
    ("crossing-vertex-below", "src/query/crossing/robust.rs",
     "let above = |s: i8| if right_up { s > 0 } else { s >= 0 };",
     "let above = |s: i8| if right_up { s > 0 } else { s > 0 };", 1,
     "the vertex-above rule dropped (a vertex on the ray counts below)"),
    ("obj-fan-split", "src/scene/mesh.rs",
     "triangles.push([face[0], face[k], face[k + 1]]);",
     "triangles.push([face[0], face[k], face[(k + 1).min(2)]]);", 1,
     "an OBJ face of more than three vertices split wrong"),
]

LAYERS = ["campaign", "check", "lib", "it"]


def run(cmd, cwd, log, timeout=3600):
    with open(log, "ab") as f:
        f.write(("\n$ " + " ".join(cmd) + "\n").encode())
        f.flush()
        try:
            return subprocess.run(cmd, cwd=cwd, stdout=f, stderr=subprocess.STDOUT,
                                  timeout=timeout).returncode
        except subprocess.TimeoutExpired:
            f.write(b"timed out\n")
            return -1


def layer_cmd(layer, cases, out):
    exe = os.path.join("target", "debug", "rayproof")
    return {
        "campaign": [exe, "campaign", "--cases", str(cases), "--out", out],
        "check": [exe, "check", "corpus"],
        "lib": ["cargo", "test", "--lib"],
        "it": ["cargo", "test", "--test", "it"],
    }[layer]


def apply(tree, path, old, new, occurrence):
    full = os.path.join(tree, path)
    text = open(full, encoding="utf-8").read()
    at = -1
    for _ in range(occurrence):
        at = text.find(old, at + 1)
        if at < 0:
            return f"{path}: occurrence {occurrence} of {old!r} not found"
    open(full, "w", encoding="utf-8").write(text[:at] + new + text[at + len(old):])
    return None


def main():
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog="\n\n".join(__doc__.split("\n\n")[1:]))
    p.add_argument("--tree", default="/tmp/rayproof-mutants",
                   help="the worktree to mutate (made from HEAD when missing)")
    p.add_argument("--only", help="mutant ids, comma-separated (default: all)")
    p.add_argument("--layers", default=",".join(LAYERS),
                   help="layers to run, comma-separated, in this order: " + ",".join(LAYERS))
    p.add_argument("--cases", type=int, default=1000, help="campaign cases per class")
    p.add_argument("--seed-target", action="store_true",
                   help="copy this checkout's target/debug into a new tree first")
    p.add_argument("--out", help="JSONL results (default TREE/mutants.jsonl)")
    p.add_argument("--list", action="store_true", help="list the mutants and stop")
    a = p.parse_args()
    if a.list:
        for m in MUTANTS:
            print(f"{m[0]:28} {m[1]:30} {m[5]}")
        return 0
    layers = [x for x in a.layers.split(",") if x]
    bad = [x for x in layers if x not in LAYERS]
    if bad:
        p.error(f"unknown layers {bad}; known: {LAYERS}")
    chosen = MUTANTS
    if a.only:
        ids = a.only.split(",")
        unknown = [i for i in ids if i not in {m[0] for m in MUTANTS}]
        if unknown:
            p.error(f"unknown mutants {unknown}; see --list")
        chosen = [m for m in MUTANTS if m[0] in ids]
    tree = os.path.abspath(a.tree)
    if not os.path.isdir(tree):
        subprocess.run(["git", "worktree", "add", "--detach", tree, "HEAD"], cwd=here, check=True)
        if a.seed_target and os.path.isdir(os.path.join(here, "target", "debug")):
            os.makedirs(os.path.join(tree, "target"), exist_ok=True)
            subprocess.run(["cp", "-a", os.path.join(here, "target", "debug"),
                            os.path.join(tree, "target", "debug")], check=True)
    out = a.out or os.path.join(tree, "mutants.jsonl")
    log = os.path.join(tree, "mutants.log")
    results = []
    for (mid, path, old, new, occ, what) in chosen:
        subprocess.run(["git", "checkout", "--", "."], cwd=tree, check=True)
        started = time.time()
        err = apply(tree, path, old, new, occ)
        if err:
            print(f"error: {err}", file=sys.stderr)
            return 2
        result = {"mutant": mid, "file": path, "what": what}
        if run(["cargo", "build", "--bin", "rayproof"], tree, log) != 0:
            result["status"] = "unviable"
        else:
            result["status"] = "survived"
            for layer in layers:
                camp = os.path.join(tree, "mutant-campaign")
                shutil.rmtree(camp, ignore_errors=True)
                if run(layer_cmd(layer, a.cases, camp), tree, log) != 0:
                    result["status"] = "killed"
                    result["by"] = layer
                    break
        result["seconds"] = round(time.time() - started, 1)
        results.append(result)
        print(f"{mid:28} {result['status']:9} {result.get('by', ''):9} {result['seconds']:7.1f} s",
              flush=True)
        with open(out, "a") as f:
            f.write(json.dumps(result) + "\n")
    subprocess.run(["git", "checkout", "--", "."], cwd=tree, check=True)
    viable = [r for r in results if r["status"] != "unviable"]
    killed = [r for r in viable if r["status"] == "killed"]
    print(f"score: {len(killed)}/{len(viable)} killed (layers {','.join(layers)})")
    for r in viable:
        if r["status"] == "survived":
            print(f"survived: {r['mutant']}: {r['what']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

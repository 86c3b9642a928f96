#!/usr/bin/env python3
"""Throughput of the tools beside the floor of their input, in one run.

Times, on the same lines and in one run (best of --runs each):

* the JSON-lines floor: `scripts/json-floor` (serde_json, default
  features: every line parsed into a generic Value and written back, one
  thread);
* `rayproof check` under each `--cross-check` (all, the default; robust;
  off), every core;
* `rayproof judge` on claims that a good renderer would make (each case's
  exact verdict, t rounded to f32: the rows are `correct`), primitive
  tests and closest_hit on the bunny (`cases --mesh scenes/bunny.obj`);
* a 3,000-claim closest_hit file on the bunny, start-up included;
* `rayproof campaign` per test: its own queries/s (report.json).

Prints a Markdown table: lines, seconds, lines/s and the time as a multiple
of the floor's on the same file (below 1.0: faster than the floor). CI runs
it on a small size (`--count 200 --runs 1`); `docs/bench.md` gives a full
run's figures.

    cargo build --release
    cargo build --release --manifest-path scripts/json-floor/Cargo.toml
    scripts/throughput.py                       # about a minute on 2 cores
    scripts/throughput.py --count 200 --runs 1  # CI's size
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PRIMITIVE = "slab,crossing,winding,barycentric,plucker,ray_polygon,sphere,plane"


def run(cmd, cwd, stdout=subprocess.DEVNULL, ok=(0,)):
    """Runs `cmd`; a failure (an exit code not in `ok`) stops the script."""
    p = subprocess.run(cmd, cwd=cwd, stdout=stdout, stderr=subprocess.PIPE)
    if p.returncode not in ok:
        sys.exit(f"throughput: {' '.join(cmd)} exited {p.returncode}: {p.stderr.decode()[-2000:]}")
    return p


def best(cmd, cwd, runs, ok=(0,)):
    """The least wall time of `runs` runs of `cmd`, output discarded."""
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        run(cmd, cwd, ok=ok)
        times.append(time.perf_counter() - t)
    return min(times)


def count_lines(path):
    with open(path, "rb") as f:
        return sum(1 for line in f if line.strip())


def claims(case_path, rows_path, out_path):
    """Each case line with the claim of its exact verdict (t rounded to
    f32, the first of `prims` for a closest hit)."""
    n = 0
    with open(case_path) as cases, open(rows_path) as rows, open(out_path, "w") as out:
        for line, row in zip(cases, rows):
            case, row = json.loads(line), json.loads(row)
            if "error" in row:
                sys.exit(f"throughput: check refused a generated case: {row['error']}")
            e = row["exact"]
            claim = {"hit": e["hit"]}
            # A t beyond the f32 range rounds to "inf", which no claim can
            # state (docs/format.md): such a claim gives `hit` alone.
            if e["hit"] and isinstance(e.get("t_f32"), (int, float)):
                claim["t"] = e["t_f32"]
            if e["hit"] and e.get("prims"):
                claim["prim"] = e["prims"][0]
            case["claim"] = claim
            out.write(json.dumps(case, separators=(",", ":")) + "\n")
            n += 1
    return n


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "target/release/rayproof"))
    ap.add_argument(
        "--floor", default=os.path.join(ROOT, "scripts/json-floor/target/release/json-floor")
    )
    ap.add_argument("--count", type=int, default=2000, help="cases per test and class")
    ap.add_argument("--mesh-count", type=int, default=5000, help="bunny cases per class")
    ap.add_argument("--campaign-cases", type=int, default=5000, help="campaign cases per class")
    ap.add_argument("--runs", type=int, default=3, help="runs of each command (the best is kept)")
    a = ap.parse_args()
    for exe in (a.bin, a.floor):
        if not os.access(exe, os.X_OK):
            sys.exit(f"throughput: {exe} is not built (see --help)")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        # The bunny cases name their mesh as scenes/bunny.obj.
        os.symlink(os.path.join(ROOT, "scenes"), os.path.join(tmp, "scenes"))
        files = {}
        prim = os.path.join(tmp, "primitive.jsonl")
        run([a.bin, "cases", "--tests", PRIMITIVE, "--count", str(a.count), "--out", prim], tmp)
        files["primitive"] = prim
        bunny = os.path.join(tmp, "bunny.jsonl")
        mesh_count = str(a.mesh_count)
        run([a.bin, "cases", "--mesh", "scenes/bunny.obj", "--count", mesh_count, "--out", bunny], tmp)
        files["bunny"] = bunny
        for name in ["primitive", "bunny"]:
            path = files[name]
            lines = count_lines(path)
            floor = best([a.floor, path], tmp, a.runs)
            rows.append(("json-floor (serde_json)", name, lines, floor, floor))
            for x in ["all", "robust", "off"]:
                t = best([a.bin, "check", "--cross-check", x, path], tmp, a.runs, ok=(0, 1))
                rows.append((f"check --cross-check {x}", name, lines, t, floor))
            out = os.path.join(tmp, name + ".rows")
            with open(out, "w") as f:
                run([a.bin, "check", "--cross-check", "off", path], tmp, stdout=f, ok=(0, 1))
            claim_path = os.path.join(tmp, name + "-claims.jsonl")
            n = claims(path, out, claim_path)
            cfloor = best([a.floor, claim_path], tmp, a.runs)
            rows.append(("json-floor (serde_json)", name + " claims", n, cfloor, cfloor))
            t = best([a.bin, "judge", claim_path], tmp, a.runs)
            rows.append(("judge", name + " claims", n, t, cfloor))
        # 3,000 closest_hit claims on the bunny, start-up included.
        small = os.path.join(tmp, "bunny-3000.jsonl")
        with open(os.path.join(tmp, "bunny-claims.jsonl")) as f, open(small, "w") as g:
            taken = 0
            for line in f:
                if taken == 3000:
                    break
                g.write(line)
                taken += 1
        sfloor = best([a.floor, small], tmp, a.runs)
        rows.append(("json-floor (serde_json)", "bunny 3000 claims", taken, sfloor, sfloor))
        t = best([a.bin, "judge", small], tmp, a.runs)
        rows.append(("judge", "bunny 3000 claims", taken, t, sfloor))
        # The campaign's own queries/s, per test.
        camp = os.path.join(tmp, "campaign")
        t0 = time.perf_counter()
        run([a.bin, "campaign", "--cases", str(a.campaign_cases), "--out", camp], tmp)
        wall = time.perf_counter() - t0
        report = json.load(open(os.path.join(camp, "report.json")))
    print(f"Lines/s of each command beside the serde_json floor on the same file "
          f"(best of {a.runs}; {os.cpu_count()} cores; the floor on one thread):\n")
    print("| command | file | lines | seconds | lines/s | × floor |")
    print("|---|---|---:|---:|---:|---:|")
    for cmd, name, lines, t, floor in rows:
        print(f"| {cmd} | {name} | {lines} | {t:.3f} | {lines / t:,.0f} | {t / floor:.2f} |")
    print(f"\nCampaign (`--cases {a.campaign_cases}`), {wall:.2f} s in all "
          f"(the process, start to end):\n")
    print("| test | queries | seconds | queries/s |")
    print("|---|---:|---:|---:|")
    for test, t in report["timing"].items():
        q, s = t["queries"], t["seconds"]
        print(f"| {test} | {q} | {s:.2f} | {q / s if s > 0 else float('inf'):,.0f} |")


if __name__ == "__main__":
    main()

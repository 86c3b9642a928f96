#!/usr/bin/env python3
"""Prints the cost-of-exactness table from criterion's output.

Run `cargo bench --bench cost` first; it leaves one directory per
benchmark under target/criterion/<group>/<bench>/new/.  This script reads
each benchmark's mean (estimates.json, ns per iteration) and the batch size
(benchmark.json's throughput, elements per iteration), and prints a Markdown
table with one row per (test, f32 form) against that test's `exact` form.

Usage: python3 scripts/bench-table.py [--criterion-dir DIR]
Standard library only.
"""

import argparse
import datetime
import json
import os
import platform
import sys
from pathlib import Path

# The groups and their forms, in table order (as benches/cost.rs names them).
TESTS = [
    ("slab", ["textbook", "fast"], "exact", ["exact_naive"]),
    ("crossing", ["textbook"], "exact", []),
    ("winding", ["textbook", "angle_sum"], "exact", []),
    ("barycentric", ["textbook"], "exact", []),
    ("plucker", ["textbook"], "exact", []),
    ("ray_polygon", ["textbook"], "exact", []),
]

# Used only when benchmark.json records no throughput (BATCH in benches/cost.rs).
DEFAULT_BATCH = 256


def default_criterion_dir():
    target = os.environ.get("CARGO_TARGET_DIR")
    if target:
        return Path(target) / "criterion"
    return Path(__file__).resolve().parent.parent / "target" / "criterion"


class Measurement:
    def __init__(self, mean_ns, lo_ns, hi_ns, batch, batch_recorded):
        self.mean_ns = mean_ns
        self.lo_ns = lo_ns
        self.hi_ns = hi_ns
        self.batch = batch
        self.batch_recorded = batch_recorded

    @property
    def per_query(self):
        return self.mean_ns / self.batch


def load(criterion_dir, group, bench):
    """The benchmark's mean and batch size, or None when it has not been run."""
    new = criterion_dir / group / bench / "new"
    try:
        estimates = json.loads((new / "estimates.json").read_text())
    except (OSError, ValueError):
        return None
    mean = estimates["mean"]
    batch, recorded = DEFAULT_BATCH, False
    try:
        meta = json.loads((new / "benchmark.json").read_text())
        throughput = meta.get("throughput") or {}
        elements = throughput.get("Elements")
        if elements:
            batch, recorded = int(elements), True
    except (OSError, ValueError, AttributeError):
        pass
    ci = mean["confidence_interval"]
    return Measurement(mean["point_estimate"], ci["lower_bound"], ci["upper_bound"], batch, recorded)


def machine():
    model = None
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    model = model or platform.processor() or platform.machine() or "unknown CPU"
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return f"{model}, nproc = {cpus}, {platform.system()} {platform.release()}"


def fmt_ns(x):
    if x >= 100:
        return f"{x:,.0f}"
    if x >= 10:
        return f"{x:.1f}"
    return f"{x:.2f}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--criterion-dir", type=Path, default=default_criterion_dir(),
                        help="criterion's output directory (default: target/criterion)")
    args = parser.parse_args()
    cdir = args.criterion_dir
    if not cdir.is_dir():
        sys.exit(f"{cdir} does not exist: run `cargo bench --bench cost` first")

    rows, notes, missing, batches = [], [], [], set()
    for test, f32_forms, exact_form, other_exact in TESTS:
        exact = load(cdir, test, exact_form)
        if exact is None:
            missing.append(f"{test}/{exact_form}")
        else:
            batches.add((exact.batch, exact.batch_recorded))
        for form in f32_forms:
            m = load(cdir, test, form)
            if m is None:
                missing.append(f"{test}/{form}")
                continue
            batches.add((m.batch, m.batch_recorded))
            cert = load(cdir, test, form + "_certified")
            cert_ns = fmt_ns(cert.per_query) if cert is not None else "-"
            if exact is None:
                rows.append((test, form, fmt_ns(m.per_query), cert_ns, "n/a", "n/a"))
            else:
                ratio = exact.per_query / m.per_query
                rows.append((test, form, fmt_ns(m.per_query), cert_ns, fmt_ns(exact.per_query), f"{ratio:,.0f}×"))
        for form in other_exact:
            m = load(cdir, test, form)
            if m is None:
                missing.append(f"{test}/{form}")
            elif exact is not None:
                notes.append(f"{test}/{form}: {fmt_ns(m.per_query)} ns/query, "
                             f"{m.per_query / exact.per_query:.2f}× {test}/{exact_form}")

    print("## Cost of exactness: ns per query, f32 vs exact (rug::Rational)")
    print()
    print(f"- Machine: {machine()}")
    print(f"- Date: {datetime.datetime.now().astimezone().strftime('%Y-%m-%d %H:%M %Z')}")
    for batch, recorded in sorted(batches):
        source = "from criterion's throughput" if recorded else "assumed, no throughput recorded"
        print(f"- Batch: {batch} inputs per iteration ({source}); ns/query = mean ns per iteration / batch")
    print("- Source: `cargo bench --bench cost` (benches/cost.rs), criterion mean point estimates")
    print()
    print("| test | f32 form | f32 ns/query | its certificate ns/query | exact ns/query | exact/f32 |")
    print("|---|---|---:|---:|---:|---:|")
    for row in rows:
        print("| " + " | ".join(row) + " |")
    if notes:
        print()
        for note in notes:
            print(f"- {note}")
    if missing:
        print()
        print("Not run (no estimates.json): " + ", ".join(missing))


if __name__ == "__main__":
    main()

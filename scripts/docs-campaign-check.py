#!/usr/bin/env python3
"""Fails when the campaign's documents drift from what the campaign prints.

    cargo run --release -- campaign --out target/camp > target/camp.md
    python3 scripts/docs-campaign-check.py target/camp/report.md

docs/campaign.md must be that report.md but for its Throughput section
(timings differ run to run), and docs/campaign-guide.md's tables of the
default run (its head line, the slides' forms, watertightness, the exact
oracles' line) must be what scripts/readme-campaign.py makes of it. On a
mismatch the differing lines are printed and the exit status is 1; to
refresh, copy report.md to docs/campaign.md and paste readme-campaign.py's
output into the guide.
"""

import difflib
import importlib.util
import io
import os
import sys
from contextlib import redirect_stdout

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def without_throughput(text):
    out, skip = [], False
    for line in text.splitlines():
        if line.startswith("## "):
            skip = line.strip() == "## Throughput"
        if not skip:
            out.append(line)
    return out


def guide_blocks(lines):
    """The generated lines of a guide-like text: the head line, table rows
    and the exact-oracles line, before the throughput table."""
    out = []
    for line in lines:
        if line.startswith("| test | queries |"):
            break
        if line.startswith(("The default run (", "|", "Exact oracles:")):
            out.append(line)
    return out


def main(report_path):
    report = open(report_path, encoding="utf-8").read()
    failed = False
    doc = open(os.path.join(ROOT, "docs/campaign.md"), encoding="utf-8").read()
    a, b = without_throughput(doc), without_throughput(report)
    if a != b:
        failed = True
        print("docs/campaign.md differs from the campaign's report.md (Throughput aside):")
        sys.stdout.writelines(
            l + "\n" for l in difflib.unified_diff(a, b, "docs/campaign.md", report_path, n=0, lineterm="")
        )
    spec = importlib.util.spec_from_file_location(
        "readme_campaign", os.path.join(ROOT, "scripts/readme-campaign.py")
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    printed = io.StringIO()
    with redirect_stdout(printed):
        module.main(report_path)
    want = guide_blocks(printed.getvalue().splitlines())
    guide = open(os.path.join(ROOT, "docs/campaign-guide.md"), encoding="utf-8").read().splitlines()
    start = next((i for i, l in enumerate(guide) if l.startswith("The default run (")), None)
    have = guide_blocks(guide[start:]) if start is not None else []
    if have != want:
        failed = True
        print("docs/campaign-guide.md's tables differ from readme-campaign.py's:")
        sys.stdout.writelines(
            l + "\n"
            for l in difflib.unified_diff(have, want, "docs/campaign-guide.md", "readme-campaign.py", n=0, lineterm="")
        )
    if not failed:
        print(f"docs/campaign.md and docs/campaign-guide.md match {report_path}")
    return 1 if failed else 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))

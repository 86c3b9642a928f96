"""How the ray casters people use answer hard rays on a mesh, judged exactly.

    python -m rayproof.scoreboard MESH.obj [--renderers a,b,...] [--count N] --out DIR

does, for each renderer, what a person would do by hand:

    rayproof cases --mesh MESH --count N --seed S > DIR/cases.jsonl
    python -m rayproof.renderers NAME DIR/cases.jsonl --mesh-dir . |
      rayproof judge - FLAGS --no-fail --report DIR/NAME > DIR/NAME/verdicts.jsonl

(FLAGS: the renderer's `--judge-flags`; the JavaScript adapters of
bindings/js/renderers.mjs, three.js and three-mesh-bvh, run the same way
under node when it and their npm packages are there), then writes
DIR/scoreboard.md and DIR/scoreboard.json: per renderer the verdict counts
by class, the error rows, its versions, conventions (judge flags) and wall
time, and the picture judge draws of where its answers are wrong
(DIR/NAME/MESHNAME-failures.png). A renderer that is not installed is a
`skipped` row with its install command.

Exit status: 0 when every renderer that ran was judged without an error
row (wrong answers are findings, not failures); 1 when a renderer failed
or a claim line was an error row; 2 on a usage error.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import time

from . import renderers as R

PROG = "rayproof.scoreboard"
VERDICTS = ("correct", "false_hit", "false_miss", "wrong_prim")


class UsageError(Exception):
    pass


def find_rayproof(given):
    for cand in (given, os.environ.get("RAYPROOF_BIN"), shutil.which("rayproof")):
        if cand and os.path.isfile(cand) and os.access(cand, os.X_OK):
            return os.path.abspath(cand)
    raise UsageError("no rayproof binary: pass --rayproof PATH, set RAYPROOF_BIN, or put `rayproof` "
                     "on PATH (cargo build --release: target/release/rayproof)")


def find_js(given):
    """bindings/js/renderers.mjs: --js, else $RAYPROOF_JS_RENDERERS, else
    searched from the current folder upwards."""
    if given:
        return os.path.abspath(given)
    env = os.environ.get("RAYPROOF_JS_RENDERERS")
    if env:
        return os.path.abspath(env)
    d = os.getcwd()
    while True:
        cand = os.path.join(d, "bindings", "js", "renderers.mjs")
        if os.path.isfile(cand):
            return cand
        parent = os.path.dirname(d)
        if parent == d:
            return None
        d = parent


def js_renderers(js):
    """{name: listing row} of the JavaScript adapters, or ({}, why not)."""
    if js is None:
        return {}, "bindings/js/renderers.mjs not found (pass --js PATH)"
    node = shutil.which("node")
    if node is None:
        return {}, "node is not installed (apt-get install nodejs), then npm install --prefix bindings/js"
    p = subprocess.run([node, js, "--list"], capture_output=True, text=True)
    if p.returncode != 0:
        return {}, f"node {js} --list failed: {p.stderr.strip()[:200]}"
    rows = {}
    for line in p.stdout.splitlines():
        if line.strip():
            row = json.loads(line)
            rows[row["name"]] = row
    return rows, None


class Entry:
    """A renderer to run: Python or JavaScript."""

    def __init__(self, name, kind, flags, versions, conventions, install, missing, command):
        self.name, self.kind, self.flags, self.versions = name, kind, flags, versions
        self.conventions, self.install, self.missing, self.command = conventions, install, missing, command


def entries(names, js):
    jsrows, js_why = js_renderers(js)
    out = []
    for name in names:
        if name in R.RENDERERS:
            r = R.RENDERERS[name]
            out.append(Entry(name, "python", r.judge_flags(), {k: v for k, v in r.versions().items() if v},
                             r.conventions, r.pip, r.missing(),
                             [sys.executable, "-m", "rayproof.renderers", name]))
        elif name in jsrows:
            row = jsrows[name]
            missing = row.get("why") if row.get("status") != "installed" else None
            out.append(Entry(name, "javascript", list(row.get("judge_flags", [])),
                             {k: v for k, v in row.get("versions", {}).items() if v},
                             row.get("about", ""), f"cd bindings/js && {row.get('install', 'npm install')}",
                             missing, [shutil.which("node") or "node", js, name]))
        else:
            known = list(R.RENDERERS) + list(jsrows)
            extra = f"; JavaScript adapters: {js_why}" if js_why else ""
            raise UsageError(f"no renderer named {name!r}: one of {', '.join(known)}{extra}")
    return out


def default_names(js):
    jsrows, _ = js_renderers(js)
    return list(R.RENDERERS) + list(jsrows)


def run_one(e, rayproof, cases_path, out_dir, mesh_dir, mesh_stem):
    """Runs the pipe for one renderer; returns its scoreboard record."""
    rec = {"name": e.name, "kind": e.kind, "versions": e.versions, "judge_flags": e.flags,
           "conventions": e.conventions, "install": e.install}
    if e.missing:
        rec["status"] = "skipped"
        rec["skipped"] = e.missing
        return rec
    d = os.path.join(out_dir, e.name)
    os.makedirs(d, exist_ok=True)
    claims_path = os.path.join(d, "claims.jsonl")
    t0 = time.monotonic()
    with open(claims_path, "w") as claims, open(os.path.join(d, "renderer.stderr"), "w") as err:
        p = subprocess.run(e.command + [cases_path, "--mesh-dir", mesh_dir], stdout=claims, stderr=err)
    rec["renderer_seconds"] = round(time.monotonic() - t0, 3)
    if p.returncode != 0:
        rec["status"] = "failed"
        with open(os.path.join(d, "renderer.stderr")) as f:
            rec["error"] = f.read().strip()[-2000:] or f"exit {p.returncode}"
        return rec
    t1 = time.monotonic()
    with open(claims_path) as claims, open(os.path.join(d, "verdicts.jsonl"), "w") as rows, \
            open(os.path.join(d, "summary.txt"), "w") as summary:
        # The claims' mesh paths are relative to mesh_dir: judge standard
        # input from there (its paths resolve against the current folder).
        q = subprocess.run([rayproof, "judge", "-", *e.flags, "--no-fail", "--report", os.path.abspath(d)],
                           stdin=claims, stdout=rows, stderr=summary, cwd=mesh_dir)
    rec["judge_seconds"] = round(time.monotonic() - t1, 3)
    rec["seconds"] = round(rec["renderer_seconds"] + rec["judge_seconds"], 3)
    if q.returncode != 0:
        rec["status"] = "failed"
        with open(os.path.join(d, "summary.txt")) as f:
            rec["error"] = "judge: " + f.read().strip()[-2000:]
        return rec
    with open(os.path.join(d, "report.json")) as f:
        report = json.load(f)
    rec["status"] = "judged"
    rec["report"] = report
    try:
        rec["counts"] = counts_of(os.path.join(d, "verdicts.jsonl"), report)
    except (RuntimeError, ValueError, KeyError) as err:
        rec["status"] = "failed"
        rec["error"] = f"judge output: {err}"
        return rec
    pic = os.path.join(d, f"{mesh_stem}-failures.png")
    rec["picture"] = os.path.relpath(pic, out_dir) if os.path.isfile(pic) else None
    return rec


def counts_of(rows_path, report):
    """The counts of the judge's rows: {"all": {verdict: n, "errors", "claims",
    "prim_is": {...}, "hole": {...}}, "by_class": {class: {verdict: n}}}.
    Checked against the judge's own report.json totals."""
    total = {v: 0 for v in VERDICTS}
    total["errors"] = 0
    prim_is, holes, by_class = {}, {}, {}
    with open(rows_path) as f:
        for line in f:
            if not line.strip():
                continue
            row = json.loads(line)
            if "error" in row:
                total["errors"] += 1
                continue
            v = row["verdict"]
            total[v] = total.get(v, 0) + 1
            cls = by_class.setdefault(row.get("class", "-"), {k: 0 for k in VERDICTS})
            cls[v] = cls.get(v, 0) + 1
            if "prim_is" in row:
                prim_is[row["prim_is"]] = prim_is.get(row["prim_is"], 0) + 1
            if "hole" in row:
                holes[row["hole"]] = holes.get(row["hole"], 0) + 1
    total["claims"] = sum(total[v] for v in total if v not in ("errors",))
    want = {k: int(n) for k, n in report.get("verdicts", {}).items()}
    got = {k: n for k, n in total.items() if k not in ("errors", "claims") and n}
    if want != got or int(report.get("errors", 0)) != total["errors"]:
        raise RuntimeError(f"the judge's rows {got} (errors {total['errors']}) disagree with its "
                           f"report.json {want} (errors {report.get('errors')})")
    total["prim_is"], total["hole"] = prim_is, holes
    return {"all": total, "by_class": by_class}


def class_table(board):
    """The Markdown rows of a board's wrong answers by class (`wrong/cases`
    per renderer judged and class), header first; [] when none was judged."""
    judged = [r for r in board["renderers"] if r["status"] == "judged"]
    classes = sorted({c for r in judged for c in r["counts"]["by_class"]})
    if not classes:
        return []
    rows = ["| renderer | " + " | ".join(classes) + " |", "|---|" + "---:|" * len(classes)]
    for r in judged:
        cells = []
        for c in classes:
            k = r["counts"]["by_class"].get(c, {})
            n = sum(k.values())
            cells.append(f"{n - k.get('correct', 0)}/{n}")
        rows.append(f"| {r['name']} | " + " | ".join(cells) + " |")
    return rows


def markdown(board):
    m = board["mesh"]
    lines = [f"# Scoreboard: {m['path']}", "",
             f"{board['cases']} closest_hit cases from `rayproof cases --mesh {m['path']} --count "
             f"{board['count']} --seed {board['seed']}` (mesh SHA-256 `{m['sha256']}`), each renderer's "
             "claims judged exactly by `rayproof judge` under the renderer's own conventions "
             "(its judge flags). Wrong answers are findings; `wrong_prim` names a triangle the exact "
             "closest hit is not on.", "",
             "| renderer | versions | judge flags | correct | false_hit | false_miss (crack/graze) | "
             "wrong_prim (neighbour/farther/missed) | errors | wall s |",
             "|---|---|---|---:|---:|---:|---:|---:|---:|"]
    for r in board["renderers"]:
        ver = ", ".join(f"{k} {v}" for k, v in r["versions"].items()) or "-"
        flags = "`" + " ".join(r["judge_flags"]) + "`" if r["judge_flags"] else "-"
        if r["status"] == "judged":
            c = r["counts"]["all"]
            h, p = c.get("hole", {}), c.get("prim_is", {})
            fm = f"{c['false_miss']}" + (f" ({h.get('crack', 0)}/{h.get('graze', 0)})" if c["false_miss"] else "")
            wp = f"{c['wrong_prim']}" + (f" ({p.get('neighbour', 0)}/{p.get('farther', 0)}/{p.get('missed', 0)})"
                                         if c["wrong_prim"] and p else "")
            lines.append(f"| {r['name']} | {ver} | {flags} | {c['correct']} | {c['false_hit']} | "
                         f"{fm} | {wp} | {c['errors']} | {r['seconds']} |")
        elif r["status"] == "skipped":
            lines.append(f"| {r['name']} | skipped: `{r['install']}` | {flags} | | | | | | |")
        else:
            lines.append(f"| {r['name']} | {ver} | {flags} | failed | | | | | |")
    lines += ["", "## By class", ""]
    table = class_table(board)
    if table:
        lines.append("Wrong answers (false_hit + false_miss + wrong_prim) of each class, of the class's cases.")
        lines.append("")
        lines += table
    lines += ["", "## Conventions", ""]
    for r in board["renderers"]:
        lines.append(f"- **{r['name']}**: {r['conventions']}")
    failed = [r for r in board["renderers"] if r["status"] == "failed"]
    if failed:
        lines += ["", "## Failed", ""]
        for r in failed:
            lines.append(f"- **{r['name']}**: {r['error'].splitlines()[-1] if r['error'] else ''}")
    pics = [r for r in board["renderers"] if r.get("picture")]
    if pics:
        lines += ["", "## Where the answers are wrong", ""]
        for r in pics:
            lines.append(f"### {r['name']}")
            lines.append("")
            lines.append(f"![{r['name']}]({r['picture']})")
            lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m rayproof.scoreboard",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Judge ray casters on one mesh: rayproof cases -> each renderer (python -m "
        "rayproof.renderers NAME, or node bindings/js/renderers.mjs NAME) -> rayproof judge, "
        "then DIR/scoreboard.md, DIR/scoreboard.json and a picture per renderer.",
        epilog="Renderers: " + ", ".join(R.RENDERERS) + " (Python) and the JavaScript adapters of "
        "bindings/js/renderers.mjs. One not installed is a skipped row with its install command.\n"
        "Exit status: 0 every renderer that ran was judged with no error row; 1 a renderer failed "
        "or a claim was an error row; 2 a usage error.\n\n"
        "example: python -m rayproof.scoreboard scenes/bunny.obj --renderers embree,libigl "
        "--count 100 --out out/board")
    ap.add_argument("mesh", metavar="MESH.obj", help="the mesh (a Wavefront OBJ file)")
    ap.add_argument("--out", required=True, metavar="DIR", help="where everything is written")
    ap.add_argument("--renderers", metavar="A,B,...",
                    help="which renderers (default: all, Python and JavaScript; those not installed are skipped)")
    ap.add_argument("--count", type=int, default=100, metavar="N", help="cases per class (default 100)")
    ap.add_argument("--seed", type=int, default=1, metavar="S", help="seed of the cases (default 1)")
    ap.add_argument("--classes", metavar="A,B,...", help="closest_hit classes (default: all)")
    ap.add_argument("--rayproof", metavar="PATH",
                    help="the rayproof binary (default: $RAYPROOF_BIN, else `rayproof` on PATH)")
    ap.add_argument("--js", metavar="PATH", help="bindings/js/renderers.mjs (default: found from the current folder up)")
    args = ap.parse_args(argv)
    try:
        if args.count < 1:
            raise UsageError("--count must be at least 1")
        if not os.path.isfile(args.mesh):
            raise UsageError(f"no mesh file {args.mesh}")
        rayproof = find_rayproof(args.rayproof)
        js = find_js(args.js)
        names = [n.strip() for n in args.renderers.split(",") if n.strip()] if args.renderers else default_names(js)
        if not names:
            raise UsageError("--renderers names none")
        todo = entries(names, js)
        os.makedirs(args.out, exist_ok=True)
    except UsageError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 2
    out = os.path.abspath(args.out)
    cases_path = os.path.join(out, "cases.jsonl")
    cmd = [rayproof, "cases", "--mesh", args.mesh, "--count", str(args.count), "--seed", str(args.seed)]
    if args.classes:
        cmd += ["--classes", args.classes]
    with open(cases_path, "w") as f:
        p = subprocess.run(cmd, stdout=f, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        print(f"{PROG}: rayproof cases failed: {p.stderr.strip()}", file=sys.stderr)
        return 2 if p.returncode == 2 else 1
    with open(cases_path) as f:
        first = f.readline()
        n_cases = 1 + sum(1 for _ in f) if first else 0
    sha = json.loads(first).get("mesh_sha256") if first else None
    stem = os.path.splitext(os.path.basename(args.mesh))[0]
    board = {"mesh": {"path": args.mesh, "sha256": sha}, "count": args.count, "seed": args.seed,
             "classes": args.classes, "cases": n_cases, "cases_command": " ".join(["rayproof"] + cmd[1:]),
             "renderers": []}
    status = 0
    for e in todo:
        rec = run_one(e, rayproof, cases_path, out, os.getcwd(), stem)
        rec.pop("report", None)
        board["renderers"].append(rec)
        if rec["status"] == "judged":
            c = rec["counts"]["all"]
            print(f"{PROG}: {e.name}: {c['correct']} correct, {c['false_hit']} false_hit, "
                  f"{c['false_miss']} false_miss, {c['wrong_prim']} wrong_prim, {c['errors']} error rows "
                  f"({rec['seconds']} s)", file=sys.stderr)
            if c["errors"]:
                status = 1
        elif rec["status"] == "skipped":
            print(f"{PROG}: {e.name}: skipped: {rec['skipped']}", file=sys.stderr)
        else:
            print(f"{PROG}: {e.name}: FAILED: {rec['error'].splitlines()[-1] if rec['error'] else ''}",
                  file=sys.stderr)
            status = 1
    with open(os.path.join(out, "scoreboard.json"), "w") as f:
        json.dump(board, f, indent=1)
        f.write("\n")
    with open(os.path.join(out, "scoreboard.md"), "w") as f:
        f.write(markdown(board))
    print(f"{PROG}: wrote {os.path.join(args.out, 'scoreboard.md')} and scoreboard.json", file=sys.stderr)
    return status


if __name__ == "__main__":
    sys.exit(main())

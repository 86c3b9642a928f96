"""Each renderer of a scoreboard run through the manual pipe against its row.

    python3 scripts/renderers-manual-check.py [BOARD_DIR ...]

After `bash scripts/renderers-scoreboard.sh` (default boards:
target/renderers-board/bunny and .../torus), for every renderer of each
board: the board's cases made again by its `cases_command` (they must be
the same bytes), piped through the adapter (`python -m rayproof.renderers
NAME -`, or `node bindings/js/renderers.mjs NAME -`) and `rayproof judge -
FLAGS`, and the verdict counts compared with the board's. Exit 1 on any
difference. Environment: RENDERERS_VENV (default target/renderers-venv),
RAYPROOF_BIN (default target/release/rayproof).
"""
import collections
import json
import os
import subprocess
import sys

os.chdir(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
py = os.path.join(os.environ.get("RENDERERS_VENV", "target/renderers-venv"), "bin", "python")
rb = os.path.abspath(os.environ.get("RAYPROOF_BIN", "target/release/rayproof"))
boards = sys.argv[1:] or ["target/renderers-board/bunny", "target/renderers-board/torus"]
bad = 0
for folder in boards:
    mesh = os.path.basename(folder.rstrip("/"))
    board = json.load(open(os.path.join(folder, "scoreboard.json")))
    cases = open(os.path.join(folder, "cases.jsonl")).read()
    # the cases are what `rayproof cases` writes for the board's command
    again = subprocess.run(board["cases_command"].replace("rayproof ", rb + " ", 1), shell=True, capture_output=True, text=True).stdout
    if again != cases:
        sys.exit(f"{folder}: `{board['cases_command']}` no longer writes the board's cases")
    for rec in board["renderers"]:
        name = rec["name"]
        if rec["status"] != "judged":
            print(f"{mesh:6} {name:22} {rec['status']} on the board: not compared")
            continue
        if name.startswith("three"):
            adapter = ["node", "bindings/js/renderers.mjs", name, "-"]
            flags = subprocess.run(["node", "bindings/js/renderers.mjs", name, "--judge-flags"], capture_output=True, text=True).stdout.split()
        else:
            adapter = [py, "-m", "rayproof.renderers", name, "-"]
            flags = subprocess.run([py, "-m", "rayproof.renderers", name, "--judge-flags"], capture_output=True, text=True).stdout.split()
        claims = subprocess.run(adapter, input=cases, capture_output=True, text=True).stdout
        rows = subprocess.run([rb, "judge", "-", "--no-fail", *flags], input=claims, capture_output=True, text=True).stdout
        c = collections.Counter(json.loads(l).get("verdict", "error") for l in rows.splitlines())
        got = {k: c.get(k, 0) for k in ("correct", "false_hit", "false_miss", "wrong_prim")}
        got["errors"] = c.get("error", 0)
        want = {k: rec["counts"]["all"][k] for k in got}
        ok = got == want
        bad += not ok
        print(f"{mesh:6} {name:22} board {want} manual {'same' if ok else got}")
print("differences:", bad)
sys.exit(1 if bad else 0)

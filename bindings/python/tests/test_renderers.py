"""rayproof.renderers and rayproof.scoreboard: each adapter on small meshes
(a quad of two triangles inline, a tetrahedron as an OBJ file) with rays
through interiors, a shared edge, a vertex and past the mesh, judged by the
exact judge (the CLI, `$RAYPROOF_BIN`, under each renderer's judge flags);
the command lines' errors; and the scoreboard's counts against the manual
pipe `cases | adapter | judge`.

An adapter whose renderer is not installed is skipped (pytest.importorskip);
so is everything that needs the judge of claims in a renderer's own terms
(`--claims-arith`, `distance`, `point`) when the binary predates it.
"""
import json
import os
import pathlib
import shutil
import subprocess
import sys

import pytest

import rayproof
from rayproof import renderers as R

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[2]

# The module each adapter needs, for importorskip.
MODULES = {name: r.modules for name, r in R.RENDERERS.items()}


def rayproof_bin():
    for cand in (os.environ.get("RAYPROOF_BIN"), ROOT / "target" / "release" / "rayproof",
                 shutil.which("rayproof")):
        if cand and os.path.isfile(cand):
            return str(cand)
    pytest.skip("no rayproof binary: set RAYPROOF_BIN (cargo build --release)")


def judge_knows_own_terms(binary):
    out = subprocess.run([binary, "judge", "--help"], capture_output=True, text=True).stdout
    return "--claims-arith" in out and "--mesh-dir" in out


QUAD = {"vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], "triangles": [[0, 1, 2], [1, 3, 2]]}

TETRA_OBJ = """\
# a tetrahedron, outward faces
v 0 0 0
v 1 0 0
v 0 1 0
v 0 0 1
f 1 3 2
f 1 2 4
f 1 4 3
f 2 3 4
"""


def quad_case(origin, direction, kind):
    return {"query": "closest_hit", "mesh": QUAD, "ray": {"origin": origin, "dir": direction},
            "class": kind, "name": f"quad/{kind}/0"}


# (origin, dir, what): the ray's target on the quad z = 0 (from below and above).
QUAD_RAYS = [
    ([0.25, 0.25, -1], [0, 0, 1], "interior"),     # triangle 0, t = 1
    ([0.75, 0.75, 2], [0, 0, -0.5], "interior"),   # triangle 1, t = 4, a non-unit direction
    ([0.5, 0.5, -1], [0, 0, 1], "edge"),           # the shared diagonal
    ([0.3, 0.7, -1], [0, 0, 1], "edge"),           # the shared diagonal, off its midpoint
    ([1, 0, -1], [0, 0, 1], "vertex"),             # vertex 1, shared
    ([0, 0, -1], [0, 0, 1], "vertex"),             # vertex 0, a corner
    ([2, 2, -1], [0, 0, 1], "miss"),               # beside the quad
    ([0.25, 0.25, 1], [0, 0, 1], "miss"),          # pointing away
]

TETRA_RAYS = [
    ([0.2, 0.2, -1], [0, 0, 1], "interior"),           # face 0 (z = 0)
    ([1, 1, 1], [-1, -1, -1], "interior"),             # the slanted face 3 at (1/3, 1/3, 1/3)
    ([0.5, 0.5, 1], [-1, -1, -2], "edge"),             # edge 1-2 of the slanted face and z = 0
    ([-1, -1, -1], [1, 1, 1], "vertex"),               # vertex 0, three faces
    ([3, 3, 3], [1, 0, 0], "miss"),
]


def lines_of(cases):
    return [json.dumps(c) + "\n" for c in cases]


def judge(binary, claim_lines, flags, cwd):
    p = subprocess.run([binary, "judge", "-", *flags, "--no-fail"], input="".join(claim_lines),
                       capture_output=True, text=True, cwd=cwd)
    assert p.returncode == 0, p.stderr
    return [json.loads(l) for l in p.stdout.splitlines() if l.strip()]


@pytest.fixture(scope="module")
def tetra_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("tetra")
    (d / "tetra.obj").write_text(TETRA_OBJ)
    return d


def cases_for(tetra_dir):
    quad = [quad_case(o, d, k) for o, d, k in QUAD_RAYS]
    tetra = [{"query": "closest_hit", "mesh": "tetra.obj", "ray": {"origin": o, "dir": d},
              "class": k, "name": f"tetra/{k}/{i}"} for i, (o, d, k) in enumerate(TETRA_RAYS)]
    return quad + tetra, [k for _, _, k in QUAD_RAYS] + [k for _, _, k in TETRA_RAYS]


@pytest.mark.parametrize("name", list(R.RENDERERS))
def test_each_adapter_against_the_exact_judge(name, tetra_dir):
    for m in MODULES[name]:
        pytest.importorskip(m)
    binary = rayproof_bin()
    r = R.RENDERERS[name]
    if not judge_knows_own_terms(binary) and (r.arith == "f64" or "distance" in r.terms
                                              or "point" in r.terms):
        pytest.skip("the judge binary predates claims in a renderer's own terms (--claims-arith)")
    cases, kinds = cases_for(tetra_dir)
    claims = list(R.answer_lines(r, lines_of(cases), base=str(tetra_dir)))
    assert len(claims) == len(cases)
    for case, line in zip(cases, claims):
        got = json.loads(line)
        assert {k: v for k, v in got.items() if k != "claim"} == case  # the case unchanged
        assert got["claim"]["hit"] in (True, False)
    rows = judge(binary, claims, r.judge_flags(), cwd=tetra_dir)
    assert len(rows) == len(cases)
    assert not [row for row in rows if "error" in row], rows
    for kind, row, case in zip(kinds, rows, cases):
        where = f"{name}: {case['name']} {case['ray']}: {row}"
        claim = json.loads(claims[rows.index(row)])["claim"]
        if kind == "miss" and name == "libigl-first" and row["verdict"] == "false_hit":
            # libigl 2.6.3's first=True on a miss: face 0 at a denormal t
            # (the finding the scoreboard reports), written as libigl gave it.
            assert claim["prim"] == 0 and 0 <= claim["t"] < 1e-300, where
        elif kind in ("interior", "miss"):
            # Away from edges and vertices every renderer is right, t to the ulp
            # for the f32 ones (whose t is exact here).
            assert row["verdict"] == "correct", where
        else:
            # A shared edge or vertex: found, or a neighbour named; never a
            # hole on these closed corners... except what the renderer says.
            assert row["verdict"] in ("correct", "wrong_prim", "false_miss"), where
            assert row["exact"]["hit"] is True


def test_claims_are_in_the_renderers_terms():
    terms = {name: r.terms for name, r in R.RENDERERS.items()}
    assert "distance" in terms["warp"] and "point" in terms["trimesh"] and "point" in terms["vtk-obbtree"]
    for name, r in R.RENDERERS.items():
        flags = r.judge_flags()
        assert ("--claims-arith" in flags) == (r.arith == "f64"), name
        assert "--cull" in flags, name


def test_numbers_are_written_in_the_renderers_precision():
    np = pytest.importorskip("numpy")
    third = float(np.float32(1 / 3))
    assert R.claim_text({"hit": True, "prim": 2, "t": third}, "f32") == '{"hit": true, "prim": 2, "t": 0.33333334}'
    assert R.claim_text({"hit": True, "t": 1 / 3}, "f64") == '{"hit": true, "t": 0.3333333333333333}'
    assert R.claim_text({"hit": True, "t": 6.9e-310}, "f64") == '{"hit": true, "t": 6.9e-310}'
    with pytest.raises(AssertionError):
        R.claim_text({"hit": True, "t": 1 / 3}, "f32")  # an f64 answer is never rounded to f32 here


def run_cli(*args, stdin=None, cwd=None):
    return subprocess.run([sys.executable, "-m", "rayproof.renderers", *args], input=stdin,
                          capture_output=True, text=True, cwd=cwd)


def test_list_and_judge_flags():
    p = run_cli("--list")
    assert p.returncode == 0, p.stderr
    for name, r in R.RENDERERS.items():
        row = [l for l in p.stdout.splitlines() if l.split()[0] == name]
        assert row and ("installed" in row[0] or r.pip in row[0]), p.stdout
    p = run_cli("libigl", "--judge-flags")
    assert p.stdout.split() == ["--cull", "none", "--tmin-open", "--claims-arith", "f64"]
    p = run_cli("--list", "--json")
    assert all("judge_flags" in json.loads(l) for l in p.stdout.splitlines())


@pytest.mark.parametrize("args,stdin,code,message", [
    (["nosuch", "-"], "", 2, "no renderer named 'nosuch'"),
    (["libigl"], None, 2, "give the cases file"),
    (["libigl", "/nonexistent/cases.jsonl"], None, 1, "cannot read /nonexistent/cases.jsonl"),
    (["libigl", "-"], "Warp 1.0 initialized\n", 1, "line 1:"),
    (["libigl", "-"], '{"query": "barycentric", "ray": {"origin": [0,0,0], "dir": [0,0,1]}, '
     '"triangle": [[0,0,1],[1,0,1],[0,1,1]]}\n', 2, "closest_hit cases only"),
    (["libigl", "-"], '{"query": "closest_hit", "mesh": "missing.obj", "ray": {"origin": [0,0,0], '
     '"dir": [0,0,1]}}\n', 1, "no file"),
    (["embree", "-"], '{"query": "closest_hit", "arith": "f64", "mesh": {"vertices": [[0,0,0],[1,0,0],[0,1,0]], '
     '"triangles": [[0,1,2]]}, "ray": {"origin": [0,0,-1], "dir": [0,0,1]}}\n', 2, "f32 only"),
])
def test_bad_input_is_a_message_not_a_traceback(args, stdin, code, message):
    name = args[0]
    if name in R.RENDERERS and R.RENDERERS[name].missing() and (stdin is not None or code == 1):
        pytest.skip(f"{name} is not installed")
    p = run_cli(*args, stdin=stdin, cwd=str(HERE))
    assert p.returncode == code, p.stderr
    assert message in p.stderr, p.stderr
    assert "Traceback" not in p.stderr, p.stderr
    assert p.stdout == "", p.stdout


def test_warp_keeps_standard_output_clean():
    pytest.importorskip("warp")
    case = quad_case([0.25, 0.25, -1], [0, 0, 1], "interior")
    p = run_cli("warp", "-", stdin=json.dumps(case) + "\n")
    assert p.returncode == 0, p.stderr
    assert len(p.stdout.splitlines()) == 1, p.stdout  # the claim line, no banner
    assert json.loads(p.stdout)["claim"]["hit"] is True


def test_libigl_first_true_reports_what_it_returns_on_a_miss():
    pytest.importorskip("igl")
    case = quad_case([2, 2, -1], [0, 0, 1], "miss")
    (line,) = R.answer_lines(R.RENDERERS["libigl-first"], [json.dumps(case) + "\n"])
    claim = json.loads(line)["claim"]
    (line,) = R.answer_lines(R.RENDERERS["libigl"], [json.dumps(case) + "\n"])
    assert json.loads(line)["claim"] == {"hit": False}
    # libigl 2.6.3: a hit on face 0 at t ~ 6.9e-310 (uninitialised memory);
    # whatever it is, the adapter writes it as libigl gave it.
    if claim["hit"]:
        assert claim["prim"] == 0 and 0 < claim["t"] < 1e-300, claim


def board_renderer():
    for name in ("embree", "libigl", "open3d", "trimesh"):
        if R.RENDERERS[name].missing() is None:
            return name
    pytest.skip("none of embree, libigl, open3d, trimesh is installed")


def test_scoreboard_counts_are_the_manual_pipe(tmp_path):
    name = board_renderer()
    binary = rayproof_bin()
    r = R.RENDERERS[name]
    if r.arith == "f64" and not judge_knows_own_terms(binary):
        pytest.skip("the judge binary predates --claims-arith")
    mesh = "scenes/bunny.obj"
    out = tmp_path / "board"
    p = subprocess.run([sys.executable, "-m", "rayproof.scoreboard", mesh, "--renderers", name,
                        "--count", "5", "--out", str(out), "--rayproof", binary],
                       capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    board = json.loads((out / "scoreboard.json").read_text())
    (rec,) = board["renderers"]
    assert rec["status"] == "judged", rec
    # By hand: cases | adapter | judge, from the repository's root.
    cases = subprocess.run([binary, "cases", "--mesh", mesh, "--count", "5"], capture_output=True,
                           text=True, cwd=ROOT, check=True).stdout
    claims = run_cli(name, "-", stdin=cases, cwd=str(ROOT))
    assert claims.returncode == 0, claims.stderr
    rows = judge(binary, claims.stdout.splitlines(keepends=True), r.judge_flags(), cwd=ROOT)
    by_hand = {v: sum(1 for row in rows if row.get("verdict") == v) for v in
               ("correct", "false_hit", "false_miss", "wrong_prim")}
    by_hand["errors"] = sum(1 for row in rows if "error" in row)
    got = {k: rec["counts"]["all"][k] for k in by_hand}
    assert got == by_hand
    assert sum(by_hand.values()) == board["cases"] == len(cases.splitlines())
    md = (out / "scoreboard.md").read_text()
    assert f"| {name} |" in md
    assert (out / name / "bunny-failures.png").is_file() or by_hand["correct"] == board["cases"]


def test_scoreboard_usage_errors(tmp_path):
    p = subprocess.run([sys.executable, "-m", "rayproof.scoreboard", "nosuch.obj", "--out", str(tmp_path)],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "no mesh file nosuch.obj" in p.stderr and "Traceback" not in p.stderr
    p = subprocess.run([sys.executable, "-m", "rayproof.scoreboard", str(ROOT / "scenes/bunny.obj"),
                        "--renderers", "nosuch", "--out", str(tmp_path), "--rayproof", rayproof_bin()],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "no renderer named 'nosuch'" in p.stderr, p.stderr

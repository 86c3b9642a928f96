"""judge_all: a batch judged as `rayproof judge` judges a file (rows, the
summary with its groups, holes, per test x class counts and t histogram,
the report files), the conventions as the CLI's flags, and closest_hit
cases on a user's mesh from cases(mesh=...) round-tripped into judge."""
import json
import os
import pathlib
import struct
import subprocess

import pytest

import rayproof

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[2]

A = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
B = [[1, 0, 0], [1, 1, 0], [0, 1, 0]]  # shares the edge (1,0,0)-(0,1,0) with A
THROUGH_EDGE = {"origin": [0.5, 0.5, -1], "dir": [0, 0, 1]}

OCTA_OBJ = """# a closed octahedron, faces wound outward
v 1 0 0
v -1 0 0
v 0 1 0
v 0 -1 0
v 0 0 1
v 0 0 -1
f 1 3 5
f 3 2 5
f 2 4 5
f 4 1 5
f 3 1 6
f 2 3 6
f 4 2 6
f 1 4 6
"""


def f32_next(x, n=1):
    return struct.unpack("f", struct.pack("I", struct.unpack("I", struct.pack("f", x))[0] + n))[0]


def member(triangle, group, claim, cls="pair", ray=THROUGH_EDGE):
    return {"query": "barycentric", "ray": ray, "triangle": triangle, "group": group,
            "class": cls, "claim": claim}


def known_batch():
    """Four groups with known outcomes and three timed claims (0, 1 and 4 ulps)."""
    return [
        # Both triangles at the shared edge missed: the ray goes through the surface.
        member(A, "crack", {"hit": False}), member(B, "crack", {"hit": False}),
        member(A, "single", {"hit": True, "t": 1.0}), member(B, "single", {"hit": False}),
        member(A, "multiple", {"hit": True, "t": f32_next(1.0)}),
        member(B, "multiple", {"hit": True, "t": f32_next(1.0, 4)}),
        # The outer edge of A alone, missed: a silhouette.
        member(A, "graze", {"hit": False}, cls="border", ray={"origin": [0.5, 0, -1], "dir": [0, 0, 1]}),
    ]


def test_a_batch_summary_counts_groups_holes_verdicts_and_t_errors():
    judged = rayproof.judge_all(known_batch(), t_ulps=1)
    s = judged.summary
    assert (s["claims"], s["errors"], s["t_ulps_tolerance"]) == (7, 0, 1)
    assert s["verdicts"] == {"correct": 3, "false_miss": 4}
    assert s["group_totals"] == {"groups": 4, "cracks": 1, "grazes": 1, "holes_other": 0,
                                 "single": 1, "multiple": 1, "misses": 0}
    assert s["groups"] == {
        "crack": {"members": 2, "exact_hits": 2, "claimed_hits": 0, "outcome": "hole", "hole": "crack"},
        "graze": {"members": 1, "exact_hits": 1, "claimed_hits": 0, "outcome": "hole", "hole": "graze"},
    }
    pair, border = s["cells"]["barycentric/pair"], s["cells"]["barycentric/border"]
    assert (pair["claims"], pair["verdicts"]) == (6, {"correct": 3, "false_miss": 3})
    assert (border["claims"], border["verdicts"]) == (1, {"false_miss": 1})
    # t_ulps_hist buckets are T_ULPS_BUCKETS (upper edges) and one open bucket.
    assert rayproof.T_ULPS_BUCKETS == [0, 1, 2, 4, 16, 256, 65536]
    assert pair["t_ulps_hist"] == [1, 1, 0, 1, 0, 0, 0, 0]
    assert (pair["t_within"], pair["t_ulps_max"]) == (2, 4)
    assert judged.failed is True
    assert judged.text.splitlines()[0].startswith("judged 7 claims (0 error rows): 3 correct, 0 false_hit, 4 false_miss")
    assert "groups 4: holes 2 (1 cracks, 1 grazes, 0 other), single 1, multiple 1" in judged.text
    assert "| barycentric | pair | 6 |" in judged.markdown
    assert "`crack`: crack, 2 of 2 members hit exactly" in judged.markdown


def test_the_rows_are_judge_rows_numbered_by_position():
    batch = known_batch()
    judged = rayproof.judge_all(batch, t_ulps=1)
    assert [r["line"] for r in judged.rows] == list(range(1, len(batch) + 1))
    for row, claim in zip(judged.rows, batch):
        one = rayproof.judge(claim, t_ulps=1)
        assert dict(row, line=1) == one
    assert [r["verdict"] for r in judged.rows[4:6]] == ["correct", "correct"]
    assert [r["within"] for r in judged.rows[4:6]] == [True, False]
    assert rayproof.judge_all(batch, keep_rows=False).rows is None
    assert rayproof.judge_all(iter(batch)).summary == rayproof.judge_all(batch).summary


def test_an_all_correct_batch_has_not_failed_and_an_empty_one_counts_nothing():
    judged = rayproof.judge_all([member(A, "g", {"hit": True, "t": 1.0}), member(B, "g", {"hit": True, "t": 1.0})])
    assert not judged.failed and judged.summary["verdicts"] == {"correct": 2}
    empty = rayproof.judge_all([])
    assert (empty.summary["claims"], empty.summary["errors"], empty.failed, empty.rows) == (0, 0, False, [])


def test_unreadable_claims_are_error_rows_and_the_batch_goes_on():
    good = member(A, "g", {"hit": True, "t": 1.0})
    batch = [good, member(A, "g", {"hit": True, "t": 0.1}),  # 0.1 is no f32 value
             "", "# a comment line", '{"query": "barycentric"}', 42, dict(good, claim={"hitt": True})]
    judged = rayproof.judge_all(batch)
    rows = judged.rows
    assert [r["line"] for r in rows] == [1, 2, 5, 6, 7]  # blank and comment lines skipped
    assert rows[0]["verdict"] == "correct"
    assert "claim.t = 0.1 is not an f32 value" in rows[1]["error"]
    assert "missing field" in rows[2]["error"]
    assert "a case is a dict or a JSON line str, not a int" in rows[3]["error"]
    assert "claim.hitt" in rows[4]["error"]
    assert (judged.summary["claims"], judged.summary["errors"], judged.failed) == (1, 4, True)
    with pytest.raises(TypeError, match="iterable of claims"):
        rayproof.judge_all(good)
    with pytest.raises(TypeError, match="iterable of claims"):
        rayproof.judge_all(json.dumps(good))


def test_a_claim_file_is_judged_line_by_line(tmp_path):
    path = tmp_path / "claims.jsonl"
    path.write_text("# claims\n" + "\n".join(rayproof.to_line(c) for c in known_batch()) + "\n\n")
    with open(path) as f:
        from_file = rayproof.judge_all(f, t_ulps=1)
    assert from_file.summary == rayproof.judge_all(known_batch(), t_ulps=1).summary
    assert from_file.rows[0]["line"] == 2  # the file's own line numbers


def rayproof_binary():
    """The CLI: $RAYPROOF_BIN (CI sets it, so it must exist), else a built one."""
    if "RAYPROOF_BIN" in os.environ:
        return os.environ["RAYPROOF_BIN"]
    for profile in ("release", "debug"):
        p = ROOT / "target" / profile / "rayproof"
        if p.exists():
            return str(p)
    pytest.skip("no rayproof binary: set RAYPROOF_BIN or cargo build")


def test_the_report_files_are_the_ones_rayproof_judge_writes(tmp_path):
    judged = rayproof.judge_all(known_batch(), t_ulps=1, report_dir=tmp_path / "py" / "report")
    written = tmp_path / "py" / "report"
    assert json.loads((written / "report.json").read_text()) == judged.summary
    assert (written / "report.md").read_text() == judged.markdown
    again = tmp_path / "again"
    judged.write_report(again)
    assert (again / "report.json").read_bytes() == (written / "report.json").read_bytes()
    # The CLI, on the same claims, writes the same bytes and prints the same summary.
    claims = tmp_path / "claims.jsonl"
    claims.write_text("".join(rayproof.to_line(c) + "\n" for c in known_batch()))
    cli = subprocess.run([rayproof_binary(), "judge", "--t-ulps", "1", "--report", str(tmp_path / "cli"), str(claims)],
                         capture_output=True, text=True)
    assert cli.returncode == 1  # a verdict is not correct
    for name in ("report.json", "report.md"):
        assert (tmp_path / "cli" / name).read_bytes() == (written / name).read_bytes(), name
    assert judged.text in cli.stderr
    assert [json.loads(line) for line in cli.stdout.splitlines()] == json.loads(json.dumps(judged.rows))
    with pytest.raises(OSError):
        judged.write_report(claims / "inside_a_file")


def test_conventions_apply_to_the_cases_that_state_none():
    # The ray meets the triangle's back face (D . n > 0).
    back = {"query": "barycentric", "ray": {"origin": [0.25, 0.25, -1], "dir": [0, 0, 1]}, "triangle": A}
    assert rayproof.exact(back)["exact"]["hit"] is True
    assert rayproof.exact(back, cull="back")["exact"]["hit"] is False
    assert rayproof.exact(dict(back, cull="none"), cull="back")["exact"]["hit"] is True  # its own wins
    assert rayproof.judge(dict(back, claim={"hit": False}), cull="back")["verdict"] == "correct"
    judged = rayproof.judge_all([dict(back, claim={"hit": False})] * 2, cull="back")
    assert judged.summary["verdicts"] == {"correct": 2}
    at_tmin = dict(back, tmin=1)
    assert rayproof.exact(at_tmin)["exact"]["hit"] is True
    assert rayproof.exact(at_tmin, tmin_open=True)["exact"]["hit"] is False
    on_edge = {"query": "crossing", "point": [1, 0.5], "polygon": [[0, 0], [1, 0], [1, 1], [0, 1]]}
    assert rayproof.exact(on_edge)["exact"]["hit"] != rayproof.exact(on_edge, tie="right_up")["exact"]["hit"]
    assert json.loads(rayproof.check_json(back, cull="back"))["exact"]["hit"] is False
    assert json.loads(rayproof.judge_json(dict(back, claim={"hit": True}), cull="back"))["verdict"] == "false_hit"
    with pytest.raises(ValueError, match='tie is "left_down" or "right_up"'):
        rayproof.exact(back, tie="up")


def test_cases_write_the_conventions_into_the_cases_they_apply_to():
    written = rayproof.cases(tests="barycentric,slab,crossing", classes="random", count=1,
                             cull="back", tie="right_up", tmin_open=True)
    by_test = {c["query"]: c for c in written}
    assert (by_test["barycentric"]["cull"], by_test["barycentric"]["tmin_open"]) == ("back", True)
    assert "tie" not in by_test["barycentric"]
    assert by_test["slab"]["tmin_open"] is True and "cull" not in by_test["slab"]
    assert by_test["crossing"]["tie"] == "right_up" and "tmin_open" not in by_test["crossing"]
    args = ["--tests", "barycentric,slab,crossing", "--classes", "random", "--count", "1",
            "--cull", "back", "--tie", "right_up", "--tmin-open"]
    cli = subprocess.run([rayproof_binary(), "cases", *args], capture_output=True, text=True, check=True)
    assert rayproof.cases(tests="barycentric,slab,crossing", classes="random", count=1, cull="back",
                          tie="right_up", tmin_open=True, lines=True) == cli.stdout.splitlines()


def claim_of(scene, case):
    """What a renderer that is exactly right claims for a closest_hit case."""
    hit = scene.closest_hit(case["ray"]["origin"], case["ray"]["dir"], case.get("tmin"), case.get("tmax"),
                            cull=case.get("cull", "none"), tmin_open=case.get("tmin_open", False))
    if not hit["hit"]:
        return {"hit": False}
    return {"hit": True, "prim": hit["prims"][-1], "t": hit["t_nearest"]}


def test_mesh_cases_round_trip_into_judge(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    pathlib.Path("octa.obj").write_text(OCTA_OBJ)
    lines = rayproof.cases(mesh="octa.obj", count=4, lines=True)
    cases = rayproof.cases(mesh="octa.obj", count=4)
    classes = {"mesh_edge", "mesh_vertex", "silhouette", "near_parallel", "spawn", "random"}
    assert {c["class"] for c in cases} == classes and len(cases) == len(lines) == 24
    scene = rayproof.Scene.from_obj("octa.obj")
    for line, case in zip(lines, cases):
        assert case["query"] == "closest_hit" and case["mesh"] == "octa.obj"
        assert case["mesh_sha256"] == scene.sha256
        assert rayproof.to_line(case) == line  # the dict goes back out as its line
    # The exact answers as claims: every one correct, t within 0 ulps.
    right = rayproof.judge_all([dict(c, claim=claim_of(scene, c)) for c in cases])
    assert right.summary["verdicts"] == {"correct": 24} and not right.failed
    assert all(row["exact"] == scene.closest_hit(c["ray"]["origin"], c["ray"]["dir"], c.get("tmin"), c.get("tmax"))
               for row, c in zip(right.rows, cases))
    # A renderer that misses everything: each false miss is a crack or a graze.
    blind = rayproof.judge_all([dict(c, claim={"hit": False}) for c in cases])
    for key, cell in blind.summary["cells"].items():
        assert key.startswith("closest_hit/")
        assert cell["cracks"] + cell["grazes"] == cell["verdicts"].get("false_miss", 0)
    assert sum(c["cracks"] for c in blind.summary["cells"].values()) > 0
    assert sum(c["grazes"] for c in blind.summary["cells"].values()) > 0
    # A claimed prim that is not at the closest t is a wrong prim: a
    # `neighbour` when the ray does not meet it and it shares a vertex with
    # a closest triangle, else `farther` (met beyond) or `missed`.
    hit = next(c for c in cases if claim_of(scene, c)["hit"])
    closest = scene.closest_hit(hit["ray"]["origin"], hit["ray"]["dir"])["prims"]
    near = set().union(*(set(scene.triangles[q]) for q in closest))
    seen = set()
    for p in (p for p in range(8) if p not in closest):
        row = rayproof.judge(dict(hit, claim=dict(claim_of(scene, hit), prim=p)))
        assert row["verdict"] == "wrong_prim"
        if set(scene.triangles[p]) & near:
            assert row["prim_is"] in ("farther", "neighbour"), (p, row)
        else:
            assert row["prim_is"] in ("farther", "missed"), (p, row)
        seen.add(row["prim_is"])
    assert "neighbour" in seen, seen
    # The CLI writes the same lines.
    cli = subprocess.run([rayproof_binary(), "cases", "--mesh", "octa.obj", "--count", "4"],
                         capture_output=True, text=True, check=True)
    assert cli.stdout.splitlines() == lines


def test_mesh_cases_are_judged_from_another_folder_with_base(tmp_path):
    (tmp_path / "octa.obj").write_text(OCTA_OBJ)
    cases = rayproof.cases(mesh=tmp_path / "octa.obj", classes="mesh_edge", count=2)
    relative = [dict(c, mesh="octa.obj", claim={"hit": False}) for c in cases]
    with pytest.raises(ValueError, match="octa.obj"):
        rayproof.judge(relative[0])  # not in the current folder
    judged = rayproof.judge_all(relative, base=tmp_path)
    assert judged.summary["errors"] == 0 and judged.summary["claims"] == len(cases) == 2


def test_mesh_cases_refuse_what_does_not_apply(tmp_path):
    (tmp_path / "octa.obj").write_text(OCTA_OBJ)
    mesh = tmp_path / "octa.obj"
    with pytest.raises(ValueError, match="mesh= writes closest_hit cases"):
        rayproof.cases(mesh=mesh, tests="barycentric")
    assert len(rayproof.cases(mesh=mesh, tests="closest_hit", classes="random", count=1)) == 1
    with pytest.raises(ValueError, match="f32"):
        rayproof.cases(mesh=mesh, arith="f64")
    with pytest.raises(ValueError, match="no class \"edge\""):
        rayproof.cases(mesh=mesh, classes="edge")
    with pytest.raises(ValueError, match="missing.obj"):
        rayproof.cases(mesh=tmp_path / "missing.obj")
    with pytest.raises(ValueError, match='cull is "none" or "back"'):
        rayproof.cases(tests="barycentric", cull="both")

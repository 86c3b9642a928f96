"""The Python module `rayproof`: known answers, exact numbers both ways,
the same cases as the CLI, and a pure-Python Möller–Trumbore judged on
f64 hard cases (examples/judge_mt.py, the README's example)."""
import importlib.util
import json
import math
import os
import pathlib
import struct
import subprocess
import sys

import pytest

import rayproof

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[2]


def f32(x):
    """The f32 nearest to the float x, as a Python float."""
    return struct.unpack("f", struct.pack("f", x))[0]


def triangle_case(origin, direction=(0, 0, 1), **extra):
    return {
        "query": "barycentric",
        "ray": {"origin": list(origin), "dir": list(direction)},
        "triangle": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
        **extra,
    }


def test_a_ray_through_the_interior_hits_at_t_one():
    row = rayproof.exact(triangle_case([0.25, 0.5, -1]))
    e = row["exact"]
    assert e["hit"] is True
    assert e["t"] == "1/1"
    assert e["t_f32"] == 1.0 and isinstance(e["t_f32"], float)
    assert e["location"] == "interior"
    assert e["front_face"] is False  # D . n > 0 with n = +z
    assert row["line"] == 1 and row["query"] == "barycentric"


def test_rays_through_an_edge_and_a_vertex_are_located():
    assert rayproof.exact(triangle_case([0.5, 0, -1]))["exact"]["location"] == "edge"
    assert rayproof.exact(triangle_case([0.5, 0.5, -1]))["exact"]["location"] == "edge"
    assert rayproof.exact(triangle_case([0, 1, -1]))["exact"]["location"] == "vertex"
    miss = rayproof.exact(triangle_case([0, 0, -1], [1, 0, 0]))["exact"]
    assert miss["hit"] is False and miss["t"] is None and miss["location"] == "parallel"


def test_a_dict_and_its_json_line_give_the_same_row():
    case = triangle_case([0.25, 0.5, -1], cull="back")
    line = json.dumps(case)
    assert rayproof.exact(case) == rayproof.exact(line)
    assert json.loads(rayproof.check_json(case)) == json.loads(rayproof.check_json(line))
    assert rayproof.exact(case)["exact"]["hit"] is False  # culled: the back face


def test_an_f32_case_refuses_a_float_that_is_no_f32_value():
    with pytest.raises(ValueError, match=r"ray\.origin\[0\] = 0\.1 is not an f32 value"):
        rayproof.exact(triangle_case([0.1, 0.5, -1]))
    # Rounded once to f32, by the caller or by the reader of the line text:
    by_struct = rayproof.exact(triangle_case([f32(0.1), 0.5, -1]))
    by_text = rayproof.exact('{"query": "barycentric", "ray": {"origin": [0.1, 0.5, -1], "dir": [0, 0, 1]},'
                             ' "triangle": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}')
    assert by_struct == by_text
    # An f64 case takes the float as it is.
    assert rayproof.exact(triangle_case([0.1, 0.5, -1], arith="f64"))["exact"]["hit"] is True


def test_t_comes_back_exactly_in_the_precision_of_the_case():
    # From z = -1 to the plane z = 0.1: t = 1 + 0.1 exactly, then rounded once.
    tri = [[0, 0, 0.1], [1, 0, 0.1], [0, 1, 0.1]]
    f64_row = rayproof.exact({"query": "barycentric", "arith": "f64", "triangle": tri,
                              "ray": {"origin": [0.25, 0.25, -1], "dir": [0, 0, 1]}})
    assert f64_row["exact"]["t_nearest"] == 1.1
    z = f32(0.1)
    f32_row = rayproof.exact({"query": "barycentric", "triangle": [[0, 0, z], [1, 0, z], [0, 1, z]],
                              "ray": {"origin": [0.25, 0.25, -1], "dir": [0, 0, 1]}})
    t = f32_row["exact"]["t_f32"]
    assert t == f32(1 + z) and t != 1.1  # the f32 value itself, not the f64 nearest its decimal
    assert f32_row["f32"]["t"] == f32(f32_row["f32"]["t"])


def test_to_line_writes_each_float_exactly_and_keeps_negative_zero():
    line = json.loads(rayproof.to_line(triangle_case([-0.0, f32(0.1), 16777217])))
    assert rayproof.to_line(triangle_case([-0.0, 0.5, 1])).startswith(
        '{"query":"barycentric","ray":{"origin":[-0,0.5,1]')
    assert line["ray"]["origin"][1] == 0.1  # the shortest decimal of the f32
    f64_line = rayproof.to_line(triangle_case([-0.0, 0.1, 1e300], arith="f64"))
    assert '"origin":[-0.0,0.1,1e+300]' in f64_line or '"origin":[-0.0,0.1,1e300]' in f64_line
    nan = json.loads(rayproof.check_json(triangle_case([math.nan, 0, 0])))
    assert "ray.origin[0]" in nan["error"] and "NaN" in nan["error"]


def test_a_claimed_t_exit_is_in_the_case_precision_too():
    # claim.t and claim.t_exit are read in the case's precision (rayproof::rows).
    slab = {"query": "slab", "ray": {"origin": [0, 0, 0], "dir": [1, 0, 0]},
            "box": {"min": [1, -1, -1], "max": [2, 1, 1]}}
    with pytest.raises(ValueError, match=r"claim\.t_exit = 0\.1 is not an f32 value"):
        rayproof.to_line(dict(slab, claim={"hit": True, "t": 1.0, "t_exit": 0.1}))
    line = rayproof.to_line(dict(slab, claim={"hit": True, "t": 1.0, "t_exit": f32(0.1)}))
    assert line.endswith('"claim":{"hit":true,"t":1,"t_exit":0.1}}')
    f64_line = rayproof.to_line(dict(slab, arith="f64", claim={"hit": True, "t": 1.0, "t_exit": 0.1}))
    assert f64_line.endswith('"claim":{"hit":true,"t":1.0,"t_exit":0.1}}')


def test_bad_input_raises_with_the_error_rows_message():
    with pytest.raises(ValueError, match="missing field `triangle`"):
        rayproof.exact({"query": "barycentric", "ray": {"origin": [0, 0, 0], "dir": [0, 0, 1]}})
    assert "missing field" in json.loads(rayproof.check_json('{"query": "barycentric"}'))["error"]
    with pytest.raises(TypeError):
        rayproof.exact(42)
    with pytest.raises(TypeError, match="keys must be str"):
        rayproof.exact({1: 2})
    with pytest.raises(ValueError, match="claim.hitt"):
        rayproof.judge(dict(triangle_case([0.25, 0.5, -1]), claim={"hitt": True}))
    row = json.loads(rayproof.judge_json(dict(triangle_case([0.25, 0.5, -1]), claim={"hitt": True})))
    assert row["line"] == 1 and "claim.hitt" in row["error"]
    with pytest.raises(ValueError, match="unknown test"):
        rayproof.cases(tests="slabb")
    with pytest.raises(ValueError, match="arith"):
        rayproof.cases(arith="f16")


def test_judge_measures_t_in_ulps_of_the_case_precision():
    case = triangle_case([0.25, 0.5, -1], arith="f64")
    one_up = math.nextafter(1.0, 2.0)
    row = rayproof.judge(dict(case, claim={"hit": True, "t": one_up}))
    assert (row["verdict"], row["t_ulps"], row["within"]) == ("correct", 1, False)
    assert rayproof.judge(dict(case, claim={"hit": True, "t": one_up}), t_ulps=1)["within"] is True
    assert rayproof.judge(dict(case, claim={"hit": False}))["verdict"] == "false_miss"
    f32_case = triangle_case([0.25, 0.5, -1])
    f32_one_up = struct.unpack("f", struct.pack("I", 0x3F800001))[0]  # 1 + 2**-23
    row = rayproof.judge(dict(f32_case, claim={"hit": True, "t": f32_one_up}))
    assert row["t_ulps"] == 1 and row["exact"]["t_nearest"] == 1.0
    with pytest.raises(ValueError, match="claim.t = .* is not an f32 value"):
        rayproof.judge(dict(f32_case, claim={"hit": True, "t": one_up}))


def rayproof_binary():
    """The CLI: $RAYPROOF_BIN (CI sets it, so it must exist), else a built one."""
    if "RAYPROOF_BIN" in os.environ:
        return os.environ["RAYPROOF_BIN"]
    for profile in ("release", "debug"):
        p = ROOT / "target" / profile / "rayproof"
        if p.exists():
            return str(p)
    pytest.skip("no rayproof binary: set RAYPROOF_BIN or cargo build")


@pytest.mark.parametrize("arith", ["f32", "f64"])
def test_cases_are_the_lines_rayproof_cases_writes(arith):
    args = ["--tests", "barycentric,slab,winding", "--count", "3", "--seed", "7", "--arith", arith]
    cli = subprocess.run([rayproof_binary(), "cases", *args], capture_output=True, text=True, check=True)
    mine = rayproof.cases(tests=["barycentric", "slab", "winding"], count=3, seed=7, arith=arith, lines=True)
    assert mine == cli.stdout.splitlines()
    assert len(mine) > 50


@pytest.mark.parametrize("arith", ["f32", "f64"])
def test_case_dicts_hold_the_exact_values_of_their_lines(arith):
    lines = rayproof.cases(tests="barycentric,slab,crossing,ray_polygon", count=2, arith=arith, lines=True)
    dicts = rayproof.cases(tests="barycentric,slab,crossing,ray_polygon", count=2, arith=arith)
    assert len(lines) == len(dicts) > 0
    for line, case in zip(lines, dicts):
        # The dict goes back out as the very line it came from.
        assert rayproof.to_line(case) == line
        assert rayproof.exact(case) == rayproof.exact(line)
        coordinates = list(numbers({k: v for k, v in case.items() if k in ("ray", "box", "point", "polygon", "triangle")}))
        assert coordinates and all(isinstance(x, float) for x in coordinates)
        if arith == "f32":
            assert all(f32(x) == x for x in coordinates)


def numbers(v):
    """Every number in a nest of dicts and lists."""
    if isinstance(v, dict):
        for x in v.values():
            yield from numbers(x)
    elif isinstance(v, list):
        for x in v:
            yield from numbers(x)
    elif isinstance(v, (int, float)) and not isinstance(v, bool):
        yield v


def load_example():
    spec = importlib.util.spec_from_file_location("judge_mt", HERE.parent / "examples" / "judge_mt.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_moller_trumbore_in_python_is_judged_on_f64_hard_cases():
    mt = load_example()
    cases = rayproof.cases(tests="barycentric", count=20, arith="f64")
    judged = rayproof.judge_all(mt.claims(cases))
    summary = judged.summary
    # Every case is judged: the rug-free module decides every f64 case.
    assert summary["errors"] == 0, [r for r in judged.rows if "error" in r][:1]
    assert summary["claims"] == len(cases) > 400
    cells = summary["cells"]
    assert {"barycentric/" + c for c in ("mesh_edge", "vertex", "huge_tiny_f64", "near_boundary_f64")} <= set(cells)
    assert set(summary["verdicts"]) <= {"correct", "false_hit", "false_miss"}
    assert summary["verdicts"]["correct"] > 0.9 * len(cases)
    # Its EPSILON takes tiny triangles' rays for parallel ones: false misses.
    misses = lambda c: cells["barycentric/" + c]["verdicts"].get("false_miss", 0)
    assert misses("huge_tiny_f64") + misses("huge_tiny") > 0
    # Every group (the triangles of one ray, in mesh_edge and mesh_fan) is censused.
    assert summary["group_totals"]["groups"] == len({c["group"] for c in cases if "group" in c}) > 0


def test_the_readme_shows_the_quickstart_the_tests_run():
    readme = (HERE.parent / "README.md").read_text()
    example = HERE.parent / "examples" / "quickstart.py"
    assert "```python\n" + example.read_text() + "```" in readme
    out = subprocess.run([sys.executable, str(example)], capture_output=True, text=True, check=True).stdout
    assert out.splitlines() == ["True 1.0 edge", "false_miss", "2 barycentric/mesh_edge/0", "1 True",
                                "[0, 1] 1/1 edge"]


def test_an_f32_moller_trumbore_closest_hit_over_the_bunny_is_judged_as_the_readme_says():
    spec = importlib.util.spec_from_file_location("closest_hit", HERE.parent / "examples" / "closest_hit.py")
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    judged = example.judge_mesh(example.MESH)
    summary = judged.summary
    assert summary["errors"] == 0 and summary["claims"] == 24
    assert {k.split("/")[1] for k in summary["cells"]} == {
        "mesh_edge", "mesh_vertex", "silhouette", "near_parallel", "spawn", "random"}
    # The f32 renderer is wrong somewhere on these rays, and right on most.
    assert summary["verdicts"]["correct"] >= 12 and judged.failed
    # As the README says: the neighbour across a shared edge or vertex (4),
    # or once a triangle behind the surface.
    wrong = [row["prim_is"] for row in judged.rows if row["verdict"] == "wrong_prim"]
    assert sorted(wrong) == ["farther"] + ["neighbour"] * 4
    readme = " ".join((HERE.parent / "README.md").read_text().split())
    assert judged.text.splitlines()[0] in readme

"""rayproof.trial: a renderer author's own function judged, as a snapshot
test (examples/snapshot_mt.py against tests/snapshots/snapshot_mt.json),
and each trial function on its own test's cases.

RAYPROOF_UPDATE_SNAPSHOTS=1 python -m pytest bindings/python/tests/test_trial.py
rewrites the snapshot.
"""
import importlib.util
import json
import math
import os
import pathlib

import rayproof
import rayproof.trial as trial

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[2]
SNAPSHOT = HERE / "snapshots" / "snapshot_mt.json"


def example():
    spec = importlib.util.spec_from_file_location("snapshot_mt", HERE.parent / "examples" / "snapshot_mt.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_scorecard_of_moller_trumbore_is_its_snapshot():
    card = example().scorecard()
    if os.environ.get("RAYPROOF_UPDATE_SNAPSHOTS") == "1":
        SNAPSHOT.parent.mkdir(exist_ok=True)
        SNAPSHOT.write_text(json.dumps(card, indent=2) + "\n")
    assert card == json.loads(SNAPSHOT.read_text())
    assert card["claims"] == 400 and card["errors"] == 0
    # Exact on rays through a triangle's own vertices and edges.
    assert card["classes"]["vertex"]["verdicts"] == {"correct": 100}
    assert card["classes"]["edge"]["verdicts"] == {"correct": 100}


def test_the_one_character_regression_changes_the_snapshot_in_the_vertex_and_edge_classes():
    ex = example()
    good, bad = ex.scorecard(), ex.scorecard(regressed=True)
    assert bad != good
    moved = sorted(k for k in good["classes"] if good["classes"][k] != bad["classes"][k])
    assert "vertex" in moved and "edge" in moved and "random" not in moved, moved
    assert bad["verdicts"].get("false_miss", 0) > good["verdicts"].get("false_miss", 0)
    # Each failure's line judges again to its verdict.
    for f in bad["failures"]:
        assert rayproof.judge_json(f["line"]) and json.loads(rayproof.judge_json(f["line"]))["verdict"] == f["verdict"]


def test_the_python_scorecard_counts_as_judge_all_does():
    card = trial.aabb(lambda ray, lo, hi: None, classes=["random", "face"], count=10)
    assert card["test"] == "slab"
    assert sorted(card["classes"]) == ["face", "random"]
    assert sum(c["claims"] for c in card["classes"].values()) == card["claims"] == 20
    assert sum(card["verdicts"].values()) == card["claims"]
    assert card["failures_total"] == card["claims"] - card["verdicts"].get("correct", 0)
    assert all(f["verdict"] in ("false_miss",) for f in card["failures"])
    # The same trial twice: the same card.
    assert card == trial.aabb(lambda ray, lo, hi: None, classes=["random", "face"], count=10)


def test_every_trial_function_answers_its_own_cases_and_a_bad_t_is_an_error(monkeypatch):
    nan = trial.sphere(lambda ray, c, r: math.nan, classes=["random"], count=4)
    assert nan["errors"] == 4 and nan["failures_total"] == 4
    assert all(f["verdict"] == "error" for f in nan["failures"])
    inside = trial.point_in_polygon(lambda p, poly: True, classes=["convex"], count=10)
    assert inside["test"] == "crossing" and inside["claims"] == 10
    wind = trial.winding_number(lambda p, poly: 0, classes=["star"], count=5)
    assert wind["test"] == "winding" and wind["failures_total"] > 0
    # A closest hit over a mesh file: the exact answers as the function's
    # are all correct.
    monkeypatch.chdir(ROOT)
    scene = rayproof.Scene.from_obj("scenes/bunny.obj")

    def exact(ray):
        hit = scene.closest_hit(list(ray.origin), list(ray.dir), ray.tmin, ray.tmax)
        return (hit["prims"][0], hit["t_nearest"]) if hit["hit"] else None

    card = trial.closest_hit("scenes/bunny.obj", exact, count=3)
    assert card["test"] == "closest_hit" and card["claims"] == 18
    assert card["verdicts"] == {"correct": 18}, card["failures"]

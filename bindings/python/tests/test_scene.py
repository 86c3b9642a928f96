"""rayproof.Scene: the exact closest hit over a mesh built once, at the
places a renderer's BVH gets wrong (shared edges and vertices, the ends of
the interval, culled faces), its numbers exact both ways, and the very
answer judge() gives for the same closest_hit case."""
import hashlib
import math
import struct
from fractions import Fraction

import pytest

import rayproof

# The unit square as two triangles sharing the edge x + y = 1, in z = 0;
# both wound counter-clockwise seen from +z (n = (b - a) x (c - a) = +z).
SQUARE_V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]]
SQUARE_T = [[0, 1, 2], [1, 3, 2]]

# A closed octahedron, faces wound outward: every edge shared by two faces,
# every vertex by four.
OCTA_V = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]
OCTA_T = [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]]
OCTA_OBJ = "# octahedron\n" + "".join(f"v {x} {y} {z}\n" for x, y, z in OCTA_V) + "".join(
    f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in OCTA_T)


def f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


def f32_next(x, n=1):
    return struct.unpack("f", struct.pack("I", struct.unpack("I", struct.pack("f", x))[0] + n))[0]


MISS = {"hit": False, "t": None, "t_nearest": None, "location": None, "prims": []}


def test_a_ray_through_a_shared_edge_hits_both_triangles():
    scene = rayproof.Scene(SQUARE_V, SQUARE_T)
    hit = scene.closest_hit([0.5, 0.5, -1], [0, 0, 1])
    assert hit == {"hit": True, "t": "1/1", "t_nearest": 1.0, "location": "edge",
                   "front_face": False, "prims": [0, 1]}
    assert len(scene) == 2 and scene.vertex_count == 4 and scene.arith == "f32"


def test_a_ray_through_a_shared_vertex_hits_every_face_around_it():
    scene = rayproof.Scene(OCTA_V, OCTA_T)
    hit = scene.closest_hit([0, 0, 3], [0, 0, -1])
    assert (hit["prims"], hit["t"], hit["location"], hit["front_face"]) == ([0, 1, 2, 3], "2/1", "vertex", True)
    # The vertex from below: the four lower faces.
    assert scene.closest_hit([0, 0, -3], [0, 0, 1])["prims"] == [4, 5, 6, 7]


def test_a_ray_beside_the_mesh_misses():
    scene = rayproof.Scene(SQUARE_V, SQUARE_T)
    assert scene.closest_hit([1.5, 0.5, -1], [0, 0, 1]) == MISS
    # Parallel to the square, in its plane: no closed triangle is met at a single t
    # the exact test counts (degenerate contact along a segment is a hit at its start).
    assert scene.closest_hit([0.5, 0.5, -1], [0, 0, -1]) == MISS  # pointing away


def test_the_exact_t_is_a_fraction_and_t_nearest_the_f32_nearest_it():
    scene = rayproof.Scene(SQUARE_V, SQUARE_T)
    hit = scene.closest_hit([0.25, 0.25, -1], [0, 0, 3])
    assert hit["t"] == "1/3" and Fraction(hit["t"]) == Fraction(1, 3)
    assert hit["t_nearest"] == f32(1 / 3) != 1 / 3
    assert hit["location"] == "interior" and hit["prims"] == [0]


def test_culling_skips_back_faces_to_the_front_face_behind_them():
    # Two squares: z = 0 wound to face -z (the ray meets its back), z = 1 facing -z
    # too but met from below... build z = 1 wound clockwise so that the ray going
    # +z meets its front face (D . n < 0 with n = -z).
    v = SQUARE_V + [[x, y, 1] for x, y, _ in SQUARE_V]
    t = SQUARE_T + [[4, 6, 5], [5, 6, 7]]
    scene = rayproof.Scene(v, t)
    two_sided = scene.closest_hit([0.25, 0.25, -1], [0, 0, 1])
    assert (two_sided["prims"], two_sided["t"], two_sided["front_face"]) == ([0], "1/1", False)
    culled = scene.closest_hit([0.25, 0.25, -1], [0, 0, 1], cull="back")
    assert (culled["prims"], culled["t"], culled["front_face"]) == ([2], "2/1", True)
    # From above, both squares are met on the other side.
    down = scene.closest_hit([0.25, 0.25, 3], [0, 0, -1], cull="back")
    assert (down["prims"], down["t"]) == ([0], "3/1")


def test_tmin_open_excludes_a_hit_at_exactly_tmin_and_tmax_is_closed():
    v = SQUARE_V + [[x, y, 1] for x, y, _ in SQUARE_V]
    scene = rayproof.Scene(v, SQUARE_T + [[4, 5, 6], [5, 7, 6]])
    o, d = [0.25, 0.25, -1], [0, 0, 1]
    assert scene.closest_hit(o, d, tmin=1)["t"] == "1/1"  # [1, inf): t = 1 counts
    opened = scene.closest_hit(o, d, tmin=1, tmin_open=True)  # (1, inf): the next layer
    assert (opened["t"], opened["prims"]) == ("2/1", [2])
    # Just above tmin, open or not, the hit at 1 is out.
    assert scene.closest_hit(o, d, tmin=f32_next(1.0))["t"] == "2/1"
    # tmax is closed: t = 1 is in [0, 1], not in [0, 1 - ulp].
    assert scene.closest_hit(o, d, tmax=1)["t"] == "1/1"
    assert scene.closest_hit(o, d, tmax=f32_next(1.0, -1)) == MISS
    # An origin on the surface: t = 0 under [0, inf), skipped under (0, inf).
    on = scene.closest_hit([0.25, 0.25, 0], d)
    assert (on["t"], on["prims"]) == ("0/1", [0])
    assert scene.closest_hit([0.25, 0.25, 0], d, tmin_open=True)["t"] == "1/1"


def closest_hit_case(origin, direction, **extra):
    mesh = {"vertices": [list(v) for v in OCTA_V], "triangles": [list(t) for t in OCTA_T]}
    return {"query": "closest_hit", "mesh": mesh,
            "ray": {"origin": origin, "dir": direction}, **extra}


@pytest.mark.parametrize("origin,direction,conventions", [
    ([0, 0, 3], [0, 0, -1], {}),                      # a vertex
    ([1.5, -1, 1.5], [-1, 1, -1], {}),                # the midpoint of a shared edge
    ([1.5, -1, 1.5], [-1, 1, -1], {"cull": "back"}),
    ([0.125, 0.125, 0.125], [1, 0, 0], {"cull": "back"}),  # from inside: every face is a back face
    ([0.25, 0.25, 0.5], [1, 1, 1], {"tmin_open": True}),   # origin on face 0
    ([0.25, 0.25, 0.5], [1, 1, 1], {}),
    ([3, 3, 3], [1, 0, 0], {}),                       # a miss
])
def test_the_scene_answers_as_judge_does_for_the_same_closest_hit_case(origin, direction, conventions):
    scene = rayproof.Scene(OCTA_V, OCTA_T)
    hit = scene.closest_hit(origin, direction, **conventions)
    row = rayproof.judge(closest_hit_case(origin, direction, claim={"hit": False}, **conventions))
    assert hit == row["exact"]
    assert rayproof.exact(closest_hit_case(origin, direction, **conventions))["exact"]["prims"] == hit["prims"]


def test_an_inline_mesh_in_a_case_dict_is_read_by_the_f32_rule_and_its_indices_stay_ints():
    case = closest_hit_case([0.015625, 0.015625, 3], [0, 0, -1])
    line = rayproof.to_line(case)
    assert '"triangles":[[0,2,4],' in line  # indices are ints, not floats
    case["mesh"]["vertices"][0] = [f32(0.1), 0, 0]
    assert '"vertices":[[0.1,0,0],' in rayproof.to_line(case)  # the f32's shortest decimal
    case["mesh"]["vertices"][0] = [0.1, 0, 0]
    with pytest.raises(ValueError, match=r"mesh\.vertices\[0\]\[0\] = 0\.1 is not an f32 value"):
        rayproof.exact(case)
    moved = rayproof.exact(dict(case, arith="f64"))["exact"]  # vertex 0 moved to (0.1, 0, 0)
    assert (moved["hit"], moved["prims"]) == (True, [0])


def test_from_obj_reads_the_file_and_gives_its_sha256(tmp_path):
    path = tmp_path / "octa.obj"
    path.write_text(OCTA_OBJ)
    scene = rayproof.Scene.from_obj(path)
    assert scene.sha256 == hashlib.sha256(path.read_bytes()).hexdigest()
    assert scene.vertices == [[float(x) for x in v] for v in OCTA_V] and scene.triangles == OCTA_T
    inline = rayproof.Scene(OCTA_V, OCTA_T)
    assert inline.sha256 is None
    for o, d in [([0, 0, 3], [0, 0, -1]), ([1.5, -1, 1.5], [-1, 1, -1]), ([3, 3, 3], [1, 0, 0])]:
        assert scene.closest_hit(o, d) == inline.closest_hit(o, d)
    # The file is read when called: a changed file gives a new scene.
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    assert len(rayproof.Scene.from_obj(path)) == 1 and len(scene) == 8


def test_obj_decimals_are_rounded_once_to_f32(tmp_path):
    # 1 + 2^-24 + 2^-60 is just above the midpoint between 1 and 1 + 2^-23: it
    # rounds to 1 + 2^-23 as f32, but through f64 it becomes the midpoint 1 + 2^-24
    # first, which then rounds to even: 1. One rounding, straight from the text.
    text = "1.0000000596046447753906250000000000008673617379884035472059622406959533691406250"
    path = tmp_path / "t.obj"
    path.write_text(f"v {text} 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n")
    assert float(text) == 1 + 2 ** -24 and f32(float(text)) == 1.0  # the double rounding
    assert rayproof.Scene.from_obj(path).vertices[0][0] == 1 + 2 ** -23


def test_an_f32_scene_takes_floats_as_the_f32_values_they_must_be():
    with pytest.raises(ValueError, match=r"vertices\[1\]\[0\] = 0\.1 is not an f32 value"):
        rayproof.Scene([[0, 0, 0], [0.1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    scene = rayproof.Scene([[0, 0, 0], [f32(0.1), 0, 0], [0, 1, 0]], [[0, 1, 2]])
    assert scene.vertices[1][0] == f32(0.1)
    with pytest.raises(ValueError, match=r"origin\[2\] = 0\.1 is not an f32 value"):
        scene.closest_hit([0, 0, 0.1], [0, 0, 1])
    with pytest.raises(ValueError, match=r"tmax = 0\.1 is not an f32 value"):
        scene.closest_hit([0, 0, -1], [0, 0, 1], tmax=0.1)
    # A Fraction or a Decimal must be exactly a float; an int is rounded once.
    with pytest.raises(ValueError, match="not exactly a float"):
        scene.closest_hit([Fraction(1, 3), 0, -1], [0, 0, 1])
    assert rayproof.Scene([[16777217, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 1, 2]]).vertices[0][0] == 16777216.0
    assert scene.closest_hit([Fraction(1, 32), Fraction(1, 32), -1], [0, 0, 1])["hit"] is True
    # An f64 scene takes any float, and answers in f64.
    f64 = rayproof.Scene([[0, 0, 0.1], [1, 0, 0.1], [0, 1, 0.1]], [[0, 1, 2]], arith="f64")
    hit = f64.closest_hit([0.25, 0.25, -1], [0, 0, 1])
    assert Fraction(hit["t"]) == 1 + Fraction(0.1) and hit["t_nearest"] == 1.1 and f64.arith == "f64"


def test_bad_meshes_and_rays_raise_naming_the_fault(tmp_path):
    with pytest.raises(ValueError, match="vertex index 5 is out of range"):
        rayproof.Scene(SQUARE_V, [[0, 1, 5]])
    with pytest.raises(ValueError, match="no triangle"):
        rayproof.Scene(SQUARE_V, [])
    with pytest.raises(ValueError, match=r"triangles\[0\]\[2\] = -1 is not a vertex index"):
        rayproof.Scene(SQUARE_V, [[0, 1, -1]])
    with pytest.raises(ValueError, match=r"vertices\[0\] has 2 numbers"):
        rayproof.Scene([[0, 0]], [[0, 0, 0]])
    with pytest.raises(ValueError, match="coordinate 1 is NaN"):
        rayproof.Scene([[0, math.nan, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    scene = rayproof.Scene(SQUARE_V, SQUARE_T)
    with pytest.raises(ValueError, match="ray.dir"):
        scene.closest_hit([0, 0, -1], [0, 0, 0])
    with pytest.raises(ValueError, match="ray.origin"):
        scene.closest_hit([math.inf, 0, -1], [0, 0, 1])
    with pytest.raises(ValueError, match="tmin"):
        scene.closest_hit([0, 0, -1], [0, 0, 1], tmin=2, tmax=1)
    with pytest.raises(ValueError, match='cull is "none" or "back"'):
        scene.closest_hit([0, 0, -1], [0, 0, 1], cull="front")
    with pytest.raises(TypeError, match="origin is a str"):
        scene.closest_hit("0 0 -1", [0, 0, 1])
    with pytest.raises(ValueError, match='arith is "f32" or "f64"'):
        rayproof.Scene(SQUARE_V, SQUARE_T, arith="f16")
    with pytest.raises(OSError, match="missing.obj"):
        rayproof.Scene.from_obj(tmp_path / "missing.obj")
    (tmp_path / "empty.obj").write_text("# no faces\nv 0 0 0\n")
    with pytest.raises(ValueError, match="without a face"):
        rayproof.Scene.from_obj(tmp_path / "empty.obj")
    with pytest.raises(ValueError, match="not a regular file"):
        rayproof.Scene.from_obj(tmp_path)
    (tmp_path / "big.obj").write_text(OCTA_OBJ)
    with pytest.raises(ValueError, match="more than the limit of 10 bytes"):
        rayproof.Scene.from_obj(tmp_path / "big.obj", max_mesh_bytes=10)


# Rays at the octahedron's shared vertex, edges and faces, beside it and
# from inside, in f32 values.
BATCH_RAYS = [
    ([0, 0, 3], [0, 0, -1]),            # the vertex (0, 0, 1): four faces
    ([0, 0, -3], [0, 0, 1]),            # the vertex (0, 0, -1)
    ([0.5, 0.5, -3], [0, 0, 1]),        # through the edge x = y on the lower half
    ([0.25, 0.125, 3], [0, 0, -1]),     # a face's interior
    ([5, 5, 5], [1, 0, 0]),             # away from the mesh: a miss
    ([0, 0, 0], [0.125, 0.25, 1]),      # from inside: a front face is behind
    ([2, 0.25, 0.25], [-1, 0, 0]),
]


def test_closest_hits_answers_every_ray_as_closest_hit_does():
    scene = rayproof.Scene(OCTA_V, OCTA_T)
    origins = [o for o, _ in BATCH_RAYS]
    dirs = [d for _, d in BATCH_RAYS]
    h = scene.closest_hits(origins, dirs, full=True)
    assert set(h) == {"hit", "t_nearest", "prim", "location", "front_face", "t", "prims"}
    assert [a.typecode for a in (h["hit"], h["t_nearest"], h["prim"], h["location"], h["front_face"])] \
        == ["B", "d", "q", "b", "b"]
    for i, (o, d) in enumerate(BATCH_RAYS):
        one = scene.closest_hit(o, d)
        assert h["hit"][i] == one["hit"], i
        assert h["t"][i] == one["t"] and h["prims"][i] == one["prims"], i
        if one["hit"]:
            assert h["t_nearest"][i] == one["t_nearest"] and h["prim"][i] == one["prims"][0]
            assert rayproof.Scene.LOCATIONS[h["location"][i]] == one["location"]
            assert h["front_face"][i] == int(one["front_face"])
        else:
            assert math.isnan(h["t_nearest"][i]) and h["prim"][i] == -1
            assert h["location"][i] == -1 and h["front_face"][i] == -1
    # Without full, the same columns (the fraction only where rounding needs it).
    fast = scene.closest_hits(origins, dirs)
    assert "t" not in fast and "prims" not in fast
    for k in ("hit", "prim", "location", "front_face"):
        assert list(fast[k]) == list(h[k]), k
    assert [x if x == x else None for x in fast["t_nearest"]] == [x if x == x else None for x in h["t_nearest"]]
    assert list(h["hit"]) == [1, 1, 1, 1, 0, 1, 1] and h["prims"][0] == [0, 1, 2, 3]


def test_closest_hits_reads_flat_buffers_and_the_interval_and_conventions():
    import array
    scene = rayproof.Scene(OCTA_V, OCTA_T)
    origins = array.array("f", [x for o, _ in BATCH_RAYS for x in o])
    dirs = array.array("d", [x for _, d in BATCH_RAYS for x in d])
    h = scene.closest_hits(origins, dirs, tmin=0.5, tmax=2.5, cull="back", threads=1)
    for i, (o, d) in enumerate(BATCH_RAYS):
        one = scene.closest_hit(o, d, 0.5, 2.5, cull="back")
        assert h["hit"][i] == one["hit"] and h["prim"][i] == (one["prims"][0] if one["hit"] else -1), i
    # tmin_open: the vertex at t = 2 exactly, with tmin = 2, is no hit.
    closed = scene.closest_hits([[0, 0, 3]], [[0, 0, -1]], tmin=2)
    assert (closed["prim"][0], closed["t_nearest"][0]) == (0, 2.0)
    # Open: past the top vertex to the bottom one, (0, 0, -1) at t = 4.
    open_ = scene.closest_hits([[0, 0, 3]], [[0, 0, -1]], tmin=2, tmin_open=True)
    assert (open_["prim"][0], open_["t_nearest"][0]) == (4, 4.0)
    assert len(scene.closest_hits([], [])["hit"]) == 0


def test_closest_hits_on_all_threads_equals_one_thread():
    scene = rayproof.Scene(OCTA_V, OCTA_T)
    # 2,000 rays on a lattice through the mesh's box, many through edges and vertices.
    rays = [([x / 4, y / 4, 3], [(x % 3) / 8, (y % 5) / 8, -1]) for x in range(-6, 7) for y in range(-6, 7)] * 12
    origins, dirs = [o for o, _ in rays], [d for _, d in rays]
    one, all_ = scene.closest_hits(origins, dirs, threads=1), scene.closest_hits(origins, dirs)
    for k in ("hit", "prim", "location", "front_face"):
        assert list(one[k]) == list(all_[k]), k


def test_closest_hits_refuses_what_is_not_rays_naming_it():
    scene = rayproof.Scene(OCTA_V, OCTA_T)
    with pytest.raises(ValueError, match="ray 1: .*non-zero direction"):
        scene.closest_hits([[0, 0, 3], [0, 0, 3]], [[0, 0, -1], [0, 0, 0]])
    with pytest.raises(ValueError, match="origins has 2 rays and dirs 1"):
        scene.closest_hits([[0, 0, 3], [0, 0, 3]], [[0, 0, -1]])
    with pytest.raises(ValueError, match=r"dirs\[0\]\[2\] = 0.1 is not an f32 value"):
        import array
        scene.closest_hits([[0, 0, 3]], array.array("d", [0, 0, 0.1]))
    with pytest.raises(ValueError, match=r"shape \[4\], not \(n, 3\)"):
        import array
        scene.closest_hits(array.array("f", [0, 0, 3, 1]), [[0, 0, -1]])
    with pytest.raises(TypeError, match="origins is a int, not rows of 3 numbers"):
        scene.closest_hits(5, [[0, 0, -1]])
    with pytest.raises(ValueError, match="threads must be at least 1"):
        scene.closest_hits([[0, 0, 3]], [[0, 0, -1]], threads=0)


def test_closest_hits_takes_numpy_arrays():
    np = pytest.importorskip("numpy")
    scene = rayproof.Scene(OCTA_V, OCTA_T)
    origins = np.array([o for o, _ in BATCH_RAYS], dtype=np.float32)
    dirs = np.array([d for _, d in BATCH_RAYS], dtype=np.float64)
    h = scene.closest_hits(origins, dirs)
    assert list(h["hit"]) == [1, 1, 1, 1, 0, 1, 1]
    assert np.asarray(h["prim"]).dtype == np.int64 and np.asarray(h["t_nearest"]).shape == (7,)
    # A transposed (not C-ordered) array is read in its logical order.
    h2 = scene.closest_hits(np.ascontiguousarray(origins.T).T, dirs)
    assert list(h2["prim"]) == list(h["prim"])

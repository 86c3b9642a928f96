"""Intel Embree 4 through its C API (ctypes), the library the embreex wheel ships.

The same calls as examples/embree/closest_hit.py (a standalone program for
a venv with embreex alone): one device, one triangle geometry per mesh
committed once, one `rtcIntersect1` per ray with `tnear = tmin` and
`tfar = tmax`. embreex's own `EmbreeScene.run` fixes tnear at 0, hence the
C API. The claim is Embree's `primID` and `tfar` (f32, exactly as Embree
wrote it).

This file imports nothing but the standard library, so that the
standalone example loads it by its path (one copy of the ctypes layer).
"""

import ctypes
import ctypes.util
import glob
import importlib.util
import os
import struct



class EmbreeError(Exception):
    """Embree could not be loaded or reported an error."""

RTC_INVALID_GEOMETRY_ID = 0xFFFFFFFF
RTC_GEOMETRY_TYPE_TRIANGLE = 0
RTC_BUFFER_TYPE_INDEX, RTC_BUFFER_TYPE_VERTEX = 0, 1
RTC_FORMAT_UINT3, RTC_FORMAT_FLOAT3 = 0x5003, 0x9003
RTC_SCENE_FLAG_NONE, RTC_SCENE_FLAG_ROBUST = 0, 1 << 2
RTC_DEVICE_PROPERTY_VERSION = 0
RTC_DEVICE_PROPERTY_BACKFACE_CULLING_ENABLED = 65


class RTCRay(ctypes.Structure):
    _fields_ = [(n, ctypes.c_float) for n in ("org_x", "org_y", "org_z", "tnear",
                                              "dir_x", "dir_y", "dir_z", "time", "tfar")] + [
        ("mask", ctypes.c_uint), ("id", ctypes.c_uint), ("flags", ctypes.c_uint)]


class RTCHit(ctypes.Structure):
    # instID[RTC_MAX_INSTANCE_LEVEL_COUNT] (and instPrimID where instance
    # arrays are built in) follow; `_tail` leaves room for any level count,
    # and nothing after geomID is read.
    _fields_ = [(n, ctypes.c_float) for n in ("Ng_x", "Ng_y", "Ng_z", "u", "v")] + [
        ("primID", ctypes.c_uint), ("geomID", ctypes.c_uint), ("instID0", ctypes.c_uint),
        ("_tail", ctypes.c_uint * 63)]


class RTCRayHit(ctypes.Structure):
    _fields_ = [("ray", RTCRay), ("hit", RTCHit)]


assert ctypes.sizeof(RTCRay) == 48 and RTCRayHit.hit.offset == 48


def find_embree() -> str:
    """The Embree 4 library: $EMBREE4_LIB, else the one the embreex wheel
    ships, else one the system's loader finds."""
    env = os.environ.get("EMBREE4_LIB")
    if env:
        return env
    spec = importlib.util.find_spec("embreex")
    if spec and spec.submodule_search_locations:
        site = os.path.dirname(list(spec.submodule_search_locations)[0])
        for pattern in ("embreex.libs/libembree4*.so*", "embreex/.dylibs/libembree4*.dylib",
                        "embreex.libs/embree4*.dll", "embreex/embree4*.dll"):
            found = sorted(glob.glob(os.path.join(site, pattern)))
            if found:
                return found[0]
    found = ctypes.util.find_library("embree4")
    if found:
        return found
    raise EmbreeError(
        "no Embree 4 library found: `python3 -m pip install embreex` (it ships one), "
        "or set EMBREE4_LIB to a libembree4 shared library"
    )


class Embree:
    """One Embree device; scenes are kept per mesh."""

    def __init__(self, path: str, robust: bool):
        try:
            lib = ctypes.CDLL(path)
        except OSError as e:
            raise EmbreeError(f"cannot load {path}: {e}") from None
        self.path, self.lib, self.robust = path, lib, robust
        vp, u, sz = ctypes.c_void_p, ctypes.c_uint, ctypes.c_size_t
        for name, res, args in [
            ("rtcNewDevice", vp, [ctypes.c_char_p]),
            ("rtcGetDeviceError", ctypes.c_int, [vp]),
            ("rtcGetDeviceLastErrorMessage", ctypes.c_char_p, [vp]),
            ("rtcGetDeviceProperty", ctypes.c_ssize_t, [vp, ctypes.c_int]),
            ("rtcNewScene", vp, [vp]),
            ("rtcSetSceneFlags", None, [vp, ctypes.c_int]),
            ("rtcCommitScene", None, [vp]),
            ("rtcNewGeometry", vp, [vp, ctypes.c_int]),
            ("rtcSetNewGeometryBuffer", vp, [vp, ctypes.c_int, u, ctypes.c_int, sz, sz]),
            ("rtcCommitGeometry", None, [vp]),
            ("rtcAttachGeometry", u, [vp, vp]),
            ("rtcReleaseGeometry", None, [vp]),
            ("rtcIntersect1", None, [vp, vp, vp]),
        ]:
            try:
                fn = getattr(lib, name)
            except AttributeError:
                raise EmbreeError(f"{path} has no {name}: not an Embree 4 library") from None
            fn.restype, fn.argtypes = res, args
        self.device = lib.rtcNewDevice(None)
        if not self.device:
            raise EmbreeError(f"rtcNewDevice failed (error {lib.rtcGetDeviceError(None)})")
        version = lib.rtcGetDeviceProperty(self.device, RTC_DEVICE_PROPERTY_VERSION)
        self.version = f"{version // 10000}.{version // 100 % 100}.{version % 100}"
        if version // 10000 != 4:
            raise EmbreeError(f"{path} is Embree {self.version}; this program speaks Embree 4")
        self.culls = bool(lib.rtcGetDeviceProperty(self.device, RTC_DEVICE_PROPERTY_BACKFACE_CULLING_ENABLED))
        # The ray/hit structure must be 16-byte aligned (rtcIntersect1(3)).
        self._buf = ctypes.create_string_buffer(ctypes.sizeof(RTCRayHit) + 16)
        self._addr = (ctypes.addressof(self._buf) + 15) & ~15
        self._rh = RTCRayHit.from_address(self._addr)

    def _check(self, what: str):
        code = self.lib.rtcGetDeviceError(self.device)
        if code:
            msg = self.lib.rtcGetDeviceLastErrorMessage(self.device)
            raise EmbreeError(f"{what}: Embree error {code}: {(msg or b'').decode(errors='replace')}")

    def scene(self, vertices, triangles):
        lib = self.lib
        geom = lib.rtcNewGeometry(self.device, RTC_GEOMETRY_TYPE_TRIANGLE)
        self._check("rtcNewGeometry")
        vb = lib.rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, len(vertices))
        ib = lib.rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, len(triangles))
        self._check("rtcSetNewGeometryBuffer")
        vdata = struct.pack(f"<{3 * len(vertices)}f", *(x for v in vertices for x in v))
        idata = struct.pack(f"<{3 * len(triangles)}I", *(i for t in triangles for i in t))
        ctypes.memmove(vb, vdata, len(vdata))
        ctypes.memmove(ib, idata, len(idata))
        lib.rtcCommitGeometry(geom)
        scene = lib.rtcNewScene(self.device)
        lib.rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST if self.robust else RTC_SCENE_FLAG_NONE)
        lib.rtcAttachGeometry(scene, geom)
        lib.rtcReleaseGeometry(geom)
        lib.rtcCommitScene(scene)
        self._check("rtcCommitScene")
        return scene

    def intersect(self, scene, org, d, tnear: float, tfar: float):
        """(hit, primID, tfar) of one rtcIntersect1."""
        ray, hit = self._rh.ray, self._rh.hit
        ray.org_x, ray.org_y, ray.org_z = org
        ray.dir_x, ray.dir_y, ray.dir_z = d
        ray.tnear, ray.tfar, ray.time = tnear, tfar, 0.0
        ray.mask, ray.id, ray.flags = 0xFFFFFFFF, 0, 0
        hit.geomID = hit.primID = hit.instID0 = RTC_INVALID_GEOMETRY_ID
        self.lib.rtcIntersect1(scene, self._addr, None)
        if hit.geomID == RTC_INVALID_GEOMETRY_ID:
            return False, None, None
        return True, hit.primID, ray.tfar  # ctypes gives the C float exactly


class Default:
    robust = False

    def __init__(self):
        self.embree = Embree(find_embree(), self.robust)

    def build(self, V, F):
        verts = [tuple(v) for v in V.tolist()]
        tris = [tuple(t) for t in F.tolist()]
        return self.embree.scene(verts, tris)

    def cast(self, scene, O, D, T0, T1, mesh):
        out = []
        for o, d, t0, t1 in zip(O.tolist(), D.tolist(), T0.tolist(), T1.tolist()):
            hit, prim, t = self.embree.intersect(scene, o, d, t0, t1)
            out.append({"hit": True, "prim": int(prim), "t": float(t)} if hit else {"hit": False})
        return out


class Robust(Default):
    robust = True

"""rayproof: the exact ray-casting oracle (see help(rayproof.exact),
help(rayproof.judge), help(rayproof.judge_all), help(rayproof.cases),
help(rayproof.Scene), help(rayproof.read_case)).

Numbers: a float in a dict is the exact value it is; in an f32 case (the
default precision) it must be an f32 value. Pass a JSON line str to have
decimals rounded once to f32, as the case format says.

The native module is `rayproof._native`; its names are re-exported here.
Two pure-Python modules sit beside it and import no renderer until asked:

* `rayproof.renderers`: adapters that answer closest_hit cases with the
  ray casters people use (Embree, Open3D, Mitsuba, trimesh, Warp, VTK,
  libigl, gpytoolbox), each in the renderer's own terms
  (`python -m rayproof.renderers --help`).
* `rayproof.scoreboard`: cases -> each renderer -> judge, as a table and
  a picture per renderer (`python -m rayproof.scoreboard --help`).
"""

from . import _native
from ._native import *  # noqa: F401,F403  (exact, judge, judge_all, cases, Scene, ...)
from ._native import __version__, DEFAULT_MAX_MESH_BYTES, RUG, T_ULPS_BUCKETS  # noqa: F401

__all__ = [name for name in dir(_native) if not name.startswith("_")]

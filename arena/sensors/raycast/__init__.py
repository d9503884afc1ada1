"""One batched ray caster for every range sensor (lidar, sonar, IR).

A batch of rays (origins, unit directions, max ranges) is cast against everything solid:
the world's static segments and circles (preprocessed once per world into a uniform
bucket grid), the movable objects and the other robots (their *dynamic geometry*, built
at most once per step, see :class:`Bodies`). Ranges are exact for polygon maps, and for
bitmap maps exact against the image's pixel edges (``World.static_segments`` holds the
boundary of the occupied cells).

The dynamic geometry can be *indexed* (:meth:`RayCaster.index`): a second bucket grid,
rebuilt each step, so a ray only tests the robots and objects in the cells it crosses and
its cost does not grow with the number of robots. Indexing only skips primitives a ray
cannot reach: the hits are bit for bit those of testing every primitive. So do the two
ways of finding a ray's candidates in the compiled backend: *marching* each ray through
the grids (Amanatides & Woo), or, for a scan (many rays from one origin) with few
primitives in reach, *sweeping* them: each primitive is tested only against the rays in
the (padded) arc of directions that can meet it, nearest primitives first.
:meth:`RayCaster.cast_many` casts many scans in a few kernel calls.

Two backends give the same answers (same formulas, same tie-breaking: the lowest
primitive family, then the lowest index, wins a tie): a compiled grid march (numba, the
``fast`` extra, used when installed) and a pure-numpy fallback (rays × primitives, culled
to the scan's bounding box). ``ARENA_RAYCAST=numpy`` forces the fallback.

The package's modules: :mod:`.hits` (the result record and shared constants),
:mod:`.primitives` (the numpy ray-primitive tests), :mod:`.kernels` (the compiled
backend), :mod:`.buckets` (bucket grids), :mod:`.moving` (robots and movable objects at
one step's poses) and :mod:`.caster` (the caster itself).

>>> from arena.world import World
>>> w = World((4.0, 3.0))
>>> hits = raycaster(w).cast([[1.0, 1.0]], [[1.0, 0.0]], 10.0)
>>> float(hits.ranges[0]), hits.normals[0].tolist(), int(hits.kinds[0]) == STATIC
(3.0, [-1.0, 0.0], True)
"""

# the names of the one module this package was, importable from where they were
from .buckets import _NO_GRID, _Grid, _build_grid, _prim_bounds
from .caster import RayCaster, _per_ray, _static_key, raycaster
from .hits import (BATCH_RAYS, FAN_MIN, FAN_REACH, INDEX_MIN, KIND_NAMES, MOVABLE, NONE, ROBOT, STATIC, Beams,
                   RayHits)
from .kernels import HAVE_NUMBA
from .moving import _EMPTY_DYNAMIC, Bodies, Dynamic, movable_poses
from .primitives import _circ_t, _nearest, _seg_t

__all__ = ["RayCaster", "RayHits", "Beams", "Dynamic", "Bodies", "raycaster", "NONE", "STATIC", "MOVABLE", "ROBOT",
           "HAVE_NUMBA"]

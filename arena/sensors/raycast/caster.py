"""The ray caster of one world (:class:`RayCaster`, built once per world by
:func:`raycaster`): it prepares the static map, indexes each step's moving geometry, and
casts single scans or batches of them through either backend."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from ...config.resources import install_command
from .buckets import _NO_GRID, _build_grid, _prim_bounds
from .hits import FAN_MIN, FAN_REACH, BATCH_RAYS, INDEX_MIN, ROBOT, STATIC, Beams, RayHits
from .kernels import HAVE_NUMBA
from .moving import _EMPTY_DYNAMIC, Bodies, Dynamic, movable_poses
from .primitives import _circ_t, _nearest, _seg_t

if HAVE_NUMBA:
    from .kernels import _nb_cast, _nb_cast_scans

if TYPE_CHECKING:  # pragma: no cover
    from ...world import World


_NO_TURN = np.zeros(0)   # cast_scans: the directions are given per ray, not turned from a table


def _per_ray(value: Any, n: int, dtype: Any) -> np.ndarray:
    """``value`` as one entry per ray: a scalar is repeated (as ``np.full`` would, without
    its Python-level overhead: this runs for every sensor sample), an array is taken as is."""
    if isinstance(value, (float, int)) or np.ndim(value) == 0:
        out = np.empty(n, dtype=dtype)
        out.fill(value)
        return out
    return np.ascontiguousarray(value, dtype=dtype)


class RayCaster:
    """Casts batches of rays in one world. Build it once per world (see :func:`raycaster`).

    Args:
        world: the :class:`~arena.world.World`.
        backend: ``"auto"`` (numba when installed), ``"numba"`` or ``"numpy"``.
        cell: bucket-grid cell size [m] (default: from the density of static primitives).
    """

    def __init__(self, world: "World", backend: str = "auto", cell: float | None = None) -> None:
        if backend == "auto":
            backend = os.environ.get("ARENA_RAYCAST", "numba" if HAVE_NUMBA else "numpy")
        if backend not in ("numba", "numpy"):
            raise ValueError(f"unknown ray-cast backend {backend!r}")
        if backend == "numba" and not HAVE_NUMBA:
            raise ValueError(f"the numba backend needs numba ({install_command('fast')})")
        self.world = world
        self.backend = backend
        self.segments = np.ascontiguousarray(world.static_segments, dtype=np.float64).reshape(-1, 4)
        self.circles = np.ascontiguousarray(world.static_circles, dtype=np.float64).reshape(-1, 3)
        self._seg_lo = np.minimum(self.segments[:, :2], self.segments[:, 2:])
        self._seg_hi = np.maximum(self.segments[:, :2], self.segments[:, 2:])
        self._circ_lo = self.circles[:, :2] - self.circles[:, 2:3]
        self._circ_hi = self.circles[:, :2] + self.circles[:, 2:3]
        scale = max(float(np.abs(self.segments).max()) if len(self.segments) else 0.0,
                    float(np.abs(self._circ_hi).max()) if len(self.circles) else 0.0, 1.0)
        self._pad = 1e-9 * scale
        self._bodies: tuple[tuple, Bodies] | None = None
        self._static_args: tuple | None = None
        # the static grid: about one primitive per cell (circles in it as well as segments)
        self._grid = (_build_grid(self.segments, self.circles, len(self.segments) + len(self.circles), cell)
                      if backend == "numba" else None)

    # dynamic geometry -------------------------------------------------------------------------
    def dynamic(self, robots: Sequence[Any] = ()) -> Dynamic:
        """Unindexed :class:`Dynamic` geometry of the movable objects and ``robots`` (their
        ``index``, ``shape`` and ``pose``) as they are now."""
        movables = self.world.movables
        if not robots and not movables:
            return _EMPTY_DYNAMIC
        key = (len(movables), tuple(id(r) for r in robots), tuple(r.shape for r in robots))
        if self._bodies is None or self._bodies[0] != key:
            self._bodies = (key, Bodies(movables, robots))
        poses = movable_poses(movables) + [tuple(r.pose) for r in robots]
        return self._bodies[1].geometry(poses)

    def index(self, dyn: Dynamic, bodies: int | None = None) -> Dynamic:
        """``dyn`` with its spatial index for this backend (numba: a bucket grid with about
        one of the ``bodies`` per cell; numpy: per-primitive bounding boxes), built once per
        step and shared by every ray cast that step."""
        if dyn.indexed:
            return dyn
        if len(dyn.seg) + len(dyn.circ) <= INDEX_MIN:   # testing a few primitives beats a grid
            return dyn._replace(small=True)
        if self.backend == "numba":
            if bodies is None:   # each circle is a body; a polygon body's segments share (kind, id)
                bodies = len(dyn.circ) + len(np.unique(dyn.seg_id * 4 + dyn.seg_kind))
            return dyn._replace(grid=_build_grid(dyn.seg, dyn.circ, bodies))
        return dyn._replace(bounds=_prim_bounds(dyn.seg, dyn.circ))

    # casting ---------------------------------------------------------------------------------
    def cast(self, origins: Any, directions: Any, max_range: Any, exclude_robot: Any = -1,
             robots: Sequence[Any] = (), dynamic: Dynamic | None = None, fan: bool | None = None) -> RayHits:
        """Cast rays; see :class:`RayHits` for the result.

        Args:
            origins: ``(R, 2)`` ray origins [m] (or one ``(2,)`` origin for all rays).
            directions: ``(R, 2)`` directions (normalised here).
            max_range: scalar or ``(R,)`` [m]; nothing farther is reported.
            exclude_robot: robot index (scalar or ``(R,)``) whose own shape the rays ignore.
            robots: the robots to see (their ``pose``, ``shape`` and ``index``); movable
                objects are always seen.
            dynamic: the moving geometry to see instead (:class:`Dynamic`, e.g. a
                :class:`~arena.sensors.frame.SensingFrame`'s, indexed or not); overrides
                ``robots`` and the movable objects.
            fan: numba backend, one origin: sweep the primitives in reach instead of
                marching each ray (the same hits); default: with at least ``FAN_MIN`` rays
                and at most ``FAN_REACH`` primitives per ray in reach; True: always.
        """
        d = np.asarray(directions, dtype=np.float64).reshape(-1, 2)
        n = len(d)
        o = np.asarray(origins, dtype=np.float64).reshape(-1, 2)
        if len(o) == 1:
            ox, oy = _per_ray(o[0, 0], n, np.float64), _per_ray(o[0, 1], n, np.float64)
        else:
            ox, oy = np.ascontiguousarray(o[:, 0]), np.ascontiguousarray(o[:, 1])
        fans = np.array([(n >= FAN_MIN if fan is None else bool(fan)) and len(o) == 1])
        dyn = dynamic if dynamic is not None else self.dynamic(robots)
        return self._run(ox, oy, d, _per_ray(max_range, n, np.float64), _per_ray(exclude_robot, n, np.int64),
                         np.array([0, n], dtype=np.int64), fans, dyn, np.inf if fan else FAN_REACH)

    def cast_scans(self, origins: Any, directions: Any, rays: int, max_range: Any, exclude_robot: Any,
                   dynamic: Dynamic, detail: bool = True) -> RayHits:
        """``S`` casts of ``rays`` rays each (one sensor sample each) in one kernel call: rows
        ``k * rays:(k + 1) * rays`` of the result are cast ``k``'s, bit for bit what
        :meth:`cast` gives it alone. The compiled backend builds each cast's rays itself
        (origins, turned and normalised directions, ranges), one cast at a time.

        Args:
            origins: ``(S, 2)``, one origin per cast (a scan, swept when it has at least
                ``FAN_MIN`` rays), or ``(S * rays, 2)``, one per ray.
            directions: ``(S * rays, 2)``, cast after cast, or :class:`Beams` (one table of
                ``rays`` directions turned by each cast's heading).
            rays: rays per cast.
            max_range, exclude_robot: ``(S,)``, per cast.
            dynamic: the moving geometry to see.
            detail: also the hit points, normals, kinds, ids, families and indices (else
                None: ranges only).
        """
        tmax = np.ascontiguousarray(max_range, dtype=np.float64).reshape(-1)
        excl = np.ascontiguousarray(exclude_robot, dtype=np.int64).reshape(-1)
        count = len(tmax)
        n = count * rays
        o = np.asarray(origins, dtype=np.float64).reshape(-1, 2)
        single = len(o) == count
        if self.backend != "numba":    # the numpy fallback: every ray spelt out
            d = directions.turned() if isinstance(directions, Beams) else directions
            ox, oy = (np.repeat(o[:, 0], rays), np.repeat(o[:, 1], rays)) if single else (o[:, 0], o[:, 1])
            return self._run(np.ascontiguousarray(ox), np.ascontiguousarray(oy),
                             np.asarray(d, dtype=np.float64).reshape(-1, 2), np.repeat(tmax, rays),
                             np.repeat(excl, rays), np.arange(0, n + 1, rays, dtype=np.int64),
                             np.full(count, single and rays >= FAN_MIN), dynamic, FAN_REACH)
        if isinstance(directions, Beams):
            ux, uy = directions.ux, directions.uy
            cs, sn = (np.ascontiguousarray(v, dtype=np.float64) for v in (directions.cos, directions.sin))
        else:
            d = np.asarray(directions, dtype=np.float64).reshape(-1, 2)
            ux, uy = d[:, 0], d[:, 1]
            cs = sn = _NO_TURN
        t = np.empty(n)
        k = n if detail else 0
        prim, pid = np.empty(k, dtype=np.int64), np.empty(k, dtype=np.int64)
        points, normals = np.empty((k, 2)), np.empty((k, 2))
        kinds, ids = np.empty(k, dtype=np.int64), np.empty(k, dtype=np.int64)
        _nb_cast_scans(np.ascontiguousarray(o[:, 0]), np.ascontiguousarray(o[:, 1]), cs, sn,
                       np.ascontiguousarray(ux, dtype=np.float64), np.ascontiguousarray(uy, dtype=np.float64),
                       not single, tmax, excl, single and rays >= FAN_MIN, *self._geometry(dynamic), FAN_REACH,
                       detail, t, prim, pid, points, normals, kinds, ids)
        if detail:
            return RayHits(t, points, normals, kinds, ids, prim, pid)
        return RayHits(t, None, None, None, None, None, None)

    def cast_many(self, casts: Sequence[tuple[Any, Any, float, int]], dynamic: Dynamic) -> list[RayHits]:
        """Many casts in few calls: ``casts[k]`` is ``(origin or origins, directions,
        max_range, exclude_robot)``; returns each cast's :class:`RayHits`, bit for bit what
        :meth:`cast` gives it alone. Casts are grouped into batches of at most
        ``BATCH_RAYS`` rays (small arrays stay in the allocator's reused memory)."""
        out: list[RayHits] = []
        i = 0
        while i < len(casts):
            j, rays = i, 0
            while j < len(casts) and (j == i or rays + len(casts[j][1]) <= BATCH_RAYS):
                rays += len(casts[j][1])
                j += 1
            hits = self._cast_batch(casts[i:j], dynamic)
            a = 0
            for c in casts[i:j]:
                b = a + len(c[1])
                out.append(RayHits(*(field[a:b] for field in hits)))
                a = b
            i = j
        return out

    def _cast_batch(self, casts: Sequence[tuple[Any, Any, float, int]], dynamic: Dynamic) -> RayHits:
        counts = np.array([len(c[1]) for c in casts], dtype=np.int64)
        bounds = np.zeros(len(casts) + 1, dtype=np.int64)
        np.cumsum(counts, out=bounds[1:])
        d = np.concatenate([c[1] for c in casts]).astype(np.float64, copy=False).reshape(-1, 2)
        single = [np.ndim(c[0]) == 1 or len(c[0]) == 1 for c in casts]
        if all(single):
            origins = np.repeat(np.array([np.ravel(c[0]) for c in casts], dtype=np.float64), counts, axis=0)
        else:
            origins = np.concatenate([np.broadcast_to(np.reshape(c[0], (-1, 2)), (k, 2))
                                      for c, k in zip(casts, counts)]).astype(np.float64, copy=False)
        ox, oy = np.ascontiguousarray(origins[:, 0]), np.ascontiguousarray(origins[:, 1])
        tmax = np.repeat(np.array([c[2] for c in casts], dtype=np.float64), counts)
        excl = np.repeat(np.array([c[3] for c in casts], dtype=np.int64), counts)
        fans = np.array(single, dtype=np.bool_) & (counts >= FAN_MIN)
        return self._run(ox, oy, d, tmax, excl, bounds, fans, dynamic, FAN_REACH)

    def _geometry(self, dyn: Dynamic) -> tuple:
        """The static map's and ``dyn``'s arrays and grids, as the compiled kernels take them."""
        static = self._static_args
        if static is None:   # the static map's part, fixed for the caster
            g = self._grid
            static = self._static_args = (self.segments, self.circles, g.start, g.split, g.items, g.gx0, g.gy0,
                                          g.h, g.nx, g.ny)
        dg = dyn.grid if dyn.grid is not None else _NO_GRID
        return static + (dyn.seg, dyn.seg_kind, dyn.seg_id, dyn.circ, dyn.circ_kind, dyn.circ_id,
                         dyn.grid is not None, dg.start, dg.split, dg.items, dg.gx0, dg.gy0, dg.h, dg.nx, dg.ny)

    def _run(self, ox, oy, d, tmax, excl, bounds, fans, dyn: Dynamic, reach_max: float) -> RayHits:
        n = len(d)
        d0, d1 = d[:, 0], d[:, 1]
        if self.backend == "numba":
            t = np.empty(n)
            prim = np.empty(n, dtype=np.int64)
            pid = np.empty(n, dtype=np.int64)
            points = np.empty((n, 2))
            normals = np.empty((n, 2))
            kinds = np.empty(n, dtype=np.int64)
            ids = np.empty(n, dtype=np.int64)
            _nb_cast(ox, oy, d0, d1, tmax, excl, *self._geometry(dyn), bounds, fans, float(reach_max),
                     t, prim, pid, points, normals, kinds, ids)
            return RayHits(t, points, normals, kinds, ids, prim, pid)
        norm = np.hypot(d0, d1)
        dx, dy = d0 / norm, d1 / norm
        parts = [self._cast_numpy(ox[a:b], oy[a:b], dx[a:b], dy[a:b], tmax[a:b], excl[a:b], dyn)
                 for a, b in zip(bounds[:-1].tolist(), bounds[1:].tolist())]   # each cast culled to its box
        t, prim, pid = (np.concatenate(v) for v in zip(*parts)) if len(parts) > 1 else parts[0]
        return self._finish(ox, oy, dx, dy, t, prim, pid, dyn)

    def _cast_numpy(self, ox, oy, dx, dy, tmax, excl, dyn):
        # cull to the scan's bounding box: the numpy "spatial index"
        ex, ey = ox + dx * tmax, oy + dy * tmax
        lo = np.array([min(ox.min(), ex.min()), min(oy.min(), ey.min())])
        hi = np.array([max(ox.max(), ex.max()), max(oy.max(), ey.max())])
        keep = np.flatnonzero(np.all(self._seg_hi >= lo, axis=1) & np.all(self._seg_lo <= hi, axis=1))
        # circles and (indexed) dynamic primitives: the same box, padded against rounding
        plo, phi = lo - self._pad, hi + self._pad
        keep_c = np.flatnonzero(np.all(self._circ_hi >= plo, axis=1) & np.all(self._circ_lo <= phi, axis=1))
        if dyn.bounds is not None:
            blo, bhi = dyn.bounds
            inside = np.all(bhi >= plo, axis=1) & np.all(blo <= phi, axis=1)
            keep_ds = np.flatnonzero(inside[:len(dyn.seg)])
            keep_dc = np.flatnonzero(inside[len(dyn.seg):])
        else:
            keep_ds = keep_dc = None
        per_family = []
        for chunk in (0, 1, 2, 3):
            sel = None
            if chunk == 0:
                sel = keep
                tt = _seg_t(ox, oy, dx, dy, self.segments[keep])
                skip = None
            elif chunk == 1:
                sel = keep_c
                tt = _circ_t(ox, oy, dx, dy, self.circles[keep_c])
                skip = None
            elif chunk == 2:
                sel = keep_ds
                s = slice(None) if sel is None else sel
                tt = _seg_t(ox, oy, dx, dy, dyn.seg[s])
                skip = (dyn.seg_kind[s, None] == ROBOT) & (dyn.seg_id[s, None] == excl[None, :])
            else:
                sel = keep_dc
                s = slice(None) if sel is None else sel
                tt = _circ_t(ox, oy, dx, dy, dyn.circ[s])
                skip = (dyn.circ_kind[s, None] == ROBOT) & (dyn.circ_id[s, None] == excl[None, :])
            tt = np.where(tt <= tmax[None, :], tt, np.inf)
            best, idx = _nearest(tt, skip)
            if sel is not None and len(sel):   # back to indices in the whole family
                idx = np.where(idx >= 0, sel[np.maximum(idx, 0)], -1)
            per_family.append((best, idx))
        allt = np.vstack([b for b, _ in per_family])
        fam = np.argmin(allt, axis=0)          # ties: the lowest family, as the kernel does
        cols = np.arange(len(ox))
        t = allt[fam, cols]
        pid = np.vstack([i for _, i in per_family])[fam, cols]
        hit = np.isfinite(t)
        return t, np.where(hit, fam, -1), np.where(hit, pid, -1)

    def _finish(self, ox, oy, dx, dy, t, prim, pid, dyn) -> RayHits:
        n = len(t)
        hit = prim >= 0
        points = np.full((n, 2), np.nan)
        normals = np.full((n, 2), np.nan)
        kinds = np.zeros(n, dtype=np.int64)
        ids = np.full(n, -1, dtype=np.int64)
        points[hit, 0] = ox[hit] + t[hit] * dx[hit]
        points[hit, 1] = oy[hit] + t[hit] * dy[hit]
        for fam, segs, circs in ((0, self.segments, None), (1, None, self.circles),
                                 (2, dyn.seg, None), (3, None, dyn.circ)):
            m = np.flatnonzero(prim == fam)
            if not len(m):
                continue
            j = pid[m]
            if segs is not None:
                s = segs[j]
                nx_, ny_ = -(s[:, 3] - s[:, 1]), s[:, 2] - s[:, 0]
            else:
                c = circs[j]
                nx_, ny_ = points[m, 0] - c[:, 0], points[m, 1] - c[:, 1]
            ln = np.hypot(nx_, ny_)
            nx_, ny_ = nx_ / ln, ny_ / ln
            flip = np.where(nx_ * dx[m] + ny_ * dy[m] > 0.0, -1.0, 1.0)
            normals[m, 0], normals[m, 1] = nx_ * flip, ny_ * flip
            if fam < 2:
                kinds[m] = STATIC
                ids[m] = j
            elif fam == 2:
                kinds[m], ids[m] = dyn.seg_kind[j], dyn.seg_id[j]
            else:
                kinds[m], ids[m] = dyn.circ_kind[j], dyn.circ_id[j]
        ranges = np.where(hit, t, np.inf)
        return RayHits(ranges, points, normals, kinds, ids, prim, pid)


def _static_key(world: "World") -> tuple[int, int]:
    """Changes when static geometry is added (cheap: called for every frame)."""
    return (world.static_segments.shape[0], len(world.static_shapes))


def raycaster(world: "World") -> RayCaster:
    """The world's ray caster, built on first use (static geometry preprocessed once, and
    again only when static obstacles are added)."""
    caster = getattr(world, "raycaster", None)
    key = _static_key(world)
    if caster is None or getattr(caster, "_key", None) != key:
        caster = RayCaster(world)
        caster._key = key
        world.raycaster = caster  # type: ignore[attr-defined]
    return caster

"""Moving geometry: the robots and movable objects a ray caster sees, placed at their poses
of one step (:class:`Bodies` builds the :class:`Dynamic` segments and circles)."""

from __future__ import annotations

import math
from typing import Any, NamedTuple, Sequence

import numpy as np
import pymunk

from .buckets import _Grid
from .hits import MOVABLE, ROBOT

try:  # pymunk's cffi body getters: the same values as Body.position/.angle, without a Vec2d
    from pymunk._chipmunk_cffi import lib as _cp
    _get_pos, _get_angle = _cp.cpBodyGetPosition, _cp.cpBodyGetAngle
except (ImportError, AttributeError):  # pragma: no cover - another pymunk layout
    _cp = None


class Dynamic(NamedTuple):
    """Segments and circles of the moving bodies at one instant, in a fixed order
    (movable objects, then robots; each body's primitives together), with each primitive's
    kind (MOVABLE/ROBOT) and id (movable index / robot index). ``grid`` (numba) or
    ``bounds`` (numpy: per-primitive boxes) are set once :meth:`RayCaster.index` has
    indexed it (``small``: too few primitives to be worth an index); unindexed geometry is
    tested in full by every ray."""

    seg: np.ndarray
    seg_kind: np.ndarray
    seg_id: np.ndarray
    circ: np.ndarray
    circ_kind: np.ndarray
    circ_id: np.ndarray
    grid: _Grid | None = None
    bounds: tuple[np.ndarray, np.ndarray] | None = None
    small: bool = False

    @property
    def indexed(self) -> bool:
        """Ready for many casts: indexed, or small enough to test in full."""
        return self.grid is not None or self.bounds is not None or self.small


_I64 = np.zeros(0, dtype=np.int64)
_EMPTY_DYNAMIC = Dynamic(np.zeros((0, 4)), _I64, _I64, np.zeros((0, 3)), _I64, _I64)


class _PolyGroup(NamedTuple):
    """Polygon bodies whose outlines have the same number of vertices."""

    bodies: np.ndarray    # body indices
    lx: np.ndarray        # (m, k + 1) closed outline in the body frame
    ly: np.ndarray
    rows: np.ndarray      # (m, k) destination rows in the segment array


class Bodies:
    """The moving bodies a ray caster sees, with their outlines in their own frames.

    Bodies are the ``movables`` (:class:`~arena.world.Movable`: ``shape``, ``local_polygon``)
    then the ``robots`` (anything with ``index`` and a pymunk ``shape``: a Circle or a
    Poly). :meth:`geometry` places them all at given poses in one vectorised pass, with
    the same arithmetic (bit for bit) as placing each alone.
    """

    def __init__(self, movables: Sequence[Any] = (), robots: Sequence[Any] = ()) -> None:
        outlines: list[tuple[int, int, float, np.ndarray | None]] = []   # (kind, id, radius, ring)
        for i, movable in enumerate(movables):
            circle = movable.shape.circle()
            if circle is not None:
                outlines.append((MOVABLE, i, float(circle[2]), None))
            else:
                ring = np.asarray(movable.local_polygon.exterior.coords, dtype=np.float64)
                outlines.append((MOVABLE, i, 0.0, ring))
        for robot in robots:
            shape = robot.shape
            if isinstance(shape, pymunk.Circle):
                outlines.append((ROBOT, robot.index, float(shape.radius), None))
            else:
                verts = np.array([tuple(v) for v in shape.get_vertices()], dtype=np.float64)
                outlines.append((ROBOT, robot.index, 0.0, np.vstack([verts, verts[:1]])))
        self.n_movables = len(movables)
        self.n_bodies = len(outlines)
        circles = [b for b, o in enumerate(outlines) if o[3] is None]
        self._circle_bodies = np.array(circles, dtype=np.int64)
        self._radii = np.array([outlines[b][2] for b in circles], dtype=np.float64)
        self.circ_kind = np.array([outlines[b][0] for b in circles], dtype=np.int64)
        self.circ_id = np.array([outlines[b][1] for b in circles], dtype=np.int64)
        polys = [b for b, o in enumerate(outlines) if o[3] is not None]
        self._poly_bodies = np.array(polys, dtype=np.int64)
        kinds: list[int] = []
        ids: list[int] = []
        first: dict[int, int] = {}
        for b in polys:
            kind, ident, _, ring = outlines[b]
            first[b] = len(kinds)
            kinds.extend([kind] * (len(ring) - 1))
            ids.extend([ident] * (len(ring) - 1))
        self.seg_kind = np.array(kinds, dtype=np.int64)
        self.seg_id = np.array(ids, dtype=np.int64)
        self.n_seg = len(kinds)
        by_size: dict[int, list[int]] = {}
        for b in polys:
            by_size.setdefault(len(outlines[b][3]), []).append(b)
        self._groups = []
        for k1, members in by_size.items():
            rings = np.stack([outlines[b][3] for b in members])
            rows = np.array([first[b] for b in members], dtype=np.int64)[:, None] + np.arange(k1 - 1)
            self._groups.append(_PolyGroup(np.array(members, dtype=np.int64), np.ascontiguousarray(rings[:, :, 0]),
                                           np.ascontiguousarray(rings[:, :, 1]), rows))

    def geometry(self, poses: Any) -> Dynamic:
        """The bodies' :class:`Dynamic` geometry at ``poses`` (``(n_bodies, 3)``: x, y, θ;
        movable objects first, then robots)."""
        if self.n_bodies == 0:
            return _EMPTY_DYNAMIC
        p = np.asarray(poses, dtype=np.float64).reshape(self.n_bodies, 3)
        cb = self._circle_bodies
        circ = np.column_stack([p[cb, 0], p[cb, 1], self._radii]) if len(cb) else _EMPTY_DYNAMIC.circ
        if self.n_seg:
            seg = np.empty((self.n_seg, 4))
            for g in self._groups:
                x, y = p[g.bodies, 0:1], p[g.bodies, 1:2]
                th = p[g.bodies, 2].tolist()
                # math.cos/sin per body, as placing one body alone does (numpy's may differ in the last bit)
                c = np.array([math.cos(a) for a in th])[:, None]
                s = np.array([math.sin(a) for a in th])[:, None]
                wx = x + c * g.lx - s * g.ly
                wy = y + s * g.lx + c * g.ly
                seg[g.rows, 0] = wx[:, :-1]
                seg[g.rows, 1] = wy[:, :-1]
                seg[g.rows, 2] = wx[:, 1:]
                seg[g.rows, 3] = wy[:, 1:]
        else:
            seg = _EMPTY_DYNAMIC.seg
        return Dynamic(seg, self.seg_kind if self.n_seg else _I64, self.seg_id if self.n_seg else _I64,
                       circ, self.circ_kind if len(cb) else _I64, self.circ_id if len(cb) else _I64)


def movable_poses(movables: Sequence[Any]) -> list[tuple[float, float, float]]:
    """``(x, y, θ)`` of each movable object's body, read from pymunk now."""
    if _cp is not None:
        out = []
        for m in movables:
            body = m.body._body
            pos = _get_pos(body)
            out.append((pos.x, pos.y, _get_angle(body)))
        return out
    return [(m.body.position.x, m.body.position.y, m.body.angle) for m in movables]

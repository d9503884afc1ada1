"""Every robot's pose read and every control velocity written at once, for many robots.

With many robots the per-robot Python calls around pymunk (a pose read, a turned twist, two
velocity writes, an acceleration check) cost more than the physics. :class:`BodyBatch`
does them for all robots in a few calls: :func:`pymunk.batch.get_space_bodies` reads
every body's position and angle into one buffer, the twists are turned into the world
frame as arrays, and :func:`pymunk.batch.set_space_bodies` writes every body's velocity
back (the control bodies' new ones, the others' unchanged).

The results are the scalar path's to the last bit (``tests/test_vector_path.py``): the
buffers hold the bodies' own doubles, the cosines and sines come from :func:`math.cos`
and :func:`math.sin` (NumPy's vectorised ones may round differently), and the array
arithmetic is the same IEEE operations in the same order as
:meth:`arena.robot.Robot.apply_twist`. Below :data:`BATCH_MIN` robots the scalar path is
faster (the batch calls have a fixed cost), and the simulation uses it.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np
import pymunk
import pymunk.batch as pb

from ..robot import Robot

__all__ = ["BodyBatch", "BATCH_MIN"]

#: robots from which a simulation reads and writes its bodies in batches (the two paths
#: cross between 16 and 24 robots with the swarm step: ``benchmarks/bench_scale.py --only physics`` and
#: benchmarks/RESULTS.md, *Swarm scale*)
BATCH_MIN = 24

_F = pb.BodyFields
_POSE = _F.BODY_ID | _F.POSITION | _F.ANGLE
_VEL = _F.VELOCITY | _F.ANGULAR_VELOCITY


class BodyBatch:
    """The robots' bodies of one space, read and driven in batches.

    Rows follow pymunk's own order of the space's bodies; each call checks that order by
    the bodies' ids and maps again when bodies were added or removed (a robot taken out of
    the physics is read from its body alone).
    """

    def __init__(self, space: pymunk.Space, robots: Sequence[Robot]) -> None:
        self.space = space
        self.robots = list(robots)
        n = len(self.robots)
        pose_layout = pb.get_body_layout(_F.POSITION | _F.ANGLE)
        self._pose_stride = pose_layout.float_stride
        self._x_at = pose_layout[_F.POSITION][0]
        self._th_at = pose_layout[_F.ANGLE][0]
        vel_layout = pb.get_body_layout(_VEL)
        self._vel_stride = vel_layout.float_stride
        self._vx_at = vel_layout[_F.VELOCITY][0]
        self._w_at = vel_layout[_F.ANGULAR_VELOCITY][0]
        self._buf = pb.Buffer()
        self._vbuf = pb.Buffer()
        self._ids: np.ndarray | None = None
        self._ids_raw: bytes | None = None
        # the angles of the last drive_rows of every robot (bytes) and their cosines and sines
        self._cos_sin: tuple[bytes, np.ndarray, np.ndarray] | None = None
        self._body_ids = np.array([r.body.id for r in self.robots], dtype=np.uintp)
        self._control_ids = np.array([r.control_body.id for r in self.robots], dtype=np.uintp)
        self._rows = np.full(n, -1, dtype=np.intp)
        self._rows_at: slice | np.ndarray | None = None
        self._control_rows_at: slice | np.ndarray | None = None
        self._control_rows = np.full(n, -1, dtype=np.intp)
        #: the world velocity each robot's control body was last given with a step (inf:
        #: unknown), the arrays of Robot._last_wx, _last_wy and _last_w
        self.last_wx = np.array([r._last_wx for r in self.robots], dtype=float)
        self.last_wy = np.array([r._last_wy for r in self.robots], dtype=float)
        self.last_w = np.array([r._last_w for r in self.robots], dtype=float)
        self.accel_cap = np.array([r.max_accel for r in self.robots], dtype=float)
        self.angular_cap = np.array([r.max_angular_accel for r in self.robots], dtype=float)

    def _map(self, ids: np.ndarray) -> None:
        """Rows of the robots' bodies and control bodies in pymunk's order ``ids`` (-1: absent)."""
        self._ids = ids.copy()
        self._ids_raw = self._ids.tobytes()
        row_of = {int(i): k for k, i in enumerate(ids.tolist())}
        self._rows[:] = [row_of.get(int(i), -1) for i in self._body_ids.tolist()]
        self._control_rows[:] = [row_of.get(int(i), -1) for i in self._control_ids.tolist()]
        #: the rows of the robots' bodies as a slice when they are evenly spaced (pymunk keeps
        #: the order bodies were added in: body, control body, body...), else the index array;
        #: None when a robot is out of the physics
        self._rows_at = _as_slice(self._rows)
        self._control_rows_at = _as_slice(self._control_rows)

    def _read(self) -> np.ndarray:
        """Every body's float record ``(angle, x, y)`` in pymunk's order, rows mapped."""
        buf = self._buf
        buf.clear()
        pb.get_space_bodies(self.space, _POSE, buf)
        raw = buf.int_buf()[:]   # the bodies' ids in pymunk's order, compared as bytes
        if raw != self._ids_raw:
            self._map(np.frombuffer(raw, dtype=np.uintp))
        return np.frombuffer(buf.float_buf(), dtype=np.float64).reshape(-1, self._pose_stride)

    def pose_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Every robot's pose now as new arrays ``x, y, theta`` (:meth:`Robot.read_pose`'s values)."""
        records = self._read()
        rows = self._rows_at
        if rows is None:   # a robot out of the physics: read from its body
            picked = np.array([records[k] if k >= 0 else _record(r, self._x_at, self._th_at, self._pose_stride)
                               for k, r in zip(self._rows.tolist(), self.robots)])
            return picked[:, self._x_at], picked[:, self._x_at + 1], picked[:, self._th_at]
        # a column each, copied (the buffer is read again next time)
        return records[rows, self._x_at].copy(), records[rows, self._x_at + 1].copy(), records[rows, self._th_at].copy()

    def drive_rows(self, mask: np.ndarray, twists: np.ndarray, dt: float) -> None:
        """:meth:`Robot.apply_twist` ``(*twists[i], dt)`` for each robot ``i`` of ``mask``
        (none of them ideal), all at once."""
        # every robot driven (the common case): whole arrays instead of picked rows
        idx: slice | np.ndarray = slice(None) if mask.all() else np.flatnonzero(mask)
        if not isinstance(idx, slice) and not len(idx):
            return
        records = self._read()
        crows = self._control_rows[idx]
        rows = self._rows[idx]
        if rows.min() < 0 or crows.min() < 0:   # not in the physics (cannot be while running): one by one
            for i in np.arange(len(self.robots))[idx].tolist():
                self._drive_one(i, tuple(twists[i].tolist()), dt)
            return
        if isinstance(idx, slice):   # every robot: the rows as slices when they are evenly spaced
            rows, crows = self._rows_at, self._control_rows_at  # type: ignore[assignment]
        angles = records[rows, self._th_at]
        key = angles.tobytes() if isinstance(idx, slice) else None
        memo = self._cos_sin
        if key is not None and memo is not None and memo[0] == key:   # no robot turned: the same values
            c, s = memo[1], memo[2]
        else:
            th = angles.tolist()
            n = len(th)
            c = np.fromiter(map(math.cos, th), dtype=float, count=n)
            s = np.fromiter(map(math.sin, th), dtype=float, count=n)
            if key is not None:
                self._cos_sin = (key, c, s)
        tw = twists[idx]
        vx, vy, omega = tw[:, 0], tw[:, 1], tw[:, 2]
        wx = c * vx - s * vy
        wy = s * vx + c * vy
        vbuf = self._vbuf
        vbuf.clear()
        pb.get_space_bodies(self.space, _VEL, vbuf)
        # the buffer's own memory, changed in place and written back
        vel = np.frombuffer(vbuf.float_buf(), dtype=np.float64).reshape(-1, self._vel_stride)
        vel[crows, self._vx_at] = wx
        vel[crows, self._vx_at + 1] = wy
        vel[crows, self._w_at] = omega
        pb.set_space_bodies(self.space, _VEL, vbuf)
        # the acceleration check of Robot.apply_twist, measured from the last command
        with np.errstate(invalid="ignore", over="ignore"):
            dvx, dvy, dw = wx - self.last_wx[idx], wy - self.last_wy[idx], omega - self.last_w[idx]
            cap = self.accel_cap[idx] * dt
            over = (dvx * dvx + dvy * dvy > cap * cap) | (np.abs(dw) > self.angular_cap[idx] * dt)
        self.last_wx[idx], self.last_wy[idx], self.last_w[idx] = wx, wy, omega
        if over.any():
            indices = np.arange(len(self.robots))[idx]
            for k in np.flatnonzero(over).tolist():
                i = int(indices[k])
                robot = self.robots[i]
                robot._last_wx = 0.0
                robot._check_accel(float(wx[k]), float(wy[k]), float(omega[k]), dt)
                if robot._last_wx == math.inf:   # it lags its command: measure from its velocity next step
                    self.last_wx[i] = math.inf

    def _drive_one(self, i: int, twist: tuple[float, float, float], dt: float) -> None:
        robot = self.robots[i]
        robot._last_wx, robot._last_wy, robot._last_w = (float(self.last_wx[i]), float(self.last_wy[i]),
                                                         float(self.last_w[i]))
        robot.drive_body(twist, dt)
        self.last_wx[i], self.last_wy[i], self.last_w[i] = robot._last_wx, robot._last_wy, robot._last_w


def _record(robot: Robot, x_at: int, th_at: int, stride: int) -> np.ndarray:
    """A body's float record as the batch lays it out, read from the body itself."""
    x, y, th = robot.read_pose()
    out = np.zeros(stride)
    out[x_at], out[x_at + 1], out[th_at] = x, y, th
    return out


def _as_slice(rows: np.ndarray) -> slice | np.ndarray | None:
    """``rows`` as a slice when evenly spaced (pymunk keeps the order bodies were added in:
    body, control body, body...), else as they are; None when one is absent (-1)."""
    if not len(rows) or rows.min() < 0:
        return None
    step = int(rows[1] - rows[0]) if len(rows) > 1 else 1
    if step > 0 and np.array_equal(rows, rows[0] + step * np.arange(len(rows))):
        return slice(int(rows[0]), int(rows[-1]) + 1, step)
    return rows

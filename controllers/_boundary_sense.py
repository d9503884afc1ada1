"""The boundary a robot knows near it, and what touching it allows (McGough §3.14 touch
ring, §4.4.2): the local map :class:`BoundarySense` of touched and scanned points that the
boundary follower (:mod:`controllers._boundary`) and the Bug controllers read, the contact
a bump reading gives (:func:`contact_of`), and the guard that keeps every command out of a
touched surface (:func:`guard_direction`: a rubber bumper pressed into a wall pins the robot).

>>> import numpy as np
>>> sense = BoundarySense(0.2)
>>> sense.add_touch((1.2, 0.0))
>>> d, u = sense.nearest((1.0, 0.0))
>>> round(d, 6), u
(0.2, (-1.0, 0.0))
>>> sense.swept_clear((1.0, 0.0), (0.0, 1.0))     # along the wall: free
True
>>> sense.swept_clear((1.0, 0.0), (1.0, 0.0))     # into it: not
False
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["TOUCH_EPS", "BoundarySense", "contact_of", "guard_direction"]

#: How far beyond one radius :meth:`BoundarySense.swept_clear` sweeps the disk [m].
SWEEP_AHEAD = 0.05

#: A remembered point this close to the body counts as touching it [m].
TOUCH_EPS = 0.012


def contact_of(bump: Any, position: tuple[float, float], heading: float,
               radius: float) -> tuple[tuple[float, float], tuple[float, float]] | None:
    """(contact point, unit normal) of a Bump reading, or None without contact.

    A ring that reports only which switches are pressed (no contact point) gives the
    mean direction of the pressed switches; the contact is then on the body perimeter.
    """
    if bump is None or not any(bump.pressed):
        return None
    if bump.contact_point is not None and bump.normal is not None:
        return (tuple(bump.contact_point), tuple(bump.normal))  # type: ignore[return-value]
    sx = sum(math.cos(a) for a, p in zip(bump.angles, bump.pressed) if p)
    sy = sum(math.sin(a) for a, p in zip(bump.angles, bump.pressed) if p)
    a = heading + math.atan2(sy, sx)
    return ((position[0] + radius * math.cos(a), position[1] + radius * math.sin(a)),
            (-math.cos(a), -math.sin(a)))


def guard_direction(direction: tuple[float, float], normals: np.ndarray,
                    min_sine: float = 0.05) -> tuple[float, float]:
    """``direction`` turned as little as possible so that it leaves every contact.

    ``normals`` (K, 2) are unit vectors from touched points towards the robot; the result d
    has d · n ≥ ``min_sine`` for each (it moves away from every touched point by at least
    that share of its speed), or is the mean normal when no direction can (wedged).

    >>> guard_direction((1.0, 0.0), np.array([[-1.0, 0.0]]))     # a wall ahead: turn off it
    (-0.05, -0.998749)
    >>> guard_direction((0.0, 1.0), np.array([[-1.0, 0.0]]))     # along it: 3° off it
    (-0.05, 0.998749)
    >>> guard_direction((-1.0, 0.0), np.array([[-1.0, 0.0]]))    # away from it: unchanged
    (-1.0, 0.0)
    """
    dx, dy = direction
    if len(normals) == 0:
        return (dx, dy)
    for _ in range(3):
        dots = normals[:, 0] * dx + normals[:, 1] * dy
        k = int(np.argmin(dots))
        if dots[k] >= min_sine - 1e-9:
            return (round(dx, 6), round(dy, 6))
        nx, ny = float(normals[k, 0]), float(normals[k, 1])
        # the unit vector at angle asin(min_sine) off the contact's tangent, on d's side
        tx, ty = -ny, nx
        if tx * dx + ty * dy < 0:
            tx, ty = -tx, -ty
        c = math.sqrt(1.0 - min_sine ** 2)
        dx, dy = c * tx + min_sine * nx, c * ty + min_sine * ny
    dots = normals[:, 0] * dx + normals[:, 1] * dy
    if dots.min() >= min_sine - 1e-9:
        return (round(dx, 6), round(dy, 6))
    mx, my = (float(v) for v in normals.mean(axis=0))
    m = math.hypot(mx, my)
    return (mx / m, my / m) if m > 1e-9 else (0.0, 0.0)


_SAME_SURFACE = math.cos(math.radians(25.0))


def _half_sector(angles: tuple[float, ...]) -> float:
    """Half the angular spacing of a ring's switches (the sector each covers) [rad]."""
    if len(angles) < 2:
        return math.pi
    return 0.5 * abs(angles[1] - angles[0])


def _representatives(d: np.ndarray, u: np.ndarray) -> np.ndarray:
    """The normals of the nearest point of each group of ``u`` (see contact_normals)."""
    reps: list[np.ndarray] = []
    for i in np.argsort(d, kind="stable"):
        if all(float(u[i] @ r) < _SAME_SURFACE for r in reps):
            reps.append(u[i])
    return np.array(reps)


class BoundarySense:
    """The boundary points a robot knows near it: remembered touches and its range scan.

    Args:
        radius: the robot's radius R [m].
        memory_radius: touched points farther than this from the robot are forgotten [m].
        spacing: a touched point closer than this to a remembered one is not added [m].
        range_look: range points within this distance of the robot are used [m].
    """

    def __init__(self, radius: float, *, memory_radius: float | None = None, spacing: float = 0.01,
                 range_look: float | None = None) -> None:
        self.radius = float(radius)
        self.memory_radius = memory_radius if memory_radius is not None else max(1.5, 6.0 * radius)
        self.spacing = spacing
        self.range_look = range_look if range_look is not None else radius + 1.0
        self._touch = np.empty((0, 2))
        self._range = np.empty((0, 2))
        self._all: np.ndarray | None = None
        self.touching = False      # the bump ring is pressed now
        self.contact: tuple[tuple[float, float], tuple[float, float]] | None = None
        self.has_range = False
        self._scan: Any = None

    # sensing --------------------------------------------------------------------------------
    def add_touch(self, point: tuple[float, float]) -> None:
        """Remember a touched boundary point (world frame)."""
        t = self._touch
        if len(t):
            d2 = (t[:, 0] - point[0]) ** 2 + (t[:, 1] - point[1]) ** 2
            if d2.min() < self.spacing ** 2:
                return
        self._touch = np.vstack([t, [point]]) if len(t) else np.array([point], dtype=float)
        self._all = None

    def update(self, position: tuple[float, float], heading: float, bump: Any = None,
               scan: Any = None, scan_mount: tuple[float, float, float] = (0.0, 0.0, 0.0),
               scan_pose: tuple[float, float, float] | None = None) -> None:
        """Take this step's readings: the bump ring's contact and the lidar scan.

        ``scan_pose``: the robot's (x, y, heading) when the scan was taken (a scan comes at
        the lidar's rate, and a robot turning fast has turned since); default: now. A scan
        already taken in is not taken in again."""
        px, py = position
        if len(self._touch):
            t = self._touch
            keep = (t[:, 0] - px) ** 2 + (t[:, 1] - py) ** 2 <= self.memory_radius ** 2
            if not keep.all():
                self._touch = t[keep]
                self._all = None
        touch = contact_of(bump, position, heading, self.radius)
        self.touching = touch is not None
        self.contact = touch
        if touch is not None:
            # The ring reports one contact point, the deepest; a pressed switch away from it
            # is another contact (a wall ahead in a corner), known to within its sector: its
            # place on the perimeter stands for it.
            seen = None
            if bump.contact_point is not None:
                self.add_touch(touch[0])
                seen = math.atan2(touch[0][1] - py, touch[0][0] - px)
            half = _half_sector(bump.angles)
            for a, p in zip(bump.angles, bump.pressed):
                if p and (seen is None or abs(math.remainder(heading + a - seen, 2 * math.pi)) > half + 0.1):
                    self.add_touch((px + self.radius * math.cos(heading + a),
                                    py + self.radius * math.sin(heading + a)))
        if scan is not None and scan is not self._scan:
            self._scan = scan
            self.has_range = True
            r = np.asarray(scan.ranges, dtype=float)
            mx, my, mth = scan_mount
            sx, sy, sh = scan_pose if scan_pose is not None else (px, py, heading)
            c, s = math.cos(sh), math.sin(sh)
            ox, oy = sx + c * mx - s * my, sy + s * mx + c * my
            ang = sh + mth + scan.angle_min + scan.angle_increment * np.arange(len(r))
            ok = np.isfinite(r) & (r <= self.range_look)
            self._range = np.c_[ox + r[ok] * np.cos(ang[ok]), oy + r[ok] * np.sin(ang[ok])]
            self._all = None

    def clear(self) -> None:
        """Forget every remembered touch."""
        self._touch = np.empty((0, 2))
        self._all = None

    # queries --------------------------------------------------------------------------------
    def points(self) -> np.ndarray:
        """Every known boundary point, (N, 2)."""
        if self._all is None:
            self._all = np.vstack([self._touch, self._range]) if len(self._range) else self._touch
        return self._all

    def near(self, position: tuple[float, float], within: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(points, distances, unit vectors from each point towards the robot) within ``within``."""
        pts = self.points()
        if not len(pts):
            return pts, np.empty(0), np.empty((0, 2))
        v = np.asarray(position, dtype=float) - pts
        d = np.hypot(v[:, 0], v[:, 1])
        sel = d <= within
        d = d[sel]
        u = v[sel] / np.maximum(d, 1e-9)[:, None]
        return pts[sel], d, u

    def swept_clear(self, position: tuple[float, float], direction: tuple[float, float],
                    clear: float = 0.99) -> bool:
        """Whether the robot's disk, swept one radius and :data:`SWEEP_AHEAD` more along the
        unit ``direction``, covers none of the known boundary points (none nearer the sweep
        than ``clear`` radii: the points of a wall the robot slides along lie at one radius).

        The book's "if the robot moves toward the goal it would not hit the obstacle"
        (McGough §4.3), for a disk. A normal read at the nearest point would not do:
        touches are sparse, and the nearest one often lies beside the robot rather than
        under it, which tilts that normal by 20° and more.
        """
        ahead = self.radius + SWEEP_AHEAD
        pts, d, _ = self.near(position, self.radius + ahead)
        if not len(d):
            return True
        gx, gy = direction
        rx, ry = pts[:, 0] - position[0], pts[:, 1] - position[1]
        along = rx * gx + ry * gy
        t = np.clip(along, 0.0, ahead)
        off_axis = np.hypot(rx - t * gx, ry - t * gy)
        return not bool(np.any((along > 0.0) & (off_axis < clear * self.radius)))

    def contact_normals(self, position: tuple[float, float], eps: float = TOUCH_EPS) -> np.ndarray:
        """Unit normals (towards the robot) of the surfaces the body touches now, (K, 2).

        Remembered points along a flat wall fan out round its normal (those a few
        centimetres to either side are within ``eps`` too), so the points are grouped: the
        nearest point stands for every point whose direction is within 25° of its own (the
        wall's normal is the nearest point's), then the nearest of the rest, and so on. A
        concave corner gives one normal per wall.
        """
        _, d, u = self.near(position, self.radius + eps)
        if not len(d):
            if self.touching and self.contact is not None:
                return np.array([self.contact[1]], dtype=float)
            return u
        return _representatives(d, u)

    def nearest(self, position: tuple[float, float]) -> tuple[float, tuple[float, float]] | None:
        """(distance, unit vector towards the robot) of the nearest known point, or None."""
        pts, d, u = self.near(position, math.inf)
        if not len(d):
            return None
        k = int(np.argmin(d))
        return float(d[k]), (float(u[k, 0]), float(u[k, 1]))

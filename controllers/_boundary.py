"""Boundary following by touch and range: the one mechanism behind Bug 1/2/3, wall
following, Pledge and Trémaux (McGough §3.14 touch ring, §4.4.2 boundary following).

The robot keeps a small local map of the boundary near it, :class:`BoundarySense`: every
point its bump ring touched (the ring's contact point, or the pressed switches' places on
the perimeter), remembered with the robot's own pose while it stays near, and the points
of its current lidar scan, when it has one. The follower then moves along the curve at
distance R + gap from those points (R the robot radius): the obstacle's configuration-space
boundary, offset by ``gap``.

- *Touching* (a remembered point within R of the centre): move along the tangent, the
  contact normal n (from the obstacle towards the robot) turned by ``side`` · 90°. Where
  several points touch (a concave corner, two overlapping shapes, a pixel staircase) the
  follower takes the tangent that enters none of them: the corner turns the robot.
- *Not touching*: orbit the nearest remembered point on the followed side at R + gap:
  round a convex corner this is the book's offset curve, on a straight wall it curves back
  in until the ring touches again. With a range sensor the nearest point is always known
  and the robot keeps its distance without touching.

``side = +1`` keeps the obstacle on the robot's left (it circles the obstacle counter-
clockwise), ``side = -1`` on its right (clockwise: the "right hand on the wall").

A physical robot cannot slide a rubber bumper along a wall: pressed into it, friction
rolls the body into the wall and pins it. So the follower never asks for motion into a
touched point (:func:`guard_direction`, used by :func:`controllers._nav.steer_twist`), and
when the robot stops making progress it backs off along the normal before going on
(``stalls`` counts those recoveries).

The follower also measures the arc length followed and the total turning of the boundary
tangent (Pledge's "sum of turns").

>>> f = BoundaryFollower(side=-1, radius=0.2)
>>> from arena.sensors.readings import Bump
>>> touch = Bump((True,), (0.0,), (1.2, 0.0), (-1.0, 0.0), (0.0, -1.0))
>>> [round(v, 6) for v in f.update((1.0, 0.0), touch)]   # wall ahead at x = 1.2: turn left
[0.0, 1.0]
>>> [round(v, 6) for v in f.update((1.0, 0.05), Bump((False,), (0.0,)))]  # lost it: orbit back
[0.242536, 0.970143]
"""

from __future__ import annotations

import math
from collections import deque
from typing import Any

import numpy as np

__all__ = ["BoundaryFollower", "BoundarySense", "contact_of", "guard_direction"]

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
                    ahead: float, clear: float = 0.99) -> bool:
        """Whether the robot's disk, swept ``ahead`` metres along the unit ``direction``,
        covers none of the known boundary points (none nearer the sweep than ``clear``
        radii: the points of a wall the robot slides along lie at one radius).

        The book's "if the robot moves toward the goal it would not hit the obstacle"
        (McGough §4.3), for a disk. A normal read at the nearest point would not do:
        touches are sparse, and the nearest one often lies beside the robot rather than
        under it, which tilts that normal by 20° and more.
        """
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


class BoundaryFollower:
    """Follows an obstacle boundary; ``update`` returns the direction to move.

    Args:
        side: +1 obstacle on the left, -1 on the right.
        radius: the robot's radius R [m].
        gap: extra distance [m] kept from the boundary when not touching it (touch only).
        gain: how strongly the orbit corrects its distance error [1/m].
        range_gap: the distance kept beyond R when a range sensor sees the boundary [m].
        sense: a shared :class:`BoundarySense` (default: the follower's own, fed by
            ``update``'s readings).
        stall_time: [s] without progress after which the robot backs off (needs ``t``).
    """

    def __init__(self, side: int, radius: float, gap: float = 0.03, gain: float = 6.0,
                 range_gap: float = 0.06, sense: BoundarySense | None = None,
                 stall_time: float = 2.0) -> None:
        if side not in (1, -1):
            raise ValueError("side must be +1 (obstacle on the left) or -1 (on the right)")
        self.side = side
        self.radius = radius
        self.gap = gap
        self.gain = gain
        self.range_gap = range_gap
        self.own_sense = sense is None
        self.sense = sense if sense is not None else BoundarySense(radius)
        self.stall_time = stall_time
        self.contact: tuple[float, float] | None = None
        self.normal: tuple[float, float] | None = None
        self.touching = False
        self.recovering = False
        self.stalls = 0
        self.arc_length = 0.0
        self.turning = 0.0   # total turning of the boundary tangent [rad], unwrapped
        self.direction: tuple[float, float] | None = None
        self._last_pos: tuple[float, float] | None = None
        self._last_tangent: float | None = None
        self._history: deque[tuple[float, float, float, float]] = deque()
        self._recover_until: float | None = None

    def start(self, contact: tuple[float, float] | None, normal: tuple[float, float]) -> None:
        """Begin following from a contact (point, normal); ``contact`` None: a range point."""
        self.contact, self.normal = contact, normal
        if contact is not None:
            self.sense.add_touch(contact)
        self.direction = (-self.side * normal[1], self.side * normal[0])
        self.arc_length = 0.0
        self.turning = 0.0
        self._last_pos = None
        self._last_tangent = None
        self._history.clear()
        self._recover_until = None
        self.recovering = False

    def flip(self) -> None:
        """Follow the same boundary the other way round."""
        self.side = -self.side
        self._last_tangent = None
        if self.direction is not None:
            self.direction = (-self.direction[0], -self.direction[1])

    @property
    def keep_distance(self) -> float:
        """The distance from the boundary the follower keeps beyond R [m]."""
        return self.range_gap if self.sense.has_range else self.gap

    def estimated_normal(self, position: tuple[float, float]) -> tuple[float, float] | None:
        """The boundary normal at the robot: from the nearest known point towards it."""
        near = self.sense.nearest(position)
        if near is not None:
            return near[1]
        return self.normal

    def _followed(self, position: tuple[float, float], pts: np.ndarray, d: np.ndarray,
                  u: np.ndarray) -> np.ndarray:
        """Mask of the points on the followed side of the direction of travel (ahead included)."""
        if self.direction is None or not len(d):
            return np.ones(len(d), dtype=bool)
        dx, dy = self.direction
        vx, vy = -u[:, 0], -u[:, 1]                     # towards the point
        ang = np.arctan2(dx * vy - dy * vx, dx * vx + dy * vy)
        return self.side * ang >= -math.radians(50.0)

    def update(self, position: tuple[float, float], bump: Any = None, heading: float = 0.0,
               scan: Any = None, t: float | None = None,
               scan_mount: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> tuple[float, float]:
        """Unit world direction of motion for this step (also updates arc length, turning)."""
        px, py = float(position[0]), float(position[1])
        if self._last_pos is not None:
            self.arc_length += math.hypot(px - self._last_pos[0], py - self._last_pos[1])
        self._last_pos = (px, py)
        if self.own_sense:
            self.sense.update((px, py), heading, bump, scan, scan_mount)
        R = self.radius
        keep = self.keep_distance
        pts, d, u = self.sense.near((px, py), R + keep + 1.0)
        if not len(d):
            pts, d, u = self.sense.near((px, py), math.inf)
        if not len(d):
            self.touching = False
            return self.direction or (math.cos(heading), math.sin(heading))
        s = self.side
        contact = d <= R + TOUCH_EPS
        self.touching = bool(contact.any()) or self.sense.touching
        if self._recovering(t, px, py, heading, d, u):
            k = int(np.argmin(d))
            self.recovering = True
            return (float(u[k, 0]), float(u[k, 1]))
        self.recovering = False
        if contact.any():
            # the tangent of a touched surface that enters none of the touched surfaces
            ci = np.nonzero(contact)[0]
            uc = _representatives(d[ci], u[ci])
            tang = np.c_[-s * uc[:, 1], s * uc[:, 0]]
            worst = (tang @ uc.T).min(axis=1)
            k = int(np.argmax(worst))
            nx, ny = float(uc[k, 0]), float(uc[k, 1])
            tx, ty = float(tang[k, 0]), float(tang[k, 1])
            dx, dy = tx, ty
            ck = ci[int(np.argmax(u[ci] @ uc[k]))]
            self.contact = (float(pts[ck, 0]), float(pts[ck, 1]))
        else:
            side = self._followed((px, py), pts, d, u)
            if not side.any():
                side = np.ones(len(d), dtype=bool)
            ks = np.nonzero(side)[0]
            k = int(ks[np.argmin(d[ks])])
            nx, ny = float(u[k, 0]), float(u[k, 1])
            tx, ty = -s * ny, s * nx
            want = R + keep
            if not side.all():
                # a passage narrower than twice the distance kept: keep to its middle
                d_other = float(d[~side].min())
                if d_other + float(d[k]) < 2.0 * want:
                    want = 0.5 * (d_other + float(d[k]))
            err = max(-1.5, min(1.5, self.gain * (want - float(d[k]))))  # > 0: too close
            dx, dy = tx + err * nx, ty + err * ny
            self.contact = (float(pts[k, 0]), float(pts[k, 1]))
        self.normal = (nx, ny)
        norm = math.hypot(dx, dy) or 1.0
        dx, dy = dx / norm, dy / norm
        a = math.atan2(ty, tx)
        if self._last_tangent is not None:
            self.turning += math.remainder(a - self._last_tangent, 2 * math.pi)
        self._last_tangent = a
        self.direction = (dx, dy)
        return (dx, dy)

    def _recovering(self, t: float | None, px: float, py: float, heading: float,
                    d: np.ndarray, u: np.ndarray) -> bool:
        """Stall watch: no progress for ``stall_time`` → back off along the normal a while."""
        if t is None:
            return False
        if self._recover_until is not None:
            if t < self._recover_until:
                return True
            self._recover_until = None
            self._history.clear()
        h = self._history
        h.append((t, px, py, heading))
        while h and t - h[0][0] > self.stall_time:
            h.popleft()
        t0, x0, y0, th0 = h[0]
        if t - t0 >= self.stall_time - 1e-9 and math.hypot(px - x0, py - y0) < 0.03 and \
                abs(math.remainder(heading - th0, 2 * math.pi)) < 0.3:
            self.stalls += 1
            self._recover_until = t + 0.6
            h.clear()
            return True
        return False

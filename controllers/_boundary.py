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

from ._boundary_sense import TOUCH_EPS, BoundarySense, _representatives, contact_of, guard_direction

__all__ = ["BoundaryFollower", "BoundarySense", "contact_of", "guard_direction"]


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

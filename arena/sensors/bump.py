"""Bump (touch) ring: ``count`` switches around the body perimeter (McGough §3.14, §8.4.1,
Veranda's touch ring §22.6.2).

Switch i sits at body-frame angle ``start + i (end - start)/(count - 1)`` and covers the
sector of half-width ``sector_deg/2`` around it (default: half the spacing, so a full ring
leaves no gap). After every physics step the ring reads the robot's pymunk contacts
(``body.each_arbiter``): a switch is pressed while a contact point lies in its sector.
``debounce`` [s] is the software debounce of §8.4.1: a switch's output changes only once
its raw state has held that long.

The reading also gives the deepest contact's world point and the obstacle boundary's unit
normal there (pointing from the obstacle towards the robot) and tangent (the normal turned
by +90°), as §3.14 derives them for boundary following.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..config.schema import Ctx, Field, Mapping, Number, angle_deg
from ..config.registry import SENSORS
from .base import Sensor, common_fields
from .range import ring_angles
from .readings import Bump

__all__ = ["BumpRing"]


def _check(out: dict, ctx: Ctx) -> None:
    if out["end"] < out["start"] or out["end"] - out["start"] > 2 * math.pi + 1e-9:
        raise Ctx(ctx.file, f"{ctx.path}.end_deg", ctx.line).error(
            "expected start_deg <= end_deg <= start_deg + 360", math.degrees(out["end"]))


SCHEMA = Mapping({
    **common_fields(None),
    "count": Field(Number(integer=True, gt=0, le=1_000), 8, "number of switches"),
    "start_deg": Field(angle_deg(), 0.0, "body-frame angle of switch 0"),
    "end_deg": Field(angle_deg(), 315.0, "angle of the last switch"),
    "sector_deg": Field(Number(gt=0, le=360), None, "width each switch covers (default: the spacing)"),
    "debounce": Field(Number(ge=0, le="1 h"), 0.0, "[s] a switch changes only after its raw state held this long"),
}, name="bump ring", check_extra=_check)


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + math.pi) % (2 * math.pi) - math.pi


@SENSORS.register("bump_ring", SCHEMA)
class BumpRing(Sensor):
    """Reading: :class:`~arena.sensors.readings.Bump` ``(pressed, angles, contact_point,
    normal, tangent)``; ``pressed[i]`` for the switch at body-frame ``angles[i]``; the
    last three are None without contact."""

    def __init__(self, name: str, params: dict[str, Any], rng: np.random.Generator) -> None:
        super().__init__(name, params, rng)
        count = params["count"]
        self.angles = ring_angles(count, params["start"], params["end"])
        if params.get("sector") is not None:   # an unset `_deg` key keeps its name (None)
            width = params["sector"]
        elif count > 1:
            width = (params["end"] - params["start"]) / (count - 1)
        else:
            width = 2 * math.pi
        self.half_width = width / 2.0
        self.state = np.zeros(count, dtype=bool)
        self._raw = np.zeros(count, dtype=bool)
        self._held = np.zeros(count, dtype=np.int64)
        self._debounce_steps = 0
        self._contact: tuple[tuple[float, float], tuple[float, float]] | None = None
        self._angle_tuple = tuple(float(a) for a in self.angles + self.mount[2])
        self._idle = True            # no contact and every switch released
        self._cached: Bump | None = None

    def attach(self, robot: Any, dt: float) -> None:
        super().attach(robot, dt)
        self._debounce_steps = int(round(self.params["debounce"] / dt))

    def _contacts(self) -> list[tuple[float, float, float, float, float]]:
        """(x, y, nx, ny, depth) of every contact point; normal from obstacle to robot."""
        shape = self.robot.shape
        found: list[tuple[float, float, float, float, float]] = []

        def visit(arbiter: Any) -> None:
            a, b = arbiter.shapes
            if (a is not shape and b is not shape) or a.sensor or b.sensor:
                return   # another shape of the body, or a trigger region (no touch)
            cps = arbiter.contact_point_set
            # pymunk's normal points from shapes[0] to shapes[1]
            sign = -1.0 if a is shape else 1.0
            nx, ny = sign * cps.normal.x, sign * cps.normal.y
            for p in cps.points:
                found.append((0.5 * (p.point_a.x + p.point_b.x), 0.5 * (p.point_a.y + p.point_b.y),
                              nx, ny, -p.distance))

        self.robot.body.each_arbiter(visit)
        return found

    def after_physics(self, frame: Any) -> None:
        contacts = self._contacts()
        if not contacts and self._idle:
            return   # nothing touches and nothing is pending: the common case, kept cheap
        raw = np.zeros_like(self._raw)
        self._contact = None
        if contacts:
            c = np.array(contacts)
            bx, by, th = frame.poses[self.index]
            th += self.mount[2]
            bearing = np.arctan2(c[:, 1] - by, c[:, 0] - bx) - th
            diff = np.abs(_wrap(bearing[:, None] - (self.angles[None, :])))
            raw = np.any(diff <= self.half_width + 1e-12, axis=0)
            k = int(np.argmax(c[:, 4]))
            self._contact = ((float(c[k, 0]), float(c[k, 1])), (float(c[k, 2]), float(c[k, 3])))
        if self._debounce_steps <= 0:
            self.state = raw
        else:
            same = raw == self._raw
            self._held = np.where(same, self._held + 1, 1)
            change = (raw != self.state) & (self._held >= self._debounce_steps)
            self.state = np.where(change, raw, self.state)
        self._raw = raw
        self._idle = not contacts and not self.state.any()
        self._cached = None

    def sample(self, frame: Any) -> Bump:
        if self._cached is not None:   # unchanged since the last sample (readings are immutable)
            return self._cached
        pressed = tuple(bool(v) for v in self.state)
        if self._contact is None or not any(pressed):
            reading = Bump(pressed, self._angle_tuple)
        else:
            point, (nx, ny) = self._contact
            norm = math.hypot(nx, ny) or 1.0
            nx, ny = nx / norm, ny / norm
            reading = Bump(pressed, self._angle_tuple, point, (nx, ny), (-ny, nx))
        self._cached = reading
        return reading

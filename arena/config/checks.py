"""Checks across a scenario, made when it is loaded: what the schema of one key cannot see.

Robots start inside the world, off the obstacles and the border, and apart from each other;
each section a service added checks itself against the scenario (the game: every rule names
what the scenario has, every end condition can be met; :func:`check_sections`). So
``arena validate`` is complete, and a scenario that loads builds.

>>> from arena.config import load_scenario_text
>>> load_scenario_text('''
... world: {size: [4, 3], obstacles: [{type: circle, center: [1, 1], radius: 0.5}]}
... robots:
...   - {pose: [1.2, 1, 0], model: {shape: {type: circle, radius: 0.2},
...      drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}
... ''')
Traceback (most recent call last):
...
arena.errors.ConfigError: <string>:4: robots[0].pose: robot 'r1' (radius 0.2) at (1.2, 1) overlaps obstacle 'obstacle0' (circle, line 2), found a list of 2 items
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import shapely

from .registry import BEHAVIORS, SECTIONS
from .robot import RobotSpec
from .world import WorldSpec

__all__ = ["check_placement", "check_sections", "check_behaviors"]


def check_placement(world: WorldSpec, robots: Sequence[RobotSpec]) -> None:
    """Every robot inside the world rectangle (on its edge too when there is no border),
    clear of obstacles and the border, and of the robots before it."""
    x0, y0, x1, y1 = world.bounds
    placed: list[tuple[str, float, float, float]] = []
    moving = [(o.name, o.shape.circle() or o.shape.geometry()) for o in world.moving_obstacles]
    for robot in robots:
        x, y, _ = robot.pose
        radius = robot.model.shape.bounding_radius
        where = robot.source.child("pose")
        if not (x0 <= x <= x1 and y0 <= y <= y1):
            raise where.error(f"robot {robot.name!r} is outside the world ({_extent(world)})", [x, y])
        if not world.is_free(x, y, radius):
            raise where.error(f"robot {robot.name!r} (radius {radius:g}) at ({x:g}, {y:g}) overlaps "
                              f"{_what_overlaps(world, x, y, radius)}", [x, y])
        disk = shapely.Point(x, y).buffer(radius, quad_segs=16)
        for obstacle in world.movable_obstacles:     # the free space has only static ones
            if disk.intersects(obstacle.shape.geometry()):
                raise where.error(f"robot {robot.name!r} (radius {radius:g}) at ({x:g}, {y:g}) overlaps "
                                  f"movable obstacle {obstacle.name!r}", [x, y])
        for name, ox, oy, r in placed:
            if math.hypot(ox - x, oy - y) < r + radius:
                raise where.error(f"robot {robot.name!r} overlaps robot {name!r}", [x, y])
        for name, outline in moving:
            gap = (math.hypot(outline[0] - x, outline[1] - y) - outline[2] if isinstance(outline, tuple)
                   else outline.distance(shapely.Point(x, y)))
            if gap < radius:
                raise where.error(f"robot {robot.name!r} overlaps the moving obstacle {name!r} where it starts", [x, y])
        placed.append((robot.name, x, y, radius))


def _extent(world: WorldSpec) -> str:
    """The world rectangle in words: its size, and where it lies unless at the origin."""
    (w, h), (x0, y0) = world.size, world.origin
    text = f"size {w:g} x {h:g}"
    if (x0, y0) != (0.0, 0.0):
        text += f" from ({x0:g}, {y0:g}) to ({x0 + w:g}, {y0 + h:g})"
    return text


def _what_overlaps(world: WorldSpec, x: float, y: float, radius: float) -> str:
    """What a disk that is not free touches, in words (asked only to word an error)."""
    disk = shapely.Point(x, y).buffer(radius, quad_segs=16)
    for obstacle in world.static_obstacles:
        if disk.intersects(world.static_geometry(obstacle)):
            where = obstacle.source
            line = f", line {where.line}" if where.line is not None else ""
            return f"obstacle {obstacle.name!r} ({obstacle.shape.type_name}{line})"
    if world.map is not None and disk.intersects(world.obstacle_geometry):
        return "an occupied cell of the map"
    return "the border"


def check_sections(sections: Mapping[str, Any], scenario: Any) -> None:
    """Each section's own check against the whole scenario: the registered class's
    ``check(section, scenario)`` (raises :class:`~arena.errors.ConfigError` where it is wrong)."""
    for name, section in sections.items():
        check = getattr(SECTIONS.get(name), "check", None)
        if check is not None:
            check(section, scenario)


def check_behaviors(scenario: Any) -> None:
    """Each behaviour's own check against the whole scenario (e.g. ``follow`` names a robot
    or a moving obstacle the scenario has): the registered class's ``check(spec, where, scenario)``."""
    owners = [(o.behavior, o.source) for o in scenario.world.obstacles if o.behavior is not None]
    owners += [(r.behavior, r.source) for r in scenario.robots if r.behavior is not None]
    for spec, source in owners:
        BEHAVIORS.get(spec.type).check(spec, source.child("behavior"), scenario)

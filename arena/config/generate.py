"""Worlds generated per episode: ``world.generate:`` draws obstacles from the run's seed.

.. code-block:: yaml

    world:
      size: [10, 8]
      generate:
        count: 12                          # obstacles to place
        shapes: {rect: 2, circle: 1, polygon: 1, line: 1}   # relative weights of the kinds
        size: [0.3, 1.2]                   # [min, max] m: extent of each (side, diameter, length)
        region: [1, 1, 9, 7]               # [x0, y0, x1, y1]: where they go (default the world)
        clearance: 0.4                     # m kept free around every robot's start and goals
        gap: 0.1                           # m between two generated obstacles
        seed: null                         # a fixed layout; default the run's seed

Each obstacle is drawn (kind by weight, size, centre, heading) and kept if it lies inside the
region, at least ``gap`` from the obstacles placed before it, and clear by ``clearance`` of
every robot's disc at its start and at its goals and of every moving obstacle where it
starts; it is drawn again otherwise, up to ``attempts`` times, then left out (the run's
``generated`` event says how many were placed). So a generated world never has a robot
inside an obstacle, and the same seed gives the same world.

The generator draws the kind, the centre, the extent and the heading; the shape class of the
kind draws the rest (a :class:`Draw` hands it all of that and the stream) in its classmethod
``random``: rectangles have a side of the drawn size and a second side drawn likewise;
circles that diameter; polygons are convex, 3 to 7 corners on a circle of that diameter;
lines one or two segments of that total length. The kinds it can draw are the registered
shapes with a ``generate_rank`` (:func:`generated_kinds`); so a new shape that should be
generated says so in its own module, and nothing here changes.

>>> from arena.config import load_scenario_text
>>> spec = load_scenario_text('''
... world: {size: [6, 4], generate: {count: 5, shapes: {rect: 1, line: 1}, size: [0.3, 0.8]}}
... robots:
...   - {pose: [1, 1, 0], goal: [5, 3], model: {shape: {type: circle, radius: 0.2},
...      drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}
... ''')
>>> shapes = place_obstacles(spec.world, spec.robots, seed=3)
>>> len(shapes), {s.type_name for s in shapes} <= {"rect", "line"}, shapes == place_obstacles(spec.world, spec.robots, 3)
(5, True, True)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Sequence

import numpy as np
import shapely
from shapely.geometry import box

from .registry import SHAPES
from .schema import Ctx, Field, Mapping, Number, Vec
from .specs import Build, Source, spec_dict

__all__ = ["GenerateSpec", "GENERATE_SCHEMA", "Draw", "generated_kinds", "place_obstacles", "GENERATE_STREAM"]

#: the spawn key of the generator's random stream under the run's seed
GENERATE_STREAM = 2**31 - 2


def generated_kinds() -> tuple[str, ...]:
    """The shape types the generator draws: the registered shapes whose class has a
    ``generate_rank``, lowest rank first (the order a weighted draw lays the kinds out in, so
    part of every generated world; ties go by name).

    >>> generated_kinds()
    ('rect', 'circle', 'polygon', 'line')
    """
    ranks = {name: getattr(SHAPES.get(name), "generate_rank", None) for name in SHAPES.names()}
    return tuple(name for _, name in sorted((r, name) for name, r in ranks.items() if r is not None))


def _check(out: dict, ctx: Ctx) -> None:
    lo, hi = out["size"]
    if lo > hi:
        raise ctx.child("size", {}).error("size must be [min, max] with min <= max", [lo, hi])
    weights, kinds = out["shapes"], generated_kinds()
    for name, w in weights.items():
        if name not in kinds:
            raise ctx.child("shapes", {}).error(f"unknown shape {name!r}; the generator draws: {', '.join(kinds)}")
        Number(ge=0).check(w, ctx.child("shapes", {}).child(name, {}))
    if not any(w > 0 for w in weights.values()):
        raise ctx.child("shapes", {}).error("at least one shape needs a weight above 0")
    region = out["region"]
    if region is not None and not (region[0] < region[2] and region[1] < region[3]):
        raise ctx.child("region", {}).error("region must be [x0, y0, x1, y1] with x0 < x1 and y0 < y1", list(region))


class _Weights(Mapping):
    """``{kind: weight}`` with any of :func:`generated_kinds` as keys (checked in ``_check``)."""

    def __init__(self) -> None:
        super().__init__({}, name="shapes")

    def check(self, value: Any, ctx: Ctx) -> Any:
        if not isinstance(value, dict) or not value:
            raise self.fail(ctx, value, "a mapping of shape kinds to weights, e.g. {rect: 2, circle: 1}")
        return {str(k): v for k, v in value.items()}


_FIELDS = {
    "count": Field(Number(integer=True, ge=0, le=10_000), doc="obstacles to place (as many as a world may have)"),
    "shapes": Field(_Weights(), {"rect": 1.0, "circle": 1.0},
                    "relative weights of the shape kinds (rect, circle, polygon, line)"),
    "size": Field(Vec(2, Number(ge="1 mm", le="1 km")), (0.3, 1.0), "[min, max] m: each obstacle's extent"),
    "region": Field(Vec(4), None, "[x0, y0, x1, y1] m: where they go; default the world"),
    "clearance": Field(Number(ge=0, le="1 km"), 0.3, "[m] kept free around each robot's start and goals"),
    "gap": Field(Number(ge=0, le="1 km"), 0.1, "[m] between two generated obstacles"),
    "thickness": Field(Number(ge="1 mm", le="100 m"), 0.1, "[m] of generated lines"),
    "attempts": Field(Number(integer=True, ge=1, le=10_000), 100, "draws per obstacle before it is left out"),
    "seed": Field(Number(integer=True, ge=0, le=2 ** 63 - 1), None, "a fixed layout; default the run's seed"),
}


@dataclass(frozen=True)
class GenerateSpec:
    """A world's ``generate:`` section (see the module docstring)."""

    count: int
    shapes: MappingProxyType = field(default_factory=lambda: MappingProxyType({"rect": 1.0, "circle": 1.0}))
    size: tuple[float, float] = (0.3, 1.0)
    region: tuple[float, float, float, float] | None = None
    clearance: float = 0.3
    gap: float = 0.1
    thickness: float = 0.1
    attempts: int = 100
    seed: int | None = None
    source: Source = field(default_factory=Source, compare=False)

    @classmethod
    def build(cls, checked: dict, source: Source) -> "GenerateSpec":
        return cls(count=checked["count"], shapes=MappingProxyType({k: float(v) for k, v in checked["shapes"].items()}),
                   size=tuple(checked["size"]), region=checked["region"], clearance=checked["clearance"],
                   gap=checked["gap"], thickness=checked["thickness"], attempts=checked["attempts"],
                   seed=checked["seed"], source=source)

    def to_dict(self) -> dict[str, Any]:
        out = spec_dict(self, Mapping(_FIELDS), skip=("shapes",))
        out["shapes"] = dict(self.shapes)
        return out

    def __eq__(self, other: object) -> bool:
        return isinstance(other, GenerateSpec) and self.to_dict() == other.to_dict()

    __hash__ = None  # type: ignore[assignment]


GENERATE_SCHEMA = Build(Mapping(_FIELDS, name="generate", check_extra=_check), GenerateSpec.build)


# drawing ----------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Draw:
    """One obstacle being generated: what the generator drew for it, and the stream a shape's
    ``random(draw)`` draws the rest from. What a shape draws, and in which order, is part of
    every world generated with its kind: change it and those worlds change.

    >>> d = Draw(np.random.default_rng(0), (1.0, 2.0), 0.5, 0.0, (0.3, 0.8), 0.1)
    >>> 0.3 <= d.another_size() <= 0.8
    True
    """

    rng: np.random.Generator
    #: [m] where the obstacle goes
    center: tuple[float, float]
    #: [m] its extent, drawn from ``size_range`` (a side, a diameter, a length)
    size: float
    #: [rad] its heading, drawn from [0, pi)
    heading: float
    #: [m] the section's ``size``: [min, max] extent
    size_range: tuple[float, float]
    #: [m] the section's ``thickness`` (of lines)
    thickness: float

    def another_size(self) -> float:
        """A second extent drawn from ``size_range`` (a rectangle's other side)."""
        lo, hi = self.size_range
        return float(self.rng.uniform(lo, hi))


def _draw_shape(cls: Any, rng: np.random.Generator, lo: float, hi: float, cx: float, cy: float,
                thickness: float) -> Any:
    # extent, then heading, then whatever the kind draws: this order is every generated world's
    s = float(rng.uniform(lo, hi))
    heading = float(rng.uniform(0.0, math.pi))
    return cls.random(Draw(rng, (cx, cy), s, heading, (lo, hi), float(thickness)))


def _keep_out(world: Any, robots: Sequence[Any], clearance: float) -> Any:
    """Where no generated obstacle may reach: each robot's disc at its start and at its
    goals, widened by ``clearance``, and the moving obstacles where they start."""
    discs = []
    for robot in robots:
        # a 64-gon round the disc (its edges' midpoints on the circle), so it holds the disc
        r = (robot.model.shape.bounding_radius + clearance) / math.cos(math.pi / 64)
        for x, y in [(robot.pose.x, robot.pose.y), *robot.goal_sequence]:
            discs.append(shapely.Point(x, y).buffer(r, quad_segs=16))
    for obstacle in world.moving_obstacles:
        discs.append(obstacle.shape.geometry().buffer(clearance))
    return shapely.union_all(discs) if discs else shapely.Polygon()


def place_obstacles(world: Any, robots: Sequence[Any], seed: int) -> list[Any]:
    """The obstacle shapes the ``generate`` section of ``world`` (a
    :class:`~arena.config.world.WorldSpec`) draws from ``seed`` (or its own ``seed``) for
    ``robots`` (their :class:`~arena.config.robot.RobotSpec`), in order; fewer than
    ``count`` when some did not fit (see the module docstring). None without the section."""
    gen: GenerateSpec | None = world.generate
    if gen is None:
        return []
    stream = np.random.SeedSequence(gen.seed) if gen.seed is not None else np.random.SeedSequence(
        seed, spawn_key=(GENERATE_STREAM,))
    rng = np.random.default_rng(stream)
    wx0, wy0, wx1, wy1 = world.bounds
    x0, y0, x1, y1 = gen.region if gen.region is not None else (wx0, wy0, wx1, wy1)
    inside = box(max(x0, wx0), max(y0, wy0), min(x1, wx1), min(y1, wy1))
    shapely.prepare(inside)
    blocked = _keep_out(world, robots, gen.clearance)
    shapely.prepare(blocked)
    names = [k for k in generated_kinds() if gen.shapes.get(k, 0.0) > 0.0]
    kinds = [SHAPES.get(k) for k in names]
    weights = np.array([gen.shapes[k] for k in names], dtype=np.float64)
    cumulative = np.cumsum(weights / weights.sum())
    lo, hi = gen.size
    placed: list[Any] = []
    shapes: list[Any] = []
    for _ in range(gen.count):
        for _ in range(gen.attempts):
            kind = kinds[min(int(np.searchsorted(cumulative, rng.random(), side="right")), len(kinds) - 1)]
            cx, cy = float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1))
            shape = _draw_shape(kind, rng, lo, hi, cx, cy, gen.thickness)
            geom = shape.geometry(segments=64)
            if not inside.contains(geom) or blocked.intersects(geom):
                continue
            if placed and float(shapely.distance(geom, placed).min()) < gen.gap:
                continue
            placed.append(geom)
            shapes.append(shape)
            break
    return shapes

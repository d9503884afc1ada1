"""Seeds that mean something: a scenario's ``randomize:`` section, drawn afresh for each seed.

Without it a scenario whose sensors have no noise runs the same way whatever the seed, so
a batch over seeds repeats one run. With it, each seed draws (from its own stream, apart
from the sensors' and controllers' streams) the robots' start poses and goals, a jitter of
the static obstacles, and a sensor-noise preset:

.. code-block:: yaml

    randomize:
      start: free              # anywhere free (or a region [x0, y0, x1, y1]; absent: the file's)
      goal: [8, 1, 11, 7]      # uniform in the region, among free places
      clearance: 0.1           # [m] kept from obstacles and the border beyond the robot radius
      min_distance: 3          # [m] between a robot's start and goal
      connected: true          # goal in the piece of free space the robot starts in
      jitter: 0.15             # [m] each static obstacle moved by up to this
      turn_deg: 10             # and turned by up to this about its centre
      noise: low               # range sensors: none | low | medium | high (absent: the file's)
      robots: [r1]             # default: every robot

A drawn goal replaces the robot's ``goal`` (or its several ``goals``); obstacles that move
(movable, or with a ``behavior``) keep their place. Everything is a pure function of the
scenario, the section and the seed
(:func:`randomized`): the obstacles are jittered first, then each robot's start and goal are
drawn uniformly from the region shrunk by its radius and the clearance (rejection sampling,
so uniform over the free area), keeping clear of the robots placed before it. The start
heading is uniform too. The section registers itself (:data:`~arena.config.registry.SECTIONS`):
its :meth:`Randomize.prepare` is what a :class:`~arena.sim.Simulation` applies for its seed
before it builds anything, and :meth:`Randomize.check` draws once at load, so a scenario
that cannot be sampled fails with a ``ConfigError``.

>>> from arena.config import load_scenario_text
>>> spec = load_scenario_text('''
... world: {size: [6, 4], obstacles: [{type: circle, center: [3, 2], radius: 0.8}]}
... randomize: {start: [0.5, 0.5, 2, 3.5], goal: [4, 0.5, 5.5, 3.5], jitter: 0.2}
... robots:
...   - {name: r1, pose: [1, 2, 0], goal: [5, 2], model: {shape: {type: circle, radius: 0.2},
...      drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}
... ''')
>>> a, b = randomized(spec, 1), randomized(spec, 2)
>>> a.robots[0].pose != b.robots[0].pose, randomized(spec, 1).robots[0].pose == a.robots[0].pose
(True, True)
>>> 0.5 <= a.robots[0].pose.x <= 2.0 and 4.0 <= a.robots[0].goal[0] <= 5.5
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import shapely
from shapely.geometry import Point, box

from ..geometry import Pose
from .registry import SECTIONS, SHAPES
from .schema import Bool, Ctx, Either, Field, ListOf, Mapping, Number, Str, Vec
from .specs import Build, Source, frozen, spec_dict

__all__ = ["RandomizeSpec", "Randomize", "RANDOMIZE_SCHEMA", "NOISE_PRESETS", "randomized"]

#: range-sensor noise presets (the ``noise`` key of lidar, sonar and IR): none, an IR-class
#: sensor, an RPLIDAR-class one (1 cm, 1 % dropouts), a poor one
NOISE_PRESETS: dict[str, dict[str, Any]] = {
    "none": {"sigma": 0.0, "proportional": False, "dropout": 0.0},
    "low": {"sigma": 0.005, "proportional": False, "dropout": 0.0},
    "medium": {"sigma": 0.01, "proportional": False, "dropout": 0.01},
    "high": {"sigma": 0.03, "proportional": False, "dropout": 0.03},
}
_RANGE_SENSORS = ("lidar", "sonar", "ir")
_SALT = 0x72616E64        # the randomize stream: SeedSequence([seed, _SALT]), apart from the run's
_TRIES = 2000


def _region() -> Either:
    return Either((Str(choices=("free",)), Vec(4)), "'free' or a region [x0, y0, x1, y1]")


@dataclass(frozen=True)
class RandomizeSpec:
    """A validated ``randomize:`` section (see the module docstring)."""

    start: Any = None              # None (the file's), "free" or (x0, y0, x1, y1)
    goal: Any = None
    clearance: float = 0.1
    min_distance: float = 0.0
    connected: bool = True
    jitter: float = 0.0
    turn: float = 0.0              # [rad] (the file's turn_deg)
    noise: str | None = None
    robots: tuple[str, ...] | None = None
    source: Source = field(default_factory=Source, compare=False)

    @classmethod
    def build(cls, checked: dict, source: Source) -> "RandomizeSpec":
        robots = checked["robots"]
        return cls(checked["start"], checked["goal"], checked["clearance"], checked["min_distance"],
                   checked["connected"], checked["jitter"], checked["turn"], checked["noise"],
                   tuple(robots) if robots is not None else None, source)

    def to_dict(self) -> dict[str, Any]:
        return spec_dict(self, _FIELDS)


_FIELDS = Mapping({
    "start": Field(_region(), None, "start poses: 'free' or [x0, y0, x1, y1]; absent: the file's"),
    "goal": Field(_region(), None, "goals: 'free' or [x0, y0, x1, y1]; absent: the file's"),
    "clearance": Field(Number(ge=0, le="1 km"), 0.1, "[m] from obstacles and the border, beyond the robot radius"),
    "min_distance": Field(Number(ge=0, le="10 km"), 0.0, "[m] between a robot's start and its goal"),
    "connected": Field(Bool(), True, "the goal in the piece of free space the robot starts in"),
    "jitter": Field(Number(ge=0, le="1 km"), 0.0, "[m] static obstacles moved by up to this"),
    "turn_deg": Field(Number(ge=0, le=180), 0.0, "[deg] and turned by up to this"),
    "noise": Field(Str(choices=tuple(NOISE_PRESETS)), None, "range-sensor noise preset"),
    "robots": Field(ListOf(Str(), min_len=1), None, "robots to place (default: every robot)"),
}, name="randomize")
RANDOMIZE_SCHEMA = Build(_FIELDS, RandomizeSpec.build)


# the draws ------------------------------------------------------------------------------------

def _moved(shape: Any, dx: float, dy: float, turn: float) -> Any:
    """``shape`` turned by ``turn`` [rad] about its centre and moved by (dx, dy)."""
    d = shape.to_dict()
    kind = d.pop("type")
    c, s = math.cos(turn), math.sin(turn)
    if "points" in d:
        pts = np.asarray(d["points"], dtype=float)
        cx, cy = pts.mean(axis=0)
        rel = pts - (cx, cy)
        d["points"] = [(float(cx + dx + c * x - s * y), float(cy + dy + s * x + c * y)) for x, y in rel]
    if "center" in d:
        d["center"] = (float(d["center"][0] + dx), float(d["center"][1] + dy))
    if "heading_deg" in d:
        d["heading"] = math.radians(d.pop("heading_deg")) + turn
    return SHAPES.get(kind).from_config(d)


def _in_region(region: Any, world: Any, margin: float) -> Any:
    """The region (shapely) a centre may be drawn from: free, ``margin`` off obstacles and
    (with a border) the world's edges."""
    x0, y0, x1, y1 = world.bounds          # origin .. origin + size
    inner = box(x0 + margin, y0 + margin, x1 - margin, y1 - margin) if world.border else box(x0, y0, x1, y1)
    area = inner if region == "free" else inner.intersection(box(*region))
    geom = world.obstacle_geometry
    if not geom.is_empty:
        area = area.difference(geom.buffer(margin, quad_segs=8))
    return area


def _draw(rng: np.random.Generator, area: Any, ok=lambda x, y: True) -> tuple[float, float] | None:
    """A point uniform over ``area`` (rejection sampling in its bounds) passing ``ok``."""
    if area.is_empty or area.area <= 0.0:
        return None
    x0, y0, x1, y1 = area.bounds
    shapely.prepare(area)
    for _ in range(_TRIES):
        x, y = float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1))
        if shapely.contains_xy(area, x, y) and ok(x, y):
            return (x, y)
    return None


def _piece(area: Any, x: float, y: float) -> Any:
    """The connected piece of ``area`` that holds (x, y)."""
    for part in getattr(area, "geoms", [area]):
        if part.covers(Point(x, y)):
            return part
    return area


def randomized(scenario: Any, seed: int, spec: RandomizeSpec | None = None) -> Any:
    """The scenario with its ``randomize`` section (or ``spec``) drawn for ``seed``.

    Raises:
        ConfigError: no free place (a start or goal) could be drawn.
    """
    spec = spec if spec is not None else scenario.sections.get("randomize")
    if spec is None:
        return scenario
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), _SALT]))
    world = scenario.world
    robots = list(scenario.robots)
    chosen = [i for i, r in enumerate(robots) if spec.robots is None or r.name in spec.robots]
    # 1. obstacles: each static one moved by up to `jitter`, turned by up to `turn`
    if spec.jitter > 0.0 or spec.turn > 0.0:
        for _ in range(50):
            obstacles = []
            for o in world.obstacles:
                if o.movable or o.behavior is not None:   # what moves keeps its own start
                    obstacles.append(o)
                    continue
                r, a = spec.jitter * math.sqrt(rng.random()), rng.uniform(0.0, 2.0 * math.pi)
                turn = float(rng.uniform(-spec.turn, spec.turn))
                obstacles.append(replace(o, shape=_moved(o.shape, r * math.cos(a), r * math.sin(a), turn)))
            moved = replace(world, obstacles=tuple(obstacles))
            # robots that keep the file's pose must still stand free
            if all(moved.is_free(robots[i].pose.x, robots[i].pose.y, robots[i].model.shape.bounding_radius)
                   for i in range(len(robots)) if spec.start is None or i not in chosen):
                world = moved
                break
    # 2. starts and goals, robot by robot, clear of the robots placed before
    placed: list[tuple[float, float, float]] = [
        (r.pose.x, r.pose.y, r.model.shape.bounding_radius) for i, r in enumerate(robots)
        if spec.start is None or i not in chosen]
    for i in chosen:
        robot = robots[i]
        radius = robot.model.shape.bounding_radius
        margin = radius + spec.clearance
        pose, goal = robot.pose, robot.goal

        def clear(x: float, y: float) -> bool:
            return all(math.hypot(x - px, y - py) >= pr + radius + spec.clearance for px, py, pr in placed)

        if spec.start is not None:
            area = _in_region(spec.start, world, margin)
            p = _draw(rng, area, clear)
            if p is None:
                raise spec.source.child("start").error(
                    f"no free start for robot {robot.name!r} (radius {radius:g}, clearance {spec.clearance:g}) "
                    f"in {spec.start!r} for seed {seed}")
            pose = Pose(p[0], p[1], float(rng.uniform(-math.pi, math.pi)))
        placed.append((pose.x, pose.y, radius))
        if spec.goal is not None:
            area = _in_region(spec.goal, world, margin)
            if spec.connected:
                free = _in_region("free", world, radius)
                area = area.intersection(_piece(free, pose.x, pose.y))
            q = _draw(rng, area, lambda x, y: math.hypot(x - pose.x, y - pose.y) >= spec.min_distance)
            if q is None:
                raise spec.source.child("goal").error(
                    f"no goal for robot {robot.name!r} in {spec.goal!r} at least {spec.min_distance:g} m from "
                    f"its start" + (" and connected to it" if spec.connected else "") + f" for seed {seed}")
            goal = q
        model = robot.model
        if spec.noise is not None:
            sensors = tuple(replace(s, params=frozen({**s.params, "noise": dict(NOISE_PRESETS[spec.noise])}))
                            if s.type in _RANGE_SENSORS else s for s in model.sensors)
            model = replace(model, sensors=sensors)
        # a drawn goal replaces the file's goal, or its several goals
        goals = None if spec.goal is not None else robot.goals
        robots[i] = replace(robot, pose=pose, goal=goal, goals=goals, model=model)
    return replace(scenario, world=world, robots=tuple(robots))


@SECTIONS.register("randomize", RANDOMIZE_SCHEMA)
class Randomize:
    """The ``randomize:`` section: drawn for the run's seed before the simulation is built."""

    @classmethod
    def check(cls, spec: RandomizeSpec, scenario: Any) -> None:
        """Robots it names exist, regions lie in the world, and one draw succeeds."""
        names = [r.name for r in scenario.robots]
        for name in spec.robots or ():
            if name not in names:
                raise spec.source.child("robots").error(f"no robot named {name!r} (robots: {', '.join(names)})")
        wx0, wy0, wx1, wy1 = scenario.world.bounds
        for key in ("start", "goal"):
            region = getattr(spec, key)
            if region not in (None, "free"):
                x0, y0, x1, y1 = region
                if not (x0 < x1 and y0 < y1) or x1 < wx0 or y1 < wy0 or x0 > wx1 or y0 > wy1:
                    raise spec.source.child(key).error(
                        f"expected a region [x0, y0, x1, y1] with x0 < x1, y0 < y1 that meets the world "
                        f"({wx0:g}, {wy0:g})-({wx1:g}, {wy1:g})", list(region))
        randomized(scenario, scenario.seed, spec)

    @classmethod
    def prepare(cls, spec: RandomizeSpec, scenario: Any, seed: int) -> Any:
        """The scenario drawn for ``seed`` (:func:`randomized`)."""
        return randomized(scenario, seed, spec)

    def __init__(self, spec: RandomizeSpec, sim: Any) -> None:
        self.spec = spec    # nothing to do while the run goes: the draw happened before it

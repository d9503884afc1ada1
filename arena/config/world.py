"""The world as a file describes it: its rectangle, border, bitmap map, obstacles and zones.

The world is the rectangle ``origin`` (its lower-left corner, (0, 0) unless given) to
``origin + size``; with a bitmap map and no ``size``, the map's own extent (a ROS map keeps
its coordinates: tb3_sandbox spans (-10, -10) to (10, 10)). Obstacles and zones are a
registered shape (:data:`~arena.config.registry.SHAPES`) plus their own keys; a bitmap map is
read when the scenario is loaded, so the free space is known then (:meth:`WorldSpec.is_free`,
through an index of the static map: :class:`~arena.config.placement.StaticIndex`) and robots
are placed in it before anything runs. :class:`arena.world.World` is built from a
:class:`WorldSpec`.

>>> spec = world_schema().check({"size": [4, 3], "obstacles": [
...     {"type": "rect", "center": [2, 1.5], "size": [1, 1], "movable": True}]}, Ctx())
>>> spec.obstacles[0].name, spec.is_free(0.5, 0.5), spec.is_free(2.0, 1.5)
('object0', True, True)
>>> spec.obstacles[0].to_dict()
{'type': 'rect', 'center': [2.0, 1.5], 'size': [1.0, 1.0], 'heading_deg': 0.0, 'name': 'object0', 'movable': True}
>>> world_schema().check({"origin": [-2, -1.5], "size": [4, 3]}, Ctx()).bounds
(-2.0, -1.5, 2.0, 1.5)
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path
from types import MappingProxyType
from typing import Any

import shapely
from shapely.geometry import Polygon, box

from ..grid import OccupancyGrid
from .defaults import DEFAULTS
from .behavior import BehaviorSpec, behavior_schema
from .generate import GENERATE_SCHEMA, GenerateSpec, place_obstacles
from .maps import MAP_SCHEMA, load_bitmap_map
from .placement import StaticIndex, static_geometry
from .registry import SHAPES
from .schema import Bool, Ctx, Either, Field, FilePath, ListOf, Mapping, Number, Str, Typed, Vec
from .specs import Build, Source, dump, frozen, spec_dict

__all__ = ["ShapeOf", "PLACEMENT_KEYS", "ObstacleSpec", "ZoneSpec", "MapSpec", "WorldSpec", "world_schema",
           "OBSTACLE_FIELDS", "ZONE_FIELDS", "obstacle_union"]

#: the keys that place a shape in the world; a robot's shape sits on its body origin
PLACEMENT_KEYS = ("center", "heading_deg")


def _shape_schemas(extra: dict[str, Field], body: bool = False) -> dict[str, Mapping]:
    """Each registered shape's schema plus ``extra`` keys (an obstacle's or a zone's); in a
    robot's ``body`` frame without the placement keys."""
    out = {}
    for name, schema in SHAPES.schemas().items():
        fields = {k: f for k, f in schema.fields.items() if not (body and k in PLACEMENT_KEYS)}
        out[name] = Mapping({**fields, **extra}, name=schema.name, check_extra=schema.check_extra)
    return out


class ShapeOf(Typed):
    """A mapping with a shape ``type`` and its keys (and ``extra`` ones), validated against
    the registered shapes; the result carries the :class:`~arena.shapes.Shape` under
    ``shape`` (or is that shape, for ``body`` robot shapes, which must be convex)."""

    def __init__(self, extra: dict[str, Field], what: str, body: bool = False) -> None:
        made: dict[str, Any] = {}

        def schemas() -> dict[str, Mapping]:
            # made again only when a shape is registered (10,000 obstacles ask 10,000 times)
            key = tuple(map(id, SHAPES.schemas().values()))
            if made.get("key") != key:
                made["key"], made["schemas"] = key, _shape_schemas(extra, body)
            return made["schemas"]
        super().__init__(schemas, what)
        self.body = body

    def check(self, value: Any, ctx: Ctx) -> Any:
        out = super().check(value, ctx)
        shape = SHAPES.get(out["type"]).from_config(out)
        if self.body:
            if not shape.convex:
                raise ctx.error(f"a robot's {out['type']} must be convex")
            return shape
        out["shape"] = shape
        return out


OBSTACLE_FIELDS = {
    "name": Field(Str(), None, "name reported in events"),
    "tag": Field(Str(), None, "tag used by game rules"),
    "friction": Field(Number(ge=0, le=10), DEFAULTS["obstacle_friction"], "contact friction"),
    "movable": Field(Bool(), False, "a dynamic body robots can push"),
    "mass": Field(Number(ge="1 g", le="10 t"), DEFAULTS["movable_mass"], "[kg], movable only"),
    "floor_friction": Field(Number(ge=0, le=10), DEFAULTS["movable_floor_friction"],
                            "Coulomb coefficient against the floor, movable only"),
    "behavior": Field(behavior_schema(), None, "moves by itself (arena.behaviors); not with movable"),
}
ZONE_FIELDS = {
    "name": Field(Str(), doc="zone name used in events and game rules"),
    "tag": Field(Str(), None, "tag used by game rules"),
}


@dataclass(frozen=True)
class ObstacleSpec:
    """A static or movable obstacle: its shape and its properties (name, tag, friction, mass)."""

    shape: Any   # a registered arena.shapes.Shape (for a model: in the body frame)
    name: str
    tag: str | None = None
    friction: float = DEFAULTS["obstacle_friction"]
    movable: bool = False
    mass: float = DEFAULTS["movable_mass"]
    floor_friction: float = DEFAULTS["movable_floor_friction"]
    behavior: BehaviorSpec | None = None
    source: Source = field(default_factory=Source, compare=False)

    @classmethod
    def build(cls, checked: dict, source: Source) -> "ObstacleSpec":
        if checked["movable"] and checked["behavior"] is not None:
            raise source.child("behavior").error(
                "an obstacle with a behavior moves by itself: it cannot also be movable (pushed)")
        return cls(shape=checked["shape"], name=checked["name"], tag=checked["tag"], friction=checked["friction"],
                   movable=checked["movable"], mass=checked["mass"], floor_friction=checked["floor_friction"],
                   behavior=checked["behavior"], source=source)

    @property
    def moving(self) -> bool:
        """True when the obstacle moves by itself (it has a behaviour)."""
        return self.behavior is not None

    def to_dict(self) -> dict[str, Any]:
        return {**self.shape.to_dict(), **spec_dict(self, Mapping(OBSTACLE_FIELDS), skip=("shape",))}


@dataclass(frozen=True)
class ZoneSpec:
    """A named region without collision (its shape), and the tag game rules may use."""

    shape: Any   # a registered arena.shapes.Shape (for a model: in the body frame)
    name: str
    tag: str | None = None
    source: Source = field(default_factory=Source, compare=False)

    @classmethod
    def build(cls, checked: dict, source: Source) -> "ZoneSpec":
        return cls(shape=checked["shape"], name=checked["name"], tag=checked["tag"], source=source)

    def to_dict(self) -> dict[str, Any]:
        return {**self.shape.to_dict(), **spec_dict(self, Mapping(ZONE_FIELDS), skip=("shape",))}


@dataclass(frozen=True)
class MapSpec:
    """A bitmap map: where it was read from (a map file, or keys inline) and its grid."""

    grid: OccupancyGrid = field(compare=False, repr=False)
    path: Path | None = None          # the map_server YAML, or None for an inline map
    settings: MappingProxyType = field(default_factory=lambda: MappingProxyType({}))   # inline keys
    source: Source = field(default_factory=Source, compare=False)

    @classmethod
    def build(cls, checked: Any, source: Source) -> "MapSpec":
        ctx = Ctx(source.file, source.key, source.line)
        grid = load_bitmap_map(checked, ctx)
        if isinstance(checked, dict):
            return cls(grid, None, frozen(checked), source)
        return cls(grid, Path(checked), MappingProxyType({}), source)

    def to_dict(self) -> Any:
        return str(self.path) if self.path is not None else dump(MAP_SCHEMA, dict(self.settings))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, MapSpec) and (self.path, dict(self.settings)) == (other.path, dict(other.settings))

    __hash__ = None  # type: ignore[assignment]


@dataclass(frozen=True)
class WorldSpec:
    """The world: its rectangle (``origin``, ``size``), border, bitmap map, obstacles and zones."""

    size: tuple[float, float]
    border: bool = DEFAULTS["border"]
    border_thickness: float = DEFAULTS["border_thickness"]
    map: MapSpec | None = None
    obstacles: tuple[ObstacleSpec, ...] = ()
    zones: tuple[ZoneSpec, ...] = ()
    name: str | None = None
    description: str | None = None
    generate: GenerateSpec | None = None
    source: Source = field(default_factory=Source, compare=False)
    origin: tuple[float, float] = (0.0, 0.0)

    @classmethod
    def build(cls, checked: dict, source: Source) -> "WorldSpec":
        # unnamed obstacles are named as the events report them: object<k> (the k-th movable
        # one), mover<k> (the k-th moving one) or obstacle<i> (the i-th entry)
        obstacles, movables, movers = [], 0, 0
        for i, o in enumerate(checked["obstacles"]):
            if o.name is None:
                o = replace(o, name=f"object{movables}" if o.movable else f"mover{movers}" if o.moving
                            else f"obstacle{i}")
            movables += o.movable
            movers += o.moving
            obstacles.append(o)
        size, origin = checked["size"], checked["origin"]
        if size is None:   # the map's extent (checked: there is a map, and no origin alone)
            grid = checked["map"].grid
            rows, cols = grid.shape
            size, origin = (cols * grid.resolution, rows * grid.resolution), grid.origin
        return cls(size=tuple(size), origin=tuple(origin or (0.0, 0.0)), border=checked["border"],
                   border_thickness=checked["border_thickness"], map=checked["map"], obstacles=tuple(obstacles),
                   zones=tuple(checked["zones"]), name=checked["name"], description=checked["description"],
                   generate=checked["generate"], source=source)

    def generated(self, robots: Any, seed: int) -> tuple["WorldSpec", int]:
        """This world with the obstacles of its ``generate:`` section drawn from ``seed``
        (:mod:`arena.config.generate`) after its own, named ``generated<k>``, and how many
        were placed; the world itself when it has no such section."""
        if self.generate is None:
            return self, 0
        shapes = place_obstacles(self, robots, seed)
        added = tuple(ObstacleSpec(shape=s, name=f"generated{k}", source=self.generate.source)
                      for k, s in enumerate(shapes))
        return replace(self, obstacles=self.obstacles + added, generate=None), len(shapes)

    def to_dict(self) -> dict[str, Any]:
        out = spec_dict(self, world_schema())
        if self.origin == (0.0, 0.0):   # the default: written only where it says something
            out.pop("origin", None)
        return out

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """The world rectangle ``(x0, y0, x1, y1)``: ``origin`` to ``origin + size``."""
        (x0, y0), (w, h) = self.origin, self.size
        return (x0, y0, x0 + w, y0 + h)

    @property
    def static_obstacles(self) -> list[ObstacleSpec]:
        return [o for o in self.obstacles if not o.movable and not o.moving]

    @property
    def movable_obstacles(self) -> list[ObstacleSpec]:
        return [o for o in self.obstacles if o.movable]

    @property
    def moving_obstacles(self) -> list[ObstacleSpec]:
        """Obstacles that move by themselves (with a ``behavior``), in file order."""
        return [o for o in self.obstacles if o.moving]

    @staticmethod
    def static_geometry(obstacle: ObstacleSpec) -> Polygon:
        """A static obstacle's shapely geometry for the free space (a circle as a 256-gon)."""
        return static_geometry(obstacle.shape)

    @cached_property
    def static_index(self) -> StaticIndex:
        """The static obstacles and the bitmap's cells, indexed for placement checks."""
        return StaticIndex([o.shape for o in self.static_obstacles], self.map.grid if self.map is not None else None)

    @cached_property
    def obstacle_geometry(self) -> Any:
        """Shapely union of every static obstacle, the bitmap's occupied cells included (made
        when asked: placement checks use :attr:`static_index`, which merges nothing)."""
        index = self.static_index
        return obstacle_union(index.geometries(), index.grid)

    def is_free(self, x: float, y: float, radius: float = 0.0) -> bool:
        """True when a disk of ``radius`` at (x, y) lies inside the world (with a border) and
        off static obstacles."""
        return _is_free(self.bounds, self.border, self.static_index, x, y, radius)


def _is_free(bounds: tuple[float, float, float, float], border: bool, index: StaticIndex,
             x: float, y: float, radius: float) -> bool:
    x0, y0, x1, y1 = bounds
    if border and not (x0 + radius <= x <= x1 - radius and y0 + radius <= y <= y1 - radius):
        return False
    return not index.hits_disk(x, y, radius)


def obstacle_union(polygons: list[Polygon], grid: OccupancyGrid | None) -> Any:
    """Shapely union of obstacle polygons and a bitmap's occupied cells (as its rectangles)."""
    parts = list(polygons)
    if grid is not None:
        res, (ox, oy) = grid.resolution, grid.origin
        r = grid.rectangles()
        parts.extend(shapely.box(ox + r[:, 0] * res, oy + r[:, 1] * res, ox + r[:, 2] * res, oy + r[:, 3] * res))
    return shapely.union_all(parts) if parts else Polygon()


def _check_extent(out: dict, ctx: Ctx) -> None:
    """``size`` is needed unless a map gives it; ``origin`` goes with ``size``."""
    if out["size"] is not None:
        return
    if out["map"] is None:
        raise ctx.error("missing required key 'size' ([w, h] m; it may be left out only when a map gives it)")
    if out["origin"] is not None:
        raise ctx.child("origin", {}).error("origin needs size: give both, or neither to take the map's extent",
                                            list(out["origin"]))


def world_schema() -> Build:
    """The ``world:`` section (or a world file): a :class:`WorldSpec`."""
    return Build(Mapping({
        "name": Field(Str(), None),
        "description": Field(Str(), None),
        "size": Field(Vec(2, Number(ge="1 cm", le="1 km")), None, "[w, h] m (default with a map: the map's extent)"),
        "origin": Field(Vec(2), None, "[x, y] m of the lower-left corner (default (0, 0), or the map's origin "
                                      "when size is left out)"),
        "border": Field(Bool(), DEFAULTS["border"]),
        "border_thickness": Field(Number(ge="1 mm", le="10 m"), DEFAULTS["border_thickness"]),
        "map": Field(Build(Either((FilePath(shipped="maps"), MAP_SCHEMA), "a path to a ROS map YAML or an inline map"),
                           MapSpec.build), None),
        "obstacles": Field(ListOf(Build(ShapeOf(OBSTACLE_FIELDS, "obstacle type"), ObstacleSpec.build), max_len=10_000), []),
        "zones": Field(ListOf(Build(ShapeOf(ZONE_FIELDS, "zone type"), ZoneSpec.build), max_len=1_000), []),
        "generate": Field(GENERATE_SCHEMA, None, "obstacles drawn from the run's seed (arena.config.generate)"),
    }, name="world", check_extra=_check_extent), WorldSpec.build)

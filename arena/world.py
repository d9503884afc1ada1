"""The world: a pymunk Space with the static map, movable objects and zones.

The world is the rectangle ``bounds`` (``origin`` to ``origin + size``, in any quadrant).
The same world is available three ways: as pymunk shapes (``space``), as shapely
geometry (``obstacle_geometry``, ``free_geometry``; made when asked) and as an occupancy
grid (``occupancy()``: a bitmap world's is the map's own grid). Placement questions
(``is_free``) go to an index of the static map that merges nothing
(:class:`~arena.config.placement.StaticIndex`). Ray casters use ``static_segments`` and
``static_circles``, which are computed once per world.

>>> from arena.config import Ctx, world_schema
>>> spec = world_schema().check({"size": [4.0, 3.0], "obstacles": [
...     {"type": "circle", "center": [2.0, 1.5], "radius": 0.5}]}, Ctx())
>>> w = World.from_spec(spec)
>>> w.is_free(0.5, 0.5), w.is_free(2.0, 1.5), w.is_free(5.0, 1.0)
(True, False, False)
>>> World((4.0, 3.0), origin=(-2.0, -1.5)).bounds
(-2.0, -1.5, 2.0, 1.5)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
import pymunk
import shapely
from shapely import affinity
from shapely.geometry import Polygon, box

from .config.defaults import DEFAULTS
from .config.placement import StaticIndex
from .config.registry import SHAPES
from .config.world import ObstacleSpec, WorldSpec, ZoneSpec, obstacle_union
from .grid import OccupancyGrid, grid_boundary_segments
from .shapes import Shape

__all__ = ["World", "Movable", "Zone", "COLLISION_ROBOT", "COLLISION_STATIC", "COLLISION_MOVABLE"]

COLLISION_ROBOT = 1
COLLISION_STATIC = 2
COLLISION_MOVABLE = 3
GRAVITY = 9.81


@dataclass
class Movable:
    """A pushable obstacle: a dynamic body with floor friction."""

    name: str
    tag: str | None
    body: pymunk.Body
    shapes: list[pymunk.Shape]
    spec: ObstacleSpec
    local_polygon: Polygon  # in the body frame

    @property
    def shape(self) -> Shape:
        """The object's shape where it started (the world frame)."""
        return self.spec.shape

    def polygon(self) -> Polygon:
        x, y = self.body.position
        return affinity.translate(affinity.rotate(self.local_polygon, self.body.angle, origin=(0, 0),
                                                  use_radians=True), x, y)


@dataclass
class Zone:
    """A named region without collision; robots and objects entering it are reported.

    ``contains`` is on the hot path (every robot, every zone, every step): it is the
    shape's own fast test (:meth:`arena.shapes.Shape.point_test`), which agrees with shapely.
    """

    name: str
    tag: str | None
    geometry: Polygon
    shape: Shape | None = None

    def __post_init__(self) -> None:
        self.bounds = self.geometry.bounds
        if self.shape is not None:
            self.contains = self.shape.point_test(self.geometry)   # type: ignore[method-assign]
        else:
            shapely.prepare(self.geometry)

    def contains(self, x: float, y: float) -> bool:
        x0, y0, x1, y1 = self.bounds
        if x < x0 or x > x1 or y < y0 or y > y1:
            return False
        return bool(shapely.contains_xy(self.geometry, x, y))


def obstacle_of(spec: ObstacleSpec | dict[str, Any], name: str | None = None) -> ObstacleSpec:
    """An obstacle spec, or one made of a mapping written by hand (``type`` and shape keys,
    angles in radians, the obstacle's keys optional)."""
    if isinstance(spec, ObstacleSpec):
        return spec
    return ObstacleSpec(shape=SHAPES.get(spec["type"]).from_config(spec), name=name or spec.get("name") or "",
                        tag=spec.get("tag"), friction=spec.get("friction", DEFAULTS["obstacle_friction"]),
                        movable=spec.get("movable", False), mass=spec.get("mass", DEFAULTS["movable_mass"]),
                        floor_friction=spec.get("floor_friction", DEFAULTS["movable_floor_friction"]))


class World:
    """The simulated world, built from a :class:`~arena.config.world.WorldSpec`."""

    def __init__(self, size: tuple[float, float], *, origin: tuple[float, float] = (0.0, 0.0), border: bool = True,
                 border_thickness: float = 1.0) -> None:
        self.size = (float(size[0]), float(size[1]))
        self.origin = (float(origin[0]), float(origin[1]))
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.space.collision_slop = 0.002   # metres: the default 0.1 is meant for pixels (DESIGN §7)
        self.space.iterations = 20
        self.bitmap: OccupancyGrid | None = None
        self.static_shapes: list[Shape] = []       # static obstacles (not the border)
        self.movables: list[Movable] = []     # pushable objects and moving obstacles, in file order
        self.moving: list[Movable] = []       # the moving obstacles (a behaviour moves them)
        self.zones: list[Zone] = []
        self.shape_owner: dict[pymunk.Shape, tuple[str, str]] = {}
        self._segments: list[np.ndarray] = []
        self._segments_array: np.ndarray | None = None
        self._circles: list[tuple[float, float, float]] = []
        self._occupancy: dict[float, OccupancyGrid] = {}
        self._index: StaticIndex | None = None
        self.border = border
        if border:
            self._add_border(border_thickness)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """The world rectangle ``(x0, y0, x1, y1)``: ``origin`` to ``origin + size``."""
        (x0, y0), (w, h) = self.origin, self.size
        return (x0, y0, x0 + w, y0 + h)

    # construction -----------------------------------------------------------------------------
    @classmethod
    def from_spec(cls, spec: WorldSpec) -> "World":
        world = cls(spec.size, origin=spec.origin, border=spec.border, border_thickness=spec.border_thickness)
        if spec.map is not None:
            world.add_bitmap(spec.map.grid)
        for obstacle in spec.obstacles:
            if obstacle.movable:
                world.add_movable(obstacle, name=obstacle.name)
            elif obstacle.moving:
                world.add_moving(obstacle, name=obstacle.name)
            else:
                world.add_static(obstacle, name=obstacle.name)
        for zone in spec.zones:
            world.add_zone(zone)
        if "static_index" in spec.__dict__:   # the placement checks' index: the same static map
            world._index = spec.static_index
        return world

    def _static_shape(self, shape: pymunk.Shape, kind: str, name: str, friction: float = 0.7) -> None:
        shape.friction = friction
        shape.elasticity = 0.0
        shape.collision_type = COLLISION_STATIC
        self.space.add(shape)
        self.shape_owner[shape] = (kind, name)

    def _add_border(self, t: float) -> None:
        x0, y0, x1, y1 = self.bounds
        for name, (a, b, c, d) in {
            "south": (x0 - t, y0 - t, x1 + t, y0), "north": (x0 - t, y1, x1 + t, y1 + t),
            "west": (x0 - t, y0, x0, y1), "east": (x1, y0, x1 + t, y1),
        }.items():
            verts = [(a, b), (c, b), (c, d), (a, d)]
            self._static_shape(pymunk.Poly(self.space.static_body, verts, radius=0.0), "wall", name)
        self._segments.append(np.array([[x0, y0, x1, y0], [x1, y0, x1, y1], [x1, y1, x0, y1], [x0, y1, x0, y0]],
                                       dtype=float))

    def add_zone(self, spec: ZoneSpec) -> Zone:
        zone = Zone(spec.name, spec.tag, spec.shape.geometry(), spec.shape)
        self.zones.append(zone)
        return zone

    def add_static(self, spec: ObstacleSpec | dict[str, Any], name: str) -> None:
        """Add a static obstacle (its ``shape`` and ``friction``)."""
        spec = obstacle_of(spec, name)
        shape, friction = spec.shape, spec.friction
        self.static_shapes.append(shape)
        self._index = None
        for piece in shape.pymunk_shapes(self.space.static_body):
            self._static_shape(piece, "obstacle", name, friction)
        circle = shape.circle()
        if circle is not None:   # the ray casters intersect it exactly
            self._circles.append(circle)
            return
        self._segments.append(shape.ray_segments())
        self._segments_array = None

    def add_bitmap(self, grid: OccupancyGrid) -> None:
        """Add a bitmap map: solid boxes for physics, boundary segments for ray casting."""
        self.bitmap = grid
        self._index = None
        res, (ox, oy) = grid.resolution, grid.origin
        for ix0, iy0, ix1, iy1 in grid.rectangles().tolist():
            x0, y0, x1, y1 = ox + ix0 * res, oy + iy0 * res, ox + ix1 * res, oy + iy1 * res
            verts = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
            self._static_shape(pymunk.Poly(self.space.static_body, verts, radius=0.0), "map", "map")
        self._segments.append(grid_boundary_segments(grid))
        self._segments_array = None

    def add_movable(self, spec: ObstacleSpec | dict[str, Any], name: str) -> Movable:
        """Add a pushable object: a dynamic body held by floor friction (pymunk's tank pattern)."""
        spec = obstacle_of(spec, name)
        mass, shape = spec.mass, spec.shape
        (cx, cy), local = shape.centred()
        moment = local.moment(mass)
        body = pymunk.Body(mass, moment)
        body.position = (cx, cy)
        local_poly = affinity.translate(shape.geometry(), -cx, -cy)
        shapes = self._add_body(body, local, spec.friction, ("movable", name))
        mu_force = spec.floor_friction * mass * GRAVITY
        radius = math.sqrt(moment / mass) if mass > 0 else 0.0
        for joint in (pymunk.PivotJoint(self.space.static_body, body, (0, 0), (0, 0)),
                      pymunk.GearJoint(self.space.static_body, body, 0.0, 1.0)):
            joint.max_bias = 0.0
            joint.max_force = mu_force if isinstance(joint, pymunk.PivotJoint) else mu_force * radius
            self.space.add(joint)
        movable = Movable(name, spec.tag, body, shapes, spec, local_poly)
        self.movables.append(movable)
        return movable

    def _add_body(self, body: pymunk.Body, local: Shape, friction: float, owner: tuple[str, str]) -> list:
        """Put ``body`` and the pymunk pieces of its centred shape ``local`` in the space, as an
        object robots may touch (the movable collision type), owned by ``owner``."""
        shapes = local.pymunk_shapes(body)
        self.space.add(body)
        for piece in shapes:
            piece.friction = friction
            piece.collision_type = COLLISION_MOVABLE
            self.space.add(piece)
            self.shape_owner[piece] = owner
        return shapes

    def add_moving(self, spec: ObstacleSpec | dict[str, Any], name: str) -> Movable:
        """Add an obstacle that moves by itself: a kinematic body that the physics moves at the
        velocity its behaviour sets (:mod:`arena.behaviors`), exactly, pushing what it meets
        (robots, movable objects) and pushed by nothing; it passes through walls and other
        moving obstacles unless its behaviour avoids them (``orca`` does).

        It is listed in :attr:`movables` too, so every range sensor sees it where it is."""
        spec = obstacle_of(spec, name)
        (cx, cy), local = spec.shape.centred()
        body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        body.position = (cx, cy)
        shapes = self._add_body(body, local, spec.friction, ("obstacle", name))
        movable = Movable(name, spec.tag, body, shapes, spec, affinity.translate(spec.shape.geometry(), -cx, -cy))
        self.movables.append(movable)
        self.moving.append(movable)
        return movable

    # geometry views -------------------------------------------------------------------------------
    @property
    def static_segments(self) -> np.ndarray:
        """``(N, 4)`` array of static segments ``x0, y0, x1, y1`` (border inner faces included)."""
        if self._segments_array is None:
            self._segments_array = np.vstack(self._segments) if self._segments else np.zeros((0, 4))
        return self._segments_array

    @property
    def static_circles(self) -> np.ndarray:
        """``(M, 3)`` array of static circles ``cx, cy, r``."""
        return np.array(self._circles, dtype=float).reshape(-1, 3)

    @property
    def static_index(self) -> StaticIndex:
        """The static obstacles and the bitmap's cells, indexed (rebuilt after one is added)."""
        if self._index is None:
            self._index = StaticIndex(self.static_shapes, self.bitmap)
        return self._index

    @property
    def static_polygons(self) -> list[Polygon]:
        """Each static obstacle's shapely geometry, in order (a circle as a 256-gon; the border
        and the bitmap not included)."""
        return self.static_index.geometries()

    @cached_property
    def obstacle_geometry(self):
        """Shapely union of every static obstacle, the bitmap's occupied cells included (the
        same as :attr:`~arena.config.world.WorldSpec.obstacle_geometry` of its spec)."""
        return obstacle_union(self.static_polygons, self.bitmap)

    @cached_property
    def free_geometry(self):
        """Shapely geometry of the free space inside the world rectangle."""
        return box(*self.bounds).difference(self.obstacle_geometry)

    def is_free(self, x: float, y: float, radius: float = 0.0) -> bool:
        """True when a disk of ``radius`` at (x, y) lies inside the world (with a border) and
        off static obstacles."""
        x0, y0, x1, y1 = self.bounds
        if self.border and not (x0 + radius <= x <= x1 - radius and y0 + radius <= y <= y1 - radius):
            return False
        return not self.static_index.hits_disk(x, y, radius)

    def occupancy(self, resolution: float | None = None) -> OccupancyGrid:
        """An occupancy grid of the static map, cached per resolution.

        A bitmap world at the map's resolution (the default) gives the map's own grid, with
        its origin and resolution: the map itself when it covers the world rectangle exactly
        and there are no other static obstacles, else the map's cells over the world rectangle
        (extended with free cells or cut to it, on the map's lattice) with the obstacles
        added. Otherwise the grid starts at the world's origin and covers its rectangle; a
        cell is occupied when its centre lies in (or on) an obstacle or a map cell.
        """
        bitmap = self.bitmap
        if resolution is None:
            resolution = bitmap.resolution if bitmap is not None else 0.05
        if resolution in self._occupancy:
            return self._occupancy[resolution]
        if bitmap is not None and resolution == bitmap.resolution:
            grid = self._map_lattice_occupancy(bitmap)
        else:
            x0, y0, x1, y1 = self.bounds
            w, h = self.size
            nx, ny = int(math.ceil(w / resolution - 1e-9)), int(math.ceil(h / resolution - 1e-9))
            xs = x0 + (np.arange(nx) + 0.5) * resolution
            ys = y0 + (np.arange(ny) + 0.5) * resolution
            grid = OccupancyGrid(self.static_index.raster(xs, ys), resolution, (x0, y0))
        self._occupancy[resolution] = grid
        return grid

    def _map_lattice_occupancy(self, bitmap: OccupancyGrid) -> OccupancyGrid:
        """The bitmap's cells over the world rectangle, on the map's own lattice."""
        res, (ox, oy) = bitmap.resolution, bitmap.origin
        rows, cols = bitmap.shape
        x0, y0, x1, y1 = self.bounds
        # the cells the world rectangle overlaps (1e-9 of a cell: a world made of the map's
        # extent gives back its cells exactly)
        i0, i1 = math.floor((x0 - ox) / res + 1e-9), math.ceil((x1 - ox) / res - 1e-9)
        j0, j1 = math.floor((y0 - oy) / res + 1e-9), math.ceil((y1 - oy) / res - 1e-9)
        if (i0, i1, j0, j1) == (0, cols, 0, rows) and not self.static_shapes:
            return bitmap
        cells = np.zeros((max(j1 - j0, 0), max(i1 - i0, 0)), dtype=bool)
        a0, a1, b0, b1 = max(i0, 0), min(i1, cols), max(j0, 0), min(j1, rows)
        if a1 > a0 and b1 > b0:
            cells[b0 - j0:b1 - j0, a0 - i0:a1 - i0] = bitmap.cells[b0:b1, a0:a1]
        origin = (ox + i0 * res, oy + j0 * res) if (i0, j0) != (0, 0) else (ox, oy)
        if self.static_shapes:
            xs = origin[0] + (np.arange(cells.shape[1]) + 0.5) * res
            ys = origin[1] + (np.arange(cells.shape[0]) + 0.5) * res
            cells |= self.static_index.raster(xs, ys, cells=False)
        return OccupancyGrid(cells, res, origin)

    def zones_at(self, x: float, y: float) -> list[str]:
        return [z.name for z in self.zones if z.contains(x, y)]

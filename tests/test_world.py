"""The world's three views of one map agree: pymunk shapes, shapely geometry, occupancy grid."""

from __future__ import annotations

import math

import numpy as np
import pymunk
import shapely

from arena.config.scenario import world_schema
from arena.config.schema import Ctx
from arena.world import COLLISION_STATIC, World

POLYGON_WORLD = {
    "size": [6, 4],
    "obstacles": [
        {"type": "rect", "center": [1.5, 1.0], "size": [1.0, 0.6], "heading_deg": 30},
        {"type": "circle", "center": [4.5, 3.0], "radius": 0.5},
        # a concave "L": pymunk needs it in convex pieces, shapely keeps it whole
        {"type": "polygon", "points": [[3, 0.5], [5, 0.5], [5, 1.0], [3.5, 1.0], [3.5, 2.2], [3, 2.2]]},
        {"type": "rect", "center": [1.0, 3.0], "size": [0.4, 0.4], "movable": True},
    ],
    "zones": [{"name": "home", "type": "circle", "center": [0.5, 0.5], "radius": 0.3}],
}


def _world(doc, file="<test>") -> World:
    return World.from_spec(world_schema().check(doc, Ctx(file=file, path="world")))


def _static_hit(world: World, x: float, y: float) -> bool:
    """pymunk's answer: is (x, y) inside a static obstacle shape (the border excluded)?"""
    # A point on an edge counts as inside (shapely's `intersects`): that matters on the
    # internal edges of a concave polygon's convex pieces.
    for info in world.space.point_query((x, y), 1e-9, pymunk.ShapeFilter()):
        kind = world.shape_owner.get(info.shape, ("?", "?"))[0]
        if info.shape.collision_type == COLLISION_STATIC and kind in ("obstacle", "map"):
            return True
    return False


def test_shapely_and_pymunk_agree_on_random_points():
    world = _world(POLYGON_WORLD)
    rng = np.random.default_rng(7)
    pts = rng.uniform((0, 0), (6, 4), size=(3000, 2))
    disagree = []
    for x, y in pts:
        shapely_free = world.is_free(x, y)
        pymunk_hit = _static_hit(world, x, y)
        if shapely_free == pymunk_hit:
            # the circle is a 256-gon in shapely: allow points within 1e-4 m of its edge
            if abs(math.hypot(x - 4.5, y - 3.0) - 0.5) > 1e-4:
                disagree.append((x, y))
    assert not disagree
    inside = sum(_static_hit(world, x, y) for x, y in pts)
    assert 0.05 * len(pts) < inside < 0.3 * len(pts)     # the test points do hit obstacles


def test_occupancy_grid_matches_pymunk_at_cell_centres():
    world = _world(POLYGON_WORLD)
    grid = world.occupancy(0.1)
    assert grid.shape == (40, 60)
    for iy in range(grid.shape[0]):
        for ix in range(grid.shape[1]):
            x, y = grid.center_of(iy, ix)
            assert bool(grid.cells[iy, ix]) == _static_hit(world, x, y), (x, y)
    assert world.occupancy(0.1) is grid      # cached per resolution


def test_movable_objects_are_not_static_map():
    world = _world(POLYGON_WORLD)
    assert world.is_free(1.0, 3.0)            # a box robots can push is not part of the map
    assert len(world.movables) == 1 and world.movables[0].polygon().contains(
        shapely.Point(1.0, 3.0))
    assert world.zones_at(0.5, 0.6) == ["home"] and world.zones_at(2.0, 2.0) == []


def test_static_segments_trace_obstacle_outlines():
    world = _world(POLYGON_WORLD)
    segs = world.static_segments
    # border (4) + rotated rect (4) + L (6); circles are kept separately
    assert segs.shape == (14, 4)
    assert world.static_circles.tolist() == [[4.5, 3.0, 0.5]]
    mid = (segs[:, :2] + segs[:, 2:]) / 2
    for x, y in mid[4:]:      # every obstacle edge's midpoint lies on the obstacle's boundary
        assert world.obstacle_geometry.boundary.distance(shapely.Point(x, y)) < 1e-9


def test_is_free_with_radius_and_border():
    world = _world({"size": [4, 3], "obstacles": [{"type": "circle", "center": [2, 1.5], "radius": 0.5}]})
    assert world.is_free(1.2, 1.5, 0.29) and not world.is_free(1.2, 1.5, 0.31)
    assert world.is_free(0.2, 0.2, 0.19) and not world.is_free(0.2, 0.2, 0.21)
    assert not world.is_free(-0.5, 1.0)


def test_bitmap_world_views_agree(write_png, write_yaml, tmp_path):
    """A bitmap world: pymunk boxes, shapely union and grid all mark the same pixels."""
    rng = np.random.default_rng(1)
    pixels = np.where(rng.random((20, 30)) < 0.2, 0, 254).astype(np.uint8)
    write_png("maps/r.png", pixels)
    write_yaml("maps/r.yaml", {"image": "r.png", "resolution": 0.1, "origin": [0.0, 0.0, 0.0]})
    world = _world({"size": [3, 2], "map": "maps/r.yaml"}, file=str(tmp_path / "s.yaml"))
    grid = world.occupancy()
    assert grid is world.occupancy(0.1) and grid.shape == (20, 30)
    expect = pixels[::-1] == 0
    assert (grid.cells == expect).all()
    for iy in range(20):
        for ix in range(30):
            x, y = 0.1 * ix + 0.05, 0.1 * iy + 0.05
            assert _static_hit(world, x, y) == expect[iy, ix]
            assert world.is_free(x, y) == (not expect[iy, ix])

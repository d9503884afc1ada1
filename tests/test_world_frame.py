"""The world frame: a world anywhere in the plane, ROS maps in their own coordinates.

A world is the rectangle ``origin`` .. ``origin + size`` (the book's exercises put robots on
and around (0, 0)); a world with a map and no ``size`` is the map's extent, so a ROS map
with a negative ``origin`` (turtlebot3's sandbox at (-10, -10), a warehouse at
(-15.1, -25)) keeps its coordinates. The map files here are generated as map_server writes
them (PGM, ``negate``/thresholds, navigation2's extra ``map_type`` key). Property tests
check that moving a world moves every answer by the same offset, and that the placement
index answers as the union of the static map it replaces.
"""

from __future__ import annotations

import math
import tempfile
import warnings
from pathlib import Path

import numpy as np
import pytest
import shapely
import yaml
from hypothesis import HealthCheck, given, settings, strategies as st
from PIL import Image

import arena
from arena.config import Ctx, world_schema
from arena.config.placement import StaticIndex
from arena.config.world import obstacle_union
from arena.errors import ConfigError, ConfigWarning
from arena.grid import OccupancyGrid, grid_boundary_segments, grid_rectangles
from arena.shapes import Circle, Polygon, Rect
from arena.world import World

SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
ROBOT = {"shape": {"type": "circle", "radius": 0.15},
         "drive": {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.1},
         "sensors": [{"name": "pose", "type": "pose"},
                     {"name": "lidar", "type": "lidar", "beams": 36, "range": [0.05, 30.0]}]}
FREE, OCCUPIED, UNKNOWN = 254, 0, 205     # map_saver's trinary grey levels


def ros_map(folder: Path, name: str, occupied: np.ndarray, resolution: float, origin: tuple[float, float],
            unknown: np.ndarray | None = None, **extra) -> Path:
    """Write ``name``.pgm and ``name``.yaml as map_saver does: rows top-first, 254 free, 0
    occupied, 205 unknown; ``occupied`` and ``unknown`` are given bottom row first (as the
    grid holds them). ``extra`` keys go into the YAML (``map_type``, ``mode``, ...)."""
    folder.mkdir(parents=True, exist_ok=True)
    pixels = np.where(occupied, OCCUPIED, FREE).astype(np.uint8)
    if unknown is not None:
        pixels[unknown & ~occupied] = UNKNOWN
    Image.fromarray(pixels[::-1]).save(folder / f"{name}.pgm")
    doc = {"image": f"{name}.pgm", "resolution": resolution, "origin": [origin[0], origin[1], 0.0],
           "negate": 0, "occupied_thresh": 0.65, "free_thresh": 0.196, **extra}
    path = folder / f"{name}.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def walled_cells(rows: int, cols: int, seed: int, fill: float = 0.08) -> np.ndarray:
    """A map with a one-cell wall round it and random occupied cells inside."""
    rng = np.random.default_rng(seed)
    cells = rng.random((rows, cols)) < fill
    cells[0, :] = cells[-1, :] = cells[:, 0] = cells[:, -1] = True
    return cells


def free_cell_centre(grid: OccupancyGrid, rows: range, cols: range, rng: np.random.Generator) -> tuple[float, float]:
    """The centre of a random cell among ``rows`` x ``cols`` whose eight neighbours are free."""
    while True:
        iy, ix = int(rng.choice(rows)), int(rng.choice(cols))
        if not grid.cells[iy - 1:iy + 2, ix - 1:ix + 2].any():
            return grid.center_of(iy, ix)


def scenario(world: dict, robots: list[tuple[float, float, float]], file: Path | None = None) -> arena.Simulation:
    doc = {"dt": 0.01, "max_time": 1.0, "world": world,
           "robots": [{"name": f"r{i}", "pose": list(p), "model": ROBOT} for i, p in enumerate(robots)]}
    if file is None:
        return arena.load_text(yaml.safe_dump(doc))
    file.write_text(yaml.safe_dump(doc))
    return arena.load(file)


# --- ROS maps in their own coordinates -----------------------------------------------------------

def test_a_ros_map_with_a_negative_origin_keeps_its_coordinates(tmp_path):
    """turtlebot3's sandbox: 20 x 20 m from (-10, -10). With no ``size`` the world is the
    map's extent; a robot at negative x and y in map coordinates stands there unchanged,
    its lidar sees the walls where the map has them, and occupancy() is the map's grid."""
    cells = walled_cells(40, 40, seed=3)
    path = ros_map(tmp_path / "maps", "sandbox", cells, 0.5, (-10.0, -10.0), mode="trinary")
    grid = OccupancyGrid(cells, 0.5, (-10.0, -10.0))
    start = free_cell_centre(grid, range(1, 19), range(1, 19), np.random.default_rng(0))   # x, y < 0
    assert start[0] < 0 and start[1] < 0
    sim = scenario({"map": "maps/sandbox.yaml", "border": False}, [(start[0], start[1], 0.0)],
                   file=tmp_path / "s.yaml")
    world = sim.world
    assert world.bounds == (-10.0, -10.0, 10.0, 10.0) and world.origin == (-10.0, -10.0)
    assert sim.robots[0].pose[:2] == pytest.approx(start, abs=1e-12)
    occ = world.occupancy()
    assert occ is world.bitmap and occ.origin == (-10.0, -10.0) and occ.resolution == 0.5
    assert (occ.cells == cells).all()
    assert occ.cell_of(*start) == (int((start[1] + 10) / 0.5), int((start[0] + 10) / 0.5))
    # the scan's first hit along +x is the first occupied cell's face in map coordinates
    iy, ix = occ.cell_of(*start)
    first = ix + next(k for k in range(1, 40) if cells[iy, ix + k])
    scan = next(s for s in sim.robots[0].sensors if s.name == "lidar").reading
    forward = scan.ranges[len(scan.ranges) // 2]
    assert scan.angles[len(scan.ranges) // 2] == pytest.approx(0.0, abs=1e-12)
    assert forward == pytest.approx(-10.0 + first * 0.5 - start[0], abs=1e-9)
    # a world rectangle given explicitly on the same map: origin and size as written
    sim = scenario({"map": "maps/sandbox.yaml", "origin": [-10, -10], "size": [20, 20]},
                   [(start[0], start[1], 0.0)], file=tmp_path / "t.yaml")
    assert sim.world.bounds == (-10.0, -10.0, 10.0, 10.0) and sim.world.occupancy().origin == (-10.0, -10.0)


def test_the_map_extent_is_the_default_world_also_with_an_offset_origin(tmp_path):
    """A warehouse-like map at (-15.1, -25), 0.05 m/px: the world spans exactly the image."""
    cells = walled_cells(60, 50, seed=5)
    ros_map(tmp_path, "warehouse", cells, 0.05, (-15.1, -25.0))
    spec = world_schema().check({"map": "warehouse.yaml"}, Ctx(file=str(tmp_path / "w.yaml"), path="world"))
    assert spec.origin == (-15.1, -25.0)
    assert spec.size == pytest.approx((50 * 0.05, 60 * 0.05), abs=1e-12)
    x0, y0, x1, y1 = spec.bounds
    assert (x0, y0) == (-15.1, -25.0) and x1 == pytest.approx(-12.6) and y1 == pytest.approx(-22.0)
    world = World.from_spec(spec)
    assert world.occupancy() is world.bitmap


def test_occupancy_of_a_world_that_cuts_or_extends_the_map_stays_on_the_map_lattice(tmp_path):
    """A world rectangle smaller or larger than the map: the grid is the map's cells over the
    world rectangle, on the map's lattice (free outside the image), with obstacles added."""
    cells = walled_cells(20, 30, seed=9, fill=0.2)
    ros_map(tmp_path, "m", cells, 0.25, (-2.0, -1.0))
    ctx = Ctx(file=str(tmp_path / "w.yaml"), path="world")
    cut = World.from_spec(world_schema().check({"map": "m.yaml", "origin": [-1.0, 0.0], "size": [4.0, 3.0]}, ctx))
    grid = cut.occupancy()
    assert grid.origin == (-1.0, 0.0) and grid.resolution == 0.25 and grid.shape == (12, 16)
    assert (grid.cells == cells[4:16, 4:20]).all()
    big = World.from_spec(world_schema().check({"map": "m.yaml", "origin": [-3.0, -1.5], "size": [10.0, 7.0],
                                                "obstacles": [{"type": "rect", "center": [7, 5],
                                                               "size": [0.5, 0.5]}]}, ctx))
    grid = big.occupancy()
    assert grid.origin == (-3.0, -1.5) and grid.shape == (28, 40)
    assert (grid.cells[2:22, 4:34] == cells).all()
    for iy, ix in zip(*np.nonzero(grid.cells)):     # every marked cell is static map, and back
        x, y = grid.center_of(iy, ix)
        assert not big.is_free(x, y)
    for iy, ix in zip(*np.nonzero(~grid.cells)):
        x, y = grid.center_of(iy, ix)
        assert big.is_free(x, y)


def test_a_map_file_with_an_extra_key_loads_with_a_warning_naming_it(tmp_path):
    """navigation2's own test map has ``map_type``: map_server ignores extra keys, so does
    arena, with a warning; a wrong value of a known key is still an error."""
    cells = walled_cells(10, 10, seed=1)
    ros_map(tmp_path, "nav2", cells, 0.1, (-0.5, -0.5), map_type="occupancy", comment="saved by hand")
    with pytest.warns(ConfigWarning, match=r"nav2\.yaml: ignored map keys map_type, comment") as caught:
        spec = world_schema().check({"map": "nav2.yaml"}, Ctx(file=str(tmp_path / "w.yaml"), path="world"))
    assert len([w for w in caught if issubclass(w.category, ConfigWarning)]) == 1
    assert spec.bounds == pytest.approx((-0.5, -0.5, 0.5, 0.5))
    assert (spec.map.grid.cells == cells).all()
    ros_map(tmp_path, "bad", cells, 0.1, (0, 0), map_type="occupancy", negate=2)
    with pytest.raises(ConfigError, match="negate"), warnings.catch_warnings():
        warnings.simplefilter("ignore", ConfigWarning)
        world_schema().check({"map": "bad.yaml"}, Ctx(file=str(tmp_path / "w.yaml"), path="world"))


def test_an_inline_map_stays_strict(tmp_path):
    """A ``map:`` written inline is part of the scenario: an unknown key there is an error."""
    ros_map(tmp_path, "m", walled_cells(10, 10, seed=1), 0.1, (0, 0))
    with pytest.raises(ConfigError, match="map_type"):
        world_schema().check({"size": [1, 1], "map": {"image": "m.pgm", "resolution": 0.1, "map_type": "occupancy"}},
                             Ctx(file=str(tmp_path / "w.yaml"), path="world"))


def test_size_is_needed_without_a_map_and_origin_needs_size(tmp_path):
    ros_map(tmp_path, "m", walled_cells(10, 10, seed=1), 0.1, (0, 0))
    ctx = Ctx(file=str(tmp_path / "w.yaml"), path="world")
    with pytest.raises(ConfigError, match="size"):
        world_schema().check({"origin": [1, 2]}, ctx)
    with pytest.raises(ConfigError, match="origin needs size"):
        world_schema().check({"map": "m.yaml", "origin": [1, 2]}, ctx)
    with pytest.raises(ConfigError, match="origin"):
        world_schema().check({"size": [1, 1], "origin": [1]}, ctx)


# --- the book's worlds around (0, 0) -------------------------------------------------------------

def test_a_world_around_the_origin_takes_robots_at_negative_coordinates():
    sim = scenario({"origin": [-5, -5], "size": [10, 10],
                    "obstacles": [{"type": "circle", "center": [-2, 0], "radius": 0.5}]},
                   [(0.0, 0.0, 0.0), (-4.0, -4.0, math.pi)])
    assert sim.world.bounds == (-5.0, -5.0, 5.0, 5.0)
    scan = next(s for s in sim.robots[0].sensors if s.name == "lidar").reading
    back = scan.ranges[0]                      # -180°: towards the circle at (-2, 0)
    assert scan.angles[0] == pytest.approx(-math.pi) and back == pytest.approx(1.5, abs=1e-9)
    forward = scan.ranges[len(scan.ranges) // 2]
    assert forward == pytest.approx(5.0, abs=1e-9)   # the east border at x = 5
    with pytest.raises(ConfigError, match=r"outside the world \(size 10 x 10 from \(-5, -5\) to \(5, 5\)\)"):
        scenario({"origin": [-5, -5], "size": [10, 10]}, [(5.5, 0.0, 0.0)])


def test_without_a_border_a_robot_may_start_on_the_edge_of_the_world():
    """``border: false``: the rectangle's edge is inside the world (the book's start at (0, 0))."""
    sim = scenario({"size": [4, 3], "border": False}, [(0.0, 0.0, 0.0), (4.0, 3.0, 0.0)])
    assert [tuple(r.pose[:2]) for r in sim.robots] == [(0.0, 0.0), (4.0, 3.0)]
    with pytest.raises(ConfigError, match="outside the world"):
        scenario({"size": [4, 3], "border": False}, [(-1e-9, 0.0, 0.0)])
    with pytest.raises(ConfigError, match=r"at \(0, 0\) overlaps the border"):
        scenario({"size": [4, 3]}, [(0.0, 0.0, 0.0)])


# --- shifting the origin shifts every answer ------------------------------------------------------

# dyadic coordinates and shifts: every sum below is exact, so the shifted world is exactly the
# same world and answers must agree to the last bit (or to rounding where physics integrates)
dyadic = st.integers(-64, 64).map(lambda k: k / 8)
shift = st.tuples(st.integers(-200, 200).map(lambda k: k / 4), st.integers(-200, 200).map(lambda k: k / 4))


@st.composite
def world_docs(draw):
    """A 12 x 8 m world with a few dyadic circles, axis-aligned rects and polygons."""
    obstacles = []
    for _ in range(draw(st.integers(0, 6))):
        kind = draw(st.sampled_from(["circle", "rect", "polygon"]))
        cx, cy = draw(st.integers(8, 88)) / 8, draw(st.integers(8, 56)) / 8
        if kind == "circle":
            obstacles.append({"type": "circle", "center": [cx, cy], "radius": draw(st.integers(1, 8)) / 8})
        elif kind == "rect":
            obstacles.append({"type": "rect", "center": [cx, cy],
                              "size": [draw(st.integers(1, 16)) / 8, draw(st.integers(1, 16)) / 8]})
        else:
            a, b = draw(st.integers(2, 8)) / 8, draw(st.integers(2, 8)) / 8
            obstacles.append({"type": "polygon", "points": [[cx - a, cy - b], [cx + a, cy - b], [cx, cy + b]]})
    return {"size": [12.0, 8.0], "obstacles": obstacles}


def moved(doc: dict, dx: float, dy: float) -> dict:
    """The same world with its origin and every coordinate moved by (dx, dy)."""
    out = {"origin": [doc.get("origin", [0.0, 0.0])[0] + dx, doc.get("origin", [0.0, 0.0])[1] + dy],
           "size": doc["size"], "obstacles": []}
    for o in doc["obstacles"]:
        o = dict(o)
        if "center" in o:
            o["center"] = [o["center"][0] + dx, o["center"][1] + dy]
        if "points" in o:
            o["points"] = [[x + dx, y + dy] for x, y in o["points"]]
        out["obstacles"].append(o)
    return out


def _world(doc: dict) -> World:
    return World.from_spec(world_schema().check(doc, Ctx(path="world")))


@SETTINGS
@given(doc=world_docs(), d=shift, data=st.data())
def test_moving_the_world_moves_every_answer(doc, d, data):
    dx, dy = d
    a, b = _world(doc), _world(moved(doc, dx, dy))
    x0, y0, x1, y1 = a.bounds
    assert b.bounds == (x0 + dx, y0 + dy, x1 + dx, y1 + dy)
    points = data.draw(st.lists(st.tuples(st.integers(-8, 104).map(lambda k: k / 8 + 1 / 16),
                                          st.integers(-8, 72).map(lambda k: k / 8 + 1 / 16),
                                          st.sampled_from([0.0, 0.1, 0.3])), min_size=20, max_size=20))
    for x, y, r in points:
        assert a.is_free(x, y, r) == b.is_free(x + dx, y + dy, r), (x, y, r)
    ga, gb = a.occupancy(0.125), b.occupancy(0.125)
    assert gb.origin == (ga.origin[0] + dx, ga.origin[1] + dy) and (ga.cells == gb.cells).all()
    segs = a.static_segments.copy()
    segs[:, [0, 2]] += dx
    segs[:, [1, 3]] += dy
    assert np.array_equal(segs, b.static_segments)
    circles = a.static_circles.copy()
    circles[:, 0] += dx
    circles[:, 1] += dy
    assert np.array_equal(circles, b.static_circles)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(doc=world_docs(), d=shift, seed=st.integers(0, 10_000))
def test_moving_a_scenario_moves_its_run(doc, d, seed):
    """Robots, scans and a second of driving: the moved run is the run moved."""
    dx, dy = d
    a = _world(doc)
    rng = np.random.default_rng(seed)
    starts = []
    while len(starts) < 2:
        x, y = float(rng.integers(4, 92)) / 8, float(rng.integers(4, 60)) / 8
        if a.is_free(x, y, 0.2) and all(math.hypot(x - p[0], y - p[1]) > 0.5 for p in starts):
            starts.append((x, y, float(rng.integers(0, 8)) * math.pi / 4))
    docs = [doc, moved(doc, dx, dy)]
    sims = []
    for k, (ox, oy) in enumerate([(0.0, 0.0), (dx, dy)]):
        sim = scenario(docs[k], [(x + ox, y + oy, th) for x, y, th in starts])
        for r in sim.robots:
            sim.attach_controller(r, arena.load_controller(lambda obs: arena.Twist(0.4, 0.6)))
        sims.append(sim)
    scans = [[next(s for s in r.sensors if s.name == "lidar").reading.ranges.copy() for r in sim.robots]
             for sim in sims]
    for ra, rb in zip(*scans):
        np.testing.assert_allclose(ra, rb, rtol=0, atol=1e-9)
    results = [sim.run(max_time=1.0) for sim in sims]
    for name in results[0].robots:
        pa, pb = results[0].robots[name].final_pose, results[1].robots[name].final_pose
        assert pb[0] == pytest.approx(pa[0] + dx, abs=1e-6) and pb[1] == pytest.approx(pa[1] + dy, abs=1e-6)
        assert pb[2] == pytest.approx(pa[2], abs=1e-6)
        assert results[0].robots[name].collisions == results[1].robots[name].collisions


@SETTINGS
@given(rows=st.integers(3, 24), cols=st.integers(3, 24), seed=st.integers(0, 10_000),
       origin=st.tuples(dyadic, dyadic), d=shift)
def test_moving_a_ros_map_moves_its_world(rows, cols, seed, origin, d):
    """The same image at two origins: the same grid, the world moved, every query moved."""
    cells = walled_cells(rows, cols, seed, fill=0.25)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        ros_map(folder, "a", cells, 0.125, origin)
        ros_map(folder, "b", cells, 0.125, (origin[0] + d[0], origin[1] + d[1]))
        ctx = Ctx(file=str(folder / "w.yaml"), path="world")
        a = World.from_spec(world_schema().check({"map": "a.yaml"}, ctx))
        b = World.from_spec(world_schema().check({"map": "b.yaml"}, ctx))
    assert a.occupancy() is a.bitmap and b.occupancy() is b.bitmap
    assert (a.bitmap.cells == cells).all() and (b.bitmap.cells == cells).all()
    assert b.bounds == tuple(v + d[i % 2] for i, v in enumerate(a.bounds))
    rng = np.random.default_rng(seed)
    for _ in range(30):
        x, y = origin[0] + rng.integers(0, 8 * cols) / 64, origin[1] + rng.integers(0, 8 * rows) / 64
        r = float(rng.choice([0.0, 0.1]))
        assert a.is_free(x, y, r) == b.is_free(x + d[0], y + d[1], r)


# --- the placement index answers as the union did ------------------------------------------------

@SETTINGS
@given(seed=st.integers(0, 100_000), n=st.integers(0, 40), with_map=st.booleans())
def test_the_static_index_answers_as_the_union_of_the_static_map(seed, n, with_map):
    """Disks and points against random rects (turned), circles and polygons, and a bitmap's
    cells: the STRtree index gives what intersecting the one merged geometry gives."""
    rng = np.random.default_rng(seed)
    shapes = []
    for _ in range(n):
        cx, cy = rng.uniform(0, 10, 2)
        kind = rng.integers(3)
        if kind == 0:
            shapes.append(Rect((cx, cy), tuple(rng.uniform(0.1, 1.5, 2)), float(rng.uniform(-3, 3))))
        elif kind == 1:
            shapes.append(Circle((cx, cy), float(rng.uniform(0.05, 0.8))))
        else:
            pts = rng.uniform(-0.8, 0.8, (5, 2)) + (cx, cy)
            hull = shapely.MultiPoint(pts).convex_hull
            if hull.geom_type != "Polygon":
                continue
            shapes.append(Polygon(tuple(map(tuple, np.asarray(hull.exterior.coords)[:-1]))))
    grid = OccupancyGrid(rng.random((30, 40)) < 0.1, 0.25, (-0.5, -0.5)) if with_map else None
    index = StaticIndex(shapes, grid)
    union = obstacle_union(index.geometries(), grid)
    for x, y, r in zip(rng.uniform(-1, 11, 200), rng.uniform(-1, 11, 200), rng.choice([0.0, 0.05, 0.3], 200)):
        disk = shapely.Point(x, y) if r == 0 else shapely.Point(x, y).buffer(r, quad_segs=16)
        assert index.hits_disk(x, y, r) == disk.intersects(union), (x, y, r)
    xs, ys = np.arange(-1, 11, 0.1) + 0.05, np.arange(-1, 11, 0.1) + 0.05
    gx, gy = np.meshgrid(xs, ys)
    expect = shapely.intersects_xy(union, gx, gy) if not union.is_empty else np.zeros_like(gx, dtype=bool)
    assert (index.raster(xs, ys) == expect).all()


# --- the vectorised grid helpers give what the loops gave ------------------------------------------

def _runs(row):
    padded = np.concatenate(([False], row, [False])).astype(np.int8)
    edges = np.flatnonzero(np.diff(padded))
    return list(zip(edges[0::2].tolist(), edges[1::2].tolist()))


def reference_rectangles(cells):
    """The row-run merging loop the vectorised grid_rectangles replaced."""
    open_runs, rects = {}, []
    for iy in range(cells.shape[0]):
        runs = set(_runs(cells[iy]))
        for run in list(open_runs):
            if run not in runs:
                rects.append((run[0], open_runs.pop(run), run[1], iy))
        for run in runs:
            open_runs.setdefault(run, iy)
    for run, y0 in open_runs.items():
        rects.append((run[0], y0, run[1], cells.shape[0]))
    rects.sort(key=lambda r: (r[1], r[0]))
    return np.array(rects, dtype=np.int64).reshape(-1, 4)


def reference_segments(grid):
    """The per-line loop the vectorised grid_boundary_segments replaced."""
    cells = np.pad(grid.cells, 1, constant_values=False)
    res, (ox, oy) = grid.resolution, grid.origin
    segs = []
    horizontal = cells[1:, :] != cells[:-1, :]
    for k in range(horizontal.shape[0]):
        for a, b in _runs(horizontal[k, 1:-1]):
            segs.append((ox + a * res, oy + k * res, ox + b * res, oy + k * res))
    vertical = cells[:, 1:] != cells[:, :-1]
    for k in range(vertical.shape[1]):
        for a, b in _runs(vertical[1:-1, k]):
            segs.append((ox + k * res, oy + a * res, ox + k * res, oy + b * res))
    return np.array(segs, dtype=np.float64).reshape(-1, 4)


@settings(max_examples=80, deadline=None)
@given(rows=st.integers(1, 20), cols=st.integers(1, 20), fill=st.floats(0, 1), seed=st.integers(0, 10_000),
       res=st.sampled_from([0.05, 0.1, 1.0]), origin=st.tuples(st.floats(-30, 30), st.floats(-30, 30)))
def test_vectorised_grid_helpers_match_the_loops(rows, cols, fill, seed, res, origin):
    cells = np.random.default_rng(seed).random((rows, cols)) < fill
    assert np.array_equal(grid_rectangles(cells), reference_rectangles(cells))
    grid = OccupancyGrid(cells, res, origin)
    assert np.array_equal(grid_boundary_segments(grid), reference_segments(grid))


def test_the_command_line_prints_the_map_warning_in_one_line(tmp_path, capsys):
    from arena.cli.main import main
    ros_map(tmp_path / "maps", "nav2", walled_cells(20, 20, seed=2), 0.1, (-1.0, -1.0), map_type="occupancy")
    grid = OccupancyGrid(walled_cells(20, 20, seed=2), 0.1, (-1.0, -1.0))
    x, y = free_cell_centre(grid, range(1, 19), range(1, 19), np.random.default_rng(1))
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(
        {"world": {"map": "maps/nav2.yaml", "border": False},
         "robots": [{"pose": [x, y, 0], "model": {**ROBOT, "shape": {"type": "circle", "radius": 0.04}}}]}))
    assert main(["validate", str(tmp_path / "s.yaml")]) == 0
    err = capsys.readouterr().err
    assert err.startswith("arena: warning: ") and "ignored map key map_type" in err and len(err.splitlines()) == 1


@settings(max_examples=300, deadline=None)
@given(c=st.tuples(st.floats(-1e4, 1e4), st.floats(-1e4, 1e4)), size=st.tuples(st.floats(1e-3, 1e3), st.floats(1e-3, 1e3)),
       heading=st.one_of(st.floats(-20, 20), st.sampled_from([0.0, math.pi / 2, math.pi, -math.pi / 2, 3 * math.pi])))
def test_a_rects_corners_are_shapelys_to_the_last_bit(c, size, heading):
    """Rect computes its corners itself (loading 10,000 boxes without two shapely geometries
    each): the very floats of shapely's box turned by affinity.rotate, and one convex piece."""
    from shapely import affinity
    from shapely.geometry import box
    cx, cy = c
    w, h = size
    ref = affinity.rotate(box(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2), heading, origin=(cx, cy),
                          use_radians=True)
    rect = Rect(c, size, heading)
    assert rect.points == tuple((float(x), float(y)) for x, y in ref.exterior.coords[:-1])
    assert shapely.equals_exact(rect.geometry(), ref, tolerance=0.0)
    # one convex piece, its corners; the generic test agrees except where its hull-area
    # rounding calls a rectangle concave (needle-thin, or far from the origin: two triangles)
    from arena.shapes import convex_pieces
    assert rect.convex_parts() == [list(rect.points)]
    pieces = convex_pieces(ref)
    assert pieces == rect.convex_parts() or len(pieces) == 2
    ring = np.asarray(ref.exterior.coords)
    assert np.array_equal(rect.ray_segments(), np.hstack([ring[:-1], ring[1:]]))

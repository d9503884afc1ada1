"""Seeded world families for navigation tests and the robustness benchmark (McGough §4.3-4.6).

``make_world(family, seed)`` draws one world of a family from ``numpy.random.default_rng(seed)``:

- ``convex``: a field of random convex polygons between a start and a goal (§4.3.5).
- ``acute``: the same with acute triangles among them (tips down to 20°).
- ``rooms``: a grid of rooms whose walls are overlapping rectangles, with doors; start and
  goal in different rooms.
- ``maze``: a bitmap maze (a random spanning tree of cells, one-pixel-exact walls at
  0.05 m/pixel); start and goal in different cells.
- ``enclosed``: the goal inside a closed room of four overlapping rectangles (Fig. 4.9),
  among a few convex obstacles: unreachable.
- ``maze_poly``: the ``maze`` of the same seed given as polygons (:func:`as_polygons`: each
  run of occupied pixels a rectangle, overlapping its neighbours), so a controller's result
  on a bitmap can be set against the same world's.

Not benchmark families by default: ``mixed`` (a field of boxes, circles and triangles, a
user's first world).

A :class:`NavWorld` holds the obstacles (scenario ``obstacles:`` entries) or the maze
bitmap, the start pose and the goal. ``scenario(world, model, controller)`` writes it as
a scenario (the bitmap as a ROS map next to it) and returns the scenario's path;
``reachable(world, radius)`` is the ground truth: whether a disk of that radius can get
from the start to the goal (shapely: the free space shrunk by the radius, start and goal
in one piece of it).

>>> w = make_world("convex", 3)
>>> (w.family, w.seed, len(w.obstacles) > 3, reachable(w, 0.18))
('convex', 3, True, True)
>>> reachable(make_world("enclosed", 3), 0.18)
False
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

FAMILIES = ("convex", "acute", "rooms", "maze", "enclosed")
#: every family make_world knows (the benchmark's default set adds maze_poly and mixed)
ALL_FAMILIES = FAMILIES + ("maze_poly", "mixed")


@dataclass
class NavWorld:
    """One generated world: size, obstacles (scenario specs) or a bitmap, start, goal."""

    family: str
    seed: int
    size: tuple[float, float]
    start: tuple[float, float, float]       # x, y, heading_deg
    goal: tuple[float, float]
    obstacles: list[dict[str, Any]] = field(default_factory=list)
    bitmap: np.ndarray | None = None          # occupied cells, row 0 at the TOP (image order)
    resolution: float = 0.05

    @property
    def name(self) -> str:
        return f"{self.family}_{self.seed:04d}"


# geometry helpers ----------------------------------------------------------------------------

def _poly(points) -> dict[str, Any]:
    return {"type": "polygon", "points": [[round(float(x), 4), round(float(y), 4)] for x, y in points]}


def _rect(cx, cy, w, h, heading_deg=0.0) -> dict[str, Any]:
    return {"type": "rect", "center": [round(float(cx), 4), round(float(cy), 4)],
            "size": [round(float(w), 4), round(float(h), 4)], "heading_deg": round(float(heading_deg), 3)}


def obstacle_shape(spec: dict[str, Any]):
    """Shapely polygon of an obstacle spec (polygon, rect or circle)."""
    from shapely import affinity
    from shapely.geometry import Polygon, box
    if spec["type"] == "polygon":
        return Polygon(spec["points"])
    if spec["type"] == "circle":
        from shapely.geometry import Point
        return Point(*spec["center"]).buffer(spec["radius"], quad_segs=64)
    (cx, cy), (w, h) = spec["center"], spec["size"]
    return affinity.rotate(box(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2), spec.get("heading_deg", 0.0),
                           origin=(cx, cy))


def _convex(rng: np.random.Generator, cx: float, cy: float, r: float):
    from shapely.geometry import MultiPoint
    k = int(rng.integers(3, 8))
    ang = np.sort(rng.uniform(0, 2 * np.pi, k))
    rad = r * rng.uniform(0.6, 1.0, k)
    return MultiPoint(list(zip(cx + rad * np.cos(ang), cy + rad * np.sin(ang)))).convex_hull


def _acute_triangle(rng: np.random.Generator, cx: float, cy: float, size: float):
    """A triangle whose sharpest tip has an angle of 20-40°."""
    from shapely.geometry import Polygon
    tip = math.radians(rng.uniform(20.0, 40.0))
    length = size
    other = math.radians(rng.uniform(50.0, 180.0 - math.degrees(tip) - 30.0))
    # tip at the origin, one side along +x, the other at angle `tip`
    third = math.pi - tip - other
    b = length * math.sin(other) / math.sin(third)      # the second side from the tip
    pts = np.array([[0.0, 0.0], [length, 0.0], [b * math.cos(tip), b * math.sin(tip)]])
    pts -= pts.mean(axis=0)
    rot = rng.uniform(0, 2 * np.pi)
    c, s = math.cos(rot), math.sin(rot)
    pts = pts @ np.array([[c, s], [-s, c]])
    return Polygon(pts + (cx, cy))


def _field(rng: np.random.Generator, size, start, goal, n: int, make, gap: float = 0.7,
           clear: float = 0.9, tries: int = 3000) -> list:
    """Up to ``n`` shapes from ``make(rng)`` at least ``gap`` apart, ``clear`` off start/goal."""
    from shapely.geometry import Point
    shapes: list = []
    w, h = size
    for _ in range(tries):
        if len(shapes) >= n:
            break
        shape = make(rng)
        if shape.geom_type != "Polygon" or shape.area < 0.1:
            continue
        minx, miny, maxx, maxy = shape.bounds
        if minx < 0.5 or miny < 0.5 or maxx > w - 0.5 or maxy > h - 0.5:
            continue
        if shape.distance(Point(start[:2])) < clear or shape.distance(Point(goal)) < clear:
            continue
        if any(shape.distance(o) < gap for o in shapes):
            continue
        shapes.append(shape)
    return shapes


def _centre(rng: np.random.Generator, start, goal) -> tuple[float, float]:
    """An obstacle centre: half of them on the way from start to goal (near the m-line)."""
    if rng.random() < 0.5:
        u = rng.uniform(0.2, 0.8)
        return (start[0] + u * (goal[0] - start[0]) + rng.normal(0, 0.4),
                start[1] + u * (goal[1] - start[1]) + rng.normal(0, 0.6))
    return (rng.uniform(2.5, 9.5), rng.uniform(1.0, 7.0))


def _start_goal(rng: np.random.Generator, size) -> tuple[tuple[float, float, float], tuple[float, float]]:
    w, h = size
    start = (1.0, round(float(rng.uniform(1.5, h - 1.5)), 3), round(float(rng.uniform(-60, 60)), 1))
    goal = (round(w - 1.0, 3), round(float(rng.uniform(1.5, h - 1.5)), 3))
    return start, goal


# families ------------------------------------------------------------------------------------

def convex(seed: int) -> NavWorld:
    rng = np.random.default_rng([11, seed])
    size = (12.0, 8.0)
    start, goal = _start_goal(rng, size)
    n = int(rng.integers(6, 12))
    shapes = _field(rng, size, start, goal, n,
                    lambda g: _convex(g, *_centre(g, start, goal), g.uniform(0.5, 1.3)))
    return NavWorld("convex", seed, size, start, goal,
                    [_poly(list(p.exterior.coords)[:-1]) for p in shapes])


def acute(seed: int) -> NavWorld:
    rng = np.random.default_rng([12, seed])
    size = (12.0, 8.0)
    start, goal = _start_goal(rng, size)
    n = int(rng.integers(6, 12))

    def make(g):
        cx, cy = _centre(g, start, goal)
        if g.random() < 0.6:
            return _acute_triangle(g, cx, cy, g.uniform(1.0, 2.2))
        return _convex(g, cx, cy, g.uniform(0.5, 1.1))

    shapes = _field(rng, size, start, goal, n, make)
    return NavWorld("acute", seed, size, start, goal,
                    [_poly(list(p.exterior.coords)[:-1]) for p in shapes])


def _wall(rng: np.random.Generator, x0, y0, x1, y1, t, pieces: int) -> list[dict[str, Any]]:
    """An axis-aligned wall from (x0, y0) to (x1, y1) of thickness t as ``pieces`` overlapping
    rectangles (each overlaps the next by 0.1-0.4 m, the ends by t/2 beyond the corners)."""
    horizontal = abs(y1 - y0) < 1e-9
    a, b = (x0, x1) if horizontal else (y0, y1)
    a, b = min(a, b) - t / 2, max(a, b) + t / 2
    cuts = np.sort(rng.uniform(a + 0.3, b - 0.3, pieces - 1)) if pieces > 1 and b - a > 1.0 else np.array([])
    bounds = [a, *cuts.tolist(), b]
    out = []
    for lo, hi in zip(bounds, bounds[1:]):
        lo2 = max(a, lo - rng.uniform(0.1, 0.4)) if lo > a else lo
        hi2 = min(b, hi + rng.uniform(0.1, 0.4)) if hi < b else hi
        if horizontal:
            out.append(_rect((lo2 + hi2) / 2, y0, hi2 - lo2, t))
        else:
            out.append(_rect(x0, (lo2 + hi2) / 2, t, hi2 - lo2))
    return out


def rooms(seed: int) -> NavWorld:
    """A grid of nx x ny rooms: walls of overlapping rectangles, a door in enough of the
    inner walls that every room is connected (a random spanning tree, plus extra doors)."""
    rng = np.random.default_rng([13, seed])
    nx, ny = int(rng.integers(2, 4)), 2
    cw, ch = float(rng.uniform(2.6, 3.4)), float(rng.uniform(2.6, 3.4))
    margin = 0.6
    size = (round(nx * cw + 2 * margin, 3), round(ny * ch + 2 * margin, 3))
    t = float(rng.uniform(0.08, 0.25))
    xs = [margin + i * cw for i in range(nx + 1)]
    ys = [margin + j * ch for j in range(ny + 1)]
    # inner walls: between (i, j) and (i+1, j) the vertical x = xs[i+1]; between (i, j), (i, j+1)
    edges = [(("v", i, j), (i, j), (i + 1, j)) for i in range(nx - 1) for j in range(ny)] + \
            [(("h", i, j), (i, j), (i, j + 1)) for i in range(nx) for j in range(ny - 1)]
    order = rng.permutation(len(edges))
    parent = {(i, j): (i, j) for i in range(nx) for j in range(ny)}

    def find(c):
        while parent[c] != c:
            c = parent[c]
        return c

    doors = set()
    for k in order:
        key, a, b = edges[k]
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[ra] = rb
            doors.add(key)
        elif rng.random() < 0.3:
            doors.add(key)
    obstacles: list[dict[str, Any]] = []
    door_w = float(rng.uniform(0.8, 1.2))
    # the outer walls (closed)
    for y in (ys[0], ys[-1]):
        obstacles += _wall(rng, xs[0], y, xs[-1], y, t, int(rng.integers(1, 4)))
    for x in (xs[0], xs[-1]):
        obstacles += _wall(rng, x, ys[0], x, ys[-1], t, int(rng.integers(1, 4)))
    # inner walls, one room side at a time, with a door where chosen
    for key, a, b in edges:
        kind, i, j = key
        if kind == "v":
            x, lo, hi = xs[i + 1], ys[j], ys[j + 1]
        else:
            x, lo, hi = ys[j + 1], xs[i], xs[i + 1]
        segs = [(lo, hi)]
        if key in doors:
            c = float(rng.uniform(lo + 0.3 + door_w / 2 + t, hi - 0.3 - door_w / 2 - t))
            segs = [(lo, c - door_w / 2), (c + door_w / 2, hi)]
        for s0, s1 in segs:
            if kind == "v":
                obstacles += _wall(rng, x, s0, x, s1, t, int(rng.integers(1, 3)))
            else:
                obstacles += _wall(rng, s0, x, s1, x, t, int(rng.integers(1, 3)))
    cells = [(i, j) for i in range(nx) for j in range(ny)]
    a, b = rng.choice(len(cells), 2, replace=False)

    def spot(c):
        i, j = cells[c]
        return (round(xs[i] + cw * float(rng.uniform(0.3, 0.7)), 3), round(ys[j] + ch * float(rng.uniform(0.3, 0.7)), 3))

    s, g = spot(a), spot(b)
    return NavWorld("rooms", seed, size, (*s, round(float(rng.uniform(-180, 180)), 1)), g, obstacles)


def maze(seed: int) -> NavWorld:
    """A perfect maze (random depth-first spanning tree) of cols x rows cells as a bitmap."""
    rng = np.random.default_rng([14, seed])
    cols, rows = int(rng.integers(4, 6)), int(rng.integers(3, 5))
    res = 0.05
    cell_px = int(rng.integers(20, 27))          # 1.0-1.3 m
    wall_px = int(rng.integers(2, 4))            # 0.10-0.15 m
    # the open passages: (c, r) -> set of neighbours
    visited = np.zeros((cols, rows), dtype=bool)
    stack = [(int(rng.integers(cols)), int(rng.integers(rows)))]
    visited[stack[0]] = True
    links: set[tuple[tuple[int, int], tuple[int, int]]] = set()
    while stack:
        c, r = stack[-1]
        nbrs = [(c + dc, r + dr) for dc, dr in ((1, 0), (-1, 0), (0, 1), (0, -1))
                if 0 <= c + dc < cols and 0 <= r + dr < rows and not visited[c + dc, r + dr]]
        if not nbrs:
            stack.pop()
            continue
        n = nbrs[int(rng.integers(len(nbrs)))]
        links.add(((c, r), n))
        links.add((n, (c, r)))
        visited[n] = True
        stack.append(n)
    pitch = cell_px + wall_px
    h, w = rows * pitch + wall_px, cols * pitch + wall_px
    occ = np.ones((h, w), dtype=bool)                 # row 0 at the bottom while drawing
    for c in range(cols):
        for r in range(rows):
            x0, y0 = wall_px + c * pitch, wall_px + r * pitch
            occ[y0:y0 + cell_px, x0:x0 + cell_px] = False
            if ((c, r), (c + 1, r)) in links:
                occ[y0:y0 + cell_px, x0 + cell_px:x0 + pitch] = False
            if ((c, r), (c, r + 1)) in links:
                occ[y0 + cell_px:y0 + pitch, x0:x0 + cell_px] = False
    cells = [(c, r) for c in range(cols) for r in range(rows)]
    a, b = rng.choice(len(cells), 2, replace=False)

    def centre(k):
        c, r = cells[k]
        return (round((wall_px + c * pitch + cell_px / 2) * res, 3), round((wall_px + r * pitch + cell_px / 2) * res, 3))

    s, g = centre(a), centre(b)
    return NavWorld("maze", seed, (w * res, h * res), (*s, round(float(rng.choice([0, 90, 180, -90])), 1)), g,
                    [], occ[::-1].copy(), res)


def enclosed(seed: int) -> NavWorld:
    """The goal inside a closed room of four overlapping rectangles, a few convex obstacles
    round it: unreachable (Fig. 4.9)."""
    from shapely.geometry import Point
    rng = np.random.default_rng([15, seed])
    size = (12.0, 8.0)
    start, _ = _start_goal(rng, size)
    rw, rh = float(rng.uniform(1.6, 3.2)), float(rng.uniform(1.6, 3.2))
    cx, cy = float(rng.uniform(6.5, 9.0)), float(rng.uniform(2.8, 5.2))
    t = float(rng.uniform(0.08, 0.3))
    heading = float(rng.uniform(-45, 45)) if rng.random() < 0.5 else 0.0
    over = [float(rng.uniform(0.0, 0.3)) for _ in range(4)]
    walls = [(0.0, rh / 2, rw + t + over[0], t), (0.0, -rh / 2, rw + t + over[1], t),
             (rw / 2, 0.0, t, rh + t + over[2]), (-rw / 2, 0.0, t, rh + t + over[3])]
    c, s = math.cos(math.radians(heading)), math.sin(math.radians(heading))
    obstacles = []
    for dx, dy, w, h in walls:
        jx, jy = rng.uniform(-0.05, 0.05, 2) * (over[0] > 0.05)   # a little misalignment
        obstacles.append(_rect(cx + c * dx - s * dy + jx, cy + s * dx + c * dy + jy, w, h, heading))
    room = [obstacle_shape(o) for o in obstacles]
    from shapely.ops import unary_union
    ring = unary_union(room)
    gx, gy = cx + float(rng.uniform(-0.2, 0.2)) * rw, cy + float(rng.uniform(-0.2, 0.2)) * rh
    others = _field(rng, size, start, (gx, gy), int(rng.integers(0, 5)),
                    lambda g: _convex(g, g.uniform(2.5, 9.5), g.uniform(1.0, 7.0), g.uniform(0.4, 1.0)))
    others = [o for o in others if o.distance(ring.convex_hull) > 0.8 and o.distance(Point(start[:2])) > 0.9]
    obstacles += [_poly(list(p.exterior.coords)[:-1]) for p in others]
    return NavWorld("enclosed", seed, size, start, (round(gx, 3), round(gy, 3)), obstacles)


def mixed(seed: int, n: int = 7) -> NavWorld:
    """A field of ``n`` boxes (at any heading), circles and triangles: a user's first world.
    Not a benchmark family; the regression tests' field with a triangle."""
    rng = np.random.default_rng([16, seed])
    size = (12.0, 8.0)
    start, goal = _start_goal(rng, size)
    specs: list[dict[str, Any]] = []

    def make(g):
        from shapely import affinity
        from shapely.geometry import Point, box
        cx, cy = _centre(g, start, goal)
        kind = ("box", "circle", "triangle")[len(specs) % 3]
        if kind == "box":
            w, h, a = g.uniform(0.5, 1.6), g.uniform(0.4, 1.2), g.uniform(0, 180)
            shape = affinity.rotate(box(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2), a, origin=(cx, cy))
            spec = _rect(cx, cy, w, h, a)
        elif kind == "circle":
            r = g.uniform(0.3, 0.8)
            shape, spec = Point(cx, cy).buffer(r, quad_segs=32), {"type": "circle", "center": [round(cx, 4), round(cy, 4)],
                                                                  "radius": round(r, 4)}
        else:
            shape = _acute_triangle(g, cx, cy, g.uniform(1.0, 1.8))
            spec = _poly(list(shape.exterior.coords)[:-1])
        make.last = spec
        return shape

    shapes: list = []
    from shapely.geometry import Point
    for _ in range(3000):
        if len(shapes) >= n:
            break
        shape = make(rng)
        minx, miny, maxx, maxy = shape.bounds
        if minx < 0.5 or miny < 0.5 or maxx > size[0] - 0.5 or maxy > size[1] - 0.5:
            continue
        if shape.distance(Point(start[:2])) < 0.9 or shape.distance(Point(goal)) < 0.9:
            continue
        if any(shape.distance(o) < 0.7 for o in shapes):
            continue
        shapes.append(shape)
        specs.append(make.last)
    return NavWorld("mixed", seed, size, start, goal, specs)


def as_polygons(world: NavWorld) -> NavWorld:
    """The same bitmap world with its occupied pixels as rectangles: each run of a pixel row,
    merged with the same run in the rows above it (exactly the occupied cells, no more).

    >>> w = make_world("maze", 2)
    >>> p = as_polygons(w)
    >>> p.bitmap is None and len(p.obstacles) > 10, round(obstacle_geometry(p).area, 6) == round(obstacle_geometry(w).area, 6)
    (True, True)
    """
    res = world.resolution
    occ = world.bitmap[::-1]                    # row 0 at the bottom
    open_runs: dict[tuple[int, int], int] = {}  # (x0, x1) -> first row
    rects = []

    def close(x0: int, x1: int, y0: int, y1: int) -> None:
        rects.append({"type": "rect", "center": [float((x0 + x1) / 2 * res), float((y0 + y1) / 2 * res)],
                      "size": [float((x1 - x0) * res), float((y1 - y0) * res)]})

    for iy in range(occ.shape[0] + 1):
        runs = set()
        if iy < occ.shape[0]:
            row = np.concatenate(([0], occ[iy].astype(np.int8), [0]))
            edges = np.flatnonzero(np.diff(row))
            runs = {(int(x0), int(x1)) for x0, x1 in zip(edges[::2], edges[1::2])}
        for run in [r for r in open_runs if r not in runs]:
            close(run[0], run[1], open_runs.pop(run), iy)
        for run in runs:
            open_runs.setdefault(run, iy)
    return NavWorld(world.family, world.seed, world.size, world.start, world.goal, rects)


def maze_poly(seed: int) -> NavWorld:
    """The ``maze`` of ``seed`` as polygons (:func:`as_polygons`)."""
    w = as_polygons(maze(seed))
    return NavWorld("maze_poly", seed, w.size, w.start, w.goal, w.obstacles)


_MAKERS = {"convex": convex, "acute": acute, "rooms": rooms, "maze": maze, "enclosed": enclosed,
           "maze_poly": maze_poly, "mixed": mixed}


def make_world(family: str, seed: int) -> NavWorld:
    """World ``seed`` of ``family`` (one of :data:`ALL_FAMILIES`)."""
    if family not in _MAKERS:
        raise ValueError(f"unknown world family {family!r}; expected one of {', '.join(ALL_FAMILIES)}")
    return _MAKERS[family](int(seed))


# ground truth --------------------------------------------------------------------------------

def obstacle_geometry(world: NavWorld):
    """Shapely union of the world's obstacles (bitmap cells included)."""
    from shapely.geometry import box
    from shapely.ops import unary_union
    parts = [obstacle_shape(o) for o in world.obstacles]
    if world.bitmap is not None:
        res = world.resolution
        occ = world.bitmap[::-1]                        # row 0 at the bottom
        ys, xs = np.nonzero(occ)
        parts += [box(x * res, y * res, (x + 1) * res, (y + 1) * res) for y, x in zip(ys.tolist(), xs.tolist())]
    return unary_union(parts)


def reachable(world: NavWorld, radius: float) -> bool:
    """Can a disk of ``radius`` get from the start to the goal? (the free space inside the
    world rectangle shrunk by ``radius``: start and goal in one connected piece)."""
    from shapely.geometry import Point, box
    free = box(0.0, 0.0, *world.size).difference(obstacle_geometry(world)).buffer(-radius, quad_segs=8)
    s, g = Point(world.start[:2]), Point(world.goal)
    pieces = getattr(free, "geoms", [free])
    return any(p.covers(s) and p.covers(g) for p in pieces)


def start_is_free(world: NavWorld, radius: float) -> bool:
    from shapely.geometry import Point
    geom = obstacle_geometry(world)
    x, y = world.start[:2]
    w, h = world.size
    return radius <= x <= w - radius and radius <= y <= h - radius and \
        Point(x, y).distance(geom) > radius + 0.02


# writing -------------------------------------------------------------------------------------

def _png(occ_top_first: np.ndarray) -> bytes:
    from PIL import Image
    buf = io.BytesIO()
    Image.fromarray(np.where(occ_top_first, 0, 255).astype(np.uint8), mode="L").save(buf, format="PNG")
    return buf.getvalue()


def scenario(world: NavWorld, folder: str | Path, model: Any, controller: dict[str, Any],
             max_time: float = 900.0, dt: float = 0.02, seed: int = 1, name: str | None = None) -> Path:
    """Write ``world`` as a scenario in ``folder`` driving robot ``model`` (a mapping or a
    path) with ``controller`` (``{class, params}``); returns the scenario file."""
    import yaml
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    stem = name or world.name
    w: dict[str, Any] = {"size": [round(world.size[0], 4), round(world.size[1], 4)], "obstacles": world.obstacles}
    if world.bitmap is not None:
        (folder / f"{stem}.png").write_bytes(_png(world.bitmap))
        (folder / f"{stem}.map.yaml").write_text(
            f"image: {stem}.png\nresolution: {world.resolution}\norigin: [0.0, 0.0, 0.0]\n"
            "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
        w["map"] = f"{stem}.map.yaml"
    doc = {"name": stem, "seed": seed, "dt": dt, "max_time": max_time, "world": w,
           "robots": [{"name": "r1", "model": model if isinstance(model, dict) else str(model),
                       "pose": list(world.start), "goal": list(world.goal), "controller": controller}]}
    path = folder / f"{stem}.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path

"""The batched ray caster against geometry with known analytic answers (McGough §3.14:
lidar on a bitmap; §8.4.2 lidar). Both backends (numba grid march, numpy fallback) are
checked against the closed forms and against each other, and the culled (indexed) moving
geometry against testing every robot and object, bit for bit."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

import arena
from arena.sensors.raycast import (HAVE_NUMBA, MOVABLE, NONE, ROBOT, STATIC, Bodies, RayCaster, RayHits,
                                   raycaster)
from arena.world import World

BACKENDS = ["numpy"] + (["numba"] if HAVE_NUMBA else [])
POSES = [(3.0, 2.0), (0.4, 0.3), (5.7, 3.6), (1.234, 2.987)]


def beams(n: int = 360, offset: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    ang = offset - math.pi + 2 * math.pi * np.arange(n) / n
    return ang, np.column_stack([np.cos(ang), np.sin(ang)])


def rect_exit(x: float, y: float, ang: np.ndarray, x0: float, y0: float, x1: float, y1: float) -> np.ndarray:
    """Distance from inside a rectangle to its boundary along each angle (slab method)."""
    c, s = np.cos(ang), np.sin(ang)
    with np.errstate(divide="ignore"):
        tx = np.where(c > 0, (x1 - x) / c, np.where(c < 0, (x0 - x) / c, np.inf))
        ty = np.where(s > 0, (y1 - y) / s, np.where(s < 0, (y0 - y) / s, np.inf))
    return np.minimum(tx, ty)


def box_entry(x: float, y: float, ang: np.ndarray, x0: float, y0: float, x1: float, y1: float) -> np.ndarray:
    """Distance from outside to an axis-aligned box along each angle (inf when missed)."""
    c, s = np.cos(ang), np.sin(ang)
    with np.errstate(divide="ignore", invalid="ignore"):
        ax, bx = (x0 - x) / c, (x1 - x) / c
        ay, by = (y0 - y) / s, (y1 - y) / s
    tx0 = np.where(c != 0, np.minimum(ax, bx), np.where((x0 <= x) & (x <= x1), -np.inf, np.inf))
    tx1 = np.where(c != 0, np.maximum(ax, bx), np.where((x0 <= x) & (x <= x1), np.inf, -np.inf))
    ty0 = np.where(s != 0, np.minimum(ay, by), np.where((y0 <= y) & (y <= y1), -np.inf, np.inf))
    ty1 = np.where(s != 0, np.maximum(ay, by), np.where((y0 <= y) & (y <= y1), np.inf, -np.inf))
    t0, t1 = np.maximum(tx0, ty0), np.minimum(tx1, ty1)
    return np.where((t0 <= t1) & (t0 >= 0), t0, np.inf)


@pytest.mark.parametrize("backend", BACKENDS)
def test_square_room_exact(backend):
    """A 6 x 4 m room: every beam's range is the slab distance to the walls, to 1e-9."""
    world = World((6.0, 4.0))
    caster = RayCaster(world, backend)
    for x, y in POSES:
        ang, d = beams(360, offset=0.0123)
        hits = caster.cast((x, y), d, 100.0)
        np.testing.assert_allclose(hits.ranges, rect_exit(x, y, ang, 0, 0, 6, 4), rtol=0, atol=1e-9)
        assert np.all(hits.kinds == STATIC)
        # the hit points lie on the walls and the normals face back into the room
        np.testing.assert_allclose(hits.points, np.column_stack([x + hits.ranges * d[:, 0],
                                                                  y + hits.ranges * d[:, 1]]), atol=1e-12)
        assert np.all(np.einsum("ij,ij->i", hits.normals, d) < 0)


@pytest.mark.parametrize("backend", BACKENDS)
def test_beyond_max_range_is_inf(backend):
    world = World((6.0, 4.0))
    ang, d = beams(90)
    hits = RayCaster(world, backend).cast((3.0, 2.0), d, 0.9)
    assert np.all(np.isinf(hits.ranges)) and np.all(hits.kinds == NONE) and np.all(hits.ids == -1)
    hits = RayCaster(world, backend).cast((3.0, 2.0), d, 2.5)
    exact = rect_exit(3.0, 2.0, ang, 0, 0, 6, 4)
    np.testing.assert_array_equal(np.isinf(hits.ranges), exact > 2.5)


def _ngon_room(n: int, radius: float, cx: float, cy: float) -> World:
    """A circular room: the inside of a regular n-gon (circumradius ``radius``), built as a
    ring of trapezoid obstacles between it and a larger n-gon."""
    world = World((2 * cx, 2 * cy))
    k = np.arange(n + 1) * 2 * math.pi / n
    inner = np.column_stack([cx + radius * np.cos(k), cy + radius * np.sin(k)])
    outer = np.column_stack([cx + (radius + 0.5) * np.cos(k), cy + (radius + 0.5) * np.sin(k)])
    for i in range(n):
        pts = [tuple(inner[i]), tuple(outer[i]), tuple(outer[i + 1]), tuple(inner[i + 1])]
        world.add_static({"type": "polygon", "points": pts}, f"ring{i}")
    return world


@pytest.mark.parametrize("backend", BACKENDS)
def test_circular_room(backend):
    """Inside a regular 720-gon: ranges equal the n-gon's exact line distances (apothem
    a = R cos(pi/n)) to 1e-9, and the circle's closed form within the sag R(1 - cos(pi/n))."""
    n, R, cx, cy = 720, 2.0, 3.0, 3.0
    caster = RayCaster(_ngon_room(n, R, cx, cy), backend)
    mids = (np.arange(n) + 0.5) * 2 * math.pi / n
    nrm = np.column_stack([np.cos(mids), np.sin(mids)])
    apothem = R * math.cos(math.pi / n)
    for px, py in [(3.0, 3.0), (3.7, 2.6), (2.1, 3.9)]:
        ang, d = beams(360, offset=0.00731)
        hits = caster.cast((px, py), d, 10.0)
        rel = np.array([px - cx, py - cy])
        along = nrm @ d.T                                # (n, R)
        with np.errstate(divide="ignore"):
            t = np.where(along > 0, (apothem - nrm @ rel)[:, None] / along, np.inf)
        np.testing.assert_allclose(hits.ranges, t.min(axis=0), rtol=0, atol=1e-9)
        b = d @ rel
        circle = -b + np.sqrt(b * b - (rel @ rel - R * R))
        assert np.all(np.abs(hits.ranges - circle) <= R * (1 - math.cos(math.pi / n)) * 1.5 + 1e-12)


BOXES = [(1.0, 1.0, 1.5, 2.0), (4.0, 0.5, 4.3, 0.9), (2.5, 3.0, 3.5, 3.4), (5.0, 2.0, 5.5, 3.5)]


def _box_world() -> World:
    world = World((6.0, 4.0))
    for i, (x0, y0, x1, y1) in enumerate(BOXES):
        world.add_static({"type": "rect", "center": ((x0 + x1) / 2, (y0 + y1) / 2),
                          "size": (x1 - x0, y1 - y0), "heading": 0.0}, f"box{i}")
    return world


@pytest.mark.parametrize("backend", BACKENDS)
def test_known_boxes(backend):
    caster = RayCaster(_box_world(), backend)
    for x, y in [(3.0, 2.0), (0.5, 3.5), (2.0, 0.5), (4.6, 1.5)]:
        ang, d = beams(720, offset=0.001)
        expect = rect_exit(x, y, ang, 0, 0, 6, 4)
        for box in BOXES:
            expect = np.minimum(expect, box_entry(x, y, ang, *box))
        hits = caster.cast((x, y), d, 20.0)
        np.testing.assert_allclose(hits.ranges, expect, rtol=0, atol=1e-9)


@pytest.mark.parametrize("backend", BACKENDS)
def test_bitmap_ranges_within_one_pixel(backend, write_png, write_yaml):
    """§3.14's lidar on a bitmap: a 200 x 160 px image (5 cm pixels) with a pixel box and a
    pixel disk; ranges are exact to the box's pixel edges and within one pixel of the disk."""
    res = 0.05
    img = np.full((160, 200), 255, dtype=np.uint8)           # row 0 is the top (y = 8 m)
    img[160 - 60:160 - 40, 120:150] = 0                       # box x 6.0-7.5, y 2.0-3.0
    yy, xx = np.mgrid[0:160, 0:200]
    cxp, cyp, rp = 50.0, 160 - 110.0, 16.0                    # disk centre (2.5, 5.5) m, r 0.8 m
    img[(xx + 0.5 - cxp) ** 2 + (yy + 0.5 - cyp) ** 2 <= rp ** 2] = 0
    write_png("m.png", img)
    write_yaml("m.yaml", {"image": "m.png", "resolution": res, "origin": [0, 0, 0]})
    path = write_yaml("w.yaml", {"world": {"size": [10, 8], "map": "m.yaml"}, "robots": []})
    sim = arena.load(path)
    caster = RayCaster(sim.world, backend)
    for x, y in [(4.0, 2.5), (4.5, 5.5), (1.0, 1.0)]:
        ang, d = beams(720, offset=0.0007)
        hits = caster.cast((x, y), d, 20.0)
        box = np.minimum(rect_exit(x, y, ang, 0, 0, 10, 8), box_entry(x, y, ang, 6.0, 2.0, 7.5, 3.0))
        rel = np.array([x - 2.5, y - 5.5])
        b = d @ rel
        disc = b * b - (rel @ rel - 0.8 ** 2)
        disk = np.where((disc >= 0) & (-b - np.sqrt(np.maximum(disc, 0)) > 0),
                        -b - np.sqrt(np.maximum(disc, 0)), np.inf)
        # rays passing within two pixels of the disk's rim may graze its pixel staircase
        miss = np.abs(d[:, 0] * rel[1] - d[:, 1] * rel[0]) > 0.8 + 2 * res
        clear = (miss | (b > 0)) & (box < disk)
        np.testing.assert_allclose(hits.ranges[clear], box[clear], rtol=0, atol=1e-9)
        near = (np.abs(d[:, 0] * rel[1] - d[:, 1] * rel[0]) < 0.8 - 2 * res) & (disk < box - 2 * res)
        assert near.sum() > 0 or (x, y) == (1.0, 1.0)
        assert np.all(np.abs(hits.ranges[near] - disk[near]) <= res * math.sqrt(2) + 1e-9)


def test_backends_agree_on_random_geometry():
    """Random polygons, circles, a movable box and robots: identical hits from both backends."""
    if not HAVE_NUMBA:
        pytest.skip("numba not installed")
    rng = np.random.default_rng(7)
    world = World((10.0, 8.0))
    for i in range(40):
        world.add_static({"type": "rect", "center": tuple(rng.uniform(1, 9, 2)), "size": tuple(rng.uniform(0.1, 0.8, 2)),
                          "heading": float(rng.uniform(0, 3))}, f"o{i}")
    for i in range(5):
        world.add_static({"type": "circle", "center": tuple(rng.uniform(1, 7, 2)), "radius": 0.3}, f"c{i}")
    world.add_movable({"type": "rect", "center": (5.0, 4.0), "size": (0.5, 0.3), "heading": 0.3, "mass": 1.0,
                       "floor_friction": 0.5}, "box")
    fast, slow = RayCaster(world, "numba"), RayCaster(world, "numpy")
    origins = rng.uniform(0.1, 9.9, (2000, 2))
    angles = rng.uniform(-math.pi, math.pi, 2000)
    d = np.column_stack([np.cos(angles), np.sin(angles)])
    rmax = rng.uniform(0.5, 12.0, 2000)
    a, b = fast.cast(origins, d, rmax), slow.cast(origins, d, rmax)
    np.testing.assert_array_equal(a.prims, b.prims)
    np.testing.assert_array_equal(a.prim_ids, b.prim_ids)
    np.testing.assert_array_equal(a.kinds, b.kinds)
    np.testing.assert_allclose(a.ranges, b.ranges, rtol=0, atol=1e-12)
    np.testing.assert_allclose(a.normals, b.normals, rtol=0, atol=1e-12)
    assert (a.kinds == MOVABLE).any() and np.isinf(a.ranges).any()


ROBOTS_YAML = """
world:
  size: [6, 4]
  obstacles: [{type: rect, center: [3.0, 3.0], size: [0.4, 0.4], movable: true}]
robots:
  - name: me
    pose: [3, 2, 0]
    model: {shape: {type: circle, radius: 0.2},
            drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1},
            sensors: [{name: lidar, type: lidar, beams: 360, range: [0.05, 10]}]}
  - name: other
    pose: [4.5, 2, 0]
    model: {shape: {type: circle, radius: 0.25},
            drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}
  - name: square
    pose: [1.0, 2, 0]
    model: {shape: {type: polygon, points: [[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2]]},
            drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}
"""


@pytest.mark.parametrize("backend", BACKENDS)
def test_robots_and_movables_are_seen_but_not_self(backend, monkeypatch):
    monkeypatch.setenv("ARENA_RAYCAST", backend)
    sim = arena.load_text(ROBOTS_YAML)
    assert raycaster(sim.world).backend == backend
    assert raycaster(sim.world) is raycaster(sim.world)          # preprocessed once per world
    scan = sim.robots[0].sensors[0].reading
    ang = scan.angles
    by_deg = {int(round(math.degrees(a))): r for a, r in zip(ang, scan.ranges)}
    assert by_deg[0] == pytest.approx(1.5 - 0.25, abs=1e-9)       # the other (circular) robot
    assert by_deg[-180] == pytest.approx(2.0 - 0.2, abs=1e-9)      # the square robot's face
    assert by_deg[90] == pytest.approx(1.0 - 0.2, abs=1e-9)       # the movable box's face
    assert by_deg[-90] == pytest.approx(2.0, abs=1e-9)            # the wall, not its own body
    assert np.all(scan.ranges > 0.2)                              # never its own radius
    hits = raycaster(sim.world).cast((3, 2), [[1, 0], [0, 1], [-1, 0]], 10.0, exclude_robot=0,
                                     robots=sim.robots)
    assert hits.kinds.tolist() == [ROBOT, MOVABLE, ROBOT] and hits.ids.tolist() == [1, 0, 2]
    np.testing.assert_allclose(hits.normals[0], [-1, 0], atol=1e-12)


# --- static circles in the grid -----------------------------------------------------------------

def _ray_circle(o: np.ndarray, d: np.ndarray, c: np.ndarray, r: float) -> np.ndarray:
    """Closed-form entry distance of rays from outside a circle: the smaller root of
    |o + t d - c|² = r² (d unit), inf when the ray misses or the circle is behind."""
    rel = o - c
    b = d @ rel
    disc = b * b - (rel @ rel - r * r)
    root = -b - np.sqrt(np.maximum(disc, 0.0))
    return np.where((disc >= 0) & (root >= 0), root, np.inf)


@pytest.mark.parametrize("backend", BACKENDS)
@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 2 ** 32 - 1), count=st.sampled_from([1, 7, 60, 400]))
def test_static_circles_match_the_analytic_ray_circle_distance(backend, seed, count):
    """Random disks (overlapping allowed) in a 30 x 20 m room: from origins outside every
    disk, each beam's range is the nearest analytic ray-circle root or the wall's slab
    distance, to 1e-9; the hit reports the right circle (ties aside)."""
    rng = np.random.default_rng(seed)
    world = World((30.0, 20.0))
    centres = rng.uniform([1, 1], [29, 19], (count, 2))
    radii = rng.uniform(0.05, 1.5, count)
    for i, (c, r) in enumerate(zip(centres, radii)):
        world.add_static({"type": "circle", "center": tuple(c), "radius": float(r)}, f"c{i}")
    caster = RayCaster(world, backend)
    origins = []
    while len(origins) < 6:
        p = rng.uniform([0.2, 0.2], [29.8, 19.8])
        if np.all(np.hypot(*(centres - p).T) > radii + 1e-6):
            origins.append(p)
    for p in origins:
        ang, d = beams(360, offset=float(rng.uniform(0, 0.02)))
        per_circle = np.array([_ray_circle(p, d, c, r) for c, r in zip(centres, radii)])
        expect = np.minimum(rect_exit(p[0], p[1], ang, 0, 0, 30, 20), per_circle.min(axis=0))
        rmax = float(rng.uniform(3.0, 40.0))
        hits = caster.cast(p, d, rmax)
        expect = np.where(expect <= rmax, expect, np.inf)
        np.testing.assert_allclose(hits.ranges, expect, rtol=0, atol=1e-9)
        circ = (hits.prims == 1)
        best = per_circle.argmin(axis=0)
        with np.errstate(invalid="ignore"):   # inf - inf where no circle is hit
            clear = circ & (np.sort(per_circle, axis=0)[min(1, count - 1)] - per_circle.min(axis=0) > 1e-9)
        assert np.all(hits.prim_ids[clear] == best[clear]) and np.all(hits.kinds[circ] == STATIC)
        # the normal of a circle hit is radial, facing the origin
        rad = hits.points[circ] - centres[hits.prim_ids[circ]]
        np.testing.assert_allclose(hits.normals[circ], rad / np.hypot(*rad.T)[:, None], atol=1e-9)


# --- culling the moving geometry ----------------------------------------------------------------

def _moving_world(rng: np.random.Generator, n_movables: int) -> World:
    world = World((20.0, 15.0))
    for i in range(12):
        world.add_static({"type": "rect", "center": tuple(rng.uniform(1, 14, 2)), "size": tuple(rng.uniform(0.2, 1.0, 2)),
                          "heading": float(rng.uniform(0, 3))}, f"o{i}")
    world.add_static({"type": "circle", "center": (17.0, 7.0), "radius": 0.6}, "pillar")
    for i in range(n_movables):
        x, y = rng.uniform(1, 19), rng.uniform(1, 14)
        spec = ({"type": "circle", "center": (x, y), "radius": float(rng.uniform(0.05, 0.5))} if i % 2 else
                {"type": "rect", "center": (x, y), "size": tuple(rng.uniform(0.1, 0.9, 2)), "heading": float(rng.uniform(0, 3))})
        m = world.add_movable(dict(spec, mass=1.0, floor_friction=0.5), f"m{i}")
        m.body.angle = float(rng.uniform(-math.pi, math.pi))
    return world


def _scattered_poses(rng: np.random.Generator, world: World, robots: list) -> list[tuple[float, float, float]]:
    """The movables' poses where they stand, then each robot's drawn anywhere in the 20 x 15 m world."""
    poses = [(m.body.position.x, m.body.position.y, m.body.angle) for m in world.movables]
    return poses + [(float(rng.uniform(0, 20)), float(rng.uniform(0, 15)), float(rng.uniform(-4, 4))) for _ in robots]


def _robots(rng: np.random.Generator, n: int) -> list:
    """Stand-ins for robots (an index and a pymunk shape): disks, squares, triangles, hexagons."""
    import pymunk
    from types import SimpleNamespace
    out = []
    for i in range(n):
        kind = int(rng.integers(0, 4))
        if kind == 0:
            shape = pymunk.Circle(None, float(rng.uniform(0.05, 0.6)))
        else:
            k = (4, 3, 6)[kind - 1]
            a = np.arange(k) * 2 * math.pi / k + rng.uniform(0, 1)
            r = rng.uniform(0.1, 0.6)
            shape = pymunk.Poly(None, [(float(r * math.cos(t)), float(r * math.sin(t))) for t in a])
        out.append(SimpleNamespace(index=i, shape=shape))
    return out


@pytest.mark.parametrize("backend", BACKENDS)
@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), n_robots=st.integers(0, 120), n_movables=st.integers(0, 15),
       crowd=st.floats(0.5, 15.0))
def test_culled_casts_are_bit_identical_to_testing_every_body(backend, seed, n_robots, n_movables, crowd):
    """Random robots (disks and polygons, some overlapping, crowded into a square of side
    ``crowd``) and movable objects: casting against the indexed moving geometry gives
    exactly (bit for bit, every field) the hits of testing every robot and object, from
    origins anywhere (inside robots too), each ray ignoring a random robot; so does
    sweeping the primitives of a one-origin scan (``fan``) instead of marching its rays."""
    rng = np.random.default_rng(seed)
    world = _moving_world(rng, n_movables)
    robots = _robots(rng, n_robots)
    bodies = Bodies(world.movables, robots)
    lo = rng.uniform([0, 0], [20 - min(crowd, 20), 15 - min(crowd, 15)])
    poses = [(m.body.position.x, m.body.position.y, m.body.angle) for m in world.movables]
    poses += [(float(x), float(y), float(t)) for x, y, t in
              zip(*(lo + rng.uniform(0, 1, (n_robots, 2)) * np.minimum(crowd, [20, 15])).T, rng.uniform(-4, 4, n_robots))]
    dyn = bodies.geometry(poses)
    caster = RayCaster(world, backend)
    culled = caster.index(dyn)
    assert culled.indexed and not dyn.indexed
    n = 600
    origins = np.vstack([rng.uniform([-1, -1], [21, 16], (n // 2, 2)),                        # anywhere
                         np.array([p[:2] for p in poses[-n_robots:]] or [(5.0, 5.0)])[rng.integers(0, max(n_robots, 1), n // 2)]
                         + rng.normal(0, 0.2, (n // 2, 2))])                                  # in the crowd
    ang = rng.uniform(-math.pi, math.pi, n)
    ang[:40] = np.round(ang[:40] / (math.pi / 2)) * (math.pi / 2)                            # axis-aligned rays
    d = np.column_stack([np.cos(ang), np.sin(ang)])
    rmax = rng.uniform(0.1, 25.0, n)
    excl = rng.integers(-1, max(n_robots, 1), n)
    for o, r in ((origins, rmax), (origins[0], 10.0), (origins[-1], rmax)):   # many origins; one (a scan)
        a = caster.cast(o, d, r, excl, dynamic=dyn, fan=False)   # every ray marched, every body tested
        for fan in (None, True, False):
            b = caster.cast(o, d, r, excl, dynamic=culled, fan=fan)
            for field in RayHits._fields:
                np.testing.assert_array_equal(getattr(b, field), getattr(a, field), err_msg=f"{field} fan={fan}")


def test_bodies_place_every_outline_as_one_body_alone_would():
    """The vectorised placement equals placing each body with scalar trigonometry (the
    arithmetic the caster used per body before), bit for bit, in the documented order."""
    rng = np.random.default_rng(3)
    world = _moving_world(rng, 6)
    robots = _robots(rng, 30)
    poses = [(m.body.position.x, m.body.position.y, m.body.angle) for m in world.movables]
    poses += [tuple(float(v) for v in (*rng.uniform(0, 15, 2), rng.uniform(-9, 9))) for _ in robots]
    dyn = Bodies(world.movables, robots).geometry(poses)
    segs, circs = [], []
    outlines = [(m.shape.circle()[2], None) if m.shape.circle() is not None else
                (None, np.asarray(m.local_polygon.exterior.coords)) for m in world.movables]
    for r in robots:
        v = [tuple(p) for p in getattr(r.shape, "get_vertices", lambda: [])()]
        outlines.append((r.shape.radius, None) if not v else (None, np.array(v + v[:1])))
    for (x, y, th), (radius, ring) in zip(poses, outlines):
        if ring is None:
            circs.append((x, y, radius))
            continue
        c, s = math.cos(th), math.sin(th)
        wx, wy = x + c * ring[:, 0] - s * ring[:, 1], y + s * ring[:, 0] + c * ring[:, 1]
        segs.append(np.column_stack([wx[:-1], wy[:-1], wx[1:], wy[1:]]))
    np.testing.assert_array_equal(dyn.seg, np.vstack(segs))
    np.testing.assert_array_equal(dyn.circ, np.array(circs))
    kinds = [MOVABLE] * len(world.movables) + [ROBOT] * len(robots)
    ids = list(range(len(world.movables))) + [r.index for r in robots]
    per_seg = [(k, i) for (radius, ring), k, i in zip(outlines, kinds, ids) if ring is not None for _ in ring[1:]]
    assert list(zip(dyn.seg_kind.tolist(), dyn.seg_id.tolist())) == per_seg
    per_circ = [(k, i) for (radius, ring), k, i in zip(outlines, kinds, ids) if ring is None]
    assert list(zip(dyn.circ_kind.tolist(), dyn.circ_id.tolist())) == per_circ


def test_frame_casts_see_robots_and_objects_as_the_caster_does(monkeypatch):
    """A simulation's frame (indexed geometry, built once per step) and the caster's own
    per-call geometry from the robots give identical hits after the robots moved."""
    sim = arena.load_text(ROBOTS_YAML.replace("sensors: [{name: lidar, type: lidar, beams: 360, range: [0.05, 10]}]",
                                              "sensors: []"))
    sim.attach_controller(sim.robots[2], arena.load_controller(lambda obs: arena.Twist(0.3, 0.8)))
    for _ in range(30):
        sim.step()
    ang, d = beams(720, offset=0.003)
    for i, robot in enumerate(sim.robots):
        origin = sim.frame.poses[i][:2]
        a = sim.frame.cast(origin, d, 8.0, exclude_robot=i)
        b = raycaster(sim.world).cast(origin, d, 8.0, exclude_robot=i, robots=sim.robots)
        for field in RayHits._fields:
            np.testing.assert_array_equal(getattr(a, field), getattr(b, field), err_msg=field)
        assert set(a.kinds.tolist()) >= {STATIC, ROBOT}


@pytest.mark.skipif(not HAVE_NUMBA, reason="the bucket grid is the numba backend's index")
@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), n_robots=st.integers(25, 150), fine=st.sampled_from([1, 10]))
def test_every_primitive_is_listed_in_every_cell_it_touches(seed, n_robots, fine):
    """The index's contract, checked cell by cell with shapely: a segment is listed in
    every cell it meets, a circle in every cell its rim meets (rays from outside hit the
    rim), for the static grid and the moving bodies' grid (``fine``: ten times the cells);
    a march that visits the cells a ray crosses then tests every primitive it can hit."""
    import shapely
    rng = np.random.default_rng(seed)
    world = _moving_world(rng, 4)
    for i in range(30):
        world.add_static({"type": "circle", "center": tuple(rng.uniform(0, 20, 2)), "radius": float(rng.uniform(0.05, 2))},
                         f"disk{i}")
    robots = _robots(rng, n_robots)
    poses = _scattered_poses(rng, world, robots)
    caster = RayCaster(world, "numba")
    bodies = Bodies(world.movables, robots)
    dyn = caster.index(bodies.geometry(poses), bodies=fine * bodies.n_bodies)
    for seg, circ, g in ((dyn.seg, dyn.circ, dyn.grid), (caster.segments, caster.circles, caster._grid)):
        ix, iy = np.meshgrid(np.arange(g.nx), np.arange(g.ny))
        cells = shapely.box(g.gx0 + ix * g.h, g.gy0 + iy * g.h, g.gx0 + (ix + 1) * g.h, g.gy0 + (iy + 1) * g.h).ravel()
        lines = shapely.linestrings(seg.reshape(-1, 2, 2))
        rims = (shapely.get_exterior_ring(shapely.buffer(shapely.points(circ[:, :2]), circ[:, 2], quad_segs=64))
                if len(circ) else np.array([]))
        for c, cell in enumerate(cells):
            listed_s = set(g.items[g.start[c]:g.split[c]].tolist())
            listed_c = set(g.items[g.split[c]:g.start[c + 1]].tolist())
            shrunk = shapely.buffer(cell, -1e-7)    # clear of the boundary: no rounding questions
            need_s = set(np.flatnonzero(shapely.intersects(lines, shrunk)).tolist())
            need_c = set(np.flatnonzero(shapely.intersects(rims, shrunk)).tolist()) if len(circ) else set()
            assert need_s <= listed_s and need_c <= listed_c, c


@pytest.mark.parametrize("backend", BACKENDS)
@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), n_casts=st.integers(1, 40), n_robots=st.integers(0, 60))
def test_a_batch_of_casts_gives_each_cast_its_own_hits(backend, seed, n_casts, n_robots):
    """``cast_many`` (what a frame does with every range sensor due in a step) returns, for
    each cast, bit for bit what casting it alone returns: one-origin scans of many rays
    (swept), few rays, and rings with one origin per ray (marched), each with its own range
    and excluded robot."""
    rng = np.random.default_rng(seed)
    world = _moving_world(rng, 5)
    robots = _robots(rng, n_robots)
    poses = _scattered_poses(rng, world, robots)
    caster = RayCaster(world, backend)
    bodies = Bodies(world.movables, robots)
    dyn = caster.index(bodies.geometry(poses))
    casts = []
    for _ in range(n_casts):
        k = int(rng.choice([1, 5, 40, 360]))
        ang = np.sort(rng.uniform(-math.pi, math.pi, k)) if rng.random() < 0.5 else \
            rng.uniform(-3, 3) + 2 * math.pi * np.arange(k) / k
        d = np.column_stack([np.cos(ang), np.sin(ang)])
        o = rng.uniform([0, 0], [20, 15]) if rng.random() < 0.7 else rng.uniform([0, 0], [20, 15], (k, 2))
        casts.append((o, d, float(rng.uniform(0.5, 12)), int(rng.integers(-1, max(n_robots, 1)))))
    together = caster.cast_many(casts, dyn)
    assert len(together) == len(casts)
    for (o, d, rmax, excl), hits in zip(casts, together):
        alone = caster.cast(o, d, rmax, excl, dynamic=dyn)
        for field in RayHits._fields:
            np.testing.assert_array_equal(getattr(hits, field), getattr(alone, field), err_msg=field)


def test_the_frame_batches_the_range_sensors_due_in_a_step():
    """Range sensors due in a step are read with their group; a sensor with rays that is not
    a range sensor gets its hits from the step's batch of those: the same hits as casting
    its rays alone, and an extra request in the same frame casts alone."""
    from arena.sensors.frame import SensingFrame

    class Beams:        # a sensor with rays, not a RangeSensor
        def __init__(self, index, n):
            self.index, self.range_max, self.period_steps, self.n = index, 6.0, 2, n

        def rays(self, frame):
            x, y, th = frame.poses[self.index]
            ang = th + np.linspace(-1.0, 1.0, self.n)
            return np.array([x, y]), np.column_stack([np.cos(ang), np.sin(ang)])

    sensors = ("[{name: lidar, type: lidar, beams: 90, range: [0.05, 5]}, {name: sonar, type: sonar, count: 3, "
               "end_deg: 90, ring_radius: 0.1}, {name: ir, type: ir}, {name: slow, type: lidar, beams: 8, rate: 2}]")
    sim = arena.load_text(ROBOTS_YAML.replace("sensors: [{name: lidar, type: lidar, beams: 360, range: [0.05, 10]}]",
                                              f"sensors: {sensors}"))
    for _ in range(10):
        sim.step()
    extra = [Beams(0, 40), Beams(1, 3)]
    sim.robots[0].sensors.append(extra[0])
    sim.robots[1].sensors.append(extra[1])
    frame = SensingFrame(sim.world, sim.robots)
    frame.update(sim.frame.t, 20, sim.frame.poses)      # a step when the 2 Hz lidar is not due
    readings = {s.name: frame.reading(s) for s in sim.robots[0].sensors if hasattr(s, "readings_of")}
    assert set(readings) == {"lidar", "sonar", "ir", "slow"} and not frame._readings
    assert set(frame._batch) == {id(b) for b in extra}
    for b in extra:
        batched = frame.hits(b)
        origins, dirs = b.rays(frame)
        alone = frame.cast(origins, dirs, b.range_max, b.index)
        for field in RayHits._fields:
            np.testing.assert_array_equal(getattr(batched, field), getattr(alone, field), err_msg=field)
        np.testing.assert_array_equal(frame.hits(b).ranges, alone.ranges)      # not in the batch any more
    assert not frame._batch

@pytest.mark.parametrize("backend", BACKENDS)
@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), n_scans=st.integers(1, 30), rays=st.sampled_from([1, 5, 40, 360]),
       n_robots=st.integers(0, 60), per_ray=st.booleans())
def test_scans_cast_together_from_a_beam_table_are_each_scan_alone(backend, seed, n_scans, rays, n_robots, per_ray):
    """``cast_scans`` (a group of range sensors' samples in one call) gives each scan bit for
    bit the hits of casting it alone: its rays given one by one or as a :class:`Beams`
    table turned by its heading (turned in the kernel as ``Beams.turned`` turns it), one
    origin per scan (swept) or one per ray (marched), each scan with its own range and
    excluded robot; without details, the same ranges and nothing else."""
    from arena.sensors.raycast import Beams
    rng = np.random.default_rng(seed)
    world = _moving_world(rng, 4)
    robots = _robots(rng, n_robots)
    poses = _scattered_poses(rng, world, robots)
    caster = RayCaster(world, backend)
    dyn = caster.index(Bodies(world.movables, robots).geometry(poses))
    table = (np.sort(rng.uniform(-math.pi, math.pi, rays)) if rng.random() < 0.5
             else -math.pi + 2 * math.pi * np.arange(rays) / rays)
    headings = rng.uniform(-4, 4, n_scans).tolist()
    beams = Beams(np.cos(table), np.sin(table), np.array([math.cos(a) for a in headings]),
                  np.array([math.sin(a) for a in headings]))
    origins = rng.uniform([-1, -1], [21, 16], (n_scans * rays if per_ray else n_scans, 2))
    rmax = rng.uniform(0.5, 12, n_scans)
    excl = rng.integers(-1, max(n_robots, 1), n_scans)
    turned = beams.turned()
    by_table = caster.cast_scans(origins, beams, rays, rmax, excl, dyn)
    by_ray = caster.cast_scans(origins, turned, rays, rmax, excl, dyn)
    bare = caster.cast_scans(origins, beams, rays, rmax, excl, dyn, detail=False)
    np.testing.assert_array_equal(bare.ranges, by_table.ranges)
    if backend == "numba":
        assert all(v is None for v in bare[1:])
    for k in range(n_scans):
        rows = slice(k * rays, (k + 1) * rays)
        alone = caster.cast(origins[rows] if per_ray else origins[k], turned[rows], float(rmax[k]), int(excl[k]),
                            dynamic=dyn)
        for field in RayHits._fields:
            for hits in (by_table, by_ray):
                np.testing.assert_array_equal(getattr(hits, field)[rows], getattr(alone, field), err_msg=field)


@settings(max_examples=60, deadline=None)
@given(rows=st.lists(st.lists(st.sampled_from([0.0, -0.0, 0.05, 0.1, 0.3, 2.0, 9.999, 10.0, 10.5, -1.0, math.inf,
                                                -math.inf, math.nan]), min_size=4, max_size=4), min_size=1, max_size=6),
       lo=st.sampled_from([0.0, -0.0, 0.05, 0.1]), hi=st.sampled_from([2.0, 10.0]))
def test_range_limits_are_numpys_bit_for_bit(rows, lo, hi):
    """The range limits (nearer than range_min reads range_min, beyond range_max inf) give,
    bit for bit, what the numpy formulation gives, signed zeros, infinities and NaN included,
    whichever way they are computed."""
    from arena.sensors.range import Lidar
    sensors = [type("S", (), {"range_min": lo, "range_max": hi})() for _ in rows]
    out = Lidar.limit_rows(sensors, np.array(rows))
    ref = np.array(rows)
    np.maximum(ref, lo, out=ref, where=np.isfinite(ref))
    ref[ref > hi] = np.inf
    assert out.tobytes() == ref.tobytes()

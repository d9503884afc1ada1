"""Navigation on robots and worlds the controllers were not tuned on (McGough §4.3-4.6, §17).

The worlds come from seeds (worlds/nav/families.py); the robots are models a user might
write: bumpers with ordinary friction, rings of any layout, lidars with noise. Each test
states the book's behaviour and checks it, statuses included: ``unreachable`` only when
the algorithm has proven it.
"""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings, strategies as st

import arena

REPO = Path(__file__).resolve().parent.parent
NAV = REPO / "worlds" / "nav"


def _families():
    spec = importlib.util.spec_from_file_location("nav_families", NAV / "families.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["nav_families"] = module
    spec.loader.exec_module(module)
    return module


F = _families()


def model(radius=0.18, friction=0.7, drive="differential", ring=(8, 0.0, 315.0), lidar=None,
          mass=4.0) -> dict:
    """A robot model: disk, drive, bump ring ``(count, start_deg, end_deg)``, optional lidar."""
    drives = {"differential": {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.15,
                               "max_wheel_speed": 20},
              "mecanum": {"type": "mecanum", "wheel_radius": 0.05, "half_wheelbase": 0.1, "half_track": 0.12,
                          "max_wheel_speed": 20}}
    sensors = [{"name": "bump", "type": "bump_ring", "count": ring[0], "start_deg": ring[1], "end_deg": ring[2]},
               {"name": "pose", "type": "pose"}]
    if lidar is not None:
        sensors.append({"name": "lidar", "type": "lidar", **lidar})
    return {"shape": {"type": "circle", "radius": radius}, "mass": mass, "friction": friction,
            "drive": drives[drive], "sensors": sensors}


LIDAR = {"beams": 360, "fov_deg": 360, "range": [0.05, 5.0]}


def drive(world, tmp_path, robot: dict, controller: str, params: dict | None = None, max_time=900,
          name=None, overrides=None):
    """Run ``world`` with ``robot`` and ``controllers.<controller>``: (result, events)."""
    path = F.scenario(world, tmp_path, robot, {"class": f"controllers.{controller}", "params": params or {}},
                      max_time=max_time, name=name)
    result = arena.load(path, overrides=overrides).run()
    return result.robots["r1"], [e for e in result.events if e.get("robot") == "r1"]


# the failing cases of the issue, as regression tests -------------------------------------------

# A user's robot: a 0.15 m disk of 3 kg with a 12-switch bump ring from 0° to 330°, a 360-beam
# 4 m lidar and the default friction, in a field of boxes, circles and triangles.
USER_ROBOT = model(radius=0.15, mass=3.0, friction=0.7, ring=(12, 0.0, 330.0),
                   lidar={"beams": 360, "fov_deg": 360, "range": [0.05, 4.0]})


@pytest.mark.parametrize("controller", ["bug1:Bug1", "bug2:Bug2", "tangent_bug:TangentBug"])
def test_a_users_robot_with_default_friction_crosses_a_field_with_triangles(controller, tmp_path):
    """With friction 0.7 a bumper pressed into a triangle's vertex pinned the robot (1,400+
    collisions, gave_up): now the follower never pushes into what it touches."""
    world = F.make_world("mixed", 1)
    assert any(o["type"] == "polygon" for o in world.obstacles)          # there is a triangle
    assert F.reachable(world, 0.15)
    params = {"range_sensor": "none"} if controller.startswith("bug") else {}   # the tactile bugs by touch
    r, _ = drive(world, tmp_path, USER_ROBOT, controller, params)
    assert r.status == "reached_goal", (r.status, r.reason)
    assert r.path_length < 60.0


@pytest.mark.parametrize("controller", ["bug1:Bug1", "bug2:Bug2"])
@pytest.mark.parametrize("seed", [1, 2])
def test_goal_inside_four_overlapping_rectangles_is_unreachable(controller, seed, tmp_path):
    """§4.3.1/4.3.2, Fig. 4.9: the goal inside a closed room of four overlapping rectangles.
    A robot with a plausible bumper (0.7) used to stick where two walls overlap and give up;
    Bug 1 circumnavigates the room and Bug 2 returns to its hit point: ``unreachable``."""
    world = F.make_world("enclosed", seed)
    assert not F.reachable(world, 0.0) and sum(o["type"] == "rect" for o in world.obstacles) == 4
    r, events = drive(world, tmp_path, model(friction=0.7), controller, max_time=600)
    assert r.status == "unreachable", (r.status, r.reason)
    assert any(e["type"] == "hit_point" for e in events)


def _maze_as_polygons(world):
    """The same maze with its occupied pixels as (overlapping) rectangles: one per row run."""
    res = world.resolution
    occ = world.bitmap[::-1]                    # row 0 at the bottom
    rects = []
    for iy in range(occ.shape[0]):
        row = np.concatenate(([0], occ[iy].astype(np.int8), [0]))
        edges = np.flatnonzero(np.diff(row))
        for x0, x1 in zip(edges[::2], edges[1::2]):
            # one pixel taller than the run, so neighbouring rows overlap
            rects.append({"type": "rect", "center": [float((x0 + x1) / 2 * res), float((iy + 0.5) * res)],
                          "size": [float((x1 - x0) * res), float(2 * res) if iy + 1 < occ.shape[0] else float(res)]})
    return F.NavWorld(world.family, world.seed, world.size, world.start, world.goal, rects)


@pytest.mark.parametrize("seed", [2, 5])
def test_tangent_bug_solves_a_bitmap_maze_as_it_does_the_same_maze_as_polygons(seed, tmp_path):
    """§4.3.4 on a bitmap maze (pixel staircases, one-pixel-exact walls): tangent bug gave
    up on bitmaps that it solved as polygons. Now both arrive."""
    world = F.make_world("maze", seed)
    robot = model(lidar=LIDAR)
    bitmap, _ = drive(world, tmp_path, robot, "tangent_bug:TangentBug", name="bitmap")
    polys, _ = drive(_maze_as_polygons(world), tmp_path, robot, "tangent_bug:TangentBug", name="polygons")
    assert bitmap.status == "reached_goal", (bitmap.status, bitmap.reason)
    assert polys.status == "reached_goal", (polys.status, polys.reason)


def test_bug2_leaves_a_wall_it_has_touched_only_beside_it(tmp_path):
    """Found by the robustness benchmark (maze 34, a smooth bumper): Bug 2 met the m-line
    above a wall, closer to the goal, and refused to leave, because the touched point
    nearest to it lay beside it and tilted the wall's normal against the goal direction;
    it came back to its hit point and called a reachable goal ``unreachable``. The leave
    test sweeps the disk towards the goal instead (§4.3.2)."""
    world = F.make_world("maze", 34)
    assert F.reachable(world, 0.18 + 0.05)
    r, events = drive(world, tmp_path, model(friction=0.05), "bug2:Bug2")
    assert r.status == "reached_goal", (r.status, r.reason)
    assert any(e["type"] == "leave_point" for e in events)


@pytest.mark.parametrize("family, seed", [("rooms", 63), ("rooms", 158)])
def test_tangent_bug_goes_round_closer_before_it_calls_a_room_closed(family, seed, tmp_path):
    """Found by the robustness benchmark: in a room whose door is narrower than twice the
    follow distance (R + 0.1 m) but wide enough for the robot, tangent bug followed the
    walls past the door, closed the loop and reported a reachable goal ``unreachable``.
    A loop counts as proof only when followed close (R + 3 cm): it goes round again closer,
    finds the door and arrives (§4.3.4)."""
    world = F.make_world(family, seed)
    assert F.reachable(world, 0.18 + 0.05)
    r, events = drive(world, tmp_path, model(friction=0.05, lidar=LIDAR), "tangent_bug:TangentBug")
    assert r.status == "reached_goal", (r.status, r.reason)
    assert any(e["type"] == "follow_closer" for e in events)


@pytest.mark.parametrize("family, seed", [("maze", 21), ("maze", 143), ("rooms", 77)])
def test_a_holonomic_tangent_bug_rounds_a_wall_end_without_going_back(family, seed, tmp_path):
    """Found by the robustness benchmark (mazes, Mecanum): below a wall's end the corner
    being rounded stops being a jump in the range map once the face beyond it is in view,
    the wall's other end won the heuristic, and a holonomic robot, moving along its aim at
    once, went back and forth until its boundary-following starts piled up into a "cycle"
    (gave_up). The corner rounded stays the O_i (§4.3.4) while the way round it is open
    (rooms 77: seen from beside the wall's face, the side it was rounded on leads into
    the face, and keeping it there made the robot chatter along the face instead)."""
    world = F.make_world(family, seed)
    assert F.reachable(world, 0.18 + 0.05)
    r, events = drive(world, tmp_path, model(drive="mecanum", lidar=LIDAR), "tangent_bug:TangentBug")
    assert r.status == "reached_goal", (r.status, r.reason)
    assert not any(e["type"] in ("cycle", "fallback") for e in events)


def _cup_world():
    """A cup opening towards the start, hit deep inside: every tangent point from the goal
    to it is farther from the goal than the hit point."""
    return F.NavWorld("cup", 1, (14.0, 10.0), (1.0, 5.0, 0.0), (12.0, 5.0), [
        {"type": "rect", "center": [8.0, 5.0], "size": [0.3, 6.0]},      # the bottom of the cup
        {"type": "rect", "center": [6.5, 8.0], "size": [3.3, 0.3]},      # its sides
        {"type": "rect", "center": [6.5, 2.0], "size": [3.3, 0.3]}])


def test_bug3_reaches_a_goal_the_book_would_call_unreachable(tmp_path):
    """§4.3.3: the book's Bug 3 concludes "unreachable" back at its hit point; in this cup no
    point satisfies its leave rule, yet the goal is reachable. Bug 3 then falls back on Bug
    1's rule (it has been round the whole boundary) and arrives; without the fallback it stops
    with gave_up, never with unreachable."""
    world = _cup_world()
    assert F.reachable(world, 0.18)
    hit = (8.0 - 0.15 - 0.18, 5.0)
    corners = [(8.15, 8.15), (8.15, 1.85)]
    assert all(math.dist(c, world.goal) > math.dist(hit, world.goal) for c in corners)
    r, events = drive(world, tmp_path, model(), "bug3:Bug3")
    assert r.status == "reached_goal", (r.status, r.reason)
    assert any(e["type"] == "fallback" for e in events)
    strict, _ = drive(world, tmp_path, model(), "bug3:Bug3", {"fallback": False}, name="strict")
    assert strict.status == "gave_up" and "not proven" in strict.reason


def test_wavefront_plans_with_a_margin_that_keeps_off_the_walls(tmp_path):
    """§4.6: the default margin and a look-ahead that keeps clear of corners: no wall contact
    on fields with several obstacles, and a passage narrower than 2 (R + margin) is still
    planned through (with a smaller margin) instead of being called unreachable."""
    for seed in (1, 2, 3):
        r, events = drive(F.make_world("convex", seed), tmp_path, model(), "wavefront:Wavefront",
                          name=f"field{seed}")
        assert r.status == "reached_goal" and r.collisions == 0, (seed, r.status, r.collisions)
    lo, door = 1.77, 2 * 0.18 + 0.1                                     # a door 2R + 0.1 wide
    gap = F.NavWorld("gap", 1, (8.0, 4.0), (1.0, 2.0, 0.0), (7.0, 2.0), [
        {"type": "rect", "center": [4.0, lo / 2], "size": [0.4, lo]},
        {"type": "rect", "center": [4.0, (lo + door + 4.0) / 2], "size": [0.4, 4.0 - lo - door]}])
    assert F.reachable(gap, 0.18)
    r, events = drive(gap, tmp_path, model(), "wavefront:Wavefront", name="gap")
    path = next(e for e in events if e["type"] == "path")
    assert r.status == "reached_goal", (r.status, r.reason)
    assert path["margin"] < 0.12


def test_potential_field_walks_out_of_the_two_disk_notch():
    """Book exercise 17.3 #1: two overlapping disks form a notch that traps the plain
    potential field; with escape: random_walk (the controller's seeded generator) it walks
    out and arrives, the same way for the same seed."""
    plain = arena.load(NAV / "two_disks.yaml", overrides={"robots[0].controller.params": {}}).run()
    assert plain.robots["r1"].status == "gave_up" and "local minimum" in plain.robots["r1"].reason
    runs = [arena.load(NAV / "two_disks.yaml", seed=seed).run() for seed in (1, 1, 2)]
    for run in runs:
        assert run.robots["r1"].status == "reached_goal", run.robots["r1"].reason
        assert any(e["type"] == "escape" for e in run.events)
    assert runs[0].robots["r1"].path_length == runs[1].robots["r1"].path_length
    assert runs[0].robots["r1"].path_length != runs[2].robots["r1"].path_length


# properties -------------------------------------------------------------------------------------

def _small_field(seed: int) -> "F.NavWorld":
    """A small seeded field of convex obstacles (6 x 4.5 m) with room for a 0.5 m robot."""
    from shapely.geometry import Point
    rng = np.random.default_rng([99, seed])
    size = (7.0, 5.0)
    start, goal = (1.0, float(rng.uniform(1.5, 3.5)), 0.0), (6.0, float(rng.uniform(1.5, 3.5)))
    shapes = []
    for _ in range(400):
        if len(shapes) >= int(rng.integers(2, 5)):
            break
        u, spread = (0.5, 0.15) if not shapes else (rng.uniform(0.3, 0.7), 0.9)   # the first one blocks the m-line
        c = (start[0] + u * (goal[0] - start[0]) + rng.normal(0, 0.3),
             start[1] + u * (goal[1] - start[1]) + rng.normal(0, spread))
        shape = F._convex(rng, c[0], c[1], float(rng.uniform(0.4, 0.9)))
        minx, miny, maxx, maxy = shape.bounds
        if minx < 1.8 or maxx > 5.2 or miny < 0.3 or maxy > 4.7 or \
                shape.distance(Point(start[:2])) < 1.0 or shape.distance(Point(goal)) < 1.0 or \
                any(shape.distance(o) < 1.2 for o in shapes):
            continue
        shapes.append(shape)
    return F.NavWorld("field", seed, size, start, goal, [F._poly(list(p.exterior.coords)[:-1]) for p in shapes])


ring_layouts = st.one_of(
    st.tuples(st.integers(4, 32), st.just(0.0)).map(lambda t: (t[0], 0.0, 360.0 - 360.0 / t[0])),   # full
    st.tuples(st.integers(4, 32), st.floats(100.0, 150.0)).map(lambda t: (t[0], -t[1], t[1])))     # front arc


@pytest.mark.slow
@settings(max_examples=6, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 10_000), radius=st.floats(0.1, 0.5), friction=st.floats(0.0, 1.0),
       ring=ring_layouts, controller=st.sampled_from(["bug2:Bug2", "tangent_bug:TangentBug"]),
       drive_kind=st.sampled_from(["differential", "mecanum"]))
def test_bug2_and_tangent_bug_arrive_or_report_honestly(seed, radius, friction, ring, controller, drive_kind,
                                                        tmp_path_factory):
    """Random convex fields, robot radius 0.1-0.5 m, 4-32 switch rings (full or a front arc),
    bumper friction 0-1, differential or Mecanum: where a disk of that radius can reach the
    goal the robot arrives; it never reports ``unreachable`` for a reachable goal, and never
    runs into the scenario's time limit (it stops by its own bounds, with a reason)."""
    world = _small_field(seed)
    lidar = LIDAR if controller.startswith("tangent") else None
    robot = model(radius=radius, friction=friction, ring=ring, lidar=lidar, drive=drive_kind)
    if not F.start_is_free(world, radius):
        return
    r, _ = drive(world, tmp_path_factory.mktemp("p"), robot, controller, {"max_time": 300}, max_time=400)
    assert r.status != "timeout"
    if F.reachable(world, radius + 0.05):
        assert r.status == "reached_goal", (r.status, r.reason)
    elif not F.reachable(world, max(radius - 0.02, 0.0)):
        assert r.status in ("unreachable", "gave_up"), (r.status, r.reason)
    if r.status == "gave_up":
        assert r.reason

"""Behaviours (arena/behaviors/): obstacles and robots that move without a controller file.

A moving obstacle is a kinematic body: its centre follows its behaviour exactly, every range
sensor sees it where it is (the sensing frame's moving geometry), it pushes what it meets.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import arena
from arena.behaviors.movers import twist_towards
from arena.config import load_scenario_text
from arena.errors import ConfigError

DIFF = "{type: differential, wheel_radius: 0.05, axle_half_length: 0.1, max_wheel_speed: 20}"
LIDAR_BOT = ("{shape: {type: circle, radius: 0.15}, drive: %s, "
             "sensors: [{type: lidar, beams: 360, range: [0.05, 12], rate: 100}]}" % DIFF)


def scenario(obstacles: str, robots: str = "", max_time: float = 20, size=(12, 6)) -> arena.Simulation:
    return arena.load_text(f"""
max_time: {max_time}
world:
  size: [{size[0]}, {size[1]}]
  obstacles: [{obstacles}]
robots: [{robots}]
""")


def centre(sim: arena.Simulation, i: int = 0) -> tuple[float, float]:
    x, y = sim.world.moving[i].body.position
    return x, y


# waypoints: exact kinematics, seen by the lidar at the analytic range ----------------------------

def beam_range(sim: arena.Simulation, bearing_deg: float) -> float:
    scan = sim.robots[0].sensors[0].reading
    i = int(round((math.radians(bearing_deg) - scan.angle_min) / scan.angle_increment)) % len(scan.ranges)
    return float(scan.ranges[i])


@pytest.mark.parametrize("speed", [0.3, 0.8])
def test_obstacle_on_waypoints_is_seen_by_a_lidar_at_the_analytic_range(speed):
    """A disc of radius 0.4 goes from x = 9 to x = 3 along y = 3 at ``speed``; a lidar at
    (1, 3) looking along +x reads x(t) - 0.4 - 1 on its 0° beam, x(t) = 9 - speed t."""
    sim = scenario(f"{{type: circle, center: [9, 3], radius: 0.4, behavior: {{type: waypoints, "
                   f"points: [[3, 3]], speed: {speed}, mode: once}}}}",
                   f"{{name: r1, pose: [1, 3, 0], model: {LIDAR_BOT}}}")
    assert beam_range(sim, 0) == pytest.approx(9 - 0.4 - 1, abs=1e-9)
    checks = 0
    while sim.t < 6 / speed + 2:
        sim.step()
        if sim.steps % 37 == 0:
            x = max(3.0, 9 - speed * sim.t)
            assert centre(sim) == pytest.approx((x, 3.0), abs=1e-9)
            assert beam_range(sim, 0) == pytest.approx(x - 0.4 - 1, abs=1e-9)
            checks += 1
    assert checks > 10
    assert centre(sim) == pytest.approx((3.0, 3.0), abs=1e-9)   # `once`: it stays on the last point


def test_waypoints_loop_and_pingpong_visit_the_points_in_order():
    def visits(mode: str) -> list[int]:
        pts = [(2.0, 2.0), (4.0, 2.0), (4.0, 4.0)]
        sim = scenario(f"{{type: circle, center: [2, 2], radius: 0.2, behavior: {{type: waypoints, "
                       f"points: {[list(p) for p in pts]}, speed: 1.0, mode: {mode}}}}}", size=(6, 6))
        seen: list[int] = [0]     # it starts on the first point
        for _ in range(2000):
            sim.step()
            here = centre(sim)
            for k, p in enumerate(pts):
                if math.dist(here, p) < 1e-6 and (not seen or seen[-1] != k):
                    seen.append(k)
        return seen
    assert visits("loop")[:7] == [0, 1, 2, 0, 1, 2, 0]
    assert visits("pingpong")[:7] == [0, 1, 2, 1, 0, 1, 2]


def test_a_moving_obstacle_pushes_a_robot_and_is_not_pushed():
    sim = scenario("{type: rect, center: [6, 3], size: [0.4, 1.0], behavior: {type: waypoints, "
                   "points: [[2, 3]], speed: 0.5}}",
                   f"{{name: r1, pose: [4, 3, 0], model: {{shape: {{type: circle, radius: 0.15}}, drive: {DIFF}}}}}",
                   max_time=8)
    result = sim.run()
    x, y, _ = result.robots["r1"].final_pose
    assert x < 4.0 - 1.0                                   # shoved back by the moving wall
    assert centre(sim)[0] == pytest.approx(max(2.0, 6 - 0.5 * 8), abs=1e-9)   # on schedule
    assert result.robots["r1"].collisions >= 1
    hits = [e for e in result.events if e["type"] == "collision"]
    assert hits[0]["with_kind"] == "obstacle" and hits[0]["with_name"] == "mover0"


# the other behaviours ---------------------------------------------------------------------------

def test_patrol_waits_at_each_point():
    sim = scenario("{type: circle, center: [2, 3], radius: 0.2, behavior: {type: patrol, "
                   "points: [[2, 3], [4, 3]], speed: 1.0, wait: 1.5}}", max_time=10)
    xs = []
    for _ in range(800):
        sim.step()
        xs.append(centre(sim)[0])
    xs = np.array(xs)
    still = np.isclose(np.diff(xs), 0.0, atol=1e-12)
    # it waits 1.5 s (150 steps) at the start point, then 2 s on the way, then 1.5 s at (4, 3)
    assert still[:140].all() and not still[160:300].all()
    assert np.isclose(xs[360:500], 4.0).all()


def test_wander_is_seeded():
    text = ("{type: circle, center: [3, 3], radius: 0.2, behavior: {type: wander, speed: 1.0, "
            "region: [1, 1, 5, 5]}}")

    def path(seed: int) -> np.ndarray:
        sim = arena.load_text(f"max_time: 5\nworld: {{size: [6, 6], obstacles: [{text}]}}\nrobots: []\n", seed=seed)
        out = []
        for _ in range(300):
            sim.step()
            out.append(centre(sim))
        return np.array(out)
    a, b, c = path(1), path(1), path(2)
    assert np.array_equal(a, b)
    assert not np.allclose(a, c)
    assert ((a >= 1 - 1e-9) & (a <= 5 + 1e-9)).all()


def test_follow_keeps_its_distance_behind_a_robot():
    sim = scenario("{type: circle, center: [1, 3], radius: 0.2, behavior: {type: follow, target: r1, "
                   "distance: 1.0, speed: 1.0}}",
                   f"{{name: r1, pose: [3, 3, 0], model: {{shape: {{type: circle, radius: 0.15}}, drive: {DIFF}}}, "
                   "controller: {class: 'controllers.basic_motion:Constant', params: {v: 0.4}}}",
                   max_time=12)
    sim.run()
    gap = math.dist(centre(sim), sim.robot("r1").pose[:2])
    assert 1.0 <= gap < 1.3


def test_a_robot_with_a_behavior_drives_itself_through_its_drive():
    sim = scenario("", f"{{name: r1, pose: [1, 1, 90], model: {{shape: {{type: circle, radius: 0.15}}, "
                       f"drive: {DIFF}}}, behavior: {{type: waypoints, points: [[5, 1], [5, 4]], speed: 0.5, "
                       "mode: once}}", max_time=25)
    result = sim.run()
    assert math.dist(result.robots["r1"].final_pose[:2], (5, 4)) < 0.1


@given(st.floats(-math.pi, math.pi), st.floats(-1, 1), st.floats(-1, 1))
@settings(max_examples=60, deadline=None)
def test_twist_towards_a_velocity(heading, vx, vy):
    holo = twist_towards((vx, vy), (0.0, 0.0, heading), "holonomic")
    c, s = math.cos(heading), math.sin(heading)
    assert (c * holo.v - s * holo.vy, s * holo.v + c * holo.vy) == pytest.approx((vx, vy), abs=1e-12)
    diff = twist_towards((vx, vy), (0.0, 0.0, heading), "differential")
    assert diff.vy == 0.0 and diff.v >= 0.0
    if math.hypot(vx, vy) > 1e-6:
        assert diff.v <= math.hypot(vx, vy) + 1e-12   # never faster than asked, turning towards it
        target = math.atan2(vy, vx)
        error = (target - heading + math.pi) % (2 * math.pi) - math.pi
        if 1e-9 < abs(error) < math.pi - 1e-9:   # it turns towards the velocity, the short way
            assert diff.omega * error > 0.0


# files --------------------------------------------------------------------------------------------

def test_behavior_keys_are_checked_at_load():
    model = f"{{shape: {{type: circle, radius: 0.15}}, drive: {DIFF}}}"
    with pytest.raises(ConfigError, match=r"unknown behavior type 'waypoint' \(did you mean 'waypoints'\?\)"):
        load_scenario_text("world: {size: [4, 4], obstacles: [{type: circle, center: [2, 2], radius: 0.2, "
                           "behavior: {type: waypoint, points: [[1, 1]]}}]}")
    with pytest.raises(ConfigError, match="cannot also be movable"):
        load_scenario_text("world: {size: [4, 4], obstacles: [{type: circle, center: [2, 2], radius: 0.2, "
                           "movable: true, behavior: {type: wander}}]}")
    with pytest.raises(ConfigError, match=r"obstacles\[0\].behavior.target.*no robot or moving obstacle named 'r9'"):
        load_scenario_text("world: {size: [4, 4], obstacles: [{type: circle, center: [2, 2], radius: 0.2, "
                           "behavior: {type: follow, target: r9}}]}")
    with pytest.raises(ConfigError, match="either a controller or a behavior"):
        load_scenario_text(f"world: {{size: [4, 4]}}\nrobots: [{{pose: [1, 1, 0], model: {model}, "
                           "controller: controllers.basic_motion:Constant, behavior: {type: wander}}]")
    with pytest.raises(ConfigError, match="overlaps the moving obstacle 'mover0'"):
        load_scenario_text(f"world: {{size: [4, 4], obstacles: [{{type: circle, center: [1, 1], radius: 0.3, "
                           f"behavior: {{type: wander}}}}]}}\nrobots: [{{pose: [1.2, 1, 0], model: {model}}}]")


def test_behaviors_are_written_back():
    spec = load_scenario_text("""
world:
  size: [6, 6]
  obstacles:
    - {type: circle, center: [2, 2], radius: 0.2, behavior: {type: patrol, points: [[1, 1], [5, 5]], wait: 2}}
    - {type: rect, center: [4, 4], size: [0.5, 0.5], behavior: {type: orca, goal: [1, 5], speed: 1.2}}
""")
    again = load_scenario_text(__import__("yaml").safe_dump(spec.to_dict()))
    assert again == spec
    assert spec.world.obstacles[0].to_dict()["behavior"] == {"type": "patrol", "points": [[1.0, 1.0], [5.0, 5.0]],
                                                             "wait": 2.0}

"""Line-string obstacles (arena/shapes/line.py), the fov object detector
(arena/sensors/fov.py) and several goals per robot, each against geometry with a known answer."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import arena
from arena.config import load_scenario_text
from arena.errors import ConfigError
from arena.shapes import Line

DIFF = "{type: differential, wheel_radius: 0.05, axle_half_length: 0.1}"


def robot(name, pose, sensors="[]", extra=""):
    return (f"{{name: {name}, pose: {pose}, {extra} model: {{shape: {{type: circle, radius: 0.2}}, "
            f"drive: {DIFF}, sensors: {sensors}}}}}")


# lines ---------------------------------------------------------------------------------------------

@given(st.floats(0.2, 3.0), st.floats(0.02, 0.5), st.floats(0, 180))
@settings(max_examples=40, deadline=None)
def test_a_line_is_its_thickened_segment(length, thickness, heading_deg):
    a = math.radians(heading_deg)
    p0, p1 = (5.0, 5.0), (5.0 + length * math.cos(a), 5.0 + length * math.sin(a))
    line = Line((p0, p1), thickness)
    assert line.area == pytest.approx(length * thickness, rel=1e-9)
    assert line.geometry().distance(__import__("shapely").Point(p0)) == 0.0


def test_a_lidar_sees_a_line_wall_at_its_face():
    sim = arena.load_text(f"""
world:
  size: [8, 4]
  obstacles: [{{type: line, points: [[5, 0.5], [5, 3.5]], thickness: 0.3}},
              {{type: line, points: [[2, 3], [3, 3], [3, 3.8]], thickness: 0.1}}]
robots: [{robot("r1", "[1, 2, 0]", "[{type: lidar, beams: 4, range: [0.05, 9]}]")}]
""")
    scan = sim.robots[0].sensors[0].reading
    assert scan.ranges[2] == pytest.approx(5 - 0.15 - 1, abs=1e-12)     # the 0° beam
    assert scan.ranges[3] == pytest.approx(4 - 2, abs=1e-12)             # 90°: the border (the bend is at x >= 2)


def test_a_robot_stops_at_a_line_and_a_closed_line_is_a_ring():
    sim = arena.load_text(f"""
max_time: 4
world:
  size: [6, 4]
  obstacles: [{{type: line, points: [[3, 0.5], [3, 3.5]], thickness: 0.2}},
              {{type: line, points: [[4.5, 1], [5.5, 1], [5.5, 3], [4.5, 3], [4.5, 1]], thickness: 0.1}}]
robots: [{robot("r1", "[1, 2, 0]", extra="controller: {class: 'controllers.basic_motion:Constant', params: {v: 1.0}},")},
         {robot("inside", "[5, 2, 0]")}]
""")
    result = sim.run()
    assert result.robots["r1"].final_pose[0] == pytest.approx(3 - 0.1 - 0.2, abs=0.01)
    assert sim.world.is_free(5.0, 2.0) and not sim.world.is_free(4.5, 2.0)   # the ring's hole is free
    assert len(Line(((0, 0), (1, 0), (1, 1), (0, 1), (0, 0)), 0.1).ray_segments()) == 8


def test_line_keys_are_checked():
    with pytest.raises(ConfigError, match=r"obstacles\[0\].*must differ from the point before them"):
        load_scenario_text("world: {size: [4, 4], obstacles: [{type: line, points: [[0.5, 0.5], [3, 3], "
                           "[3, 3]], thickness: 0.1}]}")
    crossing = load_scenario_text("world: {size: [4, 4], obstacles: [{type: line, points: [[0.5, 0.5], [3, 3], "
                                  "[3, 0.5], [0.5, 3]], thickness: 0.1}]}").world.obstacles[0].shape
    assert len(crossing.geometry().interiors) == 1 and crossing.geometry().is_valid
    with pytest.raises(ConfigError, match=r"points: expected a list of 2 to [0-9,]+ items"):
        load_scenario_text("world: {size: [4, 4], obstacles: [{type: line, points: [[1, 1]]}]}")
    spec = load_scenario_text("world: {size: [4, 4], obstacles: [{type: line, points: [[1, 1], [2, 1]]}]}")
    assert spec.world.obstacles[0].to_dict()["thickness"] == 0.1


# the fov detector ------------------------------------------------------------------------------------

FOV_WORLD = """
world:
  size: [10, 6]
  obstacles:
    - {type: rect, center: [5, 4.5], size: [0.2, 2]}
    - {type: circle, center: [3, 1], radius: 0.2, movable: true, tag: ball, name: ball}
robots:
  - %s
  - %s
  - %s
  - %s
"""


def fov_sim(sensor: str, seed: int = 0) -> arena.Simulation:
    return arena.load_text(FOV_WORLD % (
        robot("cam", "[1, 3, 0]", f"[{sensor}]"), robot("ahead", "[4, 3, 0]"),
        robot("hidden", "[8, 5, 0]"), robot("behind", "[0.5, 1, 0]")), seed=seed)


def test_fov_sees_what_is_in_range_in_view_and_not_hidden():
    sim = fov_sim("{type: fov, range: 8, fov_deg: 120}")
    d = sim.robots[0].sensors[0].reading
    assert d.names == ("ball", "ahead", "hidden", "behind")
    assert d.kinds == ("object", "robot", "robot", "robot") and d.tags[0] == "ball"
    seen = dict(zip(d.names, d.visible.tolist()))
    assert seen == {"ball": True, "ahead": True, "hidden": False, "behind": False}
    assert d.ranges[1] == pytest.approx(3.0, abs=1e-12) and d.bearings[1] == pytest.approx(0.0, abs=1e-12)
    assert d.ranges[0] == pytest.approx(math.hypot(2, 2), abs=1e-12)
    assert d.bearings[0] == pytest.approx(-math.pi / 4, abs=1e-12)
    assert d.positions[1] == pytest.approx([4.0, 3.0], abs=1e-12)
    assert np.isnan(d.ranges[2]) and np.isnan(d.positions[3]).all()
    narrow = fov_sim("{type: fov, range: 8, fov_deg: 60}").robots[0].sensors[0].reading
    assert narrow.visible.tolist() == [False, True, False, False]          # the ball is at -45°
    short = fov_sim("{type: fov, range: 2.5, fov_deg: 120}").robots[0].sensors[0].reading
    assert short.visible.tolist() == [False, False, False, False]


def test_fov_noise_is_seeded_and_unbiased():
    def readings(seed):
        sim = fov_sim("{type: fov, range: 8, fov_deg: 120, rate: 100, noise: {range: 0.05, bearing_deg: 2, miss: 0.2}}",
                      seed=seed)
        out = []
        for _ in range(400):
            sim.step()
            out.append(sim.robots[0].sensors[0].reading)
        return out
    a, b, c = readings(1), readings(1), readings(2)
    ra = np.array([r.ranges[1] for r in a])
    assert np.array_equal(ra, np.array([r.ranges[1] for r in b]), equal_nan=True)
    assert not np.array_equal(ra, np.array([r.ranges[1] for r in c]), equal_nan=True)
    seen = ~np.isnan(ra)
    assert 0.7 < seen.mean() < 0.9                                       # missed about 20 %
    assert ra[seen].mean() == pytest.approx(3.0, abs=0.02)
    assert ra[seen].std() == pytest.approx(0.05, rel=0.2)
    bearings = np.array([r.bearings[1] for r in a])[seen]
    assert bearings.std() == pytest.approx(math.radians(2), rel=0.2)


def test_fov_in_the_gym_observation():
    gym_spaces = pytest.importorskip("arena.spaces")
    sim = fov_sim("{type: fov, range: 8, fov_deg: 120}")
    obs = gym_spaces.RobotObservation(sim, "cam")
    value = obs(sim)["fov"]
    assert obs.space["fov"].shape == (4, 3) and obs.space.contains(obs(sim))
    assert value[:, 0].tolist() == [1.0, 1.0, 0.0, 0.0]
    assert value[2].tolist() == [0.0, 8.0, 0.0]


# several goals ----------------------------------------------------------------------------------------

class FollowGoals(arena.Controller):
    """Heads for whatever ``obs.goal`` is now (pose sensor)."""

    def step(self, obs):
        x, y, th = obs["pose"]
        if obs.goal is None:
            return arena.Twist(0.0, 0.0)
        err = math.atan2(obs.goal[1] - y, obs.goal[0] - x) - th
        err = (err + math.pi) % (2 * math.pi) - math.pi
        return arena.Twist(0.5 * max(0.0, math.cos(err)), 3.0 * err)


def test_goals_are_reached_in_order_and_each_is_reported():
    sim = arena.load_text(f"""
max_time: 40
world: {{size: [6, 5]}}
robots: [{robot("r1", "[1, 1, 0]", "[{type: pose}]", "goals: [[4, 1], [4, 4], [1, 4]],")}]
""")
    sim.attach_controller(sim.robots[0], FollowGoals())
    result = sim.run()
    r = result.robots["r1"]
    assert r.status == "reached_goal"
    times = [g["t"] for g in r.to_dict()["goals"]]
    assert [g["goal"] for g in r.to_dict()["goals"]] == [[4.0, 1.0], [4.0, 4.0], [1.0, 4.0]]
    assert times == sorted(times) and times[-1] == r.time_to_goal
    reached = [e for e in result.events if e["type"] == "goal_reached"]
    assert [(e["index"], e["goal"]) for e in reached] == [(0, [4.0, 1.0]), (1, [4.0, 4.0])]
    assert [e["t"] for e in reached] == pytest.approx(times[:2], abs=1e-9)


def test_goal_and_goals_together_is_an_error():
    with pytest.raises(ConfigError, match="either goal .* or goals"):
        load_scenario_text(f"world: {{size: [4, 4]}}\nrobots: [{robot('r1', '[1, 1, 0]', extra='goal: [2, 2], goals: [[3, 3]],')}]")

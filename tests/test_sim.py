"""The simulation loop: free-space motion against the kinematics, walls, pushing, goals,
zones, collisions and controller failures (DESIGN §2, §5; McGough §3.12)."""

from __future__ import annotations

import math
import textwrap

import numpy as np
import pytest
import yaml

import arena
from arena import Done, Twist, Wheels
from arena.kinematics import diff_arc


def load(doc: dict, **kwargs) -> arena.Simulation:
    return arena.load_text(yaml.safe_dump(doc), **kwargs)


def one_robot(model: dict, world: dict, pose=(1.0, 1.0, 0.0), **top) -> dict:
    return {"max_time": 10.0, "dt": 0.01, **top, "world": world,
            "robots": [{"name": "r1", "pose": list(pose), "model": model}]}


def drive_with(sim: arena.Simulation, fn, robot: str = "r1", rate=None) -> None:
    """Attach a plain-function controller (called every step unless ``rate``)."""
    sim.attach_controller(sim.robot(robot), arena.load_controller(fn), rate=rate)


# free space against the kinematics ------------------------------------------------------------

@pytest.mark.parametrize("wheels", [
    lambda t: (12.0, 8.0),                                             # a circle of radius 0.5 m
    lambda t: (10.0 + 6.0 * math.sin(0.7 * t), 10.0 - 4.0 * math.cos(0.3 * t)),
], ids=["constant", "varying"])
def test_free_space_motion_follows_the_kinematics(diff_model, wheels):
    """10 s in free space against the §3.12 arc solution, step by step with the same wheel
    speeds: pose error under 1 % of the distance travelled."""
    model = diff_model()
    sim = load(one_robot(model, {"size": [30, 30]}, pose=(15.0, 15.0, 30.0)))
    drive_with(sim, lambda obs: Wheels(*wheels(obs.t)))
    sim.run()
    r, L, dt = 0.05, 0.1, sim.dt
    pose = (15.0, 15.0, math.radians(30.0))
    turned = 0.0
    for k in range(sim.steps):                      # zero-order hold: exact arcs per step
        new = diff_arc(pose, r, L, *wheels(k * dt), dt)
        turned += abs(new[2] - pose[2])
        pose = new
    robot = sim.robot("r1")
    assert sim.t == pytest.approx(10.0)
    distance = robot.path_length
    assert distance > 4.0
    x, y, th = robot.pose
    assert math.hypot(x - pose[0], y - pose[1]) < 0.01 * distance
    # the heading lags by the short angular-acceleration ramp at the start (max_angular_accel)
    assert abs(arena.geometry.wrap_angle(th - pose[2])) < max(0.01, 0.01 * turned)


def test_twist_command_moves_at_the_commanded_speed(diff_model):
    sim = load(one_robot(diff_model(), {"size": [10, 4]}, pose=(1.0, 2.0, 0.0), max_time=4.0))
    drive_with(sim, lambda obs: Twist(0.5))
    result = sim.run()
    assert result.robots["r1"].final_pose[0] == pytest.approx(1.0 + 0.5 * 4.0, abs=0.01)
    assert result.robots["r1"].path_length == pytest.approx(2.0, abs=0.01)
    assert result.robots["r1"].status == "timeout"


def test_wheel_speed_limit_keeps_the_curvature(diff_model):
    """Commands beyond max_wheel_speed are scaled by one factor, so the path's radius stays."""
    sim = load(one_robot(diff_model(max_wheel_speed=10.0), {"size": [10, 10]}, pose=(5, 5, 0), max_time=3.0))
    drive_with(sim, lambda obs: Wheels(30.0, 10.0))          # radius L(ω1+ω2)/(ω1−ω2) = 0.2 m
    radii = []
    sim.on_step(lambda s: radii.append(s.robot("r1").body.velocity.length / s.robot("r1").body.angular_velocity))
    sim.run()
    assert radii[50:] == pytest.approx([0.2] * len(radii[50:]), rel=1e-6)
    assert sim.robot("r1").drive.wheel_speeds.tolist() == pytest.approx([10.0, 10.0 / 3])


# walls, pushing, collisions ------------------------------------------------------------------------

THIN_WALL_X = 6.0


def _wall_world(kind: str, write_png, tmp_path) -> tuple[dict, float]:
    """A world with a wall one pixel (5 cm) thick across its whole height at x = 6 m."""
    if kind == "polygon":
        return {"size": [8, 2], "obstacles": [{"type": "rect", "center": [THIN_WALL_X + 0.025, 1.0],
                                               "size": [0.05, 2.0]}]}, THIN_WALL_X
    pixels = np.full((40, 160), 254, dtype=np.uint8)
    pixels[:, int(THIN_WALL_X / 0.05)] = 0
    write_png("wall.png", pixels)
    return {"size": [8, 2], "map": {"image": str(tmp_path / "wall.png"), "resolution": 0.05}}, THIN_WALL_X


@pytest.mark.parametrize("kind", ["polygon", "bitmap"])
@pytest.mark.parametrize("top_speed", [1.0, 5.0, 30.0])
def test_robot_at_top_speed_never_passes_a_one_pixel_wall(diff_model, write_png, tmp_path, kind, top_speed):
    """DESIGN §7 (no tunnelling): full speed into a 5 cm wall; the robot stops at it."""
    world, wall_x = _wall_world(kind, write_png, tmp_path)
    model = diff_model(max_wheel_speed=top_speed / 0.05)
    model["max_accel"] = 2000.0          # reach top speed before the wall
    sim = load(one_robot(model, world, pose=(1.0, 1.0, 0.0), max_time=1.0 + 6.0 / top_speed))
    drive_with(sim, lambda obs: Wheels(1e6, 1e6))            # clipped to the top speed
    # physics sub-steps keep each space.step under half the robot's radius (0.075 m): what its
    # top speed, its turning tip and its drive force (max_accel x h^2) cover in one
    robot = sim.robot("r1")
    tip = top_speed + robot.drive.max_turn_rate() * robot.radius
    need = max(tip * sim.dt / 0.075, sim.dt * math.sqrt(2000.0 / 0.075),
               sim.dt * math.sqrt(robot.model.max_angular_accel * robot.radius / 0.075))
    assert sim.substeps == max(1, math.ceil(need - 1e-9)) >= math.ceil(top_speed * sim.dt / 0.075 - 1e-9)
    front = []
    speed = []
    sim.on_step(lambda s: (front.append(s.robot("r1").body.position.x + 0.15),
                           speed.append(s.robot("r1").body.velocity.x)))
    result = sim.run()
    assert max(speed) == pytest.approx(top_speed, rel=0.02)
    assert max(front) - 0.15 < wall_x                           # the centre never reaches the wall
    assert max(front) < wall_x + 0.5 * 0.15                     # penetration below half the radius
    assert result.robots["r1"].final_pose[0] + 0.15 == pytest.approx(wall_x, abs=0.01)
    assert result.robots["r1"].collisions == 1
    hits = [e for e in result.events if e["type"] == "collision"]
    assert hits and hits[0]["with_kind"] == ("obstacle" if kind == "polygon" else "map")


def test_robot_pushes_a_movable_box(diff_model):
    world = {"size": [8, 2], "obstacles": [{"type": "rect", "center": [2.0, 1.0], "size": [0.4, 0.4],
                                            "movable": True, "mass": 0.5, "name": "box"}]}
    sim = load(one_robot(diff_model(), world, pose=(1.0, 1.0, 0.0), max_time=6.0))
    drive_with(sim, lambda obs: Twist(0.5))
    box = sim.world.movables[0]
    result = sim.run()
    bx = box.body.position.x
    rx = result.robots["r1"].final_pose[0]
    assert bx > 2.0 + 1.5                           # pushed a long way
    assert bx - rx == pytest.approx(0.2 + 0.15, abs=0.03)   # robot still behind the box
    assert abs(box.body.position.y - 1.0) < 0.1
    assert [e["with_name"] for e in result.events if e["type"] == "collision"] == ["box"]


def test_a_static_obstacle_is_not_pushed(diff_model):
    world = {"size": [8, 2], "obstacles": [{"type": "rect", "center": [2.0, 1.0], "size": [0.4, 0.4]}]}
    sim = load(one_robot(diff_model(), world, pose=(1.0, 1.0, 0.0), max_time=4.0))
    drive_with(sim, lambda obs: Twist(0.5))
    result = sim.run()
    assert result.robots["r1"].final_pose[0] == pytest.approx(2.0 - 0.2 - 0.15, abs=0.01)


def test_bitmap_and_polygon_worlds_give_the_same_collisions(diff_model, write_png, tmp_path):
    """The same block as a rect obstacle and as black pixels: same contacts, same path."""
    res = 0.05
    pixels = np.full((60, 100), 254, dtype=np.uint8)    # 5 m x 3 m
    pixels[60 - 40:60 - 20, 60:70] = 0                   # x 3.0-3.5, y 1.0-2.0
    write_png("block.png", pixels)
    worlds = {
        "polygon": {"size": [5, 3], "obstacles": [{"type": "rect", "center": [3.25, 1.5], "size": [0.5, 1.0]}]},
        "bitmap": {"size": [5, 3], "map": {"image": str(tmp_path / "block.png"), "resolution": res}},
    }
    outcomes = {}
    for name, world in worlds.items():
        sim = load(one_robot(diff_model(), world, pose=(1.0, 1.2, 10.0), max_time=8.0))
        drive_with(sim, lambda obs: Twist(0.6, 0.05 if obs.t < 4 else -0.4))
        outcomes[name] = sim.run().robots["r1"]
    a, b = outcomes["polygon"], outcomes["bitmap"]
    assert a.collisions == b.collisions >= 1
    assert a.final_pose == pytest.approx(b.final_pose, abs=1e-3)
    assert np.abs(a.trajectory - b.trajectory).max() < 1e-3


def test_collisions_count_each_new_contact(diff_model):
    world = {"size": [4, 2], "obstacles": [{"type": "rect", "center": [3.0, 1.0], "size": [0.2, 2.0], "name": "w"}]}
    sim = load(one_robot(diff_model(), world, pose=(1.0, 1.0, 0.0), max_time=9.0))

    def bounce(obs):     # in (pushing on for a while), out, in again
        return Twist(0.5 if obs.t < 4 or obs.t >= 6 else -0.5)
    drive_with(sim, bounce)
    result = sim.run()
    assert result.robots["r1"].collisions == 2
    hits = [e for e in result.events if e["type"] == "collision"]
    assert [h["with_name"] for h in hits] == ["w", "w"]
    assert 2.5 < hits[0]["t"] < 4 and 6 < hits[1]["t"] < 9


def test_robots_collide_with_each_other(diff_model):
    doc = {"max_time": 4.0, "world": {"size": [6, 2]}, "robots": [
        {"name": "a", "pose": [1, 1, 0], "model": diff_model()},
        {"name": "b", "pose": [5, 1, 180], "model": diff_model()}]}
    sim = load(doc)
    for name in ("a", "b"):
        drive_with(sim, lambda obs: Twist(0.5), robot=name)
    result = sim.run()
    assert result.robots["a"].collisions == result.robots["b"].collisions == 1
    kinds = {(e["robot"], e["with_kind"], e["with_name"]) for e in result.events if e["type"] == "collision"}
    assert kinds == {("a", "robot", "b"), ("b", "robot", "a")}
    assert result.robots["b"].final_pose[0] - result.robots["a"].final_pose[0] == pytest.approx(0.3, abs=0.02)


# goals, zones, events ---------------------------------------------------------------------------------

@pytest.mark.parametrize("tolerance", [0.05, 0.3])
def test_goal_detection_with_goal_tolerance(diff_model, tolerance):
    doc = one_robot(diff_model(), {"size": [6, 2]}, pose=(1.0, 1.0, 0.0), goal_tolerance=tolerance)
    doc["robots"][0]["goal"] = [4.0, 1.0]
    sim = load(doc)
    drive_with(sim, lambda obs: Twist(0.5))
    result = sim.run()
    r = result.robots["r1"]
    assert r.status == "reached_goal"
    d = math.hypot(r.final_pose[0] - 4.0, r.final_pose[1] - 1.0)
    assert tolerance - 0.5 * sim.dt - 1e-3 <= d <= tolerance
    assert r.time_to_goal == pytest.approx((3.0 - tolerance) / 0.5, abs=0.05)
    assert result.sim_time == pytest.approx(r.time_to_goal)     # the run ends when all are done
    assert {"type": "finished", "robot": "r1", "status": "reached_goal"}.items() <= result.events[-1].items()


def test_passing_beside_the_goal_does_not_reach_it(diff_model):
    doc = one_robot(diff_model(), {"size": [6, 2]}, pose=(1.0, 1.0, 0.0), max_time=8.0, goal_tolerance=0.15)
    doc["robots"][0]["goal"] = [3.0, 1.2]
    sim = load(doc)
    drive_with(sim, lambda obs: Twist(0.5))
    assert sim.run().robots["r1"].status == "timeout"


def test_zones_report_enter_and_exit(diff_model):
    world = {"size": [8, 2], "zones": [{"name": "pit", "type": "circle", "center": [3.0, 1.0], "radius": 0.5},
                                       {"name": "strip", "type": "rect", "center": [5.0, 1.0], "size": [1.0, 2.0]}]}
    sim = load(one_robot(diff_model(), world, pose=(1.0, 1.0, 0.0), max_time=12.0))
    drive_with(sim, lambda obs: Twist(0.5))
    result = sim.run()
    zone_events = [(e["type"], e["zone"], e["t"]) for e in result.events if e["type"].startswith("zone_")]
    assert [(k, z) for k, z, _ in zone_events] == [("zone_enter", "pit"), ("zone_exit", "pit"),
                                                  ("zone_enter", "strip"), ("zone_exit", "strip")]
    expected = [3.0, 5.0, 7.0, 9.0]           # centre at x = 2.5, 3.5, 4.5, 5.5 at 0.5 m/s from x = 1
    lag = 0.0125 + sim.dt                     # the acceleration ramp (v / 2a) and the step
    for (_, _, t), t_exp in zip(zone_events, expected):
        assert t_exp <= t <= t_exp + lag


def test_start_inside_a_zone_is_no_event_and_start_at_goal_is_reached(diff_model):
    world = {"size": [4, 2], "zones": [{"name": "home", "type": "circle", "center": [1.0, 1.0], "radius": 0.5}]}
    doc = one_robot(diff_model(), world, pose=(1.0, 1.0, 0.0))
    doc["robots"][0]["goal"] = [1.05, 1.0]
    result = load(doc).run()
    assert result.robots["r1"].status == "reached_goal" and result.robots["r1"].time_to_goal == 0.0
    assert not [e for e in result.events if e["type"].startswith("zone_")]


# controllers ----------------------------------------------------------------------------------------

def test_a_raising_controller_ends_its_robot_only(diff_model):
    doc = {"max_time": 3.0, "world": {"size": [6, 4]}, "robots": [
        {"name": "bad", "pose": [1, 1, 0], "model": diff_model()},
        {"name": "good", "pose": [1, 3, 0], "model": diff_model()}]}
    sim = load(doc)

    def flaky(obs):
        if obs.t >= 0.5:
            return 1 / 0
        return Twist(0.4)
    drive_with(sim, flaky, robot="bad")
    drive_with(sim, lambda obs: Twist(0.4), robot="good")
    result = sim.run()
    bad, good = result.robots["bad"], result.robots["good"]
    assert bad.status == "error"
    assert "Traceback" in bad.error and "ZeroDivisionError" in bad.error and "flaky" in bad.error
    assert bad.final_pose[0] == pytest.approx(1.0 + 0.4 * 0.5, abs=0.02)    # halted at the error
    assert good.status == "timeout" and good.path_length == pytest.approx(0.4 * 3.0, abs=0.02)
    err = [e for e in result.events if e["type"] == "controller_error"]
    assert err == [{"t": 0.5, "type": "controller_error", "robot": "bad",
                    "message": "ZeroDivisionError: division by zero", "call": "step"}]
    assert bad.reason == "controller step() raised ZeroDivisionError: division by zero"


def test_a_bad_command_is_a_controller_error(diff_model):
    sim = load(one_robot(diff_model(), {"size": [4, 2]}, max_time=1.0))
    drive_with(sim, lambda obs: "forward please")
    r = sim.run().robots["r1"]
    assert r.status == "error" and "differential drive expects arena.Twist or Wheels" in r.error


def test_plain_function_and_file_controllers_resolve_relative_to_the_scenario(diff_model, write_yaml, tmp_path,
                                                                              monkeypatch):
    """DESIGN §5: "path/file.py:Class" and plain functions, relative to the scenario file."""
    write_yaml("exp/ctl/fn.py", "import arena\n\ndef step(obs):\n    return arena.Twist(0.3)\n")
    write_yaml("exp/ctl/bot.py", textwrap.dedent("""
        import arena

        class Spin(arena.Controller):
            rate = 10
            def __init__(self, omega=1.0):
                self.omega = omega
                self.calls = 0
            def reset(self, robot):
                self.dt = robot.dt
            def step(self, obs):
                self.calls += 1
                return arena.Twist(0.0, self.omega)
    """))
    doc = {"max_time": 2.0, "world": {"size": [4, 4]}, "robots": [
        {"name": "f", "pose": [1, 1, 0], "model": diff_model(), "controller": "ctl/fn.py:step"},
        {"name": "c", "pose": [3, 3, 0], "model": diff_model(),
         "controller": {"class": "ctl/bot.py:Spin", "params": {"omega": 0.5}}}]}
    path = write_yaml("exp/s.yaml", doc)
    monkeypatch.chdir(tmp_path)
    sim = arena.load(path)
    result = sim.run()
    assert result.robots["f"].final_pose[0] == pytest.approx(1.0 + 0.3 * 2.0, abs=0.01)
    assert result.robots["c"].final_pose[2] == pytest.approx(0.5 * 2.0, abs=0.01)
    assert sim.robot("c").controller.calls == 20           # rate 10 Hz for 2 s


def test_controller_rate_none_result_and_done(diff_model):
    sim = load(one_robot(diff_model(), {"size": [6, 2]}, max_time=5.0))
    calls = []

    def ctl(obs):
        calls.append(obs.t)
        if obs.t >= 2.0 - 1e-9:
            return Done("unreachable", "gave up on purpose")
        return Twist(0.5) if len(calls) == 1 else None      # None keeps the last command
    drive_with(sim, ctl, rate=5)
    result = sim.run()
    r = result.robots["r1"]
    assert calls == pytest.approx([0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0])
    assert r.status == "unreachable" and r.reason == "gave up on purpose"
    assert r.final_pose[0] == pytest.approx(1.0 + 0.5 * 2.0, abs=0.02)
    assert result.sim_time == pytest.approx(2.0 + sim.dt)   # the finishing step still runs


def test_done_reached_goal_away_from_the_goal_is_not_believed(diff_model):
    doc = one_robot(diff_model(), {"size": [6, 2]}, max_time=5.0)
    doc["robots"][0]["goal"] = [5.0, 1.0]
    sim = load(doc)
    drive_with(sim, lambda obs: Done("reached_goal"))
    r = sim.run().robots["r1"]
    assert r.status == "done" and "away from the goal" in r.reason and r.time_to_goal is None


def test_observation_holds_time_goal_and_first_readings(diff_model):
    doc = one_robot(diff_model(), {"size": [6, 2]}, pose=(1.0, 1.0, 90.0), max_time=0.05)
    doc["robots"][0]["goal"] = [5.0, 1.0]
    sim = load(doc)
    seen = []
    drive_with(sim, lambda obs: seen.append((obs.t, obs.goal, obs["pose"], obs.drive["wheel_speeds"])))
    sim.run()
    t0, goal, pose, wheels = seen[0]
    assert t0 == 0.0 and goal == (5.0, 1.0) and wheels == [0.0, 0.0]
    assert pose == pytest.approx((1.0, 1.0, math.pi / 2))   # sampled before the first step
    assert len(seen) == 5


def test_a_robot_without_controller_stands_still(diff_model):
    result = load(one_robot(diff_model(), {"size": [4, 2]}, max_time=1.0)).run()
    assert result.robots["r1"].final_pose == pytest.approx((1.0, 1.0, 0.0))
    assert result.robots["r1"].status == "timeout" and result.steps == 100


def test_trajectory_is_sampled_at_the_record_rate(diff_model):
    sim = load(one_robot(diff_model(), {"size": [6, 2]}, max_time=2.0, record={"rate": 10}))
    drive_with(sim, lambda obs: Twist(0.5))
    traj = sim.run().robots["r1"].trajectory
    assert traj.shape == (21, 4)
    assert traj[:, 0] == pytest.approx(np.arange(21) * 0.1)
    assert traj[-1, 1] == pytest.approx(2.0, abs=0.01)


def test_hooks_report_contacts_and_finished_robots_as_events_do():
    """on_contact sees every contact that the `collision` events report, in order; on_robot_finished
    sees each robot once, when its status is set; on_step runs after every step."""
    sim = arena.load_text("""
max_time: 6
world: {size: [4, 2], obstacles: [{type: rect, center: [3, 1], size: [0.2, 2], name: wall}]}
robots:
  - {name: r1, pose: [1, 1, 0], goal: [3.6, 1], controller: {class: "controllers.basic_motion:Constant", params: {v: 0.5}},
     model: {shape: {type: circle, radius: 0.1}, drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}
  - {name: r2, pose: [1, 0.4, 0],
     model: {shape: {type: circle, radius: 0.1}, drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}
""")
    contacts, finished, steps = [], [], []
    sim.on_contact(lambda s, robot, kind, name: contacts.append((round(s.t, 9), robot.name, kind, name)))
    sim.on_robot_finished(lambda s, robot: finished.append((robot.name, robot.status)))
    sim.on_step(lambda s: steps.append(s.steps))
    result = sim.run()
    events = [e for e in result.events if e["type"] == "collision"]
    assert contacts and [c[1:] for c in contacts] == [(e["robot"], e["with_kind"], e["with_name"]) for e in events]
    assert all(c[2:] == ("obstacle", "wall") for c in contacts)
    assert finished == [("r1", "timeout"), ("r2", "timeout")]
    assert steps == list(range(1, result.steps + 1))

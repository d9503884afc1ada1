"""Path following for the book's exercises (McGough §3.12.2, §5.4.3, §10.1, §4.7, §22.4).

Waypoints by heading P/PID control with ramps (exercise 10.2 #1, #4), a parametric path by
inverse kinematics (exercise 10.2 #7, 3.15 #15), the figure-8 against its closed form,
scripts with exact durations, sequences of GotoPID at their own rate, the spline to its
end, for every drive where the behaviour applies. The world's rectangle starts at (0, 0),
so the book's coordinates are shifted into it where they would leave it.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, assume, given, settings, strategies as st

import arena
from arena.cli import main
from arena.drives import MecanumWheels
from arena.controllers.basic_motion import Figure8, figure8_derivatives
from arena.controllers.drive_demos import Script, scale_rates
from arena.controllers.path_ik import ParametricPath, PathIK, curvature
from arena.controllers.sequence import Sequence
from arena.controllers.waypoints import HeadingPID

REPO = Path(__file__).resolve().parent.parent
ROBOTS = REPO / "robots"
MODELS = {"differential": "nav_bump.yaml", "mecanum": "nav_mecanum.yaml", "ackermann": "nav_ackermann.yaml",
          "ddd": "ddd.yaml", "fws": "fws.yaml"}
ALL_DRIVES = list(MODELS)


def model(kind: str, **drive: Any) -> dict:
    m = yaml.safe_load((ROBOTS / MODELS[kind]).read_text())
    m["drive"].update(drive)
    return m


def run(robot_model: Any, pose, controller: str, params: dict | None = None, *, size=(8, 6), goal=None,
        max_time: float = 60.0, **top: Any):
    robot: dict[str, Any] = {"name": "r", "model": robot_model, "pose": list(pose),
                             "controller": {"class": f"controllers.{controller}", "params": params or {}}}
    if goal is not None:
        robot["goal"] = list(goal)
    doc = {"name": "t", "seed": 1, "max_time": max_time, "world": {"size": list(size)}, "robots": [robot], **top}
    sim = arena.load_text(yaml.safe_dump(doc))
    result = sim.run()
    return sim, result, result.robots["r"]


def events(result, kind: str) -> list[dict]:
    return [e for e in result.events if e["type"] == kind]


# =============================================================================================
# waypoints: exercise 10.2 #1/#4, §10.1.4 P control, §10.1.8 ramps
# =============================================================================================
BOOK_POINTS = [(0, 0), (1, 1), (2, 0), (3, -1)]
SHIFT = (1.0, 2.0)        # the world starts at (0, 0): move the book's points inside it


@pytest.mark.parametrize("kind", ALL_DRIVES)
def test_waypoints_through_the_books_points_end_within_tolerance(kind):
    """Exercise 10.2 #4 (§10.1.4): (0,0), (1,1), (2,0), (3,-1) with a P controller, ramp up
    at the first point and down to a stop at the last; Done within the tolerance."""
    pts = [[x + SHIFT[0], y + SHIFT[1]] for x, y in BOOK_POINTS]
    _, result, r = run(model(kind), [*pts[0], 0], "waypoints:Waypoints",
                       {"points": pts, "tolerance": 0.05, "kp": 2.0})
    assert r.status == "done", (r.status, r.reason)
    assert math.dist(r.final_pose[:2], pts[-1]) <= 0.05 + 0.005       # halting drift after Done
    passed = [(e["x"], e["y"]) for e in events(result, "waypoint")]
    assert passed == [tuple(p) for p in pts[1:-1]]                    # the start point is skipped
    # each intermediate point was approached within its switching distance (0.15 m)
    traj = r.trajectory
    for p in pts[1:-1]:
        assert np.hypot(traj[:, 1] - p[0], traj[:, 2] - p[1]).min() < 0.15 + 0.02
    chord = sum(math.dist(a, b) for a, b in zip(pts, pts[1:]))
    assert r.path_length < chord * 1.25


def test_waypoints_ramp_up_cruise_and_ramp_down():
    """§10.1.8: the speed rises from rest at `accel`, cruises at the uniform `speed` and
    falls as sqrt(2 · decel · s) towards the last point only (not at inner points)."""
    pts = [[1, 2], [4, 2], [7, 2.5]]
    sim, result, r = run(model("differential"), [1, 2, 0], "waypoints:Waypoints",
                         {"points": pts, "speed": 0.4, "accel": 0.4, "tolerance": 0.05}, size=(8, 4),
                         record={"rate": 100})
    t, x, y = r.trajectory[:, 0], r.trajectory[:, 1], r.trajectory[:, 2]
    speed = np.hypot(np.diff(x), np.diff(y)) / np.diff(t)
    tm = t[1:]
    early = speed[tm < 0.5]
    assert early.max() <= 0.4 * 0.5 + 0.05                            # ramp: <= accel * t
    assert np.all(np.diff(speed[tm < 0.8]) >= -1e-3)                  # rising
    switch = events(result, "waypoint")[0]["t"]                       # passed the inner point
    left = np.array([math.dist((a, b), pts[1]) + math.dist(pts[1], pts[2]) if ti < switch
                     else math.dist((a, b), pts[2]) for ti, a, b in zip(tm, x[1:], y[1:])])
    cruise = speed[(tm > 2.0) & (left > 0.5)]
    assert cruise.min() > 0.38 and cruise.max() < 0.41                 # uniform through the inner point
    near = (left < 0.15) & (left > 0.06)
    assert np.all(speed[near] <= np.sqrt(2 * 0.4 * left[near]) + 0.03)  # ramp down


@pytest.mark.parametrize("kind", ["differential", "mecanum"])
def test_waypoints_pid_reaches_the_last_point(kind):
    """§10.1.6: the same points with a PID on the heading error (eq. 10.3)."""
    pts = [[x + SHIFT[0], y + SHIFT[1]] for x, y in BOOK_POINTS]
    _, _, r = run(model(kind), [*pts[0], 90], "waypoints:Waypoints",
                  {"points": pts, "kp": 1.5, "ki": 0.2, "kd": 0.1})
    assert r.status == "done" and math.dist(r.final_pose[:2], pts[-1]) <= 0.055


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=12), st.floats(0.05, 0.5), st.floats(0.0, 1.0),
       st.floats(0.0, 0.5))
def test_heading_pid_is_the_books_recursion(errors, dt, ki, kd):
    """§10.1.5 eq. 10.3: U_n = U_{n-1} + K_P (e_n - e_{n-1}) + K_I (e_n + e_{n-1})
    + K_D (e_n - 2e_{n-1} + e_{n-2}), K_I = k_I Δt / 2, K_D = k_D / Δt."""
    kp = 1.3
    pid = HeadingPID(kp, ki, kd)
    out = [pid(e, dt) for e in errors]
    KP, KI, KD = kp, ki * dt / 2, kd / dt
    u1 = kp * errors[1] + ki * dt * (errors[0] + errors[1]) / 2 + kd * (errors[1] - errors[0]) / dt
    assert out[1] == pytest.approx(u1, abs=1e-9)
    u = u1
    for n in range(2, len(errors)):
        e0, e1, e2 = errors[n], errors[n - 1], errors[n - 2]
        u = u + KP * (e0 - e1) + KI * (e0 + e1) + KD * (e0 - 2 * e1 + e2)
        assert out[n] == pytest.approx(u, abs=1e-9)


POINT = st.tuples(st.floats(0.8, 6.2), st.floats(0.8, 4.2))


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(POINT, min_size=2, max_size=5), st.sampled_from(["differential", "mecanum", "ddd"]),
       st.floats(0.03, 0.08), st.floats(0.08, 0.2), st.floats(0.15, 0.5), st.floats(-180, 180))
def test_waypoints_reach_the_last_of_random_points_on_random_robots(points, kind, wheel_r, half, speed, heading):
    """Any list of points (apart by more than the switching distance), any robot model:
    Done within the tolerance of the last point."""
    route = [points[0]]
    for p in points[1:]:
        if math.dist(p, route[-1]) > 0.4:
            route.append(p)
    if len(route) < 2:
        return
    m = model(kind)
    if kind == "differential":
        m["drive"].update(wheel_radius=wheel_r, axle_half_length=half, max_wheel_speed=1.0 / wheel_r)
    elif kind == "mecanum":
        m["drive"].update(wheel_radius=wheel_r, half_track=half, half_wheelbase=half * 0.8,
                          max_wheel_speed=1.0 / wheel_r)
    else:
        m["drive"].update(wheel_radius=wheel_r, pod_half_axle=half * 0.8, max_wheel_speed=1.0 / wheel_r)
    if m["shape"]["type"] == "circle":
        m["shape"]["radius"] = max(half + 0.03, 0.1)
    length = sum(math.dist(a, b) for a, b in zip(route, route[1:]))
    _, _, r = run(m, [*route[0], heading], "waypoints:Waypoints", {"points": [list(p) for p in route],
                  "speed": speed}, size=(7, 5), max_time=30 + 4 * length / speed)
    assert r.status == "done", (r.status, r.reason)
    assert math.dist(r.final_pose[:2], route[-1]) <= 0.05 + 0.01


def test_waypoints_appends_the_goal_and_checks_its_params():
    _, _, r = run(model("differential"), [1, 1, 0], "waypoints:Waypoints", {"points": [[3, 1]]}, goal=[3, 3])
    assert r.status == "reached_goal"
    with pytest.raises(arena.ConfigError, match=r"robots\[0\]\.controller.*no points and no goal"):
        run(model("differential"), [1, 1, 0], "waypoints:Waypoints")
    # the signature says a list of points: the schema refuses [1, 2] with the key path of the item
    with pytest.raises(arena.ConfigError, match=r"controller\.params\.points\[0\]: expected a list of 1 to 16 items"):
        run(model("differential"), [1, 1, 0], "waypoints:Waypoints", {"points": [1, 2]})
    with pytest.raises(arena.ConfigError, match="tolerance must be > 0"):
        run(model("differential"), [1, 1, 0], "waypoints:Waypoints", {"points": [[2, 2]], "tolerance": 0})


# =============================================================================================
# GotoPID and Sequence
# =============================================================================================
@pytest.mark.parametrize("kind", ["differential", "mecanum", "ackermann", "ddd"])
def test_gotopid_finishes_with_done_at_its_goal(kind):
    """§10.1: a GotoPID whose goal is a param (the robot has none) returns Done there."""
    _, result, r = run(model(kind), [1, 1, 0], "goto_pid:GotoPID", {"goal": [5, 4], "tolerance": 0.05})
    assert r.status == "done" and "last point" in r.reason
    assert math.dist(r.final_pose[:2], (5, 4)) <= 0.055


@pytest.mark.parametrize("kind", ["differential", "mecanum", "ackermann"])
def test_a_sequence_of_gotopid_reaches_every_point(kind):
    """§10.1.4 "place the goal points into an array": one GotoPID per point in a Sequence."""
    pts = [(4, 1), (5, 3), (3, 4.2), (1, 4)]
    steps = [{"class": "controllers.goto_pid:GotoPID", "params": {"goal": list(p)}} for p in pts[:-1]]
    steps.append({"class": "controllers.goto_pid:GotoPID"})
    _, result, r = run(model(kind), [1, 1, 0], "sequence:Sequence", {"steps": steps}, goal=pts[-1], size=(6, 5))
    assert r.status == "reached_goal", (r.status, r.reason)
    assert [e["index"] for e in events(result, "sequence_step")] == [0, 1, 2, 3]
    traj = r.trajectory
    for p in pts[:-1]:
        assert np.hypot(traj[:, 1] - p[0], traj[:, 2] - p[1]).min() <= 0.05 + 0.01


class Probe(arena.Controller):
    """Records when it is called and the period it was told; Done after ``n`` calls."""

    def __init__(self, rate=None, n=10):
        self.rate, self.n = rate, n

    def reset(self, robot):
        self.period, self.times = robot.period, []

    def step(self, obs):
        self.times.append(round(obs.t, 9))
        return arena.Done("done") if len(self.times) >= self.n else arena.Twist(0.0)


def test_sequence_runs_each_step_at_its_own_rate():
    """Each child is called every round(1 / (rate dt)) physics steps and told that period."""
    sim = arena.load_text(yaml.safe_dump({"name": "s", "dt": 0.01, "max_time": 5, "world": {"size": [4, 4]},
                                          "robots": [{"name": "r", "model": model("differential"),
                                                      "pose": [2, 2, 0]}]}))
    seq = Sequence([{"class": Probe, "params": {"rate": 20, "n": 4}},
                    {"class": Probe, "params": {"rate": None, "n": 3}},
                    {"class": Probe, "params": {"n": 3}, "rate": 50}])
    sim.attach_controller(sim.robots[0], seq)
    sim.run()
    a, b, c = seq.parts
    assert (a.period, b.period, c.period) == pytest.approx((0.05, 0.01, 0.02))
    assert a.times == pytest.approx([0.0, 0.05, 0.10, 0.15])
    assert b.times == pytest.approx([0.15, 0.16, 0.17])          # starts at once, every step
    assert c.times == pytest.approx([0.17, 0.19, 0.21])
    assert sim.robots[0].status == "done"


def test_gotopid_derivative_uses_its_own_period_inside_a_sequence():
    """Alone or in a Sequence, GotoPID (20 Hz, kd > 0) drives the same trajectory."""
    params = {"goal": [5, 4], "kd": 0.3}
    _, _, alone = run(model("differential"), [1, 1, 0], "goto_pid:GotoPID", params)
    _, _, inseq = run(model("differential"), [1, 1, 0], "sequence:Sequence",
                      {"steps": [{"class": "controllers.goto_pid:GotoPID", "params": params}]})
    assert inseq.status == alone.status == "done"
    np.testing.assert_array_equal(inseq.trajectory, alone.trajectory)


# =============================================================================================
# Script: exact durations, status done
# =============================================================================================
@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(0.003, 1.7), st.floats(-1.0, 1.0)), min_size=1, max_size=6),
       st.sampled_from([0.01, 0.02, 0.05]))
def test_script_commands_integrate_to_the_exact_durations(steps, period):
    """∫ω dt over the commands sent equals Σ duration · ω exactly (not rounded to steps);
    every step ends within half a control period of its exact time (never accumulating)."""
    script = Script([{"duration": d, "twist": {"omega": w, "v": 1.0}} for d, w in steps])
    info = arena.RobotInfo(name="r", drive={}, sensors={}, goal=None, rng=np.random.default_rng(0), radius=0.2,
                           dt=period, start=arena.geometry.Pose(0, 0, 0), period=period)
    script.reset(info)
    turned, moved, k = [0.0] * len(steps), [0.0] * len(steps), 0
    while True:
        cmd = script.step(arena.Observation(k * period, None, {}, "r"))
        if isinstance(cmd, arena.Done):
            break
        turned[script.index] += cmd.omega * period
        moved[script.index] += cmd.v * period
        k += 1
    for (d, w), a, m in zip(steps, turned, moved):
        assert a == pytest.approx(d * w, abs=1e-9) and m == pytest.approx(d, abs=1e-9)
    ends = np.cumsum([d for d, _ in steps])
    for i, (end, k_end) in enumerate(zip(ends, script.k_ends)):
        # each step has >= 1 control step: one shorter than a period can end at the same
        # nearest step as the one before it and is pushed one period on
        short = sum(1 for d, _ in steps[:i + 1] if d < period)
        assert abs(k_end * period - end) <= period / 2 + short * period + 1e-9


def test_scale_rates_keeps_positions_and_brakes():
    from arena.drives import AckermannCommand, FWSCommand
    assert scale_rates(AckermannCommand(10.0, 0.2), 0.5) == AckermannCommand(5.0, 0.2)
    assert scale_rates(FWSCommand(1, 2, 3, 4, "free"), 2.0) == FWSCommand(2.0, 4.0, 6.0, 8.0, "free")
    cmd = arena.Wheels(1.0, 2.0)
    assert scale_rates(cmd, 1.0) is cmd


def test_a_square_by_script_closes_and_finishes_done(repo):
    """§22.4's square by timing: four 2 s edges and four π/2 s quarter turns at 1 rad/s,
    max_time exactly the script's length: status done (not timeout); the square closes
    (rounded up to whole 0.01 s steps, each turn was 1.58 s: 0.53 degrees too far)."""
    sim = arena.load(repo / "worlds" / "paths" / "square_script.yaml")
    result = sim.run()
    r = result.robots["dd"]
    assert r.status == "done" and r.reason == "script finished"
    assert math.dist(r.final_pose[:2], (1.5, 1.5)) < 1e-3
    assert math.degrees(r.final_pose[2]) == pytest.approx(360.0, abs=0.01)
    # The drive's wheels turned exactly as commanded: each wheel ±ω L / r · π/2 per turn.
    L, rad = 0.15, 0.05
    angles = sim.robots[0].drive.wheel_angles
    edge = 0.5 / rad * 2.0
    assert angles == pytest.approx([4 * edge + 4 * L / rad * math.pi / 2, 4 * edge - 4 * L / rad * math.pi / 2],
                                   abs=1e-9)


def test_a_script_ending_at_max_time_is_done_also_without_a_rest(repo):
    """Without the final rest and max_time = 4 (2 + π/2) s the run ends as the last turn
    ends: done, the heading short only by the body's lag behind its drive (~1.4 steps)."""
    path = repo / "worlds" / "paths" / "square_script.yaml"
    doc = yaml.safe_load(path.read_text())
    doc["robots"][0]["controller"]["params"]["steps"].pop()
    doc["robots"][0]["model"] = str(ROBOTS / "nav_bump.yaml")
    doc["max_time"] = 4 * (2 + math.pi / 2)
    r = arena.load_text(yaml.safe_dump(doc)).run().robots["dd"]
    assert r.status == "done"
    assert -0.3 < math.degrees(r.final_pose[2]) - 360 < 0


def test_a_stiff_robot_closes_the_scripted_square_exactly(repo):
    """With a body that follows the drive at once (high max_accel), the square closes to
    well under a millimetre even without the rest: the durations are exact."""
    path = repo / "worlds" / "paths" / "square_script.yaml"
    doc = yaml.safe_load(path.read_text())
    doc["robots"][0]["controller"]["params"]["steps"].pop()
    doc["robots"][0]["model"] = dict(yaml.safe_load((ROBOTS / "nav_bump.yaml").read_text()),
                                     max_accel=500.0, max_angular_accel=1500.0)
    doc["max_time"] = 4 * (2 + math.pi / 2)
    r = arena.load_text(yaml.safe_dump(doc)).run().robots["dd"]
    assert math.dist(r.final_pose[:2], (1.5, 1.5)) < 2e-4
    assert math.degrees(r.final_pose[2]) == pytest.approx(360.0, abs=1e-6)


def test_finish_hook_at_max_time(write_yaml):
    """A controller still running at max_time is asked Controller.finish: a Done counts,
    None (the default) is a timeout."""
    class Finishing(arena.Controller):
        def step(self, obs):
            return arena.Twist(0.0)

        def finish(self, obs):
            return arena.Done("done", f"finished at {obs.t:g}")

    doc = {"name": "f", "max_time": 0.5, "world": {"size": [4, 4]},
           "robots": [{"name": "a", "model": model("differential"), "pose": [1, 1, 0]},
                      {"name": "b", "model": model("differential"), "pose": [3, 3, 0]}]}
    sim = arena.load_text(yaml.safe_dump(doc))
    sim.attach_controller(sim.robots[0], Finishing())
    sim.attach_controller(sim.robots[1], Probe(n=10 ** 6))
    result = sim.run()
    assert result.robots["a"].status == "done" and result.robots["a"].reason == "finished at 0.5"
    assert result.robots["b"].status == "timeout"


# =============================================================================================
# path_ik: §3.12.2 IK from a path, §5.4.3 eq. 5.6, exercise 10.2 #7
# =============================================================================================
def _wheels_for(drive: dict, **params) -> Any:
    """The first command PathIK gives a robot with ``drive`` at rest at the path's start."""
    ctl = PathIK(**params)
    info = arena.RobotInfo(name="r", drive=drive, sensors={}, goal=None, rng=np.random.default_rng(0),
                           radius=0.2, dt=0.01, start=arena.geometry.Pose(0, 0, 0), period=0.01)
    ctl.reset(info)
    return ctl.step(arena.Observation(0.0, None, {}, "r", {}))


def test_ik_of_the_books_circle_example():
    """§3.12.2: x = 20 cos(t/20), y = 20 sin(t/20), r = 1, L = 4: φ1 = 6/5, φ2 = 4/5."""
    cmd = _wheels_for({"type": "differential", "wheel_radius": 1.0, "axle_half_length": 4.0},
                      x="20*cos(t/20)", y="20*sin(t/20)", t_end=40 * math.pi)
    assert isinstance(cmd, arena.Wheels)
    assert (cmd.right, cmd.left) == pytest.approx((6 / 5, 4 / 5), abs=1e-6)


@pytest.mark.parametrize("t", [0.0, 0.5, 1.3, 2.0])
def test_ik_of_the_books_quadratic_example(t):
    """§3.12.2: x = t², y = t: κ = -2 / (4t² + 1)^{3/2}, v = sqrt(4t² + 1), φ = v/r (±κL + 1)."""
    path = ParametricPath(compile_t("t**2"), compile_t("t"))
    v, kappa = curvature(*path.derivatives(t)[1:])
    assert v == pytest.approx(math.sqrt(4 * t * t + 1), rel=1e-7)
    assert kappa == pytest.approx(-2 / (4 * t * t + 1) ** 1.5, rel=1e-5)
    cmd = _wheels_for({"type": "differential", "wheel_radius": 1.0, "axle_half_length": 4.0},
                      x="t**2", y="t", t_start=t, t_end=t + 1)
    assert cmd.right == pytest.approx(v * (kappa * 4 + 1), rel=1e-5)
    assert cmd.left == pytest.approx(v * (-kappa * 4 + 1), rel=1e-5)


def compile_t(text):
    from arena.expr import compile_expression
    return compile_expression(text)


@pytest.mark.parametrize("heading", ["tangent", "fixed"])
def test_mecanum_ik_is_eq_5_6(heading):
    """§5.4.3 eq. 5.6 in world coordinates: φ = 1/r [cθ ẋ + sθ ẏ ± (−sθ ẋ + cθ ẏ) ± (L1+L2) θ̇]."""
    r, L1, L2 = 0.05, 0.12, 0.1
    drive = {"type": "mecanum", "wheel_radius": r, "half_track": L1, "half_wheelbase": L2}
    cmd = _wheels_for(drive, x="0.3*cos(t)", y="0.5*sin(t)", t_start=0.7, t_end=3.0, heading=heading)
    assert isinstance(cmd, MecanumWheels)
    t = 0.7
    xd, yd = -0.3 * math.sin(t), 0.5 * math.cos(t)
    xdd, ydd = -0.3 * math.cos(t), -0.5 * math.sin(t)
    if heading == "tangent":
        th, thd = math.atan2(yd, xd), (xd * ydd - yd * xdd) / (xd * xd + yd * yd)
    else:
        th, thd = 0.0, 0.0          # the robot's start heading
    c, s, k = math.cos(th), math.sin(th), (L1 + L2) * thd
    book = [(c * xd + s * yd + s * xd - c * yd - k) / r, (c * xd + s * yd - s * xd + c * yd + k) / r,
            (c * xd + s * yd - s * xd + c * yd - k) / r, (c * xd + s * yd + s * xd - c * yd + k) / r]
    assert list(cmd) == pytest.approx(book, abs=1e-5)


def _line_error(traj):
    """Distance of trajectory points from the line 3x - 2y + 11 = 0 (x = 2t - 1, y = 3t + 4)."""
    return np.abs(3 * traj[:, 1] - 2 * traj[:, 2] + 11) / math.sqrt(13)


@pytest.mark.parametrize("kind,heading", [("differential", "tangent"), ("mecanum", "tangent"),
                                          ("mecanum", "fixed"), ("ackermann", "tangent"), ("ddd", "tangent"),
                                          ("fws", "tangent"), ("fws", "fixed")])
def test_the_parametric_line_is_followed_within_3_cm(kind, heading):
    """Exercise 10.2 #7: x = 2t - 1, y = 3t + 4 (t from 1: p = (1, 7), inside the world),
    open loop at 0.5 m/s: within 3 cm of the line throughout and of its end."""
    start_heading = 0.0 if heading == "fixed" else math.degrees(math.atan2(3, 2))
    _, _, r = run(model(kind), [1, 7, start_heading], "path_ik:PathIK",
                  {"x": "2*t - 1", "y": "3*t + 4", "t_start": 1, "t_end": 2.5, "speed": 0.5, "heading": heading},
                  size=(6, 13), max_time=40)
    assert r.status == "done", (r.status, r.reason)
    assert _line_error(r.trajectory).max() < 0.03
    assert math.dist(r.final_pose[:2], (4.0, 11.5)) < 0.03


@pytest.mark.parametrize("kind", ["differential", "mecanum", "ackermann"])
def test_the_line_at_the_books_time_parametrisation_with_feedback(kind):
    """t is time (v = |p'| = sqrt(13) m/s, a fast robot): open loop, the body's start-up
    lag stays behind the reference; with feedback (gain 3/s) the robot catches up and ends
    within 3 cm of p(2.5), on the line throughout."""
    m = model(kind, max_wheel_speed=200)
    _, _, r = run(m, [1, 7, math.degrees(math.atan2(3, 2))], "path_ik:PathIK",
                  {"x": "2*t - 1", "y": "3*t + 4", "t_start": 1, "t_end": 2.5, "gain": 3.0}, size=(6, 13))
    assert r.status == "done"
    assert _line_error(r.trajectory).max() < 0.03
    assert "0.00" in r.reason.split("m from the end")[0][-7:]      # < 1 cm at the Done step
    assert math.dist(r.final_pose[:2], (4.0, 11.5)) < 0.035


SMOOTH = st.tuples(st.floats(1.0, 2.0), st.sampled_from([1.0, -1.0]), st.floats(0.0, 0.3), st.floats(-2.5, 2.5),
                   st.floats(0.0, 6.28), st.floats(0.0, 6.28))


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(SMOOTH, st.sampled_from(["differential", "mecanum", "ddd"]), st.floats(0.03, 0.08), st.floats(0.08, 0.2))
def test_random_smooth_curves_are_followed_with_feedback(curve, kind, wheel_r, half):
    """A random smooth curve (a circle of radius R1 plus an epicycle of radius R2,
    p = c + R1 (cos(±t + φ), sin(±t + φ)) + R2 (cos(w t + ψ), sin(w t + ψ)), bends of
    radius 0.5 m or more) at 0.3 m/s on a random robot model, with feedback (gain 2/s):
    within 4 cm of the curve."""
    R1, sign, R2, w, ph, ps = curve
    m = model(kind)
    if kind == "differential":
        m["drive"].update(wheel_radius=wheel_r, axle_half_length=half, max_wheel_speed=1.0 / wheel_r)
    elif kind == "mecanum":
        m["drive"].update(wheel_radius=wheel_r, half_track=half, half_wheelbase=half * 0.8,
                          max_wheel_speed=1.0 / wheel_r)
    else:
        m["drive"].update(wheel_radius=wheel_r, pod_half_axle=half * 0.8, max_wheel_speed=1.0 / wheel_r)
    fx = f"4 + {R1!r}*cos({sign!r}*t + {ph!r}) + {R2!r}*cos({w!r}*t + {ps!r})"
    fy = f"3 + {R1!r}*sin({sign!r}*t + {ph!r}) + {R2!r}*sin({w!r}*t + {ps!r})"
    path = ParametricPath(compile_t(fx), compile_t(fy))
    t_end = 4.0 / R1                             # about 4 m of path
    ts = np.linspace(0.0, t_end, 2001)
    kappa = np.array([curvature(*path.derivatives(t)[1:])[1] for t in ts])
    assume(np.abs(kappa).max() < 2.0)            # drivable at 0.3 m/s
    (x0, y0), d1, _ = path.derivatives(0.0)
    _, _, r = run(m, [x0, y0, math.degrees(math.atan2(d1[1], d1[0]))], "path_ik:PathIK",
                  {"x": fx, "y": fy, "t_end": t_end, "speed": 0.3, "gain": 2.0}, size=(8, 6), max_time=60)
    assert r.status == "done", (r.status, r.reason)
    curve_xy = np.array([path.position(t) for t in ts])
    traj = r.trajectory[:, 1:3]
    d = np.min(np.hypot(traj[:, None, 0] - curve_xy[None, :, 0], traj[:, None, 1] - curve_xy[None, :, 1]), axis=1)
    assert d.max() < 0.04


def test_path_ik_accepts_python_callables():
    ctl = PathIK(path=lambda t: (2 * t - 1, 3 * t + 4), t_end=2.0)
    assert ctl.path.derivatives(1.0)[1] == pytest.approx((2.0, 3.0))
    ctl = PathIK(x=lambda t: t * t, y=math.sin, t_end=1.0)
    assert ctl.path.derivatives(0.5)[2] == pytest.approx((2.0, -math.sin(0.5)), abs=1e-6)


@pytest.mark.parametrize("params,match", [
    ({"x": "2*t +", "y": "t", "t_end": 1}, r"param 'x': not an expression"),
    ({"x": "t", "y": "os.system(1)", "t_end": 1}, r"param 'y': only calls of plain function names"),
    ({"x": "t", "y": "foo(t)", "t_end": 1}, r"param 'y': 'foo' is not an allowed function"),
    ({"x": "t", "y": "u", "t_end": 1}, r"param 'y': unknown name 'u'"),
    ({"x": "sqrt(1 - t)", "y": "t", "t_end": 2}, r"cannot be evaluated at t="),
    ({"x": "t", "y": "t"}, "needs t_end"),
    ({"x": "t", "t_end": 1}, "needs x and y"),
    ({"x": "t", "y": "t", "t_end": 1, "speed": 0}, "'speed' must be a number > 0"),
    ({"x": "t", "y": "t", "t_end": 1, "heading": "fixed"}, "heading 'fixed' needs a drive"),
    ({"x": "t", "y": "t", "t_end": 1, "gain": 1, "pose_sensor": "gps"}, "no sensor named 'gps'"),
])
def test_bad_path_params_are_config_errors_naming_the_key(params, match):
    doc = {"name": "bad", "max_time": 1, "world": {"size": [4, 4]},
           "robots": [{"name": "r", "model": model("differential"), "pose": [1, 1, 0],
                       "controller": {"class": "controllers.path_ik:PathIK", "params": params}}]}
    with pytest.raises(arena.ConfigError, match=r"<string>:\d+: robots\[0\]\.controller: .*" + match):
        arena.load_text(yaml.safe_dump(doc, sort_keys=False))


def test_path_event_reports_the_start_pose_error():
    _, result, r = run(model("differential"), [1.1, 7, 0], "path_ik:PathIK",
                       {"x": "2*t - 1", "y": "3*t + 4", "t_start": 1, "t_end": 1.2, "speed": 0.5},
                       size=(6, 13))
    ev = events(result, "path")[0]
    assert ev["start_error"] == pytest.approx(0.1)
    assert ev["start_heading_error_deg"] == pytest.approx(-math.degrees(math.atan2(3, 2)), abs=1e-3)
    assert ev["points"][0] == [1.0, 7.0] and ev["points"][-1] == [1.4, 7.6]


# =============================================================================================
# Figure8: §22.4 closed form, centre and rotation
# =============================================================================================
@pytest.mark.parametrize("t", [0.0, 0.4, 1.7, 3.0, 5.5])
def test_figure8_by_ik_matches_the_books_closed_form(t):
    """§22.4's figure-8 code: x = 12 sin t, y = 6 sin 2t, R = 0.75, L = 1.5; its DD_IK
    (closed-form derivatives) against PathIK's wheel speeds from the expressions."""
    R, L = 0.75, 1.5
    xd, xdd = 12 * math.cos(t), -12 * math.sin(t)
    yd, ydd = 12 * math.cos(2 * t), -24 * math.sin(2 * t)
    v = math.sqrt(xd * xd + yd * yd)
    k = (xd * ydd - yd * xdd) / (v * v * v)
    phi1, phi2 = v / R * (k * L + 1), v / R * (-k * L + 1)
    cmd = _wheels_for({"type": "differential", "wheel_radius": R, "axle_half_length": L},
                      x="12*sin(t)", y="6*sin(2*t)", t_start=t, t_end=t + 1)
    assert (cmd.right, cmd.left) == pytest.approx((phi1, phi2), rel=1e-6, abs=1e-6)
    # the Figure8 controller's closed form is the same curve (a = 12, b = 6, P = 2π)
    p, d1, d2 = figure8_derivatives(t, 12.0, 6.0, 2 * math.pi)
    assert p == pytest.approx((12 * math.sin(t), 6 * math.sin(2 * t)))
    assert d1 == pytest.approx((xd, yd)) and d2 == pytest.approx((xdd, ydd))


@pytest.mark.parametrize("kind,gain,tol", [("differential", 0.0, 0.03), ("differential", 1.0, 0.02),
                                           ("mecanum", 0.0, 0.03), ("ackermann", 0.0, 0.03),
                                           ("ddd", 2.0, 0.03)])
@pytest.mark.parametrize("rotation", [0.0, 30.0, -120.0])
def test_figure8_about_a_centre_rotated(kind, gain, tol, rotation):
    """Figure8 with `center` and `rotation_deg`: the robot, started at the centre along the
    curve, stays on the rotated 8 and is done after one loop back at the centre."""
    a, b, P, centre = 2.0, 1.0, 30.0, (4.0, 3.0)
    heading = math.degrees(math.atan2(2 * b, a)) + rotation
    _, _, r = run(model(kind), [*centre, heading], "basic_motion:Figure8",
                  {"a": a, "b": b, "period": P, "center": list(centre), "rotation_deg": rotation, "gain": gain},
                  max_time=35)
    assert r.status == "done", (r.status, r.reason)
    t = r.trajectory[:, 0]
    w, c, s = 2 * math.pi / P, math.cos(math.radians(rotation)), math.sin(math.radians(rotation))
    px, py = a * np.sin(w * t), b * np.sin(2 * w * t)
    err = np.hypot(r.trajectory[:, 1] - (centre[0] + c * px - s * py), r.trajectory[:, 2] - (centre[1] + s * px + c * py))
    assert err.max() < tol
    assert math.dist(r.final_pose[:2], centre) < tol


def test_figure8_default_centre_is_the_start_and_its_heading():
    f = Figure8(a=3.0, b=1.0, rotation_deg=10.0)
    assert f.start_heading == pytest.approx(math.atan2(2.0, 3.0) + math.radians(10.0))
    _, result, r = run(model("differential"), [4, 3, math.degrees(f.start_heading)], "basic_motion:Figure8",
                       {"a": 3.0, "b": 1.0, "rotation_deg": 10.0, "period": 30}, max_time=35)
    assert r.status == "done" and math.dist(r.final_pose[:2], (4, 3)) < 0.03
    ev = events(result, "path")[0]
    assert ev["start_error"] == 0.0 and abs(ev["start_heading_error_deg"]) < 1e-3


# =============================================================================================
# SplineFollow to its end
# =============================================================================================
@pytest.mark.parametrize("kind", ["differential", "mecanum", "ackermann", "ddd"])
def test_spline_follow_ends_within_tolerance_of_its_last_point(kind):
    """§4.7: without a scenario goal the last waypoint is the end: Done within tolerance."""
    _, _, r = run(model(kind), [1, 1, 0], "spline_follow:SplineFollow",
                  {"waypoints": [[3, 3], [5, 2], [6, 4]], "tolerance": 0.03}, size=(7, 5))
    assert r.status == "done", (r.status, r.reason)
    assert math.dist(r.final_pose[:2], (6, 4)) <= 0.03 + 0.005


def test_spline_follow_reaches_a_tight_goal_tolerance():
    """With the goal at the end and goal_tolerance 2 cm the run records reached_goal there."""
    _, _, r = run(model("differential"), [1, 1, 0], "spline_follow:SplineFollow",
                  {"waypoints": [[3, 3], [5, 2]], "tolerance": 0.01}, goal=[6, 4], size=(7, 5), goal_tolerance=0.02)
    assert r.status == "reached_goal" and math.dist(r.final_pose[:2], (6, 4)) <= 0.02


# =============================================================================================
# the shipped scenarios
# =============================================================================================
EXPECTED = {"waypoints": {"dd": "done"}, "line_ik": {"dd": "done", "mec": "done"}, "figure8": {"dd": "done"},
            "square_script": {"dd": "done"}, "goto_sequence": {"dd": "reached_goal"}, "spline": {"dd": "done"}}


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_path_scenarios_run(repo, name):
    path = repo / "worlds" / "paths" / f"{name}.yaml"
    result = arena.load(path).run()
    assert {n: r.status for n, r in result.robots.items()} == EXPECTED[name]


def test_every_path_scenario_is_listed(repo):
    assert {p.stem for p in (repo / "worlds" / "paths").glob("*.yaml")} == set(EXPECTED)
    assert main(["run", str(repo / "worlds" / "paths" / "waypoints.yaml")]) == 0

"""No silent clipping: every limit that cuts a command is counted per robot and warned about.

The drive base counts the wheel speed and acceleration limits, Ackermann its steering angle
and rate, FWS its axle stop, and the robot its body's force caps (``max_accel``,
``max_angular_accel``) in free space; the run result and summary report ``clipped_steps``
and each limit's largest excess, and a run limited on more than 1 % of its steps warns.
"""

from __future__ import annotations

import math
import warnings
from typing import Any, Callable

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

import arena
from arena.controller import FunctionController, Wheels
from arena.drives import AckermannCommand, FWSCommand
from arena.drives.limits import LimitWarning, Limits

DIFF = {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.15, "max_wheel_speed": 20}


def _sim(drive: dict[str, Any], command: Callable[[float], Any], max_time: float = 2.0,
         pose=(5.0, 5.0, 0.0), size=(10, 10), **model: Any):
    doc = {"max_time": max_time, "world": {"size": list(size)},
           "robots": [{"name": "r1", "pose": [pose[0], pose[1], pose[2]],
                       "model": {"shape": {"type": "circle", "radius": 0.2}, "drive": drive, **model}}]}
    sim = arena.load_text(yaml.safe_dump(doc))
    sim.attach_controller(sim.robots[0], FunctionController(lambda obs: command(obs.t)))
    return sim


def _run(sim):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = sim.run()
    return result.robots["r1"], [w for w in caught if issubclass(w.category, LimitWarning)]


@settings(max_examples=25, deadline=None)
@given(over=st.floats(0.5, 30.0), ratio=st.floats(-1.0, 1.0))
def test_wheel_speed_limit_is_counted_with_its_exact_excess(over: float, ratio: float) -> None:
    peak = 20.0 + over
    sim = _sim(DIFF,
               lambda t: Wheels(peak, ratio * peak), max_time=0.5, max_accel=1e4, max_angular_accel=1e5)   # the bounds: never binding here
    r, warned = _run(sim)
    assert r.clipped_steps == r.driven_steps == 50
    assert r.max_excess["max_wheel_speed"]["excess"] == pytest.approx(over, rel=1e-12)
    assert r.max_excess["max_wheel_speed"]["unit"] == "rad/s"
    assert len(warned) == 1 and "max_wheel_speed" in str(warned[0].message)
    d = r.to_dict()
    assert d["clipped_steps"] == 50 and d["max_excess"]["max_wheel_speed"]["steps"] == 50


def test_commands_within_the_limits_are_not_reported() -> None:
    # 0.1 m/s from rest: within max_accel * dt = 0.2 m/s, every wheel under its limit
    r, warned = _run(_sim(DIFF, lambda t: Wheels(2.0, 2.0)))
    assert r.clipped_steps == 0 and r.max_excess == {} and not warned
    assert "clipped_steps" not in r.to_dict()


def test_a_wheel_profile_faster_than_max_accel_is_counted_and_warned() -> None:
    # exercise 3.15 #8 in spirit: wheels ramping at 30 m/s^2 of body acceleration, cap 20 m/s^2
    r, warned = _run(_sim(dict(DIFF, max_wheel_speed=1000), lambda t: Wheels(600 * t, 600 * t), max_time=1.0))
    assert r.max_excess["max_accel"]["steps"] > 0.5 * r.driven_steps
    assert r.max_excess["max_accel"]["unit"] == "m/s^2"
    assert r.max_excess["max_accel"]["excess"] > 5.0    # grows as the body lags further behind
    assert r.final_pose[0] - 5.0 < 0.5 * 30 * 1.0 ** 2 - 1.0   # the 15 m the wheels ask for: well short
    assert len(warned) == 1 and "max_accel" in str(warned[0].message)


def test_the_wheel_acceleration_limit_is_counted() -> None:
    sim = _sim(dict(DIFF, max_wheel_accel=50), lambda t: Wheels(10.0, 10.0) if t < 1.0 else Wheels(-10, -10))
    r, warned = _run(sim)
    e = r.max_excess["max_wheel_accel"]
    # 10 rad/s asked at once, 0.5 rad/s per step allowed: 19 steps short of the target each time
    assert e["steps"] == 19 + 39 and e["unit"] == "rad/s^2"
    assert e["excess"] == pytest.approx(20.0 / 0.01 - 50, rel=1e-9)   # the reversal: 20 rad/s in one step
    assert warned


def test_ackermann_steering_angle_and_rate_are_counted() -> None:
    drive = {"type": "ackermann", "wheel_radius": 0.05, "track": 0.3, "wheelbase": 0.4,
             "max_steer_deg": 30, "max_steer_rate_deg": 100}
    r, warned = _run(_sim(drive, lambda t: AckermannCommand(4.0, math.radians(40))))
    assert r.max_excess["max_steer"]["excess"] == pytest.approx(10.0, rel=1e-9)
    assert r.max_excess["max_steer"]["steps"] == r.driven_steps
    # 30 deg at 1 deg per step: 30 steps, the last of which asks for exactly the rate; the
    # first asks for 30 deg in 0.01 s
    assert r.max_excess["max_steer_rate"]["steps"] == 29
    assert r.max_excess["max_steer_rate"]["excess"] == pytest.approx(3000 - 100, rel=1e-9)
    assert r.max_excess["max_steer_rate"]["unit"] == "deg/s"
    assert warned and "max_steer" in str(warned[0].message)


def test_fws_axle_stop_is_counted() -> None:
    drive = {"type": "fws", "wheel_radius": 0.05, "half_wheelbase": 0.2, "half_track": 0.2,
             "axle_half_length": 0.06, "max_axle_deg": 30, "brakes": "free"}
    # the front-left axle freed and swung by its wheel until it rests against its stop
    r, _ = _run(_sim(drive, lambda t: FWSCommand(-3.0, 0.0, 0.0, 0.0, ["free", "locked", "locked", "locked"])))
    assert r.max_excess["max_axle"]["steps"] > 0 and r.max_excess["max_axle"]["unit"] == "deg"


def test_pushing_a_wall_is_a_contact_not_a_limit() -> None:
    # 0.15 m/s against a wall with max_accel 10 (0.1 m/s per step): only the start is limited
    r, _ = _run(_sim(DIFF, lambda t: Wheels(3.0, 3.0), max_time=4.0, pose=(9.5, 5.0, 0.0), max_accel=10))
    assert r.collisions > 0 and r.final_pose[0] < 9.81
    assert r.max_excess["max_accel"]["steps"] == 1


def test_the_summary_names_the_limit() -> None:
    sim = _sim(DIFF, lambda t: Wheels(25.0, 25.0), max_time=0.5)
    result = sim.run()
    row = dict(zip(("robot", "status", "ttg", "path", "coll", "pose", "clipped"), result.summary_rows()[0]))
    assert row["clipped"].startswith("100.0 % max_wheel_speed +5 rad/s")


def test_limits_warn_only_above_one_percent() -> None:
    limits = Limits()
    for step in range(1, 201):
        limits.steps = step
        if step <= 2:
            limits.hit("max_accel", 1.0, "m/s^2")
    assert limits.clipped_steps == 2 and limits.warning("r1") is None   # exactly 1 %
    limits.steps = 201
    limits.hit("max_accel", 1.0, "m/s^2")
    assert "max_accel on 3 steps" in limits.warning("r1")


def test_the_warning_is_given_once_per_robot_and_run() -> None:
    sim = _sim(DIFF, lambda t: Wheels(25.0, 25.0), max_time=0.5)
    _, warned = _run(sim)
    sim.warn_limits()
    with warnings.catch_warnings(record=True) as again:
        warnings.simplefilter("always")
        sim.warn_limits()
    assert len(warned) == 1 and not again


def test_clipped_steps_is_a_batch_metric() -> None:
    from arena.batch.schema import METRICS
    from arena.batch.cell import _metric
    assert "clipped_steps" in METRICS
    assert _metric("clipped_steps", {"_name": "r1"}, {}) == 0
    assert _metric("clipped_steps", {"_name": "r1", "clipped_steps": 7}, {}) == 7

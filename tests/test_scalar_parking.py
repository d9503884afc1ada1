"""The scalar step's shortcuts change no result.

With few robots (the scalar path) a drive that holds its command is *parked*
(:mod:`arena.drives.parking`): not called, its steps counted on its robot's lot and
settled when it is read; a controller or teleop giving the drive its last command again
skips the drive's ``command``; a control body's turn rate is not written again when it is
the rate last written; trajectory rows are copied into their array in chunks.
Each is checked against the step without it:

- random crowds of every drive (walls, a movable box, robot-robot contacts), with goals,
  controller rates, teleop, noise switched on and off, speed limits changed, controllers
  finishing, raising or taken away, and drives read and commanded between steps, run
  bit-identical with the shortcuts and without them (``parkable`` switched off, every
  command a new object, every turn rate written) (property test);
- a robot holding its command is in fact parked (the equality above is not vacuous);
- a trajectory gathered in chunks holds, whenever it is read, what copying each row as it
  came would hold, through its decimations (property test).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from arena.config.scenario import scenario_from_dict
from arena.controller import Twist
from arena.drives.base import Drive
from arena.recording import Trajectory
from arena.robot import Robot
from arena.sim import Simulation
from arena.sim.bodies import BATCH_MIN
from test_vector_path import DRIVES, Wander, swarm


def _copy(command):
    """An equal command that is not the same object (None stays None)."""
    return None if command is None else type(command)(*command)


class Copying(Wander):
    """:class:`Wander`, returning a new object equal to its command every time: the drive is
    never given the very command it holds, so no step takes a shortcut for it."""

    def step(self, obs):
        return _copy(super().step(obs))


def run(doc: dict, seed: int, plain: bool = False) -> tuple[str, list[bytes]]:
    """One scalar run of ``doc`` with random controllers, rates and changes between steps;
    what was read between steps and at the end, as text and raw bytes. ``plain``: every
    command (controller or teleop) is a new object, and no drive parks."""
    sim = Simulation(scenario_from_dict(doc), batch=False)
    assert sim.bodies is None
    rng = np.random.default_rng(seed)
    for i, robot in enumerate(sim.robots):
        u = rng.random()
        controller = (Copying if plain else Wander)(
            differential=robot.drive.type_name == "differential",
            done_at=0.5 if u < 0.1 else None, raise_at=0.7 if 0.1 <= u < 0.15 else None)
        rate = [None, None, 10.0, 25.0, 50.0][int(rng.integers(5))]
        sim.attach_controller(robot, controller, rate=rate, rng=np.random.default_rng(seed + 1000 + i))
    held = Twist(0.1, -0.5)   # a teleop command given again and again (the very object)
    seen = []
    while sim.running:
        if plain:
            for name, command in sim.teleop.items():
                sim.teleop[name] = _copy(command)
        sim.step()
        k = sim.steps
        u = rng.random()
        robot = sim.robots[int(rng.integers(len(sim.robots)))]
        drive = robot.drive
        if u < 0.1:
            seen.append((k, drive.limits.steps, drive.limits.clipped_steps, drive.limits.summary(),
                         drive.wheel_angles.tobytes(), drive.wheel_speeds.tobytes(), drive.velocity,
                         robot.path_length, robot.last_finite_pose, robot.pose))
        elif u < 0.13:
            sim.teleop[robot.name] = held if rng.random() < 0.7 else Twist(0.2, 0.4)
        elif u < 0.16:
            sim.teleop.pop(robot.name, None)
        elif u < 0.18:
            drive.set_noise(0.2 if drive.noise_sigma == 0.0 else 0.0)
        elif u < 0.19:
            robot.controller = None
        elif u < 0.2 and robot.status == "running":
            drive.command(Twist(-0.1, 0.3))
        elif u < 0.21:   # a new speed limit: a held command is not held any more
            drive.max_wheel_speed = float(rng.uniform(4, 20))
        elif u < 0.22:
            seen.append((k, drive.state(), len(sim.trajectories[robot.name]),
                         sim.trajectories[robot.name].array().tobytes()))
    result = sim.result()
    summary = result.to_dict(wall_time=False)
    for robot in summary["robots"].values():   # a traceback names the controller's frames: keep what it says
        if robot.get("error"):
            robot["error"] = robot["error"].splitlines()[-1]
    text = json.dumps([summary, seen], sort_keys=True, default=repr)
    raw = [r.trajectory.tobytes() for r in result.robots.values()]
    raw += [robot.drive.wheel_angles.tobytes() for robot in sim.robots]
    raw += [np.array([robot.path_length, *robot.pose]).tobytes() for robot in sim.robots]
    return text, raw


@settings(max_examples=14, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(n=st.integers(1, BATCH_MIN - 1), seed=st.integers(0, 2**31 - 1),
       kinds=st.lists(st.sampled_from(sorted(DRIVES)), min_size=1, max_size=3, unique=True))
def test_the_scalar_shortcuts_change_no_result(n, seed, kinds):
    doc = swarm(n, seed, kinds)
    fast = run(doc, seed)
    with pytest.MonkeyPatch.context() as mp:   # no drive parks, no command is given again,
        mp.setattr(Drive, "parkable", lambda self: False)
        # and every control body's turn rate is written every step (none is known as written)
        mp.setattr(Robot, "_control_w", property(lambda self: math.nan, lambda self, value: None), raising=False)
        plain = run(doc, seed, plain=True)
    assert fast[0] == plain[0]
    assert fast[1] == plain[1]


def test_a_robot_holding_its_command_is_parked(monkeypatch):
    """A constant command (the very object, every step, and at 10 Hz): after its first few
    steps (its command remembered once given twice) the drive is not called again, and it
    reads as if it had been."""
    calls = []
    update = Drive.update
    monkeypatch.setattr(Drive, "update", lambda self, dt: (calls.append(sim.steps), update(self, dt))[1])
    doc = swarm(2, 7, ["differential"])
    for robot in doc["robots"]:
        robot["model"]["drive"] = dict(DRIVES["differential"])   # steady: no accel limit, no noise
        robot.pop("goal", None)
        robot.pop("goals", None)
    sim = Simulation(scenario_from_dict(doc), batch=False)
    twist = Twist(0.2, 0.5)
    sim.attach_controller(sim.robots[0], lambda obs: twist)
    sim.attach_controller(sim.robots[1], lambda obs: twist, rate=10.0)
    for _ in range(50):
        sim.step()
    assert sim.robots[0].drive._park is not None and sim.robots[1].drive._park is not None
    assert calls and max(calls) < 10   # (the 10 Hz controller is called every 5 steps)
    assert [r.drive.limits.steps for r in sim.robots] == [50, 50]


def reference(max_points: int, every: int, rows: list[tuple[int, tuple[float, ...]]]) -> tuple[int, list]:
    """Each row copied into the array as it comes (the trajectory's rule, written plainly)."""
    data, n = np.empty((max_points, len(rows[0][1]) if rows else 4)), 0
    for step, row in rows:
        if step % every:
            continue
        if n == max_points:
            kept = data[:n:2].copy()
            n = len(kept)
            data[:n] = kept
            every *= 2
            if step % every:
                continue
        data[n] = row
        n += 1
    return every, data[:n].tolist()


@settings(max_examples=60, deadline=None)
@given(max_points=st.integers(2, 40), every=st.integers(1, 4), steps=st.integers(0, 400),
       chunk=st.integers(1, 70), columns=st.integers(4, 6), reads=st.sets(st.integers(0, 400), max_size=6))
def test_a_trajectory_gathered_in_chunks_holds_each_row_as_it_came(max_points, every, steps, chunk, columns,
                                                                   reads):
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(Trajectory, "CHUNK", chunk)
        tr = Trajectory(max_points, every, columns)
        rows = []
        for k in range(steps):
            row = tuple(float(k) + 0.1 * c for c in range(columns))
            rows.append((k, row))
            tr.maybe_add(k, row)
            if k in reads:   # read in the middle: the gathered rows are copied, the record goes on
                want_every, want = reference(max_points, every, rows)
                assert (len(tr), tr.every, tr.array().tolist()) == (len(want), want_every, want)
        want_every, want = reference(max_points, every, rows)
        assert (len(tr), tr.every, tr.array().tolist()) == (len(want), want_every, want)

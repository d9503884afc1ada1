"""Batched controller calls (:meth:`arena.Controller.step_many`, :mod:`arena.sim.batched`).

- a swarm whose controllers have a batched form gives, to the last bit, the results of the
  same controllers called one robot at a time (property test: random swarms around and above
  the swarm threshold, every drive, rates, goals, robots driven by hand now and then, commands
  held or changed, events, ``Done`` and ``None``, a ``step_many`` that raises at a random
  step, batched and per-robot controllers mixed);
- the batched form is called once per class and rate for the robots due, in robot order,
  and ``step`` is not called;
- observations a batched controller keeps (items or the whole batch) show their step;
  ``goals`` and ``t`` are what the items show;
- a raise ends the robot whose ``step`` raises, with the per-robot report; a wrong number
  of commands ends the group's robots;
- only a ``step_many`` written with the ``step`` in effect counts.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_vector_path import DRIVES, swarm

import arena
from arena.config.scenario import scenario_from_dict
from arena.controller import Controller, Done, Twist, Wheels
from arena.controllers.basic_motion import Constant
from arena.errors import ControllerError
from arena.sim import Simulation
from arena.sim.batched import batched_form
from arena.sim.bodies import BATCH_MIN


class Roam(Controller):
    """Seeded random commands: a new one now and then (with an event), else the very same
    object again or ``None``; reads its observation now and then; ``Done`` at ``done_at``.
    Its batched form is the per-robot loop itself (the contract, verbatim)."""

    def __init__(self, differential: bool = False, done_at: float | None = None) -> None:
        self.differential, self.done_at = differential, done_at
        self.command: Any = Twist(0.2)

    def step(self, obs):
        if self.done_at is not None and obs.t >= self.done_at:
            self.event("last_step")   # recorded before the robot's finished event
            return Done("done", "told to")
        u = self.rng.random()
        if u < 0.15:
            v, w = self.rng.uniform(-0.6, 0.6), self.rng.uniform(-3.0, 3.0)
            self.command = (Wheels(*self.rng.uniform(-12, 12, 2)) if self.differential and u < 0.05
                            else Twist(v, w, self.rng.uniform(-0.2, 0.2) if u < 0.03 else 0.0))
            self.event("turn", v=round(v, 6))
        elif u < 0.2:
            return None
        elif u > 0.97:
            self.event("holding")   # an event with the command held
        if u > 0.9 and "bump" in obs:
            obs.drive, obs["bump"]
        return self.command

    @classmethod
    def step_many(cls, controllers, observations):
        return [c.step(o) for c, o in zip(controllers, observations)]


class Steer(Controller):
    """A command from the time and the goal alone (the same object while they give the same
    one), so a step redone gives what it gave; raises from ``raise_at``. Its batched form
    reads ``observations.t`` and ``observations.goals`` only, no item."""

    def __init__(self, raise_at: float | None = None, phase: float = 0.0) -> None:
        self.raise_at, self.phase = raise_at, phase
        self.key: Any = None
        self.command = Twist(0.0)

    def _command(self, t: float, goal: tuple[float, float] | None) -> Twist:
        if self.raise_at is not None and t >= self.raise_at:
            raise RuntimeError(f"told to at {self.raise_at}")
        key = (math.floor(t * 4 + self.phase), goal)
        if key != self.key:
            self.key = key
            turn = 0.0 if goal is None else 0.3 * math.cos(goal[0] + key[0])
            self.command = Twist(0.15 + 0.05 * math.sin(key[0]), turn)
        return self.command

    def step(self, obs):
        return self._command(obs.t, obs.goal)

    @classmethod
    def step_many(cls, controllers, observations):
        goals = observations.goals.tolist()
        return [c._command(observations.t, None if math.isnan(g[0]) else (g[0], g[1]))
                for c, g in zip(controllers, goals)]


class Lone(Roam):
    """Roam called per robot: a ``step`` of its own turns the inherited ``step_many`` off."""

    def step(self, obs):
        return super().step(obs)


def per_robot(cls: type) -> type:
    """``cls`` without its batched form (the same name, so the same results)."""
    return type(cls.__name__, (cls,), {"step_many": None, "__qualname__": cls.__qualname__})


def run(doc: dict[str, Any], seed: int, batched: bool) -> tuple[str, list[bytes]]:
    sim = Simulation(scenario_from_dict(doc))
    rng = np.random.default_rng(seed)
    roam, steer = (Roam, Steer) if batched else (per_robot(Roam), per_robot(Steer))
    raise_at = float(rng.uniform(0.1, 1.0)) if rng.random() < 0.5 else None
    for i, robot in enumerate(sim.robots):
        u = rng.random()
        if u < 0.45:
            controller = roam(differential=robot.drive.type_name == "differential",
                              done_at=float(rng.uniform(0.2, 1.2)) if rng.random() < 0.1 else None)
        elif u < 0.85:
            controller = steer(raise_at=raise_at if rng.random() < 0.3 else None, phase=float(rng.random()))
        elif u < 0.95:
            controller = Lone()
        else:
            controller = Constant(0.1, 0.2)
        rate = [None, None, 10.0, 25.0][int(rng.integers(4))]
        sim.attach_controller(robot, controller, rate=rate, rng=np.random.default_rng(seed + 1000 + i))
    seen = []
    while sim.running:
        sim.step()
        u = rng.random()
        robot = sim.robots[int(rng.integers(len(sim.robots)))]
        if u < 0.08:
            seen.append((sim.steps, robot.drive.limits.steps, robot.drive.wheel_angles.tobytes(), robot.path_length))
        elif u < 0.14:
            sim.teleop[robot.name] = Twist(0.1, -0.5)
        elif u < 0.2:
            sim.teleop.pop(robot.name, None)
        elif u < 0.21:
            robot.controller = None
        elif u < 0.24 and robot.status == "running":
            robot.drive.command(Twist(-0.1, 0.3))       # a parked drive leaves the lot between steps
        elif u < 0.25:
            robot.drive.set_noise(0.2 if robot.drive.noise_sigma == 0.0 else 0.0)
        elif u < 0.27:
            robot.drive.max_wheel_speed = float(rng.uniform(1.0, 30.0))   # a parked drive's limit changed
    result = sim.result()
    text = json.dumps([result.to_dict(wall_time=False), seen], sort_keys=True, default=repr)
    raw = [r.trajectory.tobytes() for r in result.robots.values()]
    raw += [robot.drive.wheel_angles.tobytes() for robot in sim.robots]
    return text, raw


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(n=st.integers(BATCH_MIN - 2, BATCH_MIN + 16), seed=st.integers(0, 2**31 - 1),
       kinds=st.lists(st.sampled_from(sorted(DRIVES)), min_size=1, max_size=3, unique=True))
def test_batched_calls_give_the_per_robot_results_bit_for_bit(n, seed, kinds):
    doc = swarm(n, seed, kinds)
    one_by_one = run(doc, seed, batched=False)
    batched = run(doc, seed, batched=True)
    assert one_by_one[0] == batched[0]
    assert one_by_one[1] == batched[1]


class Counted(Constant):
    """Constant whose batched calls are counted (and whose ``step`` must not be called)."""

    calls: list[tuple[int, tuple[str, ...]]] = []

    def step(self, obs):
        raise AssertionError("step called: the batched form should serve it")

    @classmethod
    def step_many(cls, controllers, observations):
        cls.calls.append((round(observations.t / 0.02), tuple(observations.names)))
        return super().step_many(controllers, observations)


def held_swarm(n: int, seed: int) -> dict[str, Any]:
    doc = swarm(n, seed, ["differential", "mecanum"])
    for robot in doc["robots"]:
        for key in ("max_wheel_accel", "noise", "ideal"):
            robot["model"]["drive"].pop(key, None)
        robot.pop("goal", None), robot.pop("goals", None)
    return doc


def test_one_batched_call_per_class_and_rate_for_the_robots_due():
    Counted.calls = []
    sim = Simulation(scenario_from_dict(dict(held_swarm(BATCH_MIN + 6, 3), max_time=0.2)))
    assert sim.swarm is not None
    for i, robot in enumerate(sim.robots):
        if i % 3 == 2:
            sim.attach_controller(robot, Lone())
        else:
            sim.attach_controller(robot, Counted(0.1, 0.3), rate=None if i % 3 == 0 else 10.0)
    sim.teleop["r3"] = Twist(0.0)
    sim.run()
    every = tuple(f"r{i}" for i in range(0, BATCH_MIN + 6, 3) if i != 3)
    at_10hz = tuple(f"r{i}" for i in range(1, BATCH_MIN + 6, 3))
    expected = []
    for k in range(10):   # 0.2 s of 0.02-s steps; 10 Hz is every 5th step
        expected.append((k, every))
        if k % 5 == 0:
            expected.append((k, at_10hz))
    assert Counted.calls == expected


class BatchKeeper(Controller):
    """Keeps the whole batch at one step, single items at others; reads nothing in the call."""

    kept: list[Any] = []

    def step(self, obs):
        return Twist(0.3, 0.0)

    @classmethod
    def step_many(cls, controllers, observations):
        if len(cls.kept) % 2:
            cls.kept.append(observations)
        else:
            cls.kept.append([observations[0], observations[-1]])
        return [Twist(0.3, 1.0 * (len(cls.kept) % 2)) for _ in controllers]


def test_kept_observations_show_the_step_they_were_made_in():
    doc = swarm(BATCH_MIN + 1, 4, ["ackermann"])
    for robot in doc["robots"]:
        robot["model"]["sensors"] = [{"name": "enc", "type": "encoders"}]
    sim = Simulation(scenario_from_dict(doc))
    BatchKeeper.kept = []
    for robot in sim.robots:
        sim.attach_controller(robot, BatchKeeper())
    eager = []
    for _ in range(12):
        eager.append([sim.observation(r) for r in sim.robots])   # what each robot sees before the step
        sim.step()
    assert len(BatchKeeper.kept) == 12
    for kept, now in zip(BatchKeeper.kept, eager):
        pairs = zip(kept, [now[0], now[-1]]) if isinstance(kept, list) else zip(kept, now)
        for obs, ref in pairs:
            assert obs.t == ref.t and obs.goal == ref.goal and obs.robot == ref.robot
            assert obs.drive == ref.drive
            assert obs["enc"].ticks.tolist() == ref["enc"].ticks.tolist()
    whole = BatchKeeper.kept[1]
    assert isinstance(whole, arena.Observations) and len(whole) == len(sim.robots)
    assert whole.t == eager[1][0].t and list(whole.names) == [r.name for r in sim.robots]


def test_goals_and_time_of_the_batch_are_those_of_its_items():
    doc = swarm(BATCH_MIN, 9, ["differential"])
    for i, robot in enumerate(doc["robots"]):
        if i % 2:
            robot.pop("goal", None), robot.pop("goals", None)
    seen = []

    class Look(Constant):
        @classmethod
        def step_many(cls, controllers, observations):
            seen.append([(observations.t, observations.goals[k].tolist(), o.t, o.goal)
                         for k, o in enumerate(observations)])
            return super().step_many(controllers, observations)

    sim = Simulation(scenario_from_dict(doc))
    for robot in sim.robots:
        sim.attach_controller(robot, Look(0.1))
    for _ in range(5):
        sim.step()
    assert seen and all(len(s) == BATCH_MIN for s in seen)
    for t, goal, obs_t, obs_goal in (row for s in seen for row in s):
        assert t == obs_t
        assert (obs_goal is None and all(math.isnan(g) for g in goal)) or goal == list(obs_goal)


def test_a_raise_ends_the_robot_whose_step_raises_with_the_per_robot_report():
    doc = dict(held_swarm(BATCH_MIN + 2, 5), max_time=0.6)
    results = []
    for cls in (Steer, per_robot(Steer)):
        sim = Simulation(scenario_from_dict(doc))
        for i, robot in enumerate(sim.robots):
            sim.attach_controller(robot, cls(raise_at=0.3 if i == 7 else None))
        result = sim.result() if sim.run() is None else sim.result()
        results.append(result.to_dict(wall_time=False))
    batched, one_by_one = results
    assert json.dumps(batched, sort_keys=True) == json.dumps(one_by_one, sort_keys=True)
    statuses = {name: r["status"] for name, r in batched["robots"].items()}
    assert statuses.pop("r7") == "error" and set(statuses.values()) == {"timeout"}
    assert "controller step() raised RuntimeError: told to at 0.3" in batched["robots"]["r7"]["reason"]
    assert [e["robot"] for e in batched["events"] if e["type"] == "controller_error"] == ["r7"]


def test_a_wrong_number_of_commands_ends_the_group():
    class Short(Constant):
        @classmethod
        def step_many(cls, controllers, observations):
            return [c.command for c in controllers][:-1]

    sim = Simulation(scenario_from_dict(dict(held_swarm(BATCH_MIN, 6), max_time=0.1)))
    for i, robot in enumerate(sim.robots):
        sim.attach_controller(robot, Short(0.1) if i % 2 else Constant(0.1))
    sim.run()
    for i, robot in enumerate(sim.robots):
        assert robot.status == ("error" if i % 2 else "timeout")
    assert "Short.step_many returned 11 commands for 12 robots" in sim.robots[1].reason


def test_only_a_step_many_written_with_the_step_in_effect_counts():
    assert batched_form(Constant()) is not None
    assert batched_form(Lone()) is None                          # overrides step, not step_many
    assert batched_form(per_robot(Constant)()) is None            # turned off
    assert batched_form(arena.load_controller(lambda obs: None)) is None
    own = Constant()
    own.step = lambda obs: Twist(1.0)                             # an object's own step
    assert batched_form(own) is None

    class Plain(Constant):
        def step_many(self, controllers, observations):           # not a classmethod
            return []

    with pytest.raises(ControllerError, match="must be a classmethod"):
        batched_form(Plain())


def test_the_batch_view_is_a_sequence_of_lazy_items():
    made = []
    obs = [arena.Observation(0.5, None, {}, f"r{k}") for k in range(4)]
    view = arena.Observations(0.5, tuple(f"r{k}" for k in range(4)), lambda k: made.append(k) or obs[k])
    assert len(view) == 4 and made == []
    assert view[-1] is obs[3] and view[-1] is obs[3] and made == [3]
    assert view[1:3] == obs[1:3] and list(view) == obs and made == [3, 1, 2, 0]
    assert np.isnan(view.goals).all() and view.goals.shape == (4, 2)
    with pytest.raises(IndexError):
        view[4]


class CountHold(Constant):
    """Constant counting its calls (batched or not) per controller."""

    def __init__(self, *args: Any) -> None:
        super().__init__(*args)
        self.calls = 0

    def step(self, obs):
        self.calls += 1
        return self.command

    @classmethod
    def step_many(cls, controllers, observations):
        for c in controllers:
            c.calls += 1
        return [c.command for c in controllers]


def test_a_held_drive_changed_between_steps_is_called_once_and_given_its_command_again():
    doc = held_swarm(BATCH_MIN + 2, 12)
    sims = []
    for cls in (CountHold, per_robot(CountHold)):
        sim = Simulation(scenario_from_dict(doc))
        controllers = [sim.attach_controller(r, cls(0.1 * (i % 3), 0.2)) for i, r in enumerate(sim.robots)]
        sims.append((sim, controllers))
    for k in range(12):
        for sim, _ in sims:
            if k in (5, 9):
                sim.robots[4].drive.command(Twist(-0.2, 0.0))     # the parked drive leaves the lot
                sim.robots[7].drive.set_noise(0.0)
                sim.robots[8].drive.max_wheel_speed = 0.3 + k / 100   # its held command is cut again
            sim.step()
    (batched, held), (one_by_one, _) = sims
    assert batched.swarm.parked.all()
    assert [c.calls for c in held] == [12] * len(held)
    for a, b in zip(batched.robots, one_by_one.robots):
        assert a.drive.limits.steps == b.drive.limits.steps
        assert a.drive.wheel_angles.tobytes() == b.drive.wheel_angles.tobytes()
        assert a.pose == b.pose and a.path_length == b.path_length


def test_the_documented_example_runs_its_batched_form(capsys):
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parent.parent / "docs" / "swarm.md").read_text()
    code = re.search(r"## Batched controllers.*?```python\n(.*?)```", text, flags=re.S).group(1)
    space: dict[str, Any] = {"__name__": "swarm_doc"}
    exec(compile(code, "docs/swarm.md", "exec"), space)
    assert capsys.readouterr().out.split() == ["100", "0.6"]
    sim, circle = space["sim"], space["Circle"]
    assert sim.swarm is not None and batched_form(circle()) is not None
    # each parked drive was found holding its own controller's command (the batched call's skip)
    assert all(h is r.controller.command for h, r in zip(sim.swarm.batches.held, sim.robots))


def test_a_step_many_that_is_no_classmethod_is_a_config_error_naming_the_controller():
    class Plain(Constant):
        def step_many(self, controllers, observations):
            return []

    doc = {"world": {"size": [4, 3]},
           "robots": [{"pose": [1, 1.5, 0], "model": "nav_lidar", "controller": {"class": Plain}}]}
    with pytest.raises(arena.ConfigError, match=r"robots\[0\]\.controller.*must be a classmethod"):
        arena.load(doc)


def test_a_batched_call_over_the_wall_limit_is_redone_one_robot_at_a_time():
    import time

    class Slow(Constant):
        tries = stepped = 0

        def step(self, obs):
            type(self).stepped += 1
            return self.command

        @classmethod
        def step_many(cls, controllers, observations):
            cls.tries += 1
            if cls.tries == 1:
                time.sleep(0.5)        # the one call is bounded by the run's wall_limit
            return [c.command for c in controllers]

    doc = dict(held_swarm(BATCH_MIN, 13), max_time=0.1)
    sims = []
    for cls in (Slow, per_robot(Slow)):
        sim = arena.load(doc, wall_limit=0.2)
        for robot in sim.robots:
            sim.attach_controller(robot, cls(0.1, 0.2))
        while sim.running:
            sim.step()
        sims.append(sim)
    batched, one_by_one = sims
    assert Slow.tries == 5 and Slow.stepped == BATCH_MIN   # the first step redone robot by robot
    assert batched.robots[0].status == "timeout"
    assert [e for e in batched.events if e["type"] == "controller_error"] == []
    assert [r.trajectory.tobytes() for r in batched.result().robots.values()] == \
        [r.trajectory.tobytes() for r in one_by_one.result().robots.values()]

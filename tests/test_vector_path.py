"""The control path for many robots: batched bodies, lazy observations, controller rates.

- the batched path (:class:`arena.sim.bodies.BodyBatch`: poses read and control velocities
  written for all robots at once; :class:`arena.sim.swarm.Swarm`: parked drives, path
  lengths, goal checks, sensor plans and trajectories as arrays) gives the scalar path's
  results to the last bit, on random swarms of every drive, with goals, recording rates,
  teleop, noise switched on and off, controllers taken away and drives read between steps
  (property test);
- parked drives are not called, and what they give when read is what the calls give;
- a controller with a rate is called exactly every ``round(1 / (rate dt))`` steps, and its
  last command holds in between;
- an observation is built lazily and still shows the moment it was made, also when the
  controller keeps it.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import arena
from arena.config.scenario import scenario_from_dict
from arena.controller import Controller, Done, Twist, Wheels
from arena.sim import Simulation
from arena.sim.bodies import BATCH_MIN, BodyBatch

DRIVES = {
    "differential": {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.15},
    "mecanum": {"type": "mecanum", "wheel_radius": 0.05, "half_wheelbase": 0.1, "half_track": 0.12},
    "ackermann": {"type": "ackermann", "wheel_radius": 0.05, "track": 0.25, "wheelbase": 0.25,
                  "max_steer_deg": 35, "max_steer_rate_deg": 180},
    "ddd": {"type": "ddd", "wheel_radius": 0.05, "pod_half_axle": 0.06, "pod_offset": 0.12, "pivots": "free"},
    "fws": {"type": "fws", "wheel_radius": 0.05, "half_wheelbase": 0.12, "half_track": 0.1,
            "axle_half_length": 0.04},
}


class Wander(Controller):
    """Seeded random twists: a new one now and then, else the very same object again (or
    ``None``); wheel commands for differential drives; finishes or raises when told to."""

    def __init__(self, differential: bool = False, done_at: float | None = None,
                 raise_at: float | None = None) -> None:
        self.differential, self.done_at, self.raise_at = differential, done_at, raise_at
        self.command: Any = Twist(0.2)

    def step(self, obs):
        if self.done_at is not None and obs.t >= self.done_at:
            return Done("done", "told to")
        if self.raise_at is not None and obs.t >= self.raise_at:
            raise RuntimeError("told to")
        u = self.rng.random()
        if u < 0.25:
            v, w = self.rng.uniform(-0.6, 0.6), self.rng.uniform(-3.0, 3.0)
            self.command = (Wheels(*self.rng.uniform(-12, 12, 2)) if self.differential and u < 0.08
                            else Twist(v, w, self.rng.uniform(-0.2, 0.2) if u < 0.05 else 0.0))
        elif u < 0.3:
            return None
        if u > 0.9 and "bump" in obs:     # reads the observation now and then
            obs.drive, obs["bump"]
        return self.command


def swarm(n: int, seed: int, kinds: list[str]) -> dict[str, Any]:
    """``n`` robots of ``kinds`` crowded on a small floor with walls, boxes and a movable box,
    with random limits, noise, ideal kinematics, sensors, goals (some reached, some in
    sequence) and recording rates."""
    rng = np.random.default_rng(seed)
    side = int(math.ceil(math.sqrt(n)))
    robots = []
    for i in range(n):
        kind = kinds[i % len(kinds)]
        drive = dict(DRIVES[kind], max_wheel_speed=float(rng.uniform(8, 20)))
        if rng.random() < 0.4:
            drive["max_wheel_accel"] = float(rng.uniform(20, 200))
        if rng.random() < 0.2:
            drive["ideal"] = True
        if rng.random() < 0.2:
            drive["noise"] = {"sigma": float(rng.uniform(0, 0.5)), "slip": float(rng.uniform(0, 0.1))}
        sensors = []
        if rng.random() < 0.5:
            sensors.append({"name": "enc", "type": "encoders"})
        if rng.random() < 0.5:
            sensors.append({"name": "bump", "type": "bump_ring", "count": 4})
        x, y = 0.8 + 0.55 * (i % side), 0.8 + 0.55 * (i // side)
        robot = {"name": f"r{i}", "pose": [x, y, float(rng.uniform(-180, 180))],
                 "model": {"shape": {"type": "circle", "radius": 0.2}, "mass": float(rng.uniform(0.5, 3)),
                           "max_accel": float(rng.uniform(1, 30)), "drive": drive, "sensors": sensors}}
        if rng.random() < 0.5:   # goals near the start: some are reached on the way, one after another
            goals = [[x + float(rng.uniform(-0.15, 0.15)), y + float(rng.uniform(-0.15, 0.15))]
                     for _ in range(int(rng.integers(1, 4)))]
            robot["goals" if len(goals) > 1 else "goal"] = goals if len(goals) > 1 else goals[0]
        robots.append(robot)
    size = 1.6 + 0.55 * side
    record = {"rate": float(rng.choice([7.0, 25.0, 50.0])), "max_points": int(rng.choice([16, 20000]))}
    return {"name": "swarm", "seed": seed, "dt": 0.02, "max_time": 1.2, "record": record, "goal_tolerance": 0.06,
            "world": {"size": [size, size], "obstacles": [
                {"type": "circle", "center": [size - 0.3, size - 0.3], "radius": 0.12},
                {"type": "rect", "center": [size - 0.3, 0.3], "size": [0.2, 0.2], "movable": True, "mass": 0.3}]},
            "robots": robots}


def run(doc: dict[str, Any], batch: bool, seed: int) -> tuple[str, list[bytes]]:
    sim = Simulation(scenario_from_dict(doc), batch=batch)
    assert (sim.bodies is not None) == batch
    rng = np.random.default_rng(seed)
    for i, robot in enumerate(sim.robots):
        u = rng.random()
        controller = Wander(differential=robot.drive.type_name == "differential",
                            done_at=0.5 if u < 0.1 else None, raise_at=0.7 if 0.1 <= u < 0.15 else None)
        rate = [None, None, 10.0, 25.0][int(rng.integers(4))]
        sim.attach_controller(robot, controller, rate=rate, rng=np.random.default_rng(seed + 1000 + i))
    seen = []   # what is read between steps, and changes made between them (teleop, noise, controllers)
    while sim.running:
        sim.step()
        k = sim.steps
        u = rng.random()
        robot = sim.robots[int(rng.integers(len(sim.robots)))]
        if u < 0.1:
            seen.append((k, robot.drive.limits.steps, robot.drive.limits.clipped_steps,
                         robot.drive.wheel_angles.tobytes(), robot.path_length, robot.last_finite_pose))
        elif u < 0.13:
            sim.teleop[robot.name] = Twist(0.1, -0.5)
        elif u < 0.16:
            sim.teleop.pop(robot.name, None)
        elif u < 0.18:
            robot.drive.set_noise(0.2 if robot.drive.noise_sigma == 0.0 else 0.0)
        elif u < 0.19:
            robot.controller = None
        elif u < 0.2 and robot.status == "running":
            robot.drive.command(Twist(-0.1, 0.3))
    result = sim.result()
    text = json.dumps([result.to_dict(wall_time=False), seen], sort_keys=True, default=repr)
    raw = [r.trajectory.tobytes() for r in result.robots.values()]
    raw += [robot.drive.wheel_angles.tobytes() for robot in sim.robots]
    raw += [np.array([robot.path_length, *robot.pose]).tobytes() for robot in sim.robots]
    return text, raw


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(n=st.integers(1, 30), seed=st.integers(0, 2**31 - 1),
       kinds=st.lists(st.sampled_from(sorted(DRIVES)), min_size=1, max_size=3, unique=True))
def test_the_batched_path_is_the_scalar_path_bit_for_bit(n, seed, kinds):
    doc = swarm(n, seed, kinds)
    scalar = run(doc, batch=False, seed=seed)
    batched = run(doc, batch=True, seed=seed)
    assert scalar[0] == batched[0]
    assert scalar[1] == batched[1]


def test_many_robots_take_the_batched_path_and_few_the_scalar():
    assert Simulation(scenario_from_dict(swarm(BATCH_MIN, 1, ["differential"]))).bodies is not None
    assert Simulation(scenario_from_dict(swarm(BATCH_MIN - 1, 1, ["differential"]))).bodies is None


def test_a_robot_out_of_the_physics_is_read_from_its_body():
    sim = Simulation(scenario_from_dict(swarm(4, 3, ["differential"])), batch=True)
    robot = sim.robots[2]
    sim.world.space.remove(*robot.body.constraints, robot.shape, robot.body, robot.control_body)
    x, y, th = sim.bodies.pose_arrays()
    poses = list(zip(x.tolist(), y.tolist(), th.tolist()))
    assert poses == [r.read_pose() for r in sim.robots]


class Counting(Controller):
    """Records the time of each call and returns a new twist each time."""

    def __init__(self) -> None:
        self.calls: list[float] = []

    def step(self, obs):
        self.calls.append(obs.t)
        return Twist(0.05 * (len(self.calls) % 4 + 1), 0.3 * (len(self.calls) % 3 - 1))


@settings(max_examples=25, deadline=None)
@given(rate=st.floats(0.5, 200.0), dt=st.sampled_from([0.005, 0.01, 0.02, 0.05]), batch=st.booleans())
def test_a_controller_is_called_exactly_at_its_rate_and_its_command_holds(rate, dt, batch):
    doc = swarm(2, 5, ["differential"])
    doc.update(dt=dt, max_time=60 * dt)
    sim = Simulation(scenario_from_dict(doc), batch=batch)
    period = max(1, int(round(1.0 / (rate * dt))))
    controllers = [Counting(), Counting()]
    for robot, controller in zip(sim.robots, controllers):
        sim.attach_controller(robot, controller, rate=rate)
    velocities = []
    sim.on_step(lambda s: velocities.append(s.robots[0].drive.velocity))
    sim.run()
    for controller in controllers:
        steps = [round(t / dt) for t in controller.calls]
        assert steps == list(range(0, 60, period))
    # the drive's twist changes only on the step after a call: the last command holds
    called = set(round(t / dt) for t in controllers[0].calls)
    for k in range(1, len(velocities)):
        if k not in called:
            assert velocities[k] == velocities[k - 1]


def test_without_a_rate_a_controller_is_called_every_step():
    sim = Simulation(scenario_from_dict(dict(swarm(1, 2, ["differential"]), max_time=0.5)))
    controller = sim.attach_controller(sim.robots[0], Counting())
    sim.run()
    assert [round(t / sim.dt) for t in controller.calls] == list(range(25))


class Keeper(Controller):
    """Keeps every observation and reads none of it during the call."""

    def __init__(self) -> None:
        self.kept: list[Any] = []
        self.eager: list[tuple[dict, dict]] = []

    def step(self, obs):
        self.kept.append(obs)
        return Twist(0.3, 1.0 * (len(self.kept) % 2))


def test_a_kept_observation_shows_the_moment_it_was_made(monkeypatch):
    doc = swarm(1, 4, ["ackermann"])
    doc["robots"][0]["model"]["sensors"] = [{"name": "enc", "type": "encoders"}]
    sim = Simulation(scenario_from_dict(doc))
    keeper = sim.attach_controller(sim.robots[0], Keeper())
    eager = []
    for _ in range(20):
        eager.append(sim.observation("r0"))   # what an eager observation shows before the step
        sim.step()
    assert len(keeper.kept) == 20
    for kept, now in zip(keeper.kept, eager):
        assert kept.t == now.t
        assert kept.drive == now.drive
        assert kept["enc"].ticks.tolist() == now["enc"].ticks.tolist()


def test_an_observation_nobody_reads_builds_nothing(monkeypatch):
    doc = swarm(3, 6, ["mecanum"])
    sim = Simulation(scenario_from_dict(doc))
    for robot in sim.robots:
        sim.attach_controller(robot, lambda obs: Twist(0.1))
    built = []
    drive_type = type(sim.robots[0].drive)
    original = drive_type.state
    monkeypatch.setattr(drive_type, "state", lambda self: built.append(1) or original(self))
    for _ in range(10):
        sim.step()
    assert built == []
    obs = arena.Observation.lazy(sim.t, None, "r0", sim.robots[0].sensors, sim.robots[0].drive)
    assert obs.drive == original(sim.robots[0].drive) and built == [1]


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), steps=st.integers(1, 80), kind=st.sampled_from(["differential", "mecanum"]))
def test_wheel_angles_read_late_are_the_angles_read_every_step(seed, steps, kind):
    # steady steps (no acceleration limit, no noise) integrate their wheel angles when read:
    # the same sums in the same order as reading them after every step
    doc = swarm(1, seed, [kind])
    drive_doc = doc["robots"][0]["model"]["drive"]
    for key in ("max_wheel_accel", "noise", "ideal"):
        drive_doc.pop(key, None)
    doc["robots"][0]["model"]["sensors"] = []
    doc["robots"][0].pop("goal", None), doc["robots"][0].pop("goals", None)   # a goal reached at once stops it
    twists = np.random.default_rng(seed).uniform(-0.3, 0.3, (4, 2))

    def angles(read_every_step: bool) -> list[list[float]]:
        sim = Simulation(scenario_from_dict(doc))
        sim.attach_controller(sim.robots[0], lambda obs: Twist(*twists[int(obs.t * 10) % 4]))
        drive, seen = sim.robots[0].drive, []
        for k in range(steps):
            sim.step()
            if read_every_step or k % 17 == 16:
                seen.append(drive.wheel_angles.tolist())
        return seen + [drive.wheel_angles.tolist()]

    every = angles(True)
    late = angles(False)
    assert late == [every[k] for k in range(len(every)) if k % 17 == 16 or k == len(every) - 1][:len(late)]
    assert late[-1] == every[-1] and every[-1] != [0.0] * len(every[-1])


@pytest.mark.parametrize("n", [BATCH_MIN, BATCH_MIN + 17])
def test_a_batch_reads_what_the_bodies_hold(n):
    sim = Simulation(scenario_from_dict(swarm(n, 9, ["differential", "mecanum"])))
    assert isinstance(sim.bodies, BodyBatch)
    for robot in sim.robots:
        sim.attach_controller(robot, lambda obs: Twist(0.3, 0.5))
    for _ in range(15):
        sim.step()
        x, y, th = sim.bodies.pose_arrays()
        poses = list(zip(x.tolist(), y.tolist(), th.tolist()))
        assert poses == [r.read_pose() for r in sim.robots]
        assert x.tolist() == [p[0] for p in poses] and th.tolist() == [p[2] for p in poses]
        assert sim.frame.poses == poses


class Hold(Controller):
    """The same Twist object at every call."""

    def __init__(self, twist: Twist) -> None:
        self.twist = twist

    def step(self, obs):
        return self.twist


@pytest.mark.parametrize("rate", [None, 10.0])
def test_a_swarm_parks_its_steady_drives_and_reads_them_as_if_called(rate, monkeypatch):
    doc = swarm(BATCH_MIN + 3, 11, ["differential", "mecanum"])
    for robot in doc["robots"]:
        for key in ("max_wheel_accel", "noise", "ideal"):
            robot["model"]["drive"].pop(key, None)
        robot.pop("goal", None), robot.pop("goals", None)
    sims = [Simulation(scenario_from_dict(doc), batch=batch) for batch in (False, True)]
    for sim in sims:
        for i, robot in enumerate(sim.robots):
            sim.attach_controller(robot, Hold(Twist(0.05 * (i % 5), 0.4 - 0.1 * (i % 7))), rate=rate)
    for _ in range(7):
        for sim in sims:
            sim.step()
    scalar, batched = sims
    assert batched.swarm.parked.all()
    calls = []
    drive_types = {type(r.drive) for r in batched.robots}
    for cls in drive_types:
        monkeypatch.setattr(cls, "update", lambda self, dt, _u=cls.update: calls.append(1) or _u(self, dt))
    batched.step()      # step 7: no controller due at 10 Hz; every step, each holds its command
    monkeypatch.undo()
    scalar.step()
    assert calls == []
    for _ in range(13):
        for sim in sims:
            sim.step()
    for a, b in zip(scalar.robots, batched.robots):
        assert a.drive.limits.steps == b.drive.limits.steps == 21
        assert a.drive.wheel_angles.tobytes() == b.drive.wheel_angles.tobytes()
        assert a.pose == b.pose and a.path_length == b.path_length


@settings(max_examples=40, deadline=None)
@given(ops=st.lists(st.tuples(st.sampled_from(["step", "read", "command", "clip", "noise", "angles"]),
                              st.floats(-0.5, 0.5)), min_size=1, max_size=60),
       kind=st.sampled_from(["differential", "mecanum"]))
def test_a_parked_drive_reads_as_the_drive_called_every_step(ops, kind):
    # one drive called every step, the other parked whenever it can be: every value read agrees
    from arena.config.schema import Ctx
    from arena.drives import DRIVES as REGISTRY
    from arena.drives.parking import ParkingLot
    spec = REGISTRY.schemas()[kind].check(
        {k: v for k, v in DRIVES[kind].items() if k != "type"} | {"max_wheel_speed": 10.0}, Ctx(file="test.yaml"))
    called, parked, lot = REGISTRY.get(kind)(spec), REGISTRY.get(kind)(spec), ParkingLot()
    seen: list[tuple[Any, Any]] = []
    for op, value in ops:
        if op == "step":
            for drive in (called, parked):
                if drive is parked and drive._park is not None:
                    continue
                drive.update(0.01)
            lot.ticks += 1
            if parked._park is None and parked.parkable():
                parked.park(lot, 0, 0.01)
        elif op == "read":
            seen.append(((called.limits.steps, called.limits.clipped_steps, called.limits.summary()),
                         (parked.limits.steps, parked.limits.clipped_steps, parked.limits.summary())))
        elif op == "angles":
            seen.append((called.wheel_angles.tobytes(), parked.wheel_angles.tobytes()))
        else:
            command = (Twist(value * 20, value) if op == "clip" else Twist(value, 2 * value))
            for drive in (called, parked):
                if op == "noise":
                    drive.set_noise(0.0)
                else:
                    drive.command(command)
    seen.append(((called.limits.steps, called.wheel_angles.tobytes(), called.velocity),
                 (parked.limits.steps, parked.wheel_angles.tobytes(), parked.velocity)))
    for a, b in seen:
        assert a == b
    assert lot.woken.count(0) <= len(ops)


@settings(max_examples=40, deadline=None)
@given(max_points=st.integers(2, 9), every=st.integers(1, 4), steps=st.integers(0, 80),
       columns=st.lists(st.sampled_from([4, 5, 7]), min_size=1, max_size=4))
def test_a_trajectory_batch_holds_what_each_trajectory_would(max_points, every, steps, columns):
    from arena.recording import Trajectory, TrajectoryBatch
    rng = np.random.default_rng(max_points * 1000 + every * 100 + steps)
    alone = [Trajectory(max_points, every, c) for c in columns]
    batch = TrajectoryBatch(max_points, every, columns)
    for k in range(steps):
        rows = rng.standard_normal((len(columns), 7))
        for trajectory, row, c in zip(alone, rows, columns):
            trajectory.maybe_add(k, (0.01 * k, *row[:c - 1]))
        batch.add(k, 0.01 * k, rows[:, 0], rows[:, 1], rows[:, 2],
                  [(i, tuple(rows[i, 3:c - 1])) for i, c in enumerate(columns) if c > 4])
    for i, trajectory in enumerate(alone):
        track = batch.track(i)
        assert len(track) == len(trajectory) and track.every == trajectory.every
        assert track.array().tobytes() == trajectory.array().tobytes()
        assert track.array().shape == trajectory.array().shape


def test_a_pose_that_diverges_ends_its_robot_alike_on_both_paths():
    doc = swarm(BATCH_MIN + 2, 13, ["differential", "mecanum"])
    out = []
    for batch in (False, True):
        sim = Simulation(scenario_from_dict(doc), batch=batch)
        for i, robot in enumerate(sim.robots):
            sim.attach_controller(robot, Hold(Twist(0.1, 0.2 * (i % 3))))
        for k in range(40):
            if k == 10:
                sim.robots[3].body.velocity = (math.nan, 0.0)
                sim.robots[7].body.angular_velocity = math.inf
            sim.step()
        result = sim.result()
        assert result.robots["r3"].status == "error" and result.robots["r7"].status == "error"
        out.append((json.dumps(result.to_dict(wall_time=False), sort_keys=True, default=repr),
                    [r.trajectory.tobytes() for r in result.robots.values()]))
    assert out[0] == out[1]


class SometimesKeeper(Controller):
    """Keeps every third observation; reads the time of each."""

    def __init__(self) -> None:
        self.kept: list[tuple[float, Any]] = []
        self.calls = 0

    def step(self, obs):
        self.calls += 1
        if self.calls % 3 == 0:
            self.kept.append((obs.t, obs))
        return Twist(0.2, 0.1 * (self.calls % 2))


@pytest.mark.parametrize("batch", [False, True])
def test_an_observation_kept_now_and_then_is_never_reused(batch):
    # one nobody kept is reused for the next call; one kept stays the moment it was made
    doc = swarm(3, 8, ["differential"])
    for robot in doc["robots"]:
        robot.pop("goal", None), robot.pop("goals", None)
    sim = Simulation(scenario_from_dict(doc), batch=batch)
    keepers = [sim.attach_controller(robot, SometimesKeeper()) for robot in sim.robots]
    for _ in range(30):
        sim.step()
    for keeper in keepers:
        assert len(keeper.kept) >= 5
        assert all(obs.t == t for t, obs in keeper.kept)
        assert len({id(obs) for _, obs in keeper.kept}) == len(keeper.kept)

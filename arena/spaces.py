"""Observation and action spaces of one robot, shared by the Gymnasium and PettingZoo envs.

A robot's observation is a ``Dict`` with one entry per chosen sensor, by the sensor's
*reading type* (:data:`OBSERVERS`): ``Pose`` → ``Box(3)`` (x, y, θ wrapped to [−π, π]),
``Scan``/``Range`` → ``Box(n)`` in [0, range_max] (``inf`` → range_max), ``Bump`` →
``MultiBinary(count)``, ``Encoders`` → ``Box(wheels)``, ``GPSFix`` → ``Box(3)`` (x, y,
valid), ``Heading`` → ``Box(1)``, ``IMUReading`` → ``Box(3)``, ``Objects`` → ``Box(n, 3)``,
``Detections`` (the ``fov`` sensor) → ``Box(n, 3)`` (seen 0/1, range, bearing; range_max
and 0 when unseen). Its action is normalised to [−1, 1]: ``"twist"`` gives ``(v, ω)`` —
``(v, ω, vy)`` on a holonomic drive — as fractions of the drive's top speeds (from its own
inverse kinematics, :func:`drive_limits`); ``"wheels"`` each wheel's speed as a fraction of
``max_wheel_speed``.

>>> import arena
>>> sim = arena.load("worlds/games/sumo.yaml")
>>> obs = RobotObservation(sim, "east")
>>> sorted(obs.space.spaces), obs.space["objects"].shape
(['objects', 'pose'], (1, 3))
>>> act = RobotAction(sim.robot("east").drive)
>>> act.space.shape, act.command([1.0, 0.0])
((2,), Twist(v=1.0, omega=0.0, vy=0.0))
"""

from __future__ import annotations

import math
from typing import Any, Callable, NamedTuple, Sequence

import numpy as np
from gymnasium import spaces

from .controller import Twist
from .errors import ConfigError
from .geometry import Pose, wrap_angle
from .sensors.fov import Detections
from .sensors.objects import Objects
from .sensors.readings import Bump, Encoders, GPSFix, Heading, IMUReading, Range, Scan

__all__ = ["Observer", "OBSERVERS", "GOAL", "observer_for", "drive_limits", "RobotObservation", "RobotAction", "BIG"]

BIG = 1e9   # bound of unbounded quantities (finite, so Box stays well-behaved)


class Observer(NamedTuple):
    """How one reading type becomes a space and an array: ``space(reading, sim)`` and
    ``value(reading, sim)`` (the simulation gives the world's size for position bounds)."""

    space: Callable[[Any, Any], spaces.Space]
    value: Callable[[Any, Any], np.ndarray]


def _box(low, high) -> spaces.Box:
    return spaces.Box(np.asarray(low, dtype=np.float32), np.asarray(high, dtype=np.float32), dtype=np.float32)


def _xy_bound(sim) -> float:
    """Bound of |x| and |y| in observations: twice the world's farthest edge from (0, 0)
    (a world may lie anywhere, with its origin)."""
    return 2.0 * max(abs(v) for v in sim.world.bounds)


def _ranges(reading) -> np.ndarray:
    r = np.asarray(reading.ranges, dtype=np.float64)
    return np.where(np.isfinite(r), r, reading.range_max)


def _pose_space(reading, sim):
    b = _xy_bound(sim)
    return _box([-b, -b, -math.pi], [b, b, math.pi])


def _pose_value(reading, sim):
    b = _xy_bound(sim)   # scalar clipping: np.clip with list bounds costs more than the env step's rest
    return np.array([min(max(reading[0], -b), b), min(max(reading[1], -b), b), wrap_angle(reading[2])],
                    dtype=np.float32)


def _objects_space(reading, sim):
    n, b = len(reading.names), _xy_bound(sim)
    return _box(np.tile([-b, -b, -math.pi], (n, 1)), np.tile([b, b, math.pi], (n, 1)))


def _objects_value(reading, sim):
    b = _xy_bound(sim)
    return np.array([(min(max(x, -b), b), min(max(y, -b), b), wrap_angle(a)) for x, y, a in reading.poses],
                    dtype=np.float32).reshape(-1, 3)


def _detections_space(reading, sim):
    n = len(reading.names)
    return _box(np.tile([0.0, 0.0, -math.pi], (n, 1)), np.tile([1.0, reading.range_max, math.pi], (n, 1)))


def _detections_value(reading, sim):
    seen = np.asarray(reading.visible, dtype=bool)
    ranges = np.where(seen, np.nan_to_num(reading.ranges, nan=reading.range_max), reading.range_max)
    bearings = np.where(seen, np.nan_to_num(reading.bearings), 0.0)
    out = np.column_stack([seen.astype(np.float64), np.clip(ranges, 0.0, reading.range_max),
                           [wrap_angle(a) for a in bearings]]).reshape(-1, 3)
    return out.astype(np.float32)


def _range_space(r, sim):
    return _box(np.zeros(len(r.ranges)), np.full(len(r.ranges), r.range_max))


def _range_value(r, sim):
    return np.clip(_ranges(r), 0.0, r.range_max).astype(np.float32)


def _gps_bounds(sim):
    b = _xy_bound(sim)
    return [-b, -b, 0.0], [b, b, 1.0]


OBSERVERS: dict[type, Observer] = {
    Scan: Observer(_range_space, _range_value),
    Range: Observer(_range_space, _range_value),
    Bump: Observer(lambda r, sim: spaces.MultiBinary(len(r.pressed)),
                   lambda r, sim: np.asarray(r.pressed, dtype=np.int8)),
    Encoders: Observer(lambda r, sim: _box(np.full(len(r.ticks), -BIG), np.full(len(r.ticks), BIG)),
                       lambda r, sim: np.clip(np.asarray(r.ticks, dtype=np.float64), -BIG, BIG).astype(np.float32)),
    GPSFix: Observer(lambda r, sim: _box(*_gps_bounds(sim)),
                     lambda r, sim: np.clip(np.nan_to_num(np.array([r.x, r.y, float(r.valid)], dtype=np.float64)),
                                            *_gps_bounds(sim)).astype(np.float32)),
    Heading: Observer(lambda r, sim: _box([-math.pi], [math.pi]),
                      lambda r, sim: np.array([wrap_angle(r.theta)], dtype=np.float32)),
    IMUReading: Observer(lambda r, sim: _box([-BIG] * 3, [BIG] * 3),
                         lambda r, sim: np.clip(np.array(r, dtype=np.float64), -BIG, BIG).astype(np.float32)),
    Objects: Observer(_objects_space, _objects_value),
    Detections: Observer(_detections_space, _detections_value),
}


def observer_for(reading: Any) -> Observer | None:
    """The :class:`Observer` of a reading (by its type; a pose-like tuple is a ``Pose``), or None."""
    if isinstance(reading, Pose) or (isinstance(reading, tuple) and getattr(reading, "_fields", None) == ("x", "y", "theta")):
        return Observer(_pose_space, _pose_value)
    for kind, observer in OBSERVERS.items():
        if isinstance(reading, kind):
            return observer
    return None


def drive_limits(drive) -> dict[str, float]:
    """Top speeds of a drive from its own inverse kinematics (any linear drive): ``v``
    [m/s], ``omega`` [rad/s], and ``vy`` [m/s] for a holonomic drive.

    The IK of a unit twist gives the wheel speeds per unit; the wheel limit divided by the
    largest of them is the top speed in that direction. A drive is holonomic when the IK of
    a pure sideways twist round-trips through its forward kinematics.
    """
    feasible = drive.twist_feasible
    limits = {}
    for key, twist in (("v", Twist(1.0)), ("omega", Twist(0.0, 1.0)), ("vy", Twist(0.0, 0.0, 1.0))):
        wheels = np.asarray(drive.twist_to_wheels(twist), dtype=float)
        peak = float(np.max(np.abs(wheels))) if wheels.size else 0.0
        if key == "vy" and (peak == 0.0 or abs(drive.body_twist(wheels)[1] - 1.0) > 1e-6):
            continue
        limits[key] = drive.max_wheel_speed / peak if peak > 0 else 0.0
    drive.twist_feasible = feasible
    return limits


def _goal_value(robot, sim):
    """The robot's current goal (x, y), its last once all are reached, where it stands when
    it has none."""
    goal = robot.goal or (robot.goals[-1] if robot.goals else None)
    x, y = goal if goal is not None else robot.pose[:2]
    b = _xy_bound(sim)
    return np.array([min(max(x, -b), b), min(max(y, -b), b)], dtype=np.float32)


#: ``"goal"`` among the names observed (when no sensor has that name): the robot's current
#: goal in world coordinates, ``Box(2)``; its reading is the robot itself
GOAL = Observer(lambda robot, sim: _box([-_xy_bound(sim)] * 2, [_xy_bound(sim)] * 2), _goal_value)


class RobotObservation:
    """The ``Dict`` observation of one robot's sensors (all, or the ``sensors`` named).

    ``space`` is its Gymnasium space; ``obs(sim)`` the observation now. The spaces are
    taken from the readings of the simulation given at construction (every sensor samples
    at t = 0), so a reading type needs an entry in :data:`OBSERVERS`. The name ``"goal"``
    (unless a sensor has it) observes the robot's current goal (:data:`GOAL`), so a
    learner sees the goal ``reset(options={"goal": ...})`` moved:

    >>> import arena
    >>> sim = arena.load("worlds/demo.yaml")
    >>> goal = RobotObservation(sim, sim.robots[0].name, ["goal"])(sim)["goal"]
    >>> [round(v, 4) for v in goal.tolist()], sim.robots[0].goal
    ([11.2, 6.8], (11.2, 6.8))
    """

    def __init__(self, sim: Any, robot: str, sensors: Sequence[str] | None = None, file: str | None = None) -> None:
        self.robot = robot
        agent = sim.robot(robot)
        by_name = {s.name: s for s in agent.sensors}
        chosen = list(sensors) if sensors is not None else list(by_name)
        self.observers: dict[str, Observer] = {}
        self._goal = "goal" in chosen and "goal" not in by_name
        for name in chosen:
            if name == "goal" and self._goal:
                self.observers[name] = GOAL
                continue
            if name not in by_name:
                raise ConfigError(f"robot {robot!r} has no sensor named {name!r} "
                                  f"(it has: {', '.join(by_name) or 'none'}; or 'goal')", file=file)
            observer = observer_for(by_name[name].reading)
            if observer is None:
                raise ValueError(f"sensor {name!r}: reading type {type(by_name[name].reading).__name__} "
                                 "has no observation space (add it to arena.spaces.OBSERVERS)")
            self.observers[name] = observer
        readings = {n: sensor.reading for n, sensor in by_name.items()}
        if self._goal:
            readings["goal"] = agent
        self.space = spaces.Dict({name: obs.space(readings[name], sim) for name, obs in self.observers.items()})

    def __call__(self, sim: Any) -> dict[str, np.ndarray]:
        robot = sim.robot(self.robot)
        readings = {s.name: s.reading for s in robot.sensors}
        if self._goal:
            readings["goal"] = robot
        return {name: obs.value(readings[name], sim) for name, obs in self.observers.items()}


class RobotAction:
    """The normalised action of one robot's drive: ``kind`` ``"twist"`` or ``"wheels"``.

    ``space`` is a ``Box`` in [−1, 1]; :meth:`command` turns an action into the drive's
    command (clipped to [−1, 1] first); :meth:`keys_to_action` is a key map for
    ``gymnasium.utils.play``.
    """

    def __init__(self, drive: Any, kind: str = "twist") -> None:
        if kind not in ("twist", "wheels"):
            raise ValueError(f"action must be 'twist' or 'wheels', got {kind!r}")
        self.kind = kind
        if kind == "twist":
            self.limits = drive_limits(drive)
            self.keys = ["v", "omega"] + (["vy"] if "vy" in self.limits else [])
            self.scale = np.array([self.limits[k] for k in self.keys])
        else:
            self.scale = np.full(len(drive.wheel_names), drive.max_wheel_speed)
            self._wheels = drive.command_type
        self.space = spaces.Box(-1.0, 1.0, shape=(len(self.scale),), dtype=np.float32)

    def command(self, action: Any) -> Any:
        """The drive command for a normalised action."""
        a = np.clip(np.asarray(action, dtype=np.float64).reshape(-1), -1.0, 1.0) * self.scale
        if self.kind == "twist":
            values = dict(zip(self.keys, a.tolist()))
            return Twist(values["v"], values["omega"], values.get("vy", 0.0))
        return self._wheels(*a.tolist())

    def keys_to_action(self) -> dict[tuple[int, ...], np.ndarray]:
        """Keys for ``gymnasium.utils.play`` (twist actions): ``w``/``s`` forward and back,
        ``a``/``d`` turn left and right, ``q``/``e`` slide left and right on a holonomic
        drive, and their pairs; no key stands still (``play``'s ``noop``)."""
        if self.kind != "twist":
            raise ValueError("a key map needs twist actions")
        axes = {"w": (0, 1.0), "s": (0, -1.0), "a": (1, 1.0), "d": (1, -1.0)}
        if "vy" in self.limits:
            axes.update({"q": (2, 1.0), "e": (2, -1.0)})
        out: dict[tuple[int, ...], np.ndarray] = {}
        keys = sorted(axes)
        for i, k1 in enumerate(keys):
            for k2 in [None, *keys[i + 1:]]:
                chord = [k for k in (k1, k2) if k is not None]
                if len({axes[k][0] for k in chord}) < len(chord):   # both on one axis (w and s)
                    continue
                action = np.zeros(len(self.scale), dtype=np.float32)
                for k in chord:
                    axis, sign = axes[k]
                    action[axis] = sign
                out[tuple(sorted(ord(k) for k in chord))] = action
        return out

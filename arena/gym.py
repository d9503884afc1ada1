"""A Gymnasium environment over any scenario: one robot is the agent, the rest keep their
controllers (extra ``gym``; importing this module registers ``arena/Scenario-v0``).

Spaces come from the scenario: the observation is a ``Dict`` with one entry per chosen
sensor, by the sensor's *reading type* (:data:`OBSERVERS`): ``Pose`` → ``Box(3)`` (x, y,
θ wrapped to [−π, π]), ``Scan``/``Range`` → ``Box(n)`` in [0, range_max] (``inf`` →
range_max), ``Bump`` → ``MultiBinary(count)``, ``Encoders`` → ``Box(wheels)``, ``GPSFix`` →
``Box(3)`` (x, y, valid), ``Heading`` → ``Box(1)``, ``IMUReading`` → ``Box(3)``,
``Objects`` → ``Box(n, 3)``. Actions are normalised to [−1, 1]: ``"twist"`` gives ``(v,
ω)`` — ``(v, ω, vy)`` on a holonomic drive — as fractions of the drive's top speeds;
``"wheels"`` gives each wheel's speed as a fraction of ``max_wheel_speed``. One env step
holds the action for ``control_period`` seconds of physics steps.

The reward is the change of the agent's game score (its team's, when scoring by team)
over the step, or ``reward(sim, robot)`` when a callable is given; ``terminated`` is true
when the game ends by an end condition or the agent's robot finishes (goal, error, out),
``truncated`` when a ``time_limit`` end condition or the scenario's ``max_time`` ends it.

>>> import gymnasium as gym, arena.gym
>>> env = gym.make("arena/Scenario-v0", scenario="worlds/games/race.yaml")
>>> obs, info = env.reset(seed=1)
>>> "pose" in obs, env.action_space.shape
(True, (2,))
>>> obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
>>> round(info["t"], 2)
0.1
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Callable, NamedTuple, Sequence

import gymnasium
import numpy as np
from gymnasium import spaces

from .config.scenario import ScenarioSpec, load_scenario, scenario_from_dict
from .controller import Twist
from .draw import hud_lines
from .errors import ConfigError
from .geometry import Pose, wrap_angle
from .sensors.objects import Objects
from .sensors.readings import Bump, Encoders, GPSFix, Heading, IMUReading, Range, Scan
from .sim import Simulation
from .view import Renderer

__all__ = ["ArenaEnv", "OBSERVERS", "make_vector_env", "ENV_ID"]

ENV_ID = "arena/Scenario-v0"
_BIG = 1e9   # bound of unbounded quantities (finite, so Box stays well-behaved)


class Observer(NamedTuple):
    """How one reading type becomes a space and an array."""

    space: Callable[[Any, Simulation], spaces.Space]
    value: Callable[[Any, Simulation], np.ndarray]


def _box(low, high) -> spaces.Box:
    return spaces.Box(np.asarray(low, dtype=np.float32), np.asarray(high, dtype=np.float32), dtype=np.float32)


def _xy_bound(sim: Simulation) -> float:
    return 2.0 * max(sim.world.size)


def _clip(values, space: spaces.Box) -> np.ndarray:
    return np.clip(np.asarray(values, dtype=np.float32), space.low, space.high)


def _ranges(reading) -> np.ndarray:
    r = np.asarray(reading.ranges, dtype=np.float64)
    return np.where(np.isfinite(r), r, reading.range_max)


def _pose_space(reading, sim):
    b = _xy_bound(sim)
    return _box([-b, -b, -math.pi], [b, b, math.pi])


def _pose_value(reading, sim):
    b = _xy_bound(sim)
    return np.clip(np.array([reading[0], reading[1], wrap_angle(reading[2])], dtype=np.float32),
                   [-b, -b, -math.pi], [b, b, math.pi]).astype(np.float32)


def _objects_space(reading, sim):
    n, b = len(reading.names), _xy_bound(sim)
    return _box(np.tile([-b, -b, -math.pi], (n, 1)), np.tile([b, b, math.pi], (n, 1)))


def _objects_value(reading, sim):
    out = np.array(reading.poses, dtype=np.float64).reshape(-1, 3)
    out[:, 2] = [wrap_angle(a) for a in out[:, 2]]
    b = _xy_bound(sim)
    return np.clip(out, [-b, -b, -math.pi], [b, b, math.pi]).astype(np.float32)


OBSERVERS: dict[type, Observer] = {
    Scan: Observer(lambda r, sim: _box(np.zeros(len(r.ranges)), np.full(len(r.ranges), r.range_max)),
                   lambda r, sim: np.clip(_ranges(r), 0.0, r.range_max).astype(np.float32)),
    Range: Observer(lambda r, sim: _box(np.zeros(len(r.ranges)), np.full(len(r.ranges), r.range_max)),
                    lambda r, sim: np.clip(_ranges(r), 0.0, r.range_max).astype(np.float32)),
    Bump: Observer(lambda r, sim: spaces.MultiBinary(len(r.pressed)),
                   lambda r, sim: np.asarray(r.pressed, dtype=np.int8)),
    Encoders: Observer(lambda r, sim: _box(np.full(len(r.ticks), -_BIG), np.full(len(r.ticks), _BIG)),
                       lambda r, sim: np.clip(np.asarray(r.ticks, dtype=np.float64), -_BIG, _BIG).astype(np.float32)),
    GPSFix: Observer(lambda r, sim: _box([-_xy_bound(sim), -_xy_bound(sim), 0], [_xy_bound(sim), _xy_bound(sim), 1]),
                     lambda r, sim: np.clip(np.nan_to_num(np.array([r.x, r.y, float(r.valid)], dtype=np.float64)),
                                            [-_xy_bound(sim), -_xy_bound(sim), 0],
                                            [_xy_bound(sim), _xy_bound(sim), 1]).astype(np.float32)),
    Heading: Observer(lambda r, sim: _box([-math.pi], [math.pi]),
                      lambda r, sim: np.array([wrap_angle(r.theta)], dtype=np.float32)),
    IMUReading: Observer(lambda r, sim: _box([-_BIG] * 3, [_BIG] * 3),
                         lambda r, sim: np.clip(np.array(r, dtype=np.float64), -_BIG, _BIG).astype(np.float32)),
    Objects: Observer(_objects_space, _objects_value),
}


def _observer_for(reading: Any) -> Observer | None:
    if isinstance(reading, Pose) or (isinstance(reading, tuple) and getattr(reading, "_fields", None) == ("x", "y", "theta")):
        return Observer(_pose_space, _pose_value)
    for kind, observer in OBSERVERS.items():
        if isinstance(reading, kind):
            return observer
    return None


def _drive_limits(drive) -> dict[str, float]:
    """Top speeds of a drive from its own inverse kinematics (any linear drive).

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


class ArenaEnv(gymnasium.Env):
    """One robot of a scenario as a Gymnasium agent.

    Args:
        scenario: a scenario file, a loaded :class:`~arena.config.ScenarioSpec`, or a mapping in
            the form of the files.
        robot: the agent's robot name (default: the first robot). Its scenario controller
            is replaced by the actions; the other robots keep theirs.
        observation: sensor names to observe (default: all the robot's sensors).
        action: ``"twist"`` (default) or ``"wheels"``.
        reward: None (the change of the agent's game score) or ``reward(sim, robot) -> float``.
        control_period: [s] simulated time per env step (default 0.1).
        overrides: ``--set``-style overrides for the scenario.
        render_mode: None or ``"rgb_array"`` (needs :mod:`arena.view`, extra ``view``).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, scenario: str | Path | ScenarioSpec | dict, robot: str | None = None,
                 observation: Sequence[str] | None = None, action: str = "twist",
                 reward: Callable[[Simulation, Any], float] | None = None, *,
                 control_period: float = 0.1, overrides: dict[str, Any] | None = None,
                 render_mode: str | None = None, render_size: tuple[int, int] = (480, 480)) -> None:
        if isinstance(scenario, ScenarioSpec):
            self._spec = scenario
        elif isinstance(scenario, dict):
            self._spec = scenario_from_dict(scenario, overrides)
        else:
            self._spec = load_scenario(scenario, overrides)
        if not self._spec.robots:
            raise ConfigError("the scenario has no robot to control", file=self._spec.file, key="robots")
        names = [r.name for r in self._spec.robots]
        self.robot_name = robot if robot is not None else names[0]
        if self.robot_name not in names:
            raise ConfigError(f"no robot named {self.robot_name!r}; the scenario has: {', '.join(names)}",
                              file=self._spec.file, key="robots")
        if action not in ("twist", "wheels"):
            raise ValueError(f"action must be 'twist' or 'wheels', got {action!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.action_kind = action
        self.reward_fn = reward
        self.render_mode = render_mode
        self.render_size = render_size
        self.sim = self._new_sim(int(self._spec.seed))
        self.n_substeps = max(1, int(round(control_period / self.sim.dt)))
        self.control_period = self.n_substeps * self.sim.dt
        agent = self.sim.robot(self.robot_name)
        sensors = {s.name: s for s in agent.sensors}
        chosen = list(observation) if observation is not None else list(sensors)
        self._observers: dict[str, Observer] = {}
        for name in chosen:
            if name not in sensors:
                raise ConfigError(f"robot {self.robot_name!r} has no sensor named {name!r} "
                                  f"(it has: {', '.join(sensors) or 'none'})", file=self._spec.file)
            observer = _observer_for(sensors[name].reading)
            if observer is None:
                raise ValueError(f"sensor {name!r}: reading type {type(sensors[name].reading).__name__} "
                                 "has no observation space (add it to arena.gym.OBSERVERS)")
            self._observers[name] = observer
        self.observation_space = spaces.Dict(
            {name: obs.space(sensors[name].reading, self.sim) for name, obs in self._observers.items()})
        drive = agent.drive
        if action == "twist":
            self._limits = _drive_limits(drive)
            self._twist_keys = ["v", "omega"] + (["vy"] if "vy" in self._limits else [])
            self._scale = np.array([self._limits[k] for k in self._twist_keys])
        else:
            self._scale = np.full(len(drive.wheel_names), drive.max_wheel_speed)
            self._wheel_command = drive.command_type
        self.action_space = spaces.Box(-1.0, 1.0, shape=(len(self._scale),), dtype=np.float32)
        self._renderer = None

    # construction -----------------------------------------------------------------------------
    def _new_sim(self, seed: int) -> Simulation:
        sim = Simulation(self._spec, seed)
        robot = sim.robot(self.robot_name)
        robot.controller = None  # the agent drives it
        return sim

    def _score(self) -> float:
        game = self.sim.sections.get("game")
        who = game.competitor_of[self.robot_name] if game is not None else self.robot_name
        return float(self.sim.scores.get(who, 0.0))

    def _observe(self) -> dict[str, np.ndarray]:
        robot = self.sim.robot(self.robot_name)
        readings = {s.name: s.reading for s in robot.sensors}
        return {name: obs.value(readings[name], self.sim) for name, obs in self._observers.items()}

    def _info(self) -> dict[str, Any]:
        robot = self.sim.robot(self.robot_name)
        info = {"t": self.sim.t, "status": robot.status, "scores": dict(self.sim.scores)}
        game = self.sim.sections.get("game")
        if game is not None and game.over:
            info.update(winner=game.winner, reason=game.reason, ranking=list(self.sim.ranking))
        return info

    def command(self, action: Any):
        """The drive command for a normalised action (clipped to [−1, 1])."""
        a = np.clip(np.asarray(action, dtype=np.float64).reshape(-1), -1.0, 1.0) * self._scale
        if self.action_kind == "twist":
            values = dict(zip(self._twist_keys, a.tolist()))
            return Twist(values["v"], values["omega"], values.get("vy", 0.0))
        return self._wheel_command(*a.tolist())

    # gymnasium API ----------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        sim_seed = seed if seed is not None else int(self.np_random.integers(0, 2**31 - 1))
        self.sim = self._new_sim(sim_seed)
        self._last_score = self._score()
        return self._observe(), self._info()

    def step(self, action: Any):
        sim = self.sim
        robot = sim.robot(self.robot_name)
        if robot.running:
            command = self.command(action)
            robot.drive.command(command)
            robot.last_command = command
        for _ in range(self.n_substeps):
            if not sim.running:
                break
            sim.step()
        if self.reward_fn is not None:
            reward = float(self.reward_fn(sim, robot))
        else:
            score = self._score()
            reward, self._last_score = score - self._last_score, score
        game = sim.sections.get("game")
        timed_out = robot.status == "timeout" or (sim.t >= sim.max_time - 1e-9)
        truncated = bool((game is not None and game.truncated) or (timed_out and not (game and game.over and not game.truncated)))
        terminated = bool(not truncated and ((game is not None and game.over) or not robot.running))
        return self._observe(), reward, terminated, truncated, self._info()

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None:
            self._renderer = _rgb_renderer(self.render_size)
        return self._renderer(self.sim)

    def close(self) -> None:
        self._renderer = None


def _rgb_renderer(size: tuple[int, int]) -> Callable[[Simulation], np.ndarray]:
    """A function drawing a Simulation, HUD included, into an ``(h, w, 3)`` uint8 array
    with :class:`arena.view.Renderer` (off-screen; no display needed; pygame: extra ``view``)."""
    state: dict[str, Any] = {}

    def render(sim: Simulation) -> np.ndarray:
        renderer = state.get("renderer")
        if renderer is None:
            renderer = state["renderer"] = Renderer(sim, size)
        elif renderer.sim is not sim:   # a reset made a new Simulation
            renderer.sim = sim
        renderer.render(hud=hud_lines(sim))
        return renderer.rgb().copy()
    return render


def make_vector_env(scenario: str | Path, num_envs: int = 2, *, asynchronous: bool = True,
                    **kwargs: Any) -> gymnasium.vector.VectorEnv:
    """``num_envs`` copies of :class:`ArenaEnv` in a Gymnasium vector env (processes when
    ``asynchronous``); same as ``gymnasium.make_vec(ENV_ID, num_envs, ...)``."""
    path = str(scenario)
    fns = [lambda: ArenaEnv(path, **kwargs) for _ in range(num_envs)]
    if asynchronous:
        return gymnasium.vector.AsyncVectorEnv(fns)
    return gymnasium.vector.SyncVectorEnv(fns)


if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="arena.gym:ArenaEnv")

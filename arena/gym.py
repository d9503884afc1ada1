"""A Gymnasium environment over any scenario: one robot is the agent, the rest keep their
controllers (extra ``gym``; importing this module registers ``arena/Scenario-v0``).

Spaces come from the scenario through :mod:`arena.spaces` (shared with the PettingZoo env,
:mod:`arena.pettingzoo`): the observation is a ``Dict`` with one entry per chosen sensor,
by the sensor's reading type (:data:`arena.spaces.OBSERVERS`); actions are normalised to
[−1, 1] (``"twist"``: ``(v, ω)``, or ``(v, ω, vy)`` on a holonomic drive, as fractions of
the drive's top speeds; ``"wheels"``: each wheel's speed as a fraction of
``max_wheel_speed``). One env step holds the action for ``control_period`` seconds of
physics steps; ``render_fps`` is ``1 / control_period``.

The reward (:mod:`arena.rewards`) is the change of the agent's game score (its team's, when
scoring by team) over the step, a preset (``progress_to_goal``, ``reach_goal``,
``collision_penalty``: the default for a scenario without a game whose robot has a goal),
or ``reward(sim, robot)``; ``terminated`` is true when the game ends by an end condition or
the agent's robot finishes (its last goal, an error, out), ``truncated`` when a
``time_limit`` end condition or the scenario's ``max_time`` ends it. ``reset(seed=s,
options={...})`` rebuilds the simulation with seed ``s`` and the episode's starts, goals
and generated world (:mod:`arena.episodes`).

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

from pathlib import Path
from typing import Any, Callable, Sequence

import gymnasium
import numpy as np

from .config.scenario import ScenarioSpec, load_scenario, scenario_from_dict
from .draw import hud_lines
from .episodes import episode_spec
from .errors import ConfigError
from .rewards import make_reward
from .sim import Simulation
from .spaces import OBSERVERS, RobotAction, RobotObservation, drive_limits
from .view import Renderer

__all__ = ["ArenaEnv", "OBSERVERS", "drive_limits", "make_vector_env", "load_spec", "rgb_renderer", "ENV_ID"]

ENV_ID = "arena/Scenario-v0"


def load_spec(scenario: str | Path | ScenarioSpec | dict, overrides: dict[str, Any] | None = None) -> ScenarioSpec:
    """A scenario for an env: a file, a loaded spec, or a mapping in the form of the files."""
    if isinstance(scenario, ScenarioSpec):
        return scenario
    if isinstance(scenario, dict):
        return scenario_from_dict(scenario, overrides)
    return load_scenario(scenario, overrides)


class RgbRendering:
    """``render()`` and ``close()`` of the Gymnasium and PettingZoo envs: an RGB frame of the
    simulation (:func:`rgb_renderer`) when ``render_mode`` is ``"rgb_array"``, else ``None``."""

    render_mode: str | None
    render_size: tuple[int, int]
    sim: Simulation
    _renderer: Callable[[Simulation], np.ndarray] | None = None

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None:
            self._renderer = rgb_renderer(self.render_size)
        return self._renderer(self.sim)

    def close(self) -> None:
        self._renderer = None


class ArenaEnv(RgbRendering, gymnasium.Env):
    """One robot of a scenario as a Gymnasium agent.

    Args:
        scenario: a scenario file, a loaded :class:`~arena.config.ScenarioSpec`, or a mapping in
            the form of the files.
        robot: the agent's robot name (default: the first robot). Its scenario controller
            is replaced by the actions; the other robots keep theirs.
        observation: sensor names to observe (default: all the robot's sensors).
        action: ``"twist"`` (default) or ``"wheels"``.
        reward: None (the game score, or progress and goals without a game), a preset
            name, a list or ``{name: weight}`` of presets, or ``reward(sim, robot) -> float``
            (:mod:`arena.rewards`).
        control_period: [s] simulated time per env step (default 0.1).
        overrides: ``--set``-style overrides for the scenario.
        render_mode: None or ``"rgb_array"`` (needs :mod:`arena.view`, extra ``view``).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, scenario: str | Path | ScenarioSpec | dict, robot: str | None = None,
                 observation: Sequence[str] | None = None, action: str = "twist",
                 reward: Any = None, *, control_period: float = 0.1, overrides: dict[str, Any] | None = None,
                 render_mode: str | None = None, render_size: tuple[int, int] = (480, 480)) -> None:
        self._spec = load_spec(scenario, overrides)
        if not self._spec.robots:
            raise ConfigError("the scenario has no robot to control", file=self._spec.file, key="robots")
        names = [r.name for r in self._spec.robots]
        self.robot_name = robot if robot is not None else names[0]
        if self.robot_name not in names:
            raise ConfigError(f"no robot named {self.robot_name!r}; the scenario has: {', '.join(names)}",
                              file=self._spec.file, key="robots")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self.render_size = render_size
        self._reward_spec = reward
        self.sim = self._new_sim(self._spec, int(self._spec.seed))
        self.n_substeps = max(1, int(round(control_period / self.sim.dt)))
        self.control_period = self.n_substeps * self.sim.dt
        self.metadata = {**type(self).metadata, "render_fps": 1.0 / self.control_period}
        self._observe = RobotObservation(self.sim, self.robot_name, observation, file=self._spec.file)
        self.observation_space = self._observe.space
        self._action = RobotAction(self.sim.robot(self.robot_name).drive, action)
        self.action_kind = action
        self.action_space = self._action.space
        self._reward = make_reward(reward, self.sim, self.sim.robot(self.robot_name))
        self._reward.reset(self.sim, self.sim.robot(self.robot_name))
        self._renderer = None

    # construction -----------------------------------------------------------------------------
    def _new_sim(self, spec: ScenarioSpec, seed: int) -> Simulation:
        sim = Simulation(spec, seed)
        robot = sim.robot(self.robot_name)
        robot.controller = None  # the agent drives it
        return sim

    def _info(self) -> dict[str, Any]:
        robot = self.sim.robot(self.robot_name)
        info = {"t": self.sim.t, "status": robot.status, "scores": dict(self.sim.scores)}
        game = self.sim.sections.get("game")
        if game is not None and game.over:
            info.update(winner=game.winner, reason=game.reason, ranking=list(self.sim.ranking))
        return info

    def command(self, action: Any):
        """The drive command for a normalised action (clipped to [−1, 1])."""
        return self._action.command(action)

    def get_keys_to_action(self) -> dict[tuple[int, ...], np.ndarray]:
        """The key map of ``gymnasium.utils.play.play(env, noop=np.zeros(...))``: ``w``/``s``
        drive forward and back, ``a``/``d`` turn, ``q``/``e`` slide on a holonomic drive."""
        return self._action.keys_to_action()

    # gymnasium API ----------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """A new episode with seed ``seed`` (or one drawn from the env's generator) and
        ``options`` (:func:`arena.episodes.episode_spec`: ``pose``, ``goal``, ``goals``,
        ``robots``, ``generate``)."""
        super().reset(seed=seed)
        sim_seed = seed if seed is not None else int(self.np_random.integers(0, 2**31 - 1))
        self.sim = self._new_sim(episode_spec(self._spec, options, robot=self.robot_name, seed=sim_seed), sim_seed)
        robot = self.sim.robot(self.robot_name)
        self._reward = make_reward(self._reward_spec, self.sim, robot)
        self._reward.reset(self.sim, robot)
        return self._observe(self.sim), self._info()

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
        reward = self._reward(sim, robot)
        game = sim.sections.get("game")
        timed_out = robot.status == "timeout" or (sim.t >= sim.max_time - 1e-9)
        truncated = bool((game is not None and game.truncated) or (timed_out and not (game and game.over and not game.truncated)))
        terminated = bool(not truncated and ((game is not None and game.over) or not robot.running))
        return self._observe(sim), reward, terminated, truncated, self._info()


def rgb_renderer(size: tuple[int, int]) -> Callable[[Simulation], np.ndarray]:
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

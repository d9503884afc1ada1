"""PettingZoo environments over any scenario with several robots (extra ``marl``).

:class:`ArenaParallelEnv` is a ``pettingzoo.ParallelEnv``: each robot is an agent (or each
team, ``agents="teams"``), named as in the scenario; robots that are not agents keep their
controllers. Each agent's observation and action come from its robot's sensors and drive
exactly as in the Gymnasium env (:mod:`arena.spaces`: a ``Dict`` of the sensors' arrays; a
``Box`` in [−1, 1] of twist or wheel fractions); a team agent observes and acts with a
``Dict`` keyed by its robots' names. Rewards (:mod:`arena.rewards`) are the change of the
agent's game score (a team's counted once), a preset, or a function ``reward(sim, robot)``
per robot (summed over a team). An agent is *terminated* when its robots have finished
(eliminated, out of the arena, at their last goal, in error) or the match ends by an end
condition, *truncated* at a ``time_limit`` or the scenario's ``max_time``, and leaves
``agents`` after the step that says so. ``reset(seed, options)`` seeds and varies episodes as
the Gymnasium env does (:mod:`arena.episodes`); ``render()`` gives an ``rgb_array``.

:func:`aec_env` is the same environment in PettingZoo's turn-by-turn (AEC) form, through
PettingZoo's own ``parallel_to_aec`` conversion.

>>> env = ArenaParallelEnv("worlds/games/sumo.yaml")
>>> obs, infos = env.reset(seed=1)
>>> env.agents, env.action_space("east").shape
(['east', 'west'], (2,))
>>> obs, rewards, terminated, truncated, infos = env.step({a: env.action_space(a).sample() for a in env.agents})
>>> round(infos["east"]["t"], 2), rewards
(0.1, {'east': 0.0, 'west': 0.0})
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from pettingzoo import ParallelEnv
from pettingzoo.utils.conversions import parallel_to_aec

from .config.scenario import ScenarioSpec
from .episodes import episode_spec
from .errors import ConfigError
from .gym import RgbRendering, load_spec
from .rewards import Reward, make_reward
from .sim import Simulation
from .spaces import RobotAction, RobotObservation

__all__ = ["ArenaParallelEnv", "aec_env", "parallel_env"]


class _Agent:
    """One agent: its robots, their observations and actions, its reward."""

    def __init__(self, name: str, robots: list[str], team: bool) -> None:
        self.name = name
        self.robots = robots
        self.team = team
        self.observations: dict[str, RobotObservation] = {}
        self.actions: dict[str, RobotAction] = {}
        self.rewards: dict[str, Reward] = {}
        self.team_score: Reward | None = None
        self.observation_space: spaces.Space | None = None
        self.action_space: spaces.Space | None = None


class ArenaParallelEnv(RgbRendering, ParallelEnv):
    """Robots of a scenario as PettingZoo agents, all stepping at once.

    Args:
        scenario: a scenario file, a loaded :class:`~arena.config.ScenarioSpec`, or a mapping in
            the form of the files.
        agents: robot names to make agents (default: every robot), or ``"teams"``: one agent
            per team (robots without a team are agents alone).
        observation: sensor names every robot observes (default: all of each robot's), or
            ``{robot: [names]}``.
        action: ``"twist"`` (default) or ``"wheels"``.
        reward: as :class:`arena.gym.ArenaEnv`'s (None, a preset, presets, or a function
            ``reward(sim, robot)``), or ``{agent: that}``.
        control_period: [s] simulated time per env step (default 0.1); ``render_fps`` is its inverse.
        overrides: ``--set``-style overrides for the scenario.
        render_mode: None or ``"rgb_array"``.
    """

    metadata = {"render_modes": ["rgb_array"], "name": "arena_v0", "render_fps": 10, "is_parallelizable": True}

    def __init__(self, scenario: str | Path | ScenarioSpec | dict, agents: Sequence[str] | str | None = None,
                 observation: Sequence[str] | Mapping[str, Sequence[str]] | None = None, action: str = "twist",
                 reward: Any = None, *, control_period: float = 0.1, overrides: dict[str, Any] | None = None,
                 render_mode: str | None = None, render_size: tuple[int, int] = (480, 480)) -> None:
        self._spec = load_spec(scenario, overrides)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self.render_size = render_size
        self._agents = self._make_agents(agents)
        self.possible_agents = [a.name for a in self._agents]
        self._by_name = {a.name: a for a in self._agents}
        self._reward_spec = reward
        self.sim = self._new_sim(self._spec, int(self._spec.seed))
        self.n_substeps = max(1, int(round(control_period / self.sim.dt)))
        self.control_period = self.n_substeps * self.sim.dt
        self.metadata = {**type(self).metadata, "render_fps": 1.0 / self.control_period}
        for agent in self._agents:
            for robot in agent.robots:
                chosen = observation.get(robot) if isinstance(observation, Mapping) else observation
                agent.observations[robot] = RobotObservation(self.sim, robot, chosen, file=self._spec.file)
                agent.actions[robot] = RobotAction(self.sim.robot(robot).drive, action)
            if agent.team:
                agent.observation_space = spaces.Dict({r: o.space for r, o in agent.observations.items()})
                agent.action_space = spaces.Dict({r: a.space for r, a in agent.actions.items()})
            else:
                (robot,) = agent.robots
                agent.observation_space = agent.observations[robot].space
                agent.action_space = agent.actions[robot].space
        self.observation_spaces = {a.name: a.observation_space for a in self._agents}
        self.action_spaces = {a.name: a.action_space for a in self._agents}
        self._np_random, _ = seeding.np_random(None)
        self.agents: list[str] = []
        self._start_episode()
        self._renderer: Callable[[Simulation], np.ndarray] | None = None

    # construction -----------------------------------------------------------------------------
    def _make_agents(self, agents: Sequence[str] | str | None) -> list[_Agent]:
        robots = [(r.name, r.team) for r in self._spec.robots]
        names = [n for n, _ in robots]
        if not robots:
            raise ConfigError("the scenario has no robot to be an agent", file=self._spec.file, key="robots")
        if agents == "teams":
            out: dict[str, _Agent] = {}
            for name, team in robots:
                key = team if team is not None else name
                out.setdefault(key, _Agent(key, [], team is not None)).robots.append(name)
            return list(out.values())
        chosen = list(names) if agents is None else list(agents)
        for name in chosen:
            if name not in names:
                raise ConfigError(f"no robot named {name!r}; the scenario has: {', '.join(names)}",
                                  file=self._spec.file, key="robots")
        return [_Agent(name, [name], False) for name in chosen]

    def _new_sim(self, spec: ScenarioSpec, seed: int) -> Simulation:
        sim = Simulation(spec, seed)
        for agent in self._agents:
            for robot in agent.robots:
                sim.robot(robot).controller = None   # the agent drives it
        return sim

    def _start_episode(self) -> None:
        """Rewards reset for the new simulation; every agent live."""
        per_agent = isinstance(self._reward_spec, Mapping) and bool(self._reward_spec) and (
            set(self._reward_spec) <= set(self.possible_agents))
        for agent in self._agents:
            spec = self._reward_spec.get(agent.name) if per_agent else self._reward_spec
            first = self.sim.robot(agent.robots[0])
            base = make_reward(spec, self.sim, first)
            if agent.team and base.fn is None and "score" in base.weights:
                # the team's score counts once; the other presets per robot
                agent.team_score = Reward({"score": base.weights["score"]})
                agent.team_score.reset(self.sim, first)
                weights = {k: w for k, w in base.weights.items() if k != "score"}
                agent.rewards = {r: Reward(weights) for r in agent.robots}
            else:
                agent.team_score = None
                agent.rewards = {r: make_reward(spec, self.sim, self.sim.robot(r)) for r in agent.robots}
            for robot, reward in agent.rewards.items():
                reward.reset(self.sim, self.sim.robot(robot))
        self.agents = list(self.possible_agents)

    # spaces -----------------------------------------------------------------------------------
    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent: str) -> spaces.Space:
        return self._by_name[agent].observation_space

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent: str) -> spaces.Space:
        return self._by_name[agent].action_space

    # one agent --------------------------------------------------------------------------------
    def _observe(self, agent: _Agent) -> Any:
        if agent.team:
            return {r: o(self.sim) for r, o in agent.observations.items()}
        return agent.observations[agent.robots[0]](self.sim)

    def _reward(self, agent: _Agent) -> float:
        total = sum(reward(self.sim, self.sim.robot(r)) for r, reward in agent.rewards.items())
        if agent.team_score is not None:
            total += agent.team_score(self.sim, self.sim.robot(agent.robots[0]))
        return float(total)

    def _info(self, agent: _Agent) -> dict[str, Any]:
        sim = self.sim
        info: dict[str, Any] = {"t": sim.t, "scores": dict(sim.scores)}
        if agent.team:
            info["status"] = {r: sim.robot(r).status for r in agent.robots}
        else:
            info["status"] = sim.robot(agent.robots[0]).status
        game = sim.sections.get("game")
        if game is not None and game.over:
            info.update(winner=game.winner, reason=game.reason, ranking=list(sim.ranking))
        return info

    def _command(self, agent: _Agent, action: Any) -> None:
        for robot in agent.robots:
            r = self.sim.robot(robot)
            if not r.running:
                continue
            command = agent.actions[robot].command(action[robot] if agent.team else action)
            r.drive.command(command)
            r.last_command = command

    # pettingzoo API ---------------------------------------------------------------------------
    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None):
        """A new episode with seed ``seed`` (or one drawn from the env's generator) and
        ``options`` (:func:`arena.episodes.episode_spec`: ``robots: {name: {pose, goal,
        goals}}``, ``generate``)."""
        if seed is not None:
            self._np_random, _ = seeding.np_random(seed)
        sim_seed = seed if seed is not None else int(self._np_random.integers(0, 2**31 - 1))
        own = self.possible_agents[0] if len(self._agents) == 1 and not self._agents[0].team else None
        self.sim = self._new_sim(episode_spec(self._spec, options, robot=own, seed=sim_seed), sim_seed)
        self._start_episode()
        observations = {a: self._observe(self._by_name[a]) for a in self.agents}
        return observations, {a: self._info(self._by_name[a]) for a in self.agents}

    def step(self, actions: dict[str, Any]):
        sim = self.sim
        for name, action in actions.items():
            if name in self.agents:
                self._command(self._by_name[name], action)
        for _ in range(self.n_substeps):
            if not sim.running:
                break
            sim.step()
        game = sim.sections.get("game")
        over = game is not None and game.over
        ended_by_time = (game is not None and game.truncated) or (
            not over and sim.t >= sim.max_time - 1e-9)
        observations, rewards, terminated, truncated, infos = {}, {}, {}, {}, {}
        for name in self.agents:
            agent = self._by_name[name]
            observations[name] = self._observe(agent)
            rewards[name] = self._reward(agent)
            done = not any(sim.robot(r).running for r in agent.robots)
            statuses = {sim.robot(r).status for r in agent.robots}
            truncated[name] = bool(ended_by_time or (done and statuses == {"timeout"}))
            terminated[name] = bool(not truncated[name] and (over or done or not sim.running))
            infos[name] = self._info(agent)
        self.agents = [a for a in self.agents if not (terminated[a] or truncated[a])]
        return observations, rewards, terminated, truncated, infos

    def state(self) -> np.ndarray:
        """Every robot's pose ``(x, y, θ)``, in scenario order: ``(n_robots, 3)``."""
        return np.array([r.pose for r in self.sim.robots], dtype=np.float32)


def parallel_env(scenario: str | Path | ScenarioSpec | dict, **kwargs: Any) -> ArenaParallelEnv:
    """:class:`ArenaParallelEnv` (PettingZoo's naming: ``module.parallel_env(...)``)."""
    return ArenaParallelEnv(scenario, **kwargs)


def aec_env(scenario: str | Path | ScenarioSpec | dict, **kwargs: Any):
    """The env in PettingZoo's turn-by-turn (AEC) form: ``parallel_to_aec`` of :class:`ArenaParallelEnv`."""
    return parallel_to_aec(ArenaParallelEnv(scenario, **kwargs))

"""Rewards for the Gymnasium and PettingZoo envs: the game's score, presets, or your function.

A reward is asked once per env step for one robot. Presets (each per robot, summed with
weights when several are named):

- ``score``: the change of the robot's game score over the step (its team's when the game
  scores teams); 0 without a game.
- ``progress_to_goal``: how much nearer the robot's current goal got over the step [m]
  (negative when it moved away); a goal reached mid-step counts up to that goal.
- ``reach_goal``: +1 for each goal reached during the step (every goal of ``goals:``).
- ``collision_penalty``: −1 for each contact the robot began during the step.

``reward=None`` is ``score`` when the scenario has a game, else ``progress_to_goal`` +
``reach_goal`` when the robot has a goal, else 0. A name, a list of names, a mapping of
names to weights, or a function ``reward(sim, robot) -> float`` may be given instead.

>>> make_reward({"progress_to_goal": 1.0, "collision_penalty": 0.5}).weights
{'progress_to_goal': 1.0, 'collision_penalty': 0.5}
"""

from __future__ import annotations

import math
from typing import Any, Callable, Mapping, Sequence

__all__ = ["PRESETS", "Reward", "make_reward"]

PRESETS = ("score", "progress_to_goal", "reach_goal", "collision_penalty")


def game_score(sim: Any, robot: Any) -> float:
    """The score of ``robot``'s competitor (itself, or its team) in ``sim``'s game."""
    game = sim.sections.get("game")
    who = game.competitor_of[robot.name] if game is not None else robot.name
    return float(sim.scores.get(who, 0.0))


def _goals_reached(robot: Any) -> int:
    return sum(t is not None for t in robot.goal_times)


def _distance(robot: Any, goal: tuple[float, float] | None) -> float | None:
    if goal is None:
        return None
    x, y, _ = robot.pose
    return math.hypot(goal[0] - x, goal[1] - y)


class Reward:
    """A weighted sum of presets for one robot; :meth:`reset` at the start of an episode,
    then one call per env step. ``fn``, when given, replaces the presets."""

    def __init__(self, weights: Mapping[str, float] | None = None,
                 fn: Callable[[Any, Any], float] | None = None) -> None:
        self.weights = dict(weights or {})
        unknown = [k for k in self.weights if k not in PRESETS]
        if unknown:
            raise ValueError(f"unknown reward preset {unknown[0]!r}; presets: {', '.join(PRESETS)}")
        self.fn = fn

    def reset(self, sim: Any, robot: Any) -> None:
        self._score = game_score(sim, robot)
        self._goal = robot.goal
        self._dist = _distance(robot, robot.goal)
        self._reached = _goals_reached(robot)
        self._collisions = robot.collisions

    def __call__(self, sim: Any, robot: Any) -> float:
        if self.fn is not None:
            return float(self.fn(sim, robot))
        terms = {}
        score = game_score(sim, robot)
        terms["score"], self._score = score - self._score, score
        reached = _goals_reached(robot)
        if self._goal is not None:
            # to the goal the step began with (reached mid-step: all the way to it)
            after = 0.0 if reached > self._reached else _distance(robot, self._goal)
            terms["progress_to_goal"] = self._dist - after
        else:
            terms["progress_to_goal"] = 0.0
        terms["reach_goal"], self._reached = float(reached - self._reached), reached
        terms["collision_penalty"], self._collisions = -float(robot.collisions - self._collisions), robot.collisions
        self._goal, self._dist = robot.goal, _distance(robot, robot.goal)
        return float(sum(w * terms[k] for k, w in self.weights.items()))


def make_reward(spec: Any, sim: Any = None, robot: Any = None) -> Reward:
    """A :class:`Reward` from ``spec``: None (the default for ``sim`` and ``robot``, see the
    module docstring), a preset name, a list of names, ``{name: weight}``, or a function."""
    if callable(spec):
        return Reward(fn=spec)
    if spec is None:
        if sim is not None and sim.sections.get("game") is not None:
            return Reward({"score": 1.0})
        if robot is not None and robot.goals:
            return Reward({"progress_to_goal": 1.0, "reach_goal": 1.0})
        return Reward({})
    if isinstance(spec, str):
        return Reward({spec: 1.0})
    if isinstance(spec, Mapping):
        return Reward({str(k): float(v) for k, v in spec.items()})
    if isinstance(spec, Sequence):
        return Reward({str(k): 1.0 for k in spec})
    raise TypeError(f"reward must be None, a preset name, a list, a mapping or a function, not {type(spec).__name__}")

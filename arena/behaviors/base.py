"""The :class:`Behavior` base class and the :class:`MotionView` behaviours decide from.

A behaviour moves one *agent* — an obstacle or a robot — without a controller file: at its
rate it chooses a velocity in the world frame (``velocity``, m/s). An obstacle with a
behaviour is a kinematic body that the physics moves at exactly that velocity (it pushes
what it hits and nothing pushes it); a robot with a behaviour drives towards that velocity
through its own drive (:func:`arena.behaviors.movers.twist_towards`).

Behaviours of one ``group`` decide together (:meth:`Behavior.decide_all`): the ORCA crowd
solves every agent's velocity in one vectorised pass; the others decide one by one
(:meth:`Behavior.decide`). Each behaviour has its own seeded random generator.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar, Mapping, Sequence

import numpy as np

__all__ = ["Agent", "MotionView", "Behavior", "toward"]


@dataclass
class Agent:
    """What a behaviour knows of the agent it moves (fixed for the run).

    Attributes:
        name: the obstacle's or the robot's name.
        kind: ``"obstacle"`` or ``"robot"``.
        slot: the agent's row in the :class:`MotionView` arrays.
        radius: [m] the bounding radius about its centre.
        start: ``(x, y)`` of its centre at the start.
        robot: the robot's index in the simulation (-1 for an obstacle).
    """

    name: str
    kind: str
    slot: int
    radius: float
    start: tuple[float, float]
    robot: int = -1


@dataclass
class MotionView:
    """The moving world at one decision: every agent and every robot, as arrays.

    Attributes:
        t: [s] simulated time.
        dt: [s] the physics step.
        positions, velocities: ``(A, 2)`` each agent's centre and velocity (``slot`` order).
        radii: ``(A,)`` the agents' bounding radii.
        robot_positions, robot_velocities: ``(R, 2)`` every robot's centre and velocity.
        robot_headings, robot_radii: ``(R,)``.
        robot_names: the robots' names (index order).
        agent_names: the agents' names (``slot`` order).
        agent_robot: ``(A,)`` the robot index of each agent that is a robot, else -1.
        segments: ``(S, 4)`` the static map's segments; ``circles``: ``(C, 3)`` its circles.
        world_size: ``(w, h)`` [m]; world_origin: its lower-left corner.
    """

    t: float
    dt: float
    positions: np.ndarray
    velocities: np.ndarray
    radii: np.ndarray
    robot_positions: np.ndarray
    robot_velocities: np.ndarray
    robot_headings: np.ndarray
    robot_radii: np.ndarray
    robot_names: tuple[str, ...]
    agent_names: tuple[str, ...]
    agent_robot: np.ndarray
    segments: np.ndarray
    circles: np.ndarray
    world_size: tuple[float, float]
    world_origin: tuple[float, float] = (0.0, 0.0)

    def position_of(self, name: str) -> tuple[float, float] | None:
        """The centre of the robot or agent called ``name`` (robots first), or None."""
        if name in self.robot_names:
            x, y = self.robot_positions[self.robot_names.index(name)]
            return float(x), float(y)
        if name in self.agent_names:
            x, y = self.positions[self.agent_names.index(name)]
            return float(x), float(y)
        return None


def toward(position: Sequence[float], target: Sequence[float], speed: float, period: float) -> tuple[float, float]:
    """The velocity that goes from ``position`` to ``target`` at ``speed``, arriving exactly
    (not overshooting) when the target is less than one ``period`` away.

    >>> [round(v, 9) for v in toward((0.0, 0.0), (3.0, 4.0), 1.0, 0.1)]
    [0.6, 0.8]
    >>> [round(v, 9) for v in toward((0.0, 0.0), (0.03, 0.04), 1.0, 0.1)]   # 0.05 m away: there in one period
    [0.3, 0.4]
    """
    dx, dy = target[0] - position[0], target[1] - position[1]
    d = math.hypot(dx, dy)
    if d == 0.0:
        return (0.0, 0.0)
    v = min(speed, d / period)
    return (v * dx / d, v * dy / d)


class Behavior:
    """Base of every behaviour; a subclass registers with ``@BEHAVIORS.register(name, schema)``.

    Args:
        params: the validated keys of the ``behavior:`` mapping (``rate``, ``speed``, ...).
        agent: the agent it moves.
        rng: its own seeded random generator.

    A subclass implements :meth:`decide`, or :meth:`decide_all` for a whole group at once.
    The simulation calls the group every ``period`` seconds (the ``rate`` key; default
    every physics step) and moves the agent at ``velocity`` until the next decision.
    """

    type_name: ClassVar[str] = "behavior"
    #: behaviours of one group decide together (default: each type is its own group)
    group: ClassVar[str | None] = None

    def __init__(self, params: Mapping[str, Any], agent: Agent, rng: np.random.Generator) -> None:
        self.params = params
        self.agent = agent
        self.rng = rng
        self.speed: float = float(params.get("speed", 0.5))
        self.rate: float | None = params.get("rate")
        self.period_steps = 1
        self.period = 0.0
        #: [m] how near a point counts as on it: an obstacle lands on its points exactly; a
        #: robot, driven through its drive, within the behaviour's ``tolerance``
        self.arrive = 1e-6 if agent.kind == "obstacle" else float(params.get("tolerance", 0.05))
        #: the velocity chosen at the last decision, world frame [m/s]
        self.velocity: tuple[float, float] = (0.0, 0.0)

    @classmethod
    def group_key(cls) -> str:
        return cls.group or cls.type_name

    @classmethod
    def check(cls, spec: Any, where: Any, scenario: Any) -> None:
        """Check the behaviour against the whole scenario at load time (``where``: the
        :class:`~arena.config.specs.Source` to name in an error); default nothing."""

    def attach(self, dt: float) -> None:
        """Set the decision period from the ``rate`` and the physics step ``dt``."""
        self.period_steps = 1 if self.rate is None else max(1, int(round(1.0 / (self.rate * dt))))
        self.period = self.period_steps * dt

    def decide(self, view: MotionView) -> tuple[float, float]:
        """This agent's new velocity (world frame, m/s)."""
        raise NotImplementedError

    @classmethod
    def decide_all(cls, members: Sequence["Behavior"], view: MotionView) -> None:
        """Set ``velocity`` of every member of a group (default: each :meth:`decide`)."""
        for member in members:
            member.velocity = member.decide(view)

    def here(self, view: MotionView) -> tuple[float, float]:
        """The agent's centre in ``view``."""
        x, y = view.positions[self.agent.slot]
        return float(x), float(y)

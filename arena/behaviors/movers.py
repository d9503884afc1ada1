"""The agents of one simulation that behaviours move, and how they move.

The simulation builds one :class:`Movers` when some obstacle or robot has a ``behavior:``
and calls :meth:`Movers.step` at the start of every step, before the controllers: each
group of behaviours due that step decides together from one :class:`~arena.behaviors.base.MotionView`,
then every moving obstacle's kinematic body gets its behaviour's velocity (the physics moves
it exactly so, pushing what it meets), and every robot
with a behaviour gets the drive command that steers towards its velocity
(:func:`twist_towards`), through a :class:`BehaviorController`.

Random streams: a robot's behaviour draws from the robot's controller stream; moving
obstacles from streams spawned from the run's seed apart from the robots', so adding a
moving obstacle changes no robot's noise.
"""

from __future__ import annotations

import math
from collections import defaultdict
from typing import Any, Sequence

import numpy as np

from ..config.registry import BEHAVIORS
from ..controller import Controller, Twist
from ..geometry import wrap_angle
from .base import Agent, Behavior, MotionView

try:  # pymunk's cffi body accessors (the same values as Body.position/.velocity, cheaper)
    from pymunk._chipmunk_cffi import lib as _cp
    _get_pos, _get_vel, _set_vel = _cp.cpBodyGetPosition, _cp.cpBodyGetVelocity, _cp.cpBodySetVelocity
except (ImportError, AttributeError):  # pragma: no cover - another pymunk layout
    _cp = None

__all__ = ["Movers", "BehaviorController", "twist_towards", "OBSTACLE_STREAM"]

#: the spawn key of the moving obstacles' random streams under the run's seed (robots use 0..n-1)
OBSTACLE_STREAM = 2**31 - 1
#: [rad/s per rad] how fast a robot with a behaviour turns towards its velocity
TURN_GAIN = 3.0


def twist_towards(velocity: tuple[float, float], pose: tuple[float, float, float], motion: str) -> Twist:
    """The body twist that drives a robot at ``pose`` towards the world ``velocity``.

    A holonomic drive slides at the velocity without turning; a differential drive turns
    towards it (yaw rate ``TURN_GAIN`` × heading error) while driving at its projection on
    the heading; a car keeps rolling (at least a quarter of the speed) so that it can turn.

    >>> twist_towards((1.0, 0.0), (0.0, 0.0, math.pi / 2), "holonomic")   # sideways to the right
    Twist(v=6.123233995736766e-17, omega=0.0, vy=-1.0)
    >>> twist_towards((0.0, 0.0), (0.0, 0.0, 0.0), "differential")
    Twist(v=0.0, omega=0.0, vy=0.0)
    """
    vx, vy = velocity
    speed = math.hypot(vx, vy)
    x, y, th = pose
    if speed == 0.0:
        return Twist(0.0, 0.0)
    c, s = math.cos(th), math.sin(th)
    if motion == "holonomic":
        return Twist(c * vx + s * vy, 0.0, -s * vx + c * vy)
    error = wrap_angle(math.atan2(vy, vx) - th)
    floor = 0.25 if motion == "car" else 0.0
    return Twist(speed * max(floor, math.cos(error)), TURN_GAIN * error)


class BehaviorController(Controller):
    """The controller of a robot with a behaviour: it returns the twist :class:`Movers`
    computed for this step."""

    def __init__(self) -> None:
        self.twist = Twist(0.0, 0.0)

    def step(self, obs):
        return self.twist


def _radius(shape: Any) -> float:
    """The bounding radius of a shape about its centre."""
    (cx, cy), local = shape.centred()
    return float(local.bounding_radius)


class Movers:
    """Every agent with a behaviour in a simulation (build with :meth:`of`).

    Attributes:
        agents: :class:`~arena.behaviors.base.Agent` per agent: moving obstacles in file
            order, then robots with a behaviour in file order.
        behaviors: the behaviour of each agent (same order).
        controllers: robot index -> its :class:`BehaviorController`.
    """

    def __init__(self, world: Any, robots: Sequence[Any], seed: int, dt: float,
                 robot_rngs: dict[int, np.random.Generator]) -> None:
        self.world = world
        self.robots = list(robots)
        self.dt = dt
        self.agents: list[Agent] = []
        self.behaviors: list[Behavior] = []
        self.bodies: list[Any] = []         # each obstacle agent's body (None for a robot)
        streams = np.random.SeedSequence(seed, spawn_key=(OBSTACLE_STREAM,)).spawn(len(world.moving))
        for moving, stream in zip(world.moving, streams):
            spec = moving.spec.behavior
            (cx, cy), _ = moving.spec.shape.centred()
            agent = Agent(moving.name, "obstacle", len(self.agents), _radius(moving.spec.shape), (cx, cy))
            self._add(agent, spec, np.random.default_rng(stream), moving.body)
        self.controllers: dict[int, BehaviorController] = {}
        for robot in self.robots:
            spec = robot.spec.behavior
            if spec is None:
                continue
            agent = Agent(robot.name, "robot", len(self.agents), float(robot.radius),
                          (robot.start.x, robot.start.y), robot.index)
            self._add(agent, spec, robot_rngs[robot.index], None)
            self.controllers[robot.index] = BehaviorController()
        groups: dict[tuple[str, int], list[Behavior]] = defaultdict(list)
        for b in self.behaviors:
            groups[(type(b).group_key(), b.period_steps)].append(b)
        self.groups = list(groups.items())
        self.agent_robot = np.array([a.robot for a in self.agents], dtype=np.int64)
        self.radii = np.array([a.radius for a in self.agents], dtype=np.float64)
        self.robot_radii = np.array([float(r.radius) for r in self.robots], dtype=np.float64)
        self._obstacle_rows = [(i, body) for i, body in enumerate(self.bodies) if body is not None]
        self._robot_rows = [(i, a.robot) for i, a in enumerate(self.agents) if a.robot >= 0]
        self._robot_names = tuple(r.name for r in self.robots)
        self._agent_names = tuple(a.name for a in self.agents)

    def _add(self, agent: Agent, spec: Any, rng: np.random.Generator, body: Any) -> None:
        behavior = BEHAVIORS.get(spec.type)(spec, agent, rng)
        behavior.attach(self.dt)
        self.agents.append(agent)
        self.behaviors.append(behavior)
        self.bodies.append(body)

    @classmethod
    def of(cls, world: Any, robots: Sequence[Any], seed: int, dt: float,
           robot_rngs: dict[int, np.random.Generator]) -> "Movers | None":
        """The movers of a simulation, or None when nothing has a behaviour."""
        if not world.moving and not any(r.spec.behavior is not None for r in robots):
            return None
        return cls(world, robots, seed, dt, robot_rngs)

    # the state behaviours see ---------------------------------------------------------------
    def _state(self, body: Any) -> tuple[float, float, float, float]:
        if _cp is not None:
            p, v = _get_pos(body._body), _get_vel(body._body)
            return (p.x, p.y, v.x, v.y)
        (x, y), (vx, vy) = body.position, body.velocity
        return (x, y, vx, vy)

    def view(self, t: float) -> MotionView:
        """The moving world now, for the behaviours (one read of every body)."""
        robots = np.array([(*robot.pose, *self._state(robot.body)[2:]) for robot in self.robots],
                          dtype=np.float64).reshape(-1, 5)
        agents = np.zeros((len(self.agents), 4))
        if self._obstacle_rows:
            rows = [i for i, _ in self._obstacle_rows]
            agents[rows] = np.array([self._state(body) for _, body in self._obstacle_rows], dtype=np.float64)
        for i, r in self._robot_rows:
            agents[i] = (robots[r, 0], robots[r, 1], robots[r, 3], robots[r, 4])
        world = self.world
        return MotionView(t, self.dt, agents[:, 0:2], agents[:, 2:4], self.radii, robots[:, 0:2], robots[:, 3:5],
                          robots[:, 2], self.robot_radii, self._robot_names, self._agent_names,
                          self.agent_robot, world.static_segments, world.static_circles, world.size,
                          world.origin)

    # one step -------------------------------------------------------------------------------
    def step(self, steps: int, t: float) -> None:
        """Let the groups due at step ``steps`` decide, then drive every agent."""
        view = None
        for (_, period), members in self.groups:
            if steps % period == 0:
                if view is None:
                    view = self.view(t)
                type(members[0]).decide_all(members, view)
        if view is not None:   # velocities change only at decisions
            behaviors = self.behaviors
            for i, body in self._obstacle_rows:
                if _cp is not None:
                    _set_vel(body._body, behaviors[i].velocity)
                else:
                    body.velocity = behaviors[i].velocity
        for i, r in self._robot_rows:
            robot = self.robots[r]
            if robot.status == "running":
                self.controllers[r].twist = twist_towards(behaviors[i].velocity, robot.pose, robot.drive.motion)

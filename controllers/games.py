"""Controllers for the example games in ``worlds/games/`` (race, puck collection, sumo).

What each one senses is part of its contract (DESIGN §5):

- :class:`Racer`: its pose (``pose`` sensor) and the static map it is given at reset
  (``RobotInfo.world_map``), on which it plans by the wave-front (McGough §4.6); it does
  not sense the other racers.
- :class:`WaypointRacer`: its pose only; it follows a hand-written route.
- :class:`Pusher`: its pose and the ground truth of the game-provided ``objects`` sensor
  (exact puck positions, :mod:`arena.sensors.objects`) — an overhead camera, not a
  physical sensor of the robot.
- :class:`Sweeper`: its pose only; it ploughs fixed lanes towards its home.
- :class:`SumoCharger` and :class:`SumoDodger`: their pose and the ``objects`` sensor's
  exact pose of the opponent.

All steer with the same heading P law as :mod:`controllers.goto_pid` (McGough §10.1):
ω = k·e with e the wrapped heading error, v = speed·max(0, cos e).

>>> twist = steer_to((0.0, 0.0, 0.0), (1.0, 0.0), speed=0.5)
>>> round(twist.v, 3), round(twist.omega, 3)
(0.5, 0.0)
"""

from __future__ import annotations

import math
from collections import deque
from typing import Sequence

import numpy as np

import arena
from arena.config.schema import Number
from arena.errors import ControllerError
from arena.geometry import wrap_angle

__all__ = ["steer_to", "wavefront", "Racer", "WaypointRacer", "Pusher", "Sweeper", "SumoCharger",
           "SumoDodger"]


def steer_to(pose: Sequence[float], target: Sequence[float], speed: float, k: float = 3.0,
             reverse_ok: bool = False) -> arena.Twist:
    """A twist that heads for ``target``: ω = k·e, v = speed·max(0, cos e) (McGough §10.1)."""
    x, y, th = pose
    error = wrap_angle(math.atan2(target[1] - y, target[0] - x) - th)
    if reverse_ok and abs(error) > math.pi / 2:
        back = wrap_angle(error - math.pi)
        return arena.Twist(-speed * math.cos(back), k * back)
    return arena.Twist(speed * max(0.0, math.cos(error)), k * error)


def _pose_of(obs: arena.Observation, name: str) -> tuple[float, float, float]:
    x, y, th = obs[name]
    return (x, y, th)


# race -------------------------------------------------------------------------------------------

def wavefront(free: np.ndarray, goal: tuple[int, int]) -> np.ndarray:
    """Wave-front distances (McGough §4.6): 8-connected BFS steps from ``goal`` over free cells.

    ``free[iy, ix]`` is True where the robot may be; unreachable cells get -1.

    >>> d = wavefront(np.ones((1, 4), dtype=bool), (0, 0))
    >>> d.tolist()
    [[0, 1, 2, 3]]
    """
    dist = np.full(free.shape, -1, dtype=np.int64)
    h, w = free.shape
    if not free[goal]:
        return dist
    dist[goal] = 0
    queue = deque([goal])
    neighbours = [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)]
    while queue:
        iy, ix = queue.popleft()
        d = dist[iy, ix] + 1
        for dy, dx in neighbours:
            jy, jx = iy + dy, ix + dx
            if 0 <= jy < h and 0 <= jx < w and free[jy, jx] and dist[jy, jx] < 0:
                dist[jy, jx] = d
                queue.append((jy, jx))
    return dist


class Racer(arena.Controller):
    """Plan a path to the goal on the given map by the wave-front, then follow it.

    Params: ``speed`` [m/s] (default 1.0), ``margin`` [m] kept from walls beyond the robot
    radius (0.12), ``lookahead`` [m] of the pursuit (0.5), ``resolution`` [m] of the plan
    grid (0.05). Needs a ``goal`` and a ``pose`` sensor. Returns ``Done("unreachable")``
    when the wave never reaches the start.
    """

    rate = 20
    param_specs = {"speed": Number(gt=0, le="100 m/s"), "margin": Number(ge=0, le="100 m"),
                   "lookahead": Number(gt=0, le="100 m"), "resolution": Number(ge="5 mm", le="10 m")}

    def __init__(self, speed: float = 1.0, margin: float = 0.12, lookahead: float = 0.5,
                 resolution: float = 0.05) -> None:
        self.speed, self.margin, self.lookahead, self.resolution = speed, margin, lookahead, resolution

    def reset(self, robot: arena.RobotInfo) -> None:
        self.pose_name = robot.sensor_of_type("pose")
        if robot.goal is None:
            raise ControllerError(f"Racer: robot {robot.name!r} has no goal")
        world_map = robot.world_map(self.resolution) if callable(robot.world_map) else robot.world_map
        grid = world_map.inflated(robot.radius + self.margin)
        free = ~grid.cells
        gy, gx = grid.cell_of(*robot.goal)
        sy, sx = grid.cell_of(robot.start.x, robot.start.y)
        dist = wavefront(free, (gy, gx))
        self.path: list[tuple[float, float]] = []
        if dist[sy, sx] < 0:
            return
        cell = (sy, sx)
        while dist[cell] > 0:   # steepest descent of the wave: one cell nearer each step
            iy, ix = cell
            best = min(((iy + dy, ix + dx) for dy in (-1, 0, 1) for dx in (-1, 0, 1)
                        if 0 <= iy + dy < free.shape[0] and 0 <= ix + dx < free.shape[1]
                        and dist[iy + dy, ix + dx] >= 0),
                       key=lambda c: (dist[c], abs(c[0] - gy) + abs(c[1] - gx)))
            cell = best
            self.path.append(grid.center_of(*cell))
        self.path.append(tuple(robot.goal))
        self.index = 0

    def step(self, obs: arena.Observation):
        if not self.path:
            return arena.Done("unreachable", "the wave-front does not reach the start")
        pose = _pose_of(obs, self.pose_name)
        # pursue the furthest path point within the lookahead (never going back along the path)
        while (self.index < len(self.path) - 1
               and math.dist(pose[:2], self.path[self.index + 1]) <= self.lookahead):
            self.index += 1
        return steer_to(pose, self.path[min(self.index + 1, len(self.path) - 1)], self.speed)


class WaypointRacer(arena.Controller):
    """Drive through a fixed list of ``waypoints`` [[x, y], ...] at ``speed``, then stop.

    A waypoint counts as passed within ``tolerance`` [m] (default 0.3). Senses its pose only.
    """

    rate = 20

    def __init__(self, waypoints: Sequence[Sequence[float]] = (), speed: float = 0.8,
                 tolerance: float = 0.3) -> None:
        if not waypoints:
            raise ControllerError("WaypointRacer needs waypoints: [[x, y], ...]")
        self.waypoints = [tuple(map(float, w)) for w in waypoints]
        self.speed, self.tolerance = speed, tolerance

    def reset(self, robot: arena.RobotInfo) -> None:
        self.pose_name = robot.sensor_of_type("pose")
        self.index = 0

    def step(self, obs: arena.Observation):
        pose = _pose_of(obs, self.pose_name)
        if self.index < len(self.waypoints) - 1 and math.dist(pose[:2], self.waypoints[self.index]) < self.tolerance:
            self.index += 1
        target = self.waypoints[self.index]
        if self.index == len(self.waypoints) - 1 and math.dist(pose[:2], target) < 0.05:
            return arena.Twist(0.0)
        return steer_to(pose, target, self.speed)


# puck collection ------------------------------------------------------------------------------------

def _home(home: Sequence[float] | None, homes: Sequence[Sequence[float]] | None,
          robot: arena.RobotInfo, who: str) -> tuple[float, float]:
    """``home``, or the one of ``homes`` nearest the robot's start (so one set of params
    serves both sides of a symmetric game, as a tournament needs)."""
    if home is not None:
        return (float(home[0]), float(home[1]))
    if not homes:
        raise ControllerError(f"{who}: give `home: [x, y]` or `homes: [[x, y], ...]`")
    best = min(homes, key=lambda h: math.dist(h, (robot.start.x, robot.start.y)))
    return (float(best[0]), float(best[1]))


class Pusher(arena.Controller):
    """Push the nearest undelivered puck into the home zone, one after another.

    For the chosen puck P and home H (u the unit vector from P to H) it drives to the point
    behind the puck, P − u·(r_puck + r_robot + 0.05), going round the puck's side when it is
    between the puck and home, then pushes along u while correcting its lateral offset.

    Params: ``home`` [x, y] (centre of its home zone) or ``homes`` (candidates; the one
    nearest its start is its home), ``home_radius`` [m] (a puck nearer than this to home
    counts as delivered, default 0.4), ``tag`` of the pucks (default ``puck``),
    ``puck_radius`` [m] (0.1), ``speed`` [m/s] (0.5). Senses its pose and the ``objects``
    sensor (exact puck positions: game-provided ground truth).
    """

    rate = 20

    def __init__(self, home: Sequence[float] | None = None, homes: Sequence[Sequence[float]] | None = None,
                 home_radius: float = 0.4, tag: str = "puck", puck_radius: float = 0.1,
                 speed: float = 0.5) -> None:
        self.home_param, self.homes = home, homes
        self.home_radius, self.tag, self.puck_radius, self.speed = home_radius, tag, puck_radius, speed

    def reset(self, robot: arena.RobotInfo) -> None:
        self.home = _home(self.home_param, self.homes, robot, "Pusher")
        self.pose_name = robot.sensor_of_type("pose")
        self.objects_name = robot.sensor_of_type("objects")
        self.radius = robot.radius
        self.target: str | None = None

    def _choose(self, pose, objects) -> int | None:
        rows = [i for i in objects.of_kind("object", self.tag)
                if math.dist(objects.poses[i][:2], self.home) > self.home_radius]
        if not rows:
            return None
        current = [i for i in rows if objects.names[i] == self.target]
        if current:   # stay with the puck being pushed
            return current[0]
        return min(rows, key=lambda i: (math.dist(objects.poses[i][:2], pose[:2]), objects.names[i]))

    def step(self, obs: arena.Observation):
        pose = _pose_of(obs, self.pose_name)
        objects = obs[self.objects_name]
        i = self._choose(pose, objects)
        if i is None:
            self.target = None
            return steer_to(pose, self.home, self.speed * 0.5) if math.dist(pose[:2], self.home) > 0.3 \
                else arena.Twist(0.0)
        self.target = objects.names[i]
        px, py = objects.poses[i][:2]
        ux, uy = self.home[0] - px, self.home[1] - py
        norm = math.hypot(ux, uy)
        ux, uy = ux / norm, uy / norm
        stand_off = self.puck_radius + self.radius + 0.05
        dx, dy = pose[0] - px, pose[1] - py
        along = dx * ux + dy * uy          # > 0: the robot is on the home side of the puck
        lateral = -dx * uy + dy * ux       # signed distance from the push line
        if along > -0.5 * stand_off:
            side = 1.0 if lateral >= 0 else -1.0   # go round on the side it is already on
            return steer_to(pose, (px - uy * side * 1.6 * stand_off - ux * stand_off,
                                   py + ux * side * 1.6 * stand_off - uy * stand_off), self.speed)
        if abs(lateral) > 0.06 or along < -2.5 * stand_off:
            return steer_to(pose, (px - ux * stand_off, py - uy * stand_off), self.speed)
        # pushing: aim at a point ahead on the push line, pulling the robot back onto it
        return steer_to(pose, (px + ux * 0.4 - uy * 0.0, py + uy * 0.4), self.speed)


class Sweeper(arena.Controller):
    """Plough parallel lanes towards home: to the far end of lane k, then straight home.

    Params: ``home`` [x, y] or ``homes`` (as :class:`Pusher`), ``depth`` [m] (how far the
    lanes reach from home along x, towards the middle of the world), ``lanes`` (list of lane
    y values [m]), ``speed`` [m/s] (0.5). Senses its pose only: pucks are pushed only when
    they happen to lie on a lane.
    """

    rate = 20

    def __init__(self, home: Sequence[float] | None = None, homes: Sequence[Sequence[float]] | None = None,
                 depth: float = 3.0, lanes: Sequence[float] = (1.0, 2.0, 3.0), speed: float = 0.5) -> None:
        self.home_param, self.homes = home, homes
        self.depth, self.lanes, self.speed = float(depth), [float(v) for v in lanes], speed

    def reset(self, robot: arena.RobotInfo) -> None:
        self.pose_name = robot.sensor_of_type("pose")
        self.home = _home(self.home_param, self.homes, robot, "Sweeper")
        bounds = robot.world_bounds
        middle = (bounds[0] + bounds[2]) / 2 if bounds else self.home[0] + 1.0
        far_x = self.home[0] + math.copysign(self.depth, middle - self.home[0])
        self.plan = []
        for y in self.lanes:
            self.plan += [(far_x, y), (self.home[0], y)]
        self.index = 0

    def step(self, obs: arena.Observation):
        pose = _pose_of(obs, self.pose_name)
        target = self.plan[self.index % len(self.plan)]
        if math.dist(pose[:2], target) < 0.15:
            self.index += 1
            target = self.plan[self.index % len(self.plan)]
        return steer_to(pose, target, self.speed)


# sumo ----------------------------------------------------------------------------------------------

class _SumoBase(arena.Controller):
    rate = 20

    def __init__(self, center: Sequence[float] = (0.0, 0.0), ring_radius: float = 1.5, speed: float = 1.0,
                 edge_margin: float = 0.35) -> None:
        self.center = (float(center[0]), float(center[1]))
        self.ring_radius, self.speed, self.edge_margin = ring_radius, speed, edge_margin

    def reset(self, robot: arena.RobotInfo) -> None:
        self.pose_name = robot.sensor_of_type("pose")
        self.objects_name = robot.sensor_of_type("objects")

    def _opponent(self, obs: arena.Observation) -> np.ndarray | None:
        objects = obs[self.objects_name]
        rows = objects.of_kind("robot")
        if not rows:
            return None
        pose = obs[self.pose_name]
        return min((objects.poses[i] for i in rows), key=lambda p: math.dist(p[:2], pose[:2]))

    def _near_edge(self, pose) -> bool:
        return math.dist(pose[:2], self.center) > self.ring_radius - self.edge_margin


class SumoCharger(_SumoBase):
    """Face the opponent and charge at full speed; back towards the centre near the edge
    unless the opponent is right in front.

    Params: ``center`` [x, y] and ``ring_radius`` [m] of the ring, ``speed`` [m/s] (1.0),
    ``edge_margin`` [m] (0.35). Senses its pose and the opponent's exact pose (``objects``).
    """

    def step(self, obs: arena.Observation):
        pose = _pose_of(obs, self.pose_name)
        opp = self._opponent(obs)
        if opp is None:
            return steer_to(pose, self.center, self.speed * 0.5)
        close = math.dist(pose[:2], opp[:2]) < 0.6
        if self._near_edge(pose) and not close:
            return steer_to(pose, self.center, self.speed)
        return steer_to(pose, opp[:2], self.speed, k=5.0)


class SumoDodger(_SumoBase):
    """Circle the ring centre at a safe radius; when the opponent comes close, side-step
    perpendicular to its line of attack, then ram it while it is nearer the edge than itself.

    Params as :class:`SumoCharger`. Senses its pose and the opponent's exact pose (``objects``).
    """

    def step(self, obs: arena.Observation):
        pose = _pose_of(obs, self.pose_name)
        opp = self._opponent(obs)
        cx, cy = self.center
        if opp is None or self._near_edge(pose):
            return steer_to(pose, self.center, self.speed)
        my_r = math.dist(pose[:2], self.center)
        opp_r = math.dist(opp[:2], self.center)
        gap = math.dist(pose[:2], opp[:2])
        if opp_r > my_r + 0.1:   # it is outside me: push it further out
            return steer_to(pose, opp[:2], self.speed, k=5.0)
        if gap < 0.9:            # side-step across its line of attack
            ax, ay = pose[0] - opp[0], pose[1] - opp[1]
            side = (-ay / gap, ax / gap)
            if (pose[0] + side[0] - cx) ** 2 + (pose[1] + side[1] - cy) ** 2 > my_r ** 2:
                side = (-side[0], -side[1])   # the side towards the centre
            return steer_to(pose, (pose[0] + side[0], pose[1] + side[1]), self.speed)
        # orbit: a point a little ahead on the circle of radius ring_radius / 2
        angle = math.atan2(pose[1] - cy, pose[0] - cx) + 0.6
        r = 0.5 * self.ring_radius
        return steer_to(pose, (cx + r * math.cos(angle), cy + r * math.sin(angle)), self.speed * 0.7)

"""Potential-field navigation (McGough §17.1): attractive goal + repulsive range readings.

The robot moves down the gradient of U = U_att + Σ U_rep (a first-order system, the
gradient read as a velocity, §17.1): the attractive part is the quadratic
U_att = ½ k_att d² within ``d_star`` of the goal and conic (k_att d_star d) beyond; each
lidar return at distance ρ from the robot's body (range − robot radius) inside the
influence distance Q* adds U_rep = ½ k_rep (1/ρ − 1/Q*)², whose negative gradient
k_rep (1/ρ − 1/Q*)/ρ² pushes the robot away from that return. The repulsive sum is
weighted by the beam spacing, so it does not depend on the lidar's beam count.

Potential fields have local minima (§17.2.3: "There is not a simple fix here"). When the
robot makes less than ``stuck_distance`` of progress in ``stuck_time`` seconds away from
the goal, it records a ``local_minimum`` event and then, by ``escape``:

- ``"none"`` (default, the book's field): finishes with ``Done("gave_up")``;
- ``"random_walk"``: walks out at random, as the randomized path planner of Barraquand and
  Latombe does: a heading drawn from the controller's seeded generator among the lidar
  directions that are free for at least a metre and more than 45° off the goal direction
  (which leads back into the minimum), held for ``walk_time`` × 2^k seconds (k the escapes
  already tried from this minimum, up to 5) with the repulsion still acting, then gradient
  descent again (an ``escape`` event each time). After ``max_escapes`` walks it gives up.

Sensing: a lidar (type ``lidar``), the robot's pose and the goal; a bump ring, if the robot
has one, guards every command against pushing into what it touches.

Params: ``speed`` [m/s] (0.3), ``k_att`` (1.0), ``d_star`` [m] (1.0), ``k_rep`` (0.05),
``q_star`` [m] (0.8), ``stuck_time`` [s] (8), ``stuck_distance`` [m] (0.25), ``escape``
(``"none"`` | ``"random_walk"``), ``walk_time`` [s] (4), ``max_escapes`` (20), ``max_time``
[s] (600, then ``Done("gave_up")``), ``lidar_sensor``, ``pose_sensor``, ``goal``.

>>> attractive_force((0.0, 0.0), (3.0, 4.0), k_att=1.0, d_star=10.0)   # -∇(½ d²)
(3.0, 4.0)
>>> attractive_force((0.0, 0.0), (3.0, 4.0), k_att=1.0, d_star=1.0)    # conic: unit pull
(0.6, 0.8)
"""

from __future__ import annotations

import math
from collections import deque
from typing import Any

import numpy as np

import arena
from arena.geometry import Pose

from ._nav import NavController

__all__ = ["PotentialField", "attractive_force", "repulsive_force"]


def attractive_force(p: tuple[float, float], goal: tuple[float, float], k_att: float,
                     d_star: float) -> tuple[float, float]:
    """−∇U_att at p: k_att (goal − p) within d_star, k_att d_star (goal − p)/d beyond."""
    dx, dy = goal[0] - p[0], goal[1] - p[1]
    d = math.hypot(dx, dy)
    if d <= d_star:
        return (k_att * dx, k_att * dy)
    return (k_att * d_star * dx / d, k_att * d_star * dy / d)


def repulsive_force(rho: np.ndarray, directions: np.ndarray, k_rep: float, q_star: float,
                    weight: float = 1.0) -> tuple[float, float]:
    """−Σ ∇U_rep for returns at distances ``rho`` along unit ``directions`` (N, 2) from the
    robot: each pushes along −direction with k_rep (1/ρ − 1/Q*)/ρ², times ``weight``."""
    rho = np.maximum(np.asarray(rho, dtype=float), 1e-3)
    inside = rho < q_star
    if not inside.any():
        return (0.0, 0.0)
    mag = k_rep * (1.0 / rho[inside] - 1.0 / q_star) / rho[inside] ** 2 * weight
    f = -(directions[inside] * mag[:, None]).sum(axis=0)
    return (float(f[0]), float(f[1]))


class PotentialField(NavController):
    """Potential field (McGough §17.1): gradient descent on attractive + repulsive
    potentials from lidar returns; in a local minimum ``Done("gave_up")``, or a random walk
    out of it (``escape: random_walk``).

    Senses: lidar, own pose, goal (and a bump ring as a guard). Params: ``speed``, ``k_att``,
    ``d_star``, ``k_rep``, ``q_star``, ``stuck_time``, ``stuck_distance``, ``escape``,
    ``walk_time``, ``max_escapes``, ``max_time``, ``lidar_sensor``, ``pose_sensor``, ``goal``.
    """

    rate = 20

    def __init__(self, *, k_att: float = 1.0, d_star: float = 1.0, k_rep: float = 0.05,
                 q_star: float = 0.8, stuck_time: float = 8.0, stuck_distance: float = 0.25,
                 escape: str = "none", walk_time: float = 4.0, max_escapes: int = 20,
                 lidar_sensor: str | None = None, **params: Any) -> None:
        super().__init__(**params)
        if escape not in ("none", "random_walk"):
            raise arena.ControllerError(f"PotentialField: escape must be 'none' or 'random_walk', got {escape!r}")
        if walk_time <= 0 or max_escapes < 0:
            raise arena.ControllerError("PotentialField: walk_time must be > 0 and max_escapes >= 0")
        self.k_att, self.d_star, self.k_rep, self.q_star = k_att, d_star, k_rep, q_star
        self.stuck_time, self.stuck_distance = float(stuck_time), float(stuck_distance)
        self.escape, self.walk_time, self.max_escapes = escape, float(walk_time), int(max_escapes)
        self.lidar_sensor = lidar_sensor

    def reset(self, robot: arena.RobotInfo) -> None:
        super().reset(robot)
        self.lidar_name = robot.sensor_of_type("lidar", name=self.lidar_sensor)
        bump = next((n for n, sp in robot.sensors.items() if sp["type"] == "bump_ring"), None)
        if bump is not None:
            self.use_sense(bump)
        self.history: deque[tuple[float, float, float]] = deque()
        self.minima: list[tuple[float, float]] = []
        self.walk: tuple[float, float] | None = None      # (heading, until t)

    def force(self, pose: Pose, scan: Any, attract: bool = True) -> tuple[float, float]:
        fx, fy = attractive_force((pose.x, pose.y), self.goal, self.k_att, self.d_star) if attract else (0.0, 0.0)
        ranges = np.asarray(scan.ranges, dtype=float)
        finite = np.isfinite(ranges)
        if finite.any():
            ang = pose.theta + scan.angle_min + scan.angle_increment * np.arange(len(ranges))
            dirs = np.c_[np.cos(ang[finite]), np.sin(ang[finite])]
            # weight by the beam spacing in degrees: a 360-beam lidar has weight 1
            rx, ry = repulsive_force(ranges[finite] - self.radius, dirs, self.k_rep, self.q_star,
                                     weight=math.degrees(abs(scan.angle_increment)))
            fx, fy = fx + rx, fy + ry
        return fx, fy

    def navigate(self, obs: arena.Observation, pose: Pose) -> Any:
        t = obs.t
        scan = obs[self.lidar_name]
        if self.walk is not None:
            heading, until = self.walk
            if t < until:
                rx, ry = self.force(pose, scan, attract=False)
                return self.toward(math.atan2(math.sin(heading) + ry, math.cos(heading) + rx), pose)
            self.walk = None
            self.history.clear()
        self.history.append((t, pose.x, pose.y))
        while self.history and t - self.history[0][0] > self.stuck_time:
            self.history.popleft()
        t0, x0, y0 = self.history[0]
        if t - t0 >= self.stuck_time - 1e-6 and math.hypot(pose.x - x0, pose.y - y0) < self.stuck_distance \
                and self.goal_distance(pose) > 0.3:
            self.event("local_minimum", x=round(pose.x, 4), y=round(pose.y, 4))
            if self.escape == "none":
                return arena.Done("gave_up", f"PotentialField: stuck in a local minimum at ({pose.x:.2f}, {pose.y:.2f})")
            if len(self.minima) >= self.max_escapes:
                return arena.Done("gave_up", f"PotentialField: {len(self.minima)} random walks did not leave "
                                             f"the local minima (last at ({pose.x:.2f}, {pose.y:.2f}))")
            return self._start_walk(pose, scan, t)
        fx, fy = self.force(pose, scan)
        mag = math.hypot(fx, fy)
        speed = min(self.speed, mag)
        return self.toward(math.atan2(fy, fx), pose, speed=speed)

    def _start_walk(self, pose: Pose, scan: Any, t: float) -> arena.Twist:
        """Begin a random walk out of the local minimum here (see the module docstring)."""
        tries = sum(math.hypot(pose.x - x, pose.y - y) < 1.0 for x, y in self.minima)
        self.minima.append((pose.x, pose.y))
        ranges = np.asarray(scan.ranges, dtype=float)
        ang = pose.theta + scan.angle_min + scan.angle_increment * np.arange(len(ranges))
        # free for a metre (inf: nothing in range), and not back down the slope into the minimum
        g = self.goal_heading(pose)
        away = np.abs(np.remainder(ang - g + math.pi, 2 * math.pi) - math.pi) > math.pi / 4
        open_ = ang[~(ranges < self.radius + 1.0) & away]
        pool = open_ if len(open_) else ang
        heading = float(pool[int(self.rng.integers(len(pool)))]) if len(pool) else \
            float(self.rng.uniform(-math.pi, math.pi))
        duration = self.walk_time * 2.0 ** min(tries, 5)
        self.walk = (heading, t + duration)
        self.event("escape", x=round(pose.x, 4), y=round(pose.y, 4), heading_deg=round(math.degrees(heading), 2),
                   duration=round(duration, 3))
        return self.toward(heading, pose)

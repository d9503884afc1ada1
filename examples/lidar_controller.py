"""A lidar controller: head for the goal through the nearest open gap.

Each step the controller looks at the lidar scan, treats every beam longer than a safety
distance as open, and steers along the open beam closest to the goal's bearing (a simple
"follow the gap" rule; McGough §4.3.4's tangent bug is the book's careful version,
``controller: tangent_bug``). It runs on a shipped open field with the shipped lidar robot.

Run it: ``python examples/lidar_controller.py``
"""

from __future__ import annotations

import math

import numpy as np

import arena
from arena.geometry import wrap_angle


class FollowTheGap(arena.Controller):
    """Steer along the open lidar beam nearest the goal direction."""

    rate = 10.0   # [Hz]

    def __init__(self, speed: float = 0.5, safe: float = 0.7, widen_deg: float = 30.0, stick: float = 1.0) -> None:
        self.speed = speed          # [m/s]
        self.safe = safe            # [m] a beam shorter than this is blocked
        self.widen_deg = widen_deg  # [deg] keep this far (in bearing) from a blocked beam
        self.stick = stick          # weight of keeping the last chosen heading

    def reset(self, robot: arena.RobotInfo) -> None:
        self.last = None                                # the world heading chosen last step
        self.lidar = robot.sensor_of_type("lidar")     # the name of the robot's lidar
        self.pose = robot.sensor_of_type("pose")

    def step(self, obs: arena.Observation) -> arena.Twist:
        x, y, theta = obs[self.pose]
        gx, gy = obs.goal
        goal_bearing = wrap_angle(math.atan2(gy - y, gx - x) - theta)
        scan = obs[self.lidar]
        bearings = wrap_angle(scan.angles)                 # every beam's body-frame angle
        distance_to_goal = math.hypot(gx - x, gy - y)
        blocked = scan.ranges < min(self.safe + 0.5, distance_to_goal)
        # a gap must be wide enough for the robot: widen every blocked beam by `margin` beams
        margin = max(1, int(math.ceil(math.radians(self.widen_deg) / scan.angle_increment)))
        window = np.ones(2 * margin + 1)
        wrapped = np.concatenate([blocked[-margin:], blocked, blocked[:margin]])  # a 360° scan is a ring
        open_beams = np.convolve(wrapped, window, mode="valid") == 0
        if not open_beams.any():
            return arena.Twist(0.0, 1.0)                   # boxed in: turn on the spot
        # the open beam nearest the goal's bearing, and (so that it does not dither between
        # two gaps) nearest the heading it chose last time
        candidates = bearings[open_beams]
        cost = np.abs(wrap_angle(candidates - goal_bearing))
        if self.last is not None:
            cost = cost + self.stick * np.abs(wrap_angle(candidates + theta - self.last))
        wanted = candidates[np.argmin(cost)]
        self.last = wrap_angle(wanted + theta)          # in the world frame
        ahead = scan.ranges[np.abs(bearings) < 0.4].min()
        v = self.speed * max(0.0, math.cos(wanted)) * min(1.0, ahead / (2 * self.safe))
        return arena.Twist(v, 2.5 * wanted)


def main(world: str = "nav/open_01") -> arena.RunResult:
    sim = arena.load(world, overrides={"robots[0].model": "nav_lidar", "max_time": 120})
    sim.attach_controller("r1", FollowTheGap())       # replaces the scenario's own controller
    result = sim.run()
    r1 = result.robots["r1"]
    print(f"{world}: r1 {r1.status} at t={result.sim_time:.1f} s, path {r1.path_length:.2f} m, "
          f"{r1.collisions} collisions")
    return result


if __name__ == "__main__":
    main()

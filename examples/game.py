"""A game: sumo, the shipped controllers against each other, then your own against one.

``games/sumo`` is a scenario with a ``game:`` section: two robots in a ring; a robot whose
centre leaves the ring loses; after 30 s it is a draw. The game scores each robot and ranks
them; the run result carries the scores, the ranking and the game's events.

Run it: ``python examples/game.py``
"""

from __future__ import annotations

import math

import arena
from arena.geometry import wrap_angle

RING_CENTER, RING_RADIUS = (2.5, 2.5), 1.5


class Pusher(arena.Controller):
    """Face the opponent and drive at it; brake near the ring's edge."""

    rate = 20.0

    def reset(self, robot: arena.RobotInfo) -> None:
        self.pose = robot.sensor_of_type("pose")
        self.objects = robot.sensor_of_type("objects")   # the game's view of the other robots

    def step(self, obs: arena.Observation) -> arena.Twist:
        x, y, theta = obs[self.pose]
        seen = obs[self.objects]
        robots = seen.of_kind("robot")           # rows of seen.poses: (x, y, theta) each
        if not robots:
            return arena.Twist(0.0, 0.0)
        tx, ty, _ = seen.poses[robots[0]]
        error = wrap_angle(math.atan2(ty - y, tx - x) - theta)
        edge = RING_RADIUS - math.hypot(x - RING_CENTER[0], y - RING_CENTER[1])
        speed = 0.6 if edge > 0.3 else 0.1
        return arena.Twist(speed * max(0.0, math.cos(error)), 4.0 * error)


def play(sim: arena.Simulation) -> arena.RunResult:
    result = sim.run()
    scores = ", ".join(f"{name} {score:g}" for name, score in result.scores.items())
    print(f"t={result.sim_time:5.1f} s  ranking: {' > '.join(result.ranking) or 'draw'}  scores: {scores}")
    return result


def main() -> tuple[arena.RunResult, arena.RunResult]:
    print("shipped controllers (east: SumoCharger, west: SumoDodger):")
    shipped = play(arena.load("games/sumo"))
    print("your Pusher as east:")
    sim = arena.load("games/sumo")
    sim.attach_controller("east", Pusher())
    yours = play(sim)
    return shipped, yours


if __name__ == "__main__":
    main()

"""Your first controller: a function that steers a robot to its goal.

A controller gets an observation each step (the robot's sensor readings by name, its goal,
the time) and returns a command; ``Twist(v, omega)`` (forward speed [m/s], turn rate
[rad/s]) works for every drive. Here the scenario is built in Python and names the
controller function itself; in a YAML file it would be ``controller: my_file.py:go_to_goal``.

Run it: ``python examples/first_controller.py``
"""

from __future__ import annotations

import math

import arena
from arena.geometry import wrap_angle


def go_to_goal(obs: arena.Observation) -> arena.Twist:
    """Turn towards the goal, and drive faster the better the heading is."""
    x, y, theta = obs["pose"]                          # the robot's pose sensor [m, m, rad]
    gx, gy = obs.goal
    error = wrap_angle(math.atan2(gy - y, gx - x) - theta)
    return arena.Twist(v=0.5 * max(0.0, math.cos(error)), omega=2.0 * error)


SCENARIO = {
    "name": "first-controller",
    "max_time": 30,
    "world": {"size": [6, 4]},
    "robots": [{
        "name": "r1",
        "model": "nav_bump",               # a shipped robot model: `arena list robots`
        "pose": [1.0, 1.0, 90],            # [x m, y m, heading deg]
        "goal": [5.0, 3.0],
        "controller": go_to_goal,          # a function, a Controller class or object
    }],
}


def main() -> arena.RunResult:
    sim = arena.load(SCENARIO)
    result = sim.run()
    r1 = result.robots["r1"]
    print(f"r1: {r1.status} after {r1.time_to_goal:.1f} s, path {r1.path_length:.2f} m")
    return result


if __name__ == "__main__":
    main()

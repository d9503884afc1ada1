"""A Gymnasium loop: one robot of a scenario as an agent, a tiny policy search on top.

``arena.gym.ArenaEnv`` turns any scenario into a Gymnasium environment: the observation is a
dict of the chosen sensors' readings as arrays, the action a normalised twist in [-1, 1]
(fractions of the drive's top speeds), one env step 0.1 s of simulation. Here the reward is
the progress towards the goal each step, and a random search tunes the two gains of a
linear policy: the loop any reinforcement-learning library runs, without one.

Needs the ``gym`` extra (``pip install 'arena-robotics[gym]'``).
Run it: ``python examples/gym_loop.py``
"""

from __future__ import annotations

import math

import numpy as np

from arena.geometry import wrap_angle
from arena.gym import ArenaEnv

GOAL = np.array([11.0, 4.0])          # the goal of the shipped scenario nav/free


class Progress:
    """Reward: metres gained towards the goal since the last step of the episode."""

    def __init__(self) -> None:
        self.sim, self.last = None, 0.0

    def __call__(self, sim, robot) -> float:
        if sim is not self.sim:                    # a new episode: measure from the start pose
            self.sim, self.last = sim, float(np.hypot(*(np.array(robot.start[:2]) - GOAL)))
        here = float(np.hypot(*(np.array(robot.pose[:2]) - GOAL)))
        gained, self.last = self.last - here, here
        return gained


def policy(obs: dict, gains: np.ndarray) -> np.ndarray:
    """A linear policy on the goal bearing: forward speed and turn rate as fractions of the top ones."""
    x, y, theta = obs["pose"]
    bearing = wrap_angle(math.atan2(GOAL[1] - y, GOAL[0] - x) - theta)
    return np.clip([gains[0] * math.cos(bearing), gains[1] * bearing], -1.0, 1.0)


def episode(env: ArenaEnv, gains: np.ndarray, seed: int) -> float:
    obs, info = env.reset(seed=seed)
    total, done = 0.0, False
    while not done:
        obs, reward, terminated, truncated, info = env.step(policy(obs, gains))
        total += reward
        done = terminated or truncated
    return total


def main(candidates: int = 4, seed: int = 1) -> tuple[np.ndarray, float]:
    env = ArenaEnv("nav/free", observation=["pose"], reward=Progress(), overrides={"max_time": 30})
    rng = np.random.default_rng(seed)
    best, best_return = np.array([0.2, 0.2]), -math.inf
    for i in range(candidates):
        gains = best + rng.normal(0.0, 0.3, size=2) if i else best
        ret = episode(env, gains, seed)
        print(f"candidate {i}: gains {np.round(gains, 2).tolist()}  return {ret:6.2f} m")
        if ret > best_return:
            best, best_return = gains, ret
    env.close()
    print(f"best gains {np.round(best, 2).tolist()}: {best_return:.2f} m of progress")
    return best, best_return


if __name__ == "__main__":
    main()

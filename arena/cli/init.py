"""``arena init DIR``: a folder of one's own with a starter scenario, robot and controller.

The three files run as they are (``arena run DIR/scenario.yaml``: the robot reaches its goal
round the obstacle) and are meant to be edited: the controller is a plain Python file the
scenario names by path, the robot a model file next to it.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ..errors import ConfigError
from .registry import COMMANDS, Command

__all__ = ["Init", "STARTER_FILES", "write_starter"]

SCENARIO = """\
# A starter scenario: one robot, one obstacle between it and its goal.
# Run it:   arena run {dir}/scenario.yaml --plot {dir}/run.png
# Watch it: arena view {dir}/scenario.yaml
# Keys: `arena run --help`, and the shipped examples: `arena list worlds`.
name: starter
seed: 1
max_time: 60              # [s] simulated
world:
  size: [8, 5]            # [m] width, height; walls all round
  obstacles:
    - {{type: rect, center: [4.0, 2.5], size: [0.6, 1.6]}}
    - {{type: circle, center: [2.2, 4.0], radius: 0.3}}
  zones:
    - {{name: goal, type: circle, center: [7.0, 2.5], radius: 0.3}}
robots:
  - name: r1
    model: robot.yaml       # next to this file (a shipped model by name works too: nav_lidar)
    pose: [1.0, 2.5, 0]     # [x m, y m, heading deg]
    goal: [7.0, 2.5]
    controller:
      class: my_controller.py:MyController    # a file of yours (a shipped one by name: bug2)
      params: {{speed: 0.4}}
"""

ROBOT = """\
# A starter robot: a differential drive with a 360-beam lidar and a pose sensor.
# `arena list drives` and `arena list sensors` show what else a model may have.
name: starter-bot
shape: {type: circle, radius: 0.18}
mass: 4.0
drive:
  type: differential
  wheel_radius: 0.05        # [m]
  axle_half_length: 0.15    # [m]
  max_wheel_speed: 20       # [rad/s]: 1 m/s
sensors:
  - {name: lidar, type: lidar, beams: 180, fov_deg: 360, range: [0.05, 4]}
  - {name: pose, type: pose}
"""

CONTROLLER = '''\
"""A starter controller: head for the goal; when the lidar sees something close ahead,
turn away to the side with more room and keep going until the way to the goal is clear.

arena calls ``reset`` once and ``step`` at ``rate`` Hz; ``step`` gets an observation (the
sensors' readings by name, the goal, the time) and returns a command: a Twist (forward speed
[m/s], turn rate [rad/s]) works for every drive.
"""

import math

import numpy as np

from arena import Controller, Twist
from arena.geometry import wrap_angle


class MyController(Controller):
    rate = 10.0     # [Hz]

    def __init__(self, speed: float = 0.4, clearance: float = 0.5) -> None:
        self.speed = speed            # [m/s]
        self.clearance = clearance    # [m] turn away when something is nearer than this ahead
        self.side = 0                 # +1 / -1 while going round an obstacle on the left / right

    def step(self, obs):
        x, y, theta = obs["pose"]
        gx, gy = obs.goal
        to_goal = wrap_angle(math.atan2(gy - y, gx - x) - theta)      # [rad] the goal's bearing

        scan = obs["lidar"]
        bearing = wrap_angle(scan.angles)                             # each beam's, in (-pi, pi]

        def nearest(direction, half_width=math.radians(30)):
            """The nearest range seen within half_width of a body-frame direction."""
            return scan.ranges[np.abs(wrap_angle(bearing - direction)) < half_width].min()

        if nearest(0.0) < self.clearance:            # blocked: turn away, always to the same side
            if self.side == 0:
                self.side = 1 if nearest(math.pi / 2, math.pi / 4) > nearest(-math.pi / 2, math.pi / 4) else -1
            return Twist(0.05, 1.2 * self.side)
        if self.side and nearest(to_goal) < self.clearance + 0.5:
            return Twist(self.speed, 0.0)            # not clear towards the goal yet: straight on
        self.side = 0
        return Twist(self.speed * max(0.0, math.cos(to_goal)), 2.0 * to_goal)
'''

#: the starter files by name, their text (``{dir}`` is the folder as the user wrote it)
STARTER_FILES = {"scenario.yaml": SCENARIO, "robot.yaml": ROBOT, "my_controller.py": CONTROLLER}


def write_starter(directory: str | Path, force: bool = False) -> list[Path]:
    """Write the starter files into ``directory`` (made if missing); refuses to overwrite a
    file unless ``force``. Returns the paths written."""
    directory = Path(directory)
    targets = [directory / name for name in STARTER_FILES]
    existing = [str(p) for p in targets if p.exists()]
    if existing and not force:
        raise ConfigError(f"would overwrite {', '.join(existing)} (--force overwrites)", key="DIR")
    if directory.exists() and not directory.is_dir():
        raise ConfigError(f"{directory} is not a directory", key="DIR")
    directory.mkdir(parents=True, exist_ok=True)
    shown = directory.as_posix()
    for path, text in zip(targets, STARTER_FILES.values()):
        path.write_text(text.format(dir=shown) if path.name == "scenario.yaml" else text, encoding="utf-8")
    return targets


@COMMANDS.register("init")
class Init(Command):
    help = "write a starter scenario, robot and controller into a folder of your own"
    description = ("Write DIR/scenario.yaml, DIR/robot.yaml and DIR/my_controller.py: a scenario that runs "
                   "as it is (arena run DIR/scenario.yaml), to edit into your own.")

    def arguments(self, p: argparse.ArgumentParser) -> None:
        p.add_argument("dir", metavar="DIR", help="the folder to write into (made if missing)")
        p.add_argument("--force", action="store_true", help="overwrite starter files already there")

    def run(self, args: argparse.Namespace) -> int:
        for path in write_starter(args.dir, force=args.force):
            print(f"wrote {path}")
        print(f"\nnext: arena run {Path(args.dir, 'scenario.yaml').as_posix()} "
              f"--plot {Path(args.dir, 'run.png').as_posix()}")
        return 0

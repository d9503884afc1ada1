"""arena: a 2D robot simulator and arena game engine (McGough, *Robotics*, Release 1.4).

This module is the package's face: it hands on the public API and imports the built-in
plugins, the game and the randomize section, so that their registrations (drives, sensors,
shapes, the ``game:`` and ``randomize:`` sections) are in place before any scenario is read.

>>> import arena
>>> arena.Twist(0.3).v
0.3
"""

from __future__ import annotations

from . import behaviors, drives, game, sensors, shapes  # noqa: F401  (they register themselves)
from .config import randomize  # noqa: F401  (registers the randomize: section)
from ._version import __version__
from .controller import Controller, Done, Observation, Observations, RobotInfo, Twist, Wheels, load_controller
from .drives import AckermannCommand, DDDCommand, FWSCommand, MecanumWheels
from .errors import ArenaError, ConfigError, ControllerError
from .geometry import Pose
from .recording import RobotResult, RunResult
from .sim import Simulation, load, load_text
from .world import World


__all__ = [
    "load", "load_text", "Simulation", "World", "Controller", "Observation", "Observations", "RobotInfo", "Twist",
    "Wheels", "MecanumWheels", "AckermannCommand", "DDDCommand", "FWSCommand", "Done", "Pose", "RunResult",
    "RobotResult", "ArenaError", "ConfigError", "ControllerError", "load_controller", "__version__",
]

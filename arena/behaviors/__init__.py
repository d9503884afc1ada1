"""Behaviours: obstacles and robots that move without a controller file.

An obstacle or a robot with a ``behavior:`` mapping moves by itself: ``waypoints`` (a
polyline at constant speed: loop, ping-pong or once), ``patrol`` (stop and go between guard
points), ``wander`` (seeded random targets), ``follow`` (another robot or moving obstacle,
at a distance), ``orca``/``rvo`` (reciprocal collision avoidance toward a goal, for crowds).
Each type is one module registering itself in :data:`BEHAVIORS`; the simulation moves the
agents (:class:`~arena.behaviors.movers.Movers`).
"""

from __future__ import annotations

from ..config.registry import BEHAVIORS
from .base import Agent, Behavior, MotionView, toward
from .waypoints import Waypoints
from .patrol import Patrol
from .wander import Wander
from .follow import Follow
from .orca import ORCA, RVO, orca_step

__all__ = ["BEHAVIORS", "Agent", "Behavior", "MotionView", "toward", "Waypoints", "Patrol", "Wander", "Follow",
           "ORCA", "RVO", "orca_step"]

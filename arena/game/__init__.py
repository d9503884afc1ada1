"""The game layer: zones with triggers, scores, timers, end conditions, teams and penalties.

A scenario's ``game:`` section (:mod:`.schema`) is turned into a :class:`Game` (:mod:`.rules`)
by :class:`~arena.sim.Simulation`, because the game registers itself as that section's plugin;
the game follows every physics step through the simulation's public hooks. It tracks which
tracked zone each robot centre and each tagged movable object centre is in, fires triggers on
entry, exit and stay, keeps ``sim.scores`` (one entry per *competitor*: a team, or a robot
without a team; :mod:`.scoring`) and ``sim.ranking`` (competitors best first), records its
events in ``sim.events`` and ends the match when an end condition is met. Its rules are
checked against the scenario before the match (:mod:`.checks`). Tournaments of controllers
on a game are batch experiments (:mod:`arena.batch.tournament`).
"""

from __future__ import annotations

from .checks import Setting, check_game
from .rules import Game
from .schema import (COLLISION_KINDS, END_SCHEMAS, GAME_SCHEMA, PENALTY_SCHEMA, TIMER_SCHEMA, TRIGGER_SCHEMA, EndSpec,
                     GameSpec, PenaltySpec, TimerSpec, TriggerSpec)
from .scoring import Scoreboard, competitor_map

__all__ = ["Game", "GAME_SCHEMA", "END_SCHEMAS", "TRIGGER_SCHEMA", "TIMER_SCHEMA", "PENALTY_SCHEMA",
           "COLLISION_KINDS", "Scoreboard", "competitor_map", "Setting", "check_game", "GameSpec", "TriggerSpec",
           "TimerSpec", "EndSpec", "PenaltySpec"]

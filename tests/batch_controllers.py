"""Misbehaving controllers for the batch tests (referenced by file path from scenarios).

Each one drives forward for a while, then fails in its own way: raising, looping forever
(only the engine's wall-clock limit stops it), killing its worker process, or sleeping a
little every step (to make runs slow enough to interrupt).
"""

from __future__ import annotations

import os
import time

import arena


class Raiser(arena.Controller):
    """Raises ``RuntimeError("boom")`` at t >= 0.5 s."""

    def step(self, obs):
        if obs.t >= 0.5:
            raise RuntimeError("boom")
        return arena.Twist(0.2)


class Forever(arena.Controller):
    """Loops forever inside ``step`` at t >= 0.2 s."""

    def step(self, obs):
        if obs.t >= 0.2:
            while True:
                pass
        return arena.Twist(0.2)


class Exiter(arena.Controller):
    """Calls ``os._exit(3)`` at t >= 0.2 s: the worker process dies without a word."""

    def step(self, obs):
        if obs.t >= 0.2:
            os._exit(3)
        return arena.Twist(0.2)


class Slow(arena.Controller):
    """Drives forward at ``v`` and sleeps ``nap`` seconds of wall clock per call (10 Hz)."""

    rate = 10

    def __init__(self, v: float = 0.3, nap: float = 0.01) -> None:
        self.v, self.nap = v, nap

    def step(self, obs):
        time.sleep(self.nap)
        return arena.Twist(self.v, 0.1)


class CrashOnce(arena.Controller):
    """Kills its worker process the first time it runs (it leaves ``marker`` behind), then drives."""

    def __init__(self, marker: str = "") -> None:
        self.marker = marker

    def step(self, obs):
        if obs.t >= 0.1 and not os.path.exists(self.marker):
            open(self.marker, "w").close()
            os._exit(9)
        return arena.Twist(0.2)


class ResetRaises(arena.Controller):
    """Raises from ``reset`` (when its robot is built, before any step)."""

    def reset(self, info):
        raise ValueError("no map for me")

    def step(self, obs):
        return arena.Twist(0.2)


class ResetSleeps(arena.Controller):
    """Sleeps an hour in ``reset``."""

    def reset(self, info):
        time.sleep(3600)

    def step(self, obs):
        return arena.Twist(0.2)


class _Unprintable(Exception):
    def __str__(self):
        raise RuntimeError("no words")


class BrokenError(arena.Controller):
    """Raises an exception whose ``__str__`` raises too."""

    def step(self, obs):
        raise _Unprintable()

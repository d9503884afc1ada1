"""Run several controllers one after another (e.g. a figure-8, then go to the goal).

Params: ``steps``: a list of ``{class: "module:Class", params: {...}, rate: Hz}``
(``rate`` optional: the step's own rate, else its class's). When the current controller
returns ``Done("done")`` the next one starts at once; any other ``Done`` status (or the
last controller's ``Done``) finishes the robot.

Each step runs at its own rate, as it would alone: the sequence is called every physics
step and calls its current controller every ``round(1 / (rate · dt))`` of them (a multiple
of the sequence's own period if the scenario gives the sequence a rate), counted from the
step it started; in between the last command holds. Each controller's
:class:`arena.RobotInfo` carries its own ``period``, so a PID's derivative uses the right
Δt.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import arena
from arena.errors import ControllerError

__all__ = ["Sequence"]


def control_steps(rate: float | None, dt: float) -> int:
    """Physics steps per control step at ``rate`` [Hz] (``None``: every step), as the simulator counts.

    >>> control_steps(20, 0.01), control_steps(None, 0.01), control_steps(1000, 0.01)
    (5, 1, 1)
    """
    return 1 if rate is None else max(1, int(round(1.0 / (rate * dt))))


class Sequence(arena.Controller):
    """Chain controllers; each is reset when it starts and runs at its own rate."""

    rate = None

    def __init__(self, steps: list[dict[str, Any]]) -> None:
        if not steps:
            raise ControllerError("Sequence needs at least one step")
        self.parts = []
        self.rates = []
        for i, spec in enumerate(steps):
            if not isinstance(spec, dict) or "class" not in spec:
                raise ControllerError(f"each Sequence step needs a 'class', got {spec!r}")
            unknown = set(spec) - {"class", "params", "rate"}
            if unknown:
                raise ControllerError(f"Sequence step {i}: keys are class, params, rate; got {sorted(unknown)}")
            part = arena.load_controller(spec["class"], spec.get("params", {}))
            rate = spec.get("rate", part.rate)
            if rate is not None and (isinstance(rate, bool) or not isinstance(rate, (int, float)) or not rate > 0
                                     or not math.isfinite(rate)):
                raise ControllerError(f"Sequence step {i}: rate must be a number > 0 [Hz], got {rate!r}")
            self.parts.append(part)
            self.rates.append(rate)

    def reset(self, robot: arena.RobotInfo) -> None:
        self.robot = robot
        self.dt = robot.dt
        own = max(1, int(round((robot.period or robot.dt) / robot.dt)))
        # each part's period in physics steps: its rate's, rounded up to a multiple of ours
        self.every = [own * -(-control_steps(rate, robot.dt) // own) for rate in self.rates]
        self.infos = [dataclasses.replace(robot, period=n * robot.dt) for n in self.every]
        # Reset every step once now, silently, so that a later step's missing sensor or
        # goal fails at load time (ControllerError) rather than mid-run.
        for part, info in zip(self.parts[1:], self.infos[1:]):
            part.rng = self.rng
            part._event_sink = None
            part.reset(info)
        self.index = 0
        self._start(0, None)

    def _start(self, i: int, n: int | None) -> None:
        part = self.parts[i]
        part.rng = self.rng
        part._event_sink = self._event_sink
        part.reset(self.infos[i])
        self.n_start = n
        self.event("sequence_step", index=i, controller=type(part).__name__)

    def step(self, obs: arena.Observation) -> Any:
        n = int(round(obs.t / self.dt))
        if self.n_start is None:             # the first call: the first part starts now
            self.n_start = n
        if (n - self.n_start) % self.every[self.index]:
            return None                      # not this part's turn: the last command holds
        command = self.parts[self.index].step(obs)
        if isinstance(command, arena.Done) and command.status == "done" and self.index + 1 < len(self.parts):
            self.index += 1
            self._start(self.index, n)
            return self.parts[self.index].step(obs)
        return command

    def finish(self, obs: arena.Observation) -> Any:
        """At max_time: the last part's own answer; an earlier part's means the rest never ran."""
        done = self.parts[self.index].finish(obs)
        if isinstance(done, arena.Done) and done.status == "done" and self.index + 1 < len(self.parts):
            return None
        return done

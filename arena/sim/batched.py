"""Batched controller calls: one :meth:`~arena.Controller.step_many` call for all the robots of
a controller class (and rate) due in a swarm step, in place of one ``step`` call per robot.

A :class:`~arena.sim.swarm.Swarm` keeps the robots whose controller has a batched form
(:func:`batched_form`) in groups by ``(period, step_many)``. In a step each due group is called
once, its robots in index order (running, not driven by hand), with an
:class:`~arena.Observations` whose items are made only when read; the commands come back in
one list and each is given to its robot in the robot's turn of the swarm's loop, as
:meth:`~arena.sim.control.Control._run_controller` would give it. What a step emits for its
robot (``self.event``) is held and recorded in that robot's turn too, so the events keep the
one-by-one order. A robot whose parked drive holds the command it is given again (the same
object: a controller holding its command) costs one identity test in a list, and its turn
is skipped: the drive's check (``holds``) was made the first time it was given that command
parked and stays true while it stays parked (``held``, cleared when it leaves the lot).

If ``step_many`` raises, its group's step is redone one robot at a time with ``step`` (which
ends the robot whose ``step`` raises, with the one-by-one report); the batched call's own
side effects (a controller's state it changed before raising) are not undone.
"""

from __future__ import annotations

from operator import is_
from typing import Any, Callable

import numpy as np

from ..controller import Controller, Observations
from ..observations import refcount
from ..errors import ControllerError
from ..guard import time_limit

__all__ = ["Batches", "batched_form"]

#: a held command no step gives: the robot's drive is not known to hold anything (also what
#: a call that broke the contract returns in place of its commands)
_STALE = object()
_FORMS: dict[type, Callable[..., Any] | None] = {}


def batched_form(controller: Any) -> Callable[..., Any] | None:
    """The controller's ``step_many`` (bound to its class), or None: it is called per robot.

    Only a ``step_many`` written with (or after) the ``step`` in effect counts: a subclass
    that overrides ``step`` alone, or an object with a ``step`` of its own, is called per robot.

    >>> from arena.controllers.basic_motion import Constant
    >>> class Slower(Constant):
    ...     def step(self, obs):
    ...         return self.command._replace(v=self.command.v / 2)
    >>> batched_form(Constant()) is not None, batched_form(Slower())
    (True, None)
    """
    cls = type(controller)
    try:
        form = _FORMS[cls]
    except KeyError:
        form = _FORMS[cls] = _form_of(cls)
    if form is not None and "step" in getattr(controller, "__dict__", ()):
        return None
    return form


def _form_of(cls: type) -> Callable[..., Any] | None:
    if not issubclass(cls, Controller) or getattr(cls, "step_many", None) is None:
        return None
    owner = {name: next(k for k in cls.__mro__ if name in vars(k)) for name in ("step", "step_many")}
    if not issubclass(owner["step_many"], owner["step"]):
        return None
    if not isinstance(vars(owner["step_many"])["step_many"], classmethod):
        raise ControllerError(f"{cls.__module__}.{cls.__qualname__}.step_many must be a classmethod "
                              "(@classmethod def step_many(cls, controllers, observations))")
    return getattr(cls, "step_many")


class Batches:
    """A swarm's groups of robots with batched controllers, their calls and their commands."""

    def __init__(self, swarm: Any) -> None:
        self.swarm, self.sim, self.robots = swarm, swarm.sim, swarm.robots
        n = len(self.robots)
        #: per robot: the command its parked drive is known to hold (given again, it changes nothing)
        self.held = np.full(n, _STALE, dtype=object)
        #: the events of this step's batched calls, per robot index, recorded in its turn
        self.events: dict[int, list[tuple[Any, str, dict]]] = {}
        self._key_of: list[tuple | None] = [None] * n
        self._members: dict[tuple, set[int]] = {}
        self._cache: dict[tuple, tuple] = {}
        self._order: list[tuple] | None = None

    def sync(self, i: int, period: int) -> None:
        """Robot ``i``'s controller, status or goal changed (``period``: 0 without a controller)."""
        self.held[i] = _STALE
        form = batched_form(self.robots[i]._controller) if period else None
        key = (period, form) if form is not None else None
        old = self._key_of[i]
        for k in (old, key):
            self._cache.pop(k, None)   # the cached lists hold the robots' controllers
        if key != old:
            if old is not None:
                self._members[old].discard(i)
                if not self._members[old]:
                    del self._members[old]
            if key is not None:
                self._members.setdefault(key, set()).add(i)
            self._key_of[i] = key
            self._order = None

    def stale(self, rows: list[int]) -> None:
        """These robots' drives left the lot: they are not known to hold anything."""
        self.held[rows] = _STALE

    def _group(self, key: tuple) -> tuple:
        """The group's running robots: their rows (a slice when they are contiguous), robots,
        controllers and names (rebuilt when one's status or controller changes: :meth:`sync`)."""
        group = self._cache.get(key)
        if group is None:
            running = self.swarm.running
            rows = np.array(sorted(i for i in self._members[key] if running[i]), dtype=np.intp)
            robots = [self.robots[i] for i in rows.tolist()]
            at = (slice(int(rows[0]), int(rows[-1]) + 1)
                  if len(rows) and rows[-1] - rows[0] + 1 == len(rows) else rows)
            group = self._cache[key] = (rows, at, robots, [r._controller for r in robots],
                                        tuple(r.name for r in robots))
        return group

    def run(self, steps: int, due: np.ndarray, teleop: Any) -> dict[int, Any] | None:
        """Call the batched controllers due at ``steps``; returns their commands to give, by
        robot index, and clears ``due`` for their robots (those left set run one by one)."""
        if not self._members:
            return None
        if self._order is None:
            self._order = sorted(self._members, key=lambda k: min(self._members[k]))
        swarm, pending = self.swarm, {}
        hand = [self.sim.robot_by_name[n].index for n in teleop if n in self.sim.robot_by_name] if teleop else ()
        for key in self._order:
            period, form = key
            if steps % period:
                continue
            rows, at, robots, controllers, names = self._group(key)
            if len(hand):
                calls = ~np.isin(rows, hand)
                if not calls.all():
                    keep = np.flatnonzero(calls).tolist()
                    rows = at = rows[keep]
                    robots, controllers = [robots[k] for k in keep], [controllers[k] for k in keep]
                    names = tuple(names[k] for k in keep)
            if not len(rows):
                continue
            commands = self._call(form, rows, robots, controllers, names)
            if commands is None:
                continue   # it raised: these robots' steps are run one by one
            due[at] = False
            if commands is _STALE:
                continue   # a broken contract: the robots ended
            same = np.fromiter(map(is_, commands, self.held[at]), dtype=bool, count=len(commands))
            same &= swarm.parked[at]
            if self.events:   # a robot whose step emitted events has them recorded in its turn
                same &= ~np.isin(rows, list(self.events))
            if not same.all():
                changed = np.flatnonzero(~same).tolist()
                pending.update(zip(rows[changed].tolist(), [commands[k] for k in changed]))
        return pending

    def _call(self, form: Callable[..., Any], rows: np.ndarray, robots: list, controllers: list,
              names: tuple[str, ...]) -> Any:
        """The group's commands, or None: ``step_many`` raised (or _STALE: it broke its contract)."""
        sim, swarm = self.sim, self.swarm
        t = sim.t
        view = Observations(t, names, lambda k: robots[k].observe(t),
                            lambda: np.column_stack((swarm.goal_x[rows], swarm.goal_y[rows])))
        events: list[tuple[Any, str, dict]] = []
        sim.emit = lambda kind, robot=None, **data: events.append((robot, kind, data))
        try:
            try:
                if sim.wall_limit is None:
                    commands = form(controllers, view)
                else:
                    with time_limit(sim._call_limit(), sim.wall_limit):
                        commands = form(controllers, view)
            finally:
                del sim.emit
                if refcount(view) > 2:   # kept by the controller: every item keeps this step's values
                    view.freeze()
                else:
                    made = view._made
                    for k in made:
                        obs = made[k]
                        if refcount(obs) > 3:   # the dict's, this loop's and getrefcount's own
                            obs.freeze()
                        else:
                            robots[k]._spare_obs = obs
                    made.clear()
            if not isinstance(commands, (list, tuple)):
                commands = list(commands)
        except KeyboardInterrupt:
            raise
        except BaseException:  # noqa: BLE001 - a user's controller may raise anything: redone one by one
            return None
        if len(commands) != len(robots):
            error = ControllerError(f"{type(controllers[0]).__name__}.step_many returned {len(commands)} "
                                    f"commands for {len(robots)} robots")
            for robot in robots:
                sim._controller_fault(robot, error, "step_many")
            return _STALE
        if events:
            self._hold_events(events, rows, names)
        return commands

    def _hold_events(self, events: list, rows: np.ndarray, names: tuple[str, ...]) -> None:
        """File the events a call emitted under the robot each names (one naming no robot of
        the call goes with the event before it), to be recorded in that robot's turn."""
        position = {name: k for k, name in enumerate(names)}
        k = 0
        for event in events:
            k = position.get(event[0], k)
            self.events.setdefault(int(rows[k]), []).append(event)

    def apply(self, robot: Any, command: Any) -> None:
        """Give ``robot`` its command of this step's batched call, in its turn (after the
        events its step emitted), as ``_run_controller`` does after ``step``."""
        sim = self.sim
        if self.events:
            for name, kind, data in self.events.pop(robot.index, ()):
                sim.emit(kind, robot=name, **data)
        try:
            drive = robot.drive
            if command is not robot.last_command or drive._park is None or not drive.holds(command):
                sim._command(robot, command)
            else:   # parked, given its last command again: nothing changes, nor will it next time
                self.held[robot.index] = command
        except KeyboardInterrupt:
            raise
        except BaseException as exc:  # noqa: BLE001 - as in _run_controller
            sim._controller_fault(robot, exc, "step")


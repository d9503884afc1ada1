"""Hooks: how services (the game, video, views) observe a run without the core knowing them.

Callbacks registered with :meth:`Hooks.on_step`, :meth:`Hooks.on_contact` and
:meth:`Hooks.on_robot_finished`; events recorded with :meth:`Hooks.emit`; a robot's run
ended with :meth:`Hooks.finish` and the whole run with :meth:`Hooks.stop`.
"""

from __future__ import annotations

from typing import Any, Callable

from ..robot import Robot

__all__ = ["Hooks", "MAX_EVENTS"]

#: events a run records at most (later ones are dropped)
MAX_EVENTS = 100_000


class Hooks:
    """The :class:`~arena.sim.Simulation`'s callbacks, events and ends of runs."""

    # hooks: how services (the game, video, views) observe a run ----------------------------
    def on_step(self, callback: Callable[[Any], None]) -> Callable[[Any], None]:
        """Register ``callback(sim)``, called after every physics step (in the order of
        registration, once the step's sensors, goals and zones are done); returns it."""
        self._callbacks.append(callback)
        return callback

    def on_contact(self, callback: Callable[[Any, Robot, str, str], None]) -> Callable:
        """Register ``callback(sim, robot, kind, name)``, called during a physics step when a
        contact of ``robot`` with something begins (``kind``: ``"wall"``, ``"obstacle"``,
        ``"map"``, ``"robot"`` or ``"movable"``, and its name); returns it."""
        self._contact_callbacks.append(callback)
        return callback

    def on_robot_finished(self, callback: Callable[[Any, Robot], None]) -> Callable:
        """Register ``callback(sim, robot)``, called when a robot stops running (its
        ``status`` and ``reason`` are set); returns it."""
        self._finish_callbacks.append(callback)
        return callback

    def finish(self, robot: Robot, status: str, reason: str = "") -> None:
        """End ``robot``'s run with ``status`` (one of :data:`arena.controller.STATUSES`): it
        halts, and a ``finished`` event is recorded."""
        robot.status = status
        robot.reason = reason
        robot.halt()
        self.emit("finished", robot=robot.name, status=status, **({"reason": reason} if reason else {}))
        for callback in self._finish_callbacks:
            callback(self, robot)

    def stop(self) -> None:
        """End the run after this step (a rule ended it, e.g. a match is decided)."""
        self.finished = True

    def emit(self, kind: str, robot: str | None = None, **data: Any) -> None:
        """Record an event at the current time."""
        if len(self.events) < MAX_EVENTS:
            event = {"t": round(self.t, 9), "type": kind}
            if robot is not None:
                event["robot"] = robot
            event.update(data)
            self.events.append(event)

    def _on_robot_contact(self, arbiter, space, data) -> None:
        # The wildcard handler runs once per robot in the pair with that robot's shape first.
        shape_a, shape_b = arbiter.shapes
        owner = self.world.shape_owner.get(shape_a)
        if owner is None or owner[0] != "robot":
            return
        robot = self.robot_by_name[owner[1]]
        robot.collisions += 1
        other = self.world.shape_owner.get(shape_b, ("unknown", "?"))
        if len(self.events) < MAX_EVENTS:
            x, y = robot.body.position
            self.emit("collision", robot=robot.name, with_kind=other[0], with_name=other[1],
                      x=round(x, 6), y=round(y, 6))
        for callback in self._contact_callbacks:
            callback(self, robot, other[0], other[1])

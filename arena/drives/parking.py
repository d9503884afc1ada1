"""Steady drives parked: the steps a swarm skips calling them, counted when they are read.

A drive with fixed wheels, no acceleration limit and no noise that was given no new command
repeats the same step forever (:meth:`~arena.drives.base.Drive.update` on its *steady* path):
the same twist, one more driven step in its :class:`~arena.drives.limits.Limits` (with the
limits of its targets hit again), one more step of wheel angles to integrate. With many
robots those calls are most of the Python a step does, so a simulation may *park* such a
drive: it stops calling ``update`` and, instead, counts the steps on one shared
:class:`ParkingLot` (``lot.ticks``, one per step for every drive parked in it). The drive
settles those steps (the same counts, the same wheel-angle sums in the same order) when it is
read (:attr:`~arena.drives.base.Drive.limits`, ``wheel_angles``) and leaves the lot when it is
changed (a command, ``update``, ``stop``, a new wheel speed or noise), telling the lot
(``lot.woken``) so the simulation calls it again. Every value read is the one the calls
would have given (``tests/test_vector_path.py``). The swarm parks its drives on one lot
ticked once per step; the scalar step gives each robot its own lot, ticked at the robot's
turn (``tests/test_scalar_parking.py``).

>>> from arena.drives import DRIVES
>>> from arena.config.schema import Ctx
>>> from arena.controller import Twist
>>> def drive():
...     d = DRIVES.get("differential")(DRIVES.schemas()["differential"].check(
...         {"wheel_radius": 0.05, "axle_half_length": 0.15}, Ctx(file="doc")))
...     d.command(Twist(0.2, 0.5))
...     return d
>>> called, parked, lot = drive(), drive(), ParkingLot()
>>> for _ in range(3):
...     _ = called.update(0.01)
>>> _ = parked.update(0.01)
>>> parked.park(lot, 0, 0.01)
>>> lot.ticks += 2                       # two steps without a call
>>> parked.limits.steps, parked.wheel_angles.tolist() == called.wheel_angles.tolist()
(3, True)
"""

from __future__ import annotations

__all__ = ["ParkingLot", "Parking"]


class ParkingLot:
    """The steps counted for every drive parked in it, and the drives that left on their own.

    Attributes:
        ticks: steps issued so far (the simulation adds one per step, once the drives it
            calls have been updated); a drive parked at ``since`` owes ``ticks - since``.
        woken: the indices given to :meth:`Parking.park` of the drives that left the lot
            by their own methods (a command, ``stop``...), in the order they left; None for
            a lot made with ``listens=False``, whose user looks at each drive's ``_park``.
    """

    __slots__ = ("ticks", "woken")

    def __init__(self, listens: bool = True) -> None:
        self.ticks = 0
        # None: nobody reads which drives left (the caller checks each drive's ``_park``)
        self.woken: list[int] | None = [] if listens else None


class Parking:
    """The drive side of parking (a base of :class:`~arena.drives.base.Drive`)."""

    #: ``[lot, since, dt, index]`` while parked, else None
    _park: list | None = None

    def parkable(self) -> bool:
        """Whether the next :meth:`update` without a command repeats the last one (its
        steady path): fixed wheels, no acceleration limit, no noise, no Twist to retarget."""
        return self._steady and self._held is None and self._target is self._last_target  # type: ignore[attr-defined]

    def holds(self, command: object) -> bool:
        """Whether :meth:`command` would take ``command`` as it stands: the very command it
        was last given, to a drive without state (the memo in place). A parked drive that
        holds its command stays parked."""
        memo = self._commanded  # type: ignore[attr-defined]
        return (command is self._last_command and self._stateless  # type: ignore[attr-defined]
                and memo is not None and memo[1] == self._max_wheel_speed)  # type: ignore[attr-defined]

    def park(self, lot: ParkingLot, index: int, dt: float) -> None:
        """Stop expecting :meth:`update` calls: from now each ``lot.ticks`` step counts as one
        ``update(dt)`` (call only when :meth:`parkable`)."""
        self._park = [lot, lot.ticks, dt, index]

    def _settle(self) -> None:
        """Count the steps owed since parking (or the last settling), as the calls would have."""
        park = self._park
        lot, since, dt, _ = park  # type: ignore[misc]
        k = lot.ticks - since
        if not k:
            return
        park[1] = lot.ticks  # type: ignore[index]
        limits = self._limits  # type: ignore[attr-defined]
        clips = self._target_clips  # type: ignore[attr-defined]
        if clips:   # the limits of the targets are hit again on each step: stamped one by one
            for _ in range(k):
                limits.steps += 1
                for clip in clips:
                    limits.hit(*clip)
        else:
            limits.steps += k
        if self._pending and dt != self._pending_dt:  # type: ignore[attr-defined]
            self._add_pending()  # type: ignore[attr-defined]
        self._pending_dt = dt
        self._pending += k  # type: ignore[attr-defined]

    def _unpark(self) -> None:
        """Leave the lot (settled first) and say so: the simulation calls :meth:`update` again."""
        self._settle()
        lot, _, _, index = self._park  # type: ignore[misc]
        self._park = None
        if lot.woken is not None:
            lot.woken.append(index)

    def unpark(self) -> None:
        """Leave the lot, settled, without telling it (the simulation's own call)."""
        if self._park is not None:
            self._settle()
            self._park = None

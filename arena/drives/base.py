"""The :class:`Drive` base class shared by every drive system.

A drive turns a controller command (a :class:`~arena.Twist` or its own wheel-level
command) into target wheel speeds, applies the wheel speed and acceleration limits,
integrates its own state (wheel angles for encoders, steering angles) and reports the
body-frame twist the robot should move with. The robot applies that twist through the
control-body pattern (DESIGN §2 step 3), so one mechanism serves all drives.

The per-step state is kept in plain float lists (``_speeds``, ``_angles``, ``_target``):
numpy costs microseconds per operation on 1-4 element arrays, which dominated a step with
many robots. ``wheel_speeds`` and ``wheel_angles`` are read-only numpy copies made on access.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar, Sequence

import numpy as np

from ..config.schema import Field, Number
from ..controller import Twist
from ..errors import ControllerError
from ..kinematics import general_fk

__all__ = ["Drive", "LastResult", "common_fields", "same_state"]


def _frozen(values: list[float]) -> np.ndarray:
    out = np.array(values, dtype=float)
    out.flags.writeable = False   # a copy: writing to it would silently change nothing
    return out


def same_state(a: tuple, b: tuple | None) -> bool:
    """Whether two state tuples are equal bit for bit (the check of a memo key).

    ``==`` calls 0.0 and -0.0 equal, and results can tell them apart (``atan2``, the sign of a
    recorded zero), so zeros also compare their signs. Keep bools and strings in a nested
    tuple: ``False == 0.0`` would send the check down its slower path.

    >>> same_state((1.0, 0.0, ("locked",)), (1.0, 0.0, ("locked",))), same_state((0.0,), (-0.0,))
    (True, False)
    """
    if b is None or a != b:
        return False
    if 0.0 not in a:
        return True
    return all(x != 0.0 or math.copysign(1.0, x) == math.copysign(1.0, y) for x, y in zip(a, b))


class LastResult:
    """The result of a computation for the last key it was asked for (compared with
    :func:`same_state`): a drive's state often holds still for many steps (brakes locked,
    steering settled, a controller holding its command), and then so do its kinematics.

    >>> memo = LastResult()
    >>> memo.get((1.0,)) is None, memo.put((1.0,), "twist"), memo.get((1.0,)), memo.get((2.0,))
    (True, 'twist', 'twist', None)
    """

    __slots__ = ("key", "value")

    def __init__(self) -> None:
        self.key: tuple | None = None
        self.value: Any = None

    def get(self, key: tuple) -> Any:
        """The stored value if ``key`` is the stored key, else ``None``."""
        return self.value if same_state(key, self.key) else None

    def put(self, key: tuple, value: Any) -> Any:
        """Store ``value`` for ``key``; returns ``value``."""
        self.key, self.value = key, value
        return value


def common_fields() -> dict[str, Field]:
    """YAML keys every drive accepts."""
    return {
        "max_wheel_speed": Field(Number(gt=0), 20.0, "[rad/s] wheel speed limit"),
        "max_wheel_accel": Field(Number(gt=0, allow_inf=True), float("inf"),
                                 "[rad/s^2] wheel acceleration limit (inf: none)"),
    }


class Drive:
    """Base of all drives. Subclasses define the wheel names and the kinematics hooks."""

    type_name: ClassVar[str] = "drive"
    wheel_names: ClassVar[tuple[str, ...]] = ()
    command_type: ClassVar[type] = tuple
    #: How the robot moves, for controllers that shape a Twist to the drive: ``"holonomic"``
    #: (any ``(v, vy, omega)`` at once), ``"car"`` (turns only while moving: a smallest turning
    #: circle) or ``"differential"`` (``(v, omega)``, turning in place; sideways motion is
    #: infeasible or waits for wheels to re-align first).
    motion: ClassVar[str] = "differential"
    #: Re-run the inverse kinematics of the last Twist every step (drives whose wheel speeds
    #: for a twist depend on state that moves, like pod or axle angles being steered).
    retarget_twist: ClassVar[bool] = False
    #: numeric drive state recorded as extra trajectory columns (after t, x, y, theta)
    state_columns: ClassVar[tuple[str, ...]] = ()
    #: The target wheel speeds (and ``twist_feasible``) of a command depend on the command,
    #: the drive's fixed parameters and :meth:`command_state` only, and (for drives without
    #: :meth:`update_state`) the body twist on the wheel speeds only: the same command object
    #: again (a controller holding its command) with that state unchanged reuses the last
    #: targets, and unchanged wheel speeds the last twist, instead of redoing the kinematics.
    pure_commands: ClassVar[bool] = False
    _has_update_state: ClassVar[bool] = False   # the class overrides update_state
    _has_command_state: ClassVar[bool] = False   # the class overrides command_state

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        cls._has_update_state = cls.update_state is not Drive.update_state
        cls._has_command_state = cls.command_state is not Drive.command_state

    def __init__(self, params: dict[str, Any]) -> None:
        self.params = params
        n = len(self.wheel_names)
        self.max_wheel_speed = float(params["max_wheel_speed"])
        self.max_wheel_accel = float(params.get("max_wheel_accel", float("inf")))
        self._n = n
        self._speeds: list[float] = [0.0] * n     # wheel speeds [rad/s]
        self._angles: list[float] = [0.0] * n     # integrated wheel angles [rad]
        self._target: list[float] = [0.0] * n     # limited target wheel speeds [rad/s]
        self.twist_feasible = True
        self.twist = (0.0, 0.0, 0.0)
        self._twist_cmd: Twist | None = None
        self._fresh = False    # a command arrived since the last update (no need to retarget)
        # (command, max_wheel_speed, command_state or None, target, twist_feasible)
        self._memo: tuple | None = None
        self._last_command: Any = None   # the command of the last full command() call
        self._fk_memo: tuple | None = None   # (target the speeds were copied from, twist)

    # wheel state -----------------------------------------------------------------------------------
    @property
    def wheel_speeds(self) -> np.ndarray:
        """Current wheel speeds [rad/s] in :attr:`wheel_names` order (a read-only copy)."""
        return _frozen(self._speeds)

    @wheel_speeds.setter
    def wheel_speeds(self, values: Any) -> None:
        self._speeds = [float(v) for v in np.asarray(values, dtype=float).reshape(self._n)]
        self._fk_memo = None

    @property
    def wheel_angles(self) -> np.ndarray:
        """Integrated wheel angles [rad] in :attr:`wheel_names` order (a read-only copy)."""
        return _frozen(self._angles)

    @wheel_angles.setter
    def wheel_angles(self, values: Any) -> None:
        self._angles = [float(v) for v in np.asarray(values, dtype=float).reshape(self._n)]

    # kinematics hooks (override) --------------------------------------------------------------
    def twist_to_wheels(self, twist: Twist) -> np.ndarray:
        """Inverse kinematics: target wheel speeds for a body twist (before limits)."""
        raise NotImplementedError

    def body_twist(self, wheel_speeds: Sequence[float]) -> tuple[float, float, float]:
        """Forward kinematics: body-frame ``(vx, vy, omega)`` for the given wheel speeds
        (any sequence of floats: :meth:`update` passes a list, callers may pass an array)."""
        raise NotImplementedError

    def wheels_from_command(self, command: Any) -> np.ndarray:
        """Target wheel speeds from this drive's wheel-level command."""
        if not isinstance(command, self.command_type):
            raise ControllerError(
                f"{self.type_name} drive expects arena.Twist or {self.command_type.__name__}"
                f"({', '.join(self.wheel_names)}), got {command!r}")
        return np.array([float(v) for v in command], dtype=float)

    def update_state(self, dt: float) -> None:
        """Integrate extra state (steering or pod angles); nothing for fixed wheels."""

    def command_state(self) -> tuple:
        """The drive state a command reads or sets besides the targets (steering target, pod
        or axle angles, brakes; discrete values in a nested tuple), for the memo of
        :attr:`pure_commands`: a repeated command is reused only while this is unchanged,
        and only once it left this unchanged itself; ``()`` for fixed wheels."""
        return ()

    def wheel_model(self) -> tuple[list, list[float]] | None:
        """The drive as general-model wheels (:class:`arena.kinematics.Wheel`) at the current
        state and the speeds of its driven wheels [rad/s], for the slip; ``None``: no model."""
        return None

    def slip(self) -> float:
        """How inconsistent the wheel speeds are [m/s]: the least-squares residual of ch. 13."""
        model = self.wheel_model()
        if model is None:
            return 0.0
        return general_fk(*model)[1]

    # shared mechanism ---------------------------------------------------------------------------
    def _twist_targets(self, twist: Twist) -> Any:
        """:meth:`twist_to_wheels`, as a list of floats where a drive has a cheaper way
        (the hot path: a controller commands a twist every step); same values."""
        return self.twist_to_wheels(twist)

    def command(self, command: Any) -> None:
        """Accept a controller command; raises :class:`ControllerError` for a wrong shape."""
        memo = self._memo
        if (memo is not None and memo[0] is command and memo[1] == self.max_wheel_speed
                and (memo[2] is None or same_state(self.command_state(), memo[2]))):
            self._target = memo[3]
            if isinstance(command, Twist):   # twist_to_wheels sets it; wheel commands keep it
                self._twist_cmd, self.twist_feasible = command, memo[4]
            else:
                self._twist_cmd = None
            self._fresh = True
            return
        self._memo = None
        stateful = self.pure_commands and self._has_command_state
        # A state-dependent memo pays off only for a command that repeats: only then look
        # at the state (a controller sending a new command every step pays nothing).
        repeat = stateful and command is self._last_command
        before = self.command_state() if repeat else None
        if isinstance(command, Twist):
            target = self._twist_targets(command)
            self._twist_cmd = command
        else:
            target = self.wheels_from_command(command)
            self._twist_cmd = None
        # plain floats: numpy reductions cost microseconds on 2-6 wheel arrays (the hot path)
        if type(target) is list:
            values = target if len(target) == self._n else [math.nan]
        else:
            values = target.tolist() if target.shape == (self._n,) else [math.nan]
        if not all(map(math.isfinite, values)):
            raise ControllerError(f"{self.type_name} drive: command {command!r} gives wheel speeds "
                                  f"{np.asarray(target)}")
        peak = float(max(map(abs, values), default=0.0))
        if peak > self.max_wheel_speed:
            # Scale every wheel by one factor: the path curvature is kept, only speed drops.
            scale = self.max_wheel_speed / peak
            values = [v * scale for v in values]
        self._target = values
        self._fresh = True
        self._last_command = command
        if repeat:
            after = self.command_state()
            if same_state(after, before):   # a fixed point: repeating it changes no state
                self._memo = (command, self.max_wheel_speed, after, values, self.twist_feasible)
        elif self.pure_commands and not stateful:
            self._memo = (command, self.max_wheel_speed, None, values, self.twist_feasible)

    def stop(self) -> None:
        self._target = [0.0] * self._n
        self._twist_cmd = None

    def update(self, dt: float) -> tuple[float, float, float]:
        """Advance one physics step; returns the body-frame twist ``(vx, vy, omega)``."""
        if self.retarget_twist and self._twist_cmd is not None and not self._fresh:
            self.command(self._twist_cmd)
        self._fresh = False
        if math.isfinite(self.max_wheel_accel):
            step = self.max_wheel_accel * dt
            # elementwise as np.clip(target - speeds, -step, step) was: the same floats
            self._speeds = [w + max(-step, min(step, t - w)) for w, t in zip(self._speeds, self._target)]
        else:
            target, fk = self._target, self._fk_memo
            if fk is not None and fk[0] is target:   # speeds = this very target since last step
                self._angles = [a + w * dt for a, w in zip(self._angles, self._speeds)]
                self.twist = fk[1]
                return self.twist
            self._speeds = list(target)
        if self._has_update_state:
            self.update_state(dt)
        self._angles = [a + w * dt for a, w in zip(self._angles, self._speeds)]
        self.twist = self.body_twist(self._speeds)
        if self.pure_commands and not self._has_update_state:
            self._fk_memo = (self._target, self.twist) if not math.isfinite(self.max_wheel_accel) else None
        return self.twist

    def state(self) -> dict[str, Any]:
        """Drive state for observations and recordings (wheel speeds, plus subclass state)."""
        return {"wheel_speeds": list(self._speeds), "twist_feasible": self.twist_feasible,
                "slip": self.slip()}

    def state_row(self) -> tuple[float, ...]:
        """The values of :attr:`state_columns` now (for the recorded trajectory)."""
        return ()

    def max_speed(self) -> float:
        """The fastest forward speed this drive can reach [m/s]."""
        raise NotImplementedError

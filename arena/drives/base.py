"""The :class:`Drive` base class shared by every drive system, and the contract a drive meets.

A drive turns a controller command (a :class:`~arena.Twist` or its own wheel-level
command) into target wheel speeds, applies the wheel speed and acceleration limits,
integrates its own state (wheel angles for encoders, steering angles) and reports the
body-frame twist the robot should move with. The robot applies that twist through the
control-body pattern, so one mechanism serves all drives.

A drive states three pure functions of its inputs and of its own state (what
:meth:`Drive.state_key` returns: steering angle, pod or axle angles, brakes; nothing for
fixed wheels):

- :meth:`Drive.targets`: target wheel speeds [rad/s] for a command (a command may also set
  what the drive holds: a steering target, the brakes);
- :meth:`Drive.twist`: the body twist ``(vx, vy, omega)`` for wheel speeds;
- :meth:`Drive.state_key`: that state, as a tuple.

A drive whose own state moves over a step (steering towards its target, pods and axles
swung by their wheels) also overrides :meth:`Drive.advance`. One helper holds every
memo (:class:`~arena.drives.memo.Memo`: the last key and its result, keys compared bit for
bit): the base remembers a command the drive is given again in a state it left unchanged
(a controller holding its command) and the twist of fixed wheels at unchanged speeds; a
drive with expensive kinematics remembers them for (speeds, ``state_key()``).

The per-step state is kept in plain float lists (``_speeds``, ``_angles``, ``_target``):
numpy costs microseconds per operation on 1-4 element arrays, which dominated a step with
many robots. ``wheel_speeds`` and ``wheel_angles`` are read-only numpy copies made on access.
"""

from __future__ import annotations

import itertools
import math
from typing import Any, ClassVar, Sequence

import numpy as np

from ..config.schema import Bool, Field, Mapping, Number
from ..controller import Twist
from ..errors import ControllerError
from ..kinematics import general_fk
from .limits import Limits
from .memo import same_state
from .parking import Parking

__all__ = ["Drive", "common_fields", "NOISE_DEFAULT"]

#: ``drive.noise`` off: no wheel speed noise, no slip
NOISE_DEFAULT = {"sigma": 0.0, "slip": 0.0}

NOISE = Mapping({
    "sigma": Field(Number(ge=0, le="10000 rad/s"), 0.0, "[rad/s] standard deviation of Gaussian noise added to each wheel's "
                                      "speed every step (McGough §3.13)"),
    "slip": Field(Number(ge=0, lt=1), 0.0, "relative standard deviation of each wheel's delivered speed: "
                                           "the wheel turns at (1 + e) times its speed, e ~ N(0, slip^2)"),
}, name="drive noise")


def _frozen(values: list[float]) -> np.ndarray:
    out = np.array(values, dtype=float)
    out.flags.writeable = False   # a copy: writing to it would silently change nothing
    return out


def common_fields() -> dict[str, Field]:
    """YAML keys every drive accepts."""
    return {
        "max_wheel_speed": Field(Number(gt=0, le="10000 rad/s"), 20.0, "[rad/s] wheel speed limit"),
        "max_wheel_accel": Field(Number(gt=0, allow_inf=True), float("inf"),
                                 "[rad/s^2] wheel acceleration limit (inf: none)"),
        "ideal": Field(Bool(), False, "the book's discrete kinematics: wheels and steering take their "
                                      "targets at once and the body moves with the drive's twist exactly "
                                      "(no acceleration limits); contacts still act"),
        "noise": Field(NOISE, dict(NOISE_DEFAULT), "{sigma, slip}: actuator noise on the wheel speeds"),
    }


class Drive(Parking):
    """Base of all drives: the contract (:meth:`targets`, :meth:`twist`, :meth:`state_key`,
    and :meth:`advance` for drives with moving state) and the mechanism around it."""

    type_name: ClassVar[str] = "drive"
    wheel_names: ClassVar[tuple[str, ...]] = ()
    #: the drive's wheel-level command (a NamedTuple of wheel speeds, and brakes or steering)
    command_type: ClassVar[type] = tuple
    #: How the robot moves, for controllers that shape a Twist to the drive: ``"holonomic"``
    #: (any ``(v, vy, omega)`` at once), ``"car"`` (turns only while moving: a smallest turning
    #: circle) or ``"differential"`` (``(v, omega)``, turning in place; sideways motion is
    #: infeasible or waits for wheels to re-align first).
    motion: ClassVar[str] = "differential"
    #: The wheel speeds a Twist needs depend on state that moves (pod or axle angles being
    #: steered): a Twist the controller holds is turned into targets again every step.
    retarget_twist: ClassVar[bool] = False
    #: numeric drive state recorded as extra trajectory columns (after t, x, y, theta)
    state_columns: ClassVar[tuple[str, ...]] = ()

    def __init__(self, params: Any) -> None:
        self.params = params
        n = len(self.wheel_names)
        self.max_wheel_speed = float(params["max_wheel_speed"])
        #: ideal kinematics (``drive.ideal``): no acceleration or rate limit acts; the robot
        #: sets its body's velocity to the twist
        self.ideal = bool(params.get("ideal", False))
        self.max_wheel_accel = (float("inf") if self.ideal
                                else float(params.get("max_wheel_accel", float("inf"))))
        noise = params.get("noise") or NOISE_DEFAULT
        self.noise_sigma = self.noise_slip = 0.0
        self._noisy = False
        self.set_noise(float(noise["sigma"]), float(noise["slip"]))
        #: the drive's random stream (the simulation gives each robot's drive its own)
        self.rng: np.random.Generator | None = None
        self._limits = Limits()
        self._clips: list[tuple[str, float, str]] = []     # limits hit by the command being turned
        self._target_clips: tuple = ()   # ... and those of the targets in effect, hit every step
        self._n = n
        self._speeds: list[float] = [0.0] * n     # wheel speeds [rad/s]
        self._angles: list[float] = [0.0] * n     # integrated wheel angles [rad]
        self._target: list[float] = [0.0] * n     # limited target wheel speeds [rad/s]
        #: whether the last Twist command can be driven as asked (set by :meth:`targets`)
        self.twist_feasible = True
        #: the body-frame twist ``(vx, vy, omega)`` of the last step
        self.velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self._held: Twist | None = None   # a Twist to turn into targets again each step
        self._fresh = False               # a command arrived since the last update
        # the last command, and what it gave when it was a fixed point (repeated, it changed
        # no state): (state_key, max_wheel_speed, limited targets, twist_feasible, limits hit)
        self._last_command: Any = None
        self._commanded: tuple | None = None
        # fixed wheels with no acceleration limit move with the twist of their targets alone:
        # while the targets are the very list of the last step, so are the speeds and the twist
        self._last_target: list[float] | None = None
        self._steady = False
        self._set_steady()
        # steady steps whose wheel angles are not yet integrated (each adds speed x dt, done
        # when the angles are read: the same sums in the same order) and their dt
        self._pending = 0
        self._pending_dt = 0.0
        #: the drive has no state of its own (:meth:`state_key` is the base's ``()``)
        self._stateless = type(self).state_key is Drive.state_key

    @property
    def max_wheel_speed(self) -> float:
        """[rad/s] The wheel speed limit; set between steps, it acts from the next command (unparked)."""
        return self._max_wheel_speed

    @max_wheel_speed.setter
    def max_wheel_speed(self, value: float) -> None:
        if self._park is not None:
            self._unpark()
        self._max_wheel_speed = float(value)

    def _set_steady(self) -> None:
        self._steady = (type(self).advance is Drive.advance and not math.isfinite(self.max_wheel_accel)
                        and not self._noisy)

    def set_noise(self, sigma: float, slip: float = 0.0) -> None:
        """Set the actuator noise (``drive.noise``): ``sigma`` [rad/s] added to each wheel's
        speed and ``slip``, the relative spread of what it delivers; ``0, 0``: none (the
        noise-free run of a noise study)."""
        self.noise_sigma, self.noise_slip = float(sigma), float(slip)
        self._noisy = self.noise_sigma > 0.0 or self.noise_slip > 0.0
        if self._park is not None:
            self._unpark()
        if hasattr(self, "_last_target"):
            self._set_steady()

    # the contract (override) ---------------------------------------------------------------
    def targets(self, command: Any) -> list[float]:
        """Target wheel speeds [rad/s] for ``command`` (before the speed limit), in
        :attr:`wheel_names` order. The base reads a wheel-level command as its speeds; a
        drive handles a :class:`~arena.Twist` (and sets ``twist_feasible``)."""
        return [float(v) for v in command[:self._n]]

    def twist(self, speeds: Sequence[float]) -> tuple[float, float, float]:
        """Forward kinematics: body-frame ``(vx, vy, omega)`` for wheel speeds [rad/s] at the
        drive's current state (a pure function of ``speeds`` and :meth:`state_key`)."""
        raise NotImplementedError

    def state_key(self) -> tuple:
        """The drive's own state that :meth:`targets` and :meth:`twist` read (steering,
        pod or axle angles, brakes; discrete values in a nested tuple); ``()``: none."""
        return ()

    def advance(self, speeds: list[float], dt: float) -> tuple[float, float, float]:
        """Move the drive's own state over one physics step at wheel speeds ``speeds`` and
        return the step's body twist. Fixed wheels have no state: the twist at the speeds."""
        return self.twist(speeds)

    # optional ---------------------------------------------------------------------------------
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

    def max_turn_rate(self) -> float:
        """The fastest turn this drive can make [rad/s], for the physics sub-step count: the
        largest ``|omega|`` of :meth:`twist` with every wheel at plus or minus
        ``max_wheel_speed`` (at the drive's current state; a steered drive overrides it)."""
        w = self.max_wheel_speed
        if not self._n:
            return 0.0
        return max(abs(self.twist([s * w for s in signs])[2])
                   for signs in itertools.product((-1.0, 1.0), repeat=min(self._n, 8)))

    @property
    def limits(self) -> Limits:
        """Which limits cut the commands, on how many steps (:class:`~arena.drives.limits.Limits`)."""
        if self._park is not None:
            self._settle()
        return self._limits

    # wheel state -----------------------------------------------------------------------------------
    @property
    def wheel_speeds(self) -> np.ndarray:
        """Current wheel speeds [rad/s] in :attr:`wheel_names` order (a read-only copy)."""
        return _frozen(self._speeds)

    @wheel_speeds.setter
    def wheel_speeds(self, values: Any) -> None:
        if self._park is not None:
            self._unpark()
        self._integrate()
        self._speeds = [float(v) for v in np.asarray(values, dtype=float).reshape(self._n)]
        self._last_target = None

    @property
    def wheel_angles(self) -> np.ndarray:
        """Integrated wheel angles [rad] in :attr:`wheel_names` order (a read-only copy)."""
        self._integrate()
        return _frozen(self._angles)

    @wheel_angles.setter
    def wheel_angles(self, values: Any) -> None:
        if self._park is not None:
            self._settle()
        self._pending = 0
        self._angles = [float(v) for v in np.asarray(values, dtype=float).reshape(self._n)]

    def _integrate(self) -> None:
        """Add the wheel angles of the steady steps not yet integrated, one step at a time."""
        if self._park is not None:
            self._settle()
        if self._pending:
            self._add_pending()

    def _add_pending(self) -> None:
        k = self._pending
        if k:
            dt, speeds, angles = self._pending_dt, self._speeds, self._angles
            for _ in range(k):
                angles = [a + w * dt for a, w in zip(angles, speeds)]
            self._angles = angles
            self._pending = 0

    # the mechanism ----------------------------------------------------------------------------
    def command(self, command: Any) -> None:
        """Accept a controller command; raises :class:`ControllerError` for a wrong shape.

        A command the drive has just been given again, in a state it left unchanged (a
        controller holding its command), takes the same targets without recomputing them.
        """
        if not isinstance(command, (Twist, self.command_type)):
            fields = getattr(self.command_type, "_fields", self.wheel_names)
            raise ControllerError(
                f"{self.type_name} drive expects arena.Twist or {self.command_type.__name__}"
                f"({', '.join(fields)}), got {command!r}")
        if self._park is not None:
            self._unpark()
        last = self._last_command
        if command is last and self._stateless:
            # the very command again, to a drive without state: the targets, feasibility,
            # limits hit and held Twist it gave last time are in place (stop() clears the memo)
            memo = self._commanded
            if memo is not None and memo[1] == self._max_wheel_speed:
                self._fresh = True
                return
        # The state is looked at only for a command that repeats the last one (a controller
        # holding its command): a command that changes every step pays nothing for the memo.
        repeat = last is command or (type(last) is type(command) and same_state(command, last))
        self._last_command = command
        memo = self._commanded
        state = self.state_key() if repeat else None
        if repeat and memo is not None and same_state(state, memo[0]) and memo[1] == self._max_wheel_speed:
            self._target, self.twist_feasible, self._target_clips = memo[2], memo[3], memo[4]
        else:
            if self._clips:
                self._clips = []
            self._target = self._limited(command)
            self._target_clips = tuple(self._clips)
            # only a fixed point is remembered: given in that state, the command changed nothing
            after = self.state_key() if repeat else None
            self._commanded = ((after, self._max_wheel_speed, self._target, self.twist_feasible,
                                self._target_clips)
                               if repeat and same_state(after, state) else None)
        self._held = command if self.retarget_twist and isinstance(command, Twist) else None
        self._fresh = True

    def _limited(self, command: Any) -> list[float]:
        """The command's targets, checked and scaled to the wheel speed limit."""
        target = self.targets(command)
        values = [float(v) for v in target] if len(target) == self._n else [math.nan]
        if not all(map(math.isfinite, values)):
            raise ControllerError(f"{self.type_name} drive: command {command!r} gives wheel speeds "
                                  f"{np.asarray(target)}")
        peak = float(max(map(abs, values), default=0.0))
        if peak > self.max_wheel_speed:
            # Scale every wheel by one factor: the path curvature is kept, only speed drops.
            self.clipped("max_wheel_speed", peak - self.max_wheel_speed, "rad/s")
            scale = self.max_wheel_speed / peak
            values = [v * scale for v in values]
        return values

    def clipped(self, limit: str, excess: float, unit: str) -> None:
        """Called by :meth:`targets` when a limit cuts the command being turned into targets
        (``excess``: how far over, in ``unit``): it counts on every step those targets hold."""
        self._clips.append((limit, float(excess), unit))

    def stop(self) -> None:
        if self._park is not None:
            self._unpark()
        self._target = [0.0] * self._n
        self._target_clips = ()
        self._held = None
        self._last_command = self._commanded = None

    def update(self, dt: float) -> tuple[float, float, float]:
        """Advance one physics step; returns the body-frame twist ``(vx, vy, omega)``."""
        if self._park is not None:
            self._unpark()
        limits = self._limits
        limits.steps += 1
        if self._held is not None and not self._fresh:
            self.command(self._held)
        self._fresh = False
        target = self._target
        for clip in self._target_clips:
            limits.hit(*clip)
        if self._steady and target is self._last_target:
            if self._pending and dt != self._pending_dt:
                self._integrate()
            self._pending_dt = dt
            self._pending += 1       # the wheel angles advance when read (_integrate)
            return self.velocity
        if self._pending:
            self._integrate()
        if math.isfinite(self.max_wheel_accel):
            step = self.max_wheel_accel * dt
            speeds = self._speeds
            gap = max([abs(t - w) for w, t in zip(speeds, target)], default=0.0)
            if gap > step:
                limits.hit("max_wheel_accel", gap / dt - self.max_wheel_accel, "rad/s^2")
            # elementwise as np.clip(target - speeds, -step, step) was: the same floats
            self._speeds = [w + max(-step, min(step, t - w)) for w, t in zip(speeds, target)]
        else:
            self._speeds = list(target)
        # the wheels deliver their speeds with the actuator noise, if any (McGough §3.13)
        delivered = self._delivered(self._speeds) if self._noisy else self._speeds
        self.velocity = self.advance(delivered, dt)
        self._last_target = target
        self._angles = [a + w * dt for a, w in zip(self._angles, delivered)]
        return self.velocity

    def _delivered(self, speeds: list[float]) -> list[float]:
        """The wheel speeds the wheels deliver this step: ``(1 + slip·e1) w + sigma·e2`` with
        ``e1, e2 ~ N(0, 1)`` per wheel from the drive's own stream (always ``2 n`` draws, so
        the stream does not depend on the speeds)."""
        if self.rng is None:
            self.rng = np.random.default_rng(0)
        e = self.rng.standard_normal(2 * self._n).tolist()
        n, sigma, slip = self._n, self.noise_sigma, self.noise_slip
        return [w * (1.0 + slip * e[i]) + sigma * e[n + i] for i, w in enumerate(speeds)]

    # the contract, as arrays (for callers outside the step loop) ----------------------------
    def twist_to_wheels(self, twist: Twist) -> np.ndarray:
        """:meth:`targets` of a Twist as an array (before the speed limit)."""
        return np.array(self.targets(twist), dtype=float)

    def body_twist(self, wheel_speeds: Sequence[float]) -> tuple[float, float, float]:
        """:meth:`twist` of any sequence of wheel speeds."""
        return self.twist([float(w) for w in wheel_speeds])

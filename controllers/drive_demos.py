"""Scripted controllers for the drive demos in ``worlds/drives/`` (McGough §5.4, §13.5–13.6).

- :class:`Script`: a timed list of commands (Twists or any drive's wheel-level command).
- :class:`DDDFig138`: the DDD wheel inputs of Fig. 13.8 with free pivots (§13.5).
- :class:`DDDLockedTurn`: free the DDD pivots, turn the pods to ±θ, lock them and drive the
  circle with wheel speeds from the general wheel model (consistent: no slip).
- :class:`FWSSixStep`: the six-step brake sequence of §13.6 that turns the four-wheel
  steer robot without a full stop.

All are open loop in the world (no pose feedback); the pod and axle controllers read the
drive state in ``obs.drive`` (the pivot angles a real robot reads from its pivot encoders).
"""

from __future__ import annotations

import bisect
import math
from typing import Any

import numpy as np

import arena
from arena.drives import AckermannCommand, DDDCommand, FWSCommand, MecanumWheels
from arena.errors import ControllerError
from arena.kinematics import (Wheel, ddd_wheels, fws_axle_angles, general_ik, point_velocity, rolling_speeds,
                              sliding_row)

__all__ = ["Script", "DDDFig138", "DDDLockedTurn", "FWSSixStep", "parse_step", "scale_rates"]

_WHEEL_COMMANDS = {
    "mecanum": (MecanumWheels, ("fl", "fr", "bl", "br")),
    "ackermann": (AckermannCommand, ("speed", "steer_deg")),
    "ddd": (DDDCommand, ("a", "b", "c", "d", "front", "rear")),
    "fws": (FWSCommand, ("fl", "fr", "rl", "rr", "brakes")),
    "wheels": (arena.Wheels, ("right", "left")),
}


def parse_step(step: Any, i: int) -> tuple[float, Any]:
    """``(duration, command)`` from one script step such as ``{duration: 2, twist: {v: 0.3}}``.

    >>> parse_step({"duration": 1.5, "ackermann": {"speed": 10, "steer_deg": 30}}, 0)
    (1.5, AckermannCommand(speed=10.0, steer=0.5235987755982988))
    """
    if not isinstance(step, dict) or "duration" not in step:
        raise ControllerError(f"Script step {i} needs a 'duration' and one command, got {step!r}")
    kinds = [k for k in step if k != "duration"]
    if len(kinds) != 1 or kinds[0] not in (*_WHEEL_COMMANDS, "twist"):
        raise ControllerError(f"Script step {i} needs exactly one of twist, {', '.join(_WHEEL_COMMANDS)}; "
                              f"got {', '.join(kinds) or 'none'}")
    kind, body = kinds[0], step[kinds[0]]
    if not isinstance(body, dict):
        raise ControllerError(f"Script step {i}: {kind} must be a mapping, got {body!r}")
    if kind == "twist":
        unknown = set(body) - {"v", "omega", "vy"}
        if unknown:
            raise ControllerError(f"Script step {i}: twist keys are v, omega, vy; got {sorted(unknown)}")
        command: Any = arena.Twist(float(body.get("v", 0.0)), float(body.get("omega", 0.0)),
                                   float(body.get("vy", 0.0)))
    else:
        cls, keys = _WHEEL_COMMANDS[kind]
        unknown = set(body) - set(keys)
        if unknown:
            raise ControllerError(f"Script step {i}: {kind} keys are {', '.join(keys)}; got {sorted(unknown)}")
        values = []
        for key in keys:
            value = body.get(key, None if key in ("front", "rear", "brakes") else 0.0)
            if key.endswith("_deg"):
                value = math.radians(value)
            elif key not in ("front", "rear", "brakes"):
                value = float(value)
            values.append(value)
        command = cls(*values)
    return float(step["duration"]), command


#: numeric command fields that are positions, not rates: never scaled
_HELD_FIELDS = frozenset({"steer"})


def scale_rates(command: Any, factor: float) -> Any:
    """``command`` with its rate fields (speeds) times ``factor``; positions (a steering
    angle) and brake states unchanged.

    >>> scale_rates(AckermannCommand(10.0, 0.3), 0.5)
    AckermannCommand(speed=5.0, steer=0.3)
    >>> scale_rates(arena.Twist(0.4, 1.0), 0.5)
    Twist(v=0.2, omega=0.5, vy=0.0)
    """
    if factor == 1.0:
        return command
    fields = type(command)._fields
    return type(command)(*(float(v) * factor if isinstance(v, (int, float)) and not isinstance(v, bool)
                           and name not in _HELD_FIELDS else v for name, v in zip(fields, command)))


class Script(arena.Controller):
    """Send each step's command for its duration, then finish with ``Done("done")``.

    Params: ``steps``: a list of ``{duration: s, <kind>: {...}}`` where kind is ``twist``
    (v, omega, vy), ``wheels`` (right, left), ``mecanum`` (fl, fr, bl, br), ``ackermann``
    (speed, steer_deg), ``ddd`` (a, b, c, d, front, rear) or ``fws`` (fl, fr, rl, rr,
    brakes); speeds in rad/s. An event ``script_step`` marks each step.

    Durations are kept exactly, not rounded up to control steps: each step ends on the
    control step nearest its exact end time (measured from the script's start, so the
    rounding never accumulates), and its speeds are scaled by duration / (its control steps
    × period), so each step moves and turns exactly what its duration says: a 1.5708 s
    turn at 1 rad/s turns 1.5708 rad, not 1.58 (the scale is within period / (2 ·
    duration) of 1; a step shorter than half a period still gets one control step). The
    script runs every physics step by default; with a ``rate`` its period is longer.
    """

    def __init__(self, steps: list[dict[str, Any]]) -> None:
        if not steps:
            raise ControllerError("Script needs at least one step")
        self.steps = [parse_step(s, i) for i, s in enumerate(steps)]
        for i, (duration, _) in enumerate(self.steps):
            if not duration > 0 or not math.isfinite(duration):
                raise ControllerError(f"Script step {i}: duration must be a number > 0, got {duration!r}")
        self.ends = np.cumsum([d for d, _ in self.steps])
        self.total = float(self.ends[-1])

    def reset(self, robot: arena.RobotInfo) -> None:
        self.period = robot.period or robot.dt
        # the control step at which each step ends, and its command scaled to that span
        self.k_ends: list[int] = []
        self.commands: list[Any] = []
        k0 = 0
        for (duration, command), end in zip(self.steps, self.ends):
            k1 = max(k0 + 1, int(round(float(end) / self.period)))
            self.k_ends.append(k1)
            self.commands.append(scale_rates(command, duration / ((k1 - k0) * self.period)))
            k0 = k1
        self.t0: float | None = None
        self.index = -1

    def _control_step(self, t: float) -> int:
        assert self.t0 is not None
        return int(round((t - self.t0) / self.period))

    def step(self, obs: arena.Observation) -> Any:
        if self.t0 is None:
            self.t0 = obs.t
        i = bisect.bisect_right(self.k_ends, self._control_step(obs.t))
        if i >= len(self.steps):
            return arena.Done("done", "script finished")
        if i != self.index:
            self.index = i
            self.event("script_step", index=i)
        return self.commands[i]

    def finish(self, obs: arena.Observation) -> Any:
        """The run stopped at max_time: done if the last step has had all its control steps."""
        if self.t0 is not None and self._control_step(obs.t) >= self.k_ends[-1]:
            return arena.Done("done", "script finished")
        return None


class DDDFig138(arena.Controller):
    """The DDD wheel inputs of Fig. 13.8 (§13.5), free pivots, ``0 <= t <= duration``.

    V_A, V_B = s (5t − t² + 1.5 ∓ sin t), V_C, V_D = s ((5t − t²) cos α / cos β ± sin t),
    wheel ground speeds scaled by ``scale`` (s) and divided by the wheel radius.
    """

    def __init__(self, scale: float = 0.1, duration: float = 5.0) -> None:
        self.scale, self.duration = scale, duration

    def reset(self, robot: arena.RobotInfo) -> None:
        if robot.drive["type"] != "ddd":
            raise ControllerError(f"DDDFig138 needs a ddd drive, robot {robot.name!r} has {robot.drive['type']}")
        self.r = robot.drive["wheel_radius"]
        self.t0: float | None = None

    def step(self, obs: arena.Observation) -> Any:
        if self.t0 is None:
            self.t0 = obs.t
        t = obs.t - self.t0
        if t > self.duration:
            return arena.Done("done", "Fig. 13.8 inputs finished")
        a, b = obs.drive["alpha"], obs.drive["beta"]
        p = 5 * t - t * t
        front, s = p + 1.5, math.sin(t)
        rear = p * math.cos(a) / math.cos(b)
        k = self.scale / self.r
        return DDDCommand(k * (front - s), k * (front + s), k * (rear + s), k * (rear - s), "free", "free")


class DDDLockedTurn(arena.Controller):
    """Turn the pods to ±``angle_deg`` with free pivots (body at rest), lock, drive a circle.

    Params: ``angle_deg`` (front +θ, rear −θ), ``speed`` [m/s] forward, ``duration`` [s] of
    the drive phase. The circle's wheel speeds come from the general model with locked pods
    (:func:`arena.kinematics.general_ik`), so the wheels agree: the centroid runs on a circle
    of radius d / tan θ.
    """

    def __init__(self, angle_deg: float = 20.0, speed: float = 0.3, duration: float = 10.0,
                 pod_rate: float = 1.0) -> None:
        if not 0 < angle_deg < 90:
            raise ControllerError("DDDLockedTurn angle_deg must be in (0, 90)")
        self.theta, self.speed, self.duration, self.pod_rate = math.radians(angle_deg), speed, duration, pod_rate

    def reset(self, robot: arena.RobotInfo) -> None:
        if robot.drive["type"] != "ddd":
            raise ControllerError(f"DDDLockedTurn needs a ddd drive, robot {robot.name!r} has {robot.drive['type']}")
        p = robot.drive
        self.r, self.L, self.d = p["wheel_radius"], p["pod_half_axle"], p["pod_offset"]
        self.t_drive: float | None = None

    def step(self, obs: arena.Observation) -> Any:
        a, b = obs.drive["alpha"], obs.drive["beta"]
        if self.t_drive is None:
            ea, eb = self.theta - a, -self.theta - b
            if max(abs(ea), abs(eb)) > 1e-3:
                # A pod spinning on its pivot (V_A = -V_B) leaves the body at rest (§13.5).
                wa = max(-self.pod_rate, min(self.pod_rate, 5 * ea)) * self.L / self.r
                wc = max(-self.pod_rate, min(self.pod_rate, 5 * eb)) * self.L / self.r
                return DDDCommand(wa, -wa, wc, -wc, "free", "free")
            self.t_drive = obs.t
            self.event("pods_locked", alpha=a, beta=b)
        if obs.t - self.t_drive > self.duration:
            return arena.Done("done", "locked turn finished")
        twist = (self.speed, 0.0, self.speed * math.tan(a) / self.d)
        speeds = general_ik(ddd_wheels(self.r, self.L, self.d, a, b, True, True), twist)
        return DDDCommand(*(float(w) for w in speeds), "locked", "locked")


def _fws_wheels(drive: dict[str, Any], axles: list[float], brakes: list[str]) -> list[Wheel]:
    """The FWS as general-model wheels (mirrors :meth:`arena.drives.fws.FWSDrive._wheels`)."""
    D, W, L, r = drive["half_wheelbase"], drive["half_track"], drive["axle_half_length"], drive["wheel_radius"]
    out = []
    for (hx, hy), a, s, brake in zip(((D, W), (D, -W), (-D, W), (-D, -W)), axles, (1, -1, 1, -1), brakes):
        if brake == "locked":
            out.append(Wheel("steered", hx - s * L * math.sin(a), hy + s * L * math.cos(a), a, r))
        else:
            out.append(Wheel("steered", hx, hy, a, r, driven=False))
    return out


def consistent_twist(wheels: list[Wheel], vx: float) -> tuple[float, float, float]:
    """The body twist with forward speed ``vx`` that no wheel's sliding constraint forbids."""
    rows = np.array([sliding_row(w) for w in wheels if w.kind in ("fixed", "steered")])
    null = np.linalg.svd(rows)[2][-1]       # the (near-)null direction of the sliding rows
    if abs(null[0]) < 1e-9:
        return (0.0, 0.0, 0.0)
    xi = null * (vx / null[0])
    return (float(xi[0]), float(xi[1]), float(xi[2]))


class FWSSixStep(arena.Controller):
    """§13.6's six steps while driving at ``speed``: (1) unlock the rear axles, (2) change
    the rear wheel speeds so they swing to their angles for a circle of ``radius``, (3) lock
    them, (4) unlock the front axles, (5) change the front wheel speeds so they swing too,
    (6) lock them. The robot then holds the turn for ``hold`` seconds and straightens out
    by the same six steps.

    The locked wheels roll at the speeds of the body motion the axles allow (the sliding
    constraints' least-squares null direction, general model); a swinging wheel rolls slower
    or faster than its hinge moves, which turns its axle. While only the rear axles are
    turned the four axle lines do not meet in one point, so the wheels slip a little
    (``obs.drive["slip"]``); once all four are set the turn is slip-free. Params: ``speed``
    [m/s], ``radius`` [m] (centroid, positive: left), ``straight`` [s] before and after,
    ``hold`` [s], ``gain`` [1/s]. Events: ``brake_step`` with ``step`` 1..6.
    """

    def __init__(self, speed: float = 0.3, radius: float = 1.5, straight: float = 2.0,
                 hold: float = 4.0, gain: float = 3.0) -> None:
        if radius == 0:
            raise ControllerError("FWSSixStep radius must be non-zero")
        self.speed, self.gain, self.radius = speed, gain, radius
        self.straight, self.hold = straight, hold

    def reset(self, robot: arena.RobotInfo) -> None:
        if robot.drive["type"] != "fws":
            raise ControllerError(f"FWSSixStep needs an fws drive, robot {robot.name!r} has {robot.drive['type']}")
        self.drive = robot.drive
        turn = fws_axle_angles(self.drive["half_wheelbase"], self.drive["half_track"], self.radius)
        rear, front, zero = (2, 3), (0, 1), (0.0, 0.0)
        self.plan: list[tuple] = [
            ("drive", self.straight), ("swing", rear, turn[2:]), ("swing", front, turn[:2]),
            ("drive", self.hold), ("swing", rear, zero), ("swing", front, zero), ("drive", self.straight)]
        self.phase = 0
        self.t_phase: float | None = None

    def _next(self, t: float) -> None:
        self.phase += 1
        self.t_phase = t

    def step(self, obs: arena.Observation) -> Any:
        if self.t_phase is None:
            self.t_phase = obs.t
        axles = list(obs.drive["axles"])
        brakes = ["locked"] * 4
        swing: tuple[int, ...] = ()
        targets: tuple[float, ...] = ()
        while self.phase < len(self.plan):
            part = self.plan[self.phase]
            if part[0] == "drive":
                if obs.t - self.t_phase < part[1]:
                    break
                self._next(obs.t)
                continue
            _, swing, targets = part
            rear = swing == (2, 3)
            if max(abs(t - axles[i]) for i, t in zip(swing, targets)) < math.radians(0.05):
                self.event("brake_step", step=3 if rear else 6)          # lock
                swing = ()
                self._next(obs.t)
                continue
            if obs.t == self.t_phase:
                self.event("brake_step", step=1 if rear else 4)          # unlock
                self.event("brake_step", step=2 if rear else 5)          # change wheel speeds
            for i in swing:
                brakes[i] = "free"
            break
        else:
            return arena.Done("done", "six-step sequence finished")
        wheels = _fws_wheels(self.drive, axles, brakes)
        twist = consistent_twist(wheels, self.speed)
        locked_speeds = iter(rolling_speeds([w for w in wheels if w.driven], twist))
        D, W, L, r = (self.drive[k] for k in ("half_wheelbase", "half_track", "axle_half_length", "wheel_radius"))
        out = []
        for i, ((hx, hy), s) in enumerate(zip(((D, W), (D, -W), (-D, W), (-D, -W)), (1, -1, 1, -1))):
            if i in swing:
                vx, vy = point_velocity(twist, hx, hy)
                along = vx * math.cos(axles[i]) + vy * math.sin(axles[i])
                err = targets[swing.index(i)] - axles[i]
                world_rate = twist[2] + max(-1.0, min(1.0, self.gain * err))
                # the wheel rolls at the hinge's speed minus side * L * (axle's world rate)
                out.append((along - s * L * world_rate) / r)
            else:
                out.append(next(locked_speeds))
        return FWSCommand(*out, brakes=brakes)

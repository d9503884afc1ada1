"""Follow a parametric path x(t), y(t) by inverse kinematics (McGough §3.12.2, §5.4).

The book drives a path by its inverse kinematics (§3.12.2, eq. 3.5 and the discrete form
3.6): at each control step t_k,

    v = sqrt(ẋ² + ẏ²),   κ = (ẋ ÿ − ẏ ẍ) / v³,   ω = v κ,
    φ̇1 = v/r (κ L + 1),   φ̇2 = v/r (−κ L + 1)          (differential drive, eq. 3.5)

and for a Mecanum robot the body velocity (v_x, v_y) = R(θ)⁻¹ (ẋ, ẏ) with ω = θ̇ into the
wheel speeds of eq. 5.6. An Ackermann robot gets (v, ω), which its drive turns into the rear
wheel speed and the steering angle atan(L2 κ) (§5.4.4); DDD and FWS robots get the body
twist, which their drives solve for pod or axle angles and wheel speeds (§13.5-13.6). The
derivatives come from central differences of the path (or from closed forms a subclass
provides, as :class:`controllers.basic_motion.Figure8` does).

The path is given in the scenario as expressions of ``t``, parsed safely by
:mod:`arena.expr` (numbers, ``t``, ``+ - * / **``, unary minus, parentheses, ``sin cos tan
sqrt exp log atan2 abs ...``, ``pi``, ``e``), or from Python as callables. By default ``t``
is time, as in the book: the robot is where p(t) is, t seconds after it started from
``t_start``. With ``speed`` the path is followed at that constant speed instead (the
parameter advances at dt/dτ = speed / |p'(τ)|, so only the shape of the path matters).

Open loop by default (``gain: 0``, the book's §3.12.2; §3.12.3 explains why it drifts).
With ``gain`` k > 0 and a ``pose`` sensor the command is corrected from the tracking error
(§10.1: feedback): a holonomic robot adds k·(p_ref − p) to its velocity and k·(θ_ref − θ)
to its yaw rate; a differential-like robot uses the tracking law of Kanayama et al. (1990),
v = v_r cos e_θ + k e_x, ω = ω_r + k²/(4 v_r) e_y + k sin e_θ with the errors in the body
frame, which settles a lateral offset critically damped in about 2/k seconds.

Events: ``path`` once at the start (``points``: the sampled path; ``start_error`` [m] and
``start_heading_error_deg``: how far the robot's start pose is from p(t_start) and the
path's direction there). The final ``Done("done")`` reason gives the largest tracking error
when the robot has a ``pose`` sensor.

Params: ``x``, ``y`` (expressions of t or callables), or ``path`` (a callable t → (x, y));
``t_start`` (0), ``t_end`` (required), ``speed`` [m/s] (none: t is time), ``origin``
``[x, y]`` or ``start`` (shift the path so that p(t_start) is the robot's start; default
[0, 0]), ``rotation_deg`` (0: rotate the path about the origin), ``heading`` ``tangent``
(face along the path) or ``fixed`` (keep the start heading; holonomic and steerable-wheel
drives only), ``gain`` [1/s] (0), ``pose_sensor``.

>>> ctl = PathIK(x="2*t - 1", y="3*t + 4", t_end=1.0)
>>> [round(v, 6) for v in ctl.path.derivatives(0.5)[1]]        # p'(t) of the §10.2 #7 line
[2.0, 3.0]
"""

from __future__ import annotations

import math
from typing import Any, Callable, Sequence

import arena
from arena.drives import MecanumWheels
from arena.errors import ControllerError
from arena.expr import ExpressionError, compile_expression
from arena.geometry import wrap_angle
from arena.kinematics import diff_ik, mecanum_ik

__all__ = ["PathIK", "ParametricPath", "curvature"]

Vec = tuple[float, float]
Derivatives = tuple[Vec, Vec, Vec]
_EPS = 1e-9
#: drives that can move sideways, so may keep a fixed heading along the path
_STEERABLE = frozenset({"mecanum", "ddd", "fws"})


def curvature(d1: Vec, d2: Vec) -> tuple[float, float]:
    """``(v, κ)`` of a path with derivatives p' = d1, p'' = d2 (McGough §3.12.2, eq. 3.5).

    v = sqrt(ẋ² + ẏ²), κ = (ẋ ÿ − ẏ ẍ) / v³; κ = 0 where the path stands still.

    >>> v, k = curvature((0.0, 1.0), (-1 / 20, 0.0))      # x = 20 cos(t/20), y = 20 sin(t/20) at t = 0
    >>> v, round(k, 12)                                    # the book's circle of radius 20
    (1.0, 0.05)
    """
    xd, yd = d1
    xdd, ydd = d2
    v = math.hypot(xd, yd)
    if v < 1e-12:
        return 0.0, 0.0
    return v, (xd * ydd - yd * xdd) / v ** 3


class ParametricPath:
    """A plane curve p(t) with its first two derivatives, placed at ``origin``, rotated.

    ``fx``, ``fy``: functions of t; or ``fx`` alone returning ``(x, y)``; or ``closed_form``
    ``t -> (p, p', p'')`` (then ``fx``, ``fy`` are not used). Without a closed form the
    derivatives are central differences with step h = 1e-4 · max(1, |t|) (errors ~1e-8).
    """

    def __init__(self, fx: Callable[[float], Any] | None = None, fy: Callable[[float], float] | None = None, *,
                 closed_form: Callable[[float], Derivatives] | None = None,
                 origin: Vec = (0.0, 0.0), rotation: float = 0.0) -> None:
        if closed_form is None and fx is None:
            raise ValueError("ParametricPath needs fx (and fy) or a closed form")
        self.fx, self.fy, self.closed_form = fx, fy, closed_form
        self.origin = (float(origin[0]), float(origin[1]))
        self.c, self.s = math.cos(rotation), math.sin(rotation)

    def _raw(self, t: float) -> Vec:
        if self.fy is None:
            x, y = self.fx(t)  # type: ignore[misc]
        else:
            x, y = self.fx(t), self.fy(t)  # type: ignore[misc]
        return float(x), float(y)

    def _rot(self, v: Vec) -> Vec:
        return (self.c * v[0] - self.s * v[1], self.s * v[0] + self.c * v[1])

    def raw_derivatives(self, t: float) -> Derivatives:
        """p, p', p'' of the path before it is placed (the closed form or differences)."""
        if self.closed_form is not None:
            return self.closed_form(t)
        h = 1e-4 * max(1.0, abs(t))
        a, b, c = self._raw(t - h), self._raw(t), self._raw(t + h)
        d1 = ((c[0] - a[0]) / (2 * h), (c[1] - a[1]) / (2 * h))
        d2 = ((c[0] - 2 * b[0] + a[0]) / (h * h), (c[1] - 2 * b[1] + a[1]) / (h * h))
        return b, d1, d2

    def derivatives(self, t: float) -> Derivatives:
        """p(t), p'(t), p''(t) in the world frame."""
        p, d1, d2 = self.raw_derivatives(t)
        q = self._rot(p)
        return (self.origin[0] + q[0], self.origin[1] + q[1]), self._rot(d1), self._rot(d2)

    def position(self, t: float) -> Vec:
        """p(t) in the world frame."""
        if self.closed_form is not None:
            return self.derivatives(t)[0]
        q = self._rot(self._raw(t))
        return (self.origin[0] + q[0], self.origin[1] + q[1])


def _function(value: Any, key: str, owner: str) -> Callable[[float], float]:
    """A function of t from an expression, a number or a callable (errors name ``key``)."""
    if callable(value):
        return value
    try:
        return compile_expression(value, ("t",))
    except ExpressionError as exc:
        raise ControllerError(f"{owner}: param {key!r}: {exc}") from None


class PathIK(arena.Controller):
    """Drive a parametric path x(t), y(t) by inverse kinematics (McGough §3.12.2, §5.4).

    Senses: nothing (open loop), or its own pose with ``gain`` > 0. Params: ``x``, ``y``
    or ``path``, ``t_start``, ``t_end``, ``speed``, ``origin``, ``rotation_deg``,
    ``heading``, ``gain``, ``pose_sensor`` (see the module docstring).
    """

    rate = None

    def __init__(self, *, x: Any = None, y: Any = None, path: Callable[[float], Vec] | None = None,
                 t_start: float = 0.0, t_end: float | None = None, speed: float | None = None,
                 origin: Any = (0.0, 0.0), rotation_deg: float = 0.0, heading: str = "tangent",
                 gain: float = 0.0, pose_sensor: str | None = None) -> None:
        name = type(self).__name__
        closed = self.closed_form()
        if closed is None:
            if path is not None and (x is not None or y is not None):
                raise ControllerError(f"{name}: give either x and y or path, not both")
            if path is not None:
                if not callable(path):
                    raise ControllerError(f"{name}: param 'path' must be a callable t -> (x, y), got {path!r}")
                fx, fy = path, None
            elif x is None or y is None:
                raise ControllerError(f"{name}: needs x and y (expressions of t) or path (a callable)")
            else:
                fx, fy = _function(x, "x", name), _function(y, "y", name)
        else:
            fx = fy = None
        self._fx, self._fy, self._closed = fx, fy, closed
        if t_end is None:
            raise ControllerError(f"{name}: needs t_end (the end of the path's parameter)")
        for key, value in (("t_start", t_start), ("t_end", t_end), ("rotation_deg", rotation_deg), ("gain", gain)):
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ControllerError(f"{name}: param {key!r} must be a finite number, got {value!r}")
        if not t_end > t_start:
            raise ControllerError(f"{name}: t_end ({t_end:g}) must be greater than t_start ({t_start:g})")
        if speed is not None and (isinstance(speed, bool) or not isinstance(speed, (int, float)) or not speed > 0
                                  or not math.isfinite(speed)):
            raise ControllerError(f"{name}: param 'speed' must be a number > 0 [m/s], got {speed!r}")
        if gain < 0:
            raise ControllerError(f"{name}: param 'gain' must be >= 0, got {gain!r}")
        if heading not in ("tangent", "fixed"):
            raise ControllerError(f"{name}: param 'heading' must be 'tangent' or 'fixed', got {heading!r}")
        if not (origin == "start" or (isinstance(origin, (list, tuple)) and len(origin) == 2
                                      and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in origin))):
            raise ControllerError(f"{name}: param 'origin' must be [x, y] or 'start', got {origin!r}")
        self.t_start, self.t_end = float(t_start), float(t_end)
        self.speed = None if speed is None else float(speed)
        self.origin_param, self.rotation = origin, math.radians(rotation_deg)
        self.heading, self.gain, self.pose_sensor = heading, float(gain), pose_sensor
        self.path = ParametricPath(fx, fy, closed_form=closed, origin=(0.0, 0.0) if origin == "start" else origin,
                                   rotation=self.rotation)

    def closed_form(self) -> Callable[[float], Derivatives] | None:
        """Override to give p, p', p'' in closed form (the path before ``origin``/``rotation``)."""
        return None

    # lifecycle ------------------------------------------------------------------------------
    def reset(self, robot: arena.RobotInfo) -> None:
        name = type(self).__name__
        self.robot = robot
        self.drive = robot.drive
        kind = robot.drive.get("type")
        if self.heading == "fixed" and kind not in _STEERABLE:
            raise ControllerError(f"{name}: heading 'fixed' needs a drive that can move sideways "
                                  f"({', '.join(sorted(_STEERABLE))}); robot {robot.name!r} has {kind}")
        if self.origin_param == "start":
            p0 = self.path.position(self.t_start)
            self.path.origin = (robot.start.x - p0[0], robot.start.y - p0[1])
        self._check_path()
        self.pose_name: str | None = None
        if self.gain > 0:
            self.pose_name = robot.sensor_of_type("pose", name=self.pose_sensor)
        elif self.pose_sensor is not None or "pose" in {s["type"] for s in robot.sensors.values()}:
            self.pose_name = robot.sensor_of_type("pose", name=self.pose_sensor)
        self.period = robot.period or robot.dt
        self.theta0 = robot.start.theta
        self.tau = self.t_start
        self.t0: float | None = None
        self.max_error = 0.0
        self.waited = 0.0
        self._announced = False

    def _check_path(self) -> None:
        """Evaluate the path along [t_start, t_end] now, so a domain error fails at load time."""
        n = 64
        for i in range(n + 1):
            t = self.t_start + (self.t_end - self.t_start) * i / n
            try:
                values = self.path.derivatives(t)
            except ExpressionError as exc:
                raise ControllerError(f"{type(self).__name__}: {exc}") from None
            except Exception as exc:    # a user's callable
                raise ControllerError(f"{type(self).__name__}: the path fails at t={t:g}: "
                                      f"{exc.__class__.__name__}: {exc}") from None
            if not all(math.isfinite(c) for vec in values for c in vec):
                raise ControllerError(f"{type(self).__name__}: the path is not finite at t={t:g}: {values}")

    # control --------------------------------------------------------------------------------
    def _announce(self, obs: arena.Observation) -> None:
        self._announced = True
        n = 200
        pts = [self.path.position(self.t_start + (self.t_end - self.t_start) * i / n) for i in range(n + 1)]
        (x0, y0), d1, _ = self.path.derivatives(self.t_start)
        start = self.robot.start
        data: dict[str, Any] = {"points": [[round(x, 4), round(y, 4)] for x, y in pts],
                                "start_error": round(math.hypot(start.x - x0, start.y - y0), 4)}
        want = self.theta0 if self.heading == "fixed" else math.atan2(d1[1], d1[0])
        data["start_heading_error_deg"] = round(math.degrees(wrap_angle(start.theta - want)), 3)
        self.event("path", **data)

    def _rate(self, tau: float) -> float:
        """dτ/dt: 1 (t is time) or speed / |p'(τ)|."""
        if self.speed is None:
            return 1.0
        v = math.hypot(*self.path.derivatives(tau)[1])
        return self.speed / v if v > 1e-12 else 0.0

    def step(self, obs: arena.Observation) -> Any:
        if self.t0 is None:
            self.t0 = obs.t
        if not self._announced:
            self._announce(obs)
        pose = obs[self.pose_name] if self.pose_name is not None else None
        if obs.drive.get("aligning"):
            # A drive that stops to re-align its wheels (FWS) holds still: so does the path.
            self.waited += self.period
            return self.command(*self.path.derivatives(self.tau), pose, rate=self._rate(self.tau))
        if self.speed is None:
            self.tau = self.t_start + (obs.t - self.t0) - self.waited
        if self.tau >= self.t_end - _EPS:
            return self._done(pose)
        p, d1, d2 = self.path.derivatives(self.tau)
        if pose is not None:
            self.max_error = max(self.max_error, math.hypot(pose[0] - p[0], pose[1] - p[1]))
        rate = self._rate(self.tau)
        if self.speed is None:
            next_tau = self.tau + self.period
        else:       # the midpoint rule for dτ/dt = speed / |p'(τ)|
            next_tau = self.tau + self.period * self._rate(self.tau + 0.5 * self.period * rate)
        # the last step: the path ends inside it; drive that share of it, then stop
        share = 1.0 if next_tau <= self.t_end + _EPS else (self.t_end - self.tau) / (next_tau - self.tau)
        self.tau = next_tau if self.speed is not None else self.tau
        command = self.command(p, d1, d2, pose, rate)
        return command if share >= 1.0 else _scaled(command, share)

    def command(self, p: Vec, d1: Vec, d2: Vec, pose: Any, rate: float = 1.0) -> Any:
        """The drive's command for the reference point p with velocity d1, acceleration d2
        with respect to the parameter, which advances at ``rate`` (dτ/dt)."""
        d1 = (d1[0] * rate, d1[1] * rate)
        d2 = (d2[0] * rate * rate, d2[1] * rate * rate)     # κ is the same; only v and ω scale
        v, kappa = curvature(d1, d2)
        omega = kappa * v
        kind = self.drive.get("type")
        holonomic = kind == "mecanum" or self.heading == "fixed"
        if holonomic:
            theta_ref = self.theta0 if self.heading == "fixed" else math.atan2(d1[1], d1[0])
            w_ref = 0.0 if self.heading == "fixed" else omega
            ux, uy, w = d1[0], d1[1], w_ref
            theta = theta_ref
            if pose is not None and self.gain > 0:
                ux += self.gain * (p[0] - pose[0])
                uy += self.gain * (p[1] - pose[1])
                w += self.gain * wrap_angle(theta_ref - pose[2])
                theta = pose[2]
            c, s = math.cos(theta), math.sin(theta)
            vx, vy = c * ux + s * uy, -s * ux + c * uy          # R(θ)⁻¹ (ẋ, ẏ): eq. 5.6
            if kind == "mecanum":
                d = self.drive
                return MecanumWheels(*mecanum_ik(d["wheel_radius"], d["half_track"], d["half_wheelbase"], vx, vy, w))
            return arena.Twist(vx, w, vy)
        if pose is not None and self.gain > 0:
            v, omega = self._track(p, d1, v, omega, pose)
        if kind == "differential":
            right, left = diff_ik(self.drive["wheel_radius"], self.drive["axle_half_length"], v, omega)
            return arena.Wheels(right=right, left=left)                  # eq. 3.5
        return arena.Twist(v, omega)

    def _track(self, p: Vec, d1: Vec, v: float, omega: float, pose: Any) -> tuple[float, float]:
        """Kanayama's tracking law for a robot that drives along its heading."""
        k = self.gain
        theta_ref = math.atan2(d1[1], d1[0])
        c, s = math.cos(pose[2]), math.sin(pose[2])
        dx, dy = p[0] - pose[0], p[1] - pose[1]
        ex, ey = c * dx + s * dy, -s * dx + c * dy
        et = wrap_angle(theta_ref - pose[2])
        vr = max(v, 0.05)
        return v * math.cos(et) + k * ex, omega + k * k / (4.0 * vr) * ey + k * math.sin(et)

    def _done(self, pose: Any) -> arena.Done:
        reason = "path finished"
        if pose is not None:
            end = self.path.position(self.t_end)
            reason += (f"; largest tracking error {self.max_error:.3f} m, "
                       f"{math.hypot(pose[0] - end[0], pose[1] - end[1]):.3f} m from the end")
        return arena.Done("done", reason)

    def finish(self, obs: arena.Observation) -> Any:
        """At max_time: done if the path ran to its end."""
        if self.t0 is None:
            return None
        tau = self.t_start + (obs.t - self.t0) - self.waited if self.speed is None else self.tau
        if tau >= self.t_end - _EPS:
            return self._done(obs[self.pose_name] if self.pose_name is not None else None)
        return None


def _scaled(command: Any, share: float) -> Any:
    """``command`` with every speed scaled by ``share`` (the path ends inside this step)."""
    if isinstance(command, arena.Twist):
        return arena.Twist(command.v * share, command.omega * share, command.vy * share)
    return type(command)(*(float(v) * share for v in command))

"""Four-wheel steer (McGough §13.6, §5.4.5): four driven wheels on four braked axles.

Each axle hinges on the body at a corner (±``half_wheelbase``, ±``half_track``) and carries
one wheel ``axle_half_length`` (L) outboard of its hinge. An axle's angle (0 = rolling
straight ahead, counter-clockwise positive, relative to the body) changes only while its
brake is ``free``: the hinge cannot slide along the axle, so the wheel rolling faster or
slower than the hinge moves swings the axle about the hinge. With the axles at the spin
angles (±45° on a square layout) the robot rotates in place; the six-step brake sequence of
§13.6 turns it without a full stop.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple, Sequence

from ..config.schema import Field, Mapping, Number, Str
from ..controller import Twist
from ..errors import ControllerError
from ..kinematics import Wheel, fws_spin_angles, point_velocity, rolling_row
from ..config.registry import DRIVES
from .base import Drive, common_fields
from .memo import Memo
from .pivots import BRAKE_STATES, LeastSquares, parse_brake, wrap_half

__all__ = ["FWSDrive", "FWSCommand"]


class FWSCommand(NamedTuple):
    """FWS wheel-level command: wheel speeds FL, FR, RL, RR [rad/s] and the axle brakes.

    ``brakes``: ``"locked"`` or ``"free"`` for all four, a sequence of four (FL, FR, RL, RR;
    ``None`` entries keep their state), or ``None`` to keep every brake as it is.
    """

    fl: float
    fr: float
    rl: float
    rr: float
    brakes: Any = None


SCHEMA = Mapping({
    "wheel_radius": Field(Number(ge="1 mm", le="10 m"), doc="r [m]"),
    "half_wheelbase": Field(Number(ge="1 mm", le="100 m"), doc="[m] centre to the front (or rear) hinges"),
    "half_track": Field(Number(ge="1 mm", le="100 m"), doc="[m] centre to the left (or right) hinges"),
    "axle_half_length": Field(Number(ge="1 mm", le="100 m"), doc="L [m]: hinge to wheel"),
    "brakes": Field(Str(BRAKE_STATES), "locked", "initial state of the four axle brakes"),
    "max_axle_deg": Field(Number(gt=0, le=90), 90.0, "[deg] axle angle limit (mechanical stop)"),
    "align_tol_deg": Field(Number(gt=0, lt=45), 1.0,
                           "[deg] a Twist drives once every axle is this close to its angle"),
    "axle_gain": Field(Number(gt=0, le=1e4), 5.0, "[1/s] how fast a Twist command swings the axles"),
    **common_fields(),
}, name="fws drive")

_SIDE = (1.0, -1.0, 1.0, -1.0)   # +1: left wheels (outboard is +y), -1: right wheels


@DRIVES.register("fws", SCHEMA)
class FWSDrive(Drive):
    """Commands: :class:`FWSCommand` or a Twist (v, omega, vy).

    A Twist is driven as *stop, align, go*: while some axle is more than ``align_tol_deg``
    from the angle the twist needs, the body holds still, those axles are freed and their
    wheels swing them; then every brake locks and the wheels drive the twist. Angles beyond
    ``max_axle_deg`` are infeasible (clipped; ``twist_feasible`` false). ``state()`` adds
    ``axles`` (FL, FR, RL, RR angles [rad]), ``brakes`` and ``aligning``.
    """

    wheel_names = ("fl", "fr", "rl", "rr")
    command_type = FWSCommand
    retarget_twist = True
    state_columns = ("axle_fl", "axle_fr", "axle_rl", "axle_rr", "slip")

    def __init__(self, params: dict[str, Any]) -> None:
        super().__init__(params)
        self.r = params["wheel_radius"]
        self.D = params["half_wheelbase"]
        self.W = params["half_track"]
        self.L = params["axle_half_length"]
        self.max_axle = params["max_axle"]
        self.tol = params["align_tol"]
        self.gain = params["axle_gain"]
        self.hinges = ((self.D, self.W), (self.D, -self.W), (-self.D, self.W), (-self.D, -self.W))
        self.axles = [0.0, 0.0, 0.0, 0.0]
        self.brakes = [params["brakes"]] * 4
        self.aligning = False
        self._slip = 0.0
        self._ls = LeastSquares()
        self._solved = Memo()     # (speeds, state_key) -> solve()
        self._ik = Memo()         # axle angles -> the IK rows

    def spin_angles(self) -> tuple[float, float, float, float]:
        """Axle angles that spin the robot in place (:func:`~arena.kinematics.fws_spin_angles`)."""
        return fws_spin_angles(self.D, self.W)

    # commands ------------------------------------------------------------------------------
    def targets(self, command: Any) -> list[float]:
        if isinstance(command, Twist):
            return self._twist_targets(command)
        brakes = command.brakes
        if brakes is None or isinstance(brakes, (str, bool)):
            brakes = [brakes] * 4
        if not isinstance(brakes, (list, tuple)) or len(brakes) != 4:
            raise ControllerError(f"FWSCommand.brakes must be 'locked', 'free', None or four of them, "
                                  f"got {command.brakes!r}")
        for i, b in enumerate(brakes):
            state = parse_brake(b, command, f"FWSCommand.brakes[{i}]")
            if state is not None:
                self.brakes[i] = state
        self.aligning = False
        self.twist_feasible = True
        return [float(v) for v in command[:4]]

    def state_key(self) -> tuple:
        return (*self.axles, (self.aligning, *self.brakes))

    def _twist_targets(self, twist: Twist) -> list[float]:
        vx0, vy0, om = twist.v, twist.vy, twist.omega
        feasible = True
        errs = []
        for (hx, hy), angle in zip(self.hinges, self.axles):
            vx, vy = vx0 - om * hy, vy0 + om * hx                 # the hinge's velocity
            target = wrap_half(math.atan2(vy, vx)) if (vx or vy) else angle
            if abs(target) > self.max_axle:
                self.clipped("max_axle", math.degrees(abs(target) - self.max_axle), "deg")
                target = math.copysign(self.max_axle, target)
                feasible = False
            errs.append(wrap_half(target - angle))
        self.twist_feasible = feasible
        # Hysteresis: once aligning, finish the job (to 2 % of the tolerance) before driving.
        tol = self.tol * (0.02 if self.aligning else 1.0)
        if max(abs(e) for e in errs) > tol:
            # Hold the body still (locked wheels at rest) and swing the misaligned axles:
            # with the hinge at rest the wheel speed V = -side * L * (axle rate).
            self.aligning = True
            self.brakes = ["free" if abs(e) > tol else "locked" for e in errs]
            return [-s * self.L * self.gain * e / self.r if abs(e) > tol else 0.0
                    for s, e in zip(_SIDE, errs)]
        self.aligning = False
        self.brakes = ["locked"] * 4
        return [c * vx0 + s * vy0 + k * om for c, s, k in self._ik(tuple(self.axles), self._ik_rows)]

    def _ik_rows(self) -> list[tuple[float, float, float]]:
        """Wheel speed per unit body twist of each (locked) wheel: the rows change only when an
        axle has moved."""
        return [tuple(v / w.radius for v in rolling_row(w)) for w in self._wheels(all_locked=True)]

    # kinematics ------------------------------------------------------------------------------
    def _wheels(self, all_locked: bool = False) -> list[Wheel]:
        """Locked axles: their wheel; free axles: a passive wheel at the hinge (sliding only)."""
        out = []
        for (hx, hy), a, s, brake in zip(self.hinges, self.axles, _SIDE, self.brakes):
            if all_locked or brake == "locked":
                out.append(Wheel("steered", hx - s * self.L * math.sin(a), hy + s * self.L * math.cos(a), a, self.r))
            else:
                out.append(Wheel("steered", hx, hy, a, self.r, driven=False))
        return out

    def solve(self, speeds: Sequence[float]) -> tuple[tuple[float, float, float], float, list[float]]:
        """Twist, slip and the axles' rates relative to the body for wheel speeds [rad/s] at the
        current axle angles and brakes (least squares over the locked wheels)."""
        locked = [b == "locked" for b in self.brakes]
        driven = [float(w) for w, lk in zip(speeds, locked) if lk]
        twist, slip = self._ls.solve((tuple(self.axles), tuple(locked)), self._wheels, driven)
        rates = []
        for (hx, hy), a, s, lk, w in zip(self.hinges, self.axles, _SIDE, locked, speeds):
            if lk:
                rates.append(0.0)
                continue
            vx, vy = point_velocity(twist, hx, hy)
            along = vx * math.cos(a) + vy * math.sin(a)
            # the wheel moves at the hinge's speed minus side*L*(world rate of the axle)
            rates.append((along - self.r * float(w)) / (s * self.L) - twist[2])
        return twist, slip, rates

    def twist(self, speeds: Sequence[float]) -> tuple[float, float, float]:
        return self._solved((*speeds, *self.state_key()), self.solve, speeds)[0]

    def advance(self, speeds: list[float], dt: float) -> tuple[float, float, float]:
        # the step's twist and slip at its starting axle angles; then the free axles swing
        twist, self._slip, rates = self._solved((*speeds, *self.state_key()), self.solve, speeds)
        for i, rate in enumerate(rates):
            if rate:
                # the mechanical stop holds an axle at the limit
                angle = self.axles[i] + rate * dt
                if abs(angle) > self.max_axle:
                    self.limits.hit("max_axle", math.degrees(abs(angle) - self.max_axle), "deg")
                self.axles[i] = max(-self.max_axle, min(self.max_axle, angle))
        return twist

    def wheel_model(self) -> tuple[list, list[float]]:
        return self._wheels(), [float(w) for w, b in zip(self._speeds, self.brakes) if b == "locked"]

    def slip(self) -> float:
        return self._slip

    def state(self) -> dict[str, Any]:
        out = super().state()
        out.update(axles=list(self.axles), brakes=list(self.brakes), aligning=self.aligning)
        return out

    def state_row(self) -> tuple[float, ...]:
        return (*self.axles, self._slip)

    def max_speed(self) -> float:
        return self.r * self.max_wheel_speed

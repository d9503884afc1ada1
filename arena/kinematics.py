"""Pure kinematics of arena's drives, exactly as in McGough, *Robotics* (Release 1.4).

The differential drive (§3.12), Mecanum (§5.4.3), Ackermann (§5.4.4), dual differential
drive and four-wheel steer (§13.5–13.6) in closed form, and the general wheel model of
ch. 13 (:class:`Wheel`, the rolling and sliding constraint matrices, a least-squares twist
with its slip, and :func:`maneuverability`) that every drive is an instance of.

Conventions: φ1 is the right wheel, φ2 the left; the axle length is 2L (§3.12, eq. 3.1).
Body frame x forward, y left, angles counter-clockwise positive.

One module on purpose, though longer than the others: a cohesive kernel of pure functions
whose closed forms are checked against the general model they specialise (and both against
the book), so they are read and tested together.

>>> [round(v, 12) for v in diff_fk(1.0, 4.0, 1.2, 0.8)]   # §3.12.2: circle of radius 20 at v = 1
[1.0, 0.0, 0.05]
>>> diff_ik(1.0, 4.0, 1.0, 0.05)
(1.2, 0.8)
"""

from __future__ import annotations

import math
from typing import NamedTuple, Sequence

import numpy as np

__all__ = [
    "diff_fk", "diff_ik", "diff_step", "diff_arc",
    "WHEEL_KINDS", "Wheel", "rolling_row", "sliding_row", "constraint_matrices", "stacked_system",
    "lstsq_twist", "general_fk", "general_ik", "maneuverability", "integrate_twist", "rolling_speeds",
    "mecanum_fk", "mecanum_ik", "mecanum_wheels",
    "ackermann_wheel_angles", "ackermann_fk", "ackermann_ik", "ackermann_turn_radius",
    "ackermann_min_turn_radius", "ackermann_wheels",
    "ddd_fk", "ddd_slip", "ddd_turn_radius", "ddd_wheels", "fws_turn_radius", "fws_axle_angles",
    "fws_spin_angles",
    "heading_toward", "point_velocity",
]


def diff_fk(r: float, L: float, w_right: float, w_left: float, theta: float = 0.0) -> tuple[float, float, float]:
    """Differential-drive forward kinematics, §3.12 eq. (3.1).

    Returns the world-frame ``(xdot, ydot, thetadot)`` of a robot heading ``theta``.
    """
    v = 0.5 * r * (w_right + w_left)
    return (v * math.cos(theta), v * math.sin(theta), r * (w_right - w_left) / (2.0 * L))


def diff_ik(r: float, L: float, v: float, omega: float) -> tuple[float, float]:
    """Differential-drive inverse kinematics, §3.12.2 eq. (3.5) with κ = ω/v.

    φ1 = (v + Lω)/r (right), φ2 = (v − Lω)/r (left); valid for v = 0 too (spin in place).
    """
    return ((v + L * omega) / r, (v - L * omega) / r)


def diff_step(pose: tuple[float, float, float], r: float, L: float, w_right: float, w_left: float,
              dt: float) -> tuple[float, float, float]:
    """One Euler step of eq. (3.3), the book's ``ddstep``."""
    x, y, q = pose
    return (x + (r * dt / 2.0) * (w_right + w_left) * math.cos(q),
            y + (r * dt / 2.0) * (w_right + w_left) * math.sin(q),
            q + (r * dt / (2.0 * L)) * (w_right - w_left))


def diff_arc(pose: tuple[float, float, float], r: float, L: float, w_right: float, w_left: float,
             t: float) -> tuple[float, float, float]:
    """Closed-form pose after ``t`` seconds of constant wheel speeds (§3.12 arc solution)."""
    x0, y0, q0 = pose
    if w_right == w_left:
        return (x0 + r * w_right * math.cos(q0) * t, y0 + r * w_right * math.sin(q0) * t, q0)
    q = q0 + (r / (2.0 * L)) * (w_right - w_left) * t
    k = L * (w_right + w_left) / (w_right - w_left)
    return (x0 + k * (math.sin(q) - math.sin(q0)), y0 - k * (math.cos(q) - math.cos(q0)), q)


# ================================================================================================
# General wheel model (McGough ch. 13)
# ================================================================================================
#
# A wheel sits at (x, y) in the body frame (x forward, y left) and rolls along `heading`
# (0 = forward). The book's polar mount (l, α, β) of §13.1 is the same thing:
# x = l cos α, y = l sin α, heading = α + β − π/2; `Wheel.from_book` converts. Its frame in
# §13.1–13.4 is already x forward, y left (the differential wheels sit at α = ±π/2).

WHEEL_KINDS = ("fixed", "steered", "castor", "swedish")


class Wheel(NamedTuple):
    """One wheel of the general model (§13.1).

    Args:
        kind: ``fixed``, ``steered`` (β varies), ``castor`` (steered, offset ``d`` behind its
            steering axis) or ``swedish`` (rollers at angle ``gamma``; γ = 0 is an omniwheel).
        x, y: mount point in the body frame [m] (the steering axis for steered and castor wheels).
        heading: rolling direction in the body frame [rad], counter-clockwise from forward.
        radius: wheel radius r [m].
        gamma: roller angle γ of a Swedish wheel [rad].
        d: castor offset [m].
        driven: whether the wheel's speed is known (a motor or an encoder); a passive wheel
            gives no rolling equation, only its sliding one.
    """

    kind: str
    x: float
    y: float
    heading: float
    radius: float
    gamma: float = 0.0
    d: float = 0.0
    driven: bool = True

    @classmethod
    def from_book(cls, kind: str, alpha: float, beta: float, l: float, radius: float = 1.0,
                  gamma: float = 0.0, d: float = 0.0, driven: bool = True) -> "Wheel":
        """Build a wheel from the book's mount angles α, β and distance l (Fig. 13.1)."""
        return cls(kind, l * math.cos(alpha), l * math.sin(alpha), alpha + beta - math.pi / 2,
                   radius, gamma, d, driven)

    def steered_to(self, heading: float) -> "Wheel":
        """The same wheel turned to a new heading."""
        return self._replace(heading=heading)


def rolling_row(w: Wheel) -> tuple[float, float, float]:
    """The no-slip row of §13.1: ``row · (vx, vy, ω) = r φ̇`` (``r φ̇ cos γ`` for Swedish wheels).

    In the book's terms ⟨sin(α+β+γ), −cos(α+β+γ), −l cos(β+γ)⟩.

    >>> [round(v, 12) for v in rolling_row(Wheel.from_book("fixed", math.pi / 2, 0.0, 4.0))]
    [1.0, 0.0, -4.0]
    """
    psi = w.heading + (w.gamma if w.kind == "swedish" else 0.0)
    c, s = math.cos(psi), math.sin(psi)
    return (c, s, w.x * s - w.y * c)


def sliding_row(w: Wheel) -> tuple[float, float, float]:
    """The no-slide row of §13.1, ⟨cos(α+β), sin(α+β), l sin β⟩: no motion along the axle.

    For a castor the book's row gains ``+ d`` and the term ``d β̇`` (§13.1.2), which the free
    swivel absorbs; Swedish wheels have no sliding constraint (their rollers spin freely).
    """
    c, s = math.cos(w.heading), math.sin(w.heading)
    extra = w.d if w.kind == "castor" else 0.0
    return (-s, c, w.x * c + w.y * s + extra)


def _rhs_scale(w: Wheel) -> float:
    return w.radius * (math.cos(w.gamma) if w.kind == "swedish" else 1.0)


def constraint_matrices(wheels: Sequence[Wheel]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The book's matrices of §13.2 for the driven wheels: ``J1 ξ_R = J2 φ̇`` and ``C1 ξ_R = 0``.

    ``J1`` stacks the rolling rows of the driven wheels, ``J2`` is the diagonal of their radii
    (``r cos γ`` for Swedish wheels), ``C1`` stacks the sliding rows of the fixed and steered
    wheels (castors and Swedish wheels impose none). Returns ``(J1, J2, C1)``.
    """
    driven = [w for w in wheels if w.driven]
    j1 = np.array([rolling_row(w) for w in driven], dtype=float).reshape(-1, 3)
    j2 = np.diag([_rhs_scale(w) for w in driven]).reshape(len(driven), len(driven))
    c1 = np.array([sliding_row(w) for w in wheels if w.kind in ("fixed", "steered")],
                  dtype=float).reshape(-1, 3)
    return j1, j2, c1


def stacked_system(wheels: Sequence[Wheel], speeds: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """``A ξ_R = b``: ``[J1; C1]`` and ``[J2 φ̇; 0]`` (§13.2), ``speeds`` one per driven wheel."""
    j1, j2, c1 = constraint_matrices(wheels)
    speeds = np.asarray(speeds, dtype=float).reshape(-1)
    if speeds.shape[0] != j1.shape[0]:
        raise ValueError(f"expected {j1.shape[0]} wheel speeds (one per driven wheel), got {speeds.shape[0]}")
    return np.vstack([j1, c1]), np.concatenate([j2 @ speeds, np.zeros(c1.shape[0])])


def lstsq_twist(a: np.ndarray, b: np.ndarray) -> tuple[tuple[float, float, float], float]:
    """Least-squares body twist of ``a ξ = b`` and its residual norm (the slip, [m/s])."""
    if a.shape[0] == 0:
        return (0.0, 0.0, 0.0), 0.0
    xi = np.linalg.lstsq(a, b, rcond=None)[0]
    slip = float(np.linalg.norm(a @ xi - b))
    return (float(xi[0]), float(xi[1]), float(xi[2])), slip


def general_fk(wheels: Sequence[Wheel], speeds: Sequence[float]) -> tuple[tuple[float, float, float], float]:
    """Body twist ``(vx, vy, ω)`` from wheel speeds [rad/s] by least squares, and the slip.

    The slip is the norm of the residual ``A ξ − b`` [m/s]: zero when the wheel speeds are
    consistent (there is a rigid motion that every wheel rolls along without sliding), positive
    when the wheels fight each other.

    >>> L, r = 0.5, 0.1       # §13.3: the differential drive re-derived
    >>> wheels = [Wheel("fixed", 0, L, 0, r), Wheel("fixed", 0, -L, 0, r)]      # left, right
    >>> [round(v, 12) for v in general_fk(wheels, [8.0, 12.0])[0]]
    [1.0, 0.0, 0.4]
    >>> round(general_fk(wheels, [8.0, 12.0])[1], 12)
    0.0
    """
    return lstsq_twist(*stacked_system(wheels, speeds))


def general_ik(wheels: Sequence[Wheel], twist: Sequence[float]) -> np.ndarray:
    """Wheel speeds [rad/s] of the driven wheels for a body twist: ``φ̇ = J2⁻¹ J1 ξ_R``."""
    j1, j2, _ = constraint_matrices(wheels)
    return (j1 @ np.asarray(twist, dtype=float)) / np.diag(j2)


def maneuverability(wheels: Sequence[Wheel], steer_inputs: int | None = None,
                    tol: float = 1e-9) -> tuple[int, int, int]:
    """``(δm, δs, δM)`` of §13.7 for the wheels at their current steering angles.

    δm = 3 − rank C1 (C1 = [C1f; C1s], fixed and steered standard wheels), δs = rank C1s,
    δM = δm + δs. Castor and Swedish wheels add no sliding constraint. ``steer_inputs`` caps
    δs at the number of independent steering inputs when a linkage couples steered wheels
    (an Ackermann linkage: 1, so δs = 1 as the book argues); default: one per steered wheel.

    >>> omni = [Wheel.from_book("swedish", a, 0.0, 0.2) for a in (math.pi / 3, math.pi, -math.pi / 3)]
    >>> maneuverability(omni)
    (3, 0, 3)
    """
    c1 = np.array([sliding_row(w) for w in wheels if w.kind in ("fixed", "steered")]).reshape(-1, 3)
    c1s = np.array([sliding_row(w) for w in wheels if w.kind == "steered"]).reshape(-1, 3)
    rank = int(np.linalg.matrix_rank(c1, tol=tol)) if c1.size else 0
    rank_s = int(np.linalg.matrix_rank(c1s, tol=tol)) if c1s.size else 0
    if steer_inputs is not None:
        rank_s = min(rank_s, steer_inputs)
    return 3 - rank, rank_s, 3 - rank + rank_s


def integrate_twist(pose: tuple[float, float, float], twist: Sequence[float], dt: float) -> tuple[float, float, float]:
    """Exact pose after ``dt`` at a constant body twist ``(vx, vy, ω)`` (the SE(2) exponential)."""
    x, y, th = pose
    vx, vy, w = (float(v) for v in twist)
    a = w * dt
    if abs(a) < 1e-9:
        s, c = 1.0 - a * a / 6.0, a / 2.0
    else:
        s, c = math.sin(a) / a, (1.0 - math.cos(a)) / a
    dx, dy = (s * vx - c * vy) * dt, (c * vx + s * vy) * dt
    ct, st = math.cos(th), math.sin(th)
    return (x + ct * dx - st * dy, y + st * dx + ct * dy, th + a)


def _to_world(vx: float, vy: float, omega: float, theta: float) -> tuple[float, float, float]:
    c, s = math.cos(theta), math.sin(theta)
    return (c * vx - s * vy, s * vx + c * vy, omega)


# ================================================================================================
# Mecanum (§5.4.3)
# ================================================================================================

def mecanum_fk(r: float, L1: float, L2: float, w_fl: float, w_fr: float, w_bl: float, w_br: float,
               theta: float = 0.0) -> tuple[float, float, float]:
    """Mecanum forward kinematics, §5.4.3 eq. (5.4)/(5.5), γ = 45°.

    The book's frame here is already x forward, y left (its vx is the sum of all four wheels),
    so no conversion is needed. ``L1`` and ``L2`` are the half track and half wheelbase (centre
    to wheel; the book's text says "distance between", its formula needs the half distances).
    Returns the world-frame ``(ẋ, ẏ, θ̇)`` for heading ``theta`` (``theta=0``: body frame).

    >>> mecanum_fk(0.05, 0.2, 0.15, 10, 10, 10, 10)     # all forward: straight ahead
    (0.5, 0.0, 0.0)
    """
    a = w_fl + w_fr + w_bl + w_br
    b = -w_fl + w_fr + w_bl - w_br
    c = -w_fl + w_fr - w_bl + w_br
    return _to_world(r * a / 4.0, r * b / 4.0, r * c / (4.0 * (L1 + L2)), theta)


def mecanum_ik(r: float, L1: float, L2: float, vx: float, vy: float, omega: float) -> tuple[float, float, float, float]:
    """Mecanum inverse kinematics in the body frame, §5.4.3 eq. (5.6): ``(FL, FR, BL, BR)`` [rad/s].

    >>> [round(v, 9) for v in mecanum_ik(0.05, 0.2, 0.15, 0.0, 0.5, 0.0)]   # slide left
    [-10.0, 10.0, 10.0, -10.0]
    """
    k = (L1 + L2) * omega
    return ((vx - vy - k) / r, (vx + vy + k) / r, (vx + vy - k) / r, (vx - vy + k) / r)


def mecanum_wheels(r: float, L1: float, L2: float) -> list[Wheel]:
    """The four Swedish wheels (γ = ∓45°) of the §5.4.3 frame, order FL, FR, BL, BR."""
    g = math.pi / 4
    return [Wheel("swedish", L2, L1, 0.0, r, -g), Wheel("swedish", L2, -L1, 0.0, r, g),
            Wheel("swedish", -L2, L1, 0.0, r, g), Wheel("swedish", -L2, -L1, 0.0, r, -g)]


# ================================================================================================
# Ackermann and simple steer (§5.4.4)
# ================================================================================================

def ackermann_wheel_angles(track: float, wheelbase: float, steer: float) -> tuple[float, float]:
    """Front wheel angles ``(left, right)`` [rad] for the effective steering angle ``steer``.

    Angles are signed, positive to the left (counter-clockwise). With L1 = track/2 and
    L2 = wheelbase they satisfy Ackermann's equation cot θR − cot θL = 2 L1 / L2 and
    cot θS = cot θR − L1/L2 = cot θL + L1/L2, θS the angle of a virtual wheel midway between
    them (§5.4.4; the book prints the θS relation with the opposite sign, which is its right-turn
    form: only this sign is consistent with its Ackermann equation). The inner wheel turns more.

    >>> [round(math.degrees(a), 3) for a in ackermann_wheel_angles(2.0, 3.0, math.atan2(3, 6))]
    [30.964, 23.199]
    """
    l1 = track / 2.0
    s, c = math.sin(steer), math.cos(steer)
    return (math.atan2(wheelbase * s, wheelbase * c - l1 * s),
            math.atan2(wheelbase * s, wheelbase * c + l1 * s))


def ackermann_fk(r: float, wheelbase: float, w: float, steer: float, theta: float = 0.0) -> tuple[float, float, float]:
    """Simple-steer (bicycle) forward kinematics of the rear-axle centre, §5.4.4.

    ``w`` is the driven rear wheels' mean speed [rad/s], ``steer`` the effective angle θS.
    The book writes v = r φ̇, θ̇ = r φ̇ sin β / L2 with φ̇ the steered wheel's speed; that wheel
    rolls at v / cos β, so with the rear speed v = r w this is θ̇ = v tan β / L2.
    Returns the world-frame ``(ẋ, ẏ, θ̇)``.

    >>> [round(v, 12) for v in ackermann_fk(0.1, 1.0, 10.0, math.pi / 4)]
    [1.0, 0.0, 1.0]
    """
    v = r * w
    return _to_world(v, 0.0, v * math.tan(steer) / wheelbase, theta)


def ackermann_ik(r: float, wheelbase: float, v: float, omega: float) -> tuple[float, float]:
    """``(w, steer)`` for forward speed ``v`` and yaw rate ``omega`` (§5.4.4; needs v ≠ 0 to turn)."""
    if v == 0.0:
        return 0.0, 0.0
    return v / r, math.atan(wheelbase * omega / v)


def ackermann_turn_radius(wheelbase: float, steer: float, offset: float = 0.0) -> float:
    """Radius [m] of the circle of a point ``offset`` ahead of the rear-axle centre (inf if straight)."""
    t = math.tan(steer)
    if t == 0.0:
        return math.inf
    return math.hypot(wheelbase / t, offset)


def ackermann_min_turn_radius(wheelbase: float, max_steer: float, offset: float = 0.0) -> float:
    """The smallest turning radius at the steering limit ``max_steer`` [rad] (from ``max_steer_deg``)."""
    return ackermann_turn_radius(wheelbase, max_steer, offset)


def ackermann_wheels(r: float, track: float, wheelbase: float, steer: float,
                     rear_x: float = 0.0) -> list[Wheel]:
    """Rear left, rear right (fixed) and front left, front right (steered) wheels."""
    l1 = track / 2.0
    left, right = ackermann_wheel_angles(track, wheelbase, steer)
    fx = rear_x + wheelbase
    return [Wheel("fixed", rear_x, l1, 0.0, r), Wheel("fixed", rear_x, -l1, 0.0, r),
            Wheel("steered", fx, l1, left, r), Wheel("steered", fx, -l1, right, r)]


def rolling_speeds(wheels: Sequence[Wheel], twist: Sequence[float]) -> list[float]:
    """Each wheel's rolling speed [rad/s] for a body twist (all wheels, driven or not)."""
    vx, vy, w = twist
    out = []
    for wh in wheels:
        c, s, k = rolling_row(wh)
        out.append((c * vx + s * vy + k * w) / _rhs_scale(wh))
    return out


# ================================================================================================
# Dual differential drive (§13.5) and four-wheel steer (§13.6)
# ================================================================================================
#
# The book's frame in §13.5–13.6 has y forward and x to the right. Converted to ours
# (x forward, y left): ẋ_ours = ẏ_book, ẏ_ours = −ẋ_book. Axle angles are counter-clockwise in
# both, and an axle angle of 0 (axle across the robot) means rolling straight ahead. Wheel A
# (the book's +x end of the front axle) is the front-right wheel, B front-left, C rear-right,
# D rear-left.

def ddd_fk(L: float, d: float, VA: float, VB: float, VC: float, VD: float, alpha: float,
           beta: float) -> tuple[float, float, float, float, float]:
    """Dual differential drive with free pivots, §13.5, in the body frame (x forward, y left).

    ``L``: half axle of a pod; ``d``: offset of each pivot from the centroid (front pivot at
    +d, rear at −d); ``VA..VD``: wheel ground speeds [m/s]; ``alpha``, ``beta``: front and rear
    pod angles relative to the body. Returns ``(ẋ, ẏ, θ̇, α̇, β̇)`` with

    θ̇ = ((VA+VB) sin α − (VC+VD) sin β) / (4d),  ẏ = ((VA+VB) sin α + (VC+VD) sin β) / 4
    (the book's −ẋ), and ẋ (the book's ẏ) = (VA+VB)/2 cos α = (VC+VD)/2 cos β; when the two
    disagree the wheels slip and the mean is taken (the least-squares twist). The book's
    α̇ = (VA − VB)/(2L) is the pod's turn rate in the world; relative to the body it is less θ̇,
    which is what this returns.

    >>> [round(v, 12) for v in ddd_fk(0.1, 0.3, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0)]
    [1.0, 0.0, 0.0, 0.0, 0.0]
    """
    uf, ur = (VA + VB) / 2.0, (VC + VD) / 2.0
    sa, ca, sb, cb = math.sin(alpha), math.cos(alpha), math.sin(beta), math.cos(beta)
    omega = (uf * sa - ur * sb) / (2.0 * d)
    return ((uf * ca + ur * cb) / 2.0, (uf * sa + ur * sb) / 2.0, omega,
            (VA - VB) / (2.0 * L) - omega, (VC - VD) / (2.0 * L) - omega)


def ddd_slip(VA: float, VB: float, VC: float, VD: float, alpha: float, beta: float) -> float:
    """Residual [m/s] of the free-pivot DDD: the front/rear disagreement in forward speed / √2."""
    return abs((VA + VB) / 2.0 * math.cos(alpha) - (VC + VD) / 2.0 * math.cos(beta)) / math.sqrt(2.0)


def ddd_turn_radius(d: float, theta: float) -> float:
    """Turning radius r = d / (2 sin θ) of §5.4.5 (bicycle approximation of the DDD).

    ``d`` is the wheel base (pivot to pivot, twice the pod offset of :func:`ddd_fk`), θ the
    axle turn angle (front +θ, rear −θ). r is the radius of the circle the pivots run on; the
    centroid runs on a circle of radius (d/2) / tan θ.
    """
    s = math.sin(theta)
    return math.inf if s == 0.0 else d / (2.0 * abs(s))


def ddd_wheels(r: float, L: float, d: float, alpha: float, beta: float,
               front_locked: bool = True, rear_locked: bool = True) -> list[Wheel]:
    """The DDD as general-model wheels.

    A locked pod is two steered wheels (A, B or C, D) rigidly on the body; a free pod is one
    virtual steered wheel at its pivot that rolls at the pod's mean speed (the pod's own turn
    rate absorbs the difference of its wheels). Order: A, B (or the front pivot), C, D (or the
    rear pivot).
    """
    out: list[Wheel] = []
    for x, ang, locked in ((d, alpha, front_locked), (-d, beta, rear_locked)):
        if locked:
            s, c = math.sin(ang), math.cos(ang)
            out += [Wheel("steered", x + L * s, -L * c, ang, r), Wheel("steered", x - L * s, L * c, ang, r)]
        else:
            out.append(Wheel("steered", x, 0.0, ang, r))
    return out


def fws_turn_radius(d: float, theta1: float, theta2: float) -> float:
    """Mean turning radius of the four-wheel steer, §5.4.5: r̄ = d (1/(4 sin θ1) + 1/(4 sin θ2)).

    ``d``: wheel base; θ1, θ2: inner and outer axle angles (front +θ, rear −θ); r̄ is the mean
    of the radii d/(2 sin θ) of the circles the inner and the outer hinges run on.

    >>> round(fws_turn_radius(2.0, math.pi / 6, math.pi / 6), 12)
    2.0
    """
    return d * (1.0 / (4.0 * math.sin(theta1)) + 1.0 / (4.0 * math.sin(theta2)))


def heading_toward(vx: float, vy: float) -> tuple[float, float]:
    """``(heading, speed)`` of a velocity with the heading in (−π/2, π/2] (speed may be negative)."""
    speed = math.hypot(vx, vy)
    if speed == 0.0:
        return 0.0, 0.0
    a = math.atan2(vy, vx)
    if a > math.pi / 2 + 1e-12:
        return a - math.pi, -speed
    if a <= -math.pi / 2 + 1e-12:
        return a + math.pi, -speed
    return a, speed


def point_velocity(twist: Sequence[float], x: float, y: float) -> tuple[float, float]:
    """Body-frame velocity of the body point (x, y) under the twist (vx, vy, ω)."""
    vx, vy, w = twist
    return vx - w * y, vy + w * x


def fws_axle_angles(half_wheelbase: float, half_track: float, radius: float) -> tuple[float, float, float, float]:
    """Axle angles (FL, FR, RL, RR) [rad] for the centroid to circle the ICR (0, ``radius``).

    Each axle points along its hinge's velocity about the ICR (positive radius: a left
    turn); front and rear are mirror images. With θ1, θ2 the inner and outer angles and
    d = 2·half_wheelbase, :func:`fws_turn_radius` gives the mean radius of the hinges' circles.
    """
    twist = (1.0, 0.0, 1.0 / radius)
    return tuple(heading_toward(*point_velocity(twist, x, y))[0]  # type: ignore[return-value]
                 for x, y in ((half_wheelbase, half_track), (half_wheelbase, -half_track),
                              (-half_wheelbase, half_track), (-half_wheelbase, -half_track)))


def fws_spin_angles(half_wheelbase: float, half_track: float) -> tuple[float, float, float, float]:
    """Axle angles (FL, FR, RL, RR) [rad] that let the FWS spin in place about its centre.

    Every hinge then moves perpendicular to the line to the centre; for a square layout these
    are the ±45° of §13.6.
    """
    out = []
    for x, y in ((half_wheelbase, half_track), (half_wheelbase, -half_track),
                 (-half_wheelbase, half_track), (-half_wheelbase, -half_track)):
        out.append(heading_toward(*point_velocity((0.0, 0.0, 1.0), x, y))[0])
    return tuple(out)  # type: ignore[return-value]

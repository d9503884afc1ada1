"""``drive.ideal: true`` reproduces the book's discrete models step for step (no dynamics).

Each drive is run through the simulator (pymunk body, contacts on) with a wheel profile drawn
by hypothesis and compared, every step, with the Euler step of its closed-form kinematics
written out here: McGough §3.12 eq. 3.3 (``ddstep``), §5.4.3 eq. 5.5 (Mecanum), §5.4.4 (the
car with a driven rear axle), §13.5 (DDD with free pivots) and the general wheel model of
ch. 13 (FWS with locked axles).
"""

from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

import arena
from arena.controller import FunctionController, Wheels
from arena.drives import AckermannCommand, DDDCommand, FWSCommand, MecanumWheels
from arena.kinematics import Wheel, ddd_fk, general_fk


def ddstep(xc: float, yc: float, qc: float, r: float, l: float, dt: float, w1: float, w2: float):
    """The book's ``ddstep`` (McGough §3.12.1, eq. 3.3), as printed."""
    xn = xc + (r * dt / 2.0) * (w1 + w2) * math.cos(qc)
    yn = yc + (r * dt / 2.0) * (w1 + w2) * math.sin(qc)
    qn = qc + (r * dt / (2.0 * l)) * (w1 - w2)
    return xn, yn, qn


def run_ideal(drive: dict[str, Any], command: Callable[[float], Any], pose, steps: int, dt: float,
              size=(60, 60), radius: float = 0.3) -> np.ndarray:
    """The robot's pose after every step ``(t, x, y, theta)`` with ``command(t)`` each step."""
    doc = {"max_time": steps * dt, "dt": dt, "world": {"size": list(size)},
           "record": {"rate": 1.0 / dt},
           "robots": [{"name": "r1", "pose": [pose[0], pose[1], math.degrees(pose[2])],
                       "model": {"shape": {"type": "circle", "radius": radius},
                                 "drive": dict(drive, ideal=True)}}]}
    sim = arena.load_text(yaml.safe_dump(doc))
    sim.attach_controller(sim.robots[0], FunctionController(lambda obs: command(obs.t)))
    result = sim.run()
    traj = result.robots["r1"].trajectory
    assert result.robots["r1"].clipped_steps == 0
    assert len(traj) == steps + 1
    return traj[:, :4]


def profile(a: float, b: float, c: float) -> Callable[[float], float]:
    """A smooth wheel speed profile [rad/s]: a + b t + c sin 3t."""
    return lambda t: a + b * t + c * math.sin(3.0 * t)


COEF = st.tuples(st.floats(-6, 6), st.floats(-3, 3), st.floats(-4, 4))


def euler(pose, twist_of: Callable[[float, tuple], tuple], steps: int, dt: float) -> np.ndarray:
    """Euler steps of a body twist ``(vx, vy, omega)`` at the start of each step (eq. 3.3's form)."""
    x, y, q = pose
    out = [(0.0, x, y, q)]
    for k in range(steps):
        vx, vy, w = twist_of(k * dt, (x, y, q))
        c, s = math.cos(q), math.sin(q)
        x, y, q = x + dt * (c * vx - s * vy), y + dt * (s * vx + c * vy), q + dt * w
        out.append(((k + 1) * dt, x, y, q))
    return np.array(out)


# -- §3.12: the book's tables ---------------------------------------------------------------------

BOOK_TABLE_CONSTANT = """
0.1 1.15296843746 2.12884353745 0.7
0.5 1.76484218728 2.64421768724 0.7
1.0 2.52968437457 3.28843537448 0.7
"""
BOOK_TABLE_RAMP = """
0.1 1.00764842187 2.00644217687 0.7
0.2 1.02294526562 2.01932653062 0.701666666667
0.5 1.11424084437 2.09720431822 0.716666666667
1.0 1.40976195869 2.36670305715 0.775
"""


@pytest.mark.parametrize("table,w1,w2", [
    (BOOK_TABLE_CONSTANT, lambda t: 2.0, lambda t: 2.0),
    (BOOK_TABLE_RAMP, lambda t: 0.1 + 2 * t, lambda t: 0.1),
])
def test_ideal_differential_drive_reproduces_the_ddstep_tables(table: str, w1, w2) -> None:
    """McGough §3.12.1: r = 1, L = 6, dt = 0.1 from (1, 2, 0.7); the book prints 11-12 digits."""
    drive = {"type": "differential", "wheel_radius": 1.0, "axle_half_length": 6.0}
    traj = run_ideal(drive, lambda t: Wheels(w1(t), w2(t)), (1.0, 2.0, 0.7), 10, 0.1, size=(10, 10))
    for line in table.strip().splitlines():
        t, x, y, q = map(float, line.split())
        row = traj[int(round(t / 0.1))]
        assert row[0] == pytest.approx(t, abs=1e-12)
        assert row[1:] == pytest.approx([x, y, q], abs=1e-9)


@settings(max_examples=15, deadline=None)
@given(right=COEF, left=COEF, q0=st.floats(-math.pi, math.pi))
def test_ideal_differential_drive_is_ddstep_step_for_step(right, left, q0) -> None:
    r, L, dt, steps = 0.05, 0.15, 0.01, 300
    w1, w2 = profile(*right), profile(*left)
    traj = run_ideal({"type": "differential", "wheel_radius": r, "axle_half_length": L},
                     lambda t: Wheels(w1(t), w2(t)), (30.0, 30.0, q0), steps, dt)
    x, y, q = 30.0, 30.0, q0
    for k in range(steps):
        x, y, q = ddstep(x, y, q, r, L, dt, w1(k * dt), w2(k * dt))
        assert traj[k + 1, 1:] == pytest.approx([x, y, q], abs=1e-9)


@settings(max_examples=12, deadline=None)
@given(coefs=st.lists(COEF, min_size=4, max_size=4), q0=st.floats(-math.pi, math.pi))
def test_ideal_mecanum_follows_eq_5_5_step_for_step(coefs, q0) -> None:
    r, L1, L2, dt, steps = 0.05, 0.15, 0.2, 0.01, 300
    w = [profile(*c) for c in coefs]

    def twist(t, pose):   # eq. 5.5 in the body frame
        fl, fr, bl, br = (f(t) for f in w)
        return (r / 4 * (fl + fr + bl + br), r / 4 * (-fl + fr + bl - br),
                r / (4 * (L1 + L2)) * (-fl + fr - bl + br))

    traj = run_ideal({"type": "mecanum", "wheel_radius": r, "half_track": L1, "half_wheelbase": L2},
                     lambda t: MecanumWheels(*(f(t) for f in w)), (30.0, 30.0, q0), steps, dt)
    assert traj == pytest.approx(euler((30.0, 30.0, q0), twist, steps, dt), abs=1e-9)


@settings(max_examples=12, deadline=None)
@given(speed=COEF, steer=st.tuples(st.floats(-0.4, 0.4), st.floats(-0.1, 0.1), st.floats(-0.2, 0.2)),
       q0=st.floats(-math.pi, math.pi))
def test_ideal_ackermann_is_the_cars_kinematics_with_its_steering_at_once(speed, steer, q0) -> None:
    """§5.4.4 with the rear axle driven: v = r φ̇, θ̇ = v tan θS / L2 (the book's simple steer
    with the front wheel's speed v / cos θS); ideal: the steering takes its target at once.
    The steering profile stays within max_steer_deg over the 3 s (|θS| <= 0.9 rad < 60 deg):
    the position limit still acts on ideal kinematics."""
    r, L2, dt, steps = 0.05, 0.4, 0.01, 300
    w, s = profile(*speed), profile(*steer)

    def twist(t, pose):
        v = r * w(t)
        return (v, 0.0, v * math.tan(s(t)) / L2)

    drive = {"type": "ackermann", "wheel_radius": r, "track": 0.3, "wheelbase": L2, "max_steer_deg": 60,
             "max_steer_rate_deg": 10}   # the rate limit does not act on ideal kinematics
    traj = run_ideal(drive, lambda t: AckermannCommand(w(t), s(t)), (30.0, 30.0, q0), steps, dt)
    assert traj == pytest.approx(euler((30.0, 30.0, q0), twist, steps, dt), abs=1e-9)


@settings(max_examples=12, deadline=None)
@given(coefs=st.lists(COEF, min_size=4, max_size=4), q0=st.floats(-math.pi, math.pi))
def test_ideal_ddd_with_free_pivots_follows_section_13_5(coefs, q0) -> None:
    r, L, d, dt, steps = 0.05, 0.1, 0.25, 0.01, 300
    w = [profile(*c) for c in coefs]
    pods = [0.0, 0.0]

    def twist(t, pose):
        vx, vy, om, ad, bd = ddd_fk(L, d, *(r * f(t) for f in w), pods[0], pods[1])
        pods[0] = math.remainder(pods[0] + ad * dt, 2 * math.pi)
        pods[1] = math.remainder(pods[1] + bd * dt, 2 * math.pi)
        return vx, vy, om

    drive = {"type": "ddd", "wheel_radius": r, "pod_half_axle": L, "pod_offset": d, "pivots": "free"}
    traj = run_ideal(drive, lambda t: DDDCommand(*(f(t) for f in w)), (30.0, 30.0, q0), steps, dt)
    assert traj == pytest.approx(euler((30.0, 30.0, q0), twist, steps, dt), abs=1e-9)


@settings(max_examples=12, deadline=None)
@given(coefs=st.lists(COEF, min_size=4, max_size=4), q0=st.floats(-math.pi, math.pi))
def test_ideal_fws_with_locked_axles_follows_the_general_model(coefs, q0) -> None:
    """Ch. 13: four steered wheels locked straight ahead, the least-squares twist of J1 ξ = J2 φ̇."""
    r, D, W, L, dt, steps = 0.05, 0.2, 0.2, 0.06, 0.01, 300
    w = [profile(*c) for c in coefs]
    wheels = [Wheel("steered", hx, hy + s * L, 0.0, r)
              for (hx, hy), s in zip(((D, W), (D, -W), (-D, W), (-D, -W)), (1, -1, 1, -1))]

    def twist(t, pose):
        return general_fk(wheels, [f(t) for f in w])[0]

    drive = {"type": "fws", "wheel_radius": r, "half_wheelbase": D, "half_track": W, "axle_half_length": L}
    traj = run_ideal(drive, lambda t: FWSCommand(*(f(t) for f in w)), (30.0, 30.0, q0), steps, dt)
    assert traj == pytest.approx(euler((30.0, 30.0, q0), twist, steps, dt), abs=1e-9)


def test_ideal_kinematics_still_stops_at_walls() -> None:
    drive = {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.15, "ideal": True}
    doc = {"max_time": 3.0, "world": {"size": [4, 4]},
           "robots": [{"name": "r1", "pose": [2, 2, 0], "model": {"shape": {"type": "circle", "radius": 0.2},
                                                                 "drive": drive}}]}
    sim = arena.load_text(yaml.safe_dump(doc))
    sim.attach_controller(sim.robots[0], FunctionController(lambda obs: Wheels(20.0, 20.0)))
    r = sim.run().robots["r1"]
    assert r.collisions > 0 and 3.7 < r.final_pose[0] < 3.81   # 1 m/s for 3 s, stopped by the wall at x = 4


def test_ideal_off_is_the_default_and_lags_the_book_by_the_dynamics() -> None:
    """Without ``ideal`` the body's force caps act: the same profile no longer matches ddstep."""
    drive = {"type": "differential", "wheel_radius": 1.0, "axle_half_length": 6.0, "max_wheel_accel": 5.0}
    doc = {"max_time": 1.0, "dt": 0.1, "world": {"size": [10, 10]}, "record": {"rate": 10},
           "robots": [{"name": "r1", "pose": [1, 2, math.degrees(0.7)],
                       "model": {"shape": {"type": "circle", "radius": 0.3}, "drive": drive}}]}
    sim = arena.load_text(yaml.safe_dump(doc))
    sim.attach_controller(sim.robots[0], FunctionController(lambda obs: Wheels(2.0, 2.0)))
    x = sim.run().robots["r1"].final_pose[0]
    assert abs(x - 2.52968437457) > 0.1

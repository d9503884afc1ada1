"""McGough §13.5–13.6 (and §5.4.5): the turning radii of the dual differential drive and
the four-wheel steer.

DDD: pods on pivots a wheel base d apart, turned to +θ (front) and −θ (rear): the pivots run
on circles of radius r = d / (2 sin θ). FWS: axles at the inner and outer angles θ1, θ2: the
mean radius of the hinges' circles is r̄ = d (1/(4 sin θ1) + 1/(4 sin θ2)). Each robot is
given a turn as a Twist (ω = v / R about a centre R to its left); the drive steers its pods
or axles to it and drives. The radii are measured by fitting circles to the pivots' and
hinges' recorded paths, and compared with the formulas at the angles the drive settled at.

    python examples/book/ch13_radii.py
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _book  # noqa: E402

from arena import Twist  # noqa: E402
from arena.kinematics import ddd_turn_radius, fws_turn_radius  # noqa: E402

V, CENTRE, DT, T, SETTLE = 0.3, 1.2, 0.01, 20.0, 6.0


def _points(traj: np.ndarray, bx: float, by: float) -> np.ndarray:
    """World path of the body-frame point (bx, by) after the drive has settled."""
    rows = traj[traj[:, 0] >= SETTLE]
    c, s = np.cos(rows[:, 3]), np.sin(rows[:, 3])
    return np.column_stack([rows[:, 1] + c * bx - s * by, rows[:, 2] + s * bx + c * by])


def ddd() -> dict[str, float]:
    d_off = 0.25
    drive = {"type": "ddd", "wheel_radius": 0.05, "pod_half_axle": 0.1, "pod_offset": d_off, "ideal": True}
    text = _book.scenario(drive, pose=(5.0, 5.0, 0.0), max_time=T, dt=DT, size=(10, 10), radius=0.3)
    traj = _book.run(text, lambda obs: Twist(V, V / CENTRE)).trajectory
    alpha, beta = traj[-1, 4], traj[-1, 5]
    # both pivots: the circles' centre sits v Δt / 2 behind the body's y axis (see fws)
    radius = np.mean([_book.fit_circle(_points(traj, x, 0.0))[2] for x in (d_off, -d_off)])
    return {"theta": alpha, "beta": beta, "book": ddd_turn_radius(2 * d_off, alpha), "arena": float(radius)}


def fws() -> dict[str, float]:
    D, W = 0.2, 0.15
    drive = {"type": "fws", "wheel_radius": 0.05, "half_wheelbase": D, "half_track": W, "axle_half_length": 0.05,
             "ideal": True, "align_tol_deg": 0.01}   # axles aligned to 2e-4 deg before driving
    text = _book.scenario(drive, pose=(5.0, 5.0, 0.0), max_time=T, dt=DT, size=(10, 10), radius=0.3)
    traj = _book.run(text, lambda obs: Twist(V, V / CENTRE)).trajectory
    fl, fr = traj[-1, 4], traj[-1, 5]
    # front and rear hinges together: Euler's step (eq. 3.3) moves along the heading at the
    # step's start, which puts the centre of the circles v Δt / 2 behind the body's y axis;
    # the front hinges' radii are off by that to first order, the rear ones by its opposite
    inner = np.mean([_book.fit_circle(_points(traj, x, W))[2] for x in (D, -D)])
    outer = np.mean([_book.fit_circle(_points(traj, x, -W))[2] for x in (D, -D)])
    return {"theta1": fl, "theta2": fr, "book": fws_turn_radius(2 * D, fl, fr), "arena": float(inner + outer) / 2}


def solve() -> dict[str, dict[str, float]]:
    return {"ddd": ddd(), "fws": fws()}


def main() -> None:
    got = solve()
    a, b = got["ddd"], got["fws"]
    print(f"DDD pods at {math.degrees(a['theta']):.4f} / {math.degrees(a['beta']):.4f} deg (§13.5)")
    _book.report([("pivot circle radius [m]", a["book"], a["arena"])], "  r = d / (2 sin theta)")
    print(f"FWS axles at {math.degrees(b['theta1']):.4f} (inner) / {math.degrees(b['theta2']):.4f} (outer) deg (§13.6)")
    _book.report([("mean hinge radius [m]", b["book"], b["arena"])], "  r = d (1/(4 sin t1) + 1/(4 sin t2))")


if __name__ == "__main__":
    main()

"""McGough §3.15 problem 8: the motion of a differential drive robot for the wheel speeds
φ̇1 = 2 + 2e^(−t), φ̇2 = 2 + e^(−2t), 0 ≤ t ≤ 10, with D = 10 (r = 5) and L = 20, from (0, 0, 0).

The book's answer is the solution of the kinematic ODE (eq. 3.1), here integrated with
RK4 at Δt = 10⁻⁴ s. ``drive.ideal`` is the book's Euler step (eq. 3.3) at Δt = 0.01 s: it
ends within the Euler error of the ODE. Without ``ideal`` the robot has mass and the body
follows the wheels through force caps (``max_accel``, 20 m/s² by default): the wheels ask
for 17.5 m/s at once, the body needs most of a second to get there, ends metres short,
and the run says so (``clipped_steps``, ``max_excess``, a warning).

    python examples/book/ch3_ode.py
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _book  # noqa: E402

R, L, T = 5.0, 20.0, 10.0
SPEEDS = ["2 + 2*exp(-t)", "2 + exp(-2*t)"]


def rhs(t: float, s: np.ndarray) -> np.ndarray:
    w1, w2 = 2 + 2 * math.exp(-t), 2 + math.exp(-2 * t)
    v = R / 2 * (w1 + w2)
    return np.array([v * math.cos(s[2]), v * math.sin(s[2]), R / (2 * L) * (w1 - w2)])


def ode_end(dt: float = 1e-4) -> np.ndarray:
    """The pose at t = 10 s by RK4 (the ODE's answer to ~1e-10)."""
    s, t = np.zeros(3), 0.0
    for _ in range(int(round(T / dt))):
        k1 = rhs(t, s)
        k2 = rhs(t + dt / 2, s + dt / 2 * k1)
        k3 = rhs(t + dt / 2, s + dt / 2 * k2)
        k4 = rhs(t + dt, s + dt * k3)
        s, t = s + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4), t + dt
    return s


def run(ideal: bool):
    drive = {"type": "differential", "wheel_radius": R, "axle_half_length": L, "ideal": ideal}
    text = _book.scenario(drive, max_time=T, size=(10, 10), radius=1.0,
                          controller={"class": "controllers.wheel_profile:WheelProfile", "params": {"speeds": SPEEDS}})
    return _book.run(text)


def solve() -> dict[str, object]:
    return {"ode": ode_end(), "ideal": run(True), "default": run(False)}


def main() -> None:
    got = solve()
    ode = got["ode"]
    print("§3.15 #8: phi1 = 2 + 2 exp(-t), phi2 = 2 + exp(-2t), r = 5, L = 20, 10 s")
    print(f"  the ODE (RK4)            end ({ode[0]:10.4f}, {ode[1]:10.4f}) m, heading {math.degrees(ode[2]):8.3f} deg")
    for name in ("ideal", "default"):
        r = got[name]
        x, y, q = r.final_pose
        print(f"  arena {name:<8}           end ({x:10.4f}, {y:10.4f}) m, heading {math.degrees(q):8.3f} deg, "
              f"{math.dist((x, y), ode[:2]):.3f} m from the ODE's end")
        if r.clipped_steps:
            e = r.max_excess["max_accel"]
            print(f"    limited on {r.clipped_steps} of {r.driven_steps} steps: max_accel, up to {e['excess']:.0f} "
                  f"{e['unit']} over")


if __name__ == "__main__":
    main()

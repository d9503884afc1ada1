"""McGough §5.8 problem 4: the path of a Mecanum robot for given wheel rotations (eq. 5.5).

L1 = 0.30 m, L2 = 0.20 m, r = 0.08 m; φ̇1 = 0.75 cos(t/3), φ̇2 = 1.5 cos(t/3), φ̇3 = −1.0,
φ̇4 = 0.5 (front-left, front-right, back-left, back-right) from (0, 0, 0) with Δt = 0.05
for 200 iterations (10 s). The book's answer is the Euler iteration of eq. 5.5; with
``drive.ideal`` arena's path is that iteration step for step.

    python examples/book/ch5_mecanum.py
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _book  # noqa: E402

R, L1, L2, DT, STEPS = 0.08, 0.30, 0.20, 0.05, 200
SPEEDS = ["0.75*cos(t/3.0)", "1.5*cos(t/3.0)", "-1.0", "0.5"]


def wheels(t: float) -> tuple[float, float, float, float]:
    return 0.75 * math.cos(t / 3.0), 1.5 * math.cos(t / 3.0), -1.0, 0.5


def book_path() -> np.ndarray:
    """Eq. 5.5 iterated with Euler's method, as the problem asks: rows (x, y, θ)."""
    x = y = q = 0.0
    out = [(x, y, q)]
    for i in range(STEPS):
        w1, w2, w3, w4 = wheels(i * DT)
        vx = R / 4 * (w1 + w2 + w3 + w4)
        vy = R / 4 * (-w1 + w2 + w3 - w4)
        om = R / (4 * (L1 + L2)) * (-w1 + w2 - w3 + w4)
        x, y, q = (x + DT * (vx * math.cos(q) - vy * math.sin(q)), y + DT * (vx * math.sin(q) + vy * math.cos(q)),
                   q + DT * om)
        out.append((x, y, q))
    return np.array(out)


def solve() -> np.ndarray:
    """Arena's path: rows (x, y, θ) after each step, the start first."""
    drive = {"type": "mecanum", "wheel_radius": R, "half_track": L1, "half_wheelbase": L2, "ideal": True}
    text = _book.scenario(drive, max_time=STEPS * DT, dt=DT, size=(2, 2), radius=0.3,
                          controller={"class": "controllers.wheel_profile:WheelProfile", "params": {"speeds": SPEEDS}})
    return _book.run(text).trajectory[:, 1:4]


def main() -> None:
    got, book = solve(), book_path()
    print("Mecanum path of §5.8 #4 (eq. 5.5, 200 steps of 0.05 s)")
    for i in (0, 50, 100, 150, 200):
        print(f"  t = {i * DT:4.1f} s  book ({book[i, 0]: .6f}, {book[i, 1]: .6f}, {book[i, 2]: .6f})"
              f"  arena ({got[i, 0]: .6f}, {got[i, 1]: .6f}, {got[i, 2]: .6f})")
    print(f"  largest difference over the path {np.abs(got - book).max():.1e}")


if __name__ == "__main__":
    main()

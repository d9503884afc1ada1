"""An ∞ path for a Mecanum robot by inverse kinematics (McGough §5.4.3 eq. 5.6, §3.15 #17),
and what the wheel speed limit does to it.

The path x = A sin(2πt/P), y = B sin(4πt/P), heading fixed, needs the body velocity
(ẋ, ẏ) and so the wheel speeds of eq. 5.6, (ẋ ∓ ẏ)/r; at its fastest (the centre crossing)
that is (|ẋ| + |ẏ|)/r. Driven in P = 10 s the path asks for more than the 20 rad/s the
wheels can turn: the drive scales the wheels down (same direction, slower), the robot falls
behind the path and ends off it, and the run says so (``clipped_steps``, ``max_excess``
and a warning). In P = 14 s every wheel stays within the limit and the open-loop robot ends
on the path's end point.

    python examples/book/ch5_infinity.py
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _book  # noqa: E402

R, L1, L2, A, B = 0.05, 0.15, 0.2, 1.0, 0.5
DRIVE = {"type": "mecanum", "wheel_radius": R, "half_track": L1, "half_wheelbase": L2, "ideal": True}


def peak_wheel_speed(period: float) -> float:
    """The fastest wheel speed eq. 5.6 asks for along the path [rad/s]: (|ẋ| + |ẏ|)/r at t = 0."""
    return (A * 2 * math.pi / period + B * 4 * math.pi / period) / R


def drive(period: float) -> dict[str, object]:
    x, y = f"{A}*sin(2*pi*t/{period})", f"{B}*sin(4*pi*t/{period})"
    text = _book.scenario(DRIVE, pose=(0.0, 0.0, 0.0), max_time=period * 1.25, size=(1, 1), radius=0.25,
                          controller={"class": "controllers.path_ik:PathIK",
                                      "params": {"x": x, "y": y, "t_end": period * 1.25, "heading": "fixed"}})
    r = _book.run(text)
    t = period * 1.25          # the path's end: p(1.25 P) = (A, 0)
    end = (A * math.sin(2 * math.pi * t / period), B * math.sin(4 * math.pi * t / period))
    return {"peak": peak_wheel_speed(period), "clipped_steps": r.clipped_steps, "steps": r.driven_steps,
            "max_excess": r.max_excess, "end_error": math.dist(r.final_pose[:2], end)}


def solve() -> dict[float, dict[str, object]]:
    return {10.0: drive(10.0), 14.0: drive(14.0)}


def main() -> None:
    for period, got in solve().items():
        print(f"∞ in P = {period:g} s: the path needs up to {got['peak']:.2f} rad/s (limit 20)")
        if got["clipped_steps"]:
            e = got["max_excess"]["max_wheel_speed"]
            print(f"  limited on {got['clipped_steps']} of {got['steps']} steps, up to {e['excess']:.2f} "
                  f"{e['unit']} over max_wheel_speed")
        else:
            print("  never limited")
        print(f"  end {got['end_error']:.4f} m from the path's end point")


if __name__ == "__main__":
    main()

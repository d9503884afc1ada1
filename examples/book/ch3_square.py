"""McGough §3.15 problem 16: the square (0,0), (10,0), (10,10), (0,10) at unit speed,
stopping to turn at each corner, with r = 1 and L = 4 (the robot of problem 15).

The book's answer (eq. 3.5 with κ = 0 on an edge, v = 0 at a corner): on an edge both wheels
turn at φ̇ = v/r = 1 rad/s for 10 s; at a corner the robot spins a quarter turn in place,
φ̇1 = −φ̇2 = Lω/r, here 2 rad/s for π s (ω = 0.5 rad/s). The initial pose is (0, 0, 0).
With ``drive.ideal`` every corner is reached exactly and the robot ends at its start with
a heading of 2π.

    python examples/book/ch3_square.py
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _book  # noqa: E402

R, L, SIDE, V, OMEGA = 1.0, 4.0, 10.0, 1.0, 0.5
CORNERS = [(10.0, 0.0), (10.0, 10.0), (0.0, 10.0), (0.0, 0.0)]


def wheel_script() -> list[dict]:
    """The book's answer as a script of wheel speeds [rad/s] (right, left) and durations."""
    edge = {"duration": SIDE / V, "wheels": {"right": V / R, "left": V / R}}
    turn = {"duration": (math.pi / 2) / OMEGA, "wheels": {"right": L * OMEGA / R, "left": -L * OMEGA / R}}
    return [edge, turn] * 4


def solve() -> dict[str, object]:
    steps = wheel_script()
    total = sum(s["duration"] for s in steps)
    drive = {"type": "differential", "wheel_radius": R, "axle_half_length": L, "ideal": True}
    text = _book.scenario(drive, max_time=total, size=(12, 12), radius=0.5,
                          controller={"class": "controllers.drive_demos:Script", "params": {"steps": steps}})
    result = _book.run(text)
    traj = result.trajectory
    ends = np.cumsum([s["duration"] for s in steps])[0::2]     # the end of each edge
    corners = [tuple(float(v) for v in traj[int(round(t / 0.01)), 1:3]) for t in ends]
    return {"status": result.status, "corners": corners, "final_pose": result.final_pose}


def main() -> None:
    got = solve()
    print("The square of §3.15 #16 (r = 1, L = 4, unit speed, stop and turn)")
    print(f"  wheel speeds: edges 1 rad/s both for 10 s; corners +2 / -2 rad/s for pi s")
    for (bx, by), (x, y) in zip(CORNERS, got["corners"]):
        print(f"  corner book ({bx:4.1f}, {by:4.1f})  arena ({x:.9f}, {y:.9f})  error {math.hypot(x - bx, y - by):.1e} m")
    x, y, q = got["final_pose"]
    print(f"  final heading {math.degrees(q):.9f} deg (book 360), status {got['status']}")


if __name__ == "__main__":
    main()

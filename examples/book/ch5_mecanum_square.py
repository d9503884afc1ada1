"""McGough §5.4.3: a Mecanum robot drives a square without turning, by the motion table.

The table of §5.4.3 says which wheels turn forward and which back for each direction
(front-left, front-right, back-left, back-right): forward (+, +, +, +), left (−, +, +, −),
back (−, −, −, −), right (+, −, −, +). With all four at φ̇ = v/r for side/v seconds, eq. 5.5
gives a body velocity of r φ̇ along that direction and no rotation: the robot visits the
corners (1, 0), (1, 1), (0, 1), (0, 0) of a 1 m square with its heading unchanged.

    python examples/book/ch5_mecanum_square.py
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _book  # noqa: E402

R, SIDE, V = 0.05, 1.0, 0.25
TABLE = {"forward": (1, 1, 1, 1), "left": (-1, 1, 1, -1), "back": (-1, -1, -1, -1), "right": (1, -1, -1, 1)}
CORNERS = [(1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.0, 0.0)]


def solve() -> dict[str, object]:
    w = V / R
    steps = [{"duration": SIDE / V, "mecanum": dict(zip(("fl", "fr", "bl", "br"), (s * w for s in signs)))}
             for signs in TABLE.values()]
    drive = {"type": "mecanum", "wheel_radius": R, "half_track": 0.15, "half_wheelbase": 0.2, "ideal": True}
    text = _book.scenario(drive, max_time=4 * SIDE / V, size=(2, 2), radius=0.25,
                          controller={"class": "controllers.drive_demos:Script", "params": {"steps": steps}})
    r = _book.run(text)
    ends = np.cumsum([s["duration"] for s in steps])
    corners = [tuple(float(v) for v in r.trajectory[int(round(t / 0.01)), 1:3]) for t in ends]
    return {"status": r.status, "corners": corners, "max_heading": float(np.abs(r.trajectory[:, 3]).max())}


def main() -> None:
    got = solve()
    print("Mecanum square by the motion table of §5.4.3 (1 m sides at 0.25 m/s, no turning)")
    for (bx, by), (x, y) in zip(CORNERS, got["corners"]):
        print(f"  corner book ({bx:.1f}, {by:.1f})  arena ({x:.9f}, {y:.9f})  error {math.hypot(x - bx, y - by):.1e} m")
    print(f"  largest heading on the way {got['max_heading']:.1e} rad (book 0), status {got['status']}")


if __name__ == "__main__":
    main()

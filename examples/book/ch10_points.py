"""McGough §10.2 problems 1 and 2: drive through points with a P controller on the heading
(§10.1.4), ramping up at the first point and down to a stop at the last (§10.1.8).

Problem 1: (0, 0), (1, 1), (2, 0), (3, −1) at uniform speed. Problem 2: twelve points on a
figure 8, x = 2 sin(2πk/12), y = sin(4πk/12), and back to the start. The book's answer is
the picture of the path through the points; checked here: the robot passes each point
within the controller's ``reach``, stops within ``tolerance`` of the last one, and drives a
path no longer than the polyline through the points (a P controller cuts the corners).

    python examples/book/ch10_points.py
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _book  # noqa: E402

ROBOT = str(Path(__file__).resolve().parents[2] / "robots" / "nav_bump.yaml")
REACH, TOLERANCE, SPEED = 0.15, 0.05, 0.3
PROBLEM_1 = [(0.0, 0.0), (1.0, 1.0), (2.0, 0.0), (3.0, -1.0)]
FIGURE_8 = [(2 * math.sin(2 * math.pi * k / 12), math.sin(4 * math.pi * k / 12)) for k in range(13)]


def drive(points: list[tuple[float, float]], heading: float) -> dict[str, object]:
    """Run the Waypoints controller through ``points`` from the first, facing ``heading``."""
    text = _book.scenario({"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.15},
                          pose=(points[0][0], points[0][1], heading), max_time=120.0, size=(1, 1))
    import yaml
    doc = yaml.safe_load(text)
    doc["robots"][0]["model"] = ROBOT
    doc["robots"][0]["controller"] = {"class": "controllers.waypoints:Waypoints",
                                      "params": {"points": [list(p) for p in points[1:]], "speed": SPEED,
                                                 "kp": 2.0, "accel": 0.5, "reach": REACH,
                                                 "tolerance": TOLERANCE}}
    result = _book.run(yaml.safe_dump(doc))
    xy = result.trajectory[:, 1:3]
    passed = [float(np.min(np.hypot(xy[:, 0] - px, xy[:, 1] - py))) for px, py in points[1:-1]]
    end = result.final_pose
    polyline = sum(math.dist(a, b) for a, b in zip(points, points[1:]))
    return {"status": result.status, "closest": passed, "end_error": math.dist(end[:2], points[-1]),
            "path_length": result.path_length, "polyline": polyline, "time": result.time_to_goal}


def solve() -> dict[str, dict[str, object]]:
    return {"points": drive(PROBLEM_1, math.pi / 4), "figure8": drive(FIGURE_8, math.atan2(1.0, 1.0))}


def main() -> None:
    for name, got in solve().items():
        print(f"§10.2 {'#1' if name == 'points' else '#2'} ({name}): status {got['status']}")
        print(f"  closest approach to each inner point [m]: " + ", ".join(f"{d:.3f}" for d in got["closest"])
              + f"  (reach {REACH})")
        print(f"  end {got['end_error']:.3f} m from the last point (tolerance {TOLERANCE}); path "
              f"{got['path_length']:.3f} m, polyline through the points {got['polyline']:.3f} m")


if __name__ == "__main__":
    main()

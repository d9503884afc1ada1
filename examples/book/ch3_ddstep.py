"""McGough §3.12.1, eq. 3.3: the ``ddstep`` tables, step for step, with ``drive.ideal``.

r = 1, L = 6, Δt = 0.1 from the pose (1, 2, 0.7): first both wheels at 2 rad/s, then the
right wheel ramping, w1 = 0.1 + 2t, w2 = 0.1. The book prints ten steps of each.

    python examples/book/ch3_ddstep.py
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _book  # noqa: E402

from arena import Wheels  # noqa: E402

DRIVE = {"type": "differential", "wheel_radius": 1.0, "axle_half_length": 6.0, "ideal": True}
#: the book's printed tables: t, x, y, q
CONSTANT = [(0.1, 1.15296843746, 2.12884353745, 0.7), (0.2, 1.30593687491, 2.2576870749, 0.7),
            (0.5, 1.76484218728, 2.64421768724, 0.7), (1.0, 2.52968437457, 3.28843537448, 0.7)]
RAMP = [(0.1, 1.00764842187, 2.00644217687, 0.7), (0.2, 1.02294526562, 2.01932653062, 0.701666666667),
        (0.5, 1.11424084437, 2.09720431822, 0.716666666667), (1.0, 1.40976195869, 2.36670305715, 0.775)]


def solve() -> dict[str, list[tuple[float, float, float, float]]]:
    """Arena's pose after each of the ten steps of both examples: ``{name: [(t, x, y, q)]}``."""
    text = _book.scenario(DRIVE, pose=(1.0, 2.0, 0.7), max_time=1.0, dt=0.1, size=(5, 5))
    out = {}
    for name, wheels in (("constant", lambda t: Wheels(2.0, 2.0)), ("ramp", lambda t: Wheels(0.1 + 2 * t, 0.1))):
        traj = _book.run(text, lambda obs, w=wheels: w(obs.t)).trajectory
        out[name] = [tuple(float(v) for v in row[:4]) for row in traj[1:]]
    return out


def main() -> None:
    got = solve()
    for name, table in (("constant", CONSTANT), ("ramp", RAMP)):
        print(f"ddstep, {name} wheel speeds (McGough §3.12.1)")
        print("     t   x book       x arena      y book       y arena      q book       q arena")
        for t, x, y, q in table:
            row = got[name][int(round(t / 0.1)) - 1]
            print(f"  {t:4.1f}  {x:.10f} {row[1]:.10f} {y:.10f} {row[2]:.10f} {q:.10f} {row[3]:.10f}")
        worst = max(max(abs(a - b) for a, b in zip(r[1:], got[name][int(round(r[0] / 0.1)) - 1][1:]))
                    for r in table)
        print(f"  largest difference {worst:.1e} (the book prints 11-12 digits)\n")


if __name__ == "__main__":
    main()

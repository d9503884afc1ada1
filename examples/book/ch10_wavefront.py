"""McGough §4.6 and §10.2 problem 3: navigate by the wave-front on a map with several
obstacles.

The wave labels every free cell with its travel distance to the goal (8 neighbours, a
diagonal step √2); in open space that is the octile distance max(Δ) + (√2 − 1) min(Δ),
and descending the labels from the start gives a shortest grid path. The robot (given the
map, §4.6) plans on the map of ``ch17_brushfire`` grown by its radius and drives the path
from (1, 1) to (14, 8).

    python examples/book/ch10_wavefront.py
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _book  # noqa: E402

from ch17_brushfire import OBSTACLES  # noqa: E402
from arena.controllers._grid import wave_fill  # noqa: E402

ROBOT = str(Path(__file__).resolve().parents[2] / "robots" / "nav_bump.yaml")
START, GOAL = (1.0, 1.0), (14.0, 8.0)


def open_space_wave(shape=(20, 30), goal=(4, 7)) -> tuple[np.ndarray, np.ndarray]:
    """The wave on an empty grid and the octile distance it should equal."""
    wave = wave_fill(np.zeros(shape, dtype=bool), goal)
    gy, gx = np.indices(shape)
    dy, dx = np.abs(gy - goal[0]), np.abs(gx - goal[1])
    return wave, np.maximum(dy, dx) + (math.sqrt(2) - 1) * np.minimum(dy, dx)


def solve() -> dict[str, object]:
    doc = yaml.safe_load(_book.scenario({"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.15},
                                        pose=(*START, 0.0), size=(15, 10), max_time=200.0))
    doc["world"]["obstacles"] = OBSTACLES
    doc["world"]["border"] = True
    doc["robots"][0].update(model=ROBOT, goal=list(GOAL), controller={"class": "controllers.wavefront:Wavefront",
                                                                     "params": {"resolution": 0.1}})
    import arena
    sim = arena.load_text(yaml.safe_dump(doc))
    result = sim.run()
    r = result.robots["r1"]
    plan = next(e for e in result.events if e["type"] == "path")
    return {"status": r.status, "planned": plan["length"], "driven": r.path_length,
            "straight": math.dist(START, GOAL), "collisions": r.collisions}


def main() -> None:
    wave, octile = open_space_wave()
    print("Wave-front (§4.6): open-space labels against the octile distance: largest difference "
          f"{np.abs(wave - octile).max():.1e} cells")
    got = solve()
    print(f"§10.2 #3 from {START} to {GOAL}: status {got['status']}, {got['collisions']} collisions")
    print(f"  planned {got['planned']:.3f} m, driven {got['driven']:.3f} m, straight line {got['straight']:.3f} m")


if __name__ == "__main__":
    main()

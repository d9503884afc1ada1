"""McGough §17.2 and §17.3 problem 3: the brushfire labels of a map with several obstacles
and its equidistance pixels (the generalised Voronoi diagram).

The map is 15 m × 10 m with two disks of radius 2 m at (4, 5) and (11, 5) and a 3 m bar at
the top, gridded at 0.25 m. Brushfire labels obstacle cells 1, their neighbours 2, theirs 3,
... (8 neighbours): the label of a free cell is 1 + its Chebyshev distance, in cells, to the
nearest obstacle cell. Equidistance pixels are free cells that two obstacles' fires reach
at the same label (or one apart). Between the two disks that is the line x = 7.5 m.

    python examples/book/ch17_brushfire.py
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _book  # noqa: E402

import arena  # noqa: E402
from arena.controllers._grid import brushfire_regions, gvd_cells, label_obstacles  # noqa: E402

RESOLUTION = 0.25
OBSTACLES = [{"type": "circle", "center": [4, 5], "radius": 2}, {"type": "circle", "center": [11, 5], "radius": 2},
             {"type": "rect", "center": [7.5, 9.25], "size": [3, 0.5]}]


def solve() -> dict[str, np.ndarray]:
    """The occupancy grid, brushfire labels, owners (obstacle ids) and equidistance cells."""
    text = _book.scenario({"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.1},
                          pose=(7.5, 1.0, 0.0), size=(15, 10), max_time=0.01)
    import yaml
    doc = yaml.safe_load(text)
    doc["world"]["obstacles"] = OBSTACLES
    grid = arena.load_text(yaml.safe_dump(doc)).world.occupancy(RESOLUTION)
    ids = label_obstacles(grid.cells)
    label, owner = brushfire_regions(grid.cells, ids=ids)
    return {"cells": grid.cells, "ids": ids, "label": label, "owner": owner, "gvd": gvd_cells(grid.cells, ids=ids),
            "origin": np.array(grid.origin), "resolution": np.array(grid.resolution)}


def chebyshev_to(cells: np.ndarray) -> np.ndarray:
    """Chebyshev distance [cells] from every cell to the nearest of ``cells`` (by brute force)."""
    iy, ix = np.nonzero(cells)
    gy, gx = np.indices(cells.shape)
    d = np.maximum(np.abs(gy[..., None] - iy), np.abs(gx[..., None] - ix))
    return d.min(axis=-1)


def main() -> None:
    got = solve()
    n = int(got["ids"].max())
    per = [chebyshev_to(got["ids"] == k) for k in range(1, n + 1)]
    nearest = np.min(per, axis=0)
    free = ~got["cells"]
    print(f"Brushfire (§17.2) on a {got['cells'].shape[1]} x {got['cells'].shape[0]} grid, {n} obstacles")
    wrong = int(np.count_nonzero(got["label"][free] != 1 + nearest[free]))
    print(f"  free cells whose label is not 1 + the Chebyshev distance to the nearest obstacle: {wrong}")
    two = np.sort(per, axis=0)[:2]
    gap = (two[1] - two[0])[got["gvd"]]
    print(f"  equidistance cells: {int(got['gvd'].sum())}; the two nearest obstacles differ there by at most "
          f"{int(gap.max())} cells")
    ys, xs = np.nonzero(got["gvd"])
    x = got["origin"][0] + (xs + 0.5) * RESOLUTION
    y = got["origin"][1] + (ys + 0.5) * RESOLUTION
    between = (y > 4) & (y < 6)
    print(f"  between the disks (4 < y < 6) they lie at x = {x[between].min():.3f} .. {x[between].max():.3f} m "
          f"(book: the bisector x = 7.5 m)")


if __name__ == "__main__":
    main()

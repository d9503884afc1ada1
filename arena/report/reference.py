"""A reference curve (the book's closed-form path, a planner's output) and how far a run
stayed from it.

A reference file is CSV with two columns ``x, y`` (a path: the deviation of each recorded
pose is its distance to the polyline) or three ``t, x, y`` (a trajectory in time: the
deviation at each recorded time is the distance to the reference interpolated at that time,
over the times both cover). A header line of names is optional; ``#`` starts a comment.

>>> import numpy as np
>>> ref = Reference(np.array([[0.0, 0.0], [10.0, 0.0]]))
>>> track = np.array([[0.0, 0.0, 0.1, 0.0], [1.0, 5.0, -0.3, 0.0]])   # t, x, y, theta
>>> d = ref.deviation(track)
>>> round(d.max, 6), round(d.mean, 6), d.mode
(0.3, 0.2, 'path')
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import shapely

from ..errors import ConfigError

__all__ = ["Reference", "Deviation", "load_reference"]


@dataclass(frozen=True)
class Deviation:
    """How far a trajectory stayed from a reference [m]: the largest and mean distance over
    ``n`` recorded poses; ``mode`` is ``"path"`` (to the polyline) or ``"time"`` (to the
    reference at the same time)."""

    max: float
    mean: float
    n: int
    mode: str

    def to_dict(self) -> dict[str, float | int | str]:
        return {"max_deviation": self.max, "mean_deviation": self.mean, "n": self.n, "mode": self.mode}


@dataclass(frozen=True)
class Reference:
    """A reference curve: ``points`` ``(N, 2)`` [m], and their times ``t`` [s] (or None)."""

    points: np.ndarray
    t: np.ndarray | None = None
    name: str = "reference"

    def deviation(self, trajectory: np.ndarray) -> Deviation:
        """The deviation of a recorded trajectory (columns t, x, y, ...) from this curve."""
        traj = np.asarray(trajectory, dtype=float)
        if traj.ndim != 2 or traj.shape[1] < 3 or not len(traj):
            raise ValueError("expected a trajectory with columns t, x, y and at least one row")
        if self.t is not None:
            inside = (traj[:, 0] >= self.t[0] - 1e-9) & (traj[:, 0] <= self.t[-1] + 1e-9)
            if not inside.any():
                raise ConfigError(f"the reference covers t = {self.t[0]:g} ... {self.t[-1]:g} s, the run "
                                  f"t = {traj[0, 0]:g} ... {traj[-1, 0]:g} s: no time in common", file=self.name)
            tt = traj[inside, 0]
            rx = np.interp(tt, self.t, self.points[:, 0])
            ry = np.interp(tt, self.t, self.points[:, 1])
            dist = np.hypot(traj[inside, 1] - rx, traj[inside, 2] - ry)
            mode = "time"
        else:
            geometry = (shapely.LineString(self.points) if len(self.points) >= 2
                        else shapely.Point(self.points[0]))
            dist = shapely.distance(shapely.points(traj[:, 1:3]), geometry)
            mode = "path"
        return Deviation(float(np.max(dist)), float(np.mean(dist)), int(len(dist)), mode)


def load_reference(path: str | Path) -> Reference:
    """Read a reference CSV (``x, y`` or ``t, x, y``; see the module docstring).

    Raises:
        ConfigError: a missing file, a row that is not 2 or 3 numbers, fewer than 1 point,
            or times that do not increase.
    """
    path = Path(path)
    if not path.is_file():
        raise ConfigError("no such reference file (expected a CSV of x, y or t, x, y)", file=str(path),
                          key="--reference")
    rows: list[list[float]] = []
    width = None
    with open(path, newline="", encoding="utf-8") as fh:
        for lineno, raw in enumerate(csv.reader(fh), start=1):
            cells = [c.strip() for c in raw if c.strip()]
            if not cells or cells[0].startswith("#"):
                continue
            try:
                values = [float(c) for c in cells]
            except ValueError:
                if not rows and width is None:   # a header of names
                    width = len(cells)
                    continue
                raise ConfigError("expected numbers", file=str(path), line=lineno, found=repr(",".join(cells))) from None
            if len(values) not in (2, 3) or (width is not None and len(values) != width) or \
                    (rows and len(values) != len(rows[0])):
                raise ConfigError(f"expected {width or (len(rows[0]) if rows else '2 or 3')} columns (x, y or t, x, y)",
                                  file=str(path), line=lineno, found=str(len(values)))
            if not all(math.isfinite(v) for v in values):
                raise ConfigError("expected finite numbers", file=str(path), line=lineno, found=repr(",".join(cells)))
            rows.append(values)
    if not rows:
        raise ConfigError("expected at least one row of x, y or t, x, y", file=str(path))
    data = np.asarray(rows, dtype=float)
    if data.shape[1] == 3:
        if np.any(np.diff(data[:, 0]) <= 0):
            raise ConfigError("expected increasing times in the first column (t, x, y)", file=str(path))
        return Reference(data[:, 1:3].copy(), data[:, 0].copy(), name=str(path))
    return Reference(data, None, name=str(path))

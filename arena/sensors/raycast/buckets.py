"""Bucket grids (CSR cell lists of segments and circles) over the static map, built once per
world, and over the moving geometry, built once per step; the numpy backend's stand-in,
per-primitive bounding boxes."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .kernels import HAVE_NUMBA

if HAVE_NUMBA:
    from .kernels import _nb_grid


class _Grid(NamedTuple):
    """CSR bucket grid: cell ``c = iy * nx + ix`` holds the segments
    ``items[start[c]:split[c]]`` and the circles ``items[split[c]:start[c + 1]]``."""

    start: np.ndarray
    split: np.ndarray
    items: np.ndarray
    gx0: float
    gy0: float
    h: float
    nx: int
    ny: int


_NO_GRID = _Grid(np.zeros(2, dtype=np.int64), np.zeros(1, dtype=np.int64), np.zeros(0, dtype=np.int32),
                 0.0, 0.0, 1.0, 0, 0)


def _prim_bounds(seg: np.ndarray, circ: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-primitive bounding boxes ``(lo, hi)``, segments then circles, ``(n, 2)`` each."""
    lo = np.vstack([np.minimum(seg[:, :2], seg[:, 2:]), circ[:, :2] - circ[:, 2:3]])
    hi = np.vstack([np.maximum(seg[:, :2], seg[:, 2:]), circ[:, :2] + circ[:, 2:3]])
    return lo, hi


def _build_grid(seg: np.ndarray, circ: np.ndarray, count: int, cell: float | None = None) -> _Grid:
    """A bucket grid over ``seg`` and ``circ`` with about one of ``count`` things (primitives,
    or bodies) per cell, at most ~1M cells (``cell``: the cell size instead)."""
    if len(seg) + len(circ) == 0:
        return _NO_GRID
    return _Grid(*_nb_grid(seg, circ, count, 0.0 if cell is None else float(cell)))

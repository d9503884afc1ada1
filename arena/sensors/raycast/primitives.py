"""Ray-primitive tests in numpy (rays as columns, primitives as rows): the arithmetic of the
numpy backend, and formula for formula that of the compiled kernels in :mod:`.kernels`
(same operations in the same order, so both give the same bits)."""

from __future__ import annotations

import numpy as np


def _seg_t(ox, oy, dx, dy, seg):
    """``t`` of rays (columns) against segments (rows of ``seg``); inf where missed.

    Division-free acceptance (``0 <= u <= 1`` as ``0 <= un <= |denom|``), as the kernel."""
    x0, y0 = seg[:, 0:1], seg[:, 1:2]
    ex, ey = seg[:, 2:3] - x0, seg[:, 3:4] - y0
    denom = dx * ey - dy * ex
    wx, wy = x0 - ox, y0 - oy
    sign = np.where(denom < 0.0, -1.0, 1.0)
    tn = (wx * ey - wy * ex) * sign
    un = (wx * dy - wy * dx) * sign
    ad = denom * sign
    ok = (denom != 0.0) & (tn >= 0.0) & (un >= 0.0) & (un <= ad)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(ok, tn / ad, np.inf)


def _circ_t(ox, oy, dx, dy, circ):
    """``t`` of rays (columns) against circles (rows); inf where missed or starting inside."""
    fx, fy = ox - circ[:, 0:1], oy - circ[:, 1:2]
    b = fx * dx + fy * dy
    c = fx * fx + fy * fy - circ[:, 2:3] * circ[:, 2:3]
    disc = b * b - c
    with np.errstate(invalid="ignore"):
        t = -b - np.sqrt(disc)
    ok = (disc >= 0.0) & (c >= 0.0) & (t >= 0.0)
    return np.where(ok, t, np.inf)


def _nearest(t: np.ndarray, skip: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(best t, index) per column; ties go to the lowest index (argmin's first)."""
    if t.shape[0] == 0:
        n = t.shape[1]
        return np.full(n, np.inf), np.full(n, -1, dtype=np.int64)
    if skip is not None:
        t = np.where(skip, np.inf, t)
    idx = np.argmin(t, axis=0)
    best = t[idx, np.arange(t.shape[1])]
    return best, np.where(np.isfinite(best), idx, -1)

"""The range map a lidar gives, read as tangent bug reads it (McGough §4.3.4): the beams at
the ends of its jumps (:func:`discontinuities`, the endpoints O_i of the continuous
stretches of boundary in view) and single or double dropouts filled, so that a missing
beam on a wall does not pass for a gap.

>>> discontinuities(np.array([2.0, 2.0, np.inf, np.inf, 1.0, 1.05]), delta=0.4, wrap=False)
[(1, 1), (4, -1)]
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["discontinuities", "fill_dropouts", "followed_run"]


def fill_dropouts(ranges: np.ndarray, delta: float, wrap: bool) -> np.ndarray:
    """Ranges with single and double missing beams (inf between two finite neighbours that
    agree within ``delta``: a dropout, not a gap) filled by the mean of the neighbours.

    >>> fill_dropouts(np.array([2.0, np.inf, 2.1, np.inf, np.inf, 5.0]), 0.4, False).tolist()
    [2.0, 2.05, 2.1, inf, inf, 5.0]
    """
    r = ranges.copy()
    n = len(r)
    if n < 4:
        return r
    bad = ~np.isfinite(r)
    if not bad.any() or bad.all():
        return r
    fin = np.where(bad, np.nan, r)
    for gap in (1, 2):
        before, after = np.roll(fin, 1), np.roll(fin, -gap)   # r[k - 1], r[k + gap]
        run = bad.copy()
        for j in range(1, gap):
            run &= np.roll(bad, -j)
        with np.errstate(invalid="ignore"):
            ok = run & (np.abs(before - after) < delta)
        if not wrap:
            ok[:1] = False
            ok[n - gap:] = False
        for k in np.nonzero(ok)[0].tolist():
            for j in range(gap):
                r[(k + j) % n] = 0.5 * (before[k] + after[k])
    return r


def discontinuities(ranges: np.ndarray, delta: float, wrap: bool = True) -> list[tuple[int, int]]:
    """Beams at the near end of each jump of the range map: (index, direction) where
    direction +1 means the jump (the free side) is at index + 1, −1 at index − 1."""
    r = np.asarray(ranges, dtype=float)
    n = len(r)
    a = r if wrap else r[:-1]
    b = np.roll(r, -1) if wrap else r[1:]
    fa, fb = np.isfinite(a), np.isfinite(b)
    with np.errstate(invalid="ignore"):
        up = fa & (~fb | (b - a > delta))        # the far side is at k + 1
        down = fb & (~fa | (a - b > delta))      # the far side is at k
    ks = np.nonzero(up | down)[0]
    out = []
    for k in ks.tolist():
        if up[k]:
            out.append((k, 1))
        elif down[k]:
            out.append(((k + 1) % n, -1))
    return out


def followed_run(ranges: np.ndarray, delta: float, wrap: bool = True) -> np.ndarray:
    """Beam indices of the obstacle nearest the robot: the nearest beam and its neighbours
    out to the first discontinuity (a jump over ``delta`` or an infinite range) on each side.

    >>> followed_run(np.array([3.0, 1.2, 1.0, 1.1, np.inf, 2.0]), 0.4, wrap=False).tolist()
    [2, 3, 1]
    """
    n = len(ranges)
    k0 = int(np.argmin(ranges))
    run = [k0]
    for step in (1, -1):
        k = k0
        for _ in range(n - 1):
            j = (k + step) % n if wrap else k + step
            if not (0 <= j < n) or j == k0 or not math.isfinite(ranges[j]) or abs(ranges[j] - ranges[k]) > delta:
                break
            run.append(j)
            k = j
    return np.array(run)

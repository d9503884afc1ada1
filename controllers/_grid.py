"""Grid waves for the planners (McGough §4.6 wave-front, §17.2 brushfire and its GVD).

:func:`wave_fill` labels free cells with their travel distance to the goal (8 neighbours, a
diagonal step costing √2, no corner cutting between two occupied cells) in the order of
that distance: a Dijkstra wave, compiled with numba when it is installed, else a numpy
wave that settles every cell of the front within one step of the nearest at once (no
unsettled cell can still lower a label by less than the cheapest step, 1). With ``stop``
it ends as soon as that cell is labelled: every cell nearer the goal is then final, which
is all the descent needs. :func:`descend` is the §4.6 descent.

:func:`brushfire` is the §17.2 brushfire (grid distance to the nearest obstacle);
:func:`brushfire_regions` also says *which* obstacle is nearest (each connected group of
occupied cells is one obstacle, :func:`label_obstacles`), and :func:`gvd_cells` returns the
cells where two obstacles' fires meet: the equidistance ridge of §17.2.4, the grid's
generalised Voronoi diagram.

:func:`inflate` grows obstacles by a disk (§4.4.4), the same cells as
:meth:`arena.maps.OccupancyGrid.inflated`, one row offset at a time.

>>> free = np.zeros((3, 4), dtype=bool)
>>> dist = wave_fill(free, (0, 3))
>>> round(float(dist[2, 0]), 3)          # 3 steps: two diagonal, one straight
3.828
>>> descend(dist, (2, 0))
[(2, 0), (1, 1), (0, 2), (0, 3)]
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

try:  # numba is optional (the `fast` extra)
    import numba as _nb
    HAVE_NUMBA = True
except ImportError:  # pragma: no cover - exercised only without numba
    _nb = None
    HAVE_NUMBA = False

__all__ = ["wave_fill", "descend", "brushfire", "brushfire_regions", "gvd_cells", "label_obstacles",
           "inflate", "HAVE_NUMBA"]

_SQRT2 = math.sqrt(2.0)
# (dy, dx, cost) in the order the descent tries them
_STEPS = [(-1, 0, 1.0), (1, 0, 1.0), (0, -1, 1.0), (0, 1, 1.0),
          (-1, -1, _SQRT2), (-1, 1, _SQRT2), (1, -1, _SQRT2), (1, 1, _SQRT2)]


def _shift(a: np.ndarray, dy: int, dx: int, fill: Any) -> np.ndarray:
    """``out[iy, ix] = a[iy + dy, ix + dx]`` (``fill`` outside)."""
    out = np.full_like(a, fill)
    h, w = a.shape
    ys, yd = (slice(dy, h), slice(0, h - dy)) if dy >= 0 else (slice(0, h + dy), slice(-dy, h))
    xs, xd = (slice(dx, w), slice(0, w - dx)) if dx >= 0 else (slice(0, w + dx), slice(-dx, w))
    out[yd, xd] = a[ys, xs]
    return out


def _moves(occupied: np.ndarray) -> np.ndarray:
    """(8, h, w) bool: may the wave step from a cell to its neighbour (dy, dx) of _STEPS?
    Both cells free, and for a diagonal both cells beside it free (no corner cutting)."""
    free = ~occupied
    out = np.empty((8,) + occupied.shape, dtype=bool)
    for k, (dy, dx, _) in enumerate(_STEPS):
        ok = free & _shift(free, dy, dx, False)
        if dy and dx:
            ok &= _shift(free, dy, 0, False) & _shift(free, 0, dx, False)
        out[k] = ok
    return out


def _wave_numpy(occupied: np.ndarray, goal: tuple[int, int], stop: tuple[int, int] | None) -> np.ndarray:
    h, w = occupied.shape
    n = h * w
    dist = np.full(n, np.inf)
    done = np.zeros(n, dtype=bool)
    moves = _moves(occupied).reshape(8, n)
    offsets = [dy * w + dx for dy, dx, _ in _STEPS]
    costs = [c for _, _, c in _STEPS]
    g = goal[0] * w + goal[1]
    s = None if stop is None else stop[0] * w + stop[1]
    dist[g] = 0.0
    open_idx = np.array([g], dtype=np.int64)
    while open_idx.size:
        d_open = dist[open_idx]
        dmin = d_open.min()
        now = d_open < dmin + 1.0            # final: nothing can lower them by less than 1
        batch = open_idx[now]
        done[batch] = True
        if s is not None and done[s]:
            break
        grown = [open_idx[~now]]
        db = dist[batch]
        for k in range(8):
            ok = moves[k, batch]
            if not ok.any():
                continue
            src = batch[ok]
            nbr = src + offsets[k]
            cand = db[ok] + costs[k]
            fresh = ~done[nbr]
            nbr, cand = nbr[fresh], cand[fresh]
            better = cand < dist[nbr]
            if better.any():
                nbr, cand = nbr[better], cand[better]
                np.minimum.at(dist, nbr, cand)
                grown.append(nbr)
        open_idx = np.unique(np.concatenate(grown))
    dist[~done] = np.inf
    return dist.reshape(h, w)


if HAVE_NUMBA:
    @_nb.njit(cache=True, nogil=True)
    def _wave_numba(blocked, w, g, s):   # pragma: no cover - compiled
        """The same wave over buckets of unit width (Dial's algorithm): labels in [i, i + 1)
        are final once bucket i is reached, as every step costs at least 1; a step costs at
        most √2 < 2, so three buckets in a ring suffice. ``blocked``: the grid, flattened,
        with a border of blocked cells (so no bounds checks)."""
        n = blocked.size
        dist = np.full(n, np.inf)
        done = np.zeros(n, dtype=np.bool_)
        r2 = math.sqrt(2.0)
        offs = (-w, w, -1, 1, -w - 1, -w + 1, w - 1, w + 1)
        side1 = (0, 0, 0, 0, -w, -w, w, w)          # the two cells beside a diagonal step
        side2 = (0, 0, 0, 0, -1, 1, -1, 1)
        cap = 4096
        buckets = np.empty((3, cap), dtype=np.int64)
        counts = np.zeros(3, dtype=np.int64)
        dist[g] = 0.0
        buckets[0, 0] = g
        counts[0] = 1
        cur = 0
        found = False
        while counts[0] + counts[1] + counts[2] > 0:
            k = cur % 3
            i = 0
            while i < counts[k]:
                c = buckets[k, i]
                i += 1
                if done[c] or int(dist[c]) != cur:
                    continue
                done[c] = True
                if c == s:
                    found = True
                d = dist[c]
                for m in range(8):
                    nb = c + offs[m]
                    if blocked[nb] or done[nb]:
                        continue
                    cost = 1.0
                    if m >= 4:
                        if blocked[c + side1[m]] or blocked[c + side2[m]]:
                            continue
                        cost = r2
                    nd = d + cost
                    if nd < dist[nb]:
                        dist[nb] = nd
                        b = int(nd) % 3
                        if counts[b] == cap:
                            grown = np.empty((3, 2 * cap), dtype=np.int64)
                            grown[:, :cap] = buckets
                            buckets = grown
                            cap *= 2
                        buckets[b, counts[b]] = nb
                        counts[b] += 1
            counts[k] = 0
            if found:
                break
            cur += 1
        for j in range(n):
            if not done[j]:
                dist[j] = np.inf
        return dist


def wave_fill(occupied: np.ndarray, goal: tuple[int, int], stop: tuple[int, int] | None = None,
              backend: str = "auto") -> np.ndarray:
    """Travel distance (in cells) from every free cell to ``goal`` (iy, ix); inf if cut off.

    The §4.6 fill with Euclidean step costs, as a wave in order of distance. ``stop``: a
    cell (the start) at which the wave may end; cells it has not reached stay inf (every
    cell nearer the goal than ``stop`` is labelled). ``backend``: ``"auto"`` (numba when
    installed), ``"numba"`` or ``"numpy"``: the same labels.
    """
    occupied = np.asarray(occupied, dtype=bool)
    h, w = occupied.shape
    if not (0 <= goal[0] < h and 0 <= goal[1] < w) or occupied[goal]:
        return np.full((h, w), np.inf)
    if backend == "auto":
        backend = "numba" if HAVE_NUMBA else "numpy"
    if backend == "numba":
        if not HAVE_NUMBA:
            raise ValueError("the numba backend needs numba (pip install 'arena[fast]')")
        blocked = np.pad(occupied, 1, constant_values=True).ravel()
        w2 = w + 2
        s = -1 if stop is None else (stop[0] + 1) * w2 + stop[1] + 1
        dist = _wave_numba(blocked, w2, (goal[0] + 1) * w2 + goal[1] + 1, s)
        return dist.reshape(h + 2, w2)[1:-1, 1:-1].copy()
    if backend != "numpy":
        raise ValueError(f"backend must be 'auto', 'numba' or 'numpy', got {backend!r}")
    return _wave_numpy(occupied, goal, stop)


def descend(dist: np.ndarray, start: tuple[int, int]) -> list[tuple[int, int]]:
    """The §4.6 descent: from ``start`` step to the neighbour with the smallest label."""
    if not np.isfinite(dist[start]):
        return []
    h, w = dist.shape
    path = [start]
    cur = start
    while dist[cur] > 0.0:
        best, best_val = None, dist[cur] - 1e-9
        for dy, dx, cost in _STEPS:
            ny, nx = cur[0] + dy, cur[1] + dx
            if 0 <= ny < h and 0 <= nx < w:
                val = dist[ny, nx] + cost
                # the neighbour on a shortest path satisfies dist[cur] = dist[n] + cost
                if abs(val - dist[cur]) < 1e-6 and dist[ny, nx] < best_val:
                    best, best_val = (ny, nx), dist[ny, nx]
        if best is None:
            break
        cur = best
        path.append(cur)
    return path


def inflate(occupied: np.ndarray, radius_cells: float) -> np.ndarray:
    """Occupied cells grown by a disk: a cell is occupied when an occupied cell's centre is
    within ``radius_cells`` (in cells) of its own (as ``OccupancyGrid.inflated``).

    Row offset by row offset: for vertical offset dy the disk spans |dx| ≤ w(dy), a
    horizontal run whose dilation is a window sum over a cumulative sum.
    """
    occ = np.asarray(occupied, dtype=bool)
    k = int(math.ceil(radius_cells))
    if k <= 0:
        return occ.copy()
    h, w = occ.shape
    r2 = radius_cells * radius_cells + 1e-12
    csum = np.zeros((h, w + 1), dtype=np.int32)
    np.cumsum(occ, axis=1, out=csum[:, 1:])
    runs: dict[int, np.ndarray] = {}
    out = occ.copy()
    for dy in range(-k, k + 1):
        if dy * dy > r2:
            continue
        half = int(math.floor(math.sqrt(r2 - dy * dy)))
        if half not in runs:
            c = np.pad(csum, ((0, 0), (half, half)), mode="edge")
            runs[half] = (c[:, 2 * half + 1:2 * half + 1 + w] - c[:, :w]) > 0
        grown = runs[half]
        if dy == 0:
            out |= grown
        elif dy > 0:
            out[dy:] |= grown[:h - dy]
        else:
            out[:h + dy] |= grown[-dy:]
    return out


def brushfire(occupied: np.ndarray, connectivity: int = 8) -> np.ndarray:
    """The §17.2 brushfire labels: occupied cells 1, their free neighbours 2, theirs 3, ...

    The same wave as the fill, started from every obstacle cell at once ("it is not a
    planner": it gives the distance to the nearest obstacle, for repulsive potentials).
    Free cells no wave reaches (no obstacle at all) stay 0.

    >>> occ = np.zeros((3, 5), dtype=bool); occ[1, 0] = True
    >>> brushfire(occ, connectivity=4).tolist()
    [[2, 3, 4, 5, 6], [1, 2, 3, 4, 5], [2, 3, 4, 5, 6]]
    >>> brushfire(occ, connectivity=8)[0].tolist()
    [2, 2, 3, 4, 5]
    """
    return brushfire_regions(occupied, connectivity, ids=np.asarray(occupied, dtype=np.int64))[0]


def label_obstacles(occupied: np.ndarray, connectivity: int = 8) -> np.ndarray:
    """Obstacle ids: each connected group of occupied cells gets 1, 2, ... (in raster order
    of its first cell); free cells 0.

    >>> label_obstacles(np.array([[1, 0, 1], [1, 0, 0], [0, 0, 1]], dtype=bool)).tolist()
    [[1, 0, 2], [1, 0, 0], [0, 0, 3]]
    """
    if connectivity not in (4, 8):
        raise ValueError("connectivity must be 4 or 8")
    occ = np.asarray(occupied, dtype=bool)
    h, w = occ.shape
    parent: list[int] = []

    def find(a: int) -> int:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    runs_prev: list[tuple[int, int, int]] = []       # (x0, x1, run id) of the row above
    run_rows: list[list[tuple[int, int, int]]] = []
    reach = 1 if connectivity == 8 else 0
    for y in range(h):
        row = occ[y]
        edges = np.flatnonzero(np.diff(np.concatenate(([0], row.view(np.int8), [0]))))
        runs = []
        for x0, x1 in zip(edges[::2].tolist(), edges[1::2].tolist()):
            rid = len(parent)
            parent.append(rid)
            for px0, px1, pid in runs_prev:          # overlap with the row above (8: corners)
                if px0 < x1 + reach and x0 < px1 + reach:
                    ra, rb = find(rid), find(pid)
                    if ra != rb:
                        parent[max(ra, rb)] = min(ra, rb)
            runs.append((x0, x1, rid))
        run_rows.append(runs)
        runs_prev = runs
    out = np.zeros((h, w), dtype=np.int64)
    names: dict[int, int] = {}
    for y, runs in enumerate(run_rows):
        for x0, x1, rid in runs:
            root = find(rid)
            if root not in names:
                names[root] = len(names) + 1
            out[y, x0:x1] = names[root]
    return out


def brushfire_regions(occupied: np.ndarray, connectivity: int = 8,
                      ids: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The brushfire labels and, for every cell, the id of the obstacle whose fire reached it
    first (§17.2: "Neighbor pixels (containing 0) to object pixels are set to 2 ...").

    ``ids``: obstacle ids of the occupied cells (> 0; default :func:`label_obstacles`).
    Where fires of two obstacles reach a cell in the same step the smaller id wins. Free
    cells no fire reaches keep label and id 0.
    """
    if connectivity not in (4, 8):
        raise ValueError("connectivity must be 4 or 8")
    occ = np.asarray(occupied, dtype=bool)
    ids = label_obstacles(occ, connectivity) if ids is None else np.where(occ, np.asarray(ids, dtype=np.int64), 0)
    steps = _STEPS[:4] if connectivity == 4 else _STEPS
    label = np.where(occ, 1, 0).astype(np.int64)
    owner = ids.copy()
    front = occ.copy()
    big = np.iinfo(np.int64).max
    k = 1
    while front.any():
        best = np.full(occ.shape, big, dtype=np.int64)
        front_ids = np.where(front, owner, big)
        for dy, dx, _ in steps:
            best = np.minimum(best, _shift(front_ids, dy, dx, big))
        new = (label == 0) & (best < big)
        k += 1
        label[new] = k
        owner[new] = best[new]
        front = new
    return label, owner


def gvd_cells(occupied: np.ndarray, connectivity: int = 8, ids: np.ndarray | None = None) -> np.ndarray:
    """Free cells on the equidistance ridge between obstacles (§17.2.4, book exercise 17.3 #3):
    a free cell whose 4-neighbour is free and owned by another obstacle's fire, of equal or
    one higher label (so each ridge is one or two cells wide). Boolean array."""
    label, owner = brushfire_regions(occupied, connectivity, ids)
    free = (label > 1)
    out = np.zeros(label.shape, dtype=bool)
    for dy, dx, _ in _STEPS[:4]:
        nb_owner = _shift(owner, dy, dx, 0)
        nb_label = _shift(label, dy, dx, 0)
        nb_free = _shift(free, dy, dx, False)
        out |= free & nb_free & (nb_owner != owner) & (nb_owner > 0) & (nb_label >= label) & (nb_label <= label + 1)
    return out

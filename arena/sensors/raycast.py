"""One batched ray caster for every range sensor (lidar, sonar, IR).

A batch of rays (origins, unit directions, max ranges) is cast against everything solid:
the world's static segments and circles (preprocessed once per world into a uniform
bucket grid), the movable objects and the other robots (their *dynamic geometry*, built
at most once per step, see :class:`Bodies`). Ranges are exact for polygon maps, and for
bitmap maps exact against the image's pixel edges (``World.static_segments`` holds the
boundary of the occupied cells).

The dynamic geometry can be *indexed* (:meth:`RayCaster.index`): a second bucket grid,
rebuilt each step, so a ray only tests the robots and objects in the cells it crosses and
its cost does not grow with the number of robots. Indexing only skips primitives a ray
cannot reach: the hits are bit for bit those of testing every primitive. So do the two
ways of finding a ray's candidates in the compiled backend: *marching* each ray through
the grids (Amanatides & Woo), or, for a scan (many rays from one origin) with few
primitives in reach, *sweeping* them: each primitive is tested only against the rays in
the (padded) arc of directions that can meet it, nearest primitives first.
:meth:`RayCaster.cast_many` casts many scans in a few kernel calls.

Two backends give the same answers (same formulas, same tie-breaking: the lowest
primitive family, then the lowest index, wins a tie): a compiled grid march (numba, the
``fast`` extra, used when installed) and a pure-numpy fallback (rays × primitives, culled
to the scan's bounding box). ``ARENA_RAYCAST=numpy`` forces the fallback. One module on
purpose, though long: a cohesive kernel whose two backends must stay formula for formula
the same.

>>> from arena.world import World
>>> w = World((4.0, 3.0))
>>> hits = raycaster(w).cast([[1.0, 1.0]], [[1.0, 0.0]], 10.0)
>>> float(hits.ranges[0]), hits.normals[0].tolist(), int(hits.kinds[0]) == STATIC
(3.0, [-1.0, 0.0], True)
"""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING, Any, NamedTuple, Sequence

import numpy as np
import pymunk

from ..config.resources import install_command

if TYPE_CHECKING:  # pragma: no cover
    from ..world import World

__all__ = ["RayCaster", "RayHits", "Dynamic", "Bodies", "raycaster", "NONE", "STATIC", "MOVABLE", "ROBOT",
           "HAVE_NUMBA"]

NONE, STATIC, MOVABLE, ROBOT = 0, 1, 2, 3
#: moving geometry of at most this many primitives is tested in full rather than indexed
INDEX_MIN = 24
#: casts of at least this many rays from one origin sweep primitives instead of marching rays,
#: unless more than FAN_REACH primitives per ray are within reach
FAN_MIN = 32
FAN_REACH = 0.5
#: rays per kernel call of RayCaster.cast_many
BATCH_RAYS = 8192
KIND_NAMES = ("none", "static", "movable", "robot")

# primitive families, in tie-breaking order
_P_SSEG, _P_SCIRC, _P_DSEG, _P_DCIRC = 0, 1, 2, 3

try:  # numba is optional (the `fast` extra)
    import numba as _nb
    HAVE_NUMBA = True
except ImportError:  # pragma: no cover - exercised only without numba
    _nb = None
    HAVE_NUMBA = False

try:  # pymunk's cffi body getters: the same values as Body.position/.angle, without a Vec2d
    from pymunk._chipmunk_cffi import lib as _cp
    _get_pos, _get_angle = _cp.cpBodyGetPosition, _cp.cpBodyGetAngle
except (ImportError, AttributeError):  # pragma: no cover - another pymunk layout
    _cp = None


class RayHits(NamedTuple):
    """Results of :meth:`RayCaster.cast`, one row per ray.

    ``ranges`` is ``inf`` where nothing is hit within the ray's max range; ``points`` and
    ``normals`` are NaN there. Normals are unit vectors facing the ray's origin. ``kinds``
    holds NONE/STATIC/MOVABLE/ROBOT; ``ids`` the static segment or circle index, the
    index in ``world.movables`` or the robot's index (-1 for no hit).
    """

    ranges: np.ndarray
    points: np.ndarray
    normals: np.ndarray
    kinds: np.ndarray
    ids: np.ndarray
    prims: np.ndarray      # primitive family (-1 none): 0 static seg, 1 static circle, 2/3 dynamic
    prim_ids: np.ndarray   # index within that family
# --------------------------------------------------------------------------------------------
# shared primitive tests (numpy): the compiled kernel uses exactly the same arithmetic
# --------------------------------------------------------------------------------------------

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




# --------------------------------------------------------------------------------------------
# compiled backend
# --------------------------------------------------------------------------------------------

if HAVE_NUMBA:
    _jit = _nb.njit(cache=True, nogil=True)

    @_jit
    def _nb_seg_t(ox, oy, dx, dy, x0, y0, x1, y1):
        ex = x1 - x0
        ey = y1 - y0
        denom = dx * ey - dy * ex
        if denom == 0.0:
            return np.inf
        wx = x0 - ox
        wy = y0 - oy
        tn = wx * ey - wy * ex
        un = wx * dy - wy * dx
        if denom < 0.0:
            tn = -tn
            un = -un
            denom = -denom
        if tn < 0.0 or un < 0.0 or un > denom:
            return np.inf
        return tn / denom

    @_jit
    def _nb_circ_t(ox, oy, dx, dy, cx, cy, r):
        fx = ox - cx
        fy = oy - cy
        b = fx * dx + fy * dy
        c = fx * fx + fy * fy - r * r
        disc = b * b - c
        if disc < 0.0 or c < 0.0:
            return np.inf
        t = -b - np.sqrt(disc)
        if t >= 0.0:
            return t
        return np.inf

    @_jit
    def _nb_bin(seg, circ, gx0, gy0, h, nx, ny, pad):
        """CSR lists of the primitives touching each (padded) grid cell: cell ``c`` holds
        segments ``items[start[c]:split[c]]`` and circles ``items[split[c]:start[c + 1]]``.
        A segment is in the cells its line crosses (SAT on its normal), a circle in the
        cells its rim crosses (a ray from outside meets a circle on its rim; one from
        inside sees nothing)."""
        n = seg.shape[0]
        m = circ.shape[0]
        nc = nx * ny
        counts = np.zeros(nc + 1, dtype=np.int64)     # segments per cell, then the CSR starts
        ccounts = np.zeros(nc, dtype=np.int64)        # circles per cell
        split = np.zeros(nc, dtype=np.int64)
        items = np.empty(0, dtype=np.int32)
        fill = np.empty(0, dtype=np.int64)
        cfill = np.empty(0, dtype=np.int64)
        for sweep in range(2):
            if sweep == 1:
                segs = counts[1:].copy()
                counts[0] = 0
                for k in range(nc):
                    counts[k + 1] = counts[k] + segs[k] + ccounts[k]
                    split[k] = counts[k] + segs[k]
                items = np.empty(counts[nc], dtype=np.int32)
                fill = counts[:-1].copy()
                cfill = split.copy()
            for j in range(n):
                x0, y0, x1, y1 = seg[j, 0], seg[j, 1], seg[j, 2], seg[j, 3]
                ex, ey = x1 - x0, y1 - y0
                ix0 = max(0, int(math.floor((min(x0, x1) - pad - gx0) / h)))
                ix1 = min(nx - 1, int(math.floor((max(x0, x1) + pad - gx0) / h)))
                iy0 = max(0, int(math.floor((min(y0, y1) - pad - gy0) / h)))
                iy1 = min(ny - 1, int(math.floor((max(y0, y1) + pad - gy0) / h)))
                for iy in range(iy0, iy1 + 1):
                    by0 = gy0 + iy * h - pad
                    by1 = gy0 + (iy + 1) * h + pad
                    for ix in range(ix0, ix1 + 1):
                        bx0 = gx0 + ix * h - pad
                        bx1 = gx0 + (ix + 1) * h + pad
                        # the segment's line must separate no corner pair (SAT on its normal)
                        s1 = ex * (by0 - y0) - ey * (bx0 - x0)
                        s2 = ex * (by0 - y0) - ey * (bx1 - x0)
                        s3 = ex * (by1 - y0) - ey * (bx0 - x0)
                        s4 = ex * (by1 - y0) - ey * (bx1 - x0)
                        lo = min(min(s1, s2), min(s3, s4))
                        hi = max(max(s1, s2), max(s3, s4))
                        if lo > 0.0 or hi < 0.0:
                            continue
                        cell = iy * nx + ix
                        if sweep == 0:
                            counts[cell + 1] += 1
                        else:
                            items[fill[cell]] = j
                            fill[cell] += 1
            for j in range(m):
                cx, cy, r = circ[j, 0], circ[j, 1], circ[j, 2]
                ix0 = max(0, int(math.floor((cx - r - pad - gx0) / h)))
                ix1 = min(nx - 1, int(math.floor((cx + r + pad - gx0) / h)))
                iy0 = max(0, int(math.floor((cy - r - pad - gy0) / h)))
                iy1 = min(ny - 1, int(math.floor((cy + r + pad - gy0) / h)))
                r_out = (r + pad) * (r + pad)
                r_in = (r - pad) * (r - pad) if r > pad else 0.0
                for iy in range(iy0, iy1 + 1):
                    by0 = gy0 + iy * h - pad
                    by1 = gy0 + (iy + 1) * h + pad
                    ny_ = max(max(by0 - cy, 0.0), cy - by1)
                    fy_ = max(cy - by0, by1 - cy)
                    for ix in range(ix0, ix1 + 1):
                        bx0 = gx0 + ix * h - pad
                        bx1 = gx0 + (ix + 1) * h + pad
                        nx_ = max(max(bx0 - cx, 0.0), cx - bx1)
                        fx_ = max(cx - bx0, bx1 - cx)
                        # the rim crosses the cell: its nearest point within r, its farthest beyond
                        if nx_ * nx_ + ny_ * ny_ > r_out or fx_ * fx_ + fy_ * fy_ < r_in:
                            continue
                        cell = iy * nx + ix
                        if sweep == 0:
                            ccounts[cell] += 1
                        else:
                            items[cfill[cell]] = j
                            cfill[cell] += 1
        return counts, split, items

    @_jit
    def _nb_grid(seg, circ, count, cell):
        """:func:`_build_grid`'s grid: bounds, cell size (``cell <= 0``: about one of
        ``count`` things per cell, at most ~1M cells), padding and the binned items."""
        lox = loy = np.inf
        hix = hiy = -np.inf
        for j in range(seg.shape[0]):
            lox = min(lox, min(seg[j, 0], seg[j, 2]))
            loy = min(loy, min(seg[j, 1], seg[j, 3]))
            hix = max(hix, max(seg[j, 0], seg[j, 2]))
            hiy = max(hiy, max(seg[j, 1], seg[j, 3]))
        for j in range(circ.shape[0]):
            lox = min(lox, circ[j, 0] - circ[j, 2])
            loy = min(loy, circ[j, 1] - circ[j, 2])
            hix = max(hix, circ[j, 0] + circ[j, 2])
            hiy = max(hiy, circ[j, 1] + circ[j, 2])
        spanx = max(hix - lox, 1e-6)
        spany = max(hiy - loy, 1e-6)
        if cell <= 0.0:
            cell = max(math.sqrt(spanx * spany / max(count, 1)), max(spanx, spany) / 1024.0)
        scale = max(max(abs(lox), abs(loy)), max(max(abs(hix), abs(hiy)), 1.0))
        pad = 1e-9 * scale
        gx0 = lox - cell * 0.5
        gy0 = loy - cell * 0.5
        nx = int(math.ceil((spanx + cell) / cell)) + 1
        ny = int(math.ceil((spany + cell) / cell)) + 1
        start, split, items = _nb_bin(seg, circ, gx0, gy0, cell, nx, ny, pad)
        return start, split, items, gx0, gy0, cell, nx, ny

    def _make_march(fam0: int, dyn: bool):
        """The grid march for one family pair, specialised at compile time (``fam0`` and
        ``dyn`` are constants of the compiled code: the static march has no exclusion test)."""

        @_jit
        def march(ox, oy, dx, dy, tmax, excl, start, split, items, gx0, gy0, h, nx, ny, seg, circ,
                  seg_kind, seg_id, circ_kind, circ_id, out_t, out_p, out_i):
            """March every ray through a bucket grid (Amanatides & Woo), keeping its nearest hit.

            ``(out_t, out_p, out_i)[r]`` (range, family, index) is ray r's best hit so far; a
            primitive replaces it when lexicographically smaller, so the result does not
            depend on the order in which cells or items are visited. Segments are family
            ``fam0``, circles ``fam0 + 1``; with ``dyn`` the robot ``excl[r]``'s own
            primitives are skipped."""
            gx1 = gx0 + nx * h
            gy1 = gy0 + ny * h
            fam1 = fam0 + 1
            for r in range(ox.shape[0]):
                px, py, vx, vy, tm = ox[r], oy[r], dx[r], dy[r], tmax[r]
                t0 = 0.0
                t1 = tm
                if vx != 0.0:
                    a = (gx0 - px) / vx
                    b = (gx1 - px) / vx
                    t0 = max(t0, min(a, b))
                    t1 = min(t1, max(a, b))
                elif px < gx0 or px > gx1:
                    continue
                if vy != 0.0:
                    a = (gy0 - py) / vy
                    b = (gy1 - py) / vy
                    t0 = max(t0, min(a, b))
                    t1 = min(t1, max(a, b))
                elif py < gy0 or py > gy1:
                    continue
                if t0 > t1:
                    continue
                best = out_t[r]
                bp = out_p[r]
                bi = out_i[r]
                ex = excl[r]
                sx = px + t0 * vx
                sy = py + t0 * vy
                ix = min(nx - 1, max(0, int(math.floor((sx - gx0) / h))))
                iy = min(ny - 1, max(0, int(math.floor((sy - gy0) / h))))
                if vx > 0.0:
                    stx = 1
                    tnx = (gx0 + (ix + 1) * h - px) / vx
                    tdx = h / vx
                elif vx < 0.0:
                    stx = -1
                    tnx = (gx0 + ix * h - px) / vx
                    tdx = -h / vx
                else:
                    stx = 0
                    tnx = np.inf
                    tdx = np.inf
                if vy > 0.0:
                    sty = 1
                    tny = (gy0 + (iy + 1) * h - py) / vy
                    tdy = h / vy
                elif vy < 0.0:
                    sty = -1
                    tny = (gy0 + iy * h - py) / vy
                    tdy = -h / vy
                else:
                    sty = 0
                    tny = np.inf
                    tdy = np.inf
                while True:
                    cell = iy * nx + ix
                    for k in range(start[cell], split[cell]):
                        j = items[k]
                        if dyn and seg_kind[j] == 3 and seg_id[j] == ex:
                            continue
                        t = _nb_seg_t(px, py, vx, vy, seg[j, 0], seg[j, 1], seg[j, 2], seg[j, 3])
                        if t <= tm and (t < best or (t == best and (fam0 < bp or (fam0 == bp and j < bi)))):
                            best = t
                            bp = fam0
                            bi = j
                    for k in range(split[cell], start[cell + 1]):
                        j = items[k]
                        if dyn and circ_kind[j] == 3 and circ_id[j] == ex:
                            continue
                        t = _nb_circ_t(px, py, vx, vy, circ[j, 0], circ[j, 1], circ[j, 2])
                        if t <= tm and (t < best or (t == best and (fam1 < bp or (fam1 == bp and j < bi)))):
                            best = t
                            bp = fam1
                            bi = j
                    texit = min(tnx, tny)
                    if best <= texit or texit > t1:
                        break
                    if tnx < tny:
                        ix += stx
                        tnx += tdx
                        if ix < 0 or ix >= nx:
                            break
                    else:
                        iy += sty
                        tny += tdy
                        if iy < 0 or iy >= ny:
                            break
                out_t[r] = best
                out_p[r] = bp
                out_i[r] = bi

        return march

    _nb_march_static = _make_march(0, False)
    _nb_march_dynamic = _make_march(2, True)

    @_jit
    def _nb_pseudo_angle(x, y):
        """A monotone stand-in for ``atan2(y, x)`` without trigonometry (the "diamond angle"):
        0 at +x, rising counter-clockwise to 4; opposite directions differ by exactly 2;
        its slope is between 1/2 and 1 per radian. NaN for (0, 0)."""
        if y >= 0.0:
            if x >= 0.0:
                return y / (x + y)
            return 1.0 - x / (-x + y)
        if x < 0.0:
            return 2.0 - y / (-x - y)
        return 3.0 + x / (x - y)

    @_jit
    def _nb_bisect(a, x, right):
        """``np.searchsorted(a, x, side="right" if right else "left")`` for a sorted ``a``."""
        lo = 0
        hi = a.shape[0]
        while lo < hi:
            mid = (lo + hi) >> 1
            if a[mid] < x or (right and a[mid] == x):
                lo = mid + 1
            else:
                hi = mid
        return lo

    @_jit
    def _nb_by_value(idx, value):
        """``idx`` ordered by ``value[idx]`` (insertion sort when short: no allocation)."""
        if idx.shape[0] > 48:
            return idx[np.argsort(value[idx])]
        for i in range(1, idx.shape[0]):
            k = idx[i]
            v = value[k]
            j = i - 1
            while j >= 0 and value[idx[j]] > v:
                idx[j + 1] = idx[j]
                j -= 1
            idx[j + 1] = k
        return idx

    @_jit
    def _nb_in_reach(start, px, py, tm, gx0, gy0, h, nx, ny):
        """How many items (with repeats) the grid cells that the box ``(px, py) ± tm`` touches hold."""
        if nx == 0:
            return 0
        xl, xh = max(px - tm, gx0), min(px + tm, gx0 + nx * h)
        yl, yh = max(py - tm, gy0), min(py + tm, gy0 + ny * h)
        if xl > xh or yl > yh:
            return 0
        ix0 = max(0, int(math.floor((xl - gx0) / h)))
        ix1 = min(nx - 1, int(math.floor((xh - gx0) / h)))
        iy0 = max(0, int(math.floor((yl - gy0) / h)))
        iy1 = min(ny - 1, int(math.floor((yh - gy0) / h)))
        count = 0
        for iy in range(iy0, iy1 + 1):
            count += start[iy * nx + ix1 + 1] - start[iy * nx + ix0]
        return count

    @_jit
    def _nb_gather(keys, nk, px, py, tm, start, split, items, gx0, gy0, h, nx, ny, fam0, seen):
        """Append ``index * 4 + family`` of every primitive in the grid cells that the box
        ``(px, py) ± tm`` touches to ``keys[nk:]``, each once (``seen``: a zeroed mark per
        segment, then per circle); returns the new count (``keys`` grows)."""
        if nx == 0:
            return keys, nk
        gx1 = gx0 + nx * h
        gy1 = gy0 + ny * h
        xl, xh = max(px - tm, gx0), min(px + tm, gx1)
        yl, yh = max(py - tm, gy0), min(py + tm, gy1)
        if xl > xh or yl > yh:
            return keys, nk
        ix0 = max(0, int(math.floor((xl - gx0) / h)))
        ix1 = min(nx - 1, int(math.floor((xh - gx0) / h)))
        iy0 = max(0, int(math.floor((yl - gy0) / h)))
        iy1 = min(ny - 1, int(math.floor((yh - gy0) / h)))
        need = nk
        for iy in range(iy0, iy1 + 1):
            need += start[iy * nx + ix1 + 1] - start[iy * nx + ix0]
        if need > keys.shape[0]:
            grown = np.empty(max(need, 2 * keys.shape[0]), dtype=np.int64)
            grown[:nk] = keys[:nk]
            keys = grown
        last = seen.shape[0] - 1      # marks: segment j at j, circle j at last - j
        for iy in range(iy0, iy1 + 1):
            for cell in range(iy * nx + ix0, iy * nx + ix1 + 1):
                for k in range(start[cell], split[cell]):
                    j = items[k]
                    if not seen[j]:
                        seen[j] = True
                        keys[nk] = np.int64(j) * 4 + fam0
                        nk += 1
                for k in range(split[cell], start[cell + 1]):
                    j = items[k]
                    if not seen[last - j]:
                        seen[last - j] = True
                        keys[nk] = np.int64(j) * 4 + fam0 + 1
                        nk += 1
        return keys, nk

    @_jit
    def _nb_fan(px, py, dx, dy, tmax, excl, seg, circ, start, split, items, gx0, gy0, h, nx, ny,
                dseg, dseg_kind, dseg_id, dcirc, dcirc_kind, dcirc_id, indexed, dstart, dsplit, ditems,
                dgx0, dgy0, dh, dnx, dny, reach_max, out_t, out_p, out_i):
        """Nearest hits of rays from one origin (a lidar scan), the same as marching each
        ray but sweeping the primitives instead: every primitive within the longest ray's
        reach is turned into the arc of directions that can meet it (padded, so rounding
        never drops a ray the test would accept) and tested only against the rays in its
        arc, nearest primitives first, skipping rays that already hit something nearer.
        Returns False (and does nothing) when more than ``reach_max`` primitives per ray are
        in reach: marching the rays is then the cheaper way."""
        n = dx.shape[0]
        tm_all = 0.0
        for r in range(n):
            if tmax[r] > tm_all:
                tm_all = tmax[r]
        reach = _nb_in_reach(start, px, py, tm_all, gx0, gy0, h, nx, ny)
        if indexed:
            reach += _nb_in_reach(dstart, px, py, tm_all, dgx0, dgy0, dh, dnx, dny)
        else:
            reach += dseg.shape[0] + dcirc.shape[0]
        if reach > reach_max * n:
            return False
        # rays by direction (pseudo-angle; a direction that is not a number meets nothing)
        ang = np.empty(n)
        ray = np.empty(n, dtype=np.int64)
        m = 0
        for r in range(n):
            a = _nb_pseudo_angle(dx[r], dy[r])
            if a == a:
                ang[m] = a
                ray[m] = r
                m += 1
        # a scan's beams come in order around the circle: then a rotation sorts them
        drops = 0
        first = 0
        for q in range(1, m):
            if ang[q] < ang[q - 1]:
                drops += 1
                first = q
        if drops == 0 or (drops == 1 and ang[m - 1] <= ang[0]):
            order = (np.arange(m) + first) % m
        else:
            order = np.argsort(ang[:m])
        sang = ang[:m][order]
        sray = ray[:m][order]
        # candidates: the cells within reach of both grids (or every moving primitive)
        keys = np.empty(64, dtype=np.int64)
        keys, nk = _nb_gather(keys, 0, px, py, tm_all, start, split, items, gx0, gy0, h, nx, ny, 0,
                              np.zeros(seg.shape[0] + circ.shape[0], dtype=np.bool_))
        if indexed:
            keys, nk = _nb_gather(keys, nk, px, py, tm_all, dstart, dsplit, ditems, dgx0, dgy0, dh, dnx, dny, 2,
                                  np.zeros(dseg.shape[0] + dcirc.shape[0], dtype=np.bool_))
        else:
            extra = dseg.shape[0] + dcirc.shape[0]
            if nk + extra > keys.shape[0]:
                grown = np.empty(nk + extra, dtype=np.int64)
                grown[:nk] = keys[:nk]
                keys = grown
            for j in range(dseg.shape[0]):
                keys[nk] = j * 4 + 2
                nk += 1
            for j in range(dcirc.shape[0]):
                keys[nk] = j * 4 + 3
                nk += 1
        nc = nk
        dmin = np.empty(nc)
        lo = np.empty(nc)
        hi = np.empty(nc)
        pads = np.empty(nc)
        full = np.zeros(nc, dtype=np.bool_)
        live = np.zeros(nc, dtype=np.bool_)
        for k in range(nc):
            fam = keys[k] & 3
            j = keys[k] >> 2
            if fam == 0 or fam == 2:
                if fam == 0:
                    x0, y0, x1, y1 = seg[j, 0], seg[j, 1], seg[j, 2], seg[j, 3]
                else:
                    x0, y0, x1, y1 = dseg[j, 0], dseg[j, 1], dseg[j, 2], dseg[j, 3]
                cs = max(max(max(abs(x0), abs(y0)), max(abs(x1), abs(y1))), max(max(abs(px), abs(py)), 1.0))
                ex, ey = x1 - x0, y1 - y0
                ll = ex * ex + ey * ey
                u = ((px - x0) * ex + (py - y0) * ey) / ll if ll > 0.0 else 0.0
                u = min(1.0, max(0.0, u))
                d = math.hypot(x0 + u * ex - px, y0 + u * ey - py)
                if d > tm_all + 1e-9 * cs:
                    continue
                a0 = _nb_pseudo_angle(x0 - px, y0 - py)
                da = _nb_pseudo_angle(x1 - px, y1 - py) - a0
                if da > 2.0:
                    da -= 4.0
                elif da < -2.0:
                    da += 4.0
                full[k] = d < 1e-6 * cs or abs(da) > 2.0 - 1e-5
                lo[k] = min(a0, a0 + da) - 2e-6
                hi[k] = max(a0, a0 + da) + 2e-6
            else:
                if fam == 1:
                    cx, cy, rr = circ[j, 0], circ[j, 1], circ[j, 2]
                else:
                    cx, cy, rr = dcirc[j, 0], dcirc[j, 1], dcirc[j, 2]
                cs = max(max(abs(cx) + rr, abs(cy) + rr), max(max(abs(px), abs(py)), 1.0))
                dc = math.hypot(cx - px, cy - py)
                if dc < rr * (1.0 - 1e-9):
                    continue            # a ray from inside a circle never meets it
                d = max(0.0, dc - rr)
                if d > tm_all + 1e-9 * cs:
                    continue
                full[k] = d < 1e-6 * cs
                if not full[k]:   # the arc between the two tangents (each the centre turned by asin(r/dc))
                    vx, vy = cx - px, cy - py
                    sn = min(1.0, rr / dc)
                    cn = math.sqrt(max(0.0, 1.0 - sn * sn))
                    a0 = _nb_pseudo_angle(vx * cn + vy * sn, -vx * sn + vy * cn)
                    da = _nb_pseudo_angle(vx * cn - vy * sn, vx * sn + vy * cn) - a0
                    if da < 0.0:
                        da += 4.0
                    lo[k] = a0 - 2e-6
                    hi[k] = a0 + da + 2e-6
            dmin[k] = d
            pads[k] = 1e-9 * cs
            live[k] = True
        cands = np.flatnonzero(live)
        cands = _nb_by_value(cands, dmin)
        for k in cands:
            fam = keys[k] & 3
            j = keys[k] >> 2
            near = dmin[k] - pads[k]
            for part in range(2):
                if full[k]:
                    if part == 1:
                        break
                    a, b = 0, m
                elif lo[k] < 0.0:
                    if part == 0:
                        a, b = _nb_bisect(sang, lo[k] + 4.0, False), m
                    else:
                        a, b = 0, _nb_bisect(sang, hi[k], True)
                elif hi[k] > 4.0:
                    if part == 0:
                        a, b = _nb_bisect(sang, lo[k], False), m
                    else:
                        a, b = 0, _nb_bisect(sang, hi[k] - 4.0, True)
                else:
                    if part == 1:
                        break
                    a, b = _nb_bisect(sang, lo[k], False), _nb_bisect(sang, hi[k], True)
                for q in range(a, b):
                    r = sray[q]
                    best = out_t[r]
                    tm = tmax[r]
                    if near > best or near > tm:
                        continue
                    if fam == 0:
                        t = _nb_seg_t(px, py, dx[r], dy[r], seg[j, 0], seg[j, 1], seg[j, 2], seg[j, 3])
                    elif fam == 1:
                        t = _nb_circ_t(px, py, dx[r], dy[r], circ[j, 0], circ[j, 1], circ[j, 2])
                    elif fam == 2:
                        if dseg_kind[j] == 3 and dseg_id[j] == excl[r]:
                            continue
                        t = _nb_seg_t(px, py, dx[r], dy[r], dseg[j, 0], dseg[j, 1], dseg[j, 2], dseg[j, 3])
                    else:
                        if dcirc_kind[j] == 3 and dcirc_id[j] == excl[r]:
                            continue
                        t = _nb_circ_t(px, py, dx[r], dy[r], dcirc[j, 0], dcirc[j, 1], dcirc[j, 2])
                    bp = out_p[r]
                    if t <= tm and (t < best or (t == best and (fam < bp or (fam == bp and j < out_i[r])))):
                        out_t[r] = t
                        out_p[r] = fam
                        out_i[r] = j
        return True

    @_jit
    def _nb_cast(ox, oy, dx, dy, tmax, excl,
                 seg, circ, start, split, items, gx0, gy0, h, nx, ny,
                 dseg, dseg_kind, dseg_id, dcirc, dcirc_kind, dcirc_id,
                 indexed, dstart, dsplit, ditems, dgx0, dgy0, dh, dnx, dny, bounds, fans, reach_max,
                 out_t, out_p, out_i, out_pt, out_n, out_kind, out_id):
        """Nearest hits of a batch of casts: cast ``s`` is rays ``bounds[s]:bounds[s + 1]``,
        swept from its one origin when ``fans[s]``, else marched ray by ray."""
        out_t[:] = np.inf
        out_p[:] = -1
        out_i[:] = -1
        for sc in range(fans.shape[0]):
            a, b = bounds[sc], bounds[sc + 1]
            # one origin and few primitives in reach: sweep them (the same hits as marching)
            if fans[sc] and _nb_fan(ox[a], oy[a], dx[a:b], dy[a:b], tmax[a:b], excl[a:b], seg, circ, start,
                                    split, items, gx0, gy0, h, nx, ny, dseg, dseg_kind, dseg_id, dcirc,
                                    dcirc_kind, dcirc_id, indexed, dstart, dsplit, ditems, dgx0, dgy0, dh,
                                    dnx, dny, reach_max, out_t[a:b], out_p[a:b], out_i[a:b]):
                continue
            # the static map: march its bucket grid
            if nx > 0:
                _nb_march_static(ox[a:b], oy[a:b], dx[a:b], dy[a:b], tmax[a:b], excl[a:b], start, split, items,
                                 gx0, gy0, h, nx, ny, seg, circ, dseg_kind, dseg_id, dcirc_kind, dcirc_id,
                                 out_t[a:b], out_p[a:b], out_i[a:b])
            # robots and movable objects: march their grid, or test every one
            if indexed:
                if dnx > 0:
                    _nb_march_dynamic(ox[a:b], oy[a:b], dx[a:b], dy[a:b], tmax[a:b], excl[a:b], dstart, dsplit,
                                      ditems, dgx0, dgy0, dh, dnx, dny, dseg, dcirc, dseg_kind, dseg_id,
                                      dcirc_kind, dcirc_id, out_t[a:b], out_p[a:b], out_i[a:b])
                continue
            for r in range(a, b):
                px, py, vx, vy, tm = ox[r], oy[r], dx[r], dy[r], tmax[r]
                best = out_t[r]
                bp = out_p[r]
                bi = out_i[r]
                for j in range(dseg.shape[0]):
                    if dseg_kind[j] == 3 and dseg_id[j] == excl[r]:
                        continue
                    t = _nb_seg_t(px, py, vx, vy, dseg[j, 0], dseg[j, 1], dseg[j, 2], dseg[j, 3])
                    if t <= tm and t < best:
                        best = t
                        bp = 2
                        bi = j
                for j in range(dcirc.shape[0]):
                    if dcirc_kind[j] == 3 and dcirc_id[j] == excl[r]:
                        continue
                    t = _nb_circ_t(px, py, vx, vy, dcirc[j, 0], dcirc[j, 1], dcirc[j, 2])
                    if t <= tm and t < best:
                        best = t
                        bp = 3
                        bi = j
                out_t[r] = best
                out_p[r] = bp
                out_i[r] = bi
        for r in range(ox.shape[0]):
            px, py, vx, vy = ox[r], oy[r], dx[r], dy[r]
            best = out_t[r]
            bp = out_p[r]
            bi = out_i[r]
            if bp < 0:
                out_pt[r, 0] = np.nan
                out_pt[r, 1] = np.nan
                out_n[r, 0] = np.nan
                out_n[r, 1] = np.nan
                out_kind[r] = 0
                out_id[r] = -1
                continue
            hx = px + best * vx
            hy = py + best * vy
            out_pt[r, 0] = hx
            out_pt[r, 1] = hy
            # the same normal arithmetic as _finish() (numpy)
            if bp == 0 or bp == 2:
                if bp == 0:
                    s0, s1, s2, s3 = seg[bi, 0], seg[bi, 1], seg[bi, 2], seg[bi, 3]
                else:
                    s0, s1, s2, s3 = dseg[bi, 0], dseg[bi, 1], dseg[bi, 2], dseg[bi, 3]
                nx_ = -(s3 - s1)
                ny_ = s2 - s0
            elif bp == 1:
                nx_ = hx - circ[bi, 0]
                ny_ = hy - circ[bi, 1]
            else:
                nx_ = hx - dcirc[bi, 0]
                ny_ = hy - dcirc[bi, 1]
            ln = np.hypot(nx_, ny_)
            nx_ = nx_ / ln
            ny_ = ny_ / ln
            if nx_ * vx + ny_ * vy > 0.0:
                nx_ = -nx_
                ny_ = -ny_
            out_n[r, 0] = nx_
            out_n[r, 1] = ny_
            if bp < 2:
                out_kind[r] = 1
                out_id[r] = bi
            elif bp == 2:
                out_kind[r] = dseg_kind[bi]
                out_id[r] = dseg_id[bi]
            else:
                out_kind[r] = dcirc_kind[bi]
                out_id[r] = dcirc_id[bi]


# --------------------------------------------------------------------------------------------
# bucket grids
# --------------------------------------------------------------------------------------------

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


# --------------------------------------------------------------------------------------------
# dynamic geometry: robots and movable objects at their poses of one step
# --------------------------------------------------------------------------------------------

class Dynamic(NamedTuple):
    """Segments and circles of the moving bodies at one instant, in a fixed order
    (movable objects, then robots; each body's primitives together), with each primitive's
    kind (MOVABLE/ROBOT) and id (movable index / robot index). ``grid`` (numba) or
    ``bounds`` (numpy: per-primitive boxes) are set once :meth:`RayCaster.index` has
    indexed it (``small``: too few primitives to be worth an index); unindexed geometry is
    tested in full by every ray."""

    seg: np.ndarray
    seg_kind: np.ndarray
    seg_id: np.ndarray
    circ: np.ndarray
    circ_kind: np.ndarray
    circ_id: np.ndarray
    grid: _Grid | None = None
    bounds: tuple[np.ndarray, np.ndarray] | None = None
    small: bool = False

    @property
    def indexed(self) -> bool:
        """Ready for many casts: indexed, or small enough to test in full."""
        return self.grid is not None or self.bounds is not None or self.small


_I64 = np.zeros(0, dtype=np.int64)
_EMPTY_DYNAMIC = Dynamic(np.zeros((0, 4)), _I64, _I64, np.zeros((0, 3)), _I64, _I64)


class _PolyGroup(NamedTuple):
    """Polygon bodies whose outlines have the same number of vertices."""

    bodies: np.ndarray    # body indices
    lx: np.ndarray        # (m, k + 1) closed outline in the body frame
    ly: np.ndarray
    rows: np.ndarray      # (m, k) destination rows in the segment array


class Bodies:
    """The moving bodies a ray caster sees, with their outlines in their own frames.

    Bodies are the ``movables`` (:class:`~arena.world.Movable`: ``shape``, ``local_polygon``)
    then the ``robots`` (anything with ``index`` and a pymunk ``shape``: a Circle or a
    Poly). :meth:`geometry` places them all at given poses in one vectorised pass, with
    the same arithmetic (bit for bit) as placing each alone.
    """

    def __init__(self, movables: Sequence[Any] = (), robots: Sequence[Any] = ()) -> None:
        outlines: list[tuple[int, int, float, np.ndarray | None]] = []   # (kind, id, radius, ring)
        for i, movable in enumerate(movables):
            circle = movable.shape.circle()
            if circle is not None:
                outlines.append((MOVABLE, i, float(circle[2]), None))
            else:
                ring = np.asarray(movable.local_polygon.exterior.coords, dtype=np.float64)
                outlines.append((MOVABLE, i, 0.0, ring))
        for robot in robots:
            shape = robot.shape
            if isinstance(shape, pymunk.Circle):
                outlines.append((ROBOT, robot.index, float(shape.radius), None))
            else:
                verts = np.array([tuple(v) for v in shape.get_vertices()], dtype=np.float64)
                outlines.append((ROBOT, robot.index, 0.0, np.vstack([verts, verts[:1]])))
        self.n_movables = len(movables)
        self.n_bodies = len(outlines)
        circles = [b for b, o in enumerate(outlines) if o[3] is None]
        self._circle_bodies = np.array(circles, dtype=np.int64)
        self._radii = np.array([outlines[b][2] for b in circles], dtype=np.float64)
        self.circ_kind = np.array([outlines[b][0] for b in circles], dtype=np.int64)
        self.circ_id = np.array([outlines[b][1] for b in circles], dtype=np.int64)
        polys = [b for b, o in enumerate(outlines) if o[3] is not None]
        self._poly_bodies = np.array(polys, dtype=np.int64)
        kinds: list[int] = []
        ids: list[int] = []
        first: dict[int, int] = {}
        for b in polys:
            kind, ident, _, ring = outlines[b]
            first[b] = len(kinds)
            kinds.extend([kind] * (len(ring) - 1))
            ids.extend([ident] * (len(ring) - 1))
        self.seg_kind = np.array(kinds, dtype=np.int64)
        self.seg_id = np.array(ids, dtype=np.int64)
        self.n_seg = len(kinds)
        by_size: dict[int, list[int]] = {}
        for b in polys:
            by_size.setdefault(len(outlines[b][3]), []).append(b)
        self._groups = []
        for k1, members in by_size.items():
            rings = np.stack([outlines[b][3] for b in members])
            rows = np.array([first[b] for b in members], dtype=np.int64)[:, None] + np.arange(k1 - 1)
            self._groups.append(_PolyGroup(np.array(members, dtype=np.int64), np.ascontiguousarray(rings[:, :, 0]),
                                           np.ascontiguousarray(rings[:, :, 1]), rows))

    def geometry(self, poses: Any) -> Dynamic:
        """The bodies' :class:`Dynamic` geometry at ``poses`` (``(n_bodies, 3)``: x, y, θ;
        movable objects first, then robots)."""
        if self.n_bodies == 0:
            return _EMPTY_DYNAMIC
        p = np.asarray(poses, dtype=np.float64).reshape(self.n_bodies, 3)
        cb = self._circle_bodies
        circ = np.column_stack([p[cb, 0], p[cb, 1], self._radii]) if len(cb) else _EMPTY_DYNAMIC.circ
        if self.n_seg:
            seg = np.empty((self.n_seg, 4))
            for g in self._groups:
                x, y = p[g.bodies, 0:1], p[g.bodies, 1:2]
                th = p[g.bodies, 2].tolist()
                # math.cos/sin per body, as placing one body alone does (numpy's may differ in the last bit)
                c = np.array([math.cos(a) for a in th])[:, None]
                s = np.array([math.sin(a) for a in th])[:, None]
                wx = x + c * g.lx - s * g.ly
                wy = y + s * g.lx + c * g.ly
                seg[g.rows, 0] = wx[:, :-1]
                seg[g.rows, 1] = wy[:, :-1]
                seg[g.rows, 2] = wx[:, 1:]
                seg[g.rows, 3] = wy[:, 1:]
        else:
            seg = _EMPTY_DYNAMIC.seg
        return Dynamic(seg, self.seg_kind if self.n_seg else _I64, self.seg_id if self.n_seg else _I64,
                       circ, self.circ_kind if len(cb) else _I64, self.circ_id if len(cb) else _I64)


def movable_poses(movables: Sequence[Any]) -> list[tuple[float, float, float]]:
    """``(x, y, θ)`` of each movable object's body, read from pymunk now."""
    if _cp is not None:
        out = []
        for m in movables:
            body = m.body._body
            pos = _get_pos(body)
            out.append((pos.x, pos.y, _get_angle(body)))
        return out
    return [(m.body.position.x, m.body.position.y, m.body.angle) for m in movables]


# --------------------------------------------------------------------------------------------
# the caster
# --------------------------------------------------------------------------------------------

def _per_ray(value: Any, n: int, dtype: Any) -> np.ndarray:
    """``value`` as one entry per ray: a scalar is repeated (as ``np.full`` would, without
    its Python-level overhead: this runs for every sensor sample), an array is taken as is."""
    if isinstance(value, (float, int)) or np.ndim(value) == 0:
        out = np.empty(n, dtype=dtype)
        out.fill(value)
        return out
    return np.ascontiguousarray(value, dtype=dtype)


class RayCaster:
    """Casts batches of rays in one world. Build it once per world (see :func:`raycaster`).

    Args:
        world: the :class:`~arena.world.World`.
        backend: ``"auto"`` (numba when installed), ``"numba"`` or ``"numpy"``.
        cell: bucket-grid cell size [m] (default: from the density of static primitives).
    """

    def __init__(self, world: "World", backend: str = "auto", cell: float | None = None) -> None:
        if backend == "auto":
            backend = os.environ.get("ARENA_RAYCAST", "numba" if HAVE_NUMBA else "numpy")
        if backend not in ("numba", "numpy"):
            raise ValueError(f"unknown ray-cast backend {backend!r}")
        if backend == "numba" and not HAVE_NUMBA:
            raise ValueError(f"the numba backend needs numba ({install_command('fast')})")
        self.world = world
        self.backend = backend
        self.segments = np.ascontiguousarray(world.static_segments, dtype=np.float64).reshape(-1, 4)
        self.circles = np.ascontiguousarray(world.static_circles, dtype=np.float64).reshape(-1, 3)
        self._seg_lo = np.minimum(self.segments[:, :2], self.segments[:, 2:])
        self._seg_hi = np.maximum(self.segments[:, :2], self.segments[:, 2:])
        self._circ_lo = self.circles[:, :2] - self.circles[:, 2:3]
        self._circ_hi = self.circles[:, :2] + self.circles[:, 2:3]
        scale = max(float(np.abs(self.segments).max()) if len(self.segments) else 0.0,
                    float(np.abs(self._circ_hi).max()) if len(self.circles) else 0.0, 1.0)
        self._pad = 1e-9 * scale
        self._bodies: tuple[tuple, Bodies] | None = None
        # the static grid: about one primitive per cell (circles in it as well as segments)
        self._grid = (_build_grid(self.segments, self.circles, len(self.segments) + len(self.circles), cell)
                      if backend == "numba" else None)

    # dynamic geometry -------------------------------------------------------------------------
    def dynamic(self, robots: Sequence[Any] = ()) -> Dynamic:
        """Unindexed :class:`Dynamic` geometry of the movable objects and ``robots`` (their
        ``index``, ``shape`` and ``pose``) as they are now."""
        movables = self.world.movables
        if not robots and not movables:
            return _EMPTY_DYNAMIC
        key = (len(movables), tuple(id(r) for r in robots), tuple(r.shape for r in robots))
        if self._bodies is None or self._bodies[0] != key:
            self._bodies = (key, Bodies(movables, robots))
        poses = movable_poses(movables) + [tuple(r.pose) for r in robots]
        return self._bodies[1].geometry(poses)

    def index(self, dyn: Dynamic, bodies: int | None = None) -> Dynamic:
        """``dyn`` with its spatial index for this backend (numba: a bucket grid with about
        one of the ``bodies`` per cell; numpy: per-primitive bounding boxes), built once per
        step and shared by every ray cast that step."""
        if dyn.indexed:
            return dyn
        if len(dyn.seg) + len(dyn.circ) <= INDEX_MIN:   # testing a few primitives beats a grid
            return dyn._replace(small=True)
        if self.backend == "numba":
            if bodies is None:   # each circle is a body; a polygon body's segments share (kind, id)
                bodies = len(dyn.circ) + len(np.unique(dyn.seg_id * 4 + dyn.seg_kind))
            return dyn._replace(grid=_build_grid(dyn.seg, dyn.circ, bodies))
        return dyn._replace(bounds=_prim_bounds(dyn.seg, dyn.circ))

    # casting ---------------------------------------------------------------------------------
    def cast(self, origins: Any, directions: Any, max_range: Any, exclude_robot: Any = -1,
             robots: Sequence[Any] = (), dynamic: Dynamic | None = None, fan: bool | None = None) -> RayHits:
        """Cast rays; see :class:`RayHits` for the result.

        Args:
            origins: ``(R, 2)`` ray origins [m] (or one ``(2,)`` origin for all rays).
            directions: ``(R, 2)`` directions (normalised here).
            max_range: scalar or ``(R,)`` [m]; nothing farther is reported.
            exclude_robot: robot index (scalar or ``(R,)``) whose own shape the rays ignore.
            robots: the robots to see (their ``pose``, ``shape`` and ``index``); movable
                objects are always seen.
            dynamic: the moving geometry to see instead (:class:`Dynamic`, e.g. a
                :class:`~arena.sensors.frame.SensingFrame`'s, indexed or not); overrides
                ``robots`` and the movable objects.
            fan: numba backend, one origin: sweep the primitives in reach instead of
                marching each ray (the same hits); default: with at least ``FAN_MIN`` rays
                and at most ``FAN_REACH`` primitives per ray in reach; True: always.
        """
        d = np.asarray(directions, dtype=np.float64).reshape(-1, 2)
        n = len(d)
        o = np.asarray(origins, dtype=np.float64).reshape(-1, 2)
        if len(o) == 1:
            ox, oy = _per_ray(o[0, 0], n, np.float64), _per_ray(o[0, 1], n, np.float64)
        else:
            ox, oy = np.ascontiguousarray(o[:, 0]), np.ascontiguousarray(o[:, 1])
        fans = np.array([(n >= FAN_MIN if fan is None else bool(fan)) and len(o) == 1])
        dyn = dynamic if dynamic is not None else self.dynamic(robots)
        return self._run(ox, oy, d, _per_ray(max_range, n, np.float64), _per_ray(exclude_robot, n, np.int64),
                         np.array([0, n], dtype=np.int64), fans, dyn, np.inf if fan else FAN_REACH)

    def cast_many(self, casts: Sequence[tuple[Any, Any, float, int]], dynamic: Dynamic) -> list[RayHits]:
        """Many casts in few calls: ``casts[k]`` is ``(origin or origins, directions,
        max_range, exclude_robot)``; returns each cast's :class:`RayHits`, bit for bit what
        :meth:`cast` gives it alone. Casts are grouped into batches of at most
        ``BATCH_RAYS`` rays (small arrays stay in the allocator's reused memory)."""
        out: list[RayHits] = []
        i = 0
        while i < len(casts):
            j, rays = i, 0
            while j < len(casts) and (j == i or rays + len(casts[j][1]) <= BATCH_RAYS):
                rays += len(casts[j][1])
                j += 1
            hits = self._cast_batch(casts[i:j], dynamic)
            a = 0
            for c in casts[i:j]:
                b = a + len(c[1])
                out.append(RayHits(*(field[a:b] for field in hits)))
                a = b
            i = j
        return out

    def _cast_batch(self, casts: Sequence[tuple[Any, Any, float, int]], dynamic: Dynamic) -> RayHits:
        counts = np.array([len(c[1]) for c in casts], dtype=np.int64)
        bounds = np.zeros(len(casts) + 1, dtype=np.int64)
        np.cumsum(counts, out=bounds[1:])
        d = np.concatenate([c[1] for c in casts]).astype(np.float64, copy=False).reshape(-1, 2)
        single = [np.ndim(c[0]) == 1 or len(c[0]) == 1 for c in casts]
        if all(single):
            origins = np.repeat(np.array([np.ravel(c[0]) for c in casts], dtype=np.float64), counts, axis=0)
        else:
            origins = np.concatenate([np.broadcast_to(np.reshape(c[0], (-1, 2)), (k, 2))
                                      for c, k in zip(casts, counts)]).astype(np.float64, copy=False)
        ox, oy = np.ascontiguousarray(origins[:, 0]), np.ascontiguousarray(origins[:, 1])
        tmax = np.repeat(np.array([c[2] for c in casts], dtype=np.float64), counts)
        excl = np.repeat(np.array([c[3] for c in casts], dtype=np.int64), counts)
        fans = np.array(single, dtype=np.bool_) & (counts >= FAN_MIN)
        return self._run(ox, oy, d, tmax, excl, bounds, fans, dynamic, FAN_REACH)

    def _run(self, ox, oy, d, tmax, excl, bounds, fans, dyn: Dynamic, reach_max: float) -> RayHits:
        n = len(d)
        d0, d1 = d[:, 0], d[:, 1]
        norm = np.hypot(d0, d1)
        dx, dy = d0 / norm, d1 / norm
        if self.backend == "numba":
            t = np.empty(n)
            prim = np.empty(n, dtype=np.int64)
            pid = np.empty(n, dtype=np.int64)
            points = np.empty((n, 2))
            normals = np.empty((n, 2))
            kinds = np.empty(n, dtype=np.int64)
            ids = np.empty(n, dtype=np.int64)
            g = self._grid
            dg = dyn.grid if dyn.grid is not None else _NO_GRID
            _nb_cast(ox, oy, dx, dy, tmax, excl, self.segments, self.circles,
                     g.start, g.split, g.items, g.gx0, g.gy0, g.h, g.nx, g.ny,
                     dyn.seg, dyn.seg_kind, dyn.seg_id, dyn.circ, dyn.circ_kind, dyn.circ_id,
                     dyn.grid is not None, dg.start, dg.split, dg.items, dg.gx0, dg.gy0, dg.h, dg.nx, dg.ny,
                     bounds, fans, float(reach_max), t, prim, pid, points, normals, kinds, ids)
            return RayHits(t, points, normals, kinds, ids, prim, pid)
        parts = [self._cast_numpy(ox[a:b], oy[a:b], dx[a:b], dy[a:b], tmax[a:b], excl[a:b], dyn)
                 for a, b in zip(bounds[:-1].tolist(), bounds[1:].tolist())]   # each cast culled to its box
        t, prim, pid = (np.concatenate(v) for v in zip(*parts)) if len(parts) > 1 else parts[0]
        return self._finish(ox, oy, dx, dy, t, prim, pid, dyn)

    def _cast_numpy(self, ox, oy, dx, dy, tmax, excl, dyn):
        # cull to the scan's bounding box: the numpy "spatial index"
        ex, ey = ox + dx * tmax, oy + dy * tmax
        lo = np.array([min(ox.min(), ex.min()), min(oy.min(), ey.min())])
        hi = np.array([max(ox.max(), ex.max()), max(oy.max(), ey.max())])
        keep = np.flatnonzero(np.all(self._seg_hi >= lo, axis=1) & np.all(self._seg_lo <= hi, axis=1))
        # circles and (indexed) dynamic primitives: the same box, padded against rounding
        plo, phi = lo - self._pad, hi + self._pad
        keep_c = np.flatnonzero(np.all(self._circ_hi >= plo, axis=1) & np.all(self._circ_lo <= phi, axis=1))
        if dyn.bounds is not None:
            blo, bhi = dyn.bounds
            inside = np.all(bhi >= plo, axis=1) & np.all(blo <= phi, axis=1)
            keep_ds = np.flatnonzero(inside[:len(dyn.seg)])
            keep_dc = np.flatnonzero(inside[len(dyn.seg):])
        else:
            keep_ds = keep_dc = None
        per_family = []
        for chunk in (0, 1, 2, 3):
            sel = None
            if chunk == 0:
                sel = keep
                tt = _seg_t(ox, oy, dx, dy, self.segments[keep])
                skip = None
            elif chunk == 1:
                sel = keep_c
                tt = _circ_t(ox, oy, dx, dy, self.circles[keep_c])
                skip = None
            elif chunk == 2:
                sel = keep_ds
                s = slice(None) if sel is None else sel
                tt = _seg_t(ox, oy, dx, dy, dyn.seg[s])
                skip = (dyn.seg_kind[s, None] == ROBOT) & (dyn.seg_id[s, None] == excl[None, :])
            else:
                sel = keep_dc
                s = slice(None) if sel is None else sel
                tt = _circ_t(ox, oy, dx, dy, dyn.circ[s])
                skip = (dyn.circ_kind[s, None] == ROBOT) & (dyn.circ_id[s, None] == excl[None, :])
            tt = np.where(tt <= tmax[None, :], tt, np.inf)
            best, idx = _nearest(tt, skip)
            if sel is not None and len(sel):   # back to indices in the whole family
                idx = np.where(idx >= 0, sel[np.maximum(idx, 0)], -1)
            per_family.append((best, idx))
        allt = np.vstack([b for b, _ in per_family])
        fam = np.argmin(allt, axis=0)          # ties: the lowest family, as the kernel does
        cols = np.arange(len(ox))
        t = allt[fam, cols]
        pid = np.vstack([i for _, i in per_family])[fam, cols]
        hit = np.isfinite(t)
        return t, np.where(hit, fam, -1), np.where(hit, pid, -1)

    def _finish(self, ox, oy, dx, dy, t, prim, pid, dyn) -> RayHits:
        n = len(t)
        hit = prim >= 0
        points = np.full((n, 2), np.nan)
        normals = np.full((n, 2), np.nan)
        kinds = np.zeros(n, dtype=np.int64)
        ids = np.full(n, -1, dtype=np.int64)
        points[hit, 0] = ox[hit] + t[hit] * dx[hit]
        points[hit, 1] = oy[hit] + t[hit] * dy[hit]
        for fam, segs, circs in ((0, self.segments, None), (1, None, self.circles),
                                 (2, dyn.seg, None), (3, None, dyn.circ)):
            m = np.flatnonzero(prim == fam)
            if not len(m):
                continue
            j = pid[m]
            if segs is not None:
                s = segs[j]
                nx_, ny_ = -(s[:, 3] - s[:, 1]), s[:, 2] - s[:, 0]
            else:
                c = circs[j]
                nx_, ny_ = points[m, 0] - c[:, 0], points[m, 1] - c[:, 1]
            ln = np.hypot(nx_, ny_)
            nx_, ny_ = nx_ / ln, ny_ / ln
            flip = np.where(nx_ * dx[m] + ny_ * dy[m] > 0.0, -1.0, 1.0)
            normals[m, 0], normals[m, 1] = nx_ * flip, ny_ * flip
            if fam < 2:
                kinds[m] = STATIC
                ids[m] = j
            elif fam == 2:
                kinds[m], ids[m] = dyn.seg_kind[j], dyn.seg_id[j]
            else:
                kinds[m], ids[m] = dyn.circ_kind[j], dyn.circ_id[j]
        ranges = np.where(hit, t, np.inf)
        return RayHits(ranges, points, normals, kinds, ids, prim, pid)


def _static_key(world: "World") -> tuple[int, int]:
    """Changes when static geometry is added (cheap: called for every frame)."""
    return (world.static_segments.shape[0], len(world.static_shapes))


def raycaster(world: "World") -> RayCaster:
    """The world's ray caster, built on first use (static geometry preprocessed once, and
    again only when static obstacles are added)."""
    caster = getattr(world, "raycaster", None)
    key = _static_key(world)
    if caster is None or getattr(caster, "_key", None) != key:
        caster = RayCaster(world)
        caster._key = key
        world.raycaster = caster  # type: ignore[attr-defined]
    return caster

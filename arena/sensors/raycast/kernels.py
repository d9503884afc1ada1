"""The compiled backend (numba, the ``fast`` extra): bucket-grid binning, the grid march,
the fan sweep (with its scratch memory, made once per call), the batched casts (rays given
one by one, or scans whose rays are built here from a beam table) with their hit records,
and the range limits of range sensors' readings.

One module on purpose, though long: the kernels call each other as compiled globals
(numba resolves a jitted function's callees in its own module's namespace), and their
ray-primitive tests must stay formula for formula those of :mod:`.primitives`; split
across modules they would drift. ``HAVE_NUMBA`` is False, and none of the kernels is
defined, when numba is not installed.
"""

from __future__ import annotations

import math

import numpy as np

try:  # numba is optional (the `fast` extra)
    import numba as _nb
    HAVE_NUMBA = True
except ImportError:  # pragma: no cover - exercised only without numba
    _nb = None
    HAVE_NUMBA = False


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

    @_jit
    def _nb_slab(p, v, g0, g1, t0, t1):
        """The ray parameters ``[t0, t1]`` clipped to the slab ``g0 <= p + t·v <= g1`` of one
        axis (empty, ``t0 > t1``, for a ray parallel to the slab outside it)."""
        if v != 0.0:
            a = (g0 - p) / v
            b = (g1 - p) / v
            return max(t0, min(a, b)), min(t1, max(a, b))
        if p < g0 or p > g1:
            return np.inf, -np.inf
        return t0, t1

    @_jit
    def _nb_axis_step(p, v, g0, i, h):
        """One axis of the grid march (Amanatides & Woo) from cell ``i``: the cell step (+1,
        -1 or 0), the ray parameter of the first cell boundary crossed and that between two
        boundaries (``inf`` for a ray parallel to the axis' boundaries)."""
        if v > 0.0:
            return 1, (g0 + (i + 1) * h - p) / v, h / v
        if v < 0.0:
            return -1, (g0 + i * h - p) / v, -h / v
        return 0, np.inf, np.inf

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
                t0, t1 = _nb_slab(px, vx, gx0, gx1, 0.0, tm)     # the part of the ray inside the grid
                t0, t1 = _nb_slab(py, vy, gy0, gy1, t0, t1)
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
                stx, tnx, tdx = _nb_axis_step(px, vx, gx0, ix, h)
                sty, tny, tdy = _nb_axis_step(py, vy, gy0, iy, h)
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
        need = min(need, nk + seen.shape[0])      # each primitive once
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
    def _nb_fan_work(rays, prims, static, moving):
        """Scratch memory for :func:`_nb_fan` sweeps of up to ``rays`` rays with up to
        ``prims`` candidates among ``static`` static and ``moving`` moving primitives, made
        once per kernel call: the rays' directions and order, the candidates' keys and
        marks (all clear), arcs, distances and order."""
        return (np.empty(rays), np.empty(rays, dtype=np.int64), np.empty(rays), np.empty(rays, dtype=np.int64),
                np.empty(prims, dtype=np.int64), np.zeros(static, dtype=np.bool_), np.zeros(moving, dtype=np.bool_),
                np.empty(prims), np.empty(prims), np.empty(prims), np.empty(prims), np.empty(prims, dtype=np.bool_),
                np.empty(prims, dtype=np.int64))

    @_jit
    def _nb_fan_work_for(rays, seg, circ, dseg, dcirc):
        """:func:`_nb_fan_work` for sweeps of up to ``rays`` rays in these primitives (none: no
        sweep), with room for 256 candidates (a sweep with more makes its own; a world of
        many obstacles does not allocate for all of them at every call)."""
        if rays == 0:
            return _nb_fan_work(0, 0, 0, 0)
        static = seg.shape[0] + circ.shape[0]
        moving = dseg.shape[0] + dcirc.shape[0]
        return _nb_fan_work(rays, min(static + moving, 256), static, moving)

    @_jit
    def _nb_fan(px, py, dx, dy, tmax, excl, seg, circ, start, split, items, gx0, gy0, h, nx, ny,
                dseg, dseg_kind, dseg_id, dcirc, dcirc_kind, dcirc_id, indexed, dstart, dsplit, ditems,
                dgx0, dgy0, dh, dnx, dny, reach_max, out_t, out_p, out_i, work):
        """Nearest hits of rays from one origin (a lidar scan), the same as marching each
        ray but sweeping the primitives instead: every primitive within the longest ray's
        reach is turned into the arc of directions that can meet it (padded, so rounding
        never drops a ray the test would accept) and tested only against the rays in its
        arc, nearest primitives first, skipping rays that already hit something nearer.
        Returns False (and does nothing) when more than ``reach_max`` primitives per ray are
        in reach: marching the rays is then the cheaper way. ``work`` is the scratch memory
        of :func:`_nb_fan_work` (its marks cleared again on return)."""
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
        ang, ray = work[0], work[1]
        m = 0
        for r in range(n):
            a = _nb_pseudo_angle(dx[r], dy[r])
            if a == a:
                ang[m] = a
                ray[m] = r
                m += 1
        # a scan's beams come in order around the circle: then a rotation sorts them
        sang, sray = work[2][:m], work[3][:m]
        drops = 0
        first = 0
        for q in range(1, m):
            if ang[q] < ang[q - 1]:
                drops += 1
                first = q
        if drops == 0 or (drops == 1 and ang[m - 1] <= ang[0]):
            for q in range(m):    # the rotation starting at `first`
                src = q + first if q + first < m else q + first - m
                sang[q] = ang[src]
                sray[q] = ray[src]
        else:
            order = np.argsort(ang[:m])
            for q in range(m):
                sang[q] = ang[order[q]]
                sray[q] = ray[order[q]]
        # candidates: the cells within reach of both grids (or every moving primitive)
        seen, dseen = work[5], work[6]
        keys, nk = _nb_gather(work[4], 0, px, py, tm_all, start, split, items, gx0, gy0, h, nx, ny, 0, seen)
        if indexed:
            keys, nk = _nb_gather(keys, nk, px, py, tm_all, dstart, dsplit, ditems, dgx0, dgy0, dh, dnx, dny, 2,
                                  dseen)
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
        if nc > work[7].shape[0]:     # more candidates than the scratch holds (every moving primitive)
            work = _nb_fan_work(n, nc, 0, 0)
        dmin, lo, hi, pads, full, cands = work[7], work[8], work[9], work[10], work[11], work[12]
        nlive = 0
        for k in range(nc):
            fam = keys[k] & 3
            j = keys[k] >> 2
            if fam == 0:              # clear the marks of the gathering for the next scan
                seen[j] = False
            elif fam == 1:
                seen[seen.shape[0] - 1 - j] = False
            elif fam == 2:
                dseen[j] = False
            else:
                dseen[dseen.shape[0] - 1 - j] = False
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
            cands[nlive] = k
            nlive += 1
        cands = _nb_by_value(cands[:nlive], dmin)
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
    def _nb_cast_one(ox, oy, dx, dy, tmax, excl, fan,
                     seg, circ, start, split, items, gx0, gy0, h, nx, ny,
                     dseg, dseg_kind, dseg_id, dcirc, dcirc_kind, dcirc_id,
                     indexed, dstart, dsplit, ditems, dgx0, dgy0, dh, dnx, dny, reach_max, out_t, out_p, out_i, work):
        """Nearest hits of one cast (unit directions ``(dx, dy)``), into ``out_*`` (set to
        ``inf, -1, -1`` by the caller): swept from its one origin when ``fan`` and few
        primitives are in reach, else marched ray by ray (``work``: :func:`_nb_fan_work`'s
        scratch for the sweep)."""
        # one origin and few primitives in reach: sweep them (the same hits as marching)
        if fan and _nb_fan(ox[0], oy[0], dx, dy, tmax, excl, seg, circ, start, split, items, gx0, gy0, h, nx, ny,
                           dseg, dseg_kind, dseg_id, dcirc, dcirc_kind, dcirc_id, indexed, dstart, dsplit, ditems,
                           dgx0, dgy0, dh, dnx, dny, reach_max, out_t, out_p, out_i, work):
            return
        # the static map: march its bucket grid
        if nx > 0:
            _nb_march_static(ox, oy, dx, dy, tmax, excl, start, split, items, gx0, gy0, h, nx, ny, seg, circ,
                             dseg_kind, dseg_id, dcirc_kind, dcirc_id, out_t, out_p, out_i)
        # robots and movable objects: march their grid, or test every one
        if indexed:
            if dnx > 0:
                _nb_march_dynamic(ox, oy, dx, dy, tmax, excl, dstart, dsplit, ditems, dgx0, dgy0, dh, dnx, dny,
                                  dseg, dcirc, dseg_kind, dseg_id, dcirc_kind, dcirc_id, out_t, out_p, out_i)
            return
        for r in range(ox.shape[0]):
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

    @_jit
    def _nb_hit_detail(ox, oy, dx, dy, out_t, out_p, out_i, seg, circ, dseg, dseg_kind, dseg_id,
                       dcirc, dcirc_kind, dcirc_id, out_pt, out_n, out_kind, out_id):
        """Each ray's hit point, unit normal facing its origin, kind and id from its nearest
        hit ``(out_t, out_p, out_i)`` (NaN, NaN, NONE, -1 where nothing was hit)."""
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

    @_jit
    def _nb_cast(ox, oy, rx, ry, tmax, excl,
                 seg, circ, start, split, items, gx0, gy0, h, nx, ny,
                 dseg, dseg_kind, dseg_id, dcirc, dcirc_kind, dcirc_id,
                 indexed, dstart, dsplit, ditems, dgx0, dgy0, dh, dnx, dny, bounds, fans, reach_max,
                 out_t, out_p, out_i, out_pt, out_n, out_kind, out_id):
        """Nearest hits of a batch of casts: cast ``s`` is rays ``bounds[s]:bounds[s + 1]``,
        swept from its one origin when ``fans[s]``, else marched ray by ray. ``(rx, ry)`` are
        the rays' directions, normalised here as the numpy backend does (``d / hypot(d)``)."""
        dx = np.empty(rx.shape[0])
        dy = np.empty(rx.shape[0])
        for r in range(rx.shape[0]):
            norm = np.hypot(rx[r], ry[r])
            dx[r] = rx[r] / norm
            dy[r] = ry[r] / norm
        out_t[:] = np.inf
        out_p[:] = -1
        out_i[:] = -1
        longest = 0
        for sc in range(fans.shape[0]):
            if fans[sc]:
                longest = max(longest, bounds[sc + 1] - bounds[sc])
        work = _nb_fan_work_for(longest, seg, circ, dseg, dcirc)
        for sc in range(fans.shape[0]):
            a, b = bounds[sc], bounds[sc + 1]
            _nb_cast_one(ox[a:b], oy[a:b], dx[a:b], dy[a:b], tmax[a:b], excl[a:b], fans[sc],
                         seg, circ, start, split, items, gx0, gy0, h, nx, ny,
                         dseg, dseg_kind, dseg_id, dcirc, dcirc_kind, dcirc_id,
                         indexed, dstart, dsplit, ditems, dgx0, dgy0, dh, dnx, dny, reach_max,
                         out_t[a:b], out_p[a:b], out_i[a:b], work)
        _nb_hit_detail(ox, oy, dx, dy, out_t, out_p, out_i, seg, circ, dseg, dseg_kind, dseg_id,
                       dcirc, dcirc_kind, dcirc_id, out_pt, out_n, out_kind, out_id)

    @_jit
    def _nb_cast_scans(px, py, cs, sn, ux, uy, per_ray_origin, tmax_s, excl_s, fan,
                       seg, circ, start, split, items, gx0, gy0, h, nx, ny,
                       dseg, dseg_kind, dseg_id, dcirc, dcirc_kind, dcirc_id,
                       indexed, dstart, dsplit, ditems, dgx0, dgy0, dh, dnx, dny, reach_max, detail,
                       out_t, out_p, out_i, out_pt, out_n, out_kind, out_id):
        """``S`` scans of ``R`` rays each (``R = out_t.shape[0] // S``), their rays built here.

        Scan ``k``'s ray ``i`` starts at ``(px, py)[k]`` (``per_ray_origin``: at ``[k * R + i]``)
        and points along the table direction ``(ux, uy)[i]`` turned by ``(cs, sn)[k]``
        (``c·ux - s·uy, s·ux + c·uy``, as numpy turns them; ``cs`` empty: along ``(ux, uy)[k * R + i]``
        as given), normalised as :func:`_nb_cast` does; it reaches ``tmax_s[k]`` and ignores
        robot ``excl_s[k]``. Each scan is :func:`_nb_cast_one` of its rays (swept when ``fan``
        and it has one origin), so its hits are bit for bit :func:`_nb_cast`'s of the same rays.
        The hit details (points, normals, kinds, ids) are filled only with ``detail``, the
        families and indices of the hits only when ``out_p`` and ``out_i`` are not empty."""
        count = tmax_s.shape[0]
        rays = out_t.shape[0] // max(count, 1)
        turn = cs.shape[0] > 0
        swept = False
        if fan and not per_ray_origin:
            swept = True
        sx = np.empty(rays)
        sy = np.empty(rays)
        dx = np.empty(rays)
        dy = np.empty(rays)
        tm = np.empty(rays)
        ex = np.empty(rays, dtype=np.int64)
        keep = out_p.shape[0] > 0
        bp = np.empty(rays, dtype=np.int64)     # this scan's families and indices (out_p, out_i when kept)
        bi = np.empty(rays, dtype=np.int64)
        work = _nb_fan_work_for(rays if swept else 0, seg, circ, dseg, dcirc)
        out_t[:] = np.inf
        for k in range(count):
            a = k * rays
            c = 1.0
            s = 0.0
            if turn:
                c = cs[k]
                s = sn[k]
            for i in range(rays):
                if turn:
                    vx = c * ux[i] - s * uy[i]
                    vy = s * ux[i] + c * uy[i]
                else:
                    vx = ux[a + i]
                    vy = uy[a + i]
                norm = np.hypot(vx, vy)
                dx[i] = vx / norm
                dy[i] = vy / norm
                if per_ray_origin:
                    sx[i] = px[a + i]
                    sy[i] = py[a + i]
                else:
                    sx[i] = px[k]
                    sy[i] = py[k]
                tm[i] = tmax_s[k]
                ex[i] = excl_s[k]
            b = a + rays
            bp[:] = -1
            bi[:] = -1
            _nb_cast_one(sx, sy, dx, dy, tm, ex, swept,
                         seg, circ, start, split, items, gx0, gy0, h, nx, ny,
                         dseg, dseg_kind, dseg_id, dcirc, dcirc_kind, dcirc_id,
                         indexed, dstart, dsplit, ditems, dgx0, dgy0, dh, dnx, dny, reach_max,
                         out_t[a:b], bp, bi, work)
            if keep:
                out_p[a:b] = bp
                out_i[a:b] = bi
            if detail:
                _nb_hit_detail(sx, sy, dx, dy, out_t[a:b], bp, bi, seg, circ, dseg, dseg_kind,
                               dseg_id, dcirc, dcirc_kind, dcirc_id, out_pt[a:b], out_n[a:b], out_kind[a:b],
                               out_id[a:b])

    @_jit
    def _nb_limit_rows(out, lo, hi):
        """In place: finite ranges of row ``k`` nearer than ``lo[k]`` read ``lo[k]``, those
        beyond ``hi[k]`` ``inf`` (``np.maximum`` where finite, then ``out[out > hi] = inf``)."""
        for k in range(out.shape[0]):
            a, b = lo[k], hi[k]
            for i in range(out.shape[1]):
                v = out[k, i]
                if math.isfinite(v) and not v > a:    # np.maximum(v, a) is a unless v > a (-0.0 and 0.0: a)
                    v = a
                if v > b:
                    v = np.inf
                out[k, i] = v

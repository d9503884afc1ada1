"""The small linear programs of ORCA, solved for many agents at once (numpy).

Every agent has up to ``M`` half-planes of permitted velocities (van den Berg, Guy, Lin and
Manocha, "Reciprocal n-body collision avoidance", 2011, §5). A half-plane is a directed
line (``points[i, k]``, unit ``directions[i, k]``); the permitted side is on its left, so
``v`` violates it when ``det(direction, point - v) > 0``. Slots with ``valid[i, k]``
false are ignored. For each agent, :func:`solve` finds the velocity nearest its preferred
one inside every half-plane and within its speed disc — the incremental randomised 2-D
linear program of the paper (here in a fixed order: obstacles first, then nearer
neighbours first) — and, where the half-planes leave nothing, the velocity that violates
the agents' half-planes least (the paper's 3-D linear program, §5.3), keeping the first
``n_hard`` half-planes (the static obstacles') satisfied.

Two backends give the same answers, bit for bit (the same formulas in the same order): a
compiled one (numba, the ``fast`` extra, used when installed), which solves one agent at a
time, and a numpy one, whose loops run over the half-plane *slots* (``M`` of them, about
10-20) with each iteration vectorised over every agent that needs it.
``ARENA_ORCA=numpy`` forces the numpy backend.

>>> import numpy as np
>>> pts = np.array([[[0.5, 0.0]]]); dirs = np.array([[[0.0, 1.0]]])   # v_x <= 0.5
>>> v, infeasible = solve(pts, dirs, np.ones((1, 1), bool), np.array([2.0]), np.array([[1.0, 0.0]]), 0)
>>> v.round(12).tolist(), infeasible.tolist()
([[0.5, 0.0]], [False])
"""

from __future__ import annotations

import os

import numpy as np

try:  # numba is optional (the `fast` extra)
    import numba as _nb
    HAVE_NUMBA = True
except ImportError:  # pragma: no cover - exercised only without numba
    _nb = None
    HAVE_NUMBA = False

__all__ = ["solve", "lp2", "EPSILON", "HAVE_NUMBA", "backend"]

EPSILON = 1e-5   # lines this close to parallel are parallel (RVO2's RVO_EPSILON)


def _det(ax, ay, bx, by):
    return ax * by - ay * bx


def _lp1(px, py, dx, dy, valid, i, idx, radius, opt, direction_opt):
    """Optimise on line ``i`` of agents ``idx`` against lines ``0..i-1`` and the disc.

    Returns (ok, result) for those agents; ``ok`` false when the line is infeasible."""
    p_x, p_y, d_x, d_y = px[idx, i], py[idx, i], dx[idx, i], dy[idx, i]
    r = radius[idx]
    dot = p_x * d_x + p_y * d_y
    disc = dot * dot + r * r - (p_x * p_x + p_y * p_y)
    ok = disc >= 0.0
    root = np.sqrt(np.maximum(disc, 0.0))
    t_left, t_right = -dot - root, -dot + root
    if i > 0:
        qx, qy, ex, ey = px[idx, :i], py[idx, :i], dx[idx, :i], dy[idx, :i]
        live = valid[idx, :i]
        denom = _det(d_x[:, None], d_y[:, None], ex, ey)
        numer = _det(ex, ey, p_x[:, None] - qx, p_y[:, None] - qy)
        parallel = np.abs(denom) <= EPSILON
        ok &= ~np.any(live & parallel & (numer < 0.0), axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = numer / denom
        bound = live & ~parallel
        right = bound & (denom >= 0.0)
        left = bound & (denom < 0.0)
        t_right = np.minimum(t_right, np.where(right, t, np.inf).min(axis=1))
        t_left = np.maximum(t_left, np.where(left, t, -np.inf).max(axis=1))
        ok &= t_left <= t_right
    ox, oy = opt[idx, 0], opt[idx, 1]
    if direction_opt:
        t = np.where(ox * d_x + oy * d_y > 0.0, t_right, t_left)
    else:
        t = np.minimum(np.maximum(d_x * (ox - p_x) + d_y * (oy - p_y), t_left), t_right)
    return ok, np.column_stack([p_x + t * d_x, p_y + t * d_y])


def lp2(px, py, dx, dy, valid, radius, opt, direction_opt, agents=None):
    """The 2-D linear program for ``agents`` (indices; default all).

    Returns (result ``(n, 2)``, fail ``(n,)``): ``fail`` is the slot of the first line
    found infeasible (``M`` when none), where the result is the optimum of the lines before it.
    """
    n_all, m = px.shape
    idx_all = np.arange(n_all) if agents is None else np.asarray(agents)
    o = opt[idx_all]
    r = radius[idx_all]
    if direction_opt:
        result = o * r[:, None]
    else:
        norm = np.sqrt((o * o).sum(axis=1))
        outside = norm > r
        scale = np.where(outside, r / np.where(norm > 0.0, norm, 1.0), 1.0)
        result = o * scale[:, None]
    fail = np.full(len(idx_all), m, dtype=np.int64)
    active = np.ones(len(idx_all), dtype=bool)
    full_opt = opt
    for i in range(m):
        sub_p_x, sub_p_y = px[idx_all, i], py[idx_all, i]
        viol = active & valid[idx_all, i] & (
            _det(dx[idx_all, i], dy[idx_all, i], sub_p_x - result[:, 0], sub_p_y - result[:, 1]) > 0.0)
        if not viol.any():
            continue
        rows = np.nonzero(viol)[0]
        ok, res = _lp1(px, py, dx, dy, valid, i, idx_all[rows], radius, full_opt, direction_opt)
        result[rows[ok]] = res[ok]
        bad = rows[~ok]
        fail[bad] = i
        active[bad] = False
    return result, fail


def _lp3(px, py, dx, dy, valid, n_hard, begin, radius, result, agents):
    """The 3-D fallback for ``agents`` whose 2-D program failed at slot ``begin``: the
    velocity minimising the largest violation of the soft lines (slots ``n_hard`` on)."""
    distance = np.zeros(len(agents))
    m = px.shape[1]
    result = result.copy()
    for i in range(int(begin.min()), m):
        a = agents
        v = valid[a, i] & (i >= begin) & (
            _det(dx[a, i], dy[a, i], px[a, i] - result[:, 0], py[a, i] - result[:, 1]) > distance)
        if not v.any():
            continue
        rows = np.nonzero(v)[0]
        sel = a[rows]
        # projected lines: the hard ones, then for each soft line j before i the line where
        # the violations of i and j are equal
        n_proj = n_hard + max(0, i - n_hard)
        qx = np.zeros((len(sel), n_proj)); qy = np.zeros_like(qx)
        ex = np.zeros_like(qx); ey = np.zeros_like(qx)
        ok = np.zeros((len(sel), n_proj), dtype=bool)
        qx[:, :n_hard], qy[:, :n_hard] = px[sel, :n_hard], py[sel, :n_hard]
        ex[:, :n_hard], ey[:, :n_hard] = dx[sel, :n_hard], dy[sel, :n_hard]
        ok[:, :n_hard] = valid[sel, :n_hard]
        if i > n_hard:
            pix, piy, dix, diy = px[sel, i:i + 1], py[sel, i:i + 1], dx[sel, i:i + 1], dy[sel, i:i + 1]
            pjx, pjy, djx, djy = px[sel, n_hard:i], py[sel, n_hard:i], dx[sel, n_hard:i], dy[sel, n_hard:i]
            det_ij = _det(dix, diy, djx, djy)
            parallel = np.abs(det_ij) <= EPSILON
            same = parallel & (dix * djx + diy * djy > 0.0)
            with np.errstate(divide="ignore", invalid="ignore"):
                s = _det(djx, djy, pix - pjx, piy - pjy) / det_ij
            lx = np.where(parallel, 0.5 * (pix + pjx), pix + s * dix)
            ly = np.where(parallel, 0.5 * (piy + pjy), piy + s * diy)
            nx, ny = djx - dix, djy - diy
            norm = np.sqrt(nx * nx + ny * ny)
            good = valid[sel, n_hard:i] & ~same & (norm > 0.0)
            norm = np.where(norm > 0.0, norm, 1.0)
            qx[:, n_hard:], qy[:, n_hard:] = lx, ly
            ex[:, n_hard:], ey[:, n_hard:] = nx / norm, ny / norm
            ok[:, n_hard:] = good
        qx = np.nan_to_num(qx); qy = np.nan_to_num(qy)
        opt = np.column_stack([-dy[sel, i], dx[sel, i]])
        rows_local = np.arange(len(sel))
        new, fail = lp2(qx, qy, ex, ey, ok, radius[sel], opt, True, rows_local)
        keep = fail < n_proj   # failed only by rounding: keep the previous result
        new[keep] = result[rows][keep]
        result[rows] = new
        distance[rows] = _det(dx[sel, i], dy[sel, i], px[sel, i] - new[:, 0], py[sel, i] - new[:, 1])
    return result


# --------------------------------------------------------------------------------------------
# compiled backend: one agent at a time, each operation as the numpy backend does it
# --------------------------------------------------------------------------------------------

if HAVE_NUMBA:
    _jit = _nb.njit(cache=True, nogil=True)

    @_jit
    def _nb_lp1(px, py, dx, dy, valid, a, i, r, ox, oy, direction_opt, out):
        p_x, p_y, d_x, d_y = px[a, i], py[a, i], dx[a, i], dy[a, i]
        dot = p_x * d_x + p_y * d_y
        disc = dot * dot + r * r - (p_x * p_x + p_y * p_y)
        if disc < 0.0:
            return False
        root = np.sqrt(disc)
        t_left = -dot - root
        t_right = -dot + root
        for j in range(i):
            if not valid[a, j]:
                continue
            ex, ey = dx[a, j], dy[a, j]
            denom = d_x * ey - d_y * ex
            numer = ex * (p_y - py[a, j]) - ey * (p_x - px[a, j])
            if abs(denom) <= EPSILON:
                if numer < 0.0:
                    return False
                continue
            t = numer / denom
            if denom >= 0.0:
                t_right = min(t_right, t)
            else:
                t_left = max(t_left, t)
        if not t_left <= t_right:
            return False
        if direction_opt:
            t = t_right if ox * d_x + oy * d_y > 0.0 else t_left
        else:
            t = min(max(d_x * (ox - p_x) + d_y * (oy - p_y), t_left), t_right)
        out[0] = p_x + t * d_x
        out[1] = p_y + t * d_y
        return True

    @_jit
    def _nb_lp2(px, py, dx, dy, valid, a, m, r, ox, oy, direction_opt, out):
        """The 2-D program of agent ``a`` over slots ``0..m-1``; ``out`` its result; returns
        the failing slot (``m``: none)."""
        if direction_opt:
            out[0] = ox * r
            out[1] = oy * r
        else:
            norm = np.sqrt(ox * ox + oy * oy)
            scale = r / (norm if norm > 0.0 else 1.0) if norm > r else 1.0
            out[0] = ox * scale
            out[1] = oy * scale
        tmp = np.empty(2)
        for i in range(m):
            if not valid[a, i]:
                continue
            if dx[a, i] * (py[a, i] - out[1]) - dy[a, i] * (px[a, i] - out[0]) > 0.0:
                if not _nb_lp1(px, py, dx, dy, valid, a, i, r, ox, oy, direction_opt, tmp):
                    return i
                out[0] = tmp[0]
                out[1] = tmp[1]
        return m

    @_jit
    def _nb_lp3(px, py, dx, dy, valid, a, n_hard, begin, r, out):
        m = px.shape[1]
        distance = 0.0
        qx = np.zeros((1, m)); qy = np.zeros((1, m)); ex = np.zeros((1, m)); ey = np.zeros((1, m))
        ok = np.zeros((1, m), dtype=np.bool_)
        new = np.empty(2)
        for i in range(begin, m):
            if not valid[a, i]:
                continue
            pix, piy, dix, diy = px[a, i], py[a, i], dx[a, i], dy[a, i]
            if not dix * (piy - out[1]) - diy * (pix - out[0]) > distance:
                continue
            n_proj = n_hard + max(0, i - n_hard)
            for k in range(n_hard):
                qx[0, k], qy[0, k], ex[0, k], ey[0, k], ok[0, k] = px[a, k], py[a, k], dx[a, k], dy[a, k], valid[a, k]
            for j in range(n_hard, i):
                k = j
                pjx, pjy, djx, djy = px[a, j], py[a, j], dx[a, j], dy[a, j]
                det_ij = dix * djy - diy * djx
                parallel = abs(det_ij) <= EPSILON
                same = parallel and dix * djx + diy * djy > 0.0
                if parallel:
                    lx = 0.5 * (pix + pjx)
                    ly = 0.5 * (piy + pjy)
                else:
                    s = (djx * (piy - pjy) - djy * (pix - pjx)) / det_ij
                    lx = pix + s * dix
                    ly = piy + s * diy
                nx, ny = djx - dix, djy - diy
                norm = np.sqrt(nx * nx + ny * ny)
                ok[0, k] = valid[a, j] and not same and norm > 0.0
                if norm <= 0.0:
                    norm = 1.0
                qx[0, k], qy[0, k], ex[0, k], ey[0, k] = lx, ly, nx / norm, ny / norm
            fail = _nb_lp2(qx, qy, ex, ey, ok, 0, n_proj, r, -diy, dix, True, new)
            if fail < n_proj:   # failed only by rounding: keep the previous result
                new[0] = out[0]
                new[1] = out[1]
            out[0] = new[0]
            out[1] = new[1]
            distance = dix * (piy - new[1]) - diy * (pix - new[0])

    @_jit
    def _nb_solve(px, py, dx, dy, valid, radius, opt, n_hard):
        n, m = px.shape
        result = np.empty((n, 2))
        infeasible = np.zeros(n, dtype=np.bool_)
        out = np.empty(2)
        for a in range(n):
            fail = _nb_lp2(px, py, dx, dy, valid, a, m, radius[a], opt[a, 0], opt[a, 1], False, out)
            if fail < m:
                infeasible[a] = True
                _nb_lp3(px, py, dx, dy, valid, a, n_hard, fail, radius[a], out)
            result[a, 0] = out[0]
            result[a, 1] = out[1]
        return result, infeasible


def backend() -> str:
    """The backend :func:`solve` uses: ``"numba"`` when installed, unless ``ARENA_ORCA=numpy``."""
    choice = os.environ.get("ARENA_ORCA", "numba" if HAVE_NUMBA else "numpy")
    if choice not in ("numba", "numpy"):
        raise ValueError(f"ARENA_ORCA must be 'numba' or 'numpy', not {choice!r}")
    if choice == "numba" and not HAVE_NUMBA:
        raise ValueError("ARENA_ORCA=numba needs numba (pip install 'arena-robotics[fast]')")
    return choice


def solve(points: np.ndarray, directions: np.ndarray, valid: np.ndarray, max_speed: np.ndarray,
          preferred: np.ndarray, n_hard: int) -> tuple[np.ndarray, np.ndarray]:
    """Each agent's new velocity (``(N, 2)``) under its half-planes, and which agents'
    half-planes left no velocity (``(N,)`` bool: their velocity is the 3-D fallback's).

    Args:
        points, directions: ``(N, M, 2)`` the half-planes' lines (directions of unit length).
        valid: ``(N, M)`` which slots hold a half-plane.
        max_speed: ``(N,)`` the radius of each agent's velocity disc.
        preferred: ``(N, 2)`` the velocity each agent would like.
        n_hard: the first ``n_hard`` slots are hard (static obstacles): never relaxed.
    """
    px, py = np.ascontiguousarray(points[..., 0]), np.ascontiguousarray(points[..., 1])
    dx, dy = np.ascontiguousarray(directions[..., 0]), np.ascontiguousarray(directions[..., 1])
    radius = np.ascontiguousarray(max_speed, dtype=np.float64)
    opt = np.ascontiguousarray(preferred, dtype=np.float64)
    valid = np.ascontiguousarray(valid, dtype=np.bool_)
    if px.shape[0] and backend() == "numba":
        return _nb_solve(px, py, dx, dy, valid, radius, opt, n_hard)
    result, fail = lp2(px, py, dx, dy, valid, radius, opt, False)
    infeasible = fail < px.shape[1]
    failed = np.nonzero(infeasible)[0]
    if len(failed):
        result[failed] = _lp3(px, py, dx, dy, valid, n_hard, fail[failed], radius, result[failed], failed)
    return result, infeasible

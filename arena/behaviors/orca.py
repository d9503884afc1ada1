"""``orca`` (and ``rvo``): reciprocal collision avoidance toward a goal, for crowds.

Optimal Reciprocal Collision Avoidance (van den Berg, Guy, Lin and Manocha, "Reciprocal
n-body collision avoidance", Robotics Research, 2011). Every agent, every ``1/rate``
seconds: its preferred velocity points at its goal at ``pref_speed``; each neighbour within
``neighbor_dist`` (the nearest ``max_neighbors``) gives a half-plane of velocities that
avoid it for ``time_horizon`` seconds, the agent taking half the avoidance when the
neighbour is an ORCA agent too and all of it otherwise (robots, other moving obstacles);
each static wall or circle near enough gives a hard half-plane that keeps the agent's disc
off it for ``time_horizon_obst`` seconds (the side of the wall's nearest point: a
conservative form of the paper's obstacle cones). The new velocity is the one nearest the
preferred velocity in every half-plane and within ``speed`` (:mod:`arena.behaviors.lp`).

Agents overlap only when the half-planes leave no velocity (the 3-D fallback then
minimises the overlap), e.g. when something non-reciprocal pushes into a crowd. The agent's
radius is its shape's bounding radius (an obstacle's about its centre; a robot's).

``{type: orca, goal: [x, y], speed: 1.5, pref_speed: 1.0, radius: null, neighbor_dist: 4,
max_neighbors: 10, time_horizon: 2, time_horizon_obst: 1, perturb: 0.1, rate: 20}``
(``speed`` is the top speed, above the preferred one, so an agent can hurry out of the
way); ``rvo`` is the same behaviour under the name IR-SIM's users know.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ..config.behavior import behavior_fields
from ..config.registry import BEHAVIORS
from ..config.schema import Field, Mapping, Number, Vec
from .base import Behavior, MotionView
from .lp import HAVE_NUMBA, backend, solve

if HAVE_NUMBA:
    import numba as _nb

__all__ = ["ORCA", "RVO", "orca_step", "neighbors", "agent_lines", "obstacle_lines"]

SCHEMA = Mapping({
    **behavior_fields(20.0, speed=1.5),
    "goal": Field(Vec(2), None, "[x, y] m: where it heads (none: it stays, avoiding others)"),
    "pref_speed": Field(Number(gt=0, le="100 m/s"), 1.0, "[m/s] preferred speed (at most speed)"),
    "radius": Field(Number(ge="1 mm", le="100 m"), None, "[m] radius it keeps clear; default its bounding radius"),
    "neighbor_dist": Field(Number(gt=0, le="1 km"), 4.0, "[m] neighbours nearer than this are avoided"),
    "max_neighbors": Field(Number(integer=True, ge=1, le=64), 10, "at most this many, the nearest"),
    "time_horizon": Field(Number(ge="1 ms", le="1 h"), 2.0, "[s] collisions with others this far ahead are avoided"),
    "time_horizon_obst": Field(Number(ge="1 ms", le="1 h"), 1.0, "[s] the same for static walls"),
    "tolerance": Field(Number(ge="0.1 mm", le="1 km"), 0.05, "[m] at its goal when this near"),
    "perturb": Field(Number(ge=0, le="100 m/s"), 0.1, "[m/s] a random nudge of the preferred velocity (breaks symmetric deadlocks)"),
}, name="orca behavior")


def neighbors(pos: np.ndarray, others: np.ndarray, self_index: np.ndarray, max_neighbors: int,
              neighbor_dist: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The nearest ``max_neighbors`` of each agent among ``others`` within its
    ``neighbor_dist``, nearest first, ties to the lower index: (indices ``(N, K)``, valid
    ``(N, K)``). ``self_index[i]`` is agent ``i``'s own row in ``others`` (-1 if none),
    never its neighbour.

    >>> import numpy as np
    >>> pts = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 2.0], [5.0, 5.0]])
    >>> idx, ok = neighbors(pts, pts, np.arange(4), 2, np.full(4, 3.0))
    >>> idx[0].tolist(), ok[0].tolist(), ok[3].tolist()
    ([1, 2], [True, True], [False, False])
    """
    n, m = len(pos), len(others)
    k = min(max_neighbors, max(m - 1, 0)) if m else 0
    if n == 0 or k == 0:
        return np.zeros((n, k), dtype=np.int64), np.zeros((n, k), dtype=bool)
    pos = np.ascontiguousarray(pos, dtype=np.float64)
    others = np.ascontiguousarray(others, dtype=np.float64)
    self_index = np.ascontiguousarray(self_index, dtype=np.int64)
    limit = np.ascontiguousarray(neighbor_dist, dtype=np.float64) ** 2
    if backend() == "numba":
        return _nb_neighbors(pos, others, self_index, k, limit)
    dx = others[None, :, 0] - pos[:, 0, None]
    dy = others[None, :, 1] - pos[:, 1, None]
    d2 = dx * dx + dy * dy
    rows = np.arange(n)
    mine = self_index >= 0
    d2[rows[mine], self_index[mine]] = np.inf
    idx = np.argsort(d2, axis=1, kind="stable")[:, :k]
    near = np.take_along_axis(d2, idx, axis=1)
    return idx, near < limit[:, None]


if HAVE_NUMBA:
    @_nb.njit(cache=True, nogil=True)
    def _nb_neighbors(pos, others, self_index, k, limit):
        n, m = pos.shape[0], others.shape[0]
        idx = np.zeros((n, k), dtype=np.int64)
        best = np.full((n, k), np.inf)
        for i in range(n):
            x, y = pos[i, 0], pos[i, 1]
            count = 0
            for j in range(m):
                if j == self_index[i]:
                    continue
                ddx = others[j, 0] - x
                ddy = others[j, 1] - y
                d2 = ddx * ddx + ddy * ddy
                if count == k and not d2 < best[i, k - 1]:
                    continue
                slot = count if count < k else k - 1
                while slot > 0 and d2 < best[i, slot - 1]:   # after equal ones: ties to the lower index
                    best[i, slot] = best[i, slot - 1]
                    idx[i, slot] = idx[i, slot - 1]
                    slot -= 1
                best[i, slot] = d2
                idx[i, slot] = j
                if count < k:
                    count += 1
        valid = best < limit.reshape(-1, 1)
        return idx, valid


def agent_lines(pos, vel, radius, npos, nvel, nradius, share, time_horizon, period):
    """ORCA half-planes ``(points, directions)``, each ``(N, K, 2)``, of agents at ``pos``
    (velocity ``vel``, ``radius``) against neighbours ``npos``/``nvel``/``nradius`` (each
    ``(N, K, ...)``); ``share`` ``(N, K)`` is the part of the avoidance the agent takes
    (½ with another ORCA agent, 1 otherwise); ``period``: the time to the next decision,
    the horizon for agents already overlapping (paper §4: the cut-off of an overlap)."""
    rp = npos - pos[:, None, :]
    rv = vel[:, None, :] - nvel
    dist_sq = (rp * rp).sum(axis=2)
    cr = radius[:, None] + nradius
    cr_sq = cr * cr
    inv_tau = 1.0 / time_horizon[:, None]
    rpx, rpy = rp[..., 0], rp[..., 1]
    # not overlapping: project on the cut-off circle or on a leg of the truncated cone
    wx, wy = rv[..., 0] - inv_tau * rpx, rv[..., 1] - inv_tau * rpy
    w_sq = wx * wx + wy * wy
    dot1 = wx * rpx + wy * rpy
    cutoff = (dot1 < 0.0) & (dot1 * dot1 > cr_sq * w_sq)
    w_len = np.sqrt(w_sq)
    safe_w = np.where(w_len > 0.0, w_len, 1.0)
    uwx, uwy = wx / safe_w, wy / safe_w
    leg = np.sqrt(np.maximum(dist_sq - cr_sq, 0.0))
    safe_d2 = np.where(dist_sq > 0.0, dist_sq, 1.0)
    left = rpx * wy - rpy * wx > 0.0
    lx = np.where(left, rpx * leg - rpy * cr, -(rpx * leg + rpy * cr)) / safe_d2
    ly = np.where(left, rpx * cr + rpy * leg, -(-rpx * cr + rpy * leg)) / safe_d2
    dot2 = rv[..., 0] * lx + rv[..., 1] * ly
    # overlapping now: project on the cut-off circle of the decision period
    inv_dt = 1.0 / period
    w2x, w2y = rv[..., 0] - inv_dt * rpx, rv[..., 1] - inv_dt * rpy
    w2_len = np.sqrt(w2x * w2x + w2y * w2y)
    safe_w2 = np.where(w2_len > 0.0, w2_len, 1.0)
    u2x, u2y = w2x / safe_w2, w2y / safe_w2
    overlap = dist_sq <= cr_sq
    dir_x = np.where(overlap, u2y, np.where(cutoff, uwy, lx))
    dir_y = np.where(overlap, -u2x, np.where(cutoff, -uwx, ly))
    ux = np.where(overlap, (cr * inv_dt - w2_len) * u2x,
                  np.where(cutoff, (cr * inv_tau - w_len) * uwx, dot2 * lx - rv[..., 0]))
    uy = np.where(overlap, (cr * inv_dt - w2_len) * u2y,
                  np.where(cutoff, (cr * inv_tau - w_len) * uwy, dot2 * ly - rv[..., 1]))
    points = np.stack([vel[:, None, 0] + share * ux, vel[:, None, 1] + share * uy], axis=2)
    return points, np.stack([dir_x, dir_y], axis=2)


def obstacle_lines(pos, radius, max_speed, time_horizon_obst, segments, circles, max_lines=6):
    """Hard half-planes ``(points, directions, valid)`` (``(N, L, ...)``) keeping each agent's
    disc off the static segments and circles for ``time_horizon_obst`` seconds.

    For the nearest point ``c`` of a wall at distance ``d`` along the unit normal ``n``
    (from the wall to the agent), the wall lies beyond the line through ``c`` across ``n``;
    the agent stays on its side while ``v · n >= (r - d) / τ``. Only walls within reach
    (``τ · max_speed + r``) count, the nearest ``max_lines``."""
    n = len(pos)
    cand_x, cand_y = [], []
    if len(segments):
        ax, ay = segments[:, 0][None, :], segments[:, 1][None, :]
        ex, ey = (segments[:, 2] - segments[:, 0])[None, :], (segments[:, 3] - segments[:, 1])[None, :]
        len_sq = ex * ex + ey * ey
        px, py = pos[:, 0:1], pos[:, 1:2]
        s = np.clip(((px - ax) * ex + (py - ay) * ey) / np.where(len_sq > 0.0, len_sq, 1.0), 0.0, 1.0)
        cand_x.append(ax + s * ex)
        cand_y.append(ay + s * ey)
    if len(circles):
        cx, cy, cr = circles[:, 0][None, :], circles[:, 1][None, :], circles[:, 2][None, :]
        vx, vy = pos[:, 0:1] - cx, pos[:, 1:2] - cy
        norm = np.sqrt(vx * vx + vy * vy)
        norm = np.where(norm > 0.0, norm, 1.0)
        cand_x.append(cx + cr * vx / norm)
        cand_y.append(cy + cr * vy / norm)
    if not cand_x:
        empty = np.zeros((n, 0, 2))
        return empty, empty.copy(), np.zeros((n, 0), dtype=bool)
    qx, qy = np.hstack(cand_x), np.hstack(cand_y)
    nx, ny = pos[:, 0:1] - qx, pos[:, 1:2] - qy
    d = np.sqrt(nx * nx + ny * ny)
    reach = (time_horizon_obst * max_speed + radius)[:, None]
    k = min(max_lines, qx.shape[1])
    idx = np.argsort(d, axis=1, kind="stable")[:, :k]
    d = np.take_along_axis(d, idx, axis=1)
    nx, ny = np.take_along_axis(nx, idx, axis=1), np.take_along_axis(ny, idx, axis=1)
    valid = (d < reach) & (d > 0.0)
    safe = np.where(d > 0.0, d, 1.0)
    ux, uy = nx / safe, ny / safe
    b = (radius[:, None] - d) / time_horizon_obst[:, None]
    points = np.stack([b * ux, b * uy], axis=2)
    directions = np.stack([uy, -ux], axis=2)
    return points, directions, valid


def orca_step(pos: np.ndarray, vel: np.ndarray, pref: np.ndarray, radius: np.ndarray, max_speed: np.ndarray, *,
              period: float, time_horizon: np.ndarray, time_horizon_obst: np.ndarray,
              neighbor_dist: np.ndarray, max_neighbors: int,
              others_pos: np.ndarray | None = None, others_vel: np.ndarray | None = None,
              others_radius: np.ndarray | None = None,
              segments: np.ndarray | None = None, circles: np.ndarray | None = None) -> np.ndarray:
    """New velocities ``(N, 2)`` for ``N`` ORCA agents (the reciprocal ones) among
    non-reciprocal ``others`` (which keep their velocity) and static walls.

    >>> import numpy as np
    >>> pos = np.array([[-1.0, 0.0], [1.0, 0.0]]); pref = np.array([[1.0, 0.0], [-1.0, 0.0]])
    >>> v = orca_step(pos, pref.copy(), pref, np.full(2, 0.4), np.full(2, 1.0), period=0.1,
    ...               time_horizon=np.full(2, 2.0), time_horizon_obst=np.full(2, 1.0),
    ...               neighbor_dist=np.full(2, 5.0), max_neighbors=4)
    >>> bool(abs(v[0, 1]) > 0.1), bool(np.allclose(v[0], -v[1]))   # head-on: both swerve, symmetrically
    (True, True)
    """
    n = len(pos)
    if n == 0:
        return np.zeros((0, 2))
    z2, z1 = np.zeros((0, 2)), np.zeros(0)
    opos = z2 if others_pos is None else others_pos
    ovel = z2 if others_vel is None else others_vel
    orad = z1 if others_radius is None else others_radius
    all_pos = np.vstack([pos, opos])
    all_vel = np.vstack([vel, ovel])
    all_rad = np.concatenate([radius, orad])
    idx, valid = neighbors(pos, all_pos, np.arange(n), max_neighbors, neighbor_dist)
    share = np.where(idx < n, 0.5, 1.0)
    o_pts, o_dirs, o_valid = obstacle_lines(pos, radius, max_speed, time_horizon_obst,
                                            np.zeros((0, 4)) if segments is None else segments,
                                            np.zeros((0, 3)) if circles is None else circles)
    a_pts, a_dirs = agent_lines(pos, vel, radius, all_pos[idx], all_vel[idx], all_rad[idx], share,
                                np.asarray(time_horizon, dtype=np.float64), period)
    points = np.concatenate([o_pts, a_pts], axis=1)
    directions = np.concatenate([o_dirs, a_dirs], axis=1)
    ok = np.concatenate([o_valid, valid], axis=1)
    return solve(points, directions, ok, max_speed, pref, o_pts.shape[1])[0]


@BEHAVIORS.register("orca", SCHEMA)
class ORCA(Behavior):
    """An ORCA agent heading for ``goal``; every ORCA (and ``rvo``) agent decides together."""

    group = "orca"

    def __init__(self, params, agent, rng) -> None:
        super().__init__(params, agent, rng)
        self.goal = params.get("goal")
        self.pref_speed = min(float(params.get("pref_speed", 1.0)), self.speed)
        self.radius = float(params.get("radius") or agent.radius)
        self.perturb = float(params.get("perturb", 0.1))
        self.arrived = False

    @classmethod
    def _group(cls, members: Sequence["ORCA"]) -> dict:
        """The group's constant arrays (its members are fixed for the run), made once."""
        first = members[0]
        cached = getattr(first, "_arrays", None)
        if cached is not None and cached["n"] == len(members):
            return cached

        def column(key: str, default: float) -> np.ndarray:
            return np.array([float(m.params.get(key, default)) for m in members])
        cached = {
            "n": len(members),
            "slots": np.array([m.agent.slot for m in members], dtype=np.int64),
            "goals": np.array([m.goal if m.goal is not None else (0.0, 0.0) for m in members], dtype=np.float64),
            "has_goal": np.array([m.goal is not None for m in members]),
            "pref_speed": np.array([m.pref_speed for m in members]),
            "perturb": np.array([m.perturb for m in members]),
            "radius": np.array([m.radius for m in members]),
            "speed": np.array([m.speed for m in members]),
            "tolerance": column("tolerance", 0.05),
            "time_horizon": column("time_horizon", 2.0),
            "time_horizon_obst": column("time_horizon_obst", 1.0),
            "neighbor_dist": column("neighbor_dist", 4.0),
            "max_neighbors": max(int(m.params.get("max_neighbors", 10)) for m in members),
        }
        first._arrays = cached
        return cached

    @staticmethod
    def preferred(group: dict, pos: np.ndarray, period: float, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """Each agent's preferred velocity, toward its goal at ``pref_speed`` (slowing to
        arrive on it), nudged at random by up to ``perturb`` while on the way: perfectly
        symmetric crowds (a circle swap) would otherwise stop in a ring, each agent's
        half-planes mirroring its neighbours'. Also which agents are at their goals."""
        d = group["goals"] - pos
        dist = np.hypot(d[:, 0], d[:, 1])
        arrived = group["has_goal"] & (dist <= group["tolerance"])
        safe = np.where(dist > 0.0, dist, 1.0)
        v = np.where(group["has_goal"] & (dist > 0.0), np.minimum(group["pref_speed"], dist / period), 0.0)
        pref = d / safe[:, None] * v[:, None]
        n = len(pos)
        angle, size = rng.uniform(0.0, 2.0 * np.pi, n), rng.uniform(size=n)   # drawn for all: a fixed stream
        nudge = np.where(group["has_goal"] & ~arrived, group["perturb"] * size, 0.0)
        pref[:, 0] += nudge * np.cos(angle)
        pref[:, 1] += nudge * np.sin(angle)
        return pref, arrived

    @classmethod
    def decide_all(cls, members: Sequence["ORCA"], view: MotionView) -> None:
        """Every ORCA agent's velocity in one pass (the random nudges from the first
        member's stream, for the whole group)."""
        group = cls._group(members)
        slots = group["slots"]
        pos, vel = view.positions[slots], view.velocities[slots]
        first = members[0]
        # everything else that moves: the other agents (not of this group) and the robots
        # that are no agent (an agent robot is among the agents already)
        mine = np.zeros(len(view.positions), dtype=bool)
        mine[slots] = True
        agent_robots = set(view.agent_robot[view.agent_robot >= 0].tolist())
        robot_rows = [i for i in range(len(view.robot_names)) if i not in agent_robots]
        others_pos = np.vstack([view.positions[~mine], view.robot_positions[robot_rows]])
        others_vel = np.vstack([view.velocities[~mine], view.robot_velocities[robot_rows]])
        others_rad = np.concatenate([view.radii[~mine], view.robot_radii[robot_rows]])
        pref, arrived = cls.preferred(group, pos, first.period, first.rng)
        new = orca_step(pos, vel, pref, group["radius"], group["speed"], period=first.period,
                        time_horizon=group["time_horizon"], time_horizon_obst=group["time_horizon_obst"],
                        neighbor_dist=group["neighbor_dist"], max_neighbors=group["max_neighbors"],
                        others_pos=others_pos, others_vel=others_vel, others_radius=others_rad,
                        segments=view.segments, circles=view.circles)
        for m, (vx, vy), done in zip(members, new.tolist(), arrived.tolist()):
            m.velocity = (vx, vy)
            m.arrived = done


@BEHAVIORS.register("rvo", SCHEMA)
class RVO(ORCA):
    """``rvo``: the same reciprocal avoidance as ``orca`` (one crowd with it)."""

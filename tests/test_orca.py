"""ORCA (arena/behaviors/orca.py, lp.py) against its definition and a published scenario.

van den Berg, Guy, Lin and Manocha, "Reciprocal n-body collision avoidance" (2011): when
two agents each pick a velocity in their ORCA half-plane for the other, they do not collide
within the time horizon (§4, the reciprocal guarantee) — the defining property, tested on
random crowds. The 2-D program is checked against brute force, the two backends against
each other bit for bit, and the circle swap (their Fig. 1 scenario, agents crossing to the
antipodes) through the simulation: it completes and no two agents' bodies ever overlap.
"""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import arena
from arena.behaviors import lp
from arena.behaviors.orca import agent_lines, neighbors, obstacle_lines, orca_step


def spread(rng: np.random.Generator, n: int, size: float, radius: float) -> np.ndarray:
    """``n`` non-overlapping centres in a square (rejection sampling)."""
    pts: list[np.ndarray] = []
    while len(pts) < n:
        p = rng.uniform(0.0, size, 2)
        if all(np.hypot(*(p - q)) > 2 * radius + 1e-3 for q in pts):
            pts.append(p)
    return np.array(pts)


@given(st.integers(0, 10**6), st.integers(2, 14), st.floats(0.5, 4.0))
@settings(max_examples=60, deadline=None)
def test_feasible_half_planes_keep_every_pair_apart_for_the_horizon(seed, n, tau):
    rng = np.random.default_rng(seed)
    radius = 0.2
    pos = spread(rng, n, 3.0, radius)
    vel = rng.uniform(-1, 1, (n, 2))
    pref = rng.uniform(-1.5, 1.5, (n, 2))
    idx, valid = neighbors(pos, pos, np.arange(n), 32, np.full(n, 100.0))
    rad = np.full(n, radius)
    pts, dirs = agent_lines(pos, vel, rad, pos[idx], vel[idx], rad[idx], np.full(idx.shape, 0.5),
                            np.full(n, tau), 0.1)
    new, infeasible = lp.solve(pts, dirs, valid, np.full(n, 2.0), pref, 0)
    for i in range(n):
        for j in range(i + 1, n):
            if infeasible[i] or infeasible[j]:
                continue   # the 3-D fallback: no guarantee (the paper's dense case)
            rp, rv = pos[j] - pos[i], new[j] - new[i]
            a = rv @ rv
            t = 0.0 if a == 0.0 else min(max(-(rp @ rv) / a, 0.0), tau)
            assert np.hypot(*(rp + t * rv)) >= 2 * radius - 1e-9


@given(st.integers(0, 10**6), st.integers(1, 6))
@settings(max_examples=80, deadline=None)
def test_the_2d_program_finds_the_nearest_permitted_velocity(seed, m):
    rng = np.random.default_rng(seed)
    angles = rng.uniform(0, 2 * math.pi, m)
    dirs = np.column_stack([np.cos(angles), np.sin(angles)])[None]
    pts = rng.uniform(-1, 1, (1, m, 2))
    opt = rng.uniform(-2, 2, (1, 2))
    speed = 1.5
    v, infeasible = lp.solve(pts, dirs, np.ones((1, m), bool), np.array([speed]), opt, 0)
    g = np.linspace(-speed, speed, 401)
    grid = np.stack(np.meshgrid(g, g), axis=-1).reshape(-1, 2)
    ok = (grid ** 2).sum(axis=1) <= speed ** 2
    for k in range(m):
        d, p = dirs[0, k], pts[0, k]
        ok &= d[0] * (p[1] - grid[:, 1]) - d[1] * (p[0] - grid[:, 0]) <= 0.0
    if not ok.any():
        return   # (nearly) empty: the fallback's answer, not the program's
    assert not infeasible[0]
    best = np.min(np.hypot(*(grid[ok] - opt[0]).T))
    assert np.hypot(*(v[0] - opt[0])) <= best + 1e-9
    for k in range(m):   # and it is permitted
        d, p = dirs[0, k], pts[0, k]
        assert d[0] * (p[1] - v[0, 1]) - d[1] * (p[0] - v[0, 0]) <= 1e-9


@pytest.mark.skipif(not lp.HAVE_NUMBA, reason="the compiled backend needs numba")
def test_compiled_and_numpy_backends_agree_bit_for_bit(monkeypatch):
    rng = np.random.default_rng(7)
    for trial in range(80):
        n = int(rng.integers(1, 50))
        pos = np.round(rng.uniform(0, 4, (n, 2)), 1)   # rounded: ties between neighbours too
        vel, pref = rng.uniform(-1, 1, (n, 2)), rng.uniform(-1.5, 1.5, (n, 2))
        rad, speed = rng.uniform(0.1, 0.3, n), rng.uniform(0.5, 2, n)
        segments = rng.uniform(0, 4, (int(rng.integers(0, 5)), 4))
        circles = np.column_stack([rng.uniform(0, 4, (2, 2)), [0.2, 0.3]])
        kw = dict(period=0.1, time_horizon=np.full(n, 2.0), time_horizon_obst=np.full(n, 1.0),
                  neighbor_dist=np.full(n, 2.0), max_neighbors=int(rng.integers(1, 12)),
                  segments=segments, circles=circles)
        out = {}
        for backend in ("numpy", "numba"):
            monkeypatch.setenv("ARENA_ORCA", backend)
            out[backend] = orca_step(pos, vel, pref, rad, speed, **kw)
        assert np.array_equal(out["numpy"], out["numba"]), trial


def test_a_wall_is_a_hard_half_plane():
    """An agent heading straight at a wall at full speed slows to reach it no sooner than
    the obstacle horizon allows, and never inside it."""
    pos = np.array([[1.0, 1.0]])
    segment = np.array([[2.0, 0.0, 2.0, 2.0]])
    p, d, ok = obstacle_lines(pos, np.array([0.2]), np.array([1.0]), np.array([1.0]), segment, np.zeros((0, 3)))
    assert ok.all()
    v = orca_step(pos, np.zeros((1, 2)), np.array([[1.0, 0.0]]), np.array([0.2]), np.array([1.0]), period=0.1,
                  time_horizon=np.array([2.0]), time_horizon_obst=np.array([1.0]), neighbor_dist=np.array([4.0]),
                  max_neighbors=4, segments=segment)
    assert v[0, 0] == pytest.approx((1.0 - 0.2) / 1.0)   # (d - r) / tau_obst: at the wall in 1 s


# the circle swap, through the simulation -----------------------------------------------------------

def circle_swap(n: int, ring: float, radius: float, margin: float, seed: int) -> arena.Simulation:
    c = ring + 1.0
    obstacles = []
    for i in range(n):
        a = 2 * math.pi * i / n
        obstacles.append({"type": "circle", "center": [c + ring * math.cos(a), c + ring * math.sin(a)],
                          "radius": radius, "behavior": {"type": "orca", "radius": radius + margin,
                                                         "goal": [c - ring * math.cos(a), c - ring * math.sin(a)]}})
    return arena.Simulation({"max_time": 60, "world": {"size": [2 * c, 2 * c], "obstacles": obstacles}}, seed=seed)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_circle_swap_of_20_agents_completes_without_overlap(seed):
    """Twenty discs of radius 0.25 on a circle of radius 4 cross to the opposite points
    (avoiding with a 2 cm margin): all arrive, and no two bodies ever overlap."""
    sim = circle_swap(20, 4.0, 0.25, 0.02, seed)
    goals = np.array([b.params["goal"] for b in sim.movers.behaviors])
    closest = np.inf
    while sim.t < 40.0:
        sim.step()
        p = np.array([tuple(m.body.position) for m in sim.world.moving])
        d = np.hypot(*(p[:, None] - p[None]).transpose(2, 0, 1)) + np.eye(len(p)) * 1e9
        closest = min(closest, d.min())
        if np.all(np.hypot(*(p - goals).T) <= 0.05):
            break
    assert np.all(np.hypot(*(p - goals).T) <= 0.05), f"not all arrived by t = {sim.t:.1f} s"
    assert sim.t < 25.0          # a straight walk is 8 s at 1 m/s
    assert closest >= 2 * 0.25   # no two bodies overlap


def test_orca_agents_slow_for_a_robot_standing_in_their_way():
    """A robot is not an ORCA agent: the crowd takes the whole avoidance and walks round it."""
    sim = arena.load_text("""
max_time: 12
world:
  size: [10, 4]
  obstacles:
    - {type: circle, center: [1, 2], radius: 0.25, behavior: {type: orca, goal: [9, 2]}}
robots:
  - {name: r1, pose: [5, 2, 0], model: {shape: {type: circle, radius: 0.3},
     drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}
""")
    closest = np.inf
    while sim.running and sim.t < 12:
        sim.step()
        closest = min(closest, math.dist(tuple(sim.world.moving[0].body.position), sim.robots[0].pose[:2]))
    assert closest >= 0.25 + 0.3 - 1e-6
    assert math.dist(tuple(sim.world.moving[0].body.position), (9, 2)) < 0.1
    assert sim.robots[0].collisions == 0


def test_orca_backend_is_chosen_by_the_environment(monkeypatch):
    monkeypatch.setenv("ARENA_ORCA", "cuda")
    with pytest.raises(ValueError, match="ARENA_ORCA must be"):
        lp.backend()
    monkeypatch.setenv("ARENA_ORCA", "numpy")
    assert lp.backend() == "numpy"
    assert os.environ["ARENA_ORCA"] == "numpy"

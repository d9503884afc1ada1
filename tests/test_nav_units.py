"""Unit tests of the navigation building blocks against closed forms (McGough §4, §17)."""

from __future__ import annotations

import heapq
import math

import numpy as np
from hypothesis import given, settings, strategies as st

from arena.sensors.readings import Bump
from arena.controllers._boundary import BoundaryFollower
from arena.controllers._nav import steer_twist
from arena.controllers.potential_field import attractive_force, repulsive_force
from arena.controllers.spline_follow import hermite, spline_points
from arena.controllers.tangent_bug import discontinuities
from arena.controllers.wavefront import brushfire, descend, wave_fill


def _dijkstra(occ: np.ndarray, goal: tuple[int, int]) -> np.ndarray:
    """Independent reference: heapq Dijkstra, 8 neighbours, √2 diagonals, no corner cuts."""
    h, w = occ.shape
    dist = np.full((h, w), np.inf)
    dist[goal] = 0.0
    pq = [(0.0, goal)]
    while pq:
        d, (y, x) = heapq.heappop(pq)
        if d > dist[y, x]:
            continue
        for dy in (-1, 0, 1):
            for dx in (-1, 0, 1):
                ny, nx = y + dy, x + dx
                if (dy or dx) and 0 <= ny < h and 0 <= nx < w and not occ[ny, nx]:
                    if dy and dx and (occ[y + dy, x] or occ[y, x + dx]):
                        continue
                    nd = d + (math.sqrt(2) if dy and dx else 1.0)
                    if nd < dist[ny, nx] - 1e-12:
                        dist[ny, nx] = nd
                        heapq.heappush(pq, (nd, (ny, nx)))
    return dist


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 10_000))
def test_wave_fill_equals_dijkstra_and_descent_is_shortest(seed):
    """§4.6: the fill labels each cell with its grid travel distance to the goal; the
    descent path from the start has exactly the start's label as its length."""
    rng = np.random.default_rng(seed)
    occ = rng.random((12, 15)) < 0.25
    occ[0, 0] = occ[11, 14] = False
    dist = wave_fill(occ, (11, 14))
    ref = _dijkstra(occ, (11, 14))
    assert np.array_equal(np.isfinite(dist), np.isfinite(ref))
    assert np.allclose(dist[np.isfinite(ref)], ref[np.isfinite(ref)])
    path = descend(dist, (0, 0))
    if np.isfinite(ref[0, 0]):
        steps = sum(math.dist(a, b) for a, b in zip(path, path[1:]))
        assert path[-1] == (11, 14) and math.isclose(steps, ref[0, 0])
        assert all(not occ[c] for c in path)
    else:
        assert path == []


def test_hermite_matches_the_book_example_everywhere():
    """§4.7.1: x(t) = -3t³ + 4t² + t + 1, y(t) = -11t³ + 19t² - 3t - 1."""
    t = np.linspace(0, 1, 11)
    x, y = hermite((1, -1), (3, 4), (1, -3), (0, 2), t)
    assert np.allclose(x, -3 * t ** 3 + 4 * t ** 2 + t + 1)
    assert np.allclose(y, -11 * t ** 3 + 19 * t ** 2 - 3 * t - 1)


def test_spline_passes_through_its_waypoints():
    wps = [(0, 0), (2, 1), (4, 0), (6, 2)]
    pts = spline_points(wps, start_heading=0.0, spacing=0.05)
    for w in wps:
        assert np.min(np.linalg.norm(pts - np.array(w), axis=1)) < 1e-9


def test_attractive_and_repulsive_forces():
    """§17.1: −∇(k_att d²/2) = k_att (goal − p); the repulsive push of one return at ρ is
    k_rep (1/ρ − 1/Q*)/ρ² away from it, and zero beyond Q*."""
    assert attractive_force((1, 1), (2, 3), 2.0, 10.0) == (2.0, 4.0)
    fx, fy = repulsive_force(np.array([0.5]), np.array([[1.0, 0.0]]), k_rep=0.1, q_star=1.0)
    assert math.isclose(fx, -0.1 * (1 / 0.5 - 1) / 0.25) and fy == 0.0
    assert repulsive_force(np.array([1.5]), np.array([[1.0, 0.0]]), 0.1, 1.0) == (0.0, 0.0)


def test_discontinuities_of_a_range_map():
    """§4.3.4: jumps larger than δ and finite/∞ transitions, at their near end."""
    r = np.array([3.0, 3.1, 1.0, 1.0, np.inf, 2.0])
    assert discontinuities(r, delta=0.5, wrap=False) == [(2, -1), (3, 1), (5, -1)]
    assert (5, 1) in discontinuities(r, delta=0.5, wrap=True) or (0, -1) in discontinuities(r, 0.5, True)


def test_boundary_follower_moves_along_the_tangent():
    """§3.14: with contact normal n the robot moves along ±n rotated by 90°."""
    right = BoundaryFollower(side=-1, radius=0.2)
    left = BoundaryFollower(side=1, radius=0.2)
    touch = Bump((False, True), (0.0, math.pi / 2), (0.0, 1.2), (0.0, -1.0), (1.0, 0.0))
    assert np.allclose(right.update((0.0, 1.0), touch, 0.0), (-1.0, 0.0))   # wall on the right
    assert np.allclose(left.update((0.0, 1.0), touch, 0.0), (1.0, 0.0))


def test_boundary_follower_orbits_a_lost_corner():
    """Without contact the robot circles the last contact point at R + gap: the direction
    is perpendicular to the radius when the distance is right."""
    f = BoundaryFollower(side=1, radius=0.2, gap=0.05)
    f.start((0.0, 0.0), (0.0, 1.0))
    d = f.update((0.0, 0.25), Bump((False,), (0.0,)), 0.0)
    assert np.allclose(d, (-1.0, 0.0))
    # the turning sum of one full orbit is 2π
    for k in range(1, 73):
        a = math.pi / 2 + 2 * math.pi * k / 72
        f.update((0.25 * math.cos(a), 0.25 * math.sin(a)), Bump((False,), (0.0,)), 0.0)
    assert math.isclose(f.turning, 2 * math.pi, rel_tol=0.02)


def test_steer_twist_per_drive_kind():
    """Differential: turn in place for a target behind; car: keep moving; holonomic: strafe."""
    assert steer_twist(math.pi, 0.3, 0.0, "differential").v == 0.0
    assert steer_twist(math.pi, 0.3, 0.0, "car").v > 0.0
    t = steer_twist(-math.pi / 2, 0.3, 0.0, "holonomic")
    assert math.isclose(t.vy, -0.3) and abs(t.v) < 1e-12


def test_brushfire_labels_are_grid_distances_to_the_nearest_obstacle():
    """§17.2: with 4-neighbours the label is 1 + the Manhattan distance to the nearest
    occupied cell, with 8-neighbours 1 + the Chebyshev distance."""
    rng = np.random.default_rng(3)
    occ = rng.random((9, 11)) < 0.08
    occ[4, 5] = True
    ys, xs = np.nonzero(occ)
    gy, gx = np.mgrid[0:9, 0:11]
    manhattan = np.min(np.abs(gy[..., None] - ys) + np.abs(gx[..., None] - xs), axis=-1)
    chebyshev = np.min(np.maximum(np.abs(gy[..., None] - ys), np.abs(gx[..., None] - xs)), axis=-1)
    assert np.array_equal(brushfire(occ, 4), 1 + manhattan)
    assert np.array_equal(brushfire(occ, 8), 1 + chebyshev)


def _leave_probe(radius: float, touches: np.ndarray, goal: tuple[float, float]):
    """A Bug controller reduced to what ``free_towards_goal`` reads: R, the goal, the touches."""
    from arena.controllers._boundary import BoundarySense
    from arena.controllers.bug2 import Bug2
    probe = object.__new__(Bug2)
    probe.radius, probe.goal = radius, goal
    probe.sense = BoundarySense(radius, spacing=0.0)
    for point in touches:
        probe.sense.add_touch((float(point[0]), float(point[1])))
    return probe


@settings(max_examples=200, deadline=None)
@given(radius=st.floats(0.1, 0.5), gap=st.floats(0.0, 0.02), spacing=st.floats(0.02, 0.1),
       offset=st.floats(0.0, 1.0), angle_deg=st.floats(20.0, 160.0), into=st.booleans())
def test_leave_test_sweeps_the_disk_towards_the_goal(radius, gap, spacing, offset, angle_deg, into):
    """McGough §4.3.2: a leave point is valid when moving towards the goal does not hit the
    obstacle. A robot beside a flat wall it has touched at sparse points (none need be under
    it) may leave at any heading 20° or more off the wall, and may not leave into it."""
    from arena.geometry import Pose
    xs = np.arange(-3.0, 3.0, spacing) + offset * spacing
    touches = np.column_stack([xs, np.zeros_like(xs)])
    a = math.radians(-angle_deg if into else angle_deg)
    robot = Pose(0.0, radius + gap, 0.0)
    probe = _leave_probe(radius, touches, (5.0 * math.cos(a), robot.y + 5.0 * math.sin(a)))
    assert probe.free_towards_goal(robot) is (not into)

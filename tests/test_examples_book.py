"""The book's exercises in ``examples/book/``, each checked against the book's closed form.

Every script is imported from its file and its ``solve()`` compared with the answer the
book gives (cited per test); its ``main()`` prints that comparison.
"""

from __future__ import annotations

import importlib.util
import math
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

BOOK = Path(__file__).resolve().parent.parent / "examples" / "book"


def example(name: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location(f"book_{name}", BOOK / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)  # type: ignore[union-attr]
    return mod


def test_ddstep_tables_section_3_12_1(capsys) -> None:
    """§3.12.1: the printed tables of ``ddstep`` (r = 1, L = 6, Δt = 0.1 from (1, 2, 0.7))."""
    mod = example("ch3_ddstep")
    got = mod.solve()
    # the book's last rows: 10 steps of 2 rad/s, and of w1 = 0.1 + 2t, w2 = 0.1
    assert got["constant"][-1][1:] == pytest.approx((2.52968437457, 3.28843537448, 0.7), abs=1e-9)
    assert got["ramp"][-1][1:] == pytest.approx((1.40976195869, 2.36670305715, 0.775), abs=1e-9)
    # and every row is the closed form of eq. 3.3 iterated
    x, y, q = 1.0, 2.0, 0.7
    for k, row in enumerate(got["ramp"]):
        w1, w2 = 0.1 + 2 * 0.1 * k, 0.1
        x, y, q = x + 0.05 * (w1 + w2) * math.cos(q), y + 0.05 * (w1 + w2) * math.sin(q), q + 0.1 / 12 * (w1 - w2)
        assert row[1:] == pytest.approx((x, y, q), abs=1e-12)
    mod.main()
    assert "largest difference" in capsys.readouterr().out


def test_square_problem_3_15_16(capsys) -> None:
    """§3.15 #16: wheels 1 rad/s for 10 s per edge, ±Lω/r for a quarter turn: the corners."""
    mod = example("ch3_square")
    got = mod.solve()
    assert got["status"] == "done"
    for corner, want in zip(got["corners"], [(10, 0), (10, 10), (0, 10), (0, 0)]):
        assert corner == pytest.approx(want, abs=1e-9)
    assert got["final_pose"][2] == pytest.approx(2 * math.pi, abs=1e-9)
    mod.main()
    assert "corner book (10.0, 10.0)" in capsys.readouterr().out


def test_noise_study_section_3_13_and_problem_5_8_5(tmp_path: Path) -> None:
    """§3.13 / §5.8 #5: σ = 0.3 rad/s, 100 runs: the noise-free end near (0.5, 0.6) m (the
    book's [50, 60] cm), the end points' covariance that of the linearised eq. 3.3, and the
    95 % ellipse around about 95 % of them."""
    mod = example("ch3_noise")
    study = mod.solve()
    end, theory = mod.linear_covariance()
    assert study.nominal_end == pytest.approx(tuple(end), abs=1e-9)
    assert np.hypot(end[0] - 0.5, end[1] - 0.6) < 0.02
    evals_s, evals_t = np.linalg.eigvalsh(study.cov), np.linalg.eigvalsh(theory)
    assert evals_s == pytest.approx(evals_t, rel=0.35)      # 100 samples: ~14 % standard error
    assert 0.88 <= study.ellipse(0.95).contains(study.points).mean() <= 1.0
    assert len(study.seeds) == 100 and len(set(map(tuple, study.points))) == 100


def test_mecanum_path_problem_5_8_4() -> None:
    """§5.8 #4: eq. 5.5 iterated (Δt = 0.05, 200 steps) for the given wheel rotations."""
    mod = example("ch5_mecanum")
    got = mod.solve()
    r, l1, l2, dt = 0.08, 0.30, 0.20, 0.05
    x = y = q = 0.0
    for i in range(200):
        t = i * dt
        w1, w2, w3, w4 = 0.75 * math.cos(t / 3), 1.5 * math.cos(t / 3), -1.0, 0.5
        vx, vy = r / 4 * (w1 + w2 + w3 + w4), r / 4 * (-w1 + w2 + w3 - w4)
        om = r / (4 * (l1 + l2)) * (-w1 + w2 - w3 + w4)
        x, y, q = x + dt * (vx * math.cos(q) - vy * math.sin(q)), y + dt * (vx * math.sin(q) + vy * math.cos(q)), q + dt * om
        assert got[i + 1] == pytest.approx((x, y, q), abs=1e-9)


def test_ddd_and_fws_radii_sections_13_5_and_13_6(capsys) -> None:
    """§13.5: r = d / (2 sin θ); §13.6: r̄ = d (1/(4 sin θ1) + 1/(4 sin θ2))."""
    mod = example("ch13_radii")
    got = mod.solve()
    a, b = got["ddd"], got["fws"]
    assert a["beta"] == pytest.approx(-a["theta"], abs=1e-9) and 0.1 < a["theta"] < 0.4
    assert a["arena"] == pytest.approx(0.25 / math.sin(a["theta"]), rel=1e-4)
    assert b["theta1"] > b["theta2"] > 0.1
    assert b["arena"] == pytest.approx(0.1 * (1 / math.sin(b["theta1"]) + 1 / math.sin(b["theta2"])), rel=1e-4)
    mod.main()
    assert "rel. diff" in capsys.readouterr().out


def test_an_example_runs_as_a_script() -> None:
    out = subprocess.run([sys.executable, str(BOOK / "ch5_mecanum.py")], capture_output=True, text=True,
                         timeout=300, check=True).stdout
    assert "largest difference over the path" in out


def test_p_control_through_points_problems_10_2_1_and_2() -> None:
    """§10.2 #1 and #2: through (0,0), (1,1), (2,0), (3,−1) and twelve points of a figure 8,
    P control on the heading with ramps: every point passed within reach, a stop at the last."""
    mod = example("ch10_points")
    for name, got in mod.solve().items():
        assert got["status"] == "done", name
        assert max(got["closest"]) <= mod.REACH, name
        assert got["end_error"] <= mod.TOLERANCE, name
        assert 0.9 * got["polyline"] < got["path_length"] <= got["polyline"], name


def test_mecanum_infinity_is_clipped_visibly_section_5_4_3() -> None:
    """Eq. 5.6 along x = A sin(2πt/P), y = B sin(4πt/P): the fastest wheel needs
    (2πA + 4πB)/(P r); over the 20 rad/s limit the run reports by how much, and ends off the
    path; within it the open-loop robot ends on the path."""
    mod = example("ch5_infinity")
    got = mod.solve()
    fast, slow = got[10.0], got[14.0]
    need = (2 * math.pi * mod.A + 4 * math.pi * mod.B) / (10.0 * mod.R)
    assert fast["clipped_steps"] > 0.1 * fast["steps"]
    assert fast["max_excess"]["max_wheel_speed"]["excess"] == pytest.approx(need - 20.0, abs=0.02)
    assert fast["end_error"] > 0.1
    assert slow["clipped_steps"] == 0 and slow["end_error"] < 0.01


def test_brushfire_and_equidistance_cells_section_17_2_problem_17_3_3() -> None:
    """§17.2: the brushfire label of a free cell is 1 + its (8-neighbour, Chebyshev) distance
    to the nearest obstacle cell; the equidistance cells are (within the labels' two-cell
    ridge) as far from two obstacles; between two equal disks they are the bisector."""
    mod = example("ch17_brushfire")
    got = mod.solve()
    n = int(got["ids"].max())
    assert n == 3
    per = np.array([mod.chebyshev_to(got["ids"] == k) for k in range(1, n + 1)])
    free = ~got["cells"]
    assert np.array_equal(got["label"][free], 1 + per.min(axis=0)[free])
    two = np.sort(per, axis=0)[:2]
    assert got["gvd"].sum() > 50
    assert np.all((two[1] - two[0])[got["gvd"]] <= 2)
    ys, xs = np.nonzero(got["gvd"])
    x = got["origin"][0] + (xs + 0.5) * mod.RESOLUTION
    y = got["origin"][1] + (ys + 0.5) * mod.RESOLUTION
    between = (y > 4) & (y < 6)
    assert between.any() and np.all(np.abs(x[between] - 7.5) <= mod.RESOLUTION)


def test_wavefront_problem_10_2_3_section_4_6() -> None:
    """§4.6: in open space the wave is the octile distance; on the map with obstacles the
    robot reaches the goal along a path no shorter than the straight line, the obstacles
    making the plan longer than it."""
    mod = example("ch10_wavefront")
    wave, octile = mod.open_space_wave()
    assert np.allclose(wave, octile, atol=1e-9)
    got = mod.solve()
    assert got["status"] == "reached_goal" and got["collisions"] == 0
    assert got["straight"] < got["planned"]
    assert got["straight"] <= got["driven"] <= 1.05 * got["planned"]


def test_mecanum_square_by_the_motion_table_section_5_4_3() -> None:
    """§5.4.3's motion table: forward, left, back, right at v/r each: the square's corners,
    heading 0 throughout."""
    mod = example("ch5_mecanum_square")
    got = mod.solve()
    assert got["status"] == "done"
    for corner, want in zip(got["corners"], [(1, 0), (1, 1), (0, 1), (0, 0)]):
        assert corner == pytest.approx(want, abs=1e-9)
    assert got["max_heading"] < 1e-12


def test_wheel_profile_against_the_ode_problem_3_15_8() -> None:
    """§3.15 #8: ideal kinematics is eq. 3.3 iterated, within the Euler error of the ODE's
    end; the default dynamics ends metres short and reports the max_accel limit."""
    mod = example("ch3_ode")
    got = mod.solve()
    x = y = q = 0.0
    for k in range(1000):
        t = 0.01 * k
        w1, w2 = 2 + 2 * math.exp(-t), 2 + math.exp(-2 * t)
        x, y, q = (x + 0.01 * 2.5 * (w1 + w2) * math.cos(q), y + 0.01 * 2.5 * (w1 + w2) * math.sin(q),
                   q + 0.01 * 5 / 40 * (w1 - w2))
    ideal, default, ode = got["ideal"], got["default"], got["ode"]
    assert ideal.final_pose == pytest.approx((x, y, q), abs=1e-9)
    assert math.dist(ideal.final_pose[:2], ode[:2]) < 0.1 and ideal.clipped_steps == 0
    assert math.dist(default.final_pose[:2], ode[:2]) > 3.0
    assert default.max_excess["max_accel"]["excess"] == pytest.approx(17.5 / 0.01 - 20, rel=1e-6)

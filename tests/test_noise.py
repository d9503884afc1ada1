"""Actuator noise (``drive.noise``, McGough §3.13) and the end-point study of noisy runs.

Noise is Gaussian on each wheel's delivered speed, drawn from the drive's own seeded stream:
σ = 0 is bit-identical to no noise, σ > 0 differs per seed and repeats per seed. The end
points of many runs of a straight drive have the covariance of the linearised model, and
the 95 % ellipse of §3.13 holds about 95 % of them.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

import arena
from arena.config.scenario import load_scenario_text
from arena.report.endpoints import chi2_quantile_2dof, confidence_ellipse, endpoint_study, plot_endpoints

R, L, DT, W, STEPS = 0.05, 0.5, 0.01, 10.0, 300


def straight(noise: dict | None, ideal: bool = True, max_time: float = STEPS * DT) -> str:
    drive = {"type": "differential", "wheel_radius": R, "axle_half_length": L, "ideal": ideal}
    if noise is not None:
        drive["noise"] = noise
    doc = {"name": "noise-straight", "max_time": max_time, "dt": DT, "world": {"size": [10, 10]},
           "record": {"rate": 100},
           "robots": [{"name": "r1", "pose": [2, 5, 0],
                       "model": {"shape": {"type": "circle", "radius": 0.55}, "drive": drive},
                       "controller": {"class": "controllers.basic_motion:Constant", "params": {"v": R * W}}}]}
    return yaml.safe_dump(doc)


def traj(text: str, seed: int) -> np.ndarray:
    return arena.load_text(text, seed=seed).run().robots["r1"].trajectory


@pytest.mark.parametrize("ideal", [True, False])
def test_zero_noise_is_bit_identical_to_no_noise(ideal: bool) -> None:
    base = traj(straight(None, ideal), 3)
    assert traj(straight({"sigma": 0.0}, ideal), 3).tobytes() == base.tobytes()
    assert traj(straight({"sigma": 0.0, "slip": 0.0}, ideal), 3).tobytes() == base.tobytes()


@pytest.mark.parametrize("noise", [{"sigma": 0.3}, {"slip": 0.05}])
def test_noise_differs_per_seed_and_repeats_per_seed(noise: dict) -> None:
    text = straight(noise)
    a, b, a2 = traj(text, 1), traj(text, 2), traj(text, 1)
    assert a.tobytes() == a2.tobytes()
    assert a.tobytes() != b.tobytes()
    assert a.tobytes() != traj(straight(None), 1).tobytes()


def test_noise_keys_are_validated() -> None:
    with pytest.raises(arena.ConfigError, match="sigma"):
        load_scenario_text(straight({"sigma": -1}))
    with pytest.raises(arena.ConfigError, match="sigam"):
        load_scenario_text(straight({"sigam": 0.3}))


def linear_covariance(sigma: float, n: int) -> np.ndarray:
    """End-point covariance of eq. 3.3 driven straight ahead (heading 0) at wheel speed ``W``
    with N(0, σ²) added to each wheel every step, to first order in the noise.

    Forward step: (rΔt/2)(ε1 + ε2) per step, so Var x = n (rΔt)² σ² / 2. Heading after k steps:
    θk = c Σ_{j<k} (ε1 − ε2), c = rΔt/(2L); y ≈ vΔt Σ θk = vΔt c Σ_j (n − 1 − j)(ε1 − ε2)_j, so
    Var y = 2 (vΔt c σ)² Σ_{m<n} m². The sum and the difference of the two wheels' noise are
    independent: no covariance.
    """
    c = R * DT / (2 * L)
    v = R * W
    var_x = n * (R * DT) ** 2 * sigma ** 2 / 2
    var_y = 2 * (v * DT * c * sigma) ** 2 * (n - 1) * n * (2 * n - 1) / 6
    return np.diag([var_x, var_y])


def test_end_point_covariance_matches_the_linear_theory_and_the_ellipse_holds_95_percent(tmp_path: Path) -> None:
    """§3.13: σ = 0.3 rad/s on each wheel, 200 runs of a 3 s straight drive."""
    study = endpoint_study(load_scenario_text(straight({"sigma": 0.3})), runs=200, seed=0)
    theory = linear_covariance(0.3, STEPS)
    cov = study.cov
    # sample variances of 200 points are within ~10 % (one standard error) of the truth
    assert cov[0, 0] == pytest.approx(theory[0, 0], rel=0.3)
    assert cov[1, 1] == pytest.approx(theory[1, 1], rel=0.3)
    assert abs(cov[0, 1]) / math.sqrt(cov[0, 0] * cov[1, 1]) < 0.25
    # the mean is the noise-free end point (first order): within 4 standard errors
    se = np.sqrt(np.diag(theory) / 200)
    assert np.all(np.abs(study.mean - np.array(study.nominal_end)) < 4 * se)
    assert study.nominal_end == pytest.approx((2 + R * W * STEPS * DT, 5.0), abs=1e-9)
    inside = study.ellipse(0.95).contains(study.points).mean()
    assert 0.90 <= inside <= 0.99
    summary = study.summary()
    assert summary["runs"] == 200 and summary["inside"] == inside
    png = plot_endpoints(study, tmp_path / "endpoints.png")
    assert png.stat().st_size > 10_000


def test_the_ellipse_is_the_books() -> None:
    """§3.13: full axes 2·s·sqrt(λ) of the covariance's eigenvalues λ with s² the 95 % quantile
    of χ² with 2 dof; the book's s = 2.447651936039926 is sqrt(5.991), the quantile to 4 digits."""
    book_s = 2.447651936039926
    assert book_s ** 2 == pytest.approx(5.991, abs=1e-12)
    assert math.sqrt(chi2_quantile_2dof(0.95)) == pytest.approx(book_s, rel=5e-5)
    s = math.sqrt(chi2_quantile_2dof(0.95))
    rng = np.random.default_rng(5)
    pts = rng.multivariate_normal([1.0, 2.0], [[0.5, 0.3], [0.3, 0.4]], size=4000)
    e = confidence_ellipse(pts)
    evals, evec = np.linalg.eigh(np.cov(pts.T))
    assert 2 * e.axes[0] == pytest.approx(2 * s * math.sqrt(evals[1]), rel=1e-9)
    assert 2 * e.axes[1] == pytest.approx(2 * s * math.sqrt(evals[0]), rel=1e-9)
    assert e.contains(pts).mean() == pytest.approx(0.95, abs=0.01)
    assert math.tan(math.radians(e.angle_deg)) == pytest.approx(evec[1, 1] / evec[0, 1], rel=1e-9)


def test_arena_report_endpoints_cli(tmp_path: Path, capsys) -> None:
    import json
    from arena.cli.main import main
    scenario = tmp_path / "noisy.yaml"
    scenario.write_text(straight({"sigma": 0.3}))
    png, numbers = tmp_path / "ends.png", tmp_path / "ends.json"
    assert main(["report", "--endpoints", str(scenario), "--runs", "8", "--out", str(png), "--json", str(numbers)]) == 0
    out = capsys.readouterr().out
    assert "95 % ellipse" in out and "8 runs" in out
    data = json.loads(numbers.read_text())
    assert data["runs"] == 8 and len(data["cov"]) == 2 and png.stat().st_size > 10_000
    assert data["noise_free_end"] == pytest.approx([2 + R * W * STEPS * DT, 5.0], abs=1e-9)

"""End points of noisy runs (McGough §3.13): N seeds of a scenario against its noise-free run.

A scenario whose drive has actuator noise (``drive.noise``) ends somewhere else on every
seed. :func:`endpoint_study` runs it for ``runs`` seeds and once with the noise switched
off, and returns the end points, their mean and sample covariance, and the noise-free path;
:func:`confidence_ellipse` is the book's error ellipse (the covariance's eigenvectors, axes
``sqrt(q λ)`` with ``q`` the χ² quantile of 2 degrees of freedom: 5.991 for 95 %, whose
square root is the book's ``s = 2.4477``), and :func:`plot_endpoints` draws all of it.

>>> pts = np.array([[0.0, 0.0], [2.0, 0.0], [0.0, 1.0], [2.0, 1.0]])
>>> e = confidence_ellipse(pts, 0.95)
>>> [round(v, 4) for v in e.center], [round(v, 4) for v in e.axes], round(e.angle_deg, 1)
([1.0, 0.5], [2.8264, 1.4132], 0.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..config.scenario import ScenarioSpec, load_scenario
from ..sim import Simulation
from .canvas import _pyplot

__all__ = ["Ellipse", "EndpointStudy", "confidence_ellipse", "chi2_quantile_2dof", "endpoint_study",
           "plot_endpoints"]


def chi2_quantile_2dof(p: float) -> float:
    """The ``p`` quantile of χ² with 2 degrees of freedom, ``-2 ln(1 - p)``.

    >>> round(chi2_quantile_2dof(0.95), 3), round(math.sqrt(chi2_quantile_2dof(0.95)), 4)
    (5.991, 2.4477)
    """
    if not 0.0 < p < 1.0:
        raise ValueError(f"a probability in (0, 1) is needed, got {p!r}")
    return -2.0 * math.log1p(-p)


@dataclass(frozen=True)
class Ellipse:
    """A confidence ellipse: centre, semi-axes (major first) [m] and the major axis' angle."""

    center: tuple[float, float]
    axes: tuple[float, float]
    angle_deg: float
    #: the covariance it was drawn from and the χ² quantile that scales it
    cov: np.ndarray = field(repr=False, compare=False)
    q: float = 5.991

    def contains(self, points: np.ndarray) -> np.ndarray:
        """Which of ``points`` (N × 2) lie inside: Mahalanobis distance² ≤ q."""
        d = np.asarray(points, dtype=float) - np.asarray(self.center)
        inv = np.linalg.pinv(self.cov)
        return np.einsum("ni,ij,nj->n", d, inv, d) <= self.q


def confidence_ellipse(points: np.ndarray, p: float = 0.95) -> Ellipse:
    """The ``p`` confidence ellipse of 2-D ``points`` (sample mean and covariance, §3.13)."""
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 3:
        raise ValueError(f"at least three points (N x 2) are needed, got shape {pts.shape}")
    cov = np.cov(pts.T)
    q = chi2_quantile_2dof(p)
    evals, evecs = np.linalg.eigh(cov)        # ascending
    major = evecs[:, 1]
    angle = math.degrees(math.atan2(major[1], major[0]))
    angle = (angle + 90.0) % 180.0 - 90.0      # an axis, not a direction
    return Ellipse(tuple(float(v) for v in pts.mean(axis=0)),
                   (math.sqrt(q * max(evals[1], 0.0)), math.sqrt(q * max(evals[0], 0.0))), angle, cov, q)


@dataclass
class EndpointStudy:
    """The end points of ``runs`` seeds of a scenario and its noise-free run, for one robot."""

    scenario: str
    robot: str
    seeds: list[int]
    points: np.ndarray            # N x 2 end points [m]
    nominal_path: np.ndarray      # the noise-free run's trajectory (t, x, y, theta, ...)
    nominal_end: tuple[float, float]

    @property
    def mean(self) -> np.ndarray:
        return self.points.mean(axis=0)

    @property
    def cov(self) -> np.ndarray:
        """Sample covariance of the end points (N − 1 in the denominator, as ``np.cov``)."""
        return np.cov(self.points.T)

    def ellipse(self, p: float = 0.95) -> Ellipse:
        return confidence_ellipse(self.points, p)

    def summary(self, p: float = 0.95) -> dict[str, Any]:
        """Plain numbers: mean, covariance, ellipse and the share of points inside it."""
        e = self.ellipse(p)
        return {"scenario": self.scenario, "robot": self.robot, "runs": len(self.seeds),
                "noise_free_end": list(self.nominal_end), "mean": self.mean.tolist(), "cov": self.cov.tolist(),
                "ellipse": {"p": p, "center": list(e.center), "semi_axes": list(e.axes), "angle_deg": e.angle_deg},
                "inside": float(e.contains(self.points).mean())}


def _spec(scenario: str | Path | ScenarioSpec, overrides: dict[str, Any] | None) -> ScenarioSpec:
    return scenario if isinstance(scenario, ScenarioSpec) else load_scenario(scenario, overrides)


def endpoint_study(scenario: str | Path | ScenarioSpec, runs: int = 100, robot: str | None = None,
                   seed: int | None = None, overrides: dict[str, Any] | None = None) -> EndpointStudy:
    """Run ``scenario`` for seeds ``seed, seed + 1, ...`` (``seed``: the scenario's own) and
    once with every drive's noise off; collect ``robot``'s end points (default: the first)."""
    if runs < 3:
        raise ValueError(f"an end-point study needs at least 3 runs, got {runs}")
    spec = _spec(scenario, overrides)
    first = int(spec.seed if seed is None else seed)
    name = robot if robot is not None else spec.robots[0].name
    names = [r.name for r in spec.robots]
    if name not in names:
        raise ValueError(f"no robot {name!r} in {spec.name} (robots: {', '.join(names)})")

    clean = Simulation(spec, seed=first)
    for r in clean.robots:
        r.drive.set_noise(0.0, 0.0)
    nominal = clean.run().robots[name]
    seeds = [first + i for i in range(runs)]
    points = np.empty((runs, 2))
    for i, s in enumerate(seeds):
        pose = Simulation(spec, seed=s).run().robots[name].final_pose
        points[i] = pose[:2]
    return EndpointStudy(spec.name, name, seeds, points, nominal.trajectory,
                         (float(nominal.final_pose[0]), float(nominal.final_pose[1])))


def plot_endpoints(study: EndpointStudy, path: str | Path, p: float = 0.95) -> Path:
    """Write a PNG: the noise-free path, the end points, their mean and the ``p`` ellipse."""
    from matplotlib.patches import Ellipse as EllipsePatch
    plt = _pyplot()
    e = study.ellipse(p)
    fig, ax = plt.subplots(figsize=(7, 6))
    traj = study.nominal_path
    ax.plot(traj[:, 1], traj[:, 2], "b-", lw=1.2, label="noise-free path")
    ax.plot(*study.nominal_end, "bs", ms=6, label="noise-free end")
    ax.plot(study.points[:, 0], study.points[:, 1], "r.", ms=4, label=f"end points ({len(study.seeds)} runs)")
    ax.plot(*e.center, "k+", ms=12, mew=2, label="mean")
    ax.add_patch(EllipsePatch(e.center, 2 * e.axes[0], 2 * e.axes[1], angle=e.angle_deg, alpha=0.25,
                              color="tab:orange", label=f"{100 * p:g} % ellipse"))
    c = study.cov
    ax.set_title(f"{study.scenario}: {study.robot}\nmean ({e.center[0]:.3f}, {e.center[1]:.3f}) m, "
                 f"cov [[{c[0, 0]:.2e}, {c[0, 1]:.2e}], [{c[1, 0]:.2e}, {c[1, 1]:.2e}]] m²", fontsize=9)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path

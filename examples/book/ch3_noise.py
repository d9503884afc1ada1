"""McGough §3.13 and §5.8 problem 5: wheel-speed noise and the end points of 100 runs.

A differential drive robot with wheels of radius 0.2 m and L = 0.12 m (the book's 20 cm and
12 cm) drives φ̇1 = 0.25 t², φ̇2 = 0.5 t for 0 ≤ t ≤ 5 s from (0, 0, 0); the noise-free path
ends near (0.5, 0.6) m (the book's [50, 60] in cm). Gaussian noise with μ = 0, σ = 0.3 rad/s
on each wheel every step (``drive.noise.sigma``), 100 runs: the end points scatter about the
noise-free end; their sample covariance is compared with the covariance of the linearised
discrete model (eq. 3.3 propagated step by step), and the 95 % ellipse of §3.13 is drawn.

    python examples/book/ch3_noise.py [picture.png]
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _book  # noqa: E402

from arena.config.scenario import load_scenario_text  # noqa: E402
from arena.report.endpoints import endpoint_study, plot_endpoints  # noqa: E402

R, L, DT, T, SIGMA, RUNS = 0.2, 0.12, 0.01, 5.0, 0.3, 100


def right(t: float) -> float:
    return 0.25 * t * t


def left(t: float) -> float:
    return 0.5 * t


def scenario_text(sigma: float = SIGMA) -> str:
    drive = {"type": "differential", "wheel_radius": R, "axle_half_length": L, "ideal": True,
             "noise": {"sigma": sigma}}
    return _book.scenario(drive, max_time=T, dt=DT, size=(2, 2), radius=0.15, name="book-noise",
                          controller={"class": "controllers.wheel_profile:WheelProfile",
                                      "params": {"speeds": ["0.25*t**2", "0.5*t"]}})


def linear_covariance(sigma: float = SIGMA) -> tuple[np.ndarray, np.ndarray]:
    """Noise-free end (x, y) and the end-point covariance of eq. 3.3 to first order:
    P ← F P Fᵀ + G σ² Gᵀ each step, F and G the Jacobians of the step in the pose and in
    the two wheel speeds along the noise-free path."""
    x = y = q = 0.0
    P = np.zeros((3, 3))
    k = R * DT / 2.0
    for i in range(int(round(T / DT))):
        t = i * DT
        w1, w2 = right(t), left(t)
        s = k * (w1 + w2)
        F = np.array([[1, 0, -s * math.sin(q)], [0, 1, s * math.cos(q)], [0, 0, 1]])
        G = np.array([[k * math.cos(q)] * 2, [k * math.sin(q)] * 2, [R * DT / (2 * L), -R * DT / (2 * L)]])
        P = F @ P @ F.T + sigma ** 2 * G @ G.T
        x, y, q = x + s * math.cos(q), y + s * math.sin(q), q + R * DT / (2 * L) * (w1 - w2)
    return np.array([x, y]), P[:2, :2]


def solve(runs: int = RUNS):
    """The end-point study (:class:`arena.report.endpoints.EndpointStudy`) of ``runs`` seeds."""
    return endpoint_study(load_scenario_text(scenario_text()), runs=runs, seed=0)


def main() -> None:
    study = solve()
    end, theory = linear_covariance()
    e = study.ellipse(0.95)
    print("Wheel noise, sigma = 0.3 rad/s, 100 runs (McGough §3.13, §5.8 #5)")
    print(f"  noise-free end   arena ({study.nominal_end[0]:.6f}, {study.nominal_end[1]:.6f}) m   "
          f"eq. 3.3 ({end[0]:.6f}, {end[1]:.6f}) m   book: near (0.5, 0.6) m")
    print(f"  mean end point   ({study.mean[0]:.4f}, {study.mean[1]:.4f}) m")
    c = study.cov
    print(f"  sample covariance [[{c[0, 0]:.3e}, {c[0, 1]:.3e}], [{c[1, 0]:.3e}, {c[1, 1]:.3e}]] m^2")
    print(f"  linear theory     [[{theory[0, 0]:.3e}, {theory[0, 1]:.3e}], [{theory[1, 0]:.3e}, {theory[1, 1]:.3e}]] m^2")
    print(f"  95 % ellipse: semi-axes {e.axes[0]:.4f} x {e.axes[1]:.4f} m at {e.angle_deg:.1f} deg, "
          f"{100 * e.contains(study.points).mean():.0f} % of the end points inside")
    if len(sys.argv) > 1:
        print(f"  picture: {plot_endpoints(study, sys.argv[1])}")


if __name__ == "__main__":
    main()

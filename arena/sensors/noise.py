"""Seeded measurement noise shared by the range sensors (lidar, sonar, IR).

``noise: {sigma, proportional, dropout}``: Gaussian noise of standard deviation ``sigma``
[m] (or ``sigma × range`` when ``proportional``) on every hit, and each reading lost
(``inf``) with probability ``dropout``. Every sensor draws from its own generator.

>>> rng = np.random.default_rng(0)
>>> out = apply_range_noise(np.array([1.0, np.inf]), {"sigma": 0.0, "proportional": False,
...                         "dropout": 0.0}, rng)
>>> out.tolist()
[1.0, inf]
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..config.schema import Bool, Field, Mapping, Number

__all__ = ["RANGE_NOISE", "RANGE_NOISE_DEFAULT", "apply_range_noise", "noise_field"]

RANGE_NOISE = Mapping({
    "sigma": Field(Number(ge=0, le="1 km"), 0.0, "[m] standard deviation of the Gaussian range noise"),
    "proportional": Field(Bool(), False, "when true, sigma is relative: std = sigma x range"),
    "dropout": Field(Number(ge=0, le=1), 0.0, "probability that a reading is lost (reads inf)"),
}, name="range noise")
RANGE_NOISE_DEFAULT = {"sigma": 0.0, "proportional": False, "dropout": 0.0}


def noise_field() -> Field:
    """The ``noise`` key of a range sensor."""
    return Field(RANGE_NOISE, dict(RANGE_NOISE_DEFAULT), "{sigma, proportional, dropout}")


def apply_range_noise(ranges: np.ndarray, noise: dict[str, Any], rng: np.random.Generator) -> np.ndarray:
    """Noisy copy of ``ranges`` (``inf`` stays ``inf``; dropped readings become ``inf``).

    The generator is advanced by the same amount whatever the ranges are (one normal and
    one uniform draw per reading when the noise is on), so a sensor's stream does not
    depend on what it sees.
    """
    out = np.array(ranges, dtype=np.float64)
    sigma = noise["sigma"]
    if sigma > 0.0:
        scale = sigma * out if noise["proportional"] else sigma
        z = rng.standard_normal(out.shape)
        finite = np.isfinite(out)
        out[finite] = (out + z * scale)[finite] if np.ndim(scale) else out[finite] + z[finite] * scale
    if noise["dropout"] > 0.0:
        out[rng.random(out.shape) < noise["dropout"]] = np.inf
    return out

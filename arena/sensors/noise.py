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

from typing import Any, Sequence

import numpy as np

from ..config.schema import Bool, Field, Mapping, Number

__all__ = ["RANGE_NOISE", "RANGE_NOISE_DEFAULT", "apply_range_noise", "apply_range_noise_rows", "noise_field"]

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
    return apply_range_noise_rows(out.reshape(1, -1), [noise], [rng]).reshape(out.shape)


def apply_range_noise_rows(ranges: np.ndarray, noises: Sequence[dict[str, Any]],
                           rngs: Sequence[np.random.Generator]) -> np.ndarray:
    """:func:`apply_range_noise` of every row of ``ranges`` (``(S, K)``: one sensor's
    readings a row) with that sensor's ``noises[k]`` and ``rngs[k]``, in place; returns
    ``ranges``. Each sensor's draws come from its own generator in the order sampling it
    alone takes them (its normals, then its uniforms; sensor after sensor), and the
    arithmetic is elementwise, so every row is bit for bit what the sensor alone reads.

    >>> rows = np.array([[1.0, 2.0], [3.0, np.inf]])
    >>> quiet = {"sigma": 0.0, "proportional": False, "dropout": 0.0}
    >>> noisy = {"sigma": 0.1, "proportional": False, "dropout": 0.0}
    >>> out = apply_range_noise_rows(rows.copy(), [quiet, noisy], [None, np.random.default_rng(1)])
    >>> out[1].tolist() == apply_range_noise(rows[1], noisy, np.random.default_rng(1)).tolist()
    True
    >>> out[0].tolist()
    [1.0, 2.0]
    """
    sigma = [n["sigma"] for n in noises]
    dropout = [n["dropout"] for n in noises]
    jitter = [k for k, v in enumerate(sigma) if v > 0.0]
    lost = [k for k, v in enumerate(dropout) if v > 0.0]
    if not jitter and not lost:
        return ranges
    k_rows = ranges.shape[1]
    z = np.empty((len(jitter), k_rows))
    u = np.empty((len(lost), k_rows))
    zi = ui = 0
    for k in sorted(set(jitter) | set(lost)):     # each generator: normals, then uniforms
        if sigma[k] > 0.0:
            rngs[k].standard_normal(out=z[zi])
            zi += 1
        if dropout[k] > 0.0:
            rngs[k].random(out=u[ui])
            ui += 1
    if jitter:
        rows = ranges[jitter]
        sig = np.array([sigma[k] for k in jitter])[:, None]
        prop = np.array([bool(noises[k]["proportional"]) for k in jitter])[:, None]
        with np.errstate(invalid="ignore"):
            moved = rows + z * np.where(prop, sig * rows, sig)
        ranges[jitter] = np.where(np.isfinite(rows), moved, rows)
    if lost:
        rows = ranges[lost]
        ranges[lost] = np.where(u < np.array([dropout[k] for k in lost])[:, None], np.inf, rows)
    return ranges

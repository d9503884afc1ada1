"""Round lengths for scale bars and grid lines: 1, 2 or 5 times a power of ten metres.

>>> nice_length(0.37), nice_length(3.9), nice_length(12.0)
(0.2, 2.0, 10.0)
>>> length_label(0.2), length_label(2.0), length_label(0.005), length_label(2000.0)
('20 cm', '2 m', '5 mm', '2 km')
>>> grid_ticks(0.0, 4.1, 1.0)
[0.0, 1.0, 2.0, 3.0, 4.0]
"""

from __future__ import annotations

import math

__all__ = ["nice_length", "length_label", "grid_ticks"]


def nice_length(at_most: float) -> float:
    """The largest 1, 2 or 5 x 10^k not above ``at_most`` (> 0)."""
    if not at_most > 0 or not math.isfinite(at_most):
        raise ValueError(f"expected a positive finite length, found {at_most}")
    power = 10.0 ** math.floor(math.log10(at_most))
    for step in (5.0, 2.0, 1.0):
        if step * power <= at_most * (1 + 1e-9):
            return float(f"{step * power:.12g}")
    return float(f"{power:.12g}")   # pragma: no cover  (1 x power always fits)


def length_label(metres: float) -> str:
    """A length in the unit that keeps its number at 1 or more (mm, cm, m, km)."""
    for unit, factor in (("km", 1000.0), ("m", 1.0), ("cm", 0.01)):
        if metres >= factor * (1 - 1e-9):
            return f"{metres / factor:.6g} {unit}"
    return f"{metres / 0.001:.6g} mm"


def grid_ticks(lo: float, hi: float, step: float) -> list[float]:
    """Multiples of ``step`` in ``[lo, hi]``."""
    first = math.ceil(lo / step - 1e-9)
    last = math.floor(hi / step + 1e-9)
    return [float(f"{k * step:.12g}") for k in range(first, last + 1)]

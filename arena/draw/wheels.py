"""A drive's wheels as pictures show them: where each wheel is, which way it points, and
which wheels an axle, pod or steering beam joins.

>>> from arena.drives import DRIVES
>>> d = DRIVES.get("differential")({"wheel_radius": 0.05, "axle_half_length": 0.15,
...                                 "max_wheel_speed": 20})
>>> [(x, y) for x, y, *_ in wheel_layout(d)]
[(0.0, -0.15), (0.0, 0.15)]
"""

from __future__ import annotations

import math
from typing import Any

__all__ = ["WheelPose", "wheel_layout", "wheel_pairs"]

WheelPose = tuple[float, float, float, float, str, float]   # x, y, heading, radius, kind, gamma


def wheel_layout(drive: Any) -> list[WheelPose]:
    """Body-frame wheels of a drive: its general model (``wheel_model()``, McGough ch. 13) at the
    current steering and pod angles (or ``physical_wheels()``, for a drive whose model has
    virtual wheels), else the fixed pair of a drive with ``axle_half_length``."""
    model = None
    physical = getattr(drive, "physical_wheels", None)   # a drive whose model has virtual wheels
    if callable(physical):
        model = (physical(),)
    else:
        hook = getattr(drive, "wheel_model", None)
        model = hook() if callable(hook) else None
    if model is not None:
        return [(float(w.x), float(w.y), float(w.heading), float(w.radius), str(w.kind), float(w.gamma))
                for w in model[0]]
    L = drive.params.get("axle_half_length")
    r = float(drive.params.get("wheel_radius", 0.05))
    if L is not None:
        return [(0.0, -float(L), 0.0, r, "fixed", 0.0), (0.0, float(L), 0.0, r, "fixed", 0.0)]
    return []


def wheel_pairs(wheels: list[WheelPose]) -> list[tuple[WheelPose, WheelPose]]:
    """Wheels joined by a line: same heading side by side (an axle, a DDD pod, an FWS axle),
    or steered wheels abreast (an Ackermann beam)."""
    pairs = []
    for i, a in enumerate(wheels):
        for b in wheels[i + 1:]:
            dx, dy = b[0] - a[0], b[1] - a[1]
            same_heading = abs(math.remainder(a[2] - b[2], math.pi)) < 1e-6
            across = abs(dx * math.cos(a[2]) + dy * math.sin(a[2])) < 1e-6 * max(1.0, math.hypot(dx, dy))
            beam = a[4] == b[4] == "steered" and abs(dx) < 1e-9
            if (same_heading and across) or (beam and not same_heading):
                pairs.append((a, b))
    return pairs

"""Behaviours as a file describes them: ``behavior: {type: waypoints, points: [...], ...}``.

An obstacle or a robot may carry a ``behavior:``; its ``type`` names a registered behaviour
(:data:`~arena.config.registry.BEHAVIORS`, :mod:`arena.behaviors`), whose schema checks the
other keys. The spec is a read-only mapping of the validated keys, like a drive's.

>>> from arena.config.schema import Ctx
>>> from arena.behaviors import BEHAVIORS   # registers the built-in behaviours
>>> spec = behavior_schema().check({"type": "waypoints", "points": [[1, 1], [2, 1]]}, Ctx())
>>> spec.type, spec["points"], spec.to_dict()
('waypoints', [(1.0, 1.0), (2.0, 1.0)], {'type': 'waypoints', 'points': [[1.0, 1.0], [2.0, 1.0]]})
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, ClassVar

from .registry import BEHAVIORS
from .schema import Field, Number, Typed
from .specs import Build, Params, Source

__all__ = ["BehaviorSpec", "behavior_schema", "behavior_fields"]


def behavior_fields(default_rate: float | None, speed: float | None = 0.5, points: bool = False) -> dict[str, Field]:
    """Keys every behaviour accepts: ``rate`` [Hz] (how often it decides; default every step
    when None); for behaviours that move at a speed, ``speed`` [m/s]; for those that go to
    points, ``tolerance`` [m] (how near a robot must come; an obstacle lands on them)."""
    fields = {"rate": Field(Number(ge=1e-3, le="10 kHz"), default_rate,
                            "[Hz] how often it decides; default " + (
                                "every step" if default_rate is None else f"{default_rate:g} Hz"))}
    if speed is not None:
        fields["speed"] = Field(Number(gt=0, le="100 m/s"), speed, "[m/s] top speed")
    if points:
        fields["tolerance"] = Field(Number(ge="0.1 mm", le="1 km"), 0.05, "[m] a robot this near a point is on it")
    return fields


@dataclass(frozen=True, eq=False)
class BehaviorSpec(Params):
    """An obstacle's or a robot's behaviour: its registered ``type`` and validated keys."""

    registry: ClassVar[Any] = BEHAVIORS

    type: str
    params: MappingProxyType
    source: Source = field(default_factory=Source)


def behavior_schema() -> Build:
    """A ``behavior:`` mapping: a :class:`BehaviorSpec`."""
    return Build(Typed(BEHAVIORS.schemas, "behavior type"), BehaviorSpec.build)

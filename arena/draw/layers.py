"""Which parts of a picture are drawn: :class:`Layers`, and its command-line form.

The scene draws the world's layers (map, zones, movables, goals, starts, trails, sensors,
events, robots, labels); the live view and videos add screen layers (grid, scale bar, HUD).
``--layers`` names them: a plain list keeps exactly those on, ``+name`` / ``-name`` turn one
on or off from the defaults. ``beams`` is another name of ``sensors``.

>>> Layers.parse("trails,beams,hud").on()
['trails', 'sensors', 'hud']
>>> layers = Layers.parse("-trails,+grid")
>>> layers.trails, layers.grid, layers.robots
(False, True, True)
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, replace

from ..errors import ConfigError

__all__ = ["Layers", "LAYER_NAMES", "LAYER_ALIASES"]

#: every layer a picture can switch, in drawing order (screen layers last)
LAYER_NAMES = ("map", "zones", "movables", "goals", "starts", "trails", "sensors", "events", "robots", "labels",
               "grid", "scale", "hud")
#: other names accepted by :meth:`Layers.parse`
LAYER_ALIASES = {"beams": "sensors", "rays": "sensors", "obstacles": "map", "names": "labels", "scalebar": "scale",
                 "objects": "movables"}


@dataclass
class Layers:
    """Which parts of the picture to draw (the world's, then the screen's)."""

    map: bool = True
    zones: bool = True
    movables: bool = True
    goals: bool = True
    starts: bool = False       # a dot where each robot started (pictures of a finished run)
    trails: bool = True
    sensors: bool = True
    events: bool = True
    robots: bool = True
    labels: bool = True
    grid: bool = False         # metric grid lines with their coordinates (view and videos)
    scale: bool = True         # a scale bar (view and videos)
    hud: bool = True           # the head-up display (view and videos)
    scan_style: str = "both"   # "rays", "points" or "both"
    max_rays: int = 0          # rays drawn per scan, evenly spread (0: every beam); hit dots: all
    max_markers: int = 2000    # newest event markers kept on screen

    def on(self) -> list[str]:
        """Names of the layers switched on, in :data:`LAYER_NAMES` order."""
        return [name for name in LAYER_NAMES if getattr(self, name)]

    def toggle(self, name: str) -> bool:
        """Switch one layer; returns its new state."""
        name = _canonical(name, key="layer")
        setattr(self, name, not getattr(self, name))
        return getattr(self, name)

    @classmethod
    def parse(cls, text: str | None, base: "Layers | None" = None, key: str = "--layers") -> "Layers":
        """Layers from ``"trails,beams,hud"`` (exactly those) or ``"-trails,+grid"`` (changes
        to ``base``, default :class:`Layers`); ``None`` or ``""`` gives ``base`` unchanged.

        Raises:
            ConfigError: an unknown layer name (with the closest known one), or plain names
                mixed with ``+``/``-`` changes.
        """
        layers = replace(base) if base is not None else cls()
        items = [item.strip() for item in (text or "").split(",") if item.strip()]
        if not items:
            return layers
        signed = [item[0] in "+-" for item in items]
        if any(signed) and not all(signed):
            raise ConfigError("expected either a list of layers (trails,beams,hud) or changes (+grid,-trails), "
                              "not both", key=key, found=repr(text))
        if not any(signed):
            for name in LAYER_NAMES:
                setattr(layers, name, False)
        for item in items:
            on = item[0] != "-"
            name = _canonical(item.lstrip("+-"), key=key)
            setattr(layers, name, on)
        return layers


def _canonical(name: str, key: str) -> str:
    name = name.strip().lower()
    name = LAYER_ALIASES.get(name, name)
    if name not in LAYER_NAMES:
        known = list(LAYER_NAMES) + list(LAYER_ALIASES)
        close = difflib.get_close_matches(name, known, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise ConfigError(f"unknown layer {name!r}{hint}; layers: {', '.join(LAYER_NAMES)} "
                          f"(beams = sensors)", key=key)
    return name



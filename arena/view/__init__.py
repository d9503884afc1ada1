"""pygame live view and off-screen rendering: watch, steer and record any scenario.

The picture comes from :class:`arena.draw.Scene`; this package implements its canvas with
pygame (:mod:`.canvas`), renders frames (:mod:`.renderer`) and runs the window
(:mod:`.app`); :mod:`arena.video` records videos with the same renderer and ``arena view``
(:mod:`arena.cli.view`) opens the window. pygame is imported when it is needed, so
``import arena.view`` works without pygame or a display; off-screen rendering needs no
display at all (SDL's dummy video driver).
"""

from __future__ import annotations

from .app import KEY_BINDINGS, LAYER_KEYS, WARPS, ViewApp
from .canvas import PygameCanvas, PygameMissing, ViewUnavailable, display_problem
from .renderer import Renderer, frame_size, render_screenshot

__all__ = ["Renderer", "PygameCanvas", "ViewApp", "render_screenshot", "frame_size", "KEY_BINDINGS", "LAYER_KEYS",
           "WARPS", "ViewUnavailable", "PygameMissing", "display_problem"]

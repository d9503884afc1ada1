"""The draw protocol: a :class:`Scene` walks a Simulation and emits primitives to a canvas.

Modules: :mod:`.style` (palette, robot colours, event markers), :mod:`.canvas` (the canvas
protocol, a recording canvas, the camera), :mod:`.scene` (what is drawn), :mod:`.wheels`
(a drive's wheels on screen), :mod:`.hud` (the head-up display's text).
"""

from __future__ import annotations

from .canvas import Call, Camera, Canvas, RecordingCanvas
from .hud import hud_lines
from .scene import Layers, Scene
from .style import EVENT_STYLES, PALETTE, ROBOT_COLORS, TOP_MARKERS, resolve_color, robot_color, shade
from .wheels import wheel_layout, wheel_pairs

__all__ = ["PALETTE", "ROBOT_COLORS", "EVENT_STYLES", "TOP_MARKERS", "Camera", "Canvas", "RecordingCanvas",
           "Call", "Layers", "Scene", "resolve_color", "robot_color", "shade", "hud_lines", "wheel_layout",
           "wheel_pairs"]

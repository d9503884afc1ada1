"""The draw protocol: a :class:`Scene` walks a Simulation and emits primitives to a canvas.

Modules: :mod:`.style` (palette, robot colours, event marks, fonts), :mod:`.layers` (what is
drawn, ``--layers``), :mod:`.canvas` (the canvas protocol, a recording canvas, the camera),
:mod:`.scene` (what is drawn), :mod:`.scale` (round lengths for scale bars and grids),
:mod:`.wheels` (a drive's wheels on screen), :mod:`.hud` (the head-up display's text).
"""

from __future__ import annotations

from .canvas import Call, Camera, Canvas, RecordingCanvas
from .hud import hud_lines, key_entries
from .layers import LAYER_NAMES, Layers
from .scale import grid_ticks, length_label, nice_length
from .scene import Scene, draw_path
from .style import (BEAM_ALPHA, EVENT_STYLES, FONT_FAMILIES, GOAL_MARK, HUD_FONT_PX, LABEL_FONT_PX, MARKER_KINDS,
                    PALETTE, ROBOT_COLORS, START_MARK, TOP_MARKERS, WAYPOINT_MARK, Mark, beam_color, contrast_text,
                    event_mark, legible_on, luminance, resolve_color, robot_color, series_color, shade, with_alpha)
from .wheels import wheel_layout, wheel_pairs

__all__ = ["PALETTE", "ROBOT_COLORS", "EVENT_STYLES", "TOP_MARKERS", "MARKER_KINDS", "Mark", "GOAL_MARK",
           "START_MARK", "WAYPOINT_MARK", "FONT_FAMILIES", "HUD_FONT_PX", "LABEL_FONT_PX", "BEAM_ALPHA", "Camera",
           "Canvas", "RecordingCanvas", "Call", "Layers", "LAYER_NAMES", "Scene", "draw_path", "resolve_color",
           "robot_color", "series_color", "shade", "with_alpha", "beam_color", "event_mark", "luminance", "legible_on", "legible_on", "contrast_ratio",
           "contrast_text", "nice_length", "length_label", "grid_ticks", "hud_lines", "key_entries", "wheel_layout", "wheel_pairs"]

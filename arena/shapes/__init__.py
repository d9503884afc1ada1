"""Shapes of obstacles, zones and robots, one registry keyed by the YAML ``type``.

Each module registers its class with ``@SHAPES.register(name, schema)``; see
:mod:`arena.shapes.base` for what a shape offers.
"""

from __future__ import annotations

from ..config.registry import SHAPES
from .base import Shape, convex_pieces
from .circle import Circle
from .polygon import Polygon
from .rect import Rect
from .line import Line

__all__ = ["SHAPES", "Shape", "Circle", "Rect", "Polygon", "Line", "convex_pieces"]

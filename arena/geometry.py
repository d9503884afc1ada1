"""Pose and frame helpers, and shapely <-> pymunk conversion.

>>> from math import pi
>>> round(wrap_angle(3 * pi), 12) == round(pi, 12)
True
>>> [round(v, 9) for v in body_to_world((1.0, 2.0, pi / 2), (1.0, 0.0))]
[1.0, 3.0]
"""

from __future__ import annotations

import math
from typing import Any, Iterable, NamedTuple

import numpy as np

__all__ = ["Pose", "wrap_angle", "body_to_world", "body_to_world_array", "world_to_body", "rotate",
           "polygon_rings"]


class Pose(NamedTuple):
    """A planar pose: position [m] and heading [rad], counter-clockwise from +x."""

    x: float
    y: float
    theta: float


def wrap_angle(a: float) -> float:
    """Wrap an angle to (-pi, pi]."""
    w = math.fmod(a + math.pi, 2.0 * math.pi)
    if w <= 0.0:
        w += 2.0 * math.pi
    return w - math.pi


def rotate(x: float, y: float, theta: float) -> tuple[float, float]:
    c, s = math.cos(theta), math.sin(theta)
    return (c * x - s * y, s * x + c * y)


def body_to_world(pose: tuple[float, float, float], point: tuple[float, float]) -> tuple[float, float]:
    """A point in the body frame of ``pose`` expressed in the world frame."""
    dx, dy = rotate(point[0], point[1], pose[2])
    return (pose[0] + dx, pose[1] + dy)


def body_to_world_array(pose: tuple[float, float, float], points: Any) -> np.ndarray:
    """``(N, 2)`` body-frame points of ``pose`` in the world frame.

    >>> body_to_world_array((1.0, 0.0, 0.0), [(0.5, 0.5), (0.0, 1.0)]).tolist()
    [[1.5, 0.5], [1.0, 1.0]]
    """
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    return np.column_stack((x + c * pts[:, 0] - s * pts[:, 1], y + s * pts[:, 0] + c * pts[:, 1]))


def world_to_body(pose: tuple[float, float, float], point: tuple[float, float]) -> tuple[float, float]:
    """A world point expressed in the body frame of ``pose``."""
    return rotate(point[0] - pose[0], point[1] - pose[1], -pose[2])


def polygon_rings(geom) -> Iterable[list[tuple[float, float]]]:
    """Every ring (exterior and holes) of a shapely Polygon or MultiPolygon, as point lists."""
    polys = getattr(geom, "geoms", [geom])
    for poly in polys:
        if poly.is_empty:
            continue
        yield list(poly.exterior.coords)
        for hole in poly.interiors:
            yield list(hole.coords)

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

__all__ = ["Pose", "wrap_angle", "angle_diff", "body_to_world", "body_to_world_array", "world_to_body", "rotate",
           "polygon_rings"]


class Pose(NamedTuple):
    """A planar pose: position [m] and heading [rad], counter-clockwise from +x."""

    x: float
    y: float
    theta: float


def wrap_angle(a: Any) -> Any:
    """Wrap an angle [rad] to (-pi, pi]; a sequence or numpy array wraps element by element.

    A float gives a float, an array (``scan.angles``) an array of the same shape, each element
    the same as wrapping it alone.

    >>> wrap_angle(-math.pi) == math.pi
    True
    >>> wrap_angle(np.array([0.5, 4.0, -7.0])).round(4).tolist()
    [0.5, -2.2832, -0.7168]
    """
    if isinstance(a, (float, int, np.generic)):
        w = math.fmod(a + math.pi, 2.0 * math.pi)
        if w <= 0.0:
            w += 2.0 * math.pi
        return w - math.pi
    w = np.fmod(np.asarray(a, dtype=float) + math.pi, 2.0 * math.pi)
    w = np.where(w <= 0.0, w + 2.0 * math.pi, w)
    return w - math.pi


def angle_diff(a: Any, b: Any) -> Any:
    """The signed angle from ``b`` to ``a``, wrapped to (-pi, pi]; element-wise on arrays.

    >>> round(angle_diff(math.radians(350), math.radians(10)), 6) == round(math.radians(-20), 6)
    True
    >>> angle_diff(np.array([0.0, 3.0]), np.array([0.5, -3.0])).round(4).tolist()
    [-0.5, -0.2832]
    """
    if isinstance(a, (float, int, np.generic)) and isinstance(b, (float, int, np.generic)):
        return wrap_angle(float(a) - float(b))
    return wrap_angle(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))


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

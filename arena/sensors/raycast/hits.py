"""What a ray cast returns (:class:`RayHits`) and the constants every part of the caster shares:
the kinds of thing a ray can hit, the primitive families in tie-breaking order, and the
thresholds that choose how moving geometry is indexed and how a scan is cast."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

NONE, STATIC, MOVABLE, ROBOT = 0, 1, 2, 3
#: moving geometry of at most this many primitives is tested in full rather than indexed
INDEX_MIN = 24
#: casts of at least this many rays from one origin sweep primitives instead of marching rays,
#: unless more than FAN_REACH primitives per ray are within reach
FAN_MIN = 32
FAN_REACH = 0.5
#: rays per kernel call of RayCaster.cast_many
BATCH_RAYS = 8192
KIND_NAMES = ("none", "static", "movable", "robot")

# primitive families, in tie-breaking order
_P_SSEG, _P_SCIRC, _P_DSEG, _P_DCIRC = 0, 1, 2, 3

class RayHits(NamedTuple):
    """Results of :meth:`RayCaster.cast`, one row per ray.

    ``ranges`` is ``inf`` where nothing is hit within the ray's max range; ``points`` and
    ``normals`` are NaN there. Normals are unit vectors facing the ray's origin. ``kinds``
    holds NONE/STATIC/MOVABLE/ROBOT; ``ids`` the static segment or circle index, the
    index in ``world.movables`` or the robot's index (-1 for no hit).
    """

    ranges: np.ndarray
    points: np.ndarray
    normals: np.ndarray
    kinds: np.ndarray
    ids: np.ndarray
    prims: np.ndarray      # primitive family (-1 none): 0 static seg, 1 static circle, 2/3 dynamic
    prim_ids: np.ndarray   # index within that family

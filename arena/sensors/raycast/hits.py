"""What a ray cast returns (:class:`RayHits`) and the constants every part of the caster shares:
the kinds of thing a ray can hit, the primitive families in tie-breaking order, and the
thresholds that choose how moving geometry is indexed and how a scan is cast, and the
turned beam table a batch of scans can be given as (:class:`Beams`)."""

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

class Beams(NamedTuple):
    """The directions of ``S`` scans as one table of ``R`` directions in the sensor frame,
    turned by each scan's heading: ray ``i`` of scan ``k`` points along
    ``(cos[k]·ux[i] - sin[k]·uy[i], sin[k]·ux[i] + cos[k]·uy[i])`` (a lidar's beams; see
    :meth:`RayCaster.cast_scans`)."""

    ux: np.ndarray     # (R,)
    uy: np.ndarray
    cos: np.ndarray    # (S,)
    sin: np.ndarray

    def turned(self) -> np.ndarray:
        """The ``(S * R, 2)`` world directions, scan after scan.

        >>> Beams(np.array([1.0, 0.0]), np.array([0.0, 1.0]), np.array([0.0]), np.array([1.0])).turned().tolist()
        [[0.0, 1.0], [-1.0, 0.0]]
        """
        c, s = self.cos[:, None], self.sin[:, None]
        out = np.empty((len(c), len(self.ux), 2))
        np.subtract(c * self.ux, s * self.uy, out=out[:, :, 0])
        np.add(s * self.ux, c * self.uy, out=out[:, :, 1])
        return out.reshape(-1, 2)


class RayHits(NamedTuple):
    """Results of :meth:`RayCaster.cast`, one row per ray.

    ``ranges`` is ``inf`` where nothing is hit within the ray's max range; ``points`` and
    ``normals`` are NaN there. Normals are unit vectors facing the ray's origin. ``kinds``
    holds NONE/STATIC/MOVABLE/ROBOT; ``ids`` the static segment or circle index, the
    index in ``world.movables`` or the robot's index (-1 for no hit). A cast without
    details (:meth:`RayCaster.cast_scans` with ``detail=False``) leaves every field but
    ``ranges`` None.
    """

    ranges: np.ndarray
    points: np.ndarray | None
    normals: np.ndarray | None
    kinds: np.ndarray | None
    ids: np.ndarray | None
    prims: np.ndarray | None      # primitive family (-1 none): 0 static seg, 1 static circle, 2/3 dynamic
    prim_ids: np.ndarray | None   # index within that family

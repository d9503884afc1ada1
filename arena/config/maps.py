"""Bitmap maps in ROS map_server semantics: the map file's schema and the image reader.

A world's ``map:`` is a path to a map_server YAML (``image``, ``resolution``, ``origin``,
thresholds) or the same keys inline; :func:`load_bitmap_map` reads the image into an
:class:`~arena.grid.OccupancyGrid` (unknown cells count as occupied).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from PIL import Image, UnidentifiedImageError

from ..grid import OccupancyGrid
from .defaults import DEFAULTS
from .schema import Ctx, Field, FilePath, Mapping, Number, Str, Vec
from .yamlio import load_file

__all__ = ["MAP_SCHEMA", "load_bitmap_map"]

MAP_SCHEMA = Mapping({
    "image": Field(FilePath(), doc="PNG/PGM image, relative to the map file"),
    "resolution": Field(Number(gt=0), doc="[m/pixel]"),
    "origin": Field(Vec(3), (0.0, 0.0, 0.0), "world pose of the lower-left pixel [x, y, yaw(rad)]"),
    "occupied_thresh": Field(Number(ge=0, le=1), DEFAULTS["occupied_thresh"]),
    "free_thresh": Field(Number(ge=0, le=1), DEFAULTS["free_thresh"]),
    "negate": Field(Number(integer=True, ge=0, le=1), DEFAULTS["negate"]),
    # "raw" (pixel value = occupancy 0-100, no thresholds) is not implemented: refuse it
    # rather than read the image with the wrong semantics
    "mode": Field(Str(("trinary", "scale")), "trinary",
                  "both give a boolean grid: unknown (between the thresholds) is occupied"),
}, name="map")


def load_bitmap_map(spec: Any, ctx: Ctx) -> OccupancyGrid:
    """Load a ROS map_server map (a path to its YAML, or the validated inline mapping)."""
    if not isinstance(spec, dict):
        path = spec
        raw = load_file(path, named_by=(ctx.file, ctx.path, ctx.line))
        spec = MAP_SCHEMA.check(raw, Ctx(file=str(path)))
        ctx = Ctx(file=str(path))
    if abs(spec["origin"][2]) > 1e-12:
        raise ctx.child("origin", {}).error("rotated maps are not supported: origin yaw must be 0",
                                            spec["origin"][2])
    if spec["free_thresh"] >= spec["occupied_thresh"]:
        raise ctx.child("free_thresh", {}).error("expected free_thresh < occupied_thresh",
                                                 spec["free_thresh"])
    try:
        with Image.open(spec["image"]) as img:
            img.load()
            mode = img.mode
            if mode in ("RGB", "RGBA", "P", "PA", "RGBX", "RGBa", "CMYK", "YCbCr", "LAB", "HSV"):
                # map_server averages the colour channels (not luminance, as convert("L") would)
                rgba = np.asarray(img.convert("RGBA"), dtype=np.float64)
                arr = np.stack([rgba[..., :3].mean(axis=2), rgba[..., 3]], axis=-1)
            else:
                arr = np.asarray(img.convert("LA") if mode == "LA" else img.convert("L"), dtype=np.float64)
    except (UnidentifiedImageError, OSError, SyntaxError, ValueError) as exc:
        raise ctx.child("image", {}).error(f"not a readable image: {spec['image']} ({exc.__class__.__name__})") from None
    if arr.ndim == 3:
        gray, alpha = arr[..., 0], arr[..., 1]
    else:
        gray, alpha = arr, None
    occ = gray / 255.0 if spec["negate"] else (255.0 - gray) / 255.0
    occupied = occ > spec["occupied_thresh"]
    free = occ < spec["free_thresh"]
    if alpha is not None:  # map_server treats transparent pixels as unknown
        free &= alpha > 0
        occupied &= alpha > 0
    cells = ~free  # unknown counts as occupied
    # image row 0 is the top; the grid keeps row 0 at the bottom
    return OccupancyGrid(np.ascontiguousarray(cells[::-1]), spec["resolution"],
                         (spec["origin"][0], spec["origin"][1]))

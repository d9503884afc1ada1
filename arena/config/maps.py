"""Bitmap maps in ROS map_server semantics: the map file's schema and the image reader.

A world's ``map:`` is a path to a map_server YAML (``image``, ``resolution``, ``origin``,
thresholds) or the same keys inline; :func:`load_bitmap_map` reads the image into an
:class:`~arena.grid.OccupancyGrid` (unknown cells count as occupied) in the map's own
coordinates: its lower-left pixel at ``origin``, whatever its sign.

A map file is read as map_server reads it: its documented keys (:data:`MAP_SCHEMA`) are
checked strictly, and a key map_server does not know either (navigation2's ``map_type``) is
ignored with a :class:`~arena.errors.ConfigWarning` naming it. An inline ``map:`` is part of
the scenario and as strict as the rest of it.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
from PIL import Image, UnidentifiedImageError

from ..errors import ConfigWarning
from ..grid import OccupancyGrid
from .defaults import DEFAULTS
from .schema import Ctx, Field, FilePath, Mapping, Number, Str, Vec
from .yamlio import YDict, load_file

__all__ = ["MAP_SCHEMA", "MAX_PIXELS", "load_bitmap_map", "map_file_keys"]

#: the largest map image read, in pixels (a 10,000 x 10,000 map): a bigger one is refused
#: before its pixels are decoded (a small PNG file can hold a huge image)
MAX_PIXELS = 100_000_000

MAP_SCHEMA = Mapping({
    "image": Field(FilePath(), doc="PNG/PGM image, relative to the map file"),
    "resolution": Field(Number(ge="0.1 mm/px", le="10 m/px"), doc="[m/pixel]"),
    "origin": Field(Vec(3), (0.0, 0.0, 0.0), "world pose of the lower-left pixel [x, y, yaw(rad)]"),
    "occupied_thresh": Field(Number(ge=0, le=1), DEFAULTS["occupied_thresh"]),
    "free_thresh": Field(Number(ge=0, le=1), DEFAULTS["free_thresh"]),
    "negate": Field(Number(integer=True, ge=0, le=1), DEFAULTS["negate"]),
    # "raw" (pixel value = occupancy 0-100, no thresholds) is not implemented: refuse it
    # rather than read the image with the wrong semantics
    "mode": Field(Str(("trinary", "scale")), "trinary",
                  "both give a boolean grid: unknown (between the thresholds) is occupied"),
}, name="map")


def map_file_keys(raw: Any, file: str) -> Any:
    """A map file's mapping without the keys map_server does not read, each named in a
    :class:`~arena.errors.ConfigWarning` (map_server ignores them too)."""
    if not isinstance(raw, dict):
        return raw
    unknown = [k for k in raw if k not in MAP_SCHEMA.fields]
    if not unknown:
        return raw
    names = ", ".join(repr(k) if not isinstance(k, str) else k for k in unknown)
    warnings.warn(f"{file}: ignored map key{'s' if len(unknown) > 1 else ''} {names} (not read by "
                  f"map_server either; known: {', '.join(MAP_SCHEMA.fields)})", ConfigWarning, stacklevel=3)
    known = YDict((k, v) for k, v in raw.items() if k in MAP_SCHEMA.fields)
    known.file, known.line = getattr(raw, "file", None), getattr(raw, "line", None)
    known.lines = {k: v for k, v in getattr(raw, "lines", {}).items() if k in known}
    return known


def _levels(count: int, scale: float, spec: dict) -> np.ndarray:
    """Whether each grey level ``i / scale`` (``i < count``) is free, by map_server's rule
    (p = (255 - v) / 255, or v / 255 negated; free iff p < free_thresh): a table the image's
    pixels index, the same floating-point arithmetic as per pixel."""
    gray = np.arange(count, dtype=np.float64) / scale
    occ = gray / 255.0 if spec["negate"] else (255.0 - gray) / 255.0
    return occ < spec["free_thresh"]


def load_bitmap_map(spec: Any, ctx: Ctx) -> OccupancyGrid:
    """Load a ROS map_server map (a path to its YAML, or the validated inline mapping)."""
    keys: Any = {}      # where the keys are, for the line of an error about one of them
    if not isinstance(spec, dict):
        path = spec
        raw = map_file_keys(load_file(path, named_by=(ctx.file, ctx.path, ctx.line)), str(path))
        spec = MAP_SCHEMA.check(raw, Ctx(file=str(path), line=getattr(raw, "line", None) or 1))
        ctx, keys = Ctx(file=str(path), line=getattr(raw, "line", None) or 1), raw
    if abs(spec["origin"][2]) > 1e-12:
        raise ctx.child("origin", keys).error(
            "rotated maps are not supported: origin yaw must be 0 (arena reads a map in its own "
            "axes; rotate the image instead)", spec["origin"][2])
    if spec["free_thresh"] >= spec["occupied_thresh"]:
        raise ctx.child("free_thresh", keys).error("expected free_thresh < occupied_thresh",
                                                 spec["free_thresh"])
    try:
        with Image.open(spec["image"]) as img:
            width, height = img.size      # read from the header: the pixels are not decoded yet
            if width * height > MAX_PIXELS:
                raise ctx.child("image", keys).error(
                    f"the image is {width} x {height} pixels, over the {MAX_PIXELS / 1e6:g} Mpx a map may have")
            img.load()
            mode = img.mode
            if mode in ("RGB", "RGBA", "P", "PA", "RGBX", "RGBa", "CMYK", "YCbCr", "LAB", "HSV"):
                # map_server averages the colour channels (not luminance, as convert("L") would):
                # the mean is (r + g + b) / 3, so the table is indexed by the channels' sum
                rgba = np.asarray(img.convert("RGBA"))
                level = rgba[..., 0].astype(np.int16) + rgba[..., 1] + rgba[..., 2]
                free_at, alpha = _levels(766, 3.0, spec), rgba[..., 3]
            elif mode == "LA":
                la = np.asarray(img.convert("LA"))
                level, alpha, free_at = la[..., 0], la[..., 1], _levels(256, 1.0, spec)
            else:
                level, alpha, free_at = np.asarray(img.convert("L")), None, _levels(256, 1.0, spec)
    except (UnidentifiedImageError, Image.DecompressionBombError, OSError, SyntaxError, ValueError) as exc:
        raise ctx.child("image", keys).error(f"not a readable image: {spec['image']} ({exc.__class__.__name__})") from None
    # unknown (neither free nor occupied) counts as occupied; so does a transparent pixel
    # (map_server: unknown); image row 0 is the top, the grid keeps row 0 at the bottom
    cells = ~free_at[level[::-1]]
    if alpha is not None:
        cells |= alpha[::-1] == 0
    return OccupancyGrid(np.ascontiguousarray(cells), spec["resolution"],
                         (spec["origin"][0], spec["origin"][1]))

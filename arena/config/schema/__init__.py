"""A small strict schema language for arena's YAML files.

A schema is built from :class:`Spec` objects; ``spec.check(value, ctx)`` returns the
validated, normalised value or raises :class:`~arena.errors.ConfigError` naming the file,
key path and line. Mappings reject unknown keys with a "did you mean" suggestion and fill
defaults. A key ending in ``_deg`` is read in degrees and stored without the suffix in
radians (``heading_deg: 90`` becomes ``heading: 1.5707...``).

>>> spec = Mapping({"beams": Field(Number(integer=True, gt=0)), "fov_deg": Field(Number(), 360.0)})
>>> out = spec.check({"beams": 8}, Ctx(file="robot.yaml", path="sensors[0]"))
>>> out["beams"], round(out["fov"], 6)
(8, 6.283185)
"""

from .containers import Either, Field, ListOf, Mapping, Nullable, Typed
from .numbers import INT_LIMIT, UNITS, Number, angle_deg, coordinate, quantity
from .spec import REQUIRED, AnyValue, Ctx, Spec, describe
from .values import Bool, FilePath, KeywordArgs, PlainData, Pose, Str, Vec

__all__ = [
    "REQUIRED", "Ctx", "Spec", "Field", "Number", "Bool", "Str", "Vec", "Pose", "ListOf",
    "FilePath", "AnyValue", "KeywordArgs", "Mapping", "Typed", "Either", "describe", "quantity",
    "UNITS", "INT_LIMIT", "coordinate", "angle_deg", "Nullable", "PlainData",
]

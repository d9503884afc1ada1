"""The typed scenario's common pieces: where a spec was read, building specs while validating,
and writing them back.

Every spec of a scenario (:mod:`.scenario`, :mod:`.world`, :mod:`.robot`) is a frozen
dataclass built by the schema as it validates (:class:`Build`), that knows where it was read
(:class:`Source`: file, line, key path) and writes itself back with ``to_dict()`` in the form
of the files (:func:`dump`: angles in degrees under their ``_deg`` keys, paths as text,
defaults left out), so :func:`arena.config.write_scenario` is loading in reverse.
"""

from __future__ import annotations

import math
from collections.abc import Mapping as AbcMapping
from dataclasses import dataclass, fields
from pathlib import Path
from types import MappingProxyType
from typing import Any, Callable, ClassVar, Iterator

from ..errors import ConfigError
from .schema import REQUIRED, Ctx, Either, FilePath, ListOf, Mapping, Pose as PoseSpec, Spec, Typed, Vec, describe

__all__ = ["Source", "Build", "Params", "dump", "spec_dict", "frozen"]


# where a value was read -------------------------------------------------------------------------

@dataclass(frozen=True)
class Source:
    """Where a spec was read: its file, line and key path (``robots[0].model``), and the line
    of each of its keys (``lines``), so an error about one key can point at it."""

    file: str | None = None
    line: int | None = None
    key: str = ""
    lines: tuple[tuple[Any, int], ...] = ()

    @classmethod
    def of(cls, ctx: Ctx, value: Any = None) -> "Source":
        lines = getattr(value, "lines", None)
        return cls(ctx.file, ctx.line, ctx.path, tuple(lines.items()) if isinstance(lines, dict) else ())

    def child(self, key: str) -> "Source":
        """The source of one key of this spec (its own line when the file gave one)."""
        line = dict(self.lines).get(key.split(".")[0].split("[")[0], self.line)
        return Source(self.file, line, f"{self.key}.{key}" if self.key else key)

    def error(self, message: str, found: Any = REQUIRED) -> ConfigError:
        """A :class:`~arena.errors.ConfigError` pointing here."""
        return ConfigError(message, file=self.file, key=self.key or None, line=self.line,
                           found=None if found is REQUIRED else describe(found))


class Build(Spec):
    """Validate with ``spec``, then make a typed value: ``make(checked, source)``."""

    def __init__(self, spec: Spec, make: Callable[[Any, Source], Any]) -> None:
        self.spec, self.make = spec, make

    @property
    def expected(self) -> str:  # type: ignore[override]
        return self.spec.expected

    def check(self, value: Any, ctx: Ctx) -> Any:
        return self.make(self.spec.check(value, ctx), Source.of(ctx, value))


# writing specs back -------------------------------------------------------------------------------

def _plain(value: Any) -> Any:
    if hasattr(value, "to_dict"):
        return value.to_dict()
    if isinstance(value, Path):
        return str(value)
    if isinstance(value, AbcMapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def _stored_default(key: str, default: Any) -> Any:
    """A field's default as the check stores it (a ``_deg`` default in radians)."""
    if key.endswith("_deg") and isinstance(default, (int, float)):
        return math.radians(default)
    return default


def dump(spec: Spec, value: Any) -> Any:
    """``value`` (validated by ``spec``) in the form of the files: the inverse of ``check``.

    >>> from arena.config.schema import Field, Number
    >>> dump(Mapping({"fov_deg": Field(Number(), 360.0), "beams": Field(Number())}),
    ...      {"fov": math.pi, "beams": 8})
    {'fov_deg': 180.0, 'beams': 8}
    """
    if value is None or hasattr(value, "to_dict"):
        return _plain(value)
    if isinstance(spec, Typed):
        schema = spec.registry()[value["type"]]
        return {"type": value["type"], **dump(schema, value)}
    if isinstance(spec, Mapping):
        out: dict[str, Any] = {}
        for key in spec.fields:
            f = spec._field(key)
            stored_key = key[:-4] if key.endswith("_deg") else key
            if stored_key not in value:
                continue
            stored = value[stored_key]
            if f.default is not REQUIRED and _same(stored, _stored_default(key, f.default)):
                continue
            if key.endswith("_deg") and stored is not None:
                out[key] = _degrees(stored)
            else:
                out[key] = dump(f.spec, stored)
        return out
    if isinstance(spec, ListOf):
        return [dump(spec.item, v) for v in value]
    if isinstance(spec, PoseSpec):
        return [float(value[0]), float(value[1]), math.degrees(value[2])]
    if isinstance(spec, Vec):
        return [float(v) for v in value]
    if isinstance(spec, Either):
        for option in spec.options:
            if isinstance(option, (Mapping, Typed)) and isinstance(value, AbcMapping):
                return dump(option, value)
            if isinstance(option, FilePath) and isinstance(value, Path):
                return str(value)
        return _plain(value)
    if isinstance(spec, Build):
        return dump(spec.spec, value)
    return _plain(value)


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    return type(a) is type(b) and a == b or (isinstance(a, float) and isinstance(b, (int, float))
                                             and not isinstance(b, bool) and a == float(b))


def _degrees(value: Any) -> Any:
    if isinstance(value, (list, tuple)):
        return [_degrees(v) for v in value]
    return math.degrees(value)


class Params(AbcMapping):
    """A read-only mapping of a plugin's validated keys, ``type`` among them (a drive's,
    sensor's or behaviour's spec, as controllers read it). A subclass names the ``registry``
    whose schemas read and write its keys; two specs are equal when type and keys are."""

    registry: ClassVar[Any]
    type: str
    params: MappingProxyType
    source: Any

    @classmethod
    def build(cls, checked: dict, source: Any) -> "Params":
        return cls(checked["type"], frozen({k: v for k, v in checked.items() if k != "type"}), source)

    def to_dict(self) -> dict[str, Any]:
        return {"type": self.type, **dump(self.registry.schemas()[self.type], dict(self.params))}

    def __eq__(self, other: object) -> bool:
        return isinstance(other, type(self)) and (self.type, dict(self.params)) == (other.type, dict(other.params))

    __hash__ = None  # type: ignore[assignment]

    def __getitem__(self, key: str) -> Any:
        if key == "type":
            return self.type
        return self.params[key]

    def __iter__(self) -> Iterator[str]:
        yield "type"
        yield from (k for k in self.params if k != "type")

    def __len__(self) -> int:
        return 1 + sum(1 for k in self.params if k != "type")


def frozen(mapping: Any) -> MappingProxyType:
    """A read-only view of a copy of ``mapping``."""
    return MappingProxyType(dict(mapping))


def spec_dict(spec: Any, schema: Mapping, skip: tuple[str, ...] = ()) -> dict[str, Any]:
    """A spec dataclass's fields in file form, through the schema that read them."""
    values = {f.name: getattr(spec, f.name) for f in fields(spec) if f.name != "source" and f.name not in skip}
    return dump(schema, values)

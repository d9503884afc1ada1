"""Specs made of specs: lists (:class:`ListOf`, with their length bounds), ``null`` or a
value (:class:`Nullable`), mappings with fixed keys (:class:`Mapping` of :class:`Field`),
mappings typed by a registry (:class:`Typed`) and alternatives (:class:`Either`)."""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass
from typing import Any, Callable, Mapping as TMapping

from ...errors import ConfigError
from .spec import REQUIRED, Ctx, Spec
from .values import FilePath, Str

__all__ = ["ListOf", "Nullable", "Field", "Mapping", "Typed", "Either"]


@dataclass
class ListOf(Spec):
    item: Spec
    min_len: int = 0
    max_len: int | None = None

    @property
    def expected(self) -> str:  # type: ignore[override]
        if self.max_len is not None:
            n = f"{self.min_len} to {self.max_len:,} "
        else:
            n = f"at least {self.min_len} " if self.min_len else ""
        return f"a list of {n}items, each {self.item.expected}"

    def check(self, value: Any, ctx: Ctx) -> Any:
        if not isinstance(value, list):
            raise self.fail(ctx, value)
        if len(value) < self.min_len or (self.max_len is not None and len(value) > self.max_len):
            # checked before any item: a list of a million items fails at once
            raise self.fail(ctx, value)
        return [self.item.check(v, ctx.child(i, value)) for i, v in enumerate(value)]


@dataclass
class Nullable(Spec):
    """``null`` (kept as ``None``) or a value of ``spec``."""

    spec: Spec

    @property
    def expected(self) -> str:  # type: ignore[override]
        return f"{self.spec.expected} or null"

    def check(self, value: Any, ctx: Ctx) -> Any:
        return None if value is None else self.spec.check(value, ctx)


@dataclass
class Field:
    """One key of a :class:`Mapping`: its spec, its default (or REQUIRED) and a doc line."""

    spec: Spec
    default: Any = REQUIRED
    doc: str = ""


@dataclass
class Mapping(Spec):
    """A mapping with a fixed set of keys; unknown keys are errors."""

    fields: TMapping[str, Field | Spec]
    name: str = "mapping"
    check_extra: Callable[[dict, Ctx], None] | None = None

    expected = "a mapping"

    def _field(self, key: str) -> Field:
        f = self.fields[key]
        return f if isinstance(f, Field) else Field(f)

    def check(self, value: Any, ctx: Ctx) -> Any:
        if not isinstance(value, dict):
            # the whole of a file that is not a mapping: its first line is the place
            where = ctx if ctx.line is not None or ctx.path else Ctx(ctx.file, ctx.path, getattr(value, "line", None) or 1)
            raise self.fail(where, value, f"a mapping with keys {', '.join(self.fields)}")
        for key in value:
            if key not in self.fields:
                hint = difflib.get_close_matches(str(key), [str(k) for k in self.fields], n=1)
                msg = f"unknown key {key!r}" + (f" (did you mean {hint[0]!r}?)" if hint else "")
                msg += f"; allowed: {', '.join(self.fields)}"
                raise ctx.child(key, value).error(msg)
        out: dict[str, Any] = {}
        for key in self.fields:
            f = self._field(key)
            if key in value:
                checked = f.spec.check(value[key], ctx.child(key, value))
            elif f.default is REQUIRED:
                # at the top of a file the context has no line: the mapping's own is the place
                where = ctx if ctx.line is not None else Ctx(ctx.file, ctx.path, getattr(value, "line", None))
                raise where.error(f"missing required key {key!r} ({f.spec.expected})")
            else:
                checked = f.default
            if key.endswith("_deg") and checked is not None:
                out[key[:-4]] = _to_radians(checked)
            else:
                out[key] = checked
        if self.check_extra is not None:
            self.check_extra(out, ctx)
        return out


def _to_radians(value: Any) -> Any:
    if isinstance(value, (list, tuple)):
        return type(value)(_to_radians(v) for v in value)
    return math.radians(value)


@dataclass
class Typed(Spec):
    """A mapping whose ``type`` key selects its schema from a registry.

    ``registry`` returns the current ``{type_name: Mapping}`` so plugins registered after
    this spec was built are found.
    """

    registry: Callable[[], TMapping[str, Mapping]]
    what: str = "type"

    @property
    def expected(self) -> str:  # type: ignore[override]
        return f"a mapping with a 'type' key (one of {', '.join(sorted(self.registry()))})"

    def check(self, value: Any, ctx: Ctx) -> Any:
        if not isinstance(value, dict):
            raise self.fail(ctx, value)
        if "type" not in value:
            raise ctx.error(f"missing required key 'type' (one of {', '.join(sorted(self.registry()))})")
        kind = value["type"]
        schemas = self.registry()
        if not isinstance(kind, str) or kind not in schemas:
            hint = difflib.get_close_matches(str(kind), list(schemas), n=1)
            raise ctx.child("type", value).error(
                f"unknown {self.what} {kind!r}" + (f" (did you mean {hint[0]!r}?)" if hint else "")
                + f"; known: {', '.join(sorted(schemas))}")
        schema = schemas[kind]
        fields = dict(schema.fields)
        fields["type"] = Field(Str())
        out = Mapping(fields, check_extra=schema.check_extra).check(value, ctx)
        return out


@dataclass
class Either(Spec):
    """The first of several specs that accepts the value (e.g. a path or an inline mapping)."""

    options: tuple[Spec, ...]
    expected_text: str = ""

    @property
    def expected(self) -> str:  # type: ignore[override]
        return self.expected_text or " or ".join(o.expected for o in self.options)

    def check(self, value: Any, ctx: Ctx) -> Any:
        errors: dict[int, ConfigError] = {}
        for i, option in enumerate(self.options):
            try:
                return option.check(value, ctx)
            except ConfigError as exc:
                errors[i] = exc
        if isinstance(value, dict):   # a mapping was meant: report what is wrong inside it
            for i, option in enumerate(self.options):
                if isinstance(option, (Mapping, Typed)):
                    raise errors[i]
        if isinstance(value, str) and value:
            for option in self.options:   # a path was meant: say the file is missing
                if isinstance(option, FilePath):
                    option.check(value, ctx)
        raise self.fail(ctx, value)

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

from __future__ import annotations

import difflib
import math
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping as TMapping

from ..errors import ConfigError
from .resources import resolve

__all__ = [
    "REQUIRED", "Ctx", "Spec", "Field", "Number", "Bool", "Str", "Vec", "Pose", "ListOf",
    "FilePath", "AnyValue", "KeywordArgs", "Mapping", "Typed", "Either", "describe", "quantity",
    "UNITS", "INT_LIMIT", "coordinate", "angle_deg", "Nullable", "PlainData",
]

REQUIRED: Any = object()


def describe(value: Any) -> str:
    """A short description of a found value for error messages."""
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return f"a list of {len(value)} items"
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) >= 10 ** 40:
        # repr() of a huge int is long (and past 4300 digits an error): give its size
        digits = int(abs(value).bit_length() * 0.30103) + 1
        return f"{'-' if value < 0 else ''}an integer of about {digits} digits"
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


@dataclass(frozen=True)
class Ctx:
    """Where a value sits: its file, key path, line and the directory relative paths use."""

    file: str | None = None
    path: str = ""
    line: int | None = None

    @property
    def base_dir(self) -> Path:
        return Path(self.file).parent if self.file and not self.file.startswith("<") else Path.cwd()

    def child(self, key: Any, container: Any) -> "Ctx":
        if isinstance(key, int):
            path = f"{self.path}[{key}]"
        else:
            path = f"{self.path}.{key}" if self.path else str(key)
        file = getattr(container, "file", None) or self.file
        line_of = getattr(container, "line_of", None)
        line = line_of(key) if line_of else None
        return Ctx(file=file, path=path, line=line if line is not None else self.line)

    def error(self, message: str, found: Any = REQUIRED) -> ConfigError:
        return ConfigError(message, file=self.file, key=self.path or None, line=self.line,
                           found=None if found is REQUIRED else describe(found))


class Spec:
    """Base of all specs: ``check`` validates and normalises one value."""

    expected = "a value"

    def check(self, value: Any, ctx: Ctx) -> Any:  # pragma: no cover - abstract
        raise NotImplementedError

    def fail(self, ctx: Ctx, value: Any, expected: str | None = None) -> ConfigError:
        return ctx.error(f"expected {expected or self.expected}", value)


class AnyValue(Spec):
    expected = "any value"

    def check(self, value: Any, ctx: Ctx) -> Any:
        return value


class KeywordArgs(Spec):
    """A mapping of keyword arguments (string keys, any values), e.g. a controller's params."""

    expected = "a mapping of keyword arguments"

    def check(self, value: Any, ctx: Ctx) -> Any:
        if not isinstance(value, dict) or not all(isinstance(k, str) for k in value):
            raise self.fail(ctx, value)
        return value if type(value) is not dict else dict(value)   # a mapping read from a file keeps its lines


# ---------------------------------------------------------------------------------- numbers

#: Unit symbols a bound may be written in (``Number(ge="1 mm", le="100 m")``): the SI unit the
#: value is stored in, and the factor from the symbol to it.
UNITS: dict[str, tuple[str, float]] = {
    "m": ("m", 1.0), "km": ("m", 1e3), "cm": ("m", 1e-2), "mm": ("m", 1e-3), "um": ("m", 1e-6),
    "µm": ("m", 1e-6),
    "kg": ("kg", 1.0), "t": ("kg", 1e3), "g": ("kg", 1e-3), "mg": ("kg", 1e-6),
    "s": ("s", 1.0), "ms": ("s", 1e-3), "us": ("s", 1e-6), "µs": ("s", 1e-6), "min": ("s", 60.0),
    "h": ("s", 3600.0),
    "Hz": ("Hz", 1.0), "kHz": ("Hz", 1e3), "MHz": ("Hz", 1e6),
    "m/s": ("m/s", 1.0), "mm/s": ("m/s", 1e-3), "km/h": ("m/s", 1 / 3.6),
    "m/s^2": ("m/s^2", 1.0), "rad": ("rad", 1.0), "rad/s": ("rad/s", 1.0), "rad/s^2": ("rad/s^2", 1.0),
    "deg": ("deg", 1.0), "deg/s": ("deg/s", 1.0),
    "N": ("N", 1.0), "kN": ("N", 1e3), "N*m": ("N*m", 1.0),
    "px": ("px", 1.0), "Mpx": ("px", 1e6), "m/px": ("m/px", 1.0), "mm/px": ("m/px", 1e-3),
    "%": ("%", 1.0),
}

_QUANTITY = re.compile(r"\s*([-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?)\s*([^\d\s].*?)?\s*")


def quantity(text: str) -> tuple[float, str | None]:
    """``"1 mm"`` → ``(0.001, "m")``: a number with an optional unit symbol, in SI units.

    >>> quantity("1 mm"), quantity("10 kHz"), quantity("100000")
    ((0.001, 'm'), (10000.0, 'Hz'), (100000.0, None))
    """
    m = _QUANTITY.fullmatch(text)
    if m is None or (m.group(2) is not None and m.group(2) not in UNITS):
        raise ValueError(f"not a quantity: {text!r} (a number and one of {', '.join(UNITS)})")
    number = float(m.group(1))
    if m.group(2) is None:
        return number, None
    unit, factor = UNITS[m.group(2)]
    return number * factor, unit


#: Integers beyond this magnitude are refused even where a spec sets no bound: every integer
#: arena reads (a seed, a count, a size) fits 64 bits, and a 400-digit one is a typo or an attack.
INT_LIMIT = 2 ** 63 - 1

# YAML 1.1 reads a float only with a dot and a signed exponent: 1e-3 and 1.0e3 are strings
_FLOAT_AS_TEXT = re.compile(r"([-+]?)(\d+)(?:\.(\d*))?[eE]([-+]?)(\d+)")


def _float_hint(value: str) -> str | None:
    """Why YAML read this number as a string, and how to write it (``1e-3`` → ``1.0e-3``)."""
    text = value.strip()
    m = _FLOAT_AS_TEXT.fullmatch(text)
    if m is None:
        return None
    sign, whole, frac, esign, exp = m.groups()
    if frac is not None and esign:
        return f"a number in quotes is a string: write {text} without quotes"
    return f"YAML 1.1 reads {text} as a string: write {sign}{whole}.{frac or '0'}e{esign or '+'}{exp}"


@dataclass
class Number(Spec):
    """A finite real (or integer) number with optional bounds.

    ``ge``/``le`` are inclusive bounds, ``gt``/``lt`` exclusive. A bound may be a number or a
    quantity with a unit (``"1 mm"``, ``"10 kHz"``, see :data:`UNITS`): the value is then
    read in that unit's SI base (metres, kilograms, seconds, hertz...), and messages give the
    bounds as written and the unit of the found value. Integers (``integer=True``) come back
    as ``int``; their magnitude is limited to :data:`INT_LIMIT`. NaN is never accepted, an
    infinity only with ``allow_inf``.

    >>> radius = Number(ge="1 mm", le="100 m")
    >>> radius.expected, radius.check(0.2, Ctx())
    ('a number >= 1 mm and <= 100 m', 0.2)
    >>> radius.check(1e-300, Ctx(file="r.yaml", path="radius", line=3))
    Traceback (most recent call last):
    ...
    arena.errors.ConfigError: r.yaml:3: radius: out of range: expected a number >= 1 mm and <= 100 m, found 1e-300 m
    """

    ge: float | str | None = None
    le: float | str | None = None
    gt: float | str | None = None
    lt: float | str | None = None
    integer: bool = False
    allow_inf: bool = False
    unit: str | None = None

    def __post_init__(self) -> None:
        self._labels: dict[str, str] = {}
        for name in ("ge", "le", "gt", "lt"):
            bound = getattr(self, name)
            if isinstance(bound, str):
                number, unit = quantity(bound)
                if unit is not None and self.unit is not None and unit != self.unit:
                    raise ValueError(f"bound {bound!r} is not in {self.unit}")
                self.unit = self.unit or unit
                self._labels[name] = " ".join(bound.split())
                setattr(self, name, number)
        for name in ("ge", "le", "gt", "lt"):
            if name not in self._labels and getattr(self, name) is not None:
                label = f"{getattr(self, name):g}"
                self._labels[name] = f"{label} {self.unit}" if self.unit else label

    @property
    def expected(self) -> str:  # type: ignore[override]
        kind = "an integer" if self.integer else "a number"
        ops = {"gt": ">", "ge": ">=", "lt": "<", "le": "<="}
        bounds = [f"{ops[name]} {self._labels[name]}" for name in ("gt", "ge", "lt", "le")
                  if name in self._labels]
        return kind + (" " + " and ".join(bounds) if bounds else "")

    def fail(self, ctx: Ctx, value: Any, expected: str | None = None) -> ConfigError:
        hint = _float_hint(value) if isinstance(value, str) else None
        if hint is not None:
            return ctx.error(f"expected {expected or self.expected}, found {describe(value)} ({hint})")
        return super().fail(ctx, value, expected)

    def _out_of_range(self, ctx: Ctx, value: Any, limit: str = "") -> ConfigError:
        found = describe(value) + (f" {self.unit}" if self.unit else "")
        return ConfigError(f"out of range: expected {self.expected}{limit}", file=ctx.file,
                           key=ctx.path or None, line=ctx.line, found=found)

    def check(self, value: Any, ctx: Ctx) -> Any:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.fail(ctx, value)
        # a Python int may have any number of digits: compare it exactly, never through float()
        is_float = isinstance(value, float)
        if self.integer and is_float and not value.is_integer() and not (self.allow_inf and math.isinf(value)):
            raise self.fail(ctx, value)
        if is_float and (math.isnan(value) or (math.isinf(value) and not self.allow_inf)):
            raise ctx.error(f"expected a finite number ({self.expected})", value)
        if ((self.ge is not None and value < self.ge) or (self.le is not None and value > self.le)
                or (self.gt is not None and value <= self.gt) or (self.lt is not None and value >= self.lt)):
            raise self._out_of_range(ctx, value)
        if is_float and math.isinf(value):
            return value
        if self.integer:
            number = int(value)
            if abs(number) > INT_LIMIT:
                raise self._out_of_range(ctx, value, " (and of magnitude below 2^63)")
            return number
        if not is_float and abs(value) > sys.float_info.max:
            raise self._out_of_range(ctx, value, " (and within the floating-point range, about 1.8e308)")
        return float(value)


class Bool(Spec):
    expected = "true or false"

    def check(self, value: Any, ctx: Ctx) -> Any:
        if not isinstance(value, bool):
            raise self.fail(ctx, value)
        return value


@dataclass
class Str(Spec):
    choices: tuple[str, ...] | None = None

    @property
    def expected(self) -> str:  # type: ignore[override]
        if self.choices:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        return "a string"

    def check(self, value: Any, ctx: Ctx) -> Any:
        if not isinstance(value, str):
            raise self.fail(ctx, value)
        if self.choices is not None and value not in self.choices:
            hint = difflib.get_close_matches(value, self.choices, n=1)
            raise ctx.error(f"expected {self.expected}" + (f" (did you mean {hint[0]!r}?)" if hint else ""),
                            value)
        return value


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


def coordinate() -> Number:
    """A world coordinate [m]: within 10 km of the origin (a world is at most 1 km wide)."""
    return Number(ge="-10 km", le="10 km")


def angle_deg() -> Number:
    """An angle in degrees, within 100 turns either way."""
    return Number(ge="-36000 deg", le="36000 deg")


_COORDINATE, _HEADING = coordinate(), angle_deg()


@dataclass
class Vec(Spec):
    """A fixed-length list of numbers, returned as a tuple of floats (by default
    coordinates: :func:`coordinate`)."""

    n: int
    item: Number = field(default_factory=coordinate)

    @property
    def expected(self) -> str:  # type: ignore[override]
        return f"a list of {self.n} numbers"

    def check(self, value: Any, ctx: Ctx) -> Any:
        if not isinstance(value, list) or len(value) != self.n:
            raise self.fail(ctx, value)
        return tuple(self.item.check(v, ctx.child(i, value)) for i, v in enumerate(value))


class Pose(Spec):
    """``[x, y, heading_deg]`` (or ``[x, y]``, heading 0) → ``(x, y, theta)`` in radians."""

    expected = "a pose [x, y, heading_deg]"

    def check(self, value: Any, ctx: Ctx) -> Any:
        if not isinstance(value, list) or len(value) not in (2, 3):
            raise self.fail(ctx, value)
        nums = [(_COORDINATE if i < 2 else _HEADING).check(v, ctx.child(i, value)) for i, v in enumerate(value)]
        heading = math.radians(nums[2]) if len(nums) == 3 else 0.0
        return (nums[0], nums[1], heading)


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
class PlainData(Spec):
    """Any YAML data (mappings with string keys, lists, strings, booleans, null, numbers),
    returned as plain ``dict``/``list`` values; numbers must be finite and within
    ``limit``, and the whole value at most ``max_items`` items.

    >>> PlainData().check({"a": [1, 2.5, None]}, Ctx())
    {'a': [1, 2.5, None]}
    """

    limit: float = 1e9
    max_items: int = 10_000
    expected = "plain data (mappings, lists, strings, booleans, finite numbers)"

    def check(self, value: Any, ctx: Ctx) -> Any:
        budget = [self.max_items]
        return self._plain(value, ctx, budget)

    def _plain(self, value: Any, ctx: Ctx, budget: list[int]) -> Any:
        budget[0] -= 1
        if budget[0] < 0:
            raise ctx.error(f"too much data: more than {self.max_items:,} items")
        if value is None or isinstance(value, (bool, str)):
            return str(value) if isinstance(value, str) else value
        if isinstance(value, (int, float)):
            return Number(ge=-self.limit, le=self.limit).check(value, ctx) if not isinstance(value, int) \
                else Number(integer=True, ge=-self.limit, le=self.limit).check(value, ctx)
        if isinstance(value, dict):
            out = {}
            for key, item in value.items():
                if not isinstance(key, str):
                    raise ctx.child(key, value).error("a key must be a string", key)
                out[key] = self._plain(item, ctx.child(key, value), budget)
            return out
        if isinstance(value, (list, tuple)):
            return [self._plain(item, ctx.child(i, value), budget) for i, item in enumerate(value)]
        raise self.fail(ctx, value)


@dataclass
class FilePath(Spec):
    """A path relative to the file that names it; it must exist. With ``shipped`` (a kind of
    :mod:`arena.config.resources`: ``"maps"``, ``"robots"``) it may also be a short name of a
    shipped file, and a missing file's error lists every place it looked."""

    must_exist: bool = True
    shipped: str | None = None
    expected = "a file path"

    def check(self, value: Any, ctx: Ctx) -> Any:
        if not isinstance(value, str) or not value:
            raise self.fail(ctx, value)
        if "\0" in value:
            raise ctx.error("a file path must not contain a null byte")
        if self.shipped is not None and self.must_exist:
            path = resolve(value, self.shipped, ctx.base_dir, file=ctx.file, key=ctx.path or None, line=ctx.line)
        else:
            path = Path(value)
            if not path.is_absolute():
                path = ctx.base_dir / path
        if self.must_exist and not path.is_file():
            if path.exists():   # a directory, a device, a FIFO: never opened
                raise ctx.error(f"not a regular file: {path}")
            raise ctx.error(f"file not found: {path}")
        return path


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

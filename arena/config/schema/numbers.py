"""Numbers in a schema: :class:`Number` with bounds written in units (:data:`UNITS`,
:func:`quantity`), the integer limit, and the common coordinate and angle specs."""

from __future__ import annotations

import math
import re
import sys
from dataclasses import dataclass
from typing import Any

from ...errors import ConfigError
from .spec import Ctx, Spec, describe

__all__ = ["UNITS", "quantity", "INT_LIMIT", "Number", "coordinate", "angle_deg"]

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


def coordinate() -> Number:
    """A world coordinate [m]: within 10 km of the origin (a world is at most 1 km wide)."""
    return Number(ge="-10 km", le="10 km")


def angle_deg() -> Number:
    """An angle in degrees, within 100 turns either way."""
    return Number(ge="-36000 deg", le="36000 deg")

"""Single values in a schema: booleans, strings (with choices), fixed-length vectors and
poses, plain data, keyword arguments and file paths."""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..resources import resolve
from .numbers import Number, angle_deg, coordinate
from .spec import Ctx, Spec

__all__ = ["Bool", "Str", "KeywordArgs", "Vec", "Pose", "PlainData", "FilePath"]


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


class KeywordArgs(Spec):
    """A mapping of keyword arguments (string keys, any values), e.g. a controller's params."""

    expected = "a mapping of keyword arguments"

    def check(self, value: Any, ctx: Ctx) -> Any:
        if not isinstance(value, dict) or not all(isinstance(k, str) for k in value):
            raise self.fail(ctx, value)
        return value if type(value) is not dict else dict(value)   # a mapping read from a file keeps its lines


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

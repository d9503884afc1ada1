"""The schema's base: where a value sits (:class:`Ctx`), the :class:`Spec` every check
derives from, and how a found value is described in an error message."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ...errors import ConfigError

__all__ = ["REQUIRED", "describe", "Ctx", "Spec", "AnyValue"]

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

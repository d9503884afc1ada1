"""Exceptions raised by arena.

Every problem with user input is a :class:`ConfigError` that names the file, the key path
(``robots[0].sensors[2].beams``), the line, what was expected and what was found, so that
the CLI can print it in one or two lines and exit with status 2.
"""

from __future__ import annotations

__all__ = ["ArenaError", "ConfigError", "ControllerError", "ConfigWarning"]


class ArenaError(Exception):
    """Base class of every error arena raises on purpose."""


class ConfigError(ArenaError):
    """Bad input: a scenario, world, robot, map or experiment that cannot be loaded.

    >>> e = ConfigError("expected a number", file="w.yaml", key="robots[0].pose", line=7,
    ...                 found="'abc'")
    >>> str(e)
    "w.yaml:7: robots[0].pose: expected a number, found 'abc'"
    """

    def __init__(
        self,
        message: str,
        *,
        file: str | None = None,
        key: str | None = None,
        line: int | None = None,
        found: str | None = None,
    ) -> None:
        self.message = message
        self.file = file
        self.key = key
        self.line = line
        self.found = found
        super().__init__(self._format())

    def _format(self) -> str:
        text = ""
        if self.file:    # no file: the value came from the command line or from Python
            text = self.file + (f":{self.line}" if self.line is not None else "") + ": "
        if self.key:
            text += f"{self.key}: "
        text += self.message
        if self.found is not None:
            text += f", found {self.found}"
        return text


class ControllerError(ArenaError):
    """A controller could not be loaded or was given a robot it cannot drive."""


class ConfigWarning(UserWarning):
    """Input arena reads but part of which it ignores (a map file's key map_server does not
    know): issued with :func:`warnings.warn`, naming the file and what was ignored."""

"""The ``arena`` command line: one module per family of sub-commands.

Each sub-command is a :class:`~arena.cli.registry.Command` registered under its name with
``@COMMANDS.register(name)``; :func:`main` builds the parser from what is registered and
handles every error the same way. Exit codes: 0 the work ran to its end (whatever the
robots' statuses), 1 a controller raised or a run failed, 2 bad input.
"""

from __future__ import annotations

from .main import build_parser, main

__all__ = ["main", "build_parser"]

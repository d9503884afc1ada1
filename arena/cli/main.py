"""``arena COMMAND ...``: the parser of every registered command, and one error handler."""

from __future__ import annotations

import argparse
import sys
import warnings
from typing import Any, Sequence

from ..drives.limits import LimitWarning
from .._version import __version__
from ..errors import ArenaError, ConfigError, ConfigWarning
from . import batch, bench, gallery, init, listing, report, run, view  # noqa: F401  (they register their commands)
from .registry import add_commands

__all__ = ["main", "build_parser"]

EPILOG = """\
first steps:
  arena run demo                  run the shipped demo headless and print a summary
  arena list worlds               the shipped scenarios (robots, controllers, sensors, ...)
  arena init my_robot             a starter scenario, robot and controller to edit
  arena COMMAND -h                a command's options
"""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="arena", description="2D robot simulator and arena game engine.",
                                     epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"arena {__version__}",
                        help="print the version and exit")
    add_commands(parser, required=False)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``arena`` with ``argv``; bad input is exit code 2, a failed run 1 (see :mod:`arena.cli`)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "command", None) is None:    # bare `arena`: the help, not an error
        parser.print_help()
        return 0
    with warnings.catch_warnings():
        warnings.showwarning = _show_warning(warnings.showwarning)
        return _run(args)


def _show_warning(default: Any) -> Any:
    """Print a :class:`~arena.errors.ConfigWarning` (or a robot's
    :class:`~arena.drives.limits.LimitWarning`) as the errors are printed, one line."""
    def show(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, (ConfigWarning, LimitWarning)):
            print(f"arena: warning: {message}", file=sys.stderr)
        else:
            default(message, category, filename, lineno, file, line)
    return show


def _run(args: argparse.Namespace) -> int:
    try:
        return int(args.command.run(args) or 0)
    except ConfigError as exc:
        print(f"arena: error: {exc}", file=sys.stderr)
        return 2
    except ArenaError as exc:
        print(f"arena: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("arena: interrupted", file=sys.stderr)
        return 130

"""The registry of ``arena`` sub-commands and the :class:`Command` they implement.

>>> import argparse
>>> from arena.config.registry import Registry
>>> commands = Registry("command")
>>> @commands.register("hello")
... class Hello(Command):
...     help = "say hello"
...     def arguments(self, parser):
...         parser.add_argument("name")
...     def run(self, args):
...         print(f"hello {args.name}")
...         return 0
>>> parser = argparse.ArgumentParser(prog="arena")
>>> add_commands(parser, commands)
>>> args = parser.parse_args(["hello", "world"])
>>> args.command.run(args)
hello world
0
"""

from __future__ import annotations

import argparse
from typing import ClassVar

from ..config.registry import Registry

__all__ = ["COMMANDS", "Command", "add_commands"]

#: ``arena`` sub-commands by name (the modules of :mod:`arena.cli` register theirs)
COMMANDS = Registry("command")


class Command:
    """One ``arena`` sub-command: ``help`` (one line), ``description`` (the ``-h`` text),
    :meth:`arguments` (its options) and :meth:`run` (its work; returns the exit code)."""

    help: ClassVar[str] = ""
    description: ClassVar[str | None] = None
    epilog: ClassVar[str | None] = None

    def arguments(self, parser: argparse.ArgumentParser) -> None:
        """Add the command's arguments to its parser."""

    def run(self, args: argparse.Namespace) -> int:
        raise NotImplementedError


def add_commands(parser: argparse.ArgumentParser, registry: Registry = COMMANDS, required: bool = True) -> None:
    """A sub-parser for every registered command; ``args.command`` is the command to run
    (unset when no command was given and ``required`` is false)."""
    sub = parser.add_subparsers(dest="command_name", required=required, metavar="COMMAND",
                                title="commands")
    for name in registry.names():
        command = registry.get(name)()
        p = sub.add_parser(name, help=command.help, description=command.description or command.help,
                           epilog=command.epilog,   # an epilog is laid out as written (key tables)
                           formatter_class=argparse.RawDescriptionHelpFormatter if command.epilog
                           else argparse.HelpFormatter)
        command.arguments(p)
        p.set_defaults(command=command)

"""``arena list KIND``: what arena ships (scenarios, robots, maps, experiments, controllers)
and what a file may name (drives, sensors, shapes, behaviours), one line each.

Descriptions come from where the things describe themselves: a YAML file's header comment
(or its ``description:``), a controller's class docstring, a plugin's module docstring (its
class docstring when the module holds several plugins).

>>> summary('''Bug 2 (McGough §4.3.2): leave the boundary where it meets the m-line
... closer to the goal.
...
... Details.''')
'Bug 2 (McGough §4.3.2): leave the boundary where it meets the m-line closer to the goal.'
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path
from typing import Callable

from ..config.registry import BEHAVIORS, DRIVES, SENSORS, SHAPES, Registry
from ..config.resources import shipped_dir, shipped_names
from ..config.yamlio import load_file
from ..controller import shipped_controllers
from ..errors import ConfigError
from ..report import print_table
from .registry import COMMANDS, Command

__all__ = ["List", "summary", "listing", "LISTS"]

_SENTENCE_END = re.compile(r"(?<=[.!?])\s+(?=[A-Z(`])")
_MAX = 100


def summary(text: str | None, limit: int = _MAX) -> str:
    """The first sentence of a docstring or comment's first paragraph, on one line."""
    if not text:
        return ""
    paragraph = re.split(r"\n\s*\n", text.strip(), maxsplit=1)[0]
    line = " ".join(paragraph.split())
    line = _SENTENCE_END.split(line, maxsplit=1)[0]
    line = line.replace("``", "`")
    if len(line) > limit:
        line = line[: limit - 1].rsplit(" ", 1)[0] + " …"
    return line


def _header_comment(path: Path) -> str:
    """The comment lines at the top of a YAML file, without the ``#``."""
    lines = []
    try:
        with open(path, encoding="utf-8") as fh:
            for raw in fh:
                stripped = raw.strip()
                if not stripped.startswith("#"):
                    break
                lines.append(stripped.lstrip("#").strip())
    except OSError:
        return ""
    return "\n".join(lines)


def _file_summary(path: Path) -> str:
    text = _header_comment(path)
    if not text:
        try:
            doc = load_file(path)
        except ConfigError:
            return "(does not load)"
        text = doc.get("description") if isinstance(doc, dict) else None
    return summary(text)


def _files(kind: str) -> Callable[[], list[tuple[str, str]]]:
    def rows() -> list[tuple[str, str]]:
        root = shipped_dir(kind)
        return [(name, _file_summary(root / f"{name}.yaml")) for name in shipped_names(kind)]
    return rows


def _controllers() -> list[tuple[str, str]]:
    return [(name, summary(cls.__doc__) or summary(sys.modules[cls.__module__].__doc__))
            for name, cls in shipped_controllers().items()]


def _plugins(registry: Registry) -> Callable[[], list[tuple[str, str]]]:
    def rows() -> list[tuple[str, str]]:
        classes = {name: registry.get(name) for name in registry.names()}
        per_module: dict[str, int] = {}
        for cls in classes.values():
            per_module[cls.__module__] = per_module.get(cls.__module__, 0) + 1
        out = []
        for name, cls in classes.items():
            module_doc = sys.modules[cls.__module__].__doc__
            own = per_module[cls.__module__] == 1 and module_doc
            out.append((name, summary(module_doc if own else cls.__doc__) or summary(cls.__doc__)))
        return out
    return rows


#: what `arena list` can list: kind -> (the rows' heading, how to get the rows, how to use one)
LISTS: dict[str, tuple[str, Callable[[], list[tuple[str, str]]], str]] = {
    "worlds": ("scenario", _files("worlds"), "arena run NAME, or `world: NAME` in a scenario"),
    "robots": ("robot model", _files("robots"), "`model: NAME` in a scenario's robot"),
    "controllers": ("controller", _controllers, "`controller: NAME` in a scenario's robot, or arena compare "
                                                "--controllers NAME,..."),
    "experiments": ("experiment", _files("experiments"), "arena batch NAME"),
    "maps": ("map", _files("maps"), "`map: NAME` in a scenario's world"),
    "drives": ("drive type", _plugins(DRIVES), "`drive: {type: NAME, ...}` in a robot model"),
    "sensors": ("sensor type", _plugins(SENSORS), "`sensors: [{type: NAME, ...}]` in a robot model"),
    "shapes": ("shape type", _plugins(SHAPES), "`{type: NAME, ...}` for an obstacle, a zone or a robot's shape"),
    "behaviors": ("behaviour type", _plugins(BEHAVIORS), "`behavior: {type: NAME, ...}` on an obstacle, or on a "
                                                          "robot instead of a controller"),
}


def listing(kind: str) -> list[tuple[str, str]]:
    """``(name, one-line description)`` of everything of ``kind`` (a key of :data:`LISTS`).

    >>> dict(listing("drives"))["differential"]
    'Differential drive (McGough §3.12): two fixed wheels on an axle of length 2L.'
    """
    return LISTS[kind][1]()


@COMMANDS.register("list")
class List(Command):
    help = ("list the shipped scenarios, robots, controllers, maps, experiments; drives, sensors, shapes, "
            "behaviors")
    description = ("List what arena ships and what a file may name, one line each; a shipped file is "
                   "named by the short name in the first column.")

    def arguments(self, p: argparse.ArgumentParser) -> None:
        p.add_argument("kind", nargs="?", choices=list(LISTS), metavar="KIND",
                       help="what to list: " + ", ".join(LISTS) + " (default: how many of each)")

    def run(self, args: argparse.Namespace) -> int:
        if args.kind is None:
            print_table(("kind", "count", "use"), [(kind, str(len(rows())), use)
                                                   for kind, (_, rows, use) in LISTS.items()])
            print("\narena list KIND lists them")
            return 0
        heading, rows, use = LISTS[args.kind]
        print_table((heading, "description"), rows())
        print(f"\nuse: {use}")
        return 0

"""YAML reading that remembers where every value came from, and refuses what it cannot bound.

Mappings load as :class:`YDict` and sequences as :class:`YList`; both know their file and
the line of each key or item, so validation errors can point at the exact line.

>>> d = loads("a: 1\\nb:\\n  - 2\\n  - 3\\n", file="x.yaml")
>>> d.line_of("b"), d["b"].line_of(1)
(2, 4)

The reader is strict, and every problem is a :class:`~arena.errors.ConfigError` with the
file and line (and, past parsing, the key path):

- Plain YAML only: mappings, lists, strings, numbers, booleans and null. Explicit tags of
  those kinds are checked (``!!int x`` is an error, not a ``ValueError``); any other tag
  (``!!binary``, ``!!set``, ``!!timestamp``, ``!foo``) is refused. A date such as
  ``2024-01-01`` reads as a string.
- YAML merge keys work (``{<<: *base, border: false}``: the mapping's own keys win);
  a key given twice in the same mapping is an error.
- Bounded: nesting at most :data:`MAX_DEPTH` levels, aliases may add at most
  :data:`MAX_ALIAS_EXPANSION` values to a document (a "billion laughs" file is an error, not
  a hang of whatever walks the loaded document later), files at most :data:`MAX_FILE_BYTES`;
  only regular files are read (a directory, ``/dev/zero``, ``/dev/stdin`` or a FIFO is
  refused before it is opened), as UTF-8.
- A file named by another (``world: w.yaml``, ``model: r.yaml``, a map) must be a YAML file
  (``.yaml``/``.yml``), so an error never quotes the content of a file that is not one.

libyaml (``yaml.CParser``) parses when PyYAML has it, the pure-Python parser otherwise; a
document libyaml refuses is parsed again by the pure parser, so values, errors and line
numbers are the same either way (the tests check this on every shipped file).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml
from yaml.nodes import Node

from ...errors import ConfigError
from .bounds import MAX_ALIAS_EXPANSION, MAX_DEPTH, _check_graph
from . import parser
from .files import MAX_FILE_BYTES, YAML_SUFFIXES, read_yaml_text
from .parser import HAVE_LIBYAML, _compose_pure
from .values import YDict, YList, _Builder

__all__ = ["YDict", "YList", "load_file", "loads", "read_yaml_text", "MAX_DEPTH", "MAX_ALIAS_EXPANSION",
           "MAX_FILE_BYTES", "YAML_SUFFIXES", "HAVE_LIBYAML"]

# Text where libyaml and the pure parser disagree (libyaml takes tabs after a value, a
# byte-order mark inside the text, a comment right after a block scalar's header, and reads
# tags its own way; in a flow collection the pure parser ends a plain scalar at "?"): the
# pure parser reads it, as it always has.
_PURE_ONLY = re.compile(r"\t|.\ufeff|[|>][-+0-9]*#|(?:^|[\s\[\]{},:?-])!|\S\?", re.DOTALL)


def _compose(text: str, file: str | None, pure: bool = False) -> Node | None:
    """The document's node graph: libyaml's when it can, else (and for errors) the pure parser's."""
    if pure or not HAVE_LIBYAML or _PURE_ONLY.search(text):
        return _compose_pure(text, file)
    composer = parser._CComposer(text)
    try:
        return composer.get_single_node()
    except (yaml.YAMLError, RecursionError):
        pass   # the pure parser says what is wrong, in the words it always has
    finally:
        composer.dispose()
    return _compose_pure(text, file)


def loads(text: str, file: str | None = None, *, pure: bool = False) -> Any:
    """Parse YAML text; every problem becomes a :class:`ConfigError` with file and line.

    ``pure=True`` uses the pure-Python parser even when libyaml is there (for tests).
    """
    root = _compose(text, file, pure=pure)
    if root is None:
        return None
    try:
        _check_graph(root, file)
        return _Builder(file)(root)
    except ConfigError:
        if pure or not HAVE_LIBYAML:
            raise
    # a problem found in what libyaml read: say it as the pure parser does (a tag libyaml takes
    # may be a syntax error to it)
    return loads(text, file, pure=True)


def load_file(path: str | Path, *, named_by: tuple[str | None, str | None, int | None] = (None, None, None),
              pure: bool = False) -> Any:
    """Read and parse a YAML file (:func:`read_yaml_text`, then :func:`loads`).

    ``named_by`` is ``(file, key, line)`` of the reference to this file, used in the error.
    """
    text = read_yaml_text(path, named_by=named_by)
    return loads(text, file=str(path), pure=pure)

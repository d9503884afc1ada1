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

import os
import re
import stat
from pathlib import Path
from typing import Any

import yaml
from yaml.composer import Composer
from yaml.constructor import SafeConstructor
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode
from yaml.parser import Parser
from yaml.reader import Reader
from yaml.resolver import Resolver
from yaml.scanner import Scanner

from ..errors import ConfigError

__all__ = ["YDict", "YList", "load_file", "loads", "read_yaml_text", "MAX_DEPTH", "MAX_ALIAS_EXPANSION",
           "MAX_FILE_BYTES", "YAML_SUFFIXES", "HAVE_LIBYAML"]

#: Deepest nesting of lists and mappings a document may have (scenarios need about 8).
MAX_DEPTH = 100
#: Values that aliases may add to a document beyond its own nodes (a robot model shared by
#: a thousand robots adds some 50,000; a "billion laughs" file, 10^9).
MAX_ALIAS_EXPANSION = 1_000_000
#: Largest YAML file read [bytes]: 10,000 obstacles (as many as a world may have) take about
#: 0.75 MB, a thousand robots with inline models less; a bigger file would take tens of seconds
#: to read before the list bounds could refuse it.
MAX_FILE_BYTES = 2 * 2 ** 20
#: Suffixes of the files a YAML file may include.
YAML_SUFFIXES = (".yaml", ".yml")

try:
    from yaml.cyaml import CParser
    HAVE_LIBYAML = True
except ImportError:   # PyYAML built without libyaml: the pure parser does it all
    HAVE_LIBYAML = False

_T = "tag:yaml.org,2002:"
_NULL, _BOOL, _INT, _FLOAT, _STR = _T + "null", _T + "bool", _T + "int", _T + "float", _T + "str"
_SEQ, _MAP, _MERGE = _T + "seq", _T + "map", _T + "merge"
_SCALAR_KINDS = {_NULL: "null", _BOOL: "true or false", _INT: "an integer", _FLOAT: "a number", _STR: "a string"}


class YDict(dict):
    """A dict loaded from YAML, with its file and the line of each key."""

    file: str | None = None
    line: int | None = None

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.lines: dict[Any, int] = {}

    def line_of(self, key: Any) -> int | None:
        return self.lines.get(key, self.line)


class YList(list):
    """A list loaded from YAML, with its file and the line of each item."""

    file: str | None = None
    line: int | None = None

    def __init__(self, *args: Any) -> None:
        super().__init__(*args)
        self.lines: list[int | None] = []

    def line_of(self, index: int) -> int | None:
        if 0 <= index < len(self.lines):
            return self.lines[index]
        return self.line


# ------------------------------------------------------------------------------------- parsing

_IMPLICIT = {   # YAML 1.1's implicit types without timestamps (a date stays a string) and "="
    first: [(tag, regexp) for tag, regexp in resolvers if tag not in (_T + "timestamp", _T + "value")]
    for first, resolvers in Resolver.yaml_implicit_resolvers.items()}
_RESOLVED: dict[str, str] = {}   # plain scalar -> tag: scenario files repeat their values


class _Resolver(Resolver):
    """PyYAML's resolver with :data:`_IMPLICIT`, memoised (and no path resolvers)."""

    yaml_implicit_resolvers = _IMPLICIT

    def descend_resolver(self, current_node: Any, current_index: Any) -> None:
        pass

    def ascend_resolver(self) -> None:
        pass

    def resolve(self, kind: Any, value: Any, implicit: Any) -> str:
        if kind is ScalarNode:
            if not implicit[0]:
                return _STR
            tag = _RESOLVED.get(value)
            if tag is None:
                tag = _STR
                for candidate, regexp in _IMPLICIT.get(value[:1], ()):
                    if regexp.match(value):
                        tag = candidate
                        break
                if len(_RESOLVED) < 100_000:
                    _RESOLVED[value] = tag
            return tag
        return _SEQ if kind is SequenceNode else _MAP


class _PureComposer(Reader, Scanner, Parser, Composer, _Resolver):
    def __init__(self, text: str) -> None:
        Reader.__init__(self, text)
        Scanner.__init__(self)
        Parser.__init__(self)
        Composer.__init__(self)
        _Resolver.__init__(self)


if HAVE_LIBYAML:
    class _CComposer(CParser, _Resolver):  # type: ignore[misc]
        def __init__(self, text: str) -> None:
            CParser.__init__(self, text)
            _Resolver.__init__(self)


def _syntax_error(exc: yaml.YAMLError, file: str | None) -> ConfigError:
    if isinstance(exc, yaml.MarkedYAMLError):
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        return ConfigError(f"malformed YAML: {exc.problem or exc}", file=file, line=line)
    return ConfigError(f"malformed YAML: {exc}".replace("\n", " "), file=file)


def _compose_pure(text: str, file: str | None) -> Node | None:
    try:
        composer = _PureComposer(text)   # the reader rejects control characters here
    except yaml.YAMLError as exc:
        raise _syntax_error(exc, file) from None
    try:
        return composer.get_single_node()
    except yaml.YAMLError as exc:
        raise _syntax_error(exc, file) from None
    except RecursionError:
        raise ConfigError(f"nested deeper than {MAX_DEPTH} levels", file=file,
                          line=composer.get_mark().line + 1) from None
    except (ValueError, TypeError, IndexError, KeyError) as exc:   # PyYAML bugs, e.g. "\U00110000"
        raise ConfigError(f"malformed YAML: {exc}", file=file, line=composer.get_mark().line + 1) from None
    finally:
        composer.dispose()


# Text where libyaml and the pure parser disagree (libyaml takes tabs after a value, a
# byte-order mark inside the text, a comment right after a block scalar's header, and reads
# tags its own way; in a flow collection the pure parser ends a plain scalar at "?"): the
# pure parser reads it, as it always has.
_PURE_ONLY = re.compile(r"\t|.\ufeff|[|>][-+0-9]*#|(?:^|[\s\[\]{},:?-])!|\S\?", re.DOTALL)


def _compose(text: str, file: str | None, pure: bool = False) -> Node | None:
    """The document's node graph: libyaml's when it can, else (and for errors) the pure parser's."""
    if pure or not HAVE_LIBYAML or _PURE_ONLY.search(text):
        return _compose_pure(text, file)
    composer = _CComposer(text)
    try:
        return composer.get_single_node()
    except (yaml.YAMLError, RecursionError):
        pass   # the pure parser says what is wrong, in the words it always has
    finally:
        composer.dispose()
    return _compose_pure(text, file)


def _line(node: Node) -> int:
    return node.start_mark.line + 1


def _check_graph(root: Node, file: str | None) -> None:
    """Refuse recursive aliases, nesting past MAX_DEPTH and aliases expanding past the budget.

    One iterative walk over the distinct lists and mappings. The size of a node is the number
    of values it stands for once aliases are expanded, its height the depth of that expansion:
    what any later walk of the loaded data (validation, JSON) visits and how deep it recurses.
    """
    if isinstance(root, ScalarNode):
        return
    size: dict[int, int] = {}
    height: dict[int, int] = {}
    own = 0
    stack: list[tuple[Node, bool]] = [(root, False)]
    active: set[int] = set()
    while stack:
        node, done = stack.pop()
        key = id(node)
        children = node.value if isinstance(node, SequenceNode) else [n for pair in node.value for n in pair]
        if done:
            active.discard(key)
            total, deepest = 1, 0
            for child in children:
                if isinstance(child, ScalarNode):
                    total += 1
                    deepest = deepest or 1
                else:
                    total += size[id(child)]
                    deepest = max(deepest, height[id(child)])
            size[key] = total
            height[key] = deepest + 1
            if deepest >= MAX_DEPTH:
                raise ConfigError(f"nested deeper than {MAX_DEPTH} levels", file=file, line=_line(node))
            if total > own + MAX_ALIAS_EXPANSION:
                raise ConfigError(f"aliases expand this document past {MAX_ALIAS_EXPANSION:,} extra values "
                                  "(a 'billion laughs' file?)", file=file, line=_line(node))
            continue
        if key in size:
            continue
        if key in active:
            raise ConfigError("a recursive alias: this list or mapping contains itself", file=file,
                              line=_line(node))
        own += 1 + len(children)
        active.add(key)
        stack.append((node, True))
        for child in reversed(children):
            if not isinstance(child, ScalarNode) and id(child) not in size:
                stack.append((child, False))


# ------------------------------------------------------------------------------------ building

def _tag_text(tag: str) -> str:
    return "!!" + tag[len(_T):] if tag.startswith(_T) else tag


_PLAIN_INT = re.compile(r"[-+]?(?:0|[1-9][0-9]*)")
_PLAIN_FLOAT = re.compile(r"[-+]?[0-9]+\.[0-9]*(?:[eE][-+][0-9]+)?")
_KIND_OF = {ScalarNode: "a single value", SequenceNode: "a list", MappingNode: "a mapping"}


class _BuildError(Exception):
    """A problem at a node; the key path is put together on the way up (only when it fails)."""

    def __init__(self, message: str, node: Node) -> None:
        self.message, self.node, self.keys = message, node, []


class _Builder:
    """Turns a checked node graph into YDict/YList/scalars that know their lines."""

    def __init__(self, file: str | None) -> None:
        self.file = file
        self.memo: dict[int, Any] = {}       # an aliased list or mapping is built once and shared
        self.scalars = SafeConstructor()

    def __call__(self, root: Node) -> Any:
        try:
            return self.build(root)
        except _BuildError as exc:
            path = ""
            for key in reversed(exc.keys):
                path += f"[{key}]" if isinstance(key, int) and not isinstance(key, bool) else (
                    f".{key}" if path else str(key))
            raise ConfigError(exc.message, file=self.file, key=path or None, line=_line(exc.node)) from None

    def build(self, node: Node) -> Any:
        tag = node.tag
        if isinstance(node, ScalarNode):
            if tag == _STR:
                return node.value
            if tag in _SCALAR_KINDS:
                return self.scalar(node)
        else:
            out = self.memo.get(id(node))
            if out is not None:
                return out
            if tag == _MAP and isinstance(node, MappingNode):
                return self.mapping(node)
            if tag == _SEQ and isinstance(node, SequenceNode):
                return self.sequence(node)
        if tag not in _SCALAR_KINDS and tag not in (_MAP, _SEQ):
            raise _BuildError(f"unsupported YAML tag {_tag_text(tag)}: arena reads plain mappings, lists, "
                              "strings, numbers, true/false and null", node)
        wanted = {_MAP: "a mapping", _SEQ: "a list"}.get(tag, "a single value")
        raise _BuildError(f"{_tag_text(tag)} needs {wanted}, found {_KIND_OF[type(node)]}", node)

    def scalar(self, node: ScalarNode) -> Any:
        tag, value = node.tag, node.value
        try:
            if tag == _FLOAT:
                # the common spelling directly; .inf, 1_000.5, 1:30.0... as PyYAML reads them
                return float(value) if _PLAIN_FLOAT.fullmatch(value) else self.scalars.construct_yaml_float(node)
            if tag == _INT:
                return int(value) if _PLAIN_INT.fullmatch(value) else self.scalars.construct_yaml_int(node)
            if tag == _NULL:
                return None
            return self.scalars.bool_values[value.lower()]
        except (ValueError, KeyError, TypeError, OverflowError, IndexError):
            if tag == _INT and len(value) > 1000:   # Python reads at most 4300 digits
                raise _BuildError(f"an integer of {len(value)} digits is too long", node) from None
            text = value if len(value) <= 40 else value[:37] + "..."
            raise _BuildError(f"cannot read {text!r} as {_SCALAR_KINDS[tag]} ({_tag_text(tag)})", node) from None

    def sequence(self, node: SequenceNode) -> YList:
        out = YList()
        out.file = self.file
        out.line = node.start_mark.line + 1
        self.memo[id(node)] = out
        lines = out.lines
        i = 0
        try:
            for i, item in enumerate(node.value):
                out.append(self.build(item))
                lines.append(item.start_mark.line + 1)
        except _BuildError as exc:
            exc.keys.append(i)
            raise
        return out

    def mapping(self, node: MappingNode) -> YDict:
        out = YDict()
        out.file = self.file
        out.line = node.start_mark.line + 1
        self.memo[id(node)] = out
        lines = out.lines
        if any(k.tag == _MERGE for k, _ in node.value):
            merged, own = self.pairs(node)
        else:
            merged, own = (), node.value
        for pairs, strict in ((merged, False), (own, True)):
            seen: set = set()
            for key_node, value_node in pairs:
                key = self.build(key_node)
                try:
                    hash(key)
                except TypeError:
                    raise _BuildError("mapping keys must be plain scalars", key_node) from None
                if strict:
                    if key in seen:
                        raise _BuildError(f"duplicate key {key!r}", key_node)
                    seen.add(key)
                try:
                    out[key] = self.build(value_node)
                except _BuildError as exc:
                    exc.keys.append(key)
                    raise
                lines[key] = key_node.start_mark.line + 1
        return out

    def pairs(self, node: MappingNode) -> tuple[list, list]:
        """(merged pairs, in the order they apply; the mapping's own pairs) of ``node``."""
        merged: list = []
        own: list = []
        for key_node, value_node in node.value:
            if key_node.tag != _MERGE:
                own.append((key_node, value_node))
                continue
            if isinstance(value_node, MappingNode):
                sources = [value_node]
            elif isinstance(value_node, SequenceNode) and all(isinstance(s, MappingNode) for s in value_node.value):
                sources = value_node.value
            else:
                raise _BuildError("a merge key (<<) takes a mapping or a list of mappings", value_node)
            for source in reversed(sources):    # the first source listed wins
                sub_merged, sub_own = self.pairs(source)
                merged.extend(sub_merged + sub_own)
        return merged, own


# ---------------------------------------------------------------------------------- entry points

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


_KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
          (stat.S_ISFIFO, "a named pipe (FIFO)"), (stat.S_ISSOCK, "a socket"))


def _kind(mode: int) -> str:
    for test, name in _KINDS:
        if test(mode):
            return name
    return "not a regular file"


def read_yaml_text(path: str | Path, *, named_by: tuple[str | None, str | None, int | None] = (None, None, None),
                   max_bytes: int = MAX_FILE_BYTES) -> str:
    """The text of a YAML file: a regular file of at most ``max_bytes``, in UTF-8.

    ``named_by`` is ``(file, key, line)`` of the reference to this file; when given (an
    include), the file must end in ``.yaml`` or ``.yml``. Errors name the referring file
    and key, or the file itself.
    """
    include = named_by[0] is not None or named_by[1] is not None
    text_path = os.fspath(path)
    shown = text_path.replace("\0", "\\0")
    # an include's error names the file and key that name it, and the included path; a
    # file's own error names the file
    where = {"file": named_by[0], "key": named_by[1], "line": named_by[2]} if include else {"file": shown}
    subject = f"cannot read {shown}: " if include else ""
    if "\0" in text_path:
        raise ConfigError("a file path must not contain a null byte", **where)
    path = Path(text_path)
    if include and path.suffix.lower() not in YAML_SUFFIXES:
        raise ConfigError(f"not a YAML file: {path} (a file named here must end in .yaml or .yml)", **where)
    try:
        info = os.stat(path)           # before opening: opening a FIFO or a device may block
    except FileNotFoundError:
        raise ConfigError(f"file not found: {path}" if include else "file not found", **where) from None
    except OSError as exc:
        raise ConfigError(f"{subject}{exc.strerror or exc}", **where) from None
    if not stat.S_ISREG(info.st_mode):
        raise ConfigError(f"{subject}{_kind(info.st_mode)}, not a regular file", **where)
    limit = f"{subject}larger than {max_bytes / 2 ** 20:g} MiB (the limit for a YAML file)"
    if info.st_size > max_bytes:   # the whole file is too big: its first line is the place
        raise ConfigError(limit, **(where if include else {**where, "line": 1}))
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise ConfigError(f"{subject}{exc.strerror or exc}", **where) from None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):     # replaced since the stat above
            raise ConfigError(f"{subject}not a regular file", **where)
        chunks = []
        left = max_bytes + 1
        while left > 0:
            chunk = os.read(fd, min(left, 1 << 20))
            if not chunk:
                break
            chunks.append(chunk)
            left -= len(chunk)
    except OSError as exc:
        raise ConfigError(f"{subject}{exc.strerror or exc}", **where) from None
    finally:
        os.close(fd)
    data = b"".join(chunks)
    if len(data) > max_bytes:
        raise ConfigError(limit, **where)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise ConfigError(f"not UTF-8 text: byte 0x{data[exc.start]:02x} cannot be decoded",
                          file=str(path), line=line) from None


def load_file(path: str | Path, *, named_by: tuple[str | None, str | None, int | None] = (None, None, None),
              pure: bool = False) -> Any:
    """Read and parse a YAML file (:func:`read_yaml_text`, then :func:`loads`).

    ``named_by`` is ``(file, key, line)`` of the reference to this file, used in the error.
    """
    text = read_yaml_text(path, named_by=named_by)
    return loads(text, file=str(path), pure=pure)

"""The loaded values: :class:`YDict` and :class:`YList` know their file and the line of
each key or item, and the builder that makes them (and plain scalars) from a checked node
graph, refusing tags other than plain YAML's and keys given twice."""

from __future__ import annotations

import re
from typing import Any

from yaml.constructor import SafeConstructor
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from ...errors import ConfigError
from .bounds import _line
from .parser import _FLOAT, _INT, _MAP, _MERGE, _NULL, _SCALAR_KINDS, _SEQ, _STR, _T

__all__ = ["YDict", "YList"]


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

    def container(self, cls: type, node: Node) -> Any:
        """A new, empty :class:`YList` or :class:`YDict` for ``node``, with its file and line;
        remembered, so an alias of the node gets the same one."""
        out = cls()
        out.file = self.file
        out.line = node.start_mark.line + 1
        self.memo[id(node)] = out
        return out

    def sequence(self, node: SequenceNode) -> YList:
        out = self.container(YList, node)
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
        out = self.container(YDict, node)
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

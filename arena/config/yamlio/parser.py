"""Parsing YAML text into a node graph: PyYAML's resolver without timestamps (memoised),
the pure-Python and the libyaml composers, and syntax errors as :class:`ConfigError`."""

from __future__ import annotations

from typing import Any

import yaml
from yaml.composer import Composer
from yaml.nodes import Node, ScalarNode, SequenceNode
from yaml.parser import Parser
from yaml.reader import Reader
from yaml.resolver import Resolver
from yaml.scanner import Scanner

from ...errors import ConfigError
from .bounds import MAX_DEPTH

__all__ = ["HAVE_LIBYAML"]

try:
    from yaml.cyaml import CParser
    HAVE_LIBYAML = True
except ImportError:   # PyYAML built without libyaml: the pure parser does it all
    HAVE_LIBYAML = False

_T = "tag:yaml.org,2002:"
_NULL, _BOOL, _INT, _FLOAT, _STR = _T + "null", _T + "bool", _T + "int", _T + "float", _T + "str"
_SEQ, _MAP, _MERGE = _T + "seq", _T + "map", _T + "merge"
_SCALAR_KINDS = {_NULL: "null", _BOOL: "true or false", _INT: "an integer", _FLOAT: "a number", _STR: "a string"}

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

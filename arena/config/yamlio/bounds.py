"""The bounds a YAML document must keep: nesting depth and how far aliases may expand it,
checked on the node graph before anything is built."""

from __future__ import annotations

from yaml.nodes import Node, ScalarNode, SequenceNode

from ...errors import ConfigError

__all__ = ["MAX_DEPTH", "MAX_ALIAS_EXPANSION"]

#: Deepest nesting of lists and mappings a document may have (scenarios need about 8).
MAX_DEPTH = 100
#: Values that aliases may add to a document beyond its own nodes (a robot model shared by
#: a thousand robots adds some 50,000; a "billion laughs" file, 10^9).
MAX_ALIAS_EXPANSION = 1_000_000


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

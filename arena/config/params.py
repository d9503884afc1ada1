"""A controller's ``params`` checked against what the controller declares, before it is built.

A controller's parameters are the keyword arguments of its ``__init__`` (and of the
``__init__`` of the classes it passes ``**params`` on to). Their schema is read from the
signature: the annotation gives the spec (``float`` a finite number within
:data:`PARAM_LIMIT`, ``int`` an integer, ``bool``, ``str``, ``X | None``, lists of numbers
and of points; anything else plain YAML data), and a parameter without a default is
required. A controller narrows a parameter with physical bounds in ``param_specs``, a
class attribute of schema specs (``{"resolution": Number(ge="5 mm", le="10 m")}``), merged
along its base classes. So a bad value is a :class:`~arena.errors.ConfigError` with the
file, line and key path (``robots[0].controller.params.speed``) before any of the
controller's own code runs, and a misspelt key gets a "did you mean".

>>> class Mover:
...     param_specs = {"speed": Number(gt=0, le="10 m/s")}
...     def __init__(self, speed: float = 0.3, turns: int = 1, label: str | None = None): ...
>>> check_params(Mover, {"speed": 1, "turns": 2.0}, Ctx(file="s.yaml", path="params"))
{'speed': 1.0, 'turns': 2}
>>> check_params(Mover, {"sped": 1}, Ctx(file="s.yaml", path="params", line=4))
Traceback (most recent call last):
...
arena.errors.ConfigError: s.yaml:4: params.sped: unknown parameter 'sped' of Mover (did you mean 'speed'?); it takes: speed, turns, label
"""

from __future__ import annotations

import difflib
import inspect
import re
from typing import Any, Callable

from .schema import Bool, Ctx, ListOf, Nullable, Number, PlainData, Spec, Str, Vec

__all__ = ["PARAM_LIMIT", "param_schema", "check_params"]

#: the magnitude a number of a controller's parameter may have unless the controller says
#: otherwise (in ``param_specs``): far beyond any speed, gain or distance, within float range
PARAM_LIMIT = 1e9
_LIST_LIMIT = 10_000

_NO_DEFAULT = inspect.Parameter.empty


def _number(integer: bool = False) -> Number:
    return Number(integer=integer, ge=-PARAM_LIMIT, le=PARAM_LIMIT)


_SIMPLE: dict[str, Callable[[], Spec]] = {
    "float": _number, "int": lambda: _number(True), "bool": Bool, "str": Str,
}
_SEQ = r"(?:Sequence|list|tuple|Iterable)"
_NUMBERS = re.compile(rf"{_SEQ}\[(float|int)(?:, \.\.\.)?\]")
_POINTS = re.compile(rf"{_SEQ}\[{_SEQ}\[(float|int)(?:, \.\.\.)?\]\]")
_PAIR = re.compile(r"tuple\[(float|int), (float|int)\]")


def spec_of_annotation(annotation: Any) -> Spec:
    """The spec of one parameter's annotation (a string under ``from __future__ import
    annotations``, or a type); plain data when it says nothing a file could hold.

    >>> spec_of_annotation("float | None").expected
    'a number >= -1e+09 and <= 1e+09 or null'
    """
    text = annotation if isinstance(annotation, str) else getattr(annotation, "__name__", repr(annotation))
    text = text.replace("typing.", "").strip()
    if annotation is _NO_DEFAULT or not text:
        return PlainData(max_items=_LIST_LIMIT)
    parts = [p.strip() for p in text.split("|")]
    if len(parts) > 1 and "None" in parts:
        rest = " | ".join(p for p in parts if p != "None")
        inner = spec_of_annotation(rest)
        return inner if isinstance(inner, PlainData) else Nullable(inner)
    m = re.fullmatch(r"Optional\[(.*)\]", text)
    if m:
        inner = spec_of_annotation(m.group(1))
        return inner if isinstance(inner, PlainData) else Nullable(inner)
    if text in _SIMPLE:
        return _SIMPLE[text]()
    if m := _NUMBERS.fullmatch(text):
        return ListOf(_number(m.group(1) == "int"), max_len=_LIST_LIMIT)
    if m := _POINTS.fullmatch(text):
        return ListOf(ListOf(_number(m.group(1) == "int"), min_len=1, max_len=16), max_len=_LIST_LIMIT)
    if _PAIR.fullmatch(text):
        return Vec(2, _number())
    return PlainData(max_items=_LIST_LIMIT)


def _declared(target: Any) -> dict[str, Spec]:
    """``param_specs`` merged along the class's bases (a subclass's own win)."""
    out: dict[str, Spec] = {}
    for klass in reversed(inspect.getmro(target)) if inspect.isclass(target) else ():
        out.update(vars(klass).get("param_specs", {}) or {})
    return out


def param_schema(target: Any) -> tuple[dict[str, tuple[Spec, bool]], bool]:
    """``({name: (spec, required)}, takes_more)`` for a controller class or step function:
    the keyword parameters along the ``__init__`` chain (``takes_more``: the last one takes
    ``**kwargs`` nobody names, so other keys are passed as plain data)."""
    declared = _declared(target)
    params: dict[str, tuple[Spec, bool]] = {}
    takes_more = False
    if inspect.isclass(target):
        inits = []
        for klass in inspect.getmro(target):
            init = vars(klass).get("__init__")
            if init is None:
                continue
            if getattr(klass, "__module__", "") == "arena.controller":   # Controller: takes nothing
                takes_more = False
                break
            inits.append(init)
            sig = _signature(init)
            if sig is None:
                takes_more = True
                break
            takes_more = any(p.kind is p.VAR_KEYWORD for p in sig.parameters.values())
            if not takes_more:
                break
        functions = [(init, 1) for init in inits]     # skip self
    else:
        functions = [(target, 1)]                     # skip obs
        takes_more = False
        sig = _signature(target)
        if sig is not None:
            takes_more = any(p.kind is p.VAR_KEYWORD for p in sig.parameters.values())
    for func, skip in functions:
        sig = _signature(func)
        if sig is None:
            continue
        for i, (name, p) in enumerate(sig.parameters.items()):
            if i < skip or p.kind in (p.VAR_KEYWORD, p.VAR_POSITIONAL) or name in params:
                continue
            spec = declared.get(name) or spec_of_annotation(p.annotation)
            params[name] = (spec, p.default is _NO_DEFAULT)
    return params, takes_more


def _signature(func: Any) -> inspect.Signature | None:
    try:
        return inspect.signature(func)
    except (TypeError, ValueError):
        return None


def check_params(target: Any, params: Any, ctx: Ctx) -> dict[str, Any]:
    """``params`` (a mapping, as read from the file) checked against ``target``'s parameters;
    the values to call it with (plain Python values, numbers as the annotations say)."""
    if not isinstance(params, dict):
        raise ctx.error("expected a mapping of parameters", params)
    schema, takes_more = param_schema(target)
    name = getattr(target, "__name__", "the controller")
    out: dict[str, Any] = {}
    for key, value in params.items():
        where = ctx.child(key, params)
        if not isinstance(key, str):
            raise where.error("a parameter name must be a string", key)
        if key in schema:
            out[key] = schema[key][0].check(value, where)
        elif takes_more:
            out[key] = PlainData(max_items=_LIST_LIMIT).check(value, where)
        else:
            hint = difflib.get_close_matches(key, list(schema), n=1)
            raise where.error(f"unknown parameter {key!r} of {name}" + (f" (did you mean {hint[0]!r}?)" if hint else "")
                              + f"; it takes: {', '.join(schema) or 'no parameters'}")
    for key, (spec, required) in schema.items():
        if required and key not in params:
            raise ctx.error(f"missing required parameter {key!r} of {name} ({spec.expected})")
    return out

"""Safe arithmetic expressions of named variables, parsed without ``eval``.

A scenario may give a path as text, ``x: "2*t - 1"``. :func:`compile_expression` parses
the text with :mod:`ast`, accepts only a whitelist of nodes — numbers, the variables,
the constants ``pi``, ``e`` and ``tau``, ``+ - * / **``, unary minus and plus,
parentheses, and calls of the functions in :data:`FUNCTIONS` — and turns the tree into
nested Python closures. Nothing of the text is ever executed; anything else (attribute
access, subscripts, names not in the whitelist, keywords, lambdas, comparisons, strings)
is an :class:`ExpressionError` that says what was found and where.

Numbers are computed as floats, so ``9**9**9`` overflows at once instead of building a
huge integer; an overflow or a domain error (``sqrt(-1)``, ``log(0)``, ``1/0``) when the
expression is evaluated is an :class:`ExpressionError` too.

>>> f = compile_expression("2*t - 1")
>>> f(0.5), f(2)
(0.0, 3.0)
>>> g = compile_expression("r * cos(t / r)", variables=("t", "r"))
>>> round(g(0.0, 20.0), 9)
20.0
>>> compile_expression("__import__('os')")
Traceback (most recent call last):
...
arena.expr.ExpressionError: '__import__' is not an allowed function (allowed: abs, acos, asin, atan, atan2, cos, cosh, exp, hypot, log, log10, max, min, sin, sinh, sqrt, tan, tanh) at column 1 in "__import__('os')"
"""

from __future__ import annotations

import ast
import math
import operator
from typing import Callable, Sequence

__all__ = ["ExpressionError", "compile_expression", "FUNCTIONS", "CONSTANTS", "MAX_LENGTH"]

#: the functions an expression may call, with their number of arguments (None: one or more)
FUNCTIONS: dict[str, tuple[Callable[..., float], int | None]] = {
    "sin": (math.sin, 1), "cos": (math.cos, 1), "tan": (math.tan, 1),
    "asin": (math.asin, 1), "acos": (math.acos, 1), "atan": (math.atan, 1), "atan2": (math.atan2, 2),
    "sinh": (math.sinh, 1), "cosh": (math.cosh, 1), "tanh": (math.tanh, 1),
    "sqrt": (math.sqrt, 1), "exp": (math.exp, 1), "log": (math.log, 1), "log10": (math.log10, 1),
    "abs": (abs, 1), "hypot": (math.hypot, 2), "min": (min, None), "max": (max, None),
}
CONSTANTS: dict[str, float] = {"pi": math.pi, "e": math.e, "tau": math.tau}
#: longest accepted text (a path formula is a line, not a program)
MAX_LENGTH = 2000

_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
           ast.Div: operator.truediv, ast.Pow: operator.pow}
_UNARY = {ast.USub: operator.neg, ast.UAdd: operator.pos}
_SYMBOLS = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**", ast.Mod: "%",
            ast.FloorDiv: "//", ast.MatMult: "@", ast.BitAnd: "&", ast.BitOr: "|", ast.BitXor: "^",
            ast.LShift: "<<", ast.RShift: ">>", ast.Not: "not", ast.Invert: "~"}


class ExpressionError(ValueError):
    """An expression that cannot be parsed, is not allowed, or cannot be evaluated."""


Node = Callable[[Sequence[float]], float]


def compile_expression(text: str, variables: Sequence[str] = ("t",)) -> Callable[..., float]:
    """A function of ``variables`` (positional, in that order) computing ``text``.

    Args:
        text: the expression, e.g. ``"3*sin(t) + 1"``; a bare number (int or float) is
            accepted too and gives a constant function.
        variables: the names the expression may use besides the constants.

    Returns:
        ``f(*values) -> float``; it raises :class:`ExpressionError` for a domain error or
        an overflow.

    Raises:
        ExpressionError: the text is not an allowed expression (the message names the
            offending construct and its column).

    >>> compile_expression("-t**2 + atan2(1, 1) * 4")(3.0) == -9.0 + math.pi
    True
    >>> compile_expression("t.real")
    Traceback (most recent call last):
    ...
    arena.expr.ExpressionError: attribute access is not allowed at column 1 in 't.real'
    """
    if isinstance(text, bool) or not isinstance(text, (str, int, float)):
        raise ExpressionError(f"expected an expression (text) or a number, got {text!r}")
    if not isinstance(text, str):
        value = float(text)
        if not math.isfinite(value):
            raise ExpressionError(f"expected a finite number, got {text!r}")
        return lambda *_values: value
    for name in variables:
        if name in CONSTANTS or name in FUNCTIONS or not name.isidentifier():
            raise ValueError(f"variable name {name!r} clashes with a constant or function or is not a name")
    if len(text) > MAX_LENGTH:
        raise ExpressionError(f"expression is {len(text)} characters long (at most {MAX_LENGTH})")
    if not text.strip():
        raise ExpressionError("empty expression")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        col = f" at column {exc.offset}" if exc.offset else ""
        raise ExpressionError(f"not an expression ({exc.msg}){col} in {text!r}") from None
    except (RecursionError, MemoryError, ValueError):
        raise ExpressionError(f"expression too deeply nested or malformed: {text[:60]!r}") from None
    builder = _Builder(tuple(variables), text.strip())
    try:
        node = builder.build(tree.body)
    except RecursionError:
        raise ExpressionError(f"expression too deeply nested: {text[:60]!r}") from None
    n = len(variables)
    shown = text.strip()

    def evaluate(*values: float) -> float:
        if len(values) != n:
            raise TypeError(f"expression {shown!r} takes {n} value(s) ({', '.join(variables)}), got {len(values)}")
        try:
            return node(values)
        except (ValueError, ZeroDivisionError, OverflowError, TypeError) as exc:
            at = ", ".join(f"{k}={v:g}" for k, v in zip(variables, values))
            why = "overflow" if isinstance(exc, OverflowError) else str(exc)
            raise ExpressionError(f"{shown!r} cannot be evaluated at {at}: {why}") from None

    evaluate.__doc__ = f"The expression {shown!r} of ({', '.join(variables)})."
    return evaluate


class _Builder:
    """Turns a whitelisted AST into closures ``f(values) -> float``."""

    def __init__(self, variables: tuple[str, ...], text: str) -> None:
        self.index = {name: i for i, name in enumerate(variables)}
        self.text = text

    def fail(self, what: str, node: ast.AST) -> ExpressionError:
        col = getattr(node, "col_offset", None)
        where = f" at column {col + 1}" if col is not None else ""
        return ExpressionError(f"{what}{where} in {self.text!r}")

    def build(self, node: ast.AST) -> Node:
        if isinstance(node, ast.Constant):
            value = node.value
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise self.fail(f"{value!r} is not a number", node)
            number = float(value)
            if not math.isfinite(number):
                raise self.fail(f"{value!r} is not a finite number", node)
            return lambda _v: number
        if isinstance(node, ast.Name):
            if node.id in self.index:
                i = self.index[node.id]
                return lambda v: float(v[i])
            if node.id in CONSTANTS:
                c = CONSTANTS[node.id]
                return lambda _v: c
            known = ", ".join([*self.index, *CONSTANTS])
            raise self.fail(f"unknown name {node.id!r} (known: {known})", node)
        if isinstance(node, ast.BinOp):
            op = _BINARY.get(type(node.op))
            if op is None:
                raise self.fail(f"operator {_SYMBOLS.get(type(node.op), type(node.op).__name__)!r} is not "
                                f"allowed (allowed: + - * / **)", node)
            left, right = self.build(node.left), self.build(node.right)
            if op is operator.pow:
                return lambda v: _power(left(v), right(v))
            return lambda v: op(left(v), right(v))
        if isinstance(node, ast.UnaryOp):
            uop = _UNARY.get(type(node.op))
            if uop is None:
                raise self.fail(f"operator {_SYMBOLS.get(type(node.op), type(node.op).__name__)!r} is not allowed",
                                node)
            operand = self.build(node.operand)
            return lambda v: uop(operand(v))
        if isinstance(node, ast.Call):
            return self.call(node)
        raise self.fail(_describe(node), node)

    def call(self, node: ast.Call) -> Node:
        if not isinstance(node.func, ast.Name):
            raise self.fail("only calls of plain function names are allowed", node)
        name = node.func.id
        if name not in FUNCTIONS:
            raise self.fail(f"{name!r} is not an allowed function (allowed: {', '.join(sorted(FUNCTIONS))})", node)
        if node.keywords:
            raise self.fail(f"{name}() takes no keyword arguments", node)
        if any(isinstance(a, ast.Starred) for a in node.args):
            raise self.fail(f"{name}() takes no *arguments", node)
        func, arity = FUNCTIONS[name]
        n = len(node.args)
        if (arity is None and n < 1) or (arity is not None and n != arity):
            want = "at least 1" if arity is None else str(arity)
            raise self.fail(f"{name}() takes {want} argument(s), got {n}", node)
        args = [self.build(a) for a in node.args]
        if n == 1:
            (a,) = args
            return lambda v: float(func(a(v)))
        if n == 2:
            a, b = args
            return lambda v: float(func(a(v), b(v)))
        return lambda v: float(func(*(g(v) for g in args)))


def _power(base: float, exponent: float) -> float:
    """``base ** exponent`` for floats, refusing a complex result (Python would return one)."""
    out = base ** exponent
    if isinstance(out, complex):
        raise ValueError(f"{base:g} ** {exponent:g} is not a real number")
    return out


def _describe(node: ast.AST) -> str:
    kinds = {ast.Attribute: "attribute access is", ast.Subscript: "subscripts are", ast.Compare: "comparisons are",
             ast.BoolOp: "and/or are", ast.IfExp: "if-else is", ast.Lambda: "lambda is", ast.List: "lists are",
             ast.Tuple: "tuples are", ast.Dict: "dicts are", ast.Set: "sets are", ast.JoinedStr: "f-strings are",
             ast.NamedExpr: "assignment (:=) is", ast.ListComp: "comprehensions are",
             ast.GeneratorExp: "generators are", ast.Starred: "*arguments are", ast.Slice: "slices are"}
    for kind, phrase in kinds.items():
        if isinstance(node, kind):
            return f"{phrase} not allowed"
    return f"{type(node).__name__} is not allowed"

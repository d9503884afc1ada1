"""The safe expression parser (arena.expr): whitelisted arithmetic of t, no eval.

Random expression trees are evaluated against an independent evaluator written here;
random text never raises anything but ExpressionError; every construct outside the
whitelist is refused with a message that names it.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings, strategies as st

from arena.expr import CONSTANTS, FUNCTIONS, ExpressionError, compile_expression

# ---------------------------------------------------------------------------------------------
# random well-formed expressions: (text, reference function of t)
UNARY = {"sin": math.sin, "cos": math.cos, "atan": math.atan, "tanh": math.tanh, "abs": abs}
SAFE_T = st.floats(min_value=-3.0, max_value=3.0, allow_nan=False)


def _leaf():
    numbers = st.floats(min_value=-5, max_value=5, allow_nan=False).map(lambda c: (repr(c), lambda t, c=c: c))
    names = st.sampled_from([("t", lambda t: t), ("pi", lambda t: math.pi), ("e", lambda t: math.e)])
    return numbers | names


def _extend(children):
    def binary(pair, op):
        (ta, fa), (tb, fb) = pair
        sym, fn = op
        return f"({ta}) {sym} ({tb})", lambda t: fn(fa(t), fb(t))

    ops = st.sampled_from([("+", lambda a, b: a + b), ("-", lambda a, b: a - b), ("*", lambda a, b: a * b)])
    unary = st.tuples(st.sampled_from(sorted(UNARY)), children).map(
        lambda p: (f"{p[0]}({p[1][0]})", lambda t, f=UNARY[p[0]], g=p[1][1]: f(g(t))))
    neg = children.map(lambda c: (f"-({c[0]})", lambda t, g=c[1]: -g(t)))
    return st.builds(binary, st.tuples(children, children), ops) | unary | neg


EXPRESSIONS = st.recursive(_leaf(), _extend, max_leaves=12)


@settings(max_examples=150, deadline=None)
@given(EXPRESSIONS, SAFE_T)
def test_random_expressions_match_an_independent_evaluation(expr, t):
    text, reference = expr
    assert compile_expression(text)(t) == pytest.approx(reference(t), rel=1e-12, abs=1e-12)


@settings(max_examples=300, deadline=None)
@given(st.text(alphabet="t0123456789.+-*/()%,_ eapisncoqrtxlg[]'\"{}:=<>!&|^~@", max_size=30), SAFE_T)
def test_any_text_is_an_expression_or_an_expression_error(text, t):
    """Never another exception type, never anything executed."""
    try:
        f = compile_expression(text)
    except ExpressionError:
        return
    try:
        value = f(t)
    except ExpressionError:
        return
    assert isinstance(value, float)


@pytest.mark.parametrize("text,match", [
    ("__import__('os').system('true')", "only calls of plain function names"),
    ("__import__('os')", "'__import__' is not an allowed function"),
    ("open('x')", "'open' is not an allowed function"),
    ("t.real", "attribute access is not allowed"),
    ("[t][0]", "subscripts are not allowed"),
    ("(lambda: 1)()", "only calls of plain function names"),
    ("lambda: 1", "lambda is not allowed"),
    ("t if t else 1", "if-else is not allowed"),
    ("t < 1", "comparisons are not allowed"),
    ("t % 2", "operator '%' is not allowed"),
    ("t // 2", "operator '//' is not allowed"),
    ("~t", "operator '~' is not allowed"),
    ("'a'", "'a' is not a number"),
    ("True", "True is not a number"),
    ("x + 1", "unknown name 'x' .known: t, pi, e, tau"),
    ("sin(t, 2)", r"sin\(\) takes 1 argument"),
    ("min()", r"min\(\) takes at least 1"),
    ("sin(x=t)", "takes no keyword arguments"),
    ("2*t +", "not an expression"),
    ("", "empty expression"),
    ("(t := 3)", r"assignment \(:=\) is not allowed"),
    ("1e999", "not a finite number"),
])
def test_constructs_outside_the_whitelist_are_refused_by_name(text, match):
    with pytest.raises(ExpressionError, match=match):
        compile_expression(text)


@pytest.mark.parametrize("text,t,match", [
    ("sqrt(-t)", 1.0, "math domain error"), ("log(t)", 0.0, "math domain error"),
    ("1 / t", 0.0, "division by zero"), ("9 ** 9 ** 9", 0.0, "overflow"),
    ("(-t) ** 0.5", 2.0, "not a real number"), ("exp(t)", 1e4, "overflow"),
])
def test_evaluation_errors_name_the_expression_and_t(text, t, match):
    f = compile_expression(text)
    with pytest.raises(ExpressionError, match=match) as info:
        f(t)
    assert repr(text) in str(info.value) and f"t={t:g}" in str(info.value)


def test_whitelist_and_constants():
    for name in ("sin", "cos", "tan", "sqrt", "exp", "log", "atan2", "abs"):
        assert name in FUNCTIONS
    assert set(CONSTANTS) == {"pi", "e", "tau"}
    assert compile_expression("atan2(1, -1) + abs(-2) + sqrt(4) + exp(0) + log(e) + tan(0)")(0.0) == \
        pytest.approx(3 * math.pi / 4 + 2 + 2 + 1 + 1)
    assert compile_expression(3)(7.0) == 3.0              # a bare number from YAML
    assert compile_expression("-2**2")(0.0) == -4.0         # Python precedence: -(2**2)
    f = compile_expression("a * t + b", variables=("t", "a", "b"))
    assert f(2.0, 3.0, 1.0) == 7.0
    with pytest.raises(TypeError, match="takes 3 value"):
        f(1.0)
    with pytest.raises(ExpressionError, match="expected an expression"):
        compile_expression(["t"])
    with pytest.raises(ExpressionError, match="characters long"):
        compile_expression("t+" * 2000 + "t")


def test_deep_nesting_is_an_expression_error_not_a_crash():
    with pytest.raises(ExpressionError):
        compile_expression("(" * 500 + "t" + ")" * 500)
    assert compile_expression("-" * 50 + "t")(1.0) == 1.0

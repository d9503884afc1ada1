"""The schema DSL's number primitives: no overflow, no NaN, bounds with units, YAML hints."""

from __future__ import annotations

import math
import re
import sys

import pytest
from hypothesis import given, strategies as st

from arena import ConfigError
from arena.batch.schema import MAX_SEEDS, _Seeds
from arena.config.schema import INT_LIMIT, Ctx, Number, Vec, quantity

CTX = Ctx(file="w.yaml", path="robots[0].model.shape.radius", line=7)


def _error(spec: Number, value) -> ConfigError:
    with pytest.raises(ConfigError) as info:
        spec.check(value, CTX)
    err = info.value
    assert (err.file, err.key, err.line) == ("w.yaml", "robots[0].model.shape.radius", 7)
    return err


@pytest.mark.parametrize("spec", [Number(), Number(gt=0), Number(integer=True), Number(integer=True, ge=0),
                                  Number(ge="1 mm", le="100 m")])
@pytest.mark.parametrize("digits", [310, 401, 5000])
def test_huge_integers_are_config_errors(spec, digits):
    """A YAML integer of any length is compared exactly and refused, never an OverflowError."""
    err = _error(spec, 10 ** (digits - 1))
    assert "out of range" in str(err) and "digits" in str(err) and len(str(err)) < 300
    assert "below 2^63" in str(_error(Number(integer=True), -10 ** 19))   # beyond 64 bits


@given(st.integers(min_value=-INT_LIMIT, max_value=INT_LIMIT))
def test_64_bit_integers_pass_unchanged(n):
    assert Number(integer=True).check(n, CTX) == n


def test_integer_limit_is_inclusive():
    assert Number(integer=True).check(INT_LIMIT, CTX) == INT_LIMIT
    _error(Number(integer=True), INT_LIMIT + 1)
    _error(Number(integer=True), -INT_LIMIT - 1)
    _error(Number(integer=True), 1.0e300)      # an integral float too large for 64 bits


def test_large_ints_within_float_range_read_as_floats():
    value = Number().check(10 ** 300, CTX)
    assert isinstance(value, float) and value == 1e300
    _error(Number(), 2 * 10 ** 308)             # beyond the largest float


@pytest.mark.parametrize("value", [math.nan, -math.nan, math.inf, -math.inf])
def test_nan_and_inf_refused_by_default(value):
    assert "finite" in str(_error(Number(), value)) or "integer" in str(_error(Number(integer=True), value))
    assert "finite" in str(_error(Number(), value))


def test_inf_only_where_allowed():
    assert Number(allow_inf=True, gt=0).check(math.inf, CTX) == math.inf
    assert "finite" in str(_error(Number(allow_inf=True), math.nan))
    _error(Number(allow_inf=True, lt=10), math.inf)   # a bound still applies to an infinity


@pytest.mark.parametrize("bounds, value, message", [
    ({"ge": "1 mm", "le": "100 m"}, 1e-300, "expected a number >= 1 mm and <= 100 m, found 1e-300 m"),
    ({"ge": "1 mm", "le": "100 m"}, 101, "found 101 m"),
    ({"ge": "1 g", "le": "10 t"}, 5e-324, ">= 1 g and <= 10 t, found 5e-324 kg"),
    ({"gt": 0, "le": "10 kHz"}, 1e9, "> 0 Hz and <= 10 kHz"),
    ({"gt": 0, "unit": "s"}, -1, "> 0 s, found -1 s"),
])
def test_bounds_with_units_in_messages(bounds, value, message):
    assert message in str(_error(Number(**bounds), value))


def test_bounds_with_units_are_si():
    spec = Number(ge="1 mm", le="100 m")
    assert (spec.ge, spec.le, spec.unit) == (1e-3, 100.0, "m")
    assert spec.check(1e-3, CTX) == 1e-3 and spec.check(100, CTX) == 100.0
    _error(spec, 0.000999)
    assert Number(le="10 kHz").le == 10_000 and Number(le="100000").le == 100_000
    assert quantity("1.5 mm/px") == (1.5e-3, "m/px")


def test_bound_units_must_agree():
    with pytest.raises(ValueError):
        Number(ge="1 mm", le="10 kg")
    with pytest.raises(ValueError):
        Number(le="3 furlongs")


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_bounded_check_agrees_with_the_comparison(x):
    spec = Number(ge="-1 km", lt="5 m")
    if -1000 <= x < 5:
        assert spec.check(x, CTX) == x
    else:
        _error(spec, x)


@pytest.mark.parametrize("text, hint", [
    ("1e-3", "write 1.0e-3"), ("2E5", "write 2.0e+5"), ("-3.5e7", "write -3.5e+7"),
    ("1.5e-3", "without quotes"),
])
def test_numbers_yaml_reads_as_strings_get_a_hint(text, hint):
    err = _error(Number(gt=0), text)
    assert f"found '{text}'" in str(err) and hint in str(err)
    with pytest.raises(ConfigError, match=re.escape(hint)):
        Vec(2).check([1, text], CTX)


def test_plain_strings_get_no_hint():
    assert "YAML" not in str(_error(Number(), "fast"))


@pytest.mark.parametrize("text, n", [("0-20000", 20001), ("1-3,7", 4), (f"0-{MAX_SEEDS - 1}", MAX_SEEDS)])
def test_seed_ranges(text, n):
    assert len(_Seeds().check(text, CTX)) == n


@pytest.mark.parametrize("value, message", [
    ("0-100000000", "too many seeds"), (f"0-{MAX_SEEDS}", "too many seeds"),
    ("0-3,2", "duplicate seeds [2]"), ([1, 2, 1], "duplicate seeds [1]"),
    ("9" * 30, "range like"), (10 ** 400, "out of range"), ([0, 10 ** 400], "out of range"),
    (-1, ">= 0"),
])
def test_bad_seeds(value, message):
    with pytest.raises(ConfigError) as info:
        _Seeds().check(value, CTX)
    assert message in str(info.value)


def test_float_max_is_a_number():
    assert Number().check(sys.float_info.max, CTX) == sys.float_info.max

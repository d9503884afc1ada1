"""The schema of experiment files (docs/readme/batch.md lists every key).

>>> _parse_seeds("1-3,7", Ctx(file="x.yaml", path="seeds"))
[1, 2, 3, 7]
"""

from __future__ import annotations

import collections
import difflib
import re
from typing import Any

from ..config.randomize import RANDOMIZE_SCHEMA
from ..config.schema import (AnyValue, Bool, Ctx, Either, Field, FilePath, KeywordArgs, ListOf, Mapping, Number,
                             Spec, Str)

__all__ = ["MODES", "METRICS", "DEFAULT_METRICS", "DEFAULT_TIME_LIMIT", "MAX_SEEDS",
           "experiment_schema"]

#: Per-robot metrics a row can record (besides ``status``); ``events.<type>`` counts events.
METRICS = ("time_to_goal", "path_length", "collisions", "final_pose", "reason", "score",
           "sim_time", "steps", "clipped_steps")
DEFAULT_METRICS = ["status", "time_to_goal", "path_length", "collisions"]
DEFAULT_TIME_LIMIT = 600.0   # [s] wall clock per run
MODES = ("grid", "tournament")



class _NameMap(Spec):
    """A non-empty mapping from names (``[A-Za-z0-9_.-]+``) to values of one spec."""

    def __init__(self, item: Spec, what: str) -> None:
        self.item, self.what = item, what
        self.expected = f"a mapping of {what} names to {item.expected}"

    def check(self, value: Any, ctx: Ctx) -> Any:
        if not isinstance(value, dict) or not value:
            raise self.fail(ctx, value)
        out = {}
        for key, item in value.items():
            sub = ctx.child(key, value)
            if not isinstance(key, str) or not re.fullmatch(r"[A-Za-z0-9_.+-]+", key):
                raise sub.error(f"a {self.what} name must be letters, digits, '_', '.', '-' or '+'", key)
            out[key] = self.item.check(item, sub)
        return out


MAX_SEEDS = 100_000   # seeds in one experiment: each is at least one run of every cell


def _parse_seeds(value: Any, ctx: Ctx) -> list[int]:
    """``[1, 2, 3]``, ``"1-10"`` (inclusive), ``"1-3,7"`` or a single integer seed.

    At most :data:`MAX_SEEDS` seeds; a range is counted before it is expanded.
    """
    seed = Number(integer=True, ge=0)
    if isinstance(value, bool):
        raise ctx.error("expected a list of seeds or a range like '1-10'", value)
    if isinstance(value, int):
        return [seed.check(value, ctx)]
    if isinstance(value, list):
        if not value:
            raise ctx.error("expected at least one seed", value)
        if len(value) > MAX_SEEDS:
            raise ctx.error(f"too many seeds: at most {MAX_SEEDS:,}", value)
        return [seed.check(v, ctx.child(i, value)) for i, v in enumerate(value)]
    if isinstance(value, str):
        seeds: list[int] = []
        for part in value.replace(" ", "").split(","):
            m = re.fullmatch(r"(\d{1,19})(?:-(\d{1,19}))?", part)
            if not m or (m.group(2) is not None and int(m.group(2)) < int(m.group(1))):
                raise ctx.error("expected a list of seeds or a range like '1-10' (inclusive)", value)
            lo = seed.check(int(m.group(1)), ctx)
            hi = seed.check(int(m.group(2)), ctx) if m.group(2) is not None else lo
            if len(seeds) + hi - lo + 1 > MAX_SEEDS:
                raise ctx.error(f"too many seeds: at most {MAX_SEEDS:,}", value)
            seeds.extend(range(lo, hi + 1))
        return seeds
    return _bad_seeds(ctx, value)


def _bad_seeds(ctx: Ctx, value: Any) -> list[int]:
    raise ctx.error("expected a list of seeds (integers >= 0) or a range like '1-10'", value)


class _Seeds(AnyValue):
    expected = "a list of seeds or a range like '1-10'"

    def check(self, value: Any, ctx: Ctx) -> Any:
        seeds = _parse_seeds(value, ctx)
        counts = collections.Counter(seeds)     # linear: a seed list may be long
        dup = sorted(s for s, n in counts.items() if n > 1)
        if dup:
            raise ctx.error(f"duplicate seeds {dup[:20]}" + (" ..." if len(dup) > 20 else ""), value)
        return seeds


class _Metric(Spec):
    expected = "a metric name"

    def check(self, value: Any, ctx: Ctx) -> Any:
        known = ("status",) + METRICS
        if not isinstance(value, str) or not (value in known or re.fullmatch(r"events\.\w+", value)):
            hint = difflib.get_close_matches(str(value), known, n=1)
            raise ctx.error("unknown metric" + (f" (did you mean {hint[0]!r}?)" if hint else "")
                            + f"; known: {', '.join(known)}, events.<type>", value)
        return value


class _SweepValues(AnyValue):
    expected = "a non-empty list of values"

    def check(self, value: Any, ctx: Ctx) -> Any:
        if not isinstance(value, list) or not value:
            raise self.fail(ctx, value)
        return list(value)


class _Sweep(AnyValue):
    expected = "a mapping of --set style keys to lists of values"

    def check(self, value: Any, ctx: Ctx) -> Any:
        if not isinstance(value, dict):
            raise self.fail(ctx, value)
        out = {}
        for key, values in value.items():
            sub = ctx.child(key, value)
            if not isinstance(key, str) or not key.strip():
                raise sub.error("a sweep key must be a --set style key such as 'max_time' or "
                                "'controller.params.speed'", key)
            if key.startswith("controller.") and not re.fullmatch(r"controller\.(params\.\w+|rate)", key):
                raise sub.error("a controller sweep key must be 'controller.params.<name>' or 'controller.rate'")
            out[key] = _SweepValues().check(values, sub)
        return out


class _Overrides(AnyValue):
    expected = "a mapping of --set style keys to values"

    def check(self, value: Any, ctx: Ctx) -> Any:
        if not isinstance(value, dict) or not all(isinstance(k, str) and k.strip() for k in value):
            raise self.fail(ctx, value)
        return dict(value)


_experiment_controller = Either((
    Str(),
    Mapping({"class": Field(Str(), doc="'module:Class' or 'file.py:Class'"),
             "params": Field(KeywordArgs(), {}), "rate": Field(Number(gt=0), None, "[Hz]"),
             "model": Field(FilePath(shipped="robots"), None, "robot model file for the robots it drives")}),
), "'module:Class' or {class: 'module:Class', params: {...}, rate: Hz, model: robot.yaml}")

_scenario_item = Either((
    Str(),
    Mapping({"file": Field(Str(), doc="path or glob"), "params": Field(AnyValue(), {}),
             "params_from_name": Field(Str(), None, "regex with named groups, searched in each file's stem"),
             "group": Field(Str(), None, "a family of scenarios the report also sums up together")}),
), "a path or glob, or {file: path, params: {name: value}, params_from_name: regex, group: name}")


def experiment_schema() -> Mapping:
    """The schema of experiment files (docs/readme/batch.md lists every key)."""
    return Mapping({
        "name": Field(Str(), None, "defaults to the file's stem"),
        "description": Field(Str(), None),
        "scenarios": Field(ListOf(_scenario_item, min_len=1), doc="paths or globs, relative to this file"),
        "controllers": Field(_NameMap(_experiment_controller, "controller")),
        "seeds": Field(_Seeds(), [0]),
        "sweep": Field(_Sweep(), {}),
        "metrics": Field(ListOf(_Metric(), min_len=1), list(DEFAULT_METRICS)),
        "max_time": Field(Number(gt=0), None, "[s] simulated, per run (overrides the scenarios')"),
        "time_limit": Field(Number(gt=0), DEFAULT_TIME_LIMIT, "[s] wall clock per run"),
        "apply_to": Field(Str(choices=("first", "all")), "first", "robots the controller drives"),
        "trajectories": Field(Str(choices=("first_seed", "all", "none")), "all",
                              "which runs store their trajectories for the report"),
        "mode": Field(Str(choices=MODES), "grid",
                      "grid: every controller on each scenario; tournament: every pair of controllers "
                      "against each other over seeds and both starting sides"),
        "swap": Field(Bool(), True, "tournament: play each pair on both starting sides"),
        "set": Field(_Overrides(), {}, "--set style keys and the value every run sets them to"),
        "randomize": Field(RANDOMIZE_SCHEMA, None,
                           "every scenario's randomize: section (starts, goals, jitter, noise drawn per seed)"),
    }, name="experiment")

"""Experiment files and their grid: schema, validation, controllers by name, cells.

>>> _parse_seeds("1-3,7", Ctx(file="x.yaml", path="seeds"))
[1, 2, 3, 7]
>>> controller_ref("goto_pid"), controller_ref("mypkg.bots:Wanderer")
('controllers.goto_pid:GotoPID', 'mypkg.bots:Wanderer')
"""

from __future__ import annotations

import collections
import difflib
import glob as globlib
import hashlib
import importlib
import importlib.util
import inspect
import itertools
import json
import os
import re
import shlex
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Sequence

from ..config.scenario import load_scenario
from ..config.schema import (AnyValue, Ctx, Either, Field, FilePath, KeywordArgs, ListOf, Mapping, Number, Spec,
                             Str)
from ..config.yamlio import load_file
from ..controller import Controller
from ..errors import ConfigError
from ..game import tournament_matches, tournament_sides
from ..recording import _finite
from .checks import PreRunChecks
from .engines import CHECK_TIME_LIMIT
from .worker import FAILED_STATUSES

__all__ = ["FAILED_STATUSES", "MODES", "METRICS", "DEFAULT_METRICS", "DEFAULT_TIME_LIMIT", "ControllerSpec", "ScenarioEntry",
           "Experiment", "Cell", "controller_ref", "experiment_schema", "load_experiment",
           "experiment_from_parts", "plan"]


#: Per-robot metrics a row can record (besides ``status``); ``events.<type>`` counts events.
METRICS = ("time_to_goal", "path_length", "collisions", "final_pose", "reason", "score",
           "sim_time", "steps")
DEFAULT_METRICS = ["status", "time_to_goal", "path_length", "collisions"]
DEFAULT_TIME_LIMIT = 600.0   # [s] wall clock per run
MODES = ("grid", "tournament")


# -------------------------------------------------------------------------------- the file

@dataclass(frozen=True)
class ControllerSpec:
    """A named controller of an experiment: ``class`` ref, ``params`` and optional ``rate``."""

    name: str
    ref: str
    params: dict = field(default_factory=dict, hash=False)
    rate: float | None = None
    model: dict | None = field(default=None, hash=False)   # robot model of the robots it drives
    model_file: str | None = None

    def robot_overrides(self, robots: Iterable[int], params: dict | None = None,
                        rate: float | None = None) -> dict:
        """The overrides that put this controller (and its robot model) on ``robots``."""
        out: dict[str, Any] = {}
        for i in robots:
            if self.model is not None:
                out[f"robots[{i}].model"] = self.model
            out[f"robots[{i}].controller"] = self.as_override(params, rate)
        return out

    def as_override(self, params: dict | None = None, rate: float | None = None) -> dict:
        """The ``robots[i].controller`` mapping of a scenario (sweeps merged in)."""
        merged = {**self.params, **(params or {})}
        out: dict[str, Any] = {"class": self.ref, "params": merged}
        rate = rate if rate is not None else self.rate
        if rate is not None:
            out["rate"] = rate
        return out


@dataclass
class ScenarioEntry:
    path: Path               # absolute
    rel: str                 # as the row names it: relative to the experiment's directory
    name: str                # the scenario's own name
    n_robots: int
    params: dict             # fixed parameters of this scenario (e.g. {teeth: 3}) for reports
    group: str | None = None  # a family of scenarios (e.g. "open fields") for reports
    sides: list | None = None  # tournaments: the robot indices of the two sides


@dataclass
class Experiment:
    """A validated experiment (see the module docstring and docs/readme/batch.md)."""

    name: str
    file: str | None
    base_dir: Path
    scenarios: list[ScenarioEntry]
    controllers: dict[str, ControllerSpec]
    seeds: list[int]
    sweep: dict[str, list]
    metrics: list[str]
    max_time: float | None
    time_limit: float
    apply_to: str
    trajectories: str        # "all" | "first_seed" | "none": which runs store trajectories
    description: str | None = None
    mode: str = "grid"       # "grid" | "tournament" (every pair of controllers, both sides)
    check_failures: list = field(default_factory=list)  # cells failed by pre-run checks (checks.py)


@dataclass(frozen=True)
class Cell:
    """One run of the grid; ``arena.load(scenario_path, seed, overrides).run()`` reproduces it."""

    id: str
    scenario: str            # the scenario's name
    scenario_file: str       # relative to the experiment's directory (the row identity)
    scenario_path: str       # absolute
    controller: str
    seed: int
    params: tuple            # ((key, value), ...): scenario params, then sweep values
    sweep: tuple             # ((key, value), ...): the sweep values only (row identity)
    overrides: dict = field(hash=False, compare=False)
    group: str | None = None
    match: tuple | None = None   # tournaments: (a, b), the controllers on the first and second side

    def command(self) -> str:
        """An ``arena run`` command line that repeats this run alone."""
        parts = ["arena", "run", self.scenario_path, "--seed", str(self.seed)]
        for key, value in self.overrides.items():
            parts += ["--set", f"{key}={json.dumps(_finite(value))}"]
        return " ".join(shlex.quote(p) for p in parts)


def _has_module(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except ImportError:
        return False


def controller_ref(name: str) -> str:
    """A short controller name → ``"module:Class"`` (a full ref is returned unchanged).

    ``bug1`` → ``controllers.bug1:Bug1``, ``tangent_bug`` → ``controllers.tangent_bug:TangentBug``:
    the module ``controllers.<name>`` and its Controller class whose name matches ``name``
    without underscores, case-insensitively (``goto_pid`` → ``GotoPID``).
    """
    if ":" in name:
        return name
    camel = "".join(part[:1].upper() + part[1:] for part in name.split("_"))
    module_name = f"controllers.{name}"
    if not _has_module(module_name):
        return f"{module_name}:{camel}"
    module = importlib.import_module(module_name)
    wanted = name.replace("_", "").lower()
    for attr, obj in vars(module).items():
        if (inspect.isclass(obj) and issubclass(obj, Controller) and obj.__module__ == module.__name__
                and attr.lower() == wanted):
            return f"{module_name}:{attr}"
    return f"{module_name}:{camel}"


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


_experiment_controller = Either((
    Str(),
    Mapping({"class": Field(Str(), doc="'module:Class' or 'file.py:Class'"),
             "params": Field(KeywordArgs(), {}), "rate": Field(Number(gt=0), None, "[Hz]"),
             "model": Field(FilePath(), None, "robot model file for the robots it drives")}),
), "'module:Class' or {class: 'module:Class', params: {...}, rate: Hz, model: robot.yaml}")

_scenario_item = Either((
    Str(),
    Mapping({"file": Field(Str(), doc="path or glob"), "params": Field(AnyValue(), {}),
             "params_from_name": Field(Str(), None, "regex with named groups, searched in each file's stem"),
             "group": Field(Str(), None, "a family of scenarios the report also sums up together")}),
), "a path or glob, or {file: path, params: {name: value}, params_from_name: regex, group: name}")


def _name_params(regex: str | None, stem: str, ctx: Ctx) -> dict:
    """``params_from_name: 'comb-(?P<teeth>\\d+)'`` on ``comb-3`` → ``{"teeth": 3}``."""
    if regex is None:
        return {}
    try:
        pattern = re.compile(regex)
    except re.error as exc:
        raise ctx.error(f"params_from_name is not a valid regular expression: {exc}", regex) from None
    if not pattern.groupindex:
        raise ctx.error("params_from_name needs named groups, e.g. 'comb-(?P<teeth>\\d+)'", regex)
    m = pattern.search(stem)
    if m is None:
        raise ctx.error(f"params_from_name does not match the file name {stem!r}", regex)
    out: dict[str, Any] = {}
    for key, text in m.groupdict().items():
        for kind in (int, float):
            try:
                out[key] = kind(text)
                break
            except (TypeError, ValueError):
                continue
        else:
            out[key] = text
    return out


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
    }, name="experiment")


def load_experiment(path: str | Path) -> Experiment:
    """Read and validate an experiment file: raises ConfigError (file, key path, line).

    Every scenario is loaded and validated, and every controller imported and constructed
    with its params (and each swept value), so a bad experiment fails before any run.
    """
    path = Path(path)
    doc = load_file(path)
    if not isinstance(doc, dict):
        raise ConfigError("an experiment file must hold a mapping", file=str(path))
    return _build(doc, str(path), default_name=path.stem)


def experiment_from_parts(scenarios: Sequence[str], controllers: Sequence[str], seeds: Any = None,
                          model: str | None = None, **options: Any) -> Experiment:
    """An experiment without a file (``arena compare``): short or full controller names;
    ``model``: a robot model file for every controller's robot."""
    extra = {"model": model} if model else {}
    doc: dict[str, Any] = {"scenarios": list(scenarios),
                           "controllers": {_short_name(c): {"class": controller_ref(c), **extra}
                                           for c in controllers}}
    if seeds is not None:
        doc["seeds"] = seeds
    doc.update({k: v for k, v in options.items() if v is not None})
    return _build(doc, "<arena compare>", default_name="compare")


def _short_name(ref: str) -> str:
    return ref.rpartition(":")[2] if ":" in ref else ref


def _build(doc: dict, where: str, default_name: str) -> Experiment:
    ctx = Ctx(file=where)     # a path, or "<arena compare>" (relative paths: the cwd)
    file = None if where.startswith("<") else where
    cfg = experiment_schema().check(doc, ctx)
    base = ctx.base_dir.resolve()
    scenario_list = doc["scenarios"]
    entries: list[ScenarioEntry] = []
    seen: set[Path] = set()
    for i, item in enumerate(cfg["scenarios"]):
        sub = ctx.child("scenarios", doc).child(i, scenario_list)
        pattern, params = (item, {}) if isinstance(item, str) else (item["file"], item["params"])
        from_name = None if isinstance(item, str) else item["params_from_name"]
        group = None if isinstance(item, str) else item["group"]
        if not isinstance(params, dict) or not all(isinstance(k, str) for k in params):
            raise sub.error("params must be a mapping of names to values", params)
        for path in _expand(pattern, base, sub):
            if path in seen or (file is not None and path == Path(file).resolve()):  # a glob finds itself
                continue
            seen.add(path)
            overrides = {"max_time": cfg["max_time"]} if cfg["max_time"] is not None else None
            scfg = load_scenario(path, overrides)
            if not scfg["robots"]:
                raise sub.error(f"scenario {path} has no robots for the controllers to drive")
            rel = os.path.relpath(path, base)
            fixed = {**_name_params(from_name, path.stem, sub), **params}
            sides = _tournament_sides(scfg, path, sub) if cfg["mode"] == "tournament" else None
            entries.append(ScenarioEntry(path, Path(rel).as_posix(), scfg["name"], len(scfg["robots"]), fixed,
                                         group, sides))
    names = [e.name for e in entries]
    for e in entries:   # two files of the same scenario name: tell them apart by their paths
        if names.count(e.name) > 1:
            e.name = e.rel[:-5] if e.rel.endswith(".yaml") else e.rel
    controllers = {}
    checks = PreRunChecks(base)
    cdoc = doc["controllers"]
    for name, spec in cfg["controllers"].items():
        sub = ctx.child("controllers", doc).child(name, cdoc)
        if isinstance(spec, str):
            spec = {"class": spec, "params": {}, "rate": None, "model": None}
        ref = _absolute_ref(spec["class"], base)
        model = spec.get("model")
        controllers[name] = ControllerSpec(name, ref, dict(spec["params"]), spec.get("rate"),
                                           _plain(load_file(model)) if model is not None else None,
                                           str(model) if model is not None else None)
        checks.controller(name, ref, dict(spec["params"]), sub)
    if cfg["mode"] == "tournament" and len(controllers) < 2:
        raise ctx.child("controllers", doc).error(
            f"a tournament needs at least two controllers, got {len(controllers)}")
    _preflight(entries, controllers, cfg, ctx, doc, checks)
    sweep = cfg["sweep"]
    sdoc = doc.get("sweep", {})
    for key, values in sweep.items():
        sub = ctx.child("sweep", doc).child(key, sdoc)
        for j, value in enumerate(values):
            vctx = sub.child(j, values)
            if key.startswith("controller.params."):
                for spec in controllers.values():
                    checks.controller(spec.name, spec.ref, {**spec.params, key.split(".", 2)[2]: value}, vctx,
                                      sweep=(key, value))
            elif key == "controller.rate":
                checks.local(lambda value=value, vctx=vctx: Number(gt=0).check(value, vctx))
            else:
                checks.local(lambda key=key, value=value, vctx=vctx: _check_sweep_value(entries, key, value, vctx))
    failures = checks.run(time_limit=min(cfg["time_limit"], CHECK_TIME_LIMIT))
    return Experiment(
        name=cfg["name"] or default_name, file=file, base_dir=base, scenarios=entries,
        controllers=controllers, seeds=cfg["seeds"], sweep=sweep, metrics=cfg["metrics"],
        max_time=cfg["max_time"], time_limit=cfg["time_limit"], apply_to=cfg["apply_to"],
        trajectories=cfg["trajectories"], description=cfg["description"], mode=cfg["mode"],
        check_failures=failures)


def _check_sweep_value(entries: list[ScenarioEntry], key: str, value: Any, vctx: Ctx) -> None:
    for entry in entries:
        try:
            load_scenario(entry.path, {key: value})
        except ConfigError as exc:
            raise vctx.error(f"sweep value does not fit {entry.rel}: {exc}") from None


def _tournament_sides(scfg: dict, path: Path, ctx: Ctx) -> list[list[int]]:
    """The two sides of a tournament scenario (arena.game's rule), or an error at ``ctx``."""
    if scfg.get("game") is None:
        raise ctx.error(f"scenario {path} has no game section: a tournament needs a winner")
    try:
        return tournament_sides(scfg)
    except ConfigError as exc:
        raise ctx.error(f"scenario {path}: {exc.message}") from None


def _preflight(entries: list[ScenarioEntry], controllers: dict[str, ControllerSpec], cfg: dict, ctx: Ctx,
               doc: dict, checks: PreRunChecks) -> None:
    """Build every scenario with every controller (no step): a controller that cannot drive
    a scenario's robot (a missing sensor, say) fails now, not in the middle of the batch."""
    for cname, spec in controllers.items():
        where = ctx.child("controllers", doc).child(cname, doc["controllers"])
        for entry in entries:
            robots = _driven(entry, cfg["apply_to"])
            overrides: dict[str, Any] = spec.robot_overrides(robots)
            if cfg["max_time"] is not None:
                overrides["max_time"] = cfg["max_time"]
            checks.scenario(cname, entry.rel, entry.path, overrides, where)


def _plain(value: Any) -> Any:
    """YAML containers as plain dicts and lists (they travel to workers and into JSON)."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_plain(v) for v in value]
    return value


def _expand(pattern: str, base: Path, ctx: Ctx) -> list[Path]:
    full = pattern if os.path.isabs(pattern) else str(base / pattern)
    if globlib.has_magic(pattern):
        found = sorted(Path(p).resolve() for p in globlib.glob(full, recursive=True) if Path(p).is_file())
        if not found:
            raise ctx.error(f"no scenario file matches {pattern!r} (in {base})")
        return found
    path = Path(full)
    if not path.is_file():
        raise ctx.error(f"scenario file not found: {path}")
    return [path.resolve()]


def _absolute_ref(ref: str, base: Path) -> str:
    # "path/file.py:Class" resolves against the experiment file, not the scenario it is put in
    mod, _, attr = ref.rpartition(":")
    if mod and (mod.endswith(".py") or "/" in mod) and not os.path.isabs(mod):
        return f"{(base / mod).resolve()}:{attr}"
    return ref


def _driven(entry: ScenarioEntry, apply_to: str) -> list[int]:
    """The robots a controller may be put on: both sides' in a tournament (it plays either)."""
    if entry.sides is not None:
        return sorted(i for side in entry.sides for i in side)
    return list(range(entry.n_robots) if apply_to == "all" else range(1))


# -------------------------------------------------------------------------------- the grid

def plan(exp: Experiment) -> list[Cell]:
    """Expand the grid: scenario x controller x sweep combination x seed, in that order.

    A tournament (``mode: tournament``) expands scenario x sweep combination x the matches
    of :func:`arena.game.tournament_matches` (every pair of controllers, seed, side order).
    """
    if exp.mode == "tournament":
        return _plan_tournament(exp)
    combos = _combos(exp)
    cells = []
    for entry in exp.scenarios:
        for cname, spec in exp.controllers.items():
            for values, cparams, rate, base in combos:
                overrides = {**base, **spec.robot_overrides(_driven(entry, exp.apply_to), cparams, rate)}
                sweep = tuple(values.items())
                params = tuple(entry.params.items()) + sweep
                for seed in exp.seeds:
                    cells.append(Cell(
                        id=_cell_id(entry.rel, entry.name, cname, seed, sweep), scenario=entry.name,
                        scenario_file=entry.rel, scenario_path=str(entry.path), controller=cname,
                        seed=seed, params=params, sweep=sweep, overrides=overrides, group=entry.group))
    return cells


def _combos(exp: Experiment) -> list[tuple[dict, dict, Any, dict]]:
    """Per sweep combination: its values, controller params, controller rate, scenario overrides."""
    keys = list(exp.sweep)
    out = []
    for combo in (itertools.product(*(exp.sweep[k] for k in keys)) if keys else [()]):
        values = dict(zip(keys, combo))
        cparams = {k.split(".", 2)[2]: v for k, v in values.items() if k.startswith("controller.params.")}
        overrides: dict[str, Any] = {"max_time": exp.max_time} if exp.max_time is not None else {}
        overrides.update({k: v for k, v in values.items() if not k.startswith("controller.")})
        out.append((values, cparams, values.get("controller.rate"), overrides))
    return out


def _plan_tournament(exp: Experiment) -> list[Cell]:
    cells = []
    for entry in exp.scenarios:
        assert entry.sides is not None
        for values, cparams, rate, base in _combos(exp):
            sweep = tuple(values.items())
            params = tuple(entry.params.items()) + sweep
            for seed, a, b in tournament_matches(list(exp.controllers), exp.seeds):
                overrides = dict(base)
                for name, robots in zip((a, b), entry.sides):
                    overrides.update(exp.controllers[name].robot_overrides(robots, cparams, rate))
                name = f"{a} vs {b}"
                cells.append(Cell(
                    id=_cell_id(entry.rel, entry.name, name, seed, sweep), scenario=entry.name,
                    scenario_file=entry.rel, scenario_path=str(entry.path), controller=name, seed=seed,
                    params=params, sweep=sweep, overrides=overrides, group=entry.group, match=(a, b)))
    return cells


def _cell_id(scenario_file: str, scenario: str, controller: str, seed: int, sweep: tuple) -> str:
    key = json.dumps([scenario_file, controller, seed, [[k, v] for k, v in sweep]], default=str)
    digest = hashlib.sha1(key.encode()).hexdigest()[:8]
    stem = re.sub(r"[^A-Za-z0-9_.+-]+", "_", f"{scenario}-{controller}-s{seed}")
    return f"{stem}-{digest}"

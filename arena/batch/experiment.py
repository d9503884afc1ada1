"""Experiments: the file validated whole (every scenario loaded, every controller built on
every scenario's robots), controllers by short name; the grid is :mod:`.plan`, the schema
:mod:`.schema`.

>>> controller_ref("goto_pid"), controller_ref("mypkg.bots:Wanderer")
('arena.controllers.goto_pid:GotoPID', 'mypkg.bots:Wanderer')
"""

from __future__ import annotations

import glob as globlib
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Sequence

from ..config.resources import resolve, resolve_glob
from ..config.scenario import ScenarioSpec, load_scenario
from ..config.schema import Ctx, Number
from ..config.yamlio import load_file
from ..controller import controller_ref
from ..errors import ConfigError
from .checks import PreRunChecks
from .engines import CHECK_TIME_LIMIT
from .schema import experiment_schema
from .tournament import scenario_controllers, tournament_sides

__all__ = ["ControllerSpec", "ScenarioEntry", "Experiment", "controller_ref", "load_experiment",
           "experiment_from_parts", "experiment_from_doc", "tournament_experiment"]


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

    def driven(self, apply_to: str) -> list[int]:
        """The robots a controller may be put on: both sides' in a tournament (it plays either)."""
        if self.sides is not None:
            return sorted(i for side in self.sides for i in side)
        return list(range(self.n_robots) if apply_to == "all" else range(1))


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
    swap: bool = True        # tournaments: each pair on both starting sides
    overrides: dict = field(default_factory=dict)   # `set:`: --set style overrides of every run
    check_failures: list = field(default_factory=list)  # cells failed by pre-run checks (checks.py)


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


def load_experiment(path: str | Path, run_checks: bool = True) -> Experiment:
    """Read and validate an experiment file: raises ConfigError (file, key path, line).

    Every scenario is loaded and validated, and every controller imported and constructed
    with its params (and each swept value), so a bad experiment fails before any run;
    ``run_checks=False`` skips what runs user code (importing and building the controllers).
    """
    path = resolve(path, "experiments")
    doc = load_file(path)
    if not isinstance(doc, dict):
        raise ConfigError("an experiment file must hold a mapping", file=str(path))
    return _build(doc, str(path), default_name=path.stem, run_checks=run_checks)


def experiment_from_parts(scenarios: Sequence[str], controllers: Sequence[str], seeds: Any = None,
                          model: str | None = None, **options: Any) -> Experiment:
    """An experiment without a file (``arena compare``): short or full controller names;
    ``model``: a robot model file for every controller's robot."""
    extra = {"model": model} if model else {}
    doc: dict[str, Any] = {"scenarios": list(scenarios),
                           "controllers": {_short_name(c): {"class": c, **extra}
                                           for c in controllers}}
    if seeds is not None:
        doc["seeds"] = seeds
    doc.update({k: v for k, v in options.items() if v is not None})
    return _build(doc, "<arena compare>", default_name="compare")


def experiment_from_doc(doc: dict[str, Any], where: str = "<experiment>", name: str = "experiment") -> Experiment:
    """An experiment from the mapping an experiment file would hold (relative paths: the cwd)."""
    return _build(doc, where, default_name=name)


def tournament_experiment(scenario: str | Path, controllers: dict[str, Any] | None, seeds: Sequence[int], *,
                          swap: bool = True, overrides: dict[str, Any] | None = None,
                          time_limit: float | None = None) -> Experiment:
    """The ``mode: tournament`` experiment of one scenario (``arena tournament``): every pair of
    ``controllers`` (``{name: spec}``; None: the scenario's own) over ``seeds``."""
    doc: dict[str, Any] = {
        "mode": "tournament", "scenarios": [str(scenario)],
        "controllers": dict(controllers) if controllers is not None else scenario_controllers(scenario),
        "seeds": [int(s) for s in seeds], "swap": swap, "set": dict(overrides or {}),
        "metrics": ["status", "sim_time"], "trajectories": "none"}
    if time_limit is not None:
        doc["time_limit"] = time_limit
    return _build(doc, "<arena tournament>", default_name=f"tournament-{Path(scenario).stem}")


def _short_name(ref: str) -> str:
    return ref.rpartition(":")[2] if ":" in ref else ref


def _build(doc: dict, where: str, default_name: str, run_checks: bool = True) -> Experiment:
    ctx = Ctx(file=where)     # a path, or "<arena compare>" (relative paths: the cwd)
    file = None if where.startswith("<") else where
    cfg = experiment_schema().check(doc, ctx)
    if cfg["randomize"] is not None:   # every run draws its scenario for its seed
        cfg["set"] = {**cfg["set"], "randomize": cfg["randomize"].to_dict()}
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
            try:
                scfg = load_scenario(path, _fixed(cfg))
            except ConfigError as exc:
                if not cfg["set"]:
                    raise
                raise ctx.child("set", doc).error(f"does not fit {path}: {exc}") from None
            if not scfg.robots:
                raise sub.error(f"scenario {path} has no robots for the controllers to drive")
            rel = os.path.relpath(path, base)
            fixed = {**_name_params(from_name, path.stem, sub), **params}
            sides = _tournament_sides(scfg, path, sub) if cfg["mode"] == "tournament" else None
            entries.append(ScenarioEntry(path, Path(rel).as_posix(), scfg.name, len(scfg.robots), fixed,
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
                checks.local(lambda key=key, value=value, vctx=vctx: _check_sweep_value(entries, key, value, vctx,
                                                                                        _fixed(cfg)))
    failures = checks.run(time_limit=min(cfg["time_limit"], CHECK_TIME_LIMIT)) if run_checks else []
    return Experiment(
        name=cfg["name"] or default_name, file=file, base_dir=base, scenarios=entries,
        controllers=controllers, seeds=cfg["seeds"], sweep=sweep, metrics=cfg["metrics"],
        max_time=cfg["max_time"], time_limit=cfg["time_limit"], apply_to=cfg["apply_to"],
        trajectories=cfg["trajectories"], description=cfg["description"], mode=cfg["mode"],
        swap=cfg["swap"], overrides=cfg["set"], check_failures=failures)


def _check_sweep_value(entries: list[ScenarioEntry], key: str, value: Any, vctx: Ctx, fixed: dict) -> None:
    for entry in entries:
        try:
            load_scenario(entry.path, {**fixed, key: value})
        except ConfigError as exc:
            raise vctx.error(f"sweep value does not fit {entry.rel}: {exc}") from None


def _fixed(cfg: dict) -> dict[str, Any]:
    """The overrides every run of an experiment makes: its `set:` and its max_time."""
    out = dict(cfg["set"])
    if cfg["max_time"] is not None:
        out["max_time"] = cfg["max_time"]
    return out


def _tournament_sides(scfg: ScenarioSpec, path: Path, ctx: Ctx) -> list[list[int]]:
    """The two sides of a tournament scenario, or an error at ``ctx``."""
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
            overrides: dict[str, Any] = {**_fixed(cfg), **spec.robot_overrides(entry.driven(cfg["apply_to"]))}
            checks.scenario(cname, entry.rel, entry.path, overrides, where)


def _plain(value: Any) -> Any:
    """YAML containers as plain dicts and lists (they travel to workers and into JSON)."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_plain(v) for v in value]
    return value


def _expand(pattern: str, base: Path, ctx: Ctx) -> list[Path]:
    """The scenario files of one ``scenarios:`` entry: a path, a shipped scenario's short name
    (``nav/open_01``) or a glob (:mod:`arena.config.resources`)."""
    where = {"file": ctx.file if ctx.file and not ctx.file.startswith("<") else None,
             "key": ctx.path or None, "line": ctx.line}
    if globlib.has_magic(pattern):
        return [p.resolve() for p in resolve_glob(pattern, "worlds", base, **where)]
    path = resolve(pattern, "worlds", base, **where)
    if not path.is_file():
        raise ctx.error(f"not a regular file: {path}")
    return [path.resolve()]


def _absolute_ref(ref: str, base: Path) -> str:
    # "path/file.py:Class" resolves against the experiment file, not the scenario it is put in
    mod, _, attr = ref.rpartition(":")
    if mod and (mod.endswith(".py") or "/" in mod) and not os.path.isabs(mod):
        return f"{(base / mod).resolve()}:{attr}"
    return ref

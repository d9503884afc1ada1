"""The grid of an experiment: one :class:`Cell` per run, each an independent deterministic run.

``arena.load(cell.scenario_path, seed=cell.seed, overrides=cell.overrides).run()`` repeats a
cell; :meth:`Cell.command` is the same as an ``arena run`` command line.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import re
import shlex
from dataclasses import dataclass, field
from typing import Any

from ..recording.results import _finite
from .experiment import Experiment
from .tournament import tournament_matches

__all__ = ["Cell", "plan"]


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



def plan(exp: Experiment) -> list[Cell]:
    """Expand the grid: scenario x controller x sweep combination x seed, in that order.

    A tournament (``mode: tournament``) expands scenario x sweep combination x the matches
    of :func:`arena.batch.tournament.tournament_matches` (every pair of controllers, seed, and
    side order unless ``swap: false``).
    """
    if exp.mode == "tournament":
        return _plan_tournament(exp)
    combos = _combos(exp)
    cells = []
    for entry in exp.scenarios:
        for cname, spec in exp.controllers.items():
            for values, cparams, rate, base in combos:
                overrides = {**base, **spec.robot_overrides(entry.driven(exp.apply_to), cparams, rate)}
                sweep = tuple(values.items())
                params = tuple(entry.params.items()) + sweep
                for seed in exp.seeds:
                    cells.append(Cell(
                        id=_cell_id(entry.rel, entry.name, cname, seed, sweep, exp.overrides), scenario=entry.name,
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
        overrides: dict[str, Any] = dict(exp.overrides)
        if exp.max_time is not None:
            overrides["max_time"] = exp.max_time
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
            for seed, a, b in tournament_matches(list(exp.controllers), exp.seeds, exp.swap):
                overrides = dict(base)
                for name, robots in zip((a, b), entry.sides):
                    overrides.update(exp.controllers[name].robot_overrides(robots, cparams, rate))
                name = f"{a} vs {b}"
                cells.append(Cell(
                    id=_cell_id(entry.rel, entry.name, name, seed, sweep, exp.overrides), scenario=entry.name,
                    scenario_file=entry.rel, scenario_path=str(entry.path), controller=name, seed=seed,
                    params=params, sweep=sweep, overrides=overrides, group=entry.group, match=(a, b)))
    return cells


def _cell_id(scenario_file: str, scenario: str, controller: str, seed: int, sweep: tuple,
             fixed: dict[str, Any] | None = None) -> str:
    # the experiment's `set:` overrides name the run too (none: the ids of earlier batches)
    parts: list[Any] = [scenario_file, controller, seed, [[k, v] for k, v in sweep]]
    if fixed:
        parts.append(sorted(fixed.items()))
    key = json.dumps(parts, default=str)
    digest = hashlib.sha1(key.encode()).hexdigest()[:8]
    stem = re.sub(r"[^A-Za-z0-9_.+-]+", "_", f"{scenario}-{controller}-s{seed}")
    return f"{stem}-{digest}"

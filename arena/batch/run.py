"""The batch: run every cell not yet recorded and write the rows as they finish; a
tournament is played the same way."""

from __future__ import annotations

import json
import os
import signal
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

from ..errors import ConfigError
from ..recording.results import _finite
from .cell import FAILED_STATUSES, _failed
from .checks import failure_for
from .engines import _run_dask, _run_local
from .experiment import Experiment, tournament_experiment
from .plan import Cell, plan
from .pool import _prefork
from .progress import _Progress
from .results import _atomic_write, _csv_columns, _finalize, _row, _Writer, read_results

DEFAULT_RETRY_CRASHED = 1   # a crashed run is run once more (a worker killed by the system, say)

__all__ = ["BatchOutcome", "run_batch", "tournament"]


@dataclass
class BatchOutcome:
    """What :func:`run_batch` did: cells in the grid, runs made now, runs skipped as already
    recorded, failed runs in the final results, the final rows (grid order) and the time."""

    out_dir: Path
    total: int
    ran: int
    skipped: int
    failed: int
    rows: list[dict]
    wall_time: float


def run_batch(exp: Experiment, out_dir: str | Path, *, workers: int | None = None, engine: str = "local",
              scheduler: str | None = None, resume: bool = False, force: bool = False,
              quiet: bool = False, retry_crashed: int = DEFAULT_RETRY_CRASHED) -> BatchOutcome:
    """Run every cell of ``exp`` not yet recorded in ``out_dir``; return the final rows.

    Raises ConfigError when ``out_dir`` already holds results and neither ``resume`` nor
    ``force`` is given. An interrupt (Ctrl-C, SIGTERM) stops the workers, keeps every row
    already written and re-raises KeyboardInterrupt. A cell whose worker process died
    (``crashed``) is run again, now or when resumed, until it has crashed ``1 +
    retry_crashed`` times in all. Cells that failed the experiment's pre-run checks
    (:mod:`arena.batch.checks`) are recorded with the check's error and not run.
    """
    out = Path(out_dir)
    cells = plan(exp)
    columns = _csv_columns(exp, cells)
    jsonl = out / "results.jsonl"
    if jsonl.exists() and jsonl.stat().st_size and not (resume or force):
        raise ConfigError(f"{out} already holds results: pass --resume to continue them or --force "
                          "to start again", file=str(jsonl))
    if force and not resume:
        for name in ("results.jsonl", "results.csv"):
            (out / name).unlink(missing_ok=True)
    out.mkdir(parents=True, exist_ok=True)
    existing = read_results(out) if resume else []
    cell_ids = {c.id for c in cells}
    # a crashed cell is run again while it has crashed at most retry_crashed times
    crashes = {r["id"]: r.get("crashes", 1) for r in existing if r.get("status") == "crashed"}
    done_ids = {r["id"] for r in existing
                if r["id"] in cell_ids and crashes.get(r["id"], retry_crashed + 1) > retry_crashed}
    todo = [c for c in cells if c.id not in done_ids]
    retried = sum(1 for c in todo if c.id in crashes)
    _write_manifest(out, exp, cells)
    workers = max(1, workers or os.cpu_count() or 1)
    first_seed = min(exp.seeds)
    by_task: dict[str, Cell] = {c.id: c for c in todo}
    checked = [(c, failure_for(c.match or (c.controller,), c.scenario_file, c.sweep, exp.check_failures))
               for c in todo]
    tasks = [dict(_task(c, exp, exp.trajectories == "all" or (exp.trajectories == "first_seed" and c.seed == first_seed)),
                  retry_crashed=retry_crashed, crashes=crashes.get(c.id, 0))
             for c, failure in checked if failure is None]
    prefailed = [(c, failure) for c, failure in checked if failure is not None]
    writer = _Writer(out, columns, existing)
    # fork the workers' children now, while this process is warm and has a single thread (for
    # the local engine, and for the Dask LocalCluster we start, whose workers are threads here)
    own_workers = engine == "local" or (engine == "dask" and not scheduler)
    prestarted = _prefork(min(workers, len(tasks))) if own_workers and tasks else []
    progress = _Progress(len(cells), len(done_ids), quiet=quiet)
    if done_ids or retried:
        progress.log(f"resuming: {len(done_ids)} of {len(cells)} runs already recorded in {jsonl}"
                     + (f"; {retried} crashed runs run again" if retried else ""))
    for failure in {id(f): f for _, f in prefailed}.values():
        progress.log(f"{failure['error']} -> its runs are recorded as {failure['status']}")
    progress.log(f"{exp.name}: {len(todo)} runs on {workers if engine == 'local' or not scheduler else 'the'} "
                 f"{engine} worker{'s' if workers != 1 or scheduler else ''} -> {out}")
    failed = 0
    start = time.monotonic()

    def on_result(task: dict, payload: dict) -> None:
        nonlocal failed
        cell = by_task[task["id"]]
        row = _row(cell, payload)
        writer.write(row, payload, cell)
        failed += row["status"] in FAILED_STATUSES
        progress.update(row)

    old_term = None
    if threading.current_thread() is threading.main_thread():
        def _on_term(signum, frame):
            raise KeyboardInterrupt
        old_term = signal.signal(signal.SIGTERM, _on_term)
    try:
        for cell, failure in prefailed:
            on_result({"id": cell.id}, _failed(failure["status"], failure["error"]))
        if tasks:
            if engine == "local":
                _run_local(tasks, workers, on_result, prestarted)
            elif engine == "dask":
                _run_dask(tasks, workers, scheduler, on_result, progress.log, prestarted)
            else:
                raise ConfigError(f"unknown engine {engine!r}; expected 'local' or 'dask'", key="--engine")
    except KeyboardInterrupt:
        progress.close()
        writer.close()
        print(f"arena batch: interrupted; {progress.done} of {len(cells)} runs recorded in {jsonl}; "
              "continue with --resume", file=sys.stderr)
        raise
    finally:
        if old_term is not None:
            signal.signal(signal.SIGTERM, old_term)
        progress.close()
    writer.close()
    rows = _finalize(out, cells, columns)
    wall = time.monotonic() - start
    total_failed = sum(1 for r in rows if r["status"] in FAILED_STATUSES)
    if not quiet:
        print(f"{len(todo)} runs in {wall:.1f} s, {total_failed} failed; results: {jsonl}")
    return BatchOutcome(out, len(cells), len(todo), len(done_ids), total_failed, rows, wall)


def _task(cell: Cell, exp: Experiment, store_trajectory: bool) -> dict:
    return {"id": cell.id, "scenario_path": cell.scenario_path,
            "scenario_rel_cwd": _relpath(cell.scenario_path),
            "seed": cell.seed, "overrides": cell.overrides, "metrics": list(exp.metrics),
            "apply_to": "all" if cell.match else exp.apply_to, "trajectory": store_trajectory,
            "time_limit": exp.time_limit, "match": list(cell.match) if cell.match else None}


def _relpath(path: str) -> str:
    try:
        return os.path.relpath(path)
    except ValueError:  # pragma: no cover - another drive on Windows
        return path


def _write_manifest(out: Path, exp: Experiment, cells: list[Cell]) -> None:
    doc = {"name": exp.name, "file": exp.file, "description": exp.description, "mode": exp.mode,
           "swap": exp.swap, "set": exp.overrides,
           "metrics": exp.metrics, "seeds": exp.seeds, "sweep": exp.sweep,
           "controllers": {n: {"class": s.ref, "params": s.params, "rate": s.rate, "model": s.model_file}
                           for n, s in exp.controllers.items()},
           "scenarios": [{"file": e.rel, "path": str(e.path), "name": e.name, "params": e.params,
                          "group": e.group} for e in exp.scenarios],
           "cells": len(cells), "ids": [c.id for c in cells]}
    _atomic_write(out / "experiment.json", (json.dumps(_finite(doc), indent=1) + "\n").encode())


def tournament(scenario: str | Path, controllers: dict[str, Any] | None = None, seeds: Sequence[int] = (0,), *,
               swap: bool = True, overrides: dict[str, Any] | None = None, workers: int = 1,
               out: str | Path | None = None, time_limit: float | None = None, quiet: bool = True) -> list[dict]:
    """Play every pair of controllers on a two-sided game scenario, over seeds and both sides,
    as a ``mode: tournament`` batch (isolated, crash-safe runs; the rows are on disk as they finish).

    Args:
        scenario: a scenario file with a game and at least two competitors (robots, or
            teams when robots have ``team``); the first two are the sides.
        controllers: ``{name: spec}`` with spec ``"module:Class"`` or ``{class, params}``;
            None takes the distinct controllers of the scenario's robots.
        seeds: one match per seed (and per side order when ``swap``).
        overrides: ``--set``-style overrides of every match.
        workers: worker processes.
        out: the results directory (default: a temporary one, removed afterwards).

    Returns:
        The batch rows, one per match in play order: ``a``, ``b`` (controller names; ``a``
        plays ``a_side``), ``seed``, ``status``, ``a_side``, ``b_side``, ``winner`` (a name or
        ``"draw"``; absent when the match failed), ``reason``, ``score_a``, ``score_b`` and
        ``metrics["sim_time"]``.

    Raises:
        ConfigError: the scenario is no two-sided game, or fewer than two controllers.
    """
    exp = tournament_experiment(scenario, controllers, seeds, swap=swap, overrides=overrides,
                                time_limit=time_limit)
    if out is not None:
        return run_batch(exp, out, workers=workers, force=True, quiet=quiet).rows
    with tempfile.TemporaryDirectory(prefix="arena-tournament-") as tmp:
        return run_batch(exp, tmp, workers=workers, quiet=quiet).rows


"""Batch experiments: a grid of scenarios x controllers x sweeps x seeds (DESIGN §4, §6).

An experiment file (``worlds/experiments/*.yaml``) names scenarios (paths or globs),
controllers by a name of their own, seeds, optional parameter sweeps and the metrics to
record. :func:`load_experiment` validates it whole (every scenario is loaded, every
controller imported, constructed and put on every scenario's robot) before any run
starts; :func:`plan` expands it into :class:`Cell` s, each an independent deterministic
run::

    arena.load(cell.scenario_path, seed=cell.seed, overrides=cell.overrides).run()

:func:`run_batch` runs the cells in isolated worker processes (the local engine: one per
core) or on a Dask cluster, and appends one row per finished run to ``DIR/results.jsonl``
(flushed and fsync'ed) and ``DIR/results.csv``, so nothing already finished is lost to a
crash, a kill or Ctrl-C; ``resume=True`` skips the cells already recorded. Each worker is a
child process that the engine kills when a run exceeds its wall-clock limit and replaces
when it dies, so one bad run never stops the batch.

Modules: :mod:`.schema` (the file's keys), :mod:`.experiment` (the validated file),
:mod:`.plan` (its grid of cells), :mod:`.tournament` (sides, matches and outcomes of a
``mode: tournament`` experiment), :mod:`.cell` (one run, as a row), :mod:`.worker` (the
isolated child processes; :mod:`.child` is their side, :mod:`.pool` the warm ones),
:mod:`.engines` (local, Dask), :mod:`.results` (the results directory), :mod:`.progress`,
:mod:`.run` (:func:`run_batch`, :func:`tournament`); ``arena batch|compare|tournament`` is
:mod:`arena.cli.batch`.

>>> from arena.batch import controller_ref
>>> controller_ref("goto_pid")
'arena.controllers.goto_pid:GotoPID'
"""

from __future__ import annotations

from .cell import FAILED_STATUSES, run_cell
from .experiment import (ControllerSpec, Experiment, controller_ref, experiment_from_doc, experiment_from_parts,
                         load_experiment, tournament_experiment)
from .plan import Cell, plan
from .results import read_results
from .run import BatchOutcome, run_batch, tournament
from .schema import DEFAULT_METRICS, METRICS, experiment_schema
from .tournament import match_outcome, scenario_controllers, tournament_matches, tournament_sides
from .worker import WorkerProcess

__all__ = ["Experiment", "ControllerSpec", "Cell", "load_experiment", "experiment_from_parts",
           "experiment_from_doc", "experiment_schema", "plan", "run_batch", "BatchOutcome", "run_cell",
           "WorkerProcess", "controller_ref", "read_results", "FAILED_STATUSES", "METRICS", "DEFAULT_METRICS",
           "tournament", "tournament_experiment", "tournament_sides", "tournament_matches", "match_outcome", "scenario_controllers"]

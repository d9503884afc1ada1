"""``arena batch``, ``arena compare`` and ``arena tournament``: many runs, then their report."""

from __future__ import annotations

import argparse
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

from ..batch import (FAILED_STATUSES, BatchOutcome, Experiment, experiment_from_parts, load_experiment, run_batch,
                     tournament_experiment)
from ..batch.run import DEFAULT_RETRY_CRASHED
from ..config.scenario import parse_overrides
from ..config.yamlio import loads
from ..errors import ConfigError
from ..report import tournament_table, write_report
from ..report import print_table
from .options import SEEDS_HELP, add_max_time, add_scenario, add_seeds, add_set, add_workers
from .registry import COMMANDS, Command

__all__ = ["Batch", "Compare", "Tournament"]


def _engine_arguments(p: argparse.ArgumentParser) -> None:
    add_workers(p)
    p.add_argument("--engine", choices=("local", "dask"), default="local",
                   help="where the runs go: local worker processes, or a Dask cluster (the 'dask' extra)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="Dask scheduler, e.g. tcp://10.0.0.5:8786 (default: a LocalCluster)")
    p.add_argument("--out", default=None, metavar="DIR", help="results directory")
    p.add_argument("--resume", action="store_true",
                   help="skip the runs already recorded in DIR (runs recorded as crashed are run again)")
    p.add_argument("--retry-crashed", type=int, default=DEFAULT_RETRY_CRASHED, metavar="N",
                   help="run a run whose worker process died up to N more times, now or on --resume "
                        f"(default {DEFAULT_RETRY_CRASHED}; 0: never)")
    p.add_argument("--force", action="store_true", help="discard the results already in DIR")
    p.add_argument("--quiet", action="store_true",
                   help="no progress or tables: print only where the report (or, with --no-report, the results) went")
    p.add_argument("--no-report", action="store_true", help="do not write the report at the end")


def _batch(exp: Experiment, out: str, args: argparse.Namespace, quiet_report: bool = False) -> BatchOutcome:
    if args.retry_crashed < 0:
        raise ConfigError("expected a number of retries >= 0", key="--retry-crashed", found=str(args.retry_crashed))
    if args.scheduler and args.engine != "dask":
        args.engine = "dask"
    outcome = run_batch(exp, out, workers=args.workers, engine=args.engine, scheduler=args.scheduler,
                        resume=args.resume, force=args.force, quiet=args.quiet, retry_crashed=args.retry_crashed)
    if not args.no_report:
        write_report(out, quiet=args.quiet or quiet_report, announce=not quiet_report)
    elif args.quiet and not quiet_report:
        print(f"results: {Path(out) / 'results.jsonl'}")
    return outcome


def _run(exp: Experiment, out: str, args: argparse.Namespace) -> int:
    return 1 if _batch(exp, out, args).failed else 0     # 1 when a run raised, hung or crashed


@COMMANDS.register("batch")
class Batch(Command):
    help = "run an experiment: scenarios x controllers x seeds"
    description = ("Run every cell of an experiment file in parallel worker processes (or on a Dask "
                   "cluster); append each result to DIR/results.jsonl and DIR/results.csv; write the report.")

    def arguments(self, p: argparse.ArgumentParser) -> None:
        p.add_argument("experiment", metavar="EXPERIMENT",
                       help="experiment: a YAML file, or a shipped one by name (bug_comparison; "
                            "`arena list experiments`)")
        add_seeds(p, help=SEEDS_HELP + " (default: the experiment's seeds)")
        _engine_arguments(p)

    def run(self, args: argparse.Namespace) -> int:
        exp = load_experiment(args.experiment)
        if args.seeds is not None:
            exp = replace(exp, seeds=args.seeds)
        return _run(exp, args.out or str(Path("out") / exp.name), args)


@COMMANDS.register("compare")
class Compare(Command):
    help = "compare controllers on worlds over seeds"
    description = "Like `arena batch` without an experiment file."

    def arguments(self, p: argparse.ArgumentParser) -> None:
        p.add_argument("worlds", nargs="+", metavar="SCENARIO",
                       help="scenario files, shipped scenarios by name (nav/open_01) or globs ('nav/open_*')")
        p.add_argument("--controllers", required=True, metavar="NAMES",
                       help="comma-separated: shipped controllers by name (bug1,tangent_bug; `arena list "
                            "controllers`), module:Class or file.py:Class")
        add_seeds(p, default=[0])
        add_max_time(p)
        p.add_argument("--time-limit", type=float, default=None, metavar="SECONDS", help="wall-clock seconds per run")
        p.add_argument("--model", default=None, metavar="ROBOT",
                       help="robot model for every controller's robot (a file, or a shipped model by name: "
                            "nav_lidar), e.g. one with the sensors they all need")
        _engine_arguments(p)

    def run(self, args: argparse.Namespace) -> int:
        controllers = [c.strip() for c in args.controllers.split(",") if c.strip()]
        if not controllers:
            raise ConfigError("expected at least one controller", key="--controllers")
        try:
            exp = experiment_from_parts(args.worlds, controllers, seeds=args.seeds, model=args.model,
                                        max_time=args.max_time, time_limit=args.time_limit)
        except ConfigError as exc:
            raise _on_command_line(exc, {"scenarios": "SCENARIO", "controllers": "--controllers", "seeds": "--seeds",
                                         "max_time": "--max-time", "time_limit": "--time-limit"},
                                   model="--model") from None
        return _run(exp, args.out or str(Path("out") / time.strftime("compare-%Y%m%d-%H%M%S")), args)


def _on_command_line(exc: ConfigError, options: dict[str, str], model: str | None = None) -> ConfigError:
    """An error in the experiment a command builds from its options, told as the option's:
    ``scenarios[1]: ...`` is ``SCENARIO (2nd): ...``, ``seeds`` is ``--seeds``. Errors inside a
    real file (a scenario, a robot model) keep naming that file."""
    if exc.file and not exc.file.startswith("<"):
        return exc
    key = exc.key or ""
    head, _, rest = key.partition(".")
    root = head.partition("[")[0]
    if root not in options:
        return ConfigError(exc.message, key=exc.key, found=exc.found)
    option = options[root]
    if model is not None and rest.endswith("model"):
        option = model
    elif "[" in head:
        option += f" {head[head.index('['):]}"
    elif rest:
        option += f" {rest.partition('.')[0]}"
    return ConfigError(exc.message, key=option, found=exc.found)


def _contestant(text: str) -> tuple[str, Any]:
    """``NAME=SPEC`` of ``-c``: SPEC is YAML (``module:Class`` or ``{class: ..., params: ...}``)."""
    name, sep, spec = text.partition("=")
    if not sep or not name or not spec:
        raise ConfigError("expected NAME=SPEC (SPEC: 'module:Class' or '{class: ..., params: {...}}')",
                          key=f"--controller {text}")
    try:
        return name, loads(spec)
    except ConfigError as exc:
        raise ConfigError(exc.message, key=f"--controller {name}", found=exc.found) from None


@COMMANDS.register("tournament")
class Tournament(Command):
    help = "every pair of controllers over seeds and both sides; a table"
    description = ("Play every pair of controllers on a two-sided game scenario over seeds and both "
                   "starting sides, as a batch (isolated, crash-safe runs in DIR), and print a table.")

    def arguments(self, p: argparse.ArgumentParser) -> None:
        add_scenario(p, help="a scenario with a game and two sides: a file, or a shipped one by name (games/sumo)")
        p.add_argument("-c", "--controller", action="append", metavar="NAME=SPEC",
                       help="a contestant (repeatable): NAME=bug2, NAME='module:Class' or "
                            "NAME='{class: ..., params: {...}}' (default: the scenario's own controllers)")
        add_seeds(p, default=[0])
        p.add_argument("--no-swap", action="store_true", help="play each pair on one side order only")
        add_set(p)
        p.add_argument("--time-limit", type=float, default=None, metavar="SECONDS", help="wall-clock seconds per match")
        p.add_argument("--matches", action="store_true", help="also print every match")
        _engine_arguments(p)

    def run(self, args: argparse.Namespace) -> int:
        controllers = dict(_contestant(c) for c in args.controller) if args.controller else None
        try:
            exp = tournament_experiment(args.scenario, controllers, args.seeds, swap=not args.no_swap,
                                        overrides=parse_overrides(args.set), time_limit=args.time_limit)
        except ConfigError as exc:
            raise _on_command_line(exc, {"scenarios": "SCENARIO", "controllers": "--controller", "seeds": "--seeds",
                                         "set": "--set", "time_limit": "--time-limit"}) from None
        out = args.out or str(Path("out") / time.strftime(f"{exp.name}-%Y%m%d-%H%M%S"))
        outcome = _batch(exp, out, args, quiet_report=True)   # the tables below are the output
        rows = outcome.rows
        played = [r for r in rows if r["status"] not in FAILED_STATUSES and "winner" in r]
        if args.matches:
            print_table(("a", "b", "seed", "a_side", "winner", "score_a", "score_b", "t", "reason"),
                        [(r["a"], r["b"], str(r["seed"]), r.get("a_side", "?"),
                          r["status"] if r["status"] in FAILED_STATUSES else r.get("winner", "?"),
                          f"{r.get('score_a', 0.0):g}", f"{r.get('score_b', 0.0):g}",
                          f"{r['metrics'].get('sim_time') or 0.0:.1f}", str(r.get("reason") or r.get("error") or ""))
                         for r in rows])
            print()
        header, table = tournament_table(played)
        print_table(header, table)
        if len(played) < len(rows):
            print(f"{len(rows) - len(played)} matches failed and are left out (see {out}/report.md)")
        print(f"results: {out}")
        return 1 if outcome.failed else 0

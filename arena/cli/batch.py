"""``arena batch``, ``arena compare`` and ``arena tournament``: many runs, then their report."""

from __future__ import annotations

import argparse
import time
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
from .registry import COMMANDS, Command

__all__ = ["Batch", "Compare", "Tournament"]


def _engine_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: one per core)")
    p.add_argument("--engine", choices=("local", "dask"), default="local")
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
        p.add_argument("experiment", help="experiment YAML file (worlds/experiments/*.yaml)")
        _engine_arguments(p)

    def run(self, args: argparse.Namespace) -> int:
        exp = load_experiment(args.experiment)
        return _run(exp, args.out or str(Path("out") / exp.name), args)


@COMMANDS.register("compare")
class Compare(Command):
    help = "compare controllers on worlds over seeds"
    description = "Like `arena batch` without an experiment file."

    def arguments(self, p: argparse.ArgumentParser) -> None:
        p.add_argument("worlds", nargs="+", help="scenario files")
        p.add_argument("--controllers", required=True,
                       help="comma-separated: short names (bug1, tangent_bug) or module:Class")
        p.add_argument("--seeds", default="0", help="seeds: a range like 1-10 or a list like 1,2,5")
        p.add_argument("--max-time", type=float, default=None, help="simulated seconds per run")
        p.add_argument("--time-limit", type=float, default=None, help="wall-clock seconds per run")
        p.add_argument("--model", default=None, metavar="ROBOT.yaml",
                       help="robot model for every controller's robot (e.g. one with the sensors they all need)")
        _engine_arguments(p)

    def run(self, args: argparse.Namespace) -> int:
        controllers = [c.strip() for c in args.controllers.split(",") if c.strip()]
        if not controllers:
            raise ConfigError("expected at least one controller", key="--controllers")
        exp = experiment_from_parts(args.worlds, controllers, seeds=args.seeds, model=args.model,
                                    max_time=args.max_time, time_limit=args.time_limit)
        return _run(exp, args.out or str(Path("out") / time.strftime("compare-%Y%m%d-%H%M%S")), args)


def _contestant(text: str) -> tuple[str, Any]:
    """``NAME=SPEC`` of ``-c``: SPEC is YAML (``module:Class`` or ``{class: ..., params: ...}``)."""
    name, sep, spec = text.partition("=")
    if not sep or not name or not spec:
        raise ConfigError("expected NAME=SPEC (SPEC: 'module:Class' or '{class: ..., params: {...}}')",
                          key=f"--controller {text}")
    return name, loads(spec, file=f"<--controller {name}>")


@COMMANDS.register("tournament")
class Tournament(Command):
    help = "every pair of controllers over seeds and both sides; a table"
    description = ("Play every pair of controllers on a two-sided game scenario over seeds and both "
                   "starting sides, as a batch (isolated, crash-safe runs in DIR), and print a table.")

    def arguments(self, p: argparse.ArgumentParser) -> None:
        p.add_argument("scenario", help="scenario with a game and two competitors")
        p.add_argument("-c", "--controller", action="append", metavar="NAME=SPEC",
                       help="a contestant: NAME='module:Class' or NAME='{class: ..., params: {...}}' "
                            "(default: the scenario's own controllers)")
        p.add_argument("--seeds", type=int, nargs="+", default=[0])
        p.add_argument("--no-swap", action="store_true", help="play each pair on one side order only")
        p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a scenario key")
        p.add_argument("--time-limit", type=float, default=None, help="wall-clock seconds per match")
        p.add_argument("--matches", action="store_true", help="also print every match")
        _engine_arguments(p)

    def run(self, args: argparse.Namespace) -> int:
        controllers = dict(_contestant(c) for c in args.controller) if args.controller else None
        exp = tournament_experiment(args.scenario, controllers, args.seeds, swap=not args.no_swap,
                                    overrides=parse_overrides(args.set), time_limit=args.time_limit)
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

"""``arena run`` and ``arena validate``: one scenario headless; files checked without running."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..batch import load_experiment
from ..config.scenario import parse_overrides, robot_model_schema
from ..config.schema import Ctx
from ..config.yamlio import load_file
from ..errors import ConfigError
from ..report import plot_run
from ..sim import load
from ..report import print_table
from ..video import VideoRecorder
from .registry import COMMANDS, Command

__all__ = ["Run", "Validate", "scenario_overrides"]


def scenario_overrides(args: argparse.Namespace) -> dict:
    """The ``--set`` (and ``--max-time``) options as overrides; a bad one names the scenario."""
    try:
        overrides = parse_overrides(args.set)
    except ConfigError as exc:   # name the scenario the override was meant for
        raise ConfigError(exc.message, file=args.scenario, key=exc.key, line=exc.line, found=exc.found) from None
    if getattr(args, "max_time", None) is not None:
        overrides["max_time"] = args.max_time
    return overrides


@COMMANDS.register("run")
class Run(Command):
    help = "run a scenario headless and print a summary"
    description = "Run a scenario headless; print a per-robot summary table."

    def arguments(self, p: argparse.ArgumentParser) -> None:
        p.add_argument("scenario", help="scenario YAML file")
        p.add_argument("--seed", type=int, default=None, help="override the scenario's seed")
        p.add_argument("--max-time", type=float, default=None, help="simulated seconds [s]")
        p.add_argument("--set", action="append", metavar="KEY=VALUE",
                       help="override a key, e.g. robots[0].pose=[1,2,0]")
        p.add_argument("--out", help="write the RunResult JSON here")
        p.add_argument("--plot", help="write a picture of the map and trajectories here (PNG)")
        p.add_argument("--video", help="record the run as a GIF (or MP4 / a folder of PNGs)")
        p.add_argument("--fps", type=float, default=20.0, help="video frames per simulated second")

    def run(self, args: argparse.Namespace) -> int:
        sim = load(args.scenario, seed=args.seed, overrides=scenario_overrides(args))
        recorder = VideoRecorder(sim, args.video, fps=args.fps) if args.video else None
        result = sim.run()
        if recorder is not None:
            recorder.close()
            print(f"video: {args.video}")
        print(f"{result.scenario}  seed {result.seed}  t={result.sim_time:.2f}s  steps {result.steps}  "
              f"wall {result.wall_time:.2f}s  (x{result.sim_time / max(result.wall_time, 1e-9):.0f} real time)")
        print_table(("robot", "status", "time_to_goal", "path", "collisions", "final pose"), result.summary_rows())
        if result.ranking:
            print("ranking: " + " > ".join(result.ranking))
        if result.scores:
            print("scores: " + ", ".join(f"{k} {v:g}" for k, v in result.scores.items()))
        if args.out:
            Path(args.out).parent.mkdir(parents=True, exist_ok=True)
            result.to_json(args.out)
            print(f"result: {args.out}")
        if args.plot:
            Path(args.plot).parent.mkdir(parents=True, exist_ok=True)
            plot_run(sim, result, args.plot)
            print(f"picture: {args.plot}")
        errors = [name for name, r in result.robots.items() if r.status == "error"]
        for name in errors:
            print(f"\ncontroller of {name} raised:\n{result.robots[name].error}", file=sys.stderr)
        return 1 if errors else 0


@COMMANDS.register("validate")
class Validate(Command):
    help = "check scenario, robot or experiment files without running them"

    def arguments(self, p: argparse.ArgumentParser) -> None:
        p.add_argument("files", nargs="+")

    def run(self, args: argparse.Namespace) -> int:
        bad = 0
        for path in args.files:
            try:
                doc = load_file(path)
                if isinstance(doc, dict) and "scenarios" in doc and "controllers" in doc:
                    failures = load_experiment(path).check_failures
                    if failures:    # a controller that raises, hangs or crashes when its robot is built
                        f = failures[0]
                        raise ConfigError(f["error"], file=f["file"], key=f["key"], line=f["line"])
                elif isinstance(doc, dict) and "drive" in doc and "world" not in doc:
                    robot_model_schema().check(doc, Ctx(file=str(path)))
                else:
                    load(path)
                print(f"ok     {path}")
            except ConfigError as exc:
                bad += 1
                print(f"error  {exc}")
        return 2 if bad else 0

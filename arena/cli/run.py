"""``arena run`` and ``arena validate``: one scenario headless; files checked without running."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..batch import load_experiment
from ..config.scenario import parse_overrides, robot_model_schema
from ..config.schema import Ctx
from ..config.yamlio import load_file
from ..draw import LAYER_NAMES, Layers
from ..errors import ConfigError
from ..report import load_reference, print_table, save_run_plot, store_deviation
from ..sim import Simulation, load
from ..video import VideoRecorder
from .options import add_max_time, add_scenario, add_seed, add_set, seconds
from .registry import COMMANDS, Command

__all__ = ["Run", "Validate", "scenario_overrides", "add_picture_arguments", "followed_robot", "video_recorder"]


def add_picture_arguments(p: argparse.ArgumentParser, window: bool = False) -> None:
    """The options of pictures and videos, the same on ``arena run`` and ``arena view``."""
    p.add_argument("--video", metavar="OUT",
                   help="record the run as a GIF (or .mp4/.webm/.mkv/.mov through ffmpeg, or a folder of PNGs)")
    p.add_argument("--fps", type=float, default=20.0, help="video frames per simulated second (default 20)")
    p.add_argument("--layers", default=None, metavar="LIST",
                   help="what to draw, e.g. trails,beams,events,zones,grid,hud (exactly those), or changes: "
                        f"-trails,+grid (layers: {', '.join(LAYER_NAMES)}; beams = sensors)")
    p.add_argument("--max-rays", type=int, default=None, metavar="N",
                   help="lidar rays drawn per scan (0: every beam; videos default to 60 rays a frame shared "
                        "by the scans, at least 8 each; the window draws every beam)")
    if not window:   # the view has its own (for the window too)
        p.add_argument("--size", type=size_argument, default=None, help="video frame size WxH [px] (default 640 px wide)")
        p.add_argument("--follow", metavar="ROBOT", help="with --video: the camera follows this robot, zoomed in")


def followed_robot(sim: Simulation, args: argparse.Namespace) -> str | None:
    """``--follow ROBOT``, checked against the scenario's robots."""
    name = getattr(args, "follow", None)
    if name is not None and name not in sim.robot_by_name:
        raise ConfigError(f"no robot named {name!r} (robots: {', '.join(sim.robot_by_name)})", key="--follow")
    return name


def size_argument(text: str) -> tuple[int, int]:
    """``WxH`` pixels of ``--size``."""
    try:
        w, h = (int(v) for v in text.lower().split("x"))
        if w < 16 or h < 16:
            raise ValueError
        return (w, h)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT in pixels (e.g. 800x800), got {text!r}") from None


def picture_layers(args: argparse.Namespace) -> Layers:
    """The ``--layers`` and ``--max-rays`` options as :class:`~arena.draw.Layers`."""
    layers = Layers.parse(args.layers)
    if args.max_rays is not None:
        if args.max_rays < 0:
            raise ConfigError("expected a number of rays >= 0", key="--max-rays", found=str(args.max_rays))
        layers.max_rays = args.max_rays
    return layers


def video_recorder(sim: Simulation, args: argparse.Namespace, follow: str | None = None) -> VideoRecorder:
    """A recorder of ``--video`` with ``--fps``, ``--size``, ``--layers`` and ``--max-rays``."""
    layers = picture_layers(args)
    return VideoRecorder(sim, args.video, fps=args.fps, size=args.size, hud=layers.hud, layers=layers,
                         max_rays=args.max_rays, follow=follow)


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
        add_scenario(p)
        add_seed(p)
        add_max_time(p)
        add_set(p)
        p.add_argument("--out", metavar="JSON", help="write the RunResult JSON here")
        p.add_argument("--plot", metavar="FILE",
                       help="write a picture of the map, tracks and events here (.png, .svg or .pdf)")
        p.add_argument("--reference", metavar="CSV",
                       help="a reference curve (x, y or t, x, y per line): drawn on --plot, and the first "
                            "robot's max and mean deviation from it printed and stored in the result; "
                            "ROBOT=CSV for another robot")
        add_picture_arguments(p)
        p.add_argument("--wall-limit", type=seconds, default=None, metavar="SECONDS",
                       help="wall-clock limit of each controller call and of the whole run: a controller "
                            "call over it ends its robot with status error; the run over it ends the robots "
                            "still running with status timeout")

    def run(self, args: argparse.Namespace) -> int:
        sim = load(args.scenario, seed=args.seed, overrides=scenario_overrides(args), wall_limit=args.wall_limit)
        reference, ref_robot = _reference(args, sim)
        follow = followed_robot(sim, args)
        recorder = video_recorder(sim, args, follow=follow) if args.video else None
        result = sim.run()
        if recorder is not None:
            recorder.close()
            print(f"video: {args.video}")
        print(f"{result.scenario}  seed {result.seed}  t={result.sim_time:.2f}s  steps {result.steps}  "
              f"wall {result.wall_time:.2f}s  (x{result.sim_time / max(result.wall_time, 1e-9):.0f} real time)")
        print_table(("robot", "status", "time_to_goal", "path", "collisions", "final pose", "clipped"),
                    result.summary_rows())
        if result.ranking:
            print("ranking: " + " > ".join(result.ranking))
        if result.scores:
            print("scores: " + ", ".join(f"{k} {v:g}" for k, v in result.scores.items()))
        if reference is not None:
            deviation = reference.deviation(result.robots[ref_robot].trajectory)
            store_deviation(result, ref_robot, reference, deviation)
            print(f"reference {Path(reference.name).name}: {ref_robot} deviates at most {deviation.max:.4f} m, "
                  f"{deviation.mean:.4f} m on average ({deviation.n} poses, by {deviation.mode})")
        if args.out:
            Path(args.out).parent.mkdir(parents=True, exist_ok=True)
            result.to_json(args.out)
            print(f"result: {args.out}")
        if args.plot:
            save_run_plot(sim, result, args.plot, reference=reference, reference_robot=ref_robot)
            print(f"picture: {args.plot}")
        errors = [name for name, r in result.robots.items() if r.status == "error"]
        for name in errors:
            robot = result.robots[name]
            if robot.reason.startswith("controller "):     # "controller step() raised ValueError: ..."
                header = f"controller of {name} raised in {robot.reason[11:].replace(' raised ', ': ', 1)}"
            else:                                           # the physics diverged
                header = f"{name}: {robot.reason or 'error'}"
            print(f"\n{header}\n{robot.error}", file=sys.stderr)
        return 1 if errors else 0


def _reference(args: argparse.Namespace, sim: Simulation):
    """``--reference [ROBOT=]CSV``: the curve and the robot it is compared with."""
    if not args.reference:
        return None, None
    robot, sep, file = args.reference.partition("=")
    if not sep:
        robot, file = (sim.robots[0].name if sim.robots else ""), args.reference
    if robot not in sim.robot_by_name:
        raise ConfigError(f"no robot named {robot!r} (robots: {', '.join(sim.robot_by_name)})", key="--reference")
    return load_reference(file), robot


@COMMANDS.register("validate")
class Validate(Command):
    help = "check scenario, robot or experiment files without running them"
    description = ("Load and check each file (a scenario, a robot model or an experiment, or a shipped "
                   "scenario by name) as a run would, without running it; print ok or the first error. A "
                   "scenario's controllers are imported and built (their module's code, __init__ and reset "
                   "run); --no-import checks everything else without running any user code.")

    def arguments(self, p: argparse.ArgumentParser) -> None:
        p.add_argument("files", nargs="+", metavar="FILE", help="scenario, robot model or experiment files")
        p.add_argument("--no-import", action="store_true",
                       help="do not import or build the controllers (safe for a scenario you do not trust)")

    def run(self, args: argparse.Namespace) -> int:
        bad = 0
        for path in args.files:
            try:
                doc = load_file(path)
                if isinstance(doc, dict) and "scenarios" in doc and "controllers" in doc:
                    failures = load_experiment(path, run_checks=not args.no_import).check_failures
                    if failures:    # a controller that raises, hangs or crashes when its robot is built
                        f = failures[0]
                        raise ConfigError(f["error"], file=f["file"], key=f["key"], line=f["line"])
                elif isinstance(doc, dict) and "drive" in doc and "world" not in doc:
                    robot_model_schema().check(doc, Ctx(file=str(path)))
                else:
                    load(path, controllers=not args.no_import)
                print(f"ok     {path}" + ("  (controllers not imported)" if args.no_import else ""))
            except ConfigError as exc:
                bad += 1
                print(f"error  {exc}")
        return 2 if bad else 0

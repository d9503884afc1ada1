"""``arena view``: watch and steer a scenario in a window, or render a frame off-screen."""

from __future__ import annotations

import argparse
import math
import os
import sys

from ..errors import ConfigError
from ..sim import load
from ..view import KEY_BINDINGS, PygameMissing, ViewApp, ViewUnavailable, render_screenshot
from .options import add_max_time, add_scenario, add_seed, add_set
from .registry import COMMANDS, Command
from .run import (add_picture_arguments, followed_robot, picture_layers, scenario_overrides, size_argument,
                  video_recorder)

__all__ = ["View"]

#: SDL video drivers that draw nowhere: `arena view` says so instead of running an invisible window
_HEADLESS_DRIVERS = frozenset({"dummy", "offscreen"})


def _speed(text: str) -> float:
    value = math.inf if text.lower() in ("max", "inf") else float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"expected a positive time warp or 'max', got {text!r}")
    return value


@COMMANDS.register("view")
class View(Command):
    help = "watch and steer a scenario in a window, or render it off-screen"
    description = ("Open a live pygame view of a scenario; with --screenshot render one frame, with --video "
                   "record the run, off-screen (no display needed).")
    epilog = "keys:\n" + "\n".join(f"  {k:<14} {what}" for k, what in KEY_BINDINGS)

    def arguments(self, p: argparse.ArgumentParser) -> None:
        add_scenario(p)
        add_seed(p)
        p.add_argument("--speed", type=_speed, default=1.0,
                       help="initial time warp (default 1 = real time; 'max')")
        p.add_argument("--follow", metavar="ROBOT", help="select and follow this robot")
        add_set(p)
        add_max_time(p)
        p.add_argument("--size", type=size_argument, default=None, help="window, picture or video size WxH [px]")
        p.add_argument("--screenshot", metavar="PNG", help="render off-screen to this PNG and exit")
        p.add_argument("--at", type=float, default=0.0,
                       help="with --screenshot: simulated time of the picture [s]")
        p.add_argument("--close-at-end", action="store_true", help="close the window when the run ends")
        add_picture_arguments(p, window=True)

    def run(self, args: argparse.Namespace) -> int:
        sim = load(args.scenario, seed=args.seed, overrides=scenario_overrides(args))
        followed_robot(sim, args)
        layers = picture_layers(args)
        try:
            if args.screenshot:
                if args.at < 0:
                    raise ConfigError(f"expected --at >= 0, found {args.at}", key="--at")
                path = render_screenshot(sim, args.screenshot, at=args.at, size=args.size, layers=layers)
                print(f"screenshot: {path} (t={sim.t:.2f} s)")
                return 0
            if args.video:   # off-screen, the whole run: as `arena run --video`, with --follow
                recorder = video_recorder(sim, args, follow=args.follow)
                sim.run()
                recorder.close()
                print(f"video: {args.video} ({recorder.frames} frames, t={sim.t:.2f} s)")
                return 1 if any(r.status == "error" for r in sim.robots) else 0
            driver = os.environ.get("SDL_VIDEODRIVER", "").lower()
            if driver in _HEADLESS_DRIVERS:   # a window there would be invisible and run on silently
                raise ViewUnavailable(f"no display: SDL_VIDEODRIVER={driver} shows no window")
            app = ViewApp(sim, size=args.size or (960, 720), speed=args.speed, follow=args.follow,
                          close_at_end=args.close_at_end, layers=layers)
            app.open()
        except PygameMissing as exc:
            print(f"arena view: {exc}", file=sys.stderr)
            return 2
        except ViewUnavailable as exc:
            print(f"arena view: {exc}.\n  Render off-screen instead: arena view {args.scenario} --screenshot "
                  f"out.png [--at SECONDS], or record it: arena view {args.scenario} --video out.gif", file=sys.stderr)
            return 2
        app.run()
        for path in app.screenshots:
            print(f"screenshot: {path}")
        errors = [r.name for r in app.sim.robots if r.status == "error"]
        return 1 if errors else 0

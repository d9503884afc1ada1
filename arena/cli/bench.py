"""``arena bench [NAME]``: the speed benchmarks of :mod:`arena.bench`."""

from __future__ import annotations

import argparse

from ..bench import BENCHMARKS
from .registry import COMMANDS, Command

__all__ = ["Bench"]


@COMMANDS.register("bench")
class Bench(Command):
    help = "run a speed benchmark (default: core)"
    description = ("Run a speed benchmark and print steps/s, real-time factor and a per-step cost "
                   "breakdown. Numbers depend on the machine's load.")

    def arguments(self, p: argparse.ArgumentParser) -> None:
        p.add_argument("name", nargs="?", default="core", choices=sorted(BENCHMARKS),
                       help="benchmark (default: core)")
        p.add_argument("--robots", help="comma-separated robot counts (default: 1,10,100)")
        p.add_argument("--no-profile", action="store_true", help="skip the cProfile breakdown")
        p.add_argument("--quick", action="store_true", help="few steps (a smoke run, numbers are noisy)")

    def run(self, args: argparse.Namespace) -> int:
        counts = tuple(int(v) for v in args.robots.split(",")) if args.robots else (1, 10, 100)
        BENCHMARKS[args.name](robot_counts=counts, profile=not args.no_profile, quick=args.quick)
        return 0

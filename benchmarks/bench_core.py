"""Core benchmark: physics steps per second and real-time factor (same as `arena bench core`).

One differential-drive robot with a pose sensor and a trivial (constant-twist) controller in
a 20 m x 20 m world with 50 obstacles, dt = 0.01 s; then 10 and 100 robots. Targets:
>= 20,000 steps/s with one robot and >= 1,000 steps/s with 100 robots on one core.
The baseline, in the same process, is bare ``pymunk`` stepping of the same space, its bodies
put back every 100 steps (``arena.bench.bare_pymunk_seconds``).

Usage: ``python benchmarks/bench_core.py [--robots 1,10,100] [--no-profile] [--quick]``
"""

from __future__ import annotations

import argparse

from arena.bench import run_core


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", default="1,10,100", help="comma-separated robot counts")
    parser.add_argument("--no-profile", action="store_true", help="skip the cProfile breakdown")
    parser.add_argument("--quick", action="store_true", help="few steps (a smoke run)")
    args = parser.parse_args()
    run_core(tuple(int(v) for v in args.robots.split(",")), profile=not args.no_profile, quick=args.quick)


if __name__ == "__main__":
    main()

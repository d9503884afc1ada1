"""arena against IR-SIM 2.12 on one shared world, alternating, with paired ratios.

The world: 40 x 40 m inside four walls, 40 boxes (the same list for both simulators).
Robots: circles of radius 0.2 m with differential drives, on a grid in the world's left
part, each driving straight along its lane at 0.3 m/s towards its goal on the right
(IR-SIM: the ``dash`` behaviour; arena: a constant twist), past boxes that stand between
the lanes, so both simulators move the same bodies the same way, collision-free. Cases:

* 1 robot; 1 robot with a lidar; 10 robots with lidars; 100 robots without sensors, with
  arena's controllers called every 0.01 s step (``100``) and at IR-SIM's control rate of
  10 Hz (``100@10Hz``: IR-SIM runs its behaviour once per 0.1 s step, so this case makes
  as many controller calls as IR-SIM does). The lidar is 360 beams, 10 m, sampled at 10 Hz
  in both. With 100 robots arena calls the constant-twist controllers in one batched call per
  step (``Constant.step_many``, arena's default); the ``P`` cases (``100P``, ``100P@10Hz``)
  call them one robot at a time (``per_robot.py``), so both gains are on the table.

arena steps at its default dt = 0.01 (rigid-body physics, pymunk); IR-SIM at its default
step_time = 0.1 (kinematic steps, ``collision_mode: stop``), with the lidar sampled every
step (10 Hz). Both real-time factors are simulated seconds per wall second. IR-SIM runs in
its own venv (``benchmarks/.irsim-venv``, created on first use with ``pip install
ir-sim==2.12.*``; git-ignored), one subprocess per measurement; arena runs in this
process. Measurements alternate arena, IR-SIM, arena, IR-SIM, ... and each ratio pairs
neighbours, so a change in the machine's load hits both sides of a pair. Each measurement
runs whole 20-s episodes from the start poses (arena: a fresh load, untimed; IR-SIM:
``env.reset()``) until at least 2 s of wall time (``--quick``: 0.3 s) have been timed.

Targets (issue 16): 100 robots >= 5x IR-SIM's RTF (shown for both control rates); 10 lidar
robots >= 30x.

Usage: ``.venv/bin/python benchmarks/bench_vs_irsim.py [--repeats 3] [--quick] [--cases 1,1L,10L,100,100P,100@10Hz]``
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path
from typing import Any

import numpy as np
import yaml

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import arena  # noqa: E402

SIZE = 40.0
WALL = 0.5
RADIUS, SPEED = 0.2, 0.3
BEAMS, RANGE = 360, 10.0
IRSIM_VERSION = "2.12.*"
#: case -> (robots, lidar, arena's controller rate [Hz]; None: every step, one step call per robot)
CASES = {"1": (1, False, None, False), "1L": (1, True, None, False), "10L": (10, True, None, False),
         "100": (100, False, None, False), "100P": (100, False, None, True),
         "100@10Hz": (100, False, 10.0, False), "100P@10Hz": (100, False, 10.0, True)}
EPISODE = 20.0    # simulated seconds per episode: the robots stay in their lanes (6 m of 36 m)
TARGETS = {"100": 5.0, "100@10Hz": 5.0, "100P": 5.0, "100P@10Hz": 5.0, "10L": 30.0}


ROWS = 10          # robot lanes across the world (y); boxes stand between them
LANE = (SIZE - 4.0) / ROWS


def lane_y(row: int) -> float:
    return 2.0 + LANE * (row + 0.5)


def boxes(seed: int = 5, n: int = 40) -> list[tuple[float, float, float, float]]:
    """(x, y, w, h) of axis-aligned boxes between the robot lanes (x in 14..34 m), so the
    lidars see them and no robot drives into one."""
    rng = np.random.default_rng(seed)
    out: list[tuple[float, float, float, float]] = []
    while len(out) < n:
        x, y = rng.uniform(14.0, 34.0), lane_y(int(rng.integers(0, ROWS - 1))) + 0.5 * LANE
        w, h = rng.uniform(0.4, 1.5), rng.uniform(0.4, 1.2)
        if all(abs(x - a) > (w + c) / 2 + 0.3 or abs(y - b) > (h + d) / 2 + 0.3 for a, b, c, d in out):
            out.append((float(x), float(y), float(w), float(h)))
    return out


def robot_starts(n: int) -> list[tuple[float, float, float, float, float]]:
    """(x, y, heading, goal x, goal y) of the first ``n`` slots of a 10 x 10 grid (x 2.5..11.5 m,
    one lane per row), filled column by column; each robot drives along its lane (+x) to x = 38."""
    out = []
    for i in range(n):
        x, y = 2.5 + (i // ROWS) % 10, lane_y(i % ROWS)
        out.append((x, y, 0.0, 38.0, y))
    return out


# arena --------------------------------------------------------------------------------------------
def arena_scenario(n: int, lidar: bool, rate: float | None = None, per_robot: bool = False) -> dict[str, Any]:
    sensors = [{"name": "lidar", "type": "lidar", "beams": BEAMS, "range": [0.05, RANGE], "rate": 10}] if lidar else []
    model = {"shape": {"type": "circle", "radius": RADIUS}, "mass": 1.0,
             "drive": {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.15},
             "sensors": sensors}
    controller: dict[str, Any] = {"class": "controllers.basic_motion:Constant", "params": {"v": SPEED}}
    if per_robot:   # the same controller without its batched form
        sys.path.insert(0, str(HERE))
        import per_robot as one_by_one
        controller["class"] = one_by_one.REF
    if rate is not None:
        controller["rate"] = rate
    return {"name": f"vs-irsim-{n}{'L' if lidar else ''}", "dt": 0.01, "max_time": 1e9, "seed": 1,
            "world": {"size": [SIZE, SIZE], "obstacles": [{"type": "rect", "center": [x, y], "size": [w, h]}
                                                          for x, y, w, h in boxes()]},
            "robots": [{"name": f"r{i}", "pose": [x, y, math.degrees(th)], "model": model,
                        "controller": controller}
                       for i, (x, y, th, _, _) in enumerate(robot_starts(n))]}


class ArenaCase:
    """arena on one case: episodes of ``EPISODE`` simulated seconds from the start poses."""

    def __init__(self, n: int, lidar: bool, rate: float | None = None, per_robot: bool = False) -> None:
        self.text = yaml.safe_dump(arena_scenario(n, lidar, rate, per_robot))
        arena.load_text(self.text).step()   # warm-up: imports, compiled kernels

    def rtf(self, min_wall: float) -> float:
        """Simulated over wall seconds of whole episodes (loading untimed), >= ``min_wall`` s."""
        sim_s = wall = 0.0
        while wall < min_wall:
            sim = arena.load_text(self.text)
            steps = int(round(EPISODE / sim.dt))
            t0 = time.perf_counter()
            for _ in range(steps):
                sim.step()
            wall += time.perf_counter() - t0
            sim_s += steps * sim.dt
        return sim_s / wall


# IR-SIM -------------------------------------------------------------------------------------------
IRSIM_RUNNER = textwrap.dedent("""
    import json, sys, time
    import irsim
    env = irsim.make(sys.argv[1], headless=True, log_level="WARNING")
    episode, min_wall = float(sys.argv[2]), float(sys.argv[3])
    steps = int(round(episode / env.step_time))
    sim_s = wall = 0.0
    while wall < min_wall:
        env.reset()
        t0 = time.perf_counter()
        for _ in range(steps):
            env.step()
        wall += time.perf_counter() - t0
        sim_s += steps * env.step_time
    print(json.dumps({"rtf": sim_s / wall, "version": irsim.__version__}))
""")


def irsim_world(n: int, lidar: bool) -> dict[str, Any]:
    starts = robot_starts(n)
    robot: dict[str, Any] = {
        "number": n, "distribution": {"name": "manual"}, "kinematics": {"name": "diff"},
        "shape": {"name": "circle", "radius": RADIUS},
        "state": [[x, y, th] for x, y, th, _, _ in starts],
        "goal": [[gx, gy, 0.0] for _, _, _, gx, gy in starts],
        "behavior": {"name": "dash"}, "vel_max": [SPEED, 1.0],
    }
    if lidar:
        robot["sensors"] = [{"name": "lidar2d", "range_min": 0.05, "range_max": RANGE,
                             "angle_range": 2 * math.pi, "number": BEAMS, "noise": False}]
    h = WALL / 2
    walls = [(SIZE / 2, -h, SIZE + 2 * WALL, WALL), (SIZE / 2, SIZE + h, SIZE + 2 * WALL, WALL),
             (-h, SIZE / 2, WALL, SIZE), (SIZE + h, SIZE / 2, WALL, SIZE)]
    rects = walls + boxes()
    return {
        "world": {"height": SIZE, "width": SIZE, "step_time": 0.1, "sample_time": 0.1, "offset": [0, 0],
                  "collision_mode": "stop", "control_mode": "auto"},
        "robot": [robot],
        "obstacle": [{"number": len(rects), "distribution": {"name": "manual"},
                      "shape": [{"name": "rectangle", "length": w, "width": hh} for _, _, w, hh in rects],
                      "state": [[x, y, 0.0] for x, y, _, _ in rects]}],
    }


class IrsimCase:
    def __init__(self, tmp: Path, n: int, lidar: bool) -> None:
        self.py = ensure_irsim()
        self.world = tmp / f"irsim_{n}{'L' if lidar else ''}.yaml"
        self.world.write_text(yaml.safe_dump(irsim_world(n, lidar), sort_keys=False))
        self.runner = tmp / "irsim_run.py"
        self.runner.write_text(IRSIM_RUNNER)
        self.version = "?"

    def rtf(self, min_wall: float) -> float:
        """Simulated over wall seconds of whole episodes (after ``reset``), >= ``min_wall`` s."""
        env = dict(os.environ, MPLBACKEND="Agg")
        out = subprocess.run([str(self.py), str(self.runner), str(self.world), str(EPISODE), str(min_wall)],
                             capture_output=True, text=True, env=env, cwd=self.world.parent, timeout=1800)
        if out.returncode != 0:
            raise RuntimeError("IR-SIM failed: " + "\n".join(out.stderr.strip().splitlines()[-5:]))
        data = json.loads(out.stdout.strip().splitlines()[-1])
        self.version = data["version"]
        return data["rtf"]


def ensure_irsim() -> Path:
    """IR-SIM's venv (created on first use)."""
    venv = HERE / ".irsim-venv"
    py = venv / "bin" / "python"
    if not py.exists():
        print(f"creating benchmarks/.irsim-venv (pip install ir-sim=={IRSIM_VERSION}) ...", flush=True)
        subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
        subprocess.run([str(py), "-m", "pip", "install", "-q", f"ir-sim=={IRSIM_VERSION}"], check=True)
    return py


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3, help="arena/IR-SIM pairs per case")
    ap.add_argument("--cases", default="1,1L,10L,100,100P,100@10Hz,100P@10Hz",
                    help="comma-separated cases (L: with lidar; P: one controller call per robot, the batched "
                         "step_many off; @10Hz: arena's controllers at 10 Hz)")
    ap.add_argument("--quick", action="store_true", help="short measurements (noisy)")
    args = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmpdir:
        tmp = Path(tmpdir)
        for key in args.cases.split(","):
            n, lidar, rate, per_robot = CASES[key]
            ours, theirs = ArenaCase(n, lidar, rate, per_robot), IrsimCase(tmp, n, lidar)
            wall = 0.3 if args.quick else 2.0
            pairs = []
            for k in range(args.repeats):
                a = ours.rtf(wall)
                b = theirs.rtf(wall)
                pairs.append((a, b))
                print(f"  {key:4s} pair {k + 1}: arena RTF {a:9.2f}   IR-SIM {theirs.version} RTF {b:7.3f}   "
                      f"ratio {a / b:7.1f}x", flush=True)
            ratios = [a / b for a, b in pairs]
            rows.append((key, n, lidar, statistics.median(a for a, _ in pairs), statistics.median(b for _, b in pairs),
                         statistics.median(ratios), min(ratios), max(ratios)))
    from arena.report import print_table
    print()
    from arena.sim.bodies import BATCH_MIN

    def call(key: str) -> str:   # how arena calls the controllers in this case
        n, _, _, per_robot = CASES[key]
        return "batched" if n >= BATCH_MIN and not per_robot else "per robot"
    print_table(("case", "robots", "lidar", "controller call", "arena RTF", "IR-SIM RTF", "ratio (median of pairs)",
                 "range", "target"),
                [(key, str(n), "360 x 10 m" if lidar else "-", call(key), f"{a:,.2f}", f"{b:,.3f}", f"{r:,.1f}x",
                  f"{lo:,.1f}-{hi:,.1f}x",
                  (f">= {TARGETS[key]:g}x: {'met' if r >= TARGETS[key] else 'MISSED'}" if key in TARGETS else ""))
                 for key, n, lidar, a, b, r, lo, hi in rows])


if __name__ == "__main__":
    main()

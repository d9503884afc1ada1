"""Speed benchmarks, run by ``arena bench [NAME]`` (and the scripts in ``benchmarks/``).

``core``: differential-drive robots with a pose sensor and a trivial controller in a
20 m x 20 m world with 50 obstacles, dt = 0.01 s, for 1, 10 and 100 robots. It prints
physics steps per second, the real-time factor, the ratio against bare ``pymunk`` stepping
of the same space in the same process (the baseline), and a per-step cost breakdown
(physics, drives, controllers, sensors, recording) from cProfile.

Numbers depend on the machine and its load: compare ratios, not absolute values; tests
never assert them (DESIGN §6).
"""

from __future__ import annotations

import cProfile
import math
import pstats
import time
from typing import Any, Callable

import numpy as np
import yaml

from .sim import load_text
from .report.tables import print_table

__all__ = ["core_scenario", "bench_core", "bare_pymunk_seconds", "profile_breakdown", "run_core", "BENCHMARKS"]

_MODEL = {
    "shape": {"type": "circle", "radius": 0.15},
    "mass": 1.0,
    "drive": {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.1, "max_wheel_speed": 20.0},
    "sensors": [{"name": "pose", "type": "pose"}],
}


def core_scenario(n_robots: int, n_obstacles: int = 50, size: float = 20.0, seed: int = 0) -> dict[str, Any]:
    """The benchmark scenario as a plain dict (obstacles and robots placed from ``seed``).

    >>> doc = core_scenario(3)
    >>> len(doc["world"]["obstacles"]), len(doc["robots"])
    (50, 3)
    """
    rng = np.random.default_rng(seed)
    # robots on a regular grid of cells, obstacles at random spots away from every start
    side = int(math.ceil(math.sqrt(n_robots)))
    spacing = size / side
    starts = [((i % side + 0.5) * spacing, (i // side + 0.5) * spacing) for i in range(n_robots)]
    obstacles: list[dict[str, Any]] = []
    while len(obstacles) < n_obstacles:
        x, y = rng.uniform(0.8, size - 0.8, size=2)
        if any(math.hypot(x - sx, y - sy) < 0.9 for sx, sy in starts):
            continue
        if len(obstacles) % 2:
            obstacles.append({"type": "circle", "center": [float(x), float(y)], "radius": float(rng.uniform(0.1, 0.4))})
        else:
            obstacles.append({"type": "rect", "center": [float(x), float(y)],
                              "size": [float(v) for v in rng.uniform(0.2, 0.7, size=2)],
                              "heading_deg": float(rng.uniform(0, 180))})
    robots = [{"name": f"r{i + 1}", "pose": [x, y, float(rng.uniform(-180, 180))], "model": _MODEL,
               "controller": {"class": "controllers.basic_motion:Constant", "params": {"v": 0.3, "omega": 0.4}}}
              for i, (x, y) in enumerate(starts)]
    return {"name": f"bench-core-{n_robots}", "seed": seed, "dt": 0.01, "max_time": 1e9,
            "world": {"size": [size, size], "obstacles": obstacles}, "robots": robots}


def _load(n_robots: int):
    return load_text(yaml.safe_dump(core_scenario(n_robots)), file=f"<bench-core-{n_robots}>")


def _time_steps(step: Callable[[], None], n: int) -> float:
    start = time.perf_counter()
    for _ in range(n):
        step()
    return time.perf_counter() - start


def bare_pymunk_seconds(space: Any, dt: float, steps: int, substeps: int = 1, chunk: int = 100) -> float:
    """Seconds that ``steps`` bare ``space.step`` calls take on ``space`` as it is now (each
    step ``substeps`` calls of ``dt / substeps``): the baseline of arena's step.

    Every ``chunk`` steps the bodies are put back where they were at the start (outside the
    timing). Stepped bare, a robot's body keeps the last world velocity its control body was
    given and goes straight on; run long enough it ends in a wall and the baseline times
    contacts that arena's run, circling in free space, never had (twice the cost of a free
    body). Put back, the bare steps time the same free motion.

    >>> import pymunk
    >>> space = pymunk.Space()
    >>> body = pymunk.Body(1.0, 1.0); body.velocity = (1.0, 0.0)
    >>> space.add(body, pymunk.Circle(body, 0.1))
    >>> bare_pymunk_seconds(space, 0.01, 250, chunk=100) > 0, body.position.x   # put back at the end
    (True, 0.0)
    """
    bodies = list(space.bodies)
    start = [(b.position, b.angle, b.velocity, b.angular_velocity) for b in bodies]
    h = dt / substeps
    seconds, done = 0.0, 0
    while done < steps:
        k = min(chunk, steps - done)
        t0 = time.perf_counter()
        for _ in range(k * substeps):
            space.step(h)
        seconds += time.perf_counter() - t0
        done += k
        for body, (position, angle, velocity, angular_velocity) in zip(bodies, start):
            body.position, body.angle = position, angle
            body.velocity, body.angular_velocity = velocity, angular_velocity
    return seconds


def bench_core(n_robots: int, steps: int | None = None, warmup: int = 200) -> dict[str, float]:
    """Time ``steps`` simulation steps; returns steps/s, real-time factor and the pymunk ratio."""
    steps = steps or max(500, 20000 // n_robots)
    sim = _load(n_robots)
    _time_steps(sim.step, warmup)
    wall = _time_steps(sim.step, steps)
    # baseline: bare steps of the very same pymunk space, the bodies' motion put back every 100 steps
    base = bare_pymunk_seconds(sim.world.space, sim.dt, steps, sim.substeps)
    sps = steps / wall
    return {"robots": n_robots, "steps": steps, "steps_per_s": sps, "real_time_factor": sps * sim.dt,
            "robot_steps_per_s": sps * n_robots, "pymunk_steps_per_s": steps / base, "vs_pymunk": base / wall}


# cost breakdown ---------------------------------------------------------------------------------

_CATEGORIES: dict[str, tuple[tuple[str, str], ...]] = {
    # (file suffix, function name) whose *cumulative* time is charged to the category
    "physics": (("pymunk/space.py", "step"),),
    "drives": (("drives/base.py", "update"), ("robot.py", "drive_body"),
               ("sim/bodies.py", "drive_rows")),
    "controllers": (("sim/control.py", "_run_controller"), ("sim/batched.py", "run"), ("sim/batched.py", "apply")),
    "sensors": (("sensors/pose.py", "sample"), ("sensors/base.py", "after_physics")),
    "recording": (("sim/results.py", "_record"), ("sim/swarm.py", "record")),
}


def profile_breakdown(n_robots: int, steps: int | None = None) -> dict[str, float]:
    """Fraction of step time per category (cProfile; its overhead inflates Python-heavy parts)."""
    steps = steps or max(300, 5000 // n_robots)
    sim = _load(n_robots)
    _time_steps(sim.step, 50)
    prof = cProfile.Profile()
    prof.enable()
    _time_steps(sim.step, steps)
    prof.disable()
    stats = pstats.Stats(prof).stats  # type: ignore[attr-defined]
    total = sum(v[2] for v in stats.values())
    step_cum = next((v[3] for (f, _, name), v in stats.items() if f.endswith("sim/simulation.py") and name == "step"), total)
    out: dict[str, float] = {}
    for cat, keys in _CATEGORIES.items():
        out[cat] = sum(v[3] for (f, _, name), v in stats.items()
                       if any(f.endswith(suffix) and name == fn for suffix, fn in keys)) / step_cum
    out["other"] = max(0.0, 1.0 - sum(out.values()))
    out["us_per_step"] = step_cum / steps * 1e6
    return out


def run_core(robot_counts: tuple[int, ...] = (1, 10, 100), profile: bool = True, quick: bool = False) -> list[dict]:
    """Print the core benchmark table (and the profile breakdown); returns the rows."""
    rows = [bench_core(n, steps=(max(200, 2000 // n) if quick else None)) for n in robot_counts]
    print("core: diff-drive robots + pose sensor + constant controller, 20 m x 20 m, 50 obstacles, dt 0.01")
    print_table(("robots", "steps/s", "real-time x", "robot-steps/s", "pymunk-only steps/s", "vs pymunk"),
                [(str(r["robots"]), f"{r['steps_per_s']:,.0f}", f"{r['real_time_factor']:,.1f}",
                  f"{r['robot_steps_per_s']:,.0f}", f"{r['pymunk_steps_per_s']:,.0f}", f"{r['vs_pymunk']:.2f}")
                 for r in rows])
    targets = {1: 20000, 100: 1000}
    for r in rows:
        if r["robots"] in targets:
            ok = "met" if r["steps_per_s"] >= targets[r["robots"]] else "MISSED"
            print(f"target {r['robots']} robot(s): >= {targets[r['robots']]:,} steps/s: {ok}")
    if profile:
        print("\nper-step cost breakdown (cProfile, cumulative time; profiler overhead inflates Python parts)")
        cats = ("physics", "drives", "controllers", "sensors", "recording", "other")
        prows = []
        for n in robot_counts:
            b = profile_breakdown(n, steps=(max(100, 1000 // n) if quick else None))
            prows.append((str(n), f"{b['us_per_step']:,.0f}", *(f"{100 * b[c]:.0f} %" for c in cats)))
        print_table(("robots", "us/step (profiled)", *cats), prows)
    return rows


BENCHMARKS: dict[str, Callable[..., Any]] = {"core": run_core}

"""Swarm-scale benchmark: cost against robots, obstacles and bitmap size.

Prints, all measured in this run on this machine (nothing is asserted):

1. **robots**: N = 1, 10, 100, 300, 1000 differential robots circling in a 100 x 100 m world
   with 200 boxes, without sensors and with a 360-beam 10 m lidar at 10 Hz each, dt 0.01:
   steps/s, real-time factor, µs per robot-step, and the ratio to bare pymunk ``space.step``
   of the same bodies in the same process (``vs pymunk``: 1.0 would be physics alone; the
   bare steps start from where arena left the bodies and are put back every 100 steps, so
   they time the same free motion: ``arena.bench.bare_pymunk_seconds``);
2. **obstacles**: 10 ... 10,000 static rects or circles in the same world: load time,
   the ray caster's preprocessing and rays/s of 360-beam 10 m scans;
3. **bitmap**: a 100 x 100 m bitmap map of 200² ... 4000² pixels: load time,
   ``World.occupancy()`` time and rays/s;
5. **profile** (``--only profile``): where a step's time goes with 1000 lidar robots
   (cProfile, by category, and the costliest functions);
6. **physics** (``--only physics``): the ceiling: bare pymunk ``space.step`` of the robots'
   bodies with the default spatial index and with ``space.use_spatial_hash``, against
   arena's step on the same bodies, scalar and batched (CPU time per step);
4. **record**: one simulated hour of one robot with a 360-beam lidar at 10 Hz and
   ``record: {sensors: true}``, in a child process: run time, JSON writing time, file size
   and the child's peak resident memory after the run and after writing the JSON
   (``ARENA_ROOT=<checkout>`` measures another checkout's code the same way).

Targets (issue 16; this machine, dt 0.01): 1000 lidar robots RTF >= 1, 300 >= 5, 100 >= 25;
1000 robots without sensors RTF >= 10; one robot >= 0.5 of bare pymunk; 1,000 static
circles >= 3 M rays/s; 10,000 obstacles load in <= 2 s; a 4000² bitmap loads in <= 1.5 s
and ``occupancy()`` returns in <= 0.1 s; a recorded hour peaks at <= 400 MB.

The robots part measures arena as it runs by default: from the swarm threshold (24 robots)
the constant-twist controllers are called in one batched call per step
(``Constant.step_many``); ``--per-robot`` measures each such case with one ``step`` call
per robot too, printed beside it (column ``controller call``).

Usage: ``.venv/bin/python benchmarks/bench_scale.py [--robots 1,10,100] [--only robots,obstacles,bitmap,record]
[--quick] [--controller-rate 10] [--per-robot]``
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np
import yaml

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import arena  # noqa: E402
from arena.bench import bare_pymunk_seconds  # noqa: E402
from arena.report import print_table  # noqa: E402
from arena.sensors.raycast import RayCaster, raycaster  # noqa: E402
from arena.sim.bodies import BATCH_MIN  # noqa: E402

SIZE = 100.0
BEAMS, RANGE = 360, 10.0
MODEL = {
    "shape": {"type": "circle", "radius": 0.2}, "mass": 1.0,
    "drive": {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.15, "max_wheel_speed": 20.0},
}
LIDAR = {"name": "lidar", "type": "lidar", "beams": BEAMS, "range": [0.05, RANGE], "rate": 10}
# each robot circles (radius v/omega = 0.4 m) around a point 0.4 m to its left
CONTROLLER = {"class": "controllers.basic_motion:Constant", "params": {"v": 0.2, "omega": 0.5}}
TARGET_RTF = {(100, True): 25.0, (300, True): 5.0, (1000, True): 1.0, (1000, False): 10.0}


# 1. robots ------------------------------------------------------------------------------------------
def swarm_scenario(n: int, lidar: bool, n_boxes: int = 200, seed: int = 0,
                   controller_rate: float | None = None, per_robot: bool = False) -> dict[str, Any]:
    """``n`` robots on a square grid over the world; boxes where no robot's circle reaches;
    ``controller_rate`` [Hz]: the controllers' rate (None: every step); ``per_robot``: the
    constant twist without its batched form (one ``step`` call per robot, ``per_robot.py``)."""
    rng = np.random.default_rng(seed)
    side = int(math.ceil(math.sqrt(n)))
    spacing = SIZE / side
    starts = np.array([((i % side + 0.5) * spacing, (i // side + 0.5) * spacing) for i in range(n)])
    boxes: list[dict[str, Any]] = []
    tries = 0
    while len(boxes) < n_boxes and tries < 200_000:
        tries += 1
        x, y = rng.uniform(1.0, SIZE - 1.0, 2)
        w, h = rng.uniform(0.3, 1.0, 2)
        # a robot's circle stays within 1.0 m of its start; keep boxes clear of it
        if np.min(np.hypot(starts[:, 0] - x, starts[:, 1] - y)) < 1.1 + 0.5 * math.hypot(w, h):
            continue
        boxes.append({"type": "rect", "center": [float(x), float(y)], "size": [float(w), float(h)],
                      "heading_deg": float(rng.uniform(0, 180))})
    model = dict(MODEL, sensors=[LIDAR] if lidar else [])
    controller = dict(CONTROLLER, **({"rate": controller_rate} if controller_rate is not None else {}))
    if per_robot:
        import per_robot as one_by_one
        controller["class"] = one_by_one.REF
    robots = [{"name": f"r{i}", "pose": [float(x), float(y), float(rng.uniform(-180, 180))], "model": model,
               "controller": controller}
              for i, (x, y) in enumerate(starts)]
    return {"name": f"scale-{n}{'-lidar' if lidar else ''}", "seed": seed, "dt": 0.01, "max_time": 1e9,
            "world": {"size": [SIZE, SIZE], "obstacles": boxes}, "robots": robots}


def _timed_cpu(fn: Callable[[], None], chunk: int, min_time: float, max_steps: int) -> tuple[int, float, float]:
    """Call ``fn`` in chunks of ``chunk`` until ``min_time`` has passed: (calls, CPU seconds, wall seconds)."""
    n, t0, c0 = 0, time.perf_counter(), time.process_time()
    while True:
        for _ in range(chunk):
            fn()
        n += chunk
        wall = time.perf_counter() - t0
        if wall >= min_time or n >= max_steps:
            return n, time.process_time() - c0, wall


def bench_swarm(n: int, lidar: bool, min_time: float, controller_rate: float | None = None,
                per_robot: bool = False) -> dict[str, Any]:
    t0 = time.perf_counter()
    sim = arena.load_text(yaml.safe_dump(swarm_scenario(n, lidar, controller_rate=controller_rate,
                                                        per_robot=per_robot)), file=f"<scale-{n}>")
    load = time.perf_counter() - t0
    for _ in range(20):   # warm-up: two lidar rounds (numba's compiled code is cached on disk)
        sim.step()
    steps, cpu, wall = _timed_cpu(sim.step, 10, min_time, 100_000)
    base_steps = steps   # the same steps bare, the bodies' free motion put back every 100 steps
    base = bare_pymunk_seconds(sim.world.space, sim.dt, base_steps, sim.substeps)
    sps = steps / wall
    # "batched": the swarm step calls Constant.step_many once (from BATCH_MIN robots); else a step per robot
    call = "per robot" if per_robot or sim.swarm is None else "batched"
    return {"robots": n, "lidar": lidar, "call": call, "load": load, "steps_per_s": sps, "rtf": sps * sim.dt,
            "rtf_cpu": steps / cpu * sim.dt,
            "us_robot_step": 1e6 / (sps * n), "pymunk_sps": base_steps / base,
            "vs_pymunk": (base / base_steps) / (wall / steps)}


def run_robots(counts: tuple[int, ...], min_time: float, controller_rate: float | None = None,
               per_robot: bool = False) -> list[dict[str, Any]]:
    """The robots table; ``per_robot``: each case also with one controller call per robot
    (the controllers' batched form off), printed beside the batched call."""
    rate = "every step" if controller_rate is None else f"at {controller_rate:g} Hz"
    print(f"1. robots: differential drives circling in a {SIZE:g} x {SIZE:g} m world with 200 boxes, dt 0.01, "
          f"controllers {rate}")
    from arena.world import World
    RayCaster(World((4.0, 4.0))).cast([[1.0, 1.0]], [[1.0, 0.0]], 1.0)   # load the compiled kernel first
    rows = []
    for lidar in (False, True):
        for n in counts:
            for one_by_one in (False, True) if per_robot and n >= BATCH_MIN else (False,):
                r = bench_swarm(n, lidar, min_time, controller_rate, one_by_one)   # (below BATCH_MIN: per robot)
                rows.append(r)
                _print_robots_row(r)
    print()
    print_table(("robots", "lidar", "controller call", "load s", "steps/s", "RTF", "RTF (CPU time)", "us/robot-step",
                 "bare pymunk steps/s", "vs pymunk"),
                [(str(r["robots"]), "yes" if r["lidar"] else "no", r["call"], f"{r['load']:.2f}",
                  f"{r['steps_per_s']:,.1f}", f"{r['rtf']:,.3f}", f"{r['rtf_cpu']:,.3f}", f"{r['us_robot_step']:,.1f}",
                  f"{r['pymunk_sps']:,.0f}", f"{r['vs_pymunk']:.3f}") for r in rows])
    return rows


def _print_robots_row(r: dict[str, Any]) -> None:
    n, lidar = r["robots"], r["lidar"]
    target = TARGET_RTF.get((n, lidar))
    mark = "" if target is None else f">= {target:g}: {'met' if r['rtf'] >= target else 'MISSED'}"
    print(f"  N={n:5d} lidar={'yes' if lidar else 'no ':3s} {r['call']:9s} load {r['load']:6.2f} s  "
          f"{r['steps_per_s']:10,.1f} steps/s  RTF {r['rtf']:9.3f} (CPU time {r['rtf_cpu']:9.3f})  "
          f"{r['us_robot_step']:8.1f} us/robot-step  "
          f"pymunk {r['pymunk_sps']:9,.0f} steps/s  vs pymunk {r['vs_pymunk']:.3f}  {mark}", flush=True)


# 2. obstacles ---------------------------------------------------------------------------------------
def obstacle_scenario(count: int, kind: str, seed: int = 1) -> dict[str, Any]:
    rng = np.random.default_rng(seed)
    obstacles = []
    while len(obstacles) < count:
        x, y = rng.uniform(0.5, SIZE - 0.5, 2)
        if math.hypot(x - 50.0, y - 50.0) < 1.5:   # the robot's spot
            continue
        if kind == "circle":
            obstacles.append({"type": "circle", "center": [float(x), float(y)], "radius": float(rng.uniform(0.1, 0.4))})
        else:
            obstacles.append({"type": "rect", "center": [float(x), float(y)],
                              "size": [float(v) for v in rng.uniform(0.2, 0.7, 2)],
                              "heading_deg": float(rng.uniform(0, 180))})
    return {"name": f"obstacles-{count}-{kind}", "dt": 0.01, "max_time": 1.0,
            "world": {"size": [SIZE, SIZE], "obstacles": obstacles},
            "robots": [{"name": "r", "pose": [50.0, 50.0, 0.0], "model": MODEL}]}


def scan_origins(world: Any, n: int = 40, seed: int = 3) -> np.ndarray:
    """Ray origins off the static obstacles (robots stand in free space)."""
    rng = np.random.default_rng(seed)
    out: list[tuple[float, float]] = []
    w, h = world.size
    while len(out) < n:
        x, y = rng.uniform(0.5, w - 0.5), rng.uniform(0.5, h - 0.5)
        if world.is_free(x, y, 0.0):
            out.append((x, y))
    return np.array(out)


def rays_per_s(caster: RayCaster, pts: np.ndarray, min_time: float) -> tuple[float, float]:
    """Rays/s of 360-beam scans from ``pts``, by the wall clock and by the process's CPU
    time (on a shared machine about an unloaded core's rate)."""
    ang = -math.pi + 2 * math.pi * np.arange(BEAMS) / BEAMS
    d = np.column_stack([np.cos(ang), np.sin(ang)])
    caster.cast(pts[0], d, RANGE)
    n, t0, c0 = 0, time.perf_counter(), time.process_time()
    while True:
        for p in pts:
            caster.cast(p, d, RANGE)
        n += len(pts)
        wall = time.perf_counter() - t0
        if wall >= min_time:
            return n * BEAMS / wall, n * BEAMS / max(time.process_time() - c0, 1e-9)


def run_obstacles(counts: tuple[int, ...], min_time: float) -> list[dict[str, Any]]:
    print(f"2. obstacles: static rects or circles in a {SIZE:g} x {SIZE:g} m world; 360-beam 10 m scans")
    rows = []
    for kind in ("rect", "circle"):
        for count in counts:
            text = yaml.safe_dump(obstacle_scenario(count, kind))
            t0 = time.perf_counter()
            sim = arena.load_text(text, file=f"<obstacles-{count}>")
            load = time.perf_counter() - t0
            t0 = time.perf_counter()
            caster = raycaster(sim.world)
            build = time.perf_counter() - t0
            rate, cpu = rays_per_s(caster, scan_origins(sim.world), min_time)
            rows.append({"count": count, "kind": kind, "load": load, "build": build, "rays": rate, "rays_cpu": cpu})
            print(f"  {count:6d} {kind:6s}  load {load:7.2f} s  caster build {build * 1e3:7.1f} ms  "
                  f"{rate / 1e6:7.3f} M rays/s ({cpu / 1e6:.3f} by CPU time)", flush=True)
    print()
    print_table(("obstacles", "kind", "load s", "caster build ms", "M rays/s", "M rays/s (CPU)"),
                [(f"{r['count']:,}", r["kind"], f"{r['load']:.2f}", f"{r['build'] * 1e3:.1f}",
                  f"{r['rays'] / 1e6:.3f}", f"{r['rays_cpu'] / 1e6:.3f}") for r in rows])
    return rows


# 3. bitmap ------------------------------------------------------------------------------------------
def bitmap_image(px: int, seed: int = 2) -> np.ndarray:
    """The same 150 boxes and 100 disks (in metres) rasterised at ``px`` x ``px``; 255 free."""
    rng = np.random.default_rng(seed)
    res = SIZE / px
    img = np.full((px, px), 255, dtype=np.uint8)
    for _ in range(150):
        x, y = rng.uniform(2.0, SIZE - 4.0, 2)
        w, h = rng.uniform(0.3, 2.0, 2)
        c0, c1 = int(x / res), max(int(x / res) + 1, int((x + w) / res))
        r0, r1 = int(y / res), max(int(y / res) + 1, int((y + h) / res))
        img[px - r1:px - r0, c0:c1] = 0   # image rows run top-down
    for _ in range(100):
        cx, cy = rng.uniform(2.0, SIZE - 2.0, 2)
        r = rng.uniform(0.2, 1.0)
        c0, c1 = max(0, int((cx - r) / res)), min(px, int((cx + r) / res) + 1)
        r0, r1 = max(0, int((cy - r) / res)), min(px, int((cy + r) / res) + 1)
        xs = (np.arange(c0, c1) + 0.5) * res
        ys = (np.arange(r0, r1) + 0.5) * res
        disk = (xs[None, :] - cx) ** 2 + (ys[:, None] - cy) ** 2 <= r * r
        block = img[px - r1:px - r0, c0:c1]
        block[disk[::-1]] = 0
    return img


def run_bitmap(sizes: tuple[int, ...], min_time: float) -> list[dict[str, Any]]:
    from PIL import Image
    print(f"3. bitmap maps: {SIZE:g} x {SIZE:g} m, 150 boxes and 100 disks rasterised at each size")
    rows = []
    with tempfile.TemporaryDirectory() as tmpdir:
        tmp = Path(tmpdir)
        for px in sizes:
            Image.fromarray(bitmap_image(px)).save(tmp / f"map{px}.png")
            (tmp / f"map{px}.yaml").write_text(f"image: map{px}.png\nresolution: {SIZE / px!r}\norigin: [0, 0, 0]\n")
            doc = {"name": f"bitmap-{px}", "dt": 0.01, "max_time": 1.0,
                   "world": {"size": [SIZE, SIZE], "map": f"map{px}.yaml"},
                   "robots": [{"name": "r", "pose": [1.0, 1.0, 0.0], "model": MODEL}]}
            path = tmp / f"bitmap{px}.yaml"
            path.write_text(yaml.safe_dump(doc))
            t0 = time.perf_counter()
            sim = arena.load(path)
            load = time.perf_counter() - t0
            t0 = time.perf_counter()
            sim.world.occupancy()
            occ = time.perf_counter() - t0
            t0 = time.perf_counter()
            caster = raycaster(sim.world)
            build = time.perf_counter() - t0
            rate, _ = rays_per_s(caster, scan_origins(sim.world), min_time)
            rows.append({"px": px, "load": load, "occupancy": occ, "build": build, "rays": rate,
                         "segments": int(sim.world.static_segments.shape[0])})
            print(f"  {px:5d}^2 px  load {load:7.2f} s  occupancy() {occ:8.3f} s  caster build {build * 1e3:8.1f} ms  "
                  f"{rate / 1e6:7.3f} M rays/s  ({rows[-1]['segments']:,} segments)", flush=True)
    print()
    print_table(("pixels", "load s", "occupancy() s", "caster build ms", "M rays/s", "boundary segments"),
                [(f"{r['px']}²", f"{r['load']:.2f}", f"{r['occupancy']:.3f}", f"{r['build'] * 1e3:.1f}",
                  f"{r['rays'] / 1e6:.3f}", f"{r['segments']:,}") for r in rows])
    return rows


# 4. record --------------------------------------------------------------------------------------------
RECORD_CHILD = """
import json, os, resource, sys, tempfile, time
sys.path.insert(0, os.environ["ARENA_ROOT"])
import arena, yaml


def peak_mb():
    # VmHWM: this program's own peak (ru_maxrss also counts the parent's memory at fork on Linux)
    try:
        with open("/proc/self/status") as fh:
            return next(int(line.split()[1]) for line in fh if line.startswith("VmHWM")) / 1024
    except (OSError, StopIteration):
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


doc = json.loads(sys.argv[1])
sim = arena.load_text(yaml.safe_dump(doc))
t0 = time.perf_counter()
result = sim.run()
run_s = time.perf_counter() - t0
peak_run = peak_mb()
with tempfile.TemporaryDirectory() as tmp:
    t0 = time.perf_counter()
    path = result.to_json(os.path.join(tmp, "run.json"), trajectories=False)
    json_s = time.perf_counter() - t0
    size = os.path.getsize(path) / 2 ** 20
peak = peak_mb()
print(json.dumps({"run_s": run_s, "json_s": json_s, "file_mb": size, "peak_run_mb": peak_run,
                  "peak_mb": peak, "readings": len(result.sensors)}))
"""


def run_record(seconds: float) -> dict[str, float]:
    print(f"4. record: {seconds:g} simulated s of one robot with a 360-beam lidar at 10 Hz, record: {{sensors: true}}")
    doc = {"name": "record-hour", "dt": 0.01, "max_time": seconds, "record": {"sensors": True},
           "world": {"size": [10.0, 10.0], "obstacles": [{"type": "rect", "center": [7.0, 7.0], "size": [1.0, 0.5]}]},
           "robots": [{"name": "r", "pose": [5.0, 4.0, 0.0], "model": dict(MODEL, sensors=[LIDAR]),
                       "controller": CONTROLLER}]}
    env = dict(os.environ, ARENA_ROOT=os.environ.get("ARENA_ROOT", str(HERE.parent)))
    out = subprocess.run([sys.executable, "-c", RECORD_CHILD, json.dumps(doc)], capture_output=True, text=True,
                         env=env, cwd=HERE.parent, timeout=7200)
    if out.returncode != 0:
        raise RuntimeError(out.stderr)
    r = json.loads(out.stdout.strip().splitlines()[-1])
    print(f"  {r['readings']:,} readings  run {r['run_s']:.1f} s  to_json {r['json_s']:.1f} s ({r['file_mb']:,.0f} MB)  "
          f"peak memory after the run {r['peak_run_mb']:,.0f} MB, after writing {r['peak_mb']:,.0f} MB "
          f"(target <= 400 MB: {'met' if r['peak_mb'] <= 400 else 'MISSED'})")
    return r


# 6. physics: the ceiling ---------------------------------------------------------------------------
HASH_DIMS = (0.5, 1.0, 2.0)   # [m] spatial hash cell sizes tried (the robots are 0.4 m across)


def _cpu_per_call(fn: Callable[[], None], calls: int, repeats: int = 3) -> float:
    """Best CPU time of one call over ``repeats`` runs of ``calls`` calls (CPU time: less
    sensitive to a shared machine's load than the wall clock)."""
    best = math.inf
    for _ in range(repeats):
        t0 = time.process_time()
        for _ in range(calls):
            fn()
        best = min(best, (time.process_time() - t0) / calls)
    return best


def run_physics(counts: tuple[int, ...]) -> list[dict[str, Any]]:
    """Bare pymunk for the robots benchmark's bodies (no sensors) with the default spatial
    index and with ``space.use_spatial_hash(dim, 10 x shapes)``, against arena's step on
    the same bodies, scalar and batched (``Simulation(batch=...)``), in one process."""
    from arena.config.scenario import scenario_from_dict
    from arena.sim import Simulation
    print("6. physics: bare pymunk space.step (default index / spatial hash) vs arena's step, CPU time per step")
    rows = []
    for n in counts:
        doc = swarm_scenario(n, False)
        sims = {mode: Simulation(scenario_from_dict(doc), batch=(mode == "batched"))
                for mode in ("scalar", "batched", *[f"hash {d:g}" for d in HASH_DIMS])}
        for mode, sim in sims.items():
            for _ in range(20):
                sim.step()
            if mode.startswith("hash"):
                sim.world.space.use_spatial_hash(float(mode.split()[1]), 10 * len(sim.world.space.shapes))
        calls = max(20, 20000 // n)
        bare = {mode: _cpu_per_call(lambda sp=sim.world.space: sp.step(0.01), calls)
                for mode, sim in sims.items() if mode != "batched"}
        bare["default"] = bare.pop("scalar")
        step = {mode: _cpu_per_call(sims[mode].step, max(10, calls // 10)) for mode in ("scalar", "batched")}
        row = {"robots": n, "bare": bare, "step": step}
        rows.append(row)
        hashes = "  ".join(f"{m}: {bare['default'] / v:.2f}x" for m, v in bare.items() if m != "default")
        print(f"  N={n:5d}  bare pymunk {bare['default'] * 1e3:7.3f} ms/step (RTF {0.01 / bare['default']:8.1f}); "
              f"spatial hash vs default: {hashes}", flush=True)
        print(f"           arena scalar {step['scalar'] * 1e3:7.3f} ms (RTF {0.01 / step['scalar']:7.2f}), batched "
              f"{step['batched'] * 1e3:7.3f} ms (RTF {0.01 / step['batched']:7.2f}); batched/scalar speed-up "
              f"{step['scalar'] / step['batched']:.2f}; arena (best) / bare pymunk "
              f"{min(step.values()) / bare['default']:.1f}x", flush=True)
    return rows


# 5. profile -------------------------------------------------------------------------------------------
PROFILE_CATEGORIES = {
    # category: (file suffix, function) pairs whose *cumulative* time is charged to it
    "physics (pymunk)": (("pymunk/space.py", "step"),),
    "controllers (obs + step + command)": (("sim/control.py", "_run_controller"), ("sim/batched.py", "run"),
                                           ("sim/batched.py", "apply")),
    "drives (update + twist)": (("drives/base.py", "update"), ("robot.py", "drive_body"),
                                ("sim/bodies.py", "drive_rows")),
    "poses read (once per step)": (("robot.py", "read_pose"), ("sim/bodies.py", "pose_arrays")),
    "sensing (every sensor due)": (("sim/swarm.py", "_sense"),),
    "recording (trajectory)": (("sim/results.py", "_record"), ("sim/swarm.py", "record")),
}


def run_profile(n: int = 1000, steps: int = 40) -> dict[str, float]:
    import cProfile
    import pstats
    print(f"5. profile: {n} lidar robots, {steps} steps ({steps // 10} lidar rounds), cProfile (inflates Python parts)")
    sim = arena.load_text(yaml.safe_dump(swarm_scenario(n, True)), file=f"<scale-{n}>")
    for _ in range(20):
        sim.step()
    prof = cProfile.Profile()
    prof.enable()
    for _ in range(steps):
        sim.step()
    prof.disable()
    stats = pstats.Stats(prof).stats  # type: ignore[attr-defined]
    total = next(v[3] for (f, _, name), v in stats.items() if f.endswith("sim/simulation.py") and name == "step")
    out = {}
    for cat, keys in PROFILE_CATEGORIES.items():
        out[cat] = sum(v[3] for (f, _, name), v in stats.items()
                       if any(f.endswith(suffix) and name == fn for suffix, fn in keys)) / total
    out["other (the step loop itself, goal checks, zones)"] = max(0.0, 1.0 - sum(out.values()))
    print(f"  {total / steps * 1e3:.1f} ms per step (profiled)")
    print_table(("category", "share"), [(k, f"{100 * v:.0f} %") for k, v in out.items()])
    top = sorted(stats.items(), key=lambda kv: -kv[1][2])[:12]
    print_table(("function (own time)", "calls", "ms per step"),
                [(f"{Path(f).name}:{name}", f"{v[1]:,}", f"{v[2] / steps * 1e3:.2f}") for (f, _, name), v in top])
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", default="1,10,100,300,1000", help="comma-separated robot counts")
    ap.add_argument("--obstacles", default="10,100,1000,10000", help="comma-separated obstacle counts")
    ap.add_argument("--bitmaps", default="200,500,1000,2000,4000", help="comma-separated bitmap sizes [px]")
    ap.add_argument("--only", default="robots,obstacles,bitmap,record",
                    help="which parts to run (also: physics, profile)")
    ap.add_argument("--record-seconds", type=float, default=3600.0, help="simulated seconds of the record part")
    ap.add_argument("--quick", action="store_true", help="short timings (noisy)")
    ap.add_argument("--controller-rate", type=float, default=None,
                    help="[Hz] the robots part's controller rate (default: every step)")
    ap.add_argument("--per-robot", action="store_true",
                    help="the robots part also with one controller call per robot (the batched step_many off)")
    args = ap.parse_args()
    parts = set(args.only.split(","))
    t = 1.0 if args.quick else 4.0
    if "robots" in parts:
        run_robots(tuple(int(v) for v in args.robots.split(",")), t, args.controller_rate, args.per_robot)
        print()
    if "obstacles" in parts:
        run_obstacles(tuple(int(v) for v in args.obstacles.split(",")), t / 2)
        print()
    if "bitmap" in parts:
        run_bitmap(tuple(int(v) for v in args.bitmaps.split(",")), t / 2)
        print()
    if "record" in parts:
        run_record(args.record_seconds)
    if "physics" in parts:
        print()
        run_physics(tuple(int(v) for v in args.robots.split(",")))
    if "profile" in parts:
        print()
        run_profile()


if __name__ == "__main__":
    main()

"""Sensor benchmark: ray-casting throughput and the real-time factor of lidar robots.

Prints, all measured in this run on this machine (no numbers are asserted):

1. rays/s of a 360-beam 10 m lidar (a) in a polygon world of 400 segments and (b) on a
   1000 x 1000-pixel bitmap map, for arena's caster (numba grid march; the numpy
   fallback for reference) against one pymunk ``segment_query_first`` per beam;
2. the real-time factor of 10 robots, each with a 360-beam lidar at 10 Hz and an
   8-switch bump ring, dt = 0.01;
3. IR-SIM on the same 10-robot lidar scenario (installed with ``pip install ir-sim`` into
   benchmarks/.irsim-venv, created on first use; ``--no-irsim`` skips it) and the ratio;
4. one sensing round of N = 100 and 1000 lidar robots (``bench_scale.py``'s swarm: every
   360-beam lidar sampled once), CPU time, read in groups as the simulation does against
   each lidar read alone (a group of one: the same rays, kernel and readings) in the same
   process, and the compiled kernel's share; ``--only-rounds`` runs this part alone
   (``ARENA_ROOT=<checkout>`` measures another checkout's code);
5. ``--only-swarm``: the same swarms of N = 100, 300 and 1000 lidar robots stepped whole,
   CPU time (best of 3): the real-time factor and the part of a step spent reading the
   range sensors.

Targets (issue 4): >= 2 M rays/s for (a) and (b) on one core, >= 10x the pymunk-per-beam
baseline, >= 10x IR-SIM's real-time factor.

Usage: ``.venv/bin/python benchmarks/bench_sensors.py [--no-irsim] [--quick]``
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path
from typing import Any

import numpy as np
import pymunk
import yaml

HERE = Path(__file__).resolve().parent
# ARENA_ROOT=<checkout>: measure another checkout's code the same way (before/after pairs)
sys.path.insert(0, os.environ.get("ARENA_ROOT", str(HERE.parent)))
sys.path.insert(1, str(HERE))

import arena  # noqa: E402
from arena.sensors.raycast import RayCaster  # noqa: E402
from arena.world import World  # noqa: E402

BEAMS, RANGE = 360, 10.0


def polygon_world(seed: int = 1) -> World:
    """20 x 12 m, border (4 segments) + 99 rotated boxes (396 segments) = 400 segments."""
    rng = np.random.default_rng(seed)
    world = World((20.0, 12.0))
    for i in range(99):
        world.add_static({"type": "rect", "center": tuple(rng.uniform([1, 1], [19, 11])),
                          "size": tuple(rng.uniform(0.2, 0.9, 2)), "heading": float(rng.uniform(0, math.pi))},
                         f"box{i}")
    assert world.static_segments.shape[0] == 400
    return world


def bitmap_world(tmp: Path, seed: int = 2) -> World:
    """A 1000 x 1000-pixel map (5 cm pixels, 50 x 50 m) of random boxes and disks."""
    from PIL import Image
    rng = np.random.default_rng(seed)
    img = np.full((1000, 1000), 255, dtype=np.uint8)
    yy, xx = np.mgrid[0:1000, 0:1000]
    for _ in range(80):
        x, y = rng.integers(20, 960, 2)
        w, h = rng.integers(4, 40, 2)
        img[y:y + h, x:x + w] = 0
    for _ in range(60):
        cx, cy = rng.uniform(20, 980, 2)
        r = rng.uniform(3, 15)
        img[(xx - cx) ** 2 + (yy - cy) ** 2 <= r * r] = 0
    Image.fromarray(img).save(tmp / "bench_map.png")
    (tmp / "bench_map.yaml").write_text("image: bench_map.png\nresolution: 0.05\norigin: [0, 0, 0]\n")
    (tmp / "bench_world.yaml").write_text(f"world: {{size: [50, 50], map: {tmp / 'bench_map.yaml'}}}\n")
    return arena.load(tmp / "bench_world.yaml").world


def origins(world: World, n: int, seed: int = 3) -> np.ndarray:
    rng = np.random.default_rng(seed)
    out = []
    w, h = world.size
    while len(out) < n:
        x, y = rng.uniform(0.5, w - 0.5), rng.uniform(0.5, h - 0.5)
        if world.is_free(x, y, 0.2):
            out.append((x, y))
    return np.array(out)


def beam_dirs() -> np.ndarray:
    ang = -math.pi + 2 * math.pi * np.arange(BEAMS) / BEAMS
    return np.column_stack([np.cos(ang), np.sin(ang)])


def rate_caster(caster: RayCaster, pts: np.ndarray, min_time: float) -> float:
    """Rays/s casting one 360-beam scan per call (as a lidar sensor does)."""
    d = beam_dirs()
    caster.cast(pts[0], d, RANGE)   # warm-up (compilation is cached on disk)
    n, t0 = 0, time.perf_counter()
    while True:
        for p in pts:
            caster.cast(p, d, RANGE)
        n += len(pts)
        dt = time.perf_counter() - t0
        if dt >= min_time:
            return n * BEAMS / dt


def rate_pymunk(world: World, pts: np.ndarray, min_time: float) -> tuple[float, np.ndarray]:
    """Rays/s of one ``segment_query_first`` per beam (the baseline), and its ranges."""
    d = beam_dirs()
    space, filt = world.space, pymunk.ShapeFilter()
    n, t0 = 0, time.perf_counter()
    first = None
    while True:
        for p in pts:
            ranges = np.empty(BEAMS)
            for i in range(BEAMS):
                hit = space.segment_query_first((p[0], p[1]), (p[0] + RANGE * d[i, 0], p[1] + RANGE * d[i, 1]), 0.0, filt)
                ranges[i] = hit.alpha * RANGE if hit is not None else math.inf
            if first is None:
                first = ranges
            n += 1
        dt = time.perf_counter() - t0
        if dt >= min_time:
            return n * BEAMS / dt, first


def bench_rays(name: str, world: World, min_time: float) -> dict[str, float]:
    pts = origins(world, 40)
    t0 = time.perf_counter()
    fast = RayCaster(world, "numba")
    build = time.perf_counter() - t0
    slow = RayCaster(world, "numpy")
    base, pm_ranges = rate_pymunk(world, pts, min_time)
    ours = rate_caster(fast, pts, min_time)
    fallback = rate_caster(slow, pts[:5], min_time / 2)
    mine = fast.cast(pts[0], beam_dirs(), RANGE).ranges
    both = np.isfinite(mine) & np.isfinite(pm_ranges)
    agree = float(np.max(np.abs(mine[both] - pm_ranges[both]))) if both.any() else float("nan")
    print(f"  {name}: {world.static_segments.shape[0]} static segments, grid build {build * 1e3:.0f} ms")
    print(f"    arena numba     {ours / 1e6:8.2f} M rays/s   ({ours / base:6.1f}x pymunk)")
    print(f"    arena numpy     {fallback / 1e6:8.2f} M rays/s   ({fallback / base:6.1f}x pymunk)")
    print(f"    pymunk per beam {base / 1e6:8.2f} M rays/s   (max |range difference| {agree:.1e} m)")
    return {"rays_per_s": ours, "pymunk": base, "numpy": fallback}


ROBOTS = [(2 + 1.7 * i, 3.0 if i % 2 else 9.0, 90.0 * (i % 4)) for i in range(10)]
OBSTACLES = [(4.0 + 3.0 * k, 6.0, 0.8, 0.8) for k in range(5)]


def ten_robot_scenario() -> dict:
    model = {"shape": {"type": "circle", "radius": 0.2}, "mass": 1.0,
             "drive": {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.15},
             "sensors": [{"name": "lidar", "type": "lidar", "beams": BEAMS, "range": [0.05, RANGE], "rate": 10},
                         {"name": "bump", "type": "bump_ring", "count": 8, "start_deg": 0, "end_deg": 315}]}
    return {"name": "bench-10-lidar", "dt": 0.01, "max_time": 1e9, "seed": 1,
            "world": {"size": [20, 12], "obstacles": [{"type": "rect", "center": [x, y], "size": [w, h]}
                                                       for x, y, w, h in OBSTACLES]},
            "robots": [{"name": f"r{i}", "pose": [x, y, th], "model": model,
                        "controller": {"class": "controllers.basic_motion:Constant",
                                       "params": {"v": 0.3, "omega": 0.2}}}
                       for i, (x, y, th) in enumerate(ROBOTS)]}


def bench_rtf(seconds: float) -> float:
    sim = arena.load_text(yaml.safe_dump(ten_robot_scenario()))
    for _ in range(20):
        sim.step()
    steps = int(round(seconds / sim.dt))
    t0 = time.perf_counter()
    for _ in range(steps):
        sim.step()
    wall = time.perf_counter() - t0
    rtf = steps * sim.dt / wall
    print(f"  arena: {steps / wall:8.0f} steps/s at dt = 0.01 -> real-time factor {rtf:7.1f}")
    return rtf


IRSIM_RUNNER = textwrap.dedent("""
    import sys, time, irsim
    env = irsim.make(sys.argv[1], display=False)
    for _ in range(5):
        env.step()
    n = int(sys.argv[2])
    t0 = time.perf_counter()
    for _ in range(n):
        env.step()
    wall = time.perf_counter() - t0
    print(n / wall, env.step_time if hasattr(env, "step_time") else 0.1)
""")


def irsim_world(path: Path) -> None:
    doc = {
        "world": {"height": 12, "width": 20, "step_time": 0.1, "sample_time": 0.1,
                  "offset": [0, 0], "collision_mode": "stop", "control_mode": "auto"},
        "robot": [{"number": 10, "distribution": {"name": "manual"}, "kinematics": {"name": "diff"},
                   "shape": {"name": "circle", "radius": 0.2},
                   "state": [[x, y, math.radians(th)] for x, y, th in ROBOTS],
                   "goal": [[20 - x, 12 - y, 0] for x, y, _ in ROBOTS],
                   "behavior": {"name": "dash"}, "vel_max": [0.3, 0.2],
                   "sensors": [{"name": "lidar2d", "range_min": 0.05, "range_max": RANGE,
                                "angle_range": 2 * math.pi, "number": BEAMS, "noise": False}]}],
        "obstacle": [{"number": len(OBSTACLES), "distribution": {"name": "manual"},
                      "shape": [{"name": "rectangle", "length": w, "width": h} for _, _, w, h in OBSTACLES],
                      "state": [[x, y, 0] for x, y, _, _ in OBSTACLES]}],
    }
    path.write_text(yaml.safe_dump(doc, sort_keys=False))


def bench_irsim(tmp: Path, steps: int) -> float | None:
    venv = HERE / ".irsim-venv"
    py = venv / "bin" / "python"
    if not py.exists():
        print("  creating benchmarks/.irsim-venv (pip install ir-sim) ...")
        subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
        subprocess.run([str(py), "-m", "pip", "install", "-q", "ir-sim"], check=True)
    (venv / ".gitignore").write_text("*\n")
    world, runner = tmp / "irsim_world.yaml", tmp / "irsim_run.py"
    irsim_world(world)
    runner.write_text(IRSIM_RUNNER)
    env = dict(os.environ, MPLBACKEND="Agg")
    out = subprocess.run([str(py), str(runner), str(world), str(steps)], capture_output=True, text=True,
                         env=env, cwd=tmp, timeout=900)
    if out.returncode != 0:
        print("  IR-SIM failed:", out.stderr.strip().splitlines()[-1:] or out.stderr)
        return None
    rate, step_time = (float(v) for v in out.stdout.split()[-2:])
    rtf = rate * step_time
    print(f"  IR-SIM: {rate:8.1f} steps/s at step_time = {step_time:g} -> real-time factor {rtf:7.2f}")
    return rtf


def _round_times(sim: Any, read: Any, rounds: int) -> tuple[float, float]:
    """Best CPU time of ``read(frame, sensors)`` over ``rounds`` fresh frames, and the
    kernel's CPU time in that round."""
    import importlib
    try:
        caster_module = importlib.import_module("arena.sensors.raycast.caster")
    except ImportError:   # an older checkout: one module
        caster_module = importlib.import_module("arena.sensors.raycast")
    names = [k for k in ("_nb_cast", "_nb_cast_scans") if hasattr(caster_module, k)]   # older checkouts: one
    kernels = {k: getattr(caster_module, k) for k in names}
    spent = [0.0]

    def timing(kernel: Any) -> Any:
        def timed(*args: Any) -> None:
            t0 = time.process_time()
            kernel(*args)
            spent[0] += time.process_time() - t0
        return timed
    frame = sim.frame
    sensors = [s for r in sim.robots for s in r.sensors]
    best = (math.inf, 0.0)
    for k in names:
        setattr(caster_module, k, timing(kernels[k]))
    try:
        for _ in range(rounds):
            spent[0] = 0.0
            frame.update(frame.t, frame.step, frame.poses)     # a new frame: nothing cached
            t0 = time.process_time()
            read(frame, sensors)
            best = min(best, (time.process_time() - t0, spent[0]))
    finally:
        for k in names:
            setattr(caster_module, k, kernels[k])
    return best


def bench_rounds(counts: tuple[int, ...], rounds: int) -> list[dict[str, float]]:
    """One sensing round of ``n`` lidar robots: grouped (as the simulation samples) and
    each lidar alone, alternating, in this process."""
    from bench_scale import swarm_scenario

    def grouped(frame: Any, sensors: list) -> None:
        for s in sensors:
            s.reading = s.sample(frame)

    def alone(frame: Any, sensors: list) -> None:
        for s in sensors:
            s.reading = frame._read([s])[0] if hasattr(frame, "_read") else s.sample(frame)
    rows = []
    for n in counts:
        sim = arena.load_text(yaml.safe_dump(swarm_scenario(n, True)), file=f"<scale-{n}>")
        for _ in range(20):
            sim.step()
        g, a = [], []
        for _ in range(3):
            g.append(_round_times(sim, grouped, rounds))
            a.append(_round_times(sim, alone, rounds))
        (tg, kg), (ta, ka) = min(g), min(a)
        rows.append({"robots": n, "grouped_ms": tg * 1e3, "us_per_sample": tg / n * 1e6, "kernel_ms": kg * 1e3, "alone_ms": ta * 1e3,
                     "alone_kernel_ms": ka * 1e3})
        print(f"  {n:5d} lidar robots: grouped {tg * 1e3:7.1f} ms/round = {tg / n * 1e6:5.1f} us per lidar sample, "
              f"{n * BEAMS / tg / 1e6:5.1f} M rays/s (kernel {kg * 1e3:6.1f}, the rest "
              f"{(tg - kg) / n * 1e6:5.1f} us/lidar); each alone {ta * 1e3:7.1f} ms (kernel {ka * 1e3:6.1f}, the rest "
              f"{(ta - ka) / n * 1e6:5.1f} us/lidar); alone/grouped {ta / tg:4.2f}", flush=True)
    return rows


def bench_swarm_steps(counts: tuple[int, ...], steps: int, repeats: int = 3) -> list[dict[str, float]]:
    """``bench_scale.py``'s lidar swarm stepped whole: the CPU time of ``steps`` steps (best of
    ``repeats``), the real-time factor it makes, and the part of it spent reading the range
    sensors (every lidar due in a step, in ``SensingFrame._cast_due``)."""
    from bench_scale import swarm_scenario
    import arena.sensors.frame as frame_module
    rows = []
    for n in counts:
        sim = arena.load_text(yaml.safe_dump(swarm_scenario(n, True)), file=f"<scale-{n}>")
        for _ in range(20):
            sim.step()
        cast_due = frame_module.SensingFrame._cast_due
        sensing = [0.0]

        def timed(frame: Any) -> None:
            t0 = time.process_time()
            cast_due(frame)
            sensing[0] += time.process_time() - t0
        best = (math.inf, 0.0)
        frame_module.SensingFrame._cast_due = timed
        try:
            for _ in range(repeats):
                sensing[0] = 0.0
                t0 = time.process_time()
                for _ in range(steps):
                    sim.step()
                best = min(best, (time.process_time() - t0, sensing[0]))
        finally:
            frame_module.SensingFrame._cast_due = cast_due
        cpu, sense = best
        rows.append({"robots": n, "rtf": steps * sim.dt / cpu, "ms_step": cpu / steps * 1e3,
                     "sensing_ms_step": sense / steps * 1e3})
        print(f"  {n:5d} lidar robots: RTF {steps * sim.dt / cpu:7.3f} (CPU time), {cpu / steps * 1e3:6.2f} ms/step, "
              f"of it reading the lidars {sense / steps * 1e3:5.2f} ms/step ({sense / cpu:4.0%})", flush=True)
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--no-irsim", action="store_true", help="skip the IR-SIM comparison")
    ap.add_argument("--quick", action="store_true", help="shorter timings")
    ap.add_argument("--only-rounds", action="store_true", help="only the sensing rounds of many lidar robots")
    ap.add_argument("--only-swarm", action="store_true",
                    help="only whole steps of the lidar swarms (CPU time, sensing share)")
    args = ap.parse_args()
    t = 0.5 if args.quick else 2.0
    if args.only_rounds:
        print("4. one sensing round of many lidar robots (CPU time, best of each)")
        bench_rounds((100, 1000), 3 if args.quick else 6)
        return
    if args.only_swarm:
        print("5. bench_scale.py's lidar swarm, whole steps (CPU time, best of 3)")
        bench_swarm_steps((100, 300, 1000), 50 if args.quick else 200)
        return
    print("1. ray casting, 360 beams x 10 m, one scan per call")
    with tempfile.TemporaryDirectory() as tmpdir:
        tmp = Path(tmpdir)
        a = bench_rays("(a) polygon world", polygon_world(), t)
        b = bench_rays("(b) 1000 x 1000 bitmap", bitmap_world(tmp), t)
        print("2. 10 robots, 360-beam lidar at 10 Hz + 8-switch bump ring, dt = 0.01")
        rtf = bench_rtf(2.0 if args.quick else 10.0)
        irsim = None if args.no_irsim else bench_irsim(tmp, 30 if args.quick else 100)
    print("summary")
    for name, r in (("(a)", a), ("(b)", b)):
        print(f"  {name} {r['rays_per_s'] / 1e6:.2f} M rays/s (target >= 2), {r['rays_per_s'] / r['pymunk']:.1f}x "
              f"pymunk per beam (target >= 10)")
    print(f"  10-robot real-time factor {rtf:.1f}" + (f"; {rtf / irsim:.1f}x IR-SIM (target >= 10)" if irsim else ""))
    print("4. one sensing round of many lidar robots (CPU time, best of each)")
    bench_rounds((100, 1000), 3 if args.quick else 6)


if __name__ == "__main__":
    main()

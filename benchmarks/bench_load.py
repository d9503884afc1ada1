"""Loading benchmark: 10,000 obstacles and a 4000² bitmap, stage by stage, against baselines.

The worlds are :mod:`bench_scale`'s (a 100 x 100 m world with N random rects or circles; the
same 150 boxes and 100 disks rasterised at P x P pixels). For each, best of ``--repeat``:

- **obstacles**: ``read`` (arena's strict YAML reader), ``check`` (schema, typed specs and
  the placement check), ``place`` (the placement check alone: an STRtree of the static map),
  ``build`` (the :class:`~arena.sim.Simulation`: pymunk shapes, ray segments) and ``total``
  (``arena.load_text``). Baselines in this process: ``parse``, PyYAML's ``CSafeLoader`` on
  the same text (the least any YAML loader does: ``total / parse`` does not depend on the
  machine's speed), and ``union``, the placement check as it was (a shapely union of the
  static map, then the robot's disk against it).
- **bitmap**: ``map`` (the image read and thresholded), ``check``, ``build`` and ``total``
  (``arena.load``), ``occupancy()`` (the map's own grid), against ``decode`` (PIL decoding the
  image alone) and ``union`` (the old placement check's union of the map's rectangles).
- ``gc on CPU``: the same load's CPU time with Python's cyclic garbage collector running
  throughout (as loading did before ``arena.load`` paused it): the same process, the same
  text, so ``gc on CPU / total CPU`` is what the pause saves.
- ``total CPU``: the process's CPU time of the total, least of the repeats: on a shared
  machine about what the load takes on an unloaded core.

Targets (issue 16, this machine): 10,000 obstacles load in <= 2 s, a 4000² bitmap in
<= 1.5 s, and its ``occupancy()`` returns in <= 0.1 s.

Usage: ``.venv/bin/python benchmarks/bench_load.py [--obstacles 10000] [--bitmap 4000] [--repeat 3]``
(``ARENA_ROOT=<checkout>`` measures another checkout's code: the same worlds, before and after).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path
from typing import Any, Callable

import numpy as np
import shapely
import yaml

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
# ARENA_ROOT=<checkout>: measure another checkout's code the same way (before/after pairs)
sys.path.insert(0, os.environ.get("ARENA_ROOT", str(HERE.parent)))

import arena  # noqa: E402
from arena.config import scenario as scenario_mod  # noqa: E402
from arena.config import yamlio  # noqa: E402
from arena.config.checks import check_placement  # noqa: E402
from arena.config.world import obstacle_union  # noqa: E402
from arena.report import print_table  # noqa: E402
from arena.sim import Simulation  # noqa: E402
from bench_scale import SIZE, MODEL, bitmap_image, obstacle_scenario  # noqa: E402


CPU: dict[str, float] = {}   # the least CPU time of each timed step (see best)


def best(fn: Callable[[], Any], repeat: int, name: str | None = None) -> tuple[float, Any]:
    """The shortest of ``repeat`` timed calls, and the last call's value; the least process
    CPU time is kept under ``name`` in :data:`CPU` (on a shared machine, CPU time is about
    what an unloaded core would take: the wall clock also counts waiting for a core)."""
    times, cpus, value = [], [], None
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        value = fn()
        times.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    if name:
        CPU[name] = min(cpus)
    return min(times), value


def old_placement(spec: Any) -> bool:
    """The placement check before the index: one union of the static map, every robot's disk
    against it."""
    world = spec.world
    union = obstacle_union([world.static_geometry(o) for o in world.static_obstacles],
                           world.map.grid if world.map is not None else None)
    return all(not shapely.Point(*r.pose[:2]).buffer(r.model.shape.bounding_radius, quad_segs=16).intersects(union)
               for r in spec.robots)


def run_obstacles(count: int, kind: str, repeat: int) -> dict[str, Any]:
    text = yaml.safe_dump(obstacle_scenario(count, kind))
    file = f"<obstacles-{count}-{kind}>"
    parse, _ = best(lambda: yaml.load(text, Loader=yaml.CSafeLoader), repeat)
    reads, checks = [], []
    for _ in range(repeat):   # a document is read once per check (checking resolves it in place)
        t0 = time.perf_counter()
        doc = yamlio.loads(text, file=file)
        t1 = time.perf_counter()
        spec = scenario_mod._finish(doc, file, None)
        reads.append(t1 - t0)
        checks.append(time.perf_counter() - t1)
    read, check = min(reads), min(checks)
    place, _ = best(lambda: check_placement(replace(spec.world), spec.robots), repeat)
    union, _ = best(lambda: old_placement(spec), 1)
    build, _ = best(lambda: Simulation(spec), repeat)
    total, _ = best(lambda: arena.load_text(text, file=file), repeat, "total")
    best(lambda: Simulation(scenario_mod.load_scenario_text(text, file=file)), repeat, "gc on")
    return {"what": f"{count:,} {kind}s", "parse": parse, "read": read, "check": check, "place": place,
            "union": union, "build": build, "total": total, "cpu": CPU["total"], "gc_on": CPU["gc on"]}


def run_bitmap(px: int, repeat: int) -> dict[str, Any]:
    from PIL import Image
    from arena.config.maps import load_bitmap_map
    from arena.config.schema import Ctx
    with tempfile.TemporaryDirectory() as tmpdir:
        tmp = Path(tmpdir)
        Image.fromarray(bitmap_image(px)).save(tmp / "map.png")
        (tmp / "map.yaml").write_text(f"image: map.png\nresolution: {SIZE / px!r}\norigin: [0, 0, 0]\n")
        doc = {"name": f"bitmap-{px}", "dt": 0.01, "max_time": 1.0, "world": {"size": [SIZE, SIZE], "map": "map.yaml"},
               "robots": [{"name": "r", "pose": [1.0, 1.0, 0.0], "model": MODEL}]}
        path = tmp / "bitmap.yaml"
        path.write_text(yaml.safe_dump(doc))
        decode, _ = best(lambda: np.asarray(Image.open(tmp / "map.png").convert("L")), repeat)
        read_map, _ = best(lambda: load_bitmap_map(tmp / "map.yaml", Ctx()), repeat)
        check, spec = best(lambda: scenario_mod.load_scenario(path), repeat)
        union, _ = best(lambda: old_placement(spec), 1)
        build, sim = best(lambda: Simulation(spec), repeat)
        total, sim = best(lambda: arena.load(path), repeat, "total")
        t0 = time.perf_counter()
        grid = sim.world.occupancy()
        occupancy = time.perf_counter() - t0
        assert grid.cells.shape == (px, px)
    return {"what": f"{px}² bitmap", "decode": decode, "map": read_map, "check": check, "union": union,
            "build": build, "total": total, "cpu": CPU["total"], "occupancy": occupancy}


def main() -> None:
    print(f"arena from {Path(arena.__file__).parent.parent}")
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--obstacles", type=int, default=10_000)
    ap.add_argument("--bitmap", type=int, default=4000, help="bitmap side [px]")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    Simulation(scenario_mod.load_scenario_text(yaml.safe_dump(obstacle_scenario(10, "rect"))))   # warm up
    rows = [run_obstacles(args.obstacles, kind, args.repeat) for kind in ("rect", "circle")]
    print(f"obstacles in a {SIZE:g} x {SIZE:g} m world, best of {args.repeat} [s]")
    print_table(("world", "CSafeLoader parse", "read", "check", "of it: place", "old union check", "build",
                 "total", "total CPU", "gc on CPU", "total / parse", "union / place"),
                [(r["what"], f"{r['parse']:.2f}", f"{r['read']:.2f}", f"{r['check']:.2f}", f"{r['place']:.3f}",
                  f"{r['union']:.2f}", f"{r['build']:.2f}", f"{r['total']:.2f}", f"{r['cpu']:.2f}", f"{r['gc_on']:.2f}",
                  f"{r['total'] / r['parse']:.1f}",
                  f"{r['union'] / max(r['place'], 1e-9):.0f}") for r in rows])
    print()
    b = run_bitmap(args.bitmap, args.repeat)
    print(f"a {SIZE:g} x {SIZE:g} m bitmap world, best of {args.repeat} [s]")
    print_table(("world", "PIL decode", "map read", "check", "old union check", "build", "total", "total CPU",
                 "occupancy()", "total / decode"),
                [(b["what"], f"{b['decode']:.2f}", f"{b['map']:.2f}", f"{b['check']:.2f}", f"{b['union']:.2f}",
                  f"{b['build']:.2f}", f"{b['total']:.2f}", f"{b['cpu']:.2f}", f"{b['occupancy'] * 1e3:.3f} ms",
                  f"{b['total'] / b['decode']:.1f}")])


if __name__ == "__main__":
    main()

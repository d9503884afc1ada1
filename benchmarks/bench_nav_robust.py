"""Navigation robustness on generated worlds (McGough §4.3-4.6, §17.1): does each controller
get the book's behaviour on worlds and robots it has never seen?

Worlds come from ``worlds/nav/families.py`` (seeded: convex fields, fields with acute
triangles, rooms of overlapping rectangles with doors, bitmap mazes and the same mazes as
polygons, enclosed goals, fields of boxes, circles and triangles), each run with every
controller on five robot models: the shipped ones (``robots/nav_bump.yaml``, and
``robots/nav_lidar.yaml`` for the controllers that need a lidar: rubber bumper 0.7), a
differential drive with a smooth bumper (friction 0.05), the same with a grippy one (0.8),
a Mecanum drive (0.7), and a user's robot (a 0.15 m disk of 3 kg, a 12-switch ring from 0°
to 330°, a 360-beam 4 m lidar, the default friction). The others have an 8-switch bump
ring and a pose sensor, and the range-sensing controllers (tangent bug, potential field)
get a 360-beam, 5 m lidar as well. The ground truth per world is the shapely
configuration-space test ``families.reachable``; worlds where one of the robots would have
to squeeze through a gap narrower than 2 (R + 0.05) are left out as ambiguous.

Per family x controller x robot the report gives the success rate on reachable goals (95 %
Wilson interval), the mean path length of the successes, how often ``unreachable`` was
reported on reachable goals (must be never) and on unreachable ones (should be always, for
the complete algorithms), and how many runs ended by the controller's time bound. Results go
to ``OUT/results.jsonl`` (a run already there is not repeated: the run can be resumed),
the tables to ``OUT/report.md``.

Usage:

    .venv/bin/python benchmarks/bench_nav_robust.py --quick            # 6 worlds per family
    .venv/bin/python benchmarks/bench_nav_robust.py --per-family 200 --out out/nav_robust
    .venv/bin/python benchmarks/bench_nav_robust.py --report-only --out out/nav_robust
"""

from __future__ import annotations

import argparse
import copy
import importlib.util
import json
import math
import os
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def _families():
    spec = importlib.util.spec_from_file_location("nav_families", ROOT / "worlds" / "nav" / "families.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["nav_families"] = mod     # dataclasses look their module up
    spec.loader.exec_module(mod)  # type: ignore[union-attr]
    return mod


F = _families()

RADIUS = 0.18
BUMP = {"name": "bump", "type": "bump_ring", "count": 8, "start_deg": 0, "end_deg": 315}
LIDAR = {"name": "lidar", "type": "lidar", "beams": 360, "fov_deg": 360, "range": [0.05, 5.0]}
POSE = {"name": "pose", "type": "pose"}
DIFF = {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.15, "max_wheel_speed": 20}
MECANUM = {"type": "mecanum", "wheel_radius": 0.05, "half_wheelbase": 0.1, "half_track": 0.12,
           "max_wheel_speed": 20}
USER_BUMP = {"name": "bump", "type": "bump_ring", "count": 12, "start_deg": 0, "end_deg": 330}
USER_LIDAR = {"name": "lidar", "type": "lidar", "beams": 360, "fov_deg": 360, "range": [0.05, 4.0]}
#: model name -> a model mapping (sensors added by model_for), or None: the shipped files
ROBOTS: dict[str, dict[str, Any] | None] = {
    "shipped": None,
    "diff-0.05": {"shape": {"type": "circle", "radius": RADIUS}, "mass": 4.0, "friction": 0.05, "drive": DIFF},
    "diff-0.8": {"shape": {"type": "circle", "radius": RADIUS}, "mass": 4.0, "friction": 0.8, "drive": DIFF},
    "mecanum": {"shape": {"type": "circle", "radius": RADIUS}, "mass": 4.0, "friction": 0.7, "drive": MECANUM},
    "user": {"shape": {"type": "circle", "radius": 0.15}, "mass": 3.0, "drive": DIFF},   # friction: the default
}
RADII = (0.15, RADIUS)     # the smallest and largest robot: the ground truth holds for both
# name -> (class, params, needs a lidar, families where meaningful (None: all), worlds per
# family at most (None: all of --per-family): the four the targets are about run on every world
CONTROLLERS: dict[str, tuple[str, dict, bool, tuple | None, int | None]] = {
    "bug1": ("controllers.bug1:Bug1", {}, False, None, None),
    "bug2": ("controllers.bug2:Bug2", {}, False, None, None),
    "tangent_bug": ("controllers.tangent_bug:TangentBug", {}, True, None, None),
    "wavefront": ("controllers.wavefront:Wavefront", {}, False, None, None),
    "bug3": ("controllers.bug3:Bug3", {}, False, None, 50),
    "potential_field": ("controllers.potential_field:PotentialField",
                        {"escape": "random_walk", "max_escapes": 6, "max_time": 300}, True, ("convex", "acute", "mixed"), 50),
    "wall_follow": ("controllers.wall_follow:WallFollow", {}, False, ("maze", "maze_poly"), 50),
}
TARGETED = ("bug1", "bug2", "tangent_bug", "wavefront")
MAX_TIME = 900.0   # [s] scenario bound: above every controller's own (600 s), so a time-out is theirs


def model_for(robot: str, lidar: bool) -> dict[str, Any]:
    """The robot model as a mapping (``shipped``: the file's)."""
    if ROBOTS[robot] is None:
        import yaml
        return yaml.safe_load((ROOT / "robots" / ("nav_lidar.yaml" if lidar else "nav_bump.yaml")).read_text())
    model = copy.deepcopy(ROBOTS[robot])
    if robot == "user":
        model["sensors"] = [dict(USER_BUMP), dict(POSE)] + ([dict(USER_LIDAR)] if lidar else [])
    else:
        model["sensors"] = [dict(BUMP), dict(POSE)] + ([dict(LIDAR)] if lidar else [])
    return model


def truth(world) -> str:
    """``reachable``, ``unreachable`` or ``ambiguous`` for every robot (radii RADII)."""
    if F.reachable(world, max(RADII) + 0.05):
        return "reachable"
    if not F.reachable(world, min(RADII) - 0.02):
        return "unreachable"
    return "ambiguous"


def run_one(family: str, seed: int, controller: str, robot: str, folder: Path) -> dict[str, Any]:
    import arena
    world = F.make_world(family, seed)
    ref, params, lidar = CONTROLLERS[controller][:3]
    params = dict(params)
    path = F.scenario(world, folder, model_for(robot, lidar), {"class": ref, "params": params},
                      max_time=MAX_TIME, name=f"{world.name}_{controller}_{robot}")
    over = {}
    if controller == "wall_follow":     # a maze walk "finds" the goal cell
        over["goal_tolerance"] = 0.4
    t0 = time.perf_counter()
    sim = arena.load(path, overrides=over)
    plan_t = time.perf_counter() - t0
    result = sim.run()
    r = result.robots["r1"]
    return {"family": family, "seed": seed, "controller": controller, "robot": robot,
            "status": r.status, "reason": r.reason, "path_length": round(r.path_length, 4),
            "time": r.time_to_goal, "sim_time": result.sim_time, "collisions": r.collisions,
            "wall": round(time.perf_counter() - t0, 3), "setup": round(plan_t, 3)}


def _worker(job):
    family, seed, controller, robot = job
    with tempfile.TemporaryDirectory() as tmp:
        try:
            return run_one(family, seed, controller, robot, Path(tmp))
        except Exception as exc:   # a crash is a result too
            return {"family": family, "seed": seed, "controller": controller, "robot": robot,
                    "status": "crashed", "reason": f"{type(exc).__name__}: {exc}"[:300]}


def jobs(families, seeds, controllers, robots, truths):
    for family in families:
        for seed in seeds:
            if truths[(family, seed)] == "ambiguous":
                continue
            for controller in controllers:
                where, cap = CONTROLLERS[controller][3:5]
                if (where is not None and family not in where) or (cap is not None and seed > cap):
                    continue
                for robot in robots:
                    yield (family, seed, controller, robot)


# report ---------------------------------------------------------------------------------------

def summarize(rows: list[dict], truths: dict) -> list[dict[str, Any]]:
    from arena.report import wilson_interval
    groups: dict[tuple, list[dict]] = {}
    for row in rows:
        groups.setdefault((row["family"], row["controller"], row["robot"]), []).append(row)
    out = []
    for (family, controller, robot), rs in groups.items():
        reach = [r for r in rs if truths[(family, r["seed"])] == "reachable"]
        unreach = [r for r in rs if truths[(family, r["seed"])] == "unreachable"]
        ok = [r for r in reach if r["status"] == "reached_goal"]
        lo, hi = wilson_interval(len(ok), len(reach)) if reach else (math.nan, math.nan)
        said_unreach = [r for r in unreach if r["status"] == "unreachable"]
        ulo, uhi = wilson_interval(len(said_unreach), len(unreach)) if unreach else (math.nan, math.nan)
        out.append({
            "family": family, "controller": controller, "robot": robot, "runs": len(rs),
            "reachable": len(reach), "success": len(ok), "success_lo": lo, "success_hi": hi,
            "mean_path": (sum(r["path_length"] for r in ok) / len(ok)) if ok else None,
            "false_unreachable": sum(r["status"] == "unreachable" for r in reach),
            "gave_up": sum(r["status"] == "gave_up" for r in reach),
            "unreachable_runs": len(unreach), "said_unreachable": len(said_unreach),
            "unreach_lo": ulo, "unreach_hi": uhi,
            "time_bound": sum(("max_time" in (r.get("reason") or "")) or r["status"] == "timeout" for r in reach),
            "crashed": sum(r["status"] in ("crashed", "error") for r in rs),
            "other": _reasons([r for r in reach if r["status"] != "reached_goal"]),
            "wall": sum(r.get("wall", 0.0) for r in rs) / max(1, len(rs)),
        })
    order = {f: i for i, f in enumerate(F.ALL_FAMILIES)}
    corder = {c: i for i, c in enumerate(CONTROLLERS)}
    rorder = {r: i for i, r in enumerate(ROBOTS)}
    out.sort(key=lambda s: (order.get(s["family"], 99), corder.get(s["controller"], 99), rorder.get(s["robot"], 99)))
    return out


def _reasons(rows: list[dict]) -> str:
    counts: dict[str, int] = {}
    for r in rows:
        key = r["status"] + (": " + r["reason"].split(":")[1].strip()[:40] if ":" in (r.get("reason") or "") else "")
        counts[key] = counts.get(key, 0) + 1
    return "; ".join(f"{k} ×{v}" for k, v in sorted(counts.items(), key=lambda kv: -kv[1])[:3])


def _pct(k: int, n: int, lo: float, hi: float) -> str:
    if not n:
        return "-"
    return f"{100 * k / n:.1f} % [{100 * lo:.1f}, {100 * hi:.1f}]"


def report(rows: list[dict], truths: dict, seeds_per_family: dict[str, int]) -> str:
    summary = summarize(rows, truths)
    lines = ["| family | controller | robot | reachable runs | success [95 % CI] | mean path [m] | "
             "`gave_up` | false `unreachable` | `unreachable` on enclosed [95 % CI] | ended by time bound | "
             "wall per run [s] | failures |",
             "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for s in summary:
        path = f"{s['mean_path']:.2f}" if s["mean_path"] is not None else "-"
        unreach = _pct(s["said_unreachable"], s["unreachable_runs"], s["unreach_lo"], s["unreach_hi"])
        lines.append(f"| {s['family']} | {s['controller']} | {s['robot']} | {s['reachable']} | "
                     f"{_pct(s['success'], s['reachable'], s['success_lo'], s['success_hi'])} | {path} | "
                     f"{s['gave_up']} | {s['false_unreachable']} | {unreach} | {s['time_bound']} | "
                     f"{s['wall']:.1f} | {s['other'] or '-'} |")
    counts = ", ".join(f"{f} {n}" for f, n in seeds_per_family.items())   # seeds a..b
    amb = sum(v == "ambiguous" for v in truths.values())
    return (f"Worlds per family (seeds): {counts}; {amb} ambiguous worlds left out.\n\n" + "\n".join(lines) + "\n")


# the comb family (§4.4) and the planner's speed ---------------------------------------------

def run_combs(robots: list[str]) -> dict[tuple[str, str, int], dict]:
    """Bug 1 and Bug 2 on worlds/nav/comb_1 ... comb_8 with each robot model (touch only)."""
    import arena
    out = {}
    for robot in robots:
        for controller in ("bug1", "bug2"):
            for n in range(1, 9):
                over = {"robots[0].model": model_for(robot, False),
                        "robots[0].controller": {"class": CONTROLLERS[controller][0], "params": {}}}
                r = arena.load(ROOT / "worlds" / "nav" / f"comb_{n}.yaml", overrides=over).run().robots["r1"]
                out[(robot, controller, n)] = {"status": r.status, "path_length": r.path_length}
    return out


def comb_table(combs: dict) -> tuple[str, list[str]]:
    robots = sorted({k[0] for k in combs}, key=list(ROBOTS).index)
    lines = ["| robot | controller | " + " | ".join(f"n = {n}" for n in range(1, 9)) + " |",
             "|---|---|" + "---:|" * 8]
    notes = []
    for robot in robots:
        for controller in ("bug1", "bug2"):
            cells = [combs[(robot, controller, n)] for n in range(1, 9)]
            lines.append(f"| {robot} | {controller} | " + " | ".join(
                f"{c['path_length']:.1f}" if c["status"] == "reached_goal" else c["status"] for c in cells) + " |")
        b1 = [combs[(robot, "bug1", n)]["path_length"] for n in range(1, 9)]
        b2 = [combs[(robot, "bug2", n)]["path_length"] for n in range(1, 9)]
        ok = all(combs[(robot, c, n)]["status"] == "reached_goal" for c in ("bug1", "bug2") for n in range(1, 9))
        flat = max(b1) - min(b1) < 0.05 * min(b1)
        grows = all(b > a for a, b in zip(b2, b2[1:]))
        cross = next((n for n, (a, b) in enumerate(zip(b1, b2), 1) if b > a), None)
        notes.append(f"{robot}: {'all arrive' if ok else 'NOT all arrive'}; Bug 1 {min(b1):.1f}-{max(b1):.1f} m "
                     f"({'constant' if flat else 'NOT constant'} within 5 %); Bug 2 {b2[0]:.1f} → {b2[-1]:.1f} m "
                     f"({'grows with every tooth' if grows else 'does NOT grow with every tooth'}, "
                     f"{(b2[-1] - b2[0]) / 7:.2f} m per tooth); Bug 2 longer than Bug 1 from n = {cross}")
    return "\n".join(lines) + "\n", notes


def _relaxation_fill(occupied, goal):
    """The wave-front fill as it was: relax every cell at once until nothing changes."""
    import numpy as np
    from controllers._grid import _STEPS, _shift
    free = ~occupied
    dist = np.full(occupied.shape, np.inf)
    dist[goal] = 0.0
    allowed = {}
    for dy, dx, _ in _STEPS:
        ok = free & _shift(free, dy, dx, False)
        if dy and dx:
            ok &= _shift(free, dy, 0, False) & _shift(free, 0, dx, False)
        allowed[(dy, dx)] = ok
    while True:
        best = dist
        for dy, dx, cost in _STEPS:
            best = np.minimum(best, np.where(allowed[(dy, dx)], _shift(dist, dy, dx, np.inf) + cost, np.inf))
        if np.array_equal(best, dist):
            return dist
        dist = best


def warehouse(h: int, w: int):
    """A synthetic warehouse map (h x w cells of 5 cm): outer walls, racks 1 m deep and up to
    9 m long in rows 3 m apart, 2 m cross aisles."""
    import numpy as np
    from arena.grid import OccupancyGrid
    occ = np.zeros((h, w), dtype=bool)
    occ[:4], occ[-4:], occ[:, :4], occ[:, -4:] = True, True, True, True
    for x in range(100, w - 100, 60):
        for y0 in range(60, h - 100, 220):
            occ[y0:min(y0 + 180, h - 60), x:x + 20] = True
    return OccupancyGrid(occ, 0.05, (0.0, 0.0))


def plan_timing(repeat: int = 3) -> list[str]:
    """Wave-front planning (inflate + fill + descent) on a 1000 x 1700 map, best of ``repeat``
    in CPU time of this process (the machine is shared) and wall time; then the fill as it
    was (relaxation until nothing changes) against the wave on a quarter-size map, same labels."""
    import numpy as np
    from controllers import _grid
    from controllers.wavefront import inflated_grid, plan_on_grid
    lines = ["| map | what | CPU [s] | wall [s] |", "|---|---|---:|---:|"]
    big = warehouse(1000, 1700)
    h, w = big.cells.shape
    start, goal = (1.5, 1.5), (w * 0.05 - 2.0, h * 0.05 - 2.0)
    backends = ["numba", "numpy"] if _grid.HAVE_NUMBA else ["numpy"]
    for backend in backends:
        plan_on_grid(big, start, goal, 0.30, backend=backend)       # compile / warm up
        cpu, wall = zip(*(_timed(lambda: plan_on_grid(big, start, goal, 0.30, backend=backend))
                          for _ in range(repeat)))
        path = plan_on_grid(big, start, goal, 0.30, backend=backend)
        lines.append(f"| {h} x {w} ({h * w / 1e6:.1f} M cells) | plan, {backend} wave (a {len(path)}-cell path) "
                     f"| {min(cpu):.3f} | {min(wall):.3f} |")
    small = warehouse(250, 425)
    grown = inflated_grid(small, 0.30)
    s, g = grown.cell_of(1.5, 1.5), grown.cell_of(425 * 0.05 - 2.0, 250 * 0.05 - 2.0)
    cells = grown.cells.copy()
    cells[s] = False
    c0, w0 = time.process_time(), time.perf_counter()
    ref = _relaxation_fill(cells, g)
    c_old, w_old = time.process_time() - c0, time.perf_counter() - w0
    cpu, wall = zip(*(_timed(lambda: _grid.wave_fill(cells, g)) for _ in range(repeat)))
    same = np.array_equal(ref, _grid.wave_fill(cells, g))
    labelled = int(np.isfinite(ref).sum())
    lines.append(f"| 250 x 425 ({labelled} free cells) | fill: relaxation until nothing changes (before) "
                 f"| {c_old:.3f} | {w_old:.3f} |")
    lines.append(f"| 250 x 425 | fill: the wave, every cell ({'the same labels' if same else 'DIFFERENT labels'}; "
                 f"{c_old / max(min(cpu), 1e-9):.0f}x faster) | {min(cpu):.4f} | {min(wall):.4f} |")
    return lines


def _timed(fn) -> tuple[float, float]:
    """(CPU, wall) seconds of one call."""
    c0, t0 = time.process_time(), time.perf_counter()
    fn()
    return time.process_time() - c0, time.perf_counter() - t0


def targets(summary: list[dict], combs_notes: list[str], families: list[str]) -> list[str]:
    """The issue's targets, each with its measured value and met / missed."""
    out = []
    for s in summary:
        if s["controller"] in TARGETED and s["reachable"]:
            rate = s["success"] / s["reachable"]
            if rate < 0.99:
                out.append(f"- MISSED: {s['controller']} on {s['family']} with {s['robot']}: "
                           f"{100 * rate:.1f} % < 99 % ({s['other']})")
        if s["controller"] in ("bug1", "bug2") and s["unreachable_runs"] and s["said_unreachable"] < s["unreachable_runs"]:
            out.append(f"- MISSED: {s['controller']} {s['robot']} says unreachable on {s['said_unreachable']} of "
                       f"{s['unreachable_runs']} enclosed goals")
        if s["false_unreachable"]:
            out.append(f"- MISSED: {s['controller']} on {s['family']} with {s['robot']}: {s['false_unreachable']} "
                       "false unreachable")
        if s["controller"] in TARGETED and s["time_bound"]:
            out.append(f"- MISSED: {s['controller']} on {s['family']} with {s['robot']}: {s['time_bound']} runs "
                       "ended by the time bound with a reachable goal")
    if not out:
        out.append("- met: >= 99 % success on reachable goals for Bug 1, Bug 2, tangent bug and wave-front in "
                   "every family with every robot; every enclosed goal unreachable for Bug 1 and Bug 2; no false "
                   "unreachable; no run ended by a time bound with a reachable goal")
        lows = [s["success_lo"] for s in summary if s["controller"] in TARGETED and s["reachable"]]
        if lows and min(lows) < 0.99:   # the rate is met, but the sample cannot show it
            out.append(f"- but the samples are too small to show 99 %: the lowest 95 % Wilson lower bound is "
                       f"{100 * min(lows):.1f} % (more worlds per family: --per-family)")
    if "convex" in families:
        for robot in ROBOTS:
            mean = {s["controller"]: s["mean_path"] for s in summary if s["family"] == "convex" and s["robot"] == robot}
            if all(mean.get(c) is not None for c in ("tangent_bug", "bug2", "bug1")):
                ok = mean["tangent_bug"] <= mean["bug2"] <= mean["bug1"]
                out.append(f"- {'met' if ok else 'MISSED'}: convex fields, {robot}: tangent bug {mean['tangent_bug']:.2f} "
                           f"<= Bug 2 {mean['bug2']:.2f} <= Bug 1 {mean['bug1']:.2f} m (mean path)")
    out += [f"- comb family (§4.4), {n}" for n in combs_notes]
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--per-family", type=int, default=200)
    ap.add_argument("--quick", action="store_true", help="6 worlds per family (development)")
    ap.add_argument("--seeds", default=None, help="seeds as a range a-b (default 1..per-family)")
    ap.add_argument("--families", default=",".join(F.ALL_FAMILIES))
    ap.add_argument("--controllers", default=",".join(CONTROLLERS))
    ap.add_argument("--robots", default=",".join(ROBOTS))
    ap.add_argument("--workers", type=int, default=1, help="processes (the machine is shared: 1)")
    ap.add_argument("--out", default=str(ROOT / "out" / "nav_robust"))
    ap.add_argument("--report-only", action="store_true")
    ap.add_argument("--no-extras", action="store_true", help="skip the comb family and the planner timing")
    ap.add_argument("--doc", default=None, help="also write the report (with the extras) to this markdown file")
    args = ap.parse_args(argv)
    n = 6 if args.quick else args.per_family
    families = args.families.split(",")
    controllers = args.controllers.split(",")
    robots = args.robots.split(",")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    results = out / "results.jsonl"
    done: dict[tuple, dict] = {}
    if results.exists():
        for line in results.read_text().splitlines():
            if line.strip():
                row = json.loads(line)
                done[(row["family"], row["seed"], row["controller"], row["robot"])] = row
    if args.seeds:
        a, _, b = args.seeds.partition("-")
        seeds = list(range(int(a), int(b or a) + 1))
    else:
        seeds = list(range(1, n + 1))
    truths = {(f, s): truth(F.make_world(f, s)) for f in families for s in seeds}
    todo = [j for j in jobs(families, seeds, controllers, robots, truths) if j not in done]
    t_start = time.perf_counter()
    if not args.report_only and todo:
        print(f"{len(todo)} runs to do ({len(done)} already in {results})", flush=True)
        with results.open("a") as fh:
            if args.workers > 1:
                from multiprocessing import Pool
                with Pool(args.workers) as pool:
                    it = pool.imap_unordered(_worker, todo)
                    for k, row in enumerate(it, 1):
                        fh.write(json.dumps(row) + "\n")
                        fh.flush()
                        done[(row["family"], row["seed"], row["controller"], row["robot"])] = row
                        _progress(k, len(todo), t_start, row)
            else:
                for k, job in enumerate(todo, 1):
                    row = _worker(job)
                    fh.write(json.dumps(row) + "\n")
                    fh.flush()
                    done[job] = row
                    _progress(k, len(todo), t_start, row)
    rows = [r for k, r in done.items() if k[0] in families and k[1] in seeds and k[2] in controllers and k[3] in robots]
    summary = summarize(rows, truths)
    text = report(rows, truths, {f: f"{seeds[0]}..{seeds[-1]}" for f in families})
    extras, notes = [], []
    if not args.no_extras:
        combs_file = out / "combs.json"
        if combs_file.exists():
            combs = {tuple(k.split("|")[:2]) + (int(k.split("|")[2]),): v for k, v in json.loads(combs_file.read_text()).items()}
        else:
            combs = run_combs(robots)
            combs_file.write_text(json.dumps({f"{a}|{b}|{c}": v for (a, b, c), v in combs.items()}))
        table, notes = comb_table(combs)
        extras += ["", "## The comb family (§4.4): path length [m] against the number of teeth n", "", table]
        extras += ["", "## Wave-front planning time", "", *plan_timing(), ""]
    text += "\n".join(extras) + "\n## Targets\n\n" + "\n".join(targets(summary, notes, families)) + "\n"
    (out / "report.md").write_text(text)
    if args.doc:
        Path(args.doc).write_text(text)
    print(text)
    return 0


def _progress(k: int, total: int, t0: float, row: dict) -> None:
    if row["status"] != "reached_goal" or k % 50 == 0 or k == total:
        el = time.perf_counter() - t0
        print(f"[{k}/{total} {el:.0f}s eta {el / k * (total - k):.0f}s] {row['family']} {row['seed']} "
              f"{row['controller']} {row['robot']}: {row['status']} {row.get('reason', '')[:80]}", flush=True)


if __name__ == "__main__":
    raise SystemExit(main())

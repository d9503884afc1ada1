"""Navigation robustness on generated worlds (McGough §4.3-4.6, §17.1): does each controller
get the book's behaviour on worlds and robots it has never seen?

Worlds come from ``worlds/nav/families.py`` (seeded: convex fields, fields with acute
triangles, rooms of overlapping rectangles with doors, bitmap mazes, enclosed goals), each
run with every controller on three robot models: a differential drive with a smooth bumper
(friction 0.05), the same with a grippy one (0.8), and a Mecanum drive (0.7). Every robot
has an 8-switch bump ring and a pose sensor; the range-sensing controllers (tangent bug,
potential field) get a 360-beam, 5 m lidar as well. The ground truth per world is the
shapely configuration-space test ``families.reachable`` for the robot's radius; worlds
where a robot would have to squeeze through a gap narrower than 2 (R + 0.05) are left out
as ambiguous.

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
ROBOTS: dict[str, dict[str, Any]] = {
    "diff-0.05": {"shape": {"type": "circle", "radius": RADIUS}, "mass": 4.0, "friction": 0.05, "drive": DIFF},
    "diff-0.8": {"shape": {"type": "circle", "radius": RADIUS}, "mass": 4.0, "friction": 0.8, "drive": DIFF},
    "mecanum": {"shape": {"type": "circle", "radius": RADIUS}, "mass": 4.0, "friction": 0.7, "drive": MECANUM},
}
# name -> (class, params, needs a lidar, families where meaningful (None: all))
CONTROLLERS: dict[str, tuple[str, dict, bool, tuple | None]] = {
    "bug1": ("controllers.bug1:Bug1", {}, False, None),
    "bug2": ("controllers.bug2:Bug2", {}, False, None),
    "bug3": ("controllers.bug3:Bug3", {}, False, None),
    "tangent_bug": ("controllers.tangent_bug:TangentBug", {}, True, None),
    "wavefront": ("controllers.wavefront:Wavefront", {}, False, None),
    "potential_field": ("controllers.potential_field:PotentialField", {"escape": "random_walk"}, True,
                        ("convex", "acute", "enclosed")),
    "wall_follow": ("controllers.wall_follow:WallFollow", {}, False, ("maze",)),
}
MAX_TIME = 900.0   # [s] scenario bound: above every controller's own (600 s), so a time-out is theirs


def model_for(robot: str, lidar: bool) -> dict[str, Any]:
    model = copy.deepcopy(ROBOTS[robot])
    model["sensors"] = [dict(BUMP), dict(POSE)] + ([dict(LIDAR)] if lidar else [])
    return model


def truth(world) -> str:
    """``reachable``, ``unreachable`` or ``ambiguous`` for a robot of radius RADIUS."""
    if F.reachable(world, RADIUS + 0.05):
        return "reachable"
    if not F.reachable(world, RADIUS - 0.02):
        return "unreachable"
    return "ambiguous"


def run_one(family: str, seed: int, controller: str, robot: str, folder: Path) -> dict[str, Any]:
    import arena
    world = F.make_world(family, seed)
    ref, params, lidar, _ = CONTROLLERS[controller]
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
                where = CONTROLLERS[controller][3]
                if where is not None and family not in where:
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
            "unreachable_runs": len(unreach), "said_unreachable": len(said_unreach),
            "unreach_lo": ulo, "unreach_hi": uhi,
            "time_bound": sum(("max_time" in (r.get("reason") or "")) or r["status"] == "timeout" for r in reach),
            "crashed": sum(r["status"] in ("crashed", "error") for r in rs),
            "other": _reasons([r for r in reach if r["status"] != "reached_goal"]),
            "wall": sum(r.get("wall", 0.0) for r in rs) / max(1, len(rs)),
        })
    order = {f: i for i, f in enumerate(F.FAMILIES)}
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
             "false `unreachable` | `unreachable` on enclosed [95 % CI] | ended by time bound | failures |",
             "|---|---|---|---:|---:|---:|---:|---:|---:|---|"]
    for s in summary:
        path = f"{s['mean_path']:.2f}" if s["mean_path"] is not None else "-"
        unreach = _pct(s["said_unreachable"], s["unreachable_runs"], s["unreach_lo"], s["unreach_hi"])
        lines.append(f"| {s['family']} | {s['controller']} | {s['robot']} | {s['reachable']} | "
                     f"{_pct(s['success'], s['reachable'], s['success_lo'], s['success_hi'])} | {path} | "
                     f"{s['false_unreachable']} | {unreach} | {s['time_bound']} | {s['other'] or '-'} |")
    counts = ", ".join(f"{f} {n}" for f, n in seeds_per_family.items())
    amb = sum(v == "ambiguous" for v in truths.values())
    return (f"Worlds per family (seeds 1..N): {counts}; {amb} ambiguous worlds left out.\n\n" + "\n".join(lines) + "\n")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--per-family", type=int, default=200)
    ap.add_argument("--quick", action="store_true", help="6 worlds per family (development)")
    ap.add_argument("--families", default=",".join(F.FAMILIES))
    ap.add_argument("--controllers", default=",".join(CONTROLLERS))
    ap.add_argument("--robots", default=",".join(ROBOTS))
    ap.add_argument("--workers", type=int, default=1, help="processes (the machine is shared: 1)")
    ap.add_argument("--out", default=str(ROOT / "out" / "nav_robust"))
    ap.add_argument("--report-only", action="store_true")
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
    seeds = list(range(1, n + 1))
    truths = {(f, s): truth(F.make_world(f, s)) for f in families for s in seeds}
    todo = [j for j in jobs(families, seeds, controllers, robots, truths) if j not in done]
    if not args.report_only and todo:
        print(f"{len(todo)} runs to do ({len(done)} already in {results})", flush=True)
        t0 = time.perf_counter()
        with results.open("a") as fh:
            if args.workers > 1:
                from multiprocessing import Pool
                with Pool(args.workers) as pool:
                    it = pool.imap_unordered(_worker, todo)
                    for k, row in enumerate(it, 1):
                        fh.write(json.dumps(row) + "\n")
                        fh.flush()
                        done[(row["family"], row["seed"], row["controller"], row["robot"])] = row
                        _progress(k, len(todo), t0, row)
            else:
                for k, job in enumerate(todo, 1):
                    row = _worker(job)
                    fh.write(json.dumps(row) + "\n")
                    fh.flush()
                    done[job] = row
                    _progress(k, len(todo), t0, row)
    rows = [r for k, r in done.items() if k[0] in families and k[1] <= n and k[2] in controllers and k[3] in robots]
    text = report(rows, truths, {f: n for f in families})
    (out / "report.md").write_text(text)
    print(text)
    return 0


def _progress(k: int, total: int, t0: float, row: dict) -> None:
    if row["status"] != "reached_goal" or k % 50 == 0 or k == total:
        el = time.perf_counter() - t0
        print(f"[{k}/{total} {el:.0f}s eta {el / k * (total - k):.0f}s] {row['family']} {row['seed']} "
              f"{row['controller']} {row['robot']}: {row['status']} {row.get('reason', '')[:80]}", flush=True)


if __name__ == "__main__":
    raise SystemExit(main())

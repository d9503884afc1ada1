"""Pictures and tables of runs and of experiments (:mod:`arena.batch`).

``plot_run(sim, result, path)`` draws the map, zones, movable objects, every robot's
trajectory with its start, goal and final pose, and the controller events worth seeing
(hit and leave points, mode switches).

``write_report(DIR)`` (``arena report DIR``) reads a batch's ``results.jsonl`` and writes
``report.md`` and ``summary.csv``: per scenario x controller (x swept values) the success
rate with its 95 % Wilson interval, and the mean (95 % Student-t interval over seeds) and
median path length, time to goal and collisions; and the plots ``trajectories.png`` (every
controller's paths overlaid on each world, one panel per world), ``success.png`` and
``<metric>_vs_<param>.png`` for every numeric parameter with several values.

>>> round(t_quantile_975(9), 3), round(wilson_interval(8, 10)[0], 3)
(2.262, 0.49)
>>> m, half = mean_ci([1.0, 2.0, 3.0])
>>> m, round(half, 3)
(2.0, 2.484)
"""

from __future__ import annotations

import csv
import json
import math
import sys
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .batch import FAILED_STATUSES, read_results
from .config.scenario import load_scenario
from .errors import ConfigError
from .game import tournament_table
from .geometry import polygon_rings
from .recording import RunResult
from .sim import Simulation
from .tables import print_table
from .world import World

__all__ = ["plot_run", "draw_world", "EVENT_MARKERS", "summarize", "write_report", "t_quantile_975",
           "wilson_interval", "mean_ci", "tournament_tables"]

# event type -> (marker, colour, label) drawn by plot_run
EVENT_MARKERS: dict[str, tuple[str, str, str]] = {
    "hit_point": ("x", "red", "hit point"),
    "leave_point": ("+", "green", "leave point"),
    "discontinuity": (".", "orange", "discontinuity O_i"),
    "local_minimum": ("v", "purple", "local minimum"),
    "collision": ("", "", ""),
}


def _figure(size):
    import matplotlib
    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    w, h = size
    scale = 8.0 / max(w, h)
    return plt.subplots(figsize=(max(3.0, w * scale) + 0.5, max(3.0, h * scale) + 0.5))


def draw_world(ax, world: "World", *, movables: bool = True) -> None:
    """Draw a world's map, obstacles and zones on a matplotlib axis (metres, equal aspect)."""
    from matplotlib.patches import Polygon as MplPolygon, Rectangle
    w, h = world.size
    ax.add_patch(Rectangle((0, 0), w, h, fill=False, lw=2, ec="black"))
    if world.bitmap is not None:
        x0, x1, y0, y1 = world.bitmap.extent
        ax.imshow(world.bitmap.cells.astype(float), origin="lower", extent=(x0, x1, y0, y1),
                  cmap="Greys", vmin=0, vmax=1.6, interpolation="nearest")
    for poly in world.static_polygons:
        for ring in polygon_rings(poly):
            ax.add_patch(MplPolygon(ring, closed=True, fc="0.45", ec="0.2", lw=0.8))
    for zone in world.zones:
        for ring in polygon_rings(zone.geometry):
            ax.add_patch(MplPolygon(ring, closed=True, fc=(0.2, 0.6, 1.0, 0.18), ec="tab:blue", lw=1, ls="--"))
        c = zone.geometry.centroid
        ax.text(c.x, c.y, zone.name, ha="center", va="center", fontsize=7, color="tab:blue")
    if movables:
        for m in world.movables:
            for ring in polygon_rings(m.polygon()):
                ax.add_patch(MplPolygon(ring, closed=True, fc="tan", ec="saddlebrown", lw=1))
    ax.set_xlim(-0.2, w + 0.2)
    ax.set_ylim(-0.2, h + 0.2)
    ax.set_aspect("equal")


def plot_run(sim: "Simulation", result: "RunResult", path: str | Path, title: str | None = None) -> Path:
    """Write a PNG of the world with every robot's trajectory and events."""
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Polygon as MplPolygon
    fig, ax = _figure(sim.world.size)
    draw_world(ax, sim.world)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, robot in enumerate(sim.robots):
        color = robot.color or colors[i % len(colors)]
        r = result.robots[robot.name]
        traj = r.trajectory
        if len(traj):
            ax.plot(traj[:, 1], traj[:, 2], "-", color=color, lw=1.4, label=f"{robot.name} ({r.status})")
        ax.plot(robot.start.x, robot.start.y, "o", color=color, ms=5)
        if robot.goal is not None:
            ax.plot(*robot.goal, "*", color=color, ms=12, mec="black", mew=0.6)
        x, y, th = r.final_pose
        if robot.outline.circle() is not None:
            ax.add_patch(Circle((x, y), robot.radius, fill=False, ec=color, lw=1.5))
        else:
            c, s = np.cos(th), np.sin(th)
            outline = [(x + c * px - s * py, y + s * px + c * py) for px, py in robot.outline.points]
            ax.add_patch(MplPolygon(outline, closed=True, fill=False, ec=color, lw=1.5))
        ax.plot([x, x + robot.radius * np.cos(th)], [y, y + robot.radius * np.sin(th)], "-", color=color, lw=1.5)
    seen: set[str] = set()
    for ev in result.events:
        marker = EVENT_MARKERS.get(ev["type"])
        if not marker or not marker[0] or "x" not in ev:
            continue
        label = marker[2] if ev["type"] not in seen else None
        seen.add(ev["type"])
        ax.plot(ev["x"], ev["y"], marker[0], color=marker[1], ms=8, mew=2, label=label)
    ax.set_title(title or f"{result.scenario}  (seed {result.seed}, t = {result.sim_time:.1f} s)")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="upper right", fontsize=7, framealpha=0.8)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


# ------------------------------------------------------------------------ experiment reports

# Student t 0.975 quantiles for 1..30 degrees of freedom (the usual table)
_T975 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
         2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
         2.052, 2.048, 2.045, 2.042)
_Z975 = 1.959963984540054


def t_quantile_975(df: int) -> float:
    """The 0.975 quantile of Student's t with ``df`` degrees of freedom (table; beyond 30 the
    Cornish-Fisher expansion, within 1e-4)."""
    if df < 1:
        return math.inf
    if df <= len(_T975):
        return _T975[df - 1]
    z = _Z975
    return z + (z ** 3 + z) / (4 * df) + (5 * z ** 5 + 16 * z ** 3 + 3 * z) / (96 * df ** 2)


def mean_ci(values: Sequence[float]) -> tuple[float | None, float | None]:
    """Mean and half-width of its 95 % Student-t interval (None, None for no values)."""
    vals = [float(v) for v in values if v is not None and math.isfinite(float(v))]
    if not vals:
        return None, None
    n = len(vals)
    mean = sum(vals) / n
    if n == 1:
        return mean, None
    sd = math.sqrt(sum((v - mean) ** 2 for v in vals) / (n - 1))
    return mean, t_quantile_975(n - 1) * sd / math.sqrt(n)


def wilson_interval(k: int, n: int) -> tuple[float, float]:
    """95 % Wilson score interval of a proportion k/n."""
    if n == 0:
        return 0.0, 1.0
    z = _Z975
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    lo = 0.0 if k == 0 else max(0.0, centre - half)   # exact at the ends, not 1e-17 off
    hi = 1.0 if k == n else min(1.0, centre + half)
    return lo, hi


def _median(values: Sequence[float]) -> float | None:
    vals = sorted(float(v) for v in values if v is not None)
    if not vals:
        return None
    n = len(vals)
    return vals[n // 2] if n % 2 else 0.5 * (vals[n // 2 - 1] + vals[n // 2])


def _params_key(row: dict) -> tuple:
    return tuple(sorted((k, json.dumps(v, sort_keys=True)) for k, v in (row.get("params") or {}).items()))


def summarize(rows: Sequence[dict], by_group: bool = False) -> list[dict[str, Any]]:
    """One summary per scenario x controller x parameter values, in the rows' order (with
    ``by_group``: per scenario group x controller, pooling the group's scenarios and values).

    Success means status ``reached_goal``; path length and time to goal are over the
    successful runs (a failed run's path says nothing about the path to the goal);
    collisions over every completed run; ``failed`` counts runs that raised, were killed
    or crashed.
    """
    groups: dict[tuple, list[dict]] = {}
    for row in rows:
        if by_group:
            if row.get("group") is not None:
                groups.setdefault((row["group"], row["controller"], ()), []).append(row)
        else:
            groups.setdefault((row["scenario"], row["controller"], _params_key(row)), []).append(row)
    out = []
    for (scenario, controller, _), members in groups.items():
        ok = [r for r in members if r["status"] == "reached_goal"]
        completed = [r for r in members if r["status"] not in FAILED_STATUSES]
        lo, hi = wilson_interval(len(ok), len(members))

        def metric(rs, name):
            return [r.get("metrics", {}).get(name) for r in rs if r.get("metrics", {}).get(name) is not None]

        path = metric(ok, "path_length")
        ttg = metric(ok, "time_to_goal")
        coll = metric(completed, "collisions")
        out.append({
            "scenario": scenario, "controller": controller,
            "params": {} if by_group else dict(members[0].get("params") or {}),
            "runs": len(members), "reached": len(ok), "failed": len(members) - len(completed),
            "success": len(ok) / len(members), "success_ci": (lo, hi),
            "path_length": mean_ci(path), "path_length_median": _median(path),
            "time_to_goal": mean_ci(ttg), "time_to_goal_median": _median(ttg),
            "collisions": mean_ci(coll),
        })
    return out


def _fmt_ci(mc: tuple[float | None, float | None], digits: int = 2) -> str:
    mean, half = mc
    if mean is None:
        return "-"
    return f"{mean:.{digits}f}" + (f" ± {half:.{digits}f}" if half is not None else "")


def _fmt(v: float | None, digits: int = 2) -> str:
    return "-" if v is None else f"{v:.{digits}f}"


def _table(summary: Sequence[dict], first: str = "scenario") -> tuple[list[str], list[list[str]]]:
    params: list[str] = []
    for s in summary:
        for k in s["params"]:
            if k not in params:
                params.append(k)
    header = ([first, "controller"] + params
              + ["runs", "success [95 % CI]", "path length", "median path", "time to goal", "collisions", "failed"])
    rows = []
    for s in summary:
        lo, hi = s["success_ci"]
        rows.append([s["scenario"], s["controller"]] + [str(s["params"].get(p, "")) for p in params] + [
            str(s["runs"]), f"{100 * s['success']:.0f} % [{100 * lo:.0f}, {100 * hi:.0f}]",
            _fmt_ci(s["path_length"]), _fmt(s["path_length_median"]), _fmt_ci(s["time_to_goal"]),
            _fmt_ci(s["collisions"], 1), str(s["failed"])])
    return header, rows


def _markdown(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    def esc(c: str) -> str:
        return str(c).replace("|", "\\|")
    lines = ["| " + " | ".join(esc(h) for h in header) + " |",
             "|" + "|".join("---" if i < 2 else "---:" for i in range(len(header))) + "|"]
    lines += ["| " + " | ".join(esc(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def _print_summary(header, rows, title: str) -> None:
    if sys.stdout.isatty():
        try:
            from rich.console import Console
            from rich.table import Table
        except ImportError:
            pass
        else:
            table = Table(title=title)
            for i, h in enumerate(header):
                table.add_column(h, justify="left" if i < 2 else "right")
            for row in rows:
                table.add_row(*row)
            Console().print(table)
            return
    print(title)
    print_table(header, rows)


def _load_manifest(out_dir: Path) -> dict:
    path = out_dir / "experiment.json"
    return json.loads(path.read_text()) if path.exists() else {}


def _scenario_paths(out_dir: Path, manifest: dict) -> dict[str, Path]:
    """Scenario name -> scenario file, from the batch's experiment.json."""
    paths = {}
    base = Path(manifest["file"]).resolve().parent if manifest.get("file") else Path.cwd()
    for entry in manifest.get("scenarios", []):
        for candidate in (Path(entry["path"]), base / entry["file"]):
            if candidate.is_file():
                paths.setdefault(entry["name"], candidate)
                break
    return paths


def _figure_grid(n: int, sizes: Sequence[tuple[float, float]]):
    import matplotlib
    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    cols = min(n, 3)
    nrows = math.ceil(n / cols)
    aspect = max(h / w for w, h in sizes) if sizes else 1.0
    fig, axes = plt.subplots(nrows, cols, figsize=(4.6 * cols, 4.6 * aspect * nrows + 0.8), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:n])


def plot_trajectories(out_dir: Path, rows: Sequence[dict], path: Path, manifest: dict) -> Path | None:
    """One panel per world: the stored trajectories of every controller overlaid."""
    import matplotlib.pyplot as plt
    worlds = _scenario_paths(out_dir, manifest)
    names = [n for n in dict.fromkeys(r["scenario"] for r in rows) if n in worlds]
    if not names:
        return None
    controllers = list(dict.fromkeys(r["controller"] for r in rows))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    sims = {}
    for n in names:   # the world only: the scenario's own controllers need not be importable here
        try:
            cfg = load_scenario(worlds[n])
            for robot in cfg["robots"]:
                robot["controller"] = None
            sims[n] = Simulation(cfg)
        except ConfigError:
            continue
    names = [n for n in names if n in sims]
    if not names:
        return None
    fig, axes = _figure_grid(len(names), [s.world.size for s in sims.values()])
    for ax, name in zip(axes, names):
        sim = sims[name]
        draw_world(ax, sim.world, movables=True)
        for row in rows:
            if row["scenario"] != name or not row.get("trajectory_file"):
                continue
            file = out_dir / row["trajectory_file"]
            if not file.exists():
                continue
            with np.load(file) as data:
                key = f"robot_{row.get('robot')}"
                if key not in data:
                    continue
                traj = data[key]
            c = row["controller"]
            color = colors[controllers.index(c) % len(colors)]
            if len(traj):
                ax.plot(traj[:, 1], traj[:, 2], "-", color=color, lw=1.0, alpha=0.75)
        if sim.robots:
            robot = sim.robots[0]
            ax.plot(robot.start.x, robot.start.y, "o", color="black", ms=5)
            if robot.goal is not None:
                ax.plot(*robot.goal, "*", color="gold", ms=13, mec="black", mew=0.6)
        ax.set_title(name, fontsize=10)
    from matplotlib.lines import Line2D
    handles = [Line2D([], [], color=colors[i % len(colors)], lw=2, label=c) for i, c in enumerate(controllers)]
    width, height = fig.get_size_inches()
    ncol = max(1, min(6, len(handles), int(width // 1.7)))   # a narrow figure: legend rows, not clipping
    legend_rows = -(-len(handles) // ncol)
    fig.legend(handles=handles, loc="upper center", ncol=ncol, fontsize=9, frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 1 - (0.15 + 0.3 * legend_rows) / height))
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def plot_success(summary: Sequence[dict], path: Path) -> Path | None:
    """Success rate per scenario and controller: bars with 95 % Wilson intervals, or, for
    more than 40 pairs, a scenario x controller map with the rates written in."""
    import matplotlib
    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    if not summary:
        return None
    counts: dict[tuple[str, str], list[int]] = {}
    for s in summary:  # pool swept values: success per scenario and controller
        kn = counts.setdefault((s["scenario"], s["controller"]), [0, 0])
        kn[0] += s["reached"]
        kn[1] += s["runs"]
    scenarios = list(dict.fromkeys(k[0] for k in counts))
    controllers = list(dict.fromkeys(k[1] for k in counts))
    if len(scenarios) * len(controllers) > 40:
        rate = np.full((len(scenarios), len(controllers)), np.nan)
        for (sc, c), (k, n) in counts.items():
            rate[scenarios.index(sc), controllers.index(c)] = k / n
        fig, ax = plt.subplots(figsize=(2.0 + 1.1 * len(controllers), 1.0 + 0.28 * len(scenarios)))
        im = ax.imshow(rate, cmap="RdYlGn", vmin=0, vmax=1, aspect="auto")
        for i in range(len(scenarios)):
            for j in range(len(controllers)):
                if np.isfinite(rate[i, j]):
                    ax.text(j, i, f"{100 * rate[i, j]:.0f}", ha="center", va="center", fontsize=7)
        ax.set_xticks(range(len(controllers)))
        ax.set_xticklabels(controllers, rotation=30, ha="right", fontsize=8)
        ax.set_yticks(range(len(scenarios)))
        ax.set_yticklabels(scenarios, fontsize=7)
        fig.colorbar(im, ax=ax, fraction=0.05, label="success rate")
    else:
        width = 0.8 / len(controllers)
        fig, ax = plt.subplots(figsize=(min(16.0, max(5.0, 0.3 * len(scenarios) * len(controllers) + 2)), 3.8))
        for j, c in enumerate(controllers):
            xs, ys, errs = [], [], [[], []]
            for i, sc in enumerate(scenarios):
                if (sc, c) not in counts:
                    continue
                k, n = counts[sc, c]
                lo, hi = wilson_interval(k, n)
                xs.append(i + (j - (len(controllers) - 1) / 2) * width)
                ys.append(k / n)
                errs[0].append(max(0.0, k / n - lo))
                errs[1].append(max(0.0, hi - k / n))
            ax.bar(xs, ys, width=width * 0.95, yerr=errs, capsize=2, label=c)
        ax.set_xticks(range(len(scenarios)))
        ax.set_xticklabels(scenarios, rotation=30, ha="right", fontsize=8)
        ax.set_ylim(0, 1.05)
        ax.set_ylabel("success rate")
        ax.legend(fontsize=7, ncol=min(4, len(controllers)))
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def _numeric_params(rows: Sequence[dict]) -> list[str]:
    values: dict[str, set] = {}
    for r in rows:
        for k, v in (r.get("params") or {}).items():
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                values.setdefault(k, set()).add(v)
            else:
                values.setdefault(k, set()).add(None)
    return [k for k, vs in values.items() if None not in vs and len(vs) >= 2]


def plot_metric_vs_param(rows: Sequence[dict], param: str, metric: str, path: Path) -> Path | None:
    """Mean ``metric`` (95 % interval) over the successful runs versus ``param``, per controller."""
    import matplotlib
    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    controllers = list(dict.fromkeys(r["controller"] for r in rows))
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    any_points = False
    for c in controllers:
        by_value: dict[float, list[float]] = {}
        for r in rows:
            v = (r.get("params") or {}).get(param)
            m = (r.get("metrics") or {}).get(metric)
            if r["controller"] == c and r["status"] == "reached_goal" and v is not None and m is not None:
                by_value.setdefault(float(v), []).append(float(m))
        if not by_value:
            continue
        xs = sorted(by_value)
        stats = [mean_ci(by_value[x]) for x in xs]
        ax.errorbar(xs, [s[0] for s in stats], yerr=[s[1] or 0.0 for s in stats], marker="o", capsize=3,
                    label=c)
        any_points = True
    if not any_points:
        plt.close(fig)
        return None
    ax.set_xlabel(param)
    ax.set_ylabel(metric.replace("_", " ") + (" [m]" if metric == "path_length" else " [s]" if metric == "time_to_goal" else ""))
    ax.set_title(f"{metric.replace('_', ' ')} vs {param} (successful runs)", fontsize=10)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def write_report(out_dir: str | Path, *, plots: bool = True, quiet: bool = False,
                 dest: str | Path | None = None) -> Path:
    """Summarise a batch directory: print the table, write report.md, summary.csv and plots.

    They go to ``dest`` (default: the batch directory itself), e.g. ``docs/bug_comparison``
    to publish a report without the raw results.
    """
    out = Path(out_dir)
    rows = read_results(out)
    if not rows:
        raise ConfigError(f"no results in {out} (expected {out / 'results.jsonl'})", file=str(out))
    manifest = _load_manifest(out)
    if manifest.get("ids"):   # rows of cells no longer in the experiment (changed, then resumed)
        wanted = set(manifest["ids"])
        stale = [r for r in rows if r["id"] not in wanted]
        rows = [r for r in rows if r["id"] in wanted]
        if stale and not quiet:
            print(f"report: {len(stale)} rows of runs no longer in the experiment are left out")
    group_of = {e["file"]: e.get("group") for e in manifest.get("scenarios", [])}
    rows = [r if r.get("group") or not group_of.get(r.get("scenario_file"))
            else {**r, "group": group_of[r["scenario_file"]]} for r in rows]
    title = manifest.get("name") or out.name
    dest_dir = Path(dest) if dest is not None else out
    if manifest.get("mode") == "tournament":
        return _write_tournament_report(out, rows, manifest, title, dest_dir, plots=plots, quiet=quiet)
    summary = summarize(rows)
    header, table = _table(summary)
    group_summary = summarize(rows, by_group=True)
    gheader, gtable = _table(group_summary, first="group")
    if not quiet:
        if gtable:
            _print_summary(gheader, gtable, f"{title}: per group of scenarios")
        _print_summary(header, table, f"{title}: {len(rows)} runs")
    dest_dir.mkdir(parents=True, exist_ok=True)
    with open(dest_dir / "summary.csv", "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(header)
        writer.writerows(table)
    md_path = dest_dir / "report.md"
    lines = [f"# {title}", ""]
    if manifest.get("description"):
        lines += [manifest["description"].strip(), ""]
    controllers = manifest.get("controllers", {})
    lines += [f"{len(rows)} runs: {len({r['scenario'] for r in rows})} scenarios x "
              f"{len({r['controller'] for r in rows})} controllers"
              + (f" x seeds {_seed_text(manifest.get('seeds', []))}" if manifest.get("seeds") else "") + ".", ""]
    lines += _controllers_md(controllers)
    lines += ["Success = status `reached_goal` (95 % Wilson interval). Path length and time to goal: "
              "mean ± 95 % Student-t half-width over the successful runs; collisions over every completed run.", ""]
    if gtable:
        lines += ["## Per group of scenarios", "", _markdown(gheader, gtable), "", "## Per scenario", ""]
    lines += [_markdown(header, table), ""]
    if plots:
        pictures = []
        traj = plot_trajectories(out, rows, dest_dir / "trajectories.png", manifest)
        if traj:
            pictures.append(("Trajectories", traj))
        succ = plot_success(summary, dest_dir / "success.png")
        if succ:
            pictures.append(("Success rates", succ))
        for param in _numeric_params(rows):
            for metric in ("path_length", "time_to_goal"):
                safe = "".join(ch if ch.isalnum() or ch in "_-" else "_" for ch in param)
                p = plot_metric_vs_param(rows, param, metric, dest_dir / f"{metric}_vs_{safe}.png")
                if p:
                    pictures.append((f"{metric.replace('_', ' ')} vs {param}", p))
        for caption, p in pictures:
            lines += [f"## {caption}", "", f"![{caption}]({p.name})", ""]
    lines += _failures_md(rows)
    md_path.write_text("\n".join(lines))
    if not quiet:
        print(f"report: {md_path}")
    return md_path


def _controllers_md(controllers: dict) -> list[str]:
    if not controllers:
        return []
    return ["Controllers: " + ", ".join(f"**{n}** `{c['class']}`" + (f" {json.dumps(c['params'])}" if c.get("params") else "")
                                        for n, c in controllers.items()) + ".", ""]


def _failures_md(rows: Sequence[dict]) -> list[str]:
    failures = [r for r in rows if r["status"] in FAILED_STATUSES]
    if not failures:
        return []
    return ["## Failed runs", "", _markdown(["run", "status", "error"],
                                            [[r["id"], r["status"], (r.get("error") or "")[:200]] for r in failures]), ""]


# tournaments ----------------------------------------------------------------------------------

def tournament_tables(rows: Sequence[dict]) -> list[tuple[str, tuple[str, ...], list[tuple[str, ...]], int]]:
    """The tournament table (:func:`arena.game.tournament_table`) of each scenario and
    parameter values of a tournament batch: ``(label, header, table, failed matches)``.

    A match that raised, hung or crashed has no winner: it is counted as failed, not played.

    >>> rows = [{"scenario": "sumo", "params": {}, "status": "done", "a": "x", "b": "y",
    ...          "winner": "x", "score_a": 0.0, "score_b": -1.0}]
    >>> label, header, table, failed = tournament_tables(rows)[0]
    >>> label, table[0][:3], failed
    ('sumo', ('x', '1', '1'), 0)
    """
    groups: dict[tuple, list[dict]] = {}
    for row in rows:
        groups.setdefault((row["scenario"], _params_key(row)), []).append(row)
    out = []
    for (scenario, _), members in groups.items():
        params = members[0].get("params") or {}
        label = scenario + (" (" + ", ".join(f"{k}={v}" for k, v in params.items()) + ")" if params else "")
        played = [r for r in members if r["status"] not in FAILED_STATUSES and "winner" in r]
        header, table = tournament_table(played)
        out.append((label, header, table, len(members) - len(played)))
    return out


def _write_tournament_report(out: Path, rows: list[dict], manifest: dict, title: str, dest_dir: Path, *,
                             plots: bool, quiet: bool) -> Path:
    """report.md and summary.csv of a ``mode: tournament`` batch: a table per scenario, the matches."""
    tables = tournament_tables(rows)
    if not quiet:
        for label, header, table, failed in tables:
            _print_summary(header, table, f"{title}: tournament on {label}"
                           + (f" ({failed} failed matches left out)" if failed else ""))
    dest_dir.mkdir(parents=True, exist_ok=True)
    with open(dest_dir / "summary.csv", "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        for i, (label, header, table, _) in enumerate(tables):
            if i == 0:
                writer.writerow(("scenario",) + tuple(header))
            writer.writerows((label,) + tuple(r) for r in table)
    lines = [f"# {title}", ""]
    if manifest.get("description"):
        lines += [manifest["description"].strip(), ""]
    players = {p for r in rows for p in (r.get("a"), r.get("b")) if p}
    n_scenarios = len({r["scenario"] for r in rows})
    lines += [f"{len(rows)} matches: {n_scenarios} scenario{'s' * (n_scenarios != 1)}, every pair of "
              f"{len(players)} controllers, both starting sides"
              + (f", seeds {_seed_text(manifest.get('seeds', []))}" if manifest.get("seeds") else "") + ".", ""]
    lines += _controllers_md(manifest.get("controllers", {}))
    lines += ["Per controller: matches played, wins, draws, losses, win rate (wins / matches) and mean "
              "score of its side; ranked by (wins + draws / 2) / matches.", ""]
    for label, header, table, failed in tables:
        lines += [f"## Tournament: {label}", "", _markdown(header, table), ""]
        if failed:
            lines += [f"{failed} matches failed (see below) and are left out.", ""]
    lines += ["## Matches", "", _markdown(
        ["scenario", "a (first side)", "b", "seed", "sides", "winner", "score a", "score b", "reason"],
        [[r["scenario"], r.get("a", ""), r.get("b", ""), str(r["seed"]),
          f"{r.get('a_side', '?')} / {r.get('b_side', '?')}",
          r["status"] if r["status"] in FAILED_STATUSES else r.get("winner", "?"),
          _fmt(r.get("score_a"), 1), _fmt(r.get("score_b"), 1), str(r.get("reason") or r.get("error") or "")]
         for r in rows]), ""]
    if plots:
        traj = plot_trajectories(out, rows, dest_dir / "trajectories.png", manifest)
        if traj:
            lines += ["## Trajectories", "", "The first side's robot in each match.", "",
                      f"![Trajectories]({traj.name})", ""]
    lines += _failures_md(rows)
    md_path = dest_dir / "report.md"
    md_path.write_text("\n".join(lines))
    if not quiet:
        print(f"report: {md_path}")
    return md_path


def _seed_text(seeds: Sequence[int]) -> str:
    seeds = list(seeds)
    if seeds and seeds == list(range(seeds[0], seeds[0] + len(seeds))) and len(seeds) > 2:
        return f"{seeds[0]}-{seeds[-1]}"
    return ", ".join(str(s) for s in seeds)

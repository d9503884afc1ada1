"""Pictures of a batch: every controller's paths on each world, success rates, a world x
controller map of success, and the distribution of path length and time to goal (a metric
against a swept parameter: :mod:`.scaling`).

One visual language with the live view and the run plots: worlds are drawn by the draw
protocol's :class:`~arena.draw.Scene` on a :class:`~arena.report.canvas.MatplotlibCanvas`,
each controller has its colour from the colour-blind-safe palette
(:func:`arena.draw.series_color`, in the order the controllers first appear), units are on
every axis, legends sit outside the data. Each figure is written as PNG and SVG
(:data:`FIGURE_FORMATS`); the functions return the PNG's path (None: nothing to draw).
matplotlib is imported when a picture is drawn (an optional extra).
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from ..config.scenario import load_scenario
from ..draw import GOAL_MARK, START_MARK, Layers, Scene, contrast_text, series_color
from ..errors import ConfigError
from ..sim import Simulation
from .canvas import MatplotlibCanvas, _pyplot, frame, marker_style, mpl_color, save_figure
from .statistics import wilson_interval

__all__ = ["plot_trajectories", "plot_success", "plot_success_map", "plot_distribution", "scenario_paths",
           "load_manifest", "controller_colors", "FIGURE_FORMATS", "METRIC_LABELS"]

#: what a batch picture shows under the stored trajectories: the world, its zones and objects
WORLD_LAYERS = Layers(goals=False, trails=False, sensors=False, events=False, robots=False, starts=False,
                      labels=False)
#: every figure is written in these formats (PNG for pages, SVG for papers)
FIGURE_FORMATS: tuple[str, ...] = ("png", "svg")
#: axis labels with units of the metrics a batch reports
METRIC_LABELS = {"path_length": "path length [m]", "time_to_goal": "time to goal [s]",
                 "success": "success rate [%]", "collisions": "collisions"}

_GOAL_KEY = re.compile(r"^robots\[(\d+)\]\.(goals?)$")


def load_manifest(out_dir: Path) -> dict:
    path = out_dir / "experiment.json"
    return json.loads(path.read_text()) if path.exists() else {}


def scenario_paths(out_dir: Path, manifest: dict) -> dict[str, Path]:
    """Scenario name -> scenario file, from the batch's experiment.json."""
    paths = {}
    base = Path(manifest["file"]).resolve().parent if manifest.get("file") else Path.cwd()
    for entry in manifest.get("scenarios", []):
        for candidate in (Path(entry["path"]), base / entry["file"]):
            if candidate.is_file():
                paths.setdefault(entry["name"], candidate)
                break
    return paths


def controller_colors(rows: Sequence[dict]) -> dict[str, str]:
    """Controller -> its colour, in the order the controllers first appear in ``rows``."""
    names = list(dict.fromkeys(r["controller"] for r in rows))
    return {name: series_color(i) for i, name in enumerate(names)}


def _value_label(v: Any) -> str:
    if isinstance(v, float) and v.is_integer():
        return f"{v:g}"
    if isinstance(v, (list, tuple, dict)):
        return json.dumps(v, separators=(",", ":"))
    return str(v)


def _finish(fig: Any, path: Path, formats: Sequence[str]) -> Path:
    plt = _pyplot()
    written = save_figure(fig, path, formats=formats)
    plt.close(fig)
    return written[0]


def _figure_grid(n: int, sizes: Sequence[tuple[float, float]]):
    plt = _pyplot()
    cols = min(n, 3)
    nrows = math.ceil(n / cols)
    aspect = max(h / w for w, h in sizes) if sizes else 1.0
    fig, axes = plt.subplots(nrows, cols, figsize=(4.6 * cols, 4.6 * aspect * nrows + 0.8), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:n])


def plot_trajectories(out_dir: Path, rows: Sequence[dict], path: Path, manifest: dict,
                      formats: Sequence[str] = FIGURE_FORMATS) -> Path | None:
    """One panel per world: the stored trajectories of every controller overlaid in its
    colour, the start, and every goal the runs had (a swept ``robots[i].goal`` adds its
    values)."""
    from matplotlib.lines import Line2D
    worlds = scenario_paths(out_dir, manifest)
    names = [n for n in dict.fromkeys(r["scenario"] for r in rows) if n in worlds]
    if not names:
        return None
    colors = controller_colors(rows)
    sims = {}
    for n in names:   # the world only: the scenario's own controllers need not be importable here
        try:
            spec = load_scenario(worlds[n])
            for i in range(len(spec.robots)):
                spec = spec.with_robot(i, controller=None)
            sims[n] = Simulation(spec)
        except ConfigError:
            continue
    names = [n for n in names if n in sims]
    if not names:
        return None
    fig, axes = _figure_grid(len(names), [s.world.size for s in sims.values()])
    for ax, name in zip(axes, names):
        sim = sims[name]
        Scene(sim, WORLD_LAYERS).draw(MatplotlibCanvas(ax))
        frame(ax, sim.world.size, sim.world.origin)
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
            color = mpl_color(colors[row["controller"]])
            if len(traj):
                ax.plot(traj[:, 1], traj[:, 2], "-", color=color, lw=1.0, alpha=0.8, zorder=10)
        _starts_and_goals(ax, sim, [r for r in rows if r["scenario"] == name])
        ax.set_title(name, fontsize=10)
        ax.set_xlabel("x [m]", fontsize=8)
        ax.set_ylabel("y [m]", fontsize=8)
        ax.tick_params(labelsize=7)
    handles = [Line2D([], [], color=mpl_color(c), lw=2, label=n) for n, c in colors.items()]
    handles += [Line2D([], [], label="start", **marker_style(START_MARK.marker, "text", START_MARK.size)),
                Line2D([], [], label="goal", **marker_style(GOAL_MARK.marker, "goal", GOAL_MARK.size))]
    width, height = fig.get_size_inches()
    ncol = max(1, min(8, len(handles), int(width // 1.6)))   # a narrow figure: legend rows, not clipping
    legend_rows = -(-len(handles) // ncol)
    fig.legend(handles=handles, loc="upper center", ncol=ncol, fontsize=9, frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 1 - (0.15 + 0.3 * legend_rows) / height))
    return _finish(fig, path, formats)


def _starts_and_goals(ax: Any, sim: Simulation, rows: Sequence[dict]) -> None:
    """The first robot's start, and every goal of every run (a swept ``goal`` or ``goals``: each
    of its values)."""
    if not sim.robots:
        return
    robot = sim.robots[0]
    ax.plot(robot.start.x, robot.start.y, zorder=11, **marker_style(START_MARK.marker, "text", START_MARK.size))
    index = {r.name: i for i, r in enumerate(sim.robots)}
    goals: dict[tuple[float, float], None] = {}
    for row in rows or [{}]:
        i = index.get(row.get("robot"), 0)
        points = list(sim.robots[i].goals)
        for key, value in (row.get("params") or {}).items():
            m = _GOAL_KEY.match(key)
            if m and int(m.group(1)) == i and value is not None:
                points = [value] if m.group(2) == "goal" else list(value)
        for goal in points:
            goals[(float(goal[0]), float(goal[1]))] = None
    for gx, gy in goals:
        ax.plot(gx, gy, zorder=12, **marker_style(GOAL_MARK.marker, "goal", GOAL_MARK.size))


# success -------------------------------------------------------------------------------------------
def _pooled_success(summary: Sequence[dict]) -> dict[tuple[str, str], list[int]]:
    """(scenario, controller) -> [reached, runs], swept values pooled."""
    counts: dict[tuple[str, str], list[int]] = {}
    for s in summary:
        kn = counts.setdefault((s["scenario"], s["controller"]), [0, 0])
        kn[0] += s["reached"]
        kn[1] += s["runs"]
    return counts


def _dodge(j: int, m: int, width: float = 0.8) -> float:
    """Offset of the j-th of m series around a category's position."""
    return (j - (m - 1) / 2) * width / max(m, 1)


def _category_figure(plt: Any, labels: Sequence[str], m: int) -> tuple[Any, Any]:
    """A figure of categories top to bottom on the y axis, tall enough for ``m`` dodged series
    per category, alternate rows shaded (long lists stay legible)."""
    n = len(labels)
    fig, ax = plt.subplots(figsize=(6.4, min(40.0, max(2.6, 1.3 + n * (0.16 + 0.07 * m)))))
    ax.set_yticks(range(n))
    ax.set_yticklabels(labels, fontsize=8 if n <= 30 else 7)
    ax.set_ylim(n - 0.5, -0.5)
    for i in range(0, n, 2):
        ax.axhspan(i - 0.5, i + 0.5, color=(0, 0, 0, 0.035), lw=0, zorder=0)
    return fig, ax


def _series_legend(ax: Any, handles: Sequence[Any], title: str | None = None) -> None:
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize=8,
              frameon=False, title=title, title_fontsize=8)


def plot_success(summary: Sequence[dict], path: Path, formats: Sequence[str] = FIGURE_FORMATS) -> Path | None:
    """Success rate [%] per scenario (rows) and controller (a dot each, its colour) with the
    95 % Wilson interval as whiskers; swept values pooled. A dot whose seeds all repeated one
    run (``identical``) has no whiskers: an interval over copies of a run describes nothing."""
    if not summary:
        return None
    plt = _pyplot()
    from matplotlib.lines import Line2D
    counts = _pooled_success(summary)
    repeated = {key for key in counts
                if all(s.get("identical") for s in summary if (s["scenario"], s["controller"]) == key)}
    scenarios = list(dict.fromkeys(k[0] for k in counts))
    colors = controller_colors(summary)
    m = len(colors)
    fig, ax = _category_figure(plt, scenarios, m)
    for j, (c, color) in enumerate(colors.items()):
        ys, xs, lo, hi = [], [], [], []
        for i, sc in enumerate(scenarios):
            if (sc, c) not in counts:
                continue
            k, n = counts[sc, c]
            a, b = (k / n, k / n) if (sc, c) in repeated else wilson_interval(k, n)
            ys.append(i + _dodge(j, m))
            xs.append(100.0 * k / n)
            lo.append(100.0 * (k / n - a))
            hi.append(100.0 * (b - k / n))
        ax.errorbar(xs, ys, xerr=[lo, hi], fmt="o", color=mpl_color(color), ms=4.5, mec=mpl_color("robot_edge"),
                    mew=0.4, elinewidth=1.2, capsize=2, zorder=3, label=c)
    ax.set_xlim(-3, 103)
    ax.set_xlabel("success rate [%] (95 % Wilson interval)")
    ax.set_title("Success rate per scenario and controller", fontsize=10)
    ax.grid(axis="x", alpha=0.3)
    runs = sorted({n for _, n in counts.values()})
    title = f"controller ({'/'.join(map(str, runs))} runs per dot)" if len(runs) <= 3 else "controller"
    if repeated:   # say why some dots have no whiskers
        title += "\nno whiskers: " + ("every" if len(repeated) == len(counts) else "a") + " dot's seeds\nrepeated one run"
    _series_legend(ax, [Line2D([], [], ls="", marker="o", color=mpl_color(c), label=n) for n, c in colors.items()],
                   title=title)
    return _finish(fig, path, formats)


def plot_success_map(summary: Sequence[dict], path: Path, formats: Sequence[str] = FIGURE_FORMATS) -> Path | None:
    """A scenario x controller map of the success rate [%], each cell's number in black or
    white by the cell's luminance (a colour-blind-safe map, cividis)."""
    counts = _pooled_success(summary)
    scenarios = list(dict.fromkeys(k[0] for k in counts))
    controllers = list(dict.fromkeys(k[1] for k in counts))
    if len(scenarios) < 2 or len(controllers) < 2:
        return None
    plt = _pyplot()
    rate = np.full((len(scenarios), len(controllers)), np.nan)
    for (sc, c), (k, n) in counts.items():
        rate[scenarios.index(sc), controllers.index(c)] = 100.0 * k / n
    fig, ax = plt.subplots(figsize=(2.2 + 0.95 * len(controllers), 1.4 + 0.3 * len(scenarios)))
    cmap = plt.get_cmap("cividis")
    im = ax.imshow(rate, cmap=cmap, vmin=0, vmax=100, aspect="auto")
    size = 8 if len(controllers) <= 8 else 7
    for i in range(len(scenarios)):
        for j in range(len(controllers)):
            if np.isfinite(rate[i, j]):
                ax.text(j, i, f"{rate[i, j]:.0f}", ha="center", va="center", fontsize=size,
                        color=contrast_text(cmap(rate[i, j] / 100.0)))
    ax.set_xticks(range(len(controllers)))
    ax.set_xticklabels(controllers, rotation=30, ha="right", fontsize=8)
    ax.set_yticks(range(len(scenarios)))
    ax.set_yticklabels(scenarios, fontsize=8 if len(scenarios) <= 30 else 7)
    ax.set_title("Success rate [%]", fontsize=10)
    fig.colorbar(im, ax=ax, fraction=0.05, pad=0.02, label="success rate [%]")
    return _finish(fig, path, formats)


# distributions --------------------------------------------------------------------------------------
def _metric_values(rows: Sequence[dict], metric: str) -> dict[tuple[str, str], list[float]]:
    """(scenario, controller) -> the metric of its successful runs."""
    out: dict[tuple[str, str], list[float]] = {}
    for r in rows:
        key = (r["scenario"], r["controller"])
        out.setdefault(key, [])
        v = (r.get("metrics") or {}).get(metric)
        if r["status"] == "reached_goal" and v is not None and math.isfinite(float(v)):
            out[key].append(float(v))
    return out


def plot_distribution(rows: Sequence[dict], metric: str, path: Path,
                      formats: Sequence[str] = FIGURE_FORMATS) -> Path | None:
    """``metric`` of the successful runs per scenario (rows) and controller: a box (quartiles,
    whiskers to 1.5 IQR) over every run as a dot, in the controller's colour."""
    values = _metric_values(rows, metric)
    if not any(values.values()):
        return None
    plt = _pyplot()
    from matplotlib.lines import Line2D
    scenarios = list(dict.fromkeys(k[0] for k in values))
    colors = controller_colors(rows)
    m = len(colors)
    fig, ax = _category_figure(plt, scenarios, m)
    rng = np.random.default_rng(0)   # the dots' jitter: the same picture every time
    width = 0.8 / max(m, 1)
    for j, (c, color) in enumerate(colors.items()):
        data, pos = [], []
        for i, sc in enumerate(scenarios):
            vals = values.get((sc, c)) or []
            if vals:
                data.append(vals)
                pos.append(i + _dodge(j, m))
        if not data:
            continue
        rgba = mpl_color(color)
        ax.boxplot(data, positions=pos, widths=width * 0.85, manage_ticks=False, showfliers=False, **_horizontal(),
                   patch_artist=True, zorder=2,
                   boxprops={"facecolor": (*rgba[:3], 0.25), "edgecolor": rgba, "linewidth": 1.0},
                   medianprops={"color": rgba, "linewidth": 1.6}, whiskerprops={"color": rgba},
                   capprops={"color": rgba})
        for vals, y in zip(data, pos):
            jitter = rng.uniform(-0.3, 0.3, len(vals)) * width
            ax.plot(vals, y + jitter, "o", color=rgba, ms=2.6, mec="none", alpha=0.9, zorder=3)
    label = METRIC_LABELS.get(metric, metric.replace("_", " "))
    ax.set_xlabel(label)
    name = label.split(" [")[0]
    ax.set_title(f"{name[0].upper() + name[1:]} of the successful runs", fontsize=10)
    ax.grid(axis="x", alpha=0.3)
    _series_legend(ax, [Line2D([], [], lw=6, color=(*mpl_color(c)[:3], 0.5), label=n) for n, c in colors.items()],
                   title="controller (box: quartiles, dots: runs)")
    return _finish(fig, path, formats)


def _horizontal() -> dict[str, Any]:
    import matplotlib
    major, minor = (int(v) for v in matplotlib.__version__.split(".")[:2])
    return {"orientation": "horizontal"} if (major, minor) >= (3, 10) else {"vert": False}

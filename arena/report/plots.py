"""Pictures of runs and of batches: a run's world and trajectories, every controller's paths
on each world of a batch, success rates, and a metric against a swept parameter.

Worlds and robots are drawn by the draw protocol's :class:`~arena.draw.Scene` on a
:class:`~arena.report.canvas.MatplotlibCanvas`: the same picture and event markers as the
live view. matplotlib is imported when a picture is drawn (an optional extra).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Sequence

import numpy as np

from ..config.scenario import load_scenario
from ..draw import EVENT_STYLES, Layers, Scene, resolve_color, robot_color
from ..errors import ConfigError
from ..recording import RunResult
from ..sim import Simulation
from .canvas import MatplotlibCanvas, _pyplot, figure, frame
from .statistics import mean_ci, wilson_interval

__all__ = ["plot_trajectories", "plot_success", "plot_metric_vs_param", "numeric_params",
           "scenario_paths", "load_manifest"]

#: what a batch picture shows under the stored trajectories: the world, its zones and objects
WORLD_LAYERS = Layers(goals=False, trails=False, sensors=False, events=False, robots=False, starts=False)


def _rgb(color: str) -> tuple[float, ...]:
    return tuple(c / 255.0 for c in resolve_color(color))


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



def _figure_grid(n: int, sizes: Sequence[tuple[float, float]]):
    plt = _pyplot()
    cols = min(n, 3)
    nrows = math.ceil(n / cols)
    aspect = max(h / w for w, h in sizes) if sizes else 1.0
    fig, axes = plt.subplots(nrows, cols, figsize=(4.6 * cols, 4.6 * aspect * nrows + 0.8), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:n])


def plot_trajectories(out_dir: Path, rows: Sequence[dict], path: Path, manifest: dict) -> Path | None:
    """One panel per world: the stored trajectories of every controller overlaid."""
    plt = _pyplot()
    from matplotlib.lines import Line2D
    worlds = scenario_paths(out_dir, manifest)
    names = [n for n in dict.fromkeys(r["scenario"] for r in rows) if n in worlds]
    if not names:
        return None
    controllers = list(dict.fromkeys(r["controller"] for r in rows))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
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
        frame(ax, sim.world.size)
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
                ax.plot(traj[:, 1], traj[:, 2], "-", color=color, lw=1.0, alpha=0.75, zorder=10)
        if sim.robots:
            robot = sim.robots[0]
            ax.plot(robot.start.x, robot.start.y, "o", color="black", ms=5, zorder=11)
            if robot.goal is not None:
                ax.plot(*robot.goal, "*", color="gold", ms=13, mec="black", mew=0.6, zorder=11)
        ax.set_title(name, fontsize=10)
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
    plt = _pyplot()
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


def numeric_params(rows: Sequence[dict]) -> list[str]:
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
    plt = _pyplot()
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

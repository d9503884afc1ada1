"""The picture of one run: the world, each robot's track, start, goal and final pose, the
controllers' events, planned paths and collisions, and a reference curve with the deviation.

:func:`plot_run` draws into a matplotlib ``Axes`` (a new figure, or one of yours: a panel of
a paper's figure); :func:`save_run_plot` writes PNG, SVG or PDF. The world and robots come
from the draw protocol's :class:`~arena.draw.Scene` (the live view's picture), tracks and
events from the :class:`~arena.RunResult`, in the same colours and markers.

>>> import arena
>>> sim = arena.load_text('''
... world: {size: [4, 3]}
... robots:
...   - {name: r1, pose: [0.5, 1.5, 0], goal: [3.5, 1.5], model: {shape: {type: circle, radius: 0.2},
...      drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.15},
...      sensors: [{name: pose, type: pose}]}, controller: {class: "controllers.goto_pid:GotoPID"}}
... ''')
>>> ax = plot_run(sim.run(max_time=20), sim=sim)
>>> ax.get_xlabel(), [t.get_text() for t in ax.get_legend().get_texts()][:2]
('x [m]', ['r1 (reached_goal)', 'start'])
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ..draw import GOAL_MARK, START_MARK, Layers, Scene, draw_path, event_mark, robot_color, series_color
from ..recording import RunResult
from ..sim import Simulation
from .canvas import MatplotlibCanvas, _pyplot, figure, frame, marker_style, mpl_color, save_figure
from .reference import Deviation, Reference

__all__ = ["plot_run", "save_run_plot", "store_deviation", "RUN_LAYERS"]

#: what the scene draws under a run's tracks: the world, zones, objects, final poses (goals
#: are drawn here, above the tracks)
#: (robots are named in the legend, by colour: a name over a robot that reached its goal
#: would sit on the goal)
RUN_LAYERS = Layers(trails=False, sensors=False, events=False, starts=False, labels=False, goals=False)

#: event kinds a run plot leaves out of its markers (they are not places a controller chose)
_NOT_PLACES = frozenset({"finished", "zone_enter", "zone_exit", "controller_error"})


def _colors(result: RunResult, sim: Simulation | None) -> dict[str, str]:
    if sim is not None:
        return {r.name: robot_color(r) for r in sim.robots}
    return {name: series_color(i) for i, name in enumerate(result.robots)}


def plot_run(result: RunResult | Simulation, ax: Any = None, *, sim: Simulation | None = None,
             reference: Reference | None = None, reference_robot: str | None = None,
             title: str | None = None, legend: str = "outside") -> Any:
    """Draw a run into ``ax`` (default: a new figure sized for the world) and return ``ax``.

    Args:
        result: the run's :class:`~arena.RunResult`, or its finished :class:`~arena.Simulation`.
        ax: the matplotlib Axes to draw in.
        sim: the simulation the result came from: its world, zones, movable objects and the
            robots' final poses are drawn (without it: only tracks, starts, goals and events).
        reference: a curve to overlay; its deviation from ``reference_robot`` (default: the
            first robot) is shown in the legend and stored in ``result.reference``.
        title: default: scenario, seed and simulated time.
        legend: ``"outside"`` (right of the axes), ``"best"`` (inside, where it hides least)
            or ``"none"``.
    """
    if isinstance(result, Simulation):
        sim, result = result, result.result()
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Patch
    world_size = sim.world.size if sim is not None else _extent(result)
    origin = sim.world.origin if sim is not None else (0.0, 0.0)
    if ax is None:
        _, ax = figure(world_size, origin=origin)
    colors = _colors(result, sim)
    handles: list[Any] = []
    if sim is not None:
        Scene(sim, RUN_LAYERS).draw(MatplotlibCanvas(ax))
        handles += _world_handles(sim, Patch)
    frame(ax, world_size, origin)
    z = 50.0   # tracks and marks above the scene's patches
    robot_handles = []
    for name, robot in result.robots.items():
        traj = robot.trajectory
        color = mpl_color(colors[name])
        if len(traj):
            ax.plot(traj[:, 1], traj[:, 2], "-", color=color, lw=1.6, zorder=z, solid_capstyle="round")
            ax.plot(traj[0, 1], traj[0, 2], zorder=z + 2, **marker_style(START_MARK.marker, colors[name],
                                                                           START_MARK.size))
        robot_handles.append(Line2D([], [], color=color, lw=2, label=f"{name} ({robot.status})"))
    first = next(iter(colors.values()), "text")
    handles = robot_handles + [Line2D([], [], label="start", **marker_style(START_MARK.marker, first,
                                                                               START_MARK.size))] + handles
    goals = _goals(result, sim)
    for name, points in goals.items():
        color = colors.get(name, "goal")
        for k, (gx, gy) in enumerate(points):
            if sim is not None:   # the goal tolerance, as in the view
                ax.add_patch(Circle((gx, gy), sim.goal_tolerance, fc="none", ec=mpl_color(color), lw=1.2,
                                    zorder=z - 1))
            ax.plot(gx, gy, zorder=z + 9, **marker_style(GOAL_MARK.marker, color, GOAL_MARK.size))
            # whose goal, and which in order: beside the star, never on it
            label = " ".join(([name] if len(goals) > 1 else []) + ([str(k + 1)] if len(points) > 1 else []))
            if label:
                ax.annotate(label, (gx, gy), xytext=(8, 6), textcoords="offset points", ha="left", va="bottom",
                            fontsize=8, color=mpl_color("text"), zorder=z + 4,
                            bbox={"boxstyle": "round,pad=0.15", "fc": (1, 1, 1, 0.75), "ec": "none"})
    if sim is not None:   # zone names under their zones (the scene leaves labels to the legend)
        for zone in sim.world.zones:
            c = zone.geometry.centroid
            ax.annotate(zone.name, (c.x, zone.geometry.bounds[1]), xytext=(0, -3), textcoords="offset points",
                        ha="center", va="top", fontsize=8, color=mpl_color("zone_edge"), zorder=z + 4)
    if goals:
        several = any(len(points) > 1 for points in goals.values())
        label = "goal" if len(goals) == 1 else "goal (robot's colour)"
        handles.append(Line2D([], [], label=label + (", in order" if several else ""),
                              **marker_style(GOAL_MARK.marker, colors[next(iter(goals))], GOAL_MARK.size)))
    handles += _draw_events(ax, result, colors, z + 5)
    if reference is not None:
        handles.append(_draw_reference(ax, result, reference, reference_robot, z + 1))
    ax.set_title(title or f"{result.scenario}  (seed {result.seed}, t = {result.sim_time:.1f} s)", fontsize=10)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if legend == "outside":
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize=8,
                  frameon=False)
    elif legend == "best":
        ax.legend(handles=handles, loc="best", fontsize=7, framealpha=0.85)
    return ax


def save_run_plot(sim: Simulation, result: RunResult, path: str | Path, *, reference: Reference | None = None,
                  reference_robot: str | None = None, title: str | None = None, dpi: int = 150) -> Path:
    """Write :func:`plot_run`'s picture to ``path`` (``.png``, ``.svg`` or ``.pdf``)."""
    plt = _pyplot()
    fig, ax = figure(sim.world.size, inches=6.5, origin=sim.world.origin)
    plot_run(result, ax, sim=sim, reference=reference, reference_robot=reference_robot, title=title)
    path = save_figure(fig, Path(path), formats=None, dpi=dpi)[0]
    plt.close(fig)
    return path


def _extent(result: RunResult) -> tuple[float, float]:
    """The world size a picture without a simulation shows: the tracks' extent from 0."""
    pts = [r.trajectory[:, 1:3] for r in result.robots.values() if len(r.trajectory)]
    if not pts:
        return (1.0, 1.0)
    hi = np.max(np.vstack(pts), axis=0)
    return (float(max(hi[0], 1.0)) * 1.05, float(max(hi[1], 1.0)) * 1.05)


def _goals(result: RunResult, sim: Simulation | None) -> dict[str, list[tuple[float, float]]]:
    """Every robot's goals in the order they are reached: from the simulation, else the
    result's (a result keeps them when a robot has several)."""
    goals: dict[str, list[tuple[float, float]]] = {}
    for name, robot in result.robots.items():
        points = [tuple(g) for g, _ in robot.goals]
        if sim is not None and name in sim.robot_by_name:
            r = sim.robot_by_name[name]
            points = [tuple(g) for g in r.goals]
            if r.goal is not None and tuple(r.goal) not in points:   # a goal set by hand
                points = [tuple(r.goal)]
        if points:
            goals[name] = [(float(x), float(y)) for x, y in points]
    return goals


def _world_handles(sim: Simulation, Patch: Any) -> list[Any]:
    """Legend entries of what the world shows: obstacles, movable objects, zones."""
    world = sim.world
    handles = []
    if world.static_shapes or world.bitmap is not None:
        handles.append(Patch(fc=mpl_color("obstacle"), ec=mpl_color("obstacle_edge"), label="obstacle"))
    moving = {id(m) for m in getattr(world, "moving", ())}
    if any(id(m) not in moving for m in world.movables):
        handles.append(Patch(fc=mpl_color("movable"), ec=mpl_color("movable_edge"), label="movable object"))
    if moving:
        handles.append(Patch(fc=mpl_color("moving"), ec=mpl_color("moving_edge"), label="moving obstacle (at the end)"))
    if world.zones:
        names = ", ".join(z.name for z in world.zones[:3]) + (", ..." if len(world.zones) > 3 else "")
        handles.append(Patch(fc=mpl_color("zone"), ec=mpl_color("zone_edge"), label=f"zone ({names})"))
    return handles


class _Collect:
    """A canvas stand-in for :func:`arena.draw.draw_path` that draws on ``ax`` at ``z``."""

    def __init__(self, ax: Any, z: float) -> None:
        self.ax, self.z = ax, z

    def polyline(self, points, *, color, width=1, closed=False, dashed=False):
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        self.ax.plot(pts[:, 0], pts[:, 1], "--" if dashed else "-", color=mpl_color(color), lw=1.1 * width * 0.75 + 0.4,
                     zorder=self.z)

    def marker(self, x, y, kind, *, color, size=6):
        self.ax.plot([x], [y], zorder=self.z + 0.5, **marker_style(kind, color, size))


def _draw_events(ax: Any, result: RunResult, colors: dict[str, str], z: float) -> list[Any]:
    """Every event with ``x, y`` as its kind's marker (decision points on top), the newest
    ``points`` event per robot and kind as a dashed line; legend entries for the kinds shown."""
    from matplotlib.lines import Line2D
    marks: dict[str, list[tuple[float, float]]] = {}
    lines: dict[tuple[str, str], np.ndarray] = {}
    for ev in result.events:
        kind = str(ev.get("type", ""))
        if "points" in ev:
            lines[(str(ev.get("robot")), kind)] = np.asarray(ev["points"], dtype=float).reshape(-1, 2)
        elif "x" in ev and "y" in ev and kind not in _NOT_PLACES and event_mark(kind).marker:
            marks.setdefault(kind, []).append((float(ev["x"]), float(ev["y"])))
    handles = []
    canvas = _Collect(ax, z)
    line_kinds: dict[str, str] = {}
    for (robot, kind), pts in lines.items():
        if len(pts) >= 2:
            draw_path(canvas, pts, kind, colors.get(robot))   # type: ignore[arg-type]
            line_kinds.setdefault(kind, colors.get(robot) or event_mark(kind).color)
    for kind, color in line_kinds.items():
        mark = event_mark(kind)
        handles.append(Line2D([], [], ls="--", color=mpl_color(color if kind == "path" else mark.color), lw=1.4,
                              label=mark.label))
    order = sorted(marks, key=lambda k: event_mark(k).top)   # decisions drawn last, on top
    for kind in order:
        mark = event_mark(kind)
        pts = np.asarray(marks[kind])
        style = marker_style(mark.marker, mark.color, mark.size)
        ax.plot(pts[:, 0], pts[:, 1], zorder=z + 2 + mark.top, **style)
        count = f" ({len(pts)})" if kind == "collision" else ""
        handles.append(Line2D([], [], label=mark.label + count, **style))
    return handles


def _draw_reference(ax: Any, result: RunResult, reference: Reference, robot: str | None, z: float) -> Any:
    from matplotlib.lines import Line2D
    pts = reference.points
    ax.plot(pts[:, 0], pts[:, 1], ls=(0, (1.5, 1.5)), color=mpl_color("text"), lw=1.2, zorder=z)
    name = robot or next(iter(result.robots))
    deviation = reference.deviation(result.robots[name].trajectory)
    store_deviation(result, name, reference, deviation)
    return Line2D([], [], ls=(0, (1.5, 1.5)), color=mpl_color("text"), lw=1.2,
                  label=f"reference ({name}: max {deviation.max:.3f} m,\n mean {deviation.mean:.3f} m)")


def store_deviation(result: RunResult, robot: str, reference: Reference, deviation: Deviation) -> None:
    """Keep a robot's deviation from a reference in ``result.reference`` (written by ``to_json``)."""
    result.reference[robot] = {"file": Path(reference.name).name, **deviation.to_dict()}

"""Figures, golden-image free: each kind is drawn on a small run or on generated rows and its
matplotlib artists are checked (labels, legend texts, lines and markers, title), plus the
reference deviation against closed forms, and every PNG non-blank beside its SVG."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import arena
from arena.draw import EVENT_STYLES, GOAL_MARK, ROBOT_COLORS, resolve_color, robot_color, series_color
from arena.errors import ConfigError
from arena.report import Reference, load_reference, plot_run, summarize
from arena.report.canvas import MPL_MARKERS, mpl_color
from arena.report.plots import plot_distribution, plot_success, plot_success_map
from arena.report.scaling import plot_metric_vs_param, swept_params

plt = pytest.importorskip("matplotlib.pyplot")

MODEL = ("{shape: {type: circle, radius: 0.2}, mass: 1.0, sensors: [{name: pose, type: pose}], "
         "drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.15, max_wheel_speed: 20}}")


def straight_run(v: float = 0.5, max_time: float = 4.0, wall: bool = True):
    """r1 drives east from (0.5, 1.5) at ``v`` (into a wall at x = 2.5 when ``wall``); a zone,
    a movable box and r1's goal at (3.5, 1.5)."""
    obstacles = "[{type: rect, center: [2.7, 1.5], size: [0.4, 2.0]}, " if wall else "["
    obstacles += "{type: rect, center: [1.0, 0.4], size: [0.3, 0.3], movable: true}]"
    sim = arena.load_text(f"""
name: straight
max_time: {max_time}
world:
  size: [4, 3]
  obstacles: {obstacles}
  zones: [{{name: home, type: circle, center: [3.5, 1.5], radius: 0.3}}]
robots:
  - name: r1
    pose: [0.5, 1.5, 0]
    goal: [3.5, 1.5]
    model: {MODEL}
    controller: {{class: "controllers.basic_motion:Constant", params: {{v: {v}}}}}
""")
    return sim, sim.run()


def legend_texts(ax) -> list[str]:
    return [t.get_text() for t in ax.get_legend().get_texts()]


def _non_blank_png(path) -> None:
    from PIL import Image
    with Image.open(path) as im:
        a = np.asarray(im.convert("RGB")).reshape(-1, 3)
    assert len(np.unique(a, axis=0)) > 20, path        # a picture, not a blank page
    svg = path.with_suffix(".svg")
    assert svg.exists() and "<svg" in svg.read_text()[:500]


# run plots ------------------------------------------------------------------------------------------
def test_run_plot_labels_legend_and_marks():
    sim, result = straight_run()
    sim.emit("hit_point", robot="r1", x=2.3, y=1.5)
    sim.emit("path", robot="r1", points=[[0.5, 1.5], [2.0, 2.5], [3.5, 1.5]])
    result = sim.result()
    collisions = [e for e in result.events if e["type"] == "collision"]
    assert collisions, "the run should hit the wall"
    ax = plot_run(result, sim=sim)
    texts = legend_texts(ax)
    assert ax.get_xlabel() == "x [m]" and ax.get_ylabel() == "y [m]"
    assert ax.get_title().startswith("straight")
    for expected in ("r1 (timeout)", "start", "obstacle", "movable object", "zone (home)", "goal", "hit point",
                     "planned path", f"collision ({len(collisions)})"):
        assert expected in texts, (expected, texts)
    # the track: a line through the recorded poses in the robot's colour
    traj = result.robots["r1"].trajectory
    tracks = [ln for ln in ax.lines if len(ln.get_xdata()) == len(traj)]
    assert tracks and tracks[0].get_color() == pytest.approx(mpl_color(robot_color(sim.robots[0])))
    # each event kind with the view's marker and colour
    for kind, (x, y) in (("hit_point", (2.3, 1.5)), ("collision", (collisions[0]["x"], collisions[0]["y"]))):
        mark = EVENT_STYLES[kind]
        found = [ln for ln in ax.lines if ln.get_marker() == MPL_MARKERS[mark.marker]
                 and (x, y) in zip(ln.get_xdata(), ln.get_ydata())]
        assert found and found[0].get_color() == pytest.approx(mpl_color(mark.color)), kind
    goal = [ln for ln in ax.lines if ln.get_marker() == MPL_MARKERS[GOAL_MARK.marker]]
    assert [(ln.get_xdata()[0], ln.get_ydata()[0]) for ln in goal] == [(3.5, 1.5)]
    dashed = [ln for ln in ax.lines if ln.get_linestyle() == "--" and len(ln.get_xdata()) == 3]
    assert len(dashed) == 1                      # the planned path
    plt.close("all")


def test_run_plot_legend_stays_clear_of_the_data_and_labels_clear_of_the_goal():
    sim, result = straight_run()
    ax = plot_run(result, sim=sim)
    fig = ax.figure
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    legend = ax.get_legend().get_window_extent(renderer)
    assert legend.x0 >= ax.get_window_extent(renderer).x1          # outside, right of the axes
    star = ax.transData.transform((3.5, 1.5))
    labels = [t for t in ax.texts if t.get_text() == "home"]
    assert labels
    box = labels[0].get_window_extent(renderer)
    assert not box.contains(*star) and box.y1 < star[1]             # the zone's name sits under it
    plt.close(fig)


def test_run_plot_draws_every_goal_in_order_and_names_moving_obstacles():
    """A robot with three goals reaches two of them: three stars numbered 1-3 beside them,
    also without the simulation (the result keeps the goals); a moving obstacle in the legend
    apart from a pushable object."""
    sim = arena.load_text(f"""
name: goals
max_time: 6
world:
  size: [5, 3]
  obstacles:
    - {{type: rect, center: [1.0, 0.4], size: [0.3, 0.3], movable: true}}
    - {{type: circle, center: [4.5, 2.6], radius: 0.2, behavior: {{type: waypoints, points: [[1, 2.6]], speed: 0.3}}}}
robots:
  - name: r1
    pose: [0.5, 1.5, 0]
    goals: [[1.5, 1.5], [2.5, 1.5], [4.5, 0.5]]
    model: {MODEL}
    controller: {{class: "controllers.basic_motion:Constant", params: {{v: 0.5}}}}
""")
    result = sim.run()
    assert [t is not None for _, t in result.robots["r1"].goals] == [True, True, False]
    for ax in (plot_run(result, sim=sim), plot_run(result)):
        stars = [(ln.get_xdata()[0], ln.get_ydata()[0]) for ln in ax.lines
                 if ln.get_marker() == MPL_MARKERS[GOAL_MARK.marker]]
        assert stars == [(1.5, 1.5), (2.5, 1.5), (4.5, 0.5)]
        numbers = {t.get_text(): t.xy for t in ax.texts if t.get_text() in ("1", "2", "3")}
        assert numbers == {"1": (1.5, 1.5), "2": (2.5, 1.5), "3": (4.5, 0.5)}
        assert "goal, in order" in legend_texts(ax)
    texts = legend_texts(plot_run(result, sim=sim))
    assert "movable object" in texts and "moving obstacle (at the end)" in texts
    plt.close("all")


def test_run_plot_draws_into_a_given_axes_and_without_a_simulation():
    sim, result = straight_run(wall=False)
    fig, (left, right) = plt.subplots(1, 2)
    assert plot_run(result, right, sim=sim, legend="best") is right
    assert not left.lines and right.lines
    ax = plot_run(result)            # no simulation: tracks and marks only, in the palette's colours
    assert ax.get_xlabel() == "x [m]" and legend_texts(ax)[0] == "r1 (timeout)"
    assert ax.lines[0].get_color() == pytest.approx(mpl_color(series_color(0)))
    plt.close("all")


def test_reference_deviation_closed_forms_and_stored_in_the_result(tmp_path):
    """A straight run along y = 1.5 against the line y = 1.7: 0.2 m everywhere (path mode);
    against the run's own poses shifted by (0.3, 0.4) in time: 0.5 m everywhere (time mode)."""
    sim, result = straight_run(wall=False)
    traj = result.robots["r1"].trajectory
    assert np.allclose(traj[:, 2], 1.5, atol=1e-6)
    path_csv = tmp_path / "line.csv"
    path_csv.write_text("x,y\n0,1.7\n4,1.7\n")
    ref = load_reference(path_csv)
    d = ref.deviation(traj)
    assert d.mode == "path" and d.max == pytest.approx(0.2, abs=1e-6) and d.mean == pytest.approx(0.2, abs=1e-6)
    timed = tmp_path / "timed.csv"
    timed.write_text("# t, x, y\n" + "\n".join(f"{t!r},{x + 0.3!r},{y + 0.4!r}" for t, x, y in traj[:, :3].tolist()))
    d = load_reference(timed).deviation(traj)
    assert d.mode == "time" and d.n == len(traj)
    assert d.max == pytest.approx(0.5, abs=1e-9) and d.mean == pytest.approx(0.5, abs=1e-9)
    ax = plot_run(result, sim=sim, reference=ref)
    assert any(t.startswith("reference (r1: max 0.200 m") for t in legend_texts(ax))
    assert result.reference["r1"]["max_deviation"] == pytest.approx(0.2, abs=1e-6)
    out = tmp_path / "r.json"
    result.to_json(out, trajectories=False)
    assert json.loads(out.read_text())["reference"]["r1"]["mode"] == "path"
    plt.close("all")


@settings(max_examples=25, deadline=None)
@given(st.floats(-5, 5), st.floats(-5, 5), st.floats(0.01, 3.0))
def test_reference_offset_line_deviation_is_the_offset(x0, y0, offset):
    """Any straight track against a parallel reference line: the deviation is the offset."""
    xs = np.linspace(x0, x0 + 2.0, 40)
    track = np.column_stack((np.arange(40) * 0.1, xs, np.full(40, y0), np.zeros(40)))
    d = Reference(np.array([[x0 - 1.0, y0 + offset], [x0 + 3.0, y0 + offset]])).deviation(track)
    assert d.max == pytest.approx(offset, rel=1e-9, abs=1e-9) and d.mean == pytest.approx(offset, rel=1e-9, abs=1e-9)


@pytest.mark.parametrize("text, match", [
    ("x,y\n1,2,3\n", "expected 2 columns"),
    ("t,x,y\n0,1,1\n0,2,2\n", "increasing times"),
    ("x,y\n1,abc\n", "expected numbers"),
    ("# nothing\n", "at least one row"),
])
def test_bad_reference_files_are_config_errors(tmp_path, text, match):
    path = tmp_path / "ref.csv"
    path.write_text(text)
    with pytest.raises(ConfigError, match=match):
        load_reference(path)


def test_cli_run_plot_with_reference_prints_and_stores_the_deviation(tmp_path, capsys):
    from arena import cli
    scenario = tmp_path / "s.yaml"
    scenario.write_text(f"""
max_time: 2
world: {{size: [4, 3]}}
robots:
  - name: r1
    pose: [0.5, 1.5, 0]
    model: {MODEL}
    controller: {{class: "controllers.basic_motion:Constant", params: {{v: 0.5}}}}
""")
    ref = tmp_path / "line.csv"
    ref.write_text("0,1.6\n4,1.6\n")
    for suffix in ("png", "svg", "pdf"):
        out = tmp_path / f"p.{suffix}"
        assert cli.main(["run", str(scenario), "--plot", str(out), "--reference", str(ref),
                         "--out", str(tmp_path / "r.json")]) == 0
        assert out.stat().st_size > 2000
    printed = capsys.readouterr().out
    assert "reference line.csv: r1 deviates at most 0.1000 m, 0.1000 m on average" in printed
    assert json.loads((tmp_path / "r.json").read_text())["reference"]["r1"]["max_deviation"] == pytest.approx(0.1)
    assert cli.main(["run", str(scenario), "--reference", f"r9={ref}"]) == 2


# batch figures ----------------------------------------------------------------------------------------
def rows_for(controllers: dict[str, tuple[float, float]], scenarios=("w1", "w2"), seeds=range(4),
             param: str | None = None, values=(None,)) -> list[dict]:
    """Rows of a batch: controller -> (success probability by seed order, base path length)."""
    rows = []
    for sc in scenarios:
        for c, (p, base) in controllers.items():
            for v in values:
                for s in seeds:
                    ok = s < round(p * len(seeds))
                    params = {param: v} if param else {}
                    length = base + (v if isinstance(v, (int, float)) else 0.0) + 0.1 * s
                    rows.append({"id": f"{sc}-{c}-{v}-{s}", "scenario": sc, "controller": c, "seed": s,
                                 "params": params, "status": "reached_goal" if ok else "timeout",
                                 "metrics": {"path_length": length, "time_to_goal": 2 * length if ok else None,
                                             "collisions": 0}})
    return rows


def test_success_dots_with_wilson_whiskers_in_percent(tmp_path):
    rows = rows_for({"a": (1.0, 10.0), "b": (0.5, 12.0), "c": (0.0, 9.0)})
    path = plot_success(summarize(rows), tmp_path / "success.png")
    _non_blank_png(path)
    fig = _reopen(plot_success, summarize(rows))
    ax = fig.axes[0]
    assert ax.get_title() == "Success rate per scenario and controller"
    assert "[%]" in ax.get_xlabel() and ax.get_xlim()[1] >= 100
    assert legend_texts(ax) == ["a", "b", "c"]
    dots = [ln for ln in ax.lines if ln.get_marker() == "o"]
    assert sorted({float(x) for ln in dots for x in ln.get_xdata()}) == [0.0, 50.0, 100.0]
    # one colour per controller from the colour-blind-safe palette, in order
    assert [ln.get_color() for ln in dots] == [pytest.approx(mpl_color(series_color(i))) for i in range(3)]
    _assert_legend_outside(fig, ax)


def test_success_dots_of_repeated_runs_have_no_whiskers():
    """Seeds that all gave one run (no noise, nothing drawn per seed) are one sample, not
    four: their dot has no Wilson whiskers, and the legend says why; success against a
    parameter does the same."""
    rows = rows_for({"a": (1.0, 10.0), "b": (0.5, 12.0)}, param="teeth", values=(1, 2))
    for r in rows:
        if r["controller"] == "a":
            r["metrics"] = {"path_length": 10.0, "time_to_goal": 20.0, "collisions": 0}   # every seed the same
    summary = summarize(rows)
    assert {s["controller"] for s in summary if s["identical"]} == {"a"}
    for fig in (_reopen(plot_success, summary), _reopen(lambda r, p: plot_metric_vs_param(r, "teeth", "success", p),
                                                         rows)):
        ax = fig.axes[0]
        widths = {}
        for container in ax.containers:
            label = container.get_label().split(" ")[0]
            segments = container.lines[2][0].get_segments()
            widths[label] = max(float(np.ptp(np.asarray(seg), axis=0).max()) for seg in segments)
        assert widths["a"] == 0.0 and widths["b"] > 10.0, widths
    legend = _reopen(plot_success, summary).axes[0].get_legend()
    assert "no whiskers: a dot's seeds" in legend.get_title().get_text()


def test_success_map_text_colour_follows_the_cell(tmp_path):
    rows = rows_for({"a": (1.0, 10.0), "b": (0.0, 12.0)}, scenarios=("w1", "w2", "w3"))
    _non_blank_png(plot_success_map(summarize(rows), tmp_path / "map.png"))
    fig = _reopen(plot_success_map, summarize(rows))
    ax = fig.axes[0]
    texts = {t.get_text(): t.get_color() for t in ax.texts}
    assert set(texts) == {"100", "0"} and len(ax.texts) == 6
    # cividis: 0 % is dark blue (white text), 100 % bright yellow (black text)
    assert texts["0"] == "#ffffff" and texts["100"] == "#000000"
    assert ax.get_title() == "Success rate [%]"


def test_distribution_boxes_and_every_run_as_a_dot(tmp_path):
    rows = rows_for({"a": (1.0, 10.0), "b": (0.5, 12.0)})
    _non_blank_png(plot_distribution(rows, "path_length", tmp_path / "pl.png"))
    fig = _reopen(plot_distribution, rows, "path_length")
    ax = fig.axes[0]
    assert ax.get_xlabel() == "path length [m]" and "successful runs" in ax.get_title()
    dots = [ln for ln in ax.lines if ln.get_marker() == "o"]
    assert sum(len(ln.get_xdata()) for ln in dots) == sum(r["status"] == "reached_goal" for r in rows)
    assert legend_texts(ax) == ["a", "b"]
    assert plot_distribution([r for r in rows if r["status"] != "reached_goal"], "path_length",
                             tmp_path / "none.png") is None


def test_metric_vs_a_numeric_parameter_names_coincident_series(tmp_path):
    rows = rows_for({"a": (1.0, 10.0), "a_copy": (1.0, 10.0), "b": (1.0, 20.0)}, scenarios=("w",),
                    param="teeth", values=(1, 2, 4))
    assert swept_params(rows) == ["teeth"]
    _non_blank_png(plot_metric_vs_param(rows, "teeth", "path_length", tmp_path / "pl.png"))
    fig = _reopen(plot_metric_vs_param, rows, "teeth", "path_length")
    ax = fig.axes[0]
    assert legend_texts(ax) == ["a", "a_copy = a (same results)", "b"]
    assert ax.get_xlabel() == "teeth" and ax.get_ylabel() == "path length [m]"
    lines = [ln for ln in ax.lines if ln.get_marker() == "o"]
    assert len(lines) == 3 and lines[1].get_linestyle() == "--"     # the copy: dashed, hollow, on top
    assert lines[0].get_xdata() == pytest.approx([1, 2, 4], abs=0.1)


def test_metric_vs_a_categorical_parameter(tmp_path):
    rows = rows_for({"a": (1.0, 10.0), "b": (0.5, 12.0)}, scenarios=("w",), param="robots[0].goal",
                    values=([1, 2], [3, 4], [5, 6]))
    _non_blank_png(plot_metric_vs_param(rows, "robots[0].goal", "success", tmp_path / "s.png"))
    fig = _reopen(plot_metric_vs_param, rows, "robots[0].goal", "success")
    ax = fig.axes[0]
    assert [t.get_text() for t in ax.get_xticklabels()] == ["[1,2]", "[3,4]", "[5,6]"]
    assert ax.get_ylabel() == "success rate [%]" and ax.get_ylim()[1] >= 100
    assert legend_texts(ax) == ["a", "b"]


def _reopen(fn, *args):
    """Call a figure function with matplotlib's close held back; return its figure."""
    import arena.report.plots as plots
    figs = []
    real = plots.save_figure
    plots.save_figure = lambda fig, path, formats=None, dpi=150: (figs.append(fig), [path])[1]
    try:
        fn(*args, Path("/nonexistent/x.png"))
    finally:
        plots.save_figure = real
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    FigureCanvasAgg(figs[0])   # closing the figure detached its canvas: give it one to measure with
    return figs[0]


def _assert_legend_outside(fig, ax) -> None:
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    assert ax.get_legend().get_window_extent(r).x0 >= ax.get_window_extent(r).x1 - 1


def test_palette_is_colour_blind_safe_okabe_ito():
    okabe_ito = {"#e69f00", "#56b4e9", "#009e73", "#f0e442", "#0072b2", "#d55e00", "#cc79a7", "#000000"}
    assert set(ROBOT_COLORS) == okabe_ito
    assert len({resolve_color(m.color) for m in EVENT_STYLES.values() if m.top}) == 4     # decisions: 4 hues
    assert len({m.marker for m in EVENT_STYLES.values() if m.marker}) == len(
        {m.label for m in EVENT_STYLES.values() if m.marker})                              # a shape per kind


def test_trajectory_panels_draw_every_goal_of_every_run():
    """A robot's several goals, and each value of a swept ``goal`` or ``goals``, are stars."""
    from arena.report.plots import _starts_and_goals
    sim = arena.load_text(f"""
world: {{size: [5, 3]}}
robots: [{{name: r1, pose: [0.5, 1.5, 0], goals: [[1, 1], [2, 2]], model: {MODEL}}}]
""")
    rows = [{"robot": "r1", "params": {}}, {"robot": "r1", "params": {"robots[0].goal": [4, 1]}},
            {"robot": "r1", "params": {"robots[0].goals": [[3, 2], [4, 2.5]]}}]
    fig, ax = plt.subplots()
    _starts_and_goals(ax, sim, rows)
    stars = [(ln.get_xdata()[0], ln.get_ydata()[0]) for ln in ax.lines
             if ln.get_marker() == MPL_MARKERS[GOAL_MARK.marker]]
    assert stars == [(1, 1), (2, 2), (4, 1), (3, 2), (4, 2.5)]
    plt.close(fig)

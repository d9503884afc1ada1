"""Experiment reports (arena/report.py): interval statistics, the summary table, Markdown and plots."""

from __future__ import annotations

import math
import subprocess
import sys

import pytest

from arena.batch import load_experiment, read_results, run_batch
from arena.report import mean_ci, summarize, t_quantile_975, wilson_interval, write_report

from test_batch import scenario


def test_t_quantiles_match_the_table_and_the_large_df_limit():
    """Student t 0.975 quantiles: textbook values (df 1, 9, 30, 60, 120) and z = 1.96 in the limit."""
    assert t_quantile_975(1) == pytest.approx(12.706, abs=1e-3)
    assert t_quantile_975(9) == pytest.approx(2.262, abs=1e-3)
    assert t_quantile_975(30) == pytest.approx(2.042, abs=1e-3)
    assert t_quantile_975(60) == pytest.approx(2.000, abs=1e-3)
    assert t_quantile_975(120) == pytest.approx(1.980, abs=1e-3)
    assert t_quantile_975(10 ** 6) == pytest.approx(1.95996, abs=1e-4)
    assert all(t_quantile_975(d) > t_quantile_975(d + 1) for d in range(1, 200))


def test_wilson_interval_closed_forms():
    """Wilson score interval: 8/10 -> [0.490, 0.943]; 0/n -> [0, z^2/(n + z^2)]; n/n mirrors it."""
    lo, hi = wilson_interval(8, 10)
    assert (lo, hi) == (pytest.approx(0.4902, abs=1e-4), pytest.approx(0.9433, abs=1e-4))
    z2 = 1.959963984540054 ** 2
    assert wilson_interval(0, 3) == (0.0, pytest.approx(z2 / (3 + z2)))
    assert wilson_interval(3, 3) == (pytest.approx(3 / (3 + z2)), 1.0)


def test_mean_ci_student_t():
    mean, half = mean_ci([1.0, 2.0, 3.0])        # sd 1, n 3: half = t(2) / sqrt(3)
    assert mean == 2.0 and half == pytest.approx(4.303 / math.sqrt(3))
    assert mean_ci([5.0]) == (5.0, None)
    assert mean_ci([]) == (None, None)


def _row(controller, status, path=None, ttg=None, coll=0, seed=1, scenario="w", params=None):
    return {"id": f"{scenario}-{controller}-{seed}-{status}", "scenario": scenario, "controller": controller,
            "seed": seed, "params": params or {}, "status": status, "error": None,
            "metrics": {"path_length": path, "time_to_goal": ttg, "collisions": coll}}


def test_summarize_counts_success_and_averages_successful_runs():
    rows = [_row("b1", "reached_goal", 10.0, 20.0, 1, seed=1), _row("b1", "reached_goal", 12.0, 24.0, 3, seed=2),
            _row("b1", "timeout", 99.0, None, 5, seed=3), _row("b1", "crashed", seed=4),
            _row("b2", "reached_goal", 7.0, 14.0, 0)]
    by = {s["controller"]: s for s in summarize(rows)}
    b1 = by["b1"]
    assert (b1["runs"], b1["reached"], b1["failed"]) == (4, 2, 1)
    assert b1["success"] == 0.5 and b1["success_ci"] == wilson_interval(2, 4)
    assert b1["path_length"] == mean_ci([10.0, 12.0]) and b1["path_length_median"] == 11.0
    assert b1["time_to_goal"][0] == 22.0
    assert b1["collisions"] == mean_ci([1, 3, 5])          # every completed run, not the crashed one
    assert by["b2"]["path_length"] == (7.0, None)


def test_report_of_a_swept_batch(tmp_path):
    for teeth, name in ((1, "w1"), (3, "w3")):
        scenario(tmp_path / f"{name}.yaml", obstacle=teeth == 3, max_time=30)
    exp = tmp_path / "exp.yaml"
    exp.write_text("""
name: sweep-demo
description: GotoPID at two speeds on two worlds.
scenarios: [{file: w1.yaml, params: {teeth: 1}, group: fam}, {file: w3.yaml, params: {teeth: 3}, group: fam}]
controllers:
  pid: controllers.goto_pid:GotoPID
  const: {class: controllers.basic_motion:Constant, params: {v: 0.2}}
sweep: {controller.params.v: [0.2, 0.4]}
seeds: [1, 2]
""")
    with pytest.raises(Exception, match="sweep.controller.params.v"):
        load_experiment(exp)        # GotoPID has no `v` parameter
    exp.write_text(exp.read_text().replace("controller.params.v", "max_time").replace("[0.2, 0.4]", "[20, 30]"))
    out = tmp_path / "out"
    run_batch(load_experiment(exp), out, workers=2, quiet=True)
    md = write_report(out, quiet=True)
    text = md.read_text()
    assert text.startswith("# sweep-demo") and "GotoPID at two speeds" in text
    table = [ln for ln in text.splitlines() if ln.startswith(("| w1 | ", "| w3 | "))]
    assert "## Failed runs" not in text
    assert len(table) == 2 * 2 * 2          # scenario x controller x max_time
    rows = read_results(out)
    s = [x for x in summarize(rows) if x["scenario"] == "w1" and x["controller"] == "pid"][0]
    # GotoPID has no noise and the scenarios no randomize: the two seeds repeat one run, and the
    # report says so instead of giving a Wilson interval over two copies
    assert s["reached"] == 2 and s["identical"]
    assert f"| w1 | pid | 1 | {s['params']['max_time']} | 2 (identical) | 100 % (one run) |" in text
    # the group table pools both worlds and both max_time values: 8 runs per controller
    pid = [x for x in summarize(rows, by_group=True) if x["controller"] == "pid"][0]
    assert (pid["scenario"], pid["runs"]) == ("fam", 8)
    assert "## Per group of scenarios" in text and \
        f"| fam | pid | 8 (identical seeds: 4 runs) | {100 * pid['success']:.0f} % (4 runs) |" in text
    for png in ("trajectories.png", "success.png", "path_length_vs_teeth.png", "time_to_goal_vs_max_time.png"):
        assert (out / png).stat().st_size > 5000, png
        assert f"]({png})" in text
    assert (out / "summary.csv").read_text().count("\n") == 9
    # the CLI prints the same table
    pub = tmp_path / "pub"
    proc = subprocess.run([sys.executable, "-m", "arena.cli", "report", str(out), "--no-plots", "--to", str(pub)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and "sweep-demo: 16 runs" in proc.stdout and "100 % (one run)" in proc.stdout
    assert sorted(p.name for p in pub.iterdir()) == ["report.md", "summary.csv", "summary.tex", "summary_groups.csv",
                                                     "summary_groups.tex"]
    assert table[0] in (pub / "report.md").read_text()

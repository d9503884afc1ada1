"""Tables of a batch report: summary.csv in numbers, booktabs LaTeX of the right shape, and
``--quiet`` printing one line."""

from __future__ import annotations

import csv
import math
import re
import subprocess
import sys

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from arena.report import mean_ci, summarize, wilson_interval
from arena.report.tables import SUMMARY_METRICS, latex_escape, latex_table, summary_records, summary_table

from test_batch import scenario


def _rows(paths: list[float | None], controller: str = "c", scenario_name: str = "w") -> list[dict]:
    return [{"id": f"{scenario_name}-{controller}-{i}", "scenario": scenario_name, "controller": controller,
             "seed": i, "params": {"teeth": 3}, "status": "reached_goal" if p is not None else "timeout",
             "metrics": {"path_length": p, "time_to_goal": None if p is None else 2 * p, "collisions": i}}
            for i, p in enumerate(paths)]


@settings(max_examples=40, deadline=None)
@given(st.lists(st.one_of(st.none(), st.floats(0.1, 100.0)), min_size=1, max_size=12))
def test_summary_records_are_the_statistics_as_numbers(paths):
    header, table = summary_records(summarize(_rows(paths)))
    row = dict(zip(header, table[0]))
    ok = [p for p in paths if p is not None]
    lo, hi = wilson_interval(len(ok), len(paths))
    assert row["success_rate"] == len(ok) / len(paths)
    assert (row["success_ci_low"], row["success_ci_high"], row["success_n"]) == (lo, hi, len(paths))
    assert row["teeth"] == 3 and row["runs"] == len(paths) and row["reached"] == len(ok)
    mean, half = mean_ci(ok)
    if ok:
        assert row["path_length_mean"] == mean and row["path_length_n"] == len(ok)
        assert row["path_length_ci_low"] == pytest.approx(mean - (half or 0.0))
        assert row["path_length_ci_high"] == pytest.approx(mean + (half or 0.0))
        assert row["path_length_ci_low"] <= row["path_length_mean"] <= row["path_length_ci_high"]
    else:
        assert row["path_length_mean"] == "" and row["path_length_n"] == 0
    for m in SUMMARY_METRICS:
        assert {f"{m}_mean", f"{m}_ci_low", f"{m}_ci_high", f"{m}_n"} <= set(header)


def test_latex_table_shape_and_escaping():
    summary = summarize(_rows([1.0, 2.0, None], controller="bug2_any") + _rows([3.0], controller="b&c"))
    header, table = summary_table(summary)
    tex = latex_table(header, table, caption="50 % of runs", label="tab:x")
    lines = tex.splitlines()
    assert lines[0] == r"\begin{table}[htbp]" and lines[-1] == r"\end{table}"
    for rule in (r"\toprule", r"\midrule", r"\bottomrule"):
        assert lines.count(rule) == 1
    spec = re.search(r"\\begin\{tabular\}\{([lr]+)\}", tex).group(1)
    assert spec == "ll" + "r" * (len(header) - 2)
    body = lines[lines.index(r"\midrule") + 1:lines.index(r"\bottomrule")]
    assert len(body) == len(table)
    for line in [lines[lines.index(r"\toprule") + 1]] + body:
        assert line.endswith(r" \\") and line.count(" & ") == len(header) - 1
    assert r"bug2\_any" in tex and r"b\&c" in tex and r"\caption{50 \% of runs}" in tex
    assert r"$\pm$" in tex and "±" not in tex
    assert latex_escape("a_b{c}~^\\") == r"a\_b\{c\}\textasciitilde{}\textasciicircum{}\textbackslash{}"


def test_a_batch_report_writes_numeric_csv_latex_and_svg_figures(tmp_path):
    for teeth, name in ((1, "w1"), (3, "w3")):
        scenario(tmp_path / f"{name}.yaml", obstacle=teeth == 3, max_time=30)
    worlds = [str(tmp_path / "w1.yaml"), str(tmp_path / "w3.yaml")]
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, "-m", "arena.cli", "compare", *worlds, "--controllers",
                           "controllers.goto_pid:GotoPID,controllers.basic_motion:Constant", "--seeds", "1-2",
                           "--workers", "2", "--out", str(out), "--quiet"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines() == [f"report: {out / 'report.md'}"]     # --quiet: one line
    with open(out / "summary.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 4
    for row in rows:
        for key in ("success_rate", "success_ci_low", "success_ci_high"):
            assert 0.0 <= float(row[key]) <= 1.0
        assert int(row["runs"]) == 2 and int(row["success_n"]) == 2
        if row["path_length_n"] != "0":
            lo, mean, hi = (float(row[f"path_length_{k}"]) for k in ("ci_low", "mean", "ci_high"))
            assert lo <= mean <= hi and math.isfinite(mean)
    tex = (out / "summary.tex").read_text()
    assert tex.count(r"\midrule") == 1 and tex.count(r" \\") == 1 + 4
    for figure in ("success", "path_length", "time_to_goal", "trajectories", "success_map"):
        assert (out / f"{figure}.png").stat().st_size > 5000 and (out / f"{figure}.svg").exists(), figure
    md = (out / "report.md").read_text()
    assert "](success.svg)" in md and "summary.tex" in md

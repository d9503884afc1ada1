"""Tables of results: plain text for the terminal, Markdown for report.md, and the tables of
a batch's summary and of a tournament.

>>> print_table(("robot", "status"), [("r1", "reached_goal"), ("r22", "timeout")])
robot  status
-----  ------------
r1     reached_goal
r22    timeout
"""

from __future__ import annotations

import json
import sys
from typing import Any, Sequence, TextIO

from ..batch import FAILED_STATUSES
from .statistics import params_key

__all__ = ["print_table", "markdown", "print_summary", "summary_table", "summary_records", "latex_table",
           "latex_escape", "tournament_table", "tournament_tables", "fmt", "fmt_ci", "SUMMARY_METRICS"]

#: the metrics of a summary, each with columns mean, ci_low, ci_high, n in summary.csv
SUMMARY_METRICS = ("path_length", "time_to_goal", "collisions")


def print_table(header: Sequence[str], rows: Sequence[Sequence[str]], file: TextIO | None = None) -> None:
    """Print a plain aligned text table."""
    file = file or sys.stdout
    widths = [max(len(str(c)) for c in col) for col in zip(header, *rows)]
    print("  ".join(str(h).ljust(w) for h, w in zip(header, widths)).rstrip(), file=file)
    print("  ".join("-" * w for w in widths), file=file)
    for row in rows:
        print("  ".join(str(c).ljust(w) for c, w in zip(row, widths)).rstrip(), file=file)


def fmt_ci(mc: tuple[float | None, float | None], digits: int = 2) -> str:
    mean, half = mc
    if mean is None:
        return "-"
    return f"{mean:.{digits}f}" + (f" ± {half:.{digits}f}" if half is not None else "")


def fmt(v: float | None, digits: int = 2) -> str:
    return "-" if v is None else f"{v:.{digits}f}"


def summary_table(summary: Sequence[dict], first: str = "scenario") -> tuple[list[str], list[list[str]]]:
    params: list[str] = []
    for s in summary:
        for k in s["params"]:
            if k not in params:
                params.append(k)
    header = ([first, "controller"] + params
              + ["runs", "success [95 % CI]", "path length [m]", "median path [m]", "time to goal [s]", "collisions",
                 "failed"])
    rows = []
    for s in summary:
        lo, hi = s["success_ci"]
        if s.get("identical"):   # runs repeated by the seeds: an interval over copies describes nothing
            n = s.get("distinct", 1)
            runs = f"{s['runs']} (identical)" if n == 1 else f"{s['runs']} (identical seeds: {n} runs)"
            rows.append([s["scenario"], s["controller"]] + [str(s["params"].get(p, "")) for p in params] + [
                runs, f"{100 * s['success']:.0f} % ({'one run' if n == 1 else f'{n} runs'})",
                fmt(s["path_length"][0]), fmt(s["path_length_median"]), fmt(s["time_to_goal"][0]),
                fmt(s["collisions"][0], 1), str(s["failed"])])
            continue
        rows.append([s["scenario"], s["controller"]] + [str(s["params"].get(p, "")) for p in params] + [
            str(s["runs"]), f"{100 * s['success']:.0f} % [{100 * lo:.0f}, {100 * hi:.0f}]",
            fmt_ci(s["path_length"]), fmt(s["path_length_median"]), fmt_ci(s["time_to_goal"]),
            fmt_ci(s["collisions"], 1), str(s["failed"])])
    return header, rows


def summary_records(summary: Sequence[dict], first: str = "scenario") -> tuple[list[str], list[list[Any]]]:
    """The summary as numbers (``summary.csv``): per row the scenario (or group), controller,
    parameters, runs, reached, failed, ``seeds_identical`` (every seed gave the same run: the
    intervals describe one run), then ``success_rate`` with ``success_ci_low``,
    ``success_ci_high``, ``success_n``, and for each of :data:`SUMMARY_METRICS` its ``_mean``,
    ``_ci_low``, ``_ci_high`` (95 % Student-t; equal to the mean for one run) and ``_n``, and
    the median path length and time to goal. Missing values are empty cells.

    >>> rows = [{"scenario": "w", "controller": "c", "params": {}, "status": "reached_goal",
    ...          "metrics": {"path_length": v, "time_to_goal": 2 * v, "collisions": 0}} for v in (1.0, 3.0)]
    >>> from arena.report.statistics import summarize
    >>> header, table = summary_records(summarize(rows))
    >>> dict(zip(header, table[0]))["path_length_mean"], dict(zip(header, table[0]))["path_length_n"]
    (2.0, 2)
    """
    params: list[str] = []
    for s in summary:
        for k in s["params"]:
            if k not in params:
                params.append(k)
    header = [first, "controller"] + params + ["runs", "reached", "failed", "seeds_identical", "success_rate",
                                                 "success_ci_low", "success_ci_high", "success_n"]
    for m in SUMMARY_METRICS:
        header += [f"{m}_mean", f"{m}_ci_low", f"{m}_ci_high", f"{m}_n"]
    header += ["path_length_median", "time_to_goal_median"]
    rows = []
    for s in summary:
        lo, hi = s["success_ci"]
        row: list[Any] = [s["scenario"], s["controller"]] + [_param_cell(s["params"].get(p, "")) for p in params]
        row += [s["runs"], s["reached"], s["failed"], bool(s.get("identical")), s["success"], lo, hi, s["runs"]]
        for m in SUMMARY_METRICS:
            mean, half = s[m]
            n = s.get(f"{m}_n", "")
            if mean is None:
                row += ["", "", "", n]
            else:
                half = half or 0.0
                row += [mean, mean - half, mean + half, n]
        row += ["" if s["path_length_median"] is None else s["path_length_median"],
                "" if s["time_to_goal_median"] is None else s["time_to_goal_median"]]
        rows.append(row)
    return header, rows


def _param_cell(v: Any) -> Any:
    if isinstance(v, (list, dict)):
        return json.dumps(v, separators=(",", ":"))
    return v


_LATEX_SPECIALS = {"\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#", "_": r"\_",
                   "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}", "^": r"\textasciicircum{}"}


def latex_escape(text: str) -> str:
    r"""Text with LaTeX's special characters escaped; ``±`` as ``$\pm$``.

    >>> print(latex_escape("bug2_any: 100 % & 40.7 ± 0.1"))
    bug2\_any: 100 \% \& 40.7 $\pm$ 0.1
    """
    out = "".join(_LATEX_SPECIALS.get(ch, ch) for ch in str(text))
    return out.replace("±", r"$\pm$")


def latex_table(header: Sequence[str], rows: Sequence[Sequence[str]], *, caption: str | None = None,
                label: str | None = None, left: int = 2) -> str:
    r"""A ``booktabs`` table (``\toprule``, ``\midrule``, ``\bottomrule``; ``\usepackage{booktabs}``)
    to ``\input`` in a paper: the first ``left`` columns left-aligned, the others right-aligned.

    >>> print(latex_table(["world", "runs"], [["comb_1", "3"]], left=1))
    \begin{table}[htbp]
    \centering
    \begin{tabular}{lr}
    \toprule
    world & runs \\
    \midrule
    comb\_1 & 3 \\
    \bottomrule
    \end{tabular}
    \end{table}
    """
    spec = "l" * min(left, len(header)) + "r" * max(0, len(header) - left)
    lines = [r"\begin{table}[htbp]", r"\centering"]
    if caption:
        lines.append(r"\caption{" + latex_escape(caption) + "}")
    if label:
        lines.append(r"\label{" + label + "}")
    lines += [r"\begin{tabular}{" + spec + "}", r"\toprule", " & ".join(latex_escape(h) for h in header) + r" \\",
              r"\midrule"]
    lines += [" & ".join(latex_escape(c) for c in row) + r" \\" for row in rows]
    lines += [r"\bottomrule", r"\end{tabular}", r"\end{table}"]
    return "\n".join(lines)


def markdown(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    def esc(c: str) -> str:
        return str(c).replace("|", "\\|")
    lines = ["| " + " | ".join(esc(h) for h in header) + " |",
             "|" + "|".join("---" if i < 2 else "---:" for i in range(len(header))) + "|"]
    lines += ["| " + " | ".join(esc(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def print_summary(header: Sequence[str], rows: Sequence[Sequence[str]], title: str) -> None:
    """A titled table on the terminal (with rich when it is installed and stdout is a tty)."""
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


def tournament_table(rows: Sequence[dict[str, Any]]) -> tuple[tuple[str, ...], list[tuple[str, ...]]]:
    """Per controller: matches, wins, draws, losses, win rate and mean score; best first.

    >>> rows = [{"a": "x", "b": "y", "winner": "x", "score_a": 2.0, "score_b": 0.0},
    ...         {"a": "y", "b": "x", "winner": "draw", "score_a": 1.0, "score_b": 1.0}]
    >>> header, table = tournament_table(rows)
    >>> table[0][:5]
    ('x', '2', '1', '1', '0')
    """
    stats: dict[str, list[float]] = {}
    for row in rows:
        for me, score in ((row["a"], row["score_a"]), (row["b"], row["score_b"])):
            s = stats.setdefault(me, [0, 0, 0, 0, 0.0])
            s[0] += 1
            s[4] += score
            if row["winner"] == me:
                s[1] += 1
            elif row["winner"] == "draw":
                s[2] += 1
            else:
                s[3] += 1
    order = sorted(stats, key=lambda n: (-(stats[n][1] + 0.5 * stats[n][2]) / stats[n][0], n))
    header = ("controller", "matches", "wins", "draws", "losses", "win_rate", "mean_score")
    table = [(n, str(int(s[0])), str(int(s[1])), str(int(s[2])), str(int(s[3])),
              f"{s[1] / s[0]:.2f}", f"{s[4] / s[0]:.2f}") for n, s in ((n, stats[n]) for n in order)]
    return header, table


def tournament_tables(rows: Sequence[dict]) -> list[tuple[str, tuple[str, ...], list[tuple[str, ...]], int]]:
    """The tournament table (:func:`tournament_table`) of each scenario and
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
        groups.setdefault((row["scenario"], params_key(row)), []).append(row)
    out = []
    for (scenario, _), members in groups.items():
        params = members[0].get("params") or {}
        label = scenario + (" (" + ", ".join(f"{k}={v}" for k, v in params.items()) + ")" if params else "")
        played = [r for r in members if r["status"] not in FAILED_STATUSES and "winner" in r]
        header, table = tournament_table(played)
        out.append((label, header, table, len(members) - len(played)))
    return out

"""Tables of results: plain text for the terminal, Markdown for report.md, and the tables of
a batch's summary and of a tournament.

>>> print_table(("robot", "status"), [("r1", "reached_goal"), ("r22", "timeout")])
robot  status
-----  ------------
r1     reached_goal
r22    timeout
"""

from __future__ import annotations

import sys
from typing import Any, Sequence, TextIO

from ..batch import FAILED_STATUSES
from .statistics import params_key

__all__ = ["print_table", "markdown", "print_summary", "summary_table", "tournament_table", "tournament_tables",
           "fmt", "fmt_ci"]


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
              + ["runs", "success [95 % CI]", "path length", "median path", "time to goal", "collisions", "failed"])
    rows = []
    for s in summary:
        lo, hi = s["success_ci"]
        rows.append([s["scenario"], s["controller"]] + [str(s["params"].get(p, "")) for p in params] + [
            str(s["runs"]), f"{100 * s['success']:.0f} % [{100 * lo:.0f}, {100 * hi:.0f}]",
            fmt_ci(s["path_length"]), fmt(s["path_length_median"]), fmt_ci(s["time_to_goal"]),
            fmt_ci(s["collisions"], 1), str(s["failed"])])
    return header, rows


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

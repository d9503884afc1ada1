"""The report of a batch directory (``arena report DIR``; ``arena batch`` writes it at the
end): the summary on the terminal, ``report.md``, the tables for analysis and for papers, and
the figures.

Per scenario x controller (x swept values): the success rate with its 95 % Wilson interval,
and the mean (95 % Student-t interval over seeds) and median path length, time to goal and
collisions (:mod:`.statistics`). Files:

- ``report.md``: the tables and every figure, for reading;
- ``summary.csv`` (and ``summary_groups.csv``): the same as numbers, one column per
  quantity (``success_rate``, ``success_ci_low``, ..., ``path_length_mean``,
  ``path_length_ci_low``, ``path_length_ci_high``, ``path_length_n``, ...), for analysis;
- ``summary.tex`` (and ``summary_groups.tex``): booktabs tables for a LaTeX paper;
- figures, each as PNG and SVG (:mod:`.plots`, :mod:`.scaling`): ``trajectories``, ``success`` (dot and
  whisker), ``success_map`` (scenario x controller), ``path_length`` and ``time_to_goal``
  (box and strip per scenario x controller), and ``<metric>_vs_<param>`` for every swept or
  scenario parameter with several values (numbers or names).

A tournament batch gets its tables of wins, draws and losses.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Sequence

from ..batch import FAILED_STATUSES, read_results
from ..errors import ConfigError
from .plots import load_manifest, plot_distribution, plot_success, plot_success_map, plot_trajectories
from .scaling import plot_metric_vs_param, swept_params
from .statistics import summarize
from .tables import fmt, latex_table, markdown, print_summary, summary_records, summary_table, tournament_tables

__all__ = ["write_report"]


def write_report(out_dir: str | Path, *, plots: bool = True, quiet: bool = False,
                 dest: str | Path | None = None, announce: bool = True) -> Path:
    """Summarise a batch directory: print the table, write report.md, the tables and figures.

    They go to ``dest`` (default: the batch directory itself), e.g. ``docs/bug_comparison``
    to publish a report without the raw results. ``quiet`` prints only the line saying where
    the report went (none with ``announce=False``).
    """
    out = Path(out_dir)
    rows = read_results(out)
    if not rows:
        raise ConfigError(f"no results in {out} (expected {out / 'results.jsonl'})", file=str(out))
    manifest = load_manifest(out)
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
        return _write_tournament_report(out, rows, manifest, title, dest_dir, plots=plots, quiet=quiet,
                                        announce=announce)
    summary = summarize(rows)
    header, table = summary_table(summary)
    group_summary = summarize(rows, by_group=True)
    gheader, gtable = summary_table(group_summary, first="group")
    if not quiet:
        if gtable:
            print_summary(gheader, gtable, f"{title}: per group of scenarios")
        print_summary(header, table, f"{title}: {len(rows)} runs")
    dest_dir.mkdir(parents=True, exist_ok=True)
    _write_csv(dest_dir / "summary.csv", *summary_records(summary))
    _write_latex(dest_dir / "summary.tex", header, table, f"{title}: success rate [%] (95 % Wilson interval), "
                 "path length [m] and time to goal [s] (mean ± 95 % Student-t half-width over the successful "
                 "runs), collisions", "tab:" + _label(title))
    if gtable:
        _write_csv(dest_dir / "summary_groups.csv", *summary_records(group_summary, first="group"))
        _write_latex(dest_dir / "summary_groups.tex", gheader, gtable, f"{title}: per group of scenarios",
                     "tab:" + _label(title) + "-groups")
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
    lines += ["The same as numbers: [`summary.csv`](summary.csv) (columns `success_rate`, `success_ci_low`, "
              "`success_ci_high`, `<metric>_mean`, `<metric>_ci_low`, `<metric>_ci_high`, `<metric>_n`); for a "
              "paper: [`summary.tex`](summary.tex) (booktabs)" + (", [`summary_groups.tex`](summary_groups.tex)"
                                                              if gtable else "") + ".", ""]
    same = [s for s in summary if s.get("identical")]
    if same:
        lines += [f"**{len(same)} of {len(summary)} rows are one run repeated** (marked *identical*): every seed "
                  "gave the same run, since nothing in it depends on the seed (no sensor noise, no `randomize:`). "
                  "They get no interval; a `randomize:` section (starts, goals, obstacle jitter, sensor noise "
                  "drawn per seed) makes the seeds mean something.", ""]
    if gtable:
        lines += ["## Per group of scenarios", "", markdown(gheader, gtable), "", "## Per scenario", ""]
    lines += [markdown(header, table), ""]
    if plots:
        for caption, p in _batch_figures(out, rows, summary, manifest, dest_dir):
            lines += [f"## {caption}", "", f"![{caption}]({p.name}) ([SVG]({p.with_suffix('.svg').name}))", ""]
    lines += _failures_md(rows)
    md_path.write_text("\n".join(lines))
    if announce:
        print(f"report: {md_path}")
    return md_path


def _batch_figures(out: Path, rows: list[dict], summary: list[dict], manifest: dict,
                   dest_dir: Path) -> list[tuple[str, Path]]:
    """Every figure of a grid batch, as (caption, PNG path)."""
    pictures = []
    traj = plot_trajectories(out, rows, dest_dir / "trajectories.png", manifest)
    if traj:
        pictures.append(("Trajectories", traj))
    for caption, p in (("Success rates", plot_success(summary, dest_dir / "success.png")),
                       ("Success rate map", plot_success_map(summary, dest_dir / "success_map.png")),
                       ("Path length", plot_distribution(rows, "path_length", dest_dir / "path_length.png")),
                       ("Time to goal", plot_distribution(rows, "time_to_goal", dest_dir / "time_to_goal.png"))):
        if p:
            pictures.append((caption, p))
    for param in swept_params(rows):
        safe = "".join(ch if ch.isalnum() or ch in "_-" else "_" for ch in param).strip("_")
        for metric in ("success", "path_length", "time_to_goal"):
            p = plot_metric_vs_param(rows, param, metric, dest_dir / f"{metric}_vs_{safe}.png")
            if p:
                pictures.append((f"{metric.replace('_', ' ')} vs {param}", p))
    return pictures


def _write_csv(path: Path, header: Sequence[str], rows: Sequence[Sequence]) -> None:
    with open(path, "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(header)
        writer.writerows(rows)


def _write_latex(path: Path, header: Sequence[str], rows: Sequence[Sequence[str]], caption: str, label: str) -> None:
    path.write_text(latex_table(header, rows, caption=caption, label=label) + "\n", encoding="utf-8")


def _label(title: str) -> str:
    return "".join(ch if ch.isalnum() else "-" for ch in title.lower()).strip("-") or "results"


def _controllers_md(controllers: dict) -> list[str]:
    if not controllers:
        return []
    return ["Controllers: " + ", ".join(f"**{n}** `{c['class']}`" + (f" {json.dumps(c['params'])}" if c.get("params") else "")
                                        for n, c in controllers.items()) + ".", ""]


def _failures_md(rows: Sequence[dict]) -> list[str]:
    failures = [r for r in rows if r["status"] in FAILED_STATUSES]
    if not failures:
        return []
    return ["## Failed runs", "", markdown(["run", "status", "error"],
                                            [[r["id"], r["status"], (r.get("error") or "")[:200]] for r in failures]), ""]


def _write_tournament_report(out: Path, rows: list[dict], manifest: dict, title: str, dest_dir: Path, *,
                             plots: bool, quiet: bool, announce: bool) -> Path:
    """report.md and summary.csv of a ``mode: tournament`` batch: a table per scenario, the matches."""
    tables = tournament_tables(rows)
    if not quiet:
        for label, header, table, failed in tables:
            print_summary(header, table, f"{title}: tournament on {label}"
                           + (f" ({failed} failed matches left out)" if failed else ""))
    dest_dir.mkdir(parents=True, exist_ok=True)
    with open(dest_dir / "summary.csv", "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        for i, (label, header, table, _) in enumerate(tables):
            if i == 0:
                writer.writerow(("scenario",) + tuple(header))
            writer.writerows((label,) + tuple(r) for r in table)
    (dest_dir / "summary.tex").write_text("\n\n".join(
        latex_table(header, table, caption=f"{title}: tournament on {label}", label=f"tab:{_label(title)}-{i}",
                    left=1) for i, (label, header, table, _) in enumerate(tables)) + "\n", encoding="utf-8")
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
        lines += [f"## Tournament: {label}", "", markdown(header, table), ""]
        if failed:
            lines += [f"{failed} matches failed (see below) and are left out.", ""]
    lines += ["## Matches", "", markdown(
        ["scenario", "a (first side)", "b", "seed", "sides", "winner", "score a", "score b", "reason"],
        [[r["scenario"], r.get("a", ""), r.get("b", ""), str(r["seed"]),
          f"{r.get('a_side', '?')} / {r.get('b_side', '?')}",
          r["status"] if r["status"] in FAILED_STATUSES else r.get("winner", "?"),
          fmt(r.get("score_a"), 1), fmt(r.get("score_b"), 1), str(r.get("reason") or r.get("error") or "")]
         for r in rows]), ""]
    if plots:
        traj = plot_trajectories(out, rows, dest_dir / "trajectories.png", manifest)
        if traj:
            lines += ["## Trajectories", "", "The first side's robot in each match.", "",
                      f"![Trajectories]({traj.name})", ""]
    lines += _failures_md(rows)
    md_path = dest_dir / "report.md"
    md_path.write_text("\n".join(lines))
    if announce:
        print(f"report: {md_path}")
    return md_path


def _seed_text(seeds: Sequence[int]) -> str:
    seeds = list(seeds)
    if seeds and seeds == list(range(seeds[0], seeds[0] + len(seeds))) and len(seeds) > 2:
        return f"{seeds[0]}-{seeds[-1]}"
    return ", ".join(str(s) for s in seeds)

"""The report of a batch directory: the summary on the terminal, ``report.md``,
``summary.csv`` and the pictures (``arena report DIR``; ``arena batch`` writes it at the end).

Per scenario x controller (x swept values): the success rate with its 95 % Wilson interval,
and the mean (95 % Student-t interval over seeds) and median path length, time to goal and
collisions (:mod:`.statistics`); the plots ``trajectories.png`` (every controller's paths on
each world), ``success.png`` and ``<metric>_vs_<param>.png`` for every numeric parameter with
several values (:mod:`.plots`). A tournament batch gets its tables of wins, draws and losses.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Sequence

from ..batch import FAILED_STATUSES, read_results
from ..errors import ConfigError
from .plots import load_manifest, numeric_params, plot_metric_vs_param, plot_success, plot_trajectories
from .statistics import summarize
from .tables import fmt, markdown, print_summary, summary_table, tournament_tables

__all__ = ["write_report"]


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
        return _write_tournament_report(out, rows, manifest, title, dest_dir, plots=plots, quiet=quiet)
    summary = summarize(rows)
    header, table = summary_table(summary)
    group_summary = summarize(rows, by_group=True)
    gheader, gtable = summary_table(group_summary, first="group")
    if not quiet:
        if gtable:
            print_summary(gheader, gtable, f"{title}: per group of scenarios")
        print_summary(header, table, f"{title}: {len(rows)} runs")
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
        lines += ["## Per group of scenarios", "", markdown(gheader, gtable), "", "## Per scenario", ""]
    lines += [markdown(header, table), ""]
    if plots:
        pictures = []
        traj = plot_trajectories(out, rows, dest_dir / "trajectories.png", manifest)
        if traj:
            pictures.append(("Trajectories", traj))
        succ = plot_success(summary, dest_dir / "success.png")
        if succ:
            pictures.append(("Success rates", succ))
        for param in numeric_params(rows):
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
    return ["## Failed runs", "", markdown(["run", "status", "error"],
                                            [[r["id"], r["status"], (r.get("error") or "")[:200]] for r in failures]), ""]


def _write_tournament_report(out: Path, rows: list[dict], manifest: dict, title: str, dest_dir: Path, *,
                             plots: bool, quiet: bool) -> Path:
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
    if not quiet:
        print(f"report: {md_path}")
    return md_path


def _seed_text(seeds: Sequence[int]) -> str:
    seeds = list(seeds)
    if seeds and seeds == list(range(seeds[0], seeds[0] + len(seeds))) and len(seeds) > 2:
        return f"{seeds[0]}-{seeds[-1]}"
    return ", ".join(str(s) for s in seeds)

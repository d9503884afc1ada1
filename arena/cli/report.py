"""``arena report DIR``: the summary table and plots of a batch directory."""

from __future__ import annotations

import argparse

from ..report import write_report
from .registry import COMMANDS, Command

__all__ = ["Report"]


@COMMANDS.register("report")
class Report(Command):
    help = "summary table and plots of a batch directory"
    description = ("Print the summary table of DIR/results.jsonl and write DIR/report.md, DIR/summary.csv "
                   "and the plots.")

    def arguments(self, p: argparse.ArgumentParser) -> None:
        p.add_argument("dir", help="a directory written by `arena batch` or `arena compare`")
        p.add_argument("--no-plots", action="store_true")
        p.add_argument("--to", default=None, metavar="DEST",
                       help="write report.md, summary.csv and the plots to DEST instead of DIR")

    def run(self, args: argparse.Namespace) -> int:
        write_report(args.dir, plots=not args.no_plots, dest=args.to)
        return 0

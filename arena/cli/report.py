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
                   "(numbers), DIR/summary.tex (booktabs) and the figures (PNG and SVG).")

    def arguments(self, p: argparse.ArgumentParser) -> None:
        p.add_argument("dir", help="a directory written by `arena batch` or `arena compare`")
        p.add_argument("--no-plots", action="store_true")
        p.add_argument("--to", default=None, metavar="DEST",
                       help="write report.md, summary.csv, summary.tex and the figures to DEST instead of DIR")
        p.add_argument("--quiet", action="store_true", help="print only where the report went")

    def run(self, args: argparse.Namespace) -> int:
        write_report(args.dir, plots=not args.no_plots, dest=args.to, quiet=args.quiet)
        return 0

"""``arena report DIR``: the summary table and plots of a batch directory;
``arena report --endpoints SCENARIO``: the end points of noisy runs (McGough §3.13)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..report import write_report
from ..report.endpoints import endpoint_study, plot_endpoints
from .options import add_seed, add_set
from .registry import COMMANDS, Command
from .run import scenario_overrides

__all__ = ["Report"]


@COMMANDS.register("report")
class Report(Command):
    help = "summary table and plots of a batch directory, or the end points of noisy runs"
    description = ("Print the summary table of DIR/results.jsonl and write DIR/report.md, DIR/summary.csv "
                   "(numbers), DIR/summary.tex (booktabs) and the figures (PNG and SVG). With --endpoints "
                   "SCENARIO: run it for --runs seeds and once without actuator noise, print the end points' "
                   "mean, covariance and 95 % ellipse and plot them against the noise-free path.")

    def arguments(self, p: argparse.ArgumentParser) -> None:
        p.add_argument("dir", nargs="?", help="a directory written by `arena batch` or `arena compare`")
        p.add_argument("--no-plots", action="store_true", help="write the tables only, no plots")
        p.add_argument("--to", default=None, metavar="DEST",
                       help="write report.md, summary.csv, summary.tex and the figures to DEST instead of DIR")
        p.add_argument("--quiet", action="store_true", help="print only where the report went")
        g = p.add_argument_group("end points of noisy runs")
        g.add_argument("--endpoints", metavar="SCENARIO", help="a scenario whose drives have noise")
        g.add_argument("--runs", type=int, default=100, help="seeds to run (default 100)")
        g.add_argument("--robot", default=None, help="the robot to follow (default: the first)")
        add_seed(g, help="first seed (default: the scenario's)")
        g.add_argument("--p", type=float, default=0.95, help="confidence of the ellipse (default 0.95)")
        add_set(g)
        g.add_argument("--out", default=None, help="PNG to write (default: <scenario>.endpoints.png)")
        g.add_argument("--json", default=None, help="also write the numbers as JSON here")

    def run(self, args: argparse.Namespace) -> int:
        if args.endpoints:
            return self._endpoints(args)
        if not args.dir:
            raise SystemExit("arena report: give a batch DIR or --endpoints SCENARIO")
        write_report(args.dir, plots=not args.no_plots, dest=args.to, quiet=args.quiet)
        return 0

    def _endpoints(self, args: argparse.Namespace) -> int:
        args.scenario = args.endpoints
        study = endpoint_study(args.endpoints, runs=args.runs, robot=args.robot, seed=args.seed,
                               overrides=scenario_overrides(args))
        s = study.summary(args.p)
        e = s["ellipse"]
        print(f"{s['scenario']}: {s['robot']}, {s['runs']} runs (seeds {study.seeds[0]}..{study.seeds[-1]})")
        print(f"noise-free end  ({s['noise_free_end'][0]:.4f}, {s['noise_free_end'][1]:.4f}) m")
        print(f"mean end        ({s['mean'][0]:.4f}, {s['mean'][1]:.4f}) m")
        c = s["cov"]
        print(f"covariance      [[{c[0][0]:.4g}, {c[0][1]:.4g}], [{c[1][0]:.4g}, {c[1][1]:.4g}]] m^2")
        print(f"{100 * e['p']:g} % ellipse    semi-axes {e['semi_axes'][0]:.4g} x {e['semi_axes'][1]:.4g} m at "
              f"{e['angle_deg']:.1f} deg; {100 * s['inside']:.1f} % of the end points inside")
        out = Path(args.out) if args.out else Path(args.endpoints).with_suffix(".endpoints.png")
        if not args.no_plots:
            plot_endpoints(study, out, args.p)
            print(f"picture: {out}")
        if args.json:
            Path(args.json).parent.mkdir(parents=True, exist_ok=True)
            Path(args.json).write_text(json.dumps(s, indent=1) + "\n")
            print(f"numbers: {args.json}")
        return 0

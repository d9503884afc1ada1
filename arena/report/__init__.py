"""Reports of runs and of batches: statistics, tables and pictures.

Modules: :mod:`.statistics` (intervals and the summary of each scenario x controller),
:mod:`.tables` (terminal, Markdown and LaTeX tables, the numeric summary, tournament
tables), :mod:`.canvas` (the draw protocol on matplotlib, saving figures), :mod:`.run_plot`
(the picture of a run), :mod:`.reference` (a reference curve and the deviation from it),
:mod:`.plots` and :mod:`.scaling` (pictures of a batch), :mod:`.document` (a batch
directory's ``report.md``, ``summary.csv``, ``summary.tex`` and figures).
"""

from __future__ import annotations

from .document import write_report
from .plots import plot_distribution, plot_success, plot_success_map, plot_trajectories
from .reference import Deviation, Reference, load_reference
from .run_plot import plot_run, save_run_plot, store_deviation
from .scaling import plot_metric_vs_param, swept_params
from .statistics import mean_ci, summarize, t_quantile_975, wilson_interval
from .tables import latex_table, print_table, summary_records, tournament_table, tournament_tables

__all__ = ["plot_run", "save_run_plot", "store_deviation", "Reference", "Deviation", "load_reference",
           "plot_trajectories", "plot_success", "plot_success_map", "plot_distribution", "plot_metric_vs_param",
           "swept_params", "summarize", "write_report", "t_quantile_975", "wilson_interval", "mean_ci",
           "tournament_table", "tournament_tables", "print_table", "latex_table", "summary_records"]

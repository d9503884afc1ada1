"""Reports of runs and of batches: statistics, tables and pictures.

Modules: :mod:`.statistics` (intervals and the summary of each scenario x controller),
:mod:`.tables` (terminal and Markdown tables, tournament tables), :mod:`.canvas` (the draw
protocol on matplotlib), :mod:`.plots` (pictures of a run and of a batch), :mod:`.document`
(``report.md``, ``summary.csv`` and the pictures of a batch directory).
"""

from __future__ import annotations

from .document import write_report
from .plots import plot_metric_vs_param, plot_success, plot_trajectories
from .reference import Deviation, Reference, load_reference
from .run_plot import plot_run, save_run_plot, store_deviation
from .statistics import mean_ci, summarize, t_quantile_975, wilson_interval
from .tables import print_table, tournament_table, tournament_tables

__all__ = ["plot_run", "save_run_plot", "store_deviation", "Reference", "Deviation", "load_reference", "plot_trajectories", "plot_success", "plot_metric_vs_param", "summarize", "write_report",
           "t_quantile_975", "wilson_interval", "mean_ci", "tournament_table", "tournament_tables", "print_table"]

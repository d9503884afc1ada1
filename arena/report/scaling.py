"""A metric of a batch against any swept or scenario parameter: numbers on a numeric axis,
anything else (names, lists such as a swept goal) as categories, one line per controller in
its colour, coincident controllers named in the legend (:func:`plot_metric_vs_param`).

>>> rows = [{"controller": "c", "params": {"v": v}, "status": "reached_goal", "metrics": {}} for v in (1, 2)]
>>> swept_params(rows), numeric_params(rows)
(['v'], ['v'])
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Sequence

import numpy as np

from .canvas import _pyplot, mpl_color
from .plots import FIGURE_FORMATS, METRIC_LABELS, _dodge, _finish, _series_legend, _value_label, controller_colors
from .statistics import identical_across_seeds, mean_ci, wilson_interval

__all__ = ["plot_metric_vs_param", "swept_params", "numeric_params"]


def swept_params(rows: Sequence[dict]) -> list[str]:
    """Parameters with at least two values over the rows (numbers, names, lists: any)."""
    values: dict[str, set[str]] = {}
    for r in rows:
        for k, v in (r.get("params") or {}).items():
            values.setdefault(k, set()).add(json.dumps(v, sort_keys=True))
    return [k for k, vs in values.items() if len(vs) >= 2]


def numeric_params(rows: Sequence[dict]) -> list[str]:
    """The swept parameters whose values are all numbers."""
    out = []
    for k in swept_params(rows):
        vals = [(r.get("params") or {}).get(k) for r in rows if k in (r.get("params") or {})]
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals):
            out.append(k)
    return out


def _series(rows: Sequence[dict], param: str, metric: str, controller: str) -> dict[str, tuple]:
    """value label -> (mean, half-width, n) of ``metric`` (``success``: the rate [%] with its
    Wilson interval as (mean, (lo, hi)))."""
    groups: dict[str, list[dict]] = {}
    for r in rows:
        params = r.get("params") or {}
        if r["controller"] == controller and param in params:
            groups.setdefault(json.dumps(params[param], sort_keys=True), []).append(r)
    out = {}
    for key, members in groups.items():
        if metric == "success":
            k = sum(r["status"] == "reached_goal" for r in members)
            # seeds that repeated one run: no interval (it would be over copies of one run)
            lo, hi = (k / len(members),) * 2 if identical_across_seeds(members) else wilson_interval(k, len(members))
            out[key] = (100.0 * k / len(members), (100.0 * lo, 100.0 * hi), len(members))
        else:
            vals = [float(r["metrics"][metric]) for r in members if r["status"] == "reached_goal"
                    and (r.get("metrics") or {}).get(metric) is not None]
            mean, half = mean_ci(vals)
            if mean is not None:
                out[key] = (mean, half, len(vals))
    return out


def plot_metric_vs_param(rows: Sequence[dict], param: str, metric: str, path: Path,
                         formats: Sequence[str] = FIGURE_FORMATS) -> Path | None:
    """Mean ``metric`` with its 95 % interval (``success``: the rate with its Wilson interval)
    against ``param``, one line per controller. Numbers on a numeric axis, other values (names,
    lists) as categories; controllers whose results coincide are drawn dashed and hollow over
    each other and named in the legend ("bug2_any = bug2"); other swept parameters are pooled."""
    plt = _pyplot()
    colors = controller_colors(rows)
    values = [(r.get("params") or {}).get(param) for r in rows if param in (r.get("params") or {})]
    numeric = bool(values) and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)
    order = sorted({json.dumps(v, sort_keys=True) for v in values},
                   key=(lambda k: float(json.loads(k))) if numeric else (lambda k: k))
    if len(order) < 2:
        return None
    x_of = {k: (float(json.loads(k)) if numeric else float(i)) for i, k in enumerate(order)}
    series = {c: _series(rows, param, metric, c) for c in colors}
    series = {c: s for c, s in series.items() if s}
    if not series:
        return None
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    drawn: dict[str, str] = {}   # controller -> the one it coincides with
    m = len(series)
    span = (max(x_of.values()) - min(x_of.values())) or 1.0
    for j, (c, s) in enumerate(series.items()):
        same = next((d for d in drawn if drawn[d] == d and _same_series(series[d], s)), None)
        drawn[c] = same or c
        keys = [k for k in order if k in s]
        # categories: dodge the controllers apart; numbers: a nudge of 0.6 % of the axis
        shift = _dodge(j, m, 0.5) if not numeric else _dodge(j, m, 0.025 * span) if m > 1 else 0.0
        xs = np.array([x_of[k] for k in keys]) + shift
        ys = np.array([s[k][0] for k in keys])
        if metric == "success":
            err = np.array([[s[k][0] - s[k][1][0] for k in keys], [s[k][1][1] - s[k][0] for k in keys]])
        else:
            err = np.array([s[k][1] or 0.0 for k in keys])
        color = mpl_color(colors[c])
        label = c if same is None else f"{c} = {same} (same results)"
        style = {"ls": "-", "mfc": color} if same is None else {"ls": "--", "mfc": "white"}
        ax.errorbar(xs, ys, yerr=err, marker="o", ms=5, capsize=3, color=color, mec=color, lw=1.4,
                    label=label, zorder=3 + (same is not None), **style)
    label = METRIC_LABELS.get(metric, metric.replace("_", " "))
    ax.set_xlabel(param)
    ax.set_ylabel(label)
    if not numeric:
        ax.set_xticks([x_of[k] for k in order])
        ax.set_xticklabels([_value_label(json.loads(k)) for k in order], rotation=20 if len(order) > 4 else 0,
                           ha="right" if len(order) > 4 else "center", fontsize=8)
    if metric == "success":
        ax.set_ylim(-3, 103)
    others = [p for p in swept_params(rows) if p != param]
    note = "successful runs" if metric != "success" else "95 % Wilson interval"
    pooled = f"; pooled over {', '.join(others)}" if others else ""
    name = label.split(" [")[0]
    ax.set_title(f"{name[0].upper() + name[1:]} vs {param} ({note}{pooled})", fontsize=10)
    ax.grid(alpha=0.3)
    _series_legend(ax, ax.get_legend_handles_labels()[0], title="controller")
    return _finish(fig, path, formats)


def _same_series(a: dict[str, tuple], b: dict[str, tuple]) -> bool:
    if a.keys() != b.keys():
        return False
    for k in a:
        (ma, ha, na), (mb, hb, nb) = a[k], b[k]
        if na != nb or not math.isclose(ma, mb, rel_tol=1e-9, abs_tol=1e-9):
            return False
        if (ha is None) != (hb is None):
            return False
        if ha is not None and not np.allclose(np.asarray(ha, dtype=float), np.asarray(hb, dtype=float),
                                             rtol=1e-9, atol=1e-9):
            return False
    return True

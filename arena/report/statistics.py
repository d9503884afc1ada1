"""Statistics of batch results: success rates with Wilson intervals, means with Student-t
intervals, medians, and the summary of each scenario x controller x parameter values.

>>> round(t_quantile_975(9), 3), round(wilson_interval(8, 10)[0], 3)
(2.262, 0.49)
>>> m, half = mean_ci([1.0, 2.0, 3.0])
>>> m, round(half, 3)
(2.0, 2.484)
"""

from __future__ import annotations

import json
import math
from typing import Any, Sequence

from ..batch import FAILED_STATUSES

__all__ = ["t_quantile_975", "mean_ci", "wilson_interval", "median", "params_key", "summarize",
           "identical_across_seeds"]

# Student t 0.975 quantiles for 1..30 degrees of freedom (the usual table)
_T975 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
         2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
         2.052, 2.048, 2.045, 2.042)
_Z975 = 1.959963984540054


def t_quantile_975(df: int) -> float:
    """The 0.975 quantile of Student's t with ``df`` degrees of freedom (table; beyond 30 the
    Cornish-Fisher expansion, within 1e-4)."""
    if df < 1:
        return math.inf
    if df <= len(_T975):
        return _T975[df - 1]
    z = _Z975
    return z + (z ** 3 + z) / (4 * df) + (5 * z ** 5 + 16 * z ** 3 + 3 * z) / (96 * df ** 2)


def mean_ci(values: Sequence[float]) -> tuple[float | None, float | None]:
    """Mean and half-width of its 95 % Student-t interval (None, None for no values)."""
    vals = [float(v) for v in values if v is not None and math.isfinite(float(v))]
    if not vals:
        return None, None
    n = len(vals)
    mean = sum(vals) / n
    if n == 1:
        return mean, None
    sd = math.sqrt(sum((v - mean) ** 2 for v in vals) / (n - 1))
    return mean, t_quantile_975(n - 1) * sd / math.sqrt(n)


def wilson_interval(k: int, n: int) -> tuple[float, float]:
    """95 % Wilson score interval of a proportion k/n."""
    if n == 0:
        return 0.0, 1.0
    z = _Z975
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    lo = 0.0 if k == 0 else max(0.0, centre - half)   # exact at the ends, not 1e-17 off
    hi = 1.0 if k == n else min(1.0, centre + half)
    return lo, hi


def median(values: Sequence[float]) -> float | None:
    vals = sorted(float(v) for v in values if v is not None)
    if not vals:
        return None
    n = len(vals)
    return vals[n // 2] if n % 2 else 0.5 * (vals[n // 2 - 1] + vals[n // 2])


def params_key(row: dict) -> tuple:
    return tuple(sorted((k, json.dumps(v, sort_keys=True)) for k, v in (row.get("params") or {}).items()))


def identical_across_seeds(rows: Sequence[dict]) -> bool:
    """Do the rows repeat one run? Several seeds, and per scenario (and parameter values)
    every seed gave the same status and metrics: nothing in the runs depends on the seed (no
    sensor noise, no ``randomize:``), so an interval over them would describe one run.

    >>> a = {"scenario": "s", "seed": 1, "status": "reached_goal", "metrics": {"path_length": 3.0}}
    >>> identical_across_seeds([a, {**a, "seed": 2}]), identical_across_seeds([a, {**a, "seed": 2, "metrics": {}}])
    (True, False)
    """
    if len({r.get("seed") for r in rows}) < 2:
        return False
    runs: dict[tuple, set[str]] = {}
    for r in rows:
        key = (r.get("scenario"), params_key(r))
        runs.setdefault(key, set()).add(json.dumps([r.get("status"), r.get("metrics")], sort_keys=True, default=str))
    return all(len(v) == 1 for v in runs.values())


def summarize(rows: Sequence[dict], by_group: bool = False) -> list[dict[str, Any]]:
    """One summary per scenario x controller x parameter values, in the rows' order (with
    ``by_group``: per scenario group x controller, pooling the group's scenarios and values).

    Success means status ``reached_goal``; path length and time to goal are over the
    successful runs (a failed run's path says nothing about the path to the goal);
    collisions over every completed run; ``failed`` counts runs that raised, were killed
    or crashed; ``identical``: the seeds repeated one run (:func:`identical_across_seeds`),
    ``distinct`` of them (a group pools several scenarios and parameter values).
    """
    groups: dict[tuple, list[dict]] = {}
    for row in rows:
        if by_group:
            if row.get("group") is not None:
                groups.setdefault((row["group"], row["controller"], ()), []).append(row)
        else:
            groups.setdefault((row["scenario"], row["controller"], params_key(row)), []).append(row)
    out = []
    for (scenario, controller, _), members in groups.items():
        ok = [r for r in members if r["status"] == "reached_goal"]
        completed = [r for r in members if r["status"] not in FAILED_STATUSES]
        lo, hi = wilson_interval(len(ok), len(members))

        def metric(rs, name):
            return [r.get("metrics", {}).get(name) for r in rs if r.get("metrics", {}).get(name) is not None]

        path = metric(ok, "path_length")
        ttg = metric(ok, "time_to_goal")
        coll = metric(completed, "collisions")
        out.append({
            "scenario": scenario, "controller": controller,
            "params": {} if by_group else dict(members[0].get("params") or {}),
            "runs": len(members), "reached": len(ok), "failed": len(members) - len(completed),
            "identical": identical_across_seeds(members),
            "distinct": len({(r.get("scenario"), params_key(r)) for r in members}),
            "success": len(ok) / len(members), "success_ci": (lo, hi),
            "path_length": mean_ci(path), "path_length_median": median(path),
            "time_to_goal": mean_ci(ttg), "time_to_goal_median": median(ttg),
            "collisions": mean_ci(coll),
            "path_length_n": len(path), "time_to_goal_n": len(ttg), "collisions_n": len(coll),
        })
    return out

"""One run (or one pre-run check) in this process, as a row that never raises.

:func:`run_cell` runs a cell of an experiment and :func:`run_check` builds a controller or a
scenario before the batch; every failure becomes a row with a status (``error``, and
``wall_timeout`` or ``crashed`` from the worker process running it, :mod:`.worker`) instead of
an exception.
"""

from __future__ import annotations

import os
import time
import traceback
from pathlib import Path
from typing import Any

from ..config.scenario import load_scenario
from ..controller import load_controller
from ..errors import ConfigError, ControllerError
from ..sim import Simulation, load
from .tournament import match_outcome

__all__ = ["FAILED_STATUSES", "run_cell", "run_check", "exception_text"]

#: Statuses of a run that gave no result: the run raised, hung past its limit, or its worker died.
FAILED_STATUSES = ("error", "wall_timeout", "crashed")


def _metric(name: str, robot: dict, result: dict) -> Any:
    if name.startswith("events."):
        kind = name.split(".", 1)[1]
        return sum(1 for e in result["events"] if e.get("type") == kind and e.get("robot", robot["_name"]) == robot["_name"])
    if name in ("sim_time", "steps"):
        return result[name]
    if name == "clipped_steps":   # written only for a robot some limit acted on
        return robot.get(name, 0)
    return robot.get(name)


def run_cell(task: dict) -> dict:
    """Run one cell in this process; never raises (a failure becomes an ``error`` row).

    Returns ``{"row": {...}, "result": RunResult.to_dict(wall_time=False) or None,
    "trajectories": {robot: (N, 4) array} or None}``. A tournament match (``task["match"]``:
    the controllers of the two sides) adds its outcome to the row: ``a_side``, ``b_side``,
    ``winner``, ``reason``, ``score_a``, ``score_b`` (:func:`arena.batch.tournament.match_outcome`).
    """
    start = time.perf_counter()
    path = task["scenario_path"]
    if not os.path.exists(path) and os.path.exists(task.get("scenario_rel_cwd", "")):
        path = task["scenario_rel_cwd"]   # a Dask worker on another machine, in its checkout
    try:
        sim = load(path, seed=task["seed"], overrides=task["overrides"])
        res = sim.run()
    except BaseException as exc:  # noqa: BLE001 - anything a controller or scenario raises
        if isinstance(exc, KeyboardInterrupt):
            raise
        row = {"status": "error", "error": exception_text(exc), "traceback": _traceback_text(exc),
               "wall_time": time.perf_counter() - start}
        return {"row": row, "result": None, "trajectories": None}
    result = res.to_dict(wall_time=False)
    names = list(res.robots)
    controlled = names if task["apply_to"] == "all" else names[:1]
    per_robot = {}
    for name in controlled:
        robot = dict(result["robots"][name], _name=name)
        per_robot[name] = {"status": robot["status"],
                           **{m: _metric(m, robot, result) for m in task["metrics"] if m != "status"}}
    main = per_robot[controlled[0]]
    errors = [result["robots"][n].get("error") for n in controlled if result["robots"][n].get("error")]
    row = {"robot": controlled[0], "status": main["status"],
           "error": _last_line(errors[0]) if errors else None,
           "metrics": {k: v for k, v in main.items() if k != "status"}}
    if len(controlled) > 1:
        row["robots"] = per_robot
    if task.get("match"):
        # a match is as failed as its worst player: a side whose controller raised is no result
        failed = [p["status"] for p in per_robot.values() if p["status"] in FAILED_STATUSES]
        if failed:
            row["status"] = failed[0]
        outcome = match_outcome(sim, res, task["match"])
        row.update({k: outcome[k] for k in ("a_side", "b_side", "winner", "reason", "score_a", "score_b")})
    row["wall_time"] = time.perf_counter() - start
    traj = {n: r.trajectory for n, r in res.robots.items()} if task["trajectory"] else None
    return {"row": row, "result": result, "trajectories": traj}


def exception_text(exc: BaseException) -> str:
    """``"Type: message"`` of any exception, even one whose ``__str__`` raises."""
    try:
        message = str(exc)
    except BaseException:  # noqa: BLE001 - a user's exception may break anything
        message = "<the exception's message could not be read>"
    return f"{type(exc).__name__}: {message}" if message else type(exc).__name__


def _traceback_text(exc: BaseException) -> str:
    try:
        return "".join(traceback.format_exception(exc)).strip()
    except BaseException:  # noqa: BLE001
        return "".join(traceback.format_tb(exc.__traceback__)).strip() + "\n" + exception_text(exc)


def run_check(task: dict) -> dict:
    """A pre-run check in this process: construct a controller, or build a scenario with it.

    ``task["check"]`` is ``"controller"`` (``ref``, ``params``, ``base_dir``) or
    ``"scenario"`` (``scenario_path``, ``overrides``: the Simulation is built, which calls the
    controllers' ``reset``, and not stepped). Returns ``{"row": {"status": "ok"}}`` or a
    failed row: ``status`` "error" with ``error`` and ``kind``: "config" (a ConfigError),
    "controller" (a ControllerError: cannot import, bad params) or "raised" (anything else).
    """
    start = time.perf_counter()
    try:
        if task["check"] == "controller":
            load_controller(task["ref"], task["params"], base_dir=Path(task["base_dir"]))
        else:
            sim = Simulation(load_scenario(task["scenario_path"], task["overrides"]))
            # a controller whose __init__ or reset raised ends its robot (the run would go on
            # without it): as a pre-run check, that fails the cell
            faulty = [r for r in sim.robots if r.status == "error"]
            if faulty:
                return {"row": {"status": "error", "kind": "raised", "error": faulty[0].error or faulty[0].reason,
                                "wall_time": time.perf_counter() - start}, "result": None, "trajectories": None}
    except BaseException as exc:  # noqa: BLE001 - user code may raise anything
        if isinstance(exc, KeyboardInterrupt):
            raise
        kind = "config" if isinstance(exc, ConfigError) else "controller" if isinstance(exc, ControllerError) else "raised"
        message = exception_text(exc) if kind == "raised" else _safe_str(exc)
        return {"row": {"status": "error", "kind": kind, "error": message,
                        "wall_time": time.perf_counter() - start}, "result": None, "trajectories": None}
    return {"row": {"status": "ok", "wall_time": time.perf_counter() - start}, "result": None, "trajectories": None}


def _safe_str(exc: BaseException) -> str:
    try:
        return str(exc)
    except BaseException:  # noqa: BLE001
        return exception_text(exc)


def _last_line(text: str) -> str:
    lines = [ln for ln in text.strip().splitlines() if ln.strip()]
    return lines[-1].strip() if lines else text


def _failed(status: str, message: str, wall: float = 0.0) -> dict:
    return {"row": {"status": status, "error": message, "wall_time": wall}, "result": None,
            "trajectories": None}

"""An experiment's pre-run checks, run in worker processes under a time limit.

Before a batch starts, every controller is constructed with its params (and with each
swept value), and every scenario is built with every controller on its robots (not
stepped), so a bad experiment fails before any run. These checks run user code (a
controller's ``__init__`` and ``reset``), so they run like the runs do: in child processes,
each bounded in wall-clock time (:data:`arena.batch.engines.CHECK_TIME_LIMIT`).

What a failed check means:

- a :class:`~arena.errors.ConfigError` or :class:`~arena.errors.ControllerError` (a missing
  sensor, bad params, a module that does not import) is an error of the experiment file,
  raised with its key path and line, as before any run;
- anything else (``reset`` raising, a check that hangs past its limit or kills its worker)
  fails the cells it concerns: they are recorded with the check's status and error, not
  run, and the rest of the batch goes on (:func:`failure_for`).

Errors are raised in the order the checks were declared, so the first problem in the file
is the one reported, whatever order the workers finished in.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable

from ..config.schema import Ctx
from .engines import CHECK_TIME_LIMIT, run_checks

__all__ = ["PreRunChecks", "failure_for"]

_HINT = "(a controller can bring its own robot: `model: robot.yaml` in the experiment, --model for arena compare)"


class PreRunChecks:
    """Checks declared in order, run together by :meth:`run`."""

    def __init__(self, base_dir: Path) -> None:
        self.base_dir = base_dir
        self._items: list[tuple[str, Any, Ctx, dict]] = []

    def controller(self, name: str, ref: str, params: dict, ctx: Ctx, sweep: tuple | None = None) -> None:
        """Construct controller ``name`` (``ref``) with ``params`` (and ``sweep``: the swept value in them)."""
        task = {"check": "controller", "ref": ref, "params": params, "base_dir": str(self.base_dir)}
        self._items.append(("controller", task, ctx, {"controller": name, "scenario": None,
                                                      "sweep": list(sweep) if sweep else None, "ref": ref}))

    def scenario(self, controller: str, scenario: str, path: Path, overrides: dict, ctx: Ctx) -> None:
        """Build scenario file ``path`` (``scenario``: as rows name it) with ``overrides``, which put
        controller ``controller`` (and its robot model) on its robots."""
        task = {"check": "scenario", "scenario_path": str(path), "overrides": overrides}
        self._items.append(("scenario", task, ctx, {"controller": controller, "scenario": scenario, "sweep": None}))

    def local(self, check: Callable[[], None]) -> None:
        """A check without user code, run in this process in its turn (it raises ConfigError)."""
        self._items.append(("local", check, Ctx(), {}))

    def run(self, time_limit: float = CHECK_TIME_LIMIT, workers: int | None = None) -> list[dict]:
        """Run every check; raise the first configuration error, return the cell failures.

        A failure is ``{"controller", "scenario" (None: every scenario), "sweep" ([key, value]
        or None), "status", "error", "file", "key", "line"}``.
        """
        remote = [item for item in self._items if item[0] != "local"]
        rows = iter(run_checks([task for _, task, _, _ in remote], workers=workers, time_limit=time_limit))
        failures: list[dict] = []
        for kind, task, ctx, info in self._items:
            if kind == "local":
                task()
                continue
            row = next(rows)
            status = row.get("status")
            if status == "ok":
                continue
            message = row.get("error") or status
            if status == "error" and row.get("kind") in ("config", "controller"):
                if kind == "scenario":
                    raise ctx.error(f"cannot drive {info['scenario']}: {message} {_HINT}")
                raise ctx.error(message)
            if status == "error" and kind == "controller":   # a constructor may reject its params in any way
                raise ctx.error(f"constructing {info['ref']} failed: {message}")
            what = (f"building {info['scenario']} with controller {info['controller']!r}" if kind == "scenario"
                    else f"constructing controller {info['controller']!r}")
            failures.append({"controller": info["controller"], "scenario": info["scenario"], "sweep": info["sweep"],
                             "status": status, "error": f"pre-run check failed ({what}): {message}",
                             "file": ctx.file, "key": ctx.path or None, "line": ctx.line})
        return failures


def failure_for(controllers: tuple[str, ...], scenario: str, sweep: tuple, failures: list[dict]) -> dict | None:
    """The first check failure that concerns a cell: one of its ``controllers`` (both sides
    of a match), its ``scenario`` file (as rows name it), one of its ``sweep`` values
    (``((key, value), ...)``); or None."""
    for f in failures:
        if f["controller"] not in controllers:
            continue
        if f["scenario"] is not None and f["scenario"] != scenario:
            continue
        if f["sweep"] is not None and tuple(f["sweep"]) not in sweep:
            continue
        return f
    return None

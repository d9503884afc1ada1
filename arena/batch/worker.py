"""One run, and the child processes that run them in isolation.

:func:`run_cell` runs a cell in the current process and never raises. A
:class:`WorkerProcess` is a persistent child process running one cell at a time under a
wall-clock limit: a run past it kills the child, a child that dies is replaced, and both
become failed results (``wall_timeout``, ``crashed``) instead of exceptions. Children are
forked from a warm, single-threaded parent when possible, else started cold.
"""

from __future__ import annotations

import atexit
import ctypes
import os
import pickle
import select
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time
import traceback
from pathlib import Path
from typing import Any, Sequence

from ..config.scenario import load_scenario
from ..controller import load_controller
from ..errors import ConfigError, ControllerError
from ..sim import Simulation, load
from .tournament import match_outcome

__all__ = ["FAILED_STATUSES", "run_cell", "run_check", "WorkerProcess", "die_with_parent", "exception_text"]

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


# --------------------------------------------------------------------- isolated workers

_HEADER = struct.Struct("<Q")


def _send(fh, obj: Any) -> None:
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    fh.write(_HEADER.pack(len(data)) + data)
    fh.flush()


def _recv_blocking(fh) -> Any:
    head = fh.read(_HEADER.size)
    if len(head) < _HEADER.size:
        return None
    (n,) = _HEADER.unpack(head)
    data = b""
    while len(data) < n:
        chunk = fh.read(n - len(data))
        if not chunk:
            return None
        data += chunk
    return pickle.loads(data)


def _child_main() -> None:
    """The worker process: run the tasks read from stdin, answer on (the original) stdout."""
    out = os.fdopen(os.dup(1), "wb")
    inp = os.fdopen(os.dup(0), "rb")
    os.dup2(2, 1)                       # a controller's print() must not corrupt the protocol
    devnull = os.open(os.devnull, os.O_RDONLY)
    os.dup2(devnull, 0)
    signal.signal(signal.SIGINT, signal.SIG_IGN)   # the parent decides when to stop
    init = _recv_blocking(inp)
    if init is None:
        return
    die_with_parent(init.get("parent", os.getppid()))
    for entry in reversed(init.get("sys_path", [])):
        if entry not in sys.path:
            sys.path.insert(0, entry)
    if init.get("cwd"):
        os.chdir(init["cwd"])
    _serve(inp, out)


def _serve(inp, out) -> None:
    _send(out, ("ready", os.getpid()))
    while True:
        task = _recv_blocking(inp)
        if task is None:
            return
        _send(out, ("done", run_check(task) if task.get("check") else run_cell(task)))


_PR_SET_PDEATHSIG = 1


def die_with_parent(parent: int, *, use_prctl: bool = True, interval: float = 0.5) -> str:
    """Make this (child) process end when ``parent`` does, even if it is busy in a hung run.

    On Linux the kernel sends SIGKILL on the parent's death (``prctl(PR_SET_PDEATHSIG)``,
    tied to the parent thread that started the child). Everywhere, and as a second line on
    Linux, a daemon thread checks every ``interval`` seconds that the parent is still this
    process's parent (an orphan is re-parented) and ends the process otherwise. Returns the
    mechanism in use (``"prctl"`` or ``"watch"``).
    """
    how = "watch"
    if use_prctl and sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            if libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0) == 0:
                how = "prctl"
        except (OSError, AttributeError):   # no libc prctl here: the watch alone
            pass
    if os.getppid() != parent:     # the parent died before the signal was armed
        os._exit(70)

    def watch() -> None:
        while True:
            time.sleep(interval)
            if os.getppid() != parent:
                os._exit(70)

    threading.Thread(target=watch, name="arena-parent-watch", daemon=True).start()
    return how


_PARENT_FDS: set[int] = set()     # our ends of the forked workers' pipes (a new child closes them)


class _ForkedProc:
    """A worker forked from this process, with the part of the Popen interface WorkerProcess uses.

    Forking the parent, which has already imported arena and built every scenario once (the
    experiment's preflight), gives a warm worker in milliseconds instead of a cold start of
    about a second. Only done while this process has a single thread (fork is unsafe with
    threads); replacements for killed or crashed workers are spawned cold.
    """

    def __init__(self, log) -> None:
        r_task, w_task = os.pipe()
        r_res, w_res = os.pipe()
        sys.stdout.flush()
        sys.stderr.flush()
        parent = os.getpid()
        pid = os.fork()
        if pid == 0:  # pragma: no cover - the child (coverage does not follow os.fork)
            code = 0
            try:
                os.setsid()           # its own process group: Ctrl-C is the parent's business
                die_with_parent(parent)
                for fd in _PARENT_FDS | {w_task, r_res}:
                    try:
                        os.close(fd)
                    except OSError:
                        pass
                signal.signal(signal.SIGINT, signal.SIG_IGN)
                signal.signal(signal.SIGTERM, signal.SIG_DFL)
                os.dup2(log.fileno(), 1)
                os.dup2(log.fileno(), 2)
                devnull = os.open(os.devnull, os.O_RDONLY)
                os.dup2(devnull, 0)
                _serve(os.fdopen(r_task, "rb"), os.fdopen(w_res, "wb"))
            except BaseException:  # noqa: BLE001 - report, then leave without running atexit
                traceback.print_exc()
                code = 70
            finally:
                os._exit(code)
        os.close(r_task)
        os.close(w_res)
        _PARENT_FDS.update((w_task, r_res))
        self.pid = pid
        self.stdin = os.fdopen(w_task, "wb")
        self.stdout = os.fdopen(r_res, "rb")
        self.returncode: int | None = None
        self._fds = (w_task, r_res)

    def poll(self) -> int | None:
        if self.returncode is None:
            try:
                pid, status = os.waitpid(self.pid, os.WNOHANG)
            except ChildProcessError:
                self.returncode = -1
                return self.returncode
            if pid:
                self.returncode = os.waitstatus_to_exitcode(status)
                self._release()
        return self.returncode

    def wait(self, timeout: float | None = None) -> int:
        deadline = None if timeout is None else time.monotonic() + timeout
        while self.poll() is None:
            if deadline is not None and time.monotonic() > deadline:
                raise subprocess.TimeoutExpired(f"worker {self.pid}", timeout or 0.0)
            time.sleep(0.002)
        return self.returncode  # type: ignore[return-value]

    def _release(self) -> None:
        for fh in (self.stdin, self.stdout):
            try:
                fh.close()
            except OSError:
                pass
        _PARENT_FDS.difference_update(self._fds)


def _can_fork() -> bool:
    return (sys.platform.startswith("linux") and threading.active_count() == 1
            and os.environ.get("ARENA_BATCH_START", "fork") != "spawn")


#: Idle workers the pre-run checks of an experiment leave for the batch that follows (they
#: have imported the controllers and built each scenario once); at most one per core.
_WARM: list["WorkerProcess"] = []


def _keep_warm(workers: Sequence["WorkerProcess"]) -> None:
    for wp in workers:
        if wp.alive() and len(_WARM) < (os.cpu_count() or 1):
            _WARM.append(wp)
        else:
            wp.close()


def _close_warm() -> None:
    while _WARM:
        _WARM.pop().close()


atexit.register(_close_warm)


def _prefork(n: int) -> list["WorkerProcess"]:
    """``n`` idle workers: warm ones the checks left, then forks of this process, or none
    of the latter when forking is not safe here (the engines then spawn their own)."""
    started: list[WorkerProcess] = []
    while _WARM and len(started) < n:
        wp = _WARM.pop()
        if wp.alive() and wp.cwd == os.getcwd():
            started.append(wp)
        else:
            wp.close()
    if len(started) == n or not _can_fork():
        return started
    forked: list[WorkerProcess] = []
    try:
        for _ in range(n - len(started)):
            wp = WorkerProcess(fork=True)
            wp._start()
            forked.append(wp)
    except (OSError, _Crashed, _Timeout):
        for wp in forked:
            wp.kill()
        return started
    return started + forked


class _Timeout(Exception):
    pass


class _Crashed(Exception):
    pass


class WorkerProcess:
    """A persistent child process running one task at a time with a wall-clock limit.

    A run past its limit kills the process (and its process group); a process that dies is
    restarted for the next task. Both give a failed result instead of an exception.
    """

    START_TIMEOUT = 300.0

    def __init__(self, fork: bool = False) -> None:
        self.proc: subprocess.Popen | _ForkedProc | None = None
        self.log = tempfile.TemporaryFile()
        self._buf = b""
        self.fork = fork
        self.cwd = os.getcwd()          # where its runs resolve relative paths

    def alive(self) -> bool:
        """Whether the child process is running (idle or busy)."""
        return self.proc is not None and self.proc.poll() is None

    def _start(self) -> None:
        self.cwd = os.getcwd()
        self.log.seek(0)
        self.log.truncate()
        self._buf = b""
        if self.fork:
            self.fork = False         # a replacement is spawned: by then threads exist
            self.proc = _ForkedProc(self.log)
        else:
            self.proc = subprocess.Popen(
                [sys.executable, "-c", "from arena.batch.worker import _child_main; _child_main()"],
                stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self.log, start_new_session=True)
            _send(self.proc.stdin, {"sys_path": [p for p in sys.path if p], "cwd": os.getcwd(),
                                    "parent": os.getpid()})
        kind, _ = self._read(time.monotonic() + self.START_TIMEOUT)
        if kind != "ready":  # pragma: no cover - protocol guard
            raise _Crashed(f"worker answered {kind!r} instead of 'ready'")

    def _read_bytes(self, n: int, deadline: float) -> bytes:
        assert self.proc is not None and self.proc.stdout is not None
        fd = self.proc.stdout.fileno()
        while len(self._buf) < n:
            left = deadline - time.monotonic()
            if left <= 0:
                raise _Timeout()
            ready, _, _ = select.select([fd], [], [], min(left, 1.0))
            if not ready:
                continue
            chunk = os.read(fd, max(65536, n - len(self._buf)))
            if not chunk:
                raise _Crashed(self._death())
            self._buf += chunk
        data, self._buf = self._buf[:n], self._buf[n:]
        return data

    def _read(self, deadline: float) -> Any:
        (n,) = _HEADER.unpack(self._read_bytes(_HEADER.size, deadline))
        return pickle.loads(self._read_bytes(n, deadline))

    def _death(self) -> str:
        assert self.proc is not None
        try:
            code = self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:  # pragma: no cover
            self.kill()
            code = self.proc.returncode
        self.log.seek(0)
        tail = self.log.read()[-2000:].decode("utf-8", "replace").strip()
        what = f"killed by signal {-code}" if code is not None and code < 0 else f"exit code {code}"
        self.proc = None
        return f"worker process died ({what})" + (f": {_last_line(tail)}" if tail else "")

    def run(self, task: dict, time_limit: float | None = None) -> dict:
        """Run ``task`` in the child; failures come back as ``crashed``/``wall_timeout`` results."""
        limit = task.get("time_limit") if time_limit is None else time_limit
        start = time.monotonic()
        try:
            if self.proc is None or self.proc.poll() is not None:
                self._start()
            assert self.proc is not None
            start = time.monotonic()
            try:
                _send(self.proc.stdin, task)
            except (BrokenPipeError, OSError):
                raise _Crashed(self._death()) from None
            kind, payload = self._read(start + (limit if limit else 1e12))
            return payload
        except _Timeout:
            self.kill()
            return _failed("wall_timeout", f"run exceeded its wall-clock limit of {limit:g} s; worker killed",
                           time.monotonic() - start)
        except _Crashed as exc:
            self.proc = None
            return _failed("crashed", str(exc), time.monotonic() - start)
        except OSError as exc:   # the worker could not even start (no memory, no processes...)
            self.kill()
            return _failed("crashed", f"cannot start a worker process: {exc}", time.monotonic() - start)

    def kill(self) -> None:
        proc, self.proc = self.proc, None
        if proc is None:
            return
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:  # pragma: no cover
            pass

    def close(self) -> None:
        """Stop an idle worker (it holds nothing unsaved, so it is not waited for)."""
        proc = self.proc
        if proc is None:
            return
        try:
            proc.stdin.close()
        except OSError:
            pass
        self.kill()
        self.log.close()

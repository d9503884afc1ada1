"""The child processes that run cells in isolation.

A :class:`WorkerProcess` is a persistent child process running one cell at a time under a
wall-clock limit: a run past it kills the child, a child that dies is replaced, and both
become failed results (``wall_timeout``, ``crashed``) instead of exceptions. Children are
forked from a warm, single-threaded parent when possible (:class:`_ForkedProc`, and the
warm ones kept in :mod:`.pool`), else started cold. What a child does is in :mod:`.child`,
the run itself in :mod:`.cell` (whose names this module also gives, as it always has).
"""

from __future__ import annotations

import os
import pickle
import select
import signal
import subprocess
import sys
import tempfile
import time
import traceback
from typing import Any

from .cell import FAILED_STATUSES, _failed, _last_line, exception_text, run_cell, run_check
from .child import _HEADER, _send, _serve, die_with_parent

__all__ = ["FAILED_STATUSES", "run_cell", "run_check", "WorkerProcess", "die_with_parent", "exception_text"]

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
                [sys.executable, "-c", "from arena.batch.child import _child_main; _child_main()"],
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

"""The worker process's side: read tasks, run them, answer; and end with the parent.

Parent and child speak pickles framed by their length (:func:`_send`, :func:`_recv_blocking`)
over the child's stdin and (the original) stdout. A cold child starts in :func:`_child_main`;
a forked one goes straight to :func:`_serve`. :func:`die_with_parent` makes a child end when
the process that started it does, even in the middle of a hung run.
"""

from __future__ import annotations

import ctypes
import os
import pickle
import signal
import struct
import sys
import threading
import time
from typing import Any

from .cell import run_cell, run_check

__all__ = ["die_with_parent"]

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

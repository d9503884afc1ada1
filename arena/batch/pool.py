"""Idle workers made before they are needed: the warm ones the pre-run checks leave for the
batch that follows, and forks of this process while forking is safe."""

from __future__ import annotations

import atexit
import os
import sys
import threading
from typing import Sequence

from .worker import WorkerProcess, _Crashed, _Timeout

__all__: list[str] = []   # used by arena.batch.engines and arena.batch.run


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

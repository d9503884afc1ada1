"""Where the cells run: local worker processes, or a Dask cluster (the same isolation)."""

from __future__ import annotations

import atexit
import logging
import os
import threading
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from typing import Callable, Sequence

from ..config.resources import install_command
from ..errors import ConfigError
from .cell import _failed
from .pool import _keep_warm, _prefork
from .worker import WorkerProcess, _ForkedProc

__all__ = ["run_checks"]   # the rest is used by arena.batch.run

#: Wall-clock bound of one pre-run check (building a scenario with a controller) [s].
CHECK_TIME_LIMIT = 60.0


def _run_retrying(wp: WorkerProcess, task: dict, stopped: threading.Event | None = None) -> dict:
    """``wp.run(task)``, again while its worker dies, up to ``task["retry_crashed"]`` crashes.

    ``task["crashes"]`` counts the crashes recorded for the cell before (a resumed batch);
    the row of a cell that crashed says how often (``crashes``).
    """
    crashes = task.get("crashes", 0)
    while True:
        payload = wp.run(task)
        if payload["row"].get("status") != "crashed":
            break
        crashes += 1
        if crashes > task.get("retry_crashed", 0) or (stopped is not None and stopped.is_set()):
            break
    if crashes:
        payload["row"]["crashes"] = crashes
    return payload


def _run_local(tasks: list[dict], workers: int, on_result: Callable[[dict, dict], None],
               prestarted: Sequence[WorkerProcess] = (), keep_warm: bool = False) -> None:
    local = threading.local()
    pool: list[WorkerProcess] = list(prestarted)
    spare = list(prestarted)
    lock = threading.Lock()
    stopped = threading.Event()

    def work(task: dict) -> dict | None:
        if stopped.is_set():
            return None
        wp = getattr(local, "wp", None)
        if wp is None:
            with lock:
                wp = local.wp = spare.pop() if spare else WorkerProcess()
                if wp not in pool:
                    pool.append(wp)
        return None if stopped.is_set() else _run_retrying(wp, task, stopped)

    ex = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="arena-batch")
    futures = {ex.submit(work, t): t for t in tasks}
    every = list(futures)
    try:
        for fut in as_completed(futures):
            payload = fut.result()
            task = futures.pop(fut)      # drop the payload once written: memory stays flat
            if payload is not None:
                on_result(task, payload)
    except BaseException:
        stopped.set()
        for fut in every:
            fut.cancel()
        with lock:
            for wp in pool:
                wp.kill()
        raise
    finally:
        ex.shutdown(wait=True, cancel_futures=True)
        if keep_warm and not stopped.is_set():
            # children forked by this thread outlive the pool's threads; spawned ones die with
            # the thread that started them (prctl), so they are not kept
            warm = [wp for wp in pool if isinstance(wp.proc, _ForkedProc)]
            _keep_warm(warm)
            pool = [wp for wp in pool if wp not in warm]
        for wp in pool:
            wp.close()


def run_checks(tasks: list[dict], workers: int | None = None, time_limit: float = CHECK_TIME_LIMIT) -> list[dict]:
    """Run pre-run checks (:func:`arena.batch.cell.run_check` tasks) in worker processes.

    Each check is bounded by ``time_limit`` seconds of wall clock; one that hangs or kills
    its worker comes back as a ``wall_timeout`` or ``crashed`` row instead of stalling or
    ending this process. Returns the rows in the order of ``tasks``. The workers, forked from
    this process, stay warm for the batch that follows (:func:`arena.batch.run.run_batch`).
    """
    if not tasks:
        return []
    rows: list[dict] = [{}] * len(tasks)
    numbered = [dict(t, id=str(i), time_limit=time_limit) for i, t in enumerate(tasks)]
    n = max(1, min(workers or os.cpu_count() or 1, len(tasks)))

    def done(task: dict, payload: dict) -> None:
        rows[int(task["id"])] = payload["row"]

    _run_local(numbered, n, done, _prefork(n), keep_warm=True)
    return rows


_DASK_LOCAL = threading.local()
_DASK_LOCK = threading.Lock()
_DASK_SPARE: list[WorkerProcess] = []   # warm children forked by this process, for in-process workers
_DASK_MINE: list[WorkerProcess] = []    # every child _dask_task started in this process
_DASK_STOP = threading.Event()           # set while an in-process cluster's batch is interrupted


def _dask_task(task: dict) -> dict:
    """Runs on a Dask worker: the same isolated child process as the local engine.

    Each worker thread keeps its child across tasks and batches (a child imports arena and
    warms its caches once). A worker in this very process (the LocalCluster
    :func:`_run_dask` starts) takes a child forked from the warm parent instead of
    spawning one cold.
    """
    wp = getattr(_DASK_LOCAL, "wp", None)
    if wp is None or wp not in _DASK_MINE:     # none yet, or closed with its batch's cluster
        with _DASK_LOCK:
            if _DASK_STOP.is_set():
                return _failed("crashed", "batch interrupted")
            wp = _DASK_SPARE.pop() if _DASK_SPARE else WorkerProcess()
            _DASK_MINE.append(wp)
        _DASK_LOCAL.wp = wp
    if _DASK_STOP.is_set():
        return _failed("crashed", "batch interrupted")
    return _run_retrying(wp, task, _DASK_STOP)


def _close_dask_children(kill: bool = False) -> None:
    with _DASK_LOCK:
        children = _DASK_MINE + _DASK_SPARE
        if not kill:
            _DASK_MINE.clear()
            _DASK_SPARE.clear()
    for wp in children:
        wp.kill() if kill else wp.close()


atexit.register(_close_dask_children)

# Scheduler and worker settings for the LocalCluster we start (a cluster of one's own can take
# them from a dask config file or DASK_* variables). The runs happen in child processes, so
# the workers' sampling profiler and GIL monitor would only take CPU from them, and so would
# the event-loop health check every 20 ms and the system monitor (for the dashboard) every
# 0.5 s: slower, they cut an idle cluster's CPU use from about 30 to 8 ms a second. The scheduler
# hands a worker its threads' runs and about one more (worker-saturation 1.1: two runs for a
# one-thread worker) and queues the rest, so a worker never waits for a round trip between
# two runs and runs of uneven length still balance as on the local engine's shared queue;
# with nothing assigned ahead, work stealing would only cost scheduler time.
_QUIET_WORKERS = {"distributed.worker.profile.enabled": False,
                  "distributed.admin.system-monitor.gil.enabled": False,
                  "distributed.admin.tick.interval": "1s",
                  "distributed.admin.system-monitor.interval": "10s",
                  "distributed.admin.system-monitor.disk": False,
                  "distributed.scheduler.worker-saturation": 1.1,
                  "distributed.scheduler.work-stealing": False}


def _local_cluster(workers: int):
    """A LocalCluster of ``workers`` single-thread workers in this process, on 127.0.0.1 TCP.

    The workers only hand runs to their child processes and wait on a pipe, so separate
    worker processes would add nothing to the isolation but their start-up (about 0.6 s of
    interpreters importing distributed) and a cold child per worker. TCP rather than the
    in-process transport keeps every task and result serialised as on a remote cluster.
    """
    import dask
    from distributed import LocalCluster
    with dask.config.set(_QUIET_WORKERS):
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=False, protocol="tcp://",
                            host="127.0.0.1", dashboard_address=None, memory_limit=0,
                            silence_logs=logging.ERROR)


def _run_dask(tasks: list[dict], workers: int, scheduler: str | None,
              on_result: Callable[[dict, dict], None], log: Callable[[str], None],
              prestarted: Sequence[WorkerProcess] = ()) -> None:
    try:
        from distributed import Client, as_completed as dask_completed
    except ImportError:
        for wp in prestarted:
            wp.close()
        raise ConfigError(f"needs the 'dask' extra: {install_command('dask')}", key="--engine dask") from None
    cluster = None
    if scheduler:
        client = Client(scheduler, timeout=60)
    else:
        _DASK_STOP.clear()
        with _DASK_LOCK:
            _DASK_SPARE.extend(prestarted)
        try:
            cluster = _local_cluster(workers)
            client = Client(cluster)
        except BaseException:
            if cluster is not None:
                cluster.close()
            _close_dask_children()
            raise
    futures: dict = {}
    try:
        log(f"dask: {client.scheduler.address}, {len(client.scheduler_info().get('workers', {}))} workers")
        stamp = f"{os.getpid()}-{time.time_ns()}"
        # one graph update for the whole batch instead of a message per run
        futs = client.map(_dask_task, tasks, key=[f"arena-{t['id']}-{stamp}" for t in tasks],
                          pure=False, retries=0)
        futures = dict(zip(futs, tasks))
        # the results are fetched by the client's event loop as they finish, while this
        # thread writes the previous ones
        for fut, result in dask_completed(futs, with_results=True, raise_errors=False):
            task = futures.pop(fut)
            if fut.status == "finished":
                payload = result
            else:   # a lost worker, a scheduler error...: (type, exception, traceback)
                exc = result[1] if isinstance(result, tuple) else result
                payload = _failed("crashed", f"dask: {exc.__class__.__name__}: {exc}")
            fut.release()
            on_result(task, payload)
    except BaseException:
        if cluster is not None:
            _DASK_STOP.set()
            _close_dask_children(kill=True)   # the runs in flight end now, not at their time limit
        client.cancel(list(futures), force=True)
        raise
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
            _close_dask_children()

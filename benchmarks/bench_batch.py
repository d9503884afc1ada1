"""Batch engine benchmark: speed-up with workers, per-run overhead, Dask versus local.

Two 24-run experiments (2 worlds x 2 controllers x 6 seeds), so that both regimes show:

* ``light``, the fixed-cost regime: one differential robot with a noisy 360-beam lidar
  (10 Hz) and a bump ring, 30 s simulated, heading-PID control towards a goal it cannot
  reach (a wall is in the way), so every run lasts the full 30 s: about 0.1 s of wall time
  a run, so engine start-up and per-task costs dominate;
* ``heavy``, a typical run: the same world with 10 such robots (each its own 360-beam
  lidar, all driven by the controller, crossing each other's paths) for 30 s simulated:
  about 1.5 s of wall time a run.

For each experiment it prints:

* the in-process baseline: load + run of one cell, and the load alone;
* the batch with 1 and with 2 local workers: wall time and the speed-up;
* the per-run overhead of the engine (process start shared over the runs, task transfer,
  result writing): (batch wall time with 1 worker - sum of in-worker run times) / runs,
  as a percentage of one run;
* the same batch on a 2-worker Dask LocalCluster as ``arena batch --engine dask`` starts it,
  and on an already running 2-worker LocalCluster of worker processes on 127.0.0.1 (as
  ``--scheduler`` reaches a cluster of one's own; its worker children are warm from a first
  batch), each as a ratio to the 2-worker local engine.

Each experiment is measured in a process of its own (``--only light|heavy``), as the CLI
runs one batch per process: the local engine and the Dask LocalCluster fork their warm
workers only from a single-threaded process, and a process that has run Dask keeps a
thread.

Run: ``.venv/bin/python benchmarks/bench_batch.py`` (about 2 minutes; the numbers depend on
the machine's load: run it when the machine is quiet).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import arena
from arena.batch import WorkerProcess, load_experiment, plan, read_results, run_batch

ROBOT = """{shape: {type: circle, radius: 0.18}, mass: 4.0,
  drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.15, max_wheel_speed: 20},
  sensors: [{name: pose, type: pose},
            {name: bump, type: bump_ring, count: 8, start_deg: 0, end_deg: 315},
            {name: lidar, type: lidar, beams: 360, fov_deg: 360, range: [0.05, 10], rate: 10,
             noise: {sigma: 0.01}}]}"""

WORLDS = {"room": "", "pillars": """
    - {type: circle, center: [4, 2], radius: 0.5}
    - {type: circle, center: [6, 6], radius: 0.5}
    - {type: rect, center: [3, 6], size: [1, 1], heading_deg: 30}"""}

CONTROLLERS = """
controllers:
  slow: {class: controllers.goto_pid:GotoPID, params: {speed: 0.3}}
  fast: {class: controllers.goto_pid:GotoPID, params: {speed: 0.6}}
"""


def _robots(n: int) -> str:
    if n == 1:
        return f"""  - name: r1
    model: {ROBOT}
    pose: [1, 4, 0]
    goal: [9.3, 4]
"""
    # a column of robots on the left, each heading for the mirror image of its start: they cross
    return "".join(f"""  - name: r{i + 1}
    model: {ROBOT}
    pose: [1, {0.7 + 0.7 * i:.1f}, 0]
    goal: [9.3, {0.7 + 0.7 * (n - 1 - i):.1f}]
""" for i in range(n))


def _write(tmp: Path, kind: str = "light") -> tuple[Path, Path]:
    """The experiment file of ``kind`` and a 4-run one (seed 1 only) on the same worlds."""
    robots = 1 if kind == "light" else 10
    for name, extra in WORLDS.items():
        (tmp / f"{kind}-{name}.yaml").write_text(f"""
max_time: 30
world:
  size: [10, 8]
  obstacles:
    - {{type: rect, center: [8, 4], size: [0.3, 7.6]}}{extra}
robots:
{_robots(robots)}""")
    scenarios = f"scenarios: [{', '.join(f'{kind}-{n}.yaml' for n in WORLDS)}]"
    apply_to = "apply_to: all\n" if robots > 1 else ""
    exp, warm = tmp / f"{kind}.yaml", tmp / f"{kind}-warm.yaml"
    exp.write_text(f"name: bench-batch-{kind}\n{scenarios}{CONTROLLERS}seeds: 1-6\n{apply_to}")
    warm.write_text(f"name: bench-batch-{kind}-warm\n{scenarios}{CONTROLLERS}seeds: [1]\n{apply_to}")
    return exp, warm


def _batch(exp, out: Path, label: str = "", **kw) -> tuple[float, list[dict]]:
    t0 = time.perf_counter()
    c0 = os.times()
    run_batch(exp, out, quiet=True, **kw)
    wall = time.perf_counter() - t0
    c1 = os.times()
    rows = read_results(out)
    cpu = (c1.children_user + c1.children_system) - (c0.children_user + c0.children_system)
    inside = sum(r["wall_time"] for r in rows) / len(rows)
    shown = {k: v for k, v in kw.items() if k != "scheduler"}
    print(f"  {shown}{label}: wall {wall:.2f} s; in-worker wall {inside:.3f} s/run; "
          + (f"worker CPU {cpu / len(rows):.3f} s/run; " if cpu else "")
          + f"load average {os.getloadavg()[0]:.2f}", flush=True)
    return wall, rows


def _metrics(rows: list[dict]) -> dict:
    return {r["id"]: (r["metrics"], r.get("robots")) for r in rows}


def section(kind: str) -> dict:
    """Measure one experiment in this (single-threaded, so far Dask-free) process."""
    import logging

    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        exp_file, warm_file = _write(tmp, kind)
        exp = load_experiment(exp_file)
        cells = plan(exp)
        n = len(cells)
        c = cells[0]
        arena.load(c.scenario_path, seed=c.seed, overrides=c.overrides).run()   # warm caches (numba)
        loads, runs = [], []
        for cell in cells[:: max(1, n // (4 if kind == "light" else 2))]:
            t0 = time.perf_counter()
            sim = arena.load(cell.scenario_path, seed=cell.seed, overrides=cell.overrides)
            t1 = time.perf_counter()
            sim.run()
            t2 = time.perf_counter()
            loads.append(t1 - t0)
            runs.append(t2 - t0)
        typical = statistics.median(runs)
        print(f"== {kind}: {exp.name}, {n} runs; cpu cores: {os.cpu_count()}, load average: "
              f"{os.getloadavg()[0]:.2f}")
        print(f"in-process: one 30-s simulated run (load + run) {typical:.3f} s, scenario load "
              f"{statistics.median(loads) * 1000:.1f} ms", flush=True)
        w1, rows1 = _batch(exp, tmp / "w1", workers=1)
        w2, rows2 = _batch(exp, tmp / "w2", workers=2)
        assert len(rows1) == len(rows2) == n
        inside = sum(r["wall_time"] for r in rows1)
        overhead = (w1 - inside) / n
        print(f"local engine: 1 worker {w1:.2f} s, 2 workers {w2:.2f} s -> speed-up {w1 / w2:.2f}x")
        print(f"per-run overhead, 1 worker: {overhead * 1000:.1f} ms = {100 * overhead / typical:.1f} % of a "
              f"run ({typical:.3f} s in-process); in-worker load + run {inside / n:.3f} s/run")
        res = {"kind": kind, "typical": typical, "w1": w1, "w2": w2, "overhead": overhead,
               "load": os.getloadavg()[0]}
        t0 = time.perf_counter()
        try:
            import distributed  # noqa: F401
        except ImportError:
            print("dask: not installed (pip install -e '.[dask]')")
            return res
        print(f"(import distributed: {time.perf_counter() - t0:.2f} s, paid once by an `arena batch --engine "
              "dask` process and left out of the Dask times below)")
        wd, rowsd = _batch(exp, tmp / "dask", " new LocalCluster", workers=2, engine="dask")
        assert len(rowsd) == n
        same = _metrics(rowsd) == _metrics(rows2)
        print(f"dask, new LocalCluster per batch (as `arena batch --engine dask`): {wd:.2f} s = {wd / w2:.2f}x "
              f"local; same metrics: {same}", flush=True)
        import dask
        from distributed import LocalCluster

        from arena.batch.engines import _QUIET_WORKERS
        with dask.config.set(_QUIET_WORKERS):
            cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                   dashboard_address=None, silence_logs=logging.ERROR)
        try:
            # the first batch on a new cluster starts each worker's child cold; measure the next
            warm = load_experiment(warm_file)
            _batch(warm, tmp / "dask-warmup", " running cluster, warm-up (4 runs)", workers=2, engine="dask",
                   scheduler=cluster.scheduler_address)
            wr, rowsr = _batch(exp, tmp / "dask-running", " running cluster", workers=2, engine="dask",
                               scheduler=cluster.scheduler_address)
        finally:
            cluster.close()
        same = _metrics(rowsr) == _metrics(rows2)
        print(f"dask, a running 2-worker LocalCluster (--scheduler), warm workers: {wr:.2f} s = {wr / w2:.2f}x "
              f"local; same metrics: {same}")
        res.update(dask_new=wd, dask_running=wr, load=os.getloadavg()[0])
        return res


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", choices=("light", "heavy"), help="measure one experiment, in this process")
    args = ap.parse_args()
    if args.only:
        res = section(args.only)
        print("RESULT " + json.dumps(res))
        return 0
    wp = WorkerProcess()
    t0 = time.perf_counter()
    wp._start()
    spawn = time.perf_counter() - t0
    wp.close()
    print(f"(workers are forked from the warm parent; a cold spawned worker, used for replacements "
          f"and on a remote Dask cluster, starts in {spawn:.2f} s)", flush=True)
    results = []
    for kind in ("light", "heavy"):
        proc = subprocess.run([sys.executable, __file__, "--only", kind], stdout=subprocess.PIPE, text=True)
        for line in proc.stdout.splitlines():
            if line.startswith("RESULT "):
                results.append(json.loads(line[7:]))
            else:
                print(line)
        if proc.returncode:
            return proc.returncode
    print("\nsummary (wall s for 24 runs; Dask as a ratio to 2 local workers)")
    print(f"{'':8}{'run s':>7}{'1 worker':>10}{'2 workers':>11}{'speed-up':>10}{'overhead':>10}"
          f"{'dask new':>16}{'dask running':>18}{'load':>6}")
    for r in results:
        dask = (f"{r['dask_new']:>7.2f} ={r['dask_new'] / r['w2']:>5.2f}x"
                f"{r['dask_running']:>9.2f} ={r['dask_running'] / r['w2']:>5.2f}x") if "dask_new" in r else ""
        print(f"{r['kind']:8}{r['typical']:>7.3f}{r['w1']:>10.2f}{r['w2']:>11.2f}{r['w1'] / r['w2']:>9.2f}x"
              f"{100 * r['overhead'] / r['typical']:>9.1f}%{dask:>34}{r['load']:>6.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
